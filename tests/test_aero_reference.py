"""The compiled aerodynamic loads (freewing.core.aero) against the independent reference
tests/reference/aero_loads.py (NumPy, complex-step derivatives, virtual work written there),
and the complete right-hand side against the Newton-Euler reference under those loads
(including the w_dot path of the downwash lag, F_wdot), at random configurations, states,
inputs and winds.

The reference's ``gust_downwash`` switch is set by :data:`GUST_DOWNWASH` below: "delayed" is
the model of freewing.core.aero (issue 10: the downwash of a gust's change of the wing's angle
of attack reaches the tail with the tail's wind, i.e. tau = l/V later, like the gust itself);
"instant" is the earlier model (the downwash used the wing's angle of attack with the wing's
wind), kept to show that the test tells the two apart.
"""

from __future__ import annotations

import numpy as np
import pytest

from freewing.aerodynamics.parameters import AERO_PARAMETERS, aero_parameters_of
from freewing.config import Aircraft
from freewing.core import aero, eom, rhs
from freewing.equations.parameters import pack_mass_parameters

try:
    from reference import aero_loads as ref
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover
    from tests.reference import aero_loads as ref
    from tests.reference import newton_euler as ne

#: The model of the downwash caused by a gust (see the module docstring).
GUST_DOWNWASH = "delayed"

#: Agreement reached (max over the seeds of the difference divided by max(|reference|, 1)):
#: generalized forces 1.8e-15, F_wdot 6.5e-16, diagnostics 3.6e-14, full xdot against
#: Newton-Euler 4.3e-14. The issue asks for 1e-10; 1e-12 keeps a margin of ~25x over the worst.
#: (The "delayed" gust downwash differs from today's code by >= 5.5e-4 on these cases.)
TOL = 1e-12


def _inertia(rng, scale):
    J = np.zeros((3, 3))
    for _ in range(6):
        p = rng.normal(size=3) * scale
        J += rng.uniform(0.5, 1.5) * (p @ p * np.eye(3) - np.outer(p, p))
    return J


def random_params(rng):
    """Newton-Euler mass/geometry dict with sweep, dihedral and products of inertia."""
    return {
        "m_f": rng.uniform(50, 300),
        "J_f": _inertia(rng, np.array([1.5, 0.3, 0.3])) * 10,
        "m_w": rng.uniform(5, 40),
        "J_w": _inertia(rng, np.array([0.15, 0.8, 0.03])),
        "h": np.array([rng.uniform(-0.3, 0.3), 0.0, rng.uniform(-0.3, 0.3)]),
        "w": rng.uniform(-1, 1, size=3) * np.array([0.3, 1.0, 0.1]),
        "sweep": np.deg2rad(rng.uniform(-30, 30)),
        "dihedral": np.deg2rad(rng.uniform(-15, 15)),
        "g": 9.80665,
        "damping": rng.uniform(0, 5),
    }


def random_aero(rng, cm_ac=True):
    """Aerodynamic parameters (names of the reference; SI, rad)."""
    u = rng.uniform
    return {
        "S": u(5, 30), "cbar": u(0.5, 2.0),
        "ac": np.array([u(-0.3, 0.3), u(0.8, 4.0), u(-0.1, 0.1)]),
        "CLa_w": u(3, 6), "alpha0_w": u(-0.05, 0.05), "cd0_w": u(0.005, 0.03),
        "k_w": u(0.02, 0.08), "cm_ac": u(-0.1, 0.05) if cm_ac else 0.0,
        "S_h": u(1, 5), "tail": np.array([u(-8, -3), u(-0.1, 0.1), u(-0.5, 0.5)]),
        "CLa_h": u(2.5, 5), "i_h": u(-0.05, 0.05), "tau_e": u(0.3, 0.7), "eta_h": u(0.8, 1.0),
        "deps_dalpha": u(0.2, 0.6), "downwash_arm": u(3, 8),
        "S_v": u(0.5, 3), "fin": np.array([u(-8, -3), u(-0.05, 0.05), u(-1.0, -0.2)]),
        "CLa_v": u(2, 4), "eta_v": u(0.8, 1.0),
        "cd0_b": u(0.01, 0.04), "cm0_b": u(-0.05, 0.05), "cma_b": u(-0.5, 0.3),
        "cmq_b": u(-20, -2),
        "thrust_point": np.array([u(-0.5, 1.0), u(-0.05, 0.05), u(-0.3, 0.3)]),
    }  # fmt: skip


def ap_vector(a):
    """The compiled model's parameter vector (order: AERO_PARAMETERS) from the reference's."""
    values = {
        "S": a["S"], "cbar": a["cbar"], "ac_x": a["ac"][0], "ac_y": a["ac"][1],
        "ac_z": a["ac"][2], "CLa_w": a["CLa_w"], "alpha0_w": a["alpha0_w"], "cd0_w": a["cd0_w"],
        "k_w": a["k_w"], "cm_ac": a["cm_ac"], "S_h": a["S_h"], "tail_x": a["tail"][0],
        "tail_y": a["tail"][1], "tail_z": a["tail"][2], "CLa_h": a["CLa_h"], "i_h": a["i_h"],
        "tau_e": a["tau_e"], "eta_h": a["eta_h"], "deps_dalpha": a["deps_dalpha"],
        "downwash_arm": a["downwash_arm"], "S_v": a["S_v"], "fin_x": a["fin"][0],
        "fin_y": a["fin"][1], "fin_z": a["fin"][2], "CLa_v": a["CLa_v"], "eta_v": a["eta_v"],
        "cd0_b": a["cd0_b"], "cm0_b": a["cm0_b"], "cma_b": a["cma_b"], "cmq_b": a["cmq_b"],
        "thrust_x": a["thrust_point"][0], "thrust_y": a["thrust_point"][1],
        "thrust_z": a["thrust_point"][2],
        # the paper's model: the optional thin-airfoil hinge damping and Prandtl-Glauert lift
        # slopes off (their own tests: tests/test_aero_options.py); their data then unused
        "thin_airfoil": 0.0, "prandtl_glauert": 0.0,
        **{f"pg_{s}_{k}": 1.0 for s in "whv" for k in ("a2", "t2", "den")},
        # the lateral-directional estimates of issue 15 (freewing.aerodynamics.lateral) at
        # their neutral values: sidewash factor 1, no body side force or Munk yaw moment, no
        # sweep or wing-body dihedral terms; the aileron and rudder entries are not used with
        # aileron and rudder at 0 (random_ctrl). So the reference stays the model it writes out; the
        # lateral terms have their own checks (tests/test_lateral.py: Newton-Euler with the
        # aileron loads, closed forms of the C_l_beta terms, symmetric flight bit-identical).
        "b": 2.0 * a["ac"][1], "aileron_lift": 1.0, "aileron_cm": -0.5, "aileron_arm": 0.5,
        "tau_r": 0.5, "fin_sidewash": 1.0, "cyb_b": 0.0, "cnb_b": 0.0, "clb_sweep": 0.0,
        "clb_body": 0.0,
        # the chords of the unsteady reading's tail and fin lags (not read by the quasi-steady
        # loads; tests/test_unsteady_aero.py)
        "chord_h": 1.0, "chord_v": 1.0,
    }  # fmt: skip
    return np.array([values[k] for k in AERO_PARAMETERS])


def random_state(rng):
    """A state in the range of validity of the linear model (|alpha|, |beta| < ~25 deg)."""
    x = np.zeros(14)
    x[0:2] = rng.normal(size=2) * 100
    x[2] = -rng.uniform(0, 9000)  # altitude 0..9 km
    x[3:6] = rng.uniform(-0.8, 0.8, size=3)
    x[6] = rng.uniform(-0.3, 0.3)
    V = rng.uniform(25, 150)
    x[7:10] = V * np.array([1.0, rng.uniform(-0.2, 0.2), rng.uniform(-0.25, 0.25)])
    x[10:13] = rng.normal(size=3) * 0.5
    x[13] = rng.normal() * 0.8
    return x


def random_ctrl(rng, wind=True):
    ctrl = np.zeros(aero.N_CTRL)  # aileron and rudder 0
    ctrl[0] = rng.uniform(-0.2, 0.2)
    ctrl[1] = rng.uniform(0, 800)
    ctrl[2] = rng.uniform(-100, 100)
    if wind:
        ctrl[3:6] = rng.normal(size=3) * 4
        ctrl[6:9] = ctrl[3:6] + rng.normal(size=3) * 2  # the tail sees another wind
    return ctrl


def compiled(params, a, x, ctrl):
    """(F, F_wdot, diag dict, arrays) of freewing.core.aero.aero_forces."""
    mp = pack_mass_parameters(params["m_f"], params["J_f"], params["m_w"], params["J_w"],
                              params["h"], params["w"], params["sweep"], params["dihedral"],
                              params["g"])  # fmt: skip
    MC, GC = np.empty((5, 7, 7)), np.empty((5, 7, 3))
    JRC, JLC, RRC, RLC = (np.empty((5, 3, 7)), np.empty((5, 3, 7)), np.empty((5, 3, 3)),
                          np.empty((5, 3, 3)))  # fmt: skip
    eom.mass_matrix_coefficients(mp, MC)
    eom.gravity_coefficients(mp, GC)
    eom.right_wing_point_jacobian_coefficients(mp, a["ac"], JRC)
    eom.left_wing_point_jacobian_coefficients(mp, ne.MIRROR @ a["ac"], JLC)
    eom.right_wing_rotation_coefficients(mp, RRC)
    eom.left_wing_rotation_coefficients(mp, RLC)
    ap = ap_vector(a)
    F, F_wdot, diag = np.zeros(7), np.zeros(7), np.zeros(aero.N_DIAG)
    aero.aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, F, F_wdot, diag)
    return F, F_wdot, dict(zip(aero.DIAGNOSTICS, diag, strict=True)), (MC, GC, JRC, JLC, RRC,
                                                                       RLC, ap)


def _close(actual, desired, tol=TOL):
    actual, desired = np.asarray(actual, float), np.asarray(desired, float)
    scale = max(np.max(np.abs(desired)), 1.0)
    np.testing.assert_allclose(actual / scale, desired / scale, rtol=0, atol=tol)


CASES = [(seed, wind) for seed in range(30) for wind in (True, False)]


@pytest.mark.parametrize(("seed", "wind"), CASES)
def test_generalized_forces_agree_with_reference(seed, wind):
    rng = np.random.default_rng(1800 + seed)
    params, a = random_params(rng), random_aero(rng, cm_ac=seed % 3 != 0)
    x, ctrl = random_state(rng), random_ctrl(rng, wind)
    F, F_wdot, diag, _ = compiled(params, a, x, ctrl)
    F_ref, F_wdot_ref, diag_ref = ref.aero_generalized_forces(params, a, x, ctrl, GUST_DOWNWASH)
    _close(F, F_ref)
    _close(F_wdot, F_wdot_ref)
    assert np.max(np.abs(F_wdot_ref)) > 0.1  # N per m/s^2: the lag path is live
    for name, value in diag_ref.items():
        _close(diag[name], value)


@pytest.mark.parametrize("seed", range(12))
def test_rhs_agrees_with_newton_euler_under_aerodynamic_loads(seed):
    """free_wing_rhs (loads + Sherman-Morrison w_dot elimination + mass matrix) against the
    Newton-Euler solution with the reference loads as point forces on each body and the w_dot
    of the downwash lag found from the affine dependence of the solution on it."""
    rng = np.random.default_rng(2800 + seed)
    params, a = random_params(rng), random_aero(rng)
    x, ctrl = random_state(rng), random_ctrl(rng, wind=seed % 2 == 0)
    *_, arrays = compiled(params, a, x, ctrl)
    MC, GC, JRC, JLC, RRC, RLC, ap = arrays
    xdot, diag = np.empty(14), np.zeros(aero.N_DIAG)
    rhs.free_wing_rhs(x, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, params["damping"], True, False,
                      0, xdot, diag)  # fmt: skip
    xdot_ref, wdot = ref.newton_euler_xdot_with_aero(params, a, x, ctrl, ctrl[1], GUST_DOWNWASH)
    _close(xdot, xdot_ref)
    # the w_dot path matters at this tolerance: without it the solutions differ by far more
    loads = ref.air_loads(params, a, x, ctrl, GUST_DOWNWASH)
    forces = loads["point_forces"] + [("fuselage", a["thrust_point"], [ctrl[1], 0.0, 0.0])]
    no_lag = ne.newton_euler_xdot(params, x, ctrl[2], forces, loads["body_moments"])
    scale = max(np.max(np.abs(xdot_ref)), 1.0)
    assert np.max(np.abs(no_lag - xdot_ref)) / scale > 1e3 * TOL


def test_gust_downwash_switch_changes_only_the_downwash():
    """The reference's two readings of the gust's downwash differ exactly when wing and tail
    winds differ, and only through the tail lift."""
    rng = np.random.default_rng(5)
    params, a = random_params(rng), random_aero(rng)
    x, ctrl = random_state(rng), random_ctrl(rng)
    inst = ref.air_loads(params, a, x, ctrl, "instant")
    dela = ref.air_loads(params, a, x, ctrl, "delayed")
    assert inst["diag"]["downwash"] != pytest.approx(dela["diag"]["downwash"], rel=1e-6)
    for key in ("alpha", "wing_lift", "alpha_wing_right", "airspeed"):
        assert inst["diag"][key] == dela["diag"][key]
    ctrl[6:9] = ctrl[3:6]
    assert ref.air_loads(params, a, x, ctrl, "delayed")["diag"]["downwash"] == pytest.approx(
        ref.air_loads(params, a, x, ctrl, "instant")["diag"]["downwash"], rel=1e-14)
    with pytest.raises(ValueError, match="gust_downwash"):
        ref.air_loads(params, a, x, ctrl, "later")


def test_reference_aircraft_parameters_map_to_the_reference():
    """aero_parameters_of (the aircraft file -> parameter vector) gives the downwash arm as the
    x_f distance from the right-wing ac (theta_w = 0) to the tailplane, computed here with the
    Newton-Euler frames, and the other geometric entries as in the file."""
    ac = Aircraft.reference()
    ap, _ = aero_parameters_of(ac)
    params = {"sweep": ac.hinge.sweep, "dihedral": ac.hinge.dihedral}
    ac_f = np.asarray(ac.hinge.position) + ne.wing_rotation(params, 0.0, "right") @ np.asarray(
        ac.wing.ac)
    idx = {k: i for i, k in enumerate(AERO_PARAMETERS)}
    assert ap[idx["downwash_arm"]] == pytest.approx(ac_f[0] - ac.tail.position[0], rel=1e-14)
    assert tuple(ap[idx["tail_x"]: idx["tail_z"] + 1]) == tuple(ac.tail.position)
    assert tuple(ap[idx["fin_x"]: idx["fin_z"] + 1]) == tuple(ac.fin.position)
    assert tuple(ap[idx["ac_x"]: idx["ac_z"] + 1]) == tuple(ac.wing.ac)
    assert ap[idx["S"]] == ac.wing.area and ap[idx["S_h"]] == ac.tail.area


def test_reference_aircraft_coefficients_follow_their_sources():
    """The coefficient entries of the parameter vector against the formulas of their cited
    sources, evaluated here: downwash gradient 2 C_L_alpha / (pi A) of an elliptically loaded
    wing (Etkin & Reid, sec. 2.3) unless the file gives it, induced-drag factor 1 / (pi A e)
    (Mulder et al., ch. 4). Round-off only (achieved: 0)."""
    ac = Aircraft.reference()
    ap, _ = aero_parameters_of(ac)
    idx = {k: i for i, k in enumerate(AERO_PARAMETERS)}
    A = ac.wing.span**2 / ac.wing.area
    deps = ac.tail.downwash_gradient
    if deps is None:
        deps = 2.0 * ap[idx["CLa_w"]] / (np.pi * A)
    assert ap[idx["deps_dalpha"]] == pytest.approx(deps, rel=1e-14)
    assert ap[idx["k_w"]] == pytest.approx(1.0 / (np.pi * A * ac.wing.oswald_factor), rel=1e-14)
