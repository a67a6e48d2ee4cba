"""Controllers for closed-loop simulation, each one a CasADi expression of the measured state.

    from scara_sym import control
    pd = control.PD(Kp=[80, 60, 50, 10], Kd=[15, 10, 8, 2], q_des=[0.785, 0.524, 0.05, 0])
    pdg = control.PDGravity(Kp, Kd, q_des)                          # PD + G(q)
    ct = control.ComputedTorque(None, Kp, Kd, (t, q_d, qd_d, qdd_d))  # on the plant's own model
    ct_bad = control.ComputedTorque(robot.with_params(m_4=0.6), Kp, Kd, (t, q_d, qd_d, qdd_d))
    pid = control.PID(Kp, Ki, Kd, q_des, integral_limit=0.5)
    real = control.Saturated(control.Discrete(control.Sensor(pd, counts=4096, q_noise=1e-4, seed=1),
                                              rate=500.0))          # motor limits, 500 Hz, encoders
    robot.simulate(real, q0, qd0, t_final=5.0, dt=1e-3)             # scara_sym.simulate.simulate

Sign conventions (every controller): a positive position error q_d - q gives a positive torque,
a positive velocity (at rest target) a negative one; torques act in the joint's positive
direction, as in tau = M qdd + C qd + G + F (docs/conventions.md).

The protocol. A controller is digital: `simulate` evaluates it at the plant's samples t_k = k dt
and holds its torque over each step (zero-order hold). `controller.build(ctx)` returns a `Law`:

* `function`: a casadi.Function (t, q, qd, z, w) -> (tau, z_next) on SX symbols, where z (nz,)
  is the controller's internal state (a PID integral, a held torque, a previous encoder
  reading) carried from one evaluation to the next, and w (nw,) the sample's row of exogenous
  inputs (reference samples, noise samples, sample-instant flags);
* `w`: the (K, nw) array of those inputs at the K evaluation times ctx.t, computed in numpy
  before the run (so a seeded noise sequence is an input, and the graph stays deterministic);
* `z0(q0, qd0)`: the internal state at the start.

Wrappers (Saturated, Discrete, Sensor) build their inner controller's Law and call its Function
inside their own, so any stack of them is one expression and the closed loop stays one CasADi
graph. References (q_d, qd_d, qdd_d) are sampled at the evaluation times in numpy (see
`Reference`): a constant target, samples with their times, or a Python function of t.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from . import checks
from .errors import InputError

__all__ = ["Controller", "Law", "LoopContext", "Reference", "PD", "PDGravity", "ComputedTorque", "PID",
           "ConstantTorque", "FunctionController", "Saturated", "Discrete", "Sensor", "as_controller",
           "encoder_resolution"]


# -------------------------------------------------------------------------------------------------
# the protocol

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
            self._function = _law_function(P.name(), *args, *P(*args, ca.DM(self.p)))
        return self._function

    @property
    def parametric(self) -> ca.Function:
        """(t, q, qd, z, w, p) -> (tau, z_next): the law with its parameters as the last input."""
        if self._parametric is None:
            f = self._function
            args = [ca.SX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(5)]
            self._parametric = _law_function(f.name(), *args, *f(*args), p=ca.SX.sym("p", 0))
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


def _symbols(n: int, nz: int, nw: int):
    return (ca.SX.sym("t"), ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("z", nz), ca.SX.sym("w", nw))


def _law_function(name: str, t, q, qd, z, w, tau, z_next, p=None) -> ca.Function:
    # dense outputs: a structurally zero entry (a constant 0 torque) would otherwise never be written
    ins, names = [t, q, qd, z, w], ["t", "q", "qd", "z", "w"]
    if p is not None:
        ins, names = ins + [p], names + ["p"]
    return ca.Function(name, ins, [ca.densify(tau), ca.densify(z_next)], names, ["tau", "z_next"])


# the parametric laws that depend on the joint count (and a PID's period) alone: (class, n, ...) ->
# (Function, its serialisation), built once
_SHARED_LAWS: dict = {}


def _shared_law(key, make):
    """The parametric law Function of `key` and its structure string, built by make() on first use."""
    hit = _SHARED_LAWS.get(key)
    if hit is None:
        f = make()
        hit = _SHARED_LAWS[key] = (f, f.serialize())
        if len(_SHARED_LAWS) > 64:
            _SHARED_LAWS.pop(next(iter(_SHARED_LAWS)))
    return hit


def _matrices(p, n: int, count: int):
    """`count` (n, n) matrices stored column-major one after the other at the start of the symbol p."""
    return [ca.reshape(p[k * n * n:(k + 1) * n * n], n, n) for k in range(count)]


def _stack(*arrays) -> np.ndarray:
    """Parameter values in the order _matrices (and plain vectors after them) read them: column-major."""
    return np.concatenate([np.asarray(a, dtype=float).ravel(order="F") for a in arrays])


def _no_state(q0, qd0) -> np.ndarray:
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


def as_controller(obj) -> Controller | None:
    """obj as a Controller: a Controller itself, a casadi.Function (t, q, qd) -> tau or (q, qd) -> tau
    (FunctionController), None (zero torque); None for a plain Python callable (simulate's slow path)."""
    if obj is None:
        return ConstantTorque()
    if isinstance(obj, Controller):
        return obj
    if isinstance(obj, ca.Function):
        return FunctionController(obj)
    return None


# -------------------------------------------------------------------------------------------------
# input checks

def state_vector(x, n: int, name: str, who: str) -> np.ndarray:
    """x as n finite floats (n,), else InputError naming `who` and `name`."""
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{who}: {name} must be {n} numbers, got {x!r}") from None
    if arr.shape != (n,):
        raise InputError(f"{who}: {name} must have shape ({n},), got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise InputError(f"{who}: {name} is not finite at joint {bad[0] + 1} (value {arr[bad[0]]})")
    return arr


def _gain(K, n: int, name: str, who: str) -> np.ndarray:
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


def _per_joint(x, n: int, name: str, who: str, default: float | None = None) -> np.ndarray:
    """A scalar or (n,) vector of non-negative numbers (inf allowed) as (n,); None: `default` for
    every joint (scara_sym.checks.per_joint, the one wording)."""
    if x is None:
        return np.full(n, default)
    return checks.per_joint(x, n, name, who, nonnegative=True, finite=False)


def _fmt(v) -> str:
    return np.array2string(np.asarray(v, dtype=float), precision=4, separator=", ", threshold=12)


def _gain_text(K) -> str:
    """A gain for people: its diagonal when it is diagonal, else the matrix."""
    try:
        arr = np.asarray(K, dtype=float)
    except (TypeError, ValueError):
        return repr(K)
    if arr.ndim == 2 and arr.shape[0] == arr.shape[1] and np.array_equal(arr, np.diag(np.diag(arr))):
        return f"diag({_fmt(np.diag(arr))})"
    return _fmt(arr).replace("\n", "")


# -------------------------------------------------------------------------------------------------
# references

class Reference:
    """A joint-space reference q_d(t), qd_d(t), qdd_d(t) [rad or m, per s, per s^2].

    Reference.constant(q)                 a fixed target (qd_d = qdd_d = 0)
    Reference(t, q, qd=None, qdd=None)    samples at times t (M,), q (M, n): linear
                                          interpolation between samples, the first / last
                                          sample held outside [t[0], t[-1]]; a missing qd or
                                          qdd is np.gradient of the one before it
    Reference.function(f)                 a Python function of t (a float): f(t) -> q, or
                                          (q, qd, qdd); with q alone, qd and qdd are central
                                          differences (step 1e-4 s; pass all three for exactness)
    Reference.make(x, n)                  any of these from what a user passes: a Reference, an
                                          object with t and q attributes (qd, qdd optional; e.g.
                                          a ViaPointTrajectory), a tuple (t, q[, qd[, qdd]]), a
                                          callable, or a vector (a constant target)

    `sample(times, n)` gives (K, 3n): [q_d, qd_d, qdd_d] at each time, the rows fed to the
    controller's law as exogenous inputs.
    """

    def __init__(self, t=None, q=None, qd=None, qdd=None, *, _const=None, _func=None):
        self._const, self._func = _const, _func
        self.t = self.q = self.qd = self.qdd = None
        if _const is not None or _func is not None:
            return
        who = "Reference"
        try:
            t = np.asarray(t, dtype=float)
            q = np.asarray(q, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"{who}: t and q must be arrays of numbers") from None
        if t.ndim != 1 or t.shape[0] < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise InputError(f"{who}: t must be a strictly increasing finite vector of at least 2 times, "
                             f"got shape {t.shape}")
        if q.ndim == 1:
            q = q[:, None]
        if q.ndim != 2 or q.shape[0] != t.shape[0]:
            raise InputError(f"{who}: q must have shape ({t.shape[0]}, n) to match t, got {q.shape}")
        derived = []
        for name, given in (("qd", qd), ("qdd", qdd)):
            if given is None:
                arr = np.gradient(q if name == "qd" else derived[0], t, axis=0)
            else:
                arr = np.asarray(given, dtype=float)
                if arr.ndim == 1:
                    arr = arr[:, None]
                if arr.shape != q.shape:
                    raise InputError(f"{who}: {name} must have the shape of q {q.shape}, got {arr.shape}")
            derived.append(arr)
        for name, arr in (("q", q), ("qd", derived[0]), ("qdd", derived[1])):
            bad = np.argwhere(~np.isfinite(arr))
            if bad.size:
                raise InputError(f"{who}: {name} is not finite at sample {bad[0][0]}, joint {bad[0][1] + 1}")
        self.t, self.q, self.qd, self.qdd = t, q, derived[0], derived[1]

    @classmethod
    def constant(cls, q) -> "Reference":
        arr = np.asarray(q, dtype=float).reshape(-1)
        if not np.all(np.isfinite(arr)):
            raise InputError(f"Reference: the target must be finite, got {_fmt(arr)}")
        return cls(_const=arr)

    @classmethod
    def function(cls, f) -> "Reference":
        if not callable(f):
            raise InputError(f"Reference.function: expected a callable f(t), got {f!r}")
        return cls(_func=f)

    @classmethod
    def make(cls, x, n: int, who: str = "reference") -> "Reference":
        if isinstance(x, Reference):
            ref = x
        elif hasattr(x, "t") and hasattr(x, "q") and not isinstance(x, np.ndarray):
            ref = cls(x.t, x.q, getattr(x, "qd", None), getattr(x, "qdd", None))
        elif callable(x):
            ref = cls.function(x)
        elif isinstance(x, (tuple, list)) and 2 <= len(x) <= 4 and np.ndim(x[0]) == 1 and np.ndim(x[1]) >= 1 \
                and len(x[0]) == len(x[1]) and len(x[0]) >= 2 and np.ndim(x[1]) == 2:
            ref = cls(*x)
        else:
            try:
                arr = np.asarray(x, dtype=float)
            except (TypeError, ValueError):
                raise InputError(f"{who}: expected a target vector of {n} numbers, samples (t, q[, qd[, qdd]]), "
                                 f"a trajectory object or a function of t; got {x!r}") from None
            if arr.shape != (n,):
                raise InputError(f"{who}: a constant target must have shape ({n},), got shape {arr.shape}")
            ref = cls.constant(arr)
        if ref._const is not None and ref._const.shape != (n,):
            raise InputError(f"{who}: the target has {ref._const.shape[0]} entries but the robot has {n} joints")
        if ref.q is not None and ref.q.shape[1] != n:
            raise InputError(f"{who}: the reference has {ref.q.shape[1]} joints but the robot has {n}")
        return ref

    @property
    def is_constant(self) -> bool:
        return self._const is not None

    def sample(self, times, n: int) -> np.ndarray:
        """[q_d, qd_d, qdd_d] at each of `times` (K,): shape (K, 3n)."""
        times = np.asarray(times, dtype=float).reshape(-1)
        K = times.shape[0]
        if self._const is not None:
            return np.hstack([np.tile(self._const, (K, 1)), np.zeros((K, 2 * n))])
        if self._func is not None:
            return self._sample_function(times, n)
        out = np.empty((K, 3 * n))
        for block, arr in enumerate((self.q, self.qd, self.qdd)):
            for j in range(n):
                out[:, block * n + j] = np.interp(times, self.t, arr[:, j])
        return out

    def _call(self, t: float, n: int):
        try:
            r = self._func(float(t))
        except Exception as e:  # the user's function: say which time broke it
            raise InputError(f"Reference.function: the reference function failed at t = {t:g} s "
                             f"({e.__class__.__name__}: {e})") from e
        if isinstance(r, tuple) and len(r) == 3:
            parts = [np.asarray(p, dtype=float).reshape(-1) for p in r]
        else:
            parts = [np.asarray(r, dtype=float).reshape(-1)]
        for p in parts:
            if p.shape != (n,) or not np.all(np.isfinite(p)):
                raise InputError(f"Reference.function: at t = {t:g} s the function returned {_fmt(p)}; expected "
                                 f"{n} finite numbers (q) or a tuple (q, qd, qdd) of them")
        return parts

    def _sample_function(self, times, n: int) -> np.ndarray:
        out = np.empty((times.shape[0], 3 * n))
        h = 1e-4
        for k, tk in enumerate(times):
            parts = self._call(tk, n)
            if len(parts) == 3:
                out[k] = np.concatenate(parts)
            else:
                qm, qp = self._call(tk - h, n)[0], self._call(tk + h, n)[0]
                q = parts[0]
                out[k] = np.concatenate([q, (qp - qm) / (2 * h), (qp - 2 * q + qm) / (h * h)])
        return out

    def __repr__(self):
        if self._const is not None:
            return f"Reference.constant({_fmt(self._const)})"
        if self._func is not None:
            return f"Reference.function({getattr(self._func, '__name__', 'f')})"
        return f"Reference(samples: {self.t.shape[0]} over [{self.t[0]:g}, {self.t[-1]:g}] s)"


# -------------------------------------------------------------------------------------------------
# the laws

def _model_of(model, ctx: LoopContext):
    return ctx.robot if model is None else model


def _check_model(model, ctx: LoopContext, who: str):
    m = _model_of(model, ctx)
    if getattr(m, "n", None) != ctx.n or not hasattr(m, "functions"):
        raise InputError(f"{who}: the model must be a Robot with {ctx.n} joints (like the plant), got {m!r}")
    return m


class _Tracking(Controller):
    """Shared parts of the controllers that follow a reference with gains Kp, Kd."""

    name = "tracking"

    def __init__(self, Kp, Kd, q_des):
        self.Kp_given, self.Kd_given, self.reference_given = Kp, Kd, q_des

    def _gains(self, n: int):
        return (_gain(self.Kp_given, n, "Kp", self.name), _gain(self.Kd_given, n, "Kd", self.name))

    def _reference(self, n: int) -> Reference:
        return Reference.make(self.reference_given, n, f"{self.name}: q_des")

    def _pd_parts(self, ctx: LoopContext, numbers: bool = True):
        """The shared pieces: the gains' values (Kp, Kd), the reference samples w (None when not
        numbers), the symbols, the gains as parameter symbols (Kp_s, Kd_s from p, 2 n^2 entries),
        e = q_d - q, ed = qd_d - qd."""
        n = ctx.n
        Kp, Kd = self._gains(n) if numbers else (None, None)
        w = self._reference(n).sample(ctx.t, n) if numbers else None
        t, q, qd, z, wv = _symbols(n, 0, 3 * n)
        p = ca.SX.sym("p", 2 * n * n)
        Kp_s, Kd_s = _matrices(p, n, 2)
        q_d, qd_d, qdd_d = wv[:n], wv[n:2 * n], wv[2 * n:]
        e, ed = q_d - q, qd_d - qd
        return (Kp, Kd, w, t, q, qd, z, wv, p, Kp_s, Kd_s, qdd_d, e, ed)

    def _describe(self, extra: str = "") -> str:
        kp, kd = _gain_text(self.Kp_given), _gain_text(self.Kd_given)
        return f"{self.__class__.__name__}(Kp={kp}, Kd={kd}{extra})"

    def __repr__(self):
        return self._describe()


class PD(_Tracking):
    """PD regulator / tracker: tau = Kp (q_d - q) + Kd (qd_d - qd); with a constant target
    (qd_d = 0) tau = Kp (q_des - q) - Kd qd, the tutorial's example 7 law. No gravity
    compensation: a joint loaded by gravity settles off target by Kp^-1 G(q).

    Kp, Kd: scalars, (n,) diagonals or (n, n) matrices [N m/rad, N m s/rad; N/m, N s/m];
    q_des: a target (n,), or a trajectory (see Reference.make).
    """

    name = "PD"

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        Kp, Kd = self._gains(n)
        w = self._reference(n).sample(ctx.t, n)

        def law():
            _, _, _, t, q, qd, z, wv, p, Kp_s, Kd_s, _, e, ed = self._pd_parts(ctx, numbers=False)
            return _law_function("pd", t, q, qd, z, wv, ca.mtimes(Kp_s, e) + ca.mtimes(Kd_s, ed), z, p)
        f, structure = _shared_law((type(self), n), law)
        return Law(None, w, _no_state, self.__repr__, parametric=f, p=_stack(Kp, Kd), structure=structure)


class PDGravity(_Tracking):
    """PD plus gravity compensation: tau = Kp (q_d - q) + Kd (qd_d - qd) + G(q), with G from
    `model` (None: the simulated robot; a perturbed Robot for robustness studies). On an exact
    model a constant target is reached with no steady-state error."""

    name = "PDGravity"

    def __init__(self, Kp, Kd, q_des, model=None):
        super().__init__(Kp, Kd, q_des)
        self.model = model

    def build(self, ctx: LoopContext) -> Law:
        Kp, Kd, w, t, q, qd, z, wv, p, Kp_s, Kd_s, qdd_d, e, ed = self._pd_parts(ctx)
        G = _check_model(self.model, ctx, self.name).functions["gravity_torque"](q)
        tau = ca.mtimes(Kp_s, e) + ca.mtimes(Kd_s, ed) + G
        return Law(None, w, _no_state, self.__repr__,
                   parametric=_law_function("pd_gravity", t, q, qd, z, wv, tau, z, p), p=_stack(Kp, Kd))

    def __repr__(self):
        return self._describe("" if self.model is None else f", model={self.model!r}")


class ComputedTorque(_Tracking):
    """Computed torque (inverse-dynamics control):
        tau = M(q) (qdd_d + Kd (qd_d - qd) + Kp (q_d - q)) + C(q, qd) qd + G(q) [+ F(qd)]
    with M, C, G, F from `robot_model` (None: the simulated robot itself, a perfect model; a
    perturbed one, e.g. robot.with_params(m_4=0.6), for robustness studies). On a perfect model
    the error obeys e'' + Kd e' + Kp e = 0 exactly. friction=False leaves F out of the model.

    Kp, Kd [1/s^2, 1/s] (scalars, diagonals or matrices); trajectory: see Reference.make.
    """

    name = "ComputedTorque"

    def __init__(self, robot_model, Kp, Kd, trajectory, friction: bool = True):
        super().__init__(Kp, Kd, trajectory)
        self.model, self.friction = robot_model, bool(friction)

    def build(self, ctx: LoopContext) -> Law:
        Kp, Kd, w, t, q, qd, z, wv, p, Kp_s, Kd_s, qdd_d, e, ed = self._pd_parts(ctx)
        fn = _check_model(self.model, ctx, self.name).functions
        v = qdd_d + ca.mtimes(Kd_s, ed) + ca.mtimes(Kp_s, e)
        tau = ca.mtimes(fn["mass_matrix"](q), v) + ca.mtimes(fn["coriolis"](q, qd), qd) + fn["gravity_torque"](q)
        if self.friction:
            tau = tau + fn["friction_torque"](qd)
        return Law(None, w, _no_state, self.__repr__,
                   parametric=_law_function("computed_torque", t, q, qd, z, wv, tau, z, p), p=_stack(Kp, Kd))

    def __repr__(self):
        extra = "" if self.model is None else f", model={self.model!r}"
        return self._describe(extra + ("" if self.friction else ", friction=False"))


class PID(_Tracking):
    """PID: tau = Kp e + Ki I + Kd (qd_d - qd), e = q_d - q, with the integral I of e kept by
    the controller at its own period dt: I_{k+1} = clip(I_k + e_k dt, -integral_limit,
    integral_limit) (forward Euler: the torque at t_k uses I_k, the integral up to t_k). The
    derivative acts on the measured velocity (no derivative kick on a step target).
    integral_limit: None (no anti-windup clamp), a scalar or (n,) [rad s or m s]."""

    name = "PID"

    def __init__(self, Kp, Ki, Kd, q_des, integral_limit=None):
        super().__init__(Kp, Kd, q_des)
        self.Ki_given, self.integral_limit = Ki, integral_limit

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        Kp, Kd = self._gains(n)
        Ki = _gain(self.Ki_given, n, "Ki", self.name)
        lim = _per_joint(self.integral_limit, n, "integral_limit", self.name, default=math.inf)
        w = self._reference(n).sample(ctx.t, n)

        def law():
            t, q, qd, z, wv = _symbols(n, n, 3 * n)
            p = ca.SX.sym("p", 3 * n * n + n)
            Kp_s, Ki_s, Kd_s = _matrices(p, n, 3)
            lim_s = p[3 * n * n:]
            e, ed = wv[:n] - q, wv[n:2 * n] - qd
            tau = ca.mtimes(Kp_s, e) + ca.mtimes(Ki_s, z) + ca.mtimes(Kd_s, ed)
            z_next = ca.fmin(ca.fmax(z + e * ctx.dt, -lim_s), lim_s)
            return _law_function("pid", t, q, qd, z, wv, tau, z_next, p)
        f, structure = _shared_law((type(self), n, float(ctx.dt)), law)
        return Law(None, w, lambda q0, qd0: np.zeros(n), self.__repr__, parametric=f, p=_stack(Kp, Ki, Kd, lim),
                   structure=structure)

    def __repr__(self):
        extra = f", Ki={_gain_text(self.Ki_given)}"
        if self.integral_limit is not None:
            extra += f", integral_limit={self.integral_limit}"
        return self._describe(extra)


class ConstantTorque(Controller):
    """tau = constant (default zero: free motion), [N m or N]."""

    def __init__(self, tau=None):
        self.tau_given = tau

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        tau0 = np.zeros(n) if self.tau_given is None else state_vector(self.tau_given, n, "tau", "ConstantTorque")
        t, q, qd, z, wv = _symbols(n, 0, 0)
        p = ca.SX.sym("p", n)
        return Law(None, np.zeros((len(ctx.t), 0)), _no_state, self.__repr__,
                   parametric=_law_function("constant_torque", t, q, qd, z, wv, p + 0 * q, z, p), p=tau0)

    def __repr__(self):
        return "ConstantTorque(0)" if self.tau_given is None else f"ConstantTorque({_fmt(self.tau_given)})"


class FunctionController(Controller):
    """A user's CasADi law: a casadi.Function (t, q, qd) -> tau, or (q, qd) -> tau (dense column
    inputs and output of the robot's size). It must be stateless; wrap it for more."""

    def __init__(self, f: ca.Function):
        if not isinstance(f, ca.Function):
            raise InputError(f"FunctionController: expected a casadi.Function, got {f!r}")
        if f.n_in() not in (2, 3) or f.n_out() < 1:
            raise InputError(f"FunctionController: {f.name()} must take (t, q, qd) or (q, qd) and return tau, "
                             f"it has {f.n_in()} inputs and {f.n_out()} outputs")
        if not f.is_a("SXFunction"):
            try:  # an MX law of elementary operations can be expanded onto SX symbols
                f = f.expand()
            except RuntimeError as e:
                raise InputError(f"FunctionController: {f.name()} cannot be expanded to SX (it calls a solver or "
                                 f"an external); simulate it as a Python callable instead "
                                 f"({str(e).strip().splitlines()[-1][:160]})") from None
        self.f = f

    def build(self, ctx: LoopContext) -> Law:
        n, f = ctx.n, self.f
        sizes = [(1, 1)] * (f.n_in() == 3) + [(n, 1), (n, 1)]
        for i, shape in enumerate(sizes):
            if f.size_in(i) != shape:
                raise InputError(f"FunctionController: input {i} ({f.name_in(i)}) of {f.name()} must be {shape}, "
                                 f"it is {f.size_in(i)}")
        if f.size_out(0) != (n, 1):
            raise InputError(f"FunctionController: the output of {f.name()} must be ({n}, 1), it is {f.size_out(0)}")
        t, q, qd, z, wv = _symbols(n, 0, 0)
        tau = f(t, q, qd) if f.n_in() == 3 else f(q, qd)
        if isinstance(tau, (list, tuple)):
            tau = tau[0]
        return Law(_law_function("user_law", t, q, qd, z, wv, tau, z), np.zeros((len(ctx.t), 0)), _no_state,
                   self.__repr__)

    def __repr__(self):
        return f"FunctionController({self.f.name()})"


# -------------------------------------------------------------------------------------------------
# wrappers

class Saturated(Controller):
    """The inner controller's torque clipped to the motors' limits: tau = clip(tau_c, -L, L).

    limits: None (each joint's motor.joint_torque_limit = peak_torque |G| from the robot file;
    inf where the file gives none), a scalar or (n,) [N m or N]."""

    def __init__(self, controller, limits=None):
        self.inner = _require(controller, "Saturated")
        self.limits = limits

    def torque_limits(self, robot) -> np.ndarray:
        if self.limits is None:
            return np.array([j.motor.joint_torque_limit for j in robot.spec.joints], dtype=float)
        return _per_joint(self.limits, robot.n, "limits", "Saturated")

    def build(self, ctx: LoopContext) -> Law:
        inner = self.inner.build(ctx)
        L = self.torque_limits(ctx.robot)
        t, q, qd, z, wv = _symbols(ctx.n, inner.nz, inner.nw)
        m = inner.n_params
        p = ca.SX.sym("p", m + ctx.n)  # the inner law's parameters, then the torque limits
        tau_c, z_next = inner.parametric(t, q, qd, z, wv, p[:m])
        tau = ca.fmin(ca.fmax(tau_c, -p[m:]), p[m:])
        return Law(None, inner.w, inner.z0, self.__repr__,
                   parametric=_law_function("saturated", t, q, qd, z, wv, tau, z_next, p),
                   p=np.concatenate([inner.p, L]))

    def __repr__(self):
        lim = "motor limits" if self.limits is None else f"limits={self.limits}"
        return f"Saturated({self.inner!r}, {lim})"


class Discrete(Controller):
    """Sample-and-hold: the inner controller runs at `rate` [Hz] (period 1/rate, a whole number
    m of plant steps) and its torque is held between its samples; the plant is stepped finer.

    At plant sample k the inner law is evaluated (and its state advanced) only when k is a
    multiple of m (k = 0 included); otherwise the last torque is output again. The inner
    controller is built with dt = 1/rate (a PID integrates at its own period)."""

    def __init__(self, controller, rate: float):
        self.inner = _require(controller, "Discrete")
        try:
            self.rate = float(rate)
        except (TypeError, ValueError):
            raise InputError(f"Discrete: rate must be a number of Hz, got {rate!r}") from None
        if not (self.rate > 0 and math.isfinite(self.rate)):
            raise InputError(f"Discrete: rate must be positive and finite, got {rate!r} Hz")

    def steps_per_sample(self, dt: float) -> int:
        """m = (1 / rate) / dt, which must be a whole number >= 1."""
        ratio = 1.0 / (self.rate * dt)
        m = round(ratio)
        if m < 1 or abs(ratio - m) > 1e-9 * max(1.0, ratio):
            raise InputError(f"Discrete: the controller period 1/{self.rate:g} Hz = {1 / self.rate:g} s must be a "
                             f"whole multiple of the plant step dt = {dt:g} s (ratio {ratio:.6g}); choose dt = "
                             f"{1 / self.rate:g} / m")
        return int(m)

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        m = self.steps_per_sample(ctx.dt)
        inner = self.inner.build(LoopContext(ctx.robot, ctx.dt * m, ctx.t))
        K = len(ctx.t)
        flags = (np.arange(K) % m == 0).astype(float)[:, None]
        w = np.hstack([flags, inner.w])
        t, q, qd, z, wv = _symbols(n, inner.nz + n, inner.nw + 1)
        p = ca.SX.sym("p", inner.n_params)
        zi, held = z[:inner.nz], z[inner.nz:]
        flag = wv[0]
        tau_c, zi_next = inner.parametric(t, q, qd, zi, wv[1:], p)
        tau = ca.if_else(flag > 0.5, tau_c, held)
        z_next = ca.vertcat(ca.if_else(flag > 0.5, zi_next, zi), tau)

        def z0(q0, qd0):
            return np.concatenate([inner.z0(q0, qd0), np.zeros(n)])

        return Law(None, w, z0, self.__repr__, parametric=_law_function("discrete", t, q, qd, z, wv, tau, z_next, p),
                   p=inner.p)

    def __repr__(self):
        return f"Discrete({self.inner!r}, rate={self.rate:g} Hz)"


def encoder_resolution(robot, counts) -> np.ndarray:
    """Joint-side resolution (n,) [rad or m] of encoders with `counts` per motor revolution
    (a scalar or (n,)) behind gear ratios G: 2 pi / (counts |G|)."""
    c = _per_joint(counts, robot.n, "counts", "encoder_resolution")
    if np.any(c <= 0):
        raise InputError(f"encoder_resolution: counts per revolution must be positive, got {_fmt(c)}")
    G = np.array([abs(j.motor.G) for j in robot.spec.joints], dtype=float)
    return 2 * math.pi / (c * G)


class Sensor(Controller):
    """What the inner controller sees: encoder-quantised, noisy measurements of (q, qd).

    q_meas = res round(q / res) + n_q, res > 0 (joints with res = 0 unquantised);
    qd_meas = qd + n_qd                             velocity="measured" (a tachometer), or
    qd_meas = (q_meas_k - q_meas_{k-1}) / dt         velocity="difference" (from the encoder,
                                                    at the controller's period; starts at 0).
    resolution: scalar or (n,) [rad or m]; or counts: encoder counts per motor revolution
    (resolution 2 pi / (counts |G|), see encoder_resolution). q_noise, qd_noise: standard
    deviations (scalar or (n,)) of Gaussian noise drawn from np.random.default_rng(seed)
    before the run and fed to the graph as inputs, so a seed reproduces a run exactly.
    """

    def __init__(self, controller, resolution=None, counts=None, q_noise=0.0, qd_noise=0.0,
                 velocity: str = "measured", seed: int | None = 0):
        self.inner = _require(controller, "Sensor")
        if resolution is not None and counts is not None:
            raise InputError("Sensor: give resolution or counts, not both")
        if velocity not in ("measured", "difference"):
            raise InputError(f"Sensor: velocity must be 'measured' or 'difference', got {velocity!r}")
        self.resolution, self.counts = resolution, counts
        self.q_noise, self.qd_noise, self.velocity, self.seed = q_noise, qd_noise, velocity, seed

    def resolutions(self, robot) -> np.ndarray:
        if self.counts is not None:
            return encoder_resolution(robot, self.counts)
        return _per_joint(self.resolution, robot.n, "resolution", "Sensor", default=0.0)

    def build(self, ctx: LoopContext) -> Law:
        n = ctx.n
        res = self.resolutions(ctx.robot)
        sq = _per_joint(self.q_noise, n, "q_noise", "Sensor")
        sqd = _per_joint(self.qd_noise, n, "qd_noise", "Sensor")
        rng = np.random.default_rng(self.seed)
        K = len(ctx.t)
        noise = rng.standard_normal((K, 2 * n)) * np.concatenate([sq, sqd])
        inner = self.inner.build(ctx)
        diff = self.velocity == "difference"
        nz_own = n if diff else 0
        t, q, qd, z, wv = _symbols(n, inner.nz + nz_own, inner.nw + 2 * n)
        p = ca.SX.sym("p", inner.n_params)
        quantise = ca.Function("quantise", [q], [_quantise(q, res)])
        q_meas = quantise(q) + wv[:n]
        if diff:
            prev = z[inner.nz:]
            qd_meas = (q_meas - prev) / ctx.dt
        else:
            qd_meas = qd + wv[n:2 * n]
        tau, zi_next = inner.parametric(t, q_meas, qd_meas, z[:inner.nz], wv[2 * n:], p)
        z_next = ca.vertcat(zi_next, q_meas) if diff else zi_next
        w = np.hstack([noise, inner.w])

        def z0(q0, qd0):
            # the previous reading of a differencing sensor starts at the first reading (no noise),
            # so that a robot at rest starts with a zero velocity estimate
            own = np.array(quantise(q0), dtype=float).reshape(-1) if diff else np.zeros(0)
            return np.concatenate([inner.z0(q0, qd0), own])

        return Law(None, w, z0, self.__repr__, parametric=_law_function("sensor", t, q, qd, z, wv, tau, z_next, p),
                   p=inner.p)

    def __repr__(self):
        parts = [repr(self.inner)]
        if self.counts is not None:
            parts.append(f"counts={self.counts}")
        elif self.resolution is not None:
            parts.append(f"resolution={self.resolution}")
        if np.any(np.asarray(self.q_noise) != 0) or np.any(np.asarray(self.qd_noise) != 0):
            parts.append(f"q_noise={self.q_noise}, qd_noise={self.qd_noise}, seed={self.seed}")
        if self.velocity != "measured":
            parts.append(f"velocity={self.velocity!r}")
        return f"Sensor({', '.join(parts)})"


def _quantise(q, res: np.ndarray):
    parts = []
    for j in range(q.shape[0]):
        r = float(res[j])
        parts.append(q[j] if r == 0 or not math.isfinite(r) else r * ca.floor(q[j] / r + 0.5))
    return ca.vertcat(*parts)


def _require(controller, who: str) -> Controller:
    c = as_controller(controller)
    if c is None:
        raise InputError(f"{who}: wraps a scara_sym.control controller or a casadi.Function; got {controller!r} "
                         f"(a plain Python callable cannot be composed into the CasADi graph)")
    return c
