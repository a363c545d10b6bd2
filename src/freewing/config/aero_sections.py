"""Aerodynamic geometry, propulsion and limits sections of the aircraft description.

Raw geometry is enough: every aerodynamic coefficient left out (``None``) is estimated from it by
:mod:`freewing.aerodynamics.estimation` with the textbook method cited there; a value given here
overrides the estimate (wind-tunnel or vortex-lattice data). SI units, degrees in ``*_deg`` keys.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator

from .base import ConfigModel, Real, Vec3

Positive = Annotated[Real, Field(gt=0.0)]
NonNegative = Annotated[Real, Field(ge=0.0)]
AngleDeg = Annotated[Real, Field(gt=-90.0, lt=90.0)]


def _interval(v: tuple[float, ...]) -> tuple[float, ...]:
    if len(v) != 2 or not v[0] < v[1]:
        raise ValueError("must be [lower, upper] with lower < upper")
    return v


Interval = Annotated[tuple[Real, ...], AfterValidator(_interval)]


class Wing(ConfigModel):
    """The wing as an aerodynamic surface (both halves together).

    area [m^2], span [m], mac [m] (mean aerodynamic chord); ac [m]: aerodynamic centre of the
    right half in right-wing axes from the hinge point (the left half's is its mirror image);
    zero_lift_angle_deg: angle of attack of the wing plane at zero lift; cd0: profile drag
    coefficient (reference: wing area); oswald_factor: span efficiency e of the parabolic polar
    C_D = C_D0 + C_L^2/(pi A e); cm_ac: pitching moment coefficient about the ac;
    lift_slope [1/rad]: None = DATCOM estimate; section_lift_slope [1/rad] of the airfoil;
    design_mach: Mach number of the lift-slope estimate (0 = incompressible).
    """

    area: Positive
    span: Positive
    mac: Positive
    ac: Vec3
    zero_lift_angle_deg: AngleDeg = 0.0
    cd0: NonNegative = 0.0
    oswald_factor: Annotated[Real, Field(gt=0.0, le=1.5)] = 0.8
    cm_ac: Real = 0.0
    lift_slope: Positive | None = None
    # thin-airfoil theory gives 2 pi; measured sections 5.5-7 1/rad (Abbott & von Doenhoff)
    section_lift_slope: Annotated[Real, Field(gt=1.0, le=10.0)] = 2.0 * math.pi
    design_mach: Annotated[Real, Field(ge=0.0, lt=0.9)] = 0.0

    @property
    def aspect_ratio(self) -> float:
        return self.span**2 / self.area


class Tail(ConfigModel):
    """Horizontal tailplane with elevator.

    area [m^2], span [m]; position [m]: tailplane aerodynamic centre from the fuselage cg,
    fuselage axes; incidence_deg: incidence relative to the fuselage x axis;
    elevator_effectiveness: tau = d alpha_h / d delta_e; dynamic_pressure_ratio: eta_h =
    (V_h/V)^2; sweep_deg: quarter-chord sweep; lift_slope [1/rad] and downwash_gradient
    (d epsilon / d alpha_w): None = estimate.
    """

    area: Positive
    span: Positive
    position: Vec3
    incidence_deg: AngleDeg = 0.0
    elevator_effectiveness: Annotated[Real, Field(gt=0.0, le=1.0)] = 0.45
    dynamic_pressure_ratio: Annotated[Real, Field(gt=0.0, le=1.5)] = 1.0
    sweep_deg: AngleDeg = 0.0
    lift_slope: Positive | None = None
    downwash_gradient: Annotated[Real, Field(ge=0.0, lt=1.0)] | None = None

    @model_validator(mode="after")
    def _behind_cg(self):
        if self.position[0] >= 0.0:
            raise ValueError(f"tail.position: x must be < 0 (behind the fuselage cg), got "
                             f"{self.position[0]}")
        return self


class Fin(ConfigModel):
    """Vertical tail: area [m^2], span (height) [m], position [m] of its aerodynamic centre
    from the fuselage cg (fuselage axes), lift_slope [1/rad] (None = estimate),
    dynamic_pressure_ratio."""

    area: Positive
    span: Positive
    position: Vec3
    lift_slope: Positive | None = None
    dynamic_pressure_ratio: Annotated[Real, Field(gt=0.0, le=1.5)] = 1.0


#: Largest fineness ratio length/diameter of the body accepted (a slender body; beyond it the
#: Munk factor k2 - k1 is 1 to round-off and the diameter is no longer physical).
MAX_FINENESS = 1000.0


class Body(ConfigModel):
    """Fuselage as an aerodynamic body (drag and moments; referred to wing area and mac, about
    the fuselage cg). length [m], diameter [m] (maximum, for the Munk moment estimate);
    cd0: parasite drag coefficient of fuselage, tailplane and fin; cm0: pitching moment at zero
    fuselage angle of attack; cm_alpha [1/rad]: None = Munk slender-body estimate; cm_q
    [per q cbar/(2V)]: body pitch damping."""

    length: Positive
    diameter: Positive
    cd0: NonNegative = 0.0
    cm0: Real = 0.0
    cm_alpha: Real | None = None
    cm_q: Real = 0.0

    @model_validator(mode="after")
    def _slender(self):
        # the Munk estimate is that of a prolate spheroid of fineness length/diameter > 1
        # (freewing.aerodynamics.estimation.prolate_spheroid_k2_minus_k1)
        f = self.length / self.diameter
        if not 1.0 < f <= MAX_FINENESS:
            raise ValueError(f"length / diameter = {f:.4g} must be in (1, {MAX_FINENESS:g}] "
                             f"(a slender body; length {self.length:g} m, diameter "
                             f"{self.diameter:g} m)")
        return self


class Propulsion(ConfigModel):
    """Thrust along the fuselage x axis through ``position`` [m] (fuselage axes from the
    fuselage cg); max_thrust [N] at sea level (ISA); thrust_lapse_exponent [-]: the largest
    thrust at density rho is max_thrust (rho / rho_0)^n (:meth:`thrust_available`). Default
    n = 1: a turbojet's thrust, and a propeller's at constant speed (a piston engine's power),
    proportional to density (J. D. Anderson, *Aircraft Performance and Design*, McGraw-Hill
    1999, sec. 3.3-3.4); 0 holds the thrust at every altitude, about 0.7 suits a turbofan."""

    position: Vec3 = (0.0, 0.0, 0.0)
    max_thrust: Positive = 5000.0
    thrust_lapse_exponent: float = Field(1.0, ge=0.0, le=2.0)

    def thrust_available(self, altitude: float) -> float:
        """Largest thrust (N) at geometric ``altitude`` (m, ISA, -2000..20000 m): max_thrust
        (rho/rho_0)^n."""
        from ..environment.atmosphere import isa_density_core

        ratio = isa_density_core(float(altitude)) / isa_density_core(0.0)
        return float(self.max_thrust * ratio**self.thrust_lapse_exponent)


class Limits(ConfigModel):
    """Operating limits used by trim, controllers and simulation events.

    elevator_deg, theta_w_deg: [lower, upper] deflection limits; wing_alpha_deg,
    fuselage_alpha_deg: [lower, upper] angle-of-attack limits (stall); hinge_moment [N m]: motor
    torque magnitude limit; elevator_rate_deg_s: actuator rate limit.
    """

    elevator_deg: Interval = (-25.0, 25.0)
    theta_w_deg: Interval = (-25.0, 25.0)
    wing_alpha_deg: Interval = (-12.0, 12.0)
    fuselage_alpha_deg: Interval = (-20.0, 20.0)
    hinge_moment: Positive = 1000.0
    elevator_rate_deg_s: Positive = 60.0
    # lateral-directional controls (freewing.aerodynamics.lateral): aileron_deg, rudder_deg
    aileron_deg: Interval = (-20.0, 20.0)
    rudder_deg: Interval = (-25.0, 25.0)


class AerodynamicModel(ConfigModel):
    """Options of the aerodynamic model (:mod:`freewing.core.aero`); the defaults are the paper's
    model.

    wing_pitch_damping: "plunge" (the paper's: the wing's only pitch damping is the plunge of its
    aerodynamic centre, "the small aerodynamic damping of the wing", sec. IV.A) or
    "thin-airfoil" (quasi-steady thin-airfoil theory: lift at the 3/4-chord angle of attack and
    the pitch-rate moment C_m,c/4 = -(pi/4) c omega_y / V; Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, sec. 5-6).
    compressibility: "incompressible" (the paper's linear model) or "prandtl-glauert" (lift
    slopes follow the flight Mach number by the Prandtl-Glauert factor in the Helmbold-
    Diederich formula, DATCOM sec. 4.1.3.2; about +7.5 % for the wing at M = 0.44).
    """

    wing_pitch_damping: Literal["plunge", "thin-airfoil"] = "plunge"
    compressibility: Literal["incompressible", "prandtl-glauert"] = "incompressible"


# --- lateral-directional aerodynamics (freewing.aerodynamics.lateral) --------------------------

Fraction = Annotated[Real, Field(gt=0.0, lt=1.0)]


def _span_interval(v: tuple[float, ...]) -> tuple[float, ...]:
    if len(v) != 2 or not 0.0 <= v[0] < v[1] <= 1.0:
        raise ValueError("must be [inner, outer] fractions of the half span, "
                         "0 <= inner < outer <= 1")
    return v


class Lateral(ConfigModel):
    """Lateral-directional controls and coefficients (all optional; see
    :mod:`freewing.aerodynamics.lateral` for the estimates and their sources).

    Geometry: aileron_chord_ratio (aileron chord / wing chord), aileron_span ([inner, outer]
    fractions of the half span, from the hinge point), rudder_chord_ratio (rudder chord / fin
    chord). Coefficients, None = estimated from geometry (a value here overrides the estimate):
    aileron_effectiveness (d alpha / d delta_a of the flapped strip), aileron_cm_delta [1/rad]
    (section pitching moment about the ac per rad of flap), rudder_effectiveness
    (d beta_fin / d delta_r), fin_sidewash_factor (1 + d sigma / d beta), body_cy_beta [1/rad]
    (ref. wing area), body_cn_beta [1/rad] (ref. wing area and span, about the fuselage cg),
    wing_cl_beta_sweep (Delta C_l_beta per unit wing C_L, per rad: the sweep part of the
    dihedral effect), wing_cl_beta_body [1/rad] (wing-body vertical-position part).
    """

    aileron_chord_ratio: Fraction = 0.25
    aileron_span: Annotated[tuple[Real, ...], AfterValidator(_span_interval)] = (0.55, 0.95)
    rudder_chord_ratio: Fraction = 0.3
    aileron_effectiveness: Annotated[Real, Field(gt=0.0, le=1.0)] | None = None
    aileron_cm_delta: Real | None = None
    rudder_effectiveness: Annotated[Real, Field(gt=0.0, le=1.0)] | None = None
    fin_sidewash_factor: Positive | None = None
    body_cy_beta: Real | None = None
    body_cn_beta: Real | None = None
    wing_cl_beta_sweep: Real | None = None
    wing_cl_beta_body: Real | None = None

    @model_validator(mode="before")
    @classmethod
    def _known_names(cls, data):
        if isinstance(data, dict):
            unknown = sorted(set(data) - set(cls.model_fields))
            if unknown:
                raise ValueError(
                    f"unknown coefficient or key {', '.join(map(repr, unknown))}; known: "
                    f"{', '.join(cls.model_fields)}"
                )
        return data
