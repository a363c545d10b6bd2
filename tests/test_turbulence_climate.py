"""Turbulence by altitude (issue 28): MIL-F-8785C's low- and medium/high-altitude models, the
probability-of-exceedance curves and the issue's anchors, a field along a path."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freewing.environment import turbulence_climate as tc
from freewing.environment.turbulence import Dryden
from freewing.errors import ConfigError

FT = 0.3048


def test_curves_at_their_tabulated_points_are_the_table():
    for j, h in enumerate(tc.POE_ALTITUDES_FT):
        for i, p in enumerate(tc.POE_PROBABILITIES):
            want = tc.POE_SIGMA_FT_S[i][j] * FT
            if want > 0.0:  # a zero curve is the calm air of that level
                assert tc.medium_high_sigma(h * FT, p) == pytest.approx(want, rel=1e-12)


def test_issue_anchors_read_from_the_curves():
    # P(sigma > 1 m/s) = 0.15 at 1000 ft, 0.11 at 3000 ft, 0.036 at 10000 ft
    for h_ft, p in ((1000.0, 0.15), (3000.0, 0.11), (10000.0, 0.036)):
        assert tc.medium_high_sigma(h_ft * FT, p) == pytest.approx(1.0, abs=0.03)
    for h_ft in (7500.0, 10000.0, 20000.0, 34000.0):
        assert tc.turbulence_probability(h_ft * FT) <= 0.2
    for h_ft in (15000.0, 25000.0, 60000.0):
        assert tc.turbulence_probability(h_ft * FT) <= 0.1
    assert tc.turbulence_probability(3000.0 * FT) > 0.2


def test_low_altitude_formulas():
    # sigma_w = 0.1 W20: 0.77 / 1.54 / 2.31 m/s for light, moderate, severe
    for (kt, p), want in zip(tc.W20_LEVELS_KT.values(), (0.772, 1.543, 2.315), strict=True):
        assert tc.w20_at_probability(p) == pytest.approx(kt * 1852 / 3600)
        assert tc.turbulence_field(300.0 * FT, p).sigma_w == pytest.approx(want, abs=1e-3)
    # at 1000 ft (0.177 + 0.000823 h = 1): isotropic, L = h
    f = tc.low_altitude_field(1000.0 * FT, 10.0)
    assert f.sigma_u == pytest.approx(1.0) and f.sigma_w == pytest.approx(1.0)
    assert f.L_u == pytest.approx(1000.0 * FT) and f.L_w == pytest.approx(1000.0 * FT)
    # at 100 ft: L_w = h; L_u = h / 0.2593^1.2 = 5.05 h; sigma_u / sigma_w = 0.2593^-0.4 = 1.717
    f = tc.low_altitude_field(100.0 * FT, 10.0)
    assert f.L_w == pytest.approx(100.0 * FT)
    assert f.L_u / f.L_w == pytest.approx(0.2593**-1.2, rel=1e-4)
    assert f.sigma_u / f.sigma_w == pytest.approx(0.2593**-0.4, rel=1e-4)


def test_medium_high_and_the_interpolation_between():
    p = 1e-3
    high = tc.turbulence_field(2000.0 * FT, p)
    assert high.L_u == high.L_v == high.L_w == pytest.approx(1750.0 * FT)
    assert high.sigma_u == high.sigma_w == pytest.approx(tc.medium_high_sigma(2000 * FT, p))
    low = tc.turbulence_field(1000.0 * FT, p)
    mid = tc.turbulence_field(1500.0 * FT, p)
    for a, b, m in zip(low, high, mid, strict=True):
        assert m == pytest.approx(0.5 * (a + b))
    assert mid.L_w == pytest.approx(1375.0 * FT)


def test_named_errors():
    with pytest.raises(ConfigError, match="altitude = 30000"):
        tc.turbulence_field(30000.0, 0.01)
    with pytest.raises(ConfigError, match="altitude = 1"):
        tc.turbulence_field(1.0, 0.01)
    for p in (0.0, 1.0, -0.1, 1.5):
        with pytest.raises(ConfigError, match=f"probability = {p!r}"):
            tc.turbulence_field(3000.0, p)
    with pytest.raises(ConfigError, match="sigma = -1"):
        tc.exceedance_probability(-1.0, 3000.0)


@settings(max_examples=40, deadline=None)
@given(h=st.floats(10.0 * FT, 60000.0 * FT), logp=st.floats(-5.5, -0.7))
def test_level_of_a_sigma_inverts_sigma_of_a_level(h, logp):
    p = 10.0**logp
    s = tc.sigma_w(h, p)
    if s > 0.0:
        assert tc.exceedance_probability(s, h) == pytest.approx(p, rel=1e-6)
        assert tc.sigma_w(h, 0.5 * p) >= s  # rarer levels are stronger


def test_field_along_a_level_path_is_the_stationary_field():
    h, p, V, dt = 3000.0, 0.02, 120.0, 0.01
    f = tc.turbulence_field(h, p)
    rec = tc.field_along(np.full(2001, h), p, V, dt, seed=5)
    unit = Dryden(length_scale=f.L_w, sigma=1.0, airspeed=V).sample(20.0, dt, 5)
    assert np.allclose(rec, f.sigma_w * unit, rtol=1e-10, atol=1e-10)


def test_field_along_a_climb_follows_the_altitude():
    p, V, dt = 0.05, 100.0, 0.01
    h = np.linspace(150.0, 2500.0, 200_001)  # low altitude to medium, 2000 s
    rec = tc.field_along(h, p, V, dt, seed=1)
    n = len(h) // 4
    for part in (slice(0, n), slice(-n, None)):
        fields = np.array([tc.turbulence_field(x, p) for x in h[part][::1000]])
        want = np.sqrt(np.mean(fields[:, :3] ** 2, axis=0))  # rms of the sigmas flown
        got = np.sqrt(np.mean(rec[part] ** 2, axis=0))
        assert got[2] == pytest.approx(want[2], rel=0.15)
        assert got[0] == pytest.approx(want[0], rel=0.25)
    assert np.isfinite(rec).all()
