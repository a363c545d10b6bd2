"""Issue 30 item 6: the exactly integrated elevator servo of the fixed-wing twin's n_z loop.
A quadratic command through three points is followed exactly (against an independent ODE
solution), and the fixed-step RK4 mission of the campaigns stays within a stated distance of
a tightly controlled Dormand-Prince run of the same mission."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from freewing.campaigns.weather import WEATHER_DT
from freewing.scenarios.mission_flight import fly
from freewing.simulation.loop import _lag, quadratic_through


@pytest.mark.parametrize("coef", [(0.02, -0.4, 3.0), (-0.01, 0.0, -50.0), (0.0, 1.5, 0.0)])
@pytest.mark.parametrize("H", [0.005, 0.02, 0.05])
def test_a_quadratic_command_is_followed_exactly(coef, H):
    """The servo tau z' = c(s) - z (tau = 5 ms, no rate limit) driven by a quadratic command
    known at the step's start, middle and end: the coefficients are the quadratic's and the
    servo's position at the step's end is the ODE's solution."""
    tau, z0 = 0.005, 0.013

    def c(s):
        return coef[0] + coef[1] * s + coef[2] * s * s

    c1, c2 = quadratic_through(c(0.0), c(H / 2), c(H), H)
    scale = max(abs(x) for x in coef) + 1.0
    assert c1 == pytest.approx(coef[1], abs=1e-9 * scale / H)
    assert c2 == pytest.approx(coef[2], abs=1e-9 * scale / H**2)
    ref = solve_ivp(lambda s, z: (c(s) - z) / tau, (0.0, H), [z0], method="DOP853",
                    rtol=1e-13, atol=1e-15).y[0, -1]  # fmt: skip
    assert _lag(z0, H, tau, c(0.0), c1, c2, 1e300) == pytest.approx(ref, rel=1e-10, abs=1e-14)


def test_fixed_wing_rk4_mission_accuracy():
    """The fixed-wing twin's calm-air mission by RK4 at the campaigns' step (WEATHER_DT) against
    dopri5 at rtol 1e-10 on the same sample grid: the same phase times, and n_z within 6e-5 g
    over the whole flight (achieved 4.0e-5 g, in the injection; an error in the servo's
    quadratic, e.g. half its s^2 coefficient, gives 9.1e-5 g)."""
    rk4 = fly(control="fixed", method="rk4", dt=WEATHER_DT)
    ref = fly(control="fixed", rtol=1e-10, dt=WEATHER_DT)
    assert [(p["phase"], p["end_s"]) for p in rk4.phases] == [
        (p["phase"], p["end_s"]) for p in ref.phases]
    assert np.array_equal(rk4.time, ref.time)
    err = np.abs(rk4["n_z"] - ref["n_z"]).max()
    assert 1e-7 < err < 6e-5  # the RK4 error is there (not the same run twice) and bounded
