"""The objectives of optimal_trajectory, as a registry: name -> Objective. A new objective is one
entry: its cost as an expression of the transcription's Terms, the value reported for people,
and whether it needs a fixed duration.

    time     T                                  (the duration is free; T only sets the warm start)
    effort   int sum_i w_i tau_i^2 dt           (T fixed; w_i = 1 / tau_max_i^2 by default)
    energy   int sum_i max(tau_i qd_i, 0) dt    (T fixed: the positive mechanical work, the energy
                                                 of scara_sym.sizing; motors do not regenerate)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

__all__ = ["Terms", "Objective", "REGISTRY", "OBJECTIVES", "positive_work"]


@dataclass(frozen=True)
class Terms:
    """What a transcription offers an objective, over K intervals of durations H (1, K):
    durations: the phases' durations (MX, fixed ones constant); T_guess: their warm-start sum [s];
    effort: int sum w tau^2 dt with the caller's weights; effort_n: the same with 1 / tau_scale^2
    (normalised); qd (n, K + 1) at the knots; tau_left, tau_right (n, K): the torque at each
    interval's start and end; tau_scale, qd_scale (n,): the variables' scales; regularization:
    the weight of effort_n added to objectives whose optimum leaves some torques free."""

    durations: list
    T_guess: float
    H: object
    effort: object
    effort_n: object
    qd: object
    tau_left: object
    tau_right: object
    tau_scale: np.ndarray
    qd_scale: np.ndarray
    regularization: float
    K: int


@dataclass(frozen=True)
class Objective:
    """One objective: cost(terms) -> the NLP's cost (MX scalar); value(duration, cost_at_solution,
    t, qd, tau, method) -> the objective_value reported; fixed_duration: needs T (else T is free);
    normalised: the cost is divided by its value at the warm start (time is normalised already);
    title: for people ("minimum time")."""

    name: str
    title: str
    fixed_duration: bool
    cost: Callable[[Terms], object]
    value: Callable[..., float]
    normalised: bool = True


def positive_work(t, qd, tau, method: str) -> float:
    """int sum_i max(tau_i qd_i, 0) dt [J] by the transcription's quadrature (trapezoidal per interval,
    the held torque for "shooting"), without the smoothing of the max used while optimising."""
    h = np.diff(t)[:, None]
    left = tau[:-1]
    right = tau[:-1] if method == "shooting" else tau[1:]
    p = np.maximum(left * qd[:-1], 0.0) + np.maximum(right * qd[1:], 0.0)
    return float((h * p / 2).sum())


def _time(c: Terms):
    return sum(c.durations) / c.T_guess + c.regularization * c.effort_n / c.T_guess


def _effort(c: Terms):
    return c.effort


def _energy(c: Terms):
    # max(p, 0) smoothed as (p + sqrt(p^2 + eps^2)) / 2, eps 1e-3 of each joint's tau_max qd_max
    eps = ca.repmat(ca.DM(1e-3 * c.tau_scale * c.qd_scale), 1, c.K)

    def pos(p):
        return (p + ca.sqrt(p * p + eps * eps)) / 2
    P = ca.sum1(pos(c.tau_left * c.qd[:, :c.K]) + pos(c.tau_right * c.qd[:, 1:])) / 2  # (1, K)
    return ca.mtimes(P, c.H.T) + c.regularization * c.effort_n * float(np.mean(c.tau_scale * c.qd_scale))


REGISTRY: dict[str, Objective] = {
    "time": Objective("time", "minimum time", False, _time, lambda duration, *_: duration, normalised=False),
    "effort": Objective("effort", "minimum effort", True, _effort,
                        lambda duration, cost, *_: float(np.array(cost).reshape(-1)[0])),
    "energy": Objective("energy", "minimum energy", True, _energy,
                        lambda duration, cost, t, qd, tau, method: positive_work(t, qd, tau, method)),
}
OBJECTIVES = tuple(REGISTRY)
