"""Automatic settling without controllers (paper sec. IV.B, Figs. 7a, 8a), and its fixed-wing
contrast.

The paper injects the free wing "deliberately" untrimmed into the zero-g arc "to show
automatic settling into the zero-g flight condition", and at 0.38 g "again we see an
automatic settling to the desired g setpoint". Flown here (:func:`settling_runs`):

- ``free``: the uncontrolled case of :func:`freewing.scenarios.run_scenario` (elevator held at
  delta_e0, hinge moment held at g_level M0, thrust cancelling drag, x20 hinge damping);
- ``fixed``: the same aircraft with the wing locked at delta_w0, injected in the same state
  (u0, theta0, alpha = 0, q = 0), thrust cancelling drag, and its only lift command, the
  elevator, held at the value that gives the set-point in steady flight at the entry
  airspeed (:func:`preset_elevator`): the fixed wing's equivalent of the feed-forward
  g_level M0. (At delta_e0 the locked wing would simply keep its lift near 1 g.)

Each run gets the metrics of :func:`freewing.scenarios.metrics.reduced_g_metrics` (settling
within +-tolerance of the set-point, RMS and peak from 5 s) plus ``residual_late_g``: the mean
of n_z - set-point from ``late_start_s`` to the end of the usable window, the level the run
settles to; and for the free wing ``predicted_residual_late_g``, the same mean of the n that
the quasi-static hinge balance predicts from the run's own airspeed, alpha and pitch rate
(:func:`freewing.analysis.torque_lift.along_run`), with the RMS of n_z minus that prediction.
"""

from __future__ import annotations

import numpy as np

from ..analysis.torque_lift import HingeBalance, along_run
from ..analysis.trim import trim
from ..model import FreeWing, Inputs
from ..simulation import DEFAULT_DT, simulate
from .metrics import reduced_g_metrics, window_end
from .reduced_g import run_scenario, setup

SETTLING_CASES = ("free", "fixed")


def preset_elevator(aircraft, wing_deflection: float, g_level: float, airspeed: float = 150.0,
                    altitude: float = 0.0) -> float:
    """Elevator (rad) of the wing locked at ``wing_deflection`` in steady flight at ``airspeed``
    with load factor ``g_level`` (level at that instant, gamma = 0; alpha free)."""
    fixed = FreeWing(aircraft, locked_theta_w=wing_deflection)
    return trim(fixed, airspeed=airspeed, altitude=altitude, alpha=None,
                load_factor=g_level).elevator  # fmt: skip


def _late(result, metrics: dict, altitude: float):
    """Boolean mask of the samples from late_start to the end of the usable window."""
    k_end, _ = window_end(result, altitude)
    t = result.time
    return (t >= metrics["late_start_s"]) & (np.arange(len(t)) <= k_end)


def settling_runs(aircraft, name: str = "zero-g", g: float | None = None,
                  t_final: float = 30.0, damping_factor: float = 20.0, dt: float = DEFAULT_DT,
                  tolerance: float = 0.01) -> dict:
    """{"free": SimulationResult, "fixed": SimulationResult} of the module docstring, each
    with ``.metrics``; the free run also carries ``.predicted_n`` (the hinge balance's n)."""
    sc = setup(name, aircraft, g, damping_factor=damping_factor)
    free = run_scenario(name, aircraft, control="none", g=g, t_final=t_final, dt=dt,
                        tolerance=tolerance, damping_factor=damping_factor)  # fmt: skip
    dw = sc.trim.wing_deflection
    locked = FreeWing(aircraft, locked_theta_w=dw, thrust_cancels_drag=True)
    de = preset_elevator(aircraft, dw, sc.g_level, sc.trim.airspeed, sc.altitude)
    fixed = simulate(locked, locked.state(sc.x0), t_final, dt=dt,
                     inputs=Inputs(elevator=de, thrust=sc.inputs.thrust))  # fmt: skip
    fixed.metrics = {"scenario": name, "case": "fixed", "theta0": sc.theta0,
                     "preset_elevator": de,
                     **reduced_g_metrics(fixed, sc.g_level, sc.altitude, locked, tolerance)}
    pred = along_run(HingeBalance.of(aircraft, g=locked.g), free)
    for res in (free, fixed):
        late = _late(res, res.metrics, sc.altitude)
        res.metrics["residual_late_g"] = float(np.mean(res["n_z"][late] - sc.g_level))
    late = _late(free, free.metrics, sc.altitude)
    free.metrics["predicted_residual_late_g"] = float(np.mean(pred[late] - sc.g_level))
    free.metrics["rms_n_z_minus_predicted_late_g"] = float(
        np.sqrt(np.mean((free["n_z"][late] - pred[late]) ** 2)))
    free.predicted_n = pred
    return {"free": free, "fixed": fixed}
