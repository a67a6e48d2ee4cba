"""Robot files: the documented names of the robot model, re-exported from `scara_sym.spec`.

The model and its reader moved to the runtime's bottom layer (scara_sym/spec.py); this module
keeps the documented import path `scara_sym.derive.robot_file` working (docs/api.md, "Robot
files" and "RobotSpec, Joint, Motor"). New code imports from `scara_sym.spec`.
"""
from __future__ import annotations

from scara_sym.spec import GLOBAL_PARAMS, LINK_PARAMS, Joint, Motor, RobotSpec, parse_robot, read_robot

__all__ = ["read_robot", "parse_robot", "RobotSpec", "Joint", "Motor", "LINK_PARAMS", "GLOBAL_PARAMS"]
