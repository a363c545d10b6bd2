"""Compiled closed-loop right-hand side and the fixed-step RK4 loop (Numba, no Python per step).

Augmented state y (18,) = the 14 plant states (:data:`freewing.model.STATE_NAMES`) followed by
the 4 controller states (:data:`freewing.control.CONTROLLER_STATES`). The plant is
:func:`freewing.core.rhs.free_wing_outputs`, the controllers :mod:`freewing.control.kernels`.

Wind: ``u_open[3:9]`` is a held wind (wing, tail; m/s NED) to which a gust record ``gust``
(k, 3) of NED samples at times k * ``gdt`` is added, linearly interpolated and held before the
first and after the last sample. The wing sees the record at t, the tailplane and fin at
t - ``delay`` (frozen field, Taylor: delay = wing-to-tail arm / V).

End conditions: :func:`end_margins` returns six margins (> 0 while the flight may go on) in the
order of :data:`freewing.simulation.events.REASONS` [2:].
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..control.controllers import P as _CP
from ..control.kernels import apply_controls, controller_rates
from ..core.aero import N_DIAG
from ..core.rhs import N_OUT, free_wing_outputs
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE

ALPHA_INERTIAL = _CP["alpha_inertial"]

_jit = njit(cache=True)
N_AUG = 18
#: Length of the applied-control vector (:meth:`freewing.model.Inputs.as_array`).
N_CTRL = 11
N_MARGINS = 6
NONFINITE, ATMOSPHERE = 1, 3  # reason codes (:data:`freewing.simulation.events.REASONS`)


@_jit
def gust_at(gust, gdt, t, ctrl, k0):
    """ctrl[k0:k0+3] += the gust record linearly interpolated at t (held outside it)."""
    n = gust.shape[0]
    if n == 0:
        return
    s = t / gdt
    if s <= 0.0:
        i, f = 0, 0.0
    elif s >= n - 1:
        i, f = n - 1, 0.0
    else:
        i = int(s)
        f = s - i
    j = min(i + 1, n - 1)
    for c in range(3):
        ctrl[k0 + c] += (1.0 - f) * gust[i, c] + f * gust[j, c]


@_jit
def augmented_rhs(t, y, cfg, dy, ctrl, diag, out):
    """dy (18,) of the closed loop at time t (s); fills ctrl (9,) with the applied controls and
    winds, diag (:data:`freewing.core.aero.DIAGNOSTICS`) and out (:data:`freewing.core.rhs.
    OUTPUTS`). cfg: the closed-loop configuration tuple built by
    :func:`freewing.simulation.simulate` (u_open, controller parameters, gust record, its
    spacing, tail delay, ``model.arrays.rhs_args()``, damping, aero_on, locked, thrust_law,
    payload, g). Returns 0, or the reason code ATMOSPHERE / NONFINITE without evaluating the
    plant (dy, diag, out set to NaN) if the altitude is outside the ISA kernel's range or
    not finite."""
    u_open, cp, gust, gdt, delay, plant, damping, aero_on, locked, thrust_law, payload, g = cfg
    alt = -y[2]
    if not (ISA_CORE_MIN_ALTITUDE <= alt <= ISA_CORE_MAX_ALTITUDE):
        dy[:] = np.nan
        diag[:] = np.nan
        out[:] = np.nan
        return ATMOSPHERE if math.isfinite(alt) else NONFINITE
    MC, GC, JRC, JLC, RRC, RLC, ap = plant
    z = y[14:N_AUG]
    m_cmd = apply_controls(z, u_open, cp, ctrl)
    for i in range(3, ctrl.shape[0]):  # winds, then held aileron and rudder if given
        ctrl[i] = u_open[i] if i < u_open.shape[0] else 0.0
    gust_at(gust, gdt, t, ctrl, 3)
    gust_at(gust, gdt, t - delay, ctrl, 6)
    free_wing_outputs(y[:14], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                      thrust_law, payload, g, dy[:14], diag, out)
    alpha_meas = math.atan2(y[9], y[7]) if cp[ALPHA_INERTIAL] != 0.0 else out[0]
    controller_rates(z, alpha_meas, out[8], u_open, m_cmd, cp, dy[14:N_AUG])
    return 0


@_jit
def end_margins(y, out, diag, ev, m):
    """m (6,): ground (altitude - floor, m), atmosphere (distance to the -2000..20000 m range of
    the ISA kernel), airspeed - minimum (m/s), fuselage alpha, wing alpha (worse half) and
    theta_w to their limits (rad). ev = (floor, v_min, alpha lo, hi, wing alpha lo, hi,
    theta_w lo, hi), +-inf where off."""
    alt = -y[2]
    m[0] = alt - ev[0]
    m[1] = min(alt - ISA_CORE_MIN_ALTITUDE, ISA_CORE_MAX_ALTITUDE - alt)
    m[2] = out[1] - ev[1]
    m[3] = min(out[0] - ev[2], ev[3] - out[0])
    m[4] = min(min(diag[2], diag[3]) - ev[4], ev[5] - max(diag[2], diag[3]))
    m[5] = min(y[6] - ev[6], ev[7] - y[6])


@_jit
def _finite(a):
    for v in a:
        if not math.isfinite(v):
            return False
    return True


@_jit
def _reason(y, dy, out, diag, ev, m):
    """0 = go on, else the reason code (:data:`freewing.simulation.events.REASONS`)."""
    if not (_finite(y) and _finite(dy) and _finite(out)):
        return NONFINITE
    end_margins(y, out, diag, ev, m)
    for i in range(N_MARGINS):
        if m[i] <= 0.0:
            return i + 2
    return 0


@_jit
def rk4_run(y0, dt, n_steps, cfg, ev, T, Y, D, C, Out):
    """Classical RK4 with fixed step dt (s) for n_steps steps from y0 at t = 0.

    Fills row k of T (time), Y (18 states), D (14 plant state derivatives), C (elevator rad,
    thrust applied N, hinge moment N m) and Out (outputs) at t_k = k dt; the right-hand side at
    a sample is the first RK4 stage of the next step. Stops at the first sample where an end
    condition holds (kept; a non-finite sample is dropped), or after the last good sample if
    an RK4 stage leaves the atmosphere range or is not finite. Returns (samples kept,
    reason)."""
    y = y0.copy()
    K = np.empty((4, N_AUG))  # the RK4 stages
    tmp = np.empty(N_AUG)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    scratch = np.empty(N_CTRL)
    sd = np.zeros(N_DIAG)
    so = np.empty(N_OUT)
    m = np.empty(N_MARGINS)
    for k in range(n_steps + 1):
        t = k * dt
        r = augmented_rhs(t, y, cfg, K[0], ctrl, diag, out)
        if r != 0:  # not evaluable (outside the atmosphere, not finite): dropped
            return k, r
        r = _reason(y, K[0], out, diag, ev, m)
        if r == NONFINITE:
            return k, r
        T[k] = t
        Y[k] = y
        D[k] = K[0, :14]
        C[k, 0] = ctrl[0]
        C[k, 1] = diag[11]
        C[k, 2] = ctrl[2]
        Out[k] = out
        if r != 0 or k == n_steps:
            return k + 1, r
        for j in range(1, 4):
            c = dt if j == 3 else 0.5 * dt
            for i in range(N_AUG):
                tmp[i] = y[i] + c * K[j - 1, i]
            r = augmented_rhs(t + c, tmp, cfg, K[j], scratch, sd, so)
            if r != 0:
                return k + 1, r
        for i in range(N_AUG):
            y[i] += dt / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
    return n_steps + 1, 0


@_jit
def evaluate_samples(T, Y, cfg, D, C, Out):
    """D, C, Out (as in :func:`rk4_run`) at given samples (T, Y), e.g. of the adaptive path."""
    dy = np.empty(N_AUG)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    for k in range(T.shape[0]):
        augmented_rhs(T[k], Y[k], cfg, dy, ctrl, diag, out)
        D[k] = dy[:14]
        C[k, 0] = ctrl[0]
        C[k, 1] = diag[11]
        C[k, 2] = ctrl[2]
        Out[k] = out


@_jit
def margins_at(t, y, cfg, ev, m):
    """The end margins (:func:`end_margins`) at (t, y); for the adaptive path's events."""
    dy = np.empty(N_AUG)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    augmented_rhs(t, y, cfg, dy, ctrl, diag, out)
    end_margins(y, out, diag, ev, m)
