"""Closed-loop simulation: a controller (scara_sym.control) and the robot's forward dynamics,
stepped as one CasADi graph.

    from scara_sym import control
    from scara_sym.simulate import simulate
    pd = control.PD(Kp=[80, 60, 50, 10], Kd=[15, 10, 8, 2], q_des=[pi / 4, pi / 6, 0.05, 0])
    res = simulate(robot, pd, q0=[0, 0, 0, 0], qd0=[0, 0, 0, 0], t_final=5.0, dt=0.01, method="tutorial")
    res.t, res.q, res.qd, res.qdd, res.tau        # (501,), (501, 4) ...: sample 0 is the initial state
    res.events                                     # [LimitEvent(joint 3 (q3) below 0 m ...)]
    res.final_state                                # (q, qd) at t_final

The plant is x = [q, qd], x' = [qd, FD(q, qd, tau)], FD = robot.functions["forward_dynamics"]
(qdd = M^-1 (tau - C qd - G - F), motor inertia and friction included). The controller is
digital: it is evaluated at the samples t_k = k dt and its torque tau_k is held over
[t_k, t_k+1) (zero-order hold). One step of each method, from x_k = (q, qd), qdd = FD(q, qd, tau_k):

* "tutorial": the tutorial's scheme (its example 7), exactly:
  q+ = q + qd dt + qdd dt^2 / 2,  qd+ = qd + qdd dt;
* "euler": explicit Euler on x: q+ = q + qd dt, qd+ = qd + qdd dt;
* "rk4": the classic fourth-order Runge-Kutta step on x with tau_k held over the step;
* "cvodes" / "idas": SUNDIALS' variable-step, variable-order integrators through
  casadi.integrator over [t_k, t_k + dt] with tau_k held, tolerances rtol / atol (each step
  restarts the integrator at the sample, where the held torque jumps).

The recorded arrays, N = t_final / dt steps, N + 1 samples (5 s at dt = 0.01: 501): t_k = k dt;
q, qd the state at t_k (sample 0: q0, qd0); tau_k the torque commanded at t_k (for k = N, what the
controller would command next); qdd_k = FD(q_k, qd_k, tau_k) (on a hard stop: the acceleration
the stop then cancels).

Speed: for a controller of scara_sym.control (or a casadi.Function law) the step (controller +
plant) is one SX Function, repeated N times by `Function.mapaccum` and evaluated in ONE call
with numpy buffers: no Python per step (5,000 RK4 steps of the SCARA: a few ms in CasADi's
virtual machine, about 1 ms compiled with compiled=True; see scara_sym.bench_sim). The loop is
built once per structure and memoised (loop_functions): the controller's numeric parameters
(gains, limits: control.Law.parametric), its input rows (targets, noise) and the initial state
are inputs of the graph, so a repeated call with new gains reuses the graph (and its compiled
library) and costs about 1.2x the interpreted loop, 1.7-1.8x the compiled one (a shared
2-core machine, the tutorial's PD over 5 s at 1 ms). A plain
Python callable controller(t, q, qd) -> tau is accepted too, through a slower path: a Python
loop that calls it and one plant step (the same CasADi plant Function) per sample, about 10-30 us
a step.

Memory: a run holds its N + 1 samples (the times, the controller's input rows, the results) and
no more: the loop is evaluated in chunks of CHUNK_STEPS steps carrying the state (a single
mapaccum over N steps is an MX graph of about 2.8 kB a step). Before anything of the run's size
is allocated, memory_needed(N, n, nw, nz) estimates the peak (about 300-700 B a sample for the
SCARA) and simulate refuses (InputError) a run that needs more than max_memory (default: half
the physical memory, or 90 % of the memory available now if less), saying how many steps, how
many bytes and what to do.

Stability: the fixed-step schemes hold the torque over each step, so at a step beyond the
closed loop's time scale they grow where the continuous loop decays (rk4 at dt = 1000 s on the
tutorial's PD: q1 = -7e14 rad after one step). step_stability linearises the loop at the start
(A = d[qd; qdd]/dx and d tau/dx of the controller inside its wrappers), takes the scheme's own
linear map over a step (a Discrete controller's period) and, when its spectral radius exceeds
the continuous loop's growth, simulate warns (SimulationWarning) with dt, the largest stable dt
and the fastest eigenvalue. After the run a state BLOWUP_FACTOR (1e6) joint ranges (at least
1e6 rad or m) beyond the limits, or moving 1e6 ranges a second, or not finite, is a
SimulationError naming the first such sample and joint, with that hint.

Joint limits (robot.qlim): "report" (default) lists each excursion outside [lo, hi] as a
LimitEvent (first sample outside, deepest point, return) and warns (JointLimitWarning);
"stop" makes the limits hard stops: after each step a position beyond a limit is put back on
it and the velocity into the stop is zeroed (a perfectly inelastic stop, acting at the step
boundaries; the events then list the contacts); "ignore" checks nothing.
"""
from __future__ import annotations

import math
import os
import sys
import threading
import time
import warnings
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import checks, control
from . import plant as plant_model
from .errors import InputError, ScaraSymError
from .plant import FIXED_STEP
from .guards import (BLOWUP_FACTOR, CHUNK_STEPS, MEMO_SIZE, JointLimitWarning, SimulationError, SimulationWarning, StepStability,
                     build_or_none, check_memory, controller_core, find_blowup, law_stability, memory_budget,
                     memory_needed, step_stability)

__all__ = ["simulate", "SimResult", "LimitEvent", "ClosedLoop", "closed_loop", "plant_step", "SimulationError",
           "JointLimitWarning", "SimulationWarning", "StepStability", "step_stability", "memory_needed",
           "METHODS", "JOINT_LIMITS", "CHUNK_STEPS", "BLOWUP_FACTOR", "plant_dynamics"]

METHODS = ("tutorial", "euler", "rk4", "cvodes", "idas")
JOINT_LIMITS = ("report", "stop", "ignore")
# a run whose samples with this many controller inputs and states (each) fit the memory limit builds
# its controller's inputs at once; a longer one first asks a two-sample build for their width
PROBE_WIDTH = 256


# -------------------------------------------------------------------------------------------------
# results

@dataclass(frozen=True)
class LimitEvent:
    """One excursion of one joint beyond one of its limits.

    joint: 0-based index (name: the robot file's name); side: "lower" or "upper"; limit [rad or m];
    sample, time: the first sample outside; value: the position there; excess: by how much the
    excursion went beyond the limit at its deepest (>= 0), at peak_sample / peak_time where the
    position was peak_value; end_sample / end_time: the first sample back inside (None: still
    outside at the end). stopped: True when a hard stop held the joint (joint_limits="stop"):
    the values are then where the step would have taken the joint, before the stop put it back.
    """

    joint: int
    name: str
    side: str
    limit: float
    sample: int
    time: float
    value: float
    excess: float
    peak_sample: int
    peak_time: float
    peak_value: float
    end_sample: int | None
    end_time: float | None
    unit: str = "rad"
    stopped: bool = False

    def __str__(self):
        u = self.unit
        where = "below its lower" if self.side == "lower" else "above its upper"
        verb = "pushed into the stop" if self.stopped else "went"
        end = "until the end" if self.end_sample is None else \
            f"until t = {self.end_time:.4g} s (sample {self.end_sample})"
        return (f"joint {self.joint + 1} ({self.name}) {verb} {where} limit {self.limit:.4g} {u} at "
                f"t = {self.time:.4g} s (sample {self.sample}, {self.value:.4g} {u}) {end}; deepest "
                f"{self.peak_value:.4g} {u} at t = {self.peak_time:.4g} s, {self.excess:.4g} {u} beyond the limit")


@dataclass
class SimResult:
    """A simulation's samples: t (N+1,) [s]; q, qd, qdd, tau (N+1, n), sample 0 the initial state;
    events: the LimitEvents, in time order; method, dt, joint_limits as asked; controller: its
    description; controller_state (N+1, nz): the controller's internal state at each sample
    (a PID integral, a held torque, ...); path: what evaluated the loop; wall_time [s]: the
    evaluation (graph building excluded) and build_time [s]."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    events: list
    method: str
    dt: float
    joint_limits: str
    controller_state: np.ndarray
    path: str
    wall_time: float
    build_time: float
    robot: object = field(default=None, repr=False)
    #: the controller's description, or a callable that gives it (read through `controller`)
    describe: object = field(default="", repr=False)

    @property
    def controller(self) -> str:
        """The controller's description."""
        if callable(self.describe):
            self.describe = self.describe()
        return self.describe

    @property
    def final_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) at the last sample, t_final."""
        return self.q[-1].copy(), self.qd[-1].copy()

    @property
    def n_samples(self) -> int:
        return self.t.shape[0]

    def energy(self) -> tuple[np.ndarray, np.ndarray]:
        """(kinetic, potential) energy (N+1,) [J] at each sample, from the simulated robot's Functions."""
        return self.robot.kinetic_energy(self.q, self.qd), self.robot.potential_energy(self.q)

    def summary(self) -> str:
        """A few lines for people: method, samples, final state, limit events."""
        q, qd = self.final_state
        lines = [f"{self.method} simulation of {self.controller}: {self.n_samples} samples over "
                 f"{self.t[-1]:g} s (dt = {self.dt:g} s), {self.path}",
                 f"  final q  = {np.array2string(q, precision=6, separator=', ')}",
                 f"  final qd = {np.array2string(qd, precision=6, separator=', ')}"]
        lines += [f"  {e}" for e in self.events] or ["  no joint left its limits"]
        return "\n".join(lines)

    def __repr__(self):
        return (f"<SimResult {self.method}: {self.n_samples} samples, dt = {self.dt:g} s, "
                f"{len(self.events)} limit events>")


# -------------------------------------------------------------------------------------------------
# the graph

def _clamp(q, qd, lo, hi):
    """(q, qd) with q put back within [lo, hi] and the velocity into a stop zeroed; v = q - q_clamped."""
    qc = ca.fmin(ca.fmax(q, lo), hi)
    v = q - qc
    qdc = ca.if_else(v < 0, ca.fmax(qd, 0), ca.if_else(v > 0, ca.fmin(qd, 0), qd))
    return qc, qdc, v


def plant_dynamics(robot, coulomb_eps: float | None = None) -> ca.Function:
    """The plant's forward dynamics (q, qd, tau) -> qdd: the robot's own, or with the Coulomb term
    |G| Tc(sign qd) replaced by its smooth approximation of width coulomb_eps [rad/s or m/s]
    (scara_sym.plant.forward_dynamics), for variable-step integrators that dislike the jump:
    qdd = FD(q, qd, tau + F(qd) - F_smooth(qd))."""
    eps = None if coulomb_eps is None else checks.positive_number(coulomb_eps, "coulomb_eps", "simulate")
    return plant_model.forward_dynamics(robot, eps)


def plant_step(robot, dt: float, method: str = "rk4", joint_limits: str = "report", rtol: float = 1e-8,
               atol: float = 1e-10, integrator_options: dict | None = None,
               coulomb_eps: float | None = None) -> ca.Function:
    """One plant step with the torque held: casadi.Function (x, tau) -> (x_next, qdd, v).

    x = [q; qd] (2n,); qdd = FD(q, qd, tau) at x; v (n,) = q_next - clip(q_next, qlim): how far
    beyond its limits each joint is at the step's end (0 inside; the step's end is clamped
    onto the stop when joint_limits = "stop"). SX for the fixed-step methods, MX around
    casadi.integrator for "cvodes" / "idas"."""
    n = robot.n
    fd = plant_dynamics(robot, coulomb_eps)
    lo, hi = ca.DM(robot.qlim[:, 0]), ca.DM(robot.qlim[:, 1])
    if method in FIXED_STEP:
        x, tau = ca.SX.sym("x", 2 * n), ca.SX.sym("tau", n)
    else:
        x, tau = ca.MX.sym("x", 2 * n), ca.MX.sym("tau", n)
    q, qd = x[:n], x[n:]
    if method in FIXED_STEP:
        xn, qdd = plant_model.step(fd, x, tau, dt, method)
        q_next, qd_next = xn[:n], xn[n:]
    elif method in ("cvodes", "idas"):
        qdd = fd(q, qd, tau)
        xs, us = ca.SX.sym("x", 2 * n), ca.SX.sym("u", n)
        dae = {"x": xs, "u": us, "ode": ca.vertcat(xs[n:], fd(xs[:n], xs[n:], us))}
        opts = {"reltol": float(rtol), "abstol": float(atol)}
        opts.update(integrator_options or {})
        try:
            integ = ca.integrator("plant_" + method, method, dae, 0.0, float(dt), opts)
        except RuntimeError as e:
            first = str(e).strip().splitlines()[0].split(": ", 1)[-1]
            raise InputError(f"simulate: cannot set up the {method} integrator with options {sorted(opts)} "
                             f"({first[:200]})") from None
        xn = integ(x0=x, u=tau)["xf"]
        q_next, qd_next = xn[:n], xn[n:]
    else:
        raise InputError(f"simulate: method must be one of {', '.join(METHODS)}, got {method!r}")
    if joint_limits == "stop":
        q_next, qd_next, v = _clamp(q_next, qd_next, lo, hi)
    else:
        v = q_next - ca.fmin(ca.fmax(q_next, lo), hi)
    return ca.Function("plant", [x, tau], [ca.densify(ca.vertcat(q_next, qd_next)), ca.densify(qdd), ca.densify(v)],
                       ["x", "tau"],
                       ["x_next", "qdd", "v"])


class LoopFunctions:
    """The Functions of one loop structure, shared by every ClosedLoop of that structure (simulate
    memoises them, see loop_functions): `function` (x0 (2n), z0 (nz), t (1, L+1), w (nw, L+1),
    p (np)) -> (x (2n, L+1), tau, qdd, v (n, L+1), z (nz, L+1)) over a chunk of L steps, the law's
    parameters p an input; `tail_function` the same over the last, shorter chunk (None if none);
    `compiled`: their C versions once built ((single, tail), engine), else None."""

    def __init__(self, robot, law: control.Law, plant: ca.Function, dynamics: ca.Function, N: int, method: str):
        self.robot, self.method, self.N = robot, method, N
        self.n, self.nz = robot.n, law.nz
        self.nw = max(law.nw, 1)  # one dummy input row where the controller has none: inputs non-empty
        self.np = max(law.n_params, 1)  # likewise one dummy parameter
        self.L = min(N, CHUNK_STEPS)
        self.function = self._build(law, plant, dynamics, self.L)
        tail = N % self.L
        self.tail_function = self._build(law, plant, dynamics, tail) if tail else None
        self.compiled = None
        self._buffers = {}

    def buffer(self, f: ca.Function):
        """f.buffer() (numpy in and out, no copies), one per evaluator and thread, reused across runs."""
        key = (id(f), threading.get_ident())
        hit = self._buffers.get(key)
        if hit is None or hit[0] is not f:
            hit = self._buffers[key] = (f, *f.buffer())
        return hit[1], hit[2]

    def _build(self, law, plant, dynamics, N: int) -> ca.Function:
        n, nz, nw, npar = self.n, self.nz, self.nw, self.np
        sym = ca.SX if plant.is_a("SXFunction") else ca.MX
        xz, tk, wk, pk = sym.sym("xz", 2 * n + nz), sym.sym("t"), sym.sym("w", nw), sym.sym("p", npar)
        x, z = xz[:2 * n], xz[2 * n:]
        tau, z_next = law.parametric(tk, x[:n], x[n:], z, wk[:law.nw], pk[:law.n_params])
        x_next, qdd, v = plant(x, tau)
        step = ca.Function("step", [xz, tk, wk, pk],
                           [ca.densify(o) for o in (ca.vertcat(x_next, z_next), tau, qdd, v)],
                           ["xz", "t", "w", "p"], ["xz_next", "tau", "qdd", "v"], {"cse": True} if sym is ca.SX else {})
        loop = step.mapaccum("loop", N)
        X0, Z0 = ca.MX.sym("x0", 2 * n), ca.MX.sym("z0", nz)
        T, W, P = ca.MX.sym("t", 1, N + 1), ca.MX.sym("w", nw, N + 1), ca.MX.sym("p", npar)
        XZ, TAU, QDD, V = loop(ca.vertcat(X0, Z0), T[:, :N], W[:, :N], P)  # p: the same every step
        xN, zN = XZ[:2 * n, N - 1], XZ[2 * n:, N - 1]
        tauN, _ = law.parametric(T[:, N], xN[:n], xN[n:], zN, W[:law.nw, N], P[:law.n_params])
        qddN = dynamics(xN[:n], xN[n:], tauN)
        lo, hi = ca.DM(self.robot.qlim[:, 0]), ca.DM(self.robot.qlim[:, 1])
        v0 = X0[:n] - ca.fmin(ca.fmax(X0[:n], lo), hi)
        outs = [ca.horzcat(X0, XZ[:2 * n, :]), ca.horzcat(TAU, tauN), ca.horzcat(QDD, qddN), ca.horzcat(v0, V),
                ca.horzcat(Z0, XZ[2 * n:, :])]
        return ca.Function("closed_loop" if N == self.L else "closed_loop_tail", [X0, Z0, T, W, P],
                           [ca.densify(o) for o in outs], ["x0", "z0", "t", "w", "p"], ["x", "tau", "qdd", "v", "z"])

    def compile(self, strict: bool):
        """((single, tail) compiled Functions, engine label), built once through scara_sym.compiled's
        backend (its compiler, cache and fallback policy), or None (non-strict: not available)."""
        if self.compiled is not None:
            return self.compiled
        from . import compiled as cmod

        backend = cmod.select_backend("compiled" if strict else "auto")
        if backend.kind != "compiled":
            return None
        built = [backend.build(f, batched=False) if f is not None else (None, [])
                 for f in (self.function, self.tail_function)]
        if any(b is None for b in built):
            return None
        self.compiled = ((built[0][0], built[1][0]), f"casadi mapaccum, compiled ({backend.compiler.label})")
        return self.compiled


# (robot) -> {structure key: LoopFunctions}, least recently used first; at most MEMO_SIZE per robot
_MEMO: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
# (MEMO_SIZE, from guards: loop structures kept per robot, each a few hundred kB of graph and its
# compiled library when used)


def loop_functions(robot, law: control.Law, dt: float, N: int, method: str = "rk4", joint_limits: str = "report",
                   rtol: float = 1e-8, atol: float = 1e-10, integrator_options: dict | None = None,
                   coulomb_eps: float | None = None) -> LoopFunctions:
    """The LoopFunctions of `law` on `robot` for N steps of dt, built once per structure and memoised:
    the key is the law's parametric graph (so new gains, targets, noise samples or initial states
    reuse it), the method, dt, N (and CHUNK_STEPS), the joint-limit handling and the integrator's
    settings."""
    key = (law.structure, law.nw, law.nz, float(dt), int(N), CHUNK_STEPS, method, joint_limits,
           float(rtol), float(atol), repr(sorted((integrator_options or {}).items())),
           None if coulomb_eps is None else float(coulomb_eps))
    memo = _MEMO.setdefault(robot, OrderedDict())
    fns = memo.get(key)
    if fns is not None:
        memo.move_to_end(key)
        return fns
    plant = plant_step(robot, dt, method, joint_limits, rtol, atol, integrator_options, coulomb_eps)
    fns = LoopFunctions(robot, law, plant, plant_dynamics(robot, coulomb_eps), int(N), method)
    memo[key] = fns
    while len(memo) > MEMO_SIZE:
        memo.popitem(last=False)
    return fns


class ClosedLoop:
    """The closed loop of one controller and one plant over N steps: the (memoised) LoopFunctions of
    its structure with this controller's inputs (its parameters p, its input rows w, the times t).
    `function` is one CasADi Function (x0 (2n), z0 (nz), t (1, L+1), w (nw, L+1)) -> (x (2n, L+1),
    tau (n, L+1), qdd (n, L+1), v (n, L+1), z (nz, L+1)) over a chunk of L = min(N, CHUNK_STEPS)
    steps, the parameters fixed at p: the step Function mapaccum'd over L steps plus the
    controller's evaluation at the chunk's last sample. A run of N <= CHUNK_STEPS steps is one call
    of it; a longer one evaluates it chunk after chunk, carrying the state (x, z) from each chunk's
    last sample to the next chunk's first (a last, shorter chunk has its own Function), straight
    into the result arrays: the same samples as one N-step call, bit for bit, at a memory cost that
    does not grow with N beyond the arrays themselves (CasADi's mapaccum is an MX graph of about
    2.8 kB a step: one call over 1e6 steps took 5.4 GB and 40 s to build). Build it with
    `closed_loop`; `run(q0, qd0)` evaluates it through numpy buffers; `compile()` swaps in C code
    (fixed-step methods)."""

    def __init__(self, robot, law: control.Law, plant: ca.Function | None, t: np.ndarray, method: str,
                 joint_limits: str, description: str, dynamics: ca.Function | None = None,
                 functions: LoopFunctions | None = None):
        self.robot, self.law, self.plant, self.t = robot, law, plant, t
        self.method, self.joint_limits, self._description = method, joint_limits, description
        self.n, self.N = robot.n, t.shape[0] - 1
        self.nz = law.nz
        if functions is None:
            dynamics = robot.functions["forward_dynamics"] if dynamics is None else dynamics
            functions = LoopFunctions(robot, law, plant, dynamics, self.N, method)
        self.functions = functions
        self.L = functions.L
        self.w = law.w if law.nw > 0 else np.zeros((t.shape[0], 1))
        self.p = law.p if law.n_params > 0 else np.zeros(1)
        self.engine = "casadi mapaccum, interpreted (SX virtual machine)"
        self._evaluate, self._evaluate_tail = functions.function, functions.tail_function
        self._fixed = {}

    def _with_p(self, f: ca.Function | None) -> ca.Function | None:
        if f is None:
            return None
        if f.name() not in self._fixed:
            args = [ca.MX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(4)]
            self._fixed[f.name()] = ca.Function(f.name(), args, f(*args, ca.DM(self.p)), f.name_in()[:4],
                                                f.name_out())
        return self._fixed[f.name()]

    @property
    def function(self) -> ca.Function:
        """(x0, z0, t, w) -> (x, tau, qdd, v, z) over a chunk, the controller's parameters fixed."""
        return self._with_p(self.functions.function)

    @property
    def tail_function(self) -> ca.Function | None:
        return self._with_p(self.functions.tail_function)

    @property
    def description(self) -> str:
        """The controller, for people: as given, else the law's own description."""
        return self._description or self.law.description

    @property
    def chunks(self) -> int:
        """How many calls a run takes: ceil(N / L)."""
        return -(-self.N // self.L)

    def compile(self, strict: bool = True) -> bool:
        """Evaluate through C code of the loop's Functions (scara_sym.compiled's backend: its compiler,
        cache and fallback policy; built once per loop structure, about 0.2-1 s each, then loaded).
        Fixed-step methods only (SUNDIALS is not code-generated). True when compiled; strict=False
        returns False instead of raising CompileError (after the backend's warning, if any)."""
        from . import compiled as cmod

        if self.method not in FIXED_STEP:
            if strict:
                raise cmod.CompileError(f"simulate: the {self.method} loop cannot be compiled (the SUNDIALS "
                                        f"integrators are not code-generated); use a fixed-step method")
            return False
        done = self.functions.compile(strict)
        if done is None:
            return False
        (self._evaluate, self._evaluate_tail), self.engine = done
        return True

    def run(self, q0, qd0, z0=None):
        """Evaluate the loop from (q0, qd0): (x (N+1, 2n), tau, qdd, v (N+1, n), z (N+1, nz))."""
        n, N, L = self.n, self.N, self.L
        x0 = np.concatenate([checks.state_vector(q0, n, "q0", "ClosedLoop.run"),
                             checks.state_vector(qd0, n, "qd0", "ClosedLoop.run")])
        z0 = np.asarray(self.law.z0(x0[:n], x0[n:]) if z0 is None else z0, dtype=float).reshape(-1)
        if z0.shape != (self.nz,):
            raise InputError(f"simulate: the controller's start state must have {self.nz} entries, got {z0.shape}")
        # CasADi is column-major: its (r, N+1) matrices are numpy's (N+1, r) arrays in C order, and
        # a chunk's samples [s, s + L] are the contiguous rows s..s+L of each array
        t_all = np.ascontiguousarray(self.t, dtype=float)
        w_all = np.ascontiguousarray(self.w, dtype=float)
        p = np.ascontiguousarray(self.p, dtype=float)
        outs = [np.empty((N + 1, r)) for r in (2 * n, n, n, n, self.nz)]
        X, V, Z = outs[0], outs[3], outs[4]
        x_in, z_in = x0.copy(), z0.copy()
        for s in range(0, N, L):
            steps = min(L, N - s)
            f = self._evaluate if steps == L else self._evaluate_tail
            buf, trig = self.functions.buffer(f)
            ins = [x_in, z_in, t_all[s:s + steps + 1], w_all[s:s + steps + 1], p]
            for i, a in enumerate(ins):
                buf.set_arg(i, memoryview(a.reshape(-1)))
            for j, o in enumerate(outs):
                buf.set_res(j, memoryview(o[s:s + steps + 1].reshape(-1)))
            # the chunk's first sample is the previous chunk's last: its own v (the excursion the step
            # made, before a hard stop put the joint back) is the one to keep, not the v of the clamped state
            v_keep = V[s].copy()
            try:
                trig()
            except RuntimeError as e:
                where = "" if N == steps else \
                    f" in the steps {s} to {s + steps} (t = {t_all[s]:g} to {t_all[s + steps]:g} s)"
                raise SimulationError(f"simulate: the {self.method} integration failed{where} "
                                      f"({str(e).strip().splitlines()[-1][:300]}); try a smaller dt, looser "
                                      f"tolerances or a larger max_num_steps in integrator_options") from None
            if s > 0:
                V[s] = v_keep
            x_in, z_in = X[s + steps].copy(), Z[s + steps].copy()
        return tuple(outs)


def closed_loop(robot, controller, dt: float, steps: int, method: str = "rk4", joint_limits: str = "report",
                rtol: float = 1e-8, atol: float = 1e-10, integrator_options: dict | None = None,
                coulomb_eps: float | None = None) -> ClosedLoop:
    """The ClosedLoop Function of `controller` (a scara_sym.control controller or a casadi.Function
    law) on `robot` for `steps` steps of dt (see the module docstring)."""
    ctrl = control.as_controller(controller)
    if ctrl is None:
        raise InputError(f"closed_loop: {controller!r} is not a CasADi-expressible controller; simulate() "
                         f"runs plain Python callables through its slower loop")
    t = np.arange(steps + 1) * float(dt)
    law = ctrl.build(control.LoopContext(robot, float(dt), t))
    if law.w.shape[0] != t.shape[0]:
        raise InputError(f"closed_loop: {ctrl!r} produced {law.w.shape[0]} input rows for {t.shape[0]} samples")
    fns = loop_functions(robot, law, dt, steps, method, joint_limits, rtol, atol, integrator_options, coulomb_eps)
    return ClosedLoop(robot, law, None, t, method, joint_limits, "" if law.description else repr(ctrl), functions=fns)


# -------------------------------------------------------------------------------------------------
# the public call



def steps_of(t_final: float, dt: float) -> int:
    """N = t_final / dt, which must be a whole number >= 1 (else InputError)."""
    ratio = t_final / dt
    N = round(ratio)
    if N < 1 or abs(ratio - N) > 1e-9 * max(1.0, ratio):
        raise InputError(f"simulate: t_final = {t_final:g} s must be a whole number of steps dt = {dt:g} s "
                         f"(t_final / dt = {ratio:.9g})")
    return int(N)




def _python_loop(robot, controller, plant: ca.Function, t: np.ndarray, q0, qd0):
    """The slow path: controller(t, q, qd) -> tau in Python, one plant Function call per step."""
    n, N = robot.n, t.shape[0] - 1
    X = np.empty((N + 1, 2 * n))
    TAU, QDD, V = np.empty((N + 1, n)), np.empty((N + 1, n)), np.zeros((N + 1, n))
    X[0, :n], X[0, n:] = q0, qd0
    V[0] = q0 - np.clip(q0, robot.qlim[:, 0], robot.qlim[:, 1])
    buf, trig = plant.buffer()
    x_in, tau_in = np.empty(2 * n), np.empty(n)
    x_out, qdd_out, v_out = np.empty(2 * n), np.empty(n), np.empty(n)
    for i, a in enumerate((x_in, tau_in)):
        buf.set_arg(i, memoryview(a))
    for j, a in enumerate((x_out, qdd_out, v_out)):
        buf.set_res(j, memoryview(a))
    for k in range(N + 1):
        x = X[k]
        try:
            tau = np.asarray(controller(float(t[k]), x[:n].copy(), x[n:].copy()), dtype=float).reshape(-1)
        except ScaraSymError:
            raise
        except Exception as e:
            raise SimulationError(f"simulate: the controller failed at sample {k} (t = {t[k]:g} s): "
                                  f"{e.__class__.__name__}: {e}") from e
        if tau.shape != (n,) or not np.all(np.isfinite(tau)):
            raise SimulationError(f"simulate: the controller returned {tau!r} at sample {k} (t = {t[k]:g} s); "
                                  f"expected {n} finite torques")
        TAU[k] = tau
        x_in[:], tau_in[:] = x, tau
        try:
            trig()
        except RuntimeError as e:
            raise SimulationError(f"simulate: the integration failed at sample {k} (t = {t[k]:g} s) "
                                  f"({str(e).strip().splitlines()[-1][:300]})") from None
        QDD[k] = qdd_out
        if k < N:
            X[k + 1], V[k + 1] = x_out, v_out
    return X, TAU, QDD, V, np.zeros((N + 1, 0))


_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def _caller_level() -> int:
    """The warnings stacklevel of the first frame outside scara_sym (Robot.simulate, demo helpers...)."""
    frame, level = sys._getframe(1), 1
    while frame is not None and os.path.dirname(os.path.abspath(frame.f_code.co_filename)) == _PACKAGE:
        frame, level = frame.f_back, level + 1
    return level


def _events(robot, t, q, v, stopped: bool) -> list[LimitEvent]:
    """The excursions beyond the limits in v (N+1, n), per joint and side, in time order."""
    events = []
    vt = np.ascontiguousarray(v.T)  # one row per joint; the joints and sides that went outside only
    lowest, highest = np.fmin.reduce(vt, axis=1), np.fmax.reduce(vt, axis=1)
    for j, jt in enumerate(robot.spec.joints):
        unit = jt.unit("position")
        for side, sign, limit in (("lower", -1.0, robot.qlim[j, 0]), ("upper", 1.0, robot.qlim[j, 1])):
            if not (-lowest[j] if sign < 0 else highest[j]) > 0:
                continue
            vj = vt[j]
            outside = (vj < 0) if sign < 0 else (vj > 0)
            # the excursions [s, e): where `outside` switches on and off (diff of the 0/1 bytes)
            edges = np.diff(outside.view(np.int8))
            starts, ends = np.flatnonzero(edges == 1) + 1, np.flatnonzero(edges == -1) + 1
            if outside[0]:
                starts = np.concatenate([[0], starts])
            if outside[-1]:
                ends = np.concatenate([ends, [len(vj)]])
            for s, e in zip(starts.tolist(), ends.tolist()):
                p = s + int(np.argmin(vj[s:e]) if sign < 0 else np.argmax(vj[s:e]))  # the deepest sample
                events.append(LimitEvent(
                    joint=j, name=jt.name, side=side, limit=float(limit), sample=int(s), time=float(t[s]),
                    value=float(limit + vj[s]), excess=float(sign * vj[p]), peak_sample=int(p),
                    peak_time=float(t[p]), peak_value=float(limit + vj[p]),
                    end_sample=None if e >= len(t) else int(e), end_time=None if e >= len(t) else float(t[e]),
                    unit=unit, stopped=stopped))
    events.sort(key=lambda ev: (ev.sample, ev.joint))
    return events


#: how long [s] the default memory budget (half the physical memory, or 90 % of what is available)
#: is reused: reading the memory available (/proc/meminfo) costs 0.05-1 ms, as much as a short run
#: itself, and a gain sweep calls simulate thousands of times a second
BUDGET_TTL = 1.0
_BUDGET: list = [-math.inf, None]  # (when it was read, the budget)


def _memory_budget(max_memory) -> tuple[float, str]:
    """guards.memory_budget, the default one read at most every BUDGET_TTL seconds."""
    if max_memory is not None:
        return memory_budget(max_memory)
    now = time.monotonic()
    when, budget = _BUDGET
    if budget is None or not 0 <= now - when < BUDGET_TTL:
        budget = memory_budget(None)
        _BUDGET[:] = [now, budget]
    return budget


def simulate(robot, controller, q0, qd0, t_final: float, dt: float, method: str = "rk4", rtol: float = 1e-8,
             atol: float = 1e-10, joint_limits: str = "report", compiled: bool | str = False,
             integrator_options: dict | None = None, coulomb_eps: float | None = None,
             max_memory: float | None = None) -> SimResult:
    """Simulate `robot` under `controller` from (q0, qd0) for t_final seconds at step dt.

    controller: a scara_sym.control controller (PD, PDGravity, ComputedTorque, PID, Saturated,
    Discrete, Sensor, ...), a casadi.Function (t, q, qd) -> tau, None (zero torque), or a
    Python callable (t, q, qd) -> tau (numpy; the slow Python-loop path).
    method: "tutorial", "euler", "rk4" (fixed step; torque held over each step), "cvodes",
    "idas" (variable step within each dt, tolerances rtol, atol; integrator_options passed on,
    e.g. {"max_num_steps": 10000}). joint_limits: "report", "stop", "ignore" (module docstring).
    compiled: False (CasADi's virtual machine), True (C code via scara_sym.compiled; raises
    CompileError without a compiler or for cvodes / idas), "auto" (compiled when possible).
    t_final must be a whole number N of steps: the result has N + 1 samples, sample 0 = (q0, qd0).
    coulomb_eps: None (the exact Coulomb friction) or the width [rad/s, m/s] of its smooth
    approximation in the plant (see plant_dynamics), for "cvodes" / "idas" on robots with Tc.

    max_memory: the most [bytes] the run may hold (memory_needed estimates it before anything is
    allocated); None: half the physical memory, or 90 % of the memory available now if less (read
    at most once every BUDGET_TTL = 1 s).

    Returns a SimResult. Raises InputError for bad arguments and for a run whose samples would need
    more than max_memory (before allocating them). Warns (SimulationWarning) when a fixed-step
    method's dt is beyond its stability limit for the closed loop linearised at the start
    (step_stability: the dt, the limit, the fastest eigenvalue), and (JointLimitWarning) when a
    joint leaves its limits; raises SimulationError when the state diverges (becomes non-finite,
    or goes BLOWUP_FACTOR times a joint's range beyond its limits, or moves that many ranges a
    second: names the sample and the joint) or the integrator fails.
    """
    n = robot.n
    q0 = checks.state_vector(q0, n, "q0", "simulate")
    qd0 = checks.state_vector(qd0, n, "qd0", "simulate")
    t_final = checks.positive_number(t_final, "t_final", "simulate", "a duration [s]")
    dt = checks.positive_number(dt, "dt", "simulate", "a time step [s]")
    if method not in METHODS:
        raise InputError(f"simulate: method must be one of {', '.join(METHODS)}, got {method!r}")
    if joint_limits not in JOINT_LIMITS:
        raise InputError(f"simulate: joint_limits must be one of {', '.join(JOINT_LIMITS)}, got {joint_limits!r}")
    if compiled not in (True, False, "auto"):
        raise InputError(f"simulate: compiled must be True, False or 'auto', got {compiled!r}")
    if method in ("cvodes", "idas"):
        rtol, atol = checks.positive_number(rtol, "rtol", "simulate"), checks.positive_number(atol, "atol", "simulate")
    N = steps_of(t_final, dt)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    if joint_limits == "stop":
        bad = np.flatnonzero((q0 < lo) | (q0 > hi))
        if bad.size:
            j = int(bad[0])
            raise InputError(f"simulate: joint_limits='stop' but q0 of joint {j + 1} ({robot.spec.joints[j].name}) "
                             f"= {q0[j]:g} lies outside its limits [{lo[j]:g}, {hi[j]:g}]")

    t0 = time.perf_counter()
    ctrl = control.as_controller(controller)
    # the memory the run needs, before anything of its size is allocated (the controller's input
    # rows included: when the run is long enough for them to matter, a two-sample build tells their width)
    budget = _memory_budget(max_memory)
    if ctrl is None:
        check_memory(N, n, 0, 0, t_final, dt, budget)
    stability = None
    if ctrl is not None:
        if memory_needed(N, n, PROBE_WIDTH, PROBE_WIDTH) > budget[0]:
            probe = ctrl.build(control.LoopContext(robot, dt, np.array([0.0, dt])))
            check_memory(N, n, probe.nw, probe.nz, t_final, dt, budget)
        t = np.arange(N + 1) * dt
        law = ctrl.build(control.LoopContext(robot, dt, t))
        if law.w.shape[0] != t.shape[0]:
            raise InputError(f"simulate: {ctrl!r} produced {law.w.shape[0]} input rows for {t.shape[0]} samples")
        check_memory(N, n, law.nw, law.nz, t_final, dt, budget)
        # the loop's Functions are memoised by structure: new gains, targets or initial states reuse them
        fns = loop_functions(robot, law, dt, N, method, joint_limits, rtol, atol, integrator_options, coulomb_eps)
        loop = ClosedLoop(robot, law, None, t, method, joint_limits, "", functions=fns)
        if method in FIXED_STEP:
            core, m = controller_core(ctrl, dt)
            # the law itself is the core's at t0 = 0 when no wrapper changes its period or inputs
            core_law = law if core is ctrl else build_or_none(core, control.LoopContext(robot, dt * m, t[:1]))
            stability = None if core_law is None else law_stability(robot, core_law, m, dt, method, q0, qd0, 0.0)
        if stability is not None and not stability.stable:
            warnings.warn(f"simulate: {stability.describe()}", SimulationWarning, stacklevel=_caller_level())
        if compiled:
            loop.compile(strict=compiled is True)
        build_time = time.perf_counter() - t0
        t1 = time.perf_counter()
        X, TAU, QDD, V, Z = loop.run(q0, qd0)
        wall = time.perf_counter() - t1
        t, path, description = loop.t, loop.engine, lambda: loop.description or repr(ctrl)
    elif callable(controller):
        if compiled is True:
            raise InputError("simulate: compiled=True needs a CasADi-expressible controller, not a Python callable")
        t = np.arange(N + 1) * dt
        plant = plant_step(robot, dt, method, joint_limits, rtol, atol, integrator_options, coulomb_eps)
        build_time = time.perf_counter() - t0
        t1 = time.perf_counter()
        X, TAU, QDD, V, Z = _python_loop(robot, controller, plant, t, q0, qd0)
        wall = time.perf_counter() - t1
        path = "python loop (a controller call and a plant step per sample)"
        description = getattr(controller, "__name__", None) or repr(controller)
    else:
        raise InputError(f"simulate: controller must be a scara_sym.control controller, a casadi.Function, "
                         f"None or a callable (t, q, qd) -> tau; got {controller!r}")

    k_nan = None
    if not math.isfinite(float(X.sum() + TAU.sum() + QDD.sum())):  # one reduction: NaN or inf if any entry is
        finite = np.isfinite(X).all(axis=1) & np.isfinite(TAU).all(axis=1) & np.isfinite(QDD).all(axis=1)
        k_nan = None if finite.all() else int(np.flatnonzero(~finite)[0])  # (or the sum overflowed)
        del finite
    blown = find_blowup(robot, t, X, V, dt)
    if k_nan is not None or blown is not None:
        hint = (f"; {stability.describe()}" if stability is not None and not stability.stable else
                f"; reduce dt (now {dt:g} s)" + ("" if method in ("cvodes", "idas") else " or use method 'cvodes'"))
        if blown is not None and (k_nan is None or blown[0] <= k_nan):
            k, what = blown
            raise SimulationError(f"simulate: the {method} simulation diverged: from sample {k} (t = {t[k]:g} s) on, "
                                  f"{what}{hint}")
        raise SimulationError(f"simulate: the {method} simulation diverged: the state or torque is not finite from "
                              f"sample {k_nan} (t = {t[k_nan]:g} s) on{hint}")
    q, qd = X[:, :n], X[:, n:]
    events = [] if joint_limits == "ignore" else _events(robot, t, q, V, stopped=joint_limits == "stop")
    if events:
        shown = "; ".join(str(e) for e in events[:3]) + (f"; and {len(events) - 3} more" if len(events) > 3 else "")
        what = "hit the hard stops" if joint_limits == "stop" else "left the joint limits"
        warnings.warn(f"simulate: the motion {what}: {shown}", JointLimitWarning, stacklevel=_caller_level())
    return SimResult(t=t, q=q, qd=qd, qdd=QDD, tau=TAU, events=events, method=method, dt=dt,
                     joint_limits=joint_limits, controller_state=Z, path=path, wall_time=wall,
                     build_time=build_time, robot=robot, describe=description)
