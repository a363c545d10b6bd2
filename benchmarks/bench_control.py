"""Benchmark of controller synthesis (issue 26; docs/performance.md, "Control design").

Run from the repository root::

    python benchmarks/bench_control.py

Times, each after a warm-up (Numba kernels compiled, trims cached by nothing):

- one design: the recommended robust LQG at 150 m/s (trim, both plants, the bound, the
  recovery search, the verdict on the accurate plant) -- issue target < 5 s;
- a 10-point schedule over the arc (5 airspeeds x n in {0, 1}) -- target < 30 s;
- the user's path: ``freewing control design --json --out TMP`` in a fresh interpreter
  (every default design, files and figures);
- baseline in the same run: ``gust_models`` + ``variance_table`` (what ``freewing variance``
  computes: two trims, two linearizations, PSD and Lyapunov variances).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time


def timed(fn, repeat=3):
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out), min(out)


def main() -> None:
    import freewing as fw
    from freewing.analysis.spectra import gust_models, variance_table
    from freewing.synthesis.study import design_point, schedule

    ac = fw.Aircraft.reference()
    design_point(ac, designs=("lqg",))  # warm-up: kernels, imports
    rows = {
        "one design (robust LQG, 150 m/s)": timed(lambda: design_point(ac, designs=("lqg",))),
        "schedule, 10 points (5 airspeeds x 2 n)": timed(lambda: schedule(ac), repeat=1),
        "baseline: gust_models + variance_table": timed(
            lambda: variance_table(gust_models(ac))),
    }
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "freewing", "control", "design", "--json",
                        "--out", tmp], check=True, capture_output=True)
        rows["`freewing control design --json` (all default designs, files, figures)"] = (
            time.perf_counter() - t, time.perf_counter() - t)
    print("| run | median s | best s |\n|---|---|---|")
    for k, (med, best) in rows.items():
        print(f"| {k} | {med:.2f} | {best:.2f} |")


if __name__ == "__main__":
    main()
