"""Calibration of the coefficients that no geometry fixes, to a given trim.

The paper (sec. IV.B) trims at 150 m/s, sea level, fuselage alpha = 0 and prints four numbers
(M0, delta_e0, T0, delta_w0), but gives its geometry only as Table 1, whose lengths are fractions
of the mean aerodynamic chord c-bar (h_x = c/8, w_x = -3c/8, x_m - x_ac = -c/8). Four knobs are
solved for (MINPACK hybrid Powell, scipy.optimize.root) so that the trim reproduces four target
values, each knob chiefly setting one of them:

- ``wing.mac`` (c-bar, with every Table 1 length scaled with it, :func:`with_chord`) -> M0:
  the hinge balance M0 = L_w d_ac - W_w d_cg scales with c-bar ("M0 matched by c-bar", the
  default: the paper's own model has no other pitching moment);
- or ``body.cm0`` -> M0 at a fixed c-bar (the reading "M0 matched by a body C_m0": the
  zero-alpha moment sets the tail load, hence the wing lift, hence M0);
- ``wing.zero_lift_angle_deg`` -> delta_w0 (the wing lift must carry the weight at delta_w0);
- ``tail.incidence_deg`` -> delta_e0;
- ``body.cd0`` -> T0 (thrust = drag).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from ..config import Aircraft
from ..model import FreeWing
from .trim import TrimResult, trim

#: Trim quantities (:class:`freewing.analysis.trim.TrimResult` attributes) the knobs match.
TRIM_KEYS = ("hinge_moment", "elevator", "thrust", "wing_deflection")
#: Knob sets: which coefficient matches M0 ("chord": c-bar; "cm0": a body C_m0 at fixed c-bar),
#: then delta_e0, T0 and delta_w0.
KNOBS = {
    "chord": ("wing.mac", "tail.incidence_deg", "body.cd0", "wing.zero_lift_angle_deg"),
    "cm0": ("body.cm0", "tail.incidence_deg", "body.cd0", "wing.zero_lift_angle_deg"),
}
_SCALE = {"wing.mac": 0.1, "body.cm0": 0.01, "tail.incidence_deg": 1.0, "body.cd0": 0.01,
          "wing.zero_lift_angle_deg": 1.0}  # fmt: skip


class CalibrationError(ValueError):
    """The knobs could not reproduce the target trim."""


def with_chord(aircraft: Aircraft, cbar: float) -> Aircraft:
    """``aircraft`` with mean aerodynamic chord ``cbar`` [m] and the three lengths Table 1 gives
    as fractions of it scaled in proportion: the x of the hinge-line intersection in fuselage
    axes (h_x), of the wing-half cg (w_x) and of the wing ac (x_m - x_ac) in wing axes. Area,
    span, the spanwise stations and the inertias are kept."""
    if not cbar > 0.0:
        raise CalibrationError(f"with_chord: cbar must be > 0, got {cbar!r}")
    k = cbar / aircraft.wing.mac
    h, cg, ac = aircraft.hinge.position, aircraft.wing_half.cg, aircraft.wing.ac
    return aircraft.replace(**{
        "wing.mac": float(cbar), "hinge.position": [h[0] * k, h[1], h[2]],
        "wing_half.cg": [cg[0] * k, cg[1], cg[2]], "wing.ac": [ac[0] * k, ac[1], ac[2]],
    })  # fmt: skip


def apply_knobs(aircraft: Aircraft, values: Mapping[str, float]) -> Aircraft:
    """``aircraft`` with the knob values set (``wing.mac`` through :func:`with_chord`)."""
    values = dict(values)
    if "wing.mac" in values:
        aircraft = with_chord(aircraft, values.pop("wing.mac"))
    return aircraft.replace(**{k: float(v) for k, v in values.items()}) if values else aircraft


def trim_values(aircraft: Aircraft, airspeed: float = 150.0, altitude: float = 0.0,
                alpha: float = 0.0) -> dict[str, float]:
    """{quantity: value} of :data:`TRIM_KEYS` of the free wing trimmed at fuselage ``alpha``."""
    r: TrimResult = trim(FreeWing(aircraft), airspeed=airspeed, altitude=altitude, alpha=alpha)
    return {k: float(getattr(r, k)) for k in TRIM_KEYS}


@dataclass(frozen=True)
class Calibration:
    """The calibrated aircraft, its knob values and its trim beside the target."""

    aircraft: Aircraft
    knobs: dict
    trim: dict
    target: dict

    def relative_errors(self) -> dict[str, float]:
        return {k: self.trim[k] / self.target[k] - 1.0 for k in self.target}


def calibrate(aircraft: Aircraft, target: Mapping[str, float], m0_by: str = "chord",
              airspeed: float = 150.0, altitude: float = 0.0, alpha: float = 0.0,
              digits: int = 6, rtol: float = 1e-4) -> Calibration:
    """Solve the knobs :data:`KNOBS`\\[m0_by] so that the trim of ``aircraft`` at (airspeed,
    altitude, fuselage alpha) matches ``target`` ({quantity of :data:`TRIM_KEYS`: value}); the
    solution is rounded to ``digits`` significant figures and must then meet every target within
    ``rtol`` (relative), else :class:`CalibrationError`. The starting point is the aircraft's
    own knob values."""
    if m0_by not in KNOBS:
        raise CalibrationError(f"calibrate: m0_by must be one of {sorted(KNOBS)}, got {m0_by!r}")
    missing = set(TRIM_KEYS) - set(target)
    if missing:
        raise CalibrationError(f"calibrate: target lacks {sorted(missing)}")
    knobs = KNOBS[m0_by]
    scale = np.array([_SCALE[k] for k in knobs])
    goal = np.array([target[k] for k in TRIM_KEYS], float)

    def get(path):
        section, key = path.split(".")
        return float(getattr(getattr(aircraft, section), key))

    def residual(z):
        ac = apply_knobs(aircraft, dict(zip(knobs, (z * scale).tolist(), strict=True)))
        got = trim_values(ac, airspeed, altitude, alpha)
        return np.array([got[k] for k in TRIM_KEYS]) / goal - 1.0

    z0 = np.array([get(k) for k in knobs]) / scale
    sol = root(residual, z0, method="hybr")
    values = {k: float(f"{v:.{digits}g}") for k, v in zip(knobs, sol.x * scale, strict=True)}
    calibrated = apply_knobs(aircraft, values)
    got = trim_values(calibrated, airspeed, altitude, alpha)
    result = Calibration(calibrated, values, got, {k: float(target[k]) for k in TRIM_KEYS})
    bad = {k: e for k, e in result.relative_errors().items() if not abs(e) <= rtol}
    if bad:
        text = ", ".join(f"{k} off by {e:+.2%}" for k, e in bad.items())
        raise CalibrationError(f"calibrate ({m0_by}): cannot match the target trim: {text}")
    return result
