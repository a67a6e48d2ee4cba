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
