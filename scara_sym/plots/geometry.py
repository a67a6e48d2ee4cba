"""What to draw of the robot in 3-D, shared by `plot_robot` and `animate`: the polyline of the
D-H construction, the joint markers and axes, the prismatic strokes, and the 3-D helpers (one
length scale on all axes, frame triads, joint cylinders, the base disk).
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..spec_frames import origin_transform

__all__ = ["reach", "robot_geometry", "limit_violations", "equal_limits", "triad_segments", "cylinder", "base_disk",
           "fmt_q"]


def reach(robot) -> float:
    """A length scale of the robot [m]: the sum of its link lengths, offsets and strokes."""
    total = 0.0
    for j in robot.spec.joints:
        total += abs(j.a) + (float(np.linalg.norm(j.frame.xyz)) if j.frame is not None else 0.0)
        total += abs(j.d) if j.letter == "R" else max(abs(j.qlim[0] + j.offset), abs(j.qlim[1] + j.offset))
    tool = np.asarray(robot.spec.tool, dtype=float)
    total += float(np.linalg.norm(tool[:3, 3]))
    return total if total > 0 else 1.0


def robot_geometry(robot, frames: np.ndarray) -> dict:
    """What to draw of the robot, for a batch of link frames (N, n+1, 4, 4).

    The chain is drawn as the D-H construction walks it: modified, from origin i-1 along x_{i-1}
    by a_{i-1} (the common normal), then along z_i by d_i to origin i; standard, from origin i-1
    along z_{i-1} by d_i, then along x_i by a_i. The d_i part of a prismatic joint is its travel.
    Returns arrays with a leading N: 'chain' (N, 2n+2, 3) the polyline base -> ... -> tool;
    'tool' (N, 4, 4); per joint i: 'joint_pos' (N, n, 3) where its marker goes, 'joint_axis'
    (N, n, 3) its unit axis; for the prismatic joints, 'travel' and 'rail' {i: (N, 2, 3)}: the
    present extension and the full stroke.
    """
    spec = robot.spec
    n = robot.n
    O = frames[..., :3, 3]
    X = frames[..., :3, 0]
    Z = frames[..., :3, 2]
    modified = spec.convention == "modified"
    chain = [O[:, 0]]
    pos, axis, travel, rail = [], [], {}, {}
    for i, j in enumerate(spec.joints, start=1):
        if j.frame is not None:  # a general joint frame: straight from origin i-1 to the joint, axis u
            start = frames[:, i - 1] @ origin_transform(j)
            ax = frames[:, i, :3, :3] @ (np.asarray(j.frame.axis, dtype=float) / np.linalg.norm(j.frame.axis))
            kink, d_from, d_to = start[:, :3, 3], start[:, :3, 3], O[:, i]
        elif modified:
            kink = O[:, i - 1] + j.a * X[:, i - 1]
            d_from, d_to, ax = kink, O[:, i], Z[:, i]
        else:
            kink = O[:, i] - j.a * X[:, i]
            d_from, d_to, ax = O[:, i - 1], kink, Z[:, i - 1]
        chain += [kink, O[:, i]]
        axis.append(ax)
        if j.letter == "R":
            pos.append(O[:, i] if modified or j.frame is not None else O[:, i - 1])
        else:
            pos.append(d_to)  # the moving end
            travel[i - 1] = np.stack([d_from, d_to], axis=1)
            ends = np.array(j.qlim, dtype=float) + j.offset
            rail[i - 1] = d_from[:, None, :] + ends[None, :, None] * ax[:, None, :]
    tool = frames[:, n] @ np.asarray(spec.tool, dtype=float)
    chain.append(tool[:, :3, 3])
    return dict(chain=np.stack(chain, axis=1), tool=tool, joint_pos=np.stack(pos, axis=1),
                joint_axis=np.stack(axis, axis=1), travel=travel, rail=rail)


def limit_violations(robot, q: np.ndarray) -> list[str]:
    out = []
    for j, (lo, hi) in enumerate(robot.qlim):
        unit, scale = ("mm", 1e3) if robot.joint_types[j] == "P" else ("deg", 180 / math.pi)
        if q[j] < lo:
            out.append(f"joint {j + 1} below its limit by {(lo - q[j]) * scale:.3g} {unit}")
        elif q[j] > hi:
            out.append(f"joint {j + 1} above its limit by {(q[j] - hi) * scale:.3g} {unit}")
    return out


def equal_limits(ax, points: np.ndarray, workspace=None, fname: str = "plot_robot") -> None:
    """Axis limits around `points` (K, 3), or the given workspace [xmin, xmax, ymin, ymax, zmin,
    zmax], with one length scale on all three axes (the box aspect follows the spans)."""
    if workspace is not None:
        w = np.asarray(workspace, dtype=float)
        if w.shape != (6,) or not np.isfinite(w).all() or (w[1::2] <= w[0::2]).any():
            raise InputError(f"{fname}: argument 'workspace' must be [xmin, xmax, ymin, ymax, zmin, zmax] [m] with "
                             f"each min < max, got {np.asarray(workspace).tolist()!r}")
        lo, hi = w[0::2], w[1::2]
    else:
        lo, hi = points.min(axis=0), points.max(axis=0)
        span = hi - lo
        big = max(float(span.max()), 1e-3)
        pad = np.maximum(span, 0.3 * big) * 0.5 + 0.08 * big  # flat directions get some depth
        mid = (lo + hi) / 2
        lo, hi = mid - pad, mid + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo))
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.set_zlabel("z [m]", fontsize=8)
    ax.tick_params(labelsize=7)


def triad_segments(T: np.ndarray, length: float) -> np.ndarray:
    """(3, 2, 3): the x, y, z axes of pose T as segments from its origin."""
    o = T[:3, 3]
    return np.stack([np.stack([o, o + length * T[:3, c]]) for c in range(3)])


def cylinder(center: np.ndarray, axis: np.ndarray, radius: float, height: float, k: int = 16):
    """Surface grids (X, Y, Z), each (2, k+1), of a cylinder about `axis` through `center`."""
    axis = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    w = np.cross(axis, u)
    phi = np.linspace(0, 2 * np.pi, k + 1)
    ring = radius * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * w)  # (k+1, 3)
    pts = np.stack([center + ring - axis * height / 2, center + ring + axis * height / 2])  # (2, k+1, 3)
    return pts[..., 0], pts[..., 1], pts[..., 2]


def base_disk(ax, base: np.ndarray, radius: float) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    phi = np.linspace(0, 2 * np.pi, 33)[:-1]
    ring = base[:3, 3] + radius * (np.cos(phi)[:, None] * base[:3, 0] + np.sin(phi)[:, None] * base[:3, 1])
    ax.add_collection3d(Poly3DCollection([ring], facecolor="#c8c8c8", edgecolor="#808080", alpha=0.8, lw=0.6))


def fmt_q(q: np.ndarray) -> str:
    return "[" + ", ".join(f"{x:.3g}" for x in q) + "]"
