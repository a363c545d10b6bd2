"""``freewing reproduce``: the paper's whole study into one self-contained HTML report."""

from __future__ import annotations

import signal
import sys
from contextlib import contextmanager
from pathlib import Path

import typer

from ..report.reproduce import DEFAULT_OUT
from ..study.progress import Listener
from .app import app
from .common import CONFIG_OPTION, console, load_aircraft, out_option, stop_children, table


@app.command()
def reproduce(
    config: Path | None = CONFIG_OPTION,
    out: Path = out_option(
        DEFAULT_OUT,
        "Output folder: report.html, results.json (values with units: SI, rad, n in g, "
        "variances in g^2), figures/*.png|svg, data/*.csv|parquet (time series at 50 Hz).",
    ),
    fresh: bool = typer.Option(
        False, "--fresh", help="Recompute every stage instead of reusing OUT/.cache."
    ),
) -> None:
    """Reproduce the paper's study into one HTML report with a verdict on each of its claims.

    Trim (N m, rad, N), modes (1/s, rad/s), elevator and hinge-moment steps, zero-g and 0.38 g
    trajectories (n_z in g), gust PSDs (g^2 s/rad) and variances (g^2); a second run reuses
    OUT/.cache unless the aircraft file, the code or the parameters changed.
    """
    from ..report.reproduce import prepare, reproduce

    load_aircraft(config)  # plausibility warnings (errors under --strict)
    prepare(config, out)  # fails before any work, with one line
    con = console()
    try:
        with _progress(con) as listener, _sigterm_interrupts():
            summary = reproduce(config, out, fresh, listener)
    except KeyboardInterrupt:
        # typer turns KeyboardInterrupt into a return value that main() does not pass on;
        # exit here with the conventional 128 + SIGINT, the second process ended first
        stop_children()
        print("interrupted: nothing half-written was left behind", file=sys.stderr)
        raise SystemExit(130) from None
    _print_summary(con, summary)


class _RichListener(Listener):
    """One rich progress task per stage, finished with "cached" or its time."""

    def __init__(self, progress):
        from ..study.stages import stages

        self.progress = progress
        from ..study.readings import READINGS

        self.tasks = {s.name: progress.add_task(s.title, total=1, start=False)
                      for s in stages()}  # fmt: skip
        for r in READINGS.values():
            self.tasks[f"reading-{r.key}"] = progress.add_task(f"reading: {r.question}", total=1,
                                                               start=False)  # fmt: skip
        self.tasks["write"] = progress.add_task("report, figures, data", total=1, start=False)

    def start(self, name: str, title: str) -> None:
        if name not in self.tasks:
            self.tasks[name] = self.progress.add_task(title, total=1, start=False)
        self.progress.start_task(self.tasks[name])

    def finish(self, record) -> None:
        how = "cached" if record.cached else f"{record.seconds:.1f} s"
        self.progress.update(self.tasks[record.name], completed=1,
                             description=f"{record.title} [dim]({how})[/dim]")  # fmt: skip


@contextmanager
def _progress(console):
    from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    with Progress(SpinnerColumn(), TextColumn("{task.description}"), BarColumn(bar_width=12),
                  TimeElapsedColumn(), console=console, transient=False) as progress:
        yield _RichListener(progress)


@contextmanager
def _sigterm_interrupts():
    """SIGTERM raises KeyboardInterrupt for the duration, so that a terminated run cleans up
    its temporary files like Ctrl-C does (the previous handler is restored afterwards)."""

    def handler(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _print_summary(console, summary) -> None:
    comp = summary.results["comparison"]
    t = table("Against the paper")
    for col, width in (("the paper says", 34), ("ours (measured)", 32), ("verdict", 10)):
        t.add_column(col, max_width=width)

    def show(leaf):
        return f"{leaf['value']:.5g} {leaf['unit']}"

    for row in comp["trim"]:
        t.add_row(f"trim {row['symbol']} = {show(row['paper'])} ({row['ref']})",
                  show(row["ours"]), row["verdict"])
    for i, row in enumerate(comp["claims"], 1):
        t.add_row(f"{i}. {row['claim']}", row["measured"], row["verdict"], end_section=True)
    console.print(t)
    cached = sum(r.cached for r in summary.records)
    console.print(f"{cached} of {len(summary.records) - 1} stages from the cache")
    console.print(f"report: {summary.report}", soft_wrap=True)
