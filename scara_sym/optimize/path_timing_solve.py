"""The two solvers of time_optimal_path, on the constraint rows of a path grid.

Along a path q(s) with x = sd^2, u = sdd and y = sd >= 0 (the path followed forwards):

    qd = dq y,   qdd = dq u + ddq x,
    tau = M dq u + (M ddq + C(q, dq) dq) x + B G^2 dq y + (G(q) + |G| Tc(sign dq)) = a u + b x + d y + c.

a, b, c, d come from the generated Functions in batch calls over the grid (inverse_dynamics and
friction_torque; `dynamics_terms`), never from a formula written here. Every limit is then a row
A u + B x + D y + C in [LO, HI] at each grid point (`rows`): torque (a, b, d, c), joint acceleration
(dq, ddq, 0, 0), the tool's tangential acceleration along the path (|p'|, d|p'|/ds, 0, 0); speed
limits are upper bounds on x alone ((v / |dq|)^2, (v_tool / |p'|)^2).

"reachability" (TOPP-RA's scheme, Pham and Pham 2018): with D = 0 each row is linear in (u, x), so
at a grid point the feasible set is a convex polygon and, for a fixed x, u lies between the largest
lower line and the smallest upper line. The controllable sets K_i = [L_i, U_i] (the x from which the
end can still be reached) follow backwards, K_i = {x admissible: some u keeps x + 2 ds u in K_i+1},
and each is the solution of one-variable linear inequalities: for every lower line l_j(x),
x + 2 ds l_j(x) <= U_i+1, for every upper line h_k(x), x + 2 ds h_k(x) >= L_i+1 (closed form, a
few float operations per line). The forward pass then takes the largest reachable x at each next
point inside its controllable set: x_i+1 = min(U_i+1, x_i + 2 ds h(x_i)), which is time-optimal for
the discretised problem (TOPP-RA's theorem). The admissible x at each point (the maximum velocity
curve) is computed for the whole grid at once, from every pair of lower and upper lines. The two
sequential passes are CasADi mapaccum Functions of CHUNK intervals, compiled to C by the project's
backend (scara_sym.compiled: cached on disk by content hash, CasADi's interpreter without a
compiler) and called through their buffers on numpy memory: a few microseconds per 100 intervals.

"nlp": the same grid and rows as a smooth NLP in y (sd at the grid points), u_i = (y_i+1^2 - y_i^2)
/ (2 ds_i), minimising sum 2 ds_i / (y_i + y_i+1), solved by IPOPT through CasADi, warm-started from
the reachability answer without the terms it cannot take: viscous friction (d y, not linear in
(u, x)) and joint jerk ((qdd_i+1 - qdd_i) (y_i + y_i+1) / (2 ds_i) between grid points).

Discretisation ("interpolation", the default, as toppra's): the rows of point i+1 are imposed on
the interval's (u_i, x_i) too (x_i+1 = x_i + 2 ds u_i), so each limit holds at both ends of every
interval; "collocation": only at point i.
"""
from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np

from .. import compiled

__all__ = ["dynamics_terms", "tool_terms", "Rows", "rows", "reachability", "nlp", "admissible", "XMAX"]

XMAX = 1e12  # sd^2 beyond this is "unbounded": no limit holds the speed there


def dynamics_terms(robot, q, dq, ddq):
    """(a, b, d, c), each (K, n): tau = a u + b x + d y + c along the path (module docstring), from the
    robot's inverse_dynamics and friction_torque in batch calls. Coulomb friction takes the sign of dq
    (exact along a path followed forwards, sd > 0; at rest it is the friction the motion must break)."""
    z = np.zeros_like(q)
    g0 = robot.inverse_dynamics(q, z, z)            # G(q): F(0) = 0 exactly
    a = robot.inverse_dynamics(q, z, dq) - g0       # M(q) dq
    F1 = robot.friction_torque(dq)
    F2 = robot.friction_torque(2 * dq)
    d = F2 - F1                                     # B G^2 dq (Coulomb is the same at dq and 2 dq)
    b = robot.inverse_dynamics(q, dq, ddq) - g0 - F1   # M ddq + C(q, dq) dq
    c = g0 + (F1 - d)                               # G(q) + |G| Tc(sign dq)
    return np.atleast_2d(a), np.atleast_2d(b), np.atleast_2d(d), np.atleast_2d(c)


def tool_terms(robot, q, dq, ddq, accel_term):
    """(|p'|, d|p'|/ds), each (K,): the tool point's speed per unit sd and the rate of that along s
    (p' = J dq, p'' = J ddq + (dJ/ds) dq, the position rows of the generated jacobian)."""
    J = robot.jacobian(q)[:, :3, :]
    p1 = np.einsum("kij,kj->ki", J, dq)
    K = q.shape[0]
    extra = np.array(accel_term.map(K)(q.T, dq.T)).T[:, :3]
    p2 = np.einsum("kij,kj->ki", J, ddq) + extra
    nrm = np.linalg.norm(p1, axis=1)
    return nrm, np.einsum("ki,ki->k", p1, p2) / np.where(nrm > 0, nrm, 1.0)


class Rows:
    """Constraint rows over a grid of K points: A u + B x + D y + C in [LO, HI], each (K, m), with
    names (m,) and kinds (m,) ("torque", "acceleration", "tool acceleration"); xcap (K, r) upper
    bounds on x with their names (r,) ("speed", "tool speed"); joints (m,) and cap_joints (r,) the
    0-based joint of each (None: the tool)."""

    def __init__(self, K):
        self.K = K
        self.cols = []   # (name, kind, joint, A, B, D, C, LO, HI)
        self.caps = []   # (name, kind, joint, xcap)
        self.left = None  # (indices, Rows of those points from the left: a corner's incoming side)

    def next_arrays(self):
        """The arrays of points 1..K-1 as the interval before each sees them: at a corner, its rows
        from the incoming side (self.left)."""
        if self.left is None:
            return [a[1:] for a in self.arrays()]
        arrs = [a[1:].copy() for a in self.arrays()]
        if self.left is not None:
            idx, R2 = self.left
            for a, b in zip(arrs, R2.arrays()):
                a[np.asarray(idx) - 1] = b
        return arrs

    def add(self, name, kind, joint, A, B, D, C, LO, HI):
        self.cols.append((name, kind, joint, A, B, D, C, LO, HI))
        self._arrays = None

    def cap(self, name, kind, joint, xcap):
        self.caps.append((name, kind, joint, xcap))

    def arrays(self):
        """(A, B, D, C, LO, HI), each (K, m) (made once; read-only)."""
        if getattr(self, "_arrays", None) is None:
            K, m = self.K, len(self.cols)
            out = np.empty((6, K, m))
            for j, c in enumerate(self.cols):
                for i in range(6):
                    out[i, :, j] = c[3 + i]
            out.setflags(write=False)
            self._arrays = tuple(out)
        return self._arrays

    @property
    def names(self):
        return [c[0] for c in self.cols]

    @property
    def xcap(self):
        if not self.caps:
            return np.full(self.K, np.inf)
        return np.min(np.column_stack([c[3] for c in self.caps]), axis=1)

    @property
    def has_viscous(self):
        return bool(len(self.cols)) and bool(np.any(self.arrays()[2] != 0))


def rows(robot, limits, q, dq, ddq, tool=None, label=None) -> Rows:
    """The rows of every limit in `limits` (a PathLimits) along the grid (q, dq, ddq (K, n));
    tool: (|p'|, d|p'|/ds) when a tool limit is given. label(j) names joint j."""
    K = q.shape[0]
    R = Rows(K)
    a, b, d, c = dynamics_terms(robot, q, dq, ddq)
    R.terms = (a, b, d, c)
    for j in range(robot.n):
        L = limits.joint.torque[j]
        if math.isfinite(L):
            R.add(f"torque of {label(j)}", "torque", j, a[:, j], b[:, j], d[:, j], c[:, j], -L, L)
    for j in range(robot.n):
        A = limits.acceleration[j]
        if math.isfinite(A):
            R.add(f"acceleration of {label(j)}", "acceleration", j, dq[:, j], ddq[:, j], 0.0, 0.0, -A, A)
    for j in range(robot.n):
        v = limits.joint.speed[j]
        if math.isfinite(v):
            with np.errstate(divide="ignore"):
                R.cap(f"speed of {label(j)}", "speed", j, np.where(dq[:, j] != 0, (v / np.abs(dq[:, j])) ** 2, np.inf))
    if tool is not None:
        nrm, rate = tool
        if math.isfinite(limits.tool_speed):
            with np.errstate(divide="ignore"):
                R.cap("tool speed", "tool speed", None, np.where(nrm > 0, (limits.tool_speed / nrm) ** 2, np.inf))
        if math.isfinite(limits.tool_acceleration):
            At = limits.tool_acceleration
            R.add("tool acceleration", "tool acceleration", None, nrm, rate, 0.0, 0.0, -At, At)
    return R


def _lines(A, B, C, LO, HI):
    """Per point, the lower and upper lines of u in x, (P, Q) each (K, m) (inf/-inf where absent), and
    the rows with A = 0 as x bounds (lo (K,), hi (K,))."""
    scale = np.maximum(np.abs(A).max(axis=0, initial=0.0), 1e-300)
    live = np.abs(A) > 1e-12 * scale
    Asafe = np.where(live, A, 1.0)
    pos = A > 0
    with np.errstate(invalid="ignore"):
        p_hi = np.where(pos, HI - C, LO - C) / Asafe
        p_lo = np.where(pos, LO - C, HI - C) / Asafe
    q_ = -B / Asafe
    up_P = np.where(live & np.isfinite(p_hi), p_hi, np.inf)
    lo_P = np.where(live & np.isfinite(p_lo), p_lo, -np.inf)
    up_Q = np.where(np.isfinite(up_P), q_, 0.0)
    lo_Q = np.where(np.isfinite(lo_P), q_, 0.0)
    # rows with A = 0: LO - C <= B x <= HI - C
    xlo = np.zeros(A.shape[0])
    xhi = np.full(A.shape[0], np.inf)
    infeasible = np.zeros(A.shape, dtype=bool)
    dead = ~live
    if dead.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            r1 = (LO - C) / B
            r2 = (HI - C) / B
        bpos, bneg, bzero = dead & (B > 0), dead & (B < 0), dead & (B == 0)
        xhi = np.minimum(xhi, np.where(bpos, r2, np.inf).min(axis=1))
        xlo = np.maximum(xlo, np.where(bpos, r1, -np.inf).max(axis=1))
        xhi = np.minimum(xhi, np.where(bneg, r1, np.inf).min(axis=1))
        xlo = np.maximum(xlo, np.where(bneg, r2, -np.inf).max(axis=1))
        infeasible = bzero & ((C < LO) | (C > HI))
    return (lo_P, lo_Q), (up_P, up_Q), xlo, xhi, infeasible


def _map_next(A1, B1, C1, ds):
    """Rows of point i+1 (A1, B1, C1: points 1..K-1) in the (u_i, x_i) of the interval before it:
    A' = A + 2 ds B (x_i+1 = x_i + 2 ds u_i)."""
    return A1 + 2 * ds[:, None] * B1, B1, C1


def admissible(lines_lo, lines_up, xlo, xhi):
    """The admissible x per point: [xlo, xhi] and lower line <= upper line for every pair (a convex set
    in x: an interval). Returns (lo, hi) (K,), hi < lo where empty."""
    (lP, lQ), (uP, uQ) = lines_lo, lines_up
    lo, hi = xlo.copy(), xhi.copy()
    if lP.shape[1] and uP.shape[1]:
        c0 = lP[:, :, None] - uP[:, None, :]   # (K, m, m): l_j(x) - h_k(x) = c0 + c1 x <= 0
        c1 = lQ[:, :, None] - uQ[:, None, :]
        fin = np.isfinite(c0)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(fin & (c1 != 0), -c0 / np.where(c1 != 0, c1, 1.0), 0.0)
        hi = np.minimum(hi, np.where(fin & (c1 > 0), r, np.inf).reshape(len(hi), -1).min(axis=1))
        lo = np.maximum(lo, np.where(fin & (c1 < 0), r, -np.inf).reshape(len(lo), -1).max(axis=1))
        bad = (fin & (c1 == 0) & (c0 > 0)).reshape(len(lo), -1).any(axis=1)
        hi = np.where(bad, -np.inf, hi)
    return lo, hi


_PASSES = {}


CHUNK = 100  # intervals per call of a pass Function


def _run(f, state, P):
    """Run a pass over the columns of P (rows: the per-interval parameters), CHUNK intervals per call
    of `f` (a _Pass; the last chunk padded with copies of its final column, whose outputs are
    dropped): the per-interval outputs (rows, columns of P)."""
    m, T = P.shape
    PT = np.ascontiguousarray(P.T)  # row-major (T, m): each chunk of rows is CasADi's column-major (m, CHUNK)
    outs = []
    state = np.ascontiguousarray(state, dtype=float)
    for a in range(0, T, CHUNK):
        blk = PT[a:a + CHUNK]
        w = blk.shape[0]
        if w < CHUNK:
            blk = np.vstack([blk, np.repeat(blk[-1:], CHUNK - w, axis=0)])
        acc, o = f(state, blk)
        outs.append(o[:w].T)
        state = acc[w - 1].copy()
    return np.hstack(outs)


class _Pass:
    """A pass Function called through its buffer on numpy memory (no argument conversion): compiled C
    from the project's compiled backend when a compiler works (scara_sym.compiled, cached on disk),
    else CasADi's virtual machine."""

    def __init__(self, f):
        self.f, self.kind = f, "interpreted"
        backend = _backend()
        if backend is not None:
            try:
                self.f = compiled.build(f, backend.compiler, backend.folder, chunks=(1,)).single
                self.kind = "compiled"
            except compiled.CompileError:
                pass
        self.n_acc, self.n_out = f.size1_out(0), f.size1_out(1)

    def __call__(self, state, blk):
        buf, trig = self.f.buffer()
        acc, out = np.empty((CHUNK, self.n_acc)), np.empty((CHUNK, self.n_out))
        buf.set_arg(0, memoryview(state))
        buf.set_arg(1, memoryview(np.ascontiguousarray(blk).reshape(-1)))
        buf.set_res(0, memoryview(acc.reshape(-1)))
        buf.set_res(1, memoryview(out.reshape(-1)))
        trig()
        return acc, out


_BACKEND = []


def _backend():
    """The compiled backend of the session ($SCARA_SYM_BACKEND, as robots use), or None: interpret."""
    if not _BACKEND:
        try:
            b = compiled.select_backend()
        except compiled.CompileError:
            b = None
        _BACKEND.append(b if b is not None and b.kind == "compiled" else None)
    return _BACKEND[0]


def line_slots(m: int) -> int:
    """The number of line slots a pass Function has for m lines: 8, 16, 32, ... (absent lines padded),
    so that few pass Functions serve every problem."""
    k = 8
    while k < m:
        k *= 2
    return k


def _pass_functions(ml: int, mu: int):
    """The backward and forward passes as CasADi mapaccum Functions over CHUNK intervals (memoised by
    the line counts): the recursion run by CasADi's virtual machine, a call per CHUNK intervals.

    backward: state (L, U) of point i+1, parameters per interval (beta, alpha of each lower line, the
    same of each upper line, the admissible lo, hi) -> (L_i, U_i, empty flag);
    forward: state x_i, parameters (P, Q of each upper line, P, Q of each lower line, 2 ds, L_i+1,
    U_i+1) -> x_i+1 = min(U_i+1, x_i + 2 ds min_k h_k(x_i)), kept >= L_i+1 and the slowest step."""
    key, steps = (ml, mu), CHUNK
    if key in _PASSES:
        return _PASSES[key]
    st = ca.SX.sym("st", 2)
    p = ca.SX.sym("p", 2 * ml + 2 * mu + 2)
    L1, U1 = st[0], st[1]
    lb, la = p[:ml], p[ml:2 * ml]
    ub, ua = p[2 * ml:2 * ml + mu], p[2 * ml + mu:2 * ml + 2 * mu]
    lo, hi = p[2 * ml + 2 * mu], p[2 * ml + 2 * mu + 1]
    inf = ca.inf
    for j in range(ml):
        r = (U1 - la[j]) / lb[j]
        hi = ca.fmin(hi, ca.if_else(lb[j] > 0, r, inf))
        lo = ca.fmax(lo, ca.if_else(lb[j] < 0, r, -inf))
    for k in range(mu):
        r = (L1 - ua[k]) / ub[k]
        lo = ca.fmax(lo, ca.if_else(ub[k] > 0, r, -inf))
        hi = ca.fmin(hi, ca.if_else(ub[k] < 0, r, inf))
    tol = 1e-9 * ca.fmax(1.0, ca.fabs(lo))
    empty = hi < lo - tol
    new = ca.vertcat(lo, ca.fmax(hi, lo))
    back = _Pass(ca.Function("topp_back", [st, p], [new, ca.vertcat(lo, hi, empty)]).mapaccum(
        f"topp_back_{ml}_{mu}", steps))
    x = ca.SX.sym("x")
    f = ca.SX.sym("f", 2 * mu + 2 * ml + 3)
    uh = inf
    for k in range(mu):
        uh = ca.fmin(uh, f[k] + f[mu + k] * x)
    ul = -inf
    for j in range(ml):
        ul = ca.fmax(ul, f[2 * mu + j] + f[2 * mu + ml + j] * x)
    d2, Ln, Un = f[2 * mu + 2 * ml], f[2 * mu + 2 * ml + 1], f[2 * mu + 2 * ml + 2]
    nxt = ca.fmin(Un, x + d2 * uh)
    nxt = ca.fmin(ca.fmax(nxt, ca.fmax(Ln, x + d2 * ul)), Un)
    nxt = ca.fmax(nxt, 0.0)
    fwd = _Pass(ca.Function("topp_fwd", [x, f], [nxt, nxt]).mapaccum(f"topp_fwd_{ml}_{mu}", steps))
    _PASSES[key] = (back, fwd)
    if len(_PASSES) > 64:
        _PASSES.pop(next(iter(_PASSES)))
    return back, fwd


class Infeasible(Exception):
    """Raised inside the solver: at grid point `index`, why (`reason`: "admissible", "controllable",
    "start", "stuck")."""

    def __init__(self, index, reason):
        super().__init__(reason)
        self.index, self.reason = index, reason


def reachability(s, R: Rows, x_start, x_end, stops, discretization: str):
    """x (K,) and u (K-1,) of the time-optimal discretised profile, and the diagnostics: admissible
    (lo, hi) and controllable (L, U) per point (K,). x_start, x_end: sd^2 at the ends (None: free).
    Raises Infeasible."""
    A, B, D, C, LO, HI = R.arrays()
    K = len(s)
    ds = np.diff(s)
    cap = np.minimum(R.xcap, XMAX)
    lines = _lines(A, B, C, LO, HI)
    (lP, lQ), (uP, uQ), xlo, xhi, bad = lines
    # interval lines: point i's own, and (interpolation) point i+1's mapped to (u_i, x_i)
    iP, iQ, jP, jQ = lP[:-1], lQ[:-1], uP[:-1], uQ[:-1]
    ilo, ihi, ibad = xlo[:-1].copy(), xhi[:-1].copy(), bad[:-1].any(axis=1)
    if discretization == "interpolation" and K > 1:
        An, Bn, _Dn, Cn, LOn, HIn = R.next_arrays()
        A2, B2, C2 = _map_next(An, Bn, Cn, ds)
        (lP2, lQ2), (uP2, uQ2), xlo2, xhi2, bad2 = _lines(A2, B2, C2, LOn, HIn)
        iP, iQ = np.hstack([iP, lP2]), np.hstack([iQ, lQ2])
        jP, jQ = np.hstack([jP, uP2]), np.hstack([jQ, uQ2])
        ilo, ihi = np.maximum(ilo, xlo2), np.minimum(ihi, xhi2)   # mapped rows with A' = 0 bound x_i
        ibad = ibad | bad2.any(axis=1)
    adm_lo, adm_hi = np.empty(K), np.empty(K)
    adm_lo[:-1], adm_hi[:-1] = admissible((iP, iQ), (jP, jQ), ilo, np.minimum(ihi, cap[:-1]))
    adm_hi[:-1] = np.where(ibad, -np.inf, adm_hi[:-1])
    lo_e, hi_e = admissible((lP[-1:], lQ[-1:]), (uP[-1:], uQ[-1:]), xlo[-1:], np.minimum(xhi[-1:], cap[-1:]))
    adm_lo[-1], adm_hi[-1] = lo_e[0], (-np.inf if bad[-1].any() else hi_e[0])
    for k in stops:
        adm_hi[k] = min(adm_hi[k], 0.0)
    tol = 1e-9 * max(1.0, float(np.max(np.where(np.isfinite(adm_hi), np.abs(adm_hi), 0.0), initial=0.0)))
    empty = np.flatnonzero(adm_hi < adm_lo - tol)
    if empty.size:
        raise Infeasible(int(empty[0]), "admissible")
    # per interval: beta x <= U - alpha for the lower lines, beta' x >= L - alpha' for the upper ones
    two = 2 * ds[:, None]
    lb, la = 1 + two * iQ, two * iP          # absent lower lines: alpha = -inf (no bound)
    ub, ua = 1 + two * jQ, two * jP          # absent upper lines: alpha = +inf
    lb = np.where(lb == 0, 1e-300, lb)       # beta = 0: the condition r >= 0 alone, which 1e-300 keeps exactly
    ub = np.where(ub == 0, 1e-300, ub)
    ml, mu = line_slots(lb.shape[1]), line_slots(ub.shape[1])
    pad = lambda a, k, v: np.hstack([a, np.full((a.shape[0], k - a.shape[1]), v)])  # noqa: E731
    lb, la, ub, ua = pad(lb, ml, 1.0), pad(la, ml, -np.inf), pad(ub, mu, 1.0), pad(ua, mu, np.inf)
    iP, iQ, jP, jQ = pad(iP, ml, -np.inf), pad(iQ, ml, 0.0), pad(jP, mu, np.inf), pad(jQ, mu, 0.0)
    L_end, U_end = (adm_lo[-1], adm_hi[-1]) if x_end is None else (max(adm_lo[-1], x_end), min(adm_hi[-1], x_end))
    if U_end < L_end - tol:
        raise Infeasible(K - 1, "end")
    back, fwd = _pass_functions(ml, mu)
    P = np.vstack([lb.T, la.T, ub.T, ua.T, adm_lo[None, :-1], adm_hi[None, :-1]])[:, ::-1]
    out = _run(back, np.array([L_end, U_end]), P)[:, ::-1]   # (3, K-1): L_i, U_i, empty flag, i = 0..K-2
    empty = np.flatnonzero(out[2] > 0)
    if empty.size:
        raise Infeasible(int(empty[-1]), "controllable")
    Lc = np.append(out[0], L_end)
    Uc = np.append(np.maximum(out[1], out[0]), U_end)
    if x_start is None:
        x_start = Uc[0]
    if not (Lc[0] - tol <= x_start <= Uc[0] + tol):
        raise Infeasible(0, "start")
    x_first = min(max(x_start, Lc[0]), Uc[0])
    F = np.vstack([jP.T, np.where(np.isfinite(jP), jQ, 0.0).T, iP.T, np.where(np.isfinite(iP), iQ, 0.0).T,
                   2 * ds[None, :], Lc[None, 1:], Uc[None, 1:]])
    xs = _run(fwd, np.array([x_first]), F)
    x = np.concatenate([[x_first], xs.reshape(-1)])
    u = np.diff(x) / (2 * ds)
    Lc, Uc = list(Lc), list(Uc)
    return np.array(x), np.array(u), (adm_lo, adm_hi), (np.array(Lc), np.array(Uc))


_NLPS = {}


def _nlp_solver(K, m, n, interpolation, jerk_joints, ipopt_options, verbose):
    """The IPOPT solver of the NLP for K grid points and m rows, its coefficients parameters (memoised by
    the structure: a new path of the same size reuses it): (solver, number of constraints)."""
    key = (K, m, n, interpolation, jerk_joints, repr(sorted((ipopt_options or {}).items())), verbose)
    if key in _NLPS:
        return _NLPS[key]
    y = ca.SX.sym("y", K)
    A, B, D, C = (ca.SX.sym(nm, K, m) for nm in "ABDC")
    An, Bn, Dn, Cn = (ca.SX.sym(nm + "n", K - 1, m) for nm in "ABDC")
    ds = ca.SX.sym("ds", K - 1)
    dq, ddq = ca.SX.sym("dq", K, n), ca.SX.sym("ddq", K, n)
    x = y ** 2
    u = (x[1:] - x[:-1]) / (2 * ds)
    g = []

    def add_rows(a, b, e, c, uu, xx, yy):
        for j in range(m):
            g.append(a[:, j] * uu + b[:, j] * xx + e[:, j] * yy + c[:, j])

    add_rows(A[:-1, :], B[:-1, :], D[:-1, :], C[:-1, :], u, x[:-1], y[:-1])
    if interpolation:
        add_rows(An, Bn, Dn, Cn, u, x[1:], y[1:])
    else:
        add_rows(A[-1, :], B[-1, :], D[-1, :], C[-1, :], u[-1], x[-1], y[-1])
    for j in jerk_joints:
        qdd = dq[:-1, j] * u + ddq[:-1, j] * x[:-1]
        g.append((qdd[1:] - qdd[:-1]) * (y[1:-1] + y[:-2]) / (2 * ds[:-1]))
    f = ca.sum1(2 * ds / (y[1:] + y[:-1]))
    G = ca.vertcat(*g)
    P = ca.vertcat(ca.vec(A), ca.vec(B), ca.vec(D), ca.vec(C), ca.vec(An), ca.vec(Bn), ca.vec(Dn), ca.vec(Cn), ds,
                   ca.vec(dq), ca.vec(ddq))
    opts = {"ipopt.print_level": 5 if verbose else 0, "ipopt.sb": "yes", "print_time": False, "ipopt.tol": 1e-9,
            "ipopt.acceptable_tol": 1e-7, "ipopt.max_iter": 3000, "ipopt.mu_strategy": "monotone"}
    opts.update({f"ipopt.{k}": v for k, v in (ipopt_options or {}).items()})
    solver = ca.nlpsol("path_timing", "ipopt", {"x": y, "f": f, "g": G, "p": P}, opts)
    _NLPS[key] = solver
    if len(_NLPS) > 16:
        _NLPS.pop(next(iter(_NLPS)))
    return solver


def nlp(s, R: Rows, x_start, x_end, stops, discretization, jerk, dq, ddq, warm, ipopt_options=None, verbose=False):
    """The NLP in y = sd (module docstring): (x (K,), u (K-1,), status, success, iterations, build, solve).
    x_start, x_end None: free."""
    t0 = time.perf_counter()
    A, B, D, C, LO, HI = R.arrays()
    K, m = A.shape
    n = dq.shape[1]
    ds = np.diff(s)
    interp = discretization == "interpolation"
    jj = tuple(j for j in range(n) if jerk is not None and math.isfinite(jerk[j])) if K > 2 else ()
    solver = _nlp_solver(K, m, n, interp, jj, ipopt_options, verbose)
    An, Bn, Dn, Cn, LOn, HIn = R.next_arrays()
    glo = [LO[:-1].T.reshape(-1)] + ([LOn.T.reshape(-1)] if interp else [LO[-1]])
    ghi = [HI[:-1].T.reshape(-1)] + ([HIn.T.reshape(-1)] if interp else [HI[-1]])
    for j in jj:
        glo.append(np.full(K - 2, -jerk[j]))
        ghi.append(np.full(K - 2, jerk[j]))
    p = np.concatenate([A.T.reshape(-1), B.T.reshape(-1), D.T.reshape(-1), C.T.reshape(-1), An.T.reshape(-1),
                        Bn.T.reshape(-1), Dn.T.reshape(-1), Cn.T.reshape(-1), ds,
                        dq.T.reshape(-1), ddq.T.reshape(-1)])
    cap = np.sqrt(np.minimum(R.xcap, XMAX))
    lbx, ubx = np.zeros(K), cap.copy()
    if x_start is not None:
        lbx[0] = ubx[0] = math.sqrt(x_start)
    if x_end is not None:
        lbx[-1] = ubx[-1] = math.sqrt(x_end)
    for k in stops:
        lbx[k] = ubx[k] = 0.0
    y0 = np.clip(warm, lbx, ubx)
    build = time.perf_counter() - t0
    t1 = time.perf_counter()
    sol = solver(x0=y0, p=p, lbx=lbx, ubx=ubx, lbg=np.concatenate(glo), ubg=np.concatenate(ghi))
    solve = time.perf_counter() - t1
    st = solver.stats()
    ys = np.maximum(np.array(sol["x"]).reshape(-1), 0.0)
    xs = ys ** 2
    us = (xs[1:] - xs[:-1]) / (2 * ds)
    return xs, us, st.get("return_status", "?"), bool(st.get("success", False)), int(st.get("iter_count", 0)), \
        build, solve
