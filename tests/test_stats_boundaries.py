"""Issue 30 item 5: the statistics at their boundaries, against scipy computed independently.
Clopper-Pearson at k = 0, k = n and between (scipy's ``binomtest(...).proportion_ci(method=
"exact")``), the t-interval (``scipy.stats.t.interval``), the order-statistic ranks of the
percentile interval (each tail at most (1 - level)/2, and no tighter rank would do), and the
weather availability's "largest sigma with P >= level" with a value exactly at the level."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from freewing.campaigns.stats import (
    mean_interval,
    paired_difference,
    proportion_interval,
    quantile_interval,
)
from freewing.campaigns.weather import availability, crossing


@pytest.mark.parametrize("n", [1, 2, 7, 20, 200])
@pytest.mark.parametrize("level", [0.9, 0.95, 0.99])
def test_clopper_pearson_matches_scipy_at_every_k(n, level):
    for k in sorted({0, 1, n // 2, n - 1, n}):
        ours = proportion_interval(k, n, level)
        ci = stats.binomtest(k, n).proportion_ci(confidence_level=level, method="exact")
        assert ours["ci"] == pytest.approx([ci.low, ci.high], rel=1e-9, abs=1e-12), (k, n)
        assert ours["fraction"] == k / n and (ours["k"], ours["n"]) == (k, n)


def test_clopper_pearson_ends_are_exact():
    """k = 0: the lower bound is 0 and the upper one solves (1 - p)^n = a; k = n mirrors it."""
    a = 0.025
    for n in (1, 5, 20):
        lo = proportion_interval(0, n)["ci"]
        hi = proportion_interval(n, n)["ci"]
        assert lo[0] == 0.0 and lo[1] == pytest.approx(1 - a ** (1 / n), rel=1e-12)
        assert hi[1] == 1.0 and hi[0] == pytest.approx(a ** (1 / n), rel=1e-12)
    assert all(math.isnan(v) for v in proportion_interval(0, 0)["ci"])


@pytest.mark.parametrize("level", [0.9, 0.95])
def test_t_interval_matches_scipy(level):
    x = np.array([1.0, 2.5, 2.0, 4.0, np.nan, 3.0, np.inf])
    finite = x[np.isfinite(x)]
    ours = mean_interval(x, level)
    lo, hi = stats.t.interval(level, len(finite) - 1, loc=finite.mean(),
                              scale=stats.sem(finite))
    assert ours["n"] == 5 and ours["mean"] == pytest.approx(finite.mean())
    assert ours["std"] == pytest.approx(np.std(finite, ddof=1))
    assert ours["ci"] == pytest.approx([lo, hi], rel=1e-12)
    one = mean_interval([3.0])
    assert one["n"] == 1 and one["mean"] == 3.0 and all(math.isnan(v) for v in one["ci"])


def test_paired_difference_uses_only_complete_pairs():
    a = np.array([1.0, 2.0, np.nan, 5.0, 4.0])
    b = np.array([0.5, 1.0, 1.0, np.inf, 3.0])
    d = paired_difference(a, b)
    assert d == mean_interval([0.5, 1.0, 1.0])


@pytest.mark.parametrize("n", [5, 20, 59, 100])
@pytest.mark.parametrize("q", [0.1, 0.5, 0.9])
def test_percentile_interval_ranks_are_the_tightest_with_each_tail_within_alpha(n, q):
    """With the data 1..n the interval's ends are its ranks l, u; B ~ Bin(n, q) runs below
    the percentile: P(B <= l - 1) <= a and P(B >= u) <= a (coverage >= level), while the next
    tighter rank breaks its tail (l + 1, u - 1 would not do)."""
    a = 0.025
    b = stats.binom(n, q)
    x = np.arange(1.0, n + 1.0)
    rng = np.random.default_rng(n)
    lo, hi = quantile_interval(rng.permutation(x), q)["ci"]
    if math.isfinite(lo):
        l_rank = int(lo)
        assert b.cdf(l_rank - 1) <= a < b.cdf(l_rank)
    else:
        assert b.cdf(0) > a  # even rank 1 leaves too much below
    if math.isfinite(hi):
        u_rank = int(hi)
        assert b.sf(u_rank - 1) <= a < b.sf(u_rank - 2)
    else:
        assert b.sf(n - 1) > a
    assert quantile_interval(x, q)["value"] == max(1, math.ceil(n * q))


def test_percentile_value_is_the_inverse_of_the_empirical_cdf():
    x = [4.0, 1.0, 3.0, 2.0]
    assert [quantile_interval(x, q)["value"] for q in (0.25, 0.26, 0.5, 0.75, 0.99)] == [
        1.0, 2.0, 2.0, 3.0, 4.0]


def test_availability_counts_a_value_exactly_at_the_level():
    """19 of 20 runs at level 0.95: P = 0.95 meets it ("P >= level")."""
    s = (0.1, 0.5, 1.0)
    at = proportion_interval(19, 20)["fraction"]
    assert at == 0.95
    assert availability(s, [1.0, at, 0.9], 0.95) == 0.5
    assert availability(s, [1.0, 0.9499999, 1.0], 0.95) == 0.1  # below: stops, even if later
    assert availability(s, [at, at, at], 0.95) == 1.0
    assert availability(s, [0.94, 1.0, 1.0], 0.95) is None
    assert crossing(s, [1.0, at, 0.85], 0.95) == pytest.approx(0.5)  # leaves the level at 0.5
    assert crossing(s, [1.0, 0.9, 0.85], 0.95) == pytest.approx(0.1 + 0.4 * 0.05 / 0.1)
    assert crossing(s, [at, 0.9, 0.85], 0.95) == pytest.approx(0.1)
