"""The runtime Robot against Pinocchio (tests/pinocchio_ref.py), on a few hundred random states.

Robots: the default one (`scara_sym.load()`, the committed generated code) and the two test robot
files (`scara_sym.load(path)`, derived on first use), each in two variants: as loaded, and
`robot.without_motors()` against `PinocchioRef(spec.without_motors())` (armature 0, no friction).
The reference is built from the robot FILE read with `read_robot`, not from `robot.spec`, and a
separate test checks that the two agree.

States: a numpy Generator with a fixed seed; q uniform within qlim, qd and qdd ~ N(0, 1) (qd is
never exactly 0, where Coulomb friction switches); tau for forward dynamics is Pinocchio's inverse
dynamics of (q, qd, qdd).  Every quantity is checked one state at a time and as a batch (leading
axis N), with its type and shape (numpy float64, docs/conventions.md).

Tolerance: |actual - ref| <= TOL * (|ref| + s) element-wise, s = max(1, max |ref| of that state):
relative 1e-10 with an absolute floor at 1e-10 of the state's own scale.  Forward dynamics:
1e-9 (it goes through a solve with M).  Potential energy is compared up to a constant (differences
to state 0), since its zero level is a choice.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from pinocchio_ref import PinocchioRef, reference_values
from scara_sym.derive.robot_file import RobotSpec, read_robot

HERE = Path(__file__).resolve().parent
DEFAULT_FILE = Path(scara_sym.__file__).resolve().parent / "robots" / "scara_tutorial.toml"
#: robot name -> the file to load (None: scara_sym.load(), the default robot, from DEFAULT_FILE)
ROBOTS = {
    "scara_tutorial": None,
    "prrr_standard": HERE / "robots" / "prrr_standard.toml",
    "twisted_arm": HERE / "robots" / "twisted_arm.toml",
}
VARIANTS = ("full", "without_motors")
N_STATES = 300
SEED = 20240611
TOL = 1e-10
TOL_FD = 1e-9


# ---------------------------------------------------------------------------------------------
# robots, states and the reference values

@functools.lru_cache(maxsize=None)
def _loaded(name: str):
    """(runtime Robot, RobotSpec read from the file) for a robot name; loaded once per session."""
    path = ROBOTS[name]
    robot = scara_sym.load() if path is None else scara_sym.load(path)
    spec = read_robot(DEFAULT_FILE if path is None else path)
    return robot, spec


@dataclass
class Case:
    """One robot variant, its random states and Pinocchio's answers for each state."""

    label: str
    robot: object
    spec: RobotSpec
    ref: PinocchioRef
    Q: np.ndarray
    QD: np.ndarray
    QDD: np.ndarray
    TAU: np.ndarray
    want: dict = field(default_factory=dict)


@pytest.fixture(scope="module", params=[(r, v) for r in ROBOTS for v in VARIANTS],
                ids=[f"{r}-{v}" for r in ROBOTS for v in VARIANTS])
def case(request) -> Case:
    name, variant = request.param
    robot, spec = _loaded(name)
    if variant == "without_motors":
        robot, spec = robot.without_motors(), spec.without_motors()
    ref = PinocchioRef(spec)
    rng = np.random.default_rng([SEED, list(ROBOTS).index(name)])
    lo = np.array([j.qlim[0] for j in spec.joints])
    hi = np.array([j.qlim[1] for j in spec.joints])
    Q = lo + (hi - lo) * rng.random((N_STATES, spec.n))
    QD = rng.standard_normal((N_STATES, spec.n))
    QDD = rng.standard_normal((N_STATES, spec.n))
    assert np.all(QD != 0.0), "a zero joint speed would make the Coulomb friction comparison ambiguous"
    TAU = np.array([ref.inverse_dynamics(q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
    c = Case(f"{name}-{variant}", robot, spec, ref, Q, QD, QDD, TAU)
    c.want = reference_values(ref, Q, QD, QDD, TAU)
    return c


# ---------------------------------------------------------------------------------------------
# comparison helpers

def _check_array(x, shape, what):
    """The user-facing type contract: a numpy float64 array of the given shape."""
    assert isinstance(x, np.ndarray), f"{what}: expected a numpy array, got {type(x).__name__}"
    assert x.dtype == np.float64, f"{what}: expected float64, got {x.dtype}"
    assert x.shape == shape, f"{what}: expected shape {shape}, got {x.shape}"
    return x


def _check_scalar(x, what) -> float:
    """A scalar result (energy of one state): a Python/numpy float or a 0-d float array."""
    assert np.ndim(x) == 0, f"{what}: expected a scalar for one state, got shape {np.shape(x)}"
    assert np.isrealobj(x), f"{what}: expected a real number, got {x!r}"
    return float(x)


def assert_matches(actual, desired, what, case: Case, tol=TOL, scale=None):
    """Per-state scaled comparison (module docstring); names the worst state on failure."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    assert actual.shape == desired.shape, f"{what}: shape {actual.shape}, expected {desired.shape}"
    N = desired.shape[0]
    if scale is None:
        scale = np.maximum(1.0, np.abs(desired).reshape(N, -1).max(axis=1))
    scale = np.asarray(scale, dtype=float).reshape((N,) + (1,) * (desired.ndim - 1))
    excess = (np.abs(actual - desired) - tol * (np.abs(desired) + scale)).reshape(N, -1).max(axis=1)
    k = int(np.argmax(excess))
    np.testing.assert_allclose(
        actual / scale, desired / scale, rtol=tol, atol=tol,
        err_msg=(f"{case.label}: {what}; worst state {k}: q={case.Q[k].tolist()}, qd={case.QD[k].tolist()}, "
                 f"qdd={case.QDD[k].tolist()}\n  got  {actual[k].tolist()}\n  want {desired[k].tolist()}\n"
                 f"  (below, values are divided by each state's scale max(1, max|want|))"))


def _each(case: Case, fn, shape, what, *columns):
    """Call fn once per state with that state's columns, checking each result's type and shape."""
    out = []
    for k in range(N_STATES):
        args = [c[k] for c in columns]
        out.append(_check_array(fn(*args), shape, f"{case.label}: {what} (state {k})"))
    return np.array(out)


# ---------------------------------------------------------------------------------------------
# the robot is the robot of the file

def test_spec_matches_robot_file(case):
    r, s = case.robot, case.spec
    assert r.n == s.n
    assert r.spec.n == s.n
    assert r.spec.convention == s.convention
    assert r.spec.joint_types == s.joint_types
    np.testing.assert_allclose(np.array(r.spec.params()), np.array(s.params()), rtol=0, atol=0)
    np.testing.assert_allclose(np.array(r.spec.base), np.array(s.base), rtol=0, atol=0)
    np.testing.assert_allclose(np.array(r.spec.tool), np.array(s.tool), rtol=0, atol=0)
    for jr, js in zip(r.spec.joints, s.joints):
        assert (jr.type, jr.alpha, jr.a, jr.d, jr.theta, jr.offset, jr.qlim) == \
               (js.type, js.alpha, js.a, js.d, js.theta, js.offset, js.qlim), f"joint {js.name}"


# ---------------------------------------------------------------------------------------------
# kinematics

def test_fk(case):
    got = _each(case, case.robot.fk, (4, 4), "fk(q)", case.Q)
    assert_matches(got, case.want["fk"], "fk(q)", case)


def test_fk_batch(case):
    got = _check_array(case.robot.fk(case.Q), (N_STATES, 4, 4), f"{case.label}: fk(Q)")
    assert_matches(got, case.want["fk"], "fk(Q)", case)


def test_link_frames(case):
    n = case.spec.n
    got = _each(case, case.robot.link_frames, (n + 1, 4, 4), "link_frames(q)", case.Q)
    assert_matches(got, case.want["frames"], "link_frames(q)", case)
    got = _check_array(case.robot.link_frames(case.Q), (N_STATES, n + 1, 4, 4), f"{case.label}: link_frames(Q)")
    assert_matches(got, case.want["frames"], "link_frames(Q)", case)


def test_jacobian(case):
    got = _each(case, case.robot.jacobian, (6, case.spec.n), "jacobian(q)", case.Q)
    assert_matches(got, case.want["jacobian"], "jacobian(q)", case)


def test_jacobian_batch(case):
    got = _check_array(case.robot.jacobian(case.Q), (N_STATES, 6, case.spec.n), f"{case.label}: jacobian(Q)")
    assert_matches(got, case.want["jacobian"], "jacobian(Q)", case)


# ---------------------------------------------------------------------------------------------
# the terms of the equation of motion

def test_mass_matrix(case):
    n = case.spec.n
    got = _each(case, case.robot.mass_matrix, (n, n), "mass_matrix(q)", case.Q)
    assert_matches(got, case.want["mass_matrix"], "mass_matrix(q)", case)


def test_mass_matrix_batch(case):
    n = case.spec.n
    got = _check_array(case.robot.mass_matrix(case.Q), (N_STATES, n, n), f"{case.label}: mass_matrix(Q)")
    assert_matches(got, case.want["mass_matrix"], "mass_matrix(Q)", case)


def test_coriolis_times_qd(case):
    n = case.spec.n
    C = _each(case, case.robot.coriolis, (n, n), "coriolis(q, qd)", case.Q, case.QD)
    assert_matches(np.einsum("kij,kj->ki", C, case.QD), case.want["coriolis_times_qd"],
                   "coriolis(q, qd) @ qd", case)


def test_coriolis_matrix(case):
    """The whole matrix: docs/conventions.md fixes C as the Christoffel one, which is unique."""
    n = case.spec.n
    C = _each(case, case.robot.coriolis, (n, n), "coriolis(q, qd)", case.Q, case.QD)
    assert_matches(C, case.want["coriolis"], "coriolis(q, qd) (Christoffel)", case)


def test_coriolis_batch(case):
    n = case.spec.n
    C = _check_array(case.robot.coriolis(case.Q, case.QD), (N_STATES, n, n), f"{case.label}: coriolis(Q, QD)")
    assert_matches(C, case.want["coriolis"], "coriolis(Q, QD)", case)
    assert_matches(np.einsum("kij,kj->ki", C, case.QD), case.want["coriolis_times_qd"],
                   "coriolis(Q, QD) @ qd", case)


def test_gravity_torque(case):
    got = _each(case, case.robot.gravity_torque, (case.spec.n,), "gravity_torque(q)", case.Q)
    assert_matches(got, case.want["gravity_torque"], "gravity_torque(q)", case)


def test_gravity_torque_batch(case):
    got = _check_array(case.robot.gravity_torque(case.Q), (N_STATES, case.spec.n), f"{case.label}: gravity_torque(Q)")
    assert_matches(got, case.want["gravity_torque"], "gravity_torque(Q)", case)


def test_friction_torque(case):
    got = _each(case, case.robot.friction_torque, (case.spec.n,), "friction_torque(qd)", case.QD)
    assert_matches(got, case.want["friction_torque"], "friction_torque(qd)", case)
    if case.label.endswith("without_motors"):
        assert np.all(got == 0.0), f"{case.label}: friction must vanish without motors"


def test_friction_torque_batch(case):
    got = _check_array(case.robot.friction_torque(case.QD), (N_STATES, case.spec.n),
                       f"{case.label}: friction_torque(QD)")
    assert_matches(got, case.want["friction_torque"], "friction_torque(QD)", case)


# ---------------------------------------------------------------------------------------------
# inverse and forward dynamics

def test_inverse_dynamics(case):
    got = _each(case, case.robot.inverse_dynamics, (case.spec.n,), "inverse_dynamics(q, qd, qdd)",
                case.Q, case.QD, case.QDD)
    assert_matches(got, case.want["inverse_dynamics"], "inverse_dynamics(q, qd, qdd)", case)


def test_inverse_dynamics_batch(case):
    got = _check_array(case.robot.inverse_dynamics(case.Q, case.QD, case.QDD), (N_STATES, case.spec.n),
                       f"{case.label}: inverse_dynamics(Q, QD, QDD)")
    assert_matches(got, case.want["inverse_dynamics"], "inverse_dynamics(Q, QD, QDD)", case)


def test_forward_dynamics(case):
    got = _each(case, case.robot.forward_dynamics, (case.spec.n,), "forward_dynamics(q, qd, tau)",
                case.Q, case.QD, case.TAU)
    assert_matches(got, case.want["forward_dynamics"], "forward_dynamics(q, qd, tau)", case, tol=TOL_FD)
    assert_matches(got, case.QDD, "forward_dynamics(q, qd, inverse_dynamics(q, qd, qdd)) == qdd", case, tol=TOL_FD)


def test_forward_dynamics_batch(case):
    got = _check_array(case.robot.forward_dynamics(case.Q, case.QD, case.TAU), (N_STATES, case.spec.n),
                       f"{case.label}: forward_dynamics(Q, QD, TAU)")
    assert_matches(got, case.want["forward_dynamics"], "forward_dynamics(Q, QD, TAU)", case, tol=TOL_FD)


# ---------------------------------------------------------------------------------------------
# energies

def test_kinetic_energy(case):
    got = np.array([_check_scalar(case.robot.kinetic_energy(q, qd), f"{case.label}: kinetic_energy (state {k})")
                    for k, (q, qd) in enumerate(zip(case.Q, case.QD))])
    assert_matches(got, case.want["kinetic_energy"], "kinetic_energy(q, qd)", case)


def test_kinetic_energy_batch(case):
    got = _check_array(case.robot.kinetic_energy(case.Q, case.QD), (N_STATES,), f"{case.label}: kinetic_energy(Q, QD)")
    assert_matches(got, case.want["kinetic_energy"], "kinetic_energy(Q, QD)", case)


def _potential_differences(case: Case, V):
    """V_k - V_0 and its scale: the zero level of potential energy is a convention, not physics."""
    want = case.want["potential_energy"]
    scale = np.maximum(1.0, np.abs(want) + np.abs(want[0]))
    assert_matches(V - V[0], want - want[0], "potential_energy(q) - potential_energy(q_0)", case, scale=scale)


def test_potential_energy(case):
    V = np.array([_check_scalar(case.robot.potential_energy(q), f"{case.label}: potential_energy (state {k})")
                  for k, q in enumerate(case.Q)])
    _potential_differences(case, V)


def test_potential_energy_batch(case):
    V = _check_array(case.robot.potential_energy(case.Q), (N_STATES,), f"{case.label}: potential_energy(Q)")
    _potential_differences(case, V)

