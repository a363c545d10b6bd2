"""Batched campaign runs (one compiled call per variant) equal one-by-one ``simulate`` calls
bit for bit."""

import math

import numpy as np

from freewing.campaigns import CampaignSetup, CampaignSpec
from freewing.environment import Dryden, dryden_sample_core
from freewing.simulation.simulate import dryden_ned


def _same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def test_batched_rows_equal_one_by_one_rows():
    spec = CampaignSpec("zero-g", runs=3, seed=5, cases=("none", "alpha+nz"), t_final=3.0,
                        dt=1 / 200, gust_dt=1 / 400, series_dt=0.1, compare_fixed=True,
                        dispersions=(("w", 0.3), ("q", 0.01)))  # fmt: skip
    s = CampaignSetup(spec)
    items = spec.items()
    batched = s.rows(items)
    single = [s.row(it) for it in items]
    assert len(batched) == len(single) == 3 * 4  # free none, alpha+nz; fixed none, alpha
    for b, o in zip(batched, single, strict=True):
        assert b["error"] is None and o["error"] is None, (b["error"], o["error"])
        keys = set(o) - {"wall_s", "worker"}
        assert keys == set(b) - {"wall_s", "worker"}
        for k in keys:
            assert _same(b[k], o[k]), (k, b[k], o[k])
    assert len({r["min_airspeed"] for r in batched}) == len(batched)  # runs do differ


def test_cached_dryden_sampler_equals_dryden_sample():
    spec = CampaignSpec("level", runs=2, seed=1, cases=("none",), t_final=2.0,
                        gust_dt=1 / 300, lateral=True, transient=1.0)  # fmt: skip
    s = CampaignSetup(spec)
    k = s.turbulence.kernel_arrays(1 / 300)
    for seed in (0, 12345678901234):
        ref = s.turbulence.sample(2.0, 1 / 300, seed)
        assert s._dryden(seed).tobytes() == ref.tobytes()
        noise = np.random.default_rng(seed).standard_normal((len(ref), 5))  # the dense filter
        assert ref.tobytes() == dryden_sample_core(k.P_chol, k.Ad, k.Q_chol, k.C,
                                                   noise).tobytes()  # fmt: skip
        for psi in (0.0, 0.4, -3.0):  # the NED record simulate flies from the heading psi
            want = dryden_ned(ref, psi)
            assert s._gust_ned(seed, psi).tobytes() == want.tobytes()
            block = np.full((2, *ref.shape), np.nan)  # a slot of _batch's block of records
            s._gust_ned(seed, psi, out=block[1])
            assert block[1].tobytes() == want.tobytes() and np.isnan(block[0]).all()
    assert isinstance(s.turbulence, Dryden)
