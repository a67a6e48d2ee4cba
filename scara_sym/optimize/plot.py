"""plot_optimal: the optimal motion on one page (kept whole here until plotting moves to plots/)."""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .cycle import PickAndPlaceCycle

__all__ = ["plot_optimal"]


def plot_optimal(result, robot, path, title: str | None = None, compare=None):
    """The optimal motion on one page: per joint (rows) its position with the limits, its speed
    against the speed limit, and its torque against the torque limit (held steps for "zoh"); a last
    row with the tool path in x-y (keep-out zones drawn, phase changes marked) and the tool speed.
    result: an OptimalTrajectory or a PickAndPlaceCycle; compare: optional (label, t, q, qd, tau)
    of another motion drawn dashed (e.g. the 5 s quintic). Saves a PNG at `path`; returns the path."""
    from ..plots import _UNITS, _new_figure, _save

    n = robot.n
    t, q, qd, tau = (np.asarray(getattr(result, a), dtype=float) for a in ("t", "q", "qd", "tau"))
    if q.shape != (t.shape[0], n):
        raise InputError(f"plot_optimal: the result has {q.shape[1] if q.ndim == 2 else '?'} joints, the robot {n}")
    lim = result.limits
    fig = _new_figure(14.0, 2.6 * (n + 1) + 0.8)
    axes = fig.subplots(n + 1, 3, squeeze=False)
    zoh = getattr(result, "tau_hold", "zoh") == "zoh"
    phases = getattr(result, "phases", [])
    for j in range(n):
        u = _UNITS[robot.joint_types[j]]
        ax_q, ax_v, ax_t = axes[j]
        ax_q.plot(t, q[:, j], color="C0", lw=1.6, label="optimal")
        for bound in lim.position[j]:
            if math.isfinite(bound) and abs(bound - q[:, j]).min() < 0.25 * (np.ptp(q[:, j]) + 1e-9):
                ax_q.axhline(bound, color="C3", lw=1, ls=":")
        ax_q.set_ylabel(f"$q_{j + 1}$ [{u[0]}]")
        ax_v.plot(t, qd[:, j], color="C0", lw=1.6)
        if math.isfinite(lim.speed[j]):
            for s in (-1, 1):
                ax_v.axhline(s * lim.speed[j], color="C3", lw=1, ls="--")
        ax_v.set_ylabel(rf"$\dot q_{j + 1}$ [{u[1]}]")
        if zoh:
            ax_t.step(t, tau[:, j], where="post", color="C0", lw=1.4)
        else:
            ax_t.plot(t, tau[:, j], color="C0", lw=1.4)
        if math.isfinite(lim.torque[j]):
            for s in (-1, 1):
                ax_t.axhline(s * lim.torque[j], color="C3", lw=1, ls="--",
                             label=f"limit {lim.torque[j]:.4g} {u[3]}" if s > 0 else None)
        ax_t.set_ylabel(rf"$\tau_{j + 1}$ [{u[3]}]")
        if compare is not None:
            label, tc, qc, qdc, tauc = compare
            ax_q.plot(tc, np.asarray(qc)[:, j], color="C1", lw=1.2, ls="--", label=label)
            ax_v.plot(tc, np.asarray(qdc)[:, j], color="C1", lw=1.2, ls="--")
            ax_t.plot(tc, np.asarray(tauc)[:, j], color="C1", lw=1.2, ls="--", label=label)
        for ax in (ax_q, ax_v, ax_t):
            ax.grid(True, alpha=0.4)
            for _, t0, _t1, _k0, _k1 in phases[1:]:
                ax.axvline(t0, color="0.6", lw=0.8, ls=":")
        if j == 0:
            ax_q.set_title("position", fontsize=10)
            ax_v.set_title("speed (limits dashed)", fontsize=10)
            ax_t.set_title("torque / force (limits dashed)", fontsize=10)
            ax_q.legend(fontsize=7, loc="best")
        ax_t.legend(fontsize=7, loc="best") if math.isfinite(lim.torque[j]) else None
    P = robot.fk(q)[:, :3, 3]
    J = robot.jacobian(q)
    v = np.einsum("kij,kj->ki", J[:, :3, :], qd)
    ax_xy, ax_s, ax_z = axes[n]
    ax_xy.plot(P[:, 0], P[:, 1], color="C0", lw=1.6, marker=".", ms=3)
    ax_xy.plot(P[0, 0], P[0, 1], "o", color="C2", label="start")
    ax_xy.plot(P[-1, 0], P[-1, 1], "s", color="C3", label="end")
    for zone in getattr(result, "keep_out", []) or []:
        th = np.linspace(0, 2 * np.pi, 100)
        ax_xy.fill(zone.center[0] + zone.radius * np.cos(th), zone.center[1] + zone.radius * np.sin(th),
                   color="C3", alpha=0.2)
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.set_xlabel("x [m]")
    ax_xy.set_ylabel("y [m]")
    ax_xy.set_title("tool path (top view)", fontsize=10)
    ax_xy.legend(fontsize=7, loc="best")
    ax_s.plot(t, np.linalg.norm(v, axis=1), color="C0", lw=1.6)
    ax_s.set_xlabel("t [s]")
    ax_s.set_ylabel("tool speed [m/s]")
    ax_s.set_title("tool speed profile", fontsize=10)
    ax_z.plot(t, P[:, 2], color="C0", lw=1.6)
    ax_z.set_xlabel("t [s]")
    ax_z.set_ylabel("tool z [m]")
    ax_z.set_title("tool height", fontsize=10)
    for ax in (ax_xy, ax_s, ax_z):
        ax.grid(True, alpha=0.4)
    for ax in axes[n - 1]:
        ax.set_xlabel("t [s]")
    if title is None:
        if isinstance(result, PickAndPlaceCycle):
            title = f"pick-and-place cycle in minimum time: {result.cycle_time:.4f} s"
        else:
            what = {"time": "minimum time", "effort": "minimum effort", "energy": "minimum energy"}[result.objective]
            title = (f"{what}: {result.duration:.4g} s ({result.method}, N = {result.N}, {result.status})")
    fig.suptitle(f"{robot.name}: {title}", fontsize=11)
    return _save(fig, path)
