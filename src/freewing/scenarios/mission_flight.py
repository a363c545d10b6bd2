"""Setting up and flying one mission (:mod:`freewing.scenarios.mission`): the trims, the models,
the packed parameters of the compiled loop (:mod:`.mission_kernel`), and the result."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..analysis.trim import trim
from ..control import AlphaController, NzController, with_wing_damping
from ..control.controllers import CONTROLLER_STATES, pack
from ..control.nz_elevator import NzElevatorController
from ..core.rhs import OUTPUTS
from ..environment.atmosphere import isa
from ..environment.turbulence import Dryden
from ..model import STATE_NAMES, FreeWing
from . import mission_kernel as mk
from .mission import MissionSpec

#: Controller states of a mission (the paper's four, then the elevator n_z loop's integral).
MISSION_CONTROLLER_STATES: tuple[str, ...] = (*CONTROLLER_STATES, "n_z_elevator_integral")
CONTROL_NAMES: tuple[str, ...] = ("elevator", "thrust", "hinge_moment")
EXTRA_NAMES: tuple[str, ...] = ("n_ref", "phase", "dynamic_pressure", "mach")


@dataclass
class MissionResult:
    """Samples of one mission at ``time`` (n,) s: states (n, 14), controller_states (n, 5)
    (:data:`MISSION_CONTROLLER_STATES`), state_derivatives (n, 14), controls (elevator rad,
    thrust N, hinge moment N m), outputs (:data:`freewing.core.rhs.OUTPUTS`), extras (n_ref g,
    phase index, dynamic_pressure Pa, mach). phases: one dict per phase flown {"phase",
    "start_s", "end_s", "ended_by"}; end_reason: :data:`~.mission_kernel.END_REASONS`;
    metrics: :func:`freewing.scenarios.mission_metrics.mission_metrics`. ``result["n_z"]``
    returns any signal by name."""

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

    def __getitem__(self, name: str) -> np.ndarray:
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
    """Everything the compiled loop needs for one spec (built once; flying it again with
    another seed only draws new turbulence)."""

    spec: MissionSpec
    model: FreeWing
    y0: np.ndarray
    cp: np.ndarray
    fw: np.ndarray
    sp: np.ndarray
    ev: np.ndarray
    tail_delay: float
    trim: dict

    @classmethod
    def build(cls, spec: MissionSpec) -> MissionSetup:
        """Check the spec (:meth:`MissionSpec.check`), trim and pack."""
        spec.check()
        ac = spec.aircraft
        env, lim = ac.envelope, ac.limits
        plain = FreeWing(ac, payload=spec.payload)
        tr = trim(plain, airspeed=spec.airspeed, altitude=spec.altitude, alpha=0.0)
        fixed = spec.control == "fixed"
        fw = NzElevatorController().pack(ac)
        z0 = np.zeros(len(MISSION_CONTROLLER_STATES))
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
            cp = pack(ac, None, None)
            thrust_level = t1.thrust
            trim_info = {**t1.as_dict(), "elevator_per_lift_coefficient": elevator_per_cl}
        else:
            model = with_wing_damping(plain, spec.damping_factor, tr.state, tr.inputs)
            x0, inputs = tr.state, tr.inputs
            hinge_per_g, elevator_cl0, elevator_per_cl = tr.hinge_moment, tr.elevator, 0.0
            alpha = AlphaController(alpha_ref=0.0) if spec.control != "none" else None
            nz = NzController(nz_ref=1.0) if spec.control == "alpha+nz" else None
            cp = pack(ac, alpha, nz)
            thrust_level = tr.thrust
            trim_info = tr.as_dict()
        _, out = model.evaluate(x0, inputs)
        z0[1] = inputs.elevator
        z0[2] = out["n_z"]
        inf = math.inf
        ap = plain.arrays.ap
        limits = {
            "n_pull": spec.n_pull, "n_target": spec.target_g, "jerk": spec.jerk,
            "gamma_entry": spec.gamma_entry, "gamma_exit": spec.gamma_exit,
            "hinge_moment_per_g": hinge_per_g, "elevator_cl0": elevator_cl0,
            "elevator_per_cl": elevator_per_cl,
            "wing_loading": ac.total_mass * model.g / ac.wing.area,
            "thrust_pull_up": ac.propulsion.max_thrust,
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
        }  # fmt: skip
        sp = np.array([limits[k] for k in mk.SCHEDULE], float)
        ev = np.array([*np.radians(lim.fuselage_alpha_deg), *np.radians(lim.wing_alpha_deg),
                       *((-inf, inf) if fixed else np.radians(lim.theta_w_deg))])
        arm = model.arrays.ap[AERO_INDEX["downwash_arm"]]
        trim_info.update(hinge_moment_per_g=hinge_per_g, thrust_level=thrust_level)
        return cls(spec, model, np.concatenate([x0, z0]), cp, fw, sp, ev,
                   float(arm / spec.airspeed), trim_info)

    def gust_record(self, seed: int | None = None) -> np.ndarray:
        """(k, 3) NED wind (m/s) at spacing gust_dt for the whole mission: Dryden u (north,
        along the path) and w (down) at sigma, L and the start airspeed; empty in calm air."""
        s = self.spec
        if s.sigma == 0.0:
            return np.zeros((0, 3))
        turb = Dryden(length_scale=s.length_scale, sigma=s.sigma, airspeed=s.airspeed,
                      sigma_v=0.0)  # fmt: skip
        rec = turb.sample(s.max_time + 1.0, s.gust_dt, s.seed if seed is None else seed)
        return np.ascontiguousarray(rec)

    def fly(self, seed: int | None = None, start: str = "level", y0=None) -> MissionResult:
        """Fly the mission (turbulence of ``seed``, default the spec's). ``start``: "level"
        (the whole mission) or "arc" (start in the arc from ``y0`` (19,) or (14,), e.g. an
        injection state of a test)."""
        s = self.spec
        start_phase = mk.PHASES.index(start)
        y = self.y0.copy()
        if y0 is not None:
            y0 = np.asarray(y0, float)
            y[: len(y0)] = y0
        stride = 1 if s.output_dt is None else max(1, round(s.output_dt / s.dt))
        n = int(s.max_time / s.dt) // stride + 3
        T, X = np.empty(n), np.empty((n, mk.N_EXTRA))
        Y, D, C = np.empty((n, mk.N_AUG)), np.empty((n, 14)), np.empty((n, 3))
        Out = np.empty((n, len(OUTPUTS)))
        LOG = np.empty((mk.N_PHASE_LOG, 3))
        a = self.model.arrays
        kept, reason = mk.mission_run(
            y, s.dt, stride, a.rhs_args(), self.model.damping, self.model.aerodynamics,
            self.model.locked, self.model.payload, self.model.g, self.cp, self.fw, self.sp,
            self.gust_record(seed), s.gust_dt, self.tail_delay, self.ev, start_phase,
            T, Y, D, C, Out, X, LOG)  # fmt: skip
        phases = [{"phase": mk.PHASES[i], "start_s": float(LOG[i, 0]),
                   "end_s": float(LOG[i, 1]), "ended_by": mk.PHASE_REASONS[int(LOG[i, 2])]
                   if LOG[i, 2] != 9 else f"mission ended: {mk.END_REASONS[reason]}"}
                  for i in range(mk.N_PHASE_LOG) if LOG[i, 2] >= 0]  # fmt: skip
        return MissionResult(
            spec=s, time=T[:kept], states=Y[:kept, :14], controller_states=Y[:kept, 14:],
            state_derivatives=D[:kept], controls=dict(zip(CONTROL_NAMES, C[:kept].T, strict=True)),
            outputs=dict(zip(OUTPUTS, Out[:kept].T, strict=True)),
            extras=dict(zip(EXTRA_NAMES, X[:kept].T, strict=True)), phases=phases,
            end_reason=mk.END_REASONS[reason], trim=self.trim)  # fmt: skip


def fly(spec: MissionSpec | None = None, metrics: bool = True, **changes) -> MissionResult:
    """Fly one mission: ``fly(MissionSpec(...))`` or ``fly(target_g=0.38, control="fixed")``;
    with ``metrics`` the result carries :func:`~.mission_metrics.mission_metrics`."""
    from .mission_metrics import mission_metrics

    spec = MissionSpec(**changes) if spec is None else spec.replace(**changes)
    res = MissionSetup.build(spec).fly()
    if metrics:
        res.metrics = mission_metrics(res)
    return res
