"""Issue 31: the stepping simulator ``fw.Stepper`` against ``fw.simulate`` on the same control
history (with and without Dryden gusts), its sensors against independent formulations (finite
differences of the IMU point's path, scipy's rotations), saturation and bad input."""

from __future__ import annotations

import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import freewing as fw
from freewing.simulation.stepper import StepperError

DT = 1.0 / 400.0


@pytest.fixture(scope="module")
def setup():
    model = fw.FreeWing(fw.Aircraft.reference())
    tr = fw.trim(model, airspeed=100.0, altitude=1500.0)
    return model, tr


def _history(tr, n):
    """A piecewise-constant elevator and hinge-moment history: a new value every 40 steps."""
    rng = np.random.default_rng(3)
    blocks = n // 40
    de = tr.elevator + np.repeat(rng.uniform(-0.02, 0.02, blocks), 40)
    dm = tr.hinge_moment + np.repeat(rng.uniform(-20.0, 20.0, blocks), 40)
    return de, dm


def _simulate_segments(model, tr, de, dm, **kw):
    """fw.simulate (RK4 at DT) flown segment by segment with each block's held inputs."""
    x = tr.state
    states = [x]
    for k in range(0, len(de), 40):
        inputs = fw.Inputs(elevator=de[k], thrust=tr.thrust, hinge_moment=dm[k])
        res = fw.simulate(model, x, 40 * DT, dt=DT, inputs=inputs, method="rk4", **kw)
        states += list(res.states[1:])
        x = res.states[-1]
    return np.array(states)


def test_stepper_matches_simulate_on_the_same_control_history(setup):
    model, tr = setup
    de, dm = _history(tr, 400)
    st = fw.Stepper(model, tr)
    got = [tr.state]
    for k in range(len(de)):
        got.append(st.step(DT, {"elevator": de[k], "hinge_moment": dm[k]}).state)
    got = np.array(got)
    ref = _simulate_segments(model, tr, de, dm)
    scale = np.ptp(ref, axis=0) + 1e-9
    assert np.max(np.abs(got - ref) / scale) < 1e-9  # the same RK4 over the same model
    # and an independent integrator: error-controlled DOPRI5 at tight tolerance, segment-wise
    x, worst = tr.state, 0.0
    for k in range(0, len(de), 40):
        res = fw.simulate(model, x, 40 * DT, inputs=fw.Inputs(elevator=de[k], thrust=tr.thrust,
                          hinge_moment=dm[k]), rtol=1e-10, atol=1e-12, dt=40 * DT)
        x = res.states[-1]
        worst = max(worst, float(np.max(np.abs(x - got[k + 40]) / scale)))
    assert worst < 1e-6


def test_substeps_equal_short_steps(setup):
    model, tr = setup
    a = fw.Stepper(model, tr, max_step=DT)
    b = fw.Stepper(model, tr, max_step=DT)
    cmd = {"elevator": tr.elevator + 0.01}
    for _ in range(8):
        sa = a.step(DT, cmd)
    sb = b.step(8 * DT, cmd)  # 8 substeps of DT inside one call
    np.testing.assert_allclose(sb.state, sa.state, rtol=1e-12, atol=1e-12)
    assert sb.time == pytest.approx(sa.time)


def test_stepper_matches_simulate_in_dryden_turbulence(setup):
    model, tr = setup
    gust = fw.Dryden(length_scale=300.0, sigma=3.0, airspeed=100.0)
    st = fw.Stepper(model, tr, gust=gust, seed=11, max_step=DT)
    n = 2400  # longer than one chunk of the running record (2048 samples)
    got = np.array([tr.state] + [st.step(DT).state for _ in range(n)])
    res = fw.simulate(model, tr.state, n * DT, dt=DT, inputs=tr.inputs, method="rk4", gust=gust,
                      seed=11)
    scale = np.ptp(res.states, axis=0) + 1e-9
    assert np.max(np.abs(got - res.states) / scale) < 1e-9


def test_trimmed_flight_stays_level_and_the_imu_reads_minus_g(setup):
    model, tr = setup
    st = fw.Stepper(model, tr)
    for _ in range(800):
        s = st.step()
    assert abs(s.state[9] - tr.state[9]) < 1e-5 and abs(s.gyro[1]) < 1e-6
    assert abs(s.position[2] - tr.state[2]) < 1e-3  # level: the altitude holds
    # steady level flight: the cg does not accelerate, so the specific force is -g (body z)
    np.testing.assert_allclose(s.accel, [0.0, 0.0, -model.g], atol=1e-5)
    assert s.airspeed == pytest.approx(100.0, abs=1e-4)


def test_imu_at_an_offset_point_matches_its_path(setup):
    """The specific force at an offset IMU equals the second derivative of that point's NED path
    (central differences) minus gravity, turned into fuselage axes."""
    model, tr = setup
    r = np.array([1.2, 0.3, -0.2])
    st = fw.Stepper(model, tr, imu_position=r, max_step=1e-4)
    samples = [st.step(1e-3, {"elevator": tr.elevator + 0.05, "aileron": 0.05})
               for _ in range(300)]
    pts = np.array([s.position + Rotation.from_euler("ZYX", s.euler[::-1]).apply(r)
                    for s in samples])
    h = 1e-3
    acc_ned = (pts[2:] - 2 * pts[1:-1] + pts[:-2]) / h**2
    mid = samples[1:-1]
    for k in (50, 150, 290):
        s = mid[k]
        f_ned = acc_ned[k] - np.array([0.0, 0.0, model.g])
        f_body = Rotation.from_euler("ZYX", s.euler[::-1]).inv().apply(f_ned)
        np.testing.assert_allclose(s.accel, f_body, atol=2e-3 * np.linalg.norm(f_body))


def test_quaternion_and_velocity_are_the_attitudes_and_path(setup):
    model, tr = setup
    st = fw.Stepper(model, tr)
    for _ in range(200):
        s = st.step(DT, {"aileron": 0.1, "rudder": 0.05, "elevator": tr.elevator - 0.03})
    w, x, y, z = s.quaternion
    ref = Rotation.from_euler("ZYX", s.euler[::-1])
    np.testing.assert_allclose(Rotation.from_quat([x, y, z, w]).as_matrix(), ref.as_matrix(),
                               atol=1e-12)
    np.testing.assert_allclose(s.velocity, ref.apply(s.state[7:10]), atol=1e-9)


def test_air_data_point_in_a_held_wind(setup):
    model, tr = setup
    r = np.array([2.0, 0.0, 0.0])
    st = fw.Stepper(model, tr, wind=(-10.0, 0.0, 0.0), air_data_position=r)  # 10 m/s headwind
    s = st.step(DT)
    v_air = s.state[7:10] + np.cross(s.gyro, r) - Rotation.from_euler(
        "ZYX", s.euler[::-1]).inv().apply([-10.0, 0.0, 0.0])
    np.testing.assert_allclose(s.air_velocity, v_air, atol=1e-12)
    assert s.airspeed == pytest.approx(np.linalg.norm(v_air))
    assert s.alpha == pytest.approx(np.arctan2(v_air[2], v_air[0]))


def test_commands_saturate_at_the_aircraft_limits(setup):
    model, tr = setup
    st = fw.Stepper(model, tr)
    s = st.step(DT, {"elevator": 1.0, "thrust": -50.0})
    assert s.controls["elevator"] == pytest.approx(np.radians(25.0))
    assert s.controls["thrust"] == 0.0 and s.saturated
    assert not st.step(DT, {"elevator": tr.elevator, "thrust": tr.thrust}).saturated


def test_bad_input_is_a_clear_error(setup):
    model, tr = setup
    st = fw.Stepper(model, tr)
    with pytest.raises(fw.ConfigError, match="flap"):
        st.step(DT, {"flap": 0.1})
    with pytest.raises(fw.ConfigError, match="dt"):
        st.step(0.0)
    with pytest.raises(fw.ConfigError, match="finite"):
        st.step(DT, np.array([np.nan, 0, 0, 0, 0]))
    with pytest.raises(fw.ConfigError, match="seed"):
        fw.Stepper(model, tr, gust=fw.Dryden())
    low = tr.state.copy()
    low[2] = 1999.0  # 1999 m below sea level, a step above the atmosphere model's floor
    low[9] = 300.0  # diving down at 300 m/s
    dive = fw.Stepper(model, low)
    with pytest.raises(StepperError, match="atmosphere"):
        for _ in range(100):
            dive.step(DT)
    assert np.all(np.isfinite(dive.x)) and -dive.x[2] >= -2000.0  # the last good state kept


def test_pacing_holds_the_steps_to_the_clock(setup):
    model, tr = setup
    st = fw.Stepper(model, tr, pace=20.0)  # twenty times real time
    t0 = time.perf_counter()
    for _ in range(40):
        st.step(DT)
    # a lower bound only (sleeping can only make it later): 40 steps of DT at 20x real time
    assert time.perf_counter() - t0 >= 40 * DT / 20.0 * 0.95
    assert st.overruns >= 0 and st.max_lag >= 0.0
