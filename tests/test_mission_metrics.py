"""Issue 30 item 3: the mission's derived metrics against an independent computation from the
signals themselves (plain loops written here), on a made-up mission whose signals all differ,
so that a metric built from the wrong signal, the wrong phase or the wrong band fails."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freewing.scenarios.mission import MissionSpec
from freewing.scenarios.mission_metrics import ENTRY_WINDOW, arc_bound, mission_metrics
from freewing.simulation.maneuver import PHASES

DT = 0.01
#: (phase, start s, end s) of the made-up mission
SCHEDULE = (("level", 0.0, 1.0), ("pull-up", 1.0, 3.0), ("injection", 3.0, 4.0),
            ("arc", 4.0, 10.0), ("pull-out", 10.0, 12.0), ("recovery", 12.0, 13.0))


class FakeResult:
    """What mission_metrics reads of a MissionResult."""

    def __init__(self, spec, time, signals, phases, end_reason="completed"):
        self.spec, self.time, self.signals = spec, time, signals
        self.phases, self.end_reason = phases, end_reason

    @property
    def completed(self):
        return self.end_reason == "completed"

    def __getitem__(self, name):
        return self.signals[name]


@pytest.fixture(scope="module")
def made_up():
    rng = np.random.default_rng(30)
    t = np.round(np.arange(0.0, 13.0 + DT / 2, DT), 10)
    phase = np.zeros(len(t))
    for i, (_, t0, _) in enumerate(SCHEDULE):
        phase[t >= t0 - 1e-9] = i
    spec = MissionSpec(target_g=0.1, n_pull=2.0)
    nz = np.where(np.isin(phase, (2, 3)), 0.1, 1.9) + rng.normal(0.0, 0.012, len(t))
    nz[(t > 6.0) & (t < 6.3)] += 0.2  # one bad stretch in the arc
    nz[(t > 0.5) & (t < 0.53)] = 2.4  # the peak load, in level flight (no pull-up excess)
    nx = rng.normal(0.0, 0.006, len(t))
    nx[(t > 8.0) & (t < 8.5)] += 0.04  # spoils the vector band only
    ny = rng.normal(0.0, 0.004, len(t))
    signals = {"n_z": nz, "n_x": nx, "n_y": ny, "phase": phase,
               "altitude": 1000.0 + 300.0 * np.sin(t / 4.0) - 20.0 * t,
               "airspeed": 120.0 + 30.0 * np.cos(t / 3.0) + t,
               "gamma": 0.8 * np.cos(t / 2.5), "dynamic_pressure": 8000.0 + 500.0 * np.sin(t),
               "mach": 0.3 + 0.05 * np.cos(t / 2.0 + 1.0)}  # fmt: skip
    phases = [{"phase": p, "start_s": a, "end_s": b, "ended_by": "duration"}
              for p, a, b in SCHEDULE]
    res = FakeResult(spec, t, signals, phases)
    return res, mission_metrics(res)


def longest(t, ok):
    """(duration, start, end) of the longest stretch of consecutive True samples, by a loop."""
    best, start = (0.0, math.nan, math.nan), None
    for i, flag in enumerate(list(ok) + [False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            if t[i - 1] - t[start] > best[0]:
                best = (t[i - 1] - t[start], t[start], t[i - 1])
            start = None
    return best


def test_durations_in_each_band_of_each_error(made_up):
    res, m = made_up
    t, s = res.time, res.signals
    reduced = [p in (2.0, 3.0) for p in s["phase"]]
    for key, tol in (("10mg", 0.01), ("50mg", 0.05)):
        for name in ("nz", "vec"):
            ok = []
            for i in range(len(t)):
                dz = s["n_z"][i] - 0.1
                err = abs(dz) if name == "nz" else math.sqrt(
                    s["n_x"][i] ** 2 + s["n_y"][i] ** 2 + dz**2)
                ok.append(reduced[i] and err <= tol)
            d, a, b = longest(t, ok)
            assert m[f"duration_{name}_{key}_s"] == pytest.approx(d, abs=1e-12), (name, key)
            assert m[f"window_{name}_{key}_s"] == pytest.approx([a, b], abs=1e-12, nan_ok=True)
    # the made-up signals make the four durations differ: no metric can stand for another
    values = [m[f"duration_{n}_{k}_s"] for n in ("nz", "vec") for k in ("10mg", "50mg")]
    assert len(set(values)) == 4


def test_arc_errors_rms_and_peak(made_up):
    res, m = made_up
    s = res.signals
    arc = [i for i, p in enumerate(s["phase"]) if p == 3.0]
    dz = [s["n_z"][i] - 0.1 for i in arc]
    vec = [math.sqrt(s["n_x"][i] ** 2 + s["n_y"][i] ** 2 + (s["n_z"][i] - 0.1) ** 2)
           for i in arc]
    assert m["arc_rms_nz_g"] == pytest.approx(math.sqrt(sum(x * x for x in dz) / len(dz)))
    assert m["arc_peak_nz_g"] == pytest.approx(max(abs(x) for x in dz))
    assert m["arc_rms_vec_g"] == pytest.approx(math.sqrt(sum(x * x for x in vec) / len(vec)))
    assert m["arc_peak_vec_g"] == pytest.approx(max(vec))


def test_entry_injection_and_arc_bound(made_up):
    res, m = made_up
    t, s = res.time, res.signals
    w0 = m["window_nz_10mg_s"][0]
    assert m["entry_transient_s"] == pytest.approx(max(w0 - 4.0, 0.0))
    first = [abs(s["n_z"][i] - 0.1) for i in range(len(t))
             if s["phase"][i] == 3.0 and t[i] <= 4.0 + ENTRY_WINDOW]
    assert m["entry_peak_deviation_g"] == pytest.approx(max(first))
    k = int(np.flatnonzero(t >= 4.0)[0])
    assert m["injection"] == pytest.approx({"time_s": t[k], "airspeed": s["airspeed"][k],
                                            "gamma": s["gamma"][k],
                                            "altitude": s["altitude"][k]})
    kb = int(np.flatnonzero(t >= w0)[0])
    assert kb != k  # the bound starts where the 0.01 g window starts, not at the arc's start
    # the point mass at the band's top, n_t + 0.01 g: the longest arc the band allows
    assert m["arc_bound_s"] == pytest.approx(arc_bound(s["airspeed"][kb], s["gamma"][kb],
                                                       res.spec.gamma_exit, 0.1 + 0.01))
    assert m["arc_duration_s"] == pytest.approx(6.0)


def test_mission_extremes_and_pull_excess(made_up):
    res, m = made_up
    s = res.signals
    h = list(s["altitude"])
    assert m["altitude_lost_m"] == pytest.approx(max(h[0] - min(h), 0.0))
    assert m["altitude_gained_m"] == pytest.approx(max(max(h) - h[0], 0.0))
    assert m["altitude_lost_m"] > 0.0 and m["altitude_gained_m"] > 0.0
    assert m["min_altitude_m"] == pytest.approx(min(h))
    assert (m["peak_load_g"], m["min_load_g"]) == (max(s["n_z"]), min(s["n_z"]))
    pulls = [s["n_z"][i] - 2.0 for i, p in enumerate(s["phase"]) if p in (1.0, 4.0, 5.0)]
    assert m["pull_excess_g"] == pytest.approx(max(pulls))
    assert m["pull_excess_g"] != pytest.approx(m["peak_load_g"] - 2.0)  # not the level phase's
    assert (m["peak_airspeed"], m["min_airspeed"]) == (max(s["airspeed"]), min(s["airspeed"]))
    assert m["peak_dynamic_pressure"] == max(s["dynamic_pressure"])
    assert m["peak_mach"] == max(s["mach"])
    assert m["mission_time_s"] == pytest.approx(13.0)


def test_per_phase_rows(made_up):
    res, m = made_up
    s = res.signals
    for row, (name, a, b) in zip(m["phases"], SCHEDULE, strict=True):
        idx = [i for i, p in enumerate(s["phase"]) if p == PHASES.index(name)]
        assert row["duration_s"] == pytest.approx(b - a)
        assert row["max_n_z_g"] == max(s["n_z"][i] for i in idx)
        assert row["min_n_z_g"] == min(s["n_z"][i] for i in idx)
        assert row["altitude_change_m"] == pytest.approx(s["altitude"][idx[-1]]
                                                         - s["altitude"][idx[0]])


@pytest.mark.parametrize("n", [0.0, 0.16, 0.38])
@pytest.mark.parametrize(("V", "entry", "exit_"), [(150.0, 45.0, 45.0), (120.0, 50.0, 30.0)])
def test_arc_bound_against_the_conserved_quantity(n, V, entry, exit_):
    """At constant normal load n without drag, d gamma/dt = (n - cos gamma) g/V and dV/dt =
    -g sin gamma conserve K = V (cos gamma - n) (d/dt of it is 0), so dt = K / (g (cos gamma -
    n)^2) d(-gamma): the arc's duration is a quadrature, independent of the ODE solution."""
    from scipy.integrate import quad

    g0, ga, ge = 9.80665, math.radians(entry), math.radians(exit_)
    K = V * (math.cos(ga) - n)
    T, _ = quad(lambda x: K / (g0 * (math.cos(x) - n) ** 2), -ge, ga, epsabs=1e-12)
    assert arc_bound(V, ga, ge, n) == pytest.approx(T, rel=1e-7)
