"""The problem: its limits, via points, keep-out zones and phases, the checks of its arguments,
and the Problem every solve, check and diagnosis of it reads."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, LimitError
from .objectives import REGISTRY

__all__ = ["METHODS", "TrajectoryOptimizationError", "Limits", "Via", "KeepOut", "Phase", "Problem", "joint_label",
           "joint_units", "vector", "positive_per_joint", "keep_out_zones", "check_args", "check_bounded"]

METHODS = ("shooting", "collocation")


class TrajectoryOptimizationError(LimitError):
    """IPOPT found no trajectory meeting the constraints; the message names the limit that cannot be
    met (from an elastic re-solve) and by how much. `result`: the failed OptimalTrajectory (the
    solver's last iterate, success False); `diagnosis`: the relaxed limits as Violations."""

    def __init__(self, message: str, result=None, diagnosis=None):
        super().__init__(message)
        self.result = result
        self.diagnosis = diagnosis or []


def joint_label(robot, j: int) -> str:
    """"joint 2 (q2)": joint j (0-based) for messages."""
    return f"joint {j + 1} ({robot.spec.joints[j].name})"


def joint_units(robot, j: int) -> tuple[str, str, str]:
    """(position, speed, effort) units of joint j, from the robot file's joint type."""
    joint = robot.spec.joints[j]
    return joint.unit("position"), joint.unit("velocity"), joint.unit("effort")


def vector(name: str, value, n: int, fname: str = "optimal_trajectory") -> np.ndarray:
    """value as n finite numbers, else InputError naming `name`."""
    try:
        a = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{fname}: {name} must be {n} numbers, got {value!r}") from None
    if a.shape != (n,):
        raise InputError(f"{fname}: {name} must have {n} entries (one per joint), got {a.shape[0]}: {value!r}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{fname}: {name} must be finite, got {a.tolist()}")
    return a


def positive_per_joint(name: str, value, n: int, fname: str) -> np.ndarray:
    """A positive limit per joint: a scalar (every joint) or n values; inf means none."""
    try:
        a = np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
    except (TypeError, ValueError):
        raise InputError(f"{fname}: limits[{name!r}] must be a number or {n} numbers, got {value!r}") from None
    bad = np.flatnonzero(~(a > 0))
    if bad.size:
        raise InputError(f"{fname}: limits[{name!r}] must be positive (inf: no limit); joint {bad[0] + 1} has "
                         f"{a[bad[0]]!r}")
    return a


@dataclass(frozen=True)
class Limits:
    """The limits a trajectory keeps, per joint, at the link side: position (n, 2) [rad or m],
    speed (n,) [rad/s or m/s], torque (n,) [N m or N]; inf where there is none.

    From the robot file: qlim, motor.joint_speed_limit = max_speed / |G| and
    motor.joint_torque_limit = peak_torque |G|. `limits=` of optimal_trajectory overrides any of
    them: a Limits, or a mapping with some of the keys "position", "speed", "torque" (a scalar
    applies to every joint)."""

    position: np.ndarray
    speed: np.ndarray
    torque: np.ndarray

    @classmethod
    def of(cls, robot, override=None, fname: str = "optimal_trajectory") -> "Limits":
        n = robot.n
        d = {"position": robot.qlim.copy(),
             "speed": np.array([j.motor.joint_speed_limit for j in robot.spec.joints], dtype=float),
             "torque": np.array([j.motor.joint_torque_limit for j in robot.spec.joints], dtype=float)}
        if override is None:
            return cls(**d)
        if isinstance(override, Limits):
            override = {"position": override.position, "speed": override.speed, "torque": override.torque}
        if not isinstance(override, Mapping):
            raise InputError(f"{fname}: limits must be a Limits or a mapping with keys position, speed, torque; "
                             f"got {override!r}")
        unknown = sorted(set(override) - set(d))
        if unknown:
            raise InputError(f"{fname}: unknown limits {unknown}; the keys are position, speed, torque")
        for key, value in override.items():
            if value is None:
                continue
            if key == "position":
                try:
                    p = np.broadcast_to(np.asarray(value, dtype=float), (n, 2)).copy()
                except (TypeError, ValueError):
                    raise InputError(f"{fname}: limits['position'] must be (n, 2) = ({n}, 2) [lo, hi] rows, "
                                     f"got {value!r}") from None
                bad = np.flatnonzero(~(p[:, 0] < p[:, 1]) | np.isnan(p).any(axis=1))
                if bad.size:
                    raise InputError(f"{fname}: limits['position'] of joint {bad[0] + 1} must be [lo, hi] with "
                                     f"lo < hi, got {p[bad[0]].tolist()}")
                d[key] = p
            else:
                d[key] = positive_per_joint(key, value, n, fname)
        return cls(**d)


@dataclass(frozen=True)
class Via:
    """A point the motion passes at the fraction `at` (0 < at < 1) of its duration: a joint vector
    `q` (n,), or a tool `pose` (a 4x4 matrix or (x, y, z, yaw)) solved by the closed-form IK, on
    the branch nearest `q_ref` (default: the straight joint-space interpolation of the endpoints
    at `at`). It is imposed at the knot nearest at * N (result.via lists the knot and time)."""

    at: float
    q: object = None
    pose: object = None
    q_ref: object = None


@dataclass(frozen=True)
class KeepOut:
    """A vertical cylinder of infinite height the tool point stays out of: center (x, y) [m], radius [m]."""

    center: tuple
    radius: float

    def depth(self, p) -> np.ndarray:
        """How far the tool points p (..., >= 2) are inside the cylinder [m] (negative: outside)."""
        p = np.asarray(p, dtype=float)
        return self.radius - np.hypot(p[..., 0] - self.center[0], p[..., 1] - self.center[1])


def keep_out_zones(keep_out, fname: str) -> list[KeepOut]:
    if keep_out is None:
        return []
    if isinstance(keep_out, (KeepOut, Mapping)) or (len(keep_out) == 3 and np.ndim(keep_out[0]) == 0):
        keep_out = [keep_out]
    out = []
    for i, z in enumerate(keep_out):
        if isinstance(z, Mapping):
            z = KeepOut(tuple(z.get("center", ())), z.get("radius"))
        elif not isinstance(z, KeepOut):
            try:
                x, y, r = (float(v) for v in z)
            except (TypeError, ValueError):
                raise InputError(f"{fname}: keep-out zone {i + 1} must be a KeepOut, (x, y, radius) or "
                                 f"{{'center': (x, y), 'radius': r}}; got {z!r}") from None
            z = KeepOut((x, y), r)
        try:
            c = tuple(float(v) for v in z.center)
            r = float(z.radius)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: keep-out zone {i + 1} needs a centre (x, y) and a radius, got {z!r}") from None
        if len(c) != 2 or not all(map(math.isfinite, c)) or not (math.isfinite(r) and r > 0):
            raise InputError(f"{fname}: keep-out zone {i + 1} needs a finite centre (x, y) and a positive radius, "
                             f"got centre {z.center!r}, radius {z.radius!r}")
        out.append(KeepOut(c, r))
    return out


@dataclass
class Phase:
    """One phase of the motion: N intervals of equal length over a duration T (fixed) or a variable
    (T None, warm-started at T_guess). waypoints: (local knot, q, hard): the warm start passes them
    at rest; a hard one is imposed. constraints: (function (q, qd) -> SX column, lb, ub, family,
    labels, scale, knots 'all' | 'interior' | 'no-start' | 'no-end')."""

    name: str
    N: int
    T: float | None
    T_guess: float
    waypoints: list
    constraints: list = field(default_factory=list)


@dataclass(frozen=True)
class Problem:
    """One optimisation problem as the transcription reads it: the robot, its Limits, the phases,
    the objective's name (objectives.REGISTRY) and the transcription `method`, the model
    Functions fd (q, qd, tau) -> qdd and idf (q, qd, qdd) -> tau (smooth Coulomb friction or
    not), the effort weights (None: 1 / tau_scale^2), the regularization weight, the keep-out
    zones and the RK4 substeps per interval. p: None, or a CasADi MX symbol left a parameter of the
    NLP (a problem built once and solved for many robots: cycle_problem): its entries but the last
    n are what fd and idf take as their last input, its last n the normalised effort's weights."""

    robot: object
    limits: Limits
    phases: list
    objective: str
    method: str
    fd: object
    idf: object
    weights: object
    regularization: float
    keep_out: list
    substeps: int
    p: object = None


def check_args(objective, method, N, substeps, coulomb_eps, fname):
    """The arguments every problem shares, else InputError naming `fname`."""
    if objective not in REGISTRY:
        raise InputError(f"{fname}: objective must be one of {', '.join(REGISTRY)}, got {objective!r}")
    if method not in METHODS:
        raise InputError(f"{fname}: method must be one of {', '.join(METHODS)}, got {method!r}")
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 2:
        raise InputError(f"{fname}: N (the number of intervals) must be an integer >= 2, got {N!r}")
    if substeps is not None and (isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer))
                                 or substeps < 1):
        raise InputError(f"{fname}: substeps must be None (automatic) or a positive integer, got {substeps!r}")
    if coulomb_eps is not None:
        try:
            eps = float(coulomb_eps)
        except (TypeError, ValueError):
            eps = float("nan")
        if not (eps > 0 and math.isfinite(eps)):
            raise InputError(f"{fname}: coulomb_eps must be None (automatic) or a positive joint speed, "
                             f"got {coulomb_eps!r}")


def check_bounded(robot, lim, moving, fname):
    """LimitError for a moving joint with neither a torque nor a speed limit (its minimum time is 0)."""
    for j in np.flatnonzero(moving):
        if not math.isfinite(lim.torque[j]) and not math.isfinite(lim.speed[j]):
            raise LimitError(f"{fname}: {joint_label(robot, j)} moves but has neither a torque nor a speed limit: the "
                             f"minimum time is zero; give its motor peak_torque / max_speed or pass limits=")
