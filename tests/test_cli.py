"""The command line: machine-readable output with exactly the documented keys, clear errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from freewing.cli import main

TRIM_KEYS = {"airspeed", "altitude", "alpha", "gamma", "load_factor", "hinge_moment", "elevator",
             "thrust", "wing_deflection", "residual"}  # fmt: skip
MODE_KEYS = {"name", "label", "eigenvalue_real", "eigenvalue_imag", "damping",
             "natural_frequency", "period", "time_to_half", "time_to_double"}  # fmt: skip


def run_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_trim_json(capsys):
    d = run_json(capsys, "trim", "--json")
    assert set(d) == TRIM_KEYS | {"units"}
    assert set(d["units"]) == TRIM_KEYS
    assert d["hinge_moment"] == pytest.approx(67.39, rel=5e-3)


def test_trim_records_gamma_and_load_factor(capsys):
    d = run_json(capsys, "trim", "--gamma-deg", "10", "--load-factor", "1.5", "--json")
    assert d["gamma"] == pytest.approx(0.174533, rel=1e-5) and d["load_factor"] == 1.5
    assert main(["trim", "--gamma-deg", "10", "--load-factor", "1.5"]) == 0
    assert "γ = 10°, n = 1.5" in capsys.readouterr().out


def test_trim_below_stall_speed_says_stall(capsys):
    assert main(["trim", "--airspeed", "20"]) == 2
    err = capsys.readouterr().err
    assert "stall" in err and "limits.wing_alpha_deg" in err and "12 deg" in err


def test_modes_json(capsys):
    d = run_json(capsys, "modes", "--json")
    assert set(d) == {"free", "fixed", "lateral_approximations", "stable", "files", "units"}
    for kind in ("free", "fixed"):
        for m in d[kind]:
            assert set(m) == MODE_KEYS | {"unstable"}
            assert m["time_to_double"] is None or m["time_to_double"] > 0
            assert m["unstable"] == (m["time_to_double"] is not None)
    assert d["stable"] == {"free": False, "fixed": True}  # the free wing's speed divergence
    assert {(r["wing"], r["mode"]) for r in d["lateral_approximations"]} == {
        (w, m) for w in ("free", "fixed") for m in ("roll_subsidence", "dutch_roll", "spiral")}
    names = [m["name"] for m in d["free"]]
    assert len(names) == len(set(names)), names  # distinct names
    names = set(names)
    # the reference's free-wing phugoid splits into two real speed modes
    assert {"short_period", "speed_subsidence", "speed_divergence", "wing"} <= names
    assert "wing" not in {m["name"] for m in d["fixed"]}


def test_step_writes_figure(tmp_path, capsys):
    assert main(["step", "--input", "hinge-moment", "--t-final", "3", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "step_hinge_moment.png").stat().st_size > 10_000


def test_bad_config_is_one_line_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[fuselage]\nmass = -1\n")
    assert main(["trim", "--config", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "fuselage.mass" in err and str(bad) in err


def test_missing_config_file(tmp_path, capsys):
    assert main(["modes", "--config", str(tmp_path / "nope.toml")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_help_lists_commands():
    out = subprocess.run([sys.executable, "-m", "freewing", "--help"], capture_output=True,
                         text=True, check=True).stdout
    listed = [line.split()[0] for line in out.split("Commands:", 1)[1].splitlines()
              if line.strip()]
    workflow = ["init", "equations", "trim", "modes", "step", "simulate", "gust", "psd",
                "variance", "montecarlo", "sweep", "optimize", "reproduce"]
    assert [c for c in listed if c in workflow] == workflow


def test_init_writes_loadable_commented_copy(tmp_path, capsys):
    from freewing.config import Aircraft

    target = tmp_path / "mine.toml"
    assert main(["init", str(target)]) == 0
    assert "#" in target.read_text()
    mine = Aircraft.from_toml(target)
    assert mine.name == "mine"
    assert mine.model_copy(update={"name": "reference"}) == Aircraft.reference()
    assert main(["init", str(target)]) == 2  # no silent overwrite
    assert "exists" in capsys.readouterr().err


def test_variance_json_has_exact_keys(capsys):
    d = run_json(capsys, "variance", "--json")
    rows = d["variances"]
    band = d["band_variances"]  # within the band a 20 s arc sees (issue 28)
    assert set(d["units"]) == ({k for k in rows[0] if k.startswith("var_")}
                               | {k for k in band[0] if k.startswith(("var_", "omega"))}
                               | {"unstable"})  # fmt: skip
    # the reference aircraft's uncontrolled free wing has a slowly divergent mode: named, and
    # its Lyapunov variances are null (unbounded), the PSD integrals still given
    for name, (re, _) in d["unstable"].items():
        assert re > 0
        assert all(r["var_nz_lyapunov"] is None for r in rows if r["configuration"] == name)
        assert all(r["var_nz_psd"] > 0 for r in rows if r["configuration"] == name)
    keys = {"configuration", "gust", "var_nx_psd", "var_nx_lyapunov", "var_nz_psd",
            "var_nz_lyapunov"}  # fmt: skip
    assert [set(r) for r in rows] == [keys] * 8
    assert {r["configuration"] for r in rows} == {"fixed", "free", "free+alpha",
                                                  "free+alpha+nz"}  # fmt: skip
    assert {r["gust"] for r in rows} == {"u", "w"}


def test_psd_writes_figures(tmp_path):
    assert main(["psd", "--out", str(tmp_path)]) == 0
    for name in ("psd.png", "transfer.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_modes_writes_eigenvalue_map(tmp_path, capsys):
    assert main(["modes", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "modes.png").stat().st_size > 10_000
