"""Per-stage result cache of ``freewing reproduce``, under ``<out>/.cache``.

A stage's key is the SHA-256 of a canonical JSON of: the stage name, the aircraft's content
hash (:meth:`freewing.config.Aircraft.content_hash`), ``freewing.__version__``, a hash of every
source file of the installed package (:func:`source_hash`; editing any module invalidates
every stage) and the stage's parameters. One entry per stage, ``<stage>-<key[:20]>.npz``,
written atomically; writing a stage's new entry removes its older ones.

Nothing in the folder can run code: an entry is a NumPy ``.npz`` archive read with
``allow_pickle=False`` that holds a JSON document (the value's tree, :func:`encode`) and its
binary leaves (byte strings and numeric arrays) as plain arrays. ``manifest.json`` lists the
SHA-256 and size of every entry; an entry is read only if its bytes match, so a damaged,
truncated or foreign file (a pickle left by an older version, say) is a miss -- the stage is
computed again. A manifest that cannot be read, or fails its schema, counts as empty; a name
in it that is not an entry's (``../x``) is ignored. The hashes are not keyed: an entry edited
*and* re-listed with its new SHA-256 is read as it is (docs/reliability.md, "against
tampering").

No file is followed: entries, the manifest and ``.lock`` are opened without following a
symlink and must be regular files (:mod:`freewing.io`); a folder, symlink or FIFO in place of
an entry is a miss when read and a :class:`freewing.errors.StoreError` naming it when the
entry is written; ``.cache`` itself must be a real folder.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import math
import re
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..io import atomic_write, atomic_write_text
from ..store import FileEntry, Strict

_PACKAGE = Path(__file__).resolve().parents[1]
_KEY_CHARS = 20  # hex digits of the key in an entry's file name
FORMAT = 2  # 1: the pickles of freewing <= 0.x (never read)
MANIFEST = "manifest.json"
_SUFFIX = ".npz"
#: Names of the entries (``<stage>-<20 hex digits>.npz``): a manifest lists no other.
ENTRY_NAME = r"[A-Za-z0-9_.+\-]+-[0-9a-f]{20}\.npz"
MAX_MANIFEST_BYTES = 10_000_000


class CacheManifest(Strict):
    """Schema of ``.cache/manifest.json``."""

    format: int
    entries: dict[str, FileEntry]


def source_hash(root: Path = _PACKAGE) -> str:
    """Hex SHA-256 over the relative paths and contents of the package's ``*.py`` and
    ``*.toml`` files (sorted), i.e. of the code that produces the results."""
    h = hashlib.sha256()
    for path in sorted(p for ext in ("*.py", "*.toml") for p in root.rglob(ext)):
        h.update(path.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def stage_key(stage: str, base: dict, params: dict) -> str:
    """Hex SHA-256 of the stage name, the base key parts and the stage parameters."""
    doc = json.dumps({"stage": stage, "base": base, "params": params}, sort_keys=True,
                     separators=(",", ":"), allow_nan=False)  # fmt: skip
    return hashlib.sha256(doc.encode()).hexdigest()


def sha256_of(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


# --- a pickle-free encoding of stage values ---------------------------------------------------

_TAG = "$"


def _registered() -> dict:
    """Dataclasses an entry may hold, by name (only these are rebuilt)."""
    from .stage import StageResult

    return {"StageResult": StageResult}


def encode(value) -> tuple[dict | list | str | int | float | bool | None, list[np.ndarray]]:
    """(JSON tree, arrays): ``value`` made of dicts, lists, tuples, str, int, float (NaN and
    inf too), bool, None, bytes, NumPy scalars and numeric arrays, and the dataclasses of
    :func:`_registered`. Bytes and arrays become ``{"$": "array", "i": k}`` leaves pointing
    into ``arrays``; :func:`decode` inverts it exactly. Raises TypeError for anything else."""
    arrays: list[np.ndarray] = []
    names = {cls: name for name, cls in _registered().items()}

    def leaf(kind, arr):
        arrays.append(arr)
        return {_TAG: kind, "i": len(arrays) - 1}

    def enc(v):
        if isinstance(v, np.ndarray | np.generic):  # first: np.float64 is a float too
            arr = np.asarray(v)
            if arr.dtype.hasobject or arr.dtype.kind not in "biufcSU":
                raise TypeError(f"cannot cache an array of dtype {arr.dtype}")
            return leaf("array" if isinstance(v, np.ndarray) else "scalar", arr)
        if v is None or isinstance(v, bool | int | str):
            return v
        if isinstance(v, float):
            return v if math.isfinite(v) else {_TAG: "float", "v": repr(v)}
        if isinstance(v, bytes):
            return leaf("bytes", np.frombuffer(v, np.uint8))
        if isinstance(v, tuple):
            return {_TAG: "tuple", "v": [enc(x) for x in v]}
        if isinstance(v, list):
            return [enc(x) for x in v]
        if isinstance(v, dict):
            if all(isinstance(k, str) for k in v) and _TAG not in v:
                return {k: enc(x) for k, x in v.items()}
            return {_TAG: "dict", "v": [[enc(k), enc(x)] for k, x in v.items()]}
        if type(v) in names:
            return {_TAG: names[type(v)], "v": {f.name: enc(getattr(v, f.name))
                                                for f in dataclasses.fields(v)}}
        raise TypeError(f"cannot cache a value of type {type(v).__name__}")

    return enc(value), arrays


def decode(tree, arrays: list[np.ndarray]):
    """The value :func:`encode` encoded."""
    types = _registered()

    def dec(v):
        if isinstance(v, list):
            return [dec(x) for x in v]
        if not isinstance(v, dict):
            return v
        if _TAG not in v:
            return {k: dec(x) for k, x in v.items()}
        tag = v[_TAG]
        if tag == "float":
            return float(v["v"])
        if tag == "bytes":
            return arrays[v["i"]].tobytes()
        if tag == "array":
            return arrays[v["i"]]
        if tag == "scalar":
            return arrays[v["i"]][()]
        if tag == "tuple":
            return tuple(dec(x) for x in v["v"])
        if tag == "dict":
            return {_hashable(dec(k)): dec(x) for k, x in v["v"]}
        if tag in types:
            return types[tag](**{k: dec(x) for k, x in v["v"].items()})
        raise ValueError(f"unknown tag {tag!r}")

    return dec(tree)


def _hashable(k):
    return tuple(_hashable(x) for x in k) if isinstance(k, list) else k


def to_bytes(value) -> bytes:
    """The ``.npz`` bytes of one entry (JSON document ``doc`` + arrays ``a0``, ``a1``, ...)."""
    tree, arrays = encode(value)
    doc = json.dumps({"format": FORMAT, "value": tree}, allow_nan=False).encode()
    buf = io.BytesIO()
    np.savez(buf, doc=np.frombuffer(doc, np.uint8), **{f"a{i}": a for i, a in enumerate(arrays)})
    return buf.getvalue()


def from_bytes(data: bytes):
    """The value of an entry's bytes (no pickles: ``allow_pickle=False``)."""
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        doc = json.loads(z["doc"].tobytes().decode("utf-8"))
        if doc.get("format") != FORMAT:
            raise ValueError(f"entry format {doc.get('format')!r}")
        n = sum(1 for k in z.files if k.startswith("a"))
        arrays = [z[f"a{i}"] for i in range(n)]
    return decode(doc["value"], arrays)


# --- the cache -------------------------------------------------------------------------------


class StageCache:
    """Cache of stage results in ``folder``; ``base`` holds the key parts common to every stage
    (aircraft hash, version, source hash); ``fresh`` ignores (and then replaces) entries."""

    def __init__(self, folder: Path, base: dict, fresh: bool = False):
        self.folder = Path(folder)
        self.base = dict(base)
        self.fresh = bool(fresh)

    def _path(self, stage: str, params: dict) -> Path:
        return self.folder / f"{stage}-{stage_key(stage, self.base, params)[:_KEY_CHARS]}{_SUFFIX}"

    def manifest(self) -> dict:
        """{entry file name: {"sha256", "bytes"}}; empty if missing, unreadable, not a regular
        file or not of the schema :class:`CacheManifest`; names that are not entries' are
        left out."""
        from pydantic import ValidationError

        from ..errors import FreewingError
        from ..io import read_regular

        try:
            doc = CacheManifest.model_validate_json(read_regular(self.folder / MANIFEST,
                                                                 MAX_MANIFEST_BYTES))
        except (FileNotFoundError, FreewingError, ValidationError, ValueError, RecursionError):
            return {}
        if doc.format != FORMAT:
            return {}
        return {k: {"sha256": v.sha256, "bytes": v.bytes} for k, v in doc.entries.items()
                if re.fullmatch(ENTRY_NAME, k)}  # fmt: skip

    def load(self, stage: str, params: dict):
        """(True, value) for an entry whose bytes match the manifest, else (False, None)."""
        path = self._path(stage, params)
        if self.fresh:
            return False, None
        listed = self.manifest().get(path.name)
        if listed is None:
            return False, None
        from ..errors import FreewingError
        from ..io import read_regular

        try:
            data = read_regular(path, listed["bytes"])
        except (OSError, FreewingError):  # absent, or not a regular file: a miss
            return False, None
        if len(data) != listed["bytes"] or sha256_of(data) != listed["sha256"]:
            return False, None
        try:
            return True, from_bytes(data)
        except Exception:  # noqa: BLE001 - an entry of another format is a miss
            return False, None

    @contextmanager
    def _locked(self):
        from ..io import folder_lock

        with folder_lock(self.folder, "another reproduce is writing this cache", wait=True):
            yield

    def store(self, stage: str, params: dict, value) -> Path:
        """Write the entry atomically, list it in the manifest and remove the stage's older
        entries (and files of no current format, e.g. old pickles, unread)."""
        from ..io import plain_folder, regular_or_absent

        plain_folder(self.folder, create=True)
        path = self._path(stage, params)
        data = to_bytes(value)
        with self._locked():
            atomic_write(path, lambda p: p.write_bytes(data))
            entries = self.manifest()
            entries[path.name] = {"sha256": sha256_of(data), "bytes": len(data)}
            for old in list(self.folder.glob(f"{stage}-{'?' * _KEY_CHARS}.*")):
                if old != path and regular_or_absent(old):
                    old.unlink(missing_ok=True)
                    entries.pop(old.name, None)
            entries = {k: v for k, v in entries.items() if regular_or_absent(self.folder / k)}
            atomic_write_text(self.folder / MANIFEST, json.dumps(
                {"format": FORMAT, "entries": entries}, indent=1, sort_keys=True) + "\n")
        return path

    def get(self, stage: str, params: dict, compute: Callable[[], object]):
        """(value, hit): the cached value, or ``compute()`` stored for next time."""
        hit, value = self.load(stage, params)
        if hit:
            return value, True
        value = compute()
        self.store(stage, params, value)
        return value, False

    def files(self) -> list[Path]:
        """The entries listed in the manifest that exist."""
        from ..errors import FreewingError
        from ..io import regular_or_absent

        def regular(path: Path) -> bool:
            try:
                return regular_or_absent(path)
            except FreewingError:
                return False

        return [self.folder / k for k in sorted(self.manifest()) if regular(self.folder / k)]
