"""End conditions of a simulation: a run stops with a stated reason instead of producing NaN.

Reasons (:data:`REASONS`, the code is the index): ``completed`` (t_final reached),
``non-finite`` (a state, derivative or output not finite), ``ground`` (altitude <= floor),
``atmosphere`` (altitude outside -2000..20000 m, the range of the compiled ISA kernel),
``airspeed`` (below the minimum airspeed, or zero), ``fuselage-alpha``, ``wing-alpha`` (either
half), ``theta_w`` (beyond ``aircraft.limits``), ``step-budget`` (the integrator's ``max_steps``
used up) and ``step-size`` (the error-controlled step fell below 1e-12 (1 + t) s).

Defaults: the floor is the ground, 0 m, if the run starts above it, else off (a run started
at or below 0 m -- the paper's sea-level trim -- is a reference-height trajectory ended only by
the atmosphere range). The minimum airspeed is ``stall_margin`` (1.2, the usual approach-speed
margin, e.g. CS-23.73 / FAR 23.73) times the 1 g stall speed estimate
V_s = sqrt(2 m g0 / (rho S C_L,max)) at the initial altitude, C_L,max = C_L_alpha,w
(alpha_w,max - alpha_0,w) from the upper wing angle-of-attack limit; 0 (off) without
aerodynamics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..core.rhs import G0
from ..environment.atmosphere import isa_density_core

REASONS: tuple[str, ...] = ("completed", "non-finite", "ground", "atmosphere", "airspeed",
                            "fuselage-alpha", "wing-alpha", "theta_w", "step-budget",
                            "step-size")  # fmt: skip


@dataclass(frozen=True)
class EndConditions:
    """floor: m altitude, None = default (module docstring); min_airspeed: m/s, None =
    stall_margin x V_s; attitude_limits: end at the aircraft's theta_w, fuselage-alpha and
    wing-alpha limits."""

    floor: float | None = None
    min_airspeed: float | None = None
    stall_margin: float = 1.2
    attitude_limits: bool = True

    def stall_speed(self, model, altitude: float) -> float:
        """1 g stall speed estimate V_s (m/s) at ``altitude`` (m); inf without aerodynamics."""
        if not model.aerodynamics:
            return math.inf
        ap = model.arrays.ap
        cl_max = ap[AERO_INDEX["CLa_w"]] * (
            math.radians(model.aircraft.limits.wing_alpha_deg[1]) - ap[AERO_INDEX["alpha0_w"]])
        rho = isa_density_core(altitude)
        return math.sqrt(2.0 * model.arrays.total_mass * G0 / (rho * ap[AERO_INDEX["S"]]
                                                              * cl_max))  # fmt: skip

    def pack(self, model, x0) -> np.ndarray:
        """ev (8,) for :func:`freewing.simulation.loop.end_margins` (+-inf where off)."""
        alt0 = -float(x0[2])
        floor = self.floor if self.floor is not None else (0.0 if alt0 > 0.0 else -math.inf)
        if self.min_airspeed is not None:
            vmin = self.min_airspeed
        elif model.aerodynamics:
            vmin = self.stall_margin * self.stall_speed(model, alt0)
        else:
            vmin = 0.0
        ev = np.array([floor, vmin] + [-math.inf, math.inf] * 3)
        if self.attitude_limits:
            lim = model.aircraft.limits
            if model.aerodynamics:
                ev[2:4] = np.radians(lim.fuselage_alpha_deg)
                ev[4:6] = np.radians(lim.wing_alpha_deg)
            if not model.locked:
                ev[6:8] = np.radians(lim.theta_w_deg)
        return ev


def describe(reason: int, t: float, y, ev) -> str:
    """One line for an end reason at time t (s) and augmented state y."""
    name = REASONS[reason]
    if name == "completed":
        return f"reached t_final = {t:.6g} s"
    where = f"at t = {t:.6g} s"
    details = {
        "non-finite": "the state, its derivative or an output became non-finite after the last "
                      "finite sample",
        "ground": f"altitude {-y[2]:.6g} m reached the floor {ev[0]:.6g} m",
        "atmosphere": f"altitude left the ISA model range -2000..20000 m (last sample "
                      f"{-y[2]:.6g} m)",
        "airspeed": (f"airspeed fell to the minimum {ev[1]:.6g} m/s" if ev[1] > 0.0 else
                     "airspeed fell to zero (the aerodynamic model needs V > 0)"),
        "fuselage-alpha": "fuselage angle of attack reached its limit "
                          f"[{math.degrees(ev[2]):.4g}, {math.degrees(ev[3]):.4g}] deg",
        "wing-alpha": "wing angle of attack reached its limit "
                      f"[{math.degrees(ev[4]):.4g}, {math.degrees(ev[5]):.4g}] deg",
        "step-budget": "the integrator used its step budget (max_steps) before t_final",
        "step-size": "the integrator's step fell below 1e-12 (1 + t) s (the model is too stiff "
                     "or not smooth there)",
        "theta_w": f"theta_w = {math.degrees(y[6]):.4g} deg reached its limit "
                   f"[{math.degrees(ev[6]):.4g}, {math.degrees(ev[7]):.4g}] deg",
    }  # fmt: skip
    return f"{details[name]} {where}"
