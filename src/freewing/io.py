"""File primitives of every output and store: atomic writes (a temporary name in the target
folder, then a rename, so an interrupted or failing run never leaves a half-written file),
and reads, appends and locks that never follow a symlink nor open a FIFO, device or socket.

What they refuse (each a :class:`freewing.errors.StoreError` naming the folder, the file, the
problem and the remedy):

- a target that exists and is not a regular file (a symlink, a folder, a FIFO, a device, a
  socket): an atomic write never replaces a device node or the file a symlink points to; a
  name is either a new name or a regular file;
- reading, appending to or locking such a file (``O_NOFOLLOW | O_NONBLOCK``, then ``fstat``:
  a symlink named ``.lock`` or ``log.jsonl`` is never followed, a FIFO never blocks);
- a full disk or a read-only folder while writing: the temporary file is removed and the
  error says which folder needs space or permission.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

from .errors import FreewingError, StoreError

_NOT_REGULAR = "remove or rename it: freewing writes and reads only regular files there"


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a folder"),
                       (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def regular_or_absent(path: str | Path) -> bool:
    """True if ``path`` is a regular file (not a symlink), False if nothing is there;
    StoreError for anything else."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return False
    except OSError as exc:
        raise StoreError(path.parent, f"cannot inspect ({exc.strerror})", "check the folder's "
                         "permissions", file=path) from None  # fmt: skip
    if not stat.S_ISREG(st.st_mode):
        raise StoreError(path.parent, f"is {_kind(st.st_mode)}, not a regular file",
                         _NOT_REGULAR, file=path)  # fmt: skip
    return True


def plain_folder(path: str | Path, create: bool = False) -> Path:
    """``path`` as a real folder (not a symlink; created with its parents if ``create``);
    StoreError if something else is there. For the folders a store makes inside its own
    (``.cache``): a symlink there would put entries outside the store."""
    path = Path(path)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        if not create:
            raise StoreError(path.parent, "missing", "run the command that creates it",
                             file=path) from None  # fmt: skip
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(path.parent, f"cannot create the folder ({exc.strerror})",
                             "check the permissions and free space", file=path) from None
        return path
    if not stat.S_ISDIR(st.st_mode):
        raise StoreError(path.parent, f"is {_kind(st.st_mode)} where a folder belongs",
                         "remove or rename it (it is not followed)", file=path)  # fmt: skip
    return path


def _write_failed(path: Path, exc: OSError) -> StoreError:
    folder = path.parent
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return StoreError(folder, "no space left on the device while writing", "free some "
                          "space and run the same command again (nothing half-written was "
                          "kept)", file=path)  # fmt: skip
    return StoreError(folder, f"cannot write ({exc.strerror or exc})", "check the folder's "
                      "permissions and free space", file=path)  # fmt: skip


def atomic_write(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp_path)`` then rename tmp_path to ``path`` (module docstring). Raises
    FreewingError naming the path if the folder is missing or not writable, StoreError if
    ``path`` is there but not a regular file or the disk fills."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise FreewingError(f"{path}: folder {folder} does not exist")
    regular_or_absent(path)
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise FreewingError(f"{path}: cannot write in {folder} ({exc.strerror})") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        os.chmod(tmp_path, 0o644)
        regular_or_absent(path)  # nothing else put there meanwhile
        os.replace(tmp_path, path)
    except OSError as exc:
        tmp_path.unlink(missing_ok=True)
        raise _write_failed(path, exc) from None
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return path


def atomic_write_bytes(path: str | Path, data: bytes, fsync: bool = False) -> Path:
    """Write bytes atomically; ``fsync``: flushed to the disk before the rename."""

    def write(p: Path) -> None:
        with open(p, "wb") as f:
            f.write(data)
            if fsync:
                f.flush()
                os.fsync(f.fileno())

    return atomic_write(path, write)


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write text atomically (UTF-8)."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _open_regular(path: Path, flags: int, mode: int = 0o644) -> int:
    """A descriptor of regular file ``path`` opened without following a symlink or blocking on
    a FIFO; StoreError otherwise."""
    try:
        fd = os.open(path, flags | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, mode)
    except FileNotFoundError:
        raise
    except OSError as exc:
        if exc.errno in (errno.ELOOP, errno.EISDIR, errno.ENXIO):
            regular_or_absent(path)  # names what is there
        if exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES):
            raise _write_failed(path, exc) from None
        raise StoreError(path.parent, f"cannot open ({exc.strerror})", _NOT_REGULAR,
                         file=path) from None  # fmt: skip
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        os.close(fd)
        raise StoreError(path.parent, f"is {_kind(st.st_mode)}, not a regular file",
                         _NOT_REGULAR, file=path)  # fmt: skip
    os.set_blocking(fd, True)
    return fd


def read_regular(path: str | Path, max_bytes: int | None = None) -> bytes:
    """The bytes of regular file ``path`` (FileNotFoundError if absent; StoreError if it is
    not a regular file, unreadable or larger than ``max_bytes``)."""
    path = Path(path)
    fd = _open_regular(path, os.O_RDONLY)
    with os.fdopen(fd, "rb") as f:
        try:
            data = f.read() if max_bytes is None else f.read(max_bytes + 1)
        except OSError as exc:
            raise StoreError(path.parent, f"cannot read ({exc.strerror})", _NOT_REGULAR,
                             file=path) from None  # fmt: skip
    if max_bytes is not None and len(data) > max_bytes:
        raise StoreError(path.parent, f"larger than the {max_bytes} bytes it may have",
                         "it is not one freewing wrote: remove it", file=path)  # fmt: skip
    return data


def append_line(path: str | Path, line: str) -> None:
    """Append one line to regular file ``path`` (created if absent), flushed to the disk."""
    path = Path(path)
    fd = _open_regular(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
    try:
        os.write(fd, (line + "\n").encode("utf-8"))
        os.fsync(fd)
    except OSError as exc:
        raise _write_failed(path, exc) from None
    finally:
        os.close(fd)


@contextlib.contextmanager
def folder_lock(folder: str | Path, busy: str, wait: bool = False):
    """Hold the advisory lock ``folder/.lock`` (flock, never following a symlink, never
    truncating: the file's content is not used); StoreError with ``busy`` if another process
    holds it, unless ``wait`` (then wait for it)."""
    path = Path(folder) / ".lock"
    fd = _open_regular(path, os.O_RDWR | os.O_CREAT)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            raise StoreError(folder, busy, "wait for it to finish, or use another --out folder"
                             ) from None  # fmt: skip
        yield path
    finally:
        os.close(fd)  # releases the lock


def json_safe(obj):
    """``obj`` with NaN/inf floats as None and NumPy scalars as Python numbers, recursively
    through dicts, lists and tuples: strict JSON (``json.dumps(..., allow_nan=False)``)."""
    import math

    import numpy as np

    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    return obj
