"""The ``settling``, ``torque_lift`` and ``payload`` parts of results.json (every number with its
unit) from the data of the free-wing concept's stages (:mod:`freewing.study.concept_stages`)."""

from __future__ import annotations

from .leaves import q, quantities


def _tree_payload(d: dict) -> dict:
    out = {"fuselage_half_length": q(d["fuselage_half_length"], "m"),
           "damping_factor": q(d["damping_factor"], "-"), "arcs": {}}
    for name, a in d["arcs"].items():
        confs = {}
        for c, v in a["configurations"].items():
            confs[c] = {k: q(x, "g^2" if k.startswith("var") else "m") for k, x in v.items()}
        out["arcs"][name] = {
            "g_level": q(a["g_level"], "g"), "gamma": q(a["gamma"], "rad"),
            "wing_band": {"from": q(a["wing_band"][0], "rad/s"),
                          "to": q(a["wing_band"][1], "rad/s")},
            "band_all": {"from": q(a["band_all"][0], "rad/s"),
                         "to": q(a["band_all"][1], "rad/s")},
            "wing_frequency": {k: q(v, "rad/s") for k, v in a["wing_frequency"].items()},
            "configurations": confs,
        }  # fmt: skip
    return out


def _tree_torque(d: dict) -> dict:
    def per_g(values, unit):
        return {f"{g:g}": [q(v, unit) for v in row] if isinstance(row, list) else q(row, unit)
                for g, row in zip(d["g_levels"], values, strict=True)}

    return {
        "airspeeds": [q(v, "m/s") for v in d["airspeeds"]], "m0": q(d["m0"], "N m"),
        "tolerance": q(d["tolerance"], "g"),
        "reference_airspeed": q(d["reference_airspeed"], "m/s"),
        "moment_per_g": q(d["moment_per_g"], "N m/g"),
        "lift_moment_per_g": q(d["lift_moment_per_g"], "N m/g"),
        "wing_weight_moment_per_g": q(d["wing_weight_moment_per_g"], "N m/g"),
        "hinge_moment": per_g(d["hinge_moments"], "N m"),
        "elevator_fixed": per_g(d["elevators"], "rad"),
        "n_free": per_g(d["n_free"], "g"), "n_balance": per_g(d["n_balance"], "g"),
        "n_fixed": per_g(d["n_fixed"], "g"),
        "slope_free": per_g(d["slopes"]["free"], "g/(m/s)"),
        "slope_balance": per_g(d["slopes"]["balance"], "g/(m/s)"),
        "slope_fixed": per_g(d["slopes"]["fixed"], "g/(m/s)"),
    }  # fmt: skip


def results_tree(data: dict) -> dict:
    """{"settling", "torque_lift", "payload"} of results.json from the stages' data."""
    settling = {name: {"g_level": q(s["g_level"], "g"), "theta0": q(s["theta0"], "rad"),
                       "damping_factor": q(s["damping_factor"], "-"),
                       "preset_elevator": q(s["preset_elevator"], "rad"),
                       "cases": {c: quantities(m) for c, m in s["cases"].items()}}
                for name, s in data["settling"].items()}  # fmt: skip
    return {"settling": settling, "torque_lift": _tree_torque(data["torque-lift"]),
            "payload": _tree_payload(data["payload"])}
