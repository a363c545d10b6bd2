"""Thrust holding n_x in the gust analysis (issue 28 item 5): the loop's margins, n_x held at
low frequency, the band a flight sees, the paper's frozen reading kept."""

from __future__ import annotations

import control
import numpy as np
import pytest

import freewing as fw
from freewing.analysis.spectra import (
    FLIGHT_BAND,
    band_variance_table,
    gust_models,
    variance_table,
)
from freewing.control.thrust import ThrustNxController
from freewing.errors import ConfigError


@pytest.fixture(scope="module")
def models():
    ac = fw.Aircraft.reference()
    return gust_models(ac, thrust="frozen"), gust_models(ac, thrust="held")


def test_loop_margins_from_the_ideal_plant():
    c = ThrustNxController(mass=250.0)
    # n_x = thrust / (m g0) (the thrust's direct effect): loop gain (kp s + ki)/(s (tau s + 1))
    loop = c.state_space() * (1.0 / (250.0 * 9.80665))
    gm, pm, _, wc = control.margin(-loop)  # negative feedback: thrust opposes the n_x error
    assert 0.8 < wc < 1.5 and pm > 100.0


def test_thrust_held_removes_the_low_frequency_n_x(models):
    frozen, held = models
    w = np.array([1e-2, 3e-2])
    for conf in ("free+alpha", "free+alpha+nz"):
        a = np.abs(frozen.transfer(conf, "u", "n_x", w))
        b = np.abs(held.transfer(conf, "u", "n_x", w))
        assert np.all(b < 0.2 * a), (conf, a, b)
    # n_z, the paper's comparison, moves by less than 1 % for the free wing
    for r0, r1 in zip(variance_table(frozen), variance_table(held), strict=True):
        if r0["configuration"].startswith("free+"):
            assert r1["var_nz_psd"] == pytest.approx(r0["var_nz_psd"], rel=0.01)


def test_band_variance_is_the_part_a_flight_sees(models):
    frozen, held = models
    whole = {(r["configuration"], r["gust"]): r for r in variance_table(frozen)}
    for r in band_variance_table(frozen):
        w = whole[r["configuration"], r["gust"]]
        if r["configuration"] == "free":  # unstable: flagged
            assert np.isnan(r["var_nx_band"])
            continue
        assert r["omega_min_rad_s"] == FLIGHT_BAND
        assert 0.0 < r["var_nx_band"] <= w["var_nx_psd"]
        assert 0.0 < r["var_nz_band"] <= w["var_nz_psd"]
    band = {(r["configuration"], r["gust"]): r for r in band_variance_table(held)}
    # the speed mode's n_x (0.06 g frozen) is below the band: a flight sees a few mg
    assert np.sqrt(whole["free+alpha", "w"]["var_nx_psd"]) > 0.05
    assert np.sqrt(band["free+alpha", "w"]["var_nx_band"]) < 0.006


def test_unknown_thrust_reading_is_named():
    with pytest.raises(ConfigError, match="thrust = 'idle' is unknown"):
        gust_models(fw.Aircraft.reference(), thrust="idle")
