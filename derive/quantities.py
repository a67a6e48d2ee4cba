"""The table of quantities: every Function the derivation produces, written down once.

    QUANTITIES                      # the rows, in the order the Functions are built and written
    quantity("inverse_dynamics")    # one row by name ("fk_p", a parametric variant, finds "fk")
    rows(closed_form_ik=True)       # the rows a robot has (the SCARA family adds "ik")

A row gives a quantity's name, its inputs and outputs (name, shape rule in the joint count n,
unit, meaning), one line of purpose and its equation. Its readers: derive/pipeline.py (one
closed form per row that has a builder; a row without one, or one without a row, is an error),
derive/python_writer.py (the generated module's SIGNATURES and the builders' docstrings),
derive/c_writer.py (the embedded header's documentation), derive/equations.py (headings and the
list of Functions) and scara_sym/robot.py (which Functions the Robot methods wrap and the shapes
they return). Every Function also has a parametric variant, named with PARAMETRIC_SUFFIX, taking
the parameter vector p as its last input (PARAMETER).

Shapes are tuples of dimensions: a number, "n" (the joint count), "n+1", "14n", "p" (the
length of the parameter vector) or "b" (the robot's count of base parameters, known once derived:
the generated module's BASE_PARAMETERS). () is a scalar, ("n",) a vector, ("n", "n") a matrix; a CasADi
Function holds a vector as an r x 1 and a scalar as a 1 x 1 matrix. An argument with `split` is one
Function output per leading index (link_frames: T0 ... Tn, each 4 x 4), stacked by the Robot method.

Units: `kind` names a per-joint unit in the spec's vocabulary (Joint.unit(kind),
RobotSpec.units(kind): position, velocity, acceleration, effort, ...); `unit` is a fixed one
("m", "J"). Plain Python: the runtime imports it at load time, without sympy or casadi.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

#: the name of a Function's parametric variant: name + PARAMETRIC_SUFFIX
PARAMETRIC_SUFFIX = "_p"

_DIM = re.compile(r"(\d*)n(?:\+(\d+))?|p|b")


def dimension(d: int | str, n: int, n_params: int | None = None, n_base: int | None = None) -> int:
    """A shape rule's dimension for a robot of n joints (n_params parameters, n_base base parameters):
    4, "n", "n+1", "14n" (a multiple of n, plus a number if wanted: "10n+3"), "p", "b"."""
    if isinstance(d, int):
        return d
    m = _DIM.fullmatch(d) if isinstance(d, str) else None
    if m is None:
        raise ValueError(f"not a dimension rule: {d!r} (a number, 'n', 'kn', 'kn+m', 'p' or 'b')")
    if d == "b":
        if n_base is None:
            raise ValueError("the dimension 'b' needs the robot's count of base parameters")
        return n_base
    if d == "p":
        if n_params is None:
            raise ValueError("the dimension 'p' needs the length of the parameter vector")
        return n_params
    return int(m.group(1) or 1) * n + int(m.group(2) or 0)


def joint_units(spec, kind: str) -> str:
    """Each joint's unit of `kind` (RobotSpec.units) as text: "1: rad, 2: rad, 3: m, 4: rad"."""
    return ", ".join(f"{j + 1}: {u}" for j, u in enumerate(spec.units(kind)))


@dataclass(frozen=True)
class Arg:
    """One input or output of a quantity: name, shape rule, meaning and unit.

    kind: a per-joint unit (Joint.unit(kind)); unit: a fixed one; neither: dimensionless or told
    in `doc`. index: the letters of a matrix's (row, column) in its documentation (default: i, j
    for a dimension in n, r, c otherwise)."""

    name: str
    shape: tuple
    doc: str
    kind: str = ""
    unit: str = ""
    split: bool = False
    index: tuple = ()

    def shape_for(self, n: int, n_params: int | None = None, n_base: int | None = None) -> tuple[int, ...]:
        """The numpy shape for one configuration of an n-joint robot (a split argument: stacked)."""
        return tuple(dimension(d, n, n_params, n_base) for d in self.shape)

    def names(self, n: int) -> list[str]:
        """The Function's argument names: [name], or name0 ... name{k-1} when split."""
        if not self.split:
            return [self.name]
        return [f"{self.name}{i}" for i in range(dimension(self.shape[0], n))]

    def entry_shape(self, n: int, n_params: int | None = None, n_base: int | None = None) -> tuple[int, ...]:
        """The numpy shape of each Function argument it stands for (a split argument: one slice)."""
        shape = self.shape_for(n, n_params, n_base)
        return shape[1:] if self.split else shape

    def casadi_shape(self, n: int, n_params: int | None = None, n_base: int | None = None) -> tuple[int, int]:
        """(rows, columns) of each Function argument it stands for: a vector r x 1, a scalar 1 x 1."""
        shape = self.entry_shape(n, n_params, n_base)
        return (shape + (1, 1))[:2] if len(shape) < 2 else shape

    def letters(self) -> tuple[str, str]:
        """(row, column) index letters of a matrix argument's documentation."""
        if self.index:
            return self.index
        rows, cols = self.shape[-2:]
        return ("i" if rows == "n" else "r", "j" if cols == "n" else "c")

    def units(self, spec) -> str:
        """The unit as text for a robot: per joint "1: rad, 2: rad, 3: m, 4: rad", or the fixed unit."""
        return joint_units(spec, self.kind) if self.kind else self.unit


@dataclass(frozen=True)
class Quantity:
    """One row of the table: a quantity the derivation produces as a CasADi Function.

    title: its heading in equations.md; doc: one line of purpose; formula: the equation (plain
    text); note: what else a caller must know. method: a Robot method of the same name wraps it.
    builder: derive/pipeline.py holds its closed form (False: the generated module composes it
    from other rows: forward dynamics from M and the inverse dynamics, the base regressor from the
    regressor's columns). closed_form_ik: only for chains with a closed-form IK (the SCARA family)."""

    name: str
    title: str
    doc: str
    formula: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    note: str = ""
    method: bool = True
    builder: bool = True
    closed_form_ik: bool = False

    def summary(self) -> str:
        """One line: purpose, then the equation."""
        return f"{self.doc}: {self.formula}" if self.formula else self.doc

    def input_names(self, n: int, parametric: bool = False) -> list[str]:
        return [nm for a in self.inputs for nm in a.names(n)] + ([PARAMETER.name] if parametric else [])

    def output_names(self, n: int) -> list[str]:
        return [nm for a in self.outputs for nm in a.names(n)]

    def output_shapes(self, n: int, n_base: int | None = None) -> list[tuple[int, ...]]:
        """The numpy shape of each Function output for one configuration (what a Robot method returns
        before a split output is stacked): every n, so a 1x1 M of a one-joint robot is still (1, 1)."""
        return [a.entry_shape(n, n_base=n_base) for a in self.outputs for _ in a.names(n)]


_q = Arg("q", ("n",), "joint positions", kind="position")
_qd = Arg("qd", ("n",), "joint velocities", kind="velocity")
_qdd = Arg("qdd", ("n",), "joint accelerations", kind="acceleration")
_tau = Arg("tau", ("n",), "joint torques/forces at the link side", kind="effort")
_POSE = ("homogeneous pose, T[3] = T[7] = T[11] = 0, T[15] = 1: rotation columns T[0..2], T[4..6], T[8..10], "
         "position x, y, z T[12], T[13], T[14]")

#: the parameter vector, last input of every parametric variant (RobotSpec.param_names() order)
PARAMETER = Arg("p", ("p",), "the parameter vector, in PARAM_NAMES order (15 per link, gravity, then the lengths and limits)")

QUANTITIES: tuple[Quantity, ...] = (
    Quantity("fk", "Tool pose", "Tool pose in the world frame",
             "T(q) = base T_01 ... T_{n-1,n} tool",
             (_q,), (Arg("T", (4, 4), _POSE, unit="m"),)),
    Quantity("link_frames", "Link frames",
             "World pose of each link frame 0..n (0: the base, n: the last link, no tool)",
             "T_i(q) = base T_01 ... T_{i-1,i}",
             (_q,), (Arg("T", ("n+1", 4, 4), "pose of link frame i (T0: the base), laid out as fk's T", unit="m",
                         split=True),)),
    Quantity("jacobian", "Geometric Jacobian", "Geometric Jacobian of the tool point in the world frame",
             "[v; omega] = J(q) qd",
             (_q,), (Arg("J", (6, "n"), "rows 0-2 linear velocity v (m/s), rows 3-5 angular velocity omega (rad/s), "
                         "per unit joint rate"),)),
    Quantity("mass_matrix", "Mass matrix", "Joint-space inertia, symmetric positive definite, rotor inertia included",
             "M(q) = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i + diag(G^2 Jm)",
             (_q,), (Arg("M", ("n", "n"), "mass matrix", unit="kg m^2 between revolute joints, kg m between a "
                         "revolute and a prismatic one, kg between prismatic ones"),)),
    Quantity("coriolis", "Coriolis and centrifugal terms", "Coriolis/centrifugal matrix from the Christoffel "
             "symbols of M",
             "C(q, qd)_kj = sum_i Gamma_kij qd_i",
             (_q, _qd), (Arg("C", ("n", "n"), "Coriolis/centrifugal matrix; C qd is the velocity torque, in the "
                             "units of tau"),),
             note="dM/dt - 2C is skew-symmetric"),
    Quantity("gravity_torque", "Gravity", "Gravity torque",
             "G(q) = dV/dq",
             (_q,), (Arg("G", ("n",), "gravity torque", kind="effort"),)),
    Quantity("friction_torque", "Friction", "Friction torque the motor adds, at the link side",
             "F(qd) = B G^2 qd + |G| Tc(sign qd)",
             (_qd,), (Arg("F", ("n",), "friction torque", kind="effort"),),
             note="Tc(sign qd) is Tc_pos for qd > 0, Tc_neg for qd < 0, 0 at rest"),
    Quantity("inverse_dynamics", "Inverse dynamics", "Inverse dynamics at the link side of the gearbox",
             "tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd)",
             (_q, _qd, _qdd), (_tau,)),
    Quantity("forward_dynamics", "Forward dynamics", "Forward dynamics, by an LDL^T factorisation of M (no inverse "
             "formed)",
             "qdd = M^-1 (tau - C qd - G - F)",
             (_q, _qd, _tau), (_qdd,), builder=False),
    Quantity("kinetic_energy", "Kinetic energy", "Kinetic energy, rotors included",
             "KE = qd^T M qd / 2",
             (_q, _qd), (Arg("KE", (), "kinetic energy", unit="J"),)),
    Quantity("potential_energy", "Potential energy", "Potential energy of gravity, zero at the world origin",
             "PE = -sum_i m_i g . p_ci",
             (_q,), (Arg("PE", (), "potential energy", unit="J"),)),
    Quantity("regressor", "Regressor", "Joint torques as a linear function of the 14 standard parameters of each "
             "joint (scara_sym.parameters: m, m c, inertia about the link frame's origin, G^2 Jm, G^2 B, Fc, Fo)",
             "tau = Y(q, qd, qdd) pi",
             (_q, _qd, _qdd), (Arg("Y", ("n", "14n"), "regressor: column k is the torque of joint i per unit of "
                                   "standard parameter k (m1, mx1, ..., Fo1, m2, ...), in the units of tau per unit "
                                   "of that parameter", index=("i", "k")),),
             note="Y depends on the geometry and gravity only; with pi = standard_parameters it is the inverse "
                  "dynamics (exact Coulomb term: Fc sign(qd) + Fo [qd != 0])"),
    Quantity("base_regressor", "Base regressor", "The regressor's columns of the base parameters, the minimal "
             "combinations of the standard parameters the torques determine",
             "tau = Y_b(q, qd, qdd) pi_b, pi_b = matrix pi",
             (_q, _qd, _qdd), (Arg("Yb", ("n", "b"), "base regressor: column k is the torque of joint i per unit of "
                                   "base parameter k (BASE_PARAMETERS names, expressions and matrix)",
                                   index=("i", "k")),),
             note="valid for gravity with the robot file's zero components (the base parameters are derived for "
                  "that pattern); the generated module takes the columns BASE_PARAMETERS['kept'] of the regressor",
             builder=False),
    Quantity("ik", "Inverse kinematics", "Closed-form inverse kinematics of a SCARA pose, both elbow branches",
             "cos B = (|w|^2 - l1^2 - l2^2) / (2 l1 l2), elbow angle B = +-acos(cos B)",
             (Arg("pose", (4,), "x, y, z of the tool point and yaw = atan2(T[1], T[0]) of the tool frame",
                  unit="m, m, m, rad"),),
             (Arg("q", ("n", 2), "column k = elbow branch k (0: elbow angle +acos c, 1: -acos c)", kind="position",
                  index=("i", "k")),
              Arg("c", (), "cosine of the elbow angle before clamping: |c| > 1 means out of reach (the branches are "
                  "computed with c clamped to [-1, 1])"),
              Arg("r", (), "distance of the wrist point from the first axis", unit="m")),
             note="no joint-limit check, angles not wrapped", method=False, closed_form_ik=True),
)

_BY_NAME = {q.name: q for q in QUANTITIES}


def quantity(name: str) -> Quantity:
    """The row of a Function by its name (a parametric variant "fk_p" gives fk's row); KeyError if none."""
    row = _BY_NAME.get(name)
    if row is None and name.endswith(PARAMETRIC_SUFFIX):
        row = _BY_NAME.get(name[:-len(PARAMETRIC_SUFFIX)])
    if row is None:
        raise KeyError(f"no quantity {name!r} in the table (derive/quantities.py); the quantities are "
                       f"{', '.join(_BY_NAME)}")
    return row


def rows(closed_form_ik: bool) -> tuple[Quantity, ...]:
    """The rows a robot has, in table order: the SCARA family (closed_form_ik) adds ik."""
    return tuple(q for q in QUANTITIES if closed_form_ik or not q.closed_form_ik)


def methods() -> tuple[Quantity, ...]:
    """The rows a Robot method of the same name wraps."""
    return tuple(q for q in QUANTITIES if q.method)
