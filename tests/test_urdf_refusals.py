"""What the URDF import refuses, each with the element and its line; XML that is not a URDF or is
not well-formed; the billion-laughs file refused at once; a fuzz of mutated elements and attributes
that raises nothing but ScaraSymErrors (no derivation: the import and the robot file's checks)."""
from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scara_sym.errors import ScaraSymError
from scara_sym.urdf import UrdfError, import_urdf

HERE = Path(__file__).resolve().parent / "robots" / "urdf"
PENDULUM = (HERE / "pendulum2.urdf").read_text()
PANDA = (HERE / "panda_like.urdf").read_text()
ELBOW, LOOP, LOWER, ORIGIN = 'name="elbow"', 'name="loop"', '<link name="lower"', 'xyz="0 0 1.0"'



def _refused(text: str, *patterns: str, **kw) -> str:
    with pytest.raises(UrdfError) as e:
        import_urdf(text.encode(), **kw)
    msg = str(e.value)
    for p in patterns:
        assert re.search(p, msg), f"{p!r} not in {msg!r}"
    return msg


def _line(text: str, needle: str) -> int:
    return next(k for k, line in enumerate(text.splitlines(), start=1) if needle in line)


@pytest.mark.parametrize("kind", ["floating", "planar"])
def test_floating_and_planar_joints_on_the_chain(kind):
    text = PENDULUM.replace('<joint name="elbow" type="revolute">', f'<joint name="elbow" type="{kind}">')
    _refused(text, f"line {_line(text, ELBOW)}: <joint name='elbow' type='{kind}'>", f"a {kind} joint")


def test_mimic_joint_on_the_chain():
    text = PENDULUM.replace('<dynamics damping="0.05" friction="0.02"/>',
                            '<dynamics damping="0.05" friction="0.02"/>\n    <mimic joint="shoulder"/>')
    _refused(text, f"line {_line(text, ELBOW)}:", "mimic joint", f"<mimic> at line {_line(text, '<mimic')}")


def test_closed_loop():
    text = PENDULUM.replace("</robot>", '<joint name="loop" type="fixed"><parent link="lower"/><child link="upper"/>'
                                        "</joint>\n</robot>")
    _refused(text, f"line {_line(text, LOOP)}", "closed loop", "'shoulder'")


def test_a_cycle_without_a_root():
    text = PENDULUM.replace('<parent link="world"/>', '<parent link="lower"/>')
    _refused(text, "closed loop")


def test_branch_between_base_and_tip():
    msg = _refused(PANDA, "a branch between base and tip", "panda_finger_joint1", f"line {_line(PANDA, 'panda_finger_joint1')}",
                   tip="panda_hand_tcp")
    assert "choose a tip in that branch" in msg


def test_missing_inertial_on_a_moving_link():
    text = re.sub(r'<link name="lower">.*?</link>', '<link name="lower"/>', PENDULUM, flags=re.S)
    _refused(text, f"line {_line(text, LOWER)}: <link name='lower'>", "no <inertial>", "singular")


def test_zero_mass_on_a_moving_link():
    text = PENDULUM.replace('<mass value="0.7"/>', '<mass value="0.0"/>')
    _refused(text, "<link name='lower'>", "mass 0 kg", "singular")


def test_an_inertia_no_body_has_names_the_link():
    text = PENDULUM.replace('ixx="0.0094" iyy="0.0094" izz="0.0003"', 'ixx="0.0094" iyy="0.0001" izz="0.0003"')
    _refused(text, "<link name='lower'>", "triangle inequality")


def test_unknown_joint_type_and_missing_limit():
    text = PENDULUM.replace('type="revolute">\n    <parent link="upper"/>', 'type="hinge">\n    <parent link="upper"/>')
    _refused(text, "unknown joint type 'hinge'", f"line {_line(text, 'hinge')}")
    text = re.sub(r'(<joint name="elbow".*?)<limit[^>]*/>', r"\1", PENDULUM, flags=re.S)
    _refused(text, "no <limit", "'elbow'")
    text = PENDULUM.replace('lower="-3.14" upper="3.14" effort="20"', 'lower="1" upper="1" effort="20"')
    _refused(text, "lower 1 must be below upper 1")


def test_bad_numbers_name_the_attribute():
    _refused(PENDULUM.replace('xyz="0 0 1.0"', 'xyz="0 zero 1.0"'), f"line {_line(PENDULUM, ORIGIN)}",
             "<origin> in <joint name='shoulder'>", "xyz='0 zero 1.0'", "not a number")
    _refused(PENDULUM.replace('xyz="0 0 1.0"', 'xyz="0 1.0"'), "expected 3 numbers")
    _refused(PENDULUM.replace('<mass value="1.0"/>', '<mass value="${m}"/>'), "xacro")
    _refused(PENDULUM.replace('<mass value="1.0"/>', '<mass value="nan"/>'), "not a finite number")
    _refused(PENDULUM.replace('<axis xyz="0 1 0"/>', '<axis xyz="0 0 0"/>'), "must not be zero")


def test_base_and_tip_choices():
    _refused(PANDA, r"3 leaves \('panda_leftfinger', 'panda_rightfinger', 'panda_hand_tcp'\)|3 leaves")
    _refused(PENDULUM, "no link 'lowr' for the tip", "did you mean 'lower'", tip="lowr")
    _refused(PENDULUM, "not below the base", base="lower", tip="upper")
    _refused(PENDULUM, "no revolute, continuous or prismatic joint", base="lower", tip="lower")


def test_not_urdf_and_malformed_xml():
    _refused('<?xml version="1.0"?><sdf version="1.6"><model name="x"/></sdf>', "not a URDF", "<sdf>", "SDFormat")
    _refused("<robot><link name='a'></robot>", "not well-formed XML", "line 1")
    _refused("name = 'a toml file'\n", "not well-formed XML")
    _refused(b"\xff\xfe<\x00r\x00".decode("latin-1"), "XML")
    _refused("<robot name='x'/>", "at least one <link>")


def test_billion_laughs_is_refused_at_once():
    ents = "".join(f'<!ENTITY l{i} "{("&l%d;" % (i - 1)) * 10}">' for i in range(1, 12))
    bomb = f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY l0 "lol">{ents}]><robot name="&l11;"><link name="a"/></robot>'
    t0 = time.perf_counter()
    _refused(bomb, "refused", "entities")
    assert time.perf_counter() - t0 < 5.0  # a generous bound: expanding it would take hours and terabytes
    external = '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]><robot name="&e;"/>'
    _refused(external, "refused")


def test_meshes_are_ignored_with_one_notice():
    text = PENDULUM.replace('<link name="upper">', '<link name="upper"><visual><geometry><mesh filename="a.dae"/>'
                                                   '</geometry></visual><collision><geometry><box size="1 1 1"/>'
                                                   '</geometry></collision>')
    text = text.replace('<link name="lower">', '<link name="lower"><visual><geometry><mesh filename="b.stl"/></geometry>'
                                               '</visual>')
    notices = import_urdf(text.encode()).notices
    assert sum("not read" in n and "<visual>" in n for n in notices) == 1


# -- fuzz -------------------------------------------------------------------------------------------

_ELEMENTS = re.findall(r"<(\w+)", PENDULUM)
_ATTRS = sorted(set(re.findall(r'(\w+)="', PENDULUM)))
_VALUES = ["", "0", "-1", "1e400", "nan", "inf", "a b c", "0 0", "1 2 3 4", "world", "upper", "lower", "fixed",
           "continuous", "prismatic", "floating", "&amp;", "\u00e9", "1e-300", "-0", "3.14 0 0", "0 0 1"]


@st.composite
def mutated(draw):
    text = PENDULUM
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["attr", "drop_attr", "drop_element", "duplicate", "rename", "truncate"]))
        if kind == "attr":
            a = draw(st.sampled_from(_ATTRS))
            spots = [m.start() for m in re.finditer(rf'{a}="[^"]*"', text)]
            if spots:
                at = draw(st.sampled_from(spots))
                end = text.index('"', text.index('"', at) + 1)
                v = draw(st.sampled_from(_VALUES) | st.text(max_size=8).map(lambda s: s.replace('"', "").replace("<", "")
                                                                            .replace("&", "")))
                text = text[:at] + f'{a}="{v}"' + text[end + 1:]
        elif kind == "drop_attr":
            a = draw(st.sampled_from(_ATTRS))
            text = re.sub(rf' {a}="[^"]*"', "", text, count=1)
        elif kind == "drop_element":
            tag = draw(st.sampled_from(_ELEMENTS[1:]))
            text = re.sub(rf"<{tag}\b[^>]*/>|<{tag}\b[^>]*>.*?</{tag}>", "", text, count=1, flags=re.S)
        elif kind == "duplicate":
            tag = draw(st.sampled_from(["link", "joint", "origin", "axis", "limit", "inertial", "mass"]))
            m = re.search(rf"<{tag}\b[^>]*/>|<{tag}\b[^>]*>.*?</{tag}>", text, flags=re.S)
            if m:
                text = text[:m.end()] + m.group(0) + text[m.end():]
        elif kind == "rename":
            tag = draw(st.sampled_from(_ELEMENTS))
            new = draw(st.sampled_from(["sdf", "joint", "link", "frame", "x"]))
            text = re.sub(rf"<(/?){tag}\b", rf"<\g<1>{new}", text, count=2)
        else:
            text = text[:draw(st.integers(0, len(text)))]
    return text


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_fuzz_gives_only_scara_sym_errors(text):
    try:
        imported = import_urdf(text.encode())
    except ScaraSymError:
        return
    assert imported.toml.startswith("# Imported by scara-sym")
