"""The mass-and-geometry parameter vector shared by the derivation and the compiled core.

The symbolic derivation keeps every mass, inertia, position, sweep and dihedral as a symbol, so
one generated module serves every configuration. At run time these symbols are values in one
float64 vector whose order is fixed here (and nowhere else). Sweep and dihedral enter only through
their sines and cosines, which are packed once per configuration instead of once per evaluation.

This module is plain Python (no SymPy): importing it is cheap.
"""

from __future__ import annotations

import math

import numpy as np

#: Names of the entries of the mass-parameter vector, in order. Inertia entries are elements of
#: the inertia *tensor* (angular momentum = J @ omega), i.e. off-diagonals are minus the products
#: of inertia. ``Jf_*`` fuselage about its cg in fuselage axes; ``Jw_*`` right wing half about its
#: cg in right-wing axes; ``h_*`` hinge-line intersection from the fuselage cg (fuselage axes);
#: ``w_*`` right-wing-half cg from the hinge point (right-wing axes); ``g`` gravity (m/s^2).
MASS_PARAMETERS: tuple[str, ...] = (
    "m_f", "Jf_xx", "Jf_yy", "Jf_zz", "Jf_xy", "Jf_xz", "Jf_yz",
    "m_w", "Jw_xx", "Jw_yy", "Jw_zz", "Jw_xy", "Jw_xz", "Jw_yz",
    "h_x", "h_y", "h_z", "w_x", "w_y", "w_z",
    "sin_sweep", "cos_sweep", "sin_dihedral", "cos_dihedral", "g",
)  # fmt: skip

INDEX = {name: i for i, name in enumerate(MASS_PARAMETERS)}

#: Standard gravity, m/s^2 (ISO 80000-3 / CGPM 1901).
STANDARD_GRAVITY = 9.80665


def pack_mass_parameters(
    m_f: float,
    J_f: np.ndarray,
    m_w: float,
    J_w: np.ndarray,
    h: np.ndarray,
    w: np.ndarray,
    sweep: float,
    dihedral: float,
    g: float = STANDARD_GRAVITY,
) -> np.ndarray:
    """Pack masses (kg), inertia tensors (kg m^2), positions (m), angles (rad) and gravity (m/s^2)
    into the vector the generated equations read (order: :data:`MASS_PARAMETERS`)."""
    J_f = np.asarray(J_f, dtype=float)
    J_w = np.asarray(J_w, dtype=float)
    values = (
        m_f, J_f[0, 0], J_f[1, 1], J_f[2, 2], J_f[0, 1], J_f[0, 2], J_f[1, 2],
        m_w, J_w[0, 0], J_w[1, 1], J_w[2, 2], J_w[0, 1], J_w[0, 2], J_w[1, 2],
        h[0], h[1], h[2], w[0], w[1], w[2],
        math.sin(sweep), math.cos(sweep), math.sin(dihedral), math.cos(dihedral), g,
    )  # fmt: skip
    return np.array(values, dtype=np.float64)


def mass_parameters_of(aircraft, g: float = STANDARD_GRAVITY) -> np.ndarray:
    """The mass-parameter vector of a :class:`freewing.config.Aircraft`."""
    return pack_mass_parameters(
        aircraft.fuselage.mass,
        aircraft.fuselage.inertia_matrix,
        aircraft.wing_half.mass,
        aircraft.wing_half.inertia_matrix,
        np.asarray(aircraft.hinge.position, dtype=float),
        np.asarray(aircraft.wing_half.cg, dtype=float),
        aircraft.hinge.sweep,
        aircraft.hinge.dihedral,
        g,
    )
