"""The robustness table of ``freewing reproduce``: computed from the aircraft, claim by claim and
reading by reading; a claim added to the registry is evaluated under every reading."""

from __future__ import annotations

import pytest

import freewing as fw
from freewing.claims import comparison, paper, registry
from freewing.study import readings
from freewing.study.readings import READINGS, Variant, evaluate, headline


def _table(aircraft, keys=("alpha",)):
    base = Variant(aircraft, {"damping_factor": 20.0, "alpha_measurement": "inertial"})
    tree = evaluate(base, {"aircraft": {"name": aircraft.name}})
    claims = comparison.claim_rows(tree)
    return readings.run_readings(aircraft, base.options, tree, claims,
                                 readings={k: READINGS[k] for k in keys}).table


@pytest.fixture(scope="module")
def tables():
    """The table (alpha reading only) of the reference and of the reference with the body
    moment that earlier versions used to match M0 (C_m0 = +0.0159)."""
    ref = fw.Aircraft.reference()
    return _table(ref), _table(ref.replace(**{"body.cm0": 0.0159287}))


def test_one_value_of_the_aircraft_changes_the_table(tables):
    a, b = tables
    va = a["baseline"]["claims"]["alpha_settling"]
    vb = b["baseline"]["claims"]["alpha_settling"]
    # with C_m0 = 0 alpha control alone settles to the set-point; with the old knob it never
    # does (the tail carries the q-bar moment in free fall): the verdict and its number change
    assert va["verdict"] == "agrees" and va["number"] < 2.0
    assert vb["verdict"] == "disagrees" and vb["number"] is None
    ra, rb = a["readings"][0], b["readings"][0]
    assert ra["key"] == rb["key"] == "alpha"
    assert ra["claims"]["gust_alleviation"]["number"] != rb["claims"]["gust_alleviation"]["number"]


def test_the_alpha_reading_leaves_the_wind_free_claims_alone(tables):
    a, _ = tables
    r = a["readings"][0]
    assert r["model"]["alpha_measurement"] == "air"
    for key in ("short_period", "wing_mode", "elevator_phugoid", "hinge_phugoid"):
        assert r["claims"][key] == a["baseline"]["claims"][key]
    # air-data alpha pitches the fuselage into the gusts: n_z in the field is no longer smaller
    assert "gust_alleviation" in r["changed"]


def test_headline_counts_the_claims_that_agree_under_every_reading():
    rows = [{"key": "a", "verdict": "agrees"}, {"key": "b", "verdict": "agrees"},
            {"key": "c", "verdict": "disagrees"}]
    reads = [{"key": "sweep", "changed": ["b"]}, {"key": "alpha", "changed": ["b", "c"]}]
    h = headline(rows, reads)
    assert h["agree_everywhere"] == 1 and h["total"] == 3
    assert h["depend"] == {"b": ["sweep", "alpha"], "c": ["alpha"]}
    assert h["text"].startswith("1 of 3 claims agree under every reading; these depend on")


def test_a_registered_claim_is_judged_under_every_reading(monkeypatch):
    """A new claim is a function of the stage results: registering it is all it takes for the
    baseline and every reading to judge it."""
    claim = paper.Claim("dummy_fast_wing", "The wing mode is faster than 20 rad/s.", "test")
    monkeypatch.setattr(paper, "CLAIMS", (*paper.CLAIMS, claim))

    @registry.criterion("dummy_fast_wing", ("modes",))
    def _fast(r):
        w = next(m for m in r["modes"]["free"] if m["name"] == "wing")
        f = w["natural_frequency"]["value"]
        return registry.Judgement(f > 20.0, "ω0,wing > 20 rad/s", f"{f:.3g} rad/s", f,
                                  "ω0,wing", "rad/s", 20.0)

    try:
        table = _table(fw.Aircraft.reference())
        for claims in (table["baseline"]["claims"], table["readings"][0]["claims"]):
            assert claims["dummy_fast_wing"]["verdict"] == "agrees"
            assert claims["dummy_fast_wing"]["number"] > 20.0
        assert readings.needed_stages({"d": registry.CRITERIA["dummy_fast_wing"]}) == ["modes"]
    finally:
        registry.CRITERIA.pop("dummy_fast_wing")


def test_every_claim_has_a_registered_criterion_reading_known_stages():
    from freewing.study.stages import stages

    names = {s.name for s in stages()}
    assert {c.key for c in paper.CLAIMS} == set(registry.CRITERIA)
    for c in registry.CRITERIA.values():
        assert c.needs and set(c.needs) <= names, c.key


def test_a_reading_reuses_only_a_stage_of_the_same_aircraft_and_parameters(monkeypatch):
    """A numbers-only stage takes the baseline's data when its parameters equal the baseline
    stage's (``figures`` aside), and runs when any other parameter differs."""
    from freewing.study import results
    from freewing.study.stages import stages

    monkeypatch.setattr(results, "build", lambda meta, data: {"data": data})
    ac = fw.Aircraft.reference()
    v = Variant(ac, {"damping_factor": 20.0, "alpha_measurement": "inertial"})
    full = {s.name: s.params for s in stages(v.options, figures=True)}
    assert all(p["figures"] for p in full.values())
    reuse = {"modes": (full["modes"], "baseline modes"),
             "trim": ({**full["trim"], "airspeed": 151.0}, "stale trim")}
    tree = evaluate(v, {}, stage_names=["trim", "modes"], reuse=reuse)
    assert tree["data"]["modes"] == "baseline modes"
    assert tree["data"]["trim"]["free"]["airspeed"] == pytest.approx(150.0)
