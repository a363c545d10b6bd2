"""The state-space controller block of the compiled closed loop: a
:class:`~freewing.control.statespace.StateSpaceController` packed into one float vector, with its
sensors and actuators, and the Numba kernels that the loop (:mod:`freewing.simulation.loop`)
calls at every evaluation.

Signal path (all in the one ODE of the loop, no sample-and-hold):

- **sensors**: the raw measurements (:func:`raw_measurements`: n_x, n_y, n_z at the
  accelerometer, ``sensors.accelerometer.position``, by the transport theorem from the rigid
  fuselage's state and derivative; p, q, r; phi, theta; alpha, beta and airspeed of the air
  relative to the air-data probe at ``sensors.air_data.position`` (body velocity + omega x r
  minus the wind at the probe, which meets the gust field ``lead`` = (x_probe - x_ac)/V
  seconds before the wing's aerodynamic centre x_ac does: frozen field, Taylor; the same
  reading as the generalized plant of :mod:`freewing.synthesis.plant`); theta_w, s (hinge
  encoder); the probe's
  vertical gust ``w_gust_probe``), each through a first-order lag of its sensor's bandwidth
  (:func:`sensor_bandwidths`; 0 = ideal);
- **controller** at the airspeed V and set-point n_ref of the instant: matrices and trims
  interpolated bilinearly on the design grid (held beyond it; :meth:`~freewing.control.
  statespace.StateSpaceController.point_at` is the Python twin), the n_z trim and the
  hinge-moment trim moved with the set-point beyond the grid's n_set range (n_ref - n_set and
  (n_ref - n_set) M0, M0 the mission's feed-forward moment per g, or without a manoeuvre the
  first design point's hinge-moment trim over its n_set: the steady wing lift is about
  proportional to the moment, paper sec. IV.B);
- **anti-windup** (conditioning on the saturated command, the observer form of Astrom &
  Rundqwist, "Integrator windup and how to avoid it", ACC 1989, and Astrom & Wittenmark,
  *Computer-Controlled Systems*, 3rd ed., sec. 9.4): x' = A x + B e + K_aw (sat(u) - u), with
  K_aw of :func:`anti_windup_gain` (A - K_aw C stable) or none (``meta["anti_windup"] =
  "none"``, the unprotected controller);
- **actuators** (:func:`actuator_parameters`): the elevator, aileron and rudder servos and the
  hinge torque motor are second order, omega^2 / (s^2 + 2 zeta omega s + omega^2), with position
  and rate limits in the form used by the GARTEUR HIRM and ADMIRE benchmark models: the rate
  demand clip(omega / (2 zeta) (sat(u) - a), +-R) is followed with the time constant
  1 / (2 zeta omega), a' = b, b' = 2 zeta omega (clip(...) - b), which is exactly the
  second-order servo while no limit is met; the engine is a first-order lag of
  ``actuators.engine.time_constant_s`` within the thrust limits. Each command also integrates
  its saturation time (position or rate limit met).

Block states (after the loop's others, from ``offset``): per command (position, rate,
saturation time s), then one per measurement (sensor output), then the controller's n states.
"""

from __future__ import annotations

import math

import control
import numpy as np
from numba import njit

from ..core.eom import stack_empty
from ..core.rhs import G0, specific_force
from .controllers import AlphaController, NzController
from .lateral import SideForceController, WingsLevelController
from .statespace import MEASUREMENTS, StateSpaceController, fingerprint

_jit = njit(cache=True)

#: Header of the packed block (floats; counts and offsets as floats).
HEADER: tuple[str, ...] = (
    "order", "n_meas", "n_cmd", "n_speeds", "n_sets", "anti_windup", "probe_lead", "acc_x",
    "acc_y", "acc_z", "probe_x", "probe_y", "probe_z", "n_set0", "offset", "n_nodes",
    "moment_per_g",
)  # fmt: skip
H = {k: i for i, k in enumerate(HEADER)}
N_HEADER = len(HEADER)
#: Parameters per command: kind (0 servo, 1 engine lag), bandwidth rad/s (engine: 1/tau),
#: damping, rate limit (unit/s), lower, upper limit.
N_ACT = 6
SERVO_KIND, ENGINE_KIND = 0.0, 1.0
#: The loop's control slots (:data:`freewing.core.aero` ctrl indices) of each command.
COMMAND_SLOT = {"elevator": 0, "thrust": 1, "hinge_moment": 2, "aileron": 9, "rudder": 10}
STATES_PER_COMMAND = 3
_NX, _NY, _NZ, _ALPHA, _BETA, _V, _WG = (MEASUREMENTS.index(k) for k in (
    "n_x", "n_y", "n_z", "alpha", "beta", "airspeed", "w_gust_probe"))  # fmt: skip


#: The channel each paper loop flies.
PAPER_CHANNEL = {AlphaController: "elevator", NzController: "hinge_moment",
                 SideForceController: "rudder", WingsLevelController: "aileron"}
#: The control case of scenarios, campaigns and weather campaigns that flies a state-space
#: controller (beside the paper's cases, on the same seeds).
CONTROLLER_CASE = "controller"


def with_block(controllers: tuple, block: StateSpaceController) -> tuple:
    """The paper loops of ``controllers`` that fly a channel ``block`` does not command, then
    ``block``: what a run with a state-space controller flies."""
    kept = tuple(c for c in controllers if PAPER_CHANNEL[type(c)] not in block.commands)
    return (*kept, block)


def _get(obj, path, default):
    """obj.a.b... or default where the aircraft data has no such section/field (the sensor and
    actuator sections are optional)."""
    for part in path.split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            return default
    return obj


def actuator_parameters(aircraft, command: str) -> np.ndarray:
    """(kind, bandwidth rad/s, damping, rate limit, lower, upper) of the actuator of
    ``command``, from ``aircraft.actuators`` (INTERFACES.md section 2; defaults there: 30 rad/s,
    0.7) and ``aircraft.limits`` / ``propulsion``. Units: rad, N m or N and per second."""
    lim = aircraft.limits
    if command == "thrust":
        tau = float(_get(aircraft, "actuators.engine.time_constant_s", 0.5))
        return np.array([ENGINE_KIND, 1.0 / tau, 1.0, math.inf, 0.0,
                         float(aircraft.propulsion.max_thrust)])  # fmt: skip
    if command == "hinge_moment":
        sec = "actuators.hinge_motor"
        rate = _get(aircraft, f"{sec}.torque_rate_limit_n_m_s", None)
        m = float(lim.hinge_moment)
        return np.array([SERVO_KIND, float(_get(aircraft, f"{sec}.bandwidth_rad_s", 30.0)),
                         float(_get(aircraft, f"{sec}.damping", 0.7)),
                         math.inf if rate is None else float(rate), -m, m])  # fmt: skip
    sec = "actuators.elevator"  # the surface servos (aileron, rudder: the elevator's servo)
    rate = _get(aircraft, f"{sec}.rate_limit_deg_s", None)
    rate = math.radians(lim.elevator_rate_deg_s if rate is None else rate)
    lo, hi = np.radians(getattr(lim, f"{command}_deg"))
    return np.array([SERVO_KIND, float(_get(aircraft, f"{sec}.bandwidth_rad_s", 30.0)),
                     float(_get(aircraft, f"{sec}.damping", 0.7)), rate, lo, hi])


#: Sensor lags faster than this (rad/s) are flown as ideal sensors (a reading): the 100 Hz
#: anti-alias lags of the accelerometer, gyro and hinge encoder (628 rad/s) and the INS's
#: 50 Hz (314 rad/s) would bound an explicit integrator's step to ~4 ms (RK4's stability limit
#: 2.79 / omega) and cost ten times the run, while at a 10 rad/s loop crossover they add
#: atan(10 / 628) = 0.9 deg (INS 1.8 deg) of phase lag; the air-data vane (50 rad/s) and the
#: pitot (10 rad/s) are flown.
IDEAL_ABOVE = 200.0


def sensor_bandwidths(aircraft, measurements) -> np.ndarray:
    """Bandwidth (rad/s; 0 = an ideal sensor) of each measurement's sensor as flown, from
    ``aircraft.sensors`` (INTERFACES.md section 2): accelerometer for n_*, gyro for p, q, r,
    INS for phi, theta, air data (1 / time_constant_s) for alpha, beta and the probe's gust,
    pitot for airspeed, hinge encoder for theta_w, s; lags above :data:`IDEAL_ABOVE` are
    ideal."""

    def bw(section):
        w = _get(aircraft, f"sensors.{section}.bandwidth_rad_s", None)
        if w is None:
            tau = _get(aircraft, f"sensors.{section}.time_constant_s", None)
            w = 1.0 / tau if tau else 0.0
        return float(w) if w <= IDEAL_ABOVE else 0.0

    source = {"n_x": "accelerometer", "n_y": "accelerometer", "n_z": "accelerometer",
              "p": "gyro", "q": "gyro", "r": "gyro", "phi": "ins", "theta": "ins",
              "alpha": "air_data", "beta": "air_data", "w_gust_probe": "air_data",
              "airspeed": "pitot", "theta_w": "hinge_encoder",
              "s": "hinge_encoder"}  # fmt: skip
    return np.array([bw(source[m]) if m in source else 0.0 for m in measurements])


#: Slowest decay (1/s) of the anti-windup's conditioned controller, eig(A - K_aw C): well below
#: the actuators' 30 rad/s (so that the protection does not act inside their dynamics) and fast
#: against the set-point ramps (about 1 g/s) and the gusts' band (V / L ~ 0.3-0.5 rad/s), so
#: that a saturated controller's states follow the actuator within a fifth of a second.
AW_RATE = 5.0


def anti_windup_gain(A: np.ndarray, C: np.ndarray, scale: np.ndarray,
                     rate: float = AW_RATE) -> np.ndarray:
    """K_aw (n, p) of the observer-form anti-windup: the gain of the dual LQR problem
    (A^T, C_s^T, Q = I, R = rho I) with C's rows scaled by the actuators' ranges ``scale`` (each
    command counts in fractions of its range), rho lowered by decades from 1 until
    A - K_aw C decays at least at ``rate`` (1/s) or rho = 1e-12; zeros if (C, A) is not
    detectable (then the unprotected controller)."""
    n, p = A.shape[0], C.shape[0]
    if n == 0:
        return np.zeros((0, p))
    Cs = C / scale[:, None]
    best = np.zeros((n, p))
    for k in range(13):
        try:
            K, _, _ = control.lqr(A.T, Cs.T, np.eye(n), 10.0**-k * np.eye(p))
        except (ValueError, np.linalg.LinAlgError, control.ControlArgument, ArithmeticError):
            return best
        best = np.asarray(K).T / scale[None, :]
        if np.max(np.linalg.eigvals(A - best @ C).real) <= -rate:
            break
    return best


def node_size(n: int, m: int, p: int) -> int:
    """Floats per design node: [[A B], [C D]] (n+p, n+m) row-major, y_trim (m), u_trim (p),
    K_aw (n, p)."""
    return (n + p) * (n + m) + m + p + n * p


def n_block_states(ctrl: StateSpaceController) -> int:
    """Augmented states of the block: 3 per command, 1 per measurement, the controller's n."""
    return STATES_PER_COMMAND * len(ctrl.commands) + len(ctrl.measurements) + ctrl.order


def probe_lead(aircraft, airspeed: float) -> float:
    """Seconds (>= 0) by which the air-data probe meets a frozen gust field before the wing's
    aerodynamic centre (hinge position + the wing's ``ac`` offset) at ``airspeed``."""
    probe = _get(aircraft, "sensors.air_data.position", None)
    if probe is None or airspeed <= 0.0:
        return 0.0
    wing_ac = aircraft.wing.ac[0] if getattr(aircraft, "wing", None) is not None else 0.0
    return max(probe[0] - (aircraft.hinge.position[0] + wing_ac), 0.0) / airspeed


_PACKED: dict = {}


def pack(ctrl: StateSpaceController, aircraft, payload, probe_lead: float,
         offset: int) -> np.ndarray:
    """:func:`pack_block`, kept for the last few argument sets of this process (a campaign
    packs the same controller for every run; the anti-windup gains cost LQR solutions)."""
    key = (ctrl.content_hash(), fingerprint(aircraft), tuple(np.asarray(payload, float)),
           float(probe_lead), int(offset))  # fmt: skip
    if key not in _PACKED:
        if len(_PACKED) >= 8:
            _PACKED.clear()
        _PACKED[key] = pack_block(ctrl, aircraft, payload, probe_lead, offset)
    return _PACKED[key].copy()


def pack_block(ctrl: StateSpaceController, aircraft, payload, probe_lead: float,
               offset: int) -> np.ndarray:
    """The packed block (layout: :data:`HEADER`, measurement codes, command codes, sensor
    bandwidths, actuator parameters (:data:`N_ACT` per command), the airspeed grid, the n_set
    grid, the nodes (:func:`node_size`, airspeed-major)). payload: the model's payload point
    (where the plant's n_* are computed; the accelerometer's offset is taken from it);
    probe_lead: s; offset: index of the block's first state in the augmented state."""
    n, m, p = ctrl.order, len(ctrl.measurements), len(ctrl.commands)
    speeds, n_sets, index = ctrl.grid()
    acc = np.asarray(_get(aircraft, "sensors.accelerometer.position", payload), float)
    probe = _get(aircraft, "sensors.air_data.position", None)
    probe = np.asarray(aircraft.hinge.position if probe is None else probe, float)
    act = np.array([actuator_parameters(aircraft, c) for c in ctrl.commands]).reshape(p, N_ACT)
    scale = np.where(np.isfinite(act[:, 5] - act[:, 4]), act[:, 5] - act[:, 4], 1.0)
    protect = ctrl.meta.get("anti_windup", "observer") != "none"
    header = np.zeros(N_HEADER)
    header[[H["order"], H["n_meas"], H["n_cmd"], H["n_speeds"], H["n_sets"]]] = (
        n, m, p, speeds.size, n_sets.size)
    header[H["anti_windup"]] = 1.0 if protect else 0.0
    header[H["probe_lead"]] = probe_lead
    header[H["acc_x"]:H["acc_z"] + 1] = acc
    header[H["probe_x"]:H["probe_z"] + 1] = probe
    header[H["n_set0"]] = ctrl.held_set_point
    p0 = ctrl.points[0]  # the hinge moment per g of a run without a manoeuvre: M = n M0
    header[H["moment_per_g"]] = (p0.command_trim.get("hinge_moment", 0.0) / p0.n_set
                                 if p0.n_set != 0.0 else 0.0)  # fmt: skip
    header[H["offset"]] = offset
    header[H["n_nodes"]] = index.size
    nodes = []
    for i in range(speeds.size):
        for j in range(n_sets.size):
            pt = ctrl.points[index[i, j]]
            M = np.block([[pt.A, pt.B], [pt.C, pt.D]]) if n else pt.D
            kaw = anti_windup_gain(pt.A, pt.C, scale) if protect else np.zeros((n, p))
            nodes.append(np.concatenate([
                M.ravel(), [pt.measurement_trim.get(s, 0.0) for s in ctrl.measurements],
                [pt.command_trim.get(c, 0.0) for c in ctrl.commands], kaw.ravel()]))
    codes_m = [MEASUREMENTS.index(s) for s in ctrl.measurements]
    codes_c = [COMMAND_SLOT[c] for c in ctrl.commands]
    return np.concatenate([header, codes_m, codes_c,
                           sensor_bandwidths(aircraft, ctrl.measurements), act.ravel(),
                           speeds, n_sets, *nodes]).astype(np.float64)  # fmt: skip


@_jit
def counts(cb):
    """(n, m, p, offset of the block's states, total block states)."""
    n, m, p = int(cb[0]), int(cb[1]), int(cb[2])
    return n, m, p, int(cb[14]), STATES_PER_COMMAND * p + m + n


@_jit
def _layout(cb):
    """Offsets in cb of: measurement codes, command codes, bandwidths, actuators, speed grid,
    n_set grid, nodes."""
    n, m, p = int(cb[0]), int(cb[1]), int(cb[2])
    o_mc = N_HEADER
    o_cc = o_mc + m
    o_bw = o_cc + p
    o_act = o_bw + m
    o_v = o_act + N_ACT * p
    o_n = o_v + int(cb[3])
    o_nodes = o_n + int(cb[4])
    return o_mc, o_cc, o_bw, o_act, o_v, o_n, o_nodes


@_jit
def _bracket(cb, o, k, v):
    """(i, j, f) of v on the grid cb[o:o+k] (held at the ends)."""
    if k == 1 or v <= cb[o]:
        return 0, 0, 0.0
    if v >= cb[o + k - 1]:
        return k - 1, k - 1, 0.0
    i = 0
    while cb[o + i + 1] <= v:
        i += 1
    return i, i + 1, (v - cb[o + i]) / (cb[o + i + 1] - cb[o + i])


@_jit
def apply_actuators(y, cb, ctrl):
    """Write each command's actuator position, within its limits, into its control slot of
    ctrl (the plant's inputs)."""
    n, m, p, off, _ = counts(cb)
    o_mc, o_cc, o_bw, o_act, o_v, o_n, o_nodes = _layout(cb)
    for c in range(p):
        a = y[off + STATES_PER_COMMAND * c]
        lo, hi = cb[o_act + N_ACT * c + 4], cb[o_act + N_ACT * c + 5]
        ctrl[int(cb[o_cc + c])] = min(max(a, lo), hi)


@_jit
def raw_measurements(y, dy, out, wind_probe, g, cb, raw):
    """raw (m,): the measurements before their sensors' lags (module docstring), from the
    plant's state y[:14], its derivative dy[:14], outputs ``out`` and the wind at the probe
    (NED m/s)."""
    n, m, p, off, _ = counts(cb)
    o_mc = N_HEADER
    need_acc = need_air = False
    for i in range(m):
        code = int(cb[o_mc + i])
        need_acc = need_acc or code <= _NZ
        need_air = need_air or _ALPHA <= code <= _V
    f0 = f1 = f2 = 0.0
    if need_acc:
        rf = stack_empty(2, 3)
        r, f = rf[0], rf[1]
        r[0], r[1], r[2] = cb[7], cb[8], cb[9]
        specific_force(y[:14], dy[:14], r, g, f)
        f0, f1, f2 = f[0], f[1], f[2]
    al = be = vp = 0.0
    if need_air:
        pr, qr, rr = y[10], y[11], y[12]
        x, yy, z = cb[10], cb[11], cb[12]
        g0, g1, g2 = wind_probe[0], wind_probe[1], wind_probe[2]
        cf, sf, ct, st = math.cos(y[3]), math.sin(y[3]), math.cos(y[4]), math.sin(y[4])
        cp, sp = math.cos(y[5]), math.sin(y[5])  # R_g^f (paper Eq. 14)
        w0 = ct * cp * g0 + ct * sp * g1 - st * g2
        w1 = (sf * st * cp - cf * sp) * g0 + (sf * st * sp + cf * cp) * g1 + sf * ct * g2
        w2 = (cf * st * cp + sf * sp) * g0 + (cf * st * sp - sf * cp) * g1 + cf * ct * g2
        a0 = y[7] + qr * z - rr * yy - w0
        a1 = y[8] + rr * x - pr * z - w1
        a2 = y[9] + pr * yy - qr * x - w2
        vp = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        al = math.atan2(a2, a0)
        be = math.asin(a1 / vp) if vp > 0.0 else 0.0
    for i in range(m):
        code = int(cb[o_mc + i])
        if code == 0:
            v = f0 / G0
        elif code == 1:
            v = f1 / G0
        elif code == 2:
            v = -f2 / G0
        elif code == 3:
            v = y[10]
        elif code == 4:
            v = y[11]
        elif code == 5:
            v = y[12]
        elif code == 6:
            v = y[3]
        elif code == 7:
            v = y[4]
        elif code == 8:
            v = al
        elif code == 9:
            v = be
        elif code == 10:
            v = vp
        elif code == 11:
            v = y[6]
        elif code == 12:
            v = y[13]
        else:
            v = wind_probe[2]
        raw[i] = v


@_jit
def block_rates(y, raw, airspeed, n_ref, m0, thrust_ff, cb, dyb, work):
    """dyb (block states,): rates of the sensors, controller and actuators (module docstring)
    for the raw measurements ``raw``, the airspeed (m/s) and set-point n_ref (g) of the instant,
    the feed-forward moment per g m0 (N m; 0 outside a mission) and the schedule's thrust
    thrust_ff (N; NaN: the design trim's). work: scratch of at least 2 (n + m + p) floats."""
    n, m, p, off, nb = counts(cb)
    o_mc, o_cc, o_bw, o_act, o_v, o_n, o_nodes = _layout(cb)
    size = (n + p) * (n + m) + m + p + n * p
    nv, nn = int(cb[3]), int(cb[4])
    iv0, iv1, fv = _bracket(cb, o_v, nv, airspeed)
    in0, in1, fn = _bracket(cb, o_n, nn, n_ref)
    n_set = (1.0 - fn) * cb[o_n + in0] + fn * cb[o_n + in1]
    shift = n_ref - n_set
    s0 = off + STATES_PER_COMMAND * p  # sensor states
    x0 = s0 + m  # controller states
    z = work[: n + m]  # [x; e]
    u = work[n + m: 2 * (n + m) + p]  # [x'; u] accumulated, then the controller's rates
    for i in range(m):  # sensors
        w = cb[o_bw + i]
        if w > 0.0:
            dyb[STATES_PER_COMMAND * p + i] = w * (raw[i] - y[s0 + i])
            z[n + i] = y[s0 + i]
        else:
            dyb[STATES_PER_COMMAND * p + i] = 0.0
            z[n + i] = raw[i]
    for i in range(n):
        z[i] = y[x0 + i]
    for i in range(n + p):
        u[i] = 0.0
    # the four corners' weights; trims first (they enter e), then the matrices
    for corner in range(4):
        base, wgt = _corner(corner, iv0, iv1, fv, in0, in1, fn, nn, o_nodes, size)
        if wgt == 0.0:
            continue
        for i in range(m):
            z[n + i] -= wgt * cb[base + (n + p) * (n + m) + i]
        for i in range(p):
            u[n + i] += wgt * cb[base + (n + p) * (n + m) + m + i]
    for i in range(m):  # the set-point beyond the grid moves the n_z trim
        if int(cb[o_mc + i]) == _NZ:
            z[n + i] -= shift
    for corner in range(4):
        base, wgt = _corner(corner, iv0, iv1, fv, in0, in1, fn, nn, o_nodes, size)
        if wgt == 0.0:
            continue
        for r in range(n + p):
            acc = 0.0
            row = base + r * (n + m)
            for k in range(n + m):
                acc += cb[row + k] * z[k]
            u[r] += wgt * acc
    for c in range(p):  # commands: set-point and schedule terms, actuators
        slot = int(cb[o_cc + c])
        if slot == 2:
            u[n + c] += shift * m0
        elif slot == 1 and not math.isnan(thrust_ff):
            u[n + c] += thrust_ff - _trim_of(cb, o_nodes, size, n, m, p, c, iv0, iv1, fv,
                                             in0, in1, fn, nn)  # fmt: skip
        a_o = o_act + N_ACT * c
        kind, w, zeta, rate, lo, hi = (cb[a_o], cb[a_o + 1], cb[a_o + 2], cb[a_o + 3],
                                       cb[a_o + 4], cb[a_o + 5])  # fmt: skip
        u_c = u[n + c]
        u_s = min(max(u_c, lo), hi)
        a, b = y[off + STATES_PER_COMMAND * c], y[off + STATES_PER_COMMAND * c + 1]
        k = STATES_PER_COMMAND * c
        saturated = u_s != u_c
        if kind == ENGINE_KIND:
            dyb[k] = w * (u_s - a)
            dyb[k + 1] = 0.0
        else:
            demand = w / (2.0 * zeta) * (u_s - a)
            if demand > rate:
                demand, saturated = rate, True
            elif demand < -rate:
                demand, saturated = -rate, True
            dyb[k] = b
            dyb[k + 1] = 2.0 * zeta * w * (demand - b)
        dyb[k + 2] = 1.0 if saturated else 0.0
        work[2 * (n + m) + p + c] = u_s - u_c  # the saturation's excess, for anti-windup
    for i in range(n):
        dyb[x0 - off + i] = u[i]
    if cb[5] != 0.0:  # observer-form anti-windup: + K_aw (sat(u) - u)
        for corner in range(4):
            base, wgt = _corner(corner, iv0, iv1, fv, in0, in1, fn, nn, o_nodes, size)
            if wgt == 0.0:
                continue
            base += (n + p) * (n + m) + m + p
            for i in range(n):
                acc = 0.0
                for c in range(p):
                    acc += cb[base + i * p + c] * work[2 * (n + m) + p + c]
                dyb[x0 - off + i] += wgt * acc


@_jit
def _trim_of(cb, o_nodes, size, n, m, p, c, iv0, iv1, fv, in0, in1, fn, nn):
    """The interpolated command trim of command c."""
    t = 0.0
    for corner in range(4):
        base, wgt = _corner(corner, iv0, iv1, fv, in0, in1, fn, nn, o_nodes, size)
        if wgt != 0.0:
            t += wgt * cb[base + (n + p) * (n + m) + m + c]
    return t


@_jit
def _corner(corner, iv0, iv1, fv, in0, in1, fn, nn, o_nodes, size):
    """(offset of the node, bilinear weight) of corner 0..3 of the schedule cell: airspeed
    index iv0 or iv1 (fraction fv), n_set index in0 or in1 (fraction fn)."""
    iv = iv0 if corner % 2 == 0 else iv1
    jn = in0 if corner < 2 else in1
    wgt = (fv if corner % 2 else 1.0 - fv) * (fn if corner >= 2 else 1.0 - fn)
    return o_nodes + size * (iv * nn + jn), wgt


def scratch(cb: np.ndarray) -> np.ndarray:
    """The block's scratch (a run's own array, like the loop's other mutable parameters): the
    wind at the probe (3), the raw measurements (m), then :func:`block_rates`' work
    (2 (n + m) + 2 p); empty without a block."""
    if cb.shape[0] == 0:
        return np.zeros(0)
    n, m, p = int(cb[0]), int(cb[1]), int(cb[2])
    return np.zeros(3 + m + 2 * (n + m) + 2 * p)


def saturation_states(cb: np.ndarray) -> np.ndarray:
    """Indices (augmented state) of the commands' saturation-time states."""
    if cb.shape[0] == 0:
        return np.zeros(0, np.int64)
    off, p = int(cb[H["offset"]]), int(cb[H["n_cmd"]])
    return off + STATES_PER_COMMAND * np.arange(p) + 2
