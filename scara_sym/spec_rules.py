"""The parameter vector's names and the rules every value of a robot obeys (the bottom layer).

One set of rules, applied by the file reader (scara_sym.spec.parse_robot) and by
RobotSpec.with_params (so by Robot.with_params and Robot.with_payload too): magnitude bounds,
the sign rules of gear ratio and Coulomb friction, the motor's terms as the joint sees them, and
the physical inertia test on principal moments. Imports numpy and scara_sym.geometry_params only;
scara_sym.spec re-exports every public name.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from . import geometry_params

#: the order of one joint's dynamic parameters in the parameter vector p
LINK_PARAMS = ("m", "rx", "ry", "rz", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz", "Jm", "G", "B", "Tc_pos", "Tc_neg")
#: one joint's block of the standard (identification) parameters pi, in order, all at the link side:
#: m, m c, the inertia about the link frame's origin, G^2 Jm, G^2 B, Coulomb Fc and offset Fo
#: (scara_sym.parameters; derive/regressor.py writes the regressor's columns in this order)
STANDARD_PARAMS = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz", "Ia", "Fv", "Fc", "Fo")
#: parameters after the joints' blocks
GLOBAL_PARAMS = ("gx", "gy", "gz")

# ---------------------------------------------------------------------------------------------
# the rules: one set, applied by the file reader (parse_robot) and by RobotSpec.with_params (so by
# Robot.with_params and Robot.with_payload too)

#: Bounds on magnitudes (SI units), far beyond any real serial robot and small enough that the
#: derivation's products (m a^2, G^2 Jm, m g a, their sums over the chain) stay many orders of
#: magnitude inside the float64 range (1e308): a value beyond them is a typo or a unit mistake.
LENGTH_MAX = 1e3  # m: a, d, a prismatic joint's offset and qlim, com, base and tool translations
ANGLE_MAX = 1e4  # rad: alpha, theta, a revolute joint's offset and qlim (beyond 2 pi already warns)
MASS_MAX = 1e6  # kg
INERTIA_MAX = 1e6  # kg m^2: each entry of a link's inertia tensor, and the rotor inertia Jm
GEAR_MIN = 1e-6  # |G| >= GEAR_MIN (and G != 0)
GEAR_MAX = 1e6  # |G| <= GEAR_MAX
VISCOUS_MAX = 1e6  # N m s/rad: B
TORQUE_MAX = 1e6  # N m: Coulomb friction Tc, peak_torque
SPEED_MAX = 1e6  # rad/s: max_speed
GRAVITY_MAX = 1e3  # m/s^2, each component of gravity (about 100 g)
#: relative tolerance of the triangle inequality of the principal moments (I3 <= (I1 + I2) (1 + rtol))
TRIANGLE_RTOL = 1e-9
#: an angle beyond this (2 pi, with room for round-off) is probably in degrees: a RobotFileWarning
ANGLE_WARN = 2 * math.pi * (1 + 1e-9)

Rule = Callable[[float], "str | None"]


def _e(x: float) -> str:
    """1e6 -> '1e6', 1e-6 -> '1e-6'."""
    return f"{x:.0e}".replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")


def at_most_rule(bound: float, unit: str) -> Rule:
    def rule(v: float) -> str | None:
        return None if abs(v) <= bound else f"must be at most {_e(bound)} {unit} in magnitude"
    return rule


def non_negative_rule(bound: float, unit: str) -> Rule:
    def rule(v: float) -> str | None:
        return "must be >= 0" if v < 0 else at_most_rule(bound, unit)(v)
    return rule


def positive_rule(bound: float, unit: str) -> Rule:
    def rule(v: float) -> str | None:
        return f"must be > 0 {unit}" if not v > 0 else at_most_rule(bound, unit)(v)
    return rule


def _gear(v: float) -> str | None:
    if v == 0:
        return "the gear ratio must not be zero (use 1 for a direct drive)"
    if abs(v) < GEAR_MIN:
        return f"the gear ratio must be at least {_e(GEAR_MIN)} in magnitude"
    return None if abs(v) <= GEAR_MAX else f"the gear ratio must be at most {_e(GEAR_MAX)} in magnitude"


_TC_SIGNS = "(Tc = [Tc_pos >= 0, Tc_neg <= 0]: the friction torque for positive and negative velocity, the toolbox's signs)"


def _tc_pos(v: float) -> str | None:
    return f"must be >= 0 {_TC_SIGNS}" if v < 0 else at_most_rule(TORQUE_MAX, "N m")(v)


def _tc_neg(v: float) -> str | None:
    return f"must be <= 0 {_TC_SIGNS}" if v > 0 else at_most_rule(TORQUE_MAX, "N m")(v)


length_rule = at_most_rule(LENGTH_MAX, "m")
angle_rule = at_most_rule(ANGLE_MAX, "rad")
_inertia_entry = at_most_rule(INERTIA_MAX, "kg m^2")
gravity_rule = at_most_rule(GRAVITY_MAX, "m/s^2")

#: parameter-vector name (LINK_PARAMS, GLOBAL_PARAMS) -> (what it is, for messages; its rule: the
#: value -> None when allowed, else what is wrong). The file reader checks the same fields with them.
PARAM_RULES: dict[str, tuple[str, Rule]] = {
    "m": ("mass of link {i}", positive_rule(MASS_MAX, "kg")),
    "rx": ("centre of mass x of link {i}", length_rule),
    "ry": ("centre of mass y of link {i}", length_rule),
    "rz": ("centre of mass z of link {i}", length_rule),
    **{x: (f"inertia {x} of link {{i}}", _inertia_entry) for x in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")},
    "Jm": ("rotor inertia of joint {i}", non_negative_rule(INERTIA_MAX, "kg m^2")),
    "G": ("gear ratio of joint {i}", _gear),
    "B": ("viscous friction of joint {i}", non_negative_rule(VISCOUS_MAX, "N m s/rad")),
    "Tc_pos": ("Coulomb friction for positive velocity of joint {i}", _tc_pos),
    "Tc_neg": ("Coulomb friction for negative velocity of joint {i}", _tc_neg),
    "gx": ("gravity x", gravity_rule),
    "gy": ("gravity y", gravity_rule),
    "gz": ("gravity z", gravity_rule),
    # the geometry (geometry_params.problem adds: a length keeps its sign, qmin < qmax, prismatic limits)
    **{x: (f"length {x} of the {'D-H table' if x in 'ad' else 'joint frames'}{{i}}", length_rule) for x in "adxyz"},
    "qmin": ("lower limit of joint {i}", angle_rule), "qmax": ("upper limit of joint {i}", angle_rule),
}
assert set(PARAM_RULES) == {*LINK_PARAMS, *GLOBAL_PARAMS, *geometry_params.LENGTH_KINDS, *geometry_params.LIMIT_KINDS}


def param_problem(name: str, value: float) -> str | None:
    """What is wrong with `value` for the parameter `name` (a LINK_PARAMS or GLOBAL_PARAMS name), or None."""
    return PARAM_RULES[name][1](value)


#: the motor's terms as the joint sees them (what enters M, F): parameter -> (the product, its bound, unit, name)
_REFLECTED = {
    "Jm": (lambda b: b["G"] ** 2 * b["Jm"], INERTIA_MAX, "kg m^2", "rotor inertia at the joint, G^2 Jm"),
    "B": (lambda b: b["G"] ** 2 * b["B"], VISCOUS_MAX, "N m s/rad", "viscous friction at the joint, G^2 B"),
    "Tc_pos": (lambda b: abs(b["G"]) * b["Tc_pos"], TORQUE_MAX, "N m", "Coulomb friction at the joint, |G| Tc_pos"),
    "Tc_neg": (lambda b: -abs(b["G"]) * b["Tc_neg"], TORQUE_MAX, "N m", "Coulomb friction at the joint, |G| |Tc_neg|"),
}


def reflected_problem(block: dict) -> tuple[str, str] | None:
    """(parameter, what is wrong) when a motor term as the joint sees it (G^2 Jm, G^2 B, |G| Tc) exceeds the
    bound of that quantity (INERTIA_MAX, VISCOUS_MAX, TORQUE_MAX), else None. `block`: LINK_PARAMS name ->
    value, each already within its own bounds (so no product overflows). A motor term many orders of
    magnitude above the links' makes M and tau so ill-conditioned that forward dynamics loses its digits."""
    for name, (product, bound, unit, what) in _REFLECTED.items():
        v = product(block)
        if v > bound:
            return name, (f"the {what} = {v:.6g} {unit} must be at most {_e(bound)} {unit} "
                          f"(G = {block['G']:.10g}, {name} = {block[name]:.10g})")
    return None


def _moments(values) -> str:
    return "[" + ", ".join(f"{x:.6g}" for x in values) + "]"


def inertia_problem(inertia, point_mass_ok: bool = False) -> str | None:
    """Why the inertia tensor [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (about the centre of mass) is one no rigid
    body has, or None. The rules: positive definite (positive semi-definite when `point_mass_ok`: a point
    mass has zero inertia), and its principal moments I1 <= I2 <= I3 (the eigenvalues) satisfy the
    triangle inequality I3 <= I1 + I2 (relative tolerance TRIANGLE_RTOL), as for every rigid body
    (I1 + I2 - I3 = 2 * integral of the squared distance along the third principal axis >= 0)."""
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (float(x) for x in inertia)
    T = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
    if not np.all(np.isfinite(T)):
        return "has entries that are not finite"
    scale = float(np.abs(T).max())
    S = T / scale if scale > 0 else T  # entries of magnitude <= 1: neither the minors nor eigvalsh under/overflow
    moments = np.linalg.eigvalsh(S) * scale
    if point_mass_ok:
        if moments[0] < -1e-12 * scale:
            return (f"is not positive semi-definite (not positive definite, and not zero as a point mass's): its "
                    f"smallest principal moment is {moments[0]:.6g} kg m^2 (principal moments {_moments(moments)})")
    else:
        minors = (S[0, 0], S[0, 0] * S[1, 1] - S[0, 1] ** 2, float(np.linalg.det(S)))
        for k, m in enumerate(minors, start=1):
            if not m > 0:
                return (f"is not positive definite: its leading {k}x{k} minor is {m * scale ** k:.6g} (must be > 0); "
                        f"its principal moments are {_moments(moments)} kg m^2; the order is [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]")
    if Ixy == Iyz == Ixz == 0.0:
        # diagonal: the principal axes are the frame's, so the rule can name them
        diag, names = (Ixx, Iyy, Izz), ("Ixx", "Iyy", "Izz")
        r = max(range(3), key=lambda i: diag[i])
        p, q = (r + 1) % 3, (r + 2) % 3
        if diag[r] > (diag[p] + diag[q]) * (1 + TRIANGLE_RTOL):
            return (f"breaks the triangle inequality {names[p]} + {names[q]} >= {names[r]}: {diag[p]:g} + {diag[q]:g} = "
                    f"{diag[p] + diag[q]:g} < {diag[r]:g} (short by {diag[r] - diag[p] - diag[q]:.3g} kg m^2); no rigid "
                    f"body has such principal moments")
        return None
    I1, I2, I3 = (float(x) for x in moments)
    if I3 > (I1 + I2) * (1 + TRIANGLE_RTOL):
        return (f"has principal moments (eigenvalues) {_moments(moments)} kg m^2 that break the triangle inequality "
                f"I1 + I2 >= I3: {I1:.6g} + {I2:.6g} = {I1 + I2:.6g} < {I3:.6g}, the largest principal moment exceeds the "
                f"sum of the other two by {I3 - I1 - I2:.3g} kg m^2; no rigid body has such an inertia")
    return None
