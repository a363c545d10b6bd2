"""Figures of design studies (matplotlib, Agg): the objective over a sweep (a line for one
parameter, a contour map with the infeasible region hatched for two or more), the
sensitivity bars, and the convergence history of an optimisation."""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Rectangle

from ..plotting import plt

#: Marker colour of each reason a point is infeasible.
STATUS_COLOURS = {"config": "tab:gray", "trim": "tab:brown", "unstable": "tab:red",
                  "variance": "tab:pink", "damping": "tab:orange", "lateral": "tab:olive"}


def _label(p) -> str:
    return f"{p.name} [{p.unit}]"


def _objective_label(study) -> str:
    w = f" + {study.weight_nx:g} σ_nx" if study.weight_nx else ""
    return f"σ_nz{w} [g] ({study.configuration})"


def sweep_figure(result):
    """The objective over the sweep; None if no parameter takes more than one value. With more
    than two swept parameters the map shows, for each pair of values of the first two, the
    least feasible objective over the others."""
    swept = [i for i, v in enumerate(result.values) if len(v) > 1]
    if not swept:
        return None
    if len(swept) == 1:
        return _line(result, result.parameters[swept[0]])
    return _contour(result, result.parameters[swept[0]], result.parameters[swept[1]],
                    len(swept) > 2)  # fmt: skip


def _mark_infeasible(ax, x, y, status):
    for st, colour in STATUS_COLOURS.items():
        sel = status == st
        if np.any(sel):
            ax.plot(x[sel], y[sel], "x", color=colour, ms=7, mew=1.6, label=f"infeasible: {st}")


def _line(result, p):
    t = result.table.sort_values(p.name)
    x, obj = t[p.name].to_numpy(), t["objective"].to_numpy()
    ok = t["feasible"].to_numpy()
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})  # fmt: skip
    ax.plot(x, np.where(ok, obj, np.nan), "o-", color="tab:blue", label="feasible")
    ax.plot(x[~ok], obj[~ok], "o", mfc="none", color="tab:orange",
            label="computable, misses a requirement")  # fmt: skip
    y0 = np.nanmin(obj) if np.any(np.isfinite(obj)) else 0.0
    no_obj = ~np.isfinite(obj)
    _mark_infeasible(ax, x[no_obj], np.full(no_obj.sum(), y0), t["status"].to_numpy()[no_obj])
    for xi in x[~ok]:
        ax.axvspan(xi - 0.5 * _spacing(x), xi + 0.5 * _spacing(x), color="0.85", zorder=0,
                   hatch="//", fill=False, lw=0)  # fmt: skip
    _reference(ax, result, p.name, "objective")
    ax.set_ylabel(_objective_label(result.study))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax2.plot(x, t["damping_margin"], "o-", color="tab:green", label="longitudinal")
    if result.study.lateral:
        ax2.plot(x, t["lateral_margin"], "s--", color="tab:olive", label="lateral")
    ax2.axhline(0.0, color="k", lw=0.8)
    ax2.set_ylabel(f"damping margin\n(ζ_min − {result.study.min_damping:g})")
    ax2.set_xlabel(_label(p))
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle("Design sweep: gust response (Dryden u + w) and stability margin")
    return fig


def _edges(v) -> np.ndarray:
    """Cell edges around sorted grid values (midpoints, half a spacing beyond the ends)."""
    mid = 0.5 * (v[1:] + v[:-1])
    d = np.diff(v) if len(v) > 1 else np.array([1.0])
    return np.concatenate([[v[0] - 0.5 * d[0]], mid, [v[-1] + 0.5 * d[-1]]])


def _spacing(x) -> float:
    d = np.diff(np.unique(x))
    return float(d.min()) if len(d) else 1.0


def _reference(ax, result, xname, yname):
    rx, ry = result.reference[xname], result.reference[yname]
    if np.isfinite(rx) and np.isfinite(ry):
        ax.plot(rx, ry, "*", color="k", ms=13, label="reference design", zorder=5)


def _contour(result, px, py, reduced: bool):
    t = result.table.assign(obj=result.table["objective"].where(result.table["feasible"]))
    grid = t.groupby([px.name, py.name])["obj"].min().unstack(px.name)
    xs, ys = grid.columns.to_numpy(), grid.index.to_numpy()
    Z = grid.to_numpy()
    X, Y = np.meshgrid(xs, ys)
    fig, ax = plt.subplots(figsize=(8, 6.2))
    Zm = np.ma.masked_invalid(Z)
    if Zm.count():
        mesh = ax.pcolormesh(X, Y, Zm, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=_objective_label(result.study))
    if Zm.count() >= 4 and min(Z.shape) >= 2:
        lines = ax.contour(X, Y, Zm, levels=10, colors="k", linewidths=0.5)
        ax.clabel(lines, fontsize=7, fmt="%.3g")
    xe, ye = _edges(xs), _edges(ys)
    for j, i in zip(*np.nonzero(~np.isfinite(Z)), strict=True):
        ax.add_patch(Rectangle((xe[i], ye[j]), xe[i + 1] - xe[i], ye[j + 1] - ye[j],
                               fill=False, hatch="///", edgecolor="0.6", lw=0.0))
    if reduced:
        first = t.sort_values("feasible", ascending=False).groupby([px.name, py.name]).first()
        pts = first.reset_index()
    else:
        pts = t
    ok = pts["feasible"].to_numpy()
    ax.plot(pts[px.name][ok], pts[py.name][ok], ".", color="w", ms=3)
    _mark_infeasible(ax, pts[px.name].to_numpy()[~ok], pts[py.name].to_numpy()[~ok],
                     pts["status"].to_numpy()[~ok])  # fmt: skip
    _reference(ax, result, px.name, py.name)
    best = result.best()
    if best is not None:
        ax.plot(best[px.name], best[py.name], "o", mfc="none", mec="tab:red", ms=14, mew=2,
                label=f"best feasible, {best['objective']:.4g} g")  # fmt: skip
    ax.set_xlabel(_label(px))
    ax.set_ylabel(_label(py))
    note = " (least over the other swept parameters)" if reduced else ""
    ax.set_title(f"Design sweep: {_objective_label(result.study)}{note}\n"
                 "hatched cells: no feasible design", fontsize=10)  # fmt: skip
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
    return fig


def sensitivity_figure(sens, study):
    """Normalised sensitivities (R / sigma) d sigma / d p of sigma_nz and sigma_nx at the
    reference design, one pair of bars per swept parameter."""
    fig, ax = plt.subplots(figsize=(7.5, 0.6 * len(sens) + 1.8))
    y = np.arange(len(sens))
    ax.barh(y - 0.18, sens["normalised_nz"], height=0.36, color="tab:blue", label="σ_nz")
    ax.barh(y + 0.18, sens["normalised_nx"], height=0.36, color="tab:orange", label="σ_nx")
    ax.set_yticks(y, [f"{p}\n(ref {v:.4g})" for p, v in zip(sens["parameter"], sens["value"],
                                                             strict=True)])  # fmt: skip
    ax.axvline(0.0, color="k", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("relative change of σ across the swept range, (R/σ) dσ/dp [-]")
    ax.set_title(f"Sensitivity at the reference design ({study.configuration}), "
                 "central differences", fontsize=10)  # fmt: skip
    ax.legend(fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    return fig


def convergence_figure(history, reference_objective: float, method: str):
    """Objective of every evaluation (feasible dots, infeasible crosses at the bottom), the
    best feasible so far, and the reference design's objective."""
    fig, ax = plt.subplots(figsize=(8, 4.8))
    k = np.arange(1, len(history) + 1)
    obj = history["objective"].to_numpy()
    ok = history["feasible"].to_numpy()
    ax.plot(k[ok], obj[ok], ".", color="tab:blue", ms=4, label="feasible evaluation")
    miss = ~ok & np.isfinite(obj)
    ax.plot(k[miss], obj[miss], ".", color="tab:orange", ms=4,
            label="misses a requirement")  # fmt: skip
    y0 = np.nanmin(obj) if np.any(np.isfinite(obj)) else 0.0
    none = ~np.isfinite(obj)
    _mark_infeasible(ax, k[none], np.full(none.sum(), y0), history["status"].to_numpy()[none])
    best = np.fmin.accumulate(np.where(ok, obj, np.nan))
    ax.plot(k, best, "-", color="k", lw=1.6, label="best feasible so far")
    if np.isfinite(reference_objective):
        ax.axhline(reference_objective, color="tab:red", ls="--", lw=1,
                   label=f"reference design, {reference_objective:.4g}")  # fmt: skip
    finite = obj[np.isfinite(obj)]
    top = 1.5 * (reference_objective if np.isfinite(reference_objective) else
                 (finite.max() if len(finite) else 1.0))  # fmt: skip
    clipped = int((finite > top).sum())
    ax.set_ylim(0.9 * y0, top)
    ax.set_xlabel("evaluation")
    ax.set_ylabel("objective [g]")
    note = f"; {clipped} evaluations above the axis" if clipped else ""
    ax.set_title(f"Optimisation history ({method}){note}", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig
