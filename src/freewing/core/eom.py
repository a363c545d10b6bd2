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

Speed (docs/performance.md): one evaluation takes a few hundred nanoseconds, so the hot path
avoids what costs as much as the arithmetic. The sines and cosines of the state are taken once
per call (:func:`state_trig`); only the lower triangle of M is formed, in the same pass as
M omega and (dM/dtheta_w) omega, skipping its entries that are zero for every theta_w, and dM is
never stored; small vectors are scalars or tuples; the workspace is on the stack
(:func:`stack_empty`), not the heap; the public kernels borrow their array arguments
(:func:`borrow`), so that no atomic reference counting runs per evaluation; and their building
blocks are inlined into them (``inline="always"``). The public functions keep their array
interfaces.

The two intrinsics use Numba internals (its array model and llvmlite IR), fenced: the tested
Numba range is :data:`SUPPORTED_NUMBA` (pyproject.toml declares the same); if the internals
cannot be imported or the intrinsics cannot be built (a probe kernel compiled at import), one
:class:`NumbaCompatibilityError` names the installed Numba and that range. With the
environment variable ``FREEWING_SAFE_KERNELS=1`` the same kernels are built without them (a
heap workspace and reference-counted arrays), at the cost measured in docs/performance.md.
"""

from __future__ import annotations

import math
import os

import numba
import numpy as np
from numba import njit, types

from ..equations import generated as _gen
from ..errors import FreewingError

#: Numba versions these kernels are tested with (also declared in pyproject.toml): the
#: intrinsics below use Numba's internal array model (``numba.np.arrayobj.make_array`` and
#: ``populate_array``, ``numba.core.cgutils``) and llvmlite IR, which Numba may change in
#: any release.
SUPPORTED_NUMBA = ">=0.59,<0.69"
#: Environment variable: "1" builds the same kernels without the intrinsics (heap workspace,
#: reference-counted arrays; slower, see docs/performance.md), e.g. on an untested Numba.
SAFE_KERNELS_ENV = "FREEWING_SAFE_KERNELS"


class NumbaCompatibilityError(FreewingError, ImportError):
    """The installed Numba cannot build freewing's kernel intrinsics."""


def _incompatible(exc: BaseException) -> NumbaCompatibilityError:
    return NumbaCompatibilityError(
        f"freewing's compiled kernels could not be built with Numba {numba.__version__} "
        f"(llvmlite {_llvmlite_version()}): {type(exc).__name__}: {exc}. They use Numba "
        f"internals tested with numba{SUPPORTED_NUMBA}: install a Numba in that range "
        f"(pip install 'numba{SUPPORTED_NUMBA}'), or set {SAFE_KERNELS_ENV}=1 to run the same "
        f"kernels without the intrinsics (slower)")


def _llvmlite_version() -> str:
    try:
        import llvmlite

        return llvmlite.__version__
    except Exception:  # pragma: no cover - llvmlite is a dependency of numba
        return "unknown"


SAFE_KERNELS = os.environ.get(SAFE_KERNELS_ENV, "") == "1"
if not SAFE_KERNELS:
    try:
        from llvmlite import ir
        from numba.core import cgutils
        from numba.extending import intrinsic
        from numba.np.arrayobj import make_array, populate_array
    except (ImportError, AttributeError) as _exc:
        raise _incompatible(_exc) from _exc

_jit = njit(cache=True, fastmath=False)
#: Building blocks of the public kernels, inlined into them by Numba (its inlining, unlike
#: LLVM's, also removes the per-call handling of their array arguments).
_inline = njit(cache=True, fastmath=False, inline="always")

mass_matrix_coefficients = _jit(_gen.mass_matrix_coefficients)
gravity_coefficients = _jit(_gen.gravity_coefficients)
first_moment_coefficients = _jit(_gen.first_moment_coefficients)
right_wing_point_jacobian_coefficients = _jit(_gen.right_wing_point_jacobian_coefficients)
left_wing_point_jacobian_coefficients = _jit(_gen.left_wing_point_jacobian_coefficients)
right_wing_rotation_coefficients = _jit(_gen.right_wing_rotation_coefficients)
left_wing_rotation_coefficients = _jit(_gen.left_wing_rotation_coefficients)


if not SAFE_KERNELS:

    @intrinsic
    def stack_empty(typingctx, rows, cols):
        """An uninitialised float64 C-ordered array of shape (rows, cols), both integer
        literals, on the stack of the calling kernel: no heap allocation and no reference
        counting, which in a kernel of a few hundred nanoseconds cost as much as the arithmetic
        (each ``np.empty`` is a malloc, a free and atomic reference-count updates, and it stops
        Numba from pruning the reference counts of the other arrays). The array lives as long
        as the function that calls this: never return it or store it in something that
        outlives the call."""
        if not (isinstance(rows, types.IntegerLiteral)
                and isinstance(cols, types.IntegerLiteral)):  # fmt: skip
            return None
        n_rows, n_cols = rows.literal_value, cols.literal_value
        array_type = types.Array(types.float64, 2, "C")

        def codegen(context, builder, signature, args):
            intp = context.get_value_type(types.intp)
            data = cgutils.alloca_once(builder, context.get_value_type(types.float64),
                                       size=n_rows * n_cols)  # fmt: skip
            array = make_array(array_type)(context, builder)
            populate_array(
                array, data=data, shape=[ir.Constant(intp, n_rows), ir.Constant(intp, n_cols)],
                strides=[ir.Constant(intp, 8 * n_cols), ir.Constant(intp, 8)],
                itemsize=ir.Constant(intp, 8), meminfo=None,
            )  # fmt: skip
            return array._getvalue()

        return array_type(rows, cols), codegen

    @intrinsic
    def borrow(typingctx, array):
        """The same array (same data, shape and strides) without its owner: Numba does not
        count references to it. A kernel that takes many arrays and inlines others spends more
        time in atomic reference-count updates of them than in arithmetic when Numba cannot
        prune those (large control-flow graphs); the borrowed view has none. Valid while the
        original is alive, i.e. within the call that received it: never return or store it."""
        if not isinstance(array, types.Array):
            return None

        def codegen(context, builder, signature, args):
            view = make_array(array)(context, builder, value=args[0])
            view.meminfo = cgutils.get_null_value(view.meminfo.type)
            view.parent = cgutils.get_null_value(view.parent.type)
            return view._getvalue()

        return array(array), codegen

else:

    @_inline
    def stack_empty(rows, cols):
        """Fallback of the intrinsic: a heap array (np.empty)."""
        return np.empty((rows, cols))

    @_inline
    def borrow(array):
        """Fallback of the intrinsic: the array itself (reference-counted)."""
        return array


@_jit
def _probe_intrinsics(x):
    """A kernel that builds both intrinsics (compiled once at import, then cached)."""
    y = borrow(x)
    w = stack_empty(2, 3)
    w[1, 2] = y[0]
    return w[1, 2]


try:
    _probe_intrinsics(np.zeros(1))
except Exception as _exc:  # a Numba whose internals moved: one clear error
    raise _incompatible(_exc) from _exc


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


@_inline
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


@_inline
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
def state_trig(x):
    """(cos phi, sin phi, cos theta, sin theta, cos psi, sin psi, cos theta_w, sin theta_w) of the
    state x: every trigonometric value one evaluation of the model needs, taken once."""
    return (math.cos(x[3]), math.sin(x[3]), math.cos(x[4]), math.sin(x[4]),
            math.cos(x[5]), math.sin(x[5]), math.cos(x[6]), math.sin(x[6]))  # fmt: skip


@_jit
def at_theta_w(C, i, j, basis):
    """(sum_k C[k, i, j] b_k, sum_k C[k, i, j] db_k/dtheta_w) on b = (1, cos, sin, cos 2, sin 2)
    of theta_w, with basis = (cos, sin, cos 2, sin 2) of theta_w. The second harmonics are
    skipped where zero: the wing rotation enters R, G and the partial velocities once, so they
    have none, and only M does (the pattern is fixed, so the branch predicts perfectly)."""
    cw, sw, c2, s2 = basis
    value = C[0, i, j] + C[1, i, j] * cw + C[2, i, j] * sw
    derivative = C[1, i, j] * -sw + C[2, i, j] * cw
    if C[3, i, j] != 0.0 or C[4, i, j] != 0.0:
        value = value + C[3, i, j] * c2 + C[4, i, j] * s2
        derivative = derivative + C[3, i, j] * (-2.0 * s2) + C[4, i, j] * (2.0 * c2)
    return value, derivative


@_jit
def is_zero(C, i, j):
    """Whether entry (i, j) of the coefficient stack C is zero for every theta_w. Many of M are
    (7 of the 28 in its lower triangle for a general configuration, 13 for the reference
    aircraft); the pattern is the same at every call, so the branch predicts perfectly."""
    return (C[0, i, j] == 0.0 and C[1, i, j] == 0.0 and C[2, i, j] == 0.0 and C[3, i, j] == 0.0
            and C[4, i, j] == 0.0)  # fmt: skip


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
    kinematics_with(x, state_trig(x), qdot)


@_inline
def kinematics_with(x, trig, qdot):
    """:func:`kinematics` with the trigonometric values of :func:`state_trig` given."""
    cf, sf, ct, st, cp, sp, _, _ = trig
    u, v, w, p, q, r = x[7], x[8], x[9], x[10], x[11], x[12]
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
    exactly with the Sherman-Morrison formula (one factorisation; a second solve if F_wdot is
    not zero); MC (5,7,7), GC (5,7,3): coefficient stacks of the mass and gravity matrices;
    locked: wing locked (fixed-wing variant, 6 DOF with s = 0 held: the last row of Eq. 15 is
    the constraint torque and is dropped), wdot[6] = 0 then.
    """
    x, F, F_wdot, MC, GC, wdot = (
        borrow(x), borrow(F), borrow(F_wdot), borrow(MC), borrow(GC), borrow(wdot))  # fmt: skip
    accelerations_with(x, F, F_wdot, MC, GC, locked, state_trig(x), wdot)


@_inline
def _mass_products(MC, x, basis, M, h, dMw):
    """Lower triangle of M(theta_w) into M[:7, :7] (the upper triangle is not written: only the
    lower one is read), h = M omega and dMw = (dM/dtheta_w) omega with omega = x[7:14], in one
    pass over the 28 independent entries. The sums run in the order of a dense matrix-vector
    product (column index ascending)."""
    for i in range(7):
        h[i] = 0.0
        dMw[i] = 0.0
    for i in range(7):
        om_i = x[7 + i]
        for j in range(i + 1):
            if is_zero(MC, i, j):
                M[i, j] = 0.0
                continue
            m, dm = at_theta_w(MC, i, j, basis)
            M[i, j] = m
            om_j = x[7 + j]
            h[i] += m * om_j
            dMw[i] += dm * om_j
            if j < i:  # the symmetric entry (j, i)
                h[j] += m * om_i
                dMw[j] += dm * om_i


@_inline
def accelerations_with(x, F, F_wdot, MC, GC, locked, trig, wdot):
    """:func:`accelerations` with the trigonometric values of :func:`state_trig` given."""
    accelerations_added(x, F, F_wdot, MC, GC, locked, trig, x[:0].reshape((0, 0)), wdot)


@_inline
def accelerations_added(x, F, F_wdot, MC, GC, locked, trig, Ma, wdot):
    """:func:`accelerations_with` with an added (apparent) mass: Ma (7, 7), lower triangle read,
    is added to M (the unsteady aerodynamic reading, :func:`freewing.core.aero.
    add_unsteady_aero_forces`); an empty Ma adds nothing."""
    cf, sf, ct, st, _, _, cw, sw = trig
    basis = (cw, sw, cw * cw - sw * sw, 2.0 * sw * cw)  # cos, sin, cos 2, sin 2 of theta_w
    # workspace: rows 0-6 M (then its Cholesky factor), 7 h = M omega, 8 (dM/dtheta_w) omega
    # (then the gyroscopic vector c), 9 the Sherman-Morrison vector
    ws = stack_empty(10, 7)
    h, c, z = ws[7], ws[8], ws[9]
    _mass_products(MC, x, basis, ws, h, c)
    u, v, w, p, q, r, s = x[7], x[8], x[9], x[10], x[11], x[12], x[13]
    wdMw = 0.0
    for i in range(7):
        wdMw += x[7 + i] * c[i]
    for i in range(7):
        c[i] *= s
    # A (M omega), Eq. (13): [skew(pqr) 0; skew(uvw) skew(pqr); 0]
    c[0] += q * h[2] - r * h[1]
    c[1] += r * h[0] - p * h[2]
    c[2] += p * h[1] - q * h[0]
    c[3] += v * h[2] - w * h[1] + q * h[5] - r * h[4]
    c[4] += w * h[0] - u * h[2] + r * h[3] - p * h[5]
    c[5] += u * h[1] - v * h[0] + p * h[4] - q * h[3]
    c[6] -= 0.5 * wdMw
    n0, n1, n2 = -st, sf * ct, cf * ct  # gravity direction, as gravity_direction
    for i in range(7):  # right-hand side G(theta_w) n + F - c, solved in place
        g = 0.0
        g += at_theta_w(GC, i, 0, basis)[0] * n0
        g += at_theta_w(GC, i, 1, basis)[0] * n1
        g += at_theta_w(GC, i, 2, basis)[0] * n2
        wdot[i] = g + (F[i] - c[i])
    ndof = 6 if locked else 7
    if Ma.shape[0] > 0:
        for i in range(7):
            for j in range(i + 1):
                ws[i, j] += Ma[i, j]
    cholesky_factor(ws, ndof)
    cholesky_solve(ws, wdot, ndof, wdot)
    if _any_nonzero(F_wdot, ndof):  # (M - F_wdot e_3^T) omega_dot = rhs
        cholesky_solve(ws, F_wdot, ndof, z)
        w_dot = wdot[2] / (1.0 - z[2])
        for i in range(ndof):
            wdot[i] += z[i] * w_dot
    if locked:
        wdot[6] = 0.0


@_jit
def _any_nonzero(a, n):
    """Whether any of a[:n] is non-zero."""
    for i in range(n):
        if a[i] != 0.0:
            return True
    return False


@_jit
def state_derivative(x, F, F_wdot, MC, GC, locked, xdot):
    """xdot (14,) = (qdot, omega_dot) for generalized applied forces F + F_wdot w_dot (7,)."""
    state_derivative_with(x, F, F_wdot, MC, GC, locked, state_trig(x), xdot)


@_jit
def state_derivative_with(x, F, F_wdot, MC, GC, locked, trig, xdot):
    """:func:`state_derivative` with the values of :func:`state_trig` given (the full
    right-hand side shares them with the loads)."""
    x, F, F_wdot, MC, GC, xdot = (
        borrow(x), borrow(F), borrow(F_wdot), borrow(MC), borrow(GC), borrow(xdot))  # fmt: skip
    kinematics_with(x, trig, xdot[0:7])
    accelerations_with(x, F, F_wdot, MC, GC, locked, trig, xdot[7:14])
    if locked:
        xdot[6] = 0.0


@_inline
def state_derivative_added(x, F, F_wdot, MC, GC, locked, trig, Ma, xdot):
    """:func:`state_derivative_with` with the added mass Ma (:func:`accelerations_added`)."""
    kinematics_with(x, trig, xdot[0:7])
    accelerations_added(x, F, F_wdot, MC, GC, locked, trig, Ma, xdot[7:14])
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
