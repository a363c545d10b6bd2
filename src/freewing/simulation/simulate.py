"""Nonlinear closed-loop simulation of the free-wing aircraft (paper sec. IV.B and C).

One ODE: the 14 plant states and the 4 controller states (:mod:`freewing.control`),
integrated either by

- ``method="rk4"`` (default): classical fixed-step RK4, the whole loop compiled
  (:func:`freewing.simulation.loop.rk4_run`, no Python per step), or
- ``method="adaptive"``: the reference, scipy's DOP853 (rtol 1e-10, atol 1e-12) over the same
  compiled right-hand side, events located exactly, output on the same time grid.

Default step :data:`DEFAULT_DT` = 1/800 s, measured: the fastest dynamics of the paper's
closed loops on the reference aircraft are the elevator servo (1/0.005 s = 200 1/s), the n_z
sensor lag (~59 1/s) and the wing mode (~38 rad/s with the x20 hinge damping). At 1/800 s the
RK4 run agrees with the adaptive one to < 5e-7 of each signal's peak (every state, controller
state, control and output) on the six paper scenarios, the worst being the elevator; 1/400 s
gives 5e-6, which misses the 1e-6 target (tests/test_simulation.py). Uncontrolled runs would
meet it at 1/400 s (8e-7).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..aerodynamics.parameters import AERO_INDEX
from ..control.controllers import CONTROLLER_STATES, AlphaController, NzController, pack
from ..core.aero import N_DIAG
from ..core.rhs import OUTPUTS
from ..environment.atmosphere import ISA_CORE_MAX_ALTITUDE, ISA_CORE_MIN_ALTITUDE
from ..environment.turbulence import Dryden
from ..model import FreeWing, Inputs, check_lateral_limits
from . import loop
from .events import REASONS, EndConditions, describe
from .result import CONTROL_NAMES, SimulationResult

DEFAULT_DT = 1.0 / 800.0


def simulate(
    model: FreeWing,
    x0,
    t_final: float,
    dt: float = DEFAULT_DT,
    controllers=(),
    inputs: Inputs | None = None,
    gust=None,
    seed=None,
    gust_dt: float | None = None,
    tail_delay: float | None = None,
    method: str = "rk4",
    end: EndConditions | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> SimulationResult:
    """Fly ``model`` from state ``x0`` (14,) for ``t_final`` s.

    controllers: any of an :class:`~freewing.control.AlphaController` and an
    :class:`~freewing.control.NzController`. inputs: the held open-loop controls, which are
    also the trim elevator and the feed-forward hinge moment of the controllers (None = all
    zero); its gust fields are a held wind. With ``FreeWing(..., thrust_cancels_drag=True)``
    the thrust input is ignored and thrust cancels drag at every instant.

    gust: None; an (n, 3) array of NED wind samples (m/s) at spacing ``gust_dt`` (default dt)
    from t = 0, linearly interpolated and held outside; or a
    :class:`~freewing.environment.Dryden` with ``seed``, sampled exactly
    (:meth:`Dryden.sample`), its u along the initial heading, v to the right of it, w down.
    The tailplane and fin see the gust delayed by ``tail_delay`` s, default
    the wing-to-tail arm (aerodynamic parameter ``downwash_arm``) over the initial airspeed
    |(u, v, w)(x0)|, the trim airspeed when x0 is a trim (frozen field, Taylor's hypothesis).

    dt: output spacing and RK4 step (s); the step is shortened to t_final / ceil(t_final/dt)
    so that the run ends at t_final. end: :class:`EndConditions` (None = defaults). Returns a
    :class:`SimulationResult`.
    """
    if method not in ("rk4", "adaptive"):
        raise ValueError(f"method must be 'rk4' or 'adaptive', got {method!r}")
    if not (math.isfinite(t_final) and t_final > 0.0 and math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"t_final and dt must be finite and > 0, got {t_final!r}, {dt!r}")
    n_steps = max(1, math.ceil(t_final / dt - 1e-9))
    dt = t_final / n_steps
    x0 = model.state(x0)
    if not (np.all(np.isfinite(x0)) and ISA_CORE_MIN_ALTITUDE <= -x0[2] <= ISA_CORE_MAX_ALTITUDE):
        raise ValueError(f"x0 must be finite with altitude -z in {ISA_CORE_MIN_ALTITUDE:g}.."
                         f"{ISA_CORE_MAX_ALTITUDE:g} m, got {x0.tolist()}")  # fmt: skip
    alpha, nz = _split(controllers)
    u_open = (inputs or Inputs()).as_array()
    check_lateral_limits(model.aircraft, inputs or Inputs())
    records, gdt = _gust_record(gust, seed, dt if gust_dt is None else gust_dt, t_final, x0)
    if tail_delay is None:
        arm = model.arrays.ap[AERO_INDEX["downwash_arm"]] if model.aerodynamics else 0.0
        v0 = float(np.linalg.norm(x0[7:10]))
        tail_delay = arm / v0 if v0 > 0.0 else 0.0
    cfg = (u_open, pack(model.aircraft, alpha, nz), records, gdt, float(tail_delay),
           model.arrays.rhs_args(), model.damping, model.aerodynamics, model.locked,
           int(model.thrust_cancels_drag), model.payload, model.g)  # fmt: skip
    y0 = np.concatenate([x0, _controller_state0(model, x0, alpha, nz, u_open, records)])
    ev = (end or EndConditions()).pack(model, x0)
    if method == "rk4":
        T, Y, D, C, Out = _buffers(n_steps + 1)
        kept, reason = loop.rk4_run(y0, dt, n_steps, cfg, ev, T, Y, D, C, Out)
        T, Y, D, C, Out = T[:kept], Y[:kept], D[:kept], C[:kept], Out[:kept]
    else:
        T, Y, reason = _adaptive(cfg, ev, y0, t_final, dt, rtol, atol)
        _, _, D, C, Out = _buffers(len(T))
        loop.evaluate_samples(T, Y, cfg, D, C, Out)
    if len(T) == 0:
        raise ValueError("the initial state gives non-finite derivatives or outputs")
    return SimulationResult(
        time=T, states=Y[:, :14], controller_states=Y[:, 14:], state_derivatives=D,
        controls=dict(zip(CONTROL_NAMES, C.T, strict=True)),
        outputs=dict(zip(OUTPUTS, Out.T, strict=True)), end_reason=REASONS[reason],
        end_message=describe(reason, float(T[-1]), Y[-1], ev), method=method, dt=dt,
    )  # fmt: skip


def _buffers(n):
    """(T, Y, D, C, Out) sample arrays for n samples."""
    return (np.empty(n), np.empty((n, loop.N_AUG)), np.empty((n, 14)), np.empty((n, 3)),
            np.empty((n, len(OUTPUTS))))  # fmt: skip


def _split(controllers):
    alpha = nz = None
    for c in controllers:
        if isinstance(c, AlphaController) and alpha is None:
            alpha = c
        elif isinstance(c, NzController) and nz is None:
            nz = c
        else:
            raise TypeError(f"controllers: expected at most one AlphaController and one "
                            f"NzController, got {c!r}")  # fmt: skip
    return alpha, nz


def _gust_record(gust, seed, gdt, t_final, x0):
    """(records (k, 3) NED m/s, spacing s)."""
    if not (math.isfinite(gdt) and gdt > 0.0):
        raise ValueError(f"gust_dt must be finite and > 0, got {gdt!r}")
    if gust is None:
        return np.zeros((0, 3)), gdt
    if isinstance(gust, Dryden):
        if seed is None:
            raise ValueError("a Dryden gust needs a seed (int or numpy.random.Generator)")
        uvw = gust.sample(t_final, gdt, seed)
        c, s = math.cos(x0[5]), math.sin(x0[5])
        ned = np.column_stack([c * uvw[:, 0] - s * uvw[:, 1], s * uvw[:, 0] + c * uvw[:, 1],
                               uvw[:, 2]])  # fmt: skip
        return np.ascontiguousarray(ned), gdt
    rec = np.ascontiguousarray(gust, dtype=np.float64)
    if rec.ndim != 2 or rec.shape[1] != 3 or len(rec) == 0 or not np.all(np.isfinite(rec)):
        raise ValueError(f"gust must be a finite (n, 3) array of NED m/s, got shape {rec.shape}")
    return rec, gdt


def _controller_state0(model, x0, alpha, nz, u_open, records):
    """Initial (alpha integral, servo = held elevator, n_z sensor, n_z integral)."""
    z0 = np.zeros(len(CONTROLLER_STATES))
    z0[1] = u_open[0]
    if alpha is not None:
        z0[0] = alpha.integrator0
    if nz is not None:
        z0[3] = nz.integrator0
        if nz.sensor0 is None:
            wind = u_open[3:9] + (np.tile(records[0], 2) if len(records) else 0.0)
            held = Inputs(elevator=u_open[0], thrust=u_open[1], hinge_moment=u_open[2],
                          gust=tuple(wind[:3]), gust_tail=tuple(wind[3:]), aileron=u_open[9],
                          rudder=u_open[10])  # fmt: skip
            z0[2] = model.evaluate(x0, held)[1]["n_z"]
        else:
            z0[2] = nz.sensor0
    return z0


def _adaptive(cfg, ev, y0, t_final, dt, rtol, atol):
    """(T, Y, reason) of DOP853 on the grid k dt, ending at an event (located exactly)."""
    m = np.empty(loop.N_MARGINS)
    loop.margins_at(0.0, y0, cfg, ev, m)
    bad = np.flatnonzero(m <= 0.0)
    if len(bad):
        return np.zeros(1), y0[None, :], int(bad[0]) + 2

    def rhs(t, y):
        dy = np.empty(loop.N_AUG)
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

    sol = solve_ivp(rhs, (0.0, t_final), y0, method="DOP853", rtol=rtol, atol=atol,
                    dense_output=True, events=[event(i) for i in range(loop.N_MARGINS)])
    t_end = float(sol.t[-1])
    grid = dt * np.arange(math.floor(t_end / dt * (1 + 1e-12)) + 1)
    grid = grid[grid <= t_end]
    if t_end - grid[-1] > 1e-9 * dt:
        grid = np.append(grid, t_end)
    Y = np.ascontiguousarray(sol.sol(grid).T)
    if sol.status == 1:
        reason = next(i + 2 for i, te in enumerate(sol.t_events) if len(te))
    elif sol.status == 0:
        reason = 0
    else:
        reason = loop.NONFINITE
    return grid, Y, reason
