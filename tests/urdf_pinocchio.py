"""Pinocchio's own reading of a URDF file (pinocchio.buildModelFromUrdf) as the independent
reference of scara-sym's URDF import (tests only).

Nothing here goes through scara-sym: the model is Pinocchio's parse of the same file (fixed links
merged by Pinocchio, joints below the chosen tip locked by pinocchio.buildReducedModel at q = 0),
friction is Pinocchio's model.damping / model.friction (read from <dynamics>), the tool is the
tip link's frame. Quantities as tests/pinocchio_ref.py defines them: Jacobian LOCAL_WORLD_ALIGNED
(rows [v; omega]), C qd = nle - g, inverse dynamics rnea + friction, forward dynamics aba of
tau - friction, friction B qd + Tc sign(qd).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin


class UrdfPinocchio:
    def __init__(self, path, tip: str, lock: tuple[str, ...] = (), armature=None, gravity=None):
        model = pin.buildModelFromUrdf(str(path))
        if lock:
            ids = [model.getJointId(n) for n in lock]
            model = pin.buildReducedModel(model, ids, pin.neutral(model))
        if armature is not None:
            model.armature = np.asarray(armature, dtype=float)
        if gravity is not None:  # URDF has no gravity: Pinocchio's default is (0, 0, -9.81)
            model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
        self.model = model
        self.data = model.createData()
        self.names = list(model.names)[1:]
        self.n = model.nv
        self.tool = model.getFrameId(tip)
        self.unbounded = [model.joints[k].nq == 2 for k in range(1, model.njoints)]
        self.B = np.array(model.damping, dtype=float)
        self.Tc = np.array(model.friction, dtype=float)

    def q(self, q):
        out = []
        for qi, two in zip(q, self.unbounded):
            out += [np.cos(qi), np.sin(qi)] if two else [qi]
        return np.array(out)

    def fk(self, q):
        pin.framesForwardKinematics(self.model, self.data, self.q(q))
        return self.data.oMf[self.tool].homogeneous.copy()

    def jacobian(self, q):
        pin.computeJointJacobians(self.model, self.data, self.q(q))
        pin.updateFramePlacements(self.model, self.data)
        return pin.getFrameJacobian(self.model, self.data, self.tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()

    def mass_matrix(self, q):
        M = pin.crba(self.model, self.data, self.q(q)).copy()
        return np.triu(M) + np.triu(M, 1).T

    def gravity(self, q):
        return pin.computeGeneralizedGravity(self.model, self.data, self.q(q)).copy()

    def coriolis_qd(self, q, qd):
        return pin.nonLinearEffects(self.model, self.data, self.q(q), np.asarray(qd)).copy() - self.gravity(q)

    def friction(self, qd):
        return self.B * qd + self.Tc * np.sign(qd)

    def inverse_dynamics(self, q, qd, qdd):
        return pin.rnea(self.model, self.data, self.q(q), np.asarray(qd), np.asarray(qdd)).copy() + self.friction(qd)

    def forward_dynamics(self, q, qd, tau):
        return pin.aba(self.model, self.data, self.q(q), np.asarray(qd), np.asarray(tau) - self.friction(qd)).copy()


def close(a, b, tol: float = 1e-12) -> float:
    """The largest difference of a and b relative to max(1, |b|): <= tol passes."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / max(1.0, float(np.abs(b).max())))


def compare(robot, ref: UrdfPinocchio, states: int = 50, seed: int = 0) -> dict[str, float]:
    """The worst relative difference of each quantity over `states` random states within the limits."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    worst: dict[str, float] = {}
    for _ in range(states):
        q = rng.uniform(lo, hi)
        qd, qdd = rng.standard_normal(robot.n), rng.standard_normal(robot.n)
        tau = ref.inverse_dynamics(q, qd, qdd)
        got = {"fk": (robot.fk(q), ref.fk(q)), "jacobian": (robot.jacobian(q), ref.jacobian(q)),
               "mass_matrix": (robot.mass_matrix(q), ref.mass_matrix(q)),
               "coriolis_qd": (robot.coriolis(q, qd) @ qd, ref.coriolis_qd(q, qd)),
               "gravity_torque": (robot.gravity_torque(q), ref.gravity(q)),
               "friction_torque": (robot.friction_torque(qd), ref.friction(qd)),
               "inverse_dynamics": (robot.inverse_dynamics(q, qd, qdd), tau),
               "forward_dynamics": (robot.forward_dynamics(q, qd, tau), ref.forward_dynamics(q, qd, tau))}
        for k, (a, b) in got.items():
            worst[k] = max(worst.get(k, 0.0), close(a, b))
    return worst
