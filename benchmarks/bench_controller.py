"""Benchmark of the state-space controller block in the compiled loop (issue 27;
docs/performance.md, "Controller block").

Run from the repository root::

    python benchmarks/bench_controller.py               # 1000-run weather campaign too
    python benchmarks/bench_controller.py --runs 0      # per simulated second only

1. Cost per simulated second, warm (CPU time of this process, the least of 7; the machine is
   shared, so wall times wander by 2x): the zero-g mission (calm air and sigma =
   1 m/s) with the paper's PI loops (alpha + n_z, ideal hinge motor) -- the baseline, measured in
   the same run -- against the same mission flown by a state-space controller of order 2 (the
   paper's n_z PI with a pitch damper, as the block) and of order 20 (the same, padded with 18
   dense, stable, weakly coupled filter states: the kernels' work is that of a dense order-20
   controller), each with the aircraft's actuators and sensors; RK4 at the weather campaign's
   step and DOPRI5 at the mission defaults.
2. Weather campaign of ``--runs`` missions (5 sigmas, case "controller" with the order-20
   controller) through :func:`freewing.campaigns.weather.run_weather` on a process pool of
   2, beside the same campaign of the paper's alpha + n_z case; and the user's path, the CLI
   ``freewing mission weather --controller FILE`` (wall time of the command).
"""

from __future__ import annotations

import argparse
import datetime
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import control
import numpy as np

import freewing as fw
from freewing.campaigns.weather import WEATHER_DT, WeatherSpec, run_weather
from freewing.scenarios.mission_flight import MissionSetup

G0 = 9.80665


def pi_block(order: int = 2) -> fw.StateSpaceController:
    """The paper's n_z PI (hinge moment, 20 ms filter) with a pitch damper (elevator 0.1 q), at
    the missions' default start (100 m/s, 1500 m), padded to ``order`` states."""
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0, alpha=0.0)
    damped = fw.with_wing_damping(model, 20.0, tr.state, tr.inputs)
    rng = np.random.default_rng(0)
    k = order - 2
    A = np.zeros((order, order))
    A[:2, :2] = [[-50.0, 0.0], [-G0, 0.0]]
    A[2:, 2:] = -np.diag(np.linspace(1.0, 20.0, k)) + 0.01 * rng.standard_normal((k, k))
    B = np.zeros((order, 2))
    B[0, 0] = 50.0
    B[2:] = rng.standard_normal((k, 2))
    C = np.zeros((2, order))
    C[0, :2] = [-3.0 * G0, 10.0]
    C[:, 2:] = 1e-9 * rng.standard_normal((2, k))
    D = [[0.0, 0.0], [0.0, 0.1]]
    sys_ = control.ss(A, B, C, D, inputs=["n_z", "q"], outputs=["hinge_moment", "elevator"])
    return fw.StateSpaceController.from_statespace(sys_, name=f"pi-order-{order}", aircraft=ac,
                                                   trim=tr, model=damped)  # fmt: skip


def per_second(spec: fw.MissionSpec, reps: int = 7) -> dict:
    setup = MissionSetup.build(spec)
    setup.fly()  # warm
    cpu = []
    for _ in range(reps):
        t0 = time.process_time()
        res = setup.fly()
        cpu.append(time.process_time() - t0)
    flight = float(res.time[-1])
    return {"ms_per_s": 1e3 * min(cpu) / flight, "flight_s": flight, "end": res.end_reason}


def campaign(runs: int, controller, workers: int = 2) -> dict:
    sigmas = (0.05, 0.1, 0.25, 0.5, 1.0)
    per = max(1, round(runs / len(sigmas)))
    cases = ("alpha+nz",) if controller is None else ("controller",)
    spec = WeatherSpec(sigmas=sigmas, runs=per, cases=cases, controller=controller)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = run_weather(spec, tmp, engine="processes", workers=workers, figures=False)
        wall = time.perf_counter() - t0
    return {"missions": spec.total, "wall_s": wall, "worker_cpu_s": float(res.rows["cpu_s"].sum()),
            "errors": int(res.rows["error"].notna().sum())}


def cli(runs: int, path: Path) -> float:
    per = max(1, round(runs / 5))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "freewing", "mission", "weather", "--controller",
                        str(path), "--runs", str(per), "--sigmas", "0.05,0.1,0.25,0.5,1",
                        "--cases", "alpha+nz", "--processes", "--workers", "2",
                        "--no-progress", "--out", tmp], check=True, capture_output=True)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1000)
    args = ap.parse_args()
    print(f"# {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, load average "
          f"{os.getloadavg()[0]:.1f}")
    blocks = {2: pi_block(2), 20: pi_block(20)}
    print("| mission, zero-g | integrator | sigma m/s | PI loops CPU ms/s | order 2 ms/s | "
          "order 20 ms/s | order 20 / PI |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for method, dt in (("rk4", WEATHER_DT), ("dopri5", 0.01)):
        for sigma in (0.0, 1.0):
            base = fw.MissionSpec(method=method, dt=dt, sigma=sigma, seed=1)
            pi = per_second(base)
            b2 = per_second(base.replace(controller=blocks[2]))
            b20 = per_second(base.replace(controller=blocks[20]))
            print(f"| {b20['end']} | {method} {dt:g} s | {sigma:g} | {pi['ms_per_s']:.3f} | "
                  f"{b2['ms_per_s']:.3f} | {b20['ms_per_s']:.3f} | "
                  f"{b20['ms_per_s'] / pi['ms_per_s']:.2f} |")
    if args.runs:
        base = campaign(args.runs, None)
        block = campaign(args.runs, blocks[20])
        print(f"weather campaign, {base['missions']} missions, alpha + n_z: {base['wall_s']:.1f} s "
              f"wall ({base['worker_cpu_s']:.1f} s worker CPU)")
        print(f"weather campaign, {block['missions']} missions, order-20 controller: "
              f"{block['wall_s']:.1f} s wall ({block['worker_cpu_s']:.1f} s worker CPU), "
              f"errors {block['errors']}")
        with tempfile.TemporaryDirectory() as tmp:
            path = blocks[20].to_file(Path(tmp) / "controller.json")
            print(f"CLI freewing mission weather --controller (order 20, "
                  f"{max(1, round(args.runs / 5)) * 5 * 2} missions: alpha+nz and controller): "
                  f"{cli(args.runs, path):.1f} s wall")


if __name__ == "__main__":
    main()
