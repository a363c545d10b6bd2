"""Compiled step of :class:`freewing.simulation.stepper.Stepper`: classical RK4 over one
interval with the controls held (zero-order hold, as an autopilot's servo output between two
frames), then the sensors at the end state. No Python per stage or substep.

The sample vector ``out`` (:data:`N_SAMPLE`,) is laid out by the slices below; every value SI
(m, m/s, m/s^2, rad, rad/s; n_* in g).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..core.aero import N_CTRL, N_DIAG
from ..core.rhs import N_OUT, free_wing_outputs, free_wing_rhs, specific_force
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE
from ..environment.turbulence import dryden_step_core
from .loop import AIRSPEED, ATMOSPHERE, MIN_AIRSPEED, NONFINITE, gust_at

_jit = njit(cache=True)

# --- layout of the sample vector: the first index of each group ---------------------------
TIME = 0
STATE = 1  # 14: freewing.STATE_NAMES
RATES = 15  # 14: d/dt of the state: NED velocity [15:18], Euler angle rates [18:21], ...
ACCEL = 29  # 3: IMU specific force at its mounting point, fuselage axes, m/s^2
QUATERNION = 32  # 4: body-to-NED attitude (w, x, y, z)
AIR_BODY = 36  # 3: air-relative velocity of the air-data point, fuselage axes, m/s
AIRSPEED_I, ALPHA_I, BETA_I = 39, 40, 41  # at the air-data point (m/s, rad, rad)
WIND = 42  # 3: wind at the wing (NED, m/s): held wind plus gust
OUTPUTS = 45  # N_OUT: freewing.core.rhs.OUTPUTS (payload n_*, fuselage alpha, ...)
CONTROLS = 45 + N_OUT  # 5: applied elevator, thrust, hinge moment, aileron, rudder (saturated)
SATURATED = 50 + N_OUT  # 1.0 if a command was clipped to its limit this step, else 0.0
N_SAMPLE = SATURATED + 1

#: Return code of :func:`step_kernel` for a command that is not finite (the others are
#: reason codes of :data:`freewing.simulation.events.REASONS`).
BAD_COMMAND = -1
#: The 5 commands (freewing.simulation.CONTROL_NAMES order) -> their places in the kernel's ctrl.
_CTRL_SLOT = (0, 1, 2, 9, 10)


@_jit
def _controls_into(cmd, lo, hi, wind, ctrl):
    """ctrl (N_CTRL,) from the commands cmd (5,) clipped to [lo, hi] and the held wind (6,:
    wing, tail; NED m/s); returns 1 if a command was clipped, :data:`BAD_COMMAND` if one is
    not finite, else 0."""
    clipped = 0
    for i in range(5):
        c = cmd[i]
        if not math.isfinite(c):
            return BAD_COMMAND
        if c < lo[i]:
            c = lo[i]
            clipped = 1
        elif c > hi[i]:
            c = hi[i]
            clipped = 1
        ctrl[_CTRL_SLOT[i]] = c
    for i in range(6):
        ctrl[3 + i] = wind[i]
    return clipped


@_jit
def _winds(ctrl, base, gust, gdt, t, delay):
    """The wing's and tail's wind at t: held base winds plus the gust record (the tail's
    delayed by ``delay``, frozen field)."""
    for i in range(6):
        ctrl[3 + i] = base[i]
    gust_at(gust, gdt, t, ctrl, 3)
    gust_at(gust, gdt, t - delay, ctrl, 6)


@_jit
def _bad_state(x, ctrl, aero_on):
    """0, or the reason code why the model cannot be evaluated at x (the checks of
    :func:`freewing.simulation.loop.augmented_rhs`)."""
    alt = -x[2]
    if not math.isfinite(alt):
        return NONFINITE
    if not (ISA_CORE_MIN_ALTITUDE <= alt <= ISA_CORE_MAX_ALTITUDE):
        return ATMOSPHERE
    if aero_on:
        cf, sf = math.cos(x[3]), math.sin(x[3])
        ct, st = math.cos(x[4]), math.sin(x[4])
        cp, sp = math.cos(x[5]), math.sin(x[5])
        # fuselage air velocity: V minus the wing's wind in body axes (3-2-1 rotation)
        wn, we, wd = ctrl[3], ctrl[4], ctrl[5]
        ua = x[7] - (ct * cp * wn + ct * sp * we - st * wd)
        va = x[8] - ((sf * st * cp - cf * sp) * wn + (sf * st * sp + cf * cp) * we
                     + sf * ct * wd)  # fmt: skip
        wa = x[9] - ((cf * st * cp + sf * sp) * wn + (cf * st * sp - sf * cp) * we
                     + cf * ct * wd)  # fmt: skip
        if math.sqrt(ua * ua + va * va + wa * wa) < MIN_AIRSPEED:
            return AIRSPEED
    return 0


#: Layout of the parameter vector ``par`` of :func:`step_kernel` (first index of each group).
P_DAMPING, P_AERO, P_LOCKED, P_LAW, P_G = 0, 1, 2, 3, 4  # the model's (aero_on, locked: 0/1)
P_PAYLOAD = 5  # 3: payload point of the n_* outputs (m, fuselage axes)
P_LO, P_HI = 8, 13  # 5 each: command limits (CONTROL_NAMES order)
P_BASE = 18  # 6: held wind at wing and tail (NED m/s)
P_MOUNTS = 24  # 6: IMU position, then air-data position (m, fuselage axes)
P_GDT, P_TREC, P_DELAY, P_LEAD = 30, 31, 32, 33  # gust spacing, time of its first sample,
#: tail delay, air-data lead (s)
N_PAR = 34
#: Shapes of the model arrays (``model.arrays.rhs_args()``) packed one after the other in the
#: flat ``plant`` vector of :func:`step_kernel`; the last, ap, takes the rest.
PLANT_SHAPES = ((5, 7, 7), (5, 7, 3), (5, 3, 7), (5, 3, 7), (5, 3, 3), (5, 3, 3))


def pack_plant(arrays) -> np.ndarray:
    """``model.arrays.rhs_args()`` as one flat vector (one argument instead of seven: a
    compiled call from Python costs per argument); ValueError if a shape differs from
    :data:`PLANT_SHAPES`."""
    *mats, ap = arrays
    shapes = tuple(m.shape for m in mats)
    if shapes != PLANT_SHAPES:
        raise ValueError(f"model arrays of shapes {shapes}, the stepper packs {PLANT_SHAPES}")
    return np.concatenate([np.ravel(a) for a in (*mats, ap)]).astype(np.float64)


@_jit
def _unpack_plant(flat):
    """The seven model arrays of :func:`pack_plant`'s vector (views)."""
    o1 = 245
    o2 = o1 + 105
    o3 = o2 + 105
    o4 = o3 + 105
    o5 = o4 + 45
    o6 = o5 + 45
    return (flat[0:o1].reshape((5, 7, 7)), flat[o1:o2].reshape((5, 7, 3)),
            flat[o2:o3].reshape((5, 3, 7)), flat[o3:o4].reshape((5, 3, 7)),
            flat[o4:o5].reshape((5, 3, 3)), flat[o5:o6].reshape((5, 3, 3)), flat[o6:])


@_jit
def step_kernel(x, cmd, t, dt, n_sub, plant, par, gust, out):
    """Advance x (14,) in place from time t over dt (s) in n_sub RK4 substeps with the commands
    cmd (5,) held, and fill ``out`` (:data:`N_SAMPLE`,) at the end (n_sub = 0, dt = 0: only
    the sample at x).

    plant: :func:`pack_plant` of ``model.arrays.rhs_args()``; par (:data:`N_PAR`,): the
    model's damping, aero_on, locked, thrust law, g and payload point
    (:func:`freewing.core.rhs.free_wing_outputs`), the command limits, the held wind at wing
    and tail (NED m/s), the IMU and air-data mounting points (m, fuselage axes from the
    fuselage cg), the gust record's spacing and the time of its first sample (s), the tail's
    lag behind the wing and the air-data point's lead ahead of it (s; frozen field); gust
    (k, 3): the NED gust record (m/s).

    Returns 0, :data:`BAD_COMMAND`, or the reason code (:data:`freewing.simulation.events.
    REASONS`) of the first stage the model cannot be evaluated at: x and out are then left as
    they were.
    """
    MC, GC, JRC, JLC, RRC, RLC, ap = _unpack_plant(plant)
    damping, g = par[P_DAMPING], par[P_G]
    aero_on, locked, law = par[P_AERO] != 0.0, par[P_LOCKED] != 0.0, int(par[P_LAW])
    payload, lo, hi = par[P_PAYLOAD:P_PAYLOAD + 3], par[P_LO:P_LO + 5], par[P_HI:P_HI + 5]
    base, mounts = par[P_BASE:P_BASE + 6], par[P_MOUNTS:P_MOUNTS + 6]
    gdt, t_rec, delay, lead = par[P_GDT], par[P_TREC], par[P_DELAY], par[P_LEAD]
    ctrl = np.empty(N_CTRL)
    diag = np.zeros(N_DIAG)
    o = np.empty(N_OUT)
    K = np.empty((4, 14))
    y = x.copy()
    tmp = np.empty(14)
    clipped = _controls_into(cmd, lo, hi, base, ctrl)
    if clipped == BAD_COMMAND:
        return BAD_COMMAND
    h = dt / n_sub if n_sub > 0 else 0.0
    for k in range(n_sub):
        t0 = t + k * h
        for j in range(4):
            c = 0.0 if j == 0 else (h if j == 3 else 0.5 * h)
            for i in range(14):
                tmp[i] = y[i] if j == 0 else y[i] + c * K[j - 1, i]
            _winds(ctrl, base, gust, gdt, t0 + c - t_rec, delay)
            r = _bad_state(tmp, ctrl, aero_on)
            if r != 0:
                return r
            free_wing_rhs(tmp, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                          law, K[j], diag)  # fmt: skip
        for i in range(14):
            y[i] += h / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
            if not math.isfinite(y[i]):
                return NONFINITE
    t1 = t + dt
    _winds(ctrl, base, gust, gdt, t1 - t_rec, delay)
    r = _bad_state(y, ctrl, aero_on)
    if r != 0:
        return r
    xdot = out[RATES:RATES + 14]
    free_wing_outputs(y, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked, law,
                      payload, g, xdot, diag, o)  # fmt: skip
    out[TIME] = t1
    for i in range(14):
        x[i] = y[i]
        out[STATE + i] = y[i]
    specific_force(y, xdot, mounts[0:3], g, out[ACCEL:ACCEL + 3])
    _quaternion(y[3], y[4], y[5], out[QUATERNION:QUATERNION + 4])
    wind = np.zeros(3)
    for i in range(3):
        wind[i] = base[i]
    gust_at(gust, gdt, t1 + lead - t_rec, wind, 0)  # the air the probe is in (frozen field)
    _air_data(y, mounts[3:6], wind, out)
    for i in range(3):
        out[WIND + i] = ctrl[3 + i]
    for i in range(N_OUT):
        out[OUTPUTS + i] = o[i]
    for i in range(5):
        out[CONTROLS + i] = ctrl[_CTRL_SLOT[i]]
    out[SATURATED] = float(clipped)
    return 0


@_jit
def _quaternion(phi, theta, psi, q):
    """q (4,) = (w, x, y, z) of the 3-2-1 Euler angles (body to NED; Stevens, Lewis & Johnson,
    Aircraft Control and Simulation, 3rd ed., eq. 1.8-18)."""
    c1, s1 = math.cos(0.5 * phi), math.sin(0.5 * phi)
    c2, s2 = math.cos(0.5 * theta), math.sin(0.5 * theta)
    c3, s3 = math.cos(0.5 * psi), math.sin(0.5 * psi)
    q[0] = c1 * c2 * c3 + s1 * s2 * s3
    q[1] = s1 * c2 * c3 - c1 * s2 * s3
    q[2] = c1 * s2 * c3 + s1 * c2 * s3
    q[3] = c1 * c2 * s3 - s1 * s2 * c3


@_jit
def _air_data(x, r, wind, out):
    """Air data at point r (m, fuselage axes) of the fuselage in the NED wind ``wind`` (m/s):
    V_a = V + omega x r - C_bn wind (transport theorem; C_bn the NED-to-body rotation of the
    3-2-1 angles, Etkin & Reid, Dynamics of Flight, sec. 4.4), airspeed |V_a|, alpha =
    atan2(w_a, u_a), beta = asin(v_a / |V_a|) (ibid., sec. 4.3)."""
    cf, sf = math.cos(x[3]), math.sin(x[3])
    ct, st = math.cos(x[4]), math.sin(x[4])
    cp, sp = math.cos(x[5]), math.sin(x[5])
    wn, we, wd = wind[0], wind[1], wind[2]
    p, q, rr = x[10], x[11], x[12]
    ua = x[7] + q * r[2] - rr * r[1] - (ct * cp * wn + ct * sp * we - st * wd)
    va = x[8] + rr * r[0] - p * r[2] - ((sf * st * cp - cf * sp) * wn
                                         + (sf * st * sp + cf * cp) * we + sf * ct * wd)
    wa = x[9] + p * r[1] - q * r[0] - ((cf * st * cp + sf * sp) * wn
                                        + (cf * st * sp - sf * cp) * we + cf * ct * wd)
    V = math.sqrt(ua * ua + va * va + wa * wa)
    out[AIR_BODY] = ua
    out[AIR_BODY + 1] = va
    out[AIR_BODY + 2] = wa
    out[AIRSPEED_I] = V
    out[ALPHA_I] = math.atan2(wa, ua)
    out[BETA_I] = math.asin(va / V) if V > 0.0 else 0.0


@_jit
def extend_gust(state, Ad, Lq, C, noise, c, s, rec):
    """Append the Dryden filter's next len(rec) samples to ``rec`` (k, 3; NED m/s) from its state
    (nx,; advanced in place) with the standard-normal draws noise (k, nx): the exact step of
    :func:`freewing.environment.turbulence.dryden_step_core`, each (u, v, w) turned to NED by
    the heading's c = cos psi, s = sin psi (:func:`~freewing.environment.turbulence.
    dryden_ned_core`)."""
    nx = state.shape[0]
    nxt = np.empty(nx)
    uvw = np.empty(3)
    for k in range(rec.shape[0]):
        dryden_step_core(state, Ad, Lq, C, noise[k], nxt, uvw)
        state[:] = nxt
        rec[k, 0] = c * uvw[0] - s * uvw[1]
        rec[k, 1] = s * uvw[0] + c * uvw[1]
        rec[k, 2] = uvw[2]
