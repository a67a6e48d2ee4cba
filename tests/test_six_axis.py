"""Six- and seven-axis robots shipped as robot files: the Puma 560, the UR20 and the Franka Emika Panda
(scara_sym/robots/).

Two kinds of check:

* Always (fast, no derivation): the files read and validate; their D-H tables give the poses the
  sources give; the Puma 560 file's deviations from the toolbox's mdl_puma560 (link 1's mass and
  inertia, and the inertia moved between links 2 and 3: see the file's comments) leave Pinocchio's
  M, C qd, G and friction EXACTLY those of the toolbox's own numbers.
* Unless disabled (SCARA_SYM_TEST_SIX_AXIS=0): the derived Robot (`scara_sym.load(file)`) against
  Pinocchio (tests/pinocchio_ref.py) on a hundred random states: FK, link frames, Jacobian, M, C
  (the whole Christoffel matrix and C qd), G, F, inverse and forward dynamics, kinetic and potential
  energy, one state at a time and as a batch; and numerical IK (`robot.ik_numeric(T, q0, mask=[1]*6)`)
  converging from a perturbed start.

The second kind derives the three robot files once per test session (the Puma 560 and the UR20
in about 15 s of CPU each, the Panda about 50 s: its kinematics and 7-joint Coriolis closed forms);
marked slow, still run by default and in CI. To skip them locally: SCARA_SYM_TEST_SIX_AXIS=0; with a
persistent cache the derivation is paid once:
    SCARA_SYM_CACHE=~/.cache/scara_sym pytest tests/test_six_axis.py

Tolerance (as tests/test_against_pinocchio.py): |actual - ref| <= TOL * (|ref| + s) element-wise,
s = max(1, max |ref| of that state); 1e-10, forward dynamics 1e-9.
"""
from __future__ import annotations

import functools
import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym.derive.robot_file import read_robot

pin_ref = pytest.importorskip("pinocchio_ref", reason="Pinocchio (pip install pin) is the independent reference")
PinocchioRef = pin_ref.PinocchioRef

ROBOT_DIR = Path(scara_sym.__file__).resolve().parent / "robots"
FILES = {"puma560": ROBOT_DIR / "puma560.toml", "ur20": ROBOT_DIR / "ur20.toml", "panda": ROBOT_DIR / "panda.toml"}
SIX = ("puma560", "ur20")
N_STATES = 100
SEED = 20240612
TOL = 1e-12
TOL_FD = 1e-12

ENABLED = os.environ.get("SCARA_SYM_TEST_SIX_AXIS", "1") not in ("", "0")
needs_derivation = pytest.mark.skipif(
    not ENABLED,
    reason="SCARA_SYM_TEST_SIX_AXIS=0: the six-axis derivations (about 40 s each) and their Pinocchio "
           "cross-checks are switched off")

DEG = np.pi / 180

#: mdl_puma560.m (Robotics Toolbox for MATLAB, params of 8/95) as published, for the deviation check:
#: per link (mass, centre of mass, [Ixx, Iyy, Izz, Ixy, Iyz, Ixz])
TOOLBOX_PUMA = [
    (0.0, (0.0, 0.0, 0.0), (0.0, 0.35, 0.0, 0.0, 0.0, 0.0)),
    (17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539, 0.0, 0.0, 0.0)),
    (4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125, 0.0, 0.0, 0.0)),
    (0.82, (0.0, 0.019, 0.0), (1.8e-3, 1.3e-3, 1.8e-3, 0.0, 0.0, 0.0)),
    (0.34, (0.0, 0.0, 0.0), (0.3e-3, 0.4e-3, 0.3e-3, 0.0, 0.0, 0.0)),
    (0.09, (0.0, 0.0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3, 0.0, 0.0, 0.0)),
]
#: mdl_puma560.m's motor data: (Jm, G, B, Tc+, Tc-) and joint limits in degrees
TOOLBOX_PUMA_MOTORS = [
    (200e-6, -62.6111, 1.48e-3, 0.395, -0.435), (200e-6, 107.815, 0.817e-3, 0.126, -0.071),
    (200e-6, -53.7063, 1.38e-3, 0.132, -0.105), (33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3),
    (33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3), (33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3),
]
TOOLBOX_PUMA_QLIM = [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]


def _states(spec, seed, count=N_STATES):
    rng = np.random.default_rng([SEED, seed])
    lo, hi = np.array([j.qlim for j in spec.joints]).T
    Q = lo + (hi - lo) * rng.random((count, spec.n))
    QD = rng.standard_normal((count, spec.n))
    QDD = rng.standard_normal((count, spec.n))
    assert np.all(QD != 0.0)
    return Q, QD, QDD


def assert_close(actual, desired, what, tol=TOL):
    """Per-state scaled comparison (module docstring); axis 0 is the state."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    assert actual.shape == desired.shape, f"{what}: shape {actual.shape}, expected {desired.shape}"
    N = desired.shape[0]
    scale = np.maximum(1.0, np.abs(desired).reshape(N, -1).max(axis=1)).reshape((N,) + (1,) * (desired.ndim - 1))
    err = (np.abs(actual - desired) / (np.abs(desired) + scale)).reshape(N, -1).max(axis=1)
    k = int(np.argmax(err))
    assert err[k] <= tol, (f"{what}: worst state {k}, error {err[k]:.3g} (relative to |ref| + max(1, max|ref|)) "
                           f"> {tol:g}\n  got  {actual[k].tolist()}\n  want {desired[k].tolist()}")
    return float(err[k])


# ---------------------------------------------------------------------------------------------
# the robot files themselves (no derivation)

@pytest.mark.parametrize("name", SIX)
def test_file_reads_as_a_six_axis_arm(name):
    spec = read_robot(FILES[name])
    assert spec.name == name
    assert spec.n == 6 and spec.joint_types == "RRRRRR" and spec.convention == "standard"
    assert spec.gravity == (0.0, 0.0, -9.81)
    for j in spec.joints:
        assert np.isfinite(j.motor.peak_torque) and np.isfinite(j.motor.max_speed), f"{name}: {j.name} motor limits"


def test_puma560_dh_table_is_the_toolbox_one():
    spec = read_robot(FILES["puma560"])
    rows = [(j.alpha, j.a, j.d, j.offset) for j in spec.joints]
    half = np.pi / 2
    assert rows == [(half, 0.0, 0.0, 0.0), (0.0, 0.4318, 0.0, 0.0), (-half, 0.0203, 0.15005, 0.0),
                    (half, 0.0, 0.4318, 0.0), (-half, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0)]
    np.testing.assert_allclose(np.array([j.qlim for j in spec.joints]), np.array(TOOLBOX_PUMA_QLIM) * DEG, rtol=1e-15)
    for j, (Jm, G, B, tp, tn) in zip(spec.joints, TOOLBOX_PUMA_MOTORS):
        assert (j.motor.Jm, j.motor.G, j.motor.B, j.motor.Tc) == (Jm, G, B, (tp, tn)), j.name
    for j, (m, r, inertia) in list(zip(spec.joints, TOOLBOX_PUMA))[3:]:
        assert (j.mass, j.com, j.inertia) == (m, r, inertia), f"{j.name}: links 4-6 are the toolbox's, unchanged"
    assert [j.com for j in spec.joints[:3]] == [r for _, r, _ in TOOLBOX_PUMA[:3]]
    assert [j.mass for j in spec.joints[1:3]] == [17.4, 4.8]


def test_puma560_poses_of_the_toolbox():
    """p560.fkine(qz) and p560.fkine(qr) of the toolbox, from the D-H table alone (Pinocchio)."""
    ref = PinocchioRef(read_robot(FILES["puma560"]))
    qz = np.zeros(6)
    qr = np.array([0, np.pi / 2, -np.pi / 2, 0, 0, 0])
    want_qz = np.array([[1, 0, 0, 0.4521], [0, 1, 0, -0.15005], [0, 0, 1, 0.4318], [0, 0, 0, 1]])
    want_qr = np.array([[1, 0, 0, 0.0203], [0, 1, 0, -0.15005], [0, 0, 1, 0.8636], [0, 0, 0, 1]])
    np.testing.assert_allclose(ref.fk(qz), want_qz, atol=1e-12)
    np.testing.assert_allclose(ref.fk(qr), want_qr, atol=1e-12)


def test_ur20_zero_pose():
    """UR's zero pose: stretched along -x at (a2 + a3, -(d4 + d6), d1 - d5), tool z along -y."""
    ref = PinocchioRef(read_robot(FILES["ur20"]))
    want = np.array([[1, 0, 0, -0.8620 - 0.7287], [0, 0, -1, -(0.2010 + 0.1543)], [0, 1, 0, 0.2363 - 0.1593],
                     [0, 0, 0, 1]])
    np.testing.assert_allclose(ref.fk(np.zeros(6)), want, atol=1e-12)


def test_panda_file_is_franka_table():
    """Franka's modified D-H table and the flange: at q = 0 the flange is at (0.088, 0, 0.926) m, its z
    axis pointing down (Franka's FCI documentation); Gaz et al.'s masses."""
    spec = read_robot(FILES["panda"])
    assert spec.n == 7 and spec.joint_types == "RRRRRRR" and spec.convention == "modified"
    half = np.pi / 2
    assert [(j.alpha, j.a, j.d) for j in spec.joints] == [
        (0.0, 0.0, 0.333), (-half, 0.0, 0.0), (half, 0.0, 0.316), (half, 0.0825, 0.0), (-half, -0.0825, 0.384),
        (half, 0.0, 0.0), (half, 0.088, 0.0)]
    assert [j.mass for j in spec.joints] == [4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522]
    want = np.array([[1, 0, 0, 0.088], [0, -1, 0, 0], [0, 0, -1, 0.926], [0, 0, 0, 1]])
    np.testing.assert_allclose(PinocchioRef(spec).fk(np.zeros(7)), want, atol=1e-12)


#: UR's table for the UR20 (D-H a, d; mass; centre of mass), as the file should hold it
UR20_TABLE = [
    (0.0, 0.2363, 16.343, (0.0, -0.0610, 0.0062)), (-0.8620, 0.0, 29.632, (0.5226, 0.0, 0.2098)),
    (-0.7287, 0.0, 7.879, (0.3234, 0.0, 0.0604)), (0.0, 0.2010, 3.054, (0.0, -0.0026, 0.0393)),
    (0.0, 0.1593, 3.126, (0.0, 0.0024, 0.0379)), (0.0, 0.1543, 0.846, (0.0, -0.0003, -0.0318)),
]


def test_ur20_numbers_are_the_manufacturer_table():
    spec = read_robot(FILES["ur20"])
    half = np.pi / 2
    assert [j.alpha for j in spec.joints] == [half, 0.0, 0.0, half, -half, 0.0]
    assert [(j.a, j.d, j.mass, j.com) for j in spec.joints] == UR20_TABLE
    assert all(j.offset == 0.0 for j in spec.joints)


def _toolbox_puma_spec(spec):
    """The Puma file's spec with the toolbox's own (unphysical) link 1-3 numbers put back."""
    joints = tuple(replace(j, mass=m, com=r, inertia=inertia) for j, (m, r, inertia) in zip(spec.joints, TOOLBOX_PUMA))
    return replace(spec, joints=joints)


def test_puma560_deviations_leave_the_toolbox_dynamics_unchanged():
    """m1 > 0 on joint 1's axis, a physical I1 with the same Iyy1, and a (E - u u^T) moved from link 2
    to link 3: M, C qd, G and F are the toolbox's to round-off, at random states."""
    spec = read_robot(FILES["puma560"])
    ours, toolbox = PinocchioRef(spec), PinocchioRef(_toolbox_puma_spec(spec))
    Q, QD, QDD = _states(spec, 99, count=200)
    for name, call, args in (("mass_matrix", "mass_matrix", (Q,)), ("C qd", "coriolis_times_qd", (Q, QD)),
                             ("gravity_torque", "gravity_torque", (Q,)), ("friction_torque", "friction_torque", (QD,)),
                             ("inverse_dynamics", "inverse_dynamics", (Q, QD, QDD))):
        a = np.array([getattr(ours, call)(*row) for row in zip(*args)])
        b = np.array([getattr(toolbox, call)(*row) for row in zip(*args)])
        assert_close(a, b, f"puma560 {name}: file vs toolbox numbers", tol=1e-13)
    # and the deviation is not vacuous: link 3's published tensor is not a rigid body's
    Ixx, Iyy, Izz = TOOLBOX_PUMA[2][2][:3]
    assert Ixx + Izz < Iyy


# ---------------------------------------------------------------------------------------------
# the derived robots against Pinocchio

@functools.lru_cache(maxsize=None)
def _derived(name):
    """(Robot, spec, seconds to load): derived into the session's cache on first use."""
    t0 = time.perf_counter()
    # the Panda through CasADi's interpreter: compiling its 70,000-instruction Coriolis C would take
    # minutes of gcc, and what is checked here is the closed forms, not the compiler
    robot = scara_sym.load(FILES[name], backend="interpreted" if name == "panda" else None)
    seconds = time.perf_counter() - t0
    print(f"\n{name}: derived and loaded in {seconds:.1f} s; manifest derivation_seconds = "
          f"{robot.manifest.get('derivation_seconds')}; instructions {robot.manifest.get('instructions')}")
    return robot, read_robot(FILES[name]), seconds


CASES = [("puma560", "full"), ("puma560", "without_motors"), ("ur20", "full"), ("panda", "full")]


@pytest.fixture(scope="module", params=CASES, ids=[f"{r}-{v}" for r, v in CASES])
def case(request):
    name, variant = request.param
    robot, spec, _ = _derived(name)
    if variant == "without_motors":
        robot, spec = robot.without_motors(), spec.without_motors()
    ref = PinocchioRef(spec)
    Q, QD, QDD = _states(spec, list(FILES).index(name))
    want = pin_ref.reference_values(ref, Q, QD, QDD)
    return dict(label=f"{name}-{variant}", robot=robot, ref=ref, Q=Q, QD=QD, QDD=QDD, TAU=want["inverse_dynamics"],
                want=want)


def _one_by_one(fn, *columns):
    return np.array([fn(*row) for row in zip(*columns)])


QUANTITIES = [
    # (name, method, inputs)
    ("fk", "fk", ("Q",)),
    ("frames", "link_frames", ("Q",)),
    ("jacobian", "jacobian", ("Q",)),
    ("mass_matrix", "mass_matrix", ("Q",)),
    ("coriolis", "coriolis", ("Q", "QD")),
    ("gravity_torque", "gravity_torque", ("Q",)),
    ("friction_torque", "friction_torque", ("QD",)),
    ("inverse_dynamics", "inverse_dynamics", ("Q", "QD", "QDD")),
    ("kinetic_energy", "kinetic_energy", ("Q", "QD")),
]


@pytest.mark.slow
@needs_derivation
@pytest.mark.parametrize("quantity", QUANTITIES, ids=[q[0] for q in QUANTITIES])
def test_against_pinocchio(case, quantity):
    name, method, inputs = quantity
    fn = getattr(case["robot"], method)
    args = [case[k] for k in inputs]
    single = _one_by_one(fn, *args)
    batch = fn(*args)
    assert isinstance(batch, np.ndarray) and batch.dtype == np.float64
    want = case["want"][name]
    e1 = assert_close(single, want, f"{case['label']}: {method} (one state at a time)")
    e2 = assert_close(batch, want, f"{case['label']}: {method} (batch)")
    print(f"{case['label']}: {method}: worst scaled error {max(e1, e2):.2g}")


@pytest.mark.slow
@needs_derivation
def test_coriolis_times_qd(case):
    C = case["robot"].coriolis(case["Q"], case["QD"])
    e = assert_close(np.einsum("kij,kj->ki", C, case["QD"]), case["want"]["coriolis_times_qd"], f"{case['label']}: C qd")
    print(f"{case['label']}: coriolis @ qd: worst scaled error {e:.2g}")


@pytest.mark.slow
@needs_derivation
def test_potential_energy_up_to_a_constant(case):
    V = case["robot"].potential_energy(case["Q"])
    want = case["want"]["potential_energy"]
    e = assert_close((V - V[0])[:, None], (want - want[0])[:, None], f"{case['label']}: V(q) - V(q_0)")
    print(f"{case['label']}: potential_energy: worst scaled error {e:.2g}")


@pytest.mark.slow
@needs_derivation
def test_forward_dynamics(case):
    r = case["robot"]
    want = np.array([case["ref"].forward_dynamics(q, qd, tau) for q, qd, tau in zip(case["Q"], case["QD"], case["TAU"])])
    single = _one_by_one(r.forward_dynamics, case["Q"], case["QD"], case["TAU"])
    e1 = assert_close(single, want, f"{case['label']}: forward_dynamics (one state at a time)", tol=TOL_FD)
    e2 = assert_close(r.forward_dynamics(case["Q"], case["QD"], case["TAU"]), want,
                      f"{case['label']}: forward_dynamics (batch)", tol=TOL_FD)
    e3 = assert_close(single, case["QDD"], f"{case['label']}: forward_dynamics(inverse_dynamics(qdd)) == qdd", tol=TOL_FD)
    print(f"{case['label']}: forward_dynamics: worst scaled error {max(e1, e2):.2g} (vs qdd: {e3:.2g})")


@pytest.mark.slow
@needs_derivation
@pytest.mark.parametrize("name", list(FILES))
def test_numeric_ik_from_a_perturbed_start(name):
    """ik_numeric(fk(q*), q* + noise, mask=[1]*6) converges to a q with fk(q) = fk(q*), every trial."""
    robot, spec, _ = _derived(name)
    rng = np.random.default_rng([SEED, 7, list(FILES).index(name)])
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    iterations, worst = [], 0.0
    for trial in range(20):
        # targets well inside the limits, so the perturbed start is too
        q_star = lo + (hi - lo) * (0.15 + 0.7 * rng.random(robot.n))
        T = robot.fk(q_star)
        q0 = q_star + 0.15 * rng.standard_normal(robot.n)
        res = robot.ik_numeric(T, q0, mask=[1] * 6)
        assert res.converged, f"{name} trial {trial}: {res.reason}, residual {res.residual:.3g} after {res.iterations} it"
        np.testing.assert_allclose(robot.fk(res.q), T, atol=1e-9,
                                   err_msg=f"{name} trial {trial}: fk(ik_numeric(T)) != T from q0 = {q0.tolist()}")
        iterations.append(res.iterations)
        worst = max(worst, float(np.abs(robot.fk(res.q) - T).max()))
    print(f"{name}: ik_numeric converged 20/20, iterations {min(iterations)}-{max(iterations)}, "
          f"worst |fk(q) - T| {worst:.2g}")


@pytest.mark.slow
@needs_derivation
@pytest.mark.parametrize("name", list(FILES))
def test_inverse_dynamics_is_newton_euler(name):
    """The manifest's formulation: recursive Newton-Euler for the torque at six and seven joints, chosen
    by instruction count over the Lagrangian closed form; the Puma 560's inverse dynamics at most 700
    CasADi instructions; the stage times recorded."""
    robot, _, _ = _derived(name)
    m = robot.manifest
    form = m["formulation"]
    assert form["inverse_dynamics"].startswith("newton_euler_"), form
    counts = form["instructions"]
    assert counts[form["inverse_dynamics"]] == m["instructions"]["inverse_dynamics"] == min(
        v for k, v in counts.items() if k.startswith("newton_euler"))
    assert counts.get("lagrangian_estimate", counts.get("lagrangian_lower_bound")) > m["instructions"]["inverse_dynamics"]
    if name == "puma560":
        assert m["instructions"]["inverse_dynamics"] <= 700
    assert {"kinematics", "coriolis", "grouping", "checks", "python_module", "equations"} <= set(m["stage_seconds"])
    print(f"{name}: inverse dynamics {form['inverse_dynamics']}, counts {counts}; stages {m['stage_seconds']}")


@pytest.mark.slow
@needs_derivation
def test_puma560_embedded_c_builds_to_the_c_standard_checks(tmp_path):
    """The Puma 560's embedded C, as its derivation wrote it, compiles with the embedded-C tests' flags
    (c_writer.TEST_CFLAGS: C99, -Wall -Wextra -Werror -pedantic ...), its self-test passes against the
    Python values, and its header gives each Function's CasADi instruction count (the Newton-Euler
    inverse dynamics among them)."""
    import shutil
    import subprocess

    from scara_sym.derive import c_writer

    cc = next((c for c in ("gcc", "cc", "clang") if shutil.which(c)), None)
    if cc is None:
        pytest.skip("no C compiler on PATH")
    robot, _, _ = _derived("puma560")
    for f in ("puma560_embedded.c", "puma560_embedded.h", "puma560_selftest.c", "puma560_test_vectors.h"):
        shutil.copy(robot.folder / f, tmp_path / f)
    cmd = [cc, *c_writer.TEST_CFLAGS, "puma560_selftest.c", "puma560_embedded.c", "-o", "selftest", "-lm"]
    p = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and not p.stderr.strip(), p.stderr
    run = subprocess.run([str(tmp_path / "selftest")], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0 and run.stdout.rstrip().endswith("PASS"), run.stdout
    header = (tmp_path / "puma560_embedded.h").read_text()
    n_id = robot.manifest["instructions"]["inverse_dynamics"]
    assert f"{n_id} CasADi instructions" in header and n_id <= 700
