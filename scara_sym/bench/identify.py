"""How fast identification is (`scara-sym bench-identify`): the regressor against Pinocchio's
computeJointTorqueRegressor in the same run, and the whole identification of a 20 s log at 500 Hz.

    scara-sym bench-identify                       # the tutorial's SCARA
    scara-sym bench-identify --robot puma560 --samples 2000 --repeat 5 --json out.json

Rows (times per sample, best of `repeat` interleaved repeats, scara_sym.bench.timing):
* regressor, one call: robot.regressor(q, qd, qdd) (numpy in and out; 14 n columns with rotor
  inertia and friction) against pinocchio.computeJointTorqueRegressor(model, data, q, v, a) (10 n
  rigid-body columns, its Python call);
* regressor, batch of N samples: one robot.regressor call on (N, n) arrays against a Python loop of
  Pinocchio calls (Pinocchio has no batch call); the same for robot.base_regressor;
* the whole identification of a 20 s log at 500 Hz (10 001 samples, written as CSV): reading, the
  zero-phase derivatives, WLS, the consistent estimate (IPOPT) and the torque errors
  (scara_sym.identify.identify), the best of min(3, repeat) runs, with the time of its parts.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .pinocchio_model import build_model, import_pinocchio
from .timing import best_times

__all__ = ["measure", "format_table", "main", "simulated_log"]


def simulated_log(robot, path, duration: float = 20.0, rate: float = 500.0, seed: int = 0) -> Path:
    """A log of `robot` following a random Fourier series (5 harmonics over the duration, within a third
    of the joint range about its middle), torques from its own inverse dynamics plus 1 % noise."""
    from ..identify import fourier, write_log

    rng = np.random.default_rng(seed)
    n = robot.n
    t = np.arange(int(round(duration * rate)) + 1) / rate
    k = np.arange(1, 6, dtype=float)
    a, b = rng.standard_normal((n, 5)) / k, rng.standard_normal((n, 5)) / k
    a -= np.outer(a @ k, k) / (k @ k)
    b -= np.outer(b @ k ** 2, k ** 2) / (k ** 2 @ k ** 2)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    q, _, _ = fourier(t, np.zeros(n), a, b, 1.0 / duration)
    s = (hi - lo) / 6 / np.abs(q).max(axis=0)
    q, qd, qdd = fourier(t, (lo + hi) / 2, a * s[:, None], b * s[:, None], 1.0 / duration)
    tau = robot.inverse_dynamics(q, qd, qdd)
    tau = tau + 0.01 * np.abs(tau).max(axis=0) * rng.standard_normal(tau.shape)
    return write_log(path, t, q, tau=tau)


def measure(robot, samples: int = 10000, repeat: int = 7, target_s: float = 0.05, log_repeat: int = 3) -> dict:
    """The benchmark's figures (see the module docstring) as a dict."""
    pin, why = import_pinocchio()
    rng = np.random.default_rng(1)
    n = robot.n
    Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], (samples, n))
    QD, QDD = rng.uniform(-1, 1, (samples, n)), rng.uniform(-1, 1, (samples, n))
    q, qd, qdd = Q[0], QD[0], QDD[0]
    single = {"scara-sym": lambda: robot.regressor(q, qd, qdd)}
    batch = {"scara-sym": lambda: robot.regressor(Q, QD, QDD),
             "scara-sym base": lambda: robot.base_regressor(Q, QD, QDD)}
    if pin is not None:
        model = build_model(robot.spec, pin).model
        data = model.createData()
        reg = pin.computeJointTorqueRegressor
        single["pinocchio"] = lambda: reg(model, data, q, qd, qdd)

        def loop():
            for k in range(samples):
                reg(model, data, Q[k], QD[k], QDD[k])

        batch["pinocchio"] = loop
    t1 = best_times(single, repeat, target_s)
    tb = best_times(batch, repeat, target_s, budget_s=10.0)
    out = {"robot": robot.name, "n": n, "samples": samples, "repeat": repeat, "backend": robot.backend,
           "pinocchio": None if pin is None else pin.__version__, "pinocchio_missing": why,
           "single_us": {k: v[0] * 1e6 for k, v in t1.items()},
           "batch_us_per_sample": {k: v[0] / samples * 1e6 for k, v in tb.items()}}
    out["identification"] = _whole(robot, log_repeat)
    return out


def _whole(robot, repeat: int) -> dict:
    from ..identify import identify
    from ..identify.consistent import consistent_parameters
    from ..identify.data import read_log
    from ..identify.estimate import least_squares
    from ..identify.pipeline import prepare

    with tempfile.TemporaryDirectory() as d:
        path = simulated_log(robot, Path(d) / "log.csv")
        best = {"whole": np.inf, "read": np.inf, "derivatives": np.inf, "least squares": np.inf, "consistent": np.inf}
        for _ in range(max(1, repeat)):
            t0 = time.perf_counter()
            ident = identify(robot, path)
            best["whole"] = min(best["whole"], time.perf_counter() - t0)
            t0 = time.perf_counter()
            log = read_log(path, robot)
            t1 = time.perf_counter()
            p = prepare(log)
            t2 = time.perf_counter()
            est = least_squares(robot, p.q, p.qd, p.qdd, p.tau)
            t3 = time.perf_counter()
            consistent_parameters(robot, est)
            t4 = time.perf_counter()
            for key, a, b in (("read", t0, t1), ("derivatives", t1, t2), ("least squares", t2, t3),
                              ("consistent", t3, t4)):
                best[key] = min(best[key], b - a)
        rel = ident.errors["identification"]["consistent"][1]
        return {"samples": int(log.n_samples), "rate_hz": float(log.rate), "seconds": best,
                "relative_rms": [float(x) for x in rel]}


def format_table(res: dict) -> str:
    lines = [f"scara-sym bench-identify: {res['robot']} ({res['n']} joints); best of {res['repeat']} repeats; "
             f"{res['backend']}"]
    pin_ok = "pinocchio" in res["single_us"]
    lines.append(f"{'':34}{'scara-sym':>12}{'pinocchio':>12}{'ratio':>9}")
    s = res["single_us"]
    lines.append(f"{'regressor, one call [us]':34}{s['scara-sym']:>12.3f}"
                 + (f"{s['pinocchio']:>12.3f}{s['pinocchio'] / s['scara-sym']:>9.2f}" if pin_ok else f"{'-':>12}"))
    b = res["batch_us_per_sample"]
    label = f"regressor, batch of {res['samples']} [us/sample]"
    lines.append(f"{label:34}{b['scara-sym']:>12.4f}"
                 + (f"{b['pinocchio']:>12.4f}{b['pinocchio'] / b['scara-sym']:>9.1f}" if pin_ok else f"{'-':>12}"))
    lines.append(f"{'base regressor, batch [us/sample]':34}{b['scara-sym base']:>12.4f}"
                 + (f"{b['pinocchio']:>12.4f}{b['pinocchio'] / b['scara-sym base']:>9.1f}" if pin_ok else f"{'-':>12}"))
    if not pin_ok:
        lines.append(f"  (pinocchio missing: {res['pinocchio_missing']})")
    lines.append("  (ratio: Pinocchio's time over scara-sym's; Pinocchio's regressor has 10 n rigid-body columns, "
                 "scara-sym's 14 n with rotor inertia and friction; Pinocchio's batch is a Python loop)")
    w = res["identification"]
    sec = w["seconds"]
    lines.append(f"whole identification of a {w['samples'] / w['rate_hz']:.0f} s log at {w['rate_hz']:.0f} Hz "
                 f"({w['samples']} samples): {sec['whole']:.3f} s (read {sec['read']:.3f}, derivatives "
                 f"{sec['derivatives']:.3f}, least squares {sec['least squares']:.3f}, consistent "
                 f"{sec['consistent']:.3f}); relative RMS torque error per joint "
                 + ", ".join(f"{100 * x:.2f} %" for x in w["relative_rms"]) + " (noise 1 % of the peak)")
    return "\n".join(lines)


def main(argv=None) -> int:
    from ..robot import load

    ap = argparse.ArgumentParser(prog="scara-sym bench-identify", description=__doc__.split("\n\n")[0])
    ap.add_argument("--robot", default=None, help="robot file, folder or shipped name (default: the tutorial's SCARA)")
    ap.add_argument("--samples", type=int, default=10000, help="batch size (default 10000)")
    ap.add_argument("--repeat", type=int, default=7, help="repeats (best of; default 7)")
    ap.add_argument("--json", metavar="PATH", help="also write the figures as JSON")
    args = ap.parse_args(argv)
    robot = load(args.robot)
    res = measure(robot, samples=args.samples, repeat=args.repeat, log_repeat=min(3, args.repeat))
    print(format_table(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
