"""Controller synthesis for gust rejection (issue 26): the generalized plant about a trim
(:func:`generalized_plant`), designs by python-control and slycot against the full-information
H2 bound (:mod:`freewing.synthesis.designs`), their linear verdicts (disk margins, actuator
use, sigma(n_z)) and the controller files they are written as."""

from .plant import CONTROLS, MEASUREMENTS, GeneralizedPlant, generalized_plant

__all__ = ["CONTROLS", "MEASUREMENTS", "GeneralizedPlant", "generalized_plant"]
