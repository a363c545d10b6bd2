"""Integrity primitives shared by every store (the Monte Carlo and weather campaign folders,
the reproduce cache): SHA-256 of artifacts, sealed manifests validated by a pydantic schema,
and artifact names that stay inside their folder.

A *sealed* manifest carries ``manifest_sha256``, the SHA-256 of its canonical JSON (sorted
keys, no whitespace, no NaN) without that key. It is read with :func:`read_sealed`: a regular
file (no symlink, FIFO or device: :func:`freewing.io.read_regular`) of at most
:data:`MAX_MANIFEST_BYTES`, valid UTF-8 JSON, of the expected format, matching its seal and
then its schema (a pydantic model: the types and ranges of every field, the artifact names of
its file list). Anything else is a :class:`freewing.errors.StoreError` naming the file and the
remedy. The seal detects accidents (a flipped bit, a truncated write, a hand edit); it is not
keyed, so whoever can write the folder can also re-seal an edit (docs/reliability.md).
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import StoreError
from .io import atomic_write_bytes, read_regular

#: Largest manifest read, bytes (a campaign of 100 000 runs lists a few thousand chunks).
MAX_MANIFEST_BYTES = 50_000_000
#: A hex SHA-256.
HEX64 = r"^[0-9a-f]{64}$"


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def canonical(doc: dict) -> bytes:
    """The canonical JSON of ``doc`` without its seal."""
    body = {k: v for k, v in doc.items() if k != "manifest_sha256"}
    return json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False).encode()


def seal(doc: dict) -> dict:
    """``doc`` with its ``manifest_sha256``."""
    return {**doc, "manifest_sha256": sha256(canonical(doc))}


class Strict(BaseModel):
    """Base of the stores' schemas: no unknown field, no NaN or inf, no coercion of types."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class FileEntry(Strict):
    """One artifact of a manifest's file list."""

    sha256: str = Field(pattern=HEX64)
    bytes: int = Field(ge=0)


def inside(folder: Path, name: str, pattern: str) -> Path:
    """``folder / name`` for an artifact name matching ``pattern`` (a plain file name: no
    separator, no ``..``); StoreError otherwise, without touching the path."""
    if not (isinstance(name, str) and re.fullmatch(pattern, name) and "/" not in name
            and name not in (".", "..")):  # fmt: skip
        raise StoreError(folder, f"lists an artifact named {name[:80]!r}, which is not one of "
                         "its own (a path outside the folder?)", "move the folder aside and "
                         "start again in a new --out folder")  # fmt: skip
    return folder / name


def read_sealed(path: Path, fmt: int, schema: type[Strict], remedy: str) -> dict | None:
    """The verified manifest at ``path`` (module docstring) as a dict, None if absent."""
    path = Path(path)
    folder = path.parent
    try:
        raw = read_regular(path, MAX_MANIFEST_BYTES)
    except FileNotFoundError:
        return None
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise StoreError(folder, f"damaged (not valid JSON: {str(exc)[:80]})", remedy,
                         file=path) from None  # fmt: skip
    if not isinstance(doc, dict) or doc.get("format") != fmt:
        got = doc.get("format") if isinstance(doc, dict) else None
        raise StoreError(folder, f"format {str(got)[:20]!r}, expected {fmt} (written by another "
                         "freewing version, or damaged)", remedy, file=path)  # fmt: skip
    try:
        ok = doc.get("manifest_sha256") == sha256(canonical(doc))
    except (TypeError, ValueError):  # NaN or a key JSON cannot sort
        ok = False
    if not ok:
        raise StoreError(folder, "its SHA-256 does not match its content (damaged or edited)",
                         remedy, file=path)  # fmt: skip
    try:
        schema.model_validate(doc)
    except ValidationError as exc:
        err = exc.errors()[0]
        field = ".".join(str(p) for p in err["loc"]) or "(document)"
        raise StoreError(folder, f"field {field[:80]}: {err['msg']}", remedy,
                         file=path) from None  # fmt: skip
    return doc


def write_sealed(path: Path, doc: dict) -> dict:
    """Seal ``doc``, write it atomically (flushed to the disk), return the sealed doc."""
    doc = seal(doc)
    atomic_write_bytes(path, (json.dumps(doc, indent=2) + "\n").encode(), fsync=True)
    return doc
