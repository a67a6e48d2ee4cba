"""Minimum time along a given path against TOPP-RA (`scara-sym bench-topp`).

    scara-sym bench-topp                       # 100 and 1000 grid points, best of 7
    scara-sym bench-topp --grid 100 400 1000 --repeat 15 --json docs/bench/topp.json

The path: a cubic spline through four configurations of the tutorial's SCARA (PATH), built once by
toppra (toppra.SplineInterpolator) and given to both solvers as the same callables (scara-sym
reads it as an object with q(s), dq(s), ddq(s)). The limits: each joint's speed max_speed / |G|
and torque peak_torque |G| from the robot file. The robot: the tutorial's SCARA with its rotor
inertia but without viscous friction (B = 0): toppra's torque constraint has no term in sd, so
that is the model both can express. Both use the same grid and the same discretisation
(interpolation: every limit at both ends of each interval).

Per grid size: the durations (and their relative difference), and the wall-clock time of one
whole solve, from the path and the limits to the speed profile: for scara-sym,
time_optimal_path(..., check=False) (the path evaluated on the grid, the dynamics in batch calls,
the reachability passes); for toppra, building its two constraints and its TOPPRA instance and
compute_parameterization with its Cython seidel solver (its torque constraint calls the robot's
inverse_dynamics at every grid point, 3 calls per point, as toppra asks). Best of `repeat`,
interleaved (scara_sym.bench.timing). Then the check of scara-sym's answer at the finest grid:
the limits at 9 samples across every interval and the CVODES re-simulation of its torques. Then
the same path with the robot file's viscous friction, which toppra cannot express (method "nlp"):
how much the friction changes the optimal duration.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .timing import best_times

__all__ = ["PATH", "measure", "format_report", "main"]

#: the joint configurations the path passes [rad, rad, m, rad], at s = 0, 1/3, 2/3, 1
PATH = np.array([[0.0, 0.0, 0.05, 0.0], [0.5, -0.3, 0.1, 0.4], [1.0, -0.6, 0.12, 0.9], [1.4, -0.9, 0.15, 1.2]])


def _toppra_solver(robot, spline, grid):
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    vl = np.array([[-j.motor.joint_speed_limit, j.motor.joint_speed_limit] for j in robot.spec.joints])
    tl = np.array([[-j.motor.joint_torque_limit, j.motor.joint_torque_limit] for j in robot.spec.joints])

    def solve():
        cons = [constraint.JointVelocityConstraint(vl),
                constraint.JointTorqueConstraint(robot.inverse_dynamics, tl, np.zeros(robot.n),
                                                 discretization_scheme=constraint.DiscretizationType.Interpolation)]
        inst = algo.TOPPRA(cons, spline, gridpoints=grid, solver_wrapper="seidel")
        return inst.compute_parameterization(0, 0)[1]

    return solve


def measure(grids=(100, 1000), repeat: int = 7, robot=None) -> dict:
    """The comparison as a dict: rows (per grid size: points, durations, times), check, friction."""
    import logging

    import toppra

    import scara_sym
    from ..optimize import CallablePath, time_optimal_path

    logging.getLogger("toppra").setLevel(logging.WARNING)
    base = scara_sym.load() if robot is None else robot
    rigid = base.with_params(**{f"B_{i + 1}": 0.0 for i in range(base.n)}, label="no viscous friction")
    spline = toppra.SplineInterpolator(np.linspace(0.0, 1.0, len(PATH)), PATH)
    path = CallablePath(lambda s: spline(s, 0), lambda s: spline(s, 1), lambda s: spline(s, 2), spline.path_interval)
    rows = []
    for K in grids:
        grid = np.linspace(0.0, 1.0, int(K))
        ours = lambda g=grid: time_optimal_path(rigid, path, grid=g, check=False)  # noqa: E731
        theirs = _toppra_solver(rigid, spline, grid)
        times = best_times({"scara-sym": ours, "toppra": theirs}, repeat, 0.05)
        res = ours()
        sd = theirs()
        T_ref = float(np.sum(2 * np.diff(grid) / (sd[1:] + sd[:-1])))
        rows.append({"points": int(K), "duration": res.duration, "toppra_duration": T_ref,
                     "relative_difference": (res.duration - T_ref) / T_ref, "time": times["scara-sym"][0],
                     "toppra_time": times["toppra"][0], "ratio": times["toppra"][0] / times["scara-sym"][0]})
    finest = int(max(grids))
    checked = time_optimal_path(rigid, path, grid=np.linspace(0.0, 1.0, finest))
    worst = {k: {"amount": v.amount, "unit": v.unit, "limit": v.limit, "ok": v.ok} for k, v in checked.violations.items()}
    check = {"points": finest, "violations": worst, "resim_deviation": checked.resim.max_deviation,
             "resim_ok": checked.resim.ok, "where": next(iter(checked.violations.values())).where}
    fr = time_optimal_path(base, path, grid=np.linspace(0.0, 1.0, finest))
    friction = {"points": finest, "duration": fr.duration, "without": checked.duration,
                "change": (fr.duration - checked.duration) / checked.duration, "method": fr.method,
                "status": fr.status, "solve_time": fr.solve_time, "friction": fr.friction,
                "resim_deviation": fr.resim.max_deviation, "torque_excess": fr.violations["torque"].amount}
    return {"robot": rigid.name, "path": PATH.tolist(), "rows": rows, "check": check, "friction": friction}


def format_report(m: dict) -> str:
    lines = [f"scara-sym bench-topp: minimum time along a fixed path, {m['robot']} (rotor inertia, no viscous friction),",
             "  a cubic spline through 4 configurations, speed max_speed/|G| and torque peak_torque |G|; both solvers",
             "  get the same callables, grid and discretisation (interpolation); times: one whole solve, best of the",
             "  repeats, interleaved (ratio: toppra's time over scara-sym's; > 1: scara-sym faster)",
             f"{'points':>7}{'duration [s]':>15}{'toppra [s]':>14}{'difference':>12}{'time [ms]':>11}"
             f"{'toppra [ms]':>13}{'ratio':>8}"]
    for r in m["rows"]:
        lines.append(f"{r['points']:>7}{r['duration']:>15.7f}{r['toppra_duration']:>14.7f}"
                     f"{100 * r['relative_difference']:>11.1e}%{1e3 * r['time']:>11.3f}{1e3 * r['toppra_time']:>13.3f}"
                     f"{r['ratio']:>8.2f}")
    c = m["check"]
    parts = [f"{k} {'kept' if v['ok'] else 'over by %.3g %s (%.2g %%)' % (v['amount'], v['unit'], 100 * v['amount'] / abs(v['limit'] or 1))}"
             for k, v in c["violations"].items()]
    lines.append(f"check of scara-sym's answer at {c['points']} points ({c['where']}): " + ", ".join(parts)
                 + f"; CVODES re-simulation max |q_sim - q| = {c['resim_deviation']:.2g}"
                 + (" (ok)" if c["resim_ok"] else " (NOT within tolerance)"))
    f = m["friction"]
    lines.append(f"with the robot file's friction ({f['friction']}; toppra cannot express it), {f['points']} points: "
                 f"{f['duration']:.6f} s against {f['without']:.6f} s without: {100 * f['change']:+.3f} % "
                 f"({f['method']}, {f['status']}, {1e3 * f['solve_time']:.0f} ms; torque excess between grid points "
                 f"{f['torque_excess']:.3g} N m; re-simulation {f['resim_deviation']:.2g})")
    return "\n".join(lines)


def main(argv=None) -> int:
    """`scara-sym bench-topp [--grid 100 1000] [--repeat R] [--json PATH]`: print the comparison; 0 when
    every duration agrees with toppra's to 0.5 %, or is shorter."""
    ap = argparse.ArgumentParser(prog="scara-sym bench-topp",
                                 description="Minimum time along a fixed path: scara-sym's time_optimal_path against "
                                             "TOPP-RA (toppra) on the same path, limits and grid.")
    ap.add_argument("--grid", type=int, nargs="+", default=[100, 1000], help="grid points (default 100 1000)")
    ap.add_argument("--repeat", type=int, default=7, help="timing repeats, the best kept (default 7)")
    ap.add_argument("--json", metavar="PATH", help="also save the figures as JSON")
    args = ap.parse_args(argv)
    if any(K < 3 for K in args.grid):
        print("scara-sym bench-topp: every grid needs at least 3 points", file=sys.stderr)
        return 2
    import importlib.util

    if importlib.util.find_spec("toppra") is None:
        print("scara-sym bench-topp: needs toppra (pip install 'scara-sym[bench]')", file=sys.stderr)
        return 2
    m = measure(args.grid, args.repeat)
    print(format_report(m))
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(m, indent=2) + "\n", encoding="utf-8")
    agree = all(r["relative_difference"] <= 0.005 for r in m["rows"])
    return 0 if agree else 1
