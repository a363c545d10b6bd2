"""ICAO standard atmosphere.

Two implementations:

* :func:`isa` -- the full ICAO Standard Atmosphere 1993 (ICAO Doc 7488/3, identical to the
  U.S. Standard Atmosphere 1976 below 32 km) from the ``ambiance`` library
  (A. Dettmann, https://github.com/airinnova/ambiance), geometric altitude -5004..81020 m.
  Vectorised, for set-up and post-processing.
* :func:`isa_core` / :func:`isa_density_core` -- Numba ``@njit`` scalar kernels for the
  compiled simulation loop, which cannot call ``ambiance``.  They implement only the two
  lowest ICAO layers (troposphere with lapse rate -0.0065 K/m, isothermal layer
  216.65 K from 11 km geopotential) and are valid for geometric altitude
  ``ISA_CORE_MIN_ALTITUDE..ISA_CORE_MAX_ALTITUDE`` = -2000..20000 m (geopotential
  -2000.6..19937 m, inside those two layers).

All altitudes are *geometric* heights above mean sea level in m, as in ``ambiance``; the
kernels convert to geopotential height H = r h / (r + h), r = 6356766 m
(ICAO Doc 7488, eq. 8).  Formulas (ICAO Doc 7488 eqs. 9-12; U.S. Std. Atm. 1976 eqs. 23, 33a,b,
42, 50), with T0 = 288.15 K, p0 = 101325 Pa, R = 287.05287 J/(kg K), g0 = 9.80665 m/s^2,
beta = -0.0065 K/m, kappa = 1.4:

    H < 11000 m:  T = T0 + beta H,          p = p0 (T / T0)^(-g0 / (beta R))
    H >= 11000 m: T = T11 = 216.65 K,       p = p11 exp(-g0 (H - 11000) / (R T11))
    rho = p / (R T),  a = sqrt(kappa R T)

with p11 = 22632.0 Pa, the tabulated base pressure of the isothermal layer (ICAO Doc 7488
Table D; the same value ``ambiance`` uses), so the kernels agree with :func:`isa` to
< 3e-7 relative over their range.
"""

import math

import numpy as np
from ambiance import Atmosphere
from numba import njit

__all__ = [
    "ISA_CORE_MAX_ALTITUDE",
    "ISA_CORE_MIN_ALTITUDE",
    "ISA_MAX_ALTITUDE",
    "ISA_MIN_ALTITUDE",
    "isa",
    "isa_core",
    "isa_density_core",
]

# Valid geometric altitude range of `isa` (that of ambiance / ICAO 1993), m.
ISA_MIN_ALTITUDE = -5004.0
ISA_MAX_ALTITUDE = 81020.0
# Valid geometric altitude range of the compiled kernels, m.
ISA_CORE_MIN_ALTITUDE = -2000.0
ISA_CORE_MAX_ALTITUDE = 20000.0

# ICAO Doc 7488 Table A (primary constants) and Table D (layer bases).
_T0 = 288.15  # K, sea-level temperature
_P0 = 101325.0  # Pa, sea-level pressure
_R = 287.05287  # J/(kg K), specific gas constant of dry air
_G0 = 9.80665  # m/s^2, standard gravity
_KAPPA = 1.4  # ratio of specific heats
_R_EARTH = 6356766.0  # m, nominal Earth radius for geopotential height
_BETA = -0.0065  # K/m, troposphere lapse rate
_H11 = 11000.0  # m geopotential, base of the isothermal layer
_T11 = 216.65  # K, temperature of the isothermal layer
_P11 = 22632.0  # Pa, pressure at H = 11 km (Table D)


def isa(altitude_m):
    """ICAO standard atmosphere (ICAO Doc 7488, 1993) via ``ambiance``.

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude above mean sea level, m, within -5004..81020 m.

    Returns
    -------
    (density kg/m^3, temperature K, pressure Pa, speed_of_sound m/s)
        Floats for scalar input, arrays of the input's shape otherwise.

    Raises
    ------
    ValueError
        If any altitude is outside -5004..81020 m or not finite.
    """
    h = np.asarray(altitude_m, dtype=float)
    bad = ~((h >= ISA_MIN_ALTITUDE) & (h <= ISA_MAX_ALTITUDE))
    if bad.any():
        raise ValueError(
            f"altitude_m = {h[bad].flat[0]!r} m is outside the ISA range "
            f"{ISA_MIN_ALTITUDE:g}..{ISA_MAX_ALTITUDE:g} m (geometric)"
        )
    atm = Atmosphere(h.ravel())
    out = (atm.density, atm.temperature, atm.pressure, atm.speed_of_sound)
    if h.ndim == 0:
        return tuple(float(x[0]) for x in out)
    return tuple(x.reshape(h.shape) for x in out)


@njit(cache=True)
def isa_core(h):
    """Compiled ISA for one geometric altitude ``h`` (m), -2000..20000 m.

    Returns ``(density kg/m^3, temperature K, pressure Pa, speed_of_sound m/s)``; formulas in
    the module docstring (ICAO Doc 7488 / U.S. Std. Atm. 1976).  Raises ``ValueError`` outside
    the valid range (including NaN).
    """
    if not (ISA_CORE_MIN_ALTITUDE <= h <= ISA_CORE_MAX_ALTITUDE):
        raise ValueError("isa_core: altitude outside the valid range -2000..20000 m")
    H = _R_EARTH * h / (_R_EARTH + h)
    if H < _H11:
        T = _T0 + _BETA * H
        p = _P0 * (T / _T0) ** (-_G0 / (_BETA * _R))
    else:
        T = _T11
        p = _P11 * math.exp(-_G0 * (H - _H11) / (_R * T))
    return p / (_R * T), T, p, math.sqrt(_KAPPA * _R * T)


@njit(cache=True)
def isa_density_core(h):
    """Compiled ISA density (kg/m^3) at geometric altitude ``h`` (m), -2000..20000 m."""
    return isa_core(h)[0]
