"""The warm start: rest-to-rest quintics through the waypoints over a duration that keeps them
within the speed and torque limits (feasible_duration)."""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..trajectory import quintic
from .model import evaluate
from .problem import Limits

__all__ = ["bang_coast_time", "piecewise_quintic", "feasible_duration"]


def bang_coast_time(dq: float, a: float, v: float) -> float:
    """Shortest rest-to-rest time over dq with |acceleration| <= a and |speed| <= v."""
    if dq <= 0:
        return 0.0
    if not math.isfinite(a) and not math.isfinite(v):
        return 0.0
    if not math.isfinite(a):
        return dq / v
    if not math.isfinite(v) or v * v / a >= dq:
        return 2.0 * math.sqrt(dq / a)
    return dq / v + v / a


def piecewise_quintic(waypoints, fractions, T: float, samples_per_segment: int | None = None, knots=None):
    """Rest-to-rest quintics through the waypoints (at the given fractions of T): (t, q, qd, qdd).

    Sampled at `knots` (global knot indices of the waypoints given, uniform spacing T / knots[-1])
    or at samples_per_segment + 1 points per segment."""
    ts, qs, qds, qdds = [], [], [], []
    for i in range(len(waypoints) - 1):
        t0, t1 = T * fractions[i], T * fractions[i + 1]
        m = (knots[i + 1] - knots[i]) if knots is not None else samples_per_segment
        t = np.linspace(t0, t1, m + 1)
        if t1 > t0:
            q, qd, qdd = quintic(waypoints[i], waypoints[i + 1], t - t0)
        else:
            q = np.repeat(np.asarray(waypoints[i], dtype=float)[None], m + 1, axis=0)
            qd = qdd = np.zeros_like(q)
        sl = slice(0 if i == 0 else 1, None)
        ts.append(t[sl]), qs.append(q[sl]), qds.append(qd[sl]), qdds.append(qdd[sl])
    return np.concatenate(ts), np.concatenate(qs), np.concatenate(qds), np.concatenate(qdds)


def feasible_duration(robot, waypoints, fractions=None, limits=None, idf=None, max_rounds: int = 80):
    """A duration T for which the rest-to-rest quintics through `waypoints` (each at rest, at
    `fractions` of T; default evenly spread) keep the speed and torque limits: (T, feasible).

    Start: per segment and joint the bang-coast-bang time with the acceleration the torque limit
    leaves after gravity, (tau_max - |G|) / M_ii, and the speed limit; then stretched until the
    quintics' inverse-dynamics torques and speeds fit. feasible is False when gravity (plus static
    friction) alone exceeds a torque limit somewhere on the quintics (no duration helps)."""
    lim = limits if isinstance(limits, Limits) else Limits.of(robot, limits)
    W = [np.asarray(w, dtype=float) for w in waypoints]
    if len(W) < 2:
        raise InputError("feasible_duration: give at least two waypoints")
    fr = np.linspace(0.0, 1.0, len(W)) if fractions is None else np.asarray(fractions, dtype=float)
    idf = robot.functions["inverse_dynamics"] if idf is None else idf
    n = robot.n
    T = 0.0
    for i in range(len(W) - 1):
        seg = np.linspace(0, 1, 11)[:, None] * (W[i + 1] - W[i]) + W[i]
        G = np.abs(evaluate(idf, seg, np.zeros_like(seg), np.zeros_like(seg))).max(axis=0)
        M = np.reshape(np.asarray(robot.mass_matrix(seg), dtype=float), (seg.shape[0], n, n))
        Mdiag = np.diagonal(M, axis1=1, axis2=2).max(axis=0)
        head = np.where(np.isfinite(lim.torque), lim.torque - G, np.inf)
        a = np.where(head > 0, head, 0.05 * np.where(np.isfinite(lim.torque), lim.torque, 1.0)) / Mdiag
        dt = max(fr[i + 1] - fr[i], 1e-12)
        for j in range(n):
            T = max(T, bang_coast_time(abs(W[i + 1][j] - W[i][j]), a[j], lim.speed[j]) / dt)
    if T == 0.0:
        return 0.0, True
    T *= 1.2  # a quintic is never as fast as bang-coast-bang
    for _ in range(max_rounds):
        _, q, qd, qdd = piecewise_quintic(W, fr, T, samples_per_segment=40)
        tau = evaluate(idf, q, qd, qdd)
        static = evaluate(idf, q, np.zeros_like(q), np.zeros_like(q))
        finite = np.isfinite(lim.torque)
        head = np.where(finite, lim.torque, np.inf) - np.abs(static)
        if np.any(finite & (head <= 0).any(axis=0)):
            return T, False
        r_v = float(np.max(np.abs(qd) / lim.speed)) if np.any(np.isfinite(lim.speed)) else 0.0
        dyn = np.abs(tau - static)
        r_t = float(np.max(np.where(finite, dyn / np.where(finite, head, 1.0), 0.0)))
        r = max(r_v, math.sqrt(r_t) if r_t > 0 else 0.0)
        if r <= 1.0:
            return T, True
        T *= max(r, 1.02)
    return T, False
