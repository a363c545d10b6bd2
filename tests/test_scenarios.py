"""Reduced-gravity scenarios (paper sec. IV.B): the paper's findings measured, metrics, the
wing-fuselage interaction, figures and the CLI."""

import json
import math

import numpy as np
import pytest

from freewing.cli import main
from freewing.cli.simulate_cmd import JSON_KEYS
from freewing.core.aero import N_DIAG, aero_forces
from freewing.core.rhs import G0
from freewing.errors import ConfigError
from freewing.scenarios import (
    entry_pitch,
    plot_cases,
    run_cases,
    run_scenario,
    setup,
    wing_interaction_nz,
    wing_interaction_study,
)


@pytest.fixture(scope="module", params=["zero-g", "partial-g"])
def cases(request):
    return request.param, run_cases(request.param)


def test_paper_findings(cases):
    """Paper sec. IV.B on the reference aircraft (no body moment): alpha control shortens the
    transient and alone settles n_z onto the set-point; the uncontrolled flight never settles
    (the tail carries the pitch-rate moment of the curved path); adding the n_z controller
    settles too, but later and no better (docs/against-the-paper.md: nz_quality)."""
    name, res = cases
    m = {c: r.metrics for c, r in res.items()}
    assert all(r.end_reason == "completed" for r in res.values())
    # alpha control: the short-period transient dies out sooner than uncontrolled
    assert m["alpha"]["quasi_steady_time_s"] < 0.5 * m["none"]["quasi_steady_time_s"]
    assert m["none"]["settling_time_s"] is None
    assert m["alpha"]["settling_time_s"] < 2.0
    assert 3.0 < m["alpha+nz"]["settling_time_s"] < 6.0
    for c in ("alpha", "alpha+nz"):
        assert m[c]["usable_duration_s"] > 20.0
        assert m[c]["rms_deviation_late_g"] < 0.1 * m["none"]["rms_deviation_late_g"]
    # the n_z loop does not improve on alpha control alone: its late RMS error is no smaller
    assert m["alpha+nz"]["rms_deviation_late_g"] > m["alpha"]["rms_deviation_late_g"]
    # the fuselage attitude is held by the alpha loop
    late = res["alpha"].time > 5.0
    assert np.abs(res["alpha"]["alpha"][late]).max() < math.radians(0.05)


def test_zero_g_trajectory_is_a_parabola():
    """Ballistic: apex speed V0 cos theta0, height (V0 sin theta0)^2 / 2 g0, back at the entry
    altitude after 2 V0 sin theta0 / g0."""
    m = run_scenario("zero-g", control="alpha+nz").metrics
    v0, th0 = 150.0, math.pi / 3
    assert m["min_airspeed"] == pytest.approx(v0 * math.cos(th0), rel=0.01)
    assert m["altitude_gained_m"] == pytest.approx((v0 * math.sin(th0)) ** 2 / (2 * G0), rel=0.01)
    assert m["window_end_reason"] == "entry-altitude"
    assert m["window_end_s"] == pytest.approx(2 * v0 * math.sin(th0) / G0, rel=0.03)


def test_metrics_follow_the_definitions(cases):
    _, res = cases
    r = res["alpha+nz"]
    m = r.metrics
    k_end = np.searchsorted(r.time, m["window_end_s"])
    k_s = np.searchsorted(r.time, m["settling_time_s"])
    dev = r["n_z"][: k_end + 1] - m["g_level"]
    assert np.abs(dev[k_s:]).max() <= 0.01 < abs(dev[k_s - 1])
    assert m["rms_deviation_g"] == pytest.approx(np.sqrt(np.mean(dev[k_s:] ** 2)))
    assert m["peak_deviation_g"] == pytest.approx(np.abs(dev[k_s:]).max())
    assert m["usable_duration_s"] == pytest.approx(m["window_end_s"] - m["settling_time_s"])


def test_g_levels():
    assert entry_pitch(0.0) == pytest.approx(math.pi / 3)
    assert entry_pitch(0.38) == pytest.approx(math.pi / 4)
    assert entry_pitch(1.0) == 0.0
    sc = setup("partial-g", g=0.6)
    assert sc.inputs.hinge_moment == pytest.approx(0.6 * sc.trim.hinge_moment)
    assert sc.trim.hinge_moment == pytest.approx(67.39, abs=0.05)  # paper: M0 = 67.39 N m
    r = run_scenario("partial-g", g=0.6, control="alpha+nz", t_final=15.0)
    assert r.metrics["settling_time_s"] is not None
    assert r["n_z"][-1] == pytest.approx(0.6, abs=0.01)
    for bad in ({"name": "zero-g", "g": 0.2}, {"name": "partial-g", "g": 1.2},
                {"name": "lunar"}):  # fmt: skip
        with pytest.raises(ConfigError):
            setup(**bad)
    with pytest.raises(ConfigError, match="control"):
        run_scenario("zero-g", control="pid")


def test_wing_interaction_term_closes_the_momentum_balance(cases):
    """m f_cg + (S'' s^2 + S' s_dot + 2 w x S' s + w_dot x S + w x (w x S)) = F_ext: the
    fuselage-cg specific force and the wing terms add up to the applied forces."""
    name, res = cases
    sc = setup(name)
    r = res["alpha+nz"]
    a = sc.model.arrays
    wi = wing_interaction_nz(sc.model, r)
    assert np.abs(wi).max() > 0.01  # the injection transient swings the wing
    for k in (1, 5, 50, 500):  # 0.01 .. 5 s at the default spacing
        x, xd = r.states[k], r.state_derivatives[k]
        th, s = x[6], x[13]
        b = np.array([1, math.cos(th), math.sin(th), math.cos(2 * th), math.sin(2 * th)])
        db = np.array([0, -b[2], b[1], -2 * b[4], 2 * b[3]])
        d2b = np.array([0, -b[1], -b[2], -4 * b[3], -4 * b[4]])
        S, S1, S2 = b @ a.FC, db @ a.FC, d2b @ a.FC
        w, wd = x[10:13], xd[10:13]
        X = S2 * s**2 + S1 * xd[13] + 2 * np.cross(w, S1 * s) + np.cross(wd, S) + np.cross(
            w, np.cross(w, S))
        f = G0 * np.array([r["n_x"][k], r["n_y"][k], -r["n_z"][k]])
        ctrl = np.array([r["elevator"][k], 0, r["hinge_moment"][k], 0, 0, 0, 0, 0, 0, 0, 0])
        F, Fw = np.zeros(7), np.zeros(7)
        aero_forces(x, ctrl, a.JRC, a.JLC, a.RRC, a.RLC, a.ap, F, Fw, np.zeros(N_DIAG))
        F_ext = F[:3] + Fw[:3] * xd[9] + np.array([r["thrust"][k], 0, 0])
        np.testing.assert_allclose(a.total_mass * f + X, F_ext, atol=1e-7 * np.abs(F_ext).max())
        relative = (S2 * s**2 + S1 * xd[13] + 2 * np.cross(w, S1 * s))[2]
        assert wi[k] == pytest.approx(relative / (a.total_mass * G0), abs=1e-15)


def test_wing_interaction_study():
    rows = {r["variant"]: r for r in wing_interaction_study("zero-g", t_final=10.0)}
    damped, free = rows["x20 hinge damping"], rows["no extra hinge damping"]
    kicked = rows["x20 hinge damping, s0 = 0.5 rad/s"]
    assert damped["settling_time_s"] is not None
    assert free["settling_time_s"] is None  # without the paper's damping the loops fail
    assert kicked["wing_interaction_peak_g"] > damped["wing_interaction_peak_g"]
    assert damped["wing_interaction_rms_late_g"] < 1e-4  # after the transient: negligible


def test_figure(tmp_path, cases):
    name, res = cases
    path = plot_cases(res, tmp_path / f"{name}.png", title=name)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000


def test_cli_json(capsys):
    assert main(["simulate", "partial-g", "--target", "0.38", "--t-final", "8", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rows = doc["cases"]
    assert [r["case"] for r in rows] == ["none", "alpha", "alpha+nz"]
    assert doc["units"]["rms_deviation_g"] == "g" and doc["files"] == []
    # the injection into the arc is no steady flight: no slow kinematic root is flagged
    assert all(doc["stability"][c]["stable"] for c in ("none", "alpha", "alpha+nz"))
    assert all(set(r) == set(JSON_KEYS) for r in rows)
    assert rows[2]["settling_time_s"] > 0 and rows[2]["end_reason"] == "completed"


def test_cli_table_and_errors(tmp_path, capsys):
    assert main(["simulate", "zero-g", "--t-final", "5", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "alpha+nz" in out and "zero-g-0g.png" in out
    assert (tmp_path / "zero-g-0g.png").exists() and (tmp_path / "zero-g-0g-none.parquet").exists()
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 3\n")
    assert main(["simulate", "zero-g", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and err.count("\n") == 1
    assert main(["simulate", "zero-g", "--target", "0.5"]) == 2
