"""The distribution of a campaign's metrics with confidence intervals, the comparisons between
control cases and between free and fixed wing, and (level flight) the linear prediction.

Per variant and metric: mean with its t-interval (over the runs where the metric is defined),
the 5th, 50th and 95th percentiles with order-statistic intervals (:mod:`.stats`). Metrics
that can be undefined in a run are read as: ``settling_time_s``, ``quasi_steady_time_s`` never
reached = +inf (percentiles only: the mean is over the runs that settled, and the settled
fraction is reported with its Clopper-Pearson interval); ``usable_duration_s`` never settled =
0 s; ``rms_deviation_g``, ``peak_deviation_g`` are defined only for settled runs. Runs that
raised an error are counted and listed, not used.

Comparisons are paired (the variants of a run fly the same turbulence): mean difference
a - b with its t-interval, for every free-wing case against the first one (e.g. "none"),
and every free-wing case against the locked wing flying its counterpart.

Level flight: the stationary n_z and n_x variances of the linear model, u and w gust responses
added (independent components), from :meth:`freewing.analysis.spectra.GustModels.
variance_lyapunov` for the same aircraft, airspeed, altitude, hinge damping and turbulence,
beside the Monte Carlo estimate (mean of the per-run mean squares, with its t-interval).
"""

from __future__ import annotations

import math

import numpy as np

from .spec import FIXED_COUNTERPART, CampaignSpec
from .stats import mean_interval, paired_difference, proportion_interval, quantile_interval

#: Metrics summarised, in order (the first ones are plotted).
SUMMARISED = {
    "reduced-g": ("rms_deviation_late_g", "peak_deviation_late_g", "settling_time_s",
                  "usable_duration_s", "rms_deviation_g", "peak_deviation_g",
                  "quasi_steady_time_s"),
    "level": ("nz_var_g2", "nz_rms_g", "nz_peak_g", "nx_var_g2", "nx_rms_g", "alpha_rms_rad",
              "theta_w_rms_rad"),
}  # fmt: skip
PERCENTILES = (5, 50, 95)
_NEVER_INF = ("settling_time_s", "quasi_steady_time_s")
#: The configurations of :mod:`freewing.analysis.spectra` that match a level-flight variant.
LYAPUNOV_CONFIGURATION = {("none", "free"): "free", ("alpha", "free"): "free+alpha",
                          ("alpha+nz", "free"): "free+alpha+nz",
                          ("none", "fixed"): "fixed"}  # fmt: skip


def kind(spec: CampaignSpec) -> str:
    return "level" if spec.scenario == "level" else "reduced-g"


def metric_values(rows, metric: str) -> np.ndarray:
    """The metric of each row as floats, undefined values read as in the module docstring."""
    v = rows[metric].to_numpy(dtype=float, na_value=np.nan)
    if metric in _NEVER_INF:
        v = np.where(np.isnan(v), np.inf, v)
    elif metric == "usable_duration_s":
        v = np.where(np.isnan(v), 0.0, v)
    return v


def label(case: str, wing: str) -> str:
    return f"{case} / {wing} wing"


def _describe(values) -> dict:
    d = mean_interval(values)
    for p in PERCENTILES:
        d[f"p{p}"] = quantile_interval(values, p / 100)
    return d


def summarize(spec: CampaignSpec, rows) -> dict:
    """The summary dict (JSON-ready; module docstring) of a campaign's rows."""
    metrics = SUMMARISED[kind(spec)]
    ok = rows[rows["error"].isna()]
    errors = rows[rows["error"].notna()]
    out = {"scenario": spec.scenario, "g_level": spec.g, "runs": spec.runs,
           "rows": int(len(rows)), "variants": [], "comparisons": [],
           "errors": errors[["run", "seed", "case", "wing", "error"]].head(20)
           .to_dict("records"), "error_count": int(len(errors))}  # fmt: skip
    by_variant = {}
    for case, wing in spec.variants:
        sel = ok[(ok["case"] == case) & (ok["wing"] == wing)].set_index("run")
        by_variant[case, wing] = sel
        v = {"case": case, "wing": wing, "label": label(case, wing), "n": int(len(sel)),
             "errors": int(((errors["case"] == case) & (errors["wing"] == wing)).sum()),
             "end_reasons": {str(k): int(n) for k, n in sel["end_reason"].value_counts().items()},
             "metrics": {m: _describe(metric_values(sel, m)) for m in metrics}}  # fmt: skip
        if kind(spec) == "reduced-g":
            settled = np.isfinite(metric_values(sel, "settling_time_s"))
            v["settled"] = proportion_interval(int(settled.sum()), len(sel))
        out["variants"].append(v)
    out["comparisons"] = _comparisons(spec, by_variant, metrics)
    if kind(spec) == "level":
        _add_lyapunov(spec, out)
    return out


def _comparisons(spec, by_variant, metrics) -> list[dict]:
    free = [c for c, w in spec.variants if w == "free"]
    pairs = [((c, "free"), (free[0], "free"), "control") for c in free[1:]]
    pairs += [((c, "free"), (FIXED_COUNTERPART[c], "fixed"), "wing") for c in free
              if (FIXED_COUNTERPART[c], "fixed") in by_variant]  # fmt: skip
    out = []
    for a, b, what in pairs:
        ra, rb = by_variant[a], by_variant[b]
        runs = ra.index.intersection(rb.index)
        for m in metrics:
            d = paired_difference(metric_values(ra.loc[runs], m), metric_values(rb.loc[runs], m))
            out.append({"kind": what, "a": label(*a), "b": label(*b), "metric": m,
                        "n": d["n"], "mean_difference": d["mean"], "ci": d["ci"]})
    return out


def _add_lyapunov(spec: CampaignSpec, out: dict) -> None:
    """Each level variant with a spectra configuration gets "lyapunov": {nz_var_g2, nx_var_g2,
    nz_within_ci} (or {"error": ...} if the linear model has no finite variance)."""
    from ..analysis.spectra import gust_models
    from ..environment.turbulence import Dryden

    turb = Dryden(length_scale=spec.length_scale, sigma=spec.sigma, airspeed=spec.airspeed)
    models = gust_models(spec.aircraft, spec.airspeed, spec.altitude, spec.damping_factor,
                         turbulence=turb)  # fmt: skip
    for v in out["variants"]:
        conf = LYAPUNOV_CONFIGURATION.get((v["case"], v["wing"]))
        if conf is None:
            continue
        try:
            lin = {key: sum(models.variance_lyapunov(conf, g, output) for g in ("u", "w"))
                   for key, output in (("nz_var_g2", "n_z"), ("nx_var_g2", "n_x"))}
        except ValueError as exc:  # unstable or neutral closed loop
            v["lyapunov"] = {"configuration": conf, "error": str(exc)}
            continue
        lo, hi = v["metrics"]["nz_var_g2"]["ci"]
        v["lyapunov"] = {"configuration": conf, **lin,
                         "nz_within_ci": bool(lo <= lin["nz_var_g2"] <= hi)}


def clean(obj):
    """JSON-ready (strict JSON): NaN (undefined) and +-inf (never reached, or a bound that
    needs more runs) as None -- a reader never meets a string where a number belongs -- and
    numpy scalars as Python numbers."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [clean(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
