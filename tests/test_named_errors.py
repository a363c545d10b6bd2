"""Issue 24: the Python API raises only FreewingError subclasses, and the command line names
every error (exit 2, one line, no raw exception of the standard library, NumPy, pyarrow or
distributed); init, --out, --latex and the stores refuse a symlink or a FIFO made in a
temporary folder without touching it or its target.

Bounded work, not wall-clock: each refused call must allocate less than :data:`MEMORY` bytes
(tracemalloc, which sees NumPy's buffers), so an absurd size is refused before anything is
sized by it; valid values are drawn only where a call stays short."""

from __future__ import annotations

import math
import os
import re
import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import freewing as fw
from freewing.cli import main
from freewing.errors import FreewingError

MEMORY = 50_000_000  # bytes a refused call may allocate at most
SETTINGS = settings(max_examples=25, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])  # fmt: skip
ABSURD = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e-300, -1e-300, 1e308, -1e308,
          10**12, 2**63, "10", "x", 1j, None, True, [], (1.0, 2.0)]  # fmt: skip
#: Names of raw exceptions that must never reach a CLI error line.
RAW = re.compile(r"\b(\w*Error|Traceback|Exception|numpy|pyarrow|distributed|ArrowInvalid)\b")
ALLOWED = {"error", "Error", "StoreError", "ConfigError", "TrimError", "FreewingError"}


def _refused_if(v, bound: float, cap: float):
    """``v``, or ``cap`` for a number between ``bound`` and ``1/bound``-ish (a valid value that
    would be a large valid computation: replaced by one that must be refused)."""
    if isinstance(v, float) and math.isfinite(v) and min(bound, cap) < abs(v) < max(bound, cap):
        return 1e308 if cap > bound else 1e-300
    return v


def absurd():
    return st.one_of(st.sampled_from(ABSURD), st.floats(allow_nan=True, allow_infinity=True))


@pytest.fixture(scope="module")
def flight():
    model = fw.FreeWing(fw.Aircraft.reference())
    return model, fw.trim(model, airspeed=150.0)


def only_named(call) -> None:
    """``call()`` succeeds or raises a FreewingError, allocating less than MEMORY bytes."""
    tracemalloc.start()
    try:
        call()
    except FreewingError as exc:
        assert str(exc) and "\n" not in str(exc), repr(exc)
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    assert peak < MEMORY, peak


API = {
    "Dryden(sigma)": lambda v, f: fw.Dryden(sigma=v),
    "Dryden(length_scale)": lambda v, f: fw.Dryden(length_scale=v),
    "Dryden(airspeed)": lambda v, f: fw.Dryden(airspeed=v),
    "Dryden.sample(duration)": lambda v, f: fw.Dryden().sample(_refused_if(v, 1.0, 1e300),
                                                               0.01, 0),
    "Dryden.sample(dt)": lambda v, f: fw.Dryden().sample(1.0, _refused_if(v, 1e-3, 0.0) if v
                                                         else v, 0),
    "Dryden.sample(10**12, dt)": lambda v, f: fw.Dryden().sample(10**12, _refused_if(
        v, 1e300, 1e-300) if v else v, 0),
    "Inputs(hinge_moment)": lambda v, f: fw.Inputs(hinge_moment=v),
    "Inputs(elevator)": lambda v, f: f[0].derivatives(f[1].state, fw.Inputs(elevator=v)),
    "derivatives(p)": lambda v, f: f[0].derivatives(np.r_[f[1].state[:10], v, f[1].state[11:]]
                                                   if isinstance(v, float) else v, f[1].inputs),
    "simulate(t_final)": lambda v, f: fw.simulate(f[0], f[1].state, v if not (
        isinstance(v, float) and 0.05 < v < 1e6) else 1e308),
    "simulate(dt)": lambda v, f: fw.simulate(f[0], f[1].state, 0.05, dt=v if not (
        isinstance(v, float) and 1e-4 < v) else 0.01),
    "linearize(trim)": lambda v, f: fw.linearize(f[0], v),
    "trim(load_factor)": lambda v, f: fw.trim(f[0], airspeed=150.0, load_factor=v),
    "trim(airspeed)": lambda v, f: fw.trim(f[0], airspeed=v),
    "MissionSpec(payload)": lambda v, f: fw.MissionSpec(payload=(v, 0.0, 0.0)).check(),
    "MissionSpec(sigma)": lambda v, f: fw.MissionSpec(sigma=v),
    "CampaignSpec(sigma)": lambda v, f: fw.CampaignSpec("zero-g", sigma=v),
    "CampaignSpec(dt)": lambda v, f: fw.CampaignSpec("zero-g", dt=v),
    "CampaignSpec(length_scale)": lambda v, f: fw.CampaignSpec("zero-g", length_scale=v),
    "CampaignSpec(damping_factor)": lambda v, f: fw.CampaignSpec("zero-g", damping_factor=v),
    "CampaignSpec(dispersion)": lambda v, f: fw.CampaignSpec("zero-g", dispersions=(("u", v),)),
    "WeatherSpec(sigmas)": lambda v, f: fw.WeatherSpec(sigmas=(v,)),
    "WeatherSpec(runs)": lambda v, f: fw.WeatherSpec(runs=v),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(API))
def test_the_api_raises_only_freewing_errors(name, flight):
    @SETTINGS
    @given(value=absurd())
    def check(value):
        only_named(lambda: API[name](value, flight))

    check()


# --- the command line -----------------------------------------------------------------------

#: (command, option): every numeric option of the table, in a command that has it.
OPTIONS = [
    (["mission"], "--sigma"), (["mission", "weather"], "--sigma"),
    (["mission", "plan"], "--airspeed"), (["mission", "plan"], "--gamma-entry-deg"),
    (["mission", "weather"], "--workers"), (["mission", "weather"], "--runs"),
    (["mission", "weather"], "--tolerance"), (["mission", "weather"], "--threshold-s"),
    (["mission"], "--n-pull"), (["mission"], "--jerk"), (["mission"], "--airspeed"),
    (["gust"], "--length-scale"), (["gust"], "--sigma"), (["gust"], "--t-final"),
    (["montecarlo", "zero-g"], "--dt"), (["montecarlo", "zero-g"], "--gust-dt"),
    (["montecarlo", "zero-g"], "--damping-factor"), (["montecarlo", "zero-g"], "--tolerance"),
    (["montecarlo", "zero-g"], "--workers"), (["montecarlo", "zero-g"], "--scheduler"),
    (["montecarlo", "zero-g"], "--disperse"), (["montecarlo", "zero-g"], "--batch"),
    (["montecarlo", "zero-g"], "--length-scale"), (["trim"], "--load-factor"),
    (["trim"], "--airspeed"), (["trim"], "--altitude"), (["psd"], "--damping-factor"),
]  # fmt: skip
TEXTS = ["1e308", "-1e308", "1e-300", "nan", "inf", "-inf", "0", "-1", "1e12", "21", "abc", "",
         "1,", ",", "http://localhost:8786", "bogus", "tcp://h:99999", "u=1e308", "u=x", "x=1"]


class _Reached(FreewingError):
    """Raised in place of the work: the command line was accepted."""


def error_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    lines = [x for x in err.splitlines() if x.strip() and not x.startswith("warning: ")]
    assert lines, "no error line"
    raw = set(RAW.findall(err)) - ALLOWED
    assert not raw, err  # no raw exception name anywhere
    return lines[-1]


@pytest.mark.parametrize("command, option", OPTIONS, ids=[" ".join([*c, o]) for c, o in OPTIONS])
def test_every_cli_number_is_refused_by_name_or_accepted(command, option, capsys,
                                                         monkeypatch, tmp_path):  # fmt: skip
    """Exit 2 naming the option, or (a valid value) the command reaches its work, which is
    replaced by a sentinel (the aircraft is the first thing every command loads)."""

    def reached(*a, **k):
        raise _Reached("reached the work")

    monkeypatch.setattr(fw.Aircraft, "reference", classmethod(reached))
    monkeypatch.chdir(tmp_path)

    @SETTINGS
    @given(text=st.one_of(st.sampled_from(TEXTS), st.floats().map(repr)))
    def check(text):
        code = main([*command, option, text])
        line = error_line(capsys)
        assert code == 2, (text, line)
        assert "reached the work" in line or option in line or "Invalid value" in line, line

    check()


def test_damaged_store_errors_on_the_command_line_are_named(tmp_path, capsys):
    """The CLI over a campaign folder with each file damaged: exit 0 with the same numbers, or
    exit 2 with one line naming the file; never a raw exception."""
    folder = tmp_path / "mc"
    argv = ["montecarlo", "zero-g", "--runs", "2", "--t-final", "1", "--control", "none",
            "--serial", "--no-progress", "--json", "--out", str(folder), "--batch", "1",
            "--flush-seconds", "0"]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    victim = tmp_path / "victim"
    victim.write_text("mine\n")
    for name in sorted(p.name for p in folder.iterdir() if p.is_file()):
        for damage in ("zero", "folder", "symlink", "fifo"):
            path = folder / name
            keep = path.read_bytes()
            path.unlink()
            if damage == "zero":
                path.write_bytes(b"")
            elif damage == "folder":
                path.mkdir()
            elif damage == "symlink":
                path.symlink_to(victim)
            else:
                os.mkfifo(path)
            code = main(argv)
            err = capsys.readouterr().err
            assert code in (0, 2), (name, damage, err)
            assert not (set(RAW.findall(err)) - ALLOWED), err
            if code == 2:
                assert str(folder) in err and ";" in err, err
            assert victim.read_text() == "mine\n"
            if path.is_dir() and not path.is_symlink():
                path.rmdir()
            else:
                path.unlink(missing_ok=True)
            path.write_bytes(keep)


# --- symlinks and FIFOs --------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["symlink", "fifo"])
def test_init_out_and_latex_refuse_a_symlink_or_fifo(kind, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    victim = tmp_path / "victim.txt"
    victim.write_text("mine\n")
    node = tmp_path / "node"
    if kind == "symlink":
        node.symlink_to(victim)
    else:
        os.mkfifo(node)
    for argv in (["init", str(node), "--force"], ["equations", "--latex", str(node)],
                 ["mission", "plan", "--out", str(node)], ["gust", "--out", str(node)],
                 ["montecarlo", "zero-g", "--out", str(node)]):  # fmt: skip
        assert main(argv) == 2, argv
        line = error_line(capsys)
        assert str(node) in line, line
        assert node.is_symlink() if kind == "symlink" else node.is_fifo()
        assert victim.read_text() == "mine\n"
