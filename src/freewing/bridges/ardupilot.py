"""ArduPilot SITL's JSON physics backend (ArduPilot, libraries/SITL/examples/JSON/readme.md and
libraries/SITL/SIM_JSON.cpp): the free wing as the physics of ``sim_vehicle.py --model
JSON:127.0.0.1``.

Protocol, as ArduPilot documents it:

- SITL sends binary servo packets over UDP to port 9002 (little-endian, packed):
  ``uint16 magic = 18458, uint16 frame_rate, uint32 frame_count, uint16 pwm[16]`` (40 bytes),
  or with SERVO_32_ENABLE = 1 magic 29569 and ``pwm[32]`` (72 bytes). frame_rate is the step
  SITL asks for (Hz); frame_count increments per frame and restarts when SITL restarts.
- The physics replies to the sender with one JSON object per line, preceded and terminated by
  "\\n": ``timestamp`` (s, physics time), ``imu: {gyro, accel_body}`` (rad/s and m/s^2, body
  axes; accel_body the specific force), ``position`` and ``velocity`` (NED, m and m/s),
  ``attitude`` (roll, pitch, yaw rad) and/or ``quaternion`` (w, x, y, z; used when both come),
  optionally ``airspeed`` (m/s) and ``windvane: {direction, speed}`` (apparent wind, rad
  clockwise from the nose, 0 = head-on; m/s).
- SIM_JSON.cpp's parser finds each key by substring and reads the value right after ``":``,
  vectors by ``sscanf("[%f, %f, %f]")``: so no space after a colon and ", " between vector
  elements (:data:`REPLY`).

Here: one physics step of :class:`freewing.Stepper` per servo packet, of dt = 1/frame_rate
(at most ``max_dt``); a repeated frame_count (SITL resends after 10 s without an answer) is
answered again without stepping; a frame_count that goes back (SITL restarted) resets the
aircraft to its start. A packet that is not a servo packet (wrong size, wrong magic, frame
rate 0) is reported and skipped: the backend keeps serving.
"""

from __future__ import annotations

import math
import socket
import struct
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import FreewingError
from ..simulation import stepper_kernel as sk
from ..simulation.stepper import Stepper, StepperError

MAGIC_16, MAGIC_32 = 18458, 29569
SERVO_16 = struct.Struct("<HHI16H")  # 40 bytes
SERVO_32 = struct.Struct("<HHI32H")  # 72 bytes
_HEADER = struct.Struct("<HHI")  # magic, frame_rate, frame_count
DEFAULT_HOST, DEFAULT_PORT = "127.0.0.1", 9002

#: The reply line: the fields SIM_JSON.cpp reads, in the layout its parser needs.
REPLY = ("\n{\"timestamp\":%.7f,\"imu\":{\"gyro\":[%.9g, %.9g, %.9g],"
         "\"accel_body\":[%.9g, %.9g, %.9g]},\"position\":[%.6f, %.6f, %.6f],"
         "\"velocity\":[%.9g, %.9g, %.9g],\"attitude\":[%.9g, %.9g, %.9g],"
         "\"quaternion\":[%.9g, %.9g, %.9g, %.9g],\"airspeed\":%.9g,"
         "\"windvane\":{\"direction\":%.9g,\"speed\":%.9g}}\n")  # fmt: skip


class PacketError(FreewingError):
    """A datagram that is not a valid servo packet (the message says why)."""


@dataclass(frozen=True)
class ServoPacket:
    """One decoded servo packet: frame_rate (Hz), frame_count, pwm (16 or 32 values, us; a
    read-only uint16 array over the datagram)."""

    frame_rate: int
    frame_count: int
    pwm: np.ndarray


def decode_servo_packet(data: bytes) -> ServoPacket:
    """The :class:`ServoPacket` of a datagram; :class:`PacketError` for a wrong size, a wrong
    magic or a frame rate of 0."""
    if len(data) < 2:
        raise PacketError(f"malformed servo packet: {len(data)} bytes (expected 40 or 72)")
    magic = int.from_bytes(data[:2], "little")
    layout = {MAGIC_16: SERVO_16, MAGIC_32: SERVO_32}.get(magic)
    if layout is None:
        raise PacketError(f"wrong magic {magic} (expected {MAGIC_16} for 16 channels or "
                          f"{MAGIC_32} for 32)")  # fmt: skip
    if len(data) != layout.size:
        raise PacketError(f"malformed servo packet: magic {magic} with {len(data)} bytes "
                          f"(expected {layout.size})")  # fmt: skip
    _, rate, count = _HEADER.unpack_from(data)
    if rate == 0:
        raise PacketError(f"frame rate 0 in frame {count} (SIM_RATE_HZ must be > 0)")
    return ServoPacket(rate, count, np.frombuffer(data, "<u2", offset=_HEADER.size))


def encode_servo_packet(frame_rate: int, frame_count: int, pwm) -> bytes:
    """A servo packet as SITL sends it (16 channels, or 32 if len(pwm) == 32)."""
    pwm = list(pwm)
    if len(pwm) == 32:
        return SERVO_32.pack(MAGIC_32, frame_rate, frame_count, *pwm)
    return SERVO_16.pack(MAGIC_16, frame_rate, frame_count, *(pwm + [0] * (16 - len(pwm))))


def reply_line(sample) -> bytes:
    """The JSON line (:data:`REPLY`) of a :class:`freewing.simulation.stepper.StepSample`."""
    v = sample.vector
    ua, va = v[sk.AIR_BODY], v[sk.AIR_BODY + 1]
    s, r, a, q = sk.STATE, sk.RATES, sk.ACCEL, sk.QUATERNION
    return (REPLY % (v[sk.TIME], v[s + 10], v[s + 11], v[s + 12], v[a], v[a + 1], v[a + 2],
                     v[s], v[s + 1], v[s + 2], v[r], v[r + 1], v[r + 2], v[s + 3], v[s + 4],
                     v[s + 5], v[q], v[q + 1], v[q + 2], v[q + 3], v[sk.AIRSPEED_I],
                     math.atan2(va, ua), math.hypot(ua, va))).encode()  # fmt: skip


@dataclass
class BackendStats:
    """What a :meth:`ArduPilotBackend.serve` run did: frames answered, physics steps,
    duplicates answered again, resets, bad packets by message, wall time (s)."""

    frames: int = 0
    steps: int = 0
    duplicates: int = 0
    resets: int = 0
    lost: int = 0
    bad: dict = field(default_factory=dict)
    wall: float = 0.0
    ended: str | None = None

    @property
    def steps_per_second(self) -> float:
        return self.steps / self.wall if self.wall > 0.0 else 0.0


class ArduPilotBackend:
    """The JSON physics backend on UDP ``host:port`` (default 127.0.0.1:9002; port 0 = any
    free port, see :attr:`port`). stepper: the :class:`freewing.Stepper` flown (its start is
    where a reset goes); channels: a :class:`freewing.bridges.channels.ChannelMap`; max_dt: the
    longest step (s) whatever frame_rate asks; log: a callable taking one line (messages on bad
    packets, resets, the end of the flight)."""

    def __init__(self, stepper: Stepper, channels, host: str = DEFAULT_HOST,
                 port: int = DEFAULT_PORT, max_dt: float = 0.05, log=None):
        self.stepper, self.channels, self.max_dt = stepper, channels, float(max_dt)
        self.log = log or (lambda line: None)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self.sock.bind((host, int(port)))
        except OSError as exc:
            self.sock.close()
            raise FreewingError(f"sitl: cannot listen on {host}:{port}: {exc.strerror}") from exc
        self.host, self.port = self.sock.getsockname()[:2]
        self._cmd = np.empty(5)
        self._last_count = None
        self._last_reply = None
        self._frozen = None  # the last sample once the flight cannot go on
        self._width_checked = set()

    def close(self) -> None:
        self.sock.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def serve(self, *, max_frames: int | None = None, idle_timeout: float | None = None,
              stop=None, poll: float = 0.2) -> BackendStats:
        """Answer servo packets until ``max_frames`` frames were answered, no packet came for
        ``idle_timeout`` s (None: wait for ever), or ``stop`` (a threading.Event) is set;
        checked every ``poll`` s, so it never hangs. Returns the :class:`BackendStats`. A channel
        file that reads a channel the packets do not carry raises ConfigError (nothing else
        stops it)."""
        stats = BackendStats()
        self.sock.settimeout(poll)
        t0 = last_packet = time.perf_counter()
        try:
            while max_frames is None or stats.frames < max_frames:
                if stop is not None and stop.is_set():
                    break
                try:
                    data, addr = self.sock.recvfrom(4096)
                except TimeoutError:
                    idle = time.perf_counter() - last_packet
                    if idle_timeout is not None and idle > idle_timeout:
                        break
                    continue
                last_packet = time.perf_counter()
                try:
                    pkt = decode_servo_packet(data)
                except PacketError as exc:
                    self._bad(stats, str(exc))
                    continue
                self.sock.sendto(self._answer(pkt, stats), addr)
                stats.frames += 1
        finally:
            stats.wall = time.perf_counter() - t0
        return stats

    def _answer(self, pkt: ServoPacket, stats: BackendStats) -> bytes:
        """The reply to one packet: a step, or the last reply again for a repeated frame."""
        last = self._last_count
        if last is not None and pkt.frame_count == last and self._last_reply is not None:
            stats.duplicates += 1
            return self._last_reply
        if last is not None and pkt.frame_count < last:
            stats.resets += 1
            self.log(f"frame count went back ({last} -> {pkt.frame_count}): SITL restarted, "
                     f"the aircraft is back at its start")  # fmt: skip
            self.stepper.reset()
            self._frozen = None
        elif last is not None and pkt.frame_count > last + 1:
            stats.lost += pkt.frame_count - last - 1
        self._last_count = pkt.frame_count
        n = len(pkt.pwm)
        if n not in self._width_checked:
            self.channels.check_width(n)
            self._width_checked.add(n)
        dt = min(1.0 / pkt.frame_rate, self.max_dt)
        if self._frozen is None:
            try:
                sample = self.stepper.step(dt, self.channels.commands(pkt.pwm, self._cmd))
                stats.steps += 1
            except StepperError as exc:
                stats.ended = str(exc)
                self.log(f"{exc}: the replies hold this state until SITL restarts")
                self._frozen = self.stepper.sample()
        if self._frozen is not None:  # time goes on so that SITL does not stall; state held
            self._frozen.vector[0] += dt
            sample = self._frozen
        self._last_reply = reply_line(sample)
        return self._last_reply

    def _bad(self, stats: BackendStats, message: str) -> None:
        """Count a bad packet; log the first of each kind, then every 1000th."""
        kind = message.split(" in frame")[0]
        n = stats.bad.get(kind, 0) + 1
        stats.bad[kind] = n
        if n == 1 or n % 1000 == 0:
            self.log(f"ignored packet: {message}" + (f" ({n} so far)" if n > 1 else ""))
