"""Pictures: the robot in 3-D, its workspace, trajectories and joint torques, written to PNG files,
and the animation along a trajectory (`animate`, documented as `scara_sym.animation.animate`).

    plot_robot(robot, [0, 0, 0, 0], "robot.png", frames=True)
    plot_workspace(points, "workspace.png", bounds=dict(r_min=0.05, r_max=0.45, z_min=0.4, z_max=0.6))
    plot_joint_torques(t, tau, robot, "torques.png", tau_rigid=tau_rigid)
    plot_joint_trajectory(t, q, qd, qdd, robot, "trajectory.png")

Headless-safe: figures are built as `matplotlib.figure.Figure` objects and rendered by the Agg
canvas directly, so no display backend is needed, none is selected, and pyplot's global state
(the user's backend, its list of open figures) is never touched; nothing is shown.

The package, by what each module draws (the computation modules never import it):
    primitives   the figure and its PNG, colours, input checks, per-joint unit labels (from the spec)
    geometry     what to draw of the robot in 3-D (the D-H construction), shared with the animation
    robot3d      plot_robot
    curves       plot_joint_trajectory, plot_joint_torques, plot_responses
    animation    animate, MissingDependencyError (re-exported by scara_sym.animation)
    workspace    plot_workspace (membership by scara_sym.workspace)
    optimal      plot_optimal (also reachable as scara_sym.optimize.plot_optimal)
    sizing       plot_sizing (also reachable as scara_sym.sizing.plot_sizing)
"""
from __future__ import annotations

from .animation import animate
from .curves import plot_joint_torques, plot_joint_trajectory, plot_responses
from .robot3d import plot_robot
from .workspace import plot_workspace

__all__ = ["plot_robot", "plot_workspace", "animate", "plot_joint_torques", "plot_joint_trajectory", "plot_responses"]
