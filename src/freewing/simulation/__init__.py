"""Nonlinear simulation: compiled error-controlled Dormand-Prince 5(4) (default), compiled
fixed-step RK4 and an adaptive reference, with controllers (longitudinal, lateral and the
fixed-wing elevator n_z loop, :mod:`freewing.simulation.loop`), gusts, end conditions and
manoeuvre schedules (the phases of a parabolic flight, :mod:`freewing.simulation.maneuver`)."""

from .events import REASONS, EndConditions
from .result import CONTROL_NAMES, KEPT_RATE, SimulationResult
from .simulate import (
                       DEFAULT_DT,
                       DEFAULT_OUTPUT_DT,
                       DEFAULT_RTOL,
                       METHODS,
                       default_max_steps,
                       simulate,
)

__all__ = ["CONTROL_NAMES", "DEFAULT_DT", "DEFAULT_OUTPUT_DT", "DEFAULT_RTOL", "KEPT_RATE",
           "METHODS", "REASONS", "EndConditions", "SimulationResult", "default_max_steps",
           "simulate"]
