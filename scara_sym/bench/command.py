"""`scara-sym bench`: the command line of the benchmark (print the table; save JSON and PNG)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .chart import save_chart
from .operations import FULL, QUICK, measure
from .report import format_table
from .rows import AGREE_TOL, MACHINE_NOTE

__all__ = ["main"]


def main(argv=None) -> int:
    """`scara-sym bench [--robot PATH] [--quick] [--json PATH] [--png PATH] ...`: print the table; 0 on success."""
    from ..errors import ScaraSymError

    ap = argparse.ArgumentParser(
        prog="scara-sym bench",
        description="Time scara-sym's fk, jacobian, mass matrix, dynamics and IK (one call and a 10,000-point "
                    "batch) and a 5 s closed-loop simulation against Pinocchio (optional: pip install pin) and "
                    "roboticstoolbox-python (optional: pip install roboticstoolbox-python). " + MACHINE_NOTE)
    ap.add_argument("--robot", metavar="PATH", help="robot file or generated folder (default: the tutorial's SCARA)")
    ap.add_argument("--quick", action="store_true", help="a fast, rougher run (fewer repeats, shorter loops, "
                                                         f"{QUICK['points']}-point batches)")
    ap.add_argument("--json", metavar="PATH", help="also save the results and the table as JSON")
    ap.add_argument("--png", metavar="PATH", help="also save a chart of the times and the ratios as PNG")
    ap.add_argument("--points", type=int, metavar="N", help=f"batch size (default {FULL['points']}, "
                                                           f"--quick {QUICK['points']})")
    ap.add_argument("--repeat", type=int, metavar="R", help=f"repeats per measurement, the best is kept "
                                                           f"(default {FULL['repeat']}, --quick {QUICK['repeat']})")
    ap.add_argument("--no-pinocchio", action="store_true", help="leave Pinocchio out even when installed")
    ap.add_argument("--no-rtb", action="store_true", help="leave roboticstoolbox-python out even when installed")
    ap.add_argument("--no-sim", action="store_true", help="leave the closed-loop simulation row out")
    ap.add_argument("--cpp", action="store_true", help="also time Pinocchio's C++ rnea, crba and aba in a C++ loop "
                                                       "(scara_sym.bench.cpp; built once against the pin package)")
    ap.add_argument("--verbose", "-v", action="store_true", help="print each measurement as it is taken")
    args = ap.parse_args(argv)
    if (args.points is not None and args.points < 1) or (args.repeat is not None and args.repeat < 1):
        ap.error("--points and --repeat must be at least 1")

    progress = (lambda line: print(line, file=sys.stderr, flush=True)) if args.verbose else None
    print(f"scara-sym bench: measuring{' (quick)' if args.quick else ' (30-60 s on a quiet machine)'}...", file=sys.stderr,
          flush=True)
    try:
        if args.cpp:  # loaded once: the C++ loop's model comes from the same Robot
            import scara_sym

            args.robot = scara_sym.load(args.robot)
        res = measure(args.robot, quick=args.quick, points=args.points, repeat=args.repeat,
                      pinocchio=not args.no_pinocchio, rtb=not args.no_rtb, sim=not args.no_sim, progress=progress)
    except ScaraSymError as e:
        print(f"scara-sym bench: {e}", file=sys.stderr)
        return 2
    table = format_table(res)
    if args.cpp:
        table += "\n" + cpp_lines(res, args.robot, args.points or (QUICK if args.quick else FULL)["points"], progress)
    res["table"] = table
    print(table)
    rc = 0
    for key, who in (("max_rel_diff", "Pinocchio"), ("rtb_max_rel_diff", "roboticstoolbox-python")):
        bad = [f"{r['kind']} {r['quantity']} ({r[key]:.1e})" for r in res["rows"]
               if r[key] is not None and r[key] > AGREE_TOL]
        if bad:
            print(f"scara-sym bench: WARNING: scara-sym and {who} disagree on " + ", ".join(bad)
                  + "; the comparison is not of the same quantity", file=sys.stderr)
            rc = 1
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
        print(f"results saved to {path}", file=sys.stderr)
    if args.png:
        print(f"chart saved to {save_chart(res, args.png)}", file=sys.stderr)
    return rc


def cpp_lines(res: dict, robot, points: int, progress) -> str:
    """The C++ loop's figures (scara_sym.bench.cpp) against scara-sym's batches of the same run, as text;
    kept in res["cpp"]."""
    import scara_sym

    from .cpp import cpp_loop
    from .pinocchio_model import build_model

    try:
        import pinocchio as pin
    except ImportError:
        res["cpp"] = {"why": "Pinocchio is not installed (pip install pin)"}
        return "pinocchio C++ loop: not measured: " + res["cpp"]["why"]
    r = scara_sym.load(robot) if not hasattr(robot, "spec") else robot
    got = cpp_loop(build_model(r.spec, pin).model, points=points, progress=progress)
    res["cpp"] = got
    if "why" in got:
        return f"pinocchio C++ loop: not measured: {got['why']}"
    ours = {row["quantity"]: row["scara_sym_us"] for row in res["rows"] if row["kind"] == "batch"}
    lines = [f"pinocchio C++ loop ({got['compiler']}, -O3), {got['points']} random states, us per point; "
             "scara-sym's batch of this run beside it (ratio = scara-sym / C++; <= 3 is the aim):"]
    for ours_name, algo in (("inverse_dynamics", "rnea"), ("mass_matrix", "crba"), ("forward_dynamics", "aba")):
        mine = ours.get(ours_name)
        ratio = f"{mine / got[algo]:.2f}" if mine else "-"
        lines.append(f"  {algo:<6} {got[algo]:8.3f}   scara-sym {ours_name:<17} {mine if mine else float('nan'):8.3f}   "
                     f"ratio {ratio}")
    lines.append("  (scara-sym's torques include the motor friction and rotor terms, Pinocchio's C++ rnea the "
                 "armature only; Pinocchio's crba fills the upper triangle.)")
    return "\n".join(lines)
