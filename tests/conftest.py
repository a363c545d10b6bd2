"""Test-session set-up: Numba's on-disk cache keyed on the package sources.

Numba's cache (``cache=True``) is keyed on the source file of each kernel (its path, size and
modification time). A kernel that inlines functions from another module (``free_wing_rhs``
inlines :mod:`freewing.core.aero` and :mod:`freewing.core.eom`) is not recompiled when only that
other module changes, so a local run after editing ``core/`` could test stale machine code.
Here, before anything imports ``freewing`` (and so Numba's compiled kernels), ``NUMBA_CACHE_DIR``
is set to a directory named after a SHA-256 of every source file of the package that will be
imported: any edit anywhere in the package gives a fresh cache, an unchanged tree reuses its own.
Subprocesses started by the tests (CLI, Dask workers) inherit the variable.

A ``NUMBA_CACHE_DIR`` set by the user is kept as the parent of the keyed directories. Keyed
directories unused for a week are removed. ``FREEWING_NUMBA_CACHE_KEY`` replaces the hash by a
fixed key: only for tools that change pure-Python modules alone and know the kernels are
unchanged (scripts/mutation.py on ``analysis/``).
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import shutil
import sys
import time
from pathlib import Path

#: Keyed cache directories not touched for this long are deleted (s).
STALE_AFTER = 7 * 24 * 3600.0


def package_source_hash(package: str = "freewing") -> str:
    """SHA-256 (hex) over the relative paths and contents of every ``.py`` file of ``package``
    as it will be imported (found without importing it)."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError(f"package {package!r} not found on sys.path")
    root = Path(next(iter(spec.submodule_search_locations)))
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def _cache_root() -> Path:
    base = os.environ.get("FREEWING_NUMBA_CACHE_ROOT") or os.environ.get("NUMBA_CACHE_DIR")
    if base:
        return Path(base)
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "freewing" / "numba"


def _prune(root: Path, keep: Path) -> None:
    now = time.time()
    for child in root.glob("src-*"):
        try:
            if child != keep and now - child.stat().st_mtime > STALE_AFTER:
                shutil.rmtree(child, ignore_errors=True)
        except OSError:
            pass


def _key_numba_cache() -> None:
    if "freewing.core.eom" in sys.modules:
        raise RuntimeError("freewing's kernels were imported before tests/conftest.py could key "
                           "Numba's cache")
    root = _cache_root()
    # remember the root for subprocesses, which see NUMBA_CACHE_DIR already keyed
    os.environ["FREEWING_NUMBA_CACHE_ROOT"] = str(root)
    key = os.environ.get("FREEWING_NUMBA_CACHE_KEY") or package_source_hash()[:20]
    keyed = root / f"src-{key}"
    keyed.mkdir(parents=True, exist_ok=True)
    os.utime(keyed)
    os.environ["NUMBA_CACHE_DIR"] = str(keyed)
    if "numba" in sys.modules:  # imported by a plugin: make it read the variable again
        from numba.core import config

        config.reload_config()
    _prune(root, keyed)


_key_numba_cache()


import pytest  # noqa: E402  (after the cache is keyed, so that nothing imports Numba before)


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory) -> Path:
    """The folder of one ``reproduce`` run of the reference study (report.html, results.json),
    shared by the tests that read the report (the browser test, the README's examples)."""
    from freewing.report.reproduce import reproduce

    out = tmp_path_factory.mktemp("reproduced") / "results"
    reproduce(out=out)
    return out
