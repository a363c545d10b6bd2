"""Issue 27: every command takes ``--controller FILE``; a file for another aircraft or unstable in
the loop is refused with a named error before anything flies or is written."""

from __future__ import annotations

import json

import pytest
from block_cases import case, pi_design

import freewing as fw
from freewing.cli import main


@pytest.fixture(scope="module")
def controller_file(tmp_path_factory):
    """The PI block designed at the CLI missions' default start (100 m/s, 1500 m) for the
    reference aircraft."""
    ac, model, tr = case(airspeed=100.0, altitude=1500.0)
    return pi_design(ac, model, tr).to_file(tmp_path_factory.mktemp("ctrl") / "controller.json")


def run_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_mission_and_simulate_fly_the_file(capsys, controller_file):
    d = run_json(capsys, "mission", "--controller", str(controller_file), "--no-figures",
                 "--json")  # fmt: skip
    ctrl = fw.StateSpaceController.from_file(controller_file)
    assert d["end_reason"] == "completed"
    assert d["spec"]["controller"] == {"name": "pi", "hash": ctrl.content_hash()}
    rows = run_json(capsys, "simulate", "zero-g", "--controller", str(controller_file),
                    "--t-final", "3", "--json")["cases"]  # fmt: skip
    assert [r["case"] for r in rows] == ["none", "alpha", "alpha+nz", "controller"]
    assert rows[-1]["end_reason"] == "completed"


@pytest.mark.slow
def test_campaigns_fly_the_file(capsys, controller_file, tmp_path):
    d = run_json(capsys, "montecarlo", "zero-g", "--controller", str(controller_file),
                 "--runs", "2", "--t-final", "3", "--dt", "0.02", "--control", "alpha+nz",
                 "--serial", "--no-progress", "--out", str(tmp_path / "mc"), "--json")
    assert {v["case"] for v in d["variants"]} == {"alpha+nz", "controller"}
    w = run_json(capsys, "mission", "weather", "--controller", str(controller_file), "--runs",
                 "2", "--sigmas", "0.5", "--cases", "alpha+nz", "--serial", "--no-progress",
                 "--out", str(tmp_path / "w"), "--json")  # fmt: skip
    assert set(w["summary"]["cases"]) == {"alpha+nz", "controller"}
    p = run_json(capsys, "mission", "plan", "--controller", str(controller_file), "--speeds",
                 "100", "--angles-deg", "45", "--out", str(tmp_path), "--json")  # fmt: skip
    assert p["rows"][0]["completed"]


def test_refused_files_fly_nothing(capsys, controller_file, tmp_path):
    other = tmp_path / "other.toml"
    fw.Aircraft.reference().replace(**{"limits.hinge_moment": 900.0}).to_toml(other)
    out = tmp_path / "mc"
    code = main(["montecarlo", "zero-g", "--config", str(other), "--controller",
                 str(controller_file), "--runs", "2", "--serial", "--out", str(out)])
    assert code == 2 and "designed for aircraft" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())
    ac, model, tr = case(airspeed=100.0, altitude=1500.0)
    bad = pi_design(ac, model, tr, kp_nz=-3.0, ki_nz=-10.0, name="positive feedback")
    bad_file = bad.to_file(tmp_path / "bad.json")
    out = tmp_path / "w"
    code = main(["mission", "weather", "--controller", str(bad_file), "--runs", "2",
                 "--sigmas", "0.5", "--cases", "alpha+nz", "--serial", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "unstable at the start" in err and "positive feedback" in err
    assert not out.exists()
