"""Curves against time, one figure each: the joint trajectory (q, qd, qdd), the joint torques
(with the rigid-body-only curve for comparison) and closed-loop responses. Unit labels come
from the robot's spec (`Joint.unit(kind)`)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from .primitives import STYLES, check_series, joint_unit, new_figure, save

__all__ = ["plot_joint_torques", "plot_joint_trajectory", "plot_responses"]


def plot_joint_torques(t, tau, robot, path, tau_rigid=None,
                       title: str = "Joint torques and forces along the trajectory") -> Path:
    """One subplot per joint of the torque (N m, revolute) or force (N, prismatic) tau_j(t),
    its peak |tau_j| marked; with `tau_rigid`, the rigid-body-only curve (motor terms off) dashed
    for comparison. t: (N,) [s]; tau, tau_rigid: (N, n). Saves a PNG at `path`; returns the path."""
    n = robot.n
    arrays = {"tau": tau} if tau_rigid is None else {"tau": tau, "tau_rigid": tau_rigid}
    t, arrays = check_series("plot_joint_torques", t, arrays, n)
    tau, rigid = arrays["tau"], arrays.get("tau_rigid")
    ncols = 1 if n == 1 else 2
    nrows = math.ceil(n / ncols)
    fig = new_figure(5.5 * ncols, 3.0 * nrows + 0.6)
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True)
    for j in range(nrows * ncols):
        ax = axes[j // ncols][j % ncols]
        if j >= n:
            ax.set_visible(False)
            continue
        jt = robot.joint_types[j]
        unit = joint_unit(robot, j, "effort")
        symbol = r"\tau" if jt == "R" else "f"
        ax.plot(t, tau[:, j], color="C0", lw=1.6, label="with motor terms" if rigid is not None else None)
        if rigid is not None:
            ax.plot(t, rigid[:, j], color="C1", lw=1.3, ls="--", label="rigid body only (motors off)")
            kr = int(np.argmax(np.abs(rigid[:, j])))
            ax.plot(t[kr], rigid[kr, j], "o", mfc="none", mec="C1", ms=7)
        k = int(np.argmax(np.abs(tau[:, j])))
        ax.plot(t[k], tau[k, j], "o", color="C3", ms=7, zorder=5,
                label=f"peak |${symbol}_{j + 1}$| = {abs(tau[k, j]):.4g} {unit} at t = {t[k]:.3g} s")
        ax.set_title(f"joint {j + 1} ({'revolute' if jt == 'R' else 'prismatic'})", fontsize=10)
        ax.set_ylabel(f"${symbol}_{j + 1}$ [{unit}]")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=7, loc="best")
        if j // ncols == nrows - 1 or j + ncols >= n:
            ax.set_xlabel("t [s]")
            ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(f"{robot.name}: {title}", fontsize=11)
    return save(fig, path)


def plot_joint_trajectory(t, q, qd, qdd, robot, path, title: str = "Joint trajectory") -> Path:
    """Three rows, every joint in each: position q, velocity qd, acceleration qdd against t.
    t: (N,) [s]; q, qd, qdd: (N, n) [rad or m, per second, per second^2]. Saves a PNG at
    `path`; returns the path."""
    n = robot.n
    t, arrays = check_series("plot_joint_trajectory", t, {"q": q, "qd": qd, "qdd": qdd}, n)
    fig = new_figure(9.0, 8.0)
    axes = fig.subplots(3, 1, sharex=True)
    rows = (("q", "position"), ("qd", "velocity"), ("qdd", "acceleration"))
    for ax, (name, what) in zip(axes, rows):
        data = arrays[name]
        for j in range(n):
            sym = {"q": "q", "qd": r"\dot q", "qdd": r"\ddot q"}[name]
            ax.plot(t, data[:, j], lw=1.5, ls=STYLES[j % len(STYLES)],  # equal curves stay visible
                    label=f"${sym}_{j + 1}$ [{joint_unit(robot, j, what)}]")
        units = sorted(set(robot.spec.units(what)))
        ax.set_ylabel(f"{what} [{' | '.join(units)}]")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{robot.name}: {title}", fontsize=11)
    return save(fig, path)


def plot_responses(results: dict, robot, path, q_des=None, title: str = "Closed-loop responses") -> Path:
    """One panel per joint: q(t) of each simulation in `results` (label -> SimResult-like object with
    t (N,) and q (N, n)), the target q_des (n,) dashed, and the joint limits shaded. Saves a PNG."""
    n = robot.n
    if not results:
        raise InputError("plot_responses: no results to plot")
    ncols = 2 if n > 1 else 1
    nrows = (n + ncols - 1) // ncols
    fig = new_figure(11.0, 3.0 * nrows + 0.6)
    axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True)).ravel()
    for j in range(n):
        ax = axes[j]
        unit = joint_unit(robot, j, "position")
        for k, (label, res) in enumerate(results.items()):
            t, q = check_series("plot_responses", res.t, {label: res.q}, n)
            ax.plot(t, q[label][:, j], lw=1.5, ls=STYLES[k % len(STYLES)], label=label)
        if q_des is not None:
            ax.axhline(float(np.asarray(q_des)[j]), color="k", lw=1.0, ls="--", label="target")
        lo, hi = robot.qlim[j]
        y0, y1 = ax.get_ylim()
        if lo > y0:
            ax.axhspan(y0, lo, color="#d62728", alpha=0.08, label="outside the limits")
        if hi < y1:
            ax.axhspan(hi, y1, color="#d62728", alpha=0.08)
        ax.set_ylim(y0, y1)
        ax.set_title(f"joint {j + 1} ({robot.spec.joints[j].name})", fontsize=10)
        ax.set_ylabel(f"$q_{j + 1}$ [{unit}]")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=7, loc="best")
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[max(0, n - ncols):n]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"{robot.name}: {title}", fontsize=11)
    return save(fig, path)
