"""Dryden turbulence: spectra, shaping filters, exact discretisation, sampling, kernels."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, signal, stats
from scipy.linalg import expm, solve_continuous_lyapunov

from freewing.environment.turbulence import (
    COMPONENTS,
    Dryden,
    DrydenKernelArrays,
    dryden_blocks_core,
    dryden_ned_core,
    dryden_record,
    dryden_sample_core,
    dryden_step_core,
    is_block_diagonal,
)
from freewing.errors import ConfigError
from freewing.simulation.simulate import dryden_ned

CASES = [
    {},  # the paper's case: L = 300 m, sigma = 1 m/s, V = 150 m/s
    {"length_scale": 50.0, "sigma": 2.5, "airspeed": 12.0},
    {"length_scale": 1000.0, "airspeed": 40.0, "L_w": 80.0, "sigma_u": 3.0},
]


def analytic_autocorrelation(turb, c, tau):
    """R(tau) of the Dryden forms (MIL-HDBK-1797): u: s^2 e^(-x); v, w: s^2 e^(-x) (1 - x/2)."""
    x = np.abs(tau) * turb.airspeed / turb.length_scales[c]
    shape = np.exp(-x) if c == "u" else np.exp(-x) * (1.0 - 0.5 * x)
    return turb.variance(c) * shape


@pytest.mark.parametrize("kwargs", CASES)
@pytest.mark.parametrize("c", COMPONENTS)
def test_psd_integrates_to_variance(kwargs, c):
    turb = Dryden(**kwargs)
    total, _ = integrate.quad(lambda w: turb.psd(c, w), 0.0, np.inf, epsabs=0, epsrel=1e-11,
                              limit=200)
    assert total == pytest.approx(turb.variance(c), rel=1e-9)
    spatial, _ = integrate.quad(lambda k: turb.spatial_psd(c, k), 0.0, np.inf, epsabs=0,
                                epsrel=1e-11, limit=200)
    assert spatial == pytest.approx(turb.variance(c), rel=1e-9)


@pytest.mark.parametrize("kwargs", CASES)
@pytest.mark.parametrize("c", COMPONENTS)
def test_filter_gain_matches_psd(kwargs, c):
    turb = Dryden(**kwargs)
    sys = turb.shaping_filter(c)
    assert np.all(sys.D == 0)
    assert sys.input_labels == [f"n_{c}"] and sys.output_labels == [f"{c}_gust"]
    omega = np.logspace(-3, 3, 241)
    H = np.array([complex(sys(1j * w)) for w in omega])
    np.testing.assert_allclose(np.abs(H) ** 2 * turb.noise_intensity / np.pi,
                               turb.psd(c, omega), rtol=1e-10, atol=0)


@pytest.mark.parametrize("kwargs", CASES)
def test_lyapunov_variance(kwargs):
    turb = Dryden(**kwargs)
    W = turb.noise_intensity
    for c in COMPONENTS:
        s = turb.shaping_filter(c)
        P = solve_continuous_lyapunov(s.A, -W * s.B @ s.B.T)
        assert (s.C @ P @ s.C.T).item() == pytest.approx(turb.variance(c), rel=1e-12)
    ss = turb.state_space()
    assert ss.input_labels == ["n_u", "n_v", "n_w"]
    assert ss.output_labels == ["u_gust", "v_gust", "w_gust"]
    assert np.all(ss.D == 0)
    P = solve_continuous_lyapunov(ss.A, -W * ss.B @ ss.B.T)
    P_closed = turb.stationary_covariance()
    np.testing.assert_allclose(P_closed, P, rtol=1e-12, atol=1e-14 * np.abs(P).max())
    np.testing.assert_allclose(np.diag(ss.C @ P_closed @ ss.C.T),
                               [turb.variance(c) for c in COMPONENTS], rtol=1e-14)


@pytest.mark.parametrize("kwargs", CASES)
@pytest.mark.parametrize("dt", np.logspace(-4, 1, 11))
def test_discretisation_exact(kwargs, dt):
    turb = Dryden(**kwargs)
    ss = turb.state_space()
    P = turb.stationary_covariance()
    Ad, Qd, C = turb.discretize(dt)
    scale = np.abs(P).max()
    np.testing.assert_allclose(Ad, expm(ss.A * dt), rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(Ad @ P @ Ad.T + Qd, P, rtol=0, atol=1e-12 * scale)
    np.testing.assert_array_equal(C, ss.C)
    k = turb.kernel_arrays(dt)
    np.testing.assert_allclose(k.Q_chol @ k.Q_chol.T, Qd, rtol=0, atol=1e-14 * scale)
    np.testing.assert_allclose(k.P_chol @ k.P_chol.T, P, rtol=0, atol=1e-14 * scale)
    # lag-m autocorrelation of the sampled gusts = continuous R(m dt): C Ad^m P C^T
    for c_i, c in enumerate(COMPONENTS):
        for m in (1, 3):
            r = (C @ np.linalg.matrix_power(Ad, m) @ P @ C.T)[c_i, c_i]
            assert r == pytest.approx(analytic_autocorrelation(turb, c, m * dt),
                                      rel=1e-9, abs=1e-12 * turb.variance(c))


def test_welch_psd_and_variance():
    """Long record against the analytic PSD and variance.

    Welch (Hann, 50 % overlap) estimate ~ S chi2(nu)/nu with the equivalent degrees of
    freedom nu = 2K / (1 + 2 sum_m (1 - m/K) rho_m^2), rho_m the normalised overlap of the
    window with itself shifted by m hops (Percival & Walden 1993, eq. 292b).  Sample variance
    (mean of squares, mean known to be 0) of a Gaussian record of duration D has
    Var = (2/D) int_-inf^inf R^2 dtau = (2 pi / D) int_0^inf S^2 domega (Parseval).
    """
    turb = Dryden()
    dt, n, nper = 0.01, 2**20, 2**16
    x = turb.sample((n - 1) * dt, dt, seed=20240601)
    assert x.shape == (n, 3)

    f, S_hz = signal.welch(x, fs=1.0 / dt, window="hann", nperseg=nper, axis=0)
    omega, S_rad = 2.0 * np.pi * f, S_hz / (2.0 * np.pi)
    band = (omega >= 0.01) & (omega <= 20.0)
    hop = nper // 2
    K = (n - nper) // hop + 1
    h = signal.get_window("hann", nper)
    h /= np.linalg.norm(h)
    rho2 = [np.dot(h[m * hop:], h[:nper - m * hop]) ** 2 for m in range(1, nper // hop)]
    nu = 2 * K / (1 + 2 * sum((1 - m / K) * r for m, r in enumerate(rho2, start=1)))
    lo, hi = stats.chi2.ppf([0.0005, 0.9995], nu) / nu
    duration = (n - 1) * dt
    for i, c in enumerate(COMPONENTS):
        ratio = S_rad[band, i] / turb.psd(c, omega[band])
        outside = np.mean((ratio < lo) | (ratio > hi))
        assert outside < 0.01, (c, outside, lo, hi)
        int_s2, _ = integrate.quad(lambda w, c=c: turb.psd(c, w) ** 2, 0, np.inf, limit=200)
        se = math.sqrt(2.0 * np.pi * int_s2 / duration)
        assert abs(np.mean(x[:, i] ** 2) - turb.variance(c)) < 4 * se, (c, se)


def test_time_base_from_sampled_autocorrelation():
    turb = Dryden()
    dt = turb.length_scales["u"] / turb.airspeed  # one correlation time per step
    x = turb.sample(2e5 * dt, dt, seed=5)
    for i, c in enumerate(COMPONENTS):
        r1 = np.mean(x[1:, i] * x[:-1, i]) / turb.variance(c)
        assert r1 == pytest.approx(analytic_autocorrelation(turb, c, dt) / turb.variance(c),
                                   abs=0.01)


@pytest.mark.parametrize(("duration", "dt", "n"),
                         [(1.0, 0.1, 11), (0.3, 0.1, 4), (0.25, 0.1, 3), (0.0, 0.5, 1),
                          (10.0, 3.0, 4)])
def test_sample_count_and_times(duration, dt, n):
    t = Dryden.sample_times(duration, dt)
    assert len(t) == n and t[0] == 0.0
    np.testing.assert_allclose(np.diff(t), dt, rtol=1e-12)
    assert Dryden().sample(duration, dt, seed=1).shape == (n, 3)


def test_seed_reproducibility():
    turb = Dryden()
    a = turb.sample(100.0, 0.01, seed=42)
    assert a.tobytes() == turb.sample(100.0, 0.01, seed=42).tobytes()
    assert a.tobytes() == turb.sample(100.0, 0.01, seed=np.random.default_rng(42)).tobytes()
    assert not np.any(a == turb.sample(100.0, 0.01, seed=43))


def test_kernel_reproduces_sample_bit_for_bit():
    turb = Dryden(length_scale=120.0, sigma=1.7, airspeed=25.0)
    dt, n = 0.02, 500
    k = turb.kernel_arrays(dt)
    noise = np.random.default_rng(9).standard_normal((n, k.Ad.shape[0]))
    out = np.empty((n, 3))
    x, x_new = np.zeros(k.Ad.shape[0]), np.empty(k.Ad.shape[0])
    dryden_step_core(x, k.Ad, k.P_chol, k.C, noise[0], x_new, out[0])
    for i in range(1, n):
        x, x_new = x_new, x
        dryden_step_core(x, k.Ad, k.Q_chol, k.C, noise[i], x_new, out[i])
    assert out.tobytes() == turb.sample((n - 1) * dt, dt, seed=9).tobytes()


def test_zero_intensity_component():
    turb = Dryden(sigma_v=0.0)
    x = turb.sample(50.0, 0.05, seed=3)
    assert np.all(x[:, 1] == 0.0) and np.all(np.isfinite(x)) and np.all(x[:, [0, 2]] != 0)


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"length_scale": 0.0}, "length_scale"), ({"length_scale": -1.0}, "length_scale"),
    ({"length_scale": np.nan}, "length_scale"), ({"sigma": -0.1}, "sigma"),
    ({"sigma": np.inf}, "sigma"), ({"airspeed": 0.0}, "airspeed"),
    ({"airspeed": -np.inf}, "airspeed"), ({"airspeed": "fast"}, "airspeed"),
    ({"L_w": 0.0}, "L_w"), ({"sigma_v": -2.0}, "sigma_v"), ({"L_u": np.nan}, "L_u"),
])
def test_invalid_parameters(kwargs, name):
    with pytest.raises(ConfigError, match=rf"^{name} = .*{kwargs[name]!r}"):
        Dryden(**kwargs)
    assert issubclass(ConfigError, ValueError)


def test_invalid_usage():
    turb = Dryden()
    for call in (lambda: turb.psd("x", 1.0), lambda: turb.shaping_filter("q"),
                 lambda: turb.variance("U")):
        with pytest.raises(ValueError, match="component = .* unknown"):
            call()
    with pytest.raises(ValueError, match="frequencies"):
        turb.psd("u", [-1.0, 1.0])
    for dt in (0.0, -0.1, np.nan):
        with pytest.raises(ValueError, match="^dt = "):
            turb.discretize(dt)
        with pytest.raises(ValueError, match="^dt = "):
            turb.sample(1.0, dt, seed=0)
    with pytest.raises(ValueError, match="^duration = -1.0"):
        turb.sample(-1.0, 0.1, seed=0)
    with pytest.raises(TypeError, match="seed"):
        turb.sample(1.0, 0.1, seed=1.5)


# --- the block kernel: the dense filter's record, bit for bit ---------------------------------

RECORD_CASES = [
    {},  # isotropic, the paper's case
    {"sigma_v": 0.0},  # the campaigns' longitudinal case: a zero block
    {"sigma_u": 0.0, "sigma_w": 0.0},  # only v
    {"sigma": 0.0},  # no turbulence at all
    {"length_scale": 50.0, "sigma": 2.5, "airspeed": 12.0, "L_v": 7.0},
    {"length_scale": 0.1, "airspeed": 150.0, "L_v": 5.0, "sigma_u": 0.0},  # T << dt
]


def _dense(k, noise):
    return dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise)


@pytest.mark.parametrize("kwargs", RECORD_CASES)
@pytest.mark.parametrize("dt", [1 / 800, 1 / 50, 0.7, 1e4])
def test_record_is_the_dense_filter_bit_for_bit(kwargs, dt):
    """dryden_record (what Dryden.sample runs) gives the bytes of the dense compiled filter
    for the same draws, signed zeros included, and so does Dryden.sample: with dt = 0.7 s
    and 1e4 s the transition matrix has exact zeros inside the blocks (e^(-dt/T)
    underflows), with sigma = 0 whole blocks of the noise factors are zero."""
    turb = Dryden(**kwargs)
    k = turb.kernel_arrays(dt)
    assert is_block_diagonal(k)
    for seed in (0, 7, 2**40 + 3):
        noise = np.random.default_rng(seed).standard_normal((1500, 5))
        dense = _dense(k, noise)
        assert dryden_record(k, noise).tobytes() == dense.tobytes()
        assert turb.sample(1499 * dt, dt, seed).tobytes() == dense.tobytes()
        gust = np.empty((1500, 3))
        assert dryden_blocks_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise, gust)  # no fallback
        assert gust.tobytes() == dense.tobytes()
    for c, s in turb.sigmas.items():
        if s == 0.0:  # +0.0 everywhere, as the dense sums give
            col = dense[:, COMPONENTS.index(c)]
            assert np.all(col == 0.0) and not np.any(np.signbit(col))


@settings(max_examples=40, deadline=None)
@given(L=st.floats(0.5, 3000.0), sigma=st.floats(0.0, 20.0), V=st.floats(1.0, 300.0),
       zero=st.sampled_from([None, "u", "v", "w"]), dt=st.floats(1e-4, 2.0),
       seed=st.integers(0, 2**63 - 1))  # fmt: skip
def test_record_bit_for_bit_property(L, sigma, V, zero, dt, seed):
    extra = {} if zero is None else {f"sigma_{zero}": 0.0}
    turb = Dryden(L, sigma, V, L_v=0.3 * L, **extra)
    k = turb.kernel_arrays(dt)
    noise = np.random.default_rng(seed).standard_normal((400, 5))
    assert dryden_record(k, noise).tobytes() == _dense(k, noise).tobytes()


def test_record_falls_back_to_the_dense_filter():
    """A NaN draw or an overflowing state (where the dense kernel's 0 * inf spreads NaN
    across the blocks) makes the block kernel report it, and the record is the dense one;
    arrays that are not block diagonal go to the dense kernel directly."""
    k = Dryden().kernel_arrays(0.01)
    noise = np.random.default_rng(1).standard_normal((300, 5))
    noise[100, 1] = np.nan
    gust = np.empty((300, 3))
    assert not dryden_blocks_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise, gust)
    dense = _dense(k, noise)
    assert np.isnan(dense[101:]).all()  # NaN everywhere after the draw, u and w too
    assert dryden_record(k, noise).tobytes() == dense.tobytes()
    huge = k._replace(Ad=k.Ad * 1e10)  # unstable, still block diagonal: overflows
    noise = np.random.default_rng(2).standard_normal((50, 5))
    assert is_block_diagonal(huge) and not np.isfinite(_dense(huge, noise)).all()
    assert not dryden_blocks_core(huge.P_chol, huge.Ad, huge.Q_chol, huge.C, noise, gust[:50])
    assert dryden_record(huge, noise).tobytes() == _dense(huge, noise).tobytes()
    rng = np.random.default_rng(3)
    full = DrydenKernelArrays(*(np.ascontiguousarray(rng.normal(0.0, 0.3, s))
                                for s in ((5, 5), (5, 5), (5, 5), (3, 5))))  # fmt: skip
    assert not is_block_diagonal(full)
    assert dryden_record(full, noise).tobytes() == _dense(full, noise).tobytes()
    with pytest.raises(ValueError, match=r"noise must have shape \(n >= 1, 5\)"):
        dryden_record(k, np.zeros((0, 5)))
    with pytest.raises(ValueError, match="noise must have shape"):
        dryden_record(k, np.zeros((10, 3)))


@pytest.mark.parametrize("psi", [0.0, 0.3, -2.0, math.pi / 2, math.pi])
def test_ned_core_is_dryden_ned_bit_for_bit(psi):
    uvw = Dryden(sigma_v=0.0).sample(20.0, 0.01, seed=4)
    out = np.empty_like(uvw)
    dryden_ned_core(uvw, math.cos(psi), math.sin(psi), out)
    assert out.tobytes() == dryden_ned(uvw, psi).tobytes()
