"""Confidence intervals for Monte Carlo results (all at ``level``, default 0.95, two-sided).

- Mean: Student-t interval mean +- t_{(1+level)/2, n-1} s / sqrt(n) (e.g. Montgomery & Runger,
  *Applied Statistics and Probability for Engineers*, sec. 8.2); assumes independent runs, and
  is accurate for large n whatever the distribution (central limit theorem).
- Percentiles: distribution-free order-statistic interval [X_(l), X_(u)], with the ranks from
  the binomial distribution of the number of runs below the percentile, B ~ Bin(n, q):
  P(X_(l) <= xi_q < X_(u)) = P(l <= B <= u - 1) >= level (Hahn & Meeker, *Statistical
  Intervals*, 1991, sec. 5.2; Conover, *Practical Nonparametric Statistics*, sec. 3.2). Exact
  coverage for any continuous distribution, no resampling; a bound that needs a rank outside
  1..n is infinite (too few runs). The point estimate is the order statistic X_(ceil(n q))
  (the inverse of the empirical CDF).
- Fractions: Clopper-Pearson exact binomial interval.
- Paired differences (two variants flown through the same turbulence): the t-interval of the
  per-run differences, which removes the run-to-run spread common to both.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def mean_interval(x, level: float = 0.95) -> dict:
    """{"n", "mean", "std", "ci": [lo, hi]} of the finite values of x (ci NaN for n < 2)."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return {"n": 0, "mean": math.nan, "std": math.nan, "ci": [math.nan, math.nan]}
    mean = float(x.mean())
    if n < 2:
        return {"n": 1, "mean": mean, "std": math.nan, "ci": [math.nan, math.nan]}
    sd = float(x.std(ddof=1))
    half = float(stats.t.ppf(0.5 + level / 2, n - 1)) * sd / math.sqrt(n)
    return {"n": n, "mean": mean, "std": sd, "ci": [mean - half, mean + half]}


def quantile_interval(x, q: float, level: float = 0.95) -> dict:
    """{"value", "ci": [lo, hi]} of the q-quantile (0 < q < 1) of the non-NaN values of x
    (+-inf allowed, e.g. "never settled" = +inf); order statistics (module docstring)."""
    x = np.sort(np.asarray(x, float)[~np.isnan(np.asarray(x, float))])
    n = len(x)
    if n == 0:
        return {"value": math.nan, "ci": [math.nan, math.nan]}
    value = float(x[max(1, math.ceil(n * q - 1e-12)) - 1])
    a = (1.0 - level) / 2
    lo_rank = int(stats.binom.ppf(a, n, q))  # P(B <= lo_rank - 1) < a
    hi_rank = int(stats.binom.ppf(1.0 - a, n, q)) + 1  # P(B >= hi_rank) <= a
    lo = float(x[lo_rank - 1]) if lo_rank >= 1 else -math.inf
    hi = float(x[hi_rank - 1]) if hi_rank <= n else math.inf
    return {"value": value, "ci": [lo, hi]}


def proportion_interval(k: int, n: int, level: float = 0.95) -> dict:
    """{"k", "n", "fraction", "ci"}: Clopper-Pearson interval of k successes in n trials."""
    if n == 0:
        return {"k": 0, "n": 0, "fraction": math.nan, "ci": [math.nan, math.nan]}
    a = (1.0 - level) / 2
    lo = 0.0 if k == 0 else float(stats.beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(stats.beta.ppf(1 - a, k + 1, n - k))
    return {"k": int(k), "n": int(n), "fraction": k / n, "ci": [lo, hi]}


def runs_for_lower_bound(p: float, level: float = 0.95) -> int:
    """Fewest runs n whose Clopper-Pearson ``level`` interval (:func:`proportion_interval`) can
    have its lower bound at or above ``p`` (0 < p < 1): all n delivered, lower bound
    ((1 - level) / 2)^(1/n) >= p, i.e. n >= ln((1 - level) / 2) / ln p (72 for p = 0.95)."""
    return math.ceil(math.log((1.0 - level) / 2.0) / math.log(p) - 1e-12)


def paired_difference(a, b, level: float = 0.95) -> dict:
    """:func:`mean_interval` of a - b over the pairs where both are finite."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    both = np.isfinite(a) & np.isfinite(b)
    return mean_interval(a[both] - b[both], level)
