"""Compiled kernels of the free-wing equations of motion (Numba, plain functions on arrays).

The generated functions of :mod:`freewing.equations.generated` give, once per configuration,
the coefficients of the mass matrix, the gravity matrix and the wings' first mass moment on the
basis b(theta_w) = (1, cos, sin, cos 2, sin 2). Per evaluation this module only forms
M = sum_k C_k b_k and dM/dtheta_w = sum_k C_k b_k', the gyroscopic vector

    c = (dM/dtheta_w) s omega + A (M omega) - 1/2 (omega^T dM/dtheta_w omega) e_7

(paper Eqs. 13 and 15, A corrected to 7x7) and solves M omega_dot = F + F_g - c (Eq. 15) with a
Cholesky factorisation written out for the 7x7 (6x6 locked) symmetric positive-definite matrix:
for a matrix this small the call overhead of LAPACK through ``np.linalg.solve`` is larger than
the factorisation itself. The kinematics are qdot = B^T omega (Eq. 16, with B as printed).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..equations import generated as _gen

_jit = njit(cache=True, fastmath=False)

mass_matrix_coefficients = _jit(_gen.mass_matrix_coefficients)
gravity_coefficients = _jit(_gen.gravity_coefficients)
first_moment_coefficients = _jit(_gen.first_moment_coefficients)
right_wing_point_jacobian_coefficients = _jit(_gen.right_wing_point_jacobian_coefficients)
left_wing_point_jacobian_coefficients = _jit(_gen.left_wing_point_jacobian_coefficients)
right_wing_rotation_coefficients = _jit(_gen.right_wing_rotation_coefficients)
left_wing_rotation_coefficients = _jit(_gen.left_wing_rotation_coefficients)


@_jit
def trig_basis(theta_w, b, db):
    """b = (1, cos, sin, cos 2t, sin 2t) of theta_w and its derivative db = db/dtheta_w."""
    c = math.cos(theta_w)
    s = math.sin(theta_w)
    c2 = c * c - s * s
    s2 = 2.0 * s * c
    b[0] = 1.0
    b[1] = c
    b[2] = s
    b[3] = c2
    b[4] = s2
    db[0] = 0.0
    db[1] = -s
    db[2] = c
    db[3] = -2.0 * s2
    db[4] = 2.0 * c2


@_jit
def combine(coef, b, out):
    """out = sum_k b[k] coef[k] for a coefficient stack coef (5, ...) flattened to 2-D."""
    n = out.shape[0]
    m = out.shape[1]
    for i in range(n):
        for j in range(m):
            acc = 0.0
            for k in range(5):
                acc += coef[k, i, j] * b[k]
            out[i, j] = acc


@_jit
def cholesky_factor(A, n):
    """Overwrite the lower triangle of A[:n,:n] (symmetric positive definite) with its Cholesky
    factor L, A = L L^T (Golub & Van Loan, *Matrix Computations*, Alg. 4.2.1). A matrix that is
    not positive definite gives NaN, which callers detect as a non-finite state."""
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = math.sqrt(d) if d > 0.0 else np.nan
        A[j, j] = d
        for i in range(j + 1, n):
            acc = A[i, j]
            for k in range(j):
                acc -= A[i, k] * A[j, k]
            A[i, j] = acc / d


@_jit
def cholesky_solve(L, rhs, n, x):
    """Solve L L^T x = rhs[:n] with the factor from :func:`cholesky_factor`."""
    for i in range(n):  # forward: L y = rhs
        acc = rhs[i]
        for k in range(i):
            acc -= L[i, k] * x[k]
        x[i] = acc / L[i, i]
    for i in range(n - 1, -1, -1):  # backward: L^T x = y
        acc = x[i]
        for k in range(i + 1, n):
            acc -= L[k, i] * x[k]
        x[i] = acc / L[i, i]


@_jit
def matvec(A, x, out):
    """out = A @ x for small dense A (explicit loops: no BLAS call overhead)."""
    for i in range(A.shape[0]):
        acc = 0.0
        for j in range(A.shape[1]):
            acc += A[i, j] * x[j]
        out[i] = acc


@_jit
def gravity_direction(phi, theta, n):
    """Unit vector of gravity (NED +z_g) in fuselage axes: third row of R_f^g (Eq. 14, R_g^f)."""
    n[0] = -math.sin(theta)
    n[1] = math.sin(phi) * math.cos(theta)
    n[2] = math.cos(phi) * math.cos(theta)


@_jit
def kinematics(x, qdot):
    """qdot = B^T omega (paper Eq. 16): geodetic velocity R_f^g (u, v, w), 3-2-1 Euler rates,
    theta_w_dot = s."""
    phi, theta, psi = x[3], x[4], x[5]
    u, v, w, p, q, r = x[7], x[8], x[9], x[10], x[11], x[12]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    qdot[0] = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    qdot[1] = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    qdot[2] = -st * u + sf * ct * v + cf * ct * w
    qs = q * sf + r * cf
    qdot[3] = p + qs * st / ct
    qdot[4] = q * cf - r * sf
    qdot[5] = qs / ct
    qdot[6] = x[13]


@_jit
def accelerations(x, F, F_wdot, MC, GC, locked, wdot):
    """Quasi-accelerations omega_dot (7,) from Eq. (15): M omega_dot = F + F_wdot w_dot + F_g - c.

    x: state (14,); F: generalized applied forces (7,) in the directions of
    (u, v, w, p, q, r, s) (N, N m); F_wdot (7,): part of the applied forces proportional to
    w_dot (the downwash lag at the tail, an "alpha-dot" term), moved to the left-hand side
    exactly with the Sherman-Morrison formula (one factorisation, two solves); MC (5,7,7),
    GC (5,7,3): coefficient stacks of the mass and gravity matrices; locked: wing locked
    (fixed-wing variant, 6 DOF with s = 0 held: the last row of Eq. 15 is the constraint torque
    and is dropped), wdot[6] = 0 then.
    """
    b = np.empty(5)
    db = np.empty(5)
    trig_basis(x[6], b, db)
    M = np.empty((7, 7))
    dM = np.empty((7, 7))
    combine(MC, b, M)
    combine(MC, db, dM)
    om = x[7:14]
    s = om[6]
    h = np.empty(7)
    dMw = np.empty(7)
    matvec(M, om, h)  # generalized momentum dT/domega
    matvec(dM, om, dMw)
    c = s * dMw
    # A (M omega), Eq. (13): [skew(pqr) 0; skew(uvw) skew(pqr); 0]
    u, v, w, p, q, r = om[0], om[1], om[2], om[3], om[4], om[5]
    c[0] += q * h[2] - r * h[1]
    c[1] += r * h[0] - p * h[2]
    c[2] += p * h[1] - q * h[0]
    c[3] += v * h[2] - w * h[1] + q * h[5] - r * h[4]
    c[4] += w * h[0] - u * h[2] + r * h[3] - p * h[5]
    c[5] += u * h[1] - v * h[0] + p * h[4] - q * h[3]
    wdMw = 0.0
    for i in range(7):
        wdMw += om[i] * dMw[i]
    c[6] -= 0.5 * wdMw
    n = np.empty(3)
    gravity_direction(x[3], x[4], n)
    G = np.empty((7, 3))
    combine(GC, b, G)
    rhs = np.empty(7)
    matvec(G, n, rhs)
    for i in range(7):
        rhs[i] += F[i] - c[i]
    ndof = 6 if locked else 7
    cholesky_factor(M, ndof)
    cholesky_solve(M, rhs, ndof, wdot)
    zvec = np.empty(7)
    cholesky_solve(M, F_wdot, ndof, zvec)
    w_dot = wdot[2] / (1.0 - zvec[2])  # (M - F_wdot e_3^T) omega_dot = rhs
    for i in range(ndof):
        wdot[i] += zvec[i] * w_dot
    if locked:
        wdot[6] = 0.0


@_jit
def state_derivative(x, F, F_wdot, MC, GC, locked, xdot):
    """xdot (14,) = (qdot, omega_dot) for generalized applied forces F + F_wdot w_dot (7,)."""
    kinematics(x, xdot[0:7])
    accelerations(x, F, F_wdot, MC, GC, locked, xdot[7:14])
    if locked:
        xdot[6] = 0.0


@_jit
def mass_matrix(theta_w, MC, M):
    """M(theta_w) (7, 7) from its coefficient stack."""
    b = np.empty(5)
    db = np.empty(5)
    trig_basis(theta_w, b, db)
    combine(MC, b, M)


@_jit
def energy(x, MC, FC, m_tot, g):
    """Kinetic + potential energy (J): T = 1/2 omega^T M omega, V = -g (m_tot z + n_f . S_w)
    with S_w the wings' first mass moment about the fuselage cg (NED, z down)."""
    b = np.empty(5)
    db = np.empty(5)
    trig_basis(x[6], b, db)
    M = np.empty((7, 7))
    combine(MC, b, M)
    om = x[7:14]
    Mw = np.empty(7)
    matvec(M, om, Mw)
    T = 0.5 * (om @ Mw)
    S = np.zeros(3)
    for i in range(3):
        for k in range(5):
            S[i] += FC[k, i] * b[k]
    n = np.empty(3)
    gravity_direction(x[3], x[4], n)
    return T - g * (m_tot * x[2] + n @ S)
