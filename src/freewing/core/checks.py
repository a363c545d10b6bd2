"""Length checks of the compiled kernels' vector arguments.

Numba does no bounds checking: a kernel given a control vector or a diagnostics array that is
too short reads past its end (garbage in the loads) or writes past it (heap corruption, seen
as ``free(): invalid pointer`` when the interpreter exits). The public kernels that Python
code calls (:func:`freewing.core.aero.aero_forces`, :func:`freewing.core.rhs.free_wing_rhs`,
:func:`freewing.core.rhs.free_wing_outputs`) therefore compare the lengths of their vector
arguments (state, controls, aerodynamic parameters, outputs, diagnostics, forces, payload
point) with the lengths they index, once per call, and raise :class:`KernelArgumentError` (a
``ValueError``) that names the kernel, each wrong argument, its length and the required one.
The coefficient stacks (MC, GC, JRC, JLC, RRC, RLC) are not checked: they are built with their
fixed shapes by :class:`freewing.model.ModelArrays`, and comparing their 18 dimensions as well
cost ~20 ns per call (docs/performance.md), against nothing measurable for the vectors.

The compiled code only compares integers and, if one differs, raises the exception with the
tuples of lengths passed and required; the message is formatted in Python, by the exception
class. Measured (docs/performance.md): formatting it in compiled code (``str(int)``, string
concatenation) made each kernel's first compilation ~5 s longer, and calling a compiled
checking function on the cold path, rather than raising in the kernel itself, cost 30-40 ns
per call.
"""

from __future__ import annotations

from ..errors import FreewingError

#: Kernels that check their arguments (the first argument of :class:`KernelArgumentError`).
KERNELS: tuple[str, ...] = ("aero_forces", "free_wing_rhs", "free_wing_outputs",
                            "free_wing_rhs_unsteady")  # fmt: skip
AERO_FORCES, FREE_WING_RHS, FREE_WING_OUTPUTS, FREE_WING_RHS_UNSTEADY = range(len(KERNELS))
#: The vector arguments each kernel checks, in the order of its tuples of lengths.
ARGUMENTS: tuple[tuple[str, ...], ...] = (
    ("x", "ctrl", "ap", "F", "F_wdot", "diag"),
    ("x", "ctrl", "ap", "xdot", "diag"),
    ("x", "ctrl", "ap", "payload", "xdot", "diag", "out"),
    ("x", "ctrl", "ap", "xdot", "diag", "lag", "lag_dot", "lag_ss"),
)


class KernelArgumentError(FreewingError, ValueError):
    """Vector arguments of a compiled kernel have the wrong length.

    Raised from compiled code as ``KernelArgumentError(kernel, lengths, required)``: ``kernel``
    indexes :data:`KERNELS`; ``lengths`` and ``required`` are the tuples of the arguments'
    lengths (in the order of :data:`ARGUMENTS` [kernel]) as passed and as indexed. The message
    names every argument whose length differs; ``wrong`` maps those names to (length,
    required length)."""

    def __init__(self, kernel, lengths, required):
        self.kernel = KERNELS[kernel]
        self.lengths, self.required = tuple(lengths), tuple(required)
        self.wrong = {name: (n, need)
                      for name, n, need in zip(ARGUMENTS[kernel], lengths, required, strict=True)
                      if n != need}  # fmt: skip
        parts = [f"{name} has length {n}, needs {need}" for name, (n, need) in self.wrong.items()]
        super().__init__(f"{self.kernel}: " + "; ".join(parts))

    def __reduce__(self):  # picklable (e.g. from a Dask worker) despite the custom __init__
        return (KernelArgumentError, (KERNELS.index(self.kernel), self.lengths, self.required))
