"""Benchmark of design sweeps (docs/performance.md, "Design studies").

Run from the repository root::

    python benchmarks/bench_design.py            # ~1 min
    python benchmarks/bench_design.py --reps 1   # quicker, noisier

One core: the process is pinned to CPU 0 and BLAS runs single-threaded (set before NumPy is
imported). Everything is warm (Numba compiled, first evaluation done) before timing; each
figure is the median of ``--reps`` runs, the best beside it.

- ``freewing.design.sweep`` of an aircraft grid: hinge sweep Lambda x hinge-to-ac distance,
  8 x 8 points, every point a new aircraft (trim + 1 linearization + closed loop + modes +
  Lyapunov variances), configuration free+alpha;
- the same over a controller-gain grid (alpha K_P x K_I, 8 x 8): one aircraft, so the trim and
  the linearization are reused and each point costs the closed loop, modes and variances;
- baseline, naive per-point recomputation with the public analysis API (what one writes
  without freewing.design): ``gust_models(aircraft)`` (trims and linearizes free and fixed
  wing, closes all four configurations) + ``variance_lyapunov`` for n_x, n_z and u, w + the
  eigenvalues of the closed loop, on the first 16 points of the aircraft grid; before timing,
  both are checked against sigma_nz from the PSD integral (``variance_psd``, an independent
  route): the sweep must agree to 1e-3, the naive route's deviation is printed;
- context: one trim + linearize + modes of the free wing, and the per-point breakdown.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import datetime  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from machine import cpu_model  # noqa: E402

import freewing as fw  # noqa: E402
from freewing.analysis.linearize import linearize, longitudinal  # noqa: E402
from freewing.analysis.modes import modes  # noqa: E402
from freewing.analysis.spectra import closed_loop, gust_models, gust_variances  # noqa: E402
from freewing.analysis.trim import trim  # noqa: E402
from freewing.control import with_wing_damping  # noqa: E402
from freewing.design import Design, Evaluator, Study, parse_grid, sweep  # noqa: E402
from freewing.design.evaluate import GUSTS  # noqa: E402

CONF = "free+alpha"


def timed(fn, reps):
    """(median s, best s, last result) of ``reps`` calls of fn()."""
    times, out = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


def naive_point(aircraft):
    """(stable, sigma_nz g) by the public analysis API, one aircraft."""
    gm = gust_models(aircraft)
    if not np.all(np.linalg.eigvals(gm.systems[CONF].A).real < 0):
        return False, np.nan
    var = {(r, g): gm.variance_lyapunov(CONF, g, r) for r in ("n_x", "n_z") for g in "uw"}
    return True, np.sqrt(var["n_z", "u"] + var["n_z", "w"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions, median taken (default 5)")
    args = ap.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    reps = args.reps
    print(f"freewing {fw.__version__} design-sweep benchmark, "
          f"{datetime.datetime.now().isoformat(timespec='minutes')}")
    print(f"CPU: {cpu_model()}, pinned to 1 core; {platform.platform()}; Python "
          f"{platform.python_version()}, numpy {np.__version__}")
    print(f"command: python benchmarks/bench_design.py --reps {reps}\n")

    base = Design.reference()
    ac = base.aircraft
    study = Study(CONF)
    Evaluator(study).evaluate(base)  # warm-up: Numba, imports
    geo = [parse_grid("sweep=0:30:8", ac), parse_grid("hinge_to_ac=-0.15:-0.03:8", ac)]
    gains = [parse_grid("alpha_kp=2:9:8", ac), parse_grid("alpha_ki=1:12:8", ac)]

    rows = []

    def row(what, median, best, points, note=""):
        rows.append((what, points / median, points / best, 1e3 * median / points, note))
        print(f"  {what:<62} {points / median:8.1f} pts/s (best {points / best:6.1f}) "
              f"{1e3 * median / points:7.2f} ms/pt  {note}", flush=True)

    m, b, res = timed(lambda: sweep(geo, base, study, sensitivity=False), reps)
    row("sweep, aircraft grid 8x8 (new trim + linearization per point)", m, b, 64,
        f"{int(res.table['feasible'].sum())} feasible, {(res.table['status'] == 'unstable').sum()}"
        " unstable")
    mg, bg, resg = timed(lambda: sweep(gains, base, study, sensitivity=False), reps)
    row("sweep, controller-gain grid 8x8 (trim, linearization reused)", mg, bg, 64,
        f"{int(resg.table['feasible'].sum())} feasible")

    sub = res.table.head(16)
    aircraft = [ac.replace(**{"hinge.sweep_deg": r["hinge.sweep_deg"], "wing.ac": [
        r["wing.ac[0]"], *ac.wing.ac[1:]]}) for _, r in sub.iterrows()]
    dev_psd = dev_naive = 0.0
    for a, (_, r) in zip(aircraft, sub.iterrows(), strict=True):
        stable, s = naive_point(a)
        if stable != (r["status"] != "unstable"):
            raise SystemExit(f"naive baseline and sweep disagree on stability at {r.to_dict()}")
        if stable:
            gm = gust_models(a)
            psd = np.sqrt(sum(gm.variance_psd(CONF, g, "n_z") for g in "uw"))
            dev_psd = max(dev_psd, abs(r["sigma_nz"] / psd - 1))
            dev_naive = max(dev_naive, abs(s / psd - 1))
    if dev_psd > 1e-3:
        raise SystemExit(f"sweep and the PSD integral disagree by {dev_psd:.2g}")
    mn, bn, _ = timed(lambda: [naive_point(a) for a in aircraft], reps)
    row("baseline: naive gust_models + 4 variance_lyapunov + eigvals", mn, bn, 16,
        f"sweep is {(64 / m) / (16 / mn):.1f}x faster")
    print(f"  max |sigma_nz / PSD integral - 1| on those 16 points: sweep {dev_psd:.1e}, "
          f"naive (spectra.variance_lyapunov) {dev_naive:.1e}")

    print("Context, one point of the reference aircraft (median of 20):")
    model = fw.FreeWing(ac)
    t_trim = statistics.median(timed(lambda: trim(model), 1)[0] for _ in range(20))
    tr = trim(model)
    damped = with_wing_damping(model, 20.0, tr.state, tr.inputs)
    t_lin = statistics.median(timed(lambda: linearize(damped, tr), 1)[0] for _ in range(20))
    lin = linearize(damped, tr)
    t_modes = statistics.median(timed(lambda: modes(lin), 1)[0] for _ in range(20))
    loop = closed_loop(longitudinal(lin), [base.alpha.state_space()], GUSTS, ("n_x", "n_z"))
    turb = study.turbulence()
    t_var = statistics.median(timed(lambda: gust_variances(loop, 0.0124, turb), 1)[0]
                              for _ in range(20))  # fmt: skip
    gm = gust_models(ac)
    t_lyap = statistics.median(timed(lambda: gm.variance_lyapunov(CONF, "w", "n_z"), 1)[0]
                               for _ in range(20))  # fmt: skip
    for what, t in (("trim", t_trim), ("linearize (14 states, 9 inputs)", t_lin),
                    ("modes (full linearization)", t_modes),
                    ("gust_variances: n_x, n_z for u and w (analysis.spectra)", t_var),
                    ("spectra variance_lyapunov, one output and gust", t_lyap),
                    ("trim + linearize + modes", t_trim + t_lin + t_modes)):  # fmt: skip
        print(f"  {what:<62} {1e3 * t:7.2f} ms")
    return rows


if __name__ == "__main__":
    main()
