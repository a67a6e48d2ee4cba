"""The standard SCARA pick-and-place ("Adept") cycle in minimum time: up, across, down, and back,
each half one three-phase problem."""
from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import InputError, UnreachableError
from .checks import check_rest, failure, within
from .model import coulomb_widths, model_functions
from .optimal import finish
from .problem import Limits, Phase, Problem, check_args, check_bounded, vector
from .results import OptimalTrajectory
from .transcription import solve
from .warmstart import feasible_duration

__all__ = ["TUTORIAL_PLACE", "PickAndPlaceCycle", "pick_and_place_cycle"]

#: The centre of the pick-and-place cycle's across leg, at the bottom of the vertical legs, used by
#: default for the tutorial's SCARA (reach r in [0.05, 0.45] m, tool height z in [0.40, 0.60] m):
#: the 305 mm leg runs tangentially (along y) through (0.30, 0, 0.45): both ends lie at radius
#: sqrt(0.30^2 + 0.1525^2) = 0.337 m, well inside the annulus and away from the stretched-arm
#: singularity at 0.45 m, the cycle symmetric about the x axis (joint 1 swings +-26.9 deg), and
#: the vertical legs use the stroke from z = 0.45 m (q3 = 0.05 m) to 0.475 m, clear of both ends.
TUTORIAL_PLACE = (0.30, 0.0, 0.45)


@dataclass
class PickAndPlaceCycle:
    """The standard SCARA cycle in minimum time: from A (at rest), up `up`, across `across`, down to
    B (at rest), and back the same way.

    cycle_time [s]; outbound (A -> B) and back (B -> A): OptimalTrajectory, each of three phases
    (up, across, down); leg_times (6,) [s]; points: name -> (x, y, z) of A, A_top, B_top, B;
    q_points: name -> joint vector there (closed-form IK, one elbow branch); place, direction
    (unit (dx, dy) of the across leg), up, across, yaw, overshoot. t, q, qd, qdd, tau: the whole cycle
    (the back half's knots after the outbound's, the shared rest at B once); success."""

    cycle_time: float
    outbound: OptimalTrajectory
    back: OptimalTrajectory
    leg_times: np.ndarray
    points: dict
    q_points: dict
    place: tuple
    direction: tuple
    up: float
    across: float
    yaw: float
    overshoot: float = 0.0
    path: str = "free"  # "fixed": timed along a fixed path (blend radius `blend` [m]), see path_timing_cycle
    blend: float = 0.0

    @property
    def success(self) -> bool:
        return self.outbound.success and self.back.success

    @property
    def t(self):
        return np.concatenate([self.outbound.t, self.outbound.duration + self.back.t[1:]])

    def _cat(self, name):
        a, b = getattr(self.outbound, name), getattr(self.back, name)
        return np.vstack([a[:-1], b]) if name == "tau" else np.vstack([a, b[1:]])

    q = property(lambda self: self._cat("q"), doc="joint positions of the whole cycle, (K, n)")
    qd = property(lambda self: self._cat("qd"), doc="joint speeds of the whole cycle, (K, n)")
    qdd = property(lambda self: self._cat("qdd"), doc="joint accelerations of the whole cycle, (K, n)")
    tau = property(lambda self: self._cat("tau"), doc="link-side joint torques of the whole cycle, (K, n): "
                   "the outbound tau without its last row (a repeat), then the back tau")

    @property
    def limits(self):
        return self.outbound.limits

    @property
    def tau_hold(self):
        return self.outbound.tau_hold

    @property
    def keep_out(self):
        return []

    @property
    def phases(self):
        T = self.outbound.duration
        k = self.outbound.t.shape[0] - 1
        return list(self.outbound.phases) + [(f"back {name}", t0 + T, t1 + T, k0 + k, k1 + k)
                                             for name, t0, t1, k0, k1 in self.back.phases]

    @property
    def max_deviation(self) -> float:
        """The larger re-simulation deviation of the two halves [rad or m]."""
        return max(r.resim.max_deviation if r.resim else math.inf for r in (self.outbound, self.back))

    def summary(self) -> str:
        names = ("up", "across", "down")
        legs = ", ".join(f"{nm} {x * 1000:.1f} ms" for nm, x in zip(names * 2, self.leg_times))
        pa, pb = self.points["A"], self.points["B"]
        solver = getattr(self.outbound, "solver", "IPOPT")
        level = (f"fixed path, corners blended with {self.blend * 1000:g} mm arcs" if self.path == "fixed" else
                 "level across leg" if self.overshoot == 0 else
                 f"across leg up to {self.overshoot * 1000:g} mm higher" if math.isfinite(self.overshoot) else
                 "across leg free to rise")
        return (f"pick-and-place cycle (up {self.up * 1000:g} mm, across {self.across * 1000:g} mm, down, and back; "
                f"{level}) about ({self.place[0]:g}, {self.place[1]:g}, {self.place[2]:g}) m: "
                f"{self.cycle_time:.4f} s\n"
                f"  A = ({pa[0]:.4f}, {pa[1]:.4f}, {pa[2]:.4f}) m, B = ({pb[0]:.4f}, {pb[1]:.4f}, {pb[2]:.4f}) m\n"
                f"  outbound {self.outbound.duration:.4f} s, back {self.back.duration:.4f} s: {legs}\n"
                f"  {solver}: {self.outbound.status} ({self.outbound.iterations} it., {self.outbound.solve_time:.2f} s), "
                f"{self.back.status} ({self.back.iterations} it., {self.back.solve_time:.2f} s); re-simulation max "
                f"|q_sim - q_opt| = {self.max_deviation:.2g}")

    def __repr__(self):
        return f"<PickAndPlaceCycle {self.cycle_time:.4f} s about {self.place}>"


def _xy_fixed(robot, xy):
    fk, jac = robot.functions["fk"], robot.functions["jacobian"]

    def fn(q, qd):
        p = fk(q)[:2, 3]
        v = ca.mtimes(jac(q)[:2, :], qd)
        return ca.vertcat(p[0] - xy[0], p[1] - xy[1], v[0], v[1])
    return fn


def _z_of(robot, with_speed: bool):
    fk, jac = robot.functions["fk"], robot.functions["jacobian"]

    def fn(q, qd):
        z = fk(q)[2, 3]
        return ca.vertcat(z, ca.mtimes(jac(q)[2, :], qd)) if with_speed else z
    return fn


def pick_and_place_cycle(robot, place=TUTORIAL_PLACE, yaw: float = 0.0, up: float = 0.025, across: float = 0.305,
                         direction=None, overshoot: float = 0.0, N=(10, 30, 10), limits=None, q_ref=None,
                         verbose: bool = True,
                         method: str = "shooting", substeps: int | None = None, regularization: float = 1e-4,
                         coulomb_eps: float | None = None, resim_tol: float = 1e-3, max_iter: int = 3000,
                         tol: float = 1e-8, ipopt_options=None, raise_on_failure: bool = True, path: str = "free",
                         blend: float = 0.01, grid=None) -> PickAndPlaceCycle:
    """The standard SCARA ("Adept") cycle in minimum time: up 25 mm, across 305 mm, down 25 mm, and back.

    place (x, y, z) [m]: the middle of the across leg at the height of the pick and place points
    (the bottom of the vertical legs); direction: the across leg's direction in the x-y plane (an
    angle [rad] or a vector; default tangential, perpendicular to the radius through `place`, the
    x axis at the origin). A = place - across/2 d, B = place + across/2 d, both at height z with
    tool yaw `yaw`; the tops of the vertical legs are `up` higher. The default place is
    TUTORIAL_PLACE (see there why).

    Each half (A -> B, then B -> A) is one minimum-time problem of three phases with their own
    durations (N = (up, across, down) intervals each), at rest at both ends:
      up, down: the tool's x, y fixed and its x-y velocity zero at every knot (the legs vertical:
        fk(q)[:2, 3] = (x_A, y_A), J_xy(q) qd = 0), its height free;
      across: the tool at the height of the tops, z + up <= z_tool <= z + up + overshoot, at every
        knot; the path in x-y is free to arc and the yaw free to turn (it ends at `yaw` again).
    overshoot = 0 (the default) makes the across leg level (its vertical speed zero at the knots
    too): the tool then comes to rest at each corner, since the vertical legs have no x-y speed and
    the across leg no vertical speed. overshoot > 0 lets the tool rise that much higher while it
    crosses, so the corners are rounded upward and not stopped at (math.inf: any height the stroke
    allows; the minimum-time answer then throws the tool to the top of the stroke, which costs
    nothing in time). The optimiser chooses when each leg hands over to the next. The joint
    configurations at A, B and the tops come from the closed-form IK on the branch nearest q_ref
    (default the first solution at A; B on the branch nearest A's); an unreachable point raises
    UnreachableError naming it. Returns a PickAndPlaceCycle (cycle_time = both halves).

    path="fixed": the same cycle along a FIXED path instead, timed by time_optimal_path: the lines
    A -> A_top -> B_top -> B with each corner rounded by an arc of radius `blend` [m] (so the tool
    does not stop there), at rest at A and B; `grid` grid points per half (path_timing_cycle).
    """
    fname = "pick_and_place_cycle"
    if path not in ("free", "fixed"):
        raise InputError(f"{fname}: path must be 'free' (the optimiser chooses it) or 'fixed' (lines with blended "
                         f"corners, timed along it), got {path!r}")
    idf = robot.functions["inverse_dynamics"]
    place, d, pts, qp, lim, N = cycle_points(robot, place, yaw, up, across, direction, overshoot, N, limits, q_ref,
                                             method, substeps, coulomb_eps, idf, fname)
    if path == "fixed":
        from .path_timing_cycle import fixed_path_halves

        halves = fixed_path_halves(robot, pts, qp, lim, blend, grid, verbose, resim_tol, float(yaw))
        legs = np.array([p[2] - p[1] for h in halves for p in h.phases])
        return PickAndPlaceCycle(cycle_time=float(sum(h.duration for h in halves)), outbound=halves[0],
                                 back=halves[1], leg_times=legs, points=pts, q_points=qp, place=place,
                                 direction=tuple(d), up=float(up), across=float(across), yaw=float(yaw),
                                 path="fixed", blend=float(blend))
    plans = cycle_phases(robot, pts, qp, lim, N, up, overshoot, idf, fname)
    h_min = min(ph.T_guess / ph.N for _, _, phases in plans for ph in phases)
    widths = coulomb_widths(robot, coulomb_eps, h_min, list(qp.values()))
    fd, idf = model_functions(robot, widths)
    substeps = substeps or (1 if widths is None else 4)
    halves = []
    for src, dst, phases in plans:
        what = f"{fname} ({src} -> {dst})"
        if verbose:
            print(f"{what}: minimum time over the up, across and down legs, N = {N}", flush=True)
        problem = Problem(robot, lim, phases, "time", method, fd, idf, None, regularization, [], substeps)
        r = solve(problem, verbose, max_iter, tol, ipopt_options)
        res = finish(problem, r, resim_tol, [], None, sum(N))
        res.coulomb_eps = widths
        if not res.success and raise_on_failure:
            raise failure(problem, max_iter, res, what)
        halves.append(res)
    legs = np.array([p[2] - p[1] for h in halves for p in h.phases])
    return PickAndPlaceCycle(cycle_time=float(sum(h.duration for h in halves)), outbound=halves[0], back=halves[1],
                             leg_times=legs, points=pts, q_points=qp, place=place, direction=tuple(d), up=float(up),
                             across=float(across), yaw=float(yaw), overshoot=float(overshoot))


def cycle_points(robot, place, yaw, up, across, direction, overshoot, N, limits, q_ref, method, substeps, coulomb_eps,
                 idf, fname):
    """The cycle's arguments checked, its points and their joint vectors: (place, direction, points,
    q_points, Limits, N); idf (q, qd, qdd) -> tau checks the rest at A and B (pick_and_place_cycle)."""
    n = robot.n
    try:
        place = tuple(float(v) for v in place)
    except (TypeError, ValueError):
        raise InputError(f"{fname}: place must be (x, y, z) [m], got {place!r}") from None
    if len(place) != 3 or not all(map(math.isfinite, place)):
        raise InputError(f"{fname}: place must be three finite numbers (x, y, z) [m], got {place!r}")
    for name, v in (("up", up), ("across", across)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise InputError(f"{fname}: {name} must be a positive distance [m], got {v!r}")
    if not (isinstance(overshoot, (int, float)) and overshoot >= 0):
        raise InputError(f"{fname}: overshoot must be a distance >= 0 [m] (or math.inf), got {overshoot!r}")
    if isinstance(N, (int, np.integer)):
        N = (max(2, int(N) // 5), int(N), max(2, int(N) // 5))
    N = tuple(int(x) for x in N)
    if len(N) != 3 or min(N) < 2:
        raise InputError(f"{fname}: N must be the intervals of the (up, across, down) legs, each >= 2, got {N!r}")
    check_args("time", method, N[1], substeps, coulomb_eps, fname)
    if not robot.has_closed_form_ik:
        raise InputError(f"{fname}: {robot.name} has no closed-form IK (not a SCARA-family chain)")
    lim = Limits.of(robot, limits, fname)
    x, y, z = place
    if direction is None:
        r = math.hypot(x, y)
        d = (1.0, 0.0) if r < 1e-9 else (-y / r, x / r)
    elif np.ndim(direction) == 0:
        d = (math.cos(float(direction)), math.sin(float(direction)))
    else:
        dv = np.asarray(direction, dtype=float).reshape(-1)
        if dv.shape != (2,) or not np.all(np.isfinite(dv)) or np.hypot(*dv) == 0:
            raise InputError(f"{fname}: direction must be an angle [rad] or a non-zero (dx, dy), got {direction!r}")
        d = tuple(dv / np.hypot(*dv))
    half = across / 2
    pts = {"A": (x - half * d[0], y - half * d[1], z), "B": (x + half * d[0], y + half * d[1], z)}
    pts["A_top"] = (pts["A"][0], pts["A"][1], z + up)
    pts["B_top"] = (pts["B"][0], pts["B"][1], z + up)
    labels = {"A": "the pick point A (bottom of the first vertical leg)",
              "A_top": "the top of the vertical leg at A", "B_top": "the top of the vertical leg at B",
              "B": "the place point B (bottom of the second vertical leg)"}
    qp = {}
    ref = None if q_ref is None else vector("q_ref", q_ref, n, fname)
    for name in ("A", "A_top", "B", "B_top"):
        pose = (*pts[name], yaw)
        try:
            sols = np.atleast_2d(robot.ik_all(pose))
        except UnreachableError as e:
            raise UnreachableError(f"{fname}: {labels[name]}, ({pose[0]:.4f}, {pose[1]:.4f}, {pose[2]:.4f}) m, is out "
                                   f"of reach: {e}") from None
        r_ = ref if name == "A" else (qp["A"] if name in ("A_top", "B") else qp["B"])
        ok = [s for s in sols if within(s, lim)]
        if not ok:
            raise UnreachableError(f"{fname}: {labels[name]}: every IK solution leaves the joint limits given")
        qp[name] = ok[0] if r_ is None else min(ok, key=lambda s: float(np.linalg.norm(s - r_)))
    for name in ("A", "B"):
        check_rest(robot, lim, qp[name], labels[name], idf, fname)
    return place, d, pts, qp, lim, N


def moving_joints(qp) -> np.ndarray:
    """Which joints move between the cycle's points (q_points): (n,) bools."""
    moving = np.zeros(len(qp["A"]), dtype=bool)
    for a, b in (("A", "A_top"), ("A_top", "B_top"), ("B_top", "B")):
        moving |= qp[a] != qp[b]
    return moving


def cycle_phases(robot, pts, qp, lim, N, up, overshoot, idf, fname):
    """The two halves' phases: [(src, dst, [Phase up, across, down]), ...] (pick_and_place_cycle)."""
    z = pts["A"][2]
    check_bounded(robot, lim, moving_joints(qp), fname)
    z_top = z + up
    plans = []
    for src, dst in (("A", "B"), ("B", "A")):
        seq = [src, f"{src}_top", f"{dst}_top", dst]
        phases = []
        for i, (leg, Ni) in enumerate(zip(("up", "across", "down"), N)):
            qa, qb = qp[seq[i]], qp[seq[i + 1]]
            Tg, _ = feasible_duration(robot, [qa, qb], None, lim, idf)
            Tg = Tg if Tg > 0 else 0.05
            ph = Phase(leg, Ni, None, Tg, [(0, qa, i == 0), (Ni, qb, i == 2)])
            if leg == "up":
                ph.constraints.append((_xy_fixed(robot, pts[src][:2]), 0.0, 0.0, "vertical leg",
                                       ["x", "y", "vx", "vy"], [1e-2, 1e-2, 1e-1, 1e-1], "no-start"))
            elif leg == "down":
                ph.constraints.append((_xy_fixed(robot, pts[dst][:2]), 0.0, 0.0, "vertical leg",
                                       ["x", "y", "vx", "vy"], [1e-2, 1e-2, 1e-1, 1e-1], "no-end"))
            elif overshoot == 0:
                ph.constraints.append((_z_of(robot, True), [z_top, 0.0], [z_top, 0.0], "across height", ["z", "vz"],
                                       [1e-2, 1e-1], "all"))
            else:
                ph.constraints.append((_z_of(robot, False), z_top, z_top + overshoot, "across height", ["z"], [1e-2],
                                       "all"))
            phases.append(ph)
        plans.append((src, dst, phases))
    return plans
