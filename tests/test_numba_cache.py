"""tests/conftest.py keys Numba's cache on the package sources."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import conftest
from numba.core import config


def test_session_cache_is_keyed_on_the_current_sources():
    keyed = Path(os.environ["NUMBA_CACHE_DIR"])
    key = os.environ.get("FREEWING_NUMBA_CACHE_KEY") or conftest.package_source_hash()[:20]
    assert keyed.name == f"src-{key}"
    assert Path(config.CACHE_DIR) == keyed


def test_any_source_edit_changes_the_key(tmp_path, monkeypatch):
    pkg = tmp_path / "pkg_for_cache_key"
    (pkg / "core").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "core" / "aero.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    before = conftest.package_source_hash("pkg_for_cache_key")
    assert conftest.package_source_hash("pkg_for_cache_key") == before
    (pkg / "core" / "aero.py").write_text("X = 2\n")  # same size, other content
    assert conftest.package_source_hash("pkg_for_cache_key") != before
    (pkg / "core" / "aero.py").write_text("X = 1\n")
    assert conftest.package_source_hash("pkg_for_cache_key") == before
    (pkg / "core" / "rhs.py").write_text("")  # a new module
    assert conftest.package_source_hash("pkg_for_cache_key") != before
    sys.modules.pop("pkg_for_cache_key", None)
