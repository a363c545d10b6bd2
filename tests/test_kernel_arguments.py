"""Argument checks of the compiled kernels (freewing.core.checks) and what the kernels assume.

Numba does no bounds checking: before these checks a 12-long diagnostics array
(benchmarks/bench_equations.py's compile script) made ``free_wing_rhs`` write past its end, and
the interpreter died with ``free(): invalid pointer``. Now every public kernel compares the
lengths of its vector arguments with the ones it indexes and raises a KernelArgumentError (a
ValueError) naming the kernel, the argument and both lengths.
"""

from __future__ import annotations

import importlib.util
import json
import os
import pathlib
import pickle
import subprocess
import sys

import numpy as np
import pytest

import freewing as fw
from freewing.core import aero, rhs
from freewing.core.aero import N_AERO, N_CTRL, N_DIAG
from freewing.core.checks import KernelArgumentError

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def arrays():
    return fw.FreeWing(fw.Aircraft.reference()).arrays


def _state():
    x = np.zeros(14)
    x[2], x[7] = -1000.0, 150.0
    return x


def _aero_args(a, **changes):
    args = dict(x=_state(), ctrl=np.zeros(N_CTRL), JRC=a.JRC, JLC=a.JLC, RRC=a.RRC, RLC=a.RLC,
                ap=a.ap, F=np.zeros(7), F_wdot=np.zeros(7), diag=np.zeros(N_DIAG))  # fmt: skip
    args.update(changes)
    return list(args.values())


def _rhs_args(a, outputs, **changes):
    args = dict(x=_state(), ctrl=np.zeros(N_CTRL), MC=a.MC, GC=a.GC, JRC=a.JRC, JLC=a.JLC,
                RRC=a.RRC, RLC=a.RLC, ap=a.ap, damping=0.0, aero_on=True, locked=False,
                thrust_law=0)  # fmt: skip
    if outputs:
        args.update(payload=np.zeros(3), g=9.80665)
    args.update(xdot=np.empty(14), diag=np.zeros(N_DIAG))
    if outputs:
        args["out"] = np.empty(rhs.N_OUT)
    args.update(changes)
    return list(args.values())


# (argument, a wrong value, its length, the required length)
_VECTORS = [("x", np.zeros(13), 13, 14), ("ctrl", np.zeros(9), 9, N_CTRL),
            ("ctrl", np.zeros(12), 12, N_CTRL), ("diag", np.zeros(12), 12, N_DIAG),
            ("ap", np.zeros(N_AERO - 1), N_AERO - 1, N_AERO)]  # fmt: skip


@pytest.mark.parametrize(("name", "value", "got", "need"),
                         _VECTORS + [("F", np.zeros(6), 6, 7), ("F_wdot", np.zeros(8), 8, 7)])
def test_aero_forces_names_a_wrong_length(arrays, name, value, got, need):
    with pytest.raises(KernelArgumentError,
                       match=f"^aero_forces: {name} has length {got}, needs {need}$") as err:
        aero.aero_forces(*_aero_args(arrays, **{name: value}))
    assert isinstance(err.value, ValueError)
    assert err.value.wrong == {name: (got, need)}


@pytest.mark.parametrize("kernel", ["free_wing_rhs", "free_wing_outputs"])
@pytest.mark.parametrize(("name", "value", "got", "need"),
                         _VECTORS + [("xdot", np.empty(7), 7, 14)])
def test_right_hand_sides_name_a_wrong_length(arrays, kernel, name, value, got, need):
    outputs = kernel == "free_wing_outputs"
    with pytest.raises(KernelArgumentError,
                       match=f"^{kernel}: {name} has length {got}, needs {need}$"):
        getattr(rhs, kernel)(*_rhs_args(arrays, outputs, **{name: value}))


@pytest.mark.parametrize(("name", "value", "got", "need"),
                         [("out", np.empty(9), 9, rhs.N_OUT), ("payload", np.zeros(2), 2, 3)])
def test_outputs_name_a_wrong_length(arrays, name, value, got, need):
    match = f"^free_wing_outputs: {name} has length {got}, needs {need}$"
    with pytest.raises(KernelArgumentError, match=match):
        rhs.free_wing_outputs(*_rhs_args(arrays, True, **{name: value}))


def test_every_wrong_argument_is_named_and_the_error_pickles(arrays):
    """The benchmark's old call (9-long ctrl, 12-long diag) names both; the error survives
    pickling (Dask workers send exceptions back pickled)."""
    args = _rhs_args(arrays, False, ctrl=np.zeros(9), diag=np.zeros(12))
    with pytest.raises(KernelArgumentError) as err:
        rhs.free_wing_rhs(*args)
    message = (f"free_wing_rhs: ctrl has length 9, needs {N_CTRL}; "
               f"diag has length 12, needs {N_DIAG}")
    assert str(err.value) == message
    again = pickle.loads(pickle.dumps(err.value))
    assert type(again) is KernelArgumentError and str(again) == message
    assert again.wrong == err.value.wrong


def test_correct_lengths_pass_and_give_the_model_evaluation(arrays):
    """The checked kernels accept the lengths they require and agree with FreeWing.evaluate."""
    model = fw.FreeWing(fw.Aircraft.reference())
    args = _rhs_args(arrays, True, damping=model.damping, payload=model.payload, g=model.g,
                     thrust_law=int(model.thrust_cancels_drag))  # fmt: skip
    rhs.free_wing_outputs(*args)
    xdot, out = model.evaluate(_state())
    np.testing.assert_array_equal(args[-3], xdot)
    np.testing.assert_array_equal(args[-1], list(out.values()))


def test_control_vector_length_is_one_number_everywhere():
    """The kernels' N_CTRL is the length of Inputs.as_array and of the simulation loop's
    control vectors."""
    from freewing.simulation import loop

    assert len(fw.Inputs().as_array()) == N_CTRL == loop.N_CTRL
    assert (aero.CTRL_AILERON, aero.CTRL_RUDDER) == (N_CTRL - 2, N_CTRL - 1)
    assert N_AERO == len(fw.FreeWing(fw.Aircraft.reference()).arrays.ap)


@pytest.mark.parametrize("seed", range(4))
def test_partial_velocities_translation_columns_are_the_wing_rotation(seed):
    """The loads kernel takes the translation columns of a wing ac's partial velocities (the
    generated JRC/JLC) from the wing rotation (RRC/RLC), transposed: a point of a rigid body
    moves with the fuselage's (u, v, w). The generated coefficients must agree exactly."""
    from freewing.core import eom
    from freewing.equations.parameters import pack_mass_parameters

    rng = np.random.default_rng(40 + seed)
    J = np.diag(rng.uniform(1, 5, 3))
    mp = pack_mass_parameters(rng.uniform(50, 300), J * 10, rng.uniform(5, 40), J,
                              rng.normal(size=3) * 0.3, rng.normal(size=3) * 0.5,
                              rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 0.3), 9.80665)
    ac = rng.normal(size=3) * np.array([0.3, 2.0, 0.1])
    JC, RC = np.empty((5, 3, 7)), np.empty((5, 3, 3))
    for point, rotation in ((eom.right_wing_point_jacobian_coefficients,
                             eom.right_wing_rotation_coefficients),
                            (eom.left_wing_point_jacobian_coefficients,
                             eom.left_wing_rotation_coefficients)):  # fmt: skip
        point(mp, ac, JC)
        rotation(mp, RC)
        np.testing.assert_array_equal(JC[:, :, :3], RC.transpose(0, 2, 1))


def _compile_script():
    path = ROOT / "benchmarks" / "bench_equations.py"
    sys.path.insert(0, str(path.parent))  # its helper module `machine`
    try:
        spec = importlib.util.spec_from_file_location("_bench_equations", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(path.parent))
    return module._COMPILE_SCRIPT


@pytest.mark.slow
def test_benchmark_compile_script_runs_to_the_end_with_an_empty_cache(tmp_path):
    """bench_equations' compile script in a fresh interpreter with an empty Numba cache: it
    called free_wing_rhs with a 12-long diag and died with SIGABRT (heap corruption); it must
    now finish and print its timings."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")}
    res = subprocess.run([sys.executable, "-c", _compile_script()], capture_output=True,
                         text=True, env=env, timeout=3600)  # hang guard: cold compile  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    timings = json.loads(res.stdout.strip().splitlines()[-1])
    assert set(timings) == {"import", "coefficients", "derivatives", "kernels", "total"}
