"""Validation at the edge and no orphans (issue 12): each failure the issue lists has a test
here (or in test_reliability.py / test_cli_properties.py / test_reproduce_kill.py)."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import freewing as fw
from freewing.cli import main
from freewing.errors import ConfigError
from freewing.simulation import simulate
from freewing.validation import (
    MAX_CONFIG_BYTES,
    PlausibilityWarning,
    check_envelope,
    check_plausible,
    plausibility,
)


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    lines = [x for x in err.splitlines() if not x.startswith("warning: ")]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


# --- the Python API --------------------------------------------------------------------------


@pytest.mark.parametrize("gust", [(1.0, 2.0), (), (1.0, 2.0, 3.0, 4.0), (0.0, math.nan, 0.0),
                                  "abc", ((1.0, 2.0, 3.0),)])  # fmt: skip
def test_inputs_gust_must_be_three_finite_numbers(gust):
    """Failure 5: fw.Inputs(gust=(1.0, 2.0)) or gust=() made the kernel read past the array."""
    with pytest.raises(ConfigError, match="Inputs.gust"):
        fw.Inputs(gust=gust)
    with pytest.raises(ConfigError, match="Inputs.gust_tail"):
        fw.Inputs(gust_tail=gust)


@pytest.mark.parametrize("field", ["elevator", "thrust", "hinge_moment"])
def test_inputs_scalars_must_be_finite(field):
    for bad in (math.nan, math.inf, "x", None, True):
        with pytest.raises(ConfigError, match=f"Inputs.{field}"):
            fw.Inputs(**{field: bad})
    assert fw.Inputs(gust=np.array([1, 2, 3])).gust == (1.0, 2.0, 3.0)


def test_zero_airspeed_is_a_clear_error():
    """Failure 11: zero airspeed in derivatives / simulate raised ZeroDivisionError."""
    model = fw.FreeWing(fw.Aircraft.reference())
    with pytest.raises(ConfigError, match="airspeed > 0"):
        model.derivatives(np.zeros(14))
    x = np.zeros(14)
    x[7] = 150.0
    with pytest.raises(ConfigError, match="airspeed > 0"):  # the wind cancels the motion
        model.derivatives(x, fw.Inputs(gust=(150.0, 0.0, 0.0)))
    with pytest.raises(ConfigError, match="airspeed"):
        simulate(model, np.zeros(14), 1.0)
    with pytest.raises(ConfigError, match="finite"):
        model.derivatives(np.full(14, math.nan))
    mech = fw.FreeWing(fw.Aircraft.reference(), aerodynamics=False)
    assert np.all(np.isfinite(mech.derivatives(np.zeros(14))))  # no aerodynamics: allowed


def test_simulate_budget_and_envelope():
    model = fw.FreeWing(fw.Aircraft.reference())
    x = np.zeros(14)
    x[7] = 150.0
    with pytest.raises(ConfigError, match="budget"):
        simulate(model, x, 1e6, dt=1e-4)
    x[7] = 400.0
    with pytest.raises(ConfigError, match="Mach"):
        simulate(model, x, 1.0)


def test_trim_envelope_and_named_constraint():
    """Failures 6 and 12: Mach 1.02 trimmed on the low-speed model; a trim that does not
    converge named no constraint; alpha nan was accepted."""
    from freewing.analysis.trim import TrimError, trim

    model = fw.FreeWing(fw.Aircraft.reference())
    with pytest.raises(TrimError, match=r"Mach 1\.0\d*, outside"):
        trim(model, airspeed=300.0, altitude=19999.0)
    with pytest.raises(TrimError, match="airspeed"):
        trim(model, airspeed=1e-9)
    with pytest.raises(TrimError, match="alpha must be finite"):
        trim(model, alpha=math.nan)
    with pytest.raises(TrimError, match="stall") as exc:  # the constraint, with its numbers
        trim(model, load_factor=100.0)
    assert "limits.wing_alpha_deg" in str(exc.value) and "\n" not in str(exc.value)


def test_envelope_bounds():
    from freewing.environment import atmosphere
    from freewing.validation import MAX_ALTITUDE, MIN_ALTITUDE

    assert (MIN_ALTITUDE, MAX_ALTITUDE) == (atmosphere.ISA_CORE_MIN_ALTITUDE,
                                            atmosphere.ISA_CORE_MAX_ALTITUDE)  # fmt: skip
    assert check_envelope(150.0, 0.0) == (150.0, 0.0)
    for v, h in ((150.0, 25000.0), (0.0, 0.0), (math.nan, 0.0), (150.0, math.inf)):
        with pytest.raises(ConfigError):
            check_envelope(v, h)


def test_envelope_kernel_speed_of_sound_within_the_band():
    """check_envelope's compiled speed of sound is ambiance's to far inside MACH_KERNEL_BAND
    (measured 2.2e-16 relative) at every altitude of the envelope, tropopause included."""
    from ambiance import Atmosphere

    from freewing.environment.atmosphere import isa_core
    from freewing.validation import MACH_KERNEL_BAND, MAX_ALTITUDE, MIN_ALTITUDE

    h_tp = Atmosphere.geop2geom_height(11000.0)[0]
    h = np.concatenate([np.linspace(MIN_ALTITUDE, MAX_ALTITUDE, 22001),
                        h_tp + np.array([-1e-9, 0.0, 1e-9])])  # fmt: skip
    a = np.array([isa_core(float(x))[3] for x in h])
    rel = np.abs(a / Atmosphere(h).speed_of_sound - 1.0)
    assert rel.max() < 1e-3 * MACH_KERNEL_BAND, rel.max()


def _envelope_by_ambiance(v, h, what="flight condition"):
    """The Mach verdict and message of check_envelope with the Mach number of mach()
    (ambiance), the check before the compiled kernel served it."""
    from freewing.validation import MAX_MACH, mach

    m = mach(v, h)
    if m > MAX_MACH:
        return (f"{what}: airspeed {v:g} m/s at {h:g} m is Mach {m:.3f}, outside the "
                f"aerodynamic model's envelope (Mach <= {MAX_MACH}: a linear subsonic model)")
    return None


def _ulps(x: float, k: int) -> float:
    """x moved by k units in the last place."""
    for _ in range(abs(k)):
        x = float(np.nextafter(x, math.copysign(math.inf, k)))
    return x


def test_envelope_verdicts_at_the_mach_limit_match_ambiance():
    """At and around Mach 0.6 (down to one ulp) the verdict and the message are those of the
    Mach number through ambiance; far inside, the kernel alone decides (and agrees). At
    -1734 m and -1603 m the two speeds of sound differ by one ulp and the kernel alone would
    reject a speed within 3 ulp of the limit that ambiance accepts, at -799 m and -190 m accept
    one that ambiance rejects."""
    from freewing.validation import MAX_MACH, mach

    for h in (-2000.0, -1734.0, -1603.0, -799.0, -190.0, 0.0, 3000.0, 11019.0, 11019.1,
              19999.0, 20000.0):  # fmt: skip
        a = 0.6 / mach(0.6, h)  # ambiance's speed of sound, m/s
        limit = MAX_MACH * a
        speeds = [_ulps(limit, k) for k in range(-3, 4)] + [
            limit * (1 - 1e-12), limit * (1 + 1e-12), limit * (1 + 1e-3), 400.0, 150.0, 1.0]
        verdicts = set()
        for v in speeds:
            want = _envelope_by_ambiance(v, h)
            verdicts.add(want is None)
            if want is None:
                assert check_envelope(v, h) == (float(v), h)
            else:
                with pytest.raises(ConfigError) as exc:
                    check_envelope(v, h)
                assert str(exc.value) == want
        assert verdicts == {True, False}  # both sides of the limit at every altitude


# --- the aircraft file ------------------------------------------------------------------------


@pytest.fixture
def ref_toml(tmp_path) -> Path:
    path = tmp_path / "ref.toml"
    assert main(["init", str(path)]) == 0
    return path


def test_bom_is_accepted(ref_toml, tmp_path):
    """Failure 12: a UTF-8 BOM gave "Invalid statement (line 1, col 1)"."""
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + ref_toml.read_bytes())
    assert fw.Aircraft.from_toml(bom) == fw.Aircraft.from_toml(ref_toml)


def test_long_unknown_value_is_truncated(ref_toml, tmp_path):
    """Failure 12: a 5 MB unknown-key value was echoed whole (now: refused above the size limit,
    and any long value is cut in the message)."""
    big = tmp_path / "big.toml"
    big.write_text(ref_toml.read_text() + f'\nfoo = "{"x" * (MAX_CONFIG_BYTES // 2)}"\n')
    with pytest.raises(ConfigError, match="unknown key") as exc:
        fw.Aircraft.from_toml(big)
    assert len(str(exc.value)) < 300
    huge = tmp_path / "huge.toml"
    huge.write_text(ref_toml.read_text() + f'\nfoo = "{"x" * 5_000_000}"\n')
    with pytest.raises(ConfigError, match="bytes") as exc:
        fw.Aircraft.from_toml(huge)
    assert len(str(exc.value)) < 300


def test_plausibility_warnings_and_strict(ref_toml, tmp_path, capsys):
    """Failure 7: a hinge 50 m ahead of the cg, a chord of 1e-300 m or an inertia of 1e30 kg m^2
    trimmed without a word."""
    ref = fw.Aircraft.reference()
    assert plausibility(ref) == []
    cases = {"hinge.position": ([50.0, 0.0, 0.0], "hinge.position"),
             "wing.mac": (1e-300, "wing.mac"),
             "fuselage.inertia": ((np.eye(3) * 1e30).tolist(), "fuselage.inertia")}
    for key, (value, word) in cases.items():
        ac = ref.replace(**{key: value})
        msgs = plausibility(ac)
        assert msgs and word in msgs[0], (key, msgs)
        with pytest.warns(PlausibilityWarning, match=word):
            check_plausible(ac)
        with pytest.raises(ConfigError, match="--strict"):
            check_plausible(ac, strict=True)
    far = tmp_path / "far.toml"
    ref.replace(**{"hinge.position": [50.0, 0.0, 0.0]}).to_toml(far)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["trim", "--config", str(far), "--json"]) == 0
    assert "warning: " in capsys.readouterr().err
    assert main(["--strict", "trim", "--config", str(far)]) == 2
    assert "hinge.position" in one_line_error(capsys)


# --- command-line options -------------------------------------------------------------------------

BAD = [
    (["step", "--t-final", "-1"], "--t-final"),  # failure 6: integrated backwards
    (["step", "--t-final", "0"], "--t-final"),  # failure 11: TypeError
    (["step", "--t-final", "nan"], "--t-final"),
    (["step", "--input", "hinge-moment", "--amplitude", "1e6"], "--amplitude"),  # failure 8
    (["gust", "--sigma", "100", "--json"], "--sigma"),  # failure 6: ended at t = 0
    (["gust", "--seed", "-1"], "--seed"),  # failure 12: exit 1
    (["gust", "--seed", str(2**64)], "--seed"),
    (["gust", "--length-scale", "0"], "--length-scale"),
    (["simulate", "partial-g", "--target", "1"], "--target"),  # failure 6: 0 s window
    (["simulate", "partial-g", "--target", "nan"], "--target"),
    (["simulate", "zero-g", "--t-final", "inf"], "--t-final"),
    (["psd", "--damping-factor", "0"], "--damping-factor"),  # failure 6: unstable PSDs
    (["variance", "--damping-factor", "-1"], "--damping-factor"),
    (["trim", "--altitude", "19999", "--airspeed", "300"], "Mach"),  # failure 6
    (["trim", "--alpha-deg", "nan"], "alpha"),  # failure 12
    (["trim", "--airspeed", "1e-9"], "airspeed"),  # failure 12
    (["modes", "--airspeed", "inf"], "airspeed"),
    (["montecarlo", "zero-g", "--workers", "-3"], "--workers"),  # failure 12: fake exit 130
    (["montecarlo", "zero-g", "--workers", "0"], "--workers"),  # failure 12: all cores
    (["montecarlo", "zero-g", "--seed", str(2**64)], "--seed"),  # failure 11: OverflowError
    (["montecarlo", "zero-g", "--runs", "1000000000"], "--max-runs"),  # failure 9: MemoryError
    (["montecarlo", "zero-g", "--sigma", "nan"], "sigma"),
    (["montecarlo", "partial-g", "--target", "1"], "--target"),
    (["sweep", "--param", "hinge.sweep_deg=1:2:1000000000"], "--max-points"),  # failure 9
    (["sweep", "--param", "hinge.sweep_deg=1:2:1000", "--param", "hinge.dihedral_deg=0:1:1000"],
     "--max-points"),
    (["optimize", "--var", "hinge.sweep_deg=0:5", "--seed", "-2"], "--seed"),
    (["montecarlo", "zero-g", "--dt", "1e-300"], "budget"),
    (["montecarlo", "zero-g", "--gust-dt", "1e-9"], "budget"),
    (["sweep", "--param", "hinge.sweep_deg=1:2:2", "--alpha-deg", "nan"], "--alpha-deg"),
    (["sweep", "--param", "hinge.sweep_deg=1:2:2", "--airspeed", "1e9"], "<= 1000 m/s"),
    (["sweep", "--param", "hinge.sweep_deg=1:2:2", "--airspeed", "900"], "Mach"),
]  # fmt: skip


@pytest.mark.parametrize("argv, word", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_option_is_one_line_exit_2(argv, word, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if argv[0] == "montecarlo":
        argv = [*argv, "--serial", "--out", str(tmp_path / "mc")]
    assert main(argv) == 2
    assert word in one_line_error(capsys)
    assert not (tmp_path / "mc").exists()  # nothing left behind that refuses a later run
    assert not list(tmp_path.glob("*.png"))


def test_init_onto_a_folder(tmp_path, capsys):
    """Failure 11: init dir.toml --force onto a directory raised IsADirectoryError."""
    (tmp_path / "dir.toml").mkdir()
    assert main(["init", str(tmp_path / "dir.toml"), "--force"]) == 2
    assert "is a folder" in one_line_error(capsys)


# --- no orphans ---------------------------------------------------------------------------------


def descendants(pid: int) -> set[int]:
    """Pids of every live descendant of ``pid`` (from /proc)."""
    parent = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            parent[int(d.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    out, todo = set(), [pid]
    while todo:
        p = todo.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        out.update(kids)
        todo += kids
    return out


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


SCRIPT = """
import sys, time
from freewing.campaigns.engines import make_engine

def main():
    eng = make_engine(sys.argv[1], workers=2)
    with eng:
        it = eng.imap(time.sleep, [(600,)] * 4, lambda: False)
        print("ready", flush=True)
        next(it)

if __name__ == "__main__":
    main()
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="parent-death signal: Linux")
@pytest.mark.parametrize("engine", ["processes", pytest.param("dask", marks=pytest.mark.slow)])
def test_workers_die_with_a_killed_coordinator(tmp_path, engine):
    """Failure 10: kill -9 of montecarlo --processes orphaned its workers and the resource
    tracker; the same for a Dask LocalCluster. Every descendant of the killed coordinator
    exits (within a generous timeout; no wall-clock assertion beyond it)."""
    if engine == "dask":
        pytest.importorskip("distributed")
    script = tmp_path / "coordinator.py"
    script.write_text(textwrap.dedent(SCRIPT))
    proc = subprocess.Popen([sys.executable, str(script), engine], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)  # fmt: skip
    assert proc.stdout.readline().strip() == "ready"
    deadline = time.monotonic() + 600  # hang guard: the workers' start (seconds idle)
    kids = set()
    while time.monotonic() < deadline:  # both workers up (spawned lazily by some engines)
        kids = descendants(proc.pid)
        if len(kids) >= 2:
            break
        time.sleep(0.2)
    time.sleep(2.0)
    kids = descendants(proc.pid)
    assert len(kids) >= 2, kids
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and any(alive(k) for k in kids):
        time.sleep(0.2)
    left = [k for k in kids if alive(k)]
    for k in left:  # do not leave them to the next test
        os.kill(k, signal.SIGKILL)
    assert not left, left


@pytest.mark.slow
def test_dask_dashboard_is_off():
    """Failure 12: the docs said the Dask dashboard is off, yet 127.0.0.1:8787 answered."""
    pytest.importorskip("distributed")
    import urllib.error
    import urllib.request

    from freewing.campaigns.engines import DaskEngine

    with DaskEngine(workers=1) as eng:
        port = eng.cluster.scheduler_info["services"].get("dashboard")
        assert port != 8787  # not the fixed dashboard port (a random one on loopback)
        if port is not None:
            with pytest.raises(urllib.error.HTTPError):  # no route answers, no dashboard
                urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=10)


def test_interrupt_prints_the_promised_line(monkeypatch, capsys):
    """Failure 12: step and trim exited 130 on SIGINT without the "interrupted" line (and a
    Ctrl-C during a library's import came out as an ImportError, exit 1)."""
    import freewing as trim_mod  # the CLI calls fw.trim

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(trim_mod, "trim", interrupted)
    assert main(["trim"]) == 130
    assert capsys.readouterr().err.strip() == "interrupted: nothing half-written was left behind"

    def import_interrupted(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc

    monkeypatch.setattr(trim_mod, "trim", import_interrupted)
    assert main(["trim"]) == 130
    assert capsys.readouterr().err.startswith("interrupted")
