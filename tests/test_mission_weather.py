"""Weather availability (issue 14): the probability falls with sigma, a resumed campaign gives
the numbers of an uninterrupted one, folders keep campaigns apart, bad input is refused."""

from __future__ import annotations

import numpy as np
import pytest

from freewing.campaigns.weather import (
    METRICS,
    WEATHER_DT,
    WeatherSpec,
    availability,
    crossing,
    run_weather,
)
from freewing.errors import ConfigError, FreewingError
from freewing.scenarios.mission import MissionSpec


def _mission():
    return MissionSpec(method="rk4", dt=WEATHER_DT, level_time=0.5, recovery_time=1.0)


def test_probability_falls_with_sigma(tmp_path):
    spec = WeatherSpec(mission=_mission(), sigmas=(0.02, 0.5, 3.0), runs=5,
                       cases=("alpha+nz",), threshold_s=10.0, tolerance=0.05)  # fmt: skip
    res = run_weather(spec, tmp_path / "w", engine="serial", figures=False)
    assert res.complete and res.summary["errors"] == 0
    for band in ("0.01", "0.05"):
        p = [x["delivered"]["fraction"] for x in
             res.summary["bands"][band]["alpha+nz"]["by_sigma"]]  # fmt: skip
        assert all(a >= b for a, b in zip(p, p[1:], strict=False)), (band, p)
    p = [x["delivered"]["fraction"] for x in res.summary["cases"]["alpha+nz"]["by_sigma"]]
    assert p[0] == 1.0 and p[-1] == 0.0
    c = res.summary["cases"]["alpha+nz"]
    assert c["sigma_available"] == 0.02
    assert 0.02 <= c["sigma_crossing"] <= 0.5
    lo = [x["delivered"]["ci"][0] for x in c["by_sigma"]]
    assert lo[0] < 1.0  # 5 runs cannot promise 95 %
    assert c["sigma_available_lower_bound"] is None
    durations = res.rows.groupby("sigma")["duration_nz_50mg_s"].mean().to_numpy()
    assert durations[0] > durations[-1]


def test_resumed_campaign_equals_uninterrupted(tmp_path):
    spec = WeatherSpec(mission=_mission(), sigmas=(0.1, 1.0), runs=2,
                       cases=("alpha+nz", "fixed"), threshold_s=5.0)  # fmt: skip
    whole = run_weather(spec, tmp_path / "whole", engine="serial", batch=1, figures=False)
    calls = {"n": 0}

    def stop():
        calls["n"] += 1
        return calls["n"] > 3

    part = run_weather(spec, tmp_path / "part", engine="serial", batch=1, stop=stop,
                       figures=False)  # fmt: skip
    assert not part.complete and 0 < part.computed < spec.total
    resumed = run_weather(spec, tmp_path / "part", engine="serial", batch=1, figures=False)
    assert resumed.complete and resumed.computed == spec.total - part.computed
    cols = ["sigma_index", "run", "case", "seed", "end_reason", *METRICS]
    a, b = whole.rows[cols], resumed.rows[cols]
    assert a.equals(b)
    assert whole.summary == resumed.summary
    again = run_weather(spec, tmp_path / "part", engine="serial", figures=False)
    assert again.computed == 0 and again.summary == whole.summary


def test_folder_refuses_other_arguments(tmp_path):
    spec = WeatherSpec(mission=_mission(), sigmas=(0.1,), runs=1, cases=("alpha+nz",),
                       threshold_s=5.0)  # fmt: skip
    run_weather(spec, tmp_path / "w", engine="serial", figures=False)
    other = WeatherSpec(mission=_mission(), sigmas=(0.2,), runs=1, cases=("alpha+nz",),
                        threshold_s=5.0)  # fmt: skip
    with pytest.raises(FreewingError, match="sigmas"):
        run_weather(other, tmp_path / "w", engine="serial", figures=False)


def test_same_seed_scales_the_same_field():
    """Run i flies sigma times one unit field at every sigma (common random numbers)."""
    from freewing.scenarios.mission_flight import MissionSetup

    a = MissionSetup.build(_mission().replace(sigma=1.0, seed=7)).gust_record()
    b = MissionSetup.build(_mission().replace(sigma=2.5, seed=7)).gust_record()
    assert np.abs(b - 2.5 * a).max() < 1e-10 * np.abs(b).max()  # rounding of the filters
    assert np.std(a[:, 1]) > 0.5  # u, v and w (the lateral model flies v)
    c = MissionSetup.build(_mission().replace(sigma=1.0, seed=7, lateral=False)).gust_record()
    assert np.all(c[:, 1] == 0.0)  # without the lateral loops: u and w only


def test_availability_and_crossing():
    s = (0.1, 0.5, 1.0, 2.0)
    assert availability(s, [1.0, 0.96, 0.9, 0.99], 0.95) == 0.5
    assert availability(s, [0.9, 1.0, 1.0, 1.0], 0.95) is None
    assert crossing(s, [1.0, 1.0, 0.9, 0.8], 0.95) == pytest.approx(0.75)
    assert crossing(s, [1.0, 1.0, 1.0, 1.0], 0.95) == 2.0
    assert crossing(s, [0.5, 1.0, 1.0, 1.0], 0.95) is None


@pytest.mark.parametrize("kw,word", [
    ({"tolerance": 0.02}, "tolerance"), ({"sigmas": (-1.0,)}, "sigmas"),
    ({"runs": 0}, "runs"), ({"cases": ("pid",)}, "pid"), ({"level": 1.5}, "level"),
])  # fmt: skip
def test_bad_weather_input(kw, word):
    with pytest.raises(ConfigError, match=word):
        WeatherSpec(mission=_mission(), **kw)


def test_bad_mission_is_refused_before_any_run(tmp_path):
    spec = WeatherSpec(mission=_mission().replace(n_pull=5.0), sigmas=(0.1,), runs=1)
    with pytest.raises(ConfigError, match="n_pull"):
        run_weather(spec, tmp_path / "w", engine="serial")
    assert not (tmp_path / "w").exists()
