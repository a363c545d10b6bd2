"""Weather availability of the facility: Monte Carlo of the whole mission in Dryden turbulence
(u, v and w: the paper's u and w, sec. IV.C, and the side gust with the lateral loops of
:mod:`freewing.control.lateral` flying, as ``MissionSpec.lateral`` sets) over a range of
intensities sigma, for the free wing in its three control cases and the fixed-wing twin.

A run i has the integer seed ``SeedSequence(seed).spawn(runs)[i]`` (as
:meth:`freewing.campaigns.CampaignSpec.seeds`); every case and every sigma of run i flies the
same noise draws, so the field of run i at sigma is sigma times one unit field (the Dryden
filters are linear in sigma): the cases are compared in the same air and P(sigma) is a smooth
function of sigma within one campaign (common random numbers).

A run *delivers* when the mission completes (no hard limit crossed) with at least
``threshold_s`` s of consecutive payload n_z within +-0.01 g (and, reported beside,
+-0.05 g) of the target (:func:`freewing.scenarios.mission_metrics.mission_metrics`); the
headline band is ``tolerance``. The same is reported for the three-axis quality: the
magnitude of the whole specific-force error |(n_x, n_y, n_z - n_t)| within the band
(``vector_bands``). The campaign's missions fly a shorter level start (0.5 s) and
recovery (1 s) than a single mission: the turbulence-sensitive part is the same.

Per band, case and sigma: the fraction delivering with its Clopper-Pearson interval
(:func:`freewing.campaigns.stats.proportion_interval`), the mean times within the bands with
their t-intervals; per band and case the weather availability: the largest sigma of the grid
up to which the estimate stays >= ``level`` (default 0.95), the same for the interval's lower
bound (the value one can promise), and the sigma where the estimate crosses ``level`` by
linear interpolation.

Runs go through the campaign engines (:func:`freewing.campaigns.make_engine`: serial, process
pool or Dask) in tasks of ``batch`` runs and are stored as Parquet chunks in a folder
(:mod:`.weather_store`), so an interrupted campaign resumes where it stopped and gives the same
numbers as an uninterrupted one.
"""

from __future__ import annotations

import json
import math
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FreewingError
from ..validation import MAX_RUNS
from .stats import mean_interval, proportion_interval
from .weather_spec import (  # noqa: F401  (the campaign's arguments, importable from here)
    DEFAULT_SIGMAS,
    KEY,
    METRICS,
    MISSION_WORK_S,
    WEATHER_DT,
    WEATHER_MAX_TIME,
    WeatherItem,
    WeatherSpec,
    campaign_mission,
)

# ------------------------------------------------------------------------ flying (workers)
_SETUPS: dict = {}


def _setup(spec: WeatherSpec, case: str):
    from ..scenarios.mission_flight import MissionSetup

    key = (spec.key(), case)
    if key not in _SETUPS:
        if len(_SETUPS) > 16:
            _SETUPS.clear()
        _SETUPS[key] = MissionSetup.build(spec.mission_of(case, 0.0, 0))
    return _SETUPS[key]


def fly_item(spec: WeatherSpec, item: WeatherItem) -> dict:
    """One row: the item, sigma, end reason, :data:`METRICS`, wall and CPU time (s), worker;
    on an exception the error instead (the other runs go on)."""
    import dataclasses

    from ..scenarios.mission_metrics import mission_metrics

    t0, c0 = time.perf_counter(), time.process_time()
    sigma = spec.sigmas[item.sigma_index]
    row = {"sigma_index": item.sigma_index, "sigma": sigma, "run": item.run,
           "seed": item.seed, "case": item.case, "error": None}  # fmt: skip
    try:
        base = _setup(spec, item.case)
        setup = dataclasses.replace(base, spec=base.spec.replace(sigma=sigma, seed=item.seed))
        res = setup.fly()
        m = mission_metrics(res)
        row.update(end_reason=res.end_reason, **{k: m[k] for k in METRICS})
    except Exception as exc:  # recorded with its seed
        row["error"] = f"{type(exc).__name__}: {exc}"
    row["wall_s"] = time.perf_counter() - t0
    row["cpu_s"] = time.process_time() - c0
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return row


def fly_items(spec: WeatherSpec, items, code: dict | None = None) -> list[dict]:
    """Rows of ``items`` (a worker task). ``code``: the coordinator's code version; a worker
    running other code refuses the task."""
    from .spec import code_version

    if code is not None and code != code_version():
        raise FreewingError(f"worker {socket.gethostname()}:{os.getpid()} runs freewing code "
                            f"{code_version()}, the campaign {code}: install the same code")
    return [fly_item(spec, WeatherItem(*it)) for it in items]


# ------------------------------------------------------------------------ running
@dataclass
class WeatherResult:
    """folder, spec, rows (DataFrame), computed (by this call), complete, interrupted (by a
    signal), summary (None unless complete), figures, timing {"engine", "workers", "wall_s"}."""

    folder: Path
    spec: WeatherSpec
    rows: object
    computed: int
    complete: bool
    interrupted: bool = False
    summary: dict | None = None
    figures: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)


def run_weather(spec: WeatherSpec, out, engine="auto", workers: int | None = None,
                scheduler: str | None = None, batch: int = 8, flush_seconds: float = 10.0,
                progress: bool = False, stop=None, figures: bool = True,
                max_runs: int = MAX_RUNS) -> WeatherResult:  # fmt: skip
    """Run (or continue) ``spec`` in folder ``out`` on an engine of
    :func:`freewing.campaigns.make_engine`. A first SIGINT or SIGTERM (or ``stop()`` turning
    true) stops submitting, waits for the missions in flight and stores them; a second aborts.
    Writes summary.json (and the figure) when complete. max_runs: size limit of ``spec.runs``
    per sigma and case, checked before anything is written (raise it if you mean it)."""
    from .. import validation
    from ..io import atomic_write_text
    from ..progress import progress_bar
    from .drain import StopOnSignal
    from .engines import make_engine
    from .spec import code_version
    from .weather_store import WeatherStore, load_rows

    batch = validation.integer("batch (runs per task)", batch, 1)
    workers = validation.workers(workers)
    validation.number("flush_seconds", flush_seconds, 0.0, unit="s")
    validation.size_limit("runs", spec.runs, validation.integer("max_runs", max_runs, 1),
                          "--max-runs")  # fmt: skip
    spec.check()
    out = Path(out)
    t0 = time.perf_counter()
    timing = {"engine": None, "workers": 0}
    computed = 0
    signals = StopOnSignal()
    user_stop = stop or (lambda: False)

    def stopping() -> bool:
        return signals.requested() or bool(user_stop())

    with WeatherStore(out, spec) as store:
        done = store.done_keys()
        todo = [it for it in spec.items() if it.key not in done]
        if todo:
            _setup(spec, spec.cases[0])  # compiles or loads the kernels before the workers
            eng = make_engine(engine, workers, scheduler, work_s=len(todo) * MISSION_WORK_S)
            code = code_version()
            tasks = ((spec, [tuple(it) for it in todo[i:i + batch]], code)
                     for i in range(0, len(todo), batch))  # fmt: skip
            store.log("start", engine=eng.name, todo=len(todo), stored=len(done))
            buffer, last, outcome = [], time.monotonic(), "aborted"
            # the engine first: a forked pool must start before the progress bar's thread
            what = (f"missions ({len(spec.sigmas)} σ × {spec.runs} runs × {len(spec.cases)} "
                    "cases)")
            with eng, signals, progress_bar(what, spec.total, progress,
                                            len(done)) as advance:  # fmt: skip
                try:
                    timing.update(engine=eng.name, workers=eng.workers)
                    for rows in eng.imap(fly_items, tasks, stopping):
                        buffer += rows
                        computed += len(rows)
                        advance(len(rows))
                        if time.monotonic() - last >= flush_seconds:
                            store.write(buffer)
                            buffer, last = [], time.monotonic()
                    outcome = "interrupted" if stopping() else "finished"
                finally:
                    if buffer:
                        store.write(buffer)
                    store.log(outcome, computed=computed)
        rows = load_rows(out, spec)
    timing["wall_s"] = time.perf_counter() - t0
    res = WeatherResult(out, spec, rows, computed, len(rows) == spec.total,
                        interrupted=signals.flag, timing=timing)  # fmt: skip
    if res.complete:
        from ..io import json_safe

        res.summary = summarize(spec, rows)
        atomic_write_text(out / "summary.json",
                          json.dumps(json_safe(res.summary), indent=2) + "\n")
        if figures:
            from .weather_figures import plot_availability

            res.figures = [plot_availability(res.summary, out / "availability.png")]
    return res


# ------------------------------------------------------------------------ summary
def availability(sigmas, values, level: float) -> float | None:
    """The largest sigma of the grid up to which every value is >= level (None if the first
    is below)."""
    best = None
    for s, v in zip(sigmas, values, strict=True):
        if not (v >= level):
            break
        best = float(s)
    return best


def crossing(sigmas, values, level: float) -> float | None:
    """sigma where the values first fall below ``level``, by linear interpolation between grid
    points (None if the first is below; the last sigma if none is)."""
    for i in range(1, len(sigmas)):
        if values[i] < level <= values[i - 1]:
            f = (values[i - 1] - level) / (values[i - 1] - values[i])
            return float(sigmas[i - 1] + f * (sigmas[i] - sigmas[i - 1]))
        if values[i - 1] < level:
            return None
    return float(sigmas[-1]) if values and values[0] >= level else None


BANDS = {0.01: "duration_nz_10mg_s", 0.05: "duration_nz_50mg_s"}
#: The same for the three-axis error |(n_x, n_y, n_z - n_t)|.
VECTOR_BANDS = {0.01: "duration_vec_10mg_s", 0.05: "duration_vec_50mg_s"}


def delivered(rows, threshold_s: float, tolerance: float, vector: bool = False):
    """Boolean per row: the mission completed with >= threshold_s s of consecutive n_z (with
    ``vector``: of the whole specific-force error vector) within +-tolerance (0.01 or 0.05 g)
    of the target."""
    col = (VECTOR_BANDS if vector else BANDS)[tolerance]
    return (rows["end_reason"] == "completed") & (rows[col] >= threshold_s)


def summarize(spec: WeatherSpec, rows) -> dict:
    """Per band (0.01 g, 0.05 g), case and sigma: the delivering fraction with its 95 %
    Clopper-Pearson interval, the mean times and arc RMS with their t-intervals, the completed
    fraction; per band and case the weather availability at ``level`` (module docstring).
    ``cases`` is the headline band ``tolerance``; ``bands`` holds both, ``vector_bands`` the
    same for the three-axis error vector."""
    out = {"threshold_s": spec.threshold_s, "tolerance_g": spec.tolerance, "level": spec.level,
           "runs": spec.runs, "sigmas": list(spec.sigmas), "target_g": spec.mission.target_g,
           "errors": int(rows["error"].notna().sum()), "bands": {},
           "components": "u, v and w" if spec.mission.lateral else "u and w",
           "vector_bands": {}}  # fmt: skip
    for tol, vector in ((t, v) for v in (False, True) for t in BANDS):
        cases = {}
        for case in spec.cases:
            per = []
            for j, s in enumerate(spec.sigmas):
                r = rows[(rows["case"] == case) & (rows["sigma_index"] == j)
                         & rows["error"].isna()]  # fmt: skip
                k = int(delivered(r, spec.threshold_s, tol, vector).sum())
                per.append({"sigma": s, "delivered": proportion_interval(k, len(r)),
                            "duration_nz_10mg_s": mean_interval(r["duration_nz_10mg_s"]),
                            "duration_nz_50mg_s": mean_interval(r["duration_nz_50mg_s"]),
                            "duration_vec_10mg_s": mean_interval(r["duration_vec_10mg_s"]),
                            "arc_rms_nz_g": mean_interval(r["arc_rms_nz_g"]),
                            "completed_fraction": float((r["end_reason"] == "completed").mean())
                            if len(r) else math.nan})  # fmt: skip
            est = [p["delivered"]["fraction"] for p in per]
            low = [p["delivered"]["ci"][0] for p in per]
            cases[case] = {
                "by_sigma": per,
                "sigma_available": availability(spec.sigmas, est, spec.level),
                "sigma_available_lower_bound": availability(spec.sigmas, low, spec.level),
                "sigma_crossing": crossing(spec.sigmas, est, spec.level),
            }
        out["vector_bands" if vector else "bands"][f"{tol:g}"] = cases
    out["cases"] = out["bands"][f"{spec.tolerance:g}"]
    return out
