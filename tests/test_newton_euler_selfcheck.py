"""Self-checks of the independent Newton-Euler reference (tests/reference/newton_euler.py).

These tests exercise only the reference formulation (no freewing imports), so that the
reference can itself be trusted when it is used to verify the main implementation.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

try:
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover - depends on how pytest puts tests/ on sys.path
    from tests.reference import newton_euler as ne

M = np.diag([1.0, -1.0, 1.0])


def _inertia_from_points(rng: np.random.Generator, scale: float, n: int = 6) -> np.ndarray:
    """Physically admissible (triangle inequality) inertia with products of inertia."""
    j = np.zeros((3, 3))
    for _ in range(n):
        p = rng.normal(size=3) * scale
        m = rng.uniform(0.5, 1.5)
        j += m * (p @ p * np.eye(3) - np.outer(p, p))
    return j


def make_params(**overrides) -> dict:
    rng = np.random.default_rng(1234)
    params = {
        "m_f": 12.0,
        "J_f": _inertia_from_points(rng, np.array([0.6, 0.2, 0.15])),
        "m_w": 1.7,
        "J_w": _inertia_from_points(rng, np.array([0.1, 0.5, 0.02])) * 0.3,
        "h": np.array([0.15, 0.0, -0.12]),
        "w": np.array([0.04, 0.75, -0.03]),
        "sweep": np.deg2rad(12.0),
        "dihedral": np.deg2rad(6.0),
        "g": 9.80665,
        "damping": 0.0,
    }
    params.update(overrides)
    return params


def random_state(seed: int, scale: float = 1.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.zeros(14)
    x[0:3] = rng.normal(size=3) * 10.0
    x[3:6] = rng.uniform(-0.6, 0.6, size=3)
    x[6] = rng.uniform(-0.3, 0.3)
    x[7:10] = rng.normal(size=3) * 3.0 * scale
    x[10:13] = rng.normal(size=3) * 0.8 * scale
    x[13] = rng.normal() * 0.8 * scale
    return x


def _integrate(params, x0, t_end, **kw):
    def rhs(_t, x):
        return ne.newton_euler_xdot(params, x, **kw)

    return solve_ivp(
        rhs,
        (0.0, t_end),
        x0,
        method="DOP853",
        rtol=1e-11,
        atol=1e-11,
        dense_output=False,
        t_eval=np.linspace(0.0, t_end, 26),
    )


# --------------------------------------------------------------------------------------
def test_frames_and_axes():
    p = make_params()
    for side in ("right", "left"):
        for tw in (-0.4, 0.0, 0.7):
            c = ne.wing_rotation(p, tw, side)
            assert np.allclose(c @ c.T, np.eye(3), atol=1e-14)
            assert np.isclose(np.linalg.det(c), 1.0)
            assert np.allclose(c[:, 1], ne.hinge_axis(p, side), atol=1e-14)
    # left frame is the mirror image of the right one
    for tw in (-0.4, 0.3):
        assert np.allclose(
            ne.wing_rotation(p, tw, "left"), M @ ne.wing_rotation(p, tw, "right") @ M, atol=1e-14
        )
    # no sweep/dihedral: hinge axis is y_f for both halves
    p0 = make_params(sweep=0.0, dihedral=0.0)
    assert np.allclose(ne.hinge_axis(p0, "right"), [0, 1, 0])
    assert np.allclose(ne.hinge_axis(p0, "left"), [0, 1, 0])


def test_vanishing_wing_mass_gives_rigid_fuselage_euler_equations():
    eps = 1e-9
    p = make_params()
    p["m_w"] = eps
    p["J_w"] = p["J_w"] * eps
    for seed in range(5):
        x = random_state(seed)
        xd = ne.newton_euler_xdot(p, x)
        phi, theta, psi = x[3:6]
        vel, om = x[7:10], x[10:13]
        g_f = ne.fuselage_rotation(phi, theta, psi).T @ np.array([0, 0, p["g"]])
        vdot_ref = -np.cross(om, vel) + g_f
        omdot_ref = np.linalg.solve(p["J_f"], -np.cross(om, p["J_f"] @ om))
        assert np.allclose(xd[7:10], vdot_ref, rtol=0, atol=1e-6)
        assert np.allclose(xd[10:13], omdot_ref, rtol=0, atol=1e-6)
        # kinematic rows
        assert np.allclose(xd[0:3], ne.fuselage_rotation(phi, theta, psi) @ vel)
        assert xd[6] == x[13]


def test_energy_conserved_without_damping_or_loads():
    p = make_params()
    x0 = random_state(7)
    e0 = ne.total_energy(p, x0)
    bodies = ne.body_velocities(p, x0)
    ke0 = sum(
        0.5 * b["m"] * b["v"] @ b["v"] + 0.5 * b["om"] @ b["J"] @ b["om"] for b in bodies.values()
    )
    sol = _integrate(p, x0, 5.0)
    assert sol.success
    energies = np.array([ne.total_energy(p, xk) for xk in sol.y.T])
    drift = np.max(np.abs(energies - e0)) / max(abs(e0), ke0)
    assert drift < 1e-8
    # the wing actually moved relative to the fuselage
    assert np.ptp(sol.y[6]) > 0.1


def test_linear_momentum_conserved_in_zero_gravity():
    p = make_params(g=0.0)
    x0 = random_state(11)
    sol = _integrate(p, x0, 3.0)
    assert sol.success
    p0 = ne.linear_momentum_geodetic(p, x0)
    h0 = ne.angular_momentum_geodetic(p, x0)
    for xk in sol.y.T:
        assert np.allclose(
            ne.linear_momentum_geodetic(p, xk), p0, rtol=0, atol=1e-8 * np.linalg.norm(p0)
        )
        assert np.allclose(
            ne.angular_momentum_geodetic(p, xk), h0, rtol=0, atol=1e-8 * np.linalg.norm(h0)
        )


@pytest.mark.parametrize("tau", [4.0, -2.5])
def test_hinge_torque_from_rest_zero_gravity(tau):
    p = make_params(g=0.0)
    x0 = np.zeros(14)
    x0[3:6] = [0.2, -0.1, 0.4]
    x0[6] = 0.1
    xd0 = ne.newton_euler_xdot(p, x0, tau=tau)
    assert np.sign(xd0[13]) == np.sign(tau)
    cg0 = ne.system_cg_geodetic(p, x0)
    sol = _integrate(p, x0, 1.0, tau=tau)
    assert sol.success
    for xk in sol.y.T:
        h = ne.angular_momentum_geodetic(p, xk)
        assert np.linalg.norm(h) < 1e-9
        assert np.allclose(ne.linear_momentum_geodetic(p, xk), 0.0, atol=1e-9)
        assert np.allclose(ne.system_cg_geodetic(p, xk), cg0, atol=1e-9)
    assert np.sign(sol.y[6, -1] - x0[6]) == np.sign(tau)
    # the fuselage counter-rotates: its angular velocity is not zero
    assert np.linalg.norm(sol.y[10:13, -1]) > 1e-3


def test_energy_rate_equals_applied_power():
    p = make_params(damping=0.37)
    loads = {
        "tau": 1.3,
        "point_forces": [
            ("fuselage", np.array([0.3, 0.1, -0.05]), np.array([5.0, -2.0, 3.0])),
            ("right_wing", np.array([0.1, 0.6, 0.0]), np.array([0.5, 1.0, -8.0])),
            ("left_wing", np.array([-0.05, -0.4, 0.02]), np.array([-1.0, 0.3, -4.0])),
        ],
        "body_moments": [
            ("fuselage", np.array([0.2, -0.4, 0.1])),
            ("right_wing", np.array([0.0, 0.7, -0.2])),
            ("left_wing", np.array([0.3, -0.1, 0.5])),
        ],
    }
    for seed in range(4):
        x = random_state(100 + seed)
        xd = ne.newton_euler_xdot(p, x, **loads)
        eps = 1e-6
        de = (ne.total_energy(p, x + eps * xd) - ne.total_energy(p, x - eps * xd)) / (2 * eps)
        power = ne.applied_power(p, x, **loads)
        assert de == pytest.approx(power, rel=1e-6, abs=1e-6)


def test_reactions_satisfy_newton_euler_for_each_wing():
    """Finite-difference the inertial momenta and compare with the solved loads.

    This checks the hand-derived acceleration terms (Coriolis, centripetal, axis rotation)
    against a numerical derivative of the velocity-level kinematics.
    """
    p = make_params(damping=0.2)
    tau = 0.8
    forces = [("right_wing", np.array([0.0, 0.5, 0.0]), np.array([0.0, 0.0, -6.0]))]
    for seed in range(3):
        x = random_state(200 + seed)
        sol = ne.newton_euler_solve(p, x, tau=tau, point_forces=forces)
        xd = ne.newton_euler_xdot(p, x, tau=tau, point_forces=forces)
        rfg = ne.fuselage_rotation(*x[3:6])
        g_f = rfg.T @ np.array([0, 0, p["g"]])
        tau_h = tau - p["damping"] * x[13]
        for side, body, sigma in (("right", "right_wing", 1.0), ("left", "left_wing", -1.0)):
            a_i = ne.hinge_axis(p, side)
            assert abs(sol["M"][side] @ a_i) < 1e-10

            def lin_mom(xx, body=body):
                b = ne.body_velocities(p, xx)[body]
                return ne.fuselage_rotation(*xx[3:6]) @ (b["m"] * b["v"])

            def ang_mom(xx, body=body):
                b = ne.body_velocities(p, xx)[body]
                return ne.fuselage_rotation(*xx[3:6]) @ (b["J"] @ b["om"])

            eps = 1e-6
            dp = (lin_mom(x + eps * xd) - lin_mom(x - eps * xd)) / (2 * eps)
            dh = (ang_mom(x + eps * xd) - ang_mom(x - eps * xd)) / (2 * eps)
            k = ne.wing_kinematics(p, x, side)
            f_ext = np.zeros(3)
            m_ext = np.zeros(3)
            if side == "right":
                c = k["C"]
                f_ext = c @ forces[0][2]
                m_ext = np.cross(c @ (forces[0][1] - p["w"]), f_ext)
            f_tot = p["m_w"] * g_f + f_ext + sol["F"][side]
            m_tot = (
                m_ext
                + np.cross(-k["d"], sol["F"][side])
                + sol["M"][side]
                + (0.5 * tau_h + sigma * sol["T"]) * a_i
            )
            assert np.allclose(dp, rfg @ f_tot, rtol=1e-6, atol=1e-6)
            assert np.allclose(dh, rfg @ m_tot, rtol=1e-6, atol=1e-6)


def _symmetric_state(seed: int) -> np.ndarray:
    x = random_state(seed)
    x[3] = 0.0  # phi: gravity stays in the symmetry plane
    x[8] = 0.0  # v
    x[10] = 0.0  # p
    x[12] = 0.0  # r
    return x


def test_linkage_torque_vanishes_for_symmetric_state_and_loads():
    p = make_params()
    # the fuselage must be mirror-symmetric too (J_xy = J_yz = 0), and h_y = 0
    p["J_f"] = 0.5 * (p["J_f"] + M @ p["J_f"] @ M)
    assert p["h"][1] == 0.0
    pt, f, mom = np.array([0.1, 0.5, 0.01]), np.array([1.0, 0.5, -7.0]), np.array([0.2, 0.3, -0.4])
    sym_loads = {
        "tau": 2.0,
        # mirror images: point and force (polar vectors) -> M v; moment (axial) -> -M m
        "point_forces": [
            ("right_wing", pt, f),
            ("left_wing", M @ pt, M @ f),
            ("fuselage", np.array([0.4, 0.0, 0.1]), np.array([3.0, 0.0, 1.0])),
        ],
        "body_moments": [
            ("right_wing", mom),
            ("left_wing", -M @ mom),
            ("fuselage", np.array([0.0, 1.5, 0.0])),
        ],
    }
    for seed in range(3):
        x = _symmetric_state(300 + seed)
        sol = ne.newton_euler_solve(p, x, **sym_loads)
        assert abs(sol["T"]) < 1e-10
        # the motion stays symmetric
        assert abs(sol["vdot"][1]) < 1e-10
        assert abs(sol["omdot"][0]) < 1e-10 and abs(sol["omdot"][2]) < 1e-10
        # reactions are mirror images (force polar, moment axial)
        assert np.allclose(sol["F"]["left"], M @ sol["F"]["right"], atol=1e-10)
        assert np.allclose(sol["M"]["left"], -M @ sol["M"]["right"], atol=1e-10)

    # ... but NOT in general: a roll rate (asymmetric state), a load on one half only, or an
    # asymmetric fuselage (products of inertia J_xy / J_yz couple pitch into roll/yaw)
    x = _symmetric_state(300)
    x[10] = 0.7
    assert abs(ne.newton_euler_solve(p, x, **sym_loads)["T"]) > 1e-3
    x = _symmetric_state(301)
    one_sided = [("right_wing", pt, f)]
    assert abs(ne.newton_euler_solve(p, x, point_forces=one_sided)["T"]) > 1e-3
    p_asym = make_params()
    assert abs(ne.newton_euler_solve(p_asym, _symmetric_state(300), **sym_loads)["T"]) > 1e-4


def test_composite_rigid_body_matches_locked_system_momenta():
    p = make_params()
    for tw in (-0.3, 0.25):
        m_tot, r_c, j_c = ne.composite_rigid_body(p, tw)
        assert m_tot == pytest.approx(p["m_f"] + 2 * p["m_w"])
        assert np.allclose(j_c, j_c.T)
        assert np.all(np.linalg.eigvalsh(j_c) > 0)
        x = random_state(400)
        x[6], x[13] = tw, 0.0  # hinge not moving: whole system moves rigidly
        rfg = ne.fuselage_rotation(*x[3:6])
        om = x[10:13]
        assert np.allclose(ne.angular_momentum_geodetic(p, x), rfg @ (j_c @ om), atol=1e-12)
        v_c = x[7:10] + np.cross(om, r_c)
        assert np.allclose(ne.linear_momentum_geodetic(p, x), rfg @ (m_tot * v_c), atol=1e-12)
