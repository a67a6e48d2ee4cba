"""URDF import and export (scara_sym/urdf/) against Pinocchio's own reading of the same files
(pinocchio.buildModelFromUrdf, tests/urdf_pinocchio.py): fk, Jacobian, M, C qd, G, friction,
inverse and forward dynamics on 50 random states, to 1e-12 (relative to max(1, |value|)); the
tutorial SCARA exported and read by Pinocchio against scara-sym's own Functions; import(export)
with the same dynamics."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym import urdf
from scara_sym.cli import main

from urdf_pinocchio import UrdfPinocchio, compare

HERE = Path(__file__).resolve().parent / "robots" / "urdf"
TOL = 1e-12


def _quiet(msg):
    pass


def _load(name: str, **kw):
    return scara_sym.load(HERE / f"{name}.urdf", progress=_quiet, backend="interpreted", **kw)


def _assert_agree(worst: dict, what: str):
    bad = {k: v for k, v in worst.items() if not v <= TOL}
    assert not bad, f"{what}: differs from Pinocchio by {bad}"


def test_pendulum_agrees_with_pinocchio():
    robot = _load("pendulum2")
    assert robot.spec.convention == "frames" and robot.joint_types == "RR"
    assert robot.spec.joints[1].frame.axis == (1.0, 0.0, 0.0)  # no <axis>: URDF's default x
    ref = UrdfPinocchio(HERE / "pendulum2.urdf", "lower")
    assert ref.names == ["shoulder", "elbow"]
    _assert_agree(compare(robot, ref), "pendulum2")


@pytest.fixture(scope="module")
def arm3():
    return _load("arm3_fixed_tool", tip="tool")


def test_general_frame_arm_with_fixed_links_agrees_with_pinocchio(arm3):
    """3 joints (revolute, continuous about a skew axis, prismatic along -z), a tilted mount and a
    bracket and sensor fixed to moving links (merged), inertial frames with non-right rpy, a tool
    link, damping and friction: every quantity as Pinocchio reads the same file."""
    assert arm3.joint_types == "RRP" and [j.name for j in arm3.spec.joints] == ["j1", "j2", "j3"]
    ref = UrdfPinocchio(HERE / "arm3_fixed_tool.urdf", "tool")
    assert np.allclose(arm3.qlim[1], [-np.pi, np.pi])  # continuous
    _assert_agree(compare(arm3, ref), "arm3")


def test_general_frame_arm_energies_and_the_runtime(arm3):
    """Energies against Pinocchio, the numerical IK and a simulation step on a general-frame robot."""
    import pinocchio as pin

    ref = UrdfPinocchio(HERE / "arm3_fixed_tool.urdf", "tool")
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = rng.uniform(arm3.qlim[:, 0], arm3.qlim[:, 1])
        qd = rng.standard_normal(3)
        pq = ref.q(q)
        ke = pin.computeKineticEnergy(ref.model, ref.data, pq, qd)
        pe = pin.computePotentialEnergy(ref.model, ref.data, pq)
        assert abs(arm3.kinetic_energy(q, qd) - ke) <= TOL * max(1, abs(ke))
        assert abs(arm3.potential_energy(q) - pe) <= TOL * max(1, abs(pe))
    q = np.array([0.3, -0.4, 0.05])
    sol = arm3.ik_numeric(arm3.fk(q), q0=q + 0.05, mask=(1, 1, 1, 0, 0, 0))
    assert sol.converged and np.allclose(arm3.fk(sol.q)[:3, 3], arm3.fk(q)[:3, 3], atol=1e-9)
    frames = arm3.link_frames(q)
    assert np.allclose(frames[-1] @ np.asarray(arm3.spec.tool), arm3.fk(q))


# -- the exported tutorial SCARA ----------------------------------------------------------------

def _armature(text: str) -> np.ndarray:
    """G^2 Jm per joint from an exported URDF's transmissions (ROS mechanicalReduction, Drake rotor_inertia)."""
    root = ET.fromstring(text)
    out = {}
    for t in root.iter("transmission"):
        joint = t.find("joint").get("name")
        act = t.find("actuator")
        G = float(act.find("mechanicalReduction").text)
        Jm = float(act.find("{http://drake.mit.edu}rotor_inertia").get("value"))
        out[joint] = G ** 2 * Jm
    return out


def test_exported_scara_agrees_with_our_functions(tmp_path):
    """Pinocchio reads the exported SCARA; motors as armature (G^2 Jm from the transmissions),
    viscous friction as <dynamics damping> (G^2 B): the committed Functions agree to 1e-12."""
    robot = scara_sym.load(backend="interpreted")
    path = tmp_path / "scara.urdf"
    assert main(["export-urdf", "-o", str(path)]) == 0  # the default robot
    text = path.read_text()
    arm = _armature(text)
    ref = UrdfPinocchio(path, "tool", armature=[arm[j.name] for j in robot.spec.joints])
    assert ref.names == ["q1", "q2", "q3", "q4"]
    _assert_agree(compare(robot, ref), "exported SCARA (motors as armature)")
    rigid = UrdfPinocchio(path, "tool")
    rigid.B[:] = 0
    _assert_agree(compare(robot.without_motors(), rigid), "exported SCARA (motor terms aside)")


@pytest.mark.parametrize("name", ["twisted_arm", "prrr_standard"])
def test_exported_dh_robots_agree_with_pinocchio(robots, name, tmp_path):
    """Modified D-H with twists, a negative gear ratio and a rotated tool; standard D-H: the
    export read by Pinocchio agrees with the robot's own Functions (motor terms aside)."""
    robot = robots[name]
    path = tmp_path / f"{name}.urdf"
    path.write_text(urdf.export_urdf(robot.spec))
    ref = UrdfPinocchio(path, "tool", gravity=robot.spec.gravity)
    ref.B[:] = 0
    ref.Tc[:] = 0
    _assert_agree(compare(robot.without_motors(), ref), f"exported {name}")


def test_round_trip_has_the_same_dynamics(tmp_path):
    """import(export(SCARA)): general frames, the same motors (the exact <scara_sym:motor>), the same
    closed-form IK family; every quantity equal to the D-H robot's."""
    robot = scara_sym.load(backend="interpreted")
    path = tmp_path / "scara.urdf"
    path.write_text(urdf.export_urdf(robot.spec))
    back = scara_sym.load(path, progress=_quiet, backend="interpreted")
    assert back.spec.convention == "frames" and back.joint_types == "RRPR"
    assert [j.motor for j in back.spec.joints] == [j.motor for j in robot.spec.joints]
    assert back.has_closed_form_ik
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
        qd, qdd = rng.standard_normal(4), rng.standard_normal(4)
        for f, args in (("fk", (q,)), ("jacobian", (q,)), ("mass_matrix", (q,)), ("coriolis", (q, qd)),
                        ("gravity_torque", (q,)), ("friction_torque", (qd,)), ("inverse_dynamics", (q, qd, qdd)),
                        ("forward_dynamics", (q, qd, qdd))):
            a, b = getattr(back, f)(*args), getattr(robot, f)(*args)
            assert np.abs(a - b).max() <= TOL * max(1.0, np.abs(b).max()), f
    pose = robot.fk([0.4, -0.3, 0.1, 0.2])
    assert np.allclose(back.ik(pose, q_ref=[0.4, -0.3, 0.1, 0.2]), [0.4, -0.3, 0.1, 0.2], atol=1e-9)


def test_round_trip_keeps_asymmetric_friction_gravity_and_names(robots):
    spec = robots["twisted_arm"].spec
    back = urdf.import_spec(urdf.export_urdf(spec).encode())
    assert back.gravity == spec.gravity
    assert [j.motor for j in back.joints] == [j.motor for j in spec.joints]
    assert [j.name for j in back.joints] == [j.name for j in spec.joints]
    assert np.allclose(back.tool, spec.tool, atol=1e-15)


# -- the command line ----------------------------------------------------------------------------

def test_import_urdf_command_writes_a_robot_file(tmp_path, capsys):
    out = tmp_path / "arm.toml"
    assert main(["import-urdf", str(HERE / "arm3_fixed_tool.urdf"), "--tip", "tool", "-o", str(out)]) == 0
    printed = capsys.readouterr()
    spec = scara_sym.spec.read_robot(out)
    assert spec.convention == "frames" and spec.n == 3 and spec.name == "arm3"
    assert "j1, j2, j3" in printed.out and str(out) in printed.out
    # the merged bracket: link l1's mass is its own plus the bracket's
    assert spec.joints[0].mass == 2.5
    # refuses to overwrite what it did not write, and a missing tip names the leaves
    assert main(["import-urdf", str(HERE / "arm3_fixed_tool.urdf"), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "2 leaves" in err and "'sensor'" in err and "'tool'" in err


def test_import_urdf_command_keeps_a_foreign_file(tmp_path, capsys):
    out = tmp_path / "mine.toml"
    out.write_text("# my notes\n")
    assert main(["import-urdf", str(HERE / "pendulum2.urdf"), "-o", str(out)]) == 2
    assert "exists" in capsys.readouterr().err and out.read_text() == "# my notes\n"
    assert main(["import-urdf", str(HERE / "pendulum2.urdf"), "-o", str(out), "--force"]) == 0
    assert "pendulum2" in out.read_text()


def test_export_urdf_command_of_a_general_frame_file(tmp_path):
    toml = tmp_path / "p.toml"
    assert main(["import-urdf", str(HERE / "pendulum2.urdf"), "-o", str(toml)]) == 0
    out = tmp_path / "p.urdf"
    assert main(["export-urdf", str(toml), "-o", str(out)]) == 0
    again = urdf.import_spec(out)
    first = scara_sym.spec.read_robot(toml)
    assert [(j.mass, j.com, j.inertia, j.qlim) for j in again.joints] == [(j.mass, j.com, j.inertia, j.qlim)
                                                                          for j in first.joints]


def test_motor_data_turns_link_side_limits_and_friction_to_the_shaft():
    spec = urdf.import_spec(HERE / "pendulum2.urdf", motors={"elbow": {"G": 10.0, "Jm": 1e-4}})
    shoulder, elbow = (j.motor for j in spec.joints)
    assert (shoulder.G, shoulder.peak_torque, shoulder.max_speed) == (1.0, 30.0, 5.0)  # link side, G = 1
    assert (elbow.G, elbow.Jm) == (10.0, 1e-4)
    # <limit effort=20 velocity=5>, <dynamics damping=0.05 friction=0.02> at the link side
    assert np.isclose(elbow.joint_torque_limit, 20.0) and np.isclose(elbow.joint_speed_limit, 5.0)
    assert np.isclose(elbow.G ** 2 * elbow.B, 0.05) and np.isclose(abs(elbow.G) * elbow.Tc[0], 0.02)
    assert elbow.Tc[1] == -elbow.Tc[0]
    with pytest.raises(urdf.UrdfError, match=r"motors\['elbow'\]: unknown key 'gear'"):
        urdf.import_spec(HERE / "pendulum2.urdf", motors={"elbow": {"gear": 10.0}})
    with pytest.raises(urdf.UrdfError, match=r"motors: 'wrist' is not a moving joint of the chain; those are 'shoulder'"):
        urdf.import_spec(HERE / "pendulum2.urdf", motors={"wrist": {"G": 10.0}})
