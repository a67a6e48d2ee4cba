"""Cartesian straight lines: the tool along a line, yaw the short way, closed-form IK at every sample.

    res = cartesian_line(robot, (0.3, 0.1, 0.4, 0.0), (-0.2, 0.3, 0.5, pi / 2), t)

Position p(s) = p0 + s (p1 - p0), yaw(s) = yaw0 + s * wrap(yaw1 - yaw0) with the time scaling
s(t) in [0, 1] (quintic: s = 10 tau^3 - 15 tau^4 + 6 tau^5, or trapezoidal). Every sample is
solved by the closed form on ONE elbow branch (the one nearest q_start, or the first), so the
arm never flips mid-path; the joint speeds qd = J^-1 [v; omega_z] are checked against the motor
limits. An unreachable sample is refused with the first such sample's index, time and reason.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .checks import state_vector, time_vector
from .errors import InputError, LimitError, ScaraSymError, UnreachableError
from .ik import poses_to_xyzyaw
from .protocols import RobotLike


@dataclass(frozen=True)
class CartesianPath:
    """A Cartesian line in joint space.

    t (N,), poses (N, 4) as [x, y, z, yaw], q, qd, qdd (N, n), branch (the elbow branch used),
    position_error (N,): |fk(q)[:3, 3] - p(t)| in m, the IK's accuracy at every sample.
    """

    t: np.ndarray
    poses: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    branch: str
    position_error: np.ndarray
    timing: object = None  # the TimeOptimalPath of duration="min" (None otherwise)

    @property
    def positions(self) -> np.ndarray:
        return self.poses[:, :3]


def _scaling(t: np.ndarray, kind: str):
    """s, ds/dt, d2s/dt2 on the samples t (s from 0 to 1 over t[0]..t[-1])."""
    T = t[-1] - t[0]
    tau = (t - t[0]) / T
    if kind == "quintic":
        s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / T
        dds = (60 * tau - 180 * tau**2 + 120 * tau**3) / T**2
        return s, ds, dds
    if kind == "trapezoidal":
        # cruise at 1.5 x the mean speed; blend time tb = T / 3
        v = 1.5 / T
        tb = T - 1.0 / v
        a = v / tb
        tt = t - t[0]
        s = np.where(tt < tb, 0.5 * a * tt**2, np.where(tt <= T - tb, v * tt - 0.5 * v * tb, 1 - 0.5 * a * (T - tt) ** 2))
        ds = np.where(tt < tb, a * tt, np.where(tt <= T - tb, v, a * (T - tt)))
        dds = np.where(tt < tb, a, np.where(tt <= T - tb, 0.0, -a))
        return s, ds, dds
    raise InputError(f"cartesian_line: scaling must be 'quintic' or 'trapezoidal', got {kind!r}")


def _ends(robot, start, end):
    """The two poses as (x, y, z, yaw) each; InputError for a batch."""
    tool_down = robot.closed_form_ik.g["tool_down"] if robot.has_closed_form_ik else False
    ends = []
    for name, pose in (("start", start), ("end", end)):
        X, _tilt, batch = poses_to_xyzyaw(pose, tool_down)
        if batch:
            raise InputError(f"cartesian_line: {name} must be one pose, got a batch of {len(X)}")
        ends.append(X[0])
    return ends


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def ik_on_one_branch(robot: RobotLike, poses, q_start=None, who: str = "cartesian_line", t=None):
    """The closed-form IK of every pose (N, 4) [x, y, z, yaw] on ONE elbow branch: the one nearest
    q_start at the first pose (or the first), followed to the nearest solution on that branch at each
    next pose. Returns (q (N, n), branch). UnreachableError (with .sample) at the first pose out of
    reach, or where the branch becomes unavailable; `who` and the times t (N,) (None: none) name it."""
    poses = np.asarray(poses, dtype=float)
    N = len(poses)
    at = (lambda k: f" (t = {t[k]:.3f} s" if t is not None else " (")
    results, _ = robot.closed_form_ik.solve(poses)
    for k, res in enumerate(results):
        if isinstance(res, ScaraSymError):
            x, y, z, yaw = poses[k]
            err = UnreachableError(f"{who}: the line leaves the workspace at sample {k} of {N}{at(k)}"
                                   f"{', ' if t is not None else ''}tool at ({x:.4f}, {y:.4f}, {z:.4f}) m, yaw "
                                   f"{math.degrees(yaw):.2f} deg): " + "; ".join(getattr(res, "reasons", (str(res),))))
            err.sample = k
            raise err
    # one branch for the whole path: the one nearest q_start at the first sample (or the first)
    first = results[0]
    if q_start is None:
        pick = 0
    else:
        pick = int(np.argmin(np.linalg.norm(first.q - q_start, axis=1)))
    branch = first.branch[pick]
    q = np.empty((N, robot.n))
    q[0] = first.q[pick]
    for k in range(1, N):
        res = results[k]
        ok = [i for i, b in enumerate(res.branch) if b == branch or b == "elbow 0" or branch == "elbow 0"]
        if not ok:
            why = "; ".join(res.rejected) or "no solution on this branch"
            where = f" (t = {t[k]:.3f} s)" if t is not None else ""
            err = UnreachableError(f"{who}: sample {k} of {N}{where}: the {branch} branch is not available ({why}); "
                                   f"the other branch would flip the elbow mid-path")
            err.sample = k
            raise err
        i = min(ok, key=lambda i: float(np.linalg.norm(res.q[i] - q[k - 1])))
        if branch == "elbow 0" and res.branch[i] != "elbow 0":
            branch = res.branch[i]
        q[k] = res.q[i]
    return q, branch


def cartesian_line(robot: RobotLike, start, end, t=None, scaling: str = "quintic", q_start=None,
                   check_speed: bool = True, duration=None, limits=None, grid=None) -> CartesianPath:
    """The straight line from pose `start` to pose `end` (4x4 or (x, y, z, yaw)) over the time vector t.

    t: (N,) strictly increasing times [s], N >= 2; scaling: "quintic" or "trapezoidal"; q_start:
    (n,) the configuration whose elbow branch the path keeps (None: the first); check_speed:
    LimitError when a joint needs more than its motor's speed. Returns a CartesianPath.

    duration="min": the fastest timing of the same line within the limits instead of a time scaling
    (robot.time_optimal_path, at rest at both ends; `limits` and `grid` go to it); t is then the
    number of samples (default 101), spread evenly over the minimum duration, and `timing` holds the
    TimeOptimalPath."""
    fname = "cartesian_line"
    if duration is not None:
        if duration != "min":
            raise InputError(f"{fname}: duration must be None (the times t set it) or 'min' (the fastest timing "
                             f"within the limits), got {duration!r}")
        return _min_time_line(robot, start, end, t, q_start, limits, grid)
    if t is None:
        raise InputError(f"{fname}: give the times t (or duration='min' for the fastest timing)")
    t = time_vector(t, fname)
    if q_start is not None:
        q_start = state_vector(q_start, robot.n, "q_start", fname)
    p0, p1 = _ends(robot, start, end)
    s, ds, dds = _scaling(t, scaling)
    dyaw = _wrap(p1[3] - p0[3])
    poses = np.empty((len(t), 4))
    poses[:, :3] = p0[:3] + s[:, None] * (p1[:3] - p0[:3])
    poses[:, 3] = p0[3] + s * dyaw
    vel = np.empty((len(t), 4))
    vel[:, :3] = ds[:, None] * (p1[:3] - p0[:3])
    vel[:, 3] = ds * dyaw

    q, branch = ik_on_one_branch(robot, poses, q_start, fname, t)
    # joint velocities from the task velocity: [vx, vy, vz, wz] = J_task qd
    J = robot.jacobian(q)
    Jt = J[:, [0, 1, 2, 5], :]
    try:
        qd = np.linalg.solve(Jt, vel[..., None])[..., 0]
    except np.linalg.LinAlgError:
        raise LimitError("cartesian_line: the path passes exactly through the elbow singularity, where the joint "
                         "speeds are unbounded; move the line off the fully stretched or folded arm") from None
    qdd = np.gradient(qd, t, axis=0, edge_order=2)
    if check_speed:
        limits = np.array([j.motor.joint_speed_limit for j in robot.spec.joints])
        over = np.abs(qd) / limits
        if np.any(over > 1):
            k, j = np.unravel_index(int(np.argmax(over)), over.shape)
            jt = robot.spec.joints[j]
            unit = jt.unit("velocity")
            first_k = int(np.argmax((over > 1).any(axis=1)))
            raise LimitError(f"cartesian_line: joint {j + 1} ({jt.name}) needs {abs(qd[k, j]):.3f} {unit} at sample {k} "
                             f"(t = {t[k]:.3f} s); its motor allows {limits[j]:.3f} {unit} (max_speed "
                             f"{jt.motor.max_speed:g} rad/s / |G| {abs(jt.motor.G):g}); first over the limit at sample "
                             f"{first_k}; stretch the duration by at least {over.max():.2f}x")
    err = np.linalg.norm(robot.fk(q)[:, :3, 3] - poses[:, :3], axis=1)
    return CartesianPath(t=t, poses=poses, q=q, qd=qd, qdd=qdd, branch=branch, position_error=err)


def _min_time_line(robot, start, end, samples, q_start, limits, grid) -> CartesianPath:
    """cartesian_line(..., duration="min"): the line timed by robot.time_optimal_path, sampled evenly in time."""
    fname = "cartesian_line"
    ends = _ends(robot, start, end)
    N = 101 if samples is None else samples
    if np.ndim(N) != 0 or int(N) != N or N < 2:
        raise InputError(f"{fname}: with duration='min', t is the number of samples (>= 2), got {samples!r}")
    if q_start is not None:
        q_start = state_vector(q_start, robot.n, "q_start", fname)
    res = robot.time_optimal_path(np.array(ends), limits=limits, grid=grid, cartesian=True, q_ref=q_start)
    t = np.linspace(0.0, res.duration, int(N))
    s, _sd, q, qd, qdd = res.sample(t)
    poses = res.path.poses(s)[0]
    err = np.linalg.norm(robot.fk(q)[:, :3, 3] - poses[:, :3], axis=1)
    return CartesianPath(t=t, poses=poses, q=q, qd=qd, qdd=qdd, branch=res.path.branch, position_error=err,
                         timing=res)
