"""Checks at the edge, shared by the Python API and the command line: numbers (finite, in
range), seeds, worker counts, size limits, the aircraft file as a file, the validity envelope
of the aerodynamic model, and the plausibility of an aircraft's geometry and inertia.

Every check raises :class:`freewing.errors.ConfigError` (exit code 2 on the command line) with
one line naming the quantity, the constraint and the value, before any compiled code runs.

The aerodynamic model (:mod:`freewing.core.aero`) is linear, quasi-steady and incompressible
(paper sec. II.C; a lift-slope estimate at ``wing.design_mach`` at most): its validity
envelope (:func:`check_envelope`) is the ISA range of the compiled atmosphere, a Mach number of
at most :data:`MAX_MACH` (a subsonic linear model: the critical Mach number of thin wings lies
around 0.7, Anderson, *Fundamentals of Aerodynamics*, sec. 11.6, and Prandtl-Glauert scaling
grows without bound as M -> 1) and an airspeed of at least :data:`MIN_AIRSPEED` (a numerical
floor: the model divides by the airspeed); the angle-of-attack part of the envelope is the
aircraft's own stall limits (``[limits]``), which trim enforces and simulations end on.
"""

from __future__ import annotations

import os
import stat
import warnings
from pathlib import Path

import numpy as np

from .errors import ConfigError
from .quantities import (  # noqa: F401  (the numbers' checks live in the one table)
    MAX_SEED,
    MAX_SHOWN,
    MAX_SIGMA,
    MAX_STEPS,
    MAX_T_FINAL,
    integer,
    number,
    shown,
)

#: Largest Mach number of the aerodynamic model's envelope (module docstring).
MAX_MACH = 0.6
#: Smallest airspeed of the envelope, m/s (a numerical floor, not a stall speed).
MIN_AIRSPEED = 1.0
#: Altitude range of the compiled ISA atmosphere, m (freewing.environment.atmosphere).
MIN_ALTITUDE, MAX_ALTITUDE = -2000.0, 20000.0
#: Largest aircraft/config file read, bytes (the reference aircraft is about 4 kB).
MAX_CONFIG_BYTES = 1_000_000
#: Default size limits of a campaign (runs) and of a design sweep (grid points); each has an
#: override (``--max-runs``, ``--max-points``) for a user who means it.
MAX_RUNS = 100_000
MAX_GRID_POINTS = 100_000
#: Relative band below :data:`MAX_MACH` from which :func:`check_envelope` takes the Mach number
#: from :func:`mach` (``ambiance``) instead of the compiled ISA kernel: the kernel's speed of
#: sound agrees with ``ambiance``'s to 2.2e-16 relative over the envelope's altitudes
#: (benchmarks/bench_campaign_overheads.py; tests/test_validation.py holds it below 1e-12;
#: the temperature is linear in the geopotential height in both layers, a few roundings
#: each), so below the band both give the same verdict.
MACH_KERNEL_BAND = 1e-9


class PlausibilityWarning(UserWarning):
    """An aircraft that validates but whose geometry or inertia looks like a typing error."""


def seed(value, name: str = "seed") -> int:
    """A seed in 0..:data:`MAX_SEED`."""
    return integer(name, value, 0, MAX_SEED)


def workers(value, name: str = "workers") -> int | None:
    """None (all available cores) or a worker count within the table's range
    (:data:`freewing.quantities.QUANTITIES`)."""
    from .quantities import check

    return None if value is None else check("workers", value, name)


def vector(name: str, value, shape: tuple[int, ...], unit: str = "") -> np.ndarray:
    """``value`` as a finite float64 array of ``shape``."""
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} = {shown(value)} is not an array of numbers") from None
    if a.shape != shape:
        raise ConfigError(f"{name} must have shape {shape}, got {a.shape} ({shown(value)})")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{name} = {shown(value)} must be finite{' ' + unit if unit else ''}")
    return a


def size_limit(name: str, n: int, limit: int, override: str) -> None:
    """Refuse ``n`` > ``limit`` items, naming the override option."""
    if n > limit:
        raise ConfigError(f"{name} = {n} exceeds the limit of {limit}; give {override} "
                          f">= {n} if you mean it")  # fmt: skip


# --- the aerodynamic model's envelope -----------------------------------------------------------


def mach(airspeed: float, altitude: float) -> float:
    """Mach number of ``airspeed`` (m/s) at ``altitude`` (m, ISA)."""
    from .environment.atmosphere import isa

    return float(airspeed) / float(isa(float(altitude))[3])


def check_envelope(airspeed, altitude, *, what: str = "flight condition", error=ConfigError):
    """Airspeed, altitude and Mach number within the envelope (module docstring).

    The Mach number is v / a(h) with the speed of sound of the compiled ISA kernel
    (:func:`freewing.environment.atmosphere.isa_core`, the atmosphere the model flies, far
    cheaper than ``ambiance``: docs/performance.md, "Per-run overheads"),
    and that of :func:`mach` from :data:`MACH_KERNEL_BAND` below :data:`MAX_MACH` on, so that
    every verdict and message is the one :func:`mach` gives."""
    from .environment.atmosphere import isa_core

    h = number(f"{what}: altitude", altitude, MIN_ALTITUDE, MAX_ALTITUDE, unit="m",
               error=error)  # fmt: skip
    v = number(f"{what}: airspeed", airspeed, MIN_AIRSPEED, unit="m/s", error=error)
    m = v / isa_core(h)[3]
    if m > MAX_MACH * (1.0 - MACH_KERNEL_BAND):
        m = mach(v, h)
    if m > MAX_MACH:
        shown_mach = f"{m:.3f}" if m < 100 else f"{m:.3g}"
        raise error(f"{what}: airspeed {v:g} m/s at {h:g} m is Mach {shown_mach}, outside the "
                    f"aerodynamic model's envelope (Mach <= {MAX_MACH}: a linear subsonic "
                    "model)")  # fmt: skip
    return v, h


def check_simulation(model, x0: np.ndarray, t_final: float, dt: float) -> None:
    """In front of :func:`freewing.simulation.simulate`: at most :data:`MAX_STEPS` steps, and
    with aerodynamics an initial airspeed |(u, v, w)| within :func:`check_envelope` at the
    initial altitude -z."""
    steps = t_final / dt
    if steps > MAX_STEPS:
        raise ConfigError(f"simulate: t_final / dt = {t_final:g} s / {dt:g} s = {steps:.3g} "
                          f"steps, more than the budget of {MAX_STEPS}; shorten the run or "
                          "raise dt")  # fmt: skip
    if model.aerodynamics:
        check_envelope(float(np.linalg.norm(x0[7:10])), -float(x0[2]),
                       what="simulate: initial state")  # fmt: skip


# --- files ---------------------------------------------------------------------------------------


def read_text_file(path, what: str = "file", max_bytes: int = MAX_CONFIG_BYTES) -> str:
    """The text of a regular file of at most ``max_bytes`` bytes (UTF-8, a BOM accepted);
    ConfigError naming the path for a missing file, a folder, a FIFO or device, a larger file
    or one that is not UTF-8."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise ConfigError(f"{path}: is a folder; the {what} must be a regular file")
    if not stat.S_ISREG(st.st_mode):
        raise ConfigError(f"{path}: not a regular file (a FIFO, device or socket); the {what} "
                          "must be one")  # fmt: skip
    if st.st_size > max_bytes:
        raise ConfigError(f"{path}: {st.st_size} bytes, more than the {max_bytes} bytes the "
                          f"{what} may have")  # fmt: skip
    try:
        with open(path, "rb") as f:
            data = f.read(max_bytes + 1)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    if len(data) > max_bytes:
        raise ConfigError(f"{path}: more than the {max_bytes} bytes the {what} may have")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None


def writable_file_target(path, name: str = "file") -> Path:
    """``path`` if a file may be written there (not a folder)."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{name} {path}: is a folder; give a file name")
    return path


# --- plausibility of an aircraft -----------------------------------------------------------------

#: Bounds of the plausibility checks: radius of gyration over the aircraft's size, aspect ratio.
GYRATION_RANGE = (1e-3, 2.0)
ASPECT_RATIO_RANGE = (0.5, 50.0)


def plausibility(aircraft) -> list[str]:
    """Warnings about geometry and inertia that validate but look like typing errors: points
    (hinge, wing cg, tail, fin, thrust) far outside the aircraft, radii of gyration out of
    proportion with its size, an aspect ratio or chord out of any aircraft's range, wings
    heavier than the fuselage. Size L = the largest of span, body length, tail arm."""
    msgs = []
    w, b = aircraft.wing, aircraft.body
    sizes = [0.0]
    if w is not None:
        sizes.append(w.span)
    if b is not None:
        sizes.append(b.length)
    if aircraft.tail is not None:
        sizes.append(abs(aircraft.tail.position[0]))
    size = max(sizes)
    if size > 0:
        points = {"hinge.position": aircraft.hinge.position,
                  "wing_half.cg": aircraft.wing_half.cg,
                  "propulsion.position": aircraft.propulsion.position}  # fmt: skip
        if aircraft.tail is not None:
            points["tail.position"] = aircraft.tail.position
        if aircraft.fin is not None:
            points["fin.position"] = aircraft.fin.position
        if w is not None:
            points["wing.ac"] = w.ac
        for name, p in points.items():
            d = float(np.linalg.norm(p))
            if d > size:
                msgs.append(f"{name} is {d:.3g} m from its origin, more than the aircraft's "
                            f"size {size:.3g} m")  # fmt: skip
        for name, body in (("fuselage", aircraft.fuselage), ("wing_half", aircraft.wing_half)):
            k = np.sqrt(np.linalg.eigvalsh(body.inertia_matrix) / body.mass)
            lo, hi = GYRATION_RANGE[0] * size, GYRATION_RANGE[1] * size
            if k.min() < lo or k.max() > hi:
                msgs.append(f"{name}.inertia: radii of gyration {k.min():.3g}..{k.max():.3g} m "
                            f"out of proportion with the aircraft's size {size:.3g} m "
                            f"(plausible {lo:.3g}..{hi:.3g} m)")  # fmt: skip
    if w is not None:
        ar = w.aspect_ratio
        if not ASPECT_RATIO_RANGE[0] <= ar <= ASPECT_RATIO_RANGE[1]:
            msgs.append(f"wing: aspect ratio span^2/area = {ar:.3g} outside "
                        f"{ASPECT_RATIO_RANGE[0]:g}..{ASPECT_RATIO_RANGE[1]:g}")  # fmt: skip
        chord = w.area / w.span
        if not 0.2 * chord <= w.mac <= 5.0 * chord:
            msgs.append(f"wing.mac = {w.mac:.3g} m against a mean chord area/span = "
                        f"{chord:.3g} m")  # fmt: skip
    if 2.0 * aircraft.wing_half.mass > aircraft.fuselage.mass:
        msgs.append(f"wings ({2 * aircraft.wing_half.mass:g} kg) heavier than the fuselage "
                    f"({aircraft.fuselage.mass:g} kg)")  # fmt: skip
    return msgs


def check_plausible(aircraft, strict: bool = False, source: str = "aircraft",
                    warn=None) -> list[str]:  # fmt: skip
    """Warn (``warn(message)``, default a :class:`PlausibilityWarning`) about each finding of
    :func:`plausibility`, or, if ``strict``, raise ConfigError with the first; the findings."""
    msgs = plausibility(aircraft)
    if msgs and strict:
        raise ConfigError(f"{source}: {msgs[0]} (--strict turns plausibility warnings into "
                          f"errors{'; ' + str(len(msgs) - 1) + ' more' if len(msgs) > 1 else ''})")
    for m in msgs:
        if warn is None:
            warnings.warn(f"{source}: {m}", PlausibilityWarning, stacklevel=2)
        else:
            warn(f"{source}: {m}")
    return msgs
