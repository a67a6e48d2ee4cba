"""optimal_trajectory: the optimal rest-to-rest motion between two joint vectors (through via
points, around keep-out zones) under the limits, for one objective of the registry."""
from __future__ import annotations


import numpy as np

from ..errors import InputError
from ..checks import positive_number
from .checks import (check_keep_out, check_position, check_rest, failure, knot_times, resimulate, via_points,
                     violations_at)
from .model import coulomb_widths, evaluate, model_functions
from .objectives import REGISTRY
from .problem import Limits, Phase, Problem, check_args, check_bounded, keep_out_zones, vector
from .results import OptimalTrajectory, Resimulation
from .transcription import solve
from .warmstart import feasible_duration

__all__ = ["optimal_trajectory", "finish", "zero_move"]


def finish(problem: Problem, r: dict, resim_tol: float, via: list, T_warm, N_total: int) -> OptimalTrajectory:
    """The OptimalTrajectory of a solve r of the problem: knots, the objective's value, the limit
    violations at the knots and the re-simulation check."""
    robot, lim, phases, method, fd = problem.robot, problem.limits, problem.phases, problem.method, problem.fd
    objective, keep_out = problem.objective, problem.keep_out
    Ts, Q, QD, TAU, fval = r["out"][:5]
    Ts = np.atleast_1d(Ts.reshape(-1)).astype(float)
    t, table = knot_times(phases, Ts)
    if method == "collocation":
        QDD = r["out"][5]
    else:
        QDD = evaluate(fd, Q, QD, TAU)
    hold = "zoh" if method == "shooting" else "linear"
    duration = float(Ts.sum())
    value = REGISTRY[objective].value(duration, fval, t, QD, TAU, method)
    viol = violations_at(robot, lim, t, Q, QD, TAU, keep_out, "knots")
    resim = None
    if np.all(np.isfinite(TAU)) and np.all(np.isfinite(Q)) and np.all(np.diff(t) > 0):
        try:
            resim = resimulate(robot, fd, lim, t, Q, QD, TAU, hold, keep_out, resim_tol)
        except RuntimeError:
            resim = None
    vias = [{"at": v["at"], "knot": v["knot"], "time": float(t[v["knot"]]), "q": v["q"], "source": v["source"]}
            for v in via]
    return OptimalTrajectory(t=t, q=Q, qd=QD, qdd=QDD, tau=TAU, duration=duration, objective=objective,
                             objective_value=value, status=r["status"], success=r["success"],
                             iterations=r["iterations"], solve_time=r["solve"], build_time=r["build"], N=N_total,
                             method=method, tau_hold=hold, limits=lim, violations=viol, resim=resim, via=vias,
                             keep_out=list(keep_out), phases=table, warm_start_duration=T_warm, robot_name=robot.name)


def optimal_trajectory(robot, q0, q1, objective: str = "time", T: float | None = None, N: int = 50, limits=None,
                       via=None, keep_out=None, verbose: bool = True, method: str = "shooting", weights=None,
                       substeps: int | None = None, regularization: float = 1e-4, coulomb_eps: float | None = None,
                       resim_tol: float = 1e-3, max_iter: int = 3000, tol: float = 1e-8, ipopt_options=None,
                       raise_on_failure: bool = True) -> OptimalTrajectory:
    """The optimal rest-to-rest motion from q0 to q1 under the limits (module docstring): an OptimalTrajectory.

    objective: "time" (minimise the duration; T, if given, is only the warm start's duration),
    "effort" (minimise int sum_i w_i tau_i^2 dt over the fixed duration T; weights w (n,), default
    1 / tau_max_i^2, or 1 where a joint has no torque limit), "energy" (minimise the positive
    mechanical work int sum_i max(tau_i qd_i, 0) dt over the fixed duration T, max smoothed
    (p + sqrt(p^2 + eps^2)) / 2 with eps 1e-3 of each joint's tau_max * qd_max).
    N: intervals (N + 1 knots). limits: None (the robot file's) or overrides (see Limits).
    via: Via objects, or (at, q) / (at, 4x4 pose) pairs, or mappings {at, q | pose, q_ref}.
    keep_out: KeepOut objects or (x, y, radius) triples: vertical cylinders the tool point avoids.
    verbose: IPOPT's iteration log (print_level 5) when True; silent when False.
    method: "shooting" | "collocation"; substeps: RK4 steps per interval ("shooting"; None: 1, or 4
    when the robot has Coulomb friction); coulomb_eps: the smooth Coulomb friction's width [rad/s
    or m/s] for every joint (None: per joint from the step, see the module docstring).
    regularization: weight of the normalised effort int sum (tau / tau_max)^2 dt / T added to the
    "time" and "energy" objectives so that the torques of joints that do not limit the motion are
    unique (1e-4: the duration moves by far less than IPOPT's tolerance).
    resim_tol [rad or m]: the largest deviation the re-simulation may show (result.resim.ok).
    ipopt_options: passed to IPOPT (e.g. {"linear_solver": "ma27"}); raise_on_failure: raise
    TrajectoryOptimizationError when IPOPT fails (else return the failed result, success False).

    A zero-length move (q0 == q1, no via point) in minimum time returns at once: duration 0, one
    knot, the torque that holds q0. Raises InputError for bad arguments, LimitError for endpoints
    outside the limits or unable to rest under gravity, UnreachableError for via poses out of
    reach or points inside a keep-out zone, TrajectoryOptimizationError when no solution is found.
    """
    fname = "optimal_trajectory"
    n = robot.n
    q0 = vector("q0", q0, n, fname)
    q1 = vector("q1", q1, n, fname)
    check_args(objective, method, N, substeps, coulomb_eps, fname)
    idf = robot.functions["inverse_dynamics"]  # exact; at rest its Coulomb term is 0
    lim = Limits.of(robot, limits, fname)
    zones = keep_out_zones(keep_out, fname)
    fixed = REGISTRY[objective].fixed_duration
    if fixed:
        if T is None:
            raise InputError(f"{fname}: objective {objective!r} needs the duration T [s]; objective='time' gives the "
                             f"shortest one the limits allow")
    if T is not None:
        T = positive_number(T, "T", fname, "a duration [s]")
    check_position(robot, lim, q0, "start q0", fname)
    check_position(robot, lim, q1, "end q1", fname)
    check_rest(robot, lim, q0, "start q0", idf, fname)
    check_rest(robot, lim, q1, "end q1", idf, fname)
    vias = via_points(robot, via, q0, q1, N, lim, fname)
    check_keep_out(robot, zones, q0, "start q0", fname)
    check_keep_out(robot, zones, q1, "end q1", fname)
    for i, v in enumerate(vias):
        check_keep_out(robot, zones, v["q"], f"via point {i + 1}", fname)
    waypoints = [q0] + [v["q"] for v in vias] + [q1]
    moving = np.zeros(n, dtype=bool)
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        moving |= a != b
    if not fixed:
        check_bounded(robot, lim, moving, fname)
        if not moving.any():
            return zero_move(robot, lim, q0, idf, N, method)
    fracs = [0.0] + [v["knot"] / N for v in vias] + [1.0]
    T_warm, _ = feasible_duration(robot, waypoints, fracs, lim, idf)
    if not fixed:
        T_guess = T if T is not None else T_warm
        if not (T_guess > 0):
            T_guess = 1.0
    else:
        T_guess = T
    widths = coulomb_widths(robot, coulomb_eps, T_guess / N, waypoints)
    fd, idf = model_functions(robot, widths)
    substeps = substeps or (1 if widths is None else 4)
    knots = [0] + [v["knot"] for v in vias] + [N]
    phase = Phase("move", N, T if fixed else None, T_guess,
                   [(k, q, True) for k, q in zip(knots, waypoints)])
    if verbose:
        print(f"{fname}: {robot.name}, {objective} objective, {method}, N = {N}, "
              f"warm start: quintic over {T_guess:.4g} s" + (f", {len(vias)} via points" if vias else "")
              + (f", {len(zones)} keep-out zones" if zones else ""), flush=True)
    problem = Problem(robot, lim, [phase], objective, method, fd, idf, weights, regularization, zones, substeps)
    r = solve(problem, verbose, max_iter, tol, ipopt_options)
    res = finish(problem, r, resim_tol, vias, T_warm, N)
    res.coulomb_eps = widths
    if not res.success and raise_on_failure:
        raise failure(problem, max_iter, res, fname)
    return res


def zero_move(robot, lim, q0, idf, N, method) -> OptimalTrajectory:
    """The zero-length move in minimum time: one knot, the torque that holds q0."""
    n = robot.n
    z = np.zeros((1, n))
    tau = evaluate(idf, q0[None], z, z)
    viol = violations_at(robot, lim, np.zeros(1), q0[None], z, tau, [], "knots")
    resim = Resimulation("none (zero-length move)", "zoh", np.zeros(1), q0[None].copy(), z.copy(), 1, np.zeros(n), 0.0,
                         0.0, 0.0, True, {})
    return OptimalTrajectory(t=np.zeros(1), q=q0[None].copy(), qd=z.copy(), qdd=z.copy(), tau=tau, duration=0.0,
                             objective="time", objective_value=0.0, status="zero-length move: nothing to optimise",
                             success=True, iterations=0, solve_time=0.0, build_time=0.0, N=0, method=method,
                             tau_hold="zoh", limits=lim, violations=viol, resim=resim, warm_start_duration=0.0,
                             robot_name=robot.name)
