"""The `scara-sym` command line (also `python -m scara_sym`).

    scara-sym derive                    re-derive the default robot into the package's generated/
    scara-sym derive ROBOT.toml -o DIR  derive a robot file into DIR
    scara-sym info [ROBOT]              print a robot's D-H table and parameters
    scara-sym demo [-o DIR]             the tutorial's examples 1, 2, 6; plots into DIR
    scara-sym bench [ARGS...]           the benchmark (scara_sym.bench), ARGS passed through
    scara-sym bench-sim [ARGS...]       the closed-loop simulation benchmark (scara_sym.bench_sim)
    scara-sym bench-opt [ARGS...]       trajectory-optimisation solve times (scara_sym.bench_opt)
    scara-sym notebooks [ARGS...]       regenerate the notebooks' stored outputs (scara_sym.notebooks)

Errors scara-sym raises on purpose (ScaraSymError) print as one line
"scara-sym: error: <message>" on stderr with exit status 2, without a traceback.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .errors import ScaraSymError

PROG = "scara-sym"


def _one_line(msg: str) -> str:
    return " ".join(str(msg).split())


def _error(msg: str) -> int:
    print(f"{PROG}: error: {_one_line(msg)}", file=sys.stderr, flush=True)
    return 2


def _progress(msg: str) -> None:
    print(f"  [derive] {msg}", file=sys.stderr, flush=True)


def _default_generated_dir() -> Path:
    """The package's folder of the default robot's generated code."""
    import scara_sym.generated

    from .robot import DEFAULT_ROBOT

    return Path(scara_sym.generated.__file__).resolve().parent / DEFAULT_ROBOT


# -- subcommands --------------------------------------------------------------------------------

def cmd_derive(args) -> int:
    from .robot import default_robot_file

    if args.robot is None:
        robot_file = default_robot_file()
        if args.out is None:
            out_dir = _default_generated_dir()
            command = "scara-sym derive"  # as in the committed manifest: the files stay byte-identical
        else:
            out_dir = Path(args.out)
            command = f"scara-sym derive -o {args.out}"
    else:
        robot_file = Path(args.robot)
        if args.out is None:
            from .derive.robot_file import read_robot

            out_dir = Path("generated") / read_robot(robot_file).name
            command = f"scara-sym derive {args.robot}"
        else:
            out_dir = Path(args.out)
            command = f"scara-sym derive {args.robot} -o {args.out}"
    from .derive.pipeline import derive_file

    t0 = time.perf_counter()
    manifest = derive_file(robot_file, out_dir, command=command, progress=_progress)
    wall = time.perf_counter() - t0
    print(f"{manifest['robot']} ({manifest['joint_types']}) from {robot_file} -> {out_dir}")
    print("CasADi instructions per Function (numbers folded in / parametric):")
    par = manifest.get("instructions_parametric", {})
    width = max(map(len, manifest["instructions"]))
    for name, count in manifest["instructions"].items():
        print(f"  {name:<{width}}  {count:6d}  {par.get(name, '-'):>6}")
    print(f"parameter groups: {manifest.get('parameter_groups', '-')}")
    print(f"derivation {manifest['derivation_seconds']:.2f} s (symbolic stages), {wall:.2f} s in all")
    return 0


def cmd_info(args) -> int:
    from .display import describe
    from .robot import load

    robot = load(args.robot)
    print(describe(robot))
    if robot.folder is not None:
        print(f"\ngenerated code: {robot.folder}")
        equations = robot.folder / "equations.md"
        if equations.is_file():
            print(f"closed forms (LaTeX): {equations}")
        regen = robot.manifest.get("regenerate")
        if regen:
            print(f"regenerate with: {regen}")
    return 0


def cmd_demo(args) -> int:
    from . import demo

    demo.run(args.out)
    return 0


#: commands whose arguments all go to another module's main(argv)
PASS_THROUGH = {"bench": "bench", "bench-sim": "bench_sim", "bench-opt": "bench_opt", "notebooks": "notebooks"}


def cmd_pass_through(command: str, argv: list[str]) -> int:
    import importlib

    module = f"scara_sym.{PASS_THROUGH[command]}"
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name == module:
            return _error(f"`{command}` is not available in this installation (module {module} is missing)")
        return _error(f"`{command}` needs the module {e.name!r}; install it with: pip install 'scara-sym[bench]'")
    return int(mod.main(list(argv)) or 0)


# -- parser ---------------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Closed-form robot kinematics and dynamics derived with sympy, compiled to CasADi Functions.")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser(
        "derive", help="derive a robot file's kinematics and dynamics and write the generated code",
        description="Derive a robot file and write its generated folder (Python module, C source and header, "
                    "equations.md, manifest.json, a copy of the robot file). Without ROBOT, re-derive the default "
                    "robot (the tutorial's SCARA) into the package's generated/scara_tutorial/; nothing changes when "
                    "nothing changed. Progress is shown on stderr.")
    p.add_argument("robot", nargs="?", metavar="ROBOT.toml", help="the robot file (default: the tutorial's SCARA)")
    p.add_argument("-o", "--out", metavar="DIR",
                   help="output folder (default: ./generated/<robot name> for a robot file; the package's "
                        "generated/scara_tutorial/ for the default robot)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("info", help="print a robot's D-H table and dynamic parameters",
                       description="Print the D-H table, the dynamic parameters and the reflected rotor inertia of a "
                                   "robot: a robot file (derived on first use, cached), a generated folder, or "
                                   "nothing for the default robot.")
    p.add_argument("robot", nargs="?", metavar="ROBOT",
                   help="robot file, generated folder, or the name of a shipped robot (puma560, ur20, scara_tutorial; "
                        "default: the tutorial's SCARA)")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("demo", help="run the tutorial's examples and write the plots",
                       description="Run the tutorial's examples on the default robot: the model (1), forward "
                                   "kinematics (2), inverse kinematics (3), the quintic (4), the Cartesian line (5), "
                                   "inverse dynamics and motor sizing (6), the PD simulation and better controllers "
                                   "(7), the workspace (8); print the figures and write the plots.")
    p.add_argument("-o", "--out", metavar="DIR", default="demo_out", help="folder for the plots (default: ./demo_out)")
    p.set_defaults(func=cmd_demo)

    sub.add_parser("bench", add_help=False, help="time the generated Functions (arguments go to the benchmark; "
                                                 "`scara-sym bench --help` for its options)")
    sub.add_parser("notebooks", add_help=False, help="execute the notebooks from notebooks/src and store them with "
                                                     "their outputs (`scara-sym notebooks --help`)")
    sub.add_parser("bench-opt", add_help=False, help="solve times of minimum-time trajectory optimisation for N = 50, "
                                                     "100, 200 (`scara-sym bench-opt --help`)")
    sub.add_parser("bench-sim", add_help=False, help="time 5 s of closed-loop PD at 1 ms against a Pinocchio loop "
                                                     "(`scara-sym bench-sim --help` for its options)")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` (sys.argv[1:] by default); returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv and argv[0] in PASS_THROUGH:  # everything after the command belongs to it, options too
            return cmd_pass_through(argv[0], argv[1:])
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as e:  # usage errors and --help: argparse has printed; hand back the status
            return e.code if isinstance(e.code, int) else 2
        return int(args.func(args) or 0)
    except ScaraSymError as e:
        return _error(str(e))
    except OSError as e:
        return _error(f"{e.filename + ': ' if getattr(e, 'filename', None) else ''}{e.strerror or e}")
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
