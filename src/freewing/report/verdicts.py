"""The section "Against the paper": our trim and modes beside the paper's, and a verdict on each
of its claims (:data:`freewing.report.paper.CLAIMS`) computed from the results tree
(:mod:`freewing.report.results`) by a stated criterion.

The claims registry: each claim key of :data:`freewing.report.paper.CLAIMS` has a
:class:`Criterion` in :data:`CRITERIA`, registered with :func:`criterion`: the names of the
stages whose results it reads (``needs``, :func:`freewing.report.stages.stages`) and a function
of the results tree returning a :class:`Judgement` (verdict, the criterion in words, the
numbers it was decided on, and one headline number). :mod:`freewing.report.readings` evaluates
every registered criterion under every reading from the same tree, so a new claim needs nothing
but its entry in CLAIMS and its registered function.

Every criterion names the model it was computed with (:func:`model_words`: the hinge damping,
what the alpha controller measures), read from ``results["model"]``
(:func:`freewing.report.stages.model_of`).

Thresholds that the paper's words leave open:

- "hardly excites" / "excites" the phugoid (Figs. 4, 5): the phugoid's part of the airspeed
  response over the figures' 0-30 s (:mod:`freewing.report.modal`) is below / at least
  :data:`PHUGOID_VISIBLE` times that of the fixed wing under the elevator step, the response
  the paper says "shows the phugoid";
- "poorly damped" wing mode: damping ratio below :data:`POOR_DAMPING`;
- gust frequency bands (Fig. 10, :data:`freewing.report.stages.SHORT_PERIOD_BAND` and its
  neighbours): "low" is below a tenth of the lower short-period frequency (quasi-steady); the
  higher-frequency disadvantage "because of the higher short-period frequency" is judged where
  that mechanism acts, on 0.8-1.25 x the free wing's short-period frequency; the last sentence
  of sec. IV.C ("in the high-frequency range ... because of the high natural frequency of the
  free wing") on the decade above the free wing's wing mode; a gust claim must hold for both
  the u and the w gust; the headline number is the n_z variance ratio in the band (for
  "free > fixed" the smaller of the two gusts', for "<" the larger);
- "settling to the g set-point" (Figs. 7, 8): n_z within the scenario tolerance of the
  set-point from then on (:func:`freewing.scenarios.reduced_g_metrics`), a run that never
  settles counting as infinitely slow; the transient ("short-period damping increased") is
  judged separately by the quasi-steady time.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from .paper import CONDITIONS, TRIM, TRIM_TOLERANCE

PHUGOID_VISIBLE = 0.25
POOR_DAMPING = 0.1


@dataclass(frozen=True)
class Judgement:
    """The outcome of a criterion: ``ok`` (the claim agrees), ``criterion`` and ``measured`` in
    words, and the headline ``number`` (None: not defined, e.g. never settled) with its ``unit``
    and ``label``; ``threshold``: the value of ``number`` where the verdict changes, if one
    number decides it."""

    ok: bool
    criterion: str
    measured: str
    number: float | None
    label: str
    unit: str = "-"
    threshold: float | None = None


@dataclass(frozen=True)
class Criterion:
    """A registered criterion: the stages it reads and its judge (results tree -> Judgement)."""

    key: str
    needs: tuple[str, ...]
    judge: Callable[[dict], Judgement]


#: claim key -> Criterion (filled by :func:`criterion`).
CRITERIA: dict[str, Criterion] = {}


def criterion(key: str, needs: tuple[str, ...]):
    """Register the decorated function (results tree -> :class:`Judgement`) as the criterion
    of the claim ``key``, reading the results of the stages ``needs``."""

    def register(judge):
        CRITERIA[key] = Criterion(key, tuple(needs), judge)
        return judge

    return register


def _v(leaf) -> float:
    return leaf["value"]


def _mode(results: dict, kind: str, name: str) -> dict | None:
    return next((m for m in results["modes"][kind] if m["name"] == name), None)


def _fmt(x, unit: str = "", digits: int = 3) -> str:
    if x is None:
        return "never"
    return f"{x:.{digits}g}" + (f" {unit}" if unit else "")


def _model(r) -> dict:
    return r.get("model", {})


def hinge_words(r, added: bool = True) -> str:
    """The wing's hinge damping in words: its aerodynamic model and, if ``added``, the factor."""
    m = _model(r)
    aero = ("quasi-steady thin-airfoil wing damping" if m.get("wing_pitch_damping") ==
            "thin-airfoil" else "the wing's own aerodynamic (ac plunge) damping")  # fmt: skip
    k = m.get("damping_factor")
    if not added or not k:
        return f"hinge damping: {aero} only, none added"
    return f"hinge damping: {aero} + {k:g} × it added mechanically"


def alpha_words(r) -> str:
    """What the alpha controller measures, in words."""
    m = _model(r).get("alpha_measurement", "inertial")
    return ("α measured inertially, atan(w/u) of the inertial velocity" if m == "inertial"
            else "α measured by air data (vane), gusts included")  # fmt: skip


def model_words(r, alpha: bool = True, added: bool = True) -> str:
    """"[model: ...]" naming the hinge damping and (if ``alpha``) the alpha measurement."""
    parts = [hinge_words(r, added)] + ([alpha_words(r)] if alpha else [])
    return " [model: " + "; ".join(parts) + "]"


def _ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


@criterion("short_period", ("modes",))
def _short_period(r):
    f, x = _mode(r, "free", "short_period"), _mode(r, "fixed", "short_period")
    zf, zx = _v(f["damping"]), _v(x["damping"])
    wf, wx = _v(f["natural_frequency"]), _v(x["natural_frequency"])
    return Judgement(zf < zx and wf > wx, "ζ_free < ζ_fixed and ω0,free > ω0,fixed" +
                     model_words(r, alpha=False, added=False),
                     f"ζ {zf:.3f} vs {zx:.3f}; ω0 {wf:.3g} vs {wx:.3g} rad/s",
                     wf / wx, "ω0,sp free / fixed", threshold=1.0)  # fmt: skip


def _window(r) -> str:
    return f"0-{_v(r['steps']['elevator']['t_final']):g} s"


def _phugoid_peaks(r):
    e = r["steps"]["elevator"]["phugoid_speed_peak"]
    h = r["steps"]["hinge_moment"]["phugoid_speed_peak"]
    return _v(e["free"]), _v(e["fixed"]), _v(h["free"])


@criterion("elevator_phugoid", ("trim", "step-elevator", "step-hinge"))
def _elevator_phugoid(r):
    free, fixed, _ = _phugoid_peaks(r)
    return Judgement(free < PHUGOID_VISIBLE * fixed,
                     f"phugoid part of ΔV over {_window(r)}: free < {PHUGOID_VISIBLE:g} × fixed" +
                     model_words(r, alpha=False, added=False),
                     f"free {free:.3g} m/s, fixed {fixed:.3g} m/s (ratio {free / fixed:.2f})",
                     free / fixed, "phugoid ΔV free / fixed", threshold=PHUGOID_VISIBLE)


@criterion("wing_mode", ("modes",))
def _wing_mode(r):
    w, sp = _mode(r, "free", "wing"), _mode(r, "free", "short_period")
    in_fixed = _mode(r, "fixed", "wing") is not None
    words = model_words(r, alpha=False, added=False)
    if w is None:
        return Judgement(False, "the free wing has a mode named 'wing'" + words,
                         "no wing mode found", None, "ζ wing mode")
    zw, ww, wsp = _v(w["damping"]), _v(w["natural_frequency"]), _v(sp["natural_frequency"])
    return Judgement(ww > wsp and zw < POOR_DAMPING and not in_fixed,
                     f"free-wing-only mode with ω0 > ω0 of the short period and ζ < "
                     f"{POOR_DAMPING:g}" + words,
                     f"ω0 {ww:.3g} rad/s (short period {wsp:.3g} rad/s), ζ {zw:.3f}; in the "
                     f"fixed wing: {'yes' if in_fixed else 'no'}",
                     zw, "ζ wing mode", threshold=POOR_DAMPING)  # fmt: skip


@criterion("hinge_phugoid", ("trim", "step-elevator", "step-hinge"))
def _hinge_phugoid(r):
    free_e, fixed, free_h = _phugoid_peaks(r)
    return Judgement(free_h >= PHUGOID_VISIBLE * fixed,
                     f"phugoid part of ΔV over {_window(r)}, hinge step ≥ {PHUGOID_VISIBLE:g} × "
                     "that of the fixed wing's elevator step" +
                     model_words(r, alpha=False, added=False),
                     f"hinge step {free_h:.3g} m/s vs fixed wing, elevator {fixed:.3g} m/s (ratio "
                     f"{free_h / fixed:.2f}); free wing, elevator {free_e:.3g} m/s",
                     free_h / fixed, "phugoid ΔV hinge step / fixed elevator step",
                     threshold=PHUGOID_VISIBLE)  # fmt: skip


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


_TRAJECTORIES = ("zero-g", "partial-g")


def _worst_ratio(by_scenario: dict, a: str, b: str):
    """max over scenarios of by_scenario[s][a] / by_scenario[s][b] (never = infinite)."""
    ratios = []
    for c in by_scenario.values():
        x, y = _never(c[a]), _never(c[b])
        ratios.append(1.0 if x == y == math.inf else (x / y if y > 0 else math.inf))
    worst = max(ratios)
    return None if math.isinf(worst) or math.isnan(worst) else worst


@criterion("alpha_transient", _TRAJECTORIES)
def _alpha_transient(r):
    qs = _cases(r, "quasi_steady_time_s")
    k = _metric_terms(r)
    ok = all(_never(c["alpha"]) < _never(c["none"]) for c in qs.values())
    measured = "; ".join(f"{s}: {_fmt(c['alpha'], 's')} vs {_fmt(c['none'], 's')} uncontrolled"
                         for s, c in qs.items())  # fmt: skip
    return Judgement(ok, f"transient time (n_z within ±{k['tol']:g} g of its own level over "
                         f"every {k['window']:g} s) with alpha control < uncontrolled, both "
                         "trajectories" + model_words(r), measured,
                     _worst_ratio(qs, "alpha", "none"),
                     "transient time alpha / uncontrolled (worse trajectory)",
                     threshold=1.0)  # fmt: skip


@criterion("alpha_settling", _TRAJECTORIES)
def _alpha_settling(r):
    st = _cases(r, "settling_time_s")
    late = _cases(r, "rms_deviation_late_g")
    k = _metric_terms(r)
    ok = all(_never(c["alpha"]) < _never(c["none"]) for c in st.values())
    measured = "; ".join(
        f"{s}: {_fmt(c['alpha'], 's')} vs {_fmt(c['none'], 's')} uncontrolled (RMS n_z error "
        f"from {k['late']:g} s {late[s]['alpha']:.3f} vs {late[s]['none']:.3f} g; alpha + n_z "
        f"control settles at {_fmt(c['alpha+nz'], 's')})" for s, c in st.items())  # fmt: skip
    slowest = max(_never(c["alpha"]) for c in st.values())
    return Judgement(ok, f"settling time (n_z within ±{k['tol']:g} g of the set-point from then "
                         "on) with alpha control < uncontrolled, both trajectories; never = "
                         "infinite" + model_words(r), measured,
                     None if math.isinf(slowest) else slowest,
                     "settling time with alpha control (slower trajectory)", "s")  # fmt: skip


@criterion("nz_quality", _TRAJECTORIES)
def _nz_quality(r):
    late = _cases(r, "rms_deviation_late_g")
    k = _metric_terms(r)
    ok = all(c["alpha+nz"] < c["alpha"] for c in late.values())
    measured = "; ".join(f"{s}: {c['alpha+nz']:.4f} vs {c['alpha']:.4f} g"
                         for s, c in late.items())  # fmt: skip
    return Judgement(ok, f"RMS n_z error from {k['late']:g} s: alpha + n_z control < alpha "
                         "control, both trajectories" + model_words(r), measured,
                     _worst_ratio(late, "alpha+nz", "alpha"),
                     "RMS n_z error alpha + n_z / alpha (worse trajectory)",
                     threshold=1.0)  # fmt: skip


def _encounter(r, key):
    return {c: _v(m[key]) for c, m in r["gust_encounter"]["cases"].items()}


@criterion("gust_wing_adjusts", ("gust-encounter",))
def _gust_wing_adjusts(r):
    aw, af = _encounter(r, "std_alpha_wing_rad"), _encounter(r, "std_alpha_rad")
    return Judgement(aw["free"] < min(af["free"], aw["fixed"]),
                     "σ(α_wing) of the free wing in the field < its σ(α_fuselage) and < σ(α_wing) "
                     "of the fixed wing" + model_words(r, alpha=False),
                     f"σ(α_wing) free {aw['free']:.3g} rad vs fixed {aw['fixed']:.3g} rad; free "
                     f"wing σ(α_fuselage) {af['free']:.3g} rad",
                     aw["free"] / min(af["free"], aw["fixed"]),
                     "σ(α_wing) free / min(σ(α_fuselage), σ(α_wing) fixed)",
                     threshold=1.0)  # fmt: skip


@criterion("gust_alleviation", ("gust-encounter",))
def _gust_alleviation(r):
    nz = _encounter(r, "std_n_z_g")
    return Judgement(nz["free+alpha"] < nz["free"] < nz["fixed"],
                     "σ(n_z) in the same field: free + alpha < free < fixed" + model_words(r),
                     f"σ(n_z) free + alpha {nz['free+alpha']:.3g} g, free {nz['free']:.3g} g, "
                     f"fixed {nz['fixed']:.3g} g",
                     max(nz["free+alpha"] / nz["free"], nz["free"] / nz["fixed"]),
                     "max(σ free+alpha / free, σ free / fixed)", threshold=1.0)  # fmt: skip


def _band(r, band):
    g = r["gust"]
    edges = g["bands"][band]
    var = {c: {k: _v(x) for k, x in by_g.items()}
           for c, by_g in g["band_variance_nz"][band].items()}  # fmt: skip
    return var, f"{_v(edges['from']):.3g} to {_v(edges['to']):.3g} rad/s"


def _pair(var, a, b, op):
    """(holds for both gusts, text, the ratios var[a] / var[b] per gust) for the comparison
    var[a][gust] op var[b][gust]."""
    ok = all(op(var[a][g], var[b][g]) for g in var[a])
    ratios = {g: var[a][g] / var[b][g] for g in var[a]}
    text = "; ".join(f"{g}: {var[a][g]:.3g} vs {var[b][g]:.3g} g² (ratio {ratios[g]:.3g})"
                     for g in var[a])  # fmt: skip
    return ok, text, ratios


@criterion("gust_low", ("spectra",))
def _gust_low(r):
    var, span = _band(r, "low")
    ok, text, ratios = _pair(var, "free", "fixed", lambda a, b: a < b)
    return Judgement(ok, f"σ²_nz over {span}: free < fixed, u and w gust" + model_words(r, False),
                     text, max(ratios.values()), "σ²_nz free / fixed (larger of u, w)",
                     threshold=1.0)  # fmt: skip


@criterion("gust_short_period", ("spectra",))
def _gust_short_period(r):
    var, span = _band(r, "short_period")
    ok, text, ratios = _pair(var, "free", "fixed", lambda a, b: a > b)
    sp = r["gust"]["short_period"]
    wf, wx = _v(sp["free"]["natural_frequency"]), _v(sp["fixed"]["natural_frequency"])
    return Judgement(ok and wf > wx,
                     f"around the free wing's short period (ω0,sp,free = {wf:.3g} rad/s), σ²_nz "
                     f"over {span}: free > fixed, u and w gust, and ω0,sp free > fixed" +
                     model_words(r, alpha=False),
                     f"{text}; ω0,sp {wf:.3g} vs {wx:.3g} rad/s", min(ratios.values()),
                     "σ²_nz free / fixed around ω0,sp,free (smaller of u, w)",
                     threshold=1.0)  # fmt: skip


@criterion("gust_alpha", ("spectra",))
def _gust_alpha(r):
    var, span = _band(r, "short_period")
    ok, text, ratios = _pair(var, "free+alpha", "free", lambda a, b: a < b)
    return Judgement(ok, f"σ²_nz over {span}: free + alpha control < free, u and w gust" +
                     model_words(r), text, max(ratios.values()),
                     "σ²_nz free+alpha / free around ω0,sp,free (larger of u, w)",
                     threshold=1.0)  # fmt: skip


@criterion("gust_moment", ("spectra",))
def _gust_moment(r):
    var = {}
    for row in r["gust"]["variances"]:
        var.setdefault(row["configuration"], {})[row["gust"]] = _v(row["var_nz_psd"])
    ok, text, ratios = _pair(var, "free+alpha+moment", "free+alpha", lambda a, b: a < b)
    return Judgement(ok, "total σ²_nz: free + alpha + moment control < free + alpha, u and w "
                         "gust" + model_words(r), text, max(ratios.values()),
                     "σ²_nz free+alpha+moment / free+alpha (larger of u, w)",
                     threshold=1.0)  # fmt: skip


@criterion("gust_high", ("spectra",))
def _gust_high(r):
    var, span = _band(r, "above_wing_mode")
    ok, text, ratios = _pair(var, "free", "fixed", lambda a, b: a > b)
    ww = _v(r["gust"]["wing_mode_frequency"])
    return Judgement(ok, f"the decade above the free wing's wing mode (ω0 = {ww:.3g} rad/s), "
                         f"σ²_nz over {span}: free > fixed, u and w gust" +
                         model_words(r, alpha=False), text, min(ratios.values()),
                     "σ²_nz free / fixed above the wing mode (smaller of u, w)",
                     threshold=1.0)  # fmt: skip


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
    from . import paper  # read at call time: the registry may grow after import

    rows = []
    for c in paper.CLAIMS:
        j = CRITERIA[c.key].judge(results)
        rows.append({"key": c.key, "claim": c.text, "ref": c.ref, "criterion": j.criterion,
                     "measured": j.measured, "verdict": _verdict(j.ok),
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


# The free-wing concept's claims (settling, torque_lift, payload_interaction) register their
# criteria here, so that CRITERIA covers every claim of paper.CLAIMS once this module is loaded.
from . import concept_verdicts  # noqa: E402, F401
