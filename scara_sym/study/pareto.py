"""Pareto fronts: the designs no other design beats on every criterion (all minimised).

    idx = pareto_front(np.column_stack([cycle_time, price]))   # indices of the non-dominated rows
    rows = results.front("cycle_time", "motors_price")         # the feasible designs on the front, by x

Point a dominates point b when a <= b in every criterion and a < b in at least one; the front is
the points no point dominates (equal points both stay). Rows with a non-finite criterion are
never on it. Two criteria: one sort and a sweep, O(N log N); more: blockwise comparison of every
pair, O(N^2 k).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["pareto_front", "front_rows"]


def pareto_front(points) -> np.ndarray:
    """Indices (ascending) of the non-dominated rows of points (N, k), every column minimised."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] < 1:
        raise InputError(f"pareto_front: points must be (N, k) with k >= 1 criteria, got shape {P.shape}")
    ok = np.flatnonzero(np.all(np.isfinite(P), axis=1))
    Q = P[ok]
    if Q.shape[0] == 0:
        return np.zeros(0, dtype=int)
    if Q.shape[1] == 1:
        return ok[Q[:, 0] == Q[:, 0].min()]
    if Q.shape[1] == 2:
        order = np.lexsort((Q[:, 1], Q[:, 0]))  # by x, then y
        keep = []
        best = np.inf
        i = 0
        while i < len(order):
            x = Q[order[i], 0]
            j = i
            while j < len(order) and Q[order[j], 0] == x:
                j += 1
            group = order[i:j]
            m = Q[group[0], 1]  # the group's smallest y (sorted)
            if m < best:
                keep += [g for g in group if Q[g, 1] == m]
                best = m
            i = j
        return np.sort(ok[np.array(keep, dtype=int)])
    dominated = np.zeros(Q.shape[0], dtype=bool)
    block = max(1, 2_000_000 // max(1, Q.shape[0] * Q.shape[1]))
    for s in range(0, Q.shape[0], block):
        B = Q[s:s + block]
        le = np.all(Q[None, :, :] <= B[:, None, :], axis=2)
        lt = np.any(Q[None, :, :] < B[:, None, :], axis=2)
        dominated[s:s + block] = np.any(le & lt, axis=1)
    return ok[~dominated]


def front_rows(results, x: str, y: str) -> list:
    """The feasible rows of a StudyResults on the Pareto front of columns (x, y), sorted by x."""
    feasible = results.column("feasible")
    pts = np.column_stack([results.column(x).astype(float), results.column(y).astype(float)])
    pts[~feasible] = np.nan
    idx = pareto_front(pts)
    rows = [results.rows[i] for i in idx]
    return sorted(rows, key=lambda r: (r[x], r[y], r["index"]))
