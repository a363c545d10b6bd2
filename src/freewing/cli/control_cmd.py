"""``freewing control design``: every gust-rejecting design at one design point against the
full-information bound, written as controller files; ``freewing control margins``: the disk
margins and linear verdict of a controller file (issue 26)."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .common import CONFIG_OPTION, JSON_OPTION, console, load_aircraft, out_option, print_json

control_app = typer.Typer(
    help="Controller design for microgravity in turbulence: the generalized plant, designs "
         "against the physical bound, controller files, disk margins (SI units).",
    no_args_is_help=True, add_completion=False, rich_markup_mode=None,
)  # fmt: skip
app.add_typer(control_app, name="control")

AIRSPEED = typer.Option(150.0, "--airspeed", help="Airspeed of the design point [m/s].")
LOAD = typer.Option(1.0, "--load-factor", help="Load factor of the design point [g] (0: the "
                    "zero-g arc).")
ALTITUDE = typer.Option(0.0, "--altitude", help="Altitude of the design point [m].")


def _row(s: dict) -> list[str]:
    def f(v, fmt):
        return "-" if v is None else format(v, fmt)

    worst = min(s["margins"].values(), key=lambda m: m["disk_margin"] or 0.0, default=None)
    margin = "-" if worst is None else (f"{f(worst['gain_margin_db'], '.1f')} dB / "
                                        f"{f(worst['phase_margin_deg'], '.0f')} deg")
    return [s["name"], str(s["order"]), f(s["sigma_nz"], ".4f"), f(s["sigma_nx"], ".4f"),
            f(s["cost_over_bound"], ".2f"), margin,
            ("yes" if s["shipped"] else "no") + (" *" if s["reason"] else "")]


@control_app.command("design")
def design(
    out: Path = out_option(Path("controllers"), "Folder of the controller files."),
    config: Path | None = CONFIG_OPTION,
    airspeed: float = AIRSPEED,
    load_factor: float = LOAD,
    altitude: float = ALTITUDE,
    with_schedule: bool = typer.Option(False, "--schedule", help="Also the robust LQG over "
                                       "the arc (90-150 m/s x n = 0, 1) as one scheduled "
                                       "file, OUT/lqg-preview-scheduled.json."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Design every controller at one point (aircraft actuators and sensors, Dryden
    sigma = 1 m/s, L = 300 m), judge each on the linear plant against the full-information
    H2 bound, write the shipped ones as OUT/<name>.json and the recommended one as
    OUT/controller.json, and the figures (cumulative sigma(n_z), sigma(n_z) against actuator
    use, the recommended design's loops, the paper's PI root locus, band exits) as PNG."""
    from ..synthesis.figures import all_figures
    from ..synthesis.files import write_designs
    from ..synthesis.study import design_point, paper_plant

    ac = load_aircraft(config)
    res = design_point(ac, airspeed, load_factor, altitude)
    paths = write_designs(res, out)
    figures = all_figures(res, out, paper_plant(ac, res.trim))
    if with_schedule:
        from ..synthesis.files import write_schedule
        from ..synthesis.study import schedule

        paths["schedule"] = write_schedule(schedule(ac), ac, out)
    rows = [d.summary(res.bound_cost) for d in res.designs.values()]
    doc = {"design_point": res.trim.as_dict(), "aero_model": "quasi-steady",
           "actuators_sensors": "aircraft file [actuators], [sensors]",
           "bound": {"sigma_nz": res.bound_rms["payload_n_z"],
                     "sigma_nx": res.bound_rms["payload_n_x"], "cost": res.bound_cost},
           "designs": rows, "recommended": res.recommended,
           "files": {k: str(v) for k, v in paths.items()},
           "figures": [str(f) for f in figures]}  # fmt: skip
    if json_out:
        print_json(doc, {"sigma_nz": "g", "sigma_nx": "g", "cost": "-", "seconds": "s"})
        return
    from .common import table

    t = table(f"Designs at {airspeed:g} m/s, n = {load_factor:g} (linear, Dryden 1 m/s; "
              "aero quasi-steady)")
    for col in ("design", "order", "σ(n_z) g", "σ(n_x) g", "J/J_bound", "worst margin",
                "shipped"):
        t.add_column(col)
    t.add_row("bound (full information)", "-", f"{res.bound_rms['payload_n_z']:.4f}",
              f"{res.bound_rms['payload_n_x']:.4f}", "1.00", "-", "-")
    for s in rows:
        t.add_row(*_row(s))
    c = console()
    c.print(t)
    for s in rows:
        if s["reason"]:
            c.print(f"* {s['name']}: {s['reason']}")
    c.print("aircraft actuators and sensors ([actuators], [sensors]); J/J_bound: the H2 cost "
            "of the design weights over the full-information optimum's")
    c.print(f"recommended: {res.recommended} -> {paths['controller']}", soft_wrap=True)


@control_app.command("margins")
def margins(
    controller: Path | None = typer.Option(None, "--controller", help="Controller file (default: "
                                           "the recommended design, designed now)."),
    config: Path | None = CONFIG_OPTION,
    json_out: bool = JSON_OPTION,
) -> None:
    """Disk margins at each actuator and sensor loop break, stability and sigma(n_z) of a
    controller file on the linear plant at its (first) design point."""
    from ..synthesis.files import margins_of_file

    ac = load_aircraft(config)
    doc = margins_of_file(ac, controller)
    if json_out:
        print_json(doc, {"gain_margin_db": "dB", "phase_margin_deg": "deg", "sigma_nz": "g"})
        return
    from .common import table

    t = table(f"Disk margins of {doc['name']} ({'stable' if doc['stable'] else 'UNSTABLE'}; "
              f"σ(n_z) = {doc['sigma_nz'] if doc['sigma_nz'] is not None else '-'} g)")
    for col in ("loop break", "disk margin", "gain dB", "phase deg", "≥ 6 dB / 35°"):
        t.add_column(col)
    for k, m in doc["margins"].items():
        g, p = m["gain_margin_db"], m["phase_margin_deg"]
        t.add_row(k, f"{m['disk_margin']:.3f}", "inf" if g is None else f"{g:.1f}",
                  f"{p:.1f}", "yes" if m["met"] else "NO")
    console().print(t)
