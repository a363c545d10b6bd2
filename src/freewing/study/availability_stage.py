"""The "Beyond the paper: availability over the turbulence climatology" part of ``freewing
reproduce`` (issue 28): the MIL-F-8785C turbulence by altitude, a small plan over altitude
per control design (:func:`freewing.campaigns.availability_plan.plan_altitudes`: the best
calm entry per altitude, its availability and expected reduced-g time), and the gust
variances with thrust frozen (the paper's Fig. 10 reading) beside thrust holding n_x, whole
and within the band a 20 s arc sees. :func:`availability_study` returns result leaves
``{"value", "unit"}``, the figure (PNG bytes) and no files; docs/availability.md has the
larger campaign.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

#: Altitudes (m) of the turbulence table of the section.
TABLE_ALTITUDES = (500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0, 10000.0)
#: Levels (exceedance probabilities) of that table.
TABLE_LEVELS = (1e-1, 1e-2, 1e-3, 1e-5)


def _leaf(value, unit: str) -> dict:
    if isinstance(value, float) and not math.isfinite(value):
        value = None
    return {"value": value, "unit": unit}


def availability_study(aircraft, altitudes=(1000.0, 4000.0, 8000.0), runs: int = 4,
                       eas=(80.0, 100.0), angles_deg=(30.0, 45.0, 60.0),
                       cases=("alpha+nz", "fixed"), weight: float = 0.05):
    """(data, figures, files) of the report section (module docstring)."""
    import numpy as np

    from ..analysis.spectra import (
        FLIGHT_BAND,
        band_variance_table,
        gust_models,
        variance_table,
    )
    from ..campaigns.availability_plan import plan_altitudes, plot_plan_altitudes
    from ..environment import turbulence_climate as tc

    climate = [{"altitude": _leaf(h, "m"),
                "turbulence_probability": _leaf(tc.turbulence_probability(h), "-"),
                "sigma_w": [_leaf(tc.sigma_w(h, p), "m/s") for p in TABLE_LEVELS],
                "L_w": _leaf(tc.turbulence_field(h, 1e-2).L_w, "m"),
                "thrust": _leaf(aircraft.propulsion.thrust_available(h), "N")}
               for h in TABLE_ALTITUDES]  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        plan = plan_altitudes(Path(tmp), altitudes, cases, runs, eas, angles_deg,
                              engine="serial", mission={"aircraft": aircraft},
                              weight=weight)  # fmt: skip
        png = plot_plan_altitudes(plan, Path(tmp) / "f.png").read_bytes()
    rows = {}
    for case, c in plan["cases"].items():
        rows[case] = [{
            "altitude": _leaf(r["altitude_m"], "m"), "status": r["status"],
            "airspeed": _leaf(r["airspeed"], "m/s"),
            "gamma_entry_deg": _leaf(r["gamma_entry_deg"], "deg"),
            "calm_time": _leaf(r["calm_time_s"], "s"),
            "availability": _leaf(r["availability"], "-"),
            "availability_ci": [_leaf(x, "-") for x in (r["availability_ci"] or (None, None))],
            "expected_time": _leaf(r["expected_time_s"], "s"),
            "expected_time_ci": [_leaf(x, "s") for x in (r["expected_time_ci"] or (None, None))],
        } for r in c["rows"]]  # fmt: skip
    gust = {}
    for thrust in ("frozen", "held"):
        m = gust_models(aircraft, thrust=thrust)
        whole = {(r["configuration"], r["gust"]): r for r in variance_table(m)}
        gust[thrust] = [{
            "configuration": r["configuration"], "gust": r["gust"],
            "sigma_nx": _leaf(float(np.sqrt(whole[r["configuration"], r["gust"]][
                "var_nx_lyapunov"])), "g"),
            "sigma_nz": _leaf(float(np.sqrt(whole[r["configuration"], r["gust"]][
                "var_nz_lyapunov"])), "g"),
            "sigma_nx_band": _leaf(float(np.sqrt(r["var_nx_band"])), "g"),
            "sigma_nz_band": _leaf(float(np.sqrt(r["var_nz_band"])), "g"),
        } for r in band_variance_table(m)]  # fmt: skip
    data = {"climate": climate, "levels": [_leaf(p, "-") for p in TABLE_LEVELS],
            "plan": rows, "runs": _leaf(runs, "-"), "weight": _leaf(weight, "-"),
            "threshold": _leaf(plan["threshold_s"], "s"),
            "tolerance": _leaf(plan["tolerance_g"], "g"),
            "band": [_leaf(x, "m") for x in plan["band_m"]],
            "omega_min": _leaf(float(FLIGHT_BAND), "rad/s"),
            "gust": gust}  # fmt: skip
    return data, {"availability": {"png": png}}, {}
