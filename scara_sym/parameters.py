"""The standard dynamic parameters pi of a robot: the vector the dynamics are linear in (model layer).

    pi = standard_parameters(spec)           # (14 n,) numpy, STANDARD_PARAMS per joint
    spec2 = spec_from_standard(spec, pi2)    # the robot with those parameters (checked physical)

Per joint j = 1..n, all at the link side (docs/conventions.md, "The standard parameters"):

    m_j, mx_j, my_j, mz_j                      mass and first moments m c (c: the centre of mass
                                               in link frame j, from its origin)
    Ixx_j, Ixy_j, Ixz_j, Iyy_j, Iyz_j, Izz_j   inertia about link frame j's ORIGIN, frame-j axes:
                                               I_o = I_c + m (c.c 1 - c c^T)
    Ia_j                                       rotor inertia at the link side, G^2 Jm
    Fv_j                                       viscous friction, G^2 B        (tau += Fv qd)
    Fc_j, Fo_j                                 Coulomb friction and its offset:
                                               tau += Fc sign(qd) + Fo [qd != 0]

The robot file's asymmetric Coulomb friction maps exactly: |G| Tc_pos = Fc + Fo, |G| Tc_neg = Fo - Fc.
Inverse dynamics is linear in pi: tau = Y(q, qd, qdd) pi (`Robot.regressor`). `BaseParameters`
describes the minimal combinations pi_b = matrix @ pi that the torques determine
(`Robot.base_parameters`, derived exactly in derive/base_parameters.py).

Model layer: imports only scara_sym.errors, scara_sym.spec and numpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, RobotFileError
from .spec import LINK_PARAMS, STANDARD_PARAMS, RobotSpec, inertia_problem

#: the inertial (rigid-body) entries of a block: the first ten
INERTIAL_PARAMS = STANDARD_PARAMS[:10]
#: what each entry is, for messages and documentation
STANDARD_MEANING = {
    "m": "mass [kg]", "mx": "first moment m c_x [kg m]", "my": "first moment m c_y [kg m]",
    "mz": "first moment m c_z [kg m]", "Ixx": "inertia about the link frame's origin, xx [kg m^2]",
    "Ixy": "inertia about the origin, xy [kg m^2]", "Ixz": "inertia about the origin, xz [kg m^2]",
    "Iyy": "inertia about the origin, yy [kg m^2]", "Iyz": "inertia about the origin, yz [kg m^2]",
    "Izz": "inertia about the origin, zz [kg m^2]", "Ia": "rotor inertia at the link side G^2 Jm [kg m^2 or kg]",
    "Fv": "viscous friction at the link side G^2 B", "Fc": "Coulomb friction |G| (Tc_pos - Tc_neg) / 2",
    "Fo": "Coulomb offset |G| (Tc_pos + Tc_neg) / 2",
}
#: relative tolerance of the Coulomb condition Fc >= |Fo| (round-off of the map from Tc_pos, Tc_neg)
COULOMB_RTOL = 1e-12


def standard_names(n: int) -> tuple[str, ...]:
    """The 14 n names of pi: "m1", "mx1", ..., "Fo1", "m2", ... (joint index 1-based)."""
    return tuple(f"{p}{j + 1}" for j in range(n) for p in STANDARD_PARAMS)


def _skew_parallel(m: float, c: np.ndarray) -> np.ndarray:
    """m (c.c 1 - c c^T): the parallel-axis term from the centre of mass to the origin."""
    return m * (float(c @ c) * np.eye(3) - np.outer(c, c))


def _tensor(Ixx, Iyy, Izz, Ixy, Iyz, Ixz) -> np.ndarray:
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]], dtype=float)


def standard_parameters(spec: RobotSpec) -> np.ndarray:
    """pi of `spec`: (14 n,) float64, STANDARD_PARAMS per joint (see the module docstring)."""
    out = []
    for j in spec.joints:
        m, c = float(j.mass), np.asarray(j.com, dtype=float)
        I_o = _tensor(*j.inertia) + _skew_parallel(m, c)
        mo, g = j.motor, abs(float(j.motor.G))
        out += [m, *(m * c), I_o[0, 0], I_o[0, 1], I_o[0, 2], I_o[1, 1], I_o[1, 2], I_o[2, 2],
                mo.G ** 2 * mo.Jm, mo.G ** 2 * mo.B, g * (mo.Tc[0] - mo.Tc[1]) / 2, g * (mo.Tc[0] + mo.Tc[1]) / 2]
    return np.array(out, dtype=float)


def spec_from_standard(spec: RobotSpec, pi, context: str = "spec_from_standard") -> RobotSpec:
    """The robot `spec` with the dynamic parameters of the standard vector `pi` (14 n numbers): the
    inverse of `standard_parameters` (geometry, gear ratios, limits and gravity stay those of spec).

    m, c = (m c) / m, I_c = I_o - m (c.c 1 - c c^T), Jm = Ia / G^2, B = Fv / G^2,
    Tc_pos = (Fc + Fo) / |G|, Tc_neg = (Fo - Fc) / |G|. Raises InputError for a vector of the
    wrong length or with non-finite entries, RobotFileError (naming `context`, the joint, the
    parameter and its value) when the parameters are not physical: m > 0, I_c positive definite
    with the triangle inequality, Ia >= 0, Fv >= 0, Fc >= |Fo|; then the reader's own bounds
    (RobotSpec.with_params)."""
    n = spec.n
    try:
        v = np.asarray(pi, dtype=float)
    except (TypeError, ValueError) as e:
        raise InputError(f"{context}: pi must be numbers ({e})") from None
    if v.shape != (len(STANDARD_PARAMS) * n,):
        raise InputError(f"{context}: pi must have shape ({len(STANDARD_PARAMS) * n},) "
                         f"({len(STANDARD_PARAMS)} standard parameters per joint for {n} joints), got shape {v.shape}")
    names = standard_names(n)
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        raise InputError(f"{context}: pi is not finite at element {bad[0]} ({names[bad[0]]} = {v[bad[0]]})")
    k = len(STANDARD_PARAMS)
    p = list(spec.params())
    kp = len(LINK_PARAMS)
    for i, joint in enumerate(spec.joints):
        b = dict(zip(STANDARD_PARAMS, v[i * k:(i + 1) * k]))
        where = f"joint {i + 1} ({joint.name})"
        if not b["m"] > 0:
            raise RobotFileError(f"{context}: m{i + 1} = {b['m']:.10g} of {where} must be > 0 kg (a link's mass)")
        c = np.array([b["mx"], b["my"], b["mz"]]) / b["m"]
        I_o = _tensor(b["Ixx"], b["Iyy"], b["Izz"], b["Ixy"], b["Iyz"], b["Ixz"])
        I_c = I_o - _skew_parallel(b["m"], c)
        inertia = (I_c[0, 0], I_c[1, 1], I_c[2, 2], I_c[0, 1], I_c[1, 2], I_c[0, 2])
        problem = inertia_problem(inertia)
        if problem:
            raise RobotFileError(f"{context}: the inertia of link {i + 1} ({joint.name}) about its centre of mass, "
                                 f"I_c = I_o - m (c.c 1 - c c^T) = [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] = "
                                 f"{[float(f'{x:.6g}') for x in inertia]} kg m^2 (c = {[float(f'{x:.6g}') for x in c]} m), "
                                 f"{problem}")
        for name in ("Ia", "Fv"):
            if b[name] < 0:
                raise RobotFileError(f"{context}: {name}{i + 1} = {b[name]:.10g} of {where} must be >= 0 "
                                     f"({STANDARD_MEANING[name]})")
        if b["Fc"] < abs(b["Fo"]) * (1 - COULOMB_RTOL):
            raise RobotFileError(f"{context}: Fc{i + 1} = {b['Fc']:.10g} of {where} must be at least |Fo{i + 1}| = "
                                 f"{abs(b['Fo']):.10g} (short by {abs(b['Fo']) - b['Fc']:.3g}): Coulomb friction must "
                                 f"oppose the motion in both directions (|G| Tc_pos = Fc + Fo >= 0, "
                                 f"|G| Tc_neg = Fo - Fc <= 0)")
        G = float(joint.motor.G)
        g = abs(G)
        block = dict(zip(LINK_PARAMS, p[i * kp:(i + 1) * kp]))
        block.update(m=b["m"], rx=c[0], ry=c[1], rz=c[2], Ixx=inertia[0], Iyy=inertia[1], Izz=inertia[2],
                     Ixy=inertia[3], Iyz=inertia[4], Ixz=inertia[5], Jm=b["Ia"] / G ** 2, B=b["Fv"] / G ** 2,
                     Tc_pos=max(0.0, (b["Fc"] + b["Fo"]) / g), Tc_neg=min(0.0, (b["Fo"] - b["Fc"]) / g))
        p[i * kp:(i + 1) * kp] = [block[x] for x in LINK_PARAMS]
    return spec.with_params(p, context=context)


@dataclass(frozen=True, eq=False)
class BaseParameters:
    """The base parameters of a robot: the b combinations pi_b = matrix @ pi of the standard
    parameters that the joint torques determine (tau = Y pi = Y_b pi_b), derived exactly.

    names: b readable names (the standard parameter a combination is kept under, with "R" when
    others are regrouped into it: "Izz1R"); expressions: each as sympy-parsable text in the
    standard names and the robot's geometry symbols (a1, d3, ... of equations.md; gravity gx, gy,
    gz only where a combination needs it); latex: the same in LaTeX; matrix: (b, 14 n) at this
    robot's geometry; standard_names: the 14 n names of pi; identifiable: (14 n,) bool, the
    standard parameters that enter some base parameter; geometry: the symbols' values (m);
    needs_motion: the joints (1-based) whose Coulomb offset Fo is regrouped with the constant gravity
    force along it: tau = Y_b pi_b holds there only while qd_j != 0 (the base parameters are those
    of moving states, where [qd_j != 0] = 1; at rest only static samples separate the two)."""

    names: tuple[str, ...]
    expressions: tuple[str, ...]
    latex: tuple[str, ...]
    matrix: np.ndarray
    standard_names: tuple[str, ...]
    identifiable: np.ndarray
    geometry: tuple[tuple[str, float], ...] = ()
    needs_motion: tuple[int, ...] = ()

    def __post_init__(self):
        b, k = len(self.names), len(self.standard_names)
        if self.matrix.shape != (b, k) or len(self.expressions) != b or len(self.latex) != b:
            raise ValueError(f"BaseParameters: {b} names, {len(self.expressions)} expressions, {len(self.latex)} "
                             f"latex forms and a matrix of shape {self.matrix.shape} (expected ({b}, {k}))")
        self.matrix.setflags(write=False)
        self.identifiable.setflags(write=False)

    def __len__(self) -> int:
        return len(self.names)

    def values(self, pi) -> np.ndarray:
        """pi_b = matrix @ pi for a standard vector pi (14 n,) or a stack (N, 14 n) -> (b,) or (N, b)."""
        pi = np.asarray(pi, dtype=float)
        if pi.shape[-1:] != (len(self.standard_names),):
            raise InputError(f"BaseParameters.values: pi must end in {len(self.standard_names)} standard "
                             f"parameters, got shape {pi.shape}")
        return pi @ self.matrix.T

    def table(self) -> str:
        """name = expression, one base parameter per line."""
        width = max((len(nm) for nm in self.names), default=0)
        return "\n".join(f"{nm:<{width}} = {ex}" for nm, ex in zip(self.names, self.expressions))


def gravity_pattern(spec: RobotSpec) -> tuple[bool, ...]:
    """Which gravity components are non-zero: the base parameters hold for every gravity of this pattern."""
    return tuple(g != 0.0 and math.isfinite(g) for g in spec.gravity)


__all__ = ["STANDARD_PARAMS", "INERTIAL_PARAMS", "STANDARD_MEANING", "BaseParameters", "standard_names",
           "standard_parameters", "spec_from_standard", "gravity_pattern"]
