"""TEMPORARY stand-in for the regressor helper's Functions (contract12.md), tests only: a Robot
wrapper with regressor / base_regressor / base_parameters / standard_parameters computed from the
parametric inverse dynamics (tau is linear in pi: Y = d tau / d pi). Removed once branch
`regressor` is merged."""
from __future__ import annotations

import casadi as ca
import numpy as np


from scara_sym.parameters import BaseParameters, STANDARD_PARAMS as STD, standard_parameters, spec_from_standard


def _p_of_pi(spec, pi, G):
    """The parameter vector p (LINK_PARAMS blocks, gravity) from pi (numbers or SX)."""
    out = []
    for i in range(spec.n):
        b = pi[14 * i:14 * (i + 1)]
        m = b[0]
        h = [b[1], b[2], b[3]]
        c = [h[k] / m for k in range(3)]
        Io = [[b[4], b[5], b[6]], [b[5], b[7], b[8]], [b[6], b[8], b[9]]]
        hh = h[0] * h[0] + h[1] * h[1] + h[2] * h[2]
        Ic = [[Io[r][s] - ((hh if r == s else 0) - h[r] * h[s]) / m for s in range(3)] for r in range(3)]
        g = G[i]
        out += [m, *c, Ic[0][0], Ic[1][1], Ic[2][2], Ic[0][1], Ic[1][2], Ic[0][2], b[10] / g ** 2, g,
                b[11] / g ** 2, (b[12] + b[13]) / abs(g), (b[13] - b[12]) / abs(g)]
    out += list(spec.gravity)
    return out


class StandIn:
    """The robot with the contract's regressor methods (numerical stand-in)."""

    def __init__(self, robot, seed=0):
        self._r = robot
        spec = robot.spec
        n = robot.n
        q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
        pi = ca.SX.sym("pi", 14 * n)
        pi0 = standard_parameters(spec)
        G = [j.motor.G for j in spec.joints]
        p = ca.vertcat(*_p_of_pi(spec, pi, G))
        tau = robot.parametric_functions["inverse_dynamics"](q, qd, qdd, p)
        J = ca.substitute(ca.jacobian(tau, pi), pi, ca.DM(pi0))
        Y = ca.Function("regressor", [q, qd, qdd], [ca.densify(J)])
        rng = np.random.default_rng(seed)
        lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
        K = 300
        Q = rng.uniform(lo, hi, (K, n))
        QD = rng.uniform(-2, 2, (K, n))
        QDD = rng.uniform(-5, 5, (K, n))
        W = np.array([np.array(Y(Q[k], QD[k], QDD[k])) for k in range(K)]).reshape(K * n, 14 * n)
        import scipy.linalg as sl

        scale = np.linalg.norm(W, axis=0)
        nz = scale > 1e-10 * scale.max()
        Wn = W[:, nz] / scale[nz]
        _, R, piv = sl.qr(Wn, pivoting=True, mode="economic")
        r = int(np.sum(np.abs(np.diag(R)) > 1e-9 * abs(R[0, 0])))
        cols = np.flatnonzero(nz)
        B = np.sort(cols[piv[:r]])
        D = np.setdiff1d(np.arange(14 * n), B)
        Kmat = np.linalg.lstsq(W[:, B], W[:, D], rcond=None)[0]
        Kmat[np.abs(Kmat) < 1e-10] = 0.0
        M = np.zeros((r, 14 * n))
        M[np.arange(r), B] = 1.0
        M[:, D] = Kmat
        names_std = tuple(f"{s}{i + 1}" for i in range(n) for s in STD)
        exprs = tuple(" + ".join(f"{M[a, k]:.12g}*{names_std[k]}" for k in range(14 * n) if M[a, k] != 0)
                      for a in range(r))
        self.base_parameters = BaseParameters(tuple(names_std[k] + "R" for k in B), exprs, exprs, M, names_std,
                                              np.any(M != 0, axis=0))
        Yb = ca.Function("base_regressor", [q, qd, qdd], [ca.densify(J)[:, B.tolist()]])
        self.functions = dict(robot.functions)
        self.functions["regressor"] = Y
        self.functions["base_regressor"] = Yb
        self._B = B

    def __getattr__(self, name):
        return getattr(self._r, name)

    def _batch(self, f, q, qd, qdd):
        q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
        if q.ndim == 1:
            return np.array(f(q, qd, qdd))
        N = q.shape[0]
        out = np.array(f.map(N)(q.T, qd.T, qdd.T))  # (n, N*b)
        n = self._r.n
        b = out.shape[1] // N
        return out.reshape(n, N, b).transpose(1, 0, 2)

    def regressor(self, q, qd, qdd):
        return self._batch(self.functions["regressor"], q, qd, qdd)

    def base_regressor(self, q, qd, qdd):
        return self._batch(self.functions["base_regressor"], q, qd, qdd)

    def standard_parameters(self):
        return standard_parameters(self._r.spec)

    def with_params(self, *a, **k):
        return StandIn(self._r.with_params(*a, **k))

    def with_payload(self, *a, **k):
        return StandIn(self._r.with_payload(*a, **k))
