"""``freewing sweep`` and ``freewing optimize``: design studies of the free wing (issue 7;
paper sec. V: "the design of the UAV should be optimized")."""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path

import typer

from ..validation import MAX_GRID_POINTS
from .app import app
from .common import (
    CONFIG_OPTION,
    JSON_OPTION,
    json_folder,
    load_aircraft,
    out_option,
    print_json,
    results_folder,
    table,
)
from .common import console as make_console


class Configuration(StrEnum):
    free = "free"
    free_alpha = "free+alpha"
    free_alpha_nz = "free+alpha+nz"


class Method(StrEnum):
    slsqp = "slsqp"
    de = "de"


class TableFormat(StrEnum):
    csv = "csv"
    parquet = "parquet"


_NAMES = ("NAME: a dotted path of the aircraft file with an index for vector entries "
          "(hinge.sweep_deg, wing.ac[0], wing_half.cg[0]; file units), a control setting "
          "(damping_factor, alpha.kp, alpha.ki, alpha.servo_tau, nz.kp, nz.ki, nz.sensor_tau) "
          "or a shortcut (hinge_to_ac, hinge_x, wing_cg_x, sweep, dihedral, hinge_damping, "
          "damping_factor, alpha_kp, alpha_ki, servo_tau, nz_kp, nz_ki). Signs: x forward, in "
          "wing axes from the hinge; hinge_to_ac < 0 puts the wing's aerodynamic centre "
          "behind the hinge (reference -cbar/8, statically stable wing), > 0 ahead of it; "
          "hinge_x > 0: hinge ahead of the fuselage cg.")  # fmt: skip
CONFIGURATION_OPTION = typer.Option(
    Configuration.free_alpha, "--configuration",
    help="Closed loop assessed: free wing, + alpha controller, + n_z (hinge-moment) controller.",
)  # fmt: skip
AIRSPEED_OPTION = typer.Option(150.0, help="Trim airspeed [m/s].")
ALTITUDE_OPTION = typer.Option(0.0, help="Trim altitude [m] (ISA).")
ALPHA_OPTION = typer.Option(0.0, "--alpha-deg", help="Trim fuselage alpha [deg].")
DAMPING_OPTION = typer.Option(
    20.0, "--damping-factor",
    help="Extra hinge damping of the base design, multiples of the wing's aerodynamic "
         "damping [-] (paper: 20).",
)  # fmt: skip
MIN_DAMPING_OPTION = typer.Option(
    0.05, "--min-damping", help="Required damping ratio of every oscillatory mode [-].")
LATERAL_OPTION = typer.Option(
    False, "--lateral",
    help="Also require the lateral modes: dutch roll damping, stable roll, spiral doubling "
         ">= 20 s (MIL-F-8785C Level 1).",
)  # fmt: skip
WEIGHT_OPTION = typer.Option(0.0, "--weight-nx",
                             help="Objective sigma_nz + W sigma_nx [g]; W [-].")
OUT_OPTION = out_option(None, "Folder for tables, figures and files; default: "
                        "./freewing-design, none with --json.")
#: Units of the design studies' ``--json`` keys whose unit is not in the key.
DESIGN_UNITS = {"objective": "g", "sigma_nz": "g", "sigma_nx": "g", "damping_margin": "-",
                "lateral_margin": "-", "hinge_moment": "N m", "elevator": "rad",
                "thrust": "N", "wing_deflection": "rad", "spiral_eigenvalue": "1/s",
                "improvement_percent": "%", "points_per_second": "1/s"}  # fmt: skip
PROGRESS_OPTION = typer.Option(True, "--progress/--no-progress",
                               help="Progress bar with ETA on stderr.")


def _study(configuration, airspeed, altitude, alpha_deg, min_damping, lateral, weight_nx):
    from ..design import Study
    from ..validation import check_envelope, number

    check_envelope(airspeed, altitude, what="trim")  # before any point is assessed
    number("--alpha-deg", alpha_deg, -90.0, 90.0, low_open=True, high_open=True, unit="deg")
    return Study(configuration=str(configuration), airspeed=airspeed, altitude=altitude,
                 alpha=math.radians(alpha_deg), min_damping=min_damping, lateral=lateral,
                 weight_nx=weight_nx)  # fmt: skip


def _base(config, damping_factor):
    from ..design import Design

    return Design(load_aircraft(config), damping_factor=damping_factor)


def _fmt(v) -> str:
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.5g}"


def _why_none(table) -> str:
    """Why a sweep found no feasible point: each failing status with its count and the first
    point's reason."""
    bad = table[~table["feasible"].astype(bool)]
    parts = [f"{status} at {len(rows)} of {len(table)} points (first: {rows['reason'].iloc[0]})"
             for status, rows in bad.groupby("status", sort=False)]  # fmt: skip
    return "no feasible point: " + "; ".join(parts)


@app.command()
def sweep(
    param: list[str] = typer.Option(..., "--param", help=f"NAME=LO:HI:N, NAME=V1,V2,... or "
                                    f"NAME=V; repeat for a grid. {_NAMES}"),
    config: Path | None = CONFIG_OPTION,
    out: Path = OUT_OPTION,
    configuration: Configuration = CONFIGURATION_OPTION,
    airspeed: float = AIRSPEED_OPTION,
    altitude: float = ALTITUDE_OPTION,
    alpha_deg: float = ALPHA_OPTION,
    damping_factor: float = DAMPING_OPTION,
    min_damping: float = MIN_DAMPING_OPTION,
    lateral: bool = LATERAL_OPTION,
    weight_nx: float = WEIGHT_OPTION,
    table_format: list[TableFormat] = typer.Option([TableFormat.csv], "--format",
                                                   help="Table format(s) to write."),
    sensitivity: bool = typer.Option(True, "--sensitivity/--no-sensitivity",
                                     help="Central-difference sensitivities at the base."),
    progress: bool = PROGRESS_OPTION,
    json_out: bool = JSON_OPTION,
    max_points: int = typer.Option(MAX_GRID_POINTS, "--max-points", help="Size limit of the "
                                   "grid (raise it for a larger sweep)."),
) -> None:
    """Grid sweep of design parameters: trim, stability and Lyapunov sigma_nz, sigma_nx [g]
    (Dryden u + w, L 300 m, sigma 1 m/s) per point; writes sweep.csv, sensitivity.csv,
    sweep.png (line or contour map), sensitivity.png."""
    from ..design import parse_grid
    from ..design import sweep as run

    base = _base(config, damping_factor)
    from ..validation import integer, size_limit

    integer("--max-points", max_points, 1)
    axes = [parse_grid(p, base.aircraft, max_points) for p in param]
    size_limit("grid points", math.prod(len(v) for _, v in axes), max_points, "--max-points")
    study = _study(configuration, airspeed, altitude, alpha_deg, min_damping, lateral,
                   weight_nx)  # fmt: skip
    res = run(axes, base, study, sensitivity=sensitivity, progress=progress and not json_out)
    folder = json_folder(out, json_out, results_folder("design"))
    files = ([] if folder is None else
             res.write(folder, [str(f) for f in table_format]) + res.figures(folder))
    best = res.best()
    if json_out:
        print_json({**res.summary(),
                    "no_feasible_point": None if best is not None else _why_none(res.table)},
                   units={**{p.name: p.unit for p in res.parameters}, **DESIGN_UNITS},
                   files=files)  # fmt: skip
        return
    console = make_console()
    t = table(f"Sweep: {len(res.table)} points, {int(res.table['feasible'].sum())} "
              f"feasible, {res.points_per_second:.0f} points/s ({study.configuration})")
    for col in ("quantity", "reference", "best feasible"):
        t.add_column(col, justify="left" if col == "quantity" else "right")
    units = {**{p.name: p.unit for p in res.parameters}, "objective": "g", "sigma_nz": "g",
             "sigma_nx": "g", "damping_margin": "-", "hinge_moment": "N m"}  # fmt: skip
    for k, unit in units.items():
        t.add_row(f"{k} [{unit}]", _fmt(res.reference[k]), "–" if best is None else _fmt(best[k]))
    console.print(t)
    counts = res.table["status"].value_counts().to_dict()
    console.print("status: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    if best is None:
        console.print(_why_none(res.table))
    for f in files:
        console.print(f"wrote {f}", soft_wrap=True)


@app.command()
def optimize(
    var: list[str] = typer.Option(..., "--var", help=f"NAME=LO:HI, a design variable and its "
                                  f"bounds; repeat. {_NAMES}"),
    config: Path | None = CONFIG_OPTION,
    out: Path = OUT_OPTION,
    method: Method = typer.Option(Method.slsqp, "--method",
                                  help="slsqp: local, gradients by finite differences; "
                                       "de: differential evolution, global."),
    maxiter: int | None = typer.Option(None, "--maxiter", min=1,
                                       help="Iterations (SLSQP, default 40) or generations "
                                            "(DE, default 25)."),
    seed: int = typer.Option(0, "--seed", help="Seed of differential evolution."),
    popsize: int = typer.Option(8, "--popsize", min=2, help="DE population per variable."),
    configuration: Configuration = CONFIGURATION_OPTION,
    airspeed: float = AIRSPEED_OPTION,
    altitude: float = ALTITUDE_OPTION,
    alpha_deg: float = ALPHA_OPTION,
    damping_factor: float = DAMPING_OPTION,
    min_damping: float = MIN_DAMPING_OPTION,
    lateral: bool = LATERAL_OPTION,
    weight_nx: float = WEIGHT_OPTION,
    verify: int = typer.Option(0, "--verify", min=0,
                               help="Also fly both designs through this many Dryden "
                                    "realisations in the nonlinear model (0: skip)."),
    t_final: float = typer.Option(60.0, "--t-final", help="Length of each nonlinear run [s]."),
    progress: bool = PROGRESS_OPTION,
    json_out: bool = JSON_OPTION,
) -> None:
    """Minimise sigma_nz (+ W sigma_nx) [g] over design variables within bounds, subject to
    trim, stability and damping requirements; compares the optimum with the reference and
    writes optimization.json, history.csv, convergence.png and optimum.toml."""
    from ..design import optimize as run
    from ..design import parse_bounds, verify_in_nonlinear
    from ..errors import FreewingError
    from ..validation import MAX_T_FINAL, number
    from ..validation import seed as check_seed

    check_seed(seed, "--seed")
    number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    base = _base(config, damping_factor)
    variables = [parse_bounds(v, base.aircraft) for v in var]
    study = _study(configuration, airspeed, altitude, alpha_deg, min_damping, lateral,
                   weight_nx)  # fmt: skip
    res = run(variables, base, study, method=str(method), maxiter=maxiter, seed=seed,
              popsize=popsize, progress=progress and not json_out)  # fmt: skip
    folder = json_folder(out, json_out, results_folder("design"))
    files = [] if folder is None else res.write(folder)
    report = {**res.report(), "files": [str(f) for f in files]}
    if verify and res.optimum is not None:
        report["nonlinear"] = verify_in_nonlinear(res.reference, res.optimum, study,
                                                  seeds=tuple(range(1, verify + 1)),
                                                  t_final=t_final).summary()  # fmt: skip
    if json_out:
        print_json(report, units={**{p.name: p.unit for p, _, _ in variables}, **DESIGN_UNITS})
    else:
        _print_report(report)
    if res.optimum is None:
        where = "" if folder is None else f" (see {folder / 'history.csv'})"
        raise FreewingError(f"optimize: no feasible design among {len(res.history)} "
                            f"evaluations{where}")  # fmt: skip


def _print_report(report: dict) -> None:
    console = make_console()
    t = table(f"Optimisation ({report['method']}, {report['configuration']}): "
              f"{report['evaluations']} evaluations, {report['message']}")
    for col in ("quantity", "reference", "optimum", "bounds"):
        t.add_column(col, justify="right")
    for v in report["variables"]:
        t.add_row(f"{v['name']} [{v['unit']}]", _fmt(v["reference"]), _fmt(v["optimum"]),
                  f"{v['lower']:g} .. {v['upper']:g}")
    for k, m in report["metrics"].items():
        t.add_row(k, _fmt(m["reference"]), _fmt(m["optimum"]), "")
    console.print(t)
    console.print(f"objective {report['objective']}: "
                  f"{report['improvement_percent']:.1f} % below the reference design's")
    nl = report.get("nonlinear")
    if nl:
        lo, hi = nl["difference_ci95"]
        console.print(f"nonlinear, {len(nl['seeds'])} Dryden realisations: std n_z "
                      f"{nl['mean_std_nz_reference']:.4g} -> {nl['mean_std_nz_optimum']:.4g} g,"
                      f" difference 95 % CI [{lo:.3g}, {hi:.3g}] g")
    for f in report["files"]:
        console.print(f"wrote {f}", soft_wrap=True)
