"""Trajectory optimisation: minimum-time, minimum-effort and minimum-energy motions under the joint,
speed and motor-torque limits, by direct transcription of the generated dynamics Functions, solved
by IPOPT through CasADi; and the standard SCARA pick-and-place ("Adept") cycle.

    from scara_sym import optimize
    res = optimize.optimal_trajectory(robot, [0, 0, 0, 0], [pi / 2, -pi / 4, 0.1, pi / 2])   # minimum time
    res.duration, res.t, res.q, res.qd, res.qdd, res.tau, res.status, res.iterations
    res.violations["torque"], res.resim.max_deviation        # the checks, see below
    optimize.optimal_trajectory(robot, q0, q1, "effort", T=1.0, via=[Via(0.5, pose=(0.3, 0.1, 0.5, 0))],
                                keep_out=[KeepOut((0.3, 0.0), 0.05)])
    cyc = optimize.pick_and_place_cycle(robot)               # up 25 mm, across 305 mm, down, and back
    optimize.plot_optimal(res, robot, "optimal.png")

The problem, for x = [q; qd] (n joints), over [0, T]:

    minimise   T                               (objective "time")
               int sum_i w_i tau_i^2 dt          ("effort", T given; w_i = 1 / tau_max_i^2 by default)
               int sum_i max(tau_i qd_i, 0) dt   ("energy", T given: the positive mechanical work, the
                                                  energy of scara_sym.sizing; motors do not regenerate)
    subject to x' = [qd; FD(q, qd, tau)], x(0) = [q0; 0], x(T) = [q1; 0]   (rest at both ends)
               q_lo <= q <= q_hi, |qd_i| <= qd_max_i, |tau_i| <= tau_max_i      (link side: the motor's
               peak_torque |G| and max_speed / |G| from the robot file, unless `limits` overrides)
               q(t_v) = q_v at the via points (joint vectors, or poses through the closed-form IK)
               (x - cx)^2 + (y - cy)^2 >= r^2 for the tool position of fk(q) (keep-out cylinders)

Transcription (`method`), N intervals of h = T / N, knots t_k = k h, k = 0..N:

* "shooting" (the default): multiple shooting. The states x_k at the knots and a torque tau_k
  held over [t_k, t_k+1) (zero-order hold, what a digital drive does) are the unknowns; the
  defect x_k+1 - RK4(x_k, tau_k, h) = 0 (`substeps` classic RK4 steps on the generated
  forward_dynamics Function, qdd = M^-1 (tau - C qd - G - F)) ties them. Torque limits are then
  simple bounds on the unknowns, which IPOPT keeps exactly: the minimum-time torques ride their
  limits (bang-bang), and a bang-bang answer with switches at knots is represented exactly.
* "collocation": inverse dynamics as the path constraint. q, qd and qdd at the knots are the
  unknowns, qdd piecewise linear (q a C2 cubic spline: q_k+1 = q_k + h qd_k + h^2 (2 qdd_k +
  qdd_k+1) / 6, qd_k+1 = qd_k + h (qdd_k + qdd_k+1) / 2, exact for that spline); the torque is
  the expression tau_k = ID(q_k, qd_k, qdd_k) = M qdd + C qd + G + F at each knot (no M^-1
  anywhere) with |tau_k| <= tau_max as a nonlinear constraint, and is interpolated linearly.

Measured on the tutorial's SCARA, example 4's move in minimum time (scara_sym.bench_opt, a shared
2-core machine, noisy; N = 50 / 100 / 200): "shooting" solves in 0.07-0.10 / 0.15-0.18 / 0.34-0.46 s
of IPOPT (17 / 19 / 22 iterations), "collocation" in 0.04 / 0.10-0.15 / 0.37-0.96 s (18 / 20 / 23),
building the problem taking 0.02-0.17 s. The durations agree (0.58544 / 0.58527 / 0.58524 s against 0.58552 / 0.58523 /
0.58525 s). What separates them is the check: the "shooting" torques, held, re-simulated by
CVODES reproduce q to 1e-8, while the "collocation" torques, interpolated linearly, reproduce it
to only 2e-4 / 5e-5 / 1e-5 (the spline's true torque is not linear between knots), and its
continuous torque cannot switch at once, so on a bang-bang problem it is O(h) slower (the double
integrator: +2.7e-4 at N = 50, where "shooting" finds T* to 1e-9). The inverse-dynamics form is
the better conditioned one in general (no M^-1), but here M is a 4x4 dominated by the rotor
inertia G^2 Jm and the forward dynamics Function is small (83 instructions) and well
conditioned: "shooting" is the default, "collocation" the comparison (and the choice for a robot
whose M is badly conditioned). The problem is one MX graph of mapped SX Functions (the RK4 step,
the inverse dynamics, fk), so building it costs little at any N; its derivatives are CasADi's
exact ones (IPOPT's exact Hessian).

Coulomb friction |G| Tc sign(qd) is not differentiable: the optimisation and the re-simulation
both use its smooth form |G| Tc tanh(qd / eps) (scara_sym.sizing.smooth_friction_function), with
eps per joint `coulomb_eps` or, by default, the narrowest width whose stiffness one RK4 step can
follow (eps_i = 2 h |G_i| max|Tc_i| / M_ii), and 4 RK4 substeps per interval (`substeps`):
where a joint's speed crosses zero the friction flips within an interval, and one step misses it
(on the PRRR test robot the replay's deviation drops from 1e-3 to 1e-5 with 4). The tutorial's
SCARA has no Coulomb friction: one step, the exact model.

Warm start: the quintic (scara_sym.trajectory.quintic; piecewise through the via points, at
rest at each) over a duration that keeps it within the speed and torque limits: starting from a
per-joint bang-coast-bang lower bound, it is stretched until the quintic's own inverse-dynamics
torques and speeds fit (result.warm_start_duration). For "time" a given T replaces that guess.

Checks on every result: before solving, the endpoints and via points must lie within the joint
limits (LimitError), the via poses must be reachable (UnreachableError from the IK, naming the
via point), no endpoint or via point may be inside a keep-out zone (UnreachableError), and the
gravity (plus static friction) torque at the endpoints, where the robot rests, must be within the
torque limits (LimitError). After solving: `violations` gives each limit's largest violation at
the knots; `resim` replays the optimal torques (zero-order hold for "shooting", linear for
"collocation") through the forward dynamics with CVODES (BDF, rtol 1e-10, atol 1e-12), a
different integrator from the transcription's, from the same start: its largest deviation from
the optimal q at the knots must be within `resim_tol` (default 1e-3 rad or m), and its own limit
violations between the knots are reported too. A solve IPOPT does not finish raises
TrajectoryOptimizationError (a LimitError) naming the constraint that cannot be met: the problem
is solved again with every limit made elastic (position, speed, torque, keep-out, each relaxed by
a slack whose normalised sum is minimised) and the limits that had to be relaxed are reported
with the excess they need, where and when.

Known limitations: the joint, speed and torque limits hold at the knots (the re-simulation
reports what happens between them); the keep-out zones hold at the knots and at 3 points inside
each interval on the cubic Hermite interpolant of (q, qd), and apply to the tool point only, not
to the links; IPOPT finds a local optimum (the warm start decides which, e.g. on which side of a
keep-out zone the tool passes).
"""
from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .errors import InputError, LimitError, ScaraSymError, UnreachableError
from .trajectory import quintic

__all__ = ["optimal_trajectory", "pick_and_place_cycle", "plot_optimal", "OptimalTrajectory", "PickAndPlaceCycle",
           "Limits", "Via", "KeepOut", "Violation", "Resimulation", "TrajectoryOptimizationError", "OBJECTIVES",
           "METHODS", "TUTORIAL_PLACE", "feasible_duration"]

OBJECTIVES = ("time", "effort", "energy")
METHODS = ("shooting", "collocation")
_SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
_RESIM = {"rtol": 1e-10, "atol": 1e-12}
_KEPT = 1e-6  # a limit exceeded by less than this fraction of it counts as kept (IPOPT's tolerance)

#: The centre of the pick-and-place cycle's across leg, at the bottom of the vertical legs, used by
#: default for the tutorial's SCARA (reach r in [0.05, 0.45] m, tool height z in [0.40, 0.60] m):
#: the 305 mm leg runs tangentially (along y) through (0.30, 0, 0.45): both ends lie at radius
#: sqrt(0.30^2 + 0.1525^2) = 0.337 m, well inside the annulus and away from the stretched-arm
#: singularity at 0.45 m, the cycle symmetric about the x axis (joint 1 swings +-26.9 deg), and
#: the vertical legs use the stroke from z = 0.45 m (q3 = 0.05 m) to 0.475 m, clear of both ends.
TUTORIAL_PLACE = (0.30, 0.0, 0.45)


class TrajectoryOptimizationError(LimitError):
    """IPOPT found no trajectory meeting the constraints; the message names the limit that cannot be
    met (from an elastic re-solve) and by how much. `result`: the failed OptimalTrajectory (the
    solver's last iterate, success False); `diagnosis`: the relaxed limits as Violations."""

    def __init__(self, message: str, result=None, diagnosis=None):
        super().__init__(message)
        self.result = result
        self.diagnosis = diagnosis or []


# -------------------------------------------------------------------------------------------------
# inputs

def _jname(robot, j: int) -> str:
    return f"joint {j + 1} ({robot.spec.joints[j].name})"


def _units(robot, j: int) -> tuple[str, str, str]:
    """(position, speed, effort) units of joint j."""
    return ("m", "m/s", "N") if robot.joint_types[j] == "P" else ("rad", "rad/s", "N m")


def _vec(name: str, value, n: int, fname: str = "optimal_trajectory") -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{fname}: {name} must be {n} numbers, got {value!r}") from None
    if a.shape != (n,):
        raise InputError(f"{fname}: {name} must have {n} entries (one per joint), got {a.shape[0]}: {value!r}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{fname}: {name} must be finite, got {a.tolist()}")
    return a


def _per_joint(name: str, value, n: int, fname: str) -> np.ndarray:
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
                d[key] = _per_joint(key, value, n, fname)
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


def _keep_outs(keep_out, fname: str) -> list[KeepOut]:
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


# -------------------------------------------------------------------------------------------------
# results

@dataclass(frozen=True)
class Violation:
    """The largest violation of one limit: amount >= 0 (0: kept) in `unit`, at joint `joint`
    (0-based; None for Cartesian constraints) and time `time` [s], where the value was `value`
    against the bound `limit`. `where` says which knots or samples were checked."""

    limit_name: str
    amount: float
    unit: str
    joint: int | None = None
    label: str = ""
    time: float | None = None
    value: float | None = None
    limit: float | None = None
    where: str = "knots"

    @property
    def ok(self) -> bool:
        """Kept, up to the solver's tolerance: amount <= 1e-6 max(|limit|, 1)."""
        return self.amount <= _KEPT * max(abs(self.limit or 0.0), 1.0)

    def __str__(self):
        if self.amount <= 0.0:
            return f"{self.limit_name}: kept ({self.where})"
        if self.ok:
            return (f"{self.limit_name}: kept ({self.where}; largest excess {self.amount:.2g} {self.unit}, "
                    f"{self.label}, within the solver's tolerance)")
        at = f" at t = {self.time:.4g} s" if self.time is not None else ""
        val = f" ({self.value:.6g} {self.unit} against {self.limit:.6g} {self.unit})" if self.value is not None else ""
        return f"{self.limit_name} of {self.label}: exceeded by {self.amount:.3g} {self.unit}{at}{val}"


@dataclass(frozen=True)
class Resimulation:
    """The optimal torques replayed open loop through the forward dynamics by CVODES.

    hold: "zoh" (tau_k held over [t_k, t_k+1)) or "linear" (tau interpolated between knots);
    t (M,), q, qd (M, n): the re-simulated motion, `per_interval` samples per interval (knot k at
    index k * per_interval); deviation (n,): max over the knots of |q_sim - q_opt| per joint
    [rad or m]; max_deviation its largest entry; speed_deviation: the same for qd; tolerance and
    ok (max_deviation <= tolerance); violations: position, speed and keep-out limits along the
    re-simulated motion, between the knots too."""

    integrator: str
    hold: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    per_interval: int
    deviation: np.ndarray
    max_deviation: float
    speed_deviation: float
    tolerance: float
    ok: bool
    violations: dict

    def __str__(self):
        return (f"re-simulation ({self.integrator}, {self.hold} torque): max |q_sim - q_opt| = "
                f"{self.max_deviation:.3g} (tolerance {self.tolerance:g}) -> {'ok' if self.ok else 'NOT OK'}")


@dataclass
class OptimalTrajectory:
    """An optimal motion and how it was found.

    t (N+1,) [s]: the knots (0 .. duration; uneven across the phases of a multi-phase problem).
    q, qd, qdd, tau (N+1, n): positions, speeds, accelerations and link-side torques at the knots.
      method "shooting": tau[k] is held over [t_k, t_k+1) (zero-order hold, tau_hold = "zoh") and
      tau[N] repeats tau[N-1] (the last interval's torque, its left limit at the end); qdd[k] =
      FD(q_k, qd_k, tau[k]). Method "collocation": tau[k] = ID(q_k, qd_k, qdd_k), linear between
      knots (tau_hold = "linear"), qdd piecewise linear.
    duration [s]; objective ("time" | "effort" | "energy") and objective_value (the duration [s];
    int sum w tau^2 dt; int sum max(tau qd, 0) dt [J]); status: IPOPT's return_status; success;
    iterations; solve_time [s] (IPOPT, wall clock) and build_time [s] (transcription and
    derivatives); N, method; limits: the Limits used; violations: limit name -> Violation at the
    knots ("position", "speed", "torque", plus "keep-out" when there are zones); resim: the
    re-simulation check (Resimulation); via: per via point (at, knot, time, q); keep_out;
    phases: (name, t_start, t_end, knot_start, knot_end) of each phase; warm_start_duration [s];
    coulomb_eps (n,): the smooth Coulomb friction's width per joint used (None: no Coulomb friction).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    duration: float
    objective: str
    objective_value: float
    status: str
    success: bool
    iterations: int
    solve_time: float
    build_time: float
    N: int
    method: str
    tau_hold: str
    limits: Limits
    violations: dict
    resim: Resimulation | None
    via: list = field(default_factory=list)
    keep_out: list = field(default_factory=list)
    phases: list = field(default_factory=list)
    warm_start_duration: float | None = None
    robot_name: str = ""
    coulomb_eps: np.ndarray | None = None

    @property
    def peak_torque(self) -> np.ndarray:
        """max |tau_i| over the knots (n,)."""
        return np.abs(self.tau).max(axis=0)

    @property
    def peak_speed(self) -> np.ndarray:
        """max |qd_i| over the knots (n,)."""
        return np.abs(self.qd).max(axis=0)

    def torque_utilisation(self) -> np.ndarray:
        """|tau| / tau_max (N+1, n) (0 where there is no limit)."""
        L = self.limits.torque
        return np.where(np.isfinite(L), np.abs(self.tau) / np.where(np.isfinite(L), L, 1.0), 0.0)

    def summary(self) -> str:
        what = {"time": "minimum time", "effort": "minimum effort", "energy": "minimum energy"}[self.objective]
        lines = [f"{what} ({self.method}, N = {self.N}): {self.status} after {self.iterations} iterations, "
                 f"{self.solve_time:.3f} s (build {self.build_time:.3f} s)",
                 f"  duration {self.duration:.6g} s, objective {self.objective_value:.6g}"
                 + (f", warm start {self.warm_start_duration:.4g} s" if self.warm_start_duration else "")]
        pk = ", ".join(f"{p:.4g}" for p in self.peak_torque)
        lim = ", ".join(f"{x:.4g}" for x in self.limits.torque)
        lines.append(f"  peak |tau| = [{pk}] against [{lim}]")
        lines.append("  " + "; ".join(str(v) for v in self.violations.values()))
        if self.resim is not None:
            lines.append(f"  {self.resim}")
            bad = [str(v) for v in self.resim.violations.values() if not v.ok]
            if bad:
                lines.append("  between the knots (re-simulated): " + "; ".join(bad))
        return "\n".join(lines)

    def __repr__(self):
        return (f"<OptimalTrajectory {self.objective} ({self.method}, N = {self.N}): {self.duration:.4g} s, "
                f"{self.status}, {self.iterations} iterations>")


# -------------------------------------------------------------------------------------------------
# the model Functions used inside the optimisation

def _has_coulomb(robot) -> bool:
    names = list(robot.param_names)
    return any(abs(robot.params[names.index(f"{x}_{i + 1}")]) > 0 for i in range(robot.n)
               for x in ("Tc_pos", "Tc_neg") if f"{x}_{i + 1}" in names)


def _coulomb_widths(robot, coulomb_eps, h: float, configs) -> np.ndarray | None:
    """Per joint, the width [rad/s or m/s] of the smooth Coulomb friction: None when the robot has
    none; coulomb_eps for every joint when given; else (None) the narrowest that keeps the friction's
    stiffness within reach of one RK4 step of h: eps_i = 2 h |G_i| max|Tc_i| / min M_ii (the slope
    of |G| Tc tanh(qd / eps) at rest over the inertia times h is then 0.5), at least 1e-3."""
    if not _has_coulomb(robot):
        return None
    n = robot.n
    if coulomb_eps is not None:
        return np.full(n, float(coulomb_eps))
    names = list(robot.param_names)

    def par(x, i):
        return float(robot.params[names.index(f"{x}_{i + 1}")])
    level = np.array([abs(par("G", i)) * max(abs(par("Tc_pos", i)), abs(par("Tc_neg", i))) for i in range(n)])
    Q = np.atleast_2d(np.asarray(configs, dtype=float))
    M = np.reshape(np.asarray(robot.mass_matrix(Q), dtype=float), (Q.shape[0], n, n))
    Mmin = np.diagonal(M, axis1=1, axis2=2).min(axis=0)
    return np.maximum(2.0 * h * level / Mmin, 1e-3)


def _model(robot, widths):
    """(FD, ID) casadi Functions; with the Coulomb term |G| Tc(sign qd) replaced by its smooth
    approximation of width widths[i] on joint i (scara_sym.sizing.smooth_friction_function) when
    widths is not None: FD(q, qd, tau + F(qd) - F_smooth(qd)), ID - F + F_smooth."""
    fd, idf = robot.functions["forward_dynamics"], robot.functions["inverse_dynamics"]
    if widths is None:
        return fd, idf
    from .sizing import smooth_friction_function

    n = robot.n
    q, qd, qdd, tau = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n), ca.SX.sym("tau", n)
    F = robot.functions["friction_torque"]
    smooth = {e: smooth_friction_function(robot, e)(qd) for e in sorted(set(float(w) for w in widths))}
    Fs = ca.vertcat(*[smooth[float(widths[i])][i] for i in range(n)])
    delta = F(qd) - Fs
    fd_s = ca.Function("forward_dynamics_smooth", [q, qd, tau], [fd(q, qd, tau + delta)], ["q", "qd", "tau"],
                       ["qdd"])
    id_s = ca.Function("inverse_dynamics_smooth", [q, qd, qdd], [idf(q, qd, qdd) - delta], ["q", "qd", "qdd"],
                       ["tau"])
    return fd_s, id_s


def _num(f, *args) -> np.ndarray:
    """Evaluate a casadi Function column-wise over a batch: args (K, n) -> (K, m)."""
    cols = [np.atleast_2d(np.asarray(a, dtype=float)).T for a in args]
    K = cols[0].shape[1]
    out = f.map(K)(*cols)
    return np.array(out if not isinstance(out, (list, tuple)) else out[0]).T


# -------------------------------------------------------------------------------------------------
# warm start and a feasible duration

def _bang_coast_time(dq: float, a: float, v: float) -> float:
    """Shortest rest-to-rest time over dq with |acceleration| <= a and |speed| <= v."""
    if dq <= 0:
        return 0.0
    if not math.isfinite(a) and not math.isfinite(v):
        return 0.0
    if not math.isfinite(a):
        return dq / v
    if not math.isfinite(v) or v * v / a >= dq:
        return 2.0 * math.sqrt(dq / a)
    return dq / v + v / a


def _piecewise_quintic(waypoints, fractions, T: float, samples_per_segment: int | None = None, knots=None):
    """Rest-to-rest quintics through the waypoints (at the given fractions of T): (t, q, qd, qdd).

    Sampled at `knots` (global knot indices of the waypoints given, uniform spacing T / knots[-1])
    or at samples_per_segment + 1 points per segment."""
    ts, qs, qds, qdds = [], [], [], []
    for i in range(len(waypoints) - 1):
        t0, t1 = T * fractions[i], T * fractions[i + 1]
        m = (knots[i + 1] - knots[i]) if knots is not None else samples_per_segment
        t = np.linspace(t0, t1, m + 1)
        if t1 > t0:
            q, qd, qdd = quintic(waypoints[i], waypoints[i + 1], t - t0)
        else:
            q = np.repeat(np.asarray(waypoints[i], dtype=float)[None], m + 1, axis=0)
            qd = qdd = np.zeros_like(q)
        sl = slice(0 if i == 0 else 1, None)
        ts.append(t[sl]), qs.append(q[sl]), qds.append(qd[sl]), qdds.append(qdd[sl])
    return np.concatenate(ts), np.concatenate(qs), np.concatenate(qds), np.concatenate(qdds)


def feasible_duration(robot, waypoints, fractions=None, limits=None, idf=None, max_rounds: int = 80):
    """A duration T for which the rest-to-rest quintics through `waypoints` (each at rest, at
    `fractions` of T; default evenly spread) keep the speed and torque limits: (T, feasible).

    Start: per segment and joint the bang-coast-bang time with the acceleration the torque limit
    leaves after gravity, (tau_max - |G|) / M_ii, and the speed limit; then stretched until the
    quintics' inverse-dynamics torques and speeds fit. feasible is False when gravity (plus static
    friction) alone exceeds a torque limit somewhere on the quintics (no duration helps)."""
    lim = limits if isinstance(limits, Limits) else Limits.of(robot, limits)
    W = [np.asarray(w, dtype=float) for w in waypoints]
    if len(W) < 2:
        raise InputError("feasible_duration: give at least two waypoints")
    fr = np.linspace(0.0, 1.0, len(W)) if fractions is None else np.asarray(fractions, dtype=float)
    idf = robot.functions["inverse_dynamics"] if idf is None else idf
    n = robot.n
    zero = np.zeros(n)
    T = 0.0
    for i in range(len(W) - 1):
        seg = np.linspace(0, 1, 11)[:, None] * (W[i + 1] - W[i]) + W[i]
        G = np.abs(_num(idf, seg, np.zeros_like(seg), np.zeros_like(seg))).max(axis=0)
        M = np.reshape(np.asarray(robot.mass_matrix(seg), dtype=float), (seg.shape[0], n, n))
        Mdiag = np.diagonal(M, axis1=1, axis2=2).max(axis=0)
        head = np.where(np.isfinite(lim.torque), lim.torque - G, np.inf)
        a = np.where(head > 0, head, 0.05 * np.where(np.isfinite(lim.torque), lim.torque, 1.0)) / Mdiag
        dt = max(fr[i + 1] - fr[i], 1e-12)
        for j in range(n):
            T = max(T, _bang_coast_time(abs(W[i + 1][j] - W[i][j]), a[j], lim.speed[j]) / dt)
    if T == 0.0:
        return 0.0, True
    T *= 1.2  # a quintic is never as fast as bang-coast-bang
    for _ in range(max_rounds):
        _, q, qd, qdd = _piecewise_quintic(W, fr, T, samples_per_segment=40)
        tau = _num(idf, q, qd, qdd)
        static = _num(idf, q, np.zeros_like(q), np.zeros_like(q))
        finite = np.isfinite(lim.torque)
        head = np.where(finite, lim.torque, np.inf) - np.abs(static)
        if np.any(finite & (head <= 0).any(axis=0)):
            return T, False
        r_v = float(np.max(np.abs(qd) / lim.speed)) if np.any(np.isfinite(lim.speed)) else 0.0
        dyn = np.abs(tau - static)
        r_t = float(np.max(np.where(finite, dyn / np.where(finite, head, 1.0), 0.0)))
        r = max(r_v, math.sqrt(r_t) if r_t > 0 else 0.0)
        if r <= 1.0:
            return T, True
        T *= max(r, 1.02)
    return T, False


# -------------------------------------------------------------------------------------------------
# the NLP

class _Builder:
    """Scaled decision variables and constraints of one NLP, each row tagged for the diagnosis."""

    def __init__(self, elastic: bool = False):
        self.w, self.lbw, self.ubw, self.w0 = [], [], [], []
        self.g, self.lbg, self.ubg, self.gscale, self.gtag = [], [], [], [], []
        self.size = 0
        self.elastic = elastic
        self.slacks = {}   # (family, index) -> (the slack in natural units, its scale)

    def var(self, name, lb, ub, x0, scale):
        lb, ub, x0, scale = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (lb, ub, x0, scale))
        m = lb.shape[0]
        s = ca.MX.sym(name, m)
        self.w.append(s)
        self.lbw.append(lb / scale), self.ubw.append(ub / scale), self.w0.append(x0 / scale)
        self.size += m
        return s * ca.DM(scale)

    def con(self, expr, lb, ub, tags, scale=1.0):
        m = expr.shape[0]
        lb, ub, scale = (np.broadcast_to(np.asarray(v, dtype=float), (m,)) for v in (lb, ub, scale))
        self.g.append(expr / ca.DM(scale))
        self.lbg.append(lb / scale), self.ubg.append(ub / scale), self.gscale.append(scale)
        self.gtag.extend(tags if isinstance(tags, list) else [tags] * m)

    def slack(self, family: str, index: int, scale: float):
        key = (family, index)
        if key not in self.slacks:
            self.slacks[key] = (self.var(f"s_{family}_{index}", [0.0], [np.inf], [0.0], [scale])[0], scale)
        return self.slacks[key][0]

    def limited(self, expr, lo, hi, family: str, index, knot, scale):
        """lo <= expr <= hi, row by row (expr (m, 1); lo, hi, index (joint or zone), knot, scale (m,));
        elastic: lo - s <= expr <= hi + s with one slack s >= 0 per (family, index)."""
        m = expr.shape[0]
        lo, hi, scale = (np.broadcast_to(np.asarray(v, dtype=float), (m,)) for v in (lo, hi, scale))
        index, knot = (np.broadcast_to(np.asarray(v, dtype=int), (m,)) for v in (index, knot))
        rows = [i for i in range(m) if math.isfinite(lo[i]) or math.isfinite(hi[i])]
        if not rows:
            return
        if not self.elastic:
            self.con(expr[rows], lo[rows], hi[rows], [(family, int(index[i]), int(knot[i])) for i in rows], scale[rows])
            return
        s = ca.vertcat(*[self.slack(family, int(index[i]), float(scale[i])) for i in range(m)])
        up = [i for i in rows if math.isfinite(hi[i])]
        dn = [i for i in rows if math.isfinite(lo[i])]
        if up:
            self.con(expr[up] - s[up], -np.inf, hi[up], [(family, int(index[i]), int(knot[i])) for i in up], scale[up])
        if dn:
            self.con(expr[dn] + s[dn], lo[dn], np.inf, [(family, int(index[i]), int(knot[i])) for i in dn], scale[dn])


@dataclass
class _Phase:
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


def _rk4_step(fd, n: int, substeps: int) -> ca.Function:
    """(x, u, h) -> x after `substeps` classic RK4 steps of h / substeps with u held: an SX Function."""
    xs, us, hs = ca.SX.sym("x", 2 * n), ca.SX.sym("u", n), ca.SX.sym("h")

    def f(z):
        return ca.vertcat(z[n:], fd(z[:n], z[n:], us))

    x, dh = xs, hs / substeps
    for _ in range(substeps):
        k1 = f(x)
        k2 = f(x + dh / 2 * k1)
        k3 = f(x + dh / 2 * k2)
        k4 = f(x + dh * k3)
        x = x + dh / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("rk4", [xs, us, hs], [x], ["x", "u", "h"], ["x_next"])


def _transcribe(robot, lim: Limits, phases: list, objective: str, method: str, fd, idf, weights, regularization,
                keep_out: list, substeps: int, elastic: bool = False, keep_out_samples: int = 3):
    """The NLP of the phases, MX graph of mapped SX Functions: (builder, W, f, unpack Function).

    Unknowns: the phase durations (where free), q and qd at the K + 1 knots, and the held torques
    at the K intervals ("shooting") or the accelerations at the knots ("collocation"), each
    scaled (q by half its range, qd by its speed limit, tau by its torque limit)."""
    n = robot.n
    b = _Builder(elastic)
    K = sum(p.N for p in phases)
    # the warm start over the global knots
    Qw, Qdw, Qddw, phase_of = [], [], [], []
    for pi, p in enumerate(phases):
        T = p.T if p.T is not None else p.T_guess
        knots = [w[0] for w in p.waypoints]
        _, q, qd, qdd = _piecewise_quintic([w[1] for w in p.waypoints], [k / p.N for k in knots], T, knots=knots)
        sl = slice(0 if pi == 0 else 1, None)
        Qw.append(q[sl]), Qdw.append(qd[sl]), Qddw.append(qdd[sl])
        phase_of += [pi] * p.N
    Qw, Qdw, Qddw = (np.concatenate(x) for x in (Qw, Qdw, Qddw))
    TAUw = _num(idf, Qw, Qdw, Qddw)
    Lt, Lv, Lp = lim.torque, lim.speed, lim.position
    tau_scale = np.where(np.isfinite(Lt), Lt, np.maximum(np.abs(TAUw).max(axis=0), 1e-3))
    q_scale = np.maximum(np.where(np.isfinite(Lp).all(axis=1), (Lp[:, 1] - Lp[:, 0]) / 2, 1.0), 1e-3)
    qd_scale = np.where(np.isfinite(Lv), Lv, np.maximum(np.abs(Qdw).max(axis=0), 1e-3))
    qdd_scale = np.maximum(np.abs(Qddw).max(axis=0), 1e-2)
    w = np.ones(n) / tau_scale ** 2 if weights is None else _per_joint("weights", weights, n, "optimal_trajectory")
    # durations
    Tsym, Tguess = [], []
    for p in phases:
        if p.T is not None:
            Tsym.append(ca.MX(p.T)), Tguess.append(p.T)
        else:
            Tsym.append(b.var(f"T_{p.name}", [p.T_guess * 1e-3], [p.T_guess * 100.0], [p.T_guess], [p.T_guess])[0])
            Tguess.append(p.T_guess)
    T_total_guess = float(sum(Tguess))
    H = ca.horzcat(*[Tsym[phase_of[k]] / phases[phase_of[k]].N for k in range(K)])  # (1, K)
    # knots: positions and speeds; hard points fixed, rest at both ends
    hard, off = {}, 0
    for p in phases:
        for k, q, is_hard in p.waypoints:
            if is_hard:
                hard[off + k] = np.asarray(q, dtype=float)
        off += p.N
    wide = 10.0
    qlo, qhi = np.tile(Lp[:, 0], (K + 1, 1)), np.tile(Lp[:, 1], (K + 1, 1))
    vlo, vhi = np.tile(-Lv, (K + 1, 1)), np.tile(Lv, (K + 1, 1))
    if elastic:
        qlo, qhi = qlo - wide * q_scale, qhi + wide * q_scale
        vlo, vhi = vlo * wide, vhi * wide
    for k, qh in hard.items():
        qlo[k] = qhi[k] = qh
    vlo[0] = vhi[0] = vlo[K] = vhi[K] = 0.0
    Q = ca.reshape(b.var("q", qlo.ravel(), qhi.ravel(), Qw.ravel(), np.tile(q_scale, K + 1)), n, K + 1)
    QD = ca.reshape(b.var("qd", vlo.ravel(), vhi.ravel(), Qdw.ravel(), np.tile(qd_scale, K + 1)), n, K + 1)
    joint_of = np.tile(np.arange(n), K + 1)
    knot_of = np.repeat(np.arange(K + 1), n)
    if elastic:
        free = np.array([knot_of[i] not in hard for i in range(n * (K + 1))])
        rows = list(np.flatnonzero(free))
        b.limited(ca.vec(Q)[rows], Lp[joint_of[rows], 0], Lp[joint_of[rows], 1], "position", joint_of[rows],
                  knot_of[rows], q_scale[joint_of[rows]])
        rows = [i for i in range(n * (K + 1)) if 0 < knot_of[i] < K]
        b.limited(ca.vec(QD)[rows], -Lv[joint_of[rows]], Lv[joint_of[rows]], "speed", joint_of[rows], knot_of[rows],
                  qd_scale[joint_of[rows]])
    # torques and dynamics
    X = ca.vertcat(Q, QD)
    dyn_tags = [("dynamics", j, k + 1) for k in range(K) for j in range(2 * n)]
    dyn_scale = np.tile(np.concatenate([q_scale, qd_scale]), K)
    if method == "shooting":
        ulo, uhi = (-Lt * wide, Lt * wide) if elastic else (-Lt, Lt)
        u0 = np.clip(TAUw[:K], -Lt, Lt)
        U = ca.reshape(b.var("tau", np.tile(ulo, K), np.tile(uhi, K), u0.ravel(), np.tile(tau_scale, K)), n, K)
        if elastic:
            b.limited(ca.vec(U), np.tile(-Lt, K), np.tile(Lt, K), "torque", np.tile(np.arange(n), K),
                      np.repeat(np.arange(K), n), np.tile(tau_scale, K))
        step = _rk4_step(fd, n, substeps).map(K)
        b.con(ca.vec(X[:, 1:] - step(X[:, :K], U, H)), 0.0, 0.0, dyn_tags, dyn_scale)
        TAU = ca.horzcat(U, U[:, K - 1])
        TAU_left, TAU_right = U, U
    else:
        A = ca.reshape(b.var("qdd", -np.inf * np.ones(n * (K + 1)), np.inf * np.ones(n * (K + 1)), Qddw.ravel(),
                             np.tile(qdd_scale, K + 1)), n, K + 1)
        Hn = ca.repmat(H, n, 1)
        dq = Q[:, 1:] - (Q[:, :K] + Hn * QD[:, :K] + Hn ** 2 / 6 * (2 * A[:, :K] + A[:, 1:]))
        dv = QD[:, 1:] - (QD[:, :K] + Hn / 2 * (A[:, :K] + A[:, 1:]))
        b.con(ca.vec(ca.vertcat(dq, dv)), 0.0, 0.0, dyn_tags, dyn_scale)
        TAU = idf.map(K + 1)(Q, QD, A)
        b.limited(ca.vec(TAU), np.tile(-Lt, K + 1), np.tile(Lt, K + 1), "torque", joint_of, knot_of,
                  np.tile(tau_scale, K + 1))
        TAU_left, TAU_right = TAU[:, :K], TAU[:, 1:]
    # knot constraints: the phases' own, and the keep-out zones
    qs, qds = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    off = 0
    for p in phases:
        for ci, (fn, lb, ub, family, labels, scale, which) in enumerate(p.constraints):
            lo_k = 1 if which in ("interior", "no-start") else 0
            hi_k = p.N - 1 if which in ("interior", "no-end") else p.N
            ks = [off + k for k in range(lo_k, hi_k + 1)]
            F = ca.Function(f"c_{p.name}_{ci}", [qs, qds], [fn(qs, qds)])
            m = F.size1_out(0)
            vals = F.map(len(ks))(Q[:, ks], QD[:, ks])
            def per_knot(v):
                return np.tile(np.broadcast_to(np.asarray(v, dtype=float), (m,)), len(ks))
            b.con(ca.vec(vals), per_knot(lb), per_knot(ub), [(family, i, k) for k in ks for i in range(m)],
                  per_knot(scale))
        off += p.N
    if keep_out:
        # at the knots, and at `keep_out_samples` points inside each interval on the cubic Hermite
        # interpolant of (q, qd) at its ends (exact for "collocation", O(h^4) for "shooting")
        fk = robot.functions["fk"]
        tool_xy = ca.Function("tool_xy", [qs], [fk(qs)[:2, 3]])
        xy_k = tool_xy.map(K + 1)(Q)
        ks = [k for k in range(1, K) if k not in hard]
        pts, tags_k = [xy_k[:, ks]], list(ks)
        Hn = ca.repmat(H, n, 1)
        for s_ in np.arange(1, keep_out_samples + 1) / (keep_out_samples + 1):
            h00, h10 = 2 * s_ ** 3 - 3 * s_ ** 2 + 1, s_ ** 3 - 2 * s_ ** 2 + s_
            h01, h11 = -2 * s_ ** 3 + 3 * s_ ** 2, s_ ** 3 - s_ ** 2
            Qs = h00 * Q[:, :K] + h10 * Hn * QD[:, :K] + h01 * Q[:, 1:] + h11 * Hn * QD[:, 1:]
            pts.append(tool_xy.map(K)(Qs))
            tags_k += list(range(K))
        XY = ca.horzcat(*pts)
        for zi, z in enumerate(keep_out):
            d = ca.sqrt((XY[0, :] - z.center[0]) ** 2 + (XY[1, :] - z.center[1]) ** 2 + 1e-12)
            b.limited(d.T, z.radius, np.inf, "keep-out", zi, tags_k, z.radius)
    # objective
    Wc = ca.DM(w)
    Wn = ca.DM(1.0 / tau_scale ** 2)
    if method == "shooting":
        eff = ca.mtimes(ca.mtimes(Wc.T, U ** 2), H.T)
        eff_n = ca.mtimes(ca.mtimes(Wn.T, U ** 2), H.T)
    else:
        S, Sn = ca.mtimes(Wc.T, TAU ** 2), ca.mtimes(Wn.T, TAU ** 2)
        eff = ca.mtimes((S[:, :K] + S[:, 1:]) / 2, H.T)
        eff_n = ca.mtimes((Sn[:, :K] + Sn[:, 1:]) / 2, H.T)
    if objective == "time":
        f = sum(Tsym) / T_total_guess + regularization * eff_n / T_total_guess
    elif objective == "effort":
        f = eff
    else:
        eps = ca.repmat(ca.DM(1e-3 * tau_scale * qd_scale), 1, K)

        def pos(p):
            return (p + ca.sqrt(p * p + eps * eps)) / 2
        P = ca.sum1(pos(TAU_left * QD[:, :K]) + pos(TAU_right * QD[:, 1:])) / 2  # (1, K)
        f = ca.mtimes(P, H.T) + regularization * eff_n * float(np.mean(tau_scale * qd_scale))
    if elastic:
        pen = sum(s / sc for s, sc in b.slacks.values()) if b.slacks else 0
        f = 100.0 * pen + 1e-3 * (sum(Tsym) / T_total_guess) + 1e-6 * eff_n / T_total_guess
    W = ca.vertcat(*b.w)
    f_raw = f
    if objective != "time" and not elastic:
        f0 = float(ca.Function("f0", [W], [f])(np.concatenate(b.w0)))
        f = f / max(abs(f0), 1e-9)
    outs = [ca.vertcat(*Tsym), Q.T, QD.T, TAU.T, f_raw]
    if method == "collocation":
        outs.append(A.T)
    unpack = ca.Function("unpack", [W], outs)
    return b, W, f, unpack


def _ipopt_options(verbose: bool, max_iter: int, tol: float, extra) -> dict:
    opts = {"ipopt.print_level": 5 if verbose else 0, "ipopt.sb": "yes", "print_time": False,
            "ipopt.max_iter": int(max_iter), "ipopt.tol": float(tol), "ipopt.mu_strategy": "adaptive",
            "ipopt.honor_original_bounds": "yes"}
    for k, v in (extra or {}).items():
        opts[k if "." in k or k in ("print_time", "expand", "jit") else f"ipopt.{k}"] = v
    return opts


def _run(robot, lim, phases, objective, method, fd, idf, weights, regularization, keep_out, substeps, verbose,
         max_iter, tol, ipopt_options, elastic=False):
    t0 = time.perf_counter()
    b, W, f, unpack = _transcribe(robot, lim, phases, objective, method, fd, idf, weights, regularization, keep_out,
                                  substeps, elastic)
    g = ca.vertcat(*b.g)
    opts = _ipopt_options(verbose and not elastic, max_iter, tol, ipopt_options)
    solver = ca.nlpsol("optimal_trajectory", "ipopt", {"x": W, "f": f, "g": g}, opts)
    build = time.perf_counter() - t0
    args = dict(x0=np.concatenate(b.w0), lbx=np.concatenate(b.lbw), ubx=np.concatenate(b.ubw),
                lbg=np.concatenate(b.lbg) if b.lbg else [], ubg=np.concatenate(b.ubg) if b.ubg else [])
    t1 = time.perf_counter()
    sol = solver(**args)
    solve = time.perf_counter() - t1
    st = solver.stats()
    x = np.array(sol["x"]).reshape(-1)
    out = [np.array(o) for o in unpack(x)]
    gval = np.array(sol["g"]).reshape(-1) if b.g else np.zeros(0)
    return dict(b=b, x=x, out=out, g=gval, stats=st, build=build, solve=solve, status=st.get("return_status", "?"),
                iterations=int(st.get("iter_count", -1)), success=st.get("return_status") in _SUCCESS)


# -------------------------------------------------------------------------------------------------
# checks

def _knot_times(phases, Ts) -> tuple[np.ndarray, list]:
    t, table, off, k0 = [0.0], [], 0.0, 0
    for p, T in zip(phases, Ts):
        t += list(off + (np.arange(1, p.N + 1) * (T / p.N)))
        table.append((p.name, off, off + T, k0, k0 + p.N))
        off += T
        k0 += p.N
    return np.array(t), table


def _violations(robot, lim: Limits, t, q, qd, tau, keep_out, where: str) -> dict:
    """Limit name -> the largest Violation over the samples t (K,) of q, qd, tau (K, n) (tau None: not checked)."""
    out = {}
    lo, hi = lim.position[:, 0], lim.position[:, 1]
    ex = np.maximum(lo - q, q - hi)
    out["position"] = _worst(robot, "joint position limit", ex, t, q, np.where(q < lo, lo, hi), 0, where)
    out["speed"] = _worst(robot, "joint speed limit", np.abs(qd) - lim.speed, t, np.abs(qd),
                          np.broadcast_to(lim.speed, qd.shape), 1, where)
    if tau is not None:
        out["torque"] = _worst(robot, "torque limit", np.abs(tau) - lim.torque, t, np.abs(tau),
                               np.broadcast_to(lim.torque, tau.shape), 2, where)
    if keep_out:
        P = robot.fk(q)[:, :3, 3]
        depth = np.stack([z.depth(P) for z in keep_out], axis=1)  # (K, zones)
        k, zi = np.unravel_index(int(np.argmax(depth)), depth.shape)
        amount = max(float(depth[k, zi]), 0.0)
        z = keep_out[zi]
        out["keep-out"] = Violation("keep-out zone", amount, "m", None,
                                    f"zone {zi + 1} (centre ({z.center[0]:g}, {z.center[1]:g}) m, radius "
                                    f"{z.radius:g} m)", float(t[k]), float(z.radius - depth[k, zi]),
                                    float(z.radius), where)
    return out


def _worst(robot, name, excess, t, value, limit, unit_index, where) -> Violation:
    excess = np.where(np.isfinite(excess), excess, -np.inf)
    if excess.size == 0 or not np.isfinite(excess).any():
        return Violation(name, 0.0, "", where=where)
    k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
    unit = _units(robot, int(j))[unit_index]
    amount = max(float(excess[k, j]), 0.0)
    return Violation(name, amount, unit, int(j), _jname(robot, int(j)), float(t[k]), float(value[k, j]),
                     float(limit[k, j]), where)


def _resimulate(robot, fd, lim, t, q, qd, tau, hold: str, keep_out, tolerance: float, per_interval: int = 8):
    """Replay tau through FD with CVODES from (q[0], qd[0]); compare with q at the knots."""
    n, K = robot.n, t.shape[0] - 1
    xs, ps, s = ca.SX.sym("x", 2 * n), ca.SX.sym("p", 2 * n + 1), ca.SX.sym("s")
    tau_s = ps[:n] + s * (ps[n:2 * n] - ps[:n])
    ode = ps[2 * n] * ca.vertcat(xs[n:], fd(xs[:n], xs[n:], tau_s))
    grid = list(np.linspace(0.0, 1.0, per_interval + 1)[1:])
    integ = ca.integrator("resim", "cvodes", {"x": xs, "p": ps, "t": s, "ode": ode}, 0.0, grid,
                          {"reltol": _RESIM["rtol"], "abstol": _RESIM["atol"], "max_num_steps": 100000})
    x0, p = ca.MX.sym("x0", 2 * n), ca.MX.sym("p", 2 * n + 1)
    X = integ(x0=x0, p=p)["xf"]
    step = ca.Function("resim_step", [x0, p], [X[:, -1], X])
    h = np.diff(t)
    tb = tau[1:] if hold == "linear" else tau[:-1]
    P = np.column_stack([tau[:-1], tb, h]).T
    xN, Xs = step.mapaccum("resim", K)(np.concatenate([q[0], qd[0]]), P)
    Xs = np.array(Xs).T  # (K * per_interval, 2n)
    Xd = np.vstack([np.concatenate([q[0], qd[0]])[None], Xs])
    frac = np.linspace(0.0, 1.0, per_interval + 1)[1:]
    td = np.concatenate([[t[0]], (t[:-1, None] + h[:, None] * frac[None]).reshape(-1)])
    qs, qds = Xd[:, :n], Xd[:, n:]
    knots = np.arange(K + 1) * per_interval
    dev = np.abs(qs[knots] - q).max(axis=0)
    vdev = float(np.abs(qds[knots] - qd).max())
    viol = _violations(robot, lim, td, qs, qds, None, keep_out, "re-simulation, between the knots too")
    return Resimulation(f"cvodes (BDF, rtol {_RESIM['rtol']:g}, atol {_RESIM['atol']:g})", hold, td, qs, qds,
                        per_interval, dev, float(dev.max()), vdev, float(tolerance), bool(dev.max() <= tolerance),
                        viol)


def _check_rest(robot, lim, q, what: str, idf, fname: str):
    """Gravity (and static friction) at rest in q within the torque limits, else LimitError."""
    tau = np.asarray(_num(idf, q[None], np.zeros((1, robot.n)), np.zeros((1, robot.n)))[0])
    for j in range(robot.n):
        if abs(tau[j]) > lim.torque[j]:
            u = _units(robot, j)[2]
            raise LimitError(f"{fname}: {_jname(robot, j)} needs {abs(tau[j]):.4g} {u} to hold the {what} = "
                             f"{np.array2string(q, precision=4, separator=', ')} at rest against gravity, "
                             f"above its torque limit {lim.torque[j]:.4g} {u} by {abs(tau[j]) - lim.torque[j]:.4g} "
                             f"{u}: no trajectory can rest there (raise the limit or choose another configuration)")


def _within(q, lim: Limits) -> bool:
    return bool(np.all(q >= lim.position[:, 0] - 1e-12) and np.all(q <= lim.position[:, 1] + 1e-12))


def _check_position(robot, lim, q, what: str, fname: str):
    for j in range(robot.n):
        lo, hi = lim.position[j]
        if not (lo - 1e-12 <= q[j] <= hi + 1e-12):
            u = _units(robot, j)[0]
            by = max(lo - q[j], q[j] - hi)
            raise LimitError(f"{fname}: the {what} puts {_jname(robot, j)} at {q[j]:.6g} {u}, outside its limits "
                             f"[{lo:.6g}, {hi:.6g}] {u} by {by:.4g} {u}")


def _check_keep_out(robot, keep_out, q, what: str, fname: str):
    if not keep_out:
        return
    p = robot.fk(q)[:3, 3]
    for i, z in enumerate(keep_out):
        d = float(z.depth(p))
        if d >= 0:
            raise UnreachableError(f"{fname}: the {what} puts the tool at ({p[0]:.4f}, {p[1]:.4f}) m, inside keep-out "
                                   f"zone {i + 1} (centre ({z.center[0]:g}, {z.center[1]:g}) m, radius {z.radius:g} m)"
                                   f" by {d * 1000:.1f} mm")


def _via_points(robot, via, q0, q1, N: int, lim, fname: str) -> list[dict]:
    if via is None:
        return []
    if isinstance(via, (Via, Mapping)):
        via = [via]
    out = []
    n = robot.n
    for i, v in enumerate(via):
        label = f"via point {i + 1}"
        if isinstance(v, Mapping):
            v = Via(v.get("at"), v.get("q"), v.get("pose"), v.get("q_ref"))
        elif not isinstance(v, Via):
            try:
                at, target = v
            except (TypeError, ValueError):
                raise InputError(f"{fname}: {label} must be a Via, a mapping or (at, target), got {v!r}") from None
            arr = np.asarray(target, dtype=float)
            v = Via(at, pose=arr) if arr.shape == (4, 4) else Via(at, q=arr)
        try:
            at = float(v.at)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: {label}: 'at' must be a fraction of the duration in (0, 1), "
                             f"got {v.at!r}") from None
        if not (0.0 < at < 1.0):
            raise InputError(f"{fname}: {label}: 'at' must be a fraction of the duration strictly between 0 and 1, "
                             f"got {at!r}")
        if (v.q is None) == (v.pose is None):
            raise InputError(f"{fname}: {label} needs exactly one of q (a joint vector) or pose (4x4 or "
                             f"(x, y, z, yaw))")
        if v.q is not None:
            q = _vec(f"{label} q", v.q, n, fname)
            _check_position(robot, lim, q, label, fname)
            source = "joint vector"
        else:
            ref = q0 + at * (q1 - q0) if v.q_ref is None else _vec(f"{label} q_ref", v.q_ref, n, fname)
            try:
                sols = robot.ik_all(v.pose)
            except UnreachableError as e:
                raise UnreachableError(f"{fname}: {label} (at {at:g} of the duration) is out of reach: {e}") from None
            except ScaraSymError as e:
                raise InputError(f"{fname}: {label}: {e}") from None
            sols = np.atleast_2d(sols)
            ok = [s for s in sols if _within(s, lim)]
            if not ok:
                raise UnreachableError(f"{fname}: {label} (at {at:g} of the duration): every IK solution of the pose "
                                       f"leaves the joint limits given in `limits`")
            q = min(ok, key=lambda s: float(np.linalg.norm(s - ref)))
            source = "pose (closed-form IK)"
        knot = int(round(at * N))
        if not (1 <= knot <= N - 1):
            raise InputError(f"{fname}: {label} at {at:g} of the duration falls on an end knot with N = {N}; "
                             f"use a larger N")
        if any(o["knot"] == knot for o in out):
            raise InputError(f"{fname}: {label} falls on knot {knot}, like an earlier via point; use a larger N "
                             f"or spread them")
        out.append({"at": at, "knot": knot, "q": np.asarray(q, dtype=float), "source": source})
    out.sort(key=lambda o: o["knot"])
    return out


def _diagnose(robot, lim, phases, objective, method, fd, idf, weights, keep_out, substeps, max_iter):
    """Elastic re-solve: which limits must be relaxed, and by how much, for a trajectory to exist:
    Violations (one per family and joint or zone that needed relaxing), the largest relative first."""
    try:
        r = _run(robot, lim, phases, objective, method, fd, idf, weights, 0.0, keep_out, substeps, False,
                 max_iter, 1e-8, None, elastic=True)
    except Exception:  # noqa: BLE001 - the diagnosis must not hide the original failure
        return []
    Ts, Q, QD, TAU = r["out"][:4]
    t, _ = _knot_times(phases, np.atleast_1d(Ts.reshape(-1)))
    found = []
    for j in range(robot.n):
        mask = np.zeros(robot.n, dtype=bool)
        mask[j] = True
        sub = Limits(np.where(mask[:, None], lim.position, [-np.inf, np.inf]), np.where(mask, lim.speed, np.inf),
                     np.where(mask, lim.torque, np.inf))
        for key, v in _violations(robot, sub, t, Q, QD, TAU, [], "knots of the elastic re-solve").items():
            if v.amount > 0 and v.amount > 1e-5 * max(abs(v.limit or 0.0), 1e-9):
                found.append((v.amount / max(abs(v.limit or 0.0), 1e-12), v))
    for zi, z in enumerate(keep_out):
        v = _violations(robot, lim, t, Q, QD, TAU, [z], "knots of the elastic re-solve")["keep-out"]
        if v.amount > 1e-5 * z.radius:
            found.append((v.amount / z.radius, Violation(v.limit_name, v.amount, v.unit, None,
                                                         v.label.replace("zone 1", f"zone {zi + 1}"), v.time,
                                                         v.value, v.limit, v.where)))
    found.sort(key=lambda x: -x[0])
    return [v for _, v in found]


# -------------------------------------------------------------------------------------------------
# the public calls

def _positive_work(t, qd, tau, method: str) -> float:
    """int sum_i max(tau_i qd_i, 0) dt [J] by the transcription's quadrature (trapezoidal per interval,
    the held torque for "shooting"), without the smoothing of the max used while optimising."""
    h = np.diff(t)[:, None]
    left = tau[:-1]
    right = tau[:-1] if method == "shooting" else tau[1:]
    p = np.maximum(left * qd[:-1], 0.0) + np.maximum(right * qd[1:], 0.0)
    return float((h * p / 2).sum())


def _finish(robot, lim, phases, r, objective, method, fd, idf, keep_out, resim_tol, via, T_warm, N_total, fname):
    Ts, Q, QD, TAU, fval = r["out"][:5]
    Ts = np.atleast_1d(Ts.reshape(-1)).astype(float)
    t, table = _knot_times(phases, Ts)
    if method == "collocation":
        QDD = r["out"][5]
    else:
        QDD = _num(fd, Q, QD, TAU)
    hold = "zoh" if method == "shooting" else "linear"
    duration = float(Ts.sum())
    if objective == "time":
        value = duration
    elif objective == "effort":
        value = float(np.array(fval).reshape(-1)[0])
    else:
        value = _positive_work(t, QD, TAU, method)
    viol = _violations(robot, lim, t, Q, QD, TAU, keep_out, "knots")
    resim = None
    if np.all(np.isfinite(TAU)) and np.all(np.isfinite(Q)) and np.all(np.diff(t) > 0):
        try:
            resim = _resimulate(robot, fd, lim, t, Q, QD, TAU, hold, keep_out, resim_tol)
        except RuntimeError:
            resim = None
    vias = [{"at": v["at"], "knot": v["knot"], "time": float(t[v["knot"]]), "q": v["q"], "source": v["source"]}
            for v in via]
    return OptimalTrajectory(t=t, q=Q, qd=QD, qdd=QDD, tau=TAU, duration=duration, objective=objective,
                             objective_value=value, status=r["status"], success=r["success"],
                             iterations=r["iterations"], solve_time=r["solve"], build_time=r["build"], N=N_total,
                             method=method, tau_hold=hold, limits=lim, violations=viol, resim=resim, via=vias,
                             keep_out=list(keep_out), phases=table, warm_start_duration=T_warm, robot_name=robot.name)


def _failure(robot, lim, phases, objective, method, fd, idf, weights, keep_out, substeps, max_iter, res, what):
    diag = _diagnose(robot, lim, phases, objective, method, fd, idf, weights, keep_out, substeps, max_iter)
    head = (f"{what}: IPOPT found no trajectory meeting the constraints ({res.status} after {res.iterations} "
            f"iterations, {res.solve_time:.2f} s)")
    if diag:
        lines = [f"  {v.limit_name} of {v.label}: {v.value:.6g} {v.unit} needed (at t = {v.time:.4g} s), against "
                 f"{v.limit:.6g} {v.unit}: over by {v.amount:.4g} {v.unit} ({100 * v.amount / abs(v.limit):.3g} %)"
                 if v.joint is not None else
                 f"  {v.limit_name} {v.label}: the tool must enter it by {v.amount * 1000:.4g} mm "
                 f"(at t = {v.time:.4g} s)"
                 for v in diag]
        msg = head + "; relaxing the limits, the least excess that makes the motion possible is:\n" + "\n".join(lines)
        if objective != "time" and diag[0].limit_name in ("torque limit", "joint speed limit"):
            msg += ("\n  the duration may be shorter than the limits allow: objective='time' gives the shortest "
                    "feasible one")
    else:
        worst = max(res.violations.values(), key=lambda v: v.amount, default=None)
        shown = worst is not None and worst.amount > 0
        msg = head + (f"; at its last iterate the largest violation is {worst}" if shown
                      else "; no limit is violated at its last iterate (the solver did not converge: try a larger "
                           "max_iter or another N)")
    return TrajectoryOptimizationError(msg, res, diag)


def _check_args(objective, method, N, substeps, coulomb_eps, fname):
    if objective not in OBJECTIVES:
        raise InputError(f"{fname}: objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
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


def _unbounded(robot, lim, moving, fname):
    for j in np.flatnonzero(moving):
        if not math.isfinite(lim.torque[j]) and not math.isfinite(lim.speed[j]):
            raise LimitError(f"{fname}: {_jname(robot, j)} moves but has neither a torque nor a speed limit: the "
                             f"minimum time is zero; give its motor peak_torque / max_speed or pass limits=")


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
    q0 = _vec("q0", q0, n, fname)
    q1 = _vec("q1", q1, n, fname)
    _check_args(objective, method, N, substeps, coulomb_eps, fname)
    idf = robot.functions["inverse_dynamics"]  # exact; at rest its Coulomb term is 0
    lim = Limits.of(robot, limits, fname)
    zones = _keep_outs(keep_out, fname)
    if objective != "time":
        if T is None:
            raise InputError(f"{fname}: objective {objective!r} needs the duration T [s]; objective='time' gives the "
                             f"shortest one the limits allow")
    if T is not None:
        try:
            T = float(T)
        except (TypeError, ValueError):
            raise InputError(f"{fname}: T must be a duration in seconds, got {T!r}") from None
        if not (T > 0 and math.isfinite(T)):
            raise InputError(f"{fname}: T must be a positive, finite duration in seconds, got {T!r}")
    _check_position(robot, lim, q0, "start q0", fname)
    _check_position(robot, lim, q1, "end q1", fname)
    _check_rest(robot, lim, q0, "start q0", idf, fname)
    _check_rest(robot, lim, q1, "end q1", idf, fname)
    vias = _via_points(robot, via, q0, q1, N, lim, fname)
    _check_keep_out(robot, zones, q0, "start q0", fname)
    _check_keep_out(robot, zones, q1, "end q1", fname)
    for i, v in enumerate(vias):
        _check_keep_out(robot, zones, v["q"], f"via point {i + 1}", fname)
    waypoints = [q0] + [v["q"] for v in vias] + [q1]
    moving = np.zeros(n, dtype=bool)
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        moving |= a != b
    if objective == "time":
        _unbounded(robot, lim, moving, fname)
        if not moving.any():
            return _zero_move(robot, lim, q0, idf, N, method)
    fracs = [0.0] + [v["knot"] / N for v in vias] + [1.0]
    T_warm, _ = feasible_duration(robot, waypoints, fracs, lim, idf)
    if objective == "time":
        T_guess = T if T is not None else T_warm
        if not (T_guess > 0):
            T_guess = 1.0
    else:
        T_guess = T
    widths = _coulomb_widths(robot, coulomb_eps, T_guess / N, waypoints)
    fd, idf = _model(robot, widths)
    substeps = substeps or (1 if widths is None else 4)
    knots = [0] + [v["knot"] for v in vias] + [N]
    phase = _Phase("move", N, None if objective == "time" else T, T_guess,
                   [(k, q, True) for k, q in zip(knots, waypoints)])
    if verbose:
        print(f"{fname}: {robot.name}, {objective} objective, {method}, N = {N}, "
              f"warm start: quintic over {T_guess:.4g} s" + (f", {len(vias)} via points" if vias else "")
              + (f", {len(zones)} keep-out zones" if zones else ""), flush=True)
    r = _run(robot, lim, [phase], objective, method, fd, idf, weights, regularization, zones, substeps, verbose,
             max_iter, tol, ipopt_options)
    res = _finish(robot, lim, [phase], r, objective, method, fd, idf, zones, resim_tol, vias, T_warm, N, fname)
    res.coulomb_eps = widths
    if not res.success and raise_on_failure:
        raise _failure(robot, lim, [phase], objective, method, fd, idf, weights, zones, substeps, max_iter, res,
                       fname)
    return res


def _zero_move(robot, lim, q0, idf, N, method) -> OptimalTrajectory:
    n = robot.n
    z = np.zeros((1, n))
    tau = _num(idf, q0[None], z, z)
    viol = _violations(robot, lim, np.zeros(1), q0[None], z, tau, [], "knots")
    resim = Resimulation("none (zero-length move)", "zoh", np.zeros(1), q0[None].copy(), z.copy(), 1, np.zeros(n), 0.0,
                         0.0, 0.0, True, {})
    return OptimalTrajectory(t=np.zeros(1), q=q0[None].copy(), qd=z.copy(), qdd=z.copy(), tau=tau, duration=0.0,
                             objective="time", objective_value=0.0, status="zero-length move: nothing to optimise",
                             success=True, iterations=0, solve_time=0.0, build_time=0.0, N=0, method=method,
                             tau_hold="zoh", limits=lim, violations=viol, resim=resim, warm_start_duration=0.0,
                             robot_name=robot.name)


# -------------------------------------------------------------------------------------------------
# the pick-and-place cycle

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

    @property
    def success(self) -> bool:
        return self.outbound.success and self.back.success

    @property
    def t(self):
        return np.concatenate([self.outbound.t, self.outbound.duration + self.back.t[1:]])

    def _cat(self, name):
        a, b = getattr(self.outbound, name), getattr(self.back, name)
        return np.vstack([a[:-1], b]) if name == "tau" else np.vstack([a, b[1:]])

    @property
    def q(self):
        return self._cat("q")

    @property
    def qd(self):
        return self._cat("qd")

    @property
    def qdd(self):
        return self._cat("qdd")

    @property
    def tau(self):
        return self._cat("tau")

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
        level = ("level across leg" if self.overshoot == 0 else
                 f"across leg up to {self.overshoot * 1000:g} mm higher" if math.isfinite(self.overshoot) else
                 "across leg free to rise")
        return (f"pick-and-place cycle (up {self.up * 1000:g} mm, across {self.across * 1000:g} mm, down, and back; "
                f"{level}) about ({self.place[0]:g}, {self.place[1]:g}, {self.place[2]:g}) m: "
                f"{self.cycle_time:.4f} s\n"
                f"  A = ({pa[0]:.4f}, {pa[1]:.4f}, {pa[2]:.4f}) m, B = ({pb[0]:.4f}, {pb[1]:.4f}, {pb[2]:.4f}) m\n"
                f"  outbound {self.outbound.duration:.4f} s, back {self.back.duration:.4f} s: {legs}\n"
                f"  IPOPT: {self.outbound.status} ({self.outbound.iterations} it., {self.outbound.solve_time:.2f} s), "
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
                         tol: float = 1e-8, ipopt_options=None, raise_on_failure: bool = True) -> PickAndPlaceCycle:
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
    """
    fname = "pick_and_place_cycle"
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
    _check_args("time", method, N[1], substeps, coulomb_eps, fname)
    idf = robot.functions["inverse_dynamics"]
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
    ref = None if q_ref is None else _vec("q_ref", q_ref, n, fname)
    for name in ("A", "A_top", "B", "B_top"):
        pose = (*pts[name], yaw)
        try:
            sols = np.atleast_2d(robot.ik_all(pose))
        except UnreachableError as e:
            raise UnreachableError(f"{fname}: {labels[name]}, ({pose[0]:.4f}, {pose[1]:.4f}, {pose[2]:.4f}) m, is out "
                                   f"of reach: {e}") from None
        r_ = ref if name == "A" else (qp["A"] if name in ("A_top", "B") else qp["B"])
        ok = [s for s in sols if _within(s, lim)]
        if not ok:
            raise UnreachableError(f"{fname}: {labels[name]}: every IK solution leaves the joint limits given")
        qp[name] = ok[0] if r_ is None else min(ok, key=lambda s: float(np.linalg.norm(s - r_)))
    for name in ("A", "B"):
        _check_rest(robot, lim, qp[name], labels[name], idf, fname)
    moving = np.zeros(n, dtype=bool)
    for a, b in (("A", "A_top"), ("A_top", "B_top"), ("B_top", "B")):
        moving |= qp[a] != qp[b]
    _unbounded(robot, lim, moving, fname)
    z_top = z + up
    plans = []
    for src, dst in (("A", "B"), ("B", "A")):
        seq = [src, f"{src}_top", f"{dst}_top", dst]
        phases = []
        for i, (leg, Ni) in enumerate(zip(("up", "across", "down"), N)):
            qa, qb = qp[seq[i]], qp[seq[i + 1]]
            Tg, _ = feasible_duration(robot, [qa, qb], None, lim, idf)
            Tg = Tg if Tg > 0 else 0.05
            ph = _Phase(leg, Ni, None, Tg, [(0, qa, i == 0), (Ni, qb, i == 2)])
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
    h_min = min(ph.T_guess / ph.N for _, _, phases in plans for ph in phases)
    widths = _coulomb_widths(robot, coulomb_eps, h_min, list(qp.values()))
    fd, idf = _model(robot, widths)
    substeps = substeps or (1 if widths is None else 4)
    halves = []
    for src, dst, phases in plans:
        what = f"{fname} ({src} -> {dst})"
        if verbose:
            print(f"{what}: minimum time over the up, across and down legs, N = {N}", flush=True)
        r = _run(robot, lim, phases, "time", method, fd, idf, None, regularization, [], substeps, verbose, max_iter,
                 tol, ipopt_options)
        res = _finish(robot, lim, phases, r, "time", method, fd, idf, [], resim_tol, [], None, sum(N), what)
        res.coulomb_eps = widths
        if not res.success and raise_on_failure:
            raise _failure(robot, lim, phases, "time", method, fd, idf, None, [], substeps, max_iter, res, what)
        halves.append(res)
    legs = np.array([p[2] - p[1] for h in halves for p in h.phases])
    return PickAndPlaceCycle(cycle_time=float(sum(h.duration for h in halves)), outbound=halves[0], back=halves[1],
                             leg_times=legs, points=pts, q_points=qp, place=place, direction=tuple(d), up=float(up),
                             across=float(across), yaw=float(yaw), overshoot=float(overshoot))


# -------------------------------------------------------------------------------------------------
# pictures: drawn by scara_sym.plots.optimal; the old name is forwarded on first use

def __getattr__(name: str):
    if name == "plot_optimal":
        from .plots.optimal import plot_optimal

        return plot_optimal
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
