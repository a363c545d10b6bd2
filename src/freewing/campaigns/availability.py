r"""Availability over the turbulence climatology: the fraction of the flights scheduled at
altitude h that deliver (at least ``threshold_s`` s of payload n_z within +-``tolerance`` g of
the target, :func:`freewing.campaigns.weather.delivered`),

    A(h) = (1 - P0(h)) S(0) + int_{sigma > 0} S(sigma) dF(sigma | h),

with S(sigma) = P(deliver | sigma, h) and F the distribution of the vertical intensity
sigma_w at h of MIL-F-8785C (:mod:`freewing.environment.turbulence_climate`; P0(h) = P(any
turbulence), the rest calm air). The missions fly the standard's field of their altitude
(``MissionSpec(climate=True)``: a flight meets one turbulence level, its sigma and L follow
the altitude).

Estimator: stratified over sigma, on the resumable weather campaign
(:func:`freewing.campaigns.weather.run_weather`). The strata are the intervals between the
nodes 0 = s_0 < s_1 < ... < s_J of a sigma grid, of probability w_j = G(s_{j-1}) - G(s_j),
G(s) = P(sigma_w > s | h) (G(0) = P0), and the tail beyond s_J of probability G(s_J). The
campaign flies every run i (one turbulence realisation: :class:`WeatherSpec`'s common random
numbers, sigma times one unit field) at every node; calm air (s_0) is one deterministic
mission. A run that delivers at s_j delivers on the whole stratum below it if delivering is
monotone in sigma for one realisation (the reading "monotone", checked against direct Monte
Carlo in the tests), so per run

    A_i^- = (1 - P0) d_0 + sum_j w_j d_i(s_j)                    (lower bound)
    A_i^+ = (1 - P0) d_0 + sum_j w_j d_i(s_{j-1}) + G(s_J) d_i(s_J)   (upper bound)

with d the 0/1 delivered. The estimate is the mean over runs of (A_i^- + A_i^+)/2; its
interval is [lower end of the t-interval of A^-, upper end of that of A^+]
(:func:`freewing.campaigns.stats.mean_interval`, with :data:`PSEUDO_RUNS` pseudo-runs at the
least and largest possible value): the sampling error of the runs and the grid's resolution
together. The expected reduced-g time per flight (s within the band) is
bracketed the same way from the per-run times.

:func:`direct_availability` is the reference it is tested against: flights at levels drawn
from the climatology, each with its own realisation, the fraction delivering with its
Clopper-Pearson interval.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..scenarios.mission import CONTROLS, MissionSpec
from .stats import mean_interval, proportion_interval
from .weather import BANDS, WeatherSpec, campaign_mission, delivered, run_weather

#: Largest probability of one stratum of :func:`balanced_nodes` (the grid's part of the
#: interval is at most about this).
STRATUM_WEIGHT = 0.02
#: Largest sigma node of :func:`balanced_nodes`, m/s (no design delivers beyond).
SIGMA_MAX = 3.0


def balanced_nodes(altitude: float, weight: float = STRATUM_WEIGHT,
                   sigma_max: float = SIGMA_MAX) -> tuple[float, ...]:
    """Sigma nodes (m/s) at ``altitude`` (m) whose strata have probability ``weight`` each:
    sigma_w of the levels P0 - weight, P0 - 2 weight, ... (P0 = P(any turbulence)), up to
    ``sigma_max`` (the last node; the tail beyond is bounded by it)."""
    from ..environment.turbulence_climate import (
        exceedance_probability,
        sigma_w,
        turbulence_probability,
    )

    if not 0.0 < weight < 1.0:
        raise ConfigError(f"weight = {weight!r} must be a probability within (0, 1)")
    p0 = turbulence_probability(altitude)
    p_end = exceedance_probability(sigma_max, altitude)
    nodes = [sigma_w(altitude, p) for p in np.arange(p0 - weight, p_end, -weight)]
    return tuple(sorted({round(s, 6) for s in nodes if 0.0 < s < sigma_max} | {sigma_max}))


def check_altitude(altitude) -> float:
    """``altitude`` (m) as float; ConfigError unless within the turbulence model and the
    compiled atmosphere (10 ft .. 20000 m)."""
    from ..environment.turbulence_climate import MAX_ALTITUDE, MIN_ALTITUDE

    h = float(altitude)
    if not (MIN_ALTITUDE <= h <= min(MAX_ALTITUDE, 20000.0)):
        raise ConfigError(f"altitude = {altitude!r} m is outside the range of the turbulence "
                          f"and atmosphere models {MIN_ALTITUDE:.4g}..20000 m")  # fmt: skip
    return h


def availability_mission(**changes) -> MissionSpec:
    """The mission of an availability campaign: the weather campaign's
    (:func:`~freewing.campaigns.weather.campaign_mission`) in the standard's field of its
    altitude (climate=True), with ``changes``."""
    return campaign_mission(**{"climate": True, **changes})


@dataclass(frozen=True, eq=False)
class AvailabilitySpec:
    """An availability estimate at ``mission.altitude``: ``runs`` turbulence realisations per
    sigma node (m/s, ``nodes``; None: :func:`balanced_nodes` of the altitude) and case
    (control designs of :data:`CONTROLS`), root ``seed``;
    a flight delivers ``threshold_s`` s within +-``tolerance`` g (0.01 or 0.05, the bands the
    mission measures); ``level``: confidence of the interval; ``controller``: a designed
    controller flown instead of the paper's loops (passed to the weather campaign)."""

    mission: MissionSpec = field(default_factory=availability_mission)
    runs: int = 40
    seed: int = 0
    cases: tuple[str, ...] = ("alpha+nz",)
    threshold_s: float = 10.0
    tolerance: float = 0.01
    nodes: tuple[float, ...] | None = None
    level: float = 0.95
    controller: object = None

    def __post_init__(self):
        put = object.__setattr__
        if not isinstance(self.mission, MissionSpec):
            raise ConfigError(f"mission must be a MissionSpec, got {type(self.mission)}")
        if not self.mission.climate:
            put(self, "mission", self.mission.replace(climate=True))
        h = check_altitude(self.mission.altitude)
        tol = float(self.tolerance)
        if not tol > 0.0:
            raise ConfigError(f"tolerance = {self.tolerance!r} g: the quality band must be > 0")
        if tol not in BANDS:
            raise ConfigError(f"tolerance = {tol!r} g must be one of the bands the mission "
                              f"measures: {', '.join(f'{b:g}' for b in BANDS)} g")  # fmt: skip
        put(self, "tolerance", tol)
        if not float(self.threshold_s) > 0.0:
            raise ConfigError(f"threshold_s = {self.threshold_s!r} s must be > 0")
        if not 0.0 < float(self.level) < 1.0:
            raise ConfigError(f"level = {self.level!r} must be a probability within (0, 1)")
        if self.nodes is None:
            put(self, "nodes", balanced_nodes(h))
        nodes = tuple(sorted({float(s) for s in self.nodes}))
        if not nodes or not all(math.isfinite(s) and s > 0.0 for s in nodes):
            raise ConfigError(f"nodes = {self.nodes!r} must be finite sigmas > 0 m/s")
        put(self, "nodes", nodes)
        cases = (self.cases,) if isinstance(self.cases, str) else tuple(self.cases)
        bad = [c for c in cases if c not in CONTROLS]
        if bad or not cases:
            raise ConfigError(f"case(s) {bad or cases} unknown: expected some of "
                              f"{', '.join(CONTROLS)}")  # fmt: skip
        put(self, "cases", cases)
        self.weather()  # runs, seed: checked by the weather campaign

    @property
    def altitude(self) -> float:
        return float(self.mission.altitude)

    def _weather(self, sigmas, runs) -> WeatherSpec:
        extra = {} if self.controller is None else {"controller": self.controller}
        if extra and "controller" not in {f.name for f in fields(WeatherSpec)}:
            raise ConfigError("controller: this weather campaign flies only the paper's loops "
                              "(designed controllers arrive with the controller block, "
                              "issue 27)")  # fmt: skip
        # the rows do not depend on the quality target: one campaign serves every target
        return WeatherSpec(mission=self.mission, sigmas=sigmas, runs=runs, seed=self.seed,
                           cases=self.cases, **extra)

    def weather(self) -> WeatherSpec:
        """The weather campaign of the sigma nodes."""
        return self._weather(self.nodes, self.runs)

    def calm(self) -> WeatherSpec:
        """The calm-air flight (one deterministic mission per case)."""
        return self._weather((0.0,), 1)

    def weights(self) -> dict:
        """{"calm": 1 - P0, "strata": w_j per node, "tail": G(s_J)} (module docstring)."""
        from ..environment.turbulence_climate import exceedance_probability

        G = [exceedance_probability(s, self.altitude) for s in (0.0, *self.nodes)]
        return {"calm": 1.0 - G[0], "strata": [a - b for a, b in zip(G, G[1:], strict=False)],
                "tail": G[-1], "turbulence_probability": G[0]}  # fmt: skip

    def as_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in fields(self)
             if f.name not in ("mission", "controller")}  # fmt: skip
        d["mission"] = self.mission.as_dict()
        d["controller"] = None if self.controller is None else getattr(self.controller, "name",
                                                                       "controller")
        return d


@dataclass
class AvailabilityResult:
    """folder, spec, summary (None until complete), complete, computed missions, timing."""

    folder: Path
    spec: AvailabilitySpec
    summary: dict | None
    complete: bool
    computed: int
    timing: dict


def run_availability(spec: AvailabilitySpec, out, engine="auto", workers=None, scheduler=None,
                     batch: int = 8, progress: bool = False, stop=None) -> AvailabilityResult:
    """Run (or continue) ``spec`` in folder ``out``: the calm flight in ``out/calm`` and the
    sigma nodes in ``out/weather`` (two resumable weather campaigns); writes
    ``out/availability.json`` when both are complete."""
    import time

    from ..io import atomic_write_text, json_safe

    out = Path(out)
    t0 = time.perf_counter()
    kw = {"engine": engine, "workers": workers, "scheduler": scheduler, "batch": batch,
          "stop": stop, "figures": False}  # fmt: skip
    calm = run_weather(spec.calm(), out / "calm", progress=False, **kw)
    grid = run_weather(spec.weather(), out / "weather", progress=progress, **kw)
    complete = calm.complete and grid.complete
    summary = None
    if complete:
        summary = summarize(spec, calm.rows, grid.rows)
        atomic_write_text(out / "availability.json",
                          json.dumps(json_safe(summary), indent=2) + "\n")
    return AvailabilityResult(out, spec, summary, complete, calm.computed + grid.computed,
                              {"wall_s": time.perf_counter() - t0, "engine": grid.timing.get(
                                  "engine"), "workers": grid.timing.get("workers")})


def _per_run(spec, case, calm, rows, tolerance, threshold_s):
    """(A^-, A^+, E^-, E^+) per run: the bounds of availability and of the expected time in
    the band (s) of each realisation (module docstring)."""
    w = spec.weights()
    col = BANDS[tolerance]
    c = calm[calm["case"] == case]
    d0 = float(delivered(c, threshold_s, tolerance).iloc[0])
    t0 = float(c[col].iloc[0]) if c["error"].isna().all() else 0.0
    r = rows[rows["case"] == case]
    J = len(spec.nodes)
    ok = delivered(r, threshold_s, tolerance).to_numpy(float).reshape(J, spec.runs)
    good = r["error"].isna().to_numpy().reshape(J, spec.runs)
    time_in = np.where(good, r[col].fillna(0.0).to_numpy(float).reshape(J, spec.runs), 0.0)
    s = np.asarray(w["strata"])[:, None]
    lower = w["calm"] * d0 + (s * ok).sum(axis=0)
    upper = (w["calm"] * d0 + s[0] * d0 + (s[1:] * ok[:-1]).sum(axis=0)
             + w["tail"] * ok[-1])
    e_lo = w["calm"] * t0 + (s * time_in).sum(axis=0)
    e_hi = (w["calm"] * t0 + s[0] * t0 + (s[1:] * time_in[:-1]).sum(axis=0)
            + w["tail"] * time_in[-1])
    return lower, upper, e_lo, e_hi, d0, t0


#: Pseudo-runs added at each end of the possible range for the interval (not the estimate):
#: about z^2/2 at 95 %, Agresti & Coull's "add two successes and two failures" (The American
#: Statistician 52(2), 1998) for a weighted sum of Bernoulli trials, so that runs that all
#: agree still give an interval of the width their number allows.
PSEUDO_RUNS = 2


def bracket(lower, upper, level: float, extremes: tuple[float, float] | None = None) -> dict:
    """{"estimate", "ci", "lower_bound_mean", "upper_bound_mean", "grid_gap"} from per-run lower
    and upper bounds (module docstring); ``extremes``: the least and largest value a run can
    have, :data:`PSEUDO_RUNS` pseudo-runs at each widen the interval."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    m_lo, m_hi = float(lower.mean()), float(upper.mean())
    if extremes is not None:
        pad = np.repeat(np.asarray(extremes, float), PSEUDO_RUNS)
        lower, upper = np.r_[lower, pad], np.r_[upper, pad]
    lo, hi = mean_interval(lower, level), mean_interval(upper, level)
    a = lo["ci"][0] if len(lower) > 1 else m_lo
    b = hi["ci"][1] if len(upper) > 1 else m_hi
    a, b = min(a, m_lo), max(b, m_hi)
    if extremes is not None:  # a probability: within the possible range
        a, b = max(a, extremes[0]), min(b, extremes[1])
    return {"estimate": 0.5 * (m_lo + m_hi), "ci": [a, b],
            "lower_bound_mean": m_lo, "upper_bound_mean": m_hi, "grid_gap": m_hi - m_lo}


def summarize(spec: AvailabilitySpec, calm, rows, tolerance: float | None = None,
              threshold_s: float | None = None) -> dict:
    """Per case: the availability and the expected reduced-g time per flight (s within the
    band) with their intervals (:func:`bracket`), the calm flight's; for the spec's band and
    threshold unless ``tolerance`` (g) / ``threshold_s`` (s) are given (the same flights,
    another quality target)."""
    tol = spec.tolerance if tolerance is None else float(tolerance)
    if not tol > 0.0:
        raise ConfigError(f"tolerance = {tolerance!r} g: the quality band must be > 0")
    if tol not in BANDS:
        raise ConfigError(f"tolerance = {tol!r} g must be one of {', '.join(map(str, BANDS))}")
    T = spec.threshold_s if threshold_s is None else float(threshold_s)
    if not T > 0.0:
        raise ConfigError(f"threshold_s = {threshold_s!r} s must be > 0")
    w = spec.weights()
    errors = int(rows["error"].notna().sum() + calm["error"].notna().sum())
    out = {"altitude_m": spec.altitude, "tolerance_g": tol, "threshold_s": T,
           "level": spec.level, "runs": spec.runs, "nodes": list(spec.nodes),
           "turbulence_probability": w["turbulence_probability"], "tail_probability": w["tail"],
           "errors": errors, "aero_model": "quasi-steady (the paper's)",
           "actuators": "elevator servo of the mission; thrust cancels drag in the arc",
           "field": "MIL-F-8785C at altitude, level held along the calm flight's altitudes",
           "cases": {}}  # fmt: skip
    for case in spec.cases:
        lo, hi, e_lo, e_hi, d0, t0 = _per_run(spec, case, calm, rows, tol, T)
        least = w["calm"] * d0
        out["cases"][case] = {"availability": bracket(lo, hi, spec.level,
                                                      (least, least + w["turbulence_probability"])),
                              "expected_time_s": bracket(e_lo, e_hi, spec.level),
                              "calm_delivers": bool(d0), "calm_time_s": t0}  # fmt: skip
    return out


def direct_availability(spec: AvailabilitySpec, flights: int, seed: int = 1,
                        case: str | None = None) -> dict:
    """Direct Monte Carlo: ``flights`` flights at levels p ~ U(0, 1) (calm if p is above
    P(any turbulence)), sigma_w = the level's at the altitude, each with its own turbulence
    realisation; {"fraction", "ci", "k", "n"} (Clopper-Pearson, ``spec.level``)."""
    from ..environment.turbulence_climate import sigma_w, turbulence_probability
    from .weather import WeatherItem, fly_items

    case = case or spec.cases[0]
    rng = np.random.default_rng(seed)
    p0 = turbulence_probability(spec.altitude)
    levels = rng.uniform(0.0, 1.0, flights)
    sig = [0.0 if p >= p0 else sigma_w(spec.altitude, p) for p in levels]
    uniq = sorted(set(sig))
    wspec = spec._weather(tuple(uniq), 1)
    seeds = np.random.SeedSequence(seed).spawn(flights)
    items = [WeatherItem(uniq.index(s), i, int(q.generate_state(1, np.uint64)[0]), case)
             for i, (s, q) in enumerate(zip(sig, seeds, strict=True))]  # fmt: skip
    import pandas as pd

    rows = pd.DataFrame(fly_items(wspec, [tuple(it) for it in items]))
    k = int(delivered(rows, spec.threshold_s, spec.tolerance).sum())
    return proportion_interval(k, flights, spec.level)
