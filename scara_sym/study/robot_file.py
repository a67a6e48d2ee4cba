"""A design as a robot file, ready to derive (`scara-sym derive best_cycle_time.toml`): every field of
its RobotSpec written out by scara_sym.spec_text.robot_toml (the one writer of robot files), the
design's numbers in place, strings as escaped TOML literals."""
from __future__ import annotations

from ..spec_text import robot_toml

__all__ = ["robot_file_text"]


def robot_file_text(spec, name: str, comment: str = "") -> str:
    """The robot file of `spec` under the robot name `name` (a Python identifier); `comment` lines
    go first, each behind '# '. Reading it back gives the same spec (scara_sym.spec.parse_robot)."""
    return robot_toml(spec, comments=comment.splitlines(), name=name)
