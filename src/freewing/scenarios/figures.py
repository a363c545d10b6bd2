"""The figure of the reduced-gravity scenarios in the layout of the paper's Figs. 7a-f and
8a-f: (a) n_z uncontrolled vs alpha control, (b) n_z alpha vs alpha + n_z control, (c)
elevator, (d) hinge moment, (e) fuselage angle of attack, (f) wing deflection theta_w. The n_z
axes are clipped to the set-point +- :data:`NZ_RANGE` g, with an inset of the whole range over
the first seconds (the runs start in 1 g flight); dotted black: the set-point; dotted in each
case's colour: the end of its usable window (if before the run's end, see
:func:`freewing.scenarios.metrics.window_end`). Used by ``freewing simulate`` and the report."""

from __future__ import annotations

import math
from pathlib import Path

from ..plotting import CASE_LABELS, COLOURS, panel_title, paper_panels, save

#: Half-height (g) of the n_z axes about the set-point.
NZ_RANGE = 0.15
#: Seconds shown in the n_z insets (the entry from 1 g).
INSET_SECONDS = 4.0

#: Line style per case: the uncontrolled case wide and pale underneath, so that it stays
#: visible where another case draws the same curve (the hinge moment of "none" and "alpha").
_STYLE = {"none": {"lw": 2.6, "alpha": 0.55, "ls": "-", "zorder": 1},
          "alpha": {"lw": 1.1, "ls": "--", "zorder": 3},
          "alpha+nz": {"lw": 1.0, "ls": "-", "zorder": 2}}  # fmt: skip

#: (title, y label, cases shown (None: all), quantity, scale to the plotted unit).
_PANELS = (
    ("n_z, uncontrolled vs alpha control", "n_z [g]", ("none", "alpha"), "n_z", 1.0),
    ("n_z, alpha vs alpha + n_z control", "n_z [g]", ("alpha", "alpha+nz"), "n_z", 1.0),
    ("elevator deflection", "δe [deg]", None, "elevator", 180 / math.pi),
    ("hinge moment (actuator)", "M [N m]", None, "hinge_moment", 1.0),
    ("fuselage angle of attack", "α [deg]", None, "alpha", 180 / math.pi),
    ("wing deflection", "θ_w [deg]", None, "theta_w", 180 / math.pi),
)  # fmt: skip


def reduced_g_figure(results: dict, g_level: float | None = None, title: str | None = None):
    """The six-panel figure (matplotlib Figure) of {case: SimulationResult} (cases of
    :data:`freewing.scenarios.CASES`); ``g_level`` (g) defaults to the runs' metrics."""
    if g_level is None:
        any_res = next(iter(results.values()))
        g_level = any_res.metrics["g_level"] if any_res.metrics else None
    fig, axes = paper_panels("reduced_g")
    for ax, letter, (name, ylabel, cases, key, scale) in zip(axes.ravel(), "abcdef", _PANELS,
                                                              strict=True):  # fmt: skip
        shown = {c: r for c, r in results.items() if cases is None or c in cases}
        for case, res in shown.items():
            ax.plot(res.time, res[key] * scale, color=COLOURS.get(case),
                    label=CASE_LABELS.get(case, case), **_STYLE.get(case, {"lw": 1.0}))
        if key == "hinge_moment" and _same(shown, "none", "alpha", key):
            ax.plot([], [], " ", label="(uncontrolled = alpha control here)")
        if key == "n_z":
            _window_ends(ax, shown)
            if g_level is not None:
                ax.axhline(g_level, color="k", lw=0.7, ls=":", label="set-point")
                ax.set_ylim(g_level - NZ_RANGE, g_level + NZ_RANGE)
                _inset(ax, shown, g_level)
        panel_title(ax, letter, name)
        ax.set_ylabel(ylabel)
        ax.grid(True, lw=0.3)
        if key == "n_z":  # above the curves, clear of the inset (upper right)
            ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(0.07, 1.0),
                      framealpha=0.9)
        else:
            ax.legend(fontsize=7, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    note = (f"n_z axes: set-point ± {NZ_RANGE:g} g; insets: the first {INSET_SECONDS:g} s, "
            "whole range (the runs enter from 1 g)")  # fmt: skip
    fig.suptitle(f"{title}\n{note}" if title else note, fontsize=11)
    fig.tight_layout()
    return fig


def _same(results: dict, a: str, b: str, key: str) -> bool:
    import numpy as np

    if a not in results or b not in results or len(results[a].time) != len(results[b].time):
        return False
    return bool(np.allclose(results[a][key], results[b][key], rtol=1e-6, atol=1e-9))


def _window_ends(ax, results: dict) -> None:
    for case, res in results.items():
        end = (res.metrics or {}).get("window_end_s")
        if end is not None and end < res.end_time:
            ax.axvline(end, color=COLOURS.get(case), lw=0.8, ls=":",
                       label=f"usable window ends, {CASE_LABELS.get(case, case)}")


def _inset(ax, results: dict, g_level: float) -> None:
    """The whole n_z range over the first :data:`INSET_SECONDS` s, upper right (above the
    set-point, where no case is after its entry)."""
    inset = ax.inset_axes([0.71, 0.58, 0.27, 0.30])
    for case, res in results.items():
        k = res.time <= INSET_SECONDS
        inset.plot(res.time[k], res["n_z"][k], color=COLOURS.get(case), lw=0.9,
                   ls=_STYLE.get(case, {}).get("ls", "-"))  # fmt: skip
    inset.axhline(g_level, color="k", lw=0.6, ls=":")
    inset.set_xlim(0.0, INSET_SECONDS)
    inset.tick_params(labelsize=6)
    inset.set_title(f"0–{INSET_SECONDS:g} s, whole range [g]", fontsize=6)
    inset.grid(True, lw=0.3)


def plot_cases(results: dict, path, title: str | None = None, formats=("png",)) -> Path:
    """Write :func:`reduced_g_figure` to ``path`` in ``formats`` (atomically); returns the
    path of the first format's file (the PNG by default)."""
    return save(reduced_g_figure(results, title=title), Path(path), formats)[0]
