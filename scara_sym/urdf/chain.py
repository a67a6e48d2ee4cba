"""A URDF tree -> one serial chain -> a robot file in general joint frames (TOML text).

The chain runs from the base link (default: the root) to the tip link (default: the single leaf
below the base). Its revolute, continuous and prismatic joints become the robot's joints; a fixed
joint folds into the next moving joint's origin, and the fixed joints after the last moving one
become the tool transform. Each moving joint's link carries the mass of every link rigidly attached
to it (fixed children, merged as Pinocchio merges them: masses added, centre of mass weighted,
inertias moved by the parallel-axis theorem into the link's frame); links below the tip are carried
too, with their joints held at q = 0 (said in a notice). Refused, naming the element and its line:
floating and planar joints and mimic joints on the chain, closed loops (a link that is the child
of two joints), a moving branch between base and tip, a moving link without mass.

Limits: lower, upper -> qlim (continuous: [-pi, pi]); effort, velocity -> the motor's peak torque and
top speed, with the gear ratio 1 (link side) unless the file's <transmission> or the caller's
`motors` give motor data; <dynamics damping friction> -> viscous B and Coulomb Tc = [f, -f] (at the
link side divided by G^2 and |G|).
"""
from __future__ import annotations

import difflib
import keyword
import math
import re
from dataclasses import dataclass

import numpy as np

from ..spec import Motor, inertia_problem, rpy_matrix
from ..spec_frames import rpy_of, transform
from ..spec_text import motor_table, toml_number, toml_string, toml_vector
from .reader import UJoint, UrdfError, UrdfModel

MOVING = ("revolute", "continuous", "prismatic")
_MOTOR_KEYS = ("Jm", "G", "B", "Tc", "peak_torque", "max_speed")


@dataclass
class Body:
    """Mass, centre of mass and inertia [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (about the c.o.m.) in a link frame;
    inertia_rpy non-zero when the tensor is a URDF link's own, in its inertial axes."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, ...]
    inertia_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class Imported:
    """The result of an import: the robot file's text, what was noticed on the way, and the chain."""

    toml: str
    notices: list[str]
    base: str
    tip: str
    joints: list[str]


def _tensor(I) -> np.ndarray:
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = I
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]], dtype=float)


def _entries(T) -> tuple[float, ...]:
    return (float(T[0, 0]), float(T[1, 1]), float(T[2, 2]), float(T[0, 1]), float(T[1, 2]), float(T[0, 2]))


def _clean(T: np.ndarray) -> np.ndarray:
    """Round-off of composed transforms removed: entries within 1e-15 of 0 or +-1 (rotation) and
    translations below 1e-14 m become those values."""
    T = T.copy()
    R = T[:3, :3]
    for v in (0.0, 1.0, -1.0):
        R[np.abs(R - v) < 1e-15] = v
    t = T[:3, 3]
    t[np.abs(t) < 1e-14] = 0.0
    return T


def _origin(j: UJoint) -> np.ndarray:
    return transform(j.xyz, j.rpy)


def _is_identity(j: UJoint) -> bool:
    return j.xyz == (0.0, 0.0, 0.0) and j.rpy == (0.0, 0.0, 0.0)


def _merge(parts: list[tuple[np.ndarray, Body]]) -> Body:
    """Bodies given in frames T (4x4, in the target frame) merged into one in the target frame."""
    m = sum(b.mass for _, b in parts)
    if m <= 0:
        return Body(0.0, (0.0, 0.0, 0.0), (0.0,) * 6)
    coms = [T[:3, :3] @ np.asarray(b.com) + T[:3, 3] for T, b in parts]
    c = sum(b.mass * p for (_, b), p in zip(parts, coms)) / m
    I = np.zeros((3, 3))
    for (T, b), p in zip(parts, coms):
        R = T[:3, :3] @ rpy_matrix(b.inertia_rpy)
        d = p - c
        I += R @ _tensor(b.inertia) @ R.T + b.mass * (d @ d * np.eye(3) - np.outer(d, d))
    # round-off of the sums (1e-19 where the parts cancel) cleaned, relative to the body's size
    c[np.abs(c) < 1e-15 * max(1.0, float(np.abs(c).max()))] = 0.0
    I[np.abs(I) < 1e-15 * float(np.abs(I).max())] = 0.0
    return Body(float(m), tuple(float(x) for x in c), _entries(I))  # type: ignore[arg-type]


def robot_name(name: str) -> str:
    """A URDF robot name as a robot file's name (a Python identifier, not a keyword)."""
    s = re.sub(r"\W", "_", name, flags=re.ASCII).strip("_") or "robot"
    if s[0].isdigit():
        s = "robot_" + s
    return s + "_" if keyword.iskeyword(s) else s


class _Tree:
    def __init__(self, model: UrdfModel):
        self.model = model
        self.src = model.source
        self.parent: dict[str, UJoint] = {}
        self.children: dict[str, list[UJoint]] = {name: [] for name in model.links}
        for j in model.joints.values():
            if j.child in self.parent:
                first = self.parent[j.child]
                raise UrdfError(f"{self.src}: line {j.line}: <joint name={j.name!r}>: link {j.child!r} is already the "
                                f"child of joint {first.name!r} (line {first.line}): a closed loop; URDF describes a "
                                f"tree and scara-sym one serial chain")
            self.parent[j.child] = j
            self.children[j.parent].append(j)
        for name in model.links:  # a cycle: walking up never reaches a root
            seen, at = set(), name
            while at in self.parent:
                if at in seen:
                    j = self.parent[at]
                    raise UrdfError(f"{self.src}: line {j.line}: <joint name={j.name!r}>: the joints form a closed "
                                    f"loop through link {at!r}; URDF describes a tree")
                seen.add(at)
                at = self.parent[at].parent
        self.roots = [n for n in model.links if n not in self.parent]

    def link(self, name: str, role: str) -> str:
        if name not in self.model.links:
            close = difflib.get_close_matches(name, list(self.model.links), n=3)
            hint = f" (did you mean {', '.join(map(repr, close))}?)" if close else ""
            raise UrdfError(f"{self.src}: no link {name!r} for the {role}{hint}; the links are "
                            f"{', '.join(map(repr, self.model.links))}")
        return name

    def below(self, link: str) -> list[str]:
        out, todo = [], [link]
        while todo:
            at = todo.pop()
            out.append(at)
            todo.extend(j.child for j in reversed(self.children[at]))
        return out

    def subtree_joints(self, j: UJoint) -> list[UJoint]:
        return [self.parent[link] for link in self.below(j.child)]


def _fail(src: str, j: UJoint, msg: str) -> UrdfError:
    return UrdfError(f"{src}: line {j.line}: <joint name={j.name!r} type={j.type!r}>: {msg}")


def _link_body(model: UrdfModel, name: str) -> Body:
    inertial = model.links[name].inertial
    if inertial is None:
        return Body(0.0, (0.0, 0.0, 0.0), (0.0,) * 6)
    if inertial.mass < 0:
        raise UrdfError(f"{model.source}: line {inertial.line}: <inertial> of <link name={name!r}>: mass "
                        f"{inertial.mass:g} kg is negative")
    return Body(inertial.mass, inertial.xyz, inertial.inertia, inertial.rpy)


def import_chain(model: UrdfModel, base: str | None = None, tip: str | None = None, motors: dict | None = None,
                 name: str | None = None) -> Imported:
    """The serial chain of `model` from `base` to `tip` as a robot file (module docstring)."""
    from ..version import VERSION

    tree, src = _Tree(model), model.source
    notices: list[str] = []
    if base is None:
        if len(tree.roots) != 1:
            raise UrdfError(f"{src}: {len(tree.roots)} root links ({', '.join(map(repr, tree.roots))}): choose the base "
                            f"with base=... (--base LINK)")
        base = tree.roots[0]
    tree.link(base, "base")
    if tip is None:
        leaves = [n for n in tree.below(base) if not tree.children[n]]
        if len(leaves) != 1:
            raise UrdfError(f"{src}: the tree below {base!r} has {len(leaves)} leaves ({', '.join(map(repr, leaves))}): "
                            f"choose the tip with tip=... (--tip LINK)")
        tip = leaves[0]
    tree.link(tip, "tip")
    path: list[UJoint] = []
    at = tip
    while at != base:
        if at not in tree.parent:
            raise UrdfError(f"{src}: the tip link {tip!r} is not below the base link {base!r} (walking up from "
                            f"{tip!r} reaches the root {at!r})")
        path.append(tree.parent[at])
        at = tree.parent[at].parent
    path.reverse()
    for j in path:
        if j.type in ("floating", "planar"):
            raise _fail(src, j, f"a {j.type} joint between base {base!r} and tip {tip!r}: scara-sym models revolute, "
                                "continuous, prismatic and fixed joints of one serial chain")
        if j.type in MOVING and j.mimic_line is not None:
            raise _fail(src, j, f"a mimic joint (<mimic> at line {j.mimic_line}) on the chain: its motion is tied to "
                                "another joint's, which scara-sym's independent joint variables cannot express; make it "
                                "fixed or remove the <mimic>")
    moving = [k for k, j in enumerate(path) if j.type in MOVING]
    if not moving:
        raise UrdfError(f"{src}: no revolute, continuous or prismatic joint between base {base!r} and tip {tip!r}")
    chain_joints = {j.name for j in path}

    # per moving joint: its origin in the previous moving link's frame, its body
    joints_out = []
    prev_end = 0  # index in path after the previous moving joint
    for idx, k in enumerate(moving):
        j = path[k]
        factors = [p for p in path[prev_end:k + 1] if not _is_identity(p) or p is j]
        if len(factors) == 1:
            xyz, rpy = j.xyz, j.rpy
        else:
            T = np.eye(4)
            for p in factors:
                T = T @ _origin(p)
            T = _clean(T)
            xyz, rpy = tuple(float(x) for x in T[:3, 3]), rpy_of(T[:3, :3])
        end = moving[idx + 1] if idx + 1 < len(moving) else len(path)
        below_tip = set(tree.below(tip)) if idx + 1 == len(moving) else set()
        body = _body(tree, j, path[k + 1:end], chain_joints, below_tip, notices=notices)
        joints_out.append((j, xyz, rpy, body))
        prev_end = k + 1
    tool = np.eye(4)
    for p in path[moving[-1] + 1:]:
        tool = tool @ _origin(p)
    tool = _clean(tool)
    if any(model.links[n].geometry for n in model.links):
        notices.append("meshes and collision geometry (<visual>, <collision>) are not read: scara-sym models the "
                       "kinematics and dynamics only")
    other = sorted(model.ignored - {"visual", "collision"})
    if other:
        notices.append(f"elements not read: {', '.join('<' + o + '>' for o in other)}")
    stray = sorted(set(motors or {}) - {j.name for j, *_ in joints_out})
    if stray:
        raise UrdfError(f"motors: {', '.join(map(repr, stray))} {'is' if len(stray) == 1 else 'are'} not a moving joint "
                        f"of the chain; those are {', '.join(repr(j.name) for j, *_ in joints_out)}")
    toml = _robot_file(model, name or robot_name(model.name), base, tip, joints_out, tool, motors or {}, notices,
                       VERSION)
    return Imported(toml=toml, notices=notices, base=base, tip=tip, joints=[j.name for j, *_ in joints_out])


def _body(tree: _Tree, j: UJoint, fixed_after: list[UJoint], chain_joints: set, below_tip: set,
          notices: list[str]) -> Body:
    """The rigid body moved by joint j: its child link, the chain's links after it up to the next moving
    joint, their fixed side branches (a moving one is refused), and everything below the tip (the links of
    `below_tip`, for the last moving joint), its joints held at q = 0."""
    model, src = tree.model, tree.src
    frame = {j.child: np.eye(4)}  # link -> its frame in j's child frame
    for p in fixed_after:
        frame[p.child] = frame[p.parent] @ _origin(p)
    links = [j.child, *(p.child for p in fixed_after)]
    held = []
    todo = list(links)
    while todo:
        at = todo.pop(0)
        for c in tree.children[at]:
            if c.name in chain_joints:
                continue
            if c.type != "fixed":
                if at not in below_tip:
                    raise _fail(src, c, f"a branch between base and tip: it moves link {c.child!r} off the chain, "
                                        f"from link {at!r}; scara-sym models one serial chain: choose a tip in that "
                                        f"branch, or make the joint fixed")
                held.append(c)
            frame[c.child] = frame[at] @ _origin(c)
            links.append(c.child)
            todo.append(c.child)
    if held:
        notices.append(f"joints below the tip held at q = 0, their links carried by {j.child!r}: "
                       + ", ".join(f"{c.name!r} ({c.type}, line {c.line})" for c in held))
    parts = [(frame[n], _link_body(model, n)) for n in links]
    massive = [(T, b) for T, b in parts if b.mass > 0]
    link = model.links[j.child]
    if not massive:
        why = ("has no <inertial>" if link.inertial is None else f"has mass {link.inertial.mass:g} kg (line "
               f"{link.inertial.line})")
        raise UrdfError(f"{src}: line {link.line}: <link name={link.name!r}>: moved by joint {j.name!r} (line "
                        f"{j.line}) but {why}, and no link fixed to it carries mass: a moving link of zero mass makes "
                        f"the mass matrix singular")
    if len(massive) == 1 and np.array_equal(massive[0][0], np.eye(4)):
        body = massive[0][1]
    else:
        body = _merge(massive)
    problem = inertia_problem(_entries(rpy_matrix(body.inertia_rpy) @ _tensor(body.inertia) @ rpy_matrix(body.inertia_rpy).T))
    if problem:
        merged = f" (merged from links {', '.join(repr(n) for n, _ in zip(links, parts))})" if len(massive) > 1 else ""
        raise UrdfError(f"{src}: line {link.line}: <link name={link.name!r}>: the inertia of the body moved by joint "
                        f"{j.name!r}{merged} {problem}")
    return body


def _motor(model: UrdfModel, j: UJoint, given: dict) -> Motor:
    src = model.source
    unknown = sorted(set(given) - set(_MOTOR_KEYS))
    if unknown:
        raise UrdfError(f"motors[{j.name!r}]: unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}; "
                        f"allowed: {', '.join(_MOTOR_KEYS)}")
    t = model.transmissions.get(j.name)
    if t is not None and t.motor is not None and not given:  # written by scara-sym: exact
        m = t.motor
        return Motor(Jm=m.get("Jm", 0.0), G=m.get("G", 1.0), B=m.get("B", 0.0),
                     Tc=(m.get("Tc_pos", 0.0), m.get("Tc_neg", 0.0)), peak_torque=m.get("peak_torque", math.inf),
                     max_speed=m.get("max_speed", math.inf))
    G = float(given.get("G", t.G if t is not None and t.G is not None else 1.0))
    if G == 0:
        raise UrdfError(f"{src}: joint {j.name!r}: a gear ratio of 0 (use 1 for a direct drive)")
    Jm = float(given.get("Jm", t.Jm if t is not None and t.Jm is not None else 0.0))
    B = float(given.get("B", j.damping / G ** 2))
    Tc = tuple(given.get("Tc", (j.friction / abs(G), -j.friction / abs(G))))
    lim = j.limit
    effort = lim.effort if lim is not None and lim.effort is not None and lim.effort > 0 else None
    velocity = lim.velocity if lim is not None and lim.velocity is not None and lim.velocity > 0 else None
    peak = float(given.get("peak_torque", effort / abs(G) if effort is not None else math.inf))
    vmax = float(given.get("max_speed", velocity * abs(G) if velocity is not None else math.inf))
    return Motor(Jm=Jm, G=G, B=B, Tc=(float(Tc[0]), float(Tc[1])), peak_torque=peak, max_speed=vmax)


# ---------------------------------------------------------------------------------------------
# the robot file's text

def _num(x: float) -> str:
    return toml_number(x, infinite=True)


def _vec(v) -> str:
    return toml_vector(v, infinite=True)


def _robot_file(model: UrdfModel, name: str, base: str, tip: str, joints, tool: np.ndarray, motors: dict,
                notices: list[str], version: str) -> str:
    src = model.source
    gravity = model_gravity(model)
    lines = [f"# Imported by scara-sym {version} from the URDF file {toml_string(src)} (robot {toml_string(model.name)}):",
             f"# the chain from base link {toml_string(base)} to tip link {toml_string(tip)}, in general joint frames.",
             "# Limits and friction are at the link side (gear ratio 1) unless the file's <transmission> gave motor data.",
             f"name = {toml_string(name)}",
             f"description = {toml_string(f'{model.name} (URDF), base {base}, tip {tip}')}",
             'convention = "frames"',
             f"gravity = {_vec(gravity)}"]
    if not np.array_equal(tool, np.eye(4)):
        lines.append("tool = [" + ", ".join(_vec(r) for r in tool) + "]")
    for j, xyz, rpy, body in joints:
        given = motors.get(j.name, {})
        motor = _motor(model, j, given)
        u = np.asarray(j.axis, dtype=float)
        norm = float(np.linalg.norm(u))
        if norm == 0:
            raise _fail(src, j, f"<axis xyz=\"0 0 0\"> (line {j.axis_line}): the axis of a moving joint must not be zero")
        axis = tuple(float(x) for x in u / norm) if abs(norm - 1) > 1e-12 else j.axis
        if j.type == "continuous":
            qlim = (-math.pi, math.pi)
        else:
            if j.limit is None:
                raise _fail(src, j, "no <limit lower=... upper=... effort=... velocity=...>: URDF requires one for a "
                                    f"{j.type} joint")
            qlim = (j.limit.lower, j.limit.upper)
            if not qlim[0] < qlim[1]:
                raise UrdfError(f"{src}: line {j.limit.line}: <limit> of <joint name={j.name!r}>: lower "
                                f"{qlim[0]:g} must be below upper {qlim[1]:g}")
        kind = "prismatic" if j.type == "prismatic" else "revolute"
        lines += ["", "[[joint]]", f"# URDF joint {toml_string(j.name)} ({j.type}, line {j.line}), moving link "
                                   f"{toml_string(j.child)}" + ("; continuous: qlim [-pi, pi] covers every angle"
                                                                if j.type == "continuous" else ""),
                  f"name = {toml_string(j.name)}", f'type = "{kind}"',
                  f"origin = {{ xyz = {_vec(xyz)}, rpy = {_vec(rpy)} }}", f"axis = {_vec(axis)}",
                  f"qlim = {_vec(qlim)}", f"mass = {_num(body.mass)}", f"com = {_vec(body.com)}",
                  f"inertia = {_vec(body.inertia)}"]
        if body.inertia_rpy != (0.0, 0.0, 0.0):
            lines.append(f"inertia_rpy = {_vec(body.inertia_rpy)}")
        lines.append(motor_table(motor))
    for n in notices:
        lines.insert(3, "# note: " + "".join(ch if ch.isprintable() else "?" for ch in " ".join(n.split())))
    return "\n".join(lines) + "\n"


def model_gravity(model: UrdfModel) -> tuple[float, float, float]:
    """Gravity of the file's <scara_sym:gravity xyz> (written by scara-sym's export), else [0, 0, -9.81]."""
    return model.gravity or (0.0, 0.0, -9.81)
