"""Non-dimensional stability and control derivatives of the model, by finite differences of its
aerodynamic loads (not of its dynamics), for comparison with textbook and vortex-lattice values.

The loads are the generalized forces of :func:`freewing.core.aero.aero_forces` in the fuselage
directions (u, v, w, p, q, r): the resultant aerodynamic force and moment about the fuselage cg,
fuselage axes. Coefficients (Etkin & Reid, *Dynamics of Flight*, ch. 4 notation; wing area S,
span b, mac cbar, dynamic pressure of the flight condition):

    C_L = (X sin a - Z cos a)/(q S), C_D = -(X cos a + Z sin a)/(q S), C_Y = Y/(q S),
    C_l = L/(q S b), C_m = M/(q S cbar), C_n = N/(q S b)

with a the angle of attack; rates non-dimensional as p b/(2V), q cbar/(2V), r b/(2V). The
moment derivatives are in body axes (at the trim's fuselage alpha, 0 for the paper's trim, body
and stability axes coincide). The alpha-dot (downwash-lag) part of the loads, proportional to
w_dot, is not included (it is C_L_alpha_dot, C_m_alpha_dot, not listed here).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..core import aero
from ..environment.atmosphere import isa_density_core
from ..model import FreeWing, Inputs, check_lateral_limits

#: Derivatives returned by :func:`stability_derivatives` (per rad, rates non-dimensional).
DERIVATIVES: tuple[str, ...] = (
    "C_L_alpha", "C_m_alpha", "C_m_q", "C_L_q", "C_Y_beta", "C_l_beta", "C_n_beta", "C_Y_p",
    "C_l_p", "C_n_p", "C_Y_r", "C_l_r", "C_n_r", "C_l_delta_a", "C_n_delta_a", "C_Y_delta_r",
    "C_l_delta_r", "C_n_delta_r",
)  # fmt: skip


def aero_loads(model: FreeWing, x, inputs: Inputs | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(F, F_wdot): the aerodynamic generalized forces (7,) at state x, and their w_dot part
    (N, N m; fuselage directions u, v, w, p, q, r, then the hinge s); inputs None = none."""
    inputs = Inputs() if inputs is None else inputs
    check_lateral_limits(model.aircraft, inputs)
    x = model.state(x)
    a = model.arrays
    F, F_wdot = np.zeros(7), np.zeros(7)
    aero.aero_forces(x, inputs.as_array(), a.JRC, a.JLC, a.RRC, a.RLC, a.ap, F, F_wdot,
                     np.zeros(aero.N_DIAG))  # fmt: skip
    return F, F_wdot


def _coefficients(model: FreeWing, x, inputs: Inputs) -> np.ndarray:
    """(C_L, C_Y, C_l, C_m, C_n) at state x (the air velocity is the inertial one: no wind)."""
    F, _ = aero_loads(model, x, inputs)
    ac = model.aircraft
    S, b, c = ac.wing.area, ac.wing.span, ac.wing.mac
    u, v, w = x[7], x[8], x[9]
    V2 = u * u + v * v + w * w
    qS = 0.5 * isa_density_core(-x[2]) * V2 * S
    al = math.atan2(w, u)
    X, Y, Z = F[0], F[1], F[2]
    return np.array([(X * math.sin(al) - Z * math.cos(al)) / qS, Y / qS, F[3] / (qS * b),
                     F[4] / (qS * c), F[5] / (qS * b)])  # fmt: skip


def stability_derivatives(model: FreeWing, x0, inputs: Inputs | None = None,
                          step: float = 1e-4) -> dict[str, float]:
    """:data:`DERIVATIVES` of ``model`` about state x0 and ``inputs`` (central differences of
    step ``step`` rad in alpha, beta, the non-dimensional rates and the controls; airspeed held).
    inputs None = no controls."""
    inputs = Inputs() if inputs is None else inputs
    x0 = model.state(x0)
    ac = model.aircraft
    u, v, w = x0[7], x0[8], x0[9]
    V = math.sqrt(u * u + v * v + w * w)
    al0, be0 = math.atan2(w, u), math.asin(v / V)
    b, c = ac.wing.span, ac.wing.mac

    def at_angles(al, be):
        x = x0.copy()
        x[7], x[8], x[9] = V * math.cos(al) * math.cos(be), V * math.sin(be), \
            V * math.sin(al) * math.cos(be)
        return x

    def diff(build):
        return (_coefficients(model, *build(step)) - _coefficients(model, *build(-step))) / (
            2.0 * step)

    def rate(i, length):
        def build(h):
            x = x0.copy()
            x[i] += h * 2.0 * V / length
            return x, inputs
        return build

    def control(name):
        def build(h):
            return x0, dataclasses.replace(inputs, **{name: getattr(inputs, name) + h})
        return build

    d_alpha = diff(lambda h: (at_angles(al0 + h, be0), inputs))
    d_beta = diff(lambda h: (at_angles(al0, be0 + h), inputs))
    d_p, d_q, d_r = diff(rate(10, b)), diff(rate(11, c)), diff(rate(12, b))
    d_a, d_rud = diff(control("aileron")), diff(control("rudder"))
    L, Y, l, m, n = range(5)  # noqa: E741 - coefficient indices
    return {
        "C_L_alpha": d_alpha[L], "C_m_alpha": d_alpha[m], "C_m_q": d_q[m], "C_L_q": d_q[L],
        "C_Y_beta": d_beta[Y], "C_l_beta": d_beta[l], "C_n_beta": d_beta[n],
        "C_Y_p": d_p[Y], "C_l_p": d_p[l], "C_n_p": d_p[n],
        "C_Y_r": d_r[Y], "C_l_r": d_r[l], "C_n_r": d_r[n],
        "C_l_delta_a": d_a[l], "C_n_delta_a": d_a[n],
        "C_Y_delta_r": d_rud[Y], "C_l_delta_r": d_rud[l], "C_n_delta_r": d_rud[n],
    }  # fmt: skip
