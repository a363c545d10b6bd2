"""The criteria of the paper's claims (:data:`freewing.claims.paper.CLAIMS`, sec. IV), each
registered in :data:`freewing.claims.registry.CRITERIA` with the stages it reads and judged
from the results tree alone. A new claim needs nothing but its entry in CLAIMS and its
registered function here.

Every criterion names the model it was computed with (:func:`freewing.claims.words.model_words`:
the hinge damping, what the alpha controller measures), read from ``results["model"]``
(:func:`freewing.study.stage.model_of`).

Thresholds that the paper's words leave open:

- "hardly excites" / "excites" the phugoid (Figs. 4, 5): the phugoid's part of the airspeed
  response over the figures' 0-30 s (:mod:`freewing.study.modal`) is below / at least
  :data:`PHUGOID_VISIBLE` times that of the fixed wing under the elevator step, the response
  the paper says "shows the phugoid";
- "poorly damped" wing mode: damping ratio below :data:`POOR_DAMPING`;
- gust frequency bands (Fig. 10, :data:`freewing.study.stages.SHORT_PERIOD_BAND` and its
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

from .registry import Judgement, criterion
from .registry import mode_of as _mode
from .registry import value as _v
from .words import model_words

PHUGOID_VISIBLE = 0.25
POOR_DAMPING = 0.1


def _fmt(x, unit: str = "", digits: int = 3) -> str:
    if x is None:
        return "never"
    return f"{x:.{digits}g}" + (f" {unit}" if unit else "")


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
    tol = k["tol"]
    why = ("alpha control alone leaves nothing for the n_z loop to remove: its RMS n_z error "
           "from " f"{k['late']:g} s is " + ", ".join(f"{c['alpha']:.4f} g ({s})"
                                                       for s, c in late.items()) +
           f", a fraction of the ±{tol:g} g band; the n_z loop adds its own transient")
    return Judgement(ok, f"RMS n_z error from {k['late']:g} s: alpha + n_z control < alpha "
                         "control, both trajectories" + model_words(r), measured,
                     _worst_ratio(late, "alpha+nz", "alpha"),
                     "RMS n_z error alpha + n_z / alpha (worse trajectory)",
                     threshold=1.0, why=why)  # fmt: skip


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
    ok, text, ratios = _pair(var, "free+alpha+nz", "free+alpha", lambda a, b: a < b)
    peak = r["gust"].get("closed_loop_peak")
    why = None
    if peak is not None:
        why = (f"the n_z loop raises the closed loop's n_z peak near {_v(peak['frequency']):.3g} "
               f"rad/s (w gust: {_v(peak['ratio']):.2g} × that of alpha control alone), and "
               "that peak carries more variance than the loop removes below 1 rad/s")
    return Judgement(ok, "total σ²_nz: free + alpha + n_z control < free + alpha, u and w "
                         "gust" + model_words(r), text, max(ratios.values()),
                     "σ²_nz free+alpha+nz / free+alpha (larger of u, w)",
                     threshold=1.0, why=why)  # fmt: skip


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

