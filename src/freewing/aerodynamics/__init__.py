"""Aerodynamic coefficients of the aircraft: estimates from the geometry where the file leaves
them out (:mod:`.estimation`, DATCOM lift slope, downwash, Munk body moment) and the packed
parameter vector of the compiled loads (:mod:`.parameters`), and the aerodynamic reading
``aero_model`` with the constants of its unsteady model (:mod:`.unsteady`)."""

from .estimation import AeroCoefficients, resolve
from .parameters import AERO_INDEX, AERO_PARAMETERS, aero_parameters_of
from .unsteady import AERO_MODELS, LAG_STATE_NAMES

__all__ = ["AERO_INDEX", "AERO_MODELS", "AERO_PARAMETERS", "AeroCoefficients", "LAG_STATE_NAMES",
           "aero_parameters_of", "resolve"]
