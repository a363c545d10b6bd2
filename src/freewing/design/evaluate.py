"""One design point: trim, stability and gust response of a free-wing design.

Per point (paper sec. IV.A-C): trim the free wing (150 m/s, sea level, fuselage alpha 0 by
default; :func:`freewing.analysis.trim.trim`), add the extra hinge damping
(:func:`freewing.control.with_wing_damping`), linearize once (:func:`freewing.analysis.
linearize.linearize`), close the longitudinal loops of the chosen configuration around the
longitudinal subsystem, find the eigenmotions (:func:`freewing.analysis.modes.modes`) and the
Lyapunov variances of n_x and n_z for Dryden u and w gusts
(:func:`freewing.analysis.spectra.gust_variances`, the method of
:meth:`freewing.analysis.spectra.GustModels.variance_lyapunov`; paper: L = 300 m,
sigma = 1 m/s, isotropic, independent components, so the variances add).

Requirements (defaults of :class:`Study`):

- longitudinal: every mode of the longitudinal closed loop is asymptotically stable (the
  neutral modes |lambda| < :data:`freewing.analysis.modes.ZERO_EIG` are left out: the flight-path
  mode that holding alpha and n_z leaves neutral, which the gusts do not excite), and every
  oscillatory one has a damping ratio >= ``min_damping``. The damping margin is
  min zeta - min_damping over these modes, a real mode counting zeta = +1 (stable) or -1;
- lateral (only with ``lateral=True``; the controllers act on the longitudinal motion only, so
  the lateral modes are those of the free wing with its hinge damping): the dutch roll has
  zeta >= ``min_damping``, the roll subsidence is stable, and the spiral is stable or doubles
  no faster than ``min_spiral_doubling`` s (MIL-F-8785C sec. 3.3.1.3, Level 1: 20 s). The
  reference aircraft's spiral is slightly unstable (lambda = +0.0021 1/s, doubling in 330 s):
  it passes.

Trim and linearization are cached per aircraft (and damping factor), so a grid over
controller gains costs only the closed loop, the modes and the variances per point.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..analysis.linearize import linearize, longitudinal
from ..analysis.modes import ZERO_EIG, modes
from ..analysis.spectra import closed_loop, gust_variances
from ..analysis.trim import trim
from ..config import Aircraft
from ..control import AlphaController, NzController, with_wing_damping
from ..environment.turbulence import Dryden
from ..errors import ConfigError, FreewingError
from ..model import FreeWing

#: Configurations a design is assessed in (paper sec. IV.C) -> the controllers that are on.
CONFIGURATIONS = {"free": (), "free+alpha": ("alpha",), "free+alpha+nz": ("alpha", "nz")}
#: Longitudinal and lateral modes reported by name (a damping ratio each, NaN if absent).
NAMED_MODES = ("wing", "short_period", "phugoid", "dutch_roll")
LATERAL_MODES = ("dutch_roll", "roll_subsidence", "spiral")
#: Columns of a point's result, in table order (see :meth:`Evaluator.evaluate`).
METRICS = (
    "feasible", "status", "reason", "objective", "sigma_nz", "sigma_nx", "sigma_nz_u",
    "sigma_nz_w", "sigma_nx_u", "sigma_nx_w", "damping_margin", "lateral_margin",
    "zeta_wing", "zeta_short_period", "zeta_phugoid", "zeta_dutch_roll", "spiral_eigenvalue",
    "hinge_moment", "elevator", "thrust", "wing_deflection",
)  # fmt: skip
#: Gust inputs of the closed loop: u and w at wing and tail together, and at the tail only.
GUSTS = ("u_gust", "w_gust", "u_gust_tail", "w_gust_tail")
#: Failures recorded for a point: exceptions of the model and the numerics, not bugs.
POINT_ERRORS = (FreewingError, ValueError, ArithmeticError, np.linalg.LinAlgError)


@dataclass(frozen=True)
class Design:
    """What a study varies: the aircraft and the control-system settings.

    damping_factor: extra mechanical hinge damping in multiples of the wing's aerodynamic
    damping at the trim (paper sec. IV.B: x20); alpha, nz: the PI controllers (paper Table 2).
    """

    aircraft: Aircraft
    damping_factor: float = 20.0
    alpha: AlphaController = field(default_factory=AlphaController)
    nz: NzController = field(default_factory=NzController)

    @classmethod
    def reference(cls) -> Design:
        """The reference aircraft with the paper's controllers and x20 hinge damping."""
        return cls(Aircraft.reference())


@dataclass(frozen=True)
class Study:
    """Flight condition, gust field, objective and requirements of a design study.

    configuration: one of :data:`CONFIGURATIONS`; airspeed m/s, altitude m (ISA), alpha: the
    fuselage angle of attack of the trim, rad (paper: 150 m/s, sea level, 0); length_scale m
    and sigma m/s of the Dryden field (paper: 300 m, 1 m/s); objective sigma_nz + weight_nx
    sigma_nx (g); min_damping: required damping ratio [-]; lateral: also require the lateral
    modes; min_spiral_doubling: s.
    """

    configuration: str = "free+alpha"
    airspeed: float = 150.0
    altitude: float = 0.0
    alpha: float = 0.0
    length_scale: float = 300.0
    sigma: float = 1.0
    weight_nx: float = 0.0
    min_damping: float = 0.05
    lateral: bool = False
    min_spiral_doubling: float = 20.0

    def __post_init__(self):
        if self.configuration not in CONFIGURATIONS:
            raise ConfigError(f"configuration {self.configuration!r} is not one of "
                              f"{', '.join(CONFIGURATIONS)}")  # fmt: skip
        for name in ("airspeed", "length_scale", "min_spiral_doubling"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ConfigError(f"{name} must be finite and > 0, got {getattr(self, name)!r}")
        if not (math.isfinite(self.weight_nx) and self.weight_nx >= 0):
            raise ConfigError(f"weight_nx must be finite and >= 0, got {self.weight_nx!r}")
        if not -1.0 <= self.min_damping < 1.0:
            raise ConfigError(f"min_damping must be in [-1, 1), got {self.min_damping!r}")

    def turbulence(self) -> Dryden:
        """The Dryden field at the study's airspeed."""
        return Dryden(length_scale=self.length_scale, sigma=self.sigma, airspeed=self.airspeed)


def _empty() -> dict:
    row = dict.fromkeys(METRICS, math.nan)
    row.update(feasible=False, status="", reason="")
    return row


def _eig(m) -> str:
    return f"{m.name} mode, lambda = {m.eigenvalue_real:+.4g} +- {m.eigenvalue_imag:.4g}j 1/s"


class Evaluator:
    """Evaluates designs for one :class:`Study` (default: ``Study()``); caches trims and
    linearizations of the last ``cache_size`` aircraft (keyed by content hash) and damping
    factors."""

    def __init__(self, study: Study | None = None, cache_size: int = 16):
        self.study = study = Study() if study is None else study
        self.turbulence = study.turbulence()
        self._cache: OrderedDict = OrderedDict()
        self._size = cache_size

    def _cached(self, key, make):
        if key in self._cache:
            self._cache.move_to_end(key)
            return self._cache[key]
        value = make()
        self._cache[key] = value
        if len(self._cache) > self._size:
            self._cache.popitem(last=False)
        return value

    def _trim(self, aircraft: Aircraft):
        s = self.study
        model = FreeWing(aircraft)
        return model, trim(model, airspeed=s.airspeed, altitude=s.altitude, alpha=s.alpha)

    def _plant(self, aircraft: Aircraft, key: str, damping_factor: float):
        """(trim, longitudinal plant, lateral modes, wing-to-tail delay s), or the exception
        that prevented them (cached too, so a failed trim is not retried per gain)."""
        try:
            model, tr = self._cached(("trim", key), lambda: self._trim(aircraft))
        except POINT_ERRORS as exc:
            return exc
        try:
            damped = with_wing_damping(model, damping_factor, tr.state, tr.inputs)
            lin = linearize(damped, tr)
            if not np.all(np.isfinite(lin.A)):
                raise ValueError("the state matrix is not finite")
            lateral = [m for m in modes(lin, self.study.airspeed) if m.name in LATERAL_MODES]
        except POINT_ERRORS as exc:
            return ValueError(f"linear model at the trim: {exc}")
        delay = damped.arrays.ap[AERO_INDEX["downwash_arm"]] / self.study.airspeed
        return tr, longitudinal(lin), lateral, float(delay)

    def evaluate(self, design: Design) -> dict:
        """The metrics :data:`METRICS` of ``design``: feasible (bool), status ("ok", "trim"
        (no trim, or no usable linear model at it), "unstable", "damping", "lateral",
        "variance"; "config" is set by :meth:`evaluate_values`),
        reason (one line, empty if feasible), objective and sigma_* (g; u, w: per gust
        component; NaN unless stable), damping_margin and lateral_margin (see the module
        docstring), zeta_* [-] of the named modes, spiral_eigenvalue (1/s), and the trim
        controls hinge_moment (N m), elevator (rad), thrust (N), wing_deflection (rad)."""
        row, s = _empty(), self.study
        key = design.aircraft.content_hash()
        plant = self._cached(("plant", key, design.damping_factor),
                             lambda: self._plant(design.aircraft, key, design.damping_factor))
        if isinstance(plant, Exception):
            row.update(status="trim", reason=str(plant))
            return row
        tr, plant, lateral, delay = plant
        row.update(hinge_moment=tr.hinge_moment, elevator=tr.elevator, thrust=tr.thrust,
                   wing_deflection=tr.wing_deflection)  # fmt: skip
        ctrl = [getattr(design, c).state_space() for c in CONFIGURATIONS[s.configuration]]
        loop = closed_loop(plant, ctrl, GUSTS, ("n_x", "n_z"))
        long_modes = [m for m in modes(loop, s.airspeed) if m.natural_frequency >= ZERO_EIG]
        for m in (*long_modes, *lateral):
            if m.name in NAMED_MODES and math.isnan(row[f"zeta_{m.name}"]):
                row[f"zeta_{m.name}"] = m.damping
            if m.name == "spiral":
                row["spiral_eigenvalue"] = m.eigenvalue_real
        worst = min(long_modes, key=lambda m: m.damping)
        row["damping_margin"] = worst.damping - s.min_damping
        lateral_margins = self._lateral_margins(lateral)
        row["lateral_margin"] = min([1.0, *(v for _, v in lateral_margins)])
        unstable = [m for m in long_modes if m.eigenvalue_real >= 0.0]
        if unstable:
            row.update(status="unstable", reason=f"unstable closed loop ({s.configuration}): "
                       + "; ".join(_eig(m) for m in unstable))  # fmt: skip
            return row
        try:
            var = gust_variances(loop, delay, self.turbulence)
        except POINT_ERRORS as exc:
            row.update(status="variance", reason=f"gust variance: {exc}")
            return row
        for (r, g), v in var.items():
            row[f"sigma_{r.replace('_', '')}_{g}"] = math.sqrt(v)
        row["sigma_nz"] = math.sqrt(var["n_z", "u"] + var["n_z", "w"])
        row["sigma_nx"] = math.sqrt(var["n_x", "u"] + var["n_x", "w"])
        row["objective"] = row["sigma_nz"] + s.weight_nx * row["sigma_nx"]
        if row["damping_margin"] < 0.0:
            row.update(status="damping", reason=f"{_eig(worst)}: damping ratio "
                       f"{worst.damping:.4g} < the required {s.min_damping:g}")  # fmt: skip
        elif s.lateral and row["lateral_margin"] < 0.0:
            row.update(status="lateral", reason="lateral requirement missed: " + "; ".join(
                f"{_eig(m)} (margin {v:.3g})" for m, v in lateral_margins if v < 0))
        else:
            row.update(status="ok", feasible=True)
        return row

    def _lateral_margins(self, lateral) -> list[tuple[object, float]]:
        """(mode, margin) of each lateral mode: dutch roll zeta - min_damping; roll
        subsidence +1 if stable else -1; spiral +1 if stable, else (time to double /
        min_spiral_doubling - 1) capped at 1. Negative: the requirement is missed."""
        s, out = self.study, []
        for m in lateral:
            if m.name == "dutch_roll":
                out.append((m, m.damping - s.min_damping))
            elif m.eigenvalue_real < 0.0:
                out.append((m, 1.0))
            elif m.name == "spiral":
                doubling = math.log(2) / max(m.eigenvalue_real, 1e-300)
                out.append((m, min(1.0, doubling / s.min_spiral_doubling - 1.0)))
            else:
                out.append((m, -1.0))
        return out

    def evaluate_values(self, base: Design, values: dict) -> tuple[Design | None, dict]:
        """(design, metrics) of ``base`` with ``values`` ({Parameter: value}) set; a design the
        aircraft file's or a controller's validation rejects gives (None, status "config")."""
        from .parameters import apply

        try:
            design = apply(base, values)
            if design.damping_factor < 0 or not math.isfinite(design.damping_factor):
                raise ValueError(f"damping_factor must be finite and >= 0, got "
                                 f"{design.damping_factor!r}")  # fmt: skip
        except (ConfigError, ValueError) as exc:
            row = _empty()
            row.update(status="config", reason=f"invalid design: {exc}")
            return None, row
        return design, self.evaluate(design)
