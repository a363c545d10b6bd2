r"""Dryden continuous turbulence model (MIL-F-8785C sec. 3.7.2; MIL-HDBK-1797, p. 678ff).

Frozen-field (Taylor) hypothesis: the aircraft flies at airspeed V through a frozen, stationary,
Gaussian gust field, so spatial frequency Omega (rad/m) and temporal frequency omega (rad/s)
are related by omega = Omega V.

Spectra
-------
One-sided spatial PSDs per rad/m (MIL-F-8785C eqs. for the Dryden form), each integrating to
sigma^2 over 0 < Omega < inf::

    Phi_u(Omega) = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)
    Phi_v(Omega) = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2
    Phi_w(Omega) = sigma_w^2 (L_w / pi) (1 + 3 (L_w Omega)^2) / (1 + (L_w Omega)^2)^2

One-sided temporal PSD per rad/s: ``S(omega) = Phi(omega / V) / V`` (:meth:`Dryden.psd`),
again integrating to sigma^2 over 0 < omega < inf.

White-noise convention (read this before building a Lyapunov equation)
---------------------------------------------------------------------
The shaping filters are driven by *unit-intensity* white noise n(t)::

    E[n(t) n(t + tau)] = W delta(tau),   W = Dryden.noise_intensity = 1   (per input)

i.e. two-sided PSD W/(2 pi) per rad/s, one-sided PSD W/pi per rad/s.  Hence, for a filter H(s)
with output y,

    S_y(omega) = |H(j omega)|^2 W / pi        (one-sided, per rad/s)
    sigma_y^2  = C P C^T,   A P + P A^T + B W B^T = 0,

and with T = L/V the filters are (gains chosen so that the above gives exactly sigma^2)::

    H_u(s)     = sigma_u sqrt(2 T_u) / (1 + T_u s)
    H_{v,w}(s) = sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2

Both are strictly proper (D = 0), so the gust is y = C x exactly.  MIL-HDBK-1797 writes the
same filters with an extra factor 1/sqrt(pi) (e.g. sigma_u sqrt(2 L_u/(pi V))/(1 + L_u/V s));
those assume noise of *one-sided* unit PSD, i.e. W = pi.  Driving them with our W = 1 (or, in
discrete time, with samples of variance 1/dt) loses exactly that factor pi in the variance --
the classic trap.  Here the pi is absorbed in the gains and W = 1 everywhere.

Discretisation
--------------
:meth:`Dryden.discretize` is exact for the continuous filter driven by white noise:
x_{k+1} = Ad x_k + q_k with Ad = expm(A dt) and q_k ~ N(0, Qd),
Qd = int_0^dt e^{A s} B W B^T e^{A^T s} ds computed by Van Loan's method (C. F. Van Loan,
"Computing integrals involving the matrix exponential", IEEE Trans. Autom. Control 23(3),
1978).  The samples x_k then have exactly the continuous stationary covariance P and
autocorrelation at every dt; the only effect of dt is that the gust is sampled (point values,
not averaged over the step).  For comparison, forward Euler with discrete noise of variance
W/dt, x_{k+1} = (I + A dt) x_k + B sqrt(W/dt) dt n_k, has for the u-filter the variance
sigma^2 / (1 - dt/(2 T)) (an O(dt/T) error) and is unstable for dt > 2 T.

Sampling cost
-------------
The combined filter is block diagonal (u: state 0; v: states 1, 2; w: states 3, 4;
:data:`BLOCKS`), and so are Ad, Qd, P and their Cholesky factors: exact zeros outside the
blocks (block_diag, products and exponentials of block-diagonal matrices).
:func:`dryden_record` (what :meth:`Dryden.sample` runs) computes the record of the dense
:func:`dryden_sample_core` with only the in-block terms, in the same order, bit for bit:
an omitted term is (0 x) + (0 n) = +-0 for finite x, n, and adding +-0 leaves a finite
sum unchanged unless that sum is -0, which a sum that starts at +0.0 never is (in
round-to-nearest, x + y = -0 only for x = y = -0). The block kernel keeps the leading
``0.0 +`` of each dense sum (it turns a -0 first term into +0 as the dense sum does) and
checks that every state stayed finite; otherwise (a NaN or an overflow, where the dense
kernel's 0 x = NaN would spread across the blocks) it recomputes the record densely.
"""

import math
from typing import NamedTuple

import control
import numpy as np
from numba import njit
from scipy.linalg import block_diag, expm

from freewing.errors import ConfigError
from freewing.quantities import MAX_STEPS, check

__all__ = ["BLOCKS", "Dryden", "DrydenKernelArrays", "dryden_blocks_core", "dryden_ned_core",
           "dryden_record", "dryden_sample_core", "dryden_step_core", "is_block_diagonal"]

COMPONENTS = ("u", "v", "w")
#: States of the u, v and w shaping filters in the combined filter (:meth:`Dryden.state_space`).
BLOCKS: tuple[tuple[int, ...], ...] = ((0,), (1, 2), (3, 4))


def _off_block_masks():
    """(entries of a 5x5 filter matrix outside BLOCKS, entries of C (3x5) outside the block of
    their own component), boolean."""
    outside, not_read = np.ones((5, 5), bool), np.ones((3, 5), bool)
    for c, block in enumerate(BLOCKS):
        outside[np.ix_(block, block)] = False
        not_read[c, list(block)] = False
    return outside, not_read


_OUTSIDE, _NOT_READ = _off_block_masks()
_SQRT3 = math.sqrt(3.0)
_PIVOT_RTOL = 1e-14  # Cholesky pivots below this fraction of the diagonal are rounding noise


def _parameter(name, value, *, positive, quantity=None):
    """Return ``value`` as float; ConfigError unless finite and > 0 (or >= 0), and within the
    range of row ``quantity`` of the one validation table (:mod:`freewing.quantities`)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {value!r} is not a number") from None
    if not math.isfinite(x) or (x <= 0.0 if positive else x < 0.0):
        bound = "> 0" if positive else ">= 0"
        raise ConfigError(f"{name} = {value!r} is invalid: must be finite and {bound}")
    if quantity is not None:
        check(quantity, x, name)
    return x


def _psd_cholesky(Q):
    """Lower-triangular L with L L^T = Q for a symmetric positive semi-definite Q.

    Pivots below ``_PIVOT_RTOL`` times their diagonal entry (rounding noise, e.g. for sigma = 0
    or tiny dt) give a zero column instead of a failure.
    """
    n = Q.shape[0]
    L = np.zeros_like(Q)
    for j in range(n):
        d = Q[j, j] - L[j, :j] @ L[j, :j]
        if d > _PIVOT_RTOL * Q[j, j]:
            L[j, j] = math.sqrt(d)
            L[j + 1 :, j] = (Q[j + 1 :, j] - L[j + 1 :, :j] @ L[j, :j]) / L[j, j]
    return L


class DrydenKernelArrays(NamedTuple):
    """Arrays for :func:`dryden_step_core` / :func:`dryden_sample_core` (all float64, C order).

    P_chol : (nx, nx) Cholesky factor of the stationary state covariance P (initial state).
    Ad     : (nx, nx) state transition matrix expm(A dt).
    Q_chol : (nx, nx) Cholesky factor of the process-noise covariance Qd.
    C      : (3, nx) output matrix, gust (u, v, w) in m/s = C x.
    """

    P_chol: np.ndarray
    Ad: np.ndarray
    Q_chol: np.ndarray
    C: np.ndarray


#: Discretised filters by (airspeed, length scales, sigmas, dt): :meth:`Dryden.kernel_arrays`.
_KERNELS: dict = {}


class Dryden:
    """Dryden turbulence of length scale L (m), intensity sigma (m/s) at airspeed V (m/s).

    Isotropic by default (same L and sigma for u, v, w); ``L_u, L_v, L_w`` (m) and
    ``sigma_u, sigma_v, sigma_w`` (m/s) override single components.  See the module docstring
    for spectra, filters and the white-noise convention.  Raises ConfigError (a ValueError)
    for L <= 0, sigma < 0, V <= 0 or non-finite values.

    Components are "u" (longitudinal), "v" (lateral), "w" (vertical), all in m/s.
    """

    def __init__(self, length_scale=300.0, sigma=1.0, airspeed=150.0, *,
                 L_u=None, L_v=None, L_w=None, sigma_u=None, sigma_v=None, sigma_w=None):
        self.airspeed = _parameter("airspeed", airspeed, positive=True, quantity="airspeed")
        length = _parameter("length_scale", length_scale, positive=True,
                            quantity="length_scale")  # fmt: skip
        intensity = _parameter("sigma", sigma, positive=False, quantity="sigma")
        self.length_scales = {
            c: length if x is None else _parameter(f"L_{c}", x, positive=True,
                                                   quantity="length_scale")
            for c, x in zip(COMPONENTS, (L_u, L_v, L_w), strict=True)
        }
        self.sigmas = {
            c: intensity if x is None else _parameter(f"sigma_{c}", x, positive=False,
                                                      quantity="sigma")
            for c, x in zip(COMPONENTS, (sigma_u, sigma_v, sigma_w), strict=True)
        }

    def __repr__(self):
        return (f"Dryden(airspeed={self.airspeed!r}, length_scales={self.length_scales!r}, "
                f"sigmas={self.sigmas!r})")

    # ----------------------------------------------------------------------------- spectra
    @staticmethod
    def _check_component(component):
        if component not in COMPONENTS:
            raise ValueError(f"component = {component!r} is unknown: expected 'u', 'v' or 'w'")
        return component

    @property
    def noise_intensity(self):
        """Intensity W of the white noise driving every shaping-filter input: 1.

        E[n(t) n(t+tau)] = W delta(tau) (two-sided PSD W/(2 pi), one-sided W/pi per rad/s);
        use B W B^T in A P + P A^T + B W B^T = 0 (W I_3 for :meth:`state_space`), and a
        discrete approximation with samples of variance W/dt.
        """
        return 1.0

    def variance(self, component):
        """Analytic gust variance sigma^2 of ``component``, m^2/s^2."""
        return self.sigmas[self._check_component(component)] ** 2

    def spatial_psd(self, component, Omega):
        """One-sided spatial PSD Phi(Omega) per rad/m, m^2/s^2/(rad/m) (MIL-F-8785C 3.7.2).

        ``Omega``: spatial frequency, rad/m, finite and >= 0 (scalar or array).
        """
        c = self._check_component(component)
        Omega = np.asarray(Omega, dtype=float)
        if not np.all(np.isfinite(Omega) & (Omega >= 0.0)):
            raise ValueError("frequencies must be finite and >= 0")
        L, s2 = self.length_scales[c], self.sigmas[c] ** 2
        x2 = (L * Omega) ** 2
        if c == "u":
            phi = s2 * (2.0 * L / np.pi) / (1.0 + x2)
        else:
            phi = s2 * (L / np.pi) * (1.0 + 3.0 * x2) / (1.0 + x2) ** 2
        return phi[()]

    def psd(self, component, omega):
        """One-sided temporal PSD S(omega) = Phi(omega/V)/V per rad/s, m^2/s^2/(rad/s).

        ``omega``: angular frequency, rad/s, finite and >= 0.  int_0^inf S d omega = sigma^2.
        """
        return self.spatial_psd(component, np.asarray(omega, dtype=float) / self.airspeed) \
            / self.airspeed

    # ------------------------------------------------------------------------ state space
    def _filter_matrices(self, c):
        """(A, B, C) of the shaping filter of component c, observer form so that y = x[0]."""
        T, s = self.length_scales[c] / self.airspeed, self.sigmas[c]
        if c == "u":
            return (np.array([[-1.0 / T]]), np.array([[s * math.sqrt(2.0 / T)]]),
                    np.array([[1.0]]))
        # (b1 s + b0)/(s^2 + a1 s + a0) = sigma sqrt(T) (1 + sqrt3 T s)/(1 + T s)^2
        A = np.array([[-2.0 / T, 1.0], [-1.0 / T**2, 0.0]])
        B = np.array([[s * math.sqrt(3.0 / T)], [s * T**-1.5]])
        return A, B, np.array([[1.0, 0.0]])

    @staticmethod
    def _state_names(c):
        return [f"x_{c}"] if c == "u" else [f"x_{c}1", f"x_{c}2"]

    def shaping_filter(self, component):
        """Shaping filter of ``component`` as a control.StateSpace.

        Input ``n_<c>``: white noise of intensity :attr:`noise_intensity` (= 1); output
        ``<c>_gust``: gust velocity, m/s.  u: 1st order, v and w: 2nd-order Dryden forms (see
        module docstring); D = 0.  The first state equals the output.
        """
        c = self._check_component(component)
        A, B, C = self._filter_matrices(c)
        return control.ss(A, B, C, np.zeros((1, 1)), inputs=[f"n_{c}"],
                          outputs=[f"{c}_gust"], states=self._state_names(c),
                          name=f"dryden_{c}")

    def _matrices(self):
        """Block-diagonal (A, B, C) of the combined u, v, w filter (5 states)."""
        blocks = [self._filter_matrices(c) for c in COMPONENTS]
        return tuple(block_diag(*(b[i] for b in blocks)) for i in range(3))

    def state_space(self):
        """Combined filter: inputs n_u, n_v, n_w (intensity W = 1 each, independent), outputs
        u_gust, v_gust, w_gust (m/s), states x_u, x_v1, x_v2, x_w1, x_w2; D = 0."""
        A, B, C = self._matrices()
        return control.ss(A, B, C, np.zeros((3, 3)), inputs=[f"n_{c}" for c in COMPONENTS],
                          outputs=[f"{c}_gust" for c in COMPONENTS],
                          states=sum((self._state_names(c) for c in COMPONENTS), []),
                          name="dryden")

    def stationary_covariance(self):
        """Stationary state covariance P (5x5) of :meth:`state_space`, closed form.

        Solves A P + P A^T + B W B^T = 0: u block sigma_u^2; v, w blocks
        sigma^2 [[1, 1/(2T)], [1/(2T), (2 - sqrt3)/T^2]], T = L/V.
        """
        blocks = [np.array([[self.sigmas["u"] ** 2]])]
        for c in COMPONENTS[1:]:
            T = self.length_scales[c] / self.airspeed
            blocks.append(self.sigmas[c] ** 2 * np.array([[1.0, 0.5 / T],
                                                          [0.5 / T, (2.0 - _SQRT3) / T**2]]))
        return block_diag(*blocks)

    # ---------------------------------------------------------------------- discretisation
    def discretize(self, dt):
        """Exact discretisation of the filter driven by white noise, step ``dt`` (s).

        Returns (Ad, Qd, C): x_{k+1} = Ad x_k + q_k, q_k ~ N(0, Qd), gust y_k = C x_k (m/s).
        Ad = expm(A dt); Qd = int_0^dt e^{As} B W B^T e^{A^T s} ds by Van Loan (1978) on a
        sub-step h = dt/2^m with ||A|| h <= 1/2, then m exact doublings
        Qd(2h) = Ad(h) Qd(h) Ad(h)^T + Qd(h), Ad(2h) = Ad(h)^2, which keeps Van Loan's
        expm(-A h) bounded for any dt/T.  P = Ad P Ad^T + Qd holds to rounding.
        """
        dt = _parameter("dt", dt, positive=True, quantity="record_dt")
        A, B, C = self._matrices()
        n = A.shape[0]
        m = max(0, math.ceil(math.log2(2.0 * dt * np.linalg.norm(A, 1))))
        h = dt / 2**m
        M = np.zeros((2 * n, 2 * n))
        M[:n, :n] = -A
        M[:n, n:] = self.noise_intensity * B @ B.T
        M[n:, n:] = A.T
        F = expm(M * h)
        Ad = F[n:, n:].T
        Qd = Ad @ F[:n, n:]
        for _ in range(m):
            Qd = Ad @ Qd @ Ad.T + Qd
            Ad = Ad @ Ad
        return Ad, 0.5 * (Qd + Qd.T), C

    def kernel_arrays(self, dt):
        """:class:`DrydenKernelArrays` for the compiled kernels at step ``dt`` (s). The
        discretisation (a matrix exponential and two Cholesky factors, most of a short
        record's cost) is computed once per set of filter parameters and step and shared: the
        arrays must not be modified."""
        dt = _parameter("dt", dt, positive=True, quantity="record_dt")
        key = (self.airspeed, tuple(self.length_scales.values()), tuple(self.sigmas.values()),
               dt)  # fmt: skip
        k = _KERNELS.get(key)
        if k is None:
            if len(_KERNELS) >= 256:
                _KERNELS.clear()
            Ad, Qd, C = self.discretize(dt)
            k = _KERNELS[key] = DrydenKernelArrays(*(np.ascontiguousarray(x, dtype=np.float64)
                                                     for x in (_psd_cholesky(
                                                         self.stationary_covariance()), Ad,
                                                         _psd_cholesky(Qd), C)))  # fmt: skip
        return k

    # ---------------------------------------------------------------------------- sampling
    @staticmethod
    def sample_times(duration, dt):
        """Sample times 0, dt, 2 dt, ... (s) of :meth:`sample`.

        n = floor(duration/dt + 1e-9) + 1 samples; duration >= 0 and dt > 0 in s.
        """
        duration = _parameter("duration", duration, positive=False)
        dt = _parameter("dt", dt, positive=True, quantity="record_dt")
        ratio = duration / dt
        if not ratio < MAX_STEPS:  # checked before anything is allocated (inf too)
            raise ConfigError(f"Dryden record of duration / dt = {duration:g} s / {dt:g} s = "
                              f"{ratio:.3g} samples, more than the budget of {MAX_STEPS}; "
                              "shorten it or raise dt")  # fmt: skip
        return dt * np.arange(math.floor(ratio + 1e-9) + 1)

    def sample(self, duration, dt, seed):
        """Stationary gust record, ndarray (n, 3) of (u, v, w) in m/s at :meth:`sample_times`.

        ``seed``: int or numpy.random.Generator.  Draws ``noise = rng.standard_normal((n, 5))``
        and runs :func:`dryden_sample_core` with :meth:`kernel_arrays` ``(dt)``: row 0 gives
        the initial state x_0 = P_chol noise[0] (stationary distribution, so the record is
        stationary from t = 0), row k the step to x_k.  Same seed -> bit-identical output.
        """
        n = len(self.sample_times(duration, dt))
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer | np.random.Generator):
            raise TypeError(f"seed = {seed!r} must be an int or a numpy.random.Generator")
        k = self.kernel_arrays(dt)
        noise = np.random.default_rng(seed).standard_normal((n, k.Ad.shape[0]))
        return dryden_record(k, noise)


def is_block_diagonal(k: DrydenKernelArrays) -> bool:
    """True if P_chol, Ad and Q_chol of ``k`` are exactly zero outside :data:`BLOCKS` and row c
    of C (gust component c) reads only the states of block c."""
    if k.Ad.shape != (5, 5) or k.C.shape != (3, 5):
        return False
    return bool(all(np.all(m[_OUTSIDE] == 0.0) for m in (k.P_chol, k.Ad, k.Q_chol))
                and np.all(k.C[_NOT_READ] == 0.0))


def dryden_record(k: DrydenKernelArrays, noise) -> np.ndarray:
    """Gust record (n, 3) (u, v, w; m/s) of the draws ``noise`` (n, 5), bit for bit
    ``dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise)``: by the block kernel
    :func:`dryden_blocks_core` when ``k`` :func:`is_block_diagonal` (always for
    :meth:`Dryden.kernel_arrays`) and every state stays finite, else by the dense kernel
    (module docstring, "Sampling cost")."""
    noise = np.ascontiguousarray(noise, dtype=np.float64)
    if noise.ndim != 2 or noise.shape[1] != k.Ad.shape[0] or len(noise) == 0:
        raise ValueError(f"noise must have shape (n >= 1, {k.Ad.shape[0]}), got {noise.shape}")
    if is_block_diagonal(k):
        gust = np.empty((len(noise), 3))
        if dryden_blocks_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise, gust):
            return gust
    return dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise)


@njit(cache=True)
def dryden_step_core(state, Ad, Lq, C, noise, out_state, out_gust):
    """One exact step of the Dryden filter (compiled; plain float64 arrays).

    out_state = Ad @ state + Lq @ noise and out_gust = C @ out_state (m/s), with ``noise`` a
    vector of nx standard-normal draws and (Ad, Lq, C) = :meth:`Dryden.kernel_arrays` (Ad,
    Q_chol, C).  ``out_state`` must not alias ``state``.  With state = 0 and Lq = P_chol the
    same call draws the stationary initial state.
    """
    nx = state.shape[0]
    for i in range(nx):
        acc = 0.0
        for j in range(nx):
            acc += Ad[i, j] * state[j] + Lq[i, j] * noise[j]
        out_state[i] = acc
    for i in range(C.shape[0]):
        acc = 0.0
        for j in range(nx):
            acc += C[i, j] * out_state[j]
        out_gust[i] = acc


@njit(cache=True)
def dryden_sample_core(P_chol, Ad, Lq, C, noise):
    """Gust record (n, 3) from standard-normal draws ``noise`` (n, nx) (compiled).

    Row 0 of ``noise`` draws x_0 = P_chol noise[0]; row k advances x_{k-1} -> x_k with
    :func:`dryden_step_core`.  This is exactly what :meth:`Dryden.sample` returns.
    """
    n, nx = noise.shape
    gust = np.empty((n, C.shape[0]))
    x = np.zeros(nx)
    x_new = np.empty(nx)
    dryden_step_core(x, Ad, P_chol, C, noise[0], x_new, gust[0])
    for k in range(1, n):
        x, x_new = x_new, x
        dryden_step_core(x, Ad, Lq, C, noise[k], x_new, gust[k])
    return gust


@njit(cache=True)
def _blocks_step(x, A, L, r):
    """The states (u, v1, v2, w1, w2) after x by :func:`dryden_step_core`'s sums without their
    terms outside :data:`BLOCKS` (A = Ad, L = the noise factor, both 5x5; r: 5 draws)."""
    xu, xv1, xv2, xw1, xw2 = x
    return (0.0 + (A[0, 0] * xu + L[0, 0] * r[0]),
            (0.0 + (A[1, 1] * xv1 + L[1, 1] * r[1])) + (A[1, 2] * xv2 + L[1, 2] * r[2]),
            (0.0 + (A[2, 1] * xv1 + L[2, 1] * r[1])) + (A[2, 2] * xv2 + L[2, 2] * r[2]),
            (0.0 + (A[3, 3] * xw1 + L[3, 3] * r[3])) + (A[3, 4] * xw2 + L[3, 4] * r[4]),
            (0.0 + (A[4, 3] * xw1 + L[4, 3] * r[3])) + (A[4, 4] * xw2 + L[4, 4] * r[4]))


@njit(cache=True)
def dryden_blocks_core(P_chol, Ad, Lq, C, noise, gust):
    """Fill ``gust`` (n, 3) with the record of :func:`dryden_sample_core` for block-diagonal
    arrays (:func:`is_block_diagonal`; compiled); True if every state stayed finite, which
    makes the record bit-identical to the dense one (module docstring, "Sampling cost")."""
    x = (0.0, 0.0, 0.0, 0.0, 0.0)
    check = 0.0  # stays 0.0 while all states are finite (x - x = 0), NaN after inf or NaN
    for k in range(noise.shape[0]):
        x = _blocks_step(x, Ad, P_chol if k == 0 else Lq, noise[k])
        total = x[0] + x[1] + x[2] + x[3] + x[4]
        check += total - total
        gust[k, 0] = 0.0 + C[0, 0] * x[0]
        gust[k, 1] = (0.0 + C[1, 1] * x[1]) + C[1, 2] * x[2]
        gust[k, 2] = (0.0 + C[2, 3] * x[3]) + C[2, 4] * x[4]
    return check == 0.0


@njit(cache=True)
def dryden_ned_core(uvw, c, s, out):
    """Fill ``out`` (n, 3) with the record ``uvw`` (u along a heading psi, v to its right, w
    down; m/s) in NED axes, c = cos psi, s = sin psi: (c u - s v, s u + c v, w), the operations
    of :func:`freewing.simulation.simulate.dryden_ned` (compiled; rotation about the down axis,
    the yaw rotation of the paper's 3-2-1 Euler sequence)."""
    for k in range(uvw.shape[0]):
        u, v = uvw[k, 0], uvw[k, 1]
        out[k, 0] = c * u - s * v
        out[k, 1] = s * u + c * v
        out[k, 2] = uvw[k, 2]
