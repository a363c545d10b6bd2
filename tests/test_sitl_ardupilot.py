"""Issue 31: ``freewing sitl --ardupilot``, ArduPilot SITL's JSON physics backend, driven over
loopback by a test client that plays ArduPilot's side as its protocol document
(libraries/SITL/examples/JSON/readme.md) and its parser (SIM_JSON.cpp: keys found by substring,
the value right after '":', vectors read by sscanf "[%f, %f, %f]") specify."""

from __future__ import annotations

import re
import socket
import struct
import threading

import numpy as np
import pytest

import freewing as fw
from freewing.bridges.ardupilot import ArduPilotBackend
from freewing.bridges.channels import ChannelMap, default_channel_file, read_channel_file
from freewing.cli import main
from freewing.simulation import CONTROL_NAMES

RATE = 400
_F = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"
_VEC = {3: re.compile(r"\[\s*" + r",\s*".join([_F] * 3) + r"\]"),
        4: re.compile(r"\[\s*" + r",\s*".join([_F] * 4) + r"\]")}
#: (section, key, length) of what SITL reads (SIM_JSON.h keytable; 1 = a number)
KEYS = (("", "timestamp", 1), ("imu", "gyro", 3), ("imu", "accel_body", 3),
        ("", "position", 3), ("", "attitude", 3), ("", "quaternion", 4), ("", "velocity", 3),
        ("", "airspeed", 1), ("windvane", "direction", 1), ("windvane", "speed", 1))


def servo_packet(count, pwm, rate=RATE, magic=18458):
    """What SITL sends: uint16 magic, uint16 frame_rate, uint32 frame_count, uint16 pwm[16]."""
    pwm = list(pwm) + [0] * (16 - len(pwm))
    return struct.pack("<HHI16H", magic, rate, count, *pwm)


def parse_like_sitl(buffer: bytes) -> dict:
    """The last complete line of ``buffer`` read as SIM_JSON.cpp's parse_sensors does."""
    text = buffer.decode()
    assert text.startswith("\n") and text.endswith("\n"), "a line must be framed by newlines"
    line = text.strip("\n").split("\n")[-1]
    out = {}
    for section, key, n in KEYS:
        p = line.find(section) + len(section) + 1 if section else 1
        assert p >= 1 + len(section)
        p = line.find(key, p)
        assert p >= 0, f"{section}/{key} missing"
        p += len(key) + 2  # past the key's closing quote and the colon: the value begins here
        if n == 1:
            m = re.match(_F, line[p:])
            assert m, f"{key}: no number right after the colon"
            out[key] = float(m.group(1))
        else:
            m = _VEC[n].match(line[p:])
            assert m, f"{key}: not '[a, b, c]' right after the colon"
            out[key] = np.array([float(g) for g in m.groups()])
    return out


@pytest.fixture(scope="module")
def aircraft_and_trim():
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0)
    return ac, model, tr


@pytest.fixture
def backend(aircraft_and_trim):
    """A backend serving in a thread on a free loopback port; its log lines; stopped after."""
    ac, model, tr = aircraft_and_trim
    cmap = ChannelMap(default_channel_file(ac), [getattr(tr.inputs, n) for n in CONTROL_NAMES])
    lines = []
    be = ArduPilotBackend(fw.Stepper(model, tr), cmap, "127.0.0.1", 0, log=lines.append)
    stop = threading.Event()
    result = {}

    def run():
        try:
            result["stats"] = be.serve(stop=stop, poll=0.05)
        except Exception as exc:  # surfaced by the test
            result["error"] = exc

    th = threading.Thread(target=run, daemon=True)
    th.start()
    yield be, lines, result
    stop.set()
    th.join(timeout=5.0)
    assert not th.is_alive(), "the backend did not stop"
    be.close()


@pytest.fixture
def client(backend):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(5.0)
    yield lambda data: (s.sendto(data, ("127.0.0.1", backend[0].port)), s.recv(65536))[1], s
    s.close()


def test_trim_pwm_flies_level(backend, client, aircraft_and_trim):
    _, model, tr = aircraft_and_trim
    send, _ = client
    for k in range(800):  # 2 s at 400 Hz, every control channel at 1500 us
        got = parse_like_sitl(send(servo_packet(k, [1500] * 5)))
    assert got["timestamp"] == pytest.approx(800 / RATE)
    assert abs(got["attitude"][1] - tr.state[4]) < 1e-5 and np.all(np.abs(got["gyro"]) < 1e-5)
    assert got["position"][2] == pytest.approx(tr.state[2], abs=1e-3)  # level: height holds
    np.testing.assert_allclose(got["accel_body"], [0.0, 0.0, -model.g], atol=1e-4)
    np.testing.assert_allclose(got["velocity"], [100.0, 0.0, 0.0], atol=1e-4)
    assert got["airspeed"] == pytest.approx(100.0, abs=1e-4)
    assert got["speed"] == pytest.approx(100.0, abs=1e-4) and abs(got["direction"]) < 1e-6


def test_elevator_step_matches_simulate(backend, client, aircraft_and_trim):
    ac, model, tr = aircraft_and_trim
    send, _ = client
    cmap = backend[0].channels
    pwm = [1500] * 5
    pwm[1] = 1600  # SERVO2 = elevator, +100 us
    elevator = cmap.commands(pwm + [0] * 11, np.empty(5))[0]
    assert elevator == pytest.approx(tr.elevator + 0.2 * (np.radians(25.0) - tr.elevator))
    n = 400
    rows = [parse_like_sitl(send(servo_packet(k, pwm))) for k in range(n)]
    res = fw.simulate(model, tr.state, n / RATE, dt=1.0 / RATE, method="rk4",
                      inputs=fw.Inputs(elevator=elevator, thrust=tr.thrust,
                                       hinge_moment=tr.hinge_moment))  # fmt: skip
    ref = res.states[1:]
    got_att = np.array([r["attitude"] for r in rows])
    got_gyro = np.array([r["gyro"] for r in rows])
    got_pos = np.array([r["position"] for r in rows])
    np.testing.assert_allclose([r["timestamp"] for r in rows], res.time[1:], atol=1e-7)
    for got, want in ((got_att, ref[:, 3:6]), (got_gyro, ref[:, 10:13]), (got_pos, ref[:, 0:3])):
        scale = np.ptp(want, axis=0).max()
        assert np.max(np.abs(got - want)) < 1e-7 * max(scale, 1.0)  # the line's printed digits
    assert np.ptp(got_gyro[:, 1]) > 0.01  # the step did pitch the aircraft


def test_repeated_frame_and_restart(backend, client):
    send, _ = client
    a = send(servo_packet(0, [1500] * 5))
    b = send(servo_packet(1, [1500] * 5))
    assert send(servo_packet(1, [1500] * 5)) == b  # SITL's resend: answered again, no step
    for k in range(2, 10):
        send(servo_packet(k, [1500] * 5))
    again = parse_like_sitl(send(servo_packet(0, [1500] * 5)))  # SITL restarted
    assert again["timestamp"] == pytest.approx(parse_like_sitl(a)["timestamp"])
    assert any("restarted" in line for line in backend[1])


@pytest.mark.parametrize("bad, message", [
    (b"\x01\x02\x03", "wrong magic"),
    (struct.pack("<HHI", 18458, 400, 3), "malformed"),
    (servo_packet(3, [1500] * 5, magic=1234), "wrong magic 1234"),
    (servo_packet(3, [1500] * 5, rate=0), "frame rate 0"),
    (b"", "malformed"),
])  # fmt: skip
def test_bad_packets_are_reported_and_serving_goes_on(backend, client, bad, message):
    send, sock = client
    sock.sendto(bad, ("127.0.0.1", backend[0].port))
    got = parse_like_sitl(send(servo_packet(0, [1500] * 5)))  # still answering
    assert got["timestamp"] > 0.0
    assert any(message in line for line in backend[1]), backend[1]


def test_a_channel_beyond_the_packet_stops_cleanly(aircraft_and_trim, tmp_path):
    ac, model, tr = aircraft_and_trim
    f = tmp_path / "ch.toml"
    f.write_text("[hinge_moment]\nchannel = 20\nmin = -100.0\nmax = 100.0\n")
    cmap = ChannelMap(read_channel_file(f), [getattr(tr.inputs, n) for n in CONTROL_NAMES],
                      str(f))
    with ArduPilotBackend(fw.Stepper(model, tr), cmap, "127.0.0.1", 0) as be:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.sendto(servo_packet(0, [1500] * 5), ("127.0.0.1", be.port))
            with pytest.raises(fw.ConfigError, match="hinge_moment is on channel 20.*16"):
                be.serve(max_frames=1, idle_timeout=2.0, poll=0.05)


def test_idle_timeout_ends_serving(aircraft_and_trim):
    ac, model, tr = aircraft_and_trim
    cmap = ChannelMap(default_channel_file(ac), [getattr(tr.inputs, n) for n in CONTROL_NAMES])
    with ArduPilotBackend(fw.Stepper(model, tr), cmap, "127.0.0.1", 0) as be:
        stats = be.serve(idle_timeout=0.2, poll=0.05)
    assert stats.frames == 0


def test_channel_map_centre_and_ends(aircraft_and_trim):
    ac, _, tr = aircraft_and_trim
    trim = np.array([getattr(tr.inputs, n) for n in CONTROL_NAMES])
    cmap = ChannelMap(default_channel_file(ac), trim)
    out = np.empty(5)
    np.testing.assert_array_equal(cmap.commands([1500] * 16, out), trim)  # throttle included
    np.testing.assert_array_equal(cmap.commands([0] * 16, out), trim)  # not driven: centre
    ends = cmap.commands([2000] * 16, out).copy()
    np.testing.assert_allclose(ends, [np.radians(25.0), 3000.0, 1000.0, np.radians(20.0),
                                      np.radians(25.0)])  # fmt: skip
    np.testing.assert_allclose(cmap.commands([900] * 16, out)[1], 0.0)  # clipped to pwm_min
    cmd = trim + np.array([0.01, -30.0, 12.0, -0.02, 0.03])
    pwm = np.zeros(16)
    pwm[[1, 2, 4, 0, 3]] = cmap.pwm_of(cmd)
    np.testing.assert_allclose(cmap.commands(pwm, out), cmd, rtol=1e-12)


def test_reversed_channel_mirrors_about_trim(aircraft_and_trim, tmp_path):
    _, _, tr = aircraft_and_trim
    f = tmp_path / "ch.toml"
    f.write_text("[elevator]\nchannel = 2\nmin_deg = -10.0\nmax_deg = 10.0\ncenter_deg = 0.0\n"
                 "reversed = true\n")
    cmap = ChannelMap(read_channel_file(f), np.zeros(5), str(f))
    pwm = [0, 1750] + [0] * 14
    assert cmap.commands(pwm, np.empty(5))[0] == pytest.approx(np.radians(-5.0))


@pytest.mark.parametrize("text, message", [
    ("[flap]\nchannel = 6\nmin_deg = 0.0\nmax_deg = 30.0\n", "unknown control 'flap'"),
    ("[elevator]\nchannel = 40\nmin_deg = -10.0\nmax_deg = 10.0\n", "elevator.channel"),
    ("[thrust]\nchannel = 3\nmin = 0.0\nmax = 100.0\npwm_trim = 900\n", "pwm_min < pwm_trim"),
    ("[thrust]\nchannel = 3\nmin = 0.0\nmax = 100.0\ncenter = 500.0\n", "outside its range"),
])  # fmt: skip
def test_bad_channel_files(tmp_path, text, message, capsys):
    f = tmp_path / "ch.toml"
    f.write_text(text)
    assert main(["sitl", "--ardupilot", "--channels", str(f), "--port", "0", "--idle",
                 "0.1"]) == 2  # fmt: skip
    assert message in capsys.readouterr().err


def test_sitl_needs_its_protocol(capsys):
    assert main(["sitl"]) == 2
    assert "--ardupilot" in capsys.readouterr().err
