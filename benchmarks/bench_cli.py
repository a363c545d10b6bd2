"""Benchmark of the commands a user types, beside the library calls behind them (issue 29;
docs/performance.md, "On the user's path").

Run from the repository root with the package installed::

    python benchmarks/bench_cli.py                 # warm: Numba's on-disk cache filled
    python benchmarks/bench_cli.py --cold          # also once with an empty Numba cache

Each command runs in a fresh interpreter (``python -m freewing ...``), wall time from the
process's start to its exit: start-up (imports, loading or compiling the kernels), the work,
figures and files included; each into a fresh output folder. Beside it, the same work as a
library call inside this process after a warm-up: the gap is what the command adds
(interpreter start, imports, kernel loading, worker start, figures and files).

- ``freewing --help``: start-up alone.
- ``freewing simulate zero-g --json``: the paper's three zero-g cases (30 s each).
- ``freewing montecarlo level --runs 1000 --control none``: the issue's 1000-flight campaign
  (60 s of turbulence each, the campaign step 1/50 s), summary and figures.
- ``freewing mission --json``: one whole parabola.

``--cold`` runs every command once more with ``NUMBA_CACHE_DIR`` pointed at an empty folder
(the first run after an install), and reports it beside the warm median.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from machine import cpu_model

COMMANDS = {
    "help": ["--help"],
    "simulate": ["simulate", "zero-g", "--json"],
    "montecarlo": ["montecarlo", "level", "--runs", "1000", "--control", "none",
                   "--no-progress"],
    "mission": ["mission", "--json"],
}


def run_command(args: list[str], folder: Path, env: dict | None = None) -> float:
    """Wall time (s) of ``python -m freewing ARGS`` (with ``--out folder`` where it writes),
    from the process's start to its exit; raises if it fails."""
    cmd = [sys.executable, "-m", "freewing", *args]
    if args[0] in ("montecarlo", "mission", "simulate"):
        cmd += ["--out", str(folder)]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed ({p.returncode}): {p.stderr[-2000:]}")
    return wall


def library_call(name: str, folder: Path) -> float:
    """Wall time (s) of the same work as a library call in this process (warmed up once)."""
    import freewing as fw

    if name == "help":
        return 0.0
    if name == "simulate":
        def work():
            for case in ("none", "alpha", "alpha+nz"):
                fw.run_scenario("zero-g", control=case, t_final=30.0)
    elif name == "montecarlo":
        def work():
            out = Path(tempfile.mkdtemp(dir=folder))
            fw.run_campaign(fw.CampaignSpec("level", runs=1000, cases=("none",)), out)
    else:
        def work():
            fw.fly_mission(fw.MissionSpec())
    work()  # warm-up: kernels loaded, set-ups cached
    t0 = time.perf_counter()
    work()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reps", type=int, default=3, help="warm runs per command (median)")
    ap.add_argument("--cold", action="store_true", help="also once with an empty Numba cache")
    ap.add_argument("--only", nargs="*", choices=sorted(COMMANDS), help="commands to time")
    a = ap.parse_args()
    names = a.only or list(COMMANDS)
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    print(f"# bench_cli {now}, Python {platform.python_version()}, {cpu_model()}, "
          f"{os.cpu_count()} cpus, load {os.getloadavg()[0]:.1f}, reps {a.reps}")
    print("| command | warm median s | cold s | library call s | gap s |")
    print("|---|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name in names:
            walls = [run_command(COMMANDS[name], tmp / f"{name}-{i}") for i in range(a.reps)]
            warm = statistics.median(walls)
            cold = ""
            if a.cold:
                env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp / f"numba-{name}")}
                cold = f"{run_command(COMMANDS[name], tmp / f'{name}-cold', env):.2f}"
            lib = library_call(name, tmp)
            print(f"| `freewing {' '.join(COMMANDS[name])}` | {warm:.2f} | {cold} | "
                  f"{lib:.2f} | {warm - lib:.2f} |", flush=True)


if __name__ == "__main__":
    main()
