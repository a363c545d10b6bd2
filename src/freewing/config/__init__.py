"""Validated, typed aircraft description (SI units; degrees in files, radians in properties)."""

from freewing.config.aircraft import (
    Aircraft,
    ConfigModel,
    Fuselage,
    Hinge,
    InertiaTensor,
    Real,
    Vec3,
    WingHalf,
)

__all__ = [
    "Aircraft",
    "ConfigModel",
    "Fuselage",
    "Hinge",
    "InertiaTensor",
    "Real",
    "Vec3",
    "WingHalf",
]
