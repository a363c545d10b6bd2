"""Calibrate four free coefficients of the reference aircraft to the paper's trim.

The paper (sec. IV.B) trims its aircraft at 150 m/s, sea level, fuselage alpha = 0 and prints
M0 = 67.39 N m, delta_e0 = 0.02982 rad, T0 = 623.0 N, delta_w0 = 0.02096 rad. Its geometry is
only partly given (Table 1); the rest of the reference aircraft is chosen from geometry
(docs/reference-aircraft.md). Four coefficients that no geometry fixes are then solved for so
that our trim reproduces the four numbers:

- wing.zero_lift_angle_deg -> delta_w0 (wing lift must carry the weight at that deflection)
- body.cm0                 -> M0       (sets the tail load, hence the wing lift, hence M0)
- tail.incidence_deg       -> delta_e0
- body.cd0                 -> T0       (thrust = drag)

Usage: python scripts/calibrate_reference.py [--write]
--write rewrites those four lines of src/freewing/config/reference.toml (values rounded to
6 significant figures) in place, atomically.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import root

import freewing as fw
import freewing.config
from freewing.analysis.trim import trim
from freewing.config.aircraft import Aircraft
from freewing.io import atomic_write_text

PAPER = {"hinge_moment": 67.39, "elevator": 0.02982, "thrust": 623.0, "wing_deflection": 0.02096}
KNOBS = ("wing.zero_lift_angle_deg", "body.cm0", "tail.incidence_deg", "body.cd0")
SCALE = np.array([1.0, 0.01, 1.0, 0.01])


def trimmed(values):
    ac = Aircraft.reference().replace(**dict(zip(KNOBS, values.tolist(), strict=True)))
    r = trim(fw.FreeWing(ac), airspeed=150.0, altitude=0.0, alpha=0.0)
    return np.array([getattr(r, k) for k in PAPER])


def rewrite(text: str, values: dict) -> str:
    """Replace the value of each dotted key in its section, keeping comments."""
    out, section, done = [], None, set()
    for line in text.splitlines(keepends=True):
        m = re.match(r"\[(\w+)\]", line)
        if m:
            section = m.group(1)
        for k, v in values.items():
            sec, key = k.split(".")
            m = re.match(rf"({key}\s*=\s*)[-0-9.e+]+", line)
            if sec == section and m:
                line = m.group(1) + repr(v) + line[m.end():]
                done.add(k)
        out.append(line)
    missing = set(values) - done
    if missing:
        raise SystemExit(f"keys not found in reference.toml: {sorted(missing)}")
    return "".join(out)


def main(argv):
    target = np.array(list(PAPER.values()))
    ref = Aircraft.reference()
    x0 = np.array([ref.wing.zero_lift_angle_deg, ref.body.cm0, ref.tail.incidence_deg,
                   ref.body.cd0])  # fmt: skip
    sol = root(lambda z: trimmed(z * SCALE) / target - 1.0, x0 / SCALE, method="hybr")
    values = [float(f"{v:.6g}") for v in sol.x * SCALE]
    got = trimmed(np.array(values))
    for (k, t), g in zip(PAPER.items(), got, strict=True):
        print(f"{k:16s} paper {t:10.5g}  ours {g:10.5g}  ({100 * (g / t - 1):+.4f} %)")
    for k, v in zip(KNOBS, values, strict=True):
        print(f"{k} = {v}")
    if "--write" in argv:
        path = Path(freewing.config.__file__).with_name("reference.toml")
        atomic_write_text(path, rewrite(path.read_text(), dict(zip(KNOBS, values, strict=True))))
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
