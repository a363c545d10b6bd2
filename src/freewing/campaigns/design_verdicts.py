"""Verdicts at the facility's level for flown controller designs (issue 27, item 3): the paper's
PI loops and state-space controllers, each flying the whole zero-g mission of a weather campaign
(:func:`freewing.campaigns.weather_spec.campaign_mission`: RK4 at the campaign step, the
aircraft's actuators and sensors for the state-space controllers, the paper's ideal hinge
motor and 5 ms elevator servo for its PI loops) through the same Dryden u, v, w records
(common random numbers: run i of every design flies the seed of run i of
:meth:`freewing.campaigns.WeatherSpec.seeds`).

Per design and run: the zero-g arc's RMS n_z deviation and RMS specific-force error magnitude
|(n_x, n_y, n_z - n_t)| (g), the whole mission's longest time within +-0.01 g (s), whether it
delivers (completed with >= ``threshold_s`` s within 0.01 g), and the actuator use: RMS rate of
the applied elevator (rad/s) and hinge moment (N m/s) over the arc and the mission's saturation
time -- the time the applied elevator or hinge moment is within 0.1 % of its position limit or
its rate within 1 % of the aircraft's rate limit (the same definition for every design, from the
stored controls; the paper's ideal hinge motor has no rate limit, so for it this counts the time
it asks more than the aircraft's motor gives). Per design: means with t-intervals, the
delivering fraction with its Clopper-Pearson interval, and the paired ratio of arc RMS n_z to the paper's PI on the same
records (the mean of per-run ratios with its t-interval).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..simulation.maneuver import PHASES
from .stats import mean_interval, proportion_interval
from .weather_spec import WeatherSpec, campaign_mission

#: Per-run metrics of :func:`fly_designs`.
RUN_METRICS: tuple[str, ...] = (
    "arc_rms_nz_g", "arc_rms_vec_g", "duration_nz_10mg_s", "elevator_rate_rms",
    "hinge_rate_rms", "saturation_s",
)  # fmt: skip
PAPER_PI = "paper PI"


def actuator_use(res, aircraft) -> dict:
    """RMS rates over the arc of the applied elevator (rad/s) and hinge moment (N m/s), and the
    saturation time of the whole mission (s; module docstring), from a MissionResult."""
    t = res.time
    dt = np.diff(t)
    arc = res["phase"][1:] == PHASES.index("arc")
    lim = aircraft.limits
    lo, hi = np.radians(lim.elevator_deg)
    rate_e = aircraft.actuators.elevator.rate_limit(lim)
    rate_m = aircraft.actuators.hinge_motor.torque_rate_limit_n_m_s
    e, m = res.controls["elevator"], res.controls["hinge_moment"]
    de, dm = np.diff(e) / dt, np.diff(m) / dt
    at_limit = ((np.minimum(e[1:] - lo, hi - e[1:]) <= 1e-3 * (hi - lo))
                | (lim.hinge_moment - np.abs(m[1:]) <= 1e-3 * lim.hinge_moment)
                | (np.abs(de) >= 0.99 * rate_e) | (np.abs(dm) >= 0.99 * rate_m))
    rms = lambda x: float(np.sqrt(np.mean(x**2))) if len(x) else math.nan  # noqa: E731
    return {"elevator_rate_rms": rms(de[arc]), "hinge_rate_rms": rms(dm[arc]),
            "saturation_s": float(np.sum(dt[at_limit]))}


def fly_designs(designs: dict, *, sigma: float = 1.0, runs: int = 20, seed: int = 0,
                threshold_s: float = 10.0, mission=None) -> dict:
    """{"rows": {design: [per-run dicts]}, "summary": {design: {metric: mean_interval, ...,
    "delivered": proportion_interval, "ratio_to_pi": mean_interval}}, "seeds", "sigma"} for
    ``designs`` {name: StateSpaceController}; the paper's PI (:data:`PAPER_PI`) is flown
    first on the same seeds. mission: the MissionSpec (default the weather campaign's)."""
    from ..scenarios.mission_flight import MissionSetup
    from ..scenarios.mission_metrics import mission_metrics

    base = mission or campaign_mission()
    seeds = WeatherSpec(mission=base, runs=runs, seed=seed).seeds()
    specs = {PAPER_PI: base.replace(control="alpha+nz", controller=None),
             **{n: base.replace(control="alpha+nz", controller=c) for n, c in designs.items()}}
    rows = {}
    for name, spec in specs.items():
        setup = MissionSetup.build(spec)
        rows[name] = []
        for s in seeds:
            run = dataclasses.replace(setup, spec=setup.spec.replace(sigma=sigma, seed=s))
            res = run.fly()
            m = mission_metrics(res)
            row = {k: m.get(k) for k in RUN_METRICS if k in m}
            row.update(actuator_use(res, spec.aircraft), completed=res.completed, seed=s)
            row["delivers"] = bool(res.completed and m["duration_nz_10mg_s"] >= threshold_s)
            rows[name].append(row)
    summary = {}
    pi_rms = np.array([r["arc_rms_nz_g"] or math.nan for r in rows[PAPER_PI]], float)
    for name, rs in rows.items():
        col = {k: np.array([math.nan if r[k] is None else r[k] for r in rs], float)
               for k in RUN_METRICS}  # fmt: skip
        summary[name] = {k: mean_interval(v) for k, v in col.items()}
        summary[name]["delivered"] = proportion_interval(sum(r["delivers"] for r in rs),
                                                         len(rs))  # fmt: skip
        summary[name]["completed"] = sum(r["completed"] for r in rs) / len(rs)
        summary[name]["ratio_to_pi"] = mean_interval(col["arc_rms_nz_g"] / pi_rms)
    return {"rows": rows, "summary": summary, "seeds": seeds, "sigma": sigma,
            "threshold_s": threshold_s}
