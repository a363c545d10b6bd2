"""Compiled kernels (Numba) on plain arrays: the equations of motion (:mod:`.eom`), the
aerodynamic loads (:mod:`.aero`) and the full right-hand side with its outputs (:mod:`.rhs`).
Internal: use :class:`freewing.FreeWing` above them."""
