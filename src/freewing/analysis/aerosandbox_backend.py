"""AeroSandbox as an optional, independent estimation backend (``pip install "freewing[aero]"``).

AeroSandbox (P. Sharpe, MIT; https://github.com/peterdsharpe/AeroSandbox) builds an aircraft
from its surfaces and body and estimates its aerodynamics with two methods used here:

- ``AeroBuildup``: a component build-up of semi-empirical wing, tail and body models (body
  included);
- ``VortexLatticeMethod``: a vortex-lattice solution of the lifting surfaces (no body).

:func:`airplane_of` builds the *fixed-wing twin* of a freewing aircraft (the wing at a given
hinge angle, the elevator at a given deflection folded into the tail incidence) with the same
geometry: each wing half a constant-chord panel (chord = mac) whose quarter chord runs through
the half's aerodynamic centre along the hinge line (sweep Lambda, dihedral Gamma); tailplane
and fin rectangular, their quarter chords through their aerodynamic centres (the fin spans
``fin.span`` upward, centred on its ac); the body a prolate spheroid of the file's length and
diameter centred on the fuselage cg (the file gives no body position; Munk's moment in
:mod:`freewing.aerodynamics.estimation` makes the same assumption). Moments are referred to the
fuselage cg, with the wing's S, b and mac.

:func:`derivatives` returns the stability derivatives by either method;
:func:`coefficient_overrides` the surface lift slopes (each surface alone, VLM) as overrides in
the aircraft file's form, so that ``aircraft.replace(**coefficient_overrides(aircraft))`` is the
aircraft estimated with AeroSandbox instead of DATCOM (:func:`with_aerosandbox_estimates`).
The comparison with the built-in estimates and the reasons for the differences are in
docs/lateral.md.
"""

from __future__ import annotations

import math

import numpy as np

#: Stability derivatives compared (per rad; rates non-dimensional), freewing names.
COMPARED: tuple[str, ...] = ("C_L_alpha", "C_m_alpha", "C_m_q", "C_Y_beta", "C_l_beta",
                             "C_n_beta", "C_l_p", "C_n_r")  # fmt: skip
_ASB_KEYS = {"C_L_alpha": "CLa", "C_m_alpha": "Cma", "C_m_q": "Cmq", "C_Y_beta": "CYb",
             "C_l_beta": "Clb", "C_n_beta": "Cnb", "C_l_p": "Clp", "C_n_r": "Cnr"}  # fmt: skip
METHODS = ("buildup", "vlm")


def _asb():
    try:
        import aerosandbox as asb
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError(
            "the AeroSandbox backend needs the optional dependency aerosandbox: "
            'pip install "freewing[aero]"'
        ) from exc
    return asb


def _g(p_f) -> list[float]:
    """Fuselage axes (x fwd, y right, z down) -> AeroSandbox geometry axes (x aft, y right,
    z up), both from the fuselage cg."""
    return [-float(p_f[0]), float(p_f[1]), -float(p_f[2])]


def _rotation(aircraft, theta_w):
    """Right-wing axes -> fuselage axes at hinge angle theta_w (rad), from the model's own
    generated wing rotation (3-1-2: Lambda, Gamma, theta_w; :mod:`freewing.config.aircraft`)."""
    from ..core import eom
    from ..equations import generated as gen
    from ..equations.parameters import mass_parameters_of

    RC = np.empty((5, 3, 3))
    gen.right_wing_rotation_coefficients(mass_parameters_of(aircraft, 9.80665), RC)
    b, db = np.empty(5), np.empty(5)
    eom.trig_basis(float(theta_w), b, db)
    return np.tensordot(b, RC, axes=1)


def airplane_of(aircraft, theta_w: float = 0.0, elevator: float = 0.0, n_body: int = 21):
    """The fixed-wing twin as an ``aerosandbox.Airplane`` (see the module docstring); theta_w
    (rad) the locked hinge angle, elevator (rad) folded into the tail incidence as
    tau_e delta_e."""
    asb = _asb()
    aircraft.require_aerodynamics()
    wing, tail, fin, body, hinge = (aircraft.wing, aircraft.tail, aircraft.fin, aircraft.body,
                                    aircraft.hinge)  # fmt: skip
    foil = asb.Airfoil("naca0012")
    c = wing.mac
    R = _rotation(aircraft, theta_w)
    h = np.asarray(hinge.position, float)
    ac = np.asarray(wing.ac, float)
    # quarter-chord line of the right half: through the ac, along the hinge line (y_w)
    root_qc = h + R @ np.array([ac[0], 0.0, ac[2]])
    tip_qc = h + R @ np.array([ac[0], 0.5 * wing.span, ac[2]])
    chord_dir = R @ np.array([1.0, 0.0, 0.0])  # forward along the chord
    incidence = math.degrees(math.atan2(-chord_dir[2], chord_dir[0]))  # nose-up positive
    alpha0 = wing.zero_lift_angle_deg
    xsecs = [asb.WingXSec(xyz_le=_g(qc + 0.25 * c * np.array([1.0, 0.0, 0.0])), chord=c,
                          twist=incidence - alpha0, airfoil=foil)
             for qc in (root_qc, tip_qc)]  # fmt: skip
    main = asb.Wing(name="wing", symmetric=True, xsecs=xsecs)
    ct = tail.area / tail.span
    t_ac = np.asarray(tail.position, float)
    t_twist = tail.incidence_deg + math.degrees(tail.elevator_effectiveness * elevator)
    htail = asb.Wing(name="tailplane", symmetric=True, xsecs=[
        asb.WingXSec(xyz_le=_g(t_ac + [0.25 * ct, y, 0.0]), chord=ct, twist=t_twist,
                     airfoil=foil)
        for y in (0.0, 0.5 * tail.span)])  # fmt: skip
    cf = fin.area / fin.span
    f_ac = np.asarray(fin.position, float)
    vtail = asb.Wing(name="fin", symmetric=False, xsecs=[
        asb.WingXSec(xyz_le=_g(f_ac + [0.25 * cf, 0.0, dz]), chord=cf, twist=0.0,
                     airfoil=foil)
        for dz in (0.5 * fin.span, -0.5 * fin.span)])  # fmt: skip
    xi = np.linspace(-1.0, 1.0, n_body)
    fuselage = asb.Fuselage(name="body", xsecs=[
        asb.FuselageXSec(xyz_c=[0.5 * body.length * x, 0.0, 0.0],
                         radius=0.5 * body.diameter * math.sqrt(max(1.0 - x * x, 0.0)))
        for x in xi])  # fmt: skip
    return asb.Airplane(name=aircraft.name, xyz_ref=[0.0, 0.0, 0.0],
                        wings=[main, htail, vtail], fuselages=[fuselage], s_ref=wing.area,
                        c_ref=wing.mac, b_ref=wing.span)  # fmt: skip


def derivatives(aircraft, airspeed: float = 150.0, altitude: float = 0.0,
                theta_w: float = 0.0, elevator: float = 0.0, alpha: float = 0.0,
                method: str = "buildup", body: bool = True) -> dict[str, float]:
    """:data:`COMPARED` derivatives of the fixed-wing twin by AeroSandbox (``method``
    "buildup" = AeroBuildup, "vlm" = vortex lattice, lifting surfaces only) at fuselage angle of
    attack ``alpha`` (rad), airspeed (m/s), altitude (m); ``body`` False leaves the body out
    (AeroBuildup only)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    asb = _asb()
    plane = airplane_of(aircraft, theta_w, elevator)
    if method == "vlm" or not body:
        plane.fuselages = []
    op = asb.OperatingPoint(atmosphere=asb.Atmosphere(altitude=altitude), velocity=airspeed,
                            alpha=math.degrees(alpha), beta=0.0)  # fmt: skip
    if method == "buildup":
        run = asb.AeroBuildup(airplane=plane, op_point=op, xyz_ref=[0.0, 0.0, 0.0])
    else:
        run = asb.VortexLatticeMethod(airplane=plane, op_point=op, xyz_ref=[0.0, 0.0, 0.0],
                                      spanwise_resolution=12, chordwise_resolution=8)
    res = run.run_with_stability_derivatives()
    return {k: float(np.asarray(res[_ASB_KEYS[k]]).squeeze()) for k in COMPARED}


def comparison(aircraft, airspeed: float = 150.0, altitude: float = 0.0,
               tolerance: float = 0.15) -> list[dict]:
    """The fixed-wing twin at its trim (fuselage alpha and hinge angle of
    :func:`freewing.analysis.study.free_and_fixed`): one row per :data:`COMPARED` derivative
    with freewing's value (whole aircraft; and without the body, to set beside the vortex
    lattice, which has none), AeroBuildup's and VLM's, their relative differences
    |asb - freewing| / |freewing| and whether each exceeds ``tolerance``."""
    from ..model import FreeWing
    from .derivatives import stability_derivatives
    from .study import free_and_fixed

    _, (fixed, trim) = free_and_fixed(aircraft, airspeed, altitude=altitude)
    theta_w, elevator = float(trim.state[6]), float(trim.inputs.elevator)
    alpha = math.atan2(trim.state[9], trim.state[7])
    ours = stability_derivatives(fixed, trim.state, trim.inputs)
    bodyless = aircraft.replace(**{"body.cm_alpha": 0.0, "lateral.body_cy_beta": 0.0,
                                   "lateral.body_cn_beta": 0.0})  # fmt: skip
    ours_nb = stability_derivatives(FreeWing(bodyless).fixed_wing(theta_w), trim.state,
                                    trim.inputs)  # fmt: skip
    kw = dict(airspeed=airspeed, altitude=altitude, theta_w=theta_w, elevator=elevator,
              alpha=alpha)
    buildup = derivatives(aircraft, method="buildup", **kw)
    vlm = derivatives(aircraft, method="vlm", **kw)
    rows = []
    for k in COMPARED:
        d_b = abs(buildup[k] - ours[k]) / abs(ours[k])
        d_v = abs(vlm[k] - ours_nb[k]) / abs(ours_nb[k])
        rows.append({"coefficient": k, "freewing": ours[k], "freewing_no_body": ours_nb[k],
                     "buildup": buildup[k], "vlm": vlm[k], "diff_buildup": d_b,
                     "diff_vlm": d_v, "over_buildup": d_b > tolerance,
                     "over_vlm": d_v > tolerance})  # fmt: skip
    return rows


def surface_lift_slope(aircraft, surface: str, airspeed: float = 150.0,
                       altitude: float = 0.0) -> float:
    """Lift-curve slope [1/rad] of one surface alone ("wing", "tailplane" or "fin", the fin's
    side-force slope per rad of sideslip) by AeroSandbox's vortex lattice, on its own area."""
    asb = _asb()
    plane = airplane_of(aircraft)
    (wing,) = [w for w in plane.wings if w.name == surface]
    area = {"wing": aircraft.wing.area, "tailplane": aircraft.tail.area,
            "fin": aircraft.fin.area}[surface]  # fmt: skip
    alone = asb.Airplane(name=surface, xyz_ref=[0.0, 0.0, 0.0], wings=[wing], s_ref=area,
                         c_ref=plane.c_ref, b_ref=plane.b_ref)  # fmt: skip
    step = 1.0  # deg
    kw = {"alpha": step} if surface != "fin" else {"beta": step}
    op = asb.OperatingPoint(atmosphere=asb.Atmosphere(altitude=altitude), velocity=airspeed)
    vals = []
    for sign in (1.0, -1.0):
        o = op.copy()
        for k, v in kw.items():
            setattr(o, k, sign * v)
        r = asb.VortexLatticeMethod(airplane=alone, op_point=o, spanwise_resolution=12,
                                    chordwise_resolution=8).run()
        vals.append(float(r["CL"]) if surface != "fin" else -float(r["CY"]))
    return (vals[0] - vals[1]) / (2.0 * math.radians(step))


def coefficient_overrides(aircraft, airspeed: float = 150.0) -> dict[str, float]:
    """The surface lift slopes by AeroSandbox's vortex lattice as aircraft-file overrides:
    ``wing.lift_slope``, ``tail.lift_slope``, ``fin.lift_slope``."""
    return {"wing.lift_slope": surface_lift_slope(aircraft, "wing", airspeed),
            "tail.lift_slope": surface_lift_slope(aircraft, "tailplane", airspeed),
            "fin.lift_slope": surface_lift_slope(aircraft, "fin", airspeed)}  # fmt: skip


def with_aerosandbox_estimates(aircraft, airspeed: float = 150.0):
    """The aircraft with its surface lift slopes estimated by AeroSandbox instead of DATCOM."""
    return aircraft.replace(**coefficient_overrides(aircraft, airspeed))
