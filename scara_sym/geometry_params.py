"""Geometry in the parameter vector: the lengths and the joint limits (the bottom layer).

After the joints' dynamic blocks and gravity, the parameter vector p holds (RobotSpec.param_names()):

- one entry per length that is a symbol in the derivation, i.e. non-zero in the robot file:
  D-H rows: `a_<k>` and `d_<k>` with k the index of the textbook symbol (a revolute joint's d;
  modified convention: the row of joint i carries a_{i-1}, so joint 2's `a` is `a_1`; standard:
  joint i's `a` is `a_i`); general joint frames (convention "frames"): `x_<i>`, `y_<i>`, `z_<i>`,
  joint i's non-zero origin offsets (origin.xyz). A length that is zero in the robot file is
  structure (the closed forms have no term for it): it is no parameter;
- `qmin_<i>`, `qmax_<i>` for every joint i: its limits (runtime data: IK branches and 2 pi shifts,
  the workspace, bounds of the optimiser), in no closed form.

The name of a length's symbol in the derivation (`a1`, `d4`, `x2`) is its parameter name without the
underscore (`symbol_name`). A length keeps its sign: the closed-form IK was derived for it
(sqrt(a1^2) = a1), so a new value must be non-zero with the robot file's sign.
This module imports nothing of the project; scara_sym.spec builds on it.
"""
from __future__ import annotations

from dataclasses import replace

#: the kinds of geometry entries (PARAM_RULES has a rule for each)
LENGTH_KINDS = ("a", "d", "x", "y", "z")
LIMIT_KINDS = ("qmin", "qmax")


def length_entries(convention: str, joints) -> list[tuple[str, int, str, float]]:
    """(name, joint index 0-based, field, value) of each length in the parameter vector, in chain
    order; field "a", "d" (a D-H row) or "x", "y", "z" (a general frame's origin)."""
    out = []
    for i, j in enumerate(joints):
        if j.frame is not None:
            out += [(f"{ax}_{i + 1}", i, ax, float(v)) for ax, v in zip("xyz", j.frame.xyz) if v != 0]
            continue
        if j.a != 0:
            out.append((f"a_{i if convention == 'modified' else i + 1}", i, "a", float(j.a)))
        if j.type == "revolute" and j.d != 0:
            out.append((f"d_{i + 1}", i, "d", float(j.d)))
    return out


def limit_entries(joints) -> list[tuple[str, int, int, float]]:
    """(name, joint index 0-based, 0 lower / 1 upper, value) of each joint limit."""
    return [(f"{kind}_{i + 1}", i, b, float(j.qlim[b])) for i, j in enumerate(joints) for b, kind in enumerate(LIMIT_KINDS)]


def names(convention: str, joints) -> list[str]:
    """The geometry names of p, in order: the lengths, then qmin_1, qmax_1, ..."""
    return [e[0] for e in length_entries(convention, joints)] + [e[0] for e in limit_entries(joints)]


def values(convention: str, joints) -> list[float]:
    """The geometry entries of p, in the order of `names`."""
    return [e[3] for e in length_entries(convention, joints)] + [e[3] for e in limit_entries(joints)]


def kind(name: str) -> str:
    """"a_2" -> "a", "qmax_3" -> "qmax" (the PARAM_RULES key)."""
    return name.rsplit("_", 1)[0]


def symbol_name(name: str) -> str:
    """The derivation's symbol of a length parameter: "a_1" -> "a1", "z_3" -> "z3"."""
    return name.replace("_", "")


def zero_length_hint(convention: str, joints, name: str) -> str | None:
    """Why `name` is no parameter when it names a length that is zero in the robot file (structure),
    and how to make it one; None when `name` is no length of this robot at all."""
    k, _, idx = name.rpartition("_")
    if k not in LENGTH_KINDS or not idx.isdigit():
        return None
    i = int(idx)
    frames = convention == "frames"
    if frames != (k in "xyz"):
        return None
    row = i + 1 if (k == "a" and convention == "modified") else i  # the joint (1-based) whose field it is
    if not 1 <= row <= len(joints):
        return None
    field = f"origin.xyz[{'xyz'.index(k)}]" if frames else k
    if k == "d" and joints[row - 1].type == "prismatic":
        return (f"{name} is joint {row}'s variable (a prismatic joint): change its stroke with "
                f"qmin_{row} / qmax_{row}")
    return (f"{name} (joint {row}'s {field}) is zero in the robot file, so it is structure, not a parameter: "
            f"the closed forms have no term for it. Give it a non-zero value in the robot file and derive "
            f"(scara-sym derive) to make it a parameter")


def problem(joints, old: dict, new: dict, length_rule) -> str | None:
    """What is wrong with the geometry entries `new` (name -> value) of a robot whose entries are `old`,
    beyond each value's own rule (PARAM_RULES): a length must stay non-zero with its sign, a prismatic
    joint's limits obey `length_rule` (value -> what is wrong, or None), qmin < qmax; None when fine."""
    for name, v in new.items():
        k = kind(name)
        if k in LENGTH_KINDS and not v * old[name] > 0:
            return (f"{name} = {v:.10g} must be non-zero with the robot file's sign ({old[name]:.10g}): the closed "
                    f"forms (the IK's sqrt({symbol_name(name)}^2)) assume it; change the sign or remove the length "
                    f"in the robot file and derive")
        j = joints[int(name.rsplit("_", 1)[1]) - 1] if k in LIMIT_KINDS else None
        wrong = length_rule(v) if j is not None and j.type == "prismatic" else None
        if wrong:
            return f"{name} = {v:.10g} {wrong} (the {k} of prismatic joint {name.rsplit('_', 1)[1]} ({j.name}))"
    for i, j in enumerate(joints):
        lo, hi = new[f"qmin_{i + 1}"], new[f"qmax_{i + 1}"]
        if not lo < hi:
            return (f"qmin_{i + 1} = {lo:.10g} must be below qmax_{i + 1} = {hi:.10g} (the limits of joint {i + 1} "
                    f"({j.name}), by {lo - hi:.3g} {j.unit('position')})")
    return None


def with_geometry(convention: str, joints, new: dict[str, float]) -> tuple:
    """The joints with the lengths and limits of `new` (geometry name -> value; the others kept)."""
    joints = list(joints)
    for name, i, field, _ in length_entries(convention, joints):
        if name in new:
            j = joints[i]
            if field in "ad":
                joints[i] = replace(j, **{field: new[name]})
            else:
                xyz = list(j.frame.xyz)
                xyz["xyz".index(field)] = new[name]
                joints[i] = replace(j, frame=replace(j.frame, xyz=tuple(xyz)))
    for name, i, b, _ in limit_entries(joints):
        if name in new:
            qlim = list(joints[i].qlim)
            qlim[b] = new[name]
            joints[i] = replace(joints[i], qlim=tuple(qlim))
    return tuple(joints)
