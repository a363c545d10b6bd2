"""Replay of a result file at real time or a multiple of it: any time series ``freewing
simulate --out`` or ``freewing mission --out`` writes (Parquet, :meth:`freewing.
SimulationResult.to_parquet`; CSV too), read back by :meth:`freewing.SimulationResult.read` and
walked on the wall clock."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from ..errors import ConfigError, FreewingError
from ..simulation.result import SimulationResult


def read_result(path) -> SimulationResult:
    """A result file (.parquet or .csv) as a :class:`freewing.SimulationResult`; ConfigError
    naming the path for a missing file or one that is not a freewing time series."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such results file")
    try:
        res = SimulationResult.read(path)
    except FreewingError:
        raise
    except Exception as exc:  # a Parquet/CSV file of something else
        raise ConfigError(f"{path}: not a freewing time series (Parquet or CSV written by "
                          f"freewing simulate/mission --out): {type(exc).__name__}: "
                          f"{exc}") from exc  # fmt: skip
    if len(res.time) < 1 or not np.all(np.diff(res.time) > 0.0):
        raise ConfigError(f"{path}: its time column must increase")
    return res


def paced(times, speed: float = 1.0, rate: float = 60.0, clock=time.perf_counter,
          sleep=time.sleep):
    """Walk the sample times ``times`` (s, increasing) on the wall clock at ``speed`` times
    real time, ``rate`` frames per wall-clock second: yields (t, i, f) with t the run's time of
    the frame and t = (1 - f) times[i] + f times[i + 1]; the last frame is the last sample.
    clock, sleep: the wall clock (s) and how to wait (for tests)."""
    if not (math.isfinite(speed) and speed > 0.0 and math.isfinite(rate) and rate > 0.0):
        raise ConfigError(f"replay: speed and rate must be finite and > 0, got {speed!r}, "
                          f"{rate!r}")  # fmt: skip
    times = np.asarray(times, dtype=np.float64)
    t0, t_end = float(times[0]), float(times[-1])
    wall0 = clock()
    k = 0
    while True:
        t = min(t0 + k * speed / rate, t_end)
        i = max(int(np.searchsorted(times, t, side="right")) - 1, 0)
        j = min(i + 1, len(times) - 1)
        f = 0.0 if j == i else (t - times[i]) / (times[j] - times[i])
        due = wall0 + k / rate
        wait = due - clock()
        if wait > 0.0:
            sleep(wait)
        yield t, i, f
        if t >= t_end:
            return
        k += 1
