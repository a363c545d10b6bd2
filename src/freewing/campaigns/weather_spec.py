"""Arguments of a weather-availability campaign (:mod:`.weather`): :class:`WeatherSpec`, its
items (one mission each), the row key :data:`KEY` and the metrics :data:`METRICS` kept per run.
Below both :mod:`.weather` (which flies and summarises) and :mod:`.weather_store` (which
stores the rows), as :mod:`.spec` is for Monte Carlo campaigns.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..control.block import CONTROLLER_CASE
from ..control.statespace import load_controller
from ..errors import ConfigError
from ..quantities import check, number
from ..scenarios.mission import CONTROLS, MissionSpec

DEFAULT_SIGMAS = (0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 3.0)
#: Metrics kept per run (:func:`freewing.scenarios.mission_metrics.mission_metrics`).
METRICS: tuple[str, ...] = (
    "duration_nz_10mg_s", "duration_nz_50mg_s", "duration_vec_10mg_s", "duration_vec_50mg_s",
    "arc_rms_nz_g", "arc_peak_nz_g", "arc_duration_s", "peak_load_g", "pull_excess_g",
    "altitude_lost_m", "peak_airspeed", "peak_dynamic_pressure", "mission_time_s",
)  # fmt: skip
KEY = ("sigma_index", "run", "case")
#: RK4 step of the campaign's missions (s; the elevator servo integrated exactly): the
#: accuracy against DOPRI5 at rtol 1e-8 is in docs/mission.md.
WEATHER_DT = 1.0 / 50.0
#: Longest mission of a campaign (s): the missions of the reference aircraft last 50-60 s; the
#: turbulence record is drawn for this long, so a shorter cap makes each run cheaper (a
#: mission still flying then ends with "duration limit", and does not deliver).
WEATHER_MAX_TIME = 120.0
#: Estimated CPU time of one campaign mission (s; ~14 ms measured, docs/performance.md), for
#: the engine's choice (:func:`freewing.campaigns.make_engine`).
MISSION_WORK_S = 0.015


class WeatherItem(NamedTuple):
    """One mission of the campaign: sigma index, run, its seed, control case."""

    sigma_index: int
    run: int
    seed: int
    case: str

    @property
    def key(self) -> tuple[int, int, str]:
        return self.sigma_index, self.run, self.case


def campaign_mission(**fields) -> MissionSpec:
    """The mission a weather campaign flies by default, with ``fields`` of
    :class:`~freewing.scenarios.mission.MissionSpec` changed: RK4 at :data:`WEATHER_DT` (servo
    exact), capped at :data:`WEATHER_MAX_TIME`, 0.5 s of level flight before the pull-up and
    1 s of recovery after the pull-out (the arc, not the cruise, is what a campaign measures).
    The one definition of these defaults, for the API and ``freewing mission weather``."""
    return MissionSpec(**{"method": "rk4", "dt": WEATHER_DT, "level_time": 0.5,
                          "recovery_time": 1.0, "max_time": WEATHER_MAX_TIME, **fields})


@dataclass(frozen=True, eq=False)
class WeatherSpec:
    """Arguments of a weather-availability campaign.

    mission: the :class:`~freewing.scenarios.mission.MissionSpec` flown (its sigma and seed
    are set per run; its control is replaced by each of ``cases``); sigmas: m/s; runs: per
    sigma and case; seed: root seed; threshold_s: the time within +-tolerance (g) a run must
    give to deliver; level: the probability the facility must reach (0.95); controller: a
    :class:`freewing.control.StateSpaceController` (or its file) for the mission's aircraft,
    flown as the extra case "controller" on the same seeds (its content hash enters the key).
    """

    mission: MissionSpec = field(default_factory=lambda: campaign_mission())
    sigmas: tuple[float, ...] = DEFAULT_SIGMAS
    runs: int = 50
    seed: int = 0
    cases: tuple[str, ...] = CONTROLS
    threshold_s: float = 10.0
    tolerance: float = 0.01
    level: float = 0.95
    controller: object = field(default=None, repr=False)

    def __post_init__(self):
        put = object.__setattr__
        if not isinstance(self.mission, MissionSpec):
            raise ConfigError(f"mission must be a MissionSpec, got {type(self.mission)}")
        put(self, "controller", load_controller(self.controller, self.mission.aircraft))
        given = (self.sigmas,) if isinstance(self.sigmas, str) else self.sigmas
        try:
            given = list(given)
        except TypeError:
            given = [given]
        if not given:
            raise ConfigError("sigmas = (): give at least one intensity (m/s)")
        sig = tuple(check("sigma", s, "sigmas") for s in given)
        put(self, "sigmas", tuple(sorted(set(sig))))
        put(self, "runs", check("runs", self.runs))
        put(self, "seed", check("seed", self.seed))
        cases = (self.cases,) if isinstance(self.cases, str) else tuple(self.cases)
        known = CONTROLS + ((CONTROLLER_CASE,) if self.controller is not None else ())
        bad = [c for c in cases if c not in known]
        if bad or not cases:
            raise ConfigError(f"case(s) {bad or cases} unknown: expected some of "
                              f"{', '.join(known)}")  # fmt: skip
        if self.controller is not None:
            cases = (*cases, CONTROLLER_CASE)
        put(self, "cases", tuple(c for c in known if c in cases))
        if self.tolerance not in (0.01, 0.05):
            raise ConfigError(f"tolerance = {self.tolerance!r} g must be 0.01 or 0.05 (the bands "
                              "the mission metrics measure)")  # fmt: skip
        put(self, "threshold_s", check("threshold_s", self.threshold_s))
        put(self, "level", number("level", self.level, 0.0, 1.0, low_open=True, high_open=True))

    def check(self) -> None:
        """Check every case's mission before anything flies (ConfigError)."""
        for case in self.cases:
            self.mission_of(case, 0.0, 0).check()
        if self.controller is not None:  # refused before anything flies or is written
            from ..scenarios.mission_flight import MissionSetup

            MissionSetup.build(self.mission_of(CONTROLLER_CASE, 0.0, 0)).preflight()

    def mission_of(self, case: str, sigma: float, seed: int) -> MissionSpec:
        """The mission of ``case`` (the controller's case: alpha + n_z loops on the channels
        the state-space controller leaves, the controller on the rest)."""
        if case == CONTROLLER_CASE and self.controller is not None:
            return self.mission.replace(control="alpha+nz", controller=self.controller,
                                        sigma=float(sigma), seed=int(seed))  # fmt: skip
        return self.mission.replace(control=case, sigma=float(sigma), seed=int(seed))

    def seeds(self) -> list[int]:
        children = np.random.SeedSequence(self.seed).spawn(self.runs)
        return [int(c.generate_state(1, np.uint64)[0]) for c in children]

    def items(self) -> list[WeatherItem]:
        """Every mission, sigma-major then run then case."""
        seeds = self.seeds()
        return [WeatherItem(j, i, seeds[i], c) for j in range(len(self.sigmas))
                for i in range(self.runs) for c in self.cases]  # fmt: skip

    @property
    def total(self) -> int:
        return len(self.sigmas) * self.runs * len(self.cases)

    def arguments(self) -> dict:
        """What determines the rows (not ``runs``: more runs extend a campaign)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("runs", "mission", "controller")}  # fmt: skip
        d["mission"] = self.mission.as_dict()
        if self.controller is not None:  # only then: the keys of campaigns without stay put
            d["controller"] = {"name": self.controller.name,
                               "hash": self.controller.content_hash()}
        d["sigmas"], d["cases"] = list(self.sigmas), list(self.cases)
        return d

    def key(self) -> str:
        """sha256 of the arguments, the code version of the numerical modules
        (:func:`freewing.campaigns.code_version`) and the sources of the weather modules."""
        from .spec import code_version

        text = json.dumps({"arguments": self.arguments(), "code": code_version(),
                           "weather": _source_hash()}, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


@functools.cache
def _source_hash() -> str:
    """sha256 (16 hex digits) of this module and of :mod:`.weather`: they compute the rows."""
    here = Path(__file__)
    h = hashlib.sha256(here.read_bytes())
    h.update(here.with_name("weather.py").read_bytes())
    return h.hexdigest()[:16]
