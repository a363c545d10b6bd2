"""``freewing reproduce``: the paper's whole study in one run, written as one report.

:func:`reproduce` checks its inputs first (:func:`prepare`: the aircraft file loads and has the
aerodynamic sections, the output folder can be created and written), then runs the stages of
:mod:`freewing.report.stages`, each through the cache of :mod:`freewing.report.cache`
(``<out>/.cache``), builds the results tree (:mod:`freewing.report.results`) and the
comparison with the paper (:mod:`freewing.report.verdicts`), and writes into ``<out>``::

    report.html           one self-contained page (freewing.report.html)
    results.json          every number of the report, with units
    figures/<name>.png    and .svg
    data/<name>.csv       step responses, PSDs; data/<run>-<case>.parquet: trajectories and
                          the flight through turbulence (SimulationResult.to_parquet)

The output folder changes in one step (:mod:`freewing.report.publish`): the new set is
written into a staging folder beside ``<out>`` (``.<name>.staging-<pid>-*``) together with
``manifest.json`` (the SHA-256 of every file of the set) and swapped with ``<out>`` by one
atomic rename, so a run killed at any moment leaves the old complete set or the new one, never
a mix; the next run removes what a killed run left behind.

On a machine with a second core, stages that read no other stage's result (:data:`BESIDE`:
the three-axis turbulence, the whole mission and the free-wing concept's three stages) are
computed in a second process while this one computes the paper's stages
(:func:`_beside`), and then every other reading (:func:`freewing.report.readings.
run_readings`); their results are the same (the same code, the same inputs), only the
wall time changes. The second process writes nothing: this one caches and publishes.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import FreewingError

DEFAULT_OUT = Path("freewing-results")
#: Stages computed in a second process when one more core is free (module docstring).
BESIDE: tuple[str, ...] = ("three-axis", "mission", "settling", "torque-lift", "payload")


def _cores() -> int:
    """CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _compute_stage(name: str, aircraft):
    """The StageResult of stage ``name`` of :func:`freewing.report.stages.stages` for
    ``aircraft`` (run in the second process)."""
    from .stages import stages

    st = next(st for st in stages() if st.name == name)
    return st.compute(aircraft, **st.params)


def _beside(cache, aircraft, todo):
    """{stage name: cached value or a Future of its StageResult} for the :data:`BESIDE`
    stages of ``todo``: those in the cache are loaded, the others submitted to a second
    process (spawned: no state of this one is shared) if there are two cores, else left to
    the main loop. Returns (values, pool or None)."""
    values, missing = {}, []
    for st in todo:
        if st.name in BESIDE:
            hit, value = cache.load(st.name, st.params)
            if hit:
                values[st.name] = value
            else:
                missing.append(st.name)
    if not missing or _cores() < 2:
        return values, None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"))
    for name in missing:
        values[name] = pool.submit(_compute_stage, name, aircraft)
    return values, pool


@dataclass(frozen=True)
class StageRecord:
    """How a stage ran: ``cached`` True if its result came from the cache; seconds wall time."""

    name: str
    title: str
    cached: bool
    seconds: float


@dataclass(frozen=True)
class Summary:
    """The outcome of a run: the report's path, one record per stage, the results tree."""

    out: Path
    report: Path
    records: tuple[StageRecord, ...]
    results: dict


class Listener:
    """Progress callbacks of :func:`reproduce` (this base class ignores them)."""

    def start(self, name: str, title: str) -> None:
        """A stage begins (``name`` "write" for the output files)."""

    def finish(self, record: StageRecord) -> None:
        """A stage ended."""


def _check_out(out: Path) -> None:
    from .publish import clean_up

    if out.exists() and not out.is_dir():
        raise FreewingError(f"--out {out}: exists and is not a folder")
    cwd = Path.cwd().resolve()
    if out.resolve() == cwd or out.resolve() in cwd.parents:
        raise FreewingError(f"--out {out}: is (or holds) the current folder, which a run "
                            "replaces whole when it ends; give a subfolder, e.g. --out "
                            f"{DEFAULT_OUT}")  # fmt: skip
    try:
        out.mkdir(parents=True, exist_ok=True)
        for folder in (out, out.absolute().parent):
            fd, probe = tempfile.mkstemp(dir=folder, prefix=".freewing-probe-")
            os.close(fd)
            os.unlink(probe)
    except OSError as exc:
        raise FreewingError(f"--out {out}: cannot write there or beside it ({exc.strerror}); "
                            "the report is built beside the folder and swapped in") from None
    clean_up(out)


def prepare(config: Path | None, out: Path):
    """(aircraft, out) after checking both, before any work: raises ConfigError for a missing
    or invalid aircraft file, FreewingError for an output folder that cannot be written; removes
    what killed runs left behind."""
    from ..config import Aircraft

    aircraft = Aircraft.reference() if config is None else Aircraft.from_toml(config)
    aircraft.require_aerodynamics(str(config or "reference aircraft"))
    out = Path(out)
    _check_out(out)
    return aircraft, out


def _meta(aircraft, config: Path | None, source: str) -> dict:
    from .. import __version__

    return {"freewing_version": __version__, "source_hash": source,
            "aircraft": {"name": aircraft.name, "file": str(config or "reference.toml"),
                         "content_hash": aircraft.content_hash()}}  # fmt: skip


def _paper() -> dict:
    from .paper import CLAIMS, CONDITIONS, SOURCE, TRIM

    def leaf(v):
        return {"value": v.value, "unit": v.unit, "ref": v.ref}

    return {"title": SOURCE, "conditions": {k: leaf(v) for k, v in CONDITIONS.items()},
            "trim": {v.key: leaf(v) for v in TRIM},
            "claims": [{"key": c.key, "text": c.text, "ref": c.ref} for c in CLAIMS]}


def _write(out: Path, outputs: dict, results: dict, meta: dict) -> None:
    """Figures, data, results.json and report.html, swapped into ``out`` in one step."""
    from .html import render
    from .publish import publish

    files = {}
    for res in outputs.values():
        for name, formats in res.figures.items():
            for fmt, blob in formats.items():
                files[f"figures/{name}.{fmt}"] = blob
        for name, blob in res.files.items():
            files[f"data/{name}"] = blob
    files["results.json"] = json.dumps(results, indent=1, allow_nan=False).encode()
    figures = {n: f for r in outputs.values() for n, f in r.figures.items()}
    files["report.html"] = render(results, figures, list(files)).encode("utf-8")
    publish(out, files, meta)


def reproduce(config: Path | None = None, out: Path = DEFAULT_OUT, fresh: bool = False,
              listener: Listener | None = None) -> Summary:
    """Run the study for the aircraft file ``config`` (None: the reference aircraft) into
    ``out``; ``fresh`` recomputes every stage (and refreshes the cache)."""
    from .. import __version__
    from . import results as results_mod
    from .cache import StageCache, source_hash
    from .readings import run_readings
    from .stages import StageResult, model_of, stages
    from .verdicts import compare

    aircraft, out = prepare(config, out)
    listener = listener or Listener()
    src = source_hash()
    cache = StageCache(out / ".cache", {"aircraft": aircraft.content_hash(),
                                        "version": __version__, "source": src}, fresh)
    outputs, records = {}, []
    beside, pool = _beside(cache, aircraft, stages())
    try:
        for st in stages():
            listener.start(st.name, st.title)
            t0 = time.perf_counter()
            if st.name in beside and not hasattr(beside[st.name], "result"):
                outputs[st.name], hit = beside[st.name], True  # loaded from the cache
            elif st.name in beside:  # computed in the second process: wait, then cache it
                outputs[st.name], hit = cache.get(st.name, st.params, beside[st.name].result)
            else:
                outputs[st.name], hit = cache.get(st.name, st.params,
                                                  lambda st=st: st.compute(aircraft, **st.params))
            records.append(StageRecord(st.name, st.title, hit, time.perf_counter() - t0))
            listener.finish(records[-1])
    except BaseException:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
        raise
    meta = _meta(aircraft, config, src)
    results = results_mod.build(meta, {k: v.data for k, v in outputs.items()})
    results["model"] = model_of(aircraft)
    results["paper"] = _paper()
    results["comparison"] = compare(results)
    done = {st.name: (st.params, outputs[st.name].data) for st in stages()}
    try:  # the second process, if there is one, computes every other reading
        readings = run_readings(aircraft, {}, results, results["comparison"]["claims"],
                                lambda ac: StageCache(out / ".cache", {**cache.base, "aircraft":
                                                                       ac.content_hash()}, fresh),
                                listener, stage_data=done, pool=pool)  # fmt: skip
    finally:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
    results["robustness"] = readings.table
    outputs["readings"] = StageResult({}, readings.figures)
    records.extend(readings.timings)
    listener.start("write", "report, figures, data")
    t0 = time.perf_counter()
    _write(out, outputs, results, meta)
    records.append(StageRecord("write", "report, figures, data", False,
                               time.perf_counter() - t0))
    listener.finish(records[-1])
    return Summary(out, out / "report.html", tuple(records), results)
