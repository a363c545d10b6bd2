"""The command line: machine-readable output with exactly the documented keys, clear errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from freewing.cli import main

TRIM_KEYS = {"airspeed", "altitude", "alpha", "hinge_moment", "elevator", "thrust",
             "wing_deflection", "residual"}  # fmt: skip
MODE_KEYS = {"name", "eigenvalue_real", "eigenvalue_imag", "damping", "natural_frequency",
             "period"}  # fmt: skip


def run_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_trim_json(capsys):
    d = run_json(capsys, "trim", "--json")
    assert set(d) == TRIM_KEYS
    assert d["hinge_moment"] == pytest.approx(67.39, rel=5e-3)


def test_modes_json(capsys):
    d = run_json(capsys, "modes", "--json")
    assert set(d) == {"free", "fixed"}
    for kind in d.values():
        for m in kind:
            assert set(m) == MODE_KEYS
    names = {m["name"] for m in d["free"]}
    # the reference's free-wing phugoid splits into two real speed modes
    assert {"short_period", "speed_subsidence", "wing"} <= names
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
    for cmd in ("equations", "trim", "modes", "step"):
        assert cmd in out


def test_init_writes_loadable_commented_copy(tmp_path, capsys):
    from freewing.config import Aircraft

    target = tmp_path / "mine.toml"
    assert main(["init", str(target)]) == 0
    assert "#" in target.read_text()
    assert Aircraft.from_toml(target) == Aircraft.reference()
    assert main(["init", str(target)]) == 2  # no silent overwrite
    assert "exists" in capsys.readouterr().err


def test_variance_json_has_exact_keys(capsys):
    rows = run_json(capsys, "variance", "--json")
    keys = {"configuration", "gust", "var_nx_psd", "var_nx_lyapunov", "var_nz_psd",
            "var_nz_lyapunov"}  # fmt: skip
    assert [set(r) for r in rows] == [keys] * 8
    assert {r["configuration"] for r in rows} == {"fixed", "free", "free+alpha",
                                                  "free+alpha+moment"}  # fmt: skip
    assert {r["gust"] for r in rows} == {"u", "w"}


def test_psd_writes_figures(tmp_path):
    assert main(["psd", "--out", str(tmp_path)]) == 0
    for name in ("psd.png", "transfer.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_modes_writes_eigenvalue_map(tmp_path, capsys):
    assert main(["modes", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "modes.png").stat().st_size > 10_000
