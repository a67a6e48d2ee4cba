"""The controller protocol and the building blocks of a law.

    LoopContext(robot, dt, t)        what a law is built for
    Law(function, w, z0, ...)        a built controller (see the package docstring)
    Controller                       the base class: build(ctx) -> Law

The building blocks, for controller classes here and a user's own: symbols(n, nz, nw) gives the
law's inputs (t, q, qd, z, w); law_function(name, t, q, qd, z, w, tau, z_next[, p]) the Function
with dense outputs; shared_law(key, make) a parametric law built once per key; matrices(p, n, k)
and stack(*arrays) read and write (n, n) gain matrices in a parameter vector (column-major);
gain, per_joint and gain_text check and show gains.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from .. import checks
from ..checks import state_vector
from ..errors import InputError

__all__ = ["LoopContext", "Law", "Controller", "symbols", "law_function", "shared_law", "matrices", "stack",
           "no_state", "gain", "per_joint", "fmt", "gain_text"]


@dataclass(frozen=True)
class LoopContext:
    """What a controller is built for: the plant `robot`, its joint count `n`, the controller's
    own period `dt` [s] (the plant step, or a Discrete controller's sample period) and the times
    `t` (K,) [s] at which its law will be evaluated, in order (one row of w each)."""

    robot: object
    dt: float
    t: np.ndarray

    @property
    def n(self) -> int:
        return self.robot.n


class Law:
    """A built controller: `function` (t, q, qd, z, w) -> (tau, z_next) (SX, dense columns),
    `w` (K, nw) its exogenous inputs at the context's times, `z0(q0, qd0)` -> (nz,) its start
    state, `description` one line for people (a string, or a callable giving it on first use).

    Its numeric parameters (gains, limits) can be inputs instead of constants: `parametric`
    (t, q, qd, z, w, p) -> (tau, z_next) with their values `p` (n_params,), so that one graph
    serves every gain set (simulate memoises its loops by that graph). Give either `function` (a
    law without parameters) or `parametric` and `p`; the other is derived on first use
    (`function` = parametric with p substituted). `structure`: the parametric graph's
    serialisation when the caller has it already (a law shared by many builds)."""

    def __init__(self, function: ca.Function | None = None, w: np.ndarray | None = None,
                 z0: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None, description="", *,
                 parametric: ca.Function | None = None, p=None, structure: str | None = None):
        if function is None and parametric is None:
            raise InputError("Law: give its function (t, q, qd, z, w) or its parametric (t, q, qd, z, w, p)")
        self._function, self._parametric, self._structure = function, parametric, structure
        self.p = np.zeros(0) if p is None else np.asarray(p, dtype=float).reshape(-1)
        if parametric is not None and parametric.size1_in(5) != self.p.shape[0]:
            raise InputError(f"Law: {parametric.name()} takes {parametric.size1_in(5)} parameters, "
                             f"{self.p.shape[0]} given")
        self.w, self.z0, self._description = w, z0, description

    @property
    def description(self) -> str:
        d = self._description
        if callable(d):
            self._description = d = d()
        return d

    @property
    def function(self) -> ca.Function:
        """(t, q, qd, z, w) -> (tau, z_next), the parameters fixed at p."""
        if self._function is None:
            P = self._parametric
            args = [ca.SX.sym(P.name_in(i), P.sparsity_in(i)) for i in range(5)]
            self._function = law_function(P.name(), *args, *P(*args, ca.DM(self.p)))
        return self._function

    @property
    def parametric(self) -> ca.Function:
        """(t, q, qd, z, w, p) -> (tau, z_next): the law with its parameters as the last input."""
        if self._parametric is None:
            f = self._function
            args = [ca.SX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(5)]
            self._parametric = law_function(f.name(), *args, *f(*args), p=ca.SX.sym("p", 0))
        return self._parametric

    @property
    def structure(self) -> str:
        """The parametric graph, serialised: equal for laws that differ only in their parameters
        and inputs (the key simulate memoises its loops by)."""
        if self._structure is None:
            self._structure = self.parametric.serialize()
        return self._structure

    def _any(self) -> ca.Function:
        return self._function if self._function is not None else self._parametric

    @property
    def nz(self) -> int:
        return self._any().size1_in(3)

    @property
    def nw(self) -> int:
        return self._any().size1_in(4)

    @property
    def n_params(self) -> int:
        return self.p.shape[0]

    def __repr__(self):
        return f"<Law {self._any().name()}: nz = {self.nz}, nw = {self.nw}, {self.n_params} parameters>"


def symbols(n: int, nz: int, nw: int):
    return (ca.SX.sym("t"), ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("z", nz), ca.SX.sym("w", nw))


def law_function(name: str, t, q, qd, z, w, tau, z_next, p=None) -> ca.Function:
    # dense outputs: a structurally zero entry (a constant 0 torque) would otherwise never be written
    ins, names = [t, q, qd, z, w], ["t", "q", "qd", "z", "w"]
    if p is not None:
        ins, names = ins + [p], names + ["p"]
    return ca.Function(name, ins, [ca.densify(tau), ca.densify(z_next)], names, ["tau", "z_next"])


# the parametric laws that depend on the joint count (and a PID's period) alone: (class, n, ...) ->
# (Function, its serialisation), built once
_SHARED_LAWS: dict = {}


def shared_law(key, make):
    """The parametric law Function of `key` and its structure string, built by make() on first use."""
    hit = _SHARED_LAWS.get(key)
    if hit is None:
        f = make()
        hit = _SHARED_LAWS[key] = (f, f.serialize())
        if len(_SHARED_LAWS) > 64:
            _SHARED_LAWS.pop(next(iter(_SHARED_LAWS)))
    return hit


def matrices(p, n: int, count: int):
    """`count` (n, n) matrices stored column-major one after the other at the start of the symbol p."""
    return [ca.reshape(p[k * n * n:(k + 1) * n * n], n, n) for k in range(count)]


def stack(*arrays) -> np.ndarray:
    """Parameter values in the order matrices (and plain vectors after them) read them: column-major."""
    return np.concatenate([np.asarray(a, dtype=float).ravel(order="F") for a in arrays])


def no_state(q0, qd0) -> np.ndarray:
    return np.zeros(0)


class Controller:
    """Base class: subclasses implement `build(ctx) -> Law` (see the module docstring)."""

    def build(self, ctx: LoopContext) -> Law:  # pragma: no cover - abstract
        raise NotImplementedError

    def torque(self, robot, q, qd, t: float = 0.0, dt: float = 0.01) -> np.ndarray:
        """The torque (n,) this controller commands at its first evaluation, at time t in state
        (q, qd) (its internal state at the start; a Discrete controller samples there)."""
        q, qd = state_vector(q, robot.n, "q", "torque"), state_vector(qd, robot.n, "qd", "torque")
        law = self.build(LoopContext(robot, float(dt), np.array([float(t)])))
        tau, _ = law.function(float(t), q, qd, law.z0(q, qd), law.w[0])
        return np.array(tau, dtype=float).reshape(-1)

    def __repr__(self):
        return self.__class__.__name__ + "()"


def gain(K, n: int, name: str, who: str) -> np.ndarray:
    """A gain as an (n, n) matrix: a scalar (times the identity), a vector (the diagonal) or a matrix."""
    try:
        arr = np.asarray(K, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: gain {name} must be a number, a vector or a matrix, got {K!r}") from None
    if arr.ndim == 0:
        arr = arr * np.eye(n)
    elif arr.ndim == 1:
        if arr.shape[0] != n:
            raise InputError(f"{who}: gain {name} has {arr.shape[0]} entries but the robot has {n} joints")
        arr = np.diag(arr)
    elif arr.shape != (n, n):
        raise InputError(f"{who}: gain {name} must be a scalar, ({n},) or ({n}, {n}), got shape {arr.shape}")
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        i, j = bad[0]
        raise InputError(f"{who}: gain {name} is not finite at [{i}, {j}] (value {arr[i, j]})")
    return arr


def per_joint(x, n: int, name: str, who: str, default: float | None = None) -> np.ndarray:
    """A scalar or (n,) vector of non-negative numbers (inf allowed) as (n,); None: `default` for
    every joint (scara_sym.checks.per_joint, the one wording)."""
    if x is None:
        return np.full(n, default)
    return checks.per_joint(x, n, name, who, nonnegative=True, finite=False)


def fmt(v) -> str:
    return np.array2string(np.asarray(v, dtype=float), precision=4, separator=", ", threshold=12)


def gain_text(K) -> str:
    """A gain for people: its diagonal when it is diagonal, else the matrix."""
    try:
        arr = np.asarray(K, dtype=float)
    except (TypeError, ValueError):
        return repr(K)
    if arr.ndim == 2 and arr.shape[0] == arr.shape[1] and np.array_equal(arr, np.diag(np.diag(arr))):
        return f"diag({fmt(np.diag(arr))})"
    return fmt(arr).replace("\n", "")


