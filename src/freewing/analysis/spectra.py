"""Gust sensitivity in the frequency domain (paper sec. IV.C, Fig. 10): transfer functions from
the gust velocities to the specific accelerations, their power spectral densities in Dryden
turbulence, and the variances, each computed two independent ways.

Configurations (:data:`CONFIGURATIONS`), all trimmed at the same condition with the thrust held
at its trim value:

- ``fixed``: the wing locked at its trim deflection;
- ``free``: the free wing, uncontrolled;
- ``free+alpha``: the elevator holds the fuselage alpha (PI, paper Table 2);
- ``free+alpha+moment``: that, and the hinge moment holds n_z (PI, paper Table 2).

The free wing carries the extra mechanical hinge damping of the trajectories (``damping_factor``
x its aerodynamic damping, paper sec. IV.B: x20). Only the longitudinal motion responds to u
and w gusts of symmetric flight, so the longitudinal subsystem is used (states theta, theta_w,
u, w, q, s; it is stable, unlike the full model with its neutral position and heading).

The gust reaches the tail tau = l / V after the wing (frozen turbulence, Taylor's hypothesis;
l the wing-to-tail distance): H = H_wing + H_tail exp(-j omega tau). The PSD route uses this
exact delay; the Lyapunov route a Pade approximation of it (:data:`PADE_SECTIONS` cascaded
sections of order :data:`PADE_ORDER`, each for a fraction of the delay: a single high-order
Pade realization is too ill-conditioned to be useful beyond order ~6).

Two ways to a variance (issue: they must agree within 1 %):
1. integrate the one-sided PSD S_yy(omega) = |H(j omega)|^2 S_gg(omega) over 0..inf (on a fine
   logarithmic grid with trapezoidal weights);
2. the steady-state covariance of the plant driven by the Dryden shaping filter fed with white
   noise of intensity W (:attr:`freewing.environment.turbulence.Dryden.noise_intensity`):
   A P + P A^T + B W B^T = 0, sigma^2 = C P C^T (e.g. Stengel, *Optimal Control and
   Estimation*, sec. 4.4).
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import schur, solve_continuous_lyapunov

from ..aerodynamics.parameters import AERO_INDEX
from ..control import AlphaController, NzController, with_wing_damping
from ..environment.turbulence import Dryden
from .linearize import linearize, longitudinal
from .study import free_and_fixed

CONFIGURATIONS = ("fixed", "free", "free+alpha", "free+alpha+moment")
GUSTS = ("u", "w")
RESPONSES = ("n_x", "n_z")
PADE_ORDER = 4
PADE_SECTIONS = 4
#: Frequency grid of the PSD integral, rad/s.
INTEGRATION_GRID = np.logspace(-5, 5, 40001)


@dataclass(frozen=True)
class GustModels:
    """Closed-loop longitudinal models of the four configurations and the gust field.

    systems: configuration -> StateSpace with inputs (u_gust, w_gust, u_gust_tail,
    w_gust_tail) and outputs (n_x, n_z, alpha, theta_w, alpha_wing, elevator, hinge_moment);
    delay: wing-to-tail travel time (s); turbulence: the Dryden field.
    """

    systems: dict
    delay: float
    turbulence: Dryden

    def transfer(self, configuration: str, gust: str, response: str, omega) -> np.ndarray:
        """H_{response, gust}(j omega) (g per m/s, or rad per m/s), tail delayed."""
        sys = self.systems[configuration]
        o = sys.output_labels.index(response)
        both = sys.input_labels.index(f"{gust}_gust")
        tail = sys.input_labels.index(f"{gust}_gust_tail")
        Hb, Ht = _freqresp(sys, o, (both, tail), np.asarray(omega, float))
        return Hb + Ht * (np.exp(-1j * np.asarray(omega) * self.delay) - 1.0)

    def psd(self, configuration: str, gust: str, response: str, omega) -> np.ndarray:
        """One-sided auto-PSD of the response to the ``gust`` component, per rad/s (g^2 s/rad
        for n_x, n_z)."""
        H = self.transfer(configuration, gust, response, omega)
        return np.abs(H) ** 2 * self.turbulence.psd(gust, np.asarray(omega, float))

    def variance_psd(self, configuration: str, gust: str, response: str) -> float:
        """Variance by integrating the PSD over 0..inf (g^2)."""
        w = INTEGRATION_GRID
        return float(np.trapezoid(self.psd(configuration, gust, response, w), w))

    def variance_lyapunov(self, configuration: str, gust: str, response: str) -> float:
        """Variance from the Lyapunov equation of plant + Pade delay + Dryden filter (g^2)."""
        sys = self.systems[configuration]
        o = sys.output_labels.index(response)
        both = sys.input_labels.index(f"{gust}_gust")
        tail = sys.input_labels.index(f"{gust}_gust_tail")
        A, B, C = _stable_part(control.ss(sys.A, sys.B[:, [both, tail]], sys.C[[o], :],
                                          sys.D[[o], :][:, [both, tail]]))
        plant_b = control.ss(A, B[:, [0]], C, sys.D[o, both])
        plant_t = control.ss(A, B[:, [1]], C, sys.D[o, tail])
        plant = plant_b + plant_t * (pade_delay(self.delay) - 1)
        f = self.turbulence.shaping_filter(gust)
        total = plant * control.ss(f.A, f.B, f.C, f.D)
        if np.any(np.abs(total.D) > 0):
            raise ValueError("white noise reaches the output directly: the variance is infinite")
        W = self.turbulence.noise_intensity
        P = solve_continuous_lyapunov(total.A, -W * total.B @ total.B.T)
        return float((total.C @ P @ total.C.T)[0, 0])


def _stable_part(sys: control.StateSpace, tol: float = 1e-9):
    """(A11, B1, C1) of the asymptotically stable invariant subspace (ordered real Schur form,
    A = Z T Z^T). A neutral mode (eigenvalue ~ 0) is allowed only if the input does not excite
    it (its block of Z^T B vanishes to the accuracy of the linearization): it then stays at
    rest and drops out. The closed loop with both PI controllers has such a mode: holding alpha
    and n_z = 1 leaves the flight-path angle neutral to first order (n_z = cos gamma). An
    unstable mode always raises: the variance is unbounded."""
    T, Z, k = schur(sys.A, output="real", sort=lambda re, im: re < -tol * max(1.0, abs(im)))
    if k < sys.nstates:
        rest = np.linalg.eigvals(T[k:, k:])
        worst = rest[np.argmax(rest.real)]
        if worst.real > 1e-6:
            raise ValueError(f"the closed loop is unstable (eigenvalue {worst:.4g} 1/s): the "
                             "gust-response variance is unbounded")
        Bz = Z.T @ sys.B
        excited = np.linalg.norm(Bz[k:]) / max(np.linalg.norm(Bz), 1e-300)
        if excited > 1e-5:
            raise ValueError(f"the gust excites a neutral mode (relative input {excited:.2g}): "
                             "its variance is unbounded")
    Bz = Z.T @ sys.B
    return T[:k, :k], Bz[:k], (sys.C @ Z)[:, :k]


def pade_delay(tau: float, order: int = PADE_ORDER, sections: int = PADE_SECTIONS
               ) -> control.StateSpace:
    """exp(-tau s) as ``sections`` cascaded Pade approximants of order ``order`` for tau /
    sections each (the unit-delay approximant realized, then time-scaled: A, B / (tau /
    sections)). The phase error of one section of order n grows like (w tau / sections)^(2n+1)
    (Golub & Van Loan, sec. 11.3), so the cascade extends the accurate band ``sections``-fold
    at no loss of conditioning."""
    num, den = control.pade(1.0, order)
    unit = control.ss(control.tf(num, den))
    h = tau / sections
    sec = control.ss(unit.A / h, unit.B / h, unit.C, unit.D)
    out = sec
    for _ in range(sections - 1):
        out = out * sec
    return out


def _freqresp(sys: control.StateSpace, out: int, inputs, omega: np.ndarray):
    """C (j w I - A)^-1 B + D for one output and a few inputs, via the eigen-decomposition of A
    (fast for thousands of frequencies)."""
    lam, V = np.linalg.eig(sys.A)
    CV = sys.C[out] @ V
    VinvB = np.linalg.solve(V, sys.B[:, list(inputs)])
    res = 1.0 / (1j * omega[:, None] - lam[None, :])
    return [res @ (CV * VinvB[:, k]) + sys.D[out, i] for k, i in enumerate(inputs)]


def gust_models(
    aircraft,
    airspeed: float = 150.0,
    altitude: float = 0.0,
    damping_factor: float = 20.0,
    alpha: AlphaController | None = None,
    nz: NzController | None = None,
    turbulence: Dryden | None = None,
) -> GustModels:
    """Build the four closed-loop configurations (controller gains: paper Table 2 unless
    given) and the gust field (paper: L = 300 m, sigma = 1 m/s, isotropic)."""
    (free, t_free), (fixed, t_fixed) = free_and_fixed(aircraft, airspeed, altitude)
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    alpha = alpha or AlphaController()
    nz = nz or NzController()
    outputs = ["n_x", "n_z", "alpha", "theta_w", "alpha_wing"]
    inputs = ["u_gust", "w_gust", "u_gust_tail", "w_gust_tail"]
    plant_free = longitudinal(linearize(damped, t_free))
    plant_fixed = longitudinal(linearize(fixed, t_fixed))
    ca, cn = alpha.state_space(), nz.state_space()
    systems = {
        "fixed": _close(plant_fixed, [], inputs, outputs),
        "free": _close(plant_free, [], inputs, outputs),
        "free+alpha": _close(plant_free, [ca], inputs, outputs),
        "free+alpha+moment": _close(plant_free, [ca, cn], inputs, outputs),
    }
    delay = damped.arrays.ap[AERO_INDEX["downwash_arm"]] / airspeed
    turb = turbulence or Dryden(length_scale=300.0, sigma=1.0, airspeed=airspeed)
    return GustModels(systems, float(delay), turb)


def _close(plant, controllers, inputs, outputs) -> control.StateSpace:
    """Interconnect plant and controllers by signal name; unused plant inputs held at zero."""
    ctrl_out = [c.output_labels[0] for c in controllers]
    sig = {"elevator": "elevator", "hinge_moment": "hinge_moment"}
    outlist = outputs + [sig[k] for k in ("elevator", "hinge_moment") if k in ctrl_out]
    sys = control.interconnect([plant, *controllers], inplist=inputs, outlist=outlist,
                               inputs=inputs, outputs=outlist, check_unused=False,
                               name="+".join([plant.name] + [c.name for c in controllers]))
    return sys


def variance_table(models: GustModels) -> list[dict]:
    """One row per configuration and gust component: the n_x and n_z variances (g^2) by the
    PSD integral and by the Lyapunov equation."""
    rows = []
    for conf in CONFIGURATIONS:
        for gust in GUSTS:
            rows.append({
                "configuration": conf, "gust": gust,
                "var_nx_psd": models.variance_psd(conf, gust, "n_x"),
                "var_nx_lyapunov": models.variance_lyapunov(conf, gust, "n_x"),
                "var_nz_psd": models.variance_psd(conf, gust, "n_z"),
                "var_nz_lyapunov": models.variance_lyapunov(conf, gust, "n_z"),
            })  # fmt: skip
    return rows
