"""A RobotSpec written back as a robot file (the format of scara_sym/robots/scara_tutorial.toml).

    text = robot_toml(spec, description="...", comments=["identified from ..."])
    write_robot_file("IDENTIFIED.toml", spec, ...)      # checked by reading it back, then written whole

Numbers are written with repr (17 significant digits: reading the file gives the same floats);
text (the name, the description, joint names) as TOML basic strings with every quote, backslash and
control character escaped, so nothing from outside can end a string or add a key. Comment lines
keep only printable characters on one line each. Before writing, the text is read back with the
robot file reader (scara_sym.spec.parse_robot: every physical check) and compared with `spec`.
"""
from __future__ import annotations

import math
from pathlib import Path

from ..errors import RobotFileError
from ..spec import IDENTITY4, RobotSpec, parse_robot

__all__ = ["toml_string", "robot_toml", "write_robot_file"]


def toml_string(text: str) -> str:
    """`text` as a TOML basic string: "...", with \\ " and control characters escaped."""
    out = ['"']
    for ch in str(text):
        code = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif code < 0x20 or code == 0x7F or 0xD800 <= code <= 0xDFFF:
            out.append(f"\\u{code:04X}" if code < 0xD800 else "\\uFFFD")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _num(x: float) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise RobotFileError(f"robot_toml: {x!r} cannot be written as a robot-file number")
    return repr(x)


def _vec(v) -> str:
    return "[" + ", ".join(_num(x) for x in v) + "]"


def _comment(line: str) -> str:
    return "# " + "".join(ch if ch.isprintable() else " " for ch in " ".join(str(line).split()))


def robot_toml(spec: RobotSpec, description: str | None = None, comments=(), name: str | None = None) -> str:
    """The robot file text of `spec` (its name, or `name`; its description, or `description`), with
    `comments` as header lines."""
    lines = [_comment(c) for c in comments]
    lines += [f"name = {toml_string(spec.name if name is None else name)}",
              f"description = {toml_string(spec.description if description is None else description)}",
              f"convention = {toml_string(spec.convention)}",
              f"gravity = {_vec(spec.gravity)}"]
    for key, T in (("base", spec.base), ("tool", spec.tool)):
        if tuple(map(tuple, T)) != IDENTITY4:
            lines.append(f"{key} = [" + ", ".join(_vec(row) for row in T) + "]")
    for j in spec.joints:
        lines += ["", "[[joint]]", f"name = {toml_string(j.name)}", f"type = {toml_string(j.type)}",
                  f"alpha = {_num(j.alpha)}", f"a = {_num(j.a)}"]
        lines.append(f"d = {_num(j.d)}" if j.type == "revolute" else f"theta = {_num(j.theta)}")
        lines += [f"offset = {_num(j.offset)}", f"qlim = {_vec(j.qlim)}", f"mass = {_num(j.mass)}",
                  f"com = {_vec(j.com)}", f"inertia = {_vec(j.inertia)}   # [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the "
                                                                   f"centre of mass"]
        m = j.motor
        fields = [f"Jm = {_num(m.Jm)}", f"G = {_num(m.G)}", f"B = {_num(m.B)}", f"Tc = {_vec(m.Tc)}"]
        if math.isfinite(m.peak_torque):
            fields.append(f"peak_torque = {_num(m.peak_torque)}")
        if math.isfinite(m.max_speed):
            fields.append(f"max_speed = {_num(m.max_speed)}")
        lines.append("motor = { " + ", ".join(fields) + " }")
    return "\n".join(lines) + "\n"


def write_robot_file(path, spec: RobotSpec, description: str | None = None, comments=(), name: str | None = None) -> str:
    """Write `spec` as a robot file at `path` (robot_toml), after reading the text back (every check of the
    reader) and comparing it with spec; written to a temporary file, then renamed. Returns the text."""
    text = robot_toml(spec, description, comments, name)
    path = Path(path)
    back = parse_robot(text, source=str(path))
    if back.params() != spec.params() or back.n != spec.n or back.base != tuple(map(tuple, spec.base)):
        raise RobotFileError(f"{path}: the robot file written does not read back as the robot it describes")
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return text
