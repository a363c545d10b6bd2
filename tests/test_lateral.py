"""Lateral-directional aerodynamics: symmetric flight unchanged, the aileron linkage, the new
loads through the independent Newton-Euler reference, signs, bad input, linear vs nonlinear."""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from freewing.aerodynamics import lateral as lat
from freewing.analysis.derivatives import aero_loads, stability_derivatives
from freewing.analysis.linearize import linearize
from freewing.analysis.study import free_and_fixed
from freewing.config import Aircraft
from freewing.core import eom
from freewing.environment.atmosphere import isa_density_core
from freewing.errors import ConfigError
from freewing.model import FreeWing, Inputs

try:
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover - depends on how pytest puts tests/ on sys.path
    from tests.reference import newton_euler as ne

NO_LATERAL = {f"lateral.{k}": 0.0 for k in ("body_cy_beta", "body_cn_beta", "wing_cl_beta_sweep",
                                             "wing_cl_beta_body")}  # fmt: skip


@pytest.fixture(scope="module")
def reference():
    ac = Aircraft.reference()
    return ac, free_and_fixed(ac, 150.0)


def test_symmetric_flight_is_unchanged_bit_for_bit(reference):
    """In symmetric flight (v = p = r = phi = psi = 0, no side gust) every lateral term is zero:
    the derivatives with the lateral coefficients and with them set to zero (and no sidewash)
    are identical, not merely close, at random symmetric states with u, w gusts."""
    ac, ((free, t_free), _) = reference
    bare = FreeWing(ac.replace(**NO_LATERAL, **{"lateral.fin_sidewash_factor": 1.0,
                                                "lateral.rudder_effectiveness": 1.0}))
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = t_free.state.copy()
        x[[4, 6]] += rng.uniform(-0.2, 0.2, 2)
        x[[7, 9, 11, 13]] += rng.normal(size=4) * (5.0, 5.0, 0.3, 0.5)
        gust = (rng.normal(), 0.0, rng.normal())
        u = dataclasses.replace(t_free.inputs, gust=gust, gust_tail=(gust[0], 0.0, 0.5))
        assert np.array_equal(free.derivatives(x, u), bare.derivatives(x, u))


def test_linkage_cancels_the_aileron_hinge_moments(reference):
    """Each half's aileron changes its hinge moment (lift behind the hinge, flap moment); the
    two are equal and opposite, so the linked halves feel none to first order: the remainder is
    the symmetric induced-drag increase, second order in the deflection."""
    _, ((free, t_free), _) = reference
    sums = []
    for da in (0.004, 0.008):
        d = free.diagnostics(t_free.state, dataclasses.replace(t_free.inputs, aileron=da))
        right, left = d["aileron_hinge_moment_right"], d["aileron_hinge_moment_left"]
        assert abs(right) > 1000.0 * da  # N m: each half's moment is large ...
        np.testing.assert_allclose(left, -right, rtol=1e-4)  # ... and cancelled by the other
        sums.append(right + left)
        F0, _ = aero_loads(free, t_free.state, t_free.inputs)
        F1, _ = aero_loads(free, t_free.state, dataclasses.replace(t_free.inputs, aileron=da))
        assert abs(F1[6] - F0[6]) == pytest.approx(abs(right + left), rel=1e-9, abs=1e-12)
    assert sums[1] / sums[0] == pytest.approx(4.0, rel=1e-3)  # quadratic remainder


def _ne_params(ac):
    h = ac.hinge
    return {"m_f": ac.fuselage.mass, "J_f": ac.fuselage.inertia_matrix,
            "m_w": ac.wing_half.mass, "J_w": ac.wing_half.inertia_matrix,
            "h": np.array(h.position), "w": np.array(ac.wing_half.cg), "sweep": h.sweep,
            "dihedral": h.dihedral, "g": 9.80665, "damping": 0.0}  # fmt: skip


@pytest.mark.parametrize("seed", range(4))
def test_aileron_loads_agree_with_newton_euler(seed):
    """The aileron's loads (a force at the flapped strip, outboard of the half's ac, and the
    flap's pitching moment on each half) put into the independent Newton-Euler reference as
    point forces and body moments give the same accelerations as the model's generalized
    forces, at random states with sideslip, rates and hinge motion, dihedral and sweep."""
    rng = np.random.default_rng(seed)
    ac = Aircraft.reference().replace(**{"hinge.dihedral_deg": 6.0, "hinge.sweep_deg": 15.0})
    model = FreeWing(ac)
    co = lat.resolve_lateral(ac, model.arrays.coefficients.wing_lift_slope)
    x = np.zeros(14)
    x[3:7] = rng.uniform(-0.3, 0.3, 4)
    x[7:10] = (150.0, *rng.normal(size=2) * 8.0)
    x[10:14] = rng.normal(size=4) * 0.4
    da = 0.05
    F0, _ = aero_loads(model, x)
    F1, _ = aero_loads(model, x, Inputs(aileron=da))
    MC, GC = model.arrays.MC, model.arrays.GC
    xd0, xd1 = np.empty(14), np.empty(14)
    eom.state_derivative(x, np.zeros(7), np.zeros(7), MC, GC, False, xd0)
    eom.state_derivative(x, F1 - F0, np.zeros(7), MC, GC, False, xd1)

    params = _ne_params(ac)
    rho = isa_density_core(-x[2])
    a_w = model.arrays.coefficients.wing_lift_slope
    k_w = model.arrays.coefficients.induced_drag_factor
    forces, moments = [], []
    for side, sign, flap in (("right", 1.0, -da), ("left", -1.0, da)):
        kin = ne.wing_kinematics(params, x, side)
        C = kin["C"]
        p_ac = np.array(ac.wing.ac) * (1.0, sign, 1.0)  # in wing axes from h
        r_ac = C @ p_ac
        v_f = x[7:10] + np.cross(x[10:13], params["h"] + r_ac) + x[13] * np.cross(kin["a"], r_ac)
        v = C.T @ v_f  # air velocity of the ac in wing axes (no wind)
        V, vh = np.linalg.norm(v), math.hypot(v[0], v[1])
        cl = a_w * (math.atan2(v[2], vh) - math.radians(ac.wing.zero_lift_angle_deg))
        dcl = co.aileron_lift * flap
        dcd = k_w * ((cl + dcl) ** 2 - cl**2)
        qS = 0.5 * rho * V**2 * ac.wing.area / 2
        lift_dir = np.array([v[2] * v[0], v[2] * v[1], -vh**2]) / (V * vh)
        f = qS * (dcl * lift_dir - dcd * v / V)
        forces.append((f"{side}_wing", p_ac + (0.0, sign * co.aileron_arm, 0.0), f))
        cm = co.aileron_cm_delta * co.aileron_span_fraction * flap
        moments.append((f"{side}_wing", np.array([0.0, qS * ac.wing.mac * cm, 0.0])))
    ref1 = ne.newton_euler_xdot(params, x, 0.0, forces, moments)
    ref0 = ne.newton_euler_xdot(params, x, 0.0)
    np.testing.assert_allclose(xd1 - xd0, ref1 - ref0, rtol=0,
                               atol=1e-9 * np.abs(ref1 - ref0).max())


def test_control_and_stability_signs(reference):
    """Conventions of :class:`freewing.model.Inputs`: positive aileron rolls right with adverse
    yaw; positive rudder (trailing edge left) pushes the fin to +y and yaws nose left; the high
    fin and sweep give a stable dihedral effect; weathercock stability and damping."""
    _, (_, (fixed, t_fixed)) = reference
    d = stability_derivatives(fixed, t_fixed.state, t_fixed.inputs)
    assert d["C_l_delta_a"] > 0 and d["C_n_delta_a"] < 0
    assert d["C_Y_delta_r"] > 0 and d["C_n_delta_r"] < 0 and d["C_l_delta_r"] > 0
    assert d["C_l_beta"] < 0 and d["C_n_beta"] > 0 and d["C_Y_beta"] < 0
    assert d["C_l_p"] < 0 and d["C_n_r"] < 0 and d["C_l_r"] > 0


def test_fin_and_body_derivatives_match_their_formulas(reference):
    """The fin's C_Y_beta with sidewash, rudder and the body's Munk/DATCOM terms, resolved by
    the model, equal the closed forms (Roskam Part I ch. 4: C_Y_beta_v = -a_v eta (1 + d
    sigma/d beta) S_v/S; C_n_beta_v = -C_Y_beta_v l_v/b) to finite-difference accuracy."""
    ac, (_, (fixed, t_fixed)) = reference
    co = fixed.arrays.coefficients
    lc = lat.resolve_lateral(ac, co.wing_lift_slope)
    with_body = stability_derivatives(fixed, t_fixed.state, t_fixed.inputs)
    bare = FreeWing(ac.replace(**NO_LATERAL)).fixed_wing(t_fixed.state[6])
    no_body = stability_derivatives(bare, t_fixed.state, t_fixed.inputs)
    assert with_body["C_Y_beta"] - no_body["C_Y_beta"] == pytest.approx(lc.body_cy_beta, rel=1e-5)
    assert with_body["C_n_beta"] - no_body["C_n_beta"] == pytest.approx(lc.body_cn_beta, rel=1e-5)
    d = fixed.diagnostics(t_fixed.state, t_fixed.inputs)
    cl_wing = d["wing_lift"] / (d["dynamic_pressure"] * ac.wing.area)
    assert with_body["C_l_beta"] - no_body["C_l_beta"] == pytest.approx(
        lc.wing_cl_beta_sweep * cl_wing + lc.wing_cl_beta_body, rel=1e-4)
    S, b = ac.wing.area, ac.wing.span
    cy_dr = co.fin_lift_slope * ac.fin.dynamic_pressure_ratio * ac.fin.area / S \
        * lc.rudder_effectiveness  # the rudder's angle is not subject to sidewash
    assert no_body["C_Y_delta_r"] == pytest.approx(cy_dr, rel=1e-6)
    l_v, z_v = -ac.fin.position[0], -ac.fin.position[2]
    assert no_body["C_n_delta_r"] == pytest.approx(-cy_dr * l_v / b, rel=1e-6)
    assert no_body["C_l_delta_r"] == pytest.approx(cy_dr * z_v / b, rel=1e-6)
    # the fin's sideslip derivative with sidewash: the model's C_Y_beta less the wing's (bare
    # aircraft without fin: fin area -> tiny)
    finless = FreeWing(ac.replace(**NO_LATERAL, **{"fin.area": 1e-9})).fixed_wing(
        t_fixed.state[6])
    wing_only = stability_derivatives(finless, t_fixed.state, t_fixed.inputs)
    cyb_v = -co.fin_lift_slope * ac.fin.dynamic_pressure_ratio * lc.fin_sidewash_factor \
        * ac.fin.area / S
    assert no_body["C_Y_beta"] - wing_only["C_Y_beta"] == pytest.approx(cyb_v, rel=1e-3)
    assert no_body["C_n_beta"] - wing_only["C_n_beta"] == pytest.approx(-cyb_v * l_v / b,
                                                                         rel=1e-3)


def test_estimates_against_hand_values():
    """Closed forms at known points: thin-airfoil flap (E = 0.25: tau = 0.609, C_m_delta =
    -0.650), Munk body in yaw is minus the pitch moment scaled by cbar/b, sweep term."""
    assert lat.flap_effectiveness(0.25) == pytest.approx(1 - (2 * math.pi / 3
                                                              - math.sqrt(3) / 2) / math.pi)
    assert lat.flap_effectiveness(0.25) == pytest.approx(0.609, abs=1e-3)
    assert lat.flap_cm_delta(0.25) == pytest.approx(-0.5 * math.sqrt(3) / 2 * 1.5)
    from freewing.aerodynamics.estimation import body_cm_alpha_munk

    assert lat.body_cn_beta_munk(4.2, 0.45, 1.9, 3.4) == pytest.approx(
        -body_cm_alpha_munk(4.2, 0.45, 1.9, 0.55) * 0.55 / 3.4)
    assert lat.wing_cl_beta_sweep(0.0, 0.85, 3.4) == 0.0
    assert lat.wing_cl_beta_sweep(math.radians(10), 0.85, 3.4) < 0.0


def test_override_and_unknown_coefficient():
    ac = Aircraft.reference().replace(**{"lateral.body_cn_beta": -0.05})
    co = lat.resolve_lateral(ac, 4.5)
    assert co.body_cn_beta == -0.05 and "body_cn_beta" not in co.estimated
    with pytest.raises(ConfigError, match=r"lateral.*'body_cn_betta'.*known: .*body_cn_beta"):
        Aircraft.reference().replace(**{"lateral.body_cn_betta": -0.05})
    with pytest.raises(ConfigError, match=r"limits\.aileron_deg"):
        Aircraft.reference().replace(**{"limits.aileron_deg": [10.0, -10.0]})


@pytest.mark.parametrize("field", ["aileron", "rudder"])
def test_control_outside_its_limits_is_a_clear_error(reference, field):
    _, ((free, t_free), _) = reference
    lo, hi = getattr(free.aircraft.limits, f"{field}_deg")
    ok = dataclasses.replace(t_free.inputs, **{field: math.radians(hi) * 0.99})
    free.derivatives(t_free.state, ok)
    for bad in (math.radians(hi) * 1.01, math.radians(lo) * 1.01):
        with pytest.raises(ValueError, match=rf"Inputs\.{field} = .*limits\.{field}_deg"):
            free.derivatives(t_free.state, dataclasses.replace(t_free.inputs, **{field: bad}))
    # not a finite number: refused when the Inputs are made (freewing.validation)
    for bad in (float("nan"), "large", True):
        with pytest.raises(ConfigError, match=rf"Inputs\.{field}"):
            dataclasses.replace(t_free.inputs, **{field: bad})


def _nonlinear_step(model, trim, inputs, t):
    x0 = trim.state

    def f(_, x):
        return model.derivatives(x, inputs)

    sol = solve_ivp(f, (0, t[-1]), x0, t_eval=t, rtol=1e-10, atol=1e-10, method="DOP853")
    return sol.y - x0[:, None]


@pytest.mark.parametrize("which", ["free", "fixed"])
@pytest.mark.parametrize("channel", ["aileron", "v_gust"])
def test_small_steps_nonlinear_against_linear(reference, which, channel):
    """A step of aileron (0.03 deg; the bank reaches 3.6 deg in 2 s) or of side wind (0.5 m/s:
    a 0.19 deg sideslip step): the nonlinear and the linear responses of v, p, r, phi over 2 s
    agree within 0.2 % (aileron) and 0.01 % (side wind) of their peaks, and the difference
    grows with the cube of the amplitude (x 9 relative for x 3 amplitude): the lateral
    response is odd in the input by symmetry, so the first nonlinear term is cubic."""
    _, pairs = reference
    model, trim = pairs[0] if which == "free" else pairs[1]
    lin = linearize(model, trim)
    t = np.linspace(0.0, 2.0, 201)
    idx = [lin.state_labels.index(k) for k in ("v", "p", "r", "phi")]
    errors = []
    for amp in ((math.radians(0.03), math.radians(0.09)) if channel == "aileron" else (0.5, 1.5)):
        if channel == "aileron":
            u = dataclasses.replace(trim.inputs, aileron=amp)
        else:
            u = dataclasses.replace(trim.inputs, gust=(0.0, amp, 0.0))
        nl = _nonlinear_step(model, trim, u, t)
        keep = [i for i, n in enumerate(("x", "y", "z", "phi", "theta", "psi", "theta_w", "u",
                                         "v", "w", "p", "q", "r", "s")) if n in lin.state_labels]
        U = np.zeros((lin.ninputs, t.size))
        U[lin.input_labels.index(channel)] = amp
        resp = control.forced_response(control.ss(lin.A, lin.B, np.eye(lin.nstates), 0), t, U)
        li = resp.states
        nl = nl[keep]
        err = max(np.abs(nl[i] - li[i]).max() / np.abs(li[i]).max() for i in idx)
        errors.append(err)
    assert errors[0] < (2e-3 if channel == "aileron" else 1e-4)
    assert errors[1] / errors[0] == pytest.approx(9.0, rel=0.2)
