"""Closed-form inverse kinematics of the SCARA family, derived from the symbolic frames (sympy).

The family: four joints, three revolute and one prismatic, every joint axis parallel to the
world z axis (any order: RRPR as the tutorial, PRRR with the vertical axis at the base, ...).
The derivation reads the robot's own frames and proves, symbolically, that its geometry is
that of a planar 2R arm with a vertical stroke and a yaw joint:

    o_r1          = c0                                 (the first axis does not move in x-y)
    o_r2 - o_r1   = Rz(t1) u1                          (t_k = s_k q_rk, s_k = +-1 the axis sign)
    o_r3 - o_r2   = Rz(t1 + t2) u2
    p - o_r3      = Rz(t1 + t2 + t3) u3                (the tool point's offset from the yaw axis)
    R_tool        = Rz(t1 + t2 + t3) R0,   yaw = atan2(R_21, R_11) = t1 + t2 + t3 + psi0
    p_z           = z0 + s_P q_P

with c0, u1, u2, u3, R0, z0 constant. Inverting, for a pose (x, y, z, yaw):

    w  = (x, y) - c0 - Rz(yaw - psi0) u3               the wrist axis in the plane
    cB = (|w|^2 - l1^2 - l2^2) / (2 l1 l2)             l1 = |u1|, l2 = |u2|
    B  = e acos(cB),  e = +1 or -1                     the two elbow branches
    A  = atan2(w_y, w_x) - atan2(l2 sin B, l1 + l2 cos B)
    t1 = A - b1,  t2 = B - b2 + b1,  t3 = yaw - psi0 - t1 - t2      (b_k = atan2(u_k))
    q_P = s_P (z - z0)

A robot outside the family gets no closed form (the numerical solver serves it).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from scara_sym.errors import DerivationError

from .canonical import reduce_trig
from .kinematics import Kinematics


@dataclass
class ScaraIK:
    """The derived closed form and the geometry behind it (all sympy, constants as D-H symbols)."""

    order: str  # joint types in chain order, e.g. "RRPR"
    arm: tuple[int, int, int]  # 0-based indices of the revolute joints r1, r2, r3
    prismatic: int
    signs: tuple[int, int, int, int]  # s_r1, s_r2, s_r3, s_P
    c0: sp.Matrix
    u: tuple[sp.Matrix, sp.Matrix, sp.Matrix]
    psi0: sp.Expr
    z0: sp.Expr
    tool_down: bool  # the tool z axis points down (-z) rather than up
    pose: list[sp.Symbol]  # x, y, z, yaw
    solutions: tuple[sp.Matrix, sp.Matrix]  # q for e = +1 and e = -1 (n x 1 each)
    cos_elbow: sp.Expr  # cB before clamping: |cB| > 1 means out of reach
    radius: sp.Expr  # |w|
    l1: sp.Expr
    l2: sp.Expr
    b: tuple[sp.Expr, sp.Expr]  # b1, b2


def _constant(e: sp.Expr, q) -> bool:
    return not (sp.sympify(e).free_symbols & set(q))


def _rz2(t):
    return sp.Matrix([[sp.cos(t), -sp.sin(t)], [sp.sin(t), sp.cos(t)]])


def _flat(e, variables, tol: float = 1e-12):
    """Canonical form of a kinematic expression: angle sums expanded, sin^2 -> 1 - cos^2, and
    round-off of float constants (terms below tol, numbers within tol of an integer) cleaned."""
    e = reduce_trig(sp.expand_trig(sp.expand(e)), variables)
    terms = []
    for term in sp.Add.make_args(e):
        c, rest = term.as_coeff_Mul()
        if c.is_Float:
            if abs(c) < tol:
                continue
            if abs(c - round(c)) < tol:
                c = sp.Integer(round(c))
        terms.append(c * rest)
    return sp.Add(*terms)


def derive_scara_ik(kin: Kinematics) -> ScaraIK | None:
    """Stage 3: the closed-form IK of a SCARA-family robot (4 joints RRRP in any order, every axis
    vertical), proved from its own frames; None outside the family.

    For a pose (x, y, z, yaw): w = (x, y) - c0 - Rz(yaw - psi0) u3, cB = (|w|^2 - l1^2 - l2^2) /
    (2 l1 l2), B = e acos(cB) for the elbow branches e = +-1, A = atan2(w_y, w_x) - atan2(l2 sin B,
    l1 + l2 cos B), then t1 = A - b1, t2 = B - b2 + b1, t3 = yaw - psi0 - t1 - t2, q_P = s_P (z - z0)
    (the module docstring derives it). `solutions`: two (4, 1) sympy column vectors, e = +1 and -1."""
    spec, sym = kin.spec, kin.sym
    if spec.n != 4 or sorted(spec.joint_types) != ["P", "R", "R", "R"]:
        return None
    q = sym.q
    variables = [*q]
    # lengths get their signs, so sqrt(a1^2) reads a1
    twins = {s: sp.Symbol(s.name, positive=True) if v > 0 else sp.Symbol(s.name, negative=True)
             for s, v in sym.consts.items()}
    frames = [F.xreplace(twins) for F in kin.world_frames()]
    tool = (kin.tool_pose).xreplace(twins)
    axes = []
    for j in range(spec.n):
        F = frames[kin.axis_frame[j]]
        zj = kin.axis_in(F, j)
        z = [_flat(zj[k], variables) for k in range(3)]
        if z[0] != 0 or z[1] != 0 or z[2] not in (1, -1):
            return None
        axes.append((int(z[2]), F[:3, 3]))
    arm = tuple(j for j in range(spec.n) if spec.joints[j].type == "revolute")
    prism = next(j for j in range(spec.n) if spec.joints[j].type == "prismatic")
    s = [axes[j][0] for j in arm]
    sP = axes[prism][0]
    o = [axes[j][1] for j in arm]
    t = [s[k] * q[arm[k]] for k in range(3)]
    c0 = sp.Matrix([_flat(o[0][0], variables), _flat(o[0][1], variables)])
    if not all(_constant(e, q) for e in c0):
        return None

    def rotated_back(vec, angle):
        v = _rz2(-angle) * sp.Matrix(vec[:2])
        return sp.Matrix([_flat(v[0], variables), _flat(v[1], variables)])

    u1 = rotated_back(o[1] - o[0], t[0])
    u2 = rotated_back(o[2] - o[1], t[0] + t[1])
    u3 = rotated_back(tool[:3, 3] - o[2], t[0] + t[1] + t[2])
    if not all(_constant(e, q) for e in [*u1, *u2, *u3]):
        return None
    R = tool[:3, :3]
    R0 = sp.Matrix(3, 3, lambda r, c: _flat(R[r, c], variables)).subs({qi: 0 for qi in q})
    Rz3 = sp.eye(3)
    Rz3[:2, :2] = _rz2(t[0] + t[1] + t[2])
    if any(_flat(e, variables) != 0 for e in (R - Rz3 * R0)):
        return None  # the tool orientation is not a rotation about z by t1 + t2 + t3
    if R0[2, 2] not in (1, -1) or R0[0, 2] != 0 or R0[1, 2] != 0:
        return None
    psi0 = sp.atan2(R0[1, 0], R0[0, 0])
    pz = _flat(tool[2, 3], variables)
    z0 = sp.expand(pz - sP * q[prism])
    if not _constant(z0, q):
        return None

    x, y, zz, yaw = sp.symbols("x y z yaw", real=True)
    Theta = yaw - psi0
    w = sp.Matrix([x, y]) - c0 - _rz2(Theta) * u3
    l1 = sp.sqrt(sp.expand(u1.dot(u1)))
    l2 = sp.sqrt(sp.expand(u2.dot(u2)))
    b1, b2 = sp.atan2(u1[1], u1[0]), sp.atan2(u2[1], u2[0])
    r2 = w.dot(w)
    cB = (r2 - l1 ** 2 - l2 ** 2) / (2 * l1 * l2)
    cBc = sp.Max(-1, sp.Min(1, cB))
    sols = []
    for e in (1, -1):
        B = e * sp.acos(cBc)
        A = sp.atan2(w[1], w[0]) - sp.atan2(l2 * sp.sin(B), l1 + l2 * sp.cos(B))
        t1 = A - b1
        t2 = B - b2 + b1
        t3 = Theta - t1 - t2
        qv = [sp.Integer(0)] * 4
        for k, tk in enumerate((t1, t2, t3)):
            qv[arm[k]] = s[k] * tk
        qv[prism] = sP * (zz - z0)
        # the D-H twins were for the derivation; the module knows the lengths by name
        back = {v: k for k, v in twins.items()}
        sols.append(sp.Matrix([e_.xreplace(back) for e_ in qv]))
    back = {v: k for k, v in twins.items()}
    return ScaraIK(order=spec.joint_types, arm=arm, prismatic=prism, signs=(*s, sP),
                   c0=c0.xreplace(back), u=(u1.xreplace(back), u2.xreplace(back), u3.xreplace(back)),
                   psi0=psi0, z0=z0.xreplace(back), tool_down=bool(R0[2, 2] == -1), pose=[x, y, zz, yaw],
                   solutions=(sols[0], sols[1]), cos_elbow=cB.xreplace(back), radius=sp.sqrt(r2).xreplace(back),
                   l1=l1.xreplace(back), l2=l2.xreplace(back), b=(b1.xreplace(back), b2.xreplace(back)))


def module_source(ik: ScaraIK | None, index: dict, robot: str) -> str:
    """ik_geometry(p) of a generated module: the SCARA-family geometry as numbers of the parameter vector
    p (the lengths in it; `index`: symbol -> its entry of p), and IK_GEOMETRY, its value at PARAMS."""
    if ik is None:
        return "\n\n#: not a SCARA-family chain: no closed-form inverse kinematics\nIK_GEOMETRY = None\n"

    def num(e):
        e = sp.sympify(e)
        if not e.free_symbols:
            return repr(float(sp.N(e, 30)))
        return f"float({sp.pycode(e, fully_qualified_modules=True)})"

    fields = [("order", repr(ik.order)), ("arm", repr(ik.arm)), ("prismatic", repr(ik.prismatic)),
              ("signs", repr(ik.signs)), ("c0", f"({num(ik.c0[0])}, {num(ik.c0[1])})"),
              ("l1", num(ik.l1)), ("l2", num(ik.l2)), ("b1", num(ik.b[0])), ("b2", num(ik.b[1])),
              ("u3", f"({num(ik.u[2][0])}, {num(ik.u[2][1])})"), ("psi0", num(ik.psi0)), ("z0", num(ik.z0)),
              ("tool_down", repr(ik.tool_down))]
    used = set().union(*(sp.sympify(e).free_symbols for e in (*ik.c0, ik.l1, ik.l2, *ik.b, *ik.u[2], ik.psi0, ik.z0)))
    unknown = sorted(s.name for s in used if s not in index)
    if unknown:
        raise DerivationError(f"{robot}: the IK geometry depends on {', '.join(unknown)}, no entry of p")
    reads = "".join(f"    {s.name} = p[{index[s]}]\n" for s in sorted(used, key=lambda s: index[s]))
    body = "".join(f"        {k!r}: {v},\n" for k, v in fields)
    return ("\n\ndef ik_geometry(p):\n"
            '    """SCARA-family geometry behind the closed-form IK, from the lengths in p: joints arm = (r1, r2, r3)\n'
            "    and prismatic, axis signs (r1, r2, r3, P), first axis c0, link lengths l1, l2 and angles b1, b2, tool\n"
            "    offset u3 from the yaw axis, yaw offset psi0, tool height z0 at q_P = 0 (derive/inverse_kinematics.py)\n"
            '    """\n' + reads + "    return {\n" + body + "    }\n\n\n"
            "#: ik_geometry at the robot file's parameters\nIK_GEOMETRY = ik_geometry(PARAMS)\n")
