"""The whole mission (issue 14): ballistic arc, load-factor bounds, named limits, bad input,
and the fixed-wing twin's elevator n_z loop."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from freewing.errors import ConfigError
from freewing.scenarios.mission import MissionSpec, reachable_entry
from freewing.scenarios.mission_flight import MissionSetup, fly
from freewing.scenarios.mission_metrics import arc_bound, longest_run, mission_metrics
from freewing.simulation.maneuver import END_REASONS, PHASE_REASONS, PHASES, S

G0 = 9.80665


@pytest.fixture(scope="module")
def missions():
    """One calm-air zero-g mission per control case (default spec)."""
    return {c: fly(control=c) for c in ("alpha+nz", "alpha", "none", "fixed")}


@pytest.mark.parametrize("V,gamma_deg", [(100.0, 45.0), (110.0, 60.0)])
def test_arc_without_aerodynamics_is_ballistic(V, gamma_deg):
    """No aerodynamics, thrust law 'cancel drag' = no thrust: the arc from gamma to -gamma
    lasts 2 V sin(gamma) / g (within 1 %), and n_z stays 0 at the fuselage cg."""
    spec = MissionSpec(gamma_entry_deg=gamma_deg, control="none", lateral=False)  # no moment at 0 g
    setup = MissionSetup.build(spec)
    # no aerodynamics: nothing turns the fuselage with the path, so its alpha limits are off
    sp = setup.sp.copy()
    for name in ("alpha", "wing_alpha", "theta_w"):
        sp[S[f"{name}_min"]], sp[S[f"{name}_max"]] = -np.inf, np.inf
    setup = dataclasses.replace(setup, model=setup.model.variant(aerodynamics=False), sp=sp)
    g = math.radians(gamma_deg)
    x = np.zeros(14)
    x[2], x[4], x[6] = -3000.0, g, setup.y0[6]
    x[7] = V
    res = setup.fly(start="arc", y0=x)
    arc = next(p for p in res.phases if p["phase"] == "arc")
    assert arc["ended_by"] == "gamma_exit reached"
    duration = arc["end_s"] - arc["start_s"]
    bound = 2.0 * V * math.sin(g) / G0
    assert duration == pytest.approx(bound, rel=0.01)
    assert arc_bound(V, g, g, 0.0) == pytest.approx(bound, rel=1e-12)
    sel = res["phase"] == PHASES.index("arc")
    assert np.abs(res["n_z"][sel]).max() < 1e-6


def test_the_bound_bounds_the_flown_stretch():
    """Issue 22: at 80 m/s, 30 deg the stretch within 0.01 g (11.63 s) exceeded the point-mass
    time at the target itself (11.62 s); the bound at the band's top holds."""
    m = fly(airspeed=80.0, gamma_entry_deg=30.0).metrics
    assert m["duration_nz_10mg_s"] <= m["arc_bound_s"] < m["duration_nz_10mg_s"] + 0.5


def test_point_mass_bound_partial_g_is_longer_than_ballistic():
    """At a constant normal load n > 0 the arc between the same angles lasts longer than the
    ballistic one (gamma turns slower), and the integration reproduces n = 0."""
    V, g = 150.0, math.radians(45.0)
    assert arc_bound(V, g, g, 0.38) > arc_bound(V, g, g, 0.0)
    assert arc_bound(V, g, g, 1e-9) == pytest.approx(arc_bound(V, g, g, 0.0), rel=1e-6)


def test_pull_up_and_pull_out_stay_within_n_pull(missions):
    for case, res in missions.items():
        m = res.metrics
        assert res.completed, (case, res.end_reason)
        assert m["pull_excess_g"] <= 0.1, case
        assert m["peak_load_g"] <= res.spec.n_pull + 0.1, case


def test_every_phase_is_flown_and_ended_by_a_named_reason(missions):
    for case, res in missions.items():
        assert [p["phase"] for p in res.phases] == list(PHASES), case
        for p in res.phases:
            assert p["ended_by"] in PHASE_REASONS, (case, p)
            assert p["end_s"] >= p["start_s"]
        assert res.end_reason in END_REASONS


def test_limits_that_end_phases_are_named():
    """A floor under the start and a steep exit angle end the arc by the floor; a low airspeed
    limit ends the pull-up early, each named. The floor case starts at 80 m/s: from the
    default 100 m/s the arc climbs 1650 m and its steep dive would pass the envelope's
    Mach 0.6 before the floor, so "Mach limit near" ends it first (physics, not a fault)."""
    res = fly(floor=1450.0, altitude=1500.0, gamma_exit_deg=85.0, airspeed=80.0)
    arc = next(p for p in res.phases if p["phase"] == "arc")
    assert arc["ended_by"] == "altitude floor near"
    assert res.completed and res.metrics["min_altitude_m"] >= 1450.0
    assert res.metrics["peak_mach"] < 0.6
    ac = MissionSpec().aircraft.replace(**{"envelope.max_airspeed": 150.0})
    spec = MissionSpec(aircraft=ac, gamma_entry_deg=20.0)
    res = fly(spec)
    pull = next(p for p in res.phases if p["phase"] == "pull-up")
    assert pull["ended_by"] in ("airspeed limit near", "gamma_entry reached")
    assert res["airspeed"].max() <= 150.0


def test_a_hard_limit_ends_the_mission_and_is_named():
    """A pull-up that needs more wing incidence than the theta_w limit ends the mission, the
    phase says so."""
    ac = MissionSpec().aircraft.replace(**{"limits.theta_w_deg": [-25.0, 4.0]})
    res = fly(MissionSpec(aircraft=ac))
    assert res.end_reason == "theta_w limit"
    assert res.phases[-1]["ended_by"] == "mission ended: theta_w limit"


@pytest.mark.parametrize("changes,words", [
    ({"target_g": 2.0}, ["target_g = 2 g", "[0, 2)"]),
    ({"target_g": -0.1}, ["target_g = -0.1 g"]),
    ({"n_pull": 4.0}, ["n_pull = 4 g", "max_load_factor = 3.8 g"]),
    ({"floor": 2000.0}, ["floor 2000 m", "start altitude 1500 m"]),
    ({"airspeed": 150.0, "gamma_entry_deg": 45.0}, ["gamma_entry = 45 deg", "limit"]),
    ({"gamma_entry_deg": 95.0}, ["gamma_entry_deg = 95 deg"]),
    ({"control": "pid"}, ["control 'pid'"]),
    ({"target_g": "venus"}, ["'venus'"]),
])  # fmt: skip
def test_bad_input_is_refused_before_anything_flies(changes, words, monkeypatch):
    import freewing.scenarios.mission_flight as mf

    def no_trim(*a, **k):
        raise AssertionError("trimmed before the input was checked")

    monkeypatch.setattr(mf, "trim", no_trim)
    with pytest.raises(ConfigError) as exc:
        MissionSetup.build(MissionSpec(**changes))
    for w in words:
        assert w in str(exc.value)


def test_reachable_entry_names_its_limit():
    r = reachable_entry(MissionSpec(airspeed=150.0))
    assert r["limit"].startswith("the airspeed") and r["gamma_max"] < math.radians(45.0)
    assert reachable_entry(MissionSpec(airspeed=100.0))["gamma_max"] > math.radians(45.0)


def test_target_levels_and_free_wing_quality(missions):
    """The free wing with both loops holds 0 g within 0.01 g over the arc once its entry
    transient (< 0.25 s) is over; the named Moon and Mars levels are flown at their level.

    The entry transient is the injection ramp's tracking error, which the arc inherits: the
    paper's hinge-moment PI (Table 2 gains) lags the set-point ramp, on the issue-10 reference
    aircraft by about 0.015-0.02 g at the default 1 g/s jerk; it grows with the ramp rate, and
    at 0.5 g/s the whole arc, entry included, stays within 0.01 g."""
    res = missions["alpha+nz"]
    m = res.metrics
    start = next(p for p in res.phases if p["phase"] == "arc")["start_s"]
    settled = (res["phase"] == PHASES.index("arc")) & (res.time >= start + 0.25)
    assert m["entry_transient_s"] < 0.25
    assert np.abs(res["n_z"][settled]).max() < 0.01
    gentle = fly(jerk=0.5).metrics
    assert gentle["arc_peak_nz_g"] < 0.01
    assert gentle["entry_peak_deviation_g"] < m["entry_peak_deviation_g"]
    assert m["duration_nz_10mg_s"] > 0.9 * m["arc_duration_s"]
    assert m["duration_nz_10mg_s"] <= m["duration_nz_50mg_s"]
    assert m["duration_vec_10mg_s"] <= m["duration_nz_10mg_s"] + 1e-9
    mars = fly(target_g="mars", output_dt=0.01)
    assert mars.spec.target_g == 0.38
    assert mars.metrics["arc_peak_nz_g"] < 0.02


def test_longest_run():
    t = np.arange(10.0)
    ok = np.array([1, 1, 0, 1, 1, 1, 1, 0, 1, 1], bool)
    assert longest_run(t, ok) == (3.0, 3.0, 6.0)
    assert longest_run(t, np.zeros(10, bool))[0] == 0.0


def test_metrics_reproduce_from_the_result(missions):
    res = missions["fixed"]
    m = mission_metrics(res)
    for k in ("duration_nz_10mg_s", "duration_vec_50mg_s", "arc_rms_nz_g", "peak_airspeed"):
        assert m[k] == res.metrics[k]
    h = res["altitude"]
    assert m["altitude_gained_m"] == pytest.approx(h.max() - h[0])


def test_elevator_nz_loop_poles():
    """The fixed-wing twin's loop (K_P 0.03, K_I 0.10, K_q 0.25) closed around the linearised
    locked-wing twin: the short period at about -9.3 +- 6.7j 1/s (zeta 0.81), the integral
    pole real near -2.8 1/s, every pole in the left half plane but the neutral flight-path
    mode."""
    import control

    from freewing.analysis.linearize import linearize, longitudinal
    from freewing.analysis.study import free_and_fixed
    from freewing.config import Aircraft
    from freewing.control.nz_elevator import NzElevatorController

    (_, _), (fixed, tx) = free_and_fixed(Aircraft.reference(), 150.0)
    lin = longitudinal(linearize(fixed, tx))
    plant = control.ss(lin.A, lin.B[:, [0]], lin.C, lin.D[:, [0]], inputs=["elevator"],
                       outputs=lin.output_labels, name="plant")  # fmt: skip
    ctrl = NzElevatorController().state_space(with_reference=True)
    with pytest.warns(UserWarning, match="Unused output"):  # the plant's other outputs
        cl = control.interconnect([plant, ctrl], inplist=["n_z_ref"], outlist=["n_z"],
                                  inputs=["n_z_ref"], outputs=["n_z"])  # fmt: skip
    poles = np.linalg.eigvals(cl.A)
    sp = poles[np.abs(poles.imag) > 1.0]
    assert len(sp) == 2
    assert np.abs(sp.real + 9.3).max() < 0.5 and np.abs(np.abs(sp.imag) - 6.7).max() < 0.5
    assert -sp[0].real / abs(sp[0]) == pytest.approx(0.81, abs=0.02)
    integral = poles[(np.abs(poles.imag) < 1e-9) & (np.abs(poles + 2.8) < 0.3)]
    assert len(integral) == 1
    rest = poles[np.abs(poles) > 1e-6]
    assert np.all(rest.real < 0.0)


def test_cli_mission_json_and_bad_input(capsys, tmp_path):
    import json

    from freewing.cli import main

    assert main(["mission", "--json", "--out", str(tmp_path), "--target", "moon"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["end_reason"] == "completed" and out["metrics"]["target_g"] == 0.165
    assert [p["phase"] for p in out["metrics"]["phases"]] == list(PHASES)
    assert all((tmp_path / f).stat().st_size > 10_000
               for f in ("mission.png", "mission-controls.png"))  # fmt: skip
    assert main(["mission", "--target", "2.5", "--no-figures"]) == 2
    assert "target_g = 2.5 g" in capsys.readouterr().err
    assert main(["mission", "plan", "--airspeed", "130", "--gamma-entry-deg", "20,60",
                 "--out", str(tmp_path), "--json"]) == 0  # fmt: skip
    plan = json.loads(capsys.readouterr().out)
    assert plan["best"]["gamma_entry_deg"] == 20.0
    assert all(r["duration_nz_10mg_s"] <= r["bound_s"] for r in plan["rows"] if r["completed"])
    assert plan["rows"][1]["status"].startswith("not flown: gamma_entry = 60 deg")
    assert (tmp_path / "plan.csv").exists() and (tmp_path / "plan.png").exists()
