"""The weather-availability figure: probability of at least T s within the band against the
turbulence intensity, per control case, with the Clopper-Pearson intervals and the required
level (PNG, Agg, written atomically)."""

from __future__ import annotations

from pathlib import Path

from ..io import atomic_write

STYLE = {"none": ("tab:gray", "o"), "alpha": ("tab:blue", "s"),
         "alpha+nz": ("tab:red", "D"), "fixed": ("k", "^")}  # fmt: skip
LABEL = {"none": "free wing, uncontrolled", "alpha": "free wing, alpha control",
         "alpha+nz": "free wing, alpha + n_z control", "fixed": "fixed-wing twin, n_z loop"}


def plot_availability(summary: dict, path) -> Path:
    """Write the figure of a :func:`freewing.campaigns.weather.summarize` result: one panel
    per band (0.01 g, 0.05 g)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 9), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, (band, cases) in zip(axes, summary["bands"].items(), strict=True):
        _panel(ax, summary, float(band), cases)
    gusts = summary.get("components", "u and w")  # summaries before the lateral loops: u, w
    axes[-1].set_xlabel(f"turbulence intensity σ (Dryden {gusts}) [m/s]")
    fig.suptitle(f"Weather availability, target {summary['target_g']:g} g, "
                 f"{summary['runs']} runs per point (95 % Clopper-Pearson intervals)",
                 fontsize=10)  # fmt: skip
    return atomic_write(path, lambda p: fig.savefig(p, format="png", dpi=130))


def headline(summary: dict, case: dict) -> str:
    """What a case's availability shows, on the 95 % lower bound: "P ≥ 0.95 (95 % lower bound)
    up to 0.25 m/s", or that its runs per point cannot show it and how many could
    (:func:`freewing.campaigns.stats.runs_for_lower_bound`)."""
    from .stats import runs_for_lower_bound

    level, bound = summary["level"], case["sigma_available_lower_bound"]
    if bound is not None:
        return f"P ≥ {level:g} (95 % lower bound) up to {bound:g} m/s"
    need = runs_for_lower_bound(level)
    if summary["runs"] < need:
        return (f"P ≥ {level:g} not shown: {summary['runs']} runs per point, the bound needs "
                f"≥ {need}")
    return f"P ≥ {level:g} (95 % lower bound) at none of the grid"


def _panel(ax, summary, band, cases):
    log = min(summary["sigmas"]) > 0.0
    for i, (case, c) in enumerate(cases.items()):
        colour, marker = STYLE.get(case, (None, "o"))
        k = 0.03 * (i - 1.5)  # side by side
        s = [p["sigma"] * (1.0 + k) if log else p["sigma"] + k for p in c["by_sigma"]]
        f = [p["delivered"]["fraction"] for p in c["by_sigma"]]
        lo = [max(p["delivered"]["fraction"] - p["delivered"]["ci"][0], 0.0)
              for p in c["by_sigma"]]  # fmt: skip
        hi = [max(p["delivered"]["ci"][1] - p["delivered"]["fraction"], 0.0)
              for p in c["by_sigma"]]  # fmt: skip
        label = f"{LABEL.get(case, case)} ({headline(summary, c)})"
        ax.errorbar(s, f, yerr=[lo, hi], color=colour, marker=marker, ms=5, capsize=3, lw=1.0,
                    label=label)  # fmt: skip
    ax.axhline(summary["level"], color="tab:green", ls="--", lw=0.8)
    ax.set_ylim(-0.03, 1.03)
    if log:
        ax.set_xscale("log")
    ax.set_ylabel(f"P(≥ {summary['threshold_s']:g} s within ±{band:g} g)")
    ax.grid(True, lw=0.3, which="both")
    ax.legend(fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)  # above
