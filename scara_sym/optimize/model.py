"""The model Functions used inside the optimisation: the plant's forward and inverse dynamics
(scara_sym.plant) with the Coulomb term smoothed at a width chosen from the step, and a batch
evaluator."""
from __future__ import annotations

import numpy as np

from .. import plant

__all__ = ["coulomb_widths", "model_functions", "evaluate"]


def coulomb_widths(robot, coulomb_eps, h: float, configs) -> np.ndarray | None:
    """Per joint, the width [rad/s or m/s] of the smooth Coulomb friction: None when the robot has
    none; coulomb_eps for every joint when given; else (None) the narrowest that keeps the friction's
    stiffness within reach of one RK4 step of h: eps_i = 2 h |G_i| max|Tc_i| / min M_ii (the slope
    of |G| Tc tanh(qd / eps) at rest over the inertia times h is then 0.5), at least 1e-3."""
    if not plant.has_coulomb(robot):
        return None
    n = robot.n
    if coulomb_eps is not None:
        return np.full(n, float(coulomb_eps))
    level = np.array([abs(G) * max(abs(Tp), abs(Tn)) for Tp, Tn, G, _B in plant.motor_params(robot)])
    Q = np.atleast_2d(np.asarray(configs, dtype=float))
    M = np.reshape(np.asarray(robot.mass_matrix(Q), dtype=float), (Q.shape[0], n, n))
    Mmin = np.diagonal(M, axis1=1, axis2=2).min(axis=0)
    return np.maximum(2.0 * h * level / Mmin, 1e-3)


def model_functions(robot, widths):
    """(FD, ID) casadi Functions: the robot's own (widths None), or with the Coulomb term |G| Tc(sign qd)
    replaced by its smooth approximation of width widths[i] on joint i (scara_sym.plant):
    FD(q, qd, tau + F(qd) - F_smooth(qd)), ID - F + F_smooth."""
    return plant.forward_dynamics(robot, widths), plant.inverse_dynamics(robot, widths)


def evaluate(f, *args) -> np.ndarray:
    """Evaluate a casadi Function column-wise over a batch: args (K, n) -> (K, m)."""
    cols = [np.atleast_2d(np.asarray(a, dtype=float)).T for a in args]
    K = cols[0].shape[1]
    out = f.map(K)(*cols)
    return np.array(out if not isinstance(out, (list, tuple)) else out[0]).T
