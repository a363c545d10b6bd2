"""Independent reference for the aerodynamic loads of the free-wing aircraft (test-suite only).

Written from the paper's section III (a linear aerodynamic model for symmetric flight, built on
Mulder et al., *Flight Dynamics*, TU Delft lecture notes, ch. 8, with derivatives referred to
the fuselage cg and three free-wing effects: 1. the wing's angle of attack depends on the
fuselage alpha and on theta_w, 2. the downwash at the tail depends on theta_w as well as alpha,
3. only the changes of alpha caused by w and by theta_w have an unsteady effect, a lag of the
downwash) and from the model definition in the docstring of ``freewing.core.aero``. It shares no
code with ``freewing``: kinematics come from the Newton-Euler reference of this folder
(:mod:`.newton_euler`), derivatives of the wing's angle of attack from the complex-step method
(Squire & Trapp, SIAM Review 40, 1998: f'(x) = Im f(x + i h) / h, exact to round-off), and the
generalized forces from the principle of virtual work with partial velocities written here.

What is modelled (SI units, fuselage axes f unless stated):

- **air velocity** of a point P: its inertial velocity minus the wind, v_P - R_f^g^T w_g, with
  v_P = v + omega x r_P (fuselage points) or v + omega x r_P + s a x d_P (wing points, d_P from
  the hinge point h, a the hinge axis);
- **wing half** i (right, left): at its aerodynamic centre ac_i (wing-i axes, from h; the left
  one is the mirror image) the air velocity in wing-i axes v_w; alpha_i = the angle between
  v_w and the wing plane (x_w, y_w), C_L = C_L_alpha (alpha_i - alpha_0), C_D = C_D0 + k C_L^2,
  dynamic pressure 1/2 rho |v_w|^2 on half the wing area. Drag along -v_w, lift perpendicular to
  v_w in the plane of v_w and the wing normal z_w, on the side of -z_w. An optional C_m_ac
  moment q S/2 cbar C_m_ac about y_w acts on the wing body;
- **tailplane** at r_t: local air velocity v_t (with the tail wind), alpha_t its angle in the
  x_f-z_f plane; alpha_h = alpha_t + i_h - eps + tau_e delta_e, lift
  1/2 rho |v_t|^2 S_h eta_h C_L_alpha_h alpha_h perpendicular to the projection of v_t on the
  x_f-z_f plane, upward for forward flight (y_f x e_t). Downwash
  eps = (d eps/d alpha) (alpha_w - alpha_0 - tau (d alpha_w/d w  w_dot + d alpha_w/d theta_w s))
  with alpha_w the mean of the two halves' alpha and tau = l / V the travel time from wing to
  tail (l the downwash arm, V the airspeed at the fuselage cg): alpha_w(t - tau) to first order,
  where only alpha_w's dependence on w and theta_w is lagged (effect 3). The w_dot part of the
  tail force is returned separately;
- **fin** at r_v: side force 1/2 rho |v_v|^2 S_v eta_v C_L_alpha_v beta_v, beta_v =
  asin(v_v,y / |v_v|), perpendicular to the projection of v_v on the x_f-y_f plane, opposing the
  sideslip (e_v x z_f);
- **fuselage** (body, tail and fin drag): drag 1/2 rho V^2 S C_D0_b along -v_a at the fuselage
  cg and a pitching moment 1/2 rho V^2 S cbar (C_m0 + C_m_alpha alpha + C_m_q q cbar / (2 V))
  about y_f, alpha = atan2(v_a,z, v_a,x);
- **density**: ICAO standard atmosphere troposphere, rho = p / (R T), T = T0 + beta H,
  p = p0 (T / T0)^(-g0 / (beta R)), H = r h / (r + h) (ICAO Doc 7488, eqs. 8-12).

The one open modelling choice is switchable (``gust_downwash``): whether the downwash caused by
a gust's change of the wing's angle of attack reaches the tail at once ("instant": alpha_w of
the downwash uses the wind at the wing) or delayed like the gust itself ("delayed": it uses the
wind at the tail, ``ctrl[6:9]``, which a caller that models the travel time sets to the wing's
wind tau earlier).
"""

from __future__ import annotations

import numpy as np

from . import newton_euler as ne

# ICAO Doc 7488 Table A
_T0, _P0, _R, _G0, _BETA, _R_EARTH = 288.15, 101325.0, 287.05287, 9.80665, -0.0065, 6356766.0

#: Names of the aerodynamic parameters read from the ``aero`` dict (SI, rad).
AERO_NAMES = (
    "S", "cbar", "ac", "CLa_w", "alpha0_w", "cd0_w", "k_w", "cm_ac",
    "S_h", "tail", "CLa_h", "i_h", "tau_e", "eta_h", "deps_dalpha", "downwash_arm",
    "S_v", "fin", "CLa_v", "eta_v", "cd0_b", "cm0_b", "cma_b", "cmq_b", "thrust_point",
)  # fmt: skip

GUST_DOWNWASH = ("instant", "delayed")


def density(altitude: float) -> float:
    """ISA density (kg/m^3) in the troposphere (geometric altitude below 11 km)."""
    H = _R_EARTH * altitude / (_R_EARTH + altitude)
    if not -2000.0 <= H < 11000.0:
        raise ValueError("reference density: troposphere only")
    T = _T0 + _BETA * H
    return _P0 * (T / _T0) ** (-_G0 / (_BETA * _R)) / (_R * T)


def wind_in_fuselage_axes(x, wind_g):
    """R_f^g^T w_g."""
    return ne.fuselage_rotation(*x[3:6]).T @ np.asarray(wind_g, float)


def wing_point_air_velocity(params, x, side, point, wind_f, theta_w=None, w=None):
    """Air velocity (wing axes) of a point of wing ``side`` (point in wing axes from h).

    ``theta_w`` and ``w`` override the state's values (complex allowed, for complex steps)."""
    theta_w = x[6] if theta_w is None else theta_w
    vel = np.array([x[7], x[8], x[9] if w is None else w])
    C = ne.wing_rotation(params, theta_w, side)  # wing -> fuselage
    a = ne.hinge_axis(params, side)
    d = C @ np.asarray(point)
    r = np.asarray(params["h"], float) + d
    om, s = x[10:13], x[13]
    v_f = vel + np.cross(om, r) + s * np.cross(a, d) - wind_f
    return C.T @ v_f


def wing_alpha(v_w):
    """Angle (rad) between an air velocity (wing axes) and the wing plane; complex-safe."""
    return np.arctan(v_w[2] / np.sqrt(v_w[0] ** 2 + v_w[1] ** 2))


def _complex_step(f, x0, h=1e-30):
    return float(np.imag(f(x0 + 1j * h)) / h)


def _ac(aero, side):
    ac = np.asarray(aero["ac"], float)
    return ac if side == "right" else ne.MIRROR @ ac


def _lift_drag_wing_axes(v_w, CL, CD, qS):
    """Lift (perpendicular to v_w, towards -z_w) and drag (along -v_w) in wing axes."""
    V = np.linalg.norm(v_w)
    e = v_w / V
    n = np.array([0.0, 0.0, 1.0])
    lift_dir = -(n - (n @ e) * e)
    lift_dir /= np.linalg.norm(lift_dir)
    return qS * CL * lift_dir - qS * CD * e


def air_loads(params, aero, x, ctrl, gust_downwash="instant"):
    """Aerodynamic loads as point forces and body moments in the convention of
    :func:`.newton_euler.newton_euler_solve` (point and force in the body's own axes; wing
    points from h), their w_dot-proportional part, and diagnostics.

    params: Newton-Euler mass/geometry dict; aero: dict of :data:`AERO_NAMES`; x: state (14,);
    ctrl: (elevator, thrust, hinge moment, wing wind u, v, w, tail wind u, v, w) NED m/s.
    Returns dict with ``point_forces``, ``body_moments``, ``point_forces_wdot`` (per unit
    w_dot, m/s^2), ``diag``.
    """
    if gust_downwash not in GUST_DOWNWASH:
        raise ValueError(f"gust_downwash must be one of {GUST_DOWNWASH}, got {gust_downwash!r}")
    x = np.asarray(x, float)
    ctrl = np.asarray(ctrl, float)
    rho = density(-x[2])
    wind_w = wind_in_fuselage_axes(x, ctrl[3:6])
    wind_t = wind_in_fuselage_axes(x, ctrl[6:9])
    forces, moments, forces_wdot = [], [], []
    S, cbar = aero["S"], aero["cbar"]

    # fuselage: drag at the cg and pitching moment
    va = x[7:10] - wind_w
    V = np.linalg.norm(va)
    alpha = np.arctan2(va[2], va[0])
    qbar = 0.5 * rho * V**2
    forces.append(("fuselage", np.zeros(3), -qbar * S * aero["cd0_b"] * va / V))
    cm = aero["cm0_b"] + aero["cma_b"] * alpha + aero["cmq_b"] * x[11] * cbar / (2 * V)
    moments.append(("fuselage", np.array([0.0, qbar * S * cbar * cm, 0.0])))

    # wing halves
    alphas, dadw, dadth, lift = {}, {}, {}, 0.0
    for side in ne.SIDES:
        ac = _ac(aero, side)
        v_w = wing_point_air_velocity(params, x, side, ac, wind_w)
        a_i = float(wing_alpha(v_w))
        CL = aero["CLa_w"] * (a_i - aero["alpha0_w"])
        CD = aero["cd0_w"] + aero["k_w"] * CL**2
        qS = 0.5 * rho * (v_w @ v_w) * 0.5 * S
        forces.append((ne.WING_BODY[side], ac, _lift_drag_wing_axes(v_w, CL, CD, qS)))
        if aero["cm_ac"] != 0.0:
            moments.append((ne.WING_BODY[side], np.array([0.0, qS * cbar * aero["cm_ac"], 0.0])))
        alphas[side] = a_i
        lift += qS * CL
        def alpha_of(side=side, ac=ac, **override):
            return wing_alpha(wing_point_air_velocity(params, x, side, ac, wind_w, **override))

        dadw[side] = _complex_step(lambda w, f=alpha_of: f(w=w), x[9])
        dadth[side] = _complex_step(lambda tw, f=alpha_of: f(theta_w=tw), x[6])
    alpha_w = 0.5 * (alphas["right"] + alphas["left"])
    if gust_downwash == "delayed":  # the gust's part of alpha_w reaches the tail with its wind
        alpha_w_dw = 0.5 * sum(
            float(wing_alpha(wing_point_air_velocity(params, x, side, _ac(aero, side), wind_t)))
            for side in ne.SIDES)  # fmt: skip
    else:
        alpha_w_dw = alpha_w
    dadw_mean = 0.5 * (dadw["right"] + dadw["left"])
    dadth_mean = 0.5 * (dadth["right"] + dadth["left"])

    # tailplane
    tau = aero["downwash_arm"] / V
    r_t = np.asarray(aero["tail"], float)
    v_t = x[7:10] + np.cross(x[10:13], r_t) - wind_t
    alpha_t = np.arctan2(v_t[2], v_t[0])
    eps = aero["deps_dalpha"] * (alpha_w_dw - aero["alpha0_w"] - tau * dadth_mean * x[13])
    eps_per_wdot = -aero["deps_dalpha"] * tau * dadw_mean
    alpha_h = alpha_t + aero["i_h"] - eps + aero["tau_e"] * ctrl[0]
    qSa = 0.5 * rho * (v_t @ v_t) * aero["S_h"] * aero["eta_h"] * aero["CLa_h"]
    e_t = np.array([v_t[0], 0.0, v_t[2]]) / np.hypot(v_t[0], v_t[2])
    lift_dir_t = np.cross([0.0, 1.0, 0.0], e_t)
    forces.append(("fuselage", r_t, qSa * alpha_h * lift_dir_t))
    forces_wdot.append(("fuselage", r_t, -qSa * eps_per_wdot * lift_dir_t))

    # fin
    r_v = np.asarray(aero["fin"], float)
    v_v = x[7:10] + np.cross(x[10:13], r_v) - wind_t
    beta_v = np.arcsin(v_v[1] / np.linalg.norm(v_v))
    Y = 0.5 * rho * (v_v @ v_v) * aero["S_v"] * aero["eta_v"] * aero["CLa_v"] * beta_v
    e_v = np.array([v_v[0], v_v[1], 0.0]) / np.hypot(v_v[0], v_v[1])
    forces.append(("fuselage", r_v, Y * np.cross(e_v, [0.0, 0.0, 1.0])))

    diag = {
        "alpha": alpha, "airspeed": V, "alpha_wing_right": alphas["right"],
        "alpha_wing_left": alphas["left"], "dynamic_pressure": qbar, "downwash": eps,
        "alpha_tail": alpha_h, "tail_lift": qSa * alpha_h, "wing_lift": lift, "density": rho,
        "beta": np.arcsin(va[1] / V),
    }  # fmt: skip
    return {"point_forces": forces, "body_moments": moments, "point_forces_wdot": forces_wdot,
            "diag": diag}  # fmt: skip


def partial_velocities(params, x, body, point):
    """3x7 partial velocities (fuselage axes) of a body point with respect to
    (u, v, w, p, q, r, s): v_P = v + omega x r_P (+ s a x d_P on a wing); point in the body's
    own axes, from the fuselage cg (fuselage) or from h (wings)."""
    J = np.zeros((3, 7))
    J[:, 0:3] = np.eye(3)
    if body == "fuselage":
        r = np.asarray(point, float)
    else:
        side = "right" if body == "right_wing" else "left"
        d = ne.wing_rotation(params, x[6], side) @ np.asarray(point, float)
        r = np.asarray(params["h"], float) + d
        J[:, 6] = np.cross(ne.hinge_axis(params, side), d)
    J[:, 3:6] = -ne.skew(r)  # omega x r = -r x omega
    return J


def angular_partial_velocities(params, body):
    """3x7 partial angular velocities (fuselage axes) of a body: omega (+ s a on a wing)."""
    J = np.zeros((3, 7))
    J[:, 3:6] = np.eye(3)
    if body != "fuselage":
        J[:, 6] = ne.hinge_axis(params, "right" if body == "right_wing" else "left")
    return J


def _rotation(params, x, body):
    if body == "fuselage":
        return np.eye(3)
    return ne.wing_rotation(params, x[6], "right" if body == "right_wing" else "left")


def generalized_forces(params, x, point_forces=(), body_moments=()):
    """Generalized forces (7,) in the directions of (u, v, w, p, q, r, s) by virtual work:
    sum of J_P^T f (forces) and J_omega^T m (moments), all in fuselage axes."""
    F = np.zeros(7)
    for body, point, force in point_forces:
        F += partial_velocities(params, x, body, point).T @ (_rotation(params, x, body) @ force)
    for body, moment in body_moments:
        F += angular_partial_velocities(params, body).T @ (_rotation(params, x, body) @ moment)
    return F


def aero_generalized_forces(params, aero, x, ctrl, gust_downwash="instant"):
    """(F (7,), F_wdot (7,), diag): the aerodynamic generalized forces, their w_dot part per
    unit w_dot, and the diagnostics of :func:`air_loads`."""
    loads = air_loads(params, aero, x, ctrl, gust_downwash)
    F = generalized_forces(params, x, loads["point_forces"], loads["body_moments"])
    F_wdot = generalized_forces(params, x, loads["point_forces_wdot"])
    return F, F_wdot, loads["diag"]


def newton_euler_xdot_with_aero(params, aero, x, ctrl, thrust, gust_downwash="instant"):
    """State derivative from the Newton-Euler reference under the aerodynamic loads, thrust
    ``thrust`` (N, along x_f at ``aero['thrust_point']``) and the hinge moment ctrl[2].

    The tail force depends on w_dot, which the Newton-Euler solution gives: the solution is
    affine in the w_dot assumed for the loads, w_dot_out = A + B w_dot_in, so the consistent
    w_dot = A / (1 - B) (from two solves; no Sherman-Morrison formula)."""
    loads = air_loads(params, aero, x, ctrl, gust_downwash)
    base = list(loads["point_forces"])
    base.append(("fuselage", np.asarray(aero["thrust_point"], float), np.array([thrust, 0, 0])))

    def solve(wdot):
        forces = base + [(b, p, f * wdot) for b, p, f in loads["point_forces_wdot"]]
        return ne.newton_euler_xdot(params, x, ctrl[2], forces, loads["body_moments"])

    A = solve(0.0)[9]
    B = solve(1.0)[9] - A
    wdot = A / (1.0 - B)
    xdot = solve(wdot)
    return xdot, wdot
