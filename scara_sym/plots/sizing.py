"""The motor sizing of scara_sym.sizing as a picture: each joint's torque against its limit, then
the utilisation per joint. Reads only the SizingReport's public fields."""
from __future__ import annotations

import math

import numpy as np

from .primitives import new_figure, save

__all__ = ["plot_sizing"]


def plot_sizing(report, path, title: str = "Motor sizing"):
    """PNG: one subplot per joint of the link-side torque (or force) against t with the limit
    +-peak_torque |G| (written as a note when it lies far off the curve's scale), then a bar chart
    of the utilisation per joint (peak torque / limit, peak speed / limit, RMS / rated when given),
    the 100 % line drawn and bars over it in red. Returns the path."""
    n = report.n
    ncols = 1 if n == 1 else 2
    nrows = math.ceil(n / ncols)
    fig = new_figure(5.5 * ncols, 2.6 * nrows + 3.4)
    gs = fig.add_gridspec(nrows + 1, ncols, height_ratios=[1.0] * nrows + [1.15])
    t, tau = report.t, report.tau
    limit = report.joint_torque_limit
    units = [j["link_units"]["torque"] for j in report.as_dict()["joints"]]  # the report's own labels
    for j in range(n):
        ax = fig.add_subplot(gs[j // ncols, j % ncols])
        jt = report.joint_types[j]
        unit = units[j]
        sym = r"\tau" if jt == "R" else "f"
        over = not report.torque_ok[j]
        ax.plot(t, tau[:, j], color="C3" if over else "C0", lw=1.6)
        k = int(report.peak_torque_sample[j])
        ax.plot(t[k], tau[k, j], "o", color="C3", ms=6,
                label=f"peak {report.peak_torque[j]:.4g} {unit} at {t[k]:.3g} s")
        peak = max(float(report.peak_torque[j]), 1e-12)
        if np.isfinite(limit[j]) and limit[j] <= 4.0 * peak:
            for s in (1, -1):
                ax.axhline(s * limit[j], color="k", ls="--", lw=1.1,
                           label=f"limit $\\pm${limit[j]:.4g} {unit}" if s == 1 else None)
            ax.set_ylim(-1.15 * max(peak, limit[j]), 1.15 * max(peak, limit[j]))
        else:
            msg = ("no limit in the robot file" if not np.isfinite(limit[j]) else
                   f"limit $\\pm${limit[j]:.4g} {unit}: off scale ({100 * report.torque_utilisation[j]:.1f} % used)")
            ax.plot([], [], color="k", ls="--", lw=1.1, label=msg)  # a legend entry, clear of the curve
        ax.set_title(f"joint {j + 1} ({report.joint_names[j]}, {'revolute' if jt == 'R' else 'prismatic'})"
                     + ("  torque OVER the limit" if over else ""), fontsize=9, color="C3" if over else "k")
        ax.set_ylabel(f"${sym}_{j + 1}$ [{unit}]")
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=7, loc="best")

    ax = fig.add_subplot(gs[nrows, :])
    groups = [("peak torque / limit", report.torque_utilisation, report.torque_limit),
              ("peak speed / limit", report.speed_utilisation, report.speed_limit)]
    if np.any(np.isfinite(report.rated_torque)):
        groups.append(("RMS torque / rated", report.rms_utilisation, report.rated_torque))
    width = 0.8 / len(groups)
    x = np.arange(n)
    for g, (label, use, lim) in enumerate(groups):
        pos = x + (g - (len(groups) - 1) / 2) * width
        vals = np.where(np.isfinite(lim), use, 0.0) * 100
        bars = ax.bar(pos, vals, width * 0.95, label=label, color=f"C{g}")
        for b, v, ok in zip(bars, vals, np.isfinite(lim)):
            ax.text(b.get_x() + b.get_width() / 2, b.get_height(), f"{v:.0f} %" if ok else "n/a",
                    ha="center", va="bottom", fontsize=7, color="C3" if v > 100 else "k")
    ax.axhline(100.0, color="C3", ls="--", lw=1.2, label="limit (100 %)")
    ax.set_xticks(x, [f"joint {j + 1} ({report.joint_names[j]})" for j in range(n)])
    ax.set_ylabel("utilisation [%]")
    ax.set_ylim(0, 1.15 * max(110.0, float(np.max([np.where(np.isfinite(lim), u, 0) for _, u, lim in groups])) * 100))
    ax.grid(True, axis="y", alpha=0.4)
    ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(f"{report.robot_name}: {title} (T = {report.duration:.3g} s; "
                 + ("within the limits" if report.ok else "OVER a limit") + ")", fontsize=11)
    return save(fig, path)
