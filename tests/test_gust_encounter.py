"""The aircraft released into one Dryden turbulence field (paper Fig. 9)."""

from __future__ import annotations

import numpy as np
import pytest

from freewing.cli import main
from freewing.scenarios.turbulence import gust_encounter, gust_field


@pytest.fixture(scope="module")
def runs():
    return gust_encounter(t_final=40.0, seed=3)


def test_all_cases_complete_in_the_same_field(runs):
    assert set(runs) == {"free", "fixed", "free+alpha"}
    assert all(r.end_reason == "completed" for r in runs.values())
    field = gust_field(40.0, runs["free"].dt, 3)
    assert np.all(field[:, 1] == 0.0) and np.std(field[:, 2]) > 0.5  # only u and w


def test_free_wing_adjusts_to_the_airflow(runs):
    """Fig. 9a: the wing's angle of attack varies less than the fuselage's."""
    m = runs["free"].metrics
    assert m["std_alpha_wing_rad"] < 0.6 * m["std_alpha_rad"]


def test_free_wing_alleviates_gusts(runs):
    """Fig. 9b, c: n_z of the free wing (and with alpha control) below the fixed wing's."""
    fixed = runs["fixed"].metrics["std_n_z_g"]
    assert runs["free"].metrics["std_n_z_g"] < 0.8 * fixed
    assert runs["free+alpha"].metrics["std_n_z_g"] < 0.8 * fixed
    assert runs["free+alpha"].metrics["std_elevator_rad"] > 1e-3  # the controller worked
    assert runs["free"].metrics["std_elevator_rad"] < 1e-12


def test_gust_cli_json(capsys):
    import json

    assert main(["gust", "--t-final", "5", "--seed", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    d = doc["cases"]
    assert set(d) == {"free", "fixed", "free+alpha"}
    assert d["free"]["end_reason"] == "completed"
    verdicts = {c: doc["stability"][c]["verdict"] for c in d}
    # from the trim: the free wing's speed divergence doubles in 33 s, longer than the 5 s run;
    # the alpha loop (and the locked wing) are stable
    assert doc["files"] == [] and verdicts == {"free": "slow divergence", "fixed": "stable",
                                               "free+alpha": "stable"}, verdicts
