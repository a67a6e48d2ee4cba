"""The robot model: a TOML robot file read into an immutable, validated RobotSpec (the bottom layer).

The model (`RobotSpec`) is what every later stage reads: the derivation, the generated code and
the runtime. Reading a file parses TOML data only (``tomllib``); nothing in it is evaluated.
This module imports neither sympy nor casadi (numpy only), so the runtime can use it cheaply; of
the project it imports only scara_sym.errors. derive/ and the runtime import it, never the other
way round. (`scara_sym.derive.robot_file`, its former home, re-exports the public names.)

Conventions (see docs/conventions.md): SI units; D-H rows in the file's convention (``modified``:
the row of joint i carries alpha_{i-1}, a_{i-1}, d_i, theta_i; ``standard``: alpha_i, a_i, d_i,
theta_i); revolute theta_i = q_i + offset_i, prismatic d_i = q_i + offset_i; or general joint
frames (``frames``, URDF's meaning: per joint ``origin = { xyz, rpy }``, the joint frame in its
parent link's frame, and a unit ``axis``; T_{i-1,i} = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) Motion(axis,
q + offset)); inertia about the centre of mass in the link frame, ordered [Ixx, Iyy, Izz, Ixy, Iyz,
Ixz] (given in axes rotated by ``inertia_rpy`` when the file says so).
"""
from __future__ import annotations

import difflib
import hashlib
import keyword
import math
import re
import tomllib
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from .errors import RobotFileError, RobotFileWarning
from . import geometry_params
from .spec_rules import (  # noqa: F401 (re-exported: the model's names and rules)
    ANGLE_MAX, ANGLE_WARN, GEAR_MAX, GEAR_MIN, GLOBAL_PARAMS, GRAVITY_MAX, INERTIA_MAX, LENGTH_MAX,
    LINK_PARAMS, MASS_MAX, PARAM_RULES, Rule, SPEED_MAX, STANDARD_PARAMS, TORQUE_MAX, TRIANGLE_RTOL,
    VISCOUS_MAX, angle_rule, at_most_rule, gravity_rule, inertia_problem, length_rule,
    non_negative_rule, param_problem, positive_rule, reflected_problem)

IDENTITY4 = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0))



@dataclass(frozen=True)
class Motor:
    """Motor and gearbox of one joint, as the MATLAB toolbox defines them.

    Jm: rotor inertia [kg m^2] at the motor shaft. G: gear ratio (motor rad per joint rad, or per
    metre for a prismatic joint). B: viscous friction [N m s/rad] at the motor shaft.
    Tc: Coulomb friction [N m] at the motor shaft for positive and negative velocity
    (Tc_neg <= 0). peak_torque [N m] and max_speed [rad/s] are the motor's limits at its shaft.
    """

    Jm: float = 0.0
    G: float = 1.0
    B: float = 0.0
    Tc: tuple[float, float] = (0.0, 0.0)
    peak_torque: float = math.inf
    max_speed: float = math.inf

    @property
    def joint_torque_limit(self) -> float:
        """Peak torque (or force) at the link side of the gearbox: peak_torque * |G|."""
        return self.peak_torque * abs(self.G)

    @property
    def joint_speed_limit(self) -> float:
        """Largest joint speed the motor allows: max_speed / |G|."""
        return self.max_speed / abs(self.G)


@dataclass(frozen=True)
class Frame:
    """A general joint frame (URDF's meaning): the joint frame in its parent link's frame is
    Trans(xyz) Rz(rpy[2]) Ry(rpy[1]) Rx(rpy[0]); the joint turns about (or slides along) the unit
    `axis`, given in that joint frame; the link it moves has the joint frame (after the motion) as its frame."""

    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)


def rpy_matrix(rpy) -> np.ndarray:
    """The 3x3 rotation of URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp_, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                     [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                     [-sp_, cp * sr, cp * cr]])


#: the one vocabulary of per-joint units, by joint type (every label the toolkit prints comes from here:
#: Joint.unit(kind), RobotSpec.units(kind))
UNIT_KINDS = ("position", "velocity", "acceleration", "jerk", "effort", "stiffness", "damping")
JOINT_UNITS = {
    "revolute": dict(zip(UNIT_KINDS, ("rad", "rad/s", "rad/s^2", "rad/s^3", "N m", "N m/rad", "N m s/rad"))),
    "prismatic": dict(zip(UNIT_KINDS, ("m", "m/s", "m/s^2", "m/s^3", "N", "N/m", "N s/m"))),
}


@dataclass(frozen=True)
class Joint:
    """One joint and the link it moves, with that link's inertial parameters in its frame (the D-H
    frame, or the joint frame of a general `frame`; alpha, a, d, theta are 0 for a general joint)."""

    name: str
    type: str  # "revolute" or "prismatic"
    alpha: float
    a: float
    d: float  # constant part for a revolute joint; unused (0) for a prismatic one
    theta: float  # constant part for a prismatic joint; unused (0) for a revolute one
    offset: float
    qlim: tuple[float, float]
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]
    motor: Motor = field(default_factory=Motor)
    frame: Frame | None = None  # a general joint frame (convention "frames"); None for a D-H row

    @property
    def letter(self) -> str:
        return "R" if self.type == "revolute" else "P"

    def unit(self, kind: str) -> str:
        """This joint's SI unit of `kind`: one of UNIT_KINDS ("position", "velocity",
        "acceleration", "jerk", "effort", "stiffness", "damping"), e.g. "rad/s" or "m/s"."""
        try:
            return JOINT_UNITS[self.type][kind]
        except KeyError:
            raise KeyError(f"no unit {kind!r} for a {self.type} joint; the kinds are {', '.join(UNIT_KINDS)}") from None

    def params(self) -> tuple[float, ...]:
        """This joint's block of the parameter vector, in the order of LINK_PARAMS."""
        m = self.motor
        return (self.mass, *self.com, *self.inertia, m.Jm, m.G, m.B, m.Tc[0], m.Tc[1])


@dataclass(frozen=True)
class RobotSpec:
    """A validated serial robot. Immutable: derive variants with `dataclasses.replace`."""

    name: str
    convention: str  # "modified" or "standard" (D-H rows), or "frames" (general joint frames)
    joints: tuple[Joint, ...]
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    base: tuple[tuple[float, ...], ...] = IDENTITY4
    tool: tuple[tuple[float, ...], ...] = IDENTITY4
    description: str = ""
    source: str = "<memory>"  # where it was read from, for messages
    text_sha256: str = ""  # hash of the file's bytes ("" when built in memory)

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def joint_types(self) -> str:
        return "".join(j.letter for j in self.joints)

    @property
    def convention_text(self) -> str:
        """"modified D-H", "standard D-H" or "general joint frames", for messages and headings."""
        return "general joint frames" if self.convention == "frames" else f"{self.convention} D-H"

    def units(self, kind: str) -> tuple[str, ...]:
        """Each joint's unit of `kind` (UNIT_KINDS), e.g. units("effort") -> ("N m", "N m", "N", "N m")."""
        return tuple(j.unit(kind) for j in self.joints)

    def params(self) -> tuple[float, ...]:
        """The parameter vector p: each joint's LINK_PARAMS block, gravity, the geometry (geometry_params)."""
        out: list[float] = []
        for j in self.joints:
            out.extend(j.params())
        out.extend(self.gravity)
        out.extend(geometry_params.values(self.convention, self.joints))
        return tuple(out)

    def param_names(self) -> tuple[str, ...]:
        """Names of p: m_1 ... Tc_neg_n, gx, gy, gz, the lengths (a_1, d_1, ...), qmin_1, qmax_1, ..."""
        return self.dynamic_param_names() + tuple(geometry_params.names(self.convention, self.joints))

    def dynamic_param_names(self) -> tuple[str, ...]:
        """The first 15 n + 3 names of p: the joints' LINK_PARAMS blocks and gravity."""
        names = [f"{p}_{i + 1}" for i in range(self.n) for p in LINK_PARAMS]
        return tuple(names + list(GLOBAL_PARAMS))

    def with_params(self, p, context: str = "with_params") -> "RobotSpec":
        """The same robot with the parameters of vector p (param_names order; or only its first 15 n + 3
        dynamic entries, the geometry kept), validated by the rules the file reader applies (PARAM_RULES,
        inertia_problem, reflected_problem; lengths non-zero with the file's sign, qmin < qmax); a failure
        raises RobotFileError naming `context`, the parameter (e.g. "Jm_1"), its value and the rule."""
        try:
            p = [float(x) for x in p]
        except (TypeError, ValueError) as e:
            raise RobotFileError(f"{context}: the parameter vector must be numbers ({e})") from None
        k = len(LINK_PARAMS)
        names = self.param_names()
        n_dyn = k * self.n + len(GLOBAL_PARAMS)
        if len(p) == n_dyn:
            p = p + list(self.params()[n_dyn:])
        if len(p) != len(names):
            raise RobotFileError(f"{context}: a parameter vector of {len(names)} numbers ({k} per joint for {self.n} "
                                 f"joints, gx, gy, gz, {len(names) - n_dyn} of the geometry) is expected, got {len(p)}")
        old = dict(zip(names, self.params()))
        for idx, (name, v) in enumerate(zip(names, p)):
            base = LINK_PARAMS[idx % k] if idx < k * self.n else geometry_params.kind(name) if idx >= n_dyn else name
            i = idx // k if idx < k * self.n else int(name.rsplit("_", 1)[1]) - 1 if base in ("qmin", "qmax") else -1
            what = PARAM_RULES[base][0].format(i=f"{i + 1} ({self.joints[i].name})" if i >= 0 else "")
            problem = "is not a finite number" if not math.isfinite(v) else param_problem(base, v)
            if problem:
                raise RobotFileError(f"{context}: {name} = {v:.10g} {problem} ({what})")
        new = dict(zip(names[n_dyn:], p[n_dyn:]))
        if problem := geometry_params.problem(self.joints, old, new, length_rule):
            raise RobotFileError(f"{context}: {problem}")
        joints = []
        for i, j in enumerate(self.joints):
            b = dict(zip(LINK_PARAMS, p[i * k:(i + 1) * k]))
            inertia = (b["Ixx"], b["Iyy"], b["Izz"], b["Ixy"], b["Iyz"], b["Ixz"])
            problem = inertia_problem(inertia)
            if problem:
                labels = ", ".join(f"{x}_{i + 1}" for x in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"))
                raise RobotFileError(f"{context}: the inertia of link {i + 1} ({j.name}), [{labels}] = "
                                     f"{list(inertia)}, {problem}")
            reflected = reflected_problem(b)
            if reflected:
                raise RobotFileError(f"{context}: {reflected[0]}_{i + 1} of joint {i + 1} ({j.name}): {reflected[1]}")
            motor = replace(j.motor, Jm=b["Jm"], G=b["G"], B=b["B"], Tc=(b["Tc_pos"], b["Tc_neg"]))
            joints.append(replace(j, mass=b["m"], com=(b["rx"], b["ry"], b["rz"]), inertia=inertia, motor=motor))
        joints = list(geometry_params.with_geometry(self.convention, joints, new))
        gravity = tuple(p[k * self.n:n_dyn])
        return replace(self, joints=tuple(joints), gravity=gravity)  # type: ignore[arg-type]

    def without_motors(self) -> "RobotSpec":
        """The same robot with rotor inertia and friction removed (rigid-body only)."""
        joints = tuple(replace(j, motor=replace(j.motor, Jm=0.0, B=0.0, Tc=(0.0, 0.0))) for j in self.joints)
        return replace(self, joints=joints)


def check_inertia(rd: "TableReader", where: str, inertia: tuple[float, ...]) -> None:
    problem = inertia_problem(inertia)
    if problem:
        raise rd.fail(where, f"inertia {list(inertia)} {problem}")


# ---------------------------------------------------------------------------------------------
# reading and validation

_TOP_KEYS = {"name", "description", "convention", "gravity", "base", "tool", "joint"}
_JOINT_KEYS = {"name", "type", "alpha", "a", "d", "theta", "offset", "qlim", "mass", "com", "inertia", "motor",
               "origin", "axis", "inertia_rpy"}
_DH_FIELDS = ("alpha", "a", "d", "theta")
_FRAME_FIELDS = ("origin", "axis")
#: how far from 1 the length of a general joint's axis may be
AXIS_TOL = 1e-9
_MOTOR_KEYS = {"Jm", "G", "B", "Tc", "peak_torque", "max_speed", "note"}
_DH_REQUIRED = {"alpha": "a number", "a": "a number"}
_JOINT_REQUIRED = {"type": "'revolute' or 'prismatic'", "qlim": "a list of 2 numbers [lower, upper]", "mass": "a number > 0",
                   "com": "a list of 3 numbers", "inertia": "a list of 6 numbers [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]"}
#: level -> (key -> where it belongs instead), for keys written at the wrong level
_ELSEWHERE = {
    "top": {**{k: "a joint field: it belongs after a [[joint]] header" for k in _JOINT_KEYS - _TOP_KEYS},
            **{k: "a motor field: it belongs in a joint's motor table" for k in _MOTOR_KEYS}},
    "joint": {**{k: "a top-level field: TOML puts every key after a [[joint]] header into that joint, so write "
                    "it above the first [[joint]]" for k in _TOP_KEYS - _JOINT_KEYS - {"joint"}},
              **{k: "a motor field: write it in the joint's motor table, motor = { ... }" for k in _MOTOR_KEYS}},
    "motor": {k: "a joint field, not a motor field" for k in _JOINT_KEYS - _MOTOR_KEYS},
    "origin": {k: "a joint field, not a field of origin = { xyz, rpy }" for k in _JOINT_KEYS},
}


def _finite(x: int | float) -> bool:
    try:
        return math.isfinite(x)
    except OverflowError:  # an int too large for a float (tomllib reads integers of any length)
        return False


def _key_hint(key: str, allowed: set[str], level: str) -> str:
    """' (did you mean 'inertia'?)' for a typo, ' (a joint field: ...)' for a key at the wrong level, else ''."""
    if key in _ELSEWHERE[level]:
        return f" ({_ELSEWHERE[level][key]})"
    lower = {a.lower(): a for a in allowed}
    if key.lower() in lower:
        return f" (did you mean {lower[key.lower()]!r}? keys are case-sensitive)"
    close = difflib.get_close_matches(key.lower(), list(lower), n=1)
    return f" (did you mean {lower[close[0]]!r}?)" if close else ""


class TableReader:
    """Checks one value of a TOML table at a time and raises RobotFileError naming file, place, field
    and value. Another file format's reader (the study file's) subclasses it and returns its own error
    from `fail`."""

    def __init__(self, source: str):
        self.source = source
        self.warnings: list[str] = []

    def fail(self, where: str, msg: str) -> RobotFileError:
        return RobotFileError(f"{self.source}: {where}: {msg}")

    def keys(self, table: dict, allowed: set[str], where: str, level: str) -> None:
        unknown = sorted(set(table) - allowed)
        if unknown:
            named = ", ".join(repr(k) + _key_hint(k, allowed, level) for k in unknown)
            raise self.fail(where, f"unknown key{'s' if len(unknown) > 1 else ''} {named}; "
                                   f"allowed: {', '.join(sorted(allowed))}")

    def check(self, where: str, rule: Rule, v: float, whole: list | None = None) -> float:
        """Apply a rule to a value read from the file (`whole`: the list it is an element of, for context)."""
        problem = rule(v)
        if problem:
            raise self.fail(where, f"{problem}, got {v:.10g}" + (f" in {whole}" if whole is not None else ""))
        return v

    def angle(self, where: str, v: float, multi_turn: bool = False) -> float:
        """A hard bound (ANGLE_MAX) and, beyond 2 pi, a RobotFileWarning: probably degrees."""
        self.check(where, angle_rule, v)
        if abs(v) > ANGLE_WARN:
            extra = "; a multi-turn joint may need it: then ignore this warning" if multi_turn else ""
            self.warnings.append(f"{self.source}: {where} = {v:g}: angles in a robot file are in radians and "
                                 f"|{v:g}| > 2 pi; did you mean radians({v:g}) = {math.radians(v):.6g}?{extra}")
        return v

    def number(self, table: dict, key: str, where: str, default: Any = None) -> float:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a number)")
            return float(default)
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(f"{where}.{key}", f"expected a number, got {type(v).__name__} {v!r}")
        if not _finite(v):
            raise self.fail(f"{where}.{key}", f"expected a finite number, got {v!r}")
        return float(v)

    def vector(self, table: dict, key: str, where: str, length: int, default: Any = None,
               allow_inf: bool = False) -> tuple[float, ...]:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a list of {length} numbers)")
            return tuple(float(x) for x in default)
        v = table[key]
        if not isinstance(v, list) or len(v) != length:
            got = f"a list of {len(v)}: {v!r}" if isinstance(v, list) else f"{type(v).__name__} {v!r}"
            raise self.fail(f"{where}.{key}", f"expected a list of {length} numbers, got {got}")
        out = []
        for k, x in enumerate(v):
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise self.fail(f"{where}.{key}[{k}]", f"expected a number, got {type(x).__name__} {x!r}")
            if not (_finite(x) or (allow_inf and math.isinf(x))):
                raise self.fail(f"{where}.{key}[{k}]", f"expected a finite number, got {x!r}")
            out.append(float(x))
        return tuple(out)

    def string(self, table: dict, key: str, where: str, default: str | None = None,
               choices: tuple[str, ...] | None = None) -> str:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a string)")
            return default
        v = table[key]
        if not isinstance(v, str):
            raise self.fail(f"{where}.{key}", f"expected a string, got {type(v).__name__} {v!r}")
        if choices is not None and v not in choices:
            raise self.fail(f"{where}.{key}", f"expected one of {', '.join(map(repr, choices))}, got {v!r}")
        return v

    def transform(self, table: dict, key: str) -> tuple[tuple[float, ...], ...]:
        if key not in table:
            return IDENTITY4
        v = table[key]
        if not (isinstance(v, list) and len(v) == 4 and all(isinstance(r, list) and len(r) == 4 for r in v)):
            raise self.fail(key, f"expected a 4x4 homogeneous matrix (a list of 4 rows of 4 numbers), got {v!r}")
        rows = tuple(self.vector({f"{key}[{i}]": r}, f"{key}[{i}]", "top level", 4) for i, r in enumerate(v))
        if rows[3] != (0.0, 0.0, 0.0, 1.0):
            raise self.fail(f"{key}[3]", f"the last row of a homogeneous matrix must be [0, 0, 0, 1], got {list(rows[3])}")
        for i in range(3):
            self.check(f"{key}[{i}][3]", length_rule, rows[i][3])  # the translation
        R = [r[:3] for r in rows[:3]]
        worst = 0.0
        for i in range(3):
            for k in range(3):
                dot = sum(R[m][i] * R[m][k] for m in range(3))
                worst = max(worst, abs(dot - (1.0 if i == k else 0.0)))
        if worst > 1e-9:
            raise self.fail(key, f"the rotation part is not orthonormal: R^T R differs from I by {worst:.3g} (tolerance 1e-9)")
        det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
               + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
        if det < 0:
            raise self.fail(key, "the rotation part is a reflection (determinant -1), not a rotation")
        return rows


_USE_ARRAY = "use [[joint]] (an array of tables, double brackets) for each joint"


def _single_joint_headers(text: str) -> list[int]:
    """Line numbers of `[joint]` headers (a single table, where `[[joint]]` was meant)."""
    return [n for n, line in enumerate(text.splitlines(), start=1) if re.match(r"\s*\[\s*joint\s*\]", line)]


def _toml_error(source: str, text: str, e: Exception) -> RobotFileError:
    """TOML's error, led by what the robot-file author most likely did where tomllib's words do not say it."""
    msg = str(e)
    lines = text.splitlines()
    at = re.search(r"at line (\d+)", msg)
    line = lines[int(at.group(1)) - 1] if at and 0 < int(at.group(1)) <= len(lines) else ""
    single = _single_joint_headers(text)
    key = re.match(r"\s*([A-Za-z0-9_-]+)\s*=", line)
    if single and ("('joint',)" in msg or "Cannot overwrite a value" in msg or "joint" in line):
        hint = (f"line{'s' if len(single) > 1 else ''} {', '.join(map(str, single))}: [joint] declares a single "
                f"table, not one joint of a list: {_USE_ARRAY}")
    elif "('joint', 'motor') twice" in msg:
        hint = ("a joint's motor is given twice (an inline motor = {...} and a [joint.motor] table, or two "
                "[joint.motor] tables after one [[joint]]): give each joint one motor table")
    elif "Cannot overwrite a value" in msg and key:
        hint = f"the key {key.group(1)!r} is given twice in one table, or is both a value and a table"
    elif re.match(r"\s*\[\[?\s*joint\b", line) and "Cannot overwrite a value" in msg:
        hint = "a [joint.motor] table belongs after its joint's [[joint]] header, and 'joint' must not be a value"
    else:
        return RobotFileError(f"{source}: not a valid TOML file: {msg}")
    return RobotFileError(f"{source}: not a valid TOML file: {hint} (TOML says: {msg})")


def rotated_inertia(inertia, rpy) -> tuple[float, ...]:
    """[Ixx, Iyy, Izz, Ixy, Iyz, Ixz] of a tensor given in axes rotated by rpy (URDF's inertial origin),
    expressed in the link frame: R I R^T with R = rpy_matrix(rpy)."""
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (float(x) for x in inertia)
    R = rpy_matrix(rpy)
    T = R @ np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]) @ R.T
    return (float(T[0, 0]), float(T[1, 1]), float(T[2, 2]), float(T[0, 1]), float(T[1, 2]), float(T[0, 2]))


_MIXING = ("a robot file uses one form for all its joints, because a D-H row is placed by the frames the D-H "
           "rules give the joints before it (z on the joint axis, x on the common normal), which a general joint "
           "frame does not provide; write every joint as origin = { xyz, rpy } + axis (`scara-sym export-urdf` "
           "then `scara-sym import-urdf` converts a D-H file), or every joint as a D-H row")


def _form(rd: "TableReader", jts: list, given: str) -> str:
    """The file's convention: "modified" or "standard" (D-H rows) or "frames" (origin + axis), from the
    `convention` key (`given`, "" when absent) and the joints' fields; one form for all joints."""
    kinds = []
    for i, jt in enumerate(jts):
        dh = [k for k in _DH_FIELDS if k in jt]
        fr = [k for k in _FRAME_FIELDS if k in jt]
        name = jt.get("name", f"q{i + 1}")
        if dh and fr:
            raise rd.fail(f"joint {i + 1} ({name})", f"gives D-H fields ({', '.join(dh)}) and general-frame fields "
                                                    f"({', '.join(fr)}): " + _MIXING)
        kinds.append((i, name, "frames" if fr else "D-H", (fr or dh)))
    general = [k for k in kinds if k[2] == "frames"]
    if general and len(general) < len(kinds):
        g, h = general[0], next(k for k in kinds if k[2] == "D-H")
        raise rd.fail(f"joint {g[0] + 1} ({g[1]})", f"is a general joint frame ({', '.join(g[3])}) but joint "
                                                   f"{h[0] + 1} ({h[1]}) a D-H row{' (' + ', '.join(h[3]) + ')' if h[3] else ''}: "
                                                   + _MIXING)
    if general:
        if given not in ("", "frames"):
            raise rd.fail("convention", f"{given!r} names a D-H convention, but the joints are general frames "
                                        f"(origin, axis): write convention = \"frames\" or leave it out")
        return "frames"
    if given == "frames":
        raise rd.fail("convention", "'frames' means general joint frames, but no joint gives origin or axis: give each "
                                    "joint origin = { xyz = [...], rpy = [...] } and axis = [...], or use a D-H convention")
    return given or "modified"


def _frame(rd: "TableReader", jt: dict, where: str) -> "Frame":
    """A general joint's origin = { xyz, rpy } (default zeros) and its unit axis (required)."""
    origin = jt.get("origin", {})
    if not isinstance(origin, dict):
        raise rd.fail(f"{where}.origin", f"expected a table origin = {{ xyz = [x, y, z], rpy = [roll, pitch, yaw] }}, "
                                         f"got {type(origin).__name__} {origin!r}")
    rd.keys(origin, {"xyz", "rpy"}, f"{where}.origin", "origin")
    xyz = rd.vector(origin, "xyz", f"{where}.origin", 3, default=(0.0, 0.0, 0.0))
    for k, x in enumerate(xyz):
        rd.check(f"{where}.origin.xyz[{k}]", length_rule, x, list(xyz))
    rpy = rd.vector(origin, "rpy", f"{where}.origin", 3, default=(0.0, 0.0, 0.0))
    for k, x in enumerate(rpy):
        rd.angle(f"{where}.origin.rpy[{k}]", x)
    if "axis" not in jt:
        raise rd.fail(where, "missing field 'axis' (a unit vector [x, y, z] in the joint frame)")
    axis = rd.vector(jt, "axis", where, 3)
    norm = math.sqrt(sum(x * x for x in axis))
    if abs(norm - 1.0) > AXIS_TOL:
        hint = f"; normalised it is [{', '.join(f'{x / norm:.17g}' for x in axis)}]" if norm > 0 else ""
        raise rd.fail(f"{where}.axis", f"must be a unit vector (length 1 within {AXIS_TOL:g}), got {list(axis)} of "
                                       f"length {norm:.10g}{hint}")
    return Frame(xyz=xyz, rpy=rpy, axis=axis)  # type: ignore[arg-type]


def parse_robot(text: str | bytes, source: str = "<string>") -> RobotSpec:
    """Read and validate a robot file's text. Raises RobotFileError on any problem.

    Besides types and required fields, the rules (shared with RobotSpec.with_params): mass > 0;
    inertia positive definite with principal moments obeying the triangle inequality; G != 0;
    Jm, B >= 0; Tc = [>= 0, <= 0]; peak_torque, max_speed > 0; qlim lower < upper; magnitudes
    within LENGTH_MAX (1e3 m), ANGLE_MAX (1e4 rad), MASS_MAX (1e6 kg), INERTIA_MAX (1e6 kg m^2),
    GEAR_MIN..GEAR_MAX (1e-6..1e6), VISCOUS_MAX, TORQUE_MAX, SPEED_MAX (1e6), GRAVITY_MAX (1e3 m/s^2),
    and the motor's terms as the joint sees them, G^2 Jm, G^2 B, |G| Tc, within INERTIA_MAX,
    VISCOUS_MAX, TORQUE_MAX.
    An angle (alpha, theta, a revolute offset or qlim) beyond 2 pi gives a RobotFileWarning
    (probably degrees); it is warned about only when the whole file is valid.
    """
    rd = TableReader(source)
    raw = text.encode() if isinstance(text, str) else bytes(text)
    try:
        decoded = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise RobotFileError(f"{source}: not UTF-8 text ({e})") from None
    try:
        doc = tomllib.loads(decoded)
    except (ValueError, RecursionError) as e:  # TOMLDecodeError; ValueError for > 4300-digit integers
        raise _toml_error(source, decoded, e) from None
    rd.keys(doc, _TOP_KEYS, "top level", "top")
    name = rd.string(doc, "name", "top level")
    if not name.isidentifier() or keyword.iskeyword(name):
        raise rd.fail("name", f"{name!r} must be a Python identifier (letters, digits, underscore) and not a keyword: "
                                 f"it names the generated module")
    given = rd.string(doc, "convention", "top level", default="", choices=("modified", "standard", "frames"))
    gravity = rd.vector(doc, "gravity", "top level", 3, default=(0.0, 0.0, -9.81))
    for k, g in enumerate(gravity):
        rd.check(f"top level.gravity[{k}]", gravity_rule, g, list(gravity))
    base = rd.transform(doc, "base")
    tool = rd.transform(doc, "tool")
    description = rd.string(doc, "description", "top level", default="")

    jts = doc.get("joint")
    if isinstance(jts, dict):
        lines = _single_joint_headers(decoded)
        at = f"line{'s' if len(lines) > 1 else ''} {', '.join(map(str, lines))}: " if lines else ""
        raise rd.fail("top level", f"{at}'joint' is a single table ([joint] or joint = {{...}}), not a list of "
                                   f"joints: {_USE_ARRAY}")
    if not isinstance(jts, list) or not jts or not all(isinstance(j, dict) for j in jts):
        raise rd.fail("top level", "expected one or more [[joint]] tables")
    convention = _form(rd, jts, given)
    joints = []
    seen: dict[str, int] = {}  # joint name -> its number
    for i, jt in enumerate(jts):
        where = f"joint {i + 1}"
        jname = rd.string(jt, "name", where, default=f"q{i + 1}")
        where = f"joint {i + 1} ({jname})"
        if jname in seen:
            raise rd.fail(f"{where}.name", f"joint names must be unique: {jname!r} is also the name of joint {seen[jname]}")
        seen[jname] = i + 1
        rd.keys(jt, _JOINT_KEYS, where, "joint")
        required = _JOINT_REQUIRED if convention == "frames" else {**dict(list(_JOINT_REQUIRED.items())[:1]), **_DH_REQUIRED,
                                                                   **_JOINT_REQUIRED}
        for key, expected in required.items():
            if key not in jt:
                raise rd.fail(where, f"missing field '{key}' ({expected})")
        jtype = rd.string(jt, "type", where, choices=("revolute", "prismatic"))
        revolute = jtype == "revolute"
        variable = "theta" if revolute else "d"
        frame = None
        if convention == "frames":
            alpha = a = d = theta = 0.0
            frame = _frame(rd, jt, where)
        elif variable in jt:
            raise rd.fail(f"{where}.{variable}", f"for a {jtype} joint '{variable}' is the joint variable "
                                                 f"({variable}_{i + 1} = q_{i + 1} + offset) and must not be given, "
                                                 f"got {variable} = {jt[variable]!r}; put a constant part in 'offset'")
        else:
            alpha = rd.angle(f"{where}.alpha", rd.number(jt, "alpha", where))
            a = rd.check(f"{where}.a", length_rule, rd.number(jt, "a", where))
            d = rd.check(f"{where}.d", length_rule, rd.number(jt, "d", where, default=0.0)) if revolute else 0.0
            theta = 0.0 if revolute else rd.angle(f"{where}.theta", rd.number(jt, "theta", where, default=0.0))
        offset = rd.number(jt, "offset", where, default=0.0)
        offset = rd.angle(f"{where}.offset", offset) if revolute else rd.check(f"{where}.offset", length_rule, offset)
        qlim = rd.vector(jt, "qlim", where, 2)
        for k, x in enumerate(qlim):
            if revolute:
                rd.angle(f"{where}.qlim[{k}]", x, multi_turn=True)
            else:
                rd.check(f"{where}.qlim[{k}]", length_rule, x, list(qlim))
        if not qlim[0] < qlim[1]:
            raise rd.fail(f"{where}.qlim", f"lower limit {qlim[0]:g} must be below upper limit {qlim[1]:g}")
        mass = rd.check(f"{where}.mass", PARAM_RULES["m"][1], rd.number(jt, "mass", where))
        com = rd.vector(jt, "com", where, 3)
        for k, (x, pname) in enumerate(zip(com, ("rx", "ry", "rz"))):
            rd.check(f"{where}.com[{k}]", PARAM_RULES[pname][1], x, list(com))
        inertia = rd.vector(jt, "inertia", where, 6)
        for k, (x, pname) in enumerate(zip(inertia, ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz"))):
            rd.check(f"{where}.inertia[{k}]", PARAM_RULES[pname][1], x, list(inertia))
        check_inertia(rd, f"{where}.inertia", inertia)
        if "inertia_rpy" in jt:  # the tensor is given in axes rotated by rpy from the link frame
            rpy = tuple(rd.angle(f"{where}.inertia_rpy[{k}]", x)
                        for k, x in enumerate(rd.vector(jt, "inertia_rpy", where, 3)))
            inertia = rotated_inertia(inertia, rpy)
        motor = Motor()
        if "motor" in jt:
            mt = jt["motor"]
            mwhere = f"{where}.motor"
            if isinstance(mt, list):
                raise rd.fail(mwhere, f"expected one table, got a list of {len(mt)} ([[joint.motor]]?): write "
                                      f"motor = {{ ... }} or one [joint.motor] table (single brackets) after the joint")
            if not isinstance(mt, dict):
                raise rd.fail(mwhere, f"expected a table, got {type(mt).__name__} {mt!r}")
            rd.keys(mt, _MOTOR_KEYS, mwhere, "motor")
            if "note" in mt:
                rd.string(mt, "note", mwhere)
            Jm = rd.check(f"{mwhere}.Jm", PARAM_RULES["Jm"][1], rd.number(mt, "Jm", mwhere, default=0.0))
            G = rd.check(f"{mwhere}.G", PARAM_RULES["G"][1], rd.number(mt, "G", mwhere, default=1.0))
            B = rd.check(f"{mwhere}.B", PARAM_RULES["B"][1], rd.number(mt, "B", mwhere, default=0.0))
            Tc = rd.vector(mt, "Tc", mwhere, 2, default=(0.0, 0.0))
            for k, pname in enumerate(("Tc_pos", "Tc_neg")):
                rd.check(f"{mwhere}.Tc[{k}]", PARAM_RULES[pname][1], Tc[k], list(Tc))
            reflected = reflected_problem({"Jm": Jm, "G": G, "B": B, "Tc_pos": Tc[0], "Tc_neg": Tc[1]})
            if reflected:
                field_ = {"Tc_pos": "Tc[0]", "Tc_neg": "Tc[1]"}.get(reflected[0], reflected[0])
                raise rd.fail(f"{mwhere}.{field_}", reflected[1])
            peak = rd.number(mt, "peak_torque", mwhere) if "peak_torque" in mt else math.inf
            vmax = rd.number(mt, "max_speed", mwhere) if "max_speed" in mt else math.inf
            if "peak_torque" in mt:
                rd.check(f"{mwhere}.peak_torque", positive_rule(TORQUE_MAX, "N m"), peak)
            if "max_speed" in mt:
                rd.check(f"{mwhere}.max_speed", positive_rule(SPEED_MAX, "rad/s"), vmax)
            motor = Motor(Jm=Jm, G=G, B=B, Tc=(Tc[0], Tc[1]), peak_torque=peak, max_speed=vmax)
        joints.append(Joint(name=jname, type=jtype, alpha=alpha, a=a, d=d, theta=theta, offset=offset,
                            qlim=(qlim[0], qlim[1]), mass=mass, com=(com[0], com[1], com[2]),
                            inertia=inertia, motor=motor, frame=frame))  # type: ignore[arg-type]
    spec = RobotSpec(name=name, convention=convention, joints=tuple(joints), gravity=gravity,  # type: ignore[arg-type]
                     base=base, tool=tool, description=description, source=source,
                     text_sha256=hashlib.sha256(raw).hexdigest())
    for msg in rd.warnings:
        warnings.warn(msg, RobotFileWarning, stacklevel=2)
    return spec


def file_bytes(path: str | Path, what: str, error: type[Exception]) -> tuple[bytes, str]:
    """The bytes of a user's file and its name for messages; `error` (naming the file, `what` it is
    and why) when it cannot be read. The readers of robot, URDF and study files all start here."""
    p = Path(path)
    try:
        return p.read_bytes(), str(p)
    except OSError as e:
        raise error(f"{p}: cannot read the {what}: {e.strerror or e}") from None


def read_robot(path: str | Path) -> RobotSpec:
    """Read and validate a robot file from disk."""
    raw, source = file_bytes(path, "robot file", RobotFileError)
    return parse_robot(raw, source=source)
