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

    return gust_models(load_aircraft(config), damping_factor=damping_factor)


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
