"""Controller designs on a generalized plant (:mod:`freewing.synthesis.plant`), each a
python-control ``StateSpace`` from measurement names to command names (u = K y), and the
bound they are measured against.

The cost of every design is the same H2 cost J = E|W z|^2 of the weighted performance outputs
(:class:`Weights`, :func:`scales`): n_z and n_x of the payload per ``n_scale`` g, the flight
path per ``gamma_scale`` rad (n does not see it), each actuator's position per a third of its
headroom from trim and its rate per a third of its rate limit (3 sigma at the limit), times
``effort``, and the commands (a small weight, so that the problem is regular).

- :func:`bound`: the full-information H2 optimum, u = -F x with every state of the plant
  known (airframe, actuators, the gust field up to the probe): the state-feedback Riccati
  solution (``scipy.linalg.solve_continuous_are`` with the cross term C1^T D12; Zhou,
  Doyle & Glover, *Robust and Optimal Control*, sec. 14.8: full information adds nothing
  to state feedback in H2). No controller on the same actuators has a lower J.
- :func:`lqg`: ``control.lqr`` + ``control.lqe`` (the Kalman filter of the plant's gusts and
  sensor noise), the observer-form controller x_k = x-hat in the plant's own coordinates (so
  that design points can be interpolated); with white disturbances this is the H2 optimum.
- :func:`h2`: ``control.h2syn`` (slycot SB10HD) on the same plant.
- :func:`hinf`: ``control.hinfsyn`` (slycot SB10AD) on the same weighted plant.
- :func:`pi`: the paper's PI structure (alpha -> elevator, n_z -> hinge moment; and n_x ->
  thrust), each PI behind the paper's 20 ms measurement filter; :func:`retune_pi` optimises
  its gains for J subject to the disk margins (scipy Nelder-Mead on a penalty).
- :func:`reduce`: ``control.balred`` (balanced truncation; the unstable part kept).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import solve_continuous_are
from scipy.optimize import minimize

from ..core.rhs import G0
from ..errors import FreewingError
from .verdicts import (
    COARSE_GRID,
    REQUIRED_GAIN_MARGIN_DB,
    REQUIRED_PHASE_MARGIN_DEG,
    verdict,
)


class DesignError(FreewingError, ValueError):
    """A design that cannot be made (a synthesis that fails, limits that cannot be met)."""


class ActuatorLimitError(DesignError):
    """An actuator whose trim already lies at or beyond its limit: no headroom for a loop."""


@dataclass(frozen=True)
class Weights:
    """n_scale: g of payload n_z and n_x that cost one unit; gamma_scale: rad of flight path
    per unit; effort: multiplies the actuator terms; rate: multiplies the actuator-rate terms
    besides (the rate limits bind first: sensor noise reaches the actuators at high
    frequency); elevator: multiplies the elevator's terms besides (a slow elevator loop keeps
    its margin; the hinge motor does the fast work); command: the command weight per
    headroom."""

    n_scale: float = 0.01
    gamma_scale: float = 0.5
    effort: float = 1.0
    rate: float = 1.0
    elevator: float = 1.0
    command: float = 1e-3


def headroom(gp) -> dict[str, tuple[float, float]]:
    """{control: (position headroom from trim, rate limit)} in SI units (rad, N m, N; /s).
    Raises :class:`ActuatorLimitError` naming the actuator if its trim is outside its
    limits."""
    ac, tr = gp.aircraft, gp.trim
    lim, act = ac.limits, ac.actuators
    lo, hi = np.radians(lim.elevator_deg)
    out = {}
    values = {
        "elevator": (min(hi - tr.elevator, tr.elevator - lo), act.elevator.rate_limit(lim),
                     f"limits.elevator_deg = {list(lim.elevator_deg)} (trim "
                     f"{math.degrees(tr.elevator):.3g} deg)"),
        "hinge_moment": (lim.hinge_moment - abs(tr.hinge_moment),
                         act.hinge_motor.torque_rate_limit_n_m_s,
                         f"limits.hinge_moment = {lim.hinge_moment:g} N m (trim "
                         f"{tr.hinge_moment:.4g} N m)"),
        "thrust": (min(ac.propulsion.max_thrust - tr.thrust, tr.thrust),
                   ac.propulsion.max_thrust / act.engine.time_constant_s,
                   f"propulsion.max_thrust = {ac.propulsion.max_thrust:g} N (trim "
                   f"{tr.thrust:.4g} N)"),
    }  # fmt: skip
    for c in gp.controls:
        room, rate, what = values[c]
        if not room > 0.0:
            raise ActuatorLimitError(f"{c}: no headroom at the design point: {what}")
        out[c] = (room, rate)
    return out


def within_limits(gp, rms: dict) -> bool:
    """3 sigma of every actuator's position and rate inside its headroom and rate limit."""
    return all(3.0 * rms[f"{c}_position"] <= room and 3.0 * rms.get(f"{c}_rate", 0.0) <= rate
               for c, (room, rate) in headroom(gp).items())  # fmt: skip


def scales(gp, weights: Weights = Weights()) -> dict[str, float]:
    """{performance output: weight} of the cost J (module docstring)."""
    room = headroom(gp)
    s = {"payload_n_z": 1.0 / weights.n_scale, "payload_n_x": 1.0 / weights.n_scale,
         "gamma": 1.0 / weights.gamma_scale}
    for c, (pos, rate) in room.items():
        if f"{c}_rate" in gp.performance:
            k = weights.effort * (weights.elevator if c == "elevator" else 1.0)
            s[f"{c}_position"] = k * 3.0 / pos
            s[f"{c}_rate"] = k * weights.rate * 3.0 / rate
        s[f"{c}_command"] = weights.command * 3.0 / pos
    return s


def weighted(gp, weights: Weights, measurements=None):
    """(P, performance names, measurement names, Su, Sy): the plant with its performance
    outputs scaled by :func:`scales`, its controls per headroom (u = Su u~) and its
    measurements per noise intensity (y~ = Sy^-1 y, unit noise), partitioned for
    h2syn/hinfsyn (the scaling only conditions the Riccati equations: the optimum is the
    same). A controller K~ of this plant is K = Su K~ Sy^-1 (:func:`_unscaled`)."""
    s = scales(gp, weights)
    z = list(s)
    y = list(gp.measurements if measurements is None else measurements)
    P = gp.select(performance=z, measurements=y)
    su = np.array([headroom(gp)[c][0] for c in gp.controls])
    nw = len(gp.disturbances)
    D21 = P.D[len(z):, :nw]
    sy = np.sqrt((D21**2).sum(axis=1))
    if np.any(sy <= 0.0):
        quiet = [m for m, v in zip(y, sy, strict=True) if v <= 0.0]
        raise DesignError(f"measurement(s) {', '.join(quiet)} without sensor noise: an "
                          "output-feedback design needs every measurement noisy (sensors="
                          "'aircraft')")
    Wo = np.diag([s[k] for k in z] + list(1.0 / sy))
    Wi = np.diag([1.0] * nw + list(su))
    return (control.ss(P.A, P.B @ Wi, Wo @ P.C, Wo @ P.D @ Wi, inputs=P.input_labels,
                       outputs=P.output_labels), z, y, np.diag(su), np.diag(sy))


def _unscaled(K, Su, Sy, measurements, controls, name, states=None) -> control.StateSpace:
    """K = Su K~ Sy^-1 of a controller K~ of the scaled plant."""
    Syi = np.linalg.inv(Sy)
    return _named(K.A, K.B @ Syi, Su @ K.C, Su @ K.D @ Syi, measurements, controls, name,
                  states)


def _blocks(P, nz: int, nw: int):
    A, B, C, D = P.A, P.B, P.C, P.D
    return A, B[:, :nw], B[:, nw:], C[:nz], C[nz:], D[:nz, nw:], D[nz:, :nw]


def _named(A, B, C, D, measurements, controls, name, states=None) -> control.StateSpace:
    return control.ss(A, B, C, D, inputs=list(measurements), outputs=list(controls),
                      name=name, **({"states": list(states)} if states else {}))


def state_feedback(gp, weights: Weights = Weights()) -> np.ndarray:
    """F of the full-information H2 optimum u = -F x (module docstring)."""
    P, z, _, Su, _ = _weighted_full_information(gp, weights)
    A, B1, B2, C1, _, D12, _ = _blocks(P, len(z), len(gp.disturbances))
    R, N = D12.T @ D12, C1.T @ D12
    # SciPy's Schur-vector solver: slycot's SG02AD (control.lqr) flags the 71-state plant
    # with its fast Pade poles as poorly scaled, where this one converges
    X = solve_continuous_are(A, B2, C1.T @ C1, R, s=N)
    return Su @ np.linalg.solve(R, B2.T @ X + N.T)


def _weighted_full_information(gp, weights):
    """:func:`weighted` with no measurements (the state is measured)."""
    return weighted(gp, weights, measurements=[])


def bound(gp, weights: Weights = Weights()) -> control.StateSpace:
    """The full-information H2 optimum as a closed loop (disturbances -> performance)."""
    F = state_feedback(gp, weights)
    S = gp.system
    nw = len(gp.disturbances)
    iu = [S.input_labels.index(c) for c in gp.controls]
    iz = [S.output_labels.index(k) for k in gp.performance]
    A = S.A - S.B[:, iu] @ F
    C = S.C[iz] - S.D[np.ix_(iz, iu)] @ F
    return control.ss(A, S.B[:, :nw], C, S.D[np.ix_(iz, list(range(nw)))],
                      inputs=list(gp.disturbances), outputs=list(gp.performance),
                      name="full-information bound")  # fmt: skip


def lqg(gp, weights: Weights = Weights(), measurements=None, name="lqg",
        recovery: float = 0.0, sensor_margin: float = 1.0) -> control.StateSpace:
    """The observer-form H2/LQG controller on ``measurements`` (None: all).

    recovery: intensity q of a fictitious white noise at every (headroom-scaled) control
    input added to the Kalman filter's process noise (loop-transfer recovery at the plant
    input, Doyle & Stein, IEEE Trans. Autom. Control 26(1), 1981: as q grows the loop at the
    actuators tends to the state-feedback loop and its margins); sensor_margin: factor on
    the sensor-noise intensities the filter assumes (> 1 trusts the sensors less, which
    lowers the loop gain at the sensors). Both 0 / 1: the H2 optimum."""
    P, z, y, Su, Sy = weighted(gp, weights, measurements)
    A, B1, B2, C1, C2, D12, D21 = _blocks(P, len(z), len(gp.disturbances))
    F, _, _ = control.lqr(A, B2, C1.T @ C1, D12.T @ D12, C1.T @ D12)
    # gusts drive the states, sensor noise the measurements: no cross-covariance (B1 D21^T = 0)
    G = np.hstack([B1, B2])
    Qn = np.diag([1.0] * B1.shape[1] + [recovery] * B2.shape[1])
    L, _, _ = control.lqe(A, G, C2, Qn, sensor_margin * (D21 @ D21.T))
    F, L = np.asarray(F), np.asarray(L)
    K = control.ss(A - B2 @ F - L @ C2, L, -F, np.zeros((F.shape[0], L.shape[1])))
    return _unscaled(K, Su, Sy, y, gp.controls, name,
                     [f"estimate_{s}" for s in gp.system.state_labels])


#: The (effort, recovery, sensor_margin) triples :func:`robust_lqg` tries.
ROBUSTNESS_GRID = ((1.0, 1e-2, 1.0), (1.0, 3e-3, 1.0), (3.0, 1e-2, 1.0), (10.0, 1e-2, 1.0),
                   (1.0, 3e-2, 1.0), (3.0, 3e-2, 1.0))  # fmt: skip


def robust_lqg(gp, weights: Weights = Weights(), measurements=None, name="lqg",
               grid=ROBUSTNESS_GRID) -> tuple[control.StateSpace, dict]:
    """(K, {"effort", "recovery", "sensor_margin"}): of the :func:`lqg` designs of ``grid``
    (the effort weight times ``weights.effort``) that have the required disk margins at every
    loop break on ``gp``, the one of least sigma(n_z); raises :class:`DesignError` if none
    has."""
    best = None
    for effort, q, r in grid:
        w = Weights(**{**weights.__dict__, "effort": weights.effort * effort})
        try:
            K = lqg(gp, w, measurements, name, recovery=q, sensor_margin=r)
        except Exception:  # a Riccati equation without a stabilizing solution
            continue
        v = verdict(gp, K, scales(gp, w), omega=COARSE_GRID)
        nz = v.rms.get("payload_n_z", math.inf)
        if v.margins_met and (best is None or nz < best[0]):
            best = (nz, K, {"effort": effort, "recovery": q, "sensor_margin": r})
    if best is None:
        raise DesignError(f"{name}: no loop-transfer recovery of {len(grid)} tried gives "
                          f"{REQUIRED_GAIN_MARGIN_DB:g} dB / {REQUIRED_PHASE_MARGIN_DEG:g} deg "
                          f"at every loop break (measurements "
                          f"{', '.join(measurements or gp.measurements)})")
    return best[1], best[2]


def h2(gp, weights: Weights = Weights(), measurements=None, name="h2") -> control.StateSpace:
    """``control.h2syn`` on the weighted plant."""
    P, z, y, Su, Sy = weighted(gp, weights, measurements)
    try:
        K = control.h2syn(P, len(y), len(gp.controls))
    except Exception as exc:  # slycot raises its own error types
        raise DesignError(f"{name}: h2syn failed: {exc}") from exc
    return _unscaled(K, Su, Sy, y, gp.controls, name)


def hinf(gp, weights: Weights = Weights(), measurements=None, name="hinf"
         ) -> tuple[control.StateSpace, float]:
    """(K, gamma) of ``control.hinfsyn`` on the weighted plant."""
    P, z, y, Su, Sy = weighted(gp, weights, measurements)
    try:
        K, _, gam, _ = control.hinfsyn(P, len(y), len(gp.controls))
    except Exception as exc:
        raise DesignError(f"{name}: hinfsyn failed: {exc}") from exc
    return _unscaled(K, Su, Sy, y, gp.controls, name), float(gam)


def reduce(K: control.StateSpace, order: int, name: str | None = None) -> control.StateSpace:
    """``control.balred`` of K to ``order`` states (balanced truncation)."""
    Kr = control.balred(K, order, method="truncate")
    return _named(Kr.A, Kr.B, Kr.C, Kr.D, K.input_labels, K.output_labels,
                  name or f"{K.name}-reduced")


#: Loops of the PI structure: command -> (measurement, gain unit): the paper's Table 2 units
#: (elevator rad per rad of alpha; hinge moment N s^2 and N s per m/s^2 of n_z error;
#: thrust N per g and N/s per g of n_x error).
PI_LOOPS = {"elevator": "alpha", "hinge_moment": "n_z", "thrust": "n_x"}
PAPER_GAINS = {"elevator": (5.0, 5.0), "hinge_moment": (3.0, 10.0)}
PI_FILTER_S = 0.02


def pi(gains: dict[str, tuple[float, float]], filters: dict[str, float | None] | None = None,
       name: str = "pi") -> control.StateSpace:
    """The PI structure with ``gains`` {command: (kp, ki)} (units: :data:`PI_LOOPS`), each
    loop reading its measurement through a first-order filter of ``filters[command]`` s
    (default :data:`PI_FILTER_S`; None: no filter, the loop's D is then kp). Signs as the
    paper's (:mod:`freewing.control.controllers`): elevator = kp alpha + ki int alpha; hinge
    moment = -g0 (kp n_z + ki int n_z); thrust = -(kp n_x + ki int n_x), N per g."""
    filters = filters or {}
    blocks = []
    for cmd, (kp, ki) in gains.items():
        k = {"elevator": 1.0, "hinge_moment": -G0, "thrust": -1.0}[cmd]
        tau = filters.get(cmd, PI_FILTER_S)
        if tau is None:  # x = int y; u = k (kp y + ki x)
            blocks.append(control.ss([[0.0]], [[1.0]], [[k * ki]], [[k * kp]]))
        else:  # x1 filtered y, x2 = int x1
            a = 1.0 / tau
            blocks.append(control.ss([[-a, 0.0], [1.0, 0.0]], [[a], [0.0]],
                                     [[k * kp, k * ki]], [[0.0]]))
    K = control.append(*blocks)
    return _named(K.A, K.B, K.C, K.D, [PI_LOOPS[c] for c in gains], list(gains), name)


def paper_pi(name: str = "paper-pi") -> control.StateSpace:
    """The paper's Table 2 loops (alpha PI unfiltered, n_z PI behind its 20 ms sensor lag),
    the alpha read by the vane, flown on the aircraft's actuators (the paper's 5 ms servo is
    the plant's servo now)."""
    return pi(PAPER_GAINS, {"elevator": None, "hinge_moment": PI_FILTER_S}, name)


#: Start of the PI retuning: the paper's n_z loop; an alpha loop 50 times softer than the
#: paper's (Table 2's is unstable behind a 30 rad/s servo, and the vane ahead of the cg reads
#: alpha - q x_p / V); a thrust loop of 500 N/g, 50 N/(g s).
PI_START = {"elevator": (0.1, 0.1), "hinge_moment": PAPER_GAINS["hinge_moment"],
            "thrust": (500.0, 50.0)}


def retune_pi(gp, weights: Weights = Weights(), start: dict | None = None,
              name: str = "pi-retuned", maxiter: int = 60) -> control.StateSpace:
    """The PI structure on every control of ``gp`` with gains minimising J subject to the
    required disk margins at every loop break (penalty), from ``start`` (None:
    :data:`PI_START`)."""
    cmds = list(gp.controls)
    x0 = {**PI_START, **(start or {})}
    # search in log |gain| with the sign of the start (a PI's gains keep their signs)
    base = np.array([v for c in cmds for v in x0[c]])
    s = scales(gp, weights)

    def gains_of(p):
        g = base * np.exp(p)
        return {c: (g[2 * i], g[2 * i + 1]) for i, c in enumerate(cmds)}

    def objective(p):
        K = pi(gains_of(p), name=name)
        v = verdict(gp, K, s, omega=COARSE_GRID)
        if not v.stable:
            return 1e6 + 1e3 * v.worst_eigenvalue.real
        short = sum(max(0.0, REQUIRED_GAIN_MARGIN_DB - m["gain_margin_db"]) / 6.0
                    + max(0.0, REQUIRED_PHASE_MARGIN_DEG - m["phase_margin_deg"]) / 35.0
                    for m in v.margins.values())  # fmt: skip
        return math.log(v.cost) + 50.0 * short

    res = minimize(objective, np.zeros(base.size), method="Nelder-Mead",
                   options={"maxiter": maxiter, "xatol": 1e-3, "fatol": 1e-4})
    return pi(gains_of(res.x), name=name)
