"""Readings: the choices the paper leaves open, and how every claim's verdict depends on them.

A *reading* (:data:`READINGS`) is one open choice with the study's baseline answer and an
alternative the paper's text also admits. :func:`run_readings` changes one reading at a time,
evaluates every registered criterion (:data:`freewing.claims.registry.CRITERIA`) on the results
of the stages they need (:func:`freewing.study.stages.stages` with ``figures=False``) and
returns the robustness table: claim x reading -> verdict with its headline number, and the
headline "N of M claims agree under every reading; these depend on ...". A claim is a function
of the stage results, so a claim added to the registry is evaluated under every reading with no
change here.

The readings (:func:`admitted`):

- ``sweep``: hinge sweep Lambda = 0 (sec. IV.A: "the angle of sweepback was chosen as zero") or
  10 deg (Table 1); the aircraft is recalibrated to the baseline's trim with the baseline's
  knobs (:mod:`freewing.analysis.calibrate`);
- ``m0``: M0 matched by c-bar (the Table 1 lengths scale with it; no body moment) or by a body
  C_m0 at the c-bar of the hinge balance with an unloaded tail, M0 = m g x_ac - 2 m_w g x_cg
  (:func:`chord_from_hinge_balance`); recalibrated likewise;
- ``alpha``: the alpha controller measures alpha inertially (atan(w/u) of the inertial
  velocity; the paper's linear model takes u, w as inertial velocities) or by air data;
- ``hinge_damping``: the paper's model (the wing's own aerodynamic damping, the plunge of its ac,
  plus x20 of it added mechanically in secs. IV.B-C) or quasi-steady thin-airfoil wing damping
  with no factor (:class:`freewing.config.aero_sections.AerodynamicModel`).

Each reading's outcome is computed once per (baseline aircraft, code) and kept in the stage
cache under ``reading-<key>``; a reading that changes a verdict adds one compact figure
(``reading_<key>``): the headline number of each changed claim under the baseline and under the
reading, beside the value where the verdict turns.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ..claims import judge_all

#: The model options of the stages (:data:`freewing.study.stage.OPTIONS`) a study runs with.
Options = dict


@dataclass(frozen=True)
class Variant:
    """One set of answers: the aircraft and the stage options."""

    aircraft: object
    options: dict


@dataclass(frozen=True)
class Reading:
    """An open choice: ``key``, the ``question`` in words, ``where`` the paper leaves it open,
    and ``make(variant, target) -> (alternative variant, baseline words, alternative words)``,
    ``target`` the baseline's trim ({quantity: value}) that a changed aircraft is recalibrated
    to."""

    key: str
    question: str
    where: str
    make: Callable = field(repr=False)


def m0_matched_by(aircraft) -> str:
    """"chord" if the aircraft has no body C_m0 (M0 matched by c-bar), else "cm0"."""
    return "cm0" if aircraft.body.cm0 != 0.0 else "chord"


def chord_from_hinge_balance(aircraft, hinge_moment: float, g: float = 9.80665) -> float:
    """c-bar [m] from the hinge balance with the tail unloaded (the wing lift carries the weight
    m g) and the Table 1 lengths as fractions of c-bar: M0 = m g f_ac c - 2 m_w g f_cg c, with
    f_ac = -x_ac / c and f_cg = -x_cg / c (both behind the hinge, wing axes)."""
    c = aircraft.wing.mac
    f_ac, f_cg = -aircraft.wing.ac[0] / c, -aircraft.wing_half.cg[0] / c
    per_chord = g * (aircraft.total_mass * f_ac - 2.0 * aircraft.wing_half.mass * f_cg)
    if not per_chord > 0.0:
        raise ValueError("chord_from_hinge_balance: the hinge balance has no positive chord")
    return hinge_moment / per_chord


def _sweep(v: Variant, target: dict):
    from ..analysis.calibrate import calibrate

    s = v.aircraft.hinge.sweep_deg
    other, why = (10.0, "Table 1") if s == 0.0 else (0.0, "sec. IV.A")
    ac = v.aircraft.replace(**{"hinge.sweep_deg": other})
    cal = calibrate(ac, target, m0_by=m0_matched_by(v.aircraft))
    return (Variant(cal.aircraft, v.options), f"Λ = {s:g}°",
            f"Λ = {other:g}° ({why}), recalibrated: c̄ {cal.aircraft.wing.mac:.4g} m")


def _m0(v: Variant, target: dict):
    from ..analysis.calibrate import calibrate, with_chord

    ac = v.aircraft
    if m0_matched_by(ac) == "chord":
        cbar = chord_from_hinge_balance(ac, target["hinge_moment"])
        cal = calibrate(with_chord(ac, cbar), target, m0_by="cm0")
        return (Variant(cal.aircraft, v.options), f"by c̄ ({ac.wing.mac:.4g} m), C_m0 = 0",
                f"by a body C_m0 = {cal.aircraft.body.cm0:+.3g} at c̄ = {cbar:.4g} m "
                "(hinge balance, tail unloaded)")
    cal = calibrate(ac.replace(**{"body.cm0": 0.0}), target, m0_by="chord")
    return (Variant(cal.aircraft, v.options), f"by a body C_m0 = {ac.body.cm0:+.3g}",
            f"by c̄ = {cal.aircraft.wing.mac:.4g} m, C_m0 = 0")


def _alpha(v: Variant, target: dict):
    m = v.options["alpha_measurement"]
    other = "air" if m == "inertial" else "inertial"
    words = {"inertial": "inertial (atan(w/u) of the inertial velocity)",
             "air": "air data (vane, gusts included)"}
    return Variant(v.aircraft, {**v.options, "alpha_measurement": other}), words[m], words[other]


def _hinge_damping(v: Variant, target: dict):
    from ..claims.paper import CONDITIONS

    k = v.options["damping_factor"]
    ac = v.aircraft
    thin = ac.aerodynamic_model.wing_pitch_damping == "thin-airfoil"

    def words(thin_, k_):
        aero = "thin-airfoil wing damping" if thin_ else "ac-plunge damping"
        return f"{aero} + {k_:g} × it mechanical" if k_ else f"{aero}, no factor"

    if not thin and k:
        alt = Variant(ac.replace(**{"aerodynamic_model.wing_pitch_damping": "thin-airfoil"}),
                      {**v.options, "damping_factor": 0.0})
        return alt, words(False, k), "quasi-steady " + words(True, 0.0)
    paper = CONDITIONS["damping_factor"].value
    alt = Variant(ac.replace(**{"aerodynamic_model.wing_pitch_damping": "plunge"}),
                  {**v.options, "damping_factor": paper})
    return alt, words(thin, k), "the paper's " + words(False, paper)


#: The readings, in the order of the robustness table.
READINGS: dict[str, Reading] = {r.key: r for r in (
    Reading("sweep", "hinge-axis sweep Λ", "Table 1 (10°) vs sec. IV.A (zero)", _sweep),
    Reading("m0", "what matches the paper's M0", "Table 1 gives lengths in c̄ only; no C_m0 "
            "anywhere", _m0),
    Reading("alpha", "what the alpha controller measures", "sec. IV.B-C (not stated)", _alpha),
    Reading("hinge_damping", "the wing's pitch damping", "sec. IV.A ('small aerodynamic "
            "damping'), IV.B (×20)", _hinge_damping),
)}  # fmt: skip


def needed_stages(criteria=None) -> list[str]:
    """Names of the stages (in run order) that the registered criteria read."""
    from ..claims import CRITERIA
    from .stages import stages

    criteria = CRITERIA if criteria is None else criteria
    need = {s for c in criteria.values() for s in c.needs}
    return [s.name for s in stages() if s.name in need]


def _same_work(a: dict, b: dict) -> bool:
    """True if two stage parameter sets differ at most in ``figures``."""
    def drop(p):
        return {k: v for k, v in p.items() if k != "figures"}

    return drop(a) == drop(b)


def evaluate(variant: Variant, meta: dict, stage_names=None, reuse: dict | None = None) -> dict:
    """The results tree (:mod:`freewing.study.results`) of ``variant`` from the stages that
    the criteria need, numbers only, with its ``model``. ``reuse``: {stage name: (params,
    data)} already computed for the variant's aircraft; a stage whose parameters equal those
    (``figures`` aside: a stage's numbers do not depend on it) takes that data instead of
    running again."""
    from . import results as results_mod
    from .stage import model_of
    from .stages import stages

    names = needed_stages() if stage_names is None else stage_names
    reuse = reuse or {}
    data = {}
    for st in stages(variant.options, figures=False):
        if st.name not in names:
            continue
        done = reuse.get(st.name)
        if done is not None and _same_work(done[0], st.params):
            data[st.name] = done[1]
        else:
            data[st.name] = st.compute(variant.aircraft, **st.params).data
    tree = results_mod.build(meta, data)
    tree["model"] = model_of(variant.aircraft, variant.options)
    return tree


def _target(baseline: dict) -> dict:
    from ..analysis.calibrate import TRIM_KEYS

    return {k: baseline["trim"]["free"][k]["value"] for k in TRIM_KEYS}


def run_reading(reading: Reading, base: Variant, baseline: dict,
                stage_data: dict | None = None) -> dict:
    """One reading changed from ``base`` (whose results tree is ``baseline``): its words, the
    variant's model and every claim's judgement, and the names of the claims whose verdict
    changes. ``stage_data``: {stage name: (params, data)} of the baseline's stages, reused
    where the reading leaves the aircraft and a stage's parameters as they are (e.g. the
    trim, modes and steady sweeps under the alpha reading)."""
    variant, said, alt = reading.make(base, _target(baseline))
    same = variant.aircraft.content_hash() == base.aircraft.content_hash()
    tree = evaluate(variant, baseline["meta"], reuse=stage_data if same else None)
    judged = judge_all(tree)
    base_judged = judge_all(baseline)
    changed = [k for k in judged if judged[k]["verdict"] != base_judged[k]["verdict"]]
    return {"key": reading.key, "question": reading.question, "where": reading.where,
            "baseline": said, "alternative": alt, "model": tree["model"],
            "aircraft": variant.aircraft.to_dict(), "claims": judged, "changed": changed}


def headline(rows: list[dict], readings: list[dict]) -> dict:
    """{"agree_everywhere", "total", "depend": {claim: [reading keys]}, "text"} of the table."""
    depend = {}
    for r in readings:
        for k in r["changed"]:
            depend.setdefault(k, []).append(r["key"])
    agree = [row["key"] for row in rows if row["verdict"] == "agrees" and row["key"] not in depend]
    if depend:
        number = {row["key"]: i for i, row in enumerate(rows, 1)}
        tail = "; these depend on the readings: " + "; ".join(
            f"claim {number[k]}, {k.replace('_', ' ')} "
            f"({', '.join(x.replace('_', ' ') for x in v)})" for k, v in depend.items())
    else:
        tail = "; no verdict depends on a reading"
    text = (f"{len(agree)} of {len(rows)} claims agree under every reading" + tail + ".")
    return {"agree_everywhere": len(agree), "total": len(rows), "depend": depend, "text": text}


@dataclass
class ReadingsOutcome:
    """The robustness table (JSON-ready), the figures to write and one timing per reading
    (name, title, cached, seconds)."""

    table: dict
    figures: dict
    timings: list


def _reading_value(key: str, aircraft, options: dict, baseline: dict,
                   stage_data: dict | None) -> dict:
    """{"result", "figures"} of reading ``key`` (:func:`run_reading` and, where it changes a
    verdict, its comparison figure): what :func:`run_readings` caches per reading; a
    function of its arguments alone, so that a second process can compute it."""
    from ..rendering.reading_figure import comparison_figure
    from .stage import rendered, resolve_options

    res = run_reading(READINGS[key], Variant(aircraft, resolve_options(options)), baseline,
                      stage_data)
    figs = {}
    if res["changed"]:
        figs = rendered({f"reading_{key}": comparison_figure(res, judge_all(baseline))})
    return {"result": res, "figures": figs}


def run_readings(aircraft, options: dict, baseline: dict, claims: list[dict],
                 cache_for: Callable | None = None, listener=None,
                 readings: dict | None = None,
                 stage_data: dict | None = None, pool=None) -> ReadingsOutcome:
    """Change each reading of ``readings`` (default :data:`READINGS`) from the baseline
    (``aircraft``, stage ``options``; its results tree ``baseline`` and claim rows ``claims``,
    :func:`freewing.claims.comparison.claim_rows`) and tabulate every claim's verdict.
    ``cache_for(aircraft) -> StageCache`` caches each reading's outcome (None: no cache);
    ``listener`` gets start/finish per reading (:class:`freewing.study.progress.Listener`);
    ``stage_data``: {stage name: (params, data)} of the baseline's stages (:func:`run_reading`).
    ``pool``: a process pool (``concurrent.futures``) that computes every other reading the
    cache does not hold while this process computes the rest (None: all here)."""
    from .progress import StageRecord
    from .stage import model_of, resolve_options

    options = resolve_options(options)
    chosen = list((READINGS if readings is None else readings).values())
    params = {r.key: {"options": model_of(aircraft, options), "reading": r.key} for r in chosen}
    futures = {}
    if pool is not None and cache_for is not None:
        for reading in chosen[1::2]:
            if not cache_for(aircraft).load(f"reading-{reading.key}", params[reading.key])[0]:
                futures[reading.key] = pool.submit(_reading_value, reading.key, aircraft,
                                                   options, baseline, stage_data)  # fmt: skip
    base_judged = judge_all(baseline)
    out, figures, timings = [], {}, []
    for reading in chosen:
        name, title = f"reading-{reading.key}", f"reading: {reading.question}"
        if listener is not None:
            listener.start(name, title)
        t0 = time.perf_counter()

        def compute(reading=reading):
            if reading.key in futures:
                return futures[reading.key].result()
            return _reading_value(reading.key, aircraft, options, baseline, stage_data)

        if cache_for is None:
            value, hit = compute(), False
        else:
            value, hit = cache_for(aircraft).get(name, params[reading.key], compute)
        out.append(value["result"])
        figures.update(value["figures"])
        record = StageRecord(name, title, hit, time.perf_counter() - t0)
        timings.append(record)
        if listener is not None:
            listener.finish(record)
    table = {"baseline": {"model": baseline.get("model", {}),
                          "claims": {row["key"]: base_judged[row["key"]] for row in claims}},
             "readings": out, "headline": headline(claims, out)}
    return ReadingsOutcome(table, figures, timings)
