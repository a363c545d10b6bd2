"""The flight condition that trim accepts: the ISA range of the compiled atmosphere is closed
(-2000..20000 m, freewing.environment.atmosphere.ISA_CORE_MIN/MAX_ALTITUDE)."""

from __future__ import annotations

import pytest

import freewing as fw
from freewing.analysis.trim import TrimError, trim
from freewing.environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE


@pytest.fixture(scope="module")
def model():
    return fw.FreeWing(fw.Aircraft.reference())


@pytest.mark.parametrize("altitude", [ISA_CORE_MIN_ALTITUDE, ISA_CORE_MAX_ALTITUDE])
def test_altitude_range_is_closed(model, altitude):
    """At the ends of the range the condition is accepted: trim succeeds or fails for another
    reason (at 20 km the wing stalls at 150 m/s), never for the altitude."""
    try:
        trim(model, airspeed=150.0, altitude=altitude)
    except TrimError as exc:
        assert "outside the ISA model range" not in str(exc)


@pytest.mark.parametrize("altitude", [ISA_CORE_MIN_ALTITUDE - 0.01, ISA_CORE_MAX_ALTITUDE + 0.01])
def test_altitude_outside_the_range_is_refused(model, altitude):
    with pytest.raises(TrimError, match="outside the ISA model range"):
        trim(model, airspeed=150.0, altitude=altitude)
