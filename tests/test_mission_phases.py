"""Issue 30 item 2: the mission's phase boundaries, pinned. Each phase ends at the first output
sample where its condition holds (computed here from the stored signals, not by the phase
machine), the set-point follows its cosine ramps from each phase's start, and the flight-path
angle and load at every transition are where the condition puts them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freewing.scenarios.mission_flight import fly

G0 = 9.80665


@pytest.fixture(scope="module", params=[
    {"control": "alpha+nz"},
    {"control": "fixed"},
    # another target and an exit angle unlike the entry's, so neither can stand for the other
    {"control": "alpha", "target_g": 0.38, "gamma_entry_deg": 40.0, "gamma_exit_deg": 30.0},
], ids=["alpha+nz", "fixed", "alpha-0.38g-exit30"])
def mission(request):
    return fly(**request.param)


def _ramp_time(n_a, n_b, jerk):
    """The cosine ramp's duration at peak rate ``jerk``: pi |n_b - n_a| / (2 J)."""
    return math.pi * abs(n_b - n_a) / (2.0 * jerk)


def _index(res, t):
    i = np.flatnonzero(res.time == t)
    assert len(i) == 1, t
    return int(i[0])


def _condition(res, phase, reason, i, starts):
    """Does the condition that ended ``phase`` with ``reason`` hold at sample i? Written from
    the mission's definition (freewing.scenarios.mission docstring) and the stored signals."""
    s, env = res.spec, res.spec.aircraft.envelope
    t, gamma, V = res.time[i], res["gamma"][i], res["airspeed"][i]
    keep = 1.0 - s.margin
    t0 = starts[phase]
    if phase == "level":
        return t >= s.level_time - 1e-9
    if phase == "pull-up":
        return {"gamma_entry reached": gamma >= s.gamma_entry,
                "airspeed limit near": env.max_airspeed is not None
                and V >= env.max_airspeed * keep,
                "Mach limit near": env.max_mach is not None
                and res["mach"][i] >= env.max_mach * keep,
                "dynamic-pressure limit near": env.max_dynamic_pressure is not None
                and res["dynamic_pressure"][i] >= env.max_dynamic_pressure * keep}[reason]
    if phase == "injection":
        n_from = res["n_ref"][_index(res, t0)]
        return t - t0 >= _ramp_time(n_from, s.target_g, s.jerk) - 1e-9
    if phase == "arc":
        assert reason == "gamma_exit reached"
        return gamma <= -s.gamma_exit
    if phase == "pull-out":
        # level flight is reached one half ramp (to 1 g) ahead: the lead angle
        lead = (s.n_pull - 1.0) * G0 * _ramp_time(s.n_pull, 1.0, s.jerk) / (2.0 * V)
        return gamma >= -lead
    assert phase == "recovery"
    return t - t0 >= _ramp_time(s.n_pull, 1.0, s.jerk) + s.recovery_time - 1e-9


def test_each_phase_ends_at_the_first_sample_where_its_condition_holds(mission):
    res = mission
    assert res.completed
    starts = {p["phase"]: p["start_s"] for p in res.phases}
    for p in res.phases:
        i = _index(res, p["end_s"])
        assert _condition(res, p["phase"], p["ended_by"], i, starts), p
        assert not _condition(res, p["phase"], p["ended_by"], i - 1, starts), p
        if i + 1 < len(res.time):  # the next sample flies the next phase
            assert res["phase"][i] == res["phase"][i - 1] != res["phase"][i + 1]


def test_the_set_point_follows_its_ramps_from_each_phase_start(mission):
    """n_ref(t) = n_a + (n_b - n_a)(1 - cos(pi s))/2, s = (t - t_0)/tau clipped to [0, 1],
    tau = pi |n_b - n_a| / (2 J), each ramp starting where the last left off."""
    res, s = mission, mission.spec
    to = {"pull-up": s.n_pull, "injection": s.target_g, "arc": s.target_g,
          "pull-out": s.n_pull, "recovery": 1.0}
    for p in res.phases[1:]:
        i0, i1 = _index(res, p["start_s"]), _index(res, p["end_s"])
        n_a = res["n_ref"][i0]
        if p["phase"] == "arc":
            expected = np.full(i1 - i0, s.target_g)
        else:
            tau = _ramp_time(n_a, to[p["phase"]], s.jerk)
            x = np.clip((res.time[i0 + 1:i1 + 1] - p["start_s"]) / tau, 0.0, 1.0)
            expected = n_a + (to[p["phase"]] - n_a) * 0.5 * (1.0 - np.cos(np.pi * x))
        assert res["n_ref"][i0 + 1:i1 + 1] == pytest.approx(expected, abs=1e-12), p["phase"]


def test_flight_path_angle_and_load_at_each_transition(mission):
    """gamma within one sample's turn past the angle that ends a phase; the set-point at the
    level the phase holds and the payload's n_z on it: within 0.03 g with an n_z loop (the
    free wing's hinge-moment loop, the fixed wing's elevator loop), within 0.1 g on the
    hinge-moment feed-forward alone (alpha control)."""
    res, s = mission, mission.spec
    ends = {p["phase"]: _index(res, p["end_s"]) for p in res.phases}
    gamma, nz, nref = res["gamma"], res["n_z"], res["n_ref"]
    tracking = 0.1 if s.control == "alpha" else 0.03

    def turn(i):
        return abs(gamma[i] - gamma[i - 1])

    i = ends["pull-up"]
    if res.phases[1]["ended_by"] == "gamma_entry reached":
        assert 0.0 <= gamma[i] - s.gamma_entry <= turn(i)
    else:  # a limit came first: below the entry angle
        assert gamma[i] < s.gamma_entry
    i = ends["arc"]
    assert 0.0 <= -s.gamma_exit - gamma[i] <= turn(i)
    assert turn(i) < math.radians(0.05)  # one 0.01 s sample at about 3 deg/s
    i = ends["pull-out"]
    assert -math.radians(4.0) < gamma[i] < 0.0  # pulled out just below the horizon
    for phase, level in (("pull-up", s.n_pull), ("injection", s.target_g),
                         ("arc", s.target_g), ("pull-out", s.n_pull), ("recovery", 1.0)):
        i = ends[phase]
        assert nref[i] == pytest.approx(level, abs=1e-5), phase
        assert abs(nz[i] - level) < tracking, (phase, nz[i])
