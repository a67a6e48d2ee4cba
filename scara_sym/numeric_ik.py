"""Numerical inverse kinematics for chains without a closed form: Levenberg-Marquardt with a mask.

The error of a configuration is the 6-vector e = [p* - p(q); log(R* R(q)^T)] (position in m,
orientation as a rotation vector in rad, both in the world frame); the mask keeps the
components that matter, as the toolbox's ikine mask (for a SCARA: [1 1 1 0 0 1]). Each step

    dq = (J_m^T J_m + lambda I)^-1 J_m^T e_m,   q <- clip(q + dq, qlim)

with lambda adapted (smaller after a step that lowers |e|, larger after one that does not).
The result says whether it converged, with what residual and after how many iterations;
it never passes a non-converged answer off as a solution.

One step (the error and Jacobian at q, the damped solve, the clipped trial point and its error)
is one CasADi Function of (q, target, lambda) built once per robot and mask from the robot's own
fk and Jacobian, so an iteration costs one low-overhead call, not a dozen numpy ones.

Which components a chain controls (`task_mask`) follows from its Jacobian at a few random
configurations: the rows that move (not identically zero) and the rank. A planar 2R arm moves
x, y and rz with rank 2 and gets [x y] (its position; rz follows from it up to the elbow
branch); a planar 3R arm gets [x y rz]; a six-axis arm all six; a one-joint pendulum rz.
"""
from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ._calls import FastFunction
from .checks import state_vector
from .errors import InputError, UnreachableError
from .protocols import RobotLike

#: the task components, in the order of the Jacobian's rows and of a mask
COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class NumericIKResult:
    """q (n,), converged, residual (norm of the masked error: m and rad mixed), iterations, reason,
    and mask: the six 0/1 flags [x y z rx ry rz] of the components matched (`components` names them)."""

    q: np.ndarray
    converged: bool
    residual: float
    iterations: int
    reason: str
    mask: tuple[int, ...] = field(default=(1, 1, 1, 1, 1, 1))

    @property
    def components(self) -> tuple[str, ...]:
        """The names of the task components matched, e.g. ("x", "y", "rz")."""
        return tuple(c for c, m in zip(COMPONENTS, self.mask) if m)


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """log(R) as a rotation vector (axis * angle), robust near 0 and pi."""
    c = np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)
    angle = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    if math.pi - angle < 1e-6:
        # near pi: the axis from the largest diagonal entry of (R + I) / 2
        B = (R + np.eye(3)) / 2
        k = int(np.argmax(np.diag(B)))
        axis = B[:, k] / math.sqrt(max(B[k, k], 1e-300))
        if np.dot(axis, w) < 0:
            axis = -axis
        return angle * axis / np.linalg.norm(axis)
    return angle / (2 * math.sin(angle)) * w


def pose_error(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """[p* - p; log(R* R^T)], the 6-vector the solver drives to zero."""
    return np.concatenate([T_target[:3, 3] - T[:3, 3], rotation_vector(T_target[:3, :3] @ T[:3, :3].T)])


def _names(mask) -> str:
    return "[" + " ".join(c if m else "." for c, m in zip(COMPONENTS, mask)) + "]"


# -------------------------------------------------------------------------------------------------
# which task components a chain controls

#: how many more starts ik() tries (uniform within the limits, fixed seed) when the first does not converge,
#: each for at most RESTART_ITER iterations (a start that converges does so in a few; as the toolbox's
#: ik_LM, which tries up to 100)
RESTARTS = 40
RESTART_ITER = 30


class _PerRobot:
    """What the solver keeps per Robot (a Robot is immutable): limits, starts, task, step Functions."""

    def __init__(self, robot: RobotLike):
        self.lo, self.hi = robot.qlim[:, 0], robot.qlim[:, 1]
        lo, hi = self.lo.copy(), self.hi.copy()
        span = np.where(np.array([t == "R" for t in robot.joint_types]), math.pi, 1.0)
        lo[~np.isfinite(lo)] = -span[~np.isfinite(lo)]
        hi[~np.isfinite(hi)] = span[~np.isfinite(hi)]
        self.finite = (lo, hi)
        self.middle = (lo + hi) / 2
        self.starts = np.random.default_rng(0).uniform(lo, hi, size=(RESTARTS, robot.n))
        self.task = None
        self.masks: dict = {}  # mask as given (hashable) -> checked 0/1 tuple
        self.steps: dict = {}  # rows -> FastFunction


_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _per_robot(robot: RobotLike) -> _PerRobot:
    got = _CACHE.get(robot)
    if got is None:
        got = _CACHE[robot] = _PerRobot(robot)
    return got


def _finite_limits(robot: RobotLike) -> tuple[np.ndarray, np.ndarray]:
    return _per_robot(robot).finite


def _choose(robot: RobotLike, samples: int = 8, seed: int = 0) -> tuple[tuple[int, ...] | None, str]:
    lo, hi = _finite_limits(robot)
    Q = np.random.default_rng(seed).uniform(lo, hi, size=(samples, robot.n))
    J = robot.jacobian(Q)  # (samples, 6, n)
    scale = max(1.0, float(np.abs(J).max()))
    moving = [i for i in range(6) if np.abs(J[:, i, :]).max() > 1e-9 * scale]

    def rank(rows) -> int:
        if not rows:
            return 0
        return max(int(np.linalg.matrix_rank(Jk[rows], tol=1e-8 * scale)) for Jk in J)

    r = rank(list(range(6)))
    moving_txt = ", ".join(COMPONENTS[i] for i in moving)
    candidates = [
        (moving, "every component that moves"),
        ([i for i in moving if i < 3], "the position (the orientation follows from it)"),
        ([i for i in moving if i >= 3], "the orientation (the position follows from it)"),
    ]
    if robot.n in (4, 5):
        candidates.append(([0, 1, 2, 5], "the SCARA-like choice for four or five joints"))
    for rows, why in candidates:
        if rows and len(rows) == r and rank(rows) == r:
            mask = tuple(int(i in rows) for i in range(6))
            return mask, (f"{robot.name}: its {robot.n} joint{'s' if robot.n > 1 else ''} move {moving_txt} with rank "
                          f"{r}; ik matches {_names(mask)}, {why}")
    return None, (f"{robot.name} ({robot.n} joints {robot.joint_types}) moves {moving_txt} with rank {r}: which "
                  f"{r} of them to match is not clear from the chain; give them with robot.ik(pose, mask=[x, y, z, "
                  f"rx, ry, rz]) (six 0/1 flags, at most {robot.n} of them 1)")


def task_mask(robot: RobotLike) -> tuple[tuple[int, ...] | None, str]:
    """(mask, explanation): the six 0/1 flags [x y z rx ry rz] robot.ik matches by default for a chain
    without a closed form (None when the chain does not tell: ik then asks for its `mask` argument),
    chosen from the Jacobian at 8 random configurations within the limits; in order of preference:
    every row that moves, when they are independent (rank = their number: a planar 3R arm's
    [x y rz], a six-axis arm's all six); else the moving position rows (a planar 2R arm's [x y]);
    else the moving orientation rows (a one-joint pendulum's rz); for four or five joints the
    SCARA-like [x y z rz] when those rows are independent."""
    cache = _per_robot(robot)
    if cache.task is None:
        cache.task = _choose(robot)
    return cache.task


def check_mask(robot: RobotLike, mask, who: str = "ik_numeric") -> tuple[int, ...]:
    """mask as six 0/1 ints, or InputError naming the argument."""
    masks = _per_robot(robot).masks
    key = tuple(mask) if isinstance(mask, (tuple, list)) else None
    try:
        got = masks.get(key) if key is not None else None
    except TypeError:  # unhashable entries (they fail the check below)
        key = got = None
    if got is not None:
        return got
    got = _check_mask(robot, mask, who)
    if key is not None:
        masks[key] = got
    return got


def _check_mask(robot: RobotLike, mask, who: str) -> tuple[int, ...]:
    try:
        m = np.asarray(mask, dtype=float)
    except (TypeError, ValueError):
        m = None
    if m is None or m.shape != (6,) or not np.all((m == 0) | (m == 1)) or m.sum() == 0:
        raise InputError(f"{who}: mask must be six 0/1 flags [x y z rx ry rz] with at least one 1, got {mask!r}")
    if m.sum() > robot.n:
        raise InputError(f"{who}: the mask asks for {int(m.sum())} task components but {robot.name} has "
                         f"{robot.n} joint{'s' if robot.n > 1 else ''}; mask the components that do not matter "
                         f"(the toolbox's [1 1 1 0 0 1] for a SCARA; robot.ik chooses them itself when mask=None)")
    return tuple(int(v) for v in m)


# -------------------------------------------------------------------------------------------------
# one Levenberg-Marquardt step as one CasADi Function

def _rotation_vector_sx(R):
    """rotation_vector() in CasADi SX (the same three cases; if_else keeps the untaken branch's
    division by zero out of the result)."""
    c = ca.fmin(ca.fmax((R[0, 0] + R[1, 1] + R[2, 2] - 1) / 2, -1), 1)
    angle = ca.acos(c)
    w = ca.vertcat(R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1])
    general = angle / (2 * ca.sin(angle)) * w
    B = (R + ca.SX.eye(3)) / 2
    cols = [B[:, k] / ca.sqrt(ca.fmax(B[k, k], 1e-300)) for k in range(3)]
    axis = ca.if_else(ca.logic_and(B[0, 0] >= B[1, 1], B[0, 0] >= B[2, 2]), cols[0],
                      ca.if_else(B[1, 1] >= B[2, 2], cols[1], cols[2]))
    axis = ca.if_else(ca.dot(axis, w) < 0, -axis, axis)
    near_pi = angle * axis / ca.norm_2(axis)
    return ca.if_else(angle < 1e-9, 0.5 * w, ca.if_else(math.pi - angle < 1e-6, near_pi, general))


def _step_function(robot: RobotLike, rows: tuple[int, ...]) -> FastFunction:
    """(q, target [p*, R* row-major], lambda) -> (|e_m(q)|, q_new = clip(q + dq, qlim), |e_m(q_new)|),
    dq = (J_m^T J_m + lambda I)^-1 J_m^T e_m."""
    per_robot = _per_robot(robot).steps
    f = per_robot.get(rows)
    if f is not None:
        return f
    n = robot.n
    q = ca.SX.sym("q", n)
    target = ca.SX.sym("target", 12)
    lam = ca.SX.sym("lam", 1)
    p_t = target[0:3]
    R_t = ca.reshape(target[3:12], 3, 3).T  # row-major in
    fk, jac = robot.functions["fk"], robot.functions["jacobian"]
    sel = list(rows)

    def error(qq):
        T = fk(qq)
        e = ca.vertcat(p_t - T[0:3, 3], _rotation_vector_sx(R_t @ T[0:3, 0:3].T))
        return e[sel]

    e = error(q)
    Jm = jac(q)[sel, :]
    dq = ca.solve(Jm.T @ Jm + lam * ca.SX.eye(n), Jm.T @ e)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    q_new = ca.fmin(ca.fmax(q + dq, ca.DM(lo)), ca.DM(hi))
    step = ca.Function("ik_step", [q, target, lam], [ca.norm_2(e), q_new, ca.norm_2(error(q_new))],
                       ["q", "target", "lam"], ["err", "q_new", "err_new"])
    f = per_robot[rows] = FastFunction(step, None, shapes=[(), (n,), ()])
    return f


def _target_vector(T: np.ndarray) -> np.ndarray:
    return np.concatenate([T[:3, 3], T[:3, :3].reshape(-1)])


def solve(robot: RobotLike, T_target, q0=None, mask=(1, 1, 1, 1, 1, 1), tol: float = 1e-10, max_iter: int = 200,
          lam: float = 1e-3) -> NumericIKResult:
    """Levenberg-Marquardt from q0 (default: the middle of the joint limits) to the 4x4 pose T_target.
    mask None: the components task_mask(robot) chooses (InputError when the chain does not tell)."""
    T_target = np.asarray(T_target, dtype=float)
    if T_target.shape != (4, 4) or not np.all(np.isfinite(T_target)):
        raise InputError(f"ik_numeric: the target must be one finite 4x4 pose, got shape {T_target.shape}")
    if mask is None:
        mask, why = task_mask(robot)
        if mask is None:
            raise InputError(f"ik_numeric: {why}")
    mask = check_mask(robot, mask)
    cache = _per_robot(robot)
    if q0 is None:
        q = cache.middle.copy()
    else:
        q = np.minimum(np.maximum(state_vector(q0, robot.n, "q0", "ik_numeric"), cache.lo), cache.hi)
    step = _step_function(robot, tuple(i for i in range(6) if mask[i]))
    target = _target_vector(T_target)
    lam_box = np.array([float(lam)])
    err, q_new, err_new = step(q, target, lam_box)
    it = 0
    while not err < tol:
        if it == max_iter:
            return NumericIKResult(q, False, err, max_iter, f"not converged after {max_iter} iterations", mask)
        while not err_new < err:
            lam_box[0] *= 4
            if lam_box[0] > 1e8:
                return NumericIKResult(q, False, err, it + 1, "stalled: no step lowers the error (a local minimum, "
                                       "a joint limit in the way, or an unreachable target)", mask)
            _, q_new, err_new = step(q, target, lam_box)
        q, err = q_new, err_new
        lam_box[0] = max(lam_box[0] / 3, 1e-12)
        it += 1
        if err < tol:
            break
        _, q_new, err_new = step(q, target, lam_box)
    return NumericIKResult(q, True, err, it, "converged", mask)


def ik(robot: RobotLike, pose, q_ref=None, mask=None, tol: float = 1e-10, max_iter: int = 200) -> np.ndarray:
    """robot.ik for a chain without a closed form: one 4x4 pose -> (n,), a batch (N, 4, 4) -> (N, n).

    From q_ref (per pose, or one for all; None: the middle of the limits), then, if that does not
    converge, from up to RESTARTS other starts (RESTART_ITER iterations each); UnreachableError when none converges (names the sample,
    the components matched and the best residual)."""
    T = np.asarray(pose, dtype=float)
    if T.shape[-2:] != (4, 4) or T.ndim not in (2, 3):
        raise InputError(f"ik: {robot.name} has no closed-form IK; the numerical solver takes a 4x4 pose or a "
                         f"batch (N, 4, 4), got shape {T.shape}")
    batch = T.ndim == 3
    Ts = T.reshape(-1, 4, 4)
    N = len(Ts)
    if mask is None:
        mask, why = task_mask(robot)
        if mask is None:
            raise InputError(f"ik: {why}")
    mask = check_mask(robot, mask, "ik")
    ref = None if q_ref is None else np.asarray(q_ref, dtype=float)
    if ref is not None and not (ref.shape == (robot.n,) or ref.shape == (N, robot.n)):
        raise InputError(f"ik: q_ref must have shape ({robot.n},) or ({N}, {robot.n}), got {ref.shape}")
    starts = _per_robot(robot).starts
    out = np.empty((N, robot.n))
    for k in range(N):
        q0 = None if ref is None else (ref if ref.ndim == 1 else ref[k])
        # from q_ref the full max_iter; the middle of the limits is one start among others
        res = solve(robot, Ts[k], q0=q0, mask=mask, tol=tol,
                    max_iter=max_iter if q0 is not None else min(max_iter, RESTART_ITER))
        best = res
        for s in starts:
            if res.converged:
                break
            res = solve(robot, Ts[k], q0=s, mask=mask, tol=tol, max_iter=min(max_iter, RESTART_ITER))
            if res.residual < best.residual:
                best = res
        if not res.converged:
            where = f"sample {k}: " if batch else ""
            err = UnreachableError(
                f"{robot.name}: {where}numerical IK did not converge ({best.reason}), matching {_names(mask)} "
                f"from {1 + RESTARTS} starts: best residual {best.residual:.3g} (m and rad mixed) after "
                f"{best.iterations} iterations; the pose may be out of reach")
            err.sample = k if batch else None
            raise err
        out[k] = res.q
    return out if batch else out[0]
