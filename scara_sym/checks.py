"""Argument checks shared by the task modules: one wording for every message.

    q0 = state_vector(q0, robot.n, "q0", "quintic")                   # exactly n numbers, finite
    qd_max = per_joint(qd_max, n, "qd_max", "via_points", positive=True, finite=False)  # or one for all
    dt = positive_number(dt, "dt", "via_points")
    t = time_vector(t, "quintic")                                     # (N,), N >= 2, increasing

Each returns a float64 array (or float) or raises InputError "<who>: argument '<name>' ...",
naming the function, the argument, the joint (1-based; the element index 0-based where a
vector is read as such) and the value.
"""
from __future__ import annotations

import numpy as np

from .errors import InputError

__all__ = ["format_values", "per_joint", "state_vector", "positive_number", "count", "time_vector"]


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


def positive_number(value, name: str, who: str) -> float:
    """`value` as one positive finite float."""
    try:
        x = float(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{who}: argument '{name}' must be one positive number, got {value!r}") from None
    if not (np.isfinite(x) and x > 0):
        raise InputError(f"{who}: argument '{name}' must be a positive finite number, got {x!r}")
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
