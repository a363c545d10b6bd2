"""Stored results that cannot lie and files that cannot run code (issue 12): every byte flip of
every stored artifact is detected (a cache miss that recomputes, or an error naming the file);
a pickle placed where a cache or store is read never executes; a report folder is replaced in
one step; stale temporaries of killed runs are removed."""

from __future__ import annotations

import json
import math
import os
import pickle
import random
import shutil
from pathlib import Path

import numpy as np
import pytest

from freewing.campaigns import CampaignSpec, load_rows, run_campaign
from freewing.campaigns.storage import MANIFEST, SEEDS, read_manifest, seal
from freewing.errors import FreewingError
from freewing.report import publish
from freewing.study.cache import StageCache
from freewing.study.stage import StageResult

BASE = {"aircraft": "a", "version": "v", "source": "s"}


def flip(path: Path, pos: int, rng: random.Random) -> bytes:
    """XOR the byte at ``pos`` with a random non-zero mask; the original bytes."""
    data = path.read_bytes()
    b = bytearray(data)
    b[pos] ^= rng.randrange(1, 256)
    path.write_bytes(bytes(b))
    return data


def positions(n: int, rng: random.Random, count: int = 48) -> list[int]:
    """Both ends, the middle and random positions of an n-byte file."""
    fixed = [0, 1, n // 2, n - 2, n - 1]
    return sorted({p for p in fixed + [rng.randrange(n) for _ in range(count)] if 0 <= p < n})


def stage_value():
    """A stage result with every kind of leaf a stage stores."""
    return StageResult(
        {"x": 0.1 + 0.2, "nan": math.nan, "inf": -math.inf, "n": 7, "s": "α", "none": None,
         "t": (1.0, 2.0), "list": [1, 2.5], "arr": np.linspace(0.0, 1.0, 50),
         "np": np.float64(3.25), "nested": {"a": {"b": [np.int64(4)]}}},
        {"fig": {"png": bytes(range(256)) * 4, "svg": b"<?xml?>"}},
        {"d.csv": b"t,x\n0,1\n"},
    )  # fmt: skip


def same(a, b) -> bool:
    if isinstance(a, StageResult):
        return same(a.data, b.data) and a.figures == b.figures and a.files == b.files
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple):
        return type(a) is type(b) and len(a) == len(b) and all(map(same, a, b))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    return type(a) is type(b) and a == b


# --- the reproduce cache ------------------------------------------------------------------------


def test_cache_round_trip_is_exact(tmp_path):
    cache = StageCache(tmp_path, BASE)
    value = stage_value()
    cache.store("trim", {"V": 150.0}, value)
    hit, back = StageCache(tmp_path, BASE).load("trim", {"V": 150.0})
    assert hit and same(value, back)


@pytest.mark.parametrize("target", ["entry", "manifest"])
def test_every_flipped_byte_of_the_cache_is_a_miss(tmp_path, target):
    """Flip one byte at many positions of an entry or of the manifest: the next get recomputes
    (or, for a manifest byte that leaves it meaning the same, returns the identical value);
    never a changed number."""
    rng = random.Random(12)
    cache = StageCache(tmp_path, BASE)
    value = stage_value()
    entry = cache.store("trim", {}, value)
    path = entry if target == "entry" else tmp_path / "manifest.json"
    n = path.stat().st_size
    misses = 0
    for pos in positions(n, rng):
        original = flip(path, pos, rng)
        got, hit = cache.get("trim", {}, lambda: "recomputed")
        if hit:
            assert same(value, got), pos
        else:
            assert got == "recomputed"
            misses += 1
        entry = cache.store("trim", {}, value)  # put the good entry back for the next flip
        path = entry if target == "entry" else tmp_path / "manifest.json"
        if path.read_bytes() != original:
            path.write_bytes(original)
    if target == "entry":
        assert misses == len(positions(n, random.Random(12)))


def test_a_pickle_in_the_cache_never_runs(tmp_path):
    """A crafted pickle as an entry -- under its .npz name and listed in a forged manifest with
    its true SHA-256, or under the old .pkl name -- is never unpickled: a miss, no code run."""
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (Path.touch, (marker,))

    blob = pickle.dumps(Evil())
    cache = StageCache(tmp_path / "c", BASE)
    entry = cache.store("trim", {}, {"x": 1})
    entry.write_bytes(blob)
    doc = json.loads((entry.parent / "manifest.json").read_text())
    import hashlib

    doc["entries"][entry.name] = {"sha256": hashlib.sha256(blob).hexdigest(), "bytes": len(blob)}
    (entry.parent / "manifest.json").write_text(json.dumps(doc))
    legacy = entry.with_suffix(".pkl")
    legacy.write_bytes(blob)
    assert cache.get("trim", {}, lambda: "recomputed") == ("recomputed", False)
    # an .npz holding an object array (a pickle inside the archive) is refused too
    np.savez(entry, doc=np.frombuffer(b'{"format": 2, "value": 1}', np.uint8),
             a0=np.array([Evil()], dtype=object))  # fmt: skip
    data = entry.read_bytes()
    doc = json.loads((entry.parent / "manifest.json").read_text())
    doc["entries"][entry.name] = {"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data)}
    (entry.parent / "manifest.json").write_text(json.dumps(doc))
    assert cache.get("trim", {}, lambda: "again") == ("again", False)
    assert not marker.exists()
    assert not legacy.exists()  # store() removed the foreign file unread


# --- campaign folders ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A small finished campaign folder (two chunks) and its spec."""
    spec = CampaignSpec("zero-g", runs=3, seed=7, cases=("none",), t_final=1.0, dt=1 / 200)
    folder = tmp_path_factory.mktemp("mc") / "K"
    run_campaign(spec.replace(runs=2), folder, engine="serial", figures=False)
    run_campaign(spec, folder, engine="serial", figures=False)
    return spec, folder


def copy_of(folder: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "copy"
    shutil.copytree(folder, dst)
    return dst


def test_campaign_artifacts_are_listed_with_checksums(campaign):
    spec, folder = campaign
    doc = read_manifest(folder)
    chunks = sorted(p.name for p in folder.glob("runs-*.parquet"))
    assert len(chunks) == 2 and set(doc["files"]) == {SEEDS, *chunks}
    import pyarrow.parquet as pq

    meta = pq.ParquetFile(folder / chunks[0]).metadata
    assert meta.num_rows >= 1
    rows = load_rows(folder)
    assert list(rows["seed"]) == spec.seeds()


@pytest.mark.parametrize("which", ["chunk", "seeds", "manifest"])
def test_every_flipped_byte_of_a_campaign_is_an_error_naming_the_file(campaign, tmp_path,
                                                                         which):  # fmt: skip
    """A flipped byte anywhere in a chunk, the seeds or the manifest: reading the rows (and
    continuing the campaign) raises FreewingError naming that file; no number is ever read."""
    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    name = {"chunk": sorted(p.name for p in folder.glob("runs-*.parquet"))[0], "seeds": SEEDS,
            "manifest": MANIFEST}[which]  # fmt: skip
    path = folder / name
    rng = random.Random(3)
    n = path.stat().st_size
    plist = positions(n, rng, 40) + ([3000] if n > 3000 else [])
    for pos in plist:
        original = flip(path, pos, rng)
        with pytest.raises(FreewingError, match=name.replace(".", r"\.")) as exc:
            load_rows(folder)
        assert "\n" not in str(exc.value)
        if pos == plist[0]:
            with pytest.raises(FreewingError, match=name.replace(".", r"\.")):
                run_campaign(spec, folder, engine="serial", figures=False)
        path.write_bytes(original)
    assert len(load_rows(folder)) == 3


def test_a_damaged_chunk_can_be_deleted_and_flown_again(campaign, tmp_path):
    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    ref = load_rows(folder)
    chunk = sorted(folder.glob("runs-*.parquet"))[-1]
    flip(chunk, 100, random.Random(0))
    with pytest.raises(FreewingError, match="delete that file"):
        load_rows(folder)
    chunk.unlink()
    res = run_campaign(spec, folder, engine="serial", figures=False)
    assert res.complete and res.computed == 1
    assert res.rows.drop(columns=["wall_s", "worker"]).equals(ref.drop(columns=["wall_s",
                                                                               "worker"]))


def test_a_pickle_or_foreign_file_in_a_campaign_never_runs(campaign, tmp_path):
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (Path.touch, (marker,))

    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    blob = pickle.dumps(Evil())
    chunk = sorted(folder.glob("runs-*.parquet"))[0]
    chunk.write_bytes(blob)
    doc = json.loads((folder / MANIFEST).read_text())
    import hashlib

    doc["files"][chunk.name] = {"sha256": hashlib.sha256(blob).hexdigest(), "bytes": len(blob)}
    (folder / MANIFEST).write_text(json.dumps(seal(doc)))  # a forged, resealed manifest
    with pytest.raises(FreewingError, match="unreadable Parquet"):
        load_rows(folder)
    (folder / "runs-0000000000000-00001.parquet").write_bytes(blob)  # not listed
    with pytest.raises(FreewingError, match="not listed"):
        run_campaign(spec, folder, engine="serial")
    assert not marker.exists()


def test_rows_with_other_seeds_are_refused(campaign, tmp_path):
    """Rows whose seed is not the campaign's seed of that run (a chunk of another campaign,
    its manifest forged to list it) are an error naming the chunk."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from freewing.campaigns.chunk_store import parquet_bytes as _parquet_bytes

    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    chunk = sorted(folder.glob("runs-*.parquet"))[0]
    t = pq.read_table(chunk)
    seeds = t.column("seed").to_numpy().copy()
    seeds[0] += 1
    data = _parquet_bytes(t.set_column(t.schema.get_field_index("seed"), "seed",
                                       pa.array(seeds, pa.uint64())))  # fmt: skip
    chunk.write_bytes(data)
    doc = json.loads((folder / MANIFEST).read_text())
    import hashlib

    doc["files"][chunk.name] = {"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data)}
    (folder / MANIFEST).write_text(json.dumps(seal(doc)))
    with pytest.raises(FreewingError, match=rf"{chunk.name}: run 0 has seed"):
        load_rows(folder)


def test_no_manifest_no_append(campaign, tmp_path):
    """Issue 12, failure 2: with manifest.json deleted, a campaign of another seed is refused
    (it used to take in the seed-7 rows and report them as seed 8)."""
    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    (folder / MANIFEST).unlink()
    with pytest.raises(FreewingError, match="no manifest.json"):
        run_campaign(spec.replace(seed=8), folder, engine="serial")
    with pytest.raises(FreewingError, match="without manifest.json"):
        load_rows(folder)


def test_corrupt_manifest_names_the_file(campaign, tmp_path):
    """Issue 12, failure 11: a corrupt manifest gave a JSONDecodeError naming no file."""
    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    (folder / MANIFEST).write_text('{"format": 2, "runs": ')
    with pytest.raises(FreewingError, match=r"manifest\.json: damaged \(not valid JSON"):
        run_campaign(spec, folder, engine="serial")


def test_a_chunk_listed_but_never_renamed_is_flown_again(campaign, tmp_path):
    """A writer killed between listing a chunk and renaming it into place: the next run drops
    the listing and flies those runs again."""
    spec, folder = campaign
    folder = copy_of(folder, tmp_path)
    chunk = sorted(folder.glob("runs-*.parquet"))[-1]
    chunk.rename(folder / f".{chunk.name}.x.tmp")
    res = run_campaign(spec, folder, engine="serial", figures=False)
    assert res.complete and res.computed == 1
    assert not list(folder.glob(".*.tmp"))
    events = [json.loads(x)["event"] for x in (folder / "log.jsonl").read_text().splitlines()]
    assert "dropped" in events


def test_a_failed_start_leaves_a_folder_that_later_runs_accept(tmp_path):
    """Issue 12, failures 9 and 11: an impossible seed or run count is refused before any file
    is written, and a folder whose start was killed (seeds without a manifest) is reused."""
    from freewing.errors import ConfigError

    with pytest.raises(ConfigError, match="seed"):
        CampaignSpec("zero-g", runs=1, seed=2**64)
    spec = CampaignSpec("zero-g", runs=1, seed=1, cases=("none",), t_final=0.5, dt=1 / 200)
    with pytest.raises(FreewingError, match="--max-runs"):
        run_campaign(spec.replace(runs=10**9), tmp_path / "big", engine="serial")
    assert not (tmp_path / "big").exists()
    (tmp_path / "k").mkdir()
    (tmp_path / "k" / SEEDS).write_bytes(b"half")
    res = run_campaign(spec, tmp_path / "k", engine="serial", figures=False)
    assert res.complete


def test_summary_json_has_no_strings_for_numbers():
    """Issue 12, failure 12: montecarlo --json wrote +-inf as the strings "inf"."""
    from freewing.campaigns.summary import clean

    assert clean({"a": math.inf, "b": [-math.inf, math.nan, np.float64(2.0)]}) == {
        "a": None, "b": [None, None, 2.0]}  # fmt: skip


# --- the report folder --------------------------------------------------------------------------


def test_publish_swaps_whole_sets_and_keeps_the_users_files(tmp_path):
    out = tmp_path / "r"
    publish.publish(out, {"report.html": b"A", "results.json": b"{}", "figures/x.png": b"a1",
                          "figures/old.png": b"a2"}, {"aircraft": "A"})  # fmt: skip
    (out / "notes.txt").write_text("mine")
    (out / ".cache").mkdir()
    (out / ".cache" / "e.npz").write_bytes(b"cache")
    publish.publish(out, {"report.html": b"B", "results.json": b"{}", "figures/x.png": b"b1"},
                    {"aircraft": "B"})  # fmt: skip
    doc = publish.verify(out)
    assert doc["aircraft"] == "B" and (out / "report.html").read_bytes() == b"B"
    assert not (out / "figures" / "old.png").exists()  # nothing of the old set stays
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / ".cache" / "e.npz").read_bytes() == b"cache"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]  # no staging folder left
    rng = random.Random(5)
    for rel in ("figures/x.png", "report.html"):
        original = flip(out / rel, 0, rng)
        with pytest.raises(FreewingError, match="SHA-256"):
            publish.verify(out)
        (out / rel).write_bytes(original)


def test_clean_up_removes_what_killed_runs_left(tmp_path):
    """Issue 12, failure 4: a killed run's data/.gust-encounter-*.parquet.*.tmp was never
    removed; staging folders of dead processes go too, those of live ones stay."""
    out = tmp_path / "r"
    (out / "data").mkdir(parents=True)
    tmp = out / "data" / ".gust-encounter-free.parquet.abc123.tmp"
    tmp.write_bytes(b"x" * 1000)
    dead = 2**22 + 12345  # above pid_max's default: no such process
    stale = tmp_path / f".r.staging-{dead}-abc"
    live = tmp_path / f".r.staging-{os.getpid()}-def"
    stale.mkdir()
    live.mkdir()
    removed = publish.clean_up(out)
    assert tmp in removed and stale in removed
    assert not tmp.exists() and not stale.exists() and live.exists()
    # a run killed between its two renames (systems without RENAME_EXCHANGE): put back
    shutil.rmtree(out)
    old = tmp_path / f".r.old-{dead}-xyz"
    (old / "figures").mkdir(parents=True)
    publish.clean_up(out)
    assert (out / "figures").is_dir() and not old.exists()


def test_reproduce_refuses_the_current_folder(tmp_path, monkeypatch):
    from freewing.report.reproduce import prepare

    monkeypatch.chdir(tmp_path)
    with pytest.raises(FreewingError, match="current folder"):
        prepare(None, Path("."))


def test_publish_through_a_symlinked_folder(tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    link = tmp_path / "link"
    link.symlink_to(real)
    publish.publish(link, {"report.html": b"A", "results.json": b"{}"}, {})
    assert link.is_symlink() and (real / "report.html").read_bytes() == b"A"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]
