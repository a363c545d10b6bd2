"""``freewing trim``, ``freewing modes``, ``freewing step``."""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path

import typer

from .app import app
from .common import (
    CONFIG_OPTION,
    JSON_OPTION,
    TRIM_UNITS,
    console,
    flag_unstable,
    json_folder,
    load_aircraft,
    out_option,
    print_json,
    results_folder,
    stability_mark,
    table,
)

MODE_KEYS = ("name", "label", "eigenvalue_real", "eigenvalue_imag", "damping",
             "natural_frequency", "period", "time_to_half", "time_to_double")  # fmt: skip
MODE_UNITS = {"eigenvalue_real": "1/s", "eigenvalue_imag": "rad/s", "damping": "-",
              "natural_frequency": "rad/s", "period": "s", "time_to_half": "s",
              "time_to_double": "s", "model_real": "1/s", "model_imag": "rad/s",
              "textbook_real": "1/s", "textbook_imag": "rad/s"}  # fmt: skip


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

    model = fw.FreeWing(load_aircraft(config))
    r = fw.trim(model, airspeed=airspeed, altitude=altitude, alpha=math.radians(alpha_deg),
                gamma=math.radians(gamma_deg), load_factor=load_factor)  # fmt: skip
    if json_out:
        print_json(r.as_dict(), units=TRIM_UNITS)
        return
    t = table(f"Trim at V = {airspeed:g} m/s, h = {altitude:g} m, α = {alpha_deg:g}°, "
              f"γ = {gamma_deg:g}°, n = {load_factor:g}")  # fmt: skip
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for label, value, fmt in (("hinge moment M0 [N m]", r.hinge_moment, "{:.3f}"),
                              ("elevator δe0 [rad]", r.elevator, "{:.6f}"),
                              ("thrust T0 [N]", r.thrust, "{:.2f}"),
                              ("wing deflection δw0 [rad]", r.wing_deflection, "{:.6f}"),
                              ("residual max|dω/dt| [m/s², rad/s²]", r.residual,
                               "{:.1e}")):  # fmt: skip
        t.add_row(label, fmt.format(value))
    console().print(t)


def _halve_or_double(m) -> str:
    if m.time_to_half is None:
        return "–"
    return f"{m.time_to_half:.4g}" if m.time_to_half > 0 else f"×2 {-m.time_to_half:.4g}"


def _complex(re: float, im: float) -> str:
    return f"{re:.4g}" if im == 0.0 else f"{re:.4g} ± {abs(im):.4g}j"


def _mode_json(m) -> dict:
    from ..analysis.modes import ZERO_EIG

    d = m.as_dict()
    t = d.pop("time_to_half")
    return {**{k: d[k] for k in MODE_KEYS if k in d}, "label": m.label,
            "unstable": m.eigenvalue_real > ZERO_EIG,
            "time_to_half": t if t is not None and t > 0 else None,
            "time_to_double": -t if t is not None and t < 0 else None}  # fmt: skip


@app.command()
def modes(
    config: Path | None = CONFIG_OPTION,
    airspeed: float = typer.Option(150.0, help="Trim airspeed [m/s]."),
    altitude: float = typer.Option(0.0, help="Trim altitude [m]."),
    out: Path | None = out_option(None, "Also write the eigenvalue map modes.png and .svg into "
                                  "this folder."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Eigenmotions of the free wing and of the same aircraft with the wing locked (eigenvalue
    1/s, damping, natural frequency rad/s, period s, time to half or double amplitude s)."""
    from ..analysis import ZERO_EIG, free_and_fixed_modes
    from ..analysis.lateral_modes import free_and_fixed_approximations

    result = free_and_fixed_modes(load_aircraft(config), airspeed=airspeed, altitude=altitude)
    approx = free_and_fixed_approximations(load_aircraft(config), airspeed, altitude)
    lateral = [(kind, m, approx[kind][m.name]) for kind, ms in result.items() for m in ms
               if m.name in approx[kind]]  # fmt: skip
    written = []
    if out is not None:
        from ..rendering.figures import modes_figure, save

        written = save(modes_figure(result), out / "modes", ("png", "svg"))
    unstable = {k: [m for m in v if m.eigenvalue_real > ZERO_EIG] for k, v in result.items()}
    for kind, ms in unstable.items():
        for m in ms:
            typer.echo(f"warning: {kind} wing: unstable mode {m.label} "
                       f"(λ = {_complex(m.eigenvalue_real, m.eigenvalue_imag)} 1/s, doubles in "
                       f"{math.log(2) / m.eigenvalue_real:.4g} s)", err=True)  # fmt: skip
    if json_out:
        print_json({**{k: [_mode_json(m) for m in v] for k, v in result.items()},
                    "lateral_approximations": [
                        {"wing": kind, "mode": m.name, "model_real": m.eigenvalue_real,
                         "model_imag": m.eigenvalue_imag, "textbook_real": a.real,
                         "textbook_imag": a.imag} for kind, m, a in lateral],
                    "stable": {k: not v for k, v in unstable.items()}},
                   units=MODE_UNITS, files=written)  # fmt: skip
        return
    con = console()
    neutral = []
    for kind, ms in result.items():
        t = table(f"{kind} wing")
        for col in ("mode", "Re λ [1/s]", "Im λ [rad/s]", "ζ", "ω0 [rad/s]",
                    "P [s]", "T½ [s]"):  # fmt: skip
            t.add_column(col, justify="left" if col == "mode" else "right",
                         no_wrap=col == "mode")
        for m in ms:
            if m.natural_frequency < ZERO_EIG:
                neutral.append(f"{kind} wing {m.label}")
                continue
            im = f"±{m.eigenvalue_imag:.4g}" if m.eigenvalue_imag else "0"
            t.add_row(m.label, f"{m.eigenvalue_real:.4g}", im, f"{m.damping:.3g}",
                      f"{m.natural_frequency:.4g}",
                      "–" if m.period is None else f"{m.period:.4g}", _halve_or_double(m))
        con.print(t)
    con.print(f"P: period; T½: time to half amplitude; ×2: an unstable mode's (a divergence "
              f"or '(unstable)') time to double; –: not oscillatory (P) or neutral (T½). Not "
              f"shown: modes with |λ| < {ZERO_EIG:g} 1/s (neutral: "
              f"{', '.join(neutral) or 'none'}).")  # fmt: skip
    t = table("lateral modes beside their textbook approximations")
    for col in ("wing", "mode", "model λ [1/s]", "textbook λ [1/s]"):
        t.add_column(col, justify="left" if col in ("wing", "mode") else "right")
    for kind, m, a in lateral:
        t.add_row(kind, m.label, _complex(m.eigenvalue_real, m.eigenvalue_imag),
                  _complex(a.real, a.imag))
    con.print(t)
    con.print("Textbook approximations (Etkin & Reid, Cook): roll L_p, spiral -E/D, dutch roll "
              "from the sideslip-yaw pair (freewing.analysis.lateral_modes).")
    for p in written:
        con.print(f"wrote {p}", soft_wrap=True)


class StepInput(StrEnum):
    elevator = "elevator"
    hinge_moment = "hinge-moment"


@app.command()
def step(
    input: StepInput = typer.Option(StepInput.elevator, "--input", help="Input to step."),
    amplitude: float | None = typer.Option(
        None, help="Step size [rad or N m] (default: the paper's, -0.005 rad or +10 N m)."
    ),
    t_final: float = typer.Option(30.0, "--t-final", help="Duration [s], > 0."),
    altitude: float = typer.Option(0.0, help="Trim altitude [m] (ISA)."),
    config: Path | None = CONFIG_OPTION,
    out: Path | None = out_option(None, "Folder for the figure (PNG and SVG); default: "
                                  "./freewing-step, none with --json."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Step response, free vs fixed wing, nonlinear with linear overlaid (paper Figs. 4, 5);
    the table: how far the nonlinear response departs from the linear one."""
    from ..analysis import step_responses
    from ..rendering.figures import save, step_figure
    from ..validation import MAX_T_FINAL, number

    name = "hinge_moment" if input is StepInput.hinge_moment else "elevator"
    number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    aircraft = load_aircraft(config)
    if amplitude is not None:  # within the actuator's limits
        lim = aircraft.limits
        top = (math.radians(max(abs(d) for d in lim.elevator_deg)) if name == "elevator"
               else lim.hinge_moment)  # fmt: skip
        number("--amplitude", amplitude, -top, top, unit="rad" if name == "elevator" else "N m")
    resp = step_responses(aircraft, name, amplitude=amplitude, t_final=t_final,
                          altitude=altitude)  # fmt: skip
    a = next(iter(resp.values())).amplitude
    unit = "rad" if name == "elevator" else "N m"
    folder = json_folder(out, json_out, results_folder("step"))
    paths = [] if folder is None else save(
        step_figure(resp, f"{name.replace('_', ' ')} step {a:+g} {unit}"),
        folder / f"step_{name}", ("png", "svg"))  # fmt: skip
    agreements = {k: r.agreement() for k, r in resp.items()}
    stability = flag_unstable({f"{k} wing": r for k, r in resp.items()})
    if json_out:
        print_json({"input": name, "amplitude": a, "t_final_s": t_final,
                    "nonlinear_vs_linear": agreements},
                   units={"amplitude": unit, "nonlinear_vs_linear": "- (max |nonlinear - "
                          "linear| / max |linear| per output)"},
                   stability=stability, files=paths)  # fmt: skip
        return
    t = table("Nonlinear vs linear: max |difference| / max |linear|")
    t.add_column("output")
    for k, r in resp.items():
        mark = stability_mark(r)
        t.add_column(f"{k} wing" + (f" ({mark})" if mark else ""), justify="right")
    for key in next(iter(agreements.values())):
        t.add_row(key, *[f"{agreements[k][key]:.2%}" for k in resp])
    c = console()
    c.print(t)
    for k, r in resp.items():
        if r.end_reason != "completed":
            c.print(f"{k} wing: the nonlinear run ended early ({r.end_reason}): {r.end_message}")
    for p in paths:
        c.print(f"wrote {p}", soft_wrap=True)
