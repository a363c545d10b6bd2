"""Gust sensitivity in the frequency domain: PSDs and variances of the specific accelerations
for the four configurations, two independent ways."""

from __future__ import annotations

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.spectra import CONFIGURATIONS, gust_models, pade_delay, variance_table


@pytest.fixture(scope="module")
def models():
    return gust_models(fw.Aircraft.reference())


@pytest.fixture(scope="module")
def table(models):
    return variance_table(models)


def test_psd_and_lyapunov_variances_agree(table, models):
    """Every stable configuration: the two routes agree (achieved 1.6e-3 relative, the
    Lyapunov route's Pade delay against the PSD integral's exact one; tolerance 5e-3). The
    uncontrolled free wing of the reference aircraft (thrust held) has a slow divergent speed
    mode, so no bounded variance: its Lyapunov entries are NaN (its PSD integral is that of
    the transfer function)."""
    assert len(table) == 8
    for row in table:
        unstable = np.linalg.eigvals(models.systems[row["configuration"]].A).real.max() > 1e-6
        for resp in ("nx", "nz"):
            a, b = row[f"var_{resp}_psd"], row[f"var_{resp}_lyapunov"]
            assert a > 0
            if unstable:
                assert np.isnan(b), row
            else:
                assert a == pytest.approx(b, rel=5e-3), row
    assert [r["configuration"] for r in table if np.isnan(r["var_nz_lyapunov"])] == ["free"] * 2


@pytest.mark.parametrize("conf", ["fixed", "free+alpha+nz"])
def test_transfer_function_matches_python_control(models, conf):
    """The eigen-decomposition frequency response equals python-control's evaluation of
    C (sI - A)^-1 B + D, with the tail channel delayed."""
    sys = models.systems[conf]
    o = sys.output_labels.index("n_z")
    b, t = sys.input_labels.index("w_gust"), sys.input_labels.index("w_gust_tail")
    w = np.logspace(-2, 2, 30)
    ref = np.array([sys(1j * wk)[o, b] + sys(1j * wk)[o, t] * (np.exp(-1j * wk * models.delay)
                                                               - 1) for wk in w])
    np.testing.assert_allclose(models.transfer(conf, "w", "n_z", w), ref, rtol=1e-8,
                               atol=1e-12)


def test_pade_delay_matches_exact_delay_in_the_band(models):
    w = np.logspace(-2, 2, 50)
    P = pade_delay(models.delay)
    np.testing.assert_allclose(P(1j * w), np.exp(-1j * w * models.delay), atol=1e-9)
    w = np.logspace(2, 2.5, 20)  # still good to 1e-6 at 300 rad/s
    np.testing.assert_allclose(P(1j * w), np.exp(-1j * w * models.delay), atol=1e-6)


def test_free_wing_less_sensitive_at_low_frequency(models):
    """Paper sec. IV.C: lower lines on the left-hand sides of Fig. 10 for the free wing."""
    w = np.logspace(-2, 0, 200)
    for gust in ("u", "w"):
        free = models.psd("free", gust, "n_z", w)
        fixed = models.psd("fixed", gust, "n_z", w)
        assert np.trapezoid(free, w) < 0.5 * np.trapezoid(fixed, w)


def test_moment_control_removes_low_frequency_nz(models):
    w = np.logspace(-3, 0, 200)
    for gust in ("u", "w"):
        with_moment = models.psd("free+alpha+nz", gust, "n_z", w)
        alpha_only = models.psd("free+alpha", gust, "n_z", w)
        assert np.trapezoid(with_moment, w) < 0.1 * np.trapezoid(alpha_only, w)


def test_all_configurations_present(models):
    assert tuple(models.systems) == CONFIGURATIONS


def test_controllers_and_the_w_gust_nz_variance(table):
    """Paper sec. IV.C: alpha control suppresses the free wing's short-period response (with
    the inertial alpha measurement, the reading of the paper's model). For the reference
    aircraft the hinge-moment controller does *not* reduce the total n_z variance further: it
    is 1.08 x that of alpha control alone (docs/against-the-paper.md)."""
    var = {r["configuration"]: r["var_nz_psd"] for r in table if r["gust"] == "w"}
    assert var["free"] < var["fixed"]
    assert var["free+alpha"] < var["free"]
    assert var["free+alpha+nz"] / var["free+alpha"] == pytest.approx(1.08, abs=0.02)


def test_alpha_control_suppresses_the_short_period_peak(models):
    w = np.linspace(3.0, 15.0, 400)
    band = {c: np.trapezoid(models.psd(c, "w", "n_z", w), w) for c in ("free", "free+alpha")}
    assert band["free+alpha"] < 0.2 * band["free"]


def test_air_data_alpha_control_is_worse_in_gusts():
    """With the vane (air-data) alpha the controller pitches the fuselage into every gust: the
    n_z variance grows. Recorded so that a change of this finding is noticed."""
    from freewing.control import AlphaController

    air = gust_models(fw.Aircraft.reference(), alpha=AlphaController(measurement="air"))
    assert air.variance_lyapunov("free+alpha", "w", "n_z") > 2 * air.variance_psd(
        "free", "w", "n_z")
