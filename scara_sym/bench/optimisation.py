"""How fast the trajectory optimiser is: minimum time of the tutorial's example-4 move for N = 50, 100, 200.

    python -m scara_sym.bench_opt                         # N = 50, 100, 200, both transcriptions
    python -m scara_sym.bench_opt --N 50 100 --method shooting --repeat 3
    python -m scara_sym.bench_opt --json out.json

The move is the tutorial's example 4, from [0, 0, 0, 0] to [pi/2, -pi/4, 0.1, pi/2], on the
default robot under its motor limits (scara_sym.optimize.optimal_trajectory, objective "time",
IPOPT with MUMPS, silent). Per N and transcription: IPOPT's wall-clock solve time (best of
`repeat`), the transcription and derivative build time, the iteration count, the duration found,
and the largest deviation of the CVODES re-simulation of the optimal torques from the optimal q.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

__all__ = ["measure", "format_table", "main", "Q0", "Q1"]

Q0 = np.zeros(4)
Q1 = np.array([math.pi / 2, -math.pi / 4, 0.1, math.pi / 2])


def measure(Ns=(50, 100, 200), methods=("shooting", "collocation"), repeat: int = 1, robot=None) -> list[dict]:
    """One row per (method, N): N, method, solve_time, build_time [s], iterations, duration [s], status,
    resim_deviation [rad or m], peak torque utilisation (max |tau| / tau_max over the joints)."""
    import scara_sym
    from ..optimize import optimal_trajectory

    robot = scara_sym.load() if robot is None else robot
    rows = []
    for method in methods:
        for N in Ns:
            best = None
            for _ in range(max(1, repeat)):
                res = optimal_trajectory(robot, Q0, Q1, "time", N=int(N), method=method, verbose=False)
                if best is None or res.solve_time < best.solve_time:
                    best = res
            rows.append({"N": int(N), "method": method, "solve_time": best.solve_time, "build_time": best.build_time,
                         "iterations": best.iterations, "duration": best.duration, "status": best.status,
                         "resim_deviation": best.resim.max_deviation if best.resim else None,
                         "peak_utilisation": float(best.torque_utilisation().max())})
    return rows


def format_table(rows: list[dict]) -> str:
    lines = ["scara-sym bench-opt: minimum time of the tutorial's example-4 move [0,0,0,0] -> [pi/2,-pi/4,0.1,pi/2]",
             f"{'method':<12}{'N':>5}{'solve [s]':>11}{'build [s]':>11}{'iterations':>12}{'duration [s]':>14}"
             f"{'resim dev':>11}  status"]
    for r in rows:
        dev = "-" if r["resim_deviation"] is None else f"{r['resim_deviation']:.1e}"
        lines.append(f"{r['method']:<12}{r['N']:>5}{r['solve_time']:>11.3f}{r['build_time']:>11.3f}"
                     f"{r['iterations']:>12d}{r['duration']:>14.6f}{dev:>11}  {r['status']}")
    return "\n".join(lines)


def main(argv=None) -> int:
    """`python -m scara_sym.bench_opt [--N 50 100 200] [--method shooting|collocation|both] [--repeat R]
    [--json PATH]`: print the table; 0 when every solve succeeded."""
    ap = argparse.ArgumentParser(prog="scara-sym bench-opt", description="Solve times of the minimum-time "
                                 "optimisation of the tutorial's example-4 move for several N.")
    ap.add_argument("--N", type=int, nargs="+", default=[50, 100, 200],
                    help="numbers of intervals (default 50 100 200)")
    ap.add_argument("--method", choices=("shooting", "collocation", "both"), default="both",
                    help="transcription (default both)")
    ap.add_argument("--repeat", type=int, default=1, help="solves per row, the fastest kept (default 1)")
    ap.add_argument("--json", metavar="PATH", help="also save the rows as JSON")
    args = ap.parse_args(argv)
    from ..errors import ScaraSymError

    methods = ("shooting", "collocation") if args.method == "both" else (args.method,)
    if any(N < 2 for N in args.N):
        print("scara-sym bench-opt: every N must be >= 2", file=sys.stderr)
        return 2
    try:
        rows = measure(args.N, methods, args.repeat)
    except ScaraSymError as e:
        print(f"scara-sym bench-opt: {e}", file=sys.stderr)
        return 2
    print(format_table(rows))
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(rows, indent=2) + "\n", encoding="utf-8")
    return 0 if all(r["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level") for r in rows) else 1
