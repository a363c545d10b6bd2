"""Issue 24: every kind of damage to every campaign store (Monte Carlo and weather folders)
gives either the numbers of the undamaged folder or a StoreError naming the file and the
remedy, and never changes a file outside the folder (a victim file beside it, the target of
every symlink planted). Also: a full disk mid-campaign, then a resume with space, gives the
rows of an uninterrupted run; the weather store refuses fewer runs and extends to more."""

from __future__ import annotations

import errno
import hashlib
import json
import os
import random
import shutil
from pathlib import Path

import pytest

from freewing.campaigns import CampaignSpec, run_campaign, weather_store
from freewing.campaigns import storage as campaign_storage
from freewing.campaigns.weather import WEATHER_DT, WeatherSpec, run_weather
from freewing.errors import StoreError
from freewing.scenarios.mission import MissionSpec
from freewing.store import seal

VOLATILE = ["wall_s", "cpu_s", "worker"]


def _weather_spec(**kw) -> WeatherSpec:
    mission = MissionSpec(method="rk4", dt=WEATHER_DT, level_time=0.5, recovery_time=1.0,
                          **kw)  # fmt: skip
    return WeatherSpec(mission=mission, sigmas=(0.1,), runs=2, cases=("alpha+nz",),
                       threshold_s=5.0)  # fmt: skip


def _campaign_spec(**kw) -> CampaignSpec:
    return CampaignSpec("zero-g", runs=2, seed=3, cases=("none",), t_final=1.0, dt=1 / 200,
                        **kw)  # fmt: skip


KINDS = {
    "campaign": (lambda: _campaign_spec(), lambda: _campaign_spec(sigma=2.0),
                 lambda spec, folder: run_campaign(spec, folder, engine="serial", batch=1,
                                                   flush_seconds=0.0, figures=False),
                 lambda folder, spec: campaign_storage.load_rows(folder, spec=spec)),
    "weather": (lambda: _weather_spec(), lambda: _weather_spec(target_g="moon"),
                lambda spec, folder: run_weather(spec, folder, engine="serial", batch=1,
                                                 flush_seconds=0.0, figures=False),
                lambda folder, spec: weather_store.load_rows(folder, spec)),
}  # fmt: skip


@pytest.fixture(scope="module", params=sorted(KINDS))
def store(request, tmp_path_factory):
    """(kind, spec, the undamaged folder, its rows, a folder of a foreign campaign)."""
    make, make_foreign, run, _ = KINDS[request.param]
    root = tmp_path_factory.mktemp(request.param)
    spec = make()
    rows = run(spec, root / "good").rows.drop(columns=VOLATILE, errors="ignore")
    run(make_foreign(), root / "foreign")
    return request.param, spec, root / "good", rows, root / "foreign"


def _snapshot(root: Path, skip: Path) -> dict:
    """SHA-256 of every regular file under ``root`` outside ``skip`` (and the link targets)."""
    out = {}
    for p in sorted(root.rglob("*")):
        if skip in p.parents or p == skip or p.is_symlink() or not p.is_file():
            continue
        out[p] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def _reseal(folder: Path, edit) -> None:
    doc = json.loads((folder / "manifest.json").read_text())
    edit(doc)
    (folder / "manifest.json").write_text(json.dumps(seal(doc)))


def _sha(data: bytes) -> dict:
    return {"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data)}


def _damages(folder: Path, foreign: Path, victim: Path, rng: random.Random):
    """(name, function of the damaged copy) for every kind of damage of issue 24."""
    files = sorted(p.name for p in folder.iterdir() if p.is_file())
    chunks = sorted(p.name for p in folder.glob("runs-*.parquet"))
    out = []
    for name in files:
        size = (folder / name).stat().st_size
        for pos in sorted({0, size // 2, size - 1, *(rng.randrange(size) for _ in range(3))}
                          if size else set()):  # fmt: skip
            def bitflip(d, name=name, pos=pos):
                b = bytearray((d / name).read_bytes())
                b[pos] ^= 1 << rng.randrange(8)
                (d / name).write_bytes(bytes(b))
            out.append((f"flip {name}@{pos}", bitflip))
        out += [
            (f"truncate {name}", lambda d, n=name: (d / n).write_bytes(
                (d / n).read_bytes()[: max(0, (d / n).stat().st_size // 2)])),
            (f"zero {name}", lambda d, n=name: (d / n).write_bytes(b"")),
            (f"folder as {name}", lambda d, n=name: ((d / n).unlink(), (d / n).mkdir())),
            (f"symlink as {name}", lambda d, n=name: ((d / n).unlink(),
                                                      (d / n).symlink_to(victim))),
            (f"fifo as {name}", lambda d, n=name: ((d / n).unlink(), os.mkfifo(d / n))),
            (f"delete {name}", lambda d, n=name: (d / n).unlink()),
        ]
    a, b = chunks[0], chunks[-1]

    def swap(d):
        x, y = (d / a).read_bytes(), (d / b).read_bytes()
        (d / a).write_bytes(y)
        (d / b).write_bytes(x)

    def foreign_unlisted(d):
        name = "runs-0000000000001-00001.parquet"
        shutil.copy(sorted(foreign.glob("runs-*.parquet"))[0], d / name)

    def foreign_listed(d):
        """The moon (or other-sigma) chunk in place of one, the manifest re-sealed."""
        data = sorted(foreign.glob("runs-*.parquet"))[0].read_bytes()
        (d / a).write_bytes(data)
        _reseal(d, lambda doc: doc["files"].__setitem__(a, _sha(data)))

    def swap_folders(d):
        """Every chunk and manifest of the foreign campaign's folder put here."""
        for p in d.glob("runs-*.parquet"):
            p.unlink()
        for p in foreign.glob("runs-*.parquet"):
            shutil.copy(p, d / p.name)

    def traversing(d):
        data = victim.read_bytes()
        _reseal(d, lambda doc: doc["files"].__setitem__(f"../{victim.name}", _sha(data)))

    def absolute(d):
        _reseal(d, lambda doc: doc["files"].__setitem__(str(victim), _sha(victim.read_bytes())))

    def nan_runs(d):
        text = (d / "manifest.json").read_text().replace('"runs": 2', '"runs": NaN')
        (d / "manifest.json").write_text(text)

    def string_runs(d):
        _reseal(d, lambda doc: doc.__setitem__("runs", "x"))

    def log_symlink_with_work(d):
        """A chunk to fly again, so the log is appended to: through a symlink it must not."""
        (d / a).unlink()
        (d / "log.jsonl").unlink()
        (d / "log.jsonl").symlink_to(victim)

    def log_fifo_with_work(d):
        (d / a).unlink()
        (d / "log.jsonl").unlink()
        os.mkfifo(d / "log.jsonl")

    def lock_symlink_dir(d):
        (d / ".lock").unlink(missing_ok=True)
        (d / ".lock").symlink_to(victim.parent)

    return out + [("swap chunks", swap), ("foreign chunk unlisted", foreign_unlisted),
                  ("foreign chunk listed, re-sealed", foreign_listed),
                  ("chunks of another campaign", swap_folders),
                  ("traversing name", traversing), ("absolute name", absolute),
                  ("NaN runs", nan_runs), ("string runs, re-sealed", string_runs),
                  ("lock symlink to a folder", lock_symlink_dir),
                  ("log symlink, runs to fly", log_symlink_with_work),
                  ("log FIFO, runs to fly", log_fifo_with_work)]  # fmt: skip


def test_every_damage_is_the_same_numbers_or_a_named_store_error(store, tmp_path):
    kind, spec, good, rows, foreign = store
    _, _, run, load = KINDS[kind]
    victim = tmp_path / "victim.txt"
    rng = random.Random(24)
    seen = {"same": 0, "refused": 0}
    for i, (what, damage) in enumerate(_damages(good, foreign, tmp_path / "victim.txt", rng)):
        victim.write_text("the user's own file\n")
        copy = tmp_path / f"d{i}"
        shutil.copytree(good, copy, symlinks=True)
        damage(copy)
        before = _snapshot(tmp_path, copy)
        try:
            got = run(spec, copy).rows.drop(columns=VOLATILE, errors="ignore")
            again = load(copy, spec).drop(columns=VOLATILE, errors="ignore")
        except StoreError as exc:
            msg = str(exc)
            assert exc.remedy and str(copy) in msg and "\n" not in msg, (what, msg)
            seen["refused"] += 1
        else:
            assert got.equals(rows) and again.equals(rows), what
            seen["same"] += 1
        assert _snapshot(tmp_path, copy) == before, what
        assert victim.read_text() == "the user's own file\n", what
        shutil.rmtree(copy)
    assert seen["same"] and seen["refused"], seen


def test_a_full_disk_then_resume_equals_an_uninterrupted_run(store, tmp_path, monkeypatch):
    """The disk fills at every write in turn (a patched fsync raising ENOSPC from its k-th
    call on): a StoreError naming the space, nothing half-written, and the same command run
    again with space gives the undamaged rows."""
    kind, spec, _, rows, _ = store
    _, _, run, _ = KINDS[kind]
    real = os.fsync
    for k in range(1, 9):
        calls = {"n": 0}

        def fsync(fd, k=k, calls=calls):
            calls["n"] += 1
            if calls["n"] >= k:
                raise OSError(errno.ENOSPC, "No space left on device")
            real(fd)

        folder = tmp_path / f"full{k}"
        monkeypatch.setattr(os, "fsync", fsync)
        try:
            run(spec, folder)
        except StoreError as exc:
            assert "no space left" in str(exc), str(exc)
        finally:
            monkeypatch.setattr(os, "fsync", real)
        assert not list(folder.glob(".*.tmp")), k
        resumed = run(spec, folder).rows.drop(columns=VOLATILE, errors="ignore")
        assert resumed.equals(rows), k


def test_weather_store_refuses_fewer_runs_and_extends_to_more(tmp_path):
    """Issue 30 item 4: the campaign store's test, for the weather store."""
    spec = _weather_spec()
    first = run_weather(spec, tmp_path, engine="serial", figures=False)
    assert first.computed == 2
    with pytest.raises(StoreError, match="would drop some"):
        run_weather(WeatherSpec(**{**spec.__dict__, "runs": 1}), tmp_path, engine="serial")
    with pytest.raises(StoreError, match=r"threshold_s: 5\.0 there, 6\.0 now"):
        run_weather(WeatherSpec(**{**spec.__dict__, "threshold_s": 6.0}), tmp_path,
                    engine="serial")  # fmt: skip
    more = run_weather(WeatherSpec(**{**spec.__dict__, "runs": 3}), tmp_path, engine="serial",
                       figures=False)  # fmt: skip
    assert more.computed == 1 and len(more.rows) == 3
    cols = [c for c in first.rows.columns if c not in VOLATILE]
    assert more.rows[more.rows["run"] < 2][cols].reset_index(drop=True).equals(first.rows[cols])
    with weather_store.WeatherStore(tmp_path, more.spec):
        with pytest.raises(StoreError, match="another campaign is writing"):
            run_weather(more.spec, tmp_path, engine="serial")


def test_weather_runs_are_capped_before_anything_is_written(tmp_path):
    spec = WeatherSpec(mission=_weather_spec().mission, sigmas=(0.1,), runs=10**12)
    from freewing.errors import ConfigError

    with pytest.raises(ConfigError, match="--max-runs"):
        run_weather(spec, tmp_path / "w", engine="serial")
    assert not (tmp_path / "w").exists()


def test_weather_drains_on_sigterm_and_resumes_to_the_same_rows(tmp_path):
    """Issue 24 item 9: a SIGTERM while missions fly stops submitting, stores what finished
    (the campaign is interrupted, not lost), and the same call again completes it with the
    rows of an uninterrupted run."""
    import signal

    spec = WeatherSpec(**{**_weather_spec().__dict__, "runs": 3})
    whole = run_weather(spec, tmp_path / "whole", engine="serial", batch=1, figures=False)
    calls = {"n": 0}

    def stop():
        calls["n"] += 1
        if calls["n"] == 2:
            os.kill(os.getpid(), signal.SIGTERM)
        return False

    part = run_weather(spec, tmp_path / "part", engine="serial", batch=1, stop=stop,
                       figures=False)  # fmt: skip
    assert part.interrupted and 0 < len(part.rows) < spec.total
    log = [json.loads(x)["event"] for x in (tmp_path / "part" / "log.jsonl").read_text()
           .splitlines()]  # fmt: skip
    assert log[-1] == "interrupted"
    resumed = run_weather(spec, tmp_path / "part", engine="serial", figures=False)
    assert resumed.complete and resumed.computed == spec.total - len(part.rows)
    cols = [c for c in whole.rows.columns if c not in VOLATILE]
    assert resumed.rows[cols].equals(whole.rows[cols])
