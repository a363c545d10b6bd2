#!/usr/bin/env python
"""Mutation score of freewing's physics (core/ and analysis/) and of the newer rooms (issue 30:
"newer", "maneuver") with cosmic-ray.

    pip install ".[mutation]"
    python scripts/mutation.py core --sample 120 --seed 18      # or: analysis, newer, maneuver
    python scripts/mutation.py core --sample 0                   # every mutant (hours)
    python scripts/mutation.py listed     # the issue's hand-made mutations: which tests fail
    python scripts/mutation.py core --rerun-survivors   # the last run's survivors, current tests

What it does, per target (``src/freewing/<target>``):

1. copies src/, tests/, pyproject.toml and scripts/mutation_nojit.py into a fresh work folder
   (default /tmp/freewing-mutation/<target>), because cosmic-ray edits the source in place;
2. ``cosmic-ray init`` (every mutant of every operator), then drops the operators that cannot
   make a plausible physics error and only produce type errors on floats (bitwise, shift,
   modulo, floor division: killed at once, they would only inflate the score) and the removal
   of decorators (with the JIT disabled, ``@njit`` does nothing), and keeps a random sample of
   ``--sample`` of the rest (``--seed``);
3. ``cosmic-ray baseline`` (the unmutated tests must pass), then ``cosmic-ray exec``;
4. writes <work>/<target>-report.md: score = killed / (killed + survived), and every
   surviving mutant's diff, for docs/testing.md.

Speed. For core/ the Numba kernels would recompile for every mutant (tens of seconds of CPU
each); the runs set NUMBA_DISABLE_JIT=1 and load the pytest plugin scripts/mutation_nojit.py
(pure-Python meanings of the two intrinsics), so a mutant costs one pytest start plus the
tests in plain Python. analysis/ is plain Python: its runs keep the JIT and a fixed Numba cache
key (FREEWING_NUMBA_CACHE_KEY, see tests/conftest.py), so the kernels compile once.

Not run in CI (see docs/testing.md for the measured duration).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The physics test subset run against each target's mutants (fast, sensitive files first:
#: pytest -x stops at the first failure).
TESTS = {
    "core": ["tests/test_aero_reference.py", "tests/test_equations.py",
             "tests/test_outputs.py", "tests/test_kernels.py", "tests/test_payload_transport.py"],
    "analysis": ["tests/test_modes_naming.py", "tests/test_trim_conditions.py",
                 "tests/test_spectra_conditions.py", "tests/test_flight_characteristics.py",
                 "tests/test_spectra.py"],
    # issue 30: the newer rooms' statistics, weather summary, claims and mission metrics ...
    "newer": ["tests/test_criteria.py", "tests/test_stats_boundaries.py",
              "tests/test_mission_metrics.py", "tests/test_mission_weather.py"],
    # ... and the mission's phase machine (a Numba kernel: run with the JIT off, where one
    # mission costs about 15 s of CPU, so only the phase tests' three missions)
    "maneuver": ["tests/test_mission_phases.py"],
}  # fmt: skip
#: What each target mutates (under src/freewing): a room, or a list of files.
MODULES = {
    "core": ["core"], "analysis": ["analysis"],
    "newer": ["campaigns/stats.py", "campaigns/weather.py", "campaigns/weather_store.py",
              "claims/paper_criteria.py", "claims/concept_criteria.py",
              "scenarios/mission_metrics.py"],
    "maneuver": ["simulation/maneuver.py"],
}  # fmt: skip
#: Targets whose mutants change Numba kernels: run with NUMBA_DISABLE_JIT=1 (module docstring).
NO_JIT = ("core", "maneuver")

#: The hand-made mutations of issue 18 (file, original text, mutated text, what it breaks), each
#: run against the tests of ``LISTED_TESTS`` without -x, so every catching test is listed.
LISTED = [
    ("core/rhs.py", "- qd * r[0] + p * wxr1", "+ qd * r[0] + p * wxr1",
     "payload specific force: -q_dot r_x -> +q_dot r_x (omega_dot x r)"),
    ("aerodynamics/parameters.py", '"deps_dalpha": co.downwash_gradient,',
     '"deps_dalpha": co.downwash_gradient * 0.995,', "downwash gradient -0.5 %"),
    ("core/eom.py", "w_dot = wdot[2] / (1.0 - z[2])", "w_dot = wdot[2] / (1.0 + z[2])",
     "Sherman-Morrison 1 - z -> 1 + z"),
    ("core/aero.py", "k = qSa * deps * delay * dadw", "k = -qSa * deps * delay * dadw",
     "sign of the alpha-dot (F_wdot) term"),
    ("core/aero.py", "vt2 = w + p * ry - q * rx - wt2", "vt2 = w + p * ry + q * rx - wt2",
     "sign of the tail pitch-rate term"),
    ("core/aero.py", "eps = deps * (alpha_w - ap[6] - delay * dadth * x[13])",
     "eps = deps * (alpha_w - ap[6] + delay * dadth * x[13])", "sign of the downwash lag"),
    ("core/eom.py", "c[0] += q * h[2] - r * h[1]", "c[0] += q * h[2] + r * h[1]",
     "omega x (M omega) term, first row"),
    ("core/rhs.py", "a0 = ud + q * w - r_ * v", "a0 = ud - q * w - r_ * v",
     "omega x V term of the specific force"),
]  # fmt: skip
LISTED_TESTS = ["tests/test_aero_reference.py", "tests/test_payload_transport.py",
                "tests/test_equations.py", "tests/test_flight_characteristics.py"]

#: Operators left out (regex on cosmic-ray's operator name), with the reason above.
EXCLUDED_OPERATORS = re.compile(
    r"_(BitAnd|BitOr|BitXor|LShift|RShift|Mod|FloorDiv)$|/RemoveDecorator$|_Invert$")


def _run(cmd, cwd, env, log):
    with open(log, "a") as fh:
        fh.write(f"$ {' '.join(map(str, cmd))}\n")
        fh.flush()
        return subprocess.run(cmd, cwd=cwd, env=env, stdout=fh, stderr=subprocess.STDOUT)


def _prepare(target: str, work: Path) -> Path:
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    for name in ("src", "tests"):
        shutil.copytree(ROOT / name, work / name,
                        ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    shutil.copy(ROOT / "pyproject.toml", work)
    (work / "scripts").mkdir()
    shutil.copy(ROOT / "scripts" / "mutation_nojit.py", work / "scripts")
    return work


def _environment(target: str, work: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(work / "src"), str(work / "scripts")])
    env["FREEWING_NUMBA_CACHE_ROOT"] = str(work / "numba-cache")
    if target in NO_JIT:
        env["NUMBA_DISABLE_JIT"] = "1"
    else:  # no kernels among the mutated files: compile them once for the whole run
        digest = hashlib.sha256()
        for path in sorted((work / "src").rglob("*.py")):
            digest.update(path.read_bytes())
        env["FREEWING_NUMBA_CACHE_KEY"] = "mutation-" + digest.hexdigest()[:16]
        env.pop("NUMBA_DISABLE_JIT", None)
    return env


def _config(target: str, work: Path, timeout: float) -> Path:
    tests = " ".join(TESTS[target])
    plugin = "-p mutation_nojit " if target in NO_JIT else ""
    modules = ", ".join(f'"src/freewing/{m}"' for m in MODULES[target])
    cfg = work / f"{target}.toml"
    cfg.write_text(
        "[cosmic-ray]\n"
        f"module-path = [{modules}]\n"
        f"timeout = {timeout}\n"
        "excluded-modules = []\n"
        f'test-command = "{sys.executable} -m pytest -x -q -p no:cacheprovider {plugin}{tests}"\n'
        "\n[cosmic-ray.distributor]\n"
        'name = "local"\n'
    )
    return cfg


def _select(session: Path, sample: int, seed: int) -> tuple[int, int, int]:
    """Mark excluded operators and the unsampled rest as skipped; (total, eligible, kept)."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(session), WorkDB.Mode.open) as db:
        items = sorted(db.work_items, key=lambda w: w.job_id)
        eligible = [w for w in items
                    if not any(EXCLUDED_OPERATORS.search(m.operator_name) for m in w.mutations)]
        kept = eligible if sample <= 0 or sample >= len(eligible) else random.Random(
            seed).sample(eligible, sample)  # fmt: skip
        keep_ids = {w.job_id for w in kept}
        skipped = WorkResult(worker_outcome=WorkerOutcome.SKIPPED)
        db.set_multiple_results([w.job_id for w in items if w.job_id not in keep_ids], skipped)
    return len(items), len(eligible), len(kept)


def _report(target: str, session: Path, counts, seconds: float, out: Path) -> dict:
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    killed, survived, incompetent = 0, [], 0
    with use_db(str(session), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if result.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            if result.test_outcome == TestOutcome.KILLED:
                killed += 1
            elif result.test_outcome == TestOutcome.SURVIVED:
                m = item.mutations[0]
                survived.append({"job": item.job_id, "module": str(m.module_path),
                                 "line": m.start_pos[0], "operator": m.operator_name,
                                 "diff": result.diff or ""})  # fmt: skip
            else:
                incompetent += 1
    total, eligible, kept = counts
    tested = killed + len(survived)
    summary = {"target": target, "mutants": total, "eligible": eligible, "sampled": kept,
               "killed": killed, "survived": len(survived), "incompetent": incompetent,
               "score": killed / tested if tested else None, "seconds": round(seconds),
               "tests": TESTS[target]}  # fmt: skip
    lines = [f"# Mutation run: src/freewing/{target}", "", "```json",
             json.dumps(summary, indent=1), "```", "", "## Surviving mutants", ""]
    for s in sorted(survived, key=lambda s: (s["module"], s["line"])):
        lines += [f"### {Path(s['module']).name}:{s['line']} {s['operator'].split('/')[-1]} "
                  f"(job {s['job']})", "", "```diff", s["diff"].strip(), "```", ""]
    out.write_text("\n".join(lines))
    (out.with_suffix(".json")).write_text(json.dumps({"summary": summary, "survived": survived},
                                                     indent=1))
    return summary


def run_listed(work_root: Path) -> list[dict]:
    """Apply each of :data:`LISTED` alone to a fresh copy and list the tests that fail."""
    rows = []
    for path, before, after, what in LISTED:
        work = _prepare("listed", work_root / "listed")
        source = work / "src" / "freewing" / path
        text = source.read_text()
        if text.count(before) != 1:
            sys.exit(f"{path}: the text to mutate is not there exactly once: {before!r}")
        source.write_text(text.replace(before, after))
        env = _environment("analysis", work)  # JIT on: the trim tests run as in CI
        env["FREEWING_NUMBA_CACHE_KEY"] = ""  # mutants in kernels: key on the sources
        t0 = time.monotonic()
        proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                               "-rf", *LISTED_TESTS], cwd=work, env=env, capture_output=True,
                              text=True)  # fmt: skip
        failed = sorted({line.split()[1].split("[")[0] for line in proc.stdout.splitlines()
                         if line.startswith("FAILED ")})  # fmt: skip
        rows.append({"mutation": what, "file": path, "failed_tests": failed,
                     "seconds": round(time.monotonic() - t0)})  # fmt: skip
        print(json.dumps(rows[-1]), flush=True)
    (work_root / "listed.json").write_text(json.dumps(rows, indent=1))
    return rows


def rerun_survivors(target: str, work_root: Path) -> dict:
    """Apply each surviving mutant of the last run of ``target`` (its <target>-report.json) to
    a fresh copy of the current tree and run the current test subset: which survivors the tests
    added since then kill. Writes <target>-rerun.json."""
    report = json.loads((work_root / target / f"{target}-report.json").read_text())
    rows = []
    for s in report["survived"]:
        work = _prepare(target, work_root / f"{target}-rerun")
        env = _environment(target, work)
        diff = s["diff"].split("\n", 1)[1] if s["diff"].startswith("---") else s["diff"]
        patched = subprocess.run(["patch", "-p1"], cwd=work, input=diff + "\n", text=True,
                                 capture_output=True)  # fmt: skip
        if patched.returncode:
            sys.exit(f"job {s['job']}: the diff does not apply: {patched.stdout}")
        plugin = ["-p", "mutation_nojit"] if target in NO_JIT else []
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p",
                               "no:cacheprovider", *plugin, "-rf", *TESTS[target]], cwd=work,
                              env=env, capture_output=True, text=True)  # fmt: skip
        failed = [line.split()[1] for line in proc.stdout.splitlines()
                  if line.startswith("FAILED ")]  # fmt: skip
        rows.append({"job": s["job"], "module": s["module"], "line": s["line"],
                     "operator": s["operator"], "killed": proc.returncode != 0,
                     "by": failed[:1]})  # fmt: skip
        print(json.dumps(rows[-1]), flush=True)
    out = {"target": target, "survivors": len(rows),
           "killed_now": sum(r["killed"] for r in rows), "rows": rows}
    (work_root / target / f"{target}-rerun.json").write_text(json.dumps(out, indent=1))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("target", choices=[*MODULES, "all", "listed"],
                    help="listed: the hand-made mutations of issue 18 (LISTED)")
    ap.add_argument("--sample", type=int, default=120,
                    help="mutants per target, drawn at random (0 = all)")
    ap.add_argument("--seed", type=int, default=18)
    ap.add_argument("--timeout", type=float, default=900.0, help="s per mutant")
    ap.add_argument("--work", type=Path, default=Path("/tmp/freewing-mutation"))
    ap.add_argument("--rerun-survivors", action="store_true",
                    help="rerun the last run's survivors against the current tests")
    args = ap.parse_args(argv)
    if args.rerun_survivors:
        for target in ["core", "analysis"] if args.target == "all" else [args.target]:
            print(json.dumps(rerun_survivors(target, args.work)), flush=True)
        return 0
    if args.target == "listed":
        run_listed(args.work)
        return 0
    targets = ["core", "analysis"] if args.target == "all" else [args.target]
    for target in targets:
        work = _prepare(target, args.work / target)
        env = _environment(target, work)
        cfg = _config(target, work, args.timeout)
        session, log = work / f"{target}.sqlite", work / f"{target}.log"
        t0 = time.monotonic()
        if _run(["cosmic-ray", "init", cfg, session], work, env, log).returncode:
            sys.exit(f"cosmic-ray init failed, see {log}")
        counts = _select(session, args.sample, args.seed)
        print(f"{target}: {counts[0]} mutants, {counts[1]} eligible, {counts[2]} to run",
              flush=True)  # fmt: skip
        if _run(["cosmic-ray", "baseline", cfg], work, env, log).returncode:
            sys.exit(f"the unmutated tests fail, see {log}")
        _run(["cosmic-ray", "exec", cfg, session], work, env, log)
        summary = _report(target, session, counts, time.monotonic() - t0,
                          work / f"{target}-report.md")
        print(json.dumps(summary), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
