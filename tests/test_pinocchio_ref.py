"""Checks of the Pinocchio reference (tests/pinocchio_ref.py) against plain numpy, sharing no code.

The numpy model here composes the D-H link transforms written straight from docs/conventions.md, takes
derivatives by complex-step differentiation (exact to rounding: f'(q) = Im f(q + ih) / h, h = 1e-30)
and by central differences, and builds the Lagrangian mass matrix
``M = sum_i m_i Jv_i^T Jv_i + Jw_i^T R_i I_i R_i^T Jw_i + diag(G^2 Jm)`` from per-link CoM
Jacobians.  Coriolis (Christoffel symbols from central differences of that M), gravity (complex
step of V = -sum m g . c), energies and both dynamics directions follow from it.  If
PinocchioRef agrees with this, its D-H placements, inertia order, gravity, armature and friction
handling are right, and it can serve as the reference for the runtime.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from pinocchio_ref import PinocchioRef
from scara_sym.derive.robot_file import read_robot

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
ROBOT_FILES = {
    "scara_tutorial": REPO / "scara_sym" / "robots" / "scara_tutorial.toml",
    "prrr_standard": HERE / "robots" / "prrr_standard.toml",
    "twisted_arm": HERE / "robots" / "twisted_arm.toml",
}


def _specs():
    """The three robot files, plus the two test robots read in the other D-H convention."""
    specs = {name: read_robot(path) for name, path in ROBOT_FILES.items()}
    specs["prrr_as_modified"] = dataclasses.replace(specs["prrr_standard"], convention="modified")
    specs["twisted_as_standard"] = dataclasses.replace(specs["twisted_arm"], convention="standard")
    return specs


SPECS = _specs()
N_STATES = 12
H_CS = 1e-30  # complex-step size


# ---------------------------------------------------------------------------------------------
# the independent numpy model (complex-safe: every function works for complex q)

def _rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]], dtype=complex)


def _rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=complex)


def _trans(x, y, z):
    T = np.eye(4, dtype=complex)
    T[:3, 3] = (x, y, z)
    return T


def np_link_transform(spec, i, qi):
    """T_{i-1,i} of joint i (0-based index) at joint value qi, straight from docs/conventions.md."""
    jt = spec.joints[i]
    if jt.type == "revolute":
        theta, d = qi + jt.offset, jt.d
    else:
        theta, d = jt.theta, qi + jt.offset
    if spec.convention == "modified":
        return _rot_x(jt.alpha) @ _trans(jt.a, 0, 0) @ _rot_z(theta) @ _trans(0, 0, d)
    return _rot_z(theta) @ _trans(0, 0, d) @ _trans(jt.a, 0, 0) @ _rot_x(jt.alpha)


def np_frames(spec, q):
    """World poses of D-H frames 0..n, (n+1, 4, 4); frame 0 = base."""
    T = np.asarray(spec.base, dtype=complex)
    out = [T]
    for i in range(spec.n):
        T = T @ np_link_transform(spec, i, q[i])
        out.append(T)
    return np.array(out)


def np_fk(spec, q):
    return np_frames(spec, q)[-1] @ np.asarray(spec.tool, dtype=complex)


def np_com(spec, q):
    """World positions of the n centres of mass, (n, 3)."""
    F = np_frames(spec, q)
    return np.array([F[i + 1] @ np.r_[spec.joints[i].com, 1.0] for i in range(spec.n)])[:, :3]


def complex_step(f, q):
    """df/dq by complex step: array of shape f(q).shape + (n,)."""
    q = np.asarray(q, dtype=float)
    cols = []
    for k in range(q.size):
        dq = np.zeros(q.size, dtype=complex)
        dq[k] = 1j * H_CS
        cols.append(np.imag(f(q + dq)) / H_CS)
    return np.stack(cols, axis=-1)


def central_diff(f, q, h=1e-6):
    """df/dq by central differences: shape f(q).shape + (n,)."""
    q = np.asarray(q, dtype=float)
    cols = []
    for k in range(q.size):
        e = np.zeros(q.size)
        e[k] = h
        cols.append((np.real(f(q + e)) - np.real(f(q - e))) / (2 * h))
    return np.stack(cols, axis=-1)


def _vee(S):
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def geometric_jacobian(pose_fn, q, diff=complex_step):
    """[v; omega] Jacobian of the pose returned by pose_fn(q) (4x4), from its derivatives."""
    T = np.real(pose_fn(np.asarray(q, dtype=complex)))
    dT = diff(pose_fn, q)  # (4, 4, n)
    Jv = dT[:3, 3, :]
    Jw = np.stack([_vee(dT[:3, :3, k] @ T[:3, :3].T) for k in range(len(q))], axis=1)
    return np.vstack([Jv, Jw])


def axis_jacobian(spec, q):
    """The textbook Jacobian from joint axes: [z x (p - o); z] revolute, [z; 0] prismatic.

    The axis of joint i is z_i (modified) or z_{i-1} (standard), through that frame's origin.
    """
    F = np.real(np_frames(spec, q))
    p = np.real(np_fk(spec, q))[:3, 3]
    J = np.zeros((6, spec.n))
    for i, jt in enumerate(spec.joints):
        Fa = F[i + 1] if spec.convention == "modified" else F[i]
        z, o = Fa[:3, 2], Fa[:3, 3]
        J[:, i] = np.r_[np.cross(z, p - o), z] if jt.type == "revolute" else np.r_[z, 0, 0, 0]
    return J


def np_mass_matrix(spec, q):
    """Lagrangian M from per-link CoM Jacobians (complex step) plus diag(G^2 Jm)."""
    q = np.asarray(q, dtype=float)
    F = np.real(np_frames(spec, q))
    dF = complex_step(lambda x: np_frames(spec, x), q)  # (n+1, 4, 4, n)
    M = np.zeros((spec.n, spec.n))
    for i, jt in enumerate(spec.joints):
        R = F[i + 1][:3, :3]
        r = np.asarray(jt.com)
        Jv = dF[i + 1][:3, :3, :].transpose(2, 0, 1) @ r + dF[i + 1][:3, 3, :].T  # (n, 3)
        Jv = Jv.T
        Jw = np.stack([_vee(dF[i + 1][:3, :3, k] @ R.T) for k in range(spec.n)], axis=1)
        Ixx, Iyy, Izz, Ixy, Iyz, Ixz = jt.inertia
        I = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
        M += jt.mass * Jv.T @ Jv + Jw.T @ R @ I @ R.T @ Jw
    M += np.diag([jt.motor.G ** 2 * jt.motor.Jm for jt in spec.joints])
    return M


def np_potential(spec, q):
    """V = -sum m_i g . c_i (complex-safe); zero level through the world origin."""
    c = np_com(spec, q)
    m = np.array([jt.mass for jt in spec.joints])
    return -np.sum(m * (c @ np.asarray(spec.gravity)))


def np_gravity(spec, q):
    return complex_step(lambda x: np.array([np_potential(spec, x)]), q)[0]


def np_coriolis(spec, q, qd, h=1e-5):
    """Christoffel C(q, qd): C_ij = sum_k 0.5 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k."""
    dM = central_diff(lambda x: np_mass_matrix(spec, x), q, h=h)  # dM[i, j, k] = dM_ij / dq_k
    Gam = 0.5 * (dM + dM.transpose(0, 2, 1) - dM.transpose(2, 1, 0))  # Gam[i,j,k]
    return Gam @ qd


def np_friction(spec, qd):
    out = np.zeros(spec.n)
    for i, jt in enumerate(spec.joints):
        m = jt.motor
        tc = m.Tc[0] if qd[i] > 0 else (m.Tc[1] if qd[i] < 0 else 0.0)
        out[i] = m.B * m.G ** 2 * qd[i] + abs(m.G) * tc
    return out


# ---------------------------------------------------------------------------------------------
# fixtures

def _states(spec, seed=1234, N=N_STATES):
    rng = np.random.default_rng(seed)
    lo = np.array([jt.qlim[0] for jt in spec.joints])
    hi = np.array([jt.qlim[1] for jt in spec.joints])
    Q = lo + (hi - lo) * rng.random((N, spec.n))
    return Q, rng.standard_normal((N, spec.n)), rng.standard_normal((N, spec.n))


@pytest.fixture(scope="module", params=sorted(SPECS))
def case(request):
    spec = SPECS[request.param]
    return spec, PinocchioRef(spec), _states(spec)


def _close(actual, desired, tol):
    scale = max(1.0, float(np.max(np.abs(desired))))
    np.testing.assert_allclose(actual, desired, rtol=tol, atol=tol * scale)


# ---------------------------------------------------------------------------------------------
# kinematics

def test_frames_and_fk_match_numpy_dh(case):
    spec, ref, (Q, _, _) = case
    for q in Q:
        F = ref.frames(q)
        assert F.shape == (spec.n + 1, 4, 4)
        _close(F, np.real(np_frames(spec, q)), 1e-13)
        _close(ref.fk(q), np.real(np_fk(spec, q)), 1e-13)
        _close(ref.fk(q), F[-1] @ np.asarray(spec.tool), 1e-13)


def test_jacobian_matches_differentiated_fk(case):
    spec, ref, (Q, _, _) = case
    fk = lambda x: np_fk(spec, x)  # noqa: E731
    for q in Q:
        J = ref.jacobian(q)
        assert J.shape == (6, spec.n)
        _close(J, geometric_jacobian(fk, q, complex_step), 1e-12)
        _close(J, geometric_jacobian(fk, q, central_diff), 1e-8)
        _close(J, axis_jacobian(spec, q), 1e-12)


# ---------------------------------------------------------------------------------------------
# dynamics

def test_mass_matrix_matches_lagrangian(case):
    spec, ref, (Q, _, _) = case
    for q in Q:
        M = ref.mass_matrix(q)
        np.testing.assert_array_equal(M, M.T)
        _close(M, np_mass_matrix(spec, q), 1e-12)
        assert np.all(np.linalg.eigvalsh(M) > 0)


def test_gravity_and_potential_match_numpy(case):
    spec, ref, (Q, _, _) = case
    for q in Q:
        _close(ref.gravity_torque(q), np_gravity(spec, q), 1e-12)
        # same zero level as pin.computePotentialEnergy: the plane through the world origin
        _close(ref.potential_energy(q), np.real(np_potential(spec, q)), 1e-12)


def test_coriolis_matches_christoffel(case):
    spec, ref, (Q, QD, _) = case
    for q, qd in zip(Q[:4], QD[:4]):
        C = ref.coriolis_matrix(q, qd)
        C_np = np_coriolis(spec, q, qd)
        _close(C, C_np, 1e-7)  # central differences of M: about 1e-9 accurate
        _close(C @ qd, ref.coriolis_times_qd(q, qd), 1e-12)
        # for chains of 1-dof joints Pinocchio's own C is the Christoffel one as well
        _close(C, pin.computeCoriolisMatrix(ref.model, ref.data, q, qd), 1e-12)
        # dM/dt - 2C is skew-symmetric
        Mdot = central_diff(lambda x: np_mass_matrix(spec, x), q, h=1e-5) @ qd
        S = Mdot - 2 * C
        _close(S + S.T, np.zeros_like(S), 1e-7)


def test_kinetic_energy_matches_quadratic_form(case):
    spec, ref, (Q, QD, _) = case
    for q, qd in zip(Q, QD):
        _close(ref.kinetic_energy(q, qd), 0.5 * qd @ np_mass_matrix(spec, q) @ qd, 1e-12)


def test_friction_formula(case):
    spec, ref, (_, QD, _) = case
    for qd in np.vstack([QD, np.zeros(spec.n)]):
        _close(ref.friction_torque(qd), np_friction(spec, qd), 1e-14)
    assert np.all(ref.friction_torque(np.zeros(spec.n)) == 0.0)


def test_inverse_and_forward_dynamics_match_numpy(case):
    spec, ref, (Q, QD, QDD) = case
    for q, qd, qdd in zip(Q[:4], QD[:4], QDD[:4]):
        M = np_mass_matrix(spec, q)
        h = np_coriolis(spec, q, qd) @ qd + np_gravity(spec, q) + np_friction(spec, qd)
        tau = ref.inverse_dynamics(q, qd, qdd)
        _close(tau, M @ qdd + h, 1e-8)
        _close(tau, ref.mass_matrix(q) @ qdd + ref.coriolis_times_qd(q, qd) + ref.gravity_torque(q)
               + ref.friction_torque(qd), 1e-12)
        _close(ref.forward_dynamics(q, qd, tau), qdd, 1e-10)
        _close(ref.forward_dynamics(q, qd, tau), np.linalg.solve(M, tau - h), 1e-7)


def test_without_motors_is_rigid_body_only(case):
    spec, _, (Q, QD, QDD) = case
    bare = PinocchioRef(spec.without_motors())
    assert np.all(bare.armature == 0.0)
    for q, qd, qdd in zip(Q[:4], QD[:4], QDD[:4]):
        M = bare.mass_matrix(q)
        _close(M, np_mass_matrix(spec.without_motors(), q), 1e-12)
        assert np.all(bare.friction_torque(qd) == 0.0)
        _close(bare.inverse_dynamics(q, qd, qdd),
               M @ qdd + bare.coriolis_times_qd(q, qd) + bare.gravity_torque(q), 1e-12)
        _close(bare.kinetic_energy(q, qd), 0.5 * qd @ M @ qd, 1e-12)


# ---------------------------------------------------------------------------------------------
# what Pinocchio itself does with armature (pins down the behaviour PinocchioRef relies on)

def test_pinocchio_armature_semantics():
    """pin >= 3 (4.1 here): rnea, crba, aba and computeKineticEnergy include model.armature;
    nonLinearEffects and computeGeneralizedGravity do not depend on it."""
    spec = SPECS["twisted_arm"]
    ref = PinocchioRef(spec)
    assert np.all(ref.armature > 0)
    with_arm = ref.model
    bare = pin.Model(with_arm)
    bare.armature = np.zeros(spec.n)
    da, db = with_arm.createData(), bare.createData()
    (q,), (qd,), (qdd,) = _states(spec, N=1)
    A = np.diag(ref.armature)
    tau_a = pin.rnea(with_arm, da, q, qd, qdd)
    np.testing.assert_allclose(tau_a, pin.rnea(bare, db, q, qd, qdd) + A @ qdd, rtol=1e-13, atol=1e-13)
    Ma = np.triu(pin.crba(with_arm, da, q))
    Mb = np.triu(pin.crba(bare, db, q))
    np.testing.assert_allclose(Ma - Mb, A, rtol=0, atol=1e-13)
    np.testing.assert_allclose(pin.aba(with_arm, da, q, qd, tau_a), qdd, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(pin.nonLinearEffects(with_arm, da, q, qd), pin.nonLinearEffects(bare, db, q, qd),
                               rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(pin.computeGeneralizedGravity(with_arm, da, q),
                               pin.computeGeneralizedGravity(bare, db, q), rtol=1e-14, atol=1e-14)
    ke_a = pin.computeKineticEnergy(with_arm, da, q, qd)
    ke_b = pin.computeKineticEnergy(bare, db, q, qd)
    np.testing.assert_allclose(ke_a - ke_b, 0.5 * qd @ A @ qd, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(ref.kinetic_energy(q, qd), ke_a, rtol=1e-13)


def test_potential_energy_zero_level():
    """pin.computePotentialEnergy is -sum m g . c with c in world coordinates: shifting the base
    by dz along g changes V by exactly total_mass * |g| * dz (zero level fixed in the world)."""
    spec = SPECS["scara_tutorial"]
    shifted = dataclasses.replace(spec, base=((1.0, 0, 0, 0), (0, 1.0, 0, 0), (0, 0, 1.0, 0.7), (0, 0, 0, 1.0)))
    q = _states(spec, N=1)[0][0]
    mtot = sum(jt.mass for jt in spec.joints)
    dV = PinocchioRef(shifted).potential_energy(q) - PinocchioRef(spec).potential_energy(q)
    np.testing.assert_allclose(dV, mtot * 9.81 * 0.7, rtol=1e-13)


def test_rejects_bad_shapes():
    ref = PinocchioRef(SPECS["scara_tutorial"])
    with pytest.raises(ValueError):
        ref.fk(np.zeros(3))
    with pytest.raises(ValueError):
        ref.mass_matrix(np.full(4, np.nan))
