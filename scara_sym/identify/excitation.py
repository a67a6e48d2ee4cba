"""Excitation trajectories: finite Fourier series per joint, optimised for the identification.

    exc = design_excitation(robot, duration=10.0, harmonics=5, rate=500.0)
    exc.t, exc.q, exc.qd, exc.qdd        # (N,), (N, n): what the controller tracks
    exc.cond, exc.cond_random            # the stacked base regressor's condition number, and a random one's

Each joint follows, over one period T = 1 / f0 (the whole duration by default, f0 = 1 / duration),

    q_j(t) = q0_j + sum_{k=1..K} a_jk sin(k w t) + b_jk cos(k w t),   w = 2 pi f0,

with the coefficients constrained so that the motion starts and ends at rest (qd = qdd = 0 at t = 0
and t = T: sum_k k a_jk = 0, sum_k k^2 b_jk = 0; the series is periodic, so q(T) = q(0)).
The coefficients are chosen by IPOPT (through CasADi) to make the stacked base regressor
W = [Y_b(q(t_s), qd(t_s), qdd(t_s)) D]_s well conditioned, where D scales W's columns to unit norm
on the random start (so the objective does not depend on the parameters' units). The objective is
the smooth surrogate of log cond(W)^2 = log(lambda_max / lambda_min) of A = W^T W,

    f = (log tr(A^p) + log tr(A^-p)) / p,   p = SURROGATE_P = 8,

(tr A^p = ||A^(p/2)||_F^2 by repeated squaring, A^-1 by CasADi's linear solve): an upper bound of
log cond(W)^2, tight to log b^(2/p) (b base parameters), smooth where A is regular, invariant to
scaling W; p = 1 would be the cruder tr(A) tr(A^-1) bound, which IPOPT lowers without lowering cond.

subject to, at the constraint samples, the joint limits q_lo <= q <= q_hi, the speed limits
|qd| <= max_speed / |G| and the motor torque limits |ID(q, qd, qdd)| <= peak_torque |G| of the robot
file (scara_sym.optimize.Limits: one reading of the limits), each scaled by `margin` (0.9: a
tracking controller needs some reserve), and optional keep-out cylinders of the tool point
(scara_sym.optimize.KeepOut). The random start is a feasible series with random coefficients
(amplitudes ~ 1/k), its cond reported beside the optimised one (`cond_random`). Every limit is
checked afterwards on the output samples (`violations`).

IPOPT's iterates are not all feasible: the result is the iterate with the lowest objective among
those within FEASIBLE_RTOL of every (margin-scaled) constraint, the random start included, so the
result never conditions worse (at the objective's samples) than the start. Keep-out cylinders are
imposed with their radius KEEP_OUT_MARGIN (1 %) larger. The random start does not avoid them: IPOPT
moves it out.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..checks import count, positive_number
from ..errors import InputError, LimitError
from ..optimize.checks import violations_at
from ..optimize.problem import Limits, keep_out_zones
from .regression import base_functions, stacked

__all__ = ["Excitation", "fourier", "design_excitation", "condition_number", "FEASIBLE_RTOL", "KEEP_OUT_MARGIN"]

#: the order p of the surrogate (a power of 2): f = (log tr A^p + log tr A^-p) / p >= log cond(W)^2
SURROGATE_P = 8
#: an IPOPT iterate counts as feasible (a candidate for the result) within this relative violation of the
#: margin-scaled limits (the margin leaves far more room than that to the robot file's limits)
FEASIBLE_RTOL = 1e-4
#: keep-out cylinders are imposed with their radius enlarged by this fraction (room for FEASIBLE_RTOL)
KEEP_OUT_MARGIN = 0.01


@dataclass(frozen=True)
class Excitation:
    """An excitation trajectory: samples t (N,), q, qd, qdd, tau (N, n: the robot file's torque along it),
    the series (q0 (n,), a, b (n, K), base_frequency [Hz]), the condition numbers of the stacked base
    regressor on the samples, column-scaled as in the optimisation (`cond`, `cond_random` for the random
    start) and unscaled (`cond_raw`, `cond_random_raw`), the solver's `iterations`, `status`, `success`,
    `solve_seconds`, and `violations` (limit name -> scara_sym.optimize.results.Violation, amount 0: kept)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    q0: np.ndarray
    a: np.ndarray
    b: np.ndarray
    base_frequency: float
    cond: float
    cond_random: float
    cond_raw: float
    cond_random_raw: float
    iterations: int
    status: str
    success: bool
    solve_seconds: float
    violations: dict = field(default_factory=dict)
    random: tuple = ()  # (q0, a, b) of the random start

    @property
    def harmonics(self) -> int:
        return int(self.a.shape[1])

    def summary(self) -> str:
        worst = max((v.amount for v in self.violations.values()), default=0.0)
        return (f"excitation: {self.t[-1] - self.t[0]:.3g} s, {self.harmonics} harmonics of {self.base_frequency:.4g} Hz, "
                f"{self.t.shape[0]} samples; cond of the stacked base regressor (columns scaled) {self.cond:.4g} "
                f"(random Fourier start: {self.cond_random:.4g}; unscaled {self.cond_raw:.4g} against "
                f"{self.cond_random_raw:.4g}); IPOPT {self.status} after {self.iterations} iterations "
                f"({self.solve_seconds:.2f} s); limits {'kept' if worst == 0 else f'exceeded by {worst:.3g}'}")


def fourier(t, q0, a, b, f0: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, qd, qdd (N, n) of the series q0 + sum_k a_k sin(k w t) + b_k cos(k w t), w = 2 pi f0, at times t (N,)."""
    S, C, k, w = _basis(np.asarray(t, dtype=float), np.asarray(a).shape[1], f0)
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    q = np.asarray(q0, dtype=float) + S @ a.T + C @ b.T
    qd = (C * (k * w)) @ a.T - (S * (k * w)) @ b.T
    qdd = -(S * (k * w) ** 2) @ a.T - (C * (k * w) ** 2) @ b.T
    return q, qd, qdd


def _basis(t, K: int, f0: float):
    k = np.arange(1, K + 1, dtype=float)
    w = 2 * math.pi * f0
    return np.sin(np.outer(t, k) * w), np.cos(np.outer(t, k) * w), k, w


def condition_number(W) -> float:
    """cond(W) = largest / smallest singular value (inf when rank deficient)."""
    s = np.linalg.svd(np.asarray(W), compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else math.inf


def _rest_projection(a, b, k):
    """a, b (n, K) corrected by the least-norm change to sum k a = 0 and sum k^2 b = 0 (rest at the ends)."""
    a = a - np.outer(a @ k, k) / (k @ k)
    k2 = k ** 2
    return a, b - np.outer(b @ k2, k2) / (k2 @ k2)


def _random_start(robot, lim, margin, K, f0, rng, t_chk, idf):
    """A feasible series with random coefficients (amplitudes ~ 1/k), shrunk until every limit holds."""
    n = robot.n
    lo, hi = lim.position[:, 0], lim.position[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    k = np.arange(1, K + 1, dtype=float)
    a, b = _rest_projection(rng.standard_normal((n, K)) / k, rng.standard_normal((n, K)) / k, k)
    S, C, _, _ = _basis(t_chk, K, f0)
    # positions within margin * half of the middle
    dev = np.abs(S @ a.T + C @ b.T).max(axis=0)
    s = margin * 0.8 * half / np.maximum(dev, 1e-300)
    a, b = a * s[:, None], b * s[:, None]
    for _ in range(60):
        q, qd, qdd = fourier(t_chk, mid, a, b, f0)
        ok_v = np.all(np.abs(qd) <= margin * lim.speed)
        tau = _eval(idf, q, qd, qdd)
        ok_t = np.all(np.abs(tau) <= margin * lim.torque)
        if ok_v and ok_t:
            return mid, a, b
        a, b = 0.8 * a, 0.8 * b
    raise LimitError(f"design_excitation: no random Fourier series within the limits of {robot.name} was found "
                     f"(the torque limits may not hold the robot at rest: check the motors' peak_torque)")


def _eval(f, q, qd, qdd) -> np.ndarray:
    out = f.map(q.shape[0])(q.T, qd.T, qdd.T)
    return np.array(out).T


class _Progress(ca.Callback):
    """IPOPT's iterations as progress lines: 'iteration k: log-surrogate f'."""

    def __init__(self, nx: int, ng: int, report, every: int, lbg, ubg):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.report, self.every, self.k = nx, ng, report, every, 0
        self.lbg, self.ubg = lbg, ubg
        self.best = (math.inf, None)  # (f, x) of the best iterate that keeps every constraint
        self.construct("excitation_progress", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        name = ca.nlpsol_out(i)
        if name in ("f",):
            return ca.Sparsity.dense(1)
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if name in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        names = ca.nlpsol_out()
        f = float(arg[names.index("f")])
        g = np.array(arg[names.index("g")]).ravel()
        scale = np.maximum(1.0, np.abs(np.where(np.isfinite(self.ubg), self.ubg, 0.0)))
        viol = np.max(np.maximum(self.lbg - g, g - self.ubg) / scale, initial=0.0)
        if viol <= FEASIBLE_RTOL and f < self.best[0]:
            self.best = (f, np.array(arg[names.index("x")]).ravel())
        if self.report is not None and self.k % self.every == 0:
            self.report(f"iteration {self.k}: cond estimate <= {math.exp(f / 2):.4g}")
        self.k += 1
        return [0]


def design_excitation(robot, duration: float = 10.0, harmonics: int = 5, rate: float = 500.0,
                      base_frequency: float | None = None, margin: float = 0.9, keep_out=None, limits=None,
                      samples: int | None = None, max_iter: int = 80, seed: int = 0, progress=None) -> Excitation:
    """An optimised excitation trajectory of `robot` (a Robot with the base_regressor Function).

    duration [s]; harmonics K per joint; rate [Hz] of the output samples; base_frequency f0 [Hz]
    (default 1 / duration; the duration must hold a whole number of periods); margin: the fraction
    of every limit used; keep_out: cylinders (x, y, radius) the tool point avoids (as in
    scara_sym.optimize); limits: overrides of the robot file's (scara_sym.optimize.Limits.of);
    samples: the number of time samples in the objective (default 10 K, at least 40; the limits are imposed at 4 times as many); seed: the
    random start; progress: a callable receiving one line per 10 iterations (None: silent).
    Raises LimitError when no random series keeps the limits or no iterate keeps a keep-out zone the
    random start crosses (more max_iter then), InputError on bad arguments.
    """
    who = "design_excitation"
    T = positive_number(duration, "duration", who)
    K = count(harmonics, "harmonics", who)
    if K < 1:
        raise InputError(f"{who}: argument 'harmonics' must be at least 1, got {harmonics!r}")
    fs = positive_number(rate, "rate", who)
    f0 = 1.0 / T if base_frequency is None else positive_number(base_frequency, "base_frequency", who)
    periods = T * f0
    if abs(periods - round(periods)) > 1e-9 * max(1.0, periods) or round(periods) < 1:
        raise InputError(f"{who}: the duration {T:g} s must hold a whole number of periods 1/f0 = {1 / f0:g} s of the "
                         f"base frequency {f0:g} Hz (it holds {periods:.6g}), else the motion does not end at rest")
    if not 0 < margin <= 1:
        raise InputError(f"{who}: argument 'margin' must be in (0, 1], got {margin!r}")
    if K * f0 >= fs / 2:
        raise InputError(f"{who}: the highest harmonic {K * f0:g} Hz must be below half the rate {fs:g} Hz")
    lim = Limits.of(robot, limits, who)
    zones = keep_out_zones(keep_out, who)
    n = robot.n
    Yb, idf = base_functions(robot)
    Ns = int(samples) if samples is not None else max(40, 10 * K)
    period = 1.0 / f0
    t_obj = (np.arange(Ns) + 0.5) * (period / Ns)
    t_chk = np.linspace(0.0, period, 4 * Ns + 1)
    rng = np.random.default_rng(seed)
    q0r, ar, br = _random_start(robot, lim, margin, K, f0, rng, t_chk, idf)

    # the column scaling D from the random start
    W0 = stacked(Yb, *fourier(t_obj, q0r, ar, br, f0))
    norms = np.linalg.norm(W0, axis=0)
    if np.any(norms == 0):
        j = int(np.flatnonzero(norms == 0)[0])
        raise LimitError(f"{who}: base parameter {j + 1} has an all-zero regressor column on the random start")
    D = 1.0 / norms

    # decision x = [q0 (n), a (n K), b (n K)]; q at times t is linear in x
    x = ca.MX.sym("x", n + 2 * n * K)
    q0s = x[:n]
    As = ca.reshape(x[n:n + n * K], K, n).T  # (n, K), row-major per joint
    Bs = ca.reshape(x[n + n * K:], K, n).T

    def traj(t):
        S, C, k, w = _basis(t, K, f0)
        Sd, Cd = ca.DM(S), ca.DM(C)
        q = ca.repmat(q0s.T, t.shape[0], 1) + ca.mtimes(Sd, As.T) + ca.mtimes(Cd, Bs.T)
        qd = ca.mtimes(ca.DM(C * (k * w)), As.T) - ca.mtimes(ca.DM(S * (k * w)), Bs.T)
        qdd = -ca.mtimes(ca.DM(S * (k * w) ** 2), As.T) - ca.mtimes(ca.DM(C * (k * w) ** 2), Bs.T)
        return q, qd, qdd  # (N, n) each

    q, qd, qdd = traj(t_obj)
    out = Yb.map(Ns)(q.T, qd.T, qdd.T)  # (n, Ns * b)
    b = W0.shape[1]
    W = ca.vertcat(*[out[:, s * b:(s + 1) * b] for s in range(Ns)]) @ ca.diag(ca.DM(D))
    A = ca.mtimes(W.T, W)
    Ap, Bp = A, ca.solve(A, ca.DM.eye(b))  # A and A^-1, then squared to A^(P/2), A^(-P/2)
    for _ in range(int(round(math.log2(SURROGATE_P))) - 1):
        Ap, Bp = ca.mtimes(Ap, Ap), ca.mtimes(Bp, Bp)
    f = (ca.log(ca.sumsqr(Ap)) + ca.log(ca.sumsqr(Bp))) / SURROGATE_P

    k = np.arange(1, K + 1, dtype=float)
    g, lbg, ubg = [], [], []
    g += [ca.mtimes(As, ca.DM(k)), ca.mtimes(Bs, ca.DM(k ** 2))]  # rest at both ends
    lbg += [np.zeros(2 * n)]
    ubg += [np.zeros(2 * n)]
    qc, qdc, qddc = traj(t_chk)
    lo, hi = lim.position[:, 0], lim.position[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    Nc = t_chk.shape[0]
    g.append(ca.vec(qc))
    lbg.append(np.repeat(mid - margin * half, Nc))  # column-major vec: joint blocks of Nc samples
    ubg.append(np.repeat(mid + margin * half, Nc))
    for j in range(n):
        if math.isfinite(lim.speed[j]):
            g.append(qdc[:, j])
            lbg.append(np.full(Nc, -margin * lim.speed[j]))
            ubg.append(np.full(Nc, margin * lim.speed[j]))
    tau = idf.map(Nc)(qc.T, qdc.T, qddc.T)  # (n, Nc)
    for j in range(n):
        if math.isfinite(lim.torque[j]):
            g.append(tau[j, :].T)
            lbg.append(np.full(Nc, -margin * lim.torque[j]))
            ubg.append(np.full(Nc, margin * lim.torque[j]))
    if zones:
        P = robot.functions["fk"].map(Nc)(qc.T)  # (4, 4 Nc)
        px, py = P[0, 3::4], P[1, 3::4]
        for z in zones:
            g.append(((px - z.center[0]) ** 2 + (py - z.center[1]) ** 2).T)
            lbg.append(np.full(Nc, (z.radius * (1 + KEEP_OUT_MARGIN)) ** 2))
            ubg.append(np.full(Nc, np.inf))
    G = ca.vertcat(*g)
    x0 = np.concatenate([q0r, ar.reshape(-1), br.reshape(-1)])
    opts = {"ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.max_iter": int(max_iter),
            "ipopt.hessian_approximation": "limited-memory", "ipopt.tol": 1e-6, "ipopt.acceptable_tol": 1e-4}
    lbg, ubg = np.concatenate(lbg), np.concatenate(ubg)
    cb = _Progress(x.shape[0], G.shape[0], progress, 10, lbg, ubg)
    opts["iteration_callback"] = cb
    solver = ca.nlpsol("excitation", "ipopt", {"x": x, "f": f, "g": G}, opts)
    t0 = time.perf_counter()
    sol = solver(x0=x0, lbg=lbg, ubg=ubg)
    secs = time.perf_counter() - t0
    st = solver.stats()
    xs = np.array(sol["x"]).ravel()
    if cb.best[1] is not None and not cb.best[0] >= float(sol["f"]):  # the last iterate is not the best kept one
        xs = cb.best[1]
    q0o, ao, bo = xs[:n], xs[n:n + n * K].reshape(n, K), xs[n + n * K:].reshape(n, K)
    ao, bo = _rest_projection(ao, bo, k)  # the rest conditions to rounding (IPOPT keeps them to its tolerance)
    status = str(st.get("return_status", "?"))
    success = bool(st.get("success", False)) or status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")

    # the output samples over the whole duration, and the checks on them
    N = int(round(T * fs)) + 1
    t = np.arange(N) / fs
    qo, qdo, qddo = fourier(t, q0o, ao, bo, f0)
    tau_o = _eval(idf, qo, qdo, qddo)
    viol = violations_at(robot, lim, t, qo, qdo, tau_o, zones, "output samples")
    broken = [v for v in viol.values() if v.amount > 0]
    if broken:
        raise LimitError(f"{who}: IPOPT found no trajectory within every limit in {int(max_iter)} iterations "
                         f"({status}): " + "; ".join(str(v) for v in broken) + "; allow more iterations (max_iter) "
                         f"or fewer constraints")
    qr = fourier(t, q0r, ar, br, f0)
    Wo, Wr = stacked(Yb, qo, qdo, qddo), stacked(Yb, *qr)
    return Excitation(t=t, q=qo, qd=qdo, qdd=qddo, tau=tau_o, q0=q0o, a=ao, b=bo, base_frequency=f0,
                      cond=condition_number(Wo * D), cond_random=condition_number(Wr * D),
                      cond_raw=condition_number(Wo), cond_random_raw=condition_number(Wr),
                      iterations=int(st.get("iter_count", cb.k)), status=status, success=success, solve_seconds=secs,
                      violations=viol, random=(q0r, ar, br))

