"""Flight control of the free-wing aircraft: the paper's PI controllers (sec. IV.B, Table 2)
and the extra mechanical hinge damping."""

from .controllers import CONTROLLER_STATES, AlphaController, NzController
from .damping import hinge_force, wing_aerodynamic_damping, with_wing_damping

__all__ = [
    "CONTROLLER_STATES",
    "AlphaController",
    "NzController",
    "hinge_force",
    "wing_aerodynamic_damping",
    "with_wing_damping",
]
