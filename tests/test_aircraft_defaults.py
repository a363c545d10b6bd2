"""Issue 30 item 7: the aircraft data the reference aircraft leaves at its defaults (an Oswald
factor of 0.8, no C_m_ac, a 2 pi section slope, design Mach 0, an unswept tail, a fin
dynamic-pressure ratio of 1, ...), where a term multiplied instead of divided, or a default
read instead of the file's value, changes nothing on the shipped aircraft. Each entry of the
parameter vector is computed here by hand from its cited formula on an aircraft with every one
of those values changed."""

from __future__ import annotations

import math

import pytest

from freewing.aerodynamics.parameters import AERO_INDEX, aero_parameters_of
from freewing.config import Aircraft

CHANGED = {
    "wing.oswald_factor": 0.7, "wing.cm_ac": -0.03, "wing.section_lift_slope": 5.8,
    "wing.design_mach": 0.3, "tail.elevator_effectiveness": 0.55, "tail.sweep_deg": 15.0,
    "fin.dynamic_pressure_ratio": 0.85, "body.cm_q": -0.4,
    "propulsion.position": [0.3, 0.02, 0.1], "lateral.aileron_chord_ratio": 0.3,
    "lateral.aileron_span": [0.5, 0.9], "lateral.rudder_chord_ratio": 0.35,
    "aerodynamic_model.compressibility": "prandtl-glauert",
}  # fmt: skip


@pytest.fixture(scope="module")
def changed():
    ref = Aircraft.reference()
    for key in CHANGED:  # each is at its default on the reference aircraft
        section, name = key.split(".")
        field = type(getattr(ref, section)).model_fields[name]
        assert getattr(getattr(ref, section), name) == field.get_default(), key
    ac = ref.replace(**CHANGED)
    ap, _ = aero_parameters_of(ac)
    return ac, {k: ap[i] for k, i in AERO_INDEX.items()}


def datcom(aspect, sweep, mach, kappa=1.0):
    """C_L_alpha = 2 pi A / (2 + sqrt(4 + (A beta / kappa)^2 (1 + tan^2 Lambda / beta^2)))
    (USAF DATCOM, as in Roskam, Airplane Design VI, ch. 8)."""
    beta = math.sqrt(1.0 - mach**2)
    return 2 * math.pi * aspect / (2 + math.sqrt(4 + (aspect * beta / kappa) ** 2
                                                 * (1 + math.tan(sweep) ** 2 / beta**2)))


def flap(E):
    """Glauert plain flap: tau = 1 - (theta - sin theta)/pi, cos theta = 2E - 1."""
    th = math.acos(2 * E - 1)
    return 1 - (th - math.sin(th)) / math.pi


def test_lift_slopes_downwash_and_induced_drag(changed):
    ac, p = changed
    A, M, sweep = ac.wing.span**2 / ac.wing.area, 0.3, ac.hinge.sweep
    kappa = 5.8 / (2 * math.pi)
    a_w = datcom(A, sweep, M, kappa)
    assert p["CLa_w"] == pytest.approx(a_w, rel=1e-13)
    assert p["CLa_h"] == pytest.approx(datcom(ac.tail.span**2 / ac.tail.area,
                                              math.radians(15.0), M), rel=1e-13)
    assert p["CLa_v"] == pytest.approx(datcom(1.55 * ac.fin.span**2 / ac.fin.area, 0.0, M),
                                       rel=1e-13)
    assert p["deps_dalpha"] == pytest.approx(2 * a_w / (math.pi * A), rel=1e-13)
    assert p["k_w"] == pytest.approx(1 / (math.pi * A * 0.7), rel=1e-13)


def test_values_taken_from_the_file(changed):
    _, p = changed
    assert (p["cm_ac"], p["tau_e"], p["eta_v"], p["cmq_b"]) == (-0.03, 0.55, 0.85, -0.4)
    assert (p["thrust_x"], p["thrust_y"], p["thrust_z"]) == (0.3, 0.02, 0.1)
    assert p["prandtl_glauert"] == 1.0


def test_prandtl_glauert_terms(changed):
    """(A/kappa)^2, tan^2 Lambda and 2 + sqrt(4 + a2 (1 - M^2 + t2)) of wing, tail and fin."""
    ac, p = changed
    b2 = 1 - 0.3**2
    for s, aspect, kappa, sweep in (
            ("w", ac.wing.span**2 / ac.wing.area, 5.8 / (2 * math.pi), ac.hinge.sweep),
            ("h", ac.tail.span**2 / ac.tail.area, 1.0, math.radians(15.0)),
            ("v", 1.55 * ac.fin.span**2 / ac.fin.area, 1.0, 0.0)):
        a2, t2 = (aspect / kappa) ** 2, math.tan(sweep) ** 2
        assert p[f"pg_{s}_a2"] == pytest.approx(a2, rel=1e-13)
        assert p[f"pg_{s}_t2"] == pytest.approx(t2, rel=1e-13, abs=1e-300)
        assert p[f"pg_{s}_den"] == pytest.approx(2 + math.sqrt(4 + a2 * (b2 + t2)), rel=1e-13)


def test_fin_sidewash_divides_by_the_fins_dynamic_pressure_ratio(changed):
    """DATCOM 5.4.1.1 gives eta_v (1 + d sigma/d beta) = 0.724 + 3.06 (S_v/S)/(1 + cos Lambda)
    + 0.4 z_w/d + 0.009 A; the factor is that over eta_v."""
    ac, p = changed
    A = ac.wing.span**2 / ac.wing.area
    product = (0.724 + 3.06 * (ac.fin.area / ac.wing.area) / (1 + math.cos(ac.hinge.sweep))
               + 0.4 * ac.hinge.position[2] / ac.body.diameter + 0.009 * A)
    assert p["fin_sidewash"] == pytest.approx(product / 0.85, rel=1e-13)


def test_aileron_and_rudder_from_their_chord_ratios_and_span(changed):
    """Glauert's plain flap for both; the aileron's lift per half by strip theory over the
    flapped span fraction, acting at the strip's centre; its C_m per rad times that fraction."""
    ac, p = changed
    th = math.acos(2 * 0.3 - 1)
    assert p["tau_r"] == pytest.approx(flap(0.35), rel=1e-13)
    assert p["aileron_lift"] == pytest.approx(p["CLa_w"] * flap(0.3) * 0.4, rel=1e-13)
    assert p["aileron_arm"] == pytest.approx(0.7 * ac.wing.span / 2 - ac.wing.ac[1], rel=1e-13)
    cm = -0.5 * math.sin(th) * (1 - math.cos(th))
    assert p["aileron_cm"] == pytest.approx(cm * 0.4, rel=1e-13)
