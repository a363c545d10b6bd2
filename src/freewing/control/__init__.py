"""Flight control of the free-wing aircraft: the paper's PI controllers (sec. IV.B, Table 2),
the extra mechanical hinge damping, and the general (scheduled) state-space controller
(:mod:`freewing.control.statespace`) flown in the compiled loop."""

from .controllers import CONTROLLER_STATES, AlphaController, NzController
from .damping import hinge_force, wing_aerodynamic_damping, with_wing_damping
from .statespace import (
    ControllerError,
    ControllerFileError,
    ControllerMismatchError,
    ControllerSignalError,
    ControllerUnstableError,
    DesignPoint,
    StateSpaceController,
)

__all__ = [
    "CONTROLLER_STATES",
    "AlphaController",
    "ControllerError",
    "ControllerFileError",
    "ControllerMismatchError",
    "ControllerSignalError",
    "ControllerUnstableError",
    "DesignPoint",
    "NzController",
    "StateSpaceController",
    "hinge_force",
    "wing_aerodynamic_damping",
    "with_wing_damping",
]
