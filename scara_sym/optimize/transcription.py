"""Transcription: the problem as one NLP, by multiple shooting (RK4 on the forward dynamics,
torque held per interval) or by collocation (inverse dynamics at the knots, a C2 cubic spline),
scaled, each constraint row tagged for the diagnosis; and its solve by IPOPT."""
from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np

from .. import plant
from .model import evaluate
from .objectives import REGISTRY, Terms
from .problem import Problem, positive_per_joint
from .warmstart import piecewise_quintic

__all__ = ["SUCCESS", "Builder", "transcribe", "solver_options", "solve"]

SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


class Builder:
    """Scaled decision variables and constraints of one NLP, each row tagged for the diagnosis."""

    def __init__(self, elastic: bool = False):
        self.w, self.lbw, self.ubw, self.w0, self.wscale = [], [], [], [], []
        self.g, self.lbg, self.ubg, self.gscale, self.gtag = [], [], [], [], []
        self.size = 0
        self.elastic = elastic
        self.slacks = {}   # (family, index) -> (the slack in natural units, its scale)

    def var(self, name, lb, ub, x0, scale):
        lb, ub, x0, scale = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (lb, ub, x0, scale))
        m = lb.shape[0]
        s = ca.MX.sym(name, m)
        self.w.append(s)
        self.lbw.append(lb / scale), self.ubw.append(ub / scale), self.w0.append(x0 / scale)
        self.wscale.append(np.broadcast_to(scale, (m,)).copy())
        self.size += m
        return s * ca.DM(scale)

    def con(self, expr, lb, ub, tags, scale=1.0):
        m = expr.shape[0]
        lb, ub, scale = (np.broadcast_to(np.asarray(v, dtype=float), (m,)) for v in (lb, ub, scale))
        self.g.append(expr / ca.DM(scale))
        self.lbg.append(lb / scale), self.ubg.append(ub / scale), self.gscale.append(scale)
        self.gtag.extend(tags if isinstance(tags, list) else [tags] * m)

    def slack(self, family: str, index: int, scale: float):
        key = (family, index)
        if key not in self.slacks:
            self.slacks[key] = (self.var(f"s_{family}_{index}", [0.0], [np.inf], [0.0], [scale])[0], scale)
        return self.slacks[key][0]

    def limited(self, expr, lo, hi, family: str, index, knot, scale):
        """lo <= expr <= hi, row by row (expr (m, 1); lo, hi, index (joint or zone), knot, scale (m,));
        elastic: lo - s <= expr <= hi + s with one slack s >= 0 per (family, index)."""
        m = expr.shape[0]
        lo, hi, scale = (np.broadcast_to(np.asarray(v, dtype=float), (m,)) for v in (lo, hi, scale))
        index, knot = (np.broadcast_to(np.asarray(v, dtype=int), (m,)) for v in (index, knot))
        rows = [i for i in range(m) if math.isfinite(lo[i]) or math.isfinite(hi[i])]
        if not rows:
            return
        if not self.elastic:
            self.con(expr[rows], lo[rows], hi[rows], [(family, int(index[i]), int(knot[i])) for i in rows], scale[rows])
            return
        s = ca.vertcat(*[self.slack(family, int(index[i]), float(scale[i])) for i in range(m)])
        up = [i for i in rows if math.isfinite(hi[i])]
        dn = [i for i in rows if math.isfinite(lo[i])]
        if up:
            self.con(expr[up] - s[up], -np.inf, hi[up], [(family, int(index[i]), int(knot[i])) for i in up], scale[up])
        if dn:
            self.con(expr[dn] + s[dn], lo[dn], np.inf, [(family, int(index[i]), int(knot[i])) for i in dn], scale[dn])


def transcribe(problem: Problem, elastic: bool = False, keep_out_samples: int = 3, p_value=None):
    """The NLP of the problem's phases, MX graph of mapped SX Functions: (builder, W, f, unpack Function).

    Unknowns: the phase durations (where free), q and qd at the K + 1 knots, and the held torques
    at the K intervals ("shooting") or the accelerations at the knots ("collocation"), each
    scaled (q by half its range, qd by its speed limit, tau by its torque limit). The cost is the
    objective's (objectives.REGISTRY); elastic: every limit relaxed by a slack whose normalised
    sum is the cost (the diagnosis). With problem.p, fd and idf take its first entries as their
    last input and its last n entries are the weights of the normalised effort (1 / tau_scale^2,
    else fixed here); p_value is its value for the warm start and the scales."""
    robot, lim, phases, method, fd, idf = (problem.robot, problem.limits, problem.phases, problem.method, problem.fd,
                                           problem.idf)
    weights, keep_out, substeps = problem.weights, problem.keep_out, problem.substeps
    objective = REGISTRY[problem.objective]
    n = robot.n
    b = Builder(elastic)
    K = sum(p.N for p in phases)
    # the warm start over the global knots
    Qw, Qdw, Qddw, phase_of = [], [], [], []
    for pi, p in enumerate(phases):
        T = p.T if p.T is not None else p.T_guess
        knots = [w[0] for w in p.waypoints]
        _, q, qd, qdd = piecewise_quintic([w[1] for w in p.waypoints], [k / p.N for k in knots], T, knots=knots)
        sl = slice(0 if pi == 0 else 1, None)
        Qw.append(q[sl]), Qdw.append(qd[sl]), Qddw.append(qdd[sl])
        phase_of += [pi] * p.N
    Qw, Qdw, Qddw = (np.concatenate(x) for x in (Qw, Qdw, Qddw))
    P = Wn_p = None
    if problem.p is not None:  # the model's constants, then the n weights of the normalised effort
        m = problem.p.shape[0] - n
        P, Wn_p = problem.p[:m], problem.p[m:]
    pw = [] if P is None else [np.tile(np.asarray(p_value, dtype=float)[:m], (len(Qw), 1))]
    TAUw = evaluate(idf, Qw, Qdw, Qddw, *pw)
    Lt, Lv, Lp = lim.torque, lim.speed, lim.position
    tau_scale = np.where(np.isfinite(Lt), Lt, np.maximum(np.abs(TAUw).max(axis=0), 1e-3))
    q_scale = np.maximum(np.where(np.isfinite(Lp).all(axis=1), (Lp[:, 1] - Lp[:, 0]) / 2, 1.0), 1e-3)
    qd_scale = np.where(np.isfinite(Lv), Lv, np.maximum(np.abs(Qdw).max(axis=0), 1e-3))
    qdd_scale = np.maximum(np.abs(Qddw).max(axis=0), 1e-2)
    w = (np.ones(n) / tau_scale ** 2 if weights is None
         else positive_per_joint("weights", weights, n, "optimal_trajectory"))
    # durations
    Tsym, Tguess = [], []
    for p in phases:
        if p.T is not None:
            Tsym.append(ca.MX(p.T)), Tguess.append(p.T)
        else:
            Tsym.append(b.var(f"T_{p.name}", [p.T_guess * 1e-3], [p.T_guess * 100.0], [p.T_guess], [p.T_guess])[0])
            Tguess.append(p.T_guess)
    T_total_guess = float(sum(Tguess))
    H = ca.horzcat(*[Tsym[phase_of[k]] / phases[phase_of[k]].N for k in range(K)])  # (1, K)
    # knots: positions and speeds; hard points fixed, rest at both ends
    hard, off = {}, 0
    for p in phases:
        for k, q, is_hard in p.waypoints:
            if is_hard:
                hard[off + k] = np.asarray(q, dtype=float)
        off += p.N
    wide = 10.0
    qlo, qhi = np.tile(Lp[:, 0], (K + 1, 1)), np.tile(Lp[:, 1], (K + 1, 1))
    vlo, vhi = np.tile(-Lv, (K + 1, 1)), np.tile(Lv, (K + 1, 1))
    if elastic:
        qlo, qhi = qlo - wide * q_scale, qhi + wide * q_scale
        vlo, vhi = vlo * wide, vhi * wide
    for k, qh in hard.items():
        qlo[k] = qhi[k] = qh
    vlo[0] = vhi[0] = vlo[K] = vhi[K] = 0.0
    Q = ca.reshape(b.var("q", qlo.ravel(), qhi.ravel(), Qw.ravel(), np.tile(q_scale, K + 1)), n, K + 1)
    QD = ca.reshape(b.var("qd", vlo.ravel(), vhi.ravel(), Qdw.ravel(), np.tile(qd_scale, K + 1)), n, K + 1)
    joint_of = np.tile(np.arange(n), K + 1)
    knot_of = np.repeat(np.arange(K + 1), n)
    if elastic:
        free = np.array([knot_of[i] not in hard for i in range(n * (K + 1))])
        rows = list(np.flatnonzero(free))
        b.limited(ca.vec(Q)[rows], Lp[joint_of[rows], 0], Lp[joint_of[rows], 1], "position", joint_of[rows],
                  knot_of[rows], q_scale[joint_of[rows]])
        rows = [i for i in range(n * (K + 1)) if 0 < knot_of[i] < K]
        b.limited(ca.vec(QD)[rows], -Lv[joint_of[rows]], Lv[joint_of[rows]], "speed", joint_of[rows], knot_of[rows],
                  qd_scale[joint_of[rows]])
    # torques and dynamics
    X = ca.vertcat(Q, QD)
    dyn_tags = [("dynamics", j, k + 1) for k in range(K) for j in range(2 * n)]
    dyn_scale = np.tile(np.concatenate([q_scale, qd_scale]), K)
    if method == "shooting":
        ulo, uhi = (-Lt * wide, Lt * wide) if elastic else (-Lt, Lt)
        u0 = np.clip(TAUw[:K], -Lt, Lt)
        U = ca.reshape(b.var("tau", np.tile(ulo, K), np.tile(uhi, K), u0.ravel(), np.tile(tau_scale, K)), n, K)
        if elastic:
            b.limited(ca.vec(U), np.tile(-Lt, K), np.tile(Lt, K), "torque", np.tile(np.arange(n), K),
                      np.repeat(np.arange(K), n), np.tile(tau_scale, K))
        if P is None:
            step = plant.step_function(fd, n, "rk4", substeps).map(K)
            b.con(ca.vec(X[:, 1:] - step(X[:, :K], U, H)), 0.0, 0.0, dyn_tags, dyn_scale)
        else:
            step = _parametric_step(fd, n, substeps, P.shape[0]).map(K)
            b.con(ca.vec(X[:, 1:] - step(X[:, :K], U, H, ca.repmat(P, 1, K))), 0.0, 0.0, dyn_tags, dyn_scale)
        TAU = ca.horzcat(U, U[:, K - 1])
        TAU_left, TAU_right = U, U
    else:
        A = ca.reshape(b.var("qdd", -np.inf * np.ones(n * (K + 1)), np.inf * np.ones(n * (K + 1)), Qddw.ravel(),
                             np.tile(qdd_scale, K + 1)), n, K + 1)
        Hn = ca.repmat(H, n, 1)
        dq = Q[:, 1:] - (Q[:, :K] + Hn * QD[:, :K] + Hn ** 2 / 6 * (2 * A[:, :K] + A[:, 1:]))
        dv = QD[:, 1:] - (QD[:, :K] + Hn / 2 * (A[:, :K] + A[:, 1:]))
        b.con(ca.vec(ca.vertcat(dq, dv)), 0.0, 0.0, dyn_tags, dyn_scale)
        TAU = idf.map(K + 1)(Q, QD, A) if P is None else idf.map(K + 1)(Q, QD, A, ca.repmat(P, 1, K + 1))
        b.limited(ca.vec(TAU), np.tile(-Lt, K + 1), np.tile(Lt, K + 1), "torque", joint_of, knot_of,
                  np.tile(tau_scale, K + 1))
        TAU_left, TAU_right = TAU[:, :K], TAU[:, 1:]
    # knot constraints: the phases' own, and the keep-out zones
    qs, qds = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    off = 0
    for p in phases:
        for ci, (fn, lb, ub, family, labels, scale, which) in enumerate(p.constraints):
            lo_k = 1 if which in ("interior", "no-start") else 0
            hi_k = p.N - 1 if which in ("interior", "no-end") else p.N
            ks = [off + k for k in range(lo_k, hi_k + 1)]
            F = ca.Function(f"c_{p.name}_{ci}", [qs, qds], [fn(qs, qds)])
            m = F.size1_out(0)
            vals = F.map(len(ks))(Q[:, ks], QD[:, ks])
            def per_knot(v):
                return np.tile(np.broadcast_to(np.asarray(v, dtype=float), (m,)), len(ks))
            b.con(ca.vec(vals), per_knot(lb), per_knot(ub), [(family, i, k) for k in ks for i in range(m)],
                  per_knot(scale))
        off += p.N
    if keep_out:
        # at the knots, and at `keep_out_samples` points inside each interval on the cubic Hermite
        # interpolant of (q, qd) at its ends (exact for "collocation", O(h^4) for "shooting")
        fk = robot.functions["fk"]
        tool_xy = ca.Function("tool_xy", [qs], [fk(qs)[:2, 3]])
        xy_k = tool_xy.map(K + 1)(Q)
        ks = [k for k in range(1, K) if k not in hard]
        pts, tags_k = [xy_k[:, ks]], list(ks)
        Hn = ca.repmat(H, n, 1)
        for s_ in np.arange(1, keep_out_samples + 1) / (keep_out_samples + 1):
            h00, h10 = 2 * s_ ** 3 - 3 * s_ ** 2 + 1, s_ ** 3 - 2 * s_ ** 2 + s_
            h01, h11 = -2 * s_ ** 3 + 3 * s_ ** 2, s_ ** 3 - s_ ** 2
            Qs = h00 * Q[:, :K] + h10 * Hn * QD[:, :K] + h01 * Q[:, 1:] + h11 * Hn * QD[:, 1:]
            pts.append(tool_xy.map(K)(Qs))
            tags_k += list(range(K))
        XY = ca.horzcat(*pts)
        for zi, z in enumerate(keep_out):
            d = ca.sqrt((XY[0, :] - z.center[0]) ** 2 + (XY[1, :] - z.center[1]) ** 2 + 1e-12)
            b.limited(d.T, z.radius, np.inf, "keep-out", zi, tags_k, z.radius)
    # objective
    Wc = ca.DM(w)
    Wn = ca.DM(1.0 / tau_scale ** 2) if Wn_p is None else Wn_p
    if method == "shooting":
        eff = ca.mtimes(ca.mtimes(Wc.T, U ** 2), H.T)
        eff_n = ca.mtimes(ca.mtimes(Wn.T, U ** 2), H.T)
    else:
        S, Sn = ca.mtimes(Wc.T, TAU ** 2), ca.mtimes(Wn.T, TAU ** 2)
        eff = ca.mtimes((S[:, :K] + S[:, 1:]) / 2, H.T)
        eff_n = ca.mtimes((Sn[:, :K] + Sn[:, 1:]) / 2, H.T)
    f = objective.cost(Terms(Tsym, T_total_guess, H, eff, eff_n, QD, TAU_left, TAU_right, tau_scale, qd_scale,
                             problem.regularization, K))
    if elastic:
        pen = sum(s / sc for s, sc in b.slacks.values()) if b.slacks else 0
        f = 100.0 * pen + 1e-3 * (sum(Tsym) / T_total_guess) + 1e-6 * eff_n / T_total_guess
    W = ca.vertcat(*b.w)
    f_raw = f
    if objective.normalised and not elastic:
        f0 = float(ca.Function("f0", [W], [f])(np.concatenate(b.w0)) if problem.p is None else
                   ca.Function("f0", [W, problem.p], [f])(np.concatenate(b.w0), p_value))
        f = f / max(abs(f0), 1e-9)
    outs = [ca.vertcat(*Tsym), Q.T, QD.T, TAU.T, f_raw]
    if method == "collocation":
        outs.append(A.T)
    unpack = ca.Function("unpack", [W] if problem.p is None else [W, problem.p], outs)
    return b, W, f, unpack


def _parametric_step(fd, n: int, substeps: int, m: int) -> ca.Function:
    """plant.step_function's RK4 step for fd (q, qd, tau, p) -> qdd: (x, u, h, p) -> x_next."""
    xs, us, hs, ps = ca.SX.sym("x", 2 * n), ca.SX.sym("u", n), ca.SX.sym("h"), ca.SX.sym("p", m)
    x_next = plant.step(lambda q, qd, tau: fd(q, qd, tau, ps), xs, us, hs, "rk4", substeps)[0]
    return ca.Function("rk4", [xs, us, hs, ps], [x_next], ["x", "u", "h", "p"], ["x_next"])


def solver_options(verbose: bool, max_iter: int, tol: float, extra) -> dict:
    """IPOPT's options: the log when verbose, max_iter, tol, and the caller's (prefixed "ipopt.")."""
    opts = {"ipopt.print_level": 5 if verbose else 0, "ipopt.sb": "yes", "print_time": False,
            "ipopt.max_iter": int(max_iter), "ipopt.tol": float(tol), "ipopt.mu_strategy": "adaptive",
            "ipopt.honor_original_bounds": "yes"}
    for k, v in (extra or {}).items():
        opts[k if "." in k or k in ("print_time", "expand", "jit") else f"ipopt.{k}"] = v
    return opts


def solve(problem: Problem, verbose: bool, max_iter: int, tol: float, ipopt_options, elastic: bool = False) -> dict:
    """Transcribe and solve the problem with IPOPT: a dict of the builder b, the solution x, the
    unpacked outputs `out` (durations, Q, QD, TAU, the cost, [QDD]), g, the solver's stats,
    build and solve times [s], status, iterations, success."""
    t0 = time.perf_counter()
    b, W, f, unpack = transcribe(problem, elastic)
    g = ca.vertcat(*b.g)
    opts = solver_options(verbose and not elastic, max_iter, tol, ipopt_options)
    solver = ca.nlpsol("optimal_trajectory", "ipopt", {"x": W, "f": f, "g": g}, opts)
    build = time.perf_counter() - t0
    args = dict(x0=np.concatenate(b.w0), lbx=np.concatenate(b.lbw), ubx=np.concatenate(b.ubw),
                lbg=np.concatenate(b.lbg) if b.lbg else [], ubg=np.concatenate(b.ubg) if b.ubg else [])
    t1 = time.perf_counter()
    sol = solver(**args)
    solve_time = time.perf_counter() - t1
    st = solver.stats()
    x = np.array(sol["x"]).reshape(-1)
    out = [np.array(o) for o in unpack(x)]
    gval = np.array(sol["g"]).reshape(-1) if b.g else np.zeros(0)
    return dict(b=b, x=x, out=out, g=gval, stats=st, build=build, solve=solve_time, status=st.get("return_status", "?"),
                iterations=int(st.get("iter_count", -1)), success=st.get("return_status") in SUCCESS)
