"""scara_sym.spec_text, the one writer of robot files (the identified robot, a study's design, a URDF
import's motors): its text reads back as the same robot, in both forms of the file."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import scara_sym
from scara_sym import urdf
from scara_sym.errors import RobotFileError
from scara_sym.spec import parse_robot, read_robot
from scara_sym.spec_text import robot_toml, toml_string

ROBOTS = Path(__file__).resolve().parent / "robots"


def _specs():
    yield "scara_tutorial", read_robot(scara_sym.default_robot_file())
    for name in ("prrr_standard", "twisted_arm", "rp_arm"):
        yield name, read_robot(ROBOTS / f"{name}.toml")
    # general joint frames: a skew axis, fixed links merged, a tool; a six-axis arm
    yield "arm3_fixed_tool", urdf.import_spec(ROBOTS / "urdf" / "arm3_fixed_tool.urdf", tip="tool")
    yield "ur5_like", urdf.import_spec(ROBOTS / "urdf" / "ur5_like.urdf")


@pytest.mark.parametrize("name, spec", list(_specs()), ids=[n for n, _ in _specs()])
def test_the_text_reads_back_as_the_same_robot(name, spec):
    back = parse_robot(robot_toml(spec), source=f"<{name}>")
    assert back.convention == spec.convention
    assert back.params() == spec.params()
    assert back.base == spec.base and back.tool == spec.tool
    for a, b in zip(back.joints, spec.joints):
        assert (a.name, a.type, a.qlim, a.frame, a.alpha, a.a, a.d, a.theta, a.offset) == \
               (b.name, b.type, b.qlim, b.frame, b.alpha, b.a, b.d, b.theta, b.offset)


def test_outside_text_stays_inside_its_string_and_numbers_are_finite():
    spec = read_robot(scara_sym.default_robot_file())
    evil = 'x"\nname = "pwned"\n[[joint]]\\'
    text = robot_toml(spec, description=evil, comments=["line one\nname = 'no'"])
    back = parse_robot(text, source="<evil>")
    assert back.description == evil and back.name == spec.name
    assert toml_string("\x00\u2028") == '"\\u0000\u2028"'
    bad = dataclasses.replace(spec, gravity=(0.0, 0.0, float("nan")))
    with pytest.raises(RobotFileError, match="cannot be written"):
        robot_toml(bad)
