"""Verification of an optimised design in the nonlinear model (paper sec. IV.C: "the
nonlinear simulations are used to investigate this").

Both designs are trimmed at the study's condition, given their hinge damping and controllers
(the study's configuration; set-points: the trim's fuselage alpha and n_z, feed-forward: the
trim controls, thrust held), and flown by :func:`freewing.simulation.simulate` through the same
Dryden realisations (u and w, sigma_v = 0 as in the paper; one seed per realisation, the same
seed for both designs). The statistic is the standard deviation of the payload n_z over
[transient, t_final].

Uncertainty: with k seeds, the paired differences d_i = std_opt,i - std_ref,i give the mean
difference and its two-sided 95 % confidence interval mean +- t_{0.975, k-1} s_d / sqrt(k)
(Student's t; the pairing removes most of the realisation-to-realisation spread, since both
designs see the same gusts). The optimum is better in the nonlinear runs when the whole
interval lies below zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy import stats

from ..analysis.trim import trim
from ..control import with_wing_damping
from ..environment.turbulence import Dryden
from ..model import FreeWing
from .evaluate import CONFIGURATIONS, Design, Evaluator, Study


@dataclass(frozen=True)
class Verification:
    """Nonlinear n_z standard deviations (g) per seed for both designs, and the Lyapunov
    sigma_nz (g) of each; times in s."""

    seeds: tuple[int, ...]
    std_reference: np.ndarray
    std_optimum: np.ndarray
    linear_reference: float
    linear_optimum: float
    t_final: float
    transient: float

    @property
    def difference(self) -> tuple[float, float, float]:
        """(mean of std_opt - std_ref, lower, upper 95 % bound), g."""
        d = self.std_optimum - self.std_reference
        k = len(d)
        half = (stats.t.ppf(0.975, k - 1) * d.std(ddof=1) / math.sqrt(k)) if k > 1 else math.inf
        return float(d.mean()), float(d.mean() - half), float(d.mean() + half)

    @property
    def better(self) -> bool:
        """True when the 95 % interval of the paired difference lies below zero."""
        return self.difference[2] < 0.0

    def summary(self) -> dict:
        mean, lo, hi = self.difference
        return {
            "seeds": list(self.seeds), "t_final": self.t_final, "transient": self.transient,
            "std_nz_reference": self.std_reference.tolist(),
            "std_nz_optimum": self.std_optimum.tolist(),
            "mean_std_nz_reference": float(self.std_reference.mean()),
            "mean_std_nz_optimum": float(self.std_optimum.mean()),
            "linear_sigma_nz_reference": self.linear_reference,
            "linear_sigma_nz_optimum": self.linear_optimum,
            "difference_mean": mean, "difference_ci95": [lo, hi], "optimum_better": self.better,
        }  # fmt: skip


def _as_design(d) -> Design:
    return d if isinstance(d, Design) else Design(d)


def fly(design: Design, study: Study, seed: int, t_final: float):
    """One nonlinear run of ``design`` from its trim through the Dryden realisation ``seed``
    (u and w gusts); returns the :class:`freewing.simulation.SimulationResult`."""
    from ..simulation import simulate

    model = FreeWing(design.aircraft)
    tr = trim(model, airspeed=study.airspeed, altitude=study.altitude, alpha=study.alpha)
    damped = with_wing_damping(model, design.damping_factor, tr.state, tr.inputs)
    loops = CONFIGURATIONS[study.configuration]
    ctrls = []
    if "alpha" in loops:
        ctrls.append(replace(design.alpha, alpha_ref=tr.alpha))
    if "nz" in loops:
        ctrls.append(replace(design.nz, nz_ref=damped.evaluate(tr.state, tr.inputs)[1]["n_z"]))
    gust = Dryden(study.length_scale, study.sigma, study.airspeed, sigma_v=0.0)
    return simulate(damped, tr.state, t_final, controllers=ctrls, inputs=tr.inputs, gust=gust,
                    seed=seed)


def verify_in_nonlinear(aircraft_ref, aircraft_opt, study: Study | None = None,
                        seeds=(1, 2, 3, 4), t_final: float = 60.0,
                        transient: float = 5.0) -> Verification:
    """Fly the reference and the optimised design (each an Aircraft, with the paper's
    controllers and x20 damping, or a :class:`Design`) through the same realisations ``seeds``
    and compare the n_z standard deviations (module docstring); ``study`` default ``Study()``,
    times in s. Raises ValueError if a run ends before ``t_final``."""
    study = Study() if study is None else study
    if not 0.0 <= transient < t_final:
        raise ValueError(f"need 0 <= transient < t_final, got {transient!r}, {t_final!r}")
    designs = [_as_design(aircraft_ref), _as_design(aircraft_opt)]
    ev = Evaluator(study)
    linear = [ev.evaluate(d)["sigma_nz"] for d in designs]
    std = np.empty((2, len(seeds)))
    for i, d in enumerate(designs):
        for j, seed in enumerate(seeds):
            r = fly(d, study, seed, t_final)
            if r.end_reason != "completed":
                raise ValueError(f"nonlinear run (seed {seed}) ended early: {r.end_message}")
            std[i, j] = r.outputs["n_z"][r.time >= transient].std()
    return Verification(tuple(seeds), std[0], std[1], linear[0], linear[1], t_final, transient)
