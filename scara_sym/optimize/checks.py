"""The checks of a problem and of its result: endpoints, via points and keep-out zones before the
solve; the limit violations at the knots, the CVODES re-simulation of the optimal torques after
it; and, when IPOPT fails, the elastic re-solve that names the limit that cannot be met."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import casadi as ca
import numpy as np

from ..errors import InputError, LimitError, ScaraSymError, UnreachableError
from .model import evaluate
from .objectives import REGISTRY
from .problem import Limits, Problem, TrajectoryOptimizationError, Via, joint_label, joint_units, vector
from .results import Resimulation, Violation
from .transcription import solve

__all__ = ["RESIM_TOLERANCES", "knot_times", "violations_at", "worst_violation", "resimulate", "check_rest",
           "within", "check_position", "check_keep_out", "via_points", "diagnose", "failure"]

RESIM_TOLERANCES = {"rtol": 1e-10, "atol": 1e-12}  # CVODES's, for the re-simulation


def knot_times(phases, Ts) -> tuple[np.ndarray, list]:
    """The knot times (K + 1,) of the phases of durations Ts, and the (name, t0, t1, k0, k1) of each phase."""
    t, table, off, k0 = [0.0], [], 0.0, 0
    for p, T in zip(phases, Ts):
        t += list(off + (np.arange(1, p.N + 1) * (T / p.N)))
        table.append((p.name, off, off + T, k0, k0 + p.N))
        off += T
        k0 += p.N
    return np.array(t), table


def violations_at(robot, lim: Limits, t, q, qd, tau, keep_out, where: str) -> dict:
    """Limit name -> the largest Violation over the samples t (K,) of q, qd, tau (K, n) (tau None: not checked)."""
    out = {}
    lo, hi = lim.position[:, 0], lim.position[:, 1]
    ex = np.maximum(lo - q, q - hi)
    out["position"] = worst_violation(robot, "joint position limit", ex, t, q, np.where(q < lo, lo, hi), 0, where)
    out["speed"] = worst_violation(robot, "joint speed limit", np.abs(qd) - lim.speed, t, np.abs(qd),
                          np.broadcast_to(lim.speed, qd.shape), 1, where)
    if tau is not None:
        out["torque"] = worst_violation(robot, "torque limit", np.abs(tau) - lim.torque, t, np.abs(tau),
                               np.broadcast_to(lim.torque, tau.shape), 2, where)
    if keep_out:
        P = robot.fk(q)[:, :3, 3]
        depth = np.stack([z.depth(P) for z in keep_out], axis=1)  # (K, zones)
        k, zi = np.unravel_index(int(np.argmax(depth)), depth.shape)
        amount = max(float(depth[k, zi]), 0.0)
        z = keep_out[zi]
        out["keep-out"] = Violation("keep-out zone", amount, "m", None,
                                    f"zone {zi + 1} (centre ({z.center[0]:g}, {z.center[1]:g}) m, radius "
                                    f"{z.radius:g} m)", float(t[k]), float(z.radius - depth[k, zi]),
                                    float(z.radius), where)
    return out


def worst_violation(robot, name, excess, t, value, limit, unit_index, where) -> Violation:
    """The largest excess (K, n) as a Violation (unit_index: 0 position, 1 speed, 2 effort)."""
    excess = np.where(np.isfinite(excess), excess, -np.inf)
    if excess.size == 0 or not np.isfinite(excess).any():
        return Violation(name, 0.0, "", where=where)
    k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
    unit = joint_units(robot, int(j))[unit_index]
    amount = max(float(excess[k, j]), 0.0)
    return Violation(name, amount, unit, int(j), joint_label(robot, int(j)), float(t[k]), float(value[k, j]),
                     float(limit[k, j]), where)


def resimulate(robot, fd, lim, t, q, qd, tau, hold: str, keep_out, tolerance: float, per_interval: int = 8):
    """Replay tau through FD with CVODES from (q[0], qd[0]); compare with q at the knots."""
    n, K = robot.n, t.shape[0] - 1
    xs, ps, s = ca.SX.sym("x", 2 * n), ca.SX.sym("p", 2 * n + 1), ca.SX.sym("s")
    tau_s = ps[:n] + s * (ps[n:2 * n] - ps[:n])
    ode = ps[2 * n] * ca.vertcat(xs[n:], fd(xs[:n], xs[n:], tau_s))
    grid = list(np.linspace(0.0, 1.0, per_interval + 1)[1:])
    integ = ca.integrator("resim", "cvodes", {"x": xs, "p": ps, "t": s, "ode": ode}, 0.0, grid,
                          {"reltol": RESIM_TOLERANCES["rtol"], "abstol": RESIM_TOLERANCES["atol"],
                           "max_num_steps": 100000})
    x0, p = ca.MX.sym("x0", 2 * n), ca.MX.sym("p", 2 * n + 1)
    X = integ(x0=x0, p=p)["xf"]
    step = ca.Function("resim_step", [x0, p], [X[:, -1], X])
    h = np.diff(t)
    tb = tau[1:] if hold == "linear" else tau[:-1]
    P = np.column_stack([tau[:-1], tb, h]).T
    xN, Xs = step.mapaccum("resim", K)(np.concatenate([q[0], qd[0]]), P)
    Xs = np.array(Xs).T  # (K * per_interval, 2n)
    Xd = np.vstack([np.concatenate([q[0], qd[0]])[None], Xs])
    frac = np.linspace(0.0, 1.0, per_interval + 1)[1:]
    td = np.concatenate([[t[0]], (t[:-1, None] + h[:, None] * frac[None]).reshape(-1)])
    qs, qds = Xd[:, :n], Xd[:, n:]
    knots = np.arange(K + 1) * per_interval
    dev = np.abs(qs[knots] - q).max(axis=0)
    vdev = float(np.abs(qds[knots] - qd).max())
    viol = violations_at(robot, lim, td, qs, qds, None, keep_out, "re-simulation, between the knots too")
    tol = RESIM_TOLERANCES
    return Resimulation(f"cvodes (BDF, rtol {tol['rtol']:g}, atol {tol['atol']:g})", hold, td, qs, qds,
                        per_interval, dev, float(dev.max()), vdev, float(tolerance), bool(dev.max() <= tolerance),
                        viol)


def check_rest(robot, lim, q, what: str, idf, fname: str):
    """Gravity (and static friction) at rest in q within the torque limits, else LimitError."""
    tau = np.asarray(evaluate(idf, q[None], np.zeros((1, robot.n)), np.zeros((1, robot.n)))[0])
    for j in range(robot.n):
        if abs(tau[j]) > lim.torque[j]:
            u = joint_units(robot, j)[2]
            raise LimitError(f"{fname}: {joint_label(robot, j)} needs {abs(tau[j]):.4g} {u} to hold the {what} = "
                             f"{np.array2string(q, precision=4, separator=', ')} at rest against gravity, "
                             f"above its torque limit {lim.torque[j]:.4g} {u} by {abs(tau[j]) - lim.torque[j]:.4g} "
                             f"{u}: no trajectory can rest there (raise the limit or choose another configuration)")


def within(q, lim: Limits) -> bool:
    """q within the position limits (1e-12 of slack)."""
    return bool(np.all(q >= lim.position[:, 0] - 1e-12) and np.all(q <= lim.position[:, 1] + 1e-12))


def check_position(robot, lim, q, what: str, fname: str):
    """LimitError when q leaves the position limits, naming the joint and by how much."""
    for j in range(robot.n):
        lo, hi = lim.position[j]
        if not (lo - 1e-12 <= q[j] <= hi + 1e-12):
            u = joint_units(robot, j)[0]
            by = max(lo - q[j], q[j] - hi)
            raise LimitError(f"{fname}: the {what} puts {joint_label(robot, j)} at {q[j]:.6g} {u}, outside its limits "
                             f"[{lo:.6g}, {hi:.6g}] {u} by {by:.4g} {u}")


def check_keep_out(robot, keep_out, q, what: str, fname: str):
    """UnreachableError when the tool at q is inside a keep-out zone."""
    if not keep_out:
        return
    p = robot.fk(q)[:3, 3]
    for i, z in enumerate(keep_out):
        d = float(z.depth(p))
        if d >= 0:
            raise UnreachableError(f"{fname}: the {what} puts the tool at ({p[0]:.4f}, {p[1]:.4f}) m, inside keep-out "
                                   f"zone {i + 1} (centre ({z.center[0]:g}, {z.center[1]:g}) m, radius {z.radius:g} m)"
                                   f" by {d * 1000:.1f} mm")


def via_points(robot, via, q0, q1, N: int, lim, fname: str) -> list[dict]:
    """The via points as {at, knot, q, source} in knot order: checked, poses solved by the closed-form IK."""
    if via is None:
        return []
    if isinstance(via, (Via, Mapping)):
        via = [via]
    out = []
    n = robot.n
    for i, v in enumerate(via):
        label = f"via point {i + 1}"
        if isinstance(v, Mapping):
            v = Via(v.get("at"), v.get("q"), v.get("pose"), v.get("q_ref"))
        elif not isinstance(v, Via):
            try:
                at, target = v
            except (TypeError, ValueError):
                raise InputError(f"{fname}: {label} must be a Via, a mapping or (at, target), got {v!r}") from None
            arr = np.asarray(target, dtype=float)
            v = Via(at, pose=arr) if arr.shape == (4, 4) else Via(at, q=arr)
        try:
            at = float(v.at)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: {label}: 'at' must be a fraction of the duration in (0, 1), "
                             f"got {v.at!r}") from None
        if not (0.0 < at < 1.0):
            raise InputError(f"{fname}: {label}: 'at' must be a fraction of the duration strictly between 0 and 1, "
                             f"got {at!r}")
        if (v.q is None) == (v.pose is None):
            raise InputError(f"{fname}: {label} needs exactly one of q (a joint vector) or pose (4x4 or "
                             f"(x, y, z, yaw))")
        if v.q is not None:
            q = vector(f"{label} q", v.q, n, fname)
            check_position(robot, lim, q, label, fname)
            source = "joint vector"
        else:
            ref = q0 + at * (q1 - q0) if v.q_ref is None else vector(f"{label} q_ref", v.q_ref, n, fname)
            try:
                sols = robot.ik_all(v.pose)
            except UnreachableError as e:
                raise UnreachableError(f"{fname}: {label} (at {at:g} of the duration) is out of reach: {e}") from None
            except ScaraSymError as e:
                raise InputError(f"{fname}: {label}: {e}") from None
            sols = np.atleast_2d(sols)
            ok = [s for s in sols if within(s, lim)]
            if not ok:
                raise UnreachableError(f"{fname}: {label} (at {at:g} of the duration): every IK solution of the pose "
                                       f"leaves the joint limits given in `limits`")
            q = min(ok, key=lambda s: float(np.linalg.norm(s - ref)))
            source = "pose (closed-form IK)"
        knot = int(round(at * N))
        if not (1 <= knot <= N - 1):
            raise InputError(f"{fname}: {label} at {at:g} of the duration falls on an end knot with N = {N}; "
                             f"use a larger N")
        if any(o["knot"] == knot for o in out):
            raise InputError(f"{fname}: {label} falls on knot {knot}, like an earlier via point; use a larger N "
                             f"or spread them")
        out.append({"at": at, "knot": knot, "q": np.asarray(q, dtype=float), "source": source})
    out.sort(key=lambda o: o["knot"])
    return out


def diagnose(problem: Problem, max_iter: int) -> list:
    """Elastic re-solve: which limits must be relaxed, and by how much, for a trajectory to exist:
    Violations (one per family and joint or zone that needed relaxing), the largest relative first."""
    robot, lim, phases, keep_out = problem.robot, problem.limits, problem.phases, problem.keep_out
    try:
        r = solve(replace(problem, regularization=0.0), False, max_iter, 1e-8, None, elastic=True)
    except Exception:  # noqa: BLE001 - the diagnosis must not hide the original failure
        return []
    Ts, Q, QD, TAU = r["out"][:4]
    t, _ = knot_times(phases, np.atleast_1d(Ts.reshape(-1)))
    found = []
    for j in range(robot.n):
        mask = np.zeros(robot.n, dtype=bool)
        mask[j] = True
        sub = Limits(np.where(mask[:, None], lim.position, [-np.inf, np.inf]), np.where(mask, lim.speed, np.inf),
                     np.where(mask, lim.torque, np.inf))
        for key, v in violations_at(robot, sub, t, Q, QD, TAU, [], "knots of the elastic re-solve").items():
            if v.amount > 0 and v.amount > 1e-5 * max(abs(v.limit or 0.0), 1e-9):
                found.append((v.amount / max(abs(v.limit or 0.0), 1e-12), v))
    for zi, z in enumerate(keep_out):
        v = violations_at(robot, lim, t, Q, QD, TAU, [z], "knots of the elastic re-solve")["keep-out"]
        if v.amount > 1e-5 * z.radius:
            found.append((v.amount / z.radius, Violation(v.limit_name, v.amount, v.unit, None,
                                                         v.label.replace("zone 1", f"zone {zi + 1}"), v.time,
                                                         v.value, v.limit, v.where)))
    found.sort(key=lambda x: -x[0])
    return [v for _, v in found]


def failure(problem: Problem, max_iter: int, res, what: str) -> TrajectoryOptimizationError:
    """The TrajectoryOptimizationError of a failed solve `res`, naming the limits the diagnosis had to relax."""
    diag = diagnose(problem, max_iter)
    head = (f"{what}: IPOPT found no trajectory meeting the constraints ({res.status} after {res.iterations} "
            f"iterations, {res.solve_time:.2f} s)")
    if diag:
        lines = [f"  {v.limit_name} of {v.label}: {v.value:.6g} {v.unit} needed (at t = {v.time:.4g} s), against "
                 f"{v.limit:.6g} {v.unit}: over by {v.amount:.4g} {v.unit} ({100 * v.amount / abs(v.limit):.3g} %)"
                 if v.joint is not None else
                 f"  {v.limit_name} {v.label}: the tool must enter it by {v.amount * 1000:.4g} mm "
                 f"(at t = {v.time:.4g} s)"
                 for v in diag]
        msg = head + "; relaxing the limits, the least excess that makes the motion possible is:\n" + "\n".join(lines)
        if REGISTRY[problem.objective].fixed_duration and diag[0].limit_name in ("torque limit", "joint speed limit"):
            msg += ("\n  the duration may be shorter than the limits allow: objective='time' gives the shortest "
                    "feasible one")
    else:
        worst = max(res.violations.values(), key=lambda v: v.amount, default=None)
        shown = worst is not None and worst.amount > 0
        msg = head + (f"; at its last iterate the largest violation is {worst}" if shown
                      else "; no limit is violated at its last iterate (the solver did not converge: try a larger "
                           "max_iter or another N)")
    return TrajectoryOptimizationError(msg, res, diag)
