"""The O(n) sliding peak-to-peak of the quasi-steady metric equals the direct window view."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from numpy.lib.stride_tricks import sliding_window_view

from freewing.scenarios.metrics import QUASI_STEADY_WINDOW, quasi_steady_index, sliding_ptp


def direct_quasi_steady_index(nz, dt, tolerance):
    """The O(n w) definition: np.ptp over every window of QUASI_STEADY_WINDOW."""
    n = max(1, int(round(QUASI_STEADY_WINDOW / dt)))
    if len(nz) <= n:
        return None
    ptp = np.ptp(sliding_window_view(nz, n + 1), axis=1)
    bad = np.flatnonzero(ptp > 2.0 * tolerance)
    if len(bad) == 0:
        return 0
    return None if bad[-1] == len(ptp) - 1 else int(bad[-1]) + 1


@settings(max_examples=200, deadline=None)
@given(arrays(np.float64, st.integers(1, 300),
              elements=st.floats(-1e3, 1e3, allow_nan=False)),  # fmt: skip
       st.integers(1, 60))
def test_sliding_ptp_equals_window_view(x, width):
    got = sliding_ptp(x, width)
    if width > len(x):
        assert len(got) == 0
        return
    np.testing.assert_array_equal(got, np.ptp(sliding_window_view(x, width), axis=1))


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.01, 0.02, 0.1, 0.3]),
       st.floats(1e-3, 0.05))
def test_quasi_steady_index_equals_direct(seed, dt, tol):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 8.0, dt)
    nz = 0.3 * np.exp(-t) * np.cos(7 * t) + 0.002 * rng.standard_normal(len(t))
    nz[rng.integers(len(t))] += rng.choice([0.0, 0.1])  # sometimes a late spike
    assert quasi_steady_index(nz, dt, tol) == direct_quasi_steady_index(nz, dt, tol)
