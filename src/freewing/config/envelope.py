"""Flight envelope of the aircraft: the limits a mission (a whole parabola, from level flight
and back) must respect, and which shape or end its phases (:mod:`freewing.scenarios.mission`).

The attitude and actuator limits live in ``[limits]`` (:class:`freewing.config.aero_sections.
Limits`); this section adds the structural load factor, the speed limits and the altitude
floor. A limit left out (``None``) is not checked. SI units.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from .base import ConfigModel, Real


class Envelope(ConfigModel):
    """max_load_factor: limit load factor n_max [g] (default 3.8, the normal-category limit of
    CS-23.337 / FAR 23.337 for a light aircraft); max_airspeed: true airspeed limit [m/s];
    max_mach: Mach-number limit [-]; max_dynamic_pressure: q-bar limit [Pa]; min_altitude:
    altitude floor [m] (geometric, ISA) below which no manoeuvre may go."""

    max_load_factor: Annotated[Real, Field(gt=1.0)] = 3.8
    max_airspeed: Annotated[Real, Field(gt=0.0)] | None = None
    max_mach: Annotated[Real, Field(gt=0.0, lt=1.0)] | None = None
    max_dynamic_pressure: Annotated[Real, Field(gt=0.0)] | None = None
    min_altitude: Annotated[Real, Field(ge=-2000.0, le=20000.0)] = 0.0
