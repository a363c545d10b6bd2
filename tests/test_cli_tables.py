"""Issue 11: the commands' tables fit an 80-column terminal by design (nothing cut off with
"…"), carry units, and their --json carries what the tables show."""

from __future__ import annotations

import json

import pytest

from freewing.cli import main

PATH_LINES = ("wrote ", "report: ", "runs in ")


@pytest.mark.parametrize("args", [
    ["trim", "--gamma-deg", "10", "--load-factor", "1.5"],
    ["modes"],
    ["variance"],
    ["simulate", "zero-g", "--t-final", "2"],
    ["gust", "--t-final", "2"],
    ["montecarlo", "zero-g", "--runs", "2", "--t-final", "1", "--serial", "--no-progress"],
])  # fmt: skip
def test_tables_fit_80_columns(args, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    monkeypatch.chdir(tmp_path)
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "…" not in out
    long = [line for line in out.splitlines()
            if len(line) > 80 and not line.startswith(PATH_LINES)]  # fmt: skip
    assert long == []


def test_modes_table_names_in_words_and_time_to_double(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["modes"]) == 0
    out = capsys.readouterr().out
    assert "short period" in out and "roll subsidence" in out and "_" not in out.split("P:")[0]
    assert "×2 " in out  # the unstable spiral doubles, it does not halve
    assert "altitude" not in out.split("Not shown")[0]  # the neutral mode is named, not listed


def test_simulate_json_has_what_the_table_shows(capsys):
    from freewing.cli.simulate_cmd import JSON_KEYS

    assert main(["simulate", "zero-g", "--t-final", "2", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["cases"]
    for key in ("quasi_steady_time_s", "rms_deviation_late_g", "window_end_s",
                "min_airspeed_m_s"):
        assert key in JSON_KEYS and all(key in r for r in rows)


def test_montecarlo_says_when_an_interval_needs_more_runs(tmp_path, capsys, monkeypatch):
    from freewing.cli.campaign_cmd import min_runs

    assert min_runs(None) == 2 and min_runs(0.5) == 6 and 60 < min_runs(0.95) < 80
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["montecarlo", "zero-g", "--runs", "3", "--t-final", "1", "--serial",
                 "--no-progress", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "inf" not in out and "(≥ 6 runs)" in out


def test_sweep_without_a_feasible_point_says_why(tmp_path, capsys):
    assert main(["sweep", "--param", "hinge_to_ac=0.5:0.8:2", "--no-sensitivity",
                 "--no-progress", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "no feasible point: trim at 2 of 2 points (first: trim: hinge moment" in out


def test_sweep_help_states_the_sign_of_hinge_to_ac(capsys):
    main(["sweep", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "hinge_to_ac < 0 puts the wing's aerodynamic centre behind the hinge" in text
