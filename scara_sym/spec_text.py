"""A RobotSpec written as robot-file text (the format scara_sym.spec reads), and the TOML pieces
every writer of robot files uses (the identified robot, a design of a study, a URDF import).

    text = robot_toml(spec, description="...", comments=["identified from ..."], name="arm_identified")
    toml_string('a "name"')       # '"a \\"name\\""': a TOML basic string, safe for any text
    toml_number(0.325)            # '0.325' (repr: reading it back gives the same float)

Numbers are written with repr (17 significant digits); text (names, descriptions) as TOML basic
strings with every quote, backslash and control character escaped, so nothing from outside can
end a string or add a key; comment lines keep only printable characters on one line. Both forms
of the robot file are written: D-H rows (alpha, a, d or theta, offset) or general joint frames
(origin = { xyz, rpy }, axis), as the spec has them. Model layer: imports only the spec and errors.
"""
from __future__ import annotations

import math

from .errors import RobotFileError
from .spec import IDENTITY4, Motor, RobotSpec

__all__ = ["toml_string", "toml_number", "toml_vector", "toml_comment", "motor_table", "robot_toml"]


def toml_string(text: str) -> str:
    """`text` as a TOML basic string: "...", with \\ " and control characters escaped."""
    out = ['"']
    for ch in str(text):
        code = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif code < 0x20 or code == 0x7F or 0xD800 <= code <= 0xDFFF:
            out.append(f"\\u{code:04X}" if code < 0xD800 else "\\uFFFD")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def toml_number(x: float, infinite: bool = False) -> str:
    """x as a TOML float that reads back as the same float; inf only with `infinite` (else an error:
    a robot file's numbers are finite)."""
    x = float(x)
    if math.isinf(x) and infinite:
        return "inf" if x > 0 else "-inf"
    if not math.isfinite(x):
        raise RobotFileError(f"robot file text: {x!r} cannot be written as a robot-file number")
    return repr(x + 0.0)  # + 0.0: -0.0 reads and writes as 0.0


def toml_vector(v, infinite: bool = False) -> str:
    return "[" + ", ".join(toml_number(x, infinite) for x in v) + "]"


def toml_comment(line: str) -> str:
    """A comment line: '# ' and the text on one line, printable characters only."""
    return "# " + "".join(ch if ch.isprintable() else " " for ch in " ".join(str(line).split()))


def motor_table(m: Motor) -> str:
    """The joint's motor = { ... } line (peak_torque and max_speed only when the file gives them)."""
    fields = [f"Jm = {toml_number(m.Jm)}", f"G = {toml_number(m.G)}", f"B = {toml_number(m.B)}",
              f"Tc = {toml_vector(m.Tc)}"]
    if math.isfinite(m.peak_torque):
        fields.append(f"peak_torque = {toml_number(m.peak_torque)}")
    if math.isfinite(m.max_speed):
        fields.append(f"max_speed = {toml_number(m.max_speed)}")
    return "motor = { " + ", ".join(fields) + " }"


def robot_toml(spec: RobotSpec, description: str | None = None, comments=(), name: str | None = None) -> str:
    """The robot file text of `spec` (its name and description, or the ones given), with `comments` as
    header lines; parse_robot of the text gives the same robot."""
    lines = [toml_comment(c) for c in comments]
    lines += [f"name = {toml_string(spec.name if name is None else name)}",
              f"description = {toml_string(spec.description if description is None else description)}",
              f"convention = {toml_string(spec.convention)}",
              f"gravity = {toml_vector(spec.gravity)}"]
    for key, T in (("base", spec.base), ("tool", spec.tool)):
        if tuple(map(tuple, T)) != IDENTITY4:
            lines.append(f"{key} = [" + ", ".join(toml_vector(row) for row in T) + "]")
    for j in spec.joints:
        lines += ["", "[[joint]]", f"name = {toml_string(j.name)}", f"type = {toml_string(j.type)}"]
        if j.frame is not None:
            lines += [f"origin = {{ xyz = {toml_vector(j.frame.xyz)}, rpy = {toml_vector(j.frame.rpy)} }}",
                      f"axis = {toml_vector(j.frame.axis)}"]
        else:
            lines += [f"alpha = {toml_number(j.alpha)}", f"a = {toml_number(j.a)}",
                      f"d = {toml_number(j.d)}" if j.type == "revolute" else f"theta = {toml_number(j.theta)}"]
        if j.offset or j.frame is None:
            lines.append(f"offset = {toml_number(j.offset)}")
        lines += [f"qlim = {toml_vector(j.qlim)}", f"mass = {toml_number(j.mass)}", f"com = {toml_vector(j.com)}",
                  f"inertia = {toml_vector(j.inertia)}   # [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the centre of mass",
                  motor_table(j.motor)]
    return "\n".join(lines) + "\n"
