"""The "Beyond the paper: the aerodynamic reading" part of ``freewing reproduce`` (issue 25):
the paper's quasi-steady loads against the unsteady reading (Wagner and Küssner lags, apparent
mass: :mod:`freewing.aerodynamics.unsteady`), where a person looks first:

- the wing mode's frequency and damping (and the short period's) at 150 m/s and at the top
  of a zero-g arc (90 m/s), under the paper's quasi-steady model, the quasi-steady model with
  the thin-airfoil wing pitch damping, and the unsteady model, with the reduced frequency
  k = omega c / 2V;
- sigma(n_z) in Dryden turbulence (sigma = 1 m/s, L = 300 m, u and w gusts, 150 m/s) of the
  paper's four Fig. 10 configurations under both readings, a configuration with an unstable
  root flagged (its "variance" is the PSD integral of |H|^2, not a flight's);
- the Fig. 10 n_z PSDs of the fixed wing and of the free wing with both loops, both readings.

:func:`aerodynamics_study` returns result leaves ``{"value", "unit"}``, the figure (PNG
bytes) and no files. ``scripts/aero_models.py`` prints the same numbers as tables
(docs/aerodynamics.md).
"""

from __future__ import annotations

import io
import math

from .leaves import q

#: The readings compared.
MODELS = ("quasi-steady", "unsteady")
#: Airspeeds (m/s) of the mode table: level flight and the top of a zero-g arc.
MODE_AIRSPEEDS = (150.0, 90.0)


def thin_airfoil(aircraft):
    """The aircraft with the quasi-steady thin-airfoil wing pitch damping."""
    return aircraft.replace(**{"aerodynamic_model.wing_pitch_damping": "thin-airfoil"})


def wing_modes(aircraft, airspeeds=MODE_AIRSPEEDS) -> list[dict]:
    """Rows {airspeed, reading, wing mode (omega0, zeta, k), short period (omega0, zeta),
    number of aerodynamic-lag modes} under the three aerodynamic models of the module
    docstring."""
    import freewing as fw

    from ..analysis.modes import find, modes

    rows = []
    for V in airspeeds:
        for label, ac, am in (("quasi-steady (paper)", aircraft, "quasi-steady"),
                              ("quasi-steady, thin-airfoil pitch damping",
                               thin_airfoil(aircraft), "quasi-steady"),
                              ("unsteady", aircraft, "unsteady")):  # fmt: skip
            m = fw.FreeWing(ac, aero_model=am)
            ms = modes(fw.linearize(m, fw.trim(m, airspeed=V)), V)
            w, sp = find(ms, "wing"), find(ms, "short_period")
            rows.append({"airspeed": V, "reading": label,
                         "wing_frequency": w.natural_frequency, "wing_damping": w.damping,
                         "reduced_frequency": w.natural_frequency * ac.wing.mac / (2 * V),
                         "short_period_frequency": sp.natural_frequency,
                         "short_period_damping": sp.damping,
                         "lag_modes": sum(x.name == "aero_lag" for x in ms)})  # fmt: skip
    return rows


def gust_sigmas(aircraft, airspeed: float = 150.0) -> tuple[dict, dict, dict]:
    """({reading: {configuration: sigma(n_z) g over u and w gusts}}, {reading: {configuration:
    unstable eigenvalue}}, {reading: the gust models}) at ``airspeed``."""
    from ..analysis.spectra import CONFIGURATIONS, gust_models, unstable_configurations

    models = {am: gust_models(aircraft, airspeed=airspeed, aero_model=am) for am in MODELS}
    sigmas = {am: {c: math.sqrt(sum(g.variance_psd(c, gg, "n_z") for gg in ("u", "w")))
                   for c in CONFIGURATIONS} for am, g in models.items()}  # fmt: skip
    unstable = {am: unstable_configurations(g) for am, g in models.items()}
    return sigmas, unstable, models


def psd_figure(models: dict):
    """Fig. 10's n_z PSDs (w and u gusts) of the fixed wing and of the free wing with both
    loops, quasi-steady (solid) against unsteady (dashed): a matplotlib Figure."""
    import numpy as np

    from ..analysis.spectra import CONFIGURATIONS
    from ..plotting import plt

    omega = np.logspace(-1, 3, 800)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, gust in zip(axes, ("w", "u"), strict=True):
        for conf, color in ((CONFIGURATIONS[0], "tab:red"), (CONFIGURATIONS[-1], "tab:blue")):
            for am, style in (("quasi-steady", "-"), ("unsteady", "--")):
                ax.loglog(omega, models[am].psd(conf, gust, "n_z", omega), style, color=color,
                          label=f"{conf}, {am}")  # fmt: skip
        ax.set_xlabel("ω (rad/s)")
        ax.set_title(f"n_z PSD, {gust} gust (σ = 1 m/s, L = 300 m, 150 m/s)", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("S_nz (g² s/rad)")
    axes[0].set_ylim(1e-9, 1e-1)
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def aerodynamics_study(aircraft, airspeed: float = 150.0):
    """(data, figures, files) of the report section (module docstring)."""
    from ..plotting import plt

    modes_rows = [{"airspeed": q(r["airspeed"], "m/s"), "reading": r["reading"],
                   "wing_frequency": q(r["wing_frequency"], "rad/s"),
                   "wing_damping": q(r["wing_damping"], "-"),
                   "reduced_frequency": q(r["reduced_frequency"], "-"),
                   "short_period_frequency": q(r["short_period_frequency"], "rad/s"),
                   "short_period_damping": q(r["short_period_damping"], "-"),
                   "lag_modes": q(r["lag_modes"], "-")}
                  for r in wing_modes(aircraft)]  # fmt: skip
    sigmas, unstable, models = gust_sigmas(aircraft, airspeed)
    gust = [{"configuration": c, "reading": am, "sigma_nz": q(s, "g"),
             "unstable": c in unstable[am],
             "unstable_root": ([q(unstable[am][c].real, "1/s"), q(unstable[am][c].imag, "rad/s")]
                               if c in unstable[am] else None)}
            for am, by_c in sigmas.items() for c, s in by_c.items()]  # fmt: skip
    fig = psd_figure(models)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=130)
    plt.close(fig)
    data = {"modes": modes_rows, "gust": gust, "airspeed": q(airspeed, "m/s"),
            "sigma": q(1.0, "m/s"), "length_scale": q(300.0, "m")}
    return data, {"aerodynamics": {"png": buf.getvalue()}}, {}
