"""Every design of issue 26 at one design point, with its verdict beside the bound, and the
schedule of the recommended design over the zero-g arc.

At a design point (airspeed, load factor n, altitude) the aircraft is trimmed, and two
generalized plants are built: the *design* plant with light delay lines (one second-order Pade
section each: a small controller) and the *evaluation* plant with the delay lines of
``freewing variance`` (4 x 4th order). Every design is synthesised on the first and judged on
the second (the controller reads and drives named signals, so it closes on either); the bound
is computed on the evaluation plant.

Designs (:data:`DESIGNS`): ``paper-pi`` (Table 2 on the aircraft's actuators), ``pi-retuned``
(the same structure plus a thrust loop on n_x, gains optimised), ``lqg`` and ``lqg-preview``
(robust LQG without and with the probe's gust), ``h2`` (``h2syn``, every sensor: the
output-feedback H2 optimum, whatever its margins), ``hinf`` (``hinfsyn``), and
``lqg-preview-reduced`` (``balred``). A design is *shipped* (written as a file) when its loop
is stable and its margins meet 6 dB / 35 deg at every loop break; a 3 sigma actuator use
beyond a limit is flagged beside it (the limiter will act: the nonlinear flight of part 2
says what it costs). The recommended design is the shipped one of least sigma(n_z).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import control

from ..analysis.trim import TrimResult, trim
from ..errors import FreewingError
from ..model import FreeWing
from . import designs as ds
from .plant import GeneralizedPlant, generalized_plant
from .verdicts import COARSE_GRID, Verdict, rms, verdict

#: The sensors of the shipped designs: the hinge encoder is left out (its loop breaks lose
#: their margins at the gains a gust-rejecting loop needs, docs/control.md).
SENSORS = ("n_x", "n_z", "q", "theta", "alpha", "airspeed")
DESIGNS = ("paper-pi", "pi-retuned", "lqg", "lqg-preview", "h2", "lqg-preview-reduced", "hinf")
#: The designs of ``freewing control design`` (hinf is left out: slycot's SB10AD gamma
#: iteration on this plant did not return within minutes, docs/control.md).
DEFAULT_DESIGNS = DESIGNS[:-1]
#: Orders tried for the reduced design, smallest first.
REDUCED_ORDERS = (8, 10, 12, 16, 20)
#: Cost increase a reduction may bring (relative).
REDUCTION_TOLERANCE = 0.05


@dataclass
class Design:
    """One design: its controller (measurements -> commands), its verdict on the evaluation
    plant, how it was made (method, settings), its actuator use against the limits, the
    synthesis time (s), and whether it is shipped (and if not, why)."""

    name: str
    controller: control.StateSpace
    verdict: Verdict
    method: str
    settings: dict
    limits_use: dict
    seconds: float
    shipped: bool = False
    reason: str = ""

    def summary(self, bound_cost: float) -> dict:
        v = self.verdict
        return {"name": self.name, "method": self.method, "order": self.controller.nstates,
                "measurements": list(self.controller.input_labels),
                "commands": list(self.controller.output_labels), "settings": self.settings,
                "sigma_nz": _num(v.rms["payload_n_z"]), "sigma_nx": _num(v.rms["payload_n_x"]),
                "cost": _num(v.cost), "cost_over_bound": _num(v.cost / bound_cost),
                "limits_use": self.limits_use, "seconds": self.seconds,
                "shipped": self.shipped, "reason": self.reason,
                **{k: val for k, val in v.as_dict().items() if k not in ("cost",)}}


@dataclass
class DesignPointResult:
    """All designs at one point: trim, the two plants, weights, the bound's RMS and cost, the
    designs by name, the recommended design's name (None if nothing is shipped)."""

    trim: TrimResult
    plant: GeneralizedPlant
    design_plant: GeneralizedPlant
    weights: ds.Weights
    bound_rms: dict
    bound_cost: float
    designs: dict = field(default_factory=dict)
    recommended: str | None = None


def _num(v):
    return v if v is not None and math.isfinite(v) else None


def limits_use(gp: GeneralizedPlant, r: dict) -> dict:
    """{control: {"position": 3 sigma / headroom, "rate": 3 sigma rate / rate limit}}."""
    out = {}
    for c, (room, rate) in ds.headroom(gp).items():
        out[c] = {"position": _num(3.0 * r[f"{c}_position"] / room),
                  "rate": _num(3.0 * r.get(f"{c}_rate", 0.0) / rate)}
    return out


def plants(aircraft, airspeed=150.0, load_factor=1.0, altitude=0.0,
           aero_model="quasi-steady", **plant_kw) -> tuple[TrimResult, GeneralizedPlant,
                                                          GeneralizedPlant]:
    """(trim, evaluation plant, design plant) at one design point (module docstring)."""
    model = FreeWing(aircraft) if aero_model == "quasi-steady" else FreeWing(
        aircraft, aero_model=aero_model)
    tr = trim(model, airspeed=airspeed, altitude=altitude, load_factor=load_factor)
    gp = generalized_plant(model, tr, **plant_kw)
    gpd = generalized_plant(model, tr, pade=(2, 1), **plant_kw)
    return tr, gp, gpd


def paper_plant(aircraft, tr: TrimResult) -> GeneralizedPlant:
    """The plant with the paper's idealisations at ``tr`` (instant controls, exact sensors,
    thrust frozen): the one ``freewing variance`` closes its PI loops around."""
    return generalized_plant(FreeWing(aircraft), tr, actuators="paper", sensors="exact")


def _judge(res: DesignPointResult, name, K, method, settings, t0) -> Design:
    s = ds.scales(res.plant, res.weights)
    v = verdict(res.plant, K, s)
    use = limits_use(res.plant, v.rms) if v.stable else {}
    d = Design(name, K, v, method, settings, use, time.perf_counter() - t0)
    over = [f"{c} {k}" for c, u in use.items() for k, x in u.items() if x is None or x > 1.0]
    if not v.stable:
        d.reason = f"unstable: eigenvalue {v.worst_eigenvalue:.4g} 1/s"
    elif not v.margins_met:
        worst = min(v.margins, key=lambda k: v.margins[k]["disk_margin"])
        m = v.margins[worst]
        d.reason = (f"margins: {worst} {m['gain_margin_db']:.2f} dB / "
                    f"{m['phase_margin_deg']:.1f} deg")
    else:
        d.shipped = True
        if over:  # shipped, flagged: the rate limiter will act (part 2 flies it nonlinear)
            d.reason = f"3 sigma beyond the limit: {', '.join(over)}"
    res.designs[name] = d
    return d


def design_point(aircraft, airspeed=150.0, load_factor=1.0, altitude=0.0,
                 aero_model="quasi-steady", weights: ds.Weights | None = None,
                 designs=DEFAULT_DESIGNS, **plant_kw) -> DesignPointResult:
    """Every design of ``designs`` at one design point, judged against the bound (weights:
    None = the default :class:`~freewing.synthesis.designs.Weights`)."""
    weights = ds.Weights() if weights is None else weights
    unknown = [d for d in designs if d not in DESIGNS]
    if unknown:
        raise FreewingError(f"designs: unknown {', '.join(unknown)}; known: {', '.join(DESIGNS)}")
    tr, gp, gpd = plants(aircraft, airspeed, load_factor, altitude, aero_model, **plant_kw)
    B = ds.bound(gp, weights)
    rb = rms(B)
    s = ds.scales(gp, weights)
    res = DesignPointResult(tr, gp, gpd, weights, rb, sum((w * rb[k]) ** 2 for k, w in s.items()))
    probe = tuple(m for m in ("w_gust_probe",) if m in gpd.measurements)
    for name in designs:
        t0 = time.perf_counter()
        if name == "paper-pi":
            _judge(res, name, ds.paper_pi(), "PI, paper Table 2", {}, t0)
        elif name == "pi-retuned":
            K = ds.retune_pi(gpd, weights)
            _judge(res, name, K, "PI structure, gains optimised (Nelder-Mead)", {}, t0)
        elif name in ("lqg", "lqg-preview"):
            meas = SENSORS + (probe if name == "lqg-preview" else ())
            try:
                K, how = ds.robust_lqg(gpd, weights, meas, name)
            except ds.DesignError:
                K, how = ds.lqg(gpd, weights, meas, name), {"recovery": 0.0, "note": "no "
                                                            "recovery met the margins"}
            _judge(res, name, K, "LQG (lqr + lqe) with loop-transfer recovery", how, t0)
        elif name == "h2":
            _judge(res, name, ds.h2(gpd, weights), "h2syn, every sensor", {}, t0)
        elif name == "hinf":
            K, gam = ds.hinf(gpd, weights, SENSORS + probe)
            _judge(res, name, K, "hinfsyn", {"gamma": gam}, t0)
        elif name == "lqg-preview-reduced" and "lqg-preview" in res.designs:
            _reduced(res, res.designs["lqg-preview"], t0)
    shipped = [d for d in res.designs.values() if d.shipped]
    if shipped:
        res.recommended = min(shipped, key=lambda d: d.verdict.rms["payload_n_z"]).name
    return res


def _reduced(res: DesignPointResult, full: Design, t0: float) -> None:
    """The smallest balanced truncation of ``full`` within :data:`REDUCTION_TOLERANCE` of its
    cost and with the margins."""
    K = full.controller
    last = None
    for order in REDUCED_ORDERS:
        if order >= K.nstates:
            break
        try:
            Kr = ds.reduce(K, order, name="lqg-preview-reduced")
        except Exception:  # balred needs a stable part of at least that order
            continue
        last = _judge(res, "lqg-preview-reduced", Kr, "balred of lqg-preview",
                      {"order": order, "from": K.nstates}, t0)
        if last.shipped and last.verdict.cost <= (1 + REDUCTION_TOLERANCE) * full.verdict.cost:
            return


#: The settings of the scheduled design (the nominal point's robust LQG search, 150 m/s).
DESIGN_SETTINGS = {"effort": 1.0, "recovery": 1e-2, "sensor_margin": 1.0}
#: The robust-LQG triples tried at each schedule point (a subset of
#: :data:`freewing.synthesis.designs.ROBUSTNESS_GRID`).
SCHEDULE_GRID = ((1.0, 1e-2, 1.0), (3.0, 1e-2, 1.0), (10.0, 1e-2, 1.0), (3.0, 3e-2, 1.0))
#: The schedule's design points over the zero-g arc: airspeeds (m/s) x load factors (g).
SCHEDULE_AIRSPEEDS = (90.0, 105.0, 120.0, 135.0, 150.0)
SCHEDULE_LOAD_FACTORS = (0.0, 1.0)


@dataclass
class SchedulePoint:
    """One point of a schedule: its trim, the plant it was judged on, the controller and its
    verdict (margins on the design search's grid)."""

    trim: TrimResult
    plant: GeneralizedPlant
    controller: control.StateSpace
    verdict: Verdict


def schedule(aircraft, airspeeds=SCHEDULE_AIRSPEEDS, load_factors=SCHEDULE_LOAD_FACTORS,
             altitude=0.0, weights: ds.Weights | None = None,
             settings: dict | None = DESIGN_SETTINGS, measurements=None,
             name="lqg-preview-scheduled") -> list[SchedulePoint]:
    """The observer-form LQG at every (airspeed, n) of the grid: with ``settings``
    ({"effort", "recovery", "sensor_margin"}; default the nominal point's) at every point, or
    (None) the robust search of :data:`SCHEDULE_GRID` at each (:data:`DESIGN_SETTINGS` where
    none meets the margins); each point's verdict says whether its margins hold. Whatever
    the recovery, the controllers' states are the plant's own, so they interpolate between
    points. weights: None = the default :class:`~freewing.synthesis.designs.Weights`."""
    weights = ds.Weights() if weights is None else weights
    out = []
    for n in load_factors:
        for V in airspeeds:
            tr, _, gpd = plants(aircraft, V, n, altitude)
            meas = measurements or SENSORS + tuple(
                m for m in ("w_gust_probe",) if m in gpd.measurements)
            how = dict(settings or {})
            if settings is None:
                try:
                    _, how = ds.robust_lqg(gpd, weights, meas, name, SCHEDULE_GRID)
                except ds.DesignError:
                    how = dict(DESIGN_SETTINGS)
            wk = ds.Weights(**{**weights.__dict__,
                               "effort": weights.effort * how.get("effort", 1.0)})
            K = ds.lqg(gpd, wk, meas, name, recovery=how["recovery"],
                       sensor_margin=how["sensor_margin"])
            v = verdict(gpd, K, ds.scales(gpd, weights), omega=COARSE_GRID)
            out.append(SchedulePoint(tr, gpd, K, v))
    return out
