"""Step responses of the nonlinear model with the linear response overlaid (paper Figs. 4, 5).

The nonlinear response integrates the full model from trim with the input stepped at t = 0
(:func:`freewing.simulation.simulate`, the compiled error-controlled Dormand-Prince 5(4) at
rtol 1e-9, atol 1e-10, with its step budget and end conditions: a response that leaves the
atmosphere model's altitude range, loses its airspeed, reaches an attitude limit or uses up the
budget ends there with that reason instead of raising or running on); the linear one is
``control.forced_response`` of the linearization about the same trim. Both are reported as
deviations from trim, on the samples the nonlinear run reached.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..core.rhs import OUTPUTS
from ..model import FreeWing, Inputs
from .linearize import INPUT_NAMES, linearize
from .trim import TrimResult

#: Outputs of the step-response figures (paper Figs. 4 and 5, panels a-d).
STEP_OUTPUTS = ("alpha", "theta", "airspeed", "q", "n_z", "n_x", "theta_w", "s")

#: The paper's steps: elevator -0.005 rad (Fig. 4), hinge moment +10 N m (Fig. 5).
PAPER_STEPS = {"elevator": -0.005, "hinge_moment": 10.0}


@dataclass(frozen=True)
class StepResponse:
    """Deviations from trim of :data:`STEP_OUTPUTS` (rad, m/s, rad/s, g) on ``time`` (s);
    stability: that of the nonlinear run (:class:`freewing.simulation.stability.Stability`)."""

    input: str
    amplitude: float
    time: np.ndarray
    nonlinear: dict
    linear: dict
    locked: bool
    end_reason: str = "completed"
    end_message: str = ""
    stability: object = None

    def agreement(self, floor: float = 1e-10) -> dict:
        """Per output: ``max |nonlinear - linear| / max |linear|`` (0 = identical); outputs that
        stay below ``floor`` in both (theta_w and s of a locked wing) count as identical."""
        out = {}
        for k in STEP_OUTPUTS:
            peak = np.max(np.abs(self.linear[k]))
            diff = np.max(np.abs(self.nonlinear[k] - self.linear[k]))
            out[k] = 0.0 if max(peak, diff) < floor else float(diff / peak)
        return out


def _stepped(inputs: Inputs, name: str, amplitude: float) -> Inputs:
    values = {"elevator": inputs.elevator, "thrust": inputs.thrust,
              "hinge_moment": inputs.hinge_moment}  # fmt: skip
    if name not in values:
        raise ValueError(f"step input must be one of {tuple(values)}, got {name!r}")
    values[name] += amplitude
    return Inputs(**values, gust=inputs.gust)


def step_response(
    model: FreeWing, trim: TrimResult, input: str = "elevator", amplitude: float | None = None,
    t_final: float = 30.0, n_points: int = 1501,
) -> StepResponse:
    """Response to a step of ``input`` ("elevator" rad, "thrust" N, "hinge_moment" N m) of
    ``amplitude`` (default: the paper's step) at t = 0 from ``trim``, 0..t_final s."""
    from ..simulation import EndConditions, simulate

    amplitude = PAPER_STEPS.get(input, 0.0) if amplitude is None else float(amplitude)
    if not (np.isfinite(t_final) and t_final > 0.0):
        raise ValueError(f"t_final = {t_final!r} s must be finite and > 0")
    if not np.isfinite(amplitude):
        raise ValueError(f"amplitude = {amplitude!r} must be finite")
    if isinstance(n_points, bool) or int(n_points) != n_points or n_points < 2:
        raise ValueError(f"n_points = {n_points!r} must be an integer >= 2")
    u = _stepped(trim.inputs, input, amplitude)
    x0 = model.state(trim.state)
    _, y0 = model.evaluate(x0, trim.inputs)
    res = simulate(model, x0, t_final, dt=t_final / (int(n_points) - 1), inputs=u,
                   method="dopri5", rtol=1e-9, atol=1e-10,
                   end=EndConditions(min_airspeed=0.0))  # fmt: skip
    t = res.time
    nl = {k: res[k] - y0[k] for k in STEP_OUTPUTS}
    lin = linearize(model, trim)
    U = np.zeros((len(INPUT_NAMES), t.size))
    U[INPUT_NAMES.index(input)] = amplitude
    resp = control.forced_response(lin, T=t, U=U)
    lin_out = {k: resp.outputs[OUTPUTS.index(k)] for k in STEP_OUTPUTS}
    return StepResponse(input, amplitude, t, nl, lin_out, model.locked, res.end_reason,
                        res.end_message, res.stability)  # fmt: skip
