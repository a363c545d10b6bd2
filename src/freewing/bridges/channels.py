"""The channel file of ``freewing sitl``: which autopilot servo channel drives which free-wing
control, with its PWM range, its control range and its reversal (TOML).

One table per control, each optional (a control without one is held at its centre)::

    [elevator]            # angles in degrees: min_deg, max_deg, center_deg
    channel = 2           # 1-based servo channel (SERVO2 of ArduPilot)
    pwm_min = 1000        # us; pwm_trim maps to the centre, pwm_min / pwm_max to the ends
    pwm_trim = 1500
    pwm_max = 2000
    min_deg = -25.0       # the control at pwm_min (after reversal)
    max_deg = 25.0        # ... at pwm_max
    center_deg = "trim"   # at pwm_trim: a number, or "trim" (the aircraft's trim value)
    reversed = false      # true: PWM mirrored about pwm_trim first

    [thrust]              # forces and moments in SI: min, max, center (N; N m for hinge_moment)

The map is piecewise linear: from the centre at pwm_trim to ``max`` at pwm_max and to ``min``
at pwm_min, the PWM clipped to [pwm_min, pwm_max]; so 1500 us always gives the centre exactly
and the default file (:func:`default_channel_map`) flies the trimmed level flight at neutral,
throttle included. A PWM of 0 (a channel the autopilot does not drive yet) holds the centre.
"""

from __future__ import annotations

import math
import tomllib
from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field, ValidationError, model_validator

from ..config.aircraft import _describe
from ..config.base import ConfigModel, Real
from ..errors import ConfigError
from ..simulation.result import CONTROL_NAMES
from ..simulation.stepper import command_limits
from ..validation import read_text_file

#: Controls whose file values are angles (degrees in the file, radians inside).
ANGLE_CONTROLS = ("elevator", "aileron", "rudder")
#: The ArduPlane servo channels of the default map (SERVO1 aileron, SERVO2 elevator, SERVO3
#: throttle, SERVO4 rudder: ArduPlane's defaults; SERVO5 the hinge motor).
DEFAULT_CHANNELS = {"aileron": 1, "elevator": 2, "thrust": 3, "rudder": 4, "hinge_moment": 5}
MAX_CHANNELS = 32

Center = Real | Literal["trim"]


class _Channel(ConfigModel):
    channel: int = Field(ge=1, le=MAX_CHANNELS)
    pwm_min: int = Field(default=1000, ge=1, le=3000)
    pwm_trim: int = Field(default=1500, ge=1, le=3000)
    pwm_max: int = Field(default=2000, ge=1, le=3000)
    reversed: bool = False

    @model_validator(mode="after")
    def _pwm_order(self):
        if not self.pwm_min < self.pwm_trim < self.pwm_max:
            raise ValueError(f"needs pwm_min < pwm_trim < pwm_max, got {self.pwm_min}, "
                             f"{self.pwm_trim}, {self.pwm_max}")  # fmt: skip
        return self


class AngleChannel(_Channel):
    """A deflection (degrees in the file)."""

    min_deg: Real
    max_deg: Real
    center_deg: Center = "trim"


class ForceChannel(_Channel):
    """Thrust (N) or hinge moment (N m)."""

    min: Real
    max: Real
    center: Center = "trim"


class ChannelFile(ConfigModel):
    """The whole file: one optional table per control (:data:`CONTROL_NAMES`)."""

    elevator: AngleChannel | None = None
    aileron: AngleChannel | None = None
    rudder: AngleChannel | None = None
    thrust: ForceChannel | None = None
    hinge_moment: ForceChannel | None = None


class ChannelMap:
    """PWM (us) -> the five commands (:data:`CONTROL_NAMES`, SI and radians), resolved against a
    trim's controls ``trim`` (5,): arrays over the mapped controls, for a fast :meth:`commands`.
    ``source`` names the file in messages."""

    def __init__(self, spec: ChannelFile, trim, source: str = "channel map"):
        self.spec, self.source = spec, source
        self.trim = np.asarray(trim, dtype=np.float64)
        rows = []
        for i, name in enumerate(CONTROL_NAMES):
            ch = getattr(spec, name)
            if ch is None:
                continue
            angle = name in ANGLE_CONTROLS
            k = math.radians(1.0) if angle else 1.0
            lo = (ch.min_deg if angle else ch.min) * k
            hi = (ch.max_deg if angle else ch.max) * k
            c = ch.center_deg if angle else ch.center
            center = self.trim[i] if c == "trim" else c * k
            if not min(lo, hi) <= center <= max(lo, hi):
                unit = "deg" if angle else ("N" if name == "thrust" else "N m")
                shown = math.degrees(center) if angle else center
                raise ConfigError(f"{source}: {name}: the centre {shown:.6g} {unit} lies outside "
                                  f"its range {lo / k:g} .. {hi / k:g} {unit}")  # fmt: skip
            rows.append((i, ch.channel - 1, ch.pwm_min, ch.pwm_trim, ch.pwm_max,
                         -1.0 if ch.reversed else 1.0, lo, center, hi))  # fmt: skip
        self.names = tuple(CONTROL_NAMES[r[0]] for r in rows)
        a = np.array(rows, dtype=np.float64).reshape(-1, 9)
        self._table = np.ascontiguousarray(a)
        (self._slot, self._chan, self._pmin, self._ptrim, self._pmax, self._sign, self._lo,
         self._center, self._hi) = a.T  # fmt: skip
        self._slot, self._chan = self._slot.astype(int), self._chan.astype(int)
        self.channels = {n: int(c) + 1 for n, c in zip(self.names, self._chan, strict=True)}

    @property
    def highest_channel(self) -> int:
        """The highest 1-based channel the map reads (0 if none)."""
        return int(self._chan.max()) + 1 if len(self._chan) else 0

    def check_width(self, n_channels: int) -> None:
        """ConfigError naming the control if a mapped channel is beyond a packet's n_channels."""
        for name, ch in self.channels.items():
            if ch > n_channels:
                raise ConfigError(f"{self.source}: {name} is on channel {ch}, but the servo "
                                  f"packets carry {n_channels} channels (ArduPilot: set "
                                  f"SERVO_32_ENABLE = 1 for 32)")  # fmt: skip

    def commands(self, pwm, out: np.ndarray) -> np.ndarray:
        """Fill ``out`` (5,) with the trim, then the mapped controls from ``pwm`` (the packet's
        channels, us; an array, or a sequence); returns out."""
        if not isinstance(pwm, np.ndarray):
            pwm = np.asarray(pwm, dtype=np.float64)
        _map_pwm(pwm, self._table, self.trim, out)
        return out

    def pwm_of(self, commands) -> np.ndarray:
        """The PWM (us, float) of each mapped control that gives ``commands`` (5,): the inverse
        of :meth:`commands` (for tests and for autopilot set-up)."""
        c = np.asarray(commands, dtype=np.float64)[self._slot]
        up = c >= self._center
        span = np.where(up, self._hi - self._center, self._center - self._lo)
        width = np.where(up, self._pmax - self._ptrim, self._ptrim - self._pmin)
        frac = np.divide(c - self._center, span, out=np.zeros_like(c), where=span != 0.0)
        return self._ptrim + self._sign * frac * width


@njit(cache=True)
def _map_pwm(pwm, table, trim, out):
    """out (5,) = trim, then for each row of table (slot, channel index, pwm_min, pwm_trim,
    pwm_max, sign, lo, centre, hi) the piecewise-linear map of the module docstring (compiled:
    one call per servo packet)."""
    for i in range(5):
        out[i] = trim[i]
    for r in range(table.shape[0]):
        slot, chan = int(table[r, 0]), int(table[r, 1])
        pmin, ptrim, pmax, sign = table[r, 2], table[r, 3], table[r, 4], table[r, 5]
        lo, center, hi = table[r, 6], table[r, 7], table[r, 8]
        p = float(pwm[chan])
        if p <= 0.0:  # not driven (yet): the centre
            out[slot] = center
            continue
        p = min(max(ptrim + sign * (p - ptrim), pmin), pmax)
        if p >= ptrim:
            out[slot] = center + (p - ptrim) / (pmax - ptrim) * (hi - center)
        else:
            out[slot] = center + (p - ptrim) / (ptrim - pmin) * (center - lo)


def default_channel_file(aircraft) -> ChannelFile:
    """The default map (:data:`DEFAULT_CHANNELS`): each control over the aircraft's limits
    (deflections, 0..max_thrust, +-hinge-moment limit), centred on the trim, 1000..2000 us."""
    lo, hi = command_limits(aircraft)
    tables = {}
    for i, name in enumerate(CONTROL_NAMES):
        base = {"channel": DEFAULT_CHANNELS[name]}
        if name in ANGLE_CONTROLS:
            base.update(min_deg=math.degrees(lo[i]), max_deg=math.degrees(hi[i]))
        else:
            base.update(min=float(lo[i]), max=float(hi[i]))
        tables[name] = base
    return ChannelFile.model_validate(tables)


def read_channel_file(path) -> ChannelFile:
    """Load and validate a channel file; ConfigError naming the file and the field."""
    text = read_text_file(path, "channel file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from exc
    unknown = [k for k in data if k not in CONTROL_NAMES]
    if unknown:
        raise ConfigError(f"{path}: unknown control {unknown[0]!r}; a channel file maps some of "
                          f"{', '.join(CONTROL_NAMES)}")  # fmt: skip
    try:
        return ChannelFile.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(f"{path}: {_describe(exc)}") from exc


def channel_file_text(spec: ChannelFile) -> str:
    """The TOML text of a channel file (what ``freewing sitl --write-channels`` writes)."""
    lines = ["# freewing SITL channel file: servo channel -> free-wing control (docs/sitl.md).",
             "# PWM in us; angles in deg; thrust N; hinge_moment N m; center = \"trim\": the",
             "# aircraft's trim value at pwm_trim.", ""]  # fmt: skip
    for name in CONTROL_NAMES:
        ch = getattr(spec, name)
        if ch is None:
            continue
        lines.append(f"[{name}]")
        for key, value in ch.model_dump().items():
            text = ("true" if value else "false") if isinstance(value, bool) else (
                f'"{value}"' if isinstance(value, str) else repr(value))  # fmt: skip
            lines.append(f"{key} = {text}")
        lines.append("")
    return "\n".join(lines)
