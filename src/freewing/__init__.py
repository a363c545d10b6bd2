"""freewing: flight dynamics of free-wing aircraft.

Public API (imported lazily so that ``import freewing`` stays fast and never runs SymPy)::

    import freewing as fw
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac)
    xdot = model.derivatives(x, fw.Inputs(elevator=0.0, thrust=0.0, hinge_moment=0.0))
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_EXPORTS = {
    "Aircraft": "freewing.config",
    "ConfigError": "freewing.errors",
    "FreewingError": "freewing.errors",
    "FreeWing": "freewing.model",
    "Inputs": "freewing.model",
    "STATE_NAMES": "freewing.model",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str):
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'freewing' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__
