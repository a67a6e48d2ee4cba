"""The shared plant (scara_sym/plant.py): the friction model read off the robot's Function, the
smooth Coulomb dynamics, the fixed-step schemes against their formulas, and its place low in the
import graph (it imports neither the robot nor the tasks above it)."""
from __future__ import annotations

import ast
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import scara_sym
from scara_sym import InputError, plant

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def prrr(robots):
    return robots["prrr_standard"]


def _imports(path: Path) -> set[str]:
    """The scara_sym modules a file imports (relative imports by their first name: scara_sym's, or a
    subpackage's own modules, never called "robot")."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:  # a subpackage: its siblings or scara_sym
            if node.module:
                out.add(node.module.split(".")[0])
            else:
                out.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name.split(".")[1] for a in node.names if a.name.startswith("scara_sym."))
    return out


def test_plant_sits_below_the_tasks():
    assert _imports(ROOT / "scara_sym" / "plant.py") <= {"errors", "checks"}  # the model layer
    for task in ("sizing.py", "simulate.py"):
        assert "robot" not in _imports(ROOT / "scara_sym" / task), task
    for package in ("optimize", "control"):
        for path in (ROOT / "scara_sym" / package).glob("*.py"):
            assert "robot" not in _imports(path), path.name


def test_motor_params_and_coulomb(prrr, robots):
    rows = plant.motor_params(prrr)
    for (Tp, Tn, G, B), j in zip(rows, prrr.spec.joints):
        assert (Tp, Tn, G, B) == (j.motor.Tc[0], j.motor.Tc[1], j.motor.G, j.motor.B)
    assert plant.has_coulomb(prrr) and not plant.has_coulomb(robots["scara_tutorial"])
    p = ca.SX.sym("p", len(prrr.params))
    assert all(isinstance(v, ca.SX) for v in plant.motor_params(prrr, p)[0])


def test_smooth_friction_is_the_robot_s_viscous_part_plus_the_smooth_coulomb(prrr):
    Tp, Tn, G, B = (np.array(c) for c in zip(*plant.motor_params(prrr)))
    qd = np.random.default_rng(2).uniform(-1, 1, (60, 4))
    eps = np.array([1e-2, 3e-2, 1e-1, 5e-3])  # one width per joint
    got = np.array(plant.smooth_friction_function(prrr, eps).map(60)(qd.T)).T
    for j in range(4):
        want = B[j] * G[j] ** 2 * qd[:, j] + plant.coulomb_smooth(qd[:, j], Tp[j], Tn[j], G[j], eps[j])
        np.testing.assert_allclose(got[:, j], want, rtol=1e-13, atol=1e-15)
    with pytest.raises(InputError, match="one per joint"):
        plant.smooth_friction_function(prrr, [1e-2, 1e-2])
    with pytest.raises(InputError, match="eps"):
        plant.smooth_friction_function(prrr, -1.0)


def test_smooth_dynamics(prrr):
    assert plant.forward_dynamics(prrr) is prrr.functions["forward_dynamics"]
    assert plant.inverse_dynamics(prrr) is prrr.functions["inverse_dynamics"]
    fd, idf = plant.forward_dynamics(prrr, 1e-3), plant.inverse_dynamics(prrr, 1e-3)
    rng = np.random.default_rng(4)
    q = rng.uniform(prrr.qlim[:, 0], prrr.qlim[:, 1], (30, 4))
    qd = rng.uniform(0.1, 1.0, (30, 4)) * rng.choice([-1, 1], (30, 4))  # away from rest: smooth = exact
    tau = rng.standard_normal((30, 4))
    got = np.array(fd.map(30)(q.T, qd.T, tau.T)).T
    np.testing.assert_allclose(got, prrr.forward_dynamics(q, qd, tau), rtol=1e-9, atol=1e-9)
    # the smooth inverse dynamics inverts the smooth forward dynamics, at rest too
    qd[:5] = 0.0
    qdd = np.array(fd.map(30)(q.T, qd.T, tau.T)).T
    np.testing.assert_allclose(np.array(idf.map(30)(q.T, qd.T, qdd.T)).T, tau, rtol=1e-9, atol=1e-9)


def _double_integrator(n=2):
    q, qd, tau = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("tau", n)
    return ca.Function("fd", [q, qd, tau], [tau - 3.0 * q - 0.5 * qd])


@pytest.mark.parametrize("method", plant.FIXED_STEP)
def test_fixed_steps_follow_their_formulas(method):
    fd = _double_integrator()
    x, u, h = np.array([0.3, -0.2, 1.0, 0.4]), np.array([0.7, -1.1]), 0.05

    def f(z):
        return np.concatenate([z[2:], np.array(fd(z[:2], z[2:], u)).ravel()])

    q, qd = x[:2], x[2:]
    a = f(x)[2:]
    if method == "tutorial":
        want = np.concatenate([q + qd * h + a * h * h / 2, qd + a * h])
    elif method == "euler":
        want = np.concatenate([q + qd * h, qd + a * h])
    else:
        k1 = f(x)
        k2 = f(x + h / 2 * k1)
        k3 = f(x + h / 2 * k2)
        k4 = f(x + h * k3)
        want = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    x1, qdd = plant.step(fd, x, u, h, method)
    np.testing.assert_allclose(np.array(x1).ravel(), want, rtol=1e-15, atol=1e-16)
    np.testing.assert_array_equal(np.array(qdd).ravel(), a)
    # the same step as an SX Function, and substeps: two steps of h / 2
    F = plant.step_function(fd, 2, method)
    assert F.name() == method and F.name_in() == ["x", "u", "h"]
    np.testing.assert_allclose(np.array(F(x, u, h)).ravel(), want, rtol=1e-15, atol=1e-16)
    half = F(F(x, u, h / 2), u, h / 2)
    np.testing.assert_allclose(np.array(plant.step_function(fd, 2, method, substeps=2)(x, u, h)),
                               np.array(half), rtol=1e-14, atol=1e-16)
    with pytest.raises(InputError, match="method"):
        plant.step(fd, x, u, h, "midpoint")


def test_sizing_re_exports_the_plant_s_friction():
    from scara_sym import sizing

    for name in ("coulomb_exact", "coulomb_smooth", "coulomb_smooth_casadi", "smooth_friction_function"):
        assert getattr(sizing, name) is getattr(plant, name)


def test_sizing_s_assumed_limits_name_the_default_robot():
    from scara_sym import robot, sizing

    assert robot.DEFAULT_ROBOT in sizing.ASSUMED_LIMITS
    assert scara_sym.load().name in sizing.ASSUMED_LIMITS
