"""The Dask engine on a real LocalCluster (2 workers, 127.0.0.1): results equal the serial
ones, and a campaign survives a worker killed halfway with all its runs."""

from __future__ import annotations

import os
import time

import distributed  # declared in the [test] extra: a missing install fails, never skips
import numpy as np
import pytest

from freewing.campaigns import CampaignSpec, DaskEngine, computed_keys, run_campaign

KEY = ["run", "case", "wing"]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as c:  # fmt: skip
        yield c


def same_results(a, b):
    cols = [c for c in a.columns if c not in ("wall_s", "worker")]
    assert list(a[KEY].itertuples(index=False)) == list(b[KEY].itertuples(index=False))
    for c in cols:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        assert (np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f"
                else list(x) == list(y)), c  # fmt: skip


def test_dask_equals_serial(tmp_path, cluster):
    spec = CampaignSpec("zero-g", runs=3, seed=12, cases=("none", "alpha+nz"),
                        compare_fixed=True, t_final=6.0, dt=1 / 400)  # fmt: skip
    ser = run_campaign(spec, tmp_path / "serial", engine="serial", figures=False)
    dsk = run_campaign(spec, tmp_path / "dask", engine=DaskEngine(cluster.scheduler_address),
                       batch=2, figures=False)  # fmt: skip
    assert dsk.complete and dsk.timing["engine"] == "dask" and dsk.timing["workers"] == 2
    assert dsk.rows["worker"].nunique() == 2  # both workers flew runs
    same_results(dsk.rows, ser.rows)
    assert dsk.summary == ser.summary


@pytest.mark.slow
def test_campaign_survives_a_killed_worker(tmp_path, cluster):
    """os._exit in a worker that is flying a task, after the first results: the nanny restarts
    it, the scheduler reschedules its tasks, and every run is stored exactly once."""
    spec = CampaignSpec("level", runs=16, seed=3, cases=("none",), t_final=30.0, transient=1.0,
                        dt=1 / 400)  # fmt: skip
    engine = DaskEngine(cluster.scheduler_address)
    killed = []

    def kill_one(done, total):
        if killed:
            return
        busy = [w for w, keys in engine.client.processing().items() if keys]
        if busy:
            engine.client.run(os._exit, 1, workers=busy[:1], on_error="ignore")
            killed.append((busy[0], done))
            # hang guard, no speed: the scheduler drops the worker when its connection
            # closes (well under a second idle), so the kill lands while the campaign runs
            deadline = time.monotonic() + 300
            while busy[0] in engine.client.scheduler_info()["workers"]:
                assert time.monotonic() < deadline, "the killed worker was never dropped"
                time.sleep(0.05)

    res = run_campaign(spec, tmp_path / "k", engine=engine, batch=1, on_progress=kill_one,
                       figures=False)  # fmt: skip
    assert killed and killed[0][1] < 16 and res.complete and res.rows["error"].isna().all()
    keys = computed_keys(tmp_path / "k")
    assert len(keys) == len(set(keys)) == 16
    ref = run_campaign(spec, tmp_path / "ref", engine="serial", figures=False)
    same_results(res.rows, ref.rows)
