"""``results.json``: every number of the report, each as ``{"value": v, "unit": u}``.

Built from the stages' data (:mod:`freewing.report.stages`); the HTML report and the verdicts
read only this tree, so the report cannot show a number that is not in the file. Units: SI,
angles in rad, specific accelerations n_x, n_z in g (g0 = 9.80665 m/s^2), variances in g^2,
"-" for dimensionless numbers.
"""

from __future__ import annotations

import math

import numpy as np

#: Units of the trim, mode, step and trajectory quantities by key.
UNITS = {
    "airspeed": "m/s", "altitude": "m", "alpha": "rad", "hinge_moment": "N m",
    "elevator": "rad", "thrust": "N", "wing_deflection": "rad", "gamma": "rad",
    "residual": "m/s^2 or rad/s^2 (max |d omega/dt|)",
    "eigenvalue_real": "1/s", "eigenvalue_imag": "rad/s", "damping": "-",
    "natural_frequency": "rad/s", "period": "s", "time_to_half": "s",
    "approximation_real": "1/s", "approximation_imag": "rad/s",
    "theta": "rad", "q": "rad/s", "n_z": "g", "n_x": "g", "theta_w": "rad", "s": "rad/s",
    "g_level": "g", "theta0": "rad", "hinge_damping": "N m s/rad", "min_airspeed": "m/s",
    "load_factor": "-",
    "t_final": "s", "delay": "s", "damping_factor": "-", "length": "m", "sigma": "m/s",
}  # fmt: skip
_SUFFIX_UNITS = (("_s", "s"), ("_g", "g"), ("_m", "m"), ("_rad", "rad"))


def q(value, unit: str) -> dict:
    """A leaf: JSON-safe value (non-finite floats become None) and its unit."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        value = None
    return {"value": value, "unit": unit}


def unit_of(key: str) -> str:
    """The unit of a quantity named ``key`` (:data:`UNITS`, else by its suffix)."""
    if key in UNITS:
        return UNITS[key]
    for suffix, unit in _SUFFIX_UNITS:
        if key.endswith(suffix):
            return unit
    raise KeyError(f"no unit known for {key!r}")


def quantities(d: dict) -> dict:
    """Numbers of a flat dict as leaves with :func:`unit_of`; strings and lists kept."""
    return {k: v if isinstance(v, str | list | tuple) else q(v, unit_of(k)) for k, v in d.items()}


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
    :func:`freewing.report.verdicts.compare`) from ``data``: stage name -> stage data. The
    mission part is there when its stage ran (a reading runs only the stages its claims
    need)."""
    from .concept_stages import results_tree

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
        tree["mission"] = data["mission"]  # already leaves (freewing.report.mission_stage)
    return tree
