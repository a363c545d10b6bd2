"""The public free-wing model: configuration in, state derivatives and energies out.

State order (paper Eqs. 7 and 9): ``(x, y, z, phi, theta, psi, theta_w, u, v, w, p, q, r, s)``
- NED position of the fuselage cg (m), 3-2-1 Euler angles of the fuselage (rad), hinge angle
(rad, positive increasing wing incidence), inertial velocity of the fuselage cg in fuselage axes
(m/s), inertial angular velocity of the fuselage in fuselage axes (rad/s), hinge rate (rad/s).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .equations.parameters import STANDARD_GRAVITY, mass_parameters_of

STATE_NAMES: tuple[str, ...] = (
    "x", "y", "z", "phi", "theta", "psi", "theta_w", "u", "v", "w", "p", "q", "r", "s",
)  # fmt: skip


@dataclass(frozen=True)
class Inputs:
    """Control and disturbance inputs.

    elevator: rad, positive trailing edge down. thrust: N, along the fuselage x axis.
    hinge_moment: N m, motor torque about the hinge axis, positive increasing theta_w, acting on
    both wing halves together with its reaction on the fuselage.
    gust: (u_g, v_g, w_g) wind velocity in m/s, geodetic (NED) axes; the air velocity of a point
    is its inertial velocity minus the wind.
    """

    elevator: float = 0.0
    thrust: float = 0.0
    hinge_moment: float = 0.0
    gust: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))

    def as_array(self) -> np.ndarray:
        """(elevator, thrust, hinge_moment, u_g, v_g, w_g) as float64."""
        return np.array([self.elevator, self.thrust, self.hinge_moment, *self.gust], float)


class MechanicalModel:
    """Coefficient arrays of one configuration's equations of motion (computed once)."""

    def __init__(self, aircraft, g: float = STANDARD_GRAVITY):
        from .core import eom

        self.aircraft = aircraft
        self.g = float(g)
        self.mp = mass_parameters_of(aircraft, g)
        self.MC = np.empty((5, 7, 7))
        self.GC = np.empty((5, 7, 3))
        self.FC = np.empty((5, 3))
        eom.mass_matrix_coefficients(self.mp, self.MC)
        eom.gravity_coefficients(self.mp, self.GC)
        eom.first_moment_coefficients(self.mp, self.FC)
        self.total_mass = aircraft.total_mass
        self.damping = aircraft.hinge.damping


class FreeWing:
    """Free-wing aircraft: fuselage and two mechanically linked wing halves, 7 DOF.

    ``FreeWing(aircraft)`` is the full model; ``aerodynamics=False`` keeps the mechanics only
    (gravity, thrust along x_f through the fuselage cg, hinge torque and hinge damping).
    ``locked_theta_w`` (rad) gives the same aircraft with its wing locked at that hinge angle:
    6 DOF, same 14-state interface, theta_w and s held (their derivatives are zero and the
    values passed in x are replaced by the locked ones). Use :meth:`fixed_wing`.
    """

    def __init__(
        self,
        aircraft,
        aerodynamics: bool = True,
        locked_theta_w: float | None = None,
        g: float = STANDARD_GRAVITY,
    ):
        if aerodynamics:
            raise NotImplementedError("aerodynamics arrive with the aerodynamic model")
        self.aircraft = aircraft
        self.aerodynamics = aerodynamics
        self.locked_theta_w = None if locked_theta_w is None else float(locked_theta_w)
        self.mech = MechanicalModel(aircraft, g)

    @property
    def locked(self) -> bool:
        return self.locked_theta_w is not None

    def fixed_wing(self, theta_w: float) -> FreeWing:
        """The same aircraft with the wing locked at hinge angle ``theta_w`` (rad)."""
        return FreeWing(self.aircraft, self.aerodynamics, theta_w, self.mech.g)

    def _state(self, x) -> np.ndarray:
        x = np.array(x, dtype=np.float64)
        if x.shape != (14,):
            raise ValueError(f"state must have shape (14,) in order {STATE_NAMES}, got {x.shape}")
        if self.locked:
            x[6] = self.locked_theta_w
            x[13] = 0.0
        return x

    def generalized_forces(self, x, inputs: Inputs = Inputs()) -> np.ndarray:
        """Applied generalized forces F_omega (7,) (N, N m) in the directions of
        (u, v, w, p, q, r, s), gravity excluded (paper Eq. 15 right-hand side)."""
        x = self._state(x)
        F = np.zeros(7)
        F[0] = inputs.thrust
        F[6] = inputs.hinge_moment - self.mech.damping * x[13]
        return F

    def derivatives(self, x, inputs: Inputs = Inputs()) -> np.ndarray:
        """State derivative (14,) of the nonlinear equations of motion (paper Eqs. 15-16)."""
        from .core import eom

        x = self._state(x)
        xdot = np.empty(14)
        F = self.generalized_forces(x, inputs)
        eom.state_derivative(x, F, self.mech.MC, self.mech.GC, self.locked, xdot)
        return xdot

    def mass_matrix(self, theta_w: float) -> np.ndarray:
        """M(theta_w) (7, 7): T = 1/2 omega^T M omega."""
        from .core import eom

        M = np.empty((7, 7))
        eom.mass_matrix(float(theta_w), self.mech.MC, M)
        return M

    def energy(self, x) -> float:
        """Kinetic + potential energy (J), potential zero at z = 0 (NED, z down)."""
        from .core import eom

        x = self._state(x)
        return float(eom.energy(x, self.mech.MC, self.mech.FC, self.mech.total_mass, self.mech.g))
