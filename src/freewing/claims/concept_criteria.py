"""Verdicts on the free-wing concept's three claims (:data:`freewing.claims.paper.CONCEPT_CLAIMS`),
each a function of the results tree (the ``settling``, ``torque_lift``, ``payload`` parts of
:func:`freewing.study.concept_results.results_tree`, and the trajectories), so that it can be
evaluated for any aircraft and under every reading (:mod:`freewing.study.readings`). Each is
registered in the claims registry of :mod:`freewing.claims.registry` (:func:`criterion`, with
the stages it reads) and returns a :class:`Judgement` with its headline number: the slower
arc's settling time of the uncontrolled free wing (s, undefined if it never settles), the
largest |n_z - M/M0| of the steady sweep (g; the verdict turns at the band), and the larger
arc's ratio of the free wing's to the locked twin's wing-band n_z variance (turns at 1).

Thresholds the paper's words leave open:

- "settling to the desired g set-point": n_z within the band of the report's trajectory claims
  (+-``tolerance_g`` of the set-point, from then to the end of the usable window), the same
  test as claim "alpha_settling" but for the uncontrolled free wing;
- "a constant torque input will generate a more or less constant wing lift, and thus the
  desired specific acceleration": steady n_z at constant hinge moment within the same band of
  M/M0 over the whole airspeed range of the arcs (80-180 m/s) at every set-point;
- the wing-fuselage interaction (sec. I, issue 2) with the wing's damping "artificially
  increased" (sec. IV.A): the free wing's (x20) payload n_z variance in the wing-mode band at the
  paper's accelerometer position (the fuselage cg, sec. IV.A) is no larger than the locked-wing
  twin's, i.e. the wing mode adds no resonance, in every arc.
"""

from __future__ import annotations

from .registry import Judgement, criterion
from .registry import value as _v
from .words import hinge_words


def _fmt(x, unit: str = "", digits: int = 3, sign: bool = False) -> str:
    if x is None:
        return "never"
    return (f"{x:+.{digits}g}" if sign else f"{x:.{digits}g}") + (f" {unit}" if unit else "")


def _tolerance(r) -> float:
    return _v(next(iter(r["settling"].values()))["cases"]["free"]["tolerance_g"])


def _damping_words(part: dict, r) -> str:
    """" [model: hinge damping ...]" of a concept stage, from the damping factor it ran with
    and the aircraft's wing-damping model (``r["model"]``)."""
    k = _v(part["damping_factor"])
    return " [model: " + hinge_words({"model": {**r.get("model", {}), "damping_factor": k}}) + "]"


@criterion("settling", ("settling",))
def settling(r):
    """The uncontrolled free wing settles within the band in every arc."""
    s = r["settling"]
    tol = _tolerance(r)
    times = [_v(a["cases"]["free"]["settling_time_s"]) for a in s.values()]
    ok = all(t is not None for t in times)
    parts = []
    for a in s.values():
        f, x = a["cases"]["free"], a["cases"]["fixed"]
        parts.append(
            f"{_v(a['g_level']):g} g: free wing settles {_fmt(_v(f['settling_time_s']), 's')}, "
            f"to {_fmt(_v(f['residual_late_g']), 'g', sign=True)} from "
            f"{_v(f['late_start_s']):g} s (hinge balance predicts "
            f"{_fmt(_v(f['predicted_residual_late_g']), 'g', sign=True)}), RMS "
            f"{_fmt(_v(f['rms_deviation_late_g']), 'g')}; fixed wing (elevator preset) settles "
            f"{_fmt(_v(x['settling_time_s']), 's')}, to "
            f"{_fmt(_v(x['residual_late_g']), 'g', sign=True)}")
    def left(a):  # what keeps one arc from settling
        f = a["cases"]["free"]
        res, rms = _v(f["residual_late_g"]), _v(f["rms_deviation_late_g"])
        if res is not None and abs(res) > tol:
            return (f"{_v(a['g_level']):g} g: a steady offset of "
                    f"{_fmt(res, 'g', sign=True)} (the hinge balance predicts it)")
        return f"{_v(a['g_level']):g} g: still moving, RMS {_fmt(rms, 'g')} about the set-point"

    why = (f"never within ±{tol:g} g for good from the late start on; "
           + "; ".join(left(a) for a in s.values() if _v(a["cases"]["free"]["settling_time_s"])
                       is None))
    return Judgement(ok, f"uncontrolled free wing: n_z within ±{tol:g} g of the set-point from "
                         "then on (settling time), both arcs; never = disagrees" +
                         _damping_words(next(iter(s.values())), r), "; ".join(parts),
                     max(times) if ok else None,
                     "settling time of the uncontrolled free wing (slower arc)",
                     "s", why=why)  # fmt: skip


@criterion("torque_lift", ("torque-lift", "settling"))
def torque_lift(r):
    """Steady n_z at constant M within the band of M/M0 over the airspeeds, every set-point."""
    t = r["torque_lift"]
    tol = _v(t["tolerance"])
    V = [_v(v) for v in t["airspeeds"]]

    def worst(key, g):
        return max(abs(_v(n) - float(g)) for n in t[key][g])

    dev = {g: worst("n_free", g) for g in t["n_free"]}
    gap = max(abs(_v(a) - _v(b)) for g in t["n_free"]
              for a, b in zip(t["n_free"][g], t["n_balance"][g], strict=True))  # fmt: skip
    slopes = "; ".join(f"{g} g: {_v(t['slope_free'][g]):.2g} vs {_v(t['slope_fixed'][g]):.2g}"
                       for g in t["n_free"])  # fmt: skip
    arcs = "; ".join(f"{_v(a['g_level']):g} g: RMS "
                     f"{_fmt(_v(a['cases']['free']['rms_deviation_late_g']), 'g')}"
                     for a in r["settling"].values())  # fmt: skip
    measured = (
        "max |n_z − M/M0| over " + f"{min(V):g}–{max(V):g} m/s: "
        + ", ".join(f"{g} g {d:.3g}" for g, d in dev.items())
        + f" (hinge balance within {gap:.1g}); dn_z/dV at {_v(t['reference_airspeed']):g} m/s, "
        f"constant M vs fixed wing at constant elevator (g per m/s): {slopes}; uncontrolled "
        f"arcs, n_z − M/M0 from 5 s: {arcs}; hinge moment per g "
        f"{_v(t['moment_per_g']):.4g} N m = lift term {_v(t['lift_moment_per_g']):.4g} − "
        f"wing-weight term {_v(t['wing_weight_moment_per_g']):.4g} (M0 "
        f"{_v(t['m0']):.4g} N m)")
    return Judgement(all(d <= tol for d in dev.values()),
                     f"steady flight at constant hinge moment M = g M0 (fuselage α = 0): "
                     f"|n_z − M/M0| ≤ {tol:g} g over {min(V):g}–{max(V):g} m/s at every "
                     "set-point", measured, max(dev.values()),
                     "max |n_z − M/M0|, steady, constant M (worst set-point)", "g",
                     threshold=tol)  # fmt: skip


#: The payload criterion's own uncertainty: the paper's "x20" hinge damping, read as 20 or 21
#: times the aerodynamic damping (:func:`freewing.control.with_wing_damping`), is 5 % in the
#: damping that sets the wing-band variance.
PAYLOAD_UNCERTAINTY = (0.05, "the ×20 hinge damping read as 20 or 21 times: 5 %")


@criterion("payload_interaction", ("payload", "zero-g", "partial-g"))
def payload(r):
    """With the added hinge damping the free wing's wing-band n_z variance at the cg <= the
    locked twin's."""
    p = r["payload"]["arcs"]
    ok = True
    parts, ratios = [], []
    for a in p.values():
        c = a["configurations"]
        f, lk, un = (_v(c[k]["var_wing"]) for k in ("free", "locked", "free-undamped"))
        ok = ok and f <= lk
        ratios.append(f / lk)
        parts.append(
            f"{_v(a['g_level']):g} g arc: wing band {_v(a['wing_band']['from']):.3g}–"
            f"{_v(a['wing_band']['to']):.3g} rad/s, σ² free / locked {f / lk:.2f}, no "
            f"extra damping / locked {un / lk:.3g}; RMS n_z 1–1000 rad/s free "
            f"{_v(c['free']['var_all']) ** 0.5:.3g} g, locked "
            f"{_v(c['locked']['var_all']) ** 0.5:.3g} g; least along the fuselage at x = "
            f"{_v(c['free']['best_in_fuselage_all']):+.2f} m (wing band: "
            f"{_v(c['free']['best_in_fuselage_wing']):+.2f} m)")
    traj = r.get("trajectories", {})
    wi = [f"{n}: peak {_fmt(_v(t['cases']['alpha+nz'].get('wing_interaction_peak_g')), 'g')}"
          for n, t in traj.items() if "alpha+nz" in t.get("cases", {})]
    measured = "; ".join(parts) + ("; wing motion's part of n_z in the trajectories (α + n_z "
                                   "control): " + ", ".join(wi) if wi else "")
    return Judgement(ok, "Dryden u + w gusts at each arc entry: σ²(n_z) at the fuselage cg in "
                         "the wing-mode band, free wing ≤ locked-wing twin, every arc" +
                         _damping_words(r["payload"], r), measured, max(ratios),
                     "σ²_nz wing band, free / locked wing (larger arc)",
                     threshold=1.0, uncertainty=PAYLOAD_UNCERTAINTY)  # fmt: skip
