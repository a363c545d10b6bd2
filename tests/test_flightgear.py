"""Issue 31: ``freewing fgfs`` streams FGNetFDM version 24 packets; they are decoded by
pymavlink's fgFDM (an independent implementation of the packet) and checked field by field
against the run: angles, units, byte order. Also the replay clock and the result files of
``simulate --out`` / ``mission --out``."""

from __future__ import annotations

import math
import socket
import struct

import numpy as np
import pytest
from pymavlink.fgFDM import fgFDM

import freewing as fw
from freewing.bridges.replay import paced, read_result
from freewing.cli import main

FT, KT = 0.3048, 1852.0 / 3600.0


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """A 3 s run with a roll, a pitch and a wing motion, written as ``simulate --out`` does."""
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0)
    x0 = tr.state.copy()
    x0[5] = 0.4  # heading 23 deg: north and east both move
    inputs = fw.Inputs(elevator=tr.elevator - 0.02, thrust=tr.thrust,
                       hinge_moment=tr.hinge_moment + 30.0, aileron=0.05)
    res = fw.simulate(model, x0, 3.0, dt=0.01, inputs=inputs)
    path = tmp_path_factory.mktemp("fg") / "run.parquet"
    res.to_parquet(path)
    return path, res


def _receive_all(sock):
    sock.setblocking(False)
    packets = []
    while True:
        try:
            packets.append(sock.recv(65536))
        except BlockingIOError:
            return packets


def test_packets_decode_field_by_field(run_file):
    path, res = run_file
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as rx:
        rx.bind(("127.0.0.1", 0))
        rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        port = rx.getsockname()[1]
        assert main(["fgfs", str(path), "--port", str(port), "--speed", "30", "--rate",
                     "100"]) == 0  # fmt: skip
        packets = _receive_all(rx)
    assert len(packets) == math.ceil(3.0 * 100 / 30) + 1
    assert all(len(p) == 408 for p in packets)
    assert struct.unpack(">I", packets[0][:4])[0] == 24  # network byte order, version 24
    fdm = fgFDM()
    fdm.parse(packets[-1])  # the last frame is the last sample
    x, xd = res.states[-1], res.state_derivatives[-1]
    assert fdm.get("version") == 24
    for name, i in (("phi", 3), ("theta", 4), ("psi", 5)):
        assert fdm.get(name) == pytest.approx(x[i], abs=1e-6)  # rad
        assert fdm.get(name, units="degrees") == pytest.approx(math.degrees(x[i]), abs=1e-4)
    for name, i in (("phidot", 3), ("thetadot", 4), ("psidot", 5)):
        assert fdm.get(name) == pytest.approx(xd[i], abs=1e-6)  # Euler angle rates, rad/s
    assert fdm.get("altitude", units="meters") == pytest.approx(-x[2], abs=1e-6)
    assert fdm.get("climb_rate", units="mps") == pytest.approx(-xd[2], rel=1e-5, abs=1e-4)
    for name, i in (("v_north", 0), ("v_east", 1), ("v_down", 2)):
        assert fdm.get(name, units="mps") == pytest.approx(xd[i], rel=1e-6, abs=1e-4)
    assert fdm.get("alpha") == pytest.approx(res["alpha"][-1], abs=1e-7)
    assert fdm.get("beta") == pytest.approx(res["beta"][-1], abs=1e-7)
    # the payload's specific force, ft/s^2: n_z = 1 g up reads -32.17 ft/s^2 on z
    assert fdm.get("A_Z_pilot", units="mpss") == pytest.approx(-res["n_z"][-1] * 9.80665,
                                                               rel=1e-6)  # fmt: skip
    assert fdm.get("A_X_pilot", units="mpss") == pytest.approx(res["n_x"][-1] * 9.80665,
                                                               abs=1e-5)  # fmt: skip
    # position: against a spherical great-circle distance (an independent formula)
    lat, lon = fdm.get("latitude"), fdm.get("longitude")
    lat0, lon0 = math.radians(37.6189), math.radians(-122.375)
    d = 2 * 6371000.0 * math.asin(math.sqrt(math.sin((lat - lat0) / 2) ** 2 + math.cos(lat0)
                                            * math.cos(lat) * math.sin((lon - lon0) / 2) ** 2))
    assert d == pytest.approx(math.hypot(x[0], x[1]), rel=5e-3)
    assert math.atan2(x[1], x[0]) == pytest.approx(
        math.atan2((lon - lon0) * math.cos(lat0), lat - lat0), abs=5e-3)
    # vcas in knots (FlightGear's unit): below the true airspeed at 1500 m, about EAS
    rho, _, _, _ = fw.isa(-x[2])
    eas = res["airspeed"][-1] * math.sqrt(rho / fw.isa(0.0)[0])
    assert fdm.get("vcas") * KT == pytest.approx(eas, rel=0.01)
    # surfaces: the hinge angle in both flap fields, normalised by the 25 deg limit
    assert fdm.get("left_flap") == pytest.approx(x[6] / math.radians(25.0), abs=1e-6)
    assert fdm.get("right_flap") == fdm.get("left_flap")
    assert fdm.get("left_aileron") == pytest.approx(0.05 / math.radians(20.0), abs=1e-6)
    assert fdm.get("right_aileron") == pytest.approx(-fdm.get("left_aileron"))
    assert fdm.get("elevator") == pytest.approx(res["elevator"][-1] / math.radians(25.0),
                                                abs=1e-6)  # fmt: skip


def test_frames_in_between_are_interpolated(run_file):
    _, res = run_file
    from freewing.bridges.flightgear import FdmPacker

    packer = FdmPacker(fw.Aircraft.reference().limits)
    fdm = fgFDM()
    fdm.parse(packer.pack_result_row(res, 100, 0.5))
    assert fdm.get("theta") == pytest.approx(0.5 * (res["theta"][100] + res["theta"][101]),
                                             abs=1e-6)  # fmt: skip


def test_paced_walks_the_run_at_the_speed_asked():
    clock = [0.0]
    waits = []

    def sleep(s):
        waits.append(s)
        clock[0] += s

    frames = list(paced(np.linspace(0.0, 2.0, 201), speed=2.0, rate=10.0,
                        clock=lambda: clock[0], sleep=sleep))  # fmt: skip
    ts = [t for t, _, _ in frames]
    assert ts[0] == 0.0 and ts[-1] == 2.0 and len(frames) == 11  # 2 s at 2x: 1 s of wall time
    assert clock[0] == pytest.approx(1.0)
    for t, i, f in frames:
        assert t == pytest.approx((1 - f) * 0.01 * i + f * 0.01 * min(i + 1, 200))
    with pytest.raises(fw.ConfigError, match="speed"):
        next(paced([0.0, 1.0], speed=0.0))


def test_read_result_rejects_other_files(tmp_path):
    with pytest.raises(fw.ConfigError, match="no such results file"):
        read_result(tmp_path / "missing.parquet")
    bad = tmp_path / "x.parquet"
    bad.write_bytes(b"not parquet")
    with pytest.raises(fw.ConfigError, match="not a freewing time series"):
        read_result(bad)
    assert main(["fgfs", str(bad), "--port", "9"]) == 2


def test_mission_out_writes_a_replayable_series(tmp_path):
    assert main(["mission", "--out", str(tmp_path), "--no-figures"]) == 0
    assert not (tmp_path / "mission.parquet").exists()  # nothing without the figures' folder
    assert main(["mission", "--out", str(tmp_path)]) == 0
    res = read_result(tmp_path / "mission.parquet")
    mission = fw.fly_mission(fw.MissionSpec())
    np.testing.assert_array_equal(res.time, mission.time)
    np.testing.assert_array_equal(res.states, mission.states)
    np.testing.assert_array_equal(res["n_z"], mission["n_z"])
    assert res.method == "mission" and "injection" in res.end_message
