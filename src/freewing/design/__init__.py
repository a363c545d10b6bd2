"""Design studies of the free-wing aircraft (issue 7; paper sec. V: "the design of the UAV
should be optimized, using the tools presented in this paper"): grid sweeps with
sensitivities, constrained optimisation of the gust response, and verification of an optimum
in the nonlinear model::

    from freewing.design import Design, Study, parse_grid, sweep
    base = Design.reference()
    res = sweep([parse_grid("sweep=0:30:7", base.aircraft)], base, Study("free+alpha"))
    res.table, res.best(), res.sensitivity
"""

from .evaluate import CONFIGURATIONS, METRICS, Design, Evaluator, Study
from .optimize import OptimizationResult, optimize
from .parameters import SHORTCUTS, Parameter, apply, parameter, parse_bounds, parse_grid
from .sweep import SweepResult, sensitivities, sweep
from .verify import Verification, verify_in_nonlinear

__all__ = [
    "CONFIGURATIONS",
    "METRICS",
    "SHORTCUTS",
    "Design",
    "Evaluator",
    "OptimizationResult",
    "Parameter",
    "Study",
    "SweepResult",
    "Verification",
    "apply",
    "optimize",
    "parameter",
    "parse_bounds",
    "parse_grid",
    "sensitivities",
    "sweep",
    "verify_in_nonlinear",
]
