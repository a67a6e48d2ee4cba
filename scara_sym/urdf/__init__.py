"""URDF in and out: a URDF's serial chain as a robot file in general joint frames, and any robot
file (D-H or general) as URDF.

    from scara_sym import urdf
    imported = urdf.import_urdf("arm.urdf", base="base_link", tip="tool0")   # .toml (text), .notices
    spec = urdf.import_spec("arm.urdf")                                       # the RobotSpec itself
    text = urdf.export_urdf(spec)                                             # URDF text

`scara_sym.load("arm.urdf", base=..., tip=...)` imports, derives (cached) and opens the robot;
`scara-sym import-urdf` and `scara-sym export-urdf` do the same on the command line.
reader.py parses the XML safely (no entity expansion) with every element's line; chain.py picks
the chain and merges fixed links; writer.py writes URDF.
"""
from __future__ import annotations

from pathlib import Path

from ..spec import RobotSpec, parse_robot
from .chain import Imported, import_chain, robot_name, toml_string
from .reader import UrdfError, UrdfModel, parse_urdf, read_urdf
from .writer import spec_to_urdf

__all__ = ["import_urdf", "import_spec", "export_urdf", "Imported", "UrdfError", "UrdfModel", "parse_urdf", "read_urdf",
           "robot_name", "toml_string"]


def import_urdf(source: str | Path | bytes, base: str | None = None, tip: str | None = None,
                motors: dict | None = None, name: str | None = None) -> Imported:
    """The chain of a URDF (a path, or the document's bytes) from `base` to `tip` as a robot file.

    base: the base link (default the root); tip: the tip link (default the single leaf below the base);
    motors: {joint name: {Jm, G, B, Tc, peak_torque, max_speed}} at the motor shaft, overriding what the
    file gives (the URDF's limits and friction are link-side: divided by the gear ratio); name: the robot
    file's name (default the URDF robot's, made an identifier). Returns an `Imported` (its `toml`
    parses with scara_sym.spec.parse_robot; `notices` says what was ignored or held). UrdfError
    (a RobotFileError) names the element and line of anything refused."""
    model = parse_urdf(source, "<bytes>") if isinstance(source, bytes) else read_urdf(source)
    imported = import_chain(model, base=base, tip=tip, motors=motors, name=name)
    parse_robot(imported.toml, source=f"{model.source} (imported)")  # valid, or the reason now
    return imported


def import_spec(source: str | Path | bytes, **options) -> RobotSpec:
    """The RobotSpec of `import_urdf(source, **options)`."""
    imported = import_urdf(source, **options)
    label = "<bytes>" if isinstance(source, bytes) else str(source)
    return parse_robot(imported.toml, source=f"{label} (imported)")


def export_urdf(spec: RobotSpec | str | Path) -> str:
    """The URDF text of a RobotSpec or a robot file (D-H or general frames)."""
    if not isinstance(spec, RobotSpec):
        from ..spec import read_robot

        spec = read_robot(spec)
    return spec_to_urdf(spec)
