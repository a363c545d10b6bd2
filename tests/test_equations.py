"""The generated equations of motion against independent physics.

- an independent Newton-Euler formulation with constraint forces (tests/reference), on random
  states, loads and configurations with non-zero sweep and dihedral, to 1e-10;
- conservation of energy (and of linear momentum without gravity);
- the locked wing against the textbook rigid-body 6-DOF equations of the combined body;
- symmetry: symmetric initial conditions stay symmetric.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from freewing.core import eom
from freewing.equations.parameters import pack_mass_parameters

try:
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover
    from tests.reference import newton_euler as ne


def random_inertia(rng, scale):
    """Inertia tensor of a random point cloud: symmetric, positive definite, triangle-valid."""
    J = np.zeros((3, 3))
    for _ in range(6):
        p = rng.normal(size=3) * scale
        J += rng.uniform(0.5, 1.5) * (p @ p * np.eye(3) - np.outer(p, p))
    return J


def random_params(rng, h_y=0.0):
    return {
        "m_f": rng.uniform(50, 300),
        "J_f": random_inertia(rng, np.array([1.5, 0.3, 0.3])) * 10,
        "m_w": rng.uniform(5, 40),
        "J_w": random_inertia(rng, np.array([0.15, 0.8, 0.03])),
        "h": np.array([rng.uniform(-0.3, 0.3), h_y, rng.uniform(-0.3, 0.3)]),
        "w": rng.uniform(-1, 1, size=3) * np.array([0.3, 1.0, 0.1]),
        "sweep": np.deg2rad(rng.uniform(-30, 30)),
        "dihedral": np.deg2rad(rng.uniform(-15, 15)),
        "g": 9.80665,
        "damping": rng.uniform(0, 5),
    }


def arrays(params):
    mp = pack_mass_parameters(
        params["m_f"], params["J_f"], params["m_w"], params["J_w"], params["h"], params["w"],
        params["sweep"], params["dihedral"], params["g"],
    )  # fmt: skip
    MC, GC, FC = np.empty((5, 7, 7)), np.empty((5, 7, 3)), np.empty((5, 3))
    eom.mass_matrix_coefficients(mp, MC)
    eom.gravity_coefficients(mp, GC)
    eom.first_moment_coefficients(mp, FC)
    return mp, MC, GC, FC


def random_state(rng):
    x = rng.normal(size=14)
    x[:3] *= 100.0
    x[3:7] = rng.uniform(-1.2, 1.2, size=4)
    x[7:10] = rng.normal(size=3) * 30 + np.array([120, 0, 0])
    x[10:14] *= 1.5
    return x


def point_jacobian(mp, theta_w, r, side):
    """3x7 Jacobian of the velocity (wing axes) of a wing point, from generated coefficients."""
    C = np.empty((5, 3, 7))
    fn = (
        eom.right_wing_point_jacobian_coefficients
        if side == "right_wing"
        else eom.left_wing_point_jacobian_coefficients
    )
    fn(mp, np.asarray(r, float), C)
    b, db = np.empty(5), np.empty(5)
    eom.trig_basis(theta_w, b, db)
    return np.tensordot(b, C, axes=1)


def generalized_forces(params, mp, x, tau, point_forces, body_moments):
    """Applied generalized forces by virtual work, from the generated partial velocities."""
    F = np.zeros(7)
    F[6] += tau - params["damping"] * x[13]
    for body, r, f in point_forces:
        if body == "fuselage":
            J = np.hstack([np.eye(3), -ne.skew(np.asarray(r)), np.zeros((3, 1))])
        else:
            J = point_jacobian(mp, x[6], r, body)
        F += J.T @ f
    for body, m in body_moments:
        if body == "fuselage":
            Jw = np.hstack([np.zeros((3, 3)), np.eye(3), np.zeros((3, 1))])
        else:
            side = "right" if body == "right_wing" else "left"
            R = ne.wing_rotation(params, x[6], side)  # wing -> fuselage
            Jw = np.hstack([np.zeros((3, 3)), R.T, np.array([[0.0], [1.0], [0.0]])])
        F += Jw.T @ m
    return F


def random_loads(rng):
    bodies = ("fuselage", "right_wing", "left_wing")
    forces = [(b, rng.normal(size=3), rng.normal(size=3) * 500) for b in bodies]
    moments = [(b, rng.normal(size=3) * 50) for b in bodies]
    return forces, moments


@pytest.mark.parametrize("seed", range(25))
def test_agrees_with_newton_euler(seed):
    rng = np.random.default_rng(seed)
    params = random_params(rng, h_y=0.0 if seed % 2 else rng.uniform(-0.1, 0.1))
    mp, MC, GC, _ = arrays(params)
    x = random_state(rng)
    tau = rng.normal() * 50
    forces, moments = random_loads(rng)
    F = generalized_forces(params, mp, x, tau, forces, moments)
    xdot = np.empty(14)
    eom.state_derivative(x, F, np.zeros(7), MC, GC, False, xdot)
    ref = ne.newton_euler_xdot(params, x, tau, forces, moments)
    scale = np.maximum(np.abs(ref), 1.0)
    np.testing.assert_allclose(xdot / scale, ref / scale, rtol=0, atol=1e-10)


def test_gravity_is_minus_B_gradient_of_potential():
    """F_gravity (virtual work of the weights) = -B dV/dq (Eq. 15), V from the first moment."""
    rng = np.random.default_rng(7)
    params = random_params(rng)
    mp, MC, GC, FC = arrays(params)
    m_tot = params["m_f"] + 2 * params["m_w"]
    x = random_state(rng)
    x[7:] = 0.0
    eps = 1e-6

    def V(q):
        xx = x.copy()
        xx[:7] = q
        return eom.energy(xx, MC, FC, m_tot, params["g"])

    grad = np.array([(V(x[:7] + eps * e) - V(x[:7] - eps * e)) / (2 * eps) for e in np.eye(7)])
    phi, th, psi = x[3:6]
    R_fg = ne.fuselage_rotation(phi, th, psi)
    E = np.array(
        [
            [1, np.sin(phi) * np.tan(th), np.cos(phi) * np.tan(th)],
            [0, np.cos(phi), -np.sin(phi)],
            [0, np.sin(phi) / np.cos(th), np.cos(phi) / np.cos(th)],
        ]
    )
    W = np.zeros((7, 7))  # qdot = W omega, W = B^T
    W[:3, :3], W[3:6, 3:6], W[6, 6] = R_fg, E, 1.0
    b, db = np.empty(5), np.empty(5)
    eom.trig_basis(x[6], b, db)
    n = np.empty(3)
    eom.gravity_direction(phi, th, n)
    Fg = np.tensordot(b, GC, axes=1) @ n
    np.testing.assert_allclose(Fg, -W.T @ grad, rtol=1e-7, atol=1e-6)


def test_energy_matches_reference():
    rng = np.random.default_rng(3)
    params = random_params(rng)
    _, MC, _, FC = arrays(params)
    x = random_state(rng)
    m_tot = params["m_f"] + 2 * params["m_w"]
    assert eom.energy(x, MC, FC, m_tot, params["g"]) == pytest.approx(
        ne.total_energy(params, x), rel=1e-12
    )


def _integrate(params, x0, t_end, locked=False):
    _, MC, GC, _ = arrays(params)
    F = np.zeros(7)

    def f(t, x):
        xdot = np.empty(14)
        eom.state_derivative(x, F, np.zeros(7), MC, GC, locked, xdot)
        return xdot

    return solve_ivp(f, (0, t_end), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=False)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_energy_conserved_20s(seed):
    rng = np.random.default_rng(100 + seed)
    params = random_params(rng)
    params["damping"] = 0.0
    _, MC, _, FC = arrays(params)
    m_tot = params["m_f"] + 2 * params["m_w"]
    x0 = random_state(rng)
    x0[3:6] = [0.3, -0.4, 1.0]
    x0[10:14] = [0.8, -0.6, 0.5, 3.0]  # tumbling fuselage, swinging wing
    sol = _integrate(params, x0, 20.0)
    assert sol.success
    E = [eom.energy(sol.y[:, k], MC, FC, m_tot, params["g"]) for k in range(sol.y.shape[1])]
    E0 = E[0]
    assert np.max(np.abs(np.array(E) - E0)) / abs(E0) < 1e-9
    # the wing really moved relative to the fuselage
    assert np.ptp(sol.y[6]) > 0.5


def test_linear_momentum_conserved_without_gravity():
    rng = np.random.default_rng(11)
    params = random_params(rng)
    params["g"] = 0.0
    params["damping"] = 0.0
    x0 = random_state(rng)
    x0[10:14] = [0.7, -0.5, 0.4, 2.5]
    sol = _integrate(params, x0, 5.0)
    P0 = ne.linear_momentum_geodetic(params, x0)
    P1 = ne.linear_momentum_geodetic(params, sol.y[:, -1])
    np.testing.assert_allclose(P1, P0, rtol=0, atol=1e-9 * np.linalg.norm(P0))


@pytest.mark.parametrize("seed", range(5))
def test_locked_wing_is_textbook_rigid_body(seed):
    """Locked wing: the combined body obeys m (a_cg) = F + m g and
    J_c dOmega/dt + Omega x J_c Omega = M_c about the composite cg (e.g. Stevens & Lewis,
    *Aircraft Control and Simulation*, 3rd ed., Eqs. 1.7-18/19)."""
    rng = np.random.default_rng(50 + seed)
    params = random_params(rng)
    mp, MC, GC, _ = arrays(params)
    x = random_state(rng)
    x[13] = 0.0
    f_ext = rng.normal(size=3) * 300  # force at the fuselage cg, fuselage axes
    m_ext = rng.normal(size=3) * 40  # moment, fuselage axes
    F = generalized_forces(params, mp, x, 0.0, [("fuselage", np.zeros(3), f_ext)],
                           [("fuselage", m_ext)])  # fmt: skip
    xdot = np.empty(14)
    eom.state_derivative(x, F, np.zeros(7), MC, GC, True, xdot)

    m, c, Jc = ne.composite_rigid_body(params, x[6])
    V = x[7:10]
    Om = x[10:13]
    n = np.empty(3)
    eom.gravity_direction(x[3], x[4], n)
    # rotational: about composite cg (gravity gives no moment there); f_ext acts at the fuselage
    # cg, which is at -c from the composite cg
    Mc = m_ext + np.cross(-c, f_ext)
    Omdot = np.linalg.solve(Jc, Mc - np.cross(Om, Jc @ Om))
    # translational: composite cg acceleration
    a_cg = f_ext / m + params["g"] * n
    # fuselage-cg acceleration = a_cg - Omdot x c - Om x (Om x c); Vdot = a - Om x V
    a_f = a_cg - np.cross(Omdot, c) - np.cross(Om, np.cross(Om, c))
    Vdot = a_f - np.cross(Om, V)
    np.testing.assert_allclose(xdot[10:13], Omdot, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(xdot[7:10], Vdot, rtol=1e-10, atol=1e-9)
    assert xdot[6] == 0.0 and xdot[13] == 0.0


@settings(max_examples=30, deadline=None)
@given(
    sweep=st.floats(-40, 40),
    dihedral=st.floats(-20, 20),
    theta=st.floats(-1.2, 1.2),
    theta_w=st.floats(-0.5, 0.5),
    s=st.floats(-3, 3),
    q=st.floats(-1, 1),
    tau=st.floats(-100, 100),
)
def test_symmetric_motion_stays_symmetric(sweep, dihedral, theta, theta_w, s, q, tau):
    rng = np.random.default_rng(0)
    params = random_params(rng)
    params["sweep"], params["dihedral"] = np.deg2rad(sweep), np.deg2rad(dihedral)
    params["J_f"][0, 1] = params["J_f"][1, 0] = 0.0  # a mirror-symmetric fuselage
    params["J_f"][1, 2] = params["J_f"][2, 1] = 0.0
    mp, MC, GC, _ = arrays(params)
    x = np.zeros(14)
    x[4], x[6], x[7], x[9], x[11], x[13] = theta, theta_w, 140.0, 10.0, q, s
    F = np.zeros(7)
    F[0], F[6] = 500.0, tau
    xdot = np.empty(14)
    eom.state_derivative(x, F, np.zeros(7), MC, GC, False, xdot)
    lateral = [1, 3, 5, 8, 10, 12]  # y, phi, psi, v, p, r
    assert np.all(np.abs(xdot[lateral]) < 1e-12 * (1 + np.abs(xdot).max()))
