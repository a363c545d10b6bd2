"""What a Monte Carlo campaign is: its arguments, its runs and their seeds, and the hashes that
keep runs of different arguments or code apart.

A campaign flies ``runs`` turbulence realisations; run i has its own integer seed
``seed_i = SeedSequence(seed).spawn(runs)[i].generate_state(1, uint64)[0]`` and every variant
of run i (control case x free / fixed wing) flies the same turbulence, which pairs the
comparisons. Run i's seed does not depend on ``runs`` (spawn keys are (0,), (1,), ...), so a
campaign can be extended by asking for more runs. ``simulate(..., gust=Dryden(...),
seed=seed_i)`` re-flies any run by itself.

Dispersions (``dispersions``: (state name, standard deviation in SI units / rad) pairs) add
Gaussian offsets to the initial state of every variant of a run, drawn from
``default_rng(SeedSequence(seed_i, spawn_key=(0,)))``: a stream independent of the
turbulence, which is ``default_rng(seed_i)`` exactly as in :func:`freewing.simulation.simulate`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field, fields
from functools import cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .. import validation
from ..control.block import CONTROLLER_CASE
from ..control.statespace import load_controller
from ..errors import ConfigError
from ..model import STATE_NAMES
from ..quantities import check
from ..scenarios.reduced_g import CASES, scenario_g
from ..simulation import DEFAULT_DT

SCENARIOS: tuple[str, ...] = ("zero-g", "partial-g", "level")
#: Default simulated time per run, s: one parabola (back at the entry altitude after ~27 s), or
#: a level-flight record long enough for variance estimates.
DEFAULT_T_FINAL = {"zero-g": 30.0, "partial-g": 30.0, "level": 60.0}
#: The loops a locked wing can fly for each free-wing case (no hinge, no n_z loop).
FIXED_COUNTERPART = {"none": "none", "alpha": "alpha", "alpha+nz": "alpha",
                     CONTROLLER_CASE: "alpha"}
#: Packages whose code does not change a run's numbers (left out of the code version).
_NOT_IN_RESULTS = ("cli", "report", "design")
_CAMPAIGN_RESULT_MODULES = ("spec.py", "flights.py")


class Item(NamedTuple):
    """One simulation of a campaign: run index, its seed, control case, "free" or "fixed"."""

    run: int
    seed: int
    case: str
    wing: str

    @property
    def key(self) -> tuple[int, str, str]:
        return self.run, self.case, self.wing


#: Default RK4 step of a campaign (s). Measured (docs/performance.md, "Campaigns"): against
#: 1/800 s on the same 20 turbulence records, the mean n_z variance of level flight moves by
#: 0.26 % (uncontrolled) and 1.0 % (alpha + n_z loops), the zero-g RMS deviation by 0.05 %;
#: peaks are not resolved (-5.7 %): fly 1/800 s for peak statistics.
CAMPAIGN_DT = 1.0 / 50.0

@dataclass(frozen=True, eq=False)
class CampaignSpec:
    """Arguments of a campaign (SI units, rad).

    scenario: "zero-g", "partial-g" (g-level ``g``, default 0.38) or "level" (trimmed level
    flight, thrust held at trim, x ``damping_factor`` hinge damping: the configuration of
    :mod:`freewing.analysis.spectra`). cases: control cases of
    :data:`freewing.scenarios.CASES`; compare_fixed: also fly the locked wing
    (:data:`FIXED_COUNTERPART` of each case). Turbulence: Dryden, ``sigma`` (m/s) and
    ``length_scale`` (m) for u and w, v too if ``lateral`` (paper sec. IV.C: u and w only).
    t_final: s per run (None = :data:`DEFAULT_T_FINAL`); dt: RK4 step (s, default
    :data:`CAMPAIGN_DT`; the elevator servo integrated exactly, so that the step is not bound
    by its 5 ms lag); gust_dt: spacing of the Dryden record (s), independent of dt so that a
    run flies the same turbulence at any step (a run is exactly ``simulate(model, x0, t_final,
    dt=dt, gust=Dryden(...), seed=seed_i, gust_dt=gust_dt, method="rk4",
    exact_servo=True)``); transient: level
    flight's discarded start (s); tolerance: settling band (g); airspeed (m/s) and altitude (m)
    of the trim; series_dt: spacing (s) of the decimated time series kept per run (None =
    none); aircraft: a :class:`freewing.config.Aircraft` (None = the reference);
    controller: a :class:`freewing.control.StateSpaceController` (or its file) for that
    aircraft, flown as the extra case :data:`~freewing.control.block.CONTROLLER_CASE` on the
    same seeds (its content hash enters the campaign's key).
    """

    scenario: str = "zero-g"
    runs: int = 100
    seed: int = 0
    g: float | None = None
    cases: tuple[str, ...] = CASES
    compare_fixed: bool = False
    sigma: float = 1.0
    length_scale: float = 300.0
    lateral: bool = False
    t_final: float | None = None
    dt: float = CAMPAIGN_DT
    gust_dt: float = DEFAULT_DT
    transient: float = 10.0
    tolerance: float = 0.01
    damping_factor: float = 20.0
    airspeed: float = 150.0
    altitude: float = 0.0
    dispersions: tuple[tuple[str, float], ...] = ()
    series_dt: float | None = None
    aircraft: object = field(default=None, repr=False)
    controller: object = field(default=None, repr=False)

    def __post_init__(self):
        from ..config import Aircraft

        put = object.__setattr__  # normalise the frozen fields once
        if self.scenario not in SCENARIOS:
            raise ConfigError(f"scenario {self.scenario!r} is unknown: expected one of "
                              f"{', '.join(SCENARIOS)}")  # fmt: skip
        if self.scenario == "level":
            if self.g not in (None, 1.0):
                raise ConfigError(f"level: g must be 1 (got {self.g})")
            put(self, "g", 1.0)
        else:
            put(self, "g", scenario_g(self.scenario, self.g))
        put(self, "runs", validation.integer("runs", self.runs, 1))
        put(self, "seed", validation.seed(self.seed))
        cases = (self.cases,) if isinstance(self.cases, str) else tuple(self.cases)
        known = CASES + ((CONTROLLER_CASE,) if self.controller is not None else ())
        unknown = [c for c in cases if c not in known]
        if unknown or not cases:
            raise ConfigError(f"control case(s) {unknown or cases} unknown: expected some of "
                              f"{', '.join(known)}")  # fmt: skip
        if self.controller is not None:
            cases = (*cases, CONTROLLER_CASE)
        put(self, "cases", tuple(c for c in known if c in cases))
        put(self, "t_final", check("t_final", DEFAULT_T_FINAL[self.scenario]
                                   if self.t_final is None else self.t_final))  # fmt: skip
        for name in ("sigma", "length_scale", "dt", "gust_dt", "transient", "tolerance",
                     "damping_factor", "airspeed", "altitude"):  # the one table's ranges
            put(self, name, check(name, getattr(self, name)))
        validation.check_envelope(self.airspeed, self.altitude, what="campaign trim")
        if self.scenario == "level" and self.transient >= self.t_final:
            raise ConfigError(f"transient = {self.transient} s must be shorter than t_final "
                              f"= {self.t_final} s")  # fmt: skip
        for name in ("dt", "gust_dt"):  # the step budget of one run, and its gust record
            steps = self.t_final / getattr(self, name)
            if steps > validation.MAX_STEPS:
                raise ConfigError(f"t_final / {name} = {steps:.3g} steps, more than the budget "
                                  f"of {validation.MAX_STEPS} per run; shorten t_final or raise "
                                  f"{name}")  # fmt: skip
        if self.series_dt is not None:
            put(self, "series_dt", check("series_dt", self.series_dt))
        disp = []
        for name, sd in dict(self.dispersions).items():
            if name not in STATE_NAMES:
                raise ConfigError(f"dispersion of {name!r}: not a state ({', '.join(STATE_NAMES)})")
            disp.append((name, check("dispersion", sd, f"dispersion of {name}")))
        put(self, "dispersions", tuple(sorted(disp)))
        put(self, "compare_fixed", bool(self.compare_fixed))
        put(self, "lateral", bool(self.lateral))
        if self.aircraft is None:
            put(self, "aircraft", Aircraft.reference())
        elif not isinstance(self.aircraft, Aircraft):
            raise ConfigError(f"aircraft must be a freewing Aircraft, got {type(self.aircraft)}")
        put(self, "controller", load_controller(self.controller, self.aircraft))

    # ------------------------------------------------------------------------ the runs
    @property
    def variants(self) -> tuple[tuple[str, str], ...]:
        """The pairs (case, wing) flown for every run; the cases on the free wing, then the
        locked wing's counterparts (deduplicated) if ``compare_fixed``."""
        free = tuple((c, "free") for c in self.cases)
        if not self.compare_fixed:
            return free
        fixed = {FIXED_COUNTERPART[c]: None for c in self.cases}
        return free + tuple((c, "fixed") for c in fixed)

    def seeds(self, start: int = 0) -> list[int]:
        """Integer seeds of runs start..runs-1 (module docstring)."""
        children = np.random.SeedSequence(self.seed).spawn(self.runs)[start:]
        return [int(c.generate_state(1, np.uint64)[0]) for c in children]

    def items(self) -> list[Item]:
        """Every simulation, run-major (all variants of run 0, then run 1, ...)."""
        return [Item(i, s, c, w) for i, s in enumerate(self.seeds())
                for c, w in self.variants]  # fmt: skip

    @property
    def total(self) -> int:
        return self.runs * len(self.variants)

    # ------------------------------------------------------------------------ identity
    def arguments(self) -> dict:
        """Everything that determines a run's result (not ``runs``), JSON-ready; the aircraft
        as its content hash."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("runs", "aircraft", "controller")}  # fmt: skip
        d["cases"] = list(self.cases)
        d["dispersions"] = [list(p) for p in self.dispersions]
        d["aircraft"] = self.aircraft.content_hash()
        if self.controller is not None:  # only then: the keys of campaigns without stay put
            d["controller"] = {"name": self.controller.name,
                               "hash": self.controller.content_hash()}
        return d

    def key(self) -> str:
        """sha256 of the arguments and the code version: equal keys give equal runs."""
        text = json.dumps({"arguments": self.arguments(), "code": code_version()},
                          sort_keys=True, separators=(",", ":"))  # fmt: skip
        return hashlib.sha256(text.encode()).hexdigest()

    def replace(self, **changes) -> CampaignSpec:
        kw = {f.name: getattr(self, f.name) for f in fields(self)}
        kw.update(changes)
        return CampaignSpec(**kw)

    def as_dict(self) -> dict:
        """The arguments plus ``runs`` (JSON-ready)."""
        return {"runs": self.runs, **self.arguments()}


@cache
def code_version() -> dict:
    """freewing's version, a hash of the source that determines a run's numbers (all modules
    but :data:`_NOT_IN_RESULTS` and the campaign machinery outside spec.py / flights.py), and
    the versions of the numerical libraries."""
    import numba
    import scipy

    import freewing

    root = Path(freewing.__file__).parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        if rel.parts[0] in _NOT_IN_RESULTS or (rel.parts[0] == "campaigns"
                                               and rel.name not in _CAMPAIGN_RESULT_MODULES):
            continue
        h.update(rel.as_posix().encode() + b"\0" + path.read_bytes())
    return {"freewing": freewing.__version__, "source": h.hexdigest()[:16],
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__}


