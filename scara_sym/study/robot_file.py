"""A design as a robot file, ready to derive (`scara-sym derive best_cycle_time.toml`): every field of
its RobotSpec written out, the design's numbers in place, strings as escaped TOML literals."""
from __future__ import annotations

import json
import math

__all__ = ["robot_file_text"]


def _num(x: float) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"robot_file_text: {x!r} has no place in a robot file")
    return repr(x)


def _vec(v) -> str:
    return "[" + ", ".join(_num(x) for x in v) + "]"


def _str(s: str) -> str:
    return json.dumps(str(s), ensure_ascii=True)  # a TOML basic string: the JSON escapes are TOML's


def robot_file_text(spec, name: str, comment: str = "") -> str:
    """The robot file of `spec` under the robot name `name` (a Python identifier); `comment` lines
    go first, each behind '# '. Reading it back gives the same spec (scara_sym.spec.parse_robot)."""
    lines = [f"# {c}" for c in comment.splitlines()]
    lines += [f"name = {_str(name)}", f"description = {_str(spec.description)}",
              f"convention = {_str(spec.convention)}", f"gravity = {_vec(spec.gravity)}"]
    for key in ("base", "tool"):
        T = getattr(spec, key)
        lines.append(f"{key} = [" + ", ".join(_vec(r) for r in T) + "]")
    for j in spec.joints:
        m = j.motor
        lines += ["", "[[joint]]", f"name = {_str(j.name)}", f"type = {_str(j.type)}", f"alpha = {_num(j.alpha)}",
                  f"a = {_num(j.a)}"]
        lines.append(f"d = {_num(j.d)}" if j.type == "revolute" else f"theta = {_num(j.theta)}")
        lines += [f"offset = {_num(j.offset)}", f"qlim = {_vec(j.qlim)}", f"mass = {_num(j.mass)}",
                  f"com = {_vec(j.com)}", f"inertia = {_vec(j.inertia)}"]
        motor = [f"Jm = {_num(m.Jm)}", f"G = {_num(m.G)}", f"B = {_num(m.B)}", f"Tc = {_vec(m.Tc)}"]
        if math.isfinite(m.peak_torque):
            motor.append(f"peak_torque = {_num(m.peak_torque)}")
        if math.isfinite(m.max_speed):
            motor.append(f"max_speed = {_num(m.max_speed)}")
        lines.append("motor = { " + ", ".join(motor) + " }")
    return "\n".join(lines) + "\n"
