"""Lateral controllers: n_y nulled with the rudder, wings held level with the ailerons, in level
flight and on the zero-g arc (flown by freewing.simulate, RK4); their python-control models;
anti-windup; symmetric flight unchanged by them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freewing.analysis.lateral_modes import closed_lateral_loop
from freewing.analysis.linearize import linearize
from freewing.analysis.study import free_and_fixed
from freewing.config import Aircraft
from freewing.control import AlphaController, NzController
from freewing.control.lateral import (
    LP,
    SideForceController,
    WingsLevelController,
    lateral_rates,
    pack_lateral,
)
from freewing.scenarios.reduced_g import setup
from freewing.simulation import simulate

LATERAL = (SideForceController(), WingsLevelController())


def simulate_lateral(model, x0, t_final, inputs, controllers, dt=0.002):
    """The closed loop with the given controllers, fixed-step RK4 at dt."""
    return simulate(model, x0, t_final, dt=dt, controllers=controllers, inputs=inputs,
                    method="rk4")


def _settled(run, limit=0.01):
    """Time (s) after which |n_y| stays within ``limit`` g."""
    bad = np.flatnonzero(np.abs(run["n_y"]) > limit)
    return 0.0 if bad.size == 0 else float(run.time[bad[-1]])


@pytest.fixture(scope="module")
def zero_g():
    return setup("zero-g")


def test_ny_within_a_hundredth_of_g_on_the_zero_g_arc(zero_g):
    """A 3 m/s sideslip disturbance (1.1 deg) at the entry of the zero-g arc, n_z and alpha
    loops on: with the lateral loops n_y stays within +-0.01 g after 2 s, the wings level and
    n_z unaffected; without them n_y is still outside after 3 s and the bank drifts."""
    x0 = zero_g.x0.copy()
    x0[8] = 3.0
    base = zero_g.controllers("alpha+nz")
    with_lat = simulate_lateral(zero_g.model, x0, 15.0, zero_g.inputs, base + LATERAL)
    without = simulate_lateral(zero_g.model, x0, 15.0, zero_g.inputs, base)
    assert _settled(with_lat) < 2.0 < 3.0 < _settled(without)
    late = with_lat.time > 5.0
    assert np.abs(with_lat["n_y"][late]).max() < 0.003
    assert np.abs(with_lat["phi"][late]).max() < 1e-3
    assert np.abs(without["phi"][-1]) > 5.0 * np.abs(with_lat["phi"][-1])
    np.testing.assert_allclose(with_lat["n_z"], without["n_z"], atol=2e-3)


@pytest.mark.parametrize("which", ["free", "fixed"])
def test_ny_nulled_in_calm_level_flight(which):
    (free, t_free), (fixed, t_fixed) = free_and_fixed(Aircraft.reference(), 150.0)
    model, trim = (free, t_free) if which == "free" else (fixed, t_fixed)
    x0 = trim.state.copy()
    x0[8] = 3.0
    run = simulate_lateral(model, x0, 10.0, trim.inputs, LATERAL)
    assert _settled(run) < 2.0
    assert abs(run["phi"][-1]) < 1e-4 and abs(run["beta"][-1]) < 1e-4


def test_linear_closed_loop_is_stable_and_faster_than_the_open_dutch_roll():
    """The controllers' python-control StateSpace closed around the linear lateral model (free
    wing): every root in the left half plane, the slowest faster than the open dutch roll."""
    (free, t_free), _ = free_and_fixed(Aircraft.reference(), 150.0)
    loop, lat = closed_lateral_loop(linearize(free, t_free), *LATERAL)
    closed = np.linalg.eigvals(loop.A)
    open_ = np.linalg.eigvals(lat.A)
    assert closed.real.max() < 0.0
    assert closed.real.max() < 2.0 * open_[np.abs(open_.imag) > 0.1].real.max()


def test_rudder_integrator_stops_while_saturated_in_its_push_direction():
    ac = Aircraft.reference()
    side = SideForceController(rudder_limits=(-0.01, 0.01))
    lp = pack_lateral(ac, side, None)
    u_open = np.zeros(11)
    dz = np.empty(4)
    # n_y sensor at +0.5 g: e = -0.5 g0; ki < 0, so the integrator pushes the command up: it
    # stops when the command is already above the upper limit (integral -10: command +0.24),
    # not when it is below the lower one (integral +10: command -0.16, pushed back in range)
    for integral, expect_frozen in ((-10.0, True), (10.0, False)):
        lateral_rates(np.array([0.5, integral, 0.0, 0.0]), 0.5, 0.0, 0.0, 0.0, u_open, lp, dz)
        assert (dz[1] == 0.0) == expect_frozen
    assert lp[LP["ny_on"]] == 1.0 and lp[LP["roll_on"]] == 0.0


def test_lateral_loops_leave_symmetric_flight_unchanged(zero_g):
    """In symmetric flight (no sideslip, no bank, no side gust) n_y and phi stay zero, so the
    lateral loops command nothing: the zero-g arc with them is the arc without them, to
    round-off, and the rudder and ailerons stay at zero."""
    ctl = (AlphaController(), NzController(nz_ref=0.0))
    a = simulate_lateral(zero_g.model, zero_g.x0, 5.0, zero_g.inputs, ctl + LATERAL)
    b = simulate_lateral(zero_g.model, zero_g.x0, 5.0, zero_g.inputs, ctl)
    np.testing.assert_allclose(a.states, b.states, rtol=0.0, atol=1e-12)
    assert np.abs(a["rudder"]).max() < 1e-12 and np.abs(a["aileron"]).max() < 1e-12


def test_bad_controller_arguments():
    with pytest.raises(ValueError, match="servo_tau"):
        WingsLevelController(servo_tau=0.0)
    with pytest.raises(ValueError, match="kp"):
        SideForceController(kp=math.nan)
    (free, t_free), _ = free_and_fixed(Aircraft.reference(), 150.0)
    with pytest.raises(TypeError, match="at most one each"):
        simulate_lateral(free, t_free.state, 1.0, t_free.inputs,
                         (WingsLevelController(), WingsLevelController()))


def test_simulate_flies_held_aileron_and_rudder_and_checks_their_limits():
    """freewing.simulate passes held aileron and rudder to the model (the derivative at the
    first sample is the model's own for those inputs) and rejects them outside the limits."""
    import dataclasses

    _, (fixed, t_fixed) = free_and_fixed(Aircraft.reference(), 150.0)
    u = dataclasses.replace(t_fixed.inputs, aileron=0.001, rudder=-0.002)
    a = simulate(fixed, t_fixed.state, 1.0, dt=0.002, inputs=u, method="rk4")
    assert a.states[-1, 10] > 0.005  # rolling right
    np.testing.assert_allclose(a.state_derivatives[0], fixed.evaluate(t_fixed.state, u)[0],
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(a["aileron"], 0.001)
    np.testing.assert_array_equal(a["rudder"], -0.002)
    with pytest.raises(ValueError, match=r"Inputs\.rudder"):
        simulate(fixed, t_fixed.state, 1.0, inputs=dataclasses.replace(u, rudder=1.0))
