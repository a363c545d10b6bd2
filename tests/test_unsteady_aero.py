"""The unsteady aerodynamic reading (issue 25; freewing.aerodynamics.unsteady) against the
classical theory, from the compiled loads (freewing.core.aero.add_unsteady_aero_forces):

- harmonic pitch about the hinge and harmonic plunge of the wing against Theodorsen's lift
  and moment (NACA Report 496, 1935; Bisplinghoff, Ashley & Halfman, Eqs. 5-308/5-309) with
  the exact C(k) from Hankel functions (scipy.special), k = 0.01-1;
- a harmonic vertical gust against the Sears function (gust front at the leading edge);
- indicial responses (a step in incidence, a sharp-edged gust) against Wagner's and Küssner's
  functions computed from C(k) and the Sears function by their Fourier integrals
  (phi(s) = 2/pi int_0^inf Re H(k)/k sin(k s) dk, Bisplinghoff et al. sec. 5-7);
- lag states frozen at their steady values give the quasi-steady loads bit for bit; without
  aerodynamics the mechanics are the quasi-steady model's.

The test section: the reference aircraft's wing (no sweep or dihedral) with lift slope 2 pi,
no drag, no C_m_ac, tailplane, fin and body loads off, flying at 60 m/s at sea level. The
linear response at frequency omega comes from central-difference Jacobians of the compiled
loads and lag rates (the loads are smooth; the step 1e-6 gives ~1e-9 relative accuracy):
Q = F_x x + F_l l - Ma omega_dot, l = (i omega - G_l)^-1 G_x x.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import hankel2, j0, j1

import freewing as fw
from freewing.aerodynamics.parameters import AERO_INDEX
from freewing.aerodynamics.unsteady import KUSSNER_JONES, N_LAG, WAGNER_JONES
from freewing.core import aero, eom, rhs

V = 60.0
K = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0])
#: The approximations' known error over k = 0.01-1 (computed in test_known_errors below from
#: the exact functions): max |C_Jones(k) - C(k)| = 0.0145 (R. T. Jones' Wagner approximation),
#: max |S_Jones(k) - S_LE(k)| = 0.0216 (R. T. Jones' Küssner approximation).
C_ERROR, S_ERROR = 0.0146, 0.0217


def theodorsen(k):
    """Theodorsen's function C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)) (NACA Report 496)."""
    h0, h1 = hankel2(0, k), hankel2(1, k)
    return h1 / (h1 + 1j * h0)


def sears_le(k):
    """The Sears function with the gust front at the leading edge: S(k) e^{-ik}, S(k) =
    (J0 - i J1) C + i J1 referred to the mid-chord (Sears 1941; Bisplinghoff et al. 5-7)."""
    return ((j0(k) - 1j * j1(k)) * theodorsen(k) + 1j * j1(k)) * np.exp(-1j * k)


def exponential_transfer(terms, k):
    """The transform of 1 - sum A exp(-b s) (its response to e^{iks}): 1 - sum A ik/(ik + b)."""
    pairs = zip(terms[::2], terms[1::2], strict=True)
    return 1.0 - sum(A * 1j * k / (1j * k + b) for A, b in pairs)


def indicial(transfer, s):
    """The step response of a causal transfer function H(k): 2/pi int_0^inf Re H/k sin ks dk."""
    v, _ = quad(lambda k: transfer(k).real / k, 1e-12, np.inf, weight="sin", wvar=s,
                limlst=200)  # fmt: skip
    return 2.0 / math.pi * v


@pytest.fixture(scope="module")
def section():
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac, aero_model="unsteady")
    ap = model.arrays.ap.copy()
    for name, value in (("CLa_w", 2 * math.pi), ("alpha0_w", 0.0), ("cd0_w", 0.0), ("k_w", 0.0),
                        ("cm_ac", 0.0), ("S_h", 0.0), ("S_v", 0.0), ("cd0_b", 0.0),
                        ("cm0_b", 0.0), ("cma_b", 0.0), ("cmq_b", 0.0), ("cyb_b", 0.0),
                        ("cnb_b", 0.0), ("clb_sweep", 0.0), ("clb_body", 0.0)):  # fmt: skip
        ap[AERO_INDEX[name]] = value
    a = model.arrays
    x0 = np.zeros(14)
    x0[7] = V
    return {"args": (a.JRC, a.JLC, a.RRC, a.RLC, ap), "x0": x0, "ap": ap,
            "c": ap[AERO_INDEX["cbar"]], "S": ap[AERO_INDEX["S"]],
            "hinge_to_ac": ac.wing.ac[0]}  # fmt: skip


def loads(section, x, lag, ctrl):
    """(F, Ma full, lag_dot, lag_ss, diag) of the compiled unsteady loads."""
    F, Fw, diag = np.zeros(7), np.zeros(7), np.zeros(aero.N_DIAG)
    lag_dot, lag_ss, Ma = np.zeros(N_LAG), np.zeros(N_LAG), np.zeros((7, 7))
    aero.add_unsteady_aero_forces(x, lag, ctrl, *section["args"], eom.state_trig(x), F, Fw,
                                  diag, lag_dot, lag_ss, Ma)  # fmt: skip
    return F, Ma + np.tril(Ma, -1).T, lag_dot, lag_ss, diag


def jacobians(section, h=1e-6):
    """d(F, lag_dot)/d(x, lag, wing gust w) at the section's rest state."""
    x0, l0, c0 = section["x0"], np.zeros(N_LAG), np.zeros(aero.N_CTRL)

    def f(z):
        F, _, ld, _, _ = loads(section, z[:14], z[14:14 + N_LAG], np.r_[c0[:5], z[-1], c0[6:]])
        return np.r_[F, ld]

    z0 = np.r_[x0, l0, 0.0]
    J = np.empty((7 + N_LAG, z0.size))
    for i in range(z0.size):
        e = np.zeros_like(z0)
        e[i] = h * max(1.0, abs(z0[i]))
        J[:, i] = (f(z0 + e) - f(z0 - e)) / (2 * e[i])
    return J[:7], J[7:]


@pytest.fixture(scope="module")
def linear(section):
    Fz, Gz = jacobians(section)
    Ma = loads(section, section["x0"], np.zeros(N_LAG), np.zeros(aero.N_CTRL))[1]
    return Fz, Gz, Ma


def response(linear, omega, xhat, wdot_hat, gust_hat=0.0):
    """Complex amplitude of the generalized forces (7,) for x = xhat e^{i omega t}."""
    Fz, Gz, Ma = linear
    n = 14 + N_LAG
    drive = Gz[:, :14] @ xhat + Gz[:, n] * gust_hat
    lhat = np.linalg.solve(1j * omega * np.eye(N_LAG) - Gz[:, 14:n], drive)
    return Fz[:, :14] @ xhat + Fz[:, 14:n] @ lhat + Fz[:, n] * gust_hat - Ma @ wdot_hat


def theodorsen_loads(section, k, C, hdot, alpha):
    """Lift (N, up) and moment about the hinge (N m, nose up) of Theodorsen's theory for the
    plunge rate hdot of the hinge axis (down) and pitch alpha, complex amplitudes of
    e^{i omega t}, strip-wise over span S / c; a: the hinge's position behind the mid-chord in
    semichords."""
    c, S, rho = section["c"], section["S"], 1.225
    b, span = c / 2, S / c
    a = (section["hinge_to_ac"] - c / 4) / b
    om = 2 * V * k / c
    hdd, ad, add = 1j * om * hdot, 1j * om * alpha, -om * om * alpha
    Q = hdot + V * alpha + b * (0.5 - a) * ad
    lift = rho * span * (math.pi * b * b * (hdd + V * ad - b * a * add)
                         + 2 * math.pi * V * b * C * Q)  # fmt: skip
    moment = rho * span * (math.pi * b * b * (b * a * hdd - V * b * (0.5 - a) * ad
                                              - b * b * (0.125 + a * a) * add)
                           + 2 * math.pi * V * b * b * (a + 0.5) * C * Q)  # fmt: skip
    return lift, moment, 2 * math.pi * V * b * span * rho * abs(Q)


def test_known_errors():
    """The approximations' errors stated above, from the exact functions."""
    k = np.logspace(-2, 0, 400)
    c_err = np.abs(exponential_transfer(WAGNER_JONES, k) - theodorsen(k)).max()
    s_err = np.abs(exponential_transfer(KUSSNER_JONES, k) - sears_le(k)).max()
    assert 0.01 < c_err < C_ERROR and 0.01 < s_err < S_ERROR


@pytest.mark.parametrize("motion", ["pitch", "plunge"])
def test_harmonic_motion_against_theodorsen(section, linear, motion):
    c = section["c"]
    for k in K:
        om = 2 * V * k / c
        xhat, wdot = np.zeros(14, complex), np.zeros(7, complex)
        if motion == "pitch":  # theta_w = 1 e^{i omega t} about the hinge
            xhat[6], xhat[13] = 1.0, 1j * om
            wdot[6] = -om * om
            hdot, alpha = 0.0, 1.0
        else:  # fuselage plunge velocity w = 1 m/s e^{i omega t}
            xhat[9] = 1.0
            wdot[2] = 1j * om
            hdot, alpha = 1.0, 0.0
        Q = response(linear, om, xhat, wdot)
        lift, hinge = -Q[2], Q[6]
        approx = theodorsen_loads(section, k, exponential_transfer(WAGNER_JONES, k), hdot, alpha)
        exact = theodorsen_loads(section, k, theodorsen(k), hdot, alpha)
        scale = abs(exact[0]) + exact[2]
        # the compiled model is Theodorsen's theory with Jones' C(k) ...
        assert abs(lift - approx[0]) < 1e-6 * scale, (motion, k)
        assert abs(hinge - approx[1]) < 1e-6 * scale * c, (motion, k)
        # ... so it differs from the exact theory by the approximation's error only
        assert abs(lift - exact[0]) <= abs(exponential_transfer(WAGNER_JONES, k)
                                           - theodorsen(k)) * exact[2] + 1e-6 * scale
        assert abs(lift - exact[0]) <= C_ERROR * exact[2] + 1e-6 * scale


def test_harmonic_gust_against_sears(section, linear):
    c, S, rho = section["c"], section["S"], 1.225
    for k in K:
        om = 2 * V * k / c
        Q = response(linear, om, np.zeros(14), np.zeros(7), gust_hat=1.0)  # w_g = 1 m/s down
        quasi_steady = -rho * V * math.pi * S  # dL/dw_g: 1/2 rho V^2 S 2 pi (-1/V)
        ratio = -Q[2] / quasi_steady
        assert abs(ratio - exponential_transfer(KUSSNER_JONES, k)) < 1e-6, k
        assert abs(ratio - sears_le(k)) < S_ERROR, k
    assert abs(Q[6]) > 0  # the gust lift acts at the ac, behind the hinge


def _step_lift(section, what, s_values):
    """Circulatory lift after a step (incidence by a plunge velocity, or a sharp-edged gust)
    at s = 0, lags at rest before, over the steady lift: the compiled lag rates integrated
    exactly (they are linear in the lag states: matrix exponential)."""
    from scipy.linalg import expm

    c = section["c"]
    x, ctrl = section["x0"].copy(), np.zeros(aero.N_CTRL)
    if what == "incidence":
        x[9] = 0.6  # 0.01 rad
    else:
        ctrl[5] = -0.6  # an up-gust of 0.01 rad
    lag0 = np.zeros(N_LAG)
    _, _, ld0, lss, d0 = loads(section, x, lag0, ctrl)
    G = np.empty((N_LAG, N_LAG))
    for i in range(N_LAG):
        e = np.zeros(N_LAG)
        e[i] = 1e-6
        G[:, i] = (loads(section, x, e, ctrl)[2] - loads(section, x, -e, ctrl)[2]) / 2e-6
    steady = loads(section, x, lss, ctrl)[4][8]
    out = []
    for s in s_values:
        t = s * c / (2 * math.hypot(V, 0.6))  # semichord time at the airspeed after the step
        lag = lss + expm(G * t) @ (lag0 - lss)
        out.append(loads(section, x, lag, ctrl)[4][8] / steady)
    return np.array(out)


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_indicial_responses_against_wagner_and_kussner(section):
    s = np.array([0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0])
    wagner = _step_lift(section, "incidence", s)
    kussner = _step_lift(section, "gust", s)
    a1, b1, a2, b2 = WAGNER_JONES
    np.testing.assert_allclose(wagner, 1 - a1 * np.exp(-b1 * s) - a2 * np.exp(-b2 * s),
                               atol=1e-7)  # fmt: skip
    B = KUSSNER_JONES
    np.testing.assert_allclose(kussner, 1 - sum(B[i] * np.exp(-B[i + 1] * s) for i in (0, 2, 4)),
                               atol=1e-7)  # fmt: skip
    # against the exact functions from their Fourier integrals: Wagner phi(0) = 1/2 and
    # Jones' fit within 0.01 for s >= 0.5; Küssner within 0.08 (its psi(0) is 0.08, not 0)
    # and 0.02 beyond s = 2
    exact_w = [0.5] + [indicial(theodorsen, v) for v in s[1:]]
    exact_k = [0.0] + [indicial(sears_le, v) for v in s[1:]]
    assert abs(wagner[0] - 0.5) < 1e-7
    assert np.max(np.abs(wagner - exact_w)[1:]) < 0.01
    assert np.max(np.abs(kussner - exact_k)) < 0.081
    assert np.max(np.abs(kussner - exact_k)[s >= 2]) < 0.02


def _random_states(n, seed=3):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        x = np.zeros(14)
        x[2] = -rng.uniform(0, 5000)
        x[3:6] = rng.uniform(-0.5, 0.5, 3)
        x[6] = rng.uniform(-0.2, 0.2)
        x[7:10] = rng.uniform(40, 150) * np.array([1, rng.uniform(-0.2, 0.2),
                                                     rng.uniform(-0.2, 0.2)])  # fmt: skip
        x[10:14] = rng.normal(size=4) * 0.5
        ctrl = np.zeros(aero.N_CTRL)
        ctrl[0], ctrl[3:9] = rng.uniform(-0.1, 0.1), rng.normal(size=6) * 3
        yield x, ctrl


def test_frozen_lags_give_quasi_steady_loads_bit_for_bit():
    """Lags at their steady values: the quasi-steady model's circulatory loads exactly (the
    reading always uses the 3/4-chord downwash, so against the thin-airfoil quasi-steady
    model); in symmetric flight without hinge rate or pitch rate (no apparent-mass terms) also
    every generalized force."""
    ac = fw.Aircraft.reference()
    ac = ac.model_copy(update={"aerodynamic_model": ac.aerodynamic_model.model_copy(
        update={"wing_pitch_damping": "thin-airfoil"})})  # fmt: skip
    qs, us = fw.FreeWing(ac), fw.FreeWing(ac, aero_model="unsteady")
    a = qs.arrays
    args = (a.JRC, a.JLC, a.RRC, a.RLC, a.ap)
    for x, ctrl in _random_states(20):
        F, Fw, diag = np.zeros(7), np.zeros(7), np.zeros(aero.N_DIAG)
        aero.aero_forces(x, ctrl, *args, F, Fw, diag)
        lag = us.with_steady_lags(x, fw.Inputs(elevator=ctrl[0], gust=tuple(ctrl[3:6]),
                                               gust_tail=tuple(ctrl[6:9])))[14:]  # fmt: skip
        Fu, Fwu, du = np.zeros(7), np.zeros(7), np.zeros(aero.N_DIAG)
        ld, ls, Ma = np.zeros(N_LAG), np.zeros(N_LAG), np.zeros((7, 7))
        aero.add_unsteady_aero_forces(x, lag, ctrl, *args, eom.state_trig(x), Fu, Fwu, du, ld,
                                      ls, Ma)  # fmt: skip
        assert np.array_equal(du, diag) and np.array_equal(Fwu, Fw)
        assert np.array_equal(ls, lag) and not np.any(ld)
        symmetric = x.copy()
        symmetric[[1, 3, 5, 8, 10, 11, 12, 13]] = 0.0
        c = ctrl.copy()
        c[[4, 7]] = 0.0
        F, Fu = np.zeros(7), np.zeros(7)
        aero.aero_forces(symmetric, c, *args, F, Fw, diag)
        lag = us.with_steady_lags(symmetric, fw.Inputs(elevator=c[0], gust=tuple(c[3:6]),
                                                       gust_tail=tuple(c[6:9])))[14:]
        aero.add_unsteady_aero_forces(symmetric, lag, c, *args, eom.state_trig(symmetric), Fu,
                                      Fwu, du, ld, ls, Ma)  # fmt: skip
        assert np.array_equal(Fu, F)


def test_trim_is_the_quasi_steady_trim():
    """Level flight: the unsteady model trims where the paper's does, lags at rest."""
    ac = fw.Aircraft.reference()
    t_qs = fw.trim(fw.FreeWing(ac))
    model = fw.FreeWing(ac, aero_model="unsteady")
    t_us = fw.trim(model)
    assert model.n_states == 14 + N_LAG == len(t_us.state)
    np.testing.assert_allclose(t_us.state[:14], t_qs.state, rtol=0, atol=1e-12)
    assert not np.any(model.derivatives(t_us.state, t_us.inputs)[14:])
    lin = fw.linearize(model, t_us)
    assert lin.nstates == model.n_states and tuple(lin.state_labels) == model.state_names
    names = [m.name for m in fw.modes(lin)]
    assert "wing" in names and "short_period" in names and names.count("aero_lag") >= 8


def test_mechanics_unchanged_without_aerodynamics():
    """Aerodynamics off: the plant's derivatives are the quasi-steady model's bit for bit,
    the lag states at rest, and energy is conserved (no hinge damping)."""
    ac = fw.Aircraft.reference()
    qs = fw.FreeWing(ac, aerodynamics=False, damping=0.0)
    us = fw.FreeWing(ac, aerodynamics=False, damping=0.0, aero_model="unsteady")
    for x, _ in _random_states(10, seed=5):
        inputs = fw.Inputs(thrust=0.0, hinge_moment=0.0)
        full = np.r_[x, np.random.default_rng(1).normal(size=N_LAG) * 0.01]
        d_us = us.derivatives(full, inputs)
        assert np.array_equal(d_us[:14], qs.derivatives(x, inputs)) and not np.any(d_us[14:])
    x0 = np.r_[_first(_random_states(1, seed=7)), np.zeros(N_LAG)]
    res = fw.simulate(us, x0, 2.0, dt=0.01, rtol=1e-10)
    e = [us.energy(np.r_[s, np.zeros(N_LAG)]) for s in res.states]
    assert np.ptp(e) < 1e-6 * max(abs(e[0]), 1.0)


def _first(gen):
    return next(gen)[0]


def test_invalid_aero_model_is_named():
    with pytest.raises(fw.ConfigError, match="aero_model"):
        fw.FreeWing(fw.Aircraft.reference(), aero_model="theodorsen")


def test_rhs_unsteady_checks_lengths():
    model = fw.FreeWing(fw.Aircraft.reference(), aero_model="unsteady")
    with pytest.raises(ValueError, match="lag has length"):
        rhs.free_wing_rhs_unsteady(np.zeros(14), np.zeros(3), np.zeros(aero.N_CTRL),
                                   *model.arrays.rhs_args(), 0.0, True, False, 0, np.zeros(14),
                                   np.zeros(N_LAG), np.zeros(N_LAG), np.zeros(aero.N_DIAG))
