"""The study file (TOML): read and validated into a frozen Study, every error naming the file and
the field (docs/study.md is the reference).

    [study]
    name = "motor_gear"
    robot = "scara_tutorial"          # a shipped robot's name, or a robot file (relative to this file)
    chunk = 8                         # designs per chunk (the unit of work, of writing and of resuming)

    [[variable]]                      # a parameter of the vector p (m_4, Jm_2, B_1, gz, ...) or "payload"
    name = "payload"
    values = [0.5, 2.0]               # or range = [lo, hi] with step = s or steps = k; or low/high with [sample]

    [[motor]]                         # the catalogue
    name = "S-400W"
    Jm = 3.4e-4                       # rotor inertia [kg m^2]; peak_torque, rated_torque [N m], max_speed [rad/s]
    peak_torque = 3.82
    rated_torque = 1.27
    max_speed = 628.0
    price = 240.0                     # any further number is an attribute of the user's (summed per design)

    [[joint]]                         # per joint: the motors and gear ratios to combine
    name = "q1"
    motors = ["S-400W", "S-750W"]
    gears = [50.0, 100.0]

    [[task]]                          # type = "cycle", "trajectory" or "workspace"
    ...

Nothing in the file is evaluated. The non-zero lengths (a_1, d_1, ...) and the joint limits (qmin_i,
qmax_i) are entries of the parameter vector, varied like the masses; other geometry (angles, lengths
zero in the robot file) is refused with the reason (GEOMETRY).
"""
from __future__ import annotations

import dataclasses
import difflib
import hashlib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .. import geometry_params
from ..errors import RobotFileError
from ..spec import PARAM_RULES, RobotSpec, TableReader, file_bytes, parse_robot
from .errors import StudyError, StudyFileError

__all__ = ["StudyError", "StudyFileError", "Study", "Variable", "Sampling", "CatalogueMotor", "JointChoice", "Task",
           "read_study", "parse_study", "TASK_TYPES", "SAMPLING_METHODS", "MOTOR_FIELDS"]

TASK_TYPES = ("cycle", "trajectory", "workspace")
SAMPLING_METHODS = ("random", "lhs")
#: the catalogue fields the model reads (the rest are the user's attributes, summed per design)
MOTOR_FIELDS = ("name", "Jm", "peak_torque", "rated_torque", "max_speed", "B", "Tc")
#: the most designs a study may expand to (a typo in a step should not fill the disk)
MAX_DESIGNS = 10_000_000
#: what geometry a study can vary, and why the rest is refused
GEOMETRY = ("the non-zero lengths (a_1, d_1, ...; x_1, ... of general joint frames) and the joint limits (qmin_i, "
            "qmax_i: the stroke) are entries of the parameter vector and can be varied; angles (alpha, theta, offset) "
            "and lengths that are zero in the robot file are structure: a design that changes them needs a new "
            "derivation, so write one robot file per such geometry and run one study on each")
_GEOMETRY_NAMES = re.compile(r"^(a|d|alpha|theta|offset|qlim|stroke|qlim_lo|qlim_hi|lower|upper)(_?\d+)?$")




@dataclass(frozen=True)
class Variable:
    """One varied quantity: `name` (a parameter of p, or "payload" [kg]); `values` (a grid's values)
    or, sampled, `low` and `high` (values empty)."""

    name: str
    kind: str  # "param" | "payload"
    values: tuple = ()
    low: float | None = None
    high: float | None = None

    @property
    def sampled(self) -> bool:
        return not self.values


@dataclass(frozen=True)
class Sampling:
    method: str  # "random" | "lhs"
    size: int
    seed: int


@dataclass(frozen=True)
class CatalogueMotor:
    """A motor of the catalogue: Jm [kg m^2], peak_torque, rated_torque [N m] (inf: not given),
    max_speed [rad/s], B [N m s/rad] and Tc (pos, neg) [N m] or None (keep the robot file's), and
    the user's numeric attributes (mass, price, size, ...)."""

    name: str
    Jm: float
    peak_torque: float
    max_speed: float
    rated_torque: float = math.inf
    B: float | None = None
    Tc: tuple | None = None
    attributes: tuple = ()  # ((name, value), ...)


@dataclass(frozen=True)
class JointChoice:
    """The motors (catalogue names; empty: the robot file's) and gear ratios (empty: the file's G)
    to combine on joint `joint` (0-based)."""

    joint: int
    motors: tuple = ()
    gears: tuple = ()


@dataclass(frozen=True)
class Task:
    """One task every design must do: `name` (the column prefix), `type` (TASK_TYPES) and its
    settings (`options`, a tuple of (key, value) pairs as read)."""

    name: str
    type: str
    options: tuple = ()

    def get(self, key, default=None):
        return dict(self.options).get(key, default)


@dataclass(frozen=True)
class Study:
    """A validated study file. `robot_text` are the robot file's bytes (None: the committed
    tutorial SCARA), sent to the workers so they need no shared file system."""

    name: str
    source: str
    text_sha256: str
    robot: str  # as written
    robot_spec: RobotSpec
    robot_text: bytes | None
    variables: tuple
    sampling: Sampling | None
    motors: tuple  # CatalogueMotor
    choices: tuple  # JointChoice
    tasks: tuple  # Task
    payload_com: tuple = (0.0, 0.0, 0.0)
    payload_inertia: tuple = (0.0,) * 6
    chunk: int = 16
    pareto: tuple = ()  # ((x, y), ...) column pairs, both minimised
    description: str = ""
    attributes: tuple = field(default=())  # the catalogue's attribute names, sorted
    text: bytes = b""  # the study file's bytes (copied into the results folder)

    def motor(self, name: str) -> CatalogueMotor:
        return next(m for m in self.motors if m.name == name)


# -- reading --------------------------------------------------------------------------------------

class _Reader(TableReader):
    """The robot file's reader (string, and the source it names) with the study file's error and checks."""

    def fail(self, where: str, msg: str) -> StudyFileError:
        return StudyFileError(f"{self.source}: {where}: {msg}")

    def keys(self, table: dict, allowed, where: str) -> None:
        unknown = sorted(set(table) - set(allowed))
        if unknown:
            hints = []
            for k in unknown:
                close = difflib.get_close_matches(k, list(allowed), n=1)
                hints.append(repr(k) + (f" (did you mean {close[0]!r}?)" if close else ""))
            raise self.fail(where, f"unknown key{'s' if len(unknown) > 1 else ''} {', '.join(hints)}; allowed: "
                                   f"{', '.join(sorted(allowed))}")

    def number(self, table: dict, key: str, where: str, default=None, positive=False, nonnegative=False,
               allow_inf=False) -> float:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a number)")
            return default
        v = table[key]
        return self.value(v, f"{where}.{key}", positive, nonnegative, allow_inf)

    def value(self, v, where: str, positive=False, nonnegative=False, allow_inf=False) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.fail(where, f"expected a number, got {type(v).__name__} {v!r}")
        try:
            x = float(v)
        except OverflowError:
            raise self.fail(where, f"expected a finite number, got {v!r}") from None
        if math.isnan(x) or (math.isinf(x) and not allow_inf):
            raise self.fail(where, f"expected a finite number, got {v!r}")
        if positive and not x > 0:
            raise self.fail(where, f"must be > 0, got {x:g}")
        if nonnegative and not x >= 0:
            raise self.fail(where, f"must be >= 0, got {x:g}")
        return x

    def integer(self, table: dict, key: str, where: str, default=None, minimum=1) -> int:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a whole number)")
            return default
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(f"{where}.{key}", f"expected a whole number, got {type(v).__name__} {v!r}")
        if v < minimum:
            raise self.fail(f"{where}.{key}", f"must be >= {minimum}, got {v}")
        return v

    def vector(self, table: dict, key: str, where: str, length: int | None = None, default=None, **rules) -> tuple:
        if key not in table:
            if default is None:
                raise self.fail(where, f"missing field '{key}' (a list of {length or 'some'} numbers)")
            return tuple(default)
        v = table[key]
        if not isinstance(v, list) or (length is not None and len(v) != length) or not v:
            got = f"a list of {len(v)}" if isinstance(v, list) else f"{type(v).__name__} {v!r}"
            raise self.fail(f"{where}.{key}", f"expected a list of {length or 'one or more'} numbers, got {got}")
        return tuple(self.value(x, f"{where}.{key}[{k}]", **rules) for k, x in enumerate(v))

    def interval(self, table: dict, key: str, where: str, default=None, **rules) -> tuple:
        lo, hi = self.vector(table, key, where, 2, default=default, **rules)
        if not lo <= hi:
            raise self.fail(f"{where}.{key}", f"expected [low, high] with low <= high, got [{lo:g}, {hi:g}]")
        return lo, hi

    def tables(self, doc: dict, key: str) -> list:
        v = doc.get(key, [])
        if isinstance(v, dict):
            raise self.fail(key, f"use [[{key}]] (an array of tables, double brackets) for each {key}")
        if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
            raise self.fail(key, f"expected [[{key}]] tables, got {type(v).__name__}")
        return v


_TOP = {"study", "variable", "sample", "motor", "joint", "task", "payload", "pareto"}
_STUDY = {"name", "description", "robot", "chunk"}
_VARIABLE = {"name", "values", "range", "step", "steps", "low", "high"}
_SAMPLE = {"method", "size", "seed"}
_JOINT = {"name", "motors", "gears"}
_PAYLOAD = {"com", "inertia"}
_PARETO = {"x", "y"}
_TASK_KEYS = {
    "cycle": {"name", "type", "place", "up", "across", "yaw", "direction", "N", "max_iter", "dwell"},
    "trajectory": {"name", "type", "joints", "cartesian", "duration", "samples"},
    "workspace": {"name", "type", "shape", "x", "y", "z", "center", "r", "phi", "spacing", "required"},
}
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _robot_source(rd: _Reader, robot: str, base: Path) -> tuple[RobotSpec, bytes | None]:
    from ..robot import DEFAULT_ROBOT, default_robot_file, shipped_robots

    path = (base / robot) if not Path(robot).is_absolute() else Path(robot)
    shipped = shipped_robots()
    if path.is_file():
        raw = path.read_bytes()
        where = str(path)
    elif robot in shipped:
        raw, where = shipped[robot].read_bytes(), str(shipped[robot])
    else:
        raise rd.fail("study.robot", f"{robot!r} is no robot file (looked for {path}) nor a shipped robot "
                                     f"({', '.join(shipped)})")
    try:
        spec = parse_robot(raw, source=where)
    except RobotFileError as e:
        raise rd.fail("study.robot", f"the robot file is invalid: {e}") from None
    if raw == default_robot_file().read_bytes() and spec.name == DEFAULT_ROBOT:
        return spec, None  # the committed generated code serves it; no derivation on any worker
    return spec, raw


def _grid(rd: _Reader, t: dict, where: str) -> tuple:
    """A grid variable's values: values = [...], or range = [lo, hi] with step = s (lo, lo + s, ... up to
    hi, hi included when it lies on the grid) or steps = k (k evenly spaced values, both ends)."""
    if "values" in t:
        for k in ("range", "step", "steps", "low", "high"):
            if k in t:
                raise rd.fail(f"{where}.{k}", "give either values = [...] or range = [lo, hi] with step/steps, not both")
        v = t["values"]
        if not isinstance(v, list) or not v:
            raise rd.fail(f"{where}.values", f"expected a list of one or more numbers, got {v!r}")
        vals = tuple(rd.value(x, f"{where}.values[{k}]") for k, x in enumerate(v))
        if len(set(vals)) != len(vals):
            raise rd.fail(f"{where}.values", f"a value is given twice: {list(vals)}")
        return vals
    lo, hi = rd.interval(t, "range", where)
    if ("step" in t) == ("steps" in t):
        raise rd.fail(where, "a range needs exactly one of step = s (the spacing) or steps = k (the number of values)")
    if "step" in t:
        s = rd.number(t, "step", where, positive=True)
        k = int(math.floor((hi - lo) / s * (1 + 1e-12) + 1e-9)) + 1
        if k > MAX_DESIGNS:
            raise rd.fail(f"{where}.step", f"step {s:g} over [{lo:g}, {hi:g}] gives {k} values (at most {MAX_DESIGNS})")
        return tuple(lo + i * s for i in range(k))
    k = rd.integer(t, "steps", where, minimum=1)
    if k == 1:
        if lo != hi:
            raise rd.fail(f"{where}.steps", f"steps = 1 needs range = [v, v], got [{lo:g}, {hi:g}]")
        return (lo,)
    return tuple(lo + (hi - lo) * i / (k - 1) for i in range(k))


def _variables(rd: _Reader, doc: dict, spec: RobotSpec) -> tuple:
    names = spec.param_names()
    out, seen = [], set()
    for i, t in enumerate(rd.tables(doc, "variable")):
        where = f"variable[{i}]"
        rd.keys(t, _VARIABLE, where)
        name = rd.string(t, "name", where)
        where = f"variable[{i}] ({name})"
        if name in seen:
            raise rd.fail(f"{where}.name", f"{name!r} is varied twice")
        seen.add(name)
        if name == "payload":
            kind = "payload"
        elif name in names:
            kind = "param"
        elif _GEOMETRY_NAMES.match(name):
            why = geometry_params.zero_length_hint(spec.convention, spec.joints, name) or GEOMETRY
            raise rd.fail(f"{where}.name", f"{name!r} is geometry that is no parameter of {spec.name}: {why}")
        else:
            close = difflib.get_close_matches(name, [*names, "payload"], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise rd.fail(f"{where}.name", f"{name!r} is no parameter of {spec.name}{hint}; a variable is 'payload' "
                                           f"[kg] or an entry of the parameter vector: {', '.join(names)}")
        if "low" in t or "high" in t:
            for k in ("values", "range", "step", "steps"):
                if k in t:
                    raise rd.fail(f"{where}.{k}", "a sampled variable (low, high) takes no values, range or step")
            lo = rd.number(t, "low", where)
            hi = rd.number(t, "high", where)
            if not lo < hi:
                raise rd.fail(f"{where}.high", f"must be greater than low = {lo:g}, got {hi:g}")
            var = Variable(name, kind, (), lo, hi)
        elif "values" in t or "range" in t:
            var = Variable(name, kind, _grid(rd, t, where))
        else:
            raise rd.fail(where, "give values = [...], range = [lo, hi] with step or steps, or low and high (sampled)")
        bounds = [var.low, var.high] if var.sampled else list(var.values)
        for v in bounds:
            if kind == "payload":
                if not v >= 0:
                    raise rd.fail(where, f"a payload is a mass >= 0 kg, got {v:g}")
            else:
                base = name.rsplit("_", 1)[0] if name not in ("gx", "gy", "gz") else name
                problem = PARAM_RULES[base][1](v) if base in PARAM_RULES else None
                if problem:
                    raise rd.fail(where, f"{name} = {v:.10g} {problem}")
        out.append(var)
    return tuple(out)


def _sampling(rd: _Reader, doc: dict, variables: tuple) -> Sampling | None:
    sampled = [v.name for v in variables if v.sampled]
    if "sample" not in doc:
        if sampled:
            raise rd.fail("sample", f"the variables {', '.join(sampled)} have low/high (sampled) but there is no "
                                    f"[sample] table (method = 'random' or 'lhs', size = ..., seed = ...)")
        return None
    t = doc["sample"]
    if not isinstance(t, dict):
        raise rd.fail("sample", "expected a [sample] table")
    rd.keys(t, _SAMPLE, "sample")
    if not sampled:
        raise rd.fail("sample", "no variable has low/high: a [sample] table needs at least one sampled variable")
    return Sampling(rd.string(t, "method", "sample", choices=SAMPLING_METHODS), rd.integer(t, "size", "sample"),
                    rd.integer(t, "seed", "sample", default=0, minimum=0))


def _motors(rd: _Reader, doc: dict) -> tuple:
    out, seen = [], set()
    for i, t in enumerate(rd.tables(doc, "motor")):
        where = f"motor[{i}]"
        name = rd.string(t, "name", where)
        where = f"motor[{i}] ({name})"
        if name in seen:
            raise rd.fail(f"{where}.name", f"the catalogue has two motors named {name!r}")
        seen.add(name)
        Tc = None
        if "Tc" in t:
            Tc = rd.vector(t, "Tc", where, 2)
            if not (Tc[0] >= 0 >= Tc[1]):
                raise rd.fail(f"{where}.Tc", f"expected [Tc_pos >= 0, Tc_neg <= 0] [N m], got {list(Tc)}")
        attrs = []
        for key in sorted(set(t) - set(MOTOR_FIELDS)):
            if not _IDENT.match(key):
                raise rd.fail(f"{where}.{key}", "an attribute's name must be an identifier (letters, digits, _)")
            attrs.append((key, rd.value(t[key], f"{where}.{key}")))
        out.append(CatalogueMotor(
            name=name, Jm=rd.number(t, "Jm", where, nonnegative=True),
            peak_torque=rd.number(t, "peak_torque", where, positive=True),
            max_speed=rd.number(t, "max_speed", where, positive=True),
            rated_torque=rd.number(t, "rated_torque", where, default=math.inf, positive=True, allow_inf=True),
            B=rd.number(t, "B", where, nonnegative=True) if "B" in t else None, Tc=Tc, attributes=tuple(attrs)))
    for i, m in enumerate(out):
        if math.isfinite(m.rated_torque) and m.rated_torque > m.peak_torque:
            raise rd.fail(f"motor[{i}] ({m.name}).rated_torque", f"{m.rated_torque:g} N m exceeds its peak_torque "
                                                                 f"{m.peak_torque:g} N m")
    return tuple(out)


def _choices(rd: _Reader, doc: dict, spec: RobotSpec, motors: tuple, variables: tuple) -> tuple:
    names = [j.name for j in spec.joints]
    catalogue = [m.name for m in motors]
    varied = {v.name for v in variables}
    out, seen = [], set()
    for i, t in enumerate(rd.tables(doc, "joint")):
        where = f"joint[{i}]"
        rd.keys(t, _JOINT, where)
        name = rd.string(t, "name", where)
        if name not in names:
            raise rd.fail(f"{where}.name", f"{spec.name} has no joint {name!r}; its joints are {', '.join(names)}")
        j = names.index(name)
        where = f"joint[{i}] ({name})"
        if j in seen:
            raise rd.fail(f"{where}.name", f"joint {name!r} has two [[joint]] tables")
        seen.add(j)
        ms = ()
        if "motors" in t:
            v = t["motors"]
            if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
                raise rd.fail(f"{where}.motors", f"expected a list of motor names of the catalogue, got {v!r}")
            for x in v:
                if x not in catalogue:
                    close = difflib.get_close_matches(x, catalogue, n=1)
                    hint = f" (did you mean {close[0]!r}?)" if close else ""
                    raise rd.fail(f"{where}.motors", f"no motor {x!r} in the catalogue{hint}; it has "
                                                     f"{', '.join(catalogue) or 'no [[motor]] at all'}")
            ms = tuple(v)
            for p in ("Jm", "B", "Tc_pos", "Tc_neg"):
                if f"{p}_{j + 1}" in varied:
                    raise rd.fail(f"{where}.motors", f"{p}_{j + 1} is also a variable: the motor choice sets it")
        gs = ()
        if "gears" in t:
            gs = rd.vector(t, "gears", where)
            for k, g in enumerate(gs):
                problem = PARAM_RULES["G"][1](g)
                if problem:
                    raise rd.fail(f"{where}.gears[{k}]", f"G = {g:g} {problem}")
            if f"G_{j + 1}" in varied:
                raise rd.fail(f"{where}.gears", f"G_{j + 1} is also a variable: give the gear ratios in one place")
        if not ms and not gs:
            raise rd.fail(where, "give motors = [...] and/or gears = [...] to combine on this joint")
        out.append(JointChoice(j, ms, gs))
    return tuple(sorted(out, key=lambda c: c.joint))


def _task(rd: _Reader, t: dict, i: int, spec: RobotSpec, seen: set) -> Task:
    where = f"task[{i}]"
    kind = rd.string(t, "type", where, choices=TASK_TYPES)
    rd.keys(t, _TASK_KEYS[kind], where)
    name = rd.string(t, "name", where, default=kind)
    if not _IDENT.match(name):
        raise rd.fail(f"{where}.name", f"a task's name must be an identifier (it prefixes the columns), got {name!r}")
    if name in seen:
        raise rd.fail(f"{where}.name", f"two tasks are named {name!r}")
    seen.add(name)
    where = f"task[{i}] ({name})"
    o = {}
    if kind == "cycle":
        o["place"] = rd.vector(t, "place", where, 3, default=(0.30, 0.0, 0.45))
        o["up"] = rd.number(t, "up", where, default=0.025, positive=True)
        o["across"] = rd.number(t, "across", where, default=0.305, positive=True)
        o["yaw"] = rd.number(t, "yaw", where, default=0.0)
        if "direction" in t:
            o["direction"] = rd.number(t, "direction", where)
        N = rd.vector(t, "N", where, 3, default=(10, 30, 10))
        if any(x != int(x) or x < 2 for x in N):
            raise rd.fail(f"{where}.N", f"expected the intervals of the (up, across, down) legs, whole numbers >= 2, "
                                        f"got {list(N)}")
        o["N"] = tuple(int(x) for x in N)
        o["max_iter"] = rd.integer(t, "max_iter", where, default=300)
        o["dwell"] = rd.number(t, "dwell", where, default=0.0, nonnegative=True)
    elif kind == "trajectory":
        if ("joints" in t) == ("cartesian" in t):
            raise rd.fail(where, "give exactly one of joints = [[q...], ...] (joint waypoints) or cartesian = "
                                 "[[x, y, z, yaw], ...] (tool waypoints joined by straight lines)")
        key = "joints" if "joints" in t else "cartesian"
        width = spec.n if key == "joints" else 4
        rows = t[key]
        if not isinstance(rows, list) or len(rows) < 2 or not all(isinstance(r, list) for r in rows):
            raise rd.fail(f"{where}.{key}", f"expected a list of two or more waypoints of {width} numbers each")
        pts = tuple(tuple(rd.value(x, f"{where}.{key}[{k}][{c}]") for c, x in enumerate(r))
                    for k, r in enumerate(rows))
        for k, r in enumerate(pts):
            if len(r) != width:
                raise rd.fail(f"{where}.{key}[{k}]", f"expected {width} numbers, got {len(r)}")
            if key == "joints":
                for c, (x, jt) in enumerate(zip(r, spec.joints)):
                    lo, hi = jt.qlim
                    if not lo <= x <= hi:
                        raise rd.fail(f"{where}.joints[{k}][{c}]", f"{x:g} is outside the limits of joint {c + 1} "
                                                                   f"({jt.name}), [{lo:g}, {hi:g}]")
        o[key] = pts
        dur = t.get("duration")
        if isinstance(dur, list):
            o["duration"] = rd.vector(t, "duration", where, len(pts) - 1, positive=True)
        else:
            o["duration"] = (rd.number(t, "duration", where, positive=True),) * (len(pts) - 1)
        o["samples"] = rd.integer(t, "samples", where, default=51, minimum=3)
    else:
        shape = rd.string(t, "shape", where, choices=("rectangle", "annulus"))
        o["shape"] = shape
        if shape == "rectangle":
            o["x"] = rd.interval(t, "x", where)
            o["y"] = rd.interval(t, "y", where)
            for k in ("center", "r", "phi"):
                if k in t:
                    raise rd.fail(f"{where}.{k}", "a rectangle takes x, y, z (an annulus takes center, r, phi)")
        else:
            o["center"] = rd.vector(t, "center", where, 2, default=(0.0, 0.0))
            o["r"] = rd.interval(t, "r", where, nonnegative=True)
            o["phi"] = rd.interval(t, "phi", where, default=(-math.pi, math.pi))
            for k in ("x", "y"):
                if k in t:
                    raise rd.fail(f"{where}.{k}", "an annulus takes center, r, phi, z (a rectangle takes x, y)")
        z = t.get("z")
        o["z"] = rd.interval(t, "z", where) if isinstance(z, list) else (rd.number(t, "z", where),) * 2
        o["spacing"] = rd.number(t, "spacing", where, default=0.01, positive=True)
        o["required"] = rd.number(t, "required", where, default=1.0)
        if not 0 < o["required"] <= 1:
            raise rd.fail(f"{where}.required", f"the fraction of the area that must be reachable, in (0, 1], got "
                                               f"{o['required']:g}")
    return Task(name, kind, tuple(o.items()))


def _columns_for_pareto(rd: _Reader, doc: dict, study: Study) -> tuple:
    if "pareto" not in doc:
        return ()
    from .designs import DesignSpace
    from .evaluate import output_columns

    v = doc["pareto"]
    items = [v] if isinstance(v, dict) else v
    if not isinstance(items, list) or not all(isinstance(p, dict) for p in items):
        raise rd.fail("pareto", "expected [pareto] (x = column, y = column) or [[pareto]] tables")
    known = [c for c, kind in (*DesignSpace(study).input_columns(), *output_columns(study))
             if kind == "float" and c != "seconds"]
    out = []
    for i, p in enumerate(items):
        where = "pareto" if isinstance(v, dict) else f"pareto[{i}]"
        rd.keys(p, _PARETO, where)
        pair = (rd.string(p, "x", where), rd.string(p, "y", where))
        for k, col in zip("xy", pair):
            if col not in known:
                close = difflib.get_close_matches(col, known, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise rd.fail(f"{where}.{k}", f"no column {col!r} to minimise{hint}; the numeric columns are "
                                              f"{', '.join(known)}")
        out.append(pair)
    return tuple(out)


def parse_study(text: str | bytes, source: str = "<string>", base: str | Path | None = None) -> Study:
    """Read and validate a study file's text; `base` is the folder relative robot paths start from
    (default: the folder of `source`, else the working directory). Raises StudyFileError."""
    raw = text.encode() if isinstance(text, str) else bytes(text)
    rd = _Reader(source)
    try:
        doc = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise rd.fail("file", f"not UTF-8 text ({e})") from None
    except tomllib.TOMLDecodeError as e:
        raise StudyFileError(f"{source}: not a valid TOML file: {e}") from None
    rd.keys(doc, _TOP, "top level")
    st = doc.get("study")
    if not isinstance(st, dict):
        raise rd.fail("top level", "missing the [study] table (name = ..., robot = ...)")
    rd.keys(st, _STUDY, "study")
    name = rd.string(st, "name", "study")
    if not _IDENT.match(name):
        raise rd.fail("study.name", f"expected an identifier (letters, digits, _), got {name!r}")
    base = Path(base) if base is not None else (Path(source).parent if source != "<string>" else Path.cwd())
    robot = rd.string(st, "robot", "study", default="scara_tutorial")
    spec, robot_text = _robot_source(rd, robot, base)
    variables = _variables(rd, doc, spec)
    sampling = _sampling(rd, doc, variables)
    motors = _motors(rd, doc)
    choices = _choices(rd, doc, spec, motors, variables)
    used = {m for c in choices for m in c.motors}
    unused = [m.name for m in motors if m.name not in used]
    if unused:
        raise rd.fail("motor", f"the catalogue's {', '.join(map(repr, unused))} is chosen by no [[joint]] (motors = "
                               f"[...]): remove it or offer it on a joint")
    attributes = tuple(sorted({a for m in motors for a, _ in m.attributes}))
    for i, m in enumerate(motors):
        missing = [a for a in attributes if a not in dict(m.attributes)]
        if missing:
            raise rd.fail(f"motor[{i}] ({m.name})", f"missing the attribute{'s' if len(missing) > 1 else ''} "
                                               f"{', '.join(missing)} the other motors have (totals need it on every one)")
    tasks_in = rd.tables(doc, "task")
    if not tasks_in:
        raise rd.fail("task", "a study needs at least one [[task]] (type = 'cycle', 'trajectory' or 'workspace')")
    seen: set = set()
    tasks = tuple(_task(rd, t, i, spec, seen) for i, t in enumerate(tasks_in))
    pl = doc.get("payload", {})
    if not isinstance(pl, dict):
        raise rd.fail("payload", "expected a [payload] table (com = [...], inertia = [...])")
    rd.keys(pl, _PAYLOAD, "payload")
    com = rd.vector(pl, "com", "payload", 3, default=(0.0, 0.0, 0.0))
    inertia = rd.vector(pl, "inertia", "payload", 6, default=(0.0,) * 6)
    chunk = rd.integer(st, "chunk", "study", default=16)
    study = Study(name=name, source=source, text_sha256=hashlib.sha256(raw).hexdigest(), robot=robot,
                  robot_spec=spec, robot_text=robot_text, variables=variables, sampling=sampling, motors=motors,
                  choices=choices, tasks=tasks, payload_com=com, payload_inertia=inertia, chunk=chunk,
                  description=rd.string(st, "description", "study", default=""), attributes=attributes,
                  text=raw)
    study = dataclasses.replace(study, pareto=_columns_for_pareto(rd, doc, study))
    from .designs import count_designs

    total = count_designs(study)
    if total > MAX_DESIGNS:
        raise rd.fail("variable", f"the study expands to {total} designs, more than {MAX_DESIGNS}")
    return study


def read_study(path: str | Path) -> Study:
    """Read and validate a study file (StudyFileError naming the field; OSError when unreadable)."""
    raw, source = file_bytes(path, "study file", StudyFileError)
    return parse_study(raw, source=source, base=Path(path).parent)

