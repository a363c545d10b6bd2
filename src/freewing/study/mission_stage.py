"""The "Beyond the paper: the whole parabola" part of ``freewing reproduce``: whole missions
of the aircraft in calm air (every control case, the target levels), a small planning grid
and a small weather-availability campaign. :func:`mission_study` returns the data as results
leaves ``{"value", "unit"}``, the figures (PNG bytes) and no data files; the report stage
(:mod:`freewing.study.stages`) wraps it.

The published anchors the results are set beside (:data:`ANCHORS`) are quoted with their
sources in docs/mission.md.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

#: Published reduced-g times of other facilities: (facility, level, time, quality, source).
ANCHORS: tuple[tuple[str, str, str, str, str], ...] = (
    ("Airbus A310 Zero-G (Novespace)", "0 g", "22 s per parabola", "1.8 g pull-up, 47 deg",
     "Novespace / CNES, A310 Zero-G first science flight, May 2015"),
    ("large parabolic aircraft", "0 g", "about 20-25 s", "10^-2 to 10^-3 g residuals",
     "Pletser 2020, IntechOpen doi:10.5772/intechopen.93464; Messerschmid & Bertrand 1999"),
    ("Airbus A300 Zero-G", "Moon 0.16 g / Mars 0.38 g", "about 25 s / 32 s", "",
     "Pletser et al. 2012, Microgravity Sci. Technol. 24 (first Joint European Partial-g "
     "campaign)"),
    ("NASA KC-135A / C-9B", "0 g", "20-25 s", "pull-ups about 1.8-2 g",
     "NASA JSC Reduced-Gravity Program (zerog.jsc.nasa.gov)"),
    ("Northrop F-5E Tiger II", "0.05 g residual", "up to 45 s", "", "Studer et al. 2010, "
     "cited in Microgravity Sci. Technol. doi:10.1007/s12217-014-9382-0"),
)  # fmt: skip
#: Metrics of the calm-air table, with their units.
TABLE_METRICS: dict[str, str] = {
    "duration_nz_10mg_s": "s", "duration_nz_50mg_s": "s", "duration_vec_10mg_s": "s",
    "duration_vec_50mg_s": "s", "arc_rms_nz_g": "g", "arc_peak_nz_g": "g",
    "entry_transient_s": "s", "entry_peak_deviation_g": "g", "arc_duration_s": "s",
    "arc_bound_s": "s", "peak_load_g": "g", "pull_excess_g": "g", "altitude_gained_m": "m",
    "altitude_lost_m": "m", "peak_airspeed": "m/s", "peak_dynamic_pressure": "Pa",
    "peak_mach": "-",
}  # fmt: skip


def _leaf(value, unit: str) -> dict:
    if isinstance(value, float) and not math.isfinite(value):
        value = None
    return {"value": value, "unit": unit}


def _png_svg(write) -> dict:
    """{"png", "svg"} bytes of a figure that ``write(path)`` saves as path.png and path.svg
    (:mod:`freewing.scenarios.mission_figures`)."""
    with tempfile.TemporaryDirectory() as tmp:
        png = write(Path(tmp) / "f.png")
        return {"png": png.read_bytes(), "svg": png.with_suffix(".svg").read_bytes()}


def _bands(bands: dict) -> dict:
    """{band: {case: availability and P by sigma}} of a weather summary, as result leaves."""
    return {band: {c: {
        "sigma_available": _leaf(v["sigma_available"], "m/s"),
        "sigma_available_lower_bound": _leaf(v["sigma_available_lower_bound"], "m/s"),
        "by_sigma": [{"sigma": _leaf(x["sigma"], "m/s"),
                      "fraction": _leaf(x["delivered"]["fraction"], "-"),
                      "ci_low": _leaf(x["delivered"]["ci"][0], "-"),
                      "ci_high": _leaf(x["delivered"]["ci"][1], "-")}
                     for x in v["by_sigma"]]}
        for c, v in cs.items()} for band, cs in bands.items()}  # fmt: skip


def mission_study(aircraft, levels=("zero-g", "moon", "mars"), plan_speeds=(80.0, 100.0, 120.0),
                  plan_angles_deg=(30.0, 45.0, 60.0), weather_runs: int = 8,
                  weather_sigmas=(0.05, 0.25, 1.0), threshold_s: float = 10.0):
    """(data, figures, files) of the report section (module docstring)."""
    from ..campaigns.weather import WEATHER_DT, WEATHER_MAX_TIME, WeatherSpec, run_weather
    from ..scenarios.mission import CONTROLS, MissionSpec
    from ..scenarios.mission_figures import plot_mission, plot_plan
    from ..scenarios.mission_flight import fly
    from ..scenarios.mission_plan import plan

    base = MissionSpec(aircraft=aircraft)
    runs = {c: fly(base.replace(control=c)) for c in CONTROLS}
    cases = {}
    for c, r in runs.items():
        arc = next((p for p in r.phases if p["phase"] == "arc"), None)
        cases[c] = {"end_reason": r.end_reason,
                    "arc_ended_by": None if arc is None else arc["ended_by"],
                    **{k: _leaf(r.metrics[k], u) for k, u in TABLE_METRICS.items()}}
    by_level = {}
    for lev in levels:
        by_level[lev] = {}
        for c in ("alpha+nz", "fixed"):
            r = runs[c] if lev == "zero-g" else fly(base.replace(control=c, target_g=lev))
            by_level[lev][c] = {"target_g": _leaf(r.spec.target_g, "g"),
                                "end_reason": r.end_reason,
                                **{k: _leaf(r.metrics[k], "s") for k in (
                                    "duration_nz_10mg_s", "duration_nz_50mg_s",
                                    "arc_duration_s", "arc_bound_s")}}  # fmt: skip
    p = plan(base, plan_speeds, plan_angles_deg)
    best = p["best"]
    weather = WeatherSpec(mission=base.replace(method="rk4", dt=WEATHER_DT, output_dt=None,
                                               max_time=WEATHER_MAX_TIME, level_time=0.5,
                                               recovery_time=1.0),
                          sigmas=weather_sigmas, runs=weather_runs,
                          cases=("alpha+nz", "fixed"), threshold_s=threshold_s)  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        w = run_weather(weather, Path(tmp) / "weather", engine="serial")
        weather_png = w.figures[0].read_bytes()
    ws = w.summary
    data = {
        "start": {"airspeed": _leaf(base.airspeed, "m/s"), "altitude": _leaf(base.altitude, "m"),
                  "n_pull": _leaf(base.n_pull, "g"),
                  "gamma_entry": _leaf(base.gamma_entry, "rad"), "jerk": _leaf(base.jerk, "g/s"),
                  "floor": _leaf(base.floor_altitude, "m")},
        "phases": {c: [{"phase": x["phase"], "ended_by": x["ended_by"],
                        "start_s": _leaf(x["start_s"], "s"), "end_s": _leaf(x["end_s"], "s"),
                        "min_n_z": _leaf(x["min_n_z_g"], "g"),
                        "max_n_z": _leaf(x["max_n_z_g"], "g")} for x in r.metrics["phases"]]
                   for c, r in runs.items()},
        "cases": cases,
        "levels": by_level,
        "plan": {"best": None if best is None else {
            "airspeed": _leaf(best["airspeed"], "m/s"),
            "gamma_entry_deg": _leaf(best["gamma_entry_deg"], "deg"),
            "duration_nz_10mg_s": _leaf(best["duration_nz_10mg_s"], "s"),
            "bound_s": _leaf(best["bound_s"], "s")},
            "grid": _leaf(len(p["rows"]), "-"),
            "speeds": [_leaf(v, "m/s") for v in plan_speeds],
            "angles": [_leaf(v, "deg") for v in plan_angles_deg],
            "completed": _leaf(sum(bool(r["completed"]) for r in p["rows"]), "-")},
        "weather": {"runs": _leaf(ws["runs"], "-"), "threshold": _leaf(ws["threshold_s"], "s"),
                    "level": _leaf(ws["level"], "-"),
                    "bands": _bands(ws["bands"]), "vector_bands": _bands(ws["vector_bands"])},
        "anchors": [list(a) for a in ANCHORS],
    }  # fmt: skip
    figures = {
        "mission": _png_svg(lambda f: plot_mission(runs["alpha+nz"], f,
                                                   {"fixed wing": runs["fixed"]})),
        "mission_plan": _png_svg(lambda f: plot_plan(p, f)),
        "mission_weather": {"png": weather_png},
    }
    return data, figures, {}
