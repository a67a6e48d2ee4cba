"""How fast a closed-loop simulation is: the CasADi loop next to Pinocchio's aba called from Python.

    python -m scara_sym.bench_sim                  # 5 s of PD at 1 ms: 5,000 RK4 steps (about 5 s)
    python -m scara_sym.bench_sim --quick          # fewer repeats
    python -m scara_sym.bench_sim --json out.json  # also save the results

The loop timed is the tutorial's example 7 regulator (Kp = diag(80, 60, 50, 10), Kd = diag(15,
10, 8, 2), target [pi/4, pi/6, 0.05, 0], from rest at zero) on the default robot, t_final = 5 s
at dt = 1 ms with the classic RK4 step and the PD torque held over each step, every state recorded:

* scara-sym: `scara_sym.simulate.closed_loop(...)`, the step (PD + four forward dynamics) as
  one SX Function mapaccum'd over the 5,000 steps, evaluated in one call through numpy buffers,
  compiled to C (scara_sym.compiled's compiler and cache) and also interpreted (CasADi's SX VM);
  the whole `simulate()` call (graph building, loading the cached library, events) is timed too,
  and so is the call a gain sweep makes: `robot.simulate(control.PD(Kp_i, Kd_i, q_des), q0, qd0,
  5.0, 0.001)` with its default options and new gains on every call, as a ratio to the loop alone;
* Pinocchio: the same RK4 loop in Python and numpy around `pinocchio.aba` on the model that
  scara_sym.bench.PinocchioSide builds from robot.spec (armature G^2 Jm; friction
  F = B G^2 qd subtracted before aba, as in tests/pinocchio_ref.py).

Both are checked to end in the same state before the times are printed. Each time is the best
of several repeats; the machine is shared, the ratio is what to read.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from .peers import PIN_CALLS, RTB_CALLS, PinocchioSide, rtb_loop
from .rows import SIM, finish, new_row

__all__ = ["measure", "format_report", "pinocchio_loop", "repeated_simulate", "sim_row", "main", "KP", "KD", "Q_DES"]

KP = np.array([80.0, 60.0, 50.0, 10.0])
KD = np.array([15.0, 10.0, 8.0, 2.0])
Q_DES = np.array([math.pi / 4, math.pi / 6, 0.05, 0.0])
AIM = 100.0
#: the most a repeated simulate() call with new gains may cost, in multiples of the loop alone
REPEATED_AIM = 2.0


def _best(fn, repeat: int) -> float:
    fn()  # warm-up
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def pinocchio_loop(side, q0, qd0, Kp, Kd, q_des, dt: float, steps: int):
    """RK4 with the PD torque held over each step, around pinocchio.aba, every state kept: (N+1, 2n)."""
    aba, m, d, friction = side.pin.aba, side.model, side.data, side.friction
    Kp, Kd = np.diag(Kp), np.diag(Kd)
    h2, h6 = dt / 2, dt / 6
    q, v = np.array(q0, dtype=float), np.array(qd0, dtype=float)
    out = np.empty((steps + 1, 2 * q.shape[0]))
    out[0, :q.shape[0]], out[0, q.shape[0]:] = q, v
    n = q.shape[0]
    for k in range(steps):
        tau = Kp @ (q_des - q) - Kd @ v
        a1 = aba(m, d, q, v, tau - friction(v))
        v2 = v + h2 * a1
        a2 = aba(m, d, q + h2 * v, v2, tau - friction(v2))
        v3 = v + h2 * a2
        a3 = aba(m, d, q + h2 * v2, v3, tau - friction(v3))
        v4 = v + dt * a3
        a4 = aba(m, d, q + dt * v3, v4, tau - friction(v4))
        q = q + h6 * (v + 2 * v2 + 2 * v3 + v4)
        v = v + h6 * (a1 + 2 * a2 + 2 * a3 + a4)
        out[k + 1, :n], out[k + 1, n:] = q, v
    return out


def repeated_simulate(robot, t_final: float, dt: float, calls: int, compiled: bool = False) -> dict:
    """What a gain sweep pays per call: `robot.simulate(control.PD(Kp_i, Kd_i, Q_DES), q0, qd0, t_final,
    dt, compiled=compiled)` with new gains on every call (KP, KD scaled by 1 + i/100 on call i),
    from rest at zero. One warm-up call first (it may build what later calls reuse), then `calls`
    timed calls: their mean and best [s] (the benchmark's ratio: the best, against the loop's best). The regulator lets the prismatic joint sag below its limit
    under gravity (bench_sim's own loops ignore the limits): that JointLimitWarning is silenced."""
    from .. import control
    from ..simulate import JointLimitWarning

    q0 = qd0 = np.zeros(robot.n)

    def call(i: int) -> float:
        scale = 1.0 + 0.01 * i
        pd = control.PD(KP * scale, KD * scale, Q_DES)
        t0 = time.perf_counter()
        robot.simulate(pd, q0, qd0, t_final, dt, compiled=compiled)
        return time.perf_counter() - t0

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", JointLimitWarning)
        call(0)
        times = [call(i) for i in range(1, max(1, int(calls)) + 1)]
    return {"calls": len(times), "mean_s": float(np.mean(times)), "best_s": float(min(times)),
            "call": f"robot.simulate(control.PD(Kp_i, Kd_i, q_des), q0, qd0, {t_final:g}, {dt:g}"
                    + (", compiled=True)" if compiled else ")"),
            "gains": "Kp, Kd scaled by 1 + i/100 on call i"}


def measure(t_final: float = 5.0, dt: float = 1e-3, repeat: int = 20, pin_repeat: int = 3,
            pinocchio: bool = True, compiled: bool = True, repeated: int | None = None) -> dict:
    """Time the loops (module docstring); seconds per whole run, and the ratios. repeated: how many
    simulate() calls with new gains to time (default `repeat`; 0 leaves them out)."""
    import scara_sym
    from .. import control
    from ..simulate import closed_loop, simulate, steps_of

    robot = scara_sym.load()
    steps = steps_of(t_final, dt)
    pd = control.PD(KP, KD, Q_DES)
    q0 = qd0 = np.zeros(robot.n)
    res = {"t_final": t_final, "dt": dt, "steps": steps, "method": "rk4", "robot": robot.name,
           "controller": repr(pd)}

    loop = closed_loop(robot, pd, dt, steps, method="rk4", joint_limits="ignore")
    res["casadi_interpreted_s"] = _best(lambda: loop.run(q0, qd0), max(3, repeat // 4))
    x_interp = loop.run(q0, qd0)[0]
    res["compiled"] = None
    if compiled:
        t0 = time.perf_counter()
        ok = loop.compile(strict=False)
        res["compile_or_load_s"] = time.perf_counter() - t0
        if ok:
            res["compiled"] = loop.engine
            res["casadi_compiled_s"] = _best(lambda: loop.run(q0, qd0), repeat)
            x_comp = loop.run(q0, qd0)[0]
            res["compiled_vs_interpreted"] = float(np.max(np.abs(x_comp - x_interp)))

            def whole():
                simulate(robot, pd, q0, qd0, t_final, dt, method="rk4", joint_limits="ignore", compiled=True)
            res["simulate_call_s"] = _best(whole, max(3, repeat // 4))
    res["pinocchio"] = None
    if pinocchio:
        try:
            import pinocchio as pin
        except ImportError as e:
            res["pinocchio_missing"] = f"{e.__class__.__name__}: {e}"
        else:
            side = PinocchioSide(robot.spec, pin)
            res["pinocchio"] = getattr(pin, "__version__", "?")
            res["pinocchio_s"] = _best(lambda: pinocchio_loop(side, q0, qd0, KP, KD, Q_DES, dt, steps), pin_repeat)
            x_pin = pinocchio_loop(side, q0, qd0, KP, KD, Q_DES, dt, steps)
            res["max_state_diff"] = float(np.max(np.abs(x_pin - x_interp)))
            res["final_state_diff"] = float(np.max(np.abs(x_pin[-1] - x_interp[-1])))
            best = res.get("casadi_compiled_s", res["casadi_interpreted_s"])
            res["ratio"] = res["pinocchio_s"] / best
            res["ratio_interpreted"] = res["pinocchio_s"] / res["casadi_interpreted_s"]
    res["repeated_simulate"] = None
    calls = repeat if repeated is None else repeated
    if calls > 0:
        compiled_loop = res.get("casadi_compiled_s") is not None  # like with like: the same kind of loop
        rep = repeated_simulate(robot, t_final, dt, calls, compiled=compiled_loop)
        loop_s = res.get("casadi_compiled_s", res["casadi_interpreted_s"])
        # like with like: the best of the calls against the best of the loop's runs (every time in
        # this benchmark is a best of repeats; the mean, kept too, carries the shared machine's spells)
        rep.update(loop="compiled" if res.get("casadi_compiled_s") is not None else "interpreted", loop_s=loop_s,
                   ratio=rep["best_s"] / loop_s, mean_ratio=rep["mean_s"] / loop_s)
        res["repeated_simulate"] = rep
    res["final_q"] = x_interp[-1, :robot.n].tolist()
    return res


def format_report(res: dict) -> str:
    """The results as printed."""
    steps = res["steps"]
    lines = [f"scara-sym bench-sim: {res['t_final']:g} s of closed-loop PD at dt = {res['dt'] * 1e3:g} ms on "
             f"{res['robot']}: {steps} RK4 steps, torque held over each step, every state recorded",
             f"  {res['controller']}, target {np.array2string(Q_DES, precision=4, separator=', ')}, from rest at 0",
             ""]
    rows = []
    if res.get("casadi_compiled_s") is not None:
        label = res["compiled"].split("compiled ")[-1].strip("()")
        rows.append((f"casadi loop, compiled ({label}), one call", res["casadi_compiled_s"]))
    rows.append(("casadi loop, interpreted (SX VM), one call", res["casadi_interpreted_s"]))
    if res.get("simulate_call_s") is not None:
        rows.append(("simulate(..., compiled=True), whole call", res["simulate_call_s"]))
    rep = res.get("repeated_simulate")
    if rep is not None:
        rows.append((f"simulate() with new gains each call (best of {rep['calls']})", rep["best_s"]))
    if res.get("pinocchio_s") is not None:
        rows.append((f"pinocchio {res['pinocchio']} aba, RK4 loop in python", res["pinocchio_s"]))
    width = max(len(r[0]) for r in rows)
    for label, s in rows:
        lines.append(f"  {label:<{width}}  {s * 1e3:10.3f} ms  {s / steps * 1e6:8.3f} us/step")
    if res.get("casadi_compiled_s") is None:
        lines.append("  (the compiled loop was not measured: no working C compiler, or --no-compile)")
    if res.get("simulate_call_s") is not None:
        lines.append("  (the whole simulate() call also builds the graph, finds the cached library and checks the "
                     "results)")
    lines.append("")
    if rep is not None:
        lines.append(f"  {repeated_line(rep)}")
    if res.get("pinocchio_s") is not None:
        which = "compiled" if res.get("casadi_compiled_s") is not None else "interpreted"
        verdict = "meets" if res["ratio"] >= AIM else "MISSES"
        lines.append(f"  ratio pinocchio / casadi {which}: {res['ratio']:.0f}x ({verdict} the aim of >= {AIM:.0f}x); "
                     f"pinocchio / interpreted: {res['ratio_interpreted']:.0f}x")
        lines.append(f"  same motion: largest state difference over the run {res['max_state_diff']:.1e} "
                     f"(final state {res['final_state_diff']:.1e})")
    else:
        lines.append(f"  pinocchio: not measured ({res.get('pinocchio_missing', 'left out')})")
    lines.append("  Times are the best of several runs on a possibly shared machine; the ratio is what to read.")
    return "\n".join(lines)


def repeated_line(rep: dict) -> str:
    """The repeated-simulate result in one line: its cost per call against the loop alone."""
    verdict = "meets" if rep["ratio"] <= REPEATED_AIM else "MISSES"
    return (f"repeated simulate: {rep['call']} with new gains each call: best {rep['best_s'] * 1e3:.2f} ms per call "
            f"= {rep['ratio']:.2f}x the {rep['loop']} loop alone (best {rep['loop_s'] * 1e3:.2f} ms; {verdict} the aim "
            f"of <= {REPEATED_AIM:g}x; mean of {rep['calls']} calls {rep['mean_s'] * 1e3:.2f} ms)")


def sim_row(settings: dict, have_pin: bool, rside, say) -> dict:
    """scara_sym.bench's closed-loop simulation row: `measure` (the CasADi loops, the Pinocchio loop,
    the repeated simulate() call) and the same RK4 loop around roboticstoolbox's accel."""
    import scara_sym
    from .. import control
    from ..simulate import closed_loop

    s = measure(repeat=int(settings["sim_repeat"]), pin_repeat=int(settings["sim_peer_repeat"]), pinocchio=have_pin)
    steps, dt, t_final = s["steps"], s["dt"], s["t_final"]
    row = new_row("simulation", SIM, "us per run")
    row.update({"t_final": t_final, "dt": dt, "steps": steps, "controller": s["controller"]})
    compiled = s.get("casadi_compiled_s")
    best = compiled if compiled is not None else s["casadi_interpreted_s"]
    row["scara_sym_calls"] = ("the compiled CasADi loop (closed_loop(...).run, one call)" if compiled is not None
                              else "the interpreted CasADi loop (no working C compiler)")
    row["scara_sym_us"] = best * 1e6
    row["casadi_interpreted_us"] = s["casadi_interpreted_s"] * 1e6
    row["simulate_call_us"] = s["simulate_call_s"] * 1e6 if s.get("simulate_call_s") is not None else None
    rep = s["repeated_simulate"]
    row["repeated_simulate_us"] = rep["best_s"] * 1e6 if rep is not None else None
    row["repeated_simulate_ratio"] = rep["ratio"] if rep is not None else None
    row["pinocchio_calls"] = PIN_CALLS[SIM]
    if s.get("pinocchio_s") is not None:
        row["pinocchio_us"] = s["pinocchio_s"] * 1e6
        row["max_rel_diff"] = s["max_state_diff"]
    say(f"  {SIM}: scara-sym {best * 1e3:.3f} ms"
        + (f", pinocchio {s['pinocchio_s'] * 1e3:.1f} ms" if s.get("pinocchio_s") is not None else "")
        + (f"; repeated simulate {rep['best_s'] * 1e3:.2f} ms per call" if rep is not None else ""))
    if rside is not None:
        robot = scara_sym.load()
        q0 = qd0 = np.zeros(robot.n)
        pd = control.PD(KP, KD, Q_DES)
        x_ref = closed_loop(robot, pd, dt, steps, method="rk4", joint_limits="ignore").run(q0, qd0)[0]
        best_rtb, x_rtb = math.inf, None
        for _ in range(int(settings["sim_peer_repeat"])):
            t0 = time.perf_counter()
            x = rtb_loop(rside, q0, qd0, KP, KD, Q_DES, dt, steps)
            best_rtb = min(best_rtb, time.perf_counter() - t0)
            x_rtb = x if x_rtb is None else x_rtb
        row["rtb_calls"] = RTB_CALLS[SIM]
        row["rtb_us"] = best_rtb * 1e6
        row["rtb_max_rel_diff"] = float(np.max(np.abs(x_rtb - x_ref)))
        say(f"  {SIM}: rtb-python {best_rtb * 1e3:.1f} ms")
    row["bench_sim"] = s
    return finish(row, {})


def main(argv=None) -> int:
    """`python -m scara_sym.bench_sim [--quick] [--json PATH] [--t-final S] [--dt S] [--no-pinocchio]`."""
    ap = argparse.ArgumentParser(prog="scara-sym bench-sim", description="Time 5 s of closed-loop PD at 1 ms "
                                 "(5,000 RK4 steps): the CasADi loop against Pinocchio's aba called from Python.")
    ap.add_argument("--quick", action="store_true", help="fewer repeats (a rougher figure)")
    ap.add_argument("--json", metavar="PATH", help="also save the results as JSON")
    ap.add_argument("--t-final", type=float, default=5.0, metavar="S", help="simulated time [s] (default 5)")
    ap.add_argument("--dt", type=float, default=1e-3, metavar="S", help="step [s] (default 0.001)")
    ap.add_argument("--no-pinocchio", action="store_true", help="leave Pinocchio out")
    ap.add_argument("--no-compile", action="store_true", help="time the interpreted loop only")
    args = ap.parse_args(argv)
    from ..errors import ScaraSymError

    try:
        res = measure(args.t_final, args.dt, repeat=5 if args.quick else 20, pin_repeat=1 if args.quick else 3,
                      pinocchio=not args.no_pinocchio, compiled=not args.no_compile)
    except ScaraSymError as e:
        print(f"scara-sym bench-sim: {e}", file=sys.stderr)
        return 2
    print(format_report(res))
    rc = 0
    if res.get("max_state_diff") is not None and res["max_state_diff"] > 1e-8:
        print(f"scara-sym bench-sim: WARNING: the two loops disagree by {res['max_state_diff']:.1e}; the comparison "
              f"is not of the same motion", file=sys.stderr)
        rc = 1
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
    return rc
