"""Logged data for identification: the CSV format, its reader and writer.

    log = read_log("DATA.csv", robot)          # a LogData: t (N,), q, tau (N, n), qd / qdd or None
    write_log("excitation.csv", t, q, qd, qdd) # the columns t, q1.., qd1.., qdd1..

The format (SI units, torques and forces at the link side): a header row naming the columns, then
one row per sample at a constant rate. Columns, for joint j = 1..n with robot-file name NAME:

    t                    time [s], strictly increasing at a constant rate (1 % tolerance)
    qj   or NAME         position [rad or m]
    tauj or tau_NAME     torque or force at the link side [N m or N]
    qdj  or qd_NAME      velocity (optional: estimated from the positions when absent)
    qddj or qdd_NAME     acceleration (optional: estimated when absent)

Other columns are ignored (but a q or tau column beyond the robot's n joints, q{n+1}, is an error:
the log of another robot). Every problem raises DataFileError naming the file, the line (the header
is line 1), the column and the value: a missing column, a row with the wrong number of fields, a
field that is not a number, NaN or infinite values (which rows), a time that does not increase or
a sample rate that is not constant.
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ScaraSymError
from ..spec import file_bytes

__all__ = ["DataFileError", "LogData", "column_names", "read_log", "write_log", "RATE_RTOL", "MIN_SAMPLES"]

#: relative tolerance on the sample interval: every dt within (1 +- RATE_RTOL) * median dt
RATE_RTOL = 0.01
#: fewest samples a log must hold
MIN_SAMPLES = 10


class DataFileError(ScaraSymError, ValueError):
    """A logged data file that cannot be used: names the file, the line, the column and the value."""


@dataclass(frozen=True)
class LogData:
    """One log: t (N,) [s], q and tau (N, n), qd and qdd (N, n) or None when the file has none;
    rate [Hz]; source (the file, for messages); first_line: the file line of sample 0."""

    t: np.ndarray
    q: np.ndarray
    tau: np.ndarray
    qd: np.ndarray | None
    qdd: np.ndarray | None
    rate: float
    source: str = "<memory>"
    first_line: int = 2

    @property
    def n_samples(self) -> int:
        return int(self.t.shape[0])


def column_names(joint_names, kind: str) -> list[tuple[str, ...]]:
    """The accepted column names of `kind` ("q", "qd", "qdd", "tau") per joint: [("q1", "shoulder"), ...]."""
    out = []
    for j, name in enumerate(joint_names):
        alt = name if kind == "q" else f"{kind}_{name}"
        out.append((f"{kind}{j + 1}",) if alt == f"{kind}{j + 1}" else (f"{kind}{j + 1}", alt))
    return out


def _ranges(rows: list[int]) -> str:
    """'5, 7-9, 12' from sorted line numbers (at most 8 groups shown)."""
    groups: list[list[int]] = []
    for r in rows:
        if groups and r == groups[-1][1] + 1:
            groups[-1][1] = r
        else:
            groups.append([r, r])
    text = ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in groups[:8])
    return text + (f" and {len(groups) - 8} more ranges" if len(groups) > 8 else "")


def _joint_names(robot) -> list[str]:
    if hasattr(robot, "spec"):
        return [j.name for j in robot.spec.joints]
    if isinstance(robot, int):
        return [f"q{j + 1}" for j in range(robot)]
    return [str(x) for x in robot]


def read_log(path, robot, text: str | None = None) -> LogData:
    """Read a log of `robot` (a Robot or RobotLike, or the number of joints, or the joint names) from
    `path` (or from `text`, with `path` naming it in messages). DataFileError on any problem."""
    names = _joint_names(robot)
    n = len(names)
    src = str(path)
    if text is None:
        raw, src = file_bytes(path, "data file", DataFileError)
        try:
            text = raw.decode("utf-8-sig")
        except UnicodeDecodeError as e:
            raise DataFileError(f"{src}: not UTF-8 text ({e})") from None
    rows = list(csv.reader(io.StringIO(text)))
    # skip blank lines, keeping each row's file line number (1-based)
    numbered = [(i + 1, r) for i, r in enumerate(rows) if r and any(c.strip() for c in r)]
    if not numbered:
        raise DataFileError(f"{src}: the file is empty; expected a header row (t, q1..q{n}, tau1..tau{n}) and samples")
    hline, header = numbered[0]
    header = [h.strip() for h in header]
    seen: dict[str, int] = {}
    for k, h in enumerate(header):
        if h in seen:
            raise DataFileError(f"{src}, line {hline}: column {k + 1} repeats the name {h!r} of column {seen[h] + 1}")
        seen[h] = k

    def find(kind: str, required: bool) -> list[int] | None:
        idx = []
        for j, options in enumerate(column_names(names, kind)):
            hit = [seen[o] for o in options if o in seen]
            if len(hit) > 1:
                raise DataFileError(f"{src}, line {hline}: joint {j + 1} has two {kind} columns, "
                                    f"{' and '.join(repr(o) for o in options)}; keep one")
            if not hit:
                if not required and not idx:
                    return None  # an optional kind: absent for every joint is fine
                kinds = " or ".join(repr(o) for o in options)
                raise DataFileError(f"{src}, line {hline}: missing column {kinds} (joint {j + 1} of {n}); the header "
                                    f"has {', '.join(repr(h) for h in header)}")
            idx.append(hit[0])
        return idx

    for kind in ("q", "tau"):
        if f"{kind}{n + 1}" in seen:
            raise DataFileError(f"{src}, line {hline}: column {seen[f'{kind}{n + 1}'] + 1} is {kind}{n + 1}, but the robot "
                                f"has {n} joint{'s' if n != 1 else ''}: a log of another robot?")
    if "t" not in seen:
        raise DataFileError(f"{src}, line {hline}: missing column 't' (time [s]); the header has "
                            f"{', '.join(repr(h) for h in header)}")
    cols = {"t": [seen["t"]], "q": find("q", True), "tau": find("tau", True), "qd": find("qd", False),
            "qdd": find("qdd", False)}
    used = sorted({k for v in cols.values() if v for k in v})
    body = numbered[1:]
    lines = np.array([ln for ln, _ in body], dtype=int)
    for ln, r in body:
        if len(r) != len(header):
            raise DataFileError(f"{src}, line {ln}: {len(r)} fields, but the header (line {hline}) names "
                                f"{len(header)} columns")
    data = np.full((len(body), len(header)), np.nan)
    try:  # all at once; field by field only to find a bad one
        data[:, used] = np.array([[r[k] for k in used] for _, r in body], dtype=float).reshape(len(body), len(used))
    except ValueError:
        for s, (ln, r) in enumerate(body):
            for k in used:
                field = r[k].strip()
                try:
                    data[s, k] = float(field)
                except ValueError:
                    raise DataFileError(f"{src}, line {ln}, column {header[k]!r}: {field!r} is not a number") from None
    N = data.shape[0]
    if N < MIN_SAMPLES:
        raise DataFileError(f"{src}: {N} samples; at least {MIN_SAMPLES} are needed")
    for k in used:
        bad = np.flatnonzero(~np.isfinite(data[:, k]))
        if bad.size:
            raise DataFileError(f"{src}, column {header[k]!r}: NaN or infinite values on line"
                                f"{'s' if bad.size > 1 else ''} {_ranges(lines[bad].tolist())} ({bad.size} of {N} rows)")
    t = data[:, seen["t"]]
    dt = np.diff(t)
    bad = np.flatnonzero(~(dt > 0))
    if bad.size:
        s = int(bad[0]) + 1
        raise DataFileError(f"{src}, line {lines[s]}, column 't': t = {float(t[s])!r} is not greater than the previous "
                            f"sample's t = {float(t[s - 1])!r} (line {lines[s - 1]}): time must increase")
    h = float(np.median(dt))
    dev = np.abs(dt - h) / h
    bad = np.flatnonzero(dev > RATE_RTOL)
    if bad.size:
        s = int(bad[np.argmax(dev[bad])]) + 1
        raise DataFileError(f"{src}, line {lines[s]}, column 't': the sample interval {dt[s - 1]:.6g} s (from line "
                            f"{lines[s - 1]}) differs from the median {h:.6g} s by {100 * dev[s - 1]:.3g} % "
                            f"(allowed {100 * RATE_RTOL:g} %; {bad.size} intervals off): a constant sample rate is "
                            f"needed (resample the log)")

    def take(kind):
        return None if cols[kind] is None else np.ascontiguousarray(data[:, cols[kind]])

    return LogData(t=t.copy(), q=take("q"), tau=take("tau"), qd=take("qd"), qdd=take("qdd"), rate=1.0 / h, source=src,
                   first_line=int(lines[0]))


def _fmt(x: float) -> str:
    return repr(float(x)) if math.isfinite(x) else "nan"


def write_log(path, t, q, qd=None, qdd=None, tau=None) -> Path:
    """Write a log in the format read_log reads: columns t, q1.., then qd1.., qdd1.., tau1.. when given
    (17 significant digits). Written whole to a temporary file, then renamed."""
    t = np.asarray(t, dtype=float)
    blocks = [("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)]
    header = ["t"]
    cols = [t[:, None]]
    n = np.asarray(q).shape[1]
    for kind, arr in blocks:
        if arr is None:
            continue
        a = np.asarray(arr, dtype=float)
        if a.shape != (t.shape[0], n):
            raise DataFileError(f"write_log: {kind} must have shape ({t.shape[0]}, {n}), got {a.shape}")
        header += [f"{kind}{j + 1}" for j in range(n)]
        cols.append(a)
    table = np.hstack(cols)
    out = Path(path)
    tmp = out.with_name(out.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        f.write(",".join(header) + "\n")
        for row in table:
            f.write(",".join(_fmt(x) for x in row) + "\n")
    tmp.replace(out)
    return out
