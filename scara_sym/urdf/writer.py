"""A RobotSpec (D-H or general frames) as URDF text.

Links: "world" (the root), a fixed joint "base_joint" placing "link0" (frame 0) by the robot
file's base transform, "link1".."linkN" (URDF's link i frame is joint i's motion frame, see
scara_sym/spec_frames.py; the D-H frame i where the inertia lives is placed by the <inertial>
origin), and a fixed joint "tool_joint" to the link "tool". Joint i's origin is post_{i-1} pre_i.

Motors: <limit effort velocity> at the link side (peak_torque |G|, max_speed / |G|; NO_LIMIT = 1e6 when
the motor has no limit, as URDF readers refuse inf), <dynamics damping = G^2 B, friction = |G| Tc> (the mean of |Tc_pos| and |Tc_neg|
when they differ, said in a comment), and per joint with motor data a <transmission> with the gear
ratio as <mechanicalReduction> (ROS) and Drake's <drake:rotor_inertia>, <drake:gear_ratio>, the
reflected rotor inertia G^2 Jm in a comment (Pinocchio's model.armature), and the exact motor table
(every joint has one)
in <scara_sym:motor>, which scara-sym's import reads back (so import(export) has the same dynamics).
Gravity goes in <scara_sym:gravity xyz>. Names are XML-escaped; comments hold no "--".
"""
from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from ..spec import RobotSpec
from ..spec_frames import rpy_of, splits
from .reader import DRAKE_NS, SCARA_NS, UrdfError


def _xml_ok(text: str, what: str) -> str:
    for k, ch in enumerate(text):
        o = ord(ch)
        if (o < 0x20 and ch not in "\t\n\r") or 0xD800 <= o <= 0xDFFF or o in (0xFFFE, 0xFFFF):
            raise UrdfError(f"{what} {text!r} holds the character U+{o:04X} at position {k}, which XML 1.0 cannot "
                            f"hold: rename it in the robot file")
    return text


def _comment(text: str) -> str:
    safe = "".join(ch if ch.isprintable() else "?" for ch in " ".join(text.split()))
    while "--" in safe:
        safe = safe.replace("--", "- -")
    return f"<!-- {safe.rstrip('-')} -->"


def _n(x: float) -> str:
    x = float(x)
    return "inf" if x == math.inf else repr(x + 0.0)


#: what <limit effort velocity> holds for a motor without that limit (URDF readers refuse inf)
NO_LIMIT = 1e6


def _limit(x: float) -> str:
    return _n(NO_LIMIT if math.isinf(x) else x)


def _v(v) -> str:
    return " ".join(_n(x) for x in v)


def _origin(T: np.ndarray) -> str:
    return f'<origin xyz="{_v(T[:3, 3])}" rpy="{_v(rpy_of(T[:3, :3]))}"/>'


def _unique(name: str, taken: set[str]) -> str:
    while name in taken:
        name += "_"
    taken.add(name)
    return name


def spec_to_urdf(spec: RobotSpec) -> str:
    """The URDF text of `spec` (module docstring)."""
    from ..version import VERSION

    for j in spec.joints:
        _xml_ok(j.name, f"joint {j.name!r}: the name")
    _xml_ok(spec.name, "the robot name")
    names = {j.name for j in spec.joints}
    links = set()
    world, link0, tool = (_unique(x, links) for x in ("world", "link0", "tool"))
    link_names = [link0] + [_unique(f"link{i}", links) for i in range(1, spec.n + 1)]
    base_joint, tool_joint = _unique("base_joint", names), _unique("tool_joint", names)
    parts = splits(spec)
    q = quoteattr
    L = ['<?xml version="1.0"?>',
         _comment(f"Exported by scara-sym {VERSION} from {spec.source} (sha256 {spec.text_sha256[:16]}): robot "
                  f"{spec.name!r}, {spec.n} joints {spec.joint_types}, {spec.convention_text}."),
         _comment("Rotor inertia and friction of the motors: see the transmissions (drake:rotor_inertia, "
                  "scara_sym:motor); Pinocchio's model.armature = G^2 Jm as each comment says."),
         f'<robot name={q(spec.name)} xmlns:drake="{DRAKE_NS}" xmlns:scara_sym="{SCARA_NS}">',
         f'  <scara_sym:gravity xyz="{_v(spec.gravity)}"/>',
         f"  <link name={q(world)}/>",
         f'  <joint name={q(base_joint)} type="fixed">',
         f"    {_origin(np.asarray(spec.base, dtype=float))}",
         f"    <parent link={q(world)}/>", f"    <child link={q(link0)}/>", "  </joint>",
         f"  <link name={q(link0)}/>"]
    post = np.eye(4)
    for i, (j, s) in enumerate(zip(spec.joints, parts)):
        m = j.motor
        placement = post @ s.pre
        L += [f"  <joint name={q(j.name)} type={q(j.type)}>", f"    {_origin(placement)}",
              f"    <parent link={q(link_names[i])}/>", f"    <child link={q(link_names[i + 1])}/>",
              f'    <axis xyz="{_v(s.axis)}"/>',
              f'    <limit lower="{_n(j.qlim[0])}" upper="{_n(j.qlim[1])}" effort="{_limit(m.joint_torque_limit)}" '
              f'velocity="{_limit(m.joint_speed_limit)}"/>']
        if math.isinf(m.peak_torque) or math.isinf(m.max_speed):
            L.append("    " + _comment(f"no motor limit in the robot file: {_n(NO_LIMIT)} stands for none (URDF "
                                       "requires effort and velocity); the transmission's scara_sym:motor says inf"))
        tc_pos, tc_neg = m.Tc
        friction = abs(m.G) * (tc_pos if tc_neg == -tc_pos else (abs(tc_pos) + abs(tc_neg)) / 2)
        if tc_neg != -tc_pos:
            L.append("    " + _comment(f"Coulomb friction differs by direction: |G| Tc = {abs(m.G) * tc_pos:g}, "
                                       f"{abs(m.G) * tc_neg:g}; friction below is their mean magnitude"))
        L += [f'    <dynamics damping="{_n(m.G ** 2 * m.B)}" friction="{_n(friction)}"/>', "  </joint>"]
        inertial = s.post.copy()
        inertial[:3, 3] = s.post[:3, :3] @ np.asarray(j.com) + s.post[:3, 3]
        Ixx, Iyy, Izz, Ixy, Iyz, Ixz = j.inertia
        L += [f"  <link name={q(link_names[i + 1])}>", "    <inertial>", f"      {_origin(inertial)}",
              f'      <mass value="{_n(j.mass)}"/>',
              f'      <inertia ixx="{_n(Ixx)}" ixy="{_n(Ixy)}" ixz="{_n(Ixz)}" iyy="{_n(Iyy)}" iyz="{_n(Iyz)}" '
              f'izz="{_n(Izz)}"/>', "    </inertial>", "  </link>"]
        post = s.post
    L += [f'  <joint name={q(tool_joint)} type="fixed">', f"    {_origin(post @ np.asarray(spec.tool, dtype=float))}",
          f"    <parent link={q(link_names[-1])}/>", f"    <child link={q(tool)}/>", "  </joint>",
          f"  <link name={q(tool)}/>"]
    for j in spec.joints:
        m = j.motor
        L += [f"  <transmission name={q(j.name + '_transmission')}>",
              "    " + _comment(f"motor of joint {j.name}: rotor inertia Jm = {m.Jm:g} kg m^2, gear ratio G = {m.G:g}; "
                                f"reflected at the joint G^2 Jm = {m.G ** 2 * m.Jm:g} kg m^2 (Pinocchio: armature)"),
              "    <type>transmission_interface/SimpleTransmission</type>",
              f"    <joint name={q(j.name)}><hardwareInterface>hardware_interface/EffortJointInterface"
              "</hardwareInterface></joint>",
              f"    <actuator name={q(j.name + '_motor')}>", f"      <mechanicalReduction>{_n(m.G)}</mechanicalReduction>",
              f'      <drake:rotor_inertia value="{_n(m.Jm)}"/>', f'      <drake:gear_ratio value="{_n(m.G)}"/>',
              f'      <scara_sym:motor Jm="{_n(m.Jm)}" G="{_n(m.G)}" B="{_n(m.B)}" Tc_pos="{_n(m.Tc[0])}" '
              f'Tc_neg="{_n(m.Tc[1])}" peak_torque="{_n(m.peak_torque)}" max_speed="{_n(m.max_speed)}"/>',
              "    </actuator>", "  </transmission>"]
    L.append("</robot>")
    return "\n".join(L) + "\n"
