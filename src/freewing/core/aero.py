"""Compiled linear aerodynamic model of the free-wing aircraft (paper section III).

Loads, all as generalized forces by virtual work (partial velocities from the generated code):

- each wing half: lift and drag at its aerodynamic centre, from the air velocity of that point
  in the half's own axes (fuselage motion, the wing's rotation s about a hinge ahead of the ac,
  and the wind), so the wing's angle of attack depends on the fuselage alpha, on theta_w and on
  the local velocity (paper sec. III, effect 1). alpha_w is the angle between the local air
  velocity and the wing plane, C_L = C_L_alpha (alpha_w - alpha_0), C_D = C_D0 + k C_L^2, on
  half the wing area each; an optional C_m_ac acts on the wing body. These forces act on the
  wing bodies, so they produce the hinge moment;
- tailplane: lift at its ac from the local air velocity (fuselage velocity plus the pitch-rate
  term q x r_tail: the tail's C_Z_q / C_m_q), with downwash epsilon = (d eps/d alpha_w)
  (alpha_w - alpha_0) that depends on the wing's angle of attack, so on theta_w as well as on
  alpha (effect 2), and elevator tau_e delta_e;
- unsteady effect (effect 3): the downwash reaches the tail after the lag l/V, and only the
  changes of alpha_w through w and through theta_w are lagged:
  eps(t) = deps/dalpha (alpha_w - alpha_0 - l/V (d alpha_w/d w  w_dot + d alpha_w/d theta_w s))
  (the classical tail C_Z_alpha_dot / C_m_alpha_dot, Mulder et al. ch. 8). The w_dot part is
  returned separately (F_wdot) and moved to the left-hand side of the equations of motion;
  the wing's own unsteady aerodynamics are neglected, as in the paper;
- fin: side force at its ac from the local sideslip (the paper models symmetric flight only;
  the fin gives the lateral motion weathercock stability and yaw damping);
- fuselage: drag of body, tailplane and fin (C_D0, wing reference area) along the air velocity
  at the fuselage cg, pitching moment C_m0 + C_m_alpha alpha + C_m_q q cbar/(2V) about the
  fuselage cg (the paper refers derivatives to the fuselage cg);
- thrust along x_f through the thrust point.

Wind (gust) velocities are in geodetic (NED) axes; the air velocity of a point is its inertial
velocity minus the wind. The wing sees ``gust_wing``, tailplane and fin ``gust_tail`` (equal
unless a caller models the travel time of a frozen gust field from wing to tail).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..environment.atmosphere import isa_density_core
from .eom import trig_basis

_jit = njit(cache=True)

#: Names of the diagnostic outputs filled by :func:`aero_forces`.
DIAGNOSTICS: tuple[str, ...] = (
    "alpha", "airspeed", "alpha_wing_right", "alpha_wing_left", "dynamic_pressure",
    "downwash", "alpha_tail", "tail_lift", "wing_lift", "density", "beta", "thrust",
)  # fmt: skip
N_DIAG = len(DIAGNOSTICS)


@_jit
def geodetic_to_body(phi, theta, psi, vg, vb):
    """vb = R_g^f vg (3-2-1 Euler angles; paper Eq. 14, first block)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    vb[0] = ct * cp * vg[0] + ct * sp * vg[1] - st * vg[2]
    vb[1] = (sf * st * cp - cf * sp) * vg[0] + (sf * st * sp + cf * cp) * vg[1] + sf * ct * vg[2]
    vb[2] = (cf * st * cp + sf * sp) * vg[0] + (cf * st * sp - sf * cp) * vg[1] + cf * ct * vg[2]


@_jit
def _add_fuselage_point_force(r, f, F):
    """F += J_P^T f for a force f (fuselage axes) at point r of the fuselage."""
    F[0] += f[0]
    F[1] += f[1]
    F[2] += f[2]
    F[3] += r[1] * f[2] - r[2] * f[1]
    F[4] += r[2] * f[0] - r[0] * f[2]
    F[5] += r[0] * f[1] - r[1] * f[0]


@_jit
def _wing_half(x, b, db, JC, RC, wind_b, ap, rho, F, res):
    """Loads of one wing half; adds its generalized forces to F. res = (alpha_w,
    d alpha_w/d w, d alpha_w/d theta_w, lift)."""
    om = x[7:14]
    v = np.zeros(3)
    dv = np.zeros(3)  # d v / d theta_w at fixed omega and wind
    J = np.zeros((3, 7))
    R = np.zeros((3, 3))
    dR = np.zeros((3, 3))
    for k in range(5):
        for i in range(3):
            for j in range(7):
                J[i, j] += JC[k, i, j] * b[k]
                dv[i] += JC[k, i, j] * db[k] * om[j]
            for j in range(3):
                R[i, j] += RC[k, i, j] * b[k]
                dR[i, j] += RC[k, i, j] * db[k]
    for i in range(3):
        acc = 0.0
        for j in range(7):
            acc += J[i, j] * om[j]
        for j in range(3):  # minus wind in wing axes: R^T wind_b
            acc -= R[j, i] * wind_b[j]
            dv[i] -= dR[j, i] * wind_b[j]
        v[i] = acc
    V2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    V = math.sqrt(V2)
    vh = math.sqrt(v[0] * v[0] + v[1] * v[1])
    alpha = math.atan2(v[2], vh)
    S, cbar = ap[0], ap[1]
    CL = ap[5] * (alpha - ap[6])
    CD = ap[7] + ap[8] * CL * CL
    qS = 0.5 * rho * V2 * 0.5 * S
    # lift: perpendicular to v, in the plane of v and the wing normal, pointing to -z_w
    f = np.empty(3)
    sa = v[2] / V
    for i in range(3):
        lift_dir = -((1.0 if i == 2 else 0.0) - sa * v[i] / V) * V / vh
        f[i] = qS * (CL * lift_dir - CD * v[i] / V)
    for j in range(7):
        acc = 0.0
        for i in range(3):
            acc += J[i, j] * f[i]
        F[j] += acc
    if ap[9] != 0.0:  # C_m_ac about the wing y axis, on the wing body: J_Omega^T (0, M, 0)
        M = qS * cbar * ap[9]
        for i in range(3):
            F[3 + i] += R[i, 1] * M
        F[6] += M
    # gradient of alpha w.r.t. the wing-axis air velocity
    g0 = -v[2] * v[0] / (V2 * vh)
    g1 = -v[2] * v[1] / (V2 * vh)
    g2 = vh / V2
    res[0] = alpha
    res[1] = g0 * J[0, 2] + g1 * J[1, 2] + g2 * J[2, 2]
    res[2] = g0 * dv[0] + g1 * dv[1] + g2 * dv[2]
    res[3] = qS * CL


@_jit
def aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag):
    """Add the aerodynamic generalized forces to F (7,) and their w_dot part to F_wdot (7,).

    x: state (14,); ctrl: (elevator rad, thrust N, hinge moment N m, wing gust u, v, w, tail
    gust u, v, w) with gusts in m/s, NED axes; JRC/JLC (5,3,7): partial velocities of the right/
    left wing ac; RRC/RLC (5,3,3): wing rotations; ap: aerodynamic parameters
    (:data:`freewing.aerodynamics.parameters.AERO_PARAMETERS`); diag (N_DIAG,): diagnostics.
    """
    b = np.empty(5)
    db = np.empty(5)
    trig_basis(x[6], b, db)
    rho = isa_density_core(-x[2])
    wind_w = np.empty(3)
    wind_t = np.empty(3)
    geodetic_to_body(x[3], x[4], x[5], ctrl[3:6], wind_w)
    geodetic_to_body(x[3], x[4], x[5], ctrl[6:9], wind_t)
    om = x[7:14]
    p, q, r = om[3], om[4], om[5]
    S, cbar = ap[0], ap[1]

    # fuselage: drag and pitching moment at the cg
    va = np.empty(3)
    for i in range(3):
        va[i] = om[i] - wind_w[i]
    V = math.sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2])
    alpha = math.atan2(va[2], va[0])
    qbar = 0.5 * rho * V * V
    for i in range(3):
        F[i] -= qbar * S * ap[26] * va[i] / V
    F[4] += qbar * S * cbar * (ap[27] + ap[28] * alpha + ap[29] * q * cbar / (2.0 * V))

    # wing halves
    res_r = np.empty(4)
    res_l = np.empty(4)
    _wing_half(x, b, db, JRC, RRC, wind_w, ap, rho, F, res_r)
    _wing_half(x, b, db, JLC, RLC, wind_w, ap, rho, F, res_l)
    alpha_w = 0.5 * (res_r[0] + res_l[0])
    dadw = 0.5 * (res_r[1] + res_l[1])
    dadth = 0.5 * (res_r[2] + res_l[2])

    # tailplane
    rt = ap[11:14]
    vt = np.empty(3)
    vt[0] = om[0] + q * rt[2] - r * rt[1] - wind_t[0]
    vt[1] = om[1] + r * rt[0] - p * rt[2] - wind_t[1]
    vt[2] = om[2] + p * rt[1] - q * rt[0] - wind_t[2]
    Vt2 = vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]
    alpha_t = math.atan2(vt[2], vt[0])
    lag = ap[19] / V
    eps = ap[18] * (alpha_w - ap[6] - lag * dadth * x[13])
    alpha_h = alpha_t + ap[15] - eps + ap[16] * ctrl[0]
    qSa = 0.5 * rho * Vt2 * ap[17] * ap[10] * ap[14]
    L_t = qSa * alpha_h
    ldir = np.array([math.sin(alpha_t), 0.0, -math.cos(alpha_t)])
    _add_fuselage_point_force(rt, L_t * ldir, F)
    _add_fuselage_point_force(rt, qSa * ap[18] * lag * dadw * ldir, F_wdot)

    # fin
    rv = ap[21:24]
    vf = np.empty(3)
    vf[0] = om[0] + q * rv[2] - r * rv[1] - wind_t[0]
    vf[1] = om[1] + r * rv[0] - p * rv[2] - wind_t[1]
    vf[2] = om[2] + p * rv[1] - q * rv[0] - wind_t[2]
    Vf2 = vf[0] * vf[0] + vf[1] * vf[1] + vf[2] * vf[2]
    beta_f = math.asin(vf[1] / math.sqrt(Vf2))
    beta_xy = math.atan2(vf[1], vf[0])
    Y = 0.5 * rho * Vf2 * ap[25] * ap[20] * ap[24] * beta_f
    sdir = np.array([math.sin(beta_xy), -math.cos(beta_xy), 0.0])
    _add_fuselage_point_force(rv, Y * sdir, F)

    diag[0] = alpha
    diag[1] = V
    diag[2] = res_r[0]
    diag[3] = res_l[0]
    diag[4] = qbar
    diag[5] = eps
    diag[6] = alpha_h
    diag[7] = L_t
    diag[8] = res_r[3] + res_l[3]
    diag[9] = rho
    diag[10] = math.asin(va[1] / V)
