"""Text displays of a robot model, for people: the D-H table, the dynamic parameters, and the
reflected rotor inertia next to the arm's own inertia. Used by `scara-sym info` and the demo.

    print(describe(scara_sym.load()))
"""
from __future__ import annotations

import numpy as np

from .robot import Robot

__all__ = ["describe", "dh_table", "dynamics_table", "rotor_inertia_table"]


def _num(x: float) -> str:
    """A number as a person writes it: 0.3, 0.25, -3.1416, 100, 0.0005."""
    x = float(x)
    if x == 0:
        return "0"
    if np.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.5g}"


def _table(header: list[str], rows: list[list[str]], align: str | None = None) -> str:
    """A boxed text table like the MATLAB toolbox's SerialLink display; `align` has one of
    'l'/'r' per column (default: right)."""
    align = align or "r" * len(header)
    widths = [max(len(h), *(len(r[k]) for r in rows)) for k, h in enumerate(header)]

    def line(cells):
        out = []
        for c, w, a in zip(cells, widths, align):
            out.append(f" {c:<{w}} " if a == "l" else f" {c:>{w}} ")
        return "|" + "|".join(out) + "|"

    rule = "+" + "+".join("-" * (w + 2) for w in widths) + "+"
    return "\n".join([rule, line(header), rule, *(line(r) for r in rows), rule])


def _is_identity(T) -> bool:
    return bool(np.allclose(np.asarray(T, dtype=float), np.eye(4), rtol=0, atol=0))


def _matrix(T, indent: str = "    ") -> str:
    return "\n".join(indent + "  ".join(f"{v:9.4f}" for v in row) for row in np.asarray(T, dtype=float))


def dh_table(robot: Robot) -> str:
    """The D-H table as the toolbox's SerialLink display() shows it: j, theta, d, a, alpha,
    offset, type, qlim, with the joint variable q_j in its column [m, rad]."""
    spec = robot.spec
    if spec.convention == "frames":
        return frames_table(robot)
    modified = spec.convention == "modified"
    if modified:
        kind = "modified D-H (Craig): T_{j-1,j} = Rx(alpha_{j-1}) Tx(a_{j-1}) Rz(theta_j) Tz(d_j)"
        header = ["j", "theta_j", "d_j", "a_{j-1}", "alpha_{j-1}", "offset", "type", "qlim"]
    else:
        kind = "standard D-H: T_{j-1,j} = Rz(theta_j) Tz(d_j) Tx(a_j) Rx(alpha_j)"
        header = ["j", "theta_j", "d_j", "a_j", "alpha_j", "offset", "type", "qlim"]
    named = any(j.name != f"q{k + 1}" for k, j in enumerate(spec.joints))
    rows = []
    for k, j in enumerate(spec.joints):
        var = f"q{k + 1}"
        revolute = j.type == "revolute"
        theta = var if revolute else _num(j.theta)
        d = _num(j.d) if revolute else var
        unit = "rad" if revolute else "m"
        qlim = f"[{_num(j.qlim[0])}, {_num(j.qlim[1])}] {unit}"
        row = [str(k + 1), theta, d, _num(j.a), _num(j.alpha), _num(j.offset),
               "R (revolute)" if revolute else "P (prismatic)", qlim]
        if named:
            row.insert(1, j.name)
        rows.append(row)
    if named:
        header.insert(1, "name")
    lines = [f"{spec.name}: {spec.n} joint{'' if spec.n == 1 else 's'} ({spec.joint_types}), {kind}"]
    if spec.description:
        lines.append(f"  {spec.description}")
    lines.append(_table(header, rows, align="r" * (len(header) - 2) + "ll"))
    lines.append("  lengths in m, angles in rad; revolute: theta_j = q_j + offset_j, "
                 "prismatic: d_j = q_j + offset_j")
    return "\n".join(lines + _base_and_tool(spec))


def _base_and_tool(spec) -> list[str]:
    """The base and tool transforms, each when it is not the identity."""
    out = []
    if not _is_identity(spec.base):
        out.append("  base (world <- frame 0):\n" + _matrix(spec.base))
    if not _is_identity(spec.tool):
        out.append(f"  tool (frame {spec.n} <- tool):\n" + _matrix(spec.tool))
    return out


def frames_table(robot: Robot) -> str:
    """The general joint frames (URDF's meaning): j, name, origin xyz, origin rpy, axis, offset, type, qlim."""
    spec = robot.spec
    vec = lambda v: "[" + ", ".join(_num(x) for x in v) + "]"  # noqa: E731
    rows = [[str(k + 1), j.name, vec(j.frame.xyz), vec(j.frame.rpy), vec(j.frame.axis), _num(j.offset),
             "R (revolute)" if j.type == "revolute" else "P (prismatic)",
             f"[{_num(j.qlim[0])}, {_num(j.qlim[1])}] {'rad' if j.type == 'revolute' else 'm'}"]
            for k, j in enumerate(spec.joints)]
    header = ["j", "name", "origin xyz", "origin rpy", "axis", "offset", "type", "qlim"]
    lines = [f"{spec.name}: {spec.n} joint{'' if spec.n == 1 else 's'} ({spec.joint_types}), general joint frames: "
             "T_{j-1,j} = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) Motion(axis, q_j + offset_j)"]
    if spec.description:
        lines.append(f"  {spec.description}")
    lines.append(_table(header, rows, align="rlllrrll"))
    lines.append("  lengths in m, angles in rad; rpy = [roll, pitch, yaw] about the fixed axes x, y, z (URDF's)")
    return "\n".join(lines + _base_and_tool(spec))


def dynamics_table(robot: Robot) -> str:
    """Per link: mass m [kg], centre of mass r in the link frame [m], inertia about the centre of
    mass [Ixx Iyy Izz Ixy Iyz Ixz] [kg m^2], rotor inertia Jm [kg m^2], gear ratio G, viscous
    friction B [N m s/rad] and Coulomb friction Tc [N m] at the motor shaft; then gravity."""
    p = dict(zip(robot.param_names, robot.params))
    rows = []
    for i in range(1, robot.n + 1):
        v = lambda name: p[f"{name}_{i}"]  # noqa: E731
        rows.append([str(i), _num(v("m")),
                     "[" + ", ".join(_num(v(c)) for c in ("rx", "ry", "rz")) + "]",
                     "[" + ", ".join(_num(v(c)) for c in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")) + "]",
                     _num(v("Jm")), _num(v("G")), _num(v("B")),
                     f"[{_num(v('Tc_pos'))}, {_num(v('Tc_neg'))}]"])
    header = ["link", "m", "r", "I = [Ixx Iyy Izz Ixy Iyz Ixz]", "Jm", "G", "B", "Tc [+, -]"]
    g = np.array([p["gx"], p["gy"], p["gz"]])
    lines = [f"Dynamic parameters (each in its link's {'joint' if robot.spec.convention == 'frames' else 'D-H'} frame; "
             "I about the centre of mass):",
             _table(header, rows, align="rrllrrrl"),
             "  m kg, r m, I kg m^2; motor side: Jm kg m^2, B N m s/rad, Tc N m; "
             "G motor rad per joint rad (per m for a prismatic joint)",
             f"Gravity: [{', '.join(_num(x) for x in g)}] m/s^2, the physical acceleration of gravity "
             f"in the base frame" + (" (pointing down, -z)" if np.allclose(g[:2], 0) and g[2] < 0 else "")]
    if robot.label:
        lines.append(f"  ({robot.label})")
    return "\n".join(lines)


def rotor_inertia_table(robot: Robot, q=None) -> str:
    """The reflected rotor inertia G^2 Jm of each joint next to the diagonal of M(q) without and
    with motor terms (robot.without_motors().mass_matrix vs robot.mass_matrix), at q = 0 by
    default (clipped into the joint limits) [kg m^2, or kg for a prismatic joint]."""
    q = np.clip(np.zeros(robot.n), robot.qlim[:, 0], robot.qlim[:, 1]) if q is None else np.asarray(q, float)
    M = robot.mass_matrix(q)
    M_rigid = robot.without_motors().mass_matrix(q)
    p = dict(zip(robot.param_names, robot.params))
    rows = []
    for i in range(robot.n):
        reflected = p[f"G_{i + 1}"] ** 2 * p[f"Jm_{i + 1}"]
        unit = "kg m^2" if robot.joint_types[i] == "R" else "kg"
        share = reflected / M[i, i] if M[i, i] > 0 else float("nan")
        rows.append([str(i + 1), f"{M_rigid[i, i]:.4f}", f"{reflected:.4f}", f"{M[i, i]:.4f}",
                     f"{100 * share:.1f} %", unit])
    header = ["joint", "arm's own M_jj (motors off)", "rotor G^2 Jm", "M_jj with motors", "rotor share", "unit"]
    qtxt = "[" + ", ".join(_num(x) for x in q) + "]"
    lines = [f"Reflected rotor inertia G^2 Jm against the arm's own inertia, diagonal of M at q = {qtxt}:",
             _table(header, rows, align="rrrrrl")]
    big = [i + 1 for i, r in enumerate(rows) if float(r[4].split()[0]) >= 50]
    if big:
        js = ", ".join(map(str, big))
        lines.append(f"  The motors dominate joint{'s' if len(big) > 1 else ''} {js} (rotor share >= 50 %); "
                     f"robot.without_motors() gives the rigid-body-only model other tools compute.")
    return "\n".join(lines)


def describe(robot: Robot) -> str:
    """Everything above, one section after the other."""
    return "\n\n".join([dh_table(robot), dynamics_table(robot), rotor_inertia_table(robot)])
