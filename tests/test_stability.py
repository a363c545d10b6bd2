"""Runs that are unstable say so (issue 22, item 1): the closed loop linearized at the start
(a finite difference of the compiled loop) against the analytic linearization closed with the
controllers' own state-space models, and the flags a run carries."""

from __future__ import annotations

import math

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.spectra import closed_loop
from freewing.simulation.simulate import prepare
from freewing.simulation.stability import (
    GROWTH_RATE_FLOOR,
    Stability,
    judge,
    start_eigenvalues,
)


@pytest.fixture(scope="module")
def trimmed():
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=150.0)
    return model, tr, fw.with_wing_damping(model, 20.0, tr.state, tr.inputs)


def _growing(A) -> list[complex]:
    lams = np.linalg.eigvals(A)
    return sorted((complex(v) for v in lams if v.real > GROWTH_RATE_FLOOR and v.imag >= 0.0),
                  key=lambda v: -v.real)  # fmt: skip


@pytest.mark.parametrize("case", ["free", "free+alpha", "damped+alpha"])
def test_start_eigenvalues_match_the_analytic_closed_loop(trimmed, case):
    """Unstable roots of the simulated loop = those of linearize() closed with
    AlphaController.state_space() (spectra.closed_loop), to 1e-4 relative."""
    model, tr, damped = trimmed
    plant_model = damped if case.startswith("damped") else model
    ctrl = (fw.AlphaController(),) if case.endswith("alpha") else ()
    run = prepare(plant_model, tr.state, 1.0, None, ctrl, tr.inputs)
    ours = start_eigenvalues(run.y0, run.cfg)
    lin = fw.linearize(plant_model, tr)
    ref = _growing(closed_loop(lin, [c.state_space() for c in ctrl], [], []).A)
    assert len(ours) == len(ref), (ours, ref)
    for a, b in zip(ours, ref, strict=True):
        assert abs(a - b) <= 1e-4 * abs(b), (a, b)
    expected = {"free": 1, "free+alpha": 1, "damped+alpha": 0}[case]
    assert len(ours) == expected


def test_the_readme_turbulence_case_is_flagged_and_its_fix_is_not(trimmed):
    model, tr, damped = trimmed
    field = fw.Dryden(length_scale=300.0, sigma=1.0, airspeed=150.0)
    rough = fw.simulate(model, tr.state, 1.0, inputs=tr.inputs, gust=field, seed=1,
                        controllers=[fw.AlphaController()])  # fmt: skip
    assert not rough.stable and rough.stability.unstable_at_start and not rough.diverged
    (lam,) = rough.stability.unstable_eigenvalues
    assert 30.0 < lam.imag < 40.0  # the wing mode, destabilised by the alpha loop
    assert "doubles in" in rough.stability.reason
    calm = fw.simulate(damped, tr.state, 1.0, inputs=tr.inputs, gust=field, seed=1,
                       controllers=[fw.AlphaController()])  # fmt: skip
    assert calm.stable and calm.stability.reason == ""


def test_off_a_steady_path_only_fast_oscillations_count():
    """The injection into the zero-g arc is no steady flight: the arc's slow kinematic roots
    are not flagged; the trim, also with the paper's elevator step, keeps its speed
    divergence."""
    run = fw.run_scenario("zero-g", control="alpha", t_final=0.5)
    assert run.stable
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=150.0)
    step = fw.Inputs(elevator=tr.elevator - 0.005, thrust=tr.thrust,
                     hinge_moment=tr.hinge_moment)  # fmt: skip
    for inputs, doubling in ((tr.inputs, (33.04, 33.14)), (step, (20.0, 60.0))):
        level = fw.simulate(model, tr.state, 0.5, inputs=inputs)
        (lam,) = level.stability.unstable_eigenvalues
        assert lam.imag == 0.0 and doubling[0] < math.log(2) / lam.real < doubling[1]
        assert level.stability.verdict == "slow divergence"  # against the run's 0.5 s


def test_a_run_that_blows_up_or_leaves_the_envelope_unstable_has_diverged():
    lam = (complex(0.5, 0.0),)
    assert judge((), "non-finite", 2.0, 10.0).diverged
    assert judge(lam, "fuselage-alpha", 2.0, 10.0).diverged
    assert not judge((), "fuselage-alpha", 2.0, 10.0).diverged  # stable: an envelope end
    assert not judge(lam, "completed", 10.0, 10.0).diverged
    st = judge(lam, "step budget", 3.0, 10.0)  # the mission's spelling
    assert st.diverged and "diverged" in st.reason and not st.stable


def test_stability_survives_the_files(trimmed, tmp_path):
    model, tr, _ = trimmed
    run = fw.simulate(model, tr.state, 0.2, inputs=tr.inputs)
    for suffix in ("parquet", "csv"):
        path = getattr(run, f"to_{suffix}")(tmp_path / f"r.{suffix}")
        back = fw.SimulationResult.read(path)
        assert back.stability == run.stability and not back.stable
    assert Stability.from_dict(run.stability.as_dict()) == run.stability
    assert np.array_equal(run["time"], run.to_frame()["time"])
