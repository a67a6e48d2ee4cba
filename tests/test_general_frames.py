"""General joint frames in the robot file (convention "frames": origin = { xyz, rpy }, unit axis):
the reader's rules, the rotation of inertia_rpy, one form per file, exact numbers in the
derivation, and the writers and runtime features on a general-frame robot."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import scara_sym
from scara_sym.errors import RobotFileError
from scara_sym.spec import parse_robot, rpy_matrix

HERE = Path(__file__).resolve().parent / "robots" / "urdf"

JOINT = """
[[joint]]
name = "{name}"
type = "revolute"
{form}
qlim = [-3.0, 3.0]
mass = 1.0
com = [0.1, 0.0, 0.0]
inertia = [0.01, 0.02, 0.025, 0.001, 0.0, 0.0]
"""
FRAME = 'origin = { xyz = [0.0, 0.0, 0.2], rpy = [0.0, 1.5707963267948966, 0.0] }\naxis = [0.0, 0.0, 1.0]'
DH = "alpha = 0.0\na = 0.3"


def _file(*forms, top="", extra=""):
    return f'name = "g"\n{top}\n' + "".join(JOINT.format(name=f"j{k + 1}", form=f) for k, f in enumerate(forms)) + extra


def test_a_general_frame_file_reads():
    spec = parse_robot(_file(FRAME, FRAME.replace("[0.0, 0.0, 1.0]", "[0.6, 0.8, 0.0]")))
    assert spec.convention == "frames" and spec.convention_text == "general joint frames"
    assert spec.joints[0].frame.xyz == (0.0, 0.0, 0.2) and spec.joints[1].frame.axis == (0.6, 0.8, 0.0)
    assert spec.joints[0].alpha == spec.joints[0].a == 0.0
    assert parse_robot(_file(FRAME, top='convention = "frames"')).convention == "frames"


def test_mixing_the_forms_is_refused_with_the_reason():
    with pytest.raises(RobotFileError, match=r"joint 2 \(j2\): is a general joint frame .* joint 1 \(j1\) a D-H row.*"
                                             r"one form for all its joints, because a D-H row is placed by"):
        parse_robot(_file(DH, FRAME))
    with pytest.raises(RobotFileError, match=r"joint 1 \(j1\): gives D-H fields \(alpha, a\) and general-frame fields"):
        parse_robot(_file(DH + "\n" + FRAME))
    with pytest.raises(RobotFileError, match="'modified' names a D-H convention, but the joints are general frames"):
        parse_robot(_file(FRAME, top='convention = "modified"'))
    with pytest.raises(RobotFileError, match="'frames' means general joint frames, but no joint gives origin or axis"):
        parse_robot(_file(DH, top='convention = "frames"'))


@pytest.mark.parametrize("form, message", [
    ('axis = [0.0, 0.0, 2.0]', r"j1\)\.axis: must be a unit vector .* length 2; normalised it is \[0, 0, 1\]"),
    ('axis = [0.0, 0.0, 0.0]', r"must be a unit vector .* length 0"),
    ('origin = { xyz = [0.0, 0.0] }\naxis = [0.0, 0.0, 1.0]', r"origin\.xyz: expected a list of 3 numbers"),
    ('origin = { xyz = [0.0, 0.0, 1e4] }\naxis = [0.0, 0.0, 1.0]', r"origin\.xyz\[2\]: must be at most 1e3 m"),
    ('origin = { xzy = [0.0, 0.0, 0.0] }\naxis = [0.0, 0.0, 1.0]', r"unknown key 'xzy' \(did you mean 'xyz'\?\)"),
    ('origin = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]', r"origin: expected a table origin = \{ xyz"),
    ('origin = { xyz = [0.0, 0.0, 0.1] }', r"missing field 'axis' \(a unit vector"),
])
def test_general_frame_rules(form, message):
    with pytest.raises(RobotFileError, match=message):
        parse_robot(_file(form))


def test_inertia_rpy_rotates_the_tensor_into_the_link_frame():
    rpy = [0.3, -0.2, 0.9]
    spec = parse_robot(_file(FRAME, extra=f"inertia_rpy = {rpy}\n"))
    I0 = np.array([[0.01, 0.001, 0.0], [0.001, 0.02, 0.0], [0.0, 0.0, 0.025]])
    # the rotation by hand: R = Rz(yaw) Ry(pitch) Rx(roll), a body's tensor turns as R I R^T
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    R = Rz @ Ry @ Rx
    assert np.allclose(rpy_matrix(rpy), R, atol=1e-15)
    T = R @ I0 @ R.T
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = spec.joints[0].inertia
    assert np.allclose([Ixx, Iyy, Izz, Ixy, Iyz, Ixz], [T[0, 0], T[1, 1], T[2, 2], T[0, 1], T[1, 2], T[0, 2]], atol=1e-16)
    assert np.isclose(Ixx + Iyy + Izz, np.trace(I0))


def test_exact_numbers_without_nsimplify():
    from scara_sym.derive.kinematics import exact, exact_angle

    assert exact(0.5) == sp.Rational(1, 2) and exact(-0.25) == sp.Rational(-1, 4)
    assert exact(math.sqrt(3) / 2) == sp.sqrt(3) / 2 and exact(math.sqrt(2) / 2) == sp.sqrt(2) / 2
    assert exact(0.123) == sp.Rational(123, 1000)
    for x in (0.089159, 0.7306816499355124, -0.6154446635582734):  # no short exact form: a Float, the same double
        e = exact(x)
        assert isinstance(e, sp.Float) and float(e) == x
    assert exact_angle(1.5707963267948966) == sp.pi / 2 and exact_angle(-math.pi) == -sp.pi
    assert isinstance(exact_angle(1.570796), sp.Float)


def test_coordinate_axes_are_exact_and_skew_axes_float():
    from scara_sym.derive.kinematics import derive_kinematics, make_symbols

    spec = parse_robot(_file(FRAME, FRAME.replace("[0.0, 0.0, 1.0]", "[0.0, -1.0, 0.0]"),
                             FRAME.replace("[0.0, 0.0, 1.0]", "[0.6, 0.8, 0.0]")))
    kin = derive_kinematics(spec, make_symbols(spec))
    assert kin.axes[0] == (0, 0, 1) and kin.axes[1] == (0, -1, 0)
    q1, q2 = kin.sym.q[:2]
    assert ("Rz", q1) in kin.steps[0] and ("Ry", -q2) in kin.steps[1] and ("Ry", sp.pi / 2) in kin.steps[0]
    assert np.allclose([float(x) for x in kin.axes[2]], [0.6, 0.8, 0.0], atol=1e-15)
    assert {s.name for s in kin.sym.consts} == {"z1", "z2", "z3"}


@pytest.fixture(scope="module")
def pendulum():
    return scara_sym.load(HERE / "pendulum2.urdf", progress=lambda m: None, backend="interpreted")


def test_writers_and_runtime_on_a_general_frame_robot(pendulum, tmp_path):
    from scara_sym.bench.pinocchio_model import build_model
    from scara_sym.display import describe
    from scara_sym.plots.geometry import robot_geometry

    text = (pendulum.folder / "equations.md").read_text()
    assert "## Joint frames" in text and "general joint frames" in text and "## D-H table" not in text
    shown = describe(pendulum)
    assert "general joint frames" in shown and "[1, 0, 0]" in shown
    assert "general joint frames" in repr(pendulum)
    q = np.array([0.4, -0.7])
    g = robot_geometry(pendulum, pendulum.link_frames(q)[None])
    assert np.allclose(g["joint_pos"][0, 1], pendulum.link_frames(q)[2][:3, 3])
    assert np.allclose(g["joint_axis"][0, 0], pendulum.link_frames(q)[1][:3, 1])  # joint 1 about y
    # the bench's Pinocchio model of a general-frame RobotSpec (not of the URDF) gives the same M
    import pinocchio as pin

    built = build_model(pendulum.spec, pin)
    M = pin.crba(built.model, built.model.createData(), q)
    assert np.allclose(np.triu(M) + np.triu(M, 1).T, pendulum.mass_matrix(q), atol=1e-13)


def test_plot_of_a_general_frame_robot(pendulum, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from scara_sym.plots import plot_robot

    out = tmp_path / "pendulum.png"
    plot_robot(pendulum, [0.4, -0.7], out, frames=True)
    assert out.stat().st_size > 1000


@pytest.mark.parametrize("count, chunk", [(101, 100), (201, 100), (250, 100), (3001, 100), (1001, 10)])
def test_long_sums_print_in_chunks_python_compiles(count, chunk, monkeypatch):
    """A seven-joint arm's closed forms have sums of thousands of terms: printed flat, Python's compiler
    refuses them (RecursionError); in chunks they compile and keep their value, a lone last term too."""
    from scara_sym.derive import python_writer
    from scara_sym.derive.python_writer import CasadiPrinter

    monkeypatch.setattr(python_writer, "ADD_CHUNK", chunk)  # (1001, 10): chunks of chunks
    xs = sp.symbols(f"x0:{count}", real=True)
    e = sp.Add(*[(-1) ** k * (k % 7 + 1) * x for k, x in enumerate(xs)])
    src = CasadiPrinter({}).doprint(e)
    values = {x.name: 1.0 / (k + 1) for k, x in enumerate(xs)}
    assert eval(compile(src, "<sum>", "eval"), {}, values) == pytest.approx(float(e.xreplace(
        {x: values[x.name] for x in xs})), rel=1e-12)
