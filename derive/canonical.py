"""Canonical forms that keep the dynamics small: trigonometric polynomials and parameter groups.

An expression of the dynamics is a polynomial in the sines and cosines of the joint angles,
the prismatic joint positions, the velocities and accelerations, with coefficients that
depend on the parameters alone. `reduce_trig` brings it to one canonical form (sin^2 replaced
by 1 - cos^2, like terms collected), which cancels what blanket `simplify` would be asked to
find, at a small fraction of its cost. `ParameterGroups` then names each compound coefficient
once (k0, k1, ...): M11 = k0 + k1 cos q2 reads like the textbook and costs two operations once
the numbers are in.
"""
from __future__ import annotations

from functools import cmp_to_key
from operator import add as _add_exponents

import sympy as sp


def reduce_trig(e: sp.Expr, variables) -> sp.Expr:
    """e in canonical trigonometric-polynomial form (sin^2 -> 1 - cos^2, like terms collected).

    The variables that occur outside sines and cosines (prismatic joints, velocities) are
    polynomial generators; every other symbol is a parameter of the coefficients.
    """
    e = sp.sympify(e)
    if e == 0:
        return sp.Integer(0)
    free = e.free_symbols
    plain = [v for v in variables if v in free]
    in_args = set().union(*(a.args[0].free_symbols for a in e.atoms(sp.sin, sp.cos)))
    params = sorted(free - set(plain) - in_args, key=lambda x: x.name)
    tr = TrigRing([e], plain, params)
    return tr.to_expr(tr.from_expr(e))


_SORT_KEY = cmp_to_key(sp.Basic.compare)  # the order sympy keeps the arguments of a sum or product in


def _term(coeff, factors: tuple) -> sp.Expr:
    """coeff * prod(factors) as sympy's Mul would build it, without its general flattening: `coeff` is
    (expression, its number, its other factors: parameters or a group), `factors` the powers of
    distinct generators of a monomial, so no two factors share a base and nothing combines; the
    factors are put in sympy's canonical order, the number first (the same expression, built in a
    fraction of the time)."""
    expr, num, rest = coeff
    if not factors:
        return expr
    args = sorted([*rest, *factors], key=_SORT_KEY)
    if num != 1:
        args.insert(0, num)
    return args[0] if len(args) == 1 else sp.Mul._from_args(args)


def _sum(terms: list) -> sp.Expr:
    """The sum of terms with pairwise different non-numeric parts (distinct monomials) as sympy's Add
    would build it: a number first, the other terms in canonical order, nothing to combine."""
    terms = [t for t in terms if t != 0]
    if len(terms) < 2:
        return terms[0] if terms else sp.Integer(0)
    nums = [t for t in terms if t.is_Number]
    rest = sorted((t for t in terms if not t.is_Number), key=_SORT_KEY)
    if len(nums) > 1:
        return sp.Add(*terms)
    args = nums + rest if nums else rest
    return sp.Add._from_args(args)


def collect_trig(e: sp.Expr) -> sp.Expr:
    """The terms of an expanded sum grouped by their trigonometric factor, sum_m trig_m * (sum of its
    coefficients), so each trig monomial is multiplied once: the same expression as
    sp.Add(*[trig_m * sp.Add(*coefficients_m)]) in the order of sp.default_sort_key of trig_m, built
    from the canonically ordered arguments without re-flattening (every term of an expanded
    polynomial is a number times distinct factors, so a sub-list of its arguments is canonical too)."""
    if not e.atoms(sp.sin, sp.cos):
        return e
    groups: dict = {}
    for term in sp.Add.make_args(e):
        trig, rest = [], []
        for f in sp.Mul.make_args(term):
            (trig if isinstance(f.as_base_exp()[0], (sp.sin, sp.cos)) else rest).append(f)
        key = trig[0] if len(trig) == 1 else sp.Mul._from_args(trig) if trig else sp.Integer(1)
        groups.setdefault(key, []).append((term, rest))
    out = []
    for key, items in sorted(groups.items(), key=lambda kv: sp.default_sort_key(kv[0])):
        if len(items) == 1:  # trig * (one coefficient) is the term itself
            term, _ = items[0]
            out.append(term)
            continue
        coeffs = [r[0] if len(r) == 1 else sp.Mul._from_args(r) if r else sp.Integer(1) for _, r in items]
        inner = _sum(coeffs)
        if key == 1:
            out.extend(sp.Add.make_args(inner))
        elif inner.is_Add:
            out.append(sp.Mul._from_args(sorted([*sp.Mul.make_args(key), inner], key=_SORT_KEY)))
        else:
            out.append(key * inner)
    return _sum(out)


class ParameterGroups:
    """Names compound parameter coefficients once: k_j = (polynomial in parameters)."""

    def __init__(self, prefix: str = "k"):
        self.prefix = prefix
        self.defs: dict[sp.Expr, sp.Symbol] = {}
        self.order: list[tuple[sp.Symbol, sp.Expr]] = []
        self._ring_memo: dict = {}  # coefficient polynomial -> its named form (collect_ring)

    def name(self, coeff: sp.Expr) -> sp.Expr:
        """coeff as (number) * (a group symbol, a single parameter or 1)."""
        content, prim = sp.expand(coeff).as_content_primitive()
        if prim.could_extract_minus_sign():
            content, prim = -content, -prim
        if prim.is_Atom or (prim.is_Mul and all(f.is_Atom or f.is_Pow for f in prim.args)):
            return content * prim  # a number, a symbol or a monomial of symbols: no group needed
        if prim not in self.defs:
            s = sp.Symbol(f"{self.prefix}{len(self.order)}", real=True)
            self.defs[prim] = s
            self.order.append((s, prim))
        return content * self.defs[prim]

    def collect_ring(self, tr: "TrigRing", d: dict) -> sp.Expr:
        """A TrigRing polynomial as an expression, every compound coefficient replaced by its group
        (memoised on the coefficient polynomial: the same coefficients recur across entries)."""
        memo = self._ring_memo
        terms = []
        for k, c in sorted(d.items()):
            if not c:
                continue
            if c not in memo:
                coeff = self.name(c.as_expr())
                num, rest = coeff.as_coeff_Mul()
                memo[c] = (coeff, num, [] if rest == 1 else list(sp.Mul.make_args(rest)))
            terms.append(_term(memo[c], tr.monomial_factors(k)))
        return _sum(terms)

    def substitution(self) -> dict[sp.Symbol, sp.Expr]:
        return {s: e for s, e in self.order}


# ---------------------------------------------------------------------------------------------
# fast arithmetic: trigonometric polynomials as dicts over a ring of parameters


class TrigRing:
    """Polynomials in sin/cos of angle atoms and plain variables, coefficients polynomials in the
    parameters (sympy's sparse PolyRing: dictionaries of exponent tuples, no expression trees).

    A polynomial is a dict {exponents over `gens`: coefficient (PolyElement)}. Products reduce
    sin(a)^2 -> 1 - cos(a)^2, which makes the form canonical; derivatives follow the chain rule
    on the atoms (every angle is linear in the joint variables). This is the same canonical form
    as `reduce_trig`, at a small fraction of the cost of sympy expression arithmetic.
    """

    def __init__(self, exprs, variables, parameters):
        from sympy.polys.rings import ring

        atoms: set = set()
        for e in exprs:
            atoms |= sp.sympify(e).atoms(sp.sin, sp.cos)
        args = sorted({a.args[0] for a in atoms}, key=sp.default_sort_key)
        self.args = args
        self.gens: list[sp.Expr] = []
        for a in args:
            self.gens += [sp.sin(a), sp.cos(a)]
        self.plain = list(variables)
        self.gens += self.plain
        self.index = {g: k for k, g in enumerate(self.gens)}
        self.pairs = [(2 * k, 2 * k + 1) for k in range(len(args))]
        floats = any(e.atoms(sp.Float) for e in map(sp.sympify, exprs))
        irrational = any(not a.is_Rational for e in map(sp.sympify, exprs) for a in e.atoms(sp.Pow) if a.is_number)
        domain = sp.RR if (floats or irrational) else sp.QQ
        self.params = list(parameters)
        self.R, *_ = ring(self.params, domain)
        self.domain = domain
        self.nvars = len(self.gens)

    # -- conversion ----------------------------------------------------------------------------
    def from_expr(self, e) -> dict:
        """e (a polynomial in the generators' sines, cosines and plain variables, coefficients in
        the parameters; sines and cosines of numbers count as coefficients) as a canonical dict."""
        e = sp.expand(e)
        out: dict = {}
        for term in sp.Add.make_args(e):
            if term == 0:
                continue
            exps = [0] * self.nvars
            coeff = []
            for f in sp.Mul.make_args(term):
                base, ex = f.as_base_exp()
                if base in self.index and ex.is_Integer and ex > 0:
                    exps[self.index[base]] += int(ex)
                elif isinstance(base, (sp.sin, sp.cos)) and base.args[0].is_number:
                    coeff.append(f.evalf(17) if self.domain == sp.RR else f)
                else:
                    coeff.append(f)
            c = self.R.from_expr(sp.Mul(*coeff)) if coeff else self.R.one
            key = tuple(exps)
            out[key] = out.get(key, self.R.zero) + c
        return self.reduce(out)

    def to_expr(self, d: dict) -> sp.Expr:
        """The sympy expression of a polynomial dict: sum of coefficient * monomial."""
        return sp.Add(*[c.as_expr() * self.monomial(k) for k, c in sorted(d.items()) if c])

    def monomial(self, exps) -> sp.Expr:
        """prod_k gens[k]^exps[k]."""
        return sp.Mul(*self.monomial_factors(exps))

    def monomial_factors(self, exps) -> tuple:
        """The factors gens[k]^exps[k] of a monomial (memoised: monomials recur across the entries)."""
        memo = self.__dict__.setdefault("_factors", {})
        if exps not in memo:
            memo[exps] = tuple(g ** k for g, k in zip(self.gens, exps) if k)
        return memo[exps]

    # -- arithmetic ----------------------------------------------------------------------------
    def reduce(self, d: dict) -> dict:
        """d in canonical form: every sin(a)^2 replaced by 1 - cos(a)^2, zero terms dropped."""
        out: dict = {}
        stack = list(d.items())
        pairs = self.pairs
        while stack:
            exps, c = stack.pop()
            if not c:
                continue
            for si, ci in pairs:
                if exps[si] >= 2:
                    a = list(exps)
                    a[si] -= 2
                    b = list(a)
                    b[ci] += 2
                    stack.append((tuple(a), c))
                    stack.append((tuple(b), -c))
                    break
            else:
                out[exps] = out[exps] + c if exps in out else c
        return {k: v for k, v in out.items() if v}

    @staticmethod
    def add(*ds: dict) -> dict:
        """The sum of polynomials (canonical in, canonical out)."""
        out: dict = {}
        for d in ds:
            for k, v in d.items():
                out[k] = out[k] + v if k in out else v
        return {k: v for k, v in out.items() if v}

    def scale(self, d: dict, c) -> dict:
        """c d, c a parameter expression or a ring element."""
        c = self.R.from_expr(sp.sympify(c)) if not hasattr(c, "ring") else c
        return {k: v * c for k, v in d.items() if v * c}

    def mul(self, a: dict, b: dict) -> dict:
        """The product a b in canonical form."""
        out: dict = {}
        for ka, va in a.items():
            for kb, vb in b.items():
                k = tuple(map(_add_exponents, ka, kb))
                v = va * vb
                out[k] = out[k] + v if k in out else v
        return self.reduce(out)

    def times_var(self, d: dict, v: sp.Symbol) -> dict:
        """d times a plain variable (a velocity or an acceleration): an exponent shift."""
        j = self.index[v]
        out = {}
        for k, c in d.items():
            kk = list(k)
            kk[j] += 1
            out[tuple(kk)] = c
        return out

    def _rate(self, k: int, v: sp.Symbol):
        """d(angle atom k)/dv as a ring element (memoised: angles are linear in the joint variables)."""
        memo = self.__dict__.setdefault("_rates", {})
        key = (k, v)
        if key not in memo:
            rate = sp.diff(self.args[k], v)
            memo[key] = self.R.from_expr(sp.sympify(rate)) if rate != 0 else None
        return memo[key]

    def diff(self, d: dict, v: sp.Symbol) -> dict:
        """d/dv with every angle atom linear in the joint variables."""
        out: dict = {}
        for exps, c in d.items():
            for k, e in enumerate(exps):
                if not e:
                    continue
                g = self.gens[k]
                if k < 2 * len(self.args):
                    rate = self._rate(k // 2, v)
                    if not rate:
                        continue
                    factor = c * rate * e
                    base = list(exps)
                    base[k] -= 1
                    other = k + 1 if k % 2 == 0 else k - 1  # sin' = cos, cos' = -sin
                    base[other] += 1
                    if k % 2 == 1:
                        factor = -factor
                elif g == v:
                    factor = c * e
                    base = list(exps)
                    base[k] -= 1
                else:
                    continue
                key = tuple(base)
                out[key] = out[key] + factor if key in out else factor
        return self.reduce(out)


def ring_value(c, point) -> float:
    """A polynomial-ring element (its terms(): exponent tuples and coefficients) at a point of its
    generators, in floats."""
    total = 0.0
    for exps, coeff in c.terms():
        t = float(coeff)
        for x, e in zip(point, exps):
            if e:
                t *= x ** e
        total += t
    return total
