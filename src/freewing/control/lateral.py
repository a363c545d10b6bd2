"""Lateral controllers for the reduced-g arc, as continuous-time systems (flown with the
longitudinal ones of :mod:`freewing.control.controllers` by :func:`freewing.simulate`).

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

Lateral controller state z_l = :data:`LATERAL_STATES`, the last four states of the closed
loop of :mod:`freewing.simulation.loop` (no sample-and-hold); :func:`lateral_rates` is their
compiled law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numba import njit

from ..core.rhs import G0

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


# --- compiled law ------------------------------------------------------------------------

_NY_ON, _NY_REF, _NY_KP, _NY_KI, _NY_KR, _NY_TAU = (LP[k] for k in (
    "ny_on", "ny_ref", "ny_kp", "ny_ki", "ny_kr", "ny_sensor_tau"))
_R_TAU, _R_MIN, _R_MAX, _R_RATE = (LP[k] for k in ("rudder_tau", "rudder_min", "rudder_max",
                                                    "rudder_rate"))
_ROLL_ON, _PHI_REF, _KPHI, _KP = (LP[k] for k in ("roll_on", "phi_ref", "roll_kphi", "roll_kp"))
_A_TAU, _A_MIN, _A_MAX, _A_RATE = (LP[k] for k in ("aileron_tau", "aileron_min", "aileron_max",
                                                    "aileron_rate"))


@njit(cache=True)
def _clip(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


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
