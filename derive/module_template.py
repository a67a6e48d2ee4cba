"""The fixed part of every generated Python module: helpers and the Function factory.

A module is written as: constants and builders, RUNTIME_HELPERS, SIGNATURES (from the table of
quantities: python_writer.signatures_source), RUNTIME_FACTORY. Kept as text so the generated
module stands alone (casadi and math only) and can be read, copied or imported without scara-sym.
"""

#: before SIGNATURES: the helpers of the builders
RUNTIME_HELPERS = '''

def _matrix(rows):
    """Dense SX matrix from nested lists of SX expressions or numbers."""
    return ca.densify(ca.vertcat(*[ca.horzcat(*[ca.SX(x) for x in row]) for row in rows]))


def _gt0(x):
    return x > 0


def _lt0(x):
    return x < 0


def _solve_spd(M, b):
    """x with M x = b for symmetric positive definite M, by an unrolled LDL^T factorisation.

    M: n x n SX, b: n x 1 SX. No inverse is formed; exact zeros of M fold away.
    """
    n = b.shape[0]
    L = [[0] * n for _ in range(n)]
    D = [0] * n
    for j in range(n):
        D[j] = M[j, j] - sum((L[j][k] * L[j][k] * D[k] for k in range(j)), ca.SX(0))
        for i in range(j + 1, n):
            L[i][j] = (M[i, j] - sum((L[i][k] * L[j][k] * D[k] for k in range(j)), ca.SX(0))) / D[j]
    y = [0] * n
    for i in range(n):
        y[i] = b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0))
    x = [0] * n
    for i in reversed(range(n)):
        x[i] = y[i] / D[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0))
    return ca.vertcat(*x)


'''

#: after SIGNATURES (written per robot from the table of quantities, derive/quantities.py): the factory
RUNTIME_FACTORY = '''

def _build(p, parametric):
    q, qd, qdd, tau = (ca.SX.sym(s, N) for s in ("q", "qd", "qdd", "tau"))
    pose = ca.SX.sym("pose", 4)
    psym = ca.SX.sym("p", len(PARAM_NAMES)) if parametric else None
    pv = psym if parametric else p
    k = groups(pv)
    variables = {"q": q, "qd": qd, "qdd": qdd, "tau": tau, "pose": pose}
    out = {}
    for name, (ins, outs, builder, doc) in SIGNATURES.items():
        if name == "base_regressor":  # the regressor's columns of the base parameters
            exprs = [_regressor(q, qd, qdd, pv, k)[0][:, list(BASE_PARAMETERS["kept"])]]
        elif builder is None:  # forward dynamics: factorise M, never invert it
            M = _mass_matrix(q, pv, k)[0]
            h = _inverse_dynamics(q, qd, [0] * N, pv, k)[0]
            exprs = [_solve_spd(M, tau - h)]
        else:
            exprs = globals()["_" + builder](*[variables[i] for i in ins], pv, k)
        args = [variables[i] for i in ins] + ([psym] if parametric else [])
        names = list(ins) + (["p"] if parametric else [])
        fname = name + ("_p" if parametric else "")
        out[name] = ca.Function(fname, args, exprs, names, outs, {"cse": True})
    return out


def functions(p=None):
    """The numeric Functions: parameter vector p (default: the robot file's PARAMS) folded in."""
    return _build(tuple(float(x) for x in (PARAMS if p is None else p)), parametric=False)


def parametric_functions():
    """The same Functions with the parameter vector p as their last input."""
    return _build(None, parametric=True)
'''
