"""The error-controlled integrator ("dopri5", the default): accuracy against the adaptive
reference at the default rtol, convergence with rtol, the exactly integrated servo, step
budgets and end reasons (issue 12: no hang, no internal exception)."""


import numpy as np
import pytest

import freewing as fw
from freewing.analysis.study import step_responses
from freewing.analysis.trim import trim
from freewing.cli import main
from freewing.control import AlphaController, with_wing_damping
from freewing.core.aero import N_CTRL
from freewing.scenarios import CASES, run_scenario, setup
from freewing.simulation import DEFAULT_DT, simulate
from freewing.simulation.loop import _airspeed_below, _cubic_lag, _lag

AC = fw.Aircraft.reference()
SIGNALS = ("w", "q", "theta_w", "n_z")


def range_error(res, ref):
    """max over SIGNALS of max_t |res - ref| / range of ref, on res's grid (ref finer)."""
    k = round(res.dt / ref.dt)
    assert np.allclose(ref.time[::k][: len(res.time)], res.time, atol=1e-9)
    return max(np.abs(res[s] - ref[s][::k][: len(res.time)]).max() / np.ptp(ref[s])
               for s in SIGNALS)  # fmt: skip


@pytest.fixture(scope="module")
def references():
    return {(sc, case): run_scenario(sc, control=case, method="adaptive", dt=DEFAULT_DT)
            for sc in ("zero-g", "partial-g") for case in CASES}  # fmt: skip


@pytest.mark.parametrize("scenario", ["zero-g", "partial-g"])
@pytest.mark.parametrize("case", CASES)
def test_default_run_is_within_1e3_of_the_reference(references, scenario, case):
    """The issue's accuracy: w, q, theta_w and the payload n_z within 1e-3 of their range
    (measured: <= 2.6e-4 at the default rtol 1e-6); the servo integrated exactly lets the
    alpha loop's runs take steps far above its 5 ms time constant."""
    res = run_scenario(scenario, control=case)
    ref = references[scenario, case]
    assert res.method == "dopri5" and res.end_reason == ref.end_reason == "completed"
    assert range_error(res, ref) < 1e-3
    assert res.steps["accepted"] < 1000  # 30 s: mean step > 0.03 s, six times servo_tau
    m, r = res.metrics, ref.metrics
    assert m["window_end_reason"] == r["window_end_reason"]
    assert m["rms_deviation_late_g"] == pytest.approx(r["rms_deviation_late_g"], rel=0.02)


def test_error_falls_with_rtol(references):
    ref = references["zero-g", "alpha+nz"]
    errs = [range_error(run_scenario("zero-g", control="alpha+nz", rtol=rt), ref)
            for rt in (1e-4, 1e-6, 1e-8)]  # fmt: skip
    assert errs[0] > 3 * errs[1] > 9 * errs[2]
    assert errs[2] < 1e-5


def test_exact_lag_solutions():
    """_lag solves tau z' = c(s) - z exactly for quadratic c (checked against a fine RK4 of the
    same ODE); the rate limit clips the change; _cubic_lag is the cubic term's part."""
    tau, z0, H = 0.005, 0.01, 0.03
    c = (0.02, -0.4, 3.0, 25.0)

    def fine(coef):
        n, z = 30000, z0
        h = H / n

        def f(s, z):
            return (sum(a * s**i for i, a in enumerate(coef)) - z) / tau

        for i in range(n):
            s = i * h
            k1 = f(s, z)
            k2 = f(s + h / 2, z + h / 2 * k1)
            k3 = f(s + h / 2, z + h / 2 * k2)
            z += h / 6 * (k1 + 2 * k2 + 2 * k3 + f(s + h, z + h * k3))
        return z

    assert _lag(z0, H, tau, *c[:3], 1e300) == pytest.approx(fine(c[:3]), rel=1e-12)
    cubic = fine(c) - fine(c[:3])  # the response to c3 s^3 from z = 0 (linear ODE)
    assert _cubic_lag(H, tau, c[3]) == pytest.approx(cubic, rel=1e-9)
    assert _lag(z0, H, tau, 1.0, 0.0, 0.0, 0.5) == pytest.approx(z0 + 0.5 * H)  # rate-limited


def test_air_data_alpha_and_fixed_step_methods_agree(references):
    """The exact servo is used with the inertial alpha; with air-data alpha the servo goes
    through the RK stages (stability-bound step) and is as accurate."""
    sc = setup("zero-g")
    ref = simulate(sc.model, sc.x0, 10.0, dt=DEFAULT_DT, method="adaptive", inputs=sc.inputs,
                   controllers=[AlphaController(measurement="air")])  # fmt: skip
    res = simulate(sc.model, sc.x0, 10.0, inputs=sc.inputs,
                   controllers=[AlphaController(measurement="air")])  # fmt: skip
    assert range_error(res, ref) < 1e-3
    assert res.steps["accepted"] > 400  # bounded by the servo's 200 1/s: ~ 0.0165 s


@pytest.fixture(scope="module")
def level():
    model = fw.FreeWing(AC)
    tr = trim(model, airspeed=150.0, alpha=0.0)
    return with_wing_damping(model.variant(thrust_cancels_drag=True), 20.0, tr.state,
                             tr.inputs), tr  # fmt: skip


@pytest.mark.parametrize("method", ["dopri5", "rk4", "adaptive"])
def test_step_budget_ends_the_run_with_its_reason(level, method):
    model, tr = level
    res = simulate(model, tr.state, 10.0, inputs=tr.inputs, method=method, max_steps=50)
    assert res.end_reason == "step-budget", res.end_message
    assert "max_steps" in res.end_message and res.end_time < 10.0
    assert res.steps["accepted"] <= 50
    with pytest.raises(ValueError, match="max_steps"):
        simulate(model, tr.state, 1.0, method=method, max_steps=0)


@pytest.mark.parametrize("method", ["dopri5", "rk4", "adaptive"])
def test_zero_airspeed_is_an_end_reason_not_an_exception(level, method):
    """Zero fuselage airspeed (here a held tailwind equal to the flight velocity) is never
    passed to the aerodynamic kernels, which divide by it: the compiled right-hand side
    returns the reason airspeed; at the initial state simulate says so."""
    model, tr = level
    x0 = tr.state.copy()
    x0[3:6] = (0.1, 0.2, 0.3)
    v_ned = model.derivatives(x0, tr.inputs)[:3]  # ground velocity, NED
    calm = fw.Inputs(elevator=tr.elevator, gust=tuple(v_ned * 0.5))
    ok = simulate(model, x0, 0.05, inputs=calm, method=method)
    assert ok.end_reason == "completed"
    with pytest.raises(ValueError, match="airspeed is zero"):
        simulate(model, x0, 1.0, inputs=fw.Inputs(elevator=tr.elevator, gust=tuple(v_ned)),
                 method=method)  # fmt: skip
    ctrl = np.zeros(N_CTRL)
    ctrl[3:6] = v_ned
    assert _airspeed_below(x0, ctrl, True, 1e-6)
    ctrl[5] += 1e-3
    assert not _airspeed_below(x0, ctrl, True, 1e-6)
    x0[7:10] = 0.0
    assert _airspeed_below(x0, np.zeros(N_CTRL), False, 1e-6)


def test_violent_hinge_step_ends_quickly_with_a_reason():
    """Issue 12: `step --input hinge-moment --amplitude 1e6` ran for minutes; it now ends at
    the first limit it reaches, with that reason."""
    r = step_responses(AC, "hinge_moment", amplitude=1e6, t_final=5.0)["free"]
    assert r.end_reason in ("wing-alpha", "theta_w", "step-budget"), r.end_message
    assert len(r.time) < 10 and len(r.linear["q"]) == len(r.time)


def test_dive_out_of_the_atmosphere_ends_the_step_response():
    """Issue 12: `step --amplitude 0.02` dived out of the ISA kernel's range (on the earlier
    reference aircraft, from sea level): the run ends with reason atmosphere instead of a
    ValueError. The reference aircraft of issue 10 pulls out of that dive within 30 s, so the
    dive starts 100 m above the ISA kernel's floor (-2000 m); --altitude moves the trim."""
    resp = step_responses(AC, "elevator", amplitude=0.02, t_final=30.0, altitude=-1900.0)
    assert "atmosphere" in {r.end_reason for r in resp.values()}
    for r in resp.values():
        assert all(np.all(np.isfinite(v)) for v in r.nonlinear.values())
    high = step_responses(AC, "elevator", t_final=1.0, altitude=3000.0)["free"]
    assert high.end_reason == "completed"


def test_step_cli_rejects_a_zero_duration(tmp_path, capsys):
    assert main(["step", "--t-final", "0", "--out", str(tmp_path)]) == 2
    assert "--t-final" in capsys.readouterr().err
    with pytest.raises(ValueError, match="t_final"):
        step_responses(AC, "elevator", t_final=0.0)


def test_exponential_sensor_stage_is_exact_for_a_held_input():
    """The n_z sensor's exponential stages (loop._lawson_*): for a constant input n_z the lag
    tau n_m' = n_z - n_m is solved exactly at every node, at the step's end and in the dense
    output, at any step (h / tau = 25 here, far beyond the explicit stability limit 3.3), and
    the error estimate is zero; a cubic input is followed exactly by the dense output."""
    from freewing.simulation import loop

    tau, h, y0, nz = 0.02, 0.5, 0.9, 0.38
    L = -1.0 / tau
    NS = np.full(7, nz / tau)
    exact = lambda t: nz + (y0 - nz) * np.exp(-t / tau)  # noqa: E731
    for s in range(1, 7):
        assert loop._lawson_stage(y0, h, L, s, NS) == pytest.approx(exact(loop._CL[s] * h),
                                                                    abs=1e-13)  # fmt: skip
    for th in (0.1, 0.37, 0.8, 1.0):
        assert loop._lawson_dense(y0, h, L, th, NS) == pytest.approx(exact(th * h), abs=1e-13)
    assert loop._lawson_error(h, L, NS) == 0.0
    # a cubic input is followed exactly by the dense output (stage inputs on the cubic)
    from scipy.integrate import solve_ivp

    cub = lambda t: 0.2 + 3.0 * t - 4.0 * t**2 + 5.0 * t**3  # noqa: E731
    Nc = np.array([cub(c * h) for c in loop._CL]) / tau
    for th in (0.25, 0.6, 0.95):
        ref = solve_ivp(lambda t, z: (cub(t) - z) / tau, (0.0, th * h), [y0], rtol=1e-12,
                        atol=1e-14).y[0, -1]  # fmt: skip
        assert loop._lawson_dense(y0, h, L, th, Nc) == pytest.approx(ref, abs=1e-9)
    # with L = 0 the stage is the plain tableau's: y0 + h sum_j a_sj N_j
    N = np.linspace(1.0, 2.0, 7)
    assert loop._lawson_stage(y0, h, 0.0, 4, N) == pytest.approx(
        y0 + h * float(loop._AL[4] @ N), abs=1e-13)


def test_fast_n_z_sensor_does_not_bound_the_step(references):
    """A 5 ms n_z sensor (tau = 5 ms; 2163 steps over 30 s before the sensor was integrated
    exactly, the explicit stability limit) flies in 40 % fewer steps, within 1e-3 of the
    adaptive reference of the same loop (measured: 1298 steps; the loop gain on the sensor,
    explicit, still binds)."""
    import dataclasses

    sc = setup("zero-g")
    alpha, nz = sc.controllers("alpha+nz")
    ctr = (alpha, dataclasses.replace(nz, sensor_tau=0.005))
    fast = simulate(sc.model, sc.x0, 30.0, controllers=ctr, inputs=sc.inputs)
    ref = simulate(sc.model, sc.x0, 30.0, dt=DEFAULT_DT, controllers=ctr, inputs=sc.inputs,
                   method="adaptive")  # fmt: skip
    assert fast.steps["accepted"] < 1600
    assert range_error(fast, ref) < 1e-3
