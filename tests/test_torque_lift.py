"""Constant hinge moment -> constant n_z (paper sec. IV.B): the quasi-static hinge balance, in
closed form from the aircraft file, against the nonlinear model's steady flight; the analytic
limit n = M / M1 of an aircraft whose body carries no moment; the body moment as the cause of
the speed dependence."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.torque_lift import (
    HingeBalance,
    n_z_of,
    steady_load_factor,
    torque_lift_sweep,
)
from freewing.core.rhs import G0
from freewing.model import FreeWing


def balanced(ac):
    """The aircraft without sweep, its wing ac at the aircraft cg (hinge moved along x) and no
    body pitching moment: the tail then carries no load in steady flight."""
    m, m_w = ac.total_mass, 2 * ac.wing_half.mass
    d_ac, d_cg = -ac.wing.ac[0], -ac.wing_half.cg[0]
    hx = (d_ac - m_w / m * d_cg) / (1.0 - m_w / m)
    return ac.replace(**{"hinge.sweep_deg": 0.0, "hinge.position": [hx, 0.0, 0.0],
                         "body.cm0": 0.0, "body.cm_q": 0.0, "body.cm_alpha": 0.0})


REF = fw.Aircraft.reference()
#: the reference has no body moment (C_m0 = 0); the body moment earlier references used to
#: match M0 (C_m0 = +0.0159) gives the speed-dependent tail load of the sign test
CM0 = 0.0159287
AIRCRAFT = {"reference": REF, "table1-swept": fw.Aircraft.reference("table1-swept"),
            "body-moment": REF.replace(**{"body.cm0": CM0}), "balanced": balanced(REF)}


@pytest.mark.parametrize("name", list(AIRCRAFT))
@pytest.mark.parametrize(("airspeed", "fraction"), [(80.0, 1.0), (120.0, 0.38), (150.0, 0.0),
                                                    (180.0, 1.0), (100.0, -0.3)])
def test_hinge_balance_predicts_the_steady_load_factor(name, airspeed, fraction):
    """Within the balance's stated approximation: the terms it leaves out (wing arms at
    theta_w = 0, the pitch-rate part of the wing's flow) are below 1e-3 in n for wing angles of
    attack up to 0.1 rad."""
    ac = AIRCRAFT[name]
    free = FreeWing(ac)
    M = fraction * HingeBalance.of(ac).moment_per_g
    tr = steady_load_factor(free, airspeed, hinge_moment=M)
    assert tr.hinge_moment == pytest.approx(M, abs=1e-7 * max(1.0, abs(M)))
    assert tr.alpha == 0.0
    predicted = float(HingeBalance.of(ac).solve(M, airspeed)["n"])
    assert n_z_of(free, tr) == pytest.approx(predicted, abs=1e-3)


def test_without_body_moment_n_is_the_hinge_moment_over_M1_at_every_airspeed():
    """The analytic limit: wing ac at the aircraft cg and no body moment leave the tail
    unloaded, so n = M / M1 with M1 = g (m d_ac - m_W d_cg), the lift term minus the wing-weight
    term; the wing drag's moment about the hinge (D sin a_w d_ac, ~0.4 % of M) is all that
    remains."""
    ac = AIRCRAFT["balanced"]
    b = HingeBalance.of(ac)
    m1 = G0 * (ac.total_mass * b.lift_arm - b.wing_mass * b.weight_arm)
    assert b.x_ac == pytest.approx(0.0, abs=1e-12)
    assert b.moment_per_g == pytest.approx(m1, rel=1e-12)
    assert b.moment_per_g == pytest.approx(b.lift_moment_per_g - b.wing_weight_moment_per_g)
    free = FreeWing(ac)
    for airspeed in (90.0, 130.0, 180.0):
        for fraction in (0.38, 1.0):
            tr = steady_load_factor(free, airspeed, hinge_moment=fraction * m1)
            assert n_z_of(free, tr) == pytest.approx(fraction, rel=1e-2)


def test_body_moment_sets_the_speed_dependence_and_its_sign():
    """dn_z/dV at constant M comes from the q-bar-proportional tail load that trims the body
    moment: it changes sign with C_m0 and vanishes without it, while the fixed wing at
    constant elevator keeps its lift coefficient, so its n_z grows with V."""
    V = (140.0, 150.0, 160.0)
    up = torque_lift_sweep(REF.replace(**{"body.cm0": CM0}), airspeeds=V, g_levels=(1.0,))
    down = torque_lift_sweep(REF.replace(**{"body.cm0": -CM0}), airspeeds=V, g_levels=(1.0,))
    none = torque_lift_sweep(AIRCRAFT["balanced"], airspeeds=V, g_levels=(1.0,))
    s_up, s_down = up.slopes["free"][0], down.slopes["free"][0]
    assert s_up * CM0 > 0 and s_down * CM0 < 0
    assert s_up == pytest.approx(-s_down, rel=0.05)
    assert up.slopes["balance"][0] == pytest.approx(s_up, rel=0.05)
    assert abs(none.slopes["free"][0]) < 0.01 * none.slopes["fixed"][0]
    assert none.slopes["fixed"][0] > 0.5 * 2.0 / 150.0  # lift ~ V^2: dn/dV ~ 2 n / V at 1 g


def test_steady_load_factor_rejects_an_ambiguous_request():
    free = FreeWing(REF)
    with pytest.raises(ValueError, match="hinge_moment for a free wing"):
        steady_load_factor(free, 150.0, hinge_moment=1.0, elevator=0.0)
    with pytest.raises(ValueError, match="elevator for a locked wing"):
        steady_load_factor(free, 150.0, elevator=0.0)


def test_trim_accepts_a_root_that_minpack_calls_slow_progress(monkeypatch):
    """MINPACK reports "not making good progress" at points that already solve the trim to
    rounding (it happened in this sweep at 90 m/s); such a point is a trim, a real failure
    still raises."""
    import scipy.optimize

    # the module (freewing.analysis.trim is the function of the same name since issue 11)
    trim_mod = importlib.import_module("freewing.analysis.trim")

    def slow(*args, **kwargs):
        sol = scipy.optimize.root(*args, **kwargs)
        sol.success = False
        sol.message = "The iteration is not making good progress"
        return sol

    free = FreeWing(REF)
    monkeypatch.setattr(trim_mod, "root", slow)
    tr = trim_mod.trim(free, airspeed=150.0)
    assert tr.residual < 1e-9

    def stuck(fun, x0, **kwargs):  # stops at its first guess, which solves nothing
        sol = slow(fun, x0, **kwargs)
        sol.x = np.asarray(x0, float)
        return sol

    monkeypatch.setattr(trim_mod, "root", stuck)
    with pytest.raises(trim_mod.TrimError, match="did not converge"):
        trim_mod.trim(free, airspeed=150.0)
