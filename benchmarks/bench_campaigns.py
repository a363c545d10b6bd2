"""Benchmark of Monte Carlo campaigns (docs/performance.md, "Campaigns").

Run from the repository root::

    python benchmarks/bench_campaigns.py                  # ~3 min on 2 idle cores
    python benchmarks/bench_campaigns.py --runs 200       # quicker

Scenario: trimmed level flight at 150 m/s in Dryden turbulence (u, w; sigma 1 m/s, L 300 m),
free wing uncontrolled, 60 s per run (``CampaignSpec("level", cases=("none",))``), RK4 step
``--dt`` (default the campaigns' ``CAMPAIGN_DT`` = 1/50 s, elevator servo integrated exactly),
gust record 1/800 s.

1. Baseline: one run through ``freewing.simulation.simulate(method="rk4")`` (warm; median of
   5), at the old default step 1/800 s and at the campaign step.
2. Step accuracy: the same ``--accuracy-runs`` turbulence records (gust_dt 1/800 s) flown at
   1/800 (reference), 1/400, 1/200 and 1/100 s, level flight (none) and the zero-g parabola
   (alpha+nz): the largest relative change of a run's metrics and of the campaign means; and
   the campaign means with their 95 % intervals at 1/800 s and at ``--dt``.
3. Throughput: ``--runs`` runs through :func:`freewing.campaigns.run_campaign` with the serial
   engine, a Dask LocalCluster of 1 and of 2 workers (127.0.0.1, one thread each), and the
   process pool of 2; simulated seconds per wall second, wall time including the cluster
   start, and the scaling from 1 to 2 workers.
4. First-task overhead of a fresh Dask worker (a new interpreter with a LocalCluster of 2):
   the first one-run task imports freewing, builds the set-up (trims; Numba kernels loaded from
   the on-disk cache) and flies; the second only flies.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import tempfile
import time

import numpy as np

from freewing.campaigns import CampaignSetup, CampaignSpec, run_campaign
from freewing.campaigns.spec import CAMPAIGN_DT
from freewing.campaigns.stats import mean_interval
from freewing.simulation import DEFAULT_DT, simulate

T_FINAL = 60.0


def baseline(dt: float, reps: int = 5) -> float:
    """Median wall time (s) of one 60 s level-flight run through simulate."""
    spec = CampaignSpec("level", runs=1, cases=("none",), t_final=T_FINAL, dt=dt)
    s = CampaignSetup(spec)
    f = s.flights["none", "free"]
    times = []
    for k in range(reps + 1):
        t0 = time.perf_counter()
        simulate(f.model, f.x0, T_FINAL, dt=dt, inputs=f.inputs, gust=s.turbulence, seed=k,
                 gust_dt=DEFAULT_DT, method="rk4", exact_servo=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times[1:])


def accuracy(n: int, dt_campaign: float) -> tuple[list[dict], list[str]]:
    """Per step: max relative change of the per-run metrics and of their means vs 1/800 s;
    and lines comparing the campaign means (95 % intervals) at 1/800 s and dt_campaign."""
    out, means = [], []
    for scenario, case, metrics in (
        ("level", "none", ("nz_var_g2", "nz_peak_g", "nx_var_g2")),
        ("zero-g", "alpha+nz", ("rms_deviation_late_g", "peak_deviation_late_g",
                                "window_end_s")),
    ):  # fmt: skip
        ref = None
        for dt in sorted({1 / 800, 1 / 200, 1 / 100, 1 / 50, dt_campaign}, reverse=False):
            spec = CampaignSpec(scenario, runs=n, seed=99, cases=(case,), dt=dt,
                                gust_dt=1 / 800)  # fmt: skip
            s = CampaignSetup(spec)
            rows = s.rows(spec.items())
            vals = {m: np.array([r[m] for r in rows], float) for m in metrics}
            if dt == dt_campaign or ref is None:
                for m in metrics:
                    iv = mean_interval(vals[m])
                    means.append(f"  {scenario} {case} {m}, 1/{1 / dt:.0f} s: mean "
                                 f"{iv['mean']:.5g} [{iv['ci'][0]:.5g}, {iv['ci'][1]:.5g}]")
            if ref is None:
                ref = vals
                continue
            out.append({"scenario": f"{scenario} {case}", "dt": dt, **{
                m: (float(np.max(np.abs(vals[m] / ref[m] - 1))),
                    float(abs(vals[m].mean() / ref[m].mean() - 1))) for m in metrics}})
    return out, means


def per_run_cost(n: int, dt: float) -> tuple[float, float, float]:
    """(wall, CPU s per run of the batched rows of n level runs in this process, wall s of
    JSBSim's 30 s at 1/120 s in the same process), each the best of 3: on a shared machine
    the JSBSim figure (9.2 ms on an idle one, ../shared/bench/README.md) scales the others."""
    import math as _math

    import jsbsim

    spec = CampaignSpec("level", runs=n, seed=3, cases=("none",), t_final=T_FINAL, dt=dt)
    s = CampaignSetup(spec)
    s.rows(spec.items()[:2])  # warm
    walls, cpus, jsb = [], [], []
    fdm = jsbsim.FGFDMExec("/work/shared/bench/jsbsim-uav250")
    fdm.disable_output()
    fdm.load_model("uav250")
    fdm.set_dt(1 / 120)
    fdm["ic/vt-fps"] = 150.0 / 0.3048
    fdm.run_ic()
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        s.rows(spec.items())
        walls.append((time.perf_counter() - t0) / n)
        cpus.append((time.process_time() - c0) / n)
        t0 = time.perf_counter()
        for _i in range(3600):
            fdm.run()
        jsb.append(time.perf_counter() - t0)
    assert _math.isfinite(min(walls))
    return min(walls), min(cpus), min(jsb)


def throughput(n: int, dt: float, engine, workers: int | None) -> dict:
    spec = CampaignSpec("level", runs=n, seed=1, cases=("none",), t_final=T_FINAL, dt=dt)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = run_campaign(spec, tmp, engine=engine, workers=workers, batch=8, figures=False)
        wall = time.perf_counter() - t0
    assert res.complete and res.rows["error"].isna().all()
    busy = float(res.rows["wall_s"].sum())
    return {"engine": engine, "workers": res.timing["workers"], "runs": n, "wall_s": wall,
            "sim_per_wall": n * T_FINAL / wall, "run_ms": 1e3 * busy / n}


#: Run in a fresh interpreter (``python -c``), so that the workers import nothing of freewing
#: before their first task (spawned workers re-import the parent's main script, if any).
_FIRST_TASKS = """
import json, sys, time
from distributed import Client, LocalCluster
from freewing.campaigns import CampaignSpec, code_version, fly_items
dt = float(sys.argv[1])
spec = CampaignSpec("level", runs=4, seed=1, cases=("none",), t_final=60.0, dt=dt)
items = [tuple(it) for it in spec.items()]
t0 = time.perf_counter()
with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                  dashboard_address=None) as cluster, Client(cluster) as client:
    out = {"cluster_start_s": time.perf_counter() - t0, "workers": []}
    for w in client.scheduler_info()["workers"]:
        times = []
        for it in items[:2]:
            t = time.perf_counter()
            row = client.submit(fly_items, spec, [it], code_version(), workers=[w],
                                pure=False).result()[0]
            times.append((time.perf_counter() - t, row["wall_s"]))
        out["workers"].append(times)
print(json.dumps(out))
"""


def first_task_overhead(dt: float) -> dict:
    """A fresh LocalCluster of 2: its start, and per worker the round trip of its first and
    second one-run task with the run's own compute time (s)."""
    import json
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-c", _FIRST_TASKS, str(dt)], capture_output=True,
                         text=True, check=True)  # fmt: skip
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--serial-runs", type=int, default=None,
                    help="runs of the serial engine (default --runs)")
    ap.add_argument("--dt", type=float, default=CAMPAIGN_DT,
                    help="campaign step, s (default the campaigns' own, CAMPAIGN_DT)")
    ap.add_argument("--accuracy-runs", type=int, default=20)
    ap.add_argument("--cost-only", action="store_true",
                    help="only the per-run cost beside JSBSim in this process")
    ap.add_argument("--engines", default="serial,dask1,dask2,processes2",
                    help="throughput runs: comma-separated of serial, dask1, dask2, processes2")
    args = ap.parse_args(argv)
    print(f"# {datetime.date.today()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}")
    w, c, j = per_run_cost(50, args.dt)
    print(f"per run, batched rows, level 60 s at 1/{1 / args.dt:.0f} s, this process: wall "
          f"{w * 1e3:.1f} ms, CPU {c * 1e3:.1f} ms; JSBSim 30 s at 1/120 s in the same run "
          f"{j * 1e3:.1f} ms (9.2 ms idle): idle-equivalent {w * 9.2e-3 / j * 1e3:.1f} ms per "
          f"run, 1000 runs on 2 cores ~{500 * w * 9.2e-3 / j:.1f} s plus start-up")
    if args.cost_only:
        return
    b800, bdt = baseline(DEFAULT_DT), baseline(args.dt)
    print(f"baseline simulate, 1 run of {T_FINAL:g} s: 1/800 s {b800 * 1e3:.1f} ms "
          f"({T_FINAL / b800:.0f} x real time); 1/{1 / args.dt:.0f} s {bdt * 1e3:.1f} ms "
          f"({T_FINAL / bdt:.0f} x real time)")
    print("step accuracy (max |relative change| per run, of the mean) vs 1/800 s:")
    acc, means = accuracy(args.accuracy_runs, args.dt)
    for r in acc:
        cells = ", ".join(f"{m} {v[0]:.2e} / {v[1]:.2e}" for m, v in r.items()
                          if m not in ("scenario", "dt"))  # fmt: skip
        print(f"  {r['scenario']}, 1/{1 / r['dt']:.0f} s: {cells}")
    print(f"campaign means, {args.accuracy_runs} runs, 95 % t-intervals:")
    print("\n".join(means))
    ft = first_task_overhead(args.dt)
    print(f"fresh LocalCluster of 2: start {ft['cluster_start_s']:.2f} s")
    for k, ((t1, c1), (t2, c2)) in enumerate(ft["workers"]):
        print(f"  worker {k}: first task {t1:.2f} s (run {c1:.3f} s), second task {t2:.3f} s "
              f"(run {c2:.3f} s): first-task overhead {t1 - t2:.2f} s")
    chosen = args.engines.split(",")
    rows = []
    if "serial" in chosen:
        rows.append(throughput(args.serial_runs or args.runs, args.dt, "serial", None))
    for name, engine, w in (("dask1", "dask", 1), ("dask2", "dask", 2),
                            ("processes2", "processes", 2)):  # fmt: skip
        if name in chosen:
            rows.append(throughput(args.runs, args.dt, engine, w))
    print(f"throughput, level flight {T_FINAL:g} s per run, dt 1/{1 / args.dt:.0f} s:")
    print("| engine | workers | runs | wall s | simulated s per wall s | ms per run (in worker) |")
    print("|---|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['engine']} | {r['workers']} | {r['runs']} | {r['wall_s']:.1f} | "
              f"{r['sim_per_wall']:.0f} | {r['run_ms']:.1f} |")
    by = {(r["engine"], r["workers"]): r for r in rows}
    if ("dask", 1) in by and ("dask", 2) in by:
        d1, d2 = by["dask", 1], by["dask", 2]
        print(f"Dask scaling 1 -> 2 workers: {d2['sim_per_wall'] / d1['sim_per_wall']:.2f}x")
    for r in rows:
        if r["workers"] == 2:
            print(f"1000-run campaign on 2 workers ({r['engine']}): "
                  f"{1000 * r['wall_s'] / r['runs']:.1f} s (extrapolated if --runs < 1000)")


if __name__ == "__main__":
    main()
