"""A stepping simulator: the free-wing model advanced one interval at a time by an outside
caller (an autopilot in the loop, a visualiser, a hardware rig), with the sensors an autopilot
reads.

``fw.Stepper(model, start)`` starts from a trim (:class:`freewing.TrimResult`: its state, and its
controls as the held commands) or from any state (14,); ``step(dt, controls)`` advances by dt
(s) with the commands held over the interval (a zero-order hold, as a servo output between two
autopilot frames) and returns a :class:`StepSample`: state, IMU specific force and rates at the
IMU's mounting point, air data at the air-data point, position, velocity and attitude. The
commands are the five of :data:`freewing.simulation.CONTROL_NAMES` (elevator rad, thrust N, hinge
moment N m, aileron rad, rudder rad), clipped to the aircraft's limits like an actuator.

Underneath is the compiled model (:func:`freewing.core.rhs.free_wing_rhs`) and a compiled
classical RK4 (:func:`freewing.simulation.stepper_kernel.step_kernel`, the scheme of
``fw.simulate(..., method="rk4")``): one call per step, no Python per stage; an interval longer
than ``max_step`` is split into equal substeps. Optional Dryden turbulence
(:class:`freewing.Dryden`) is drawn as the run goes, exactly discretised
(:meth:`freewing.Dryden.kernel_arrays`), the tail seeing it ``tail_delay`` later and the air-data
probe ``lead`` earlier than the wing (frozen field, Taylor's hypothesis). ``pace`` holds the
steps to real time (or a multiple of it) and counts the overruns.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..environment.turbulence import Dryden
from ..errors import ConfigError, FreewingError
from ..model import FreeWing
from . import stepper_kernel as sk
from .events import REASONS
from .result import CONTROL_NAMES

#: Gust samples drawn per refill of the running Dryden record.
_GUST_CHUNK = 2048


class StepperError(FreewingError):
    """The model cannot be stepped on (it left the atmosphere model's range, lost its airspeed
    or diverged); the stepper keeps its last good state."""


class StepSample:
    """One sample of a :class:`Stepper` (a copy; every value SI, radians).

    ``time`` s; ``state`` (14,) :data:`freewing.STATE_NAMES`; ``position`` NED (m) of the
    fuselage cg; ``velocity`` NED (m/s); ``euler`` (phi, theta, psi); ``quaternion`` (w, x, y,
    z), body to NED; ``euler_rates`` (rad/s); ``gyro`` (p, q, r) rad/s, fuselage axes;
    ``accel`` the specific force at the IMU (m/s^2, fuselage axes: (0, 0, -g) at rest, level);
    ``airspeed``, ``alpha``, ``beta`` at the air-data point; ``air_velocity`` (fuselage axes) of
    that point relative to the air; ``wind`` NED at the wing (m/s); ``theta_w`` (hinge angle) and
    ``s`` (hinge rate); ``controls``: the applied commands after saturation, by name;
    ``saturated``: a command was clipped; ``outputs``: :data:`freewing.core.rhs.OUTPUTS` (the
    payload's n_x, n_y, n_z in g, the fuselage's own alpha, ...); ``vector``: all of it, laid
    out as :mod:`freewing.simulation.stepper_kernel`.
    """

    __slots__ = ("vector",)

    def __init__(self, vector: np.ndarray):
        self.vector = vector

    def _part(self, start, n):
        return self.vector[start:start + n]

    time = property(lambda self: float(self.vector[sk.TIME]))
    state = property(lambda self: self._part(sk.STATE, 14))
    position = property(lambda self: self._part(sk.STATE, 3))
    euler = property(lambda self: self._part(sk.STATE + 3, 3))
    theta_w = property(lambda self: float(self.vector[sk.STATE + 6]))
    s = property(lambda self: float(self.vector[sk.STATE + 13]))
    gyro = property(lambda self: self._part(sk.STATE + 10, 3))
    velocity = property(lambda self: self._part(sk.RATES, 3))
    euler_rates = property(lambda self: self._part(sk.RATES + 3, 3))
    accel = property(lambda self: self._part(sk.ACCEL, 3))
    quaternion = property(lambda self: self._part(sk.QUATERNION, 4))
    air_velocity = property(lambda self: self._part(sk.AIR_BODY, 3))
    airspeed = property(lambda self: float(self.vector[sk.AIRSPEED_I]))
    alpha = property(lambda self: float(self.vector[sk.ALPHA_I]))
    beta = property(lambda self: float(self.vector[sk.BETA_I]))
    wind = property(lambda self: self._part(sk.WIND, 3))
    saturated = property(lambda self: bool(self.vector[sk.SATURATED]))

    @property
    def controls(self) -> dict:
        return dict(zip(CONTROL_NAMES, self._part(sk.CONTROLS, 5).tolist(), strict=True))

    @property
    def outputs(self) -> dict:
        from ..core.rhs import OUTPUTS

        return dict(zip(OUTPUTS, self._part(sk.OUTPUTS, len(OUTPUTS)).tolist(), strict=True))


class Stepper:
    """Step the free-wing model from outside (module docstring).

    model: a :class:`freewing.FreeWing` (any variant: locked wing, payload point, ...) or a
    :class:`freewing.Aircraft` (then ``FreeWing(aircraft)``). start: a :class:`freewing.
    TrimResult` (its state; its controls are the initial commands) or a state (14,).
    controls: the initial commands (a mapping by name or 5 values in :data:`CONTROL_NAMES`
    order; default the trim's, or zero for a plain state). dt: the default step (s);
    max_step: longest RK4 substep (s), longer intervals are split. gust: None or a
    :class:`freewing.Dryden` (needs ``seed``), its u along the initial heading; wind: held NED
    wind (m/s). imu_position, air_data_position: mounting points (m, fuselage axes from the
    fuselage cg); default ``aircraft.sensors.accelerometer.position`` / ``air_data.position``
    where the aircraft file has them, else the model's payload point and the fuselage cg.
    tail_delay (s): default the wing-to-tail arm over the initial airspeed (as
    :func:`freewing.simulate`). pace: None (as fast as possible) or a factor: step k waits until
    the wall clock has run k dt / pace since the first step (1.0 = real time); a step that finds
    itself later than one step behind counts as an overrun (:attr:`overruns`, :attr:`max_lag`).
    """

    def __init__(self, model, start, *, controls=None, dt: float = 1.0 / 400.0,
                 max_step: float = 1.0 / 400.0, gust: Dryden | None = None, seed=None,
                 wind=(0.0, 0.0, 0.0), imu_position=None, air_data_position=None,
                 tail_delay: float | None = None, pace: float | None = None):
        self.model = model if isinstance(model, FreeWing) else FreeWing(model)
        m = self.model
        if getattr(m, "n_states", 14) != 14:
            raise ConfigError(f"Stepper: the model has {m.n_states} states (aero_model "
                              f"{getattr(m, 'aero_model', '?')!r}); the stepper flies the 14 "
                              f"plant states of the quasi-steady reading so far")  # fmt: skip
        trim_inputs = getattr(start, "inputs", None)
        self.x0 = m.state(getattr(start, "state", start))
        self.dt = _positive("dt", dt)
        self.max_step = _positive("max_step", max_step)
        self._cmd0 = np.zeros(5)
        if trim_inputs is not None:
            self._cmd0[:] = [getattr(trim_inputs, n) for n in CONTROL_NAMES]
        if controls is not None:
            self._cmd0[:] = self._commands(controls, self._cmd0)
        self.lo, self.hi = command_limits(m.aircraft)
        self.wind = _vector("wind", wind, 3)
        self._mounts = np.concatenate([
            _vector("imu_position", _mount(m, imu_position, "accelerometer", m.payload), 3),
            _vector("air_data_position", _mount(m, air_data_position, "air_data", (0, 0, 0)),
                    3)])  # fmt: skip
        v0 = float(np.linalg.norm(self.x0[7:10]))
        arm = m.arrays.ap[AERO_INDEX["downwash_arm"]] if m.aerodynamics else 0.0
        self.tail_delay = (arm / v0 if v0 > 0.0 else 0.0) if tail_delay is None else float(
            tail_delay)  # fmt: skip
        hinge_x = float(m.aircraft.hinge.position[0])
        self.lead = max(self._mounts[3] - hinge_x, 0.0) / v0 if v0 > 0.0 else 0.0
        self.gust, self._seed = gust, seed
        if gust is not None and seed is None:
            raise ConfigError("Stepper: a Dryden gust needs a seed (int or numpy Generator)")
        self.pace = None if pace is None else _positive("pace", pace)
        self._plant = sk.pack_plant(m.arrays.rhs_args())
        par = np.zeros(sk.N_PAR)
        par[[sk.P_DAMPING, sk.P_AERO, sk.P_LOCKED, sk.P_LAW, sk.P_G]] = (
            m.damping, m.aerodynamics, m.locked, int(m.thrust_cancels_drag), m.g)
        par[sk.P_PAYLOAD:sk.P_PAYLOAD + 3] = m.payload
        par[sk.P_LO:sk.P_LO + 5], par[sk.P_HI:sk.P_HI + 5] = self.lo, self.hi
        par[sk.P_BASE:sk.P_BASE + 6] = np.tile(self.wind, 2)
        par[sk.P_MOUNTS:sk.P_MOUNTS + 6] = self._mounts
        par[sk.P_DELAY], par[sk.P_LEAD] = self.tail_delay, self.lead
        self._par = par
        self.reset()

    # ------------------------------------------------------------------ state and commands
    def reset(self, state=None) -> StepSample:
        """Back to the start (or to ``state`` (14,)) at time 0 with the initial commands, a new
        turbulence record again (the same seed); returns the sample there."""
        self.x = self.x0.copy() if state is None else self.model.state(state)
        self.t = 0.0
        self.cmd = self._cmd0.copy()
        self.overruns = 0
        self.max_lag = 0.0
        self._wall0 = None
        self._steps = 0
        self._gust_setup()
        self._out = np.empty(sk.N_SAMPLE)
        return self.sample()

    def _commands(self, controls, held):
        """The commands (5,) of ``controls`` (mapping by name, or 5 values), the others held."""
        if isinstance(controls, Mapping):
            cmd = held.copy()
            for name, value in controls.items():
                try:
                    cmd[CONTROL_NAMES.index(name)] = value
                except ValueError:
                    raise ConfigError(f"Stepper controls: unknown {name!r}; expected some of "
                                      f"{', '.join(CONTROL_NAMES)}") from None
        else:
            cmd = np.asarray(controls, dtype=np.float64)
            if cmd.shape != (5,):
                raise ConfigError(f"Stepper controls: 5 values in order {CONTROL_NAMES}, got "
                                  f"shape {cmd.shape}")  # fmt: skip
        if not np.all(np.isfinite(cmd)):
            raise ConfigError(f"Stepper controls must be finite, got {cmd.tolist()}")
        return cmd

    # ------------------------------------------------------------------------- stepping
    def step(self, dt: float | None = None, controls=None) -> StepSample:
        """Advance by dt (s; default :attr:`dt`) with ``controls`` held (None: the last
        commands; a mapping changes some, 5 values all) and return the sample at the end.
        Raises :class:`StepperError` (state kept) if the model cannot go on."""
        dt = self.dt if dt is None else dt
        if not 0.0 < dt <= 10.0:
            raise ConfigError(f"Stepper.step: dt must be in (0, 10] s, got {dt!r}")
        if controls is not None:
            if type(controls) is np.ndarray and controls.shape == (5,):
                self.cmd[:] = controls  # the fast path (the kernel rejects non-finite values)
            else:
                self.cmd = self._commands(controls, self.cmd)
        if self._gust_end < self.t + dt + self.lead:
            self._extend_gust(self.t + dt + self.lead)
        n_sub = max(1, math.ceil(dt / self.max_step - 1e-9))
        if self.pace is not None:
            self._wait(dt)
        out = self._out
        r = sk.step_kernel(self.x, self.cmd, self.t, dt, n_sub, self._plant, self._par,
                           self._rec, out)  # fmt: skip
        if r != 0:
            if r == sk.BAD_COMMAND:
                raise ConfigError(f"Stepper controls must be finite, got {self.cmd.tolist()}")
            raise StepperError(f"Stepper: the model cannot be stepped on from t = {self.t:.4f} s "
                               f"({REASONS[r]}); state kept")  # fmt: skip
        self.t = out[sk.TIME]
        self._steps += 1
        return StepSample(out.copy())

    def sample(self) -> StepSample:
        """The sample at the current state and commands, without advancing."""
        x = self.x.copy()
        r = sk.step_kernel(x, self.cmd, self.t, 0.0, 0, self._plant, self._par, self._rec,
                           self._out)  # fmt: skip
        if r != 0:
            raise StepperError(f"Stepper: the state cannot be evaluated ({REASONS[r]})")
        return StepSample(self._out.copy())

    def _wait(self, dt):
        """Pacing: hold step k until k dt / pace of wall time has run; count overruns."""
        now = time.perf_counter()
        if self._wall0 is None:
            self._wall0 = now - self.t / self.pace
        due = self._wall0 + (self.t + dt) / self.pace
        lag = now - due
        if lag > 0.0:
            self.max_lag = max(self.max_lag, lag)
            if lag > dt / self.pace:
                self.overruns += 1
        elif -lag > 2e-4:
            time.sleep(-lag)

    # --------------------------------------------------------------------------- gusts
    def _gust_setup(self):
        """An empty record (no gust) or the first chunk of the running Dryden record."""
        self._gdt = self._par[sk.P_GDT] = self.max_step
        self._t_rec = self._par[sk.P_TREC] = 0.0
        self._rec = np.zeros((0, 3))
        self._gust_end = math.inf
        if self.gust is None:
            return
        self._rng = np.random.default_rng(self._seed)
        self._kernel = self.gust.kernel_arrays(self._gdt)
        nx = self._kernel.Ad.shape[0]
        self._gstate = self._kernel.P_chol @ self._rng.standard_normal(nx)  # stationary start
        c, s = math.cos(self.x[5]), math.sin(self.x[5])
        self._heading = (c, s)
        first = np.empty((1, 3))
        uvw = self._kernel.C @ self._gstate
        first[0] = (c * uvw[0] - s * uvw[1], s * uvw[0] + c * uvw[1], uvw[2])
        self._rec = first
        self._gust_end = 0.0
        self._extend_gust(self.lead + self.dt)

    def _extend_gust(self, t_needed):
        """Draw samples until the record reaches t_needed, keeping what the tail still needs."""
        keep_from = self.t - self.tail_delay - 2.0 * self._gdt
        drop = max(0, min(int((keep_from - self._t_rec) / self._gdt), len(self._rec) - 2))
        n_new = max(_GUST_CHUNK, math.ceil((t_needed - self._gust_end) / self._gdt) + 1)
        k = self._kernel
        new = np.empty((n_new, 3))
        sk.extend_gust(self._gstate, k.Ad, k.Q_chol, k.C,
                       self._rng.standard_normal((n_new, k.Ad.shape[0])), *self._heading, new)
        self._rec = np.ascontiguousarray(np.concatenate([self._rec[drop:], new]))
        self._t_rec += drop * self._gdt
        self._par[sk.P_TREC] = self._t_rec
        self._gust_end = self._t_rec + (len(self._rec) - 1) * self._gdt

    def __repr__(self):
        return (f"Stepper(t={self.t:.4f} s, dt={self.dt:g} s, max_step={self.max_step:g} s, "
                f"gust={self.gust!r}, pace={self.pace})")


def command_limits(aircraft) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (5,) of the commands (:data:`CONTROL_NAMES`): the aircraft's elevator, aileron and
    rudder deflection limits (rad), thrust 0..max_thrust (N), hinge moment +-limit (N m)."""
    lim = aircraft.limits
    e, a, r = (np.radians(getattr(lim, k)) for k in ("elevator_deg", "aileron_deg",
                                                      "rudder_deg"))  # fmt: skip
    m, tmax = lim.hinge_moment, aircraft.propulsion.max_thrust
    return (np.array([e[0], 0.0, -m, a[0], r[0]]), np.array([e[1], tmax, m, a[1], r[1]]))


def _mount(model, given, sensor, default):
    """A sensor's mounting point: given, else the aircraft file's sensors section, else default."""
    if given is not None:
        return given
    section = getattr(getattr(model.aircraft, "sensors", None), sensor, None)
    return getattr(section, "position", default)


def _positive(name, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if not (math.isfinite(v) and v > 0.0):
        raise ConfigError(f"Stepper {name} must be a finite number > 0, got {value!r}")
    return v


def _vector(name, value, n) -> np.ndarray:
    try:
        v = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        v = np.full(1, np.nan)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ConfigError(f"Stepper {name} must be {n} finite numbers, got {value!r}")
    return v


__all__ = ["StepSample", "Stepper", "StepperError", "command_limits"]
