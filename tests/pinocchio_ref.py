"""Pinocchio as the independent reference for scara-sym's kinematics and dynamics (tests only).

`PinocchioRef(spec)` takes the `pinocchio.Model` of a `RobotSpec`'s D-H rows from
scara_sym.bench.pinocchio_model.build_model (the one RobotSpec -> Pinocchio builder, shared with
the benchmark, written by hand from docs/conventions.md: its docstring gives the mapping of the
D-H rows, base, tool, inertias and gravity onto Pinocchio) and answers the same questions as the
runtime `Robot`, one configuration at a time (numpy float64 in and out). Nothing here comes from
the sympy derivation or the generated code, so agreement is evidence.

How the quantities are read off Pinocchio:

* Motors, all at the link side: armature ``G^2 Jm`` (``model.armature``);
  ``F_i(qd) = B G^2 qd_i + |G| * (Tc_pos if qd_i > 0, Tc_neg if qd_i < 0, 0 if qd_i == 0)``.
  Pinocchio 4.1 applies ``model.armature`` in ``rnea`` (adds armature * qdd), ``crba`` (adds it to
  the diagonal), ``aba`` (uses M + diag(armature)) and ``computeKineticEnergy``; it does not touch
  ``nonLinearEffects`` / ``computeGeneralizedGravity`` (armature is a constant inertia).  These
  semantics are checked in test_pinocchio_ref.py (test_pinocchio_armature_semantics).  Friction is
  not Pinocchio's business here (its model.friction / damping fields are not used by rnea/aba):
  it is added to rnea and subtracted before aba.
* Geometric Jacobian: 6 x n, rows [v; omega], of the tool frame, LOCAL_WORLD_ALIGNED (velocity of
  the tool point and angular velocity, both in world axes).
* Potential energy: Pinocchio's ``computePotentialEnergy``, ``V(q) = -sum_i m_i g . c_i(q)`` with
  c_i the CoM of link i in world coordinates.  Its zero level is the plane through the WORLD
  origin perpendicular to g (V = 0 when every CoM lies on it); rotors carry no potential energy.
* Coriolis matrix: the Christoffel-symbol C (``dM/dt - 2C`` skew), which is the unique C whose
  ``C(q, qd) w = Gamma(q)(qd, w)`` for the symmetric bilinear form Gamma with
  ``Gamma(qd, qd) = nle(q, qd) - g(q)``.  It is recovered exactly from Pinocchio's nonlinear
  effects by polarisation: ``C(q, qd) e_j = (h(qd + e_j) - h(qd - e_j)) / 4``, h = nle - gravity.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from scara_sym.bench.pinocchio_model import build_model, inertia_matrix

__all__ = ["PinocchioRef", "inertia_matrix"]


class PinocchioRef:
    """Pinocchio model of a `RobotSpec`, answering the runtime Robot's questions for one state.

    Every method takes one configuration (arrays of shape (n,)) and returns numpy float64.
    See the module docstring for the conventions and how armature and friction are handled.
    Attributes: ``spec``, ``n``, ``model`` (pin.Model), ``data``, ``armature`` (n,),
    ``tool_frame`` and ``link_frames`` (frame ids of the tool and of the D-H frames 1..n).
    """

    def __init__(self, spec):
        self.spec = spec
        self.n = spec.n
        self.base = np.asarray(spec.base, dtype=float)
        built = build_model(spec, pin, link_frames=True)
        self.model = built.model
        self.link_frames: list[int] = list(built.link_frames)
        self.tool_frame = built.tool_frame

        self.G = np.array([jt.motor.G for jt in spec.joints], dtype=float)
        self.Jm = np.array([jt.motor.Jm for jt in spec.joints], dtype=float)
        self.B = np.array([jt.motor.B for jt in spec.joints], dtype=float)
        self.Tc_pos = np.array([jt.motor.Tc[0] for jt in spec.joints], dtype=float)
        self.Tc_neg = np.array([jt.motor.Tc[1] for jt in spec.joints], dtype=float)
        self.armature = self.G ** 2 * self.Jm
        assert np.array_equal(self.model.armature, self.armature)
        self.data = self.model.createData()
        assert self.model.nq == self.model.nv == self.n

    # -- input ---------------------------------------------------------------------------------
    def _vec(self, x, name: str) -> np.ndarray:
        v = np.asarray(x, dtype=float)
        if v.shape != (self.n,):
            raise ValueError(f"{name}: expected shape ({self.n},), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{name}: non-finite values {v}")
        return v

    # -- kinematics ----------------------------------------------------------------------------
    def frames(self, q) -> np.ndarray:
        """Poses in the world of the D-H frames 0..n, shape (n+1, 4, 4); frame 0 is the base."""
        q = self._vec(q, "q")
        pin.framesForwardKinematics(self.model, self.data, q)
        out = [self.base.copy()]
        out += [self.data.oMf[f].homogeneous.copy() for f in self.link_frames]
        return np.array(out)

    def fk(self, q) -> np.ndarray:
        """Tool pose in the world, T = base * T_01 ... T_{n-1,n} * tool, shape (4, 4)."""
        q = self._vec(q, "q")
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.tool_frame].homogeneous.copy()

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian of the tool point, rows [v; omega] in world axes, shape (6, n)."""
        q = self._vec(q, "q")
        J = pin.computeFrameJacobian(self.model, self.data, q, self.tool_frame, pin.LOCAL_WORLD_ALIGNED)
        return np.array(J, dtype=float)

    # -- dynamics ------------------------------------------------------------------------------
    def mass_matrix(self, q) -> np.ndarray:
        """Joint-space inertia M(q) (n, n), rotor inertia G^2 Jm included (crba adds armature)."""
        q = self._vec(q, "q")
        M = np.array(pin.crba(self.model, self.data, q), dtype=float)
        return np.triu(M) + np.triu(M, 1).T  # crba guarantees the upper triangle only

    def coriolis_times_qd(self, q, qd) -> np.ndarray:
        """C(q, qd) qd (n,): Pinocchio's nonlinear effects minus its generalised gravity."""
        q, qd = self._vec(q, "q"), self._vec(qd, "qd")
        nle = np.array(pin.nonLinearEffects(self.model, self.data, q, qd), dtype=float)
        return nle - self.gravity_torque(q)

    def coriolis_matrix(self, q, qd) -> np.ndarray:
        """Christoffel-symbol C(q, qd) (n, n), by exact polarisation of C(q, v) v (module doc)."""
        q, qd = self._vec(q, "q"), self._vec(qd, "qd")
        C = np.empty((self.n, self.n))
        for j in range(self.n):
            e = np.zeros(self.n)
            e[j] = 1.0
            C[:, j] = (self.coriolis_times_qd(q, qd + e) - self.coriolis_times_qd(q, qd - e)) / 4.0
        return C

    def gravity_torque(self, q) -> np.ndarray:
        """G(q) = dV/dq (n,), the torque that holds the robot still against gravity."""
        q = self._vec(q, "q")
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, q), dtype=float)

    def friction_torque(self, qd) -> np.ndarray:
        """F(qd) = B G^2 qd + |G| Tc(sign qd) (n,); Tc_pos for qd > 0, Tc_neg for qd < 0, 0 at 0."""
        qd = self._vec(qd, "qd")
        coulomb = np.where(qd > 0, self.Tc_pos, np.where(qd < 0, self.Tc_neg, 0.0))
        return self.B * self.G ** 2 * qd + np.abs(self.G) * coulomb

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """tau = M qdd + C qd + G + F (n,): rnea (which includes armature * qdd) plus friction."""
        q, qd, qdd = self._vec(q, "q"), self._vec(qd, "qd"), self._vec(qdd, "qdd")
        tau = np.array(pin.rnea(self.model, self.data, q, qd, qdd), dtype=float)
        return tau + self.friction_torque(qd)

    def forward_dynamics(self, q, qd, tau) -> np.ndarray:
        """qdd = M^-1 (tau - C qd - G - F) (n,): aba (armature included) on tau minus friction."""
        q, qd, tau = self._vec(q, "q"), self._vec(qd, "qd"), self._vec(tau, "tau")
        return np.array(pin.aba(self.model, self.data, q, qd, tau - self.friction_torque(qd)), dtype=float)

    def kinetic_energy(self, q, qd) -> float:
        """Kinetic energy: links' 0.5 v_i . I_i v_i (spatial, from Pinocchio) + rotors' 0.5 G^2 Jm qd^2.

        Summed explicitly rather than with pin.computeKineticEnergy, whose treatment of armature
        changed between versions (4.1 includes it); the test checks both agree.
        """
        q, qd = self._vec(q, "q"), self._vec(qd, "qd")
        pin.forwardKinematics(self.model, self.data, q, qd)
        links = sum(0.5 * self.model.inertias[i].vtiv(self.data.v[i]) for i in range(1, self.model.njoints))
        return float(links + 0.5 * np.dot(self.armature * qd, qd))

    def potential_energy(self, q) -> float:
        """V(q) = -sum m_i g . c_i, pin.computePotentialEnergy; zero on the plane through the world
        origin perpendicular to g.  Only differences are meaningful across tools."""
        q = self._vec(q, "q")
        return float(pin.computePotentialEnergy(self.model, self.data, q))


def reference_values(ref: PinocchioRef, Q, QD, QDD, TAU=None) -> dict:
    """Pinocchio's value of every cross-checked quantity, stacked over the states (N rows each);
    forward_dynamics only when the torques TAU are given."""
    rows = {k: [] for k in ("frames", "fk", "jacobian", "mass_matrix", "coriolis", "coriolis_times_qd",
                            "gravity_torque", "friction_torque", "inverse_dynamics", "kinetic_energy",
                            "potential_energy")}
    for q, qd, qdd in zip(Q, QD, QDD):
        rows["frames"].append(ref.frames(q))
        rows["fk"].append(ref.fk(q))
        rows["jacobian"].append(ref.jacobian(q))
        rows["mass_matrix"].append(ref.mass_matrix(q))
        rows["coriolis"].append(ref.coriolis_matrix(q, qd))
        rows["coriolis_times_qd"].append(ref.coriolis_times_qd(q, qd))
        rows["gravity_torque"].append(ref.gravity_torque(q))
        rows["friction_torque"].append(ref.friction_torque(qd))
        rows["inverse_dynamics"].append(ref.inverse_dynamics(q, qd, qdd))
        rows["kinetic_energy"].append(ref.kinetic_energy(q, qd))
        rows["potential_energy"].append(ref.potential_energy(q))
    if TAU is not None:
        rows["forward_dynamics"] = [ref.forward_dynamics(q, qd, tau) for q, qd, tau in zip(Q, QD, TAU)]
    return {k: np.array(v, dtype=float) for k, v in rows.items()}
