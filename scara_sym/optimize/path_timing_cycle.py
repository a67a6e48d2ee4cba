"""The pick-and-place cycle along a fixed path: pick_and_place_cycle(..., path="fixed").

The path of each half (A -> B, then B -> A) is fixed: up from the pick point, across, down to
the place point, straight lines with each corner rounded by a circular arc of radius `blend`
(path_timing_paths.blended_polyline; blend = 0: sharp corners, where the tool stops), followed
through the closed-form IK on one elbow branch, at rest at both ends; time_optimal_path times it.
The legs end at the middle of each arc.
"""
from __future__ import annotations

from ..errors import InputError
from .path_timing import time_optimal_path
from .path_timing_paths import blended_polyline, corner_path

__all__ = ["fixed_path_halves"]


def fixed_path_halves(robot, pts, qp, lim, blend, grid, verbose, resim_tol, yaw) -> list:
    """The two halves (A -> B, B -> A) of the cycle through pts (A, A_top, B_top, B), each timed along
    its fixed blended path: two TimeOptimalPath, phases up, across, down."""
    fname = "pick_and_place_cycle"
    try:
        blend = float(blend)
    except (TypeError, ValueError):
        raise InputError(f"{fname}: blend must be a corner radius >= 0 [m], got {blend!r}") from None
    if not (blend >= 0 and blend < float("inf")):
        raise InputError(f"{fname}: blend must be a corner radius >= 0 [m] (0: sharp corners, the tool stops), "
                         f"got {blend!r}")
    halves = []
    for src, dst in (("A", "B"), ("B", "A")):
        seq = [pts[src], pts[f"{src}_top"], pts[f"{dst}_top"], pts[dst]]
        if blend > 0:
            curve = blended_polyline(robot, seq, yaw, blend, qp[src], fname)
            k = curve.knots
            # segments: up, arc, across, arc, down: the legs meet at the middle of each arc
            arcs = [i for i, sg in enumerate(curve.segments) if hasattr(sg, "r")]
            mids = [0.5 * (k[i] + k[i + 1]) for i in arcs]
        else:
            curve = corner_path(robot, [(*p, yaw) for p in seq], qp[src], fname)
            mids = list(curve.knots[1:-1])
        curve.phase_names = ("up", "across", "down")
        curve.phase_knots = [0.0, *mids, 1.0] if len(mids) == 2 else None
        res = time_optimal_path(robot, curve, lim, grid=grid, resim_tol=resim_tol)
        if verbose:
            print(f"{fname} ({src} -> {dst}, fixed path): {res.duration:.4f} s ({res.method})", flush=True)
        halves.append(res)
    return halves
