"""Dryden turbulence: spectra, shaping filters, exact discretisation, sampling, kernels."""

import math

import numpy as np
import pytest
from scipy import integrate, signal, stats
from scipy.linalg import expm, solve_continuous_lyapunov

from freewing.environment.turbulence import COMPONENTS, Dryden, dryden_step_core
from freewing.errors import ConfigError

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
