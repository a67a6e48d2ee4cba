"""scara-sym: closed-form robot kinematics and dynamics (sympy), compiled into fast CasADi Functions.

    import scara_sym
    robot = scara_sym.load()              # the tutorial's SCARA
    robot.fk([0.785, -0.524, 0.1, 1.047])
    scara_sym.trajectory.quintic(...)     # the subpackages are attributes, imported on first use

`import scara_sym` loads only the robot runtime (casadi, numpy); matplotlib, sympy and the
optimiser's modules are imported when a subpackage that needs them is first touched.
"""
from __future__ import annotations

import importlib

from .errors import (DerivationError, GeneratedCodeError, InputError, LimitError, RobotFileError, RobotFileWarning,
                     ScaraSymError, UnreachableError)
from .robot import Robot, default_robot_file, load, shipped_robots
from .version import VERSION as __version__

#: the modules users reach as attributes of the package (`scara_sym.trajectory.quintic(...)`), imported
#: lazily on first access so that `import scara_sym` stays fast
SUBMODULES = ("animation", "cartesian", "control", "derive", "display", "generated", "identify", "ik", "numeric_ik",
              "optimize", "plots", "simulate", "sizing", "study", "sweep", "trajectory", "transforms", "urdf",
              "workspace")

__all__ = ["load", "Robot", "default_robot_file", "shipped_robots", "ScaraSymError", "RobotFileError",
           "DerivationError", "GeneratedCodeError", "InputError", "LimitError", "UnreachableError", "RobotFileWarning",
           "__version__",
           *SUBMODULES]


def __getattr__(name: str):
    if name in SUBMODULES:
        module = importlib.import_module(f"{__name__}.{name}")
        globals()[name] = module  # the next access is an ordinary attribute
        return module
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(SUBMODULES))
