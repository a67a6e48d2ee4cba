"""A design study's results as a picture: every design in the plane of two criteria, the
infeasible ones marked apart, and the Pareto front of the feasible ones (scara_sym.study).
Reads only the StudyResults' public fields."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .primitives import new_figure, save

__all__ = ["plot_pareto"]

#: front points labelled with their design index, at most
LABELS = 12


def plot_pareto(results, x: str, y: str, path, title: str | None = None):
    """PNG: the feasible designs (dots), the infeasible ones with a value on both axes (grey
    crosses), and the Pareto front of (x, y), both minimised, as a staircase through its designs
    (each labelled with its index, up to LABELS). Returns the path; InputError when a column is
    missing or no design has finite values of both."""
    try:
        X, Y = results.column(x).astype(float), results.column(y).astype(float)
    except Exception as e:  # noqa: BLE001 - the StudyError names the columns
        raise InputError(f"plot_pareto: {e}") from None
    feasible = results.column("feasible")
    finite = np.isfinite(X) & np.isfinite(Y)
    if not finite.any():
        raise InputError(f"plot_pareto: no design has finite values of both {x!r} and {y!r}")
    front = results.front(x, y)
    fig = new_figure(6.4, 4.6)
    ax = fig.add_subplot(1, 1, 1)
    bad = finite & ~feasible
    if bad.any():
        ax.plot(X[bad], Y[bad], "x", color="#9a9a9a", ms=5, label=f"infeasible ({int(bad.sum())})")
    good = finite & feasible
    ax.plot(X[good], Y[good], "o", color="C0", ms=4, alpha=0.7, label=f"feasible ({int(good.sum())})")
    if front:
        fx = np.array([r[x] for r in front])
        fy = np.array([r[y] for r in front])
        ax.step(fx, fy, where="post", color="C3", lw=1.4)
        ax.plot(fx, fy, "o", color="C3", ms=6, label=f"Pareto front ({len(front)})")
        for r in front[:LABELS]:
            ax.annotate(f"#{r['index']}", (r[x], r[y]), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    missing = int((~finite).sum())
    ax.set_title((title or f"{results.study}: {y} against {x}")
                 + (f"\n({missing} design(s) without both values not drawn)" if missing else ""), fontsize=10)
    return save(fig, path)
