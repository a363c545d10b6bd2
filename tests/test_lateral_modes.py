"""Lateral modes free against fixed wing, beside their textbook approximations (Etkin & Reid,
Cook): roll subsidence L_p, spiral -E/D, dutch roll from the sideslip-yaw pair."""

from __future__ import annotations

import numpy as np
import pytest

from freewing.analysis.lateral_modes import LATERAL_MODES, approximations, lateral_block
from freewing.analysis.linearize import linearize
from freewing.analysis.modes import find, modes
from freewing.analysis.study import free_and_fixed
from freewing.config import Aircraft

VARIANTS = {"reference": {}, "dihedral 5 deg": {"hinge.dihedral_deg": 5.0},
            "large fin": {"fin.area": 0.4}}  # fmt: skip


@pytest.fixture(scope="module", params=list(VARIANTS))
def linear_pair(request):
    ac = Aircraft.reference().replace(**VARIANTS[request.param])
    return [linearize(m, t) for m, t in free_and_fixed(ac, 150.0)]


def test_approximations_beside_the_full_modes(linear_pair):
    """Roll within 1 %, spiral within 5 %, the dutch roll's natural frequency within 5 % and
    its real part within 25 % (the two-degree-of-freedom dutch roll leaves out the roll
    coupling, which the dihedral effect strengthens)."""
    for lin in linear_pair:
        full = modes(lin)
        approx = approximations(lin)
        for name in LATERAL_MODES:
            m = find(full, name)
            lam, a = complex(m.eigenvalue_real, m.eigenvalue_imag), approx[name]
            if name == "roll_subsidence":
                assert a.real == pytest.approx(lam.real, rel=0.01)
            elif name == "spiral":
                assert a.real == pytest.approx(lam.real, rel=0.05)
            else:
                assert abs(a) == pytest.approx(abs(lam), rel=0.05)
                assert a.real == pytest.approx(lam.real, rel=0.25)


def test_free_and_fixed_wing_share_the_lateral_modes(linear_pair):
    """The hinge motion is symmetric, so it does not enter the lateral block: the lateral modes
    of the free and the fixed wing at the same trim coincide (to the linearization's
    finite-difference accuracy), while the longitudinal ones differ."""
    free, fixed = linear_pair
    np.testing.assert_allclose(lateral_block(free), lateral_block(fixed), rtol=1e-7, atol=1e-9)
    i_free = [list(free.state_labels).index(s) for s in ("v", "p", "r", "phi")]
    others = [i for i in range(free.nstates) if i not in i_free]
    assert np.abs(np.asarray(free.A)[np.ix_(i_free, others)]).max() < 1e-6
    for name in LATERAL_MODES:
        assert find(modes(free), name).eigenvalue_real == pytest.approx(
            find(modes(fixed), name).eigenvalue_real, rel=1e-6)
    assert find(modes(free), "short_period").damping != pytest.approx(
        find(modes(fixed), "short_period").damping, rel=0.05)
