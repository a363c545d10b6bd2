"""Zero-g and partial-g trajectories of the paper (sec. IV.B, Figs. 7 and 8).

Set-up (paper): trim in straight level flight at 150 m/s, sea level, fuselage alpha = 0
(:func:`freewing.analysis.trim.trim`: M0, delta_e0, T0, delta_w0), then inject with
u0 = 150 m/s, w0 = 0, pitch angle theta0 and the other states of the trim (theta_w = delta_w0,
q = 0, s = 0), thrust cancelling drag at every instant, elevator held at delta_e0 (or driven by
the alpha loop about it), hinge moment held at the feed-forward M_ff = g_level M0 (plus the n_z
loop). Extra mechanical hinge damping ``damping_factor`` (20, the paper's) times the wing's
aerodynamic damping at the trim (:func:`freewing.control.with_wing_damping`) in every case.

g-levels: "zero-g" is 0 g with theta0 = pi/3; "partial-g" defaults to the paper's 0.38 g with
theta0 = pi/4. Any level 0..1 g interpolates theta0 linearly through the paper's points and level
flight at 1 g: (0, pi/3), (0.38, pi/4), (1, 0); M_ff = g_level M0 (the steady wing lift is
roughly proportional to the hinge moment, sec. IV.B).

Cases (:data:`CASES`): "none" (uncontrolled), "alpha" (alpha loop, alpha_ref = 0),
"alpha+nz" (alpha loop and n_z loop with set-point g_level); paper gains (Table 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..analysis.trim import trim
from ..config import Aircraft
from ..control import AlphaController, NzController, with_wing_damping
from ..control.block import CONTROLLER_CASE, with_block
from ..control.statespace import load_controller
from ..errors import ConfigError
from ..model import FreeWing, Inputs
from ..simulation import simulate
from .metrics import reduced_g_metrics

CASES: tuple[str, ...] = ("none", "alpha", "alpha+nz")
SCENARIOS: tuple[str, ...] = ("zero-g", "partial-g")
PAPER_G = {"zero-g": 0.0, "partial-g": 0.38}
_THETA0 = ((0.0, math.pi / 3), (0.38, math.pi / 4), (1.0, 0.0))


def entry_pitch(g_level: float) -> float:
    """theta0 (rad) for a g-level: linear through the paper's (0, pi/3), (0.38, pi/4), (1, 0)."""
    return float(np.interp(g_level, *zip(*_THETA0, strict=True)))


def scenario_g(name: str, g: float | None) -> float:
    """The g-level of a scenario name and an optional --g; ConfigError if inconsistent."""
    if name not in SCENARIOS:
        raise ConfigError(f"scenario {name!r} is unknown: expected one of {', '.join(SCENARIOS)}")
    if g is None:
        return PAPER_G[name]
    g = float(g)
    if name == "zero-g" and g != 0.0:
        raise ConfigError(f"zero-g: g must be 0 (got {g}); use 'partial-g' for other levels")
    if not (math.isfinite(g) and 0.0 <= g <= 1.0):
        raise ConfigError(f"partial-g: g = {g} must be within 0..1 (units of g0)")
    return g


@dataclass(frozen=True)
class ReducedG:
    """Everything of one set-up: g_level (g), theta0 (rad), the trim, the simulated model
    (with damping and thrust law), x0 (14,), the held inputs, and entry altitude (m)."""

    g_level: float
    theta0: float
    trim: object
    model: FreeWing
    x0: np.ndarray
    inputs: Inputs
    altitude: float
    alpha_measurement: str = "inertial"

    def controllers(self, case: str, block=None) -> tuple:
        """The controllers of a case of :data:`CASES`, or of the case
        :data:`freewing.control.block.CONTROLLER_CASE` with the state-space controller
        ``block``: the alpha + n_z loops on the channels it leaves, then the block holding
        this set-up's g-level."""
        if case == CONTROLLER_CASE:
            if block is None:
                raise ConfigError(f"control {case!r} needs a state-space controller")
            return with_block(self.controllers("alpha+nz"), block.with_set_point(self.g_level))
        if case not in CASES:
            raise ConfigError(f"control {case!r} is unknown: expected one of {', '.join(CASES)}")
        alpha = ((AlphaController(alpha_ref=0.0, measurement=self.alpha_measurement),)
                 if case != "none" else ())  # fmt: skip
        return alpha + ((NzController(nz_ref=self.g_level),) if case == "alpha+nz" else ())


def setup(name: str = "zero-g", aircraft: Aircraft | None = None, g: float | None = None,
          damping_factor: float = 20.0, payload=(0.0, 0.0, 0.0), initial_s: float = 0.0,
          airspeed: float = 150.0, altitude: float = 0.0,
          alpha_measurement: str = "inertial", aero_model: str = "quasi-steady") -> ReducedG:
    """The set-up of the module docstring; ``initial_s`` (rad/s) excites the wing mode,
    ``payload`` (m, fuselage axes from the fuselage cg) is where n_z is measured;
    ``alpha_measurement``: what the alpha controller measures (``"inertial"`` or ``"air"``,
    :class:`freewing.control.AlphaController`; the same without wind). ``aero_model``: the
    aerodynamic reading flown (:data:`freewing.aerodynamics.AERO_MODELS`; the paper's
    "quasi-steady" by default); the extra hinge damping is the paper's, from the quasi-steady
    wing's aerodynamic damping, under either (the same damper), and the unsteady reading
    starts with its lag states at their steady values."""
    g_level = scenario_g(name, g)
    ac = Aircraft.reference() if aircraft is None else aircraft
    tr = trim(FreeWing(ac, payload=payload), airspeed=airspeed, altitude=altitude, alpha=0.0)
    model = with_wing_damping(FreeWing(ac, payload=payload, thrust_cancels_drag=True),
                              damping_factor, tr.state, tr.inputs)  # fmt: skip
    theta0 = entry_pitch(g_level)
    x0 = tr.state.copy()
    x0[4] = theta0
    x0[13] = initial_s
    inputs = Inputs(elevator=tr.elevator, thrust=tr.thrust, hinge_moment=g_level * tr.hinge_moment)
    if aero_model != "quasi-steady":
        model = model.variant(aero_model=aero_model)
        x0 = model.with_steady_lags(x0, inputs)
    return ReducedG(g_level, theta0, tr, model, x0, inputs, float(altitude), alpha_measurement)


def run_scenario(name: str = "zero-g", aircraft: Aircraft | None = None, control: str = "none",
                 g: float | None = None, t_final: float = 30.0, dt: float | None = None,
                 method: str = "dopri5", tolerance: float = 0.01, gust=None, seed=None,
                 rtol: float | None = None, max_steps: int | None = None, controller=None,
                 **setup_options):
    """Fly one case of a scenario and return its SimulationResult with ``.metrics``
    (:func:`freewing.scenarios.metrics.reduced_g_metrics` plus case, scenario and the trim).
    ``setup_options``: damping_factor, payload, initial_s, airspeed, altitude,
    alpha_measurement of :func:`setup`;
    gust / seed, dt (sample spacing), method, rtol (accuracy) and max_steps as in
    :func:`freewing.simulation.simulate` (defaults: error-controlled "dopri5" at its default
    accuracy, samples every 0.01 s). control :data:`~freewing.control.block.CONTROLLER_CASE`
    flies ``controller`` (a :class:`freewing.control.StateSpaceController` or its file)."""
    sc = _cached_setup(name, aircraft, g, setup_options)
    controller = load_controller(controller, sc.model.aircraft)
    res = simulate(sc.model, sc.x0, t_final, dt=dt,
                   controllers=sc.controllers(control, controller),
                   inputs=sc.inputs, gust=gust, seed=seed, method=method, rtol=rtol,
                   max_steps=max_steps)  # fmt: skip
    res.metrics = {"scenario": name, "case": control, "theta0": sc.theta0,
                   "hinge_damping": sc.model.damping, "trim": sc.trim.as_dict(),
                   **reduced_g_metrics(res, sc.g_level, sc.altitude, sc.model, tolerance)}
    return res


_SETUPS: dict = {}


@cache
def _reference() -> Aircraft:
    """The shipped reference aircraft, parsed once per process (~2 ms a parse)."""
    return Aircraft.reference()


def _cached_setup(name, aircraft, g, options) -> ReducedG:
    """:func:`setup`, kept for the last few argument sets of this process (a set-up is a trim
    and the hinge-damping estimate, ~3 ms: as much as the flight itself). Keyed by the
    aircraft's content hash, so an edited aircraft is set up again."""
    ac = _reference() if aircraft is None else aircraft
    key = (name, ac.content_hash(), g, tuple(sorted((k, repr(v)) for k, v in options.items())))
    if key not in _SETUPS:
        if len(_SETUPS) >= 8:
            _SETUPS.clear()
        _SETUPS[key] = setup(name, ac, g, **options)
    return _SETUPS[key]


def run_cases(name: str = "zero-g", cases=CASES, controller=None, **options) -> dict:
    """{case: SimulationResult} for the cases of a scenario (options of :func:`run_scenario`);
    with ``controller`` also the case :data:`~freewing.control.block.CONTROLLER_CASE`."""
    if controller is not None:
        cases = (*cases, CONTROLLER_CASE)
    return {case: run_scenario(name, control=case, controller=controller, **options)
            for case in cases}  # fmt: skip
