"""What the paper states, each item with where it says so.

Source: *Free-Wing Unmanned Aerial Vehicle as a Microgravity Facility* (the paper reproduced by
this package). Three kinds of content: the conditions of its study (:data:`CONDITIONS`, used as
the parameters of ``freewing reproduce``), its four trim values (:data:`TRIM`) and its
qualitative claims (:data:`CLAIMS`). Nothing here is computed; the comparison with the computed
results is :mod:`freewing.claims.paper_criteria`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

SOURCE = "Free-Wing Unmanned Aerial Vehicle as a Microgravity Facility"


@dataclass(frozen=True)
class Value:
    """A number of the paper: ``key`` names the matching computed quantity."""

    key: str
    symbol: str
    value: float
    unit: str
    ref: str


@dataclass(frozen=True)
class Claim:
    """A qualitative statement of the paper; ``key`` names its criterion in
    :data:`freewing.claims.registry.CRITERIA` (registered with
    :func:`freewing.claims.registry.criterion`)."""

    key: str
    text: str
    ref: str


#: Conditions of the paper's study (units in the names' comments).
CONDITIONS = {
    "airspeed": Value("airspeed", "V", 150.0, "m/s", "sec. IV.A (nominal flight condition)"),
    "altitude": Value("altitude", "h", 0.0, "m", "sec. IV.A (sea level)"),
    "elevator_step": Value("elevator_step", "Δδe", -0.005, "rad", "sec. IV.A, Fig. 4"),
    "hinge_step": Value("hinge_step", "ΔM", 10.0, "N m", "sec. IV.A, Fig. 5"),
    "step_duration": Value("step_duration", "t", 30.0, "s", "Figs. 4, 5 (0-30 s)"),
    "damping_factor": Value("damping_factor", "k", 20.0, "-",
                            "sec. IV.B (wing damping increased by a factor of 20)"),
    "zero_g_pitch": Value("zero_g_pitch", "θ0", math.pi / 3, "rad", "sec. IV.B, Fig. 7"),
    "partial_g_level": Value("partial_g_level", "n", 0.38, "g", "sec. IV.B, Fig. 8"),
    "partial_g_pitch": Value("partial_g_pitch", "θ0", math.pi / 4, "rad", "sec. IV.B, Fig. 8"),
    "gust_length": Value("gust_length", "L_gust", 300.0, "m", "sec. IV.C"),
    "gust_sigma": Value("gust_sigma", "σ", 1.0, "m/s", "sec. IV.C (σ² = 1 m²/s²)"),
}  # fmt: skip

#: Trim in straight level flight at 150 m/s, sea level, fuselage alpha = 0 (sec. IV.B).
TRIM: tuple[Value, ...] = (
    Value("hinge_moment", "M0", 67.39, "N m", "sec. IV.B"),
    Value("elevator", "δe0", 0.02982, "rad", "sec. IV.B"),
    Value("thrust", "T0", 623.0, "N", "sec. IV.B"),
    Value("wing_deflection", "δw0", 0.02096, "rad", "sec. IV.B"),
)

#: Relative difference within which a computed trim value agrees with the paper's (the
#: paper prints four significant digits; the reference aircraft is calibrated to them).
TRIM_TOLERANCE = 0.005

CLAIMS: tuple[Claim, ...] = (
    Claim("short_period", "The free wing's short period is less damped and of higher "
          "frequency than the fixed wing's.", "sec. IV.A, Fig. 4"),
    Claim("elevator_phugoid", "An elevator step hardly excites the free wing's phugoid; the "
          "fixed wing shows the phugoid.", "sec. IV.A, Fig. 4"),
    Claim("wing_mode", "The free wing has an additional high-frequency, poorly damped mode of "
          "the wing relative to the fuselage.", "sec. IV.A"),
    Claim("hinge_phugoid", "Unlike an elevator deflection, a hinge-moment step excites the "
          "free wing's phugoid.", "sec. IV.A, Fig. 5"),
    Claim("alpha_transient", "Alpha control (elevator) increases the short-period damping: "
          "the n_z transient dies out sooner.", "sec. IV.B, Figs. 7a, 8a"),
    Claim("alpha_settling", "Alpha control thereby shortens the settling to the g set-point "
          "(the desired micro-g condition).", "sec. IV.B, Figs. 7a, 8a"),
    Claim("nz_quality", "The n_z (hinge-moment) controller further improves the micro-g "
          "quality.", "sec. IV.B, Figs. 7b, 8b"),
    Claim("gust_wing_adjusts", "In turbulence the free wing adjusts to the airflow, keeping "
          "its angle of attack nearly constant.", "sec. IV.C, Fig. 9a"),
    Claim("gust_alleviation", "In the same turbulence field the free wing's n_z is smaller "
          "than the fixed wing's, and smaller still with alpha control.",
          "sec. IV.C, Figs. 9b, 9c"),
    Claim("gust_low", "The free wing is less gust-sensitive (n_z) than the fixed wing at low "
          "frequency.", "sec. IV.C, Fig. 10"),
    Claim("gust_short_period", "At higher frequency the free wing does worse than the fixed "
          "wing, because of its higher short-period frequency.", "sec. IV.C, Fig. 10"),
    Claim("gust_alpha", "Alpha control suppresses that high-frequency disadvantage (it damps "
          "the free wing's short period).", "sec. IV.C, Fig. 10"),
    Claim("gust_moment", "The hinge-moment (n_z) controller reduces the gust sensitivity "
          "further.", "sec. IV.C, Fig. 10"),
    Claim("gust_high", "In the high-frequency range the free wing has a disadvantage over the "
          "fixed wing because of its high natural frequency (the wing mode).",
          "sec. IV.C, Fig. 10 (its last sentence)"),
)  # fmt: skip

#: The free-wing concept's own claims, scored by :mod:`freewing.claims.concept_criteria` on the
#: stages of :mod:`freewing.study.concept_stages`.
CONCEPT_CLAIMS: tuple[Claim, ...] = (
    Claim("settling", "Without any controller the free wing settles by itself to the g "
          "set-point that the hinge moment selects (zero-g and 0.38 g arcs).",
          "sec. I, sec. IV.B, Figs. 7a, 8a"),
    Claim("torque_lift", "A constant hinge moment gives a more or less constant wing lift, and "
          "thus the desired specific acceleration, whatever the airspeed.", "sec. IV.B"),
    Claim("payload_interaction", "The mechanical wing-fuselage interaction need not spoil the "
          "payload's acceleration: with the wing's damping artificially increased (x20) the "
          "wing mode adds no resonance to the payload's n_z.", "sec. I (issue 2), sec. IV.A"),
)  # fmt: skip
CLAIMS = CLAIMS + CONCEPT_CLAIMS
