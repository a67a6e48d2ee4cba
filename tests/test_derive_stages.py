"""The derivation's stages on their own, against results written by hand: derive/kinematics.py
(frames of a planar 2R arm, the Jacobian against sympy's derivative of the pose), derive/dynamics.py
(M, C qd, G and F of the planar 2R arm against the textbook) and derive/inverse_kinematics.py
(the SCARA's closed form through its own forward kinematics). sympy only, no generated code."""
from __future__ import annotations

import math
import random
from pathlib import Path

import pytest
import sympy as sp

import scara_sym
from scara_sym.derive.dynamics import StepNeg, StepPos, derive_dynamics
from scara_sym.derive.inverse_kinematics import derive_scara_ik
from scara_sym.derive.kinematics import derive_kinematics, make_symbols
from scara_sym.spec import read_robot

ROBOTS = Path(__file__).parent / "robots"
SHIPPED = Path(scara_sym.__file__).parent / "robots"


def stage1(path: Path):
    spec = read_robot(path)
    sym = make_symbols(spec)
    return spec, sym, derive_kinematics(spec, sym)


@pytest.fixture(scope="module")
def planar():
    spec, sym, kin = stage1(ROBOTS / "planar2r.toml")
    return spec, sym, kin, derive_dynamics(kin)


def numbers(expr, values: dict) -> complex:
    return complex(sp.N(sp.sympify(expr).xreplace(values)))


def assert_same(got, want, symbols, consts, trials: int = 5, seed: int = 0, tol: float = 1e-10):
    """got == want (sympy matrices or expressions) at random values of `symbols`, lengths at their values."""
    got, want = sp.Matrix([got]) if not hasattr(got, "shape") else got, sp.Matrix([want]) if not hasattr(want, "shape") else want
    assert got.shape == want.shape
    rng = random.Random(seed)
    for _ in range(trials):
        vals = {s: sp.Float(rng.uniform(-1.5, 1.5)) for s in symbols}
        vals.update({s: sp.Float(v) for s, v in consts.items()})
        for g, w in zip(got, want):
            x, y = numbers(g, vals), numbers(w, vals)
            assert abs(x - y) <= tol * (1 + abs(y)), (g, w, x, y)


def Rz(t):
    return sp.Matrix([[sp.cos(t), -sp.sin(t), 0, 0], [sp.sin(t), sp.cos(t), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def Tx(x):
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


# -- stage 1: kinematics ----------------------------------------------------------------------------


def test_planar_frames_and_tool_pose_are_the_hand_written_products(planar):
    spec, sym, kin, _ = planar
    q1, q2 = sym.q
    a1 = sp.Symbol("a1", real=True)  # joint 2's row carries a_1 (modified D-H)
    assert sym.consts == {a1: 0.4}
    assert kin.frames[0] == sp.eye(4)
    assert sp.simplify(kin.frames[1] - Rz(q1)) == sp.zeros(4)
    assert sp.simplify(kin.frames[2] - Rz(q1) * Tx(a1) * Rz(q2)) == sp.zeros(4)
    assert sp.simplify(kin.tool_pose - Rz(q1) * Tx(a1) * Rz(q2) * Tx(sp.Rational(3, 10))) == sp.zeros(4)
    # the textbook position: (a1 c1 + l2 c12, a1 s1 + l2 s12)
    p = kin.tool_pose[:3, 3]
    want = sp.Matrix([a1 * sp.cos(q1) + sp.Rational(3, 10) * sp.cos(q1 + q2),
                      a1 * sp.sin(q1) + sp.Rational(3, 10) * sp.sin(q1 + q2), 0])
    assert sp.simplify(p - want) == sp.zeros(3, 1)


def geometric_jacobian_by_differentiation(kin):
    """[dp/dq; vee(dR/dq_j R^T)] of the tool pose: the Jacobian's definition, with sympy's diff."""
    T = kin.tool_pose
    R, p = T[:3, :3], T[:3, 3]
    cols = []
    for qj in kin.sym.q:
        W = R.diff(qj) * R.T  # skew-symmetric: [omega]x
        cols.append(sp.Matrix([*p.diff(qj), W[2, 1], W[0, 2], W[1, 0]]))
    return sp.Matrix.hstack(*cols)


@pytest.mark.parametrize("path", [ROBOTS / "planar2r.toml", ROBOTS / "rp_arm.toml", ROBOTS / "twisted_arm.toml",
                                  ROBOTS / "prrr_standard.toml", SHIPPED / "scara_tutorial.toml"],
                         ids=lambda p: p.stem)
def test_jacobian_is_the_derivative_of_the_pose(path):
    spec, sym, kin = stage1(path)
    assert kin.jacobian.shape == (6, spec.n)
    assert_same(kin.jacobian, geometric_jacobian_by_differentiation(kin), sym.q, sym.consts)


# -- stage 2: dynamics ------------------------------------------------------------------------------


def textbook_planar_2r(sym):
    """M, C qd, G, F of a planar 2R arm (Spong, Hutchinson & Vidyasagar 7.4.2) with the centre of
    mass of link i at (rx_i, ry_i, rz_i) in its own frame, inertia Izz_i about it, rotors G_i^2 Jm_i."""
    q1, q2 = sym.q
    qd1, qd2 = sym.qd
    a1 = sp.Symbol("a1", real=True)
    L = lambda i, k: sym.link(i, k)  # noqa: E731
    m1, m2 = L(0, "m"), L(1, "m")
    rx2, ry2 = L(1, "rx"), L(1, "ry")
    c2 = rx2 * sp.cos(q2) - ry2 * sp.sin(q2)  # a1 . (c.o.m. of link 2) / a1, along link 1
    s2 = rx2 * sp.sin(q2) + ry2 * sp.cos(q2)
    r1sq = L(0, "rx") ** 2 + L(0, "ry") ** 2
    r2sq = rx2**2 + ry2**2
    M11 = L(0, "Izz") + m1 * r1sq + L(1, "Izz") + m2 * (a1**2 + r2sq + 2 * a1 * c2) + L(0, "G") ** 2 * L(0, "Jm")
    M12 = L(1, "Izz") + m2 * (r2sq + a1 * c2)
    M22 = L(1, "Izz") + m2 * r2sq + L(1, "G") ** 2 * L(1, "Jm")
    M = sp.Matrix([[M11, M12], [M12, M22]])
    h = m2 * a1 * s2
    Cqd = sp.Matrix([-h * (2 * qd1 * qd2 + qd2**2), h * qd1**2])
    # potential energy of the two centres of mass, V = -sum m_i g . p_ci; G = dV/dq
    g = sp.Matrix(sym.gravity)
    pc1 = (Rz(q1) * sp.Matrix([L(0, "rx"), L(0, "ry"), L(0, "rz"), 1]))[:3, 0]
    pc2 = (Rz(q1) * Tx(a1) * Rz(q2) * sp.Matrix([rx2, ry2, L(1, "rz"), 1]))[:3, 0]
    V = -m1 * (g.T * pc1)[0, 0] - m2 * (g.T * pc2)[0, 0]
    G = sp.Matrix([V.diff(q1), V.diff(q2)])
    F = sp.Matrix([L(i, "B") * L(i, "G") ** 2 * sym.qd[i] + sp.Abs(L(i, "G")) * (
        L(i, "Tc_pos") * StepPos(sym.qd[i]) + L(i, "Tc_neg") * StepNeg(sym.qd[i])) for i in range(2)])
    return M, Cqd, G, F, V


def test_planar_2r_dynamics_is_the_textbook(planar):
    spec, sym, kin, dyn = planar
    M, Cqd, G, F, V = textbook_planar_2r(sym)
    groups = dyn.groups.substitution()
    expand = lambda X: X.xreplace(groups)  # noqa: E731  the parameter groups k_j back in parameters
    state = [*sym.q, *sym.qd, *sym.params]
    assert_same(expand(dyn.M), M, state, sym.consts)
    assert_same(expand(dyn.C) * sp.Matrix(sym.qd), Cqd, state, sym.consts, seed=1)
    assert_same(expand(dyn.G), G, state, sym.consts, seed=2)
    assert_same(expand(dyn.potential), V, state, sym.consts, seed=3)
    assert_same(expand(dyn.kinetic), (sp.Matrix(sym.qd).T * M * sp.Matrix(sym.qd))[0, 0] / 2, state, sym.consts, seed=4)
    assert sp.simplify(dyn.F - F) == sp.zeros(2, 1)
    tau = M * sp.Matrix(sym.qdd) + Cqd + G
    assert_same(expand(dyn.tau - dyn.F), tau, [*state, *sym.qdd], sym.consts, seed=5)
    # M never depends on q1 (any serial arm), and the planar arm's only on q2 through cos and sin
    assert sym.q[0] not in dyn.M.free_symbols


# -- stage 3: the SCARA's closed-form IK ------------------------------------------------------------


def test_scara_closed_form_returns_through_its_own_forward_kinematics():
    spec, sym, kin = stage1(SHIPPED / "scara_tutorial.toml")
    ik = derive_scara_ik(kin)
    assert ik is not None and ik.order == spec.joint_types
    T = kin.tool_pose
    consts = {s: sp.Float(v) for s, v in sym.consts.items()}
    f_pose = sp.lambdify(sym.q, T.xreplace(consts).tolist(), "math")
    f_sol = [sp.lambdify(ik.pose, list(sol.xreplace(consts)), "math") for sol in ik.solutions]
    rng = random.Random(7)
    for _ in range(10):
        q = [rng.uniform(-2.0, 2.0), rng.uniform(0.3, 2.5), rng.uniform(*spec.joints[2].qlim), rng.uniform(-3, 3)]
        P = f_pose(*q)
        pose = (P[0][3], P[1][3], P[2][3], math.atan2(P[1][0], P[0][0]))
        back = [f_pose(*[float(x) for x in f(*pose)]) for f in f_sol]  # both elbow branches
        for B in back:
            for r in range(3):
                for c in range(4):
                    assert abs(B[r][c] - P[r][c]) < 1e-9, (q, r, c)
    # outside the family: none
    assert derive_scara_ik(stage1(ROBOTS / "planar2r.toml")[2]) is None


def test_stages_are_timed_and_the_checks_are_exact():
    """derive() times each stage (wall and CPU seconds, in order) and says how it checked: the
    tutorial's SCARA has exact numbers only, so the identities are checked modulo a prime."""
    from scara_sym.derive.pipeline import check_derivation, derive

    seen = []
    d = derive(read_robot(SHIPPED / "scara_tutorial.toml"), progress=seen.append)
    assert list(d.stages)[:3] == ["kinematics", "newton_euler", "mass_matrix"] and "checks" in d.stages
    assert set(d.stages) == set(d.stages_cpu) and all(v >= 0 for v in d.stages.values())
    assert any("checks passed (exact, modulo 2^61 - 1" in msg for msg in seen)
    assert all(msg.endswith(" s)") for msg in seen[1:])  # every stage's message ends with its times
    assert check_derivation(d).startswith("exact")
