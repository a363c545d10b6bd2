"""The aerodynamic readings side by side (docs/aerodynamics.md, issue 25): the wing mode's
frequency and damping, sigma(n_z) in Dryden turbulence (sigma = 1 m/s, L = 300 m, u and w
gusts) of the fixed and the free wing (paper Fig. 10 configurations), and the n_z PSDs of
Fig. 10 under "quasi-steady" and "unsteady" (:mod:`freewing.aerodynamics.unsteady`); the
numbers of the report's section (:mod:`freewing.study.aero_stage`) as markdown tables.

Usage: python scripts/aero_models.py [--out docs/img/aero-models-psd.png]
"""

from __future__ import annotations

import argparse

import freewing as fw
from freewing.plotting import save
from freewing.study.aero_stage import MODELS, gust_sigmas, psd_figure, wing_modes


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/img/aero-models-psd.png")
    args = ap.parse_args()
    ac = fw.Aircraft.reference()
    print("| V m/s | model | wing mode rad/s | damping | k | short period rad/s | damping | "
          "aero-lag modes |\n|---:|---|---:|---:|---:|---:|---:|---:|")
    for r in wing_modes(ac):
        print(f"| {r['airspeed']:g} | {r['reading']} | {r['wing_frequency']:.2f} | "
              f"{r['wing_damping']:.4f} | {r['reduced_frequency']:.3f} | "
              f"{r['short_period_frequency']:.2f} | {r['short_period_damping']:.4f} | "
              f"{r['lag_modes']} |")
    sigmas, unstable, models = gust_sigmas(ac)
    print("\n| configuration | " + " | ".join(f"sigma(n_z) g, {am}" for am in MODELS)
          + " |\n|---|---:|---:|")
    for conf in sigmas[MODELS[0]]:
        cells = [f"{sigmas[am][conf]:.4f}" + (" (UNSTABLE: PSD integral of |H|^2)"
                                              if conf in unstable[am] else "")
                 for am in MODELS]  # fmt: skip
        print(f"| {conf} | " + " | ".join(cells) + " |")
    save(psd_figure(models), args.out)
    print(f"\nfigure: {args.out}")


if __name__ == "__main__":
    main()
