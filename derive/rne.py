"""Inverse dynamics by the recursive Newton-Euler algorithm, as a symbolic straight-line program.

Stage 2b of the derivation. The Lagrangian closed form of tau = M qdd + C qd + G + F
(derive/dynamics.py) is one polynomial per joint: small for the tutorial's SCARA, but at six
joints it swells (the Puma 560: 1895 CasADi instructions). The recursive Newton-Euler algorithm
computes the same torque through the chain's velocities, accelerations and forces, link by link,
which costs O(n) instead of a polynomial with O(n^4) terms.

The program walks the elementary factors of each D-H step (derive/kinematics.py,
`Kinematics.steps`: Rx(alpha), Tx(a), Rz(theta), Tz(d) in the convention's order) instead of whole
link transforms, so a twist of +-pi/2 is a permutation with signs, a joint rotation four products,
a translation along one axis a few products: every vector is carried in the coordinates of the
frame just passed.

  forward, base to tip (frame 0: omega = 0, omega' = 0, a = -g in frame-0 coordinates):
    rotation R (child = parent R):      omega <- R^T omega,  omega' <- R^T omega',  a <- R^T a
      the joint's Rz(q_i + offset):     then omega' += omega x (qd_i z) + qdd_i z,  omega += qd_i z
    translation p (in the parent's axes): a <- a + omega' x p + omega x (omega x p)
      the joint's Tz(q_i + offset):     then a += 2 omega x (qd_i z) + qdd_i z
  link i, in its frame i (h = m r the first moment, I_o = I_c + m (r.r E - r r^T) about the origin):
    f_i = m a + omega' x h + omega x (omega x h),   n_i = I_o omega' + omega x (I_o omega) + h x a
  backward, tip to base, the wrench of links i..n at each factor's child side:
    f <- R f,  n <- R n  (rotation),   n <- n + p x f  (translation)
    tau_i = n . z at the child side of joint i's Rz (revolute), f . z at its Tz (prismatic)
  tau_i += G_i^2 Jm_i qdd_i + F_i(qd_i)   (the rotor and friction terms of docs/conventions.md)

Every intermediate that is not a number, a symbol or a number times a symbol is named (rne0,
rne1, ...): the program is a list of small assignments, linear in size, with parameters as
symbols (so the parametric Function takes new masses); zeros of the robot file (a centre of mass
on an axis, products of inertia) fold away when the numbers come in.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .kinematics import Kinematics, rot_x, rot_y, rot_z

#: prefix of the program's intermediate symbols
PREFIX = "rne"


@dataclass
class Program:
    """A straight-line program: `assignments` (symbol, expression) in order, each using only the
    inputs, the parameters and earlier symbols; `outputs` the results (an n x 1 matrix: tau)."""

    assignments: list[tuple[sp.Symbol, sp.Expr]]
    outputs: sp.Matrix


class _Recorder:
    def __init__(self):
        self.assignments: list[tuple[sp.Symbol, sp.Expr]] = []

    def let(self, e: sp.Expr) -> sp.Expr:
        """e itself when trivial (a number, a symbol, a number times a symbol), else a new symbol for it."""
        e = sp.expand(e)
        if e.is_Number or e.is_Symbol:
            return e
        if e.is_Mul and len(e.args) == 2 and e.args[0].is_Number and e.args[1].is_Symbol:
            return e
        s = sp.Symbol(f"{PREFIX}{len(self.assignments)}", real=True)
        self.assignments.append((s, e))
        return s

    def vec(self, v) -> list:
        return [self.let(x) for x in v]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _add(*vs):
    return [sp.Add(*xs) for xs in zip(*vs)]


_ROTATIONS = {"Rx": rot_x, "Ry": rot_y, "Rz": rot_z}


def _rotation(kind: str, val) -> sp.Matrix:
    return _ROTATIONS[kind](val)[:3, :3]


def _apply(R: sp.Matrix, v) -> list:
    return [sp.Add(*[R[r, c] * v[c] for c in range(3)]) for r in range(3)]


def _apply_t(R: sp.Matrix, v) -> list:
    return [sp.Add(*[R[c, r] * v[c] for c in range(3)]) for r in range(3)]


def _offset(kind: str, val) -> list:
    return _along(kind, val)


def _along(kind: str, val) -> list:
    """val along the factor's coordinate axis ("Tx", "Ry", ...: its last letter)."""
    v = [sp.Integer(0)] * 3
    v[_AXES.index(kind[1])] = val
    return v


_AXES = "xyz"


def _inertia(sym, i):
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (sym.link(i, k) for k in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"))
    return sp.Matrix([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])


def _wrench_origin(rec, sym, i, w, wd, a):
    """Link i's wrench about its frame's origin from the first moment h = m r and the inertia about the
    origin I_o: f = m a + w' x h + w x (w x h), n = I_o w' + w x (I_o w) + h x a."""
    m = sym.link(i, "m")
    r = [sym.link(i, k) for k in ("rx", "ry", "rz")]
    h = rec.vec([m * x for x in r])
    rr = sp.Matrix(r)
    Io = _inertia(sym, i) + m * ((rr.T * rr)[0, 0] * sp.eye(3) - rr * rr.T)
    Io = sp.Matrix(3, 3, lambda u, v: rec.let(Io[min(u, v), max(u, v)]))
    f = rec.vec(_add([m * x for x in a], _cross(wd, h), _cross(w, _cross(w, h))))
    n = rec.vec(_add(_apply(Io, wd), _cross(w, _apply(Io, w)), _cross(h, a)))
    return f, n


def _wrench_com(rec, sym, i, w, wd, a):
    """Link i's wrench about its frame's origin through its centre of mass r:
    a_c = a + w' x r + w x (w x r), f = m a_c, n = I_c w' + w x (I_c w) + r x f."""
    m = sym.link(i, "m")
    r = [sym.link(i, k) for k in ("rx", "ry", "rz")]
    Ic = _inertia(sym, i)
    ac = rec.vec(_add(a, _cross(wd, r), _cross(w, rec.vec(_cross(w, r)))))
    f = rec.vec([m * x for x in ac])
    n = rec.vec(_add(_apply(Ic, wd), _cross(w, rec.vec(_apply(Ic, w))), _cross(r, f)))
    return f, n


#: the ways a link's own wrench is written (`derive_rne(form=...)`): through its centre of mass, or
#: through its first moment and its inertia about the frame's origin; which is smaller depends on the
#: robot's numbers (zeros fold away), so the derivation counts both
FORMS = ("com", "origin")


def derive_rne(kin: Kinematics, friction: sp.Matrix, form: str = "com") -> Program:
    """The recursive Newton-Euler program of tau(q, qd, qdd) for `kin`'s robot (module docstring):
    rigid-body torque plus the rotor term G^2 Jm qdd and `friction` (the F of derive/dynamics.py).
    form: "com" (each link's wrench through its centre of mass: a_c, f = m a_c, n = I_c w' + w x I_c w
    + r x f) or "origin" (through h = m r and I_o, no a_c)."""
    if form not in FORMS:
        raise ValueError(f"derive_rne: form {form!r}, expected one of {FORMS}")
    sym, n = kin.sym, kin.sym.n
    rec = _Recorder()
    tau = _recursion(rec, kin, form, sym.qd, sym.qdd, gravity=True)
    out = []
    for i in range(n):
        rotor = sym.link(i, "G") ** 2 * sym.link(i, "Jm") * sym.qdd[i]
        out.append(rec.let(tau[i] + rotor) + sp.expand(friction[i]))  # expanded: |G| Tc folds into one number
    return Program(assignments=rec.assignments, outputs=sp.Matrix(out))


def derive_mass_program(kin: Kinematics, form: str = "com") -> Program:
    """M(q) by the same recursion: column j is the torque of qdd = e_j at rest without gravity (the
    composite-rigid-body idea: only links j..n move, so pass j costs O(n - j)), plus the rotor's
    G_j^2 Jm_j on the diagonal; the lower triangle is computed and mirrored (M exactly symmetric)."""
    sym, n = kin.sym, kin.sym.n
    rec = _Recorder()
    M = [[None] * n for _ in range(n)]
    zero = [sp.Integer(0)] * n
    for j in range(n):
        unit = [sp.Integer(1 if k == j else 0) for k in range(n)]
        col = _recursion(rec, kin, form, zero, unit, gravity=False, first=j)
        for i in range(j, n):
            e = col[i] + (sym.link(j, "G") ** 2 * sym.link(j, "Jm") if i == j else 0)
            M[i][j] = M[j][i] = rec.let(e)
    return Program(assignments=rec.assignments, outputs=sp.Matrix(M))


def _recursion(rec, kin: Kinematics, form: str, qd, qdd, gravity: bool, first: int = 0) -> list:
    """The rigid-body joint torques of the Newton-Euler recursion for joint rates `qd` and accelerations
    `qdd` (symbols or numbers), with gravity or without; joints before `first` are not needed."""
    sym, n = kin.sym, kin.sym.n
    joint_of = lambda val: _joint_of(sym, val)  # noqa: E731

    # forward: motion of each frame, in its own coordinates
    Rb = kin.base[:3, :3]
    g = sp.Matrix(sym.gravity)
    w = [sp.Integer(0)] * 3
    wd = [sp.Integer(0)] * 3
    a = rec.vec(_apply_t(Rb, [-x for x in g])) if gravity else [sp.Integer(0)] * 3
    link_state = []
    for i in range(n):
        for kind, val in kin.steps[i]:
            j = joint_of(val)
            if j is not None:  # the joint's own factor: its rate and acceleration along the factor's axis
                sign = sp.diff(val, sym.q[j])  # +-1 (a general frame may turn the other way)
                rate, acc = _along(kind, sign * qd[j]), _along(kind, sign * qdd[j])
            if kind[0] == "R":
                R = _rotation(kind, val)
                w, wd, a = rec.vec(_apply_t(R, w)), rec.vec(_apply_t(R, wd)), rec.vec(_apply_t(R, a))
                if j is not None:
                    wd = rec.vec(_add(wd, _cross(w, rate), acc))
                    w = rec.vec(_add(w, rate))
            else:
                p = _offset(kind, val)
                wp = _cross(w, p)
                a = rec.vec(_add(a, _cross(wd, p), _cross(w, wp)))
                if j is not None:
                    a = rec.vec(_add(a, [2 * x for x in _cross(w, rate)], acc))
        link_state.append((w, wd, a))

    # each link's own wrench about its frame's origin
    own = []
    for i, (w, wd, a) in enumerate(link_state):
        own.append((_wrench_com if form == "com" else _wrench_origin)(rec, sym, i, w, wd, a))
    return _backward(rec, kin, own, first)


def _joint_of(sym, val):
    """The joint whose variable a factor's value carries, or None (a constant factor)."""
    for i, qi in enumerate(sym.q):
        if sp.sympify(val).has(qi):
            return i
    return None


def _backward(rec, kin: Kinematics, own: list, first: int = 0) -> list:
    """The backward pass: the wrench of links i..n (own[i]: link i's (f, n) about its frame's origin),
    down to each joint's torque, for the joints from `first` on."""
    sym, spec, n = kin.sym, kin.spec, kin.sym.n
    joint_of = lambda val: _joint_of(sym, val)  # noqa: E731
    tau = [None] * n
    f, nn = [sp.Integer(0)] * 3, [sp.Integer(0)] * 3
    for i in reversed(range(first, n)):
        f = rec.vec(_add(f, own[i][0]))
        nn = rec.vec(_add(nn, own[i][1]))
        for kind, val in reversed(kin.steps[i]):
            j = joint_of(val)
            k = _AXES.index(kind[1])
            if kind[0] == "R":
                if j is not None and spec.joints[j].type == "revolute":
                    tau[j] = sp.diff(val, sym.q[j]) * nn[k]
                R = _rotation(kind, val)
                f, nn = rec.vec(_apply(R, f)), rec.vec(_apply(R, nn))
            else:
                if j is not None and spec.joints[j].type == "prismatic":
                    tau[j] = sp.diff(val, sym.q[j]) * f[k]
                p = _offset(kind, val)
                nn = rec.vec(_add(nn, _cross(p, f)))
    return tau


def derive_coriolis_program(kin: Kinematics, form: str = "com") -> Program:
    """The Christoffel matrix C(q, qd) of docs/conventions.md (C_kj = sum_i Gamma_kij qd_i, Gamma the
    Christoffel symbols of M) by the same recursion, column by column.

    With qdd = 0 and no gravity the recursion gives h(qd) = C qd, a quadratic form in qd:
    h_k(u) = sum_ij Gamma_kij u_i u_j, Gamma_kij symmetric in i, j. Its polarisation, the symmetric
    bilinear form B(u, v) = sum_ij Gamma_kij u_i v_j, is the recursion with every product of two
    velocity-linear quantities x(u) * y(u) replaced by (x(u) * y(v) + x(v) * y(u)) / 2 (`_bilinear`);
    column j of C is B(qd, e_j). So this is C itself, not another factorisation of C qd: dM/dt - 2C
    stays skew-symmetric (the derivation checks both against the Lagrangian C). Column j needs the
    links from j on forward (before it the unit rate e_j moves nothing) and the whole chain backward;
    the angular velocities of qd are computed once and shared by the columns."""
    if form not in FORMS:
        raise ValueError(f"derive_coriolis_program: form {form!r}, expected one of {FORMS}")
    sym, n = kin.sym, kin.sym.n
    rec = _Recorder()
    path = _velocity_path(rec, kin, sym.qd)
    columns = [_bilinear(rec, kin, form, path, j) for j in range(n)]
    return Program(assignments=rec.assignments,
                   outputs=sp.Matrix(n, n, lambda r, c: rec.let(columns[c][r])))


def _velocity_path(rec, kin: Kinematics, qd) -> dict:
    """The angular velocity of rates `qd` at each factor of the chain: (link, factor) -> (omega after
    the factor's rotation, before its joint's rate is added; omega after the factor)."""
    sym = kin.sym
    w = [sp.Integer(0)] * 3
    out = {}
    for i in range(sym.n):
        for idx, (kind, val) in enumerate(kin.steps[i]):
            j = _joint_of(sym, val)
            before = w
            if kind[0] == "R":
                w = before = rec.vec(_apply_t(_rotation(kind, val), w))
                if j is not None:
                    w = rec.vec(_add(w, _along(kind, sp.diff(val, sym.q[j]) * qd[j])))
            out[i, idx] = (before, w)
    return out


def _bilinear(rec, kin: Kinematics, form: str, path: dict, col: int) -> list:
    """B(qd, e_col) of `derive_coriolis_program`: column `col` of C. Velocity-linear quantities come in
    pairs (u: the rates qd, `path`; v: the unit rate of joint `col`), the quadratic ones (omega', a,
    the wrenches) as their symmetric bilinear forms; the backward pass is linear."""
    sym, n = kin.sym, kin.sym.n
    zero = [sp.Integer(0)] * 3

    # the v side is carried halved (h = omega(v) / 2, its unit rate 1/2): every (x(u) y(v) + x(v) y(u)) / 2
    # is then x(u) y(h) + h-side x times y(u), without the halves
    def dot(x, y):
        return sp.Add(*[s * t for s, t in zip(x, y)])

    def sym_ww(x, wu, h):  # (wu x (wv x x) + wv x (wu x x)) / 2 = h (wu.x) + wu (h.x) - 2 x (wu.h)
        pu, ph, uh = rec.let(dot(wu, x)), rec.let(dot(h, x)), rec.let(dot(wu, h))
        return [v * pu + u * ph - 2 * c * uh for u, v, c in zip(wu, h, x)]

    half = sp.Rational(1, 2)
    h, wd, a = zero, zero, zero
    own = [(zero, zero)] * n
    for i in range(col, n):
        for idx, (kind, val) in enumerate(kin.steps[i]):
            j = _joint_of(sym, val)
            wu_before, wu = path[i, idx]
            if j is not None:
                sign = sp.diff(val, sym.q[j])
                rate_u = _along(kind, sign * sym.qd[j])
                rate_h = _along(kind, sign * (half if j == col else 0))
            if kind[0] == "R":
                R = _rotation(kind, val)
                h, wd, a = rec.vec(_apply_t(R, h)), rec.vec(_apply_t(R, wd)), rec.vec(_apply_t(R, a))
                if j is not None:  # omega' += (wu x rate_v + wv x rate_u) / 2
                    wd = rec.vec(_add(wd, _cross(wu_before, rate_h), _cross(h, rate_u)))
                    h = rec.vec(_add(h, rate_h))
            else:
                p = _offset(kind, val)
                a = rec.vec(_add(a, _cross(wd, p), sym_ww(p, wu, h)))
                if j is not None:  # a += wu x rate_v + wv x rate_u
                    a = rec.vec(_add(a, [2 * x for x in _add(_cross(wu, rate_h), _cross(h, rate_u))]))
        wu = path[i, len(kin.steps[i]) - 1][1]
        m = sym.link(i, "m")
        r = [sym.link(i, k) for k in ("rx", "ry", "rz")]
        if form == "com":  # a_c = a + w' x r + w x (w x r), f = m a_c, n = I_c w' + w x I_c w + r x f
            Ic = _inertia(sym, i)
            ac = rec.vec(_add(a, _cross(wd, r), sym_ww(r, wu, h)))
            f = rec.vec([m * x for x in ac])
            nn = rec.vec(_add(_apply(Ic, wd), _cross(wu, rec.vec(_apply(Ic, h))), _cross(h, rec.vec(_apply(Ic, wu))),
                              _cross(r, f)))
        else:  # f = m a + w' x h + w x (w x h), n = I_o w' + w x (I_o w) + h x a (h here: the first moment)
            mr = rec.vec([m * x for x in r])
            rr = sp.Matrix(r)
            Io = _inertia(sym, i) + m * ((rr.T * rr)[0, 0] * sp.eye(3) - rr * rr.T)
            Io = sp.Matrix(3, 3, lambda u, v: rec.let(Io[min(u, v), max(u, v)]))
            f = rec.vec(_add([m * x for x in a], _cross(wd, mr), sym_ww(mr, wu, h)))
            nn = rec.vec(_add(_apply(Io, wd), _cross(wu, rec.vec(_apply(Io, h))), _cross(h, rec.vec(_apply(Io, wu))),
                              _cross(mr, a)))
        own[i] = (f, nn)
    return [t if t is not None else sp.Integer(0) for t in _backward(rec, kin, own)]
