"""Compiled flight of a whole mission: the phase logic, the load-factor schedule and the
controllers around the plant, integrated by classical RK4 in one Numba loop (no Python per
step; :func:`freewing.scenarios.mission.fly` is the friendly front).

Why a loop of its own: a mission switches set-point, feed-forward and thrust law when the
flight-path angle or a limit is reached, ramps its n_z set-point continuously, and flies the
fixed-wing twin with an elevator n_z loop -- none of which :func:`freewing.simulation.simulate`
(constant set-points, end conditions only) can express. The plant is the same compiled
right-hand side (:func:`freewing.core.rhs.free_wing_outputs`), the free wing's controllers the
same compiled laws (:func:`freewing.control.kernels.apply_controls`, ``controller_rates``), with
the n_z set-point and the feed-forward hinge moment of the instant written into them; the
fixed-wing twin's elevator loop is :mod:`freewing.control.nz_elevator`.

Augmented state y (19,): the 14 plant states, the four controller states of
:data:`freewing.control.CONTROLLER_STATES`, and the fixed-wing elevator loop's integral (g s).
The elevator servo and n_z sensor states are shared by both configurations.

Set-point ramps (jerk-limited transitions): n_ref(t) = n_a + (n_b - n_a) (1 - cos(pi s)) / 2,
s = (t - t_0)/tau clipped to [0, 1], tau = pi |n_b - n_a| / (2 J): the load factor changes with
continuous rate, its largest rate (the jerk, g/s) being J.

Phases (:data:`PHASES`) switch at samples (steps of dt). Schedule parameters ``sp``:
:data:`SCHEDULE`. Hard limits end the mission (:data:`END_REASONS`), soft ones end a phase
early (:data:`PHASE_REASONS`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..control.controllers import P as _CP
from ..control.kernels import apply_controls, controller_rates
from ..control.nz_elevator import elevator_command, rates
from ..core.aero import CTRL_AILERON, CTRL_RUDDER, N_DIAG
from ..core.rhs import N_OUT, free_wing_outputs
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE, isa_core

N_CTRL = CTRL_RUDDER + 1  # the applied-control vector of freewing.model.Inputs.as_array

_jit = njit(cache=True)

PHASES: tuple[str, ...] = ("level", "pull-up", "injection", "arc", "pull-out", "recovery")
#: Why a phase ended (codes stored in the phase log).
PHASE_REASONS: tuple[str, ...] = (
    "duration", "gamma_entry reached", "ramp complete", "airspeed limit near",
    "dynamic-pressure limit near", "Mach limit near", "altitude floor near",
    "gamma_exit reached", "level flight reached", "mission ended",
)  # fmt: skip
#: Why the mission ended: completed, or the hard limit that was crossed.
END_REASONS: tuple[str, ...] = (
    "completed", "non-finite", "atmosphere", "altitude floor", "airspeed limit",
    "dynamic-pressure limit", "Mach limit", "load-factor limit", "fuselage-alpha limit",
    "wing-alpha limit", "theta_w limit", "duration limit",
)  # fmt: skip
#: Layout of the schedule parameter vector ``sp``.
SCHEDULE: tuple[str, ...] = (
    "n_pull", "n_target", "jerk", "gamma_entry", "gamma_exit", "hinge_moment_per_g",
    "elevator_cl0", "elevator_per_cl", "wing_loading", "thrust_pull_up", "thrust_level",
    "thrust_pull_out",
    "level_time", "recovery_time", "floor", "max_airspeed", "max_dynamic_pressure",
    "max_mach", "margin", "fixed_wing", "max_time", "max_load_factor", "drag_cd0", "drag_k",
    "area_over_mass", "mass",
)  # fmt: skip
S = {k: i for i, k in enumerate(SCHEDULE)}
N_AUG = 19
N_EXTRA = 4  # stored per sample: n_ref (g), phase, dynamic pressure (Pa), Mach number
N_PHASE_LOG = len(PHASES)
#: Interval (s) at which the arc predicts the pull-out against the limits.
PREDICT_INTERVAL = 0.05

_NPULL, _NTGT, _JERK, _GENT, _GEXIT = (S[k] for k in ("n_pull", "n_target", "jerk",
                                                      "gamma_entry", "gamma_exit"))
_M0, _DE0, _DEG = S["hinge_moment_per_g"], S["elevator_cl0"], S["elevator_per_cl"]
_WS = S["wing_loading"]
_TFULL, _TLEV, _TPO = S["thrust_pull_up"], S["thrust_level"], S["thrust_pull_out"]
_TLEVEL0, _TREC, _FLOOR = S["level_time"], S["recovery_time"], S["floor"]
_VMAX, _QMAX, _MMAX, _MARGIN = (S[k] for k in ("max_airspeed", "max_dynamic_pressure",
                                               "max_mach", "margin"))
_FIXED, _TMAX, _NMAX = S["fixed_wing"], S["max_time"], S["max_load_factor"]
_CD0, _K, _SM, _MASS = S["drag_cd0"], S["drag_k"], S["area_over_mass"], S["mass"]
_N_REF, _ALPHA_INERTIAL = _CP["nz_ref"], _CP["alpha_inertial"]


@_jit
def ramp_time(n_a, n_b, jerk):
    """Duration tau (s) of the cosine ramp from n_a to n_b (g) with peak rate ``jerk`` (g/s)."""
    return math.pi * abs(n_b - n_a) / (2.0 * jerk)


@_jit
def ramp_value(ramp, t):
    """n_ref (g) at t of the ramp (t_0, tau, n_a, n_b)."""
    if ramp[1] <= 0.0:
        return ramp[3]
    s = (t - ramp[0]) / ramp[1]
    s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
    return ramp[2] + (ramp[3] - ramp[2]) * 0.5 * (1.0 - math.cos(math.pi * s))


@_jit
def _gust_at(gust, gdt, t, ctrl, k0):
    """ctrl[k0:k0+3] = the gust record (k, 3) linearly interpolated at t, held outside."""
    n = gust.shape[0]
    if n == 0:
        ctrl[k0] = ctrl[k0 + 1] = ctrl[k0 + 2] = 0.0
        return
    s = t / gdt
    i = 0 if s <= 0.0 else (n - 1 if s >= n - 1 else int(s))
    f = 0.0 if (s <= 0.0 or s >= n - 1) else s - i
    j = min(i + 1, n - 1)
    for c in range(3):
        ctrl[k0 + c] = (1.0 - f) * gust[i, c] + f * gust[j, c]


@_jit
def mission_rhs(t, y, plant, damping, aero_on, locked, payload, g, cp, fw, sp, ramp, thrust,
                law, gust, gdt, delay, u_open, r3, dy, ctrl, diag, out):
    """dy (19,) of the closed loop at t; fills ctrl (N_CTRL,; aileron and rudder held at 0),
    diag, out (u_open (3,), r3 (3,): scratch). Returns 0, or the end reason code of a state
    outside the atmosphere range (2) or not finite (1)."""
    alt = -y[2]
    if not (ISA_CORE_MIN_ALTITUDE <= alt <= ISA_CORE_MAX_ALTITUDE):
        return 2 if math.isfinite(alt) else 1
    MC, GC, JRC, JLC, RRC, RLC, ap = plant
    n_ref = ramp_value(ramp, t)
    fixed = sp[_FIXED] != 0.0
    m_cmd = 0.0
    if fixed:
        ctrl[0] = y[15]
        ctrl[1] = thrust
        ctrl[2] = 0.0
    else:
        cp[_N_REF] = n_ref
        u_open[0] = sp[_DE0]
        u_open[1] = thrust
        u_open[2] = n_ref * sp[_M0]
        m_cmd = apply_controls(y[14:18], u_open, cp, ctrl)
    _gust_at(gust, gdt, t, ctrl, 3)
    _gust_at(gust, gdt, t - delay, ctrl, 6)
    ctrl[CTRL_AILERON] = ctrl[CTRL_RUDDER] = 0.0  # the mission flies no lateral controls
    free_wing_outputs(y[:14], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                      law, payload, g, dy[:14], diag, out)
    if fixed:
        qbar = 0.5 * isa_core(alt)[0] * (y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
        d_ff = sp[_DE0] + sp[_DEG] * n_ref * sp[_WS] / qbar
        d_c = elevator_command(n_ref, d_ff, y[16], y[18], y[11], fw)
        rates(n_ref, d_c, y[15], y[16], out[8], fw, r3)
        dy[14] = 0.0
        dy[15] = r3[0]
        dy[16] = r3[1]
        dy[17] = 0.0
        dy[18] = r3[2]
    else:
        alpha_meas = math.atan2(y[9], y[7]) if cp[_ALPHA_INERTIAL] != 0.0 else out[0]
        controller_rates(y[14:18], alpha_meas, out[8], u_open, m_cmd, cp, dy[14:18])
        dy[18] = 0.0
    return 0


@_jit
def pull_out_prediction(V, gamma, alt, g, sp, step=0.1):
    """(altitude lost m, peak airspeed m/s) of a pull-out begun now at airspeed V (m/s),
    flight-path angle gamma (rad) and altitude alt (m): a point mass flying the pull-out's
    set-point (the ramp from the target to n_pull, then n_pull until gamma = 0) along its
    normal with the pull-out thrust and the parabolic drag polar,
    d gamma/dt = (n - cos gamma) g / V, dV/dt = (T - D)/m - g sin gamma, dh/dt = V sin gamma,
    D/m = (S/m) q (C_D0 + k C_L^2), C_L = n m g / (q S) (e.g. Etkin & Reid, *Dynamics of
    Flight*, sec. 6.9; Anderson, *Aircraft Performance and Design*, ch. 5), integrated in
    ``step`` s (semi-implicit Euler). A best estimate; the phase logic keeps ``margin``."""
    ramp = np.array([0.0, ramp_time(sp[_NTGT], sp[_NPULL], sp[_JERK]), sp[_NTGT], sp[_NPULL]])
    sm = sp[_SM]
    h = dh = 0.0
    vmax = V
    t = 0.0
    for _ in range(4000):
        if gamma >= 0.0 and t >= ramp[1]:
            break
        n = ramp_value(ramp, t)
        h_now = min(max(alt + h, ISA_CORE_MIN_ALTITUDE), ISA_CORE_MAX_ALTITUDE)
        q = 0.5 * isa_core(h_now)[0] * V * V
        cl = n * g / (sm * q)
        drag = sm * q * (sp[_CD0] + sp[_K] * cl * cl)
        V += (sp[_TPO] / sp[_MASS] - drag - g * math.sin(gamma)) * step
        if V <= 1.0:
            break
        gamma += (n - math.cos(gamma)) * g / V * step
        h += V * math.sin(gamma) * step
        dh = max(dh, -h)
        vmax = max(vmax, V)
        t += step
        if gamma >= 0.0 and t >= ramp[1]:
            break
    return dh, vmax


@_jit
def _hard_limit(t, y, out, diag, mach, ev, sp):
    """0, or the end reason code of the hard limit crossed at this sample."""
    alt = -y[2]
    if alt < sp[_FLOOR]:
        return 3
    if out[1] > sp[_VMAX]:
        return 4
    if diag[4] > sp[_QMAX]:
        return 5
    if mach > sp[_MMAX]:
        return 6
    if out[8] > sp[_NMAX]:
        return 7
    if out[0] < ev[0] or out[0] > ev[1]:
        return 8
    if min(diag[2], diag[3]) < ev[2] or max(diag[2], diag[3]) > ev[3]:
        return 9
    if y[6] < ev[4] or y[6] > ev[5]:
        return 10
    if t > sp[_TMAX]:
        return 11
    return 0


@_jit
def _finite(a):
    for v in a:
        if not math.isfinite(v):
            return False
    return True


@_jit
def mission_run(y0, dt, stride, plant, damping, aero_on, locked, payload, g, cp0, fw, sp,
                gust, gdt, delay, ev, start_phase, T, Y, D, C, Out, X, LOG):
    """Fly the mission from y0 (19,) at t = 0 in phase ``start_phase`` with RK4 steps of dt
    (s), storing every ``stride``-th sample (and the last) in T, Y, D, C (elevator rad, thrust
    applied N, hinge moment N m), Out (:data:`freewing.core.rhs.OUTPUTS`) and X (n_ref g, phase,
    dynamic pressure Pa, Mach). LOG (phases, 3): start time, end time, reason code
    (:data:`PHASE_REASONS`; -1 = not flown). ev: (fuselage alpha lo, hi, wing alpha lo, hi,
    theta_w lo, hi) rad, +-inf where off. Returns (samples stored, end reason code)."""
    y = y0.copy()
    K = np.empty((4, N_AUG))
    tmp = np.empty(N_AUG)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    sctrl = np.empty(N_CTRL)
    sdiag = np.zeros(N_DIAG)
    sout = np.empty(N_OUT)
    u_open = np.zeros(3)
    r3 = np.empty(3)
    cp = cp0.copy()
    ramp = np.zeros(4)
    for i in range(LOG.shape[0]):
        LOG[i, 0] = LOG[i, 1] = math.nan
        LOG[i, 2] = -1.0
    ph = start_phase
    # the state of the start phase: level at 1 g, or (start_phase = arc) at the target
    n0 = 1.0 if ph < 3 else sp[_NTGT]
    ramp[0], ramp[1], ramp[2], ramp[3] = 0.0, 0.0, n0, n0
    thrust = sp[_TLEV]
    law = 1 if ph in (2, 3) else 0
    LOG[ph, 0] = 0.0
    kept = 0
    k = 0
    reason = 0
    predict_every = max(1, int(round(PREDICT_INTERVAL / dt)))
    cap = T.shape[0]
    while True:
        t = k * dt
        r = mission_rhs(t, y, plant, damping, aero_on, locked, payload, g, cp, fw, sp, ramp,
                        thrust, law, gust, gdt, delay, u_open, r3, K[0], ctrl, diag, out)
        if r == 0 and not (_finite(y) and _finite(K[0]) and _finite(out)):
            r = 1
        if r != 0:
            reason = r
            break
        alt = -y[2]
        mach = out[1] / isa_core(alt)[3]
        hard = _hard_limit(t, y, out, diag, mach, ev, sp)
        # --- phase logic at this sample
        n_now = ramp_value(ramp, t)
        new_phase = -1
        why = 0
        if hard == 0:
            if ph == 0:
                if t >= sp[_TLEVEL0] - 0.5 * dt:
                    new_phase, why = 1, 0
            elif ph == 1:
                if out[12] >= sp[_GENT]:
                    new_phase, why = 2, 1
                elif out[1] >= sp[_VMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 2, 3
                elif diag[4] >= sp[_QMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 2, 4
                elif mach >= sp[_MMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 2, 5
            elif ph == 2:
                if t >= ramp[0] + ramp[1] - 0.5 * dt:
                    new_phase, why = 3, 2
            elif ph == 3 and (k % predict_every == 0 or out[12] <= -sp[_GEXIT]):
                dh, vpk = pull_out_prediction(out[1], out[12], alt, g, sp)
                low = max(alt - dh * (1.0 + sp[_MARGIN]), ISA_CORE_MIN_ALTITUDE)
                rho_low, _, _, a_low = isa_core(low)
                if out[12] <= -sp[_GEXIT]:
                    new_phase, why = 4, 7
                elif low <= sp[_FLOOR]:
                    new_phase, why = 4, 6
                elif vpk >= sp[_VMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 4, 3
                elif 0.5 * rho_low * vpk * vpk >= sp[_QMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 4, 4
                elif vpk / a_low >= sp[_MMAX] * (1.0 - sp[_MARGIN]):
                    new_phase, why = 4, 5
            elif ph == 4:
                lead = (sp[_NPULL] - 1.0) * g * ramp_time(sp[_NPULL], 1.0, sp[_JERK]) / (
                    2.0 * out[1])
                if out[12] >= -lead:
                    new_phase, why = 5, 8
            elif ph == 5:
                if t >= ramp[0] + ramp[1] + sp[_TREC] - 0.5 * dt:
                    new_phase, why = 6, 0
        last = hard != 0 or new_phase == 6
        if (k % stride == 0 or last) and kept < cap:
            T[kept] = t
            Y[kept] = y
            D[kept] = K[0, :14]
            C[kept, 0] = ctrl[0]
            C[kept, 1] = diag[11]
            C[kept, 2] = ctrl[2]
            Out[kept] = out
            X[kept, 0] = n_now
            X[kept, 1] = ph
            X[kept, 2] = diag[4]
            X[kept, 3] = mach
            kept += 1
        if hard != 0:
            reason = hard
            break
        if new_phase >= 0:
            LOG[ph, 1] = t
            LOG[ph, 2] = why
            if new_phase == 6:
                break
            ph = new_phase
            LOG[ph, 0] = t
            if ph == 1:
                ramp[0], ramp[1], ramp[2], ramp[3] = (t, ramp_time(n_now, sp[_NPULL], sp[_JERK]),
                                                      n_now, sp[_NPULL])
                thrust, law = sp[_TFULL], 0
            elif ph == 2:
                ramp[0], ramp[1], ramp[2], ramp[3] = (t, ramp_time(n_now, sp[_NTGT], sp[_JERK]),
                                                      n_now, sp[_NTGT])
                law = 1
            elif ph == 4:
                ramp[0], ramp[1], ramp[2], ramp[3] = (t, ramp_time(n_now, sp[_NPULL], sp[_JERK]),
                                                      n_now, sp[_NPULL])
                thrust, law = sp[_TPO], 0
            elif ph == 5:
                ramp[0], ramp[1], ramp[2], ramp[3] = (t, ramp_time(n_now, 1.0, sp[_JERK]),
                                                      n_now, 1.0)
                thrust, law = sp[_TLEV], 0
        # --- one RK4 step
        for j in range(1, 4):
            c = dt if j == 3 else 0.5 * dt
            for i in range(N_AUG):
                tmp[i] = y[i] + c * K[j - 1, i]
            r = mission_rhs(t + c, tmp, plant, damping, aero_on, locked, payload, g, cp, fw, sp,
                            ramp, thrust, law, gust, gdt, delay, u_open, r3, K[j], sctrl,
                            sdiag, sout)
            if r != 0:
                break
        if r != 0:
            reason = r
            break
        for i in range(N_AUG):
            y[i] += dt / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
        k += 1
    if reason != 0 and ph < N_PHASE_LOG:
        LOG[ph, 1] = T[kept - 1] if kept > 0 else 0.0
        LOG[ph, 2] = 9
    return kept, reason
