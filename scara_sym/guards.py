"""What simulate checks around a run: the memory its samples need (refused before anything is
allocated), the stability of a fixed step for the closed loop linearised at the start (a
SimulationWarning with the largest stable dt), and divergence after the run (SimulationError
naming the sample and the joint). scara_sym.simulate re-exports the public names.
"""
from __future__ import annotations

import math
import os
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import casadi as ca
import numpy as np

from . import control
from .errors import InputError, ScaraSymError
from .plant import FIXED_STEP

__all__ = ["SimulationError", "JointLimitWarning", "SimulationWarning", "StepStability", "step_stability",
           "memory_needed", "memory_budget", "check_memory", "controller_core", "build_or_none", "law_stability",
           "find_blowup", "CHUNK_STEPS", "BLOWUP_FACTOR", "MEMO_SIZE"]

# steps per mapaccum evaluation of a ClosedLoop (scara_sym.simulate's docstring: memory)
CHUNK_STEPS = 5000
# a state this many joint ranges (at least this many rad or m) beyond the limits, or moving this many
# ranges per second, is a diverged integration, not a motion (scara_sym.simulate's docstring: stability)
BLOWUP_FACTOR = 1e6
# how many structures (loops in simulate, linearisations here) are kept per robot, least recently used dropped
MEMO_SIZE = 16


class SimulationError(ScaraSymError):
    """A simulation that could not be carried out: the state diverged, or the integrator failed."""


class JointLimitWarning(UserWarning):
    """A simulated motion left the joint limits (or hit the hard stops)."""


class SimulationWarning(UserWarning):
    """A fixed-step simulation whose step dt is beyond its scheme's stability limit for the
    linearised closed loop: the motion it returns grows where the continuous loop's would not."""


def memory_needed(N: int, n: int, nw: int = 0, nz: int = 0) -> int:
    """An upper estimate [bytes] of what simulate holds at its peak for N steps of an n-joint robot
    under a controller with nw exogenous inputs and nz internal states a sample: the times and the
    controller's inputs (N + 1 rows each, built in numpy before the run, with up to two
    temporaries of the input rows while the controller's wrappers stack them), the results x (2n),
    tau, qdd, v (n each) and z (nz) for N + 1 samples, two columns of check temporaries, and the
    chunk Functions' graph (about 3 kB a step, CHUNK_STEPS steps; twice with a shorter last chunk).
    Measured peaks (resource.getrusage, the SCARA, 1e6 rk4 steps): PD 298 B a sample (estimated
    480), Saturated(Discrete(Sensor(PD))) 662 B a sample (estimated 728)."""
    per_sample = 8 * (2 + 3 * max(nw, 1) + 5 * n + nz + 2)
    graph = 3072 * min(N, CHUNK_STEPS) * (2 if N > CHUNK_STEPS and N % CHUNK_STEPS else 1)
    return int((N + 1) * per_sample + graph)


def _memory_limit() -> tuple[float, str]:
    """The default limit [bytes] and what it is: half the physical memory, or 90 % of the memory
    available now (Linux's MemAvailable) when that is less."""
    try:
        physical = float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        physical = 8.0 * 2 ** 30
    limit, what = physical / 2, f"half the physical memory ({_bytes(physical)})"
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    available = float(line.split()[1]) * 1024
                    if 0.9 * available < limit:
                        limit, what = 0.9 * available, f"90 % of the memory available now ({_bytes(available)})"
                    break
    except (OSError, ValueError, IndexError):
        pass
    return limit, what


def _bytes(b: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{b:.0f} B"


def memory_budget(max_memory) -> tuple[float, str]:
    """The limit [bytes] a run may hold and what it is (max_memory, or the default)."""
    if max_memory is None:
        return _memory_limit()
    try:
        limit = float(max_memory)
    except (TypeError, ValueError):
        raise InputError(f"simulate: max_memory must be a number of bytes, got {max_memory!r}") from None
    if not limit > 0:
        raise InputError(f"simulate: max_memory must be a positive number of bytes, got {max_memory!r}")
    return limit, "max_memory"


def check_memory(N: int, n: int, nw: int, nz: int, t_final: float, dt: float, budget: tuple[float, str]) -> None:
    limit, what = budget
    need = memory_needed(N, n, nw, nz)
    if need > limit:
        per = (need - memory_needed(0, n, nw, nz)) / max(N, 1)
        raise InputError(
            f"simulate: t_final = {t_final:g} s at dt = {dt:g} s is {N:,} steps, whose samples need about "
            f"{_bytes(need)} ({per:.0f} bytes a sample: the times, the controller's {nw} inputs and the results "
            f"q, qd, qdd, tau, the limit excursions and {nz} controller states), more than the limit of "
            f"{_bytes(limit)} ({what}); use a larger dt, a shorter t_final, or split the run (a result's "
            f"final_state starts the next run), or pass max_memory=<bytes> to allow more")


@dataclass(frozen=True)
class StepStability:
    """The stability of a fixed-step closed loop, linearised at its start (see step_stability).

    rho: the spectral radius of the linearised map over one controller period (m = period_steps
    plant steps; 1 unless a Discrete controller holds its torque longer); growth: what the
    continuous closed loop itself does over that period (exp(max(0, max Re lambda) m dt), 1 for a
    stable loop); stable: rho <= growth (1 + 1e-5); dt_limit: the largest stable dt below dt
    found (for a Discrete controller, at its own period: dt / 2^k), None when none is (the
    controller's period itself is too long) or when stable; eigenvalue: the continuous closed
    loop's fastest eigenvalue (largest |lambda|) [1/s]."""

    method: str
    dt: float
    rho: float
    growth: float
    stable: bool
    dt_limit: float | None
    eigenvalue: complex
    period_steps: int = 1

    def describe(self) -> str:
        lam = self.eigenvalue
        lam_text = f"{lam.real:.4g}" + (f" +/- {abs(lam.imag):.4g}i" if abs(lam.imag) > 1e-12 * abs(lam) else "")
        fast = (f"the closed loop's fastest eigenvalue is {lam_text} 1/s (time scale 1/|lambda| = "
                f"{1 / abs(lam):.3g} s)" if abs(lam) > 0 else "the closed loop has no non-zero eigenvalue")
        per = "one step" if self.period_steps == 1 else f"one controller period ({self.period_steps} steps)"
        text = (f"dt = {self.dt:g} s is beyond the stability limit of the {self.method} scheme for this closed "
                f"loop (linearised at q0, qd0, torque held over each step): {per} amplifies the motion by "
                f"{self.rho:.3g}, where the continuous loop's motion "
                + ("does not grow" if self.growth == 1 else f"grows by {self.growth:.4g}") + f"; {fast}; ")
        if self.dt_limit is None:
            return text + ("the controller's sample period is itself too long for this loop: raise the "
                           "Discrete controller's rate")
        return text + f"the largest stable dt is about {self.dt_limit:.4g} s: use a smaller dt"


_STABILITY_TOL = 1e-5


def _period_map(method: str, h: float, m: int, A0: np.ndarray, B0: np.ndarray, K: np.ndarray) -> np.ndarray:
    """The linear map x -> x over m steps of `method` at step h of x' = A0 x + [0; B0] u, with u = K x
    taken at the period's start and held (the torque is held over each step as in plant_step)."""
    N2 = A0.shape[0]
    n = N2 // 2
    I = np.eye(N2)
    Bx = np.vstack([np.zeros((n, B0.shape[1])), B0])
    if method == "euler":
        Phi, Gam = I + h * A0, h * Bx
    elif method == "tutorial":
        lower = np.vstack([A0[n:], np.zeros((n, N2))])
        Phi = I + h * A0 + (h * h / 2) * lower
        Gam = np.vstack([(h * h / 2) * B0, h * B0])
    else:  # rk4 with the input held: x+ = sum_j (hA)^j / j! x + h sum_j (hA)^j / (j+1)! Bx u, j <= 4 / 3
        E = h * A0
        E2 = E @ E
        E3 = E2 @ E
        Phi = I + E + E2 / 2 + E3 / 6 + (E3 @ E) / 24
        Gam = h * (I + E / 2 + E2 / 6 + E3 / 24) @ Bx
    if m == 1:
        return Phi + Gam @ K
    S = np.block([[Phi, Gam @ K], [np.zeros((N2, N2)), I]])
    Sm = np.linalg.matrix_power(S, m)
    return Sm[:N2, :N2] + Sm[:N2, N2:]


def _spectral_radius(P: np.ndarray) -> float:
    if not np.all(np.isfinite(P)):
        return math.inf
    return float(np.max(np.abs(np.linalg.eigvals(P))))


def controller_core(controller, dt: float):
    """The controller under its Saturated / Discrete / Sensor wrappers, and m: how many plant steps of
    dt its torque is held (the Discrete wrappers' periods). The linearisation uses the core: a
    saturated or quantised torque has no local stiffness, yet the core's acts once the loop is
    inside the limits (conservative)."""
    c, m = controller, 1
    while isinstance(c, (control.Saturated, control.Discrete, control.Sensor)):
        if isinstance(c, control.Discrete):
            m *= c.steps_per_sample(dt * m)
        c = c.inner
    return c, m


def step_stability(robot, controller, dt: float, method: str, q0, qd0, t0: float = 0.0) -> StepStability | None:
    """Whether `method` ("tutorial", "euler", "rk4") at step dt is stable for the loop of `controller`
    on `robot`, linearised at (q0, qd0): qdd = FD(q, qd, tau) and tau = K [q; qd] + const, with A0,
    B0 = d qdd / d (x, tau) (CasADi's derivatives of the robot's forward dynamics; the Coulomb term,
    bounded by |G| Tc, has no slope there: even the steep slope at rest of its smooth approximation
    (coulomb_eps) makes a chatter of about coulomb_eps in qd, not a divergence) and K = d tau / d x
    (of the controller under its wrappers, its internal state frozen at the start). For a PD law on
    a robot at rest: A = A0 + [0; B0] K = [[0, I], [-M^-1 Kp, -M^-1 (Kd + B G^2)]]. The scheme's
    own linear map over a controller period (_period_map: Euler I + h A; the tutorial's
    I + h A + h^2/2 [A_qdd; 0]; RK4 with the torque held) has spectral radius rho; the loop is
    unstable at dt when rho exceeds what the continuous loop itself does over that period.
    None when the controller cannot be linearised (no CasADi law, a plant that takes no SX)."""
    if method not in FIXED_STEP:
        return None
    ctrl = control.as_controller(controller)
    if ctrl is None:
        return None
    core, m = controller_core(ctrl, dt)
    law = build_or_none(core, control.LoopContext(robot, dt * m, np.array([float(t0)])))
    return None if law is None else law_stability(robot, law, m, dt, method, q0, qd0, t0)


def build_or_none(controller, ctx):
    try:
        return controller.build(ctx)
    except (RuntimeError, NotImplementedError, TypeError, ValueError):
        return None


# (robot) -> {law structure: its linearisation Function}, least recently used first
_LINEARISED: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _linearised(robot, law: control.Law) -> ca.Function:
    """(x, t, z, w, p) -> (tau, d tau/dx, d qdd/dx, d qdd/du) of `law` on the robot's forward
    dynamics at u = tau, built once per law structure (its parameters, state and inputs are inputs)."""
    key = (law.structure, law.nw, law.nz)
    memo = _LINEARISED.setdefault(robot, OrderedDict())
    lin = memo.get(key)
    if lin is not None:
        memo.move_to_end(key)
        return lin
    n = robot.n
    q, qd, u = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("u", n)
    tk, z, w, p = ca.SX.sym("t"), ca.SX.sym("z", law.nz), ca.SX.sym("w", law.nw), ca.SX.sym("p", law.n_params)
    x = ca.vertcat(q, qd)
    tau = law.parametric(tk, q, qd, z, w, p)[0]
    qdd = robot.functions["forward_dynamics"](q, qd, u)
    # the plant's derivatives at the torque the law commands at x (u = tau(x) after differentiating)
    A, B = ca.substitute([ca.jacobian(qdd, x), ca.jacobian(qdd, u)], [u], [tau])
    lin = ca.Function("linearised_loop", [x, tk, z, w, p], [tau, ca.jacobian(tau, x), A, B])
    memo[key] = lin
    while len(memo) > MEMO_SIZE:
        memo.popitem(last=False)
    return lin


def law_stability(robot, law: control.Law, m: int, dt: float, method: str, q0, qd0, t0: float):
    """step_stability for the core controller's `law` (built at t0 for the period dt m)."""
    n = robot.n
    try:
        lin = _linearised(robot, law)
        z0 = np.asarray(law.z0(np.asarray(q0, float), np.asarray(qd0, float)), dtype=float).reshape(-1)
        inputs = (float(t0), z0, law.w[0], law.p)
        x0 = np.concatenate([q0, qd0])
        _, K, Aq, B0 = (np.array(v, dtype=float) for v in lin(x0, *inputs))
    except (RuntimeError, NotImplementedError, TypeError, ValueError):
        return None
    A0 = np.vstack([np.hstack([np.zeros((n, n)), np.eye(n)]), Aq])
    if not (np.all(np.isfinite(A0)) and np.all(np.isfinite(B0)) and np.all(np.isfinite(K))):
        return None
    lam = np.linalg.eigvals(A0 + np.vstack([np.zeros((n, 2 * n)), B0 @ K]))
    fastest = complex(lam[int(np.argmax(np.abs(lam)))])
    alpha = max(0.0, float(np.max(lam.real)))

    def verdict(h: float, mh: int):
        rho = _spectral_radius(_period_map(method, h, mh, A0, B0, K))
        growth = math.exp(min(alpha * h * mh, 700.0))
        return rho, growth, rho <= growth * (1 + _STABILITY_TOL)

    rho, growth, stable = verdict(dt, m)
    if stable:
        return StepStability(method, dt, rho, growth, True, None, fastest, m)
    # halve dt until the loop is stable (a Discrete controller keeps its period: m doubles)
    lo = None
    for k in range(1, 61):
        h, mh = dt / 2 ** k, m * 2 ** k if m > 1 else 1
        if m > 1 and mh > 2 ** 20:
            break
        if verdict(h, mh)[2]:
            lo = h
            break
    if lo is not None and m == 1:  # bisect between the stable lo and the unstable 2 lo
        hi = 2 * lo
        while hi / lo > 1 + 1e-6:
            mid = math.sqrt(lo * hi)
            if verdict(mid, 1)[2]:
                lo = mid
            else:
                hi = mid
    return StepStability(method, dt, rho, growth, False, lo, fastest, m)


def find_blowup(robot, t, X, V, dt: float):
    """The first sample (and a description) where a joint is BLOWUP_FACTOR times its range (at least
    that many rad or m) beyond its limits, or moves at that many ranges a second; None when none."""
    n = robot.n
    span = robot.qlim[:, 1] - robot.qlim[:, 0]
    first = None
    # one row per joint (numpy reduces contiguous rows fast), the peaks first, then only the joints
    # over; fmax / fmin pass over NaN, so a joint blown up before a NaN is still found
    Vt, QDt = np.ascontiguousarray(V.T), np.ascontiguousarray(X[:, n:].T)
    v_peak = np.maximum(np.fmax.reduce(Vt, axis=1), -np.fmin.reduce(Vt, axis=1))
    qd_peak = np.maximum(np.fmax.reduce(QDt, axis=1), -np.fmin.reduce(QDt, axis=1))
    for j, jt in enumerate(robot.spec.joints):
        unit = jt.unit("position")
        scale = BLOWUP_FACTOR * (max(float(span[j]), 1.0) if math.isfinite(span[j]) else 1.0)
        if not (v_peak[j] > scale or qd_peak[j] > scale):
            continue
        for col, what in ((Vt[j], "position"), (QDt[j], "velocity")):
            over = np.flatnonzero(np.abs(col) > scale)
            if over.size and (first is None or over[0] < first[0]):
                k = int(over[0])
                if what == "position":
                    text = (f"joint {j + 1} ({jt.name}) is at {X[k, j]:.4g} {unit}, {abs(V[k, j]):.4g} {unit} beyond "
                            f"its limits [{robot.qlim[j, 0]:.4g}, {robot.qlim[j, 1]:.4g}] (more than "
                            f"{BLOWUP_FACTOR:g} times its range)")
                else:
                    text = (f"joint {j + 1} ({jt.name}) moves at {X[k, n + j]:.4g} {unit}/s (more than "
                            f"{BLOWUP_FACTOR:g} times its range a second)")
                first = (k, text)
    return first
