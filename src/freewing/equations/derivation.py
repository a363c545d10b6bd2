"""Symbolic derivation of the free-wing equations of motion (SymPy).

Source: "Free-Wing Unmanned Aerial Vehicle as a Microgravity Facility", section II (Eqs. 1-16).
Three rigid bodies (fuselage f, right and left wing halves rw, lw), 7 degrees of freedom,
generalized coordinates q = (x, y, z, phi, theta, psi, theta_w) (Eq. 7) and quasi-velocities
omega = (u, v, w, p, q, r, s) (Eq. 9). Lagrange's equations in quasi-coordinates (Eq. 15)::

    d/dt(dT/domega) + A dT/domega - B dL/dq = F_omega,        qdot = B^T omega     (Eq. 16)

with A of Eq. (13) (7x7; the printed rows with 8 entries are a typesetting error) and B of
Eq. (14) (the printed B is the transpose of the matrix that maps omega to qdot; see
``docs/equations.md``). The kinetic energy is a quadratic form T = 1/2 omega^T M(theta_w) omega
whose matrix depends on the hinge angle only, so Eq. (15) becomes::

    M omega_dot = F_omega + F_gravity - c(omega, theta_w)
    c = (dM/dtheta_w) s omega + A M omega - 1/2 (omega^T dM/dtheta_w omega) e_7

where -B dV/dq is written as the virtual work of each body's weight (``F_gravity``); the test
suite checks that it equals -B dV/dq of the potential energy V(q). Generalized forces of loads
applied to the bodies follow from virtual work with partial velocities (Kane & Levinson,
*Dynamics: Theory and Applications*, 1985, ch. 4): a force F applied at a point P contributes
J_P^T F, where v_P = J_P omega.

Everything that describes a configuration (masses, inertia tensors, hinge position, wing-half
cg, sweep and dihedral) stays symbolic: see :mod:`freewing.equations.parameters`.

Run only by :mod:`freewing.equations.codegen` and the tests; importing :mod:`freewing` never
imports this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .parameters import MASS_PARAMETERS


def rot_x(a_sin, a_cos):
    """Active rotation about x by an angle given by its sine and cosine."""
    return sp.Matrix([[1, 0, 0], [0, a_cos, -a_sin], [0, a_sin, a_cos]])


def rot_y(a_sin, a_cos):
    """Active rotation about y."""
    return sp.Matrix([[a_cos, 0, a_sin], [0, 1, 0], [-a_sin, 0, a_cos]])


def rot_z(a_sin, a_cos):
    """Active rotation about z."""
    return sp.Matrix([[a_cos, -a_sin, 0], [a_sin, a_cos, 0], [0, 0, 1]])


def skew(v):
    """Cross-product matrix: skew(a) @ b = a x b."""
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@dataclass(frozen=True)
class Derivation:
    """The derived quantities, as SymPy expressions.

    Attributes (fuselage axes unless stated):
        params: symbols of the mass-parameter vector, in :data:`MASS_PARAMETERS` order.
        q, omega: generalized coordinates and quasi-velocities (Eqs. 7, 9).
        mass_matrix: M(theta_w), 7x7, so that T = 1/2 omega^T M omega.
        bias: c(omega, theta_w), 7x1 (gyroscopic, centrifugal and Coriolis terms).
        gravity: generalized gravity forces, 7x1, = gravity_matrix @ n_f(phi, theta).
        gravity_matrix: G(theta_w), 7x3, generalized gravity force per unit gravity direction
            n_f (the unit vector of gravity in fuselage axes).
        kinetic, potential: T and V (J).
        A, B: matrices of Eqs. (13) and (14), as the paper defines them.
        point_jacobian: {"rw", "lw"}: 3x7, velocity of a point r (in that wing's axes, from the
            hinge point) expressed in that wing's axes, per unit quasi-velocity.
        point: symbols (r_x, r_y, r_z) of that point.
        wing_rotation: {"rw", "lw"}: R_wing^f (wing-axis components -> fuselage components).
        angular_jacobian: {"f", "rw", "lw"}: 3x7, angular velocity of the body in its own axes.
    """

    params: tuple
    q: tuple
    omega: tuple
    mass_matrix: sp.Matrix
    bias: sp.Matrix
    gravity: sp.Matrix
    gravity_matrix: sp.Matrix
    kinetic: sp.Expr
    potential: sp.Expr
    first_moment: sp.Matrix
    A: sp.Matrix
    B: sp.Matrix
    point_jacobian: dict
    point: tuple
    wing_rotation: dict
    angular_jacobian: dict


def fuselage_to_geodetic(phi, theta, psi):
    """R_f^g for 3-2-1 Euler angles (psi about z, theta about y, phi about x); paper sec. II.C."""
    return (
        rot_z(sp.sin(psi), sp.cos(psi))
        * rot_y(sp.sin(theta), sp.cos(theta))
        * rot_x(sp.sin(phi), sp.cos(phi))
    )


def derive() -> Derivation:
    """Derive the equations of motion of the free-wing aircraft (paper Eqs. 1-16)."""
    P = sp.symbols(MASS_PARAMETERS, real=True)
    p_ = dict(zip(MASS_PARAMETERS, P, strict=True))
    x, y, z, phi, theta, psi, theta_w = sp.symbols("x y z phi theta psi theta_w", real=True)
    u, v, w, p, q, r, s = sp.symbols("u v w p q r s", real=True)
    q_vec = (x, y, z, phi, theta, psi, theta_w)
    om = (u, v, w, p, q, r, s)
    om_m = sp.Matrix(om)

    m_f, m_w, g = p_["m_f"], p_["m_w"], p_["g"]

    def tensor(prefix):
        xx, yy, zz, xy, xz, yz = (p_[f"{prefix}_{k}"] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))
        return sp.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])

    J_f = tensor("Jf")
    J_rw = tensor("Jw")
    mirror = sp.diag(1, -1, 1)
    J_lw = mirror * J_rw * mirror  # mirror image in the x_f-z_f plane
    h = sp.Matrix([p_["h_x"], p_["h_y"], p_["h_z"]])
    w_rw = sp.Matrix([p_["w_x"], p_["w_y"], p_["w_z"]])
    w_lw = mirror * w_rw
    sL, cL, sG, cG = p_["sin_sweep"], p_["cos_sweep"], p_["sin_dihedral"], p_["cos_dihedral"]
    st, ct = sp.sin(theta_w), sp.cos(theta_w)

    # Wing frames by a 3-1-2 rotation (Lambda, Gamma, theta_w) with Eq. (2):
    # Lambda_rw = -Lambda_lw = Lambda, -Gamma_rw = Gamma_lw = Gamma, theta_rw = theta_lw = theta_w.
    R = {
        "rw": rot_z(sL, cL) * rot_x(-sG, cG) * rot_y(st, ct),
        "lw": rot_z(-sL, cL) * rot_x(sG, cG) * rot_y(st, ct),
    }
    wing_cg = {"rw": w_rw, "lw": w_lw}
    wing_J = {"rw": J_rw, "lw": J_lw}

    V_f = sp.Matrix([u, v, w])
    W_f = sp.Matrix([p, q, r])
    e_y = sp.Matrix([0, 1, 0])

    def wing_point_velocity_f(side, r_w):
        """Velocity (fuselage axes) of a point r_w (wing axes, from the hinge point): Eq. (5)."""
        axis = R[side] * e_y  # hinge axis in fuselage axes (independent of theta_w)
        arm = R[side] * r_w
        return V_f + W_f.cross(h + arm) + s * axis.cross(arm)

    def jac(vec):
        return vec.jacobian(om_m)

    # Kinetic energy, T = 1/2 omega^T M omega, assembled from partial velocities.
    Jv_f = jac(V_f)
    Jw_f = jac(W_f)
    M = m_f * Jv_f.T * Jv_f + Jw_f.T * J_f * Jw_f
    Jv_cg, Jw_body = {}, {"f": Jw_f}
    for side in ("rw", "lw"):
        Jv_cg[side] = jac(wing_point_velocity_f(side, wing_cg[side]))
        Jw_body[side] = jac(R[side].T * W_f + s * e_y)  # wing angular velocity, wing axes
        M += m_w * Jv_cg[side].T * Jv_cg[side] + Jw_body[side].T * wing_J[side] * Jw_body[side]
    M = M.applyfunc(sp.expand)
    T = sp.expand((om_m.T * M * om_m)[0] / 2)

    # Eq. (13), corrected to 7x7.
    A = sp.zeros(7, 7)
    A[0:3, 0:3] = skew(W_f)
    A[3:6, 0:3] = skew(V_f)
    A[3:6, 3:6] = skew(W_f)

    # Eq. (14) as printed: B = blockdiag(R_g^f, E^T, 1), with E the Euler-rate matrix
    # (phi_dot, theta_dot, psi_dot) = E (p, q, r). qdot = B^T omega.
    R_fg = fuselage_to_geodetic(phi, theta, psi)
    E = sp.Matrix(
        [
            [1, sp.sin(phi) * sp.tan(theta), sp.cos(phi) * sp.tan(theta)],
            [0, sp.cos(phi), -sp.sin(phi)],
            [0, sp.sin(phi) / sp.cos(theta), sp.cos(phi) / sp.cos(theta)],
        ]
    )
    B = sp.diag(R_fg.T, E.T, sp.Matrix([[1]]))

    dM = M.diff(theta_w)
    c = dM * s * om_m + A * (M * om_m)
    c[6] -= (om_m.T * dM * om_m)[0] / 2
    c = c.applyfunc(sp.expand)

    # Potential energy (NED: V = -g sum m_i z_i) and gravity as virtual work of the weights.
    e3 = sp.Matrix([0, 0, 1])
    n_f = R_fg.T * e3  # gravity direction in fuselage axes
    V = -g * m_f * z
    G = m_f * g * Jv_f.T
    first_moment = sp.zeros(3, 1)
    for side in ("rw", "lw"):
        z_cg = z + (e3.T * R_fg * (h + R[side] * wing_cg[side]))[0]
        V += -g * m_w * z_cg
        G += m_w * g * Jv_cg[side].T
        first_moment += m_w * (h + R[side] * wing_cg[side])
    G = G.applyfunc(sp.expand)

    rx, ry, rz = sp.symbols("r_x r_y r_z", real=True)
    r_pt = sp.Matrix([rx, ry, rz])
    point_jac = {
        side: (R[side].T * jac(wing_point_velocity_f(side, r_pt))).applyfunc(sp.expand)
        for side in ("rw", "lw")
    }

    return Derivation(
        params=tuple(P),
        q=q_vec,
        omega=om,
        mass_matrix=M,
        bias=c,
        gravity=G * n_f,
        gravity_matrix=G,
        kinetic=T,
        potential=V,
        first_moment=first_moment.applyfunc(sp.expand),
        A=A,
        B=B,
        point_jacobian=point_jac,
        point=(rx, ry, rz),
        wing_rotation=R,
        angular_jacobian=Jw_body,
    )


#: The Fourier basis in theta_w used by the generated code: every configuration-dependent
#: matrix above is a trigonometric polynomial of degree <= 2 in theta_w (the wing rotation enters
#: at most twice), so M(theta_w) = sum_k C_k b_k(theta_w) with b = (1, cos, sin, cos 2, sin 2).
TRIG_BASIS = ("1", "cos", "sin", "cos2", "sin2")


def trig_coefficients(expr, theta_w):
    """Coefficients of ``expr`` on :data:`TRIG_BASIS` in ``theta_w`` (exact, by reduction of
    products of sin and cos with the double-angle identities). Raises if ``expr`` is not a
    trigonometric polynomial of degree <= 2 in theta_w."""
    C, S = sp.symbols("_C _S")
    e = sp.expand(sp.sympify(expr).subs({sp.sin(theta_w): S, sp.cos(theta_w): C}))
    if e.has(theta_w):
        raise ValueError(f"not a trigonometric polynomial in {theta_w}: {expr}")
    poly = sp.Poly(e, C, S)
    out = [sp.Integer(0)] * 5
    half = sp.Rational(1, 2)
    table = {
        (0, 0): {0: 1},
        (1, 0): {1: 1},
        (0, 1): {2: 1},
        (2, 0): {0: half, 3: half},
        (0, 2): {0: half, 3: -half},
        (1, 1): {4: half},
    }
    for monom, coeff in poly.terms():
        if monom not in table:
            raise ValueError(f"degree of {expr} in theta_w exceeds 2 (monomial {monom})")
        for k, factor in table[monom].items():
            out[k] += factor * coeff
    return [sp.expand(o) for o in out]
