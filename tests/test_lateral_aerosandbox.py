"""Independent check of the built-in estimates: AeroSandbox (AeroBuildup and vortex lattice)
builds the same fixed-wing twin; every coefficient that differs by more than 15 % must be listed
with its reason in docs/lateral.md, and no other."""

from __future__ import annotations

import re
from pathlib import Path

import aerosandbox  # noqa: F401 - a declared test dependency: fail, never skip, without it
import pytest

from freewing.analysis import aerosandbox_backend as ab
from freewing.config import Aircraft

DOC = Path(__file__).resolve().parents[1] / "docs" / "lateral.md"


@pytest.fixture(scope="module")
def rows():
    return ab.comparison(Aircraft.reference())


def _documented():
    """{(method, coefficient)} listed as '- `buildup` `C_m_alpha`: reason' in docs/lateral.md."""
    text = DOC.read_text(encoding="utf-8")
    return {(m, c) for m, c in re.findall(r"^- `(buildup|vlm)` `(\w+)`: \S", text, re.M)}


def test_every_difference_over_15_percent_is_documented(rows):
    over = {(m, r["coefficient"]) for r in rows for m in ("buildup", "vlm") if r[f"over_{m}"]}
    assert over == _documented(), "docs/lateral.md must list exactly the differences > 15 %"


def test_signs_agree_where_the_derivative_is_not_near_zero(rows):
    """Both methods agree on the sign of every derivative that is clearly non-zero (C_n_beta of
    the whole aircraft is near zero, weathercock fin against Munk body: its sign is not
    compared)."""
    for r in rows:
        assert r["vlm"] * r["freewing_no_body"] > 0, r
        if r["coefficient"] != "C_n_beta":
            assert r["buildup"] * r["freewing"] > 0, r


def test_backend_overrides_make_a_valid_aircraft():
    ac = Aircraft.reference()
    over = ab.coefficient_overrides(ac)
    assert set(over) == {"wing.lift_slope", "tail.lift_slope", "fin.lift_slope"}
    new = ab.with_aerosandbox_estimates(ac)
    assert new.wing.lift_slope == over["wing.lift_slope"]
    # the vortex lattice of the isolated A = 6 wing: within 0.8 .. 1.05 of DATCOM's slope
    from freewing.aerodynamics.estimation import lift_slope_datcom

    datcom = lift_slope_datcom(ac.wing.aspect_ratio, ac.hinge.sweep)
    assert 0.8 * datcom < over["wing.lift_slope"] < 1.05 * datcom
