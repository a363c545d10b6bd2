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
    i = ends["pull-out"]  # just below the horizon: the lead angle of the ramp to 1 g
    lead = (s.n_pull - 1.0) * G0 * _ramp_time(s.n_pull, 1.0, s.jerk) / (2.0 * res["airspeed"][i])
    assert 0.0 <= gamma[i] + lead <= turn(i) and gamma[i] < 0.0
    for phase, level in (("pull-up", s.n_pull), ("injection", s.target_g),
                         ("arc", s.target_g), ("pull-out", s.n_pull), ("recovery", 1.0)):
        i = ends[phase]
        assert nref[i] == pytest.approx(level, abs=1e-5), phase
        assert abs(nz[i] - level) < tracking, (phase, nz[i])


def _schedule():
    from freewing.scenarios.mission import MissionSpec
    from freewing.scenarios.mission_flight import MissionSetup

    return MissionSetup.build(MissionSpec())


def test_each_hard_limit_ends_the_mission_just_beyond_it_and_not_at_it():
    """The hard limits (maneuver._hard_limit), one at a time with every other far inside:
    at the limit the run goes on, just beyond it it ends with that limit's code."""
    from freewing.simulation.maneuver import END_REASONS, S, _hard_limit

    sp = _schedule().sp.copy()
    limits = {"floor": 100.0, "max_airspeed": 200.0, "max_dynamic_pressure": 20000.0,
              "max_mach": 0.6, "max_load_factor": 3.0, "alpha_min": -0.3, "alpha_max": 0.3,
              "wing_alpha_min": -0.2, "wing_alpha_max": 0.2, "theta_w_min": -0.4,
              "theta_w_max": 0.4, "max_time": 100.0}
    for k, v in limits.items():
        sp[S[k]] = v

    def code(t=10.0, alt=1000.0, V=150.0, q=10000.0, mach=0.4, n=1.0, alpha=0.0,
             wing=(0.0, 0.0), theta_w=0.0):
        y, out, diag = np.zeros(20), np.zeros(13), np.zeros(14)
        y[2], y[6] = -alt, theta_w
        out[0], out[1], out[8] = alpha, V, n
        diag[2], diag[3], diag[4] = wing[0], wing[1], q
        return END_REASONS[_hard_limit(t, y, out, diag, mach, sp)]

    assert code() == "completed"  # 0: no limit crossed
    eps = 1e-9
    cases = [("altitude floor", "alt", 100.0, -eps), ("airspeed limit", "V", 200.0, eps),
             ("dynamic-pressure limit", "q", 20000.0, eps), ("Mach limit", "mach", 0.6, eps),
             ("load-factor limit", "n", 3.0, eps), ("fuselage-alpha limit", "alpha", 0.3, eps),
             ("fuselage-alpha limit", "alpha", -0.3, -eps),
             ("theta_w limit", "theta_w", 0.4, eps), ("theta_w limit", "theta_w", -0.4, -eps),
             ("duration limit", "t", 100.0, eps)]
    for reason, name, at, beyond in cases:
        assert code(**{name: at}) == "completed", (reason, at)
        assert code(**{name: at + beyond}) == reason, (reason, at + beyond)
    for wing in ((0.2 + eps, 0.0), (0.0, 0.2 + eps), (-0.2 - eps, 0.0), (0.0, -0.2 - eps)):
        assert code(wing=wing) == "wing-alpha limit", wing  # either half, either side
    assert code(wing=(0.2, -0.2)) == "completed"


@pytest.mark.parametrize(("V", "gamma_deg"), [(140.0, -45.0), (110.0, -30.0), (150.0, 2.0)])
def test_pull_out_prediction_against_an_independent_point_mass(V, gamma_deg):
    """maneuver.pull_out_prediction (semi-implicit Euler, 0.1 s) against scipy's solution of
    the same point mass written here: d gamma/dt = (n - cos gamma) g/V, dV/dt = T/m - D/m -
    g sin gamma, dh/dt = V sin gamma, D/m = (S/m) q (C_D0 + k C_L^2), C_L = n g/((S/m) q),
    n the cosine ramp from the target to n_pull, until gamma >= 0 after the ramp (begun while
    still climbing, the path dips below the horizon during the ramp); to within the Euler
    method's 0.1 s step."""
    from scipy.integrate import solve_ivp

    from freewing.environment.atmosphere import isa
    from freewing.simulation.maneuver import S, pull_out_prediction

    setup = _schedule()
    sp, s = setup.sp, setup.spec
    alt, gamma = 2000.0, math.radians(gamma_deg)
    tau = _ramp_time(s.target_g, s.n_pull, s.jerk)

    def n_of(t):
        x = min(max(t / tau, 0.0), 1.0)
        return s.target_g + (s.n_pull - s.target_g) * 0.5 * (1.0 - math.cos(math.pi * x))

    def rhs(t, z):
        gam, v, h = z
        q = 0.5 * isa(alt + h)[0] * v * v
        cl = n_of(t) * G0 / (sp[S["area_over_mass"]] * q)
        drag = sp[S["area_over_mass"]] * q * (sp[S["drag_cd0"]] + sp[S["drag_k"]] * cl * cl)
        return [(n_of(t) - math.cos(gam)) * G0 / v,
                sp[S["thrust_pull_out"]] / sp[S["mass"]] - drag - G0 * math.sin(gam),
                v * math.sin(gam)]

    def level(t, z):
        return z[0] if t >= tau else -1.0

    level.terminal, level.direction = True, 1
    sol = solve_ivp(rhs, (0.0, 200.0), [gamma, V, 0.0], events=level, rtol=1e-10,
                    atol=1e-10, max_step=0.05, dense_output=True)  # fmt: skip
    lost = -sol.y[2].min()
    peak = sol.y[1].max()
    dh, vmax = pull_out_prediction(V, gamma, alt, G0, sp)
    if gamma > 0.0:  # a shallow dip of a few metres: the Euler step's error is a metre
        assert lost > 3.0
        assert dh == pytest.approx(lost, abs=2.0)
    else:  # a real pull-out: it dives and speeds up
        assert lost > 100.0 and peak > V
        assert dh == pytest.approx(lost, rel=0.03)
    assert vmax == pytest.approx(peak, rel=0.01)


def test_stored_mach_and_dynamic_pressure_from_the_airspeed(mission):
    """The stored Mach number is V / a(h) and the dynamic pressure 1/2 rho V^2, with the ICAO
    atmosphere of ``ambiance`` (not the compiled ISA kernel); achieved: round-off."""
    from freewing.environment.atmosphere import isa

    rho, _, _, a = isa(mission["altitude"])
    V = mission["airspeed"]
    assert mission["mach"] == pytest.approx(V / a, rel=1e-9)
    assert mission["dynamic_pressure"] == pytest.approx(0.5 * rho * V * V, rel=1e-9)


def test_a_predicted_limit_ends_the_arc_at_the_first_prediction_that_sees_it():
    """The arc predicts the pull-out every 0.05 s (every 5th sample of 0.01 s): an arc ended
    by "altitude floor near" ends at a prediction sample where the predicted lowest altitude
    (maneuver.pull_out_prediction from the stored state, less the margin) reaches the floor,
    and the prediction one interval earlier did not. Over four floors at least one is reached
    between two predictions (the arc goes on to the next one): with a prediction at every
    sample none would be."""
    from freewing.scenarios.mission_flight import MissionSetup
    from freewing.simulation.maneuver import pull_out_prediction

    seen_between = []
    for floor in (1450.0, 1452.0, 1455.0, 1460.0):
        res = fly(floor=floor, altitude=1500.0, gamma_exit_deg=85.0, airspeed=80.0)
        arc = next(p for p in res.phases if p["phase"] == "arc")
        assert arc["ended_by"] == "altitude floor near"
        sp, s = MissionSetup.build(res.spec).sp, res.spec
        every = round(0.05 / s.dt)
        i = _index(res, arc["end_s"])

        def low(k, res=res, sp=sp, s=s):
            dh, _ = pull_out_prediction(res["airspeed"][k], res["gamma"][k],
                                        res["altitude"][k], G0, sp)  # fmt: skip
            return res["altitude"][k] - dh * (1.0 + s.margin)

        assert i % every == 0, floor
        assert low(i) <= floor < low(i - every), floor
        seen_between.append(low(i - 1) <= floor)
    assert any(seen_between), seen_between
