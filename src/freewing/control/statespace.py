"""A general linear controller of any order, possibly gain-scheduled, as aircraft data: the
object that ``freewing control design`` writes (``controller.json``) and that every run of the
toolkit can fly in its compiled closed loop (:mod:`freewing.simulation.loop`).

The controller at one design point is the continuous-time system

    x_c' = A x_c + B (y_m - y_trim),    u_c = u_trim + C x_c + D (y_m - y_trim),

y_m the named measurements (:data:`MEASUREMENTS`, the order of B's columns), u_c the named
commands (:data:`COMMANDS`, the order of C's rows) sent to the actuators. Several design points
schedule it: they form a rectangular grid over airspeed (m/s) and the load-factor set-point
n_set (g), and the matrices and trims are interpolated bilinearly between the grid's nodes
(held beyond its edges), the classical gain-scheduling of linear designs at frozen operating
points (Rugh & Shamma, Automatica 36 (2000) 1401-1425, sec. 3). Interpolating the matrices
requires realisations consistent between the points (same state meaning), which is the
designer's duty (e.g. observer-based forms); :meth:`StateSpaceController.from_statespace`
keeps whatever realisation it is given.

A controller is tied to the aircraft it was designed for by the sha256 of that aircraft's data
(:meth:`freewing.config.Aircraft.content_hash`) and to an aerodynamic reading; flying it on
another aircraft or reading is refused (:class:`ControllerMismatchError`), as are unknown signal
names (:class:`ControllerSignalError`) and malformed files (:class:`ControllerFileError`).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import control
import numpy as np

from ..errors import ConfigError, FreewingError
from ..io import atomic_write_text, json_safe

#: What a controller may read (deviations from the design point's trim): load factors in g at
#: the accelerometer, body rates rad/s (gyro), attitude rad (INS), air-data alpha/beta rad at
#: the vane, airspeed m/s (pitot), wing incidence rad and rate rad/s (hinge encoder), and the
#: vertical gust at the air-data probe m/s (preview).
MEASUREMENTS: tuple[str, ...] = (
    "n_x", "n_y", "n_z", "p", "q", "r", "phi", "theta", "alpha", "beta", "airspeed", "theta_w",
    "s", "w_gust_probe",
)  # fmt: skip
#: What a controller may drive (deviations from trim): rad, N m, N, rad, rad.
COMMANDS: tuple[str, ...] = ("elevator", "hinge_moment", "thrust", "aileron", "rudder")
AERO_READINGS: tuple[str, ...] = ("quasi-steady", "unsteady")
FILE_FORMAT = "freewing-controller"
FILE_VERSION = 1


class ControllerError(ConfigError):
    """A controller that cannot be flown; the message names the field and value."""


class ControllerFileError(ControllerError):
    """A controller file that is not valid JSON or misses/mistypes a field."""


class ControllerSignalError(ControllerError):
    """A measurement or command name outside :data:`MEASUREMENTS` / :data:`COMMANDS`."""


class ControllerMismatchError(ControllerError):
    """A controller designed for another aircraft (fingerprint) or aerodynamic reading."""


class ControllerUnstableError(ControllerError):
    """The closed loop with this controller is unstable at the start (linear check)."""


def _matrix(name: str, value, shape: tuple[int, int]) -> np.ndarray:
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ControllerError(f"design point {name}: not a numeric matrix") from None
    if a.size == 0 and shape[0] * shape[1] == 0:
        a = a.reshape(shape)
    if a.ndim != 2 or a.shape != shape:
        raise ControllerError(f"design point {name}: shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        raise ControllerError(f"design point {name}: entries must be finite")
    a.setflags(write=False)
    return a


def _finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ControllerError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ControllerError(f"{name} must be finite, got {value!r}")
    return v


@dataclass(frozen=True)
class DesignPoint:
    """One design point: airspeed (m/s, the schedule variable), n_set (g, the load-factor
    set-point there), altitude (m), the continuous-time matrices A (n, n), B (n, n_meas),
    C (n_cmd, n), D (n_cmd, n_meas), the measurement trims (subtracted from each measurement)
    and command trims (added to each command output), in SI units of the signals."""

    airspeed: float
    n_set: float
    altitude: float
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    measurement_trim: dict[str, float] = field(default_factory=dict)
    command_trim: dict[str, float] = field(default_factory=dict)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "airspeed", _finite("airspeed", self.airspeed))
        if self.airspeed <= 0.0:
            raise ControllerError(f"design point airspeed must be > 0 m/s, got {self.airspeed}")
        set_(self, "n_set", _finite("n_set", self.n_set))
        set_(self, "altitude", _finite("altitude", self.altitude))
        A = np.atleast_2d(np.asarray(self.A, dtype=np.float64)) if np.size(self.A) else None
        n = 0 if A is None else A.shape[0]
        B = np.asarray(self.B, dtype=np.float64)
        C = np.asarray(self.C, dtype=np.float64)
        D = np.atleast_2d(np.asarray(self.D, dtype=np.float64))
        n_cmd, n_meas = D.shape
        set_(self, "A", _matrix("A", self.A, (n, n)))
        set_(self, "B", _matrix("B", B, (n, n_meas)))
        set_(self, "C", _matrix("C", C, (n_cmd, n)))
        set_(self, "D", _matrix("D", D, (n_cmd, n_meas)))
        for label in ("measurement_trim", "command_trim"):
            trims = dict(getattr(self, label))
            set_(self, label, {str(k): _finite(f"{label}[{k}]", v) for k, v in trims.items()})

    @property
    def order(self) -> int:
        """Number of controller states."""
        return self.A.shape[0]

    def as_dict(self) -> dict[str, Any]:
        """The JSON form (lists of rows)."""
        return {"airspeed": self.airspeed, "n_set": self.n_set, "altitude": self.altitude,
                "A": self.A.tolist(), "B": self.B.tolist(), "C": self.C.tolist(),
                "D": self.D.tolist(), "measurement_trim": dict(self.measurement_trim),
                "command_trim": dict(self.command_trim)}  # fmt: skip


def _grid(points: tuple[DesignPoint, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(airspeeds, n_sets, index) of the rectangular schedule grid; index[i, j] is the point at
    airspeeds[i], n_sets[j]. Raises ControllerError unless every node holds exactly one point."""
    speeds = np.unique([p.airspeed for p in points])
    n_sets = np.unique([p.n_set for p in points])
    index = -np.ones((speeds.size, n_sets.size), dtype=np.int64)
    for k, p in enumerate(points):
        i, j = int(np.searchsorted(speeds, p.airspeed)), int(np.searchsorted(n_sets, p.n_set))
        if index[i, j] >= 0:
            raise ControllerError(f"design points {index[i, j]} and {k} share airspeed "
                                  f"{p.airspeed} m/s and n_set {p.n_set} g")  # fmt: skip
        index[i, j] = k
    if np.any(index < 0):
        raise ControllerError(
            f"design points must fill the grid of airspeeds {speeds.tolist()} m/s x n_set "
            f"{n_sets.tolist()} g: {int(np.sum(index < 0))} node(s) missing")
    return speeds, n_sets, index


def _weights(grid: np.ndarray, v: float) -> tuple[int, int, float]:
    """(i, j, f): v lies between grid[i] and grid[j] = grid[i + 1] at fraction f (held at the
    ends)."""
    if grid.size == 1 or v <= grid[0]:
        return 0, 0, 0.0
    if v >= grid[-1]:
        return grid.size - 1, grid.size - 1, 0.0
    i = int(np.searchsorted(grid, v, side="right")) - 1
    return i, i + 1, float((v - grid[i]) / (grid[i + 1] - grid[i]))


@dataclass(frozen=True)
class StateSpaceController:
    """A named, possibly scheduled, linear controller for one aircraft (module docstring).

    measurements: names from :data:`MEASUREMENTS` (B's and D's columns); commands: names from
    :data:`COMMANDS` (C's and D's rows); points: one = unscheduled, several = a grid over
    airspeed and n_set; aircraft_fingerprint: the aircraft's ``content_hash()``;
    aero_model: the aerodynamic reading it was designed with; meta: free JSON data (method,
    margins, predicted sigma_nz, actuators, ...); set_point: the load factor (g) it holds in a
    run without a manoeuvre (None = the first design point's n_set; a mission's schedule sets
    it at every instant), see :meth:`with_set_point`.
    """

    name: str
    measurements: tuple[str, ...]
    commands: tuple[str, ...]
    points: tuple[DesignPoint, ...]
    aircraft_name: str
    aircraft_fingerprint: str
    aero_model: str = "quasi-steady"
    meta: dict = field(default_factory=dict)
    set_point: float | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        if self.set_point is not None:
            set_(self, "set_point", _finite("set_point", self.set_point))
        if not isinstance(self.name, str) or not self.name:
            raise ControllerError(f"controller name must be a non-empty string, got "
                                  f"{self.name!r}")  # fmt: skip
        set_(self, "measurements", tuple(str(m) for m in self.measurements))
        set_(self, "commands", tuple(str(c) for c in self.commands))
        set_(self, "points", tuple(self.points))
        for label, names, allowed in (("measurements", self.measurements, MEASUREMENTS),
                                      ("commands", self.commands, COMMANDS)):  # fmt: skip
            unknown = [s for s in names if s not in allowed]
            if unknown:
                raise ControllerSignalError(
                    f"controller {self.name!r}: {label} {unknown} unknown; allowed: "
                    f"{', '.join(allowed)}")
            if len(set(names)) != len(names):
                raise ControllerSignalError(f"controller {self.name!r}: {label} repeat a name: "
                                            f"{list(names)}")  # fmt: skip
        if not self.commands:
            raise ControllerSignalError(f"controller {self.name!r}: no commands")
        if not self.points:
            raise ControllerError(f"controller {self.name!r}: no design points")
        if self.aero_model not in AERO_READINGS:
            raise ControllerError(f"controller {self.name!r}: aero_model must be one of "
                                  f"{AERO_READINGS}, got {self.aero_model!r}")  # fmt: skip
        order = self.points[0].order
        shape = (len(self.commands), len(self.measurements))
        for k, p in enumerate(self.points):
            if p.order != order or p.D.shape != shape:
                raise ControllerError(
                    f"controller {self.name!r}: design point {k} has order {p.order} and D "
                    f"{p.D.shape}; expected order {order} and D {shape} (commands x "
                    f"measurements)")
            for label, names in (("measurement_trim", self.measurements),
                                 ("command_trim", self.commands)):  # fmt: skip
                extra = sorted(set(getattr(p, label)) - set(names))
                if extra:
                    raise ControllerSignalError(f"controller {self.name!r}: design point {k} "
                                                f"{label} names {extra} not among its signals")
        _grid(self.points)
        set_(self, "meta", json.loads(json.dumps(json_safe(dict(self.meta)))))

    # -- shape and schedule -------------------------------------------------------------------
    @property
    def order(self) -> int:
        """Number of controller states."""
        return self.points[0].order

    @property
    def scheduled(self) -> bool:
        """Whether several design points are interpolated."""
        return len(self.points) > 1

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(airspeeds m/s, n_sets g, index): the schedule grid, index[i, j] into ``points``."""
        return _grid(self.points)

    def point_at(self, airspeed: float, n_set: float) -> DesignPoint:
        """The design point interpolated bilinearly at (airspeed, n_set), held at the edges."""
        speeds, n_sets, index = self.grid()
        i0, i1, fv = _weights(speeds, airspeed)
        j0, j1, fn = _weights(n_sets, n_set)
        corners = ((i0, j0, (1 - fv) * (1 - fn)), (i1, j0, fv * (1 - fn)),
                   (i0, j1, (1 - fv) * fn), (i1, j1, fv * fn))  # fmt: skip

        def blend(get):
            return sum(w * get(self.points[index[i, j]]) for i, j, w in corners)

        trims_m = {s: blend(lambda p, s=s: p.measurement_trim.get(s, 0.0))
                   for s in self.measurements}  # fmt: skip
        trims_c = {s: blend(lambda p, s=s: p.command_trim.get(s, 0.0)) for s in self.commands}
        return DesignPoint(float(airspeed), float(n_set), blend(lambda p: p.altitude),
                           blend(lambda p: p.A), blend(lambda p: p.B), blend(lambda p: p.C),
                           blend(lambda p: p.D), trims_m, trims_c)  # fmt: skip

    def state_labels(self) -> list[str]:
        """Names of the controller states: ``<name>_x0``, ``<name>_x1``, ..."""
        return [f"{self.name}_x{k}" for k in range(self.order)]

    def state_space(self, airspeed: float | None = None,
                    n_set: float | None = None) -> control.StateSpace:
        """The linear controller (deviations from trim) at the first design point, or
        interpolated at (airspeed, n_set): inputs ``measurements``, outputs ``commands``."""
        p = self.points[0]
        if airspeed is not None or n_set is not None:
            p = self.point_at(p.airspeed if airspeed is None else airspeed,
                              p.n_set if n_set is None else n_set)  # fmt: skip
        return control.ss(p.A, p.B, p.C, p.D, inputs=list(self.measurements),
                          outputs=list(self.commands), states=self.state_labels(),
                          name=self.name)  # fmt: skip

    def with_set_point(self, n_set: float) -> StateSpaceController:
        """A copy that holds ``n_set`` (g) in runs without a manoeuvre (e.g. the zero-g
        scenario of a campaign); beyond the design grid's n_set range the n_z and hinge-moment
        trims move with it (:mod:`freewing.control.block`)."""
        return replace(self, set_point=float(n_set))

    @property
    def held_set_point(self) -> float:
        """The set-point (g) of a run without a manoeuvre."""
        return self.points[0].n_set if self.set_point is None else self.set_point

    # -- identity and checks ------------------------------------------------------------------
    def as_dict(self) -> dict[str, Any]:
        """The JSON form of the file (:meth:`to_file`)."""
        return {"format": FILE_FORMAT, "version": FILE_VERSION, "name": self.name,
                "measurements": list(self.measurements), "commands": list(self.commands),
                "order": self.order, "aircraft_name": self.aircraft_name,
                "aircraft_fingerprint": self.aircraft_fingerprint,
                "aero_model": self.aero_model, "meta": self.meta,
                "points": [p.as_dict() for p in self.points],
                **({} if self.set_point is None else {"set_point": self.set_point})}  # fmt: skip

    def content_hash(self) -> str:
        """Hex sha256 of the canonical JSON form (sorted keys, compact): the controller's
        identity, e.g. in a campaign store's key (computed once: the object is frozen)."""
        if "_hash" not in self.__dict__:
            dump = json.dumps(json_safe(self.as_dict()), sort_keys=True, separators=(",", ":"))
            object.__setattr__(self, "_hash", hashlib.sha256(dump.encode()).hexdigest())
        return self.__dict__["_hash"]

    def check_aircraft(self, aircraft, aero_model: str | None = None) -> None:
        """Raise :class:`ControllerMismatchError` unless ``aircraft`` has the fingerprint this
        controller was designed for (and, if given, ``aero_model`` is its reading)."""
        fp = fingerprint(aircraft)
        if fp != self.aircraft_fingerprint:
            raise ControllerMismatchError(
                f"controller {self.name!r} was designed for aircraft {self.aircraft_name!r} "
                f"(fingerprint {self.aircraft_fingerprint[:12]}...), not for "
                f"{getattr(aircraft, 'name', '?')!r} (fingerprint {fp[:12]}...)")
        if aero_model is not None and aero_model != self.aero_model:
            raise ControllerMismatchError(
                f"controller {self.name!r} was designed with aero_model {self.aero_model!r}, "
                f"the model flies {aero_model!r}")

    # -- files --------------------------------------------------------------------------------
    def to_file(self, path: str | Path) -> Path:
        """Write the controller as JSON (atomically)."""
        text = json.dumps(json_safe(self.as_dict()), indent=1, allow_nan=False)
        return atomic_write_text(path, text + "\n")

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "controller") -> StateSpaceController:
        """Build from the JSON form; ControllerFileError names ``source`` and the field."""
        if not isinstance(data, dict) or data.get("format") != FILE_FORMAT:
            raise ControllerFileError(f"{source}: not a {FILE_FORMAT} file (field 'format')")
        if data.get("version") != FILE_VERSION:
            raise ControllerFileError(f"{source}: version {data.get('version')!r} unsupported "
                                      f"(expected {FILE_VERSION})")  # fmt: skip
        try:
            n = int(data["order"])
            meas, cmds = tuple(data["measurements"]), tuple(data["commands"])
            points = []
            for k, p in enumerate(data["points"]):
                shapes = {"A": (n, n), "B": (n, len(meas)), "C": (len(cmds), n),
                          "D": (len(cmds), len(meas))}  # fmt: skip
                mats = {m: _matrix(f"{k} {m}", p[m], s) for m, s in shapes.items()}
                points.append(DesignPoint(p["airspeed"], p["n_set"], p["altitude"], **mats,
                                          measurement_trim=p.get("measurement_trim", {}),
                                          command_trim=p.get("command_trim", {})))  # fmt: skip
            return cls(name=data["name"], measurements=meas, commands=cmds,
                       points=tuple(points), aircraft_name=str(data["aircraft_name"]),
                       aircraft_fingerprint=str(data["aircraft_fingerprint"]),
                       aero_model=data.get("aero_model", "quasi-steady"),
                       meta=data.get("meta", {}), set_point=data.get("set_point"))  # fmt: skip
        except KeyError as exc:
            raise ControllerFileError(f"{source}: missing field {exc.args[0]!r}") from None
        except ControllerError as exc:
            raise type(exc)(f"{source}: {exc}") from None
        except (TypeError, ValueError) as exc:
            raise ControllerFileError(f"{source}: malformed ({exc})") from None

    @classmethod
    def from_file(cls, path: str | Path, aircraft=None,
                  aero_model: str | None = None) -> StateSpaceController:
        """Read a controller file; with ``aircraft`` (and ``aero_model``) also check that it
        was designed for them (:meth:`check_aircraft`)."""
        path = Path(path)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ControllerFileError(f"{path}: cannot read ({exc.strerror})") from None
        except json.JSONDecodeError as exc:
            raise ControllerFileError(f"{path}: not JSON ({exc.msg}, line {exc.lineno})") \
                from None
        ctrl = cls.from_dict(data, source=str(path))
        if aircraft is not None:
            try:
                ctrl.check_aircraft(aircraft, aero_model)
            except ControllerMismatchError as exc:
                raise ControllerMismatchError(f"{path}: {exc}") from None
        return ctrl

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def from_statespace(cls, sys: control.StateSpace, *, name: str, aircraft, trim,
                        model=None, n_set: float | None = None,
                        measurement_trim: dict[str, float] | None = None,
                        command_trim: dict[str, float] | None = None,
                        aero_model: str = "quasi-steady",
                        meta: dict | None = None) -> StateSpaceController:
        """One design point from a python-control system whose input labels are measurement
        names and output labels command names, designed about ``trim`` (a
        :class:`freewing.TrimResult`: airspeed, altitude, load_factor, state, inputs).

        n_set defaults to the trim's load factor; command trims default to the trim's controls;
        measurement trims to the measurements at the trim, evaluated on ``model`` (default
        ``freewing.FreeWing(aircraft)``; the payload point is the accelerometer's)."""
        if not isinstance(sys, control.StateSpace):
            raise ControllerError(f"from_statespace: a control.StateSpace is needed, got "
                                  f"{type(sys).__name__}")  # fmt: skip
        meas, cmds = tuple(sys.input_labels), tuple(sys.output_labels)
        if command_trim is None:
            ins = trim.inputs
            values = {"elevator": ins.elevator, "hinge_moment": ins.hinge_moment,
                      "thrust": ins.thrust, "aileron": ins.aileron, "rudder": ins.rudder}
            command_trim = {c: float(values[c]) for c in cmds if c in values}
        if measurement_trim is None:
            measurement_trim = measurements_at_trim(model, aircraft, trim, meas)
        point = DesignPoint(trim.airspeed, trim.load_factor if n_set is None else n_set,
                            trim.altitude, sys.A, sys.B, sys.C, sys.D, measurement_trim,
                            command_trim)  # fmt: skip
        return cls(name=name, measurements=meas, commands=cmds, points=(point,),
                   aircraft_name=aircraft.name, aircraft_fingerprint=aircraft.content_hash(),
                   aero_model=aero_model, meta=dict(meta or {}))  # fmt: skip

    @classmethod
    def schedule(cls, controllers, *, name: str | None = None) -> StateSpaceController:
        """One scheduled controller from several (same signals, order, aircraft and reading),
        their design points forming the grid."""
        controllers = list(controllers)
        if not controllers:
            raise ControllerError("schedule: no controllers given")
        first = controllers[0]
        for c in controllers[1:]:
            same = (c.measurements, c.commands, c.aircraft_fingerprint, c.aero_model) == (
                first.measurements, first.commands, first.aircraft_fingerprint,
                first.aero_model)  # fmt: skip
            if not same:
                raise ControllerError(f"schedule: controller {c.name!r} differs from "
                                      f"{first.name!r} in signals, aircraft or aero_model")
        points = tuple(p for c in controllers for p in c.points)
        meta = {**first.meta, "scheduled_from": [c.name for c in controllers]}
        return cls(name=name or first.name, measurements=first.measurements,
                   commands=first.commands, points=points, aircraft_name=first.aircraft_name,
                   aircraft_fingerprint=first.aircraft_fingerprint,
                   aero_model=first.aero_model, meta=meta)  # fmt: skip


_FINGERPRINTS: dict = {}


def fingerprint(aircraft) -> str:
    """``aircraft.content_hash()``, kept for the last few aircraft objects of this process (a
    campaign checks the same aircraft for every run; the object is kept with its hash, so its
    id is not reused while cached)."""
    hit = _FINGERPRINTS.get(id(aircraft))
    if hit is None or hit[0] is not aircraft:
        if len(_FINGERPRINTS) >= 8:
            _FINGERPRINTS.clear()
        hit = _FINGERPRINTS[id(aircraft)] = (aircraft, aircraft.content_hash())
    return hit[1]


def measurements_at_trim(model, aircraft, trim, names) -> dict[str, float]:
    """The named measurements (:data:`MEASUREMENTS`) of the steady flight ``trim`` on
    ``model`` (default ``freewing.FreeWing(aircraft)``): outputs of the model for the load
    factors, air data and airspeed, states for rates, attitude and wing; the probe's gust is
    the trim's vertical wind."""
    if model is None:
        from ..model import FreeWing

        model = FreeWing(aircraft)
    x = model.state(trim.state)
    _, out = model.evaluate(x, trim.inputs)
    states = {"p": x[10], "q": x[11], "r": x[12], "phi": x[3], "theta": x[4], "theta_w": x[6],
              "s": x[13]}  # fmt: skip
    values = {**{k: out[k] for k in ("n_x", "n_y", "n_z", "alpha", "beta", "airspeed")},
              **states, "w_gust_probe": trim.inputs.gust[2]}  # fmt: skip
    return {n: float(values[n]) for n in names if n in values}


def load_controller(controller, aircraft=None, aero_model: str | None = None):
    """A :class:`StateSpaceController` from itself or a file path (None stays None), checked
    against ``aircraft`` if given."""
    if controller is None or isinstance(controller, StateSpaceController):
        if controller is not None and aircraft is not None:
            controller.check_aircraft(aircraft, aero_model)
        return controller
    if isinstance(controller, str | Path):
        return StateSpaceController.from_file(controller, aircraft, aero_model)
    raise FreewingError(f"controller must be a StateSpaceController or a file path, got "
                        f"{type(controller).__name__}")
