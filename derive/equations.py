"""Writes the closed forms for people: Markdown with LaTeX (renders on a repository page).

Two readings of each dynamic quantity: the general one (every parameter a symbol, as the
parametric Functions use it) and this robot's (parameters that are zero in its file set to
zero), which is where the textbook structure shows: for the tutorial's SCARA, M depends on
q2 alone.

Text from the robot file (description, joint names) goes in through `markdown_text`: one line,
Markdown's and HTML's special characters escaped, so it can neither break the D-H table nor add
a heading, a tag or a formula. The banner's comment holds only `safe_name`/`safe_command` text.
"""
from __future__ import annotations

import re

import sympy as sp

from . import quantities
from .base_parameters import base_latex
from .kinematics import ELEMENTARY, tidy
from .python_writer import safe_command, safe_name


#: characters a backslash makes literal in (GitHub-flavoured) Markdown; & < > become entities
_MD_ESCAPE = set("\\`*_[]#|$~")
_MD_ENTITY = {"&": "&amp;", "<": "&lt;", ">": "&gt;"}


def markdown_text(text: str) -> str:
    """`text` as literal Markdown on one line: line breaks and runs of white space become one
    space, characters that are not printable are dropped, & < > are written as entities (no HTML
    tag or comment), and the characters Markdown reads as markup (backslash, backtick, * _ [ ] # |
    $ ~) are backslash-escaped (no emphasis, link, heading, table cell or formula); a leading
    - + = or "1." is escaped too (no list, rule or heading underline)."""
    text = " ".join(str(text).split())
    out = []
    for ch in text:
        if ch in _MD_ENTITY:
            out.append(_MD_ENTITY[ch])
        elif ch in _MD_ESCAPE:
            out.append("\\" + ch)
        elif ch.isprintable():
            out.append(ch)
    s = "".join(out)
    if s[:1] in ("-", "+", "="):
        s = "\\" + s
    return re.sub(r"^(\d+)([.)])", r"\1\\\2", s)


def _latex(e) -> str:
    return sp.latex(e, mul_symbol=None)


def latex_names(d) -> dict:
    """LaTeX names: m_2, r_{2x}, I_{2xx}, J_{m2}, G_2, B_2, T_{c2}^+, g_x, q_1, \\dot q_1, ..."""
    names = {}
    for i in range(d.spec.n):
        j = i + 1
        table = {"m": f"m_{{{j}}}", "rx": f"r_{{{j}x}}", "ry": f"r_{{{j}y}}", "rz": f"r_{{{j}z}}",
                 "Ixx": f"I_{{{j}xx}}", "Iyy": f"I_{{{j}yy}}", "Izz": f"I_{{{j}zz}}", "Ixy": f"I_{{{j}xy}}",
                 "Iyz": f"I_{{{j}yz}}", "Ixz": f"I_{{{j}xz}}", "Jm": f"J_{{m{j}}}", "G": f"G_{{{j}}}",
                 "B": f"B_{{{j}}}", "Tc_pos": f"T_{{c{j}}}^{{+}}", "Tc_neg": f"T_{{c{j}}}^{{-}}"}
        for key, tex in table.items():
            names[d.sym.link(i, key)] = tex
        names[d.sym.q[i]] = f"q_{{{j}}}"
        names[d.sym.qd[i]] = rf"\dot{{q}}_{{{j}}}"
        names[d.sym.qdd[i]] = rf"\ddot{{q}}_{{{j}}}"
    for s, ax in zip(d.sym.gravity, "xyz"):
        names[s] = f"g_{{{ax}}}"
    for s in d.sym.consts:
        names[s] = f"{s.name[0]}_{{{s.name[1:]}}}"
    for s, _ in d.dyn.groups.order:
        names[s] = f"k_{{{s.name[1:]}}}"
    return names


def _heading(name: str) -> list[str]:
    """A quantity's section: its title from the table of quantities, then its purpose and equation."""
    q = quantities.quantity(name)
    return [f"## {q.title}", "", f"{markdown_text(q.doc)}: `{q.formula}`.", ""]


def functions_section(d) -> list[str]:
    """The Functions the derivation produced, one line each from the table of quantities."""
    n = d.spec.n
    L = ["## Functions", "", "Every quantity is a CasADi Function of that name (and a parametric one, name + "
         f"`{quantities.PARAMETRIC_SUFFIX}`, with the parameter vector p as last input); shapes for n = {n}.", "",
         "| Function | inputs | outputs | what |", "|---|---|---|---|"]

    def args(group):
        out = []
        for a in group:
            names, shape = a.names(n), _shape_text(a.entry_shape(n, n_base=d.base.count))
            out.append(f"`{names[0]}` ... `{names[-1]}` {shape} each" if a.split else f"`{a.name}` {shape}")
        return ", ".join(out)

    for q in quantities.rows(closed_form_ik=d.ik is not None):
        formula = q.formula.replace("|", "\\|")  # a table cell: GitHub reads \| as | even in code
        L.append(f"| `{q.name}` | {args(q.inputs)} | {args(q.outputs)} | {markdown_text(q.doc)}: `{formula}` |")
    return L + [""]


def _shape_text(shape: tuple) -> str:
    return "scalar" if not shape else " x ".join(str(k) for k in shape)


def dh_table(d, names) -> list[str]:
    """The D-H table and the lengths kept as symbols."""
    spec, sym = d.spec, d.sym
    L = []
    L += ["## D-H table", ""]
    if spec.convention == "modified":
        L += ["| joint | $\\alpha_{i-1}$ | $a_{i-1}$ | $d_i$ | $\\theta_i$ | type | limits |", "|---|---|---|---|---|---|---|"]
    else:
        L += ["| joint | $\\alpha_i$ | $a_i$ | $d_i$ | $\\theta_i$ | type | limits |", "|---|---|---|---|---|---|---|"]
    for i, j in enumerate(spec.joints):
        dv = f"$q_{{{i + 1}}}$" + (f" + {j.offset:g}" if j.offset and j.type == "prismatic" else "") \
            if j.type == "prismatic" else f"{j.d:g}"
        tv = f"$q_{{{i + 1}}}$" + (f" + {j.offset:g}" if j.offset and j.type == "revolute" else "") \
            if j.type == "revolute" else f"{j.theta:g}"
        L.append(f"| {i + 1} ({markdown_text(j.name)}) | {j.alpha:g} | {j.a:g} | {dv} | {tv} | {j.type} | [{j.qlim[0]:g}, {j.qlim[1]:g}] |")
    L += ["", "Lengths kept as symbols: " + ", ".join(f"${names[s]} = {v:g}$ m" for s, v in
                                                     sorted(sym.consts.items(), key=lambda kv: kv[0].name)) + ".", ""]
    return L


def frames_table(d, names) -> list[str]:
    """The general joint frames (origin xyz, rpy, axis) and the lengths kept as symbols."""
    spec, sym = d.spec, d.sym

    def vec(v):
        return "[" + ", ".join(f"{x:g}" for x in v) + "]"

    L = ["## Joint frames", "", "Joint i's frame in link i-1's frame: $T_x(x) T_y(y) T_z(z) R_z(\\text{yaw}) R_y(\\text{pitch}) "
         "R_x(\\text{roll})$, then the motion about (revolute) or along (prismatic) the axis by $q_i$ + offset "
         "(URDF's joint origin and axis).", "",
         "| joint | origin xyz | origin rpy | axis | offset | type | limits |", "|---|---|---|---|---|---|---|"]
    for i, j in enumerate(spec.joints):
        f = j.frame
        L.append(f"| {i + 1} ({markdown_text(j.name)}) | {vec(f.xyz)} | {vec(f.rpy)} | {vec(f.axis)} | {j.offset:g} | "
                 f"{j.type} | [{j.qlim[0]:g}, {j.qlim[1]:g}] |")
    lengths = ", ".join(f"${names[s]} = {v:g}$ m" for s, v in sorted(sym.consts.items(), key=lambda kv: kv[0].name))
    return L + ["", ("Lengths kept as symbols: " + lengths + ".") if lengths else "No length symbols.", ""]


def equations_markdown(d, command: str) -> str:
    spec, sym, dyn, kin = d.spec, d.sym, d.dyn, d.kin
    names = latex_names(d)
    tex = lambda e: sp.latex(e, symbol_names=names)  # noqa: E731
    zero = {s: sp.Integer(0) for s, v in zip(sym.params, spec.params()) if v == 0}
    groups = dyn.groups.substitution()
    gzero = {k: sp.Integer(0) for k, e in groups.items() if sp.expand(e.xreplace(zero)) == 0}
    special = lambda e: sp.expand(e.xreplace(zero).xreplace(gzero))  # noqa: E731
    L = [f"<!-- GENERATED FILE - DO NOT EDIT. Made by scara-sym from {safe_name(spec.source)} "
         f"(sha256 {spec.text_sha256[:16]}...). Regenerate with: {safe_command(command)} -->",
         f"# Closed forms of `{spec.name}` ({spec.joint_types}, {spec.convention_text})", "",
         markdown_text(spec.description), "",
         "Every formula below is what the generated Functions compute; the derivation writes this file. "
         "Conventions: SI units, joint variables $q_i$; revolute $\\theta_i = q_i + \\text{offset}_i$, "
         "prismatic $d_i = q_i + \\text{offset}_i$; inertia about the centre of mass in the link frame.", ""]
    L += functions_section(d)

    if spec.convention == "frames":
        L += frames_table(d, names)
    else:
        L += dh_table(d, names)

    L += ["## Link transforms", ""]
    for i, steps in enumerate(kin.steps):
        T = sp.eye(4)
        for kind, val in steps:
            T = T * ELEMENTARY[kind](val)
        T = T.applyfunc(tidy)
        rel = "".join({"Rx": r"R_x", "Ry": r"R_y", "Rz": r"R_z", "Tx": r"T_x", "Ty": r"T_y", "Tz": r"T_z"}[k] + f"({tex(v)})" for k, v in steps)
        L += [f"$$T_{{{i}{i + 1}}} = {rel} = {tex(T)}$$", ""]
    L += _heading("fk") + [f"$$T = \\text{{base}}\\,T_{{01}}\\cdots T_{{{spec.n - 1}{spec.n}}}\\,\\text{{tool}} = "
          f"{tex(kin.tool_pose)}$$", ""]
    L += _heading("jacobian") + ["Rows $[v; \\omega]$ of the tool point, world frame: "
          "revolute column $[z_j \\times (p - o_j);\\ z_j]$, prismatic $[z_j;\\ 0]$.", "",
          f"$$J(q) = {tex(kin.jacobian)}$$", ""]

    L += _heading("mass_matrix") + [
          "$M(q) = \\sum_i m_i J_{v,i}^T J_{v,i} + J_{\\omega,i}^T I_i J_{\\omega,i} + \\operatorname{diag}(G_i^2 J_{m,i})$, "
          "with each link's Jacobians in its own frame. With this robot's numbers (parameters that are zero "
          "in its file set to zero):", ""]
    n = spec.n
    for r in range(n):
        for c in range(r, n):
            e = special(dyn.M[r, c])
            if e != 0:
                L.append(f"$$M_{{{r + 1}{c + 1}}} = {tex(e)}$$")
    L += ["", "Parameter groups (the general form uses them with every parameter kept):", ""]
    for s, e in dyn.groups.order:
        L.append(f"$$k_{{{s.name[1:]}}} = {tex(e)}$$")
    L += ["", "<details><summary>General form of M (every parameter a symbol)</summary>", ""]
    for r in range(n):
        for c in range(r, n):
            if dyn.M[r, c] != 0:
                L.append(f"$$M_{{{r + 1}{c + 1}}} = {tex(dyn.M[r, c])}$$")
    L += ["", "</details>", ""]

    L += _heading("coriolis") + [
          "$C_{kj} = \\sum_i \\Gamma_{kij} \\dot q_i$, $\\Gamma_{kij} = \\tfrac12 (\\partial_{q_i} M_{kj} + "
          "\\partial_{q_j} M_{ki} - \\partial_{q_k} M_{ij})$, so $\\dot M - 2C$ is skew-symmetric "
          "(checked symbolically before writing). With this robot's numbers:", ""]
    L += _coriolis_entries(d, special, tex)
    L += [""] + _heading("gravity_torque")
    L += ["$V(q) = -\\sum_i m_i\\, g \\cdot p_{c,i}(q)$ (zero at the world origin), "
          "$G(q) = \\partial V / \\partial q$. With this robot's numbers:", ""]
    L.append(f"$$V = {tex(special(dyn.potential))}$$")
    for r in range(n):
        L.append(f"$$G_{{{r + 1}}} = {tex(special(dyn.G[r]))}$$")
    L += [""] + _heading("friction_torque")
    L += ["Motor friction referred to the link side: viscous $B G^2 \\dot q$ and Coulomb "
          "$|G|\\,T_c^{\\pm}$ selected by the sign of $\\dot q$ ($[x>0]$ is 1 when true, else 0):", ""]
    for r in range(n):
        L.append(f"$$F_{{{r + 1}}} = {tex(dyn.F[r])}$$")
    L += [""] + _heading("kinetic_energy")
    L += ["$T = \\tfrac12 \\dot q^T M \\dot q$ (rotors included). With this robot's numbers:",
          "", f"$$T = {tex(special(dyn.kinetic))}$$", ""]
    L += _regressor_section(d)
    L += _ik_section(d, tex)
    L += ["## Parameter values", "", "| parameter | value |", "|---|---|"]
    for s, v in zip(sym.params, spec.params()):
        L.append(f"| ${names[s]}$ | {v:.10g} |")
    return "\n".join(L) + "\n"


def _coriolis_entries(d, special, tex) -> list[str]:
    """C's entries, or where C's closed form lost to the Newton-Euler program by more than
    formulation.CLOSE (a seven-joint arm: tens of thousands of terms, megabytes of LaTeX that nobody
    reads and seconds to print) its size instead: it follows from M above by the formula."""
    n, form = d.spec.n, d.formulation.get("coriolis", "lagrangian")
    counts = d.formulation.get("coriolis_instructions", {})
    if form != "lagrangian" and "lagrangian_lower_bound" in counts:
        terms = sum(len(e) for row in d.dyn.christoffel for e in row)
        return [f"Not printed entry by entry: the closed form has {terms} terms in the parameters and, with this "
                "robot's numbers, at least "
                f"{counts['lagrangian_lower_bound']} CasADi instructions, against {counts[form]} for the "
                f"Newton-Euler program ({form.replace('_', ' ')}, derive/rne.py: the recursion's polarisation, "
                "column $j$ of $C$ is $B(\\dot q, e_j)$) that the generated `coriolis` computes; the derivation "
                "checks the two agree entry by entry. The closed form is the formula above applied to $M$."]
    out = []
    for r in range(n):
        for c in range(n):
            e = special(d.dyn.C[r, c])
            if e != 0:
                out.append(f"$$C_{{{r + 1}{c + 1}}} = {tex(e)}$$")
    return out


def _regressor_section(d) -> list[str]:
    """The regressor (how it is made) and the table of base parameters with their closed forms."""
    base = d.base
    L = _heading("regressor") + [
        "Per joint j the standard parameters $m_j$, $m_j c_j$, the inertia about link frame j's origin "
        "$I_{o,j} = I_{c,j} + m_j (c_j^T c_j\\,1 - c_j c_j^T)$, $I_{a,j} = G_j^2 J_{m,j}$, $F_{v,j} = G_j^2 B_j$, "
        "$F_{c,j}$, $F_{o,j}$ (Coulomb $F_c\\,\\mathrm{sign}(\\dot q) + F_o\\,[\\dot q \\ne 0]$); column k of Y is "
        "$\\sum_i J_i^T W_i$ with $W_i$ the wrench at link i's origin per unit of parameter k.", ""]
    L += _heading("base_regressor")
    how = ("found and verified in exact arithmetic in the lengths and gravity" if base.exact else
           "found in floating point (angles that are not multiples of pi/2), verified to round-off")
    L += [f"{base.count} base parameters of {len(base.standard)} standard ones, {how}; "
          f"valid for gravity whose zero components are this file's. $Y_b$ holds the columns of Y of the parameter "
          "each is named after ($R$: others regrouped into it).", "",
          "| base parameter | closed form |", "|---|---|"]
    for name, tex in zip(base.names, base.latex):
        L.append(f"| ${base_latex(name)}$ | ${tex}$ |")
    unseen = [s.name for k, s in enumerate(base.standard)
              if k not in base.kept and all(base.matrix[r, k] == 0 for r in range(base.count))]
    L += ["", "Standard parameters no torque depends on: " + (", ".join(unseen) if unseen else "none") + ".", ""]
    if base.needs_motion:
        L += [f"Joints {', '.join(map(str, base.needs_motion))}: a constant gravity force along the joint regroups with "
              "its Coulomb offset, which acts only while it moves; $\\tau = Y_b \\pi_b$ holds for $\\dot q_j \\neq 0$ "
              "(at rest only static samples tell them apart).", ""]
    return L


def _ik_section(d, tex) -> list[str]:
    ik = d.ik
    if ik is None:
        return [f"## {quantities.quantity('ik').title}", "",
                "Not a SCARA-family chain (four joints, three revolute and one "
                "prismatic, every axis vertical): no closed form; the numerical solver serves it.", ""]
    x, y, z, yaw = ik.pose
    jn = lambda j: f"q_{{{j + 1}}}"  # noqa: E731
    L = _heading("ik") + [
         f"A SCARA-family chain ({ik.order}): joints {', '.join(f'${jn(j)}$' for j in ik.arm)} revolute about "
         f"vertical axes (signs {list(ik.signs[:3])}), ${jn(ik.prismatic)}$ the vertical stroke (sign {ik.signs[3]}). "
         "The derivation showed from the frames that the wrist axis moves as a planar two-link arm:", "",
         f"$$c_0 = {tex(ik.c0.T)},\\quad u_1 = {tex(ik.u[0].T)},\\quad u_2 = {tex(ik.u[1].T)},\\quad "
         f"u_3 = {tex(ik.u[2].T)},\\quad \\psi_0 = {tex(ik.psi0)},\\quad z_0 = {tex(ik.z0)}$$", "",
         f"$$\\ell_1 = {tex(ik.l1)},\\quad \\ell_2 = {tex(ik.l2)},\\quad b_1 = {tex(ik.b[0])},\\quad "
         f"b_2 = {tex(ik.b[1])}$$", "",
         "For a pose $(x, y, z, \\psi)$: the wrist $w = (x, y) - c_0 - R_z(\\psi - \\psi_0)\\,u_3$, "
         "$\\cos B = (|w|^2 - \\ell_1^2 - \\ell_2^2) / (2 \\ell_1 \\ell_2)$ (reachable when $|\\cos B| \\le 1$), "
         "$B = \\pm\\arccos(\\cos B)$ for the two elbow branches:", "",
         f"$$|w| = {tex(ik.radius)},\\qquad \\cos B = {tex(ik.cos_elbow)}$$", ""]
    for label, sol in (("branch $B \\ge 0$", ik.solutions[0]), ("branch $B \\le 0$", ik.solutions[1])):
        L.append(f"{label} (clamping of $\\cos B$ to $[-1, 1]$ written as min/max):")
        L.append("")
        for j in range(len(sol)):
            L.append(f"$${jn(j)} = {tex(sol[j])}$$")
        L.append("")
    return L
