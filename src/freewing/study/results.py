"""``results.json``: every number of the report, each as ``{"value": v, "unit": u}``.

Built from the stages' data (:mod:`freewing.study.stages`); the HTML report and the verdicts
read only this tree, so the report cannot show a number that is not in the file. The leaves and
their units: :mod:`freewing.study.leaves`.
"""

from __future__ import annotations

from .concept_results import results_tree
from .leaves import q, quantities


def _step(d: dict, input: str) -> dict:
    amp_unit = "rad" if input == "elevator" else "N m"
    return {
        "amplitude": q(d["amplitude"], amp_unit), "t_final": q(d["t_final"], "s"),
        "phugoid_speed_peak": {k: q(v, "m/s") for k, v in d["phugoid_speed_peak"].items()},
        "nonlinear_vs_linear": {k: {o: q(x, "-") for o, x in a.items()}
                                for k, a in d["agreement"].items()},
        "peak_deviation": {k: quantities(p) for k, p in d["peak"].items()},
    }  # fmt: skip


def _gust(d: dict) -> dict:
    rows = d["variances"]
    fixed = {r["gust"]: r for r in rows if r["configuration"] == "fixed"}
    var_keys = [k for k in rows[0] if k.startswith("var_")]
    return {
        "length": q(d["length"], "m"), "sigma": q(d["sigma"], "m/s"),
        "damping_factor": q(d["damping_factor"], "-"), "tail_delay": q(d["delay"], "s"),
        "variances": [{"configuration": r["configuration"], "gust": r["gust"],
                       **{k: q(r[k], "g^2") for k in var_keys}} for r in rows],
        "ratio_to_fixed": [{"configuration": r["configuration"], "gust": r["gust"],
                            **{k: q(r[k] / fixed[r["gust"]][k], "-") for k in var_keys}}
                           for r in rows],
        "short_period": {k: quantities({n: m[n] for n in ("damping", "natural_frequency")})
                         for k, m in d["short_period"].items()},
        "wing_mode_frequency": q(d["wing_mode_frequency"], "rad/s"),
        "bands": {b: {"from": q(lo, "rad/s"), "to": q(hi, "rad/s")}
                  for b, (lo, hi) in d["bands"].items()},
        "band_variance_nz": {b: {c: {g: q(v, "g^2") for g, v in by_g.items()}
                                 for c, by_g in by_c.items()}
                             for b, by_c in d["band_variance_nz"].items()},
        "closed_loop_peak": {"frequency": q(d["closed_loop_peak"]["frequency"], "rad/s"),
                             "ratio": q(d["closed_loop_peak"]["ratio"], "-")},
    }  # fmt: skip


#: Units of the three-axis quality measures (:data:`freewing.scenarios.three_axis.QUALITY`).
_QUALITY_UNITS = {"std_n_x_g": "g", "std_n_y_g": "g", "std_n_z_g": "g", "std_p_rad_s": "rad/s",
                  "std_r_rad_s": "rad/s", "std_phi_rad": "rad", "rms_error_g": "g",
                  "max_error_g": "g"}  # fmt: skip
_LATERAL_UNITS = {"n_y": "g", "p": "rad/s", "r": "rad/s", "phi": "rad"}


def _three_axis(d: dict) -> dict:
    """Three-axis encounter: per case and measure the mean over the realisations and its 95 %
    confidence interval (low, high), and the linear-theory standard deviations."""
    return {
        "t_final": q(d["t_final"], "s"), "seeds": q(list(d["seeds"]), "-"),
        "cases": {c: {k: {"mean": q(ci["mean"], _QUALITY_UNITS[k]),
                          "low": q(ci["low"], _QUALITY_UNITS[k]),
                          "high": q(ci["high"], _QUALITY_UNITS[k]), "n": q(ci["n"], "-")}
                      for k, ci in m.items()} for c, m in d["cases"].items()},
        "linear_std": {c: {k: q(v, _LATERAL_UNITS[k]) for k, v in m.items()}
                       for c, m in d["linear_std"].items()},
    }  # fmt: skip


def build(meta: dict, data: dict) -> dict:
    """The results tree (without the comparison, added by
    :func:`freewing.claims.comparison.compare`) from ``data``: stage name -> stage data. The
    mission part is there when its stage ran (a reading runs only the stages its claims
    need)."""
    tree = {
        "meta": meta,
        "trim": {k: quantities(v) for k, v in data["trim"].items()},
        "modes": {k: [quantities(m) for m in v] for k, v in data["modes"].items()},
        "steps": {"elevator": _step(data["step-elevator"], "elevator"),
                  "hinge_moment": _step(data["step-hinge"], "hinge_moment")},
        "trajectories": {name: {"g_level": q(data[name]["g_level"], "g"),
                                "t_final": q(data[name]["t_final"], "s"),
                                "quasi_steady_window": q(data[name]["quasi_steady_window"],
                                                         "s"),
                                "cases": {c: quantities(m)
                                          for c, m in data[name]["cases"].items()}}
                         for name in ("zero-g", "partial-g")},
        "gust": _gust(data["spectra"]),
        "gust_encounter": {"t_final": q(data["gust-encounter"]["t_final"], "s"),
                           "seed": q(data["gust-encounter"]["seed"], "-"),
                           "cases": {c: quantities(m)
                                     for c, m in data["gust-encounter"]["cases"].items()}},
        **results_tree(data),
        **({"three_axis": _three_axis(data["three-axis"])} if "three-axis" in data else {}),
    }  # fmt: skip
    if "mission" in data:
        tree["mission"] = data["mission"]  # already leaves (freewing.study.mission_stage)
    if "availability" in data:  # already leaves (freewing.study.availability_stage)
        tree["availability"] = data["availability"]
    if "aerodynamics" in data:  # already leaves (freewing.study.aero_stage)
        tree["aerodynamics"] = data["aerodynamics"]
    if "control" in data:  # already leaves (freewing.study.control_stage)
        tree["control"] = data["control"]
    return tree
