"""The complete compiled right-hand side: mechanics (:mod:`.eom`) + loads (:mod:`.aero`), and
the specific acceleration at a payload point. How the kernels are kept fast is described in
:mod:`freewing.core.eom` and docs/performance.md."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..aerodynamics.unsteady import N_LAG
from . import checks as ck
from .aero import N_AERO, N_CTRL, N_DIAG, add_aero_forces, add_unsteady_aero_forces
from .eom import borrow, stack_empty, state_derivative_added, state_derivative_with, state_trig

_jit = njit(cache=True)
_inline = njit(cache=True, inline="always")

@_jit
def free_wing_rhs(x, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                  thrust_law, xdot, diag):
    """xdot (14,) of the full model.

    ctrl (N_CTRL,): (elevator rad, thrust N, hinge moment N m, wing gust u, v, w, tail gust u,
    v, w m/s NED, aileron rad, rudder rad); damping: mechanical hinge damping N m s/rad;
    aero_on: include aerodynamics (else only gravity, thrust, hinge torque and damping); locked:
    wing locked (x[6] is the locked angle, x[13] = 0); thrust_law: 0 = thrust ctrl[1], 1 =
    thrust cancels the x_f component of the aerodynamic force at every instant (the paper's
    "thrust compensating drag", sec. IV.B; never negative); diag: aerodynamic diagnostics
    (:data:`freewing.core.aero.DIAGNOSTICS`), with the thrust applied in diag[11]. Vectors of
    another length (x, ctrl, ap, xdot, diag) raise
    :class:`freewing.core.checks.KernelArgumentError` (a ValueError) naming them.
    """
    x, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, xdot, diag = (
        borrow(x), borrow(ctrl), borrow(MC), borrow(GC), borrow(JRC), borrow(JLC), borrow(RRC),
        borrow(RLC), borrow(ap), borrow(xdot), borrow(diag))  # fmt: skip
    if (x.shape[0] != 14 or ctrl.shape[0] != N_CTRL or ap.shape[0] != N_AERO
            or xdot.shape[0] != 14 or diag.shape[0] != N_DIAG):
        lengths = (x.shape[0], ctrl.shape[0], ap.shape[0], xdot.shape[0], diag.shape[0])
        raise ck.KernelArgumentError(ck.FREE_WING_RHS, lengths, (14, N_CTRL, N_AERO, 14, N_DIAG))
    none = x[:0]
    _rhs(x, none, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked, thrust_law,
         xdot, none, none, diag)  # fmt: skip


@_jit
def free_wing_rhs_unsteady(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on,
                           locked, thrust_law, xdot, lag_dot, lag_ss, diag):  # fmt: skip
    """:func:`free_wing_rhs` of the unsteady aerodynamic reading
    (:mod:`freewing.aerodynamics.unsteady`): lag (N_LAG,) the lag states, lag_dot (N_LAG,)
    their rates, lag_ss (N_LAG,) their steady values at (x, ctrl). Without aerodynamics the
    lag states are at rest (zero rates) and the mechanics are those of :func:`free_wing_rhs`."""
    x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, xdot, lag_dot, lag_ss, diag = (
        borrow(x), borrow(lag), borrow(ctrl), borrow(MC), borrow(GC), borrow(JRC),
        borrow(JLC), borrow(RRC), borrow(RLC), borrow(ap), borrow(xdot), borrow(lag_dot),
        borrow(lag_ss), borrow(diag))  # fmt: skip
    if (x.shape[0] != 14 or ctrl.shape[0] != N_CTRL or ap.shape[0] != N_AERO
            or xdot.shape[0] != 14 or diag.shape[0] != N_DIAG or lag.shape[0] != N_LAG
            or lag_dot.shape[0] != N_LAG or lag_ss.shape[0] != N_LAG):  # fmt: skip
        lengths = (x.shape[0], ctrl.shape[0], ap.shape[0], xdot.shape[0], diag.shape[0],
                   lag.shape[0], lag_dot.shape[0], lag_ss.shape[0])  # fmt: skip
        raise ck.KernelArgumentError(ck.FREE_WING_RHS_UNSTEADY, lengths,
                                     (14, N_CTRL, N_AERO, 14, N_DIAG, N_LAG, N_LAG, N_LAG))
    _rhs(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked, thrust_law,
         xdot, lag_dot, lag_ss, diag)  # fmt: skip


@_inline
def _rhs(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked, thrust_law,
         xdot, lag_dot, lag_ss, diag):
    """:func:`free_wing_rhs` on checked, borrowed arguments (the unsteady reading if lag is
    not empty: :func:`free_wing_rhs_unsteady`); returns the values of
    :func:`freewing.core.eom.state_trig`, taken once for the loads and the mechanics."""
    loads = stack_empty(2, 7)  # generalized forces F and their w_dot part F_wdot
    F, F_wdot = loads[0], loads[1]
    for i in range(7):
        F[i] = 0.0
        F_wdot[i] = 0.0
    trig = state_trig(x)
    unsteady = lag.shape[0] > 0
    if unsteady:
        Ma = stack_empty(7, 7)  # the apparent mass, lower triangle
        for i in range(7):
            for j in range(i + 1):
                Ma[i, j] = 0.0
        for i in range(lag.shape[0]):
            lag_dot[i] = 0.0
            lag_ss[i] = lag[i]
        if aero_on:
            add_unsteady_aero_forces(x, lag, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot,
                                     diag, lag_dot, lag_ss, Ma)  # fmt: skip
    elif aero_on:
        add_aero_forces(x, ctrl, JRC, JLC, RRC, RLC, ap, trig, F, F_wdot, diag)
    T = ctrl[1] if thrust_law == 0 else max(-F[0], 0.0)
    diag[11] = T
    F[0] += T  # along x_f through the thrust point (ap[30:33])
    F[4] += ap[32] * T
    F[5] -= ap[31] * T
    F[6] += ctrl[2] - damping * x[13]
    if unsteady:
        state_derivative_added(x, F, F_wdot, MC, GC, locked, trig, Ma, xdot)
    else:
        state_derivative_with(x, F, F_wdot, MC, GC, locked, trig, xdot)
    return trig


@_jit
def specific_force(x, xdot, r, g, out):
    """Specific force (m/s^2, fuselage axes) at point r (m, fuselage axes from the fuselage cg)
    of the fuselage: a_P - g with a_P = Vdot + w x V + wdot x r + w x (w x r) (transport
    theorem, e.g. Etkin & Reid, Dynamics of Flight, sec. 4.2), from the full
    multibody state and its derivative."""
    _specific_force(x, xdot, r, g, math.cos(x[3]), math.sin(x[3]), math.cos(x[4]),
                    math.sin(x[4]), out)  # fmt: skip


@_inline
def _specific_force(x, xdot, r, g, cf, sf, ct, st, out):
    """:func:`specific_force` with cos, sin of phi and theta given."""
    u, v, w, p, q, r_ = x[7], x[8], x[9], x[10], x[11], x[12]
    ud, vd, wd, pd, qd, rd = xdot[7], xdot[8], xdot[9], xdot[10], xdot[11], xdot[12]
    wxr0 = q * r[2] - r_ * r[1]
    wxr1 = r_ * r[0] - p * r[2]
    wxr2 = p * r[1] - q * r[0]
    a0 = ud + q * w - r_ * v + qd * r[2] - rd * r[1] + q * wxr2 - r_ * wxr1
    a1 = vd + r_ * u - p * w + rd * r[0] - pd * r[2] + r_ * wxr0 - p * wxr2
    a2 = wd + p * v - q * u + pd * r[1] - qd * r[0] + p * wxr1 - q * wxr0
    out[0] = a0 - g * -st  # minus g n_f, n_f as in freewing.core.eom.gravity_direction
    out[1] = a1 - g * (sf * ct)
    out[2] = a2 - g * (cf * ct)


#: Names of the outputs filled by :func:`free_wing_outputs` (SI, rad; n_* in units of g0,
#: n_z positive when the specific force points up, i.e. n_z = 1 in level flight).
OUTPUTS: tuple[str, ...] = (
    "alpha", "airspeed", "theta", "q", "theta_w", "s", "n_x", "n_y", "n_z", "alpha_wing",
    "beta", "altitude", "gamma",
)  # fmt: skip
N_OUT = len(OUTPUTS)
G0 = 9.80665  # standard gravity for load factors, m/s^2


@_jit
def free_wing_outputs(x, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                      thrust_law, payload, g, xdot, diag, out):
    """Evaluate the model (:func:`free_wing_rhs`) and fill ``out`` (:data:`OUTPUTS`) and
    ``xdot``; payload (3,): the payload point (m, fuselage axes from the fuselage cg). Vectors of
    another length (also payload and out) raise
    :class:`freewing.core.checks.KernelArgumentError`."""
    x, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, payload, xdot, diag, out = (
        borrow(x), borrow(ctrl), borrow(MC), borrow(GC), borrow(JRC), borrow(JLC), borrow(RRC),
        borrow(RLC), borrow(ap), borrow(payload), borrow(xdot), borrow(diag), borrow(out))
    if (x.shape[0] != 14 or ctrl.shape[0] != N_CTRL or ap.shape[0] != N_AERO
            or payload.shape[0] != 3 or xdot.shape[0] != 14 or diag.shape[0] != N_DIAG
            or out.shape[0] != N_OUT):  # fmt: skip
        lengths = (x.shape[0], ctrl.shape[0], ap.shape[0], payload.shape[0], xdot.shape[0],
                   diag.shape[0], out.shape[0])  # fmt: skip
        raise ck.KernelArgumentError(ck.FREE_WING_OUTPUTS, lengths,
                                     (14, N_CTRL, N_AERO, 3, 14, N_DIAG, N_OUT))  # fmt: skip
    none = x[:0]
    _outputs(x, none, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
             thrust_law, payload, g, xdot, none, none, diag, out)  # fmt: skip


@_jit
def free_wing_outputs_unsteady(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on,
                               locked, thrust_law, payload, g, xdot, lag_dot, lag_ss, diag,
                               out):  # fmt: skip
    """:func:`free_wing_outputs` of the unsteady reading (lag, lag_dot, lag_ss as in
    :func:`free_wing_rhs_unsteady`). Lengths are not checked: the closed loop
    (:mod:`freewing.simulation.loop`) passes its own slices; use :func:`free_wing_rhs_unsteady`
    to check them."""
    x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, payload, xdot, lag_dot, lag_ss, diag, out = (
        borrow(x), borrow(lag), borrow(ctrl), borrow(MC), borrow(GC), borrow(JRC),
        borrow(JLC), borrow(RRC), borrow(RLC), borrow(ap), borrow(payload), borrow(xdot),
        borrow(lag_dot), borrow(lag_ss), borrow(diag), borrow(out))  # fmt: skip
    _outputs(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
             thrust_law, payload, g, xdot, lag_dot, lag_ss, diag, out)  # fmt: skip


@_inline
def _outputs(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
             thrust_law, payload, g, xdot, lag_dot, lag_ss, diag, out):
    """:func:`free_wing_outputs` on checked, borrowed arguments."""
    cf, sf, ct, st, _, _, _, _ = _rhs(x, lag, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
                                      aero_on, locked, thrust_law, xdot, lag_dot, lag_ss,
                                      diag)  # fmt: skip
    f = stack_empty(1, 3)[0]
    _specific_force(x, xdot, payload, g, cf, sf, ct, st, f)  # at the payload
    if aero_on:
        out[0] = diag[0]
        out[1] = diag[1]
        out[9] = 0.5 * (diag[2] + diag[3])
        out[10] = diag[10]
    else:
        V = np.sqrt(x[7] ** 2 + x[8] ** 2 + x[9] ** 2)
        out[0] = np.arctan2(x[9], x[7])
        out[1] = V
        out[9] = out[0] + x[6]
        out[10] = np.arcsin(x[8] / V) if V > 0.0 else 0.0  # sideslip; none at rest
    out[2] = x[4]
    out[3] = x[11]
    out[4] = x[6]
    out[5] = x[13]
    out[6] = f[0] / G0
    out[7] = f[1] / G0
    out[8] = -f[2] / G0
    out[11] = -x[2]
    vg = np.sqrt(xdot[0] ** 2 + xdot[1] ** 2 + xdot[2] ** 2)
    out[12] = np.arcsin(-xdot[2] / vg) if vg > 0.0 else 0.0
