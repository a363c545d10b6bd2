"""The stages of ``freewing reproduce``: each computes one part of the paper's study and renders
its figures and time series, so that a cached stage needs nothing recomputed.

Stages (:func:`stages`), all at the paper's conditions (:data:`freewing.claims.paper.CONDITIONS`):
trim (free and fixed wing), modes (free vs fixed), the elevator and the hinge-moment step
(Figs. 4, 5), the zero-g and the 0.38 g trajectory with the three control cases (Figs. 7, 8,
:mod:`freewing.scenarios`), the flight through one turbulence field (Fig. 9,
:mod:`freewing.scenarios.turbulence`) and the gust spectra and variances (Fig. 10,
:mod:`freewing.analysis.spectra`), then the free-wing concept's three (settling, constant
torque, payload: :mod:`freewing.study.concept_stages`). A stage's ``compute(aircraft,
**params)`` returns a :class:`StageResult`; its ``params`` are part of its cache key.

:func:`stages` takes the model options that are not part of the aircraft (:data:`OPTIONS`: the
hinge damping factor, what the alpha controller measures) and ``figures``: False computes only
the numbers (no figures, time series or spectra files, no Lyapunov cross-check of the
variances), which is all the verdicts read; :mod:`freewing.study.readings` runs the stages so.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..analysis.modes import PHUGOID_MODES
from ..claims.paper import CONDITIONS
from ..simulation.result import KEPT_RATE
from .stage import TRAJECTORY_DURATION, Stage, StageResult, rendered, resolve_options

#: Flight time through the turbulence field (s) and the seed of its one realisation (Fig. 9).
ENCOUNTER_DURATION = 60.0
ENCOUNTER_SEED = 1
#: The trajectory metrics reported (:func:`freewing.scenarios.reduced_g_metrics`).
METRICS = ("scenario", "case", "theta0", "hinge_damping", "g_level", "tolerance_g",
           "settling_time_s", "rms_deviation_g", "peak_deviation_g", "usable_duration_s",
           "quasi_steady_time_s", "window_end_s", "window_end_reason", "late_start_s",
           "rms_deviation_late_g", "peak_deviation_late_g", "min_airspeed", "altitude_gained_m",
           "altitude_lost_m", "end_reason", "wing_interaction_peak_g",
           "wing_interaction_rms_late_g")  # fmt: skip
#: Points of the step responses' time grid (that of :func:`freewing.analysis.step.step_response`).
STEP_POINTS = 1501
#: Frequency grid of the PSD figure and CSV (rad/s).
PSD_GRID = (-3.0, 2.5, 2000)
#: The gust frequency bands (rad/s) of the claims of sec. IV.C, as multiples of a mode's natural
#: frequency: "low", from the PSD integral's lowest frequency to LOW_BAND x the lower of the two
#: short periods (quasi-steady, a decade below); "short_period", SHORT_PERIOD_BAND x the free
#: wing's short period (where the paper's mechanism, the free wing's higher short-period
#: frequency, acts); "above_wing_mode", ABOVE_WING_MODE_BAND x the free wing's wing mode.
LOW_BAND = 0.1
SHORT_PERIOD_BAND = (0.8, 1.25)
ABOVE_WING_MODE_BAND = (1.0, 10.0)
#: Realisations and flight time of the three-axis turbulence encounter
#: (:mod:`freewing.scenarios.three_axis`).
THREE_AXIS_SEEDS = tuple(range(1, 9))
THREE_AXIS_DURATION = 60.0


def _c(key: str) -> float:
    return CONDITIONS[key].value


def _trim(aircraft, airspeed, altitude, figures=True) -> StageResult:
    from ..analysis.study import free_and_fixed

    (_, t_free), (_, t_fixed) = free_and_fixed(aircraft, airspeed, altitude)
    return StageResult({"free": t_free.as_dict(), "fixed": t_fixed.as_dict()})


def _modes(aircraft, airspeed, altitude, figures=True) -> StageResult:
    from ..analysis.lateral_modes import approximation_fields, free_and_fixed_approximations
    from ..analysis.study import free_and_fixed_modes

    m = free_and_fixed_modes(aircraft, airspeed, altitude)
    approx = free_and_fixed_approximations(aircraft, airspeed, altitude)
    data = {k: [approximation_fields(mode.as_dict(), approx[k]) for mode in v]
            for k, v in m.items()}
    if not figures:
        return StageResult(data)
    from ..rendering.figures import modes_figure

    return StageResult(data, rendered({"modes": modes_figure(m)}))


def _step_csv(responses: dict) -> bytes:
    import pandas as pd

    first = next(iter(responses.values()))
    cols = {"time": first.time}
    for kind, r in responses.items():
        for part in ("nonlinear", "linear"):
            cols.update({f"{kind}_{part}_{k}": v for k, v in getattr(r, part).items()})
    return pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()


def _step(aircraft, input, amplitude, t_final, airspeed, altitude, figures=True) -> StageResult:
    """Step responses of the free and the fixed wing (the fixed wing only for the elevator),
    with the phugoid's part of the airspeed response (modal decomposition of the linear step
    response on the figures' time grid). Numbers only (``figures`` False): the phugoid parts
    alone, from the linear model; no nonlinear simulation, so no agreement and peaks."""
    from ..analysis.study import free_and_fixed, step_responses
    from .modal import modal_parts

    models = dict(zip(("free", "fixed"), free_and_fixed(aircraft, airspeed, altitude),
                      strict=True))  # fmt: skip
    kinds = ("free",) if input == "hinge_moment" else ("free", "fixed")
    time = np.linspace(0.0, t_final, STEP_POINTS)

    def phugoid_peak(kind):
        parts = modal_parts(*models[kind], input, amplitude, "airspeed", time)
        slow = [v for k, v in parts.items() if k in PHUGOID_MODES]
        return float(np.max(np.abs(sum(slow)))) if slow else 0.0

    data = {"amplitude": amplitude, "t_final": t_final,
            "phugoid_speed_peak": {k: phugoid_peak(k) for k in kinds},
            "agreement": {}, "peak": {}}  # fmt: skip
    if not figures:
        return StageResult(data)
    from ..rendering.figures import step_figure

    resp = step_responses(aircraft, input, amplitude, t_final, airspeed)
    if tuple(resp) != kinds or not np.array_equal(resp["free"].time, time):
        raise RuntimeError("step stage: the step responses' grid is not the phugoid parts' grid")
    data["agreement"] = {k: r.agreement() for k, r in resp.items()}
    data["peak"] = {k: {o: float(np.max(np.abs(v))) for o, v in r.nonlinear.items()}
                    for k, r in resp.items()}  # fmt: skip
    unit = "rad" if input == "elevator" else "N m"
    fig = step_figure(resp, f"{input.replace('_', '-')} step {amplitude:+g} {unit}")
    return StageResult(data, rendered({f"step_{input}": fig}),
                       {f"step_{input}.csv": _step_csv(resp)})


def _trajectory(aircraft, scenario, g_level, t_final, damping_factor, alpha_measurement,
                figures=True) -> StageResult:
    from ..scenarios import run_cases
    from ..scenarios.metrics import QUASI_STEADY_WINDOW

    runs = run_cases(scenario, aircraft=aircraft, g=g_level, t_final=t_final,
                     damping_factor=damping_factor,
                     alpha_measurement=alpha_measurement)  # fmt: skip
    metrics = {case: {k: r.metrics[k] for k in METRICS} for case, r in runs.items()}
    data = {"g_level": g_level, "t_final": t_final, "cases": metrics,
            "quasi_steady_window": QUASI_STEADY_WINDOW}
    if not figures:
        return StageResult(data)
    from ..rendering.figures import reduced_g_figure

    files = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case, r in runs.items():
            name = f"{scenario}-{case}.parquet"
            files[name] = r.to_parquet(Path(tmp) / name, rate=KEPT_RATE).read_bytes()
    fig = reduced_g_figure(runs, g_level, f"{scenario} trajectory, set-point {g_level:g} g")
    return StageResult(data, rendered({scenario: fig}), files)


def _encounter(aircraft, t_final, seed, sigma, length, airspeed, damping_factor,
               alpha_measurement, figures=True) -> StageResult:
    from ..scenarios.turbulence import gust_encounter, gust_encounter_figure

    runs = gust_encounter(aircraft, t_final, seed, sigma, length, airspeed, damping_factor,
                          alpha_measurement=alpha_measurement)  # fmt: skip
    data = {"t_final": t_final, "seed": seed, "cases": {c: r.metrics for c, r in runs.items()}}
    if not figures:
        return StageResult(data)
    files = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case, r in runs.items():
            name = f"gust-encounter-{case}.parquet"
            files[name] = r.to_parquet(Path(tmp) / name, rate=KEPT_RATE).read_bytes()
    return StageResult(data, rendered({"gust_encounter": gust_encounter_figure(runs)}), files)


def _short_periods(models_by_kind: dict) -> dict:
    from ..analysis.modes import find

    return {k: find(v, "short_period").as_dict() for k, v in models_by_kind.items()}


def _wing_mode_frequency(mode_list) -> float:
    """Natural frequency of the wing mode (rad/s); the fastest oscillatory mode if none is named
    so (a heavily damped wing)."""
    named = [m for m in mode_list if m.name == "wing"]
    if not named:
        named = sorted((m for m in mode_list if m.period is not None),
                       key=lambda m: -m.natural_frequency)  # fmt: skip
    return float(named[0].natural_frequency)


def _band(models, conf, gust, lo, hi) -> float:
    """n_z variance (g^2) from the PSD integrated over lo..hi rad/s."""
    from ..analysis.spectra import INTEGRATION_GRID

    w = INTEGRATION_GRID[(INTEGRATION_GRID >= lo) & (INTEGRATION_GRID <= hi)]
    return float(np.trapezoid(models.psd(conf, gust, "n_z", w), w))


def _closed_loop_peak(models, lo: float = 1.0, hi: float = 100.0) -> dict:
    """Where the n_z loop raises the closed loop's n_z PSD most for a w gust: the frequency
    (rad/s, on a log grid over lo..hi) of the largest ratio S_nz(free+alpha+nz) /
    S_nz(free+alpha), and that ratio."""
    w = np.logspace(np.log10(lo), np.log10(hi), 2000)
    ratio = models.psd("free+alpha+nz", "w", "n_z", w) / models.psd("free+alpha", "w",
                                                                        "n_z", w)
    k = int(np.argmax(ratio))
    return {"frequency": float(w[k]), "ratio": float(ratio[k])}


def _spectra(aircraft, airspeed, altitude, damping_factor, alpha_measurement, length, sigma,
             figures=True) -> StageResult:
    from ..analysis import spectra
    from ..analysis.linearize import linearize
    from ..analysis.modes import modes
    from ..analysis.study import free_and_fixed
    from ..control import AlphaController, with_wing_damping
    from ..environment.turbulence import Dryden

    turb = Dryden(length_scale=length, sigma=sigma, airspeed=airspeed)
    models = spectra.gust_models(aircraft, airspeed, altitude, damping_factor,
                                 alpha=AlphaController(measurement=alpha_measurement),
                                 turbulence=turb)  # fmt: skip
    (free, t_free), (fixed, t_fixed) = free_and_fixed(aircraft, airspeed, altitude)
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    free_modes = modes(linearize(damped, t_free), airspeed)
    sp = _short_periods({"free": free_modes, "fixed": modes(linearize(fixed, t_fixed), airspeed)})
    w_lo = min(m["natural_frequency"] for m in sp.values())
    w_sp, w_wing = sp["free"]["natural_frequency"], _wing_mode_frequency(free_modes)
    bands = {"low": (float(spectra.INTEGRATION_GRID[0]), LOW_BAND * w_lo),
             "short_period": tuple(k * w_sp for k in SHORT_PERIOD_BAND),
             "above_wing_mode": tuple(k * w_wing for k in ABOVE_WING_MODE_BAND)}
    band_var = {b: {conf: {g: _band(models, conf, g, *edges) for g in spectra.GUSTS}
                    for conf in spectra.CONFIGURATIONS} for b, edges in bands.items()}  # fmt: skip
    data = {"short_period": sp, "wing_mode_frequency": w_wing, "bands": bands,
            "band_variance_nz": band_var, "delay": models.delay,
            "damping_factor": damping_factor, "length": length, "sigma": sigma,
            "closed_loop_peak": _closed_loop_peak(models)}
    if not figures:
        data["variances"] = [{"configuration": c, "gust": g,
                              "var_nx_psd": models.variance_psd(c, g, "n_x"),
                              "var_nz_psd": models.variance_psd(c, g, "n_z")}
                             for c in spectra.CONFIGURATIONS for g in spectra.GUSTS]
        return StageResult(data)
    import pandas as pd

    from ..rendering.figures import psd_figure, transfer_figure

    data["variances"] = spectra.variance_table(models)
    omega = np.logspace(*PSD_GRID)
    cols = {"omega": omega}
    for conf in spectra.CONFIGURATIONS:
        for gust in spectra.GUSTS:
            for resp in spectra.RESPONSES:
                cols[f"S_{resp}_{gust}gust_{conf}"] = models.psd(conf, gust, resp, omega)
    figs = rendered({"psd": psd_figure(models, omega), "transfer": transfer_figure(models)})
    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(data, figs, {"psd.csv": csv})


def _mission(aircraft, figures=True, **params) -> StageResult:
    """Beyond the paper: whole missions, planning and weather availability
    (:func:`freewing.study.mission_stage.mission_study`; always with its figures: no
    claim reads it, so the readings never run it)."""
    from .mission_stage import mission_study

    return StageResult(*mission_study(aircraft, **params))


def _availability(aircraft, figures=True, **params) -> StageResult:
    """Beyond the paper: availability over the turbulence climatology by altitude and the gust
    variances with thrust holding n_x (:func:`freewing.study.availability_stage.
    availability_study`; always with its figure: no claim reads it)."""
    from .availability_stage import availability_study

    return StageResult(*availability_study(aircraft, **params))


def _aerodynamics(aircraft, figures=True, **params) -> StageResult:
    """Beyond the paper: the quasi-steady against the unsteady aerodynamic reading (wing mode,
    sigma(n_z) in turbulence, Fig. 10's PSDs; :func:`freewing.study.aero_stage.
    aerodynamics_study`; always with its figure: no claim reads it)."""
    from .aero_stage import aerodynamics_study

    return StageResult(*aerodynamics_study(aircraft, **params))


def _control(aircraft, figures=True, **params) -> StageResult:
    """Beyond the paper: the controller designs against the physical bound, linear
    (:func:`freewing.study.control_stage.control_study`; always with its figure)."""
    from .control_stage import control_study

    return StageResult(*control_study(aircraft, **params))


def _three_axis(aircraft, t_final, seeds, sigma, length, airspeed, damping_factor,
                figures=True) -> StageResult:
    """Three-axis turbulence (:mod:`freewing.scenarios.three_axis`): quality over the
    realisations, lateral gust PSDs from linear theory; the figure and CSV only with
    ``figures``."""
    from ..scenarios import three_axis as ta

    enc = ta.three_axis_encounter(aircraft, t_final, seeds, sigma, length, airspeed,
                                  damping_factor)  # fmt: skip
    lin = ta.lateral_gust_psd(aircraft, np.logspace(-3, 3, 3000), sigma, length, airspeed,
                              damping_factor)  # fmt: skip
    data = {"t_final": t_final, "seeds": list(seeds), "sigma": sigma, "length": length,
            "cases": {c: v["quality"] for c, v in enc["cases"].items()},
            "linear_std": ta.linear_std(lin)}  # fmt: skip
    if not figures:
        return StageResult(data)
    import pandas as pd

    cols = {"omega": lin["omega"], **{f"S_{k}_vgust_{c}": lin[c][k]
                                      for c in ("free", "fixed") for k in ta.LATERAL_OUTPUTS}}
    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(data, rendered({"lateral_psd": ta.lateral_psd_figure(lin, enc)}),
                       {"lateral_psd.csv": csv})


def stages(options: dict | None = None, figures: bool = True) -> list[Stage]:
    """The stages in the order they run, with the model ``options`` (:data:`OPTIONS`; None:
    the paper's) and ``figures`` (False: numbers only); the free-wing concept's stages
    (:func:`freewing.study.concept_stages.concept_stages`) last."""
    from .concept_stages import concept_stages

    o = resolve_options(options)
    flight = {"airspeed": _c("airspeed"), "altitude": _c("altitude")}
    step = {"t_final": _c("step_duration"), **flight}
    k = {"damping_factor": o["damping_factor"], "alpha_measurement": o["alpha_measurement"]}
    out = [
        Stage("trim", "trim, free and fixed wing", flight, _trim),
        Stage("modes", "modes, free vs fixed wing", flight, _modes),
        Stage("step-elevator", "elevator step (Fig. 4)",
              {"input": "elevator", "amplitude": _c("elevator_step"), **step}, _step),
        Stage("step-hinge", "hinge-moment step (Fig. 5)",
              {"input": "hinge_moment", "amplitude": _c("hinge_step"), **step}, _step),
        Stage("zero-g", "zero-g trajectory, 3 control cases (Fig. 7)",
              {"scenario": "zero-g", "g_level": 0.0, "t_final": TRAJECTORY_DURATION, **k},
              _trajectory),
        Stage("partial-g", f"{_c('partial_g_level'):g} g trajectory, 3 control cases (Fig. 8)",
              {"scenario": "partial-g", "g_level": _c("partial_g_level"),
               "t_final": TRAJECTORY_DURATION, **k}, _trajectory),
        Stage("gust-encounter", "flight through one turbulence field (Fig. 9)",
              {"t_final": ENCOUNTER_DURATION, "seed": ENCOUNTER_SEED, "sigma": _c("gust_sigma"),
               "length": _c("gust_length"), "airspeed": _c("airspeed"), **k}, _encounter),
        Stage("spectra", "gust PSDs and variances (Fig. 10)",
              {"length": _c("gust_length"), "sigma": _c("gust_sigma"), **k, **flight},
              _spectra),
        Stage("three-axis", "three-axis turbulence, lateral PSDs and quality",
              {"t_final": THREE_AXIS_DURATION, "seeds": THREE_AXIS_SEEDS,
               "sigma": _c("gust_sigma"), "length": _c("gust_length"),
               "airspeed": _c("airspeed"), "damping_factor": o["damping_factor"]}, _three_axis),
        Stage("mission", "beyond the paper: the whole parabola, planning, weather",
              {"plan_speeds": (90.0, 110.0), "plan_angles_deg": (40.0, 60.0),
               "weather_runs": 6, "weather_sigmas": (0.05, 0.25, 1.0)}, _mission),
        Stage("availability", "beyond the paper: availability by altitude, thrust holding n_x",
              {"altitudes": (1000.0, 4000.0, 8000.0), "runs": 4}, _availability),
        Stage("aerodynamics", "beyond the paper: quasi-steady against unsteady aerodynamics",
              {"airspeed": 150.0}, _aerodynamics),
        Stage("control", "beyond the paper: controller designs against the bound (linear)",
              {"airspeed": 150.0, "load_factor": 1.0}, _control),
    ]  # fmt: skip
    return [Stage(s.name, s.title, {**s.params, "figures": bool(figures)}, s.compute)
            for s in out] + concept_stages(options, figures)
