"""The "Beyond the paper: microgravity in turbulence" part of ``freewing reproduce`` (issues 26
and 27, linear part): every controller design of :mod:`freewing.synthesis.study` at the level
flight design point (150 m/s, n = 1, sea level), on the aircraft file's actuators and sensors
(``[actuators]``, ``[sensors]``), the quasi-steady aerodynamic reading, in Dryden turbulence of
sigma = 1 m/s, L = 300 m (u and w gusts): sigma(n_z) and sigma(n_x) of the payload by Lyapunov
beside the full-information H2 bound for the same actuators, the order, stability, the worst
disk margin over the loop breaks, whether the design ships (stable, >= 6 dB / 35 deg at every
break) and why not. Beside them the paper's PI loops on the paper's idealised actuators
(``freewing variance``'s free + alpha + n_z configuration), the reference a ratio is taken to.
Linear verdicts: ``scripts/fly_designs.py`` flies the shipped files through whole missions
(docs/control.md).

:func:`control_study` returns result leaves ``{"value", "unit"}``, the figure (cumulative
sigma(n_z) against frequency, PNG bytes) and no files.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

from .leaves import q


def control_study(aircraft, airspeed: float = 150.0, load_factor: float = 1.0):
    """(data, figures, files) of the report section (module docstring)."""
    from ..analysis.spectra import CONFIGURATIONS, gust_models, variance_table
    from ..synthesis.figures import cumulative_figure
    from ..synthesis.study import design_point

    res = design_point(aircraft, airspeed, load_factor)
    paper = [r for r in variance_table(gust_models(aircraft, airspeed=airspeed))
             if r["configuration"] == CONFIGURATIONS[-1]]
    paper_nz = math.sqrt(sum(r["var_nz_psd"] for r in paper))
    designs = []
    for d in res.designs.values():
        v = d.verdict
        worst = (min(v.margins.values(), key=lambda m: m["disk_margin"])
                 if v.stable and v.margins else None)  # fmt: skip
        nz = v.rms["payload_n_z"] if v.stable else math.nan
        designs.append({
            "name": d.name, "method": d.method, "order": q(d.controller.nstates, "-"),
            "stable": bool(v.stable), "shipped": bool(d.shipped), "reason": d.reason,
            "sigma_nz": q(nz, "g"),
            "sigma_nx": q(v.rms["payload_n_x"] if v.stable else math.nan, "g"),
            "ratio_to_paper_pi": q(nz / paper_nz, "-"),
            "gain_margin": q(worst["gain_margin_db"] if worst else math.nan, "dB"),
            "phase_margin": q(worst["phase_margin_deg"] if worst else math.nan, "deg"),
            "worst_eigenvalue": [q(v.worst_eigenvalue.real, "1/s"),
                                 q(v.worst_eigenvalue.imag, "rad/s")]})  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        png = cumulative_figure(res, Path(tmp) / "c.png")
        png = Path(png[0] if isinstance(png, list | tuple) else png).read_bytes()
    data = {"airspeed": q(airspeed, "m/s"), "load_factor": q(load_factor, "-"),
            "sigma": q(1.0, "m/s"), "length_scale": q(300.0, "m"),
            "bound_sigma_nz": q(res.bound_rms["payload_n_z"], "g"),
            "bound_sigma_nx": q(res.bound_rms["payload_n_x"], "g"),
            "paper_pi_sigma_nz": q(paper_nz, "g"), "recommended": res.recommended,
            "designs": designs}  # fmt: skip
    return data, {"control": {"png": png}}, {}
