"""Gust sensitivity in the frequency domain (paper sec. IV.C, Fig. 10): transfer functions from
the gust velocities to the specific accelerations, their power spectral densities in Dryden
turbulence, and the variances, each computed two independent ways.

Configurations (:data:`CONFIGURATIONS`), all trimmed at the same condition, thrust frozen at its
trim value (the reading of the paper's Fig. 10) or holding n_x (``thrust="held"``, the paper's
trajectories' thrust compensating drag, :class:`freewing.control.thrust.ThrustNxController`):

- ``fixed``: the wing locked at its trim deflection;
- ``free``: the free wing, uncontrolled;
- ``free+alpha``: the elevator holds the fuselage alpha (PI, paper Table 2);
- ``free+alpha+nz``: that, and the hinge moment holds n_z (PI, paper Table 2).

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

from dataclasses import dataclass, field

import control
import numpy as np
from scipy.linalg import block_diag, schur, solve_continuous_lyapunov

from ..aerodynamics.parameters import AERO_INDEX
from ..control import AlphaController, NzController, with_wing_damping
from ..control.thrust import ThrustNxController
from ..environment.turbulence import Dryden
from ..errors import ConfigError, FreewingError
from .linearize import linearize, longitudinal
from .study import free_and_fixed

CONFIGURATIONS = ("fixed", "free", "free+alpha", "free+alpha+nz")
GUSTS = ("u", "w")
RESPONSES = ("n_x", "n_z")
#: How thrust acts in the gust analysis: "frozen" at trim (the paper's Fig. 10 as reproduced)
#: or "held" (thrust holds n_x, :class:`freewing.control.thrust.ThrustNxController`).
THRUST_READINGS = ("frozen", "held")
#: Lowest frequency a reduced-g arc resolves, rad/s: 2 pi / 20 s, the arc of the reference
#: mission (docs/mission.md, 21 s); the variance "a flight sees" is the PSD integral above it
#: (:func:`band_variance_table`).
FLIGHT_BAND = 2.0 * np.pi / 20.0
PADE_ORDER = 4
PADE_SECTIONS = 4
#: Relative gust input into a neutral mode below which it counts as unexcited (the
#: finite-difference Jacobians resolve ~1e-10 of each entry; unexcited modes show ~1e-7).
EXCITATION_TOL = 1e-5
#: Frequency grid of the PSD integral, rad/s.
INTEGRATION_GRID = np.logspace(-5, 5, 40001)


@dataclass(frozen=True)
class GustModels:
    """Closed-loop longitudinal models of the four configurations and the gust field.

    systems: configuration -> StateSpace with inputs (u_gust, w_gust, u_gust_tail,
    w_gust_tail) and outputs (n_x, n_z, alpha, theta_w, alpha_wing);
    delay: wing-to-tail travel time (s); turbulence: the Dryden field.
    """

    systems: dict
    delay: float
    turbulence: Dryden
    _lyapunov: dict = field(default_factory=dict, repr=False, compare=False)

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
        key = (configuration, gust)
        if key not in self._lyapunov:
            self._lyapunov[key] = gust_variances(self.systems[configuration], self.delay,
                                                 self.turbulence, (gust,))  # fmt: skip
        return self._lyapunov[key][response, gust]


def closed_loop(plant: control.StateSpace, controllers, inputs, outputs) -> control.StateSpace:
    """``plant`` with strictly proper ``controllers`` (each one input and one output, named
    after plant signals) in the loop; ``inputs``/``outputs``: plant signal names kept outside.
    With controllers K_i (A_k, B_k, C_k, D_k = 0) reading y_k = C_y x + D_yu u + D_yg w and
    driving u = C_k x_k::

        A_cl = [[A, B_u C_k], [B_k C_y, A_k + B_k D_yu C_k]],  B_cl = [[B_g], [B_k D_yg]],
        C_cl = [C_o, D_ou C_k],  D_cl = D_og.
    """
    P = plant
    iu = [P.input_labels.index(k.output_labels[0]) for k in controllers]
    iy = [P.output_labels.index(k.input_labels[0]) for k in controllers]
    ig = [P.input_labels.index(s) for s in inputs]
    io = [P.output_labels.index(s) for s in outputs]
    if any(np.any(k.D) for k in controllers):
        raise ValueError("closed_loop: the controllers must be strictly proper (D = 0)")
    Ak = block_diag(*(k.A for k in controllers)) if controllers else np.zeros((0, 0))
    Bk = block_diag(*(k.B for k in controllers)) if controllers else np.zeros((0, 0))
    Ck = block_diag(*(k.C for k in controllers)) if controllers else np.zeros((0, 0))
    Bu, Cy, Dyu = P.B[:, iu], P.C[iy], P.D[np.ix_(iy, iu)]
    A = np.block([[P.A, Bu @ Ck], [Bk @ Cy, Ak + Bk @ Dyu @ Ck]])
    B = np.vstack([P.B[:, ig], Bk @ P.D[np.ix_(iy, ig)]])
    C = np.hstack([P.C[io], P.D[np.ix_(io, iu)] @ Ck])
    states = list(P.state_labels) + [s for k in controllers for s in k.state_labels]
    name = "+".join([P.name] + [k.name for k in controllers])
    return control.ss(A, B, C, P.D[np.ix_(io, ig)], states=states, inputs=list(inputs),
                      outputs=list(outputs), name=name)  # fmt: skip


def gust_variances(loop: control.StateSpace, delay: float, turbulence, gusts=GUSTS
                   ) -> dict[tuple[str, str], float]:
    """{(output, gust): variance} of every output of ``loop`` (inputs ``<g>_gust`` at wing
    and tail together, ``<g>_gust_tail`` at the tail only) for each gust component: one
    Lyapunov equation per gust for all outputs. The loop is first reduced to its stable part
    (:func:`_stable_part`), then augmented with the delayed tail channel (:func:`pade_delay`)
    and the Dryden shaping filter driven by white noise of intensity W:
    A P + P A^T + B W B^T = 0, sigma_y^2 = C_y P C_y^T."""
    pade = pade_delay(delay)
    Ad, Bd, Cd, Dd = pade.A, pade.B, pade.C, float(pade.D[0, 0])
    out = {}
    for g in gusts:
        cols = [loop.input_labels.index(f"{g}_gust"), loop.input_labels.index(f"{g}_gust_tail")]
        A0, B0, C0 = _stable_part(loop.A, loop.B[:, cols], loop.C)
        n, nd = A0.shape[0], Ad.shape[0]
        Bb, Bt = B0[:, [0]], B0[:, [1]]
        Db, Dt = loop.D[:, [cols[0]]], loop.D[:, [cols[1]]]
        f = turbulence.shaping_filter(g)
        nf = f.nstates
        A = np.zeros((n + nd + nf, n + nd + nf))
        A[:n, :n] = A0
        A[:n, n:n + nd] = Bt @ Cd
        A[:n, n + nd:] = (Bb + Bt * (Dd - 1.0)) @ f.C
        A[n:n + nd, n:n + nd] = Ad
        A[n:n + nd, n + nd:] = Bd @ f.C
        A[n + nd:, n + nd:] = f.A
        B = np.vstack([np.zeros((n + nd, 1)), f.B])
        C = np.hstack([C0, Dt @ Cd, (Db + Dt * (Dd - 1.0)) @ f.C])
        P = solve_continuous_lyapunov(A, -turbulence.noise_intensity * (B @ B.T))
        for i, name in enumerate(loop.output_labels):
            out[name, g] = float(C[i] @ P @ C[i])
    return out


class UnstableLoopError(FreewingError, ValueError):
    """A closed loop with an unstable mode: its gust-response spectra and variances do not
    exist (a one-line message naming the configuration and the eigenvalue)."""


def unstable_configurations(models: GustModels, tol: float = 1e-6) -> dict[str, complex]:
    """{configuration: its most unstable eigenvalue (1/s)} of every closed loop of ``models``
    with an eigenvalue of real part > ``tol``. Such a loop has no stationary gust response:
    its variances are unbounded (Lyapunov NaN in :func:`variance_table`), and its "PSD" is the
    frequency-domain ``|H(j omega)|^2 S_gg`` that the paper's method computes whatever the
    stability."""
    out = {}
    for name, sys in models.systems.items():
        eig = np.linalg.eigvals(sys.A)
        worst = eig[np.argmax(eig.real)]
        if worst.real > tol:
            out[name] = complex(worst)
    return out


def _stable_part(A, B, C, tol: float = 1e-9):
    """(A11, B1, C1) of the asymptotically stable invariant subspace of (A, B, C) (ordered real
    Schur form, A = Z T Z^T). A neutral mode (eigenvalue ~ 0) is allowed only if the input does
    not excite it (its block of Z^T B vanishes to the accuracy of the linearization,
    :data:`EXCITATION_TOL`): it then stays at rest and drops out. The closed loop with both PI
    controllers has such a mode: holding alpha and n_z = 1 leaves the flight-path angle neutral
    to first order (n_z = cos gamma). An unstable mode always raises: the variance is
    unbounded."""
    T, Z, k = schur(A, output="real", sort=lambda re, im: re < -tol * max(1.0, abs(im)))
    Bz = Z.T @ B
    if k < A.shape[0]:
        rest = np.linalg.eigvals(T[k:, k:])
        worst = rest[np.argmax(rest.real)]
        if worst.real > 1e-6:
            raise UnstableLoopError(f"the closed loop is unstable (eigenvalue {worst:.4g} 1/s): "
                                    "the gust-response variance is unbounded")
        excited = np.linalg.norm(Bz[k:]) / max(np.linalg.norm(Bz), 1e-300)
        if excited > EXCITATION_TOL:
            raise ValueError(f"the gust excites a neutral mode (relative input {excited:.2g}): "
                             "its variance is unbounded")
    return T[:k, :k], Bz[:k], (C @ Z)[:, :k]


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
    aero_model: str = "quasi-steady",
    thrust: str = "frozen",
) -> GustModels:
    """Build the four closed-loop configurations (controller gains: paper Table 2 unless
    given) and the gust field (paper: L = 300 m, sigma = 1 m/s, isotropic). ``aero_model``:
    the aerodynamic reading (:data:`freewing.aerodynamics.AERO_MODELS`; the paper's
    quasi-steady by default); the unsteady one keeps the lag states of wing and tailplane in
    the longitudinal models, and the extra hinge damping is the quasi-steady one's (the same
    damper). ``thrust`` (:data:`THRUST_READINGS`): "frozen" at trim (the reading of the
    paper's Fig. 10), or "held": thrust holds n_x in every configuration
    (:class:`freewing.control.thrust.ThrustNxController`, the paper's trajectories' "thrust
    compensating drag")."""
    if thrust not in THRUST_READINGS:
        raise ConfigError(f"thrust = {thrust!r} is unknown: expected one of "
                          f"{', '.join(THRUST_READINGS)}")  # fmt: skip
    (free, t_free), (fixed, t_fixed) = free_and_fixed(aircraft, airspeed, altitude,
                                                      aero_model=aero_model)  # fmt: skip
    damped = with_wing_damping(free, damping_factor, t_free.state, t_free.inputs)
    alpha = alpha or AlphaController()
    nz = nz or NzController()
    outputs = ["n_x", "n_z", "alpha", "theta_w", "alpha_wing"]
    inputs = ["u_gust", "w_gust", "u_gust_tail", "w_gust_tail"]
    plant_free = longitudinal(linearize(damped, t_free))
    plant_fixed = longitudinal(linearize(fixed, t_fixed))
    ca, cn = alpha.state_space(), nz.state_space()
    ct = [ThrustNxController.for_aircraft(aircraft).state_space()] if thrust == "held" else []
    systems = {
        "fixed": closed_loop(plant_fixed, ct, inputs, outputs),
        "free": closed_loop(plant_free, ct, inputs, outputs),
        "free+alpha": closed_loop(plant_free, [ca, *ct], inputs, outputs),
        "free+alpha+nz": closed_loop(plant_free, [ca, cn, *ct], inputs, outputs),
    }
    delay = damped.arrays.ap[AERO_INDEX["downwash_arm"]] / airspeed
    turb = turbulence or Dryden(length_scale=300.0, sigma=1.0, airspeed=airspeed)
    return GustModels(systems, float(delay), turb)


def variance_table(models: GustModels) -> list[dict]:
    """One row per configuration and gust component: the n_x and n_z variances (g^2) by the
    PSD integral and by the Lyapunov equation. A configuration with an unstable mode has no
    bounded variance: its Lyapunov entries are NaN, and its PSD integral is that of the
    transfer function ``|H(j omega)|^2 S_gg`` (what the paper's frequency-domain method computes
    whatever the stability)."""

    def lyapunov(conf, gust, response):
        try:
            return models.variance_lyapunov(conf, gust, response)
        except ValueError:  # unstable, or a neutral mode excited: unbounded
            return float("nan")

    rows = []
    for conf in CONFIGURATIONS:
        for gust in GUSTS:
            rows.append({
                "configuration": conf, "gust": gust,
                "var_nx_psd": models.variance_psd(conf, gust, "n_x"),
                "var_nx_lyapunov": lyapunov(conf, gust, "n_x"),
                "var_nz_psd": models.variance_psd(conf, gust, "n_z"),
                "var_nz_lyapunov": lyapunov(conf, gust, "n_z"),
            })  # fmt: skip
    return rows


def band_variance_table(models: GustModels, omega_min: float = FLIGHT_BAND) -> list[dict]:
    """One row per configuration and gust component: the n_x and n_z variances (g^2) of the
    PSD integral over omega >= ``omega_min`` (rad/s; default :data:`FLIGHT_BAND`), what a
    flight of 2 pi / omega_min s sees (slower motion is a trend over one arc, not a
    fluctuation), beside the whole variance (:func:`variance_table`, PSD route). An unstable
    configuration is NaN."""
    w = INTEGRATION_GRID[INTEGRATION_GRID >= omega_min]
    weights = np.zeros_like(w)
    weights[1:] += 0.5 * np.diff(w)
    weights[:-1] += 0.5 * np.diff(w)
    unstable = unstable_configurations(models)
    rows = []
    for conf in CONFIGURATIONS:
        for gust in GUSTS:
            row = {"configuration": conf, "gust": gust, "omega_min_rad_s": float(omega_min)}
            for resp, key in (("n_x", "var_nx_band"), ("n_z", "var_nz_band")):
                row[key] = (float("nan") if conf in unstable
                            else float(weights @ models.psd(conf, gust, resp, w)))
            rows.append(row)
    return rows
