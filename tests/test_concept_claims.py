"""The free-wing concept's three claims (automatic settling, constant torque -> constant n_z,
the wing's effect on the payload) are computed from the run: each verdict follows its numbers,
and changing the aircraft (or the hinge damping) changes the verdicts as the physics says."""

from __future__ import annotations

import pytest

import freewing as fw
from freewing.claims import CRITERIA, Judgement
from freewing.claims.paper import CLAIMS, CONCEPT_CLAIMS
from freewing.study.concept_results import results_tree
from freewing.study.concept_stages import concept_stages

REF = fw.Aircraft.reference()
#: numbers only, as the readings run them (freewing.study.readings)
STAGES = {s.name: s for s in concept_stages(figures=False)}
KEYS = [c.key for c in CONCEPT_CLAIMS]


def balanced(ac):
    """No sweep, the wing ac at the aircraft cg (hinge moved along x), no body moment."""
    m, m_w = ac.total_mass, 2 * ac.wing_half.mass
    d_ac, d_cg = -ac.wing.ac[0], -ac.wing_half.cg[0]
    hx = (d_ac - m_w / m * d_cg) / (1.0 - m_w / m)
    return ac.replace(**{"hinge.sweep_deg": 0.0, "hinge.position": [hx, 0.0, 0.0],
                         "body.cm0": 0.0, "body.cm_q": 0.0, "body.cm_alpha": 0.0})


def run(aircraft, name, **params):
    st = STAGES[name]
    return st.compute(aircraft, **{**st.params, **params}).data


@pytest.fixture(scope="module")
def reference():
    return {name: run(REF, name) for name in STAGES}


def verdicts(data):
    tree = results_tree(data)
    return {k: CRITERIA[k].judge(tree).ok for k in KEYS}, tree


def test_claims_are_registered_and_scored(reference):
    assert set(KEYS) <= set(CRITERIA)
    assert set(CONCEPT_CLAIMS) <= set(CLAIMS)
    stage_names = {s.name for s in concept_stages()}
    ok, tree = verdicts(reference)
    for k in KEYS:
        assert set(CRITERIA[k].needs) & stage_names
        j = CRITERIA[k].judge(tree)
        assert isinstance(j, Judgement) and isinstance(j.ok, bool)
        assert j.criterion and j.measured and j.label
        if j.threshold is not None:  # the headline number decides the verdict
            assert j.ok == (j.number <= j.threshold)


def test_numbers_do_not_depend_on_the_figures_flag():
    """The readings run the stages numbers-only: the data must be what the report shows."""
    st = {s.name: s for s in concept_stages(figures=True)}["torque-lift"]
    full = st.compute(REF, **st.params)
    assert full.figures and full.files
    assert run(REF, "torque-lift") == full.data


def test_the_damping_option_reaches_the_stages():
    by = {s.name: s.params for s in concept_stages({"damping_factor": 3.0})}
    assert by["settling"]["damping_factor"] == by["payload"]["damping_factor"] == 3.0


def test_each_verdict_follows_its_numbers(reference):
    ok, tree = verdicts(reference)
    s = tree["settling"]
    assert ok["settling"] == all(a["cases"]["free"]["settling_time_s"]["value"] is not None
                                 for a in s.values())  # fmt: skip
    t = tree["torque_lift"]
    worst = max(abs(n["value"] - float(g)) for g, row in t["n_free"].items() for n in row)
    assert ok["torque_lift"] == (worst <= t["tolerance"]["value"])
    arcs = tree["payload"]["arcs"].values()
    assert ok["payload_interaction"] == all(
        a["configurations"]["free"]["var_wing"]["value"]
        <= a["configurations"]["locked"]["var_wing"]["value"] for a in arcs)


def test_no_body_moment_settles_and_holds_n_z_a_body_moment_does_not(reference):
    """Without a body moment and with the wing ac at the cg the tail carries no load, so the
    hinge balance gives n = M / M1 at every airspeed and alpha: the uncontrolled free wing
    settles in both arcs and the steady n_z stays at M/M0. A body C_m0 of 0.05 needs a tail load
    proportional to q-bar, ~0.3 g at 150 m/s through the hinge balance: both claims fail."""
    good = {**reference, "settling": run(balanced(REF), "settling"),
            "torque-lift": run(balanced(REF), "torque-lift")}
    bad_ac = REF.replace(**{"body.cm0": 0.05})
    bad = {**reference, "settling": run(bad_ac, "settling"),
           "torque-lift": run(bad_ac, "torque-lift")}
    ok_good, _ = verdicts(good)
    ok_bad, tree_bad = verdicts(bad)
    assert ok_good["settling"] and ok_good["torque_lift"]
    assert not ok_bad["settling"] and not ok_bad["torque_lift"]
    for a in tree_bad["settling"].values():
        f = a["cases"]["free"]
        assert f["residual_late_g"]["value"] == pytest.approx(
            f["predicted_residual_late_g"]["value"], abs=0.01)


def test_the_fixed_wing_twin_does_not_settle_at_partial_g(reference):
    """At constant elevator the fixed wing keeps its lift coefficient, so its n_z falls with the
    airspeed along the arc (~V^2) and leaves the band."""
    f = reference["settling"]["partial-g"]["cases"]["fixed"]
    assert f["settling_time_s"] is None and f["residual_late_g"] < -0.05


def test_without_extra_hinge_damping_the_wing_mode_shows_in_the_payload(reference):
    undamped = {**reference, "payload": run(REF, "payload", damping_factor=0.0)}
    ok, tree = verdicts(undamped)
    assert not ok["payload_interaction"]
    ratio = [a["configurations"]["free"]["var_wing"]["value"]
             / a["configurations"]["locked"]["var_wing"]["value"]
             for a in tree["payload"]["arcs"].values()]  # fmt: skip
    assert min(ratio) > 5.0


def test_concept_claims_come_last_and_the_tree_is_json(reference):
    import json

    keys = [c.key for c in CLAIMS]
    assert keys[-len(CONCEPT_CLAIMS):] == [c.key for c in CONCEPT_CLAIMS]
    json.dumps(results_tree(reference), allow_nan=False)


def test_the_hinge_balance_explains_what_the_free_wing_settles_to(reference):
    """Along the uncontrolled arcs the quasi-static hinge balance, fed the run's own airspeed,
    alpha and pitch rate, predicts the level n_z settles to: the rest is the decaying short
    period and wing mode."""
    for a in reference["settling"].values():
        f = a["cases"]["free"]
        assert f["residual_late_g"] == pytest.approx(f["predicted_residual_late_g"], abs=0.005)
        assert f["rms_n_z_minus_predicted_late_g"] < 0.01
