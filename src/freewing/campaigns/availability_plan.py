"""Where to fly: over a list of altitudes, per control design, the entry (start airspeed and
angle) that gives the longest reduced-g time in calm air within the envelope
(:func:`freewing.scenarios.mission_plan.plan`: every point a whole mission; the Mach and q-bar
limits of the envelope at the altitude and the stall decide which entries are reachable), the
availability over the turbulence climatology at that entry
(:func:`freewing.campaigns.availability.run_availability`) and the expected reduced-g time per
flight scheduled; the plan is the altitude with the most expected time.

Start airspeeds are given as equivalent airspeeds (m/s at sea-level density: the same
dynamic pressure, so the same lift coefficient and load-factor margin at every altitude) and
flown as true airspeeds V = V_e sqrt(rho_0 / rho(h)) (ISA).
"""

from __future__ import annotations

import math
from pathlib import Path

from ..scenarios.mission import CONTROLS
from .availability import (
    AvailabilitySpec,
    availability_mission,
    balanced_nodes,
    run_availability,
)

DEFAULT_ALTITUDES = (1000.0, 2000.0, 4000.0, 6000.0, 8000.0, 10000.0)
DEFAULT_EAS = (70.0, 80.0, 90.0, 100.0)
DEFAULT_ANGLES_DEG = (30.0, 45.0, 60.0)
#: The large parabolic aircraft's band of parabolas (m): about 20,000-34,000 ft (Pletser 2020,
#: docs/mission.md "Anchors").
LARGE_AIRCRAFT_BAND = (20000.0 * 0.3048, 34000.0 * 0.3048)


def true_airspeed(eas: float, altitude: float) -> float:
    """True airspeed (m/s) of equivalent airspeed ``eas`` (m/s) at ``altitude`` (m, ISA)."""
    from ..environment.atmosphere import isa_density_core

    return float(eas * math.sqrt(isa_density_core(0.0) / isa_density_core(float(altitude))))


def entry_airspeed(mission, eas=(100.0, 90.0, 80.0, 70.0, 60.0)) -> float:
    """The fastest start of ``eas`` (equivalent airspeeds, m/s; flown as true airspeeds at
    ``mission.altitude``) from which ``mission`` can reach its entry angle within the
    envelope (:meth:`~freewing.scenarios.mission.MissionSpec.check`: the Mach and q-bar limits
    and the stall at that altitude); ConfigError naming the last reason if none can."""
    from ..errors import ConfigError

    last = None
    for v in eas:
        spec = mission.replace(airspeed=true_airspeed(v, mission.altitude))
        try:
            spec.check()
        except ConfigError as exc:
            last = exc
            continue
        return spec.airspeed
    raise ConfigError(f"no start airspeed of {', '.join(f'{v:g}' for v in eas)} m/s "
                      f"(equivalent) reaches the entry at {mission.altitude:g} m: {last}")


def plan_altitudes(out, altitudes=DEFAULT_ALTITUDES, cases=("alpha+nz",), runs: int = 20,
                   eas=DEFAULT_EAS, angles_deg=DEFAULT_ANGLES_DEG, seed: int = 0,
                   controller=None, engine="auto", workers=None, mission=None,
                   threshold_s: float = 10.0, tolerance: float = 0.01,
                   progress: bool = False, weight: float | None = None) -> dict:
    """{"altitudes", "cases": {case: {"rows": one dict per altitude, "best": the row with the
    most expected time (None if no altitude has a reachable entry)}}, "band": the large
    aircraft's band (m)}. Each altitude's availability campaign is kept in
    ``out/<case>/h<altitude>`` (resumable). ``mission``: a dict of MissionSpec fields for
    every mission (e.g. the aircraft, target_g); ``weight``: probability of each sigma stratum
    (None: :data:`~freewing.campaigns.availability.STRATUM_WEIGHT`)."""
    from ..errors import ConfigError
    from ..scenarios.mission_plan import plan

    bad = [c for c in cases if c not in CONTROLS]
    if bad or not cases:
        raise ConfigError(f"case(s) {bad or cases} unknown: expected some of "
                          f"{', '.join(CONTROLS)}")  # fmt: skip
    out = Path(out)
    extra = dict(mission or {})
    result = {"altitudes": [float(h) for h in altitudes], "cases": {},
              "band_m": list(LARGE_AIRCRAFT_BAND), "runs": runs,
              "threshold_s": threshold_s, "tolerance_g": tolerance}  # fmt: skip
    for case in cases:
        rows = []
        for h in altitudes:
            base = availability_mission(altitude=float(h), control=case, climate=False,
                                        **extra)  # fmt: skip
            speeds = [true_airspeed(v, h) for v in eas]
            grid = plan(base, speeds, angles_deg)
            row = {"altitude_m": float(h), "airspeed": None, "gamma_entry_deg": None,
                   "calm_time_s": 0.0, "availability": None, "availability_ci": None,
                   "expected_time_s": 0.0, "expected_time_ci": None,
                   "status": "no entry reachable and completed"}  # fmt: skip
            best = grid["best"]
            if best is not None:
                spec = AvailabilitySpec(
                    mission=base.replace(airspeed=best["airspeed"], climate=True,
                                         gamma_entry_deg=best["gamma_entry_deg"]),
                    runs=runs, seed=seed, cases=(case,), threshold_s=threshold_s,
                    tolerance=tolerance, controller=controller,
                    nodes=None if weight is None else balanced_nodes(h, weight))  # fmt: skip
                res = run_availability(spec, out / case.replace("+", "_") / f"h{h:g}",
                                       engine=engine, workers=workers, progress=progress)
                c = res.summary["cases"][case]
                row.update(airspeed=best["airspeed"], gamma_entry_deg=best["gamma_entry_deg"],
                           calm_time_s=best["duration_nz_10mg_s"],
                           availability=c["availability"]["estimate"],
                           availability_ci=c["availability"]["ci"],
                           expected_time_s=c["expected_time_s"]["estimate"],
                           expected_time_ci=c["expected_time_s"]["ci"],
                           turbulence_probability=res.summary["turbulence_probability"],
                           status="planned")  # fmt: skip
            rows.append(row)
        planned = [r for r in rows if r["status"] == "planned"]
        result["cases"][case] = {"rows": rows, "best": max(
            planned, key=lambda r: r["expected_time_s"]) if planned else None}
    return result


def plot_plan_altitudes(result: dict, path) -> Path:
    """Availability (top) and expected reduced-g time per flight (bottom) against altitude per
    control design, with their intervals and the large aircraft's band shaded (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from ..io import atomic_write
    from .weather_figures import LABEL, STYLE

    fig = Figure(figsize=(8, 8), layout="constrained")
    ax_a, ax_t = fig.subplots(2, 1, sharex=True)
    lo, hi = result["band_m"]
    for ax in (ax_a, ax_t):
        ax.axvspan(lo / 1000.0, hi / 1000.0, color="tab:orange", alpha=0.15,
                   label="large parabolic aircraft (20,000-34,000 ft)")  # fmt: skip
        ax.grid(True, lw=0.3)
    for case, c in result["cases"].items():
        rows = [r for r in c["rows"] if r["status"] == "planned"]
        if not rows:
            continue
        colour, marker = STYLE.get(case, (None, "o"))
        h = [r["altitude_m"] / 1000.0 for r in rows]
        for ax, key, ci in ((ax_a, "availability", "availability_ci"),
                            (ax_t, "expected_time_s", "expected_time_ci")):
            v = [r[key] for r in rows]
            err = [[max(x - r[ci][0], 0.0) for x, r in zip(v, rows, strict=True)],
                   [max(r[ci][1] - x, 0.0) for x, r in zip(v, rows, strict=True)]]
            ax.errorbar(h, v, yerr=err, color=colour, marker=marker, capsize=3, lw=1.0,
                        label=LABEL.get(case, case))  # fmt: skip
    ax_a.set_ylim(-0.03, 1.03)
    ax_a.set_ylabel(f"availability: P(>= {result['threshold_s']:g} s within "
                    f"+-{result['tolerance_g']:g} g)")  # fmt: skip
    ax_t.set_ylabel("expected time within the band per flight [s]")
    ax_t.set_xlabel("altitude of the start [km]")
    ax_a.legend(fontsize=8, loc="center left")
    fig.suptitle(f"Availability over the MIL-F-8785C turbulence climatology\nbest calm-air "
                 f"entry per altitude, {result['runs']} runs per sigma node, 95 % intervals",
                 fontsize=10)  # fmt: skip
    return atomic_write(path, lambda p: fig.savefig(p, format="png", dpi=110))
