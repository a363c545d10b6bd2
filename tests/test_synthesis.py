"""Issue 26: the generalized plant, the designs against the full-information bound, margins,
controller files. Physics is checked against independent routes: ``freewing variance`` (its
own closed loop and Lyapunov/PSD), a long simulation of the linear loop, the optimality of
the bound, python-control's ``disk_margins``."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy.linalg import expm

import freewing as fw
from freewing.synthesis import designs as ds
from freewing.synthesis import generalized_plant
from freewing.synthesis import verdicts as vd


@pytest.fixture(scope="module")
def setup():
    ac = fw.Aircraft.reference()
    model = fw.FreeWing(ac)
    tr = fw.trim(model, airspeed=150.0)
    return ac, model, tr


@pytest.fixture(scope="module")
def design_plant(setup):
    ac, model, tr = setup
    return generalized_plant(model, tr, pade=(2, 1))


def _paper_loops():
    ca, cn = fw.AlphaController().state_space(), fw.NzController().state_space()
    K = control.append(ca, cn)
    return control.ss(K.A, K.B, K.C, K.D, inputs=["alpha_inertial", "n_z"],
                      outputs=["elevator", "hinge_moment"], name="paper")


def test_paper_pi_reproduces_freewing_variance(setup):
    """The plant with the paper's idealisations, closed with Table 2's loops, gives the
    n_x and n_z variances of ``freewing variance`` (free+alpha+nz, u and w gusts)."""
    from freewing.analysis.spectra import gust_models, variance_table

    ac, model, tr = setup
    gp = generalized_plant(model, tr, actuators="paper", sensors="exact")
    r = vd.rms(vd.closed_loop(gp, _paper_loops()))
    rows = [x for x in variance_table(gust_models(ac))
            if x["configuration"] == "free+alpha+nz"]
    for out, key in (("payload_n_z", "var_nz_psd"), ("payload_n_x", "var_nx_psd")):
        assert r[out] ** 2 == pytest.approx(sum(x[key] for x in rows), rel=5e-3)


def test_paper_pi_closed_loop_eigenvalues(setup):
    """Every eigenvalue of fw.linearize's longitudinal model closed with the two PI loops
    (analysis.spectra.closed_loop) is an eigenvalue of the generalized plant's loop."""
    from freewing.analysis import closed_loop, linearize, longitudinal

    ac, model, tr = setup
    damped = fw.with_wing_damping(model, 20.0, tr.state, tr.inputs)
    ref = closed_loop(longitudinal(linearize(damped, tr)), [
        fw.AlphaController().state_space(), fw.NzController().state_space()],
        ["w_gust"], ["n_z"])
    gp = generalized_plant(model, tr, actuators="paper", sensors="exact")
    ours = np.linalg.eigvals(vd.closed_loop(gp, _paper_loops()).A)
    for lam in np.linalg.eigvals(ref.A):
        assert np.min(np.abs(ours - lam)) <= 1e-6 * max(1.0, abs(lam))


def test_plant_uses_the_model_states(design_plant):
    """The airframe block carries the model's own longitudinal states (never a fixed 14)."""
    gp = design_plant
    for s in ("theta", "theta_w", "u", "w", "q", "s"):
        assert s in gp.system.state_labels
    assert not {"x", "y", "psi", "v", "p", "r", "phi"} & set(gp.system.state_labels)


def _discretized(A, B, dt, halvings=12):
    """(Ad, Qd) of x' = A x + B n (unit white n) over dt, exact (Van Loan, IEEE TAC 23(3),
    1978) on dt / 2^halvings, then doubled: Ad(2h) = Ad(h)^2, Qd(2h) = Qd(h) + Ad(h) Qd(h)
    Ad(h)^T (the loop's fast poles would overflow expm(-A dt))."""
    k = A.shape[0]
    h = dt / 2**halvings
    M = np.zeros((2 * k, 2 * k))
    M[:k, :k], M[:k, k:], M[k:, k:] = -A, B @ B.T, A.T
    E = expm(M * h)
    Ad = E[k:, k:].T
    Qd = Ad @ E[:k, k:]
    for _ in range(halvings):
        Qd = Qd + Ad @ Qd @ Ad.T
        Ad = Ad @ Ad
    return Ad, 0.5 * (Qd + Qd.T)


def _simulated_sigma(cl, output, dt, n, seed=1, batches=40):
    """sigma of ``output`` of a linear loop driven by unit white noise, sampled exactly
    (x_k+1 = Ad x_k + q_k, q_k ~ N(0, Qd)) from rest, and its 99 % batch-means interval."""
    Ad, Qd = _discretized(np.asarray(cl.A), np.asarray(cl.B), dt)
    w, V = np.linalg.eigh(Qd)
    Lq = V * np.sqrt(np.clip(w, 0.0, None))
    c = cl.C[cl.output_labels.index(output)]
    rng = np.random.default_rng(seed)
    x = np.zeros(Ad.shape[0])
    y = np.empty(n)
    noise = rng.standard_normal((n, Ad.shape[0])) @ Lq.T
    for i in range(n):
        x = Ad @ x + noise[i]
        y[i] = c @ x
    y = y[n // 10:]
    means = (y.reshape(batches, -1) ** 2).mean(axis=1)
    half = 2.7 * means.std(ddof=1) / math.sqrt(batches)
    return math.sqrt(means.mean()), math.sqrt(max(means.mean() - half, 0)), math.sqrt(
        means.mean() + half)


def test_bound_lyapunov_equals_long_simulation(design_plant):
    """sigma(n_z) of the full-information H2 optimum by Lyapunov lies in the 99 % interval of
    a long exact-discretisation simulation of the same linear loop."""
    cl = ds.bound(design_plant)
    sigma = vd.rms(cl)["payload_n_z"]
    _, lo, hi = _simulated_sigma(cl, "payload_n_z", dt=0.01, n=100_000)
    assert lo <= sigma <= hi


def test_no_design_beats_the_bound(design_plant):
    """J of every synthesised output-feedback design is at least the full-information
    optimum's, and the observer-form LQG equals h2syn's optimum (two routes to the H2
    optimum)."""
    gp = design_plant
    s = ds.scales(gp)
    rb = vd.rms(ds.bound(gp))
    J_bound = sum((w * rb[k]) ** 2 for k, w in s.items())
    J = {}
    for name, K in (("lqg", ds.lqg(gp)), ("h2", ds.h2(gp)), ("ltr", ds.lqg(gp, recovery=0.01)),
                    ("pi", ds.pi(ds.PI_START))):
        J[name] = vd.verdict(gp, K, s, margins=False).cost
        assert J[name] >= J_bound * (1 - 1e-9), name
    assert J["lqg"] == pytest.approx(J["h2"], rel=1e-3)


def test_paper_pi_on_a_30_rad_s_servo_is_reported_unstable(design_plant):
    assert design_plant.aircraft.actuators.elevator.bandwidth_rad_s == 30.0
    v = vd.verdict(design_plant, ds.paper_pi(), ds.scales(design_plant))
    assert not v.stable and v.worst_eigenvalue.real > 0.0
    assert math.isinf(v.rms["payload_n_z"]) and not v.margins_met


def test_disk_margin_equals_python_control(design_plant):
    """The loop-at-a-time margins from frequency responses equal control.disk_margins on
    the same loop built as a StateSpace."""
    K = ds.lqg(design_plant, recovery=0.01)
    ours = vd.loop_margins(design_plant, K)
    for where, name in (("input", "hinge_moment"), ("output", "n_z")):
        L = vd.loop_transfer(design_plant, K, where, name)
        dm, dgm, dpm = control.disk_margins(L, vd.MARGIN_GRID)
        m = ours[f"{where}:{name}"]
        assert m["disk_margin"] == pytest.approx(float(dm), rel=1e-5)
        assert m["phase_margin_deg"] == pytest.approx(float(dpm), rel=1e-5)


def test_actuator_without_headroom_is_a_named_error(setup, design_plant):
    ac, model, tr = setup
    tight = ac.replace(**{"limits.hinge_moment": abs(tr.hinge_moment) * 0.5})
    gp = generalized_plant(fw.FreeWing(tight), tr, pade=(2, 1))
    with pytest.raises(ds.ActuatorLimitError, match="hinge_moment"):
        ds.lqg(gp)


def test_output_feedback_needs_noisy_sensors(setup):
    ac, model, tr = setup
    gp = generalized_plant(model, tr, sensors="exact", pade=(2, 1))
    with pytest.raises(ds.DesignError, match="without sensor noise"):
        ds.lqg(gp)


def test_bad_plant_settings_are_named(setup):
    ac, model, tr = setup
    with pytest.raises(fw.ConfigError, match="actuators"):
        generalized_plant(model, tr, actuators="ideal")


@pytest.fixture(scope="module")
def pi_file(setup, tmp_path_factory):
    """A small controller file (the PI structure) for the reference aircraft at 150 m/s."""
    from freewing.control.statespace import StateSpaceController

    ac, model, tr = setup
    path = tmp_path_factory.mktemp("ctrl") / "pi.json"
    StateSpaceController.from_statespace(ds.pi(ds.PI_START), name="pi", aircraft=ac,
                                         trim=tr).to_file(path)
    return path


def test_margins_of_a_file(setup, pi_file):
    from freewing.synthesis.files import margins_of_file

    doc = margins_of_file(setup[0], pi_file)
    assert set(doc["margins"]) == {"input:elevator", "input:hinge_moment", "input:thrust",
                                   "output:alpha", "output:n_z", "output:n_x"}
    assert doc["stable"] and all("met" in m for m in doc["margins"].values())


def test_controller_for_another_aircraft_is_refused(pi_file):
    from freewing.control.statespace import ControllerMismatchError
    from freewing.synthesis.files import margins_of_file

    with pytest.raises(ControllerMismatchError):
        margins_of_file(fw.Aircraft.reference("table1-swept"), pi_file)


def test_controller_with_signals_the_plant_lacks_is_refused(setup, tmp_path):
    from freewing.control.statespace import StateSpaceController
    from freewing.synthesis.files import SignalMismatchError, margins_of_file

    ac, model, tr = setup
    K = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["p"], outputs=["aileron"])
    path = tmp_path / "roll.json"
    StateSpaceController.from_statespace(K, name="roll", aircraft=ac, trim=tr).to_file(path)
    with pytest.raises(SignalMismatchError, match="p"):
        margins_of_file(ac, path)


def test_nothing_written_without_a_shipped_design(setup, tmp_path):
    """An unstable design alone (the paper's PI on the 30 rad/s servo) is not written."""
    from freewing.errors import FreewingError
    from freewing.synthesis.files import write_designs
    from freewing.synthesis.study import design_point

    res = design_point(setup[0], designs=("paper-pi",))
    assert not res.designs["paper-pi"].shipped and "unstable" in res.designs["paper-pi"].reason
    with pytest.raises(FreewingError, match="none written"):
        write_designs(res, tmp_path)
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_control_design_cli_ships_designs_with_margins(tmp_path):
    """``freewing control design``: every shipped design has 6 dB / 35 deg at every loop
    break of the accurate plant, and controller.json is one of them."""
    import json
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "freewing", "control", "design", "--json",
                        "--out", str(tmp_path)], capture_output=True, text=True, check=True)
    doc = json.loads(p.stdout)
    shipped = [d for d in doc["designs"] if d["shipped"]]
    assert shipped and doc["recommended"] in {d["name"] for d in shipped}
    for d in shipped:
        for m in d["margins"].values():
            assert m["gain_margin_db"] is None or m["gain_margin_db"] >= 6.0
            assert m["phase_margin_deg"] >= 35.0
        assert d["cost_over_bound"] >= 1.0  # no design beats the full-information optimum
    assert (tmp_path / "controller.json").is_file()


@pytest.mark.slow
def test_plant_under_the_unsteady_reading():
    """Under aero_model="unsteady" the plant carries the longitudinal lag states of
    model.state_names (not the fin's) and the bound exists."""
    model = fw.FreeWing(fw.Aircraft.reference(), aero_model="unsteady")
    gp = generalized_plant(model, fw.trim(model, airspeed=150.0), pade=(2, 1))
    lags = [s for s in model.state_names if s.startswith("lag_") and "fin" not in s]
    assert lags and set(lags) <= set(gp.system.state_labels)
    assert gp.settings["aero_model"] == "unsteady"
    assert 0.0 < vd.rms(ds.bound(gp))["payload_n_z"] < math.inf
