"""Benchmark of the nonlinear simulation (docs/performance.md, "Nonlinear simulation").

Run from the repository root::

    python benchmarks/bench_simulation.py              # ~1 min
    python benchmarks/bench_simulation.py --reps 3     # quicker, noisier

One scenario: the paper's 30 s zero-g trajectory (sec. IV.B) with the alpha and n_z controllers,
reference aircraft, extra hinge damping x20 (``freewing.scenarios.setup("zero-g")``). Timed,
warm (Numba compiled and cached before timing), median of ``--reps``:

- ``simulate(method="rk4")`` at the default step (1/800 s: agrees with the adaptive reference
  to 1e-6) and at JSBSim's 1/120 s;
- ``simulate(method="adaptive")`` (DOP853, rtol 1e-10, over the compiled right-hand side);
- naive baseline: ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12) over a plain
  Python right-hand side, the public ``FreeWing.evaluate`` plus the controller laws in Python
  (what a user writes without the compiled loop); one run;
- peer: JSBSim (pip package ``jsbsim``) flying its rigid 250 kg UAV for the same 30 s at
  1/120 s, ``/work/shared/bench/jsbsim_speed.py --mode bare`` in a subprocess, as its README
  says (stepping loop only, setup excluded).

Accuracy: max over all states, controls and outputs of max_t |x - x_ref| / max_t |x_ref|
against the adaptive run, on the common time grid (the naive run is sampled on it).
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import re
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import freewing as fw
from freewing.core.rhs import G0, OUTPUTS
from freewing.scenarios import setup
from freewing.simulation import DEFAULT_DT, simulate

JSBSIM_SCRIPT = "/work/shared/bench/jsbsim_speed.py"
T_FINAL = 30.0


def signals(res):
    """(n, k) array of every state, controller state, control and output of a result."""
    cols = [res.states, res.controller_states, *[v[:, None] for v in res.controls.values()],
            *[res.outputs[k][:, None] for k in OUTPUTS]]  # fmt: skip
    return np.hstack(cols)


def max_relative_error(res, ref):
    a, b = signals(res), signals(ref)
    n = min(len(a), len(b))
    scale = np.maximum(np.abs(b[:n]).max(axis=0), 1e-12)
    return float((np.abs(a[:n] - b[:n]).max(axis=0) / scale).max())


def timed(fn, reps):
    """((median, min) wall time in s, last result) of ``reps`` calls."""
    walls = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return (statistics.median(walls), min(walls)), out


def naive_rhs(sc, controllers):
    """The closed loop as a plain Python right-hand side: FreeWing.evaluate + the controller
    laws of :mod:`freewing.control.controllers` written out (no gust)."""
    a, nz = controllers
    model, ac = sc.model, sc.model.aircraft
    lo, hi, rate = a.limits(ac)
    m_lim = nz.limit(ac)
    u = sc.inputs

    def rhs(t, y):
        z = y[14:]
        m_cmd = u.hinge_moment + nz.kp * (nz.nz_ref - z[2]) * G0 + nz.ki * z[3]
        inp = fw.Inputs(elevator=z[1], thrust=u.thrust,
                        hinge_moment=min(max(m_cmd, -m_lim), m_lim))  # fmt: skip
        xdot, out = model.evaluate(y[:14], inp)
        e = a.alpha_ref - out["alpha"]
        d_cmd = u.elevator - (a.kp * e + a.ki * z[0])
        servo = min(max((min(max(d_cmd, lo), hi) - z[1]) / a.servo_tau, -rate), rate)
        return np.concatenate([xdot, [e, servo, (out["n_z"] - z[2]) / nz.sensor_tau,
                                      (nz.nz_ref - z[2]) * G0]])  # fmt: skip

    return rhs


def jsbsim_peer(reps):
    cmd = [sys.executable, JSBSIM_SCRIPT, "--model", "uav250", "--dt", "0.008333333", "--mode",
           "bare", "--tend", f"{T_FINAL:g}", "--reps", str(reps)]  # fmt: skip
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    m = re.search(r"RESULT wall_s median=([\d.]+) min=([\d.]+).*steps=(\d+)", out)
    return (float(m.group(1)), float(m.group(2))), int(m.group(3)), out.splitlines()[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args()
    sc = setup("zero-g")
    ctr = sc.controllers("alpha+nz")

    def run(**kw):
        return simulate(sc.model, sc.x0, T_FINAL, controllers=ctr, inputs=sc.inputs, **kw)

    run(dt=1 / 120)  # compile / load the Numba cache
    run(method="adaptive", dt=1 / 120)
    rows = []
    t_ref, ref = timed(lambda: run(method="adaptive"), max(1, args.reps // 2))
    for label, dt in (("freewing RK4, default step 1/800 s", DEFAULT_DT),
                      ("freewing RK4, JSBSim's step 1/120 s", 1 / 120)):  # fmt: skip
        wall, res = timed(lambda dt=dt: run(dt=dt), args.reps)
        ref_dt = ref if dt == DEFAULT_DT else run(method="adaptive", dt=dt)
        rows.append((label, wall, round(T_FINAL / dt), max_relative_error(res, ref_dt)))
    rows.append(("freewing adaptive (DOP853 rtol 1e-10)", t_ref, None, 0.0))
    rhs = naive_rhs(sc, ctr)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, T_FINAL), np.concatenate([sc.x0, ref.controller_states[0]]),
                    method="DOP853", rtol=1e-10, atol=1e-12, t_eval=ref.time)
    t_naive = (time.perf_counter() - t0,) * 2
    exact = np.hstack([ref.states, ref.controller_states])
    err = float((np.abs(sol.y.T - exact).max(axis=0)
                 / np.maximum(np.abs(exact).max(axis=0), 1e-12)).max())  # fmt: skip
    rows.append(("naive: solve_ivp over FreeWing.evaluate (Python)", t_naive, sol.nfev, err))
    t_jsb, n_jsb, jsb_head = jsbsim_peer(args.reps)
    rows.append(("peer: JSBSim bare loop, rigid UAV, 1/120 s", t_jsb, n_jsb, None))

    print(f"# bench_simulation  {datetime.date.today()}  python {platform.python_version()}  "
          f"{platform.machine()}  cpus={os.cpu_count()}  reps={args.reps}")
    print(f"# command: python benchmarks/bench_simulation.py --reps {args.reps}")
    print(f"# {jsb_head}")
    print("# scenario: zero-g, 30 s, alpha + n_z control, reference aircraft")
    print(f"{'run':50s} {'median ms':>9s} {'min ms':>7s} {'x real':>7s} {'steps':>6s} "
          f"{'us/step':>7s} {'/JSBSim':>7s} {'rel err':>8s}")
    for label, (wall, best), steps, err in rows:
        per = f"{wall / steps * 1e6:7.2f}" if steps else f"{'':7s}"
        print(f"{label:50s} {wall * 1e3:9.1f} {best * 1e3:7.1f} {T_FINAL / wall:7.0f} "
              f"{steps if steps else '':>6} {per} {wall / t_jsb[0]:6.1f}x "
              f"{'' if err is None else f'{err:8.1e}'}")
    print("# steps: RK4 steps (4 model evaluations each); naive: right-hand-side evaluations; "
          "JSBSim: FDM steps")


if __name__ == "__main__":
    main()
