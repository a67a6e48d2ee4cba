"""A RobotSpec written back as a robot file (the format of scara_sym/robots/scara_tutorial.toml; the
text from scara_sym.spec_text.robot_toml, the one writer of robot files).

    text = robot_toml(spec, description="...", comments=["identified from ..."])
    write_robot_file("IDENTIFIED.toml", spec, ...)      # checked by reading it back, then written whole

Numbers are written with repr (17 significant digits: reading the file gives the same floats);
text (the name, the description, joint names) as TOML basic strings with every quote, backslash and
control character escaped, so nothing from outside can end a string or add a key. Comment lines
keep only printable characters on one line each. Before writing, the text is read back with the
robot file reader (scara_sym.spec.parse_robot: every physical check) and compared with `spec`.
"""
from __future__ import annotations

from pathlib import Path

from ..errors import RobotFileError
from ..spec import RobotSpec, parse_robot
from ..spec_text import robot_toml, toml_string

__all__ = ["toml_string", "robot_toml", "write_robot_file"]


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
