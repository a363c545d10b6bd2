"""``freewing simulate``: the paper's zero-g / partial-g trajectories, three control cases."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from .app import app

#: Keys of each object printed by ``--json``.
JSON_KEYS = ("case", "settling_time_s", "rms_deviation_g", "peak_deviation_g",
             "usable_duration_s", "min_airspeed", "end_reason")  # fmt: skip


@app.command()
def simulate(
    scenario: str = typer.Argument(..., help="zero-g or partial-g."),
    g: float | None = typer.Option(None, "--g", help="g-level 0..1 (partial-g; default 0.38)."),
    config: Path | None = typer.Option(None, "--config", help="Aircraft TOML file "
                                       "(default: the shipped reference aircraft)."),
    t_final: float = typer.Option(30.0, "--t-final", help="Simulated time per case, s."),
    json_out: bool = typer.Option(False, "--json", help="Print the metrics of the three cases "
                                  "as one JSON list (null for a time that never came)."),
    out: Path | None = typer.Option(None, "--out", help="Folder for the figure (PNG) and the "
                                    "runs (Parquet); default: the current folder, none with "
                                    "--json."),
) -> None:
    """Fly the paper's reduced-gravity trajectory uncontrolled, with alpha control and with
    alpha + n_z control (sec. IV.B); print the micro-g metrics and write the figure."""
    run(scenario, g, config, t_final, json_out, out)


def run(scenario, g, config, t_final, json_out, out) -> None:
    from rich import box
    from rich.console import Console
    from rich.table import Table

    from ..errors import FreewingError
    from ..scenarios import plot_cases, run_cases
    from ..scenarios.reduced_g import scenario_g
    from ..validation import MAX_T_FINAL, number
    from .common import load_aircraft

    if g is not None:  # at 1 g there is no reduced-gravity window to measure
        number("--g", g, 0.0, 1.0, high_open=True, unit="g0")
    g_level = scenario_g(scenario, g)
    number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    aircraft = load_aircraft(config) if config is not None else None
    results = run_cases(scenario, aircraft=aircraft, g=g_level, t_final=t_final)
    if out is None and not json_out:
        out = Path(".")
    written = []
    if out is not None:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FreewingError(f"--out {out}: cannot create the folder ({exc.strerror})") from None
        stem = f"{scenario}-{g_level:g}g"
        title = f"{scenario}, {g_level:g} g, {aircraft.name if aircraft else 'reference'}"
        written.append(plot_cases(results, out / f"{stem}.png", title=title))
        written += [r.to_parquet(out / f"{stem}-{case}.parquet") for case, r in results.items()]
    if json_out:
        print(json.dumps([{k: r.metrics[k] for k in JSON_KEYS} for r in results.values()]))
        return
    console = Console()
    table = Table(title=f"{scenario} at {g_level:g} g: payload n_z", box=box.SIMPLE_HEAD)
    cols = [("case", "case", None), ("settle s", "settling_time_s", "{:.2f}"),
            ("RMS g", "rms_deviation_g", "{:.4f}"), ("peak g", "peak_deviation_g", "{:.4f}"),
            ("usable s", "usable_duration_s", "{:.1f}"),
            ("trans. s", "quasi_steady_time_s", "{:.2f}"),
            ("RMS>5s g", "rms_deviation_late_g", "{:.4f}"), ("min V", "min_airspeed", "{:.1f}")]
    for head, _, _ in cols:
        table.add_column(head, justify="left" if head == "case" else "right")
    for r in results.values():
        m = r.metrics
        table.add_row(*("-" if m[k] is None else (fmt.format(m[k]) if fmt else str(m[k]))
                        for _, k, fmt in cols))  # fmt: skip
    console.print(table)
    ends = ", ".join(f"{c} {r.metrics['window_end_s']:.1f} s ({r.metrics['window_end_reason']})"
                     for c, r in results.items())  # fmt: skip
    console.print("settle: n_z within +-0.01 g of the set-point until the window ends; trans.: "
                  "n_z within +-0.01 g of its own level over every 1 s; RMS>5s: from 5 s to the "
                  f"window end; min V in m/s; '-' = never. Window ends: {ends}")
    for path in written:
        console.print(f"wrote {path}")
