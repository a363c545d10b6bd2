"""Nonlinear simulation: compiled fixed-step RK4 and an adaptive reference, with controllers,
gusts and end conditions."""

from .events import REASONS, EndConditions
from .result import CONTROL_NAMES, KEPT_RATE, SimulationResult
from .simulate import DEFAULT_DT, simulate

__all__ = ["CONTROL_NAMES", "DEFAULT_DT", "KEPT_RATE", "REASONS", "EndConditions",
           "SimulationResult", "simulate"]
