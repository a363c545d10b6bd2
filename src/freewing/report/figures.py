"""Figures of the study (matplotlib, Agg backend), written atomically as PNG (and SVG)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..io import atomic_write  # noqa: E402

#: Colours of the configurations, used in every figure.
COLOURS = {"free": "tab:blue", "fixed": "tab:red", "free+alpha": "tab:green",
           "free+alpha+moment": "tab:purple", "none": "tab:gray", "alpha": "tab:green",
           "alpha+nz": "tab:purple"}  # fmt: skip

_LABELS = {
    "alpha": ("fuselage α", "deg", np.degrees),
    "theta": ("pitch θ", "deg", np.degrees),
    "airspeed": ("airspeed V", "m/s", None),
    "q": ("pitch rate q", "deg/s", np.degrees),
    "n_z": ("normal specific acceleration n_z", "g", None),
    "n_x": ("longitudinal specific acceleration n_x", "g", None),
    "theta_w": ("wing deflection θ_w", "deg", np.degrees),
    "s": ("hinge rate s", "deg/s", np.degrees),
}


def save(fig, path: str | Path, formats: Sequence[str] = ("png",), dpi: int = 130) -> list[Path]:
    """Save ``fig`` as path.<fmt> for each format, atomically; close it; return the paths."""
    path = Path(path)
    out = []
    for fmt in formats:
        target = path.with_suffix(f".{fmt}")
        atomic_write(target, lambda p, f=fmt: fig.savefig(p, format=f, dpi=dpi,
                                                         bbox_inches="tight"))
        out.append(target)
    plt.close(fig)
    return out


def step_figure(responses: dict, title: str):
    """Paper Figs. 4/5 layout: four panels (α and θ; V and q; n_z and n_x; θ_w and s), each
    with two quantities on twin axes; ``responses`` maps a label ("free", "fixed") to a
    :class:`freewing.analysis.step.StepResponse`. Nonlinear solid, linear dashed."""
    pairs = [("alpha", "theta"), ("airspeed", "q"), ("n_z", "n_x"), ("theta_w", "s")]
    fig, axes = plt.subplots(4, 2, figsize=(11, 11), sharex=True)
    for row, pair in enumerate(pairs):
        for col, key in enumerate(pair):
            ax = axes[row, col]
            label, unit, conv = _LABELS[key]
            for name, resp in responses.items():
                c = COLOURS.get(name, None)
                nl = resp.nonlinear[key]
                li = resp.linear[key]
                if conv is not None:
                    nl, li = conv(nl), conv(li)
                ax.plot(resp.time, nl, color=c, lw=1.4, label=f"{name}, nonlinear")
                ax.plot(resp.time, li, color=c, lw=1.0, ls="--", label=f"{name}, linear")
            ax.set_ylabel(f"Δ{label} [{unit}]")
            ax.grid(alpha=0.3)
            ax.set_title(f"{'abcd'[row]}) {label}", fontsize=9, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=7, loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def psd_figure(models, omega=None):
    """Paper Fig. 10 layout: S_nxnx and S_nznz for u-gusts (a, b) and w-gusts (c, d), the four
    configurations, log-log, per rad/s."""
    from ..analysis.spectra import CONFIGURATIONS

    omega = np.logspace(-3, 2.5, 2000) if omega is None else omega
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for row, gust in enumerate(("u", "w")):
        for col, resp in enumerate(("n_x", "n_z")):
            ax = axes[row, col]
            for conf in CONFIGURATIONS:
                ax.loglog(omega, models.psd(conf, gust, resp, omega), color=COLOURS[conf],
                          lw=1.2, label=conf)  # fmt: skip
            sub = "x" if resp == "n_x" else "z"
            ax.set_title(f"{'abcd'[2 * row + col]}) S_n{sub}n{sub}, {gust}-gust", loc="left",
                         fontsize=9)  # fmt: skip
            ax.set_ylabel(f"S_n{sub}n{sub} [g² s/rad]")
            ax.grid(alpha=0.3, which="both")
    for ax in axes[-1]:
        ax.set_xlabel("ω [rad/s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"Power spectral densities in Dryden turbulence (L = "
                 f"{models.turbulence.length_scales['w']:g} m, σ = "
                 f"{models.turbulence.sigmas['w']:g} m/s, V = {models.turbulence.airspeed:g} m/s)")
    fig.tight_layout()
    return fig
