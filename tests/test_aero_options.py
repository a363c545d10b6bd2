"""The aerodynamic model's gust-downwash delay and its two options (quasi-steady thin-airfoil
wing pitch damping, Prandtl-Glauert lift slopes), each against an independent formula."""

from __future__ import annotations

import math

import numpy as np
import pytest

import freewing as fw
from freewing.aerodynamics.estimation import lift_slope_datcom
from freewing.aerodynamics.parameters import AERO_INDEX
from freewing.analysis.trim import trim
from freewing.control import wing_aerodynamic_damping
from freewing.core.aero import DIAGNOSTICS, N_DIAG, aero_forces
from freewing.environment.atmosphere import isa

V = 150.0


@pytest.fixture(scope="module")
def trimmed():
    model = fw.FreeWing(fw.Aircraft.reference())
    return model, trim(model, airspeed=V, altitude=0.0, alpha=0.0)


def _diag(model, x, wing_gust, tail_gust):
    a = model.arrays
    ctrl = np.array([0.0, 0.0, 0.0, *wing_gust, *tail_gust, 0.0, 0.0])  # Inputs.as_array
    diag = np.zeros(N_DIAG)
    aero_forces(np.asarray(x, float), ctrl, a.JRC, a.JLC, a.RRC, a.RLC, a.ap, np.zeros(7),
                np.zeros(7), diag)  # fmt: skip
    return dict(zip(DIAGNOSTICS, diag, strict=True))


def test_sharp_edged_gust_reaches_the_tail_downwash_tau_after_the_wing_lift(trimmed):
    """A sharp-edged up-gust of 1 m/s (w = -1 m/s, NED) meets the wing at t0 and, in the frozen
    field, the tail
    tau = l / V later (l the wing-to-tail arm). The wing's lift changes at t0; the downwash at
    the tail changes exactly at t0 + tau, by d eps/d alpha times the wing's alpha change."""
    model, tr = trimmed
    tau = model.arrays.ap[AERO_INDEX["downwash_arm"]] / V
    t0, w_g = 0.1, -1.0
    times = np.linspace(0.0, 0.2, 4001)  # 50 us apart

    def gust(t):
        return (0.0, 0.0, w_g if t >= t0 else 0.0)

    hist = [_diag(model, tr.state, gust(t), gust(t - tau)) for t in times]
    lift = np.array([h["wing_lift"] for h in hist])
    eps = np.array([h["downwash"] for h in hist])
    alpha_w = np.array([0.5 * (h["alpha_wing_right"] + h["alpha_wing_left"]) for h in hist])
    dt = times[1] - times[0]
    t_lift = times[np.argmax(np.abs(lift - lift[0]) > 1e-9)]
    t_eps = times[np.argmax(np.abs(eps - eps[0]) > 1e-12)]
    assert abs(t_lift - t0) <= dt
    assert abs(t_eps - (t0 + tau)) <= dt
    assert np.all(eps[times < t0 + tau - dt] == eps[0])
    deps = model.arrays.ap[AERO_INDEX["deps_dalpha"]]
    assert eps[-1] - eps[0] == pytest.approx(deps * (alpha_w[-1] - alpha_w[0]), rel=1e-9)
    assert alpha_w[-1] - alpha_w[0] == pytest.approx(-w_g / V, rel=0.01)


def test_downwash_follows_the_wing_gust_when_wing_and_tail_see_the_same_wind(trimmed):
    model, tr = trimmed
    calm = _diag(model, tr.state, (0, 0, 0), (0, 0, 0))
    both = _diag(model, tr.state, (0, 0, 1.0), (0, 0, 1.0))
    wing_only = _diag(model, tr.state, (0, 0, 1.0), (0, 0, 0))
    assert wing_only["downwash"] == pytest.approx(calm["downwash"], abs=1e-15)
    assert both["downwash"] != pytest.approx(calm["downwash"], abs=1e-6)
    assert wing_only["wing_lift"] == pytest.approx(both["wing_lift"], rel=1e-12)


def _thin_airfoil(aircraft):
    return aircraft.replace(**{"aerodynamic_model.wing_pitch_damping": "thin-airfoil"})


@pytest.mark.parametrize("name", ["reference", "table1-swept"])
def test_thin_airfoil_hinge_damping_matches_the_quasi_steady_formula(name):
    """Quasi-steady thin-airfoil theory (Bisplinghoff, Ashley & Halfman sec. 5-6): a hinge rate s
    raises the 3/4-chord angle of attack by (c/2) s / V, so the lift at the ac (d behind the
    hinge) by q S C_L_alpha (c/2) s / V, and adds the moment -q S c (pi/4) c s / V. Extra hinge
    damping: 1/2 rho V S c (C_L_alpha d / 2 + pi c / 4). The plunge-only model's damping is
    1/2 rho V S C_L_alpha d^2."""
    ac = fw.Aircraft.reference(name)
    rho = isa(0.0)[0]
    S, c = ac.wing.area, ac.wing.mac
    d = -ac.wing.ac[0]
    cla = lift_slope_datcom(ac.wing.aspect_ratio, ac.hinge.sweep)
    base, thin = fw.FreeWing(ac), fw.FreeWing(_thin_airfoil(ac))
    tr = trim(base, airspeed=V, altitude=0.0, alpha=0.0)
    c_plunge = wing_aerodynamic_damping(base, tr.state, tr.inputs)
    c_thin = wing_aerodynamic_damping(thin, tr.state, tr.inputs)
    assert c_plunge == pytest.approx(0.5 * rho * V * S * cla * d * d, rel=0.01)
    extra = 0.5 * rho * V * S * c * (cla * d / 2.0 + math.pi * c / 4.0)
    assert c_thin - c_plunge == pytest.approx(extra, rel=0.01)
    assert c_thin > 10.0 * c_plunge


def test_thin_airfoil_damping_leaves_the_trim_unchanged():
    ac = fw.Aircraft.reference()
    a = trim(fw.FreeWing(ac), airspeed=V, altitude=0.0, alpha=0.0)
    b = trim(fw.FreeWing(_thin_airfoil(ac)), airspeed=V, altitude=0.0, alpha=0.0)
    assert b.hinge_moment == pytest.approx(a.hinge_moment, rel=1e-9)
    assert b.wing_deflection == pytest.approx(a.wing_deflection, rel=1e-9)


@pytest.mark.parametrize("airspeed", [60.0, 150.0, 220.0])
def test_prandtl_glauert_scales_the_wing_lift_by_the_compressible_lift_slope(airspeed):
    """Wing lift at one state, compressible / incompressible = C_L_alpha(M) / C_L_alpha(0) of
    the DATCOM formula at the flight Mach number (M = 0.44 at 150 m/s: +7.5 %)."""
    ac = fw.Aircraft.reference()
    pg = ac.replace(**{"aerodynamic_model.compressibility": "prandtl-glauert"})
    x = np.zeros(14)
    x[6] = 0.03
    x[7] = airspeed
    lift = {k: _diag(fw.FreeWing(a), x, (0, 0, 0), (0, 0, 0))["wing_lift"]
            for k, a in (("inc", ac), ("pg", pg))}  # fmt: skip
    mach = airspeed / isa(0.0)[3]
    ratio = (lift_slope_datcom(ac.wing.aspect_ratio, 0.0, mach)
             / lift_slope_datcom(ac.wing.aspect_ratio, 0.0, 0.0))  # fmt: skip
    assert lift["pg"] / lift["inc"] == pytest.approx(ratio, rel=1e-9)
    if airspeed == 150.0:
        assert ratio == pytest.approx(1.075, abs=0.005)


def test_aerodynamic_model_options_are_validated():
    with pytest.raises(fw.ConfigError, match="wing_pitch_damping"):
        fw.Aircraft.reference().replace(**{"aerodynamic_model.wing_pitch_damping": "theodorsen"})
