"""Nonlinear simulation: compiled RK4 loop vs a pure-Python RK4 and vs the adaptive reference,
end conditions, gusts, result files."""

import math

import numpy as np
import pytest

import freewing as fw
from freewing.analysis.trim import trim
from freewing.control import AlphaController, NzController, with_wing_damping
from freewing.core.aero import N_CTRL
from freewing.core.rhs import G0, OUTPUTS
from freewing.environment import Dryden
from freewing.scenarios import CASES, run_scenario
from freewing.simulation import DEFAULT_DT, EndConditions, SimulationResult, simulate
from freewing.simulation.loop import gust_at

AC = fw.Aircraft.reference()


@pytest.fixture(scope="module")
def level():
    """(damped model with thrust = drag, trim) at 150 m/s, sea level."""
    model = fw.FreeWing(AC)
    tr = trim(model, airspeed=150.0, alpha=0.0)
    damped = with_wing_damping(model.variant(thrust_cancels_drag=True), 20.0, tr.state,
                               tr.inputs)
    return damped, tr


def python_rk4(model, y0, dt, n, u_open, a, nz, gust, gdt, delay):
    """Independent pure-Python RK4 of the closed loop: the controller laws written out here,
    the plant through the public FreeWing.evaluate, the gust by np.interp."""
    lo, hi, rate = a.limits(AC)
    m_lim = nz.limit(AC)
    tg = gdt * np.arange(len(gust))

    def wind(t):
        return tuple(np.interp(t, tg, gust[:, c]) for c in range(3))

    def f(t, y):
        z = y[14:]
        m_cmd = u_open[2] + nz.kp * (nz.nz_ref - z[2]) * G0 + nz.ki * z[3]
        inp = fw.Inputs(elevator=z[1], thrust=u_open[1], hinge_moment=min(max(m_cmd, -m_lim),
                        m_lim), gust=wind(t), gust_tail=wind(t - delay))  # fmt: skip
        xdot, out = model.evaluate(y[:14], inp)
        alpha = math.atan2(y[9], y[7]) if a.measurement == "inertial" else out["alpha"]
        e = a.alpha_ref - alpha
        d_cmd = u_open[0] - (a.kp * e + a.ki * z[0])
        servo = min(max((min(max(d_cmd, lo), hi) - z[1]) / a.servo_tau, -rate), rate)
        e_n = (nz.nz_ref - z[2]) * G0
        return np.concatenate([xdot, [e, servo, (out["n_z"] - z[2]) / nz.sensor_tau, e_n]])

    y = np.array(y0, float)
    ys = [y]
    for k in range(n):
        t = k * dt
        k1 = f(t, y)
        k2 = f(t + dt / 2, y + dt / 2 * k1)
        k3 = f(t + dt / 2, y + dt / 2 * k2)
        k4 = f(t + dt, y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ys.append(y)
    return np.array(ys)


@pytest.mark.parametrize("measurement", ["inertial", "air"])
def test_compiled_loop_equals_python_rk4(level, measurement):
    model, tr = level
    x0 = tr.state.copy()
    x0[4] = math.pi / 3
    gdt = 0.004  # not a multiple of dt: real interpolation
    gust = Dryden(sigma=3.0).sample(0.2, gdt, seed=7)
    inputs = fw.Inputs(elevator=tr.elevator, hinge_moment=5.0)
    a = AlphaController(alpha_ref=0.002, measurement=measurement)
    nz = NzController(nz_ref=0.1)
    n, dt = 40, DEFAULT_DT
    res = simulate(model, x0, n * dt, dt=dt, controllers=[a, nz], inputs=inputs, gust=gust,
                   gust_dt=gdt, method="rk4")
    assert res.end_reason == "completed" and len(res.time) == n + 1
    delay = model.arrays.ap[19] / 150.0
    ref = python_rk4(model, np.concatenate([x0, res.controller_states[0, :4]]), dt, n,
                     inputs.as_array(), a, nz, gust, gdt, delay)
    got = np.hstack([res.states, res.controller_states[:, :4]])  # the paper's four
    # the loops that are off (elevator n_z, lateral) keep their initial states
    assert np.ptp(res.controller_states[:, 4:], axis=0).max() == 0.0
    scale = np.maximum(np.abs(ref).max(axis=0), 1.0)
    np.testing.assert_array_less(np.abs(got - ref).max(axis=0) / scale, 1e-12)
    assert np.ptp(res.controls["hinge_moment"]) > 1.0  # the loops were active


def _max_relative_error(res, ref):
    """max over every recorded signal of max_t |res - ref| / max_t |ref| (floor 1e-12)."""
    assert np.array_equal(res.time, ref.time)
    worst = {}
    for name in ["time", *fw.STATE_NAMES, *res.controls, *OUTPUTS, "alpha_integral",
                 "elevator_servo", "n_z_sensor", "n_z_integral"]:
        a, b = (res.time, ref.time) if name == "time" else (res[name], ref[name])
        worst[name] = np.abs(a - b).max() / max(np.abs(b).max(), 1e-12)
    return worst


@pytest.mark.parametrize("scenario", ["zero-g", "partial-g"])
@pytest.mark.parametrize("case", CASES)
def test_rk4_agrees_with_adaptive_at_default_step(scenario, case):
    rk4 = run_scenario(scenario, control=case, method="rk4", dt=DEFAULT_DT)
    ref = run_scenario(scenario, control=case, method="adaptive", dt=DEFAULT_DT)
    assert rk4.end_reason == ref.end_reason == "completed"
    worst = _max_relative_error(rk4, ref)
    name = max(worst, key=worst.get)
    assert worst[name] < 1e-6, (name, worst[name])


def test_ground_impact_ends_with_finite_data(level):
    model, _ = level
    tr = trim(fw.FreeWing(AC), airspeed=150.0, altitude=300.0, alpha=0.0)
    x0 = tr.state.copy()
    x0[4] = -0.3  # dive
    for method in ("rk4", "dopri5", "adaptive"):
        res = simulate(model, x0, 60.0, inputs=tr.inputs, method=method)
        assert res.end_reason == "ground", res.end_message
        assert res.end_time < 10.0
        assert np.all(np.isfinite(res.states)) and np.all(np.isfinite(res["n_z"]))
        assert res["altitude"][-2] > 0.0 >= res["altitude"][-1] - 1e-9
    assert res["altitude"][-1] == pytest.approx(0.0, abs=1e-6)  # adaptive: located exactly
    floor = simulate(model, x0, 60.0, inputs=tr.inputs, end=EndConditions(floor=200.0))
    assert floor.end_reason == "ground" and floor.end_time < res.end_time


def test_divergence_ends_at_a_limit_with_finite_data(level):
    """The paper's K_P = 5 with a 0.05 s servo diverges: the run ends at the attitude limit."""
    model, tr = level
    x0 = tr.state.copy()
    x0[11] = 0.01
    runs = [simulate(model, x0, 20.0, controllers=[AlphaController(servo_tau=0.05)],
                     inputs=tr.inputs, method=m, dt=DEFAULT_DT)
            for m in ("rk4", "dopri5", "adaptive")]  # fmt: skip
    for res in runs:
        assert res.end_reason == "fuselage-alpha", res.end_message
        assert np.all(np.isfinite(res.states)) and np.all(np.isfinite(res["alpha"]))
        assert abs(res["alpha"][-1]) >= math.radians(20.0) - 1e-9
        assert abs(res["alpha"][-2]) < math.radians(20.0)
    assert runs[0].end_time == pytest.approx(runs[2].end_time, abs=2 * DEFAULT_DT)
    assert runs[1].end_time == pytest.approx(runs[2].end_time, abs=2 * DEFAULT_DT)


def test_non_finite_right_hand_side_ends_the_run(level):
    model, tr = level
    gust = np.zeros((400, 3))
    gust[200:, 2] = 1e200  # finite samples that overflow the aerodynamic forces
    for method in ("rk4", "dopri5", "adaptive"):
        res = simulate(model, tr.state, 1.0, dt=1 / 400, inputs=tr.inputs, gust=gust,
                       method=method)
        assert res.end_reason == "non-finite"
        assert 0.45 < res.end_time < 0.5
        assert all(np.all(np.isfinite(v)) for v in res.outputs.values())


def test_stall_margin_event(level):
    model, tr = level
    end = EndConditions()
    vs = end.stall_speed(model, 0.0)
    assert 30.0 < vs < 70.0  # 250 kg, 1.9 m^2, C_L,max ~ 1
    x0 = tr.state.copy()
    x0[4] = 1.4  # steep climb, thrust = drag only (at 69 deg it pushes over at 59 m/s)
    res = simulate(model, x0, 30.0, inputs=fw.Inputs(elevator=tr.elevator))
    assert res.end_reason == "airspeed"
    assert res["airspeed"][-1] <= 1.2 * vs < res["airspeed"][-2]
    off = simulate(model, x0, 1.0, inputs=fw.Inputs(elevator=tr.elevator),
                   end=EndConditions(min_airspeed=0.0, attitude_limits=False))
    assert off.end_reason == "completed"


def test_gust_interpolation_and_tail_delay(level):
    rec = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [3.0, 2.0, 1.0]])
    out = np.zeros(N_CTRL)  # a control vector: wing gust at 3:6, tail gust at 6:9
    gust_at(rec, 0.5, 0.25, out, 3)
    np.testing.assert_allclose(out[3:6], [0.5, 1.0, 1.5])
    out[:] = 0.0
    gust_at(rec, 0.5, 7.0, out, 6)  # held after the record
    np.testing.assert_allclose(out[6:9], rec[-1])
    model, tr = level
    step = np.zeros((2001, 3))
    step[400:, 2] = 2.0  # 2 m/s down-gust from t = 0.5 s
    res = simulate(model, tr.state, 0.6, dt=DEFAULT_DT, inputs=tr.inputs, gust=step)
    wing = model.arrays.ap[19] / 150.0
    assert 0.01 < wing < 0.02  # ~2 m / 150 m/s
    delayed = simulate(model, tr.state, 0.6, dt=DEFAULT_DT, inputs=tr.inputs, gust=step,
                       tail_delay=0.0)
    k = np.searchsorted(res.time, 0.5 + wing / 2)
    assert res["alpha"][k] == pytest.approx(delayed["alpha"][k], abs=1e-4)  # same wing gust
    assert not np.allclose(res["q"][k:k + 20], delayed["q"][k:k + 20])  # tail sees it later


def test_dryden_gust_is_reproducible(level):
    model, tr = level
    turb = Dryden(sigma=1.0, airspeed=150.0)
    a = simulate(model, tr.state, 1.0, inputs=tr.inputs, gust=turb, seed=3)
    b = simulate(model, tr.state, 1.0, inputs=tr.inputs, gust=turb, seed=3)
    c = simulate(model, tr.state, 1.0, inputs=tr.inputs)
    np.testing.assert_array_equal(a.states, b.states)
    assert np.abs(a["n_z"] - c["n_z"]).max() > 1e-3
    with pytest.raises(ValueError, match="seed"):
        simulate(model, tr.state, 1.0, gust=turb)


def test_result_round_trip(tmp_path, level):
    model, tr = level
    res = simulate(model, tr.state, 0.2, controllers=[AlphaController(), NzController(nz_ref=1)],
                   inputs=tr.inputs)
    res.metrics = {"settling_time_s": None, "rms_deviation_g": 0.001}
    frame = res.to_frame()
    assert len(frame) == len(res.time) and "d_w" in frame and "n_z" in frame
    for suffix in (".csv", ".parquet"):
        path = getattr(res, f"to_{suffix[1:]}")(tmp_path / f"run{suffix}")
        back = SimulationResult.read(path)
        for field in ("time", "states", "controller_states", "state_derivatives"):
            np.testing.assert_array_equal(getattr(back, field), getattr(res, field))
        for group in ("controls", "outputs"):
            for k, v in getattr(res, group).items():
                np.testing.assert_array_equal(getattr(back, group)[k], v)
        assert (back.end_reason, back.end_message, back.method, back.dt, back.metrics) == (
            res.end_reason, res.end_message, res.method, res.dt, res.metrics)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.parquet"]


def test_step_and_argument_checks(level):
    model, tr = level
    res = simulate(model, tr.state, 0.01, dt=0.003, inputs=tr.inputs)
    assert res.time[-1] == pytest.approx(0.01) and res.dt <= 0.003
    assert np.allclose(np.diff(res.time), res.dt)
    with pytest.raises(ValueError, match="method"):
        simulate(model, tr.state, 1.0, method="euler")
    with pytest.raises(ValueError, match="gust"):
        simulate(model, tr.state, 1.0, gust=np.zeros((5, 2)))
    with pytest.raises(ValueError, match="altitude"):
        bad = tr.state.copy()
        bad[2] = -30000.0
        simulate(model, bad, 1.0)
    with pytest.raises(TypeError, match="controllers"):
        simulate(model, tr.state, 1.0, controllers=[AlphaController(), AlphaController()])
    with pytest.raises(KeyError):
        res["nonsense"]
