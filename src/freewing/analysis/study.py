"""The paper's flight-characteristics study in a few calls: trim the free wing, lock the wing
at its trim deflection for the fixed-wing comparison, linearize both, find their modes and step
responses (paper sec. IV.A)."""

from __future__ import annotations

from ..model import FreeWing
from .linearize import linearize
from .modes import Mode, modes
from .step import StepResponse, step_response
from .trim import TrimResult, trim


def free_and_fixed(aircraft, airspeed: float = 150.0, altitude: float = 0.0, **model_kw):
    """((free model, free trim), (fixed model, fixed trim)): the fixed wing is the same
    aircraft with the wing locked at the free wing's trim deflection, trimmed at the same
    airspeed and altitude (so at the same alpha)."""
    free = FreeWing(aircraft, **model_kw)
    t_free: TrimResult = trim(free, airspeed=airspeed, altitude=altitude)
    fixed = free.fixed_wing(t_free.wing_deflection)
    t_fixed = trim(fixed, airspeed=airspeed, altitude=altitude)
    return (free, t_free), (fixed, t_fixed)


def free_and_fixed_modes(aircraft, airspeed: float = 150.0, altitude: float = 0.0
                         ) -> dict[str, list[Mode]]:
    """{"free": modes, "fixed": modes} of the full linearizations."""
    out = {}
    for key, (model, tr) in zip(("free", "fixed"), free_and_fixed(aircraft, airspeed, altitude),
                                strict=True):  # fmt: skip
        out[key] = modes(linearize(model, tr), airspeed=airspeed)
    return out


def step_responses(aircraft, input: str, amplitude: float | None = None, t_final: float = 30.0,
                   airspeed: float = 150.0, altitude: float = 0.0) -> dict[str, StepResponse]:
    """{"free": ..., "fixed": ...} step responses from the trims at ``airspeed`` (m/s) and
    ``altitude`` (m); a hinge-moment step acts on the free wing only (a locked wing does not
    respond to it)."""
    (free, tf), (fixed, tx) = free_and_fixed(aircraft, airspeed, altitude)
    out = {"free": step_response(free, tf, input, amplitude, t_final)}
    if input != "hinge_moment":
        out["fixed"] = step_response(fixed, tx, input, amplitude, t_final)
    return out
