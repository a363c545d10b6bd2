"""Replacing a report folder in one step: build the new set in a staging folder beside it, then
swap the two by one atomic rename.

:func:`publish` writes ``files`` ({relative path: bytes}) and ``manifest.json`` (their SHA-256
and sizes) into ``.<name>.staging-<pid>-<random>`` in the folder's parent, hard-links into it
what the old folder holds besides a report set (the stage cache ``.cache`` and any file of the
user's), and exchanges it with the folder: on Linux with ``renameat2(RENAME_EXCHANGE)``, else
by two renames (the folder briefly at ``.<name>.old-<pid>-*``, which :func:`clean_up` puts back
if the run was killed in between). A reader therefore sees the old complete set or the new
complete set. :func:`clean_up`, called before a run, removes staging folders and temporary
files left by killed runs (those of processes still alive are kept).

:func:`verify` checks a folder against its manifest (used by tests and by users who want to
know that a report folder is whole).
"""

from __future__ import annotations

import ctypes
import errno
import hashlib
import json
import os
import shutil
import stat
import tempfile
from pathlib import Path

from ..errors import FreewingError

MANIFEST = "manifest.json"
#: Entries of a report folder that belong to the report set (replaced by every run).
REPORT_SET = ("report.html", "results.json", MANIFEST, "figures", "data")
CACHE = ".cache"
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _exchange(a: Path, b: Path) -> bool:
    """Swap the directory entries ``a`` and ``b`` atomically; False if the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    rc = fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _link_tree(src: Path, dst: Path) -> None:
    """Hard-link (or, across file systems, copy) ``src`` to ``dst``, symlinks kept."""

    def link(s, d):
        try:
            os.link(s, d)
        except OSError:
            shutil.copy2(s, d)

    if src.is_symlink():
        os.symlink(os.readlink(src), dst)
    elif src.is_dir():
        shutil.copytree(src, dst, symlinks=True, copy_function=link)
    else:
        link(src, dst)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _owner_pid(name: str) -> int | None:
    """The pid in ``.<name>.staging-<pid>-*`` / ``.<name>.old-<pid>-*``, else None."""
    try:
        return int(name.rsplit(".", 1)[1].split("-")[1])
    except (IndexError, ValueError):
        return None


def _leftovers(out: Path, kind: str) -> list[Path]:
    return [p for p in out.parent.glob(f".{out.name}.{kind}-*")
            if p.is_dir() and not _alive(_owner_pid(p.name) or -1)]  # fmt: skip


def clean_up(out: Path) -> list[Path]:
    """Restore a folder a killed run left moved aside, remove staging folders and temporary
    files of killed runs; the removed paths."""
    out = Path(out)
    removed = []
    if not out.exists():
        olds = sorted(_leftovers(out, "old"), key=lambda p: p.stat().st_mtime)
        if olds:
            os.rename(olds[-1], out)
    for p in _leftovers(out, "staging") + _leftovers(out, "old"):
        shutil.rmtree(p, ignore_errors=True)
        removed.append(p)
    if out.is_dir():
        for sub in (out, out / "figures", out / "data", out / CACHE):
            for tmp in sub.glob(".*.tmp") if sub.is_dir() else ():
                tmp.unlink(missing_ok=True)
                removed.append(tmp)
    return removed


def manifest_of(files: dict[str, bytes], meta: dict) -> dict:
    """The manifest document of a report set."""
    return {"format": 1, **meta,
            "files": {k: {"sha256": _sha256(v), "bytes": len(v)} for k, v in sorted(files.items())}}


def refuse_foreign(out: Path) -> None:
    """StoreError unless every entry of ``out`` under a report-set name (:data:`REPORT_SET`)
    was written by a report run: a folder without a report manifest holds none of those
    names, and with one every file under figures/ and data/ and every top-level report file
    is listed in it. So a Monte Carlo folder, or a user's ``data/mine.txt``, is never replaced
    or deleted by ``reproduce --out``."""
    from ..errors import StoreError
    from ..io import read_regular

    out = Path(out)
    remedy = "give reproduce a folder of its own (a new --out), or move that content away"
    present = [n for n in REPORT_SET if os.path.lexists(out / n)]
    if not present:
        return
    try:
        doc = json.loads(read_regular(out / MANIFEST, 50_000_000).decode("utf-8"))
        listed = set(doc["files"]) if doc.get("format") == 1 and "source_hash" in doc else None
    except FileNotFoundError:
        listed = None
    except (StoreError, ValueError, KeyError, TypeError, AttributeError):
        listed = None
    if listed is None:
        raise StoreError(out, f"holds {present[0]} but no report manifest of freewing "
                         "reproduce (another command's folder, or your files)", remedy)
    for sub in ("figures", "data"):
        if os.path.islink(out / sub) or (os.path.lexists(out / sub) and not (out / sub).is_dir()):
            raise StoreError(out, f"{sub} is not a folder a report run wrote", remedy,
                             file=out / sub)  # fmt: skip
        for p in (out / sub).rglob("*") if (out / sub).is_dir() else ():
            rel = p.relative_to(out).as_posix()
            if (p.is_symlink() or not p.is_dir()) and rel not in listed:
                raise StoreError(out, "not written by a report run (not in its manifest), and "
                                 "a run replaces that folder whole", remedy, file=p)  # fmt: skip


def publish(out: Path, files: dict[str, bytes], meta: dict) -> Path:
    """Replace the report set of folder ``out`` by ``files`` in one step (module docstring)."""
    out = Path(out).absolute()
    if out.is_symlink():  # swap the folder it points to, keep the link
        out = out.resolve()
    parent = out.parent
    try:
        staging = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.staging-{os.getpid()}-"))
    except OSError as exc:
        raise FreewingError(f"--out {out}: cannot write in {parent} ({exc.strerror}); the "
                            "report is built beside the folder and swapped in") from None
    try:
        # the folder keeps its mode (a 0700 folder stays private)
        os.chmod(staging, stat.S_IMODE(out.stat().st_mode) if out.is_dir() else 0o755)
        if out.is_dir():
            for entry in out.iterdir():
                if entry.name not in REPORT_SET and not entry.name.endswith(".tmp") \
                        and entry.name != ".lock":
                    _link_tree(entry, staging / entry.name)
        try:
            for rel, blob in files.items():
                path = staging / rel
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(blob)
            doc = manifest_of(files, meta)
            (staging / MANIFEST).write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
        except OSError as exc:  # a full disk, say: the old set stays, the staging goes
            from ..errors import StoreError

            raise StoreError(parent, f"cannot write the new report set ({exc.strerror or exc})",
                             f"free some space and run again; {out} still holds the previous "
                             "report", file=staging) from None  # fmt: skip
        out.mkdir(exist_ok=True)
        if not _exchange(staging, out):
            old = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.old-{os.getpid()}-"))
            os.rmdir(old)
            os.rename(out, old)
            os.rename(staging, out)
            staging = old
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return out


def verify(out: Path) -> dict:
    """The manifest of ``out`` after checking that the folder holds exactly the files it lists
    under figures/ and data/, with their SHA-256; raises FreewingError naming the first
    difference."""
    out = Path(out)
    try:
        doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
        listed = doc["files"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise FreewingError(f"{out / MANIFEST}: unreadable ({exc})") from None
    present = {p.relative_to(out).as_posix() for sub in ("figures", "data")
               for p in (out / sub).rglob("*") if p.is_file()}
    present |= {n for n in ("report.html", "results.json") if (out / n).is_file()}
    if present != set(listed):
        raise FreewingError(f"{out}: files {sorted(present ^ set(listed))} differ from "
                            f"{MANIFEST}")  # fmt: skip
    for rel, info in listed.items():
        if _sha256((out / rel).read_bytes()) != info["sha256"]:
            raise FreewingError(f"{out / rel}: SHA-256 differs from {MANIFEST}")
    return doc
