"""Closed-form IK of the SCARA family: round trips, both branches, singularities, every failure reason."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

import scara_sym
from conftest import ROBOT_FILES

N_CONFIGS = 3000


@pytest.fixture(scope="module")
def scara():
    return scara_sym.load()


@pytest.fixture(scope="module", params=["scara_tutorial", "prrr_standard"])
def family(request, robots):
    """Both SCARA orders: the tutorial's RRPR and a PRRR (standard D-H, rotated base, tool offset, tool down)."""
    return robots[request.param]


def _wrapped_distance(robot, qa, qb):
    d = qa - qb
    rev = np.array([t == "R" for t in robot.joint_types])
    d[..., rev] = (d[..., rev] + np.pi) % (2 * np.pi) - np.pi
    return np.abs(d).max(axis=-1)


def test_family_membership(robots):
    assert robots["scara_tutorial"].has_closed_form_ik
    assert robots["prrr_standard"].has_closed_form_ik
    assert not robots["twisted_arm"].has_closed_form_ik
    with pytest.raises(scara_sym.ScaraSymError, match="not a SCARA-family chain"):
        robots["twisted_arm"].ik_all([0.1, 0.1, 0.1, 0.0])


def test_ik_of_fk_round_trips_and_contains_the_configuration(family):
    rng = np.random.default_rng(42)
    q = rng.uniform(family.qlim[:, 0], family.qlim[:, 1], size=(N_CONFIGS, family.n))
    T = family.fk(q)
    all_solutions = family.ik_all(T)
    assert len(all_solutions) == N_CONFIGS
    for k, sols in enumerate(all_solutions):
        assert 1 <= len(sols) <= 4
        np.testing.assert_allclose(family.fk(sols), np.broadcast_to(T[k], (len(sols), 4, 4)), atol=1e-10)
        assert _wrapped_distance(family, sols, q[k]).min() < 1e-9, f"configuration {k} not among its IK solutions"
        assert np.all(sols >= family.qlim[:, 0]) and np.all(sols <= family.qlim[:, 1])


def test_ik_returns_the_solution_nearest_q_ref(family):
    rng = np.random.default_rng(7)
    q = rng.uniform(family.qlim[:, 0], family.qlim[:, 1], size=(500, family.n))
    back = family.ik(family.fk(q), q_ref=q)
    assert back.shape == q.shape
    assert _wrapped_distance(family, back, q).max() < 1e-9


def test_pose_as_xyz_yaw_equals_pose_as_matrix(scara):
    q = np.array([0.3, 0.9, 0.07, -0.4])
    T = scara.fk(q)
    yaw = math.atan2(T[1, 0], T[0, 0])
    a = scara.ik_all(T)
    b = scara.ik_all((*T[:3, 3], yaw))
    np.testing.assert_allclose(a, b, atol=1e-14)


def test_tutorial_example_3_both_elbow_branches(scara):
    """fk([pi/3, pi/4, 0.15, -pi/4]): the target itself and the other elbow, each with zero FK error."""
    q_target = np.array([np.pi / 3, np.pi / 4, 0.15, -np.pi / 4])
    T = scara.fk(q_target)
    res = scara.ik_solutions(T)
    assert res.branch == ("elbow +", "elbow -") and res.singular == ""
    np.testing.assert_allclose(res.q[0], q_target, atol=1e-12)
    assert res.q[1][1] == pytest.approx(-np.pi / 4, abs=1e-12)
    for qs in res.q:
        assert np.abs(scara.fk(qs)[:3, 3] - T[:3, 3]).max() < 1e-12
    # the toolbox's starting guess q0 = [0, 0, 0.1, 0] picks the nearer branch
    q0 = np.array([0, 0, 0.1, 0])
    np.testing.assert_allclose(scara.ik(T, q_ref=q0), res.q[np.argmin(np.linalg.norm(res.q - q0, axis=1))])


@pytest.mark.parametrize("q2, kind", [(0.0, "arm stretched"), (np.pi, "arm folded")])
def test_elbow_singularity_gives_one_solution_and_says_so(scara, q2, kind):
    T = scara.fk([0.4, q2, 0.1, 0.2])
    res = scara.ik_solutions(T)
    assert res.singular == kind
    assert len(res.q) >= 1 and set(res.branch) == {"elbow 0"}
    np.testing.assert_allclose(scara.fk(res.q[0]), T, atol=1e-7)


def test_a_revolute_angle_is_shifted_by_2pi_into_its_limits(scara):
    # q1 + q2 + q4 beyond pi: the closed form returns q4 outside [-pi, pi]; the shift brings it in
    T = scara.fk([2.5, 0.5, 0.1, 2.9])
    for sols in [scara.ik_all(T)]:
        assert np.all(np.abs(sols[:, [0, 1, 3]]) <= np.pi)
        assert _wrapped_distance(scara, sols, np.array([2.5, 0.5, 0.1, 2.9])).min() < 1e-12


def _mm(msg, label):
    m = re.search(label + r" = (-?[\d.]+) mm", msg)
    return float(m.group(1))


def test_height_outside_the_stroke(scara):
    with pytest.raises(scara_sym.UnreachableError) as e:
        scara.ik((-0.2, 0.3, 0.2, np.pi / 2))
    msg = str(e.value)
    assert "height z = 200.0 mm" in msg and "reachable z in [400.0, 600.0] mm" in msg and "200.0 mm below" in msg
    assert "joint 3 (q3)" in msg
    with pytest.raises(scara_sym.UnreachableError, match=r"reachable z in \[400.0, 600.0\] mm, 25.0 mm above"):
        scara.ik((0.3, 0.1, 0.625, 0.0))


def test_radius_beyond_reach_and_inside_the_hole(scara):
    with pytest.raises(scara_sym.UnreachableError) as e:
        scara.ik((0.5, 0.0, 0.45, 0.0))
    assert "r = 500.0 mm" in str(e.value) and "exceeds r_max = 450.0 mm by 50.0 mm" in str(e.value)
    with pytest.raises(scara_sym.UnreachableError) as e:
        scara.ik((0.02, 0.0, 0.45, 0.0))
    assert "is below r_min = 50.0 mm by 30.0 mm" in str(e.value)


def test_tilted_tool_axis(scara):
    T = scara.fk([0.2, 0.3, 0.1, 0.0])
    c, s = math.cos(0.01), math.sin(0.01)
    T = T @ np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    with pytest.raises(scara_sym.UnreachableError, match=r"tool axis is tilted 0.573 deg from vertical"):
        scara.ik(T)


def test_several_failures_are_all_named(scara):
    with pytest.raises(scara_sym.UnreachableError) as e:
        scara.ik((0.9, 0.0, 0.1, 0.0))
    assert "height" in str(e.value) and "radius" in str(e.value)


def test_batch_error_names_the_sample(scara):
    X = np.array([[0.3, 0.1, 0.45, 0.0]] * 5)
    X[3, 2] = 0.39
    with pytest.raises(scara_sym.UnreachableError, match=r"sample 3: .*height z = 390.0 mm"):
        scara.ik(X)


@pytest.fixture(scope="module")
def limited(tmp_path_factory):
    """The tutorial's SCARA with q2 limited to [-150, 150] deg and q1 to [-90, 90] deg."""
    text = ROBOT_FILES["prrr_standard"].parent.parent.parent.joinpath("scara_sym/robots/scara_tutorial.toml").read_text()
    text = text.replace('name = "scara_tutorial"', 'name = "scara_limited"')
    parts = text.split("[[joint]]")
    parts[1] = parts[1].replace("qlim = [-3.141592653589793, 3.141592653589793]", "qlim = [-1.5707963267948966, 1.5707963267948966]")
    parts[2] = parts[2].replace("qlim = [-3.141592653589793, 3.141592653589793]", "qlim = [-2.6179938779914944, 2.6179938779914944]")
    path = tmp_path_factory.mktemp("limited") / "scara_limited.toml"
    path.write_text("[[joint]]".join(parts))
    return scara_sym.load(path, progress=lambda m: None)


def test_joint_limit_violation_names_joint_and_amount(limited):
    # a point behind the base: q1 would need about 180 deg, limit 90 deg
    with pytest.raises(scara_sym.UnreachableError) as e:
        limited.ik((-0.4, 0.0, 0.45, 0.0))
    msg = str(e.value)
    assert "joint 1 (q1) would be" in msg and "outside its limits [-90.00, 90.00] deg by" in msg
    assert "elbow +" in msg and "elbow -" in msg


def test_joint_limits_shrink_the_radius_range(limited):
    # q2 within +-150 deg: r_min = sqrt(a1^2 + a2^2 + 2 a1 a2 cos 150 deg)
    r_min = math.sqrt(0.25**2 + 0.2**2 + 2 * 0.25 * 0.2 * math.cos(math.radians(150)))
    assert limited.closed_form_ik.r_range == pytest.approx((r_min, 0.45), abs=1e-12)
    with pytest.raises(scara_sym.UnreachableError, match=r"joint 2 \(q2\) would be"):
        limited.ik((0.1, 0.0, 0.45, 0.0))  # r = 100 mm > 50 mm, but needs |q2| > 150 deg


def test_reachable(scara, limited):
    pts = np.array([[0.3, 0.1, 0.45], [0.3, 0.1, 0.3], [0.01, 0, 0.5], [0.46, 0, 0.5], [-0.3, 0.0, 0.5]])
    np.testing.assert_array_equal(scara.reachable(pts), [True, False, False, False, True])
    assert limited.reachable([-0.3, 0.0, 0.5]) == np.False_ or limited.reachable([-0.3, 0.0, 0.5]) is False


def test_bad_pose_input(scara):
    with pytest.raises(scara_sym.InputError, match=r"a pose is a 4x4 matrix or \(x, y, z, yaw\)"):
        scara.ik([1, 2, 3])
    with pytest.raises(scara_sym.InputError, match="not finite"):
        scara.ik([0.3, np.nan, 0.45, 0])
    with pytest.raises(scara_sym.InputError, match="not orthonormal"):
        scara.ik(np.eye(4) * 2)


def test_numeric_ik_with_the_toolbox_mask_converges_on_the_scara(scara):
    q_target = np.array([np.pi / 3, np.pi / 4, 0.15, -np.pi / 4])
    res = scara.ik_numeric(scara.fk(q_target), q0=[0, 0, 0.1, 0], mask=[1, 1, 1, 0, 0, 1])
    assert res.converged and res.residual < 1e-10
    assert np.abs(scara.fk(res.q)[:3, 3] - scara.fk(q_target)[:3, 3]).max() < 1e-10


def test_numeric_ik_serves_chains_outside_the_family(robots):
    arm = robots["twisted_arm"]
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = rng.uniform(arm.qlim[:, 0], arm.qlim[:, 1])
        q0 = np.clip(q + rng.normal(0, 0.2, arm.n), arm.qlim[:, 0], arm.qlim[:, 1])
        res = arm.ik_numeric(arm.fk(q), q0=q0, mask=[1, 1, 1, 0, 0, 1])
        assert res.converged, res
        np.testing.assert_allclose(arm.fk(res.q)[:3, 3], arm.fk(q)[:3, 3], atol=1e-9)


def test_numeric_ik_never_passes_off_an_unreachable_target(scara, robots):
    T = scara.fk([0, 0, 0, 0])
    T[0, 3] = 1.0  # 1 m out: beyond the 0.45 m reach
    res = scara.ik_numeric(T, mask=[1, 1, 1, 0, 0, 1])
    assert not res.converged and res.residual > 0.5 and res.reason
    arm = robots["twisted_arm"]
    T = arm.fk(arm.qlim.mean(axis=1))
    T[2, 3] += 5.0
    with pytest.raises(scara_sym.UnreachableError, match="numerical IK did not converge"):
        arm.ik(T)
    with pytest.raises(scara_sym.InputError, match="mask asks for 6 task components"):
        arm.ik_numeric(T)


def test_manipulability_and_the_elbow_singularity(scara):
    rng = np.random.default_rng(2)
    q = rng.uniform(scara.qlim[:, 0], scara.qlim[:, 1], size=(200, 4))
    # for the tutorial's SCARA det [vx vy vz wz]-Jacobian = a1 a2 sin q2
    np.testing.assert_allclose(scara.manipulability(q), 0.25 * 0.2 * np.abs(np.sin(q[:, 1])), atol=1e-14)
    d = scara.singularity_distance(q)
    np.testing.assert_allclose(np.sin(d), np.abs(np.sin(q[:, 1])), atol=1e-12)
    assert scara.singularity_distance([0, 0, 0, 0]) == 0 and scara.singularity_distance([0, np.pi, 0, 0]) < 1e-15


def test_vectorised_ik_agrees_with_the_per_pose_path(family):
    """ik() takes a vectorised path when every pose is reachable; it must pick what ik_all would."""
    rng = np.random.default_rng(21)
    q = rng.uniform(family.qlim[:, 0], family.qlim[:, 1], size=(400, family.n))
    T = family.fk(q)
    fast = family.ik(T)
    fast_ref = family.ik(T, q_ref=q)
    sols = family.ik_all(T)
    for k in range(len(q)):
        np.testing.assert_allclose(fast[k], sols[k][0], atol=1e-12)
        nearest = sols[k][np.argmin(np.linalg.norm(sols[k] - q[k], axis=1))]
        np.testing.assert_allclose(fast_ref[k], nearest, atol=1e-12)


def test_single_pose_fast_path_agrees(family):
    rng = np.random.default_rng(22)
    q = rng.uniform(family.qlim[:, 0], family.qlim[:, 1], size=(200, family.n))
    T = family.fk(q)
    for k in range(len(q)):
        sols = family.ik_all(T[k])
        np.testing.assert_allclose(family.ik(T[k]), sols[0], atol=1e-12)
        nearest = sols[np.argmin(np.linalg.norm(sols - q[k], axis=1))]
        np.testing.assert_allclose(family.ik(T[k], q_ref=q[k]), nearest, atol=1e-12)
        yaw = math.atan2(T[k][1, 0], T[k][0, 0])
        np.testing.assert_allclose(family.ik([*T[k][:3, 3], yaw], q_ref=q[k]), nearest, atol=1e-12)
