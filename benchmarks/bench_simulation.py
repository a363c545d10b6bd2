"""Benchmark of the nonlinear simulation against JSBSim, in one process (docs/performance.md,
"Nonlinear simulation").

Run from the repository root (``pip install jsbsim`` first)::

    python benchmarks/bench_simulation.py --reps 9

Ours: ``run_scenario("zero-g", control=..., t_final=30)`` with its defaults (the
error-controlled Dormand-Prince 5(4), rtol 1e-6, samples every 0.01 s, metrics included), for
the alpha+nz and the alpha controllers, warm (Numba kernels compiled and the set-up cached
before timing); median and best of ``--reps``. Error: max over w, q, theta_w and the payload
n_z of max_t |x - x_ref| / range(x_ref) against the adaptive reference (scipy DOP853, rtol
1e-10, over the same compiled right-hand side) sampled at 1/800 s.

The same with the unsteady aerodynamic reading (``aero_model="unsteady"``, issue 25), its
error against its own adaptive reference.

Alternatives, same flight and error measure, ``simulate`` only (set-up and metrics out):
the same integrator with the elevator servo through the RK stages, and fixed-step RK4 at the
old default 1/800 s, at JSBSim's 1/120 s and at 1/80 s.

Peer: JSBSim (the ``jsbsim`` package) flying the rigid 250 kg UAV of
/work/shared/bench/jsbsim-uav250 from a longitudinal trim at 150 m/s, sea level, with an
elevator step at 1 s: 30 s at 1/120 s, ``FGFDMExec.run()`` in a bare loop (set-up excluded),
median and best of ``--reps``; its error: max over w and q of max_t |x - x_ref| / max_t
|x_ref| against the same flight at 4800 Hz, sampled every 0.1 s (the README's measure).
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import statistics
import sys
import time

import numpy as np

os.environ.setdefault("JSBSIM_DEBUG", "0")  # JSBSim reads it at import: no console chatter

from machine import cpu_model  # noqa: E402

from freewing.scenarios import run_scenario, setup  # noqa: E402
from freewing.simulation import (  # noqa: E402
    DEFAULT_DT,
    simulate,
)
from freewing.simulation.simulate import _tolerances, integrate, prepare  # noqa: E402

T_FINAL = 30.0
SIGNALS = ("w", "q", "theta_w", "n_z")
UAV_ROOT = "/work/shared/bench/jsbsim-uav250"
FT = 0.3048


def range_error(res, ref) -> float:
    k = round(res.dt / ref.dt)
    n = len(res.time)
    return max(float(np.abs(res[s] - ref[s][::k][:n]).max() / np.ptp(ref[s])) for s in SIGNALS)


def range_error_arrays(T, Y, Out, ref) -> float:
    """range_error for raw loop buffers (states w = Y[:, 9], q = Y[:, 11], theta_w = Y[:, 6],
    n_z = Out[:, 8])."""
    k = round((T[1] - T[0]) / ref.dt)
    n = len(T)
    cols = {"w": Y[:, 9], "q": Y[:, 11], "theta_w": Y[:, 6], "n_z": Out[:, 8]}
    return max(float(np.abs(cols[s] - ref[s][::k][:n]).max() / np.ptp(ref[s])) for s in SIGNALS)


def timed(fn, reps):
    walls = []
    out = None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), min(walls), out


# ----------------------------------------------------------------------------- JSBSim
def jsbsim_fdm(dt):
    """A trimmed uav250 FDM at step dt, 150 m/s, sea level (output off)."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(UAV_ROOT)
    fdm.disable_output()
    fdm.load_model("uav250")
    fdm.set_dt(dt)
    for prop, value in (("ic/h-sl-ft", 0.0), ("ic/terrain-elevation-ft", -1000.0),
                        ("ic/vt-fps", 150.0 / FT), ("ic/gamma-deg", 0.0), ("ic/phi-deg", 0.0),
                        ("ic/psi-true-deg", 0.0), ("propulsion/set-running", -1)):  # fmt: skip
        fdm[prop] = value
    fdm.run_ic()
    jsbsim.FGTrim(fdm, jsbsim.TrimMode.LONGITUDINAL).do_trim()
    return fdm


ELEVATOR_STEP = math.radians(-0.25) / 0.35  # elevator-cmd-norm of a -0.25 deg step


def jsbsim_bare(dt, tend):
    """Wall time (s) of tend s of bare fdm.run() steps, the elevator stepped at 1 s."""
    fdm = jsbsim_fdm(dt)
    n, k1 = round(tend / dt), round(1.0 / dt)
    run = fdm.run
    t0 = time.perf_counter()
    for i in range(n):
        if i == k1:
            fdm["fcs/elevator-cmd-norm"] = ELEVATOR_STEP
        run()
    return time.perf_counter() - t0


def jsbsim_samples(hz, tend, every=0.1):
    """(w fps, q rad/s) every 0.1 s of the same flight at hz."""
    dt = 1.0 / hz
    fdm = jsbsim_fdm(dt)
    n, k1, k = round(tend / dt), round(1.0 / dt), round(every / dt)
    rows = []
    for i in range(n):
        if i == k1:
            fdm["fcs/elevator-cmd-norm"] = ELEVATOR_STEP
        fdm.run()
        if (i + 1) % k == 0:
            rows.append((fdm["velocities/w-fps"], fdm["velocities/q-rad_sec"]))
    return np.array(rows)


_SAFE_CODE = """
import statistics, sys, time
from freewing.scenarios import run_scenario, setup
from freewing.simulation import simulate
import freewing.core.eom as eom
reps = int(sys.argv[1])
sc = setup("zero-g")
ctr = sc.controllers("alpha+nz")
def best(fn):
    fn()
    w = []
    for _ in range(reps):
        t0 = time.perf_counter(); fn(); w.append(time.perf_counter() - t0)
    return min(w)
a = best(lambda: run_scenario("zero-g", control="alpha+nz", t_final=30.0))
b = best(lambda: simulate(sc.model, sc.x0, 30.0, dt=1 / 800, controllers=ctr, inputs=sc.inputs,
                          method="rk4"))
print(eom.SAFE_KERNELS, a, b)
"""


def safe_kernel_cost(reps, rounds=3):
    """Best times (s) of run_scenario defaults (alpha+nz) and of RK4 at 1/800 s (96000 model
    evaluations) in fresh interpreters, with the intrinsics and with FREEWING_SAFE_KERNELS=1
    (its own Numba cache, so that the fallback kernels are compiled), the two alternated
    ``rounds`` times (on a shared machine the load changes between runs)."""
    import subprocess
    import tempfile

    out = {False: [math.inf, math.inf], True: [math.inf, math.inf]}
    with tempfile.TemporaryDirectory() as cache:
        for _ in range(rounds):
            for safe in (False, True):
                env = dict(os.environ)
                if safe:
                    env.update(FREEWING_SAFE_KERNELS="1", NUMBA_CACHE_DIR=cache)
                res = subprocess.run([sys.executable, "-c", _SAFE_CODE, str(reps)], env=env,
                                     capture_output=True, text=True, check=True)  # fmt: skip
                flag, a, b = res.stdout.split()
                assert flag == str(safe)
                out[safe] = [min(out[safe][0], float(a)), min(out[safe][1], float(b))]
    return out


def main():
    import jsbsim

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=9)
    ap.add_argument("--safe-kernels", action="store_true",
                    help="also measure the fallback kernels without the Numba intrinsics")
    args = ap.parse_args()
    print(f"# bench_simulation {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, "
          f"Python {platform.python_version()}, jsbsim {jsbsim.__version__}, {cpu_model()}, "
          f"{os.cpu_count()} cpus, load {os.getloadavg()[0]:.1f}, reps {args.reps}")
    rows = []
    refs = {}
    for case in ("alpha+nz", "alpha"):
        run_scenario("zero-g", control=case, t_final=T_FINAL)  # compile, cache the set-up
        refs[case] = run_scenario("zero-g", control=case, t_final=T_FINAL, method="adaptive",
                                  dt=DEFAULT_DT)  # fmt: skip
        med, best, res = timed(lambda c=case: run_scenario("zero-g", control=c,
                                                           t_final=T_FINAL), args.reps)
        rows.append((f"freewing run_scenario defaults, {case}", med, best,
                     res.steps["evaluations"], range_error(res, refs[case])))
    # the unsteady aerodynamic reading (issue 25), error against its own adaptive reference
    run_scenario("zero-g", control="alpha+nz", t_final=T_FINAL, aero_model="unsteady")
    ref_u = run_scenario("zero-g", control="alpha+nz", t_final=T_FINAL, method="adaptive",
                         dt=DEFAULT_DT, aero_model="unsteady")  # fmt: skip
    med, best, res = timed(lambda: run_scenario("zero-g", control="alpha+nz", t_final=T_FINAL,
                                                aero_model="unsteady"), args.reps)
    rows.append(("freewing run_scenario defaults, alpha+nz, aero_model='unsteady'", med, best,
                 res.steps["evaluations"], range_error(res, ref_u)))
    sc = setup("zero-g")
    ctr = sc.controllers("alpha+nz")
    ref = refs["alpha+nz"]
    run = prepare(sc.model, sc.x0, T_FINAL, 0.01, ctr, sc.inputs)
    rt, at = _tolerances(None, None)
    for exact in (True, False):
        def dopri(exact=exact):
            T, Y, _, _, Out, _, stats = integrate(run, "dopri5", rt, at, exact)
            return T, Y, Out, stats

        dopri()
        med, best, (T, Y, Out, stats) = timed(dopri, args.reps)
        label = "exact servo" if exact else "servo through the RK stages"
        rows.append((f"  simulate dopri5 rtol 1e-6, {label}", med, best, int(stats[2]),
                     range_error_arrays(T, Y, Out, ref)))
    for hz, exact in ((800, False), (120, False), (80, False), (100, True), (50, True)):
        def rk4(hz=hz, exact=exact):
            return simulate(sc.model, sc.x0, T_FINAL, dt=1 / hz, controllers=ctr,
                            inputs=sc.inputs, method="rk4", exact_servo=exact)  # fmt: skip

        rk4()
        med, best, res = timed(rk4, args.reps)
        err = (range_error(res, ref) if 800 % hz == 0 else
               range_error(res, simulate(sc.model, sc.x0, T_FINAL, dt=1 / hz, controllers=ctr,
                                         inputs=sc.inputs, method="adaptive")))
        label = f"  simulate rk4 1/{hz} s" + (", servo integrated exactly" if exact else "")
        rows.append((label, med, best, res.steps["evaluations"], err))
    jsbsim_bare(1 / 120, 2.0)  # warm
    walls = [jsbsim_bare(1 / 120, T_FINAL) for _ in range(args.reps)]
    ref_j = jsbsim_samples(4800, T_FINAL)
    x = jsbsim_samples(120, T_FINAL)
    m = min(len(x), len(ref_j))
    err_j = float((np.abs(x[:m] - ref_j[:m]).max(axis=0) / np.abs(ref_j[:m]).max(axis=0)).max())
    rows.append(("peer: JSBSim uav250, 1/120 s, bare run() loop", statistics.median(walls),
                 min(walls), 3600, err_j))
    jsb = statistics.median(walls)
    print("| run | median ms | best ms | model evaluations (JSBSim: steps) | vs JSBSim "
          "(median) | error |")
    print("|---|---:|---:|---:|---:|---:|")
    for label, med, best, n, err in rows:
        print(f"| {label} | {med * 1e3:.2f} | {best * 1e3:.2f} | {n} | {med / jsb:.2f}x | "
              f"{err:.1e} |")
    print("# error: ours max over w, q, theta_w, n_z of max|x - x_ref| / range(x_ref) against "
          "the adaptive run; JSBSim max over w, q of max|x - x_4800Hz| / max|x_4800Hz|")
    if args.safe_kernels:
        cost = safe_kernel_cost(args.reps)
        for i, what in enumerate(("run_scenario defaults, alpha+nz", "simulate rk4 1/800 s")):
            a, b = cost[False][i], cost[True][i]
            print(f"safe kernels (FREEWING_SAFE_KERNELS=1), {what}: best {b * 1e3:.1f} ms vs "
                  f"{a * 1e3:.1f} ms with the intrinsics ({b / a:.2f}x)")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
