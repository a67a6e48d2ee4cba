"""The robot-file reader: every rule it enforces, and what its error messages say.

Each bad file is the default robot file (or a minimal one) with one edit, written to tmp_path and
read with `read_robot`, so the message must hold the file's path. Every error must be a
`RobotFileError` (also a `ScaraSymError`) naming the file, the place (e.g. "joint 2 (q2)"), the
field, the offending value and what was expected.
"""
from __future__ import annotations

import builtins
import hashlib
import math
import os
import re
import subprocess
from pathlib import Path

import pytest

import scara_sym
from scara_sym.spec import (GLOBAL_PARAMS, IDENTITY4, LINK_PARAMS, RobotSpec, parse_robot,
                              read_robot)
from scara_sym.errors import RobotFileError, ScaraSymError

DEFAULT_PATH = Path(scara_sym.__file__).parent / "robots" / "scara_tutorial.toml"
DEFAULT = DEFAULT_PATH.read_text(encoding="utf-8")

MINIMAL = """\
name = "one_link"

[[joint]]
type = "revolute"
alpha = 0.0
a = 0.5
qlim = [-1.0, 1.0]
mass = 1.0
com = [0.25, 0.0, 0.0]
inertia = [0.01, 0.02, 0.02, 0.0, 0.0, 0.0]
"""

SEP = "[[joint]]\n"


# ---------------------------------------------------------------------------------------------
# editing helpers: each asserts its edit applied exactly once, so a changed default file breaks
# the test loudly instead of silently testing nothing


def _sub1(pattern: str, repl: str, text: str) -> str:
    out, n = re.subn(pattern, lambda _m: repl, text, count=1, flags=re.M)
    assert n == 1, f"pattern {pattern!r} not found"
    return out


def _split(text: str) -> list[str]:
    parts = text.split(SEP)
    assert len(parts) >= 2
    return parts


def set_top(text: str, key: str, value: str) -> str:
    parts = _split(text)
    parts[0] = _sub1(rf"^{re.escape(key)} = .*$", f"{key} = {value}", parts[0])
    return SEP.join(parts)


def drop_top(text: str, key: str) -> str:
    parts = _split(text)
    parts[0] = _sub1(rf"^{re.escape(key)} = .*\n", "", parts[0])
    return SEP.join(parts)


def add_top(text: str, line: str) -> str:
    parts = _split(text)
    parts[0] = parts[0] + line + "\n\n"
    return SEP.join(parts)


def set_field(text: str, i: int, key: str, value: str) -> str:
    """Set joint i's (1-based) field `key` to the TOML text `value`."""
    parts = _split(text)
    parts[i] = _sub1(rf"^{re.escape(key)} = .*$", f"{key} = {value}", parts[i])
    return SEP.join(parts)


def drop_field(text: str, i: int, key: str) -> str:
    parts = _split(text)
    parts[i] = _sub1(rf"^{re.escape(key)} = .*\n", "", parts[i])
    return SEP.join(parts)


def add_field(text: str, i: int, line: str) -> str:
    parts = _split(text)
    parts[i] = line + "\n" + parts[i]
    return SEP.join(parts)


def set_motor(text: str, i: int, key: str, value: str) -> str:
    """Set one entry of joint i's inline motor table."""
    parts = _split(text)
    motor = re.search(r"^motor = \{.*\}$", parts[i], flags=re.M)
    assert motor, f"joint {i} has no inline motor table"
    new = _sub1(rf"\b{re.escape(key)} = (\[[^\]]*\]|[^,}}]+)", f"{key} = {value} ", motor.group(0))
    parts[i] = parts[i].replace(motor.group(0), new)
    return SEP.join(parts)


def add_motor(text: str, i: int, entry: str) -> str:
    parts = _split(text)
    parts[i] = _sub1(r"^motor = \{", "motor = { " + entry + ",", parts[i])
    return SEP.join(parts)


def write(tmp_path: Path, content: str | bytes, name: str = "robot.toml") -> Path:
    path = tmp_path / name
    if isinstance(content, str):
        path.write_text(content, encoding="utf-8")
    else:
        path.write_bytes(content)
    return path


def fails(tmp_path: Path, content: str | bytes, *parts: str) -> str:
    """Read `content` from a file; it must fail with a RobotFileError naming the path and `parts`."""
    path = write(tmp_path, content)
    with pytest.raises(RobotFileError) as info:
        read_robot(path)
    assert isinstance(info.value, ScaraSymError)
    msg = str(info.value)
    for part in (str(path), *parts):
        assert part in msg, f"{part!r} is not in the message {msg!r}"
    return msg


# ---------------------------------------------------------------------------------------------
# the error hierarchy


def test_robot_file_error_is_a_scara_sym_error():
    assert issubclass(RobotFileError, ScaraSymError)
    assert issubclass(RobotFileError, ValueError)


# ---------------------------------------------------------------------------------------------
# unknown keys


def test_unknown_top_level_key(tmp_path):
    fails(tmp_path, add_top(DEFAULT, 'colour = "red"'), "top level", "unknown key", "'colour'", "allowed:",
          "convention")


def test_unknown_joint_key(tmp_path):
    fails(tmp_path, add_field(DEFAULT, 2, "masss = 1.5"), "joint 2 (q2)", "unknown key", "'masss'", "allowed:",
          "mass")


def test_unknown_motor_key(tmp_path):
    fails(tmp_path, add_motor(DEFAULT, 3, "Gr = 2.0"), "joint 3 (q3).motor", "unknown key", "'Gr'", "allowed:",
          "Jm")


def test_several_unknown_keys_are_all_named(tmp_path):
    text = add_field(add_field(DEFAULT, 1, "colour = 1"), 1, "size = 2")
    fails(tmp_path, text, "joint 1 (q1)", "unknown keys", "'colour'", "'size'")


# ---------------------------------------------------------------------------------------------
# missing fields


def test_missing_name(tmp_path):
    fails(tmp_path, drop_top(DEFAULT, "name"), "top level", "missing field 'name'", "string")


def test_missing_joints(tmp_path):
    fails(tmp_path, 'name = "no_joints"\n', "top level", "[[joint]]")


@pytest.mark.parametrize("key, expected", [
    ("type", "prismatic"),
    ("alpha", "a number"),
    ("a", "a number"),
    ("qlim", "a list of 2 numbers"),
    ("mass", "a number"),
    ("com", "a list of 3 numbers"),
    ("inertia", "a list of 6 numbers"),
])
def test_missing_joint_field(tmp_path, key, expected):
    fails(tmp_path, drop_field(DEFAULT, 2, key), "joint 2 (q2)", f"missing field '{key}'", expected)


def test_missing_joint_field_of_an_unnamed_joint(tmp_path):
    # no name: the joint is named by its default, q1
    fails(tmp_path, drop_field(MINIMAL, 1, "mass"), "joint 1 (q1)", "missing field 'mass'", "a number")


def test_optional_fields_take_their_defaults(tmp_path):
    spec = read_robot(write(tmp_path, MINIMAL))
    assert spec.convention == "modified"
    assert spec.gravity == (0.0, 0.0, -9.81)
    assert spec.base == IDENTITY4 and spec.tool == IDENTITY4
    assert spec.description == ""
    (j,) = spec.joints
    assert j.name == "q1" and j.type == "revolute"
    assert (j.d, j.theta, j.offset) == (0.0, 0.0, 0.0)
    assert (j.motor.Jm, j.motor.G, j.motor.B, j.motor.Tc) == (0.0, 1.0, 0.0, (0.0, 0.0))
    assert math.isinf(j.motor.peak_torque) and math.isinf(j.motor.max_speed)
    assert all(isinstance(x, float) for x in spec.params())


def test_integers_are_numbers(tmp_path):
    spec = read_robot(write(tmp_path, set_field(MINIMAL, 1, "mass", "2")))
    assert spec.joints[0].mass == 2.0 and isinstance(spec.joints[0].mass, float)


# ---------------------------------------------------------------------------------------------
# wrong types


@pytest.mark.parametrize("i, key, value, parts", [
    # a string where a number goes
    (2, "mass", '"heavy"', ("joint 2 (q2).mass", "expected a number", "str", "'heavy'")),
    (1, "alpha", '"0"', ("joint 1 (q1).alpha", "expected a number", "'0'")),
    # a bool where a number goes (TOML booleans are not numbers)
    (1, "alpha", "true", ("joint 1 (q1).alpha", "expected a number", "bool", "True")),
    (4, "mass", "false", ("joint 4 (q4).mass", "expected a number", "bool", "False")),
    # a string or bool inside a vector
    (2, "com", '["0.125", 0.0, 0.0]', ("joint 2 (q2).com[0]", "expected a number", "'0.125'")),
    (3, "inertia", "[0.01, 0.01, 0.002, 0.0, true, 0.0]", ("joint 3 (q3).inertia[4]", "expected a number", "True")),
    # a list of the wrong length
    (2, "com", "[0.125, 0.0]", ("joint 2 (q2).com", "a list of 3 numbers", "[0.125, 0.0]")),
    (1, "inertia", "[0.05, 0.05, 0.01, 0.0, 0.0]", ("joint 1 (q1).inertia", "a list of 6 numbers",
                                                   "[0.05, 0.05, 0.01, 0.0, 0.0]")),
    (3, "qlim", "[0.0, 0.1, 0.2]", ("joint 3 (q3).qlim", "a list of 2 numbers", "[0.0, 0.1, 0.2]")),
    (3, "qlim", "[]", ("joint 3 (q3).qlim", "a list of 2 numbers", "[]")),
    # not a list at all
    (3, "qlim", "0.2", ("joint 3 (q3).qlim", "a list of 2 numbers", "0.2")),
    (2, "com", '"centre"', ("joint 2 (q2).com", "a list of 3 numbers", "'centre'")),
    # a table where a number goes
    (2, "a", "{ value = 0.25 }", ("joint 2 (q2).a", "expected a number", "dict")),
    # a string field of the wrong type or value
    (2, "type", "1", ("joint 2 (q2).type", "expected a string", "1")),
    (2, "type", '"rotary"', ("joint 2 (q2).type", "'rotary'", "'revolute', 'prismatic'")),
    (1, "motor", "5", ("joint 1 (q1).motor", "expected a table", "5")),
])
def test_wrong_type_in_joint(tmp_path, i, key, value, parts):
    fails(tmp_path, set_field(DEFAULT, i, key, value), *parts)


@pytest.mark.parametrize("key, value, parts", [
    ("name", "42", ("name", "expected a string", "int", "42")),
    ("name", '["scara"]', ("name", "expected a string", "['scara']")),
    ("description", "3.5", ("description", "expected a string", "3.5")),
    ("convention", "1", ("convention", "expected a string", "1")),
    ("gravity", "-9.81", ("top level.gravity", "a list of 3 numbers", "-9.81")),
    ("gravity", "[0.0, -9.81]", ("top level.gravity", "a list of 3 numbers", "[0.0, -9.81]")),
    ("gravity", '[0.0, 0.0, "down"]', ("top level.gravity[2]", "expected a number", "'down'")),
])
def test_wrong_type_at_top_level(tmp_path, key, value, parts):
    fails(tmp_path, set_top(DEFAULT, key, value), *parts)


def test_non_string_joint_name(tmp_path):
    # the joint has no usable name, so it is named by its position only
    fails(tmp_path, set_field(DEFAULT, 2, "name", "2"), "joint 2", "name", "expected a string", "int 2")


def test_joint_not_a_table(tmp_path):
    fails(tmp_path, 'name = "r"\njoint = [1, 2]\n', "top level", "[[joint]]")


@pytest.mark.parametrize("key, value, parts", [
    ("Jm", '"small"', ("joint 1 (q1).motor.Jm", "expected a number", "'small'")),
    ("G", "true", ("joint 1 (q1).motor.G", "expected a number", "True")),
    ("Tc", "0.1", ("joint 1 (q1).motor.Tc", "a list of 2 numbers", "0.1")),
    ("Tc", "[0.1, -0.1, 0.0]", ("joint 1 (q1).motor.Tc", "a list of 2 numbers", "[0.1, -0.1, 0.0]")),
    ("peak_torque", '"3.8"', ("joint 1 (q1).motor.peak_torque", "expected a number", "'3.8'")),
])
def test_wrong_type_in_motor(tmp_path, key, value, parts):
    fails(tmp_path, set_motor(DEFAULT, 1, key, value), *parts)


def test_motor_note_must_be_a_string(tmp_path):
    fails(tmp_path, add_motor(DEFAULT, 2, "note = 7"), "joint 2 (q2).motor.note", "expected a string", "7")
    spec = read_robot(write(tmp_path, add_motor(DEFAULT, 2, 'note = "from the datasheet"')))
    assert spec.joints[1].motor.Jm == 0.001


# ---------------------------------------------------------------------------------------------
# joint limits and mass


@pytest.mark.parametrize("qlim, parts", [
    ("[0.1, 0.1]", ("lower limit 0.1", "upper limit 0.1")),  # equal
    ("[0.2, 0.0]", ("lower limit 0.2", "upper limit 0")),  # reversed
])
def test_qlim_lower_must_be_below_upper(tmp_path, qlim, parts):
    fails(tmp_path, set_field(DEFAULT, 3, "qlim", qlim), "joint 3 (q3).qlim", "must be below", *parts)


@pytest.mark.parametrize("mass, shown", [("0.0", "got 0"), ("0", "got 0"), ("-1.5", "got -1.5"), ("-0.0", "got -0")])
def test_mass_must_be_positive(tmp_path, mass, shown):
    fails(tmp_path, set_field(DEFAULT, 4, "mass", mass), "joint 4 (q4).mass", "> 0", shown)


# ---------------------------------------------------------------------------------------------
# inertia tensors


@pytest.mark.parametrize("inertia, shown", [
    # a big product of inertia: the 2x2 minor Ixx Iyy - Ixy^2 < 0
    ("[0.05, 0.05, 0.01, 0.2, 0.0, 0.0]", "0.2"),
    # a big Iyz: the 2x2 minor is fine, the determinant is not
    ("[0.05, 0.05, 0.01, 0.0, 0.03, 0.0]", "0.03"),
    # a big Ixz
    ("[0.05, 0.05, 0.01, 0.0, 0.0, -0.04]", "-0.04"),
    # all zero (a point mass) is not positive definite either
    ("[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]", "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"),
])
def test_inertia_not_positive_definite(tmp_path, inertia, shown):
    fails(tmp_path, set_field(DEFAULT, 1, "inertia", inertia), "joint 1 (q1).inertia", "not positive definite",
          "minor", "must be > 0", shown)


@pytest.mark.parametrize("inertia, rule", [
    ("[0.01, 0.01, 0.05, 0.0, 0.0, 0.0]", "Ixx + Iyy >= Izz"),
    ("[0.05, 0.01, 0.01, 0.0, 0.0, 0.0]", "Iyy + Izz >= Ixx"),
    ("[0.01, 0.05, 0.01, 0.0, 0.0, 0.0]", "Izz + Ixx >= Iyy"),
])
def test_inertia_breaks_triangle_inequality(tmp_path, inertia, rule):
    fails(tmp_path, set_field(DEFAULT, 2, "inertia", inertia), "joint 2 (q2).inertia", "triangle inequality",
          rule, inertia, "0.02 < 0.05")


def test_inertia_on_the_triangle_boundary_is_accepted(tmp_path):
    # a thin flat plate in the xy plane: Izz = Ixx + Iyy exactly
    spec = read_robot(write(tmp_path, set_field(DEFAULT, 2, "inertia", "[0.01, 0.02, 0.03, 0.0, 0.0, 0.0]")))
    assert spec.joints[1].inertia == (0.01, 0.02, 0.03, 0.0, 0.0, 0.0)


def test_inertia_with_small_products_is_accepted(tmp_path):
    spec = read_robot(write(tmp_path, set_field(DEFAULT, 1, "inertia", "[0.05, 0.05, 0.01, 0.001, -0.002, 0.003]")))
    assert spec.joints[0].inertia[3:] == (0.001, -0.002, 0.003)


# ---------------------------------------------------------------------------------------------
# motors


@pytest.mark.parametrize("G", ["0.0", "0", "-0.0"])
def test_zero_gear_ratio(tmp_path, G):
    fails(tmp_path, set_motor(DEFAULT, 2, "G", G), "joint 2 (q2).motor.G", "must not be zero", "got ")


def test_negative_gear_ratio_is_allowed(tmp_path):
    spec = read_robot(write(tmp_path, set_motor(DEFAULT, 2, "G", "-100.0")))
    assert spec.joints[1].motor.G == -100.0
    assert spec.joints[1].motor.joint_torque_limit == pytest.approx(380.0)


@pytest.mark.parametrize("Tc", ["[-0.1, -0.1]", "[0.1, 0.1]", "[-0.1, 0.1]"])
def test_coulomb_friction_signs(tmp_path, Tc):
    fails(tmp_path, set_motor(DEFAULT, 2, "Tc", Tc), "joint 2 (q2).motor.Tc", "Tc_pos >= 0", "Tc_neg <= 0",
          Tc)


def test_coulomb_friction_with_the_right_signs(tmp_path):
    spec = read_robot(write(tmp_path, set_motor(DEFAULT, 2, "Tc", "[0.02, -0.03]")))
    assert spec.joints[1].motor.Tc == (0.02, -0.03)


@pytest.mark.parametrize("key, value", [("Jm", "-0.001"), ("B", "-0.0005")])
def test_negative_rotor_inertia_or_viscous_friction(tmp_path, key, value):
    fails(tmp_path, set_motor(DEFAULT, 3, key, value), f"joint 3 (q3).motor.{key}", ">= 0", f"got {value}")


@pytest.mark.parametrize("key, value", [("peak_torque", "0.0"), ("max_speed", "-314.0")])
def test_motor_limits_must_be_positive(tmp_path, key, value):
    fails(tmp_path, set_motor(DEFAULT, 4, key, value), f"joint 4 (q4).motor.{key}", "> 0",
          f"got {float(value):g}")


# ---------------------------------------------------------------------------------------------
# non-finite numbers, as TOML writes them


@pytest.mark.parametrize("i, key, value, field_, shown", [
    # scalars
    (1, "mass", "nan", "joint 1 (q1).mass", "nan"),
    (2, "alpha", "inf", "joint 2 (q2).alpha", "inf"),
    (2, "a", "-inf", "joint 2 (q2).a", "-inf"),
    (4, "d", "+inf", "joint 4 (q4).d", "inf"),
    (3, "theta", "-nan", "joint 3 (q3).theta", "nan"),
    # vectors
    (2, "com", "[0.125, nan, 0.0]", "joint 2 (q2).com[1]", "nan"),
    (3, "qlim", "[-inf, inf]", "joint 3 (q3).qlim[0]", "-inf"),
    (3, "qlim", "[0.0, inf]", "joint 3 (q3).qlim[1]", "inf"),
    (1, "inertia", "[0.05, 0.05, inf, 0.0, 0.0, 0.0]", "joint 1 (q1).inertia[2]", "inf"),
])
def test_non_finite_in_joint(tmp_path, i, key, value, field_, shown):
    fails(tmp_path, set_field(DEFAULT, i, key, value), field_, "expected a finite number", f"got {shown}")


@pytest.mark.parametrize("key, value, field_, shown", [
    ("Jm", "nan", "joint 1 (q1).motor.Jm", "nan"),
    ("G", "inf", "joint 1 (q1).motor.G", "inf"),
    ("Tc", "[0.0, -inf]", "joint 1 (q1).motor.Tc[1]", "-inf"),
    ("peak_torque", "inf", "joint 1 (q1).motor.peak_torque", "inf"),
])
def test_non_finite_in_motor(tmp_path, key, value, field_, shown):
    fails(tmp_path, set_motor(DEFAULT, 1, key, value), field_, "expected a finite number", shown)


def test_non_finite_gravity(tmp_path):
    fails(tmp_path, set_top(DEFAULT, "gravity", "[0.0, 0.0, -inf]"), "top level.gravity[2]",
          "expected a finite number", "-inf")


@pytest.mark.parametrize("value", ["1" + "0" * 400, "-" + "9" * 400])
def test_integer_too_large_for_a_float(tmp_path, value):
    # TOML integers are 64-bit, but tomllib reads any length; math.isfinite() of such an int overflows
    fails(tmp_path, set_field(DEFAULT, 1, "mass", value), "joint 1 (q1).mass", "expected a finite number")
    fails(tmp_path, set_field(DEFAULT, 1, "com", f"[0.0, {value}, 0.0]"), "joint 1 (q1).com[1]",
          "expected a finite number")


# ---------------------------------------------------------------------------------------------
# files that cannot be read as a robot file at all


@pytest.mark.parametrize("content", [
    "this is not toml = = [\n",
    DEFAULT[: DEFAULT.index("motor = {") + 12],  # cut inside an inline table
    DEFAULT + "\nname = \"again\"\n",  # a key defined twice
    "<robot name='scara'/>\n",
    'name = "r"\nx = 1' + "0" * 5000 + "\n",  # tomllib raises a plain ValueError (int string limit)
    "x = " + "[" * 100_000 + "]" * 100_000 + "\n",  # tomllib raises RecursionError
])
def test_not_toml(tmp_path, content):
    fails(tmp_path, content, "not a valid TOML file")


def test_not_toml_names_the_place(tmp_path):
    fails(tmp_path, DEFAULT + "\nname = \"again\"\n", "not a valid TOML file", "line")


def test_not_utf8(tmp_path):
    text = set_top(DEFAULT, "description", '"bras à 4 axes"')
    msg = fails(tmp_path, text.encode("latin-1"), "not UTF-8")
    assert "0xe0" in msg  # the offending byte


def test_utf16_is_not_utf8(tmp_path):
    fails(tmp_path, DEFAULT.encode("utf-16"), "not UTF-8")


def test_missing_file(tmp_path):
    path = tmp_path / "no_such_robot.toml"
    with pytest.raises(RobotFileError) as info:
        read_robot(path)
    assert isinstance(info.value, ScaraSymError)
    for part in (str(path), "cannot read", "No such file"):
        assert part in str(info.value)


def test_directory_is_not_a_robot_file(tmp_path):
    with pytest.raises(RobotFileError) as info:
        read_robot(tmp_path)
    assert str(tmp_path) in str(info.value) and "cannot read" in str(info.value)


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root reads any file")
def test_unreadable_file(tmp_path):
    path = write(tmp_path, DEFAULT)
    path.chmod(0)
    try:
        with pytest.raises(RobotFileError) as info:
            read_robot(path)
        assert str(path) in str(info.value) and "Permission denied" in str(info.value)
    finally:
        path.chmod(0o600)


# ---------------------------------------------------------------------------------------------
# base and tool transforms


ROT_Z90 = "[[0, -1, 0, 0.1], [1, 0, 0, 0.2], [0, 0, 1, 0.3], [0, 0, 0, 1]]"


@pytest.mark.parametrize("key", ["base", "tool"])
@pytest.mark.parametrize("value, parts", [
    # not 4x4
    ("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]", ("4x4",)),
    ("[[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]", ("4x4",)),
    ("[1, 0, 0, 0]", ("4x4", "[1, 0, 0, 0]")),
    ("1.0", ("4x4", "1.0")),
    # a bad last row
    ("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]", ("[3]", "[0, 0, 0, 1]", "[0.0, 0.0, 1.0, 1.0]")),
    ("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]", ("[3]", "[0, 0, 0, 1]", "[0.0, 0.0, 0.0, 2.0]")),
    # a rotation part that is not orthonormal
    ("[[2, 0, 0, 0], [0, 2, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]]", ("not orthonormal", "differs from I by 3")),
    ("[[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", ("not orthonormal", "tolerance")),
    ("[[0.7071, -0.7071, 0, 0], [0.7071, 0.7071, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", ("not orthonormal",)),
    # orthonormal but a reflection
    ("[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]]", ("reflection", "determinant")),
    # bad entries
    ("[[1, 0, 0, \"x\"], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", ("[0][3]", "expected a number", "'x'")),
    ("[[1, 0, 0, nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", ("[0][3]", "expected a finite number", "nan")),
])
def test_bad_transform(tmp_path, key, value, parts):
    fails(tmp_path, add_top(DEFAULT, f"{key} = {value}"), key, *parts)


@pytest.mark.parametrize("key", ["base", "tool"])
def test_good_transform(tmp_path, key):
    spec = read_robot(write(tmp_path, add_top(DEFAULT, f"{key} = {ROT_Z90}")))
    assert getattr(spec, key) == ((0.0, -1.0, 0.0, 0.1), (1.0, 0.0, 0.0, 0.2), (0.0, 0.0, 1.0, 0.3),
                                  (0.0, 0.0, 0.0, 1.0))
    assert getattr(spec, "tool" if key == "base" else "base") == IDENTITY4


# ---------------------------------------------------------------------------------------------
# D-H fields that do not belong to the joint's type


def test_theta_for_a_revolute_joint(tmp_path):
    fails(tmp_path, add_field(DEFAULT, 1, "theta = 0.5"), "joint 1 (q1).theta", "revolute", "joint variable",
          "offset", "0.5")


def test_d_for_a_prismatic_joint(tmp_path):
    fails(tmp_path, add_field(DEFAULT, 3, "d = 0.05"), "joint 3 (q3).d", "prismatic", "joint variable", "offset",
          "0.05")


def test_the_constant_parts_are_read(tmp_path):
    text = set_field(add_field(DEFAULT, 2, "offset = 0.1"), 3, "theta", "0.25")
    spec = read_robot(write(tmp_path, text))
    assert spec.joints[1].offset == 0.1
    assert spec.joints[2].theta == 0.25 and spec.joints[2].d == 0.0


# ---------------------------------------------------------------------------------------------
# names and convention


def test_duplicate_joint_names(tmp_path):
    fails(tmp_path, set_field(DEFAULT, 3, "name", '"q1"'), "joint 3 (q1)", "unique", "'q1'", "joint 1")


def test_duplicate_joint_name_with_a_default_name(tmp_path):
    # joint 1 has no name (so is q1); joint 2 calls itself q1 too
    two = MINIMAL + SEP + MINIMAL.split(SEP)[1]
    two = add_field(two, 2, 'name = "q1"')
    fails(tmp_path, two, "joint 2 (q1)", "unique", "'q1'", "joint 1")


@pytest.mark.parametrize("value", ['"craig"', '"Modified"', '"dh"', '""'])
def test_convention_must_be_modified_or_standard(tmp_path, value):
    fails(tmp_path, set_top(DEFAULT, "convention", value), "top level.convention", value.replace('"', "'"),
          "'modified', 'standard'")


def test_standard_convention_is_accepted(tmp_path):
    assert read_robot(write(tmp_path, set_top(DEFAULT, "convention", '"standard"'))).convention == "standard"


@pytest.mark.parametrize("value", ["scara tutorial", "scara-tutorial", "2dof", "", "scara.v2", "class", "import"])
def test_name_must_be_an_identifier(tmp_path, value):
    fails(tmp_path, set_top(DEFAULT, "name", f'"{value}"'), "name", repr(value), "identifier", "not a keyword")


# ---------------------------------------------------------------------------------------------
# the default file


SEED_DYNAMICS = [  # m, r, I, Jm, G, B (SEED.md, section 4.2 of the tutorial)
    (2.0, (0.0, 0.0, -0.15), (0.05, 0.05, 0.01, 0.0, 0.0, 0.0), 0.001, 100.0, 0.001),
    (1.5, (0.125, 0.0, 0.0), (0.03, 0.03, 0.005, 0.0, 0.0, 0.0), 0.001, 100.0, 0.001),
    (0.8, (0.1, 0.0, 0.0), (0.01, 0.01, 0.002, 0.0, 0.0, 0.0), 0.0005, 50.0, 0.0005),
    (0.3, (0.0, 0.0, 0.05), (0.001, 0.001, 0.0005, 0.0, 0.0, 0.0), 0.0002, 50.0, 0.0002),
]


@pytest.fixture(scope="module")
def spec() -> RobotSpec:
    return read_robot(DEFAULT_PATH)


def test_default_file_kinematics(spec):
    assert spec.name == "scara_tutorial"
    assert spec.convention == "modified"
    assert spec.n == 4
    assert spec.joint_types == "RRPR"
    assert [j.name for j in spec.joints] == ["q1", "q2", "q3", "q4"]
    assert [j.type for j in spec.joints] == ["revolute", "revolute", "prismatic", "revolute"]
    q1, q2, q3, q4 = spec.joints
    assert all(j.alpha == 0.0 for j in spec.joints)
    assert (q1.a, q1.d) == (0.0, 0.3)  # d1
    assert (q2.a, q2.d) == (0.25, 0.0)  # a1
    assert (q3.a, q3.theta) == (0.2, 0.0)  # a2
    assert (q4.a, q4.d) == (0.0, 0.1)  # d4
    assert all(j.offset == 0.0 for j in spec.joints)
    assert q3.qlim == (0.0, 0.2)
    for j in (q1, q2, q4):
        assert j.qlim == (-math.pi, math.pi)
    assert spec.gravity == (0.0, 0.0, -9.81)
    assert spec.base == IDENTITY4 and spec.tool == IDENTITY4
    assert spec.source == str(DEFAULT_PATH)


def test_default_file_dynamics(spec):
    for j, (m, r, inertia, Jm, G, B) in zip(spec.joints, SEED_DYNAMICS):
        assert j.mass == m
        assert j.com == r
        assert j.inertia == inertia
        assert (j.motor.Jm, j.motor.G, j.motor.B) == (Jm, G, B)
        assert j.motor.Tc == (0.0, 0.0)
    assert [j.mass for j in spec.joints] == [2.0, 1.5, 0.8, 0.3]


def test_params_order(spec):
    assert LINK_PARAMS == ("m", "rx", "ry", "rz", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz", "Jm", "G", "B",
                           "Tc_pos", "Tc_neg")
    assert GLOBAL_PARAMS == ("gx", "gy", "gz")
    p = spec.params()
    names = spec.param_names()
    geometry = ("d_1", "a_1", "a_2", "d_4") + tuple(f"q{b}_{i}" for i in range(1, 5) for b in ("min", "max"))
    assert len(p) == len(names) == 15 * spec.n + 3 + len(geometry)
    assert names[:15] == tuple(f"{x}_1" for x in LINK_PARAMS)
    assert names[15 * spec.n:15 * spec.n + 3] == GLOBAL_PARAMS == spec.dynamic_param_names()[-3:]
    assert names[15 * spec.n + 3:] == geometry  # the non-zero lengths in chain order, then the limits
    assert len(set(names)) == len(names)
    values = dict(zip(names, p))
    for i, (m, r, inertia, Jm, G, B) in enumerate(SEED_DYNAMICS, start=1):
        block = (m, *r, *inertia, Jm, G, B, 0.0, 0.0)
        assert tuple(values[f"{x}_{i}"] for x in LINK_PARAMS) == block
        assert p[15 * (i - 1): 15 * i] == block
    assert (values["gx"], values["gy"], values["gz"]) == (0.0, 0.0, -9.81)
    assert [values[x] for x in ("d_1", "a_1", "a_2", "d_4", "qmin_3", "qmax_3")] == [0.3, 0.25, 0.2, 0.1, 0.0, 0.2]


def test_without_motors(tmp_path):
    spec = read_robot(write(tmp_path, set_motor(DEFAULT, 2, "Tc", "[0.02, -0.03]")))
    rigid = spec.without_motors()
    for j, r in zip(spec.joints, rigid.joints):
        assert (r.motor.Jm, r.motor.B, r.motor.Tc) == (0.0, 0.0, (0.0, 0.0))
        assert r.motor.G == j.motor.G
        assert (r.motor.peak_torque, r.motor.max_speed) == (j.motor.peak_torque, j.motor.max_speed)
        assert (r.name, r.type, r.alpha, r.a, r.d, r.theta, r.qlim, r.mass, r.com, r.inertia) == \
               (j.name, j.type, j.alpha, j.a, j.d, j.theta, j.qlim, j.mass, j.com, j.inertia)
    assert [j.motor.G for j in rigid.joints] == [100.0, 100.0, 50.0, 50.0]
    assert spec.joints[1].motor.Tc == (0.02, -0.03)  # the original is untouched
    assert spec.joints[0].motor.Jm == 0.001
    assert (rigid.name, rigid.gravity, rigid.source, rigid.text_sha256) == \
           (spec.name, spec.gravity, spec.source, spec.text_sha256)
    p = rigid.params()
    assert len(p) == len(spec.param_names()) and p[60:] == spec.params()[60:]  # gravity and geometry kept
    for i in range(4):
        block = p[15 * i: 15 * (i + 1)]
        assert block[10] == 0.0 and block[12:] == (0.0, 0.0, 0.0)  # Jm, B, Tc_pos, Tc_neg
        assert block[11] == spec.joints[i].motor.G


def test_spec_is_immutable(spec):
    with pytest.raises(AttributeError):
        spec.name = "other"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        spec.joints[0].mass = 1.0  # type: ignore[misc]


def test_text_sha256(tmp_path, spec):
    assert spec.text_sha256 == hashlib.sha256(DEFAULT_PATH.read_bytes()).hexdigest()
    # a comment changes the bytes, so the hash, but not the robot
    path = write(tmp_path, DEFAULT + "# a comment\n")
    other = read_robot(path)
    assert other.text_sha256 == hashlib.sha256(path.read_bytes()).hexdigest() != spec.text_sha256
    assert other.params() == spec.params()
    # parse_robot hashes the same bytes whether given text or bytes
    raw = DEFAULT_PATH.read_bytes()
    assert parse_robot(raw).text_sha256 == parse_robot(raw.decode("utf-8")).text_sha256 == spec.text_sha256


def test_read_robot_takes_str_paths(spec):
    assert read_robot(str(DEFAULT_PATH)) == spec


def test_parse_robot_names_its_source():
    with pytest.raises(RobotFileError, match=r"^robot\.toml: joint 1 \(q1\)\.mass"):
        parse_robot(set_field(MINIMAL, 1, "mass", "-1.0"), source="robot.toml")
    with pytest.raises(RobotFileError, match=r"^<string>: "):
        parse_robot("not toml = =")


# ---------------------------------------------------------------------------------------------
# reading never evaluates anything


def test_reading_never_evaluates_code(tmp_path, monkeypatch):
    marker = tmp_path / "PWNED"
    payload = f"__import__('os').system('touch {marker}')"
    calls = []

    def trap(name):
        def f(*args, **kwargs):
            calls.append(name)
            raise AssertionError(f"{name} called while reading a robot file")
        return f

    for mod, attr in ((builtins, "eval"), (builtins, "exec"), (os, "system"), (os, "popen"), (subprocess, "Popen")):
        monkeypatch.setattr(mod, attr, trap(attr))
    try:
        # as the robot's name: rejected as a plain string that is not an identifier
        path = write(tmp_path, set_top(DEFAULT, "name", f'"{payload}"'))
        with pytest.raises(RobotFileError) as info:
            read_robot(path)
        # as a description or a joint name: kept as plain text
        desc = read_robot(write(tmp_path, set_top(DEFAULT, "description", f'"{payload}"'), "desc.toml"))
        jname = read_robot(write(tmp_path, set_field(DEFAULT, 2, "name", f'"{payload}"'), "joint.toml"))
        # where a number goes: a string, not a number
        with pytest.raises(RobotFileError) as num:
            read_robot(write(tmp_path, set_field(DEFAULT, 1, "mass", f'"{payload}"'), "mass.toml"))
    finally:
        monkeypatch.undo()
    assert calls == []
    assert not marker.exists()
    assert "identifier" in str(info.value) and repr(payload) in str(info.value)
    assert desc.description == payload
    assert jname.joints[1].name == payload
    assert "expected a number" in str(num.value) and repr(payload) in str(num.value)
