"""``freewing simulate``: the paper's zero-g / partial-g trajectories, three control cases."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .common import (
    CONFIG_OPTION,
    CONTROLLER_OPTION,
    JSON_OPTION,
    flag_unstable,
    json_folder,
    out_option,
    print_json,
    results_folder,
    stability_mark,
    table,
    target_option,
    target_value,
)
from .common import console as make_console

#: Keys of each object printed by ``--json`` (units in the names; m_s: m/s).
JSON_KEYS = ("case", "settling_time_s", "rms_deviation_g", "peak_deviation_g",
             "usable_duration_s", "quasi_steady_time_s", "rms_deviation_late_g",
             "min_airspeed_m_s", "window_end_s", "window_end_reason", "end_reason")  # fmt: skip
#: JSON key -> the metric it shows, where they differ.
_METRIC = {"min_airspeed_m_s": "min_airspeed"}
#: Units of the keys of ``--json`` whose unit is not in the key.
JSON_UNITS = {"g_level": "g", "rms_deviation_g": "g", "peak_deviation_g": "g",
              "rms_deviation_late_g": "g", "tolerance_g": "g"}  # fmt: skip


@app.command()
def simulate(
    scenario: str = typer.Argument(..., help="zero-g or partial-g."),
    g: str | None = target_option(None, "Target level of partial-g: 0..1 [g] or moon (0.165), "
                                  "mars (0.38); default 0.38 (formerly --g)."),
    config: Path | None = CONFIG_OPTION,
    t_final: float = typer.Option(30.0, "--t-final", help="Simulated time per case, s."),
    json_out: bool = JSON_OPTION,
    out: Path | None = out_option(None, "Folder for the figure (PNG, SVG) and the runs "
                                  "(Parquet, sampled at 50 Hz unless --full-rate); default: "
                                  "./freewing-simulate, none with --json."),
    full_rate: bool = typer.Option(False, "--full-rate", help="Keep every integration step "
                                   "(800 Hz) in the Parquet files (about 16 times larger)."),
    controller: Path | None = CONTROLLER_OPTION,
) -> None:
    """Fly the paper's reduced-gravity trajectory uncontrolled, with alpha control and with
    alpha + n_z control (sec. IV.B), and with --controller the state-space controller (case
    "controller"); print the micro-g metrics and write the figure."""
    run(scenario, g, config, t_final, json_out, out, full_rate, controller)


def run(scenario, g, config, t_final, json_out, out, full_rate=False, controller=None) -> None:
    from ..plotting import save
    from ..scenarios import reduced_g_figure, run_cases
    from ..scenarios.metrics import QUASI_STEADY_WINDOW
    from ..scenarios.reduced_g import scenario_g
    from ..simulation import KEPT_RATE
    from ..validation import MAX_T_FINAL, number
    from .common import load_aircraft

    g = target_value(g)  # at 1 g there is no reduced-gravity window to measure
    out = json_folder(out, json_out, results_folder("simulate"))
    g_level = scenario_g(scenario, g)
    number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    aircraft = load_aircraft(config) if config is not None else None
    if controller is not None:
        from ..control.statespace import StateSpaceController

        aircraft = aircraft or load_aircraft(None)
        controller = StateSpaceController.from_file(controller, aircraft)
    results = run_cases(scenario, aircraft=aircraft, g=g_level, t_final=t_final,
                        controller=controller)  # fmt: skip
    written = []
    if out is not None:
        stem = f"{scenario}-{g_level:g}g"
        title = f"{scenario}, {g_level:g} g, {aircraft.name if aircraft else 'reference'}"
        written += save(reduced_g_figure(results, g_level, title), out / stem, ("png", "svg"))
        rate = None if full_rate else KEPT_RATE
        written += [r.to_parquet(out / f"{stem}-{case}.parquet", rate=rate)
                    for case, r in results.items()]  # fmt: skip
    stability = flag_unstable(results)
    if json_out:
        tol = next(iter(results.values())).metrics["tolerance_g"]
        print_json({"scenario": scenario, "g_level": g_level, "tolerance_g": tol,
                    "cases": [{k: r.metrics[_METRIC.get(k, k)] for k in JSON_KEYS}
                              for r in results.values()]},
                   units=JSON_UNITS, stability=stability, files=written)  # fmt: skip
        return
    console = make_console()
    tab = table(f"{scenario} at {g_level:g} g: payload n_z")
    cols = [("case", "case", None), ("settles [s]", "settling_time_s", "{:.2f}"),
            ("RMS [g]", "rms_deviation_g", "{:.4f}"), ("peak [g]", "peak_deviation_g", "{:.4f}"),
            ("usable [s]", "usable_duration_s", "{:.1f}"),
            ("transient [s]", "quasi_steady_time_s", "{:.2f}"),
            ("RMS>5s [g]", "rms_deviation_late_g", "{:.4f}"),
            ("min V [m/s]", "min_airspeed", "{:.1f}")]
    for head, _, _ in cols:
        tab.add_column(head, justify="left" if head == "case" else "right")
    for r in results.values():
        m = r.metrics
        mark = stability_mark(r)
        tab.add_row(m["case"] + (f" ({mark})" if mark else ""),
                    *("–" if m[k] is None else fmt.format(m[k]) for _, k, fmt in cols[1:]))
    console.print(tab)
    ends = ", ".join(f"{c} {r.metrics['window_end_s']:.1f} s ({r.metrics['window_end_reason']})"
                     for c, r in results.items())  # fmt: skip
    tol = next(iter(results.values())).metrics["tolerance_g"]
    console.print(f"settles: n_z within ±{tol:g} g of the set-point until the window ends; RMS, "
                  f"peak: from settling; transient: n_z within ±{tol:g} g of its own level over "
                  f"every {QUASI_STEADY_WINDOW:g} s; RMS>5s: from 5 s to the window end; '–': "
                  f"never. Window ends: {ends}")
    for path in written:
        console.print(f"wrote {path}", soft_wrap=True)
