"""`scara-sym bench-sweep` (alias `bench-study`): what a design costs and how a study scales, measured in one run.

    scara-sym bench-sweep [--designs N] [--chunk C] [--workers 1 2] [--cycles K] [--json PATH] [--no-dask]

A sizing study of N designs (the tutorial's SCARA, motors and gears on q1 and q2, payloads and
a sampled mass of link 2, one joint motion and one work area: about 5 ms of work per design) is run
serially, then on LocalClusters of 1 and 2 worker processes (their start timed apart), each into a
fresh results folder. Printed per run: designs per second, the scaling efficiency against one
worker (rate_k / (k rate_1)) and the share of the workers' time spent in the designs' own
evaluation (the rest: scheduling, transfer, writing, and on a shared machine other work); then the per-design cost (the rows' own evaluation time against
the run's wall time per design: the rest is chunking, writing, scheduling), Dask's overhead per
task (the same designs in chunks of 1 and of C: the difference over the difference of task
counts), the size of a row in the CSV, and with --cycles K the cost of K minimum-time cycle
designs. docs/scaling.md works out a 10^6-design study from these figures. The figures are only
as quiet as the machine: read the ratios of one run.
"""
from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from .designs import DesignSpace

__all__ = ["main", "bench_study", "STUDY"]

STUDY = """
[study]
name = "bench"
robot = "scara_tutorial"
chunk = {chunk}

[[variable]]
name = "payload"
values = [0.0, 0.5, 1.0, 2.0]

[[variable]]
name = "m_2"
low = 1.0
high = 2.0

[sample]
method = "lhs"
size = {size}
seed = 0

[[motor]]
name = "S-400W"
Jm = 3.7e-5
rated_torque = 1.27
peak_torque = 3.82
max_speed = 628.0
price = 200.0

[[motor]]
name = "S-750W"
Jm = 1.13e-4
rated_torque = 2.39
peak_torque = 7.16
max_speed = 524.0
price = 290.0

[[joint]]
name = "q1"
motors = ["S-400W", "S-750W"]
gears = [50.0, 80.0, 100.0]

[[joint]]
name = "q2"
motors = ["S-400W", "S-750W"]
gears = [30.0, 60.0]

[[task]]
name = "move"
type = "trajectory"
joints = [[0.0, 0.0, 0.0, 0.0], [1.5707963267948966, -0.7853981633974483, 0.1, 1.5707963267948966]]
duration = 0.8
samples = 51

[[task]]
name = "area"
type = "workspace"
shape = "rectangle"
x = [0.15, 0.40]
y = [-0.10, 0.10]
z = 0.45
spacing = 0.01
"""

#: designs per sample row of STUDY: 4 payloads x (2 x 3) x (2 x 2) choices
PER_ROW = 4 * 6 * 4


def _study(folder: Path, designs: int, chunk: int):
    from .reader import read_study

    size = max(1, round(designs / PER_ROW))
    path = folder / f"bench_{size}_{chunk}.toml"
    path.write_text(STUDY.format(chunk=chunk, size=size))
    return read_study(path)


def _warm(study) -> None:
    """Build the study's context in a worker (outside the timed run)."""
    from .evaluate import context

    context(study)


def _timed_run(study, out: Path, **kw) -> tuple[float, object]:
    from .runner import run

    t0 = time.perf_counter()
    res = run(study, out, progress=False, **kw)
    return time.perf_counter() - t0, res


def bench_study(designs: int = 2000, chunk: int = 50, workers=(1, 2), cycles: int = 0, dask: bool = True,
                out=print) -> dict:
    """Run the measurements; returns the figures (also printed through `out`)."""
    from .evaluate import context

    tmp = Path(tempfile.mkdtemp(prefix="scara-sym-bench-study-"))
    figures: dict = {}
    try:
        st = _study(tmp, designs, chunk)
        n = len(DesignSpace(st))
        t0 = time.perf_counter()
        context(st)
        figures["context_seconds"] = time.perf_counter() - t0
        out(f"bench-study: {n} designs of a sizing study (one motion, one work area), chunks of {chunk}")
        out(f"  context (robot, parametric inverse dynamics, the motion, the work area): "
            f"{figures['context_seconds']:.3f} s, once per process")
        wall, res = _timed_run(st, tmp / "serial")
        per_design = sum(r["seconds"] for r in res.rows) / len(res.rows)
        figures["serial"] = {"seconds": wall, "designs_per_second": n / wall}
        figures["design_seconds"] = per_design
        out(f"  serial:     {n / wall:9.1f} designs/s  ({wall:.2f} s; a design's own evaluation {per_design * 1e3:.2f} ms, "
            f"{100 * per_design * n / wall:.0f} % of the wall time)")
        rows = (tmp / "serial" / "results.csv").read_text().splitlines()
        figures["row_bytes"] = sum(len(r) + 1 for r in rows[1:]) / (len(rows) - 1)
        figures["columns"] = len(res.columns)
        if dask:
            from dask.distributed import Client, LocalCluster

            rate1 = None
            for k in workers:
                t0 = time.perf_counter()
                cluster = LocalCluster(n_workers=k, threads_per_worker=1, processes=True, dashboard_address=None)
                client = Client(cluster)
                start = time.perf_counter() - t0
                try:
                    client.run(_warm, st)  # each worker's context, outside the timing
                    wall, dres = _timed_run(st, tmp / f"dask{k}", client=client)
                    rate = n / wall
                    rate1 = rate if k == 1 else rate1
                    eff = rate / (k * rate1) if rate1 else float("nan")
                    # the workers' time in the designs' own evaluation: what is left of k x wall went to
                    # scheduling, transfer, writing and waiting (on a shared machine: to other work)
                    busy = sum(r["seconds"] for r in dres.rows) / (k * wall)
                    figures[f"workers_{k}"] = {"seconds": wall, "designs_per_second": rate, "efficiency": eff,
                                               "busy": busy, "cluster_start_seconds": start}
                    out(f"  {k} worker{'s' if k > 1 else ' '}:  {rate:9.1f} designs/s  ({wall:.2f} s; efficiency "
                        f"{eff:.2f} per worker against 1 worker; workers busy with designs {100 * busy:.0f} % of "
                        f"the time; cluster start {start:.1f} s)")
                    if k == max(workers):
                        few = min(n, 200)
                        small = _study(tmp, few, 1)
                        big = _study(tmp, few, max(1, few // 2))
                        client.run(_warm, small)
                        w1, _ = _timed_run(small, tmp / "c1", client=client)
                        client.run(_warm, big)
                        w2, _ = _timed_run(big, tmp / "c2", client=client)
                        m = len(DesignSpace(small))
                        per_task = (w1 - w2) / (m - 2)
                        figures["task_overhead_seconds"] = per_task
                        out(f"  per task:   {per_task * 1e3:9.2f} ms of overhead ({m} designs in {m} tasks: {w1:.2f} s, "
                            f"in 2 tasks: {w2:.2f} s; scheduling, transfer, one file per chunk)")
                finally:
                    client.close()
                    cluster.close()
        out(f"  row:        {figures['row_bytes']:9.0f} bytes of CSV per design ({figures['columns']} columns)")
        if cycles:
            from .reader import parse_study

            text = STUDY.format(chunk=cycles, size=1).split("[[task]]")[0] + (
                '[[task]]\nname = "cycle"\ntype = "cycle"\nN = [4, 10, 4]\nmax_iter = 150\n')
            cst = parse_study(text, source=str(tmp / "cycle.toml"))
            from .evaluate import evaluate_design

            ctx = context(cst)
            times = []
            for i in range(min(cycles, len(ctx.space))):
                times.append(evaluate_design(ctx, i, ctx.space[i])["seconds"])
            figures["cycle_design_seconds"] = sum(times) / len(times)
            out(f"  cycle:      {figures['cycle_design_seconds']:9.3f} s per design (mean of {len(times)}; "
                f"the Robot with the design's numbers and two IPOPT solves of N = (4, 10, 4))")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return figures


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="scara-sym bench-sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("--designs", type=int, default=2000, help="designs of the sizing study (default 2000)")
    p.add_argument("--chunk", type=int, default=50, help="designs per chunk (default 50)")
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="LocalCluster sizes (default 1 2)")
    p.add_argument("--cycles", type=int, default=0, help="also time this many cycle designs (default 0)")
    p.add_argument("--no-dask", dest="dask", action="store_false", help="serial only")
    p.add_argument("--json", metavar="PATH", help="write the figures as JSON")
    args = p.parse_args(argv)
    figures = bench_study(args.designs, args.chunk, tuple(args.workers), args.cycles, args.dask)
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=1) + "\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
