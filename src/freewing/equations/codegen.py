"""Generate ``generated.py`` (numeric code) from the symbolic derivation.

Regenerate with ``freewing equations --regenerate`` or ``python -m freewing.equations.codegen``.
The generated functions are plain Python on float64 arrays (``math`` only), written so that
Numba compiles them unchanged (:mod:`freewing.core` does so). Each fills the coefficients, on the
basis (1, cos theta_w, sin theta_w, cos 2theta_w, sin 2theta_w), of one configuration-dependent
matrix of the derivation; they run once per configuration, and the per-step work is a short
dot product with the basis (see :mod:`freewing.core.eom`). Common subexpressions are eliminated
with :func:`sympy.cse`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .derivation import TRIG_BASIS, Derivation, derive, trig_coefficients
from .parameters import MASS_PARAMETERS

GENERATED_PATH = Path(__file__).with_name("generated.py")


class _Printer(PythonCodePrinter):
    """Python printer that writes ``math.sqrt`` etc. and plain float literals."""

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        if exp.is_Integer and 1 < int(exp) <= 4:
            b = self.parenthesize(base, 100)
            return "*".join([b] * int(exp))
        return super()._print_Pow(expr, rational)


def _function(name, doc, args, targets, exprs, unpack):
    """Source of one generated function: unpack inputs, CSE temporaries, fill ``out``."""
    printer = _Printer({"fully_qualified_modules": True})
    pairs = [(t, e) for t, e in zip(targets, exprs, strict=True) if e != 0]
    temps, reduced = sp.cse([e for _, e in pairs], symbols=sp.numbered_symbols("t"), order="none")
    lines = [f"def {name}({', '.join(args)}):", f'    """{doc}"""']
    lines += [f"    {line}" for line in unpack]
    lines.append("    out[:] = 0.0")
    lines += [f"    {sym} = {printer.doprint(val)}" for sym, val in temps]
    lines += [
        f"    out[{t}] = {printer.doprint(e)}" for (t, _), e in zip(pairs, reduced, strict=True)
    ]
    ops = sum(sp.count_ops(v) for _, v in temps) + sum(sp.count_ops(e) for e in reduced)
    lines.append("")
    return "\n".join(lines), ops


def _param_unpack(d: Derivation):
    return [f"{sym} = mp[{i}]" for i, sym in enumerate(d.params)]


def _coefficient_targets(matrix, theta_w, index_fmt, symmetric=False):
    targets, exprs = [], []
    rows, cols = matrix.shape
    for i in range(rows):
        for j in range(cols):
            if symmetric and j < i:
                continue
            coeffs = trig_coefficients(matrix[i, j], theta_w)
            for k, c in enumerate(coeffs):
                targets.append(index_fmt.format(k=k, i=i, j=j))
                exprs.append(c)
                if symmetric and j != i:
                    targets.append(index_fmt.format(k=k, i=j, j=i))
                    exprs.append(c)
    return targets, exprs


def generate_source(d: Derivation | None = None) -> str:
    """The full text of ``generated.py``."""
    d = d or derive()
    th = d.q[6]
    unpack = _param_unpack(d)
    funcs, ops = [], {}

    t, e = _coefficient_targets(d.mass_matrix, th, "{k}, {i}, {j}", symmetric=True)
    src, ops["mass_matrix_coefficients"] = _function(
        "mass_matrix_coefficients",
        "Fill out (5, 7, 7): M(theta_w) = sum_k out[k] * basis_k(theta_w), kinetic energy "
        "T = 1/2 omega^T M omega (kg, kg m, kg m^2).",
        ["mp", "out"], t, e, unpack,
    )  # fmt: skip
    funcs.append(src)

    t, e = _coefficient_targets(d.gravity_matrix, th, "{k}, {i}, {j}")
    src, ops["gravity_coefficients"] = _function(
        "gravity_coefficients",
        "Fill out (5, 7, 3): generalized gravity force F = (sum_k out[k] basis_k) @ n_f, n_f the "
        "unit gravity direction in fuselage axes (N, N m).",
        ["mp", "out"], t, e, unpack,
    )  # fmt: skip
    funcs.append(src)

    t, e = _coefficient_targets(d.first_moment, th, "{k}, {i}")
    src, ops["first_moment_coefficients"] = _function(
        "first_moment_coefficients",
        "Fill out (5, 3): first mass moment of both wing halves about the fuselage cg, fuselage "
        "axes (kg m); potential energy V = -g (m_tot z + n_f . first_moment).",
        ["mp", "out"], t, e, unpack,
    )  # fmt: skip
    funcs.append(src)

    for side, label in (("rw", "right"), ("lw", "left")):
        t, e = _coefficient_targets(d.point_jacobian[side], th, "{k}, {i}, {j}")
        src, ops[f"{label}_wing_point_jacobian_coefficients"] = _function(
            f"{label}_wing_point_jacobian_coefficients",
            f"Fill out (5, 3, 7): velocity of the point r (m, {label}-wing axes, from the hinge "
            f"point) in {label}-wing axes is (sum_k out[k] basis_k) @ omega; its transpose maps "
            "a force applied there (wing axes) to generalized forces (virtual work).",
            ["mp", "r", "out"], t, e, unpack + [f"{s} = r[{i}]" for i, s in enumerate(d.point)],
        )  # fmt: skip
        funcs.append(src)

        t, e = _coefficient_targets(d.wing_rotation[side], th, "{k}, {i}, {j}")
        src, ops[f"{label}_wing_rotation_coefficients"] = _function(
            f"{label}_wing_rotation_coefficients",
            f"Fill out (5, 3, 3): R_{side}^f = sum_k out[k] basis_k, {label}-wing-axis "
            "components to fuselage-axis components (3-1-2 rotation, paper Eq. 2).",
            ["mp", "out"], t, e, unpack,
        )  # fmt: skip
        funcs.append(src)

    header = f'''# GENERATED FILE - DO NOT EDIT.
# Generated by freewing.equations.codegen from freewing/equations/derivation.py
# with SymPy {sp.__version__}. Regenerate: `freewing equations --regenerate`
# (or `python -m freewing.equations.codegen`); tests/test_codegen.py checks it is up to date.
"""Numeric code generated from the symbolic free-wing equations of motion.

Basis: {", ".join(TRIG_BASIS)} (of theta_w). Mass-parameter vector mp: {len(MASS_PARAMETERS)}
entries, order freewing.equations.parameters.MASS_PARAMETERS. Operation counts after CSE:
''' + "\n".join(f"    {k}: {v}" for k, v in ops.items()) + '''
"""

import math  # noqa: F401

'''
    return header + "\n\n".join(funcs)


def main(argv: list[str] | None = None) -> int:
    """Write ``generated.py`` (atomically)."""
    from ..io import atomic_write_text

    atomic_write_text(GENERATED_PATH, generate_source())
    print(f"wrote {GENERATED_PATH}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
