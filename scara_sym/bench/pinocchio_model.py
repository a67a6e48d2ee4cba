"""RobotSpec -> pinocchio.Model: the one builder of the Pinocchio model of a robot file, used by the
benchmark (PinocchioSide) and by the tests' independent reference (tests/pinocchio_ref.py).

Conventions (docs/conventions.md) and how they map onto Pinocchio:

* D-H.  modified (Craig): ``T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``, joint i
  about/along z_i.  standard: ``T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``, joint i
  about/along z_{i-1}.  Revolute ``theta_i = q_i + offset_i``; prismatic ``d_i = q_i + offset_i``.
  Each link transform is split as ``T_{i-1,i} = pre_i * J(q_i) * post_i`` with ``J`` = Rz(q) or
  Tz(q) (Pinocchio's JointModelRZ / JointModelPZ), using that Rz(q) and Tz(.) commute:

  - modified: ``pre_i = Rx(alpha) Tx(a) Rz(theta_c) Tz(d_c)``, ``post_i = I``;
  - standard: ``pre_i = Rz(theta_c) Tz(d_c)``, ``post_i = Tx(a) Rx(alpha)``;

  where (theta_c, d_c) = (offset, d) for a revolute joint and (theta, offset) for a prismatic one.
  Pinocchio joint i's frame is ``frame_{i-1} * pre_i * J(q_i)``; the D-H frame i (where link i's
  inertia lives) is that times ``post_i``.  Joint i's placement in its parent joint is therefore
  ``post_{i-1} * pre_i`` (``base * pre_1`` for the first joint, the universe being the world).
* General joint frames (convention "frames"): ``pre_i = origin_i J(axis_i, offset_i)``, ``post_i = I``, the
  joint a JointModelRevoluteUnaligned / JointModelPrismaticUnaligned about / along the axis
  (scara_sym/spec_frames.py).
* ``T_world_tool = base * T_01 * ... * T_{n-1,n} * tool``: an OP_FRAME "tool" on the last joint.
* Inertia ``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` are the entries of the 3x3 tensor about the centre of
  mass in link frame i, which is what ``pin.Inertia(mass, lever, I3)`` takes (lever = the CoM).
* ``gravity`` is the physical acceleration of gravity in the world frame: ``model.gravity.linear``.
* Motors at the link side: armature ``G^2 Jm`` (``model.armature``).  Friction is not in the
  model (Pinocchio's rnea / aba do not use it): its users add it to rnea and subtract it before aba.

Pinocchio is optional: it is imported when a model is built, never when this module is.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PinocchioModel", "build_model", "import_pinocchio", "inertia_matrix"]


@dataclass(frozen=True)
class PinocchioModel:
    """A built model: `model` (pinocchio.Model, armature and gravity set), `tool_frame` (frame id
    of the tool) and `link_frames` (frame ids of the D-H frames 1..n; empty unless asked for)."""

    model: object
    tool_frame: int
    link_frames: tuple[int, ...]


def import_pinocchio():
    """(module, None) or (None, why it is missing)."""
    try:
        import pinocchio as pin
    except ImportError as e:  # optional dependency
        return None, f"{e.__class__.__name__}: {e}"
    return pin, None


def inertia_matrix(inertia) -> np.ndarray:
    """The symmetric 3x3 tensor from the toolbox order [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]."""
    Ixx, Iyy, Izz, Ixy, Iyz, Ixz = (float(x) for x in inertia)
    return np.array([[Ixx, Ixy, Ixz],
                     [Ixy, Iyy, Iyz],
                     [Ixz, Iyz, Izz]])


def build_model(spec, pin=None, link_frames: bool = False) -> PinocchioModel:
    """The Pinocchio model of `spec` (a RobotSpec) with the conventions of the module docstring.
    pin: the pinocchio module (imported here when None); link_frames: also add an OP_FRAME
    "link<i>" at each D-H frame i = 1..n."""
    if pin is None:
        import pinocchio as pin
    if spec.convention not in ("modified", "standard", "frames"):
        raise ValueError(f"{spec.name}: unknown convention {spec.convention!r}")

    def se3(T):
        T = np.asarray(T, dtype=float)
        return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())

    def rot(axis, angle):
        return pin.SE3(pin.utils.rotate(axis, float(angle)), np.zeros(3))

    def trans(axis, dist):
        v = np.zeros(3)
        v["xyz".index(axis)] = float(dist)
        return pin.SE3(np.eye(3), v)

    model = pin.Model()
    model.name = spec.name
    model.gravity = pin.Motion(np.asarray(spec.gravity, dtype=float), np.zeros(3))
    parent, parent_post = 0, se3(spec.base)  # the universe joint is the world; frame i-1 in the parent joint
    links = []
    for i, jt in enumerate(spec.joints, start=1):
        if jt.type == "revolute":
            theta_c, d_c, jmodel = jt.offset, jt.d, pin.JointModelRZ()
        elif jt.type == "prismatic":
            theta_c, d_c, jmodel = jt.theta, jt.offset, pin.JointModelPZ()
        else:
            raise ValueError(f"{spec.name}: joint {i}: unknown joint type {jt.type!r}")
        # T_{i-1,i} = pre * J(q_i) * post, J = Rz(q) or Tz(q) (Rz and Tz commute)
        if jt.frame is not None:  # a general joint frame: pre = origin J(axis, offset), J about/along the axis
            from ..spec_frames import split

            part = split(spec, jt)
            jmodel = (pin.JointModelRevoluteUnaligned if jt.type == "revolute" else pin.JointModelPrismaticUnaligned)(
                *[float(x) for x in part.axis])
            pre, post = se3(part.pre), pin.SE3.Identity()
        elif spec.convention == "modified":
            pre = rot("x", jt.alpha) * trans("x", jt.a) * rot("z", theta_c) * trans("z", d_c)
            post = pin.SE3.Identity()
        else:
            pre = rot("z", theta_c) * trans("z", d_c)
            post = trans("x", jt.a) * rot("x", jt.alpha)
        jid = model.addJoint(parent, jmodel, parent_post * pre, jt.name)
        body = pin.Inertia(float(jt.mass), np.asarray(jt.com, dtype=float), inertia_matrix(jt.inertia))
        model.appendBodyToJoint(jid, body, post)
        if link_frames:
            links.append(model.addFrame(pin.Frame(f"link{i}", jid, post, pin.FrameType.OP_FRAME), False))
        parent, parent_post = jid, post
    tool = model.addFrame(pin.Frame("tool", parent, parent_post * se3(spec.tool), pin.FrameType.OP_FRAME), False)
    G = np.array([j.motor.G for j in spec.joints], dtype=float)
    model.armature = G ** 2 * np.array([j.motor.Jm for j in spec.joints], dtype=float)
    assert model.nq == model.nv == spec.n
    return PinocchioModel(model=model, tool_frame=tool, link_frames=tuple(links))
