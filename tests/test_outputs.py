"""Every output of FreeWing.evaluate (freewing.core.rhs.OUTPUTS) against its definition,
computed here from the state, its derivative and the wind (NumPy, the Newton-Euler reference's
frames and the aerodynamic reference's wing angles of attack)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import freewing as fw
from freewing.aerodynamics.parameters import AERO_INDEX, aero_parameters_of
from freewing.core.rhs import G0, OUTPUTS

try:
    from reference import aero_loads as ref
    from reference import newton_euler as ne
except ImportError:  # pragma: no cover
    from tests.reference import aero_loads as ref
    from tests.reference import newton_euler as ne

#: Achieved: 3.6e-16 (round-off), relative to max(1, |value|).
TOL = 4e-15


def _params(ac):
    return {"h": np.asarray(ac.hinge.position, float), "sweep": ac.hinge.sweep,
            "dihedral": ac.hinge.dihedral}  # fmt: skip


def _aero(ac):
    ap, _ = aero_parameters_of(ac)
    a = {k: ap[AERO_INDEX[k]] for k in ("S", "cbar", "CLa_w", "alpha0_w", "cd0_w", "k_w",
                                        "cm_ac", "S_h", "CLa_h", "i_h", "tau_e", "eta_h",
                                        "deps_dalpha", "downwash_arm", "S_v", "CLa_v",
                                        "eta_v", "cd0_b", "cm0_b", "cma_b", "cmq_b")}  # fmt: skip
    a["ac"] = ap[AERO_INDEX["ac_x"]: AERO_INDEX["ac_z"] + 1]
    a["tail"] = ap[AERO_INDEX["tail_x"]: AERO_INDEX["tail_z"] + 1]
    a["fin"] = ap[AERO_INDEX["fin_x"]: AERO_INDEX["fin_z"] + 1]
    a["thrust_point"] = ap[AERO_INDEX["thrust_x"]: AERO_INDEX["thrust_z"] + 1]
    return a


def expected_outputs(ac, x, xdot, inputs, payload, aerodynamics=True):
    """The outputs by their definitions (rad, m/s, m; n_* in g, n_z = 1 in level flight)."""
    R = ne.fuselage_rotation(*x[3:6])  # fuselage -> NED
    wind = R.T @ np.asarray(inputs.gust, float) if aerodynamics else np.zeros(3)
    va = x[7:10] - wind
    V = np.linalg.norm(va)
    om, omdot, r = x[10:13], xdot[10:13], np.asarray(payload, float)
    f = (xdot[7:10] + np.cross(om, x[7:10]) + np.cross(omdot, r)
         + np.cross(om, np.cross(om, r)) - R.T @ [0.0, 0.0, 9.80665])  # fmt: skip
    v_geo = R @ x[7:10]
    if aerodynamics:
        ctrl = inputs.as_array()
        d = ref.air_loads(_params(ac), _aero(ac), x, ctrl)["diag"]
        alpha_wing = 0.5 * (d["alpha_wing_right"] + d["alpha_wing_left"])
    else:  # mechanics only: the wing's incidence added to the fuselage's angle of attack
        alpha_wing = math.atan2(va[2], va[0]) + x[6]
    return {
        "alpha": math.atan2(va[2], va[0]), "airspeed": V, "theta": x[4], "q": x[11],
        "theta_w": x[6], "s": x[13], "n_x": f[0] / G0, "n_y": f[1] / G0, "n_z": -f[2] / G0,
        "alpha_wing": alpha_wing, "beta": math.asin(va[1] / V), "altitude": -x[2],
        "gamma": math.asin(-v_geo[2] / np.linalg.norm(v_geo)),
    }  # fmt: skip


def _state(seed):
    rng = np.random.default_rng(seed)
    x = np.zeros(14)
    x[0:3] = [rng.normal() * 100, rng.normal() * 100, -rng.uniform(0, 6000)]
    x[3:6] = rng.uniform(-0.6, 0.6, size=3)
    x[6] = rng.uniform(-0.2, 0.2)
    x[7:10] = rng.uniform(60, 150) * np.array([1.0, rng.uniform(-0.1, 0.1),
                                                rng.uniform(-0.15, 0.15)])  # fmt: skip
    x[10:14] = rng.normal(size=4) * 0.3
    return x, fw.Inputs(elevator=rng.uniform(-0.1, 0.1), thrust=rng.uniform(0, 800),
                        hinge_moment=rng.uniform(0, 100), gust=tuple(rng.normal(size=3) * 3))


@pytest.mark.parametrize("aerodynamics", [True, False])
@pytest.mark.parametrize("seed", range(6))
def test_every_output_matches_its_definition(seed, aerodynamics):
    ac = fw.Aircraft.reference()
    payload = (1.2, -0.4, 0.3)
    model = fw.FreeWing(ac, aerodynamics=aerodynamics, payload=payload)
    x, inputs = _state(seed)
    xdot, out = model.evaluate(x, inputs)
    want = expected_outputs(ac, x, xdot, inputs, payload, aerodynamics)
    assert set(out) == set(OUTPUTS) == set(want)
    for name in OUTPUTS:
        assert out[name] == pytest.approx(want[name], rel=TOL, abs=TOL), name
