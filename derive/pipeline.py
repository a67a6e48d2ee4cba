"""The derivation pipeline: robot file -> sympy closed forms -> checks -> generated/<robot>/.

    spec = read_robot("robot.toml")
    d = derive(spec)                    # stages 1-2 (kinematics, dynamics), with progress
    write_generated(d, "generated/x")   # stage 3: module, C, equations, manifest; atomic

The files written: <name>.py (rebuilds the Functions with casadi alone), <name>.c/.h (CasADi's
C code of every Function), equations.md (the closed forms for people), manifest.json,
robot.toml (the exact input bytes). Writing is deterministic and atomic: files are produced in
a temporary folder beside the target and swapped in only when all are complete (on Linux in one
step, renameat2 RENAME_EXCHANGE, so a reader never finds the folder without its manifest).

The output folder is checked before any work (`check_output`): derive replaces a folder as a
whole, so it takes only a new or empty folder, or one it wrote itself (its manifest.json) that
holds nothing else; one made from a different robot file (another sha256) only with force=True
(`--force`). A symbolic link is followed: the folder it points to is replaced. Leftovers of
killed runs beside the target (.<name>.tmp-<pid>-*, .<name>.old-<pid>-*) are removed.
"""
from __future__ import annotations

import ctypes
import errno
import hashlib
import importlib.util
import json
import os
import re
import secrets
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from scara_sym.errors import DerivationError, GeneratedCodeError
from scara_sym.spec import RobotSpec, read_robot
from scara_sym.version import VERSION

from . import quantities
from .canonical import reduce_trig
from . import base_parameters
from .base_parameters import BaseSet, derive_base_parameters
from .dynamics import Dynamics, derive_dynamics
from .equations import equations_markdown
from .inverse_kinematics import ScaraIK, derive_scara_ik
from .kinematics import Kinematics, Symbols, derive_kinematics, make_symbols
from .module_template import RUNTIME_FACTORY, RUNTIME_HELPERS
from .python_writer import (Builder, CasadiPrinter, builder_source, header_text, regenerate_command, safe_command,
                            safe_name, signatures_source)
from .regressor import Regressor, derive_regressor

#: manifest fields that depend on the run, not on the input (left out of byte comparisons)
VOLATILE_FIELDS = ("derivation_seconds", "total_seconds")


@dataclass
class Derivation:
    spec: RobotSpec
    robot_text: bytes
    sym: Symbols
    kin: Kinematics
    dyn: Dynamics
    ik: ScaraIK | None
    seconds: float
    reg: Regressor | None = None
    base: BaseSet | None = None

    def closed_forms(self) -> dict[str, list[sp.Matrix]]:
        """The closed form of each quantity, keyed by its name in the table (derive/quantities.py):
        one matrix per Function output of its row (a split output: one per entry)."""
        k, d, n = self.kin, self.dyn, self.spec.n
        out = {
            "fk": [k.tool_pose],
            "link_frames": list(k.world_frames()[:n + 1]),
            "jacobian": [k.jacobian],
            "mass_matrix": [d.M],
            "coriolis": [d.C],
            "gravity_torque": [d.G],
            "friction_torque": [d.F],
            "inverse_dynamics": [d.tau],
            "kinetic_energy": [sp.Matrix([[d.kinetic]])],
            "potential_energy": [sp.Matrix([[d.potential]])],
            "regressor": [self.reg.Y],
        }
        if self.ik is not None:
            ik = self.ik
            out["ik"] = [ik.solutions[0].row_join(ik.solutions[1]), sp.Matrix([[ik.cos_elbow]]),
                         sp.Matrix([[ik.radius]])]
        return out

    @property
    def builders(self) -> list[Builder]:
        """One Builder per row of the table that has one (derive/quantities.py), in table order, its
        inputs, output names and docstring from the row. A row without a closed form, a closed form
        without a row, or a matrix of another shape than the row's is a DerivationError."""
        n = self.spec.n
        forms = self.closed_forms()
        table = [q for q in quantities.rows(closed_form_ik=self.ik is not None) if q.builder]
        missing = [q.name for q in table if q.name not in forms]
        extra = sorted(set(forms) - {q.name for q in table})
        if missing or extra:
            raise DerivationError(f"{self.spec.name}: the closed forms and the table of quantities "
                                  f"(derive/quantities.py) disagree: rows without a closed form {missing}, closed "
                                  f"forms without a row {extra}")
        out = []
        for q in table:
            names = q.output_names(n)
            shapes = [a.casadi_shape(n, n_base=self.base.count) for a in q.outputs for _ in a.names(n)]
            mats = forms[q.name]
            got = [m.shape for m in mats]
            if got != shapes:
                raise DerivationError(f"{self.spec.name}: the closed form of {q.name} has outputs of shapes {got}, "
                                      f"its row in derive/quantities.py {dict(zip(names, shapes))}")
            out.append(Builder(q.name, q.summary(), [a.name for a in q.inputs], list(zip(names, mats)),
                               collect=q.name not in _NOT_TRIG_POLYNOMIALS))
        return out


#: closed forms not grouped by trig factor: not polynomials in sin/cos (arccos, square roots), or kept
#: factored (the regressors: link quantities shared, see derive/regressor.py)
_NOT_TRIG_POLYNOMIALS = ("ik", "regressor")


def _progress_default(msg: str) -> None:
    print(f"  [derive] {msg}", file=sys.stderr, flush=True)


def derive(spec: RobotSpec, robot_text: bytes | None = None, progress=_progress_default, check: bool = True) -> Derivation:
    """Run the symbolic stages for a validated robot; `check` runs the identities of `check_derivation`."""
    t0 = time.perf_counter()
    if robot_text is None:
        robot_text = Path(spec.source).read_bytes()
    progress(f"{spec.name}: {spec.n} joints ({spec.joint_types}), {spec.convention_text}")
    sym = make_symbols(spec)
    kin = derive_kinematics(spec, sym)
    progress("link frames, tool pose and geometric Jacobian")
    dyn = derive_dynamics(kin, progress=progress)
    reg = derive_regressor(kin, progress=progress)
    base = derive_base_parameters(reg, spec.gravity, sym.consts, progress=progress)
    ik = derive_scara_ik(kin)
    progress("closed-form inverse kinematics: " + (f"SCARA family ({spec.joint_types}), two elbow branches"
                                                     if ik else "not a SCARA-family chain, numerical IK only"))
    d = Derivation(spec=spec, robot_text=robot_text, sym=sym, kin=kin, dyn=dyn, ik=ik, seconds=0.0, reg=reg, base=base)
    if check:
        check_derivation(d)
        progress("symbolic checks passed: M symmetric, dM/dt - 2C skew-symmetric, tau = M qdd + C qd + G + F")
    d.seconds = time.perf_counter() - t0
    return d


def check_derivation(d: Derivation) -> None:
    """Refuse a derivation whose M is not symmetric, whose dM/dt - 2C is not skew-symmetric, or
    whose tau is not M qdd + C qd + G + F. All three are checked symbolically (exactly)."""
    sym, dyn, n = d.sym, d.dyn, d.spec.n
    variables = [*sym.q, *sym.qd, *sym.qdd]
    for r in range(n):
        for c in range(r + 1, n):
            if sp.expand(dyn.M[r, c] - dyn.M[c, r]) != 0:
                raise DerivationError(f"{d.spec.name}: M is not symmetric at ({r + 1}, {c + 1})")
    M, C = dyn.M, dyn.C
    dMdt = sp.zeros(n, n)
    for i in range(n):
        dMdt += M.diff(sym.q[i]) * sym.qd[i]
    S = dMdt - 2 * C
    probe = _Probe(d)
    for r in range(n):
        for c in range(r, n):
            residual = probe.residual(reduce_trig(S[r, c] + S[c, r], variables), M)
            if residual:
                raise DerivationError(f"{d.spec.name}: dM/dt - 2C is not skew-symmetric at ({r + 1}, {c + 1}): "
                                      f"S + S^T = {residual:.3g} at a random state")
    qd, qdd = sp.Matrix(sym.qd), sp.Matrix(sym.qdd)
    diff = (M * qdd + C * qd + dyn.G + dyn.F - dyn.tau).applyfunc(sp.expand)
    for k, e in enumerate(diff):
        residual = probe.residual(e, M)
        if residual:
            raise DerivationError(f"{d.spec.name}: tau_{k + 1} differs from (M qdd + C qd + G + F)_{k + 1} "
                                  f"by {residual:.3g} at a random state")


class _Probe:
    """Decides whether an expression that should vanish does. Exactly zero is the rule; a robot
    with float constants (a twist of 0.3 rad) leaves round-off terms, accepted when they are
    below 1e-9 of the size of M at random states."""

    def __init__(self, d: Derivation, samples: int = 3, seed: int = 0):
        import random

        rng = random.Random(seed)
        sym = d.sym
        free = [*sym.q, *sym.qd, *sym.qdd, *sym.params, *sym.consts]
        self.points = []
        for _ in range(samples):
            pt = {s: sp.Float(rng.uniform(0.5, 1.5)) for s in free}
            pt.update({k: e.xreplace(pt) for k, e in d.dyn.groups.order})  # groups are functions of p
            self.points.append(pt)

    def residual(self, e: sp.Expr, M: sp.Matrix) -> float:
        if e == 0:
            return 0.0
        if getattr(self, "_scales", None) is None or self._scaled is not M:
            self._scaled = M  # the size of M at each point, computed once
            self._scales = [1.0 + max(abs(float(x.xreplace(pt))) for x in M) for pt in self.points]
        worst = 0.0
        for pt, scale in zip(self.points, self._scales):
            worst = max(worst, abs(float(e.xreplace(pt))) / scale)
        return worst if worst > 1e-9 else 0.0


def check_functions(spec: RobotSpec, funcs: dict, samples: int = 200, seed: int = 0) -> None:
    """Refuse Functions whose M is not positive definite or whose results are not finite,
    at `samples` random states within the joint limits."""
    import numpy as np

    rng = np.random.default_rng(seed)
    lo, hi = np.array([j.qlim for j in spec.joints]).T
    for s in range(samples):
        q = rng.uniform(lo, hi)
        qd, qdd = rng.standard_normal(spec.n), rng.standard_normal(spec.n)
        M = np.array(funcs["mass_matrix"](q))
        if not np.all(np.isfinite(M)):
            raise DerivationError(f"{spec.name}: M is not finite at q = {q.tolist()}")
        try:
            np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            raise DerivationError(f"{spec.name}: M is not positive definite at q = {q.tolist()} "
                                  f"(smallest eigenvalue {np.linalg.eigvalsh(M).min():.3g})") from None
        tau = np.array(funcs["inverse_dynamics"](q, qd, qdd)).ravel()
        if not np.all(np.isfinite(tau)):
            raise DerivationError(f"{spec.name}: inverse dynamics not finite at sample {s}")
        back = np.array(funcs["forward_dynamics"](q, qd, tau)).ravel()
        # judged in torque space, relative to the largest term of the equation: a friction- or
        # gravity-dominated joint loses digits of qdd to round-off in tau - C qd - G - F, not to a wrong model
        residual = np.abs(M @ (back - qdd)).max() if np.all(np.isfinite(back)) else np.inf
        terms = [tau, M @ qdd, np.array(funcs["gravity_torque"](q)).ravel(), np.array(funcs["friction_torque"](qd)).ravel()]
        scale = max(1.0, *(np.abs(t).max() for t in terms))
        if not residual <= 1e-9 * scale:
            raise DerivationError(f"{spec.name}: forward dynamics does not invert inverse dynamics at sample {s} "
                                  f"(torque residual |M (qdd_back - qdd)| = {residual:.3g}, more than 1e-9 of the "
                                  f"largest term {scale:.3g}; qdd error {np.abs(back - qdd).max():.3g})")


# ---------------------------------------------------------------------------------------------
# writers


def module_source(d: Derivation, command: str) -> str:
    spec, sym = d.spec, d.sym
    names = {s: s.name for s in sym.params}
    printer = CasadiPrinter(names)
    param_index = {s: i for i, s in enumerate(sym.params)}
    group_syms = [s for s, _ in d.dyn.groups.order]
    group_index = {s: i for i, s in enumerate(group_syms)}
    out = [header_text(VERSION, spec.source, spec.text_sha256, command)]
    out.append(f'"""Closed forms of robot {spec.name!r} ({spec.joint_types}), rebuilt as CasADi Functions.\n\n'
               f"Import and call `functions()` (numbers folded in) or `parametric_functions()` (parameter\n"
               f'vector p as the last input). Conventions: scara-sym docs/conventions.md.\n"""\n')
    out.append("import math  # noqa: F401\n\nimport casadi as ca\n\n")
    out.append(f"NAME = {spec.name!r}\nN = {spec.n}\nJOINT_TYPES = {spec.joint_types!r}\n"
               f"CONVENTION = {spec.convention!r}\nROBOT_SHA256 = {spec.text_sha256!r}\n")
    out.append("PARAM_NAMES = (\n" + "".join(f"    {nm!r},\n" for nm in spec.param_names()) + ")\n")
    out.append("#: the robot file's parameter vector, in PARAM_NAMES order\nPARAMS = (\n"
               + "".join(f"    {float(v)!r},  # {nm}\n" for nm, v in zip(spec.param_names(), spec.params())) + ")\n\n")
    out.append("# lengths of the D-H table (m), kept as names in the closed forms\n")
    for s in sorted(sym.consts, key=lambda s: s.name):
        out.append(f"{s.name} = {float(sym.consts[s])!r}\n")
    out.append("\n\ndef groups(p):\n    \"\"\"Parameter groups k (each a polynomial in p) the closed forms are written in.\"\"\"\n")
    used = set()
    for _, e in d.dyn.groups.order:
        used |= e.free_symbols
    for s in sorted((s for s in used if s in param_index), key=lambda s: param_index[s]):
        out.append(f"    {s.name} = p[{param_index[s]}]\n")
    for s, e in d.dyn.groups.order:
        out.append(f"    {s.name} = {printer.doprint(e)}\n")
    out.append("    return [" + ", ".join(s.name for s in group_syms) + "]\n")
    out.append(ik_geometry_source(d))
    out.append(base_parameters.module_source(d.base, sym.consts, sym.gravity, spec.gravity))
    unpack = {"q": sym.q, "qd": sym.qd, "qdd": sym.qdd, "pose": d.ik.pose if d.ik else []}
    for b in d.builders:
        out.append("\n\n" + builder_source(b, printer, unpack, param_index, group_index))
    out.append(RUNTIME_HELPERS)
    out.append(signatures_source(quantities.rows(closed_form_ik=d.ik is not None), spec.n))
    out.append(RUNTIME_FACTORY)
    return "".join(out)


def ik_geometry_source(d: Derivation) -> str:
    """IK_GEOMETRY: the numbers of the SCARA-family geometry (see derive/inverse_kinematics.py)."""
    if d.ik is None:
        return "\n\n#: not a SCARA-family chain: no closed-form inverse kinematics\nIK_GEOMETRY = None\n"
    ik, vals = d.ik, {s: v for s, v in d.sym.consts.items()}

    def num(e):
        return repr(float(sp.N(sp.sympify(e).xreplace(vals), 30)))

    fields = [("order", repr(ik.order)), ("arm", repr(ik.arm)), ("prismatic", repr(ik.prismatic)),
              ("signs", repr(ik.signs)), ("c0", f"({num(ik.c0[0])}, {num(ik.c0[1])})"),
              ("l1", num(ik.l1)), ("l2", num(ik.l2)), ("b1", num(ik.b[0])), ("b2", num(ik.b[1])),
              ("u3", f"({num(ik.u[2][0])}, {num(ik.u[2][1])})"), ("psi0", num(ik.psi0)), ("z0", num(ik.z0)),
              ("tool_down", repr(ik.tool_down))]
    body = "".join(f"    {k!r}: {v},\n" for k, v in fields)
    return ("\n\n#: SCARA-family geometry behind the closed-form IK: joints arm = (r1, r2, r3) and prismatic,\n"
            "#: axis signs (r1, r2, r3, P), first axis c0, link lengths l1, l2 and angles b1, b2, tool offset u3 from\n"
            "#: the yaw axis, yaw offset psi0, tool height z0 at q_P = 0 (see derive/inverse_kinematics.py)\n"
            "IK_GEOMETRY = {\n" + body + "}\n")


def _import_file(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(mod)
    return mod


def write_c(funcs: dict, folder: Path, name: str, header_comment: str) -> None:
    """CasADi's C code of every Function (numeric and parametric) into <name>.c and <name>.h."""
    import casadi as ca

    cg = ca.CodeGenerator(f"{name}.c", {"with_header": True, "with_mem": False, "verbose": False,
                                         "prefix": f"{name}_"})
    for f in funcs.values():
        cg.add(f)
    cwd = os.getcwd()
    try:
        os.chdir(folder)
        cg.generate()
    finally:
        os.chdir(cwd)
    from .c_writer import c_comment

    for fn in (f"{name}.c", f"{name}.h"):
        p = folder / fn
        p.write_text(c_comment(header_comment) + p.read_text())


def write_generated(d: Derivation, out_dir: str | Path, command: str | None = None,
                    progress=_progress_default, force: bool = False) -> dict:
    """Write generated/<robot>/ atomically. Returns the manifest. Unchanged content is left alone.

    `out_dir` must pass `check_output` (checked first, and again just before the swap); `force`
    lets it replace the code of a different robot file. `command` (the regenerate line of the
    banners and manifest) is written only as `safe_command` makes it."""
    import casadi as ca

    out_dir = Path(out_dir)
    spec = d.spec
    target = check_output(out_dir, spec, force=force)
    command = command or regenerate_command(spec.source, out_dir)
    command = safe_command(command)
    header = header_text(VERSION, spec.source, spec.text_sha256, command)
    target.parent.mkdir(parents=True, exist_ok=True)
    for gone in remove_leftovers(target):
        progress(f"removed {gone}, left behind by a run that was stopped")
    t_write = time.perf_counter()
    tmp = _make_temporary(target)
    try:
        src = module_source(d, command)
        (tmp / f"{spec.name}.py").write_text(src)
        (tmp / "robot.toml").write_bytes(d.robot_text)
        progress("python module written")
        mod = _import_file(tmp / f"{spec.name}.py", f"_scara_sym_gen_{spec.name}")
        num = mod.functions()
        par = mod.parametric_functions()
        check_functions(spec, num)
        progress("Functions built and checked: M positive definite, forward dynamics inverts inverse dynamics")
        allf = {**num, **{k + "_p": v for k, v in par.items()}}
        write_c(allf, tmp, spec.name, header)
        progress("C source and header written")
        from .c_writer import write_embedded_c

        embedded = write_embedded_c(num, tmp, spec.name, header, spec)
        progress("embedded C, self-test and test vectors written")
        (tmp / "equations.md").write_text(equations_markdown(d, command))
        progress("equations written")
        manifest = {
            "generated_by": f"scara-sym {VERSION}",
            "regenerate": command,
            "robot": spec.name,
            "robot_file": "robot.toml",
            "robot_source": safe_name(spec.source),
            "robot_sha256": spec.text_sha256,
            "joint_types": spec.joint_types,
            "tools": {"sympy": sp.__version__, "casadi": ca.__version__,
                      "python": ".".join(map(str, sys.version_info[:2]))},
            "files": {},
            "instructions": {k: int(f.n_instructions()) for k, f in num.items()},
            "instructions_parametric": {k: int(f.n_instructions()) for k, f in par.items()},
            "parameter_groups": len(d.dyn.groups.order),
            "embedded_c": embedded,
            "derivation_seconds": round(d.seconds, 3),  # the symbolic stages
            "total_seconds": round(d.seconds + time.perf_counter() - t_write, 3),  # with the writers
        }
        for fn in sorted(p.name for p in tmp.iterdir()):
            manifest["files"][fn] = hashlib.sha256((tmp / fn).read_bytes()).hexdigest()
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
        check_output(out_dir, spec, force=force)  # again: the folder may have changed meanwhile
        if target.exists() and same_content(tmp, target):
            shutil.rmtree(tmp)
            progress(f"{out_dir}: up to date, nothing changed")
            return manifest
        _swap_in(tmp, target)
        progress(f"{out_dir}: written")
        return manifest
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


# ---------------------------------------------------------------------------------------------
# the output folder: what may be replaced, leftovers, the atomic swap


def _listing(names: list[str], folder: Path, limit: int = 6) -> str:
    shown = [n + ("/" if (folder / n).is_dir() and not (folder / n).is_symlink() else "") for n in names[:limit]]
    more = f" and {len(names) - limit} more" if len(names) > limit else ""
    return ", ".join(repr(n) for n in shown) + more


def _own_manifest(folder: Path) -> dict | None:
    """The manifest.json `scara-sym derive` wrote in `folder`, or None (missing, unreadable, not ours)."""
    path = folder / "manifest.json"
    if path.is_symlink() or not path.is_file():
        return None
    try:
        m = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(m, dict) or not str(m.get("generated_by", "")).startswith("scara-sym "):
        return None
    if not isinstance(m.get("files"), dict):
        return None
    return m


def check_output(out_dir: str | Path, spec: RobotSpec, force: bool = False) -> Path:
    """The real folder `out_dir` names (a symbolic link followed), after checking that the
    derivation of `spec` may replace it; raises GeneratedCodeError (before any work) when not.

    Replaceable: a folder that does not exist, an empty one, or one `scara-sym derive` wrote (its
    manifest.json) holding only the files that manifest lists (and __pycache__); one made from a
    different robot file (another robot_sha256) only with `force`. Never the current folder or
    one that contains it."""
    out_dir = Path(out_dir)
    if out_dir.is_symlink() and not out_dir.exists():
        raise GeneratedCodeError(f"{out_dir}: a symbolic link to {os.readlink(out_dir)!r}, which does not exist: "
                                 "remove the link or point it at a folder")
    target = Path(os.path.realpath(out_dir))
    shown = str(out_dir) if target == Path(os.path.abspath(out_dir)) else f"{out_dir} (-> {target})"
    if not target.exists():
        return target
    if not target.is_dir():
        raise GeneratedCodeError(f"{shown}: exists and is not a folder; choose another output folder (-o DIR)")
    entries = sorted(os.listdir(target))
    if entries:
        _check_contents(target, shown, entries, spec, force)
    try:
        cwd = Path(os.getcwd()).resolve()
    except OSError:
        cwd = None
    if cwd is not None and (cwd == target or target in cwd.parents):
        raise GeneratedCodeError(f"{shown}: is the current folder or contains it; derive replaces the output "
                                 "folder as a whole, so run it from elsewhere or choose another folder (-o DIR)")
    return target


def _check_contents(target: Path, shown: str, entries: list[str], spec: RobotSpec, force: bool) -> None:
    manifest = _own_manifest(target)
    if manifest is None:
        raise GeneratedCodeError(
            f"{shown}: not empty and not a folder written by scara-sym derive (no manifest.json of its own): it holds "
            f"{_listing(entries, target)}. Derive replaces the output folder as a whole and will not delete them: "
            "choose a new or empty folder (-o DIR)")
    listed = set(manifest["files"]) | {"manifest.json"}
    foreign = [e for e in entries if not e.startswith("__")
               and (e not in listed or (target / e).is_symlink() or not (target / e).is_file())]
    if foreign:
        raise GeneratedCodeError(
            f"{shown}: written by scara-sym derive, but it also holds {_listing(foreign, target)}, which derive did "
            "not write. Derive replaces the folder as a whole and will not delete them: move them out first, or "
            "choose another folder (-o DIR)")
    old = str(manifest.get("robot_sha256", ""))
    if old != spec.text_sha256 and not force:
        made = manifest.get("robot_source")
        made = f"{safe_name(made)}" if made else "another robot file"
        raise GeneratedCodeError(
            f"{shown}: holds the generated code of robot {str(manifest.get('robot', '?'))!r} made from {made} "
            f"(sha256 {old[:12]}...), not from {safe_name(spec.source)} (robot {spec.name!r}, sha256 "
            f"{spec.text_sha256[:12]}...): to replace it, pass --force (force=True); to keep it, write elsewhere "
            "with -o DIR")


_LEFTOVER_AGE = 3600.0  # s: a leftover without a process id counts as abandoned after an hour


def _process_alive(pid: int) -> bool:
    if pid <= 0 or os.name == "nt":  # no signal-0 probe there: never claim a process is gone
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OverflowError:
        return False
    except OSError:  # EPERM: it exists, another user's
        return True
    return True


def remove_leftovers(target: Path) -> list[str]:
    """Remove the temporary folders of stopped runs beside `target`: .<name>.tmp-<pid>-<hex> and
    .<name>.old-<pid>-<hex> whose process is gone (and the older .<name>.tmp-XXXXXXXX,
    .<name>.old-<pid> when abandoned). Only folders with exactly these names; returns their names."""
    target = Path(target)
    pattern = re.compile(rf"\.{re.escape(target.name)}\.(?:tmp|old)-(?:(\d+)-[0-9a-f]{{8}}|(\d+)|([a-z0-9_]{{8}}))")
    removed = []
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return removed
    for entry in entries:
        m = pattern.fullmatch(entry.name)
        if m is None or not entry.is_dir(follow_symlinks=False):
            continue
        pid = m.group(1) or m.group(2)
        if pid is not None:
            gone = not _process_alive(int(pid))
        else:
            try:
                gone = time.time() - entry.stat(follow_symlinks=False).st_mtime > _LEFTOVER_AGE
            except OSError:
                gone = False
        if gone:
            shutil.rmtree(entry.path, ignore_errors=True)
            if not os.path.lexists(entry.path):
                removed.append(entry.name)
    return sorted(removed)


def _make_temporary(target: Path) -> Path:
    """A new folder .<name>.tmp-<pid>-<hex> beside `target`, with the permissions of any new folder
    (0o777 less the umask; tempfile.mkdtemp would make it 0o700)."""
    for _ in range(100):
        tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}")
        try:
            os.mkdir(tmp, 0o777)
        except FileExistsError:
            continue
        return tmp
    raise FileExistsError(errno.EEXIST, "no free temporary folder name", str(target.parent))


_AT_FDCWD = -100
_RENAME_EXCHANGE = 2
_renameat2 = None


def _exchange(a: Path, b: Path) -> bool:
    """Swap the folders at paths a and b in one step (Linux renameat2 with RENAME_EXCHANGE).
    False when this system or file system cannot (then nothing happened)."""
    global _renameat2
    if not sys.platform.startswith("linux"):
        return False
    if _renameat2 is None:
        try:
            fn = ctypes.CDLL(None, use_errno=True).renameat2
        except (OSError, AttributeError):  # a libc without it (glibc < 2.28, some musl)
            fn = False
        else:
            fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
            fn.restype = ctypes.c_int
        _renameat2 = fn
    if not _renameat2:
        return False
    if _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _swap_in(tmp: Path, target: Path) -> None:
    """Put the complete folder `tmp` at `target` and delete what was there."""
    if not target.exists():
        os.replace(tmp, target)
        return
    if _exchange(tmp, target):
        shutil.rmtree(tmp, ignore_errors=True)  # now the previous content
        return
    old = target.with_name(f".{target.name}.old-{os.getpid()}-{secrets.token_hex(4)}")
    os.replace(target, old)
    try:
        os.replace(tmp, target)
    except BaseException:
        os.replace(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)


def _masked_manifest(path: Path) -> dict:
    m = json.loads(path.read_text())
    for k in VOLATILE_FIELDS:
        m.pop(k, None)
    return m


def same_content(a: Path, b: Path) -> bool:
    """Two generated folders hold the same files, byte for byte (manifest: volatile fields aside)."""
    fa = sorted(p.name for p in a.iterdir() if not p.name.startswith("__"))
    fb = sorted(p.name for p in b.iterdir() if not p.name.startswith("__"))
    if fa != fb:
        return False
    for fn in fa:
        if fn == "manifest.json":
            if _masked_manifest(a / fn) != _masked_manifest(b / fn):
                return False
        elif (a / fn).read_bytes() != (b / fn).read_bytes():
            return False
    return True


def derive_file(path: str | Path, out_dir: str | Path, command: str | None = None, progress=_progress_default,
                force: bool = False) -> dict:
    """Read, derive and write a robot file; the output folder is checked (`check_output`) first."""
    spec = read_robot(path)
    check_output(out_dir, spec, force=force)
    d = derive(spec, Path(path).read_bytes(), progress=progress)
    return write_generated(d, out_dir, command=command, progress=progress, force=force)
