"""``freewing psd`` and ``freewing variance``: gust sensitivity in the frequency domain."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from .app import app
from .common import CONFIG_OPTION, JSON_OPTION, console, load_aircraft, print_json

DAMPING_OPTION = typer.Option(
    20.0, "--damping-factor",
    help="Extra mechanical hinge damping of the free wing, in multiples of its aerodynamic "
         "damping [-] (paper: 20).",
)  # fmt: skip


def _models(config, damping_factor):
    from ..analysis.spectra import gust_models
    from ..validation import number

    # the PSDs and variances are those of a stable loop: some extra damping is needed
    number("--damping-factor", damping_factor, 0.0, 1e4, low_open=True)

    from ..analysis.spectra import require_stable

    return require_stable(gust_models(load_aircraft(config), damping_factor=damping_factor))


@app.command()
def psd(
    config: Path | None = CONFIG_OPTION,
    out: Path = typer.Option(Path("."), "--out", help="Folder for the PNG figures."),
    damping_factor: float = DAMPING_OPTION,
) -> None:
    """PSDs of n_x, n_z [g^2 s/rad] for u and w Dryden gusts (L 300 m, sigma 1 m/s) and the
    gust transfer functions [g/(m/s)], four configurations (paper Fig. 10)."""
    from ..report.figures import psd_figure, save, transfer_figure

    models = _models(config, damping_factor)
    paths = save(psd_figure(models), out / "psd") + save(transfer_figure(models),
                                                           out / "transfer")  # fmt: skip
    console().print(f"wrote {', '.join(str(p) for p in paths)}")


@app.command()
def variance(
    config: Path | None = CONFIG_OPTION,
    damping_factor: float = DAMPING_OPTION,
    json_out: bool = JSON_OPTION,
) -> None:
    """Variances of n_x and n_z [g^2] per configuration and gust component, by integrating
    the PSD and by the Lyapunov equation."""
    from ..analysis.spectra import variance_table

    rows = variance_table(_models(config, damping_factor))
    if json_out:
        print_json(rows)
        return
    t = Table(title="Gust-induced variances [g²] (PSD integral / Lyapunov)")
    for col in ("configuration", "gust", "σ²_nx PSD", "σ²_nx Lyap.", "σ²_nz PSD", "σ²_nz Lyap."):
        t.add_column(col, justify="right")
    for r in rows:
        t.add_row(r["configuration"], r["gust"], *(f"{r[k]:.4g}" for k in (
            "var_nx_psd", "var_nx_lyapunov", "var_nz_psd", "var_nz_lyapunov")))
    console().print(t)


@app.command()
def gust(
    config: Path | None = CONFIG_OPTION,
    seed: int = typer.Option(1, "--seed", help="Seed of the turbulence realisation."),
    t_final: float = typer.Option(60.0, "--t-final", help="Duration [s]."),
    sigma: float = typer.Option(1.0, "--sigma", help="Gust intensity sigma [m/s]."),
    length_scale: float = typer.Option(300.0, "--length-scale", help="Scale length L [m]."),
    out: Path = typer.Option(Path("."), "--out", help="Folder for the figure and CSV files."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Free vs fixed wing (and free wing with alpha control) in one Dryden turbulence field:
    n_z [g], alpha and wing deflection [deg], elevator [deg] (paper Fig. 9)."""
    from ..scenarios.turbulence import gust_encounter, plot_gust_encounter
    from ..validation import MAX_SIGMA, MAX_T_FINAL, number
    from ..validation import seed as check_seed

    check_seed(seed, "--seed")
    number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    number("--sigma", sigma, 0.0, MAX_SIGMA, unit="m/s")
    number("--length-scale", length_scale, 0.0, 1e6, low_open=True, unit="m")

    runs = gust_encounter(load_aircraft(config), t_final=t_final, seed=seed, sigma=sigma,
                          length_scale=length_scale)  # fmt: skip
    if json_out:
        print_json({case: {"end_reason": r.end_reason, **r.metrics} for case, r in runs.items()})
        return
    paths = plot_gust_encounter(runs, out / f"gust_seed{seed}")
    for case, r in runs.items():
        paths.append(r.to_csv(out / f"gust_seed{seed}_{case.replace('+', '_')}.csv"))
    t = Table(title=f"Dryden turbulence, seed {seed}: standard deviations")
    for col in ("case", "σ n_z [g]", "σ n_x [g]", "σ α [rad]", "σ α_wing [rad]",
                "σ elevator [rad]", "end"):
        t.add_column(col, justify="right")
    for case, r in runs.items():
        m = r.metrics
        t.add_row(case, *(f"{m[k]:.4g}" for k in ("std_n_z_g", "std_n_x_g", "std_alpha_rad",
                                                  "std_alpha_wing_rad", "std_elevator_rad")),
                  r.end_reason)  # fmt: skip
    c = console()
    c.print(t)
    c.print(f"wrote {', '.join(str(p) for p in paths)}")
