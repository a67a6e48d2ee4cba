"""The regressor Y(q, qd, qdd): tau = Y pi equals the inverse dynamics (derived by another route: the
Christoffel symbols of M in centre-of-mass parameters) on random states, and Y's inertial columns equal
Pinocchio's computeJointTorqueRegressor mapped to our parameters (an independent implementation)."""
from __future__ import annotations

import numpy as np
import pytest

import scara_sym
from scara_sym.derive import regressor as derive_regressor
from scara_sym.parameters import STANDARD_PARAMS, standard_names
from scara_sym.spec import read_robot

from conftest import ROOT, random_states

PUMA = ROOT / "scara_sym" / "robots" / "puma560.toml"
#: the tutorial SCARA (modified D-H), the standard-D-H PRRR and the twisted arm (conftest's robots)
SMALL = ["scara_tutorial", "prrr_standard", "twisted_arm"]


@pytest.fixture(scope="module")
def puma():
    return scara_sym.load(PUMA, progress=lambda m: None)  # the session's cache: test_six_axis derives it too


def _check_y_pi_is_id(robot, count=200, seed=3):
    q, qd, qdd = random_states(robot, count, seed=seed)
    Y = robot.regressor(q, qd, qdd)
    assert Y.shape == (count, robot.n, 14 * robot.n)
    pi = robot.standard_parameters()
    tau = robot.inverse_dynamics(q, qd, qdd)
    scale = max(1.0, np.abs(tau).max())
    err = np.abs(np.einsum("snk,k->sn", Y, pi) - tau).max()
    assert err <= 1e-12 * scale, (robot.name, err, scale)
    one = robot.regressor(q[0], qd[0], qdd[0])
    assert one.shape == (robot.n, 14 * robot.n)
    np.testing.assert_array_equal(one, Y[0])


@pytest.mark.parametrize("name", SMALL)
def test_y_pi_is_the_inverse_dynamics(robots, name):
    _check_y_pi_is_id(robots[name])


@pytest.mark.slow
def test_y_pi_is_the_inverse_dynamics_puma560(puma):
    _check_y_pi_is_id(puma, count=100)


def test_variants_follow_the_parameters(robots):
    """with_params / with_payload / without_motors: Y is the same Function, pi follows the variant."""
    robot = robots["twisted_arm"]
    q, qd, qdd = random_states(robot, 50, seed=5)
    for variant in (robot.without_motors(), robot.with_payload(0.7, com=(0.01, 0.02, 0.03)),
                    robot.with_params(m_2=robot.params[15] * 2, Tc_pos_2=0.3)):
        Y = variant.regressor(q, qd, qdd)
        np.testing.assert_array_equal(Y, robot.regressor(q, qd, qdd))  # gravity unchanged: the same Y
        tau = variant.inverse_dynamics(q, qd, qdd)
        assert np.abs(Y @ variant.standard_parameters() - tau).max() <= 1e-12 * max(1, np.abs(tau).max())


def test_gravity_comes_from_the_parameter_vector(robots):
    robot = robots["scara_tutorial"]
    tilted = robot.with_params(gx=1.0, gz=-9.0)
    q, qd, qdd = random_states(robot, 20, seed=7)
    tau = tilted.inverse_dynamics(q, qd, qdd)
    assert np.abs(tilted.regressor(q, qd, qdd) @ tilted.standard_parameters() - tau).max() <= 1e-12 * np.abs(tau).max()


def test_coulomb_columns_at_rest_and_in_motion(robots):
    """Fc sign(qd) + Fo [qd != 0]: zero at rest exactly, like inverse_dynamics."""
    robot = robots["twisted_arm"]
    n = robot.n
    q = np.mean(robot.qlim, axis=1)
    qd = np.array([0.5, -0.5, 0.0, 2.0])[:n]
    Y = robot.regressor(q, qd, np.zeros(n))
    k = len(STANDARD_PARAMS)
    for j in range(n):
        assert Y[j, k * j + STANDARD_PARAMS.index("Fc")] == np.sign(qd[j])
        assert Y[j, k * j + STANDARD_PARAMS.index("Fo")] == float(qd[j] != 0)
        assert Y[j, k * j + STANDARD_PARAMS.index("Fv")] == qd[j]


def test_the_derivation_and_the_runtime_agree_on_the_names():
    assert derive_regressor.STANDARD_PARAMS == STANDARD_PARAMS
    assert derive_regressor.standard_names(3) == standard_names(3)


# -- Pinocchio's joint-torque regressor ---------------------------------------------------------------

#: Pinocchio's dynamic parameters per joint, [m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz], as our names
PIN_ORDER = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")


def _transform(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The 10 x 10 map of one link's inertial parameters (our order) from a frame F to a frame F' with
    x' = R x + p: m' = m, (mc)' = R mc + m p, I'_o = R I_o R^T + m (p.p 1 - p p^T) + 2 (p.R mc) 1
    - (R mc) p^T - p (R mc)^T (the inertia about the new origin, summed over the body's points)."""
    cols = []
    for k in range(10):
        e = np.zeros(10)
        e[k] = 1.0
        m, mc = e[0], e[1:4]
        Ixx, Ixy, Ixz, Iyy, Iyz, Izz = e[4:10]
        I = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
        h = R @ mc
        I2 = R @ I @ R.T + m * (p @ p * np.eye(3) - np.outer(p, p)) + 2 * (p @ h) * np.eye(3) - np.outer(h, p) \
            - np.outer(p, h)
        out = np.array([m, *(h + m * p), I2[0, 0], I2[0, 1], I2[0, 2], I2[1, 1], I2[1, 2], I2[2, 2]])
        cols.append(out)
    return np.array(cols).T


def _pinocchio_regressor_in_our_parameters(robot, q, qd, qdd):
    pin = pytest.importorskip("pinocchio")
    from pinocchio_ref import PinocchioRef

    ref = PinocchioRef(robot.spec)
    model, data = ref.model, ref.model.createData()
    Ypin = np.array(pin.computeJointTorqueRegressor(model, data, q, qd, qdd))  # n x 10 n, joint frames
    reorder = [PIN_ORDER.index(name) for name in STANDARD_PARAMS[:10]]
    blocks = []
    for j in range(robot.n):
        # our link j lives in the D-H frame j: its placement in Pinocchio's joint j (standard D-H: Tx(a) Rx(alpha))
        X = model.frames[ref.link_frames[j]].placement
        assert model.frames[ref.link_frames[j]].parentJoint == j + 1
        T = _transform(np.array(X.rotation), np.array(X.translation))  # ours in frame j -> ours in joint j's frame
        Yj = Ypin[:, 10 * j:10 * (j + 1)][:, reorder]  # Pinocchio's columns in our order
        blocks.append(Yj @ T)
    return np.hstack(blocks)


def _inertial(Y, n):
    k = len(STANDARD_PARAMS)
    return Y[:, [k * j + i for j in range(n) for i in range(10)]]


def _compare_with_pinocchio(robot, count, seed):
    q, qd, qdd = random_states(robot, count, seed=seed)
    worst = 0.0
    for s in range(count):
        ours = _inertial(robot.regressor(q[s], qd[s], qdd[s]), robot.n)
        ref = _pinocchio_regressor_in_our_parameters(robot, q[s], qd[s], qdd[s])
        worst = max(worst, np.abs(ours - ref).max() / max(1.0, np.abs(ref).max()))
    assert worst <= 1e-12, (robot.name, worst)


@pytest.mark.parametrize("name", SMALL)
def test_inertial_columns_equal_pinocchios_regressor(robots, name):
    _compare_with_pinocchio(robots[name], 30, seed=11)


@pytest.mark.slow
def test_inertial_columns_equal_pinocchios_regressor_puma560(puma):
    _compare_with_pinocchio(puma, 20, seed=13)


def test_the_frame_map_is_not_vacuous():
    """The standard-D-H robots really need the map (the PRRR's links are placed off their joints)."""
    spec = read_robot(ROOT / "tests" / "robots" / "prrr_standard.toml")
    assert any(j.a != 0 for j in spec.joints) and spec.convention == "standard"
    T = _transform(np.eye(3), np.array([0.3, 0.0, 0.0]))
    assert not np.allclose(T, np.eye(10))
    # a point mass of 2 kg at the origin of F appears at p in F': (mc)' = m p, I' = m (p.p 1 - p p^T)
    e = np.zeros(10)
    e[0] = 2.0
    out = T @ e
    assert out[1] == pytest.approx(0.6) and out[7] == pytest.approx(2 * 0.09) and out[4] == 0.0
