"""Sensors of the aircraft as data: accelerometer, gyro, INS attitude, air-data vanes (the
gust-preview probe), pitot and the hinge encoder (used by control design and everything beyond
the paper; the reproduction measures exactly).

A sensor is white noise of the given density (or RMS over its bandwidth) behind a first-order
lag of its bandwidth. Noise densities are one-sided amplitude spectral densities, the unit of
data sheets (``g/sqrt(Hz)``, ``rad/s/sqrt(Hz)``): a white noise of one-sided density ``N``
has the two-sided intensity ``N^2 / 2`` per Hz, i.e. covariance ``N^2 / 2 * delta(t)``
(Papoulis, *Probability, Random Variables and Stochastic Processes*, ch. 9). Positions are
in fuselage axes from the fuselage cg [m]. Defaults and their sources: docs/control.md,
"Actuators and sensors".
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field

from .base import ConfigModel, Real, Vec3

Positive = Annotated[Real, Field(gt=0.0)]
NonNegative = Annotated[Real, Field(ge=0.0)]


class Accelerometer(ConfigModel):
    """position [m]: where n_x, n_y, n_z are measured (the payload; default the fuselage cg,
    the payload point of the paper); noise_density_g_rt_hz [g/sqrt(Hz)] (1e-4: a navigation-
    grade MEMS accelerometer, e.g. 25-80 ug/sqrt(Hz) for ADXL355-class parts, rounded up);
    bandwidth_rad_s: anti-alias lag [rad/s] (2 pi 100 Hz)."""

    position: Vec3 = (0.0, 0.0, 0.0)
    noise_density_g_rt_hz: NonNegative = 1e-4
    bandwidth_rad_s: Positive = 2.0 * math.pi * 100.0


class Gyro(ConfigModel):
    """noise_density_rad_s_rt_hz [rad/s/sqrt(Hz)] (1.7e-4 = 0.01 deg/s/sqrt(Hz), a tactical-
    grade MEMS rate gyro such as ADIS16488-class parts); bandwidth_rad_s (2 pi 100 Hz)."""

    noise_density_rad_s_rt_hz: NonNegative = 1.7e-4
    bandwidth_rad_s: Positive = 2.0 * math.pi * 100.0


class AirData(ConfigModel):
    """The alpha/beta vanes on a nose boom, ahead of the wing: they also see the vertical gust
    before the wing does (preview). position [m] (2.5 m ahead of the cg: a 0.5 m boom on the
    ~4.2 m body); alpha_noise_rad, beta_noise_rad: RMS noise [rad] over the vane's bandwidth
    (1.7e-3 = 0.1 deg: vane resolution and boom vibration); time_constant_s: vane lag [s]
    (0.02: a light vane of ~8 Hz natural frequency, well damped)."""

    position: Vec3 = (2.5, 0.0, 0.0)
    alpha_noise_rad: NonNegative = 1.7e-3
    beta_noise_rad: NonNegative = 1.7e-3
    time_constant_s: Positive = 0.02


class Pitot(ConfigModel):
    """noise_m_s: RMS airspeed noise [m/s] (0.2 at 150 m/s: pressure-transducer noise);
    time_constant_s: pneumatic lag [s] (0.1: tubing of ~1 m)."""

    noise_m_s: NonNegative = 0.2
    time_constant_s: Positive = 0.1


class Ins(ConfigModel):
    """The attitude of the inertial navigation system: attitude_noise_rad, RMS [rad] (8.7e-4 =
    0.05 deg, a GNSS-aided tactical INS); bandwidth_rad_s (2 pi 50 Hz, its output rate)."""

    attitude_noise_rad: NonNegative = 8.7e-4
    bandwidth_rad_s: Positive = 2.0 * math.pi * 50.0


class HingeEncoder(ConfigModel):
    """The wing's hinge angle theta_w and its rate s: resolution_rad, one count [rad] (14-bit
    absolute encoder, 2 pi / 2^14; quantisation noise RMS = count / sqrt(12));
    rate_noise_density_rad_s_rt_hz: noise of the differentiated rate [rad/s/sqrt(Hz)] (1e-3);
    bandwidth_rad_s (2 pi 100 Hz)."""

    resolution_rad: NonNegative = 2.0 * math.pi / 2**14
    rate_noise_density_rad_s_rt_hz: NonNegative = 1e-3
    bandwidth_rad_s: Positive = 2.0 * math.pi * 100.0


class Sensors(ConfigModel):
    """The ``[sensors]`` section: ``accelerometer``, ``gyro``, ``ins``, ``air_data``,
    ``pitot``, ``hinge_encoder``."""

    accelerometer: Accelerometer = Accelerometer()
    gyro: Gyro = Gyro()
    ins: Ins = Ins()
    air_data: AirData = AirData()
    pitot: Pitot = Pitot()
    hinge_encoder: HingeEncoder = HingeEncoder()
