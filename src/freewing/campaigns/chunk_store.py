"""The folder of a resumable campaign -- a Monte Carlo campaign (:mod:`.storage`) or a weather
campaign (:mod:`.weather_store`) -- written so that an interrupted campaign resumes without
losing or repeating a run, and read so that a damaged or foreign file is a
:class:`freewing.errors.StoreError` that names it and the remedy, never a number.

Files:

- ``manifest.json``: the campaign's kind, the arguments, their hash, the code version, the
  number of runs, the SHA-256 and size of every stored artifact (``files``: seeds.parquet and
  every chunk) and the SHA-256 of the manifest itself, validated by a pydantic schema
  (:func:`freewing.store.read_sealed`). A folder holds one campaign: other arguments or code
  are refused with the differences named; a smaller ``runs`` is refused, a larger one extends
  the campaign. The manifest is written last when a campaign starts: a folder with result
  chunks but no valid manifest is never appended to (nor read).
- ``seeds.parquet``: run, seed (uint64), the root seed and the SeedSequence spawn key; checked
  against the campaign's seeds, and every row's seed against it.
- ``runs-<ms>-<n>.parquet``: chunks of result rows, Parquet with page checksums (verified on
  read, as is the chunk's SHA-256 in the manifest), each carrying the campaign's arguments hash
  in its metadata (a chunk of another campaign is refused even if listed). A chunk is listed in
  the manifest before it is renamed into place: a chunk is there whole or not at all; one
  listed but absent (the writer was killed in between, or the user removed a damaged chunk) is
  dropped from the manifest and its runs are flown again. A chunk not listed is refused.
- ``log.jsonl``: one JSON line per event (start, stored chunk with its keys, then finished,
  interrupted or aborted).
- ``.lock``: an advisory lock (flock) held while a campaign writes.

Every file is opened without following a symlink, and a folder, FIFO or device in place of a
file is refused (:mod:`freewing.io`); every name in the manifest must be one of the store's own
(:func:`freewing.store.inside`). A full disk is a StoreError; the manifest never lists a chunk
that is not whole on the disk, so the same command resumes once there is space.
"""

from __future__ import annotations

import json
import os
import time
from contextlib import ExitStack
from pathlib import Path

import numpy as np

from ..errors import StoreError
from ..io import append_line, folder_lock, read_regular, regular_or_absent
from ..store import FileEntry, Strict, inside, read_sealed, sha256, write_sealed

MANIFEST = "manifest.json"
SEEDS = "seeds.parquet"
#: Names a manifest may list.
ARTIFACT = r"seeds\.parquet|runs-[0-9]{13}-[0-9]{5}\.parquet"
#: Key of the arguments hash in every chunk's Parquet metadata.
HASH_META = b"freewing_arguments_hash"
RECOVER_CHUNK = ("delete that file and run the same command again: its runs are flown again "
                 "(the others are kept)")  # fmt: skip
RECOVER_FOLDER = "move the folder aside and run the campaign into a new --out folder"


class Manifest(Strict):
    """What every campaign manifest holds (the kinds add their own fields)."""

    format: int
    kind: str
    arguments: dict
    arguments_hash: str
    code_version: dict
    runs: int
    files: dict[str, FileEntry]
    manifest_sha256: str


def parquet_bytes(table) -> bytes:
    """Parquet bytes of ``table`` with page checksums."""
    import io

    import pyarrow.parquet as pq

    buf = io.BytesIO()
    pq.write_table(table, buf, write_page_checksum=True)
    return buf.getvalue()


def chunk_names(folder: Path) -> list[str]:
    return sorted(p.name for p in Path(folder).glob("runs-*.parquet"))


class ChunkStore:
    """The folder of one campaign; use as a context manager (takes the lock). Subclasses set
    FORMAT, KIND, KEY, SCHEMA (the manifest's pydantic model) and define :meth:`fields`
    (their manifest fields), :meth:`row_schema` and :meth:`mismatch`."""

    FORMAT: int
    KIND: str
    KEY: tuple[str, ...]
    SCHEMA: type[Manifest] = Manifest

    def __init__(self, folder, spec):
        self.folder = Path(folder)
        self.spec = spec
        self.doc: dict = {}
        self._stack = ExitStack()
        self._seq = 0

    # ------------------------------------------------------------------ subclass hooks
    def fields(self) -> dict:
        """Manifest fields beyond those of :class:`Manifest`."""
        return {}

    def row_schema(self):
        raise NotImplementedError

    def mismatch(self, old: dict, new: dict) -> str:
        """Why the folder's campaign is not this one (for the refusal)."""
        diffs = []
        for k, v in new["arguments"].items():
            there = old.get("arguments", {}).get(k)
            if there != v:
                diffs.append(f"{k}: {there!r} there, {v!r} now")
        if old.get("code_version") != new["code_version"]:
            diffs.append(f"code version: {old.get('code_version')} there, "
                         f"{new['code_version']} now")  # fmt: skip
        if old.get("kind") != new["kind"]:
            diffs.append(f"kind: {old.get('kind')} there, {new['kind']} now")
        return (f"{self.folder} holds a campaign with other arguments ("
                f"{'; '.join(diffs) or 'format'}): runs of different arguments are not mixed; "
                "use another --out folder")  # fmt: skip

    def check_rows(self, frame, name: str) -> None:
        """Refuse rows whose key is not one of this campaign's (beyond the seed check)."""

    # ------------------------------------------------------------------ open / manifest
    def __enter__(self):
        from ..io import plain_folder

        plain_folder(self.folder, create=True)
        self._stack.enter_context(folder_lock(self.folder, "another campaign is writing to "
                                              "this folder"))  # fmt: skip
        try:
            for tmp in self.folder.glob(".*.tmp"):  # left by a killed writer
                if regular_or_absent(tmp):
                    tmp.unlink(missing_ok=True)
            self._manifest()
        except BaseException:
            self._stack.close()
            raise
        return self

    def __exit__(self, *exc):
        self._stack.close()

    def new_doc(self) -> dict:
        from .spec import code_version

        return {"format": self.FORMAT, "kind": self.KIND, "arguments": self.spec.arguments(),
                "arguments_hash": self.spec.key(), "code_version": code_version(),
                "runs": self.spec.runs, "files": {}, **self.fields()}  # fmt: skip

    def _manifest(self):
        new = self.new_doc()
        old = read_manifest(self.folder, self.FORMAT, self.SCHEMA)
        if old is None:
            if chunk_names(self.folder):
                raise StoreError(self.folder, f"holds result chunks (runs-*.parquet) but no "
                                 f"{MANIFEST}, so nothing says which campaign they belong to; "
                                 "not appended to", RECOVER_FOLDER)  # fmt: skip
            self.doc = new
            self._write_seeds()
            return
        if old["kind"] != self.KIND or old["arguments_hash"] != new["arguments_hash"]:
            raise StoreError(self.folder, self.mismatch(old, new).removeprefix(
                f"{self.folder} "), "use another --out folder")  # fmt: skip
        if self.spec.runs < old["runs"]:
            raise StoreError(self.folder, f"holds a campaign of {old['runs']} runs: --runs "
                             f"{self.spec.runs} would drop some", f"ask for >= {old['runs']} "
                             "(more runs extend it)")  # fmt: skip
        self.doc = old
        self._check_files()
        if self.spec.runs > old["runs"]:
            self.doc["runs"] = self.spec.runs
            self._write_seeds()
        else:
            self._check_seeds()

    def _save(self) -> None:
        self.doc = write_sealed(self.folder / MANIFEST, self.doc)

    def _check_files(self) -> None:
        """Drop listed chunks that are absent (module docstring); refuse unlisted ones."""
        files = self.doc["files"]
        gone = [n for n in files if n != SEEDS and not regular_or_absent(self.folder / n)]
        if gone:
            for n in gone:
                files.pop(n)
            self._save()
            self.log("dropped", chunks=gone, reason="listed in the manifest but absent")
        refuse_foreign(self.folder, files)
        if SEEDS not in files or not regular_or_absent(self.folder / SEEDS):
            self._write_seeds()  # killed while starting: the seeds follow from the arguments

    def _check_seeds(self) -> None:
        t = read_verified(self.folder, SEEDS, self.doc["files"][SEEDS], None).to_pydict()
        if t["seed"] != self.spec.seeds() or t["run"] != list(range(self.spec.runs)):
            raise StoreError(self.folder, f"seeds differ from those of root seed "
                             f"{self.spec.seed}", RECOVER_FOLDER,
                             file=self.folder / SEEDS)  # fmt: skip

    def _write_seeds(self):
        import pyarrow as pa

        seeds = self.spec.seeds()
        table = pa.table({"run": pa.array(np.arange(len(seeds)), pa.int64()),
                          "seed": pa.array(seeds, pa.uint64()),
                          "root_seed": pa.array([self.spec.seed] * len(seeds), pa.int64()),
                          "spawn_key": pa.array(np.arange(len(seeds)), pa.int64())})
        self._put(SEEDS, parquet_bytes(table))

    def _put(self, name: str, data: bytes) -> Path:
        """Write artifact ``name``: whole to the disk under a temporary name, listed in the
        manifest, renamed into place (:func:`freewing.io.atomic_write`)."""
        path = self.folder / name

        def write(tmp: Path) -> None:
            with open(tmp, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            self.doc["files"][name] = {"sha256": sha256(data), "bytes": len(data)}
            try:
                self._save()
            except BaseException:
                self.doc["files"].pop(name, None)
                raise

        from ..io import atomic_write

        return atomic_write(path, write)

    # ------------------------------------------------------------------ rows
    def chunks(self) -> list[Path]:
        return [self.folder / n for n in sorted(self.doc["files"]) if n != SEEDS]

    def done_keys(self) -> set:
        """Keys of every stored row (every chunk verified, row seeds checked)."""
        frame = load_rows(self.folder, type(self), columns=[*self.KEY, "seed"], spec=self.spec)
        return set(zip(*(frame[k] for k in self.KEY), strict=True))

    def write(self, rows: list[dict]) -> Path:
        """Store rows as one new chunk (atomically, listed in the manifest) and log their
        keys."""
        import pyarrow as pa

        sch = self.row_schema().with_metadata({HASH_META: self.doc["arguments_hash"].encode()})
        cols = {f.name: [r.get(f.name) for r in rows] for f in sch}
        for f in sch:
            if pa.types.is_list(f.type):
                cols[f.name] = [None if v is None else np.asarray(v, float) for v in cols[f.name]]
        table = pa.Table.from_pydict(cols, schema=sch)
        self._seq += 1
        name = f"runs-{time.time_ns() // 1_000_000:013d}-{self._seq:05d}.parquet"
        path = self._put(name, parquet_bytes(table))
        self.log("stored", chunk=path.name, keys=[[r[k] for k in self.KEY] for r in rows])
        return path

    def log(self, event: str, **fields) -> None:
        """Append one line to log.jsonl (flushed to disk)."""
        line = json.dumps({"event": event, "time": time.time(), "pid": os.getpid(), **fields})
        append_line(self.folder / "log.jsonl", line)


def read_manifest(folder, fmt: int, schema: type[Manifest]) -> dict | None:
    """The verified manifest of a campaign folder (None if there is none; StoreError naming
    the file if it cannot be read, is another format, fails its seal or its schema, or lists
    a name that is not one of the store's)."""
    folder = Path(folder)
    doc = read_sealed(folder / MANIFEST, fmt, schema, RECOVER_FOLDER)
    if doc is not None:
        for name in doc["files"]:
            inside(folder, name, ARTIFACT)
    return doc


def refuse_foreign(folder: Path, files: dict) -> None:
    foreign = [n for n in chunk_names(folder) if n not in files]
    if foreign:
        raise StoreError(folder, f"not listed in {MANIFEST} (copied in from elsewhere?): its "
                         "rows are not trusted", "remove it and run again",
                         file=folder / foreign[0])  # fmt: skip


def read_verified(folder: Path, name: str, info: dict, arguments_hash: str | None):
    """The pyarrow table of artifact ``name`` after checking its SHA-256, its page checksums
    and (for a chunk) the arguments hash in its metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = folder / name
    remedy = RECOVER_CHUNK if name != SEEDS else RECOVER_FOLDER
    try:
        data = read_regular(path, info["bytes"])
    except FileNotFoundError:
        raise StoreError(folder, "listed in the manifest but absent", "run the same command "
                         "again: its runs are flown again", file=path) from None  # fmt: skip
    if len(data) != info["bytes"] or sha256(data) != info["sha256"]:
        raise StoreError(folder, f"damaged (its SHA-256 differs from {MANIFEST})", remedy,
                         file=path)  # fmt: skip
    try:
        table = pq.read_table(pa.BufferReader(data), page_checksum_verification=True)
    except (OSError, pa.ArrowException) as exc:
        raise StoreError(folder, f"unreadable Parquet ({str(exc)[:80]})", remedy,
                         file=path) from None  # fmt: skip
    if arguments_hash is not None:
        meta = table.schema.metadata or {}
        if meta.get(HASH_META) != arguments_hash.encode():
            raise StoreError(folder, "a chunk of another campaign (its arguments hash is not "
                             "this folder's)", remedy, file=path)  # fmt: skip
    return table


def load_rows(folder, store: type[ChunkStore], columns=None, spec=None):
    """pandas DataFrame of every stored row of a campaign folder of kind ``store``, sorted by
    its key; ``columns`` None = all but the series. Every chunk and the seeds are checked
    (module docstring), every row's seed against the campaign's: StoreError naming the file
    (and how to recover) otherwise."""
    import pandas as pd

    folder = Path(folder)
    doc = read_manifest(folder, store.FORMAT, store.SCHEMA)
    key = list(store.KEY)
    if doc is None:
        if chunk_names(folder):
            raise StoreError(folder, f"result chunks without {MANIFEST}", RECOVER_FOLDER)
        return pd.DataFrame(columns=key)
    if doc["kind"] != store.KIND:
        raise StoreError(folder, f"holds a {doc['kind']} campaign, not a {store.KIND} one",
                         "give the folder of the right command")  # fmt: skip
    files = doc["files"]
    names = [n for n in sorted(files) if n != SEEDS and regular_or_absent(folder / n)]
    refuse_foreign(folder, files)
    if not names:
        return pd.DataFrame(columns=key)
    if SEEDS not in files:
        raise StoreError(folder, f"chunks but no {SEEDS} listed", RECOVER_FOLDER)
    seeds = np.asarray(read_verified(folder, SEEDS, files[SEEDS], None).column("seed")
                       .to_numpy(), np.uint64)  # fmt: skip
    checker = store(folder, spec) if spec is not None else None
    frames = []
    for name in names:
        table = read_verified(folder, name, files[name], doc["arguments_hash"])
        if columns is None:
            columns = [c for c in table.column_names if not c.startswith("series_")]
        missing = [c for c in {*columns, *key, "run", "seed"} if c not in table.column_names]
        if missing:
            raise StoreError(folder, f"no column {sorted(missing)[0]!r}", RECOVER_CHUNK,
                             file=folder / name)  # fmt: skip
        frame = table.select([*dict.fromkeys([*columns, *key, "seed"])]).to_pandas()
        run = frame["run"].to_numpy()
        ok = (run >= 0) & (run < len(seeds))
        ok[ok] = frame["seed"].to_numpy(np.uint64)[ok] == seeds[run[ok]]
        if not ok.all():
            bad = frame[~ok].iloc[0]
            raise StoreError(folder, f"run {bad['run']} has seed {bad['seed']}, not the "
                             "campaign's seed of that run", RECOVER_CHUNK,
                             file=folder / name)  # fmt: skip
        if checker is not None:
            checker.check_rows(frame, name)
        frames.append(frame[columns])
    frame = pd.concat(frames, ignore_index=True)
    if frame.duplicated(key).any():
        raise StoreError(folder, "a run is stored twice (chunk files copied in?)",
                         RECOVER_FOLDER)  # fmt: skip
    return frame.sort_values(key, kind="stable").reset_index(drop=True)


def computed_keys(folder) -> list[tuple]:
    """Keys of the rows stored over all sessions, from log.jsonl (a run computed and stored
    twice appears twice)."""
    path = Path(folder) / "log.jsonl"
    try:
        text = read_regular(path).decode("utf-8", "replace")
    except FileNotFoundError:
        return []
    keys = []
    for line in text.splitlines():
        try:
            e = json.loads(line)
        except ValueError:
            continue  # a line cut by a kill
        if isinstance(e, dict) and e.get("event") == "stored":
            keys += [tuple(k) for k in e.get("keys", [])]
    return keys
