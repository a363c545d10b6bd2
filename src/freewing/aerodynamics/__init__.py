"""Aerodynamic coefficients of the aircraft: estimates from the geometry where the file leaves
them out (:mod:`.estimation`, DATCOM lift slope, downwash, Munk body moment) and the packed
parameter vector of the compiled loads (:mod:`.parameters`)."""

from .estimation import AeroCoefficients, resolve
from .parameters import AERO_INDEX, AERO_PARAMETERS, aero_parameters_of

__all__ = ["AERO_INDEX", "AERO_PARAMETERS", "AeroCoefficients", "aero_parameters_of", "resolve"]
