"""A campaign folder: manifest, seeds, result chunks and log, written so that an interrupted
campaign resumes without losing or repeating a run, and read so that a damaged or foreign
file is an error that names it, never a number.

Files:

- ``manifest.json``: the arguments, their hash, the aircraft's content hash, the code version
  (:func:`freewing.campaigns.spec.code_version`), the number of runs, the variants, the SHA-256
  and size of every stored artifact (``files``: seeds.parquet and every chunk) and the SHA-256
  of the manifest itself (``manifest_sha256``, over its canonical JSON without that key). A
  folder holds one campaign: other arguments or code are refused with the differences named.
  The manifest is written last when a campaign starts: a folder with result chunks but no
  valid manifest is never appended to.
- ``seeds.parquet``: run, seed (uint64), the root seed and the SeedSequence spawn key; checked
  against the campaign's seeds, and every row's seed against it.
- ``runs-<ms>-<n>.parquet``: chunks of result rows (one row per run and variant), Parquet with
  page checksums (verified on read, as is the chunk's SHA-256 in the manifest). A chunk is
  listed in the manifest before it is renamed into place: a chunk is there whole or not at all;
  one listed but absent (the writer was killed in between, or the user removed a damaged
  chunk) is dropped from the manifest and its runs are flown again.
- ``log.jsonl``: one JSON line per event (start, stored chunk with its keys, then finished,
  interrupted or aborted); the keys stored over all sessions count the runs computed.
- ``.lock``: an advisory lock (flock) held while a campaign writes.
"""

from __future__ import annotations

import fcntl
import hashlib
import io
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from ..errors import FreewingError
from ..io import atomic_write_text
from .flights import LEVEL_METRICS, REDUCED_G_METRICS, SERIES
from .spec import CampaignSpec, code_version

FORMAT = 2  # 1: no checksums
KEY = ["run", "case", "wing"]
MANIFEST = "manifest.json"
SEEDS = "seeds.parquet"
_RECOVER_CHUNK = ("delete that file and run the same command again: its runs are flown again "
                  "(the others are kept)")  # fmt: skip
_RECOVER_FOLDER = "move the folder aside and run the campaign into a new --out folder"


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _canonical(doc: dict) -> bytes:
    body = {k: v for k, v in doc.items() if k != "manifest_sha256"}
    return json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False).encode()


def seal(doc: dict) -> dict:
    """``doc`` with its ``manifest_sha256``."""
    return {**doc, "manifest_sha256": _sha256(_canonical(doc))}


def read_manifest(folder) -> dict | None:
    """The verified manifest of a campaign folder, None if there is none; FreewingError naming
    the file if it cannot be read, is not this format or fails its checksum."""
    path = Path(folder) / MANIFEST
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise FreewingError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise FreewingError(f"{path}: damaged (not valid JSON: {exc}); {_RECOVER_FOLDER}"
                            ) from None  # fmt: skip
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        got = doc.get("format") if isinstance(doc, dict) else None
        raise FreewingError(f"{path}: format {got!r}, expected {FORMAT} (written by another "
                            f"freewing version, or damaged); {_RECOVER_FOLDER}")  # fmt: skip
    if doc.get("manifest_sha256") != _sha256(_canonical(doc)):
        raise FreewingError(f"{path}: its SHA-256 does not match its content (damaged or "
                            f"edited); {_RECOVER_FOLDER}")  # fmt: skip
    files = doc.get("files")
    if not isinstance(files, dict) or not all(isinstance(v, dict) and "sha256" in v
                                              for v in files.values()):
        raise FreewingError(f"{path}: no valid file list; {_RECOVER_FOLDER}")
    return doc


def _read_verified(folder: Path, name: str, info: dict):
    """The pyarrow table of artifact ``name`` after checking its SHA-256 and page checksums."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = folder / name
    data = path.read_bytes()
    if len(data) != info.get("bytes") or _sha256(data) != info["sha256"]:
        raise FreewingError(f"{path}: damaged (its SHA-256 differs from {MANIFEST}); "
                            f"{_RECOVER_CHUNK if name != SEEDS else _RECOVER_FOLDER}")
    try:
        return pq.read_table(pa.BufferReader(data), page_checksum_verification=True)
    except (OSError, pa.ArrowException) as exc:
        raise FreewingError(f"{path}: unreadable Parquet ({exc}); {_RECOVER_CHUNK}") from None


def _parquet_bytes(table) -> bytes:
    import pyarrow.parquet as pq

    buf = io.BytesIO()
    pq.write_table(table, buf, write_page_checksum=True)
    return buf.getvalue()


def _chunk_names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("runs-*.parquet"))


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
        self.doc: dict = {}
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
        spec = self.spec
        new = {"format": FORMAT, "scenario": spec.scenario, "arguments": spec.arguments(),
               "arguments_hash": spec.key(), "aircraft_hash": spec.aircraft.content_hash(),
               "aircraft_name": spec.aircraft.name, "code_version": code_version(),
               "runs": spec.runs, "variants": [list(v) for v in spec.variants],
               "files": {}}  # fmt: skip
        old = read_manifest(self.folder)
        if old is None:
            if _chunk_names(self.folder):
                raise FreewingError(f"{self.folder}: holds result chunks (runs-*.parquet) but no "
                                    f"{MANIFEST}, so nothing says which campaign they belong "
                                    f"to; not appended to: {_RECOVER_FOLDER}")  # fmt: skip
            self.doc = new
            self._write_seeds()
            return
        if old.get("arguments_hash") != new["arguments_hash"]:
            raise FreewingError(self._mismatch(old, new))
        if spec.runs < old["runs"]:
            raise FreewingError(f"{self.folder} holds a campaign of {old['runs']} runs: "
                                f"--runs {spec.runs} would drop some; ask for "
                                f">= {old['runs']} (more runs extend it)")  # fmt: skip
        self.doc = old
        self._check_files()
        if spec.runs > old["runs"]:
            self.doc["runs"] = spec.runs
            self._write_seeds()
        else:
            self._check_seeds()

    def _save(self) -> None:
        self.doc = seal(self.doc)
        atomic_write_text(self.folder / MANIFEST, json.dumps(self.doc, indent=2) + "\n")

    def _check_files(self) -> None:
        """Drop listed chunks that are absent (module docstring); refuse unlisted ones."""
        files = self.doc["files"]
        gone = [n for n in files if n != SEEDS and not (self.folder / n).exists()]
        if gone:
            for n in gone:
                files.pop(n)
            self._save()
            self.log("dropped", chunks=gone, reason="listed in the manifest but absent")
        foreign = [n for n in _chunk_names(self.folder) if n not in files]
        if foreign:
            raise FreewingError(f"{self.folder / foreign[0]}: not listed in {MANIFEST} (copied "
                                "in from elsewhere?): its rows are not trusted; remove it and "
                                "run again")  # fmt: skip
        if SEEDS not in files or not (self.folder / SEEDS).exists():
            self._write_seeds()  # killed while starting: the seeds follow from the arguments

    def _check_seeds(self) -> None:
        t = _read_verified(self.folder, SEEDS, self.doc["files"][SEEDS]).to_pydict()
        if t["seed"] != self.spec.seeds() or t["run"] != list(range(self.spec.runs)):
            raise FreewingError(f"{self.folder / SEEDS}: seeds differ from those of root seed "
                                f"{self.spec.seed}; {_RECOVER_FOLDER}")  # fmt: skip

    def _write_seeds(self):
        import pyarrow as pa

        seeds = self.spec.seeds()
        table = pa.table({"run": pa.array(np.arange(len(seeds)), pa.int64()),
                          "seed": pa.array(seeds, pa.uint64()),
                          "root_seed": pa.array([self.spec.seed] * len(seeds), pa.int64()),
                          "spawn_key": pa.array(np.arange(len(seeds)), pa.int64())})
        self._put(SEEDS, _parquet_bytes(table))

    def _put(self, name: str, data: bytes) -> Path:
        """Write artifact ``name``: to a temporary file, listed in the manifest, renamed."""
        path = self.folder / name
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=f".{name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.chmod(tmp, 0o644)
            self.doc["files"][name] = {"sha256": _sha256(data), "bytes": len(data)}
            self._save()
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path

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

    # ------------------------------------------------------------------ rows
    def chunks(self) -> list[Path]:
        return [self.folder / n for n in sorted(self.doc["files"]) if n != SEEDS]

    def done_keys(self) -> set:
        """(run, case, wing) of every stored row (every chunk verified, row seeds checked)."""
        frame = load_rows(self.folder, columns=[*KEY, "seed"])
        return set(zip(frame["run"], frame["case"], frame["wing"], strict=True))

    def write(self, rows: list[dict]) -> Path:
        """Store rows as one new chunk (atomically, listed in the manifest) and log their
        keys."""
        import pyarrow as pa

        sch = schema(self.spec)
        cols = {f.name: [r.get(f.name) for r in rows] for f in sch}
        for f in sch:
            if pa.types.is_list(f.type):
                cols[f.name] = [None if v is None else np.asarray(v, float) for v in cols[f.name]]
        table = pa.Table.from_pydict(cols, schema=sch)
        self._seq += 1
        name = f"runs-{time.time_ns() // 1_000_000:013d}-{self._seq:05d}.parquet"
        path = self._put(name, _parquet_bytes(table))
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
    ``columns`` None = all but the series. Every chunk and the seeds are checked against the
    manifest's SHA-256 and their Parquet page checksums, every row's seed against the
    campaign's: FreewingError naming the file (and how to recover) otherwise."""
    import pandas as pd

    folder = Path(folder)
    doc = read_manifest(folder)
    if doc is None:
        if _chunk_names(folder):
            raise FreewingError(f"{folder}: result chunks without {MANIFEST}; {_RECOVER_FOLDER}")
        return pd.DataFrame(columns=KEY)
    files = doc["files"]
    names = [n for n in sorted(files) if n != SEEDS and (folder / n).exists()]
    foreign = [n for n in _chunk_names(folder) if n not in files]
    if foreign:
        raise FreewingError(f"{folder / foreign[0]}: not listed in {MANIFEST} (copied in from "
                            "elsewhere?): its rows are not trusted; remove it")  # fmt: skip
    if not names:
        return pd.DataFrame(columns=KEY)
    seeds = np.asarray(_read_verified(folder, SEEDS, files[SEEDS]).column("seed").to_numpy(),
                       np.uint64)  # fmt: skip
    frames = []
    for name in names:
        table = _read_verified(folder, name, files[name])
        if columns is None:
            columns = [c for c in table.column_names if not c.startswith("series_")]
        frame = table.select([*dict.fromkeys([*columns, "run", "seed"])]).to_pandas()
        run = frame["run"].to_numpy()
        ok = (run >= 0) & (run < len(seeds))
        ok[ok] = frame["seed"].to_numpy(np.uint64)[ok] == seeds[run[ok]]
        if not ok.all():
            bad = frame[~ok].iloc[0]
            raise FreewingError(f"{folder / name}: run {bad['run']} has seed {bad['seed']}, not "
                                f"the campaign's seed of that run; {_RECOVER_CHUNK}")
        frames.append(frame[columns])
    frame = pd.concat(frames, ignore_index=True)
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
