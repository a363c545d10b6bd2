"""The wing's effect on the payload's acceleration in the reduced-g arc: the rigid-fuselage
transfer to a payload point against a linearization measured at that point, the least-variance
position against a grid search, and the added hinge damping's effect on the wing-mode band."""

from __future__ import annotations

import math

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.linearize import linearize, longitudinal
from freewing.analysis.payload_spectrum import CONFIGURATIONS, GRID, arc_models
from freewing.analysis.spectra import GustModels, closed_loop
from freewing.analysis.trim import trim
from freewing.model import FreeWing

REF = fw.Aircraft.reference()


@pytest.fixture(scope="module")
def arc():
    return arc_models(REF, 0.0, math.pi / 3)


@pytest.mark.parametrize("x", [-1.7, 1.5])
def test_payload_transfer_equals_a_linearization_at_the_payload(arc, x):
    """H_nz(x) = H_nz(0) + x j omega H_q / g0 against the model linearized with its
    specific force measured at (x, 0, 0) (the compiled model's own payload output)."""
    free = FreeWing(REF, payload=(x, 0.0, 0.0))
    tr = trim(free, airspeed=150.0, alpha=0.0, gamma=math.pi / 3, load_factor=0.0)
    sys = closed_loop(longitudinal(linearize(free, tr)), [],
                      ["u_gust", "w_gust", "u_gust_tail", "w_gust_tail"], ["n_z"])
    direct = GustModels({"p": sys}, arc.models.delay, arc.models.turbulence)
    w = np.array([0.7, 3.0, 9.0, 35.0, 120.0])
    for gust in ("u", "w"):
        want = direct.transfer("p", gust, "n_z", w)
        got = arc.transfer("free-undamped", gust, x, w)
        assert np.allclose(got, want, rtol=1e-6, atol=1e-9 * np.abs(want).max())


@pytest.mark.parametrize("configuration", CONFIGURATIONS)
def test_best_position_is_the_least_variance_on_a_grid(arc, configuration):
    x = np.linspace(-8.0, 8.0, 3201)
    for band in ("all", "wing"):
        var = arc.variance(configuration, x, band)
        best = arc.best_position(configuration, band)
        assert best == pytest.approx(x[np.argmin(var)], abs=0.01)
        assert arc.variance(configuration, best, band) <= var.min() + 1e-15


def test_variance_moments_equal_the_integrated_psd(arc):
    w = GRID
    for c in CONFIGURATIONS:
        assert arc.variance(c, 0.8) == pytest.approx(np.trapezoid(arc.psd(c, 0.8, w), w),
                                                     rel=1e-9)


def test_hinge_damping_removes_most_of_the_wing_mode_from_the_payload(arc):
    """The paper's x20 mechanical damping takes the wing mode from zeta ~0.01 to ~0.4, so the
    payload's n_z variance in the wing-mode band falls by far more than 5x; the locked wing has
    no wing mode and the free wing's mode is near the band's centre."""
    lo, hi = arc.band("wing")
    assert lo < arc.wing_frequency["free-undamped"] < hi
    assert arc.variance("free-undamped", 0.0, "wing") > 5.0 * arc.variance("free", 0.0, "wing")
    assert arc.variance("free-undamped", 0.0, "wing") > 5.0 * arc.variance("locked", 0.0, "wing")
