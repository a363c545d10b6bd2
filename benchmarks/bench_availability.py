"""Benchmark of the availability estimate over the turbulence climatology (docs/performance.md,
"Availability"; issue 28: one altitude, 95 % interval no wider than +-3 percentage points, in
under 60 s).

Run from the repository root::

    python benchmarks/bench_availability.py                      # 3000 m, 40 runs
    python benchmarks/bench_availability.py --altitude 1000 --runs 60

1. Baseline measured in the same run: the weather campaign of the same sigma nodes and runs in
   a uniform Dryden field (``MissionSpec(climate=False)``, L = 300 m), through
   :func:`freewing.campaigns.weather.run_weather`, a process pool of 2.
2. :func:`freewing.campaigns.availability.run_availability` at the altitude (climate field,
   calm flight and nodes), the same engine: wall time, missions, the interval's half-width.
3. The user's path: ``freewing mission availability --altitude H --runs N --json`` in a fresh
   process (imports, trims, kernels from the cache), wall time.
The load average of the machine is printed beside (the machine is shared).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

from freewing.campaigns.availability import AvailabilitySpec, availability_mission, run_availability
from freewing.campaigns.weather import WeatherSpec, run_weather


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--altitude", type=float, default=3000.0)
    ap.add_argument("--runs", type=int, default=40)
    args = ap.parse_args()
    spec = AvailabilitySpec(mission=availability_mission(altitude=args.altitude),
                            runs=args.runs)
    n = len(spec.nodes) * args.runs
    print(f"load average {os.getloadavg()[0]:.1f}; {len(spec.nodes)} nodes x {args.runs} runs")
    with tempfile.TemporaryDirectory() as tmp:
        uniform = WeatherSpec(mission=spec.mission.replace(climate=False), sigmas=spec.nodes,
                              runs=args.runs, cases=spec.cases)  # fmt: skip
        t0 = time.perf_counter()
        run_weather(uniform, f"{tmp}/u", engine="processes", workers=2, figures=False)
        base = time.perf_counter() - t0
        print(f"baseline weather campaign, uniform field: {n} missions, {base:.1f} s")
        t0 = time.perf_counter()
        res = run_availability(spec, f"{tmp}/a", engine="processes", workers=2)
        wall = time.perf_counter() - t0
        a = res.summary["cases"]["alpha+nz"]["availability"]
        half = 0.5 * (a["ci"][1] - a["ci"][0])
        print(f"availability at {args.altitude:g} m: {a['estimate']:.3f} [{a['ci'][0]:.3f}, "
              f"{a['ci'][1]:.3f}] (+-{100 * half:.1f} points, grid share "
              f"{100 * a['grid_gap']:.1f}); {res.computed} missions, {wall:.1f} s")
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-m", "freewing", "mission", "availability",
                              "--altitude", f"{args.altitude:g}", "--runs", str(args.runs),
                              "--processes", "--workers", "2", "--out", f"{tmp}/cli",
                              "--json"], capture_output=True, text=True, check=True)
        cli = time.perf_counter() - t0
        d = json.loads(out.stdout)["summary"]["cases"]["alpha+nz"]["availability"]
        print(f"CLI: {cli:.1f} s, availability {d['estimate']:.3f}; load average "
              f"{os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
