"""Setting up and flying one mission (:mod:`freewing.scenarios.mission`): the trims, the models,
the packed schedule of the manoeuvre (:mod:`freewing.simulation.maneuver`), the run on the
toolkit's closed loop and integrators (:func:`freewing.simulation.simulate.integrate`:
error-controlled DOPRI5 or fixed-step RK4, both with the elevator servo integrated exactly),
and the result."""

from __future__ import annotations

import dataclasses
import hashlib
import math
from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..analysis.trim import trim
from ..control import AlphaController, NzController, with_wing_damping
from ..control.block import with_block
from ..control.lateral import SideForceController, WingsLevelController
from ..control.nz_elevator import NzElevatorController
from ..core.rhs import OUTPUTS
from ..environment.atmosphere import isa
from ..environment.turbulence import Dryden
from ..model import STATE_NAMES, FreeWing
from ..simulation import loop
from ..simulation import maneuver as mv
from ..simulation.events import EndConditions
from ..simulation.result import CONTROL_NAMES, CONTROLLER_STATE_NAMES
from ..simulation.simulate import integrate, prepare
from ..simulation.stability import Stability, judge, start_eigenvalues
from .mission import MissionSpec

#: Controller states of a mission: those of every simulation
#: (:data:`freewing.simulation.result.CONTROLLER_STATE_NAMES`).
MISSION_CONTROLLER_STATES: tuple[str, ...] = CONTROLLER_STATE_NAMES
EXTRA_NAMES: tuple[str, ...] = mv.EXTRA_NAMES
#: How a run of the integrator that is not the schedule's own end maps to an end reason.
_INTEGRATOR_END = {0: "duration limit", loop.NONFINITE: "non-finite",
                   loop.ATMOSPHERE: "atmosphere", loop.AIRSPEED: "airspeed too low",
                   loop.BUDGET: "step budget", loop.STEP_SIZE: "step size"}  # fmt: skip


#: Field profiles of climate missions (:meth:`MissionSetup.gust_record`) by sigma, start,
#: airspeed, steps and calm altitude profile: the runs of one sigma share it.
_PROFILES: dict = {}


@dataclass
class MissionResult:
    """Samples of one mission at ``time`` (n,) s: states (n, 14), controller_states (n, 9)
    (:data:`MISSION_CONTROLLER_STATES`), state_derivatives (n, 14), controls (elevator rad,
    thrust N, hinge moment N m, aileron, rudder rad), outputs (:data:`freewing.core.rhs.
    OUTPUTS`), extras (n_ref g, phase index, dynamic_pressure Pa, mach). phases: one dict per
    phase flown {"phase", "start_s", "end_s", "ended_by"}; end_reason:
    :data:`freewing.simulation.maneuver.END_REASONS`, or the integrator's end ("duration
    limit" at max_time, "non-finite", "atmosphere", "airspeed too low", "step budget", "step
    size");
    metrics: :func:`freewing.scenarios.mission_metrics.mission_metrics`; stability: a
    :class:`freewing.simulation.stability.Stability` (the closed loop of the level flight
    linearized at the start; diverged if the state blew up). ``result["n_z"]`` returns the
    time or any signal by name."""

    spec: MissionSpec
    time: np.ndarray
    states: np.ndarray
    controller_states: np.ndarray
    state_derivatives: np.ndarray
    controls: dict
    outputs: dict
    extras: dict
    phases: list
    end_reason: str
    trim: dict
    metrics: dict = field(default_factory=dict)
    stability: Stability | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        for group in (self.outputs, self.controls, self.extras):
            if name in group:
                return group[name]
        if name in STATE_NAMES:
            return self.states[:, STATE_NAMES.index(name)]
        if name in MISSION_CONTROLLER_STATES:
            return self.controller_states[:, MISSION_CONTROLLER_STATES.index(name)]
        if name == "distance":
            return self.states[:, 0]
        raise KeyError(f"{name!r} is not a state, controller state, control or output")

    @property
    def completed(self) -> bool:
        return self.end_reason == "completed"


@dataclass(frozen=True)
class MissionSetup:
    """Everything one spec needs (built once; flying it again with another seed only draws
    new turbulence): the model, its initial augmented state y0 (:data:`freewing.simulation.
    loop.N_AUG`,), held inputs, controllers, the fixed-wing elevator loop's parameters ``fw``
    (empty for the free wing), the schedule parameters ``sp`` (:data:`freewing.simulation.
    maneuver.SCHEDULE`), the tail delay and the trim."""

    spec: MissionSpec
    model: FreeWing
    y0: np.ndarray
    inputs: object
    controllers: tuple
    fw: np.ndarray
    sp: np.ndarray
    tail_delay: float
    trim: dict
    #: (times s, altitudes m) of the calm-air flight (``spec.climate``: the turbulence follows
    #: the standard's field of these altitudes), else None.
    altitude_profile: tuple | None = None

    @classmethod
    def build(cls, spec: MissionSpec) -> MissionSetup:
        """Check the spec (:meth:`MissionSpec.check`), trim and pack."""
        spec.check()
        ac = spec.aircraft
        env, lim = ac.envelope, ac.limits
        plain = FreeWing(ac, payload=spec.payload)
        tr = trim(plain, airspeed=spec.airspeed, altitude=spec.altitude, alpha=0.0)
        fixed = spec.control == "fixed"
        lateral = (SideForceController(), WingsLevelController()) if spec.lateral else ()
        if fixed:
            model = plain.fixed_wing(tr.wing_deflection)
            t1 = trim(model, airspeed=spec.airspeed, altitude=spec.altitude)
            t2 = trim(model, airspeed=spec.airspeed, altitude=spec.altitude, load_factor=2.0)
            x0, inputs = t1.state, t1.inputs
            # elevator feed-forward linear in the lift coefficient C_L = n W / (q S) the
            # set-point needs at the instant's q-bar, through the trims at 1 g and 2 g
            q0 = 0.5 * isa(spec.altitude)[0] * spec.airspeed**2 * ac.wing.area
            cl1, cl2 = ac.total_mass * model.g / q0, 2.0 * ac.total_mass * model.g / q0
            elevator_per_cl = (t2.elevator - t1.elevator) / (cl2 - cl1)
            hinge_per_g, elevator_cl0 = 0.0, t1.elevator - elevator_per_cl * cl1
            controllers = lateral
            fw = NzElevatorController().pack(ac)
            thrust_level = t1.thrust
            trim_info = {**t1.as_dict(), "elevator_per_lift_coefficient": elevator_per_cl}
        else:
            model = with_wing_damping(plain, spec.damping_factor, tr.state, tr.inputs)
            x0, inputs = tr.state, tr.inputs
            hinge_per_g, elevator_cl0, elevator_per_cl = tr.hinge_moment, tr.elevator, 0.0
            controllers = lateral
            if spec.control != "none":
                controllers += (AlphaController(alpha_ref=0.0),)
            if spec.control == "alpha+nz":
                controllers += (NzController(nz_ref=1.0),)
            if spec.controller is not None:
                controllers = with_block(controllers, spec.controller)
            fw = np.zeros(0)
            thrust_level = tr.thrust
            trim_info = tr.as_dict()
        _, out = model.evaluate(x0, inputs)
        y0 = np.zeros(loop.N_AUG)
        y0[:14] = x0
        y0[loop.SERVO] = inputs.elevator
        y0[16] = out["n_z"]
        y0[loop.LATERAL0] = out["n_y"]
        inf = math.inf
        ap = plain.arrays.ap
        limits = {
            "n_pull": spec.n_pull, "n_target": spec.target_g, "jerk": spec.jerk,
            "gamma_entry": spec.gamma_entry, "gamma_exit": spec.gamma_exit,
            "hinge_moment_per_g": hinge_per_g, "elevator_cl0": elevator_cl0,
            "elevator_per_cl": elevator_per_cl,
            "wing_loading": ac.total_mass * model.g / ac.wing.area,
            "thrust_pull_up": ac.propulsion.thrust_available(spec.altitude),
            "thrust_level": thrust_level,
            "thrust_pull_out": 0.0 if spec.pull_out_thrust is None else spec.pull_out_thrust,
            "level_time": spec.level_time, "recovery_time": spec.recovery_time,
            "floor": spec.floor_altitude,
            "max_airspeed": inf if env.max_airspeed is None else env.max_airspeed,
            "max_dynamic_pressure": (inf if env.max_dynamic_pressure is None
                                     else env.max_dynamic_pressure),
            "max_mach": inf if env.max_mach is None else env.max_mach,
            "margin": spec.margin, "fixed_wing": 1.0 if fixed else 0.0,
            "max_time": spec.max_time, "max_load_factor": env.max_load_factor,
            "drag_cd0": ap[AERO_INDEX["cd0_w"]] + ap[AERO_INDEX["cd0_b"]],
            "drag_k": ap[AERO_INDEX["k_w"]], "area_over_mass": ac.wing.area / ac.total_mass,
            "mass": ac.total_mass,
            "predict_every": max(1, round(mv.PREDICT_INTERVAL / spec.sample_dt)),
        }  # fmt: skip
        for name, (lo, hi) in (("alpha", np.radians(lim.fuselage_alpha_deg)),
                               ("wing_alpha", np.radians(lim.wing_alpha_deg)),
                               ("theta_w", (-inf, inf) if fixed else np.radians(
                                   lim.theta_w_deg))):  # fmt: skip
            limits[f"{name}_min"], limits[f"{name}_max"] = float(lo), float(hi)
        sp = np.array([limits[k] for k in mv.SCHEDULE], float)
        arm = model.arrays.ap[AERO_INDEX["downwash_arm"]]
        trim_info.update(hinge_moment_per_g=hinge_per_g, thrust_level=thrust_level)
        setup = cls(spec, model, y0, inputs, controllers, fw, sp, float(arm / spec.airspeed),
                    trim_info)  # fmt: skip
        if not spec.climate:
            return setup
        calm = dataclasses.replace(setup, spec=spec.replace(sigma=0.0)).fly()
        return dataclasses.replace(setup, altitude_profile=(calm.time, calm["altitude"]))

    def gust_record(self, seed: int | None = None) -> np.ndarray:
        """(k, 3) NED wind (m/s) at spacing gust_dt for the whole mission: Dryden u (north,
        along the path), v (east; with ``spec.lateral``, else none) and w (down) at sigma, L
        and the start airspeed; empty in calm air."""
        s = self.spec
        if s.sigma == 0.0:
            return np.zeros((0, 3))
        seed = s.seed if seed is None else seed
        if s.climate:
            return self._climate_record(seed)
        turb = Dryden(length_scale=s.length_scale, sigma=s.sigma, airspeed=s.airspeed,
                      sigma_v=s.sigma if s.lateral else 0.0)  # fmt: skip
        rec = turb.sample(s.max_time + 1.0, s.gust_dt, seed)
        return np.ascontiguousarray(rec)

    def _climate_record(self, seed) -> np.ndarray:
        """The standard's field at the altitudes of the calm flight (``spec.climate``): the
        level whose sigma_w at the start is ``spec.sigma``
        (:func:`freewing.environment.turbulence_climate.field_along`); after the calm
        flight's end its last altitude."""
        from ..environment.turbulence_climate import exceedance_probability, field_profile

        s = self.spec
        key = (s.sigma, s.altitude, s.airspeed, s.gust_dt, s.max_time,
               hashlib.sha256(self.altitude_profile[1].tobytes()).hexdigest())  # fmt: skip
        profile = _PROFILES.get(key)
        if profile is None:
            if len(_PROFILES) >= 64:
                _PROFILES.clear()
            level = exceedance_probability(s.sigma, s.altitude)
            t = Dryden.sample_times(s.max_time + 1.0, s.gust_dt)
            h = np.interp(t, *self.altitude_profile)
            profile = _PROFILES[key] = field_profile(h, level, s.airspeed, s.gust_dt)
        rec = profile.record(seed)
        if not s.lateral:
            rec[:, 1] = 0.0
        return np.ascontiguousarray(rec)

    def preflight(self) -> None:
        """Set up (but do not fly) the mission in calm air: a state-space controller that is
        unstable in the loop at the start is refused here
        (:class:`freewing.control.ControllerUnstableError`)."""
        s = self.spec
        prepare(self.model, self.y0[:14], s.max_time, s.sample_dt, self.controllers,
                self.inputs, None, None, s.gust_dt, self.tail_delay, s.method,
                maneuver=(self.fw, self.sp, mv.initial_state(self.sp, 0)))  # fmt: skip

    def fly(self, seed: int | None = None, start: str = "level", y0=None) -> MissionResult:
        """Fly the mission (turbulence of ``seed``, default the spec's). ``start``: "level"
        (the whole mission) or "arc" (start in the arc from ``y0`` (14,) or longer, e.g. an
        injection state of a test)."""
        s = self.spec
        phase = mv.PHASES.index(start)
        y = self.y0.copy()
        if y0 is not None:
            y0 = np.asarray(y0, float)
            y[: min(len(y0), y.size)] = y0[: y.size]
        off = EndConditions(floor=-math.inf, min_airspeed=0.0, attitude_limits=False)
        record = self.gust_record(seed)
        run = prepare(self.model, y[:14], s.max_time, s.sample_dt, self.controllers,
                      self.inputs, record if len(record) else None, None, s.gust_dt,
                      self.tail_delay,
                      s.method, off, maneuver=(self.fw, self.sp, mv.initial_state(self.sp,
                                                                               phase)))
        y = np.concatenate([y, run.y0[y.size:]])  # the block's states (if any) from prepare
        if y0 is not None and len(y0) > self.y0.size:
            y[self.y0.size:len(y0)] = y0[self.y0.size:]
        run = run._replace(y0=y)
        start = start_eigenvalues(y, run.cfg)  # before the schedule changes cfg
        n = run.n_steps + 1
        X = np.full((n, mv.N_EXTRA), math.nan)
        LOG = np.full((mv.N_PHASES, 3), math.nan)
        LOG[:, 2] = -1.0
        T, Y, D, C, Out, reason, _ = integrate(run, s.method, s.rtol, None, True, X, LOG)
        sched = run.cfg[15]
        kept = len(T)
        if reason == loop.MANEUVER:
            end = mv.END_REASONS[int(sched[7])]
        else:
            end = _INTEGRATOR_END.get(int(reason), "non-finite")
            ph = int(sched[6])
            LOG[ph, 1] = T[-1] if kept else 0.0
            LOG[ph, 2] = 9
        k = 1 if s.output_dt is None else max(1, round(s.output_dt / s.sample_dt))
        idx = np.unique(np.r_[np.arange(0, kept, k), kept - 1]) if kept else np.arange(0)
        phases = [{"phase": mv.PHASES[i], "start_s": float(LOG[i, 0]),
                   "end_s": float(LOG[i, 1]), "ended_by": mv.PHASE_REASONS[int(LOG[i, 2])]
                   if LOG[i, 2] != 9 else f"mission ended: {end}"}
                  for i in range(mv.N_PHASES) if LOG[i, 2] >= 0]  # fmt: skip
        return MissionResult(
            spec=s, time=T[idx], states=Y[idx, :14], controller_states=Y[idx, 14:],
            state_derivatives=D[idx], controls=dict(zip(CONTROL_NAMES, C[idx].T, strict=True)),
            outputs=dict(zip(OUTPUTS, Out[idx].T, strict=True)),
            extras=dict(zip(EXTRA_NAMES, X[idx].T, strict=True)), phases=phases,
            end_reason=end, trim=self.trim,
            stability=judge(start, end, float(T[-1]) if kept else 0.0,
                            float(T[-1]) if kept else s.max_time))  # fmt: skip


def fly(spec: MissionSpec | None = None, metrics: bool = True, **changes) -> MissionResult:
    """Fly one mission: ``fly(MissionSpec(...))`` or ``fly(target_g=0.38, control="fixed")``;
    with ``metrics`` the result carries :func:`~.mission_metrics.mission_metrics`."""
    from .mission_metrics import mission_metrics

    spec = MissionSpec(**changes) if spec is None else spec.replace(**changes)
    res = MissionSetup.build(spec).fly()
    if metrics:
        res.metrics = mission_metrics(res)
    return res
