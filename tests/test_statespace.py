"""Issue 27: the state-space controller object and its file (INTERFACES.md section 4): JSON round
trip, validation (signals, dimensions, grid, aircraft fingerprint), interpolation."""

from __future__ import annotations

import json

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import freewing as fw
from freewing.control.statespace import (
    ControllerFileError,
    ControllerMismatchError,
    ControllerSignalError,
    DesignPoint,
    StateSpaceController,
)

AC = fw.Aircraft.reference()


def point(airspeed=150.0, n_set=1.0, gain=1.0, order=2):
    rng = np.random.default_rng(order)
    A = -np.eye(order) * gain + 0.1 * rng.standard_normal((order, order))
    return DesignPoint(airspeed, n_set, 1000.0, A, rng.standard_normal((order, 2)),
                       rng.standard_normal((1, order)), [[0.5 * gain, -0.1]],
                       {"n_z": 1.0, "q": 0.0}, {"hinge_moment": 20.0 * gain})  # fmt: skip


def controller(points=None, **kw):
    args = dict(name="test", measurements=("n_z", "q"), commands=("hinge_moment",),
                points=points or (point(),), aircraft_name=AC.name,
                aircraft_fingerprint=AC.content_hash(), meta={"method": "test"})  # fmt: skip
    args.update(kw)
    return StateSpaceController(**args)


def test_file_round_trip(tmp_path):
    c = controller((point(120.0, 1.0, 1.0), point(180.0, 1.0, 2.0), point(120.0, 0.0, 3.0),
                    point(180.0, 0.0, 4.0)))  # fmt: skip
    path = c.to_file(tmp_path / "controller.json")
    back = StateSpaceController.from_file(path, AC)
    assert back.content_hash() == c.content_hash()
    for p, q in zip(c.points, back.points, strict=True):
        np.testing.assert_array_equal(p.A, q.A)
        np.testing.assert_array_equal(p.D, q.D)
        assert p.command_trim == q.command_trim
    assert back.meta == {"method": "test"} and back.scheduled and back.order == 2


def test_static_controller_round_trip(tmp_path):
    """Order 0 (a pure gain): empty A, B, C keep their shapes through JSON."""
    p = DesignPoint(150.0, 1.0, 0.0, np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)),
                    [[1.0, 2.0]])  # fmt: skip
    c = controller((p,))
    back = StateSpaceController.from_file(c.to_file(tmp_path / "k.json"))
    assert back.order == 0 and back.points[0].B.shape == (0, 2)
    assert back.state_space().nstates == 0


def test_refuses_other_aircraft(tmp_path):
    path = controller().to_file(tmp_path / "c.json")
    other = AC.replace(**{"limits.hinge_moment": 2 * AC.limits.hinge_moment})
    with pytest.raises(ControllerMismatchError, match="designed for aircraft"):
        StateSpaceController.from_file(path, other)
    with pytest.raises(ControllerMismatchError, match="aero_model"):
        StateSpaceController.from_file(path, AC, aero_model="unsteady")


@pytest.mark.parametrize("field,value,error", [
    ("measurements", ("n_z", "pitch_rate"), ControllerSignalError),
    ("commands", ("flap",), ControllerSignalError),
    ("commands", ("elevator", "elevator"), ControllerSignalError),
])  # fmt: skip
def test_refuses_unknown_signals(field, value, error):
    with pytest.raises(error, match=field):
        controller(**{field: value})


def test_refuses_bad_shapes_and_grid():
    with pytest.raises(fw.ConfigError, match="shape"):
        DesignPoint(150.0, 1.0, 0.0, np.eye(2), np.ones((3, 1)), np.ones((1, 2)), [[0.0]])
    with pytest.raises(fw.ConfigError, match="order"):
        controller((point(120.0, order=2), point(180.0, order=3)))
    with pytest.raises(fw.ConfigError, match="grid"):  # three of a 2 x 2 grid
        controller((point(120.0, 1.0), point(180.0, 1.0), point(120.0, 0.0)))
    with pytest.raises(fw.ConfigError, match="share"):
        controller((point(120.0, 1.0), point(120.0, 1.0)))


def test_file_errors_name_the_field(tmp_path):
    data = controller().as_dict()
    del data["points"][0]["A"]
    path = tmp_path / "c.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ControllerFileError, match="'A'"):
        StateSpaceController.from_file(path)
    path.write_text("{not json")
    with pytest.raises(ControllerFileError, match="not JSON"):
        StateSpaceController.from_file(path)


@settings(max_examples=30, deadline=None)
@given(st.floats(100.0, 200.0), st.floats(-0.5, 1.5))
def test_interpolation_is_bilinear(v, n):
    """Interpolated matrices equal the bilinear blend of the four corners, computed here from
    the definition, and match the corner points exactly at the nodes."""
    gains = {(120.0, 0.0): 1.0, (180.0, 0.0): 2.0, (120.0, 1.0): 3.0, (180.0, 1.0): 5.0}
    c = controller(tuple(point(a, b, g) for (a, b), g in gains.items()))
    fv = min(max((v - 120.0) / 60.0, 0.0), 1.0)
    fn = min(max(n, 0.0), 1.0)
    expected = ((1 - fv) * (1 - fn) * gains[120.0, 0.0] + fv * (1 - fn) * gains[180.0, 0.0]
                + (1 - fv) * fn * gains[120.0, 1.0] + fv * fn * gains[180.0, 1.0])  # fmt: skip
    p = c.point_at(v, n)
    assert p.D[0, 0] == pytest.approx(0.5 * expected)
    assert p.command_trim["hinge_moment"] == pytest.approx(20.0 * expected)
    assert c.point_at(180.0, 0.0).D[0, 0] == pytest.approx(1.0)


def test_from_statespace_takes_signal_names_and_trims():
    model = fw.FreeWing(AC)
    tr = fw.trim(model, airspeed=150.0)
    sys = control.ss([[-1.0]], [[1.0, 0.0]], [[2.0]], [[0.0, 0.5]], inputs=["n_z", "q"],
                     outputs=["hinge_moment"])  # fmt: skip
    c = StateSpaceController.from_statespace(sys, name="pi", aircraft=AC, trim=tr, model=model)
    p = c.points[0]
    assert c.measurements == ("n_z", "q") and c.commands == ("hinge_moment",)
    assert p.command_trim["hinge_moment"] == pytest.approx(tr.hinge_moment)
    lin = fw.linearize(model, tr)  # the linear model's own n_z output at trim, independently
    _, out = model.evaluate(tr.state, tr.inputs)
    assert p.measurement_trim["n_z"] == pytest.approx(out["n_z"])
    assert abs(p.measurement_trim["n_z"]) == pytest.approx(tr.load_factor, rel=1e-6)
    assert "n_z" in lin.output_labels and p.airspeed == tr.airspeed
    with pytest.raises(ControllerSignalError):
        StateSpaceController.from_statespace(
            control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["nz"], outputs=["elevator"]),
            name="bad", aircraft=AC, trim=tr, model=model)
