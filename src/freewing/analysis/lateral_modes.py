"""Textbook approximations of the lateral modes, from the model's own linearization.

The lateral block of the linear model, states (v, p, r, phi), has the "concise" (inertia-
coupled, primed) dimensional derivatives as its entries: v' = Y_v v + Y_p p + (Y_r - u0) r
+ g cos(theta0) phi, p' = L_v v + L_p p + L_r r, r' = N_v v + N_p p + N_r r, phi' = p + ...
(Etkin & Reid, *Dynamics of Flight*, 3rd ed., ch. 4 and 6; Cook, *Flight Dynamics
Principles*, ch. 7, reduced-order lateral models). The classical approximations are

- roll subsidence: the single-degree-of-freedom roll, lambda_R = L_p;
- spiral: the small root of the lateral quartic A lambda^4 + B lambda^3 + C lambda^2 + D lambda
  + E, lambda_S = -E/D (Etkin & Reid: the spiral root is much smaller than the others);
- dutch roll: the sideslip-yaw pair with the roll left out, the roots of
  lambda^2 - (Y_v + N_r) lambda + Y_v N_r - (Y_r - u0) N_v.

By symmetry the free wing's hinge degree of freedom (a symmetric motion of both halves) does not
enter the lateral block of the linear model, so these approximations, like the lateral modes
themselves, are the same for the free and the fixed wing at the same trim; they differ in the
nonlinear and the gust-driven motion (:mod:`freewing.scenarios.three_axis`).
"""

from __future__ import annotations

import cmath

import control
import numpy as np

LATERAL_STATES: tuple[str, ...] = ("v", "p", "r", "phi")
LATERAL_MODES: tuple[str, ...] = ("dutch_roll", "roll_subsidence", "spiral")


def lateral_block(lin: control.StateSpace) -> np.ndarray:
    """A (4, 4) of the states :data:`LATERAL_STATES` of a linear model of
    :func:`freewing.analysis.linearize.linearize`."""
    i = [list(lin.state_labels).index(s) for s in LATERAL_STATES]
    return np.asarray(lin.A)[np.ix_(i, i)]


def concise_derivatives(lin: control.StateSpace) -> dict[str, float]:
    """The dimensional derivatives Y_v, Y_p, Y_r (= A[v, r] + u0 is *not* formed: ``Y_r_u0`` is
    A[v, r] = Y_r - u0), L_v, L_p, L_r, N_v, N_p, N_r (1/s, 1/(m s), m/s ...) and g_phi =
    A[v, phi] (m/s^2)."""
    A = lateral_block(lin)
    names = (("Y_v", 0, 0), ("Y_p", 0, 1), ("Y_r_u0", 0, 2), ("g_phi", 0, 3),
             ("L_v", 1, 0), ("L_p", 1, 1), ("L_r", 1, 2),
             ("N_v", 2, 0), ("N_p", 2, 1), ("N_r", 2, 2))  # fmt: skip
    return {k: float(A[i, j]) for k, i, j in names}


def approximations(lin: control.StateSpace) -> dict[str, complex]:
    """{mode name: approximate eigenvalue} for :data:`LATERAL_MODES` (the dutch roll's with
    positive imaginary part; 1/s)."""
    d = concise_derivatives(lin)
    A = lateral_block(lin)
    poly = np.poly(A)  # lambda^4 + B lambda^3 + C lambda^2 + D lambda + E
    D, E = poly[3], poly[4]
    trace = d["Y_v"] + d["N_r"]
    det = d["Y_v"] * d["N_r"] - d["Y_r_u0"] * d["N_v"]
    root = 0.5 * trace + cmath.sqrt(0.25 * trace * trace - det)
    return {"dutch_roll": complex(root.real, abs(root.imag)),
            "roll_subsidence": complex(d["L_p"], 0.0), "spiral": complex(-E / D, 0.0)}


def approximation_fields(mode_dict: dict, approx: dict[str, complex]) -> dict:
    """``mode_dict`` (:meth:`freewing.analysis.modes.Mode.as_dict`) with the approximation's
    eigenvalue as ``approximation_real`` (1/s) and ``approximation_imag`` (rad/s); None for
    modes without one."""
    a = approx.get(mode_dict["name"])
    return {**mode_dict, "approximation_real": None if a is None else a.real,
            "approximation_imag": None if a is None else a.imag}


def free_and_fixed_approximations(aircraft, airspeed: float = 150.0, altitude: float = 0.0
                                  ) -> dict[str, dict[str, complex]]:
    """{"free": approximations, "fixed": approximations} at the trims of
    :func:`freewing.analysis.study.free_and_fixed`."""
    from .linearize import linearize
    from .study import free_and_fixed

    return {k: approximations(linearize(m, t)) for k, (m, t) in
            zip(("free", "fixed"), free_and_fixed(aircraft, airspeed, altitude), strict=True)}


def closed_lateral_loop(lin: control.StateSpace, side, roll) -> tuple[control.StateSpace,
                                                                      control.StateSpace]:
    """(closed loop, open lateral plant): the lateral block of ``lin``
    (:func:`freewing.analysis.linearize.linearize`; states :data:`LATERAL_STATES`, inputs
    aileron, rudder and the side gust, output n_y, plus p, r, phi for the controllers) closed
    with the python-control models of a :class:`freewing.control.lateral.SideForceController`
    and a :class:`~freewing.control.lateral.WingsLevelController` (their ``state_space()``),
    input v_gust, output n_y."""
    from .linearize import subsystem

    lat = subsystem(lin, list(LATERAL_STATES), ["aileron", "rudder", "v_gust"], ["n_y"])
    plant = control.ss(lat.A, lat.B, np.vstack([lat.C, np.eye(4)[1:]]),
                       np.vstack([lat.D, np.zeros((3, 3))]),
                       inputs=["aileron", "rudder", "v_gust"], outputs=["n_y", "p", "r", "phi"],
                       states=list(LATERAL_STATES), name="plant")  # fmt: skip
    closed = control.interconnect([plant, side.state_space(), roll.state_space()],
                                  inputs=["v_gust"], outputs=["n_y"], check_unused=False)
    return closed, lat
