"""Controllers (paper Table 2): signs, limits, anti-windup, linear form, the damping helper."""

import math

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.trim import trim
from freewing.control import (
    AlphaController,
    NzController,
    hinge_force,
    wing_aerodynamic_damping,
    with_wing_damping,
)
from freewing.control.controllers import pack
from freewing.control.kernels import apply_controls, controller_rates
from freewing.core.aero import N_CTRL
from freewing.core.rhs import G0
from freewing.simulation import simulate

AC = fw.Aircraft.reference()
DE0, M_FF = 0.03, 20.0  # held elevator (rad) and feed-forward hinge moment (N m)
U_OPEN = np.array([DE0, 0.0, M_FF, 0, 0, 0, 0, 0, 0, 0, 0], float)  # Inputs.as_array


def rates(p, z, alpha, n_z):
    """(zdot, ctrl) of the compiled controller laws."""
    ctrl = np.zeros(N_CTRL)
    m_cmd = apply_controls(np.asarray(z, float), U_OPEN, p, ctrl)
    zdot = np.empty(4)
    controller_rates(np.asarray(z, float), alpha, n_z, U_OPEN, m_cmd, p, zdot)
    return zdot, ctrl


@pytest.fixture(scope="module")
def trimmed():
    model = fw.FreeWing(AC)
    return model, trim(model, airspeed=150.0, alpha=0.0)


def test_alpha_sign_positive_elevator_pitches_nose_down():
    p = pack(AC, AlphaController(alpha_ref=0.0), None)
    zdot, ctrl = rates(p, [0.0, DE0, 0.0, 0.0], alpha=0.01, n_z=1.0)
    assert ctrl[0] == DE0  # the plant sees the servo position
    assert zdot[0] == pytest.approx(-0.01)  # int e, e = alpha_ref - alpha
    # command = DE0 - K_P e = DE0 + 0.05 (trailing edge down, nose down); servo moves toward it
    assert zdot[1] == pytest.approx(min(0.05 / 0.005, math.radians(60.0)))
    zdot, _ = rates(p, [0.0, DE0, 0.0, 0.0], alpha=-1e-4, n_z=1.0)
    assert zdot[1] == pytest.approx(-5 * 1e-4 / 0.005)  # below the rate limit: a pure lag


def test_nz_sign_positive_moment_raises_lift():
    p = pack(AC, None, NzController(nz_ref=0.0))
    zdot, ctrl = rates(p, [0.0, 0.0, -0.1, 0.0], alpha=0.0, n_z=-0.1)
    # sensor below the set-point: e = +0.1 g0 > 0, moment above the feed-forward
    assert ctrl[2] == pytest.approx(M_FF + 3.0 * 0.1 * G0)
    assert zdot[3] == pytest.approx(0.1 * G0)
    assert ctrl[0] == DE0  # the alpha loop is off: held elevator
    zdot, _ = rates(p, [0.0, 0.0, 0.2, 0.0], alpha=0.0, n_z=0.5)
    assert zdot[2] == pytest.approx((0.5 - 0.2) / 0.02)  # first-order sensor lag


def test_limits_default_to_aircraft_and_can_be_overridden():
    lim = AC.limits
    assert AlphaController().limits(AC) == pytest.approx(
        (*np.radians(lim.elevator_deg), math.radians(lim.elevator_rate_deg_s)))
    assert NzController().limit(AC) == lim.hinge_moment
    a = AlphaController(elevator_limits=(-0.1, 0.2), rate_limit=0.5)
    assert a.limits(AC) == (-0.1, 0.2, 0.5)
    assert NzController(moment_limit=50.0).limit(AC) == 50.0


def test_elevator_deflection_and_rate_limits():
    a = AlphaController(elevator_limits=(-0.1, 0.1), rate_limit=0.5)
    p = pack(AC, a, None)
    zdot, _ = rates(p, [0.0, 0.1, 0.0, 0.0], alpha=0.5, n_z=1.0)  # command far above 0.1
    assert zdot[1] == 0.0  # servo sits at the deflection limit
    zdot, _ = rates(p, [0.0, -0.1, 0.0, 0.0], alpha=0.5, n_z=1.0)
    assert zdot[1] == 0.5  # rate limited on the way


def test_hinge_moment_saturates():
    p = pack(AC, None, NzController(moment_limit=100.0))
    _, ctrl = rates(p, [0.0, 0.0, 0.0, 50.0], alpha=0.0, n_z=0.0)  # K_I int e = 500 N m
    assert ctrl[2] == 100.0
    _, ctrl = rates(p, [0.0, 0.0, 0.0, -50.0], alpha=0.0, n_z=0.0)
    assert ctrl[2] == -100.0


def test_conditional_anti_windup():
    a = pack(AC, AlphaController(elevator_limits=(-0.1, 0.1)), None)
    # command above the upper limit; an error that drives it further up stops the integrator
    zdot, _ = rates(a, [-1.0, 0.1, 0.0, 0.0], alpha=0.01, n_z=1.0)
    assert zdot[0] == 0.0
    zdot, _ = rates(a, [-1.0, 0.1, 0.0, 0.0], alpha=-0.01, n_z=1.0)  # drives it back: integrate
    assert zdot[0] == pytest.approx(0.01)
    n = pack(AC, None, NzController(moment_limit=100.0))
    zdot, _ = rates(n, [0.0, 0.0, -0.1, 50.0], alpha=0.0, n_z=0.0)  # saturated high, e > 0
    assert zdot[3] == 0.0
    zdot, _ = rates(n, [0.0, 0.0, 0.1, 50.0], alpha=0.0, n_z=0.0)  # e < 0 unwinds
    assert zdot[3] == pytest.approx(-0.1 * G0)


@pytest.mark.parametrize("with_reference", [False, True])
def test_state_space_is_the_linearized_kernel(with_reference):
    """The python-control systems are the Jacobians of the compiled laws (no limits active)."""
    alpha_c, nz_c = AlphaController(alpha_ref=0.01, measurement="air"), NzController(nz_ref=0.2)
    p = pack(AC, alpha_c, nz_c)
    # servo at its command (DE0 - K_P e - K_I int e) so that the rate limit is inactive
    z0, a0, n0, h = np.array([1e-3, DE0 - 5 * 0.01 - 5e-3, 0.3, 0.5]), 0.0, 0.25, 1e-7

    def f(z, a, n, a_ref=0.01, n_ref=0.2):
        q = p.copy()
        q[1], q[9] = a_ref, n_ref
        zdot, ctrl = rates(q, z, a, n)
        return zdot, ctrl

    for ctl, rows, out, inputs in ((alpha_c, [0, 1], 0, ["alpha"]),
                                   (nz_c, [2, 3], 2, ["n_z"])):
        ss = ctl.state_space(with_reference)
        assert ss.output_labels == [["elevator", "hinge_moment"][rows[0] // 2]]
        assert ss.input_labels == inputs + ([inputs[0] + "_ref"] if with_reference else [])
        A = np.empty((2, 2))
        C = np.empty((1, 2))
        for j, k in enumerate(rows):
            dz = np.zeros(4)
            dz[k] = h
            (zp, cp), (zm, cm) = f(z0 + dz, a0, n0), f(z0 - dz, a0, n0)
            A[:, j] = (zp[rows] - zm[rows]) / (2 * h)
            C[0, j] = (cp[out] - cm[out]) / (2 * h)
        np.testing.assert_allclose(ss.A, A, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(ss.C, C, rtol=1e-6, atol=1e-9)
        signal = {"alpha": (h, 0), "n_z": (0, h)}[inputs[0]]
        (zp, _), (zm, _) = (f(z0, a0 + s * signal[0], n0 + s * signal[1]) for s in (1, -1))
        np.testing.assert_allclose(ss.B[:, 0], (zp[rows] - zm[rows]) / (2 * h), rtol=1e-6)
        if with_reference:
            ref = {"alpha": (0.01 + h, 0.2), "n_z": (0.01, 0.2 + h)}[inputs[0]]
            ref_m = {"alpha": (0.01 - h, 0.2), "n_z": (0.01, 0.2 - h)}[inputs[0]]
            (zp, cp), (zm, cm) = f(z0, a0, n0, *ref), f(z0, a0, n0, *ref_m)
            np.testing.assert_allclose(ss.B[:, 1], (zp[rows] - zm[rows]) / (2 * h), rtol=1e-6,
                                       atol=1e-9)
            assert ss.D[0, 1] == pytest.approx((cp[out] - cm[out]) / (2 * h), rel=1e-6, abs=1e-9)


def test_validation():
    with pytest.raises(ValueError, match="servo_tau"):
        AlphaController(servo_tau=0.0)
    with pytest.raises(ValueError, match="elevator_limits"):
        AlphaController(elevator_limits=(0.1, -0.1))
    with pytest.raises(ValueError, match="moment_limit"):
        NzController(moment_limit=-1.0)
    with pytest.raises(ValueError, match="kp"):
        NzController(kp=math.nan)


def test_wing_aerodynamic_damping(trimmed):
    model, tr = trimmed
    c = wing_aerodynamic_damping(model, tr.state, tr.inputs)
    assert c > 0.0  # the wing's aerodynamics damp its rotation
    x = tr.state.copy()
    x[13] = 0.05
    assert hinge_force(model, x, tr.inputs) - hinge_force(model, tr.state, tr.inputs) == \
        pytest.approx(-0.05 * c, rel=1e-3)
    damped = with_wing_damping(model, 20.0, tr.state, tr.inputs)
    assert damped.damping == pytest.approx(model.damping + 20.0 * c)
    with pytest.raises(ValueError):
        with_wing_damping(model, -1.0, tr.state, tr.inputs)
    with pytest.raises(ValueError, match="aerodynamic"):
        hinge_force(fw.FreeWing(AC, aerodynamics=False), tr.state)


def test_each_loop_alone_reaches_its_set_point(trimmed):
    """From level trim: the alpha loop alone holds a new alpha_ref; the n_z loop alone (with
    zero feed-forward) finds the 1 g hinge moment by itself."""
    model, tr = trimmed
    damped = with_wing_damping(model.variant(thrust_cancels_drag=True), 20.0, tr.state, tr.inputs)
    res = simulate(damped, tr.state, 8.0, controllers=[AlphaController(alpha_ref=0.01)],
                   inputs=tr.inputs)
    assert res.end_reason == "completed"
    assert res["alpha"][-1] == pytest.approx(0.01, abs=2e-4)
    res = simulate(damped, tr.state, 8.0, controllers=[NzController(nz_ref=1.0)],
                   inputs=fw.Inputs(elevator=tr.elevator))
    assert res.end_reason == "completed"
    assert res["n_z"][-1] == pytest.approx(1.0, abs=0.01)
    assert res["hinge_moment"][-1] == pytest.approx(tr.hinge_moment, rel=0.1)


def test_paper_gain_with_a_slow_servo_is_unstable(trimmed):
    """K_P = 5 crosses over near 19 rad/s on the reference aircraft: a 0.05 s servo (the
    textbook 20/(s + 20) actuator) destabilises the short period; the default 5 ms does not."""
    model, tr = trimmed
    damped = with_wing_damping(model.variant(thrust_cancels_drag=True), 20.0, tr.state, tr.inputs)
    x0 = tr.state.copy()
    x0[11] = 0.01  # a small pitch-rate disturbance
    slow = simulate(damped, x0, 10.0, controllers=[AlphaController(servo_tau=0.05)],
                    inputs=tr.inputs)
    assert slow.end_reason in ("fuselage-alpha", "wing-alpha", "theta_w")
    fast = simulate(damped, x0, 10.0, controllers=[AlphaController()], inputs=tr.inputs)
    assert fast.end_reason == "completed" and abs(fast["alpha"][-1]) < 1e-4


def test_the_alpha_controller_docstring_states_the_computed_short_periods(trimmed):
    """The short-period eigenvalues the module docstring gives per servo lag are those of the
    linearised closed loop (recomputed here, not typed): 0.05, 0.02, 0.01, 0.005 s, an ideal
    elevator (1e-6 s) and no controller, in that order, to the printed two decimals."""
    import re

    from freewing.analysis.modes import modes
    from freewing.analysis.spectra import closed_loop
    from freewing.control import controllers

    model, tr = trimmed
    lin = fw.linearize(fw.with_wing_damping(model, 20.0, tr.state, tr.inputs), tr)
    stated = [complex(float(a), float(b)) for a, b in
              re.findall(r"([+-]\d+\.\d+) \+- (\d+\.\d+)j", controllers.__doc__)]  # fmt: skip
    computed = []
    for tau in (0.05, 0.02, 0.01, 0.005, 1e-6):
        cl = closed_loop(lin, [fw.AlphaController(servo_tau=tau).state_space()], [], [])
        lam = np.linalg.eigvals(cl.A)
        band = lam[(lam.imag > 10.0) & (lam.imag < 25.0)]  # the short period moved up by K_P
        assert len(band) == 1
        computed.append(complex(band[0]))
    sp = next(m for m in modes(lin) if m.name == "short_period")
    computed.append(complex(sp.eigenvalue_real, sp.eigenvalue_imag))
    assert len(stated) == len(computed)
    for a, b in zip(stated, computed, strict=True):
        assert abs(a.real - b.real) <= 0.006 and abs(a.imag - b.imag) <= 0.006, (a, b)
