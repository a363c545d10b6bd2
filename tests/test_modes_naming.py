"""freewing.analysis.modes on synthetic linear models whose eigenstructure is known by
construction: each mode lives in its own block of states, so its eigenvalue, its eigenvector
(hence its name) and its damping, frequency, period and time to half are known exactly
(definitions: Etkin & Reid, *Dynamics of Flight*, sec. 4.2)."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

from freewing import STATE_NAMES
from freewing.analysis.modes import find, modes

V = 150.0


def _pair(A, a, b, n, w, k):
    """Block on states (a, b) with eigenvalues n +- i w and eigenvector (k, i): |a| / |b| = k."""
    i, j = STATE_NAMES.index(a), STATE_NAMES.index(b)
    A[i, i], A[i, j], A[j, i], A[j, j] = n, w * k, -w / k, n


def _single(A, a, n):
    i = STATE_NAMES.index(a)
    A[i, i] = n


def _system(A):
    return control.ss(A, np.zeros((14, 1)), np.zeros((1, 14)), 0.0, states=list(STATE_NAMES))


@pytest.fixture(scope="module")
def first():
    """x, y: zero columns (integrators, removed; x's row is not zero: x_dot = u); the other
    12 states in 8 modes."""
    A = np.zeros((14, 14))
    A[STATE_NAMES.index("x"), STATE_NAMES.index("u")] = 1.0
    _pair(A, "u", "q", -0.01, 0.05, 1.0)  # speed (q is not measured): phugoid
    _pair(A, "w", "p", -2.0, 3.0, 1.0)  # alpha: short period
    _pair(A, "theta_w", "s", -4.0, 12.0, 1.0)  # hinge angle only: wing mode
    _pair(A, "v", "r", -0.3, 1.5, 1.0)  # sideslip: dutch roll
    _single(A, "theta", -0.7)  # pitch attitude only, real
    _single(A, "phi", -3.0)  # lateral, fast real
    _single(A, "psi", -0.01)  # lateral, slow real
    _single(A, "z", -5e-7)  # below the zero threshold (kept: > 1e-9 x max |A|), altitude only
    return modes(_system(A), airspeed=V)


EXPECTED = {  # name: (n, w)
    "phugoid": (-0.01, 0.05), "short_period": (-2.0, 3.0), "wing": (-4.0, 12.0),
    "dutch_roll": (-0.3, 1.5), "pitch_subsidence": (-0.7, 0.0), "roll_subsidence": (-3.0, 0.0),
    "spiral": (-0.01, 0.0), "altitude": (-5e-7, 0.0),
}  # fmt: skip


def test_names_of_constructed_modes(first):
    assert sorted(m.name for m in first) == sorted(EXPECTED)


def test_numbers_follow_their_definitions(first):
    for name, (n, w) in EXPECTED.items():
        m = find(first, name)
        wn = math.hypot(n, w)
        assert m.eigenvalue_real == pytest.approx(n, rel=1e-9)
        assert m.eigenvalue_imag == pytest.approx(w, rel=1e-9, abs=1e-12)
        assert m.natural_frequency == pytest.approx(wn, rel=1e-9)
        if name != "altitude":
            assert m.damping == pytest.approx(-n / wn, rel=1e-9)
            assert m.time_to_half == pytest.approx(math.log(2) / -n, rel=1e-9)
        else:  # |lambda| below the zero threshold: no damping, neutral
            assert math.isnan(m.damping) and m.time_to_half is None
        assert (m.period is None) == (w == 0.0)
        if w:
            assert m.period == pytest.approx(2 * math.pi / w, rel=1e-9)
    freqs = [m.natural_frequency for m in first]
    assert freqs == sorted(freqs, reverse=True)


def test_dominant_measures(first):
    assert find(first, "phugoid").dominant[0] == "speed"
    assert find(first, "short_period").dominant[0] == "alpha"
    assert find(first, "wing").dominant[0] == "theta_w"
    assert find(first, "dutch_roll").dominant[0] == "beta"
    assert find(first, "altitude").dominant[0] == "z"


def test_other_names():
    """Neutral (a zero eigenvalue of a speed state), altitude (z dominates a non-zero root),
    wing and speed subsidences; and a growing mode's negative time to double."""
    A = np.zeros((14, 14))
    _single(A, "u", 4e-7)  # zero eigenvalue, speed only: neutral
    _single(A, "z", -0.5)  # altitude, real
    _single(A, "theta_w", -6.0)  # hinge angle only, real
    _single(A, "w", 0.2)  # growing, alpha only
    _single(A, "q", 0.2)  # growing, a rate only (no measure): named by the last rule
    ms = modes(_system(A), airspeed=V)
    names = sorted(m.name for m in ms)
    assert names == sorted(["neutral", "altitude", "wing_subsidence", "pitch_divergence",
                            "pitch_divergence"]), names  # fmt: skip
    growing = [m for m in ms if m.eigenvalue_real > 0.1]
    assert len(growing) == 2 and all(m.time_to_half == pytest.approx(-math.log(2) / 0.2)
                                     for m in growing)  # fmt: skip
    assert all(m.unstable and m.label == "pitch divergence" for m in growing)
    assert not any(m.unstable for m in ms if m not in growing)
    B = np.zeros((14, 14))
    _single(B, "u", -0.05)  # speed only, real
    assert [m.name for m in modes(_system(B), airspeed=V)] == ["speed_subsidence"]
    _single(B, "u", 0.05)  # the same, growing: a divergence
    assert [m.name for m in modes(_system(B), airspeed=V)] == ["speed_divergence"]


def test_a_growing_oscillation_is_labelled_unstable():
    A = np.zeros((14, 14))
    _pair(A, "w", "p", 0.5, 3.0, 1.0)  # alpha pair, growing
    (m,) = modes(_system(A), airspeed=V)
    assert m.name == "short_period" and m.unstable and m.label == "short period (unstable)"


def test_find_names_the_missing_mode(first):
    with pytest.raises(KeyError, match="spiral_x"):
        find(first, "spiral_x")


def _modal(A, states, eigenvalues, vectors):
    """Block on ``states`` with the given real eigenvalues and eigenvectors (columns)."""
    idx = [STATE_NAMES.index(s) for s in states]
    S = np.asarray(vectors, float)
    A[np.ix_(idx, idx)] = S @ np.diag(eigenvalues) @ np.linalg.inv(S)


def test_mixed_eigenvectors_are_named_by_the_sums_of_their_measures():
    """A zero root whose z measure (0.5) is below the sum of the others (0.4 + 0.4) but above
    their product is neutral, not altitude; a root with pitch attitude 1 and sideslip 0.5 is
    longitudinal (the sum of the longitudinal measures counts theta)."""
    A = np.zeros((14, 14))
    _modal(A, ["z", "phi", "theta"], [-5e-7, -1.0, -2.0],
           [[0.5 * V, 0.0, 0.0], [0.4, 1.0, 0.0], [0.4, 0.0, 1.0]])  # fmt: skip
    names = {round(m.eigenvalue_real, 6): m.name for m in modes(_system(A), airspeed=V)}
    assert names == {-0.0: "neutral", -1.0: "spiral", -2.0: "pitch_subsidence"}, names
    B = np.zeros((14, 14))
    _modal(B, ["theta", "v"], [-3.0, -0.5], [[1.0, 0.0], [0.5 * V, 1.0]])
    names = {round(m.eigenvalue_real, 6): m.name for m in modes(_system(B), airspeed=V)}
    assert names == {-3.0: "pitch_subsidence", -0.5: "spiral"}, names


def test_a_nearly_real_pair_is_not_oscillatory():
    """Imaginary parts up to 1e-9 1/s count as real (numerical noise of a real root)."""
    A = np.zeros((14, 14))
    _pair(A, "w", "p", -2.0, 1e-10, 1.0)
    ms = modes(_system(A), airspeed=V)
    assert [m.name for m in ms] == ["pitch_subsidence"], ms  # the pair counts once
