"""Compiled linear aerodynamic model of the free-wing aircraft (paper section III).

Loads, all as generalized forces by virtual work (partial velocities from the generated code):

- each wing half: lift and drag at its aerodynamic centre, from the air velocity of that point
  in the half's own axes (fuselage motion, the wing's rotation s about a hinge ahead of the ac,
  and the wind), so the wing's angle of attack depends on the fuselage alpha, on theta_w and on
  the local velocity (paper sec. III, effect 1). alpha_w is the angle between the local air
  velocity and the wing plane, C_L = C_L_alpha (alpha_w - alpha_0), C_D = C_D0 + k C_L^2, on
  half the wing area each; an optional C_m_ac acts on the wing body. These forces act on the
  wing bodies, so they produce the hinge moment. The wing's only pitch damping is then the
  plunge of its ac (the paper's model: "the small aerodynamic damping of the wing");
- optional quasi-steady thin-airfoil pitch damping of each half (aerodynamic parameter
  ``thin_airfoil`` = 1; quasi-steady Theodorsen, i.e. C(k) = 1 without apparent mass:
  Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, sec. 5-6, Eqs. 5-308/5-309; Katz &
  Plotkin, *Low-Speed Aerodynamics*, 2nd ed., sec. 13.8): with omega_y the half's inertial
  pitch rate about its own y axis (fuselage rate plus s), the lift follows the angle of attack
  at the 3/4-chord point, alpha + (c/2) omega_y / V, and a pitching moment
  C_m,c/4 = -(pi/4) c omega_y / V acts about the ac (the quarter chord);
- optional Prandtl-Glauert compressibility (aerodynamic parameter ``prandtl_glauert`` = 1): the
  lift slopes of wing, tailplane and fin (and the downwash, proportional to the wing's lift
  slope) follow the flight Mach number M = V / a(h) through the compressible Helmholtz-
  Diederich formula of :func:`freewing.aerodynamics.estimation.lift_slope_datcom` (DATCOM sec.
  4.1.3.2: the Prandtl-Glauert factor beta = sqrt(1 - M^2) applied to a finite wing), as the
  ratio C_L_alpha(M) / C_L_alpha(M_design) of each surface;
- tailplane: lift at its ac from the local air velocity (fuselage velocity plus the pitch-rate
  term q x r_tail: the tail's C_Z_q / C_m_q), with downwash epsilon = (d eps/d alpha_w)
  (alpha_w - alpha_0) that depends on the wing's angle of attack, so on theta_w as well as on
  alpha (effect 2), and elevator tau_e delta_e;
- unsteady effect (effect 3): the downwash reaches the tail after the lag tau = l/V. The
  changes of alpha_w through the aircraft's own motion are lagged to first order:
  eps(t) = deps/dalpha (alpha_w* - alpha_0 - l/V (d alpha_w/d w  w_dot + d alpha_w/d theta_w s))
  (the classical tail C_Z_alpha_dot / C_m_alpha_dot, Mulder et al. ch. 8), and the change of
  alpha_w through the gust is delayed exactly, like the gust itself: alpha_w* is the wing's
  angle of attack with the wind the *tail* sees (``gust_tail``), which in a frozen field
  (Taylor) is the wind the wing saw tau earlier, so the downwash the wing shed then reaches the
  tail now. The w_dot part is returned separately (F_wdot) and moved to the left-hand side of
  the equations of motion; the wing's own unsteady aerodynamics are neglected, as in the paper;
- fin: side force at its ac from the local sideslip (the paper models symmetric flight only;
  the fin gives the lateral motion weathercock stability and yaw damping);
- fuselage: drag of body, tailplane and fin (C_D0, wing reference area) along the air velocity
  at the fuselage cg, pitching moment C_m0 + C_m_alpha alpha + C_m_q q cbar/(2V) about the
  fuselage cg (the paper refers derivatives to the fuselage cg);
- thrust along x_f through the thrust point;
- lateral-directional terms (:mod:`freewing.aerodynamics.lateral`, which says what is resolved
  and what estimated): the fin's sidewash factor and rudder, the body side force and Munk
  yawing moment, the sweep and wing-body parts of the dihedral effect, and an aileron on each
  wing half (its lift and section-moment change on that half's body, so each half's hinge
  moment changes; antisymmetric deflections give equal and opposite hinge moments that the
  linkage of the halves cancels). All vanish in symmetric flight.

The unsteady reading (:mod:`freewing.aerodynamics.unsteady`, :func:`add_unsteady_aero_forces`)
keeps all of this and lags the circulatory lift of the wing halves, tailplane and fin
(Wagner for the surface's own motion, Küssner for its gust; :func:`_lagged`, with the 3/4-chord
downwash on the wing always) and adds Theodorsen's apparent-mass loads of the wing halves
(:func:`_apparent_mass`); with its lag states at their steady values the loads are the
quasi-steady ones exactly.

Wind (gust) velocities are in geodetic (NED) axes; the air velocity of a point is its inertial
velocity minus the wind. The wing sees ``gust_wing``, tailplane and fin ``gust_tail`` (equal
unless a caller models the travel time of a frozen gust field from wing to tail).
"""

from __future__ import annotations

import math

from numba import njit

from ..aerodynamics.parameters import AERO_INDEX as _AI
from ..aerodynamics.parameters import AERO_PARAMETERS as _AP
from ..aerodynamics.unsteady import KUSSNER_JONES, LAGS_PER_SURFACE, WAGNER_JONES
from ..environment.atmosphere import isa_core
from . import checks as ck
from .eom import at_theta_w, borrow, stack_empty, state_trig

_jit = njit(cache=True)
#: Building blocks of :func:`aero_forces`, inlined into it (see :mod:`freewing.core.eom`).
_inline = njit(cache=True, inline="always")

#: Names of the diagnostic outputs filled by :func:`aero_forces`.
DIAGNOSTICS: tuple[str, ...] = (
    "alpha", "airspeed", "alpha_wing_right", "alpha_wing_left", "dynamic_pressure",
    "downwash", "alpha_tail", "tail_lift", "wing_lift", "density", "beta", "thrust",
    "aileron_hinge_moment_right", "aileron_hinge_moment_left",
)  # fmt: skip
#: Indices of the lateral-directional parameters (:mod:`freewing.aerodynamics.lateral`) in the
#: aerodynamic-parameter vector, and of aileron and rudder in the control vector ctrl.
_B, _DA_CL, _DA_CM, _DA_ARM, _TAU_R, _SIDEWASH, _CYB_B, _CNB_B, _CLB_SWEEP, _CLB_BODY = (
    _AI[k] for k in ("b", "aileron_lift", "aileron_cm", "aileron_arm", "tau_r", "fin_sidewash",
                     "cyb_b", "cnb_b", "clb_sweep", "clb_body"))  # fmt: skip
CTRL_AILERON, CTRL_RUDDER = 9, 10
_CH, _CV = _AI["chord_h"], _AI["chord_v"]
#: Indicial-function constants of the unsteady reading (:mod:`freewing.aerodynamics.unsteady`)
_WA1, _WB1, _WA2, _WB2 = WAGNER_JONES
_KA1, _KB1, _KA2, _KB2, _KA3, _KB3 = KUSSNER_JONES
#: Offsets of the surfaces' lag states in the lag block (LAG_SURFACES order).
LAG_WING_R, LAG_WING_L, LAG_TAIL, LAG_FIN = (LAGS_PER_SURFACE * i for i in range(4))
#: Length of the control vector ctrl of the kernels (:meth:`freewing.model.Inputs.as_array`:
#: elevator, thrust, hinge moment, wing gust u, v, w, tail gust u, v, w, aileron, rudder).
N_CTRL = CTRL_RUDDER + 1
N_DIAG = len(DIAGNOSTICS)
#: Length of the aerodynamic-parameter vector ap.
N_AERO = len(_AP)



@_jit
def geodetic_to_body(phi, theta, psi, vg, vb):
    """vb = R_g^f vg (3-2-1 Euler angles; paper Eq. 14, first block)."""
    # as freewing.core.eom.state_trig, with theta_w (not used) zero
    trig = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
            math.cos(psi), math.sin(psi), 1.0, 0.0)  # fmt: skip
    vb[0], vb[1], vb[2] = _to_body(trig, vg[0], vg[1], vg[2])


@_jit
def _to_body(trig, g0, g1, g2):
    """R_g^f (g0, g1, g2) as a tuple, from the values of :func:`freewing.core.eom.state_trig`."""
    cf, sf, ct, st, cp, sp, _, _ = trig
    return (
        ct * cp * g0 + ct * sp * g1 - st * g2,
        (sf * st * cp - cf * sp) * g0 + (sf * st * sp + cf * cp) * g1 + sf * ct * g2,
        (cf * st * cp + sf * sp) * g0 + (cf * st * sp - sf * cp) * g1 + cf * ct * g2,
    )


@_jit
def _direction(y, x):
    """(sin, cos) of atan2(y, x) without trigonometric functions; (0, 1) for y = x = 0."""
    r = math.sqrt(x * x + y * y)
    if r == 0.0:
        return 0.0, 1.0
    return y / r, x / r


@_inline
def _add_fuselage_point_force(rx, ry, rz, fx, fy, fz, F):
    """F += J_P^T f for a force f (fuselage axes) at point r of the fuselage."""
    F[0] += fx
    F[1] += fy
    F[2] += fz
    F[3] += ry * fz - rz * fy
    F[4] += rz * fx - rx * fz
    F[5] += rx * fy - ry * fx


@_inline
def _wing_half(x, basis, JC, RC, wind, wind_t, ap, rho, lift_factor, flap, arm, F, lag, k0,
               lag_dot, lag_ss, Ma):
    """Loads of one wing half and of its aileron; adds their generalized forces to F and returns
    (alpha_w, d alpha_w/d w, d alpha_w/d theta_w, lift, alpha_w*, aileron hinge moment).
    basis: (cos, sin, cos 2, sin 2) of theta_w; wind, wind_t: the wind at the wing and at the
    tail, fuselage axes; alpha_w* the effective angle of attack with wind_t (for the downwash,
    see the module docstring); lift_factor: compressibility factor of the lift slope (1 =
    incompressible); flap: the half's aileron deflection (rad, trailing edge down positive; 0
    skips the aileron) and arm (m) the flapped strip's centre along the half's y axis from its
    ac (:func:`_aileron_loads`); lift is the half's lift without the aileron's.
    Unsteady reading (lag not empty): the circulatory lift follows the lagged angle
    (:func:`_lagged`, states lag[k0:k0 + 5]) and the apparent-mass loads are added
    (:func:`_apparent_mass`); the 3/4-chord downwash is always used then (Theodorsen)."""
    # J: partial velocities of the ac (wing axes), sum_k JC[k] b_k; columns 7 and 8: its air
    # velocity v and dv/dtheta_w at fixed omega and wind; W: the wing rotation R (wing ->
    # fuselage axes), whose transpose is also J's translation columns (a rigid body's point
    # moves with the fuselage's u, v, w); T: the difference of the air velocity with the tail's
    # wind, R^T (wind - wind_t)
    J = stack_empty(3, 9)
    W = stack_empty(3, 3)
    T = stack_empty(1, 3)[0]
    gusty = wind[0] != 0.0 or wind[1] != 0.0 or wind[2] != 0.0
    gust_differs = wind[0] != wind_t[0] or wind[1] != wind_t[1] or wind[2] != wind_t[2]
    for i in range(3):
        r0, d0 = at_theta_w(RC, 0, i, basis)
        r1, d1 = at_theta_w(RC, 1, i, basis)
        r2, d2 = at_theta_w(RC, 2, i, basis)
        W[0, i], W[1, i], W[2, i] = r0, r1, r2
        J[i, 0], J[i, 1], J[i, 2] = r0, r1, r2
        v = 0.0
        v += r0 * x[7]
        v += r1 * x[8]
        v += r2 * x[9]
        dv = 0.0
        dv += d0 * x[7]
        dv += d1 * x[8]
        dv += d2 * x[9]
        for j in range(3, 7):
            J[i, j], dJ = at_theta_w(JC, i, j, basis)
            v += J[i, j] * x[7 + j]
            dv += dJ * x[7 + j]
        T[i] = 0.0
        if gusty or gust_differs:  # minus R^T wind (wing axes)
            v -= r0 * wind[0]
            dv -= d0 * wind[0]
            T[i] += r0 * (wind[0] - wind_t[0])
            v -= r1 * wind[1]
            dv -= d1 * wind[1]
            T[i] += r1 * (wind[1] - wind_t[1])
            v -= r2 * wind[2]
            dv -= d2 * wind[2]
            T[i] += r2 * (wind[2] - wind_t[2])
        J[i, 7] = v
        J[i, 8] = dv
    v0, v1, v2 = J[0, 7], J[1, 7], J[2, 7]
    vh2 = v0 * v0 + v1 * v1
    V2 = vh2 + v2 * v2
    V = math.sqrt(V2)
    vh = math.sqrt(vh2)
    alpha = math.atan2(v2, vh)
    alpha_q = 0.0  # 3/4-chord angle-of-attack increment (thin-airfoil pitch damping)
    unsteady = lag.shape[0] > 0
    omega_y = 0.0
    if ap[33] != 0.0 or unsteady:
        omega_y = x[13]
        for i in range(3):
            omega_y += W[i, 1] * x[10 + i]
        alpha_q = 0.5 * ap[1] * omega_y / V
    alpha_e = alpha + alpha_q
    if unsteady:  # the lagged circulatory angle; the gust's part is that of the wind
        v0n, v1n, v2n = v0, v1, v2
        if gusty:
            for i in range(3):
                v0n += W[i, 0] * wind[i]
                v1n += W[i, 1] * wind[i]
                v2n += W[i, 2] * wind[i]
        alpha_n = math.atan2(v2n, math.sqrt(v0n * v0n + v1n * v1n))
        alpha_e = _lagged(alpha_e, alpha_n + alpha_q, alpha - alpha_n, lag, k0, V / ap[1],
                          lag_dot, lag_ss)  # fmt: skip
        _apparent_mass(x, J, W, RC, basis, wind, gusty, ap, rho, V, omega_y, F, Ma)
    CL = lift_factor * ap[5] * (alpha_e - ap[6])
    CD = ap[7] + ap[8] * CL * CL
    qS = 0.5 * rho * V2 * 0.5 * ap[0]
    # lift along (v2 v0, v2 v1, -vh^2) / (V vh): perpendicular to v, in the plane of v and the
    # wing normal, pointing to -z_w; drag along -v / V
    k = qS / V
    tan_alpha = v2 / vh
    f_h = k * (CL * tan_alpha - CD)
    f0 = f_h * v0
    f1 = f_h * v1
    f2 = -k * (CL * vh + CD * v2)
    # moment about the ac (wing axes) on the wing body: C_m_ac and the thin-airfoil pitch-rate
    # moment -(pi/4) c omega_y / V = -(pi/2) alpha_q about the wing y axis
    m0 = m2 = 0.0
    m1 = qS * ap[1] * (ap[9] - 0.5 * math.pi * alpha_q)
    hinge = 0.0
    if flap != 0.0:
        a0, a1, a2, am0, am1, am2 = _aileron_loads(ap, qS, k, CL, v0, v1, v2, vh, tan_alpha,
                                                   lift_factor, flap, arm)  # fmt: skip
        hinge = J[0, 6] * a0 + J[1, 6] * a1 + J[2, 6] * a2 + am1
        f0 += a0
        f1 += a1
        f2 += a2
        m0, m1, m2 = am0, m1 + am1, am2
    for j in range(7):
        F[j] += J[0, j] * f0 + J[1, j] * f1 + J[2, j] * f2
    if m0 != 0.0 or m1 != 0.0 or m2 != 0.0:  # J_Omega^T m: rotated to fuselage axes, and e_7
        for i in range(3):
            F[3 + i] += W[i, 0] * m0 + W[i, 1] * m1 + W[i, 2] * m2
        F[6] += m1
    # gradient of alpha with respect to the wing-axis air velocity
    g0 = -tan_alpha * v0 / V2
    g1 = -tan_alpha * v1 / V2
    g2 = vh / V2
    dadw = g0 * J[0, 2] + g1 * J[1, 2] + g2 * J[2, 2]
    dadth = g0 * J[0, 8] + g1 * J[1, 8] + g2 * J[2, 8]
    alpha_t = alpha
    if gust_differs:  # the same air velocity with the tail's wind
        t0, t1, t2 = v0 + T[0], v1 + T[1], v2 + T[2]
        alpha_t = math.atan2(t2, math.sqrt(t0 * t0 + t1 * t1))
    return alpha, dadw, dadth, qS * CL, alpha_t + alpha_q, hinge


@_inline
def _lagged(alpha_qs, alpha_m, alpha_g, lag, k0, v_per_c, lag_dot, lag_ss):
    """The effective angle of the circulatory lift (rad) of the unsteady reading
    (:mod:`freewing.aerodynamics.unsteady`): alpha_qs - sum_i A_i (alpha_m - a_i)
    - sum_j B_j (alpha_g - g_j), with the lagged angles (a_1, a_2, g_1, g_2, g_3) =
    lag[k0:k0 + 5] of the motion's part alpha_m (Wagner, R. T. Jones) and of the gust's part
    alpha_g (Küssner, R. T. Jones). Fills their rates a_i' = (2 V / c) b_i (alpha_m - a_i)
    (and the same with beta_j, alpha_g) into lag_dot and their steady values into lag_ss;
    v_per_c = V / c (1/s). Lags at their steady values give alpha_qs exactly."""
    d1, d2 = alpha_m - lag[k0], alpha_m - lag[k0 + 1]
    e1, e2, e3 = alpha_g - lag[k0 + 2], alpha_g - lag[k0 + 3], alpha_g - lag[k0 + 4]
    rate = 2.0 * v_per_c
    lag_dot[k0] = rate * _WB1 * d1
    lag_dot[k0 + 1] = rate * _WB2 * d2
    lag_dot[k0 + 2] = rate * _KB1 * e1
    lag_dot[k0 + 3] = rate * _KB2 * e2
    lag_dot[k0 + 4] = rate * _KB3 * e3
    lag_ss[k0] = lag_ss[k0 + 1] = alpha_m
    lag_ss[k0 + 2] = lag_ss[k0 + 3] = lag_ss[k0 + 4] = alpha_g
    return alpha_qs - (_WA1 * d1 + _WA2 * d2 + _KA1 * e1 + _KA2 * e2 + _KA3 * e3)


@_inline
def _apparent_mass(x, J, W, RC, basis, wind, gusty, ap, rho, V, omega_y, F, Ma):
    """Theodorsen's non-circulatory loads of one wing half (Bisplinghoff, Ashley & Halfman,
    *Aeroelasticity*, 1955, Eqs. 5-308/5-309, strip-wise with the mean chord c over the half's
    area S/2): the apparent mass m_a = pi rho (c/2)^2 b/2 = (pi/4) rho c S/2 at the mid-chord,
    c/4 behind the ac, with the force -m_a d/dt(v_n) along z_w (v_n the mid-chord's inertial
    normal velocity, wing axes: its time derivative holds Theodorsen's h_ddot + V alpha_dot -
    b a alpha_ddot exactly), and the couple about y_w -I_a omega_y' + (pi/16) rho c^2 (S/2)
    V omega_y with I_a = pi rho (c/2)^4 / 8 b/2; together with the quasi-steady thin-airfoil
    moment -(pi/4) c omega_y / V (q S/2 c) of :func:`_wing_half` these are Theodorsen's
    non-circulatory lift and moment. The terms in the accelerations go into the added mass
    Ma (lower triangle, 7 x 7: m_a j j^T + I_a e e^T with j, e the partial velocities of v_n
    and omega_y); the rest, -m_a j (s d v_n/d theta_w) and the couple, into F. The gust's
    own non-circulatory lift is in Küssner's function."""
    S2, c = 0.5 * ap[0], ap[1]
    m_a = 0.25 * math.pi * rho * c * S2
    I_a = math.pi * rho * c * c * c * S2 / 128.0
    dvn = J[2, 8]  # d v_n / d theta_w of the ac without the wind
    if gusty:
        for i in range(3):
            dvn += at_theta_w(RC, i, 2, basis)[1] * wind[i]
    jw = stack_empty(2, 7)  # partial velocities of v_n (mid-chord) and of omega_y
    j, e = jw[0], jw[1]
    for i in range(7):
        e[i] = 0.0
    e[3], e[4], e[5], e[6] = W[0, 1], W[1, 1], W[2, 1], 1.0
    for i in range(7):
        j[i] = J[2, i] + 0.25 * c * e[i]
    f_n = -m_a * x[13] * dvn
    m_y = math.pi / 16.0 * rho * c * c * S2 * V * omega_y
    for i in range(7):
        F[i] += j[i] * f_n + e[i] * m_y
        for k in range(i + 1):
            Ma[i, k] += m_a * j[i] * j[k] + I_a * e[i] * e[k]


@_inline
def _aileron_loads(ap, qS, k, CL, v0, v1, v2, vh, tan_alpha, lift_factor, flap, arm):
    """Force (wing axes, N) and moment about the ac (wing axes, N m) of one half's aileron,
    deflected ``flap`` rad (trailing edge down positive): the lift change Delta C_L =
    ap[aileron_lift] flap of the half (and the induced-drag change it causes, with the half's
    C_L including the compressibility and thin-airfoil terms) at the flapped strip's spanwise
    centre, ``arm`` m along the half's y axis from its ac, and the section pitching moment
    Delta C_m = ap[aileron_cm] flap on the wing body [Strip, Glauert in
    :mod:`freewing.aerodynamics.lateral`]. The air velocity (v0, v1, v2) (|(v0, v1)| = vh),
    qS = q S/2, k = qS / V and tan_alpha = v2 / vh are the half's, from :func:`_wing_half`;
    lift_factor (the wing's compressibility factor) scales Delta C_L, which is proportional to
    the wing's lift slope."""
    dCL = lift_factor * ap[_DA_CL] * flap
    dCD = ap[8] * (2.0 * CL + dCL) * dCL
    f_h = k * (dCL * tan_alpha - dCD)  # directions as the half's lift and drag
    f0 = f_h * v0
    f1 = f_h * v1
    f2 = -k * (dCL * vh + dCD * v2)
    # moment about the ac of the force at the strip (arm along y_w) and the flap's C_m
    return f0, f1, f2, arm * f2, qS * ap[1] * ap[_DA_CM] * flap, -arm * f0


@_inline
def _compressibility(ap, b2, offset):
    """C_L_alpha(M) / C_L_alpha(M_design) of a surface by the compressible Helmbold-Diederich
    formula (:func:`freewing.aerodynamics.estimation.lift_slope_datcom`), with b2 = beta^2 =
    1 - M^2 and the surface's (A / kappa)^2, tan^2 Lambda_c/2 and denominator at M_design in
    ap[offset:offset + 3]: 2 pi A / (2 + sqrt(4 + (A/kappa)^2 (beta^2 + tan^2)))."""
    return ap[offset + 2] / (2.0 + math.sqrt(4.0 + ap[offset] * (b2 + ap[offset + 1])))


@_jit
def aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag):
    """Add the aerodynamic generalized forces to F (7,) and their w_dot part to F_wdot (7,).

    x: state (14,); ctrl (N_CTRL,): (elevator rad, thrust N, hinge moment N m, wing gust u, v,
    w, tail gust u, v, w, aileron rad, rudder rad) with gusts in m/s, NED axes; JRC/JLC
    (5,3,7): partial velocities of the right/left wing ac; RRC/RLC (5,3,3): wing rotations; ap:
    aerodynamic parameters (:data:`freewing.aerodynamics.parameters.AERO_PARAMETERS`); diag
    (N_DIAG,): diagnostics. Vectors of another length (x, ctrl, ap, F, F_wdot, diag) raise
    :class:`freewing.core.checks.KernelArgumentError` (a ValueError) naming them.
    """
    x, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag = (
        borrow(x), borrow(ctrl), borrow(JRC), borrow(JLC), borrow(RRC), borrow(RLC), borrow(ap),
        borrow(F), borrow(F_wdot), borrow(diag))  # fmt: skip
    if (x.shape[0] != 14 or ctrl.shape[0] != N_CTRL or ap.shape[0] != N_AERO
            or F.shape[0] != 7 or F_wdot.shape[0] != 7 or diag.shape[0] != N_DIAG):
        lengths = (x.shape[0], ctrl.shape[0], ap.shape[0], F.shape[0], F_wdot.shape[0],
                   diag.shape[0])  # fmt: skip
        raise ck.KernelArgumentError(ck.AERO_FORCES, lengths, (14, N_CTRL, N_AERO, 7, 7, N_DIAG))
    add_aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, state_trig(x), F, F_wdot, diag)


@_jit
def add_aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag):
    """:func:`aero_forces` without the checks, with the values of
    :func:`freewing.core.eom.state_trig` given (the full right-hand side shares them with the
    mechanics)."""
    x, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag = (
        borrow(x), borrow(ctrl), borrow(JRC), borrow(JLC), borrow(RRC), borrow(RLC), borrow(ap),
        borrow(F), borrow(F_wdot), borrow(diag))  # fmt: skip
    none = x[:0]  # no lag states: the quasi-steady reading
    _loads(x, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag, none, none, none,
           stack_empty(1, 1))  # fmt: skip


@_jit
def add_unsteady_aero_forces(x, lag, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag,
                             lag_dot, lag_ss, Ma):  # fmt: skip
    """:func:`add_aero_forces` of the unsteady reading: lag (N_LAG,) the lag states
    (:data:`freewing.aerodynamics.unsteady.LAG_STATE_NAMES`), into lag_dot (N_LAG,) their
    rates and lag_ss (N_LAG,) their steady values at this state; the apparent-mass matrix is
    added to the lower triangle of Ma (7, 7) (the caller zeroes it)."""
    x, lag, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag, lag_dot, lag_ss, Ma = (
        borrow(x), borrow(lag), borrow(ctrl), borrow(JRC), borrow(JLC), borrow(RRC),
        borrow(RLC), borrow(ap), borrow(F), borrow(F_wdot), borrow(diag), borrow(lag_dot),
        borrow(lag_ss), borrow(Ma))  # fmt: skip
    _loads(x, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag, lag, lag_dot, lag_ss, Ma)


@_inline
def _loads(x, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag, lag, lag_dot, lag_ss, Ma):
    """The loads of :func:`add_aero_forces`; the unsteady reading if lag is not empty."""
    unsteady = lag.shape[0] > 0
    cw, sw = trig[6], trig[7]
    basis = (cw, sw, cw * cw - sw * sw, 2.0 * sw * cw)
    rho, _, _, sound = isa_core(-x[2])
    wind_w = _to_body(trig, ctrl[3], ctrl[4], ctrl[5])
    wt0, wt1, wt2 = _to_body(trig, ctrl[6], ctrl[7], ctrl[8])
    u, v, w, p, q, r = x[7], x[8], x[9], x[10], x[11], x[12]
    S, cbar = ap[0], ap[1]

    # fuselage: drag and pitching moment at the cg
    va0, va1, va2 = u - wind_w[0], v - wind_w[1], w - wind_w[2]
    V = math.sqrt(va0 * va0 + va1 * va1 + va2 * va2)
    alpha = math.atan2(va2, va0)
    qbar = 0.5 * rho * V * V
    drag = qbar * S * ap[26] / V  # per unit air velocity
    F[0] -= drag * va0
    F[1] -= drag * va1
    F[2] -= drag * va2
    F[4] += qbar * S * cbar * (ap[27] + ap[28] * alpha + ap[29] * q * cbar / (2.0 * V))

    # compressibility factors of wing, tailplane and fin lift slopes
    mach = V / sound
    k_w = k_h = k_v = 1.0
    if ap[34] != 0.0:
        b2 = 1.0 - mach * mach
        if b2 < 0.01:  # the linear theory's limit: hold beta at 0.1 (M = 0.995) and above
            b2 = 0.01
        k_w = _compressibility(ap, b2, 35)
        k_h = _compressibility(ap, b2, 38)
        k_v = _compressibility(ap, b2, 41)

    # wing halves, each with its aileron: positive d_a is the right trailing edge up, the left
    # down (rolls right)
    wind_t = (wt0, wt1, wt2)
    d_a = ctrl[CTRL_AILERON]
    res_r = _wing_half(x, basis, JRC, RRC, wind_w, wind_t, ap, rho, k_w, -d_a, ap[_DA_ARM], F,
                       lag, LAG_WING_R, lag_dot, lag_ss, Ma)  # fmt: skip
    res_l = _wing_half(x, basis, JLC, RLC, wind_w, wind_t, ap, rho, k_w, d_a, -ap[_DA_ARM], F,
                       lag, LAG_WING_L, lag_dot, lag_ss, Ma)  # fmt: skip
    alpha_w = 0.5 * (res_r[4] + res_l[4])
    dadw = 0.5 * (res_r[1] + res_l[1])
    dadth = 0.5 * (res_r[2] + res_l[2])

    # tailplane
    rx, ry, rz = ap[11], ap[12], ap[13]
    vt0 = u + q * rz - r * ry - wt0
    vt1 = v + r * rx - p * rz - wt1
    vt2 = w + p * ry - q * rx - wt2
    Vt2 = vt0 * vt0 + vt1 * vt1 + vt2 * vt2
    alpha_t = math.atan2(vt2, vt0)
    delay = ap[19] / V
    deps = k_w * ap[18]
    eps = deps * (alpha_w - ap[6] - delay * dadth * x[13])
    alpha_h = alpha_t + ap[15] - eps + ap[16] * ctrl[0]
    if unsteady:  # Wagner on all but the tail gust's part (Küssner); downwash as quasi-steady
        alpha_g = alpha_t - math.atan2(vt2 + wt2, vt0 + wt0)
        alpha_h = _lagged(alpha_h, alpha_h - alpha_g, alpha_g, lag, LAG_TAIL,
                          math.sqrt(Vt2) / ap[_CH], lag_dot, lag_ss)  # fmt: skip
    qSa = 0.5 * rho * Vt2 * ap[17] * ap[10] * k_h * ap[14]
    L_t = qSa * alpha_h
    s_t, c_t = _direction(vt2, vt0)  # lift direction (sin alpha_t, 0, -cos alpha_t)
    _add_fuselage_point_force(rx, ry, rz, L_t * s_t, 0.0, -L_t * c_t, F)
    k = qSa * deps * delay * dadw
    _add_fuselage_point_force(rx, ry, rz, k * s_t, 0.0, -k * c_t, F_wdot)

    # fin
    rx, ry, rz = ap[21], ap[22], ap[23]
    vf0 = u + q * rz - r * ry - wt0
    vf1 = v + r * rx - p * rz - wt1
    vf2 = w + p * ry - q * rx - wt2
    Vf2 = vf0 * vf0 + vf1 * vf1 + vf2 * vf2
    beta_f = math.asin(vf1 / math.sqrt(Vf2))
    # lateral: the sidewash factor (1 + d sigma/d beta) on the fin's local sideslip; rudder
    # trailing edge left (positive) is a negative fin angle (side force to +y)
    beta_f = ap[_SIDEWASH] * beta_f - ap[_TAU_R] * ctrl[CTRL_RUDDER]
    if unsteady:  # as the tailplane, with the fin's local sideslip
        n0, n1, n2 = vf0 + wt0, vf1 + wt1, vf2 + wt2
        beta_g = ap[_SIDEWASH] * (math.asin(vf1 / math.sqrt(Vf2))
                                  - math.asin(n1 / math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)))
        beta_f = _lagged(beta_f, beta_f - beta_g, beta_g, lag, LAG_FIN,
                         math.sqrt(Vf2) / ap[_CV], lag_dot, lag_ss)  # fmt: skip
    Y = 0.5 * rho * Vf2 * ap[25] * ap[20] * k_v * ap[24] * beta_f
    s_f, c_f = _direction(vf1, vf0)  # side-force direction (sin beta_xy, -cos beta_xy, 0)
    _add_fuselage_point_force(rx, ry, rz, Y * s_f, -Y * c_f, 0.0, F)

    # lateral-directional terms of freewing.aerodynamics.lateral: body side force and Munk
    # yawing moment, the estimated (sweep, wing-body) parts of the dihedral effect
    beta = math.asin(va1 / V)
    qSb = qbar * S * ap[_B]
    CL_w = (res_r[3] + res_l[3]) / (qbar * S)
    F[1] += qbar * S * ap[_CYB_B] * beta
    F[3] += qSb * (ap[_CLB_SWEEP] * CL_w + ap[_CLB_BODY]) * beta
    F[5] += qSb * ap[_CNB_B] * beta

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
    diag[10] = beta
    diag[12] = res_r[5]
    diag[13] = res_l[5]
