"""The plant that simulation, optimisation and sizing share: the friction model, its smooth
Coulomb approximation, the forward and inverse dynamics with that friction, and the fixed-step
integrator steps. One implementation of each; simulate, optimize and sizing call these.

    from scara_sym import plant
    plant.motor_params(robot)                     # per joint (Tc_pos, Tc_neg, G, B)
    Fs = plant.smooth_friction_function(robot, 1e-3)      # (qd) -> F, Coulomb term smoothed
    fd = plant.forward_dynamics(robot, eps=1e-3)  # (q, qd, tau) -> qdd with that friction
    x1, qdd = plant.step(fd, x, tau, 1e-3, "rk4") # one step of x' = [qd; FD(q, qd, tau)], tau held

The friction model is the robot's own Function `friction_torque` (docs/conventions.md), at the
link side:
    F(qd) = B G^2 qd + Fc(qd),   Fc(qd) = |G| (Tc_pos [qd > 0] + Tc_neg [qd < 0]),  Tc_pos >= 0 >= Tc_neg.
Its viscous part is read off that Function (its slope: the Coulomb part is piecewise constant),
never written again here; `coulomb_exact` is the numpy counterpart of Fc for tests and tables.

The exact Coulomb term jumps at qd = 0, which stalls variable-step integrators and breaks
gradient-based optimisers. The smooth version used in its place:
    Fc_eps(qd) = |G| tanh(qd/eps) (Tc_pos s_+ + |Tc_neg| s_-),  s_+- = (1 +- tanh(qd/eps)) / 2
Why this and not the plain blend |G| (Tc_pos s_+ + Tc_neg s_-): both are C-infinity and reach
the exact term away from zero, but the blend is |G| (Tc_pos + Tc_neg) / 2 at rest, a force that
pushes a joint at rest and, near qd = 0, can point along the motion (power into the system)
when the friction is asymmetric. Fc_eps is 0 at rest and has the sign of qd everywhere
(Fc_eps qd >= 0: it only dissipates), it is odd when Tc_neg = -Tc_pos (then it is exactly
|G| Tc tanh(qd/eps)), and for qd != 0 the error is below
    |Fc_eps - Fc| <= 1.5 |G| max(Tc_pos, |Tc_neg|) (1 - tanh(|qd|/eps)) <= 3 |G| max(..) exp(-2 |qd| / eps),
so it converges exponentially in |qd|/eps. eps is a joint speed [rad/s, or m/s]: friction
reaches 76 % of its level at |qd| = eps and 99.9 % at 4 eps.

With the smooth term the dynamics are the robot's own with the difference added to the torque:
    FD_eps(q, qd, tau) = FD(q, qd, tau + F(qd) - F_eps(qd)),   ID_eps = ID - F + F_eps,
F_eps = B G^2 qd + Fc_eps (smooth_friction_function).

The fixed-step schemes (`step`) advance x = [q; qd] over h with the torque tau held:
* "tutorial": the tutorial's scheme (its example 7): q+ = q + qd h + qdd h^2 / 2, qd+ = qd + qdd h;
* "euler": explicit Euler, q+ = q + qd h, qd+ = qd + qdd h;
* "rk4": the classic fourth-order Runge-Kutta step;
each `substeps` times at h / substeps. They work on CasADi SX or MX expressions and on numbers.
"""
from __future__ import annotations


import casadi as ca
import numpy as np

from .errors import InputError
from .checks import positive_number

__all__ = ["FIXED_STEP", "motor_params", "has_coulomb", "coulomb_exact", "coulomb_smooth", "coulomb_smooth_casadi",
           "smooth_friction_function", "forward_dynamics", "inverse_dynamics", "step", "step_function"]

FIXED_STEP = ("tutorial", "euler", "rk4")


# -- the friction model ---------------------------------------------------------------------------

def motor_params(robot, p=None) -> list[tuple]:
    """Per joint (Tc_pos, Tc_neg, G, B), read by name from the parameter vector: floats from
    robot.params, or the entries of a symbolic vector p (robot.parametric_functions order)."""
    names = list(robot.param_names)
    src = robot.params if p is None else p

    def get(name):
        if name not in names:
            raise InputError(f"{robot.name}: the parameter vector has no {name!r} (names: {', '.join(names[:6])}, ...)")
        v = src[names.index(name)]
        return float(v) if p is None else v

    return [tuple(get(f"{x}_{i + 1}") for x in ("Tc_pos", "Tc_neg", "G", "B")) for i in range(robot.n)]


def has_coulomb(robot) -> bool:
    """True when some joint has Coulomb friction (Tc_pos or Tc_neg non-zero)."""
    return any(abs(Tp) > 0 or abs(Tn) > 0 for Tp, Tn, _G, _B in motor_params(robot))


def check_eps(fname: str, eps) -> float:
    """eps as a positive, finite float (a joint speed), else InputError naming `fname`."""
    return positive_number(eps, "eps", fname, "a joint speed [rad/s or m/s]")


def _widths(fname: str, eps, n: int) -> list[float]:
    """eps as n positive widths: one for every joint, or one per joint."""
    if np.ndim(eps) == 0:
        return [check_eps(fname, eps)] * n
    arr = list(np.asarray(eps, dtype=float).reshape(-1))
    if len(arr) != n:
        raise InputError(f"{fname}: eps must be one joint speed or {n} (one per joint), got {len(arr)}")
    return [check_eps(fname, e) for e in arr]


def coulomb_exact(qd, Tc_pos, Tc_neg, G) -> np.ndarray:
    """The exact Coulomb term |G| (Tc_pos [qd > 0] + Tc_neg [qd < 0]) (0 at qd = 0), broadcast over qd."""
    qd = np.asarray(qd, dtype=float)
    return np.abs(np.asarray(G, dtype=float)) * np.where(qd > 0, Tc_pos, np.where(qd < 0, Tc_neg, 0.0))


def _coulomb_smooth(qd, Tp, Tn, G, eps, tanh, fabs):
    # the one expression of Fc_eps (module docstring), on numbers, arrays or CasADi symbols
    th = tanh(qd / eps)
    return fabs(G) * th * (Tp * (1 + th) / 2 + fabs(Tn) * (1 - th) / 2)


def coulomb_smooth(qd, Tc_pos, Tc_neg, G, eps) -> np.ndarray:
    """Smooth Coulomb friction |G| tanh(qd/eps) (Tc_pos s_+ + |Tc_neg| s_-), s_+- = (1 +- tanh(qd/eps))/2.

    qd: joint speeds, (n,) or (N, n) (or any shape broadcasting with the parameters); Tc_pos >= 0,
    Tc_neg <= 0 [N m at the motor shaft], G the gear ratio: scalars or (n,). eps > 0 [rad/s or m/s].
    Tends to the exact |G| Tc(sign qd) as eps -> 0 for every qd != 0 (error <= 3 |G| max|Tc|
    exp(-2 |qd| / eps)); 0 at qd = 0; always has the sign of qd (dissipative). Link side, N m or N.
    """
    e = check_eps("coulomb_smooth", eps)
    arr = lambda v: np.asarray(v, dtype=float)  # noqa: E731
    return _coulomb_smooth(arr(qd), arr(Tc_pos), arr(Tc_neg), arr(G), e, np.tanh, np.abs)


def _as_column(qd_sx, n: int, fname: str):
    if isinstance(qd_sx, (list, tuple)):
        qd_sx = ca.vertcat(*qd_sx)
    if not hasattr(qd_sx, "shape") or qd_sx.shape not in ((n, 1), (1, n)) or isinstance(qd_sx, np.ndarray):
        raise InputError(f"{fname}: qd must be a CasADi SX/MX column of {n} joint speeds, got "
                         f"{type(qd_sx).__name__} of shape {getattr(qd_sx, 'shape', None)}")
    return qd_sx if qd_sx.shape == (n, 1) else qd_sx.T


def coulomb_smooth_casadi(qd_sx, robot, eps, p=None):
    """The smooth Coulomb term of coulomb_smooth as a CasADi expression (n, 1) in qd_sx.

    qd_sx: an SX (or MX) column of n joint speeds. Tc_pos_i, Tc_neg_i, G_i come from robot.params
    (by robot.param_names); pass a symbolic parameter vector p (robot.parametric_functions order)
    to keep them symbolic. eps: one width [rad/s or m/s], or one per joint. Substitute it for the
    discontinuous term in simulation and optimisation.
    """
    widths = _widths("coulomb_smooth_casadi", eps, robot.n)
    qd_sx = _as_column(qd_sx, robot.n, "coulomb_smooth_casadi")
    return ca.vertcat(*[_coulomb_smooth(qd_sx[i], Tp, Tn, G, widths[i], ca.tanh, ca.fabs)
                        for i, (Tp, Tn, G, _B) in enumerate(motor_params(robot, p))])


def _viscous(robot, qd):
    """B G^2 qd as the robot's friction_torque Function gives it: its slope (the Coulomb part of F
    is piecewise constant in qd, so its derivative is the viscous coefficient alone) times qd."""
    F = robot.functions["friction_torque"]
    x = ca.SX.sym("qd", robot.n)
    slope = ca.Function("viscous_slope", [x], [ca.jacobian(F(x), x)])(ca.DM.zeros(robot.n))
    return ca.mtimes(slope, qd)


def smooth_friction_function(robot, eps) -> ca.Function:
    """casadi.Function("friction_smooth", [qd], [F]): F = B G^2 qd + smooth Coulomb (coulomb_smooth), (n,).

    The drop-in smooth counterpart of robot.functions["friction_torque"]: its viscous part is that
    Function's, the Coulomb term smoothed with width eps [rad/s or m/s] (one, or one per joint).
    """
    widths = _widths("smooth_friction_function", eps, robot.n)
    qd = ca.SX.sym("qd", robot.n)
    F = _viscous(robot, qd) + coulomb_smooth_casadi(qd, robot, widths)
    return ca.Function("friction_smooth", [qd], [F], ["qd"], ["F"])


# -- dynamics with the (smooth) friction ----------------------------------------------------------

def _friction_change(robot, eps, qd):
    """F(qd) - F_eps(qd): what to add to the torque to trade the exact Coulomb term for the smooth one."""
    return robot.functions["friction_torque"](qd) - smooth_friction_function(robot, eps)(qd)


def forward_dynamics(robot, eps=None) -> ca.Function:
    """(q, qd, tau) -> qdd: the robot's forward_dynamics Function (eps None), or with the Coulomb
    term replaced by its smooth approximation of width eps (one, or one per joint):
    FD(q, qd, tau + F(qd) - F_eps(qd)), an SX Function "forward_dynamics_smooth"."""
    fd = robot.functions["forward_dynamics"]
    if eps is None:
        return fd
    n = robot.n
    q, qd, tau = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("tau", n)
    return ca.Function("forward_dynamics_smooth", [q, qd, tau], [fd(q, qd, tau + _friction_change(robot, eps, qd))],
                       ["q", "qd", "tau"], ["qdd"])


def inverse_dynamics(robot, eps=None) -> ca.Function:
    """(q, qd, qdd) -> tau: the robot's inverse_dynamics Function (eps None), or with the smooth
    Coulomb term of width eps: ID(q, qd, qdd) - F(qd) + F_eps(qd) ("inverse_dynamics_smooth")."""
    idf = robot.functions["inverse_dynamics"]
    if eps is None:
        return idf
    n = robot.n
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n)
    return ca.Function("inverse_dynamics_smooth", [q, qd, qdd], [idf(q, qd, qdd) - _friction_change(robot, eps, qd)],
                       ["q", "qd", "qdd"], ["tau"])


# -- fixed-step integrator steps ------------------------------------------------------------------

def step(fd, x, tau, h, method: str = "rk4", substeps: int = 1):
    """One step of `method` over h of x' = [qd; fd(q, qd, tau)] from x = [q; qd] (2n), tau held:
    (x_next, qdd) with qdd = fd(q, qd, tau) at x. `substeps` steps of h / substeps. x, tau, h:
    CasADi expressions (SX or MX) or numbers; fd a Function (q, qd, tau) -> qdd."""
    if method not in FIXED_STEP:
        raise InputError(f"plant.step: method must be one of {', '.join(FIXED_STEP)}, got {method!r}")
    n = x.shape[0] // 2

    def f(z):
        return ca.vertcat(z[n:], fd(z[:n], z[n:], tau))

    qdd = fd(x[:n], x[n:], tau)
    dh = h / substeps
    for s in range(substeps):
        q, qd = x[:n], x[n:]
        a = qdd if s == 0 else fd(q, qd, tau)
        if method == "tutorial":
            x = ca.vertcat(q + qd * dh + a * (dh * dh / 2), qd + a * dh)
        elif method == "euler":
            x = ca.vertcat(q + qd * dh, qd + a * dh)
        else:
            k1 = ca.vertcat(qd, a)
            k2 = f(x + dh / 2 * k1)
            k3 = f(x + dh / 2 * k2)
            k4 = f(x + dh * k3)
            x = x + dh / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x, qdd


def step_function(fd, n: int, method: str = "rk4", substeps: int = 1) -> ca.Function:
    """step as an SX Function (x (2n), u (n), h) -> x_next, named after the method."""
    xs, us, hs = ca.SX.sym("x", 2 * n), ca.SX.sym("u", n), ca.SX.sym("h")
    return ca.Function(method, [xs, us, hs], [step(fd, xs, us, hs, method, substeps)[0]], ["x", "u", "h"],
                       ["x_next"])
