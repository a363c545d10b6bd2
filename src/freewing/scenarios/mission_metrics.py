"""Quality of a mission at the payload point, per phase and over the whole flight.

Reduced-g durations (s): the longest stretch of consecutive samples in the injection and the
arc within a band of the target level n_t: ``|n_z - n_t| <= tol`` ("nz") and the magnitude of
the whole specific-force error vector ``|(n_x, n_y, n_z - n_t)| <= tol`` ("vec"), for tol =
0.01 g (``_10mg``) and 0.05 g (``_50mg``). In the arc phase: RMS and peak of both errors. Entry
transient: from the end of the injection ramp to the start of the longest 0.01 g n_z stretch
(0 if it starts earlier), and the peak |n_z - n_t| in the first ``ENTRY_WINDOW`` s of the arc.
Mission: altitude lost and gained (m, from the start), peak and least n_z (g), the largest
excess of n_z over n_pull in pull-up, pull-out and recovery (g), peak airspeed (m/s), q-bar
(Pa) and Mach, the injection state (at the arc's start), and the point-mass bound
(:func:`arc_bound`) from the start of the longest 0.01 g n_z stretch (else the arc's start) to
-gamma_exit at the band's top, n_t + 0.01 g: the longest a drag-free point mass whose n_z stays
within the band can stay in the arc from there (a larger n turns the path down more slowly; at
n_t itself the estimate can fall short of the flown stretch by the band's width, e.g. 11.63 s
flown against 11.62 s at 80 m/s, 30 deg).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.rhs import G0
from ..simulation.maneuver import PHASES

ENTRY_WINDOW = 2.0  # s
TOLERANCES = {"10mg": 0.01, "50mg": 0.05}


def longest_run(t, ok) -> tuple[float, float, float]:
    """(duration s, start s, end s) of the longest stretch of consecutive True in ``ok``
    sampled at times t; (0, nan, nan) if none."""
    ok = np.asarray(ok, bool)
    if not ok.any():
        return 0.0, math.nan, math.nan
    edges = np.diff(np.concatenate([[0], ok.view(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    dur = t[ends] - t[starts]
    i = int(np.argmax(dur))
    return float(dur[i]), float(t[starts[i]]), float(t[ends[i]])


def arc_bound(V: float, gamma_a: float, gamma_e: float, n: float = 0.0, g: float = G0) -> float:
    """Duration (s) of the arc of a point mass at constant normal load factor n from flight-
    path angle gamma_a to -gamma_e, no drag (thrust cancels it): d gamma/dt = (n - cos gamma)
    g / V, dV/dt = -g sin gamma. For n = 0 the ballistic parabola, closed form
    (V sin gamma_a + V cos gamma_a tan gamma_e) / g, 2 V sin gamma / g for gamma_e = gamma_a."""
    if n == 0.0:
        return (V * math.sin(gamma_a) + V * math.cos(gamma_a) * math.tan(gamma_e)) / g
    from scipy.integrate import solve_ivp

    def rhs(t, z):
        return [(n - math.cos(z[0])) * g / z[1], -g * math.sin(z[0])]

    def end(t, z):
        return z[0] + gamma_e

    end.terminal, end.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 1e4), [gamma_a, V], events=end, rtol=1e-10, atol=1e-12)
    return float(sol.t_events[0][0]) if len(sol.t_events[0]) else math.inf


def _rms(x):
    return float(np.sqrt(np.mean(x**2))) if len(x) else None


def _peak(x):
    return float(np.abs(x).max()) if len(x) else None


def mission_metrics(res) -> dict:
    """The metrics of the module docstring as a flat dict (s, g, m, m/s, Pa), with
    ``phases`` (per phase: duration, n_z range, altitude change, what ended it)."""
    s = res.spec
    t, nt = res.time, s.target_g
    nz, nx, ny = res["n_z"], res["n_x"], res["n_y"]
    dev = nz - nt
    vec = np.sqrt(nx**2 + ny**2 + dev**2)
    phase = res["phase"].astype(int)
    reduced = (phase == PHASES.index("injection")) | (phase == PHASES.index("arc"))
    arc = phase == PHASES.index("arc")
    alt, V = res["altitude"], res["airspeed"]
    m = {"target_g": nt, "n_pull": s.n_pull, "control": s.control, "end_reason": res.end_reason,
         "completed": res.completed, "mission_time_s": float(t[-1])}  # fmt: skip
    for key, tol in TOLERANCES.items():
        for name, err in (("nz", dev), ("vec", vec)):
            d, a, b = longest_run(t, reduced & (np.abs(err) <= tol))
            m[f"duration_{name}_{key}_s"] = d
            m[f"window_{name}_{key}_s"] = [a, b]
    m["arc_rms_nz_g"], m["arc_peak_nz_g"] = _rms(dev[arc]), _peak(dev[arc])
    m["arc_rms_vec_g"], m["arc_peak_vec_g"] = _rms(vec[arc]), _peak(vec[arc])
    ph = {p["phase"]: p for p in res.phases}
    if "arc" in ph:
        ta = ph["arc"]["start_s"]
        k = np.flatnonzero(t >= ta)[0]
        first = arc & (t <= ta + ENTRY_WINDOW)
        w0 = m["window_nz_10mg_s"][0]
        m["entry_transient_s"] = (max(w0 - ta, 0.0) if math.isfinite(w0) else None)
        m["entry_peak_deviation_g"] = _peak(dev[first])
        m["injection"] = {"time_s": float(t[k]), "airspeed": float(V[k]),
                          "gamma": float(res["gamma"][k]), "altitude": float(alt[k])}
        # the bound from where the 0.01 g window starts (else the arc start) to -gamma_exit
        kb = np.flatnonzero(t >= w0)[0] if math.isfinite(w0) else k
        m["arc_bound_s"] = arc_bound(float(V[kb]), float(res["gamma"][kb]), s.gamma_exit,
                                     nt + TOLERANCES["10mg"])  # fmt: skip
        m["arc_duration_s"] = float(ph["arc"]["end_s"] - ta)
    else:
        m.update(entry_transient_s=None, entry_peak_deviation_g=None, injection=None,
                 arc_bound_s=None, arc_duration_s=None)  # fmt: skip
    pulls = np.isin(phase, [PHASES.index(p) for p in ("pull-up", "pull-out", "recovery")])
    h0 = float(alt[0])
    m.update(
        altitude_lost_m=float(max(h0 - alt.min(), 0.0)),
        altitude_gained_m=float(max(alt.max() - h0, 0.0)),
        min_altitude_m=float(alt.min()),
        peak_load_g=float(nz.max()), min_load_g=float(nz.min()),
        pull_excess_g=float((nz[pulls] - s.n_pull).max()) if pulls.any() else None,
        peak_airspeed=float(V.max()), min_airspeed=float(V.min()),
        peak_dynamic_pressure=float(res["dynamic_pressure"].max()),
        peak_mach=float(res["mach"].max()),
    )  # fmt: skip
    rows = []
    for p in res.phases:
        sel = phase == PHASES.index(p["phase"])
        rows.append({**p, "duration_s": p["end_s"] - p["start_s"],
                     "max_n_z_g": float(nz[sel].max()) if sel.any() else None,
                     "min_n_z_g": float(nz[sel].min()) if sel.any() else None,
                     "altitude_change_m": float(alt[sel][-1] - alt[sel][0]) if sel.any()
                     else None})  # fmt: skip
    m["phases"] = rows
    return m
