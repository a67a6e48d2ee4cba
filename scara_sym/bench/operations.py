"""The benchmark's measurements: one call and a batch of each quantity through scara-sym's Robot
methods, the raw CasADi call and the peers' calls, checked to agree before they are timed; the
ik rows; then the closed-loop simulation row (scara_sym.bench.simulation). `measure()` returns
the results as a dict (see its docstring)."""
from __future__ import annotations

import dataclasses
import math
import os
import platform
import time

import numpy as np

from .peers import (PIN_CALLS, PIN_CORE, RTB_BATCH_CALLS, RTB_CALLS, RTB_IK_TOL, PinocchioSide, RtbSide, ik_start,
                    import_rtb)
from .pinocchio_model import import_pinocchio
from .rows import BATCH, MACHINE_NOTE, OTHER, SINGLE, finish, new_row
from .simulation import sim_row
from .timing import best_times

__all__ = ["measure", "FULL", "QUICK"]

#: (repeats, seconds per repeat at least, batch points, seconds of repeats per callable at most)
#: of a full and of a --quick run; ik_poses: the poses one "single" IK measurement averages over
FULL = {"repeat": 15, "target_s": 0.02, "points": 10_000, "budget_s": 1.5, "ik_poses": 20, "sim_repeat": 20,
        "sim_peer_repeat": 2}
QUICK = {"repeat": 3, "target_s": 0.002, "points": 500, "budget_s": 0.3, "ik_poses": 10, "sim_repeat": 5,
         "sim_peer_repeat": 1}


_WHO = {"scara_sym_us": "scara-sym", "casadi_us": "casadi call", "pinocchio_us": "pinocchio",
        "pinocchio_core_us": "pinocchio, bare algorithm", "rtb_us": "rtb-python",
        "scara_sym_numeric_us": "scara-sym ik_numeric (reference)"}


def _states(robot, N: int, seed: int):
    """N reproducible states within the joint limits: q, qd, qdd and tau = ID(q, qd, qdd)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.qlim[:, 0].copy(), robot.qlim[:, 1].copy()
    lo[~np.isfinite(lo)], hi[~np.isfinite(hi)] = -math.pi, math.pi
    Q = rng.uniform(lo, hi, (N, robot.n))
    QD = rng.uniform(-1.0, 1.0, (N, robot.n))
    QDD = rng.uniform(-2.0, 2.0, (N, robot.n))
    TAU = robot.inverse_dynamics(Q, QD, QDD)
    return Q, QD, QDD, TAU


def _args(name: str, q, qd, qdd, tau):
    return {"fk": (q,), "jacobian": (q,), "mass_matrix": (q,),
            "inverse_dynamics": (q, qd, qdd), "forward_dynamics": (q, qd, tau)}[name]


def _rel_diff(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape and a.size == b.size:
        b = b.reshape(a.shape)  # a peer's one-joint results drop unit axes (Pinocchio's J (6,) for (6, 1))
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def _pose_error(robot, qs, poses, mask) -> float:
    """Largest IK error over solutions and their target poses (0 for none): the components in
    `mask` of [p* - p; log(R* R^T)] (m, rad), the error the numerical solvers drive to zero (for a
    SCARA-family chain, whose axes stay vertical, [x y z rz] pins the whole pose)."""
    from ..numeric_ik import pose_error

    if len(qs) == 0:
        return 0.0
    rows = np.flatnonzero(np.asarray(mask))
    Ts = robot.fk(np.asarray(qs, dtype=float).reshape(len(qs), -1))
    return float(max(np.max(np.abs(pose_error(np.asarray(P, dtype=float), T)[rows])) for P, T in zip(poses, Ts)))


def _machine(pin, robot=None, rtb_version=None) -> dict:
    import casadi

    import scara_sym
    return {
        "backend": robot.backend if robot is not None else None,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "numpy": np.__version__,
        "casadi": casadi.__version__,
        "pinocchio": getattr(pin, "__version__", None) if pin is not None else None,
        "roboticstoolbox": rtb_version,
        "scara_sym": scara_sym.__version__,
    }



def _same_robot(a, b) -> bool:
    strip = {"source": "", "text_sha256": "", "description": ""}
    return dataclasses.replace(a, **strip) == dataclasses.replace(b, **strip)


def measure(robot=None, quick: bool = False, points: int | None = None, repeat: int | None = None,
            target_s: float | None = None, seed: int = 0, pinocchio: bool = True, rtb: bool = True,
            sim: bool = True, progress=None) -> dict:
    """Time one robot's calls (see the module docstring) and return the results as a dict.

    robot: a `Robot`, a robot file / generated folder path, or None (the default robot).
    quick: fewer repeats, shorter loops and smaller batches (FULL / QUICK give the settings);
    points, repeat, target_s override them. pinocchio=False / rtb=False leave that peer out even
    when it is installed; sim=False leaves the closed-loop simulation row out. progress: a
    callable given one line of text per measurement, or None.

    Times are seconds converted to microseconds: "us per call" for one call (for ik: per pose,
    the mean over `ik_poses` poses), "us per point" for a batch, "us per run" for the
    simulation. Each row: kind ("single" / "batch" / "simulation"), quantity, unit,
    scara_sym_us, casadi_us, pinocchio_us, ratio = pinocchio_us / scara_sym_us, rtb_us,
    rtb_ratio = rtb_us / scara_sym_us (a peer's None when it is missing or has no such call;
    ratios > 1: scara-sym faster), pinocchio_core_us (the bare rnea / aba where numpy friction is
    added), rtb_other_us (the DHRobot's own calls), max_rel_diff / rtb_max_rel_diff (largest
    difference between scara-sym's results and the peer's, relative to max(1, |x|); for ik the
    largest masked pose error of the peer's converged solutions; for the simulation the largest state
    difference over the run), rtb_other_max_rel_diff (the same for the DHRobot's own calls), and
    what each peer call is (pinocchio_calls, rtb_calls).
    """
    import scara_sym

    t_start = time.perf_counter()
    if robot is None or isinstance(robot, (str, os.PathLike)):
        robot = scara_sym.load(robot)
    settings = dict(QUICK if quick else FULL)
    for key, value in (("points", points), ("repeat", repeat), ("target_s", target_s)):
        if value is not None:
            settings[key] = value
    if settings["points"] < 1 or settings["repeat"] < 1 or settings["target_s"] <= 0:
        raise ValueError(f"bench: points and repeat must be >= 1 and target_s > 0, got {settings}")
    N, R, target = int(settings["points"]), int(settings["repeat"]), float(settings["target_s"])
    budget = float(settings["budget_s"])
    say = progress or (lambda line: None)

    pin, missing = import_pinocchio() if pinocchio else (None, "left out (pinocchio=False)")
    side = PinocchioSide(robot.spec, pin) if pin is not None else None
    q_start, mask = ik_start(robot)
    rtb_mod, rtb_missing = import_rtb() if rtb else (None, "left out (rtb=False)")
    rside = (RtbSide(robot.spec, rtb_mod, q0=q_start, **({} if mask is None else {"mask": mask}))
             if rtb_mod is not None else None)

    Q, QD, QDD, TAU = _states(robot, N, seed)
    q, qd, qdd, tau = Q[0].copy(), QD[0].copy(), QDD[0].copy(), TAU[0].copy()
    K = min(N, 20)  # the states the single calls are checked on
    rows = []

    def timed(label: str, fns: dict, per: int = 1) -> dict:
        """Time one row's callables together (interleaved repeats); us per call / per point."""
        out = {}
        for key, (t, number) in best_times(fns, R, target, budget).items():
            out[key] = t / per * 1e6
            who = key[len(OTHER):] if key.startswith(OTHER) else _WHO[key]
            say(f"  {label + ': ' + who:<60} {out[key]:10.3f} us (x {number})")
        return out

    # -- one call ---------------------------------------------------------------------------------
    for name in SINGLE:
        if name == "ik":
            rows.append(_ik_row(robot, "single", Q, settings, q_start, mask, rside, timed))
            continue
        method, raw = getattr(robot, name), robot.functions[name]
        args = _args(name, q, qd, qdd, tau)
        fns = {"scara_sym_us": lambda: method(*args), "casadi_us": lambda: raw(*args)}
        row = new_row("single", name, "us per call")
        row["pinocchio_calls"] = PIN_CALLS[name]
        states = list(zip(Q[:K], QD[:K], QDD[:K], TAU[:K]))
        if side is not None:
            # the same numbers? (at the batch's first points, through the very calls timed)
            row["max_rel_diff"] = max(_rel_diff(method(*_args(name, *s)), side.single(name, *s)()) for s in states)
            fns["pinocchio_us"] = side.single(name, q, qd, qdd, tau)
            if name in PIN_CORE:
                fns["pinocchio_core_us"] = side.core(name, q, qd, qdd, tau)
        if rside is not None:
            row["rtb_calls"] = RTB_CALLS[name]
            row["rtb_max_rel_diff"] = max(_rel_diff(method(*_args(name, *s)), rside.single(name, *s)())
                                          for s in states)
            row["rtb_other_max_rel_diff"] = {
                label: max(_rel_diff(method(*_args(name, *s)), rside.others(name, s[0])[label]()) for s in states)
                for label in rside.others(name, q)}
            fns["rtb_us"] = rside.single(name, q, qd, qdd, tau)
            for label, fn in rside.others(name, q).items():
                fns[OTHER + label] = fn
        rows.append(finish(row, timed(name, fns)))

    # -- a batch ----------------------------------------------------------------------------------
    for name in BATCH:
        if name == "ik":
            rows.append(_ik_row(robot, "batch", Q, settings, q_start, mask, rside, timed))
            continue
        method = getattr(robot, name)
        args = _args(name, Q, QD, QDD, TAU)
        fmap = robot.functions[name].map(N, "serial")
        args_t = tuple(a.T for a in args)  # CasADi takes one point per column
        ours = method(*args)  # also builds and caches the mapped Function
        fns = {"scara_sym_us": lambda: method(*args), "casadi_us": lambda: fmap(*args_t)}
        row = new_row("batch", name, "us per point")
        row["points"] = N
        row["pinocchio_calls"] = "Python loop: " + PIN_CALLS[name].replace("friction in numpy",
                                                                           "friction vectorised in numpy")
        if side is not None:
            fns["pinocchio_us"] = side.batch(name, Q, QD, QDD, TAU)
            row["max_rel_diff"] = _rel_diff(ours, fns["pinocchio_us"]())
        if rside is not None:
            row["rtb_calls"] = RTB_BATCH_CALLS[name]
            fns["rtb_us"] = rside.batch(name, Q, QD, QDD, TAU)
            row["rtb_max_rel_diff"] = _rel_diff(ours, fns["rtb_us"]())
        rows.append(finish(row, timed(f"{name} x{N}", fns, N)))

    # -- the closed-loop simulation ---------------------------------------------------------------
    sim_skipped = None
    if sim:
        if _same_robot(robot.spec, scara_sym.load().spec):
            rows.append(sim_row(settings, pin is not None, rside, say))
        else:
            sim_skipped = (f"not measured for {robot.name}: scara_sym.bench_sim's regulator is written for the "
                           f"default robot (run `scara-sym bench` without --robot for it)")
    else:
        sim_skipped = "left out (sim=False)"

    return {
        "robot": robot.name, "n": robot.n, "joint_types": robot.joint_types,
        "quick": bool(quick),
        "settings": {"repeat": R, "target_s": target, "points": N, "seed": seed},
        "timing": {"budget_s": budget, "ik_poses": int(settings["ik_poses"]),
                   "sim_repeat": int(settings["sim_repeat"]), "sim_peer_repeat": int(settings["sim_peer_repeat"])},
        "method": "best (min) over repeats of the mean time per call / per point (timeit); "
                  "the repeats of one row's calls interleaved; a callable whose repeats would take more than "
                  f"{budget:g} s gets fewer (at least 3)",
        "ratio": "peer time / scara-sym time (> 1: scara-sym faster), for pinocchio and rtb-python alike",
        "note": MACHINE_NOTE,
        "pinocchio_available": side is not None, "pinocchio_missing": missing,
        "pinocchio_crba_symmetric": side.crba_symmetric if side is not None else None,
        "rtb_available": rside is not None, "rtb_missing": rtb_missing,
        "ik": {"closed_form": bool(robot.has_closed_form_ik), "q0": q_start.tolist(),
               "mask": None if mask is None else list(mask),
               "rtb_tol": RTB_IK_TOL, "poses": "fk of the batch's configurations (every pose reachable)"},
        "simulation_skipped": sim_skipped,
        "machine": _machine(pin, robot, rside.version if rside is not None else None),
        "rows": rows,
        "elapsed_s": time.perf_counter() - t_start,
    }


def _ik_row(robot, kind: str, Q, settings: dict, q_start, mask, rside, timed) -> dict:
    """The ik row: one pose at a time (the mean over settings['ik_poses'] poses) or a batch.

    scara-sym: robot.ik(T), the closed form (a chain without one: robot.ik_numeric, single only);
    casadi call: functions['ik'] on (x, y, z, yaw); rtb-python: ets.ik_LM (and, single only, the
    DHRobot's ik_LM and ikine_LM); scara-sym's robot.ik_numeric from the same start as a reference
    (single only). Every solution's pose is checked against its target."""
    closed = robot.has_closed_form_ik
    N = len(Q)
    single = kind == "single"
    P = min(N, int(settings["ik_poses"])) if single else N
    poses = robot.fk(Q[:P])  # reachable targets
    row = new_row(kind, "ik", "us per call" if single else "us per point")
    row["poses"] = P
    if not single:
        row["points"] = N
    row["pinocchio_calls"] = PIN_CALLS["ik"]
    fns = {}
    if mask is None:  # the chain does not tell which task components to match: nothing to time
        from ..numeric_ik import task_mask

        row["scara_sym_calls"] = f"not measured: {task_mask(robot)[1]}"
        return row

    def numeric():
        return [robot.ik_numeric(T, q0=q_start, mask=mask) for T in poses]

    if closed:
        from ..ik import poses_to_xyzyaw

        X = np.ascontiguousarray(poses_to_xyzyaw(poses, robot.module.IK_GEOMETRY["tool_down"])[0])
        raw = robot.functions["ik"]
        ours = robot.ik(poses)
        row["scara_sym_calls"] = "robot.ik(T), the closed form" + (" (one call with (N, 4, 4) poses)" if not single
                                                                    else "")
        row["max_pose_error"] = _pose_error(robot, ours, poses, mask)
        if single:
            fns["scara_sym_us"] = lambda: [robot.ik(T) for T in poses]
            fns["casadi_us"] = lambda: [raw(x) for x in X]
        else:
            fmap = raw.map(N, "serial")
            fns["scara_sym_us"] = lambda: robot.ik(poses)
            fns["casadi_us"] = lambda: fmap(X.T)
    elif single:
        row["scara_sym_calls"] = f"robot.ik_numeric(T, q0, mask={list(mask)}): no closed form for this chain"
    else:
        row["scara_sym_calls"] = "not measured: no closed form for this chain (numerical IK is one pose a call)"
    if single:
        res = numeric()
        ok = [r.converged for r in res]
        row["scara_sym_numeric_converged"] = f"{sum(ok)}/{P}"
        row["scara_sym_numeric_pose_error"] = _pose_error(robot, [r.q for r, c in zip(res, ok) if c],
                                                          [T for T, c in zip(poses, ok) if c], mask)
        if closed:
            fns["scara_sym_numeric_us"] = numeric
        else:
            fns["scara_sym_us"] = numeric
            row["max_pose_error"] = row["scara_sym_numeric_pose_error"]
    if rside is not None:
        row["rtb_calls"] = RTB_CALLS["ik"] if single else RTB_BATCH_CALLS["ik"]
        calls = rside.ik_calls(poses)
        if not single:
            calls = {"ets.ik_LM": calls["ets.ik_LM"]}
        errors, successes = {}, {}
        for label, fn in calls.items():
            sols = fn()
            ok = [bool(s.success) for s in sols]
            successes[label] = f"{sum(ok)}/{P}"
            errors[label] = _pose_error(robot, [s.q for s, c in zip(sols, ok) if c],
                                        [T for T, c in zip(poses, ok) if c], mask)
            fns["rtb_us" if label == "ets.ik_LM" else OTHER + label] = fn
        row["rtb_max_rel_diff"] = errors.pop("ets.ik_LM")
        row["rtb_other_max_rel_diff"] = errors
        row["rtb_converged"] = successes
    if "scara_sym_us" not in fns and "rtb_us" not in fns:
        return row
    return finish(row, timed(f"ik x{P}", fns, P))
