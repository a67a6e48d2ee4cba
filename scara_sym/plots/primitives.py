"""Drawing primitives shared by every figure: the headless figure and its PNG, the colours and
line styles, the checks of the arrays a figure is given, and the per-joint labels.

Headless-safe: a figure is a `matplotlib.figure.Figure` on the Agg canvas, rendered directly;
no display backend is selected and pyplot's global state is never touched.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import checks
from ..errors import InputError

__all__ = ["new_figure", "save", "check_series", "joint_vectors", "points3", "joint_unit", "STYLES", "LINK_COLOR",
           "TRAVEL_COLOR", "RAIL_COLOR", "JOINT_COLOR", "AXIS_COLORS"]

#: line styles cycled over the curves of one panel, so that equal curves stay visible
STYLES = ("-", "--", "-.", ":")
LINK_COLOR = "#3b5b92"
TRAVEL_COLOR = "#e07b1a"
RAIL_COLOR = "#9a9a9a"
JOINT_COLOR = "#2b2b2b"
AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # x, y, z: red, green, blue


def new_figure(width: float, height: float):
    """A constrained-layout Figure of width x height inches on its own Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save(fig, path) -> Path:
    """Write `fig` as a PNG at `path` (its folder made if missing, 100 dpi); returns the Path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format="png", dpi=100)
    return path


def joint_unit(robot, j: int, kind: str) -> str:
    """Joint j's unit of `kind` ("position", "velocity", "acceleration", "effort", ...) from the
    robot's spec: the one vocabulary of per-joint units."""
    return robot.spec.joints[j].unit(kind)


def check_series(fname: str, t, arrays: dict, n: int) -> tuple[np.ndarray, dict]:
    """t as (N,) increasing, every array as (N, n), all finite."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.shape[0] < 1:
        raise InputError(f"{fname}: argument 't' must be a 1-D time vector, got shape {t.shape}")
    out = {}
    for name, a in arrays.items():
        arr = np.asarray(a, dtype=float)
        if arr.shape != (t.shape[0], n):
            raise InputError(f"{fname}: argument '{name}' must have shape (len(t), n) = ({t.shape[0]}, {n}), "
                             f"got {arr.shape}")
        out[name] = arr
    for name, arr in {"t": t, **out}.items():
        checks.first_not_finite(arr, name, fname, row="sample")
    return t, out


def joint_vectors(fname: str, name: str, value, n: int) -> np.ndarray:
    """One configuration (n,) or a batch (N, n) as a finite (N, n) array."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{fname}: argument '{name}' must be numbers, got {value!r}") from None
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n or arr.shape[0] < 1:
        raise InputError(f"{fname}: argument '{name}' must have shape ({n},) or (N, {n}) for this {n}-joint robot, "
                         f"got {np.shape(value)}")
    checks.first_not_finite(arr, name, fname, row="sample")
    return arr


def points3(fname: str, name: str, value, min_rows: int = 1) -> np.ndarray:
    """Positions as a finite (N, 3) array [m] with N >= min_rows."""
    return checks.table(value, name, fname, expected=f"an (N, 3) array of positions [m] with N >= {min_rows}",
                        columns=3, min_rows=min_rows, labels="xyz")
