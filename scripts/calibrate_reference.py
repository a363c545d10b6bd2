"""Calibrate the shipped aircraft to the paper's trim.

The paper (sec. IV.B) trims its aircraft at 150 m/s, sea level, fuselage alpha = 0 and prints
M0 = 67.39 N m, delta_e0 = 0.02982 rad, T0 = 623.0 N, delta_w0 = 0.02096 rad. Its geometry is
only partly given (Table 1, lengths as fractions of c-bar); the rest is chosen from geometry
(docs/reference-aircraft.md). Four knobs that no geometry fixes are solved for
(:func:`freewing.analysis.calibrate.calibrate`, M0 matched by c-bar):

- wing.mac (c-bar; h_x, w_x and the wing ac scale with it) -> M0 (hinge balance)
- tail.incidence_deg                                       -> delta_e0
- body.cd0                                                 -> T0 (thrust = drag)
- wing.zero_lift_angle_deg                                 -> delta_w0

for each shipped aircraft: "reference" (zero sweep, as the paper analysed it) and "table1-swept"
(Table 1's 10 deg). body.cm0 stays zero.

Usage: python scripts/calibrate_reference.py [--write]
--write rewrites those lines of src/freewing/config/<name>.toml (values rounded to 6
significant figures) in place, atomically, keeping every comment.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import freewing.config
from freewing.analysis.calibrate import calibrate
from freewing.claims.paper import TRIM
from freewing.config.aircraft import REFERENCE_AIRCRAFT, Aircraft
from freewing.io import atomic_write_text

#: Lines rewritten: (section, key) -> the calibrated aircraft's value.
FIELDS = (("wing", "mac"), ("hinge", "position"), ("wing_half", "cg"), ("wing", "ac"),
          ("tail", "incidence_deg"), ("body", "cd0"), ("wing", "zero_lift_angle_deg"))  # fmt: skip


def _literal(v) -> str:
    if isinstance(v, tuple | list):
        return "[" + ", ".join(repr(float(f"{x:.6g}")) for x in v) + "]"
    return repr(float(f"{v:.6g}"))


def rewrite(text: str, values: dict) -> str:
    """Replace the value of each (section, key) in its section, keeping comments."""
    out, section, done = [], None, set()
    for line in text.splitlines(keepends=True):
        m = re.match(r"\[(\w+)\]", line)
        if m:
            section = m.group(1)
        for (sec, key), v in values.items():
            m = re.match(rf"({key}\s*=\s*)(\[[^\]]*\]|[-0-9.e+]+)", line)
            if sec == section and m:
                line = m.group(1) + _literal(v) + line[m.end():]
                done.add((sec, key))
        out.append(line)
    missing = set(values) - done
    if missing:
        raise SystemExit(f"keys not found: {sorted(missing)}")
    return "".join(out)


def main(argv):
    target = {p.key: p.value for p in TRIM}
    for name, filename in REFERENCE_AIRCRAFT.items():
        cal = calibrate(Aircraft.reference(name), target, m0_by="chord")
        print(f"[{name}]")
        for k, e in cal.relative_errors().items():
            print(f"  {k:16s} paper {target[k]:10.5g}  ours {cal.trim[k]:10.5g}  ({e:+.4%})")
        for k, v in cal.knobs.items():
            print(f"  {k} = {v}")
        if "--write" in argv:
            path = Path(freewing.config.__file__).with_name(filename)
            ac = cal.aircraft
            values = {(s, k): getattr(getattr(ac, s), k) for s, k in FIELDS}
            atomic_write_text(path, rewrite(path.read_text(), values))
            print(f"  wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
