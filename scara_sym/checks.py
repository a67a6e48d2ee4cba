"""Argument checks shared by the task modules: one wording for every message.

    q0 = state_vector(q0, robot.n, "q0", "quintic")                   # exactly n numbers, finite
    qd_max = per_joint(qd_max, n, "qd_max", "via_points", positive=True, finite=False)  # or one for all
    dt = positive_number(dt, "dt", "via_points")
    t = time_vector(t, "quintic")                                     # (N,), N >= 2, increasing
    P = table(vias, "vias", "via_points", expected="a 2-D array, one via point per row (m, n)")

Each returns a float64 array (or float) or raises InputError "<who>: argument '<name>' ...",
naming the function, the argument, the joint (1-based; the element index 0-based where a
vector is read as such) and the value.
"""
from __future__ import annotations

import numpy as np

from .errors import InputError

__all__ = ["format_values", "per_joint", "state_vector", "positive_number", "count", "time_vector", "table",
           "first_not_finite"]


def format_values(a) -> str:
    """A short text of an array for messages (6 digits, long arrays elided)."""
    return np.array2string(np.asarray(a), precision=6, separator=", ", threshold=12)


def _rule(positive: bool, nonnegative: bool, finite: bool) -> str:
    sign = "positive" if positive else ">= 0" if nonnegative else ""
    if finite:
        return f"{sign} and finite" if sign else "finite"
    return f"{sign} (inf for no limit)" if sign else "a number (inf allowed, not nan)"


def per_joint(value, n: int, name: str, who: str, *, positive: bool = False, nonnegative: bool = False,
              finite: bool = True, what: str = "joint") -> np.ndarray:
    """`value` as (n,) floats: one number (for every joint) or n numbers (one per `what`: 'joint',
    'point', ...). finite=False admits +inf (a limit that is not there); positive (> 0) or
    nonnegative (>= 0) restrict the sign. nan is refused always."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be a number or one number per {what}, got {value!r}") from None
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise InputError(f"{who}: argument '{name}' must be a number or a vector of {n} (one per {what}), "
                         f"got shape {arr.shape}: {format_values(arr)}")
    ok = np.isfinite(arr) if finite else ~np.isnan(arr)
    if positive:
        ok &= arr > 0
    elif nonnegative:
        ok &= arr >= 0
    bad = np.flatnonzero(~ok)
    if bad.size:
        k = int(bad[0])
        raise InputError(f"{who}: argument '{name}' must be {_rule(positive, nonnegative, finite)}, but {what} {k + 1} "
                         f"has {float(arr[k])!r} ({name} = {format_values(arr)})")
    return arr


def state_vector(value, n: int | None, name: str, who: str, *, like: str | None = None,
                 what: str = "joint") -> np.ndarray:
    """`value` as a finite float vector of exactly n elements (any length when n is None; one
    number is a vector of one). `like` names what fixes n in the message ("q0 has 3")."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be a vector of numbers, got {value!r}") from None
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1:
        raise InputError(f"{who}: argument '{name}' must be a vector (one value per {what}), "
                         f"got shape {arr.shape}: {format_values(arr)}")
    if n is not None and arr.shape[0] != n:
        expected = f"{like} has {n}" if like else f"{n} are needed (one per {what})"
        raise InputError(f"{who}: argument '{name}' has {arr.shape[0]} elements but {expected} "
                         f"({name} = {format_values(arr)})")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        k = int(bad[0])
        raise InputError(f"{who}: argument '{name}' is not finite at {what} {k + 1} (element {k}, value "
                         f"{float(arr[k])!r}; {name} = {format_values(arr)})")
    return arr


def positive_number(value, name: str, who: str, meaning: str = "") -> float:
    """`value` as one positive finite float; `meaning` (e.g. "a duration [s]") goes into the message."""
    also = f" ({meaning})" if meaning else ""
    try:
        x = float(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be one positive number{also}, got {value!r}") from None
    if not (np.isfinite(x) and x > 0):
        raise InputError(f"{who}: argument '{name}' must be a positive finite number{also}, got {x!r}")
    return x


def count(value, name: str, who: str) -> int:
    """`value` as a non-negative int (an integral float is accepted)."""
    try:
        ok = value >= 0 and int(value) == value
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise InputError(f"{who}: argument '{name}' must be a non-negative integer, got {value!r}")
    return int(value)


def time_vector(t, who: str, name: str = "t") -> np.ndarray:
    """`t` as a finite, strictly increasing (N,) float vector of N >= 2 samples [s]."""
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be a vector of times, got {t!r}") from None
    if arr.ndim != 1:
        hint = (" (a time vector is needed, e.g. np.linspace(0, 5, 101), not a number of samples)"
                if arr.ndim == 0 else "")
        raise InputError(f"{who}: argument '{name}' must be a 1-D time vector, got shape {arr.shape}{hint}: "
                         f"{format_values(arr)}")
    if arr.shape[0] < 2:
        raise InputError(f"{who}: argument '{name}' must have at least 2 samples (start and end), got {arr.shape[0]}: "
                         f"{format_values(arr)}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise InputError(f"{who}: argument '{name}' is not finite at sample {bad[0]} (value {float(arr[bad[0]])!r})")
    bad = np.flatnonzero(~(np.diff(arr) > 0))
    if bad.size:
        k = int(bad[0]) + 1
        raise InputError(f"{who}: argument '{name}' must be strictly increasing, but {name}[{k}] = {float(arr[k])!r} "
                         f"is not greater than {name}[{k - 1}] = {float(arr[k - 1])!r}")
    return arr


def first_not_finite(arr: np.ndarray, name: str, who: str, *, row: str = "row", column: str = "joint",
                     labels: str | None = None) -> None:
    """InputError at the first non-finite entry of a 1-D or 2-D array: "<who>: argument '<name>' is
    not finite at <row> k, <column> j (value v)" (k 0-based, j 1-based, or labels[j]: "xyz")."""
    bad = np.argwhere(~np.isfinite(arr))
    if not bad.size:
        return
    idx = tuple(int(x) for x in bad[0])
    where = f"{row} {idx[0]}"
    if len(idx) > 1:
        where += f", {labels[idx[1]]}" if labels else f", {column} {idx[1] + 1}"
    raise InputError(f"{who}: argument '{name}' is not finite at {where} (value {float(arr[idx])!r})")


def table(value, name: str, who: str, *, expected: str, columns: int | None = None, min_rows: int = 1,
          row: str = "row", column: str = "joint", labels: str | None = None) -> np.ndarray:
    """`value` as a finite 2-D float array, one item per row: `columns` wide (any width > 0 when
    None) and at least `min_rows` rows, else InputError saying it must be `expected` (a 1-D value
    gets the hint to write [[...]] for a single row)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be numbers ({expected}), got {value!r}") from None
    if (arr.ndim != 2 or arr.shape[1] == 0 or arr.shape[0] < min_rows
            or (columns is not None and arr.shape[1] != columns)):
        hint = " (for a single row write [[...]])" if arr.ndim == 1 else ""
        raise InputError(f"{who}: argument '{name}' must be {expected}, got shape {arr.shape}{hint}")
    first_not_finite(arr, name, who, row=row, column=column, labels=labels)
    return arr
