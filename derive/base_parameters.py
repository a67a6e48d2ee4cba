"""The base parameters: the minimal combinations of the standard parameters the torques determine.

Stage 2c of the derivation. The regressor's columns (derive/regressor.py) are in TrigRing's
canonical form: each entry a sum of canonical monomials (sin/cos of the joint angles, prismatic
positions, velocities, accelerations; sin(x)^2 never appears, so the monomials are linearly
independent functions of the state) with coefficients polynomials in the lengths and gravity.
Column k of Y is then a coefficient vector W[:, k] over (row, monomial), and a linear relation
between the columns of Y that holds at every state is exactly one between the columns of W.

    1. Gravity components that are zero in the robot file are set to zero (a joint axis along
       gravity feels none of it: that is where many regroupings come from); the others, and every
       length, stay symbols.
    2. Which columns are independent is CHOSEN numerically: W at the robot's geometry, columns
       taken greedily in a preference order (link 1 first, so the parameters of the outer links
       regroup into those of the inner ones; within a link Ixx, Ixy, Ixz, Iyz, Izz, mx, my
       before mz, Iyy, m, as Khalil's rules keep them), a column kept when it is not in the span
       of those kept before. Then b rows of W making the kept columns nonsingular.
    3. The combination coefficients are FOUND exactly: W_B x_k = W_k on those b rows, solved in
       the field of rational functions of the lengths and gravity (sympy's DomainMatrix over
       QQ(a1, d3, ...)), for every dependent column k at once.
    4. They are VERIFIED exactly: W_B X = W_D on every row of W, an identity of polynomials. It
       is what makes the result exact whatever step 2 chose: the relations hold identically, and
       the b kept columns are independent because their b x b block is nonsingular. So tau = Y pi
       = Y_B pi_b with pi_b = pi_B + X pi_D, the base regressor Y_b = Y[:, B].

A robot whose twists or constant angles are not multiples of pi/2 has float coefficients (cos 0.3);
there steps 3 and 4 are done in floating point at the robot's geometry (least squares, verified to
round-off), the expressions carry numbers for the lengths, as the rest of such a derivation does.
The friction columns (qd_j, sign qd_j, [qd_j != 0] in row j) take part like the others; at random
states qd_j != 0, so [qd_j != 0] is the constant 1 there, and the base parameters are those of
moving states (the rank at random states). A prismatic joint along gravity feels a constant gravity
force, which moving states cannot tell from its Coulomb offset: Fo_j regroups with the masses
(Fo3R = Fo3 - gz (m3 + m4) for the SCARA), and Y pi = Y_b pi_b holds where qd_j != 0
(BaseSet.needs_motion); only samples at rest would separate the two.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from scara_sym.errors import DerivationError

from .canonical import ring_value
from .regressor import STANDARD_PARAMS, Regressor

#: the order in which columns are preferred as base parameters (kept when independent): the friction
#: of every joint first (so a constant force along gravity is Fo regrouped with the masses, not a mass
#: regrouped with Fo / g), then link by link, within a link as Khalil's rules keep them
FRICTION_FIRST = ("Fv", "Fc", "Fo")
PREFERENCE = ("Ixx", "Ixy", "Ixz", "Iyz", "Izz", "mx", "my", "Ia", "mz", "Iyy", "m")
#: a column is independent of those kept before when its residual is above RANK_RTOL of its size
RANK_RTOL = 1e-9
#: the float route's relations must hold to this, relative to the size of the columns
FLOAT_RTOL = 1e-10
#: the float route: a column at most this fraction of the largest is round-off, taken as zero
ROUND_OFF = 1e-12


@dataclass
class BaseSet:
    """The base parameters of one robot.

    kept: indices of the standard parameters kept (Y_b = Y[:, kept]), ascending (joint by joint);
    names, expressions (sympy, in the standard symbols and the geometry symbols), matrix
    (b x 14 n, sympy entries in the geometry symbols); exact: found and verified in exact
    arithmetic (False: the float route); gravity: whether a coefficient depends on gravity;
    needs_motion: the joints (1-based) whose Coulomb offset Fo takes part in a regrouping (with the
    constant gravity force along a prismatic joint): there Y pi = Y_b pi_b needs qd_j != 0, as the
    rank at moving states does ([qd_j != 0] = 1), and at rest only static samples tell them apart."""

    kept: list[int]
    names: list[str]
    standard: list[sp.Symbol]
    matrix: sp.Matrix
    expressions: list[sp.Expr]
    exact: bool
    gravity: bool
    latex: list[str]
    needs_motion: list[int]

    @property
    def count(self) -> int:
        return len(self.kept)


def preference_order(n: int, subset=None) -> list[int]:
    """Indices of pi in the order they are preferred as base parameters (friction, then link 1 first);
    only those in `subset` when given."""
    k = len(STANDARD_PARAMS)
    order = [k * j + STANDARD_PARAMS.index(name) for name in FRICTION_FIRST for j in range(n)]
    order += [k * j + STANDARD_PARAMS.index(name) for j in range(n) for name in PREFERENCE]
    return [i for i in order if subset is None or i in set(subset)]


def _vectors(reg: Regressor, zero_gravity: list[int]) -> list[dict]:
    """The columns' coefficient vectors with the zero gravity components (generator indices) set to zero."""
    R = reg.ring.R
    out = []
    for vec in reg.coefficient_vectors():
        v = {}
        for key, c in vec.items():
            if zero_gravity and any(m[i] for m in c.keys() for i in zero_gravity):
                c = R({m: x for m, x in c.items() if not any(m[i] for i in zero_gravity)})
            if c:
                v[key] = c
        out.append(v)
    return out


def _numeric(vectors: list[dict], rows: list, point: tuple) -> np.ndarray:
    index = {r: i for i, r in enumerate(rows)}
    W = np.zeros((len(rows), len(vectors)))
    for k, vec in enumerate(vectors):
        for key, c in vec.items():
            W[index[key], k] = ring_value(c, point)
    return W


def _greedy(columns: np.ndarray, order: list[int], rtol: float) -> list[int]:
    """Indices (in `order`) of the columns kept: each not in the span of those kept before it."""
    basis: list[np.ndarray] = []
    kept = []
    for k in order:
        v = columns[:, k].copy()
        size = np.linalg.norm(v)
        if size == 0:
            continue
        for b in basis:  # twice-over Gram-Schmidt: stable enough for a few hundred columns
            v -= (b @ v) * b
        for b in basis:
            v -= (b @ v) * b
        if np.linalg.norm(v) > rtol * size:
            basis.append(v / np.linalg.norm(v))
            kept.append(k)
    return kept


def derive_base_parameters(reg: Regressor, gravity_values, const_values: dict, progress=lambda msg: None,
                           subset=None) -> BaseSet:
    """The base parameters of the regressor `reg` (see the module docstring). gravity_values: the
    robot file's gravity (its zero components are set to zero); const_values: symbol -> length;
    subset: only these columns of pi (the others taken as zero), e.g. the inertial ones."""
    tr = reg.ring
    gens = tr.params  # gravity symbols, then the lengths
    n_grav = 3
    zero_gravity = [i for i, v in enumerate(gravity_values) if v == 0]
    values = [float(v) for v in gravity_values] + [float(const_values[s]) for s in gens[n_grav:]]
    vectors = _vectors(reg, zero_gravity)
    rows = sorted({key for vec in vectors for key in vec}, key=repr)
    W = _numeric(vectors, rows, tuple(values))
    scale = np.abs(W).max(axis=0, initial=0.0)
    if tr.domain != sp.QQ:  # float coefficients: a column of round-off (a vanished sum of cosines) is zero
        for k in np.flatnonzero((scale > 0) & (scale <= ROUND_OFF * scale.max())):
            vectors[k] = {}
        W[:, scale <= ROUND_OFF * scale.max()] = 0.0
        scale = np.abs(W).max(axis=0, initial=0.0)
    Ws = W / np.where(scale > 0, scale, 1.0)  # each column to unit size: the rank test is scale free
    n = len(vectors) // len(STANDARD_PARAMS)
    kept = sorted(_greedy(Ws, preference_order(n, subset), RANK_RTOL))  # chosen by preference, listed by joint
    dependent = [k for k in range(len(vectors)) if k not in kept and vectors[k] and (subset is None or k in subset)]
    progress(f"base parameters: {len(kept)} of {len(vectors)} standard parameters independent (chosen numerically)")
    exact = tr.domain == sp.QQ
    if exact:
        X = _exact_relations(tr, vectors, rows, Ws, kept, dependent)
        progress("base parameters: the regrouping coefficients solved and verified exactly")
    else:
        X = _float_relations(W, kept, dependent)
        # do the coefficients depend on gravity? the same relations at other non-zero gravity components
        other = [v * (1.5 + 0.25 * i) if i < n_grav else v for i, v in enumerate(values)]
        W2 = _numeric(vectors, rows, tuple(other))
        X2 = _float_relations(W2, kept, dependent)
        gravity_dependent = any(abs(float(a) - float(b)) > 1e-9 * max(1.0, abs(float(a)))
                                for ra, rb in zip(X, X2) for a, b in zip(ra, rb))
        progress("base parameters: float coefficients (angles not multiples of pi/2), verified to round-off")
    standard = [sp.Symbol(nm, real=True) for nm in reg.names]
    matrix = sp.zeros(len(kept), len(vectors))
    for row, k in enumerate(kept):
        matrix[row, k] = sp.Integer(1)
        for col, d in enumerate(dependent):
            matrix[row, d] = X[row][col]
    names = [reg.names[k] + ("R" if any(matrix[row, d] != 0 for d in dependent) else "")
             for row, k in enumerate(kept)]
    expressions = [sp.Add(*[matrix[row, c] * standard[c] for c in range(len(vectors)) if matrix[row, c] != 0])
                   for row in range(len(kept))]
    uses_gravity = gravity_dependent if not exact else any(s in e.free_symbols for e in matrix for s in gens[:n_grav])
    symbols = {s: standard_latex(s.name) for s in standard}
    symbols.update({s: f"{s.name[0]}_{{{s.name[1:]}}}" for s in gens[n_grav:]})
    symbols.update({s: f"g_{{{s.name[1:]}}}" for s in gens[:n_grav]})
    latex = [sp.latex(e, symbol_names=symbols) for e in expressions]
    k = len(STANDARD_PARAMS)
    fo = {k * j + STANDARD_PARAMS.index("Fo"): j + 1 for j in range(n)}
    needs_motion = sorted({fo[c] for r in range(len(kept)) for c in range(len(vectors))
                           if c in fo and matrix[r, c] != 0 and sum(1 for x in matrix.row(r) if x != 0) > 1})
    return BaseSet(kept=kept, names=names, standard=standard, matrix=matrix, expressions=expressions,
                   exact=exact, gravity=uses_gravity, latex=latex, needs_motion=needs_motion)


def _pick_rows(W: np.ndarray, kept: list[int], cost: list[int]) -> list[int]:
    """b rows of W[:, kept] that make it nonsingular, the cheapest (fewest terms) first."""
    sub = W[:, kept]
    sizes = np.linalg.norm(sub, axis=1)
    order = sorted((i for i in range(len(sub)) if sizes[i] > 0), key=lambda i: (cost[i], i))
    Q = np.zeros((0, len(kept)))
    chosen = []
    for i in order:
        v = sub[i] / sizes[i]
        v = v - Q.T @ (Q @ v)
        v = v - Q.T @ (Q @ v)
        size = np.linalg.norm(v)
        if size > 1e-8:
            Q = np.vstack([Q, v / size])
            chosen.append(i)
            if len(chosen) == len(kept):
                return chosen
    raise DerivationError(f"base parameters: found only {len(chosen)} independent rows for {len(kept)} columns")


def _exact_relations(tr, vectors, rows, W, kept, dependent) -> list[list[sp.Expr]]:
    """X (b x |dependent|) with W_kept X = W_dependent, solved on b rows and verified on all, exactly."""
    from sympy.polys.matrices import DomainMatrix

    if not dependent:
        return [[] for _ in kept]
    dom = tr.R.to_domain()
    K = dom.get_field()
    index = {r: i for i, r in enumerate(rows)}
    cost = [0] * len(rows)
    for k in kept:
        for key, c in vectors[k].items():
            cost[index[key]] += len(c)
    chosen = _pick_rows(W, kept, cost)

    def block(row_ids, cols, domain, convert=lambda c: c):
        pos = {r: i for i, r in enumerate(row_ids)}
        data: dict = {}
        for j, k in enumerate(cols):
            for key, c in vectors[k].items():
                i = pos.get(index[key])
                if i is not None:
                    data.setdefault(i, {})[j] = convert(c)
        return DomainMatrix(data, (len(row_ids), len(cols)), domain)

    # solved in the field of rational functions on the b chosen rows
    to_field = lambda c: K.convert_from(c, dom)  # noqa: E731
    X = block(chosen, kept, K, to_field).lu_solve(block(chosen, dependent, K, to_field))
    # verified in the polynomial ring on every row: W_kept (X den) = W_dependent den, den per column
    R = tr.R
    Xl = X.to_list()
    cols = []
    for j in range(len(dependent)):
        fracs = [Xl[i][j] for i in range(len(kept))]
        den = R.one
        for f in fracs:
            den = den.lcm(f.denom) if f else den
        cols.append((den, [f.numer * (den.exquo(f.denom)) if f else R.zero for f in fracs]))
    everything = list(range(len(rows)))
    scaled = DomainMatrix({i: {j: cols[j][1][i] for j in range(len(dependent)) if cols[j][1][i]}
                           for i in range(len(kept))}, (len(kept), len(dependent)), dom)
    dens = DomainMatrix({j: {j: cols[j][0]} for j in range(len(dependent))}, (len(dependent), len(dependent)), dom)
    residual = block(everything, kept, dom) * scaled - block(everything, dependent, dom) * dens
    bad = [(i, j) for i, line in residual.to_sdm().items() for j, v in line.items() if v]
    if bad:
        i, j = bad[0]
        raise DerivationError(
            f"base parameters: the regrouping of {len(dependent)} standard parameters found on {len(kept)} rows does "
            f"not hold on all of the regressor ({len(bad)} entries differ, the first at row {rows[i][0] + 1} for "
            f"column {dependent[j]}): the geometry is special at this robot's lengths")
    Xs = X.to_Matrix()
    return [[sp.factor_terms(sp.expand(Xs[r, c])) for c in range(len(dependent))] for r in range(len(kept))]


def _float_relations(W, kept, dependent) -> list[list[sp.Expr]]:
    """X by least squares at the robot's geometry, checked to FLOAT_RTOL of the columns' size."""
    if not dependent:
        return [[] for _ in kept]
    A, B = W[:, kept], W[:, dependent]
    X, *_ = np.linalg.lstsq(A, B, rcond=None)
    residual = np.abs(A @ X - B).max(axis=0)
    size = np.maximum(np.abs(B).max(axis=0), np.abs(A).max())
    worst = int(np.argmax(residual / size))
    if residual[worst] > FLOAT_RTOL * size[worst]:
        raise DerivationError(f"base parameters: standard parameter column {dependent[worst]} is not a combination of "
                              f"the kept ones to round-off (residual {residual[worst]:.3g}, size {size[worst]:.3g})")
    X[np.abs(X) < 1e-13 * np.abs(X).max()] = 0.0
    return [[_number(x) for x in line] for line in X]


def _number(x: float) -> sp.Expr:
    """A float coefficient to 12 significant digits (its round-off shown as nothing): 1.0 -> 1."""
    r = float(f"{x:.12g}")
    return sp.Integer(int(r)) if r == int(r) else sp.Float(r, 12)


def standard_latex(name: str) -> str:
    """LaTeX of a standard parameter's name: "Izz1" -> I_{zz1}, "mx2" -> m_{x2}, "m1" -> m_{1}, "Fv3" -> F_{v3}."""
    for prefix in ("I", "F", "m"):
        if name.startswith(prefix):
            return f"{prefix}_{{{name[len(prefix):]}}}"
    return name


def base_latex(name: str) -> str:
    """LaTeX of a base parameter's name: "Izz1R" -> I_{zz1}^{R}."""
    return standard_latex(name[:-1]) + "^{R}" if name.endswith("R") else standard_latex(name)


def module_source(base: BaseSet, geometry: dict, gravity_symbols: list, gravity_values, index: dict) -> str:
    """base_parameter_matrix(p) and BASE_PARAMETERS of a generated module: names, expressions, LaTeX, the
    kept columns, the matrix at the robot file's parameters, whether it is exact, the gravity pattern it
    holds for. `index`: symbol -> its entry of p (the lengths and gravity). Exact: the matrix is a function
    of the lengths and gravity in p; otherwise (float coefficients) it holds at the robot file's geometry."""
    values = {**{s: sp.Float(float(v), 17) for s, v in geometry.items()},
              **{s: sp.Float(float(v), 17) for s, v in zip(gravity_symbols, gravity_values)}}
    zero_gravity = {s: 0 for s, v in zip(gravity_symbols, gravity_values) if float(v) == 0.0}
    used: set = set()
    rows = []
    for r in range(base.count):
        row = []
        for c, e in enumerate(base.matrix.row(r)):
            if e == 0:
                continue
            if base.exact and e.xreplace(zero_gravity).free_symbols:
                used |= e.free_symbols
                row.append(f"{c}: float({sp.pycode(e, fully_qualified_modules=True)})")
            else:
                row.append(f"{c}: {float(sp.N(e.xreplace(values), 17))!r}")
        rows.append("{" + ", ".join(row) + "}")
    missing = sorted(s.name for s in used if s not in index)
    if missing:
        raise DerivationError(f"base parameters: a coefficient depends on {', '.join(missing)}, no entry of p")
    reads = [f"    {s.name} = p[{index[s]}]" for s in sorted(used, key=lambda s: index[s])]
    lines = ["\n\ndef base_parameter_matrix(p):",
             '    """The base parameters\' matrix (per base parameter: {column of pi: coefficient}, the other',
             "    entries zero) at the lengths and gravity of the parameter vector p" +
             (' (exact: a function of them)."""' if base.exact else
              ',\n    here numbers: float coefficients, valid at the robot file\'s geometry only."""'),
             *reads,
             "    return (",
             *[f"        {row}," for row in rows],
             "    )",
             "",
             "",
             "#: the base parameters (derive/base_parameters.py): pi_b = matrix @ pi, tau = Y pi = Yb pi_b with",
             "#: Yb = Y[:, kept]; matrix at this robot's geometry and gravity (base_parameter_matrix(p) at others);",
             "#: valid for gravity whose zero components are those of gravity_pattern False; exact: regrouping",
             "#: found in exact arithmetic (then the matrix follows the lengths and gravity of p)",
             "BASE_PARAMETERS = {",
             f"    'names': {tuple(base.names)!r},",
             "    'expressions': (",
             *[f"        {str(e)!r}," for e in base.expressions],
             "    ),",
             "    'latex': (",
             *[f"        {t!r}," for t in base.latex],
             "    ),",
             f"    'kept': {tuple(base.kept)!r},",
             "    'matrix': base_parameter_matrix(PARAMS),",
             f"    'exact': {base.exact!r},",
             f"    'gravity_pattern': {tuple(float(v) != 0.0 for v in gravity_values)!r},",
             f"    'gravity_dependent': {base.gravity!r},",
             f"    'needs_motion': {tuple(base.needs_motion)!r},",
             f"    'geometry': {tuple((s.name, float(v)) for s, v in sorted(geometry.items(), key=lambda kv: kv[0].name))!r},",
             "}\n"]
    return "\n".join(lines)
