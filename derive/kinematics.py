"""Kinematics in closed form (sympy): link frames, tool pose, geometric Jacobian, link Jacobians.

Stage 1 of the derivation. Lengths a, d that are non-zero in the robot file stay symbols
(a1, d1, ...; x1, y1, z1, ... for the origins of general joint frames) so the closed forms read
like a textbook; their numbers are attached to the symbols (`Symbols.consts`) and substituted
only when code is written. Twists, rpy angles and constant angles that are multiples of pi/2
are exact, and so are coordinate axes ([0, 0, 1], [-1, 0, 0]); other angles and axes are floats.
"""
from __future__ import annotations

import math
from fractions import Fraction
from dataclasses import dataclass, field

import sympy as sp
from sympy.simplify.fu import TR10i

from scara_sym import geometry_params
from scara_sym.spec import GLOBAL_PARAMS, LINK_PARAMS, RobotSpec


def exact(x: float) -> sp.Expr:
    """A float as an exact sympy number when one is the same double (0.5 -> 1/2, 0.8660254037844386
    -> sqrt(3)/2, the entries of a base rotated by 30 deg), else a Float. Exact entries let the
    trigonometric identities cancel exactly instead of leaving round-off terms. The candidates are
    p/r, p/r sqrt(2) and p/r sqrt(3) with r <= 1000 (Fraction.limit_denominator: microseconds, where
    sympy.nsimplify took 0.24 s for a float with no such form); one is taken only when it is the same double."""
    if x == 0:
        return sp.Integer(0)
    if x == int(x) and abs(x) < 1e6:
        return sp.Integer(int(x))
    for root in (1, 2, 3):
        r = Fraction(x / math.sqrt(root)).limit_denominator(1000)
        if r.numerator == 0 or abs(r.numerator) > 10 ** 6:
            continue
        cand = sp.Rational(r.numerator, r.denominator) * sp.sqrt(root)
        if float(cand) == x:
            return cand
    return sp.Float(x, 17)


def exact_angle(x: float) -> sp.Expr:
    k = x / (math.pi / 2)
    if abs(k - round(k)) < 1e-12:
        return sp.Integer(round(k)) * sp.pi / 2
    return sp.Float(x, 17)


@dataclass
class Symbols:
    """Every symbol of one robot's derivation, in the order the generated code uses."""

    n: int
    q: list[sp.Symbol]
    qd: list[sp.Symbol]
    qdd: list[sp.Symbol]
    params: list[sp.Symbol]  # the dynamic part of p, in RobotSpec.dynamic_param_names() order
    consts: dict[sp.Symbol, float] = field(default_factory=dict)  # lengths and their values
    names: tuple[str, ...] = ()  # the whole p's names (RobotSpec.param_names(): the lengths after gravity)

    def index(self) -> dict[sp.Symbol, int]:
        """Symbol -> its entry of p: the dynamic parameters, and the lengths (`consts`, a1 is p's a_1)."""
        out = {s: i for i, s in enumerate(self.params)}
        pos = {geometry_params.symbol_name(nm): i for i, nm in enumerate(self.names)}
        out.update({s: pos[s.name] for s in self.consts if s.name in pos})
        return out

    def link(self, i: int, name: str) -> sp.Symbol:
        """Dynamic parameter `name` (see LINK_PARAMS) of link i (0-based)."""
        return self.params[i * len(LINK_PARAMS) + LINK_PARAMS.index(name)]

    @property
    def gravity(self) -> list[sp.Symbol]:
        return self.params[self.n * len(LINK_PARAMS):]


def make_symbols(spec: RobotSpec) -> Symbols:
    """The symbols of a derivation: q, qd, qdd (n each, real) and the parameter vector p
    (15 n + 3, `spec.dynamic_param_names()`); `consts` is filled by `derive_kinematics` with the lengths."""
    n = spec.n
    q = [sp.Symbol(f"q{i + 1}", real=True) for i in range(n)]
    qd = [sp.Symbol(f"qd{i + 1}", real=True) for i in range(n)]
    qdd = [sp.Symbol(f"qdd{i + 1}", real=True) for i in range(n)]
    params = [sp.Symbol(name, real=True) for name in spec.dynamic_param_names()]
    assert len(params) == n * len(LINK_PARAMS) + len(GLOBAL_PARAMS)
    return Symbols(n=n, q=q, qd=qd, qdd=qdd, params=params, names=spec.param_names())


def rot_x(a) -> sp.Matrix:
    """Rx(a): the 4x4 homogeneous rotation by angle a about x."""
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_z(t) -> sp.Matrix:
    """Rz(t): the 4x4 homogeneous rotation by angle t about z."""
    c, s = sp.cos(t), sp.sin(t)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def rot_y(t) -> sp.Matrix:
    """Ry(t): the 4x4 homogeneous rotation by angle t about y."""
    c, s = sp.cos(t), sp.sin(t)
    return sp.Matrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def trans_y(b) -> sp.Matrix:
    """Ty(b): the 4x4 homogeneous translation by b along y."""
    return sp.Matrix([[1, 0, 0, 0], [0, 1, 0, b], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans_x(a) -> sp.Matrix:
    """Tx(a): the 4x4 homogeneous translation by a along x."""
    return sp.Matrix([[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans_z(d) -> sp.Matrix:
    """Tz(d): the 4x4 homogeneous translation by d along z."""
    return sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]])


#: the elementary factors of a link step (D-H or general frame) by their kind in `Kinematics.steps`
ELEMENTARY = {"Rx": rot_x, "Ry": rot_y, "Rz": rot_z, "Tx": trans_x, "Ty": trans_y, "Tz": trans_z}
E_Z = (0, 0, 1)


def _numeric_transform(rows) -> sp.Matrix:
    return sp.Matrix([[exact(x) for x in r] for r in rows])


@dataclass
class Kinematics:
    """The kinematic closed forms of one robot.

    steps[i]: the elementary factors of T_{i,i+1} (0-based joint i) as (kind, value) pairs,
    frames[i]: T_0i for i = 0..n (frame 0 = the base frame, identity), in base-frame-0
    coordinates (the base transform is applied separately: T_world = base * T_0i),
    axis_frame[j]: the frame that holds joint j's axis (modified: j+1, standard: j, general frames: j+1),
    axes[j]: that axis's direction in frame axis_frame[j] (z = (0, 0, 1) for D-H; the axis passes through
    the frame's origin),
    tool_pose: base * T_0n * tool, jacobian: 6 x n geometric Jacobian [v; omega] in the world
    frame for the tool point.
    """

    spec: RobotSpec
    sym: Symbols
    steps: list[list[tuple[str, sp.Expr]]]
    frames: list[sp.Matrix]
    axis_frame: list[int]
    axes: list[tuple]
    base: sp.Matrix
    tool: sp.Matrix
    tool_pose: sp.Matrix
    jacobian: sp.Matrix

    def world_frames(self) -> list[sp.Matrix]:
        return [(self.base * T).applyfunc(tidy) for T in self.frames]

    def axis_in(self, F: sp.Matrix, j: int) -> sp.Matrix:
        """The direction of joint j's axis (0-based) where F is the pose of its axis frame: F's
        rotation times axes[j] (its z column for a D-H joint)."""
        u = self.axes[j]
        return sp.Matrix([sum((F[r, c] * u[c] for c in range(3) if u[c] != 0), sp.Integer(0)) for r in range(3)])

    def point_in_frame(self, point: sp.Matrix, src: int, dst: int, direction: bool = False) -> sp.Matrix:
        """Coordinates in frame `dst` of a point (or a direction) given in frame `src`, dst >= src.

        Applies the inverse elementary factors one by one to the vector, so an angle whose
        rotation leaves the vector unchanged (a joint's own rotation about its axis) never
        appears: no trigonometric identity is needed to cancel it.
        """
        v = sp.Matrix([*point, 0 if direction else 1])
        for k in range(src, dst):
            for kind, val in self.steps[k]:  # T_{k,k+1} = product of factors; invert in order
                v = ELEMENTARY[kind](-val) * v
        return sp.Matrix([sp.expand(x) for x in v[:3]])


def tidy(e: sp.Expr) -> sp.Expr:
    """Expanded, then sums of angle products folded (cos q1 cos q2 - sin q1 sin q2 -> cos(q1 + q2))."""
    return TR10i(sp.expand(e))


def derive_kinematics(spec: RobotSpec, sym: Symbols) -> Kinematics:
    """Stage 1: the link frames, the tool pose and the geometric Jacobian of `spec` in closed form.

    Per joint i (1-based), the D-H step T_{i-1,i} =
        modified:  Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)
        standard:  Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
    with theta_i = q_i + offset_i (revolute) or d_i = q_i + offset_i (prismatic); T_0i is the
    product of the steps, the tool pose base T_0n tool (4x4), and the Jacobian (6 x n, world
    frame, rows [v; omega] of the tool point) has column j = [z_j x (p - o_j); z_j] for a
    revolute joint and [z_j; 0] for a prismatic one, z_j and o_j the axis and origin of joint
    j's frame. Adds the non-zero lengths to `sym.consts`."""
    n = spec.n
    steps: list[list[tuple[str, sp.Expr]]] = []
    axes: list[tuple] = []
    for i, j in enumerate(spec.joints):
        if j.frame is not None:
            factors, axis = _frame_factors(i, j, sym)
            steps.append(factors)
            axes.append(axis)
            continue
        axes.append(E_Z)
        if spec.convention == "modified":
            a_sym = sp.Symbol(f"a{i}", real=True)  # a_{i-1} in the 1-based row i
        else:
            a_sym = sp.Symbol(f"a{i + 1}", real=True)
        d_sym = sp.Symbol(f"d{i + 1}", real=True)
        a = sp.Integer(0) if j.a == 0 else a_sym
        if j.a != 0:
            sym.consts[a_sym] = j.a
        if j.type == "revolute":
            theta = sym.q[i] + exact_angle(j.offset)
            if j.d != 0:
                sym.consts[d_sym] = j.d
                d = d_sym
            else:
                d = sp.Integer(0)
        else:
            theta = exact_angle(j.theta)
            d = sym.q[i] + (exact(j.offset) if j.offset else 0)
        alpha = exact_angle(j.alpha)
        if spec.convention == "modified":
            factors = [("Rx", alpha), ("Tx", a), ("Rz", theta), ("Tz", d)]
        else:
            factors = [("Rz", theta), ("Tz", d), ("Tx", a), ("Rx", alpha)]
        steps.append([(k, v) for k, v in factors if v != 0])

    frames = [sp.eye(4)]
    for i in range(n):
        T = frames[-1]
        for kind, val in steps[i]:
            T = T * ELEMENTARY[kind](val)
        frames.append(T.applyfunc(tidy))
    axis_frame = [i if spec.convention == "standard" else i + 1 for i in range(n)]

    base = _numeric_transform(spec.base)
    tool = _numeric_transform(spec.tool)
    tool_pose = (base * frames[n] * tool).applyfunc(tidy)

    # geometric Jacobian of the tool point in the world frame
    Rb = base[:3, :3]
    p_tool = tool_pose[:3, 3]
    J = sp.zeros(6, n)
    kin = Kinematics(spec=spec, sym=sym, steps=steps, frames=frames, axis_frame=axis_frame, axes=axes,
                     base=base, tool=tool, tool_pose=tool_pose, jacobian=sp.zeros(6, n))
    for jj, joint in enumerate(spec.joints):
        F = frames[axis_frame[jj]]
        z = Rb * kin.axis_in(F, jj)
        o = base[:3, 3] + Rb * F[:3, 3]
        if joint.type == "revolute":
            v = z.cross(p_tool - o)
            J[:3, jj] = v
            J[3:, jj] = z
        else:
            J[:3, jj] = z
    kin.jacobian = J.applyfunc(tidy)
    return kin


def _frame_factors(i: int, j, sym: Symbols) -> tuple[list[tuple[str, sp.Expr]], tuple]:
    """The elementary factors of a general joint frame's step (0-based joint i) and its axis:
    Tx(x) Ty(y) Tz(z) Rz(yaw) Ry(pitch) Rx(roll), then the motion: about/along a coordinate axis
    R_k(+-q) / T_k(+-q); about/along another unit axis u = Rz(phi) Ry(theta) z, Rz(phi) Ry(theta)
    [Rz(q) or Tz(q)] Ry(-theta) Rz(-phi). Non-zero origin entries become length symbols x1, y1, z1, ..."""
    f = j.frame
    factors: list[tuple[str, sp.Expr]] = []
    for k, ax in enumerate("xyz"):
        if f.xyz[k] != 0:
            s = sp.Symbol(f"{ax}{i + 1}", real=True)
            sym.consts[s] = f.xyz[k]
            factors.append((f"T{ax}", s))
    factors += [("Rz", exact_angle(f.rpy[2])), ("Ry", exact_angle(f.rpy[1])), ("Rx", exact_angle(f.rpy[0]))]
    if j.type == "revolute":
        motion, kind = sym.q[i] + exact_angle(j.offset), "R"
    else:
        motion, kind = sym.q[i] + (exact(j.offset) if j.offset else 0), "T"
    norm = math.sqrt(sum(x * x for x in f.axis))
    u = [x / norm for x in f.axis]
    axis_k = [k for k in range(3) if f.axis[k] != 0]
    if len(axis_k) == 1:  # a coordinate axis: exact
        k = axis_k[0]
        sign = 1 if u[k] > 0 else -1
        factors.append((kind + "xyz"[k], sign * motion))
        axis = tuple(sp.Integer(sign if c == k else 0) for c in range(3))
    else:
        theta = exact_angle(math.acos(max(-1.0, min(1.0, u[2]))))
        phi = exact_angle(math.atan2(u[1], u[0]))
        factors += [("Rz", phi), ("Ry", theta), (kind + "z", motion), ("Ry", -theta), ("Rz", -phi)]
        d = rot_z(phi) * rot_y(theta) * sp.Matrix([0, 0, 1, 0])
        axis = tuple(d[:3])
    return [(k, v) for k, v in factors if v != 0], axis


def link_jacobians(kin: Kinematics, i: int) -> tuple[sp.Matrix, sp.Matrix]:
    """Jacobians (3 x n each) of link i's centre-of-mass velocity and angular velocity, in link frame i+1.

    Expressed in the link's own frame, each column depends only on the joints between joint j
    and link i, which keeps M free of the angles it cannot depend on (q1 for any serial arm).
    Column j: revolute z_j x (r_c - o_j), z_j; prismatic z_j, 0; zero for joints past link i.
    """
    sym, n = kin.sym, kin.sym.n
    r = sp.Matrix([sym.link(i, "rx"), sym.link(i, "ry"), sym.link(i, "rz")])
    Jv, Jw = sp.zeros(3, n), sp.zeros(3, n)
    for j in range(i + 1):
        src = kin.axis_frame[j]
        z = kin.point_in_frame(sp.Matrix(kin.axes[j]), src, i + 1, direction=True)
        if kin.spec.joints[j].type == "revolute":
            o = kin.point_in_frame(sp.Matrix([0, 0, 0]), src, i + 1)
            Jv[:, j] = z.cross(r - o)
            Jw[:, j] = z
        else:
            Jv[:, j] = z
    return Jv.applyfunc(sp.expand), Jw
