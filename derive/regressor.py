"""The regressor Y(q, qd, qdd): the dynamics written linearly in the standard parameters, tau = Y pi.

Stage 2b of the derivation. pi holds per joint j the 14 standard parameters of
scara_sym.parameters (m, m c, the inertia about link frame j's origin, G^2 Jm, G^2 B, Fc, Fo).

The route: energies linear in pi, then Lagrange's equations per parameter. With v_o the velocity
of link frame j's origin and w its angular velocity, both in frame j (the link Jacobians of
derive/kinematics.py with the centre of mass at the origin), p_o the origin and R the frame's
orientation in the world,

    T_j = m v_o.v_o / 2 + (m c).(v_o x w) + w^T I_o w / 2 + Ia qd_j^2 / 2
    V_j = -m g.p_o - (m c).(R^T g)

are linear in the parameters with coefficients that depend on the state and the geometry only.
For each parameter pi_k (T_k, V_k its coefficients) column k of Y is Lagrange's equation of that
"partial Lagrangian": Y[:, k] = d/dt dT_k/dqd - dT_k/dq + dV_k/dq, and the friction columns are
qd_j, sign(qd_j) and [qd_j != 0] in row j. Summing over k gives Lagrange's equation of the whole
robot, so Y pi is exactly the inverse dynamics of derive/dynamics.py (M qdd + C qd + G + F), which
is derived by another route (Christoffel symbols of M, centre-of-mass parameters): the pipeline's
tests compare them, and Pinocchio's joint-torque regressor.

Why this route and not a symbolic Newton-Euler regressor: the energies are sums of products of
the link Jacobians the kinematics already has, the arithmetic stays in TrigRing's canonical form
(sparse polynomials in sin/cos of the joint angles, prismatic positions, velocities and
accelerations, with coefficients polynomials in the lengths and gravity), and each column comes
out in that canonical form. The canonical form is a basis of the functions of the state, so the
exact linear algebra of the base parameters (derive/base_parameters.py) reads the linear
dependencies of the columns off their coefficient vectors.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from scara_sym.spec import STANDARD_PARAMS  # one joint's block of pi, in order

from .canonical import TrigRing
from .dynamics import StepNeg, StepPos
from .kinematics import Kinematics, link_jacobians

#: the friction entries: their basis functions in row j (the sign and the step are not polynomials)
SIGN, MOVING = "sign", "moving"


@dataclass
class Regressor:
    """The regressor of one robot.

    columns[k][r]: entry (r, k) of Y as a TrigRing polynomial (the inertial and rotor columns), or
    for a friction column the basis function it stands for; Y: the sympy matrix (n x 14 n);
    ring: the TrigRing (its coefficient ring: the gravity symbols and the lengths)."""

    Y: sp.Matrix
    ring: TrigRing
    columns: list
    names: tuple[str, ...]

    def coefficient_vectors(self):
        """Column k as {(row, basis key): coefficient (a ring element)}: Y's entries in the basis of
        canonical monomials; a friction column's sign(qd_j) is key (SIGN, j), its [qd_j != 0] the
        constant monomial (on the states where qd_j != 0, which random states are)."""
        tr = self.ring
        zero = (0,) * tr.nvars
        out = []
        for col in self.columns:
            vec = {}
            for r, entry in enumerate(col):
                if isinstance(entry, dict):
                    for key, c in entry.items():
                        vec[(r, key)] = c
                elif entry == SIGN:
                    vec[(r, (SIGN,))] = tr.R.one
                elif entry == MOVING:
                    vec[(r, zero)] = tr.R.one
            out.append(vec)
        return out


def standard_names(n: int) -> tuple[str, ...]:
    return tuple(f"{p}{j + 1}" for j in range(n) for p in STANDARD_PARAMS)


class _RingOps:
    """Arithmetic on TrigRing polynomials (canonical form: the base parameters read it)."""

    def __init__(self, tr: TrigRing):
        self.tr = tr

    def add(self, *xs):
        return self.tr.add(*xs)

    def mul(self, a, b):
        return self.tr.mul(a, b)

    def neg(self, a):
        return self.tr.scale(a, -1)


class _ExprOps:
    """The same arithmetic on sympy expressions, unexpanded: the generated code keeps the factored
    form (shared link quantities, like a Newton-Euler pass), far smaller than the expanded one."""

    @staticmethod
    def add(*xs):
        return sp.Add(*xs)

    @staticmethod
    def mul(a, b):
        return sp.Mul(a, b)

    @staticmethod
    def neg(a):
        return -a


def _cross(o, a: list, b: list) -> list:
    """a x b of two 3-vectors."""
    return [o.add(o.mul(a[1], b[2]), o.neg(o.mul(a[2], b[1]))),
            o.add(o.mul(a[2], b[0]), o.neg(o.mul(a[0], b[2]))),
            o.add(o.mul(a[0], b[1]), o.neg(o.mul(a[1], b[0])))]


def _dot(o, a: list, b: list):
    return o.add(*[o.mul(x, y) for x, y in zip(a, b)])


#: the inertia entries and the basis matrix E each stands for (E symmetric, E_ab = E_ba = 1)
_INERTIA = (("Ixx", (0, 0)), ("Ixy", (0, 1)), ("Ixz", (0, 2)), ("Iyy", (1, 1)), ("Iyz", (1, 2)), ("Izz", (2, 2)))


def _row_entries(o, cv: list, cw: list, w: list, ae: list, wd: list, ww) -> dict:
    """Row r of link i's ten inertial columns: cv, cw column r of the link's origin Jacobians, w the
    angular velocity, ae the origin's acceleration minus gravity, wd the angular acceleration (all in
    the link frame), ww = w.w. tau_r = cv.f + cw.n with the wrench at the origin
        f = m ae + wd x mc + w x (w x mc),   n = I_o wd + w x (I_o w) + mc x ae."""
    out = {"m": _dot(o, cv, ae)}
    # cv.(wd x e + w x (w x e)) + cw.(e x ae) = e.(cv x wd + (cv.w) w - (w.w) cv + ae x cw)
    cvw = _dot(o, cv, w)
    first = [o.add(x, o.mul(cvw, wa), o.neg(o.mul(ww, c)), y)
             for x, wa, c, y in zip(_cross(o, cv, wd), w, cv, _cross(o, ae, cw))]
    out.update(zip(("mx", "my", "mz"), first))
    # cw.(E wd + w x (E w)) = cw^T E wd + u^T E w with u = cw x w
    u = _cross(o, cw, w)
    for name, (a, b) in _INERTIA:
        if a == b:
            out[name] = o.add(o.mul(cw[a], wd[a]), o.mul(u[a], w[a]))
        else:
            out[name] = o.add(o.mul(cw[a], wd[b]), o.mul(cw[b], wd[a]), o.mul(u[a], w[b]), o.mul(u[b], w[a]))
    return out


def derive_regressor(kin: Kinematics, progress=lambda msg: None, canonical: bool = True) -> Regressor:
    """Y (n x 14 n) of `kin`'s robot: tau = sum_i J_i^T W_i (see the module docstring). Y is in
    factored form (for code); `canonical` also gives every column in TrigRing's canonical form
    (`Regressor.columns`, what the base parameters need)."""
    sym, n = kin.sym, kin.sym.n
    q, qd, qdd = sym.q, sym.qd, sym.qdd
    g = sp.Matrix(sym.gravity)
    Rb = kin.base[:3, :3]
    zero_r = {sym.link(i, k): 0 for i in range(n) for k in ("rx", "ry", "rz")}

    jacobians, gravities = [], []
    for i in range(n):
        Jv, Jw = link_jacobians(kin, i)
        jacobians.append((Jv.xreplace(zero_r).applyfunc(sp.expand), Jw))  # the origin's Jacobian, frame i+1
        # gravity in frame i+1, by the inverse elementary factors: sines and cosines of the joint angles
        # alone (the folded kin.frames hold cos(q2 + q3), which would make the monomials dependent)
        gravities.append(kin.point_in_frame(Rb.T * g, 0, i + 1, direction=True))
    exprs = [e for Jv, Jw in jacobians for e in [*Jv, *Jw]] + [e for gl in gravities for e in gl]
    consts = sorted(sym.consts, key=lambda s: s.name)
    tr = TrigRing(exprs, [*q, *qd, *qdd], [*sym.gravity, *consts])
    ring, plain = _RingOps(tr), _ExprOps()
    one = {(0,) * tr.nvars: tr.R.one}

    def rate(vec: list, jac: list) -> list:
        """d/dt of the components of vec(q, qd) = jac(q) qd: sum_j dvec/dq_j qd_j + jac qdd."""
        out = []
        for a, e in enumerate(vec):
            parts = [tr.times_var(tr.diff(e, q[j]), qd[j]) for j in range(n)]
            parts += [tr.times_var(jac[a][c], qdd[c]) for c in range(n)]
            out.append(tr.add(*parts))
        return out

    k = len(STANDARD_PARAMS)
    columns: list = [[{} for _ in range(n)] for _ in range(k * n)]
    Y = sp.zeros(n, k * n)
    progress_every = max(1, n // 3)
    for i, (Jv, Jw) in enumerate(jacobians):
        jv = [[tr.from_expr(Jv[a, c]) for c in range(n)] for a in range(3)]
        jw = [[tr.from_expr(Jw[a, c]) for c in range(n)] for a in range(3)]
        v = [tr.add(*[tr.times_var(jv[a][c], qd[c]) for c in range(n)]) for a in range(3)]
        w = [tr.add(*[tr.times_var(jw[a][c], qd[c]) for c in range(n)]) for a in range(3)]
        ae = [tr.add(x, y, tr.scale(tr.from_expr(gl), -1))  # origin acceleration minus gravity, frame i+1
              for x, y, gl in zip(rate(v, jv), _cross(ring, w, v), gravities[i])]
        wd = rate(w, jw)
        ww = _dot(ring, w, w)
        link = [tr.to_expr(x) for x in (*w, *ae, *wd, ww)]
        for r in range(i + 1):  # joints past link i do not move it
            cv, cw = [jv[a][r] for a in range(3)], [jw[a][r] for a in range(3)]
            zero = set()
            if canonical:
                for name, e in _row_entries(ring, cv, cw, w, ae, wd, ww).items():
                    columns[k * i + STANDARD_PARAMS.index(name)][r] = e
                    if not e:
                        zero.add(name)  # exactly zero: the factored form would leave round-off there
            ex = _row_entries(plain, [Jv[a, r] for a in range(3)], [Jw[a, r] for a in range(3)],
                              link[0:3], link[3:6], link[6:9], link[9])
            for name, e in ex.items():
                Y[r, k * i + STANDARD_PARAMS.index(name)] = 0 if name in zero else e
        base = k * i
        columns[base + STANDARD_PARAMS.index("Ia")][i] = tr.times_var(one, qdd[i])
        columns[base + STANDARD_PARAMS.index("Fv")][i] = tr.times_var(one, qd[i])
        columns[base + STANDARD_PARAMS.index("Fc")][i] = SIGN
        columns[base + STANDARD_PARAMS.index("Fo")][i] = MOVING
        Y[i, base + STANDARD_PARAMS.index("Ia")] = qdd[i]
        Y[i, base + STANDARD_PARAMS.index("Fv")] = qd[i]
        Y[i, base + STANDARD_PARAMS.index("Fc")] = StepPos(qd[i]) - StepNeg(qd[i])
        Y[i, base + STANDARD_PARAMS.index("Fo")] = StepPos(qd[i]) + StepNeg(qd[i])
        if (i + 1) % progress_every == 0 or i == n - 1:
            progress(f"regressor: link {i + 1} of {n}")
    return Regressor(Y=Y, ring=tr, columns=columns if canonical else [], names=standard_names(n))


__all__ = ["Regressor", "derive_regressor", "STANDARD_PARAMS"]
