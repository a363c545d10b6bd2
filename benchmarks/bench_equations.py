"""Benchmark of the free-wing equations of motion (docs/performance.md, "Equations of motion").

Run from the repository root::

    python benchmarks/bench_equations.py            # full run, ~1-2 min
    python benchmarks/bench_equations.py --calls 200000 --repeat 3   # quicker, noisier

Prints one table. Every figure has its baseline measured in the same run:

- compiled kernels (:func:`freewing.core.eom.state_derivative`, mechanics only,
  :func:`freewing.core.rhs.free_wing_rhs`, the full model with aerodynamics, and
  :func:`freewing.core.rhs.free_wing_outputs`, that plus the outputs, and
  :func:`freewing.core.rhs.free_wing_rhs_unsteady`, the unsteady aerodynamic reading with its
  20 lag states) timed inside a Numba
  loop of ``--calls`` evaluations over 64 different states (no Python call overhead, nothing
  loop-invariant to hoist), ns per evaluation, best of ``--repeat``; the same kernels called one
  at a time from Python, and ``FreeWing.derivatives``;
- baseline: ``sympy.lambdify(..., modules="numpy")`` of the same mechanics-only right-hand side
  from :func:`freewing.equations.derivation.derive` (M(theta_w), the gyroscopic vector c, the
  gravity vector G n_f and the kinematics B^T omega, with the reference aircraft's parameter
  values substituted) and ``numpy.linalg.solve``; checked against the compiled kernel to 1e-9
  before timing;
- cold derivation + code generation (``generate_source()``) in a fresh interpreter;
- Numba compile time of the kernels with an empty cache (``NUMBA_CACHE_DIR`` = a new temporary
  directory) and the first-call time with that cache filled, as CPU time of a fresh
  interpreter (compilation is single-threaded; wall time on a shared machine is noisier);
- ``import freewing`` and ``import freewing; FreeWing(Aircraft.reference())`` wall times in
  fresh interpreters against ``python -c pass``.

The environment is used as it is (``OPENBLAS_CORETYPE``, if set, is printed and left alone).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import timeit

import numba
import numpy as np
import sympy as sp
from machine import cpu_model
from numba import njit

import freewing as fw
from freewing.core import eom, rhs
from freewing.core.aero import CTRL_AILERON, CTRL_RUDDER, N_DIAG

N_STATES = 64  # distinct states cycled through in the compiled loops
AGREEMENT_TOL = 1e-9


def flight_states(rng, n):
    """n states near level flight of the reference aircraft (150 m/s, 1000 m), small
    perturbations in every component."""
    X = np.empty((n, 14))
    X[:, 0:2] = rng.normal(size=(n, 2)) * 100.0
    X[:, 2] = -1000.0 + rng.normal(size=n) * 50.0
    X[:, 3:6] = rng.normal(size=(n, 3)) * 0.1
    X[:, 6] = 0.03 + rng.normal(size=n) * 0.03
    X[:, 7] = 150.0 + rng.normal(size=n) * 5.0
    X[:, 8:10] = rng.normal(size=(n, 2)) * 3.0
    X[:, 10:14] = rng.normal(size=(n, 4)) * 0.1
    return X


# The timed loops: n evaluations over the rows of X, flags passed at run time (as a simulation
# loop does; literal constants would let Numba specialise the kernels on them).
@njit
def _loop_state_derivative(n, X, F, F_wdot, MC, GC, locked, xdot):
    acc = 0.0
    for i in range(n):
        eom.state_derivative(X[i % X.shape[0]], F, F_wdot, MC, GC, locked, xdot)
        acc += xdot[13]
    return acc


@njit
def _loop_free_wing_rhs(n, X, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on, locked,
                        thrust_law, xdot, diag):
    acc = 0.0
    for i in range(n):
        rhs.free_wing_rhs(X[i % X.shape[0]], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
                          aero_on, locked, thrust_law, xdot, diag)
        acc += xdot[13]
    return acc


@njit
def _loop_free_wing_rhs_unsteady(n, X, L, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
                                 aero_on, locked, thrust_law, xdot, lag_dot, lag_ss, diag):
    acc = 0.0
    for i in range(n):
        k = i % X.shape[0]
        rhs.free_wing_rhs_unsteady(X[k], L[k], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
                                   aero_on, locked, thrust_law, xdot, lag_dot, lag_ss, diag)
        acc += xdot[13] + lag_dot[0]
    return acc


@njit
def _loop_free_wing_outputs(n, X, ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping, aero_on,
                            locked, thrust_law, payload, g, xdot, diag, out):
    acc = 0.0
    for i in range(n):
        rhs.free_wing_outputs(X[i % X.shape[0]], ctrl, MC, GC, JRC, JLC, RRC, RLC, ap, damping,
                              aero_on, locked, thrust_law, payload, g, xdot, diag, out)
        acc += xdot[13]
    return acc


def best_ns_per_call(fn, n, repeat):
    """Best wall time and best thread CPU time per call (ns) of fn(n), which runs n evaluations,
    over ``repeat`` runs (the CPU time leaves out time the thread was descheduled, which on a
    shared machine is the larger part of the noise)."""
    fn(1000)  # compile and warm up
    wall = cpu = np.inf
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn(n)
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, time.thread_time() - c0)
    return wall / n * 1e9, cpu / n * 1e9


def best_us_per_python_call(stmt, number, repeat):
    """Best time per call (us) of a zero-argument callable, timeit style."""
    stmt()
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number * 1e6


class LambdifyBaseline:
    """The mechanics-only right-hand side from plain ``sympy.lambdify`` (NumPy) of the derived
    expressions with the configuration's parameter values substituted."""

    def __init__(self, mp, cse=False):
        from freewing.equations.derivation import derive

        d = derive()
        values = {sym: sp.Float(float(v)) for sym, v in zip(d.params, mp, strict=True)}
        phi, theta, psi, theta_w = d.q[3], d.q[4], d.q[5], d.q[6]
        omega = list(d.omega)
        kin = d.B.T * sp.Matrix(omega)  # qdot = B^T omega (Eq. 16)

        def lam(args, expr):
            return sp.lambdify(args, expr.xreplace(values), modules="numpy", cse=cse)

        self._M = lam([theta_w], d.mass_matrix)
        self._c = lam([theta_w, *omega], d.bias)
        self._g = lam([phi, theta, theta_w], d.gravity)
        self._qdot = lam([phi, theta, psi, *omega], kin)

    def __call__(self, x, F):
        xs = x.tolist()
        om = xs[7:14]
        M = self._M(xs[6])
        c = self._c(xs[6], *om).ravel()
        Fg = self._g(xs[3], xs[4], xs[6]).ravel()
        omega_dot = np.linalg.solve(M, F + Fg - c)
        qdot = self._qdot(xs[3], xs[4], xs[5], *om).ravel()
        return np.concatenate([qdot, omega_dot])


def run_python(code, env=None):
    """Run ``python -c code`` in a fresh interpreter; (wall time s, stdout)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          check=True)  # fmt: skip
    return time.perf_counter() - t0, proc.stdout


_COMPILE_SCRIPT = """
import json, time
clock = time.process_time  # CPU time: compilation is single-threaded, and this is less noisy
t0 = clock()
import numpy as np
import freewing as fw
from freewing.core import eom, rhs
from freewing.core.aero import N_CTRL, N_DIAG
t1 = clock()
model = fw.FreeWing(fw.Aircraft.reference())
t2 = clock()
x = np.zeros(14); x[2] = -1000.0; x[7] = 150.0
model.derivatives(x)
t3 = clock()
a = model.arrays
rhs.free_wing_rhs(x, np.zeros(N_CTRL), *a.rhs_args(), 0.0, True, False, 0, np.empty(14),
                  np.zeros(N_DIAG))
eom.state_derivative(x, np.zeros(7), np.zeros(7), a.MC, a.GC, False, np.empty(14))
t4 = clock()
print(json.dumps({"import": t1 - t0, "coefficients": t2 - t1, "derivatives": t3 - t2,
                  "kernels": t4 - t3, "total": t4 - t1}))
"""

_CODEGEN_SCRIPT = """
import json, time
t0 = time.perf_counter()
from freewing.equations.codegen import generate_source
from freewing.equations.derivation import derive
t1 = time.perf_counter()
d = derive()
t2 = time.perf_counter()
generate_source(d)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "derive": t2 - t1, "generate": t3 - t2}))
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=1_000_000,
                    help="evaluations per timed compiled loop (default 1e6)")
    ap.add_argument("--repeat", type=int, default=5, help="repetitions, best taken (default 5)")
    args = ap.parse_args(argv)
    n, rep = args.calls, args.repeat
    rows = []

    def row(what, value, unit, baseline=""):
        rows.append((what, value, unit, baseline))
        print(f"  {what:<62} {value:>9} {unit:<3} {baseline}", flush=True)

    print(f"freewing {fw.__version__} equations-of-motion benchmark, "
          f"{datetime.datetime.now().isoformat(timespec='minutes')}")
    print(f"CPU: {cpu_model()} ({os.cpu_count()} logical CPUs), {platform.platform()}")
    print(f"Python {platform.python_version()}, numba {numba.__version__}, "
          f"numpy {np.__version__}, sympy {sp.__version__}")
    print(f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')} "
          "(left as found)")
    print(f"command: python benchmarks/bench_equations.py --calls {n} --repeat {rep}\n")

    model = fw.FreeWing(fw.Aircraft.reference())
    a = model.arrays
    rng = np.random.default_rng(2024)
    X = flight_states(rng, N_STATES)
    F = rng.normal(size=7) * np.array([500, 500, 500, 100, 100, 100, 10])
    F_wdot = np.zeros(7)
    # (elevator, thrust, hinge moment, wing gust, tail gust, aileron, rudder): freewing.core.aero
    ctrl = np.array([-0.02, 900.0, 0.0, 0.5, -0.3, 0.2, 0.5, -0.3, 0.2, 0.0, 0.0])
    xdot = np.empty(14)
    diag = np.zeros(N_DIAG)

    # -- baseline agreement first: no timing of a wrong baseline
    base = LambdifyBaseline(a.mp)
    base_cse = LambdifyBaseline(a.mp, cse=True)
    err = err_cse = 0.0
    for x in X[:8]:  # relative to max(|value|, 1)
        eom.state_derivative(x, F, F_wdot, a.MC, a.GC, False, xdot)
        ref = base(x, F)
        err = max(err, float(np.max(np.abs(xdot - ref) / np.maximum(np.abs(ref), 1.0))))
        err_cse = max(err_cse, float(np.max(np.abs(base_cse(x, F) - ref)
                                            / np.maximum(np.abs(ref), 1.0))))  # fmt: skip
    if not (err <= AGREEMENT_TOL and err_cse <= AGREEMENT_TOL):
        sys.exit(f"compiled and lambdify right-hand sides disagree: {err:.2e}, {err_cse:.2e}")
    x0 = X[0]

    print(f"Per evaluation (compiled: Numba loop of {n:.0e} calls, best of {rep}):")
    t_sd, c_sd = best_ns_per_call(
        lambda k: _loop_state_derivative(k, X, F, F_wdot, a.MC, a.GC, model.locked, xdot), n, rep)
    t_rhs, c_rhs = best_ns_per_call(
        lambda k: _loop_free_wing_rhs(k, X, ctrl, *a.rhs_args(), model.damping,
                                      model.aerodynamics, model.locked, 0, xdot, diag),
        n, rep)  # fmt: skip
    # lateral-directional terms: the states already have sideslip and rates; with aileron and
    # rudder deflected the two aileron strips are evaluated as well
    ctrl_lat = ctrl.copy()
    ctrl_lat[[CTRL_AILERON, CTRL_RUDDER]] = 0.02, 0.01
    t_lat, c_lat = best_ns_per_call(
        lambda k: _loop_free_wing_rhs(k, X, ctrl_lat, *a.rhs_args(), model.damping,
                                      model.aerodynamics, model.locked, 0, xdot, diag),
        n, rep)  # fmt: skip
    outputs = np.empty(rhs.N_OUT)
    t_out, c_out = best_ns_per_call(
        lambda k: _loop_free_wing_outputs(k, X, ctrl, *a.rhs_args(), model.damping,
                                          model.aerodynamics, model.locked, 0, model.payload,
                                          model.g, xdot, diag, outputs),
        n, rep)  # fmt: skip
    # the unsteady aerodynamic reading (issue 25): 20 lag states, each state's lags near
    # their steady values, gusts at wing and tail
    unsteady = fw.FreeWing(fw.Aircraft.reference(), aero_model="unsteady")
    inputs = fw.Inputs(elevator=ctrl[0], thrust=ctrl[1], gust=tuple(ctrl[3:6]),
                       gust_tail=tuple(ctrl[6:9]))  # fmt: skip
    L = np.array([unsteady.with_steady_lags(x, inputs)[14:] for x in X])
    L += rng.normal(size=L.shape) * 0.002
    lag_dot, lag_ss = np.empty(L.shape[1]), np.empty(L.shape[1])
    t_us, c_us = best_ns_per_call(
        lambda k: _loop_free_wing_rhs_unsteady(k, X, L, ctrl, *a.rhs_args(), model.damping,
                                               True, False, 0, xdot, lag_dot, lag_ss, diag),
        n, rep)  # fmt: skip
    n_py = max(2000, n // 50)
    t_base = best_us_per_python_call(lambda: base(x0, F), n_py // 10, rep)
    t_base_cse = best_us_per_python_call(lambda: base_cse(x0, F), n_py // 10, rep)
    row("state_derivative (mechanics only), compiled loop", f"{t_sd:.0f}", "ns",
        f"CPU {c_sd:.0f} ns; target <= 1000 ns; lambdify {t_base / t_sd * 1e3:.0f}x slower")
    row("free_wing_rhs (full model, aerodynamics), compiled loop", f"{t_rhs:.0f}", "ns",
        f"CPU {c_rhs:.0f} ns; target <= 1000 ns")
    row("free_wing_rhs with aileron and rudder deflected, compiled loop", f"{t_lat:.0f}", "ns",
        f"CPU {c_lat:.0f} ns; target <= 1000 ns; {t_lat / t_rhs:.2f}x the row above")
    row("free_wing_rhs_unsteady (unsteady aerodynamics, 20 lag states)", f"{t_us:.0f}", "ns",
        f"CPU {c_us:.0f} ns; target <= 1200 ns; {t_us / t_rhs:.2f}x free_wing_rhs")
    row("free_wing_outputs (rhs + outputs: the simulation loop's call)", f"{t_out:.0f}", "ns",
        f"CPU {c_out:.0f} ns")
    row("baseline: sympy.lambdify + numpy.linalg.solve (mechanics)", f"{t_base:.1f}", "us",
        f"agrees to {err:.1e} (tol {AGREEMENT_TOL:.0e})")
    row("baseline: the same with lambdify(cse=True)", f"{t_base_cse:.1f}", "us",
        f"{t_base_cse * 1e3 / t_sd:.0f}x slower than state_derivative")
    print("  (state_derivative with F_wdot = 0, like the baseline: one solve; free_wing_rhs has "
          "the tail's\n   downwash-lag term F_wdot != 0, a second solve, and gusts at wing and "
          "tail)")

    args_rhs = (x0, ctrl, *a.rhs_args(), model.damping, True, False, 0, xdot, diag)
    t_py_sd = best_us_per_python_call(
        lambda: eom.state_derivative(x0, F, F_wdot, a.MC, a.GC, False, xdot), n_py, rep)
    t_py_rhs = best_us_per_python_call(lambda: rhs.free_wing_rhs(*args_rhs), n_py, rep)
    t_py_model = best_us_per_python_call(lambda: model.derivatives(x0), n_py // 4, rep)
    print("Called one at a time from Python (context):")
    row("state_derivative from Python (Numba dispatch)", f"{t_py_sd:.2f}", "us")
    row("free_wing_rhs from Python (Numba dispatch)", f"{t_py_rhs:.2f}", "us")
    row("FreeWing.derivatives (array set-up + outputs)", f"{t_py_model:.1f}", "us",
        f"= {t_py_model * 1e3 / t_rhs:.0f}x the compiled free_wing_rhs")

    print("Set-up costs (fresh interpreters):")
    wall, out = run_python(_CODEGEN_SCRIPT)
    cg = json.loads(out)
    row("cold derive() + generate_source(), wall", f"{wall:.2f}", "s",
        f"derive {cg['derive']:.2f} s, generate {cg['generate']:.2f} s, "
        f"imports {cg['import']:.2f} s")
    with tempfile.TemporaryDirectory(prefix="freewing-numba-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        _, out = run_python(_COMPILE_SCRIPT, env)
        cold = json.loads(out)
        _, out = run_python(_COMPILE_SCRIPT, env)
        warm = json.loads(out)
    row("Numba compile (CPU), empty cache: FreeWing(ac) + first calls", f"{cold['total']:.2f}",
        "s",
        f"coefficients {cold['coefficients']:.2f} s, derivatives {cold['derivatives']:.2f} s, "
        f"other kernels {cold['kernels']:.2f} s")
    row("  the same with the cache filled (warm first calls, CPU)", f"{warm['total']:.3f}", "s",
        f"= {cold['total'] / warm['total']:.0f}x faster than cold")
    t_pass = min(run_python("pass")[0] for _ in range(rep))
    t_imp = min(run_python("import freewing")[0] for _ in range(rep))
    t_model = min(run_python(
        "import freewing; freewing.FreeWing(freewing.Aircraft.reference())")[0]
        for _ in range(rep))  # fmt: skip
    row(f"python -c 'import freewing', wall, best of {rep}", f"{t_imp:.3f}", "s",
        f"target < 1 s; python -c pass {t_pass:.3f} s")
    row("python -c 'import freewing; FreeWing(Aircraft.reference())'", f"{t_model:.3f}", "s",
        f"python -c pass {t_pass:.3f} s")
    return rows


if __name__ == "__main__":
    main()
