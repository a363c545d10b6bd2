"""Aerodynamic coefficients estimated from raw geometry (textbook methods).

Sources:
- [DATCOM] USAF Stability and Control DATCOM, sec. 4.1.3.2 (Helmbold-Diederich lift slope of a
  straight-tapered wing), as quoted in Mulder et al., *Flight Dynamics*, lecture notes AE3202,
  TU Delft (the paper's ref. 10), and in Raymer, *Aircraft Design*, Eq. 12.6.
- [Etkin] Etkin & Reid, *Dynamics of Flight: Stability and Control*, 3rd ed., 1996, sec. 2.3
  (downwash far behind an elliptically loaded wing, epsilon = 2 C_L / (pi A)).
- [Munk] M. Munk, "The aerodynamic forces on airship hulls", NACA Rep. 184, 1924; apparent-mass
  coefficients of a prolate spheroid from H. Lamb, *Hydrodynamics*, 6th ed., 1932, sec. 373.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ConfigError


def lift_slope_datcom(
    aspect_ratio: float, sweep_half_chord: float, mach: float = 0.0,
    section_lift_slope: float = 2.0 * math.pi,
) -> float:
    """Lift-curve slope of a wing [1/rad] [DATCOM]:

    C_L_alpha = 2 pi A / (2 + sqrt(4 + (A beta / kappa)^2 (1 + tan^2 Lambda_c/2 / beta^2)))

    with beta = sqrt(1 - M^2) and kappa = c_l_alpha / (2 pi).
    """  # noqa: D301
    beta = math.sqrt(1.0 - mach**2)
    kappa = section_lift_slope / (2.0 * math.pi)
    root = math.sqrt(
        4.0 + (aspect_ratio * beta / kappa) ** 2 * (1.0 + math.tan(sweep_half_chord) ** 2 / beta**2)
    )
    return 2.0 * math.pi * aspect_ratio / (2.0 + root)


def downwash_gradient(wing_lift_slope: float, aspect_ratio: float) -> float:
    """d epsilon / d alpha_w = 2 C_L_alpha / (pi A) [Etkin, sec. 2.3] (far-field value of an
    elliptically loaded wing; a conservative, i.e. high, estimate at the tail)."""
    return 2.0 * wing_lift_slope / (math.pi * aspect_ratio)


def induced_drag_factor(aspect_ratio: float, oswald_factor: float) -> float:
    """k of the parabolic polar C_D = C_D0 + k C_L^2, k = 1 / (pi A e) [Mulder, ch. 4]."""
    return 1.0 / (math.pi * aspect_ratio * oswald_factor)


def prolate_spheroid_k2_minus_k1(fineness: float) -> float:
    """Munk's apparent-mass factor (k2 - k1) of a prolate spheroid of length/diameter
    ``fineness`` [Munk; Lamb sec. 373]: with eccentricity e = sqrt(1 - 1/f^2),
    alpha0 = 2 (1 - e^2)/e^3 (atanh(e) - e), beta0 = 1/e^2 - (1 - e^2)/e^3 atanh(e),
    k1 = alpha0/(2 - alpha0), k2 = beta0/(2 - beta0)."""
    if fineness <= 1.0:
        raise ValueError(f"fineness ratio must be > 1, got {fineness}")
    e = math.sqrt(1.0 - 1.0 / fineness**2)
    ath = math.atanh(e)
    alpha0 = 2.0 * (1.0 - e * e) / e**3 * (ath - e)
    beta0 = 1.0 / e**2 - (1.0 - e * e) / e**3 * ath
    return beta0 / (2.0 - beta0) - alpha0 / (2.0 - alpha0)


def body_cm_alpha_munk(length: float, diameter: float, wing_area: float, mac: float) -> float:
    """Destabilising pitching-moment slope of a slender body [1/rad] (Munk moment),
    C_m_alpha = 2 (k2 - k1) Vol / (S cbar) with Vol = pi/6 l d^2 (prolate spheroid) [Munk]."""
    volume = math.pi / 6.0 * length * diameter**2
    return 2.0 * prolate_spheroid_k2_minus_k1(length / diameter) * volume / (wing_area * mac)


@dataclass(frozen=True)
class AeroCoefficients:
    """Resolved coefficients of the aerodynamic model (estimates unless overridden).

    All slopes per rad. wing_lift_slope, tail_lift_slope, fin_lift_slope, downwash_gradient,
    induced_drag_factor, body_cm_alpha; ``estimated`` names those that came from geometry.
    """

    wing_lift_slope: float
    tail_lift_slope: float
    fin_lift_slope: float
    downwash_gradient: float
    induced_drag_factor: float
    body_cm_alpha: float
    estimated: tuple[str, ...]


def resolve(aircraft) -> AeroCoefficients:
    """Coefficients of an aircraft: the file's value where given, else the estimate."""
    wing, tail, fin, body = aircraft.wing, aircraft.tail, aircraft.fin, aircraft.body
    estimated = []

    def pick(name, given, estimate):
        if given is not None:
            return float(given)
        estimated.append(name)
        try:
            value = float(estimate())
        except (ArithmeticError, ValueError) as exc:  # e.g. a dimension of 1e-300 m
            raise ConfigError(f"{aircraft.name}: the estimate of {name} from the aircraft's "
                              f"geometry failed ({exc}); a dimension or coefficient it uses is "
                              "outside the physical range, or give the coefficient "
                              "explicitly") from None  # fmt: skip
        if not math.isfinite(value):
            raise ConfigError(f"{aircraft.name}: the estimate of {name} from the aircraft's "
                              f"geometry is {value}; a dimension or coefficient it uses is "
                              "outside the physical range")  # fmt: skip
        return value

    a_w = pick(
        "wing_lift_slope", wing.lift_slope,
        lambda: lift_slope_datcom(wing.aspect_ratio, aircraft.hinge.sweep, wing.design_mach,
                                  wing.section_lift_slope),
    )  # fmt: skip
    a_h = pick(
        "tail_lift_slope", tail.lift_slope,
        lambda: lift_slope_datcom(tail.span**2 / tail.area, math.radians(tail.sweep_deg),
                                  wing.design_mach),
    )  # fmt: skip
    a_v = pick(
        "fin_lift_slope", fin.lift_slope,
        # a fin on a fuselage: effective aspect ratio ~ 1.55 x geometric (end-plate effect of
        # the body; DATCOM sec. 5.3.1.1 for a body-mounted fin without horizontal tail effect)
        lambda: lift_slope_datcom(1.55 * fin.span**2 / fin.area, 0.0, wing.design_mach),
    )
    deps = pick(
        "downwash_gradient", tail.downwash_gradient,
        lambda: downwash_gradient(a_w, wing.aspect_ratio),
    )
    cma = pick(
        "body_cm_alpha", body.cm_alpha,
        lambda: body_cm_alpha_munk(body.length, body.diameter, wing.area, wing.mac),
    )
    k = induced_drag_factor(wing.aspect_ratio, wing.oswald_factor)
    return AeroCoefficients(a_w, a_h, a_v, deps, k, cma, tuple(estimated))
