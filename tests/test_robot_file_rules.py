"""The robot-file rules of issue 10: inertias checked on their principal moments, magnitude bounds,
angles that look like degrees, `[joint]` for `[[joint]]`, typo'd keys; and `with_params` /
`with_payload` applying the reader's own rules, naming the parameter.

Expected principal moments are worked out by hand here (a tensor built as R diag(I1, I2, I3) R^T
with a known rotation R), not by the code under test.
"""
from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym.spec import parse_robot, read_robot
from scara_sym.errors import InputError, RobotFileError, RobotFileWarning, ScaraSymError

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_PATH = Path(scara_sym.__file__).parent / "robots" / "scara_tutorial.toml"
DEFAULT = DEFAULT_PATH.read_text(encoding="utf-8")
SHIPPED = sorted((Path(scara_sym.__file__).parent / "robots").glob("*.toml")) + sorted((ROOT / "tests" / "robots").glob("*.toml"))
SEP = "[[joint]]\n"


def _joint_edit(text: str, i: int, key: str, value: str) -> str:
    """Set (or add) joint i's (1-based) `key = value`."""
    parts = text.split(SEP)
    new, n = re.subn(rf"^{re.escape(key)} = .*$", lambda _m: f"{key} = {value}", parts[i], count=1, flags=re.M)
    parts[i] = new if n else f"{key} = {value}\n" + parts[i]
    return SEP.join(parts)


def _motor_edit(text: str, i: int, key: str, value: str) -> str:
    parts = text.split(SEP)
    line = re.search(r"^motor = \{.*\}$", parts[i], flags=re.M).group(0)
    new, n = re.subn(rf"\b{re.escape(key)} = (\[[^\]]*\]|[^,}}]+)", lambda _m: f"{key} = {value} ", line, count=1)
    assert n == 1
    parts[i] = parts[i].replace(line, new)
    return SEP.join(parts)


def _top_edit(text: str, key: str, value: str) -> str:
    parts = text.split(SEP)
    new, n = re.subn(rf"^{re.escape(key)} = .*$", lambda _m: f"{key} = {value}", parts[0], count=1, flags=re.M)
    parts[0] = new if n else parts[0] + f"{key} = {value}\n\n"
    return SEP.join(parts)


def _refused(text: str, *parts: str, source: str = "robot.toml") -> str:
    with pytest.raises(RobotFileError) as info:
        parse_robot(text, source=source)
    msg = str(info.value)
    for part in parts:
        assert part in msg, f"{part!r} is not in the message {msg!r}"
    return msg


def _fmt(v) -> str:
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


def _rotated(moments, axis: str, angle: float) -> list[float]:
    """[Ixx, Iyy, Izz, Ixy, Iyz, Ixz] of R diag(moments) R^T, R a rotation by `angle` about `axis`."""
    c, s = math.cos(angle), math.sin(angle)
    R = {"x": [[1, 0, 0], [0, c, -s], [0, s, c]], "y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
         "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]
    R = np.array(R, dtype=float)
    T = R @ np.diag(moments) @ R.T
    return [T[0, 0], T[1, 1], T[2, 2], T[0, 1], T[1, 2], T[0, 2]]


# ---------------------------------------------------------------------------------------------
# item 8: inertias no body can have


def test_issue_example_inertia_is_refused_on_its_principal_moments():
    # [[0.05, 0.045], [0.045, 0.05]] has eigenvalues 0.05 -+ 0.045; Izz = 0.05: moments 0.005, 0.05, 0.095
    # (the diagonal 0.05, 0.05, 0.05 passes the triangle inequality; the principal moments do not)
    msg = _refused(_joint_edit(DEFAULT, 2, "inertia", "[0.05, 0.05, 0.05, 0.045, 0, 0]"),
                   "robot.toml: joint 2 (q2).inertia", "principal moments", "[0.005, 0.05, 0.095]",
                   "triangle inequality", "0.055 < 0.095", "by 0.04 kg m^2")
    assert "largest principal moment" in msg


def test_rotated_impossible_body_is_refused():
    # diag(0.002, 0.03, 0.04): 0.002 + 0.03 < 0.04 by 0.008; turned 45 deg about y it becomes
    # Ixx = Izz = 0.021, Iyy = 0.03, Ixz = -0.019, whose diagonal obeys the triangle inequality
    inertia = _rotated([0.002, 0.03, 0.04], "y", math.pi / 4)
    assert inertia[0] + inertia[2] > inertia[1] and inertia[0] + inertia[1] > inertia[2]
    _refused(_joint_edit(DEFAULT, 3, "inertia", _fmt(inertia)), "joint 3 (q3).inertia", "[0.002, 0.03, 0.04]",
             "by 0.008 kg m^2")


@pytest.mark.parametrize("axis, angle", [("x", 0.3), ("y", 1.1), ("z", -0.7)])
def test_rotated_real_body_is_accepted(axis, angle):
    # a solid box 0.3 x 0.2 x 0.1 m of 2 kg: I = m/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2), turned
    m, (a, b, c) = 2.0, (0.3, 0.2, 0.1)
    box = [m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b)]
    inertia = _rotated(box, axis, angle)
    spec = parse_robot(_joint_edit(DEFAULT, 1, "inertia", _fmt(inertia)))
    assert spec.joints[0].inertia == pytest.approx(inertia, rel=0, abs=0)


def test_thin_rotated_plate_on_the_triangle_boundary_is_accepted():
    # a flat plate: I3 = I1 + I2 exactly in exact arithmetic; rotated, round-off must not refuse it
    inertia = _rotated([0.01, 0.02, 0.03], "x", 0.4)
    parse_robot(_joint_edit(DEFAULT, 2, "inertia", _fmt(inertia)))


# ---------------------------------------------------------------------------------------------
# with_params / with_payload: the reader's rules, naming the parameter


# (parameter changes, parts of the message, the same edit as a robot file: it must be refused too)
PARAM_CASES = [
    ({"Jm_1": -1.0}, ("Jm_1 = -1", "must be >= 0", "rotor inertia of joint 1 (q1)"),
     lambda t: _motor_edit(t, 1, "Jm", "-1.0")),
    ({"B_2": -1.0}, ("B_2 = -1", "must be >= 0", "viscous friction of joint 2 (q2)"),
     lambda t: _motor_edit(t, 2, "B", "-1.0")),
    ({"Tc_pos_3": -1.0}, ("Tc_pos_3 = -1", "must be >= 0", "Coulomb friction for positive velocity of joint 3"),
     lambda t: _motor_edit(t, 3, "Tc", "[-1.0, 0.0]")),
    ({"Tc_neg_4": 0.5}, ("Tc_neg_4 = 0.5", "must be <= 0", "negative velocity of joint 4 (q4)"),
     lambda t: _motor_edit(t, 4, "Tc", "[0.0, 0.5]")),
    ({"m_4": 0.0}, ("m_4 = 0", "must be > 0 kg", "mass of link 4 (q4)"), lambda t: _joint_edit(t, 4, "mass", "0.0")),
    ({"m_2": -1.0}, ("m_2 = -1", "must be > 0 kg"), lambda t: _joint_edit(t, 2, "mass", "-1.0")),
    ({"m_1": math.nan}, ("m_1 = nan", "not a finite number"), lambda t: _joint_edit(t, 1, "mass", "nan")),
    ({"G_2": 0.0}, ("G_2 = 0", "must not be zero", "gear ratio of joint 2"), lambda t: _motor_edit(t, 2, "G", "0.0")),
    ({"G_1": 1e200}, ("G_1 = 1e+200", "at most 1e6"), lambda t: _motor_edit(t, 1, "G", "1e200")),
    ({"G_1": 1e-9}, ("G_1 = 1e-09", "at least 1e-6"), lambda t: _motor_edit(t, 1, "G", "1e-9")),
    ({"rx_3": 1e200}, ("rx_3 = 1e+200", "at most 1e3 m", "centre of mass x of link 3"),
     lambda t: _joint_edit(t, 3, "com", "[1e200, 0.0, 0.0]")),
    ({"m_1": 1e308}, ("m_1 = 1e+308", "at most 1e6 kg"), lambda t: _joint_edit(t, 1, "mass", "1e308")),
    ({"gz": 1e5}, ("gz = 100000", "at most 1e3 m/s^2", "gravity z"), lambda t: _top_edit(t, "gravity", "[0.0, 0.0, 1e5]")),
    # the motor as the joint sees it: G^2 B = 100^2 * 1e6 (each factor within its own bound)
    ({"B_1": 1e6}, ("B_1 of joint 1 (q1)", "G^2 B = 1e+10 N m s/rad", "at most 1e6"),
     lambda t: _motor_edit(t, 1, "B", "1e6")),
    ({"Ixy_2": 0.02}, ("inertia of link 2 (q2)", "Ixy_2", "principal moments", "[0.005, 0.01, 0.05]"),
     lambda t: _joint_edit(t, 2, "inertia", "[0.03, 0.03, 0.005, 0.02, 0.0, 0.0]")),
    ({"Ixx_1": -1.0}, ("inertia of link 1 (q1)", "not positive definite"),
     lambda t: _joint_edit(t, 1, "inertia", "[-1.0, 0.05, 0.01, 0.0, 0.0, 0.0]")),
]


@pytest.fixture(scope="module")
def robot():
    return scara_sym.load(backend="interpreted")


@pytest.mark.parametrize("changes, parts, file_edit", PARAM_CASES, ids=[str(c[0]) for c in PARAM_CASES])
def test_with_params_applies_the_readers_rules(robot, changes, parts, file_edit):
    with pytest.raises(RobotFileError) as info:
        robot.with_params(**changes)
    msg = str(info.value)
    assert msg.startswith("with_params: "), msg
    for part in parts:
        assert part in msg, f"{part!r} is not in {msg!r}"
    assert "robot.toml" not in msg  # the parameter is named, not a place in a file the user never wrote
    # the same value in a robot file is refused by the reader as well
    with pytest.raises(RobotFileError):
        parse_robot(file_edit(DEFAULT))


def test_with_params_accepts_what_the_reader_accepts(robot):
    # a negative gear ratio and asymmetric Coulomb friction are fine in a file and in with_params
    parse_robot(_motor_edit(_motor_edit(DEFAULT, 2, "G", "-80.0"), 2, "Tc", "[0.04, -0.06]"))
    other = robot.with_params(G_2=-80.0, Tc_pos_2=0.04, Tc_neg_2=-0.06, m_4=0.6)
    assert other.spec.joints[1].motor.G == -80.0 and other.spec.joints[1].motor.Tc == (0.04, -0.06)
    assert other.spec.joints[3].mass == 0.6


def test_spec_with_params_names_the_context_and_the_vector_length(robot):
    size = len(robot.param_names)
    with pytest.raises(RobotFileError, match=rf"^with_params: a parameter vector of {size} numbers .* got 5"):
        robot.spec.with_params([1.0] * 5)
    with pytest.raises(InputError, match=rf"with_params: the parameter vector must be {size} numbers .* shape \(5,\)"):
        robot.with_params([1.0] * 5)
    with pytest.raises(InputError, match=r"did you mean 'm_4'\?"):
        robot.with_params(mass_4=1.0)
    with pytest.raises(InputError, match=r"with_params: m_4 = 'heavy' is not a number"):
        robot.with_params(m_4="heavy")


@pytest.mark.parametrize("args, parts", [
    # the payload's own inertia: principal moments 0.005, 0.05, 0.095 (the issue's example)
    ((1.0, (0, 0, 0), (0.05, 0.05, 0.05, 0.045, 0, 0)), ("with_payload: the payload's inertia", "[0.005, 0.05, 0.095]")),
    ((1.0, (0, 0, 0), (-1e-3, 0, 0, 0, 0, 0)), ("with_payload: the payload's inertia", "not positive semi-definite")),
    ((1e7,), ("with_payload: the payload's mass = 10000000", "at most 1e6 kg")),
    ((1.0, (0, 1e4, 0)), ("with_payload: the payload's com[1] = 10000", "at most 1e3 m")),
    ((1.0, (0, 0, 0), (1e7, 1e7, 1e7, 0, 0, 0)), ("with_payload: the payload's inertia[0]", "at most 1e6 kg m^2")),
    # each value within its bound, the merged link not
    ((999_999.9,), ("with_payload", "merged into link 4", "m_4 = 1000000.2", "at most 1e6 kg", "mass of link 4 (q4)")),
])
def test_with_payload_applies_the_readers_rules(robot, args, parts):
    with pytest.raises(RobotFileError) as info:
        robot.with_payload(*args)
    for part in parts:
        assert part in str(info.value), f"{part!r} is not in {str(info.value)!r}"


def test_with_payload_point_mass_is_accepted(robot):
    loaded = robot.with_payload(0.5)  # zero inertia: a point mass on the tool axis
    assert loaded.spec.joints[-1].mass == pytest.approx(0.8)


# ---------------------------------------------------------------------------------------------
# item 9: magnitudes


@pytest.mark.parametrize("edit, parts", [
    # the issue's four
    (lambda t: _motor_edit(t, 1, "G", "1e200"), ("joint 1 (q1).motor.G", "at most 1e6", "got 1e+200")),
    (lambda t: _joint_edit(t, 2, "com", "[1e200, 0.0, 0.0]"), ("joint 2 (q2).com[0]", "at most 1e3 m", "1e+200")),
    (lambda t: _joint_edit(t, 3, "mass", "1e308"), ("joint 3 (q3).mass", "at most 1e6 kg", "1e+308")),
    (lambda t: _joint_edit(t, 2, "a", "1e154"), ("joint 2 (q2).a", "at most 1e3 m", "1e+154")),
    # every other bounded field
    (lambda t: _joint_edit(t, 1, "d", "-2e3"), ("joint 1 (q1).d", "at most 1e3 m", "-2000")),
    (lambda t: _joint_edit(t, 3, "offset", "5e3"), ("joint 3 (q3).offset", "at most 1e3 m", "5000")),
    (lambda t: _joint_edit(t, 3, "qlim", "[0.0, 1e4]"), ("joint 3 (q3).qlim[1]", "at most 1e3 m")),
    (lambda t: _joint_edit(t, 2, "alpha", "1e5"), ("joint 2 (q2).alpha", "at most 1e4 rad")),
    (lambda t: _joint_edit(t, 3, "theta", "-1e30"), ("joint 3 (q3).theta", "at most 1e4 rad")),
    (lambda t: _joint_edit(t, 1, "qlim", "[-1e300, 1.0]"), ("joint 1 (q1).qlim[0]", "at most 1e4 rad")),
    (lambda t: _joint_edit(t, 4, "inertia", "[1e7, 1e7, 1e7, 0.0, 0.0, 0.0]"),
     ("joint 4 (q4).inertia[0]", "at most 1e6 kg m^2")),
    (lambda t: _motor_edit(t, 2, "Jm", "2e6"), ("joint 2 (q2).motor.Jm", "at most 1e6 kg m^2")),
    (lambda t: _motor_edit(t, 2, "B", "2e6"), ("joint 2 (q2).motor.B", "at most 1e6 N m s/rad")),
    (lambda t: _motor_edit(t, 2, "Tc", "[2e6, 0.0]"), ("joint 2 (q2).motor.Tc[0]", "at most 1e6 N m")),
    (lambda t: _motor_edit(t, 2, "peak_torque", "1e300"), ("joint 2 (q2).motor.peak_torque", "at most 1e6 N m")),
    (lambda t: _motor_edit(t, 2, "max_speed", "1e300"), ("joint 2 (q2).motor.max_speed", "at most 1e6 rad/s")),
    (lambda t: _motor_edit(t, 2, "G", "-1e-7"), ("joint 2 (q2).motor.G", "at least 1e-6")),
    (lambda t: _top_edit(t, "gravity", "[0.0, 0.0, -1e200]"), ("gravity[2]", "at most 1e3 m/s^2")),
    (lambda t: _top_edit(t, "base", "[[1, 0, 0, 1e200], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"),
     ("base[0][3]", "at most 1e3 m")),
    (lambda t: _top_edit(t, "tool", "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5e3], [0, 0, 0, 1]]"),
     ("tool[2][3]", "at most 1e3 m")),
])
def test_magnitudes_beyond_the_bounds_are_refused_at_read_time(edit, parts):
    _refused(edit(DEFAULT), "robot.toml: ", *parts)


@pytest.mark.parametrize("key, value, parts", [
    # found by tests/test_fuzz_robot_file.py: B = 1e6 at the shaft of a G = 100 joint read, then the
    # derivation failed at its end with "forward dynamics does not invert inverse dynamics (error 7.4e-08)"
    ("B", "1e6", ("joint 1 (q1).motor.B", "G^2 B = 1e+10 N m s/rad", "at most 1e6", "G = 100")),
    ("Jm", "200.0", ("joint 1 (q1).motor.Jm", "G^2 Jm = 2e+06 kg m^2", "at most 1e6")),
    ("Tc", "[2e4, 0.0]", ("joint 1 (q1).motor.Tc[0]", "|G| Tc_pos = 2e+06 N m")),
    ("Tc", "[0.0, -2e4]", ("joint 1 (q1).motor.Tc[1]", "|G| |Tc_neg| = 2e+06 N m")),
])
def test_motor_terms_as_the_joint_sees_them_are_bounded(key, value, parts):
    _refused(_motor_edit(DEFAULT, 1, key, value), *parts)


def test_the_bounds_are_inclusive():
    text = _motor_edit(_motor_edit(_motor_edit(DEFAULT, 1, "G", "1e6"), 1, "Jm", "0.0"), 1, "B", "0.0")
    text = _joint_edit(text, 2, "a", "1e3")
    spec = parse_robot(_joint_edit(text, 4, "mass", "1e6"))
    assert (spec.joints[0].motor.G, spec.joints[1].a, spec.joints[3].mass) == (1e6, 1e3, 1e6)


# ---------------------------------------------------------------------------------------------
# item 10: angles in degrees by mistake


@pytest.mark.parametrize("edit, where, value, meant", [
    (lambda t: _joint_edit(t, 2, "alpha", "90"), "joint 2 (q2).alpha", "90", "radians(90) = 1.5708"),
    (lambda t: _joint_edit(t, 3, "theta", "-45.0"), "joint 3 (q3).theta", "-45", "radians(-45) = -0.785398"),
    (lambda t: _joint_edit(t, 1, "offset", "180"), "joint 1 (q1).offset", "180", "radians(180) = 3.14159"),
    (lambda t: _joint_edit(t, 4, "qlim", "[-170.0, 170.0]"), "joint 4 (q4).qlim[0]", "-170", "radians(-170)"),
])
def test_angle_beyond_two_pi_warns(tmp_path, edit, where, value, meant):
    path = tmp_path / "robot.toml"
    path.write_text(edit(DEFAULT))
    with pytest.warns(RobotFileWarning) as record:
        read_robot(path)
    msg = str(record[0].message)
    for part in (str(path), where, f"= {value}", "radians", "2 pi", meant):
        assert part in msg, f"{part!r} is not in {msg!r}"


def test_qlim_warning_allows_for_multi_turn_joints():
    with pytest.warns(RobotFileWarning, match="multi-turn joint") as record:
        parse_robot(_joint_edit(DEFAULT, 1, "qlim", "[-12.0, 12.0]"))
    assert len(record) == 2  # both limits


@pytest.mark.parametrize("edit", [
    lambda t: _joint_edit(t, 3, "offset", "10.0"),  # a prismatic joint's offset is a length
    lambda t: _joint_edit(t, 2, "d", "7.0"),  # a length
    lambda t: _joint_edit(t, 1, "qlim", f"[{-2 * math.pi!r}, {2 * math.pi!r}]"),  # exactly 2 pi (the UR20's)
])
def test_lengths_and_two_pi_do_not_warn(edit):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parse_robot(edit(DEFAULT))


def test_a_refused_file_gives_no_angle_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(RobotFileError, match="mass"):
            parse_robot(_joint_edit(_joint_edit(DEFAULT, 2, "alpha", "90"), 3, "mass", "-1"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_shipped_robots_parse_without_warnings(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_robot(path)


# ---------------------------------------------------------------------------------------------
# item 16: [joint] for [[joint]], typo'd keys


def test_every_joint_written_as_a_single_table():
    msg = _refused(DEFAULT.replace("[[joint]]", "[joint]"), "robot.toml: ", "lines 18, 30, 42, 55",
                   "[joint] declares a single table", "use [[joint]] (an array of tables")
    assert not msg.split(": ", 1)[1].startswith("Cannot")


def test_one_joint_written_as_a_single_table():
    # TOML's own words for this one are "Cannot overwrite a value"
    _refused(DEFAULT.replace("[[joint]]", "[joint]", 1), "line 18: [joint] declares a single table", "use [[joint]]")


def test_a_one_joint_file_with_a_single_table():
    text = 'name = "one"\n\n[joint]\ntype = "revolute"\nalpha = 0.0\na = 0.5\nqlim = [-1.0, 1.0]\nmass = 1.0\n' \
           'com = [0.25, 0.0, 0.0]\ninertia = [0.01, 0.02, 0.02, 0.0, 0.0, 0.0]\n\n[joint.motor]\nG = 10.0\n'
    _refused(text, "top level", "line 3", "'joint' is a single table", "use [[joint]]")
    # with a second joint after it (and its [joint.motor]), TOML itself fails: the same advice
    _refused(text + text.split("\n", 2)[2], "lines 3, 14", "use [[joint]]")


def test_motor_tables_in_the_wrong_form():
    motor = "motor = { Jm = 0.001, G = 100.0, B = 0.001, Tc = [0.0, 0.0], peak_torque = 3.8, max_speed = 314.0 }"
    _refused(DEFAULT.replace(motor, "[[joint.motor]]\nG = 2.0", 1), "joint 1 (q1).motor", "[[joint.motor]]",
             "one [joint.motor] table")
    _refused(DEFAULT.replace(motor, motor + "\n[joint.motor]\nG = 2.0", 1), "motor is given twice")
    _refused(DEFAULT.replace("[[joint]]", "[joint.motor]\nG = 2.0\n\n[[joint]]", 1),
             "[joint.motor] table belongs after its joint's [[joint]] header")


def test_a_key_given_twice():
    _refused(DEFAULT.replace("mass = 2.0", "mass = 2.0\nmass = 3.0", 1), "the key 'mass' is given twice")


@pytest.mark.parametrize("edit, where, hint", [
    (lambda t: t.replace("gravity =", "gravty ="), "top level", "'gravty' (did you mean 'gravity'?)"),
    (lambda t: t.replace("convention =", "convension ="), "top level", "did you mean 'convention'?"),
    (lambda t: t.replace("inertia =", "inertai =", 1), "joint 1 (q1)", "'inertai' (did you mean 'inertia'?)"),
    (lambda t: t.replace("qlim =", "q_lim =", 1), "joint 1 (q1)", "did you mean 'qlim'?"),
    (lambda t: t.replace("peak_torque =", "peak_torqe =", 1), "joint 1 (q1).motor", "did you mean 'peak_torque'?"),
    (lambda t: t.replace("Jm =", "jm =", 1), "joint 1 (q1).motor", "did you mean 'Jm'? keys are case-sensitive"),
    (lambda t: "mass = 2.0\n" + t, "top level", "'mass' (a joint field: it belongs after a [[joint]] header)"),
    (lambda t: t + "\ngravity = [0.0, 0.0, -9.81]\n", "joint 4 (q4)", "'gravity' (a top-level field"),
    (lambda t: t.replace("mass = 2.0", "mass = 2.0\nG = 3.0", 1), "joint 1 (q1)", "'G' (a motor field"),
    (lambda t: t.replace("Jm = 0.001,", "mass = 1.0, Jm = 0.001,", 1), "joint 1 (q1).motor",
     "'mass' (a joint field, not a motor field)"),
])
def test_unknown_keys_get_a_suggestion(edit, where, hint):
    _refused(edit(DEFAULT), f"robot.toml: {where}: unknown key", hint, "allowed:")


def test_unknown_key_without_a_near_name_gets_no_suggestion():
    msg = _refused(DEFAULT.replace("mass = 2.0", "mass = 2.0\ncolour = 1", 1), "unknown key 'colour'; allowed:")
    assert "did you mean" not in msg


def test_errors_are_scara_sym_errors():
    assert issubclass(RobotFileError, ScaraSymError) and issubclass(RobotFileWarning, UserWarning)


# -- the derivation's own numeric check judges a friction-dominated joint fairly ----------------------

def test_a_friction_dominated_joint_within_the_bounds_derives(tmp_path):
    """|G| Tc = 1e6 N m on a joint of 5e-4 kg m^2 (both within the reader's bounds): forward dynamics
    loses digits of qdd to round-off in tau - F, which the check must not take for a wrong model."""
    from scara_sym.derive.pipeline import check_functions, derive, write_generated

    text = _motor_edit(_motor_edit(DEFAULT, 4, "Tc", "[2e4, 0.0]"), 4, "Jm", "0.0")
    text = text.replace('name = "scara_tutorial"', 'name = "friction_heavy"')
    spec = parse_robot(text, "friction_heavy.toml")
    manifest = write_generated(derive(spec, text.encode(), progress=lambda m: None), tmp_path / "out",
                               progress=lambda m: None)
    assert manifest["robot"] == "friction_heavy"

    # and the check still refuses forward dynamics of another model (m_4 doubled)
    robot = scara_sym.load()
    other = robot.with_params(m_4=2 * robot.params[robot.param_names.index("m_4")])
    funcs = dict(robot.functions, forward_dynamics=other.functions["forward_dynamics"])
    with pytest.raises(ScaraSymError, match="forward dynamics does not invert inverse dynamics"):
        check_functions(robot.spec, funcs)


def test_one_vocabulary_of_joint_units():
    spec = parse_robot(DEFAULT, "scara_tutorial.toml")
    assert spec.units("position") == ("rad", "rad", "m", "rad")
    assert spec.units("effort") == ("N m", "N m", "N", "N m")
    assert spec.joints[2].unit("velocity") == "m/s" and spec.joints[0].unit("acceleration") == "rad/s^2"
    with pytest.raises(KeyError, match="the kinds are position"):
        spec.units("power")
