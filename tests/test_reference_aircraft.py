"""The shipped aircraft are the paper's: Table 1 with zero sweep (the reference) and as printed
(table1-swept), each calibrated to the paper's four trim values by c-bar, the wing zero-lift
angle, the tail incidence and C_D0 (no body moment); the calibration and the readings' c-bar."""

from __future__ import annotations

import pytest

import freewing as fw
from freewing.analysis.calibrate import CalibrationError, calibrate, trim_values, with_chord
from freewing.claims.paper import TRIM, TRIM_TOLERANCE
from freewing.cli import main
from freewing.study.readings import chord_from_hinge_balance

PAPER = {p.key: p.value for p in TRIM}


@pytest.mark.parametrize("name", ["reference", "table1-swept"])
def test_reference_aircraft_trims_to_the_paper_within_half_percent(name):
    got = trim_values(fw.Aircraft.reference(name))
    for key, value in PAPER.items():
        assert abs(got[key] / value - 1.0) <= TRIM_TOLERANCE, (key, got[key], value)
        assert got[key] == pytest.approx(value, rel=1e-5)  # calibrated to 6 digits


def test_default_reference_is_the_unswept_aircraft_without_body_moment():
    ref = fw.Aircraft.reference()
    assert ref == fw.Aircraft.reference("reference")
    assert ref.hinge.sweep_deg == 0.0 and ref.body.cm0 == 0.0 and ref.wing.cm_ac == 0.0
    swept = fw.Aircraft.reference("table1-swept")
    assert swept.hinge.sweep_deg == 10.0 and swept.body.cm0 == 0.0
    # the M0 balance gives a shorter chord when the swept hinge moves the ac aft
    assert swept.wing.mac < ref.wing.mac


def test_with_chord_scales_the_table_1_lengths_only():
    ref = fw.Aircraft.reference()
    new = with_chord(ref, 2.0 * ref.wing.mac)
    assert new.hinge.position[0] == pytest.approx(2.0 * ref.hinge.position[0])
    assert new.wing_half.cg[0] == pytest.approx(2.0 * ref.wing_half.cg[0])
    assert new.wing.ac[0] == pytest.approx(2.0 * ref.wing.ac[0])
    assert new.wing_half.cg[1:] == ref.wing_half.cg[1:] and new.wing.area == ref.wing.area


def test_calibration_recovers_a_perturbed_knob():
    """Detune the reference's c-bar and tail incidence; calibrating by c-bar restores them."""
    ref = fw.Aircraft.reference()
    off = with_chord(ref, 0.5).replace(**{"tail.incidence_deg": 0.5})
    cal = calibrate(off, PAPER, m0_by="chord")
    assert cal.knobs["wing.mac"] == pytest.approx(ref.wing.mac, rel=1e-4)
    assert cal.knobs["tail.incidence_deg"] == pytest.approx(ref.tail.incidence_deg, abs=1e-3)
    assert max(abs(e) for e in cal.relative_errors().values()) < 1e-4


def test_calibration_by_a_body_moment_at_the_hinge_balance_chord():
    """The reading "M0 by a body C_m0": c-bar from the hinge balance with the tail unloaded,
    M0 = c (m g / 8 - 2 m_w g 3/8) = 0.5497 m for the paper's numbers; C_m0 then closes M0."""
    ref = fw.Aircraft.reference()
    cbar = chord_from_hinge_balance(ref, PAPER["hinge_moment"])
    g = 9.80665
    assert cbar == pytest.approx(PAPER["hinge_moment"] / (250 * g / 8 - 50 * g * 3 / 8), rel=1e-5)
    cal = calibrate(with_chord(ref, cbar), PAPER, m0_by="cm0")
    assert cal.aircraft.wing.mac == pytest.approx(cbar)
    assert cal.aircraft.body.cm0 != 0.0


def test_calibration_that_cannot_match_says_which_value():
    ref = fw.Aircraft.reference()
    with pytest.raises(CalibrationError, match="m0_by"):
        calibrate(ref, PAPER, m0_by="elevator")
    with pytest.raises(CalibrationError, match="lacks"):
        calibrate(ref, {"thrust": 623.0})


@pytest.mark.parametrize("name", ["reference", "table1-swept"])
def test_init_writes_the_named_aircraft(tmp_path, name):
    path = tmp_path / f"{name}.toml"
    assert main(["init", str(path), "--aircraft", name]) == 0
    assert fw.Aircraft.from_toml(path) == fw.Aircraft.reference(name)
    assert path.read_text().startswith("#")


def test_init_unknown_aircraft_is_a_clear_error(tmp_path, capsys):
    assert main(["init", str(tmp_path / "x.toml"), "--aircraft", "bar"]) != 0
    err = capsys.readouterr().err
    assert "'bar'" in err and "table1-swept" in err
    assert not (tmp_path / "x.toml").exists()
