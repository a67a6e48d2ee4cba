"""Minimum time along a given path: time-optimal path parameterisation (TOPP) under joint speed,
acceleration, jerk and torque limits and the tool's speed and acceleration along the path.

    res = optimize.time_optimal_path(robot, Q)            # Q (M, n): a cubic spline through them
    res = robot.time_optimal_path(path, limits={"tool_speed": 0.5}, grid=400)
    res.duration, res.t, res.s, res.sd, res.q, res.qd, res.qdd, res.tau, res.active, res.resim

The path (`path`):
  * an (M, n) array of joint configurations: a C2 cubic spline through them (scipy), path parameter
    uniform in [0, 1] unless `s=` gives it;
  * an object with vectorised q(s), dq(s), ddq(s) (each (K,) -> (K, n)) and its range `s_range`
    (or toppra's `path_interval`): your own spline or another library's; optional `breaks`;
  * the output of cartesian_line (its straight line, exactly: the closed-form IK along it) or of
    via_points (the curve it traces, exactly: piecewise quadratic in its own time, which is then
    the path parameter);
  * a list of 4x4 poses, or (x, y, z, yaw) rows with cartesian=True: straight lines between them,
    closed-form IK on one elbow branch, the tool at rest at every corner.

Limits (`limits`, a mapping; each a number for every joint or n numbers, inf for none): "speed"
and "torque" (default: the robot file's max_speed / |G| and peak_torque |G|, read by
optimize.Limits), "position" (the path must stay inside), "acceleration", "jerk" [per s^3],
"tool_speed" [m/s] and "tool_acceleration" [m/s^2] (tangential, along the path).

The dynamics are the robot's own, rotor inertia G^2 Jm included: tau = M qdd + C qd + G + F with
F = B G^2 qd + |G| Tc(sign qd). Along a path followed forwards (sd > 0) sign qd = sign dq/ds, so the
Coulomb term is exact: a known torque at each grid point (at rest it is the breakaway friction of
the direction the path leaves in). Viscous friction B G^2 dq sd is not linear in (sdd, sd^2).

The method (`method`, path_timing_solve): "reachability", TOPP-RA's controllable sets, with every
per-point problem in closed form, for every limit except viscous friction and jerk; "nlp", the same
grid as an IPOPT problem in sd, for viscous friction and jerk, warm-started by the reachability
answer; "auto" (the default) takes "reachability" when it can express every term, else "nlp".

Checks on every result: the position, speed and torque limits at 8 points per interval of the
answer, sampled in time with the robot's inverse_dynamics (not the rows the solver used:
`violations`); and the torques replayed open loop by CVODES through the forward dynamics
(optimize.checks.resimulate, as for OptimalTrajectory: `resim`).
"""
from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .. import plant
from ..checks import per_joint, positive_number
from ..errors import InputError, LimitError
from .checks import resimulate, violations_at
from .path_timing_paths import as_path, task_accel_term
from .path_timing_solve import XMAX, Infeasible, nlp, reachability, rows, tool_terms
from .problem import Limits, joint_label, joint_units
from .results import OptimalTrajectory, Resimulation, Violation

__all__ = ["PATH_METHODS", "DISCRETIZATIONS", "PathLimits", "PathInfeasibleError", "TimeOptimalPath",
           "time_optimal_path"]

PATH_METHODS = ("auto", "reachability", "nlp")
DISCRETIZATIONS = ("interpolation", "collocation")
EXTRA = ("acceleration", "jerk", "tool_speed", "tool_acceleration")
FNAME = "time_optimal_path"
#: the smooth Coulomb width [rad/s or m/s] of the re-simulation (CVODES needs a smooth right-hand side)
COULOMB_EPS = 1e-4


class PathInfeasibleError(LimitError):
    """No timing follows the path within the limits. `joint` (0-based, None: not one joint), `index`
    (the grid point), `s` (its path parameter), `reason` ("holding", "admissible", "controllable",
    "start", "end", "stuck")."""

    def __init__(self, message, joint=None, index=None, s=None, reason=""):
        super().__init__(message)
        self.joint, self.index, self.s, self.reason = joint, index, s, reason


@dataclass(frozen=True)
class PathLimits:
    """joint: optimize.Limits (position, speed, torque, also as properties here); acceleration, jerk
    (n,); tool_speed, tool_acceleration (floats); inf where there is none."""

    joint: Limits
    acceleration: np.ndarray
    jerk: np.ndarray
    tool_speed: float = math.inf
    tool_acceleration: float = math.inf

    @property
    def position(self) -> np.ndarray:
        return self.joint.position

    @property
    def speed(self) -> np.ndarray:
        return self.joint.speed

    @property
    def torque(self) -> np.ndarray:
        return self.joint.torque

    @classmethod
    def of(cls, robot, limits=None, fname: str = FNAME) -> "PathLimits":
        if limits is None:
            limits = {}
        if isinstance(limits, PathLimits):
            return limits
        if isinstance(limits, Limits):
            limits = {"position": limits.position, "speed": limits.speed, "torque": limits.torque}
        if not isinstance(limits, Mapping):
            raise InputError(f"{fname}: limits must be a mapping (keys position, speed, torque, acceleration, jerk, "
                             f"tool_speed, tool_acceleration), got {limits!r}")
        base = {k: v for k, v in limits.items() if k not in EXTRA}
        unknown = sorted(set(base) - {"position", "speed", "torque"})
        if unknown:
            raise InputError(f"{fname}: unknown limits {unknown}; the keys are position, speed, torque, "
                             f"acceleration, jerk, tool_speed, tool_acceleration")
        n = robot.n
        get = lambda k: limits.get(k)  # noqa: E731
        acc = per_joint(math.inf if get("acceleration") is None else get("acceleration"), n, "limits['acceleration']",
                        fname, positive=True, finite=False)
        jerk = per_joint(math.inf if get("jerk") is None else get("jerk"), n, "limits['jerk']", fname, positive=True,
                         finite=False)
        tool = []
        for k in ("tool_speed", "tool_acceleration"):
            v = get(k)
            tool.append(math.inf if v is None or v == math.inf else positive_number(v, f"limits['{k}']", fname))
        return cls(Limits.of(robot, base, fname), acc, jerk, tool[0], tool[1])


@dataclass
class TimeOptimalPath:
    """The fastest timing of a path and how it was found.

    At the K grid points: t (K,) [s]; s, sd, sdd (K,) (path parameter, its speed and acceleration;
    sdd[i] holds over [s_i, s_i+1), the last repeats the one before); q, qd, qdd, tau (K, n), tau the
    torque the limits were checked with (at rest: with the breakaway friction of the direction the
    motion leaves in). duration [s]. active (K,): the limit at its bound at each point ("" none).
    sd_max (K,): the speed the limits admit at each point alone (the maximum velocity curve);
    sd_speed (K,): the bound of the speed limits alone; controllable (K, 2): the sd range from which
    the end can still be reached. method ("reachability" | "nlp"), discretization, status, success,
    iterations (IPOPT's; 0 for reachability), solve_time [s] (path evaluation, rows and solve),
    build_time [s] (the NLP's construction), limits (PathLimits), violations (fine-grid check, limit
    name -> Violation), resim (Resimulation or None), path (the path object), phases: (name, t0, t1,
    k0, k1) per named part of the path, friction (how it was modelled), robot_name.
    """

    t: np.ndarray
    s: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    duration: float
    active: list
    sd_max: np.ndarray
    sd_speed: np.ndarray
    controllable: np.ndarray
    method: str
    discretization: str
    status: str
    success: bool
    iterations: int
    solve_time: float
    build_time: float
    limits: PathLimits
    violations: dict
    resim: Resimulation | None
    path: object = None
    phases: list = field(default_factory=list)
    friction: str = ""
    robot_name: str = ""
    tau_hold: str = "linear"
    solver: str = "reachability"

    peak_torque = OptimalTrajectory.peak_torque  # max |tau_i| over the grid points (n,)
    peak_speed = OptimalTrajectory.peak_speed    # max |qd_i| (n,)

    def torque_utilisation(self) -> np.ndarray:
        """|tau| / tau_max (K, n) (0 where there is no limit)."""
        L = self.limits.joint.torque
        return np.abs(self.tau) / np.where(np.isfinite(L), L, np.inf)

    def active_spans(self) -> list[tuple[str, float, float]]:
        """(limit, s_start, s_end) of each run of grid points where one limit is active."""
        out, k = [], 0
        while k < len(self.active):
            name, j = self.active[k], k
            while j + 1 < len(self.active) and self.active[j + 1] == name:
                j += 1
            if name:
                out.append((name, float(self.s[k]), float(self.s[j])))
            k = j + 1
        return out

    def sample(self, t):
        """The motion at times t (T,) in [0, duration]: (s, sd, q, qd, qdd) with (T,) and (T, n) arrays,
        exact for the discrete solution (sdd constant between grid points) on the path itself."""
        t = np.clip(np.asarray(t, dtype=float).reshape(-1), 0.0, self.duration)
        i = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2)
        tau = t - self.t[i]
        u = self.sdd[i]
        s = np.minimum(self.s[i] + self.sd[i] * tau + 0.5 * u * tau ** 2, self.s[i + 1])
        sd = np.maximum(self.sd[i] + u * tau, 0.0)
        q, dq, ddq = self.path.evaluate(np.clip(s, self.s[0], self.s[-1]))
        return s, sd, q, dq * sd[:, None], dq * u[:, None] + ddq * (sd ** 2)[:, None]

    def summary(self) -> str:
        lines = [f"time-optimal path timing ({self.method}, {self.discretization}, {len(self.s)} grid points): "
                 f"{self.status}; duration {self.duration:.6g} s; solve time {1e3 * self.solve_time:.2f} ms"
                 + (f" (+ build {1e3 * self.build_time:.1f} ms, {self.iterations} IPOPT iterations)"
                    if self.method == "nlp" else "")]
        pk = ", ".join(f"{p:.4g}" for p in self.peak_torque)
        lim = ", ".join(f"{x:.4g}" for x in self.limits.joint.torque)
        lines.append(f"  peak |tau| = [{pk}] against [{lim}]; friction: {self.friction}")
        spans = self.active_spans()
        if spans:
            lines.append("  active: " + "; ".join(f"{nm} on s in [{a:.3g}, {b:.3g}]" for nm, a, b in spans[:8])
                         + (" ..." if len(spans) > 8 else ""))
        lines.append("  " + "; ".join(str(v) for v in self.violations.values()))
        if self.resim is not None:
            lines.append(f"  {self.resim}")
        return "\n".join(lines)

    def __repr__(self):
        return f"<TimeOptimalPath {self.duration:.6g} s, {len(self.s)} grid points, {self.method}>"


def _grid(path, grid, fname):
    s0, s1 = path.s_range
    breaks = np.asarray(getattr(path, "breaks", ()), dtype=float)
    if grid is None:
        grid = 201
    if np.ndim(grid) == 0:
        try:
            K = int(grid)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: grid must be a number of grid points or an array of s, got {grid!r}") from None
        if K != grid or K < 3:
            raise InputError(f"{fname}: grid must be a whole number of grid points >= 3, got {grid!r}")
        g = np.linspace(s0, s1, K)
    else:
        g = np.asarray(grid, dtype=float).reshape(-1)
        if g.size < 3 or not np.all(np.isfinite(g)) or np.any(np.diff(g) <= 0):
            raise InputError(f"{fname}: a grid of s values must be at least 3 finite, strictly increasing values")
        if abs(g[0] - s0) > 1e-12 * max(1, abs(s0)) or abs(g[-1] - s1) > 1e-12 * max(1, abs(s1)):
            raise InputError(f"{fname}: the grid must run over the path's range [{s0:g}, {s1:g}], got "
                             f"[{g[0]:g}, {g[-1]:g}]")
    joins = np.asarray(getattr(path, "joins", ()), dtype=float)
    if breaks.size or joins.size:
        g = np.union1d(g, np.concatenate([breaks, joins[(joins > s0) & (joins < s1)]]))
        g = g[np.concatenate([[True], np.diff(g) > 1e-12 * max(1.0, s1 - s0)])]
    stops = [int(np.argmin(np.abs(g - b))) for b in breaks]
    return g, stops


def _check_position(robot, lim, s, q, fname):
    lo, hi = lim.position[:, 0], lim.position[:, 1]
    ex = np.maximum(lo - q, q - hi)
    if np.any(ex > 1e-10):
        k, j = np.unravel_index(int(np.argmax(ex)), ex.shape)
        u = joint_units(robot, int(j))[0]
        raise LimitError(f"{fname}: the path leaves the joint limits: {joint_label(robot, int(j))} reaches "
                         f"{q[k, j]:.6g} {u} at s = {s[k]:.6g} (grid point {k}), outside [{lo[j]:.6g}, {hi[j]:.6g}] "
                         f"{u} by {ex[k, j]:.4g} {u}")


def _infeasible(robot, e: Infeasible, s, q, R, lim, fname):
    """The PathInfeasibleError for a solver failure, naming the joint and the path point."""
    a, b, d, c = R.terms
    L = lim.joint.torque
    hold = np.abs(c) - L[None, :]  # the static torque (gravity and breakaway friction) against the limit
    bad = hold > 1e-9 * np.maximum(L, 1.0)
    K = len(s)
    k = e.index
    qs = np.array2string(q[k], precision=4, separator=", ")
    if bad.any():
        kk = int(np.argmax(bad.any(axis=1)))
        j = int(np.argmax(np.where(bad[kk], hold[kk], -np.inf)))
        u = joint_units(robot, j)[2]
        count = int(bad.any(axis=1).sum())
        where = f"every one of the {K} grid points (the whole path)" if count == K else \
            f"{count} of the {K} grid points"
        return PathInfeasibleError(
            f"{fname}: the path cannot be followed: {joint_label(robot, j)} needs {abs(c[kk, j]):.4g} {u} to hold "
            f"against gravity (and friction) at path point {kk} (s = {s[kk]:.6g}, q = "
            f"{np.array2string(q[kk], precision=4, separator=', ')}), above its torque limit {L[j]:.4g} {u} by "
            f"{hold[kk, j]:.4g} {u}; a joint short of its holding torque at {where}", j, kk, float(s[kk]), "holding")
    why = {"admissible": "no speed and acceleration along the path keep every limit there",
           "controllable": "from there on, no speed profile reaches the end within the limits",
           "start": "the path cannot start with the given speed sd_start",
           "end": "the path cannot end with the given speed sd_end",
           "stuck": "the admissible speed is zero over a whole interval: the motion cannot pass"}[e.reason]
    return PathInfeasibleError(f"{fname}: the path cannot be followed: at path point {k} (s = {s[k]:.6g}, q = {qs}) "
                               f"{why}", None, k, float(s[k]), e.reason)


def _utilisation(v, LO, HI):
    """v / HI where v >= 0, v / LO where v < 0 (0 where that bound is absent or zero)."""
    bound = np.where(v >= 0, HI, LO)
    ok = np.isfinite(bound) & (bound != 0)
    return np.where(ok, v / np.where(ok, bound, 1.0), 0.0)


def _active(R, x, u, y, names_caps, xcap_cols, interpolation):
    """Per grid point the limit at its bound (utilisation within 1e-4 of 1), "" where none: the rows
    at the point with the interval's sdd, and (interpolation) the next point's rows with it too."""
    A, B, D, C, LO, HI = R.arrays()
    K = len(x)
    uu = np.append(u, u[-1] if len(u) else 0.0)
    util = _utilisation(A * uu[:, None] + B * x[:, None] + D * y[:, None] + C, LO, HI)
    if interpolation and K > 1:
        An, Bn, Dn, Cn, LOn, HIn = R.next_arrays()
        nxt = _utilisation(An * u[:, None] + Bn * x[1:, None] + Dn * y[1:, None] + Cn, LOn, HIn)
        util[:-1] = np.maximum(util[:-1], nxt)
    ok = np.isfinite(xcap_cols) & (xcap_cols > 0)
    capu = np.where(ok, x[:, None] / np.where(ok, xcap_cols, 1.0), 0.0)
    allu = np.hstack([util, capu])
    names = np.array(R.names + names_caps + [""], dtype=object)
    if allu.shape[1] == 0:
        return [""] * K
    j = np.argmax(allu, axis=1)
    on = allu[np.arange(K), j] >= 1 - 1e-4
    return list(names[np.where(on, j, len(names) - 1)])


def _friction_text(robot, method):
    motors = plant.motor_params(robot)
    parts = []
    if any(B != 0 for *_x, B in motors):
        parts.append("viscous B G^2 qd" + (" (in the NLP)" if method == "nlp" else ""))
    if any(abs(Tp) > 0 or abs(Tn) > 0 for Tp, Tn, _G, _B in motors):
        parts.append("Coulomb |G| Tc(sign dq/ds), exact along the path")
    return ", ".join(parts) if parts else "none"


def time_optimal_path(robot, path, limits=None, grid=None, s=None, method: str = "auto",
                      discretization: str = "interpolation", sd_start: float = 0.0, sd_end: float = 0.0,
                      q_ref=None, cartesian: bool = False, check: bool = True, resim_tol: float = 1e-3,
                      verbose: bool = False, ipopt_options=None) -> TimeOptimalPath:
    """The fastest timing of `path` within the limits (module docstring): a TimeOptimalPath.

    grid: the number of grid points (default 201, uniform in s) or the s values themselves; the
    path's corners are added. s: the path parameters of an (M, n) array's rows. method: "auto",
    "reachability", "nlp"; discretization: "interpolation" (each limit at both ends of every
    interval) or "collocation". sd_start, sd_end: the path speed at the ends (default: at rest).
    q_ref: the configuration whose elbow branch a Cartesian path keeps. cartesian: read an (M, 4)
    array as (x, y, z, yaw) poses. check: the fine-grid check and the CVODES re-simulation (off:
    only the timing). resim_tol [rad or m]: what the re-simulation may deviate (result.resim.ok).
    Raises InputError (bad arguments), LimitError (the path leaves the joint limits),
    PathInfeasibleError (a LimitError: no timing keeps the limits; names the joint and the path
    point), UnreachableError (a pose out of reach).
    """
    fname = FNAME
    if method not in PATH_METHODS:
        raise InputError(f"{fname}: method must be one of {', '.join(PATH_METHODS)}, got {method!r}")
    if discretization not in DISCRETIZATIONS:
        raise InputError(f"{fname}: discretization must be one of {', '.join(DISCRETIZATIONS)}, got {discretization!r}")
    for name, v in (("sd_start", sd_start), ("sd_end", sd_end)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise InputError(f"{fname}: {name} must be a path speed >= 0, got {v!r}")
    lim = PathLimits.of(robot, limits, fname)
    pobj = as_path(robot, path, s, q_ref, fname, cartesian)
    t_start = time.perf_counter()
    sg, stops = _grid(pobj, grid, fname)
    q, dq, ddq = pobj.evaluate(sg)
    if q.shape[1] != robot.n:
        raise InputError(f"{fname}: the path gives {q.shape[1]} joints but {robot.name} has {robot.n}")
    _check_position(robot, lim.joint, sg, q, fname)
    tool = None
    if math.isfinite(lim.tool_speed) or math.isfinite(lim.tool_acceleration):
        tool = tool_terms(robot, q, dq, ddq, task_accel_term(robot))
    label = lambda j: joint_label(robot, j)  # noqa: E731
    R = rows(robot, lim, q, dq, ddq, tool, label)
    if stops:  # the rows of each corner from its incoming side, for the interval that arrives there
        eps = 1e-10 * (sg[-1] - sg[0])
        ql, dql, ddql = pobj.evaluate(sg[stops] - eps)
        tl = tool_terms(robot, ql, dql, ddql, task_accel_term(robot)) if tool is not None else None
        R.left = (stops, rows(robot, lim, ql, dql, ddql, tl, label))
    has_jerk = bool(np.isfinite(lim.jerk).any())
    chosen = method
    if method == "auto":
        chosen = "nlp" if (R.has_viscous or has_jerk) else "reachability"
    elif method == "reachability" and (R.has_viscous or has_jerk):
        raise InputError(f"{fname}: method 'reachability' cannot take " + ("viscous friction (B G^2 qd is not linear "
                         "in sd^2)" if R.has_viscous else "jerk limits") + "; use method='nlp' (or 'auto'), or a "
                         "robot without it (robot.with_params(B_1=0, ...))")
    x0, x1 = float(sd_start) ** 2, float(sd_end) ** 2
    # where the path's tangent is zero (a motion's samples that start or end at rest) the robot is at
    # rest whatever sd is: the speed there is left free
    x0 = None if not np.any(dq[0]) else x0
    x1 = None if not np.any(dq[-1]) else x1
    Rlin = R
    if R.has_viscous:  # the reachability warm start: without the viscous term
        Rlin = _without_viscous(R)
    try:
        x, u, adm, ctrl = reachability(sg, Rlin, x0, x1, stops, discretization)
    except Infeasible as e:
        raise _infeasible(robot, e, sg, q, R, lim, fname) from None
    status, success, iters, build = "solved (reachability)", True, 0, 0.0
    if chosen == "nlp":
        x, u, status, success, iters, build, _ = nlp(sg, R, x0, x1, stops, discretization,
                                                     lim.jerk if has_jerk else None, dq, ddq, np.sqrt(x),
                                                     ipopt_options, verbose)
        if not success:
            without = " and ".join(w for w, on in (("viscous friction", R.has_viscous), ("jerk limits", has_jerk))
                                   if on)
            raise PathInfeasibleError(f"{fname}: IPOPT found no timing of the path within the limits ({status} after "
                                      f"{iters} iterations; a timing without {without} exists): try a finer grid, "
                                      f"or other ipopt_options", None, None, None, "nlp")
    y = np.sqrt(x)
    ds = np.diff(sg)
    with np.errstate(divide="ignore"):
        dt = 2 * ds / (y[1:] + y[:-1])
    if not np.all(np.isfinite(dt)):
        k = int(np.argmax(~np.isfinite(dt)))
        raise _infeasible(robot, Infeasible(k, "stuck"), sg, q, R, lim, fname)
    if np.any(x >= 0.999 * XMAX):
        k = int(np.argmax(x >= 0.999 * XMAX))
        raise InputError(f"{fname}: no limit bounds the speed at path point {k} (s = {sg[k]:.6g}): give a speed, "
                         f"acceleration or torque limit for the joints that move there")
    solve_time = time.perf_counter() - t_start - build
    t = np.concatenate([[0.0], np.cumsum(dt)])
    uu = np.append(u, u[-1])
    qd = dq * y[:, None]
    qdd = dq * uu[:, None] + ddq * x[:, None]
    a, b, d, c = R.terms
    tau = a * uu[:, None] + b * x[:, None] + d * y[:, None] + c
    caps = [nm for nm, *_r in R.caps]
    capcols = np.column_stack([cp[3] for cp in R.caps]) if R.caps else np.zeros((len(sg), 0))
    active = _active(R, x, u, y, caps, capcols, discretization == "interpolation")
    speed_cap = np.sqrt(np.minimum(R.xcap, XMAX))
    res = TimeOptimalPath(t=t, s=sg, sd=y, sdd=uu, q=q, qd=qd, qdd=qdd, tau=tau, duration=float(t[-1]),
                          active=active, sd_max=np.sqrt(np.clip(adm[1], 0, XMAX)), sd_speed=speed_cap,
                          controllable=np.sqrt(np.clip(np.column_stack(ctrl), 0, XMAX)), method=chosen,
                          discretization=discretization, status=status, success=success, iterations=iters,
                          solve_time=solve_time, build_time=build, limits=lim, violations={}, resim=None, path=pobj,
                          phases=_phases(pobj, sg, t), friction=_friction_text(robot, chosen), robot_name=robot.name,
                          solver="IPOPT" if chosen == "nlp" else "reachability")
    if check:
        res.violations, res.resim = fine_check(robot, res, resim_tol)
    return res


def _without_viscous(R):
    from copy import copy

    R2 = copy(R)
    R2.cols = [(nm, kd, j, A, B, 0.0, C, LO, HI) for nm, kd, j, A, B, _D, C, LO, HI in R.cols]
    return R2


def _phases(path, s, t):
    names = getattr(path, "phase_names", None)
    knots = getattr(path, "phase_knots", None)
    if not names or knots is None:
        return [("path", 0.0, float(t[-1]), 0, len(t) - 1)]
    out = []
    for nm, (a, b) in zip(names, zip(knots[:-1], knots[1:])):
        k0, k1 = int(np.argmin(np.abs(s - a))), int(np.argmin(np.abs(s - b)))
        out.append((nm, float(t[k0]), float(t[k1]), k0, k1))
    return out


def sample_intervals(res: TimeOptimalPath, per_interval: int):
    """Samples of the answer at per_interval + 1 times across each interval, both ends included with
    the interval's own sdd (a grid point appears twice: the torque may jump there): (t, s, sd, q, qd,
    qdd, dq), the end of each interval evaluated just before it (a corner's incoming side)."""
    K = len(res.t)
    frac = np.linspace(0.0, 1.0, per_interval + 1)
    h = np.diff(res.t)
    tt = (res.t[:-1, None] + h[:, None] * frac[None]).reshape(-1)
    tau = (h[:, None] * frac[None]).reshape(-1)
    i = np.repeat(np.arange(K - 1), per_interval + 1)
    u = res.sdd[i]
    ds = np.diff(res.s)[i]
    s = np.minimum(res.s[i] + res.sd[i] * tau + 0.5 * u * tau ** 2, res.s[i + 1])
    s = np.minimum(s, res.s[i + 1] - 1e-9 * ds)
    sd = np.maximum(res.sd[i] + u * tau, 0.0)
    q, dq, ddq = res.path.evaluate(s)
    return tt, s, sd, q, dq * sd[:, None], dq * u[:, None] + ddq * (sd ** 2)[:, None], dq


def _torques(robot, sd, q, qd, qdd, dq):
    """inverse_dynamics at the samples; where the path is at rest (sd = 0) its one-sided limit, the
    friction of the direction the motion leaves or arrives in (the exact Coulomb term is 0 at rest)."""
    rest = sd <= 0
    qd_eval = np.where(rest[:, None], dq * 1e-12, qd)
    return robot.inverse_dynamics(q, qd_eval, qdd)


def fine_check(robot, res: TimeOptimalPath, resim_tol: float, per_interval: int = 8, resim_per_interval: int = 4):
    """(violations, resim): the limits at per_interval + 1 points across every interval of the answer,
    sampled in time (torques from the robot's inverse_dynamics), and the CVODES replay of the torques
    at resim_per_interval + 1 points across every interval, linear between them (the one-sided
    values at each grid point, where the torque may jump)."""
    tf, s, sd, q, qd, qdd, dq = sample_intervals(res, per_interval)
    tau = _torques(robot, sd, q, qd, qdd, dq)
    where = f"{per_interval + 1} samples across each interval, in time"
    lim = res.limits
    viol = violations_at(robot, lim.joint, tf, q, qd, tau, [], where)
    if np.isfinite(lim.acceleration).any():
        ex = np.abs(qdd) - lim.acceleration[None, :]
        k, j = np.unravel_index(int(np.argmax(np.where(np.isfinite(ex), ex, -np.inf))), ex.shape)
        viol["acceleration"] = Violation("joint acceleration limit", max(float(ex[k, j]), 0.0),
                                         robot.spec.joints[j].unit("acceleration"), int(j),
                                         joint_label(robot, int(j)), float(tf[k]), float(abs(qdd[k, j])),
                                         float(lim.acceleration[j]), where)
    if math.isfinite(lim.tool_speed):
        v = np.linalg.norm(np.einsum("kij,kj->ki", robot.jacobian(q)[:, :3, :], qd), axis=1)
        k = int(np.argmax(v))
        viol["tool speed"] = Violation("tool speed limit", max(float(v[k] - lim.tool_speed), 0.0), "m/s", None,
                                       "the tool point", float(tf[k]), float(v[k]), lim.tool_speed, where)
    fd = plant.forward_dynamics(robot, COULOMB_EPS) if plant.has_coulomb(robot) else robot.functions["forward_dynamics"]
    tr, _s, sdr, qr, qdr, qddr, dqr = sample_intervals(res, resim_per_interval)
    try:
        resim = resimulate(robot, fd, lim.joint, tr, qr, qdr, _torques(robot, sdr, qr, qdr, qddr, dqr), "linear", [],
                           resim_tol, 2)
    except RuntimeError:
        resim = None
    return viol, resim
