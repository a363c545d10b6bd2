"""Quality metrics of a reduced-gravity trajectory (n_z of the payload, in g).

Usable window: from injection to the first of the run's end (t_final or an end condition:
airspeed, altitude, attitude) and the descent back below the entry altitude -- a parabola must
be ended there to leave room for the pull-out, as for the symmetric parabolas of parabolic
flights. Within it:

- ``settling_time_s``: first time after which |n_z - set-point| <= ``tolerance`` (0.01 g) holds
  until the window ends; None if it never does (the last sample of the window is outside);
- ``rms_deviation_g``, ``peak_deviation_g``: of n_z - set-point from the settling time to the
  window end; ``usable_duration_s`` = window end - settling time (None if never settled);
- ``quasi_steady_time_s``: first time after which every 1 s stretch of n_z stays within a band
  of +-tolerance about its own level (peak-to-peak <= 2 tolerance): the transient (short
  period, wing mode) has died out even if a set-point offset remains;
- ``rms_deviation_late_g``, ``peak_deviation_late_g``: from ``late_start`` (5 s) to the window
  end, the same stretch for every case, to compare cases that do not all settle;
- ``min_airspeed`` (m/s), ``altitude_gained_m``, ``altitude_lost_m`` (relative to the entry);
- ``wing_interaction_peak_g``, ``wing_interaction_rms_late_g``: the wing's motion relative to
  the fuselage in the fuselage-cg n_z (:func:`wing_interaction_nz`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..core.rhs import G0

QUASI_STEADY_WINDOW = 1.0  # s


def _none_or(x):
    return None if x is None else float(x)


def window_end(result, entry_altitude: float) -> tuple[int, str]:
    """(index of the last sample of the usable window, why it ends: "entry-altitude" or the
    run's end reason)."""
    alt = result["altitude"]
    climbed = np.maximum.accumulate(alt) > entry_altitude
    below = np.flatnonzero(climbed & (alt < entry_altitude))
    if len(below):
        return int(below[0]), "entry-altitude"
    return len(alt) - 1, result.end_reason


def settling_index(dev, tolerance: float):
    """First index from which |dev| <= tolerance holds to the end; None if dev[-1] is out."""
    bad = np.flatnonzero(np.abs(dev) > tolerance)
    if len(bad) == 0:
        return 0
    return None if bad[-1] == len(dev) - 1 else int(bad[-1]) + 1


@njit(cache=True)
def sliding_ptp(x, width):
    """Peak-to-peak max - min of every window x[i:i + width], i = 0..len(x) - width, in O(n):
    the sliding maximum and minimum with monotone deques of indices (each index enters and
    leaves each deque once; e.g. Lemire, "Streaming maximum-minimum filter using no more than
    three comparisons per element", Nordic J. Computing 13 (2006) 328-339). The values are
    those of ``np.ptp(sliding_window_view(x, width), axis=1)`` exactly (the same max and min
    of the same samples, subtracted once)."""
    n = x.shape[0]
    out = np.empty(max(n - width + 1, 0))
    hi = np.empty(n, np.int64)  # indices of decreasing values
    lo = np.empty(n, np.int64)  # indices of increasing values
    h0 = h1 = l0 = l1 = 0  # deques hi[h0:h1], lo[l0:l1]
    for i in range(n):
        while h1 > h0 and x[hi[h1 - 1]] <= x[i]:
            h1 -= 1
        hi[h1] = i
        h1 += 1
        while l1 > l0 and x[lo[l1 - 1]] >= x[i]:
            l1 -= 1
        lo[l1] = i
        l1 += 1
        start = i - width + 1
        if start >= 0:
            if hi[h0] < start:
                h0 += 1
            if lo[l0] < start:
                l0 += 1
            out[start] = x[hi[h0]] - x[lo[l0]]
    return out


def quasi_steady_index(nz, dt: float, tolerance: float):
    """First index from which every window of QUASI_STEADY_WINDOW has peak-to-peak <= 2 tol."""
    n = max(1, int(round(QUASI_STEADY_WINDOW / dt)))
    if len(nz) <= n:
        return None
    ptp = sliding_ptp(np.ascontiguousarray(nz, dtype=np.float64), n + 1)
    bad = np.flatnonzero(ptp > 2.0 * tolerance)
    if len(bad) == 0:
        return 0
    return None if bad[-1] == len(ptp) - 1 else int(bad[-1]) + 1


def wing_interaction_nz(model, result) -> np.ndarray:
    """n_z (g) at the fuselage cg due to the wings' motion relative to the fuselage.

    With S(theta_w) the wings' first mass moment about the fuselage cg (fuselage axes,
    ``model.arrays.FC``) and m the total mass, the fuselage cg acceleration is that of the
    aircraft's cg minus (1/m) d^2(R S)/dt^2 (e.g. Kane & Levinson, *Dynamics*, ch. 2); the part
    of the latter from the hinge motion alone is S'' s^2 + S' s_dot + 2 omega x S' s. Its
    contribution to n_z (positive up) is (S'' s^2 + S' s_dot + 2 omega x S' s)_z / (m g0).
    """
    th = result.states[:, 6]
    s = result.states[:, 13]
    sd = result.state_derivatives[:, 13]
    c, si, c2, s2 = np.cos(th), np.sin(th), np.cos(2 * th), np.sin(2 * th)
    db = np.stack([0 * th, -si, c, -2 * s2, 2 * c2], axis=1)
    d2b = np.stack([0 * th, -c, -si, -4 * c2, -4 * s2], axis=1)
    S1 = db @ model.arrays.FC
    S2 = d2b @ model.arrays.FC
    p, q = result.states[:, 10], result.states[:, 11]
    cor_z = 2.0 * (p * S1[:, 1] - q * S1[:, 0]) * s
    return (S2[:, 2] * s**2 + S1[:, 2] * sd + cor_z) / (model.arrays.total_mass * G0)


def reduced_g_metrics(result, g_level: float, entry_altitude: float, model=None,
                      tolerance: float = 0.01, late_start: float = 5.0) -> dict:
    """The metrics of the module docstring (times s, deviations g) as a dict."""
    k_end, why = window_end(result, entry_altitude)
    t = result.time[: k_end + 1]
    nz = result["n_z"][: k_end + 1]
    dev = nz - g_level
    k_s = settling_index(dev, tolerance)
    k_q = quasi_steady_index(nz, result.dt, tolerance)
    late = t >= late_start
    m = {
        "g_level": float(g_level), "tolerance_g": float(tolerance),
        "settling_time_s": None if k_s is None else float(t[k_s]),
        "rms_deviation_g": None if k_s is None else float(np.sqrt(np.mean(dev[k_s:] ** 2))),
        "peak_deviation_g": None if k_s is None else float(np.abs(dev[k_s:]).max()),
        "usable_duration_s": None if k_s is None else float(t[-1] - t[k_s]),
        "quasi_steady_time_s": None if k_q is None else float(t[k_q]),
        "window_end_s": float(t[-1]), "window_end_reason": why, "late_start_s": late_start,
        "rms_deviation_late_g": _none_or(np.sqrt(np.mean(dev[late] ** 2)) if late.any()
                                         else None),
        "peak_deviation_late_g": _none_or(np.abs(dev[late]).max() if late.any() else None),
        "min_airspeed": float(result["airspeed"].min()),
        "altitude_gained_m": float(max(result["altitude"].max() - entry_altitude, 0.0)),
        "altitude_lost_m": float(max(entry_altitude - result["altitude"].min(), 0.0)),
        "end_reason": result.end_reason,
    }  # fmt: skip
    if model is not None:
        wi = wing_interaction_nz(model, result)
        m["wing_interaction_peak_g"] = float(np.abs(wi).max())
        wl = wi[: k_end + 1][late]
        m["wing_interaction_rms_late_g"] = _none_or(np.sqrt(np.mean(wl**2)) if len(wl)
                                                    else None)  # fmt: skip
    return m
