"""Actuators of the aircraft as data: the elevator servo, the hinge torque motor and the engine
(used by everything beyond the paper: control design, missions, weather; the paper's
reproduction keeps its idealised first-order 5 ms servo and its instant hinge torque).

Each servo is the second-order lag ``w^2 / (s^2 + 2 zeta w s + w^2)`` followed by rate and
position limits (the standard electromechanical-servo model; Stevens, Lewis & Johnson,
*Aircraft Control and Simulation*, 3rd ed., sec. 4.4, and MIL-HDBK-1797 sec. 4.1.11 for
the bandwidth a control system may assume). The engine is a first-order thrust lag (Stevens,
Lewis & Johnson sec. 2.5 model engine power response with first-order lags of the same
order). The deflection, torque and thrust limits stay where they are (``[limits]``,
``[propulsion]``); this section adds the dynamics. SI units; ``*_deg_s`` in degrees per
second. Defaults and their sources: docs/control.md, "Actuators and sensors".
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field

from .aero_sections import Limits
from .base import ConfigModel, Real

Positive = Annotated[Real, Field(gt=0.0)]
Damping = Annotated[Real, Field(gt=0.0, le=5.0)]


class ElevatorServo(ConfigModel):
    """bandwidth_rad_s: natural frequency w of the servo [rad/s] (30: a hobby-to-industrial
    digital servo of ~0.1 s / 60 deg transit, ~5 Hz small-signal bandwidth); damping: zeta
    (0.7); rate_limit_deg_s [deg/s]: None = ``limits.elevator_rate_deg_s``."""

    bandwidth_rad_s: Positive = 30.0
    damping: Damping = 0.7
    rate_limit_deg_s: Positive | None = None

    def rate_limit(self, limits: Limits) -> float:
        """The rate limit [rad/s]: this section's, else ``limits.elevator_rate_deg_s``."""
        deg_s = limits.elevator_rate_deg_s if self.rate_limit_deg_s is None else \
            self.rate_limit_deg_s
        return math.radians(deg_s)


class HingeMotor(ConfigModel):
    """The wing's hinge torque motor and its current loop: bandwidth_rad_s [rad/s] (30),
    damping (0.7); torque_rate_limit_n_m_s [N m/s]: the slew of the commanded torque
    (10000: the full 1000 N m in 0.1 s, a current loop limited by the motor inductance and
    bus voltage). The torque magnitude limit stays ``limits.hinge_moment``."""

    bandwidth_rad_s: Positive = 30.0
    damping: Damping = 0.7
    torque_rate_limit_n_m_s: Positive = 10000.0


class Engine(ConfigModel):
    """time_constant_s: first-order thrust lag [s] (0.5: a small turbojet or a variable-pitch
    propeller at cruise; Stevens, Lewis & Johnson sec. 2.5). Thrust limits: 0 to
    ``propulsion.max_thrust``."""

    time_constant_s: Positive = 0.5


class Actuators(ConfigModel):
    """The ``[actuators]`` section: ``elevator``, ``hinge_motor``, ``engine``."""

    elevator: ElevatorServo = ElevatorServo()
    hinge_motor: HingeMotor = HingeMotor()
    engine: Engine = Engine()
