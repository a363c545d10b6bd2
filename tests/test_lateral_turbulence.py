"""Three-axis Dryden turbulence: the lateral gust PSDs free vs fixed, the simulated encounter
against linear theory, the three-axis quality with confidence intervals, the frozen field."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from freewing.analysis.study import free_and_fixed
from freewing.config import Aircraft
from freewing.control.lateral import SideForceController, WingsLevelController
from freewing.core.aero import N_DIAG
from freewing.core.rhs import N_OUT
from freewing.scenarios.three_axis import (
    LATERAL_OUTPUTS,
    QUALITY,
    confidence_interval,
    lateral_gust_psd,
    three_axis_encounter,
)
from freewing.simulation import loop
from freewing.simulation.simulate import prepare

STD_KEY = {"n_y": "std_n_y_g", "p": "std_p_rad_s", "r": "std_r_rad_s", "phi": "std_phi_rad"}


@pytest.fixture(scope="module")
def encounter():
    return three_axis_encounter(t_final=60.0, seeds=range(1, 7))


@pytest.fixture(scope="module")
def linear():
    return lateral_gust_psd(omega=np.logspace(-3, 3, 3000))


def test_lateral_psds_of_free_and_fixed_wing_coincide(linear):
    """The hinge motion is symmetric: to first order it neither feels nor causes side gust
    response, so the lateral PSDs of free and fixed wing are the same."""
    for name in LATERAL_OUTPUTS:
        np.testing.assert_allclose(linear["free"][name], linear["fixed"][name], rtol=1e-8)


def test_simulated_lateral_spread_agrees_with_linear_theory(encounter, linear):
    """The standard deviations of n_y, p, r, phi from linear theory (the PSD's integral, side
    gust only) lie within the 95 % confidence interval of the simulated mean (nonlinear, u, v, w
    together, six 60 s realisations), widened by 5 % for the finite records' bias."""
    for case in ("free", "fixed"):
        q = encounter["cases"][case]["quality"]
        for name in LATERAL_OUTPUTS:
            sd = np.sqrt(np.trapezoid(linear[case][name], linear["omega"]))
            ci = q[STD_KEY[name]]
            assert 0.95 * ci["low"] < sd < 1.05 * ci["high"], (case, name, sd, ci)


def test_three_axis_quality_free_fixed_and_with_lateral_control(encounter):
    """n_z and the specific-force error: the free wing is better than the fixed one (CIs
    disjoint); n_y the same for both; the lateral loops cut the n_y and bank spread."""
    c = encounter["cases"]
    for k in ("std_n_z_g", "rms_error_g"):
        assert c["free"]["quality"][k]["high"] < c["fixed"]["quality"][k]["low"]
    assert c["free"]["quality"]["std_n_y_g"]["mean"] == pytest.approx(
        c["fixed"]["quality"]["std_n_y_g"]["mean"], rel=0.02)
    for k in ("std_n_y_g", "std_phi_rad", "std_p_rad_s"):
        assert c["free+lateral"]["quality"][k]["high"] < c["free"]["quality"][k]["low"]
    for case in c.values():
        for k in QUALITY:
            ci = case["quality"][k]
            assert ci["low"] < ci["mean"] < ci["high"] and ci["n"] == 6


def test_confidence_interval_is_the_student_t_interval():
    x = np.array([1.0, 2.0, 4.0, 3.5])
    ci = confidence_interval(x)
    half = stats.t.ppf(0.975, 3) * x.std(ddof=1) / 2.0
    assert ci["mean"] == pytest.approx(2.625)
    assert ci["high"] - ci["mean"] == pytest.approx(half)
    with pytest.raises(ValueError, match="2 realisations"):
        confidence_interval([1.0])


def test_frozen_field_reaches_the_tail_later():
    """The closed loop gives the wing the gust record at t and tailplane and fin at t - delay
    (u, v and w)."""
    ac = Aircraft.reference()
    (model, tr), _ = free_and_fixed(ac, 150.0)
    dt, delay = 0.01, 0.0137
    gust = np.random.default_rng(0).normal(size=(200, 3))
    run = prepare(model, tr.state, 1.5, inputs=tr.inputs, gust=gust, gust_dt=dt,
                  tail_delay=delay, controllers=(SideForceController(), WingsLevelController()))
    ctrl = np.empty(loop.N_CTRL)
    for t in (0.5, 1.234):
        loop.augmented_rhs(t, run.y0, run.cfg, np.empty(loop.N_AUG), ctrl, np.zeros(N_DIAG),
                           np.empty(N_OUT))  # fmt: skip
        k = np.arange(200) * dt
        for c in range(3):
            assert ctrl[3 + c] == pytest.approx(np.interp(t, k, gust[:, c]), abs=1e-12)
            assert ctrl[6 + c] == pytest.approx(np.interp(t - delay, k, gust[:, c]), abs=1e-12)
