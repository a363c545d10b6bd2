"""Grid sweeps over design parameters (``freewing sweep``), with the sensitivities of the gust
response at the reference design.

Each point of the Cartesian grid is assessed by :class:`freewing.design.evaluate.Evaluator`
(trim, stability, Lyapunov sigma_nz and sigma_nx). A point that cannot be assessed (invalid
design, failed trim, unstable closed loop, a missed damping requirement) is kept in the table
with ``feasible = False``, its ``status`` and a one-line ``reason``; the study never stops on
it. The grid is run with the control-system settings varying fastest, so that trims and
linearizations are reused (the cache of the evaluator), and the table is then put in the
order of the parameters as given (the last varies fastest).

Sensitivity (:func:`sensitivities`): central differences at the reference design with the
step h = :data:`SENSITIVITY_STEP` x the swept range R of each parameter; reported as
d sigma / d p (g per unit), the elasticity (p / sigma) d sigma / d p (NaN at p = 0), and the
normalised sensitivity (R / sigma) d sigma / d p: the relative change of sigma across the swept
range, to first order, comparable between parameters of different units.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ConfigError
from ..io import atomic_write
from ..progress import progress_bar
from .evaluate import METRICS, Design, Evaluator, Study
from .parameters import Parameter

#: Sensitivity step as a fraction of the swept range.
SENSITIVITY_STEP = 0.01
#: Columns of the sensitivity table.
SENSITIVITY_COLUMNS = ("parameter", "value", "step", "sigma_nz", "dsigma_nz_dp",
                       "elasticity_nz", "normalised_nz", "dsigma_nx_dp", "normalised_nx",
                       "reason")  # fmt: skip


@dataclass
class SweepResult:
    """A finished sweep.

    table: one row per grid point: a column per parameter (canonical name, the file's units)
    then :data:`freewing.design.evaluate.METRICS`; reference: the same for the base design;
    sensitivity: :data:`SENSITIVITY_COLUMNS`, one row per swept parameter (empty if not asked);
    seconds: wall time of the grid alone (s).
    """

    table: pd.DataFrame
    parameters: tuple[Parameter, ...]
    values: tuple[np.ndarray, ...]
    reference: dict
    sensitivity: pd.DataFrame
    study: Study
    seconds: float

    @property
    def points_per_second(self) -> float:
        return len(self.table) / self.seconds if self.seconds > 0 else math.inf

    def best(self) -> dict | None:
        """The feasible row of least objective, or None."""
        ok = self.table[self.table["feasible"]]
        return None if ok.empty else ok.loc[ok["objective"].idxmin()].to_dict()

    def summary(self) -> dict:
        """JSON-ready: counts per status, best and reference rows, sensitivities, speed, and
        every row."""
        return {
            "configuration": self.study.configuration,
            "parameters": {p.name: v.tolist() for p, v in zip(self.parameters, self.values,
                                                               strict=True)},
            "points": len(self.table), "feasible": int(self.table["feasible"].sum()),
            "status_counts": self.table["status"].value_counts().to_dict(),
            "best": self.best(), "reference": self.reference,
            "sensitivity": self.sensitivity.to_dict(orient="records"),
            "seconds": self.seconds, "points_per_second": self.points_per_second,
            "rows": self.table.to_dict(orient="records"),
        }  # fmt: skip

    def write(self, out: str | Path, formats=("csv",)) -> list[Path]:
        """sweep.<fmt> (csv and/or parquet) and sensitivity.csv in folder ``out``, atomically."""
        out = Path(out)
        paths = []
        for fmt in formats:
            if fmt == "csv":
                paths.append(atomic_write(out / "sweep.csv",
                                          lambda p: self.table.to_csv(p, index=False)))
            elif fmt == "parquet":
                paths.append(atomic_write(out / "sweep.parquet",
                                          lambda p: self.table.to_parquet(p, index=False)))
            else:
                raise ValueError(f"unknown table format {fmt!r}: use csv or parquet")
        if not self.sensitivity.empty:
            paths.append(atomic_write(out / "sensitivity.csv",
                                      lambda p: self.sensitivity.to_csv(p, index=False)))
        return paths

    def figures(self, out: str | Path) -> list[Path]:
        """sweep.png (a line for one swept parameter, a contour map for two or more) and
        sensitivity.png, in folder ``out``."""
        from ..plotting import save
        from .figures import sensitivity_figure, sweep_figure

        out = Path(out)
        paths = []
        fig = sweep_figure(self)
        if fig is not None:
            paths += save(fig, out / "sweep")
        if not self.sensitivity.empty:
            paths += save(sensitivity_figure(self.sensitivity, self.study), out / "sensitivity")
        return paths


def _row(params, values, metrics) -> dict:
    row = {p.name: float(v) for p, v in zip(params, values, strict=True)}
    row.update(metrics)
    return row


def sweep(axes, base: Design | None = None, study: Study | None = None,
          sensitivity: bool = True, progress: bool = False) -> SweepResult:
    """Assess every point of the grid ``axes`` ([(Parameter, values), ...], e.g. from
    :func:`freewing.design.parameters.parse_grid`) around ``base`` (default: the reference
    aircraft with the paper's controllers and x20 hinge damping) for ``study`` (default:
    ``Study()``)."""
    base = Design.reference() if base is None else base
    study = Study() if study is None else study
    params = tuple(p for p, _ in axes)
    values = tuple(np.asarray(v, dtype=float) for _, v in axes)
    if len({p.name for p in params}) != len(params):
        raise ConfigError(f"sweep: a parameter is given twice: {[p.name for p in params]}")
    ev = Evaluator(study)
    # control settings innermost, so that each aircraft is trimmed and linearized once
    order = sorted(range(len(params)), key=lambda i: params[i].control)
    n = math.prod(len(v) for v in values)
    rows = []
    t0 = time.perf_counter()
    with progress_bar("sweep", n, progress) as advance:
        for idx in itertools.product(*(range(len(values[i])) for i in order)):
            index = dict(zip(order, idx, strict=True))
            point = [values[i][index[i]] for i in range(len(params))]
            _, metrics = ev.evaluate_values(base, dict(zip(params, point, strict=True)))
            rows.append((tuple(index[i] for i in range(len(params))),
                         _row(params, point, metrics)))
            advance(note=f"{sum(r['feasible'] for _, r in rows)} feasible")
    seconds = time.perf_counter() - t0
    rows.sort(key=lambda r: r[0])
    table = pd.DataFrame([r for _, r in rows], columns=[*(p.name for p in params), *METRICS])
    ref_values = [p.value(base) for p in params]
    reference = _row(params, ref_values, ev.evaluate(base))
    swept = [(p, float(v.max() - v.min())) for p, v in zip(params, values, strict=True)
             if len(v) > 1]  # fmt: skip
    sens = sensitivities(ev, base, swept) if sensitivity else pd.DataFrame(
        columns=SENSITIVITY_COLUMNS)  # fmt: skip
    return SweepResult(table, params, values, reference, sens, study, seconds)


def sensitivities(evaluator: Evaluator, base: Design, swept) -> pd.DataFrame:
    """Central-difference sensitivities of sigma_nz and sigma_nx at ``base`` for each
    (Parameter, range) of ``swept``; see the module docstring. A row whose neighbours cannot
    both be assessed has NaNs and the reason."""
    ref = evaluator.evaluate(base)
    s0z, s0x = ref["sigma_nz"], ref["sigma_nx"]
    out = []
    for p, width in swept:
        p0, h = p.value(base), SENSITIVITY_STEP * width
        plus = evaluator.evaluate_values(base, {p: p0 + h})[1]
        minus = evaluator.evaluate_values(base, {p: p0 - h})[1]
        bad = [r["reason"] or "no variance" for r in (ref, plus, minus)
               if not math.isfinite(r["sigma_nz"])]  # fmt: skip
        dz = (plus["sigma_nz"] - minus["sigma_nz"]) / (2 * h)
        dx = (plus["sigma_nx"] - minus["sigma_nx"]) / (2 * h)
        out.append({
            "parameter": p.name, "value": p0, "step": h, "sigma_nz": s0z, "dsigma_nz_dp": dz,
            "elasticity_nz": p0 * dz / s0z if p0 != 0 else math.nan,
            "normalised_nz": width * dz / s0z, "dsigma_nx_dp": dx,
            "normalised_nx": width * dx / s0x, "reason": "; ".join(bad),
        })  # fmt: skip
    return pd.DataFrame(out, columns=SENSITIVITY_COLUMNS)
