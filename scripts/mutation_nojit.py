"""pytest plugin for the mutation runs (scripts/mutation.py): with NUMBA_DISABLE_JIT=1, gives
the two Numba intrinsics of freewing.core.eom a pure-Python meaning, so the kernels run as
plain Python and a mutant needs no recompilation.

``borrow(a)`` is ``a`` itself and ``stack_empty(rows, cols)`` a fresh ``np.empty``: the same
values the compiled intrinsics produce (a view without its owner; uninitialised stack memory).
Loaded with ``-p mutation_nojit`` before any test module imports freewing. An intrinsic
without a pure-Python meaning here stops the run with its name, never silently.
"""

from __future__ import annotations

import os

import numpy as np

if os.environ.get("NUMBA_DISABLE_JIT") == "1":
    import numba.extending

    _PURE = {
        "borrow": lambda array: array,
        "stack_empty": lambda rows, cols: np.empty((rows, cols)),
    }
    _intrinsic = numba.extending.intrinsic

    def _pure_intrinsic(*args, **kwargs):
        if len(args) == 1 and callable(args[0]) and not kwargs:
            name = args[0].__name__
            if name not in _PURE:
                raise RuntimeError(f"scripts/mutation_nojit.py: intrinsic {name!r} has no "
                                   "pure-Python version; add one to _PURE")
            return _PURE[name]
        return _intrinsic(*args, **kwargs)

    numba.extending.intrinsic = _pure_intrinsic
