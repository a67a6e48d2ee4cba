"""Dynamics in closed form (sympy): the Lagrangian M, C, G, F and the energies.

Stage 2 of the derivation. Every dynamic parameter (masses, centres of mass, inertias, motor
terms, gravity) stays a symbol; the numbers come in when code is written, so the parametric
Functions serve new masses or a payload without a new derivation.

  M(q)   = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i  +  diag(G_i^2 Jm_i)
           (Jv_i, Jw_i: link i's centre-of-mass Jacobians in its own frame, I_i about the c.o.m.)
  C(q,qd)_kj = sum_i Gamma_kij qd_i,  Gamma_kij = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) / 2
  V(q)   = -sum_i m_i g . p_ci(q)    (zero at the world origin),   G(q) = dV/dq
  F(qd)_i = B_i G_i^2 qd_i + |G_i| Tc_i(sign qd_i)
  T(q,qd) = qd^T M qd / 2 (rotor energy included)
  tau    = M qdd + C qd + G + F
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .canonical import ParameterGroups, TrigRing
from .kinematics import Kinematics, link_jacobians


class StepPos(sp.Function):
    """1 for x > 0, else 0 (selects Coulomb friction for positive velocity)."""

    def _latex(self, printer):
        return r"[%s > 0]" % printer._print(self.args[0])


class StepNeg(sp.Function):
    """1 for x < 0, else 0 (selects Coulomb friction for negative velocity)."""

    def _latex(self, printer):
        return r"[%s < 0]" % printer._print(self.args[0])


@dataclass
class Dynamics:
    """Closed forms of the dynamics; every entry in canonical form over the parameter groups `groups`."""

    M: sp.Matrix
    C: sp.Matrix
    G: sp.Matrix
    F: sp.Matrix
    kinetic: sp.Expr
    potential: sp.Expr
    tau: sp.Matrix | None  # M qdd + C qd + G + F (None: not grouped, another formulation writes it)
    groups: ParameterGroups
    ring: tuple = ()  # (TrigRing, the polynomials of tau - F): the Lagrangian torque before grouping
    christoffel: list = ()  # C's entries as TrigRing polynomials (rows), before grouping

    def lagrangian_tau(self) -> sp.Matrix:
        """tau = M qdd + C qd + G + F in closed form (grouped on first use when the derivation did not)."""
        if self.tau is None:
            tr, tau = self.ring
            self.tau = sp.Matrix([self.groups.collect_ring(tr, d) for d in tau]) + self.F
        return self.tau


def friction(sym) -> sp.Matrix:
    """F(qd)_i = B_i G_i^2 qd_i + |G_i| (Tc_pos_i [qd_i > 0] + Tc_neg_i [qd_i < 0]) (n x 1)."""
    return sp.Matrix([sym.link(i, "B") * sym.link(i, "G") ** 2 * sym.qd[i]
                      + sp.Abs(sym.link(i, "G")) * (sym.link(i, "Tc_pos") * StepPos(sym.qd[i])
                                                    + sym.link(i, "Tc_neg") * StepNeg(sym.qd[i]))
                      for i in range(sym.n)])


def derive_dynamics(kin: Kinematics, progress=lambda msg: None, decide=None) -> Dynamics:
    """Stage 2: M, C, G, F, the energies and tau = M qdd + C qd + G + F of `kin`'s robot.

    M (n x n) = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i + diag(G_i^2 Jm_i) from the link
    Jacobians (`link_jacobians`); C (n x n) from the Christoffel symbols of M; G (n,) = dV/dq
    with V = -sum_i m_i g . p_ci; F (n,) = B G^2 qd + |G| (Tc_pos [qd > 0] + Tc_neg [qd < 0]);
    kinetic qd^T M qd / 2, potential V. Every entry is in TrigRing's canonical form with its
    compound parameter coefficients named once (`groups`: k0, k1, ...). `progress(msg)` is told
    each step. `decide(ring, tau_polynomials, F)`, if given, is asked before the closed forms are
    grouped whether tau's Lagrangian closed form is wanted (False: another formulation writes the
    torque; `Dynamics.lagrangian_tau()` still gives it on demand)."""
    sym, n = kin.sym, kin.sym.n
    variables = [*sym.q, *sym.qd, *sym.qdd]
    jac = [link_jacobians(kin, i) for i in range(n)]

    # potential energy in the world frame (base transform included)
    g = sp.Matrix(sym.gravity)
    Rb, tb = kin.base[:3, :3], kin.base[:3, 3]
    V = sp.Integer(0)
    for i in range(n):
        T = kin.frames[i + 1]
        r = sp.Matrix([sym.link(i, "rx"), sym.link(i, "ry"), sym.link(i, "rz")])
        p = tb + Rb * (T[:3, :3] * r + T[:3, 3])
        V += -sym.link(i, "m") * (g.T * p)[0, 0]

    # every product, sum and derivative below is sparse polynomial arithmetic (TrigRing)
    exprs = [e for Jv, Jw in jac for e in [*Jv, *Jw]] + [V]
    tr = TrigRing(exprs, variables, [*sym.params, *sorted(sym.consts, key=lambda s: s.name)])
    P = lambda e: tr.R.from_expr(sp.sympify(e))  # noqa: E731  a parameter expression as a coefficient

    # mass matrix from the kinetic energy of each link and rotor (upper triangle, then mirrored)
    M = [[{} for _ in range(n)] for _ in range(n)]
    for i, (Jv, Jw) in enumerate(jac):
        v = [[tr.from_expr(Jv[a, c]) for c in range(n)] for a in range(3)]
        w = [[tr.from_expr(Jw[a, c]) for c in range(n)] for a in range(3)]
        Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (sym.link(i, k) for k in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"))
        I = [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]
        Iw = [[tr.add(*[tr.scale(w[b][c], P(I[a][b])) for b in range(3)]) for c in range(n)] for a in range(3)]
        m = P(sym.link(i, "m"))
        for r in range(n):
            for c in range(r, n):
                lin = tr.add(*[tr.mul(v[a][r], v[a][c]) for a in range(3)])
                rot = tr.add(*[tr.mul(w[a][r], Iw[a][c]) for a in range(3)])
                M[r][c] = tr.add(M[r][c], tr.scale(lin, m), rot)
    for i in range(n):
        M[i][i] = tr.add(M[i][i], {(0,) * tr.nvars: P(sym.link(i, "G") ** 2 * sym.link(i, "Jm"))})
    for r in range(n):
        for c in range(r):
            M[r][c] = M[c][r]
    progress("mass matrix from the kinetic energy")

    # Coriolis and centrifugal matrix from the Christoffel symbols of M
    half = P(sp.Rational(1, 2))
    dM = [[[None] * n for _ in range(n)] for _ in range(n)]  # dM[i][r][c] = dM_rc / dq_i, M symmetric
    for i, qi in enumerate(sym.q):
        for r in range(n):
            for c in range(r, n):
                dM[i][r][c] = dM[i][c][r] = tr.diff(M[r][c], qi)
    minus = P(-1)
    gamma = {}  # Gamma_kij = Gamma_kji: each computed once
    for k in range(n):
        for i in range(n):
            for j in range(i, n):
                gamma[k, i, j] = gamma[k, j, i] = tr.scale(
                    tr.add(dM[i][k][j], dM[j][k][i], tr.scale(dM[k][i][j], minus)), half)
    C = [[tr.add(*[tr.times_var(gamma[k, i, j], sym.qd[i]) for i in range(n)]) for j in range(n)] for k in range(n)]
    Cqd = [tr.add(*[tr.times_var(C[k][j], sym.qd[j]) for j in range(n)]) for k in range(n)]
    progress("Coriolis matrix from the Christoffel symbols")

    Vd = tr.from_expr(V)
    Gd = [tr.diff(Vd, qi) for qi in sym.q]
    progress("gravity torque from the potential energy")

    F = friction(sym)
    KE = tr.scale(tr.add(*[tr.times_var(tr.times_var(M[r][c], sym.qd[r]), sym.qd[c]) for r in range(n) for c in range(n)]),
                  half)
    tau = [tr.add(*[tr.times_var(M[k][j], sym.qdd[j]) for j in range(n)], Cqd[k], Gd[k]) for k in range(n)]

    want_tau = True if decide is None else decide(tr, tau, F)
    groups = ParameterGroups()
    grouped = lambda d: groups.collect_ring(tr, d)  # noqa: E731
    Mg = sp.Matrix(n, n, lambda r, c: grouped(M[r][c]))
    Cg = sp.Matrix(n, n, lambda r, c: grouped(C[r][c]))
    Gg = sp.Matrix([grouped(d) for d in Gd])
    taug = sp.Matrix([grouped(d) for d in tau]) + F if want_tau else None
    KEg, Vg = grouped(KE), grouped(Vd)
    progress(f"parameters grouped: {len(groups.order)} groups")
    return Dynamics(M=Mg, C=Cg, G=Gg, F=F, kinetic=KEg, potential=Vg, tau=taug, groups=groups,
                    ring=(tr, tau), christoffel=C)
