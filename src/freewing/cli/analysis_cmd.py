"""``freewing trim``, ``freewing modes``, ``freewing step``."""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path

import typer
from rich.table import Table

from .app import app
from .common import CONFIG_OPTION, JSON_OPTION, console, load_aircraft, print_json

MODE_KEYS = ("name", "eigenvalue_real", "eigenvalue_imag", "damping", "natural_frequency",
             "period")  # fmt: skip


@app.command()
def trim(
    config: Path | None = CONFIG_OPTION,
    airspeed: float = typer.Option(150.0, help="True airspeed [m/s]."),
    altitude: float = typer.Option(0.0, help="Altitude [m] (ISA)."),
    alpha_deg: float = typer.Option(0.0, "--alpha-deg", help="Fuselage angle of attack [deg]."),
    gamma_deg: float = typer.Option(0.0, "--gamma-deg", help="Flight-path angle [deg]."),
    load_factor: float = typer.Option(1.0, help="Load factor of a steady pull-up [-]."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Trim the free-wing aircraft (hinge moment N m, elevator rad, thrust N, wing deflection
    rad)."""
    import freewing as fw

    from ..analysis.trim import trim as do_trim

    model = fw.FreeWing(load_aircraft(config))
    r = do_trim(model, airspeed=airspeed, altitude=altitude, alpha=math.radians(alpha_deg),
                gamma=math.radians(gamma_deg), load_factor=load_factor)  # fmt: skip
    if json_out:
        print_json(r.as_dict())
        return
    t = Table(title=f"Trim at {airspeed} m/s, {altitude} m, α = {alpha_deg}°")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for label, value in (("hinge moment M0 [N m]", r.hinge_moment),
                         ("elevator δe0 [rad]", r.elevator), ("thrust T0 [N]", r.thrust),
                         ("wing deflection δw0 [rad]", r.wing_deflection),
                         ("residual max|ω̇|", r.residual)):  # fmt: skip
        t.add_row(label, f"{value:.6g}")
    console().print(t)


@app.command()
def modes(
    config: Path | None = CONFIG_OPTION,
    airspeed: float = typer.Option(150.0, help="Trim airspeed [m/s]."),
    altitude: float = typer.Option(0.0, help="Trim altitude [m]."),
    out: Path | None = typer.Option(
        None, "--out", help="Also write the eigenvalue map modes.png into this folder."
    ),
    json_out: bool = JSON_OPTION,
) -> None:
    """Eigenmotions of the free wing and of the same aircraft with the wing locked (eigenvalue
    1/s, damping, natural frequency rad/s, period s)."""
    from ..analysis.study import free_and_fixed_modes

    result = free_and_fixed_modes(load_aircraft(config), airspeed=airspeed, altitude=altitude)
    if out is not None:
        from ..report.figures import modes_figure, save

        save(modes_figure(result), out / "modes")
    if json_out:
        print_json({k: [m.as_dict(MODE_KEYS) for m in v] for k, v in result.items()})
        return
    from ..analysis.lateral_modes import free_and_fixed_approximations

    approx = free_and_fixed_approximations(load_aircraft(config), airspeed, altitude)
    out = console()
    for kind, ms in result.items():
        t = Table(title=f"{kind} wing")
        for col in ("mode", "eigenvalue [1/s]", "ζ", "ω0 [rad/s]", "period [s]", "T½ [s]",
                    "textbook approx. [1/s]"):
            t.add_column(col, justify="right")
        for m in ms:
            a = approx[kind].get(m.name)
            t.add_row(m.name, f"{m.eigenvalue_real:.4g} ± {m.eigenvalue_imag:.4g}j",
                      f"{m.damping:.3g}", f"{m.natural_frequency:.4g}",
                      "-" if m.period is None else f"{m.period:.4g}",
                      "-" if m.time_to_half is None else f"{m.time_to_half:.4g}",
                      "-" if a is None else f"{a.real:.4g} ± {a.imag:.4g}j")  # fmt: skip
        out.print(t)
    out.print("Textbook approximations of the lateral modes (Etkin & Reid, Cook): roll L_p, "
              "spiral -E/D, dutch roll from the sideslip-yaw pair (freewing.analysis."
              "lateral_modes).")


class StepInput(StrEnum):
    elevator = "elevator"
    hinge_moment = "hinge-moment"


@app.command()
def step(
    input: StepInput = typer.Option(StepInput.elevator, "--input", help="Input to step."),
    amplitude: float | None = typer.Option(
        None, help="Step size [rad or N m] (default: the paper's, -0.005 rad or +10 N m)."
    ),
    t_final: float = typer.Option(30.0, "--t-final", help="Duration [s]."),
    config: Path | None = CONFIG_OPTION,
    out: Path = typer.Option(Path("."), "--out", help="Folder for the PNG figure."),
) -> None:
    """Step response, free vs fixed wing, nonlinear with linear overlaid (paper Figs. 4, 5)."""
    from ..analysis.study import step_responses
    from ..report.figures import save, step_figure

    name = "hinge_moment" if input is StepInput.hinge_moment else "elevator"
    resp = step_responses(load_aircraft(config), name, amplitude=amplitude, t_final=t_final)
    a = next(iter(resp.values())).amplitude
    unit = "rad" if name == "elevator" else "N m"
    paths = save(step_figure(resp, f"{name} step {a:+g} {unit}"), out / f"step_{name}")
    t = Table(title="nonlinear vs linear: max |difference| / max |linear|")
    t.add_column("output")
    for k in resp:
        t.add_column(k, justify="right")
    agreements = {k: r.agreement() for k, r in resp.items()}
    for key in next(iter(agreements.values())):
        t.add_row(key, *[f"{agreements[k][key]:.2%}" for k in resp])
    c = console()
    c.print(t)
    c.print(f"wrote {', '.join(str(p) for p in paths)}")
