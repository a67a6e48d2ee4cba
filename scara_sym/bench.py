"""How fast scara-sym's closed-form functions are, next to Pinocchio and roboticstoolbox-python.

    scara-sym bench                    # the default robot: prints the table (30-60 s on a quiet 2-core machine, up to 2-3x that under load)
    scara-sym bench --robot my.toml    # another robot file (or a generated folder)
    scara-sym bench --quick            # a fast, rougher run
    scara-sym bench --json out.json    # also save the results (and the table) as JSON
    scara-sym bench --png out.png      # also save a chart of the times and the ratios
    python -m scara_sym.bench          # the same without the command-line entry point

One run measures, for one robot:

* one call of fk, jacobian, mass_matrix, inverse_dynamics, forward_dynamics and ik through the
  public `Robot` methods (numpy in, numpy out), through the raw CasADi path
  (`robot.functions[name](numpy args)`, the ordinary casadi call, which returns a `casadi.DM`),
  and through the peers' Python calls for the same quantity;
* a batch of 10,000 points of each: scara-sym's one call with (N, n) arrays (N poses for ik),
  the raw CasADi path `functions[name].map(N, "serial")` on (n, N) arrays, and the peers'
  batch calls where they have one, else a Python loop of their single calls;
* 5 s of closed-loop PD at 1 ms (5,000 RK4 steps, scara_sym.bench_sim): the compiled CasADi loop
  against an RK4 loop in Python around Pinocchio's aba and around roboticstoolbox's accel
  (on the default robot only: bench_sim's regulator is written for it).

The peers are optional; each column is filled when its package is installed:

* Pinocchio (`pip install pin`, or `pip install 'scara-sym[bench]'`): its model is built here
  from `robot.spec` with the project's conventions (D-H rows -> JointModelRZ / JointModelPZ
  placements, link inertia about the centre of mass in the link frame, armature G^2 Jm,
  gravity). scara-sym's torques include motor friction F(qd) = B G^2 qd + |G| Tc(sign qd),
  Pinocchio's do not, so the Pinocchio side adds it to `rnea` (and subtracts it before `aba`)
  in numpy, as a user would. Pinocchio has no inverse kinematics: its ik cells stay empty.
* roboticstoolbox-python (`pip install roboticstoolbox-python`, "rtb-python" in the table): the
  robot is built as a DHRobot of RevoluteMDH / PrismaticMDH links (RevoluteDH / PrismaticDH for
  a standard-D-H robot file) with m, r, I ([Ixx Iyy Izz Ixy Iyz Ixz], the robot file's order),
  Jm, G, B, Tc, qlim, base, tool and gravity (rtb's `gravity` is, like the robot file's, the
  acceleration of gravity: [0, 0, -9.81] points down). Its rne includes the motor inertia
  G^2 Jm and the friction, so it is compared as it is. Each rtb cell times rtb's fastest call
  for the quantity: fk, the Jacobian and the numerical IK through the C/C++ ETS of the robot
  (`robot.ets()`, built once), the dynamics through the DHRobot's C rne; the DHRobot's own
  fkine, jacob0, ik_LM and ikine_LM are timed too and printed under the table.
  IK: rtb's Levenberg-Marquardt from the middle of the joint limits with the SCARA mask
  [1 1 1 0 0 1] and tol = 1e-18 (rtb's E = e^T W e / 2; |e| below about 1.4e-9, since its
  default tol = 1e-6 leaves |e| about 1e-3, a millimetre, not comparable with a closed form);
  scara-sym's own numerical solver robot.ik_numeric from the same start is timed as a reference.
  (rtb 1.5.0's DHRobot.ik_LM multiplies the target by the inverse tool although the DHRobot's
  ETS already ends with the tool: for a robot file with a tool transform its solutions miss the
  target; the check below catches it and the table's footnote says so. ets.ik_LM is unaffected.)

Before timing, every side is checked to compute the same numbers (IK: the pose of each
solution, since numerical and closed-form IK may land on different elbow branches).

Timing is timeit's: each measurement is the best (minimum) over several repeats of the mean
time per call (or per point) of a loop long enough to be timed reliably (a callable whose one
loop takes long gets fewer repeats, at least three). Times are noisy on shared machines; the
ratios (peer time / scara-sym time; > 1: scara-sym is faster) are what to read. `measure()`
returns the results as a dict; `format_table()` prints them; `save_chart()` draws them.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import sys
import time
import timeit
from pathlib import Path

import numpy as np

__all__ = ["measure", "format_table", "format_ratio", "best_times", "save_chart", "PinocchioSide", "RtbSide",
           "rtb_loop", "main", "SINGLE", "BATCH", "MACHINE_NOTE"]

#: the quantities timed one call at a time, and in batches (the first three batch rows are the
#: README's earlier table, kept in their order)
SINGLE = ("fk", "jacobian", "mass_matrix", "inverse_dynamics", "forward_dynamics", "ik")
BATCH = ("inverse_dynamics", "forward_dynamics", "fk", "jacobian", "mass_matrix", "ik")
#: the closed-loop simulation row
SIM = "closed_loop"

MACHINE_NOTE = "Times are noisy on shared machines; the ratios are what to read."

#: (repeats, seconds per repeat at least, batch points, seconds of repeats per callable at most)
#: of a full and of a --quick run; ik_poses: the poses one "single" IK measurement averages over
FULL = {"repeat": 15, "target_s": 0.02, "points": 10_000, "budget_s": 1.5, "ik_poses": 20, "sim_repeat": 20,
        "sim_peer_repeat": 2}
QUICK = {"repeat": 3, "target_s": 0.002, "points": 500, "budget_s": 0.3, "ik_poses": 10, "sim_repeat": 5,
         "sim_peer_repeat": 1}

#: rtb's IK stopping tolerance on its E = e^T W e / 2 (see the module docstring)
RTB_IK_TOL = 1e-18
#: the largest difference between two sides that still counts as the same numbers
AGREE_TOL = 1e-7

# what each Pinocchio row times (printed under the table and saved in the JSON)
PIN_CALLS = {
    "fk": "forwardKinematics + updateFramePlacement(tool) + .homogeneous",
    "jacobian": "computeFrameJacobian(tool, LOCAL_WORLD_ALIGNED)",
    "mass_matrix": "crba",
    "inverse_dynamics": "rnea + friction in numpy",
    "forward_dynamics": "aba(tau - friction in numpy)",
    "ik": "none: Pinocchio has no inverse kinematics (its examples write a Jacobian loop in Python)",
    SIM: "RK4 loop in Python around aba (scara_sym.bench_sim.pinocchio_loop)",
}
# the bare Pinocchio algorithm behind a row, timed too where numpy work is added to it
PIN_CORE = {"inverse_dynamics": "rnea", "forward_dynamics": "aba"}

# what each roboticstoolbox-python cell times
RTB_CALLS = {
    "fk": "ets.eval(q), C (ets = robot.ets(), built once)",
    "jacobian": "ets.jacob0(q), C",
    "mass_matrix": "inertia(q) (C rne with unit accelerations)",
    "inverse_dynamics": "rne(q, qd, qdd), C (motor inertia G^2 Jm and friction included)",
    "forward_dynamics": "accel(q, qd, tau)",
    "ik": f"ets.ik_LM(T, q0, mask, tol={RTB_IK_TOL:g}), C++ Levenberg-Marquardt",
    SIM: "RK4 loop in Python around accel (scara_sym.bench.rtb_loop)",
}
RTB_BATCH_CALLS = {
    "fk": "ets.eval(Q), one call",
    "jacobian": "Python loop of ets.jacob0",
    "mass_matrix": "inertia(Q), its loop over the rows",
    "inverse_dynamics": "rne(Q, QD, QDD), one C call over the rows",
    "forward_dynamics": "accel(Q, QD, TAU), its loop over the rows",
    "ik": "Python loop of ets.ik_LM",
}
# the DHRobot's own calls for a quantity, timed too (single calls), printed under the table
RTB_OTHER_CALLS = {
    "fk": ("DHRobot.fkine(q).A",),
    "jacobian": ("DHRobot.jacob0(q)",),
    "ik": ("DHRobot.ik_LM(T, ...) (builds the ETS on each call)", "DHRobot.ikine_LM(T, ...) (Python)"),
}


# -------------------------------------------------------------------------------------------------
# timing

def _calibrate(timer: timeit.Timer, target_s: float) -> int:
    """Calls per loop so that one loop takes about `target_s` (from the fastest of three short
    trial loops, so that one hiccup does not shorten the loops; one call when a single call
    already takes `target_s`)."""
    number, trial = 1, max(target_s / 10.0, 1e-4)
    while (t := timer.timeit(number)) < trial:
        number *= 2 if t * 20 > trial else 10
    if number == 1 and t >= target_s:
        return 1
    per_call = min([t / number] + [timer.timeit(number) / number for _ in range(2)])
    return max(1, math.ceil(target_s / per_call))


def best_times(fns: dict, repeat: int, target_s: float, budget_s: float | None = None) -> dict:
    """name -> (seconds per call, calls per loop) for zero-argument callables, timeit-style: the
    best (min) over `repeat` repeats of the mean time per call over a loop of about `target_s`.
    The repeats of the callables are interleaved (round-robin), so that a slow spell of a shared
    machine hits them all alike and their ratios stay meaningful. budget_s: a callable whose
    `repeat` loops would take longer than this gets fewer repeats (at least three)."""
    timers, numbers, reps, best = {}, {}, {}, {}
    for name, fn in fns.items():
        fn()  # warm up (first-call caches)
        timers[name] = timeit.Timer(fn)
        numbers[name] = _calibrate(timers[name], target_s)
        best[name] = math.inf
        reps[name] = repeat
    for r in range(repeat):
        for name, timer in timers.items():
            if r >= reps[name]:
                continue
            t = timer.timeit(numbers[name])
            best[name] = min(best[name], t / numbers[name])
            if r == 0 and budget_s is not None and t * repeat > budget_s:
                reps[name] = max(min(3, repeat), min(repeat, int(budget_s / t)))
    return {name: (best[name], numbers[name]) for name in fns}


# -------------------------------------------------------------------------------------------------
# the Pinocchio side

def _import_pinocchio():
    """(module, None) or (None, why it is missing)."""
    try:
        import pinocchio as pin
    except ImportError as e:  # optional dependency
        return None, f"{e.__class__.__name__}: {e}"
    return pin, None


class PinocchioSide:
    """A Pinocchio model of `spec` (the conventions of docs/conventions.md) and the calls the
    benchmark times. Built here, not taken from the tests, so the installed package can run it;
    tests/test_bench.py checks it against tests/pinocchio_ref.py."""

    def __init__(self, spec, pin):
        self.pin = pin
        self.n = spec.n

        def se3(T):
            T = np.asarray(T, dtype=float)
            return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())

        def rot(axis, angle):
            return pin.SE3(pin.utils.rotate(axis, float(angle)), np.zeros(3))

        def trans(axis, dist):
            v = np.zeros(3)
            v["xyz".index(axis)] = float(dist)
            return pin.SE3(np.eye(3), v)

        model = pin.Model()
        model.name = spec.name
        model.gravity = pin.Motion(np.asarray(spec.gravity, dtype=float), np.zeros(3))
        parent, parent_post = 0, se3(spec.base)  # frame i-1 in the parent joint's frame
        for i, jt in enumerate(spec.joints, start=1):
            if jt.type == "revolute":
                theta_c, d_c, jmodel = jt.offset, jt.d, pin.JointModelRZ()
            elif jt.type == "prismatic":
                theta_c, d_c, jmodel = jt.theta, jt.offset, pin.JointModelPZ()
            else:
                raise ValueError(f"{spec.name}: joint {i}: unknown joint type {jt.type!r}")
            # T_{i-1,i} = pre * J(q_i) * post, J = Rz(q) or Tz(q) (Rz and Tz commute)
            if spec.convention == "modified":
                pre = rot("x", jt.alpha) * trans("x", jt.a) * rot("z", theta_c) * trans("z", d_c)
                post = pin.SE3.Identity()
            else:
                pre = rot("z", theta_c) * trans("z", d_c)
                post = trans("x", jt.a) * rot("x", jt.alpha)
            jid = model.addJoint(parent, jmodel, parent_post * pre, jt.name)
            Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (float(x) for x in jt.inertia)
            I3 = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
            model.appendBodyToJoint(jid, pin.Inertia(float(jt.mass), np.asarray(jt.com, dtype=float), I3), post)
            parent, parent_post = jid, post
        self.tool = model.addFrame(pin.Frame("tool", parent, parent_post * se3(spec.tool), pin.FrameType.OP_FRAME),
                                   False)
        G = np.array([j.motor.G for j in spec.joints], dtype=float)
        model.armature = G ** 2 * np.array([j.motor.Jm for j in spec.joints], dtype=float)
        self.model = model
        self.data = model.createData()
        # friction F(qd) = B G^2 qd + |G| (Tc_pos if qd > 0, Tc_neg if qd < 0, 0 at rest)
        self.bg2 = np.array([j.motor.B for j in spec.joints], dtype=float) * G ** 2
        self.tc_pos = np.abs(G) * np.array([j.motor.Tc[0] for j in spec.joints], dtype=float)
        self.tc_neg = np.abs(G) * np.array([j.motor.Tc[1] for j in spec.joints], dtype=float)
        # Pinocchio's Python crba returns the symmetric M (its binding fills the lower triangle);
        # should an installed version return only the upper triangle, the user's symmetrising
        # step is part of the call timed.
        rng = np.random.default_rng(1)
        M = np.array(pin.crba(model, self.data, rng.uniform(-1.0, 1.0, self.n)))
        self.crba_symmetric = bool(np.array_equal(M, M.T))

    def friction(self, qd):
        """F(qd) for one (n,) or a batch (N, n) of joint velocities, in numpy."""
        return self.bg2 * qd + self.tc_pos * (qd > 0) + self.tc_neg * (qd < 0)

    # one configuration: zero-argument calls on fixed inputs, as timed
    def single(self, name: str, q, qd, qdd, tau):
        pin, m, d, tool, friction = self.pin, self.model, self.data, self.tool, self.friction
        if name == "fk":
            fk, ufp = pin.forwardKinematics, pin.updateFramePlacement

            def call():
                fk(m, d, q)
                return ufp(m, d, tool).homogeneous
            return call
        if name == "jacobian":
            jac, lwa = pin.computeFrameJacobian, pin.LOCAL_WORLD_ALIGNED
            return lambda: jac(m, d, q, tool, lwa)
        if name == "mass_matrix":
            crba = pin.crba
            if self.crba_symmetric:
                return lambda: crba(m, d, q)

            def call():
                M = crba(m, d, q)
                return np.triu(M) + np.triu(M, 1).T
            return call
        if name == "inverse_dynamics":
            rnea = pin.rnea
            return lambda: rnea(m, d, q, qd, qdd) + friction(qd)
        if name == "forward_dynamics":
            aba = pin.aba
            return lambda: aba(m, d, q, qd, tau - friction(qd))
        raise KeyError(name)

    def core(self, name: str, q, qd, qdd, tau):
        """The bare algorithm call of a row whose Pinocchio side adds numpy work."""
        if name == "inverse_dynamics":
            rnea, m, d = self.pin.rnea, self.model, self.data
            return lambda: rnea(m, d, q, qd, qdd)
        if name == "forward_dynamics":
            aba, m, d = self.pin.aba, self.model, self.data
            return lambda: aba(m, d, q, qd, tau)
        raise KeyError(name)

    # a batch: a Python loop over the points (friction vectorised over the batch in numpy)
    def batch(self, name: str, Q, QD, QDD, TAU):
        pin, m, d, tool, friction = self.pin, self.model, self.data, self.tool, self.friction
        if name == "inverse_dynamics":
            rnea = pin.rnea

            def call():
                out = np.array([rnea(m, d, q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
                out += friction(QD)
                return out
            return call
        if name == "forward_dynamics":
            aba = pin.aba

            def call():
                T = TAU - friction(QD)
                return np.array([aba(m, d, q, qd, t) for q, qd, t in zip(Q, QD, T)])
            return call
        if name == "fk":
            fk, ufp = pin.forwardKinematics, pin.updateFramePlacement

            def call():
                out = np.empty((len(Q), 4, 4))
                for i, q in enumerate(Q):
                    fk(m, d, q)
                    out[i] = ufp(m, d, tool).homogeneous
                return out
            return call
        if name == "jacobian":
            jac, lwa = pin.computeFrameJacobian, pin.LOCAL_WORLD_ALIGNED
            return lambda: np.array([jac(m, d, q, tool, lwa) for q in Q])
        if name == "mass_matrix":
            crba = pin.crba
            if self.crba_symmetric:
                return lambda: np.array([crba(m, d, q) for q in Q])

            def call():
                M = np.array([crba(m, d, q) for q in Q])
                return np.triu(M) + np.swapaxes(np.triu(M, 1), -1, -2)
            return call
        raise KeyError(name)


# -------------------------------------------------------------------------------------------------
# the roboticstoolbox-python side

def _import_rtb():
    """(module, None) or (None, why it is missing)."""
    try:
        import roboticstoolbox as rtb
        import spatialmath  # noqa: F401  (rtb's dependency, for SE3)
    except ImportError as e:  # optional dependency
        return None, f"{e.__class__.__name__}: {e}"
    except Exception as e:  # a broken install (e.g. a binary built against another numpy)
        return None, f"{e.__class__.__name__}: {e}"
    return rtb, None


def _ik_start(robot) -> tuple[np.ndarray, tuple[int, ...] | None]:
    """The numerical IKs' start (the middle of the joint limits, +-pi for unlimited revolute
    joints) and task mask: [x y z . . rz] for the SCARA family, else the components Robot.ik
    matches for the chain (scara_sym.numeric_ik.task_mask; None when the chain does not tell)."""
    from .numeric_ik import task_mask

    lo, hi = robot.qlim[:, 0].copy(), robot.qlim[:, 1].copy()
    lo[~np.isfinite(lo)], hi[~np.isfinite(hi)] = -math.pi, math.pi
    mask = (1, 1, 1, 0, 0, 1) if robot.has_closed_form_ik else task_mask(robot)[0]
    return (lo + hi) / 2, mask


class RtbSide:
    """A roboticstoolbox-python DHRobot of `spec` and the calls the benchmark times (see the
    module docstring for the model and which call each cell times)."""

    def __init__(self, spec, rtb, q0=None, mask=(1, 1, 1, 0, 0, 1), ik_tol: float = RTB_IK_TOL):
        from spatialmath import SE3

        self.rtb = rtb
        self.n = spec.n
        std = spec.convention != "modified"
        links = []
        for i, jt in enumerate(spec.joints, start=1):
            m = jt.motor
            kw = dict(a=float(jt.a), alpha=float(jt.alpha), offset=float(jt.offset),
                      qlim=[float(x) for x in jt.qlim], m=float(jt.mass), r=[float(x) for x in jt.com],
                      I=[float(x) for x in jt.inertia],  # [Ixx Iyy Izz Ixy Iyz Ixz]: rtb's 6-vector order
                      Jm=float(m.Jm), G=float(m.G), B=float(m.B), Tc=[float(x) for x in m.Tc], name=jt.name)
            if jt.type == "revolute":
                links.append((rtb.RevoluteDH if std else rtb.RevoluteMDH)(d=float(jt.d), **kw))
            elif jt.type == "prismatic":
                links.append((rtb.PrismaticDH if std else rtb.PrismaticMDH)(theta=float(jt.theta), **kw))
            else:
                raise ValueError(f"{spec.name}: joint {i}: unknown joint type {jt.type!r}")
        self.robot = rtb.DHRobot(links, name=spec.name, gravity=[float(g) for g in spec.gravity],
                                 base=SE3(np.array(spec.base, dtype=float), check=False),
                                 tool=SE3(np.array(spec.tool, dtype=float), check=False))
        self.ets = self.robot.ets()
        self.q0 = np.zeros(spec.n) if q0 is None else np.asarray(q0, dtype=float)
        self.mask = np.asarray(mask, dtype=float)
        self.ik_tol = float(ik_tol)
        self.version = getattr(rtb, "__version__", None)

    # one configuration
    def single(self, name: str, q, qd, qdd, tau):
        r, ets = self.robot, self.ets
        if name == "fk":
            return lambda: ets.eval(q)
        if name == "jacobian":
            return lambda: ets.jacob0(q)
        if name == "mass_matrix":
            return lambda: r.inertia(q)
        if name == "inverse_dynamics":
            return lambda: r.rne(q, qd, qdd)
        if name == "forward_dynamics":
            return lambda: r.accel(q, qd, tau)
        raise KeyError(name)

    def others(self, name: str, q):
        """label -> call: the DHRobot's own calls for the quantity (single configuration)."""
        r = self.robot
        if name == "fk":
            return {RTB_OTHER_CALLS["fk"][0]: lambda: r.fkine(q).A}
        if name == "jacobian":
            return {RTB_OTHER_CALLS["jacobian"][0]: lambda: r.jacob0(q)}
        return {}

    # a batch of N points
    def batch(self, name: str, Q, QD, QDD, TAU):
        r, ets = self.robot, self.ets
        if name == "fk":
            return lambda: ets.eval(Q)
        if name == "jacobian":
            jac = ets.jacob0
            return lambda: np.array([jac(q) for q in Q])
        if name == "mass_matrix":
            return lambda: r.inertia(Q)
        if name == "inverse_dynamics":
            return lambda: r.rne(Q, QD, QDD)
        if name == "forward_dynamics":
            return lambda: r.accel(Q, QD, TAU)
        raise KeyError(name)

    # inverse kinematics: a list of poses -> the IKSolution of each
    def ik_calls(self, poses):
        """label -> call solving every pose of `poses` (4x4 arrays) from q0; the first is the table's."""
        q0, mask, tol, ets, r = self.q0, self.mask, self.ik_tol, self.ets, self.robot
        return {
            "ets.ik_LM": lambda: [ets.ik_LM(T, q0=q0, mask=mask, tol=tol) for T in poses],
            RTB_OTHER_CALLS["ik"][0]: lambda: [r.ik_LM(T, q0=q0, mask=mask, tol=tol) for T in poses],
            RTB_OTHER_CALLS["ik"][1]: lambda: [r.ikine_LM(T, q0=q0, mask=mask, tol=tol) for T in poses],
        }


def rtb_loop(side: RtbSide, q0, qd0, Kp, Kd, q_des, dt: float, steps: int):
    """bench_sim.pinocchio_loop's RK4 (PD torque held over each step, every state kept: (N+1, 2n))
    around roboticstoolbox's accel, whose rne includes the motor inertia and the friction."""
    accel = side.robot.accel
    Kp, Kd = np.diag(Kp), np.diag(Kd)
    h2, h6 = dt / 2, dt / 6
    q, v = np.array(q0, dtype=float), np.array(qd0, dtype=float)
    n = q.shape[0]
    out = np.empty((steps + 1, 2 * n))
    out[0, :n], out[0, n:] = q, v
    for k in range(steps):
        tau = Kp @ (q_des - q) - Kd @ v
        a1 = accel(q, v, tau)
        v2 = v + h2 * a1
        a2 = accel(q + h2 * v, v2, tau)
        v3 = v + h2 * a2
        a3 = accel(q + h2 * v2, v3, tau)
        v4 = v + dt * a3
        a4 = accel(q + dt * v3, v4, tau)
        q = q + h6 * (v + 2 * v2 + 2 * v3 + v4)
        v = v + h6 * (a1 + 2 * a2 + 2 * a3 + a4)
        out[k + 1, :n], out[k + 1, n:] = q, v
    return out


# -------------------------------------------------------------------------------------------------
# measuring

_WHO = {"scara_sym_us": "scara-sym", "casadi_us": "casadi call", "pinocchio_us": "pinocchio",
        "pinocchio_core_us": "pinocchio, bare algorithm", "rtb_us": "rtb-python",
        "scara_sym_numeric_us": "scara-sym ik_numeric (reference)"}
_OTHER = "rtb_other:"  # prefix of the keys of the DHRobot's own calls in a row's timed callables


def _states(robot, N: int, seed: int):
    """N reproducible states within the joint limits: q, qd, qdd and tau = ID(q, qd, qdd)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.qlim[:, 0].copy(), robot.qlim[:, 1].copy()
    lo[~np.isfinite(lo)], hi[~np.isfinite(hi)] = -math.pi, math.pi
    Q = rng.uniform(lo, hi, (N, robot.n))
    QD = rng.uniform(-1.0, 1.0, (N, robot.n))
    QDD = rng.uniform(-2.0, 2.0, (N, robot.n))
    TAU = robot.inverse_dynamics(Q, QD, QDD)
    return Q, QD, QDD, TAU


def _args(name: str, q, qd, qdd, tau):
    return {"fk": (q,), "jacobian": (q,), "mass_matrix": (q,),
            "inverse_dynamics": (q, qd, qdd), "forward_dynamics": (q, qd, tau)}[name]


def _rel_diff(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape and a.size == b.size:
        b = b.reshape(a.shape)  # a peer's one-joint results drop unit axes (Pinocchio's J (6,) for (6, 1))
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def _pose_error(robot, qs, poses, mask) -> float:
    """Largest IK error over solutions and their target poses (0 for none): the components in
    `mask` of [p* - p; log(R* R^T)] (m, rad), the error the numerical solvers drive to zero (for a
    SCARA-family chain, whose axes stay vertical, [x y z rz] pins the whole pose)."""
    from .numeric_ik import pose_error

    if len(qs) == 0:
        return 0.0
    rows = np.flatnonzero(np.asarray(mask))
    Ts = robot.fk(np.asarray(qs, dtype=float).reshape(len(qs), -1))
    return float(max(np.max(np.abs(pose_error(np.asarray(P, dtype=float), T)[rows])) for P, T in zip(poses, Ts)))


def _machine(pin, robot=None, rtb_version=None) -> dict:
    import casadi

    import scara_sym
    return {
        "backend": robot.backend if robot is not None else None,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "numpy": np.__version__,
        "casadi": casadi.__version__,
        "pinocchio": getattr(pin, "__version__", None) if pin is not None else None,
        "roboticstoolbox": rtb_version,
        "scara_sym": scara_sym.__version__,
    }


def _new_row(kind: str, name: str, unit: str) -> dict:
    return {"kind": kind, "quantity": name, "unit": unit,
            "scara_sym_us": None, "casadi_us": None, "pinocchio_us": None, "pinocchio_core_us": None,
            "ratio": None, "max_rel_diff": None, "pinocchio_calls": None,
            "rtb_us": None, "rtb_ratio": None, "rtb_max_rel_diff": None, "rtb_calls": None, "rtb_other_us": {},
            "rtb_other_max_rel_diff": {}}


def _finish(row: dict, times: dict) -> dict:
    """Put the measured times into the row and compute its ratios."""
    for key, value in times.items():
        if key.startswith(_OTHER):
            row["rtb_other_us"][key[len(_OTHER):]] = value
        else:
            row[key] = value
    if row["scara_sym_us"]:
        if row["pinocchio_us"] is not None:
            row["ratio"] = row["pinocchio_us"] / row["scara_sym_us"]
        if row["rtb_us"] is not None:
            row["rtb_ratio"] = row["rtb_us"] / row["scara_sym_us"]
    return row


def _same_robot(a, b) -> bool:
    strip = {"source": "", "text_sha256": "", "description": ""}
    return dataclasses.replace(a, **strip) == dataclasses.replace(b, **strip)


def measure(robot=None, quick: bool = False, points: int | None = None, repeat: int | None = None,
            target_s: float | None = None, seed: int = 0, pinocchio: bool = True, rtb: bool = True,
            sim: bool = True, progress=None) -> dict:
    """Time one robot's calls (see the module docstring) and return the results as a dict.

    robot: a `Robot`, a robot file / generated folder path, or None (the default robot).
    quick: fewer repeats, shorter loops and smaller batches (FULL / QUICK give the settings);
    points, repeat, target_s override them. pinocchio=False / rtb=False leave that peer out even
    when it is installed; sim=False leaves the closed-loop simulation row out. progress: a
    callable given one line of text per measurement, or None.

    Times are seconds converted to microseconds: "us per call" for one call (for ik: per pose,
    the mean over `ik_poses` poses), "us per point" for a batch, "us per run" for the
    simulation. Each row: kind ("single" / "batch" / "simulation"), quantity, unit,
    scara_sym_us, casadi_us, pinocchio_us, ratio = pinocchio_us / scara_sym_us, rtb_us,
    rtb_ratio = rtb_us / scara_sym_us (a peer's None when it is missing or has no such call;
    ratios > 1: scara-sym faster), pinocchio_core_us (the bare rnea / aba where numpy friction is
    added), rtb_other_us (the DHRobot's own calls), max_rel_diff / rtb_max_rel_diff (largest
    difference between scara-sym's results and the peer's, relative to max(1, |x|); for ik the
    largest masked pose error of the peer's converged solutions; for the simulation the largest state
    difference over the run), rtb_other_max_rel_diff (the same for the DHRobot's own calls), and
    what each peer call is (pinocchio_calls, rtb_calls).
    """
    import scara_sym

    t_start = time.perf_counter()
    if robot is None or isinstance(robot, (str, os.PathLike)):
        robot = scara_sym.load(robot)
    settings = dict(QUICK if quick else FULL)
    for key, value in (("points", points), ("repeat", repeat), ("target_s", target_s)):
        if value is not None:
            settings[key] = value
    if settings["points"] < 1 or settings["repeat"] < 1 or settings["target_s"] <= 0:
        raise ValueError(f"bench: points and repeat must be >= 1 and target_s > 0, got {settings}")
    N, R, target = int(settings["points"]), int(settings["repeat"]), float(settings["target_s"])
    budget = float(settings["budget_s"])
    say = progress or (lambda line: None)

    pin, missing = _import_pinocchio() if pinocchio else (None, "left out (pinocchio=False)")
    side = PinocchioSide(robot.spec, pin) if pin is not None else None
    q_start, mask = _ik_start(robot)
    rtb_mod, rtb_missing = _import_rtb() if rtb else (None, "left out (rtb=False)")
    rside = (RtbSide(robot.spec, rtb_mod, q0=q_start, **({} if mask is None else {"mask": mask}))
             if rtb_mod is not None else None)

    Q, QD, QDD, TAU = _states(robot, N, seed)
    q, qd, qdd, tau = Q[0].copy(), QD[0].copy(), QDD[0].copy(), TAU[0].copy()
    K = min(N, 20)  # the states the single calls are checked on
    rows = []

    def timed(label: str, fns: dict, per: int = 1) -> dict:
        """Time one row's callables together (interleaved repeats); us per call / per point."""
        out = {}
        for key, (t, number) in best_times(fns, R, target, budget).items():
            out[key] = t / per * 1e6
            who = key[len(_OTHER):] if key.startswith(_OTHER) else _WHO[key]
            say(f"  {label + ': ' + who:<60} {out[key]:10.3f} us (x {number})")
        return out

    # -- one call ---------------------------------------------------------------------------------
    for name in SINGLE:
        if name == "ik":
            rows.append(_ik_row(robot, "single", Q, settings, q_start, mask, rside, timed))
            continue
        method, raw = getattr(robot, name), robot.functions[name]
        args = _args(name, q, qd, qdd, tau)
        fns = {"scara_sym_us": lambda: method(*args), "casadi_us": lambda: raw(*args)}
        row = _new_row("single", name, "us per call")
        row["pinocchio_calls"] = PIN_CALLS[name]
        states = list(zip(Q[:K], QD[:K], QDD[:K], TAU[:K]))
        if side is not None:
            # the same numbers? (at the batch's first points, through the very calls timed)
            row["max_rel_diff"] = max(_rel_diff(method(*_args(name, *s)), side.single(name, *s)()) for s in states)
            fns["pinocchio_us"] = side.single(name, q, qd, qdd, tau)
            if name in PIN_CORE:
                fns["pinocchio_core_us"] = side.core(name, q, qd, qdd, tau)
        if rside is not None:
            row["rtb_calls"] = RTB_CALLS[name]
            row["rtb_max_rel_diff"] = max(_rel_diff(method(*_args(name, *s)), rside.single(name, *s)())
                                          for s in states)
            row["rtb_other_max_rel_diff"] = {
                label: max(_rel_diff(method(*_args(name, *s)), rside.others(name, s[0])[label]()) for s in states)
                for label in rside.others(name, q)}
            fns["rtb_us"] = rside.single(name, q, qd, qdd, tau)
            for label, fn in rside.others(name, q).items():
                fns[_OTHER + label] = fn
        rows.append(_finish(row, timed(name, fns)))

    # -- a batch ----------------------------------------------------------------------------------
    for name in BATCH:
        if name == "ik":
            rows.append(_ik_row(robot, "batch", Q, settings, q_start, mask, rside, timed))
            continue
        method = getattr(robot, name)
        args = _args(name, Q, QD, QDD, TAU)
        fmap = robot.functions[name].map(N, "serial")
        args_t = tuple(a.T for a in args)  # CasADi takes one point per column
        ours = method(*args)  # also builds and caches the mapped Function
        fns = {"scara_sym_us": lambda: method(*args), "casadi_us": lambda: fmap(*args_t)}
        row = _new_row("batch", name, "us per point")
        row["points"] = N
        row["pinocchio_calls"] = "Python loop: " + PIN_CALLS[name].replace("friction in numpy",
                                                                           "friction vectorised in numpy")
        if side is not None:
            fns["pinocchio_us"] = side.batch(name, Q, QD, QDD, TAU)
            row["max_rel_diff"] = _rel_diff(ours, fns["pinocchio_us"]())
        if rside is not None:
            row["rtb_calls"] = RTB_BATCH_CALLS[name]
            fns["rtb_us"] = rside.batch(name, Q, QD, QDD, TAU)
            row["rtb_max_rel_diff"] = _rel_diff(ours, fns["rtb_us"]())
        rows.append(_finish(row, timed(f"{name} x{N}", fns, N)))

    # -- the closed-loop simulation ---------------------------------------------------------------
    sim_skipped = None
    if sim:
        if _same_robot(robot.spec, scara_sym.load().spec):
            rows.append(_sim_row(settings, pin is not None, rside, say))
        else:
            sim_skipped = (f"not measured for {robot.name}: scara_sym.bench_sim's regulator is written for the "
                           f"default robot (run `scara-sym bench` without --robot for it)")
    else:
        sim_skipped = "left out (sim=False)"

    return {
        "robot": robot.name, "n": robot.n, "joint_types": robot.joint_types,
        "quick": bool(quick),
        "settings": {"repeat": R, "target_s": target, "points": N, "seed": seed},
        "timing": {"budget_s": budget, "ik_poses": int(settings["ik_poses"]),
                   "sim_repeat": int(settings["sim_repeat"]), "sim_peer_repeat": int(settings["sim_peer_repeat"])},
        "method": "best (min) over repeats of the mean time per call / per point (timeit); "
                  "the repeats of one row's calls interleaved; a callable whose repeats would take more than "
                  f"{budget:g} s gets fewer (at least 3)",
        "ratio": "peer time / scara-sym time (> 1: scara-sym faster), for pinocchio and rtb-python alike",
        "note": MACHINE_NOTE,
        "pinocchio_available": side is not None, "pinocchio_missing": missing,
        "pinocchio_crba_symmetric": side.crba_symmetric if side is not None else None,
        "rtb_available": rside is not None, "rtb_missing": rtb_missing,
        "ik": {"closed_form": bool(robot.has_closed_form_ik), "q0": q_start.tolist(),
               "mask": None if mask is None else list(mask),
               "rtb_tol": RTB_IK_TOL, "poses": "fk of the batch's configurations (every pose reachable)"},
        "simulation_skipped": sim_skipped,
        "machine": _machine(pin, robot, rside.version if rside is not None else None),
        "rows": rows,
        "elapsed_s": time.perf_counter() - t_start,
    }


def _ik_row(robot, kind: str, Q, settings: dict, q_start, mask, rside, timed) -> dict:
    """The ik row: one pose at a time (the mean over settings['ik_poses'] poses) or a batch.

    scara-sym: robot.ik(T), the closed form (a chain without one: robot.ik_numeric, single only);
    casadi call: functions['ik'] on (x, y, z, yaw); rtb-python: ets.ik_LM (and, single only, the
    DHRobot's ik_LM and ikine_LM); scara-sym's robot.ik_numeric from the same start as a reference
    (single only). Every solution's pose is checked against its target."""
    closed = robot.has_closed_form_ik
    N = len(Q)
    single = kind == "single"
    P = min(N, int(settings["ik_poses"])) if single else N
    poses = robot.fk(Q[:P])  # reachable targets
    row = _new_row(kind, "ik", "us per call" if single else "us per point")
    row["poses"] = P
    if not single:
        row["points"] = N
    row["pinocchio_calls"] = PIN_CALLS["ik"]
    fns = {}
    if mask is None:  # the chain does not tell which task components to match: nothing to time
        from .numeric_ik import task_mask

        row["scara_sym_calls"] = f"not measured: {task_mask(robot)[1]}"
        return row

    def numeric():
        return [robot.ik_numeric(T, q0=q_start, mask=mask) for T in poses]

    if closed:
        from .ik import poses_to_xyzyaw

        X = np.ascontiguousarray(poses_to_xyzyaw(poses, robot._scara_ik.g["tool_down"])[0])
        raw = robot.functions["ik"]
        ours = robot.ik(poses)
        row["scara_sym_calls"] = "robot.ik(T), the closed form" + (" (one call with (N, 4, 4) poses)" if not single
                                                                    else "")
        row["max_pose_error"] = _pose_error(robot, ours, poses, mask)
        if single:
            fns["scara_sym_us"] = lambda: [robot.ik(T) for T in poses]
            fns["casadi_us"] = lambda: [raw(x) for x in X]
        else:
            fmap = raw.map(N, "serial")
            fns["scara_sym_us"] = lambda: robot.ik(poses)
            fns["casadi_us"] = lambda: fmap(X.T)
    elif single:
        row["scara_sym_calls"] = f"robot.ik_numeric(T, q0, mask={list(mask)}): no closed form for this chain"
    else:
        row["scara_sym_calls"] = "not measured: no closed form for this chain (numerical IK is one pose a call)"
    if single:
        res = numeric()
        ok = [r.converged for r in res]
        row["scara_sym_numeric_converged"] = f"{sum(ok)}/{P}"
        row["scara_sym_numeric_pose_error"] = _pose_error(robot, [r.q for r, c in zip(res, ok) if c],
                                                          [T for T, c in zip(poses, ok) if c], mask)
        if closed:
            fns["scara_sym_numeric_us"] = numeric
        else:
            fns["scara_sym_us"] = numeric
            row["max_pose_error"] = row["scara_sym_numeric_pose_error"]
    if rside is not None:
        row["rtb_calls"] = RTB_CALLS["ik"] if single else RTB_BATCH_CALLS["ik"]
        calls = rside.ik_calls(poses)
        if not single:
            calls = {"ets.ik_LM": calls["ets.ik_LM"]}
        errors, successes = {}, {}
        for label, fn in calls.items():
            sols = fn()
            ok = [bool(s.success) for s in sols]
            successes[label] = f"{sum(ok)}/{P}"
            errors[label] = _pose_error(robot, [s.q for s, c in zip(sols, ok) if c],
                                        [T for T, c in zip(poses, ok) if c], mask)
            fns["rtb_us" if label == "ets.ik_LM" else _OTHER + label] = fn
        row["rtb_max_rel_diff"] = errors.pop("ets.ik_LM")
        row["rtb_other_max_rel_diff"] = errors
        row["rtb_converged"] = successes
    if "scara_sym_us" not in fns and "rtb_us" not in fns:
        return row
    return _finish(row, timed(f"ik x{P}", fns, P))


def _sim_row(settings: dict, have_pin: bool, rside, say) -> dict:
    """The closed-loop simulation row: scara_sym.bench_sim.measure (the CasADi loops and the
    Pinocchio loop), and the same RK4 loop around roboticstoolbox's accel."""
    import scara_sym
    from . import bench_sim, control
    from .simulate import closed_loop

    s = bench_sim.measure(repeat=int(settings["sim_repeat"]), pin_repeat=int(settings["sim_peer_repeat"]),
                          pinocchio=have_pin)
    steps, dt, t_final = s["steps"], s["dt"], s["t_final"]
    row = _new_row("simulation", SIM, "us per run")
    row.update({"t_final": t_final, "dt": dt, "steps": steps, "controller": s["controller"]})
    compiled = s.get("casadi_compiled_s")
    best = compiled if compiled is not None else s["casadi_interpreted_s"]
    row["scara_sym_calls"] = ("the compiled CasADi loop (closed_loop(...).run, one call)" if compiled is not None
                              else "the interpreted CasADi loop (no working C compiler)")
    row["scara_sym_us"] = best * 1e6
    row["casadi_interpreted_us"] = s["casadi_interpreted_s"] * 1e6
    row["simulate_call_us"] = s["simulate_call_s"] * 1e6 if s.get("simulate_call_s") is not None else None
    row["pinocchio_calls"] = PIN_CALLS[SIM]
    if s.get("pinocchio_s") is not None:
        row["pinocchio_us"] = s["pinocchio_s"] * 1e6
        row["max_rel_diff"] = s["max_state_diff"]
    say(f"  {SIM}: scara-sym {best * 1e3:.3f} ms"
        + (f", pinocchio {s['pinocchio_s'] * 1e3:.1f} ms" if s.get("pinocchio_s") is not None else ""))
    if rside is not None:
        robot = scara_sym.load()
        q0 = qd0 = np.zeros(robot.n)
        pd = control.PD(bench_sim.KP, bench_sim.KD, bench_sim.Q_DES)
        x_ref = closed_loop(robot, pd, dt, steps, method="rk4", joint_limits="ignore").run(q0, qd0)[0]
        best_rtb, x_rtb = math.inf, None
        for _ in range(int(settings["sim_peer_repeat"])):
            t0 = time.perf_counter()
            x = rtb_loop(rside, q0, qd0, bench_sim.KP, bench_sim.KD, bench_sim.Q_DES, dt, steps)
            best_rtb = min(best_rtb, time.perf_counter() - t0)
            x_rtb = x if x_rtb is None else x_rtb
        row["rtb_calls"] = RTB_CALLS[SIM]
        row["rtb_us"] = best_rtb * 1e6
        row["rtb_max_rel_diff"] = float(np.max(np.abs(x_rtb - x_ref)))
        say(f"  {SIM}: rtb-python {best_rtb * 1e3:.1f} ms")
    row["bench_sim"] = s
    return _finish(row, {})


# -------------------------------------------------------------------------------------------------
# the table

def _fmt(x, width=12) -> str:
    if x is None:
        return f"{'-':>{width}}"
    return f"{x:>{width}.3f}" if x < 10 else f"{x:>{width}.2f}" if x < 1000 else f"{x:>{width}.0f}"


def format_ratio(ratio) -> str:
    """The ratio as printed in the table (tests look for exactly this text)."""
    if ratio is None:
        return "-"
    return f"{ratio:.2f}" if ratio < 100 else f"{ratio:.0f}"


_SECTION_SCALE = {"single": 1.0, "batch": 1.0, "simulation": 1e-3}  # the simulation section in ms


def _sections(res: dict):
    s = res["settings"]
    sim = next((r for r in res["rows"] if r["kind"] == "simulation"), None)
    sim_title = (f"closed-loop simulation: {sim['t_final']:g} s of PD at {sim['dt'] * 1e3:g} ms, {sim['steps']} RK4 "
                 f"steps [ms per run]") if sim else ""
    return (("single", "one call [us per call]"), ("batch", f"batch of {s['points']} points [us per point]"),
            ("simulation", sim_title))


def _table_line(r: dict) -> str:
    k = _SECTION_SCALE[r["kind"]]

    def sc(x):
        return None if x is None else x * k
    return (f"  {r['quantity']:<20}{_fmt(sc(r['scara_sym_us']))}{_fmt(sc(r['pinocchio_us']))}"
            f"{format_ratio(r['ratio']):>9}{_fmt(sc(r['rtb_us']))}{format_ratio(r['rtb_ratio']):>9}"
            f"{_fmt(sc(r['casadi_us']), 14)}")


def format_table(res: dict) -> str:
    """The results as the printed table, with what each column is and the machine note."""
    s, m = res["settings"], res["machine"]
    rows = res["rows"]
    lines = [f"scara-sym bench: {res['robot']} ({res['n']} joints {res['joint_types']}); best of {s['repeat']} "
             f"repeats{', --quick' if res['quick'] else ''}",
             f"{'':<22}{'scara-sym':>12}{'pinocchio':>12}{'ratio':>9}{'rtb-python':>12}{'ratio':>9}"
             f"{'casadi call':>14}"]
    for kind, title in _sections(res):
        section = [r for r in rows if r["kind"] == kind]
        if section:
            lines.append(title)
            lines.extend(_table_line(r) for r in section)
    lines.append("ratio = peer time / scara-sym time (> 1: scara-sym faster), for pinocchio and rtb-python alike.")
    lines.append("scara-sym: the Robot method, numpy in and out (a batch: one call with (N, n) arrays).")
    lines.append("casadi call: robot.functions[name](numpy args), the ordinary casadi call, returning a DM "
                 "(a batch: functions[name].map(N, 'serial') on (n, N) arrays).")
    ik1 = next((r for r in rows if r["quantity"] == "ik" and r["kind"] == "single"), None)
    if ik1 is not None:
        info = res["ik"]
        q0 = "[" + ", ".join(f"{x:g}" for x in info["q0"]) + "]"
        text = (f"ik: per pose, the mean over {ik1['poses']} poses (fk of random configurations); scara-sym: "
                f"{ik1['scara_sym_calls']}")
        if info["closed_form"]:
            text += " (casadi call: functions['ik'] on (x, y, z, yaw), both elbow branches)"
        if info["mask"] is not None:
            text += (f"; the numerical IKs start from q0 = {q0} (the middle of the joint limits), mask "
                     f"{info['mask']}")
        text += "; Pinocchio has none."
        lines.append(text)
        if info["closed_form"] and ik1.get("scara_sym_numeric_us") is not None:
            lines.append(f"  reference: scara-sym's own numerical LM, robot.ik_numeric(T, q0, mask): "
                         f"{ik1['scara_sym_numeric_us']:.1f} us per pose, {ik1['scara_sym_numeric_converged']} "
                         f"converged (not in the ratios).")
    sim = next((r for r in rows if r["kind"] == "simulation"), None)
    if sim is not None:
        text = f"{SIM}: scara-sym = {sim['scara_sym_calls']}"
        extra = [f"interpreted {sim['casadi_interpreted_us'] / 1e3:.2f} ms"]
        if sim.get("simulate_call_us") is not None:
            extra.append(f"the whole simulate() call {sim['simulate_call_us'] / 1e3:.2f} ms")
        lines.append(text + " (" + ", ".join(extra) + "); the peers: RK4 loops in Python (scara-sym bench-sim).")
    elif res.get("simulation_skipped"):
        lines.append(f"{SIM}: {res['simulation_skipped']}")
    if res["pinocchio_available"]:
        lines.append(f"pinocchio {m['pinocchio']}: its Python calls, a Python loop over the points for a batch; "
                     "friction B G^2 qd + |G| Tc(sign qd) added to rnea / subtracted before aba in numpy.")
        for r in rows:
            if r["kind"] == "single" and r["quantity"] != "ik":
                extra = ""
                if r["pinocchio_core_us"] is not None:
                    extra = f" ({PIN_CORE[r['quantity']]} alone {r['pinocchio_core_us']:.3f} us)"
                lines.append(f"  {r['quantity']}: {r['pinocchio_calls']}{extra}")
        if res["pinocchio_crba_symmetric"]:
            lines.append("  (Pinocchio's Python crba already returns the symmetric M, so no symmetrising is added.)")
    else:
        lines.append(f"Pinocchio: not measured ({res['pinocchio_missing']}), its columns are empty. "
                     "It is optional: pip install pin (or scara-sym[bench]) for the comparison.")
    if res["rtb_available"]:
        lines.append(f"rtb-python: roboticstoolbox-python {m['roboticstoolbox']}, the robot as a DHRobot of "
                     "(Revolute|Prismatic)(M)DH links from robot.spec (motor Jm, G, B, Tc included, as in its rne):")
        for r in rows:
            if r["kind"] != "single" or r["rtb_calls"] is None:
                continue
            text = f"  {r['quantity']}: {r['rtb_calls']}"
            others = []
            for label, us in r["rtb_other_us"].items():
                err = r["rtb_other_max_rel_diff"].get(label)
                bad = f" (WRONG: off by {err:.1e})" if err is not None and err > AGREE_TOL else ""
                others.append(f"{label}: {us:.1f} us{bad}")
            if others:
                text += "; " + "; ".join(others)
            if r.get("rtb_converged"):
                conv = list(dict.fromkeys(r["rtb_converged"].values()))
                text += ("; each converged on " + conv[0] if len(conv) == 1 else
                         "; converged " + ", ".join(f"{k}: {v}" for k, v in r["rtb_converged"].items()))
            lines.append(text)
        batch = [f"{r['quantity']} {r['rtb_calls']}" for r in rows if r["kind"] == "batch" and r["rtb_calls"]]
        if batch:
            lines.append("  batches: " + "; ".join(batch) + ".")
    else:
        lines.append(f"roboticstoolbox-python: not measured ({res['rtb_missing']}), its columns are empty. "
                     "It is optional: pip install roboticstoolbox-python for the comparison.")
    lines.extend(_agreement(res))
    lines.append(f"Note: {MACHINE_NOTE}")
    lines.append(f"Machine: {m['processor']}, {m['cpu_count']} CPUs, {m['platform']}; Python {m['python']}, "
                 f"numpy {m['numpy']}, casadi {m['casadi']}; run took {res['elapsed_s']:.1f} s.")
    if m.get("backend"):
        lines.append(f"scara-sym backend: {m['backend']}")
    return "\n".join(lines)


def _agreement(res: dict) -> list[str]:
    """The lines that say how closely the sides agree (checked before timing)."""
    rows, parts = res["rows"], []

    def worst(key, kinds):
        vals = [r[key] for r in rows if r["kind"] in kinds and r["quantity"] != "ik" and r[key] is not None]
        return max(vals) if vals else None
    for key, who in (("max_rel_diff", "pinocchio"), ("rtb_max_rel_diff", "rtb-python")):
        same = worst(key, ("single", "batch"))
        sim = worst(key, ("simulation",))
        if same is not None:
            parts.append(f"{who} within {same:.1e}" + (f" (closed-loop states within {sim:.1e})"
                                                        if sim is not None else ""))
    if not parts:
        return []
    text = "Same numbers, checked before timing: " + ", ".join(parts) + " (relative to max(1, |x|))"
    ik = [r for r in rows if r["quantity"] == "ik"]
    ours = [r["max_pose_error"] for r in ik if r.get("max_pose_error") is not None]
    theirs = [r["rtb_max_rel_diff"] for r in ik if r["rtb_max_rel_diff"] is not None]
    within = ([f"{max(ours):.1e} (scara-sym)"] if ours else []) + ([f"{max(theirs):.1e} (rtb-python)"] if theirs
                                                                    else [])
    if within:
        text += ("; ik: the pose error (masked [p* - p; log(R* R^T)]) of every converged solution within "
                 + ", ".join(within))
    return [text + "."]


# -------------------------------------------------------------------------------------------------
# the chart

_TOOLS = (("scara_sym_us", "scara-sym", "C0"), ("pinocchio_us", "pinocchio", "C1"), ("rtb_us", "rtb-python", "C2"))


def save_chart(res: dict, path) -> Path:
    """A PNG of the results: log-scale bars of the time per call / per point / per run of each
    quantity by tool (top), and of the ratios peer / scara-sym (bottom). Returns the path."""
    from .plots import _new_figure, _save

    rows = res["rows"]
    kinds = [(k, t) for k, t in _sections(res) if any(r["kind"] == k for r in rows)]
    widths = [max(2.5, sum(r["kind"] == k for r in rows)) for k, _ in kinds]
    fig = _new_figure(13.0, 8.5)
    grid = fig.add_gridspec(2, len(kinds), width_ratios=widths, height_ratios=[1.0, 0.9])
    units = {"single": "us per call", "batch": "us per point", "simulation": "ms per run"}
    for j, (kind, title) in enumerate(kinds):
        ax = fig.add_subplot(grid[0, j])
        section = [r for r in rows if r["kind"] == kind]
        x = np.arange(len(section))
        w = 0.8 / len(_TOOLS)
        for i, (key, label, color) in enumerate(_TOOLS):
            vals = [r[key] * _SECTION_SCALE[kind] if r[key] is not None else np.nan for r in section]
            bars = ax.bar(x + (i - 1) * w, vals, w, label=label, color=color)
            for b, v in zip(bars, vals):
                if np.isfinite(v):
                    ax.annotate(f"{v:.3g}", (b.get_x() + b.get_width() / 2, v), ha="center", va="bottom",
                                fontsize=6, rotation=90, xytext=(0, 2), textcoords="offset points")
        ax.set_yscale("log")
        ax.set_xticks(x, [r["quantity"].replace("_", "\n") for r in section], fontsize=8)
        ax.set_ylabel(units[kind])
        ax.set_title(title.split(" [")[0] if kind != "simulation" else
                     f"closed-loop simulation\n{section[0]['steps']} RK4 steps", fontsize=9)
        ax.grid(True, axis="y", which="major", alpha=0.3)
        ax.margins(y=0.25)
        if j == 0:
            ax.legend(fontsize=8, loc="upper left")
    ax = fig.add_subplot(grid[1, :])
    labels = [r["quantity"].replace("_", "\n") + "\n" + {"single": "(one call)", "batch": "(batch)"}.get(r["kind"], "")
              for r in rows]
    x = np.arange(len(rows))
    for i, (key, label, color) in enumerate((("ratio", "pinocchio / scara-sym", "C1"),
                                             ("rtb_ratio", "rtb-python / scara-sym", "C2"))):
        vals = [r[key] if r[key] is not None else np.nan for r in rows]
        bars = ax.bar(x + (i - 0.5) * 0.4, vals, 0.4, label=label, color=color)
        for b, v in zip(bars, vals):
            if np.isfinite(v):
                ax.annotate(format_ratio(v), (b.get_x() + b.get_width() / 2, v), ha="center",
                            va="bottom" if v >= 1 else "top", fontsize=6, xytext=(0, 2 if v >= 1 else -2),
                            textcoords="offset points")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xticks(x, labels, fontsize=7)
    ax.set_ylabel("ratio (> 1: scara-sym faster)")
    ax.grid(True, axis="y", which="major", alpha=0.3)
    ax.margins(y=0.2)
    ax.legend(fontsize=8, loc="upper left")
    s = res["settings"]
    fig.suptitle(f"scara-sym bench: {res['robot']} ({res['n']} joints {res['joint_types']}), best of {s['repeat']} "
                 f"repeats{', --quick' if res['quick'] else ''}; {MACHINE_NOTE}", fontsize=10)
    return _save(fig, path)


# -------------------------------------------------------------------------------------------------
# command line

def main(argv=None) -> int:
    """`scara-sym bench [--robot PATH] [--quick] [--json PATH] [--png PATH] ...`: print the table; 0 on success."""
    from .errors import ScaraSymError

    ap = argparse.ArgumentParser(
        prog="scara-sym bench",
        description="Time scara-sym's fk, jacobian, mass matrix, dynamics and IK (one call and a 10,000-point "
                    "batch) and a 5 s closed-loop simulation against Pinocchio (optional: pip install pin) and "
                    "roboticstoolbox-python (optional: pip install roboticstoolbox-python). " + MACHINE_NOTE)
    ap.add_argument("--robot", metavar="PATH", help="robot file or generated folder (default: the tutorial's SCARA)")
    ap.add_argument("--quick", action="store_true", help="a fast, rougher run (fewer repeats, shorter loops, "
                                                         f"{QUICK['points']}-point batches)")
    ap.add_argument("--json", metavar="PATH", help="also save the results and the table as JSON")
    ap.add_argument("--png", metavar="PATH", help="also save a chart of the times and the ratios as PNG")
    ap.add_argument("--points", type=int, metavar="N", help=f"batch size (default {FULL['points']}, "
                                                           f"--quick {QUICK['points']})")
    ap.add_argument("--repeat", type=int, metavar="R", help=f"repeats per measurement, the best is kept "
                                                           f"(default {FULL['repeat']}, --quick {QUICK['repeat']})")
    ap.add_argument("--no-pinocchio", action="store_true", help="leave Pinocchio out even when installed")
    ap.add_argument("--no-rtb", action="store_true", help="leave roboticstoolbox-python out even when installed")
    ap.add_argument("--no-sim", action="store_true", help="leave the closed-loop simulation row out")
    ap.add_argument("--verbose", "-v", action="store_true", help="print each measurement as it is taken")
    args = ap.parse_args(argv)
    if (args.points is not None and args.points < 1) or (args.repeat is not None and args.repeat < 1):
        ap.error("--points and --repeat must be at least 1")

    progress = (lambda line: print(line, file=sys.stderr, flush=True)) if args.verbose else None
    print(f"scara-sym bench: measuring{' (quick)' if args.quick else ' (30-60 s on a quiet machine)'}...", file=sys.stderr,
          flush=True)
    try:
        res = measure(args.robot, quick=args.quick, points=args.points, repeat=args.repeat,
                      pinocchio=not args.no_pinocchio, rtb=not args.no_rtb, sim=not args.no_sim, progress=progress)
    except ScaraSymError as e:
        print(f"scara-sym bench: {e}", file=sys.stderr)
        return 2
    table = format_table(res)
    res["table"] = table
    print(table)
    rc = 0
    for key, who in (("max_rel_diff", "Pinocchio"), ("rtb_max_rel_diff", "roboticstoolbox-python")):
        bad = [f"{r['kind']} {r['quantity']} ({r[key]:.1e})" for r in res["rows"]
               if r[key] is not None and r[key] > AGREE_TOL]
        if bad:
            print(f"scara-sym bench: WARNING: scara-sym and {who} disagree on " + ", ".join(bad)
                  + "; the comparison is not of the same quantity", file=sys.stderr)
            rc = 1
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
        print(f"results saved to {path}", file=sys.stderr)
    if args.png:
        print(f"chart saved to {save_chart(res, args.png)}", file=sys.stderr)
    return rc


if __name__ == "__main__":
    sys.exit(main())
