"""How long `scara_sym.load(ROBOT.toml)` takes, the first time (derivation) and again in a new process.

    python -m scara_sym.bench.loadtime scara_sym/robots/puma560.toml [--fresh]

Each load runs in its own Python process (as a user's next session would), timed around the
`load` call alone and, separately, `import scara_sym`; the cache is $SCARA_SYM_CACHE (default
~/.cache/scara_sym), or a new temporary folder with --fresh (so the first load derives). Prints the
seconds and CPU seconds of each, the manifest's per-stage derivation times and the instruction
counts of the inverse dynamics.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

_CHILD = r"""
import json, sys, time
t0, c0 = time.perf_counter(), time.process_time()
import scara_sym
t1, c1 = time.perf_counter(), time.process_time()
r = scara_sym.load(sys.argv[1], progress=lambda m: None)
t2, c2 = time.perf_counter(), time.process_time()
print(json.dumps({"import_s": t1 - t0, "load_s": t2 - t1, "load_cpu_s": c2 - c1, "manifest": r.manifest}))
"""


def _once(path: str, env: dict) -> dict:
    p = subprocess.run([sys.executable, "-c", _CHILD, path], capture_output=True, text=True, env=env, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m scara_sym.bench.loadtime", description=__doc__.splitlines()[0])
    ap.add_argument("robot", help="a robot file")
    ap.add_argument("--fresh", action="store_true", help="use a new, empty cache folder (the first load derives)")
    args = ap.parse_args(argv)
    env = dict(os.environ)
    if args.fresh:
        env["SCARA_SYM_CACHE"] = tempfile.mkdtemp(prefix="scara-sym-loadtime-")
    first = _once(args.robot, env)
    second = _once(args.robot, env)
    m = second["manifest"]
    print(f"cache: {env.get('SCARA_SYM_CACHE', '~/.cache/scara_sym')}")
    for label, r in (("first load", first), ("second load, new process", second)):
        print(f"{label:<26} {r['load_s']:8.3f} s (cpu {r['load_cpu_s']:.3f} s); import scara_sym {r['import_s']:.3f} s")
    print(f"derivation (manifest): {m.get('derivation_seconds')} s symbolic, {m.get('total_seconds')} s with the writers")
    print("stages [s]: " + ", ".join(f"{k} {v}" for k, v in m.get("stage_seconds", {}).items()))
    print("stages [cpu s]: " + ", ".join(f"{k} {v}" for k, v in m.get("stage_cpu_seconds", {}).items()))
    form = m.get("formulation", {})
    print(f"inverse dynamics: {form.get('inverse_dynamics')}, {m['instructions']['inverse_dynamics']} CasADi "
          f"instructions (candidates {form.get('instructions')})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
