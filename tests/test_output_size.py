"""Issue 11: what is kept for people is decimated where it is written
(:meth:`SimulationResult.sampled`, ``to_parquet(rate=...)``), full rate on request."""

from __future__ import annotations

import numpy as np
import pytest

import freewing as fw
from freewing.simulation import KEPT_RATE


@pytest.fixture(scope="module")
def run():
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model)
    field = fw.Dryden(length_scale=300.0, sigma=1.0, airspeed=150.0)
    # fixed-step RK4 at 1/800 s: every step is a sample (the error-controlled default samples
    # at 100 Hz, which the kept rate of 50 Hz only halves)
    return fw.simulate(model, tr.state, 3.0, inputs=tr.inputs, gust=field, seed=3, method="rk4",
                       dt=1.0 / 800.0)


def test_sampled_keeps_every_kth_sample_and_the_ends(run):
    kept = run.sampled(KEPT_RATE)
    assert kept.time[0] == run.time[0] and kept.time[-1] == run.time[-1]
    assert np.allclose(np.diff(kept.time[:-1]), 1.0 / KEPT_RATE)
    i = np.searchsorted(run.time, kept.time)
    assert np.array_equal(run.time[i], kept.time)  # samples of the run, not interpolated
    for name in ("n_z", "theta_w", "elevator", "u"):
        assert np.array_equal(kept[name], run[name][i])
    assert np.array_equal(kept.states, run.states[i])
    assert kept.end_reason == run.end_reason and kept.metrics is run.metrics
    assert run.sampled(None) is run and run.sampled(1e6) is run


def test_parquet_at_the_kept_rate_reads_back(run, tmp_path):
    full = run.to_parquet(tmp_path / "full.parquet")
    small = run.to_parquet(tmp_path / "small.parquet", rate=KEPT_RATE)
    back = fw.SimulationResult.read(small)
    assert len(back.time) == len(run.sampled(KEPT_RATE).time)
    assert back.dt == pytest.approx(1.0 / KEPT_RATE)
    assert np.array_equal(back["n_z"], run.sampled(KEPT_RATE)["n_z"])
    assert small.stat().st_size < full.stat().st_size / 5
