"""gust_models builds the paper's nominal case by default (sec. IV.A and IV.C: 150 m/s at sea
level, Dryden field with L = 300 m and sigma = 1 m/s) with the wing-to-tail delay l / V."""

from __future__ import annotations

import pytest

import freewing as fw
from freewing.aerodynamics.parameters import AERO_INDEX, aero_parameters_of
from freewing.analysis.spectra import gust_models


def test_default_condition_is_the_papers():
    ac = fw.Aircraft.reference()
    models = gust_models(ac)
    turb = models.turbulence
    assert turb.airspeed == 150.0
    assert set(turb.length_scales.values()) == {300.0} and set(turb.sigmas.values()) == {1.0}
    arm = aero_parameters_of(ac)[0][AERO_INDEX["downwash_arm"]]
    assert models.delay == pytest.approx(arm / 150.0, rel=1e-15)
