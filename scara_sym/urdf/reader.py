"""Reading a URDF file safely into plain records (links, joints, transmissions), each with its line.

The XML is parsed by defusedxml (entity declarations, external references and DTD-driven
expansion refused: a billion-laughs file stops at its first entity declaration), with expat's
line number recorded for every element, so each message names the element and the line. The
values are checked as they are read (numbers finite, vectors of three, required attributes); what
the model means (the chain, merging, refusals of joint kinds) is chain.py's business.

Read: <robot name>, <link name> with <inertial> (<origin xyz rpy>, <mass value>, <inertia ixx ixy
ixz iyy iyz izz>), <joint name type> with <origin>, <parent link>, <child link>, <axis xyz>
(default [1, 0, 0], URDF's), <limit lower upper effort velocity>, <dynamics damping friction>,
<mimic joint>; <transmission> with <joint name> and <actuator> (<mechanicalReduction>,
<drake:rotor_inertia value>, <drake:gear_ratio value>, and the <scara_sym:motor .../> scara-sym
writes). <visual>, <collision>, <material>, <gazebo> and the rest are not read (noted once).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from ..errors import RobotFileError
from ..spec import file_bytes

#: the namespaces of the extension elements read here
DRAKE_NS = "http://drake.mit.edu"
SCARA_NS = "urn:scara-sym"
#: joint types of the URDF specification
URDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
#: the largest URDF file read (bytes): far beyond any robot description
MAX_BYTES = 64 * 2 ** 20


class UrdfError(RobotFileError):
    """A URDF file that cannot be read or describes what scara-sym does not model (names the element and line)."""


@dataclass(frozen=True)
class Inertial:
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    mass: float
    inertia: tuple[float, float, float, float, float, float]  # [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]
    line: int


@dataclass(frozen=True)
class Link:
    name: str
    line: int
    inertial: Inertial | None
    geometry: bool  # it has <visual> or <collision> (not read)


@dataclass(frozen=True)
class Limit:
    lower: float
    upper: float
    effort: float | None
    velocity: float | None
    line: int


@dataclass(frozen=True)
class UJoint:
    name: str
    type: str
    line: int
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    axis_line: int | None
    limit: Limit | None
    damping: float
    friction: float
    mimic_line: int | None


@dataclass(frozen=True)
class Transmission:
    joint: str
    line: int
    G: float | None = None
    Jm: float | None = None
    motor: dict | None = None  # the exact motor table scara-sym wrote (<scara_sym:motor>)


@dataclass
class UrdfModel:
    name: str
    source: str
    links: dict[str, Link] = field(default_factory=dict)
    joints: dict[str, UJoint] = field(default_factory=dict)
    transmissions: dict[str, Transmission] = field(default_factory=dict)
    ignored: set[str] = field(default_factory=set)  # what was not read (visual, collision, ...)
    gravity: tuple[float, float, float] | None = None  # <scara_sym:gravity xyz> (scara-sym's export)


class _LineBuilder(ET.TreeBuilder):
    """A TreeBuilder that records the line of each element's start tag."""

    def __init__(self):
        super().__init__()
        self.lines: dict[int, int] = {}
        self.parser = None

    def start(self, tag, attrs):
        el = super().start(tag, attrs)
        self.lines[id(el)] = self.parser.parser.CurrentLineNumber
        return el


def _parse_xml(data: bytes, source: str) -> tuple[ET.Element, dict[int, int]]:
    builder = _LineBuilder()
    parser = DefusedXMLParser(target=builder, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    builder.parser = parser
    try:
        parser.feed(data)
        root = parser.close()
    except DefusedXmlException as e:
        raise UrdfError(f"{source}: refused: the XML declares entities or external references ({e!r}); a URDF "
                        f"needs neither, and expanding them is how an XML bomb works") from None
    except ET.ParseError as e:
        raise UrdfError(f"{source}: not well-formed XML: {e}") from None
    except (ValueError, RecursionError, UnicodeError) as e:
        raise UrdfError(f"{source}: not readable as XML: {e}") from None
    return root, builder.lines


class _Doc:
    """Attribute and number readers that name the element and its line in every message."""

    def __init__(self, source: str, lines: dict[int, int]):
        self.source = source
        self.lines = lines

    def line(self, el: ET.Element) -> int:
        return self.lines.get(id(el), 0)

    def where(self, el: ET.Element, owner: ET.Element | None = None) -> str:
        def tag(e):
            name = e.get("name")
            return f"<{_local(e.tag)}{' name=' + repr(name) if name is not None else ''}>"
        inside = f" in {tag(owner)}" if owner is not None and owner is not el else ""
        return f"{self.source}: line {self.line(el)}: {tag(el)}{inside}"

    def fail(self, el: ET.Element, msg: str, owner: ET.Element | None = None) -> UrdfError:
        return UrdfError(f"{self.where(el, owner)}: {msg}")

    def attr(self, el: ET.Element, key: str, owner=None, default: str | None = None, kind: str = "") -> str:
        v = el.get(key)
        if v is None:
            if default is None:
                raise self.fail(el, f"missing attribute {key!r}{kind}", owner)
            return default
        return v

    def number(self, el: ET.Element, key: str, owner=None, default: float | None = None) -> float:
        if default is not None and el.get(key) is None:
            return default
        return self.float_of(el, key, self.attr(el, key, owner, kind=" (a number)"), owner)

    def float_of(self, el, key, raw: str, owner=None) -> float:
        try:
            v = float(raw)
        except ValueError:
            hint = " (a xacro expression: run xacro on the file first)" if "$" in raw else ""
            raise self.fail(el, f"{key}={raw!r} is not a number{hint}", owner) from None
        if not math.isfinite(v):
            raise self.fail(el, f"{key}={raw!r} is not a finite number", owner)
        return v

    def vector(self, el: ET.Element | None, key: str, owner=None, default=(0.0, 0.0, 0.0)) -> tuple[float, float, float]:
        if el is None or el.get(key) is None:
            return tuple(default)  # type: ignore[return-value]
        raw = el.get(key)
        parts = raw.split()
        if len(parts) != 3:
            hint = " (a xacro expression: run xacro on the file first)" if "$" in raw else ""
            raise self.fail(el, f"{key}={raw!r}: expected 3 numbers separated by spaces{hint}", owner)
        out = []
        for part in parts:
            try:
                out.append(self.float_of(el, key, part, owner))
            except UrdfError as e:
                raise self.fail(el, f"{key}={raw!r}: {str(e).rsplit(': ', 1)[-1]} ({part!r})", owner) from None
        return tuple(out)  # type: ignore[return-value]


def _local(tag) -> str:
    return tag.split("}", 1)[1] if isinstance(tag, str) and tag.startswith("{") else str(tag)


def _one(doc: _Doc, el: ET.Element, tag: str, owner=None) -> ET.Element | None:
    found = [c for c in el if c.tag == tag]
    if len(found) > 1:
        raise doc.fail(found[1], f"a second <{tag}> (line {doc.line(found[0])} has the first): give one", owner or el)
    return found[0] if found else None


def _origin(doc: _Doc, el: ET.Element):
    o = _one(doc, el, "origin")
    return doc.vector(o, "xyz", el), doc.vector(o, "rpy", el)


def _inertial(doc: _Doc, link: ET.Element) -> Inertial | None:
    el = _one(doc, link, "inertial")
    if el is None:
        return None
    xyz, rpy = _origin(doc, el)
    m = _one(doc, el, "mass", link)
    if m is None:
        raise doc.fail(el, "missing <mass value=...>", link)
    mass = doc.number(m, "value", link)
    i = _one(doc, el, "inertia", link)
    if i is None:
        raise doc.fail(el, "missing <inertia ixx= ixy= ixz= iyy= iyz= izz=>", link)
    ixx, ixy, ixz, iyy, iyz, izz = (doc.number(i, k, link, default=0.0) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    return Inertial(xyz=xyz, rpy=rpy, mass=mass, inertia=(ixx, iyy, izz, ixy, iyz, ixz), line=doc.line(el))


def _joint(doc: _Doc, el: ET.Element) -> UJoint:
    name = doc.attr(el, "name")
    jtype = doc.attr(el, "type")
    if jtype not in URDF_JOINT_TYPES:
        raise doc.fail(el, f"unknown joint type {jtype!r}; URDF's are {', '.join(URDF_JOINT_TYPES)}")
    links = {}
    for role in ("parent", "child"):
        r = _one(doc, el, role)
        if r is None:
            raise doc.fail(el, f"missing <{role} link=...>")
        links[role] = doc.attr(r, "link", el)
    xyz, rpy = _origin(doc, el)
    a = _one(doc, el, "axis")
    axis = doc.vector(a, "xyz", el, default=(1.0, 0.0, 0.0))
    lim = _one(doc, el, "limit")
    limit = None
    if lim is not None:
        # "inf" (no limit) reads as no limit
        effort = math.nan if lim.get("effort") == "inf" else doc.number(lim, "effort", el, default=math.nan)
        velocity = math.nan if lim.get("velocity") == "inf" else doc.number(lim, "velocity", el, default=math.nan)
        limit = Limit(lower=doc.number(lim, "lower", el, default=0.0), upper=doc.number(lim, "upper", el, default=0.0),
                      effort=None if math.isnan(effort) else effort, velocity=None if math.isnan(velocity) else velocity,
                      line=doc.line(lim))
    dyn = _one(doc, el, "dynamics")
    damping = doc.number(dyn, "damping", el, default=0.0) if dyn is not None else 0.0
    friction = doc.number(dyn, "friction", el, default=0.0) if dyn is not None else 0.0
    for key, v, e in (("damping", damping, dyn), ("friction", friction, dyn)):
        if v < 0:
            raise doc.fail(e, f"{key}={v:g} must be >= 0", el)
    mimic = _one(doc, el, "mimic")
    return UJoint(name=name, type=jtype, line=doc.line(el), parent=links["parent"], child=links["child"], xyz=xyz,
                  rpy=rpy, axis=axis, axis_line=doc.line(a) if a is not None else None, limit=limit, damping=damping,
                  friction=friction, mimic_line=doc.line(mimic) if mimic is not None else None)


_MOTOR_ATTRS = ("Jm", "G", "B", "Tc_pos", "Tc_neg", "peak_torque", "max_speed")


def _transmission(doc: _Doc, el: ET.Element) -> list[Transmission]:
    """One Transmission per <joint> of a <transmission> (its first <actuator>'s data)."""
    act = next((c for c in el if c.tag == "actuator"), None)
    G = Jm = None
    motor = None
    if act is not None:
        red = next((c for c in act if c.tag == "mechanicalReduction"), None)
        if red is not None and (red.text or "").strip():
            G = doc.float_of(red, "mechanicalReduction", red.text.strip(), el)
        for c in act:
            if c.tag == f"{{{DRAKE_NS}}}gear_ratio":
                G = doc.number(c, "value", el)
            elif c.tag == f"{{{DRAKE_NS}}}rotor_inertia":
                Jm = doc.number(c, "value", el)
            elif c.tag == f"{{{SCARA_NS}}}motor":
                motor = {k: math.inf if c.get(k) == "inf" and k in ("peak_torque", "max_speed")
                         else doc.float_of(c, k, c.get(k), el) for k in _MOTOR_ATTRS if c.get(k) is not None}
    out = []
    for j in el:
        if j.tag == "joint":
            out.append(Transmission(joint=doc.attr(j, "name", el), line=doc.line(el), G=G, Jm=Jm, motor=motor))
    return out


def parse_urdf(data: bytes | str, source: str = "<string>") -> UrdfModel:
    """The links, joints and transmissions of a URDF document (bytes or text). Raises UrdfError."""
    raw = data.encode() if isinstance(data, str) else bytes(data)
    if len(raw) > MAX_BYTES:
        raise UrdfError(f"{source}: {len(raw)} bytes: larger than any robot description ({MAX_BYTES} bytes at most)")
    root, lines = _parse_xml(raw, source)
    doc = _Doc(source, lines)
    tag = _local(root.tag)
    if tag != "robot":
        what = {"sdf": " (an SDFormat file)", "mujoco": " (an MJCF file, MuJoCo's)", "COLLADA": " (a COLLADA mesh)"}
        raise doc.fail(root, f"not a URDF file: the root element is <{tag}>{what.get(tag, '')}, a URDF's is <robot>")
    model = UrdfModel(name=root.get("name", "robot"), source=source)
    for el in root:
        if not isinstance(el.tag, str):
            continue
        if el.tag == "link":
            name = doc.attr(el, "name")
            if name in model.links:
                raise doc.fail(el, f"a second link named {name!r} (the first is at line {model.links[name].line})")
            geometry = any(c.tag in ("visual", "collision") for c in el)
            if geometry:
                model.ignored.update(c.tag for c in el if c.tag in ("visual", "collision"))
            model.links[name] = Link(name=name, line=doc.line(el), inertial=_inertial(doc, el), geometry=geometry)
        elif el.tag == "joint":
            j = _joint(doc, el)
            if j.name in model.joints:
                raise doc.fail(el, f"a second joint named {j.name!r} (the first is at line {model.joints[j.name].line})")
            model.joints[j.name] = j
        elif el.tag == "transmission":
            for t in _transmission(doc, el):
                model.transmissions[t.joint] = t
        elif el.tag == f"{{{SCARA_NS}}}gravity":
            model.gravity = doc.vector(el, "xyz", root)
        else:
            model.ignored.add(_local(el.tag))
    if not model.links:
        raise doc.fail(root, "a URDF robot needs at least one <link>")
    for j in model.joints.values():
        for role, link in (("parent", j.parent), ("child", j.child)):
            if link not in model.links:
                raise UrdfError(f"{source}: line {j.line}: <joint name={j.name!r}>: its {role} link {link!r} is not a "
                                f"<link> of the file")
    return model


def read_urdf(path: str | Path) -> UrdfModel:
    """parse_urdf of a file on disk."""
    raw, source = file_bytes(path, "URDF file", UrdfError)
    return parse_urdf(raw, source=source)
