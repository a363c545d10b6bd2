"""The aerodynamic readings side by side (docs/aerodynamics.md, issue 25): the wing mode's
frequency and damping, sigma(n_z) in Dryden turbulence (sigma = 1 m/s, L = 300 m, u and w
gusts) of the fixed and the free wing (paper Fig. 10 configurations), and the n_z PSDs of
Fig. 10 under "quasi-steady" and "unsteady" (:mod:`freewing.aerodynamics.unsteady`).

Usage: python scripts/aero_models.py [--out docs/img/aero-models-psd.png]
Prints markdown tables; writes the figure.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import freewing as fw
from freewing.analysis.modes import find, modes
from freewing.analysis.spectra import CONFIGURATIONS, gust_models, unstable_configurations
from freewing.plotting import plt, save

MODELS = ("quasi-steady", "unsteady")


def thin_airfoil(ac):
    """The aircraft with the quasi-steady thin-airfoil wing pitch damping."""
    return ac.replace(**{"aerodynamic_model.wing_pitch_damping": "thin-airfoil"})


def wing_modes(ac, airspeeds):
    rows = []
    for V in airspeeds:
        for label, a, am in (("quasi-steady (paper: ac plunge damping)", ac, "quasi-steady"),
                             ("quasi-steady thin-airfoil", thin_airfoil(ac), "quasi-steady"),
                             ("unsteady", ac, "unsteady")):  # fmt: skip
            m = fw.FreeWing(a, aero_model=am)
            ms = modes(fw.linearize(m, fw.trim(m, airspeed=V)), V)
            w, sp = find(ms, "wing"), find(ms, "short_period")
            k = w.natural_frequency * a.wing.mac / (2 * V)
            rows.append((V, label, w.natural_frequency, w.damping, k, sp.natural_frequency,
                         sp.damping, sum(x.name == "aero_lag" for x in ms)))  # fmt: skip
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/img/aero-models-psd.png")
    args = ap.parse_args()
    ac = fw.Aircraft.reference()
    print("| V m/s | model | wing mode rad/s | damping | k | short period rad/s | damping | "
          "aero-lag modes |\n|---:|---|---:|---:|---:|---:|---:|---:|")
    for r in wing_modes(ac, (150.0, 90.0)):
        print(f"| {r[0]:g} | {r[1]} | {r[2]:.2f} | {r[3]:.4f} | {r[4]:.3f} | {r[5]:.2f} | "
              f"{r[6]:.4f} | {r[7]} |")
    models = {am: gust_models(ac, airspeed=150.0, aero_model=am) for am in MODELS}
    print("\n| configuration | " + " | ".join(f"sigma(n_z) g, {am}" for am in MODELS)
          + " |\n|---|---:|---:|")
    flags = {am: unstable_configurations(g) for am, g in models.items()}
    for conf in CONFIGURATIONS:
        cells = []
        for am, g in models.items():
            s = math.sqrt(sum(g.variance_psd(conf, gg, "n_z") for gg in ("u", "w")))
            cells.append(f"{s:.4f}" + (" (UNSTABLE: PSD integral of |H|^2)" if conf in flags[am]
                                       else ""))  # fmt: skip
        print(f"| {conf} | " + " | ".join(cells) + " |")
    omega = np.logspace(-1, 3, 800)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, gust in zip(axes, ("w", "u"), strict=True):
        for conf, color in (("fixed", "tab:red"), ("free+alpha+moment", "tab:blue")):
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
    save(fig, args.out)
    print(f"\nfigure: {args.out}")


if __name__ == "__main__":
    main()
