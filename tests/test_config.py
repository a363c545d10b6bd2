"""Tests of freewing.config: the validated aircraft description (paper, Table 1)."""

import math
import os
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from freewing.config import Aircraft, Fuselage, Hinge, WingHalf
from freewing.errors import ConfigError, FreewingError, StoreError


@pytest.fixture
def ref() -> Aircraft:
    return Aircraft.reference()


def set_path(data: dict, dotted: str, value) -> dict:
    *sections, leaf = dotted.split(".")
    node = data
    for part in sections:
        node = node[part]
    node[leaf] = value
    return data


def load_error(tmp_path: Path, data: dict) -> str:
    """Write `data` as TOML, load it, return the ConfigError message (which must be one line)."""
    path = tmp_path / "bad.toml"
    path.write_text(tomli_w.dumps(data))
    with pytest.raises(ConfigError) as info:
        Aircraft.from_toml(path)
    msg = str(info.value)
    assert isinstance(info.value, FreewingError) and isinstance(info.value, ValueError)
    assert "\n" not in msg and str(path) in msg
    return msg


def modified(ref: Aircraft, dotted: str, value) -> dict:
    return set_path(ref.to_dict(), dotted, value)


# --- reference aircraft ---------------------------------------------------------------------


@pytest.mark.parametrize("name, sweep", [("reference", 0.0), ("table1-swept", 10.0)])
def test_reference_matches_table_1(name, sweep):
    """Table 1 (masses; lengths as fractions of c-bar) with the paper's sweep readings: zero for
    the aircraft it analysed (sec. IV.A), 10 deg as Table 1 prints; no body moment, C_mac = 0."""
    ref = Aircraft.reference(name)
    m, cbar = 250.0, ref.wing.mac
    assert ref.name == name
    assert ref.total_mass == pytest.approx(m)
    assert ref.fuselage.mass == pytest.approx(4 / 5 * m)
    assert ref.wing_half.mass == pytest.approx(m / 10)
    assert ref.hinge.sweep_deg == sweep and ref.hinge.dihedral_deg == 0.0
    assert ref.hinge.position == pytest.approx((cbar / 8, 0.0, 0.0), rel=1e-5)
    assert ref.wing_half.cg == pytest.approx((-3 / 8 * cbar, 0.85, 0.0), rel=1e-5)
    assert ref.wing.ac == pytest.approx((-cbar / 8, 0.85, 0.0), rel=1e-5)
    assert ref.body.cm0 == 0.0 and ref.wing.cm_ac == 0.0
    assert ref.propulsion.position == (0.0, 0.0, 0.0)
    assert isinstance(ref.fuselage, Fuselage)
    assert isinstance(ref.hinge, Hinge)
    assert isinstance(ref.wing_half, WingHalf)


def test_unknown_reference_aircraft_is_named_in_the_error():
    with pytest.raises(ConfigError, match="'swept'.*reference, table1-swept"):
        Aircraft.reference("swept")


def test_degrees_to_radians(ref):
    assert ref.hinge.sweep == 0.0
    assert Aircraft.reference("table1-swept").hinge.sweep == pytest.approx(math.pi / 18)
    assert ref.hinge.dihedral == 0.0
    h = ref.replace(**{"hinge.sweep_deg": -45.0, "hinge.dihedral_deg": 30.0}).hinge
    assert h.sweep == pytest.approx(-math.pi / 4) and h.dihedral == pytest.approx(math.pi / 6)


def test_inertia_matrix_is_readonly_copy(ref):
    a = ref.wing_half.inertia_matrix
    assert a.shape == (3, 3) and a.dtype == np.float64
    np.testing.assert_array_equal(a, np.diag([6.0, 0.63, 6.6]))
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    assert ref.fuselage.inertia_matrix is not ref.fuselage.inertia_matrix


def test_frozen(ref):
    with pytest.raises(ValueError):
        ref.fuselage.mass = 1.0


def test_round_trip_toml(ref, tmp_path):
    path = tmp_path / "ac.toml"
    ref.to_toml(path)
    back = Aircraft.from_toml(str(path))
    assert back == ref and hash(back) == hash(ref)
    assert back.content_hash() == ref.content_hash()
    assert Aircraft.from_dict(ref.to_dict()) == ref


def test_defaults_for_name_and_description(ref):
    data = ref.to_dict()
    del data["name"], data["description"]
    ac = Aircraft.from_dict(data)
    assert ac.name == "unnamed" and ac.description == ""


def test_content_hash(ref):
    h = ref.content_hash()
    assert len(h) == 64 and int(h, 16) >= 0
    assert Aircraft.reference().content_hash() == h
    assert ref.replace(**{"hinge.damping": 1.0}).content_hash() != h


# --- atomic write ---------------------------------------------------------------------------


@pytest.mark.parametrize("existing", [True, False])
def test_to_toml_is_atomic(ref, tmp_path, monkeypatch, existing):
    target = tmp_path / "ac.toml"
    if existing:
        target.write_text("original")

    def boom(src, dst):
        raise OSError("disk on fire")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(StoreError, match="disk on fire"):  # issue 24: a named error
        ref.to_toml(target)
    assert [p.name for p in tmp_path.iterdir()] == (["ac.toml"] if existing else [])
    if existing:
        assert target.read_text() == "original"


# --- replace --------------------------------------------------------------------------------


def test_replace(ref):
    new = ref.replace(**{"hinge.sweep_deg": 5.0, "wing_half.mass": 20.0})
    assert new.hinge.sweep_deg == 5.0 and new.wing_half.mass == 20.0
    assert new.total_mass == pytest.approx(240.0)
    assert ref.hinge.sweep_deg == 0.0  # original untouched
    assert new.fuselage == ref.fuselage
    tensor = np.diag([1.0, 2.0, 2.5])
    assert ref.replace(**{"fuselage.inertia": tensor}).fuselage.inertia_matrix[2, 2] == 2.5


@pytest.mark.parametrize(
    ("overrides", "field", "reason"),
    [
        ({"hinge.sweep_deg": 90.0}, "hinge.sweep_deg", "less than 90"),
        ({"wing_half.mass": -1.0}, "wing_half.mass", "greater than 0"),
        ({"hinge.sweep": 0.1}, "hinge.sweep", "unknown key"),
        ({"hinge.damping.x": 1.0}, "hinge.damping.x", "not a section"),
    ],
)
def test_replace_validates(ref, overrides, field, reason):
    with pytest.raises(ConfigError) as info:
        ref.replace(**overrides)
    assert field in str(info.value) and reason in str(info.value)


# --- bad input: one test per kind -----------------------------------------------------------


@pytest.mark.parametrize(
    "dotted", ["colour", "fuselage.colour", "hinge.sweep", "wing_half.cg_z", "aerodynamics"]
)
def test_unknown_key(ref, tmp_path, dotted):
    msg = load_error(tmp_path, modified(ref, dotted, 1.0))
    assert f"{dotted}: unknown key" in msg


@pytest.mark.parametrize(
    "dotted",
    [
        "fuselage.mass",
        "fuselage.inertia",
        "hinge.position",
        "hinge.damping",
        "wing_half.cg",
        "hinge",
    ],
)
def test_missing_key(ref, tmp_path, dotted):
    data = ref.to_dict()
    *sections, leaf = dotted.split(".")
    node = data
    for part in sections:
        node = node[part]
    del node[leaf]
    msg = load_error(tmp_path, data)
    assert f"{dotted}: missing required key" in msg


@pytest.mark.parametrize(
    ("dotted", "value", "field", "reason"),
    [
        ("fuselage.mass", "heavy", "fuselage.mass", "valid number"),
        ("fuselage.mass", True, "fuselage.mass", "valid number"),
        ("hinge.sweep_deg", [10.0], "hinge.sweep_deg", "valid number"),
        ("fuselage.inertia", [[1.0, 0.0], [0.0, 1.0]], "fuselage.inertia", "3x3"),
        ("fuselage.inertia", [[1.0, 0.0, 0.0, 0.0]] * 3, "fuselage.inertia", "3x3"),
        ("wing_half.inertia", [1.0, 2.0, 3.0], "wing_half.inertia[0]", "valid tuple (got 1.0)"),
        ("wing_half.inertia", 1.0, "wing_half.inertia", "valid tuple"),
        ("hinge.position", [0.0, 0.0], "hinge.position", "3 components"),
        ("wing_half.cg", [0.0, 0.0, 0.0, 0.0], "wing_half.cg", "3 components"),
        ("wing_half.cg", [0.0, "a", 0.0], "wing_half.cg[1]", "valid number (got 'a')"),
        ("name", 3, "name", "valid string"),
    ],
)
def test_wrong_type_or_shape(ref, tmp_path, dotted, value, field, reason):
    msg = load_error(tmp_path, modified(ref, dotted, value))
    assert f"{field}: " in msg and reason in msg
    assert "(got " in msg


@pytest.mark.parametrize("dotted", ["fuselage.mass", "wing_half.mass"])
@pytest.mark.parametrize("value", [0.0, -25.0])
def test_non_positive_mass(ref, tmp_path, dotted, value):
    msg = load_error(tmp_path, modified(ref, dotted, value))
    assert f"{dotted}: Input should be greater than 0 (got {value!r})" in msg


@pytest.mark.parametrize("body", ["fuselage", "wing_half"])
def test_inertia_not_symmetric(ref, tmp_path, body):
    tensor = [[8.0, 0.1, 0.0], [0.0, 8.0, 0.0], [0.0, 0.0, 8.0]]
    msg = load_error(tmp_path, modified(ref, f"{body}.inertia", tensor))
    assert f"{body}.inertia: inertia tensor must be symmetric" in msg and "0.1" in msg


def test_inertia_symmetry_tolerance(ref):
    tensor = [[8.0, 1.0, 0.0], [1.0 + 1e-12, 8.0, 0.0], [0.0, 0.0, 8.0]]
    assert ref.replace(**{"fuselage.inertia": tensor}).fuselage.inertia[1][0] == 1.0 + 1e-12


@pytest.mark.parametrize(
    "tensor",
    [
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],  # singular
        [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]],  # eigenvalue -1
        [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
    ],
)
@pytest.mark.parametrize("body", ["fuselage", "wing_half"])
def test_inertia_not_positive_definite(ref, tmp_path, body, tensor):
    msg = load_error(tmp_path, modified(ref, f"{body}.inertia", tensor))
    assert f"{body}.inertia: inertia tensor must be positive definite" in msg


@pytest.mark.parametrize("body", ["fuselage", "wing_half"])
def test_inertia_triangle_inequality(ref, tmp_path, body):
    tensor = [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.1]]
    msg = load_error(tmp_path, modified(ref, f"{body}.inertia", tensor))
    assert f"{body}.inertia: principal moments must satisfy the triangle inequality" in msg
    assert "3.1" in msg


def test_inertia_triangle_equality_accepted(ref):
    """A thin plate (Izz = Ixx + Iyy) is the physical limit and must be accepted."""
    plate = [[6.0, 0.0, 0.0], [0.0, 0.63, 0.0], [0.0, 0.0, 6.63]]
    assert ref.replace(**{"wing_half.inertia": plate}).wing_half.inertia[2][2] == 6.63


@pytest.mark.parametrize("dotted", ["hinge.sweep_deg", "hinge.dihedral_deg"])
@pytest.mark.parametrize(("value", "reason"), [(90.0, "less than 90"), (-95.0, "greater than -90")])
def test_hinge_angle_out_of_range(ref, tmp_path, dotted, value, reason):
    msg = load_error(tmp_path, modified(ref, dotted, value))
    assert f"{dotted}: Input should be {reason} (got {value!r})" in msg


def test_hinge_position_off_symmetry_plane(ref, tmp_path):
    msg = load_error(tmp_path, modified(ref, "hinge.position", [0.06875, 0.01, 0.0]))
    assert "hinge.position: y must be 0" in msg and "0.01" in msg


def test_negative_damping(ref, tmp_path):
    msg = load_error(tmp_path, modified(ref, "hinge.damping", -0.5))
    assert "hinge.damping: Input should be greater than or equal to 0 (got -0.5)" in msg


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize(
    ("dotted", "index"),
    [
        ("fuselage.mass", None),
        ("fuselage.inertia", (1, 2)),
        ("hinge.position", (0,)),
        ("hinge.sweep_deg", None),
        ("hinge.dihedral_deg", None),
        ("hinge.damping", None),
        ("wing_half.mass", None),
        ("wing_half.cg", (2,)),
        ("wing_half.inertia", (0, 0)),
    ],
)
def test_non_finite_number(ref, tmp_path, dotted, index, value):
    data = ref.to_dict()
    field = dotted
    if index is None:
        set_path(data, dotted, value)
    else:
        section, key = dotted.split(".")
        array = data[section][key]
        for i in index[:-1]:
            array = array[i]
        array[index[-1]] = value
        field += "".join(f"[{i}]" for i in index)
    msg = load_error(tmp_path, data)
    assert f"{field}: Input should be a finite number (got {value!r})" in msg


def test_invalid_toml_syntax(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('name = "x"\n[fuselage]\nmass = = 200.0\n')
    with pytest.raises(ConfigError) as info:
        Aircraft.from_toml(path)
    msg = str(info.value)
    assert str(path) in msg and "invalid TOML" in msg and "line 3" in msg


def test_file_not_found(tmp_path):
    path = tmp_path / "nowhere.toml"
    with pytest.raises(ConfigError) as info:
        Aircraft.from_toml(path)
    assert str(info.value) == f"{path}: file not found"


def test_several_errors_in_one_line(ref, tmp_path):
    data = modified(ref, "fuselage.mass", -1.0)
    set_path(data, "hinge.damping", -1.0)
    msg = load_error(tmp_path, data)
    assert "fuselage.mass" in msg and "hinge.damping" in msg and "; " in msg


# --- property tests -------------------------------------------------------------------------


@st.composite
def inertia_tensors(draw, valid: bool = True):
    """Random rotation of principal moments (a, b, c); triangle inequality holds iff `valid`."""
    a, b = draw(st.floats(0.01, 300.0)), draw(st.floats(0.01, 300.0))
    if valid:
        c = abs(a - b) + draw(st.floats(0.01, 0.99)) * (a + b - abs(a - b))
    else:
        c = (a + b) * draw(st.floats(1.01, 3.0))
    q = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)))
    if np.linalg.norm(q) < 0.1:
        q = np.array([1.0, 0.0, 0.0, 0.0])
    w, x, y, z = q / np.linalg.norm(q)
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    tensor = rot @ np.diag([a, b, c]) @ rot.T
    return ((tensor + tensor.T) / 2).tolist()


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(fuselage=inertia_tensors(), wing=inertia_tensors())
def test_valid_inertia_accepted_and_round_trips(tmp_path, fuselage, wing):
    ac = Aircraft.reference().replace(**{"fuselage.inertia": fuselage, "wing_half.inertia": wing})
    np.testing.assert_array_equal(ac.fuselage.inertia_matrix, fuselage)
    path = tmp_path / "ac.toml"
    ac.to_toml(path)
    assert Aircraft.from_toml(path) == ac


@settings(max_examples=30, deadline=None)
@given(tensor=inertia_tensors(valid=False))
def test_triangle_violation_rejected(tensor):
    with pytest.raises(ConfigError, match="triangle inequality"):
        Aircraft.reference().replace(**{"wing_half.inertia": tensor})
