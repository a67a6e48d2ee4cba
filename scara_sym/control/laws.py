"""The control laws: PD, PD with gravity compensation, computed torque, PID, a constant torque and a
user's CasADi Function; as_controller turns what a user passes into one."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..checks import state_vector
from ..errors import InputError
from .base import (Controller, Law, LoopContext, fmt, gain, gain_text, law_function, matrices, no_state,
                   per_joint, shared_law, stack, symbols)
from .reference import Reference

__all__ = ["PD", "PDGravity", "ComputedTorque", "PID", "ConstantTorque", "FunctionController", "as_controller"]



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
        return (gain(self.Kp_given, n, "Kp", self.name), gain(self.Kd_given, n, "Kd", self.name))

    def _reference(self, n: int) -> Reference:
        return Reference.make(self.reference_given, n, f"{self.name}: q_des")

    def _pd_parts(self, ctx: LoopContext, numbers: bool = True):
        """The shared pieces: the gains' values (Kp, Kd), the reference samples w (None when not
        numbers), the symbols, the gains as parameter symbols (Kp_s, Kd_s from p, 2 n^2 entries),
        e = q_d - q, ed = qd_d - qd."""
        n = ctx.n
        Kp, Kd = self._gains(n) if numbers else (None, None)
        w = self._reference(n).sample(ctx.t, n) if numbers else None
        t, q, qd, z, wv = symbols(n, 0, 3 * n)
        p = ca.SX.sym("p", 2 * n * n)
        Kp_s, Kd_s = matrices(p, n, 2)
        q_d, qd_d, qdd_d = wv[:n], wv[n:2 * n], wv[2 * n:]
        e, ed = q_d - q, qd_d - qd
        return (Kp, Kd, w, t, q, qd, z, wv, p, Kp_s, Kd_s, qdd_d, e, ed)

    def _describe(self, extra: str = "") -> str:
        kp, kd = gain_text(self.Kp_given), gain_text(self.Kd_given)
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
            return law_function("pd", t, q, qd, z, wv, ca.mtimes(Kp_s, e) + ca.mtimes(Kd_s, ed), z, p)
        f, structure = shared_law((type(self), n), law)
        return Law(None, w, no_state, self.__repr__, parametric=f, p=stack(Kp, Kd), structure=structure)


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
        return Law(None, w, no_state, self.__repr__,
                   parametric=law_function("pd_gravity", t, q, qd, z, wv, tau, z, p), p=stack(Kp, Kd))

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
        return Law(None, w, no_state, self.__repr__,
                   parametric=law_function("computed_torque", t, q, qd, z, wv, tau, z, p), p=stack(Kp, Kd))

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
        Ki = gain(self.Ki_given, n, "Ki", self.name)
        lim = per_joint(self.integral_limit, n, "integral_limit", self.name, default=math.inf)
        w = self._reference(n).sample(ctx.t, n)

        def law():
            t, q, qd, z, wv = symbols(n, n, 3 * n)
            p = ca.SX.sym("p", 3 * n * n + n)
            Kp_s, Ki_s, Kd_s = matrices(p, n, 3)
            lim_s = p[3 * n * n:]
            e, ed = wv[:n] - q, wv[n:2 * n] - qd
            tau = ca.mtimes(Kp_s, e) + ca.mtimes(Ki_s, z) + ca.mtimes(Kd_s, ed)
            z_next = ca.fmin(ca.fmax(z + e * ctx.dt, -lim_s), lim_s)
            return law_function("pid", t, q, qd, z, wv, tau, z_next, p)
        f, structure = shared_law((type(self), n, float(ctx.dt)), law)
        return Law(None, w, lambda q0, qd0: np.zeros(n), self.__repr__, parametric=f, p=stack(Kp, Ki, Kd, lim),
                   structure=structure)

    def __repr__(self):
        extra = f", Ki={gain_text(self.Ki_given)}"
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
        t, q, qd, z, wv = symbols(n, 0, 0)
        p = ca.SX.sym("p", n)
        return Law(None, np.zeros((len(ctx.t), 0)), no_state, self.__repr__,
                   parametric=law_function("constant_torque", t, q, qd, z, wv, p + 0 * q, z, p), p=tau0)

    def __repr__(self):
        return "ConstantTorque(0)" if self.tau_given is None else f"ConstantTorque({fmt(self.tau_given)})"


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
        t, q, qd, z, wv = symbols(n, 0, 0)
        tau = f(t, q, qd) if f.n_in() == 3 else f(q, qd)
        if isinstance(tau, (list, tuple)):
            tau = tau[0]
        return Law(law_function("user_law", t, q, qd, z, wv, tau, z), np.zeros((len(ctx.t), 0)), no_state,
                   self.__repr__)

    def __repr__(self):
        return f"FunctionController({self.f.name()})"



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


