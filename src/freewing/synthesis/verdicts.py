"""The linear verdicts of a controller on a generalized plant: the closed loop, its stability,
the RMS of every performance output in the plant's turbulence (Lyapunov), disk margins at each
loop break, the cost of the design weights, and the probability of leaving a band.

- Closed loop: the lower linear fractional transformation ``control.lft(P, K)`` with positive
  feedback u = K y (the convention of ``h2syn``/``hinfsyn``; Zhou, Doyle & Glover, *Robust
  and Optimal Control*, ch. 10).
- RMS: A P + P A^T + B B^T = 0 (unit-intensity white disturbances), sigma_i^2 = C_i P C_i^T
  (Stengel, *Optimal Control and Estimation*, sec. 4.4); an output with a direct white-noise
  feedthrough has unbounded variance (inf).
- Disk margins (Seiler, Packard & Gahinet, "An introduction to disk margins", IEEE Control
  Systems Magazine 40(5), 2020): balanced (skew 0) loop-at-a-time margins, the loop broken at
  one actuator (L = -K P) or one sensor (L = -P K) with all other loops closed; computed by
  ``control.disk_margins`` on that SISO loop.
- Band exits: Rice's level-crossing rate of a stationary Gaussian process, nu_b =
  (sigma_dot / (2 pi sigma)) exp(-b^2 / (2 sigma^2)) up-crossings of +b per second (Rice,
  "Mathematical analysis of random noise", Bell Syst. Tech. J. 24, 1945, eq. 3.3-5), both
  bands: 2 nu_b; exits as a Poisson stream (Cramer & Leadbetter, *Stationary and Related
  Stochastic Processes*, ch. 12: exact in the limit of rare exits), P(exit within T) =
  1 - exp(-2 nu_b T). n_z is seen through the accelerometer's lag (the rate of the raw Dryden
  response is white).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control
import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from ..analysis.spectra import UnstableLoopError, _stable_part

#: The disk margins every shipped design must have at each loop break (issue 26).
REQUIRED_GAIN_MARGIN_DB = 6.0
REQUIRED_PHASE_MARGIN_DEG = 35.0
#: Frequency grid of the margins, rad/s.
MARGIN_GRID = np.logspace(-3, 3.5, 700)
#: The grid of design searches (the final verdict is on :data:`MARGIN_GRID`).
COARSE_GRID = np.logspace(-2, 3, 160)


def closed_loop(gp, K: control.StateSpace) -> control.StateSpace:
    """Disturbances -> performance of plant ``gp`` with the controller ``K`` (inputs:
    measurement names, outputs: control names; u = K y)."""
    P = gp.select(measurements=K.input_labels, controls=K.output_labels)
    cl = P.lft(K, nu=len(K.output_labels), ny=len(K.input_labels))
    return control.ss(cl.A, cl.B, cl.C, cl.D, inputs=list(gp.disturbances),
                      outputs=list(gp.performance), name=f"{gp.system.name}+{K.name}")


def max_real_eigenvalue(sys: control.StateSpace) -> complex:
    """The eigenvalue of ``sys.A`` with the largest real part (1/s)."""
    eig = np.linalg.eigvals(sys.A) if sys.nstates else np.array([-np.inf])
    return complex(eig[np.argmax(eig.real)])


def rms(cl: control.StateSpace) -> dict[str, float]:
    """{performance output: RMS} of the closed loop driven by its unit-intensity white
    inputs; raises UnstableLoopError if the loop is unstable (its variance is unbounded)."""
    A, B, C = _stable_part(cl.A, cl.B, cl.C)
    with warnings.catch_warnings():
        # a slow pair (flight path, speed) of eigenvalues summing to ~0: SciPy perturbs the
        # coefficients and says so; the variance is that of the slow mode, as it should be
        warnings.filterwarnings("ignore", "Input \"a\" has an eigenvalue pair", RuntimeWarning)
        P = solve_continuous_lyapunov(A, -(B @ B.T))
    var = np.einsum("ij,jk,ik->i", C, P, C)
    direct = np.abs(cl.D).sum(axis=1) > 0.0
    return {name: (math.inf if direct[i] else math.sqrt(max(var[i], 0.0)))
            for i, name in enumerate(cl.output_labels)}


def frequency_response(sys: control.StateSpace, omega: np.ndarray) -> np.ndarray:
    """C (j w I - A)^-1 B + D for every w of ``omega``: (len(omega), outputs, inputs)."""
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    if not A.size:
        return np.broadcast_to(D, (len(omega), *D.shape)).astype(complex)
    M = 1j * omega[:, None, None] * np.eye(A.shape[0]) - A
    return C @ np.linalg.solve(M, np.broadcast_to(B, (len(omega), *B.shape))) + D


def disk_margin(loop: np.ndarray) -> dict[str, float]:
    """Balanced disk margin of a SISO loop given by its frequency response ``loop`` (negative
    feedback): alpha = min_w 2 |1 + L| / |1 - L| (Seiler et al. 2020, skew 0: alpha =
    1 / max |S - T| / 2), gain margin (1 + alpha/2) / (1 - alpha/2) (infinite for alpha >= 2),
    phase margin 2 atan(alpha / 2); the same numbers as ``control.disk_margins`` on that
    loop."""
    alpha = float(np.min(2.0 * np.abs(1.0 + loop) / np.maximum(np.abs(1.0 - loop), 1e-300)))
    gm = math.inf if alpha >= 2.0 else (1.0 + alpha / 2.0) / (1.0 - alpha / 2.0)
    return {"disk_margin": alpha, "gain_margin_db": 20.0 * math.log10(gm) if gm < math.inf
            else math.inf, "phase_margin_deg": math.degrees(2.0 * math.atan(alpha / 2.0))}


def loop_at_a_time(L: np.ndarray) -> np.ndarray:
    """(len(omega), n): the SISO loop seen at each break i of the MIMO loop ``L`` (negative
    feedback, all other loops closed): l_i = [(I + L F_i)^-1 L]_ii, F_i = I with a 0 at
    (i, i)."""
    n = L.shape[1]
    out = np.empty(L.shape[:2], complex)
    for i in range(n):
        F = np.eye(n)
        F[i, i] = 0.0
        out[:, i] = np.linalg.solve(np.eye(n) + L @ F, L)[:, i, i]
    return out


def loop_margins(gp, K: control.StateSpace, omega=MARGIN_GRID) -> dict[str, dict]:
    """{"input:<control>" | "output:<measurement>": {"disk_margin", "gain_margin_db",
    "phase_margin_deg"}} at each loop break (module docstring). A measurement the controls do
    not reach (e.g. the probe's gust) has no loop: infinite margins."""
    Pw = frequency_response(gp.open_loop(K.input_labels, K.output_labels), omega)
    Kw = frequency_response(K, omega)
    out = {}
    for where, L, labels in (("input", -Kw @ Pw, K.output_labels),
                             ("output", -Pw @ Kw, K.input_labels)):  # fmt: skip
        loops = loop_at_a_time(L)
        for i, name in enumerate(labels):
            out[f"{where}:{name}"] = disk_margin(loops[:, i])
    return out


def loop_transfer(gp, K: control.StateSpace, where: str, name: str) -> control.StateSpace:
    """The SISO loop at one break as a StateSpace (for ``control.disk_margins``, Bode and
    Nichols plots): ``where`` "input" (a control) or "output" (a measurement)."""
    P = gp.open_loop(K.input_labels, K.output_labels)
    L, labels = (-K * P, K.output_labels) if where == "input" else (-P * K, K.input_labels)
    i = list(labels).index(name)
    F = np.eye(len(labels))
    F[i, i] = 0.0
    return control.feedback(L, control.ss([], [], [], F), sign=-1)[i, i]


def margins_met(margins: dict) -> bool:
    """Every loop break has at least the required gain and phase disk margins."""
    return all(m["gain_margin_db"] >= REQUIRED_GAIN_MARGIN_DB
               and m["phase_margin_deg"] >= REQUIRED_PHASE_MARGIN_DEG
               for m in margins.values())  # fmt: skip


def exit_probability(sigma: float, sigma_rate: float, band: float, duration) -> np.ndarray:
    """P(|n| leaves the band +-``band`` within ``duration`` s) of a zero-mean stationary
    Gaussian process of RMS ``sigma`` and RMS rate ``sigma_rate`` (module docstring)."""
    T = np.asarray(duration, float)
    if sigma <= 0.0:
        return np.zeros_like(T)
    nu = sigma_rate / (2.0 * math.pi * sigma) * math.exp(-0.5 * (band / sigma) ** 2)
    return 1.0 - np.exp(-2.0 * nu * T)


def filtered_rate_rms(cl: control.StateSpace, output: str, bandwidth: float
                      ) -> tuple[float, float]:
    """(RMS, RMS rate) of ``output`` seen through a first-order lag of ``bandwidth`` rad/s
    (y_f' = w (y - y_f))."""
    i = cl.output_labels.index(output)
    lag = control.ss([[-bandwidth]], [[bandwidth]], [[1.0], [-bandwidth]], [[0.0], [bandwidth]])
    aug = lag * cl[i, :]
    r = rms(control.ss(aug.A, aug.B, aug.C, aug.D, outputs=["y", "rate"]))
    return r["y"], r["rate"]


@dataclass(frozen=True)
class Verdict:
    """A design's linear verdict: stable (and the worst eigenvalue), RMS of every performance
    output, margins at each loop break, whether they meet the requirement, the cost J of the
    design weights (sum of squared weighted RMS)."""

    stable: bool
    worst_eigenvalue: complex
    rms: dict
    margins: dict
    margins_met: bool
    cost: float

    def as_dict(self) -> dict:
        def num(v):
            return v if math.isfinite(v) else None

        return {"stable": self.stable,
                "worst_eigenvalue": [self.worst_eigenvalue.real, self.worst_eigenvalue.imag],
                "rms": {k: num(v) for k, v in self.rms.items()},
                "margins": {k: {kk: num(vv) for kk, vv in m.items()}
                            for k, m in self.margins.items()},
                "margins_met": self.margins_met, "cost": num(self.cost)}  # fmt: skip


def verdict(gp, K: control.StateSpace, scales: dict[str, float] | None = None,
            margins: bool = True, omega=MARGIN_GRID) -> Verdict:
    """The :class:`Verdict` of ``K`` on ``gp``; ``scales``: performance output -> weight of
    the cost (None: no cost)."""
    cl = closed_loop(gp, K)
    worst = max_real_eigenvalue(cl)
    stable = worst.real < 1e-6
    try:
        r = rms(cl) if stable else {k: math.inf for k in gp.performance}
    except UnstableLoopError:
        stable, r = False, {k: math.inf for k in gp.performance}
    m = loop_margins(gp, K, omega) if margins and stable else {}
    cost = math.inf if not stable else sum((w * r[k]) ** 2 for k, w in (scales or {}).items())
    return Verdict(stable, worst, r, m, stable and margins_met(m), cost)
