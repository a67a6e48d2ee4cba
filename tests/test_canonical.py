"""derive/canonical.py on its own: TrigRing's arithmetic against sympy's, its canonical form
(sin^2 -> 1 - cos^2), derivatives, the from_expr/to_expr round trip, reduce_trig and
ParameterGroups. Random polynomials, compared by exact canonical equality or by evaluation at
random points (sympy's own arithmetic is the reference, never TrigRing's)."""
from __future__ import annotations

import random

import pytest
import sympy as sp

from scara_sym.derive.canonical import ParameterGroups, TrigRing, reduce_trig

q1, q2, qd1, qd2 = sp.symbols("q1 q2 qd1 qd2", real=True)
m, a, b = sp.symbols("m a b", real=True)
ANGLES = (q1, q2, q1 + q2, q1 - 2 * q2)
PLAIN = [qd1, qd2]
PARAMS = [m, a, b]
ALL = [q1, q2, qd1, qd2, m, a, b]


def random_poly(rng: random.Random, terms: int = 4) -> sp.Expr:
    """A sum of terms c * (parameter monomial) * sin/cos powers of the angles * velocity powers."""
    out = sp.Integer(0)
    for _ in range(terms):
        t = sp.Rational(rng.randint(-5, 5), rng.randint(1, 3))
        for p in PARAMS:
            t *= p ** rng.randint(0, 1)
        for ang in rng.sample(ANGLES, 2):
            t *= sp.sin(ang) ** rng.randint(0, 3) * sp.cos(ang) ** rng.randint(0, 2)
        for v in PLAIN:
            t *= v ** rng.randint(0, 2)
        out += t
    return out


def ring_for(*exprs) -> TrigRing:
    return TrigRing([*exprs, *(sp.sin(x) + sp.cos(x) for x in ANGLES)], PLAIN, PARAMS)


def random_case(seed: int, terms: int):
    """(rng, e, its ring, e in the ring) for one random polynomial."""
    rng = random.Random(seed)
    e = random_poly(rng, terms)
    tr = ring_for(e)
    return rng, e, tr, tr.from_expr(e)


def same_value(e1, e2, rng: random.Random, points: int = 4) -> bool:
    f1, f2 = (sp.lambdify(ALL, e, "math") for e in (e1, e2))
    for _ in range(points):
        vals = [rng.uniform(-2, 2) for _ in ALL]
        x, y = f1(*vals), f2(*vals)
        if abs(x - y) > 1e-9 * (1 + abs(x)):
            return False
    return True


def canonical(tr: TrigRing, d: dict) -> bool:
    """No sine above the first power, no zero coefficient."""
    return all(exps[s] <= 1 for exps in d for s, _ in tr.pairs) and all(d.values())


@pytest.mark.parametrize("seed", range(6))
def test_sum_product_scale_and_shift_agree_with_sympy(seed):
    rng = random.Random(seed)
    e1, e2 = random_poly(rng), random_poly(rng)
    tr = ring_for(e1, e2)
    d1, d2 = tr.from_expr(e1), tr.from_expr(e2)
    for got, want in ((tr.add(d1, d2), e1 + e2), (tr.mul(d1, d2), e1 * e2),
                      (tr.scale(d1, a - 2 * m), (a - 2 * m) * e1), (tr.times_var(d2, qd1), qd1 * e2)):
        assert canonical(tr, got)
        assert same_value(tr.to_expr(got), want, rng), (seed, want)
    # the canonical form is unique: the product computed both ways is the same dict
    assert tr.mul(d1, d2) == tr.mul(d2, d1) == tr.from_expr(sp.expand(e1 * e2))


@pytest.mark.parametrize("seed", range(6))
def test_derivatives_agree_with_sympy(seed):
    rng, e, tr, d = random_case(100 + seed, terms=5)
    for v in (q1, q2, qd1):
        got = tr.diff(d, v)
        assert canonical(tr, got)
        assert same_value(tr.to_expr(got), sp.diff(e, v), rng), (seed, v)
    # a symbol the polynomial does not depend on: zero
    assert tr.diff(d, sp.Symbol("q9", real=True)) == {}


def test_sin_squared_is_written_one_minus_cos_squared():
    tr = ring_for()
    s, c = sp.sin(q1 + q2), sp.cos(q1 + q2)
    assert tr.from_expr(s**2) == tr.from_expr(1 - c**2)
    assert tr.from_expr(s**2 + c**2) == tr.from_expr(sp.Integer(1))
    assert tr.from_expr(s**2 + c**2 - 1) == {}
    # sin^3 = sin (1 - cos^2): the odd power keeps one sine
    assert tr.to_expr(tr.from_expr(s**3)) == sp.expand(s - s * c**2)
    assert reduce_trig(m * sp.sin(q2) ** 2 + m * sp.cos(q2) ** 2, [q2]) == m
    assert reduce_trig(sp.sin(q1) ** 2, [q1]) == reduce_trig(1 - sp.cos(q1) ** 2, [q1])


@pytest.mark.parametrize("seed", range(5))
def test_from_expr_and_to_expr_round_trip(seed):
    rng, e, tr, d = random_case(200 + seed, terms=6)
    assert same_value(tr.to_expr(d), e, rng)
    assert tr.from_expr(tr.to_expr(d)) == d  # canonical in, the same canonical out
    # reduce_trig is the same canonical form as an expression
    r = reduce_trig(e, [q1, q2, qd1, qd2])
    assert same_value(r, e, rng)
    assert reduce_trig(r, [q1, q2, qd1, qd2]) == r


def test_floats_and_numeric_trig_are_coefficients():
    e = sp.Float(0.25) * sp.cos(q1) * sp.sin(sp.Rational(1, 3)) + sp.sqrt(2) * sp.sin(q1) ** 2
    tr = TrigRing([e], [], [])
    assert tr.domain == sp.RR
    assert same_value(tr.to_expr(tr.from_expr(e)), e, random.Random(0))


def test_parameter_groups_name_each_compound_coefficient_once():
    g = ParameterGroups()
    assert g.name(sp.Integer(3)) == 3 and g.name(2 * m) == 2 * m and g.name(m * a**2) == m * a**2
    k = g.name(m * a + b)
    assert k == sp.Symbol("k0", real=True)
    assert g.name(2 * m * a + 2 * b) == 2 * k  # the content comes out, the group is reused
    assert g.name(-m * a - b) == -k
    assert g.name(m + b) == sp.Symbol("k1", real=True)
    assert g.substitution() == {sp.Symbol("k0", real=True): m * a + b, sp.Symbol("k1", real=True): m + b}
    tr = TrigRing([sp.cos(q2)], [], PARAMS)
    d = tr.from_expr((m * a + b) * sp.cos(q2) + 2 * m * a + 2 * b)
    assert g.collect_ring(tr, d) == k * sp.cos(q2) + 2 * k
