"""Mission planning: the reduced-g time a mission gives against its start airspeed and entry
angle, for an aircraft and a target level, and the plan that gives the most within the limits.

Every grid point is a whole mission on the full nonlinear model (:func:`freewing.scenarios.
mission_flight.fly`). A point whose entry angle cannot be reached before a limit
(:meth:`~freewing.scenarios.mission.MissionSpec.check`) is listed with the reason and not
flown; a mission ended by a hard limit is listed with it and is not a plan. Beside each run
the point-mass bound of its arc (:func:`freewing.scenarios.mission_metrics.arc_bound`: a
drag-free point mass at the top of the 0.01 g band, n_t + 0.01 g, from the state where its
0.01 g window starts to -gamma_exit; near the ballistic (V sin gamma + V cos gamma tan
gamma_exit) / g for 0 g).
"""

from __future__ import annotations

from ..errors import ConfigError
from .mission import MissionSpec
from .mission_flight import fly

DEFAULT_SPEEDS = (80.0, 90.0, 100.0, 110.0, 120.0, 130.0)
DEFAULT_ANGLES_DEG = (30.0, 40.0, 45.0, 50.0, 60.0, 70.0)
COLUMNS = ("airspeed", "gamma_entry_deg", "completed", "status", "duration_nz_10mg_s",
           "duration_nz_50mg_s", "duration_vec_10mg_s", "arc_duration_s", "bound_s",
           "injection_airspeed", "injection_gamma_deg", "arc_ended_by", "peak_airspeed",
           "peak_load_g", "altitude_lost_m")  # fmt: skip


def plan(base: MissionSpec | None = None, speeds=DEFAULT_SPEEDS,
         angles_deg=DEFAULT_ANGLES_DEG) -> dict:
    """{"rows": one dict of :data:`COLUMNS` per (speed, angle), "best": the completed row with
    the longest +-0.01 g n_z time (None if none), "target_g", "control", "bound"} for the
    missions of ``base`` (default :class:`MissionSpec`) at each start airspeed (m/s) and
    gamma_entry (deg; gamma_exit follows it unless ``base`` sets it)."""
    import math

    base = base or MissionSpec()
    rows = []
    for V in speeds:
        for g in angles_deg:
            spec = base.replace(airspeed=float(V), gamma_entry_deg=float(g))
            row = dict.fromkeys(COLUMNS)
            row.update(airspeed=float(V), gamma_entry_deg=float(g), completed=False,
                       duration_nz_10mg_s=0.0, duration_nz_50mg_s=0.0, duration_vec_10mg_s=0.0)
            try:
                res = fly(spec)
            except ConfigError as exc:
                row["status"] = f"not flown: {exc}"
                rows.append(row)
                continue
            m = res.metrics
            arc = next((p for p in res.phases if p["phase"] == "arc"), None)
            inj = m["injection"]
            row.update(
                completed=res.completed, status=res.end_reason,
                duration_nz_10mg_s=m["duration_nz_10mg_s"],
                duration_nz_50mg_s=m["duration_nz_50mg_s"],
                duration_vec_10mg_s=m["duration_vec_10mg_s"], arc_duration_s=m["arc_duration_s"],
                bound_s=m["arc_bound_s"],
                injection_airspeed=None if inj is None else inj["airspeed"],
                injection_gamma_deg=None if inj is None else math.degrees(inj["gamma"]),
                arc_ended_by=None if arc is None else arc["ended_by"],
                peak_airspeed=m["peak_airspeed"], peak_load_g=m["peak_load_g"],
                altitude_lost_m=m["altitude_lost_m"])  # fmt: skip
            rows.append(row)
    done = [r for r in rows if r["completed"]]
    best = max(done, key=lambda r: r["duration_nz_10mg_s"]) if done else None
    bound = f"drag-free point mass at {base.target_g + 0.01:g} g, the band's top"
    return {"rows": rows, "best": best, "target_g": base.target_g, "control": base.control,
            "bound": bound, "base": base.as_dict()}
