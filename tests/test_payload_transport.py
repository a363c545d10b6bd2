"""The specific force at a payload away from the fuselage cg (outputs n_x, n_y, n_z).

Two checks computed here, not in freewing: (1) the cg's specific force plus the rigid-body
transport terms omega_dot x r + omega x (omega x r) (Etkin & Reid, *Dynamics of Flight*,
sec. 4.2); (2) a finite difference of the payload point's inertial velocity in geodetic axes,
R_f^g (V + omega x r), along the state derivative, which uses no transport formula at all.
States: steady turns (all three body rates), pitch accelerations (elevator and hinge-moment
steps from trim) and the reduced-g arc (samples of a simulated zero-g parabola).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.trim import trim
from freewing.core.rhs import G0
from freewing.scenarios import run_scenario

try:
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover
    from tests.reference import newton_euler as ne

#: Payload points (m, fuselage axes from the fuselage cg), every component non-zero.
PAYLOADS = [np.array([2.0, 0.6, -0.4]), np.array([-1.5, -0.8, 0.3])]

#: In g. Achieved (worst over all cases): transport formula 2.2e-16 (round-off), finite
#: difference 3.5e-10 (step 1e-5 s, truncation and round-off); margin ~10x.
TOL_TRANSPORT = 2e-15
TOL_FD = 4e-9


def _specific_force_at_cg(x, xdot, g):
    """a_cg - g (fuselage axes): Vdot + omega x V minus gravity R_f^g^T (0, 0, g)."""
    V, om = x[7:10], x[10:13]
    return xdot[7:10] + np.cross(om, V) - ne.fuselage_rotation(*x[3:6]).T @ [0.0, 0.0, g]


def _transported(x, xdot, r, g):
    om, omdot = x[10:13], xdot[10:13]
    return _specific_force_at_cg(x, xdot, g) + np.cross(omdot, r) + np.cross(om, np.cross(om, r))


def _finite_difference(x, xdot, r, g, h=1e-5):
    """Specific force from d/dt of the geodetic velocity of the point, central difference."""

    def v_geo(xx):
        return ne.fuselage_rotation(*xx[3:6]) @ (xx[7:10] + np.cross(xx[10:13], r))

    a_geo = (v_geo(x + h * xdot) - v_geo(x - h * xdot)) / (2 * h)
    return ne.fuselage_rotation(*x[3:6]).T @ (a_geo - [0.0, 0.0, g])


def _n(outputs):
    """Specific force (m/s^2, fuselage axes) from the load-factor outputs (n_z = -f_z / g0)."""
    return G0 * np.array([outputs["n_x"], outputs["n_y"], -outputs["n_z"]])


@pytest.fixture(scope="module")
def ref():
    return fw.Aircraft.reference()


@pytest.fixture(scope="module")
def level(ref):
    return trim(fw.FreeWing(ref), airspeed=150.0)


def _check(model, x, inputs, r):
    xdot, out = model.variant(payload=r).evaluate(x, inputs)
    xdot_cg, out_cg = model.variant(payload=(0.0, 0.0, 0.0)).evaluate(x, inputs)
    np.testing.assert_array_equal(xdot, xdot_cg)  # the payload point does not change dynamics
    f = _n(out)
    # the cg value itself, from the state derivative
    np.testing.assert_allclose(_n(out_cg) / G0, _specific_force_at_cg(x, xdot, model.g) / G0,
                               rtol=0, atol=TOL_TRANSPORT)  # fmt: skip
    np.testing.assert_allclose(f / G0, _transported(x, xdot, r, model.g) / G0, rtol=0,
                               atol=TOL_TRANSPORT)  # fmt: skip
    np.testing.assert_allclose(f / G0, _finite_difference(x, xdot, r, model.g) / G0, rtol=0,
                               atol=TOL_FD)  # fmt: skip
    # and the transport terms are not negligible here
    assert np.max(np.abs(f - _n(out_cg))) > 5e-3 * G0  # > 1e6 x TOL_FD
    return xdot


@pytest.mark.parametrize("r", PAYLOADS, ids=["fwd-right-up", "aft-left-down"])
@pytest.mark.parametrize("bank_deg", [30.0, -60.0])
def test_steady_turn(ref, level, r, bank_deg):
    """Level turn at bank phi: the fuselage turns at Omega = g tan(phi) / V about the vertical,
    so p, q, r = R_f^g^T (0, 0, Omega) (all non-zero with the pitch attitude)."""
    x = level.state.copy()
    phi = math.radians(bank_deg)
    x[3], x[4] = phi, 0.08
    V = np.linalg.norm(x[7:10])
    x[10:13] = ne.fuselage_rotation(*x[3:6]).T @ [0.0, 0.0, 9.80665 * math.tan(phi) / V]
    xdot = _check(fw.FreeWing(ref), x, level.inputs, r)
    assert np.all(np.abs(x[10:13]) > 1e-3) and abs(xdot[11]) > 0.0


@pytest.mark.parametrize("r", PAYLOADS, ids=["fwd-right-up", "aft-left-down"])
@pytest.mark.parametrize("step", ["elevator", "hinge_moment"])
def test_pitch_acceleration(ref, level, r, step):
    """From trim, an elevator or a hinge-moment step: large q_dot at q = 0, where the
    omega_dot x r term is the whole difference in the pitch plane."""
    u = level.inputs
    inputs = (fw.Inputs(elevator=u.elevator + 0.1, thrust=u.thrust, hinge_moment=u.hinge_moment)
              if step == "elevator" else
              fw.Inputs(elevator=u.elevator, thrust=u.thrust, hinge_moment=3 * u.hinge_moment))
    xdot = _check(fw.FreeWing(ref), level.state, inputs, r)
    # q_dot large enough for omega_dot x r to dominate the difference (achieved on the
    # reference aircraft: 0.42 rad/s^2 for the hinge-moment step, more for the elevator)
    assert abs(xdot[11]) > 0.3  # rad/s^2


@pytest.fixture(scope="module")
def arc():
    """A zero-g parabola flown with the n_z controller measuring at a payload off the cg."""
    return run_scenario("zero-g", control="alpha+nz", t_final=6.0, payload=tuple(PAYLOADS[0]))


def test_reduced_g_arc(arc):
    """Every 10th sample of the simulated arc: the recorded n_x, n_y, n_z at the payload equal
    the cg value plus the transport terms from the recorded states and derivatives."""
    assert arc.end_reason == "completed"
    r = PAYLOADS[0]
    worst = 0.0
    for k in range(0, len(arc.time), 10):
        x, xdot = arc.states[k], arc.state_derivatives[k]
        f = G0 * np.array([arc["n_x"][k], arc["n_y"][k], -arc["n_z"][k]])
        np.testing.assert_allclose(f / G0, _transported(x, xdot, r, 9.80665) / G0, rtol=0,
                                   atol=TOL_TRANSPORT)  # fmt: skip
        np.testing.assert_allclose(f / G0, _finite_difference(x, xdot, r, 9.80665) / G0,
                                   rtol=0, atol=TOL_FD)  # fmt: skip
        worst = max(worst, np.max(np.abs(np.cross(xdot[10:13], r)
                                         + np.cross(x[10:13], np.cross(x[10:13], r)))))
    assert worst > 0.01 * G0  # the arc's pitch motion makes the transport terms count
