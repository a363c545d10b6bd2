"""Thrust holding the payload's longitudinal specific acceleration n_x: the paper's "engine
thrust must counteract the drag at all times" (sec. IV.B; its trajectories fly thrust that
compensates drag) as a loop for the linear gust analysis, instead of thrust frozen at trim.

A PI on the n_x error through the engine's first-order thrust lag (the engine of the aircraft
file, ``aircraft.actuators.engine.time_constant_s``; Stevens, Lewis & Johnson, *Aircraft
Control and Simulation*, sec. 2.5)::

    T_cmd = -m g0 (kp e + ki int e dt),   tau T' = T_cmd - T,   e = n_x - n_x,trim (g)

With n_x ~ T / (m g0) the loop gain is (kp s + ki) / (s (tau s + 1)): for kp = 1, ki = 0.5
1/s and tau = 0.5 s it crosses over at about 1.1 rad/s with about 125 deg of phase margin,
well above the speed (phugoid-like) mode it holds and within the engine's bandwidth.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

G0 = 9.80665  # m/s^2
STATES = ("n_x_integral", "thrust_lag")


@dataclass(frozen=True)
class ThrustNxController:
    """mass: aircraft mass (kg); kp (-), ki (1/s): PI gains on the n_x error in g, scaled by
    m g0 to thrust; time_constant: engine thrust lag (s)."""

    mass: float
    kp: float = 1.0
    ki: float = 0.5
    time_constant: float = 0.5

    @classmethod
    def for_aircraft(cls, aircraft, **gains) -> ThrustNxController:
        """The loop of ``aircraft``: its mass and engine lag."""
        return cls(mass=aircraft.total_mass,
                   time_constant=aircraft.actuators.engine.time_constant_s, **gains)

    def state_space(self) -> control.StateSpace:
        """Input ``n_x`` (g, deviation from trim), output ``thrust`` (N, deviation from trim),
        states ``n_x_integral`` (g s), ``thrust_lag`` (N); strictly proper."""
        tau, w = self.time_constant, self.mass * G0
        A = [[0.0, 0.0], [-w * self.ki / tau, -1.0 / tau]]
        B = [[1.0], [-w * self.kp / tau]]
        return control.ss(A, B, [[0.0, 1.0]], np.zeros((1, 1)), inputs=["n_x"],
                          outputs=["thrust"], states=list(STATES),
                          name="thrust_nx_controller")  # fmt: skip
