"""Per-run overheads of a batched campaign task (docs/performance.md, "Campaigns", "Per-run
overheads"): everything per run that is not the RK4 loop, before and after issue 13's
reductions, measured in the same process.

Run from the repository root::

    PYTHONPATH=src python benchmarks/bench_campaign_overheads.py     # ~1 min on 2 cores

Task: ``CampaignSpec("level", runs=40, seed=99, cases=("none",), dt=1/50, gust_dt=1/800)``,
60 s per run, ``CampaignSetup.rows`` over the 40 items after a warm call on two.

"Before" restores the earlier code paths in this process: the gust record by the dense
compiled filter :func:`freewing.environment.turbulence.dryden_sample_core` and the NumPy
rotation :func:`freewing.simulation.simulate.dryden_ned`, each record in an array of its own,
and the envelope's Mach check through
``ambiance`` (:data:`freewing.validation.MACH_KERNEL_BAND` = 1, which sends every check to
:func:`freewing.validation.mach`). "After" is the code as it is. Each figure is the median
over ``--reps`` interleaved repetitions of the mean over the 40 runs, in CPU ms per run
(:data:`CLOCK`).
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import datetime
import math
import os
import platform
import pstats
import statistics
import time

import numpy as np
from numba import njit

from freewing import validation
from freewing.campaigns import CampaignSetup, CampaignSpec
from freewing.environment.turbulence import (
    Dryden,
    dryden_ned_core,
    dryden_record,
    dryden_sample_core,
)
from freewing.simulation import loop
from freewing.simulation.simulate import dryden_ned, prepare

#: CPU time of this process (user + system, so page faults count): on the shared 2-core
#: machine it moves less with the other jobs' load than the wall time.
CLOCK = time.process_time
SPEC = CampaignSpec("level", runs=40, seed=99, cases=("none",), dt=1 / 50, gust_dt=1 / 800)


def _kernel(s: CampaignSetup):
    """(the campaign's discretised Dryden filter at gust_dt, samples per record)."""
    return (s.turbulence.kernel_arrays(s.spec.gust_dt),
            len(Dryden.sample_times(s.spec.t_final, s.spec.gust_dt)))


def _old_gust_ned(self, seed, psi, out=None):
    """The record as the campaign made it before: sample_times per run, the dense filter, the
    NumPy rotation into a fresh array of its own (``out`` is not used)."""
    k = _kernel(self)[0]
    n = len(Dryden.sample_times(self.spec.t_final, self.spec.gust_dt))
    noise = np.random.default_rng(seed).standard_normal((n, k.Ad.shape[0]))
    return dryden_ned(dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C, noise), psi)


@contextlib.contextmanager
def old_paths():
    """The code paths before the reductions (module docstring)."""
    band, gust = validation.MACH_KERNEL_BAND, CampaignSetup._gust_ned
    validation.MACH_KERNEL_BAND, CampaignSetup._gust_ned = 1.0, _old_gust_ned
    try:
        yield
    finally:
        validation.MACH_KERNEL_BAND, CampaignSetup._gust_ned = band, gust


def per_run(fn, seeds, keep: bool, n: int) -> float:
    """Mean CPU time (ms) of fn(seed, record) over ``seeds``, ``record`` the seed's (n, 3)
    slot of one block allocated per call as CampaignSetup._batch does; with ``keep`` the
    results stay alive until the end, as a task keeps the prepared runs."""
    kept = []
    t0 = CLOCK()
    records = np.empty((len(seeds), n, 3))
    for s, record in zip(seeds, records, strict=True):
        r = fn(s, record)
        if keep:
            kept.append(r)
    return (CLOCK() - t0) / len(seeds) * 1e3


def parts(s: CampaignSetup, reps: int) -> dict[str, tuple[float, float]]:
    """{part: (before ms, after ms)} per run, medians over ``reps``."""
    seeds = [it.seed for it in SPEC.items()]
    k, n = _kernel(s)
    f = s.flights["none", "free"]
    psi, v, h = float(f.x0[5]), float(np.linalg.norm(f.x0[7:10])), -float(f.x0[2])
    noises = {sd: np.random.default_rng(sd).standard_normal((n, 5)) for sd in seeds}
    uvws = {sd: dryden_record(k, noises[sd]) for sd in seeds}

    def ned_core(sd, record):
        dryden_ned_core(uvws[sd], math.cos(psi), math.sin(psi), record)
        return record

    def prep(sd, record):
        gust = s._gust_ned(sd, psi, out=record)
        return prepare(f.model, f.x0, SPEC.t_final, SPEC.dt, f.controllers, f.inputs, gust,
                       None, SPEC.gust_dt, method="rk4")  # fmt: skip

    one = s._gust_ned(seeds[0], psi)

    def prep_only(sd, record):  # the same record for every run: prepare alone
        return prepare(f.model, f.x0, SPEC.t_final, SPEC.dt, f.controllers, f.inputs, one,
                       None, SPEC.gust_dt, method="rk4")  # fmt: skip

    cases = {  # name: (before, after, results kept as in a task)
        "draws: default_rng(seed).standard_normal((n, 5))": (
            lambda sd, _: np.random.default_rng(sd).standard_normal((n, 5)),) * 2 + (False,),
        "filter: dense dryden_sample_core -> dryden_record": (
            lambda sd, _: dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C, noises[sd]),
            lambda sd, _: dryden_record(k, noises[sd]), False),
        "NED record (kept): dryden_ned -> dryden_ned_core into one block": (
            lambda sd, _: dryden_ned(uvws[sd], psi), ned_core, True),
        "Mach check: mach (ambiance) -> check_envelope": (
            lambda sd, _: validation.mach(v, h), lambda sd, _: validation.check_envelope(v, h),
            False),
        "simulate.prepare (one record for all runs)": (prep_only, prep_only, True),
        "gust record + prepare, as in _batch": (prep, prep, True),
    }
    out = {name: ([], []) for name in cases}
    for _ in range(reps):
        for name, (before, after, keep) in cases.items():
            with old_paths():
                out[name][0].append(per_run(before, seeds, keep, n))
            out[name][1].append(per_run(after, seeds, keep, n))
    return {name: (statistics.median(b), statistics.median(a)) for name, (b, a) in out.items()}


@contextlib.contextmanager
def timed_rk4(spent: list):
    """loop.rk4_batch (as the campaign looks it up) timed: its CPU time appended to spent."""
    batch = loop.rk4_batch

    def timed(*args):
        t0 = CLOCK()
        batch(*args)
        spent.append(CLOCK() - t0)

    loop.rk4_batch = timed
    try:
        yield
    finally:
        loop.rk4_batch = batch


@njit(cache=True)
def _numba_normals(rng, out):
    """out filled with rng.standard_normal() draws in C order, by Numba's own implementation
    of NumPy's Generator (not used by freewing: an alternative measured here)."""
    flat = out.reshape(-1)
    for i in range(flat.size):
        flat[i] = rng.standard_normal()


def draw_alternatives(n: int, reps: int) -> dict[str, tuple[float, bool]]:
    """{way to draw the (n, 5) normals of a record: (CPU ms per run, the same numbers as
    rng.standard_normal((n, 5)) for the 40 seeds)}, medians over ``reps``."""
    seeds = [it.seed for it in SPEC.items()]
    buf = np.empty((n, 5))
    _numba_normals(np.random.default_rng(0), buf)  # compile / load
    ways = {
        "rng.standard_normal((n, 5)) (used)": lambda sd: np.random.default_rng(sd)
        .standard_normal((n, 5)),
        "rng.standard_normal(out=one buffer)": lambda sd: np.random.default_rng(sd)
        .standard_normal((n, 5), out=buf),
        "Numba's Generator.standard_normal, compiled loop": lambda sd: (
            _numba_normals(np.random.default_rng(sd), buf), buf)[1],
        "raw PCG64 bits only, bit_generator.random_raw(5 n) (not normals)": lambda sd: np.random
        .default_rng(sd).bit_generator.random_raw(5 * n),
    }
    out = {}
    for name, fn in ways.items():
        same = all(np.array_equal(fn(sd), np.random.default_rng(sd).standard_normal((n, 5)))
                   for sd in seeds) if "raw" not in name else False  # fmt: skip
        times = [per_run(lambda sd, _, fn=fn: fn(sd), seeds, False, n) for _ in range(reps)]
        out[name] = (statistics.median(times), same)
    return out


def rows_time(s: CampaignSetup, reps: int) -> dict[str, tuple[float, float]]:
    """{"rows", "rk4_batch", "rest": (before, after) ms per run}, medians over ``reps``
    interleaved calls of s.rows over the 40 items; rest = rows - rk4_batch of each call."""
    items = SPEC.items()
    got = {"rows": ([], []), "rk4_batch": ([], []), "rest": ([], [])}
    for _ in range(reps):
        for i, paths in enumerate((old_paths, contextlib.nullcontext)):
            spent = []
            with paths(), timed_rk4(spent):
                t0 = CLOCK()
                s.rows(items)
                spent_rows = CLOCK() - t0
            for key, t in (("rows", spent_rows), ("rk4_batch", sum(spent)),
                           ("rest", spent_rows - sum(spent))):  # fmt: skip
                got[key][i].append(t / len(items) * 1e3)
    return {k: (statistics.median(b), statistics.median(a)) for k, (b, a) in got.items()}


#: Parts of the cProfile breakdown: label, the functions counted (cProfile's names).
#: cProfile does not see Generator.standard_normal (a Cython method): the draws are the rest
#: of the gust record (:data:`DRAWS`).
DRAWS = "  draws (the rest of the gust record)"
PROFILED = {
    "CampaignSetup.rows": ("rows",),
    "loop.rk4_batch": ("rk4_batch",),
    "gust record (draws, filter, NED)": ("_gust_ned", "_old_gust_ned"),
    "  filter (dense core / dryden_record)": ("dryden_sample_core", "dryden_record"),
    "  NED (dryden_ned / dryden_ned_core)": ("dryden_ned", "dryden_ned_core"),
    "simulate.prepare": ("prepare",),
    "  validation.check_simulation": ("check_simulation",),
    "np.stack (3 calls)": ("stack",),
    "make_result": ("make_result",),
    "_fill (metrics)": ("_fill",),
}


def profile(s: CampaignSetup) -> dict[str, float]:
    """{label of :data:`PROFILED`: cumulative ms per run} of one cProfile'd s.rows over the
    40 items."""
    pr = cProfile.Profile()
    pr.enable()
    s.rows(SPEC.items())
    pr.disable()
    got = dict.fromkeys(PROFILED, 0.0)
    for (_, _, fn), (_, _, _, cum, _) in pstats.Stats(pr).stats.items():
        for label, names in PROFILED.items():
            if fn in names:
                got[label] += cum / SPEC.runs * 1e3
    labels = list(PROFILED)
    draws = got[labels[2]] - got[labels[3]] - got[labels[4]]
    return {**dict(list(got.items())[:5]), DRAWS: draws, **dict(list(got.items())[5:])}


def speed_of_sound_agreement(points: int = 22001) -> float:
    """Largest relative difference of the speed of sound, compiled ISA kernel against
    ``ambiance``, over ``points`` altitudes of the envelope (what check_envelope relies on)."""
    from ambiance import Atmosphere

    from freewing.environment.atmosphere import isa_core

    h = np.linspace(validation.MIN_ALTITUDE, validation.MAX_ALTITUDE, points)
    a = np.array([isa_core(float(x))[3] for x in h])
    return float(np.max(np.abs(a / Atmosphere(h).speed_of_sound - 1.0)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args(argv)
    load0 = os.getloadavg()
    print(f"# {datetime.datetime.now():%Y-%m-%d %H:%M}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, load average {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    s = CampaignSetup(SPEC)
    s.rows(SPEC.items()[:2])  # warm: compiled kernels, the discretisation
    with old_paths():
        s.rows(SPEC.items()[:2])
    for key, (b, a) in rows_time(s, args.reps).items():
        print(f"CampaignSetup.rows over 40 runs, {key}: {b:.2f} -> {a:.2f} ms per run")
    print("| part | before, ms per run | after, ms per run | ratio |")
    print("|---|---:|---:|---:|")
    for name, (b, a) in parts(s, args.reps).items():
        print(f"| {name} | {b:.3f} | {a:.3f} | {b / a:.1f} |")
    print("| drawing a record's normals (not changed) | CPU ms per run | same numbers |")
    print("|---|---:|---|")
    for name, (t, same) in draw_alternatives(_kernel(s)[1], args.reps).items():
        print(f"| {name} | {t:.3f} | {'yes' if same else 'no'} |")
    print(f"speed of sound, isa_core against ambiance over the envelope's altitudes: largest "
          f"relative difference {speed_of_sound_agreement():.2g}")
    with old_paths():
        pb = profile(s)
    pa = profile(s)
    print("cProfile of one rows call, cumulative wall ms per run (before -> after):")
    for label in pa:
        print(f"  {label}: {pb[label]:.2f} -> {pa[label]:.2f}")
    load1 = os.getloadavg()
    print(f"# load average at the end {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")


if __name__ == "__main__":
    main()
