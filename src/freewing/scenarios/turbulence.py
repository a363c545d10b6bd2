"""The aircraft released into a turbulence field (paper sec. IV.C, Fig. 9).

Trimmed in level flight at 150 m/s, sea level, fuselage alpha = 0, thrust held at its trim
value, then flown through one realisation of Dryden turbulence (paper: L = 300 m,
sigma^2 = 1 m^2/s^2, isotropic, only u_gust and w_gust generated; Taylor's frozen field, the
tail sees the gust after the wing-to-tail travel time, see :func:`freewing.simulation.simulate`).
Cases (:data:`GUST_CASES`), all in the same field (same seed, same samples):

- ``free``: the free wing, uncontrolled, with the extra mechanical hinge damping of the
  trajectories (``damping_factor`` x its aerodynamic damping, paper sec. IV.B);
- ``fixed``: the same aircraft with the wing locked at its trim deflection;
- ``free+alpha``: the free wing with the elevator holding the fuselage alpha (paper Table 2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.study import free_and_fixed
from ..config import Aircraft
from ..control import AlphaController, with_wing_damping
from ..environment.turbulence import Dryden
from ..simulation import DEFAULT_DT, simulate

GUST_CASES: tuple[str, ...] = ("free", "fixed", "free+alpha")


def gust_field(t_final: float, dt: float, seed: int, sigma: float = 1.0,
               length_scale: float = 300.0, airspeed: float = 150.0,
               components: str = "uw") -> np.ndarray:
    """(n, 3) NED gust samples (m/s) at spacing dt along a northbound flight path: the Dryden
    (u, v, w) with the components not in ``components`` set to zero (the paper generates only
    u and w)."""
    turb = Dryden(length_scale=length_scale, sigma=sigma, airspeed=airspeed)
    uvw = turb.sample(t_final, dt, seed)
    for i, c in enumerate("uvw"):
        if c not in components:
            uvw[:, i] = 0.0
    return np.ascontiguousarray(uvw)


def gust_encounter(aircraft: Aircraft | None = None, t_final: float = 60.0, seed: int = 1,
                   sigma: float = 1.0, length_scale: float = 300.0, airspeed: float = 150.0,
                   damping_factor: float = 20.0, dt: float = DEFAULT_DT,
                   cases=GUST_CASES, alpha_measurement: str = "inertial") -> dict:
    """{case: SimulationResult} of the three aircraft in the same turbulence field;
    ``alpha_measurement``: what the alpha controller of "free+alpha" measures ("inertial" or
    "air", :class:`freewing.control.AlphaController`)."""
    ac = aircraft or Aircraft.reference()
    (free, t_free), (fixed, t_fixed) = free_and_fixed(ac, airspeed)
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    field = gust_field(t_final, dt, seed, sigma, length_scale, airspeed)
    runs = {
        "free": (damped, t_free, ()),
        "fixed": (fixed, t_fixed, ()),
        "free+alpha": (damped, t_free, (AlphaController(measurement=alpha_measurement),)),
    }
    out = {}
    for case in cases:
        model, tr, controllers = runs[case]
        res = simulate(model, tr.state, t_final, dt=dt, controllers=controllers,
                       inputs=tr.inputs, gust=field, gust_dt=dt)  # fmt: skip
        res.metrics = {
            "std_n_z_g": float(np.std(res["n_z"])), "std_n_x_g": float(np.std(res["n_x"])),
            "std_alpha_rad": float(np.std(res["alpha"])),
            "std_alpha_wing_rad": float(np.std(res["alpha_wing"])),
            "std_elevator_rad": float(np.std(res["elevator"])),
        }  # fmt: skip
        out[case] = res
    return out


#: Points of the drawn traces: longer records are drawn as min/max envelopes of this many
#: bins (60 s: 0.05 s each), so the 800 Hz samples do not fill the page (and the SVG).
DRAWN_POINTS = 1200


def gust_encounter_figure(results: dict):
    """Fig. 9 layout (matplotlib Figure): a) free wing: fuselage alpha, wing deflection (from
    trim) and their sum, the wing angle of attack; b) n_z free vs fixed; c) n_z free+alpha vs
    fixed; d) elevator activity with alpha control. Angles in degrees. Each trace is drawn as
    the min/max envelope of :data:`DRAWN_POINTS` bins (a thin filled band; at this density it
    looks like the trace, and its peaks are kept)."""
    from ..plotting import COLOURS, envelope, panel_title, paper_panels

    def trace(ax, t, y, **style):
        tt, lo, hi = envelope(t, y, DRAWN_POINTS)
        colour = style.pop("color", None)
        line = ax.plot(tt, 0.5 * (lo + hi), color=colour, lw=0.5, **style)[0]
        ax.fill_between(tt, lo, hi, color=line.get_color(), lw=0.0, alpha=0.85)

    fig, axes = paper_panels("gust_encounter")
    free = results["free"]
    t = free.time
    x0 = free.states[0]  # the trim
    a = np.degrees(free["alpha"] - np.arctan2(x0[9], x0[7]))
    d = np.degrees(free["theta_w"] - x0[6])
    ax = axes[0]
    trace(ax, t, a, label="fuselage α_f")
    trace(ax, t, d, label="wing deflection δ_w")
    trace(ax, t, a + d, color="k", label="sum α_f + δ_w ≈ wing α_w")
    ax.set_ylabel("Δ angle [deg]")
    panel_title(ax, "a", "free wing: the wing adjusts to the airflow")
    for ax, case in ((axes[1], "free"), (axes[2], "free+alpha")):
        for name in ("fixed", case):
            r = results[name]
            trace(ax, r.time, r["n_z"], color=COLOURS[name], label=f"{name} wing"
                  if name != "free+alpha" else "free wing + alpha control")  # fmt: skip
        ax.set_ylabel("n_z [g]")
    panel_title(axes[1], "b", "normal specific acceleration, free vs fixed wing")
    panel_title(axes[2], "c", "free wing with alpha control vs fixed wing")
    r = results["free+alpha"]
    trace(axes[3], r.time, np.degrees(r["elevator"]), color=COLOURS["free+alpha"])
    axes[3].set_ylabel("elevator [deg]")
    panel_title(axes[3], "d", "elevator activity of the alpha controller")
    axes[3].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper right")
    fig.suptitle("Free-wing and fixed-wing UAV in the same Dryden turbulence field")
    fig.tight_layout()
    return fig


def plot_gust_encounter(results: dict, path: str | Path, formats=("png", "svg")) -> list[Path]:
    """Write :func:`gust_encounter_figure` to path.<format> (atomically); returns the paths."""
    from ..plotting import save

    return save(gust_encounter_figure(results), path, formats)
