"""The benchmark's results as a PNG chart (matplotlib, imported when a chart is drawn)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .report import SECTION_SCALE, format_ratio, sections
from .rows import MACHINE_NOTE

__all__ = ["save_chart"]

_TOOLS = (("scara_sym_us", "scara-sym", "C0"), ("pinocchio_us", "pinocchio", "C1"), ("rtb_us", "rtb-python", "C2"))


def save_chart(res: dict, path) -> Path:
    """A PNG of the results: log-scale bars of the time per call / per point / per run of each
    quantity by tool (top), and of the ratios peer / scara-sym (bottom). Returns the path."""
    from ..plots.primitives import new_figure, save

    rows = res["rows"]
    kinds = [(k, t) for k, t in sections(res) if any(r["kind"] == k for r in rows)]
    widths = [max(2.5, sum(r["kind"] == k for r in rows)) for k, _ in kinds]
    fig = new_figure(13.0, 8.5)
    grid = fig.add_gridspec(2, len(kinds), width_ratios=widths, height_ratios=[1.0, 0.9])
    units = {"single": "us per call", "batch": "us per point", "simulation": "ms per run"}
    for j, (kind, title) in enumerate(kinds):
        ax = fig.add_subplot(grid[0, j])
        section = [r for r in rows if r["kind"] == kind]
        x = np.arange(len(section))
        w = 0.8 / len(_TOOLS)
        for i, (key, label, color) in enumerate(_TOOLS):
            vals = [r[key] * SECTION_SCALE[kind] if r[key] is not None else np.nan for r in section]
            bars = ax.bar(x + (i - 1) * w, vals, w, label=label, color=color)
            for b, v in zip(bars, vals):
                if np.isfinite(v):
                    ax.annotate(f"{v:.3g}", (b.get_x() + b.get_width() / 2, v), ha="center", va="bottom",
                                fontsize=6, rotation=90, xytext=(0, 2), textcoords="offset points")
        ax.set_yscale("log")
        ax.set_xticks(x, [r["quantity"].replace("_", "\n") for r in section], fontsize=8)
        ax.set_ylabel(units[kind])
        ax.set_title(title.split(" [")[0] if kind != "simulation" else
                     f"closed-loop simulation\n{section[0]['steps']} RK4 steps", fontsize=9)
        ax.grid(True, axis="y", which="major", alpha=0.3)
        ax.margins(y=0.25)
        if j == 0:
            ax.legend(fontsize=8, loc="upper left")
    ax = fig.add_subplot(grid[1, :])
    labels = [r["quantity"].replace("_", "\n") + "\n" + {"single": "(one call)", "batch": "(batch)"}.get(r["kind"], "")
              for r in rows]
    x = np.arange(len(rows))
    for i, (key, label, color) in enumerate((("ratio", "pinocchio / scara-sym", "C1"),
                                             ("rtb_ratio", "rtb-python / scara-sym", "C2"))):
        vals = [r[key] if r[key] is not None else np.nan for r in rows]
        bars = ax.bar(x + (i - 0.5) * 0.4, vals, 0.4, label=label, color=color)
        for b, v in zip(bars, vals):
            if np.isfinite(v):
                ax.annotate(format_ratio(v), (b.get_x() + b.get_width() / 2, v), ha="center",
                            va="bottom" if v >= 1 else "top", fontsize=6, xytext=(0, 2 if v >= 1 else -2),
                            textcoords="offset points")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xticks(x, labels, fontsize=7)
    ax.set_ylabel("ratio (> 1: scara-sym faster)")
    ax.grid(True, axis="y", which="major", alpha=0.3)
    ax.margins(y=0.2)
    ax.legend(fontsize=8, loc="upper left")
    s = res["settings"]
    fig.suptitle(f"scara-sym bench: {res['robot']} ({res['n']} joints {res['joint_types']}), best of {s['repeat']} "
                 f"repeats{', --quick' if res['quick'] else ''}; {MACHINE_NOTE}", fontsize=10)
    return save(fig, path)
