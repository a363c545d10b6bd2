"""Running the study: every stage of :func:`freewing.study.stages.stages` through the stage
cache (:mod:`freewing.study.cache`), the results tree (:mod:`freewing.study.results`), the
comparison with the paper (:mod:`freewing.claims.comparison`) and every other reading
(:func:`freewing.study.readings.run_readings`).

On a machine with a second core, stages that read no other stage's result (:data:`BESIDE`:
the three-axis turbulence, the whole mission, the availability, the aerodynamic reading, the
controller designs and the free-wing concept's three stages) are
computed in a second process while this one computes the paper's stages (:func:`_beside`),
and then every other reading; their results are the same (the same code, the same inputs),
only the wall time changes. The second process writes nothing: this one caches.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass

from .progress import Listener, StageRecord

#: Stages computed in a second process when one more core is free (module docstring).
BESIDE: tuple[str, ...] = ("three-axis", "mission", "availability", "aerodynamics", "control",
                           "settling", "torque-lift", "payload")


def _cores() -> int:
    """CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _compute_stage(name: str, aircraft):
    """The StageResult of stage ``name`` of :func:`freewing.study.stages.stages` for
    ``aircraft`` (run in the second process)."""
    from .stages import stages

    st = next(st for st in stages() if st.name == name)
    return st.compute(aircraft, **st.params)


def _beside(cache, aircraft, todo):
    """{stage name: cached value or a Future of its StageResult} for the :data:`BESIDE`
    stages of ``todo``: those in the cache are loaded, the others submitted to a second
    process (spawned: no state of this one is shared; it ignores SIGINT and dies with this
    process, even by SIGKILL: :func:`freewing.campaigns.lifetime.pool_worker_init`) if there
    are two cores, else left to the main loop. Returns (values, pool or None)."""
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

    from ..campaigns.lifetime import pool_worker_init  # the worker dies with this process

    pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                               initializer=pool_worker_init, initargs=(os.getpid(),))
    for name in missing:
        values[name] = pool.submit(_compute_stage, name, aircraft)
    return values, pool


def _paper() -> dict:
    from ..claims.paper import CLAIMS, CONDITIONS, SOURCE, TRIM

    def leaf(v):
        return {"value": v.value, "unit": v.unit, "ref": v.ref}

    return {"title": SOURCE, "conditions": {k: leaf(v) for k, v in CONDITIONS.items()},
            "trim": {v.key: leaf(v) for v in TRIM},
            "claims": [{"key": c.key, "text": c.text, "ref": c.ref} for c in CLAIMS]}



def _stop(pool) -> None:
    """End the second process of an interrupted run at once: what it has not begun is
    cancelled, what it computes is no longer wanted (an interrupted run writes nothing).
    Without this the interpreter would wait at exit for its stage under way to finish."""
    if pool is None:
        return
    workers = list((pool._processes or {}).values())  # no public call before Python 3.14
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        proc.terminate()


@dataclass
class Study:
    """The outcome of a run: each stage's :class:`~freewing.study.stage.StageResult` (the
    readings' figures under "readings"), one record per stage and reading, the results tree."""

    outputs: dict
    records: list
    results: dict


def run_study(aircraft, meta: dict, cache_for: Callable, listener: Listener | None = None
              ) -> Study:
    """Run every stage for ``aircraft`` through the cache ``cache_for(aircraft)`` (a
    :class:`freewing.study.cache.StageCache`; the readings' aircraft get theirs the same way),
    then the comparison with the paper and every other reading; ``meta`` is the results'
    metadata."""
    from ..claims.comparison import compare
    from . import results as results_mod
    from .readings import run_readings
    from .stage import StageResult, model_of
    from .stages import stages

    listener = listener or Listener()
    cache = cache_for(aircraft)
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
        _stop(pool)
        raise
    results = results_mod.build(meta, {k: v.data for k, v in outputs.items()})
    results["model"] = model_of(aircraft)
    results["paper"] = _paper()
    results["comparison"] = compare(results)
    done = {st.name: (st.params, outputs[st.name].data) for st in stages()}
    try:  # the second process, if there is one, computes every other reading
        readings = run_readings(aircraft, {}, results, results["comparison"]["claims"],
                                cache_for, listener, stage_data=done, pool=pool)
    except BaseException:
        _stop(pool)
        raise
    if pool is not None:
        pool.shutdown(wait=False)
    results["robustness"] = readings.table
    outputs["readings"] = StageResult({}, readings.figures)
    records.extend(readings.timings)
    return Study(outputs, records, results)
