"""Figures of the free-wing concept's three claims (:mod:`freewing.study.concept_stages`):
automatic settling, constant torque -> constant n_z, and the wing's effect on the payload's
acceleration. Matplotlib via :mod:`freewing.rendering.figures` (Agg backend, shared colours)."""

from __future__ import annotations

import numpy as np

from .figures import COLOURS, plt

_LABEL = {"free": "free wing, uncontrolled", "fixed": "fixed wing, elevator preset"}


def _payload_label(conf: str, damping_factor: float) -> str:
    return {"locked": "locked wing (no wing mode)",
            "free": f"free wing, ×{damping_factor:g} hinge damping added",
            "free-undamped": "free wing, no extra damping"}[conf]  # fmt: skip

_COLOUR = {**COLOURS, "locked": "tab:red", "free-undamped": "tab:orange"}


def settling_figure(series: dict, tolerance: float):
    """n_z (g) against time of the free and the fixed wing in each arc, with the set-point band
    and the hinge balance's prediction for the free wing. ``series``: scenario ->
    {"g_level", "time", "free", "fixed", "predicted"} (arrays)."""
    fig, axes = plt.subplots(1, len(series), figsize=(11, 4.2), squeeze=False)
    for ax, (name, s) in zip(axes[0], series.items(), strict=True):
        g = s["g_level"]
        ax.axhspan(g - tolerance, g + tolerance, color="0.85", label=f"set-point ±{tolerance:g} g")
        for case in ("free", "fixed"):
            ax.plot(s["time"], s[case], color=_COLOUR[case], lw=1.1, label=_LABEL[case])
        ax.plot(s["time"], s["predicted"], color="k", lw=0.9, ls="--",
                label="hinge balance (quasi-static), free wing")  # fmt: skip
        ax.set_ylim(g - 0.25, g + 0.25)
        ax.set_title(f"{'ab'[list(series).index(name)]}) {name}, set-point {g:g} g", loc="left",
                     fontsize=9)  # fmt: skip
        ax.set_xlabel("time [s]")
        ax.set_ylabel("n_z [g]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    fig.suptitle("Automatic settling without controllers (injected untrimmed, paper sec. IV.B)")
    fig.tight_layout()
    return fig


def torque_lift_figure(sweep: dict, tolerance: float):
    """a) steady n_z against airspeed: free wing at the hinge moments g M0 (nonlinear, and the
    hinge balance) and the fixed wing at the elevators that give g at the reference airspeed;
    b) the free wing's n_z - M/M0 with the set-point band."""
    V = np.asarray(sweep["airspeeds"])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.4))
    for i, g in enumerate(sweep["g_levels"]):
        free, bal = np.asarray(sweep["n_free"][i]), np.asarray(sweep["n_balance"][i])
        fixed = np.asarray(sweep["n_fixed"][i])
        lab = i == 0
        a.plot(V, free, "o-", color=_COLOUR["free"], ms=4, lw=1.2,
               label="free wing, constant M = g M0" if lab else None)  # fmt: skip
        a.plot(V, bal, "--", color="k", lw=0.9, label="hinge balance" if lab else None)
        a.plot(V, fixed, "s-", color=_COLOUR["fixed"], ms=3, lw=1.0,
               label="fixed wing, constant elevator" if lab else None)  # fmt: skip
        a.axhline(g, color="0.5", lw=0.6, ls=":")
        b.plot(V, free - g, "o-", ms=4, lw=1.2, label=f"{g:g} g, nonlinear")
        b.plot(V, bal - g, "--", color="k", lw=0.8, label="hinge balance" if lab else None)
    b.axhspan(-tolerance, tolerance, color="0.85", label=f"±{tolerance:g} g")
    a.axvline(sweep["reference_airspeed"], color="0.5", lw=0.6, ls=":")
    a.set_ylabel("n_z [g]")
    b.set_ylabel("n_z − M/M0 [g]")
    a.set_title("a) steady flight, fuselage α = 0 (free) / α free (fixed)", loc="left",
                fontsize=9)  # fmt: skip
    b.set_title("b) free wing: deviation from M/M0", loc="left", fontsize=9)
    for ax in (a, b):
        ax.set_xlabel("airspeed V [m/s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Constant hinge moment → constant n_z? (M0 = {sweep['m0']:.4g} N m at "
                 f"{sweep['reference_airspeed']:g} m/s)")  # fmt: skip
    fig.tight_layout()
    return fig


def payload_figure(arcs: dict, positions: np.ndarray, damping_factor: float):
    """``damping_factor``: the hinge damping added to the free wing (x its aerodynamic damping).
    For each arc (name -> {"omega", "psd": {conf: array}, "wing_band": (lo, hi),
    "rms_all": {conf: array over positions}, "rms_wing": ...}): a) n_z PSD at the fuselage cg
    (first arc), b) RMS n_z against payload position, c) the same in the wing-mode band."""
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 4.3))
    styles = ("-", "--", ":")
    first = next(iter(arcs))
    for k, (name, arc) in enumerate(arcs.items()):
        for conf, psd in arc["psd"].items():
            col = _COLOUR[conf]
            if name == first:
                a.loglog(arc["omega"], psd, color=col, lw=1.1,
                         label=_payload_label(conf, damping_factor))
            for ax, key in ((b, "rms_all"), (c, "rms_wing")):
                ax.plot(positions, arc[key][conf], color=col, ls=styles[k % 3], lw=1.1,
                        label=f"{_payload_label(conf, damping_factor)}, {name}")  # fmt: skip
        if name == first:
            a.axvspan(*arc["wing_band"], color="0.88", label="wing-mode band")
    a.set_xlabel("ω [rad/s]")
    a.set_ylabel("S_nznz at the fuselage cg [g² s/rad]")
    a.set_title(f"a) {first} arc: u + w gusts", loc="left", fontsize=9)
    b.set_title("b) RMS n_z along the fuselage", loc="left", fontsize=9)
    c.set_title("c) RMS n_z in the wing-mode band", loc="left", fontsize=9)
    for ax in (b, c):
        ax.set_xlabel("payload position x (fuselage axes, from the fuselage cg) [m]")
        ax.set_ylabel("RMS n_z [g]")
    b.set_ylim(bottom=0.0)
    c.set_yscale("log")
    for ax in (a, b, c):
        ax.grid(alpha=0.3)
    a.legend(fontsize=7)
    c.legend(fontsize=6)
    fig.suptitle("Wing–fuselage interaction on the payload in the reduced-g arcs (Dryden, "
                 "linearized at the arc entry)")
    fig.tight_layout()
    return fig
