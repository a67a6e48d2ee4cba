"""The pick-and-place cycle along a fixed path: pick_and_place_cycle(..., path="fixed").

The path of each half (A -> B, then B -> A) is fixed: up from the pick point, across, down to
the place point, straight lines with each corner rounded by a circular arc of radius `blend`
(path_timing_paths.blended_polyline), followed through the closed-form IK on one elbow branch, at
rest at both ends; time_optimal_path times it. The legs end at the middle of each arc.
"""
from __future__ import annotations

from ..checks import positive_number
from .path_timing import time_optimal_path
from .path_timing_paths import blended_polyline

__all__ = ["fixed_path_halves"]


def fixed_path_halves(robot, pts, qp, lim, blend, grid, verbose, resim_tol, yaw) -> list:
    """The two halves (A -> B, B -> A) of the cycle through pts (A, A_top, B_top, B), each timed along
    its fixed blended path: two TimeOptimalPath, phases up, across, down."""
    fname = "pick_and_place_cycle"
    blend = positive_number(blend, "blend", fname)
    halves = []
    for src, dst in (("A", "B"), ("B", "A")):
        seq = [pts[src], pts[f"{src}_top"], pts[f"{dst}_top"], pts[dst]]
        curve = blended_polyline(robot, seq, yaw, blend, qp[src], fname)
        k = curve.knots
        # segments: up, arc, across, arc, down (an arc dropped where a corner is straight)
        arcs = [i for i, sg in enumerate(curve.segments) if hasattr(sg, "r")]
        mids = [0.5 * (k[i] + k[i + 1]) for i in arcs]
        curve.phase_names = ("up", "across", "down")
        curve.phase_knots = [0.0, *mids, 1.0] if len(mids) == 2 else None
        res = time_optimal_path(robot, curve, lim, grid=grid, resim_tol=resim_tol)
        if verbose:
            print(f"{fname} ({src} -> {dst}, fixed path): {res.duration:.4f} s ({res.method})", flush=True)
        halves.append(res)
    return halves
