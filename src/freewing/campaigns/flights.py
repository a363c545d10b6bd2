"""Flying a campaign's runs: the set-up of each variant, one :func:`freewing.simulation.simulate`
call per run, its reduction to one row of metrics. This is what a worker executes.

A worker flies the runs of its task in one compiled call per variant
(:func:`freewing.simulation.loop.rk4_batch`: the fixed-step RK4 loop of ``simulate(...,
method="rk4")`` over the runs, no Python per step or per run inside it), after setting each run
up exactly as :func:`freewing.simulation.simulate` with ``gust=Dryden(...)``, the run's seed
and ``gust_dt`` does (:func:`freewing.simulation.simulate.prepare`; the Dryden filter's
discretisation is computed once per task instead of once per run). So a campaign row is bit
for bit what that ``simulate`` call made by hand gives (tests/test_campaigns.py); the time
series of a task live only while its rows are computed, and a row keeps the metrics and,
with ``series_dt``, a few decimated signals (:data:`SERIES`).

Variants (free wing):

- "zero-g", "partial-g": :func:`freewing.scenarios.setup` (the paper's entry, thrust
  cancelling drag, x ``damping_factor`` hinge damping) with the case's controllers; metrics
  :func:`freewing.scenarios.reduced_g_metrics`, exactly as :func:`freewing.scenarios.
  run_scenario` computes them.
- "level": trimmed level flight at ``airspeed`` with the thrust held at trim and x
  ``damping_factor`` hinge damping, the configuration of :mod:`freewing.analysis.spectra`
  (:func:`freewing.analysis.study.free_and_fixed`, :func:`freewing.control.with_wing_damping`);
  the n_z loop holds 1 g, the alpha loop the trim alpha. Metrics :data:`LEVEL_METRICS`.

Fixed wing (``compare_fixed``): ``FreeWing(aircraft).fixed_wing(trim.wing_deflection)``, the
wing locked at the free wing's trim deflection, flying the case's loops a locked wing can have
(:data:`freewing.campaigns.spec.FIXED_COUNTERPART`). Level: its own level trim
(:func:`~freewing.analysis.study.free_and_fixed`). Reduced g: a locked wing has no hinge moment
to set the g-level, so it enters trimmed for it (:func:`_fixed_entry`: n_z = g_level at the
entry flight-path angle theta0) and then holds that elevator, or with the alpha loop that
alpha; thrust cancels drag as for the free wing.
"""

from __future__ import annotations

import math
import os
import socket
import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import root

from ..analysis.study import free_and_fixed
from ..analysis.trim import TrimError, trim_state
from ..control import with_wing_damping
from ..control.block import CONTROLLER_CASE
from ..core.rhs import OUTPUTS
from ..environment.turbulence import Dryden, dryden_ned_core
from ..errors import FreewingError
from ..model import STATE_NAMES, FreeWing, Inputs
from ..scenarios.metrics import reduced_g_metrics
from ..scenarios.reduced_g import ReducedG, setup
from ..simulation import loop, simulate
from ..simulation.simulate import make_result, prepare, rk4_reason
from .spec import CampaignSpec, Item, code_version

#: Reduced-g metrics kept per run (:func:`freewing.scenarios.reduced_g_metrics`; s, g, m, m/s).
REDUCED_G_METRICS: tuple[str, ...] = (
    "settling_time_s", "rms_deviation_g", "peak_deviation_g", "usable_duration_s",
    "quasi_steady_time_s", "rms_deviation_late_g", "peak_deviation_late_g", "window_end_s",
    "min_airspeed", "altitude_gained_m", "altitude_lost_m", "wing_interaction_peak_g",
    "wing_interaction_rms_late_g",
)  # fmt: skip
#: Level-flight metrics, over t >= transient, deviations from the trim values: mean squares of
#: n_z and n_x (g^2: the per-run estimate of the stationary variance, the linear theory's mean
#: deviation being 0), their RMS and the peak |n_z| deviation (g), RMS of the fuselage alpha
#: and of theta_w (rad).
LEVEL_METRICS: tuple[str, ...] = ("nz_var_g2", "nx_var_g2", "nz_rms_g", "nx_rms_g",
                                  "nz_peak_g", "alpha_rms_rad", "theta_w_rms_rad")  # fmt: skip
#: Signals of the decimated time series (``series_dt``), stored as list columns series_<name>.
SERIES: tuple[str, ...] = ("time", "n_z", "n_x", "alpha", "theta_w", "elevator",
                           "hinge_moment", "airspeed", "altitude")  # fmt: skip


@dataclass(frozen=True)
class Flight:
    """One variant: model, initial state x0 (14,), held inputs, controllers, g-level (g), and
    the values of n_z, n_x (g), alpha and theta_w (rad) at (x0, inputs)."""

    model: FreeWing
    x0: np.ndarray
    inputs: Inputs
    controllers: tuple
    g_level: float
    reference: dict


def _flight(model, x0, inputs, controllers, g_level) -> Flight:
    _, out = model.evaluate(x0, inputs)
    ref = {k: float(out[k]) for k in ("n_z", "n_x", "alpha", "theta_w")}
    return Flight(model, np.array(x0, float), inputs, tuple(controllers), float(g_level), ref)


class CampaignSetup:
    """The flights of every variant of ``spec`` and its turbulence field (built once per
    process: trims and damping)."""

    def __init__(self, spec: CampaignSpec):
        self.spec = spec
        ac = spec.aircraft
        if spec.scenario == "level":
            (free, t_free), (locked, t_fix) = free_and_fixed(ac, spec.airspeed, spec.altitude)
            damped = with_wing_damping(free, spec.damping_factor, t_free.state, t_free.inputs)
            sc = ReducedG(1.0, t_free.state[4], t_free, damped, t_free.state, t_free.inputs,
                          spec.altitude)  # fmt: skip
            fixed = (locked, t_fix.state, t_fix.inputs, t_fix.alpha)
        else:
            sc = setup(spec.scenario, ac, spec.g, damping_factor=spec.damping_factor,
                       airspeed=spec.airspeed, altitude=spec.altitude)  # fmt: skip
            fixed = None
        self.flights = {}
        for case, wing in spec.variants:
            if wing == "free":
                self.flights[case, wing] = _flight(sc.model, sc.x0, sc.inputs,
                                                   sc.controllers(case, spec.controller),
                                                   sc.g_level)  # fmt: skip
                continue
            if fixed is None:
                fixed = _fixed_entry(FreeWing(ac, thrust_cancels_drag=True).fixed_wing(
                    sc.trim.wing_deflection), sc, spec)
            model, x0, inputs, alpha = fixed
            ctrl = tuple(replace(c, alpha_ref=alpha) for c in sc.controllers(case))
            self.flights[case, wing] = _flight(model, x0, inputs, ctrl, sc.g_level)
        self.turbulence = Dryden(length_scale=spec.length_scale, sigma=spec.sigma,
                                 airspeed=spec.airspeed,
                                 sigma_v=spec.sigma if spec.lateral else 0.0)  # fmt: skip
        self.altitude = float(sc.altitude)

    def initial_state(self, item: Item) -> tuple[np.ndarray, dict]:
        """(x0 of the item's variant plus the run's dispersion offsets, {d_<state>: offset})."""
        x0 = self.flights[item.case, item.wing].x0.copy()
        if not self.spec.dispersions:
            return x0, {}
        rng = np.random.default_rng(np.random.SeedSequence(item.seed, spawn_key=(0,)))
        names = [n for n, _ in self.spec.dispersions]
        delta = rng.standard_normal(len(names)) * np.array([s for _, s in self.spec.dispersions])
        for n, d in zip(names, delta, strict=True):
            x0[STATE_NAMES.index(n)] += d
        return x0, {f"d_{n}": float(d) for n, d in zip(names, delta, strict=True)}

    def fly(self, item: Item):
        """The SimulationResult of one item (the exact ``simulate`` call of the campaign)."""
        f = self.flights[item.case, item.wing]
        x0, _ = self.initial_state(item)
        return simulate(f.model, x0, self.spec.t_final, dt=self.spec.dt,
                        controllers=f.controllers, inputs=f.inputs, gust=self.turbulence,
                        seed=item.seed, gust_dt=self.spec.gust_dt, method="rk4",
                        exact_servo=True)  # fmt: skip

    def metrics(self, item: Item, res) -> dict:
        """The row's metrics of a result (:data:`REDUCED_G_METRICS` or :data:`LEVEL_METRICS`)."""
        f = self.flights[item.case, item.wing]
        if self.spec.scenario != "level":
            m = reduced_g_metrics(res, f.g_level, self.altitude, f.model, self.spec.tolerance)
            return {k: m[k] for k in (*REDUCED_G_METRICS, "window_end_reason")}
        keep = res.time >= self.spec.transient
        d = {k: res[k][keep] - f.reference[k] for k in f.reference}
        ms = {k: float(np.mean(v**2)) if len(v) else None for k, v in d.items()}
        root = {k: None if v is None else float(np.sqrt(v)) for k, v in ms.items()}
        return {"nz_var_g2": ms["n_z"], "nx_var_g2": ms["n_x"], "nz_rms_g": root["n_z"],
                "nx_rms_g": root["n_x"],
                "nz_peak_g": float(np.abs(d["n_z"]).max()) if keep.any() else None,
                "alpha_rms_rad": root["alpha"], "theta_w_rms_rad": root["theta_w"]}

    def row(self, item: Item) -> dict:
        """One row (one-by-one: its own ``simulate`` call): the item, end reason and time,
        metrics, dispersion offsets, optional series, compute time (s) and worker; on an
        exception the error instead of metrics."""
        t0 = time.perf_counter()
        row = self._new_row(item)
        try:
            _, offsets = self.initial_state(item)
            row.update(offsets)
            self._fill(row, item, self.fly(item))
        except Exception as exc:  # recorded with the seed; the other runs go on
            row["error"] = f"{type(exc).__name__}: {exc}"
        return self._close(row, t0)

    def rows(self, items) -> list[dict]:
        """The rows of ``items`` (as :meth:`row`, bit for bit), the runs of each variant flown
        in one compiled call (:func:`freewing.simulation.loop.rk4_batch`); ``wall_s`` is the
        task's time shared equally by its runs."""
        t0 = time.perf_counter()
        items = [Item(*it) for it in items]
        out = {}
        for variant in dict.fromkeys((it.case, it.wing) for it in items):
            group = [it for it in items if (it.case, it.wing) == variant]
            out.update(self._batch(group))
        wall = (time.perf_counter() - t0) / max(len(items), 1)
        rows = [out[it.key] for it in items]
        for r in rows:
            self._close(r, time.perf_counter() - wall)
        return rows

    def _batch(self, group) -> dict:
        """{item key: row} of the items of one variant."""
        f = self.flights[group[0].case, group[0].wing]
        rows, preps, ok = {}, [], []
        # the runs' gust records in one block: one large allocation (huge pages) instead of
        # one fresh 4 kB page fault per 512 samples (docs/performance.md, "Per-run overheads")
        n_gust = len(Dryden.sample_times(self.spec.t_final, self.spec.gust_dt))
        records = np.empty((len(group), n_gust, 3))
        for it, record in zip(group, records, strict=True):
            row = rows[it.key] = self._new_row(it)
            try:
                x0, offsets = self.initial_state(it)
                row.update(offsets)
                gust = self._gust_ned(it.seed, x0[5], out=record)
                preps.append(prepare(f.model, x0, self.spec.t_final, self.spec.dt,
                                     f.controllers, f.inputs, gust, None, self.spec.gust_dt,
                                     method="rk4"))  # fmt: skip
                ok.append(it)
            except Exception as exc:
                row["error"] = f"{type(exc).__name__}: {exc}"
        if not ok:
            return rows
        p0, n_runs = preps[0], len(ok)
        n = p0.n_steps + 1
        T, Y = np.empty((n_runs, n)), np.empty((n_runs, n, p0.y0.size))
        D, C = np.empty((n_runs, n, 14)), np.empty((n_runs, n, loop.N_C))
        Out = np.empty((n_runs, n, len(OUTPUTS)))
        kept, reasons = np.zeros(n_runs, np.int64), np.zeros(n_runs, np.int64)
        none = np.zeros((n_runs, 0))  # no manoeuvre: empty schedule state, rows and phase log
        loop.rk4_batch(np.stack([p.y0 for p in preps]), p0.dt, min(p0.n_steps, p0.max_steps),
                       p0.cfg, np.stack([p.cfg[2] for p in preps]),
                       np.array([p.cfg[4] for p in preps]), np.stack([p.ev for p in preps]),
                       none, T, Y, D, C, Out, np.zeros((n_runs, 0, 4)),
                       np.zeros((n_runs, 0, 3)), kept, reasons, True)  # fmt: skip
        for r, (it, p) in enumerate(zip(ok, preps, strict=True)):
            k = int(kept[r])
            try:
                reason = rk4_reason(k, int(reasons[r]), p.n_steps, p.max_steps)
                stats = (max(k - 1, 0), 0, 4 * max(k - 1, 0) + 1)
                res = make_result(T[r, :k], Y[r, :k], D[r, :k], C[r, :k], Out[r, :k], reason,
                                  p.ev, "rk4", p.dt, stats, p, stability=False)  # fmt: skip
                self._fill(rows[it.key], it, res)
            except Exception as exc:
                rows[it.key]["error"] = f"{type(exc).__name__}: {exc}"
        return rows

    def preflight(self) -> None:
        """Set up (but do not fly) the state-space controller's case, if any: a controller
        unstable in the loop at the start is refused before anything runs
        (:class:`freewing.control.ControllerUnstableError`)."""
        f = self.flights.get((CONTROLLER_CASE, "free"))
        if f is not None:
            prepare(f.model, f.x0, self.spec.t_final, self.spec.dt, f.controllers, f.inputs,
                    method="rk4")

    def _dryden(self, seed) -> np.ndarray:
        """The run's Dryden record, ``self.turbulence.sample(t_final, gust_dt, seed)`` (its
        discretisation computed once, :meth:`~freewing.environment.Dryden.kernel_arrays`)."""
        return self.turbulence.sample(self.spec.t_final, self.spec.gust_dt, seed)

    def _gust_ned(self, seed, psi: float, out=None) -> np.ndarray:
        """``dryden_ned(self._dryden(seed), psi)`` bit for bit: the NED record ``simulate`` flies
        for ``gust=Dryden(...)`` from the heading psi (rad;
        :func:`freewing.simulation.simulate.dryden_ned`), by the compiled
        :func:`freewing.environment.turbulence.dryden_ned_core`; into ``out`` (n, 3),
        C-contiguous, if given."""
        uvw = self._dryden(seed)
        ned = np.empty_like(uvw) if out is None else out
        dryden_ned_core(uvw, math.cos(psi), math.sin(psi), ned)
        return ned

    @staticmethod
    def _new_row(item: Item) -> dict:
        return {"run": item.run, "seed": item.seed, "case": item.case, "wing": item.wing,
                "error": None}  # fmt: skip

    def _fill(self, row: dict, item: Item, res) -> None:
        """End reason and time, metrics and the optional series of a result into ``row``."""
        row.update(end_reason=res.end_reason, end_time_s=res.end_time,
                   **self.metrics(item, res))  # fmt: skip
        if self.spec.series_dt is not None:
            k = max(1, round(self.spec.series_dt / res.dt))
            row.update({f"series_{s}": (res.time if s == "time" else res[s])[::k]
                        for s in SERIES})  # fmt: skip

    @staticmethod
    def _close(row: dict, t0: float) -> dict:
        row["wall_s"] = time.perf_counter() - t0
        row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
        return row


def _fixed_entry(model: FreeWing, sc: ReducedG, spec: CampaignSpec):
    """(model, x0, inputs, alpha) of the locked wing entering a reduced-g parabola: airspeed,
    altitude and flight-path angle theta0 of the free wing's entry, the pitch rate of a steady
    pull-up at n = g_level, q = (n - cos theta0) g / V (Etkin & Reid, sec. 6.9), and alpha and
    elevator solved so that n_z = g_level and q_dot = 0 with the scenario's thrust law."""
    q = (sc.g_level - math.cos(sc.theta0)) * model.g / spec.airspeed

    def state(alpha):
        return trim_state(spec.airspeed, spec.altitude, alpha, sc.theta0, model.locked_theta_w,
                          q)  # fmt: skip

    def residual(z):
        xdot, out = model.evaluate(state(z[0]), Inputs(elevator=z[1]))
        return [out["n_z"] - sc.g_level, xdot[11]]

    sol = root(residual, [0.0, sc.inputs.elevator], method="hybr", options={"xtol": 1e-13})
    if not sol.success or np.max(np.abs(residual(sol.x))) > 1e-9:
        raise TrimError(f"the locked wing cannot enter at {sc.g_level:g} g, theta0 = "
                        f"{sc.theta0:.4g} rad: {sol.message}")  # fmt: skip
    alpha, elevator = (float(v) for v in sol.x)
    return model, state(alpha), Inputs(elevator=elevator), alpha


_SETUPS: dict[str, CampaignSetup] = {}


def campaign_setup(spec: CampaignSpec) -> CampaignSetup:
    """The :class:`CampaignSetup` of ``spec``, cached in this process by the spec's key."""
    key = spec.key()
    if key not in _SETUPS:
        if len(_SETUPS) >= 4:
            _SETUPS.clear()
        _SETUPS[key] = CampaignSetup(spec)
    return _SETUPS[key]


def fly_items(spec: CampaignSpec, items, code: dict | None = None) -> list[dict]:
    """Rows of ``items`` (a worker task; one run after another in this process). ``code``: the
    coordinator's :func:`~freewing.campaigns.spec.code_version`; a worker running other code
    (e.g. another install on a remote machine) refuses the task."""
    if code is not None and code != code_version():
        raise FreewingError(f"worker {socket.gethostname()}:{os.getpid()} runs freewing code "
                            f"{code_version()}, the campaign {code}: install the same code")
    return campaign_setup(spec).rows(items)


def warm_up(spec: CampaignSpec) -> float:
    """Build the set-up and fly every variant for two steps: validates the campaign before any
    worker starts and compiles (or loads from Numba's on-disk cache) the kernels here, so that
    workers on this machine only load them. Returns the time taken, s."""
    t0 = time.perf_counter()
    s = campaign_setup(spec)
    for case, wing in spec.variants:
        f = s.flights[case, wing]
        simulate(f.model, f.x0, 2 * spec.dt, dt=spec.dt, controllers=f.controllers,
                 inputs=f.inputs, gust=s.turbulence, seed=0, gust_dt=spec.gust_dt,
                 method="rk4", exact_servo=True)  # fmt: skip
    return time.perf_counter() - t0
