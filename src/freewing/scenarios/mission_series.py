"""A mission's time series as a result file: :class:`freewing.SimulationResult`'s Parquet
(the format ``freewing simulate --out`` writes, read back by :meth:`freewing.SimulationResult.
read` and replayed by ``freewing fgfs``), with the mission's extras (n_ref, phase,
dynamic_pressure, mach) as further columns."""

from __future__ import annotations

import numpy as np

from ..simulation.result import SimulationResult
from .mission_flight import MissionResult


def mission_result(res: MissionResult) -> SimulationResult:
    """The samples of a mission as a :class:`freewing.SimulationResult` (arrays shared);
    end_message lists the phases flown."""
    phases = "; ".join(f"{p['phase']} {p['start_s']:.2f}-{p['end_s']:.2f} s ({p['ended_by']})"
                       for p in res.phases)  # fmt: skip
    dt = float(np.median(np.diff(res.time))) if len(res.time) > 1 else 0.0
    return SimulationResult(time=res.time, states=res.states,
                            controller_states=res.controller_states,
                            state_derivatives=res.state_derivatives, controls=res.controls,
                            outputs=res.outputs, end_reason=res.end_reason,
                            end_message=f"mission ({res.spec.control}, target "
                                        f"{res.spec.target_g:g} g): {phases}",
                            method="mission", dt=dt)  # fmt: skip


def write_mission_series(res: MissionResult, path):
    """Write the mission's time series (every sample) to a Parquet file atomically
    (:meth:`freewing.SimulationResult.to_parquet`); returns the path."""
    return mission_result(res).to_parquet(path)
