"""`scara-sym sweep STUDY.toml (alias `scara-sym study`) -o RESULTS_DIR [--workers N | --scheduler ADDR] [--resume]`: run the
study, then print what came out (designs, feasible ones, why the others failed, each Pareto
front) and write each front as CSV and PNG beside the table."""
from __future__ import annotations

import collections
import csv
import math
import re
from pathlib import Path

from .reader import read_study
from .runner import run

__all__ = ["run_command"]


def run_command(args, out=print) -> int:
    """The command's work; args: study, out, workers, scheduler, resume, chunk, max_chunks, plot."""
    study = read_study(args.study)
    res = run(study, args.out, workers=args.workers, scheduler=args.scheduler, resume=args.resume, chunk=args.chunk,
              max_chunks=args.max_chunks)
    folder = Path(args.out)
    out(f"study {study.name}: {len(res)} of {res.total} designs in {folder}, {res.n_feasible} feasible")
    if not res.complete:
        out(f"  {res.total - len(res)} designs still to do: run again with --resume")
        return 0
    # why the others failed, by the first parts of their reason, figures left out ("cycle: over a limit: rms q2")
    why = collections.Counter(re.sub(r" *[-+\d.e]+ ?%$", "", ":".join(r["reason"].split(":")[:3]))
                              for r in res.rows if not r["feasible"])
    for reason, k in why.most_common(5):
        out(f"  {k:6d} x {reason}")
    out(f"  table: {folder / 'results.csv'}")
    for x, y in study.pareto:
        front = res.front(x, y)
        name = f"pareto_{x}_{y}".replace(".", "_")
        cols = [c for c, _ in res.columns]
        with open(folder / f"{name}.csv", "w", encoding="utf-8", newline="") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(cols)
            for r in front:
                w.writerow([repr(r[c]) if isinstance(r[c], float) else r[c] for c in cols])
        out(f"Pareto front of {x} and {y} ({len(front)} designs; {folder / (name + '.csv')}):")
        names = [c for c, _ in res.columns]
        inputs = [c for c in names[2:names.index("status")] if not c.startswith("motors_")][:8]
        for r in front[:20]:
            what = ", ".join(f"{c} = {r[c]:g}" if isinstance(r[c], float) else f"{c} = {r[c]}" for c in inputs
                             if c in r and c not in (x, y))
            out(f"  #{r['index']}: {x} = {r[x]:.6g}, {y} = {r[y]:.6g}; {what}")
        for col in (x, y):  # the best design of each criterion on the front, as a robot file ready to derive
            if front:
                best = min(front, key=lambda r: (r[col], r["index"]))
                out(f"  best {col}: #{best['index']}, {write_best(study, best['index'], col, folder)}")
        if args.plot:
            from ..plots.study import plot_pareto

            try:
                out(f"  plot: {plot_pareto(res, x, y, folder / (name + '.png'))}")
            except Exception as e:  # noqa: BLE001 - the table is written; a picture that cannot be drawn is said
                out(f"  no plot: {e}")
    return 0


def write_best(study, index: int, column: str, folder: Path) -> Path:
    """best_<column>.toml in `folder`: design `index` as a robot file (scara_sym.study.robot_file)."""
    from .evaluate import design_spec
    from .robot_file import robot_file_text

    spec, rated = design_spec(study, index)
    name = f"{study.robot_spec.name}_{study.name}_{index}"
    note = (f"design {index} of the study {study.name!r} ({study.source}), the best {column} on its Pareto front; "
            f"written by `scara-sym sweep`.\nDerive it with: scara-sym derive {name}.toml")
    if any(math.isfinite(r) for r in rated):
        note += "\nrated torques [N m] per joint (the robot file has no field for them): " + ", ".join(
            f"{r:g}" for r in rated)
    path = folder / f"best_{column.replace('.', '_')}.toml"
    path.write_text(robot_file_text(spec, name, note), encoding="utf-8")
    return path
