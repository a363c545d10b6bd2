"""ICAO standard atmosphere: ambiance wrapper and the compiled two-layer kernels."""

import numpy as np
import pytest
from ambiance import Atmosphere

from freewing.environment.atmosphere import (
    ISA_CORE_MAX_ALTITUDE,
    ISA_CORE_MIN_ALTITUDE,
    isa,
    isa_core,
    isa_density_core,
)


def test_core_matches_ambiance_over_valid_range():
    # dense grid plus both sides of the tropopause (11 km geopotential = 11019.1 m geometric)
    h_tp = Atmosphere.geop2geom_height(11000.0)[0]
    h = np.concatenate([np.linspace(ISA_CORE_MIN_ALTITUDE, ISA_CORE_MAX_ALTITUDE, 4401),
                        h_tp + np.array([-1e-6, 0.0, 1e-6])])
    ref = Atmosphere(h)
    core = np.array([isa_core(x) for x in h]).T
    for got, want in zip(core, (ref.density, ref.temperature, ref.pressure,
                                ref.speed_of_sound), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-6, atol=0)
    np.testing.assert_array_equal([isa_density_core(x) for x in h], core[0])


def test_isa_values_and_shapes():
    rho, T, p, a = isa(0.0)
    assert all(isinstance(x, float) for x in (rho, T, p, a))
    assert rho == pytest.approx(1.225, rel=1e-7)
    assert (T, p) == (288.15, 101325.0)
    assert a == pytest.approx(340.294, rel=1e-6)
    h = np.array([[0.0, 1000.0], [5000.0, 30000.0]])
    out = isa(h)
    assert all(x.shape == h.shape for x in out)
    np.testing.assert_allclose(out[0].ravel(), Atmosphere(h.ravel()).density, rtol=1e-15)


@pytest.mark.parametrize("h", [-6000.0, 90000.0, np.nan, [0.0, 1e5]])
def test_isa_out_of_range(h):
    with pytest.raises(ValueError, match=r"altitude_m = .* outside the ISA range -5004\.\.81020"):
        isa(h)


@pytest.mark.parametrize("h", [-2000.1, 20000.1, np.nan])
def test_core_out_of_range(h):
    with pytest.raises(ValueError, match="-2000..20000"):
        isa_core(h)
