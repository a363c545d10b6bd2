"""The generalized plant of gust-rejection design: the linearized free-wing aircraft about a
trim with its actuators, the Dryden turbulence seen at the air-data probe, at the wing and at
the tail (frozen field: pure delays, Pade approximated), its sensors with their noise, as one
python-control ``StateSpace`` with named signals (issue 26)::

    disturbances (unit white noise) --> +-----------------+ --> performance outputs z
    controls (commands, section 3)  --> |  P  (this file) | --> measurements y (section 3)
                                        +-----------------+

Disturbances: ``gust_u``, ``gust_w`` drive the Dryden shaping filters (intensity W = 1, the
convention of :mod:`freewing.environment.turbulence`); ``noise_<measurement>`` unit white
noise scaled to each sensor's noise (:func:`noise_intensity`). Controls: ``elevator`` (rad),
``hinge_moment`` (N m), ``thrust`` (N), deviations from trim. Measurements: ``n_x``, ``n_z``
(g, accelerometer), ``q`` (gyro), ``theta`` (INS), ``alpha`` (vane), ``airspeed`` (pitot),
``theta_w``, ``s`` (hinge encoder), ``w_gust_probe`` (the vertical gust at the probe, with
preview). Performance: ``payload_n_x``, ``payload_n_z`` (g at the model's payload point),
``gamma`` (rad; the flight path, which n does not see), ``<actuator>_position`` and
``<actuator>_rate``, and ``<control>_command`` (the command itself, for the control weight).

The longitudinal motion only: in symmetric flight of a symmetric aircraft the u and w gusts
and the three controls do not excite the lateral states to first order (their block of the
linearization is zero), so the lateral states (v, p, r, phi) and the neutral position and
heading states are dropped (:func:`freewing.analysis.linearize.subsystem`); aerodynamic lag
states of an unsteady model are kept, all but the fin's (``model.state_names``).

Two settings. ``actuators="paper", sensors="exact"``: the paper's idealisations (controls
reach the airframe at once, measurements exact, thrust frozen): closed with the paper's PI
loops (which carry their own 5 ms servo and 20 ms n_z filter) it is the "free+alpha+nz"
configuration of ``freewing variance``. ``"aircraft"``: the aircraft file's
``[actuators]`` and ``[sensors]`` (second-order servos, engine lag, sensor lags and noise).

Delays (Taylor's frozen turbulence): the probe at x_p ahead of the wing's aerodynamic centre
sees the gust ``tau_p = (x_p - x_ac) / V`` before the wing, the tail ``tau_t = l_t / V``
after it (l_t the wing-to-tail arm of :func:`freewing.analysis.spectra.gust_models`). The
preview line and the tail line are cascades of Pade sections
(:func:`freewing.analysis.spectra.pade_delay`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control
import numpy as np

from ..aerodynamics.parameters import AERO_INDEX
from ..analysis.linearize import linearize, subsystem
from ..analysis.spectra import PADE_ORDER, PADE_SECTIONS, pade_delay
from ..analysis.trim import TrimResult
from ..control import with_wing_damping
from ..environment.turbulence import Dryden
from ..errors import ConfigError
from .network import Network, Signal

#: The states that do not take part in the longitudinal motion (lateral and neutral ones).
DROPPED_STATES = ("x", "y", "z", "psi", "v", "p", "r", "phi")
#: Commands of the longitudinal plant (INTERFACES.md section 3).
CONTROLS = ("elevator", "hinge_moment", "thrust")
#: Measurements of the longitudinal plant (INTERFACES.md section 3).
MEASUREMENTS = ("n_x", "n_z", "q", "theta", "alpha", "airspeed", "theta_w", "s",
                "w_gust_probe")  # fmt: skip
ACTUATOR_SETTINGS = ("aircraft", "paper")
SENSOR_SETTINGS = ("aircraft", "exact")
_PLANT_OUTPUTS = ("n_x", "n_z", "q", "theta", "alpha", "airspeed", "theta_w", "s",
                  "alpha_inertial", "gamma")  # fmt: skip
_PLANT_INPUTS = ("elevator", "thrust", "hinge_moment", "u_gust", "w_gust", "u_gust_tail",
                 "w_gust_tail")  # fmt: skip


@dataclass(frozen=True)
class GeneralizedPlant:
    """system: StateSpace with inputs ``disturbances + controls`` and outputs ``performance
    + measurements`` (in these orders); trim: the design point; aircraft: its
    :class:`freewing.Aircraft`; the signal-name tuples;
    preview, tail_delay (s); settings: how it was built (actuators, sensors, aero_model,
    damping_factor, thrust); turbulence: the Dryden field of the gusts."""

    system: control.StateSpace
    disturbances: tuple[str, ...]
    controls: tuple[str, ...]
    performance: tuple[str, ...]
    measurements: tuple[str, ...]
    trim: TrimResult
    aircraft: object
    preview: float
    tail_delay: float
    turbulence: Dryden
    settings: dict = field(default_factory=dict)

    def select(self, performance=None, measurements=None, disturbances=None, controls=None
               ) -> control.StateSpace:
        """The plant restricted to the named signals (None = all), inputs ordered
        disturbances then controls, outputs performance then measurements: the partition of
        ``control.h2syn`` / ``hinfsyn`` (nmeas = len(measurements), ncon = len(controls))."""
        w = list(self.disturbances if disturbances is None else disturbances)
        u = list(self.controls if controls is None else controls)
        z = list(self.performance if performance is None else performance)
        y = list(self.measurements if measurements is None else measurements)
        return self.system[z + y, w + u]

    def open_loop(self, measurements=None, controls=None) -> control.StateSpace:
        """Controls -> measurements (what a controller closes a loop around)."""
        y = list(self.measurements if measurements is None else measurements)
        u = list(self.controls if controls is None else controls)
        return self.system[y, u]


def noise_intensity(aircraft, measurement: str, airspeed: float) -> float:
    """Two-sided intensity q of the white noise added to ``measurement`` (its unit^2 s), so
    E[n(t) n(t + tau)] = q delta(tau). A one-sided density N (unit/sqrt(Hz)) gives q = N^2/2
    (Papoulis ch. 9); an RMS sigma behind a first-order lag of time constant tau gives
    q = 2 tau sigma^2 (the lag's output variance is q / (2 tau)). The probe's gust is
    V (alpha_vane - alpha_inertial): the vane's noise times V."""
    s = aircraft.sensors
    table = {
        "n_x": s.accelerometer.noise_density_g_rt_hz**2 / 2.0,
        "n_z": s.accelerometer.noise_density_g_rt_hz**2 / 2.0,
        "q": s.gyro.noise_density_rad_s_rt_hz**2 / 2.0,
        "theta": 2.0 * s.ins.attitude_noise_rad**2 / s.ins.bandwidth_rad_s,
        "alpha": 2.0 * s.air_data.time_constant_s * s.air_data.alpha_noise_rad**2,
        "airspeed": 2.0 * s.pitot.time_constant_s * s.pitot.noise_m_s**2,
        "theta_w": 2.0 * (s.hinge_encoder.resolution_rad / math.sqrt(12.0))**2
        / s.hinge_encoder.bandwidth_rad_s,
        "s": s.hinge_encoder.rate_noise_density_rad_s_rt_hz**2 / 2.0,
        "w_gust_probe": 2.0 * s.air_data.time_constant_s
        * (airspeed * s.air_data.alpha_noise_rad)**2,
    }
    return table[measurement]


def sensor_bandwidth(aircraft, measurement: str) -> float:
    """The first-order lag [rad/s] of ``measurement``'s sensor."""
    s = aircraft.sensors
    vane = 1.0 / s.air_data.time_constant_s
    return {"n_x": s.accelerometer.bandwidth_rad_s, "n_z": s.accelerometer.bandwidth_rad_s,
            "q": s.gyro.bandwidth_rad_s, "theta": s.ins.bandwidth_rad_s, "alpha": vane,
            "airspeed": 1.0 / s.pitot.time_constant_s,
            "theta_w": s.hinge_encoder.bandwidth_rad_s, "s": s.hinge_encoder.bandwidth_rad_s,
            "w_gust_probe": vane}[measurement]  # fmt: skip


def servo(bandwidth: float, damping: float, name: str) -> control.StateSpace:
    """w^2/(s^2 + 2 zeta w s + w^2): input the command, outputs position and rate
    (states position, rate)."""
    w = bandwidth
    return control.ss([[0.0, 1.0], [-w * w, -2.0 * damping * w]], [[0.0], [w * w]],
                      np.eye(2), np.zeros((2, 1)), states=["position", "rate"],
                      inputs=["command"], outputs=["position", "rate"], name=name)  # fmt: skip


def first_order(tau: float, name: str) -> control.StateSpace:
    """1/(tau s + 1): outputs position and rate (rate = (command - position)/tau)."""
    return control.ss([[-1.0 / tau]], [[1.0 / tau]], [[1.0], [-1.0 / tau]], [[0.0], [1.0 / tau]],
                      states=["position"], inputs=["command"], outputs=["position", "rate"],
                      name=name)  # fmt: skip


def _longitudinal(lin: control.StateSpace) -> control.StateSpace:
    states = [s for s in lin.state_labels if s not in DROPPED_STATES and not
              s.startswith("lag_fin")]
    return subsystem(lin, states, _PLANT_INPUTS, _PLANT_OUTPUTS)


def generalized_plant(
    model,
    trim: TrimResult,
    *,
    turbulence: Dryden | None = None,
    actuators: str = "aircraft",
    sensors: str = "aircraft",
    thrust: bool | None = None,
    preview: bool | None = None,
    damping_factor: float = 20.0,
    pade: tuple[int, int] = (PADE_ORDER, PADE_SECTIONS),
) -> GeneralizedPlant:
    """The generalized plant about ``trim`` of ``model`` (module docstring).

    turbulence: the Dryden field (None: L = 300 m, sigma = 1 m/s isotropic at the trim
    airspeed, the paper's); actuators: "aircraft" | "paper"; sensors: "aircraft" | "exact";
    thrust: the engine is a control (None: yes unless actuators="paper", which freezes it as
    the paper's gust analysis does); preview: the probe measures ``w_gust_probe`` ahead of
    the wing (None: with aircraft sensors); damping_factor: the extra hinge damping of the
    paper (x aerodynamic, sec. IV.B; 20 as in ``freewing variance`` and missions); pade:
    (order, sections) of each delay line.
    """
    if actuators not in ACTUATOR_SETTINGS:
        raise ConfigError(f"generalized_plant: actuators = {actuators!r}: expected one of "
                          f"{', '.join(ACTUATOR_SETTINGS)}")
    if sensors not in SENSOR_SETTINGS:
        raise ConfigError(f"generalized_plant: sensors = {sensors!r}: expected one of "
                          f"{', '.join(SENSOR_SETTINGS)}")
    ac = model.aircraft
    thrust = actuators != "paper" if thrust is None else bool(thrust)
    preview = sensors == "aircraft" if preview is None else bool(preview)
    V = float(trim.airspeed)
    damped = with_wing_damping(model, damping_factor, trim.state, trim.inputs)
    lin = _longitudinal(linearize(damped, trim))
    acc = ac.sensors.accelerometer.position
    lin_acc = lin if np.allclose(acc, damped.payload) else _longitudinal(
        linearize(damped.variant(payload=acc), trim))
    turb = turbulence or Dryden(length_scale=300.0, sigma=1.0, airspeed=V)
    tail_delay = float(damped.arrays.ap[AERO_INDEX["downwash_arm"]] / V)
    x_ac = ac.hinge.position[0] + (ac.wing.ac[0] if ac.wing is not None else 0.0)
    x_probe = ac.sensors.air_data.position[0]
    tau_p = max(x_probe - x_ac, 0.0) / V if preview else 0.0

    controls = [c for c in CONTROLS if thrust or c != "thrust"]
    meas = [m for m in MEASUREMENTS if preview or m != "w_gust_probe"]
    if actuators == "paper":
        meas.append("alpha_inertial")  # the paper's alpha loop reads the inertial alpha
    noisy = [m for m in meas if sensors == "aircraft" and noise_intensity(ac, m, V) > 0.0]
    disturbances = ["gust_u", "gust_w"] + [f"noise_{m}" for m in noisy]
    net = Network(disturbances + controls)

    # turbulence: the u gust at the wing; the w gust at the probe, then the wing
    (g_u,) = net.block(turb.shaping_filter("u"), [net.input("gust_u")], "dryden_")
    (g_probe,) = net.block(turb.shaping_filter("w"), [net.input("gust_w")], "dryden_")
    order, sections = pade
    g_w = g_probe
    if tau_p > 0.0:
        (g_w,) = net.block(pade_delay(tau_p, order, sections), [g_probe], "preview_")
    (t_u,) = net.block(pade_delay(tail_delay, order, sections), [g_u], "tail_u_")
    (t_w,) = net.block(pade_delay(tail_delay, order, sections), [g_w], "tail_w_")

    # actuators
    perf: dict[str, Signal] = {}
    applied = {}
    for c in CONTROLS:
        if c not in controls:
            applied[c] = net.zero()
            continue
        cmd = net.input(c)
        if actuators == "paper":
            applied[c] = cmd
            perf[f"{c}_position"] = cmd
            continue
        a = ac.actuators
        if c == "elevator":
            act = servo(a.elevator.bandwidth_rad_s, a.elevator.damping, c)
        elif c == "hinge_moment":
            act = servo(a.hinge_motor.bandwidth_rad_s, a.hinge_motor.damping, c)
        else:
            act = first_order(a.engine.time_constant_s, c)
        pos, rate = net.block(act, [cmd], f"{c}_")
        applied[c] = pos
        perf[f"{c}_position"], perf[f"{c}_rate"] = pos, rate

    # the airframe
    u_plant = {"elevator": applied["elevator"], "thrust": applied["thrust"],
               "hinge_moment": applied["hinge_moment"], "u_gust": g_u, "w_gust": g_w,
               "u_gust_tail": t_u - g_u, "w_gust_tail": t_w - g_w}
    out = dict(zip(_PLANT_OUTPUTS, net.block(lin, [u_plant[k] for k in _PLANT_INPUTS],
                                             ""), strict=True))  # fmt: skip
    if lin_acc is not lin:
        # the accelerometer shares the airframe's states and inputs: its rows of C and D
        cols = [net.states.index(s) for s in lin.state_labels]
        for k in ("n_x", "n_z"):
            i = lin_acc.output_labels.index(k)
            c = np.zeros(net.nstates)
            c[cols] = lin_acc.C[i]
            sig = Signal(net, c, np.zeros(len(net.inputs)))
            for name in _PLANT_INPUTS:
                sig = sig + u_plant[name] * lin_acc.D[i, lin_acc.input_labels.index(name)]
            out[f"acc_{k}"] = sig
    true = {"n_x": out.get("acc_n_x", out["n_x"]), "n_z": out.get("acc_n_z", out["n_z"]),
            "q": out["q"], "theta": out["theta"], "airspeed": out["airspeed"],
            "theta_w": out["theta_w"], "s": out["s"], "alpha_inertial": out["alpha_inertial"],
            "w_gust_probe": g_probe}
    # the vane at x_p sees the probe's gust and the pitch rate's upwash -q x_p / V
    d_alpha_w = lin.D[lin.output_labels.index("alpha"), lin.input_labels.index("w_gust")]
    true["alpha"] = out["alpha"] + (g_probe - g_w) * d_alpha_w - out["q"] * (x_probe / V)

    perf = {"payload_n_x": out["n_x"], "payload_n_z": out["n_z"], "gamma": out["gamma"],
            **perf, **{f"{c}_command": net.input(c) for c in controls}}
    measured = {}
    for m in meas:
        y = true[m]
        if sensors == "aircraft" and m != "alpha_inertial":
            w = sensor_bandwidth(ac, m)
            (y,) = net.block(control.ss([[-w]], [[w]], [[1.0]], [[0.0]], states=[m]), [y],
                             "sensor_")
        if m in noisy:
            y = y + net.input(f"noise_{m}") * math.sqrt(noise_intensity(ac, m, V))
        measured[m] = y
    sys = net.system({**perf, **measured}, name="generalized_plant")
    settings = {"actuators": actuators, "sensors": sensors, "thrust": thrust,
                "aero_model": getattr(model, "aero_model", "quasi-steady"),
                "damping_factor": damping_factor, "pade": list(pade)}
    return GeneralizedPlant(sys, tuple(disturbances), tuple(controls), tuple(perf),
                            tuple(measured), trim, ac, tau_p, tail_delay, turb, settings)
