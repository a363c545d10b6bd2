"""The section "Against the paper": our trim and modes beside the paper's, and a verdict on each
of its claims (:data:`freewing.report.paper.CLAIMS`) computed from the results tree
(:mod:`freewing.report.results`) by a stated criterion.

Thresholds that the paper's words leave open:

- "hardly excites" / "excites" the phugoid (Figs. 4, 5): the phugoid's part of the airspeed
  response over the figures' 0-30 s (:mod:`freewing.report.modal`) is below / at least
  :data:`PHUGOID_VISIBLE` times that of the fixed wing under the elevator step, the response
  the paper says "shows the phugoid";
- "poorly damped" wing mode: damping ratio below :data:`POOR_DAMPING`;
- gust frequency bands (Fig. 10), from the short-period frequencies w_a <= w_b of the fixed and
  the (x20 damped) free wing: "low" is below w_a / 10 (quasi-steady, a decade under the short
  period), the short-period band w_a / 2 .. 2 w_b; a gust claim must hold for both the u and
  the w gust;
- "settling to the g set-point" (Figs. 7, 8): n_z within the scenario tolerance of the
  set-point from then on (:func:`freewing.scenarios.reduced_g_metrics`), a run that never
  settles counting as infinitely slow; the transient ("short-period damping increased") is
  judged separately by the quasi-steady time.
"""

from __future__ import annotations

import math

from .concept_verdicts import CRITERIA as CONCEPT_CRITERIA
from .paper import CLAIMS, CONDITIONS, TRIM, TRIM_TOLERANCE

PHUGOID_VISIBLE = 0.25
POOR_DAMPING = 0.1


def _v(leaf) -> float:
    return leaf["value"]


def _mode(results: dict, kind: str, name: str) -> dict | None:
    return next((m for m in results["modes"][kind] if m["name"] == name), None)


def _fmt(x, unit: str = "", digits: int = 3) -> str:
    if x is None:
        return "never"
    return f"{x:.{digits}g}" + (f" {unit}" if unit else "")


def _short_period(r):
    f, x = _mode(r, "free", "short_period"), _mode(r, "fixed", "short_period")
    zf, zx = _v(f["damping"]), _v(x["damping"])
    wf, wx = _v(f["natural_frequency"]), _v(x["natural_frequency"])
    return (zf < zx and wf > wx, "ζ_free < ζ_fixed and ω0,free > ω0,fixed",
            f"ζ {zf:.3f} vs {zx:.3f}; ω0 {wf:.3g} vs {wx:.3g} rad/s")


def _window(r) -> str:
    return f"0-{_v(r['steps']['elevator']['t_final']):g} s"


def _phugoid_peaks(r):
    e = r["steps"]["elevator"]["phugoid_speed_peak"]
    h = r["steps"]["hinge_moment"]["phugoid_speed_peak"]
    return _v(e["free"]), _v(e["fixed"]), _v(h["free"])


def _elevator_phugoid(r):
    free, fixed, _ = _phugoid_peaks(r)
    return (free < PHUGOID_VISIBLE * fixed,
            f"phugoid part of ΔV over {_window(r)}: free < {PHUGOID_VISIBLE:g} × fixed",
            f"free {free:.3g} m/s, fixed {fixed:.3g} m/s (ratio {free / fixed:.2f})")


def _hinge_phugoid(r):
    free_e, fixed, free_h = _phugoid_peaks(r)
    return (free_h >= PHUGOID_VISIBLE * fixed,
            f"phugoid part of ΔV over {_window(r)}, hinge step ≥ {PHUGOID_VISIBLE:g} × that of the "
            "fixed wing's elevator step",
            f"hinge step {free_h:.3g} m/s vs fixed wing, elevator {fixed:.3g} m/s (ratio "
            f"{free_h / fixed:.2f}); free wing, elevator {free_e:.3g} m/s")


def _wing_mode(r):
    w, sp = _mode(r, "free", "wing"), _mode(r, "free", "short_period")
    in_fixed = _mode(r, "fixed", "wing") is not None
    if w is None:
        return False, "the free wing has a mode named 'wing'", "no wing mode found"
    zw, ww, wsp = _v(w["damping"]), _v(w["natural_frequency"]), _v(sp["natural_frequency"])
    return (ww > wsp and zw < POOR_DAMPING and not in_fixed,
            f"free-wing-only mode with ω0 > ω0 of the short period and ζ < {POOR_DAMPING:g}",
            f"ω0 {ww:.3g} rad/s (short period {wsp:.3g} rad/s), ζ {zw:.3f}; in the fixed wing: "
            f"{'yes' if in_fixed else 'no'}")


def _cases(r, key):
    """{scenario label: {case: metric}}."""
    return {f"{_v(t['g_level']):g} g": {c: _v(m[key]) for c, m in t["cases"].items()}
            for t in r["trajectories"].values()}  # fmt: skip


def _never(x):
    return math.inf if x is None else x


def _metric_terms(r) -> dict:
    """Tolerance (g), transient window (s) and late start (s) of the trajectory metrics."""
    t = r["trajectories"]["zero-g"]
    m = t["cases"]["none"]
    return {"tol": _v(m["tolerance_g"]), "window": _v(t["quasi_steady_window"]),
            "late": _v(m["late_start_s"])}  # fmt: skip


def _alpha_transient(r):
    qs = _cases(r, "quasi_steady_time_s")
    k = _metric_terms(r)
    ok = all(_never(c["alpha"]) < _never(c["none"]) for c in qs.values())
    measured = "; ".join(f"{s}: {_fmt(c['alpha'], 's')} vs {_fmt(c['none'], 's')} uncontrolled"
                         for s, c in qs.items())  # fmt: skip
    return (ok, f"transient time (n_z within ±{k['tol']:g} g of its own level over every "
                f"{k['window']:g} s) with alpha control < uncontrolled, both trajectories",
            measured)  # fmt: skip


def _alpha_settling(r):
    st = _cases(r, "settling_time_s")
    late = _cases(r, "rms_deviation_late_g")
    k = _metric_terms(r)
    ok = all(_never(c["alpha"]) < _never(c["none"]) for c in st.values())
    measured = "; ".join(
        f"{s}: {_fmt(c['alpha'], 's')} vs {_fmt(c['none'], 's')} uncontrolled (RMS n_z error "
        f"from {k['late']:g} s {late[s]['alpha']:.3f} vs {late[s]['none']:.3f} g; alpha + n_z "
        f"control settles at {_fmt(c['alpha+nz'], 's')})" for s, c in st.items())  # fmt: skip
    return (ok, f"settling time (n_z within ±{k['tol']:g} g of the set-point from then on) with "
                "alpha control < uncontrolled, both trajectories; never = infinite",
            measured)  # fmt: skip


def _nz_quality(r):
    late = _cases(r, "rms_deviation_late_g")
    k = _metric_terms(r)
    ok = all(c["alpha+nz"] < c["alpha"] for c in late.values())
    measured = "; ".join(f"{s}: {c['alpha+nz']:.4f} vs {c['alpha']:.4f} g"
                         for s, c in late.items())  # fmt: skip
    return (ok, f"RMS n_z error from {k['late']:g} s: alpha + n_z control < alpha control, "
                "both trajectories", measured)  # fmt: skip


def _encounter(r, key):
    return {c: _v(m[key]) for c, m in r["gust_encounter"]["cases"].items()}


def _gust_wing_adjusts(r):
    aw, af = _encounter(r, "std_alpha_wing_rad"), _encounter(r, "std_alpha_rad")
    return (aw["free"] < min(af["free"], aw["fixed"]),
            "σ(α_wing) of the free wing in the field < its σ(α_fuselage) and < σ(α_wing) of "
            "the fixed wing",
            f"σ(α_wing) free {aw['free']:.3g} rad vs fixed {aw['fixed']:.3g} rad; free wing "
            f"σ(α_fuselage) {af['free']:.3g} rad")


def _gust_alleviation(r):
    nz = _encounter(r, "std_n_z_g")
    return (nz["free+alpha"] < nz["free"] < nz["fixed"],
            "σ(n_z) in the same field: free + alpha < free < fixed",
            f"σ(n_z) free + alpha {nz['free+alpha']:.3g} g, free {nz['free']:.3g} g, fixed "
            f"{nz['fixed']:.3g} g")


def _band(r, band):
    g = r["gust"]
    edges = g["bands"][band]
    var = {c: {k: _v(x) for k, x in by_g.items()}
           for c, by_g in g["band_variance_nz"][band].items()}  # fmt: skip
    return var, f"{_v(edges['from']):.3g} to {_v(edges['to']):.3g} rad/s"


def _pair(var, a, b, op):
    """(holds for both gusts, text) for the comparison var[a][gust] op var[b][gust]."""
    ok = all(op(var[a][g], var[b][g]) for g in var[a])
    text = "; ".join(f"{g}: {var[a][g]:.3g} vs {var[b][g]:.3g} g²" for g in var[a])
    return ok, text


def _gust_low(r):
    var, span = _band(r, "low")
    ok, text = _pair(var, "free", "fixed", lambda a, b: a < b)
    return ok, f"σ²_nz over {span}: free < fixed, u and w gust", text


def _gust_short_period(r):
    var, span = _band(r, "short_period")
    ok, text = _pair(var, "free", "fixed", lambda a, b: a > b)
    sp = r["gust"]["short_period"]
    wf, wx = _v(sp["free"]["natural_frequency"]), _v(sp["fixed"]["natural_frequency"])
    return (ok and wf > wx, f"σ²_nz over {span}: free > fixed, u and w gust, and ω0,sp free > "
                            "fixed", f"{text}; ω0,sp {wf:.3g} vs {wx:.3g} rad/s")  # fmt: skip


def _gust_alpha(r):
    var, span = _band(r, "short_period")
    ok, text = _pair(var, "free+alpha", "free", lambda a, b: a < b)
    return ok, f"σ²_nz over {span}: free + alpha control < free, u and w gust", text


def _gust_moment(r):
    var = {}
    for row in r["gust"]["variances"]:
        var.setdefault(row["configuration"], {})[row["gust"]] = _v(row["var_nz_psd"])
    ok, text = _pair(var, "free+alpha+moment", "free+alpha", lambda a, b: a < b)
    return ok, "total σ²_nz: free + alpha + moment control < free + alpha, u and w gust", text


_CRITERIA = {
    "short_period": _short_period, "elevator_phugoid": _elevator_phugoid,
    "wing_mode": _wing_mode, "hinge_phugoid": _hinge_phugoid,
    "alpha_transient": _alpha_transient, "alpha_settling": _alpha_settling,
    "nz_quality": _nz_quality,
    "gust_wing_adjusts": _gust_wing_adjusts, "gust_alleviation": _gust_alleviation,
    "gust_low": _gust_low,
    "gust_short_period": _gust_short_period, "gust_alpha": _gust_alpha,
    "gust_moment": _gust_moment,
}  # fmt: skip
_CRITERIA.update(CONCEPT_CRITERIA)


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
                     "verdict": _verdict(abs(rel) <= TRIM_TOLERANCE)})  # fmt: skip
    return rows


def claim_rows(results: dict) -> list[dict]:
    """One row per claim: text, reference, criterion, measured numbers, verdict."""
    rows = []
    for c in CLAIMS:
        ok, criterion, measured = _CRITERIA[c.key](results)
        rows.append({"key": c.key, "claim": c.text, "ref": c.ref, "criterion": criterion,
                     "measured": measured, "verdict": _verdict(ok)})  # fmt: skip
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
               "verdict": by_key[key]["verdict"]}  # fmt: skip
        for kind in ("free", "fixed"):
            m = _mode(results, kind, name)
            row[kind] = None if m is None else {k: m[k] for k in ("damping", "natural_frequency",
                                                                  "period")}  # fmt: skip
        rows.append(row)
    return rows


def condition_rows(results: dict) -> list[dict]:
    """The conditions of our run beside the paper's (:data:`freewing.report.paper.CONDITIONS`)."""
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
