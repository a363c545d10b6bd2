"""``freewing montecarlo``: Monte Carlo campaigns in Dryden turbulence (freewing.campaigns)."""

from __future__ import annotations

import math
from pathlib import Path

import typer

from ..errors import ConfigError
from ..rendering.markup import NOISE_FLOOR
from ..validation import MAX_RUNS
from .app import app
from .common import (
    CONFIG_OPTION,
    CONTROLLER_OPTION,
    JSON_OPTION,
    console,
    load_aircraft,
    out_option,
    print_json,
    target_option,
    target_value,
    writable_folder,
)

#: Columns of the text table: metric, format.
_SHOWN = {"reduced-g": (("rms_deviation_late_g", "{:.4f}"), ("peak_deviation_late_g", "{:.4f}"),
                        ("settling_time_s", "{:.2f}"), ("usable_duration_s", "{:.1f}")),
          "level": (("nz_var_g2", "{:.4g}"), ("nz_rms_g", "{:.4f}"), ("nz_peak_g", "{:.4f}"),
                    ("nx_var_g2", "{:.3g}"))}  # fmt: skip


def _engine(scheduler, local_cluster, serial, processes):
    chosen = [n for n, on in (("--scheduler", scheduler is not None),
                              ("--local-cluster", local_cluster), ("--serial", serial),
                              ("--processes", processes)) if on]  # fmt: skip
    if len(chosen) > 1:
        raise ConfigError(f"choose one of {', '.join(chosen)}")
    if serial:
        return "serial"
    if processes:
        return "processes"
    return "dask" if (local_cluster or scheduler is not None) else "auto"


def _dispersions(items):
    out = []
    for text in items:
        name, sep, value = text.partition("=")
        if not sep:
            raise ConfigError(f"--disperse {text!r}: expected STATE=SIGMA, e.g. theta=0.01")
        out.append((name.strip(), value))
    return tuple(out)


@app.command()
def montecarlo(
    scenario: str = typer.Argument(..., help="zero-g, partial-g (g-level --g) or level "
                                   "(trimmed level flight, thrust held, for gust variances)."),
    runs: int = typer.Option(100, "--runs", help="Turbulence realisations N; every variant "
                             "flies each (more runs later extend a campaign)."),
    seed: int = typer.Option(0, "--seed", help="Root seed S: run i gets its own seed from "
                             "numpy SeedSequence(S).spawn(N)[i]."),
    g: str | None = target_option(None, "Target level of partial-g: 0..1 [g] or moon, mars "
                                  "(formerly --g)."),
    config: Path | None = CONFIG_OPTION,
    out: Path | None = out_option(None, "Campaign folder (default ./montecarlo-SCENARIO); run "
                                  "again to continue it."),
    control: str = typer.Option("all", "--control", help="none, alpha, alpha+nz or all "
                                "(or a comma-separated list)."),
    compare_fixed: bool = typer.Option(False, "--compare-fixed", help="Also fly the locked "
                                       "wing (same seeds), with the loops it can have."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Existing Dask scheduler, "
                                         "tcp://HOST:PORT."),
    local_cluster: bool = typer.Option(False, "--local-cluster", help="Dask LocalCluster on "
                                       "127.0.0.1."),
    serial: bool = typer.Option(False, "--serial", help="Everything in this process (the "
                                "default for a campaign of under ~1 s of work)."),
    processes: bool = typer.Option(False, "--processes", help="Local process pool without "
                                   "Dask (the default for larger campaigns)."),
    workers: int | None = typer.Option(None, "--workers", help="Worker processes of the pool "
                                       "or LocalCluster (default: the available cores)."),
    sigma: float = typer.Option(1.0, "--sigma", help="Dryden gust intensity [m/s]."),
    length_scale: float = typer.Option(300.0, "--length-scale", help="Dryden scale L [m]."),
    lateral: bool = typer.Option(False, "--lateral", help="Also lateral (v) gusts; default u "
                                 "and w only, as the paper."),
    t_final: float | None = typer.Option(None, "--t-final", help="Simulated time per run [s] "
                                         "(default 30, level 60)."),
    dt: float | None = typer.Option(None, "--dt", help="RK4 step [s] (default: the API's, "
                                    "CampaignSpec.dt = 1/50, the elevator servo integrated "
                                    "exactly; variances within ~1 % of 1/800 s, peaks -6 %: "
                                    "fly 1/800 for peak statistics, docs/performance.md)."),
    gust_dt: float | None = typer.Option(None, "--gust-dt", help="Spacing of the Dryden record "
                                         "[s] (default: the API's, CampaignSpec.gust_dt = "
                                         "1/800); independent of --dt, so that a run flies "
                                         "the same turbulence at any step."),
    transient: float = typer.Option(10.0, "--transient", help="Level flight: start discarded "
                                    "from the statistics [s]."),
    tolerance: float = typer.Option(0.01, "--tolerance", help="Settling band about the "
                                    "g-level [g]."),
    damping_factor: float = typer.Option(20.0, "--damping-factor", help="Extra hinge damping "
                                         "in multiples of the wing's aerodynamic damping."),
    disperse: list[str] = typer.Option([], "--disperse", help="STATE=SIGMA: Gaussian offset "
                                       "of an initial state [SI, rad]; repeatable."),
    series_dt: float | None = typer.Option(None, "--series-dt", help="Keep a decimated time "
                                           "series per run at this spacing [s]."),
    batch: int = typer.Option(4, "--batch", help="Runs per task."),
    max_runs: int = typer.Option(MAX_RUNS, "--max-runs", help="Size limit of --runs (raise "
                                 "it for a larger campaign)."),
    flush_seconds: float = typer.Option(10.0, "--flush-seconds", help="Longest time finished "
                                        "rows stay in memory before a chunk is written [s]."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Progress bar with "
                                  "ETA on stderr."),
    json_out: bool = JSON_OPTION,
    controller: Path | None = CONTROLLER_OPTION,
) -> None:
    """Monte Carlo campaign: N turbulence realisations of a scenario, per control case (and
    locked wing), streamed to Parquet in --out; metric distributions with confidence
    intervals, paired comparisons, figures. Interrupt and run again to continue."""
    from ..campaigns import CampaignSpec, run_campaign
    from ..scenarios import CASES
    from ..validation import MAX_T_FINAL, number
    from ..validation import seed as check_seed
    from ..validation import workers as check_workers

    check_seed(seed, "--seed")
    check_workers(workers, "--workers")
    if t_final is not None:
        number("--t-final", t_final, 0.0, MAX_T_FINAL, low_open=True, unit="s")
    g = target_value(g) if scenario == "partial-g" else g
    folder = writable_folder(out or Path(f"montecarlo-{scenario}"))

    cases = CASES if control == "all" else tuple(c.strip() for c in control.split(","))
    spec = CampaignSpec(scenario=scenario, runs=runs, seed=seed, g=g, cases=cases,
                        compare_fixed=compare_fixed, sigma=sigma, length_scale=length_scale,
                        lateral=lateral, t_final=t_final, transient=transient,
                        **{k: v for k, v in (("dt", dt), ("gust_dt", gust_dt)) if v is not None},
                        tolerance=tolerance, damping_factor=damping_factor,
                        dispersions=_dispersions(disperse), series_dt=series_dt,
                        aircraft=load_aircraft(config), controller=controller)  # fmt: skip
    res = run_campaign(spec, folder, engine=_engine(scheduler, local_cluster, serial,
                                                    processes),
                       workers=workers, scheduler=scheduler, batch=batch,
                       flush_seconds=flush_seconds, progress=progress,
                       figures=out is not None or not json_out,  # the --json rule
                       max_runs=max_runs)  # fmt: skip
    if not res.complete:
        typer.echo(f"interrupted: {len(res.rows)} of {spec.total} runs stored in {folder}; "
                   "run the same command again to continue", err=True)  # fmt: skip
        raise SystemExit(130)
    if json_out:
        print_json({"folder": str(folder), "computed": res.computed, "timing": res.timing,
                    **res.summary}, units=CAMPAIGN_UNITS, files=res.figures)  # fmt: skip
        return
    _print(spec, res)


#: Units of ``montecarlo --json`` keys whose unit is not in the key.
CAMPAIGN_UNITS = {"timing": "s", "sigma": "m/s", "length_scale": "m", "t_final": "s",
                  "dt": "s", "gust_dt": "s", "transient": "s", "tolerance": "g", "g": "g"}


#: Metric names in words for the table.
_WORDS = {"rms_deviation_late_g": "RMS n_z error from 5 s [g]",
          "peak_deviation_late_g": "peak |n_z error| from 5 s [g]",
          "settling_time_s": "settling time [s]", "usable_duration_s": "usable time [s]",
          "nz_var_g2": "n_z variance [g²]", "nz_rms_g": "RMS n_z [g]",
          "nz_peak_g": "peak |Δn_z| [g]", "nx_var_g2": "n_x variance [g²]"}  # fmt: skip


def _fmt(fmt, v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, str):  # the summary's "inf" / "-inf"
        v = float(v) if v in ("inf", "-inf") else v
        if isinstance(v, str):
            return v
    if math.isinf(v):
        return "never" if v > 0 else "-inf"
    return fmt.format(0.0 if abs(v) < NOISE_FLOOR else v)


def min_runs(q: float | None, level: float = 0.95) -> int:
    """Fewest runs with a finite two-sided ``level`` interval: 2 for the mean (q None), else
    the order-statistic interval of the q-quantile (:func:`freewing.campaigns.stats.
    quantile_interval`: both ranks within 1..n)."""
    if q is None:
        return 2
    from scipy import stats

    a = (1.0 - level) / 2
    n = 1
    while not (stats.binom.ppf(a, n, q) >= 1 and stats.binom.ppf(1 - a, n, q) + 1 <= n):
        n += 1
    return n


def _cell(fmt, x: dict, n: int, q: float | None) -> str:
    """Value, and its interval on a second line; "needs N runs" where n is too few."""
    v = _fmt(fmt, x["value" if "value" in x else "mean"])
    need = min_runs(q)
    if n < need:
        return f"{v}\n(≥ {need} runs)"
    lo, hi = x["ci"]
    return f"{v}\n[{_fmt(fmt, lo)}, {_fmt(fmt, hi)}]"


def _print(spec, res) -> None:
    from ..campaigns.summary import kind
    from .common import table

    con = console()
    s = res.summary
    shown = _SHOWN[kind(spec)]
    for v in s["variants"]:
        t = table(f"{v['label']}: {v['n']} runs (seed {spec.seed})")
        for head in ("metric", "n", "mean", "p50", "p95"):
            t.add_column(head, justify="left" if head == "metric" else "right",
                         max_width=22 if head == "metric" else None)
        for m, fmt in shown:
            d = v["metrics"][m]
            t.add_row(_WORDS.get(m, m), str(d["n"]), _cell(fmt, d, d["n"], None),
                      _cell(fmt, d["p50"], v["n"], 0.5), _cell(fmt, d["p95"], v["n"], 0.95),
                      end_section=True)  # fmt: skip
        con.print(t)
    con.print("[95 % intervals]: of the mean by Student's t (n: the runs where the metric is "
              "defined), of the percentiles by order statistics; 'never': a time not reached; "
              f"'(≥ N runs)': too few runs for that interval ({spec.runs} flown); run again with "
              "a larger --runs to extend the campaign.")
    for v in s["variants"]:
        if "settled" in v:
            p = v["settled"]
            con.print(f"{v['label']}: settled within {spec.tolerance:g} g in {p['k']} of "
                      f"{p['n']} runs [{p['ci'][0]:.3f}, {p['ci'][1]:.3f}]")  # fmt: skip
        lin = v.get("lyapunov")
        if lin and "nz_var_g2" in lin:
            d = v["metrics"]["nz_var_g2"]
            con.print(f"{v['label']}: n_z variance Monte Carlo {_fmt('{:.4g}', d['mean'])} g^2 "
                      f"[{_fmt('{:.4g}', d['ci'][0])}, {_fmt('{:.4g}', d['ci'][1])}], Lyapunov "
                      f"(linear, {lin['configuration']}) {lin['nz_var_g2']:.4g} g^2")  # fmt: skip
    first = shown[0][0]
    for c in s["comparisons"]:
        if c["metric"] == first and c["n"] >= 2:
            con.print(f"{first}: {c['a']} - {c['b']} = {c['mean_difference']:+.4g} "
                      f"[{c['ci'][0]:+.4g}, {c['ci'][1]:+.4g}] (paired, {c['n']} runs)")
    for path in res.figures:
        con.print(f"wrote {path}", soft_wrap=True)
    con.print(f"runs in {res.folder} (computed now: {res.computed}; "
              f"{res.timing['wall_s']:.1f} s)", soft_wrap=True)
