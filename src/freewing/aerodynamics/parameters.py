"""The aerodynamic-parameter vector read by the compiled aerodynamic model
(:mod:`freewing.core.aero`); its order is fixed here and nowhere else."""

from __future__ import annotations

import math

import numpy as np

from .estimation import AeroCoefficients, resolve

AERO_PARAMETERS: tuple[str, ...] = (
    "S", "cbar", "ac_x", "ac_y", "ac_z", "CLa_w", "alpha0_w", "cd0_w", "k_w", "cm_ac",
    "S_h", "tail_x", "tail_y", "tail_z", "CLa_h", "i_h", "tau_e", "eta_h", "deps_dalpha",
    "downwash_arm",
    "S_v", "fin_x", "fin_y", "fin_z", "CLa_v", "eta_v",
    "cd0_b", "cm0_b", "cma_b", "cmq_b",
    "thrust_x", "thrust_y", "thrust_z",
    "thin_airfoil", "prandtl_glauert",
    "pg_w_a2", "pg_w_t2", "pg_w_den", "pg_h_a2", "pg_h_t2", "pg_h_den",
    "pg_v_a2", "pg_v_t2", "pg_v_den",
)  # fmt: skip
#: Lateral-directional parameters (:mod:`freewing.aerodynamics.lateral`), appended after the
#: symmetric ones: span b, aileron Delta C_L of one half per rad, aileron Delta C_m per rad
#: (ref. half area and mac), the flapped strip's arm from the half's ac along the hinge line,
#: rudder effectiveness, fin sidewash factor, body C_Y_beta and C_n_beta, the sweep and
#: wing-body parts of C_l_beta.
LATERAL_PARAMETERS: tuple[str, ...] = (
    "b", "aileron_lift", "aileron_cm", "aileron_arm", "tau_r", "fin_sidewash", "cyb_b",
    "cnb_b", "clb_sweep", "clb_body",
)  # fmt: skip
#: Chords of tailplane and fin (m, area / span) for the unsteady reading's semichord time
#: (:mod:`freewing.aerodynamics.unsteady`; the wing's is ``cbar``).
UNSTEADY_PARAMETERS: tuple[str, ...] = ("chord_h", "chord_v")
AERO_PARAMETERS = AERO_PARAMETERS + LATERAL_PARAMETERS + UNSTEADY_PARAMETERS

AERO_INDEX = {name: i for i, name in enumerate(AERO_PARAMETERS)}


def aero_parameters_of(aircraft) -> tuple[np.ndarray, AeroCoefficients]:
    """The aerodynamic-parameter vector of an aircraft and the coefficients it resolved.

    The downwash lag arm is the x distance from the wing's aerodynamic centre (right half, at
    theta_w = 0) to the tailplane's; the lag time is arm / V (Mulder et al., ch. 8: the
    "alpha-dot" tail contribution).

    Options (``aircraft.aerodynamic_model``): ``thin_airfoil`` 1 for the quasi-steady
    thin-airfoil wing pitch damping, ``prandtl_glauert`` 1 for Mach-dependent lift slopes; then
    ``pg_<s>_a2`` = (A / kappa)^2, ``pg_<s>_t2`` = tan^2 Lambda_c/2 and ``pg_<s>_den`` = the
    Helmbold-Diederich denominator 2 + sqrt(4 + a2 (1 - M_design^2 + t2)) of wing (w),
    tailplane (h) and fin (v) (:func:`freewing.aerodynamics.estimation.lift_slope_datcom`; the
    same geometry as their estimates in :func:`freewing.aerodynamics.estimation.resolve`).
    """
    aircraft.require_aerodynamics()
    co = resolve(aircraft)
    wing, tail, fin, body = aircraft.wing, aircraft.tail, aircraft.fin, aircraft.body
    L, G = aircraft.hinge.sweep, aircraft.hinge.dihedral
    ac = np.asarray(wing.ac, float)
    # x_f of the right-half ac at theta_w = 0: R_z(L) R_x(-G) ac, first row
    ac_xf = aircraft.hinge.position[0] + (
        math.cos(L) * ac[0] - math.sin(L) * (math.cos(G) * ac[1] + math.sin(G) * ac[2])
    )
    values = {
        "S": wing.area, "cbar": wing.mac, "ac_x": ac[0], "ac_y": ac[1], "ac_z": ac[2],
        "CLa_w": co.wing_lift_slope, "alpha0_w": math.radians(wing.zero_lift_angle_deg),
        "cd0_w": wing.cd0, "k_w": co.induced_drag_factor, "cm_ac": wing.cm_ac,
        "S_h": tail.area, "tail_x": tail.position[0], "tail_y": tail.position[1],
        "tail_z": tail.position[2], "CLa_h": co.tail_lift_slope,
        "i_h": math.radians(tail.incidence_deg), "tau_e": tail.elevator_effectiveness,
        "eta_h": tail.dynamic_pressure_ratio, "deps_dalpha": co.downwash_gradient,
        "downwash_arm": ac_xf - tail.position[0],
        "S_v": fin.area, "fin_x": fin.position[0], "fin_y": fin.position[1],
        "fin_z": fin.position[2], "CLa_v": co.fin_lift_slope, "eta_v": fin.dynamic_pressure_ratio,
        "cd0_b": body.cd0, "cm0_b": body.cm0, "cma_b": co.body_cm_alpha, "cmq_b": body.cm_q,
        "thrust_x": aircraft.propulsion.position[0], "thrust_y": aircraft.propulsion.position[1],
        "thrust_z": aircraft.propulsion.position[2],
        "thin_airfoil": float(aircraft.aerodynamic_model.wing_pitch_damping == "thin-airfoil"),
        "prandtl_glauert": float(aircraft.aerodynamic_model.compressibility == "prandtl-glauert"),
    }  # fmt: skip
    b2 = 1.0 - wing.design_mach**2
    for s, (aspect, kappa, sweep) in {
        "w": (wing.aspect_ratio, wing.section_lift_slope / (2.0 * math.pi), L),
        "h": (tail.span**2 / tail.area, 1.0, math.radians(tail.sweep_deg)),
        "v": (1.55 * fin.span**2 / fin.area, 1.0, 0.0),
    }.items():
        a2, t2 = (aspect / kappa) ** 2, math.tan(sweep) ** 2
        values.update({f"pg_{s}_a2": a2, f"pg_{s}_t2": t2,
                       f"pg_{s}_den": 2.0 + math.sqrt(4.0 + a2 * (b2 + t2))})
    values.update(_lateral_values(aircraft, co))
    values.update({"chord_h": tail.area / tail.span, "chord_v": fin.area / fin.span})
    return np.array([values[k] for k in AERO_PARAMETERS], dtype=np.float64), co


def _lateral_values(aircraft, co: AeroCoefficients) -> dict:
    """The :data:`LATERAL_PARAMETERS` of an aircraft (estimates unless overridden)."""
    from .lateral import resolve_lateral

    lat = resolve_lateral(aircraft, co.wing_lift_slope)
    return {
        "b": aircraft.wing.span, "aileron_lift": lat.aileron_lift,
        "aileron_cm": lat.aileron_cm_delta * lat.aileron_span_fraction,
        "aileron_arm": lat.aileron_arm, "tau_r": lat.rudder_effectiveness,
        "fin_sidewash": lat.fin_sidewash_factor, "cyb_b": lat.body_cy_beta,
        "cnb_b": lat.body_cn_beta, "clb_sweep": lat.wing_cl_beta_sweep,
        "clb_body": lat.wing_cl_beta_body,
    }  # fmt: skip
