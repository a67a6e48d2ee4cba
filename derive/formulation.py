"""Which formulation writes the inverse dynamics (and so the torque part of the forward dynamics):
the Lagrangian closed form or the recursive Newton-Euler program, decided by CasADi instruction count.

    choice = choose_inverse_dynamics(spec, sym, rne_programs, tr, tau_ring)

Counted with the robot file's numbers folded in, as `functions()` builds them:

* a recursive Newton-Euler program (derive/rne.py): exactly what the writer will emit (its builder
  source, executed with the module's helpers);
* the Lagrangian tau = M qdd + C qd + G + F: its polynomials (TrigRing dicts, before the parameter
  groups are named) built into CasADi directly, grouped by trigonometric factor as the writer groups
  them, with CasADi's common-subexpression elimination but not sympy's. That is a cheap estimate
  (sympy's CSE in the writer finds a little more: the tutorial SCARA's estimate is about 1.1 x its
  written count); when it comes within `CLOSE` of the best program's count, the Lagrangian closed
  form is grouped and written as usual and its written count decides. When even a lower bound of it
  (`ring_terms`: one addition per term) is CLOSE x the program's count, the estimate is not built
  (at seven joints it is some 50,000 instructions, seconds of work) and the bound is recorded.

The choice and every count go into the manifest (`formulation`).
"""
from __future__ import annotations

import sympy as sp

from .canonical import ring_value

#: a Lagrangian estimate below CLOSE x the best program's count is refined to the written count
CLOSE = 2.0


def _helpers_namespace(sym):
    import math

    import casadi as ca

    from .module_template import RUNTIME_HELPERS

    ns = {"ca": ca, "math": math}
    exec(RUNTIME_HELPERS, ns)  # _matrix, _gt0, _lt0: the generated module's own helpers
    for s, v in sym.consts.items():
        ns[s.name] = float(v)
    return ns


def builder_count(source: str, name: str, inputs: list[str], spec, sym, groups=()) -> int:
    """CasADi instructions of a builder's source (python_writer.builder_source) with the robot file's
    numbers folded in, as the generated module's `functions()` builds it."""
    return int(builder_function(source, name, inputs, spec, sym, groups).n_instructions())


def builder_function(source: str, name: str, inputs: list[str], spec, sym, groups=()):
    """The casadi.Function of a builder's source with the robot file's numbers folded in."""
    import casadi as ca

    ns = _helpers_namespace(sym)
    p = tuple(float(x) for x in spec.params())
    values = {s: float(v) for s, v in zip(sym.params, p)}
    values.update({s: float(v) for s, v in sym.consts.items()})
    k = [float(e.xreplace(values)) for _, e in groups]
    exec(source, ns)
    args = {"q": ca.SX.sym("q", spec.n), "qd": ca.SX.sym("qd", spec.n), "qdd": ca.SX.sym("qdd", spec.n)}
    outs = ns["_" + name](*[args[i] for i in inputs], p, k)
    return ca.Function(name, [args[i] for i in inputs], outs, {"cse": True})


def to_sx(e: sp.Expr, env: dict):
    """A sympy expression of the dynamics (sums, products, integer powers, sin, cos, Abs and the Coulomb
    steps) as CasADi SX arithmetic, its symbols taken from `env` (SX or numbers)."""
    import casadi as ca

    from .dynamics import StepNeg, StepPos

    if e in env:
        return env[e]
    if e.is_Number:
        return float(e)
    args = [to_sx(a, env) for a in e.args]
    if e.is_Add:
        out = 0
        for a in args:
            out = out + a
        return out
    if e.is_Mul:
        out = 1
        for a in args:
            out = out * a
        return out
    if e.is_Pow and e.args[1].is_Integer:
        return args[0] ** int(e.args[1])
    table = {sp.sin: ca.sin, sp.cos: ca.cos, sp.Abs: abs, StepPos: lambda x: x > 0, StepNeg: lambda x: x < 0}
    if type(e) in table:
        return table[type(e)](*args)
    raise TypeError(f"to_sx: no CasADi form for {type(e).__name__}")


def _numeric_coefficients(spec, sym, tr):
    """coefficient (PolyElement) -> its value with the robot file's numbers, memoised."""
    numbers = {s: float(v) for s, v in zip(sym.params, spec.params())}
    numbers.update({s: float(v) for s, v in sym.consts.items()})
    ring_values = [numbers.get(s, 0.0) for s in tr.params]
    memo: dict = {}

    def coeff(c):
        if c not in memo:
            memo[c] = ring_value(c, ring_values)
        return memo[c]

    return coeff


def ring_terms(spec, sym, tr, polys) -> int:
    """The number of terms of the polynomials `polys` whose coefficient is not zero with the robot file's
    numbers, less one per polynomial: a lower bound of the instructions of any form that adds them up
    (each term, after the first of its polynomial, costs at least the addition that takes it in)."""
    coeff = _numeric_coefficients(spec, sym, tr)
    return sum(max(0, sum(1 for c in d.values() if coeff(c) != 0.0) - 1) for d in polys)


def ring_count(spec, sym, tr, polys, friction) -> int:
    """CasADi instructions of the polynomials `polys` (TrigRing dicts) plus `friction` (sympy) with the
    robot file's numbers folded in, each grouped by trigonometric factor (module docstring)."""
    import casadi as ca

    n = spec.n
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    env = {}
    for i in range(n):
        env[sym.q[i]], env[sym.qd[i]], env[sym.qdd[i]] = q[i], qd[i], qdd[i]
    numbers = {s: float(v) for s, v in zip(sym.params, spec.params())}
    numbers.update({s: float(v) for s, v in sym.consts.items()})
    coeff = _numeric_coefficients(spec, sym, tr)
    gens = []
    for g in tr.gens:
        if isinstance(g, (sp.sin, sp.cos)):
            arg = to_sx(g.args[0], env)
            gens.append(ca.sin(arg) if isinstance(g, sp.sin) else ca.cos(arg))
        else:
            gens.append(env[g])
    ntrig = 2 * len(tr.args)

    def monomial(exps, start, stop):
        out = 1
        for g, e in zip(gens[start:stop], exps[start:stop]):
            for _ in range(e):
                out = out * g
        return out

    outs = []
    for i, d in enumerate(polys):
        by_trig: dict = {}
        for k, c in sorted(d.items()):
            v = coeff(c)
            if v != 0.0:
                by_trig.setdefault(k[:ntrig], []).append(v * monomial(k, ntrig, len(gens)))
        e = 0
        for tk, terms in sorted(by_trig.items()):
            s = 0
            for t in terms:
                s = s + t
            e = e + monomial(tk + (0,) * (len(gens) - ntrig), 0, ntrig) * s
        outs.append(e + to_sx(friction[i], {**env, **numbers}))
    return int(ca.Function("tau", [q, qd, qdd], [ca.vertcat(*outs)], {"cse": True}).n_instructions())
