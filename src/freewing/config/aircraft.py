"""Aircraft description: fuselage, hinge and the (right) wing half of a free-wing aircraft.

All quantities are SI (kg, m, kg m^2, N m s/rad). Angles are degrees in files (``*_deg`` keys)
and radians in the properties (``Hinge.sweep``, ``Hinge.dihedral``). Axes follow the paper
"Free-Wing Unmanned Aerial Vehicle as a Microgravity Facility": fuselage axes f (x forward,
y right, z down, origin at the fuselage cg); right-wing axes rw, obtained from f by the 3-1-2
rotation (sweep Lambda about z, dihedral Gamma about x, hinge angle theta_w about y), origin at
the hinge-line intersection. The left half is the mirror image of the right one in the x_f-z_f
plane. Inertias are tensors (angular momentum = inertia @ omega, off-diagonals are minus the
products of inertia), each about the body's own cg in its own axes.

Every model is frozen and rejects unknown keys. To add a top-level section (aerodynamics,
geometry, ...), subclass `ConfigModel` and add one optional field to `Aircraft`.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import tomli_w
from pydantic import AfterValidator, Field, ValidationError

from freewing.config.actuators import Actuators
from freewing.config.aero_sections import (
    AerodynamicModel,
    Body,
    Fin,
    Lateral,
    Limits,
    Propulsion,
    Tail,
    Wing,
)
from freewing.config.base import (
    ConfigModel,
    HingeAngleDeg,
    InertiaTensor,
    Mass,
    Real,
    Vec3,
    _in_symmetry_plane,
    _readonly,
)
from freewing.config.envelope import Envelope
from freewing.config.sensors import Sensors
from freewing.errors import ConfigError
from freewing.validation import shown

#: Shipped aircraft: name -> file in this package (:meth:`Aircraft.reference`).
REFERENCE_AIRCRAFT = {"reference": "reference.toml", "table1-swept": "table1-swept.toml"}


def reference_text(name: str = "reference") -> str:
    """The commented TOML text of a shipped aircraft (:data:`REFERENCE_AIRCRAFT`)."""
    if name not in REFERENCE_AIRCRAFT:
        raise ConfigError(f"reference aircraft {name!r}: unknown; the shipped ones are "
                          f"{', '.join(REFERENCE_AIRCRAFT)}")
    res = resources.files(__package__).joinpath(REFERENCE_AIRCRAFT[name])
    return res.read_text(encoding="utf-8")


# --- sections -------------------------------------------------------------------------------


#: Largest mechanical hinge damping, N m s/rad (:class:`Hinge`).
MAX_HINGE_DAMPING = 1e6


class _RigidBody(ConfigModel):
    mass: Mass = Field(description="kg")
    inertia: InertiaTensor = Field(description="kg m^2, tensor about the body's own cg, own axes")

    @property
    def inertia_matrix(self) -> np.ndarray:
        """Inertia tensor [kg m^2] as a read-only (3, 3) float64 array (a fresh copy)."""
        return _readonly(self.inertia)


class Fuselage(_RigidBody):
    """Fuselage (with payload, tail and engine): mass [kg] and inertia tensor [kg m^2] about
    the fuselage cg in fuselage axes. Reference: m_f = 4/5 m = 200 kg (paper, Table 1)."""


class Hinge(ConfigModel):
    """Hinge lines of the two mechanically linked wing halves (paper, Table 1 and Fig. 3).

    position: hinge-line intersection from the fuselage cg [m], fuselage axes; y = 0.
    sweep_deg, dihedral_deg: hinge-axis sweepback Lambda and dihedral Gamma [deg], positive
    when the hinge lines are swept back and directed upward; ``|angle| < 90``.
    damping: mechanical hinge damping [N m s/rad] about the hinge, both halves together, within
    0..:data:`MAX_HINGE_DAMPING` (beyond it the hinge's time constant I/c is about a
    microsecond for the reference wing, Iyy = 0.63 kg m^2 per half: a locked wing in all but
    name, and a stiffness no integration step resolves).
    """

    position: Annotated[Vec3, AfterValidator(_in_symmetry_plane)]
    sweep_deg: HingeAngleDeg
    dihedral_deg: HingeAngleDeg
    damping: Annotated[Real, Field(ge=0.0, le=MAX_HINGE_DAMPING)]

    @property
    def sweep(self) -> float:
        """Sweepback Lambda [rad]."""
        return math.radians(self.sweep_deg)

    @property
    def dihedral(self) -> float:
        """Dihedral Gamma [rad]."""
        return math.radians(self.dihedral_deg)


class WingHalf(_RigidBody):
    """The right wing half (the left one is its mirror image in the x_f-z_f plane).

    mass [kg]; cg [m] from the hinge-line intersection in right-wing axes; inertia tensor
    [kg m^2] about its own cg in right-wing axes. Reference: m_w = 1/10 m = 25 kg (Table 1).
    """

    cg: Vec3


class Aircraft(ConfigModel):
    """A complete free-wing aircraft description; see the module docstring for conventions."""

    name: str = "unnamed"
    description: str = ""
    fuselage: Fuselage
    hinge: Hinge
    wing_half: WingHalf
    wing: Wing | None = None
    tail: Tail | None = None
    fin: Fin | None = None
    body: Body | None = None
    propulsion: Propulsion = Propulsion()
    limits: Limits = Limits()
    aerodynamic_model: AerodynamicModel = AerodynamicModel()
    envelope: Envelope = Envelope()
    lateral: Lateral = Lateral()
    actuators: Actuators = Actuators()
    sensors: Sensors = Sensors()

    def require_aerodynamics(self, source: str = "aircraft") -> None:
        """Raise ConfigError naming the missing sections the aerodynamic model needs."""
        missing = [k for k in ("wing", "tail", "fin", "body") if getattr(self, k) is None]
        if missing:
            raise ConfigError(
                f"{source}: the aerodynamic model needs the section(s) "
                f"{', '.join('[' + m + ']' for m in missing)}; add them or use aerodynamics=False"
            )

    @property
    def total_mass(self) -> float:
        """m_f + 2 m_w [kg]."""
        return self.fuselage.mass + 2.0 * self.wing_half.mass

    # --- construction ---------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "aircraft") -> Aircraft:
        """Validate a plain dict in the file's form; `source` prefixes error messages."""
        try:
            try:
                return cls.model_validate(data)
            except ValidationError as exc:
                raise ConfigError(f"{source}: {_describe(exc)}") from exc
        except RecursionError:
            raise ConfigError(f"{source}: values nested too deeply (no aircraft field nests "
                              "more than a 3 x 3 array)") from None  # fmt: skip

    @classmethod
    def from_toml(cls, path: str | Path) -> Aircraft:
        """Load and validate a TOML file."""
        from freewing.config.base import read_config_text

        path = Path(path)
        return cls._from_toml_text(read_config_text(path), str(path))

    @classmethod
    def reference(cls, name: str = "reference") -> Aircraft:
        """A shipped aircraft by name (:data:`REFERENCE_AIRCRAFT`): "reference" (default), the
        aircraft the paper analysed (Table 1 with zero sweep, sec. IV.A), or "table1-swept"
        (Table 1 as printed, sweep 10 deg); both calibrated to the paper's trim (inertias
        estimated; docs/reference-aircraft.md)."""
        filename = REFERENCE_AIRCRAFT.get(name)
        if filename is None:
            raise ConfigError(f"reference aircraft {name!r}: unknown; the shipped ones are "
                              f"{', '.join(REFERENCE_AIRCRAFT)}")
        return cls._from_toml_text(reference_text(name), filename)

    @classmethod
    def _from_toml_text(cls, text: str, source: str) -> Aircraft:
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{source}: invalid TOML: {exc}") from exc
        except RecursionError:
            raise ConfigError(f"{source}: arrays or tables nested too deeply (no aircraft file "
                              "nests more than a few levels)") from None  # fmt: skip
        return cls.from_dict(data, source=source)

    def replace(self, **overrides: Any) -> Aircraft:
        """New validated aircraft with dotted-path overrides in the file's form, e.g.
        ``ac.replace(**{"hinge.sweep_deg": 5.0, "wing_half.mass": 20.0})``."""
        data = self.to_dict()
        for key, value in overrides.items():
            *sections, leaf = key.split(".")
            node = data
            for i, part in enumerate(sections):
                node = node.setdefault(part, {})
                if not isinstance(node, dict):
                    prefix = ".".join(sections[: i + 1])
                    raise ConfigError(f"Aircraft.replace: {key}: {prefix} is not a section")
            node[leaf] = value
        return self.from_dict(data, source="Aircraft.replace")

    # --- output ---------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """Plain dict in the file's form (degrees, lists); absent optional sections omitted."""
        return self.model_dump(mode="json", exclude_none=True)

    def to_toml(self, path: str | Path) -> None:
        """Write atomically: a temp file in the same directory, then os.replace."""
        from freewing.io import atomic_write_text

        atomic_write_text(path, tomli_w.dumps(self.to_dict()))

    def content_hash(self) -> str:
        """Hex sha256 of the canonical JSON dump (sorted keys, compact); for caches."""
        dump = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(dump.encode()).hexdigest()


# --- error formatting -----------------------------------------------------------------------

_MESSAGES = {"missing": "missing required key", "extra_forbidden": "unknown key"}


def _describe(exc: ValidationError) -> str:
    """One line: ``field: reason (got value)`` per error, joined by '; '."""
    parts = []
    for err in exc.errors():
        loc = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err["loc"])
        loc = loc.lstrip(".") or "(top level)"
        if err["type"] == "value_error":
            msg = str(err["ctx"]["error"])
        else:
            msg = _MESSAGES.get(err["type"], err["msg"])
        got = "" if err["type"] == "missing" else f" (got {shown(err['input'])})"
        parts.append(f"{loc}: {msg}{got}")
    return "; ".join(parts)
