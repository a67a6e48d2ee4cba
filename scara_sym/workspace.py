"""The workspace: the tutorial's Monte Carlo cloud, vectorised, and the exact bounds from the joint limits.

For a SCARA-family robot the wrist axis moves in the plane as a two-link arm about the first
axis c0, so the exact bounds are

    r^2(B) = l1^2 + l2^2 + 2 l1 l2 cos B,   B = s2 q_r2 + b2 - b1 over q_r2's limits  -> [r_min, r_max]
    z = z0 + s_P q_P over q_P's limits                                                -> [z_min, z_max]
    polar angle = s1 q_r1 + b1 + atan2(l2 sin B, l1 + l2 cos B)                       -> the sector

(an annulus in x-y, a slab in z; the sector closes to the full circle when it spans 2 pi).
`robot.reachable(points)` is the exact membership test (the closed-form IK within the limits).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .checks import count
from .protocols import RobotLike


@dataclass(frozen=True)
class WorkspaceBounds:
    """Exact bounds of the wrist axis: radius about `center` (m), height (m), polar sector (rad).

    phi_min, phi_max: the polar angles the wrist can take about the center (None: the full
    circle). tool_offset: distance of the tool point from the wrist axis (0 for the tutorial's
    SCARA: then the bounds are the tool point's).
    """

    r_min: float
    r_max: float
    z_min: float
    z_max: float
    center: tuple[float, float]
    phi_min: float | None
    phi_max: float | None
    tool_offset: float

    def as_dict(self) -> dict:
        return {"r_min": self.r_min, "r_max": self.r_max, "z_min": self.z_min, "z_max": self.z_max,
                "center": self.center, "phi_min": self.phi_min, "phi_max": self.phi_max}

    def contains(self, points, tol: float = 1e-12) -> np.ndarray:
        """True where a point (x, y, z) lies within the radius, height (and sector) bounds."""
        P = np.asarray(points, dtype=float).reshape(-1, 3)
        d = P[:, :2] - np.array(self.center)
        r = np.hypot(d[:, 0], d[:, 1])
        margin = self.tool_offset + tol
        ok = (r >= self.r_min - margin) & (r <= self.r_max + margin) & (P[:, 2] >= self.z_min - tol) & (P[:, 2] <= self.z_max + tol)
        if self.phi_min is not None and self.tool_offset == 0:
            phi = np.arctan2(d[:, 1], d[:, 0])
            rel = (phi - self.phi_min) % (2 * math.pi)
            ok &= (rel <= (self.phi_max - self.phi_min) + 1e-9) | (r < tol)
        return ok

    def describe(self) -> str:
        sector = ("the full circle" if self.phi_min is None else
                  f"[{math.degrees(self.phi_min):.2f}, {math.degrees(self.phi_max):.2f}] deg")
        extra = f" (the tool point lies {self.tool_offset * 1000:.1f} mm off the wrist axis)" if self.tool_offset else ""
        return (f"annulus about ({self.center[0]:.4f}, {self.center[1]:.4f}) m: r in [{self.r_min * 1000:.1f}, "
                f"{self.r_max * 1000:.1f}] mm; height z in [{self.z_min * 1000:.1f}, {self.z_max * 1000:.1f}] mm; "
                f"polar sector {sector}{extra}")


def bounds(robot: RobotLike) -> WorkspaceBounds:
    """The exact workspace bounds of a SCARA-family robot from its geometry and joint limits."""
    ik = robot.closed_form_ik
    g = ik.g
    l1, l2 = g["l1"], g["l2"]
    lo2, hi2 = robot.qlim[g["arm"][1]]
    off = g["b2"] - g["b1"]
    Bs = sorted([g["signs"][1] * lo2 + off, g["signs"][1] * hi2 + off])
    B = np.concatenate([np.linspace(Bs[0], Bs[1], 20001), Bs])
    if l1 > l2:  # the extremes of delta(B) where cos B = -l2 / l1
        c = math.acos(-l2 / l1)
        B = np.concatenate([B, [x + 2 * math.pi * k for x in (c, -c) for k in range(-3, 4) if Bs[0] <= x + 2 * math.pi * k <= Bs[1]]])
    delta = np.arctan2(l2 * np.sin(B), l1 + l2 * np.cos(B))
    lo1, hi1 = sorted(g["signs"][0] * np.array(robot.qlim[g["arm"][0]]))
    span = (hi1 - lo1) + (delta.max() - delta.min())
    if span >= 2 * math.pi - 1e-12:
        pmin = pmax = None
    else:
        pmin = float(lo1 + g["b1"] + delta.min())
        pmax = float(hi1 + g["b1"] + delta.max())
    return WorkspaceBounds(r_min=ik.r_range[0], r_max=ik.r_range[1], z_min=ik.z_range[0], z_max=ik.z_range[1],
                           center=tuple(g["c0"]), phi_min=pmin, phi_max=pmax,
                           tool_offset=float(math.hypot(*g["u3"])))


def monte_carlo(robot: RobotLike, n: int = 5000, seed=None, chunk: int = 250_000) -> np.ndarray:
    """Tool positions (n, 3) of n joint vectors drawn uniformly within the limits (the tutorial's 5.1)."""
    n = count(n, "n", "monte_carlo")
    rng = np.random.default_rng(seed)
    out = np.empty((n, 3))
    for start in range(0, n, chunk):
        m = min(chunk, n - start)
        q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(m, robot.n))
        out[start:start + m] = robot.fk(q)[:, :3, 3]
    return out
