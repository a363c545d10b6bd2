"""Lateral controllers for the reduced-g arc, as continuous-time systems, and a closed-loop
simulation of them with the longitudinal ones (:mod:`freewing.control.controllers`).

The free wing controls the payload's n_z with the hinge moment; its lateral counterpart keeps
the other two axes quiet:

- :class:`SideForceController` -- the rudder nulls the payload's lateral specific force n_y
  (a side force is a sideslip: nulling it flies the aircraft coordinated). With the sensor
  reading n_m (a first-order lag of n_y, ``sensor_tau``) and e = (n_y,ref - n_m) g0 in m/s^2,

      delta_r,c = delta_r,ff + K_P e + K_I int e + K_r r,

  a PI loop on n_y with a yaw damper (K_r, s). Positive rudder (trailing edge left) pushes the
  fin to +y, raising n_y at once, but it also yaws the nose left into a sideslip whose side force
  (fin and body) is larger and opposite: with the wings held level the steady n_y per rudder
  is negative. The loop works through that sideslip, so K_P and K_I are negative (defaults
  -0.008 rad/(m/s^2), -0.02 rad/m: on the reference aircraft at 150 m/s the linear closed loop
  has its slowest root at -1.7 1/s, against the open dutch roll's -0.41 +- 2.42j); the damper
  K_r = 0.15 s opposes a yaw rate to the right with positive rudder.
- :class:`WingsLevelController` -- the ailerons hold the roll attitude (wings level,
  phi_ref = 0): a PD loop delta_a,c = delta_a,ff - (K_phi (phi - phi_ref) + K_p p) (positive
  aileron rolls right).

Each surface has a first-order servo (time constant ``servo_tau``, default 0.05 s: the
textbook 20/(s + 20) actuator, e.g. Stevens & Lewis, *Aircraft Control and Simulation*) that
follows the command clipped to the aircraft's limits (``limits.rudder_deg``,
``limits.aileron_deg``), its rate limited to ``rate_limit``. The n_y integrator uses conditional
anti-windup as the longitudinal loops do: it stops while the rudder command is beyond a limit
and the integrator (K_I times the error) pushes it further.

Lateral controller state z_l = :data:`LATERAL_STATES`; the closed loop is
(14 plant states, 4 longitudinal controller states, 4 lateral), integrated by
:func:`simulate_lateral` with a compiled fixed-step RK4 (no sample-and-hold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numba import njit

from ..core.aero import N_DIAG
from ..core.rhs import G0, N_OUT, OUTPUTS, free_wing_outputs
from .controllers import AlphaController, NzController, pack
from .controllers import P as _CP
from .kernels import apply_controls, controller_rates

#: Lateral controller states (g, m/s, rad, rad).
LATERAL_STATES: tuple[str, ...] = ("n_y_sensor", "n_y_integral", "rudder_servo",
                                   "aileron_servo")  # fmt: skip
#: Layout of the packed lateral parameter vector.
LATERAL_PARAMETERS: tuple[str, ...] = (
    "ny_on", "ny_ref", "ny_kp", "ny_ki", "ny_kr", "ny_sensor_tau", "rudder_tau", "rudder_min",
    "rudder_max", "rudder_rate", "roll_on", "phi_ref", "roll_kphi", "roll_kp", "aileron_tau",
    "aileron_min", "aileron_max", "aileron_rate",
)  # fmt: skip
LP = {name: i for i, name in enumerate(LATERAL_PARAMETERS)}
_ALPHA_INERTIAL = _CP["alpha_inertial"]


def _check(name, value, positive=False):
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0.0):
        raise ValueError(f"{name} must be finite{' and > 0' if positive else ''}, got {value!r}")
    return v


def _limits(aircraft, field, given, rate):
    lo, hi = np.radians(getattr(aircraft.limits, f"{field}_deg")) if given is None else given
    if not lo < hi:
        raise ValueError(f"{field} limits must be (lower, upper), got {(lo, hi)!r}")
    return float(lo), float(hi), float(rate)


@dataclass(frozen=True)
class SideForceController:
    """Rudder PI control of the payload's lateral specific force n_y, with a yaw damper.

    ny_ref: g; kp: rad of rudder per m/s^2 of error; ki: rad per m/s; kr: rad per rad/s of yaw
    rate; sensor_tau, servo_tau: s; rudder_limits: (lower, upper) rad, None =
    aircraft.limits.rudder_deg; rate_limit: rad/s.
    """

    ny_ref: float = 0.0
    kp: float = -0.008
    ki: float = -0.02
    kr: float = 0.15
    sensor_tau: float = 0.02
    servo_tau: float = 0.05
    rudder_limits: tuple[float, float] | None = None
    rate_limit: float = math.radians(60.0)

    def __post_init__(self):
        for name in ("ny_ref", "kp", "ki", "kr"):
            _check(name, getattr(self, name))
        for name in ("sensor_tau", "servo_tau", "rate_limit"):
            _check(name, getattr(self, name), positive=True)

    def limits(self, aircraft) -> tuple[float, float, float]:
        """(lower, upper, rate) of the rudder: rad, rad, rad/s."""
        return _limits(aircraft, "rudder", self.rudder_limits, self.rate_limit)

    def state_space(self) -> control.StateSpace:
        """Linear controller with sensor and servo lags (limits not included): inputs ``n_y``
        (g) and ``r`` (rad/s), output ``rudder`` (rad, perturbation from the trim), states
        ``n_y_sensor``, ``n_y_integral``, ``rudder_servo``."""
        ts, tr = self.sensor_tau, self.servo_tau
        # z = (n_m, I, delta): n_m' = (n_y - n_m)/ts, I' = -g0 n_m, delta' = (cmd - delta)/tr,
        # cmd = -kp g0 n_m + ki I + kr r
        A = [[-1.0 / ts, 0.0, 0.0], [-G0, 0.0, 0.0],
             [-self.kp * G0 / tr, self.ki / tr, -1.0 / tr]]  # fmt: skip
        B = [[1.0 / ts, 0.0], [0.0, 0.0], [0.0, self.kr / tr]]
        return control.ss(A, B, [[0.0, 0.0, 1.0]], [[0.0, 0.0]], inputs=["n_y", "r"],
                          outputs=["rudder"], states=list(LATERAL_STATES[:3]),
                          name="side_force_controller")  # fmt: skip


@dataclass(frozen=True)
class WingsLevelController:
    """Aileron PD control of the roll attitude.

    phi_ref: rad; kphi: rad of aileron per rad of bank; kp: rad per rad/s of roll rate;
    servo_tau: s; aileron_limits: (lower, upper) rad, None = aircraft.limits.aileron_deg;
    rate_limit: rad/s.
    """

    phi_ref: float = 0.0
    kphi: float = 0.05
    kp: float = 0.005
    servo_tau: float = 0.05
    aileron_limits: tuple[float, float] | None = None
    rate_limit: float = math.radians(60.0)

    def __post_init__(self):
        for name in ("phi_ref", "kphi", "kp"):
            _check(name, getattr(self, name))
        for name in ("servo_tau", "rate_limit"):
            _check(name, getattr(self, name), positive=True)

    def limits(self, aircraft) -> tuple[float, float, float]:
        """(lower, upper, rate) of the ailerons: rad, rad, rad/s."""
        return _limits(aircraft, "aileron", self.aileron_limits, self.rate_limit)

    def state_space(self) -> control.StateSpace:
        """Linear controller with servo lag: inputs ``phi`` (rad) and ``p`` (rad/s), output
        ``aileron`` (rad, perturbation from the trim), state ``aileron_servo``."""
        t = self.servo_tau
        return control.ss([[-1.0 / t]], [[-self.kphi / t, -self.kp / t]], [[1.0]], [[0.0, 0.0]],
                          inputs=["phi", "p"], outputs=["aileron"], states=[LATERAL_STATES[3]],
                          name="wings_level_controller")  # fmt: skip


def pack_lateral(aircraft, side: SideForceController | None,
                 roll: WingsLevelController | None) -> np.ndarray:
    """The parameter vector (:data:`LATERAL_PARAMETERS`); a controller that is None is off."""
    p = np.zeros(len(LATERAL_PARAMETERS))
    p[[LP["ny_sensor_tau"], LP["rudder_tau"], LP["aileron_tau"]]] = 1.0
    if side is not None:
        lo, hi, rate = side.limits(aircraft)
        for k, v in (("ny_on", 1.0), ("ny_ref", side.ny_ref), ("ny_kp", side.kp),
                     ("ny_ki", side.ki), ("ny_kr", side.kr), ("ny_sensor_tau", side.sensor_tau),
                     ("rudder_tau", side.servo_tau), ("rudder_min", lo), ("rudder_max", hi),
                     ("rudder_rate", rate)):  # fmt: skip
            p[LP[k]] = v
    if roll is not None:
        lo, hi, rate = roll.limits(aircraft)
        for k, v in (("roll_on", 1.0), ("phi_ref", roll.phi_ref), ("roll_kphi", roll.kphi),
                     ("roll_kp", roll.kp), ("aileron_tau", roll.servo_tau),
                     ("aileron_min", lo), ("aileron_max", hi), ("aileron_rate", rate)):
            p[LP[k]] = v
    return p


# --- compiled closed loop ------------------------------------------------------------------

_NY_ON, _NY_REF, _NY_KP, _NY_KI, _NY_KR, _NY_TAU = (LP[k] for k in (
    "ny_on", "ny_ref", "ny_kp", "ny_ki", "ny_kr", "ny_sensor_tau"))
_R_TAU, _R_MIN, _R_MAX, _R_RATE = (LP[k] for k in ("rudder_tau", "rudder_min", "rudder_max",
                                                    "rudder_rate"))
_ROLL_ON, _PHI_REF, _KPHI, _KP = (LP[k] for k in ("roll_on", "phi_ref", "roll_kphi", "roll_kp"))
_A_TAU, _A_MIN, _A_MAX, _A_RATE = (LP[k] for k in ("aileron_tau", "aileron_min", "aileron_max",
                                                    "aileron_rate"))
N_CLOSED = 22  # 14 plant + 4 longitudinal + 4 lateral controller states
_IN, _IP, _IR, _IPHI = 7, 10, 12, 3  # output n_y index in OUTPUTS; state p, r, phi


@njit(cache=True)
def _clip(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


@njit(cache=True)
def _gust(gust, gdt, t, ctrl, k0):
    """ctrl[k0:k0+3] += the gust record linearly interpolated at t (held outside it)."""
    n = gust.shape[0]
    if n == 0:
        return
    s = t / gdt
    if s <= 0.0:
        i, f = 0, 0.0
    elif s >= n - 1:
        i, f = n - 1, 0.0
    else:
        i = int(s)
        f = s - i
    j = min(i + 1, n - 1)
    for c in range(3):
        ctrl[k0 + c] += (1.0 - f) * gust[i, c] + f * gust[j, c]


@njit(cache=True)
def lateral_rates(zl, n_y, phi, p, r, u_open, lp, dzl):
    """dzl (4,) of the lateral controllers (:data:`LATERAL_STATES`) from the payload n_y (g),
    bank phi (rad), roll and yaw rates (rad/s); zero for loops that are off."""
    for i in range(4):
        dzl[i] = 0.0
    if lp[_NY_ON] != 0.0:
        dzl[0] = (n_y - zl[0]) / lp[_NY_TAU]
        e = (lp[_NY_REF] - zl[0]) * G0
        cmd = u_open[10] + lp[_NY_KP] * e + lp[_NY_KI] * zl[1] + lp[_NY_KR] * r
        lo, hi = lp[_R_MIN], lp[_R_MAX]
        push = lp[_NY_KI] * e  # the integrator's push on the command
        windup = (cmd > hi and push > 0.0) or (cmd < lo and push < 0.0)
        dzl[1] = 0.0 if windup else e
        dzl[2] = _clip((_clip(cmd, lo, hi) - zl[2]) / lp[_R_TAU], -lp[_R_RATE], lp[_R_RATE])
    if lp[_ROLL_ON] != 0.0:
        cmd = u_open[9] - (lp[_KPHI] * (phi - lp[_PHI_REF]) + lp[_KP] * p)
        lo, hi = lp[_A_MIN], lp[_A_MAX]
        dzl[3] = _clip((_clip(cmd, lo, hi) - zl[3]) / lp[_A_TAU], -lp[_A_RATE], lp[_A_RATE])


@njit(cache=True)
def closed_loop_rhs(t, y, u_open, cp, lp, gust, gdt, delay, MC, GC, JRC, JLC, RRC, RLC, ap,
                    damping, locked, thrust_law, payload, g, dy, ctrl, diag, out):
    """dy (N_CLOSED,) of plant + longitudinal (:mod:`freewing.control.kernels`) + lateral
    controllers at time t; fills ctrl (11,) with the applied controls and winds."""
    z = y[14:18]
    zl = y[18:22]
    m_cmd = apply_controls(z, u_open, cp, ctrl)
    for i in range(3, 11):
        ctrl[i] = u_open[i]
    _gust(gust, gdt, t, ctrl, 3)
    _gust(gust, gdt, t - delay, ctrl, 6)
    if lp[_NY_ON] != 0.0:
        ctrl[10] = zl[2]
    if lp[_ROLL_ON] != 0.0:
        ctrl[9] = zl[3]
    free_wing_outputs(y[:14], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, True, locked,
                      thrust_law, payload, g, dy[:14], diag, out)
    alpha_meas = math.atan2(y[9], y[7]) if cp[_ALPHA_INERTIAL] != 0.0 else out[0]
    controller_rates(z, alpha_meas, out[8], u_open, m_cmd, cp, dy[14:18])
    lateral_rates(zl, out[_IN], y[_IPHI], y[_IP], y[_IR], u_open, lp, dy[18:22])


@njit(cache=True)
def _rk4(y0, dt, n, u_open, cp, lp, gust, gdt, delay, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
         locked, thrust_law, payload, g):
    Y = np.empty((n + 1, N_CLOSED))
    Out = np.empty((n + 1, N_OUT))
    C = np.empty((n + 1, 11))
    Y[0] = y0
    k = np.empty((4, N_CLOSED))
    tmp = np.empty(N_CLOSED)
    ctrl = np.empty(11)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    for i in range(n + 1):
        t = i * dt
        y = Y[i]
        closed_loop_rhs(t, y, u_open, cp, lp, gust, gdt, delay, MC, GC, JRC, JLC, RRC, RLC, ap,
                        damping, locked, thrust_law, payload, g, k[0], ctrl, diag, out)
        Out[i] = out
        C[i] = ctrl
        if i == n:
            break
        for s, c in ((1, 0.5), (2, 0.5), (3, 1.0)):
            for j in range(N_CLOSED):
                tmp[j] = y[j] + c * dt * k[s - 1, j]
            closed_loop_rhs(t + c * dt, tmp, u_open, cp, lp, gust, gdt, delay, MC, GC, JRC,
                            JLC, RRC, RLC, ap, damping, locked, thrust_law, payload, g, k[s],
                            ctrl, diag, out)
        for j in range(N_CLOSED):
            Y[i + 1, j] = y[j] + dt / 6.0 * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
    return Y, Out, C


@dataclass
class LateralRun:
    """A closed-loop run: time (s), states (n, 22: plant, longitudinal and lateral controller
    states), outputs {name: (n,)} (:data:`freewing.core.rhs.OUTPUTS`, plus ``phi``, ``p``,
    ``r`` rad, rad/s) and the applied ``aileron``, ``rudder`` (rad)."""

    time: np.ndarray
    states: np.ndarray
    outputs: dict

    def __getitem__(self, name):
        return self.outputs[name]


def simulate_lateral(model, x0, t_final: float, inputs=None, controllers=(),
                     dt: float = 0.002, gust=None, gust_dt: float | None = None,
                     tail_delay: float | None = None) -> LateralRun:
    """Fly ``model`` from plant state x0 (14,) for ``t_final`` s with held ``inputs``
    (:class:`freewing.model.Inputs`: the trim and feed-forward values) and any of
    :class:`SideForceController`, :class:`WingsLevelController`,
    :class:`freewing.control.AlphaController`, :class:`freewing.control.NzController` in
    ``controllers``; fixed-step RK4 of step ``dt`` s. ``gust``: (k, 3) NED wind samples at
    spacing ``gust_dt`` at the wing, the tail sees them ``tail_delay`` s later (default: the
    wing-to-tail arm over the airspeed, Taylor's frozen field)."""
    from ..model import Inputs, check_lateral_limits

    inputs = Inputs() if inputs is None else inputs
    check_lateral_limits(model.aircraft, inputs)
    if not model.aerodynamics:
        raise ValueError("simulate_lateral needs the aerodynamic model")
    _check("t_final", t_final, positive=True)
    _check("dt", dt, positive=True)
    kinds = {SideForceController: None, WingsLevelController: None, AlphaController: None,
             NzController: None}  # fmt: skip
    for c in controllers:
        if type(c) not in kinds or kinds[type(c)] is not None:
            raise ValueError(f"controllers: unknown or repeated {type(c).__name__}")
        kinds[type(c)] = c
    x0 = model.state(x0)
    u_open = inputs.as_array()
    cp = pack(model.aircraft, kinds[AlphaController], kinds[NzController])
    lp = pack_lateral(model.aircraft, kinds[SideForceController], kinds[WingsLevelController])
    V = float(np.linalg.norm(x0[7:10]))
    if gust is None:
        gust, gdt = np.zeros((0, 3)), 1.0
    else:
        gust = np.ascontiguousarray(gust, dtype=np.float64)
        gdt = float(dt if gust_dt is None else gust_dt)
    delay = float(model.arrays.ap[19] / V if tail_delay is None else tail_delay)
    xdot, out0 = model.evaluate(x0, inputs)
    nz = kinds[NzController]
    y0 = np.zeros(N_CLOSED)
    y0[:14] = x0
    y0[15] = u_open[0]
    y0[16] = out0["n_z"] if nz is None or nz.sensor0 is None else nz.sensor0
    y0[18] = out0["n_y"]
    y0[20] = u_open[10]
    y0[21] = u_open[9]
    n = int(round(t_final / dt))
    a = model.arrays
    Y, Out, C = _rk4(y0, dt, n, u_open, cp, lp, gust, gdt, delay, a.MC, a.GC, a.JRC, a.JLC,
                   a.RRC, a.RLC, a.ap, model.damping, model.locked,
                   int(model.thrust_cancels_drag), model.payload, model.g)  # fmt: skip
    outputs = {k: Out[:, i] for i, k in enumerate(OUTPUTS)}
    outputs.update(phi=Y[:, 3], p=Y[:, 10], r=Y[:, 12], aileron=C[:, 9], rudder=C[:, 10],
                   elevator=C[:, 0], hinge_moment=C[:, 2])
    return LateralRun(np.arange(n + 1) * dt, Y, outputs)
