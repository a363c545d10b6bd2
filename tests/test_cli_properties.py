"""Property test of the command line (issue 12): whatever numbers a user types into a command's
numeric options or an aircraft file's fields, the command exits 0 with finite results, or
exits 2 with a one-line message -- never a traceback (exit 1), never a hang (each call runs in
a subprocess under a generous timeout; no wall-clock assertion beyond it).

Kept cheap for CI: few examples per command, the fast commands, short simulated times (a long
valid run is slow by design, not a hang)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from freewing.config import Aircraft

HANG = 600  # s: far above any call here, a cold Numba cache included; reaching it = a hang
#: Examples per command (raise FREEWING_CLI_EXAMPLES for a longer search than CI's).
EXAMPLES = int(os.environ.get("FREEWING_CLI_EXAMPLES", "3"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip

HOSTILE = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e-300, -1e-300, 1e300, -1e300,
           1e9, -1e9]  # fmt: skip


def numbers(lo: float, hi: float):
    """Hostile values, or a float in lo..hi (the range where a run stays short)."""
    return st.one_of(st.sampled_from(HOSTILE), st.floats(lo, hi),
                     st.floats(allow_nan=True, allow_infinity=True))  # fmt: skip


def short(lo: float = 0.05, hi: float = 1.0):
    """Hostile values or a short valid duration (never a long valid run)."""
    return st.one_of(st.sampled_from([v for v in HOSTILE if not (v > 1.0)]), st.floats(lo, hi),
                     st.floats(max_value=0.0, allow_infinity=True),
                     st.floats(min_value=1e5, allow_infinity=True))  # fmt: skip


def ints(lo: int, hi: int):
    return st.one_of(st.sampled_from([-1, 0, 2**63, 2**64, -(2**63)]), st.integers(lo, hi))


def text(v) -> str:
    return repr(float(v)) if isinstance(v, float) else str(v)


def run(*args, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "freewing", *map(str, args)],
                          capture_output=True, text=True, timeout=HANG, cwd=cwd)  # fmt: skip


def all_finite(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(all_finite(v) for v in obj.values())
    if isinstance(obj, list):
        return all(all_finite(v) for v in obj)
    return True


def check(p: subprocess.CompletedProcess, json_out: bool = False) -> None:
    """Exit 0 (finite JSON, if any) or exit 2 with one "error:" line (warnings allowed)."""
    lines = [x for x in p.stderr.splitlines() if x.strip() and not x.startswith("warning: ")]
    if p.returncode == 0:
        if json_out:
            assert all_finite(json.loads(p.stdout)), p.stdout[:500]
        return
    assert p.returncode == 2, p.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith("error: "), p.stderr[-2000:]


@SETTINGS
@given(airspeed=numbers(60.0, 200.0), altitude=numbers(-1000.0, 15000.0),
       alpha=numbers(-10.0, 10.0), gamma=numbers(-30.0, 30.0), n=numbers(0.0, 3.0))
def test_trim(airspeed, altitude, alpha, gamma, n):
    check(run("trim", "--json", "--airspeed", text(airspeed), "--altitude", text(altitude),
              "--alpha-deg", text(alpha), "--gamma-deg", text(gamma), "--load-factor",
              text(n)), json_out=True)  # fmt: skip


@SETTINGS
@given(airspeed=numbers(60.0, 200.0), altitude=numbers(-1000.0, 15000.0))
def test_modes(airspeed, altitude):
    check(run("modes", "--json", "--airspeed", text(airspeed), "--altitude", text(altitude)),
          json_out=True)  # fmt: skip


@SETTINGS
@given(amplitude=numbers(-0.01, 0.01), t_final=short(), hinge=st.booleans())
def test_step(tmp_path, amplitude, t_final, hinge):
    check(run("step", "--input", "hinge-moment" if hinge else "elevator", "--amplitude",
              text(amplitude), "--t-final", text(t_final), "--out", tmp_path))  # fmt: skip


@SETTINGS
@given(g=numbers(0.0, 1.0), t_final=short())
def test_simulate(tmp_path, g, t_final):
    check(run("simulate", "partial-g", "--json", "--target", text(g), "--t-final", text(t_final)),
          json_out=True)  # fmt: skip


@SETTINGS
@given(seed=ints(0, 2**63 - 1), t_final=short(), sigma=numbers(0.0, 20.0),
       length=numbers(10.0, 1000.0))
def test_gust(tmp_path, seed, t_final, sigma, length):
    check(run("gust", "--json", "--seed", seed, "--t-final", text(t_final), "--sigma",
              text(sigma), "--length-scale", text(length), "--out", tmp_path), json_out=True)


@SETTINGS
@given(k=numbers(0.5, 50.0))
def test_variance(k):
    check(run("variance", "--json", "--damping-factor", text(k)), json_out=True)


@SETTINGS
@given(runs=ints(1, 2), seed=ints(0, 2**63 - 1), workers=ints(1, 2), t_final=short(0.1, 0.5),
       sigma=numbers(0.0, 5.0), dt=numbers(0.002, 0.01), tolerance=numbers(0.001, 0.1))
def test_montecarlo(tmp_path, runs, seed, workers, t_final, sigma, dt, tolerance):
    check(run("montecarlo", "zero-g", "--serial", "--no-progress", "--json", "--control",
              "none", "--runs", runs, "--seed", seed, "--workers", workers, "--t-final",
              text(t_final), "--sigma", text(sigma), "--dt", text(dt), "--gust-dt", text(dt),
              "--tolerance", text(tolerance), "--out", tmp_path / "mc"),
          json_out=True)  # fmt: skip


@SETTINGS
@given(lo=numbers(-5.0, 5.0), n=ints(1, 2), airspeed=numbers(100.0, 180.0),
       min_damping=numbers(0.0, 0.2))
def test_sweep(tmp_path, lo, n, airspeed, min_damping):
    hi = lo + 1.0 if isinstance(lo, float) and math.isfinite(lo) and n > 1 else lo
    check(run("sweep", "--json", "--no-progress", "--no-sensitivity", "--param",
              f"hinge.sweep_deg={text(lo)}:{text(hi)}:{n}", "--airspeed", text(airspeed),
              "--min-damping", text(min_damping), "--out", tmp_path), json_out=True)


def _numeric_fields(data, prefix=""):
    """Dotted paths of the numeric leaves (and vector entries) of an aircraft dict."""
    for k, v in data.items():
        path = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from _numeric_fields(v, path + ".")
        elif isinstance(v, int | float) and not isinstance(v, bool):
            yield (path,)
        elif isinstance(v, list) and v and all(isinstance(x, int | float) for x in v):
            yield from ((path, i) for i in range(len(v)))


FIELDS = sorted(_numeric_fields(Aircraft.reference().to_dict()), key=str)


@settings(max_examples=2 * EXAMPLES, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(field=st.sampled_from(FIELDS), value=st.one_of(st.sampled_from(HOSTILE),
                                                      st.floats(-10.0, 10.0)))
def test_aircraft_file_fields(tmp_path, field, value):
    """Any number in any numeric field of the aircraft file: trim exits 0 with finite numbers
    or 2 with one line (the plausibility warnings may come first)."""
    import tomli_w

    data = Aircraft.reference().to_dict()
    *sections, leaf = field[0].split(".")
    node = data
    for s in sections:
        node = node[s]
    if len(field) == 2:
        node[leaf][field[1]] = value
    else:
        node[leaf] = value
    path = tmp_path / "a.toml"
    path.write_text(tomli_w.dumps(data))  # nan and inf are TOML floats
    check(run("trim", "--json", "--config", path), json_out=True)


@pytest.mark.parametrize("special", ["/dev/zero", "/dev/urandom", "fifo", "folder"])
def test_config_that_is_not_a_regular_file(tmp_path, special):
    """Issue 12, failure 9: a FIFO or /dev/urandom as --config hung, /dev/zero was read without
    limit."""
    path = {"fifo": tmp_path / "f", "folder": tmp_path}.get(special, special)
    if special == "fifo":
        os.mkfifo(path)
    p = run("trim", "--config", path)
    check(p)
    assert p.returncode == 2 and ("regular file" in p.stderr)
