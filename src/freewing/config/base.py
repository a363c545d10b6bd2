"""Shared validated types of the configuration: finite reals, 3-vectors, inertia tensors, and
the frozen, strict base model of every section."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, Strict

SYMMETRY_RTOL = 1e-9
"""Allowed max |I - I^T|, relative to max |I|."""
TRIANGLE_RTOL = 1e-6
"""Allowed excess of the largest principal moment over the sum of the others, relative to trace."""


# --- reusable checks ------------------------------------------------------------------------


def _vec3(v: tuple[float, ...]) -> tuple[float, ...]:
    if len(v) != 3:
        raise ValueError(f"must have 3 components, has {len(v)}")
    return v


def _mat3(m: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
    if len(m) != 3 or any(len(row) != 3 for row in m):
        raise ValueError("must be a 3x3 array")
    return m


def _inertia_tensor(m: tuple[tuple[float, ...], ...]) -> tuple[tuple[float, ...], ...]:
    """Symmetric, positive definite, principal moments obeying the triangle inequality."""
    a = np.array(m, dtype=np.float64)
    if np.abs(a - a.T).max() > SYMMETRY_RTOL * np.abs(a).max():
        raise ValueError(f"inertia tensor must be symmetric (relative tolerance {SYMMETRY_RTOL:g})")
    p = np.linalg.eigvalsh(a)  # ascending
    moments = ", ".join(f"{x:.6g}" for x in p)
    if p[0] <= 0.0:
        raise ValueError(f"inertia tensor must be positive definite (principal moments {moments})")
    if p[2] > p[0] + p[1] + TRIANGLE_RTOL * p.sum():
        raise ValueError(
            "principal moments must satisfy the triangle inequality, each <= sum of the other two"
            f" (principal moments {moments})"
        )
    return m


def _in_symmetry_plane(v: tuple[float, ...]) -> tuple[float, ...]:
    if v[1] != 0.0:
        raise ValueError("y must be 0 (the aircraft is symmetric about the x_f-z_f plane)")
    return v


def _readonly(m: tuple[tuple[float, ...], ...]) -> np.ndarray:
    a = np.array(m, dtype=np.float64)
    a.flags.writeable = False
    return a


MAX_MAGNITUDE = 1e30
"""Largest |value| of any number of an aircraft file (SI units): far beyond every quantity of an
aircraft (the plausibility checks warn long before), while the model's products of a few such
numbers stay finite (a 1e308 there would overflow them into NaN)."""
MAX_MASS = 1e6
"""Largest mass of a body, kg (a thousand tonnes: beyond any aircraft)."""

Real = Annotated[float, Strict(), Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
"""A float (ints accepted; no strings, no bools), |x| <= MAX_MAGNITUDE. Finite by
`ConfigModel`'s allow_inf_nan=False."""
Vec3 = Annotated[tuple[Real, ...], AfterValidator(_vec3)]
InertiaTensor = Annotated[
    tuple[tuple[Real, ...], ...], AfterValidator(_mat3), AfterValidator(_inertia_tensor)
]
Mass = Annotated[Real, Field(gt=0.0, le=MAX_MASS)]
HingeAngleDeg = Annotated[Real, Field(gt=-90.0, lt=90.0)]


def read_config_text(path) -> str:
    """The text of an aircraft/configuration file: a regular file (no FIFO or device) of at most
    :data:`freewing.validation.MAX_CONFIG_BYTES` bytes, UTF-8 with or without a BOM;
    ConfigError naming the path otherwise (:func:`freewing.validation.read_text_file`)."""
    from freewing.validation import read_text_file

    return read_text_file(path, "aircraft file")


class ConfigModel(BaseModel):
    """Base of all configuration sections: immutable, no unknown keys, finite numbers only."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


