"""Small kernels of freewing.core.eom against NumPy."""

from __future__ import annotations

import numpy as np
import pytest

from freewing.core import eom


@pytest.mark.parametrize("theta_w", [-1.3, -0.2, 0.0, 0.4, 2.5])
def test_trig_basis_and_its_derivative(theta_w):
    """b = (1, cos, sin, cos 2t, sin 2t) and db/dtheta_w, the latter also against a central
    difference of b (achieved 3e-11 with h = 1e-6)."""
    b, db = np.empty(5), np.empty(5)
    eom.trig_basis(theta_w, b, db)
    t = theta_w
    np.testing.assert_allclose(b, [1, np.cos(t), np.sin(t), np.cos(2 * t), np.sin(2 * t)],
                               rtol=0, atol=1e-15)  # fmt: skip
    np.testing.assert_allclose(db, [0, -np.sin(t), np.cos(t), -2 * np.sin(2 * t),
                                    2 * np.cos(2 * t)], rtol=0, atol=1e-15)  # fmt: skip
    h = 1e-6
    bp, bm, tmp = np.empty(5), np.empty(5), np.empty(5)
    eom.trig_basis(t + h, bp, tmp)
    eom.trig_basis(t - h, bm, tmp)
    np.testing.assert_allclose(db, (bp - bm) / (2 * h), rtol=0, atol=3e-10)


def test_combine_and_matvec():
    rng = np.random.default_rng(3)
    coef, b = rng.normal(size=(5, 4, 6)), rng.normal(size=5)
    out = np.empty((4, 6))
    eom.combine(coef, b, out)
    np.testing.assert_allclose(out, np.tensordot(b, coef, axes=1), rtol=1e-14, atol=1e-14)
    A, x, y = rng.normal(size=(4, 6)), rng.normal(size=6), np.empty(4)
    eom.matvec(A, x, y)
    np.testing.assert_allclose(y, A @ x, rtol=1e-14, atol=1e-14)
