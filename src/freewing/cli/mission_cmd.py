"""``freewing mission``: one whole parabola from level flight and back (figures, ``--json`` with
every metric); ``freewing mission plan``: the reduced-g time against start airspeed and entry
angle; ``freewing mission weather``: weather availability in Dryden turbulence."""

from __future__ import annotations

from pathlib import Path

import typer

from ..errors import ConfigError
from ..validation import MAX_RUNS
from .app import app
from .common import (
    CONFIG_OPTION,
    CONTROLLER_OPTION,
    JSON_OPTION,
    console,
    flag_unstable,
    json_folder,
    load_aircraft,
    out_option,
    print_json,
    results_folder,
    stability_mark,
    table,
    writable_folder,
)

mission_app = typer.Typer(
    help="Whole reduced-g missions: level flight, pull-up, injection, arc, pull-out, recovery "
         "(SI units; angles in deg where marked _deg).",
    no_args_is_help=False, add_completion=False, rich_markup_mode=None,
)  # fmt: skip
app.add_typer(mission_app, name="mission")

TARGET = typer.Option("zero-g", "--target", help="Target level: a number [g] or zero-g, moon "
                      "(0.165), mars (0.38).")
N_PULL = typer.Option(2.0, "--n-pull", help="Pull-up and pull-out load factor [g] (<= the "
                      "aircraft's envelope.max_load_factor).")
GAMMA = typer.Option(45.0, "--gamma-entry-deg", help="Flight-path angle ending the pull-up "
                     "[deg].")
AIRSPEED = typer.Option(100.0, "--airspeed", help="Airspeed of the level flight at the start "
                        "[m/s].")
ALTITUDE = typer.Option(1500.0, "--altitude", help="Altitude of the start [m].")
FLOOR = typer.Option(None, "--floor", help="Altitude floor [m] (default: the aircraft's "
                     "envelope.min_altitude).")
JERK = typer.Option(1.0, "--jerk", help="Largest load-factor rate of the transitions [g/s].")


def _spec(config, **kw):
    from ..scenarios.mission import MissionSpec

    return MissionSpec(aircraft=load_aircraft(config), **kw)


def _cases(text: str):
    from ..scenarios.mission import CONTROLS

    cases = CONTROLS if text == "all" else tuple(c.strip() for c in text.split(","))
    bad = [c for c in cases if c not in CONTROLS]
    if bad:
        raise ConfigError(f"--cases {text!r}: unknown {bad}; expected all or some of "
                          f"{', '.join(CONTROLS)}")  # fmt: skip
    return cases


def _floats(text: str, name: str) -> tuple[float, ...]:
    try:
        return tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise ConfigError(f"{name} {text!r}: expected comma-separated numbers") from None


@mission_app.callback(invoke_without_command=True)
def mission(
    ctx: typer.Context,
    config: Path | None = CONFIG_OPTION,
    target: str = TARGET,
    n_pull: float = N_PULL,
    gamma_entry_deg: float = GAMMA,
    gamma_exit_deg: float | None = typer.Option(None, "--gamma-exit-deg", help="Flight-path "
                                                "angle -gamma ending the arc [deg] (default: "
                                                "the entry angle)."),
    airspeed: float = AIRSPEED,
    altitude: float = ALTITUDE,
    control: str = typer.Option("alpha+nz", "--control", help="none, alpha, alpha+nz (free "
                                "wing) or fixed (fixed-wing twin, elevator n_z loop)."),
    twin: bool = typer.Option(False, "--twin", help="Also fly the fixed-wing twin and draw it "
                              "beside the free wing."),
    floor: float | None = FLOOR,
    jerk: float = JERK,
    sigma: float = typer.Option(0.0, "--sigma", help="Dryden u, v and w intensity [m/s] "
                                "(0 = calm air)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the turbulence realisation."),
    out: Path | None = out_option(None, "Folder for the figures (PNG, SVG) and the time series "
                                  "(mission.parquet, every sample; freewing fgfs replays it); "
                                  "default: ./freewing-mission, none with --json."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write the figures and "
                                 "the time series."),
    json_out: bool = JSON_OPTION,
    controller: Path | None = CONTROLLER_OPTION,
) -> None:
    """Fly one whole mission on the full nonlinear model and report every phase, what ended
    it, and the payload metrics [s, g, m, m/s, Pa]."""
    if ctx.invoked_subcommand is not None:
        return
    from ..scenarios.mission_figures import plot_controls, plot_mission
    from ..scenarios.mission_flight import fly

    spec = _spec(config, target_g=target, n_pull=n_pull, gamma_entry_deg=gamma_entry_deg,
                 gamma_exit_deg=gamma_exit_deg, airspeed=airspeed, altitude=altitude,
                 control=control, floor=floor, jerk=jerk, sigma=sigma, seed=seed,
                 controller=controller)
    res = fly(spec)
    others = {}
    if twin and control != "fixed":
        others["fixed wing"] = fly(spec.replace(control="fixed", controller=None))
    paths = []
    folder = json_folder(out, json_out, results_folder("mission")) if figures else None
    if folder is not None:
        from ..scenarios.mission_series import write_mission_series

        paths = [plot_mission(res, folder / "mission.png", others),
                 plot_controls(res, folder / "mission-controls.png")]
        paths += [p.with_suffix(".svg") for p in paths]
        paths.append(write_mission_series(res, folder / "mission.parquet"))
    stability = flag_unstable({spec.control: res, **others})
    if json_out:
        print_json({"spec": spec.as_dict(), "end_reason": res.end_reason,
                    "metrics": res.metrics, "trim": res.trim,
                    "twin": {k: r.metrics for k, r in others.items()}},
                   units=MISSION_UNITS, stability=stability, files=paths)  # fmt: skip
        return
    _print_run(res, others, paths)


#: The payload metrics of the ``mission`` table: key, label with unit, format.
METRIC_ROWS = (
    ("duration_nz_10mg_s", "time within ±0.01 g of n_t [s]", "{:.2f}"),
    ("duration_nz_50mg_s", "time within ±0.05 g of n_t [s]", "{:.2f}"),
    ("duration_vec_10mg_s", "time |n − n_t| ≤ 0.01 g, 3 axes [s]", "{:.2f}"),
    ("arc_rms_nz_g", "arc RMS n_z − n_t [g]", "{:.4f}"),
    ("arc_peak_nz_g", "arc peak |n_z − n_t| [g]", "{:.4f}"),
    ("entry_transient_s", "entry transient [s]", "{:.2f}"),
    ("arc_bound_s", "point-mass bound of the arc [s]", "{:.2f}"),
    ("peak_load_g", "peak load factor [g]", "{:.3f}"),
    ("altitude_lost_m", "altitude lost [m]", "{:.1f}"),
    ("altitude_gained_m", "altitude gained [m]", "{:.1f}"),
    ("peak_airspeed", "peak airspeed [m/s]", "{:.1f}"),
    ("peak_dynamic_pressure", "peak dynamic pressure [Pa]", "{:.0f}"),
    ("peak_mach", "peak Mach [-]", "{:.3f}"),
)  # fmt: skip
#: Units of the ``mission --json`` keys whose unit is not in the key.
MISSION_UNITS = {"target_g": "g", "n_pull": "g", "peak_airspeed": "m/s",
                 "peak_dynamic_pressure": "Pa", "peak_mach": "-", "airspeed": "m/s",
                 "gamma": "rad", "altitude": "m", "arc_rms_nz_g": "g", "arc_peak_nz_g": "g",
                 "arc_rms_vec_g": "g", "arc_peak_vec_g": "g", "hinge_moment": "N m",
                 "elevator": "rad", "thrust": "N", "wing_deflection": "rad",
                 "duration_s": "s", "start_s": "s", "end_s": "s"}  # fmt: skip


def _print_run(res, others, paths):
    con = console()
    name = res.spec.control if res.spec.controller is None else (
        f"controller {res.spec.controller.name!r}")  # fmt: skip
    t = table(f"Mission ({name}, target n_t = {res.spec.target_g:g} g): "
              f"{res.end_reason}")  # fmt: skip
    for col in ("phase", "start [s]", "end [s]", "ended by", "n_z range [g]"):
        t.add_column(col, justify="right" if "[s]" in col else "left")
    for p in res.metrics["phases"]:
        t.add_row(p["phase"], f"{p['start_s']:.2f}", f"{p['end_s']:.2f}", p["ended_by"],
                  f"{p['min_n_z_g']:.3f} … {p['max_n_z_g']:.3f}")  # fmt: skip
    con.print(t)
    runs = {name: res, **{k: r for k, r in others.items()}}
    m = table("Payload metrics")
    m.add_column("metric")
    for k, r in runs.items():
        mark = stability_mark(r)
        m.add_column(k + (f" ({mark})" if mark else ""), justify="right")
    for key, label, fmt in METRIC_ROWS:
        m.add_row(label, *("–" if r.metrics[key] is None else fmt.format(r.metrics[key])
                           for r in runs.values()))  # fmt: skip
    con.print(m)
    for p in paths:
        con.print(f"wrote {p}", soft_wrap=True)


@mission_app.command("plan")
def plan_cmd(
    config: Path | None = CONFIG_OPTION,
    target: str = TARGET,
    control: str = typer.Option("alpha+nz", "--control", help="none, alpha, alpha+nz or "
                                "fixed."),
    speeds: str = typer.Option("80,90,100,110,120,130", "--airspeed", help="Start airspeeds "
                               "[m/s], comma-separated (with --altitudes: equivalent "
                               "airspeeds, default 70,80,90,100; formerly --speeds)."),
    angles_deg: str = typer.Option("30,40,45,50,60,70", "--gamma-entry-deg", help="Entry "
                                   "flight-path angles [deg], comma-separated (formerly "
                                   "--angles-deg)."),
    n_pull: float = N_PULL,
    altitude: float = ALTITUDE,
    floor: float | None = FLOOR,
    jerk: float = JERK,
    out: Path | None = out_option(None, "Folder for plan.csv and the figure plan.png, "
                                  "plan.svg; default: ./freewing-plan, none with --json."),
    altitudes: str | None = typer.Option(None, "--altitudes", help="Plan over these start "
                                         "altitudes [m], comma-separated: per altitude the "
                                         "best calm-air entry (--airspeed as equivalent "
                                         "airspeeds), its availability over the turbulence "
                                         "climatology and the expected reduced-g time."),
    cases: str = typer.Option("alpha+nz", "--cases", help="With --altitudes: the control "
                              "designs (all, or some of none, alpha, alpha+nz, fixed)."),
    runs: int = typer.Option(20, "--runs", help="With --altitudes: runs per sigma node."),
    controller: Path | None = CONTROLLER_OPTION,
    json_out: bool = JSON_OPTION,
) -> None:
    """Reduced-g time within 0.01 g against start airspeed and entry angle (every point a whole
    mission), the point-mass bound beside it, and the best plan within the limits; with
    --altitudes, where to fly: availability and expected time per altitude."""
    if altitudes is not None:
        _plan_altitudes(config, target, out or writable_folder(results_folder("plan")),
                        altitudes, cases, runs, speeds, angles_deg, n_pull, controller,
                        json_out)
        return
    import pandas as pd

    from ..io import atomic_write
    from ..scenarios.mission_figures import plot_plan
    from ..scenarios.mission_plan import plan

    base = _spec(config, target_g=target, control=control, n_pull=n_pull, altitude=altitude,
                 floor=floor, jerk=jerk, controller=controller)
    folder = json_folder(out, json_out, results_folder("plan"))
    result = plan(base, _floats(speeds, "--airspeed"), _floats(angles_deg, "--gamma-entry-deg"))
    paths = []
    if folder is not None:
        frame = pd.DataFrame(result["rows"])
        paths = [atomic_write(folder / "plan.csv", lambda p: frame.to_csv(p, index=False)),
                 plot_plan(result, folder / "plan.png")]
        paths.append(paths[-1].with_suffix(".svg"))
    if json_out:
        print_json(result, units=PLAN_UNITS, files=paths)
        return
    _print_plan(result, base, paths)


#: Units of the ``mission plan --json`` keys whose unit is not in the key.
PLAN_UNITS = {"airspeed": "m/s", "injection_airspeed": "m/s", "peak_airspeed": "m/s",
              "target_g": "g"}  # fmt: skip


def _print_plan(result, base, paths) -> None:
    """The plan as a pivot table (entry angle down, start airspeed across: the time within
    0.01 g, "–" where the entry cannot be reached, "×" after a limit), then the best plan."""
    rows = result["rows"]
    speeds = sorted({r["airspeed"] for r in rows})
    angles = sorted({r["gamma_entry_deg"] for r in rows})
    cell = {(r["gamma_entry_deg"], r["airspeed"]): r for r in rows}
    t = table(f"Plan ({base.control}, target {base.target_g:g} g): time within ±0.01 g [s] "
              "by entry angle and start airspeed")
    t.add_column("γ_entry [°] \\ V [m/s]")
    for v in speeds:
        t.add_column(f"{v:g}", justify="right")

    def show(r):
        if r is None or str(r["status"]).startswith("not flown"):
            return "–"
        mark = "" if r["completed"] else " ×"
        return f"{r['duration_nz_10mg_s']:.2f}{mark}"

    for g in angles:
        t.add_row(f"{g:g}", *(show(cell.get((g, v))) for v in speeds))
    con = console()
    con.print(t)
    con.print("–: the entry angle cannot be reached within the limits (not flown); ×: the "
              "mission ended at a hard limit (not a plan). --json gives every column, with the "
              f"bound ({result['bound']}) and what ended each arc.")
    b = result["best"]
    con.print("no plan completes within the limits" if b is None else
              f"best plan: {b['airspeed']:g} m/s, γ_entry {b['gamma_entry_deg']:g}°: "
              f"{b['duration_nz_10mg_s']:.2f} s within ±0.01 g (point-mass bound "
              f"{b['bound_s']:.2f} s)")
    for p in paths:
        con.print(f"wrote {p}", soft_wrap=True)


@mission_app.command("weather")
def weather_cmd(
    config: Path | None = CONFIG_OPTION,
    target: str = TARGET,
    runs: int = typer.Option(50, "--runs", help="Turbulence realisations per sigma and case "
                             "(more runs later extend a campaign)."),
    sigmas: str = typer.Option("0.05,0.1,0.25,0.5,1,2,3", "--sigma", help="Dryden u, v and "
                               "w intensities [m/s], comma-separated (formerly --sigmas)."),
    cases: str = typer.Option("all", "--cases", help="all, or some of none, alpha, alpha+nz, "
                              "fixed (comma-separated)."),
    threshold_s: float = typer.Option(10.0, "--threshold-s", help="Time within the band a run "
                                      "must give to deliver [s]."),
    tolerance: float = typer.Option(0.01, "--tolerance", help="Headline band [g]: 0.01 or "
                                    "0.05 (both are reported)."),
    seed: int = typer.Option(0, "--seed", help="Root seed."),
    n_pull: float = N_PULL,
    gamma_entry_deg: float = GAMMA,
    airspeed: float = AIRSPEED,
    altitude: float = ALTITUDE,
    out: Path | None = out_option(None, "Campaign folder (default ./mission-weather); run "
                                  "again to continue it."),
    serial: bool = typer.Option(False, "--serial", help="Everything in this process."),
    processes: bool = typer.Option(False, "--processes", help="Local process pool (no Dask)."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Existing Dask scheduler, "
                                         "tcp://HOST:PORT."),
    workers: int | None = typer.Option(None, "--workers", help="Worker processes (default: the "
                                       "available cores)."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Progress bar."),
    max_runs: int = typer.Option(MAX_RUNS, "--max-runs", help="Size limit of --runs (raise it "
                                 "for a larger campaign); checked before anything is written."),
    json_out: bool = JSON_OPTION,
    controller: Path | None = CONTROLLER_OPTION,
) -> None:
    """Weather availability: P(>= T s within the band) against sigma for the free wing in its
    three control cases and the fixed-wing twin, with 95 % intervals, and the largest sigma at
    which it stays >= 0.95."""
    from ..campaigns.weather import WeatherSpec, campaign_mission, run_weather

    if sum((serial, processes, scheduler is not None)) > 1:
        raise ConfigError("choose one of --serial, --processes, --scheduler")
    engine = ("serial" if serial else "processes" if processes
              else "dask" if scheduler is not None else "auto")  # fmt: skip
    mission = campaign_mission(aircraft=load_aircraft(config), target_g=target, n_pull=n_pull,
                               gamma_entry_deg=gamma_entry_deg, airspeed=airspeed,
                               altitude=altitude)  # fmt: skip
    spec = WeatherSpec(mission=mission, sigmas=_floats(sigmas, "--sigma"), runs=runs,
                       seed=seed, cases=_cases(cases), threshold_s=threshold_s,
                       tolerance=tolerance, controller=controller)  # fmt: skip
    res = run_weather(spec, writable_folder(out or Path("mission-weather")), engine=engine,
                      workers=workers, max_runs=max_runs,
                      scheduler=scheduler, progress=progress and not json_out,
                      figures=out is not None or not json_out)  # fmt: skip
    if not res.complete:  # stopped by a signal: what finished is stored
        typer.echo(f"interrupted: {len(res.rows)} of {spec.total} missions stored in "
                   f"{res.folder}; run the same command again to continue", err=True)
        raise SystemExit(130)
    if json_out:
        print_json({"folder": str(res.folder), "complete": res.complete,
                    "computed": res.computed, "timing": res.timing, "summary": res.summary},
                   units={"timing": "s", "sigmas": "m/s", "sigma": "m/s", "threshold_s": "s",
                          "sigma_available": "m/s", "sigma_available_lower_bound": "m/s",
                          "target_g": "g", "fraction": "-", "ci": "-"},
                   files=res.figures)  # fmt: skip
        return
    con = console()
    s = res.summary
    t = table(f"P(≥ {threshold_s:g} s within ±{tolerance:g} g), {runs} runs per point "
              "[95 % interval]")  # fmt: skip
    t.add_column("σ [m/s]")
    for case in spec.cases:
        t.add_column(case, justify="right")
    for j, sig in enumerate(spec.sigmas):
        cells = []
        for case in spec.cases:
            d = s["cases"][case]["by_sigma"][j]["delivered"]
            cells.append(f"{d['fraction']:.2f} [{d['ci'][0]:.2f}, {d['ci'][1]:.2f}]")
        t.add_row(f"{sig:g}", *cells)
    con.print(t)
    from ..campaigns.weather_figures import headline

    for case in spec.cases:
        c = s["cases"][case]
        est = c["sigma_available"]
        con.print(f"{case}: {headline(s, c)} (estimate: up to "
                  f"{'none of the grid' if est is None else f'{est:g} m/s'})")
    con.print(f"folder {res.folder}; figure {', '.join(str(p) for p in res.figures)}")


def _controller(path: Path | None):
    """The designed controller of ``--controller FILE`` (the controller block, issue 27)."""
    if path is None:
        return None
    try:
        from ..control.statespace import StateSpaceController
    except ImportError:
        raise ConfigError(f"--controller {path}: designed controllers need the controller "
                          "block (freewing.control.statespace, issue 27), not in this "
                          "version") from None  # fmt: skip
    return StateSpaceController.from_file(path)


def _engine(serial: bool, processes: bool) -> str:
    if serial and processes:
        raise ConfigError("choose one of --serial, --processes")
    return "serial" if serial else "processes" if processes else "auto"


SERIAL = typer.Option(False, "--serial", help="Everything in this process.")
PROCESSES = typer.Option(False, "--processes", help="Local process pool (no Dask).")


@mission_app.command("availability")
def availability_cmd(
    config: Path | None = CONFIG_OPTION,
    altitude: float = typer.Option(..., "--altitude", help="Altitude of the start [m]: the "
                                   "turbulence of MIL-F-8785C there and along the mission."),
    runs: int = typer.Option(40, "--runs", help="Turbulence realisations per sigma node and "
                             "case (more runs later extend a campaign)."),
    controller: Path | None = CONTROLLER_OPTION,
    cases: str | None = typer.Option(None, "--cases", help="all, or some of none, alpha, "
                                     "alpha+nz, fixed (comma-separated; default alpha+nz)."),
    target: str = TARGET,
    threshold_s: float = typer.Option(10.0, "--threshold-s", help="Time within the band a "
                                      "flight must give to deliver [s]."),
    tolerance: float = typer.Option(0.01, "--tolerance", help="Quality band [g]: 0.01 or "
                                    "0.05."),
    airspeed: float | None = typer.Option(None, "--airspeed", help="Start true airspeed "
                                          "[m/s] (default: the fastest of 100, 90, 80, 70, "
                                          "60 m/s equivalent airspeed whose entry the "
                                          "envelope allows at the altitude)."),
    gamma_entry_deg: float = GAMMA,
    n_pull: float = N_PULL,
    weight: float = typer.Option(0.02, "--stratum-weight", help="Probability of each sigma "
                                 "stratum (the grid's share of the interval)."),
    seed: int = typer.Option(0, "--seed", help="Root seed."),
    out: Path | None = out_option(None, "Campaign folder (default "
                                  "./mission-availability-<altitude>); run again to continue "
                                  "it."),
    serial: bool = SERIAL,
    processes: bool = PROCESSES,
    workers: int | None = typer.Option(None, "--workers", help="Worker processes."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Progress bar."),
    json_out: bool = JSON_OPTION,
) -> None:
    """Availability at one altitude over the MIL-F-8785C turbulence climatology: the fraction
    of the flights scheduled that give >= T s within the band, with its 95 % interval, and
    the expected time within the band per flight [s]."""
    from ..campaigns.availability import (
        AvailabilitySpec,
        availability_mission,
        balanced_nodes,
        check_altitude,
        run_availability,
    )
    from ..campaigns.availability_plan import entry_airspeed

    check_altitude(altitude)
    ac = load_aircraft(config)
    ctrl = _controller(controller)
    mission = availability_mission(aircraft=ac, altitude=altitude, target_g=target,
                                   gamma_entry_deg=gamma_entry_deg, n_pull=n_pull)
    v = entry_airspeed(mission) if airspeed is None else airspeed
    mission = mission.replace(airspeed=v)
    chosen = {} if cases is None else {"cases": _cases(cases)}
    spec = AvailabilitySpec(mission=mission, runs=runs, seed=seed, **chosen,
                            threshold_s=threshold_s, tolerance=tolerance,
                            nodes=balanced_nodes(altitude, weight), controller=ctrl)
    folder = writable_folder(out or Path(f"mission-availability-{altitude:g}"))
    res = run_availability(spec, folder, engine=_engine(serial, processes), workers=workers,
                           progress=progress and not json_out)  # fmt: skip
    s = res.summary
    if json_out:
        print_json({"folder": str(res.folder), "complete": res.complete,
                    "computed": res.computed, "timing": res.timing, "spec": spec.as_dict(),
                    "summary": s},
                   units={"altitude_m": "m", "expected_time_s": "s", "availability": "-",
                          "nodes": "m/s (sigma_w at the start)", "airspeed": "m/s"})
        return
    con = console()
    con.print(f"altitude {altitude:g} m, start {v:.1f} m/s, gamma_entry {gamma_entry_deg:g} "
              f"deg: P(any turbulence) = {s['turbulence_probability']:.3f}; "
              f"{len(spec.nodes)} sigma nodes x {runs} runs")
    for case, c in s["cases"].items():
        a, t = c["availability"], c["expected_time_s"]
        con.print(f"{case}: availability {a['estimate']:.3f} [{a['ci'][0]:.3f}, "
                  f"{a['ci'][1]:.3f}] (grid share {a['grid_gap']:.3f}); expected "
                  f"{t['estimate']:.2f} s within +-{tolerance:g} g per flight [{t['ci'][0]:.2f}, "
                  f"{t['ci'][1]:.2f}] (calm air {c['calm_time_s']:.2f} s)")
    con.print(f"folder {res.folder}; {res.computed} missions flown in "
              f"{res.timing['wall_s']:.1f} s")


def _plan_altitudes(config, target, out, altitudes, cases, runs, speeds, angles_deg, n_pull,
                    controller, json_out):
    from ..campaigns.availability_plan import (
        DEFAULT_EAS,
        plan_altitudes,
        plot_plan_altitudes,
    )

    eas = DEFAULT_EAS if speeds == "80,90,100,110,120,130" else _floats(speeds, "--airspeed")
    result = plan_altitudes(out / "availability", _floats(altitudes, "--altitudes"),
                            _cases(cases), runs, eas, _floats(angles_deg, "--gamma-entry-deg"),
                            controller=_controller(controller),
                            mission={"aircraft": load_aircraft(config), "target_g": target,
                                     "n_pull": n_pull},
                            progress=not json_out)  # fmt: skip
    png = plot_plan_altitudes(result, out / "plan-altitudes.png")
    if json_out:
        print_json({**result, "files": [str(png)]})
        return
    from rich.table import Table

    con = console()
    for case, c in result["cases"].items():
        t = Table(title=f"Where to fly ({case}): best calm entry per altitude, availability "
                        f"and expected time within +-{result['tolerance_g']:g} g")
        for col in ("h [m]", "V [m/s]", "gamma [deg]", "calm [s]", "availability",
                    "expected [s]"):  # fmt: skip
            t.add_column(col, justify="right")
        for r in c["rows"]:
            if r["status"] != "planned":
                t.add_row(f"{r['altitude_m']:g}", "-", "-", "-", r["status"], "-")
                continue
            a, e = r["availability_ci"], r["expected_time_ci"]
            t.add_row(f"{r['altitude_m']:g}", f"{r['airspeed']:.1f}",
                      f"{r['gamma_entry_deg']:g}", f"{r['calm_time_s']:.2f}",
                      f"{r['availability']:.3f} [{a[0]:.3f}, {a[1]:.3f}]",
                      f"{r['expected_time_s']:.2f} [{e[0]:.2f}, {e[1]:.2f}]")
        con.print(t)
        b = c["best"]
        con.print("no altitude gives a plan" if b is None else
                  f"fly at {b['altitude_m']:g} m, {b['airspeed']:.1f} m/s, gamma_entry "
                  f"{b['gamma_entry_deg']:g} deg: {b['expected_time_s']:.2f} s expected per "
                  f"flight, availability {b['availability']:.3f}")
    con.print(f"wrote {png}")
