"""Per-stage result cache of ``freewing reproduce``, under ``<out>/.cache``.

A stage's key is the SHA-256 of a canonical JSON of: the stage name, the aircraft's content
hash (:meth:`freewing.config.Aircraft.content_hash`), ``freewing.__version__``, a hash of every
source file of the installed package (:func:`source_hash`; editing any module invalidates
every stage) and the stage's parameters. One pickle per stage, ``<stage>-<key[:20]>.pkl``,
written atomically; writing a stage's new entry removes its older ones. A file that cannot be
read back (truncated, or written by an incompatible version) is a miss, not an error.

The pickles are trusted: they are this program's own output in the user's own folder.
"""

from __future__ import annotations

import hashlib
import json
import pickle
from collections.abc import Callable
from pathlib import Path

from ..io import atomic_write

_PACKAGE = Path(__file__).resolve().parents[1]
_KEY_CHARS = 20  # hex digits of the key in an entry's file name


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


class StageCache:
    """Cache of stage results in ``folder``; ``base`` holds the key parts common to every stage
    (aircraft hash, version, source hash); ``fresh`` ignores (and then replaces) entries."""

    def __init__(self, folder: Path, base: dict, fresh: bool = False):
        self.folder = Path(folder)
        self.base = dict(base)
        self.fresh = bool(fresh)

    def _path(self, stage: str, params: dict) -> Path:
        return self.folder / f"{stage}-{stage_key(stage, self.base, params)[:_KEY_CHARS]}.pkl"

    def load(self, stage: str, params: dict):
        """(True, value) for a readable entry, else (False, None)."""
        path = self._path(stage, params)
        if self.fresh or not path.is_file():
            return False, None
        try:
            with open(path, "rb") as f:
                return True, pickle.load(f)
        except Exception:  # any unreadable entry is a miss
            return False, None

    def store(self, stage: str, params: dict, value) -> Path:
        """Write the entry atomically and remove the stage's older entries."""
        self.folder.mkdir(parents=True, exist_ok=True)
        path = self._path(stage, params)
        data = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        atomic_write(path, lambda p: p.write_bytes(data))
        for old in self.folder.glob(f"{stage}-{'?' * _KEY_CHARS}.pkl"):
            if old != path:
                old.unlink(missing_ok=True)
        return path

    def get(self, stage: str, params: dict, compute: Callable[[], object]):
        """(value, hit): the cached value, or ``compute()`` stored for next time."""
        hit, value = self.load(stage, params)
        if hit:
            return value, True
        value = compute()
        self.store(stage, params, value)
        return value, False
