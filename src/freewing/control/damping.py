"""Extra mechanical hinge damping as a multiple of the wing's aerodynamic damping.

The paper (sec. IV.B) raises the poorly damped wing mode's damping "by a factor of 20 by
applying additional mechanical damping to the wing". The wing's aerodynamic damping about the
hinge is c_aero = -dF_s/ds at a flight condition, F_s the generalized aerodynamic force of the
hinge coordinate (row 7 of the applied forces of Eq. 15, N m) and s the hinge rate (rad/s): a
central finite difference of the compiled aerodynamic model (:func:`freewing.core.aero.
aero_forces`; F_s is linear in s to within the small-angle change of the local airflow, so the
difference is exact to rounding for the default step).
"""

from __future__ import annotations

import numpy as np

from ..core.aero import N_DIAG, aero_forces
from ..model import FreeWing, Inputs


def hinge_force(model: FreeWing, x, inputs: Inputs | None = None) -> float:
    """F_s (N m): generalized aerodynamic force about the hinge at state x (14,; of an
    unsteady model its 14 plant states: the quasi-steady loads, so that the paper's extra
    damper is the same under either aerodynamic reading) and inputs (None = all zero)."""
    if not model.aerodynamics:
        raise ValueError("hinge_force needs the aerodynamic model (aerodynamics=True)")
    a = model.arrays
    F = np.zeros(7)
    ctrl = (inputs or Inputs()).as_array()
    aero_forces(model.state(x)[:14], ctrl, a.JRC, a.JLC, a.RRC, a.RLC, a.ap, F, np.zeros(7),
                np.zeros(N_DIAG))  # fmt: skip
    return float(F[6])


def wing_aerodynamic_damping(model: FreeWing, x, inputs: Inputs | None = None,
                             ds: float = 1e-2) -> float:
    """c_aero = -(F_s(s + ds) - F_s(s - ds)) / (2 ds), N m s/rad, at state x (e.g. a trim)."""
    x = np.array(x, dtype=np.float64)
    xp, xm = x.copy(), x.copy()
    xp[13] += ds
    xm[13] -= ds
    return -(hinge_force(model, xp, inputs) - hinge_force(model, xm, inputs)) / (2.0 * ds)


def with_wing_damping(model: FreeWing, factor: float, x,
                      inputs: Inputs | None = None) -> FreeWing:
    """A copy of ``model`` whose mechanical hinge damping is its own plus ``factor`` times the
    wing's aerodynamic damping at (x, inputs): damping = c_mech + factor c_aero (the paper's
    "x20" is factor = 20; whether the paper meant total = 20 c_aero, i.e. factor 19, is not
    stated -- the 5 % difference is immaterial to its results)."""
    if not (np.isfinite(factor) and factor >= 0.0):
        raise ValueError(f"damping factor must be finite and >= 0, got {factor!r}")
    return model.variant(damping=model.damping + factor * wing_aerodynamic_damping(model, x,
                                                                                  inputs))
