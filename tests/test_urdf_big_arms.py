"""The UR5-class (6 joints) and Panda-class (7 joints, a prismatic finger branch below the chosen
tip, held at q = 0) URDF files: imported, derived once per session (load() caches by content hash)
and compared with Pinocchio's reading of the same files on 50 random states, every quantity to
1e-12. Slow (marked, run in CI): the UR5-class derivation takes about 20 s, the Panda-class one
about 2 minutes on a 2-core machine (its inverse dynamics by the Newton-Euler program)."""
from __future__ import annotations

from pathlib import Path

import pytest

import scara_sym

from urdf_pinocchio import UrdfPinocchio, compare

HERE = Path(__file__).resolve().parent / "robots" / "urdf"
pytestmark = pytest.mark.slow


def _quiet(msg):
    pass


@pytest.fixture(scope="module")
def ur5():
    return scara_sym.load(HERE / "ur5_like.urdf", progress=_quiet, backend="interpreted")


@pytest.fixture(scope="module")
def panda():
    return scara_sym.load(HERE / "panda_like.urdf", tip="panda_hand", progress=_quiet, backend="interpreted")


def test_ur5_like_agrees_with_pinocchio(ur5):
    assert ur5.joint_types == "RRRRRR" and ur5.spec.convention == "frames"
    ref = UrdfPinocchio(HERE / "ur5_like.urdf", "tool0")
    worst = compare(ur5, ref)
    assert all(v <= 1e-12 for v in worst.values()), worst


def test_panda_like_agrees_with_pinocchio_with_the_fingers_held(panda):
    assert panda.joint_types == "RRRRRRR"
    ref = UrdfPinocchio(HERE / "panda_like.urdf", "panda_hand", lock=("panda_finger_joint1", "panda_finger_joint2"))
    assert ref.names == [f"panda_joint{i}" for i in range(1, 8)]
    worst = compare(panda, ref)
    assert all(v <= 1e-12 for v in worst.values()), worst
