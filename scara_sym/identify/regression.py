"""The regression model identification reads from a robot: the base regressor as a CasADi Function
and in batches, the base parameters, the standard parameters, and the stacking of samples.

Everything numeric goes through the robot's generated Functions (`base_regressor`,
`inverse_dynamics`; scara_sym.parameters for the standard parameters and their inverse map)."""
from __future__ import annotations

import numpy as np

from ..errors import ScaraSymError

__all__ = ["base_functions", "stacked", "base_regressor_batch", "require_regressor"]


def require_regressor(robot, who: str) -> None:
    """ScaraSymError unless `robot` has the base regressor (derived by a scara-sym with issue 12's Functions)."""
    fns = getattr(robot, "functions", {})
    if "base_regressor" not in fns or not hasattr(robot, "base_parameters"):
        raise ScaraSymError(f"{who}: {getattr(robot, 'name', robot)!r} has no base_regressor Function; re-derive it "
                            f"with this scara-sym (`scara-sym derive ROBOT.toml`) to identify its parameters")


def base_functions(robot):
    """(Y_b, ID): the casadi Functions (q, qd, qdd) -> (n, b) base regressor and -> (n,) inverse dynamics."""
    require_regressor(robot, "identify")
    return robot.functions["base_regressor"], robot.functions["inverse_dynamics"]


def stacked(Yb, q, qd, qdd) -> np.ndarray:
    """The stacked base regressor (N n, b), rows sample-major (sample 0's n rows, then sample 1's, ...),
    from the casadi Function Yb over samples q, qd, qdd (N, n)."""
    Y = base_regressor_batch(Yb, q, qd, qdd)
    return Y.reshape(-1, Y.shape[-1])


def base_regressor_batch(Yb, q, qd, qdd) -> np.ndarray:
    """(N, n, b) from the casadi Function Yb over the samples (N, n)."""
    q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
    N, n = q.shape
    out = np.array(Yb.map(N)(q.T, qd.T, qdd.T))  # (n, N b): sample blocks side by side
    b = out.shape[1] // N
    return out.reshape(n, N, b).transpose(1, 0, 2)
