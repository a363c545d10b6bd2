"""The equations of motion, derived symbolically (Lagrange's equations in quasi-coordinates,
SymPy, :mod:`.derivation`), generated as plain Python (:mod:`.codegen` writes
:mod:`.generated`) and exported as LaTeX (:mod:`.latex`); the mass parameters
(:mod:`.parameters`). SymPy is imported only when a derivation is asked for, so the names
below load on first use."""

from __future__ import annotations

import importlib

_EXPORTS = {
    "Derivation": "freewing.equations.derivation",
    "derive": "freewing.equations.derivation",
    "generate_source": "freewing.equations.codegen",
    "latex_document": "freewing.equations.latex",
    "MASS_PARAMETERS": "freewing.equations.parameters",
    "mass_parameters_of": "freewing.equations.parameters",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'freewing.equations' has no attribute {name!r}") from None
    return getattr(importlib.import_module(module), name)


def __dir__():
    return __all__
