"""How strongly a step excites each mode: the modal decomposition of a linear step response.

For x' = A x + b u0 from x(0) = 0 with A = V diag(lambda) V^-1 and c = V^-1 b u0, the state is
x(t) = sum_i v_i c_i (exp(lambda_i t) - 1) / lambda_i (e.g. Chen, *Linear System Theory and
Design*, sec. 4.2), so output k carries the part y_k,i(t) = C_k v_i c_i (exp(lambda_i t) - 1) /
lambda_i of mode i (a complex pair counted together, 2 Re of one member). The longitudinal
subsystem is used (:func:`freewing.analysis.linearize.longitudinal`: no integrators, every
eigenvalue nonzero); its eigenvalues are named after the nearest mode of the full model
(:func:`freewing.analysis.modes.modes`).
"""

from __future__ import annotations

import numpy as np

from ..analysis.linearize import linearize, longitudinal
from ..analysis.modes import modes


def modal_parts(model, trim, input: str, amplitude: float, output: str,
                time: np.ndarray) -> dict[str, np.ndarray]:
    """{mode name: its part of the linear step response of ``output`` on ``time`` (s)} for a
    step of ``input`` by ``amplitude`` (rad or N m) at t = 0 from ``trim``; output units as
    in :data:`freewing.core.rhs.OUTPUTS` (airspeed m/s, angles rad, n_z g)."""
    full = linearize(model, trim)
    named = modes(full)
    lon = longitudinal(full)
    lam, V = np.linalg.eig(lon.A)
    c = np.linalg.solve(V, lon.B[:, lon.input_labels.index(input)] * amplitude)
    row = lon.C[lon.output_labels.index(output)] @ V
    t = np.asarray(time, float)
    parts: dict[str, np.ndarray] = {}
    for i, li in enumerate(lam):
        if li.imag < -1e-12:
            continue  # the conjugate of a pair member already counted
        near = min(named, key=lambda m: abs(complex(m.eigenvalue_real, m.eigenvalue_imag) - li))
        y = row[i] * c[i] * np.expm1(li * t) / li
        part = 2.0 * y.real if li.imag > 1e-12 else y.real
        parts[near.name] = parts.get(near.name, 0.0) + part
    return parts


def peak_part(model, trim, input: str, amplitude: float, output: str, time, mode: str) -> float:
    """max over ``time`` of |the ``mode`` part of ``output``| (output units); 0 if the model
    has no such mode."""
    part = modal_parts(model, trim, input, amplitude, output, time).get(mode)
    return 0.0 if part is None else float(np.max(np.abs(part)))
