"""A whole reduced-gravity mission on the full nonlinear model: trimmed level flight, pull-up,
injection, the reduced-g arc, pull-out and recovery to level flight (issue 14).

Profile (phases :data:`freewing.simulation.maneuver.PHASES`):

1. ``level``: trimmed straight level flight at ``airspeed`` and ``altitude`` (fuselage alpha 0
   for the free wing, :func:`freewing.analysis.trim.trim`) for ``level_time`` s, trim thrust;
2. ``pull-up``: full thrust; the n_z set-point ramps from 1 g to ``n_pull`` (jerk-limited, peak
   rate ``jerk`` g/s) and holds it until the flight-path angle reaches ``gamma_entry``, or the
   airspeed, q-bar or Mach number comes within ``margin`` of its limit;
3. ``injection``: thrust cancels drag (n_x = 0, the paper's assumption, sec. IV.B); the
   set-point ramps to the target level ``target_g`` (0 g, Moon 0.165 g, Mars 0.38 g, any n);
4. ``arc``: the set-point holds the target until gamma reaches ``-gamma_exit`` or the pull-out
   begun now would come within ``margin`` of the altitude floor, the airspeed, q-bar or Mach
   limit (:func:`~freewing.simulation.maneuver.pull_out_prediction`, conservative);
5. ``pull-out``: idle thrust (``pull_out_thrust``); the set-point ramps to ``n_pull`` and holds
   it until gamma is so close to 0 that the ramp back to 1 g ends in level flight;
6. ``recovery``: trim thrust of the start, the set-point ramps to 1 g, then ``recovery_time`` s.

Control (``control``): the free wing flies the set-point by its hinge moment -- feed-forward
n_ref M0 (M0 the level-flight trim moment: the steady wing lift is roughly proportional to the
moment, paper sec. IV.B) -- with the paper's controllers (Table 2): "none" (elevator held at
trim), "alpha" (elevator holds fuselage alpha = 0), "alpha+nz" (plus the hinge-moment n_z PI
loop on the set-point); extra hinge damping ``damping_factor`` x its aerodynamic damping, as in
the paper. "fixed": the fixed-wing twin (wing locked at the free wing's trim deflection), its
elevator flying the set-point (:class:`freewing.control.NzElevatorController`, feed-forward the
elevator per g of two trims).

Limits come from the aircraft file: ``[envelope]`` (max_load_factor n_max, max_airspeed,
max_mach, max_dynamic_pressure, min_altitude = the floor) and ``[limits]`` (fuselage and wing
alpha, theta_w). A hard limit crossed ends the mission and is named; every phase says what
ended it. Inputs are checked before anything flies (:meth:`MissionSpec.check`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from ..errors import ConfigError

#: Named target levels (g): Earth's Moon and Mars surface gravity over g0 (NASA planetary fact
#: sheets: 1.62 and 3.71 m/s^2).
LEVELS = {"zero-g": 0.0, "moon": 0.165, "mars": 0.38}
CONTROLS: tuple[str, ...] = ("none", "alpha", "alpha+nz", "fixed")
#: Default sample spacing of a mission, s: the output grid of "dopri5" (its step follows from
#: ``rtol``) and the step of "rk4"; the phase logic runs at every sample (docs/mission.md).
MISSION_DT = 0.01
#: Largest payload offset from the centre of gravity, m, per component: far beyond the size
#: of any small UAV this toolkit models (a number past it is a typing error).
MAX_PAYLOAD_OFFSET = 100.0
METHODS: tuple[str, ...] = ("dopri5", "rk4")


def target_level(value) -> float:
    """A target level in g from a number or a name of :data:`LEVELS`."""
    if isinstance(value, str):
        key = value.strip().lower()
        if key in LEVELS:
            return LEVELS[key]
        try:
            return float(key)
        except ValueError:
            raise ConfigError(f"target level {value!r} is unknown: a number (g) or one of "
                              f"{', '.join(LEVELS)}") from None  # fmt: skip
    return float(value)


@dataclass(frozen=True)
class MissionSpec:
    """Arguments of one mission (SI; angles in degrees where named ``*_deg``).

    target_g: reduced-g level (g); n_pull: pull-up and pull-out load factor (g, default 2,
    <= the aircraft's n_max); gamma_entry_deg, gamma_exit_deg (None = the entry angle): the
    flight-path angles that end the pull-up and the arc; jerk: largest load-factor rate of the
    transitions (g/s); airspeed (m/s), altitude (m): the level flight of the start; control:
    one of :data:`CONTROLS`; damping_factor: extra hinge damping (x aerodynamic); level_time,
    recovery_time (s); margin: fraction of a limit kept free (0.05); pull_out_thrust (N, None =
    idle 0); floor: altitude floor (m, None = the aircraft's ``envelope.min_altitude``);
    payload (m, fuselage axes): where n is measured; method: "dopri5" (error-controlled,
    accuracy ``rtol``) or "rk4" (fixed step, for campaigns), both with the elevator servo
    integrated exactly (:func:`freewing.simulation.simulate.integrate`); dt: sample spacing
    (s; the step of "rk4"; the phase logic runs at every sample); output_dt: spacing of the
    stored samples (s, None = dt); max_time: longest mission (s). lateral: the rudder nulls
    the payload's n_y and the ailerons hold the wings level
    (:mod:`freewing.control.lateral`), and the turbulence has its v component. Turbulence:
    sigma (m/s, 0 = calm air), length_scale (m), seed; Dryden u, w (paper sec. IV.C) and v,
    sampled at gust_dt (s) along a northbound path, frozen field at the start airspeed.
    climate: the turbulence of the standard at altitude (MIL-F-8785C,
    :mod:`freewing.environment.turbulence_climate`) instead of a uniform field: sigma is
    sigma_w at the start altitude, which fixes the turbulence level (its exceedance
    probability there); sigma_u, sigma_v, sigma_w and the scale lengths follow that level's
    values along the altitudes of the calm-air flight of the same mission (length_scale is
    not used).
    controller: a :class:`freewing.control.StateSpaceController` (or its file's path) for
    this aircraft, flown through the whole mission with its sensors and actuators
    (:mod:`freewing.control.block`) on the channels it commands, the set-point and
    feed-forward of the schedule at every instant; the paper loops of ``control`` fly the
    channels it leaves (e.g. the alpha loop when it commands only the hinge moment).
    """

    target_g: float = 0.0
    n_pull: float = 2.0
    gamma_entry_deg: float = 45.0
    gamma_exit_deg: float | None = None
    jerk: float = 1.0
    airspeed: float = 100.0
    altitude: float = 1500.0
    control: str = "alpha+nz"
    damping_factor: float = 20.0
    level_time: float = 2.0
    recovery_time: float = 5.0
    margin: float = 0.05
    pull_out_thrust: float | None = None
    floor: float | None = None
    payload: tuple[float, float, float] = (0.0, 0.0, 0.0)
    method: str = "dopri5"
    dt: float = MISSION_DT
    rtol: float = 1e-6
    output_dt: float | None = None
    max_time: float = 240.0
    lateral: bool = True
    sigma: float = 0.0
    length_scale: float = 300.0
    seed: int = 0
    gust_dt: float = 0.01
    climate: bool = False
    aircraft: object = field(default=None, repr=False, compare=False)
    controller: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        from ..config import Aircraft
        from ..control.statespace import load_controller

        put = object.__setattr__
        put(self, "target_g", target_level(self.target_g))
        if self.aircraft is None:
            put(self, "aircraft", Aircraft.reference())
        elif not isinstance(self.aircraft, Aircraft):
            raise ConfigError(f"aircraft must be a freewing Aircraft, got {type(self.aircraft)}")
        put(self, "controller", load_controller(self.controller, self.aircraft))
        if self.controller is not None and self.control == "fixed":
            raise ConfigError(f"controller {self.controller.name!r}: flies the free wing, not "
                              f"control = 'fixed'")  # fmt: skip
        if self.method not in METHODS:
            raise ConfigError(f"method {self.method!r} is unknown: expected one of "
                              f"{', '.join(METHODS)}")  # fmt: skip
        if self.control not in CONTROLS:
            raise ConfigError(f"control {self.control!r} is unknown: expected one of "
                              f"{', '.join(CONTROLS)}")  # fmt: skip
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float | int) and not isinstance(v, bool) and not math.isfinite(v):
                raise ConfigError(f"{f.name} = {v!r} must be finite")
        from ..validation import vector

        payload = vector("payload (m, fuselage axes)", self.payload, (3,), "m")
        if float(np.abs(payload).max()) > MAX_PAYLOAD_OFFSET:
            raise ConfigError(f"payload = {self.payload!r} m: each component must be within "
                              f"+-{MAX_PAYLOAD_OFFSET:g} m of the centre of gravity")  # fmt: skip
        put(self, "payload", tuple(payload.tolist()))
        if isinstance(self.seed, bool) or int(self.seed) != self.seed or self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r} must be an integer >= 0")
        put(self, "seed", int(self.seed))

    # ------------------------------------------------------------------ derived values
    @property
    def gamma_entry(self) -> float:
        return math.radians(self.gamma_entry_deg)

    @property
    def gamma_exit(self) -> float:
        return math.radians(self.gamma_entry_deg if self.gamma_exit_deg is None
                            else self.gamma_exit_deg)  # fmt: skip

    @property
    def sample_dt(self) -> float:
        """Spacing of the integrator's samples (s): the RK4 step, or DOPRI5's output grid."""
        return float(self.dt)

    @property
    def floor_altitude(self) -> float:
        return float(self.aircraft.envelope.min_altitude if self.floor is None else self.floor)

    def replace(self, **changes) -> MissionSpec:
        return replace(self, **changes)

    def as_dict(self) -> dict:
        """The arguments, JSON-ready; the aircraft by name and content hash."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("aircraft", "controller")}  # fmt: skip
        d["payload"] = list(self.payload)
        d["aircraft"] = {"name": self.aircraft.name, "hash": self.aircraft.content_hash()}
        if self.controller is not None:  # only then: the keys of missions without stay put
            d["controller"] = {"name": self.controller.name,
                               "hash": self.controller.content_hash()}
        return d

    def check(self) -> None:
        """Raise ConfigError naming the value and the limit for input that cannot fly: a
        target outside [0, n_pull), n_pull above n_max, a floor not below the start, an entry
        angle outside (0, 90) deg or not reachable before the airspeed / q-bar / Mach / wing
        alpha limits (:func:`reachable_entry`), non-positive steps or times."""
        env = self.aircraft.envelope
        positive = ("jerk", "airspeed", "dt", "max_time", "length_scale", "gust_dt", "rtol")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"{name} = {getattr(self, name)!r} must be > 0")
        for name in ("level_time", "recovery_time", "damping_factor", "sigma"):
            if getattr(self, name) < 0.0:
                raise ConfigError(f"{name} = {getattr(self, name)!r} must be >= 0")
        if not 0.0 <= self.margin < 0.5:
            raise ConfigError(f"margin = {self.margin!r} must be within [0, 0.5)")
        if self.output_dt is not None and not self.output_dt >= self.dt:
            raise ConfigError(f"output_dt = {self.output_dt!r} s must be >= dt = {self.dt} s")
        if not 1.0 < self.n_pull <= env.max_load_factor:
            raise ConfigError(f"n_pull = {self.n_pull:g} g must be > 1 g and <= the aircraft's "
                              f"limit load factor envelope.max_load_factor = "
                              f"{env.max_load_factor:g} g")  # fmt: skip
        if not 0.0 <= self.target_g < self.n_pull:
            raise ConfigError(f"target level target_g = {self.target_g:g} g must be within "
                              f"[0, n_pull) = [0, {self.n_pull:g}) g")  # fmt: skip
        for name, v in (("gamma_entry_deg", self.gamma_entry_deg),
                        ("gamma_exit_deg", math.degrees(self.gamma_exit))):
            if not 0.0 < v < 90.0:
                raise ConfigError(f"{name} = {v:g} deg must be within (0, 90) deg")
        if not self.floor_altitude < self.altitude:
            raise ConfigError(f"altitude floor {self.floor_altitude:g} m (envelope.min_altitude"
                              f" or --floor) must be below the start altitude "
                              f"{self.altitude:g} m")  # fmt: skip
        if not -2000.0 <= self.altitude <= 20000.0:
            raise ConfigError(f"altitude = {self.altitude:g} m outside the ISA model range "
                              "-2000..20000 m")  # fmt: skip
        if self.climate:
            from ..environment.turbulence_climate import MIN_ALTITUDE

            if not self.floor_altitude >= MIN_ALTITUDE:
                raise ConfigError(f"altitude floor {self.floor_altitude:g} m is below the "
                                  f"turbulence model's range (>= {MIN_ALTITUDE:.4g} m, 10 ft)"
                                  " that climate = True flies")  # fmt: skip
        speed = max_speed(self.aircraft, self.altitude)
        if self.airspeed >= speed * (1.0 - self.margin):
            raise ConfigError(f"airspeed = {self.airspeed:g} m/s is not below the speed limit "
                              f"{speed:.4g} m/s at {self.altitude:g} m less the margin "
                              f"{self.margin:g}")  # fmt: skip
        reach = reachable_entry(self)
        if reach["gamma_max"] < self.gamma_entry:
            raise ConfigError(
                f"gamma_entry = {self.gamma_entry_deg:g} deg cannot be reached: a pull-up at "
                f"n_pull = {self.n_pull:g} g from {self.airspeed:g} m/s reaches "
                f"{reach['limit']} at gamma = {math.degrees(reach['gamma_max']):.3g} deg")


def max_speed(aircraft, altitude: float) -> float:
    """The tightest of the airspeed, q-bar and Mach limits at ``altitude`` as a true airspeed
    (m/s); inf if none is set."""
    from ..environment.atmosphere import isa_core

    env = aircraft.envelope
    rho, _, _, a = isa_core(min(max(float(altitude), -2000.0), 20000.0))
    v = [math.inf]
    if env.max_airspeed is not None:
        v.append(env.max_airspeed)
    if env.max_dynamic_pressure is not None:
        v.append(math.sqrt(2.0 * env.max_dynamic_pressure / rho))
    if env.max_mach is not None:
        v.append(env.max_mach * a)
    return float(min(v))


def reachable_entry(spec: MissionSpec, dgamma: float = 0.002) -> dict:
    """The largest flight-path angle a pull-up at n_pull reaches before a limit, from a
    point-mass model: d gamma/dt = (n - cos gamma) g / V, dV/dt = (T - D)/m - g sin gamma with
    full thrust and the drag polar D = q S (C_D0 + k C_L^2), C_L = n W / (q S) (Anderson, *Aircraft
    Performance and Design*, ch. 5), integrated in steps of gamma; full thrust lapses with
    density (:meth:`freewing.config.aero_sections.Propulsion.thrust_available`). Limits: the
    speed limits less the margin, and the wing's stall (C_L = n W / (q S) above C_L_alpha,w
    (alpha_w,max - alpha_0)). Returns {"gamma_max" rad, "limit": what stops it, "airspeed" m/s
    there}."""
    from ..aerodynamics.parameters import AERO_INDEX, aero_parameters_of
    from ..environment.atmosphere import isa_core

    ac = spec.aircraft
    ap, _ = aero_parameters_of(ac)
    S, cd0 = ap[AERO_INDEX["S"]], ap[AERO_INDEX["cd0_w"]] + ap[AERO_INDEX["cd0_b"]]
    k_ind = ap[AERO_INDEX["k_w"]]
    cl_max = ap[AERO_INDEX["CLa_w"]] * (math.radians(ac.limits.wing_alpha_deg[1])
                                        - ap[AERO_INDEX["alpha0_w"]])  # fmt: skip
    m, g, n = ac.total_mass, 9.80665, spec.n_pull
    V, h, gam = spec.airspeed, spec.altitude, 0.0
    while gam < math.pi / 2 - dgamma:
        rho = isa_core(min(max(h, -2000.0), 20000.0))[0]
        T = ac.propulsion.thrust_available(min(max(h, -2000.0), 20000.0))
        q = 0.5 * rho * V * V
        limit = None
        if n * m * g / (q * S) > cl_max:
            limit = "the wing's stall angle of attack"
        elif V >= max_speed(ac, h) * (1.0 - spec.margin):
            limit = "the airspeed / q-bar / Mach limit"
        if limit is not None:
            return {"gamma_max": gam, "limit": limit, "airspeed": V}
        rate = (n - math.cos(gam)) * g / V
        dt = dgamma / rate
        cl = n * m * g / (q * S)
        D = q * S * (cd0 + k_ind * cl * cl)
        V += ((T - D) / m - g * math.sin(gam)) * dt
        h += V * math.sin(gam) * dt
        gam += dgamma
        if V <= 0.0:
            return {"gamma_max": gam, "limit": "zero airspeed", "airspeed": 0.0}
    return {"gamma_max": math.pi / 2, "limit": "none", "airspeed": V}
