"""Figures of the reduced-gravity scenarios in the layout of the paper's Figs. 7a-f and 8a-d:
(a) n_z uncontrolled vs alpha control, (b) n_z alpha vs alpha + n_z control, (c) elevator,
(d) hinge moment, (e) fuselage angle of attack, (f) wing attitude theta_w. Dotted: the
set-point and the end of each case's usable window (if before the run's end). PNG, Agg backend."""

from __future__ import annotations

import math
from pathlib import Path

_LABELS = {"none": "uncontrolled", "alpha": "alpha control", "alpha+nz": "alpha + n_z control"}
_STYLE = {"none": ("tab:gray", "-"), "alpha": ("tab:blue", "--"), "alpha+nz": ("tab:red", "-")}


def plot_cases(results: dict, path, title: str | None = None) -> Path:
    """Write the six-panel figure of {case: SimulationResult} (cases of
    :data:`freewing.scenarios.CASES`) to ``path`` (PNG, atomically); returns the path."""
    from matplotlib.figure import Figure

    from ..plotting import save

    fig = Figure(figsize=(11, 10), layout="constrained")
    ax = fig.subplots(3, 2, sharex=True).ravel()
    any_res = next(iter(results.values()))
    g_level = any_res.metrics["g_level"] if any_res.metrics else None
    panels = [
        ("(a) normal specific acceleration", "n_z [g]", ("none", "alpha"), "n_z", 1.0),
        ("(b) normal specific acceleration", "n_z [g]", ("alpha", "alpha+nz"), "n_z", 1.0),
        ("(c) elevator deflection", "delta_e [deg]", None, "elevator", 180 / math.pi),
        ("(d) hinge moment (actuator)", "M [N m]", None, "hinge_moment", 1.0),
        ("(e) fuselage angle of attack", "alpha [deg]", None, "alpha", 180 / math.pi),
        ("(f) wing attitude", "theta_w [deg]", None, "theta_w", 180 / math.pi),
    ]  # fmt: skip
    for a, (name, ylabel, cases, key, scale) in zip(ax, panels, strict=True):
        for case, res in results.items():
            if cases is not None and case not in cases:
                continue
            color, ls = _STYLE.get(case, (None, "-"))
            a.plot(res.time, res[key] * scale, color=color, ls=ls, lw=1.0,
                   label=_LABELS.get(case, case))  # fmt: skip
            if key == "n_z" and res.metrics and res.metrics["window_end_s"] < res.end_time:
                a.axvline(res.metrics["window_end_s"], color=color, lw=0.6, ls=":")
        if key == "n_z" and g_level is not None:
            a.axhline(g_level, color="k", lw=0.6, ls=":")
            a.set_ylim(g_level - 0.15, g_level + 0.15)
        a.set_title(name, fontsize=10, loc="left")
        a.set_ylabel(ylabel)
        a.grid(True, lw=0.3)
        a.legend(fontsize=8, loc="best")
    for a in ax[-2:]:
        a.set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    return save(fig, path, ("png",), dpi=110, bbox_inches=None)[0]
