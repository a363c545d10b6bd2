"""Elevator control of the normal load factor for the fixed-wing twin: the way parabolic
aircraft are flown (the pilot, or the autopilot, flies n_z with the elevator).

A continuous PI law with the same servo and sensor as the paper's controllers
(:mod:`freewing.control.controllers`). With the sensor reading n_m (a first-order lag of the
payload n_z, time constant ``sensor_tau``) and e = n_z,ref - n_m (g)

    delta_c = delta_ff(n_z,ref) - (K_P e + K_I int e) + K_q q,

delta_ff the elevator that trims a steady pull-up at n_z,ref, scheduled by the caller (the
mission: linear in the lift coefficient n_z,ref W / (q S) through the trims at 1 and 2 g, from
which the "elevator angle per g" follows, Etkin & Reid, *Dynamics of Flight*, sec. 6.9).
Positive elevator is trailing edge down and pitches the nose down, so more n_z needs less
elevator: the minus sign. The pitch-rate term K_q q (q in rad/s from a rate gyro) is the pitch
damper every load-factor autopilot has inside its n_z loop (a pure n_z PI through the elevator
leaves the short period of the reference twin at zeta ~ 0.03; Stevens & Lewis, *Aircraft
Control and Simulation*, sec. 4.5, the normal-acceleration autopilot). The elevator servo is
the first-order lag of ``servo_tau`` with the deflection and rate limits of
:class:`~freewing.control.AlphaController`, and the integrator has the same conditional
anti-windup (it stops while the command is beyond a deflection limit in the direction the
error drives it).

Default gains K_P = 0.03 rad/g, K_I = 0.10 rad/(g s), K_q = 0.25 s, placed on the
linearised closed loop of the reference aircraft's locked-wing twin at 150 m/s, sea level
(elevator per g -0.0058 rad/g from trims at 1 and 2 g; uncontrolled short period
-3.0 +- 3.0j 1/s, zeta 0.71): K_P kept, K_q chosen for a short-period damping ratio of 0.81 and
K_I for an integral pole near -2.9 1/s. The closed loop has its short period at
-9.3 +- 6.7j 1/s (zeta 0.81), the integral pole at -2.8 1/s, and a neutral flight-path mode
(an n_z hold leaves gamma free); tests/test_mission.py checks these poles of
:meth:`NzElevatorController.state_space` closed around :func:`freewing.analysis.linearize`.
(These targets were first met by K_I = 0.15, K_q = 0.3 on the earlier reference aircraft,
short period -2.9 +- 8.0j, elevator per g -0.025 rad/g; on the present one those gains merge
the integral pole and the short period into -5.3 +- 3.3j and overshoot a 2 g pull-up by
0.11 g.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numba import njit

from .controllers import _check_elevator, _finite, _positive

#: Controller states of this loop (units: rad, g, g s).
STATES: tuple[str, ...] = ("elevator_servo", "n_z_sensor", "n_z_elevator_integral")
#: Layout of the packed parameters read by :func:`elevator_command` and :func:`rates`.
PARAMETERS: tuple[str, ...] = ("kp", "ki", "kq", "servo_tau", "sensor_tau", "elevator_min",
                               "elevator_max", "elevator_rate")  # fmt: skip


@dataclass(frozen=True)
class NzElevatorController:
    """PI elevator control of the payload n_z (module docstring).

    kp: rad of elevator per g of error; ki: rad/(g s); kq: rad per rad/s of pitch rate;
    servo_tau, sensor_tau: s;
    elevator_limits: (lower, upper) rad, None = aircraft.limits.elevator_deg; rate_limit:
    rad/s, None = aircraft.limits.elevator_rate_deg_s; integrator0: initial int e (g s).
    """

    kp: float = 0.03
    ki: float = 0.10
    kq: float = 0.25
    servo_tau: float = 0.005
    sensor_tau: float = 0.02
    elevator_limits: tuple[float, float] | None = None
    rate_limit: float | None = None
    integrator0: float = 0.0

    def __post_init__(self):
        for name in ("kp", "ki", "kq", "integrator0"):
            _finite(name, getattr(self, name))
        _positive("servo_tau", self.servo_tau)
        _positive("sensor_tau", self.sensor_tau)
        _check_elevator(self.elevator_limits, self.rate_limit)

    def limits(self, aircraft) -> tuple[float, float, float]:
        """(lower, upper, rate): deflection limits (rad) and rate limit (rad/s)."""
        lim = aircraft.limits
        lo, hi = (np.radians(lim.elevator_deg) if self.elevator_limits is None
                  else self.elevator_limits)  # fmt: skip
        rate = (math.radians(lim.elevator_rate_deg_s) if self.rate_limit is None
                else self.rate_limit)  # fmt: skip
        return float(lo), float(hi), float(rate)

    def pack(self, aircraft) -> np.ndarray:
        """The parameter vector (:data:`PARAMETERS`) of the compiled law."""
        return np.array([self.kp, self.ki, self.kq, self.servo_tau, self.sensor_tau,
                         *self.limits(aircraft)])  # fmt: skip

    def state_space(self, with_reference: bool = False) -> control.StateSpace:
        """Linear controller with servo and sensor lags (limits not included), to close the
        loop around a linear model with ``control.interconnect``: inputs ``n_z`` (g) and ``q``
        (rad/s; also ``n_z_ref`` if ``with_reference``), output ``elevator`` (rad,
        perturbation from the feed-forward), states :data:`STATES`. With x = (delta, n_m, I):
        delta' = (delta_c - delta)/tau_e, n_m' = (n_z - n_m)/tau_s, I' = n_ref - n_m,
        delta_c = -(K_P (n_ref - n_m) + K_I I) + K_q q."""
        te, ts, kp, ki, kq = self.servo_tau, self.sensor_tau, self.kp, self.ki, self.kq
        A = [[-1.0 / te, kp / te, -ki / te], [0.0, -1.0 / ts, 0.0], [0.0, -1.0, 0.0]]
        B = [[0.0, kq / te], [1.0 / ts, 0.0], [0.0, 0.0]]
        inputs = ["n_z", "q"]
        if with_reference:
            B = [[0.0, kq / te, -kp / te], [1.0 / ts, 0.0, 0.0], [0.0, 0.0, 1.0]]
            inputs.append("n_z_ref")
        return control.ss(A, B, [[1.0, 0.0, 0.0]], np.zeros((1, len(inputs))), inputs=inputs,
                          outputs=["elevator"], states=list(STATES),
                          name="nz_elevator_controller")  # fmt: skip


_jit = njit(cache=True)


@_jit
def _clip(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


@_jit
def elevator_command(n_ref, delta_ff, n_m, integral, q, p):
    """Unsaturated elevator command delta_c (rad) of the module docstring's law; q rad/s."""
    return delta_ff - (p[0] * (n_ref - n_m) + p[1] * integral) + p[2] * q


@_jit
def rates(n_ref, delta_c, servo, n_m, n_z, p, out):
    """out (3,) = d/dt of (servo rad, sensor g, integral g s) from the command delta_c (rad),
    the servo position, the sensor reading and the true n_z (g)."""
    lo, hi = p[5], p[6]
    out[0] = _clip((_clip(delta_c, lo, hi) - servo) / p[3], -p[7], p[7])
    out[1] = (n_z - n_m) / p[4]
    e = n_ref - n_m
    windup = (delta_c < lo and e > 0.0) or (delta_c > hi and e < 0.0)
    out[2] = 0.0 if windup else e
