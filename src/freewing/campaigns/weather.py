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

import functools
import hashlib
import json
import math
import os
import socket
import time
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import ConfigError, FreewingError
from ..scenarios.mission import CONTROLS, MissionSpec
from .stats import mean_interval, proportion_interval

DEFAULT_SIGMAS = (0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 3.0)
#: Metrics kept per run (:func:`freewing.scenarios.mission_metrics.mission_metrics`).
METRICS: tuple[str, ...] = (
    "duration_nz_10mg_s", "duration_nz_50mg_s", "duration_vec_10mg_s", "duration_vec_50mg_s",
    "arc_rms_nz_g", "arc_peak_nz_g", "arc_duration_s", "peak_load_g", "pull_excess_g",
    "altitude_lost_m", "peak_airspeed", "peak_dynamic_pressure", "mission_time_s",
)  # fmt: skip
KEY = ("sigma_index", "run", "case")
#: RK4 step of the campaign's missions (s; the elevator servo integrated exactly): the
#: accuracy against DOPRI5 at rtol 1e-8 is in docs/mission.md.
WEATHER_DT = 1.0 / 50.0
#: Longest mission of a campaign (s): the missions of the reference aircraft last 50-60 s; the
#: turbulence record is drawn for this long, so a shorter cap makes each run cheaper (a
#: mission still flying then ends with "duration limit", and does not deliver).
WEATHER_MAX_TIME = 120.0
#: Estimated CPU time of one campaign mission (s; ~14 ms measured, docs/performance.md), for
#: the engine's choice (:func:`freewing.campaigns.make_engine`).
MISSION_WORK_S = 0.015


class WeatherItem(NamedTuple):
    """One mission of the campaign: sigma index, run, its seed, control case."""

    sigma_index: int
    run: int
    seed: int
    case: str

    @property
    def key(self) -> tuple[int, int, str]:
        return self.sigma_index, self.run, self.case


def campaign_mission(**fields) -> MissionSpec:
    """The mission a weather campaign flies by default, with ``fields`` of
    :class:`~freewing.scenarios.mission.MissionSpec` changed: RK4 at :data:`WEATHER_DT` (servo
    exact), capped at :data:`WEATHER_MAX_TIME`, 0.5 s of level flight before the pull-up and
    1 s of recovery after the pull-out (the arc, not the cruise, is what a campaign measures).
    The one definition of these defaults, for the API and ``freewing mission weather``."""
    return MissionSpec(**{"method": "rk4", "dt": WEATHER_DT, "level_time": 0.5,
                          "recovery_time": 1.0, "max_time": WEATHER_MAX_TIME, **fields})


@dataclass(frozen=True, eq=False)
class WeatherSpec:
    """Arguments of a weather-availability campaign.

    mission: the :class:`~freewing.scenarios.mission.MissionSpec` flown (its sigma and seed
    are set per run; its control is replaced by each of ``cases``); sigmas: m/s; runs: per
    sigma and case; seed: root seed; threshold_s: the time within +-tolerance (g) a run must
    give to deliver; level: the probability the facility must reach (0.95); controller: a
    :class:`freewing.control.StateSpaceController` (or its file) for the mission's aircraft,
    flown as the extra case "controller" on the same seeds (its content hash enters the key).
    """

    mission: MissionSpec = field(default_factory=lambda: campaign_mission())
    sigmas: tuple[float, ...] = DEFAULT_SIGMAS
    runs: int = 50
    seed: int = 0
    cases: tuple[str, ...] = CONTROLS
    threshold_s: float = 10.0
    tolerance: float = 0.01
    level: float = 0.95
    controller: object = field(default=None, repr=False)

    def __post_init__(self):
        from ..control.block import CONTROLLER_CASE
        from ..control.statespace import load_controller

        put = object.__setattr__
        if not isinstance(self.mission, MissionSpec):
            raise ConfigError(f"mission must be a MissionSpec, got {type(self.mission)}")
        put(self, "controller", load_controller(self.controller, self.mission.aircraft))
        sig = tuple(float(s) for s in np.atleast_1d(self.sigmas))
        if not sig or any(not (math.isfinite(s) and s >= 0.0) for s in sig):
            raise ConfigError(f"sigmas = {self.sigmas!r} must be finite values >= 0 m/s")
        put(self, "sigmas", tuple(sorted(set(sig))))
        if isinstance(self.runs, bool) or int(self.runs) != self.runs or self.runs < 1:
            raise ConfigError(f"runs = {self.runs!r} must be an integer >= 1")
        if isinstance(self.seed, bool) or int(self.seed) != self.seed or self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r} must be an integer >= 0")
        put(self, "runs", int(self.runs))
        put(self, "seed", int(self.seed))
        cases = (self.cases,) if isinstance(self.cases, str) else tuple(self.cases)
        known = CONTROLS + ((CONTROLLER_CASE,) if self.controller is not None else ())
        bad = [c for c in cases if c not in known]
        if bad or not cases:
            raise ConfigError(f"case(s) {bad or cases} unknown: expected some of "
                              f"{', '.join(known)}")  # fmt: skip
        if self.controller is not None:
            cases = (*cases, CONTROLLER_CASE)
        put(self, "cases", tuple(c for c in known if c in cases))
        if self.tolerance not in (0.01, 0.05):
            raise ConfigError(f"tolerance = {self.tolerance!r} g must be 0.01 or 0.05 (the bands "
                              "the mission metrics measure)")  # fmt: skip
        for name, lo, hi in (("threshold_s", 0.0, math.inf), ("level", 0.0, 1.0)):
            v = float(getattr(self, name))
            if not (lo < v < hi):
                raise ConfigError(f"{name} = {getattr(self, name)!r} must be within ({lo}, {hi})")
            put(self, name, v)

    def check(self) -> None:
        """Check every case's mission before anything flies (ConfigError)."""
        for case in self.cases:
            self.mission_of(case, 0.0, 0).check()
        if self.controller is not None:  # refused before anything flies or is written
            from ..scenarios.mission_flight import MissionSetup

            MissionSetup.build(self.mission_of("controller", 0.0, 0)).preflight()

    def mission_of(self, case: str, sigma: float, seed: int) -> MissionSpec:
        """The mission of ``case`` (the controller's case: alpha + n_z loops on the channels
        the state-space controller leaves, the controller on the rest)."""
        if case == "controller" and self.controller is not None:
            return self.mission.replace(control="alpha+nz", controller=self.controller,
                                        sigma=float(sigma), seed=int(seed))  # fmt: skip
        return self.mission.replace(control=case, sigma=float(sigma), seed=int(seed))

    def seeds(self) -> list[int]:
        children = np.random.SeedSequence(self.seed).spawn(self.runs)
        return [int(c.generate_state(1, np.uint64)[0]) for c in children]

    def items(self) -> list[WeatherItem]:
        """Every mission, sigma-major then run then case."""
        seeds = self.seeds()
        return [WeatherItem(j, i, seeds[i], c) for j in range(len(self.sigmas))
                for i in range(self.runs) for c in self.cases]  # fmt: skip

    @property
    def total(self) -> int:
        return len(self.sigmas) * self.runs * len(self.cases)

    def arguments(self) -> dict:
        """What determines the rows (not ``runs``: more runs extend a campaign)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("runs", "mission", "controller")}  # fmt: skip
        d["mission"] = self.mission.as_dict()
        if self.controller is not None:  # only then: the keys of campaigns without stay put
            d["controller"] = {"name": self.controller.name,
                               "hash": self.controller.content_hash()}
        d["sigmas"], d["cases"] = list(self.sigmas), list(self.cases)
        return d

    def key(self) -> str:
        """sha256 of the arguments, the code version of the numerical modules
        (:func:`freewing.campaigns.code_version`) and this module's source."""
        from .spec import code_version

        text = json.dumps({"arguments": self.arguments(), "code": code_version(),
                           "weather": _source_hash()}, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


@functools.cache
def _source_hash() -> str:
    """sha256 (16 hex digits) of this module: it computes the rows."""
    return hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:16]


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
    """folder, spec, rows (DataFrame), computed (by this call), complete, summary (None unless
    complete), figures, timing {"engine", "workers", "wall_s"}."""

    folder: Path
    spec: WeatherSpec
    rows: object
    computed: int
    complete: bool
    summary: dict | None = None
    figures: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)


def run_weather(spec: WeatherSpec, out, engine="auto", workers: int | None = None,
                scheduler: str | None = None, batch: int = 8, flush_seconds: float = 10.0,
                progress: bool = False, stop=None, figures: bool = True) -> WeatherResult:
    """Run (or continue) ``spec`` in folder ``out`` on an engine of
    :func:`freewing.campaigns.make_engine`; ``stop()`` turning true (or Ctrl-C) stops
    submitting and stores what finished. Writes summary.json (and the figure) when complete."""
    from ..io import atomic_write_text
    from ..progress import progress_bar
    from .engines import make_engine
    from .spec import code_version
    from .weather_store import WeatherStore, load_rows

    if isinstance(batch, bool) or int(batch) != batch or batch < 1:
        raise FreewingError(f"batch = {batch!r} must be an integer >= 1 (runs per task)")
    spec.check()
    out = Path(out)
    t0 = time.perf_counter()
    timing = {"engine": None, "workers": 0}
    computed = 0
    stop = stop or (lambda: False)
    with WeatherStore(out, spec) as store:
        done = store.done_keys()
        todo = [it for it in spec.items() if it.key not in done]
        if todo:
            _setup(spec, spec.cases[0])  # compiles or loads the kernels before the workers
            eng = make_engine(engine, workers, scheduler, work_s=len(todo) * MISSION_WORK_S)
            code = code_version()
            tasks = ((spec, [tuple(it) for it in todo[i:i + int(batch)]], code)
                     for i in range(0, len(todo), int(batch)))  # fmt: skip
            buffer, last = [], time.monotonic()
            # the engine first: a forked pool must start before the progress bar's thread
            with eng, progress_bar("missions", spec.total, progress, len(done)) as advance:
                try:
                    timing.update(engine=eng.name, workers=eng.workers)
                    for rows in eng.imap(fly_items, tasks, stop):
                        buffer += rows
                        computed += len(rows)
                        advance(len(rows))
                        if time.monotonic() - last >= flush_seconds:
                            store.write(buffer)
                            buffer, last = [], time.monotonic()
                finally:
                    if buffer:
                        store.write(buffer)
        rows = load_rows(out)
    timing["wall_s"] = time.perf_counter() - t0
    res = WeatherResult(out, spec, rows, computed, len(rows) == spec.total, timing=timing)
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
