"""The figures' common ground, below every module that draws (scenarios, campaigns, report,
design): matplotlib on the Agg backend and its shared pyplot, the colours and names of the
configurations and control cases, the paper's panel layouts, panel letters, decimation of
long traces for drawing, and the atomic save of PNG and SVG.

Paper layouts (:data:`LAYOUTS`): Figs. 4/5 step responses 4 x 2, Figs. 7/8 reduced-g
trajectories 3 x 2, Fig. 9 flight through turbulence 4 x 1, Fig. 10 gust spectra 2 x 2.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .io import atomic_write  # noqa: E402

__all__ = ["CASE_LABELS", "COLOURS", "LAYOUTS", "envelope", "panel_title", "paper_panels",
           "plt", "running_envelope", "save"]  # fmt: skip

#: Colours of the configurations and control cases, the same in every figure.
COLOURS = {"free": "tab:blue", "fixed": "tab:red", "free+alpha": "tab:green",
           "free+alpha+nz": "tab:purple", "none": "tab:gray", "alpha": "tab:green",
           "alpha+nz": "tab:purple"}  # fmt: skip

#: Names of the control cases of the reduced-g trajectories, in words.
CASE_LABELS = {"none": "uncontrolled", "alpha": "alpha control",
               "alpha+nz": "alpha + n_z control"}  # fmt: skip

#: The paper's panel layouts: name -> (rows, columns, figure size in inches).
LAYOUTS = {
    "step": (4, 2, (11, 11)),  # Figs. 4, 5
    "reduced_g": (3, 2, (11, 10)),  # Figs. 7, 8
    "gust_encounter": (4, 1, (10, 11)),  # Fig. 9
    "gust_spectra": (2, 2, (11, 8)),  # Fig. 10
}


def paper_panels(layout: str, sharex: bool = True):
    """(figure, axes array) of one of the paper's :data:`LAYOUTS`."""
    rows, cols, size = LAYOUTS[layout]
    return plt.subplots(rows, cols, figsize=size, sharex=sharex)


def panel_title(ax, letter: str, text: str, fontsize: float = 9) -> None:
    """Title a panel "<letter>) <text>", left-aligned, as the paper letters its panels."""
    ax.set_title(f"{letter}) {text}", loc="left", fontsize=fontsize)


def envelope(t, y, points: int = 2000):
    """(t, lower, upper) of ``y`` over about ``points`` equal bins of the samples: the min/max
    envelope that draws a trace too dense for the page (e.g. 800 Hz for 60 s) without losing
    its peaks; traces already short enough come back unchanged (lower = upper = y)."""
    t, y = np.asarray(t), np.asarray(y)
    n = len(y)
    if n <= 2 * points:
        return t, y, y
    edges = np.linspace(0, n, points + 1).astype(int)
    lo = np.minimum.reduceat(y, edges[:-1])
    hi = np.maximum.reduceat(y, edges[:-1])
    mid = t[(edges[:-1] + edges[1:] - 1) // 2]
    return mid, lo, hi


def running_envelope(t, y, width: float):
    """(lower, upper) of ``y`` (times ``t`` s, evenly spaced): its running mean over a window of
    ``width`` s plus the running min and max of what is left about that mean, smoothed over
    half the window. A window of about two periods of a fast oscillation draws it as a band of
    its amplitude around the slow motion, and a slow curve (even a steep one) as one line."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d, uniform_filter1d

    t, y = np.asarray(t, float), np.asarray(y, float)
    n = max(1, int(round(width / float(t[1] - t[0])))) if len(t) > 1 else 1
    mean = uniform_filter1d(y, n, mode="nearest")
    rest = y - mean
    m = max(1, n // 2)
    lo = mean + uniform_filter1d(minimum_filter1d(rest, n, mode="nearest"), m, mode="nearest")
    hi = mean + uniform_filter1d(maximum_filter1d(rest, n, mode="nearest"), m, mode="nearest")
    return np.minimum(lo, y), np.maximum(hi, y)


def save(fig, path: str | Path, formats: Sequence[str] = ("png",), dpi: int = 130,
         bbox_inches: str | None = "tight") -> list[Path]:
    """Save ``fig`` as path.<fmt> for each format (a .png/.svg/.pdf ending of ``path`` is
    dropped first), atomically; close it; return the paths.
    ``bbox_inches`` None keeps the figure's own size (figures with a constrained layout)."""
    path = Path(path)
    if path.suffix.lower() in (".png", ".svg", ".pdf"):
        path = path.with_suffix("")
    out = []
    for fmt in formats:
        target = path.with_name(f"{path.name}.{fmt}")  # "0.38g" is no suffix to replace
        atomic_write(target, lambda p, f=fmt: fig.savefig(p, format=f, dpi=dpi,
                                                         bbox_inches=bbox_inches))
        out.append(target)
    plt.close(fig)
    return out
