"""Monte Carlo campaigns: batched runs equal one-by-one simulate calls, the Monte Carlo n_z
variance in level flight matches the Lyapunov variance, an interrupted campaign resumes
without losing or repeating a run, arguments are never mixed, errors stay with their run."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from freewing.analysis.spectra import gust_models
from freewing.analysis.study import free_and_fixed
from freewing.campaigns import (
    CampaignSetup,
    CampaignSpec,
    Item,
    computed_keys,
    load_rows,
    make_engine,
    run_campaign,
)
from freewing.campaigns.flights import REDUCED_G_METRICS, SERIES
from freewing.campaigns.stats import mean_interval, proportion_interval, quantile_interval
from freewing.campaigns.storage import CampaignStore, seal
from freewing.cli import main
from freewing.config import Aircraft
from freewing.control import with_wing_damping
from freewing.environment import Dryden
from freewing.errors import FreewingError
from freewing.scenarios import run_scenario
from freewing.simulation import DEFAULT_DT, simulate

KEY = ["run", "case", "wing"]


def metric_columns(rows):
    return [c for c in rows.columns if c not in ("wall_s", "worker")]


def assert_same_rows(a, b):
    cols = metric_columns(a)
    assert list(a[KEY].itertuples(index=False)) == list(b[KEY].itertuples(index=False))
    for c in cols:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), c
        else:
            assert list(x) == list(y), c


def test_seeds_are_spawned_and_stable():
    """Run i's seed is SeedSequence(S).spawn(N)[i]'s first 64-bit word, whatever N."""
    s5, s9 = CampaignSpec(runs=5, seed=7).seeds(), CampaignSpec(runs=9, seed=7).seeds()
    child = np.random.SeedSequence(7).spawn(5)[3]
    assert s5[3] == int(child.generate_state(1, np.uint64)[0])
    assert s9[:5] == s5 and len(set(s9)) == 9
    assert CampaignSpec(runs=5, seed=8).seeds() != s5


def test_batched_runs_equal_simulate_one_by_one(tmp_path):
    """A zero-g campaign on a 2-process pool gives, bit for bit, the metrics of run_scenario
    (free wing) and of simulate on the same set-up (locked wing), and the decimated series are
    the simulate samples."""
    # at 1/800 s the exact servo integration is off (the step is below the servo's 5 ms), so
    # the campaign's RK4 is simulate's classical one
    spec = CampaignSpec("zero-g", runs=2, seed=4, compare_fixed=True, t_final=4.0,
                        series_dt=0.05, dt=DEFAULT_DT)  # fmt: skip
    res = run_campaign(spec, tmp_path / "c", engine="processes", workers=2, batch=2)
    assert res.complete and res.computed == 2 * 5 and res.rows["error"].isna().all()
    rows = load_rows(tmp_path / "c", columns=None).set_index(KEY)
    setup = CampaignSetup(spec)
    import pyarrow.parquet as pq

    series = pq.read_table(sorted((tmp_path / "c").glob("runs-*.parquet"))[0]).to_pandas()
    for it in spec.items():
        row = rows.loc[it.key]
        if it.wing == "free":
            ref = run_scenario("zero-g", control=it.case, t_final=4.0, seed=it.seed,
                               gust=Dryden(300.0, 1.0, 150.0, sigma_v=0.0), method="rk4",
                               dt=DEFAULT_DT).metrics  # fmt: skip
        else:
            f = setup.flights[it.case, it.wing]
            r = simulate(f.model, f.x0, 4.0, controllers=f.controllers,
                         inputs=f.inputs, gust=Dryden(300.0, 1.0, 150.0, sigma_v=0.0),
                         seed=it.seed, method="rk4", dt=DEFAULT_DT)  # fmt: skip
            ref = setup.metrics(it, r)
        for m in REDUCED_G_METRICS:
            assert (row[m] if not math.isnan(row[m]) else None) == ref[m], (it, m)
    # the series of the first stored chunk's rows are the simulate samples, decimated
    r0 = series.iloc[0]
    it = Item(int(r0["run"]), int(r0["seed"]), r0["case"], r0["wing"])
    full = setup.fly(it)
    for s in SERIES:
        ref = (full.time if s == "time" else full[s])[::40]
        assert np.array_equal(r0[f"series_{s}"], ref), s


def test_fixed_wing_enters_trimmed_to_the_g_level():
    """The locked wing enters a reduced-g parabola trimmed for n_z = g_level at theta0."""
    for scenario, g in (("zero-g", 0.0), ("partial-g", 0.38)):
        setup = CampaignSetup(CampaignSpec(scenario, runs=1, cases=("alpha",),
                                           compare_fixed=True))  # fmt: skip
        f = setup.flights["alpha", "fixed"]
        assert f.model.locked and f.model.thrust_cancels_drag
        assert f.reference["n_z"] == pytest.approx(g, abs=1e-6)
        assert f.controllers[0].alpha_ref == pytest.approx(f.reference["alpha"], abs=1e-9)


def test_level_runs_are_the_spectra_configuration(tmp_path):
    """Level flight: the row's n_z mean square equals simulate on free_and_fixed + x20 hinge
    damping with thrust held at trim (the spectra configuration), to 1e-12."""
    spec = CampaignSpec("level", runs=2, seed=2, cases=("none",), t_final=12.0, transient=4.0,
                        dt=1 / 400)  # fmt: skip
    rows = run_campaign(spec, tmp_path / "l", engine="serial").rows
    (free, tr), _ = free_and_fixed(Aircraft.reference())
    model = with_wing_damping(free, 20.0, tr.state, tr.inputs)
    for it, (_, row) in zip(spec.items(), rows.iterrows(), strict=True):
        r = simulate(model, tr.state, 12.0, dt=1 / 400, inputs=tr.inputs,
                     gust=Dryden(300.0, 1.0, 150.0, sigma_v=0.0), seed=it.seed, gust_dt=1 / 800,
                     method="rk4")
        keep = r.time >= 4.0
        nz0 = model.evaluate(tr.state, tr.inputs)[1]["n_z"]
        assert row["nz_var_g2"] == pytest.approx(np.mean((r["n_z"][keep] - nz0) ** 2),
                                                 rel=1e-12, abs=0)  # fmt: skip


@pytest.mark.slow
def test_monte_carlo_nz_variance_matches_lyapunov(tmp_path):
    """Level flight in Dryden turbulence (u, w; sigma 1 m/s, L 300 m), free wing uncontrolled
    and locked wing: for the locked wing the mean of the per-run n_z mean squares (10 s
    transient dropped) has a 95 % t-interval that contains the Lyapunov variance of
    spectra.gust_models, and is narrow enough (< 8 %) to catch a wrong gust scaling."""
    spec = CampaignSpec("level", runs=40, seed=2026, cases=("none",), compare_fixed=True,
                        t_final=60.0, transient=10.0, dt=1 / 400)  # fmt: skip
    res = run_campaign(spec, tmp_path / "lv", engine="serial")
    models = gust_models(Aircraft.reference(), turbulence=Dryden(300.0, 1.0, 150.0))
    for v in res.summary["variants"]:
        if v["wing"] == "free":
            # the reference's uncontrolled free wing (thrust held) has a slow divergent speed
            # mode: no bounded variance to compare with, and the summary says so
            assert "unstable" in v["lyapunov"]["error"]
            continue
        lyap = sum(models.variance_lyapunov("fixed", g, "n_z") for g in ("u", "w"))
        mc = v["metrics"]["nz_var_g2"]
        assert mc["n"] == 40
        lo, hi = mc["ci"]
        assert lo <= lyap <= hi, ("fixed", mc["mean"], lo, hi, lyap)
        assert (hi - lo) / lyap < 0.08
        assert v["lyapunov"]["nz_var_g2"] == pytest.approx(lyap, rel=1e-12)
        assert v["lyapunov"]["nz_within_ci"]
    # the free wing alleviates the gusts: paired difference clearly negative
    comp = next(c for c in res.summary["comparisons"] if c["metric"] == "nz_var_g2")
    assert comp["ci"][1] < 0


def _cli(out, *extra):
    return [sys.executable, "-m", "freewing", "montecarlo", "level", "--runs", "24", "--seed",
            "5", "--control", "none", "--t-final", "12", "--transient", "2", "--dt", "0.0025",
            "--batch", "2", "--flush-seconds", "0", "--no-progress", "--out", str(out), *extra]


@pytest.mark.parametrize("sig, engine, group", [
    (signal.SIGINT, "--serial", False),
    pytest.param(signal.SIGTERM, "--processes", False, marks=pytest.mark.slow),
    pytest.param(signal.SIGINT, "--local-cluster", True, marks=pytest.mark.slow),
])  # fmt: skip
def test_interrupted_campaign_resumes_without_loss_or_repeat(tmp_path, sig, engine, group):
    """A signal halfway (to the process, or like Ctrl-C to its whole process group, workers
    included) stops the subprocess (exit 130) with only finished runs stored; the same command
    again completes it; the result equals an uninterrupted campaign's, and the log shows every
    run stored exactly once."""
    if engine == "--local-cluster":
        import distributed  # noqa: F401  (declared in the [test] extra: missing fails, not skips)
    out = tmp_path / "mc"
    extra = (engine,) if engine == "--serial" else (engine, "--workers", "2")
    proc = subprocess.Popen(_cli(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=group)  # fmt: skip
    # hang guards, no speed: the first stored batch (a few seconds idle), the drain after the
    # signal (the runs in flight, seconds), the rest of the campaign (under a minute idle)
    deadline = time.monotonic() + 900
    while not list(out.glob("runs-*.parquet")) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    if group:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    _, err = proc.communicate(timeout=900)
    assert proc.returncode == 130, err.decode()
    stored = len(load_rows(out))
    assert 0 < stored < 24, stored
    assert b"run the same command again" in err
    done = subprocess.run(_cli(out, "--serial", "--json"), capture_output=True, timeout=1800)
    assert done.returncode == 0, done.stderr.decode()
    summary = json.loads(done.stdout)
    assert summary["computed"] == 24 - stored and summary["rows"] == 24
    keys = computed_keys(out)
    assert len(keys) == 24 and len(set(keys)) == 24
    events = [json.loads(x)["event"] for x in (out / "log.jsonl").read_text().splitlines()]
    assert events.count("interrupted") == 1 and events.count("finished") == 1
    spec = CampaignSpec("level", runs=24, seed=5, cases=("none",), t_final=12.0, transient=2.0,
                        dt=0.0025)  # fmt: skip
    ref = run_campaign(spec, tmp_path / "ref", engine="serial", figures=False)
    assert_same_rows(load_rows(out), ref.rows)


@pytest.mark.slow
def test_process_pool_survives_a_killed_worker(tmp_path):
    """SIGKILL of a pool worker after the first results breaks the pool: the engine starts a new
    one and submits the lost tasks again; every run is stored once, equal to a serial run."""
    import multiprocessing

    spec = CampaignSpec("level", runs=12, seed=8, cases=("none",), t_final=20.0, transient=1.0,
                        dt=1 / 400)  # fmt: skip
    killed = []

    def kill_one(done, total):
        children = multiprocessing.active_children()
        if not killed and children:
            os.kill(children[0].pid, signal.SIGKILL)
            killed.append(done)

    res = run_campaign(spec, tmp_path / "p", engine="processes", workers=2, batch=1,
                       on_progress=kill_one, figures=False)  # fmt: skip
    assert killed and killed[0] < 12 and res.complete
    keys = computed_keys(tmp_path / "p")
    assert len(keys) == len(set(keys)) == 12
    assert_same_rows(res.rows, run_campaign(spec, tmp_path / "s", engine="serial").rows)


def test_folder_refuses_other_arguments_and_extends_runs(tmp_path):
    spec = CampaignSpec("zero-g", runs=2, seed=1, cases=("none",), t_final=1.0, dt=1 / 200)
    first = run_campaign(spec, tmp_path, engine="serial", figures=False)
    assert first.computed == 2
    with pytest.raises(FreewingError, match=r"sigma: 1\.0 there, 2\.0 now"):
        run_campaign(spec.replace(sigma=2.0), tmp_path, engine="serial")
    with pytest.raises(FreewingError, match="would drop"):
        run_campaign(spec.replace(runs=1), tmp_path, engine="serial")
    more = run_campaign(spec.replace(runs=3), tmp_path, engine="serial", figures=False)
    assert more.computed == 1 and len(more.rows) == 3
    assert_same_rows(more.rows.iloc[:2], first.rows)
    with CampaignStore(tmp_path, spec.replace(runs=3)):  # a campaign writing here
        with pytest.raises(FreewingError, match="another campaign"):
            run_campaign(spec.replace(runs=3), tmp_path, engine="serial")
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    manifest["code_version"]["source"] = "0" * 16
    manifest["arguments_hash"] = "x"
    (tmp_path / "manifest.json").write_text(json.dumps(seal(manifest)))
    with pytest.raises(FreewingError, match="code version"):
        run_campaign(spec.replace(runs=3), tmp_path, engine="serial")


def test_failed_run_is_recorded_with_its_seed(tmp_path):
    """Dispersed entry altitudes outside the atmosphere model make simulate raise for some runs:
    those rows carry the error and seed, the others are flown."""
    spec = CampaignSpec("level", runs=8, seed=3, cases=("none",), t_final=1.0, transient=0.0,
                        dt=1 / 200, dispersions=(("z", 3000.0),))  # fmt: skip
    res = run_campaign(spec, tmp_path, engine="serial", figures=False)
    bad = res.rows[res.rows["error"].notna()]
    good = res.rows[res.rows["error"].isna()]
    assert len(bad) and len(good) and res.complete
    assert bad["error"].str.contains("altitude").all()
    assert set(bad["seed"]) <= set(spec.seeds())
    assert ((-bad["d_z"] < -2000) | (-bad["d_z"] > 20000)).all()
    assert res.summary["error_count"] == len(bad)
    assert res.summary["variants"][0]["metrics"]["nz_var_g2"]["n"] == len(good)


def test_cli_montecarlo_json_and_errors(tmp_path, capsys):
    out = tmp_path / "cli"
    args = ["montecarlo", "partial-g", "--target", "0.5", "--runs", "2", "--seed", "9", "--control",
            "alpha+nz", "--compare-fixed", "--t-final", "2", "--dt", "0.005", "--serial",
            "--no-progress", "--out", str(out)]  # fmt: skip
    assert main([*args, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["g_level"] == 0.5 and d["rows"] == 4
    assert [v["label"] for v in d["variants"]] == ["alpha+nz / free wing", "alpha / fixed wing"]
    assert {c["kind"] for c in d["comparisons"]} == {"wing"}
    assert all(os.path.exists(p) for p in d["files"])  # the --json rule: written files
    assert main(args) == 0  # complete: the text report again, nothing computed
    assert "computed now: 0" in capsys.readouterr().out
    assert main([*args[:-1], str(tmp_path / "x"), "--control", "fast"]) == 2
    assert "unknown" in capsys.readouterr().err
    assert main([*args, "--scheduler", "tcp://127.0.0.1:1"]) == 2


def test_dask_missing_gives_a_clear_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    assert make_engine("auto").name == "processes"
    with pytest.raises(FreewingError, match=r"freewing\[dask\]"):
        with make_engine("dask"):
            pass


def test_intervals():
    """t-interval, order-statistic percentile interval (coverage >= 95 % over many samples) and
    Clopper-Pearson."""
    rng = np.random.default_rng(0)
    x = rng.standard_normal((4000, 40))
    hits = [(lambda d: d["ci"][0] <= 0.0 <= d["ci"][1])(mean_interval(r)) for r in x[:1000]]
    assert 0.93 < np.mean(hits) < 0.97
    q90 = 1.2815515655446004  # standard normal 90th percentile
    cover = [(lambda d: d["ci"][0] <= q90 <= d["ci"][1])(quantile_interval(r, 0.9)) for r in x]
    assert np.mean(cover) >= 0.95
    assert quantile_interval([1.0, 2.0, 3.0], 0.95)["ci"][1] == math.inf
    assert quantile_interval([1.0, np.inf, np.inf, np.inf], 0.5)["value"] == math.inf
    p = proportion_interval(0, 10)
    assert p["ci"][0] == 0.0 and p["ci"][1] == pytest.approx(1 - 0.025 ** (1 / 10))
