"""Identity checks of the derivation at random points, in exact arithmetic (or floats where the robot
file's numbers are not exact).

Every closed form of the dynamics is a polynomial in the sines and cosines of the joint angles,
the prismatic joint positions, velocities, accelerations, parameters and lengths (with rational
coefficients when the D-H twists are multiples of pi/2 and the base is exact). Two such forms are
the same function exactly when their difference vanishes on the torus c_i^2 + s_i^2 = 1. Expanding
both and comparing symbolically is what made the checks the slowest stage at six joints; instead
`ModularPoint` evaluates them at random points of that variety in the prime field GF(P),
P = 2^61 - 1: each angle is a random point (c, s) = ((1 - t^2), 2 t) / (1 + t^2) of the unit circle
(P = 3 mod 4, so 1 + t^2 != 0 and the field holds i with i^2 = -1 for sums of angles), every other
symbol a random residue. The arithmetic is exact (no round-off, no tolerance). By the
Schwartz-Zippel lemma a difference that is not identically zero (a rational function of the t's
and the other symbols of total degree d) vanishes at a random point with probability at most d / P,
below 1e-15 for the degrees of these arms (d < 10^3): two independent points make a false pass
less likely than 1e-30. This is a randomized proof of the identity, not a numerical comparison.

Where the robot file has numbers that are not exact (a twist of 0.3 rad, a base rotated by an
irrational angle: sympy Floats in the expressions), `FloatPoint` does the same at random real
points in float arithmetic, with a relative tolerance (round-off terms remain): a strong test.

A point also gives time derivatives along q' = qd (`dual`: forward-mode differentiation in the
same arithmetic), which the skew-symmetry of dM/dt - 2C needs.
"""
from __future__ import annotations

import hashlib
import math
import random

import sympy as sp

from scara_sym.errors import DerivationError

#: the prime of the modular checks (a Mersenne prime, = 3 mod 4)
P = (1 << 61) - 1


class NotExact(Exception):
    """The expression holds a number that has no exact value in GF(P) (a Float, an irrational root)."""


def _angle_terms(arg: sp.Expr, q: list[sp.Symbol]):
    """arg = sum_j c_j q_j + r pi/2 with integers c_j, r: ({j: c_j}, r); NotExact otherwise."""
    arg = sp.expand(arg)
    coeffs, rest = {}, sp.Integer(0)
    for term in sp.Add.make_args(arg):
        hit = [j for j, s in enumerate(q) if term.has(s)]
        if len(hit) == 1:
            c = term / q[hit[0]]
            if not c.is_Integer:
                raise NotExact(arg)
            coeffs[hit[0]] = coeffs.get(hit[0], 0) + int(c)
        elif not hit:
            rest += term
        else:
            raise NotExact(arg)
    r = rest / (sp.pi / 2)
    if not r.is_Integer:
        raise NotExact(arg)
    return coeffs, int(r)


class _Point:
    """Shared evaluation: values of symbols, memoised evaluation of sympy expressions, and their
    time derivative along (q' = qd, qd' = qdd) by dual numbers (dual())."""

    def __init__(self, sym, rng: random.Random, defs=()):
        self.sym = sym
        self.q = list(sym.q)
        self.rate = {q: qd for q, qd in zip(sym.q, sym.qd)}  # dq/dt
        self.vals: dict = {}
        self.memo: dict = {}
        self.dmemo: dict = {}
        self.rng = rng
        self.angle = [self.unit_circle() for _ in self.q]  # (c, s) per joint variable
        for s in [*sym.q, *sym.qd, *sym.qdd, *sym.params, *sym.consts]:
            self.vals[s] = self.random()
        for s, e in defs:  # named subexpressions (parameter groups, program intermediates)
            self.define(s, e)

    def fork(self) -> "_Point":
        """A copy that can take other definitions of the same names (another program's intermediates)."""
        import copy

        other = copy.copy(self)
        other.vals, other.memo, other.dmemo = dict(self.vals), dict(self.memo), dict(self.dmemo)
        return other

    def define(self, s: sp.Symbol, e: sp.Expr) -> None:
        self.vals[s] = self.value(e)

    # -- evaluation --------------------------------------------------------------------------------
    def value(self, e):
        memo = self.memo
        if e in memo:
            return memo[e]
        if e in self.vals:
            return self.vals[e]
        if e.is_Add:
            v = self.zero
            for a in e.args:
                v = self.add(v, self.value(a))
        elif e.is_Mul:
            v = self.one
            for a in e.args:
                v = self.mul(v, self.value(a))
        elif e.is_Pow:
            b, x = e.args
            if not x.is_Integer:
                v = self.number(e)
            else:
                v = self.power(self.value(b), int(x))
        elif isinstance(e, (sp.sin, sp.cos)):
            c, s = self.trig(e.args[0])
            v = s if isinstance(e, sp.sin) else c
        elif e.is_Number or e.is_NumberSymbol:
            v = self.number(e)
        elif isinstance(e, sp.Function):  # Abs, StepPos, StepNeg: a consistent random value per argument
            v = self.opaque(type(e).__name__, [self.value(a) for a in e.args])
        elif e.is_Symbol:
            raise KeyError(f"no value for the symbol {e}")
        else:
            raise NotExact(e)
        memo[e] = v
        return v

    def dual(self, e):
        """d e / dt along q' = qd (every other symbol constant), memoised; (value, derivative)."""
        dm = self.dmemo
        if e in dm:
            return dm[e]
        if e in self.rate:
            r = (self.value(e), self.vals[self.rate[e]])
        elif e.is_Add:
            v, d = self.zero, self.zero
            for a in e.args:
                av, ad = self.dual(a)
                v, d = self.add(v, av), self.add(d, ad)
            r = (v, d)
        elif e.is_Mul:
            v, d = self.one, self.zero
            for a in e.args:
                av, ad = self.dual(a)
                v, d = self.mul(v, av), self.add(self.mul(d, av), self.mul(v, ad))
            r = (v, d)
        elif e.is_Pow and e.args[1].is_Integer:
            b, k = self.dual(e.args[0]), int(e.args[1])
            r = (self.power(b[0], k), self.mul(self.mul(self.number(sp.Integer(k)), self.power(b[0], k - 1)), b[1]))
        elif isinstance(e, (sp.sin, sp.cos)):
            c, s = self.trig(e.args[0])
            rate = self.dual(e.args[0])[1]
            r = (s, self.mul(c, rate)) if isinstance(e, sp.sin) else (c, self.neg(self.mul(s, rate)))
        else:  # free of the joint variables: a constant
            if e.free_symbols & set(self.q):
                raise NotExact(e)
            r = (self.value(e), self.zero)
        dm[e] = r
        return r


class ModularPoint(_Point):
    """A random point in GF(P) (module docstring); values are ints in [0, P)."""

    zero, one = 0, 1

    def random(self) -> int:
        return self.rng.randrange(1, P)

    def unit_circle(self):
        t = self.random()
        inv = pow(1 + t * t, P - 2, P)
        return (1 - t * t) * inv % P, 2 * t * inv % P

    @staticmethod
    def add(a, b):
        return (a + b) % P

    @staticmethod
    def mul(a, b):
        return a * b % P

    @staticmethod
    def neg(a):
        return -a % P

    @staticmethod
    def power(a, k):
        if k < 0:
            if a == 0:
                raise ZeroDivisionError("a random point hit a pole")
            return pow(pow(a, P - 2, P), -k, P)
        return pow(a, k, P)

    @staticmethod
    def number(e):
        if e.is_Integer:
            return int(e) % P
        if e.is_Rational:
            return int(e.p) * pow(int(e.q), P - 2, P) % P
        raise NotExact(e)

    @staticmethod
    def opaque(name, args):
        h = hashlib.sha256((name + ":" + ",".join(map(str, args))).encode()).digest()
        return int.from_bytes(h[:8], "big") % P

    def trig(self, arg):
        """(cos arg, sin arg) through the unit complex numbers c + i s of GF(P^2)."""
        coeffs, r = _angle_terms(arg, self.q)
        z = [(1, 0), (0, 1), (P - 1, 0), (0, P - 1)][r % 4]  # i^r

        def times(a, b):
            return ((a[0] * b[0] - a[1] * b[1]) % P, (a[0] * b[1] + a[1] * b[0]) % P)

        for j, k in coeffs.items():
            c, s = self.angle[j]
            w = (c, s) if k > 0 else (c, (-s) % P)
            for _ in range(abs(k)):
                z = times(z, w)
        return z

    @staticmethod
    def is_zero(v, scale=None) -> bool:
        return v % P == 0


class FloatPoint(_Point):
    """A random real point (angles uniform, other symbols in [0.5, 1.5]); float arithmetic."""

    zero, one = 0.0, 1.0

    def random(self) -> float:
        return self.rng.uniform(0.5, 1.5)

    def unit_circle(self):
        a = self.rng.uniform(-math.pi, math.pi)
        return math.cos(a), math.sin(a)

    @staticmethod
    def add(a, b):
        return a + b

    @staticmethod
    def mul(a, b):
        return a * b

    @staticmethod
    def neg(a):
        return -a

    @staticmethod
    def power(a, k):
        return a ** k

    @staticmethod
    def number(e):
        return float(e)

    @staticmethod
    def opaque(name, args):
        h = hashlib.sha256((name + ":" + ",".join(f"{a:.6e}" for a in args)).encode()).digest()
        return 0.5 + int.from_bytes(h[:4], "big") / 2 ** 32

    def trig(self, arg):
        a = self.value(arg) if not arg.free_symbols & set(self.q) else None
        if a is None:  # a linear combination of the joint angles plus a constant
            angle = sum(float(sp.expand(arg).coeff(q)) * math.atan2(s, c) for q, (c, s) in zip(self.q, self.angle))
            const = sp.expand(arg).subs({q: 0 for q in self.q})
            a = angle + float(const)
        return math.cos(a), math.sin(a)


def points_for(sym, exprs, defs=(), count: int = 2, seed: int = 0):
    """`count` random points for checking identities among `exprs`: ModularPoints when every number in
    them is exact, else FloatPoints. Returns (points, exact: bool)."""
    rng = random.Random(seed)
    try:
        pts = [ModularPoint(sym, rng, defs) for _ in range(count)]
        for pt in pts:
            for e in exprs:
                pt.value(e)
        return pts, True
    except NotExact:
        rng = random.Random(seed)
        return [FloatPoint(sym, rng, defs) for _ in range(count)], False


def check_derivation(d, points: int = 2) -> str:
    """Refuse a derivation whose M is not symmetric, whose dM/dt - 2C is not skew-symmetric, or
    where M qdd + C qd + G + F differs from a formulation of tau: the Lagrangian closed form (when
    grouped) and every recursive Newton-Euler program, an independent derivation of the same torque;
    the Newton-Euler programs of M and of C must give the Lagrangian M and C entry by entry.

    M's symmetry is structural (the same expression). The identities are checked at `points`
    random points (derive/probe.py): in exact arithmetic modulo the prime 2^61 - 1 on the torus
    cos^2 + sin^2 = 1 when the closed forms hold exact numbers only (a randomized proof, by the
    Schwartz-Zippel lemma a false pass has probability below 1e-15 per point), else in floats at
    random real points with a tolerance of 1e-9 of the size of M (a strong test; round-off terms of
    float constants remain). dM/dt comes by forward differentiation in the same arithmetic. Returns
    which ("exact, modulo 2^61 - 1, 2 random points" or "floating point, ...")."""
    sym, dyn, n, name = d.sym, d.dyn, d.spec.n, d.spec.name
    for r in range(n):
        for c in range(r + 1, n):
            if dyn.M[r, c] != dyn.M[c, r] and sp.expand(dyn.M[r, c] - dyn.M[c, r]) != 0:
                raise DerivationError(f"{name}: M is not symmetric at ({r + 1}, {c + 1})")
    closed = [*dyn.M, *dyn.C, *dyn.G, *dyn.F] + ([*dyn.tau] if dyn.tau is not None else [])
    pts, exact = points_for(sym, closed, defs=dyn.groups.order, count=points)
    how = (f"exact, modulo 2^61 - 1, {points} random points" if exact
           else f"floating point, {points} random points, relative 1e-9")
    for k, pt in enumerate(pts):
        M = [[pt.value(dyn.M[r, c]) for c in range(n)] for r in range(n)]
        scale = 1.0 if exact else 1.0 + max(abs(x) for row in M for x in row)

        def differ(a, b):
            return (a - b) % P != 0 if exact else abs(a - b) > 1e-9 * scale

        def show(a, b):
            return "differs at a random point (exact arithmetic)" if exact else f"differs by {abs(a - b):.3g}"

        dM = [[pt.dual(dyn.M[r, c])[1] for c in range(n)] for r in range(n)]
        C = [[pt.value(dyn.C[r, c]) for c in range(n)] for r in range(n)]
        for r in range(n):
            for c in range(r, n):
                s_rc = pt.add(dM[r][c], pt.mul(pt.number(sp.Integer(-2)), C[r][c]))
                s_cr = pt.add(dM[c][r], pt.mul(pt.number(sp.Integer(-2)), C[c][r]))
                if differ(pt.add(s_rc, s_cr), pt.zero):
                    raise DerivationError(f"{name}: dM/dt - 2C is not skew-symmetric at ({r + 1}, {c + 1}): S + S^T "
                                          + show(pt.add(s_rc, s_cr), pt.zero))
        qd = [pt.vals[s] for s in sym.qd]
        qdd = [pt.vals[s] for s in sym.qdd]
        lhs = []
        for r in range(n):
            v = pt.add(pt.value(dyn.G[r]), pt.value(dyn.F[r]))
            for c in range(n):
                v = pt.add(v, pt.add(pt.mul(M[r][c], qdd[c]), pt.mul(C[r][c], qd[c])))
            lhs.append(v)
        for programs, want, label in ((d.mass_programs, M, ("M", "Lagrangian M")),
                                      (getattr(d, "coriolis_programs", {}), C, ("C", "Lagrangian (Christoffel) C"))):
            for form, prog in programs.items():
                local = pt.fork()
                for s, e in prog.assignments:
                    local.define(s, e)
                for r in range(n):
                    for c in range(n):
                        got = local.value(prog.outputs[r, c])
                        if differ(got, want[r][c]):
                            raise DerivationError(f"{name}: {label[0]}_{r + 1}{c + 1} of the Newton-Euler program "
                                                  f"({form}) differs from the {label[1]}: " + show(got, want[r][c]))
        forms = {f"newton_euler_{form}": prog for form, prog in d.programs.items()}
        if dyn.tau is not None:
            forms["lagrangian"] = None
        for label, prog in forms.items():
            if prog is None:
                got = [pt.value(e) for e in dyn.tau]
            else:
                local = pt.fork()
                for s, e in prog.assignments:
                    local.define(s, e)
                got = [local.value(e) for e in prog.outputs]
            for r in range(n):
                if differ(got[r], lhs[r]):
                    raise DerivationError(f"{name}: tau_{r + 1} of the {label.replace('_', ' ')} formulation differs "
                                          f"from (M qdd + C qd + G + F)_{r + 1}: " + show(got[r], lhs[r]))
    return how
