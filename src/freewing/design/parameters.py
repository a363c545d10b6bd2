"""Design parameters of a study: what can be varied, how it is named, and how a value is put
into a :class:`~freewing.design.evaluate.Design`.

A parameter is either

- a number of the aircraft file, by its dotted path in the file's form, with an index for a
  vector or matrix entry: ``hinge.sweep_deg`` (deg), ``wing.ac[0]`` (m), ``wing_half.cg[0]``
  (m), ``fuselage.inertia[1][1]`` (kg m^2); units are those of the file (SI, degrees in
  ``*_deg`` keys). An indexed entry is set by replacing the whole vector through
  :meth:`freewing.config.Aircraft.replace`, so the file's validation still applies;
- or a setting of the control system: ``damping_factor`` (extra mechanical hinge damping in
  multiples of the wing's aerodynamic damping, paper sec. IV.B: 20), ``alpha.kp`` (rad/rad),
  ``alpha.ki`` (1/s), ``alpha.servo_tau`` (s), ``nz.kp`` (N s^2), ``nz.ki`` (N s),
  ``nz.sensor_tau`` (s) (paper Table 2; :mod:`freewing.control`).

Shortcuts (:data:`SHORTCUTS`) name the paper's design variables (sec. IV.C, last paragraph:
"position of the hinge axis, aerodynamic center of the wing, mass distribution, or hinge axis
sweepback angle").
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError

#: Shortcut -> canonical name, with the meaning (units) shown in errors and help.
SHORTCUTS: dict[str, tuple[str, str]] = {
    "hinge_to_ac": ("wing.ac[0]", "x of the wing ac from the hinge, wing axes [m]; < 0: ac "
                    "behind the hinge (reference -cbar/8)"),
    "hinge_x": ("hinge.position[0]", "x of the hinge-line intersection from the fuselage cg "
                "[m] (reference +cbar/8)"),
    "wing_cg_x": ("wing_half.cg[0]", "x of the wing-half cg from the hinge, wing axes [m] "
                  "(reference -3/8 cbar)"),
    "sweep": ("hinge.sweep_deg", "hinge sweepback Lambda [deg]"),
    "dihedral": ("hinge.dihedral_deg", "hinge dihedral Gamma [deg]"),
    "hinge_damping": ("hinge.damping", "mechanical hinge damping of the file [N m s/rad]"),
    "damping_factor": ("damping_factor", "extra hinge damping / wing aerodynamic damping [-]"),
    "alpha_kp": ("alpha.kp", "alpha controller proportional gain [rad/rad]"),
    "alpha_ki": ("alpha.ki", "alpha controller integral gain [1/s]"),
    "servo_tau": ("alpha.servo_tau", "elevator servo time constant [s]"),
    "nz_kp": ("nz.kp", "n_z controller proportional gain [N s^2]"),
    "nz_ki": ("nz.ki", "n_z controller integral gain [N s]"),
}

#: Control-system settings (not in the aircraft file): name -> unit.
CONTROL_SETTINGS = {"damping_factor": "-", "alpha.kp": "rad/rad", "alpha.ki": "1/s",
                    "alpha.servo_tau": "s", "nz.kp": "N s^2", "nz.ki": "N s",
                    "nz.sensor_tau": "s"}  # fmt: skip

_UNITS = {"position": "m", "cg": "m", "ac": "m", "span": "m", "mac": "m", "length": "m",
          "diameter": "m", "mass": "kg", "inertia": "kg m^2", "area": "m^2",
          "damping": "N m s/rad", "max_thrust": "N", "hinge_moment": "N m"}  # fmt: skip
_PATH = re.compile(r"^([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)((?:\[\d+\])*)$")


@dataclass(frozen=True)
class Parameter:
    """One design parameter: ``name`` canonical (dotted path with indices, or a control
    setting), ``key`` the file key (``wing.ac``) and ``index`` the entry in it (``(0,)``)."""

    name: str
    key: str
    index: tuple[int, ...] = ()

    @property
    def unit(self) -> str:
        """Unit of the value, as in the aircraft file ("-" if dimensionless or unknown)."""
        if self.control:
            return CONTROL_SETTINGS[self.name]
        leaf = self.key.rsplit(".", 1)[-1]
        return "deg" if leaf.endswith("_deg") else _UNITS.get(leaf, "-")

    @property
    def control(self) -> bool:
        """True for a control-system setting, False for a number of the aircraft file."""
        return self.name in CONTROL_SETTINGS

    def value(self, design) -> float:
        """The parameter's value in ``design`` (a :class:`~freewing.design.evaluate.Design`)."""
        if self.name == "damping_factor":
            return float(design.damping_factor)
        if self.control:
            loop, attr = self.name.split(".")
            return float(getattr(getattr(design, loop), attr))
        node = design.aircraft.to_dict()
        for part in self.key.split("."):
            node = node[part]
        for i in self.index:
            node = node[i]
        return float(node)


def parameter(name: str, aircraft) -> Parameter:
    """The :class:`Parameter` called ``name`` (a shortcut, a control setting or a dotted path of
    ``aircraft``'s file form). Raises ConfigError with a one-line reason naming it."""
    text = name.strip()
    canonical = SHORTCUTS.get(text, (text, ""))[0]
    if canonical in CONTROL_SETTINGS:
        return Parameter(canonical, canonical)
    m = _PATH.match(canonical)
    if m is None:
        raise ConfigError(f"design parameter {name!r}: not a dotted path like wing.ac[0] nor "
                          f"one of {', '.join(sorted(SHORTCUTS))}")  # fmt: skip
    key, index = m.group(1), tuple(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    node, seen = aircraft.to_dict(), []
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            where = f"section [{'.'.join(seen)}]" if seen else "the aircraft file"
            known = ", ".join(sorted(node)) if isinstance(node, dict) else "none, not a section"
            raise ConfigError(f"design parameter {name!r}: {part!r} is not a key of {where} "
                              f"(keys: {known}; shortcuts: {', '.join(sorted(SHORTCUTS))}; "
                              f"control settings: {', '.join(CONTROL_SETTINGS)})")  # fmt: skip
        node = node[part]
        seen.append(part)
    for depth, i in enumerate(index):
        if not isinstance(node, list) or i >= len(node):
            size = len(node) if isinstance(node, list) else "no"
            raise ConfigError(f"design parameter {name!r}: index {i} at depth {depth + 1} is "
                              f"out of range ({key} has {size} entries there)")  # fmt: skip
        node = node[i]
    if isinstance(node, list):
        raise ConfigError(f"design parameter {name!r}: {key} is a vector; name one entry, "
                          f"e.g. {canonical}[0]")  # fmt: skip
    if isinstance(node, bool) or not isinstance(node, int | float):
        raise ConfigError(f"design parameter {name!r}: {key} is not a number ({node!r})")
    return Parameter(canonical, key, index)


def apply(design, values: dict[Parameter, float]):
    """A new design with ``values`` set. Aircraft entries are grouped by file key, so a vector
    is replaced whole once; raises ConfigError if the aircraft file's validation fails, and
    ValueError if a controller rejects a setting."""
    overrides: dict[str, object] = {}
    data = design.aircraft.to_dict()
    changes: dict = {}
    for p, v in values.items():
        v = float(v)
        if p.name == "damping_factor":
            changes["damping_factor"] = v
        elif p.control:
            loop, attr = p.name.split(".")
            changes[loop] = replace(changes.get(loop, getattr(design, loop)), **{attr: v})
        elif not p.index:
            overrides[p.key] = v
        else:
            if p.key not in overrides:
                node = data
                for part in p.key.split("."):
                    node = node[part]
                overrides[p.key] = node
            node = overrides[p.key]
            for i in p.index[:-1]:
                node = node[i]
            node[p.index[-1]] = v
    if overrides:
        changes["aircraft"] = design.aircraft.replace(**overrides)
    return replace(design, **changes) if changes else design


def _number(text: str, name: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"design parameter {name!r}: {what} {text!r} is not a number") from None
    if not math.isfinite(v):
        raise ConfigError(f"design parameter {name!r}: {what} must be finite, got {text!r}")
    return v


def _split(spec: str) -> tuple[str, str]:
    if "=" not in spec:
        raise ConfigError(f"design parameter {spec!r}: expected NAME=VALUES, e.g. "
                          "hinge.sweep_deg=0:30:7")  # fmt: skip
    name, _, values = spec.partition("=")
    return name.strip(), values.strip()


def parse_grid(spec: str, aircraft, max_points: int | None = None
               ) -> tuple[Parameter, np.ndarray]:  # fmt: skip
    """``NAME=LO:HI:N`` (N evenly spaced values, ends included), ``NAME=V1,V2,...`` or
    ``NAME=V`` -> (parameter, values). Raises ConfigError naming the parameter, also for N
    above ``max_points`` (default :data:`freewing.validation.MAX_GRID_POINTS`)."""
    from ..validation import MAX_GRID_POINTS, size_limit

    name, text = _split(spec)
    p = parameter(name, aircraft)
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ConfigError(f"design parameter {name!r}: range {text!r} must be LO:HI:N")
        lo, hi = (_number(t, name, w) for t, w in zip(parts[:2], ("LO", "HI"), strict=True))
        n = _number(parts[2], name, "N")
        if n != int(n) or n < 1:
            raise ConfigError(f"design parameter {name!r}: N must be an integer >= 1, "
                              f"got {parts[2]!r}")  # fmt: skip
        if int(n) == 1 and lo != hi:
            raise ConfigError(f"design parameter {name!r}: N = 1 needs LO = HI, got {text!r}")
        if int(n) > 1 and not lo < hi:
            raise ConfigError(f"design parameter {name!r}: range {text!r} needs LO < HI")
        size_limit(f"design parameter {name!r}: N", int(n), max_points or MAX_GRID_POINTS,
                   "--max-points")  # fmt: skip
        return p, np.linspace(lo, hi, int(n))
    items = [t for t in text.split(",") if t.strip()]
    if not items:
        raise ConfigError(f"design parameter {name!r}: no values given")
    return p, np.array([_number(t.strip(), name, "value") for t in items])


def parse_bounds(spec: str, aircraft) -> tuple[Parameter, float, float]:
    """``NAME=LO:HI`` -> (parameter, lo, hi) with lo < hi. Raises ConfigError naming it."""
    name, text = _split(spec)
    p = parameter(name, aircraft)
    parts = text.split(":")
    if len(parts) != 2:
        raise ConfigError(f"design variable {name!r}: bounds {text!r} must be LO:HI")
    lo, hi = (_number(t, name, w) for t, w in zip(parts, ("LO", "HI"), strict=True))
    if not lo < hi:
        raise ConfigError(f"design variable {name!r}: bounds {text!r} need LO < HI")
    return p, lo, hi
