"""Stages of ``freewing reproduce`` for the free-wing concept's three claims, appended to those
of :mod:`freewing.study.stages` and cached the same way:

- ``settling``: the uncontrolled free wing and its fixed-wing twin in the zero-g and partial-g
  arcs (paper sec. IV.B, :mod:`freewing.scenarios.settling`);
- ``torque-lift``: steady n_z at constant hinge moment over the airspeed range, against the
  quasi-static hinge balance and the fixed wing at constant elevator
  (:mod:`freewing.analysis.torque_lift`);
- ``payload``: the payload's n_z spectrum in the arcs with and without the wing mode, and
  along the fuselage (:mod:`freewing.analysis.payload_spectrum`).

:func:`freewing.study.concept_results.results_tree` turns their data into the ``settling``,
``torque_lift`` and ``payload`` parts of results.json (every number with its unit).

Like the stages of :func:`freewing.study.stages.stages`, :func:`concept_stages` takes the
model ``options`` (:data:`freewing.study.stage.OPTIONS`: the hinge damping factor of the
settling runs and of the payload's free wing; none of the three runs a controller, so the alpha
measurement does not enter) and ``figures`` (False: numbers only, no figures or data files,
which is what :mod:`freewing.study.readings` runs). A stage's data is the same either way.
"""

from __future__ import annotations

import numpy as np

from ..claims.paper import CONDITIONS
from .stage import TRAJECTORY_DURATION, Stage, StageResult, rendered, resolve_options

#: Keys of each settling run's metrics kept in the results.
SETTLING_METRICS = ("settling_time_s", "quasi_steady_time_s", "tolerance_g", "late_start_s",
                    "residual_late_g", "rms_deviation_late_g", "peak_deviation_late_g",
                    "window_end_s", "window_end_reason", "min_airspeed")  # fmt: skip
FREE_ONLY = ("predicted_residual_late_g", "rms_n_z_minus_predicted_late_g")
#: Every n-th sample of the settling runs goes into data/settling.csv.
CSV_EVERY = 8
#: Band (g) about the set-point within which n_z counts as settled: the default tolerance of
#: :func:`freewing.scenarios.reduced_g_metrics`, the band of the report's trajectory claims.
BAND = 0.01
#: Payload positions of the figure and the tables: this many points along the fuselage.
N_POSITIONS = 81


def _settling(aircraft, arcs, t_final, damping_factor, tolerance, figures=True) -> StageResult:
    from ..scenarios.settling import settling_runs

    data, series, cols = {}, {}, {}
    for name, g in arcs:
        runs = settling_runs(aircraft, name, g, t_final, damping_factor, tolerance=tolerance)
        free, fixed = runs["free"], runs["fixed"]
        data[name] = {"g_level": g, "theta0": free.metrics["theta0"],
                      "damping_factor": damping_factor,
                      "preset_elevator": fixed.metrics["preset_elevator"],
                      "cases": {c: {k: r.metrics[k] for k in SETTLING_METRICS + (
                          FREE_ONLY if c == "free" else ())} for c, r in runs.items()}}
        n = min(len(free.time), len(fixed.time))
        series[name] = {"g_level": g, "time": free.time[:n], "free": free["n_z"][:n],
                        "fixed": fixed["n_z"][:n], "predicted": free.predicted_n[:n]}
        cols.update({f"{name}_{k}": series[name][k][::CSV_EVERY]
                     for k in ("free", "fixed", "predicted")})  # fmt: skip
        cols.setdefault("time", series[name]["time"][::CSV_EVERY])
    if not figures:
        return StageResult(data)
    import pandas as pd

    from ..rendering.concept_figures import settling_figure

    n = min(len(v) for v in cols.values())
    csv = pd.DataFrame({k: v[:n] for k, v in cols.items()}).to_csv(
        index=False, float_format="%.10g").encode()
    return StageResult(data, rendered({"settling": settling_figure(series, tolerance)}),
                       {"settling.csv": csv})


def _torque_lift(aircraft, reference_airspeed, altitude, tolerance, figures=True) -> StageResult:
    """The sweep over :data:`freewing.analysis.torque_lift.AIRSPEEDS` and ``G_LEVELS`` (code,
    so in the cache key through the source hash; the data records both)."""
    from ..analysis.torque_lift import AIRSPEEDS, G_LEVELS, torque_lift_sweep

    d = torque_lift_sweep(aircraft, AIRSPEEDS, G_LEVELS, reference_airspeed, altitude).as_dict()
    d["tolerance"] = tolerance
    if not figures:
        return StageResult(d)
    import pandas as pd

    from ..rendering.concept_figures import torque_lift_figure

    cols = {"airspeed": d["airspeeds"]}
    for i, g in enumerate(d["g_levels"]):
        for k in ("n_free", "n_balance", "n_fixed"):
            cols[f"{k}_{g:g}g"] = d[k][i]
    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(d, rendered({"torque_lift": torque_lift_figure(d, tolerance)}),
                       {"torque_lift.csv": csv})


def _payload(aircraft, arcs, airspeed, altitude, damping_factor, length, sigma,
             figures=True) -> StageResult:
    """``arcs``: (name, g-level) pairs, each linearized at its entry pitch
    (:func:`freewing.scenarios.reduced_g.entry_pitch`, the flight-path angle there)."""
    from ..analysis.payload_spectrum import CONFIGURATIONS, arc_models
    from ..scenarios.reduced_g import entry_pitch

    half = aircraft.body.length / 2.0
    x = np.linspace(-half, half, N_POSITIONS)
    omega = np.logspace(0.0, 2.5, 600)
    data = {"fuselage_half_length": half, "damping_factor": damping_factor, "arcs": {}}
    fig_arcs, cols = {}, {"omega": omega}
    for name, g in arcs:
        gamma = entry_pitch(g)
        am = arc_models(aircraft, g, gamma, airspeed, altitude, damping_factor, length, sigma)
        lo, hi = am.band("wing")
        confs = {}
        for c in CONFIGURATIONS:
            best = {b: am.best_position(c, b) for b in ("all", "wing")}
            inside = {b: float(np.clip(v, -half, half)) for b, v in best.items()}
            confs[c] = {
                "var_all": float(am.variance(c, 0.0)), "var_wing": float(am.variance(c, 0.0,
                                                                                     "wing")),
                "best_position_all": best["all"], "best_position_wing": best["wing"],
                "best_in_fuselage_all": inside["all"], "best_in_fuselage_wing": inside["wing"],
                "var_all_at_best": float(am.variance(c, inside["all"])),
                "var_wing_at_best": float(am.variance(c, inside["wing"], "wing")),
            }  # fmt: skip
        data["arcs"][name] = {"g_level": g, "gamma": gamma, "wing_band": (lo, hi),
                              "wing_frequency": am.wing_frequency, "configurations": confs,
                              "band_all": am.band("all")}  # fmt: skip
        if not figures:
            continue
        psd = {c: am.psd(c, 0.0, omega) for c in CONFIGURATIONS}
        fig_arcs[name] = {"omega": omega, "psd": psd, "wing_band": (lo, hi),
                          "rms_all": {c: np.sqrt(am.variance(c, x)) for c in CONFIGURATIONS},
                          "rms_wing": {c: np.sqrt(am.variance(c, x, "wing"))
                                       for c in CONFIGURATIONS}}  # fmt: skip
        cols.update({f"S_nz_{name}_{c}": v for c, v in psd.items()})
    if not figures:
        return StageResult(data)
    import pandas as pd

    from ..rendering.concept_figures import payload_figure

    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(data, rendered({"payload": payload_figure(fig_arcs, x, damping_factor)}),
                       {"payload_psd.csv": csv})


def concept_stages(options: dict | None = None, figures: bool = True) -> list[Stage]:
    """The three stages of the module docstring, at the paper's conditions, with the model
    ``options`` (None: the paper's) and ``figures`` (False: numbers only). Listing them imports
    no model code (a warm ``freewing reproduce`` loads its cache without Numba or SciPy)."""
    c = {k: v.value for k, v in CONDITIONS.items()}
    g2 = c["partial_g_level"]
    k = resolve_options(options)["damping_factor"]
    out = [
        Stage("settling", "automatic settling, free vs fixed wing (sec. IV.B)",
              {"arcs": (("zero-g", 0.0), ("partial-g", g2)), "t_final": TRAJECTORY_DURATION,
               "damping_factor": k, "tolerance": BAND}, _settling),
        Stage("torque-lift", "constant hinge moment over airspeed (sec. IV.B)",
              {"reference_airspeed": c["airspeed"], "altitude": c["altitude"],
               "tolerance": BAND}, _torque_lift),
        Stage("payload", "payload acceleration spectrum, wing mode (sec. I)",
              {"arcs": (("zero-g", 0.0), ("partial-g", g2)),
               "airspeed": c["airspeed"], "altitude": c["altitude"], "damping_factor": k,
               "length": c["gust_length"], "sigma": c["gust_sigma"]}, _payload),
    ]  # fmt: skip
    return [Stage(s.name, s.title, {**s.params, "figures": bool(figures)}, s.compute)
            for s in out]
