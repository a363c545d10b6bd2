"""The aerodynamic reading ``aero_model`` and the constants of the unsteady (indicial) model.

``"quasi-steady"`` (the paper's): every load follows the instantaneous angle of attack.
``"unsteady"``: the thin-airfoil theory of Theodorsen (NACA Report 496, 1935) in the time
domain, strip-wise for each lifting surface (wing halves, tailplane, fin):

- the circulatory lift follows the section's own motion (plunge, pitch, the wing's rotation
  about the hinge; the downwash at the 3/4-chord point) through Wagner's indicial function
  (H. Wagner, ZAMM 5, 1925), in R. T. Jones' two-exponential approximation (NACA Report 681,
  1940; Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, sec. 5-7)
  phi(s) = 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s);
- its response to the gust follows Küssner's function (H. G. Küssner, Luftfahrtforschung 13,
  1936) in R. T. Jones' three-exponential approximation (NACA Report 681, 1940; Bisplinghoff,
  Ashley & Halfman, sec. 5-7) psi(s) = 1 - 0.236 exp(-0.058 s) - 0.513 exp(-0.364 s)
  - 0.171 exp(-2.42 s), the gust front at the section's leading edge: over k = 0.01-1 its
  transform is within 0.022 of the Sears function (W. R. Sears, J. Aeronaut. Sci. 8, 1941),
  against 0.086 for the two-exponential one of Sears & Sparks (1 - 0.5 exp(-0.13 s)
  - 0.5 exp(-s); Leishman, *Principles of Helicopter Aerodynamics*, 2nd ed., 2006, ch. 8);
- the non-circulatory (apparent-mass) loads of the wing halves (Theodorsen's terms in
  h_ddot, alpha_dot, alpha_ddot; Bisplinghoff et al., Eqs. 5-308, 5-309) act through an added
  mass matrix in the equations of motion;

all in semichord time s = 2 V t / c. Each exponential is one state, a lagged angle
``a' = (2 V / c) b (alpha - a)`` (rad), so that the effective angle is
``alpha - sum A (alpha - a)`` and lag states at their steady value (a = alpha) give the
quasi-steady angle exactly.
"""

from __future__ import annotations

from ..errors import ConfigError

#: The readings of the aerodynamic model (``FreeWing(..., aero_model=...)``).
AERO_MODELS: tuple[str, ...] = ("quasi-steady", "unsteady")

#: R. T. Jones (NACA Report 681, 1940) approximation of Wagner's function:
#: phi(s) = 1 - A1 exp(-b1 s) - A2 exp(-b2 s); (A1, b1, A2, b2).
WAGNER_JONES: tuple[float, float, float, float] = (0.165, 0.0455, 0.335, 0.3)
#: R. T. Jones (1940) approximation of Küssner's function (gust front at the leading edge):
#: psi(s) = 1 - sum_j B_j exp(-beta_j s); (B1, beta1, B2, beta2, B3, beta3).
KUSSNER_JONES: tuple[float, ...] = (0.236, 0.058, 0.513, 0.364, 0.171, 2.42)

#: The surfaces with lag states, in the order of the lag block.
LAG_SURFACES: tuple[str, ...] = ("wing_r", "wing_l", "tail", "fin")
#: Lag states per surface: two of Wagner's function (1, 2), three of Küssner's (3, 4, 5).
LAGS_PER_SURFACE = 5
#: Names of the lag states, "lag_<surface>_<k>".
LAG_STATE_NAMES: tuple[str, ...] = tuple(
    f"lag_{s}_{k}" for s in LAG_SURFACES for k in range(1, LAGS_PER_SURFACE + 1))
N_LAG = len(LAG_STATE_NAMES)


def check_aero_model(value) -> str:
    """``value`` if it is one of :data:`AERO_MODELS`, else a ConfigError naming it."""
    if not isinstance(value, str) or value not in AERO_MODELS:
        raise ConfigError(f"aero_model must be one of {', '.join(AERO_MODELS)}, got {value!r}")
    return value
