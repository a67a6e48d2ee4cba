"""The robot in 3-D at one configuration, as the D-H chain walks it."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .geometry import base_disk, cylinder, equal_limits, fmt_q, limit_violations, reach, robot_geometry, triad_segments
from .primitives import AXIS_COLORS, JOINT_COLOR, LINK_COLOR, RAIL_COLOR, TRAVEL_COLOR, joint_vectors, new_figure, save

__all__ = ["plot_robot"]


def plot_robot(robot, q, path=None, ax=None, frames: bool = False, title: str | None = None, workspace=None):
    """Draw the robot in 3-D at configuration q, as the D-H chain walks it.

    Links are lines between successive frame origins through the D-H construction points (for a
    prismatic joint, its present extension in orange over its full stroke in grey); revolute
    joints are small cylinders about their axes, prismatic joints squares at the moving end; the
    tool frame is an RGB triad (x red, y green, z blue), and with `frames` so is every link frame
    0..n. The three axes share one scale. A configuration outside the joint limits is drawn and
    the violation written under the title.

    q: (n,) [rad or m]; path: PNG file to write, or None; ax: a 3-D Axes to draw into (else a
    new figure); workspace: axis limits [xmin, xmax, ymin, ymax, zmin, zmax] [m], or None to
    fit the robot. Returns the matplotlib Figure.
    """
    fname = "plot_robot"
    q = joint_vectors(fname, "q", q, robot.n)
    if q.shape[0] != 1:
        raise InputError(f"{fname}: argument 'q' must be one configuration, shape ({robot.n},), got {q.shape} "
                         f"(for a trajectory use scara_sym.animation.animate)")
    if ax is None:
        fig = new_figure(6.0, 5.6)
        ax = fig.add_subplot(projection="3d")
    else:
        if getattr(ax, "name", None) != "3d":
            raise InputError(f"{fname}: argument 'ax' must be a 3-D Axes (fig.add_subplot(projection='3d')), "
                             f"got {type(ax).__name__}")
        fig = ax.get_figure()
    F = robot.link_frames(q)
    g = robot_geometry(robot, F)
    L = reach(robot)
    chain = g["chain"][0]
    drawn = [chain]
    base_disk(ax, F[0, 0], 0.12 * L)
    ax.plot(*chain.T, color=LINK_COLOR, lw=4, solid_capstyle="round", label="links", zorder=2)
    for i in g["rail"]:
        rail, travel = g["rail"][i][0], g["travel"][i][0]
        ax.plot(*rail.T, color=RAIL_COLOR, lw=9, alpha=0.45, solid_capstyle="butt",
                label="prismatic stroke" if i == min(g["rail"]) else None)
        ax.plot(*travel.T, color=TRAVEL_COLOR, lw=4, label="prismatic extension" if i == min(g["rail"]) else None)
        drawn.append(rail)
    first_r = True
    for i, jt in enumerate(robot.joint_types):
        p, a = g["joint_pos"][0, i], g["joint_axis"][0, i]
        if jt == "R":
            ax.plot_surface(*cylinder(p, a, 0.03 * L, 0.08 * L), color="#505050", alpha=0.55, linewidth=0,
                            shade=True)
            ax.plot(*p, "o", color=JOINT_COLOR, ms=4, label="revolute joint" if first_r else None)
            first_r = False
        else:
            ax.plot(*p, "s", color=TRAVEL_COLOR, mec=JOINT_COLOR, ms=8,
                    label="prismatic joint" if i == min(g["rail"]) else None)
        ax.text(*(p + np.array([0.02, 0.02, 0.03]) * L), f"{i + 1}", fontsize=8, color=JOINT_COLOR)
    tool_is_last = np.allclose(np.asarray(robot.spec.tool, dtype=float), np.eye(4))
    triads = [(g["tool"][0], 0.18 * L, 2.2, f"tool = {{{robot.n}}}" if frames and tool_is_last else "tool")]
    if frames:
        last = robot.n if tool_is_last else robot.n + 1
        triads += [(F[0, i], 0.09 * L, 1.2, f"{{{i}}}") for i in range(last)]
    for T, length, lw, label in triads:
        seg = triad_segments(T, length)
        for c in range(3):
            ax.plot(*seg[c].T, color=AXIS_COLORS[c], lw=lw)
        drawn.append(seg.reshape(-1, 3))
        ax.text(*(seg[0, 1] + 0.02 * L), label, fontsize=7 if label.startswith("{") else 8, color="#444444")
    equal_limits(ax, np.vstack(drawn), workspace, fname)
    units = robot.spec.units("position")
    head = title if title is not None else f"{robot.name} at q = {fmt_q(q[0])} [{', '.join(units)}]"
    notes = limit_violations(robot, q[0])
    ax.set_title(head + ("\nOUTSIDE THE LIMITS: " + "; ".join(notes) if notes else ""), fontsize=9,
                 color="#b00000" if notes else "black")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.8)
    if path is not None:
        save(fig, path)
    return fig
