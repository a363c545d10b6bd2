"""The one validation table of the numbers freewing accepts, shared by the Python API and every
command of the command line (:func:`freewing.cli.checks.install` attaches it to each option of
the same name): the range, unit and meaning of each quantity, and the checks that turn a value
into a finite float or an int within it. Every refusal is a
:class:`freewing.errors.ConfigError` naming the quantity (or the option), the constraint and
the value.

The caps are physical or budget limits, each with its reason:

- ``sigma`` <= :data:`MAX_SIGMA` m/s: almost ten times MIL-F-8785C's severe low-altitude
  turbulence (sigma_w = 0.1 W20 with W20 = 45 kt, i.e. 2.3 m/s; sec. 3.7.2.3);
- ``length_scale`` within :data:`LENGTH_SCALE_RANGE` m: MIL-F-8785C's scales run from about
  10 m near the ground to 533 m (1750 ft) aloft; a millimetre is already far below any
  atmosphere (the filters' time constant L/V is then much shorter than any step, and their
  discretisation is white noise), and at 1e-300 m it divides by zero; above 100 km the field
  is a constant wind;
- ``dt`` (integration and gust-record steps) within (0, :data:`MAX_DT`] s: a free wing's
  fastest mode is near 20 rad/s, so a step of a second already says nothing;
- ``record_dt`` (the step of a Dryden record, :meth:`freewing.environment.Dryden.sample`)
  within (0, 1e6] s: the filters' exact discretisation is tested up to steps of 1e4 s (far
  beyond their time constants L/V), and its scaling and squaring overflows near 1e308;
- ``damping_factor`` <= :data:`MAX_DAMPING_FACTOR`: the paper's factor is 20 (sec. IV.B);
  beyond 10 000 the wing is locked in all but name;
- ``workers`` <= :data:`MAX_WORKERS` processes on one machine;
- ``dispersion`` (the standard deviation of an initial state of a campaign) <= 1e5 in SI
  units and rad: 100 km of altitude already leaves the atmosphere (a test flies 3 km);
- durations <= :data:`MAX_T_FINAL` s (one hour of flight), airspeeds within
  :data:`AIRSPEED_RANGE` m/s (the Mach limit of the aerodynamic envelope is checked after),
  altitudes within the compiled ISA's range.
"""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass

from .errors import ConfigError

MAX_SIGMA = 20.0
LENGTH_SCALE_RANGE = (1e-3, 1e5)
MAX_DT = 1.0
MAX_DAMPING_FACTOR = 10_000.0
MAX_WORKERS = 1024
MAX_T_FINAL = 3600.0
AIRSPEED_RANGE = (1.0, 1000.0)
ALTITUDE_RANGE = (-2000.0, 20000.0)
MAX_SEED = 2**63 - 1
#: Most integration steps of one simulation, or samples of one gust record (a simulation's
#: output alone is 14 x 8 bytes per step).
MAX_STEPS = 10_000_000
#: Longest repr of a rejected value shown in a message, characters.
MAX_SHOWN = 60


def shown(value) -> str:
    """repr of ``value``, truncated to :data:`MAX_SHOWN` characters."""
    text = repr(value)
    return text if len(text) <= MAX_SHOWN else f"{text[:MAX_SHOWN]}... ({len(text)} characters)"


def number(name: str, value, low: float | None = None, high: float | None = None, *,
           low_open: bool = False, high_open: bool = False, unit: str = "",
           error=ConfigError) -> float:  # fmt: skip
    """``value`` as a finite float within [low, high] (open ends if ``*_open``)."""
    if isinstance(value, bool | str | bytes) or (isinstance(value, numbers.Complex)
                                                 and not isinstance(value, numbers.Real)):
        raise error(f"{name} = {shown(value)} is not a real number")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise error(f"{name} = {shown(value)} is not a number") from None
    u = f" {unit}" if unit else ""
    if not math.isfinite(v):
        raise error(f"{name} = {v} must be finite")
    if low is not None and (v <= low if low_open else v < low):
        raise error(f"{name} = {v:g}{u} must be {'>' if low_open else '>='} {low:g}{u}")
    if high is not None and (v >= high if high_open else v > high):
        raise error(f"{name} = {v:g}{u} must be {'<' if high_open else '<='} {high:g}{u}")
    return v


def integer(name: str, value, low: int | None = None, high: int | None = None, *,
            error=ConfigError) -> int:  # fmt: skip
    """``value`` as an int within [low, high]."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if not (isinstance(value, float) and value.is_integer()):
            raise error(f"{name} = {shown(value)} must be an integer")
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        lo = "" if low is None else f">= {low}"
        hi = "" if high is None else f"<= {high}"
        raise error(f"{name} = {shown(v)} must be {' and '.join(x for x in (lo, hi) if x)}")
    return v


@dataclass(frozen=True)
class Quantity:
    """A row of :data:`QUANTITIES`: what it is, its unit and its range."""

    what: str
    unit: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False

    def check(self, name: str, value):
        if self.integer:
            return integer(name, value, self.low, self.high)
        return number(name, value, self.low, self.high, low_open=self.low_open,
                      high_open=self.high_open, unit=self.unit)  # fmt: skip


_STEP = Quantity("time step", "s", 0.0, MAX_DT, low_open=True)
_DURATION = Quantity("duration", "s", 0.0, MAX_T_FINAL, low_open=True)
_ANGLE = Quantity("flight-path angle", "deg", 0.0, 90.0, low_open=True, high_open=True)

#: Quantity name -> its row; the CLI option of the same name (``--length-scale`` is
#: ``length_scale``) is checked by it in every command.
QUANTITIES: dict[str, Quantity] = {
    "sigma": Quantity("Dryden gust intensity", "m/s", 0.0, MAX_SIGMA),
    "length_scale": Quantity("Dryden scale length", "m", *LENGTH_SCALE_RANGE),
    "dt": _STEP,
    "gust_dt": _STEP,
    "record_dt": Quantity("gust record step", "s", 0.0, 1e6, low_open=True),
    "series_dt": Quantity("series spacing", "s", 0.0, 60.0, low_open=True),
    "t_final": _DURATION,
    "transient": Quantity("discarded start", "s", 0.0, MAX_T_FINAL),
    "threshold_s": _DURATION,
    "flush_seconds": Quantity("flush interval", "s", 0.0, 86_400.0),
    "damping_factor": Quantity("added hinge damping factor", "", 0.0, MAX_DAMPING_FACTOR),
    "tolerance": Quantity("band about the target", "g", 0.0, 1.0, low_open=True),
    "workers": Quantity("worker processes", "", 1, MAX_WORKERS, integer=True),
    "runs": Quantity("runs", "", 1, None, integer=True),
    "max_runs": Quantity("size limit of --runs", "", 1, 10**12, integer=True),
    "max_points": Quantity("size limit of the grid", "", 1, 10**12, integer=True),
    "batch": Quantity("runs per task", "", 1, 100_000, integer=True),
    "seed": Quantity("seed", "", 0, MAX_SEED, integer=True),
    "airspeed": Quantity("airspeed", "m/s", *AIRSPEED_RANGE),
    "altitude": Quantity("altitude", "m", *ALTITUDE_RANGE),
    "floor": Quantity("floor altitude", "m", *ALTITUDE_RANGE),
    "load_factor": Quantity("load factor", "g", -100.0, 100.0),
    "n_pull": Quantity("pull-up load factor", "g", 1.0, 10.0, low_open=True),
    "jerk": Quantity("load-factor rate limit", "g/s", 0.0, 1000.0, low_open=True),
    "gamma_entry_deg": _ANGLE,
    "gamma_exit_deg": _ANGLE,
    "dispersion": Quantity("dispersion of an initial state", "(SI, rad)", 0.0, 1e5),
    "popsize": Quantity("population size", "", 1, 10_000, integer=True),
    "maxiter": Quantity("iterations", "", 1, 1_000_000, integer=True),
}
#: Comma-separated lists of a quantity (CLI options given as text).
LISTS = {"sigmas": "sigma", "speeds": "airspeed", "angles_deg": "gamma_entry_deg"}


def check(name: str, value, label: str | None = None):
    """``value`` checked against row ``name`` of :data:`QUANTITIES`; ``label`` names it in the
    message (default the name)."""
    return QUANTITIES[name].check(label or name, value)


def check_list(name: str, text: str, label: str | None = None) -> tuple[float, ...]:
    """The comma-separated numbers of ``text`` (at least one), each checked against row
    :data:`LISTS` [name]."""
    label = label or name
    parts = [v.strip() for v in str(text).split(",")]
    if not any(parts):
        raise ConfigError(f"{label} = {shown(text)}: give at least one number")
    values = []
    for p in parts:
        if not p:
            continue
        try:
            values.append(float(p))
        except ValueError:
            raise ConfigError(f"{label} = {shown(text)}: {shown(p)} is not a number") from None
    return tuple(check(LISTS[name], v, label) for v in values)


#: A Dask scheduler address: tcp:// or tls:// (or none), a host name or IP, a port.
_ADDRESS = re.compile(r"^(?:(tcp|tls)://)?([A-Za-z0-9.\-]+|\[[0-9A-Fa-f:]+\]):([0-9]{1,5})$")


def scheduler_address(value: str | None, label: str = "scheduler") -> str | None:
    """A Dask scheduler address ``[tcp://|tls://]HOST:PORT`` (port 1..65535), or None."""
    if value is None:
        return None
    m = _ADDRESS.match(str(value))
    if not m or not 0 < int(m.group(3)) < 65536:
        raise ConfigError(f"{label} = {shown(value)}: expected a Dask scheduler address "
                          "tcp://HOST:PORT (or tls://HOST:PORT)")  # fmt: skip
    return str(value)
