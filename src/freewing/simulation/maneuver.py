"""The compiled phase machine of a parabolic manoeuvre: the set-point schedule the closed loop
of :mod:`freewing.simulation.loop` follows when a run carries one (the mission,
:mod:`freewing.scenarios.mission`, is the friendly front).

A schedule switches the n_z set-point, the feed-forward moment and the thrust law when the
flight-path angle or a limit is reached, and ramps the set-point continuously. It lives in two
vectors of a run's closed-loop configuration: the parameters ``sp`` (:data:`SCHEDULE`, fixed for
the run) and the state ``sched`` (:data:`SCHEDULE_STATE`, written by :func:`at_sample`). The
integrators (:func:`freewing.simulation.loop.rk4_run`, ``dopri5_run``) call :func:`at_sample`
at every output sample; when the phase changes they restart the step from that sample, so the
set-point, thrust and thrust law of a phase hold exactly from the sample at which it began.

Set-point ramps (jerk-limited transitions): n_ref(t) = n_a + (n_b - n_a) (1 - cos(pi s)) / 2,
s = (t - t_0)/tau clipped to [0, 1], tau = pi |n_b - n_a| / (2 J): the load factor changes with
continuous rate, its largest rate (the jerk, g/s) being J.

Hard limits end the manoeuvre (:data:`END_REASONS`), soft ones end a phase early
(:data:`PHASE_REASONS`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE, isa_core

_jit = njit(cache=True)

PHASES: tuple[str, ...] = ("level", "pull-up", "injection", "arc", "pull-out", "recovery")
#: Why a phase ended (codes stored in the phase log).
PHASE_REASONS: tuple[str, ...] = (
    "duration", "gamma_entry reached", "ramp complete", "airspeed limit near",
    "dynamic-pressure limit near", "Mach limit near", "altitude floor near",
    "gamma_exit reached", "level flight reached", "mission ended",
)  # fmt: skip
#: Why the manoeuvre ended: completed, or the hard limit that was crossed.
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
    "area_over_mass", "mass", "alpha_min", "alpha_max", "wing_alpha_min", "wing_alpha_max",
    "theta_w_min", "theta_w_max", "predict_every",
)  # fmt: skip
S = {k: i for i, k in enumerate(SCHEDULE)}
#: Layout of the schedule state ``sched``: the set-point ramp (t_0 s, tau s, n_a g, n_b g), the
#: thrust (N) and thrust law (0 = the thrust, 1 = thrust cancels drag), the phase, the end
#: code (:data:`END_REASONS`) and the number of samples seen.
SCHEDULE_STATE: tuple[str, ...] = ("ramp_t0", "ramp_tau", "ramp_from", "ramp_to", "thrust",
                                   "thrust_law", "phase", "end", "samples")  # fmt: skip
N_SCHEDULE_STATE = len(SCHEDULE_STATE)
#: Stored per sample (the ``X`` rows): n_ref (g), phase, dynamic pressure (Pa), Mach number.
EXTRA_NAMES: tuple[str, ...] = ("n_ref", "phase", "dynamic_pressure", "mach")
N_EXTRA = len(EXTRA_NAMES)
N_PHASES = len(PHASES)
#: Interval (s) at which the arc predicts the pull-out against the limits.
PREDICT_INTERVAL = 0.05
#: at_sample's verdicts: go on, the phase changed (restart the step here), the run ends.
GO_ON, SWITCHED, ENDED = 0, 1, 2

_NPULL, _NTGT, _JERK, _GENT, _GEXIT = (S[k] for k in ("n_pull", "n_target", "jerk",
                                                      "gamma_entry", "gamma_exit"))
_TFULL, _TLEV, _TPO = S["thrust_pull_up"], S["thrust_level"], S["thrust_pull_out"]
_TLEVEL0, _TREC, _FLOOR = S["level_time"], S["recovery_time"], S["floor"]
_VMAX, _QMAX, _MMAX, _MARGIN = (S[k] for k in ("max_airspeed", "max_dynamic_pressure",
                                               "max_mach", "margin"))
_TMAX, _NMAX, _EVERY = S["max_time"], S["max_load_factor"], S["predict_every"]
_CD0, _K, _SM, _MASS = S["drag_cd0"], S["drag_k"], S["area_over_mass"], S["mass"]
_AMIN, _WMIN, _TWMIN = S["alpha_min"], S["wing_alpha_min"], S["theta_w_min"]


def initial_state(sp: np.ndarray, phase: int) -> np.ndarray:
    """``sched`` at t = 0 for a run starting in ``phase`` (level at 1 g and trim thrust, or the
    arc at the target level with thrust cancelling drag)."""
    sched = np.zeros(N_SCHEDULE_STATE)
    n0 = 1.0 if phase < PHASES.index("arc") else sp[_NTGT]
    sched[2] = sched[3] = n0
    sched[4] = sp[_TLEV]
    sched[5] = 1.0 if phase in (2, 3) else 0.0
    sched[6] = phase
    return sched


@_jit
def ramp_time(n_a, n_b, jerk):
    """Duration tau (s) of the cosine ramp from n_a to n_b (g) with peak rate ``jerk`` (g/s)."""
    return math.pi * abs(n_b - n_a) / (2.0 * jerk)


@_jit
def ramp_value(ramp, t):
    """n_ref (g) at t of the ramp ramp[0:4] = (t_0, tau, n_a, n_b)."""
    if ramp[1] <= 0.0:
        return ramp[3]
    s = (t - ramp[0]) / ramp[1]
    s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
    return ramp[2] + (ramp[3] - ramp[2]) * 0.5 * (1.0 - math.cos(math.pi * s))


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
def _hard_limit(t, y, out, diag, mach, sp):
    """0, or the end code (:data:`END_REASONS`) of the hard limit crossed at this sample."""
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
    if out[0] < sp[_AMIN] or out[0] > sp[_AMIN + 1]:
        return 8
    if min(diag[2], diag[3]) < sp[_WMIN] or max(diag[2], diag[3]) > sp[_WMIN + 1]:
        return 9
    if y[6] < sp[_TWMIN] or y[6] > sp[_TWMIN + 1]:
        return 10
    if t > sp[_TMAX]:
        return 11
    return 0


@_jit
def _start_ramp(sched, t, n_from, n_to, jerk):
    sched[0], sched[1], sched[2], sched[3] = t, ramp_time(n_from, n_to, jerk), n_from, n_to


@_jit
def at_sample(k, t, y, out, diag, g, sp, sched, LOG, X):
    """The phase logic at output sample k (time t s, augmented state y, outputs ``out`` and
    diagnostics ``diag`` of :func:`freewing.simulation.loop.augmented_rhs` at it): stores
    X[k] (:data:`EXTRA_NAMES`), checks the hard limits, ends or switches the phase (LOG
    (phases, 3): start s, end s, reason code of :data:`PHASE_REASONS`; sched updated). Returns
    GO_ON, SWITCHED or ENDED (then sched[7] holds the end code: 0 = completed)."""
    alt = -y[2]
    mach = out[1] / isa_core(min(max(alt, ISA_CORE_MIN_ALTITUDE), ISA_CORE_MAX_ALTITUDE))[3]
    n_now = ramp_value(sched, t)
    ph = int(sched[6])
    X[k, 0] = n_now
    X[k, 1] = ph
    X[k, 2] = diag[4]
    X[k, 3] = mach
    sched[8] = k + 1
    if k == 0:
        LOG[ph, 0] = t
    hard = _hard_limit(t, y, out, diag, mach, sp)
    if hard != 0:
        sched[7] = hard
        LOG[ph, 1] = t
        LOG[ph, 2] = 9
        return ENDED
    new, why = -1, 0
    margin = 1.0 - sp[_MARGIN]
    if ph == 0:
        if t >= sp[_TLEVEL0] - 1e-9:
            new, why = 1, 0
    elif ph == 1:
        if out[12] >= sp[_GENT]:
            new, why = 2, 1
        elif out[1] >= sp[_VMAX] * margin:
            new, why = 2, 3
        elif diag[4] >= sp[_QMAX] * margin:
            new, why = 2, 4
        elif mach >= sp[_MMAX] * margin:
            new, why = 2, 5
    elif ph == 2:
        if t >= sched[0] + sched[1] - 1e-9:
            new, why = 3, 2
    elif ph == 3 and (k % int(sp[_EVERY]) == 0 or out[12] <= -sp[_GEXIT]):
        dh, vpk = pull_out_prediction(out[1], out[12], alt, g, sp)
        low = max(alt - dh * (1.0 + sp[_MARGIN]), ISA_CORE_MIN_ALTITUDE)
        rho_low, _, _, a_low = isa_core(min(low, ISA_CORE_MAX_ALTITUDE))
        if out[12] <= -sp[_GEXIT]:
            new, why = 4, 7
        elif low <= sp[_FLOOR]:
            new, why = 4, 6
        elif vpk >= sp[_VMAX] * margin:
            new, why = 4, 3
        elif 0.5 * rho_low * vpk * vpk >= sp[_QMAX] * margin:
            new, why = 4, 4
        elif vpk / a_low >= sp[_MMAX] * margin:
            new, why = 4, 5
    elif ph == 4:
        lead = (sp[_NPULL] - 1.0) * g * ramp_time(sp[_NPULL], 1.0, sp[_JERK]) / (2.0 * out[1])
        if out[12] >= -lead:
            new, why = 5, 8
    elif ph == 5:
        if t >= sched[0] + sched[1] + sp[_TREC] - 1e-9:
            new, why = N_PHASES, 0
    if new < 0:
        return GO_ON
    LOG[ph, 1] = t
    LOG[ph, 2] = why
    if new == N_PHASES:
        sched[7] = 0
        return ENDED
    sched[6] = new
    LOG[new, 0] = t
    if new == 1:
        _start_ramp(sched, t, n_now, sp[_NPULL], sp[_JERK])
        sched[4], sched[5] = sp[_TFULL], 0.0
    elif new == 2:
        _start_ramp(sched, t, n_now, sp[_NTGT], sp[_JERK])
        sched[5] = 1.0
    elif new == 4:
        _start_ramp(sched, t, n_now, sp[_NPULL], sp[_JERK])
        sched[4], sched[5] = sp[_TPO], 0.0
    elif new == 5:
        _start_ramp(sched, t, n_now, 1.0, sp[_JERK])
        sched[4], sched[5] = sp[_TLEV], 0.0
    return SWITCHED
