"""The stages of ``freewing reproduce``: each computes one part of the paper's study and renders
its figures and time series, so that a cached stage needs nothing recomputed.

Stages (:func:`stages`), all at the paper's conditions (:data:`freewing.report.paper.CONDITIONS`):
trim (free and fixed wing), modes (free vs fixed), the elevator and the hinge-moment step
(Figs. 4, 5), the zero-g and the 0.38 g trajectory with the three control cases (Figs. 7, 8,
:mod:`freewing.scenarios`), the flight through one turbulence field (Fig. 9,
:mod:`freewing.scenarios.turbulence`) and the gust spectra and variances (Fig. 10,
:mod:`freewing.analysis.spectra`). A stage's ``compute(aircraft, **params)`` returns a
:class:`StageResult`; its ``params`` are part of its cache key.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .paper import CONDITIONS

#: Simulated time of each reduced-gravity case (s; the paper's Figs. 7, 8 span about 30 s).
TRAJECTORY_DURATION = 30.0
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
#: Frequency grid of the PSD figure and CSV (rad/s).
PSD_GRID = (-3.0, 2.5, 2000)
#: Realisations and flight time of the three-axis turbulence encounter
#: (:mod:`freewing.scenarios.three_axis`).
THREE_AXIS_SEEDS = tuple(range(1, 9))
THREE_AXIS_DURATION = 60.0


@dataclass
class StageResult:
    """data: picklable numbers and arrays; figures: name -> {"png": bytes, "svg": bytes} (the
    Fig. 9 figure comes from :func:`freewing.scenarios.turbulence.plot_gust_encounter`, PNG only);
    files: name (under ``data/``) -> bytes of a time-series or spectrum file."""

    data: dict
    figures: dict = field(default_factory=dict)
    files: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Stage:
    """One cached unit of work: ``title`` is shown in the progress display."""

    name: str
    title: str
    params: dict
    compute: Callable[..., StageResult]


def _c(key: str) -> float:
    return CONDITIONS[key].value


def _rendered(figures: dict) -> dict:
    """{name: {"png": bytes, "svg": bytes}} of matplotlib figures (closed afterwards)."""
    from .figures import save

    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, fig in figures.items():
            paths = save(fig, Path(tmp) / name, formats=("png", "svg"))
            out[name] = {p.suffix[1:]: p.read_bytes() for p in paths}
    return out


def _trim(aircraft, airspeed, altitude) -> StageResult:
    from ..analysis.study import free_and_fixed

    (_, t_free), (_, t_fixed) = free_and_fixed(aircraft, airspeed, altitude)
    return StageResult({"free": t_free.as_dict(), "fixed": t_fixed.as_dict()})


def _modes(aircraft, airspeed, altitude) -> StageResult:
    from ..analysis.study import free_and_fixed_modes
    from .figures import modes_figure

    m = free_and_fixed_modes(aircraft, airspeed, altitude)
    from ..analysis.lateral_modes import approximation_fields, free_and_fixed_approximations

    approx = free_and_fixed_approximations(aircraft, airspeed, altitude)
    return StageResult({k: [approximation_fields(mode.as_dict(), approx[k]) for mode in v]
                        for k, v in m.items()},
                       _rendered({"modes": modes_figure(m)}))  # fmt: skip


def _step_csv(responses: dict) -> bytes:
    import pandas as pd

    first = next(iter(responses.values()))
    cols = {"time": first.time}
    for kind, r in responses.items():
        for part in ("nonlinear", "linear"):
            cols.update({f"{kind}_{part}_{k}": v for k, v in getattr(r, part).items()})
    return pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()


def _step(aircraft, input, amplitude, t_final, airspeed, altitude) -> StageResult:
    from ..analysis.study import free_and_fixed, step_responses
    from .figures import step_figure
    from .modal import peak_part

    resp = step_responses(aircraft, input, amplitude, t_final, airspeed)
    models = dict(zip(("free", "fixed"), free_and_fixed(aircraft, airspeed, altitude),
                      strict=True))  # fmt: skip
    phugoid = {k: peak_part(*models[k], input, amplitude, "airspeed", r.time, "phugoid")
               for k, r in resp.items()}  # fmt: skip
    unit = "rad" if input == "elevator" else "N m"
    fig = step_figure(resp, f"{input.replace('_', '-')} step {amplitude:+g} {unit}")
    data = {"amplitude": amplitude, "t_final": t_final, "phugoid_speed_peak": phugoid,
            "agreement": {k: r.agreement() for k, r in resp.items()},
            "peak": {k: {o: float(np.max(np.abs(v))) for o, v in r.nonlinear.items()}
                     for k, r in resp.items()}}  # fmt: skip
    return StageResult(data, _rendered({f"step_{input}": fig}),
                       {f"step_{input}.csv": _step_csv(resp)})


def _trajectory(aircraft, scenario, g_level, t_final, damping_factor) -> StageResult:
    from ..scenarios import run_cases
    from ..scenarios.metrics import QUASI_STEADY_WINDOW
    from .figures import reduced_g_figure

    runs = run_cases(scenario, aircraft=aircraft, g=g_level, t_final=t_final,
                     damping_factor=damping_factor)  # fmt: skip
    files = {}
    with tempfile.TemporaryDirectory() as tmp:
        for case, r in runs.items():
            name = f"{scenario}-{case}.parquet"
            files[name] = r.to_parquet(Path(tmp) / name).read_bytes()
    metrics = {case: {k: r.metrics[k] for k in METRICS} for case, r in runs.items()}
    fig = reduced_g_figure(runs, g_level, f"{scenario} trajectory, set-point {g_level:g} g")
    return StageResult({"g_level": g_level, "t_final": t_final, "cases": metrics,
                        "quasi_steady_window": QUASI_STEADY_WINDOW},
                       _rendered({scenario: fig}), files)  # fmt: skip


def _encounter(aircraft, t_final, seed, sigma, length, airspeed, damping_factor) -> StageResult:
    from ..scenarios.turbulence import gust_encounter, plot_gust_encounter

    runs = gust_encounter(aircraft, t_final, seed, sigma, length, airspeed, damping_factor)
    files = {}
    with tempfile.TemporaryDirectory() as tmp:
        png = plot_gust_encounter(runs, Path(tmp) / "gust_encounter")[0].read_bytes()
        for case, r in runs.items():
            name = f"gust-encounter-{case}.parquet"
            files[name] = r.to_parquet(Path(tmp) / name).read_bytes()
    data = {"t_final": t_final, "seed": seed, "cases": {c: r.metrics for c, r in runs.items()}}
    return StageResult(data, {"gust_encounter": {"png": png}}, files)


def _short_periods(models_by_kind: dict) -> dict:
    from ..analysis.modes import find

    return {k: find(v, "short_period").as_dict() for k, v in models_by_kind.items()}


def _band(models, conf, gust, lo, hi) -> float:
    """n_z variance (g^2) from the PSD integrated over lo..hi rad/s."""
    from ..analysis.spectra import INTEGRATION_GRID

    w = INTEGRATION_GRID[(INTEGRATION_GRID >= lo) & (INTEGRATION_GRID <= hi)]
    return float(np.trapezoid(models.psd(conf, gust, "n_z", w), w))


def _spectra(aircraft, airspeed, altitude, damping_factor, length, sigma) -> StageResult:
    import pandas as pd

    from ..analysis import spectra
    from ..analysis.linearize import linearize
    from ..analysis.modes import modes
    from ..analysis.study import free_and_fixed
    from ..control import with_wing_damping
    from ..environment.turbulence import Dryden
    from .figures import psd_figure, transfer_figure

    turb = Dryden(length_scale=length, sigma=sigma, airspeed=airspeed)
    models = spectra.gust_models(aircraft, airspeed, altitude, damping_factor, turbulence=turb)
    (free, t_free), (fixed, t_fixed) = free_and_fixed(aircraft, airspeed, altitude)
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    sp = _short_periods({"free": modes(linearize(damped, t_free), airspeed),
                         "fixed": modes(linearize(fixed, t_fixed), airspeed)})  # fmt: skip
    w_lo, w_hi = sorted(m["natural_frequency"] for m in sp.values())
    # "low": from the PSD integral's lowest frequency to a decade under the short periods
    bands = {"low": (float(spectra.INTEGRATION_GRID[0]), w_lo / 10.0),
             "short_period": (w_lo / 2, 2 * w_hi)}
    band_var = {b: {conf: {g: _band(models, conf, g, *edges) for g in spectra.GUSTS}
                    for conf in spectra.CONFIGURATIONS} for b, edges in bands.items()}  # fmt: skip
    omega = np.logspace(*PSD_GRID)
    cols = {"omega": omega}
    for conf in spectra.CONFIGURATIONS:
        for gust in spectra.GUSTS:
            for resp in spectra.RESPONSES:
                cols[f"S_{resp}_{gust}gust_{conf}"] = models.psd(conf, gust, resp, omega)
    figs = _rendered({"psd": psd_figure(models, omega), "transfer": transfer_figure(models)})
    data = {"variances": spectra.variance_table(models), "short_period": sp, "bands": bands,
            "band_variance_nz": band_var, "delay": models.delay,
            "damping_factor": damping_factor, "length": length, "sigma": sigma}
    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(data, figs, {"psd.csv": csv})


def _three_axis(aircraft, t_final, seeds, sigma, length, airspeed, damping_factor
                ) -> StageResult:
    import pandas as pd

    from ..scenarios import three_axis as ta

    enc = ta.three_axis_encounter(aircraft, t_final, seeds, sigma, length, airspeed,
                                  damping_factor)  # fmt: skip
    lin = ta.lateral_gust_psd(aircraft, np.logspace(-3, 3, 3000), sigma, length, airspeed,
                              damping_factor)  # fmt: skip
    cols = {"omega": lin["omega"], **{f"S_{k}_vgust_{c}": lin[c][k]
                                      for c in ("free", "fixed") for k in ta.LATERAL_OUTPUTS}}
    data = {"t_final": t_final, "seeds": list(seeds), "sigma": sigma, "length": length,
            "cases": {c: v["quality"] for c, v in enc["cases"].items()},
            "linear_std": ta.linear_std(lin)}  # fmt: skip
    csv = pd.DataFrame(cols).to_csv(index=False, float_format="%.10g").encode()
    return StageResult(data, _rendered({"lateral_psd": ta.lateral_psd_figure(lin, enc)}),
                       {"lateral_psd.csv": csv})


def stages() -> list[Stage]:
    """The stages in the order they run."""
    flight = {"airspeed": _c("airspeed"), "altitude": _c("altitude")}
    step = {"t_final": _c("step_duration"), **flight}
    k = _c("damping_factor")
    return [
        Stage("trim", "trim, free and fixed wing", flight, _trim),
        Stage("modes", "modes, free vs fixed wing", flight, _modes),
        Stage("step-elevator", "elevator step (Fig. 4)",
              {"input": "elevator", "amplitude": _c("elevator_step"), **step}, _step),
        Stage("step-hinge", "hinge-moment step (Fig. 5)",
              {"input": "hinge_moment", "amplitude": _c("hinge_step"), **step}, _step),
        Stage("zero-g", "zero-g trajectory, 3 control cases (Fig. 7)",
              {"scenario": "zero-g", "g_level": 0.0, "t_final": TRAJECTORY_DURATION,
               "damping_factor": k}, _trajectory),
        Stage("partial-g", f"{_c('partial_g_level'):g} g trajectory, 3 control cases (Fig. 8)",
              {"scenario": "partial-g", "g_level": _c("partial_g_level"),
               "t_final": TRAJECTORY_DURATION, "damping_factor": k}, _trajectory),
        Stage("gust-encounter", "flight through one turbulence field (Fig. 9)",
              {"t_final": ENCOUNTER_DURATION, "seed": ENCOUNTER_SEED, "sigma": _c("gust_sigma"),
               "length": _c("gust_length"), "airspeed": _c("airspeed"), "damping_factor": k},
              _encounter),
        Stage("spectra", "gust PSDs and variances (Fig. 10)",
              {"damping_factor": k, "length": _c("gust_length"), "sigma": _c("gust_sigma"),
               **flight}, _spectra),
        Stage("three-axis", "three-axis turbulence, lateral PSDs and quality",
              {"t_final": THREE_AXIS_DURATION, "seeds": THREE_AXIS_SEEDS,
               "sigma": _c("gust_sigma"), "length": _c("gust_length"),
               "airspeed": _c("airspeed"), "damping_factor": k}, _three_axis),
    ]  # fmt: skip
