"""The committed generated code is what the derivation generates, and importing freewing does
not run SymPy."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import sympy as sp

from freewing.equations import codegen, generated
from freewing.equations.derivation import derive, trig_coefficients

#: Output shape of every generated function (its last argument); a function missing here fails
#: the test below, so a new one cannot escape the comparison.
OUTPUT_SHAPES = {
    "mass_matrix_coefficients": (5, 7, 7),
    "gravity_coefficients": (5, 7, 3),
    "first_moment_coefficients": (5, 3),
    "right_wing_point_jacobian_coefficients": (5, 3, 7),
    "left_wing_point_jacobian_coefficients": (5, 3, 7),
    "right_wing_rotation_coefficients": (5, 3, 3),
    "left_wing_rotation_coefficients": (5, 3, 3),
}


def _functions(namespace) -> set[str]:
    return {k for k, v in vars(namespace).items() if callable(v) and k.endswith("_coefficients")}


def test_regeneration_reproduces_committed_module():
    """Textually when the SymPy version is the one that wrote the file; always numerically, for
    every generated function (another SymPy version may order CSE temporaries differently)."""
    source = codegen.generate_source()
    committed = codegen.GENERATED_PATH.read_text()
    if f"with SymPy {sp.__version__}." in committed:
        assert source == committed, "run `freewing equations --regenerate`"
    ns: dict = {}
    exec(compile(source, "<regenerated>", "exec"), ns)
    regenerated = type("Regenerated", (), {k: staticmethod(v) for k, v in ns.items()
                                           if callable(v)})  # fmt: skip
    assert _functions(generated) == set(OUTPUT_SHAPES) == _functions(regenerated)
    rng = np.random.default_rng(0)
    for trial in range(3):
        mp = rng.normal(size=25)
        r = rng.normal(size=3)
        for name, shape in OUTPUT_SHAPES.items():
            args = (mp, r) if "point_jacobian" in name else (mp,)
            a, b = np.full(shape, np.nan), np.full(shape, np.nan)
            getattr(generated, name)(*args, a)
            ns[name](*args, b)
            assert np.all(np.isfinite(a)), name  # every entry written
            # same expressions, possibly another CSE order: round-off only
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13 * np.abs(a).max(),
                                       err_msg=f"{name} (trial {trial})")


def test_trig_coefficients_reconstruct_mass_matrix():
    d = derive()
    th = d.q[6]
    rng = np.random.default_rng(1)
    subs = {s: rng.uniform(0.2, 1.0) for s in d.params}
    for i, j in [(0, 6), (3, 3), (4, 6), (2, 5), (6, 6)]:
        e = d.mass_matrix[i, j]
        coeffs = trig_coefficients(e, th)
        for t in (0.3, -1.1):
            basis = [1, np.cos(t), np.sin(t), np.cos(2 * t), np.sin(2 * t)]
            val = float(e.subs(subs).subs(th, t))
            rec = sum(float(c.subs(subs)) * b for c, b in zip(coeffs, basis, strict=True))
            assert abs(val - rec) < 1e-12 * (1 + abs(val))


def test_import_does_not_run_sympy():
    code = (
        "import sys, freewing as fw; fw.STATE_NAMES; fw.FreeWing; fw.Aircraft.reference();"
        "assert 'sympy' not in sys.modules, 'sympy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
