"""Running a Monte Carlo campaign into a folder: resume, stream to disk, stop cleanly.

:func:`run_campaign` reads which runs the folder already holds (:mod:`.storage`), flies the
others in tasks of ``batch`` runs on an engine (:mod:`.engines`), and writes the finished rows
as a new chunk at least every ``flush_seconds`` and at the end; memory holds only the rows not
yet written and the tasks in flight. A first SIGINT or SIGTERM stops submitting, waits for the
tasks in flight and stores them (no finished run is lost, none is computed twice); a second
aborts at once (the tasks in flight are then lost and computed again next time). Running the
same call again continues; a complete folder is only summarised again.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import validation
from ..io import atomic_write_text
from ..progress import progress_bar
from .drain import StopOnSignal
from .engines import RK4_STEP_COST_S, make_engine
from .flights import CampaignSetup, fly_items, warm_up
from .spec import CampaignSpec, code_version
from .storage import CampaignStore, load_rows

MAX_RUNS = validation.MAX_RUNS


@dataclass
class CampaignResult:
    """folder; spec; rows: pandas DataFrame of the stored rows (no series); computed: rows
    computed by this call; complete: every run stored; interrupted: stopped by a signal;
    summary: :func:`freewing.campaigns.summary.summarize` (None unless complete); figures:
    PNG paths; timing: {"engine", "workers", "warm_up_s", "wall_s"}."""

    folder: Path
    spec: CampaignSpec
    rows: object
    computed: int
    complete: bool
    interrupted: bool
    summary: dict | None = None
    figures: list = field(default_factory=list)
    timing: dict = field(default_factory=dict)


def run_campaign(spec: CampaignSpec, out, engine="auto", workers: int | None = None,
                 scheduler: str | None = None, batch: int = 4, flush_seconds: float = 10.0,
                 progress: bool = False, on_progress=None, figures: bool = True,
                 max_runs: int = MAX_RUNS) -> CampaignResult:  # fmt: skip
    """Run (or continue) ``spec`` in folder ``out``.

    engine: "auto" (Dask LocalCluster if installed, else a process pool), "serial",
    "processes", "dask" (``scheduler`` = address of an existing cluster, else a LocalCluster of
    ``workers``), or an engine object of :mod:`freewing.campaigns.engines`. batch: runs per
    task; flush_seconds: longest time finished rows wait in memory (a hard kill loses at most
    that much work). progress: rich bar on stderr; on_progress(done, total) after every task.
    Writes summary.json and the figures when complete. max_runs: size limit of ``spec.runs``
    (raise it if you mean a larger campaign). workers: None (the available cores) or >= 1.
    """
    from .figures import plot_distributions
    from .summary import clean, summarize

    batch = validation.integer("batch (runs per task)", batch, 1)
    workers = validation.workers(workers)
    validation.number("flush_seconds", flush_seconds, 0.0, unit="s")
    validation.size_limit("runs", spec.runs, validation.integer("max_runs", max_runs, 1),
                          "--max-runs")  # fmt: skip
    if spec.controller is not None:  # refused before anything flies or is written
        CampaignSetup(spec).preflight()
    out = Path(out)
    t0 = time.perf_counter()
    timing = {"engine": None, "workers": 0, "warm_up_s": 0.0}
    computed, stop = 0, StopOnSignal()
    with CampaignStore(out, spec) as store:
        done = store.done_keys()
        todo = [it for it in spec.items() if it.key not in done]
        if todo:
            timing["warm_up_s"] = warm_up(spec)
            eng = make_engine(engine, workers, scheduler, work_s=len(todo) * spec.t_final
                              / spec.dt * RK4_STEP_COST_S)  # fmt: skip
            code = code_version()
            tasks = ((spec, [tuple(it) for it in todo[i:i + batch]], code)
                     for i in range(0, len(todo), batch))  # fmt: skip
            store.log("start", engine=eng.name, todo=len(todo), stored=len(done))
            buffer, last, outcome = [], time.monotonic(), "aborted"  # by an error or 2nd signal
            # the engine first: a forked pool must start before the progress bar's thread
            what = f"flights ({spec.runs} runs × {len(spec.variants)} variants)"
            with eng, stop, progress_bar(what, spec.total, progress, len(done)) as advance:
                try:
                    timing.update(engine=eng.name, workers=eng.workers)
                    for rows in eng.imap(fly_items, tasks, stop.requested):
                        buffer += rows
                        computed += len(rows)
                        advance(len(rows))
                        if on_progress is not None:
                            on_progress(len(done) + computed, spec.total)
                        if time.monotonic() - last >= flush_seconds:
                            store.write(buffer)
                            buffer, last = [], time.monotonic()
                    outcome = "interrupted" if stop.flag else "finished"
                finally:
                    if buffer:
                        store.write(buffer)
                    store.log(outcome, computed=computed)
        rows = load_rows(out)
    timing["wall_s"] = time.perf_counter() - t0
    res = CampaignResult(out, spec, rows, computed, len(rows) == spec.total, stop.flag,
                         timing=timing)  # fmt: skip
    if res.complete:
        import json

        res.summary = clean(summarize(spec, rows))
        atomic_write_text(out / "summary.json", json.dumps(res.summary, indent=2) + "\n")
        if figures:
            res.figures = plot_distributions(spec, rows, out, summary=res.summary)
    return res
