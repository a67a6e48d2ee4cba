"""Robots of one, two and three joints (issue 10, items 12 and 13): every method's shape follows the
conventions for every n (pose (4, 4), J (6, n), M and C (n, n), torques (n,), energies floats; a
batch adds a leading N), the numbers match hand-derived formulas, `scara-sym info` works, and ik
chooses the task components a small chain controls."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym.cli import main as cli_main

ROBOTS_DIR = Path(__file__).resolve().parent / "robots"
SMALL = {1: "one_joint", 2: "planar2r", 3: "planar3r"}


def _load(name):
    return scara_sym.load(ROBOTS_DIR / f"{name}.toml", progress=lambda m: None)


@pytest.fixture(scope="module")
def small():
    return {n: _load(name) for n, name in SMALL.items()}


@pytest.fixture(scope="module", params=sorted(SMALL))
def arm(request, small):
    return small[request.param]


def _state(robot, N=None, seed=0):
    rng = np.random.default_rng(seed)
    size = (robot.n,) if N is None else (N, robot.n)
    q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=size)
    return q, rng.standard_normal(size), rng.standard_normal(size)


def _shapes(robot, q, qd, qdd):
    return {
        "fk": robot.fk(q), "link_frames": robot.link_frames(q), "jacobian": robot.jacobian(q),
        "mass_matrix": robot.mass_matrix(q), "coriolis": robot.coriolis(q, qd),
        "gravity_torque": robot.gravity_torque(q), "friction_torque": robot.friction_torque(qd),
        "inverse_dynamics": robot.inverse_dynamics(q, qd, qdd), "forward_dynamics": robot.forward_dynamics(q, qd, qdd),
        "kinetic_energy": robot.kinetic_energy(q, qd), "potential_energy": robot.potential_energy(q),
    }


def _expected(n):
    return {"fk": (4, 4), "link_frames": (n + 1, 4, 4), "jacobian": (6, n), "mass_matrix": (n, n),
            "coriolis": (n, n), "gravity_torque": (n,), "friction_torque": (n,), "inverse_dynamics": (n,),
            "forward_dynamics": (n,), "kinetic_energy": (), "potential_energy": ()}


def test_shapes_single_and_batch_for_n_1_2_3(arm):
    n = arm.n
    single = _shapes(arm, *_state(arm))
    for name, shape in _expected(n).items():
        assert np.shape(single[name]) == shape, f"{arm.name} {name}: {np.shape(single[name])} != {shape}"
    for name in ("kinetic_energy", "potential_energy"):
        assert isinstance(single[name], float), f"{name} is {type(single[name])}"
    for N in (3, 1, 0):
        q, qd, qdd = _state(arm, N)
        batch = _shapes(arm, q, qd, qdd)
        for name, shape in _expected(n).items():
            assert np.shape(batch[name]) == (N, *shape), f"{arm.name} batch of {N} {name}: {np.shape(batch[name])}"
    # batch entries are the single results
    q, qd, qdd = _state(arm, 3, seed=1)
    batch = _shapes(arm, q, qd, qdd)
    for k in range(3):
        one = _shapes(arm, q[k], qd[k], qdd[k])
        for name in one:
            np.testing.assert_allclose(batch[name][k], one[name], rtol=1e-12, atol=1e-12)


def test_shapes_compose_as_the_equations_of_motion(arm):
    q, qd, qdd = _state(arm, seed=3)
    M, C = arm.mass_matrix(q), arm.coriolis(q, qd)
    tau = M @ qdd + C @ qd + arm.gravity_torque(q) + arm.friction_torque(qd)
    np.testing.assert_allclose(arm.inverse_dynamics(q, qd, qdd), tau, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(arm.forward_dynamics(q, qd, tau), qdd, rtol=1e-8, atol=1e-10)
    assert arm.kinetic_energy(q, qd) == pytest.approx(0.5 * qd @ M @ qd, rel=1e-12)
    assert np.shape(arm.manipulability(q)) == ()


def test_one_joint_pendulum_against_hand_formulas(small):
    """The pendulum of one_joint.toml: about z, centre of mass 0.2 m out on x, gravity -y, tool 0.4 m out."""
    r = small[1]
    m, rx, Izz, Jm, G, B, Tc = 1.2, 0.2, 0.016, 0.0002, 50.0, 0.0005, (0.02, -0.03)
    q, qd, qdd = np.array([0.7]), np.array([-1.3]), np.array([2.1])
    c, s = math.cos(q[0]), math.sin(q[0])
    M = Izz + m * rx**2 + G**2 * Jm
    np.testing.assert_allclose(r.mass_matrix(q), [[M]], rtol=1e-12)
    np.testing.assert_allclose(r.coriolis(q, qd), [[0.0]], atol=1e-15)
    np.testing.assert_allclose(r.gravity_torque(q), [m * 9.81 * rx * c], rtol=1e-12)
    fric = B * G**2 * qd[0] + abs(G) * Tc[1]  # moving in the negative direction
    np.testing.assert_allclose(r.friction_torque(qd), [fric], rtol=1e-12)
    np.testing.assert_allclose(r.inverse_dynamics(q, qd, qdd), [M * qdd[0] + m * 9.81 * rx * c + fric], rtol=1e-12)
    np.testing.assert_allclose(r.fk(q)[:3, 3], [0.4 * c, 0.4 * s, 0.1], atol=1e-15)
    np.testing.assert_allclose(r.jacobian(q), [[-0.4 * s], [0.4 * c], [0], [0], [0], [1]], atol=1e-15)
    assert r.kinetic_energy(q, qd) == pytest.approx(0.5 * M * qd[0] ** 2, rel=1e-12)
    assert r.potential_energy(q) == pytest.approx(m * 9.81 * rx * s, rel=1e-12)


def test_planar2r_mass_matrix_against_the_textbook(small):
    """M of a planar 2R (Spong's form) plus the reflected rotor inertia G^2 Jm on the diagonal."""
    r = small[2]
    l1, m1, c1, I1, m2, c2, I2 = 0.4, 2.0, 0.2, 0.03, 1.2, 0.15, 0.012
    rot1, rot2 = 80.0**2 * 0.0005, 60.0**2 * 0.0003
    q = np.array([[0.3, -1.1], [2.0, 0.4], [-0.5, 2.7]])
    c = np.cos(q[:, 1])
    M11 = I1 + I2 + m1 * c1**2 + m2 * (l1**2 + c2**2 + 2 * l1 * c2 * c) + rot1
    M12 = I2 + m2 * (c2**2 + l1 * c2 * c)
    M22 = np.full(3, I2 + m2 * c2**2 + rot2)
    np.testing.assert_allclose(r.mass_matrix(q), np.stack([np.stack([M11, M12], -1), np.stack([M12, M22], -1)], 1),
                               rtol=1e-12)


def test_existing_robots_keep_their_shapes(robots):
    r = robots["scara_tutorial"]
    q = np.zeros(4)
    assert r.mass_matrix(q).shape == (4, 4) and r.jacobian(q).shape == (6, 4)
    assert r.inverse_dynamics(q, q, q).shape == (4,) and isinstance(r.kinetic_energy(q, q), float)
    assert r.mass_matrix(np.zeros((2, 4))).shape == (2, 4, 4) and r.kinetic_energy(np.zeros((2, 4)), np.zeros((2, 4))).shape == (2,)


@pytest.mark.parametrize("name", ["one_joint", "planar2r"])
def test_cli_info_on_a_small_robot(name, capsys):
    assert cli_main(["info", str(ROBOTS_DIR / f"{name}.toml")]) == 0
    out = capsys.readouterr().out
    assert "Reflected rotor inertia" in out and "| joint |" in out
    if name == "one_joint":
        assert "one_joint: 1 joint (R)" in out


# -- ik on small chains (issue 10, item 13) --------------------------------------------------------

@pytest.fixture(scope="module")
def rp_arm():
    return _load("rp_arm")


def test_ik_chooses_the_components_a_small_chain_controls(small, rp_arm):
    from scara_sym.numeric_ik import task_mask

    assert task_mask(small[1])[0] == (0, 0, 0, 0, 0, 1)
    assert task_mask(small[2])[0] == (1, 1, 0, 0, 0, 0)
    assert task_mask(small[3])[0] == (1, 1, 0, 0, 0, 1)
    assert task_mask(rp_arm)[0] is None
    T = small[2].fk([0.3, 0.9])
    assert small[2].ik_numeric(T, mask=None).components == ("x", "y")
    assert small[3].ik_numeric(small[3].fk([0.3, 0.9, -0.4]), mask=None).components == ("x", "y", "rz")


def _random_poses(r, seed: int, count: int = 40):
    """count configurations uniform within r's joint limits, and their tool poses."""
    Q = np.random.default_rng(seed).uniform(r.qlim[:, 0], r.qlim[:, 1], size=(count, r.n))
    return Q, r.fk(Q)


def test_planar2r_ik_of_fk_reaches_the_position(small):
    r = small[2]
    Q, T = _random_poses(r, seed=4)
    for k in range(len(Q)):
        q = r.ik(T[k])
        assert np.all(q >= r.qlim[:, 0]) and np.all(q <= r.qlim[:, 1])
        np.testing.assert_allclose(r.fk(q)[:3, 3], T[k][:3, 3], atol=1e-9)
    # from q_ref = q the solution is q itself (the other elbow branch reaches the same point)
    np.testing.assert_allclose(r.ik(T, q_ref=Q), Q, atol=1e-8)


def test_planar3r_ik_of_fk_matches_the_whole_pose(small):
    """Three joints control x, y and the tool's angle: the whole pose comes back, not only the position."""
    r = small[3]
    Q, T = _random_poses(r, seed=5)
    for k in range(len(Q)):
        np.testing.assert_allclose(r.fk(r.ik(T[k])), T[k], atol=1e-9, err_msg=f"pose {k}, q = {Q[k]}")
    back = r.ik(T, q_ref=np.clip(Q + 0.05, r.qlim[:, 0], r.qlim[:, 1]))  # a batch
    assert back.shape == (40, 3)
    np.testing.assert_allclose(r.fk(back), T, atol=1e-9)


def test_one_joint_ik(small):
    r = small[1]
    for q in (-3.0, -0.4, 0.0, 1.2, 3.1):
        np.testing.assert_allclose(r.ik(r.fk([q])), [q], atol=1e-9)


def test_ik_asks_for_the_mask_when_the_chain_does_not_tell(rp_arm):
    q = np.array([0.4, 0.1])
    with pytest.raises(scara_sym.InputError, match=r"rp_arm .* moves x, y, z, rz with rank 2.*robot\.ik\(pose, mask="):
        rp_arm.ik(rp_arm.fk(q))
    np.testing.assert_allclose(rp_arm.ik(rp_arm.fk(q), mask=[0, 0, 1, 0, 0, 1]), q, atol=1e-9)
    with pytest.raises(scara_sym.InputError, match="ik: the mask asks for 3 task components but rp_arm has 2 joints"):
        rp_arm.ik(rp_arm.fk(q), mask=[1, 1, 1, 0, 0, 0])
    with pytest.raises(scara_sym.InputError, match=r"ik: mask must be six 0/1 flags"):
        rp_arm.ik(rp_arm.fk(q), mask=[1, 1])


def test_ik_mask_on_a_scara(robots):
    scara = robots["scara_tutorial"]
    q = np.array([0.5, 1.0, 0.1, -0.3])
    T = scara.fk(q)
    np.testing.assert_allclose(scara.ik(T, mask=(1, 1, 1, 0, 0, 1)), scara.ik(T), atol=0)  # the closed form
    pos = scara.ik(T, q_ref=q + 0.2, mask=[1, 1, 1, 0, 0, 0])  # numerical, position only
    np.testing.assert_allclose(scara.fk(pos)[:3, 3], T[:3, 3], atol=1e-9)


def test_unreachable_small_chain_says_so(small):
    r = small[2]
    T = r.fk([0.2, 0.3])
    T[0, 3] += 2.0  # beyond the 0.7 m reach
    with pytest.raises(scara_sym.UnreachableError, match=r"numerical IK did not converge .*matching \[x y \. \. \. \.\]"):
        r.ik(T)


def test_manipulability_of_a_planar_2r_uses_its_task_rows(small):
    """Yoshikawa's measure of a planar 2R over [vx vy] is l1 l2 |sin q2| (zero when stretched or folded)."""
    r = small[2]
    q = np.random.default_rng(6).uniform(r.qlim[:, 0], r.qlim[:, 1], size=(50, 2))
    np.testing.assert_allclose(r.manipulability(q), 0.4 * 0.3 * np.abs(np.sin(q[:, 1])), atol=1e-14)


task_mask_of = {"one_joint": (0, 0, 0, 0, 0, 1), "planar2r": (1, 1, 0, 0, 0, 0)}


@pytest.mark.parametrize("name", ["one_joint", "planar2r", "rp_arm"])
def test_bench_runs_on_small_robots(name, tmp_path, capsys):
    from scara_sym import bench

    path = tmp_path / "bench.json"
    rc = bench.main(["--quick", "--robot", str(ROBOTS_DIR / f"{name}.toml"), "--points", "20", "--repeat", "1",
                     "--no-sim", "--json", str(path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    import json

    res = json.loads(path.read_text())
    ik_single = next(r for r in res["rows"] if r["kind"] == "single" and r["quantity"] == "ik")
    if name == "rp_arm":
        assert res["ik"]["mask"] is None and ik_single["scara_sym_calls"].startswith("not measured:")
        assert "mask=" in ik_single["scara_sym_calls"]
    else:
        # (the bench's ik_numeric starts at the middle of the limits: for these arms the stretched singularity,
        # from which not every pose converges; robot.ik restarts, the bench's reference does not)
        assert ik_single["scara_sym_us"] > 0 and ik_single["scara_sym_numeric_converged"].endswith("/10")
        assert res["ik"]["mask"] == list(task_mask_of[name])
    for row in res["rows"]:
        if row["quantity"] != "ik":
            assert row["scara_sym_us"] > 0, row


def test_the_step_functions_rotation_error_inverts_rodrigues():
    """The CasADi rotation vector of the solver's step: exp([v]x) (Rodrigues) gives R back, for random
    rotations and at the special cases (identity, tiny angles, pi and a hair below)."""
    import casadi as ca

    from scara_sym.numeric_ik import _rotation_vector_sx

    R = ca.SX.sym("R", 3, 3)
    f = ca.Function("rv", [R], [_rotation_vector_sx(R)])

    def rodrigues(v):
        a = np.linalg.norm(v)
        K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        if a < 1e-12:
            return np.eye(3) + K
        K /= a
        return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K

    rng = np.random.default_rng(9)
    cases = [rng.normal(size=3) for _ in range(30)]
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    cases += [np.zeros(3), 1e-10 * axis, 1e-7 * axis, math.pi * axis, (math.pi - 1e-8) * axis,
              (math.pi - 1e-5) * axis, math.pi * np.array([0.0, 0.0, 1.0]), math.pi * np.array([1.0, 0.0, 0.0])]
    for v in cases:
        v = v if np.linalg.norm(v) <= math.pi else v / np.linalg.norm(v) * (np.linalg.norm(v) % math.pi)
        Rv = rodrigues(v)
        got = np.array(f(Rv)).ravel()
        assert np.all(np.isfinite(got)) and np.linalg.norm(got) <= math.pi + 1e-12
        np.testing.assert_allclose(rodrigues(got), Rv, atol=1e-7, err_msg=f"v = {v}")
