"""Joint-space trajectories: quintic (jtraj), trapezoidal velocity (lspb) and multi-segment
through via points (mstraj).

    t = np.arange(101) * 0.05                          # 0:0.05:5, 101 samples
    q, qd, qdd = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)
    tau = robot.inverse_dynamics(q, qd, qdd)           # one batch call, (101, 4)
    q, qd, qdd = trapezoidal([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)
    limits = [j.motor.joint_speed_limit for j in robot.spec.joints]
    traj = via_points([[1, 0, 0.1, 0], [1, 1, 0.1, 1]], dt=0.01, qd_max=limits, t_acc=0.2, q0=[0, 0, 0, 0])
    traj.t, traj.q, traj.via_times                     # (N,), (N, 4), (3,)

Every function returns float64 arrays of shape (N, n); lists are accepted; bad input raises
InputError naming the function, the argument, the joint or sample and the value.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import format_values, per_joint, positive_number, state_vector, table, time_vector
from .errors import InputError

__all__ = ["quintic", "trapezoidal", "via_points", "ViaPointTrajectory", "cartesian_line", "CartesianPath"]


def quintic(q0, q1, t, qd0=None, qd1=None, qdd0=None, qdd1=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic polynomial joint trajectory from q0 at t[0] to q1 at t[-1], like MATLAB's
    jtraj(q0, q1, t) with a time vector (which takes t[0] = 0).

    Per joint, with s = (t - t[0]) / T, T = t[-1] - t[0] and h = q1 - q0:
        q(s) = q0 + v0 s + a0/2 s^2 + c3 s^3 + c4 s^4 + c5 s^5
        c3 = 10 h - 6 v0 - 4 v1 - (3 a0 - a1) / 2
        c4 = -15 h + 8 v0 + 7 v1 + (3 a0 - 2 a1) / 2
        c5 = 6 h - 3 v0 - 3 v1 - (a0 - a1) / 2
    where v = qd T and a = qdd T^2 are the boundary velocities and accelerations in s. Then
    qd = q'(s) / T and qdd = q''(s) / T^2. The boundary velocities and accelerations default
    to zero (a rest-to-rest move).

    q0, q1: (n,) start and end [rad or m]; t: (N,) strictly increasing times [s], N >= 2;
    qd0, qd1: (n,) boundary velocities [rad/s or m/s]; qdd0, qdd1: (n,) boundary
    accelerations [rad/s^2 or m/s^2].
    Returns q, qd, qdd, each of shape (N, n). Raises InputError naming the bad argument.
    """
    fname = "quintic"
    q0 = state_vector(q0, None, "q0", fname)
    n = q0.shape[0]
    q1 = state_vector(q1, n, "q1", fname, like="q0")
    t = time_vector(t, fname)
    zero = np.zeros(n)
    v0, v1, a0, a1 = (zero if v is None else state_vector(v, n, name, fname, like="q0")
                      for name, v in (("qd0", qd0), ("qd1", qd1), ("qdd0", qdd0), ("qdd1", qdd1)))
    T = t[-1] - t[0]
    v0, v1, a0, a1 = v0 * T, v1 * T, a0 * T * T, a1 * T * T
    h = q1 - q0
    c = np.stack([q0, v0, a0 / 2,
                  10 * h - 6 * v0 - 4 * v1 - (3 * a0 - a1) / 2,
                  -15 * h + 8 * v0 + 7 * v1 + (3 * a0 - 2 * a1) / 2,
                  6 * h - 3 * v0 - 3 * v1 - (a0 - a1) / 2])  # (6, n): coefficient of s^k in row k
    s = (t - t[0]) / T
    S = s[:, None] ** np.arange(6)  # (N, 6)
    k = np.arange(6)
    q = S @ c
    qd = (S[:, :5] @ (k[1:, None] * c[1:])) / T
    qdd = (S[:, :4] @ ((k[2:] * (k[2:] - 1))[:, None] * c[2:])) / (T * T)
    q[-1] = q1  # the end position exactly, not up to the rounding of the coefficient sum
    return q, qd, qdd


def trapezoidal(q0, q1, t, v=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trapezoidal-velocity joint trajectory (LSPB: linear segment with parabolic blends) from q0
    at t[0] to q1 at t[-1], like MATLAB's lspb / mtraj(@lspb, q0, q1, t); every joint takes the
    same duration.

    Per joint, with T = t[-1] - t[0], tau = t - t[0], h = q1 - q0 and cruise velocity V (the
    sign of h, speed |V|):
        blend time    t_b = T - h / V = T - |h| / |V|,    acceleration a = V / t_b
        q(tau) = q0 + a tau^2 / 2                   0 <= tau <= t_b          (accelerate)
               = (q0 + q1 - V T) / 2 + V tau        t_b < tau <= T - t_b     (cruise)
               = q1 - a (T - tau)^2 / 2             T - t_b < tau <= T       (brake)
    By duration (v None): |V| = 1.5 |h| / T, the toolbox's choice, so t_b = T / 3 and
    a = 4.5 h / T^2. By speed: v[j] is joint j's cruise speed; it must lie in
    (|h| / T, 2 |h| / T]: at the average speed |h| / T no time is left for the blends (t_b = 0,
    infinite acceleration), at twice it the cruise vanishes (t_b = T / 2, a triangular profile),
    and a faster speed cannot be reached and shed again within |h|. A joint with h = 0 stays at
    rest and its v is not checked.

    q0, q1: (n,) start and end [rad or m]; t: (N,) strictly increasing times [s], N >= 2;
    v: (n,) cruise speeds >= 0 [rad/s or m/s], or None.
    Returns q, qd, qdd, each (N, n): position continuous and C1, acceleration piecewise constant
    (a, 0, -a). Raises InputError naming the argument, and for v every joint out of its range
    with the admissible range.
    """
    fname = "trapezoidal"
    q0 = state_vector(q0, None, "q0", fname)
    n = q0.shape[0]
    q1 = state_vector(q1, n, "q1", fname, like="q0")
    t = time_vector(t, fname)
    T = t[-1] - t[0]
    h = q1 - q0
    moving = h != 0
    avg = np.abs(h) / T
    if v is None:
        speed = 1.5 * avg
    else:
        speed = state_vector(v, n, "v", fname, like="q0")
        neg = np.flatnonzero(speed < 0)
        if neg.size:
            raise InputError(f"{fname}: argument 'v' is a speed (>= 0; the direction is that of q1 - q0), but joint "
                             f"{neg[0] + 1} has v = {float(speed[neg[0]])!r} (v = {format_values(speed)})")
        problems = []
        for j in np.flatnonzero(moving):
            lo, hi, s = avg[j], 2 * avg[j], speed[j]
            if s <= lo:
                why = "at or below the average speed no time is left to accelerate"
            elif s > hi * (1 + 1e-12):  # 2 |h| / T computed by the caller may be an ulp above ours
                why = "above twice the average speed the blends overlap: reaching v and braking covers more than |h|"
            else:
                continue
            problems.append(f"joint {j + 1}: v = {s:.6g} is outside the admissible range ({lo:.6g}, {hi:.6g}] per "
                            f"second, i.e. (|h| / T, 2 |h| / T] for h = q1 - q0 = {h[j]:.6g} and T = {T:.6g} s ({why})")
        if problems:
            raise InputError(f"{fname}: cruise speed 'v' cannot make the move in the given time: " + "; ".join(problems))
        speed = np.minimum(speed, 2 * avg)
    # stationary joints: any positive speed keeps the formulas finite; h = 0 makes them zero
    V = np.where(moving, np.sign(h) * speed, 1.0)
    tb = np.where(moving, T - np.abs(h) / np.where(moving, speed, 1.0), T / 2)
    a = np.where(moving, V / tb, 0.0)
    V = np.where(moving, V, 0.0)
    tau = (t - t[0])[:, None]
    accel, brake = tau <= tb, tau > T - tb
    tail = T - tau
    q = np.where(accel, q0 + a * tau**2 / 2, np.where(brake, q1 - a * tail**2 / 2, (q0 + q1 - V * T) / 2 + V * tau))
    qd = np.where(accel, a * tau, np.where(brake, a * tail, V)) + 0.0  # + 0.0: no -0.0 at rest
    qdd = np.where(accel, a, np.where(brake, -a, 0.0)) + 0.0
    q[0], q[-1] = q0, q1  # the end points exactly, not up to rounding
    return q, qd, qdd


@dataclass(frozen=True)
class ViaPointTrajectory:
    """A multi-segment trajectory through via points (the result of `via_points`).

    t: (N,) sample times from 0 [s], uniform step dt; q, qd, qdd: (N, n) [rad or m, per s, per s^2].
    points: (m+1, n) the start and the via points, in order (the last one is the end).
    via_times: (m+1,) the middle of each point's blend [s]: the linear segments meet there. The
    motion starts at rest at points[0] at t = 0 and ends at rest at points[-1] at t[-1].
    segment_durations: (m,) [s]; segment_velocity: (m, n) the cruise velocity of each segment.
    slowest_joint: (m,) 0-based index of the joint whose speed limit set each segment's duration.
    blend_limited: (m,) True where the segment was lengthened so that its blends fit.
    t_acc: (m+1,) the blend durations used [s] (t_acc rounded up to a multiple of 2 dt).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    points: np.ndarray
    via_times: np.ndarray
    segment_durations: np.ndarray
    segment_velocity: np.ndarray
    slowest_joint: np.ndarray
    blend_limited: np.ndarray
    t_acc: np.ndarray
    dt: float
    timing: object = None  # the TimeOptimalPath of duration="min" (None otherwise)

    @property
    def via_offset(self) -> np.ndarray:
        """(m+1, n): q(via_times[k]) - points[k] = (v_{k+1} - v_k) t_acc_k / 8, how far the blend
        passes from each point (zero at rest, i.e. where the velocity does not change)."""
        v = np.vstack([np.zeros((1, self.points.shape[1])), self.segment_velocity,
                       np.zeros((1, self.points.shape[1]))])
        return np.diff(v, axis=0) * self.t_acc[:, None] / 8


_MAX_SAMPLES = 10_000_000


def _ceil_steps(x: np.ndarray, step: float) -> np.ndarray:
    """The number of steps of length `step` that covers x, tolerant of round-off in x / step."""
    return np.ceil(np.asarray(x) / step * (1 - 1e-12)).astype(np.int64)


def via_points(vias, dt, qd_max, t_acc, q0=None, duration=None, robot=None, limits=None,
               grid=None) -> ViaPointTrajectory:
    """Multi-segment joint trajectory through via points with per-joint speed limits and parabolic
    blends, sampled every dt, like MATLAB's mstraj(vias, qd_max, [], q0, dt, t_acc).

    With points P_0 (q0, or the first row of vias when q0 is None) ... P_m:
      segment k (P_{k-1} -> P_k) lasts T_k = max_j |P_kj - P_(k-1)j| / qd_max_j, the time of its
        slowest joint at that joint's speed limit, rounded up to a multiple of dt and lengthened
        (if needed) to (t_acc_{k-1} + t_acc_k) / 2 so that its blends fit; its cruise velocity is
        v_k = (P_k - P_{k-1}) / T_k, so |qd_j| <= qd_max_j throughout (blends interpolate it);
      at every point P_k, with v_0 = v_{m+1} = 0 (rest at both ends), a blend of duration t_acc_k
        centred on via_times[k] changes the velocity linearly from v_k to v_{k+1}, at constant
        acceleration (v_{k+1} - v_k) / t_acc_k. In closed form, with b_k the blend's start:
            q(t) = P_0 + sum_k (v_{k+1} - v_k) R(t - b_k; t_acc_k),
            R(u; c) = 0 (u <= 0),  u^2 / (2 c) (0 <= u <= c),  u - c / 2 (u >= c).
    The path starts at P_0 and ends at P_m at rest, exactly, and passes within
    |v_{k+1} - v_k| t_acc_k / 8 of each interior point (`via_offset`), as every blended
    trajectory does. t_acc is rounded up to a multiple of 2 dt so that every blend starts, ends
    and is centred on a sample. Unlike the toolbox's mstraj (whose blends are quintic, and
    whose segment times add the blend time), the blends are parabolic: the acceleration is
    piecewise constant, and the speed limits hold exactly.

    vias: (m, n) via points, one per row [rad or m] (with q0 None: (m+1, n), the first row the
    start); dt: sample step [s] > 0; qd_max: (n,) or one number, speed limits > 0 [rad/s or
    m/s] (inf: no limit); t_acc: blend duration [s] > 0, one number or (m+1,) one per point
    (start, vias, end); q0: (n,) start, or None.
    Returns a ViaPointTrajectory (t, q, qd, qdd, via_times, segment durations, ...).

    duration="min" (with `robot`): the same geometric path (the curve the blended motion traces)
    in the fastest timing the robot's limits allow (robot.time_optimal_path with `limits` and
    `grid`), sampled every dt (the last step shorter); via_times are when it passes the blend
    centres, segment_velocity the mean velocity between them, `timing` the TimeOptimalPath.
    """
    fname = "via_points"
    if duration is not None and duration != "min":
        raise InputError(f"{fname}: duration must be None (the speed limits set it) or 'min' (the fastest timing "
                         f"of the same path within a robot's limits), got {duration!r}")
    if duration == "min" and robot is None:
        raise InputError(f"{fname}: duration='min' needs the robot whose limits time the path (robot=...)")
    P = table(vias, "vias", fname, expected="a 2-D array, one via point per row (m, n)")
    n = P.shape[1]
    if q0 is not None:
        start = state_vector(q0, n, "q0", fname, like="each row of 'vias'")
        P = np.vstack([start, P])
    if P.shape[0] < 2:
        raise InputError(f"{fname}: need a start and at least one more point, got {P.shape[0]} point in all "
                         f"(give q0, or at least 2 rows of 'vias')")
    m = P.shape[0] - 1
    dt = positive_number(dt, "dt", fname)
    qd_max = per_joint(qd_max, n, "qd_max", fname, positive=True, finite=False)
    ta_req = per_joint(t_acc, m + 1, "t_acc", fname, positive=True, what="point")

    ka = 2 * _ceil_steps(ta_req, 2 * dt)  # blend lengths in samples, even
    delta = np.diff(P, axis=0)  # (m, n)
    axis_time = np.abs(delta) / qd_max  # (m, n); 0 where a joint does not move
    slowest = np.argmax(axis_time, axis=1)
    k_speed = _ceil_steps(axis_time.max(axis=1), dt)
    k_blend = (ka[:-1] + ka[1:]) // 2
    kT = np.maximum(k_speed, k_blend)
    total = int(ka[0] // 2 + kT.sum() + ka[-1] // 2)
    if total + 1 > _MAX_SAMPLES:
        raise InputError(f"{fname}: the trajectory lasts {total * dt:.6g} s, {total + 1} samples at dt = {dt!r}, "
                         f"more than {_MAX_SAMPLES}: choose a larger dt")

    T = kT * dt
    vel = delta / T[:, None]  # (m, n)
    dv = np.diff(np.vstack([np.zeros((1, n)), vel, np.zeros((1, n))]), axis=0)  # (m+1, n)
    centre = ka[0] // 2 + np.concatenate([[0], np.cumsum(kT)])  # via k's blend centre, in samples
    begin = centre - ka // 2
    ta = ka * dt

    idx = np.arange(total + 1)
    u_steps = idx[:, None] - begin[None, :]  # (N, m+1), exact integers
    u = u_steps * dt
    inside = (u_steps >= 0) & (u_steps < ka)
    R = np.where(u_steps <= 0, 0.0, np.where(inside, u**2 / (2 * ta), u - ta / 2))
    dR = np.clip(u / ta, 0.0, 1.0)
    ddR = np.where(inside, 1.0 / ta, 0.0)
    q = P[0] + R @ dv
    qd = dR @ dv
    qdd = ddR @ dv
    q[0], q[-1] = P[0], P[-1]
    qd[0], qd[-1] = 0.0, 0.0
    traj = ViaPointTrajectory(t=idx * dt, q=q, qd=qd, qdd=qdd, points=P, via_times=centre * dt,
                              segment_durations=T, segment_velocity=vel, slowest_joint=slowest,
                              blend_limited=kT > k_speed, t_acc=ta, dt=dt)
    return traj if duration is None else _min_time(traj, robot, limits, grid)


def _min_time(traj: ViaPointTrajectory, robot, limits, grid) -> ViaPointTrajectory:
    """via_points(..., duration="min"): the traced path timed by robot.time_optimal_path, sampled every dt."""
    res = robot.time_optimal_path(traj, limits=limits, grid=grid)
    dt = traj.dt
    t = np.arange(0.0, res.duration, dt)
    t = np.append(t[t < res.duration - 1e-9 * dt], res.duration)
    s, _sd, q, qd, qdd = res.sample(t)
    # the blend centres: when the path parameter (the original motion's time) passes via_times
    via_t = np.interp(traj.via_times, res.s, res.t)
    seg = np.diff(via_t)
    vel = np.diff(traj.points, axis=0) / np.where(seg > 0, seg, np.inf)[:, None]
    return ViaPointTrajectory(t=t, q=q, qd=qd, qdd=qdd, points=traj.points, via_times=via_t, segment_durations=seg,
                              segment_velocity=vel, slowest_joint=traj.slowest_joint,
                              blend_limited=traj.blend_limited, t_acc=traj.t_acc, dt=dt, timing=res)


# The Cartesian straight line lives with the IK it needs; it is a trajectory generator like the others.
from .cartesian import CartesianPath, cartesian_line  # noqa: E402,F401
