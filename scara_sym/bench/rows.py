"""What the benchmark measures and how one result row is laid out (shared by the measuring, the
simulation row, the table and the chart)."""
from __future__ import annotations

__all__ = ["SINGLE", "BATCH", "SIM", "MACHINE_NOTE", "AGREE_TOL", "OTHER", "new_row", "finish"]

#: the quantities timed one call at a time, and in batches (the first three batch rows are the
#: README's earlier table, kept in their order)
SINGLE = ("fk", "jacobian", "mass_matrix", "inverse_dynamics", "forward_dynamics", "ik")
BATCH = ("inverse_dynamics", "forward_dynamics", "fk", "jacobian", "mass_matrix", "ik")
#: the closed-loop simulation row
SIM = "closed_loop"

MACHINE_NOTE = "Times are noisy on shared machines; the ratios are what to read."

#: the largest difference between two sides that still counts as the same numbers
AGREE_TOL = 1e-7
#: prefix of the keys of the DHRobot's own calls in a row's timed callables
OTHER = "rtb_other:"


def new_row(kind: str, name: str, unit: str) -> dict:
    """An empty row of `kind` ("single", "batch", "simulation") for `name`: every column None."""
    return {"kind": kind, "quantity": name, "unit": unit,
            "scara_sym_us": None, "casadi_us": None, "pinocchio_us": None, "pinocchio_core_us": None,
            "ratio": None, "max_rel_diff": None, "pinocchio_calls": None,
            "rtb_us": None, "rtb_ratio": None, "rtb_max_rel_diff": None, "rtb_calls": None, "rtb_other_us": {},
            "rtb_other_max_rel_diff": {}}


def finish(row: dict, times: dict) -> dict:
    """Put the measured times into the row and compute its ratios."""
    for key, value in times.items():
        if key.startswith(OTHER):
            row["rtb_other_us"][key[len(OTHER):]] = value
        else:
            row[key] = value
    if row["scara_sym_us"]:
        if row["pinocchio_us"] is not None:
            row["ratio"] = row["pinocchio_us"] / row["scara_sym_us"]
        if row["rtb_us"] is not None:
            row["rtb_ratio"] = row["rtb_us"] / row["scara_sym_us"]
    return row

