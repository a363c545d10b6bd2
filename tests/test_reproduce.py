"""``freewing reproduce`` end to end on the reference aircraft: the files, results.json against
the library, the cache (hit, --fresh), errors before any work, and interrupted runs."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import freewing as fw
from freewing.cli import main

#: Figures written as PNG and SVG; Fig. 9's (gust_encounter) comes from
#: freewing.scenarios.turbulence.plot_gust_encounter, as PNG only.
FIGURES = ("modes", "step_elevator", "step_hinge_moment", "zero-g", "partial-g", "psd",
           "transfer", "settling", "torque_lift", "payload", "lateral_psd")  # fmt: skip
DATA = ("step_elevator.csv", "step_hinge_moment.csv", "psd.csv", "lateral_psd.csv",
        *(f"{s}-{c}.parquet" for s in ("zero-g", "partial-g") for c in ("none", "alpha",
                                                                       "alpha+nz")),
        *(f"gust-encounter-{c}.parquet" for c in ("free", "fixed", "free+alpha")),
        "settling.csv", "payload_psd.csv")  # fmt: skip
#: 13 stages (three-axis, the mission, the availability, the aerodynamic reading, then the
#: controller designs last), the
#: 3 of the free-wing concept
#: (freewing.study.concept_stages) and one cached outcome per reading
#: (freewing.study.readings.READINGS)
N_STAGES = 13 + 3 + 4
#: 14 claims of freewing.claims.paper.CLAIMS and the concept's 3 (CONCEPT_CLAIMS)
N_CLAIMS = 14 + 3
#: PNG-only figures of the "whole parabola", "availability" and "aerodynamics" sections
#: (freewing.study.mission_stage, availability_stage, aero_stage).
MISSION_FIGURES = ("mission", "mission_plan", "mission_weather", "availability", "aerodynamics",
                   "control")

#: The verdict of every scored claim of "Against the paper" (freewing.claims) on the
#: reference aircraft, pinned: a verdict that flips fails here and must be updated in the same
#: commit that explains why. Measured with `freewing reproduce` on the reference aircraft.
EXPECTED_VERDICTS = {
    "short_period": "agrees", "elevator_phugoid": "agrees", "wing_mode": "agrees",
    "hinge_phugoid": "agrees", "alpha_transient": "agrees",
    # issue 10: with the paper's aircraft (no body C_m0) alpha control alone settles to
    # +-0.01 g, so the n_z controller adds no settling quality (nz_quality flips to disagrees)
    "alpha_settling": "agrees", "nz_quality": "disagrees",
    "gust_wing_adjusts": "agrees", "gust_alleviation": "agrees", "gust_low": "agrees",
    # issue 10: judged on 0.8-1.25 x the free wing's short period (Lambda = 0): free > fixed
    "gust_short_period": "agrees", "gust_alpha": "agrees",
    # the n_z loop raises sigma^2_nz 1.08-1.30 x over alpha control alone (every reading)
    "gust_moment": "disagrees", "gust_high": "agrees",
    # issue 17: the uncontrolled free wing never settles within +-0.01 g (the elevator held at
    # its 1-g value loads the tail); constant torque -> constant n_z within 0.0011 g; the wing
    # band's variance free x20 / locked = 1.03 (> 1, a near tie)
    "settling": "disagrees", "torque_lift": "agrees", "payload_interaction": "disagrees",
    # the trim against the paper's (sec. IV.B)
    "trim:hinge_moment": "agrees", "trim:elevator": "agrees", "trim:thrust": "agrees",
    "trim:wing_deflection": "agrees",
}  # fmt: skip


def cli(*args, timeout=2400):  # hang guard: a cold run, about 1 min idle on 2 cores
    """Run ``python -m freewing *args`` in a fresh process: (return code, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "freewing", *args], capture_output=True,
                       text=True, timeout=timeout)  # fmt: skip
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="module")
def cold(tmp_path_factory):
    """A first (cold) run into an empty folder: (folder, stdout)."""
    out = tmp_path_factory.mktemp("reproduce") / "results"
    rc, stdout, stderr = cli("reproduce", "--out", str(out))
    assert rc == 0, stderr
    return out, stdout


def test_writes_report_results_figures_and_data(cold):
    out, stdout = cold
    assert f"report: {out / 'report.html'}" in stdout
    assert f"0 of {N_STAGES} stages from the cache" in stdout
    assert (out / "figures" / "gust_encounter.png").stat().st_size > 10_000
    for name in MISSION_FIGURES:
        assert (out / "figures" / f"{name}.png").stat().st_size > 10_000
    for name in FIGURES:
        assert (out / "figures" / f"{name}.png").stat().st_size > 10_000
        assert (out / "figures" / f"{name}.svg").read_text().lstrip().startswith("<?xml")
    for name in DATA:
        assert (out / "data" / name).stat().st_size > 10_000
    assert not list(out.rglob("*.tmp"))
    html = (out / "report.html").read_text()
    # one compact figure per reading that changes a verdict
    r = json.loads((out / "results.json").read_text())
    changing = [x["key"] for x in r["robustness"]["readings"] if x["changed"]]
    for key in changing:
        assert (out / "figures" / f"reading_{key}.png").stat().st_size > 10_000
    n_figures = len(FIGURES) + 1 + len(changing) + len(MISSION_FIGURES)
    assert html.count('<img src="data:image/png;base64,') == n_figures
    assert html.count("<figcaption>") == n_figures
    assert r["robustness"]["headline"]["text"] in html.replace("&#x27;", "'")
    assert html.count("<caption>") == html.count("<table>")
    assert "<script" not in html and "http://" not in html and "https://" not in html
    assert 'id="paper">Against the paper' in html


def test_results_json_equals_the_library(cold):
    from freewing.analysis.spectra import gust_models, variance_table
    from freewing.analysis.study import free_and_fixed, free_and_fixed_modes
    from freewing.simulation import SimulationResult

    r = json.loads((cold[0] / "results.json").read_text())
    ac = fw.Aircraft.reference()
    (_, t_free), _ = free_and_fixed(ac)
    for key, unit in (("hinge_moment", "N m"), ("elevator", "rad"), ("thrust", "N"),
                      ("wing_deflection", "rad")):  # fmt: skip
        assert r["trim"]["free"][key] == {"value": pytest.approx(getattr(t_free, key),
                                                                  rel=1e-12), "unit": unit}
    sp = next(m for m in free_and_fixed_modes(ac)["free"] if m.name == "short_period")
    ours = next(m for m in r["modes"]["free"] if m["name"] == "short_period")
    assert ours["damping"]["value"] == pytest.approx(sp.damping, rel=1e-9)
    table = variance_table(gust_models(ac))
    assert [x["var_nz_psd"]["value"] for x in r["gust"]["variances"]] == pytest.approx(
        [x["var_nz_psd"] for x in table], rel=1e-9)
    run = SimulationResult.read(cold[0] / "data" / "zero-g-alpha+nz.parquet")
    m = r["trajectories"]["zero-g"]["cases"]["alpha+nz"]
    assert m["settling_time_s"]["value"] == run.metrics["settling_time_s"]
    assert r["meta"]["aircraft"]["content_hash"] == ac.content_hash()
    comp = r["comparison"]
    assert len(comp["claims"]) == N_CLAIMS and len(comp["trim"]) == 4
    rob = r["robustness"]
    assert [x["key"] for x in rob["readings"]] == ["sweep", "m0", "alpha", "hinge_damping"]
    assert set(rob["baseline"]["claims"]) == {c["key"] for c in comp["claims"]}
    for x in rob["readings"]:
        assert set(x["claims"]) == set(rob["baseline"]["claims"])
        assert x["changed"] == [k for k in x["claims"]
                                if x["claims"][k]["verdict"] != rob["baseline"]["claims"][k]
                                ["verdict"]]  # fmt: skip
    verdicts = {c["key"]: c["verdict"] for c in comp["claims"]}
    verdicts.update({f"trim:{t['quantity']}": t["verdict"] for t in comp["trim"]})
    assert len(verdicts) == len(comp["claims"]) + len(comp["trim"])  # keys are unique
    assert verdicts == EXPECTED_VERDICTS


def test_second_run_hits_the_cache_and_fresh_recomputes(cold):
    out = cold[0]
    before = (out / "report.html").read_bytes()
    rc, stdout, stderr = cli("reproduce", "--out", str(out))
    assert rc == 0, stderr
    assert f"{N_STAGES} of {N_STAGES} stages from the cache" in stdout
    assert (out / "report.html").read_bytes() == before
    rc, stdout, stderr = cli("reproduce", "--out", str(out), "--fresh")
    assert rc == 0, stderr
    assert f"0 of {N_STAGES} stages from the cache" in stdout
    assert (out / "report.html").read_bytes() == before
    assert len(list((out / ".cache").glob("*.npz"))) == N_STAGES


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith("error: "), err
    return err


def test_bad_or_missing_config_fails_before_any_work(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[fuselage]\nmass = -1\n")
    out = tmp_path / "out"
    assert main(["reproduce", "--config", str(bad), "--out", str(out)]) == 2
    assert "fuselage.mass" in one_line_error(capsys)
    assert main(["reproduce", "--config", str(tmp_path / "nope.toml"), "--out", str(out)]) == 2
    assert "file not found" in one_line_error(capsys)
    assert not out.exists()


def test_unwritable_out_fails_before_any_work(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    assert main(["reproduce", "--out", str(blocker / "results")]) == 2
    assert str(blocker) in one_line_error(capsys)
    assert main(["reproduce", "--out", str(blocker)]) == 2
    assert "not a folder" in one_line_error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]
    assert blocker.read_text() == "x"


def interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def interrupted_exit_code(argv) -> int:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code


def test_interrupt_in_a_stage_leaves_no_report(tmp_path, monkeypatch, capsys):
    from freewing.study import stages

    monkeypatch.setattr(stages, "_modes", interrupt)
    out = tmp_path / "out"
    assert interrupted_exit_code(["reproduce", "--out", str(out)]) == 130
    assert "interrupted" in capsys.readouterr().err
    assert not (out / "report.html").exists() and not (out / "results.json").exists()
    assert not list(out.rglob("*.tmp"))


def test_interrupt_while_writing_keeps_the_old_report(cold, tmp_path, monkeypatch):
    from freewing.rendering import html

    out = tmp_path / "out"
    shutil.copytree(cold[0], out)
    old = (out / "report.html").read_bytes()
    monkeypatch.setattr(html, "render", interrupt)
    assert interrupted_exit_code(["reproduce", "--out", str(out)]) == 130
    assert (out / "report.html").read_bytes() == old
    assert not list(out.rglob("*.tmp"))


def test_sigterm_leaves_no_half_written_files(tmp_path):
    """SIGTERM while the stages run (the second process computing one of its own): exit 130
    and nothing half-written. The two waits bound no speed: the first only picks the moment
    (the run has begun once its cache folder exists; if it is slower, the signal comes
    earlier), the second is a hang guard on the shutdown (stop at the next bytecode, remove
    the temporary files, terminate the second process: about 1 s idle; it once waited for the
    second process's stage to finish, over 60 s at load 11 on 2 cores)."""
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-m", "freewing", "reproduce", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / ".cache").is_dir() and time.monotonic() < deadline:
        time.sleep(0.05)  # the first stage has been stored: the run is under way
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert "interrupted" in err
    assert not (out / "report.html").exists()
    assert not list(Path(out).rglob("*.tmp"))


def test_sigkill_leaves_no_second_process(tmp_path):
    """kill -9 of a run while its second process computes: that process dies with it instead
    of computing on as an orphan. Hang guards only: 300 s for the second process to be spawned
    (a few seconds idle), 120 s for the kernel's SIGKILL of it to land (milliseconds)."""
    import psutil

    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("one core: the run has no second process")
    p = subprocess.Popen([sys.executable, "-m", "freewing", "reproduce", "--out",
                          str(tmp_path / "out")], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)  # fmt: skip
    run = psutil.Process(p.pid)
    deadline, workers = time.monotonic() + 300, []
    while not workers and time.monotonic() < deadline and p.poll() is None:
        workers = [c for c in run.children(recursive=True)
                   if "spawn_main" in " ".join(c.cmdline())]  # fmt: skip
        time.sleep(0.1)
    assert workers, "no second process was started"
    time.sleep(1.0)  # past its initializer
    p.kill()
    p.wait(timeout=60)
    gone, alive = psutil.wait_procs(workers, timeout=120)
    for w in alive:  # do not leave them to the next test
        w.kill()
    assert not alive


def test_stage_cache_keys_misses_and_replacement(tmp_path):
    from freewing.study.cache import StageCache

    cache = StageCache(tmp_path, {"aircraft": "a", "version": "v", "source": "s"})
    calls = []

    def compute(x):
        calls.append(x)
        return {"x": x}

    assert cache.get("trim", {"V": 150.0}, lambda: compute(1)) == ({"x": 1}, False)
    assert cache.get("trim", {"V": 150.0}, lambda: compute(2)) == ({"x": 1}, True)
    assert cache.get("trim", {"V": 140.0}, lambda: compute(3)) == ({"x": 3}, False)
    assert len(list(tmp_path.glob("trim-*.npz"))) == 1  # the older entry was replaced
    other = StageCache(tmp_path, {"aircraft": "b", "version": "v", "source": "s"})
    assert other.get("trim", {"V": 140.0}, lambda: compute(4)) == ({"x": 4}, False)
    next(tmp_path.glob("trim-*.npz")).write_bytes(b"truncated")
    assert other.get("trim", {"V": 140.0}, lambda: compute(5)) == ({"x": 5}, False)
    fresh = StageCache(tmp_path, other.base, fresh=True)
    assert fresh.get("trim", {"V": 140.0}, lambda: compute(6)) == ({"x": 6}, False)
    assert calls == [1, 3, 4, 5, 6]
