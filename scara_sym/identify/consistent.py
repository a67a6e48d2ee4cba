"""The physically consistent estimate: the closest feasible standard parameters to the least-squares one.

    res = consistent_parameters(robot, est)       # est: an Estimate (scara_sym.identify.estimate)
    res.pi, res.base, res.spec                    # standard pi (14 n,), its pi_b, the RobotSpec with it

The problem, over the standard parameters pi (14 n, scara_sym.parameters):

    minimise   (K pi - pi_b^)^T H (K pi - pi_b^)  +  lam || S^-1 (pi - pi_0) ||^2
    subject to each link's pseudo-inertia J_j(pi) - eps_j 1 positive semidefinite,
               Ia_j >= 0, Fv_j >= 0, Fc_j >= |Fo_j|,

K the base-parameter matrix (pi_b = K pi), pi_b^ the estimate and H its information matrix (the
inverse covariance: the weighted normal matrix, so the first term is the estimate's own
Mahalanobis distance), pi_0 the robot file's parameters, the prior: it fixes the directions the
torques cannot see (the null space of K, where the first term is flat) and barely moves the others.
lam is the regularisation weight (`prior_weight`, default 1e-2: a deviation of one scale S from the
file costs 1 % of one standard deviation of the data); S scales each parameter: |pi_0| with a floor
per kind (10 % of the link's mass m_0 for the mass, m_0 l for first moments, m_0 l^2 for inertias,
l = sqrt(tr I_o / m_0) the link's radius of gyration about its origin (at least 1 cm); for friction
1e-3 of the joint's torque limit, or 1 N m without one, over 1 rad/s for viscous friction).

The pseudo-inertia of link j (Wensing, Kim, Slotine, IEEE RA-L 2018),

    J = [[Sigma, h], [h^T, m]],  Sigma = tr(I_o)/2 1 - I_o,  h = (mx, my, mz),

is positive definite exactly when the mass is positive and the inertia about the centre of mass
satisfies the (strict) triangle inequality: a link the robot file accepts. eps_j = 1e-6 tr(Sigma_0)
keeps it strictly inside, so the result passes the file reader's checks.

Solved with IPOPT (CasADi) on a parametrisation feasible by construction: J_j = eps_j 1 + L_j L_j^T
with L_j lower-triangular (10 unknowns per link), Ia = alpha^2, Fv = beta^2, Fc + Fo = gamma^2,
Fc - Fo = delta^2 (x: 14 unknowns per joint, pi = pi(x)). IPOPT works on the lifted form (pi and x
unknown, the quadratic objective in pi, pi = pi(x) as equality constraints), which converges in tens
of iterations where f(pi(x)) in x alone took hundreds; the result is pi(x*), feasible whatever the
constraints' residual. Every point of it is feasible and every feasible point has such a factor; the
problem in L is not convex, but with square factors its local minima are global (Burer and Monteiro,
Math. Program. 2005), and the tests check it against the semidefinite programme solved by a conic
solver (cvxpy with Clarabel, `sdp_reference`): the same optimum to solver tolerance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import ScaraSymError
from ..parameters import STANDARD_PARAMS, spec_from_standard

__all__ = ["Consistent", "consistent_parameters", "pseudo_inertia", "problem_data", "objective", "sdp_reference",
           "PRIOR_WEIGHT", "EPS_FRACTION"]

#: default regularisation weight lam of the prior
PRIOR_WEIGHT = 1e-2
#: eps_j = EPS_FRACTION tr(Sigma_0): how far inside the physical set the pseudo-inertias are kept
EPS_FRACTION = 1e-6
_K = len(STANDARD_PARAMS)


@dataclass(frozen=True)
class Consistent:
    """The consistent estimate: pi (14 n,), base (b,) = K pi, spec (the RobotSpec with pi), prior_weight (lam),
    scales (14 n,), eps (n,), objective (its optimum) with data_term and prior_term, distance (b,): the
    shift of each base parameter from the least-squares estimate in its standard deviations, status,
    iterations."""

    pi: np.ndarray
    base: np.ndarray
    spec: object
    prior_weight: float
    scales: np.ndarray
    eps: np.ndarray
    objective: float
    data_term: float
    prior_term: float
    distance: np.ndarray
    status: str
    iterations: int


def pseudo_inertia(block):
    """The 4x4 pseudo-inertia [[Sigma, h], [h^T, m]] of one link from its block of pi (numbers or casadi)."""
    m, mx, my, mz, xx, xy, xz, yy, yz, zz = (block[k] for k in range(10))
    t = (xx + yy + zz) / 2
    rows = [[t - xx, -xy, -xz, mx], [-xy, t - yy, -yz, my], [-xz, -yz, t - zz, mz], [mx, my, mz, m]]
    if isinstance(m, (ca.SX, ca.MX)):
        return ca.vertcat(*[ca.horzcat(*r) for r in rows])
    return np.array(rows, dtype=float)


def _inertial_from_J(J):
    """(m, mx, my, mz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz) from a pseudo-inertia (casadi)."""
    S = J[:3, :3]
    tr = S[0, 0] + S[1, 1] + S[2, 2]
    return [J[3, 3], J[0, 3], J[1, 3], J[2, 3], tr - S[0, 0], -S[0, 1], -S[0, 2], tr - S[1, 1], -S[1, 2], tr - S[2, 2]]


def _scales(robot, pi0) -> np.ndarray:
    s = np.abs(pi0).copy()
    floor = np.zeros_like(s)
    for j, joint in enumerate(robot.spec.joints):
        b = pi0[_K * j:_K * (j + 1)]
        m0 = max(b[0], 1e-9)
        ell = max(math.sqrt(max(b[4] + b[7] + b[9], 0.0) / m0), 0.01)
        tl = joint.motor.joint_torque_limit
        ftau = 1e-3 * tl if math.isfinite(tl) else 1.0
        floor[_K * j:_K * (j + 1)] = [0.1 * m0, *[0.1 * m0 * ell] * 3, *[0.1 * m0 * ell ** 2] * 6,
                                      0.1 * m0 * ell ** 2, ftau, ftau, ftau]
    return np.maximum(s, floor)


def problem_data(robot, est, prior_weight: float = PRIOR_WEIGHT):
    """The problem's numbers: (K (b, 14 n), pi_b^ (b,), H (b, b), pi_0 (14 n,), S (14 n,), lam, eps (n,))."""
    K = np.asarray(robot.base_parameters.matrix, dtype=float)
    pi0 = np.asarray(robot.standard_parameters(), dtype=float)
    S = _scales(robot, pi0)
    eps = np.array([EPS_FRACTION * np.trace(pseudo_inertia(pi0[_K * j:_K * j + 10])[:3, :3])
                    for j in range(robot.n)])
    return K, np.asarray(est.values, dtype=float), np.asarray(est.information, dtype=float), pi0, S, float(prior_weight), eps


def objective(pi, data) -> tuple[float, float]:
    """(data term, prior term) of the objective at pi (numbers)."""
    K, th, H, pi0, S, lam, _ = data
    e = K @ pi - th
    d = (pi - pi0) / S
    return float(e @ H @ e), float(lam * d @ d)


def _feasible(pi, eps, n) -> bool:
    for j in range(n):
        b = pi[_K * j:_K * (j + 1)]
        if np.linalg.eigvalsh(pseudo_inertia(b[:10]) - eps[j] * np.eye(4))[0] <= 0:
            return False
        if b[10] < 0 or b[11] < 0 or b[12] < abs(b[13]):
            return False
    return True


def _start(pi0, K, th, S, eps, n):
    """IPOPT's start: the prior moved toward the point nearest to it (in the S-norm) with K pi = pi_b^, as far
    as it stays feasible (bisection on the fraction of the way; the prior itself must be feasible)."""
    if not _feasible(pi0, eps, n):
        raise ScaraSymError("consistent_parameters: the robot file's parameters are too close to the physical limit "
                            f"(a pseudo-inertia within eps = {eps.min():.3g} of singular)")
    KS = K * S
    step = S * (KS.T @ np.linalg.lstsq(KS @ KS.T, th - K @ pi0, rcond=None)[0])
    if _feasible(pi0 + step, eps, n):
        return pi0 + step
    lo, hi = 0.0, 1.0
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _feasible(pi0 + mid * step, eps, n) else (lo, mid)
    return pi0 + 0.95 * lo * step


def consistent_parameters(robot, est, prior_weight: float = PRIOR_WEIGHT, max_iter: int = 500) -> Consistent:
    """The closest physically consistent standard parameters to the estimate `est` (module docstring)."""
    data = problem_data(robot, est, prior_weight)
    K, th, H, pi0, S, lam, eps = data
    if not (math.isfinite(lam) and lam > 0):
        raise ScaraSymError(f"consistent_parameters: prior_weight must be a positive number, got {prior_weight!r}")
    n = robot.n
    start = _start(pi0, K, th, S, eps, n)
    # H = U^T U (a square root), so the data term is ||U (K pi - th)||^2; scaled to O(1) at the prior
    w, V = np.linalg.eigh(H)
    U = (V * np.sqrt(np.clip(w, 0.0, None))).T
    x = ca.SX.sym("x", 14 * n)
    blocks, x0 = [], []
    tril = [(r, c) for r in range(4) for c in range(r + 1)]
    for j in range(n):
        xj = x[14 * j:14 * (j + 1)]
        L = ca.SX.zeros(4, 4)
        for k, (r, c) in enumerate(tril):
            L[r, c] = xj[k]
        J = L @ L.T + eps[j] * ca.SX.eye(4)
        al, be, ga, de = xj[10], xj[11], xj[12], xj[13]
        blocks += _inertial_from_J(J) + [al ** 2, be ** 2, (ga ** 2 + de ** 2) / 2, (ga ** 2 - de ** 2) / 2]
        b0 = start[_K * j:_K * (j + 1)]
        L0 = np.linalg.cholesky(pseudo_inertia(b0[:10]) - eps[j] * np.eye(4))
        fl = 1e-3 * S[_K * j + 10:_K * j + 14]
        x0 += [L0[r, c] for r, c in tril] + [math.sqrt(max(v, f_)) for v, f_ in
                                                 zip((b0[10], b0[11], b0[12] + b0[13], b0[12] - b0[13]), fl)]
    g = ca.vertcat(*blocks)  # pi(x): feasible for every x
    P = ca.SX.sym("pi", 14 * n)
    e = ca.mtimes(ca.DM(U), ca.mtimes(ca.DM(K), P) - ca.DM(th))
    d = (P - ca.DM(pi0)) / ca.DM(S)
    f = ca.dot(e, e) + lam * ca.dot(d, d)
    pif = ca.Function("pi_of_x", [x], [g])
    x0 = np.array(x0)
    f0 = float(ca.Function("f", [P], [f])(start))
    scale = 1.0 / max(f0, 1.0)
    # lifted: the objective, quadratic in pi, and pi = pi(x) as equality constraints (scaled by S): IPOPT's
    # Newton steps then see the objective's constant curvature (30x fewer iterations than f(pi(x)) in x alone)
    solver = ca.nlpsol("consistent", "ipopt", {"x": ca.vertcat(P, x), "f": scale * f, "g": (P - g) / ca.DM(S)},
                       {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.max_iter": int(max_iter),
                        "ipopt.tol": 1e-10, "ipopt.constr_viol_tol": 1e-12})
    sol = solver(x0=np.concatenate([start, x0]), lbg=0.0, ubg=0.0)
    st = solver.stats()
    pis = np.array(pif(sol["x"][14 * n:])).ravel()  # pi(x*): feasible by construction
    dt, pt = objective(pis, data)
    spec = spec_from_standard(robot.spec, pis, context="the consistent estimate")
    base = K @ pis
    return Consistent(pi=pis, base=base, spec=spec, prior_weight=lam, scales=S, eps=eps, objective=dt + pt,
                      data_term=dt, prior_term=pt, distance=(base - th) / np.where(est.std > 0, est.std, 1.0),
                      status=str(st.get("return_status", "?")), iterations=int(st.get("iter_count", 0)))


def sdp_reference(robot, est, prior_weight: float = PRIOR_WEIGHT, solver: str = "CLARABEL"):
    """The same problem as a semidefinite programme, solved by cvxpy (a test-only dependency) with a conic
    solver: (pi (14 n,), optimum). The independent check of consistent_parameters."""
    import cvxpy as cp

    data = problem_data(robot, est, prior_weight)
    K, th, H, pi0, S, lam, eps = data
    n = robot.n
    w, V = np.linalg.eigh(H)
    U = (V * np.sqrt(np.clip(w, 0.0, None))).T
    pi = cp.Variable(14 * n)
    cons = []
    for j in range(n):
        bj = pi[_K * j:_K * (j + 1)]
        P = cp.Variable((4, 4), PSD=True)
        J = pseudo_inertia_cvx(bj, cp)
        cons += [J - eps[j] * np.eye(4) == P, bj[10] >= 0, bj[11] >= 0, bj[12] >= bj[13], bj[12] >= -bj[13]]
    obj = cp.sum_squares(U @ (K @ pi - th)) + lam * cp.sum_squares(cp.multiply(1.0 / S, pi - pi0))
    prob = cp.Problem(cp.Minimize(obj), cons)
    prob.solve(solver=solver)
    if prob.status not in ("optimal", "optimal_inaccurate"):
        raise ScaraSymError(f"sdp_reference: {solver} returned {prob.status}")
    p = np.asarray(pi.value, dtype=float)
    return p, sum(objective(p, data))


def pseudo_inertia_cvx(block, cp):
    """pseudo_inertia for a cvxpy expression block."""
    m, mx, my, mz, xx, xy, xz, yy, yz, zz = (block[k] for k in range(10))
    t = (xx + yy + zz) / 2
    return cp.bmat([[t - xx, -xy, -xz, mx], [-xy, t - yy, -yz, my], [-xz, -yz, t - zz, mz], [mx, my, mz, m]])
