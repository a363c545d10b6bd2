"""The public free-wing model: configuration in, state derivatives and energies out.

State order (paper Eqs. 7 and 9): ``(x, y, z, phi, theta, psi, theta_w, u, v, w, p, q, r, s)``
- NED position of the fuselage cg (m), 3-2-1 Euler angles of the fuselage (rad), hinge angle
(rad, positive increasing wing incidence), inertial velocity of the fuselage cg in fuselage axes
(m/s), inertial angular velocity of the fuselage in fuselage axes (rad/s), hinge rate (rad/s).
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from .equations.parameters import STANDARD_GRAVITY, mass_parameters_of
from .errors import ConfigError

STATE_NAMES: tuple[str, ...] = (
    "x", "y", "z", "phi", "theta", "psi", "theta_w", "u", "v", "w", "p", "q", "r", "s",
)  # fmt: skip


#: The scalar fields of :class:`Inputs` (rad or N or N m), in the order of its array.
_SCALAR_INPUTS = ("elevator", "thrust", "hinge_moment", "aileron", "rudder")
#: Types an input may not be although float() takes them (a text, a truth value, a complex).
_NOT_REAL = (bool, np.bool_, str, bytes, complex, np.complexfloating)


@dataclass(frozen=True)
class Inputs:
    """Control and disturbance inputs.

    elevator: rad, positive trailing edge down. thrust: N, along the fuselage x axis.
    hinge_moment: N m, motor torque about the hinge axis, positive increasing theta_w, acting on
    both wing halves together with its reaction on the fuselage.
    gust: (u_g, v_g, w_g) wind velocity in m/s, geodetic (NED) axes, at the wing; the air
    velocity of a point is its inertial velocity minus the wind.
    gust_tail: the wind at tailplane and fin; None = the same as ``gust`` (set it to model the
    travel time of a frozen gust field from wing to tail).
    aileron: rad, positive right trailing edge up and left down (rolls right, C_l_delta_a > 0).
    rudder: rad, positive trailing edge left (side force to +y, nose left, C_n_delta_r < 0;
    Etkin & Reid's convention). Limits: ``aircraft.limits.aileron_deg`` / ``rudder_deg``,
    checked by :meth:`FreeWing.evaluate`.
    """

    elevator: float = 0.0
    thrust: float = 0.0
    hinge_moment: float = 0.0
    gust: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))
    gust_tail: tuple[float, float, float] | None = None
    aileron: float = 0.0
    rudder: float = 0.0

    def __post_init__(self):
        """Finite scalars and 3-vectors (ConfigError otherwise): the compiled kernels read
        exactly three gust components and trust every number."""
        put = object.__setattr__
        try:  # the common case, fast (trim and linearisation build many Inputs)
            scalars = [float(self.elevator), float(self.thrust), float(self.hinge_moment),
                       float(self.aileron), float(self.rudder)]
            gust = [float(v) for v in self.gust]
            tail = None if self.gust_tail is None else [float(v) for v in self.gust_tail]
            if len(gust) == 3 and (tail is None or len(tail) == 3) and math.isfinite(
                    sum(scalars) + sum(gust) + sum(tail or ())) and not any(
                    isinstance(v, _NOT_REAL) for v in (self.elevator, self.thrust,
                                                       self.hinge_moment, self.aileron,
                                                       self.rudder, *self.gust,
                                                       *(self.gust_tail or ()))):
                for name, v in zip(_SCALAR_INPUTS, scalars, strict=True):
                    put(self, name, v)
                put(self, "gust", tuple(gust))
                put(self, "gust_tail", None if tail is None else tuple(tail))
                return
        except (TypeError, ValueError):
            pass
        from .validation import number, vector

        for name in _SCALAR_INPUTS:
            put(self, name, number(f"Inputs.{name}", getattr(self, name)))
        put(self, "gust", tuple(vector("Inputs.gust (u, v, w) m/s", self.gust, (3,)).tolist()))
        if self.gust_tail is not None:
            put(self, "gust_tail", tuple(vector("Inputs.gust_tail (u, v, w) m/s",
                                                self.gust_tail, (3,)).tolist()))

    def as_array(self) -> np.ndarray:
        """(elevator, thrust, hinge_moment, wing gust u, v, w, tail gust u, v, w, aileron,
        rudder) as float64."""
        tail = self.gust if self.gust_tail is None else self.gust_tail
        return np.array([self.elevator, self.thrust, self.hinge_moment, *self.gust, *tail,
                         self.aileron, self.rudder], float)  # fmt: skip


class ModelArrays:
    """Everything the compiled right-hand side needs for one configuration, computed once:
    coefficient stacks of the mass and gravity matrices, the wings' first mass moment, the
    partial velocities of both wing aerodynamic centres and the wing rotations, and the
    aerodynamic-parameter vector."""

    def __init__(self, aircraft, aerodynamics: bool, g: float):
        from .aerodynamics.parameters import AERO_PARAMETERS, aero_parameters_of
        from .equations import generated as gen  # plain Python: runs once per configuration

        self.g = float(g)
        self.mp = mass_parameters_of(aircraft, g)
        self.MC = np.empty((5, 7, 7))
        self.GC = np.empty((5, 7, 3))
        self.FC = np.empty((5, 3))
        gen.mass_matrix_coefficients(self.mp, self.MC)
        gen.gravity_coefficients(self.mp, self.GC)
        gen.first_moment_coefficients(self.mp, self.FC)
        if aerodynamics:
            self.ap, self.coefficients = aero_parameters_of(aircraft)
            ac = np.asarray(aircraft.wing.ac, float)
        else:
            self.ap, self.coefficients = np.zeros(len(AERO_PARAMETERS)), None
            self.ap[30:33] = aircraft.propulsion.position
            ac = np.zeros(3)
        self.JRC = np.empty((5, 3, 7))
        self.JLC = np.empty((5, 3, 7))
        self.RRC = np.empty((5, 3, 3))
        self.RLC = np.empty((5, 3, 3))
        gen.right_wing_point_jacobian_coefficients(self.mp, ac, self.JRC)
        gen.left_wing_point_jacobian_coefficients(self.mp, ac * np.array([1.0, -1.0, 1.0]),
                                                  self.JLC)
        gen.right_wing_rotation_coefficients(self.mp, self.RRC)
        gen.left_wing_rotation_coefficients(self.mp, self.RLC)
        self.total_mass = aircraft.total_mass
        self.damping = float(aircraft.hinge.damping)

    def rhs_args(self):
        """The configuration arrays in the order of :func:`freewing.core.rhs.free_wing_rhs`."""
        return (self.MC, self.GC, self.JRC, self.JLC, self.RRC, self.RLC, self.ap)


class FreeWing:
    """Free-wing aircraft: fuselage and two mechanically linked wing halves, 7 DOF.

    ``FreeWing(aircraft)`` is the full model with the linear aerodynamic model of
    :mod:`freewing.core.aero`; ``aerodynamics=False`` keeps the mechanics only (gravity, thrust
    along x_f through the thrust point, hinge torque and hinge damping). ``locked_theta_w``
    (rad) gives the same aircraft with its wing locked at that hinge angle: 6 DOF, same 14-state
    interface, theta_w and s held (their derivatives are zero and the values passed in x are
    replaced by the locked ones); use :meth:`fixed_wing`. ``payload`` (m, fuselage axes from the
    fuselage cg) is where the specific accelerations n_x, n_y, n_z are measured. ``damping``
    (N m s/rad) overrides the aircraft's mechanical hinge damping. ``thrust_cancels_drag``:
    the thrust input is ignored and thrust cancels the x_f aerodynamic force at every instant
    (the paper's trajectories, sec. IV.B).

    ``aero_model`` (:data:`freewing.aerodynamics.unsteady.AERO_MODELS`): "quasi-steady" (the
    paper's) or "unsteady" (Wagner, Küssner and apparent mass, :mod:`freewing.aerodynamics.
    unsteady`): the state then grows by the aerodynamic lag states, ``state_names`` =
    :data:`STATE_NAMES` + :data:`freewing.aerodynamics.unsteady.LAG_STATE_NAMES`, and every
    state argument has ``n_states`` entries (:meth:`with_steady_lags` completes a 14-state).
    """

    def __init__(
        self,
        aircraft,
        aerodynamics: bool = True,
        locked_theta_w: float | None = None,
        payload=(0.0, 0.0, 0.0),
        damping: float | None = None,
        thrust_cancels_drag: bool = False,
        g: float = STANDARD_GRAVITY,
        aero_model: str = "quasi-steady",
    ):
        from .aerodynamics.unsteady import LAG_STATE_NAMES, check_aero_model

        self.aero_model = check_aero_model(aero_model)
        self.state_names = STATE_NAMES + (LAG_STATE_NAMES if self.unsteady else ())
        self.aircraft = aircraft
        self.thrust_cancels_drag = bool(thrust_cancels_drag)
        self.aerodynamics = bool(aerodynamics)
        self.locked_theta_w = None if locked_theta_w is None else float(locked_theta_w)
        self.payload = np.array(payload, dtype=np.float64)
        if self.payload.shape != (3,) or not np.all(np.isfinite(self.payload)):
            raise ValueError(f"payload must be a finite 3-vector (m), got {payload!r}")
        self.arrays = ModelArrays(aircraft, self.aerodynamics, g)
        self.damping = self.arrays.damping if damping is None else float(damping)
        if self.damping < 0 or not np.isfinite(self.damping):
            raise ValueError(f"damping must be finite and >= 0 N m s/rad, got {damping}")

    @property
    def locked(self) -> bool:
        return self.locked_theta_w is not None

    @property
    def unsteady(self) -> bool:
        """Whether the model carries the aerodynamic lag states (``aero_model="unsteady"``)."""
        return self.aero_model == "unsteady"

    @property
    def n_states(self) -> int:
        """Length of the state: 14, plus the lag states of the unsteady reading."""
        return len(self.state_names)

    @property
    def g(self) -> float:
        return self.arrays.g

    def fixed_wing(self, theta_w: float) -> FreeWing:
        """The same aircraft with the wing locked at hinge angle ``theta_w`` (rad)."""
        return self.variant(locked_theta_w=theta_w)

    def variant(self, **changes) -> FreeWing:
        """A copy with some constructor arguments changed (aerodynamics, locked_theta_w,
        payload, damping, aero_model, ...)."""
        kw = dict(aerodynamics=self.aerodynamics, locked_theta_w=self.locked_theta_w,
                  payload=self.payload, damping=self.damping,
                  thrust_cancels_drag=self.thrust_cancels_drag, g=self.g,
                  aero_model=self.aero_model)
        kw.update(changes)
        return FreeWing(self.aircraft, **kw)

    def state(self, x) -> np.ndarray:
        """A float64 copy of x (n_states,), with the locked hinge angle and s = 0 if locked (a
        complex, boolean or text state is refused, never truncated)."""
        n, names = self.n_states, self.state_names
        if np.asarray(x).dtype.kind not in "iuf":
            raise ConfigError(f"state must be {n} real numbers in order {names}, got "
                              f"dtype {np.asarray(x).dtype}")  # fmt: skip
        try:
            x = np.array(x, dtype=np.float64)
        except (TypeError, ValueError):
            raise ConfigError(f"state must be {n} numbers in order {names}") from None
        if x.shape != (n,):
            hint = (" (a 14-state of the unsteady model: complete it with "
                    "model.with_steady_lags)" if x.shape == (14,) else "")  # fmt: skip
            raise ConfigError(f"state must have shape ({n},) in order {names}, got "
                              f"{x.shape}{hint}")  # fmt: skip
        if not np.all(np.isfinite(x)):
            bad = [n for n, v in zip(names, x, strict=True) if not np.isfinite(v)]
            raise ConfigError(f"state must be finite: {', '.join(bad)} not")
        if self.locked:
            x[6] = self.locked_theta_w
            x[13] = 0.0
        return x

    def derivatives(self, x, inputs: Inputs = Inputs()) -> np.ndarray:
        """State derivative (n_states,) of the nonlinear equations of motion (paper Eqs.
        15-16; and the lag states' rates of the unsteady reading); ConfigError naming the
        largest state and input values if it is not finite (a state or input far outside any
        flight: the kernels overflow)."""
        xdot, _ = self.evaluate(x, inputs)
        if not np.all(np.isfinite(xdot)):
            x = self.state(x)
            values = {**dict(zip(self.state_names, x.tolist(), strict=True)),
                      **{f"inputs.{n}": float(getattr(inputs, n)) for n in _SCALAR_INPUTS}}
            worst = sorted(values.items(), key=lambda kv: -abs(kv[1]))[:3]
            bad = [n for n, v in zip(self.state_names, xdot, strict=True)
                   if not np.isfinite(v)]
            raise ConfigError("derivatives of " + ", ".join(bad[:4]) + " not finite: the "
                              "largest values given are " + ", ".join(
                                  f"{n} = {v:.3g}" for n, v in worst) + "; far outside any "
                              "flight")  # fmt: skip
        return xdot

    def evaluate(self, x, inputs: Inputs = Inputs()):
        """(xdot (n_states,), outputs dict) with the outputs of :data:`OUTPUT_NAMES`."""
        from .core import rhs

        x = self.state(x)
        check_lateral_limits(self.aircraft, inputs)
        xdot = np.empty(self.n_states)
        out = np.empty(rhs.N_OUT)
        diag = np.zeros(len(_diagnostics()))
        args = (_controls(inputs), *self.arrays.rhs_args(), self.damping, self.aerodynamics,
                self.locked, int(self.thrust_cancels_drag), self.payload, self.g)  # fmt: skip
        with _airspeed_needed(x, inputs):
            if self.unsteady:
                rhs.free_wing_outputs_unsteady(x[:14], x[14:], *args, xdot[:14], xdot[14:],
                                               np.empty(self.n_states - 14), diag, out)
            else:
                rhs.free_wing_outputs(x, *args, xdot, diag, out)
        return xdot, dict(zip(rhs.OUTPUTS, out.tolist(), strict=True))

    def diagnostics(self, x, inputs: Inputs = Inputs()) -> dict:
        """Aerodynamic diagnostics (angles rad, airspeed m/s, pressures Pa, forces N)."""
        return dict(zip(_diagnostics(), self._rhs(self.state(x), inputs)[1].tolist(),
                        strict=True))  # fmt: skip

    def with_steady_lags(self, x, inputs: Inputs = Inputs()) -> np.ndarray:
        """The state (n_states,) of the 14 plant states x (or of the first 14 of a full state)
        with the lag states at their steady values at (x, inputs): the lagged angles equal
        the quasi-steady ones, so the loads are the quasi-steady loads exactly. The
        quasi-steady model: x itself (checked)."""
        x = np.array(x, dtype=np.float64)
        if not self.unsteady:
            return self.state(x)
        full = np.concatenate([x[:14], np.zeros(self.n_states - 14)])
        full[14:] = self._rhs(self.state(full), inputs)[2]
        return full

    def _rhs(self, x, inputs: Inputs):
        """(xdot (n_states,), diagnostics array, steady lag values) at a checked state."""
        from .core import rhs

        check_lateral_limits(self.aircraft, inputs)
        diag = np.zeros(len(_diagnostics()))
        xdot = np.empty(self.n_states)
        lag_ss = np.empty(self.n_states - 14)
        args = (_controls(inputs), *self.arrays.rhs_args(), self.damping, self.aerodynamics,
                self.locked, int(self.thrust_cancels_drag))  # fmt: skip
        with _airspeed_needed(x, inputs):
            if self.unsteady:
                rhs.free_wing_rhs_unsteady(x[:14], x[14:], *args, xdot[:14], xdot[14:], lag_ss,
                                           diag)  # fmt: skip
            else:
                rhs.free_wing_rhs(x, *args, xdot, diag)
        return xdot, diag, lag_ss

    def mass_matrix(self, theta_w: float) -> np.ndarray:
        """M(theta_w) (7, 7): T = 1/2 omega^T M omega."""
        from .core import eom

        M = np.empty((7, 7))
        eom.mass_matrix(float(theta_w), self.arrays.MC, M)
        return M

    def energy(self, x) -> float:
        """Kinetic + potential energy (J), potential zero at z = 0 (NED, z down)."""
        from .core import eom

        x = self.state(x)
        a = self.arrays
        return float(eom.energy(x[:14], a.MC, a.FC, a.total_mass, a.g))


@contextmanager
def _airspeed_needed(x: np.ndarray, inputs: Inputs):
    """Turn the kernels' division by a zero airspeed into a ConfigError that says so."""
    try:
        yield
    except ZeroDivisionError:
        raise ConfigError(
            f"the aerodynamic model needs an airspeed > 0 at the fuselage and every surface: "
            f"state (u, v, w) = {tuple(x[7:10].tolist())} m/s, wind {inputs.gust} m/s gives "
            "zero somewhere; use FreeWing(..., aerodynamics=False) for the mechanics alone"
        ) from None


def check_lateral_limits(aircraft, inputs: Inputs) -> None:
    """ConfigError (a ValueError) naming the field if ``inputs.aileron`` or ``inputs.rudder``
    (rad) is not finite or outside ``aircraft.limits.aileron_deg`` / ``rudder_deg``."""
    for name in ("aileron", "rudder"):
        value = float(getattr(inputs, name))
        lo, hi = getattr(aircraft.limits, f"{name}_deg")
        if not (np.isfinite(value) and np.radians(lo) <= value <= np.radians(hi)):
            raise ConfigError(
                f"Inputs.{name} = {value!r} rad ({np.degrees(value):.3g} deg) is outside "
                f"limits.{name}_deg = [{lo:g}, {hi:g}] deg of aircraft {aircraft.name!r}"
            )


def _controls(inputs: Inputs) -> np.ndarray:
    return inputs.as_array()


def _diagnostics():
    from .core.aero import DIAGNOSTICS

    return DIAGNOSTICS


def __getattr__(name):
    if name == "OUTPUT_NAMES":
        from .core.rhs import OUTPUTS

        return OUTPUTS
    raise AttributeError(name)
