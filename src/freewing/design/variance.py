"""Closed loops and gust variances of a design point, assembled with plain NumPy.

The same quantities as :mod:`freewing.analysis.spectra` (which builds them with
python-control's interconnections and one Lyapunov equation per output and gust), computed
here once per gust component for both outputs, about ten times faster; tests/test_design.py
checks the two against each other.

Closed loop with strictly proper controllers K_i (A_k, B_k, C_k, D_k = 0) that read plant
outputs y_k = C_y x + D_yu u + D_yg w and drive plant inputs u = C_k x_k::

    A_cl = [[A, B_u C_k], [B_k C_y, A_k + B_k D_yu C_k]],  B_cl = [[B_g], [B_k D_yg]],
    C_cl = [C_o, D_ou C_k],  D_cl = D_og.

Gust variance (paper sec. IV.C; Stengel, *Optimal Control and Estimation*, sec. 4.4): the
gust g reaches the tail tau = l / V after the wing, H = H_wing+tail + H_tail (e^{-s tau} - 1)
with e^{-s tau} by its Pade approximant (order :data:`freewing.analysis.spectra.PADE_ORDER`);
g is the Dryden shaping filter's output driven by white noise of intensity W
(:attr:`freewing.environment.turbulence.Dryden.noise_intensity`). With the augmented system
(plant, delay, filter) A P + P A^T + B W B^T = 0 and sigma_y^2 = C_y P C_y^T for every output y.
"""

from __future__ import annotations

import control
import numpy as np
from scipy.linalg import block_diag, schur, solve_continuous_lyapunov

from ..analysis.spectra import PADE_ORDER, pade_delay

#: Neutral modes (Re lambda >= -tol max(1, |Im lambda|)) are dropped only if the gust's
#: relative input into them is below this (finite-difference Jacobians resolve ~1e-10 of each
#: entry, so an unexcited mode shows up to ~1e-7 of input).
EXCITATION_TOL = 1e-6


def closed_loop(plant: control.StateSpace, controllers, inputs, outputs) -> control.StateSpace:
    """``plant`` with strictly proper ``controllers`` (each one input and one output, named
    after plant signals) in the loop; inputs/outputs: plant signal names kept outside."""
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
    return control.ss(A, B, C, P.D[np.ix_(io, ig)], states=states, inputs=list(inputs),
                      outputs=list(outputs), name="closed_loop")  # fmt: skip


def gust_variances(loop: control.StateSpace, delay: float, turbulence,
                   gusts=("u", "w")) -> dict[tuple[str, str], float]:
    """{(output, gust): variance} of every output of ``loop`` (inputs ``<g>_gust`` at wing
    and tail together and ``<g>_gust_tail`` at the tail only) for each gust component.
    Raises ValueError if the gust excites a mode that is not asymptotically stable."""
    n = loop.nstates
    pade = pade_delay(delay, PADE_ORDER)
    Ad, Bd, Cd, Dd = pade.A, pade.B, pade.C, float(pade.D[0, 0])
    out = {}
    for g in gusts:
        b = loop.input_labels.index(f"{g}_gust")
        t = loop.input_labels.index(f"{g}_gust_tail")
        f = turbulence.shaping_filter(g)
        Bb, Bt, Db, Dt = loop.B[:, [b]], loop.B[:, [t]], loop.D[:, [b]], loop.D[:, [t]]
        nd, nf = Ad.shape[0], f.nstates
        A = np.zeros((n + nd + nf, n + nd + nf))
        A[:n, :n] = loop.A
        A[:n, n:n + nd] = Bt @ Cd
        A[:n, n + nd:] = (Bb + Bt * (Dd - 1.0)) @ f.C
        A[n:n + nd, n:n + nd] = Ad
        A[n:n + nd, n + nd:] = Bd @ f.C
        A[n + nd:, n + nd:] = f.A
        B = np.vstack([np.zeros((n + nd, 1)), f.B])
        C = np.hstack([loop.C, Dt @ Cd, (Db + Dt * (Dd - 1.0)) @ f.C])
        A, B, C = _stable_part(A, B, C, g)
        P = solve_continuous_lyapunov(A, -turbulence.noise_intensity * (B @ B.T))
        for i, name in enumerate(loop.output_labels):
            out[name, g] = float(C[i] @ P @ C[i])
    return out


def _stable_part(A, B, C, gust, tol=1e-9):
    """(A11, B1, C1) on the asymptotically stable invariant subspace (ordered real Schur form);
    the rest must not be excited by the input (relative size of its block of Z^T B)."""
    T, Z, k = schur(A, output="real", sort=lambda re, im: re < -tol * max(1.0, abs(im)))
    Bz, Cz = Z.T @ B, C @ Z
    if k < A.shape[0]:
        excited = np.linalg.norm(Bz[k:]) / max(np.linalg.norm(Bz), 1e-300)
        if excited > EXCITATION_TOL:
            raise ValueError(f"the {gust} gust excites a mode that is not asymptotically stable "
                             f"(relative input {excited:.2g}): its variance is unbounded")
    return T[:k, :k], Bz[:k], Cz[:, :k]
