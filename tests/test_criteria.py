"""Issue 30 item 1: every claim's criterion on made-up results trees. Each verdict must flip
where its criterion says, on both sides of its threshold (strict or not, as written), with
mixed outcomes across set-points, gusts and arcs, and the headline number must be the one the
criterion names (the worse trajectory, the larger or smaller of the two gusts)."""

from __future__ import annotations

import copy
import math

import pytest

from freewing.claims import CRITERIA
from freewing.claims.comparison import trim_rows
from freewing.claims.paper import CLAIMS, TRIM, TRIM_TOLERANCE
from freewing.claims.paper_criteria import PHUGOID_VISIBLE, POOR_DAMPING


def leaf(v, unit="-"):
    return {"value": v, "unit": unit}


def mode(name, damping, frequency):
    return {"name": name, "damping": leaf(damping), "natural_frequency": leaf(frequency)}


GUSTS = ("u", "w")
CONFS = ("free", "fixed", "free+alpha", "free+alpha+nz")


def base_tree() -> dict:
    """A tree on which every paper claim agrees, with round numbers far from every threshold."""
    traj_case = {"quasi_steady_time_s": 10.0, "settling_time_s": 12.0,
                 "rms_deviation_late_g": 0.02, "tolerance_g": 0.01, "late_start_s": 5.0}
    cases = {"none": dict(traj_case),
             "alpha": {**traj_case, "quasi_steady_time_s": 4.0, "settling_time_s": 6.0,
                       "rms_deviation_late_g": 0.01},
             "alpha+nz": {**traj_case, "settling_time_s": 5.0, "rms_deviation_late_g": 0.005}}
    band_var = {"low": {"free": 1.0, "fixed": 2.0}, "short_period": {"free": 4.0, "fixed": 2.0},
                "above_wing_mode": {"free": 4.0, "fixed": 1.0}}
    band_var["short_period"]["free+alpha"] = 1.0
    return {
        "model": {},
        "modes": {"free": [mode("short_period", 0.3, 6.0), mode("wing", 0.05, 30.0)],
                  "fixed": [mode("short_period", 0.5, 4.0)]},
        "steps": {"elevator": {"t_final": leaf(30.0, "s"),
                               "phugoid_speed_peak": {"free": leaf(0.5), "fixed": leaf(4.0)}},
                  "hinge_moment": {"phugoid_speed_peak": {"free": leaf(2.0)}}},
        "trajectories": {
            name: {"g_level": leaf(g), "quasi_steady_window": leaf(2.0),
                   "cases": {c: {k: leaf(v) for k, v in m.items()} for c, m in cases.items()}}
            for name, g in (("zero-g", 0.0), ("partial-g", 0.38))},
        "gust_encounter": {"cases": {
            "free": {"std_alpha_wing_rad": leaf(0.001), "std_alpha_rad": leaf(0.004),
                     "std_n_z_g": leaf(0.02)},
            "fixed": {"std_alpha_wing_rad": leaf(0.004), "std_alpha_rad": leaf(0.004),
                      "std_n_z_g": leaf(0.04)},
            "free+alpha": {"std_alpha_wing_rad": leaf(0.001), "std_alpha_rad": leaf(0.002),
                           "std_n_z_g": leaf(0.01)}}},
        "gust": {
            "bands": {b: {"from": leaf(0.1), "to": leaf(1.0)} for b in band_var},
            "band_variance_nz": {b: {c: {g: leaf(v) for g in GUSTS} for c, v in by_c.items()}
                                 for b, by_c in band_var.items()},
            "short_period": {"free": {"natural_frequency": leaf(6.0)},
                             "fixed": {"natural_frequency": leaf(4.0)}},
            "wing_mode_frequency": leaf(30.0),
            "variances": [{"configuration": c, "gust": g, "var_nz_psd": leaf(v)}
                          for c, v in (("free+alpha", 2.0), ("free+alpha+nz", 1.0))
                          for g in GUSTS]},
    }


def concept_tree() -> dict:
    """A tree on which the free-wing concept's three claims agree."""
    free = {"settling_time_s": 8.0, "residual_late_g": 0.001, "late_start_s": 5.0,
            "predicted_residual_late_g": 0.001, "rms_deviation_late_g": 0.002,
            "tolerance_g": 0.01}
    fixed = {"settling_time_s": None, "residual_late_g": 0.05}
    per_g = {"0": [leaf(0.001), leaf(-0.002)], "0.5": [leaf(0.5), leaf(0.503)]}
    conf = {"var_wing": 1.0, "var_all": 4.0, "best_in_fuselage_all": 0.1,
            "best_in_fuselage_wing": 0.2}
    arc = {"wing_band": {"from": leaf(20.0), "to": leaf(40.0)},
           "configurations": {"free": {k: leaf(v) for k, v in conf.items()},
                              "locked": {k: leaf(2 * v) for k, v in conf.items()},
                              "free-undamped": {k: leaf(5 * v) for k, v in conf.items()}}}
    return {
        "model": {},
        "settling": {name: {"g_level": leaf(g), "damping_factor": leaf(20.0),
                            "cases": {"free": {k: leaf(v) for k, v in free.items()},
                                      "fixed": {k: leaf(v) for k, v in fixed.items()}}}
                     for name, g in (("zero-g", 0.0), ("partial-g", 0.5))},
        "torque_lift": {"tolerance": leaf(0.0078125), "airspeeds": [leaf(80.0), leaf(180.0)],
                        "n_free": per_g, "n_balance": copy.deepcopy(per_g),
                        "slope_free": {g: leaf(0.0) for g in per_g},
                        "slope_fixed": {g: leaf(0.01) for g in per_g},
                        "reference_airspeed": leaf(150.0), "moment_per_g": leaf(60.0),
                        "lift_moment_per_g": leaf(70.0), "wing_weight_moment_per_g": leaf(10.0),
                        "m0": leaf(60.0)},
        "payload": {"damping_factor": leaf(20.0),
                    "arcs": {name: {**copy.deepcopy(arc), "g_level": leaf(g)}
                             for name, g in (("zero-g", 0.0), ("partial-g", 0.5))}},
    }


def judge(key, tree):
    return CRITERIA[key].judge(tree)


def test_the_made_up_trees_agree_with_every_claim():
    """The starting point of every test below: each claim agrees, so a flip is the change's."""
    tree = {**base_tree(), **concept_tree()}
    assert {c.key for c in CLAIMS} == set(CRITERIA)
    for c in CLAIMS:
        assert judge(c.key, tree).ok, c.key


def _set(tree, path, value):
    node = tree
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = leaf(value) if not isinstance(value, dict) else value


def _with(changes, tree=None):
    tree = copy.deepcopy(base_tree() if tree is None else tree)
    for path, value in changes:
        _set(tree, path, value)
    return tree


def _mode_tree(kind, name, **values):
    tree = base_tree()
    m = next(m for m in tree["modes"][kind] if m["name"] == name)
    for k, v in values.items():
        m[k] = leaf(v)
    return tree


# --- modes (sec. IV.A) -------------------------------------------------------------------------

@pytest.mark.parametrize(("free_damping", "free_freq", "ok"), [
    (0.49, 6.0, True), (0.5, 6.0, False), (0.51, 6.0, False),  # ζ_free < ζ_fixed, strictly
    (0.3, 4.01, True), (0.3, 4.0, False), (0.3, 3.9, False),  # ω_free > ω_fixed, strictly
    (0.6, 3.0, False),  # both wrong
])
def test_short_period_needs_both_less_damping_and_higher_frequency(free_damping, free_freq, ok):
    tree = _mode_tree("free", "short_period", damping=free_damping, natural_frequency=free_freq)
    j = judge("short_period", tree)
    assert j.ok is ok
    assert j.number == pytest.approx(free_freq / 4.0)


@pytest.mark.parametrize(("damping", "freq", "in_fixed", "ok"), [
    (POOR_DAMPING * 0.99, 30.0, False, True), (POOR_DAMPING, 30.0, False, False),
    (0.05, 6.01, False, True), (0.05, 6.0, False, False),  # faster than the short period
    (0.05, 30.0, True, False),  # a wing mode in the fixed wing too is not the free wing's own
])
def test_wing_mode_is_fast_poorly_damped_and_only_the_free_wings(damping, freq, in_fixed, ok):
    tree = _mode_tree("free", "wing", damping=damping, natural_frequency=freq)
    if in_fixed:
        tree["modes"]["fixed"].append(mode("wing", 0.05, 30.0))
    j = judge("wing_mode", tree)
    assert j.ok is ok and j.number == damping and j.threshold == POOR_DAMPING


def test_no_wing_mode_disagrees_without_a_number():
    tree = base_tree()
    tree["modes"]["free"] = [m for m in tree["modes"]["free"] if m["name"] != "wing"]
    j = judge("wing_mode", tree)
    assert not j.ok and j.number is None


# --- the phugoid under the two steps (Figs. 4, 5): 0.25 x the fixed wing's 4.0 m/s is 1.0 ------

@pytest.mark.parametrize(("free", "ok"), [(0.99, True), (1.0, False), (1.01, False)])
def test_elevator_hardly_excites_the_phugoid_below_the_visible_fraction(free, ok):
    j = judge("elevator_phugoid", _with([(("steps", "elevator", "phugoid_speed_peak", "free"),
                                          free)]))
    assert j.ok is ok
    assert j.number == pytest.approx(free / 4.0) and j.threshold == PHUGOID_VISIBLE


@pytest.mark.parametrize(("hinge", "ok"), [(0.99, False), (1.0, True), (1.01, True)])
def test_hinge_step_excites_the_phugoid_at_the_visible_fraction(hinge, ok):
    j = judge("hinge_phugoid", _with([(("steps", "hinge_moment", "phugoid_speed_peak", "free"),
                                       hinge)]))
    assert j.ok is ok
    assert j.number == pytest.approx(hinge / 4.0)


def test_the_hinge_phugoid_is_compared_with_the_fixed_wings_elevator_step():
    """The free wing's own elevator-step phugoid does not enter the hinge claim."""
    j = judge("hinge_phugoid", _with([(("steps", "elevator", "phugoid_speed_peak", "free"),
                                       3.9)]))
    assert j.ok and j.number == pytest.approx(2.0 / 4.0)


# --- the trajectories (Figs. 7, 8), both must hold ----------------------------------------------

def _traj(changes):
    return _with([(("trajectories", s, "cases", c, k), v) for s, c, k, v in changes])


@pytest.mark.parametrize(("alpha_zero", "alpha_partial", "ok", "number"), [
    (9.9, 4.0, True, 0.99), (10.0, 4.0, False, 1.0), (4.0, 10.1, False, 1.01),
    (None, 4.0, False, None),  # alpha never quasi-steady: infinitely slow
])
def test_alpha_transient_is_shorter_in_both_trajectories(alpha_zero, alpha_partial, ok, number):
    tree = _traj([("zero-g", "alpha", "quasi_steady_time_s", alpha_zero),
                  ("partial-g", "alpha", "quasi_steady_time_s", alpha_partial)])
    j = judge("alpha_transient", tree)
    assert j.ok is ok
    assert j.number == (None if number is None else pytest.approx(number))


def test_alpha_transient_against_an_uncontrolled_run_that_never_settles():
    tree = _traj([("zero-g", "none", "quasi_steady_time_s", None)])
    j = judge("alpha_transient", tree)
    assert j.ok and j.number == pytest.approx(0.4)  # the other trajectory is the worse one


@pytest.mark.parametrize(("alpha_zero", "alpha_partial", "ok", "number"), [
    (11.9, 6.0, True, 11.9), (12.0, 6.0, False, 12.0), (6.0, 12.5, False, 12.5),
    (6.0, None, False, None),
])
def test_alpha_settles_sooner_in_both_trajectories(alpha_zero, alpha_partial, ok, number):
    tree = _traj([("zero-g", "alpha", "settling_time_s", alpha_zero),
                  ("partial-g", "alpha", "settling_time_s", alpha_partial)])
    j = judge("alpha_settling", tree)
    assert j.ok is ok and j.number == number  # the slower trajectory's settling time


def test_alpha_settling_against_an_uncontrolled_run_that_never_settles():
    j = judge("alpha_settling", _traj([("partial-g", "none", "settling_time_s", None)]))
    assert j.ok


@pytest.mark.parametrize(("nz_zero", "nz_partial", "ok", "number"), [
    (0.0099, 0.005, True, 0.99), (0.01, 0.005, False, 1.0), (0.005, 0.0101, False, 1.01),
])
def test_nz_control_improves_the_late_error_in_both_trajectories(nz_zero, nz_partial, ok,
                                                                   number):
    tree = _traj([("zero-g", "alpha+nz", "rms_deviation_late_g", nz_zero),
                  ("partial-g", "alpha+nz", "rms_deviation_late_g", nz_partial)])
    j = judge("nz_quality", tree)
    assert j.ok is ok and j.number == pytest.approx(number)


# --- the flight through one turbulence field (Fig. 9) -------------------------------------------

def _enc(case, key, value):
    return _with([(("gust_encounter", "cases", case, key), value)])


@pytest.mark.parametrize(("case", "key", "value", "ok"), [
    ("free", "std_alpha_wing_rad", 0.0039, True), ("free", "std_alpha_wing_rad", 0.004, False),
    ("free", "std_alpha_rad", 0.001, False),  # not below its own fuselage's α
    ("fixed", "std_alpha_wing_rad", 0.001, False),  # not below the fixed wing's
])
def test_gust_wing_adjusts_below_both_references(case, key, value, ok):
    j = judge("gust_wing_adjusts", _enc(case, key, value))
    assert j.ok is ok and (j.number < 1.0) is ok


@pytest.mark.parametrize(("case", "value", "ok", "number"), [
    ("free", 0.039, True, 0.039 / 0.04), ("free", 0.04, False, 1.0),
    ("free+alpha", 0.02, False, 1.0), ("free+alpha", 0.0199, True, 0.995),
    ("fixed", 0.02, False, 1.0),
])
def test_gust_alleviation_orders_all_three(case, value, ok, number):
    j = judge("gust_alleviation", _enc(case, "std_n_z_g", value))
    assert j.ok is ok and j.number == pytest.approx(number)


# --- gust spectra (Fig. 10): every band claim must hold for both gusts ---------------------------

def _band(band, conf, u, w):
    tree = base_tree()
    tree["gust"]["band_variance_nz"][band][conf] = {"u": leaf(u), "w": leaf(w)}
    return tree


@pytest.mark.parametrize(("u", "w", "ok", "number"), [
    (1.0, 1.0, True, 0.5), (1.99, 1.0, True, 0.995), (2.0, 1.0, False, 1.0),
    (1.0, 3.0, False, 1.5),  # one gust of the two
])
def test_gust_low_free_below_fixed_for_both_gusts(u, w, ok, number):
    j = judge("gust_low", _band("low", "free", u, w))
    assert j.ok is ok and j.number == pytest.approx(number)  # the larger of the two ratios


@pytest.mark.parametrize(("u", "w", "ok", "number"), [
    (4.0, 2.01, True, 1.005), (4.0, 2.0, False, 1.0), (1.0, 4.0, False, 0.5),
])
def test_gust_short_period_free_above_fixed_for_both_gusts(u, w, ok, number):
    j = judge("gust_short_period", _band("short_period", "free", u, w))
    assert j.ok is ok and j.number == pytest.approx(number)  # the smaller of the two ratios


def test_gust_short_period_also_needs_the_higher_short_period_frequency():
    tree = _with([(("gust", "short_period", "free", "natural_frequency"), 4.0)])
    assert not judge("gust_short_period", tree).ok
    tree = _with([(("gust", "short_period", "free", "natural_frequency"), 4.01)])
    assert judge("gust_short_period", tree).ok


@pytest.mark.parametrize(("u", "w", "ok", "number"), [
    (3.99, 1.0, True, 0.9975), (4.0, 1.0, False, 1.0), (1.0, 5.0, False, 1.25),
])
def test_gust_alpha_lowers_the_short_period_band_for_both_gusts(u, w, ok, number):
    j = judge("gust_alpha", _band("short_period", "free+alpha", u, w))
    assert j.ok is ok and j.number == pytest.approx(number)


@pytest.mark.parametrize(("u", "w", "ok", "number"), [
    (1.99, 1.0, True, 0.995), (2.0, 1.0, False, 1.0), (1.0, 3.0, False, 1.5),
])
def test_gust_moment_lowers_the_total_variance_for_both_gusts(u, w, ok, number):
    tree = base_tree()
    for row in tree["gust"]["variances"]:
        if row["configuration"] == "free+alpha+nz":
            row["var_nz_psd"] = leaf(u if row["gust"] == "u" else w)
    j = judge("gust_moment", tree)
    assert j.ok is ok and j.number == pytest.approx(number)


@pytest.mark.parametrize(("u", "w", "ok", "number"), [
    (1.01, 4.0, True, 1.01), (1.0, 4.0, False, 1.0), (4.0, 0.5, False, 0.5),
])
def test_gust_high_free_above_fixed_above_the_wing_mode(u, w, ok, number):
    j = judge("gust_high", _band("above_wing_mode", "free", u, w))
    assert j.ok is ok and j.number == pytest.approx(number)


def test_each_band_claim_reads_its_own_band():
    """Moving a band's numbers changes only the claims of that band."""
    tree = _band("above_wing_mode", "free", 0.5, 0.5)
    assert {k for k in CRITERIA if k.startswith("gust") and not judge(k, tree).ok} == {
        "gust_high"}
    tree = _band("low", "free", 3.0, 3.0)
    assert {k for k in CRITERIA if k.startswith("gust") and not judge(k, tree).ok} == {
        "gust_low"}


# --- the free-wing concept's claims ------------------------------------------------------------

def test_settling_needs_every_arc_and_reports_the_slower():
    tree = concept_tree()
    tree["settling"]["partial-g"]["cases"]["free"]["settling_time_s"] = leaf(11.0)
    j = judge("settling", tree)
    assert j.ok and j.number == 11.0
    tree["settling"]["zero-g"]["cases"]["free"]["settling_time_s"] = leaf(None)
    j = judge("settling", tree)
    assert not j.ok and j.number is None


@pytest.mark.parametrize(("n_low", "n_high", "ok", "number"), [
    (0.0078125, 0.5, True, 0.0078125),  # at the band: |n - M/M0| <= tol
    (0.0078125 * 1.01, 0.5, False, 0.0078125 * 1.01),
    (0.0, 0.5 - 0.0078125 * 1.01, False, 0.0078125 * 1.01),  # the other set-point, below
])
def test_torque_lift_every_set_point_within_the_band(n_low, n_high, ok, number):
    tree = concept_tree()
    tree["torque_lift"]["n_free"] = {"0": [leaf(0.0), leaf(n_low)],
                                     "0.5": [leaf(n_high), leaf(0.5)]}
    tree["torque_lift"]["n_balance"] = copy.deepcopy(tree["torque_lift"]["n_free"])
    j = judge("torque_lift", tree)
    assert j.ok is ok and j.number == pytest.approx(number) and j.threshold == 0.0078125


@pytest.mark.parametrize(("free_zero", "free_partial", "ok", "number"), [
    (2.0, 1.0, True, 1.0), (1.0, 2.01, False, 1.005), (2.01, 1.0, False, 1.005),
])
def test_payload_free_wing_band_variance_at_most_the_locked_twins(free_zero, free_partial, ok,
                                                                   number):
    tree = concept_tree()
    for name, v in (("zero-g", free_zero), ("partial-g", free_partial)):
        tree["payload"]["arcs"][name]["configurations"]["free"]["var_wing"] = leaf(v)
    j = judge("payload_interaction", tree)
    assert j.ok is ok and j.number == pytest.approx(number)


# --- trim against the paper (sec. IV.B) --------------------------------------------------------

@pytest.mark.parametrize(("factor", "ok"), [(1 + 0.99 * TRIM_TOLERANCE, True),
                                            (1 - 0.99 * TRIM_TOLERANCE, True),
                                            (1 + 1.01 * TRIM_TOLERANCE, False),
                                            (1 - 1.01 * TRIM_TOLERANCE, False)])
def test_trim_agrees_within_the_tolerance_on_both_sides(factor, ok):
    tree = {"trim": {"free": {p.key: leaf(p.value * (factor if i == 1 else 1.0))
                              for i, p in enumerate(TRIM)}}}
    rows = trim_rows(tree)
    assert [r["verdict"] for r in rows] == ["agrees"] + [
        "agrees" if ok else "disagrees"] + ["agrees"] * (len(TRIM) - 2)
    assert rows[1]["relative_difference"]["value"] == pytest.approx(factor - 1.0)
    assert math.isclose(rows[1]["ours"]["value"], TRIM[1].value * factor)
