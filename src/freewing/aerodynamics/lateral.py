"""Lateral-directional aerodynamic coefficients estimated from geometry (textbook methods).

What the compiled model (:mod:`freewing.core.aero`) *resolves* from the local air velocities of
its lifting points, and what it takes from the *estimates* below:

- resolved: the wing's dihedral effect of the hinge dihedral Gamma (the sideslip velocity has a
  component normal to each tilted half), roll damping C_l_p and the wing's C_l_r, C_n_p, C_n_r
  (each half's lift and drag from its own velocity, p and r included), and every fin derivative
  from the fin's local sideslip: C_Y_beta, C_n_beta, C_l_beta of a high fin (the fin ac above
  the cg), C_Y_r, C_n_r, C_l_r, C_Y_p, C_n_p, C_l_p (the r x r_fin and p x r_fin terms);
- estimated: the fin's sidewash factor (1 + d sigma/d beta), which multiplies the fin's local
  sideslip, so it scales all its derivatives as in Roskam's fin-derivative formulas
  [Roskam-I, sec. 10.2]; the sweep part of the dihedral effect (the model's halves see the same
  speed in sideslip, so sweep gives no rolling moment unless added); the wing-body vertical
  position part; the body side force and Munk yawing moment; aileron and rudder effectiveness.

Sources:
- [DATCOM] USAF Stability and Control DATCOM: sec. 5.4.1.1 (fin sidewash and dynamic pressure,
  eta_v (1 + d sigma/d beta) = 0.724 + 3.06 (S_v/S)/(1 + cos Lambda) + 0.4 z_w/d + 0.009 A);
  sec. 5.2.1.1 (body side force, C_Y_beta = -2 K_i S_0/S, S_0 the cross-section at
  x_0 = 0.378 l + 0.527 x_1, x_1 where dS/dx is most negative); sec. 5.6.2.1 (wing-body
  vertical position, Delta C_l_beta = 1.2 sqrt(A) (z_w/b)(2 d/b) per rad). All as quoted in
  Roskam, *Airplane Design* Part VI, ch. 10, and Nelson, *Flight Stability and Automatic
  Control*, 2nd ed., ch. 2 and 3.
- [Roskam-I] J. Roskam, *Airplane Flight Dynamics and Automatic Flight Controls*, Part I,
  ch. 4 and 10.
- [Glauert] thin-airfoil theory of a plain flap, e.g. Anderson, *Fundamentals of
  Aerodynamics*, ch. 4 (flapped airfoil): with cos theta_h = 2 E - 1 (E = flap chord ratio),
  d alpha_0 / d delta = -(1 - (theta_h - sin theta_h)/pi) and
  d C_m,c/4 / d delta = -(1/2) sin theta_h (1 - cos theta_h).
- [Munk] M. Munk, NACA Rep. 184, 1924 (the slender-body moment; in yaw it is the pitch moment
  of :func:`freewing.aerodynamics.estimation.body_cm_alpha_munk` referred to the span and
  destabilising: C_n_beta = -2 (k2 - k1) Vol / (S b)).
- [Strip] strip theory with the sweep independence principle: a half swept by Lambda in
  sideslip beta sees the normal velocity V cos(Lambda -+ beta), its lift at a given section
  C_l scales with cos^2, so Delta C_l_beta = -2 C_L tan(Lambda) (y_ac / b) for halves lumped
  at their ac y_ac (the C_L sin 2 Lambda dependence of Etkin & Reid, *Dynamics of Flight*,
  3rd ed., on lateral static stability); aileron control power by strip theory, as Nelson
  ch. 2 (roll control): each half's flapped strip changes that half's C_L by
  C_L_alpha tau (span fraction), acting at the strip's spanwise centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .estimation import prolate_spheroid_k2_minus_k1

#: Names of the estimated lateral coefficients, as in the aircraft file's [lateral] section.
LATERAL_COEFFICIENTS: tuple[str, ...] = (
    "aileron_effectiveness", "aileron_cm_delta", "rudder_effectiveness", "fin_sidewash_factor",
    "body_cy_beta", "body_cn_beta", "wing_cl_beta_sweep", "wing_cl_beta_body",
)  # fmt: skip


def _hinge_angle(chord_ratio: float) -> float:
    if not 0.0 < chord_ratio < 1.0:
        raise ValueError(f"flap chord ratio must be in (0, 1), got {chord_ratio}")
    return math.acos(2.0 * chord_ratio - 1.0)


def flap_effectiveness(chord_ratio: float) -> float:
    """tau = d alpha / d delta of a plain flap of chord ratio E [Glauert]:
    tau = 1 - (theta_h - sin theta_h) / pi, cos theta_h = 2 E - 1 (inviscid, an upper bound)."""
    th = _hinge_angle(chord_ratio)
    return 1.0 - (th - math.sin(th)) / math.pi


def flap_cm_delta(chord_ratio: float) -> float:
    """d C_m,c/4 / d delta [1/rad] of a plain flap [Glauert]: -(1/2) sin theta_h (1 - cos theta_h)
    (trailing edge down pitches nose down)."""
    th = _hinge_angle(chord_ratio)
    return -0.5 * math.sin(th) * (1.0 - math.cos(th))


def fin_sidewash_factor(fin_area: float, wing_area: float, sweep: float, wing_z: float,
                        body_depth: float, aspect_ratio: float,
                        dynamic_pressure_ratio: float) -> float:
    """1 + d sigma / d beta [DATCOM 5.4.1.1]: the DATCOM fit gives eta_v (1 + d sigma/d beta)
    = 0.724 + 3.06 (S_v/S)/(1 + cos Lambda) + 0.4 z_w/d + 0.009 A, divided here by eta_v (the
    fin's own dynamic-pressure ratio). wing_z: wing root below the body axis (m), body_depth d
    (m)."""
    product = (0.724 + 3.06 * (fin_area / wing_area) / (1.0 + math.cos(sweep))
               + 0.4 * wing_z / body_depth + 0.009 * aspect_ratio)  # fmt: skip
    return product / dynamic_pressure_ratio


def body_cy_beta(length: float, diameter: float, wing_area: float,
                 interference: float = 1.0) -> float:
    """Body side-force slope [1/rad, ref. wing area] [DATCOM 5.2.1.1]: -2 K_i S_0 / S for a
    prolate-spheroid body: S(x) = S_max (1 - xi^2), xi in [-1, 1] nose to tail, so dS/dx is most
    negative at the tail (x_1 = l), x_0 = 0.905 l, xi_0 = 0.81, S_0 = S_max (1 - xi_0^2).
    K_i = 1 (mid wing)."""
    xi0 = 2.0 * (0.378 + 0.527) - 1.0
    s0 = math.pi * diameter**2 / 4.0 * (1.0 - xi0**2)
    return -2.0 * interference * s0 / wing_area


def body_cn_beta_munk(length: float, diameter: float, wing_area: float, span: float) -> float:
    """Munk yawing-moment slope of the body [1/rad, ref. S b], destabilising [Munk]:
    -2 (k2 - k1) Vol / (S b), Vol = pi/6 l d^2."""
    volume = math.pi / 6.0 * length * diameter**2
    return -2.0 * prolate_spheroid_k2_minus_k1(length / diameter) * volume / (wing_area * span)


def wing_cl_beta_sweep(sweep: float, ac_span_station: float, span: float) -> float:
    """Sweep part of the dihedral effect per unit wing C_L [1/rad] [Strip]:
    -2 tan(Lambda) y_ac / b."""
    return -2.0 * math.tan(sweep) * ac_span_station / span


def wing_cl_beta_body(aspect_ratio: float, wing_z: float, span: float, diameter: float) -> float:
    """Wing-body vertical position part of C_l_beta [1/rad] [DATCOM 5.6.2.1]:
    1.2 sqrt(A) (z_w / b) (2 d / b), z_w the wing root below the body axis (high wing: < 0,
    more dihedral effect)."""
    return 1.2 * math.sqrt(aspect_ratio) * (wing_z / span) * (2.0 * diameter / span)


@dataclass(frozen=True)
class LateralCoefficients:
    """Resolved lateral coefficients (estimates unless overridden in [lateral]); the names are
    :data:`LATERAL_COEFFICIENTS`, ``estimated`` names those that came from geometry.
    aileron_lift: Delta C_L of one half (ref. half area) per rad of its flap; aileron_arm: the
    flapped strip's spanwise centre from the half's ac (m, along the hinge line)."""

    aileron_effectiveness: float
    aileron_cm_delta: float
    rudder_effectiveness: float
    fin_sidewash_factor: float
    body_cy_beta: float
    body_cn_beta: float
    wing_cl_beta_sweep: float
    wing_cl_beta_body: float
    aileron_lift: float
    aileron_span_fraction: float
    aileron_arm: float
    estimated: tuple[str, ...]


def resolve_lateral(aircraft, wing_lift_slope: float) -> LateralCoefficients:
    """Lateral coefficients of an aircraft: the file's [lateral] value where given, else the
    estimate. ``wing_lift_slope`` [1/rad] is the resolved wing C_L_alpha."""
    lat, wing, fin, body, hinge = (aircraft.lateral, aircraft.wing, aircraft.fin, aircraft.body,
                                   aircraft.hinge)  # fmt: skip
    wing_z = hinge.position[2]  # hinge point below the body axis (z_f down)
    estimates = {
        "aileron_effectiveness": lambda: flap_effectiveness(lat.aileron_chord_ratio),
        "aileron_cm_delta": lambda: flap_cm_delta(lat.aileron_chord_ratio),
        "rudder_effectiveness": lambda: flap_effectiveness(lat.rudder_chord_ratio),
        "fin_sidewash_factor": lambda: fin_sidewash_factor(
            fin.area, wing.area, hinge.sweep, wing_z, body.diameter, wing.aspect_ratio,
            fin.dynamic_pressure_ratio),
        "body_cy_beta": lambda: body_cy_beta(body.length, body.diameter, wing.area),
        "body_cn_beta": lambda: body_cn_beta_munk(body.length, body.diameter, wing.area,
                                                  wing.span),
        "wing_cl_beta_sweep": lambda: wing_cl_beta_sweep(
            hinge.sweep, wing.ac[1] * math.cos(hinge.sweep) * math.cos(hinge.dihedral),
            wing.span),
        "wing_cl_beta_body": lambda: wing_cl_beta_body(wing.aspect_ratio, wing_z, wing.span,
                                                       body.diameter),
    }  # fmt: skip
    values, estimated = {}, []
    for name in LATERAL_COEFFICIENTS:
        given = getattr(lat, name)
        if given is None:
            estimated.append(name)
            values[name] = float(estimates[name]())
        else:
            values[name] = float(given)
    inner, outer = lat.aileron_span
    fraction = outer - inner
    half_span = 0.5 * wing.span
    return LateralCoefficients(
        **values,
        aileron_lift=wing_lift_slope * values["aileron_effectiveness"] * fraction,
        aileron_span_fraction=fraction,
        aileron_arm=0.5 * (inner + outer) * half_span - wing.ac[1],
        estimated=tuple(estimated),
    )
