"""The joint frames of a RobotSpec in numbers (numpy): the one split of every link step, D-H or
general, into a constant placement, a motion about or along a unit axis through the origin, and a
constant frame after it. The URDF writer, the Pinocchio model and the 3-D pictures read it.

For joint i (1-based) the link step is

    T_{i-1,i}(q_i) = pre_i * J(u_i, q_i) * post_i

with J(u, q) the rotation by q about u (revolute) or the translation by q along u (prismatic):

* modified D-H: pre = Rx(alpha) Tx(a) Rz(theta_c) Tz(d_c), u = z, post = I;
* standard D-H: pre = Rz(theta_c) Tz(d_c), u = z, post = Tx(a) Rx(alpha);
* general frames: pre = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) J(u, offset), u = axis, post = I;

where (theta_c, d_c) = (offset, d) for a revolute D-H joint and (theta, offset) for a prismatic one
(Rz(q) and Tz(.) commute, so J can stand between them). The motion frame pre_i J(q) is URDF's joint
(and child link) frame; link i's inertia lives in frame i = motion frame * post_i.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .spec import Joint, RobotSpec, rpy_matrix

__all__ = ["Split", "split", "splits", "transform", "rpy_of", "motion", "origin_transform"]


def transform(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The 4x4 homogeneous transform Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) (URDF's <origin>)."""
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(rpy)
    T[:3, 3] = np.asarray(xyz, dtype=float)
    return T


def rpy_of(R) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix, R = Rz(yaw) Ry(pitch) Rx(roll) (pitch in [-pi/2, pi/2];
    at pitch = +-pi/2, roll = 0 and yaw carries the rotation about the common axis)."""
    R = np.asarray(R, dtype=float)
    cp = math.hypot(R[0, 0], R[1, 0])
    pitch = math.atan2(-R[2, 0], cp)
    if cp > 1e-12:
        roll = math.atan2(R[2, 1], R[2, 2])
        yaw = math.atan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: only yaw -+ roll is defined
        roll = 0.0
        yaw = math.atan2(-R[0, 1], R[1, 1])
    return (_clean_angle(roll), _clean_angle(pitch), _clean_angle(yaw))


def _clean_angle(a: float) -> float:
    """An angle within 1e-14 of a multiple of pi/2 as that multiple (so it stays exact); -0.0 -> 0.0."""
    k = round(a / (math.pi / 2))
    if abs(a - k * math.pi / 2) < 1e-14:
        return k * (math.pi / 2) + 0.0
    return a + 0.0


def motion(axis, q: float, revolute: bool) -> np.ndarray:
    """J(u, q): the 4x4 rotation by q about the unit axis u (Rodrigues) or translation by q along it."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    T = np.eye(4)
    if revolute:
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        T[:3, :3] = np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * (K @ K)
    else:
        T[:3, 3] = q * u
    return T


def origin_transform(joint: Joint) -> np.ndarray:
    """A general joint's origin, Trans(xyz) R(rpy), without its offset (the identity for a D-H row)."""
    return np.eye(4) if joint.frame is None else transform(joint.frame.xyz, joint.frame.rpy)


@dataclass(frozen=True)
class Split:
    """One link step T_{i-1,i}(q) = pre J(axis, q) post (module docstring)."""

    pre: np.ndarray
    axis: np.ndarray
    post: np.ndarray
    revolute: bool


def _rx(a):
    return motion((1, 0, 0), a, True)


def _rz(a):
    return motion((0, 0, 1), a, True)


def _t(v):
    T = np.eye(4)
    T[:3, 3] = v
    return T


def split(spec: RobotSpec, joint: Joint) -> Split:
    """The split of `joint`'s link step (a joint of `spec`, whose convention decides the D-H form)."""
    revolute = joint.type == "revolute"
    if joint.frame is not None:
        u = np.asarray(joint.frame.axis, dtype=float)
        u = u / np.linalg.norm(u)
        pre = origin_transform(joint) @ motion(u, joint.offset, revolute) if joint.offset else origin_transform(joint)
        return Split(pre=pre, axis=u, post=np.eye(4), revolute=revolute)
    theta_c, d_c = (joint.offset, joint.d) if revolute else (joint.theta, joint.offset)
    z = np.array([0.0, 0.0, 1.0])
    if spec.convention == "modified":
        pre = _rx(joint.alpha) @ _t((joint.a, 0, 0)) @ _rz(theta_c) @ _t((0, 0, d_c))
        return Split(pre=pre, axis=z, post=np.eye(4), revolute=revolute)
    return Split(pre=_rz(theta_c) @ _t((0, 0, d_c)), axis=z, post=_t((joint.a, 0, 0)) @ _rx(joint.alpha),
                 revolute=revolute)


def splits(spec: RobotSpec) -> list[Split]:
    """The split of every joint's link step, in order."""
    return [split(spec, j) for j in spec.joints]
