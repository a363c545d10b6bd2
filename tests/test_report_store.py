"""Issue 24 for the reproduce side: the stage cache under every damage is a miss (the same
value computed again) or a StoreError naming the file, never a followed symlink or a file
outside the folder; ``reproduce --out`` refuses foreign content under the report's names
(a campaign folder, a user's data/mine.txt), keeps the folder's mode, and refuses a .cache
that is a file or a symlink before any work."""

from __future__ import annotations

import json
import os
import shutil
import stat

import numpy as np
import pytest

from freewing.errors import StoreError
from freewing.report import publish
from freewing.report.reproduce import prepare
from freewing.store import sha256
from freewing.study.cache import MANIFEST, StageCache

BASE = {"aircraft": "a", "version": "v", "source": "s"}
VALUE = {"x": 0.1 + 0.2, "arr": np.linspace(0.0, 1.0, 20), "s": "alpha"}


def _same(a, b) -> bool:
    return a.keys() == b.keys() and a["x"] == b["x"] and a["s"] == b["s"] and \
        np.array_equal(a["arr"], b["arr"])


def _damages(folder, victim):
    names = sorted(p.name for p in folder.iterdir() if p.is_file())
    out = []
    for n in names:
        size = (folder / n).stat().st_size
        for pos in sorted({0, size // 2, size - 1}) if size else ():
            def flip(d, n=n, pos=pos):
                b = bytearray((d / n).read_bytes())
                b[pos] ^= 0x10
                (d / n).write_bytes(bytes(b))
            out.append((f"flip {n}@{pos}", flip))
        out += [(f"truncate {n}", lambda d, n=n: (d / n).write_bytes((d / n).read_bytes()[:9])),
                (f"zero {n}", lambda d, n=n: (d / n).write_bytes(b"")),
                (f"folder as {n}", lambda d, n=n: ((d / n).unlink(), (d / n).mkdir())),
                (f"symlink as {n}", lambda d, n=n: ((d / n).unlink(), (d / n).symlink_to(victim))),
                (f"fifo as {n}", lambda d, n=n: ((d / n).unlink(), os.mkfifo(d / n))),
                (f"delete {n}", lambda d, n=n: (d / n).unlink())]  # fmt: skip

    def traversing(d):
        doc = json.loads((d / MANIFEST).read_text())
        data = victim.read_bytes()
        doc["entries"]["../victim.txt"] = {"sha256": sha256(data), "bytes": len(data)}
        (d / MANIFEST).write_text(json.dumps(doc))

    return out + [("traversing name", traversing)]


def test_every_damage_of_the_cache_is_a_miss_or_a_named_error(tmp_path):
    good = tmp_path / "good"
    StageCache(good, BASE).store("trim", {"v": 1}, VALUE)
    victim = tmp_path / "victim.txt"
    outcomes = {"hit": 0, "miss": 0, "refused": 0}
    for i, (what, damage) in enumerate(_damages(good, victim)):
        victim.write_text("mine\n")
        copy = tmp_path / f"d{i}"
        shutil.copytree(good, copy, symlinks=True)
        damage(copy)
        cache = StageCache(copy, BASE)
        assert all(p.parent == copy for p in cache.files()), what
        try:
            value, hit = cache.get("trim", {"v": 1}, lambda: VALUE)
        except StoreError as exc:
            assert exc.remedy and str(copy) in str(exc), (what, str(exc))
            outcomes["refused"] += 1
        else:
            assert _same(value, VALUE), what
            outcomes["hit" if hit else "miss"] += 1
        assert victim.read_text() == "mine\n", what
        shutil.rmtree(copy)
    assert all(outcomes.values()), outcomes


def test_reproduce_out_refuses_foreign_content_and_keeps_the_mode(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    campaign = tmp_path / "mc"
    campaign.mkdir()
    (campaign / "manifest.json").write_text(json.dumps({"format": 3, "kind": "montecarlo"}))
    with pytest.raises(StoreError, match="no report manifest"):
        prepare(None, campaign)
    assert json.loads((campaign / "manifest.json").read_text())["kind"] == "montecarlo"

    out = tmp_path / "r"
    out.mkdir(mode=0o700)
    os.chmod(out, 0o700)
    meta = {"source_hash": "s", "aircraft": {"name": "A"}}
    publish.publish(out, {"report.html": b"A", "data/x.csv": b"1"}, meta)
    assert stat.S_IMODE(out.stat().st_mode) == 0o700
    (out / "data" / "mine.txt").write_text("my notes")
    with pytest.raises(StoreError, match=r"mine\.txt.*not written by a report run"):
        prepare(None, out)
    assert (out / "data" / "mine.txt").read_text() == "my notes"
    (out / "data" / "mine.txt").unlink()
    prepare(None, out)  # the report's own folder is accepted


@pytest.mark.parametrize("kind", ["file", "symlink"])
def test_a_cache_that_is_not_a_folder_is_refused_before_work(kind, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "r"
    out.mkdir()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    if kind == "file":
        (out / ".cache").write_text("x")
    else:
        (out / ".cache").symlink_to(elsewhere)
    with pytest.raises(StoreError, match=r"\.cache"):
        prepare(None, out)
    assert not list(elsewhere.iterdir())




def test_a_full_disk_while_publishing_keeps_the_old_set(tmp_path, monkeypatch):
    out = tmp_path / "r"
    meta = {"source_hash": "s"}
    publish.publish(out, {"report.html": b"A"}, meta)
    real = type(out).write_bytes

    def full(self, data):
        if "staging" in str(self):
            raise OSError(28, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(type(out), "write_bytes", full)
    with pytest.raises(StoreError, match="free some space"):
        publish.publish(out, {"report.html": b"B"}, meta)
    monkeypatch.undo()
    assert (out / "report.html").read_bytes() == b"A"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]
