"""FlightGear's native FDM protocol: the FGNetFDM packet, version 24 (FlightGear,
src/Network/net_fdm.hxx: 408 bytes, network (big-endian) byte order, sent over UDP to
``fgfs --fdm=null --native-fdm=socket,in,<hz>,<host>,<port>,udp``), so that FlightGear draws
the fuselage's position and attitude.

Fields filled (FlightGear's units): longitude, latitude (rad, geodetic), altitude (m above sea
level), agl (m, above the origin's ground elevation); phi, theta, psi, alpha, beta (rad, the
fuselage); phidot, thetadot, psidot: Euler angle rates (rad/s); vcas: calibrated airspeed
(kt); climb_rate, v_north, v_east, v_down (ft/s); v_wind_body_* (ft/s): the fuselage's
velocity relative to the air in body axes; A_X/Y/Z_pilot (ft/s^2): the specific force at the
payload point (body axes; -32.2 ft/s^2 in z at rest); one engine, running; no tanks, no
wheels; cur_time (unix s), visibility 20 km.

Surface positions (normalised, -1..1): elevator = delta_e / max abs(elevator limit);
left_aileron = delta_a / max abs(aileron limit), right_aileron = -left_aileron; rudder = delta_r /
max abs(rudder limit); and **the wing's incidence relative to the fuselage, the hinge angle
theta_w, in left_flap and right_flap: theta_w / max abs(theta_w limit)** (the aircraft's
``limits.theta_w_deg``, 25 deg for the reference aircraft; positive = wing leading edge up).
FlightGear shows them as /surface-positions/left-flap-pos-norm and right-flap-pos-norm.
"""

from __future__ import annotations

import math
import struct
import time

import numpy as np

from ..environment.atmosphere import isa

FG_NET_FDM_VERSION = 24
#: net_fdm.hxx (version 24), field by field: version, padding; longitude, latitude, altitude
#: (double); agl, phi, theta, psi, alpha, beta; phidot, thetadot, psidot, vcas, climb_rate,
#: v_north, v_east, v_down, v_wind_body_north, _east, _down; A_X_pilot, A_Y, A_Z; stall_warning,
#: slip_deg; num_engines, eng_state[4]; rpm, fuel_flow, fuel_px, egt, cht, mp_osi, tit,
#: oil_temp, oil_px [4 each]; num_tanks, fuel_quantity[4]; num_wheels, wow[3]; gear_pos,
#: gear_steer, gear_compression [3 each]; cur_time, warp, visibility; elevator,
#: elevator_trim_tab, left_flap, right_flap, left_aileron, right_aileron, rudder, nose_wheel,
#: speedbrake, spoilers.
FG_NET_FDM = struct.Struct(">II ddd ffffff fffffffffff fff ff I4I 36f I4f I3I 9f Iif 10f")
FT = 0.3048  # m per ft (exact)
KT = 1852.0 / 3600.0  # m/s per knot (exact)
#: Default origin of the NED frame: San Francisco International (FlightGear's default airport,
#: whose scenery the Debian package ships), deg.
DEFAULT_ORIGIN = (37.6189, -122.3750)
_WGS84_A, _WGS84_E2 = 6378137.0, 6.69437999014e-3  # semi-major axis m, e^2 (NIMA TR8350.2)
_SEA_LEVEL = isa(0.0)


def geodetic(north, east, altitude, lat0_deg, lon0_deg):
    """(latitude, longitude) in rad of a point ``north``, ``east`` m from the origin at
    altitude m: flat-earth from the WGS-84 radii of curvature at the origin, meridian R_M =
    a(1 - e^2)/(1 - e^2 sin^2 lat)^1.5 and prime vertical R_N = a/sqrt(1 - e^2 sin^2 lat)
    (Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed., sec. 1.6)."""
    lat0, lon0 = math.radians(lat0_deg), math.radians(lon0_deg)
    w = 1.0 - _WGS84_E2 * math.sin(lat0) ** 2
    r_m = _WGS84_A * (1.0 - _WGS84_E2) / w**1.5
    r_n = _WGS84_A / math.sqrt(w)
    return lat0 + north / (r_m + altitude), lon0 + east / ((r_n + altitude) * math.cos(lat0))


def calibrated_airspeed(tas, altitude):
    """Calibrated airspeed (m/s) of the true airspeed tas (m/s) at altitude (m, ISA): the
    impact pressure of isentropic subsonic flow q_c = p((1 + 0.2 M^2)^3.5 - 1) read by the
    sea-level calibration V_c = a0 sqrt(5((q_c/p0 + 1)^(2/7) - 1)) (Anderson, Introduction to
    Flight, 8th ed., sec. 4.11)."""
    _, _, p, a = isa(altitude)
    _, _, p0, a0 = _SEA_LEVEL
    qc = p * ((1.0 + 0.2 * (tas / a) ** 2) ** 3.5 - 1.0)
    return a0 * math.sqrt(5.0 * ((qc / p0 + 1.0) ** (2.0 / 7.0) - 1.0))


class FdmPacker:
    """FGNetFDM packets of the free wing's state. limits: the aircraft's ``limits`` (for the
    normalised surfaces); origin (lat, lon) deg of the NED frame; ground: the ground's
    elevation there (m) for agl."""

    def __init__(self, limits, origin=DEFAULT_ORIGIN, ground: float = 0.0):
        self.origin, self.ground = tuple(origin), float(ground)
        self.scale = {k: max(abs(a) for a in getattr(limits, k + "_deg")) for k in
                      ("elevator", "aileron", "rudder", "theta_w")}  # fmt: skip

    def pack(self, x, xdot, alpha, beta, airspeed, n_body, controls, air_body=None) -> bytes:
        """One packet: x, xdot (14,) state and derivative; alpha, beta (rad), airspeed (m/s) of
        the fuselage; n_body (3,) the payload's (n_x, n_y, n_z) in g (n_z up); controls: mapping
        with elevator, aileron, rudder (rad); air_body (3,) the air-relative velocity in body
        axes (m/s; default from airspeed, alpha and beta)."""
        alt = -x[2]
        lat, lon = geodetic(x[0], x[1], alt, *self.origin)
        if air_body is None:
            ca = math.cos(beta)
            air_body = (airspeed * ca * math.cos(alpha), airspeed * math.sin(beta),
                        airspeed * ca * math.sin(alpha))  # fmt: skip
        g0 = 9.80665
        accel = (n_body[0] * g0 / FT, n_body[1] * g0 / FT, -n_body[2] * g0 / FT)
        sc = self.scale
        de = math.degrees(controls.get("elevator", 0.0)) / sc["elevator"]
        da = math.degrees(controls.get("aileron", 0.0)) / sc["aileron"]
        dr = math.degrees(controls.get("rudder", 0.0)) / sc["rudder"]
        wing = math.degrees(x[6]) / sc["theta_w"]
        values = (
            FG_NET_FDM_VERSION, 0, lon, lat, alt, alt - self.ground,
            x[3], x[4], x[5], alpha, beta,
            xdot[3], xdot[4], xdot[5], calibrated_airspeed(airspeed, alt) / KT, -xdot[2] / FT,
            xdot[0] / FT, xdot[1] / FT, xdot[2] / FT,
            air_body[0] / FT, air_body[1] / FT, air_body[2] / FT,
            *accel, 0.0, 0.0,
            1, 2, 0, 0, 0, *([0.0] * 36),
            0, 0.0, 0.0, 0.0, 0.0,
            0, 0, 0, 0, *([0.0] * 9),
            int(time.time()) & 0xFFFFFFFF, 0, 20000.0,
            de, 0.0, wing, wing, da, -da, dr, 0.0, 0.0, 0.0,
        )  # fmt: skip
        return FG_NET_FDM.pack(*values)

    def pack_result_row(self, result, i: int, f: float = 0.0) -> bytes:
        """The packet of a :class:`freewing.SimulationResult` between samples i and i + 1 (f in
        [0, 1): linear interpolation; angles unwrapped)."""
        j = min(i + 1, len(result.time) - 1)

        def at(a):
            return a[i] + f * (a[j] - a[i])

        x = at(result.states)
        x[3:6] = result.states[i, 3:6] + f * _angle_step(result.states[j, 3:6] -
                                                          result.states[i, 3:6])  # fmt: skip
        out = result.outputs
        n = (at(out["n_x"]), at(out["n_y"]), at(out["n_z"]))
        controls = {k: at(result.controls[k]) for k in ("elevator", "aileron", "rudder")}
        return self.pack(x, at(result.state_derivatives), at(out["alpha"]), at(out["beta"]),
                         at(out["airspeed"]), n, controls)  # fmt: skip


def _angle_step(d):
    """Angle differences wrapped to (-pi, pi]."""
    return (np.asarray(d) + np.pi) % (2.0 * np.pi) - np.pi
