"""Fly controller designs on the nonlinear aircraft: the numbers of docs/control.md, "Flying the
designs" (issue 27, item 3).

Usage::

    python scripts/fly_designs.py [CONTROLLER.json ...] [--runs 20] [--weather-runs 20]

Without files it flies the paper's n_z PI with a pitch damper as a state-space controller (the
block's own exercise design, designed at the missions' start, 100 m/s and 1500 m). Prints:

1. :func:`freewing.campaigns.design_verdicts.fly_designs` at sigma = 1 m/s: per design the
   zero-g arc's RMS n_z and specific-force error, the time within +-0.01 g, delivery, actuator
   rates and saturation time, and the paired ratio of arc RMS n_z to the paper's PI (same
   seeds), each with its 95 % interval;
2. the weather availability against sigma: one weather campaign per design (case
   "controller") beside the paper's alpha + n_z case, the same root seed (common random
   numbers), serial in this process.
"""

from __future__ import annotations

import argparse
import datetime
import tempfile
import time
from pathlib import Path

import control

import freewing as fw
from freewing.campaigns.design_verdicts import PAPER_PI, fly_designs
from freewing.campaigns.weather import WeatherSpec, run_weather

G0 = 9.80665


def pi_block() -> fw.StateSpaceController:
    """The paper's n_z PI (Table 2 gains, 20 ms filter) on the hinge moment with a pitch damper
    (elevator 0.1 rad per rad/s of q) as one state-space controller."""
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0, alpha=0.0)
    damped = fw.with_wing_damping(model, 20.0, tr.state, tr.inputs)
    sys_ = control.ss([[-50.0, 0.0], [-G0, 0.0]], [[50.0, 0.0], [0.0, 0.0]],
                      [[-3.0 * G0, 10.0], [0.0, 0.0]], [[0.0, 0.0], [0.0, 0.1]],
                      inputs=["n_z", "q"], outputs=["hinge_moment", "elevator"])  # fmt: skip
    return fw.StateSpaceController.from_statespace(
        sys_, name="pi-block", aircraft=ac, trim=tr, model=damped,
        meta={"method": "the paper's n_z PI + pitch damper, as a block"})


def ci(d, fmt="{:.4f}") -> str:
    return f"{fmt.format(d['mean'])} [{fmt.format(d['ci'][0])}, {fmt.format(d['ci'][1])}]"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="*", type=Path)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--weather-runs", type=int, default=20)
    ap.add_argument("--sigmas", default="0.25,0.5,1,2")
    args = ap.parse_args()
    ac = fw.Aircraft.reference()
    designs = ({p.stem: fw.StateSpaceController.from_file(p, ac) for p in args.files}
               if args.files else {"pi-block": pi_block()})  # fmt: skip
    print(f"# {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC")
    t0 = time.perf_counter()
    out = fly_designs(designs, sigma=1.0, runs=args.runs)
    print(f"\nsigma = 1 m/s, {args.runs} runs per design, same seeds "
          f"({time.perf_counter() - t0:.0f} s)\n")
    print("| design | arc RMS n_z [g] | arc RMS specific-force error [g] | time within 0.01 g "
          "[s] | delivers (>= 10 s) | arc elevator rate RMS [rad/s] | arc hinge-moment rate "
          "RMS [N m/s] | saturation [s] | arc RMS n_z / paper PI |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, s in out["summary"].items():
        d = s["delivered"]
        print(f"| {name} | {ci(s['arc_rms_nz_g'])} | {ci(s['arc_rms_vec_g'])} | "
              f"{ci(s['duration_nz_10mg_s'], '{:.2f}')} | {d['fraction']:.2f} "
              f"[{d['ci'][0]:.2f}, {d['ci'][1]:.2f}] | {ci(s['elevator_rate_rms'], '{:.3f}')} | "
              f"{ci(s['hinge_rate_rms'], '{:.1f}')} | {ci(s['saturation_s'], '{:.2f}')} | "
              f"{ci(s['ratio_to_pi'], '{:.3f}')} |")
    sigmas = tuple(float(v) for v in args.sigmas.split(","))
    print(f"\nweather availability, {args.weather_runs} runs per sigma, root seed 0 "
          f"(P(>= 10 s within 0.01 g) [95 % interval])\n")
    print("| design | " + " | ".join(f"sigma {s:g}" for s in sigmas) + " |")
    print("|---|" + "---|" * len(sigmas))
    for name, ctrl in designs.items():
        spec = WeatherSpec(sigmas=sigmas, runs=args.weather_runs, cases=("alpha+nz",),
                           controller=ctrl)  # fmt: skip
        with tempfile.TemporaryDirectory() as tmp:
            res = run_weather(spec, tmp, engine="serial", figures=False)
        cases = res.summary["cases"]
        rows = [(PAPER_PI, cases["alpha+nz"]), (name, cases["controller"])]
        for label, c in rows if name == next(iter(designs)) else rows[1:]:
            cells = [f"{p['delivered']['fraction']:.2f} [{p['delivered']['ci'][0]:.2f}, "
                     f"{p['delivered']['ci'][1]:.2f}]" for p in c["by_sigma"]]
            print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
