"""The Numba internals of freewing.core.eom are fenced: a declared, tested version range and one
clear error when the intrinsics cannot be built; the safe fallback computes the same."""

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numba
import numpy as np
import pytest

from freewing.core import eom

ROOT = Path(__file__).resolve().parents[1]


def _numba_spec() -> str:
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    (spec,) = [d for d in deps if re.match(r"numba\b", d)]
    return spec[len("numba"):].replace(" ", "")


def _version(text):
    return tuple(int(p) for p in re.findall(r"\d+", text)[:2])


def test_declared_range_is_the_fenced_one_and_holds():
    spec = _numba_spec()
    assert spec == eom.SUPPORTED_NUMBA
    lo, hi = re.fullmatch(r">=([\d.]+),<([\d.]+)", spec).groups()  # lower and upper bound
    assert _version(lo) <= _version(numba.__version__) < _version(hi)


def _import_eom(tmp_path, patch: str, env_extra=None):
    """Import freewing.core.eom in a fresh interpreter (empty Numba cache) after ``patch``."""
    code = f"import numba.np.arrayobj as A\n{patch}\nimport freewing.core.eom\n"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
           "PYTHONPATH": str(ROOT / "src"), **(env_extra or {})}  # fmt: skip
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=2400)  # hang guard: eom's kernels, cold  # fmt: skip


@pytest.mark.parametrize("patch", [
    "del A.make_array",  # an internal moved: the import fails
    "def broken(*a, **k):\n    raise TypeError('populate_array() got an unexpected keyword')\n"
    "A.populate_array = broken",  # its signature changed: building the intrinsic fails
])  # fmt: skip
def test_moved_internals_give_one_clear_error(tmp_path, patch):
    res = _import_eom(tmp_path, patch)
    assert res.returncode != 0
    last = res.stderr.strip().splitlines()[-1]
    assert "NumbaCompatibilityError" in last, res.stderr[-2000:]
    assert f"Numba {numba.__version__}" in last and eom.SUPPORTED_NUMBA in last
    assert "FREEWING_SAFE_KERNELS=1" in last


@pytest.mark.slow
def test_safe_kernels_compute_the_same(tmp_path):
    """FREEWING_SAFE_KERNELS=1 builds the same kernels without the intrinsics and gives the
    same derivatives and outputs."""
    import freewing as fw

    model = fw.FreeWing(fw.Aircraft.reference())
    x = np.array([0, 0, -100, 0.01, 0.05, 0.02, 0.03, 149.0, 0.5, 3.0, 0.01, 0.02, -0.01, 0.1])
    inp = fw.Inputs(elevator=0.01, thrust=500.0, hinge_moment=40.0, gust=(1.0, 0.0, 0.5))
    xdot, out = model.evaluate(x, inp)
    code = ("import json, numpy as np, freewing as fw\n"
            "m = fw.FreeWing(fw.Aircraft.reference())\n"
            f"xd, o = m.evaluate(np.array({x.tolist()}), fw.Inputs(elevator=0.01, thrust=500.0,"
            " hinge_moment=40.0, gust=(1.0, 0.0, 0.5)))\n"
            "import freewing.core.eom as e; assert e.SAFE_KERNELS\n"
            "print(json.dumps([list(map(float, xd)), float(o['n_z'])]))\n")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "FREEWING_SAFE_KERNELS": "1",
           "PYTHONPATH": str(ROOT / "src")}  # fmt: skip
    # hang guard: every kernel compiled cold with the safe (bounds-checked) build
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=3600)  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    import json

    xd_safe, nz_safe = json.loads(res.stdout.strip().splitlines()[-1])
    np.testing.assert_array_equal(xd_safe, xdot)
    assert nz_safe == out["n_z"]
