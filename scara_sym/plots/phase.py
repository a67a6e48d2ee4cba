"""The time-optimal timing of a path (scara_sym.optimize.time_optimal_path) in pictures: the phase
plane (the path speed sd against s with its bounds) and the time-scaled joint speeds and torques
against their limits. Reads only the result's public fields: imports nothing of scara_sym.optimize."""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .primitives import joint_unit, new_figure, save

__all__ = ["plot_phase", "plot_path_timing"]


def _check(result, fname):
    for a in ("s", "sd", "sd_max", "sd_speed", "controllable", "t", "qd", "tau", "limits"):
        if not hasattr(result, a):
            raise InputError(f"{fname}: expected a TimeOptimalPath (scara_sym.optimize.time_optimal_path), got "
                             f"{type(result).__name__} without {a!r}")


def _finite_top(*arrays):
    vals = np.concatenate([np.asarray(a, dtype=float).reshape(-1) for a in arrays])
    vals = vals[np.isfinite(vals)]
    return float(vals.max()) if vals.size else 1.0


def plot_phase(result, path=None, title: str | None = None, ax=None):
    """The phase plane of a TimeOptimalPath: sd(s) of the answer, the speed the limits admit at each
    grid point alone (the maximum velocity curve), the bound of the speed limits alone, and the
    upper edge of the controllable set (from where the end can still be reached); the path's corners
    (sd = 0) marked. Writes a PNG at `path` when given; returns the Figure."""
    _check(result, "plot_phase")
    s, sd = np.asarray(result.s), np.asarray(result.sd)
    fig = None
    if ax is None:
        fig = new_figure(8.0, 4.2)
        ax = fig.subplots()
    top = 1.25 * max(_finite_top(sd), 1e-12)
    clip = lambda a: np.where(np.isfinite(a), np.minimum(a, 10 * top), np.nan)  # noqa: E731
    ax.fill_between(s, 0, clip(result.sd_max), color="C2", alpha=0.12, label="admissible (every limit)")
    ax.plot(s, clip(result.sd_max), color="C2", lw=1.0, label="maximum velocity curve")
    ax.plot(s, clip(result.sd_speed), color="C3", lw=1.0, ls="--", label="speed limits alone")
    ax.plot(s, clip(result.controllable[:, 1]), color="C1", lw=1.0, ls=":", label="controllable (can still stop)")
    ax.plot(s, sd, color="C0", lw=1.8, label=f"time-optimal, {result.duration:.4g} s")
    for b in getattr(result.path, "breaks", ()):
        ax.axvline(b, color="0.4", lw=0.8, ls="-.")
    ax.set_ylim(0, top)
    ax.set_xlim(s[0], s[-1])
    ax.set_xlabel("path parameter s")
    ax.set_ylabel(r"path speed $\dot s$ [1/s]")
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(title or f"phase plane ({result.method}, {len(s)} grid points)")
    if fig is not None and path is not None:
        save(fig, path)
    return fig if fig is not None else ax.figure


def plot_path_timing(result, robot, path=None, title: str | None = None):
    """The time-scaled motion of a TimeOptimalPath: per joint its speed against the speed limit and
    its torque against the torque limit (the grid points, the active limit shaded), and the phase
    plane in the last row. Writes a PNG at `path` when given; returns the Figure."""
    _check(result, "plot_path_timing")
    n = robot.n
    t, qd, tau = (np.asarray(getattr(result, a), dtype=float) for a in ("t", "qd", "tau"))
    if qd.shape != (t.shape[0], n):
        raise InputError(f"plot_path_timing: the result has {qd.shape[1] if qd.ndim == 2 else '?'} joints, the robot "
                         f"{n}")
    lim = result.limits.joint
    fig = new_figure(12.0, 2.2 * (n + 2))
    grid = fig.add_gridspec(n + 2, 2)
    active = list(result.active)
    for j in range(n):
        u = {k: joint_unit(robot, j, k) for k in ("velocity", "effort")}
        ax_v, ax_t = fig.add_subplot(grid[j, 0]), fig.add_subplot(grid[j, 1])
        ax_v.plot(t, qd[:, j], color="C0", lw=1.5)
        ax_t.plot(t, tau[:, j], color="C0", lw=1.5)
        for ax, L in ((ax_v, lim.speed[j]), (ax_t, lim.torque[j])):
            if math.isfinite(L):
                for sgn in (-1, 1):
                    ax.axhline(sgn * L, color="C3", lw=1, ls="--")
            ax.grid(True, alpha=0.4)
        for k, name in enumerate(active[:-1]):
            if name == f"speed of joint {j + 1} ({robot.spec.joints[j].name})":
                ax_v.axvspan(t[k], t[k + 1], color="C3", alpha=0.12, lw=0)
            elif name == f"torque of joint {j + 1} ({robot.spec.joints[j].name})":
                ax_t.axvspan(t[k], t[k + 1], color="C3", alpha=0.12, lw=0)
        ax_v.set_ylabel(rf"$\dot q_{j + 1}$ [{u['velocity']}]")
        ax_t.set_ylabel(rf"$\tau_{j + 1}$ [{u['effort']}]")
        if j == n - 1:
            ax_v.set_xlabel("t [s]")
            ax_t.set_xlabel("t [s]")
    plot_phase(result, ax=fig.add_subplot(grid[n:, :]))
    fig.suptitle(title or f"time-optimal timing of the path: {result.duration:.4g} s (shaded: the active limit)")
    if path is not None:
        save(fig, path)
    return fig
