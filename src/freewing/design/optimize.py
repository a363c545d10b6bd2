"""Design optimisation (``freewing optimize``): the paper's closing recommendation, "the
design of the UAV should be optimized, using the tools presented in this paper" (sec. V).

Problem: minimise J = sigma_nz + w sigma_nx (g; Lyapunov, Dryden u and w gusts, paper sec.
IV.C) over design variables p_i in [lo_i, hi_i], subject to a trim existing within the
aircraft's limits, the longitudinal closed loop being stable with every oscillatory mode's
damping ratio >= min_damping (damping margin >= 0), and with ``lateral`` the lateral
requirements (:mod:`freewing.design.evaluate`). The optimiser works on z_i = (p_i - lo_i) /
(hi_i - lo_i) in [0, 1].

Methods (SciPy):

- ``slsqp``: sequential least squares programming (Kraft 1988) from the reference design
  (clipped to the bounds), gradients by forward differences of step :data:`FD_STEP` in z
  (the objective is smooth to ~1e-9 relative, so this step's truncation error dominates);
  local.
- ``de``: differential evolution (Storn & Price 1997), seeded, serial (workers = 1), the
  reference design in the initial population, the damping margin handled by SciPy's
  constraint ranking (Lampinen 2002: feasible beats infeasible, infeasible ones by their
  violation), no gradient polish; global within the bounds.

An evaluation that cannot be assessed (invalid design, failed trim, unstable loop) returns the
penalty 10 J_ref as objective and a margin of -2 (below any damping ratio) if it has no modes,
and is recorded in the history with its reason. The optimum reported is the best feasible
evaluation of the history (normally the optimiser's last iterate).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import NonlinearConstraint, differential_evolution, minimize

from ..errors import FreewingError
from ..io import atomic_write, atomic_write_text, json_safe
from ..progress import progress_bar
from .evaluate import METRICS, Design, Evaluator, Study

METHODS = ("slsqp", "de")
#: Forward-difference step of SLSQP's gradients, in the scaled variables z.
FD_STEP = 1e-4
#: Margin returned for an evaluation without modes (invalid design or failed trim).
NO_MARGIN = -2.0
#: Quantities compared between the reference and the optimum in the report.
COMPARED = ("objective", "sigma_nz", "sigma_nx", "damping_margin", "lateral_margin",
            "zeta_wing", "zeta_short_period", "zeta_phugoid", "zeta_dutch_roll",
            "spiral_eigenvalue", "hinge_moment", "elevator", "thrust", "wing_deflection")


class _Problem:
    """The scaled problem: memoised evaluations, each recorded once in ``rows``."""

    def __init__(self, evaluator: Evaluator, base: Design, variables):
        self.evaluator, self.base, self.variables = evaluator, base, variables
        self.lo = np.array([v[1] for v in variables])
        self.width = np.array([v[2] - v[1] for v in variables])
        self.rows: list[dict] = []
        self._memo: dict = {}
        ref = evaluator.evaluate(base)
        self.penalty = 10.0 * ref["objective"] if math.isfinite(ref["objective"]) else 10.0

    def values(self, z) -> dict:
        p = self.lo + np.clip(z, 0.0, 1.0) * self.width
        return {v[0]: float(x) for v, x in zip(self.variables, p, strict=True)}

    def row(self, z) -> dict:
        key = tuple(np.asarray(z, float).tolist())
        if key not in self._memo:
            values = self.values(z)
            _, metrics = self.evaluator.evaluate_values(self.base, values)
            row = {"evaluation": len(self.rows) + 1, **{p.name: x for p, x in values.items()},
                   **metrics}  # fmt: skip
            self.rows.append(row)
            self._memo[key] = row
        return self._memo[key]

    def objective(self, z) -> float:
        j = self.row(z)["objective"]
        return j if math.isfinite(j) else self.penalty

    def margins(self, z) -> np.ndarray:
        r = self.row(z)
        keys = ("damping_margin", "lateral_margin") if self.evaluator.study.lateral else (
            "damping_margin",)  # fmt: skip
        return np.array([r[k] if math.isfinite(r[k]) else NO_MARGIN for k in keys])


@dataclass
class OptimizationResult:
    """A finished optimisation. variables: ((Parameter, lo, hi), ...); optimum: the best
    feasible design found (None if none); ``*_row``: its metrics (:data:`freewing.design.
    evaluate.METRICS`); history: every evaluation in order (column ``evaluation``, the
    variables, the metrics); seconds: wall time."""

    variables: tuple
    method: str
    study: Study
    reference: Design
    optimum: Design | None
    reference_row: dict
    optimum_row: dict | None
    history: pd.DataFrame
    success: bool
    message: str
    iterations: int
    seconds: float

    def report(self) -> dict:
        """JSON-ready comparison of the optimum with the reference design."""
        opt = self.optimum_row or {}
        variables = [{"name": p.name, "unit": p.unit, "lower": lo, "upper": hi,
                      "reference": p.value(self.reference),
                      "optimum": opt.get(p.name, math.nan)}
                     for p, lo, hi in self.variables]  # fmt: skip
        j0, j1 = self.reference_row["objective"], opt.get("objective", math.nan)
        s = self.study
        return {
            "method": self.method, "configuration": s.configuration,
            "objective": f"sigma_nz + {s.weight_nx:g} sigma_nx [g]" if s.weight_nx else
                         "sigma_nz [g]",
            "success": self.success, "message": self.message, "iterations": self.iterations,
            "evaluations": len(self.history),
            "feasible_evaluations": int(self.history["feasible"].sum()),
            "seconds": self.seconds, "reference_feasible": bool(self.reference_row["feasible"]),
            "improvement_percent": 100.0 * (1.0 - j1 / j0) if j0 else math.nan,
            "variables": variables,
            "constraints": {"min_damping": s.min_damping, "lateral": s.lateral,
                            "min_spiral_doubling_s": s.min_spiral_doubling},
            "metrics": {k: {"reference": self.reference_row[k], "optimum": opt.get(k, math.nan)}
                        for k in COMPARED},
            "optimum_settings": None if self.optimum is None else _settings(self.optimum),
        }  # fmt: skip

    def write(self, out: str | Path) -> list[Path]:
        """optimization.json, history.csv, convergence.png and, if a feasible optimum was
        found, optimum.toml (the optimised aircraft; the control settings are in the JSON)."""
        import json

        from ..plotting import save
        from .figures import convergence_figure

        out = Path(out)
        paths = [atomic_write_text(out / "optimization.json",
                                   json.dumps(json_safe(self.report()), indent=2)),
                 atomic_write(out / "history.csv", lambda p: self.history.to_csv(p, index=False))]
        paths += save(convergence_figure(self.history, self.reference_row["objective"],
                                         self.method), out / "convergence")  # fmt: skip
        if self.optimum is not None:
            ac = self.optimum.aircraft
            settings = ", ".join(f"{k} = {v:g}" for k, v in _settings(self.optimum).items())
            conf = self.study.configuration
            ac = ac.replace(name=f"{ac.name}-optimised", description=(
                f"{ac.name} optimised by freewing optimize ({self.method}, {conf}); "
                f"use with {settings}"))  # fmt: skip
            ac.to_toml(out / "optimum.toml")
            paths.append(out / "optimum.toml")
        return paths


def _settings(design: Design) -> dict:
    return {"damping_factor": design.damping_factor, "alpha.kp": design.alpha.kp,
            "alpha.ki": design.alpha.ki, "alpha.servo_tau": design.alpha.servo_tau,
            "nz.kp": design.nz.kp, "nz.ki": design.nz.ki}  # fmt: skip


def optimize(variables, base: Design | None = None, study: Study | None = None,
             method: str = "slsqp", maxiter: int | None = None, seed: int = 0,
             popsize: int = 8, progress: bool = False) -> OptimizationResult:
    """Minimise the objective of ``study`` over ``variables`` ([(Parameter, lo, hi), ...],
    e.g. from :func:`freewing.design.parameters.parse_bounds`) around ``base`` (default: the
    reference design) for ``study`` (default: ``Study()``). maxiter: SLSQP iterations
    (default 40) or DE generations (default 25); seed, popsize: DE's (population popsize x
    number of variables)."""
    if method not in METHODS:
        raise FreewingError(f"optimize: method {method!r} is not one of {', '.join(METHODS)}")
    if not variables:
        raise FreewingError("optimize: give at least one design variable")
    names = [v[0].name for v in variables]
    if len(set(names)) != len(names):
        raise FreewingError(f"optimize: a design variable is given twice: {names}")
    base = Design.reference() if base is None else base
    study = Study() if study is None else study
    ev = Evaluator(study)
    prob = _Problem(ev, base, variables)
    ref_row = ev.evaluate(base)
    z0 = np.clip((np.array([p.value(base) for p, _, _ in variables]) - prob.lo) / prob.width,
                 0.0, 1.0)  # fmt: skip
    n = len(variables)
    t0 = time.perf_counter()
    iters = maxiter or (40 if method == "slsqp" else 25)
    steps = [0]
    with progress_bar(f"optimize ({method})", iters, progress) as advance:
        def step(*_args, **_kw):
            steps[0] += 1
            ok = [r["objective"] for r in prob.rows if r["feasible"]]
            advance(note=f"{len(prob.rows)} evals, best {min(ok):.5g}" if ok else "")

        if method == "slsqp":
            res = minimize(prob.objective, z0, method="SLSQP", bounds=[(0.0, 1.0)] * n,
                           constraints=[{"type": "ineq", "fun": prob.margins}],
                           options={"maxiter": iters, "ftol": 1e-8, "eps": FD_STEP},
                           callback=step)  # fmt: skip
        else:
            res = differential_evolution(
                prob.objective, [(0.0, 1.0)] * n, seed=seed, maxiter=iters, popsize=popsize,
                tol=1e-4, polish=False, x0=z0, workers=1, updating="immediate",
                constraints=NonlinearConstraint(prob.margins, 0.0, np.inf), callback=step)
        advance(0, total=max(steps[0], 1), completed=steps[0])  # ended before maxiter
    seconds = time.perf_counter() - t0
    history = pd.DataFrame(prob.rows, columns=["evaluation", *names, *METRICS])
    ok = history[history["feasible"]]
    if ok.empty:
        optimum, opt_row = None, None
    else:
        opt_row = ok.loc[ok["objective"].idxmin()].to_dict()
        optimum = ev.evaluate_values(base, {p: opt_row[p.name] for p, _, _ in variables})[0]
    return OptimizationResult(tuple(variables), method, study, base, optimum, ref_row, opt_row,
                              history, bool(res.success) and optimum is not None,
                              str(res.message), int(getattr(res, "nit", 0)), seconds)
