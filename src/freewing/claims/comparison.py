"""The section "Against the paper": our conditions, trim and modes beside the paper's, and the
verdict on each of its claims (:data:`freewing.claims.paper.CLAIMS`) by its registered
criterion (:mod:`freewing.claims.registry`), all read from the results tree."""

from __future__ import annotations

from .paper import CONDITIONS, TRIM, TRIM_TOLERANCE
from .registry import CRITERIA, mode_of, reason
from .registry import value as _v


def _verdict(ok: bool) -> str:
    return "agrees" if ok else "disagrees"


def trim_rows(results: dict) -> list[dict]:
    """Our free-wing trim beside the paper's (sec. IV.B)."""
    rows = []
    for p in TRIM:
        ours = _v(results["trim"]["free"][p.key])
        rel = ours / p.value - 1.0
        rows.append({"quantity": p.key, "symbol": p.symbol, "ref": p.ref,
                     "ours": {"value": ours, "unit": p.unit},
                     "paper": {"value": p.value, "unit": p.unit},
                     "relative_difference": {"value": rel, "unit": "-"},
                     "criterion": f"|relative difference| ≤ {TRIM_TOLERANCE:g}",
                     "verdict": _verdict(abs(rel) <= TRIM_TOLERANCE),
                     "reason": None if abs(rel) <= TRIM_TOLERANCE else
                     f"relative difference {rel:+.2g} beyond ±{TRIM_TOLERANCE:g}"})  # fmt: skip
    return rows


def claim_rows(results: dict) -> list[dict]:
    """One row per claim: text, reference, criterion, measured numbers, verdict and, beside a
    "disagrees", the one-line reason (:func:`freewing.claims.registry.reason`)."""
    from . import paper  # read at call time: the registry may grow after import

    rows = []
    for c in paper.CLAIMS:
        j = CRITERIA[c.key].judge(results)
        rows.append({"key": c.key, "claim": c.text, "ref": c.ref, "criterion": j.criterion,
                     "measured": j.measured, "verdict": _verdict(j.ok), "reason": reason(j),
                     "number": {"value": j.number, "unit": j.unit}, "number_label": j.label})
    return rows


#: The modes of sec. IV.A and the claim that states the paper's view of each.
MODE_CLAIMS = {"short_period": "short_period", "phugoid": "elevator_phugoid",
               "wing": "wing_mode"}  # fmt: skip


def mode_rows(results: dict, claims: list[dict]) -> list[dict]:
    """Damping and frequency of the paper's modes, free and fixed wing, beside the paper's
    statement about them and that claim's verdict (None where a wing has no such mode)."""
    by_key = {c["key"]: c for c in claims}
    rows = []
    for name, key in MODE_CLAIMS.items():
        row = {"mode": name, "paper": by_key[key]["claim"], "ref": by_key[key]["ref"],
               "verdict": by_key[key]["verdict"], "reason": by_key[key].get("reason")}
        for kind in ("free", "fixed"):
            m = mode_of(results, kind, name)
            row[kind] = None if m is None else {k: m[k] for k in ("damping", "natural_frequency",
                                                                  "period")}  # fmt: skip
        rows.append(row)
    return rows


def condition_rows(results: dict) -> list[dict]:
    """The conditions of our run beside the paper's (:data:`freewing.claims.paper.CONDITIONS`)."""
    traj = results["trajectories"]
    used = {
        "airspeed": results["trim"]["free"]["airspeed"],
        "altitude": results["trim"]["free"]["altitude"],
        "elevator_step": results["steps"]["elevator"]["amplitude"],
        "hinge_step": results["steps"]["hinge_moment"]["amplitude"],
        "step_duration": results["steps"]["elevator"]["t_final"],
        "damping_factor": results["gust"]["damping_factor"],
        "zero_g_pitch": traj["zero-g"]["cases"]["none"]["theta0"],
        "partial_g_level": traj["partial-g"]["g_level"],
        "partial_g_pitch": traj["partial-g"]["cases"]["none"]["theta0"],
        "gust_length": results["gust"]["length"],
        "gust_sigma": results["gust"]["sigma"],
    }  # fmt: skip
    return [{"quantity": k, "symbol": CONDITIONS[k].symbol, "ours": leaf,
             "paper": {"value": CONDITIONS[k].value, "unit": CONDITIONS[k].unit},
             "ref": CONDITIONS[k].ref} for k, leaf in used.items()]  # fmt: skip


def compare(results: dict) -> dict:
    """{"conditions", "trim", "modes", "claims"}: the rows of the section "Against the
    paper"."""
    claims = claim_rows(results)
    return {"conditions": condition_rows(results), "trim": trim_rows(results),
            "modes": mode_rows(results, claims), "claims": claims}


