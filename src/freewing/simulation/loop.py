"""Compiled closed loop and its integrators (Numba, no Python per step): fixed-step RK4 and the
error-controlled Dormand-Prince 5(4) pair, one loop for every run the toolkit flies.

Augmented state y (:data:`N_AUG` = 23,) = the 14 plant states (:data:`freewing.model.
STATE_NAMES`), then the controller states :data:`AUGMENTED_CONTROLLER_STATES`: the paper's
four (:data:`freewing.control.CONTROLLER_STATES`, y[14:18]), the fixed-wing elevator n_z
loop's integral (y[18], :mod:`freewing.control.nz_elevator`) and the four lateral ones
(:data:`freewing.control.lateral.LATERAL_STATES`, y[19:23]); a state-space controller block
(:mod:`freewing.control.block`: its actuators, sensors and controller states) follows at the
offset its packed vector names (cfg[16]; empty: none). The plant is
:func:`freewing.core.rhs.free_wing_outputs`, the controllers :mod:`freewing.control.kernels`,
:func:`freewing.control.lateral.lateral_rates` and :mod:`freewing.control.nz_elevator`; a
loop that is off has zero rates. A run may carry a manoeuvre schedule
(:mod:`freewing.simulation.maneuver`: the phases of a parabolic flight), which sets the n_z
set-point, feed-forward and thrust at every instant.

Wind: ``u_open[3:9]`` is a held wind (wing, tail; m/s NED) to which a gust record ``gust``
(k, 3) of NED samples at times k * ``gdt`` is added, linearly interpolated and held before the
first and after the last sample. The wing sees the record at t, the tailplane and fin at
t - ``delay`` (frozen field, Taylor: delay = wing-to-tail arm / V).

End conditions: :func:`end_margins` returns six margins (> 0 while the flight may go on) in the
order of :data:`freewing.simulation.events.REASONS` [2:].

Unsteady aerodynamics (``FreeWing(..., aero_model="unsteady")``): the lag states
(:data:`freewing.aerodynamics.unsteady.LAG_STATE_NAMES`) follow the controller states, y[LAG0:
LAG0 + N_LAG]; a run carries them when its augmented state is that long (y0 of
:func:`freewing.simulation.simulate.prepare`), and every loop here takes the length of y.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..aerodynamics.unsteady import N_LAG
from ..control import block as cblock
from ..control.controllers import CONTROLLER_STATES
from ..control.controllers import P as _CP
from ..control.kernels import (
    A_ON,
    E_RATE,
    N_ON,
    N_TAU,
    S_TAU,
    apply_controls,
    controller_rates,
    servo_command,
    servo_command_rate,
)
from ..control.lateral import LATERAL_STATES, LP, lateral_rates
from ..control.nz_elevator import elevator_command
from ..control.nz_elevator import rates as elevator_loop_rates
from ..core.aero import CTRL_AILERON, CTRL_RUDDER, N_CTRL, N_DIAG  # N_CTRL: the applied controls
from ..core.eom import stack_empty
from ..core.rhs import N_OUT, free_wing_outputs, free_wing_outputs_unsteady
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE, isa_core
from . import maneuver as mv

ALPHA_INERTIAL = _CP["alpha_inertial"]
_N_REF = _CP["nz_ref"]
_NY_ON, _ROLL_ON = LP["ny_on"], LP["roll_on"]
_M0, _DE0 = mv.S["hinge_moment_per_g"], mv.S["elevator_cl0"]
_DEG, _WS = mv.S["elevator_per_cl"], mv.S["wing_loading"]
_PROBE_LEAD, _N_SET0, _N_CMD, _M0B, _OFFSET = (cblock.H[k] for k in (
    "probe_lead", "n_set0", "n_cmd", "moment_per_g", "offset"))  # fmt: skip

_jit = njit(cache=True)
_inline = njit(cache=True, inline="always")  # small helpers: no compiled module of their own
#: Controller states after the 14 plant states of the augmented state.
AUGMENTED_CONTROLLER_STATES: tuple[str, ...] = (*CONTROLLER_STATES, "n_z_elevator_integral",
                                                *LATERAL_STATES)  # fmt: skip
N_AUG = 14 + len(AUGMENTED_CONTROLLER_STATES)
N_LONGITUDINAL = 18  # plant and the paper's four controller states
SERVO = 15  # index of the elevator servo in the augmented state
SENSOR = 16  # index of the n_z sensor (the n_z loop's measurement lag) in the augmented state
FW_INTEGRAL, LATERAL0 = 18, 19  # indices of the elevator n_z integral and the lateral states
LAG0 = N_AUG  # index of the first aerodynamic lag state (unsteady reading), after the others
#: Stored controls per sample: elevator (rad), thrust applied (N), hinge moment (N m),
#: aileron, rudder (rad).
N_C = 5
N_MARGINS = 6
NONFINITE, ATMOSPHERE, AIRSPEED = 1, 3, 4  # reason codes (:data:`freewing.simulation.events.
#: REASONS`)
MANEUVER = 10  # the manoeuvre schedule ended the run (its own code: maneuver.END_REASONS)
MIN_AIRSPEED = 1e-6  # m/s: below it the aerodynamic model (which divides by V) is not evaluated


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
    """dy (N_AUG,) of the closed loop at time t (s); fills ctrl (N_CTRL,) with the applied
    controls and winds (then aileron and rudder), diag (:data:`freewing.core.aero.DIAGNOSTICS`)
    and out (:data:`freewing.core.rhs.OUTPUTS`). cfg: the closed-loop configuration tuple built
    by :func:`freewing.simulation.simulate.prepare` (u_open, controller parameters, gust
    record, its spacing, tail delay, ``model.arrays.rhs_args()``, damping, aero_on, locked,
    thrust_law, payload, g, lateral controller parameters, fixed-wing elevator n_z loop
    parameters (empty: off), manoeuvre parameters and state (empty: none)). With a manoeuvre
    the schedule writes the n_z set-point, the feed-forward hinge moment n_ref M0, the thrust
    and its law of the instant into u_open and the controller parameters (they are the run's
    own arrays). Returns 0, or the reason code ATMOSPHERE / NONFINITE without evaluating the
    plant (dy, diag, out set to NaN) if the altitude is outside the ISA kernel's range or
    not finite, or AIRSPEED if the fuselage's airspeed is below MIN_AIRSPEED (the
    aerodynamic kernels divide by it)."""
    (u_open, cp, gust, gdt, delay, plant, damping, aero_on, locked, thrust_law, payload, g,
     lp, fw, sp, sched, cb, bs) = cfg  # fmt: skip
    alt = -y[2]
    if not (ISA_CORE_MIN_ALTITUDE <= alt <= ISA_CORE_MAX_ALTITUDE):
        dy[:] = np.nan
        diag[:] = np.nan
        out[:] = np.nan
        return ATMOSPHERE if math.isfinite(alt) else NONFINITE
    MC, GC, JRC, JLC, RRC, RLC, ap = plant
    law = thrust_law
    n_ref = 0.0
    elevator_loop = fw.shape[0] > 0
    if sched.shape[0] > 0:  # the manoeuvre's set-point, feed-forward and thrust of the instant
        n_ref = mv.ramp_value(sched, t)
        law = int(sched[5])
        u_open[1] = sched[4]
        if not elevator_loop:
            cp[_N_REF] = n_ref
            u_open[0] = sp[_DE0]
            u_open[2] = n_ref * sp[_M0]
    z = y[14:18]
    if elevator_loop:
        ctrl[0], ctrl[1], ctrl[2] = y[SERVO], u_open[1], u_open[2]
        m_cmd = 0.0
    else:
        m_cmd = apply_controls(z, u_open, cp, ctrl)
    for i in range(3, ctrl.shape[0]):  # winds, then held aileron and rudder if given
        ctrl[i] = u_open[i] if i < u_open.shape[0] else 0.0
    gust_at(gust, gdt, t, ctrl, 3)
    gust_at(gust, gdt, t - delay, ctrl, 6)
    if lp[_NY_ON] != 0.0:
        ctrl[CTRL_RUDDER] = y[LATERAL0 + 2]
    if lp[_ROLL_ON] != 0.0:
        ctrl[CTRL_AILERON] = y[LATERAL0 + 3]
    if cb.shape[0] > 0:  # the block's actuators drive their channels
        cblock.apply_actuators(y, cb, ctrl)
    if _airspeed_below(y, ctrl, aero_on, MIN_AIRSPEED):
        dy[:] = np.nan
        diag[:] = np.nan
        out[:] = np.nan
        return AIRSPEED
    if _core_states(cfg, y.shape[0]) > LAG0:  # the unsteady aerodynamic reading
        free_wing_outputs_unsteady(y[:14], y[LAG0:LAG0 + N_LAG], ctrl, MC, GC, JRC, JLC, RRC,
                                   RLC, ap, damping, aero_on, locked, law, payload, g, dy[:14],
                                   dy[LAG0:LAG0 + N_LAG], stack_empty(1, N_LAG)[0], diag,
                                   out)  # fmt: skip
    else:
        free_wing_outputs(y[:14], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on,
                          locked, law, payload, g, dy[:14], diag, out)  # fmt: skip
    if elevator_loop:  # the fixed-wing twin flies n_ref with the elevator
        qbar = 0.5 * isa_core(alt)[0] * (y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
        d_ff = sp[_DE0] + sp[_DEG] * n_ref * sp[_WS] / qbar
        d_c = elevator_command(n_ref, d_ff, y[16], y[FW_INTEGRAL], y[11], fw)
        r3 = stack_empty(1, 3)[0]
        elevator_loop_rates(n_ref, d_c, y[SERVO], y[16], out[8], fw, r3)
        dy[14], dy[SERVO], dy[16], dy[17], dy[FW_INTEGRAL] = 0.0, r3[0], r3[1], 0.0, r3[2]
    else:
        alpha_meas = math.atan2(y[9], y[7]) if cp[ALPHA_INERTIAL] != 0.0 else out[0]
        controller_rates(z, alpha_meas, out[8], u_open, m_cmd, cp, dy[14:18])
        dy[FW_INTEGRAL] = 0.0
    lateral_rates(y[LATERAL0:N_AUG], out[7], y[3], y[10], y[12], u_open, lp, dy[LATERAL0:N_AUG])
    if cb.shape[0] > 0:
        _block_rates(t, y, dy, out, cfg, n_ref, sched.shape[0] > 0)
    return 0


@_jit
def _block_rates(t, y, dy, out, cfg, n_ref, maneuver):
    """The block's rates (:func:`freewing.control.block.block_rates`) into dy: the wind at the
    air-data probe (held wind plus the gust record ``lead`` s ahead of the wing's), the raw
    measurements, and the set-point, feed-forward moment per g and thrust of the manoeuvre (or
    the controller's held set-point, its moment per g and the design trim without one)."""
    u_open, gust, gdt, g, sp, sched, cb, bs = (cfg[0], cfg[2], cfg[3], cfg[11], cfg[14],
                                               cfg[15], cfg[16], cfg[17])  # fmt: skip
    _, m, _, off, nb = cblock.counts(cb)
    for c in range(3):
        bs[c] = u_open[3 + c]
    gust_at(gust, gdt, t + cb[_PROBE_LEAD], bs, 0)
    raw = bs[3:3 + m]
    cblock.raw_measurements(y, dy, out, bs[:3], g, cb, raw)
    if maneuver:
        cblock.block_rates(y, raw, out[1], n_ref, sp[_M0], sched[4], cb, dy[off:off + nb],
                           bs[3 + m:])  # fmt: skip
    else:
        cblock.block_rates(y, raw, out[1], cb[_N_SET0], cb[_M0B], math.nan, cb,
                           dy[off:off + nb], bs[3 + m:])  # fmt: skip


@_inline
def _core_states(cfg, n):
    """The augmented states before the controller block's (all n without a block): N_AUG, or
    N_AUG + N_LAG with the unsteady reading's lag states."""
    cb = cfg[16]
    return int(cb[_OFFSET]) if cb.shape[0] > 0 else n


@_jit
def live_states(cfg):
    """How many augmented states a run integrates (the error norm of :func:`dopri5_run` is
    taken over them): the 18 of plant and paper controllers, the elevator n_z integral if that
    loop is on, the four lateral states if a lateral loop is on, the block's states but its
    saturation clocks."""
    lp, fw, cb = cfg[12], cfg[13], cfg[16]
    n = N_LONGITUDINAL + (1 if fw.shape[0] > 0 else 0)
    n += cblock.counts(cb)[4] - int(cb[_N_CMD]) if cb.shape[0] > 0 else 0
    return n + (4 if (lp[_NY_ON] != 0.0 or lp[_ROLL_ON] != 0.0) else 0)


@_jit
def _airspeed_below(y, ctrl, aero_on, v_min):
    """Whether the fuselage airspeed |(u, v, w) - R_g^f wind_wing| (or, without aerodynamics,
    |(u, v, w)|) is below v_min (m/s). The wind is rotated only when it could matter, i.e.
    when |(u, v, w)| <= |wind| + v_min."""
    vb = math.sqrt(y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
    if not aero_on:
        return vb < v_min
    g0, g1, g2 = ctrl[3], ctrl[4], ctrl[5]
    if vb > math.sqrt(g0 * g0 + g1 * g1 + g2 * g2) + v_min:
        return False
    cf, sf, ct, st = math.cos(y[3]), math.sin(y[3]), math.cos(y[4]), math.sin(y[4])
    cp, sp = math.cos(y[5]), math.sin(y[5])  # R_g^f (paper Eq. 14)
    w0 = ct * cp * g0 + ct * sp * g1 - st * g2
    w1 = (sf * st * cp - cf * sp) * g0 + (sf * st * sp + cf * cp) * g1 + sf * ct * g2
    w2 = (cf * st * cp + sf * sp) * g0 + (cf * st * sp - sf * cp) * g1 + cf * ct * g2
    a0, a1, a2 = y[7] - w0, y[8] - w1, y[9] - w2
    return math.sqrt(a0 * a0 + a1 * a1 + a2 * a2) < v_min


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


@_inline
def _store(k, t, y, dy, ctrl, diag, out, T, Y, D, C, Out):
    """Row k of the sample buffers: time, state, plant derivatives, the stored controls
    (elevator rad, thrust applied N, hinge moment N m, aileron, rudder rad), outputs."""
    T[k] = t
    for i in range(Y.shape[1]):  # element loops: no broadcasting (and no compiled shape errors)
        Y[k, i] = y[i]
    for i in range(14):
        D[k, i] = dy[i]
    C[k, 0] = ctrl[0]
    C[k, 1] = diag[11]
    C[k, 2] = ctrl[2]
    C[k, 3] = ctrl[CTRL_AILERON]
    C[k, 4] = ctrl[CTRL_RUDDER]
    for i in range(N_OUT):
        Out[k, i] = out[i]


@_jit
def _servo_exact(cfg, dt, exact_servo):
    """Whether the elevator servo is integrated exactly over steps of dt: asked for, an
    elevator loop on whose command is a function of time and the state other than the servo
    (the alpha loop with inertial alpha, or the elevator n_z loop), and a step longer than
    the servo's time constant."""
    cp, fw = cfg[1], cfg[13]
    if not exact_servo:
        return False
    if fw.shape[0] > 0:
        return dt > fw[3]
    return cp[A_ON] != 0.0 and cp[ALPHA_INERTIAL] != 0.0 and dt > cp[S_TAU]


@_jit
def _servo_input(t, y, cfg):
    """The elevator servo's input (rad) at (t, y): the clipped command of the elevator n_z
    loop (:mod:`freewing.control.nz_elevator`) or of the alpha loop (inertial alpha)."""
    u_open, cp, fw, sp, sched = cfg[0], cfg[1], cfg[13], cfg[14], cfg[15]
    if fw.shape[0] > 0:
        n_ref = mv.ramp_value(sched, t)
        alt = min(max(-y[2], ISA_CORE_MIN_ALTITUDE), ISA_CORE_MAX_ALTITUDE)
        qbar = 0.5 * isa_core(alt)[0] * (y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
        d_ff = sp[_DE0] + sp[_DEG] * n_ref * sp[_WS] / qbar
        d_c = elevator_command(n_ref, d_ff, y[16], y[FW_INTEGRAL], y[11], fw)
        return min(max(d_c, fw[5]), fw[6])
    return servo_command(y[14:], math.atan2(y[9], y[7]), u_open, cp)


@_jit
def _servo_limits(cfg):
    """(time constant s, rate limit rad/s) of the elevator servo."""
    fw, cp = cfg[13], cfg[1]
    if fw.shape[0] > 0:
        return fw[3], fw[7]
    return cp[S_TAU], cp[E_RATE]


@_jit
def rk4_run(y0, dt, n_steps, cfg, ev, T, Y, D, C, Out, X, LOG, exact_servo=False):
    """Classical RK4 with fixed step dt (s) for n_steps steps from y0 at t = 0.

    Fills row k of T (time), Y (augmented states), D (14 plant state derivatives), C (the
    :data:`N_C` stored controls) and Out (outputs) at t_k = k dt; the right-hand side at a
    sample is the first RK4 stage of the next step. Stops at the first sample where an end
    condition holds (kept; a non-finite sample is dropped), or after the last good sample if
    an RK4 stage leaves the atmosphere range or is not finite. With a manoeuvre (cfg's
    schedule not empty) :func:`freewing.simulation.maneuver.at_sample` runs at every sample
    (X, LOG: its rows and phase log); a phase change re-evaluates the sample's derivative
    with the new phase's set-points before the step, and its end ends the run (MANEUVER).

    exact_servo: integrate the elevator servo exactly (exponential integration of the linear
    lag, as :func:`dopri5_run` does; without derivatives of the command, so that it serves the
    alpha loop and the elevator n_z loop alike): over each stage the lag is solved in closed
    form (:func:`_lag`) for the input linear from the command at the step's start to the
    command at the stage's state, and over the step for the quadratic through the commands at
    the start, the second (midpoint) stage and the end state; its 5 ms time constant then no
    longer bounds the step (RK4's stability limit on the servo alone is 2.79 tau = 14 ms).
    Otherwise the servo is an RK4 state like the others. Returns (samples kept, reason)."""
    y = y0.copy()
    n = y0.shape[0]  # N_AUG, or with the lag states N_AUG + N_LAG
    K = np.empty((4, n))  # the RK4 stages
    tmp = np.empty(n)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    scratch = np.empty(N_CTRL)
    sd = np.zeros(N_DIAG)
    so = np.empty(N_OUT)
    m = np.empty(N_MARGINS)
    g, sp, sched = cfg[11], cfg[14], cfg[15]
    maneuver = sched.shape[0] > 0
    exact = _servo_exact(cfg, dt, exact_servo)
    alpha_servo = cfg[13].shape[0] == 0
    tau, rate = _servo_limits(cfg)
    for k in range(n_steps + 1):
        t = k * dt
        r = augmented_rhs(t, y, cfg, K[0], ctrl, diag, out)
        if r != 0:  # not evaluable (outside the atmosphere, not finite): dropped
            return k, r
        r = _reason(y, K[0], out, diag, ev, m)
        if r == NONFINITE:
            return k, r
        _store(k, t, y, K[0], ctrl, diag, out, T, Y, D, C, Out)
        if maneuver:
            verdict = mv.at_sample(k, t, y, out, diag, g, sp, sched, LOG, X)
            if verdict == mv.ENDED:
                return k + 1, MANEUVER
            if verdict == mv.SWITCHED:
                augmented_rhs(t, y, cfg, K[0], scratch, sd, so)
        if r != 0 or k == n_steps:
            return k + 1, r
        servo0 = y[SERVO]
        c0 = c0_rate = c_mid = 0.0
        if exact:
            c0 = _servo_input(t, y, cfg)
            if alpha_servo:  # the alpha loop's command rate is known in closed form
                al, al_dot = _alpha_rate(y, K[0])
                c0_rate = servo_command_rate(y[14:], K[0, 14:], al, al_dot, cfg[0], cfg[1])
        for j in range(1, 4):
            c = dt if j == 3 else 0.5 * dt
            for i in range(n):
                tmp[i] = y[i] + c * K[j - 1, i]
            if exact:  # the lag over the stage, for the input through c0 and the stage's
                c_s = _servo_input(t + c, tmp, cfg)
                if alpha_servo:  # quadratic with the rate at the start
                    tmp[SERVO] = _lag(servo0, c, tau, c0, c0_rate,
                                      (c_s - c0 - c0_rate * c) / (c * c), rate)  # fmt: skip
                else:  # linear
                    tmp[SERVO] = _lag(servo0, c, tau, c0, (c_s - c0) / c, 0.0, rate)
                if j == 2:
                    c_mid = c_s
            r = augmented_rhs(t + c, tmp, cfg, K[j], scratch, sd, so)
            if r != 0:
                return k + 1, r
        for i in range(n):
            y[i] += dt / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
        if exact:  # the lag over the step, for the quadratic input through the command at
            # the start (and its rate), or the midpoint (second stage), and the end state
            c_e = _servo_input(t + dt, y, cfg)
            if alpha_servo:
                b1, b2 = c0_rate, (c_e - c0 - c0_rate * dt) / (dt * dt)
            else:
                b1, b2 = quadratic_through(c0, c_mid, c_e, dt)
            y[SERVO] = _lag(servo0, dt, tau, c0, b1, b2, rate)
    return n_steps + 1, 0


@_jit
def rk4_batch(Y0, dt, n_steps, cfg, gusts, delays, EV, SCHED, T, Y, D, C, Out, X, LOG, kept,
              reasons, exact_servo=False):
    """:func:`rk4_run` for R runs in one call: run r starts from Y0[r] with the gust record
    gusts[r], tail delay delays[r] and manoeuvre state SCHED[r] ((R, 0) without) in place of
    cfg's, end conditions EV[r], and fills T[r], Y[r], D[r], C[r], Out[r], X[r], LOG[r] (R
    leading rows of the buffers of :func:`rk4_run`), kept[r] and reasons[r]. Each run is the
    same compiled :func:`rk4_run` call a single run makes, so the results are bit for bit
    those of one-by-one runs."""
    (u_open, cp, _, gdt, _, plant, damping, aero_on, locked, thrust_law, payload, g, lp, fw,
     sp, _, cb, bs) = cfg  # fmt: skip
    for r in range(Y0.shape[0]):
        cfg_r = (u_open, cp, gusts[r], gdt, delays[r], plant, damping, aero_on, locked,
                 thrust_law, payload, g, lp, fw, sp, SCHED[r], cb, bs)  # fmt: skip
        kept[r], reasons[r] = rk4_run(Y0[r], dt, n_steps, cfg_r, EV[r], T[r], Y[r], D[r],
                                      C[r], Out[r], X[r], LOG[r], exact_servo)  # fmt: skip


@_jit
def evaluate_samples(T, Y, cfg, D, C, Out):
    """D, C, Out (as in :func:`rk4_run`) at given samples (T, Y), e.g. of the adaptive path."""
    dy = np.empty(Y.shape[1])
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    for k in range(T.shape[0]):
        augmented_rhs(T[k], Y[k], cfg, dy, ctrl, diag, out)
        _store(k, T[k], Y[k], dy, ctrl, diag, out, T, Y, D, C, Out)


@_jit
def jacobian(t, y, cfg, J):
    """J (n, n) = d y'/d y of :func:`augmented_rhs` at (t, y) by central differences, steps
    1e-6 (1 + |y_i|) (truncation O(h^2), about 1e-9 relative for this smooth model)."""
    n = y.shape[0]
    yp = y.copy()
    f1, f2 = np.empty(n), np.empty(n)
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    for i in range(n):
        h = 1e-6 * (1.0 + abs(y[i]))
        yp[i] = y[i] + h
        augmented_rhs(t, yp, cfg, f1, ctrl, diag, out)
        yp[i] = y[i] - h
        augmented_rhs(t, yp, cfg, f2, ctrl, diag, out)
        yp[i] = y[i]
        for k in range(n):
            J[k, i] = (f1[k] - f2[k]) / (2.0 * h)


@_jit
def margins_at(t, y, cfg, ev, m):
    """The end margins (:func:`end_margins`) at (t, y); for the adaptive path's events."""
    dy = np.empty(y.shape[0])
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    augmented_rhs(t, y, cfg, dy, ctrl, diag, out)
    end_margins(y, out, diag, ev, m)


# Dormand & Prince RK5(4)7M (Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19-26; tableau
# as in Hairer, Norsett & Wanner, Solving Ordinary Differential Equations I, 2nd ed., Table
# II.5.2), first same as last; dense output of order 4 (ibid., sec. II.6, eq. 6.12 and the
# coefficients d_i of its DOPRI5 code).
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0,
                                -5103.0 / 18656.0)  # fmt: skip
_A71, _A73, _A74, _A75, _A76 = (35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0,
                                11.0 / 84.0)  # fmt: skip
_E1, _E3, _E4, _E5, _E6, _E7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0,
                                -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0)  # fmt: skip
_D1, _D3, _D4, _D5, _D6, _D7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                                -10690763975.0 / 1880347072.0,
                                701980252875.0 / 199316789632.0,
                                -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)  # fmt: skip
#: The tableau's nodes and weights as arrays, for the n_z sensor's Lawson stages (row s of
#: _AL: the a_sj of stage s; _BL: b_j, _EL: the error weights, _DL: the dense-output d_j).
_CL = np.array([0.0, _C2, _C3, _C4, _C5, 1.0, 1.0])
_AL = np.array([[0.0] * 7, [_A21] + [0.0] * 6, [_A31, _A32] + [0.0] * 5,
                [_A41, _A42, _A43] + [0.0] * 4, [_A51, _A52, _A53, _A54] + [0.0] * 3,
                [_A61, _A62, _A63, _A64, _A65, 0.0, 0.0],
                [_A71, 0.0, _A73, _A74, _A75, _A76, 0.0]])  # fmt: skip
_BL = _AL[6].copy()
_EL = np.array([_E1, 0.0, _E3, _E4, _E5, _E6, _E7])
_DL = np.array([_D1, 0.0, _D3, _D4, _D5, _D6, _D7])
BUDGET, STEP_SIZE = 8, 9  # reason codes of an integration that cannot go on


@_inline
def _sample(k, t, y, cfg, ev, T, Y, D, C, Out, dy, ctrl, diag, out, m):
    """Evaluate the closed loop at output sample k (t, y) and store it; returns the reason code
    (0 = go on; NONFINITE / ATMOSPHERE: not stored) as :func:`rk4_run`."""
    r = augmented_rhs(t, y, cfg, dy, ctrl, diag, out)
    if r != 0:
        return r, False
    r = _reason(y, dy, out, diag, ev, m)
    if r == NONFINITE:
        return r, False
    _store(k, t, y, dy, ctrl, diag, out, T, Y, D, C, Out)
    return r, True


@_jit
def _alpha_rate(y, dy):
    """(alpha, d alpha/dt) of the inertial fuselage alpha = atan2(w, u), rad and rad/s."""
    u, w = y[7], y[9]
    return math.atan2(w, u), (u * dy[9] - w * dy[7]) / (u * u + w * w)


@_jit
def quadratic_through(c0, c_mid, c_end, H):
    """(c1, c2) of the quadratic c(s) = c0 + c1 s + c2 s^2 through c0 at s = 0, c_mid at H/2
    and c_end at H (Lagrange interpolation on three equally spaced points)."""
    return (4.0 * c_mid - 3.0 * c0 - c_end) / H, 2.0 * (c_end - 2.0 * c_mid + c0) / (H * H)


@_jit
def _lag(z0, H, tau, c0, c1, c2, rate):
    """Exact solution at H (s) of the lag tau z' = c(s) - z from z(0) = z0 for the quadratic
    input c(s) = c0 + c1 s + c2 s^2: z = z_p(H) + (z0 - z_p(0)) exp(-H/tau) with the particular
    solution z_p = c - tau c' + tau^2 c'' (variation of constants); the change is then
    limited to +-rate H (the servo's rate limit)."""
    zp_h = c0 + H * (c1 + H * c2) - tau * (c1 + 2.0 * c2 * H) + 2.0 * tau * tau * c2
    zp_0 = c0 - tau * c1 + 2.0 * tau * tau * c2
    z = zp_h + (z0 - zp_0) * math.exp(-H / tau)
    return min(max(z, z0 - rate * H), z0 + rate * H)


@_jit
def _cubic_lag(H, tau, c3):
    """:func:`_lag` from z(0) = 0 for the input c3 s^3, without rate limit."""
    return c3 * (H * (H * (H - 3.0 * tau) + 6.0 * tau * tau)
                 - 6.0 * tau**3 * -math.expm1(-H / tau))


@_inline
def _phi1(z):
    """phi_1(z) = (e^z - 1) / z, 1 at z = 0."""
    return math.expm1(z) / z if z != 0.0 else 1.0


@_inline
def _lawson_stage(y0, h, L, s, NS):
    """The n_z sensor's value at stage s (node c_s) of the exponential form of a Dormand-Prince
    step for y' = L y + N(t): exp(c_s h L) y0 + c_s h phi_1(c_s h L) N_0 + h sum_j a_sj
    exp((c_s - c_j) h L) (N_j - N_0), with L = -1/tau its exactly integrated linear part and
    N_j = n_z(Y_j) / tau its input at the earlier stages. The input held at its start value N_0
    is integrated exactly (the exponential Euler / phi-function part), its change over the step
    by the integrating-factor (Lawson) form of the tableau, so that a steady input gives the
    exact lag at any step (Lawson, SIAM J. Numer. Anal. 4 (1967) 372-380; Hochbruck &
    Ostermann, Acta Numerica 19 (2010) 209-286, secs. 2.2-2.3). s = 6 is the step's end
    (a_7j = b_j)."""
    acc = 0.0
    for j in range(1, s):
        acc += _AL[s, j] * math.exp((_CL[s] - _CL[j]) * h * L) * (NS[j] - NS[0])
    z = _CL[s] * h * L
    return math.exp(z) * y0 + _CL[s] * h * _phi1(z) * NS[0] + h * acc


@_inline
def _lawson_error(h, L, NS):
    """The embedded pair's error estimate of the exponential sensor: h sum_j e_j
    exp((1 - c_j) h L) (N_j - N_0) (the held input is exact in both members of the pair)."""
    acc = 0.0
    for j in range(1, 7):
        acc += _EL[j] * math.exp((1.0 - _CL[j]) * h * L) * (NS[j] - NS[0])
    return h * acc


@_inline
def _lawson_dense(y0, h, L, th, NS):
    """The exponential sensor at theta h into the step, for the dense output: the exact
    solution of tau n_m' = n_z(t) - n_m (L = -1/tau) from y0 for the cubic n_z(t) through the
    inputs of the nodes 0, 3/10, 4/5 and 1 (stages 0, 2, 3, 6; n_z = tau N_j): n_m = z_p +
    (y0 - z_p(0)) exp(-t/tau) with the particular solution z_p = c - tau dc/dt + tau^2
    d2c/dt2 - tau^3 d3c/dt3 (variation of constants, as :func:`_lag`). Unlike the tableau's
    dense weights in exponential form, whose factors exp((theta - c_j) h L) grow without bound
    for theta < c_j and h/tau large, it stays bounded at any step."""
    tau = -1.0 / L
    # Newton's divided differences of n_z over the nodes, in time s = c h
    x1, x2, x3 = _CL[2] * h, _CL[3] * h, h
    f0, f1, f2, f3 = tau * NS[0], tau * NS[2], tau * NS[3], tau * NS[6]
    d01, d12, d23 = (f1 - f0) / x1, (f2 - f1) / (x2 - x1), (f3 - f2) / (x3 - x2)
    d012, d123 = (d12 - d01) / x2, (d23 - d12) / (x3 - x1)
    c3 = (d123 - d012) / x3
    # monomial coefficients of c(s) = f0 + d01 s + d012 s (s - x1) + c3 s (s - x1) (s - x2)
    c2 = d012 - c3 * (x1 + x2)
    c1 = d01 - d012 * x1 + c3 * x1 * x2
    t = th * h
    c_t = f0 + t * (c1 + t * (c2 + t * c3))
    c_t1 = c1 + t * (2.0 * c2 + 3.0 * t * c3)
    c_t2 = 2.0 * c2 + 6.0 * t * c3
    zp_t = c_t - tau * c_t1 + tau * tau * c_t2 - 6.0 * tau**3 * c3
    zp_0 = f0 - tau * c1 + 2.0 * tau * tau * c2 - 6.0 * tau**3 * c3
    return zp_t + (y0 - zp_0) * math.exp(-t / tau)


@_jit
def dopri5_run(y0, dt, n_out, rtol, atol, h0, max_steps, cfg, ev, T, Y, D, C, Out, X, LOG,
               stats, exact_servo=True):
    """Error-controlled Dormand-Prince 5(4) from y0 at t = 0 to t = n_out dt, samples on the
    fixed grid t_k = k dt (k = 0..n_out) from the dense output, each evaluated and stored as in
    :func:`rk4_run`.

    Step control: the embedded pair's error estimate in the RMS norm weighted by
    atol[i] + rtol max(|y_i|, |y_i,new|) (Hairer et al., sec. II.4, eq. 4.11) and the PI
    step-size controller of their DOPRI5 code (beta = 0.04; ibid. sec. IV.2, eq. 2.43c). h0:
    first step (s), 0 = a guess from the initial derivative (ibid. sec. II.4). A stage that
    leaves the atmosphere range, has no airspeed or is not finite rejects the step (a quarter is
    tried next); the run ends with that reason when the step is below 1e-10 (1 + t) s.

    Elevator servo (alpha loop on, inertial alpha, step > servo_tau): integrated exactly
    instead of by the RK stages (exponential integration, e.g. Hochbruck & Ostermann, Acta
    Numerica 19 (2010) 209-286), so that its time constant (5 ms) does not bound the step:
    over each stage its input, the PI command c(t) (:func:`freewing.control.kernels.
    servo_command`), is the quadratic through c and dc/dt at the step's start and c at the
    stage (from the stage's explicit plant state), and the lag is solved in closed form
    (:func:`_lag`). Its error estimate is the difference to the cubic through c, dc/dt at
    both ends. The rate limit clips the change to +-rate h (exact when it holds over the whole
    step or not at all). ``exact_servo=False`` integrates it by the RK stages like the other
    states (for comparison).

    n_z sensor (n_z loop on, free wing): its lag tau n_m' = n_z - n_m (5 1/tau = 250 1/s with
    the 20 ms default, and the n_z loop's gain on top) would bound the step at DOPRI5's
    stability limit (|h lambda| < 3.3, ~0.05 s: twice the steps of the other runs). Its linear
    part -n_m/tau and its input held at the step's start are integrated exactly, the input's
    change over the step by the integrating-factor (Lawson) form of the same tableau, error
    estimate and dense output (:func:`_lawson_stage`, :func:`_lawson_error`,
    :func:`_lawson_dense`); the input n_z(Y_j)/tau of each stage is the right-hand side's
    rate plus n_m/tau. With ``exact_servo=False`` it too is integrated
    by the RK stages.

    The error norm is taken over the :func:`live_states` (a loop that is off adds states with
    zero rates, which would only dilute it). A manoeuvre (cfg's schedule) is handled as in
    :func:`rk4_run`: :func:`freewing.simulation.maneuver.at_sample` at every output sample, and
    on a phase change the integration restarts from that sample (its dense-output state, the
    rest of the step discarded), so a phase's set-points and thrust law hold from the sample
    at which it began.

    Ends like :func:`rk4_run`, or with BUDGET after ``max_steps`` steps (accepted or
    rejected), or STEP_SIZE if the step falls below 1e-12 (1 + t) s. Returns (samples kept,
    reason); stats (3,) = steps accepted, steps rejected, model evaluations.
    """
    n = y0.shape[0]  # N_AUG, with the lag states N_AUG + N_LAG, then the block's
    n_live = live_states(cfg) + (_core_states(cfg, n) - N_AUG)
    u_open, cp, g, sp, sched = cfg[0], cfg[1], cfg[11], cfg[14], cfg[15]
    maneuver = sched.shape[0] > 0
    servo_exact = _servo_exact(cfg, math.inf, exact_servo) and cfg[13].shape[0] == 0
    tau, rate = cp[S_TAU], cp[E_RATE]
    lawson = exact_servo and cp[N_ON] != 0.0 and cfg[13].shape[0] == 0
    L = -1.0 / cp[N_TAU] if lawson else 0.0
    NS = np.zeros(7)  # the sensor's stage inputs n_z(Y_j) / tau (g/s)
    K = np.empty((7, n))
    y = y0.copy()
    yn = np.empty(n)
    tmp = np.empty(n)
    ys = np.empty(n)
    r5 = np.empty((5, n))
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    out = np.empty(N_OUT)
    scratch = np.empty(N_CTRL)
    sd = np.zeros(N_DIAG)
    so = np.empty(N_OUT)
    dy = np.empty(n)
    m = np.empty(N_MARGINS)
    stats[0] = stats[1] = stats[2] = 0
    t_end = n_out * dt
    r, ok = _sample(0, 0.0, y, cfg, ev, T, Y, D, C, Out, dy, ctrl, diag, out, m)
    stats[2] += 1
    if not ok:
        return 0, r
    if maneuver:
        verdict = mv.at_sample(0, 0.0, y, out, diag, g, sp, sched, LOG, X)
        if verdict == mv.ENDED:
            return 1, MANEUVER
        if verdict == mv.SWITCHED:
            augmented_rhs(0.0, y, cfg, dy, scratch, sd, so)
            stats[2] += 1
    if r != 0 or n_out == 0:
        return 1, r
    for i in range(n):
        K[0, i] = dy[i]
    h = h0
    if h <= 0.0:  # a hundredth of |y| / |y'| in the error norm (Hairer et al., sec. II.4)
        d0 = d1 = 0.0
        for i in range(n):
            sc = atol[i] + rtol * abs(y[i])
            d0 += (y[i] / sc) ** 2
            d1 += (K[0, i] / sc) ** 2
        d0, d1 = math.sqrt(d0 / n_live), math.sqrt(d1 / n_live)
        h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h = min(h, t_end)
    t = 0.0
    k_next = 1  # next output sample
    tk = 0.0
    err_old = 1e-4
    rejected = False
    steps = 0
    beta, safety = 0.04, 0.9
    expo = 0.2 - 0.75 * beta
    c_a = c_a1 = q2 = 0.0
    while True:
        if steps >= max_steps:
            return k_next, BUDGET
        if h < 1e-12 * (1.0 + t):
            return k_next, STEP_SIZE
        steps += 1
        last = t + h >= t_end * (1.0 - 1e-14)
        if last:
            h = t_end - t
        exact = servo_exact and h > tau
        if exact:  # the servo command and its rate at the step's start
            al, al_dot = _alpha_rate(y, K[0])
            c_a = servo_command(y[14:], al, u_open, cp)
            c_a1 = servo_command_rate(y[14:], K[0, 14:], al, al_dot, u_open, cp)
        if lawson:
            NS[0] = K[0, SENSOR] - L * y[SENSOR]
        bad = 0
        for s in range(1, 7):
            for i in range(n):
                if s == 1:
                    acc = _A21 * K[0, i]
                elif s == 2:
                    acc = _A31 * K[0, i] + _A32 * K[1, i]
                elif s == 3:
                    acc = _A41 * K[0, i] + _A42 * K[1, i] + _A43 * K[2, i]
                elif s == 4:
                    acc = (_A51 * K[0, i] + _A52 * K[1, i] + _A53 * K[2, i]
                           + _A54 * K[3, i])  # fmt: skip
                elif s == 5:
                    acc = (_A61 * K[0, i] + _A62 * K[1, i] + _A63 * K[2, i] + _A64 * K[3, i]
                           + _A65 * K[4, i])  # fmt: skip
                else:
                    acc = (_A71 * K[0, i] + _A73 * K[2, i] + _A74 * K[3, i] + _A75 * K[4, i]
                           + _A76 * K[5, i])  # fmt: skip
                tmp[i] = y[i] + h * acc
            c = (_C2, _C3, _C4, _C5, 1.0, 1.0)[s - 1]
            if exact:
                H = c * h
                c_s = servo_command(tmp[14:], math.atan2(tmp[9], tmp[7]), u_open, cp)
                q2 = (c_s - c_a - c_a1 * H) / (H * H)
                tmp[SERVO] = _lag(y[SERVO], H, tau, c_a, c_a1, q2, rate)
            if lawson:
                tmp[SENSOR] = _lawson_stage(y[SENSOR], h, L, s, NS)
            bad = augmented_rhs(t + c * h, tmp, cfg, K[s], scratch, sd, so)
            stats[2] += 1
            if lawson:
                NS[s] = K[s, SENSOR] - L * tmp[SENSOR]
            if bad != 0 or not _finite(K[s]):
                bad = NONFINITE if bad == 0 else bad
                break
        if bad != 0:  # a stage outside the model: try a shorter step, down to 1e-10 (1 + t) s
            h *= 0.25
            rejected = True
            stats[1] += 1
            if h < 1e-10 * (1.0 + t):
                return k_next, bad
            continue
        for i in range(n):
            yn[i] = tmp[i]
        err = 0.0
        for i in range(n):
            e = h * (_E1 * K[0, i] + _E3 * K[2, i] + _E4 * K[3, i] + _E5 * K[4, i]
                     + _E6 * K[5, i] + _E7 * K[6, i])  # fmt: skip
            if exact and i == SERVO:  # quadratic against cubic input
                al, al_dot = _alpha_rate(yn, K[6])
                c_b = servo_command(yn[14:], al, u_open, cp)
                c_b1 = servo_command_rate(yn[14:], K[6, 14:], al, al_dot, u_open, cp)
                d3 = (c_a1 + c_b1 - 2.0 * (c_b - c_a) / h) / (h * h)  # cubic coefficient
                # the cubic's z differs from the quadratic's by the lag of d3 (s^3 - h s^2)
                e = (_lag(0.0, h, tau, 0.0, 0.0, -d3 * h, 1e300)
                     + _cubic_lag(h, tau, d3))  # fmt: skip
            elif lawson and i == SENSOR:
                e = _lawson_error(h, L, NS)
            sc = atol[i] + rtol * max(abs(y[i]), abs(yn[i]))
            err += (e / sc) ** 2
        err = math.sqrt(err / n_live)
        if not math.isfinite(err):
            h *= 0.25
            rejected = True
            stats[1] += 1
            continue
        fac11 = err**expo
        fac = max(0.2, min(10.0, fac11 / err_old**beta / safety))  # h_new = h / fac
        if err > 1.0:  # rejected
            h /= min(5.0, fac11 / safety)
            rejected = True
            stats[1] += 1
            continue
        # accepted: samples in (t, t + h] from the dense output
        t_new = t + h
        switched = False
        if k_next * dt <= t_new * (1.0 + 1e-13) or last:
            for i in range(n):
                ydiff = yn[i] - y[i]
                bspl = h * K[0, i] - ydiff
                r5[0, i] = y[i]
                r5[1, i] = ydiff
                r5[2, i] = bspl
                r5[3, i] = ydiff - h * K[6, i] - bspl
                r5[4, i] = h * (_D1 * K[0, i] + _D3 * K[2, i] + _D4 * K[3, i]
                                + _D5 * K[4, i] + _D6 * K[5, i] + _D7 * K[6, i])  # fmt: skip
            while k_next <= n_out and (k_next * dt <= t_new * (1.0 + 1e-13) or
                                       (last and k_next == n_out)):
                tk = k_next * dt
                if k_next == n_out and last:
                    for i in range(n):
                        ys[i] = yn[i]
                else:
                    th = (tk - t) / h
                    th1 = 1.0 - th
                    for i in range(n):
                        ys[i] = r5[0, i] + th * (r5[1, i] + th1 * (r5[2, i] + th * (
                            r5[3, i] + th1 * r5[4, i])))  # fmt: skip
                    if exact:  # the servo's own solution over the step
                        H = tk - t
                        if H > 0.0:
                            ys[SERVO] = _lag(y[SERVO], H, tau, c_a, c_a1, q2, rate)
                    if lawson:
                        ys[SENSOR] = _lawson_dense(y[SENSOR], h, L, th, NS)
                r, ok = _sample(k_next, tk, ys, cfg, ev, T, Y, D, C, Out, dy, ctrl, diag,
                                out, m)  # fmt: skip
                stats[2] += 1
                if not ok:
                    return k_next, r
                verdict = mv.GO_ON
                if maneuver:
                    verdict = mv.at_sample(k_next, tk, ys, out, diag, g, sp, sched, LOG, X)
                k_next += 1
                if verdict == mv.ENDED:
                    return k_next, MANEUVER
                if r != 0:
                    return k_next, r
                if verdict == mv.SWITCHED:
                    switched = True
                    break
        stats[0] += 1
        if switched:  # restart from the sample with the new phase's set-points
            for i in range(n):
                y[i] = ys[i]
            t = tk
            augmented_rhs(t, y, cfg, K[0], scratch, sd, so)
            stats[2] += 1
            err_old = 1e-4
            rejected = False
            continue
        if last:
            return k_next, 0
        for i in range(n):
            y[i] = yn[i]
            K[0, i] = K[6, i]
        t = t_new
        err_old = max(err, 1e-4)
        h_new = h / fac
        if rejected:
            h_new = min(h_new, h)
        rejected = False
        h = h_new
