"""Availability over the turbulence climatology (issue 28): the stratified integral against
direct Monte Carlo, its response to the quality target, resuming, bad input."""

from __future__ import annotations

import pytest

from freewing.campaigns.availability import (
    AvailabilitySpec,
    availability_mission,
    direct_availability,
    run_availability,
    summarize,
)
from freewing.errors import ConfigError

NODES = (0.03, 0.06, 0.1, 0.15, 0.22, 0.3, 0.45, 0.7, 1.0, 2.0, 3.0)


def _spec(**kw):
    kw = {"mission": availability_mission(altitude=1000.0), "runs": 8, "nodes": NODES,
          "threshold_s": 10.0, **kw}
    return AvailabilitySpec(**kw)


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    spec = _spec()
    res = run_availability(spec, tmp_path_factory.mktemp("av") / "a", engine="serial")
    assert res.complete and res.summary["errors"] == 0
    return res


def test_integral_equals_direct_monte_carlo(campaign):
    spec = campaign.spec
    a = campaign.summary["cases"]["alpha+nz"]["availability"]
    assert a["ci"][0] <= a["estimate"] <= a["ci"][1]
    assert a["grid_gap"] < 0.1
    direct = direct_availability(spec, flights=80, seed=7)
    # the two estimates agree within their intervals
    assert direct["ci"][0] <= a["ci"][1] and a["ci"][0] <= direct["ci"][1], (a, direct)
    assert abs(direct["fraction"] - a["estimate"]) < 0.12


def test_availability_rises_with_the_band_and_falls_with_the_time(campaign):
    from freewing.campaigns.weather_store import load_rows

    spec, folder = campaign.spec, campaign.folder
    calm, rows = load_rows(folder / "calm"), load_rows(folder / "weather")

    def A(tol, T):
        return summarize(spec, calm, rows, tolerance=tol, threshold_s=T)["cases"][
            "alpha+nz"]["availability"]["estimate"]

    assert A(0.05, 10.0) >= A(0.01, 10.0)
    assert A(0.01, 5.0) >= A(0.01, 10.0) >= A(0.01, 15.0)
    assert A(0.05, 2.0) > A(0.01, 15.0)
    assert A(0.01, 1000.0) == 0.0  # no arc is that long


def test_resumed_campaign_equals_uninterrupted(tmp_path):
    spec = _spec(runs=2, nodes=(0.1, 1.0))
    whole = run_availability(spec, tmp_path / "w", engine="serial", batch=1)
    calls = {"n": 0}

    def stop():
        calls["n"] += 1
        return calls["n"] > 2

    part = run_availability(spec, tmp_path / "p", engine="serial", batch=1, stop=stop)
    assert not part.complete and part.summary is None
    resumed = run_availability(spec, tmp_path / "p", engine="serial", batch=1)
    assert resumed.complete and 0 < resumed.computed < part.computed + resumed.computed
    assert resumed.summary == whole.summary


@pytest.mark.parametrize(("kw", "match"), [
    ({"mission": availability_mission(altitude=25000.0)}, "altitude = 25000"),
    ({"tolerance": 0.0}, "tolerance = 0.0 g: the quality band must be > 0"),
    ({"tolerance": -0.01}, "tolerance = -0.01 g: the quality band must be > 0"),
    ({"level": 1.5}, "level = 1.5 must be a probability within"),
    ({"level": 0.0}, "level = 0.0 must be a probability within"),
    ({"threshold_s": 0.0}, "threshold_s = 0.0"),
    ({"nodes": (0.0, 1.0)}, "nodes"),
    ({"cases": ("bogus",)}, "bogus"),
])  # fmt: skip
def test_bad_input_is_named(kw, match):
    with pytest.raises(ConfigError, match=match):
        _spec(**kw)


def test_cli_availability_json_and_bad_altitude(tmp_path, capsys):
    import json

    from freewing.cli import main

    assert main(["mission", "availability", "--altitude", "6000", "--runs", "2",
                 "--stratum-weight", "0.05", "--serial", "--json", "--out",
                 str(tmp_path / "a")]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    a = d["summary"]["cases"]["alpha+nz"]["availability"]
    assert 0.0 <= a["ci"][0] <= a["estimate"] <= a["ci"][1] <= 1.0
    assert d["complete"] and (tmp_path / "a" / "availability.json").exists()
    assert main(["mission", "availability", "--altitude", "30000", "--runs", "2"]) == 2
    assert "altitude = 30000" in capsys.readouterr().err


def test_cli_plan_over_altitudes(tmp_path, capsys):
    import json

    from freewing.cli import main

    assert main(["mission", "plan", "--altitudes", "6000", "--speeds", "100", "--angles-deg",
                 "45", "--runs", "2", "--out", str(tmp_path), "--json"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    row = d["cases"]["alpha+nz"]["rows"][0]
    assert row["status"] == "planned" and row["altitude_m"] == 6000.0
    assert row["airspeed"] > 100.0  # 100 m/s equivalent is faster true airspeed up there
    lo, hi = row["availability_ci"]
    assert 0.0 <= lo <= row["availability"] <= hi <= 1.0
    assert d["band_m"] == pytest.approx([6096.0, 10363.2])
    assert (tmp_path / "plan-altitudes.png").stat().st_size > 10_000
