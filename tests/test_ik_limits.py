"""ik(fk(q), q_ref=q) gives q back with a joint at (or a hair inside) a limit, on all three paths of
the closed-form IK (issue 10, item 7: with q1 = pi the nearest solution was missed, 5.84 rad away)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import scara_sym


@pytest.fixture(scope="module", params=["scara_tutorial", "prrr_standard"])
def family(request, robots):
    return robots[request.param]


def _at_limits(robot):
    """Configurations with one joint at a limit, exactly and 1e-12 inside (revolute), or at an end of the
    stroke (prismatic); the others at a generic configuration clear of the elbow singularity."""
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    base = lo + np.array([0.37, 0.61, 0.43, 0.29])[: robot.n] * (hi - lo)
    out = []
    for j in range(robot.n):
        steps = (0.0, 1e-12) if robot.joint_types[j] == "R" else (0.0,)
        for limit, inward in ((lo[j], 1.0), (hi[j], -1.0)):
            for eps in steps:
                q = base.copy()
                q[j] = limit + inward * eps
                out.append(q)
    return np.array(out)


def test_the_issue_example_gives_q_back():
    robot = scara_sym.load()
    q = np.array([math.pi, 0.5, 0.1, 0.2])
    T = robot.fk(q)
    np.testing.assert_allclose(robot.ik(T, q_ref=q), q, atol=1e-9)
    np.testing.assert_allclose(robot.ik(T[None], q_ref=q[None]), q[None], atol=1e-9)
    q[0] = math.pi - 1e-12
    np.testing.assert_allclose(robot.ik(robot.fk(q), q_ref=q), q, atol=1e-9)


def test_every_limit_of_every_joint_single_batch_and_per_pose(family):
    Q = _at_limits(family)
    T = family.fk(Q)
    batch = family.ik(T, q_ref=Q)
    np.testing.assert_allclose(batch, Q, atol=1e-9, err_msg="vectorised batch path")
    per_pose = family.closed_form_ik.per_pose_ik(T, Q)
    np.testing.assert_allclose(per_pose, Q, atol=1e-9, err_msg="per-pose path")
    for k, q in enumerate(Q):
        np.testing.assert_allclose(family.ik(T[k], q_ref=q), q, atol=1e-9, err_msg=f"single pose {k}: {q}")
        yaw = math.atan2(T[k][1, 0], T[k][0, 0])
        np.testing.assert_allclose(family.ik([*T[k][:3, 3], yaw], q_ref=q), q, atol=1e-9,
                                   err_msg=f"single (x, y, z, yaw) {k}: {q}")
        np.testing.assert_allclose(family.closed_form_ik.per_pose_ik(T[k], q), q, atol=1e-9)
        # the answer lies within the limits, and is among ik_all's solutions
        assert np.all(batch[k] >= family.qlim[:, 0]) and np.all(batch[k] <= family.qlim[:, 1])
        assert np.abs(family.ik_all(T[k]) - batch[k]).max(axis=1).min() < 1e-9


def test_three_paths_agree_with_a_reference_near_a_limit(family):
    """q_ref a little away from a joint at +-pi (not the solution itself): all paths pick the same."""
    rng = np.random.default_rng(5)
    Q = _at_limits(family)
    ref = Q + rng.normal(0, 0.05, Q.shape)
    T = family.fk(Q)
    batch = family.ik(T, q_ref=ref)
    np.testing.assert_allclose(family.closed_form_ik.per_pose_ik(T, ref), batch, atol=1e-12)
    for k in range(len(Q)):
        np.testing.assert_allclose(family.ik(T[k], q_ref=ref[k]), batch[k], atol=1e-12)
        sols = family.ik_all(T[k])
        nearest = sols[np.argmin(np.linalg.norm(sols - ref[k], axis=1))]
        np.testing.assert_allclose(batch[k], nearest, atol=1e-12)
