"""Analysis about a trimmed flight condition (paper sec. IV.A, IV.C): trim, linearization,
eigenmotions, step responses, and the gust transfer functions, PSDs and variances::

    from freewing.analysis import trim, linearize, modes
    tr = trim(model, airspeed=150.0)
    for m in modes(linearize(model, tr)):
        print(m.name, m.damping, m.natural_frequency)

The function names shadow their modules' names on the package (``freewing.analysis.trim`` is
the function); import a module's other names from the module itself
(``from freewing.analysis.trim import trim_state``).
"""

from .linearize import INPUT_NAMES, LINEAR_OUTPUTS, linearize, longitudinal, subsystem
from .modes import ZERO_EIG, Mode, find, modes
from .spectra import CONFIGURATIONS, GustModels, closed_loop, gust_models, variance_table
from .step import PAPER_STEPS, STEP_OUTPUTS, StepResponse, step_response
from .study import free_and_fixed, free_and_fixed_modes, step_responses
from .trim import TrimError, TrimResult, trim

__all__ = [
    "CONFIGURATIONS",
    "INPUT_NAMES",
    "LINEAR_OUTPUTS",
    "PAPER_STEPS",
    "STEP_OUTPUTS",
    "ZERO_EIG",
    "GustModels",
    "Mode",
    "StepResponse",
    "TrimError",
    "TrimResult",
    "closed_loop",
    "find",
    "free_and_fixed",
    "free_and_fixed_modes",
    "gust_models",
    "linearize",
    "longitudinal",
    "modes",
    "step_response",
    "step_responses",
    "subsystem",
    "trim",
    "variance_table",
]
