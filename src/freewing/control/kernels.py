"""Compiled controller dynamics (Numba) for the augmented closed-loop ODE.

Controller state z = (alpha_integral rad s, elevator_servo rad, n_z_sensor g, n_z_integral m/s)
(:data:`freewing.control.controllers.CONTROLLER_STATES`), parameters p packed by
:func:`freewing.control.controllers.pack`, u_open = (elevator rad, thrust N, hinge moment N m),
the held open-loop controls that are also the trim / feed-forward terms. The laws and signs are
those of :mod:`freewing.control.controllers`.
"""

from __future__ import annotations

from numba import njit

from ..core.rhs import G0
from .controllers import P

_jit = njit(cache=True)
# parameter indices (module globals are compile-time constants for Numba)
A_ON, A_REF, A_KP, A_KI = (P[k] for k in ("alpha_on", "alpha_ref", "alpha_kp", "alpha_ki"))
S_TAU, E_MIN, E_MAX, E_RATE = (P[k] for k in ("servo_tau", "elevator_min", "elevator_max",
                                              "elevator_rate"))
N_ON, N_REF, N_KP, N_KI = (P[k] for k in ("nz_on", "nz_ref", "nz_kp", "nz_ki"))
N_TAU, M_LIM = P["sensor_tau"], P["moment_limit"]


@_jit
def _clip(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


@_jit
def apply_controls(z, u_open, p, ctrl):
    """Fill ctrl[0:3] (elevator rad, thrust N, hinge moment N m) from the controller states:
    the servo position if the alpha loop is on, the saturated PI moment if the n_z loop is on,
    else the held open-loop values. Returns the unsaturated hinge-moment command (N m)."""
    ctrl[0] = z[1] if p[A_ON] != 0.0 else u_open[0]
    ctrl[1] = u_open[1]
    m_cmd = u_open[2]
    if p[N_ON] != 0.0:
        m_cmd += p[N_KP] * (p[N_REF] - z[2]) * G0 + p[N_KI] * z[3]
        ctrl[2] = _clip(m_cmd, -p[M_LIM], p[M_LIM])
    else:
        ctrl[2] = m_cmd
    return m_cmd


@_jit
def servo_command(z, alpha, u_open, p):
    """The elevator servo's input (rad): the PI command of the alpha loop clipped to the
    deflection limits, for the measured fuselage alpha (rad)."""
    e = p[A_REF] - alpha
    return _clip(u_open[0] - (p[A_KP] * e + p[A_KI] * z[0]), p[E_MIN], p[E_MAX])


@_jit
def servo_command_rate(z, zdot, alpha, alpha_dot, u_open, p):
    """d/dt of :func:`servo_command` (rad/s) for alpha_dot (rad/s) and the controller rates
    zdot; 0 where the command is clipped."""
    e = p[A_REF] - alpha
    d_cmd = u_open[0] - (p[A_KP] * e + p[A_KI] * z[0])
    if d_cmd <= p[E_MIN] or d_cmd >= p[E_MAX]:
        return 0.0
    return p[A_KP] * alpha_dot - p[A_KI] * zdot[0]


@_jit
def controller_rates(z, alpha, n_z, u_open, m_cmd, p, zdot):
    """zdot (4,) from the measured fuselage alpha (rad), the true payload n_z (g) and the
    unsaturated moment command ``m_cmd`` of :func:`apply_controls`; zero for loops that are off.
    Conditional anti-windup: an integrator stops while its actuator command is beyond the limit
    in the direction its error drives it."""
    zdot[0] = zdot[1] = zdot[2] = zdot[3] = 0.0
    if p[A_ON] != 0.0:
        e = p[A_REF] - alpha
        d_cmd = u_open[0] - (p[A_KP] * e + p[A_KI] * z[0])
        lo, hi = p[E_MIN], p[E_MAX]
        windup = (d_cmd > hi and e < 0.0) or (d_cmd < lo and e > 0.0)
        zdot[0] = 0.0 if windup else e
        zdot[1] = _clip((_clip(d_cmd, lo, hi) - z[1]) / p[S_TAU], -p[E_RATE], p[E_RATE])
    if p[N_ON] != 0.0:
        zdot[2] = (n_z - z[2]) / p[N_TAU]
        e = (p[N_REF] - z[2]) * G0
        windup = (m_cmd > p[M_LIM] and e > 0.0) or (m_cmd < -p[M_LIM] and e < 0.0)
        zdot[3] = 0.0 if windup else e
