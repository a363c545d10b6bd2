"""Issue 27: a state-space controller flown in the one compiled closed loop.

Checked against an independent formulation: the linear closed loop built here with
``control.interconnect`` from ``fw.linearize``, the block's actuators and sensors and the
controller's matrices (tests/block_cases.py), never from the block's kernels."""

from __future__ import annotations

import dataclasses
import sys

import control
import numpy as np
import pytest
from block_cases import LONG_STATES, case, closed_loop, pi_design

import freewing as fw
from freewing.analysis.spectra import pade_delay
from freewing.control.statespace import (
    ControllerError,
    ControllerMismatchError,
    ControllerSignalError,
    ControllerUnstableError,
    StateSpaceController,
)
from freewing.core.aero import N_DIAG
from freewing.core.rhs import N_OUT
from freewing.simulation import loop
from freewing.simulation.simulate import prepare

SIM = sys.modules["freewing.simulation.simulate"]


@pytest.fixture(scope="module")
def pi():
    ac, model, tr = case()
    return ac, model, tr, pi_design(ac, model, tr)


def test_block_matches_its_linear_closed_loop(pi):
    """Small-signal responses of the compiled loop equal the linear closed loop's to the
    linearization's error: a 0.1 m/s vertical gust step (tail delay 0, as the linear input
    w_gust acts on wing and tail together) and a 0.01 g set-point step; the closed-loop
    spectrum of the loop's Jacobian (the stability check) matches the linear one."""
    ac, model, tr, ctrl = pi
    cl = closed_loop(ctrl, model, tr)
    T = np.linspace(0.0, 5.0, 501)
    nz_trim = ctrl.points[0].measurement_trim["n_z"]
    i_nz = cl.output_labels.index("n_z")
    u = np.zeros((cl.ninputs, T.size))
    u[0] = 0.1
    lin = control.forced_response(cl, T, u).outputs[i_nz]
    res = fw.simulate(model, tr.state, 5.0, controllers=[ctrl], inputs=tr.inputs,
                      gust=np.array([[0.0, 0.0, 0.1]]), tail_delay=0.0)  # fmt: skip
    assert np.abs(lin).max() > 0.02  # a response to compare
    np.testing.assert_allclose(res.outputs["n_z"] - nz_trim, lin, atol=1e-3 * np.abs(lin).max())

    p = ctrl.points[0]  # the set-point step: the n_z trim moved by 0.01 g
    step = dataclasses.replace(ctrl, points=(dataclasses.replace(
        p, measurement_trim={**p.measurement_trim, "n_z": nz_trim + 0.01}),))
    u = np.zeros((cl.ninputs, T.size))
    u[1 + ctrl.measurements.index("n_z")] = 0.01
    lin = control.forced_response(cl, T, u).outputs[i_nz]
    res = fw.simulate(model, tr.state, 5.0, controllers=[step], inputs=tr.inputs)
    np.testing.assert_allclose(res.outputs["n_z"] - nz_trim, lin, atol=1e-3 * 0.01)
    assert lin[-1] == pytest.approx(0.01, rel=1e-3)  # integral action

    run = prepare(model, tr.state, 1.0, controllers=[ctrl], inputs=tr.inputs)
    lam = SIM.check_block_stability(run.cfg, run.y0)
    for e in np.linalg.eigvals(cl.A):
        assert np.min(np.abs(lam - e)) < 1e-3 * max(1.0, abs(e))


def _lyapunov_sigma_nz(ctrl, model, tr, turb, tail_delay):
    """sigma(n_z) of the linear longitudinal closed loop in Dryden u and w turbulence, the tail
    seeing the field tail_delay later (Pade), by the Lyapunov equation."""
    cl = closed_loop(ctrl, model, tr, ("u_gust", "w_gust", "u_gust_tail", "w_gust_tail"),
                     states=LONG_STATES)  # fmt: skip
    blocks = [cl]
    for c in ("u", "w"):
        f = turb.shaping_filter(c)
        blocks.append(control.ss(f.A, f.B, f.C, f.D, inputs=[f"n_{c}"], outputs=[f"{c}_gust"],
                                 name=f"dryden_{c}"))  # fmt: skip
        d = pade_delay(tail_delay)  # u_gust_tail: what the tail sees beyond the wing's gust
        blocks.append(control.ss(d.A, d.B, d.C, d.D - 1.0, inputs=[f"{c}_gust"],
                                 outputs=[f"{c}_gust_tail"], name=f"tail_{c}"))  # fmt: skip
    sys_ = control.interconnect(blocks, inplist=["n_u", "n_w"], outlist=["n_z"],
                                check_unused=False)
    assert np.max(np.linalg.eigvals(sys_.A).real) < 0.0
    P = control.lyap(sys_.A, sys_.B @ sys_.B.T)  # unit white-noise intensity (Dryden's W = 1)
    return float(np.sqrt(sys_.C @ P @ sys_.C.T)[0, 0])


@pytest.mark.slow
def test_nonlinear_sigma_nz_near_linear_prediction(pi):
    """sigma(n_z) of the nonlinear loop in sigma = 1 m/s Dryden u, w turbulence at the design
    point is within 10 % of the linear (Lyapunov) prediction; three records of 200 s."""
    ac, model, tr, ctrl = pi
    turb = fw.Dryden(length_scale=300.0, sigma=1.0, airspeed=tr.airspeed, sigma_v=0.0)
    res = [fw.simulate(model, tr.state, 200.0, controllers=[ctrl], inputs=tr.inputs,
                       gust=turb, seed=s, method="rk4", dt=1.0 / 100.0) for s in range(3)]
    nz_trim = ctrl.points[0].measurement_trim["n_z"]
    sigma_nl = np.sqrt(np.mean([np.mean((r.outputs["n_z"] - nz_trim) ** 2) for r in res]))
    tail = SIM.prepare(model, tr.state, 1.0, inputs=tr.inputs).cfg[4]
    sigma_lin = _lyapunov_sigma_nz(ctrl, model, tr, turb, tail)
    assert sigma_nl == pytest.approx(sigma_lin, rel=0.10)
    sat = [r.block_states[-1, 2] for r in res]  # the hinge moment's saturation clock
    assert max(sat) == 0.0  # no saturation at sigma = 1 m/s: the linear regime


def test_anti_windup_keeps_a_saturating_mission_flying():
    """A hinge motor limited to 1.5 x the level trim moment saturates in the 2 g pull-up; the
    unprotected controller's integrator winds up and holds n_z ~ 1.3 g into the zero-g arc,
    the protected one enters it within 0.1 g and keeps its RMS below 0.03 g."""
    _, _, tr0 = case(airspeed=100.0, altitude=1500.0)
    ac, model, tr = case(hinge_limit=1.5 * tr0.hinge_moment, airspeed=100.0, altitude=1500.0)
    ctrl = pi_design(ac, model, tr)
    bare = dataclasses.replace(ctrl, meta={**ctrl.meta, "anti_windup": "none"})
    sat_index = loop.N_AUG - 14 + 2  # the hinge moment's saturation clock
    out = {}
    for k in (ctrl, bare):
        r = fw.fly_mission(fw.MissionSpec(aircraft=ac, controller=k))
        assert r.completed
        out[k.meta.get("anti_windup", "observer")] = (r.metrics, r.controller_states[-1,
                                                                                     sat_index])
    (m_aw, sat_aw), (m_none, sat_none) = out["observer"], out["none"]
    assert sat_aw > 5.0 and sat_none > 5.0  # both saturate
    assert m_none["arc_peak_nz_g"] > 1.0  # wound up
    assert m_aw["arc_peak_nz_g"] < 0.1 and m_aw["arc_rms_nz_g"] < 0.03


def _no_flight(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("flown")

    monkeypatch.setattr(loop, "dopri5_run", refuse)
    monkeypatch.setattr(loop, "rk4_run", refuse)


def test_refusals_are_named_and_nothing_flies(pi, tmp_path, monkeypatch):
    ac, model, tr, ctrl = pi
    _no_flight(monkeypatch)
    other = ac.replace(**{"limits.hinge_moment": 900.0})
    with pytest.raises(ControllerMismatchError, match="designed for aircraft"):
        fw.simulate(fw.FreeWing(other), tr.state, 1.0, controllers=[ctrl], inputs=tr.inputs)
    with pytest.raises(ControllerMismatchError):
        fw.MissionSpec(aircraft=other, controller=ctrl)
    data = ctrl.as_dict()
    data["measurements"] = ["n_z", "pitch_rate"]
    path = tmp_path / "renamed.json"
    path.write_text(__import__("json").dumps(data))
    with pytest.raises(ControllerSignalError, match="pitch_rate"):
        fw.simulate(model, tr.state, 1.0, controllers=[path], inputs=tr.inputs)
    unstable = pi_design(ac, model, tr, kp_nz=-3.0, ki_nz=-10.0, name="positive feedback")
    with pytest.raises(ControllerUnstableError, match="positive feedback.*unstable at the start"):
        fw.simulate(model, tr.state, 1.0, controllers=[unstable], inputs=tr.inputs)
    with pytest.raises(ControllerError, match="paper loop"):
        fw.simulate(model, tr.state, 1.0, controllers=[ctrl, fw.NzController()],
                    inputs=tr.inputs)


def test_file_controller_flies_as_the_object(pi, tmp_path):
    """A controller read back from its file flies bit for bit as the object."""
    ac, model, tr, ctrl = pi
    path = ctrl.to_file(tmp_path / "controller.json")
    a = fw.simulate(model, tr.state, 1.0, controllers=[ctrl], inputs=tr.inputs, method="rk4",
                    dt=0.01, gust=np.array([[0.0, 0.0, 0.5]]))  # fmt: skip
    b = fw.simulate(model, tr.state, 1.0, controllers=[StateSpaceController.from_file(path, ac)],
                    inputs=tr.inputs, method="rk4", dt=0.01, gust=np.array([[0.0, 0.0, 0.5]]))
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.controller_states, b.controller_states)
    np.testing.assert_array_equal(a.block_states, b.block_states)


def test_scheduled_controller_interpolates_in_the_loop(pi):
    """A controller scheduled on airspeed (120 and 180 m/s) and n_set (0 and 1 g), its output
    held at the trim moment beside the paper's alpha loop: in the compiled loop its state rate
    x' = -x + B(V, n) (q - q_trim(V, n)) equals the bilinear blend of the points
    (:meth:`StateSpaceController.point_at`) at the airspeed and set-point of the instant."""
    ac, model, tr, ctrl = pi
    points = []
    for v, n, k, qt in ((120.0, 0.0, 1.0, 0.01), (180.0, 0.0, 3.0, 0.03),
                        (120.0, 1.0, 2.0, 0.0), (180.0, 1.0, 7.0, 0.02)):
        points.append(fw.DesignPoint(v, n, 0.0, [[-1.0]], [[k]], [[0.0]], [[0.0]],
                                     {"q": qt}, {"hinge_moment": tr.hinge_moment}))
    sched = fw.StateSpaceController(name="scheduled", measurements=("q",),
                                    commands=("hinge_moment",), points=tuple(points),
                                    aircraft_name=ac.name,
                                    aircraft_fingerprint=ac.content_hash())  # fmt: skip
    for n_set in (1.0, 0.4):
        run = prepare(model, tr.state, 1.0, inputs=tr.inputs,
                      controllers=[fw.AlphaController(), sched.with_set_point(n_set)])
        y = run.y0.copy()
        y[11] = 0.05  # pitch rate, rad/s
        dy = np.empty(y.size)
        loop.augmented_rhs(0.0, y, run.cfg, dy, np.empty(loop.N_CTRL), np.zeros(N_DIAG),
                           np.empty(N_OUT))  # fmt: skip
        p = sched.point_at(tr.airspeed, n_set)
        x = y[-1]
        assert dy[-1] == pytest.approx(-x + p.B[0, 0] * (0.05 - p.measurement_trim["q"]),
                                       rel=1e-12)  # fmt: skip
