"""The peers the benchmark compares with, each built from robot.spec, and the calls it times of
them: Pinocchio (PinocchioSide, on the model of scara_sym.bench.pinocchio_model) and
roboticstoolbox-python (RtbSide, a DHRobot). Both packages are optional and imported only when a
side is built; see scara_sym.bench's docstring for the models and what each cell times."""
from __future__ import annotations

import math

import numpy as np

from .pinocchio_model import build_model
from .rows import SIM

__all__ = ["PinocchioSide", "RtbSide", "rtb_loop", "import_rtb", "ik_start", "RTB_IK_TOL", "PIN_CALLS", "PIN_CORE",
           "RTB_CALLS", "RTB_BATCH_CALLS", "RTB_OTHER_CALLS"]

#: rtb's IK stopping tolerance on its E = e^T W e / 2 (see the module docstring)
RTB_IK_TOL = 1e-18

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
# the Pinocchio side

class PinocchioSide:
    """The Pinocchio model of `spec` (scara_sym.bench.pinocchio_model.build_model, the one the
    tests' reference uses too) and the calls the benchmark times, friction added in numpy."""

    def __init__(self, spec, pin):
        self.pin = pin
        self.n = spec.n
        built = build_model(spec, pin)
        model, self.tool = built.model, built.tool_frame
        G = np.array([j.motor.G for j in spec.joints], dtype=float)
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

def import_rtb():
    """(module, None) or (None, why it is missing)."""
    try:
        import roboticstoolbox as rtb
        import spatialmath  # noqa: F401  (rtb's dependency, for SE3)
    except ImportError as e:  # optional dependency
        return None, f"{e.__class__.__name__}: {e}"
    except Exception as e:  # a broken install (e.g. a binary built against another numpy)
        return None, f"{e.__class__.__name__}: {e}"
    return rtb, None


def ik_start(robot) -> tuple[np.ndarray, tuple[int, ...] | None]:
    """The numerical IKs' start (the middle of the joint limits, +-pi for unlimited revolute
    joints) and task mask: [x y z . . rz] for the SCARA family, else the components Robot.ik
    matches for the chain (scara_sym.numeric_ik.task_mask; None when the chain does not tell)."""
    from ..numeric_ik import task_mask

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

    # one configuration (q, qd, qdd, tau (n,)) or a batch of N points ((N, n) each): rtb's calls take
    # either, except ets.jacob0 (a Python loop over a batch)
    def _calls(self, name: str, q, qd, qdd, tau, batch: bool):
        r, ets = self.robot, self.ets
        if name == "jacobian" and batch:
            jac = ets.jacob0
            return lambda: np.array([jac(x) for x in q])
        calls = {"fk": lambda: ets.eval(q), "jacobian": lambda: ets.jacob0(q), "mass_matrix": lambda: r.inertia(q),
                 "inverse_dynamics": lambda: r.rne(q, qd, qdd), "forward_dynamics": lambda: r.accel(q, qd, tau)}
        return calls[name]

    def single(self, name: str, q, qd, qdd, tau):
        return self._calls(name, q, qd, qdd, tau, batch=False)

    def others(self, name: str, q):
        """label -> call: the DHRobot's own calls for the quantity (single configuration)."""
        r = self.robot
        if name == "fk":
            return {RTB_OTHER_CALLS["fk"][0]: lambda: r.fkine(q).A}
        if name == "jacobian":
            return {RTB_OTHER_CALLS["jacobian"][0]: lambda: r.jacob0(q)}
        return {}

    def batch(self, name: str, Q, QD, QDD, TAU):
        return self._calls(name, Q, QD, QDD, TAU, batch=True)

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
