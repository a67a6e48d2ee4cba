"""Geometric paths for time-optimal path parameterisation: q(s), dq/ds, d2q/ds2 over a range of s.

    JointSpline(Q, s=None)                  a cubic spline through joint configurations (M, n)
    CallablePath(q, dq, ddq, s_range)       the user's own vectorised functions
    CartesianCurve(robot, segments, ...)    tool lines and arcs (x, y, z, yaw) through the closed-form IK
    as_path(robot, path, s=None, q_ref=None)  any of the above from what time_optimal_path accepts

Every path evaluates a whole grid in one call: `evaluate(s) -> (q, dq, ddq)`, each (K, n). `s_range`
is (s0, s1); `breaks` (sorted s values strictly inside) are the points where the path is only
continuous (a corner: dq/ds jumps), where any motion along it must stop; `joins` (optional) the
points where d2q/ds2 jumps (the grid includes both). At a break, evaluate
gives the derivatives of the segment that starts there (the motion leaves the corner along it).

A Cartesian curve is exact: q(s) from the closed-form IK on one elbow branch, dq = J^-1 p'(s) and
ddq = J^-1 (p''(s) - (dJ/ds) dq) with J the task Jacobian (rows vx, vy, vz, wz) and (dJ/ds) dq =
d(J(q) v)/dq v at v = dq (CasADi's forward derivative of the generated jacobian Function).
"""
from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..cartesian import ik_on_one_branch
from ..checks import state_vector
from ..errors import InputError, LimitError, ScaraSymError
from ..ik import poses_to_xyzyaw

__all__ = ["JointSpline", "CallablePath", "CartesianCurve", "PiecewiseQuadratic", "Line", "Arc", "as_path",
           "corner_path", "blended_polyline", "task_accel_term", "YAW_LENGTH"]

#: metres of path length one radian of tool yaw counts as, when a Cartesian path's parameter is its length
YAW_LENGTH = 0.1
TASK_ROWS = [0, 1, 2, 5]  # vx, vy, vz, wz: what a SCARA-family chain controls


def _who(fname):
    return fname or "time_optimal_path"


class JointSpline:
    """A C2 cubic spline through joint configurations Q (M, n) at path parameters s (M,) (default
    uniform in [0, 1]); scipy's CubicSpline, not-a-knot ends (M >= 4; M = 2, 3: a line or parabola)."""

    def __init__(self, Q, s=None, fname: str | None = None):
        from scipy.interpolate import CubicSpline

        who = _who(fname)
        try:
            Q = np.asarray(Q, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{who}: a path of joint configurations must be an (M, n) array of numbers") from None
        if Q.ndim != 2 or Q.shape[0] < 2:
            raise InputError(f"{who}: a path of joint configurations must be (M, n) with M >= 2, got shape {Q.shape}")
        bad = np.argwhere(~np.isfinite(Q))
        if bad.size:
            raise InputError(f"{who}: the path is not finite at point {bad[0][0]}, joint {bad[0][1] + 1}")
        if s is None:
            s = np.linspace(0.0, 1.0, Q.shape[0])
        s = np.asarray(s, dtype=float).reshape(-1)
        if s.shape != (Q.shape[0],) or not np.all(np.isfinite(s)) or np.any(np.diff(s) <= 0):
            raise InputError(f"{who}: argument 's' must be {Q.shape[0]} strictly increasing path parameters (one per "
                             f"row of the path), got {np.array2string(s, threshold=8)}")
        self.points, self.s_points = Q, s
        bc = "not-a-knot" if Q.shape[0] >= 4 else "natural"
        self._cs = CubicSpline(s, Q, axis=0, bc_type=bc if Q.shape[0] > 2 else "natural")
        self.s_range = (float(s[0]), float(s[-1]))
        self.breaks = ()
        self.n = Q.shape[1]

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        return self._cs(s), self._cs(s, 1), self._cs(s, 2)

    def __repr__(self):
        return f"<JointSpline through {len(self.points)} points, s in [{self.s_range[0]:g}, {self.s_range[1]:g}]>"


class CallablePath:
    """A path given by vectorised functions q(s), dq(s), ddq(s) -> (K, n) on s (K,) in s_range."""

    def __init__(self, q, dq, ddq, s_range, breaks=(), fname: str | None = None):
        who = _who(fname)
        for name, f in (("q", q), ("dq", dq), ("ddq", ddq)):
            if not callable(f):
                raise InputError(f"{who}: the path's {name} must be callable (vectorised over s), got {f!r}")
        try:
            s0, s1 = (float(v) for v in s_range)
        except (TypeError, ValueError):
            raise InputError(f"{who}: the path's range must be (s0, s1), got {s_range!r}") from None
        if not (math.isfinite(s0) and math.isfinite(s1) and s1 > s0):
            raise InputError(f"{who}: the path's range must be finite with s1 > s0, got ({s0}, {s1})")
        self._f = (q, dq, ddq)
        self.s_range = (s0, s1)
        self.breaks = tuple(sorted(float(b) for b in breaks if s0 < float(b) < s1))
        self._who = who
        self.n = None

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        out = []
        for name, f in zip(("q", "dq", "ddq"), self._f):
            try:
                v = np.asarray(f(s), dtype=float)
            except Exception as e:  # noqa: BLE001 - the user's function: say whose call failed
                raise InputError(f"{self._who}: the path's {name}(s) failed on a grid of {len(s)} points: {e}") from e
            if v.ndim == 1 and len(s) != 1:
                v = v[:, None] if v.shape[0] == len(s) else v
            if v.ndim != 2 or v.shape[0] != len(s):
                raise InputError(f"{self._who}: the path's {name}(s) must return ({len(s)}, n) for {len(s)} values of "
                                 f"s, got shape {v.shape}")
            bad = np.argwhere(~np.isfinite(v))
            if bad.size:
                k = int(bad[0][0])
                raise InputError(f"{self._who}: the path's {name}(s) is not finite at s = {s[k]:.6g}, joint "
                                 f"{bad[0][1] + 1}")
            out.append(v)
        return tuple(out)


# -- Cartesian curves -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Line:
    """The tool from pose a to pose b, (x, y, z, yaw) each, in a straight line (yaw linear)."""

    a: tuple
    b: tuple

    @property
    def length(self) -> float:
        d = np.subtract(self.b, self.a)
        return float(math.hypot(np.linalg.norm(d[:3]), YAW_LENGTH * d[3]))

    def at(self, u):
        """Pose, its first and second derivatives in u in [0, 1]: (K, 4) each."""
        a, d = np.asarray(self.a), np.subtract(self.b, self.a)
        u = np.asarray(u)[:, None]
        return a + u * d, np.broadcast_to(d, (u.shape[0], 4)).copy(), np.zeros((u.shape[0], 4))


@dataclass(frozen=True)
class Arc:
    """A circular arc of the tool point: centre c (3,), radius r, in the plane of the unit vectors
    e1, e2 (the point c + r (cos a e1 + sin a e2)) for the angle a from a0 to a1; yaw constant."""

    c: tuple
    r: float
    e1: tuple
    e2: tuple
    a0: float
    a1: float
    yaw: float

    @property
    def length(self) -> float:
        return abs(self.a1 - self.a0) * self.r

    def at(self, u):
        u = np.asarray(u)
        da = self.a1 - self.a0
        ang = self.a0 + u * da
        c, e1, e2 = (np.asarray(v, dtype=float) for v in (self.c, self.e1, self.e2))
        cs, sn = np.cos(ang)[:, None], np.sin(ang)[:, None]
        K = len(u)
        p = np.empty((K, 4))
        dp = np.zeros((K, 4))
        ddp = np.zeros((K, 4))
        p[:, :3] = c + self.r * (cs * e1 + sn * e2)
        p[:, 3] = self.yaw
        dp[:, :3] = self.r * da * (-sn * e1 + cs * e2)
        ddp[:, :3] = -self.r * da ** 2 * (cs * e1 + sn * e2)
        return p, dp, ddp


_ACCEL_TERM = weakref.WeakKeyDictionary()


def task_accel_term(robot):
    """casadi Function (q, v) -> (dJ/dt) v at qd = v for the task rows of the generated Jacobian."""
    f = _ACCEL_TERM.get(robot)
    if f is None:
        q, v = ca.SX.sym("q", robot.n), ca.SX.sym("v", robot.n)
        Jv = ca.mtimes(robot.functions["jacobian"](q)[TASK_ROWS, :], v)
        f = ca.Function("task_accel_term", [q, v], [ca.jtimes(Jv, q, v)])
        _ACCEL_TERM[robot] = f
    return f


class CartesianCurve:
    """The tool along Cartesian segments (Line, Arc) joined end to end, through the closed-form IK on
    one elbow branch (the one nearest q_ref at the start). The path parameter s in [0, 1] is the
    fraction of the curve's length (positions in m, yaw counted as YAW_LENGTH m per rad); where two
    segments meet with different directions the curve has a corner (a break: the tool must stop)."""

    def __init__(self, robot, segments, q_ref=None, fname: str | None = None, corner_tol: float = 1e-6):
        who = _who(fname)
        if not robot.has_closed_form_ik:
            raise ScaraSymError(f"{who}: a Cartesian path needs the closed-form IK; {robot.name} is not a "
                                f"SCARA-family chain (give the path in joint space instead)")
        segments = [s for s in segments if s.length > 1e-12]
        if not segments:
            raise InputError(f"{who}: the Cartesian path has zero length (every pose is the same)")
        self.robot, self.segments, self._who = robot, segments, who
        L = np.array([s.length for s in segments])
        self.knots = np.concatenate([[0.0], np.cumsum(L) / L.sum()])
        self.length = float(L.sum())
        self.s_range = (0.0, 1.0)
        breaks = []
        for k in range(1, len(segments)):
            _, d0, _ = segments[k - 1].at(np.array([1.0]))
            _, d1, _ = segments[k].at(np.array([0.0]))
            t0, t1 = d0[0] / segments[k - 1].length, d1[0] / segments[k].length
            if np.linalg.norm(t0 - t1) > corner_tol:
                breaks.append(float(self.knots[k]))
        self.breaks = tuple(breaks)
        self.joins = tuple(float(v) for v in self.knots[1:-1] if float(v) not in breaks)  # d2q/ds2 jumps there
        self.q_ref = None if q_ref is None else state_vector(q_ref, robot.n, "q_ref", who)
        self.branch = None
        self.n = robot.n

    def poses(self, s):
        """(K, 4) poses, and their first and second derivatives in s."""
        s = np.asarray(s, dtype=float)
        # a point on a knot belongs to the segment that starts there (the last knot to the last segment)
        k = np.clip(np.searchsorted(self.knots, s, side="right") - 1, 0, len(self.segments) - 1)
        P, dP, ddP = (np.empty((len(s), 4)) for _ in range(3))
        for i, seg in enumerate(self.segments):
            m = k == i
            if not m.any():
                continue
            w = self.knots[i + 1] - self.knots[i]
            p, dp, ddp = seg.at((s[m] - self.knots[i]) / w)
            P[m], dP[m], ddP[m] = p, dp / w, ddp / w ** 2
        return P, dP, ddP

    def evaluate(self, s):
        robot = self.robot
        P, dP, ddP = self.poses(s)
        q, branch = ik_on_one_branch(robot, P, self.q_ref, self._who)
        self.branch = branch
        Jt = robot.jacobian(q)[:, TASK_ROWS, :]
        try:
            dq = np.linalg.solve(Jt, dP[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise LimitError(f"{self._who}: the path passes exactly through the elbow singularity, where the joint "
                             f"speeds are unbounded; move it off the fully stretched or folded arm") from None
        K = len(q)
        a = np.array(task_accel_term(robot).map(K)(q.T, dq.T)).T
        ddq = np.linalg.solve(Jt, (ddP - a)[..., None])[..., 0]
        return q, dq, ddq

    def tool_speed_terms(self, s):
        """(|dp/ds| (K,), d|dp/ds|/ds (K,)): the tool point's speed per unit sd and its rate (positions only)."""
        _, dP, ddP = self.poses(s)
        nrm = np.linalg.norm(dP[:, :3], axis=1)
        return nrm, np.einsum("ki,ki->k", dP[:, :3], ddP[:, :3]) / np.where(nrm > 0, nrm, 1.0)

    def __repr__(self):
        return f"<CartesianCurve of {len(self.segments)} segments, {self.length:.4g} m, corners at {self.breaks}>"


def _pose4(robot, pose, what, who):
    tool_down = robot.closed_form_ik.g["tool_down"] if robot.has_closed_form_ik else False
    X, _tilt, batch = poses_to_xyzyaw(pose, tool_down)
    if batch:
        raise InputError(f"{who}: {what} must be one pose, got a batch of {len(X)}")
    return X[0]


def corner_path(robot, poses, q_ref=None, fname=None) -> CartesianCurve:
    """Straight lines through the poses (a list of 4x4 matrices or (x, y, z, yaw)), yaw the short way;
    the tool stops at every corner."""
    who = _who(fname)
    P = [_pose4(robot, p, f"pose {i}", who) for i, p in enumerate(poses)]
    if len(P) < 2:
        raise InputError(f"{who}: a path of poses needs at least 2, got {len(P)}")
    for i in range(1, len(P)):  # yaw the short way, as cartesian_line
        P[i] = P[i].copy()
        P[i][3] = P[i - 1][3] + (P[i][3] - P[i - 1][3] + math.pi) % (2 * math.pi) - math.pi
    return CartesianCurve(robot, [Line(tuple(a), tuple(b)) for a, b in zip(P[:-1], P[1:])], q_ref, who)


def blended_polyline(robot, points, yaw: float, radius: float, q_ref=None, fname=None) -> CartesianCurve:
    """Straight lines through the tool positions `points` (m, 3) at one yaw, every interior corner
    rounded by a circular arc of `radius` [m] tangent to both lines (smaller where a line is too
    short for it): the tool need not stop at the corners."""
    who = _who(fname)
    P = np.asarray(points, dtype=float)
    segs = []
    cur = P[0]
    for i in range(1, len(P) - 1):
        a, b, c = P[i - 1], P[i], P[i + 1]
        u, w = (b - a) / np.linalg.norm(b - a), (c - b) / np.linalg.norm(c - b)
        turn = math.acos(float(np.clip(u @ w, -1.0, 1.0)))
        if turn < 1e-9:
            continue
        r = min(radius, 0.5 * np.linalg.norm(b - a) / math.tan(turn / 2), 0.5 * np.linalg.norm(c - b) / math.tan(turn / 2))
        d = r * math.tan(turn / 2)  # from the corner to each tangent point
        p_in, p_out = b - d * u, b + d * w
        # the centre: from p_in along the inward normal (in the plane of u and w, towards w - u)
        n_in = (w - u) - ((w - u) @ u) * u
        n_in /= np.linalg.norm(n_in)
        centre = p_in + r * n_in
        e1 = (p_in - centre) / r
        e2 = u  # the arc leaves p_in along u
        segs.append(Line((*cur, yaw), (*p_in, yaw)))
        segs.append(Arc(tuple(centre), float(r), tuple(e1), tuple(e2), 0.0, float(turn), float(yaw)))
        cur = p_out
    segs.append(Line((*cur, yaw), (*P[-1], yaw)))
    return CartesianCurve(robot, segs, q_ref, who)


def as_path(robot, path, s=None, q_ref=None, fname=None, cartesian: bool = False):
    """The path object of what time_optimal_path accepts (module docstring of path_timing); cartesian:
    read an (M, 4) array as poses (x, y, z, yaw), not joint configurations."""
    who = _who(fname)
    if hasattr(path, "evaluate") and hasattr(path, "s_range"):
        return path
    if all(hasattr(path, a) for a in ("q", "dq", "ddq")) and all(callable(getattr(path, a)) for a in ("q", "dq", "ddq")):
        rng = next((getattr(path, a) for a in ("s_range", "path_interval", "range") if hasattr(path, a)), None)
        if rng is None:
            raise InputError(f"{who}: a path object with q(s), dq(s), ddq(s) needs its range as `s_range` (s0, s1)")
        return CallablePath(path.q, path.dq, path.ddq, rng, getattr(path, "breaks", ()), who)
    if hasattr(path, "poses") and hasattr(path, "branch") and hasattr(path, "q"):  # a CartesianPath (a line)
        P = np.asarray(path.poses, dtype=float)
        return CartesianCurve(robot, [Line(tuple(P[0]), tuple(P[-1]))], path.q[0], who)
    if hasattr(path, "points") and hasattr(path, "via_times") and hasattr(path, "q"):  # a ViaPointTrajectory
        return PiecewiseQuadratic(path.t, path.q, path.qd, path.qdd)
    if cartesian or (np.ndim(path) == 3 and np.shape(path)[1:] == (4, 4)):
        return corner_path(robot, list(path), q_ref, who)
    arr = np.asarray(path, dtype=float) if not isinstance(path, (str, bytes)) else None
    if arr is None or arr.ndim != 2:
        raise InputError(f"{who}: path must be an (M, n) array of joint configurations, an object with q(s), dq(s), "
                         f"ddq(s) and s_range, a CartesianPath, a ViaPointTrajectory or a list of poses; got "
                         f"{type(path).__name__}")
    if arr.shape[1] != robot.n:
        raise InputError(f"{who}: the path has {arr.shape[1]} columns but {robot.name} has {robot.n} joints")
    return JointSpline(arr, s, who)


class PiecewiseQuadratic:
    """The path a sampled motion traces, with its own time as the path parameter: on each sample
    interval [t_k, t_k+1) q(s) = q_k + qd_k (s - t_k) + qdd_k (s - t_k)^2 / 2, exact for a motion
    whose acceleration is constant between samples (via_points: every blend starts and ends on a
    sample). dq/ds is 0 where the motion rests (its ends): the speed there is left free."""

    def __init__(self, t, q, qd, qdd):
        self.t, self.qs, self.qds, self.qdds = (np.asarray(a, dtype=float) for a in (t, q, qd, qdd))
        self.s_range = (float(self.t[0]), float(self.t[-1]))
        self.breaks = ()
        change = np.flatnonzero(np.any(np.diff(self.qdds, axis=0) != 0, axis=1)) + 1
        self.joins = tuple(self.t[change])  # where the acceleration changes (the blends' ends)
        self.n = self.qs.shape[1]

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        k = np.clip(np.searchsorted(self.t, s, side="right") - 1, 0, len(self.t) - 2)
        h = (s - self.t[k])[:, None]
        a = self.qdds[k]
        return self.qs[k] + self.qds[k] * h + a * h ** 2 / 2, self.qds[k] + a * h, a.copy()
