"""Nonlinear simulation: compiled error-controlled Dormand-Prince 5(4) (default), compiled
fixed-step RK4 and an adaptive reference, with controllers,
gusts and end conditions."""

from .events import REASONS, EndConditions
from .result import CONTROL_NAMES, SimulationResult
from .simulate import (
                       DEFAULT_DT,
                       DEFAULT_OUTPUT_DT,
                       DEFAULT_RTOL,
                       METHODS,
                       default_max_steps,
                       simulate,
)

__all__ = ["CONTROL_NAMES", "DEFAULT_DT", "DEFAULT_OUTPUT_DT", "DEFAULT_RTOL", "METHODS",
           "REASONS", "EndConditions", "SimulationResult", "default_max_steps", "simulate"]
