"""Leaves of ``results.json``: every number as ``{"value": v, "unit": u}`` (:func:`q`), with the
unit of a quantity found from its key (:func:`unit_of`). Units: SI, angles in rad, specific
accelerations n_x, n_z in g (g0 = 9.80665 m/s^2), variances in g^2, "-" for dimensionless
numbers.
"""

from __future__ import annotations

import math

import numpy as np

#: Units of the trim, mode, step and trajectory quantities by key.
UNITS = {
    "airspeed": "m/s", "altitude": "m", "alpha": "rad", "hinge_moment": "N m",
    "elevator": "rad", "thrust": "N", "wing_deflection": "rad", "gamma": "rad",
    "residual": "m/s^2 or rad/s^2 (max |d omega/dt|)",
    "eigenvalue_real": "1/s", "eigenvalue_imag": "rad/s", "damping": "-",
    "natural_frequency": "rad/s", "period": "s", "time_to_half": "s",
    "approximation_real": "1/s", "approximation_imag": "rad/s",
    "theta": "rad", "q": "rad/s", "n_z": "g", "n_x": "g", "theta_w": "rad", "s": "rad/s",
    "g_level": "g", "theta0": "rad", "hinge_damping": "N m s/rad", "min_airspeed": "m/s",
    "load_factor": "-",
    "t_final": "s", "delay": "s", "damping_factor": "-", "length": "m", "sigma": "m/s",
}  # fmt: skip
_SUFFIX_UNITS = (("_s", "s"), ("_g", "g"), ("_m", "m"), ("_rad", "rad"))


def q(value, unit: str) -> dict:
    """A leaf: JSON-safe value (non-finite floats become None) and its unit."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        value = None
    return {"value": value, "unit": unit}


def unit_of(key: str) -> str:
    """The unit of a quantity named ``key`` (:data:`UNITS`, else by its suffix)."""
    if key in UNITS:
        return UNITS[key]
    for suffix, unit in _SUFFIX_UNITS:
        if key.endswith(suffix):
            return unit
    raise KeyError(f"no unit known for {key!r}")


def quantities(d: dict) -> dict:
    """Numbers of a flat dict as leaves with :func:`unit_of`; strings and lists kept."""
    return {k: v if isinstance(v, str | list | tuple) else q(v, unit_of(k)) for k, v in d.items()}

