"""A campaign folder: manifest, seeds, result chunks and log, written so that an interrupted
campaign resumes without losing or repeating a run.

Files:

- ``manifest.json``: the arguments, their hash, the aircraft's content hash, the code version
  (:func:`freewing.campaigns.spec.code_version`), the number of runs and the variants. A folder
  holds one campaign: other arguments or code are refused with the differences named.
- ``seeds.parquet``: run, seed (uint64), the root seed and the SeedSequence spawn key.
- ``runs-<ms>-<n>.parquet``: chunks of result rows (one row per run and variant), each written
  to a temporary name and renamed (:func:`freewing.io.atomic_write`): a chunk is there whole or
  not at all, and the rows in the chunks are the finished runs.
- ``log.jsonl``: one JSON line per event (start, stored chunk with its keys, then finished,
  interrupted or aborted); the keys stored over all sessions count the runs computed.
- ``.lock``: an advisory lock (flock) held while a campaign writes.
"""

from __future__ import annotations

import fcntl
import json
import os
import time
from pathlib import Path

import numpy as np

from ..errors import FreewingError
from ..io import atomic_write, atomic_write_text
from .flights import LEVEL_METRICS, REDUCED_G_METRICS, SERIES
from .spec import CampaignSpec, code_version

FORMAT = 1
KEY = ["run", "case", "wing"]


def schema(spec: CampaignSpec):
    """pyarrow schema of the result rows of ``spec``."""
    import pyarrow as pa

    cols = [("run", pa.int64()), ("seed", pa.uint64()), ("case", pa.string()),
            ("wing", pa.string()), ("error", pa.string()), ("end_reason", pa.string()),
            ("end_time_s", pa.float64())]  # fmt: skip
    if spec.scenario == "level":
        cols += [(m, pa.float64()) for m in LEVEL_METRICS]
    else:
        cols += [(m, pa.float64()) for m in REDUCED_G_METRICS]
        cols.append(("window_end_reason", pa.string()))
    cols += [(f"d_{n}", pa.float64()) for n, _ in spec.dispersions]
    if spec.series_dt is not None:
        cols += [(f"series_{s}", pa.list_(pa.float64())) for s in SERIES]
    cols += [("wall_s", pa.float64()), ("worker", pa.string())]
    return pa.schema(cols)


class CampaignStore:
    """The folder of one campaign; use as a context manager (takes the lock)."""

    def __init__(self, folder, spec: CampaignSpec):
        self.folder = Path(folder)
        self.spec = spec
        self._lock = None
        self._seq = 0

    # ------------------------------------------------------------------ open / manifest
    def __enter__(self) -> CampaignStore:
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FreewingError(f"{self.folder}: cannot create the folder ({exc.strerror})"
                                ) from None  # fmt: skip
        self._lock = open(self.folder / ".lock", "w")  # held until __exit__
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise FreewingError(f"{self.folder}: another campaign is writing to this folder"
                                ) from None  # fmt: skip
        for tmp in self.folder.glob(".*.tmp"):  # left by a killed writer
            tmp.unlink(missing_ok=True)
        self._manifest()
        return self

    def __exit__(self, *exc):
        fcntl.flock(self._lock, fcntl.LOCK_UN)
        self._lock.close()

    def _manifest(self):
        spec, path = self.spec, self.folder / "manifest.json"
        new = {"format": FORMAT, "scenario": spec.scenario, "arguments": spec.arguments(),
               "arguments_hash": spec.key(), "aircraft_hash": spec.aircraft.content_hash(),
               "aircraft_name": spec.aircraft.name, "code_version": code_version(),
               "runs": spec.runs, "variants": [list(v) for v in spec.variants]}  # fmt: skip
        if path.exists():
            old = json.loads(path.read_text(encoding="utf-8"))
            if old.get("arguments_hash") != new["arguments_hash"]:
                raise FreewingError(self._mismatch(old, new))
            if spec.runs < old["runs"]:
                raise FreewingError(f"{self.folder} holds a campaign of {old['runs']} runs: "
                                    f"--runs {spec.runs} would drop some; ask for "
                                    f">= {old['runs']} (more runs extend it)")  # fmt: skip
            if spec.runs == old["runs"]:
                return
        atomic_write_text(path, json.dumps(new, indent=2) + "\n")
        self._write_seeds()

    def _mismatch(self, old: dict, new: dict) -> str:
        diffs = []
        for k, v in new["arguments"].items():
            if old.get("arguments", {}).get(k) != v:
                diffs.append(f"{k}: {old.get('arguments', {}).get(k)!r} there, {v!r} now")
        if old.get("code_version") != new["code_version"]:
            diffs.append(f"code version: {old.get('code_version')} there, "
                         f"{new['code_version']} now")  # fmt: skip
        return (f"{self.folder} holds a campaign with other arguments ("
                f"{'; '.join(diffs) or 'format'}): runs of different arguments are not mixed; "
                "use another --out folder")  # fmt: skip

    def _write_seeds(self):
        import pyarrow as pa
        import pyarrow.parquet as pq

        seeds = self.spec.seeds()
        table = pa.table({"run": pa.array(np.arange(len(seeds)), pa.int64()),
                          "seed": pa.array(seeds, pa.uint64()),
                          "root_seed": pa.array([self.spec.seed] * len(seeds), pa.int64()),
                          "spawn_key": pa.array(np.arange(len(seeds)), pa.int64())})
        atomic_write(self.folder / "seeds.parquet", lambda p: pq.write_table(table, p))

    # ------------------------------------------------------------------ rows
    def chunks(self) -> list[Path]:
        return sorted(self.folder.glob("runs-*.parquet"))

    def done_keys(self) -> set:
        """(run, case, wing) of every stored row."""
        import pyarrow.parquet as pq

        done = set()
        for path in self.chunks():
            t = pq.read_table(path, columns=KEY).to_pydict()
            done.update(zip(t["run"], t["case"], t["wing"], strict=True))
        return done

    def write(self, rows: list[dict]) -> Path:
        """Store rows as one new chunk (atomically) and log their keys."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        sch = schema(self.spec)
        cols = {f.name: [r.get(f.name) for r in rows] for f in sch}
        for f in sch:
            if pa.types.is_list(f.type):
                cols[f.name] = [None if v is None else np.asarray(v, float) for v in cols[f.name]]
        table = pa.Table.from_pydict(cols, schema=sch)
        self._seq += 1
        path = self.folder / f"runs-{time.time_ns() // 1_000_000:013d}-{self._seq:05d}.parquet"
        atomic_write(path, lambda p: pq.write_table(table, p))
        self.log("stored", chunk=path.name, keys=[[r["run"], r["case"], r["wing"]] for r in rows])
        return path

    def log(self, event: str, **fields) -> None:
        """Append one line to log.jsonl (flushed to disk)."""
        line = json.dumps({"event": event, "time": time.time(), "pid": os.getpid(), **fields})
        with open(self.folder / "log.jsonl", "a", encoding="utf-8") as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())


def load_rows(folder, columns=None):
    """pandas DataFrame of every stored row of a campaign folder, sorted by run, variant;
    ``columns`` None = all but the series."""
    import pandas as pd
    import pyarrow.parquet as pq

    paths = sorted(Path(folder).glob("runs-*.parquet"))
    if not paths:
        return pd.DataFrame(columns=KEY)
    if columns is None:
        names = pq.read_schema(paths[0]).names
        columns = [c for c in names if not c.startswith("series_")]
    frame = pd.concat([pq.read_table(p, columns=columns).to_pandas() for p in paths],
                      ignore_index=True)  # fmt: skip
    if frame.duplicated(KEY).any():
        raise FreewingError(f"{folder}: a run is stored twice (chunk files copied in?)")
    return frame.sort_values(KEY, kind="stable").reset_index(drop=True)


def computed_keys(folder) -> list[tuple]:
    """Keys of the rows stored over all sessions, from log.jsonl (a run computed and stored
    twice appears twice)."""
    path = Path(folder) / "log.jsonl"
    if not path.exists():
        return []
    keys = []
    for line in path.read_text(encoding="utf-8").splitlines():
        e = json.loads(line)
        if e["event"] == "stored":
            keys += [tuple(k) for k in e["keys"]]
    return keys
