"""Nonlinear closed-loop simulation of the free-wing aircraft (paper sec. IV.B and C).

One ODE: the 14 plant states and the controller states (:mod:`freewing.control`; the
augmented state of :mod:`freewing.simulation.loop`), integrated by one of :data:`METHODS`:

- ``method="dopri5"`` (default): error-controlled Dormand-Prince 5(4) with the elevator servo
  integrated exactly, the whole loop compiled (:func:`freewing.simulation.loop.dopri5_run`, no
  Python per step); the step follows from the accuracy ``rtol`` (default
  :data:`DEFAULT_RTOL`), the samples come from its dense output on the fixed grid k ``dt``
  (default :data:`DEFAULT_OUTPUT_DT`);
- ``method="rk4"``: classical fixed-step RK4 at step ``dt`` (default :data:`DEFAULT_DT`),
  compiled (:func:`freewing.simulation.loop.rk4_run`): the same operations for every run, for
  bit-reproducible comparisons;
- ``method="adaptive"``: the reference, scipy's DOP853 (default rtol 1e-10, atol 1e-12) over
  the same compiled right-hand side, events located exactly, output on the same time grid.

Default accuracy, measured (docs/performance.md, tests/test_simulation.py): with
``rtol = 1e-6`` the six paper scenarios (zero-g and 0.38 g, each uncontrolled, alpha loop,
alpha + n_z loops) stay within 3e-4 of the adaptive reference on w, q, theta_w and the
payload n_z (max error over the run / the signal's range), for the issue's 1e-3. The
fastest dynamics of the closed loops are the elevator servo (1/0.005 s = 200 1/s: integrated
exactly, it no longer bounds the step), the n_z sensor lag (~59 1/s, which then bounds the
step of runs with the n_z loop to ~0.05 s) and the wing mode (~38 rad/s with the x20 hinge
damping). RK4's default step 1/800 s agrees with the reference to < 5e-7 of each signal's peak.

Every run has a step budget (``max_steps``, default :func:`default_max_steps`) and ends with
a stated reason (:data:`freewing.simulation.events.REASONS`): t_final, an end condition
(:class:`EndConditions`: ground, the atmosphere model's altitude range, airspeed, attitude
limits), a non-finite state, the budget or a step too small to go on.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from ..aerodynamics.parameters import AERO_INDEX
from ..control import block as cblock
from ..control.controllers import AlphaController, NzController, pack
from ..control.lateral import SideForceController, WingsLevelController, pack_lateral
from ..control.statespace import ControllerError, StateSpaceController
from ..core.aero import N_DIAG
from ..core.rhs import OUTPUTS
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE
from ..environment.turbulence import Dryden
from ..errors import ConfigError
from ..model import FreeWing, Inputs, check_lateral_limits
from ..validation import MAX_STEPS, check_simulation, number
from . import loop
from .events import REASONS, EndConditions, describe
from .maneuver import N_EXTRA
from .result import CONTROL_NAMES, SimulationResult
from .stability import assess

#: RK4 step (s), and the sample spacing of "rk4" and "adaptive" runs and of Dryden records.
DEFAULT_DT = 1.0 / 800.0
#: Sample spacing of "dopri5" runs (s).
DEFAULT_OUTPUT_DT = 1.0 / 100.0
#: Relative accuracy of "dopri5" runs (module docstring); atol defaults to the same value.
DEFAULT_RTOL = 1e-6
METHODS: tuple[str, ...] = ("dopri5", "rk4", "adaptive")


def default_max_steps(t_final: float) -> int:
    """Default step budget: 10^5 + 10^4 per simulated second (a stability-bound RK4 run at
    1/800 s needs 800 per second, an accurate "dopri5" run a few tens). An integration that
    needs more is stuck (a stiff or singular motion) and ends with reason "step-budget"
    within seconds of compute time."""
    return int(100_000 + 10_000 * math.ceil(t_final))


def simulate(
    model: FreeWing,
    x0,
    t_final: float,
    dt: float | None = None,
    controllers=(),
    inputs: Inputs | None = None,
    gust=None,
    seed=None,
    gust_dt: float | None = None,
    tail_delay: float | None = None,
    method: str = "dopri5",
    end: EndConditions | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    max_steps: int | None = None,
    exact_servo: bool | None = None,
) -> SimulationResult:
    """Fly ``model`` from state ``x0`` (14,) for ``t_final`` s.

    controllers: at most one each of :class:`~freewing.control.AlphaController`,
    :class:`~freewing.control.NzController` and the lateral
    :class:`~freewing.control.lateral.SideForceController` (rudder nulls the payload's n_y)
    and :class:`~freewing.control.lateral.WingsLevelController` (ailerons hold the bank), and
    one :class:`~freewing.control.StateSpaceController` (its file's path also does), flown
    with its sensors and actuators (:mod:`freewing.control.block`) on the channels it
    commands -- a paper loop on the same channel is refused. It must have been designed for
    ``model.aircraft`` and be stable in the loop at x0 (:func:`check_block_stability`), else a
    :class:`~freewing.control.ControllerError` is raised and nothing flies.
    inputs: the held open-loop controls, which are also the trim elevator, aileron and rudder
    and the feed-forward hinge moment of the controllers (None = all zero); its gust fields
    are a held wind. With ``FreeWing(..., thrust_cancels_drag=True)``
    the thrust input is ignored and thrust cancels drag at every instant.

    gust: None; an (n, 3) array of NED wind samples (m/s) at spacing ``gust_dt`` (default dt)
    from t = 0, linearly interpolated and held outside; or a
    :class:`~freewing.environment.Dryden` with ``seed``, sampled exactly
    (:meth:`Dryden.sample`), its u along the initial heading, v to the right of it, w down.
    The tailplane and fin see the gust delayed by ``tail_delay`` s, default
    the wing-to-tail arm (aerodynamic parameter ``downwash_arm``) over the initial airspeed
    ``|(u, v, w)(x0)|``, the trim airspeed when x0 is a trim (frozen field, Taylor's hypothesis).

    dt: sample spacing (s; for "rk4" also the step), None = :data:`DEFAULT_OUTPUT_DT` for
    "dopri5", :data:`DEFAULT_DT` otherwise; it is shortened to t_final / ceil(t_final/dt) so
    that the run ends at t_final. gust_dt defaults to dt if dt is given, else
    :data:`DEFAULT_DT`. rtol, atol: accuracy of "dopri5" (None = :data:`DEFAULT_RTOL`, atol =
    rtol; scalar or (N_AUG,) per augmented state, SI units) or of "adaptive" (None = 1e-10,
    1e-12); ignored by "rk4". max_steps: step budget (None = :func:`default_max_steps`); a
    run that reaches it ends with reason "step-budget". end: :class:`EndConditions` (None =
    defaults). exact_servo: integrate the elevator servo exactly (None = yes for "dopri5",
    no for "rk4"; :func:`freewing.simulation.loop.rk4_run`): with it RK4 is stable at steps
    beyond the servo's limit of ~1/72 s. Returns a :class:`SimulationResult`.
    """
    run = prepare(model, x0, t_final, dt, controllers, inputs, gust, seed, gust_dt, tail_delay,
                  method, end, max_steps)
    T, Y, D, C, Out, reason, stats = integrate(run, method, rtol, atol, exact_servo)
    return make_result(T, Y, D, C, Out, reason, run.ev, method, run.dt, stats, run)


def integrate(run: Prepared, method: str = "dopri5", rtol=None, atol=None,
              exact_servo: bool | None = None, X=None, LOG=None):
    """Integrate a :class:`Prepared` run: (T, Y, D, C, Out, reason code, stats) of the kept
    samples. exact_servo: integrate the elevator servo exactly (None = yes for "dopri5", no
    for "rk4", which then stays the classical scheme). X, LOG: a manoeuvre's per-sample rows
    and phase log (:mod:`freewing.simulation.maneuver`; None: empty, for runs without one)."""
    dt, n_steps, y0, cfg, ev, max_steps = (run.dt, run.n_steps, run.y0, run.cfg, run.ev,
                                           run.max_steps)  # fmt: skip
    X = np.zeros((0, N_EXTRA)) if X is None else X
    LOG = np.zeros((0, 3)) if LOG is None else LOG
    stats = np.zeros(3, np.int64)
    if method == "rk4":
        T, Y, D, C, Out = _buffers(n_steps + 1, len(y0))
        kept, reason = loop.rk4_run(y0, dt, min(n_steps, max_steps), cfg, ev, T, Y, D, C, Out,
                                    X, LOG, bool(exact_servo))  # fmt: skip
        reason = rk4_reason(kept, reason, n_steps, max_steps)
        stats[:] = max(kept - 1, 0), 0, 4 * max(kept - 1, 0) + 1
        T, Y, D, C, Out = T[:kept], Y[:kept], D[:kept], C[:kept], Out[:kept]
    elif method == "dopri5":
        rt, at = _tolerances(rtol, atol, len(y0))
        at[cblock.saturation_states(cfg[16])] = 1e6  # clocks: not error-controlled
        T, Y, D, C, Out = _buffers(n_steps + 1, len(y0))
        kept, reason = loop.dopri5_run(y0, dt, n_steps, rt, at, 0.0, max_steps, cfg, ev, T, Y,
                                       D, C, Out, X, LOG, stats,
                                       exact_servo is None or bool(exact_servo))  # fmt: skip
        T, Y, D, C, Out = T[:kept], Y[:kept], D[:kept], C[:kept], Out[:kept]
    else:
        if len(cfg[15]):
            raise ValueError("a manoeuvre flies with method 'dopri5' or 'rk4', not 'adaptive'")
        rtol = 1e-10 if rtol is None else rtol
        atol = 1e-12 if atol is None else atol
        T, Y, reason = _adaptive(cfg, ev, y0, n_steps * dt, dt, rtol, atol, max_steps, stats)
        _, _, D, C, Out = _buffers(len(T), len(y0))
        loop.evaluate_samples(T, Y, cfg, D, C, Out)
    return T, Y, D, C, Out, reason, stats


class Prepared(NamedTuple):
    """A checked run, ready for the compiled loops: sample spacing dt (s), n_steps samples
    after t = 0, augmented initial state y0 (N_AUG,; N_AUG + N_LAG with the unsteady
    reading's lag states last), closed-loop configuration cfg
    (:func:`freewing.simulation.loop.augmented_rhs`), end-condition vector ev, step budget."""

    dt: float
    n_steps: int
    y0: np.ndarray
    cfg: tuple
    ev: np.ndarray
    max_steps: int


def prepare(model, x0, t_final, dt=None, controllers=(), inputs=None, gust=None, seed=None,
            gust_dt=None, tail_delay=None, method="dopri5", end=None, max_steps=None, *,
            maneuver=None) -> Prepared:  # fmt: skip
    """The checks and set-up of :func:`simulate` (same arguments), without integrating.
    maneuver: None, or (fw, sp, sched) of a manoeuvre (:mod:`freewing.simulation.maneuver`):
    the packed fixed-wing elevator n_z loop (:meth:`freewing.control.NzElevatorController.
    pack`; empty for the free wing's own loops), the schedule parameters and its initial
    state (all copied)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if gust_dt is None:
        gust_dt = DEFAULT_DT if dt is None else dt
    if dt is None:
        dt = DEFAULT_OUTPUT_DT if method == "dopri5" else DEFAULT_DT
    t_final = number("simulate: t_final", t_final, 0.0, low_open=True, unit="s")
    dt = number("simulate: dt", dt, 0.0, low_open=True, unit="s")
    gust_dt = number("simulate: gust_dt", gust_dt, 0.0, low_open=True, unit="s")
    if not t_final / dt <= MAX_STEPS:  # before any size follows from them (inf too)
        raise ConfigError(f"simulate: t_final / dt = {t_final:g} s / {dt:g} s = "
                          f"{t_final / dt:.3g} steps, more than the budget of {MAX_STEPS}; "
                          "shorten the run or raise dt")  # fmt: skip
    max_steps = default_max_steps(t_final) if max_steps is None else max_steps
    if isinstance(max_steps, bool) or int(max_steps) != max_steps or max_steps < 1:
        raise ConfigError(f"max_steps must be an integer >= 1, got {max_steps!r}")
    max_steps = int(max_steps)
    n_steps = max(1, math.ceil(t_final / dt - 1e-9))
    dt = t_final / n_steps
    x0 = model.state(x0)
    if not (np.all(np.isfinite(x0)) and ISA_CORE_MIN_ALTITUDE <= -x0[2] <= ISA_CORE_MAX_ALTITUDE):
        raise ValueError(f"x0 must be finite with altitude -z in {ISA_CORE_MIN_ALTITUDE:g}.."
                         f"{ISA_CORE_MAX_ALTITUDE:g} m, got {x0.tolist()}")  # fmt: skip
    check_simulation(model, x0, t_final, dt)  # step budget, aerodynamic envelope at x0
    alpha, nz, side, roll, ssc = _split(controllers)
    _check_channels(model, ssc, alpha, nz, side, roll)
    if (side is not None or roll is not None) and not model.aerodynamics:
        raise ValueError("the lateral controllers need the aerodynamic model")
    u_open = (inputs or Inputs()).as_array()
    check_lateral_limits(model.aircraft, inputs or Inputs())
    records, gdt = _gust_record(gust, seed, gust_dt, t_final, x0)
    if tail_delay is None:
        arm = model.arrays.ap[AERO_INDEX["downwash_arm"]] if model.aerodynamics else 0.0
        v0 = float(np.linalg.norm(x0[7:10]))
        tail_delay = arm / v0 if v0 > 0.0 else 0.0
    empty = np.zeros(0)
    fw, sp, sched = (empty, empty, empty) if maneuver is None else (
        np.array(a, dtype=np.float64) for a in maneuver)  # fmt: skip
    z0 = _controller_state0(model, x0, alpha, nz, side, u_open, records)
    y0 = np.concatenate([x0[:14], z0, x0[14:]])  # the lag states after the loops' (loop.LAG0)
    cb = empty
    if ssc is not None:
        lead = cblock.probe_lead(model.aircraft, float(np.linalg.norm(x0[7:10])))
        cb = cblock.pack(ssc, model.aircraft, model.payload, lead, y0.size)
    cfg = (u_open, pack(model.aircraft, alpha, nz), records, gdt, float(tail_delay),
           model.arrays.rhs_args(), model.damping, model.aerodynamics, model.locked,
           int(model.thrust_cancels_drag), model.payload, model.g,
           pack_lateral(model.aircraft, side, roll), fw, sp, sched, cb,
           cblock.scratch(cb))  # fmt: skip
    if ssc is not None:
        y0 = block_state0(cfg, y0)
        check_block_stability(cfg, y0, ssc.name)
    ev = (end or EndConditions()).pack(model, x0)
    return Prepared(dt, n_steps, y0, cfg, ev, max_steps)


def block_state0(cfg, y0) -> np.ndarray:
    """y0 with the block's states appended: actuators at the commands the controller gives at
    the start with its own states at 0 (at rest), the sensors at their measurements."""
    cb = cfg[16]
    n, m, p, off, nb = cblock.counts(cb)
    y = np.concatenate([y0, np.zeros(nb)])
    dy = np.empty(y.size)
    scratch = (np.empty(loop.N_CTRL), np.zeros(N_DIAG), np.empty(len(OUTPUTS)))
    for _ in range(3):  # commands (through the actuators' positions, then the sensors) settle
        code = loop.augmented_rhs(0.0, y, cfg, dy, *scratch)
        if code != 0:
            raise ValueError("the initial state cannot be flown with the controller block")
        bw = cfg[17]
        sensors = off + cblock.STATES_PER_COMMAND * p
        y[sensors:sensors + m] = bw[3:3 + m]  # the raw measurements
        work = bw[3 + m:]
        for c in range(p):  # position: the saturated command, rate 0
            u_c = work[n + m + n + c]
            u_s = u_c + work[2 * (n + m) + p + c]
            y[off + cblock.STATES_PER_COMMAND * c] = u_s
            y[off + cblock.STATES_PER_COMMAND * c + 1] = 0.0
    return y


#: Largest growth rate (1/s) of the linearised closed loop at the start that a controller may
#: leave: a time to double of 55 s, the least that MIL-F-8785C (sec. 3.2.1.2, Level 3) accepts
#: for the slowest (phugoid) mode; a zero-g arc lasts 10-20 s. It also tolerates the numerical
#: Jacobian's noise and the altitude mode of the ISA density gradient.
UNSTABLE_RATE = math.log(2.0) / 55.0


def closed_loop_jacobian(cfg, y0, t: float = 0.0) -> np.ndarray:
    """d y'/d y of the compiled closed loop at (t, y0) by central differences
    (:func:`freewing.simulation.loop.jacobian`): the linearisation of exactly what flies,
    sensors, actuators and controllers included."""
    J = np.empty((y0.size, y0.size))
    loop.jacobian(t, np.ascontiguousarray(y0, dtype=np.float64), cfg, J)
    return J


def check_block_stability(cfg, y0, name: str = "controller") -> np.ndarray:
    """The eigenvalues of :func:`closed_loop_jacobian` at the start in calm air (the gust record
    dropped) with the flight path levelled (theta = atan2(w, u), phi = 0: the start's
    airspeed, incidence, rates and wing; the frozen-time Jacobian of a climbing or diving
    reduced-g path carries the path's own divergence g sin(gamma) / V, which no controller of
    n_z removes); raises :class:`~freewing.control.ControllerUnstableError` naming the
    controller and the worst eigenvalue if one grows faster than :data:`UNSTABLE_RATE`."""
    from ..control.statespace import ControllerUnstableError

    calm = list(cfg)  # the run's mutable arrays copied, the gust record dropped
    for i in (0, 1, 15, 17):
        calm[i] = cfg[i].copy()
    calm[2] = np.zeros((0, 3))
    calm = tuple(calm)
    level = y0.copy()
    level[3], level[4] = 0.0, math.atan2(y0[9], y0[7])
    J = closed_loop_jacobian(calm, level)
    if not np.all(np.isfinite(J)):
        raise ControllerUnstableError(f"controller {name!r}: the closed loop cannot be "
                                      f"linearised at the start (non-finite derivatives)")
    lam = np.linalg.eigvals(J)
    worst = lam[np.argmax(lam.real)]
    if worst.real > UNSTABLE_RATE:
        raise ControllerUnstableError(
            f"controller {name!r}: the closed loop is unstable at the start (linear check): "
            f"eigenvalue {worst.real:.4g} {worst.imag:+.4g}j 1/s > {UNSTABLE_RATE:.3g} 1/s; "
            f"nothing flown")
    return lam


def rk4_reason(kept, reason, n_steps, max_steps):
    """The end reason of an RK4 run cut to its step budget."""
    return loop.BUDGET if reason == 0 and n_steps > max_steps else reason


def core_states(cfg, n: int) -> int:
    """The augmented states before the controller block's (n without a block)."""
    cb = cfg[16]
    return int(cb[cblock.H["offset"]]) if len(cb) else n


def make_result(T, Y, D, C, Out, reason, ev, method, dt, stats,
                run: Prepared | None = None, stability: bool = True) -> SimulationResult:
    """A :class:`SimulationResult` of the kept samples (arrays are used, not copied); with the
    :class:`Prepared` ``run``, a controller block's states are split from the plant's
    (:func:`core_states`) and, unless ``stability`` is False (a campaign's runs, which share
    their start and report none), its :attr:`~SimulationResult.stability` is assessed
    (:func:`freewing.simulation.stability.assess`)."""
    core = Y.shape[1] if run is None else core_states(run.cfg, len(run.y0))
    if len(T) == 0:
        why = ("its airspeed is zero (the aerodynamic model needs V > 0)"
               if reason == loop.AIRSPEED else "it gives non-finite derivatives or outputs")
        raise ValueError(f"the initial state cannot be flown: {why}")
    return SimulationResult(
        time=T, states=Y[:, :14], controller_states=Y[:, 14:loop.LAG0], state_derivatives=D,
        controls=dict(zip(CONTROL_NAMES, C.T, strict=True)),
        outputs=dict(zip(OUTPUTS, Out.T, strict=True)), end_reason=REASONS[reason],
        end_message=describe(reason, float(T[-1]), Y[-1], ev), method=method, dt=dt,
        steps={"accepted": int(stats[0]), "rejected": int(stats[1]),
               "evaluations": int(stats[2])},
        lag_states=Y[:, loop.LAG0:core] if core > loop.LAG0 else None,
        block_states=Y[:, core:] if Y.shape[1] > core else None,
        stability=None if run is None or not stability else assess(
            run.y0, run.cfg, reason, float(T[-1]), run.dt * run.n_steps),
    )  # fmt: skip


def _tolerances(rtol, atol, n=loop.N_AUG):
    """(rtol, atol (n,)) of a "dopri5" run of n augmented states, checked."""
    rt = DEFAULT_RTOL if rtol is None else float(rtol)
    if not (math.isfinite(rt) and 1e-14 <= rt <= 0.1):
        raise ValueError(f"rtol must be finite within 1e-14..0.1, got {rtol!r}")
    at = np.asarray(rt if atol is None else atol, dtype=float)
    if at.ndim == 1 and at.size == loop.N_AUG < n:  # the loops' states; the block's at rtol
        at = np.concatenate([at, np.full(n - at.size, rt)])
    try:
        at = np.array(np.broadcast_to(at, (n,)))
    except ValueError:
        raise ValueError(f"atol must be a scalar or ({n},), got shape {at.shape}") from None
    if not (np.all(np.isfinite(at)) and np.all(at > 0.0)):
        raise ValueError(f"atol must be finite and > 0 (scalar or ({n},)), got "
                         f"{atol!r}")  # fmt: skip
    return rt, at


def _buffers(n, width=loop.N_AUG):
    """(T, Y, D, C, Out) sample arrays for n samples of ``width`` augmented states."""
    return (np.empty(n), np.empty((n, width)), np.empty((n, 14)),
            np.empty((n, loop.N_C)), np.empty((n, len(OUTPUTS))))  # fmt: skip


_KINDS = (AlphaController, NzController, SideForceController, WingsLevelController,
          StateSpaceController)


def _split(controllers):
    """(alpha, n_z, side-force, wings-level, state-space) controllers, None where not given
    (a path is read as a state-space controller file)."""
    found = dict.fromkeys(_KINDS)
    for c in controllers:
        if isinstance(c, str | Path):
            c = StateSpaceController.from_file(c)
        if type(c) not in found or found[type(c)] is not None:
            raise TypeError(f"controllers: expected at most one each of "
                            f"{', '.join(k.__name__ for k in _KINDS)}, got {c!r}")  # fmt: skip
        found[type(c)] = c
    return tuple(found.values())


def _check_channels(model, ssc, alpha, nz, side, roll) -> None:
    """A state-space controller must be for this aircraft and reading and command no channel a
    paper loop flies (ControllerError)."""
    if ssc is None:
        return
    ssc.check_aircraft(model.aircraft, getattr(model, "aero_model", "quasi-steady"))
    taken = {"elevator": alpha, "hinge_moment": nz, "rudder": side, "aileron": roll}
    both = [c for c in ssc.commands if taken.get(c) is not None]
    if both:
        raise ControllerError(f"controller {ssc.name!r} commands {both}, which a paper loop "
                              f"given with it also flies: give one of them")  # fmt: skip
    if not model.aerodynamics:
        raise ControllerError(f"controller {ssc.name!r} needs the aerodynamic model (its air "
                              f"data and actuators act through it)")  # fmt: skip


def _gust_record(gust, seed, gdt, t_final, x0):
    """(records (k, 3) NED m/s, spacing s)."""
    if not (math.isfinite(gdt) and gdt > 0.0):
        raise ValueError(f"gust_dt must be finite and > 0, got {gdt!r}")
    if gust is None:
        return np.zeros((0, 3)), gdt
    if isinstance(gust, Dryden):
        if seed is None:
            raise ValueError("a Dryden gust needs a seed (int or numpy.random.Generator)")
        return dryden_ned(gust.sample(t_final, gdt, seed), x0[5]), gdt
    rec = np.ascontiguousarray(gust, dtype=np.float64)
    if rec.ndim != 2 or rec.shape[1] != 3 or len(rec) == 0 or not np.all(np.isfinite(rec)):
        raise ValueError(f"gust must be a finite (n, 3) array of NED m/s, got shape {rec.shape}")
    return rec, gdt


def dryden_ned(uvw, psi: float) -> np.ndarray:
    """A Dryden record (n, 3) (u along the heading psi (rad), v to its right, w down) in NED
    axes, C-contiguous: the record :func:`simulate` flies for ``gust=Dryden(...)``."""
    c, s = math.cos(psi), math.sin(psi)
    ned = np.column_stack([c * uvw[:, 0] - s * uvw[:, 1], s * uvw[:, 0] + c * uvw[:, 1],
                           uvw[:, 2]])  # fmt: skip
    return np.ascontiguousarray(ned)


def _controller_state0(model, x0, alpha, nz, side, u_open, records):
    """Initial controller states (:data:`freewing.simulation.loop.AUGMENTED_CONTROLLER_STATES`):
    the integrators at their ``integrator0`` (else 0), the servos at the held elevator,
    rudder and aileron, the n_z and n_y sensors at the sensors' ``sensor0`` or the value at
    x0 with the held inputs and the first gust sample."""
    z0 = np.zeros(loop.N_AUG - 14)
    z0[1] = u_open[0]
    z0[loop.LATERAL0 - 14 + 2] = u_open[10]
    z0[loop.LATERAL0 - 14 + 3] = u_open[9]
    if alpha is not None:
        z0[0] = alpha.integrator0
    if nz is not None:
        z0[3] = nz.integrator0
    if (nz is not None and nz.sensor0 is None) or side is not None:
        wind = u_open[3:9] + (np.tile(records[0], 2) if len(records) else 0.0)
        held = Inputs(elevator=u_open[0], thrust=u_open[1], hinge_moment=u_open[2],
                      gust=tuple(wind[:3]), gust_tail=tuple(wind[3:]), aileron=u_open[9],
                      rudder=u_open[10])  # fmt: skip
        out0 = model.evaluate(x0, held)[1]
        z0[2] = out0["n_z"] if nz is not None and nz.sensor0 is None else z0[2]
        z0[loop.LATERAL0 - 14] = out0["n_y"]
    if nz is not None and nz.sensor0 is not None:
        z0[2] = nz.sensor0
    return z0


def _adaptive(cfg, ev, y0, t_final, dt, rtol, atol, max_steps, stats):
    """(T, Y, reason) of DOP853 on the grid k dt, ending at an event (located exactly) or
    after max_steps steps (12 evaluations each; a terminal event on the count)."""
    m = np.empty(loop.N_MARGINS)
    code = loop.augmented_rhs(0.0, y0, cfg, np.empty(len(y0)), np.empty(loop.N_CTRL),
                              np.zeros(N_DIAG), np.empty(len(OUTPUTS)))  # fmt: skip
    if code != 0:  # not evaluable at all (the caller reports it)
        return np.zeros(0), np.zeros((0, len(y0))), code
    loop.margins_at(0.0, y0, cfg, ev, m)
    bad = np.flatnonzero(m <= 0.0)
    if len(bad):
        return np.zeros(1), y0[None, :], int(bad[0]) + 2

    count = [0]

    def rhs(t, y):
        count[0] += 1
        dy = np.empty(len(y0))
        loop.augmented_rhs(t, y, cfg, dy, np.empty(loop.N_CTRL), np.zeros(N_DIAG),
                           np.empty(len(OUTPUTS)))
        return dy

    last = {}  # the six event functions are called in turn at the same (t, y)

    def event(i):
        def f(t, y):
            key = (t, y.tobytes())
            if last.get("key") != key:
                loop.margins_at(t, y, cfg, ev, m)
                last["key"] = key
            return m[i]

        f.terminal, f.direction = True, -1
        return f

    spent = {"t_ok": 0.0, "t_end": None}

    def budget(t, y):
        """+ while evaluations remain; once spent, t_end - t with t_end halfway between the
        last time seen within the budget and the first beyond (a sign change to locate)."""
        if spent["t_end"] is None:
            if count[0] <= 12 * max_steps:
                spent["t_ok"] = t
                return 1.0
            spent["t_end"] = 0.5 * (spent["t_ok"] + t)
        return spent["t_end"] - t

    budget.terminal, budget.direction = True, -1
    sol = solve_ivp(rhs, (0.0, t_final), y0, method="DOP853", rtol=rtol, atol=atol,
                    dense_output=True,
                    events=[event(i) for i in range(loop.N_MARGINS)] + [budget])
    stats[:] = len(sol.t) - 1, 0, sol.nfev
    t_end = float(sol.t[-1])
    grid = dt * np.arange(math.floor(t_end / dt * (1 + 1e-12)) + 1)
    grid = grid[grid <= t_end]
    if t_end - grid[-1] > 1e-9 * dt:
        grid = np.append(grid, t_end)
    Y = np.ascontiguousarray(sol.sol(grid).T)
    if sol.status == 1:
        hit = next(i for i, te in enumerate(sol.t_events) if len(te))
        reason = hit + 2 if hit < loop.N_MARGINS else loop.BUDGET
    elif sol.status == 0:
        reason = 0
    else:
        reason = loop.NONFINITE
    return grid, Y, reason
