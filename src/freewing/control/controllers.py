"""The paper's two PI controllers (sec. IV.B, Fig. 6, Table 2) as continuous-time systems.

Both are integrated together with the plant (one smooth ODE, no sample-and-hold): the
augmented state is the 14 plant states followed by the four controller states of
:data:`CONTROLLER_STATES`. Signs and units:

- :class:`AlphaController` -- elevator holds the fuselage angle of attack. Positive elevator is
  trailing edge down and pitches the nose down, so with e = alpha_ref - alpha (rad)

      delta_c = delta_e,ff - (K_P e + K_I int e),   K_P = 5, K_I = 5 1/s (Table 2),

  delta_e,ff the held open-loop elevator (the trim value). An elevator servo, a first-order
  lag of time constant ``servo_tau``, follows delta_c clipped to the deflection limits, its
  rate limited: d delta/dt = clip((sat(delta_c) - delta)/tau, +-rate).

  Default servo_tau = 0.005 s, not the textbook 0.05 s (20/(s + 20), e.g. Stevens & Lewis):
  on the reference aircraft K_P = 5 puts the alpha-loop crossover near 18 rad/s, where a
  0.05 s lag leaves no phase margin. The linearised closed loop (150 m/s, x20 hinge damping;
  tests/test_controllers.py recomputes these figures) has its short period at
  +2.00 +- 15.90j 1/s with a 0.05 s servo (unstable), +0.10 +- 17.73j with 0.02 s (unstable),
  -1.16 +- 18.00j with 0.01 s, -1.83 +- 17.92j with 0.005 s and -2.46 +- 17.69j with an ideal
  elevator (the paper's, which models none); uncontrolled it is -0.80 +- 8.22j.
- :class:`NzController` -- the hinge-moment actuator holds the normal specific acceleration
  n_z at the payload. With the sensor reading n_m (a first-order lag of n_z, ``sensor_tau``
  default 0.02 s, which also breaks the algebraic loop n_z -> moment -> n_z) and
  e = (n_z,ref - n_m) g0 in m/s^2

      M = M_ff + K_P e + K_I int e,   K_P = 3 N s^2, K_I = 10 N s (Table 2),

  M_ff the held open-loop hinge moment (the feed-forward); positive M increases the wing
  incidence, i.e. the lift. M saturates at +-``moment_limit``; the motor itself has no lag.

Integrators use conditional anti-windup: they stop while the actuator is saturated (command
beyond its deflection or moment limit) in the direction the error would drive it further.
Limits left at None are taken from ``aircraft.limits`` (elevator_deg, elevator_rate_deg_s,
hinge_moment) when the controller is packed for a simulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from ..core.rhs import G0

#: Controller states appended to the 14 plant states (units: rad s, rad, g, m/s).
CONTROLLER_STATES: tuple[str, ...] = ("alpha_integral", "elevator_servo", "n_z_sensor",
                                      "n_z_integral")  # fmt: skip
#: Layout of the packed parameter vector read by :mod:`freewing.control.kernels`.
PARAMETERS: tuple[str, ...] = (
    "alpha_on", "alpha_ref", "alpha_kp", "alpha_ki", "servo_tau", "elevator_min",
    "elevator_max", "elevator_rate", "nz_on", "nz_ref", "nz_kp", "nz_ki", "sensor_tau",
    "moment_limit", "alpha_inertial",
)  # fmt: skip
P = {name: i for i, name in enumerate(PARAMETERS)}


def _positive(name, value):
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return v


def _check_elevator(elevator_limits, rate_limit) -> None:
    """An elevator loop's optional deflection limits (lower < upper, rad) and rate limit
    (> 0, rad/s), shared by the alpha and the elevator n_z controllers."""
    if rate_limit is not None:
        _positive("rate_limit", rate_limit)
    if elevator_limits is not None:
        lo, hi = (_finite("elevator_limits", v) for v in elevator_limits)
        if not lo < hi:
            raise ValueError(f"elevator_limits must be (lower, upper), got "
                             f"{elevator_limits!r}")  # fmt: skip


def _finite(name, value):
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class AlphaController:
    """PI elevator control of the fuselage angle of attack (paper Table 2, Fig. 6).

    alpha_ref: rad; kp: rad of elevator per rad of alpha error; ki: 1/s; servo_tau: s;
    elevator_limits: (lower, upper) rad, None = aircraft.limits.elevator_deg; rate_limit:
    rad/s, None = aircraft.limits.elevator_rate_deg_s; integrator0: initial int e (rad s).
    The servo starts at the held open-loop elevator.
    """

    alpha_ref: float = 0.0
    kp: float = 5.0
    ki: float = 5.0
    measurement: str = "inertial"
    servo_tau: float = 0.005
    elevator_limits: tuple[float, float] | None = None
    rate_limit: float | None = None
    integrator0: float = 0.0

    def __post_init__(self):
        if self.measurement not in ("inertial", "air"):
            raise ValueError(f"measurement must be 'inertial' or 'air', got {self.measurement!r}")
        _finite("alpha_ref", self.alpha_ref)
        _finite("integrator0", self.integrator0)
        _finite("kp", self.kp)
        _finite("ki", self.ki)
        _positive("servo_tau", self.servo_tau)
        _check_elevator(self.elevator_limits, self.rate_limit)

    @property
    def signal(self) -> str:
        """Name of the measured output: ``alpha_inertial`` or ``alpha`` (air data)."""
        return "alpha_inertial" if self.measurement == "inertial" else "alpha"

    def limits(self, aircraft) -> tuple[float, float, float]:
        """(lower, upper, rate): deflection limits (rad) and rate limit (rad/s)."""
        lim = aircraft.limits
        lo, hi = (np.radians(lim.elevator_deg) if self.elevator_limits is None
                  else self.elevator_limits)  # fmt: skip
        rate = (math.radians(lim.elevator_rate_deg_s) if self.rate_limit is None
                else self.rate_limit)  # fmt: skip
        return float(lo), float(hi), float(rate)

    def state_space(self, with_reference: bool = False) -> control.StateSpace:
        """Linear controller with servo lag (limits not included), for closing the loop around
        a linear model with ``control.interconnect``: input ``alpha`` (rad; also
        ``alpha_ref`` if ``with_reference``), output ``elevator`` (rad, perturbation from the
        trim), states ``alpha_integral``, ``elevator_servo``."""
        tau = self.servo_tau
        A = [[0.0, 0.0], [-self.ki / tau, -1.0 / tau]]
        B = [[-1.0], [self.kp / tau]]
        inputs = [self.signal]
        if with_reference:
            B = [[-1.0, 1.0], [self.kp / tau, -self.kp / tau]]
            inputs.append("alpha_ref")
        return control.ss(A, B, [[0.0, 1.0]], np.zeros((1, len(inputs))), inputs=inputs,
                          outputs=["elevator"], states=list(CONTROLLER_STATES[:2]),
                          name="alpha_controller")  # fmt: skip


@dataclass(frozen=True)
class NzController:
    """PI hinge-moment control of the payload normal specific acceleration (paper Table 2).

    nz_ref: set-point in g (0 = zero-g); kp: N s^2 (N m per m/s^2 of error); ki: N s (N m per
    m/s); sensor_tau: s; moment_limit: N m, None = aircraft.limits.hinge_moment;
    integrator0: initial int e (m/s); sensor0: initial sensor reading in g, None = the true
    n_z at the initial state with the held open-loop controls.
    """

    nz_ref: float = 0.0
    kp: float = 3.0
    ki: float = 10.0
    sensor_tau: float = 0.02
    moment_limit: float | None = None
    integrator0: float = 0.0
    sensor0: float | None = None

    def __post_init__(self):
        for name in ("nz_ref", "kp", "ki", "integrator0"):
            _finite(name, getattr(self, name))
        _positive("sensor_tau", self.sensor_tau)
        if self.moment_limit is not None:
            _positive("moment_limit", self.moment_limit)
        if self.sensor0 is not None:
            _finite("sensor0", self.sensor0)

    def limit(self, aircraft) -> float:
        """Hinge-moment magnitude limit, N m."""
        return float(aircraft.limits.hinge_moment if self.moment_limit is None
                     else self.moment_limit)  # fmt: skip

    def state_space(self, with_reference: bool = False) -> control.StateSpace:
        """Linear controller with sensor lag (saturation not included): input ``n_z`` (g; also
        ``n_z_ref`` if ``with_reference``), output ``hinge_moment`` (N m, perturbation from
        the feed-forward), states ``n_z_sensor`` (g), ``n_z_integral`` (m/s). Strictly proper
        in n_z."""
        tau = self.sensor_tau
        A = [[-1.0 / tau, 0.0], [-G0, 0.0]]
        B = [[1.0 / tau], [0.0]]
        D = [[0.0]]
        inputs = ["n_z"]
        if with_reference:
            B = [[1.0 / tau, 0.0], [0.0, G0]]
            D = [[0.0, self.kp * G0]]
            inputs.append("n_z_ref")
        return control.ss(A, B, [[-self.kp * G0, self.ki]], D, inputs=inputs,
                          outputs=["hinge_moment"], states=list(CONTROLLER_STATES[2:]),
                          name="nz_controller")  # fmt: skip


def pack(aircraft, alpha: AlphaController | None, nz: NzController | None) -> np.ndarray:
    """The parameter vector (:data:`PARAMETERS`) of the compiled controller kernels; a
    controller that is None is off (its channel keeps the held open-loop input)."""
    p = np.zeros(len(PARAMETERS))
    p[P["servo_tau"]] = p[P["sensor_tau"]] = 1.0
    if alpha is not None:
        lo, hi, rate = alpha.limits(aircraft)
        p[[P["alpha_on"], P["alpha_ref"], P["alpha_kp"], P["alpha_ki"], P["servo_tau"],
           P["elevator_min"], P["elevator_max"], P["elevator_rate"]]] = (
            1.0, alpha.alpha_ref, alpha.kp, alpha.ki, alpha.servo_tau, lo, hi, rate)
        p[P["alpha_inertial"]] = 1.0 if alpha.measurement == "inertial" else 0.0
    if nz is not None:
        p[[P["nz_on"], P["nz_ref"], P["nz_kp"], P["nz_ki"], P["sensor_tau"],
           P["moment_limit"]]] = (1.0, nz.nz_ref, nz.kp, nz.ki, nz.sensor_tau, nz.limit(aircraft))
    return p
