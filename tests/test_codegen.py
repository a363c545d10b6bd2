"""The committed generated code is what the derivation generates, and importing freewing does
not run SymPy."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import sympy as sp

from freewing.equations import codegen, generated
from freewing.equations.derivation import derive, trig_coefficients


def test_regeneration_reproduces_committed_module():
    source = codegen.generate_source()
    committed = codegen.GENERATED_PATH.read_text()
    header_version = f"with SymPy {sp.__version__}."
    if header_version in committed:
        assert source == committed, "run `freewing equations --regenerate`"
    else:  # another SymPy version may order CSE temporaries differently: compare numerically
        ns: dict = {}
        exec(compile(source, "<regenerated>", "exec"), ns)
        rng = np.random.default_rng(0)
        mp = rng.normal(size=25)
        for name in ("mass_matrix_coefficients", "gravity_coefficients"):
            a, b = np.empty((5, 7, 7 if "mass" in name else 3)), None
            b = np.empty_like(a)
            getattr(generated, name)(mp, a)
            ns[name](mp, b)
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)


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
