r"""Turbulence as a function of altitude: the Dryden intensities and scale lengths of
MIL-F-8785C sec. 3.7.2 (repeated in MIL-HDBK-1797, sec. 4.9.1 "Atmospheric disturbances"), and
the probability of meeting each intensity (the standard's probability-of-exceedance curves).

Units: altitudes h above ground in m (the standard's ft converted, 1 ft = 0.3048 m), speeds
in m/s (the table's ft/s converted), probabilities as fractions.

Low altitude, h <= 1000 ft (MIL-F-8785C 3.7.2.3, Figs. 10 and 11; h in ft)::

    sigma_w = 0.1 W20,   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
    L_w = h,             L_u = L_v = h / (0.177 + 0.000823 h)^1.2

with W20 the wind speed at 20 ft: 15 kt "light", 30 kt "moderate", 45 kt "severe". The
standard's formulas hold from 10 ft; below, no model is given (:data:`MIN_ALTITUDE`).

Medium/high altitude, h >= 2000 ft (3.7.2.1, Dryden form): isotropic,
sigma_u = sigma_v = sigma_w from the probability-of-exceedance curves of Fig. 7 and
L_u = L_v = L_w = 1750 ft (the 8785C form of the spectra, that of
:class:`freewing.environment.turbulence.Dryden`; MIL-HDBK-1797 writes the same spectra with
L_u = 2 L_v = 2 L_w = 1750 ft).

Between 1000 and 2000 ft (3.7.2): sigma and L by linear interpolation in h between the
low-altitude values at 1000 ft and the medium/high-altitude values at 2000 ft.

The curves of Fig. 7 are :data:`POE_SIGMA_FT_S` (the seven curves, exceedance probability
:data:`POE_PROBABILITIES`, read at :data:`POE_ALTITUDES_FT`; the same readings are tabulated
in JSBSim's FGWinds). The standard's figure plots sigma against altitude on linear axes, one
curve per probability: the reading here ("poe-loglinear") is

* along altitude: each curve linear between its tabulated points (the figure's straight
  segments);
* across curves at one altitude: log10 P linear in sigma (the curves are spaced by decades
  of probability);
* P(any turbulence) at h, :func:`turbulence_probability`: where some curves are at sigma = 0
  (above about 5000 ft), the smallest probability of those (the calm air of the others);
  below, log10 P extrapolated linearly in sigma from the two most probable curves to sigma =
  0, at most 1;
* below the least probable curve (1e-6) log10 P is extrapolated from the last two curves.

The low-altitude model gives sigma from W20 but no probability of W20. The reading
("w20-levels") used for the climatology below 2000 ft: W20 is exceeded with probability 1e-2
at 15 kt, 1e-3 at 30 kt and 1e-5 at 45 kt, the probabilities of the standard's light,
moderate and severe turbulence of Fig. 7 (MIL-F-8785C 3.7.2.1, the light / moderate / severe
marks of Fig. 7), log10 P linear in W20 between these points and extrapolated beyond (so
P(W20 > 0) = 0.1). It is an assumption, not the standard's.

A turbulence *level* is an exceedance probability p in (0, 1): the field of level p at h has
the intensity exceeded with probability p there (:func:`turbulence_field`). A flight meets
one level (it is flown in one weather); as its altitude changes along the mission, sigma and L
follow that level's values at each altitude (:func:`field_along`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from freewing.errors import ConfigError

__all__ = ["MAX_ALTITUDE", "MIN_ALTITUDE", "POE_ALTITUDES_FT", "POE_PROBABILITIES",
           "POE_SIGMA_FT_S", "FieldProfile", "TurbulenceField", "W20_LEVELS_KT",
           "exceedance_probability",
           "field_along", "field_profile", "low_altitude_field", "medium_high_sigma", "sigma_w",
           "turbulence_field", "turbulence_level", "turbulence_probability",
           "varying_record_core", "w20_at_probability"]  # fmt: skip

FT = 0.3048  # m per ft (exact)
KT = 1852.0 / 3600.0  # m/s per knot (exact)

#: Altitudes of the readings of MIL-F-8785C Fig. 7, ft.
POE_ALTITUDES_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0,
                    55000.0, 65000.0, 75000.0, 80000.0)  # fmt: skip
#: Exceedance probability of each curve of MIL-F-8785C Fig. 7.
POE_PROBABILITIES = (2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
#: Turbulence intensity (ft/s) of each curve (rows, :data:`POE_PROBABILITIES`) at each altitude
#: (columns, :data:`POE_ALTITUDES_FT`): MIL-F-8785C Fig. 7, "Probability of exceeding
#: high-altitude turbulence intensity" (also MIL-HDBK-1797 Fig. 268).
POE_SIGMA_FT_S = (
    (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
)
#: W20, wind speed at 20 ft (kt), of light, moderate and severe low-altitude turbulence
#: (MIL-F-8785C 3.7.2.3) and the exceedance probability the "w20-levels" reading gives each.
W20_LEVELS_KT = {"light": (15.0, 1e-2), "moderate": (30.0, 1e-3), "severe": (45.0, 1e-5)}

LOW_ALTITUDE_TOP = 1000.0 * FT  # m, top of the low-altitude model
MEDIUM_ALTITUDE_BASE = 2000.0 * FT  # m, base of the medium/high-altitude model
#: Altitude range of the model, m: 10 ft (the low-altitude formulas) to 80000 ft (Fig. 7).
MIN_ALTITUDE = 10.0 * FT
MAX_ALTITUDE = 80000.0 * FT
MEDIUM_HIGH_SCALE = 1750.0 * FT  # m, L_u = L_v = L_w above 2000 ft (Dryden form)

_ALT = np.asarray(POE_ALTITUDES_FT) * FT
_SIG = np.asarray(POE_SIGMA_FT_S) * FT
_LOGP = np.log10(POE_PROBABILITIES)


class TurbulenceField(NamedTuple):
    """Dryden intensities (m/s) and scale lengths (m) of the u, v, w components."""

    sigma_u: float
    sigma_v: float
    sigma_w: float
    L_u: float
    L_v: float
    L_w: float

    def dryden(self, airspeed: float):
        """The :class:`~freewing.environment.turbulence.Dryden` of this field at ``airspeed``."""
        from freewing.environment.turbulence import Dryden

        return Dryden(length_scale=self.L_w, sigma=self.sigma_w, airspeed=airspeed,
                      L_u=self.L_u, L_v=self.L_v, sigma_u=self.sigma_u,
                      sigma_v=self.sigma_v)  # fmt: skip


def _altitude(altitude) -> float:
    h = float(altitude)
    if not (MIN_ALTITUDE <= h <= MAX_ALTITUDE):
        raise ConfigError(f"altitude = {altitude!r} m is outside the turbulence model's range "
                          f"{MIN_ALTITUDE:.4g}..{MAX_ALTITUDE:.6g} m (10..80000 ft, "
                          "MIL-F-8785C)")  # fmt: skip
    return h


def _probability(probability) -> float:
    p = float(probability)
    if not (0.0 < p < 1.0):
        raise ConfigError(f"probability = {probability!r} must be within (0, 1)")
    return p


def low_altitude_field(altitude: float, w20: float) -> TurbulenceField:
    """MIL-F-8785C 3.7.2.3 at ``altitude`` (m, 10..1000 ft) with wind speed ``w20`` (m/s) at
    20 ft: formulas in the module docstring."""
    h = _altitude(altitude)
    if h > LOW_ALTITUDE_TOP * (1.0 + 1e-12):
        raise ConfigError(f"altitude = {altitude!r} m is above the low-altitude model "
                          f"(<= {LOW_ALTITUDE_TOP:g} m = 1000 ft)")  # fmt: skip
    if not (math.isfinite(w20) and w20 >= 0.0):
        raise ConfigError(f"w20 = {w20!r} m/s must be finite and >= 0")
    hf = h / FT
    f = 0.177 + 0.000823 * hf
    sw = 0.1 * w20
    L = hf / f**1.2 * FT
    return TurbulenceField(sw / f**0.4, sw / f**0.4, sw, L, L, h)


def medium_high_sigma(altitude: float, probability: float) -> float:
    """sigma (m/s) exceeded with ``probability`` at ``altitude`` (m) by the curves of Fig. 7
    ("poe-loglinear", module docstring); any altitude of the model (below 2000 ft it is the
    curves' reading, not the field flown there: :func:`turbulence_field`)."""
    h, p = _altitude(altitude), _probability(probability)
    curves = np.array([np.interp(h, _ALT, row) for row in _SIG])
    return float(_sigma_of_curves(curves, math.log10(p)))


def _sigma_of_curves(curves, logp):
    """sigma at log10 probability ``logp`` from the curves' sigmas at one altitude: log10 P
    linear in sigma, extrapolated beyond the curves; 0 above P(any turbulence)."""
    if logp >= math.log10(_turbulent_fraction(curves)):
        return 0.0
    i = int(np.searchsorted(-_LOGP, -logp))  # first curve with log10 P <= logp
    i = min(max(i, 1), len(_LOGP) - 1)
    s0, s1, l0, l1 = curves[i - 1], curves[i], _LOGP[i - 1], _LOGP[i]
    if s1 == s0:
        return float(s1)
    return max(0.0, float(s0 + (logp - l0) * (s1 - s0) / (l1 - l0)))


def _turbulent_fraction(curves) -> float:
    zero = np.nonzero(curves <= 0.0)[0]
    if len(zero):
        return float(POE_PROBABILITIES[zero[-1]])
    s0, s1 = curves[0], curves[1]
    return min(1.0, float(10.0 ** (_LOGP[0] + s0 * (_LOGP[0] - _LOGP[1]) / (s1 - s0))))


def w20_at_probability(probability: float) -> float:
    """W20 (m/s) exceeded with ``probability`` by the "w20-levels" reading (module docstring:
    log10 P linear in W20 through light 1e-2 / 15 kt, moderate 1e-3 / 30 kt, severe 1e-5 /
    45 kt, extrapolated; 0 for P >= 0.1)."""
    p = math.log10(_probability(probability))
    (w1, p1), (w2, p2), (w3, p3) = W20_LEVELS_KT.values()
    lp1, lp2, lp3 = math.log10(p1), math.log10(p2), math.log10(p3)
    if p >= lp2:
        w = w1 + (p - lp1) * (w2 - w1) / (lp2 - lp1)
    else:
        w = w2 + (p - lp2) * (w3 - w2) / (lp3 - lp2)
    return max(0.0, w) * KT


def turbulence_field(altitude: float, probability: float) -> TurbulenceField:
    """The field of turbulence level ``probability`` (exceedance probability, (0, 1)) at
    ``altitude`` (m): the low-altitude model with W20 of that probability ("w20-levels") up to
    1000 ft, Fig. 7 and L = 1750 ft from 2000 ft, linear in h between (MIL-F-8785C 3.7.2)."""
    h, p = _altitude(altitude), _probability(probability)
    if h <= LOW_ALTITUDE_TOP:
        return low_altitude_field(h, w20_at_probability(p))
    sigma = medium_high_sigma(max(h, MEDIUM_ALTITUDE_BASE), p)
    high = TurbulenceField(sigma, sigma, sigma, *(3 * (MEDIUM_HIGH_SCALE,)))
    if h >= MEDIUM_ALTITUDE_BASE:
        return high
    low = low_altitude_field(LOW_ALTITUDE_TOP, w20_at_probability(p))
    f = (h - LOW_ALTITUDE_TOP) / (MEDIUM_ALTITUDE_BASE - LOW_ALTITUDE_TOP)
    return TurbulenceField(*((1.0 - f) * a + f * b for a, b in zip(low, high, strict=True)))


def sigma_w(altitude: float, probability: float) -> float:
    """Vertical intensity sigma_w (m/s) of level ``probability`` at ``altitude`` (m)."""
    return turbulence_field(altitude, probability).sigma_w


def turbulence_probability(altitude: float) -> float:
    """P(any turbulence) at ``altitude`` (m): the largest level with sigma_w > 0 there
    (module docstring)."""
    h = _altitude(altitude)
    high = _turbulent_fraction(np.array([np.interp(max(h, MEDIUM_ALTITUDE_BASE), _ALT, row)
                                         for row in _SIG]))  # fmt: skip
    low = W20_LEVELS_KT["light"][1] * 10.0  # W20 = 0 at P = 0.1 ("w20-levels")
    if h <= LOW_ALTITUDE_TOP:
        return low
    return high if h >= MEDIUM_ALTITUDE_BASE else max(low, high)


def exceedance_probability(sigma: float, altitude: float) -> float:
    """P(sigma_w > ``sigma``) at ``altitude`` (m): the level whose sigma_w there is ``sigma``
    (m/s), by bisection in log10 P (sigma_w falls monotonically with the level);
    :func:`turbulence_probability` for sigma = 0."""
    h = _altitude(altitude)
    s = float(sigma)
    if not (math.isfinite(s) and s >= 0.0):
        raise ConfigError(f"sigma = {sigma!r} m/s must be finite and >= 0")
    p0 = turbulence_probability(h)
    if s == 0.0:
        return p0
    lo, hi = -12.0, math.log10(p0)  # sigma_w(10^lo) > s >= sigma_w(10^hi) = 0 (or close)
    if sigma_w(h, 10.0**lo) <= s:
        return 10.0**lo
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if sigma_w(h, 10.0**mid) > s:
            lo = mid
        else:
            hi = mid
    return 10.0 ** (0.5 * (lo + hi))


def turbulence_level(sigma: float, altitude: float) -> float:
    """Alias of :func:`exceedance_probability`: the level (exceedance probability) of the
    field whose sigma_w at ``altitude`` is ``sigma``."""
    return exceedance_probability(sigma, altitude)


# --------------------------------------------------------------------- a field along a path
#: Relative width of the scale-length bins of :func:`field_along` (a record switches its
#: discretised filter when L moves by more than this).
L_BIN = 0.02
#: Altitude spacing (m) at which :func:`field_along` evaluates the field (linear between).
ALTITUDE_STEP = 5.0


class FieldProfile(NamedTuple):
    """The deterministic part of :func:`field_along`: the unit filters' arrays (P_chol of the
    first sample's filter, Ad and Q_chol stacked per scale-length bin, C), the bin of each
    sample and its (sigma_u, sigma_v, sigma_w) (m/s)."""

    P_chol: np.ndarray
    Ad: np.ndarray
    Q_chol: np.ndarray
    C: np.ndarray
    index: np.ndarray
    scale: np.ndarray

    def record(self, seed) -> np.ndarray:
        """Gust record (n, 3) of the draws ``rng.standard_normal((n, 5))`` of ``seed``."""
        noise = np.random.default_rng(seed).standard_normal((len(self.index),
                                                             self.Ad.shape[1]))  # fmt: skip
        return varying_record_core(self.P_chol, self.Ad, self.Q_chol, self.C, self.index,
                                   self.scale, noise)  # fmt: skip


def field_profile(altitudes, probability: float, airspeed: float, dt: float) -> FieldProfile:
    """:class:`FieldProfile` of a flight through ``altitudes`` (n,) (m) sampled every ``dt``
    (s) at ``airspeed`` (m/s) in turbulence level ``probability`` (:func:`field_along`)."""
    from freewing.environment.turbulence import Dryden

    h = np.clip(np.asarray(altitudes, dtype=float), MIN_ALTITUDE, MAX_ALTITUDE)
    # the field on a grid of ALTITUDE_STEP over the altitudes flown, linear between
    grid = np.arange(h.min(), h.max() + ALTITUDE_STEP, ALTITUDE_STEP)
    table = np.array([turbulence_field(min(x, MAX_ALTITUDE), probability) for x in grid])
    values = np.column_stack([np.interp(h, grid, col) for col in table.T])
    scale, lengths = values[:, :3], values[:, 3:]
    key = np.round(np.log(lengths) / math.log1p(L_BIN)).astype(np.int64)
    _, index = np.unique(key, axis=0, return_inverse=True)
    index = np.ascontiguousarray(index.ravel())
    kernels = []
    for b in range(int(index.max()) + 1):
        L = lengths[index == b].mean(axis=0)
        kernels.append(Dryden(length_scale=L[2], sigma=1.0, airspeed=airspeed, L_u=L[0],
                              L_v=L[1]).kernel_arrays(dt))  # fmt: skip
    return FieldProfile(kernels[int(index[0])].P_chol,
                        np.ascontiguousarray(np.stack([k.Ad for k in kernels])),
                        np.ascontiguousarray(np.stack([k.Q_chol for k in kernels])),
                        np.ascontiguousarray(kernels[0].C), index,
                        np.ascontiguousarray(scale))  # fmt: skip


def field_along(altitudes, probability: float, airspeed: float, dt: float, seed):
    """Gust record (n, 3) of (u, v, w) in m/s at spacing ``dt`` (s) for a flight through
    ``altitudes`` (n,) (m) in turbulence level ``probability``, at ``airspeed`` (m/s, frozen
    field). The unit-intensity Dryden filters (:class:`~.turbulence.Dryden`, exact
    discretisation) run with the scale lengths of the altitude of each sample, binned to
    :data:`L_BIN` relative width (a bin's filter has its samples' mean L; the state carries
    over at a switch), the field evaluated every :data:`ALTITUDE_STEP` m and linear between;
    their output is scaled by the sample's sigma_u, sigma_v, sigma_w. With a constant field it
    is :meth:`Dryden.sample` of that field's spectra: the same draws (``seed``: int or
    Generator, ``rng.standard_normal((n, 5))``) give the unit record scaled."""
    return field_profile(altitudes, probability, airspeed, dt).record(seed)


@njit(cache=True)
def varying_record_core(P_chol, Ad, Lq, C, index, scale, noise):
    """Gust record (n, 3): the unit filter's state x_0 = P_chol noise[0], x_k = Ad[i] x_{k-1}
    + Lq[i] noise[k] with i = index[k], gust_k = scale[k] * (C x_k) (compiled)."""
    n, nx = noise.shape
    gust = np.empty((n, C.shape[0]))
    x = np.zeros(nx)
    x_new = np.empty(nx)
    for k in range(n):
        A = Ad[index[k]]
        L = P_chol if k == 0 else Lq[index[k]]
        for i in range(nx):
            acc = 0.0
            for j in range(nx):
                acc += (0.0 if k == 0 else A[i, j] * x[j]) + L[i, j] * noise[k, j]
            x_new[i] = acc
        x, x_new = x_new, x
        for i in range(C.shape[0]):
            acc = 0.0
            for j in range(nx):
                acc += C[i, j] * x[j]
            gust[k, i] = scale[k, i] * acc
    return gust
