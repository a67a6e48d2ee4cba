"""The identification report as text: the base parameters and the torque errors.

    print(report_text(ident))
    write_report(ident, "report/")       # report.txt and base_parameters.csv (the plot: scara_sym.plots.identify)

The table of base parameters: name, estimate, its relative standard deviation [%], the robot file's
value (the prior), the consistent value, then the expression in the standard parameters. The table
of errors: per log and joint, the RMS and relative RMS torque error of the robot file ("nominal"),
of the least-squares estimate and of the consistent one.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .pipeline import MODELS

__all__ = ["parameter_rows", "report_text", "write_report"]


def parameter_rows(ident) -> list[dict]:
    """One dict per base parameter: name, expression, estimate, std, std_percent, prior, consistent."""
    est = ident.estimate
    cons = ident.consistent.base
    return [{"name": nm, "expression": ex, "estimate": float(v), "std": float(s), "std_percent": float(r),
             "prior": float(p), "consistent": float(c)}
            for nm, ex, v, s, r, p, c in zip(est.names, est.expressions, est.values, est.std, est.rel_std, est.prior,
                                              cons)]


def _g(x: float) -> str:
    return f"{x:.6g}"


def report_text(ident) -> str:
    """The report (plain text, every figure the command prints)."""
    est, cons = ident.estimate, ident.consistent
    robot = ident.robot
    rows = parameter_rows(ident)
    w = max(len(r["name"]) for r in rows)
    out = [f"identification of {robot.spec.name} ({robot.n} joints {robot.joint_types}) from "
           f"{ident.logs['identification'].source}",
           f"{est.method.upper()} on {int(est.rows_used.sum())} torque rows (left out near zero speed, per joint: "
           + ", ".join(str(int(x)) for x in est.rows_dropped) + "); noise std per joint: "
           + ", ".join(f"{s:.3g} {u}" for s, u in zip(est.sigma, robot.spec.units("effort"))),
           f"consistent estimate: prior weight {cons.prior_weight:g}, data term {cons.data_term:.4g}, prior term "
           f"{cons.prior_term:.4g}; IPOPT {cons.status} ({cons.iterations} iterations)", "",
           f"{'base parameter':<{w}}  {'estimate':>13}  {'std %':>9}  {'prior':>13}  {'consistent':>13}  expression"]
    for r in rows:
        out.append(f"{r['name']:<{w}}  {_g(r['estimate']):>13}  {r['std_percent']:>9.3g}  {_g(r['prior']):>13}  "
                   f"{_g(r['consistent']):>13}  {r['expression']}")
    units = robot.spec.units("effort")
    for key, errs in ident.errors.items():
        out += ["", f"torque error on the {key} log ({ident.logs[key].source}): RMS per joint, and relative to the "
                    f"RMS torque"]
        out.append(f"  {'model':<14}" + "".join(f"  {'joint ' + str(j + 1):>22}" for j in range(robot.n)))
        for m in MODELS:
            rms, rel = errs[m]
            out.append(f"  {m:<14}" + "".join(f"  {f'{a:.4g} {u} ({100 * b:.3g} %)':>22}"
                                             for a, b, u in zip(rms, rel, units)))
    return "\n".join(out) + "\n"


def write_report(ident, folder) -> list[Path]:
    """report.txt and base_parameters.csv into `folder` (created); returns the paths written."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    txt = folder / "report.txt"
    txt.write_text(report_text(ident), encoding="utf-8")
    table = folder / "base_parameters.csv"
    rows = parameter_rows(ident)
    with open(table, "w", newline="", encoding="utf-8") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0]))
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (repr(v) if isinstance(v, float) and np.isfinite(v) else v) for k, v in r.items()})
    return [txt, table]
