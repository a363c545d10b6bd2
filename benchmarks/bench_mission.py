"""Benchmark of whole missions and of the weather-availability campaign (docs/performance.md,
"Missions").

Run from the repository root::

    python benchmarks/bench_mission.py                 # 1000-run campaign, a few minutes
    python benchmarks/bench_mission.py --runs 200      # quicker

1. Baseline measured in the same run: ``freewing.simulation.simulate`` of the paper's zero-g
   case (alpha + n_z), 40 s, warm (median of 5), with the integrator the mission flies:
   DOPRI5 at its defaults, and RK4 at the campaign step with the servo integrated exactly.
2. One whole zero-g mission (alpha + n_z, calm air) warm: the default spec (DOPRI5, samples
   every 0.01 s) and the weather campaign's (RK4 at ``WEATHER_DT``): wall time, CPU time of
   this process (``time.process_time``; on a machine shared with other jobs the wall time
   includes waiting for a core), flight time, model evaluations.
3. Weather campaign: ``--runs`` missions (the sigma x case grid filled to that count) through
   :func:`freewing.campaigns.weather.run_weather` with a process pool of 2 workers: wall time
   including the pool start, missions per second, and the time the workers reported: the sum
   of their per-run wall times (``wall_s``) and CPU times (``cpu_s``); the CPU sum over the
   workers is what the campaign takes on free cores.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import tempfile
import time

from freewing.campaigns.weather import WEATHER_DT, WeatherSpec, run_weather
from freewing.scenarios.mission import MissionSpec
from freewing.scenarios.mission_flight import MissionSetup


def baseline(method: str, dt: float, reps: int = 5) -> tuple[float, float, int]:
    """(median wall time s, median CPU time s, model evaluations) of simulate on the paper's
    zero-g case (alpha + n_z), 40 s."""
    from freewing.scenarios.reduced_g import setup
    from freewing.simulation import EndConditions, simulate

    sc = setup("zero-g")
    ctrl = sc.controllers("alpha+nz")
    end = EndConditions(floor=-1e9, attitude_limits=False, min_airspeed=0.0)
    times, cpu = [], []
    for _ in range(reps + 1):
        t0, c0 = time.perf_counter(), time.process_time()
        r = simulate(sc.model, sc.x0, 40.0, dt=dt, controllers=ctrl, inputs=sc.inputs, end=end,
                     method=method, exact_servo=True)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(times[1:]), statistics.median(cpu[1:]), r.steps["evaluations"]


def one_mission(spec: MissionSpec, reps: int = 5) -> dict:
    setup = MissionSetup.build(spec)
    setup.fly()  # warm
    wall, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        res = setup.fly()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return {"wall_s": statistics.median(wall), "cpu_s": statistics.median(cpu),
            "flight_s": float(res.time[-1])}


def campaign(runs: int, workers: int) -> dict:
    sigmas = (0.05, 0.1, 0.25, 0.5, 1.0)
    cases = ("none", "alpha", "alpha+nz", "fixed")
    per = max(1, round(runs / (len(sigmas) * len(cases))))
    spec = WeatherSpec(sigmas=sigmas, runs=per, cases=cases)  # its default missions
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = run_weather(spec, tmp, engine="processes", workers=workers, figures=False)
        wall = time.perf_counter() - t0
    return {"missions": spec.total, "wall_s": wall, "per_s": spec.total / wall,
            "worker_s": float(res.rows["wall_s"].sum()),
            "worker_cpu_s": float(res.rows["cpu_s"].sum()), "errors": res.summary["errors"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    from machine import cpu_model

    print(f"# {datetime.date.today()}, {cpu_model()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load average {os.getloadavg()[0]:.1f}")
    for label, method, dt, spec in (
            ("dopri5 (single missions)", "dopri5", 0.01, MissionSpec()),
            (f"rk4 1/{1 / WEATHER_DT:.0f} s (campaigns)", "rk4", WEATHER_DT,
             WeatherSpec().mission)):  # fmt: skip
        b, bc, n = baseline(method, dt)
        print(f"baseline simulate (zero-g, alpha+nz, 40 s), {label}: wall {b:.3f} s, cpu "
              f"{bc:.3f} s, {n} evaluations")
        m = one_mission(spec)
        print(f"mission (zero-g, alpha+nz, {m['flight_s']:.1f} s flight), {label}: wall "
              f"{m['wall_s']:.3f} s, cpu {m['cpu_s']:.3f} s")
    c = campaign(a.runs, a.workers)
    print(f"weather campaign: {c['missions']} missions on {a.workers} workers in "
          f"{c['wall_s']:.1f} s wall ({c['per_s']:.1f} missions/s), worker wall "
          f"{c['worker_s']:.1f} s, worker CPU {c['worker_cpu_s']:.1f} s (on {a.workers} free "
          f"cores: {c['worker_cpu_s'] / a.workers:.1f} s), errors {c['errors']}, load average "
          f"{os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
