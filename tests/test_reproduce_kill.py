"""kill -9 of ``freewing reproduce`` at random moments over the report folder of another
aircraft (issue 12, failure 4): the folder always holds one complete, consistent run -- the old
aircraft's or the new one's, every file as its manifest lists it -- and the next run removes
what the killed ones left behind.

Quick by design: aircraft B's stage cache is made warm from A's results (the same values, with
a marker appended to every figure and data file, so that each file tells which run wrote it),
so a run of B only reads its cache and writes the report."""

from __future__ import annotations

import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from freewing.config import Aircraft
from freewing.report import publish
from freewing.study.cache import StageCache

MARK = b"\n<!-- B -->\n"


def cli(*args, timeout=2400):  # hang guard: a cold run, about 1 min idle on 2 cores
    return subprocess.run([sys.executable, "-m", "freewing", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)  # fmt: skip


@pytest.fixture(scope="module")
def template(tmp_path_factory):
    """(folder holding aircraft A's report and B's warm cache, B's aircraft file)."""
    root = tmp_path_factory.mktemp("kill")
    out = root / "A"
    p = cli("reproduce", "--out", out)
    assert p.returncode == 0, p.stderr
    b_file = root / "B.toml"
    Aircraft.reference().model_copy(update={"name": "aircraft B"}).to_toml(b_file)
    b = Aircraft.from_toml(b_file)
    a_cache = StageCache(out / ".cache", {})
    entries = {}
    from freewing.study.stages import stages

    manifest = json.loads((out / "results.json").read_text())["meta"]
    a_base = {"aircraft": manifest["aircraft"]["content_hash"],
              "version": manifest["freewing_version"], "source": manifest["source_hash"]}
    a_cache.base = a_base
    for st in stages():
        hit, value = a_cache.load(st.name, st.params)
        assert hit, st.name
        value.figures = {n: {f: blob + MARK for f, blob in fm.items()}
                         for n, fm in value.figures.items()}  # fmt: skip
        value.files = {n: blob + MARK for n, blob in value.files.items()}
        entries[st.name] = (st.params, value)
    # the readings' cached outcomes (freewing.study.readings.run_readings), figures marked
    from freewing.study.readings import READINGS
    from freewing.study.stage import model_of, resolve_options

    a = Aircraft.reference()
    for key in READINGS:
        name = f"reading-{key}"
        hit, value = a_cache.load(name, {"options": model_of(a, resolve_options({})),
                                       "reading": key})
        assert hit, name
        value["figures"] = {n: {f: blob + MARK for f, blob in fm.items()}
                            for n, fm in value["figures"].items()}  # fmt: skip
        entries[name] = ({"options": model_of(b, resolve_options({})), "reading": key}, value)
    b_cache = StageCache(out / ".cache", {**a_base, "aircraft": b.content_hash()})
    for name, (params, value) in entries.items():
        b_cache.store(name, params, value)
    return out, b_file


def consistent(out: Path) -> str:
    """The aircraft name of the one complete run the folder holds (asserting it is one)."""
    doc = publish.verify(out)  # every listed file present with its SHA-256, nothing else
    name = doc["aircraft"]["name"]
    results = json.loads((out / "results.json").read_text())
    assert results["meta"]["aircraft"] == doc["aircraft"]
    assert name in (out / "report.html").read_text()
    files = [p for sub in ("figures", "data") for p in (out / sub).iterdir()]
    assert len(files) >= 20
    b = name == "aircraft B"
    for p in files:
        assert p.read_bytes().endswith(MARK) == b, (p, name)
    return name


def writing_started(out: Path, since_ns: int, before: set) -> bool:
    """True once the run writes: a new staging folder beside ``out``, or a new or temporary
    file in it (a non-atomic writer)."""
    if any(".staging-" in p.name for p in set(out.parent.iterdir()) - before):
        return True
    for sub in ("figures", "data"):
        for p in (out / sub).iterdir():
            try:
                if p.name.endswith(".tmp") or p.stat().st_mtime_ns > since_ns:
                    return True
            except FileNotFoundError:
                return True
    return False


def start(b_file: Path, out: Path):
    """Start reproduce of B over ``out``; (process, monotonic time writing began or None)."""
    since, before = time.time_ns(), set(out.parent.iterdir())
    proc = subprocess.Popen([sys.executable, "-m", "freewing", "reproduce", "--config",
                             str(b_file), "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    while proc.poll() is None:
        if writing_started(out, since, before):
            return proc, time.monotonic()
        time.sleep(0.002)
    return proc, None


def test_kill_9_leaves_one_complete_run(template, tmp_path):
    """Kills at random moments of the writing phase (found by watching the folder) and of the
    run before it."""
    src, b_file = template
    rng = random.Random(int(os.environ.get("FREEWING_KILL_SEED", "9")))
    out = tmp_path / "out"
    shutil.copytree(src, out, copy_function=os.link)  # files are never changed in place
    assert consistent(out) != "aircraft B"
    t0 = time.monotonic()
    proc, began = start(b_file, out)
    proc.wait(timeout=2400)  # hang guard, as cli()
    end = time.monotonic()
    assert proc.returncode == 0 and began is not None
    assert consistent(out) == "aircraft B"
    writing, full = end - began, end - t0
    seen = []
    for i in range(10):
        shutil.rmtree(out)
        shutil.copytree(src, out, copy_function=os.link)
        if i < 7:  # in the writing phase
            proc, began = start(b_file, out)
            time.sleep(rng.uniform(0.0, 1.2 * writing))
        else:  # anywhere
            proc = subprocess.Popen([sys.executable, "-m", "freewing", "reproduce", "--config",
                                     str(b_file), "--out", str(out)],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(rng.uniform(0.0, full))
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
        seen.append(consistent(out))
    assert set(seen) <= {"aircraft B", Aircraft.reference().name}
    p = cli("reproduce", "--config", b_file, "--out", out)  # cleans up after the killed runs
    assert p.returncode == 0, p.stderr
    hits = re.search(r"(\d+) of (\d+) stages from the cache", p.stdout)
    assert hits and hits[1] == hits[2], p.stdout[-300:]  # every stage and reading cached
    assert consistent(out) == "aircraft B"
    assert not [q for q in tmp_path.iterdir() if q.name != "out"]
    assert not list(out.rglob("*.tmp"))
