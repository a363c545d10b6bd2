"""Linearization of the nonlinear model about a trim (paper sec. IV.A: the paper linearized its
Maple equations symbolically; here the Jacobians of the same nonlinear right-hand side that the
simulations integrate are taken numerically, so linear and nonlinear models cannot drift apart).

Jacobians are fourth-order central differences (five-point stencil; truncation error O(h^4),
e.g. Fornberg, Math. Comp. 51, 1988) with a step per variable scaled to its magnitude, which
gives about 10 significant digits for this smooth model. The result is a python-control
``StateSpace`` with named states, inputs and outputs.
"""

from __future__ import annotations

import control
import numpy as np

from ..core.rhs import OUTPUTS
from ..errors import ConfigError
from ..model import FreeWing, Inputs
from .trim import TrimResult

#: Inputs of the linear model: controls, and the wind at wing and tail together (NED, m/s) and
#: at the tail only (the tail-only channels let callers delay the tail's gust).
INPUT_NAMES: tuple[str, ...] = (
    "elevator", "thrust", "hinge_moment", "u_gust", "v_gust", "w_gust",
    "u_gust_tail", "v_gust_tail", "w_gust_tail", "aileron", "rudder",
)  # fmt: skip

#: Longitudinal states, outputs and inputs (symmetric flight).
LONGITUDINAL_STATES = ("theta", "theta_w", "u", "w", "q", "s")
#: Prefixes of the unsteady reading's longitudinal lag states (wing halves, tailplane).
LONGITUDINAL_LAGS = ("lag_wing_", "lag_tail_")
LONGITUDINAL_OUTPUTS = ("alpha", "alpha_inertial", "airspeed", "theta", "q", "theta_w", "s",
                        "n_x", "n_z", "alpha_wing", "altitude", "gamma")  # fmt: skip

#: Outputs of the linear model: those of the compiled model (:data:`freewing.core.rhs.OUTPUTS`,
#: where ``alpha`` is the air-data angle of attack, gusts included) and ``alpha_inertial`` =
#: atan(w/u) of the inertial velocity (what an inertial-navigation alpha estimate measures).
LINEAR_OUTPUTS = (*OUTPUTS, "alpha_inertial")
LONGITUDINAL_INPUTS = ("elevator", "thrust", "hinge_moment", "u_gust", "w_gust",
                       "u_gust_tail", "w_gust_tail")  # fmt: skip

_STATE_SCALE = np.array([10.0, 10.0, 10.0, 0.1, 0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1, 0.1])
_LAG_SCALE = 0.1  # rad: the lag states are angles
_INPUT_SCALE = np.array([0.01, 100.0, 10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.01, 0.01])


def _inputs_from(u: np.ndarray) -> Inputs:
    return Inputs(elevator=u[0], thrust=u[1], hinge_moment=u[2], gust=tuple(u[3:6]),
                  gust_tail=tuple(u[3:6] + u[6:9]), aileron=u[9], rudder=u[10])  # fmt: skip


def _evaluate(model: FreeWing, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    xdot, out = model.evaluate(x, _inputs_from(u))
    return np.concatenate([xdot, [out[k] for k in OUTPUTS], [np.arctan2(x[9], x[7])]])


def _jacobian(f, z0: np.ndarray, scale: np.ndarray, rel_step: float = 1e-3) -> np.ndarray:
    """d f / d z at z0 by the five-point stencil, step h_i = rel_step * max(|z0_i|, scale_i)."""
    f0 = f(z0)
    J = np.empty((f0.size, z0.size))
    for i in range(z0.size):
        h = rel_step * max(abs(z0[i]), scale[i])
        e = np.zeros_like(z0)
        e[i] = h
        J[:, i] = (-f(z0 + 2 * e) + 8 * f(z0 + e) - 8 * f(z0 - e) + f(z0 - 2 * e)) / (12 * h)
    return J


def linearize(model: FreeWing, trim: TrimResult) -> control.StateSpace:
    """Linear model about ``trim``: x' = A x + B u, y = C x + D u (deviations from trim).

    States: the model's ``state_names`` (:data:`freewing.STATE_NAMES`, then the unsteady
    reading's lag states; the locked-wing model drops theta_w and s).
    Inputs: :data:`INPUT_NAMES` (rad, N, N m, m/s; aileron and rudder rad).
    Outputs: :data:`LINEAR_OUTPUTS`
    (n_x, n_y, n_z in g at the model's payload point, angles rad, airspeed m/s, altitude m).
    The trim must belong to the same kind of model (free or locked).
    """
    if not isinstance(trim, TrimResult):
        raise ConfigError(f"linearize: trim must be a TrimResult (from freewing.trim), got "
                          f"{type(trim).__name__} {str(trim)[:40]!r}")  # fmt: skip
    if trim.locked != model.locked:
        kind = "locked-wing" if trim.locked else "free-wing"
        raise ValueError(f"linearize: the trim is of a {kind} model, the model is not")
    x0 = model.state(trim.state)
    u0 = np.array([trim.inputs.elevator, trim.inputs.thrust, trim.inputs.hinge_moment,
                   *trim.inputs.gust, 0.0, 0.0, 0.0, trim.inputs.aileron,
                   trim.inputs.rudder])  # fmt: skip
    n, names = model.n_states, model.state_names
    keep = [i for i in range(n) if not (model.locked and names[i] in ("theta_w", "s"))]
    scale = np.concatenate([_STATE_SCALE, np.full(n - 14, _LAG_SCALE)])

    def fx(xr):
        x = x0.copy()
        x[keep] = xr
        return _evaluate(model, x, u0)

    Jx = _jacobian(fx, x0[keep], scale[keep])
    Ju = _jacobian(lambda u: _evaluate(model, x0, u), u0, _INPUT_SCALE)
    A, C = Jx[:n][keep], Jx[n:]
    B, D = Ju[:n][keep], Ju[n:]
    names = [names[i] for i in keep]
    return control.ss(A, B, C, D, states=names, inputs=list(INPUT_NAMES),
                      outputs=list(LINEAR_OUTPUTS),
                      name="freewing-fixed" if model.locked else "freewing")  # fmt: skip


def subsystem(lin: control.StateSpace, states, inputs=None, outputs=None) -> control.StateSpace:
    """The part of ``lin`` on the named states, inputs and outputs (the coupling to the other
    states is dropped, which is exact for the longitudinal part of symmetric flight of a
    symmetric aircraft: the lateral states do not enter the longitudinal equations to first
    order)."""
    inputs = lin.input_labels if inputs is None else list(inputs)
    outputs = lin.output_labels if outputs is None else list(outputs)
    si = [lin.state_labels.index(s) for s in states if s in lin.state_labels]
    ii = [lin.input_labels.index(s) for s in inputs]
    oi = [lin.output_labels.index(s) for s in outputs]
    return control.ss(
        lin.A[np.ix_(si, si)], lin.B[np.ix_(si, ii)], lin.C[np.ix_(oi, si)],
        lin.D[np.ix_(oi, ii)], states=[lin.state_labels[i] for i in si], inputs=inputs,
        outputs=outputs, name=f"{lin.name}-sub",
    )  # fmt: skip


def longitudinal(lin: control.StateSpace, include_position: bool = False) -> control.StateSpace:
    """Longitudinal subsystem: states (theta, theta_w, u, w, q, s) (+ x, z if
    ``include_position``) and, with the unsteady aerodynamic reading, the lag states of the
    wing halves and the tailplane (not the fin's); longitudinal inputs and outputs."""
    lags = tuple(s for s in lin.state_labels if s.startswith(LONGITUDINAL_LAGS))
    states = (("x", "z") if include_position else ()) + LONGITUDINAL_STATES + lags
    return subsystem(lin, states, LONGITUDINAL_INPUTS, LONGITUDINAL_OUTPUTS)
