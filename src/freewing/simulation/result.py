"""The tidy result of a simulation, with CSV / Parquet output (atomic) and reading back."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..aerodynamics.unsteady import LAG_STATE_NAMES
from ..core.rhs import OUTPUTS
from ..errors import FreewingError
from ..io import atomic_write
from ..model import STATE_NAMES
from .loop import AUGMENTED_CONTROLLER_STATES
from .stability import Stability

#: Controls actually applied: elevator (rad), thrust (N), hinge moment (N m), aileron, rudder
#: (rad).
CONTROL_NAMES: tuple[str, ...] = ("elevator", "thrust", "hinge_moment", "aileron", "rudder")
#: Controller states of a result: the paper's four (:data:`freewing.control.CONTROLLER_STATES`),
#: the fixed-wing elevator n_z loop's integral and the lateral loops' four
#: (:data:`freewing.control.lateral.LATERAL_STATES`); a loop that is off keeps its initial
#: values.
CONTROLLER_STATE_NAMES: tuple[str, ...] = AUGMENTED_CONTROLLER_STATES
_DERIVATIVES = tuple(f"d_{n}" for n in STATE_NAMES)
_CSV_TAG = "# freewing-simulation "

#: Sample rate (Hz) of the time series kept for people (report data, ``freewing gust`` and
#: ``simulate`` files): figures and inspection need no more; full rate on request.
KEPT_RATE = 50.0


@dataclass
class SimulationResult:
    """Samples of one run at ``time`` (n,) s.

    states (n, 14): :data:`freewing.STATE_NAMES`; controller_states (n, 9):
    :data:`CONTROLLER_STATE_NAMES`; state_derivatives (n, 14): d/dt of the states;
    controls: dict of (n,) arrays, :data:`CONTROL_NAMES`; outputs: dict of (n,) arrays,
    :data:`freewing.core.rhs.OUTPUTS` (rad, m/s, m, n_* in g). end_reason: a code of
    :data:`freewing.simulation.events.REASONS`, end_message: one line; method: "dopri5", "rk4"
    or "adaptive"; dt: output spacing (s); metrics: filled by :mod:`freewing.scenarios`;
    steps: the integrator's work, {"accepted", "rejected", "evaluations"} (model evaluations,
    those of the samples included); lag_states (n, 20): the aerodynamic lag states of the
    unsteady reading (:data:`freewing.aerodynamics.unsteady.LAG_STATE_NAMES`, rad), None for
    the quasi-steady one; block_states (n, k): the states of a state-space controller block
    (:mod:`freewing.control.block`: per command its actuator's position, rate and saturation
    time, per measurement its sensor, then the controller's), None without one; stability: a
    :class:`~freewing.simulation.stability.Stability` (unstable at the start, diverged, why;
    None for a result built by hand).
    ``result["n_z"]`` returns the time or any state, controller state, control, output or lag
    state by name (the columns of :meth:`to_frame`).
    """

    time: np.ndarray
    states: np.ndarray
    controller_states: np.ndarray
    state_derivatives: np.ndarray
    controls: dict
    outputs: dict
    end_reason: str
    end_message: str
    method: str
    dt: float
    metrics: dict | None = field(default=None)
    steps: dict | None = field(default=None)
    lag_states: np.ndarray | None = field(default=None)
    block_states: np.ndarray | None = field(default=None)
    stability: Stability | None = field(default=None)

    @property
    def stable(self) -> bool:
        """Neither unstable at the start nor diverged (:attr:`stability`; True if not
        assessed)."""
        return self.stability is None or self.stability.stable

    @property
    def diverged(self) -> bool:
        """The run's state blew up, or it was unstable at the start and ended early at an
        envelope limit (:attr:`stability`)."""
        return self.stability is not None and self.stability.diverged

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        if name in self.outputs:
            return self.outputs[name]
        if name in self.controls:
            return self.controls[name]
        if name in STATE_NAMES:
            return self.states[:, STATE_NAMES.index(name)]
        if name in CONTROLLER_STATE_NAMES:
            return self.controller_states[:, CONTROLLER_STATE_NAMES.index(name)]
        if self.lag_states is not None and name in LAG_STATE_NAMES:
            return self.lag_states[:, LAG_STATE_NAMES.index(name)]
        raise KeyError(f"{name!r} is not the time, a state, controller state, control or "
                       f"output")

    @property
    def end_time(self) -> float:
        """Time of the last sample, s."""
        return float(self.time[-1])

    def sampled(self, rate: float | None) -> SimulationResult:
        """A copy with the samples nearest to a grid of spacing 1/``rate`` s (Hz) from the
        first sample, the last sample kept; None or a rate at or above the run's own returns
        ``self``. Metrics and end reason are the run's, computed at full rate."""
        if rate is None or not rate > 0.0 or len(self.time) < 3:
            return self
        step = 1.0 / rate
        grid = np.arange(self.time[0], self.time[-1], step)
        if len(grid) >= len(self.time) - 1:
            return self
        idx = np.unique(np.r_[np.searchsorted(self.time, grid - 1e-9 * step), len(self.time) - 1])
        return SimulationResult(
            time=self.time[idx], states=self.states[idx],
            controller_states=self.controller_states[idx],
            state_derivatives=self.state_derivatives[idx],
            controls={k: v[idx] for k, v in self.controls.items()},
            outputs={k: v[idx] for k, v in self.outputs.items()},
            end_reason=self.end_reason, end_message=self.end_message, method=self.method,
            dt=float(np.median(np.diff(self.time[idx]))), metrics=self.metrics,
            lag_states=None if self.lag_states is None else self.lag_states[idx],
            steps=self.steps, stability=self.stability,
            block_states=None if self.block_states is None else self.block_states[idx],
        )  # fmt: skip

    def to_frame(self):
        """pandas DataFrame, one row per sample: time, states, controller states, state
        derivatives (d_<state>), controls, and the outputs that are not states."""
        import pandas as pd

        cols = {"time": self.time}
        cols.update(zip(STATE_NAMES, self.states.T, strict=True))
        cols.update(zip(CONTROLLER_STATE_NAMES, self.controller_states.T, strict=True))
        if self.lag_states is not None:
            cols.update(zip(LAG_STATE_NAMES, self.lag_states.T, strict=True))
        cols.update(zip(_DERIVATIVES, self.state_derivatives.T, strict=True))
        cols.update(self.controls)
        cols.update({k: v for k, v in self.outputs.items() if k not in STATE_NAMES})
        return pd.DataFrame(cols)

    def _metadata(self) -> str:
        return json.dumps({"end_reason": self.end_reason, "end_message": self.end_message,
                           "method": self.method, "dt": self.dt, "metrics": self.metrics,
                           "steps": self.steps,
                           "stability": None if self.stability is None
                           else self.stability.as_dict()})

    def to_csv(self, path, rate: float | None = None) -> Path:
        """Write a CSV file atomically: one JSON metadata comment line, then the frame;
        ``rate`` (Hz): keep only :meth:`sampled` samples (None: every sample)."""
        frame = self.sampled(rate).to_frame()

        def write(p):
            with open(p, "w", encoding="utf-8", newline="") as f:
                f.write(_CSV_TAG + self._metadata() + "\n")
                frame.to_csv(f, index=False, float_format="%.17g")

        return atomic_write(path, write)

    def to_parquet(self, path, rate: float | None = None) -> Path:
        """Write a Parquet file atomically (pyarrow); metadata in the schema key 'freewing';
        ``rate`` (Hz): keep only :meth:`sampled` samples (None: every sample)."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        kept = self.sampled(rate)
        table = pa.Table.from_pandas(kept.to_frame(), preserve_index=False)
        table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                               b"freewing": kept._metadata().encode()})
        return atomic_write(path, lambda p: pq.write_table(table, p))

    @classmethod
    def read(cls, path) -> SimulationResult:
        """Read a file written by :meth:`to_csv` or :meth:`to_parquet` (by its suffix)."""
        import pandas as pd

        path = Path(path)
        if path.suffix == ".parquet":
            import pyarrow.parquet as pq

            table = pq.read_table(path)
            meta = json.loads(table.schema.metadata[b"freewing"])
            frame = table.to_pandas()
        else:
            with open(path, encoding="utf-8") as f:
                first = f.readline()
                if not first.startswith(_CSV_TAG):
                    raise FreewingError(f"{path}: not a freewing simulation CSV file")
                meta = json.loads(first[len(_CSV_TAG):])
                frame = pd.read_csv(f)
        states = frame[list(STATE_NAMES)].to_numpy(float)
        outputs = {k: (states[:, STATE_NAMES.index(k)] if k in STATE_NAMES
                       else frame[k].to_numpy(float)) for k in OUTPUTS}  # fmt: skip
        n = len(frame)
        meta["stability"] = Stability.from_dict(meta.get("stability"))
        # files written before the lateral loops have only the paper's four controller states
        # and no aileron or rudder columns: those read as their never-changed value, 0
        controller = np.column_stack([frame[k].to_numpy(float) if k in frame else np.zeros(n)
                                      for k in CONTROLLER_STATE_NAMES])  # fmt: skip
        return cls(time=frame["time"].to_numpy(float), states=states,
                   controller_states=controller,
                   state_derivatives=frame[list(_DERIVATIVES)].to_numpy(float),
                   controls={k: frame[k].to_numpy(float) if k in frame else np.zeros(n)
                             for k in CONTROL_NAMES},
                   outputs=outputs, **meta)  # fmt: skip
