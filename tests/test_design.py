"""Design studies (issue 7): parameter names, sweeps with infeasible points, the gust
objective against the spectra module, optimisation and its nonlinear verification, CLI."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest

import freewing as fw
from freewing.analysis.spectra import gust_models
from freewing.cli import main
from freewing.design import (
    METRICS,
    Design,
    Evaluator,
    Study,
    apply,
    optimize,
    parameter,
    parse_bounds,
    parse_grid,
    sweep,
    verify_in_nonlinear,
)
from freewing.errors import ConfigError


@pytest.fixture(scope="module")
def base():
    return Design.reference()


@pytest.fixture(scope="module")
def reference_row(base):
    return Evaluator(Study()).evaluate(base)


# --- parameters ---------------------------------------------------------------------------


def test_shortcuts_and_paths_resolve(base):
    ac = base.aircraft
    assert parameter("hinge_to_ac", ac).value(base) == ac.wing.ac[0]
    assert parameter("wing_cg_x", ac).value(base) == ac.wing_half.cg[0]
    assert parameter("hinge.position[0]", ac).value(base) == ac.hinge.position[0]
    assert parameter("fuselage.inertia[1][1]", ac).value(base) == 250.0
    assert parameter("sweep", ac).unit == "deg"
    assert parameter("nz_ki", ac).value(base) == base.nz.ki
    assert parameter("damping_factor", ac).control


def test_indexed_entries_replace_the_whole_vector(base):
    ac = base.aircraft
    px, pz = parameter("wing.ac[0]", ac), parameter("wing.ac[2]", ac)
    new = apply(base, {px: -0.1, pz: 0.01, parameter("alpha_kp", ac): 2.0})
    assert new.aircraft.wing.ac == (-0.1, ac.wing.ac[1], 0.01)
    assert new.alpha.kp == 2.0 and new.alpha.ki == base.alpha.ki
    assert base.aircraft.wing.ac == ac.wing.ac  # the base is untouched


@pytest.mark.parametrize("spec, words", [
    ("foo=1:2:3", ["'foo'", "not a key"]),
    ("hinge.bogus=1", ["'hinge.bogus'", "[hinge]", "sweep_deg"]),
    ("wing.ac=1:2:3", ["'wing.ac'", "vector", "wing.ac[0]"]),
    ("wing.ac[7]=1", ["'wing.ac[7]'", "out of range"]),
    ("name=1", ["'name'", "not a number"]),
    ("sweep=0:30", ["'sweep'", "LO:HI:N"]),
    ("sweep=30:0:4", ["'sweep'", "LO < HI"]),
    ("sweep=0:30:2.5", ["'sweep'", "integer"]),
    ("sweep=0:x:3", ["'sweep'", "not a number"]),
    ("sweep=0:inf:3", ["'sweep'", "finite"]),
    ("sweep", ["NAME=VALUES"]),
])  # fmt: skip
def test_bad_parameters_give_one_line_errors_naming_them(base, spec, words):
    with pytest.raises(ConfigError) as exc:
        parse_grid(spec, base.aircraft)
    msg = str(exc.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg


def test_bounds_need_lo_below_hi(base):
    assert parse_bounds("sweep=0:30", base.aircraft)[1:] == (0.0, 30.0)
    with pytest.raises(ConfigError, match="'sweep'.*LO < HI"):
        parse_bounds("sweep=5:5", base.aircraft)


# --- sweeps -------------------------------------------------------------------------------


def test_infeasible_points_are_recorded_with_reasons(base):
    """Invalid design, failed trim, unstable loop: recorded, never raised. The reference's
    free+alpha loop is unstable without the x20 hinge damping (paper sec. IV.B)."""
    ac = base.aircraft
    cases = [("damping_factor=0,20", "unstable", "wing mode"),
             ("damping_factor=-1,20", "config", "damping_factor"),
             ("sweep=95,10", "config", "hinge.sweep_deg"),
             ("hinge_to_ac=-0.5,-0.06875", "trim", "hinge moment")]  # fmt: skip
    for spec, status, words in cases:
        res = sweep([parse_grid(spec, ac)], base, sensitivity=False)
        bad, good = res.table.iloc[0], res.table.iloc[1]
        assert bad["status"] == status and not bad["feasible"], bad["reason"]
        assert words in bad["reason"] and "\n" not in bad["reason"]
        assert math.isnan(bad["objective"])
        assert good["feasible"] and good["reason"] == ""


def test_sweep_table_has_the_documented_columns_and_order(base):
    ac = base.aircraft
    axes = [parse_grid("sweep=0,20", ac), parse_grid("alpha_kp=2,4,6", ac)]
    res = sweep(axes, base, sensitivity=False)
    assert list(res.table.columns) == ["hinge.sweep_deg", "alpha.kp", *METRICS]
    # order as given, the last parameter fastest (the run itself loops over the gains inside)
    assert res.table["hinge.sweep_deg"].tolist() == [0, 0, 0, 20, 20, 20]
    assert res.table["alpha.kp"].tolist() == [2, 4, 6] * 2
    assert res.table["feasible"].dtype == bool
    ok = res.table[res.table["feasible"]]
    assert (ok["damping_margin"] >= 0).all() and (ok["sigma_nz"] > 0).all()
    assert res.best()["objective"] == ok["objective"].min()


def test_one_dimensional_sweep_equals_a_direct_spectra_computation(base):
    """The sweep's sigma_nz at Lambda = 15 deg against freewing.analysis.spectra with its own
    trims and interconnections: independently of the sweep's Lyapunov route through the PSD
    integral (achieved 1.0e-4 relative, the quadrature's accuracy), and against spectra's
    Lyapunov route, which is the same computation as the sweep's, at round-off (achieved 0)."""
    ac = base.aircraft
    for conf in ("free", "free+alpha", "free+alpha+nz"):
        res = sweep([parse_grid("sweep=5,15", ac)], base, Study(conf), sensitivity=False)
        row = res.table.iloc[1]
        gm = gust_models(ac.replace(**{"hinge.sweep_deg": 15.0}))
        for r in ("n_x", "n_z"):
            psd = math.sqrt(sum(gm.variance_psd(conf, g, r) for g in "uw"))
            lyap = math.sqrt(sum(gm.variance_lyapunov(conf, g, r) for g in "uw"))
            ours = row[f"sigma_{r.replace('_', '')}"]
            # 2e-3: the Lyapunov route's Pade delay against the exact one of the PSD integral
            # (achieved 1.6e-3 for free+alpha n_x of this aircraft)
            assert ours == pytest.approx(psd, rel=2e-3), (conf, r)
            # the same code path (Lyapunov equations of the same systems): round-off only
            assert ours == pytest.approx(lyap, rel=1e-12), (conf, r)


def test_sensitivities_are_central_differences(base):
    ac = base.aircraft
    res = sweep([parse_grid("hinge_to_ac=-0.12:-0.05:3", ac)], base)
    s = res.sensitivity.iloc[0]
    p = parameter("hinge_to_ac", ac)
    ev = Evaluator(Study())
    h = 0.01 * 0.07
    up = ev.evaluate_values(base, {p: ac.wing.ac[0] + h})[1]["sigma_nz"]
    down = ev.evaluate_values(base, {p: ac.wing.ac[0] - h})[1]["sigma_nz"]
    assert s["dsigma_nz_dp"] == pytest.approx((up - down) / (2 * h), rel=1e-9)
    assert s["normalised_nz"] == pytest.approx(0.07 * s["dsigma_nz_dp"] / s["sigma_nz"])
    assert s["reason"] == ""


def test_lateral_switch_and_the_slightly_unstable_spiral(base):
    """With the lateral terms of freewing.aerodynamics.lateral the reference spiral is stable
    (accepted even if 400 s are required). The same aircraft without them (sidewash factor 1, no
    body side force or Munk yaw moment, no sweep dihedral term: the model before them) has a
    spiral doubling in ~268 s: accepted by the MIL-F-8785C 20 s criterion, rejected if 400 s are
    required; without --lateral it does not count."""
    ok = Evaluator(Study(lateral=True, min_spiral_doubling=400.0)).evaluate(base)
    assert ok["feasible"] and ok["spiral_eigenvalue"] < 0.0
    bare = dataclasses.replace(base, aircraft=base.aircraft.replace(**{
        "lateral.fin_sidewash_factor": 1.0, "lateral.body_cy_beta": 0.0,
        "lateral.body_cn_beta": 0.0, "lateral.wing_cl_beta_sweep": 0.0}))  # fmt: skip
    assert Evaluator(Study(lateral=True)).evaluate(bare)["feasible"]
    strict = Evaluator(Study(lateral=True, min_spiral_doubling=400.0)).evaluate(bare)
    assert strict["status"] == "lateral" and "spiral" in strict["reason"]
    assert Evaluator(Study(min_spiral_doubling=400.0)).evaluate(bare)["feasible"]
    assert strict["spiral_eigenvalue"] == pytest.approx(math.log(2) / 268, rel=0.05)


def test_tables_and_figures_are_written(base, tmp_path):
    ac = base.aircraft
    res = sweep([parse_grid("sweep=0:30:3", ac), parse_grid("hinge_to_ac=-0.12:-0.03:3", ac)],
                base)
    files = res.write(tmp_path, ("csv", "parquet")) + res.figures(tmp_path)
    assert {f.name for f in files} == {"sweep.csv", "sweep.parquet", "sensitivity.csv",
                                       "sweep.png", "sensitivity.png"}
    back = pd.read_parquet(tmp_path / "sweep.parquet")
    pd.testing.assert_frame_equal(back, res.table)
    assert pd.read_csv(tmp_path / "sweep.csv").shape == res.table.shape
    assert (tmp_path / "sweep.png").stat().st_size > 20_000
    assert not list(tmp_path.glob(".*.tmp"))


# --- optimisation -------------------------------------------------------------------------


def _check_optimum(res, reference_row):
    assert res.optimum is not None and res.optimum_row["feasible"]
    assert res.optimum_row["objective"] < reference_row["objective"]
    for p, lo, hi in res.variables:
        assert lo <= res.optimum_row[p.name] <= hi
        assert lo <= p.value(res.optimum) <= hi
    assert res.optimum_row["damping_margin"] >= 0.0
    # the optimum's row is reproduced by a fresh evaluation of the optimum design
    again = Evaluator(res.study).evaluate(res.optimum)
    assert again["objective"] == pytest.approx(res.optimum_row["objective"], rel=1e-9)


def test_slsqp_improves_on_the_reference_within_bounds_and_constraints(base):
    """With min_damping = 0.095 the damping requirement is active: the reference's closed-loop
    short period has 0.102, and the swept designs with less sigma_nz have less; constrained,
    SLSQP ends on the boundary (Lambda ~ 28.6 deg, sigma_nz ~ 19 % below the reference)."""
    ac = base.aircraft
    study = Study(min_damping=0.095)
    ref = Evaluator(study).evaluate(base)
    assert ref["feasible"]
    variables = [parse_bounds("sweep=0:30", ac), parse_bounds("hinge_to_ac=-0.15:-0.03", ac)]
    res = optimize(variables, base, study, method="slsqp", maxiter=30)
    _check_optimum(res, ref)
    assert res.optimum_row["objective"] < 0.99 * ref["objective"]
    assert res.optimum_row["damping_margin"] == pytest.approx(0.0, abs=1e-4)  # active
    assert 0.0 < res.optimum_row["hinge.sweep_deg"] < 30.0
    assert len(res.history) == res.history["evaluation"].max()


def test_differential_evolution_is_seeded_and_improves(base, reference_row):
    ac = base.aircraft
    variables = [parse_bounds("sweep=0:30", ac), parse_bounds("alpha_kp=1:8", ac)]
    runs = [optimize(variables, base, Study(), method="de", maxiter=3, popsize=5, seed=7)
            for _ in range(2)]
    pd.testing.assert_frame_equal(runs[0].history, runs[1].history)
    _check_optimum(runs[0], reference_row)


def test_infeasible_evaluations_are_penalised_and_recorded(base, reference_row):
    """damping_factor down to 0 reaches the unstable region: those evaluations are recorded
    with their reason and never chosen."""
    ac = base.aircraft
    res = optimize([parse_bounds("damping_factor=0:40", ac), parse_bounds("sweep=0:30", ac)],
                   base, Study(), method="de", maxiter=4, popsize=6, seed=1)
    bad = res.history[~res.history["feasible"]]
    assert len(bad) > 0 and (bad["reason"] != "").all()
    assert "unstable" in set(bad["status"])
    _check_optimum(res, reference_row)


def test_optimum_is_written_as_toml(base, tmp_path):
    ac = base.aircraft
    res = optimize([parse_bounds("wing_cg_x=-0.3:-0.1", ac)], base, Study(), maxiter=10)
    files = res.write(tmp_path)
    assert {f.name for f in files} == {"optimization.json", "history.csv", "convergence.png",
                                       "optimum.toml"}
    back = fw.Aircraft.from_toml(tmp_path / "optimum.toml")
    assert back.wing_half.cg == res.optimum.aircraft.wing_half.cg
    rep = json.loads((tmp_path / "optimization.json").read_text())
    assert rep["metrics"]["sigma_nz"]["optimum"] < rep["metrics"]["sigma_nz"]["reference"]


@pytest.mark.slow
def test_optimum_is_better_in_the_nonlinear_model(base):
    """The SLSQP optimum flies through the same 4 Dryden realisations (u, w; 40 s each, the
    first 5 s dropped) with a smaller n_z standard deviation than the reference: the 95 %
    confidence interval of the paired difference lies below zero. The nonlinear standard
    deviations agree with the Lyapunov sigma_nz within the sampling error of 35 s records."""
    ac = base.aircraft
    res = optimize([parse_bounds("sweep=0:30", ac), parse_bounds("hinge_to_ac=-0.15:-0.03", ac),
                    parse_bounds("wing_cg_x=-0.3:-0.1", ac)], base, Study(), maxiter=20)
    assert res.optimum_row["objective"] < res.reference_row["objective"]
    v = verify_in_nonlinear(res.reference, res.optimum, Study(), seeds=(11, 12, 13, 14),
                            t_final=40.0)
    mean, lo, hi = v.difference
    assert v.better and hi < 0.0, v.summary()
    for std, linear in ((v.std_reference, v.linear_reference),
                        (v.std_optimum, v.linear_optimum)):
        assert np.mean(std) == pytest.approx(linear, rel=0.1)
    assert mean == pytest.approx(v.linear_optimum - v.linear_reference, rel=0.25)


# --- command line -------------------------------------------------------------------------


def test_cli_sweep_json(tmp_path, capsys):
    assert main(["sweep", "--param", "sweep=0:20:3", "--param", "wing.ac[0]=-0.1,-0.06",
                 "--out", str(tmp_path), "--json", "--format", "csv"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["points"] == 6 == len(d["rows"])
    assert d["parameters"] == {"hinge.sweep_deg": [0, 10, 20], "wing.ac[0]": [-0.1, -0.06]}
    assert set(d["rows"][0]) == {"hinge.sweep_deg", "wing.ac[0]", *METRICS}
    assert {s["parameter"] for s in d["sensitivity"]} == {"hinge.sweep_deg", "wing.ac[0]"}
    for f in d["files"]:
        assert (tmp_path / f.rsplit("/", 1)[-1]).exists()


def test_cli_optimize_json(tmp_path, capsys):
    assert main(["optimize", "--var", "hinge_to_ac=-0.15:-0.03", "--maxiter", "5",
                 "--out", str(tmp_path), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["variables"][0]["name"] == "wing.ac[0]"
    assert d["metrics"]["objective"]["optimum"] < d["metrics"]["objective"]["reference"]
    assert (tmp_path / "optimum.toml").exists()


def test_cli_bad_parameter_is_a_one_line_error(tmp_path, capsys):
    assert main(["sweep", "--param", "hinge.swep_deg=0:1:2", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "hinge.swep_deg" in err
