"""Aerodynamics, trim, linearization, modes and step responses (issue: aerodynamic model, trim,
linearization and the flight characteristics of free wing versus fixed wing)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import freewing as fw
from freewing.aerodynamics import estimation as est
from freewing.analysis.linearize import INPUT_NAMES, linearize, longitudinal
from freewing.analysis.modes import PHUGOID_MODES, find, modes
from freewing.analysis.step import step_response
from freewing.analysis.study import free_and_fixed
from freewing.analysis.trim import TrimError, trim
from freewing.core.rhs import OUTPUTS

PAPER_TRIM = {"hinge_moment": 67.39, "elevator": 0.02982, "thrust": 623.0,
              "wing_deflection": 0.02096}  # fmt: skip


@pytest.fixture(scope="module")
def ref():
    return fw.Aircraft.reference()


@pytest.fixture(scope="module")
def pair(ref):
    return free_and_fixed(ref)


@pytest.fixture(scope="module")
def lins(pair):
    (free, tf), (fixed, tx) = pair
    return linearize(free, tf), linearize(fixed, tx)


def test_trim_reproduces_paper(pair):
    (_, tf), _ = pair
    for key, value in PAPER_TRIM.items():
        # the reference aircraft is calibrated to these values (scripts/calibrate_reference.py);
        # achieved: 1.2e-6 relative (thrust), tolerance ~10x
        assert getattr(tf, key) == pytest.approx(value, rel=1.5e-5), key
    assert tf.alpha == 0.0 and tf.residual < 1e-10


def test_fixed_wing_trims_at_the_same_point(pair):
    (_, tf), (_, tx) = pair
    assert tx.alpha == pytest.approx(0.0, abs=1e-9)
    assert tx.elevator == pytest.approx(tf.elevator, rel=1e-7)
    assert tx.thrust == pytest.approx(tf.thrust, rel=1e-7)


def test_trim_general_conditions(ref):
    m = fw.FreeWing(ref)
    climb = trim(m, airspeed=150.0, gamma=math.radians(5.0))
    level = trim(m, airspeed=150.0)
    # climbing needs the weight component along the path: dT ~ W sin(gamma)
    w = ref.total_mass * 9.80665
    assert climb.thrust - level.thrust == pytest.approx(w * math.sin(math.radians(5)), rel=0.02)
    pull = trim(m, airspeed=150.0, load_factor=2.0)
    assert pull.hinge_moment > 1.5 * level.hinge_moment  # the wing lift doubles
    _, out = m.evaluate(pull.state, pull.inputs)
    assert out["n_z"] == pytest.approx(2.0, rel=1e-6)
    fixed_T = trim(m, airspeed=150.0, gamma=None, thrust=level.thrust + 200.0)
    assert math.sin(fixed_T.gamma) == pytest.approx(200.0 / w, rel=0.02)  # excess thrust climbs
    fixed_e = trim(m, airspeed=150.0, alpha=None, elevator=level.elevator + 0.01)
    assert fixed_e.alpha < level.alpha  # more elevator (TE down) pitches the fuselage down


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"airspeed": 45.0}, "stall"),
        ({"airspeed": 150.0, "gamma": -0.3}, "thrust"),
        ({"airspeed": 150.0, "alpha": math.radians(19)}, "elevator"),
        ({"airspeed": -3.0}, "airspeed"),
        ({"airspeed": 150.0, "altitude": 30000.0}, "altitude"),
    ],
)
def test_trim_error_names_the_constraint(ref, kwargs, words):
    with pytest.raises(TrimError, match=words):
        trim(fw.FreeWing(ref), **kwargs)


def test_trim_error_says_by_how_much(ref):
    with pytest.raises(TrimError, match=r"by [0-9.e-]+ N"):
        trim(fw.FreeWing(ref), airspeed=150.0, gamma=-0.3)


def test_wing_is_statically_stable_about_its_hinge(pair):
    """The hinge is ahead of the ac: raising theta_w raises lift and the nose-down hinge
    moment, so s_dot decreases (weathercock stability of the free wing)."""
    (free, tf), _ = pair
    x = tf.state.copy()
    x[6] += 1e-3
    xd = free.derivatives(x, tf.inputs)
    assert xd[13] < 0 and xd[9] < 0  # restoring, and more lift (w_dot up)


def test_gust_enters_as_air_velocity(pair):
    (free, tf), _ = pair
    _, out = free.evaluate(tf.state, fw.Inputs(**_controls(tf), gust=(5.0, 0.0, 0.0)))
    assert out["airspeed"] == pytest.approx(145.0, rel=1e-9)  # tailwind along x_g
    _, out = free.evaluate(tf.state, fw.Inputs(**_controls(tf), gust=(0.0, 0.0, -3.0)))
    assert out["alpha"] == pytest.approx(math.atan2(3.0, 150.0), rel=1e-9)  # updraft


def _controls(tr):
    u = tr.inputs
    return {"elevator": u.elevator, "thrust": u.thrust, "hinge_moment": u.hinge_moment}


def test_jacobians_agree_with_finite_differences(pair, lins):
    """Two-point central differences with a different step (of the same right-hand side, so
    this checks the linearization's differencing, not the model). Achieved: A and C use 0.4 %
    of rtol 1e-4 / atol 1e-6, hence 1e-5 / 1e-7 (~25x margin); B and D (elevator, nearly
    linear) 2.3e-7 of rtol 1e-5 / atol 1e-7, hence 1e-7 / 1e-9 (~40x)."""
    (free, tf), _ = pair
    lin, _ = lins
    x0 = tf.state
    u0 = tf.inputs

    def f(x, inputs=u0):
        xdot, out = free.evaluate(x, inputs)
        return np.concatenate([xdot, [out[k] for k in OUTPUTS]])

    for j, name in enumerate(lin.state_labels):
        h = 1e-6 * max(abs(x0[j]), 1.0)
        e = np.zeros(14)
        e[j] = h
        col = (f(x0 + e) - f(x0 - e)) / (2 * h)
        np.testing.assert_allclose(lin.A[:, j], col[:14], rtol=1e-5, atol=1e-7, err_msg=name)
        np.testing.assert_allclose(lin.C[: len(OUTPUTS), j], col[14:], rtol=1e-5, atol=1e-7,
                                   err_msg=name)
    h = 1e-5
    up = fw.Inputs(elevator=u0.elevator + h, thrust=u0.thrust, hinge_moment=u0.hinge_moment)
    dn = fw.Inputs(elevator=u0.elevator - h, thrust=u0.thrust, hinge_moment=u0.hinge_moment)
    col = (f(x0, up) - f(x0, dn)) / (2 * h)
    i = INPUT_NAMES.index("elevator")
    np.testing.assert_allclose(lin.B[:, i], col[:14], rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(lin.D[: len(OUTPUTS), i], col[14:], rtol=1e-7, atol=1e-9)


def test_linear_model_has_named_signals_and_longitudinal_part(lins):
    lin, fixed = lins
    assert lin.state_labels == list(fw.STATE_NAMES)
    assert "theta_w" not in fixed.state_labels and fixed.nstates == 12
    for name in ("alpha", "airspeed", "theta", "q", "theta_w", "s", "n_x", "n_z"):
        assert name in lin.output_labels
    lo = longitudinal(lin)
    assert lo.state_labels == ["theta", "theta_w", "u", "w", "q", "s"]
    full = np.abs(np.linalg.eigvals(lin.A))
    # the short period and wing modes of the longitudinal part are those of the full model
    # (up to the weak altitude coupling through the density gradient)
    for e in np.linalg.eigvals(lo.A):
        if abs(e) > 1.0:
            assert np.min(np.abs(full - abs(e))) < 1e-5 * abs(e)


def test_paper_findings_on_modes(lins):
    lin, fixed = lins
    free_modes, fixed_modes = modes(lin), modes(fixed)
    sp_free, sp_fixed = find(free_modes, "short_period"), find(fixed_modes, "short_period")
    # short period of the free wing: less damped and of higher frequency than the fixed wing's
    assert sp_free.damping < sp_fixed.damping
    assert sp_free.natural_frequency > sp_fixed.natural_frequency
    # a high-frequency, poorly damped wing mode exists, and only for the free wing
    wing = find(free_modes, "wing")
    assert wing.natural_frequency > 2.0 * sp_free.natural_frequency and wing.damping < 0.05
    assert not [m for m in fixed_modes if m.name == "wing"]
    # the phugoid: an oscillation below 0.2 rad/s for the fixed wing; the free wing's splits
    # into two real roots below it (its lift is held by the hinge balance, not by the speed)
    assert find(fixed_modes, "phugoid").natural_frequency < 0.2
    slow = [m for m in free_modes if m.name in PHUGOID_MODES]
    assert len(slow) == 2 and all(m.natural_frequency < 0.2 for m in slow)


@pytest.fixture(scope="module")
def steps(pair):
    (free, tf), (fixed, tx) = pair
    return {
        "elevator": (step_response(free, tf, "elevator"), step_response(fixed, tx, "elevator")),
        "hinge": step_response(free, tf, "hinge_moment"),
    }


def test_elevator_step_hardly_excites_the_free_wing_phugoid(steps):
    free, fixed = steps["elevator"]
    dV_free = np.max(np.abs(free.nonlinear["airspeed"]))
    dV_fixed = np.max(np.abs(fixed.nonlinear["airspeed"]))
    assert dV_free < 0.3 * dV_fixed


def test_hinge_moment_step_excites_the_phugoid(steps):
    """+10 N m: the speed change over 30 s dwarfs the free wing's response to the elevator."""
    hinge = steps["hinge"]
    free_elev, _ = steps["elevator"]
    assert np.max(np.abs(hinge.nonlinear["airspeed"])) > 5 * np.max(
        np.abs(free_elev.nonlinear["airspeed"]))
    assert np.max(np.abs(hinge.nonlinear["theta"])) > math.radians(5)


# the fixed wing of the reference (static margin 0.03 c-bar) responds about 6x as strongly per
# radian of elevator as the free wing: its "small" step is smaller
@pytest.mark.parametrize("kind, input, amplitude", [
    ("free", "elevator", -0.0005), ("fixed", "elevator", -0.0001), ("free", "hinge_moment", 0.5),
])  # fmt: skip
def test_linear_and_nonlinear_agree_for_small_inputs(pair, kind, input, amplitude):
    (free, tf), (fixed, tx) = pair
    model, tr = (free, tf) if kind == "free" else (fixed, tx)
    resp = step_response(model, tr, input, amplitude, t_final=30.0, n_points=601)
    worst = max(resp.agreement().values())
    assert worst < 0.03, resp.agreement()


def test_estimation_formulas_limits():
    # high aspect ratio: lifting-line limit 2 pi; low: slender-wing pi A / 2
    assert est.lift_slope_datcom(1e4, 0.0) == pytest.approx(2 * math.pi, rel=1e-3)
    assert est.lift_slope_datcom(0.01, 0.0) == pytest.approx(math.pi * 0.01 / 2, rel=1e-3)
    # compressibility raises the slope (Prandtl-Glauert), sweep lowers it
    assert est.lift_slope_datcom(6, 0.0, 0.5) > est.lift_slope_datcom(6, 0.0)
    assert est.lift_slope_datcom(6, 0.5) < est.lift_slope_datcom(6, 0.0)
    # Munk: slender body -> k2 - k1 -> 1; sphere-like -> 0
    assert est.prolate_spheroid_k2_minus_k1(1e3) == pytest.approx(1.0, abs=1e-3)
    assert est.prolate_spheroid_k2_minus_k1(1.001) == pytest.approx(0.0, abs=2e-3)
    # Lamb's table: l/d = 4 -> k1 = 0.082, k2 = 0.860
    assert est.prolate_spheroid_k2_minus_k1(4.0) == pytest.approx(0.860 - 0.082, abs=2e-3)
    assert est.downwash_gradient(2 * math.pi, 8.0) == pytest.approx(0.5)


def test_file_overrides_estimates(ref):
    ac = ref.replace(**{"wing.lift_slope": 5.0, "body.cm_alpha": 0.1})
    co = est.resolve(ac)
    assert co.wing_lift_slope == 5.0 and co.body_cm_alpha == 0.1
    assert "wing_lift_slope" not in co.estimated


def test_missing_aero_section_is_a_clear_error(ref):
    d = ref.to_dict()
    del d["tail"]
    ac = fw.Aircraft.from_dict(d)
    with pytest.raises(fw.ConfigError, match=r"\[tail\]"):
        fw.FreeWing(ac)
    fw.FreeWing(ac, aerodynamics=False)  # mechanics need no aerodynamics


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sweep=st.floats(-20, 30), dihedral=st.floats(-10, 10), hinge_x=st.floats(-0.2, 0.3),
    ac_x=st.floats(-0.25, 0.05), tail_area=st.floats(0.15, 0.6), airspeed=st.floats(50, 220),
    altitude=st.floats(0, 8000), cg_x=st.floats(-0.3, 0.1),
)
def test_trim_converges_or_raises(ref, sweep, dihedral, hinge_x, ac_x, tail_area, airspeed,
                                  altitude, cg_x):
    ac = ref.replace(**{
        "hinge.sweep_deg": sweep, "hinge.dihedral_deg": dihedral,
        "hinge.position": [hinge_x, 0.0, 0.0], "wing.ac": [ac_x, 0.85, 0.0],
        "tail.area": tail_area, "wing_half.cg": [cg_x, 0.85, 0.0],
    })  # fmt: skip
    model = fw.FreeWing(ac)
    try:
        r = trim(model, airspeed=airspeed, altitude=altitude)
    except TrimError as exc:
        assert str(exc)  # a message, never a silent poor fit
        return
    assert r.residual < 1e-8
    values = [r.hinge_moment, r.elevator, r.thrust, r.wing_deflection, *r.state]
    assert np.all(np.isfinite(values))


def test_trim_converges_over_most_of_the_design_space(ref):
    """The property test above passes even if trim always raises; here 40 configurations drawn
    from the same ranges (fixed seed) must mostly trim. Draws outside the aerodynamic model's
    envelope (Mach > 0.6, refused before any solve) do not count. Achieved on the reference
    aircraft of issue 10: 32 of the 38 draws inside the envelope trim; the other 6 exceed a
    stated limit (wing stall angle, elevator travel), none fails to converge. Required: at
    least 80 % of the draws inside the envelope trimmed and at most 2 solver failures."""
    rng = np.random.default_rng(18)
    trimmed, outside, solver_failures = 0, 0, []
    for _ in range(40):
        u = rng.uniform
        sweep, dihedral, hinge_x, ac_x = u(-20, 30), u(-10, 10), u(-0.2, 0.3), u(-0.25, 0.05)
        tail_area, airspeed, altitude, cg_x = u(0.15, 0.6), u(50, 220), u(0, 8000), u(-0.3, 0.1)
        ac = ref.replace(**{
            "hinge.sweep_deg": sweep, "hinge.dihedral_deg": dihedral,
            "hinge.position": [hinge_x, 0.0, 0.0], "wing.ac": [ac_x, 0.85, 0.0],
            "tail.area": tail_area, "wing_half.cg": [cg_x, 0.85, 0.0],
        })  # fmt: skip
        try:
            r = trim(fw.FreeWing(ac), airspeed=airspeed, altitude=altitude)
        except TrimError as exc:
            if "envelope" in str(exc):
                outside += 1
            elif "limit" not in str(exc):
                solver_failures.append(str(exc))
            continue
        assert r.residual < 1e-8
        trimmed += 1
    assert outside <= 5, outside  # achieved: 2 (Mach 0.65, 0.66)
    assert trimmed >= 0.8 * (40 - outside), (trimmed, outside, solver_failures)
    assert len(solver_failures) <= 2, solver_failures
