"""``freewing psd`` and ``freewing variance``: gust sensitivity in the frequency domain."""

from __future__ import annotations

from pathlib import Path

import typer

from .app import app
from .common import (
    CONFIG_OPTION,
    JSON_OPTION,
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

#: Units of ``freewing variance --json``.
VARIANCE_UNITS = {"var_nx_psd": "g^2", "var_nx_lyapunov": "g^2", "var_nz_psd": "g^2",
                  "var_nz_lyapunov": "g^2"}  # fmt: skip

DAMPING_OPTION = typer.Option(
    20.0, "--damping-factor",
    help="Extra mechanical hinge damping of the free wing, in multiples of its aerodynamic "
         "damping [-] (paper: 20).",
)  # fmt: skip


THRUST_OPTION = typer.Option(
    "frozen", "--thrust",
    help="frozen: thrust at trim (the reading of the paper's Fig. 10, as `freewing reproduce` "
         "shows); held: thrust holds n_x through the engine lag (the paper's trajectories: "
         "thrust compensates drag).",
)  # fmt: skip


def _models(config, damping_factor, thrust="frozen"):
    """The gust models and a one-line note on every unstable closed loop (stderr)."""
    from ..analysis.spectra import gust_models, unstable_configurations
    from ..validation import number

    number("--damping-factor", damping_factor, 0.0, 1e4, low_open=True)
    models = gust_models(load_aircraft(config), damping_factor=damping_factor, thrust=thrust)
    unstable = unstable_configurations(models)
    for name, eig in unstable.items():
        typer.echo(f"warning: configuration {name!r} has an unstable mode (eigenvalue "
                   f"{eig.real:.4g}{eig.imag:+.4g}j 1/s): its variances are unbounded (Lyapunov "
                   "NaN); its PSD is |H(jω)|² S_gg, the paper's frequency-domain quantity, "
                   "not the spectrum of a stationary response", err=True)
    return models, unstable


#: Units of ``freewing psd --json``.
PSD_UNITS = {"peak_psd_nz": "g^2 s/rad", "peak_frequency": "rad/s", "var_nz_psd": "g^2",
             "var_nx_psd": "g^2"}  # fmt: skip


@app.command()
def psd(
    config: Path | None = CONFIG_OPTION,
    out: Path | None = out_option(None, "Folder for the figures (PNG and SVG); default: the "
                                  "./freewing-psd, none with --json."),
    damping_factor: float = DAMPING_OPTION,
    thrust: str = THRUST_OPTION,
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Progress bar on "
                                  "stderr."),
    json_out: bool = JSON_OPTION,
) -> None:
    """PSDs of n_x, n_z [g^2 s/rad] for u and w Dryden gusts (L 300 m, sigma 1 m/s) and the
    gust transfer functions [g/(m/s)], four configurations (paper Fig. 10); the table: each
    PSD's peak and its frequency, and the variances."""
    import numpy as np

    from ..analysis.spectra import CONFIGURATIONS, GUSTS
    from ..progress import progress_bar
    from ..validation import number

    number("--damping-factor", damping_factor, 0.0, 1e4, low_open=True)  # before the bar
    folder = json_folder(out, json_out, results_folder("psd"))
    omega = np.logspace(-3.0, 2.5, 2000)  # rad/s, the figure's grid
    paths, rows = [], []
    with progress_bar("psd", 3 if folder is not None else 2, progress) as advance:
        models, unstable = _models(config, damping_factor, thrust)
        advance(note="closed loops")
        for conf in CONFIGURATIONS:
            for gust in GUSTS:
                s_nz = models.psd(conf, gust, "n_z", omega)
                k = int(np.argmax(s_nz))
                rows.append({"configuration": conf, "gust": gust,
                             "peak_psd_nz": float(s_nz[k]), "peak_frequency": float(omega[k]),
                             "var_nz_psd": models.variance_psd(conf, gust, "n_z"),
                             "var_nx_psd": models.variance_psd(conf, gust, "n_x"),
                             "unstable": conf in unstable})  # fmt: skip
        advance(note="spectra")
        if folder is not None:
            from ..rendering.figures import psd_figure, save, transfer_figure

            formats = ("png", "svg")
            paths = save(psd_figure(models), folder / "psd", formats) + save(
                transfer_figure(models), folder / "transfer", formats)
            advance(note="figures")
    if json_out:
        print_json({"rows": rows}, units=PSD_UNITS, files=paths)
        return
    t = table("Gust spectra (Dryden u, w): peak of S_nz, its frequency, variances")
    for col in ("configuration", "gust", "peak [g² s/rad]", "at ω [rad/s]", "σ²_nz [g²]",
                "σ²_nx [g²]"):
        t.add_column(col, justify="left" if col in ("configuration", "gust") else "right")
    for r in rows:
        t.add_row(r["configuration"] + (" (unstable)" if r["unstable"] else ""), r["gust"],
                  *(f"{r[k]:.4g}" for k in ("peak_psd_nz", "peak_frequency", "var_nz_psd",
                                            "var_nx_psd")))  # fmt: skip
    con = console()
    con.print(t)
    for p in paths:
        con.print(f"wrote {p}", soft_wrap=True)


@app.command()
def variance(
    config: Path | None = CONFIG_OPTION,
    damping_factor: float = DAMPING_OPTION,
    thrust: str = THRUST_OPTION,
    json_out: bool = JSON_OPTION,
) -> None:
    """Variances of n_x and n_z [g^2] per configuration and gust component, by integrating
    the PSD and by the Lyapunov equation, and within the band a 20 s arc sees (omega >=
    2 pi / 20 s)."""
    from ..analysis.spectra import band_variance_table, variance_table

    models, unstable = _models(config, damping_factor, thrust)
    rows, band = variance_table(models), band_variance_table(models)
    if json_out:
        print_json({"thrust": thrust, "variances": rows, "band_variances": band,
                    "unstable": {k: [v.real, v.imag] for k, v in unstable.items()}},
                   units={**VARIANCE_UNITS, "var_nx_band": "g^2", "var_nz_band": "g^2",
                          "omega_min_rad_s": "rad/s", "unstable": "1/s (real, imaginary part "
                          "of the most unstable eigenvalue)"})  # fmt: skip
        return
    t = table(f"Gust-induced variances [g²], all frequencies (thrust {thrust}): PSD and "
              "Lyapunov")
    for col in ("configuration", "gust", "σ²_nx PSD", "σ²_nx Lyap.", "σ²_nz PSD", "σ²_nz Lyap."):
        t.add_column(col, justify="left" if col == "configuration" else "right")
    for r in rows:
        t.add_row(r["configuration"], r["gust"], *(f"{r[k]:.4g}" for k in (
            "var_nx_psd", "var_nx_lyapunov", "var_nz_psd", "var_nz_lyapunov")))
    console().print(t)
    b = table(f"Within the band a 20 s arc sees (ω ≥ {band[0]['omega_min_rad_s']:.3g} rad/s) "
              "[g²]")  # fmt: skip
    for col in ("configuration", "gust", "σ²_nx band", "σ²_nz band"):
        b.add_column(col, justify="left" if col == "configuration" else "right")
    for r in band:
        b.add_row(r["configuration"], r["gust"], f"{r['var_nx_band']:.4g}",
                  f"{r['var_nz_band']:.4g}")
    console().print(b)


@app.command()
def gust(
    config: Path | None = CONFIG_OPTION,
    seed: int = typer.Option(1, "--seed", help="Seed of the turbulence realisation."),
    t_final: float = typer.Option(60.0, "--t-final", help="Duration [s]."),
    sigma: float = typer.Option(1.0, "--sigma", help="Gust intensity sigma [m/s]."),
    length_scale: float = typer.Option(300.0, "--length-scale", help="Scale length L [m]."),
    out: Path | None = out_option(None, "Folder for the figure (PNG, SVG) and the runs "
                                  "(Parquet, sampled at 50 Hz unless --full-rate); default: "
                                  "./freewing-gust, none with --json."),
    full_rate: bool = typer.Option(False, "--full-rate", help="Keep every integration step "
                                   "(800 Hz) in the Parquet files (about 16 times larger)."),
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
    from ..simulation import KEPT_RATE

    runs = gust_encounter(load_aircraft(config), t_final=t_final, seed=seed, sigma=sigma,
                          length_scale=length_scale)  # fmt: skip
    folder = json_folder(out, json_out, results_folder("gust"))
    paths = [] if folder is None else plot_gust_encounter(runs, folder / f"gust_seed{seed}")
    for case, r in runs.items():
        if folder is not None:
            paths.append(r.to_parquet(folder / f"gust_seed{seed}_{case.replace('+', '_')}"
                                      ".parquet", rate=None if full_rate else KEPT_RATE))
    stability = flag_unstable(runs)
    if json_out:
        print_json({"cases": {case: {"end_reason": r.end_reason, **r.metrics}
                              for case, r in runs.items()}},
                   stability=stability, files=paths)  # fmt: skip
        return
    t = table(f"Dryden turbulence, seed {seed}: standard deviations")
    for col in ("case", "σ n_z [g]", "σ n_x [g]", "σ α [rad]", "σ α_wing [rad]",
                "σ δe [rad]", "end"):
        t.add_column(col, justify="left" if col in ("case", "end") else "right")
    for case, r in runs.items():
        m = r.metrics
        mark = stability_mark(r)
        held = "alpha" not in case  # no elevator loop: the elevator is held, σ δe = 0 exactly
        t.add_row(case + (f" ({mark})" if mark else ""),
                  *(f"{m[k]:.4g}" for k in ("std_n_z_g", "std_n_x_g", "std_alpha_rad",
                                            "std_alpha_wing_rad")),
                  "0 (held)" if held else f"{m['std_elevator_rad']:.4g}", r.end_reason)
    c = console()
    c.print(t)
    for p in paths:
        c.print(f"wrote {p}", soft_wrap=True)
