"""Distribution figures of a campaign: per metric a histogram and the empirical CDF of every
variant, overlaid (PNG, Agg backend, written atomically). Runs where a time is never reached
(+inf) are left out of the histogram and keep the CDF below 1; the legend counts them. Level
flight: the linear (Lyapunov) variance of each variant as a dotted line."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .summary import SUMMARISED, kind, label, metric_values

#: Axis labels of the plotted metrics.
UNITS = {
    "rms_deviation_late_g": "RMS n_z deviation from 5 s [g]",
    "peak_deviation_late_g": "peak |n_z deviation| from 5 s [g]",
    "settling_time_s": "settling time (within tolerance) [s]",
    "usable_duration_s": "usable duration [s]",
    "nz_var_g2": "n_z variance (mean square about trim) [g^2]",
    "nx_var_g2": "n_x variance (mean square about trim) [g^2]",
    "nz_rms_g": "RMS n_z deviation [g]",
    "nx_rms_g": "RMS n_x deviation [g]",
}


def plot_distributions(spec, rows, folder, metrics=None, summary=None) -> list[Path]:
    """Write ``fig-<metric>.png`` in ``folder`` for ``metrics`` (default: the first four of
    :data:`freewing.campaigns.summary.SUMMARISED`); returns the paths. With the ``summary`` of a
    level-flight campaign, the Lyapunov variances are drawn as dotted lines."""
    linear = {(v["case"], v["wing"]): v["lyapunov"] for v in (summary or {}).get("variants", [])
              if "nz_var_g2" in v.get("lyapunov", {})}  # fmt: skip
    from matplotlib.figure import Figure

    from ..plotting import save

    ok = rows[rows["error"].isna()]
    paths = []
    for m in metrics or SUMMARISED[kind(spec)][:4]:
        fig = Figure(figsize=(11, 4.2), layout="constrained")
        hist, cdf = fig.subplots(1, 2)
        data = {}
        for case, wing in spec.variants:
            v = metric_values(ok[(ok["case"] == case) & (ok["wing"] == wing)], m)
            data[case, wing] = v[~np.isnan(v)]
        finite = np.concatenate([v[np.isfinite(v)] for v in data.values()] + [np.zeros(0)])
        bins = np.histogram_bin_edges(finite, bins=40) if len(finite) else 10
        for k, ((case, wing), v) in enumerate(data.items()):
            fin = np.sort(v[np.isfinite(v)])
            never = len(v) - len(fin)
            name = label(case, wing) + (f" (never: {never})" if never else "") + f", n={len(v)}"
            style = {"color": f"C{k}", "lw": 1.2, "ls": "-" if wing == "free" else "--",
                     "label": name}  # fmt: skip
            hist.hist(fin, bins=bins, histtype="step", **style)
            if len(fin):
                cdf.step(np.r_[fin[0], fin], np.arange(len(fin) + 1) / len(v), where="post",
                         **style)  # fmt: skip
            if m in linear.get((case, wing), {}):
                for a in (hist, cdf):
                    a.axvline(linear[case, wing][m], color=f"C{k}", lw=1.0, ls=":")
        for a, ylab in ((hist, "runs"), (cdf, "fraction of runs <= x")):
            a.set_xlabel(UNITS.get(m, m))
            a.set_ylabel(ylab)
            a.grid(True, lw=0.3)
        cdf.set_ylim(0, 1.02)
        if cdf.get_lines():
            cdf.legend(fontsize=8, loc="lower right")
        g = "" if spec.scenario == "level" else f" at {spec.g:g} g"
        fig.suptitle(f"{spec.scenario}{g}: {spec.runs} runs, Dryden sigma {spec.sigma:g} m/s, "
                     f"L {spec.length_scale:g} m")  # fmt: skip
        paths += save(fig, Path(folder) / f"fig-{m}", ("png",), dpi=100, bbox_inches=None)
    return paths
