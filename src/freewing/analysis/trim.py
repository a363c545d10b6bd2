"""Trim of the full nonlinear model (free or locked wing).

A trim is a state and controls at which the quasi-accelerations vanish,
omega_dot = (u, v, w, p, q, r, s)_dot = 0, for symmetric, wings-level flight at a given airspeed,
altitude (ISA), flight-path angle gamma and load factor n (a steady pull-up: q = (n - cos gamma)
g / V, Etkin & Reid, *Dynamics of Flight*, sec. 6.9). Free variables: for the free wing four of
(alpha, gamma, theta_w, elevator, thrust, hinge_moment), by default (theta_w, elevator, thrust,
hinge_moment) at a given fuselage alpha and gamma; for the locked wing three of (alpha, gamma,
elevator, thrust). Fixing the elevator frees alpha; fixing the thrust frees gamma. The
equations are solved with MINPACK's hybrid Powell method (scipy.optimize.root) and the result
is checked against the aircraft's limits: a condition that cannot be met raises
:class:`TrimError` naming the constraint and by how much.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from ..errors import FreewingError
from ..model import FreeWing, Inputs
from ..validation import check_envelope

VARIABLES = ("alpha", "gamma", "theta_w", "elevator", "thrust", "hinge_moment")


class TrimError(FreewingError):
    """A trim condition that cannot be met (which constraint, by how much)."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition. Angles rad, airspeed m/s, altitude m, thrust N, moments N m.

    ``state`` (n_states,) in the model's ``state_names`` order (:data:`freewing.STATE_NAMES`,
    then the unsteady reading's lag states at their steady values); ``inputs`` the trim controls;
    ``residual``: ``max |omega_dot|`` at the solution (m/s^2 and rad/s^2 mixed).
    """

    airspeed: float
    altitude: float
    alpha: float
    gamma: float
    load_factor: float
    hinge_moment: float
    elevator: float
    thrust: float
    wing_deflection: float
    state: np.ndarray
    inputs: Inputs
    residual: float
    locked: bool

    def as_dict(self) -> dict:
        """The machine-readable summary (SI, radians)."""
        return {
            "airspeed": self.airspeed, "altitude": self.altitude, "alpha": self.alpha,
            "gamma": self.gamma, "load_factor": self.load_factor,
            "hinge_moment": self.hinge_moment, "elevator": self.elevator, "thrust": self.thrust,
            "wing_deflection": self.wing_deflection, "residual": self.residual,
        }  # fmt: skip


def trim_state(airspeed, altitude, alpha, gamma, theta_w, q) -> np.ndarray:
    """The 14-state of symmetric flight: u = V cos alpha, w = V sin alpha, theta = alpha +
    gamma, z = -altitude, pitch rate q."""
    x = np.zeros(14)
    x[2] = -altitude
    x[4] = alpha + gamma
    x[6] = theta_w
    x[7] = airspeed * math.cos(alpha)
    x[9] = airspeed * math.sin(alpha)
    x[11] = q
    return x


def trim(
    model: FreeWing,
    airspeed: float = 150.0,
    altitude: float = 0.0,
    alpha: float | None | str = "auto",
    gamma: float | None = 0.0,
    load_factor: float = 1.0,
    thrust: float | None = None,
    elevator: float | None = None,
    hinge_moment: float | None = None,
    theta_w: float | None = None,
    tol: float = 1e-9,
) -> TrimResult:
    """Trim ``model`` (paper sec. IV.A nominal: 150 m/s, sea level, alpha = 0).

    Give a value to fix a variable, None to solve for it (``gamma=None`` with a fixed thrust
    gives the steady climb or descent angle); exactly as many free variables as
    equations (4 free wing, 3 locked) must remain. ``alpha=None`` frees alpha, e.g. with a fixed
    ``thrust`` or ``elevator``. ``alpha="auto"`` (default) is 0 for the free wing and free for
    the locked wing, whose lift is set by alpha at its locked incidence. Raises TrimError when
    the solver fails or a limit is exceeded.
    """
    if isinstance(alpha, str):
        if alpha != "auto":
            raise TrimError(f"trim: alpha must be a number (rad), None or 'auto', got {alpha!r}")
        alpha = None if model.locked else 0.0
    _check_condition(airspeed, altitude, 0.0 if gamma is None else gamma, load_factor)
    _check_fixed(alpha=alpha, thrust=thrust, elevator=elevator, hinge_moment=hinge_moment,
                 theta_w=theta_w)  # fmt: skip
    if model.aerodynamics:
        check_envelope(airspeed, altitude, what="trim", error=TrimError)
    fixed = {"alpha": alpha, "gamma": gamma, "theta_w": theta_w, "elevator": elevator,
             "thrust": thrust, "hinge_moment": hinge_moment}  # fmt: skip
    if model.locked:
        fixed["theta_w"] = model.locked_theta_w
        fixed["hinge_moment"] = 0.0 if hinge_moment is None else hinge_moment
    free = [k for k in VARIABLES if fixed[k] is None]
    n_eq = 3 if model.locked else 4
    if len(free) != n_eq:
        raise TrimError(
            f"trim needs {n_eq} free variables among {VARIABLES}, got {len(free)} ({free}); "
            "fix or free variables so that they match"
        )
    g = model.g
    rows = [7, 9, 11] if model.locked else [7, 9, 11, 13]
    qbar_S = 0.5 * 1.225 * airspeed**2 * (model.aircraft.wing.area if model.aerodynamics else 1)
    scale = {"alpha": 0.1, "gamma": 0.1, "theta_w": 0.1, "elevator": 0.1,
             "thrust": max(qbar_S * 0.03, 1.0), "hinge_moment": max(qbar_S * 0.003, 1.0)}
    guess = {"alpha": 0.02, "gamma": 0.0, "theta_w": 0.02, "elevator": 0.0,
             "thrust": scale["thrust"], "hinge_moment": scale["hinge_moment"]}

    def unpack(z):
        vals = dict(fixed)
        for k, zi in zip(free, z, strict=True):
            vals[k] = zi * scale[k]
        return vals

    def state_of(v, u):
        """The model's state (with the lag states at their steady values)."""
        q_rate = (load_factor - math.cos(v["gamma"])) * g / airspeed
        x = trim_state(airspeed, altitude, v["alpha"], v["gamma"], v["theta_w"], q_rate)
        return model.with_steady_lags(x, u) if model.unsteady else x

    def residual(z):
        v = unpack(z)
        u = Inputs(elevator=v["elevator"], thrust=v["thrust"], hinge_moment=v["hinge_moment"])
        x = state_of(v, u)
        xdot = model.evaluate(x, u)[0]
        return xdot[rows] / np.array([g, g, 1.0, 1.0][: len(rows)])

    z0 = np.array([guess[k] / scale[k] for k in free])
    with np.errstate(all="ignore"):
        sol = root(residual, z0, method="hybr", options={"xtol": 1e-13})
    vals = unpack(sol.x)
    u = Inputs(elevator=vals["elevator"], thrust=vals["thrust"],
               hinge_moment=vals["hinge_moment"])  # fmt: skip
    x = state_of(vals, u)
    xdot = model.evaluate(x, u)[0]
    res = float(np.max(np.abs(xdot[7:14])))
    # MINPACK may report "not making good progress" at a point that already solves the
    # equations to rounding; such a point is a trim
    converged = sol.success or res <= tol
    if not np.all(np.isfinite(xdot)) or res > tol * max(g, 1.0) * 1e3 or not converged:
        stall = _stall(model, x, u, vals["gamma"], load_factor)
        if stall:
            raise TrimError(stall)
        try:  # name the limit the solver ran into, if one is exceeded where it stopped
            _check_limits(model, x, u, vals)
            why = ""
        except (TrimError, FreewingError) as exc:
            why = f"; where it stopped, {str(exc).removeprefix('trim: ')}"
        raise TrimError(
            f"trim at V = {airspeed} m/s, h = {altitude} m, gamma = {vals['gamma']:.6g} rad, n "
            f"= {load_factor} did not converge: max |omega_dot| = {res:.3g} "
            f"({' '.join(sol.message.split())}){why}"
        )
    stall = _stall(model, x, u, vals["gamma"], load_factor)  # the first limit to name
    if stall:
        raise TrimError(stall)
    _check_limits(model, x, u, vals)
    return TrimResult(
        airspeed=float(airspeed), altitude=float(altitude), alpha=float(vals["alpha"]),
        gamma=float(vals["gamma"]), load_factor=float(load_factor),
        hinge_moment=float(vals["hinge_moment"]), elevator=float(vals["elevator"]),
        thrust=float(vals["thrust"]), wing_deflection=float(vals["theta_w"]), state=x,
        inputs=u, residual=res, locked=model.locked,
    )  # fmt: skip


def _check_condition(airspeed, altitude, gamma, load_factor):
    for name, v in (("airspeed", airspeed), ("altitude", altitude),
                    ("load_factor", load_factor)):  # fmt: skip
        if v is None:
            raise TrimError(f"trim: {name} must be a real number, got None")
    _check_fixed(airspeed=airspeed, altitude=altitude, gamma=gamma, load_factor=load_factor)
    if airspeed <= 0:
        raise TrimError(f"trim: airspeed must be > 0 m/s, got {airspeed}")
    if not -2000.0 <= altitude <= 20000.0:
        raise TrimError(f"trim: altitude {altitude} m outside the ISA model range -2000..20000 m")
    if abs(gamma) >= math.pi / 2:
        raise TrimError(f"trim: |gamma| must be < pi/2 rad, got {gamma}")
    from ..quantities import QUANTITIES

    lf = QUANTITIES["load_factor"]
    if not lf.low <= load_factor <= lf.high:
        raise TrimError(f"trim: load_factor = {load_factor:g} g outside {lf.low:g}..{lf.high:g} g")


def _check_fixed(**values) -> None:
    """Each value None, or a finite real number (TrimError naming it otherwise)."""
    from ..quantities import shown

    for name, v in values.items():
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, int | float | np.integer | np.floating):
            raise TrimError(f"trim: {name} must be a real number, got {shown(v)}")
        if not np.isfinite(v):
            raise TrimError(f"trim: {name} must be finite, got {v}")


def _stall(model: FreeWing, x, u: Inputs, gamma: float, load_factor: float) -> str | None:
    """Why a trim that did not converge has no solution, if the reason is stall: the wing
    angle of attack that the lift n W cos(gamma) needs at this airspeed, from the wing's lift
    at the solver's last iterate and its lift slope (linear lift curve, wing lift only), is
    beyond the wing's limit ``limits.wing_alpha_deg``; with the lowest airspeed at which the
    limit still carries that lift (V = sqrt(2 L / (rho S C_L,limit))). None otherwise."""
    if not model.aerodynamics:
        return None
    from ..aerodynamics import resolve

    ac = model.aircraft
    d = model.diagnostics(x, u)
    qS = d["dynamic_pressure"] * ac.wing.area
    if not (np.isfinite(qS) and qS > 0.0):
        return None
    slope = resolve(ac).wing_lift_slope
    alpha_w = 0.5 * (d["alpha_wing_right"] + d["alpha_wing_left"])
    cl_now = d["wing_lift"] / qS
    lift = load_factor * ac.total_mass * model.g * math.cos(gamma)
    cl_need = lift / qS
    alpha_need = alpha_w + (cl_need - cl_now) / slope
    lo, hi = np.radians(ac.limits.wing_alpha_deg)
    limit = hi if alpha_need > hi else lo if alpha_need < lo else None
    if limit is None:
        return None
    cl_limit = cl_now + slope * (limit - alpha_w)
    v = d["airspeed"]
    speed = (f"; the limit carries that lift from about "
             f"{math.sqrt(2.0 * lift / (d['density'] * ac.wing.area * cl_limit)):.3g} m/s"
             if cl_limit * cl_need > 0 else "")  # fmt: skip
    return (f"trim at V = {v:.6g} m/s, n = {load_factor:g}, gamma = {gamma:.3g} rad: stall. The "
            f"lift n W cos(gamma) = {lift:.4g} N needs a wing lift coefficient of {cl_need:.3g}, "
            f"i.e. a wing angle of attack of about {math.degrees(alpha_need):.3g} deg, beyond "
            f"the wing's limit of {math.degrees(limit):.3g} deg (limits.wing_alpha_deg, "
            f"C_L {cl_limit:.3g} there){speed}")


def _check_limits(model: FreeWing, x, u: Inputs, vals: dict) -> None:
    lim = model.aircraft.limits
    checks = [
        ("flight-path angle gamma", vals["gamma"], -math.pi / 2, math.pi / 2, "rad"),
        ("elevator", u.elevator, *np.radians(lim.elevator_deg), "rad"),
        ("fuselage angle of attack", vals["alpha"], *np.radians(lim.fuselage_alpha_deg), "rad"),
    ]
    if not model.locked:
        checks.append(("wing deflection theta_w", vals["theta_w"], *np.radians(lim.theta_w_deg),
                       "rad"))  # fmt: skip
        checks.append(("hinge moment", u.hinge_moment, -lim.hinge_moment, lim.hinge_moment,
                       "N m"))  # fmt: skip
    checks.append(("thrust", u.thrust, 0.0,
                   model.aircraft.propulsion.thrust_available(-float(x[2])), "N"))
    if model.aerodynamics:
        d = model.diagnostics(x, u)
        lo, hi = np.radians(lim.wing_alpha_deg)
        for side in ("right", "left"):
            checks.append((f"wing angle of attack ({side} half, stall)",
                           d[f"alpha_wing_{side}"], lo, hi, "rad"))  # fmt: skip
    for name, value, lo, hi, unit in checks:
        if value < lo:
            raise TrimError(f"trim: {name} = {value:.6g} {unit} is below its limit {lo:.6g} "
                            f"by {lo - value:.3g} {unit}")  # fmt: skip
        if value > hi:
            raise TrimError(f"trim: {name} = {value:.6g} {unit} exceeds its limit {hi:.6g} "
                            f"by {value - hi:.3g} {unit}")  # fmt: skip
