"""What optimal_trajectory returns: the OptimalTrajectory, its limit Violations and the
Resimulation check."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .objectives import REGISTRY
from .problem import Limits

__all__ = ["KEPT", "Violation", "Resimulation", "OptimalTrajectory"]

KEPT = 1e-6  # a limit exceeded by less than this fraction of it counts as kept (IPOPT's tolerance)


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
        return self.amount <= KEPT * max(abs(self.limit or 0.0), 1.0)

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
        what = REGISTRY[self.objective].title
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
