"""Figures of a mission (Agg backend; PNG and SVG at the toolkit's 130 dpi, written atomically):
the trajectory with its phases shaded and the payload load factors with the 0.01 g and 0.05 g
bands (:func:`mission_figure`), the controls and angles (:func:`controls_figure`), and the
planning map (:func:`plan_figure`); ``plot_*`` write one to a file."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..plotting import save
from ..simulation.maneuver import PHASES

PHASE_COLOURS = {"level": "#dddddd", "pull-up": "#f4c7a1", "injection": "#f7e39c",
                 "arc": "#b9dcf2", "pull-out": "#f4c7a1", "recovery": "#dddddd"}  # fmt: skip


def _figure(size):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    return Figure(figsize=size, layout="constrained")


def _save(fig, path) -> Path:
    """Write ``fig`` as path.png and path.svg (its own constrained layout kept); the PNG's
    path."""
    return save(fig, path, ("png", "svg"), bbox_inches=None)[0]


def _shade_time(ax, res):
    for p in res.phases:
        ax.axvspan(p["start_s"], p["end_s"], color=PHASE_COLOURS[p["phase"]], lw=0, zorder=0)


def _label(res) -> str:
    s = res.spec
    return (f"{s.control}, target {s.target_g:g} g, n_pull {s.n_pull:g} g, γ_entry "
            f"{s.gamma_entry_deg:g}°, {s.airspeed:g} m/s at {s.altitude:g} m")


def plot_mission(res, path, others: dict | None = None) -> Path:
    """:func:`mission_figure` written to ``path`` (.png and .svg); the PNG's path."""
    return _save(mission_figure(res, others), path)


def plot_controls(res, path) -> Path:
    """:func:`controls_figure` written to ``path`` (.png and .svg); the PNG's path."""
    return _save(controls_figure(res), path)


def plot_plan(plan: dict, path) -> Path:
    """:func:`plan_figure` written to ``path`` (.png and .svg); the PNG's path."""
    return _save(plan_figure(plan), path)


def mission_figure(res, others: dict | None = None):
    """Three panels: (a) altitude against distance, each phase in its colour; (b) payload n_z
    and n_x against time with the target's ±0.01 g and ±0.05 g bands, phases shaded; (c) the
    same in the arc, zoomed to the 0.05 g band. ``others``: {label: MissionResult} drawn
    beside in (b)/(c) (e.g. the fixed-wing twin). The legend of (b) and (c) sits right of
    the panels, clear of every curve."""
    fig = _figure((11, 10))
    ax = fig.subplots(3, 1)
    x, h, ph = res["distance"], res["altitude"], res["phase"].astype(int)
    for i, name in enumerate(PHASES):
        sel = ph == i
        if sel.any():
            ax[0].fill_between(x[sel], h.min() - 50.0, h[sel], color=PHASE_COLOURS[name],
                               lw=0)  # fmt: skip
            mid = np.flatnonzero(sel)[sel.sum() // 2]
            ax[0].annotate(name, (x[mid], h[mid]), textcoords="offset points", xytext=(0, 8),
                           ha="center", fontsize=8)  # fmt: skip
    ax[0].plot(x, h, "k-", lw=1.0)
    floor = res.spec.floor_altitude
    ax[0].axhline(floor, color="tab:red", lw=0.8, ls="--", label=f"floor {floor:g} m")
    low = min(h.min(), floor) - 50.0
    ax[0].set_ylim(low, h.max() + 0.12 * (h.max() - low))  # room for the phase names
    ax[0].set_xlabel("distance [m]")
    ax[0].set_ylabel("altitude [m]")
    ax[0].set_title("(a) trajectory, phases shaded", loc="left", fontsize=10)
    ax[0].legend(fontsize=8, loc="lower right")
    nt = res.spec.target_g
    runs = {"free wing" if res.spec.control != "fixed" else "fixed wing": res, **(others or {})}
    for a in ax[1:]:
        _shade_time(a, res)
        for tol, alpha in ((0.05, 0.25), (0.01, 0.45)):
            a.axhspan(nt - tol, nt + tol, color="tab:green", alpha=alpha, lw=0,
                      label=f"target ±{tol:g} g")  # fmt: skip
        for k, (label, r) in enumerate(runs.items()):
            ls = "-" if k == 0 else "--"
            a.plot(r.time, r["n_z"], color="tab:blue", ls=ls, lw=1.0, label=f"n_z {label}")
            a.plot(r.time, r["n_x"], color="tab:orange", ls=ls, lw=0.8, label=f"n_x {label}")
        a.set_ylabel("payload n [g]")
        a.grid(True, lw=0.3)
    ax[1].set_title("(b) payload specific force", loc="left", fontsize=10)
    ax[1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    arc = next((p for p in res.phases if p["phase"] == "arc"), None)
    if arc is not None:
        ax[2].set_xlim(arc["start_s"] - 4.0, arc["end_s"] + 2.0)
    ax[2].set_ylim(nt - 0.08, nt + 0.08)
    ax[2].set_title("(c) the reduced-g arc", loc="left", fontsize=10)
    ax[2].set_xlabel("time [s]")
    fig.suptitle(_label(res), fontsize=10)
    return fig


def controls_figure(res):
    """Four panels against time, phases shaded: elevator and hinge moment, thrust, the angles
    (fuselage alpha, pitch theta, flight path gamma, wing theta_w) and the airspeed. theta is
    a broad light band under gamma: where alpha is near zero (the arc) the two coincide."""
    fig = _figure((11, 9))
    ax = fig.subplots(4, 1, sharex=True)
    t = res.time
    deg = 180.0 / math.pi
    ax[0].plot(t, res["elevator"] * deg, lw=1.0, label="elevator [deg]")
    ax[0].set_ylabel("elevator [deg]")
    tw = ax[0].twinx()
    tw.plot(t, res["hinge_moment"], color="tab:red", lw=1.0, label="hinge moment [N m]")
    tw.set_ylabel("hinge moment [N m]", color="tab:red")
    ax[1].plot(t, res["thrust"], color="k", lw=1.0)
    ax[1].set_ylabel("thrust [N]")
    for name, label, c, lw, a in (("theta", "θ (pitch)", "tab:green", 4.0, 0.45),
                                  ("alpha", "α (fuselage)", "tab:blue", 1.0, 1.0),
                                  ("gamma", "γ (flight path)", "k", 1.0, 1.0),
                                  ("theta_w", "θ_w (wing)", "tab:red", 1.0, 1.0)):  # fmt: skip
        ax[2].plot(t, res[name] * deg, lw=lw, color=c, alpha=a, label=label)
    ax[2].set_ylabel("angle [deg]")
    ax[2].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax[3].plot(t, res["airspeed"], lw=1.0, color="k")
    ax[3].set_ylabel("airspeed [m/s]")
    ax[3].set_xlabel("time [s]")
    for a in ax:
        _shade_time(a, res)
        a.grid(True, lw=0.3)
    ax[0].set_title("controls, angles and airspeed (phases shaded)", loc="left", fontsize=10)
    fig.suptitle(_label(res), fontsize=10)
    return fig


def plan_figure(plan: dict):
    """Reduced-g duration within 0.01 g against the start airspeed for each entry angle, with
    the point-mass bound of each run's arc (dotted, :func:`freewing.scenarios.mission_metrics.
    arc_bound`); runs ended by a hard limit are crosses; the best plan circled."""
    fig = _figure((9, 6))
    ax = fig.subplots()
    rows = plan["rows"]
    angles = sorted({r["gamma_entry_deg"] for r in rows})
    cmap = __import__("matplotlib").colormaps["viridis"]
    for i, g in enumerate(angles):
        c = cmap(i / max(1, len(angles) - 1))
        sel = sorted((r for r in rows if r["gamma_entry_deg"] == g), key=lambda r: r["airspeed"])
        ok = [r for r in sel if r["completed"]]
        ax.plot([r["airspeed"] for r in ok], [r["duration_nz_10mg_s"] for r in ok], "o-",
                color=c, label=f"γ_entry {g:g}°")  # fmt: skip
        ax.plot([r["airspeed"] for r in ok], [r["bound_s"] for r in ok], ":", color=c)
        bad = [r for r in sel if not r["completed"]]
        ax.plot([r["airspeed"] for r in bad], [r["duration_nz_10mg_s"] for r in bad], "x",
                color=c)  # fmt: skip
    best = plan.get("best")
    if best is not None:
        ax.plot(best["airspeed"], best["duration_nz_10mg_s"], "o", ms=14, mfc="none",
                color="tab:red", label="best plan within the limits")  # fmt: skip
    ax.set_xlabel("start airspeed [m/s]")
    ax.set_ylabel("duration within ±0.01 g [s]")
    ax.plot([], [], "kx", label="entry not reachable / a hard limit crossed")
    ax.plot([], [], "k:", label=f"bound of the arc ({plan['bound']})")
    ax.set_title(f"{plan['control']}, target {plan['target_g']:g} g: reduced-g time of whole "
                 "missions", fontsize=10)  # fmt: skip
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig
