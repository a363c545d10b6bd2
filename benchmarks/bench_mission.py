"""Benchmark of whole missions and of the weather-availability campaign (docs/performance.md,
"Missions").

Run from the repository root::

    python benchmarks/bench_mission.py                 # 1000-run campaign, a few minutes
    python benchmarks/bench_mission.py --runs 200      # quicker

1. Baseline measured in the same run: ``freewing.simulation.simulate`` of the paper's zero-g
   case (alpha + n_z), 40 s at the mission step, warm (median of 5): the integrator the
   mission's loop is built like.
2. One whole zero-g mission (alpha + n_z, calm air) warm, at 1/400 s and at the campaign step
   1/200 s: wall time, CPU time of this process (``time.process_time``; on a machine shared
   with other jobs the wall time includes waiting for a core), flight time, microseconds per
   RK4 step.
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


def baseline(dt: float, reps: int = 5) -> tuple[float, float, int]:
    """(median wall time s, median CPU time s, samples) of simulate on the paper's zero-g case
    (alpha + n_z), 40 s."""
    from freewing.scenarios.reduced_g import setup
    from freewing.simulation import EndConditions, simulate

    sc = setup("zero-g")
    ctrl = sc.controllers("alpha+nz")
    end = EndConditions(floor=-1e9, attitude_limits=False, min_airspeed=0.0)
    times, cpu = [], []
    for _ in range(reps + 1):
        t0, c0 = time.perf_counter(), time.process_time()
        r = simulate(sc.model, sc.x0, 40.0, dt=dt, controllers=ctrl, inputs=sc.inputs, end=end,
                     method="rk4")
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(times[1:]), statistics.median(cpu[1:]), len(r.time)


def one_mission(dt: float, reps: int = 5) -> dict:
    setup = MissionSetup.build(MissionSpec(dt=dt, output_dt=0.01))
    setup.fly()  # warm
    wall, cpu = [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        res = setup.fly()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    steps = res.time[-1] / dt
    return {"dt": dt, "wall_s": statistics.median(wall), "cpu_s": statistics.median(cpu),
            "flight_s": float(res.time[-1]),
            "us_per_step": statistics.median(cpu) / steps * 1e6}


def campaign(runs: int, workers: int) -> dict:
    sigmas = (0.05, 0.1, 0.25, 0.5, 1.0)
    cases = ("none", "alpha", "alpha+nz", "fixed")
    per = max(1, round(runs / (len(sigmas) * len(cases))))
    mission = MissionSpec(method="rk4", dt=WEATHER_DT, level_time=0.5, recovery_time=1.0)
    spec = WeatherSpec(mission=mission, sigmas=sigmas, runs=per, cases=cases)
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
    for dt in (1 / 400, WEATHER_DT):
        b, bc, n = baseline(dt)
        print(f"baseline simulate (zero-g, alpha+nz, 40 s) dt={dt:.4g}: wall {b:.3f} s, cpu "
              f"{bc:.3f} s ({bc / n * 1e6:.1f} us/step)")
        m = one_mission(dt)
        print(f"mission (zero-g, alpha+nz, {m['flight_s']:.1f} s flight) dt={dt:.4g}: wall "
              f"{m['wall_s']:.3f} s, cpu {m['cpu_s']:.3f} s ({m['us_per_step']:.1f} us/step)")
    c = campaign(a.runs, a.workers)
    print(f"weather campaign: {c['missions']} missions on {a.workers} workers in "
          f"{c['wall_s']:.1f} s wall ({c['per_s']:.1f} missions/s), worker wall "
          f"{c['worker_s']:.1f} s, worker CPU {c['worker_cpu_s']:.1f} s (on {a.workers} free "
          f"cores: {c['worker_cpu_s'] / a.workers:.1f} s), errors {c['errors']}, load average "
          f"{os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
