"""`scara-sym bench-sweep` (alias `bench-study`): what a design costs and how a sweep scales, in one run.

    scara-sym bench-sweep [--designs N] [--chunk C] [--workers 1 2] [--cycles K] [--json PATH] [--no-dask]

A sizing study of N designs (the shipped scara_sym/studies/bench_sizing.toml: the tutorial's
SCARA, motors and gears on q1 and q2, payloads and a sampled mass of link 2, one joint motion and
one work area: about 5 ms of work per design) is run serially, then on LocalClusters of 1 and 2
worker processes (their start timed apart; one thread each, native thread pools at one thread),
each into a fresh results folder. Printed per run, with the machine's load average: designs per
second, the scaling efficiency against one worker (rate_k / (k rate_1)) and the share of the
workers' time spent in the designs' own evaluation (the rest: scheduling, transfer, writing, and
on a shared machine other work); Dask's overhead per task (the same designs in chunks of 1 and
of C: the difference over the difference of task counts), the size of a row in the CSV; and the
cost of a minimum-time cycle design before and after (--cycles K, default 8: the first K designs
of motor_gear.toml with a fresh pick_and_place_cycle each, then with the task's CycleProblem
built once). docs/scaling.md works out a 10^6-design study from these figures. The figures are
only as quiet as the machine: read the ratios of one run, and the load beside them.
"""
from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from .designs import DesignSpace

__all__ = ["main", "bench_study", "bench_sweep", "STUDY_NAME"]

#: the shipped study file the bench runs (scara_sym/studies/), its chunk and sample size set here
STUDY_NAME = "bench_sizing"

#: designs per sample row of the bench study: 4 payloads x (2 x 3) x (2 x 2) choices
PER_ROW = 4 * 6 * 4


def _study(folder: Path, designs: int, chunk: int):
    from .reader import read_study

    from . import shipped_studies
    from .overrides import set_values

    size = max(1, round(designs / PER_ROW))
    path = folder / f"bench_{size}_{chunk}.toml"
    text = shipped_studies()[STUDY_NAME].read_text(encoding="utf-8")
    path.write_text(set_values(text, {"study.chunk": chunk, "sample.size": size}), encoding="utf-8")
    return read_study(path)


def load_average() -> float:
    """The machine's 1-minute load average (nan where the system does not give one): printed with
    each figure, since on a shared machine it says how much of the cores the run had."""
    import os

    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return float("nan")


def _cpu() -> float:
    """This process's CPU time [s], all threads (what a worker spent, whatever the load)."""
    return time.process_time()


def _warm(study) -> None:
    """Build the study's context in a worker (outside the timed run)."""
    from .evaluate import context

    context(study)


def _timed_run(study, out: Path, **kw) -> tuple[float, object]:
    from .runner import run

    t0 = time.perf_counter()
    res = run(study, out, progress=False, **kw)
    return time.perf_counter() - t0, res


def bench_sweep(designs: int = 4000, chunk: int = 200, workers=(1, 2), cycles: int = 0, dask: bool = True,
                out=print) -> dict:
    """Run the measurements; returns the figures (also printed through `out`)."""
    from .evaluate import context

    tmp = Path(tempfile.mkdtemp(prefix="scara-sym-bench-sweep-"))
    figures: dict = {}
    try:
        st = _study(tmp, designs, chunk)
        n = len(DesignSpace(st))
        t0 = time.perf_counter()
        context(st)
        figures["context_seconds"] = time.perf_counter() - t0
        out(f"bench-sweep: {n} designs of a sizing study (one motion, one work area), chunks of {chunk}")
        out(f"  context (robot, parametric inverse dynamics, the motion, the work area): "
            f"{figures['context_seconds']:.3f} s, once per process")
        c0 = _cpu()
        wall, res = _timed_run(st, tmp / "serial")
        cpu1 = (_cpu() - c0) / n
        per_design = sum(r["seconds"] for r in res.rows) / len(res.rows)
        figures["serial"] = {"seconds": wall, "designs_per_second": n / wall, "load": load_average(),
                             "cpu_per_design": cpu1}
        figures["design_seconds"] = per_design
        out(f"  serial:     {n / wall:9.1f} designs/s  ({wall:.2f} s; a design's own evaluation {per_design * 1e3:.2f} ms, "
            f"{100 * per_design * n / wall:.0f} % of the wall time; CPU {cpu1 * 1e3:.2f} ms per design; "
            f"load {figures['serial']['load']:.2f})")
        rows = (tmp / "serial" / "results.csv").read_text().splitlines()
        figures["row_bytes"] = sum(len(r) + 1 for r in rows[1:]) / (len(rows) - 1)
        figures["columns"] = len(res.columns)
        if dask:
            from dask.distributed import Client

            from .runner import local_cluster

            rate1 = None
            for k in workers:
                t0 = time.perf_counter()
                cluster = local_cluster(k)
                client = Client(cluster)
                start = time.perf_counter() - t0
                try:
                    client.run(_warm, st)  # each worker's context, outside the timing
                    w0, c0 = client.run(_cpu), _cpu()
                    wall, dres = _timed_run(st, tmp / f"dask{k}", client=client)
                    w1, c1 = client.run(_cpu), _cpu()
                    # CPU per design in the workers and in this process (the client and, for a
                    # LocalCluster, the scheduler): against the serial CPU per design, the share of
                    # the work that is ours to lose, whatever else the machine runs
                    cpu_w = sum(w1[a] - w0[a] for a in w1) / n
                    cpu_c = (c1 - c0) / n
                    cpu_eff = cpu1 / (cpu_w + cpu_c)
                    rate = n / wall
                    rate1 = rate if k == 1 else rate1
                    eff = rate / (k * rate1) if rate1 else float("nan")
                    # the workers' time in the designs' own evaluation: what is left of k x wall went to
                    # scheduling, transfer, writing and waiting (on a shared machine: to other work)
                    busy = sum(r["seconds"] for r in dres.rows) / (k * wall)
                    figures[f"workers_{k}"] = {"seconds": wall, "designs_per_second": rate, "efficiency": eff,
                                               "busy": busy, "cluster_start_seconds": start,
                                               "load": load_average(), "cpu_workers_per_design": cpu_w,
                                               "cpu_client_per_design": cpu_c, "cpu_efficiency": cpu_eff}
                    out(f"  {k} worker{'s' if k > 1 else ' '}:  {rate:9.1f} designs/s  ({wall:.2f} s; efficiency "
                        f"{eff:.2f} per worker against 1 worker; workers busy with designs {100 * busy:.0f} % of "
                        f"the time; cluster start {start:.1f} s; load {load_average():.2f})")
                    out(f"              CPU per design {cpu_w * 1e3:.2f} ms in the workers + {cpu_c * 1e3:.2f} ms in the "
                        f"client and scheduler: {cpu_eff:.2f} of the serial run's CPU efficiency")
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
                            f"in 2 tasks: {w2:.2f} s; scheduling, transfer, one file per chunk; load {load_average():.2f})")
                finally:
                    client.close()
                    cluster.close()
        out(f"  row:        {figures['row_bytes']:9.0f} bytes of CSV per design ({figures['columns']} columns)")
        if cycles:
            figures.update(bench_cycles(cycles, out))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return figures


def bench_cycles(count: int, out=print) -> dict:
    """A cycle design's cost, before and after: the first `count` designs of the shipped motor_gear
    study (the standard cycle in minimum time, a motion, a work area), each evaluated with a fresh
    pick_and_place_cycle (a Robot with the design's numbers, two transcriptions, two IPOPT
    solvers: the way before) and with the task's CycleProblem (built once; one solve per half)."""
    from . import shipped_studies
    from .evaluate import context, evaluate_design
    from .reader import read_study

    st = read_study(shipped_studies()["motor_gear"])
    ctx = context(st)
    k = min(count, len(ctx.space))
    cycle = next(t for t in st.tasks if t.type == "cycle")
    t0 = time.perf_counter()
    problem = ctx.cycle_problem(cycle)
    build = time.perf_counter() - t0
    figures, rows, spent = {"cycle_build_seconds": build}, {False: [], True: []}, {False: 0.0, True: 0.0}
    ctx.new_chunk()
    for i in range(k):  # fresh and reused in turn, design by design: the machine's load drifts for both alike
        for reuse in (False, True):
            ctx.reuse_cycles = reuse
            t0 = time.perf_counter()
            rows[reuse].append(evaluate_design(ctx, i, ctx.space[i]))
            spent[reuse] += time.perf_counter() - t0
    for reuse in (False, True):
        figures["cycle_design_seconds" + ("_reused" if reuse else "")] = spent[reuse] / k
    figures["cycle_load"] = figures["cycle_load_reused"] = load_average()
    ctx.reuse_cycles = True
    same = sum(a["status"] == b["status"] for a, b in zip(rows[False], rows[True]))
    dt = [abs(a["cycle_time"] / b["cycle_time"] - 1) for a, b in zip(rows[False], rows[True])
          if a["cycle_time"] == a["cycle_time"] and b["cycle_time"] == b["cycle_time"]]
    before, after = figures["cycle_design_seconds"], figures["cycle_design_seconds_reused"]
    figures["cycle_speedup"] = before / after
    out(f"  cycle:      {before:9.3f} s per design fresh (a Robot with the design's numbers, two transcriptions "
        f"and IPOPT solvers, two solves), mean of the first {k} designs of motor_gear; load "
        f"{figures['cycle_load']:.2f}")
    out(f"              {after:9.3f} s per design reused (one CycleProblem, built once in {build:.2f} s"
        f"{'' if problem is not None else ' - not available, fresh solves'}; one solve per half, warm-started "
        f"from the chunk's previous design): {before / after:.2f}x; load {figures['cycle_load_reused']:.2f}")
    out(f"              same status in {same} of {k} designs; cycle times of both solved agree to "
        f"{max(dt, default=float('nan')):.1e} (relative)")
    return figures


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="scara-sym bench-sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("--designs", type=int, default=4000, help="designs of the sizing study (default 4000)")
    p.add_argument("--chunk", type=int, default=200, help="designs per chunk (default 200: 20 chunks per worker "
                                                          "of 2 for the default designs)")
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="LocalCluster sizes (default 1 2)")
    p.add_argument("--cycles", type=int, default=8, help="time this many cycle designs, fresh and reused "
                                                         "(default 8; 0: none)")
    p.add_argument("--no-dask", dest="dask", action="store_false", help="serial only")
    p.add_argument("--json", metavar="PATH", help="write the figures as JSON")
    args = p.parse_args(argv)
    figures = bench_sweep(args.designs, args.chunk, tuple(args.workers), args.cycles, args.dask)
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=1) + "\n")
    return 0


#: the name the bench had before `bench-sweep` (the same function)
bench_study = bench_sweep


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
