"""The derivation pipeline: robot file -> sympy closed forms -> checks -> generated/<robot>/.

    spec = read_robot("robot.toml")
    d = derive(spec)                    # stages 1-2 (kinematics, dynamics), with progress
    write_generated(d, "generated/x")   # stage 3: module, C, equations, manifest; atomic

The files written: <name>.py (rebuilds the Functions with casadi alone), <name>.c/.h (CasADi's
C code of every Function), equations.md (the closed forms for people), manifest.json,
robot.toml (the exact input bytes). Writing is deterministic and atomic: files are produced in
a temporary folder beside the target and swapped in only when all are complete (on Linux in one
step, renameat2 RENAME_EXCHANGE, so a reader never finds the folder without its manifest).

The output folder is checked before any work (`check_output`, derive/output_folder.py: a new or
empty folder, or one derive wrote itself holding nothing else; another robot file's only with force).
"""
from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

from scara_sym.errors import DerivationError
from scara_sym.spec import RobotSpec, read_robot
from scara_sym.version import VERSION

from . import base_parameters, formulation, inverse_kinematics, quantities
from .base_parameters import BaseSet, derive_base_parameters
from .probe import check_derivation
from .dynamics import Dynamics, derive_dynamics, friction
from .equations import equations_markdown
from .inverse_kinematics import ScaraIK, derive_scara_ik
from .kinematics import Kinematics, Symbols, derive_kinematics, make_symbols
from .module_template import RUNTIME_FACTORY, RUNTIME_HELPERS
from .output_folder import check_output, make_temporary, remove_leftovers, same_content, swap_in
from .rne import FORMS, Program, derive_coriolis_program, derive_mass_program, derive_rne
from .python_writer import (Builder, CasadiPrinter, builder_source, header_text, regenerate_command, safe_command,
                            safe_name, signatures_source)
from .regressor import Regressor, derive_regressor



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
    #: the recursive Newton-Euler programs by form (derive/rne.py), and which formulation writes the
    #: inverse dynamics with the instruction counts that decided it (derive/formulation.py)
    programs: dict = field(default_factory=dict)
    formulation: dict = field(default_factory=dict)
    #: seconds per stage, in order (progress output and manifest)
    stages: dict = field(default_factory=dict)
    stages_cpu: dict = field(default_factory=dict)  # the same in CPU seconds of this process

    #: the Newton-Euler programs of M by form (derive/rne.py, derive_mass_program)
    mass_programs: dict = field(default_factory=dict)
    #: the Newton-Euler programs of the Christoffel C by form (derive/rne.py, derive_coriolis_program)
    coriolis_programs: dict = field(default_factory=dict)
    #: builder sources made while deriving (name -> text, as module_source writes it): the writer reuses them
    sources: dict = field(default_factory=dict)

    @property
    def torque_program(self) -> Program | None:
        """The Newton-Euler program that writes the inverse dynamics, or None (the Lagrangian closed form)."""
        form = self.formulation.get("inverse_dynamics", "lagrangian")
        return self.programs.get(form.removeprefix("newton_euler_")) if form != "lagrangian" else None

    @property
    def coriolis_program(self) -> Program | None:
        """The Newton-Euler program that writes C(q, qd), or None (the Lagrangian closed form)."""
        form = self.formulation.get("coriolis", "lagrangian")
        return self.coriolis_programs.get(form.removeprefix("newton_euler_")) if form != "lagrangian" else None

    @property
    def mass_program(self) -> Program | None:
        """The Newton-Euler program that writes M(q), or None (the Lagrangian closed form)."""
        form = self.formulation.get("mass_matrix", "lagrangian")
        return self.mass_programs.get(form.removeprefix("newton_euler_")) if form != "lagrangian" else None

    def closed_forms(self) -> dict[str, list[sp.Matrix]]:
        """The closed form of each quantity, keyed by its name in the table (derive/quantities.py):
        one matrix per Function output of its row (a split output: one per entry)."""
        k, d, n = self.kin, self.dyn, self.spec.n
        out = {
            "fk": [k.tool_pose],
            "link_frames": list(k.world_frames()[:n + 1]),
            "jacobian": [k.jacobian],
            "mass_matrix": [self.mass_program.outputs if self.mass_program else d.M],
            "coriolis": [self.coriolis_program.outputs if self.coriolis_program else d.C],
            "gravity_torque": [d.G],
            "friction_torque": [d.F],
            "inverse_dynamics": [self.torque_program.outputs if self.torque_program else d.tau],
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
            chosen = {"inverse_dynamics": self.torque_program, "mass_matrix": self.mass_program,
                      "coriolis": self.coriolis_program}.get(q.name)
            program = chosen.assignments if chosen else ()
            out.append(Builder(q.name, q.summary(), [a.name for a in q.inputs], list(zip(names, mats)),
                               collect=q.name not in _NOT_TRIG_POLYNOMIALS and not program, program=program))
        return out


#: closed forms not grouped by trig factor: not polynomials in sin/cos (arccos, square roots), or kept
#: factored (the regressors: link quantities shared, see derive/regressor.py)
_NOT_TRIG_POLYNOMIALS = ("ik", "regressor")


def _progress_default(msg: str) -> None:
    print(f"  [derive] {msg}", file=sys.stderr, flush=True)


class _Stages:
    """Times the stages of a derivation: `mark(key, message)` ends the stage `key`, prints the message
    with its seconds, and keeps them (Derivation.stages, the manifest's stage_seconds)."""

    #: derive_dynamics' progress messages -> stage keys
    KEYS = (("mass matrix", "mass_matrix"), ("Coriolis", "coriolis"), ("gravity", "gravity"),
            ("parameters grouped", "grouping"), ("inverse dynamics:", "formulation"))

    def __init__(self, progress):
        self.progress, self.seconds, self.cpu = progress, {}, {}
        self.start()

    def mark(self, key: str | None, msg: str) -> None:
        now, cpu = time.perf_counter(), time.process_time()
        if key is None:
            key = next((k for prefix, k in self.KEYS if msg.startswith(prefix)), "other")
        self.seconds[key] = round(self.seconds.get(key, 0.0) + now - self.t, 3)
        self.cpu[key] = round(self.cpu.get(key, 0.0) + cpu - self.c, 3)
        self.t, self.c = now, cpu
        self.progress(f"{msg} ({now - self._start:.2f} s, cpu {cpu - self._cpu:.2f} s)")

    def start(self) -> "_Stages":
        self._start = self.t = time.perf_counter()
        self._cpu = self.c = time.process_time()
        return self


def derive(spec: RobotSpec, robot_text: bytes | None = None, progress=_progress_default, check: bool = True) -> Derivation:
    """Run the symbolic stages for a validated robot; `check` runs the identities of `check_derivation`.
    Each stage's message ends with the seconds since the start; Derivation.stages keeps each stage's time.
    Independent stages may run in worker processes (`_worker_pool`); none is left behind on an error."""
    try:
        return _derive(spec, robot_text, progress, check)
    finally:
        for pool in _POOLS:
            pool.shutdown(wait=False, cancel_futures=True)
        _POOLS.clear()
        _JOB.clear()


def _derive(spec: RobotSpec, robot_text: bytes | None, progress, check: bool) -> Derivation:
    t0 = time.perf_counter()
    if robot_text is None:
        robot_text = Path(spec.source).read_bytes()
    st = _Stages(progress)
    progress(f"{spec.name}: {spec.n} joints ({spec.joint_types}), {spec.convention_text}")
    sym = make_symbols(spec)
    kin = derive_kinematics(spec, sym)
    st.mark("kinematics", "link frames, tool pose and geometric Jacobian")
    regressor_job = _start_regressor(spec, kin)  # in a worker process, beside the dynamics (or None)
    F = friction(sym)
    programs = {form: derive_rne(kin, F, form) for form in FORMS}
    st.mark("newton_euler", "recursive Newton-Euler programs of the inverse dynamics: "
            + ", ".join(f"{form} {len(p.assignments)} steps" for form, p in programs.items()))
    choice: dict = {}

    def decide(tr, tau, F):
        counts = {f"newton_euler_{form}": formulation.builder_count(program_source(sym, p), "inverse_dynamics",
                                                                     ["q", "qd", "qdd"], spec, sym)
                  for form, p in programs.items()}
        best = min(counts.values())
        bound = formulation.ring_terms(spec, sym, tr, tau)
        if bound >= formulation.CLOSE * best:  # far: the Lagrangian form's lower bound is enough
            counts["lagrangian_lower_bound"] = bound
        else:
            counts["lagrangian_estimate"] = formulation.ring_count(spec, sym, tr, tau, F)
        choice.update(counts=counts)
        st.mark("formulation", "instruction counts of the inverse dynamics: "
                + ", ".join(f"{k} {v}" for k, v in counts.items()))
        return counts.get("lagrangian_estimate", bound) < formulation.CLOSE * best  # close: count it as written

    dyn = derive_dynamics(kin, progress=lambda msg: st.mark(None, msg), decide=decide)
    counts = choice["counts"]
    if dyn.tau is not None:
        b = Builder("inverse_dynamics", "candidate", ["q", "qd", "qdd"], [("tau", dyn.tau)])
        counts["lagrangian"] = formulation.builder_count(_source(sym, b, dyn.groups.order), "inverse_dynamics",
                                                         ["q", "qd", "qdd"], spec, sym, dyn.groups.order)
    chosen = _fewest(counts)
    d = Derivation(spec=spec, robot_text=robot_text, sym=sym, kin=kin, dyn=dyn, ik=None, seconds=0.0,
                   programs=programs, formulation={"inverse_dynamics": chosen, "forward_dynamics_torque": chosen,
                                                   "instructions": dict(sorted(counts.items()))})
    st.mark("formulation", f"inverse dynamics: {chosen} ({counts[chosen]} CasADi instructions; "
            + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()) if k != chosen) + ")")
    coriolis_job = _start_lagrangian_coriolis(d)  # in a worker when the closed form may win
    _choose_mass_matrix(d)
    st.mark("formulation", f"mass matrix: {d.formulation['mass_matrix']} ("
            + ", ".join(f"{k} {v}" for k, v in d.formulation["mass_matrix_instructions"].items()) + ")")
    coriolis_counts = _count_coriolis(d)
    st.mark("formulation", "Coriolis matrix: Newton-Euler program counted ("
            + ", ".join(f"{k} {v}" for k, v in coriolis_counts.items()) + ")")
    if regressor_job is None:
        d.reg, d.base = _regressor_and_base(spec, kin, st.mark)
    else:
        _finish_regressor(d, st, *regressor_job)
    d.ik = derive_scara_ik(kin)
    st.mark("inverse_kinematics", "closed-form inverse kinematics: " + (
        f"SCARA family ({spec.joint_types}), two elbow branches" if d.ik else "not a SCARA-family chain, numerical IK only"))
    _choose_coriolis(d, coriolis_counts, *coriolis_job)
    st.mark("formulation", f"Coriolis matrix: {d.formulation['coriolis']} ("
            + ", ".join(f"{k} {v}" for k, v in d.formulation["coriolis_instructions"].items()) + ")")
    if check:
        how = check_derivation(d)
        st.mark("checks", f"checks passed ({how}): M symmetric, dM/dt - 2C skew-symmetric, "
                "tau = M qdd + C qd + G + F for every formulation")
    d.seconds = time.perf_counter() - t0
    d.stages, d.stages_cpu = dict(st.seconds), dict(st.cpu)
    return d


def _choose_mass_matrix(d: Derivation) -> None:
    """M by the Lagrangian closed form or a Newton-Euler program (derive_mass_program), whichever is fewer
    CasADi instructions with the robot file's numbers; the Lagrangian form is counted as written when a
    lower bound of it (one addition per non-zero term) comes within formulation.CLOSE of the program."""
    spec, sym, dyn, n = d.spec, d.sym, d.dyn, d.spec.n
    d.mass_programs = {form: derive_mass_program(d.kin, form) for form in FORMS}
    counts = {f"newton_euler_{form}": formulation.builder_count(program_source(sym, p, "mass_matrix"), "mass_matrix",
                                                                 ["q"], spec, sym)
              for form, p in d.mass_programs.items()}
    best = min(counts.values())
    values = {s: float(v) for s, v in zip(sym.params, spec.params())}
    values.update({s: float(v) for s, v in sym.consts.items()})
    values.update({s: float(e.xreplace(values)) for s, e in dyn.groups.order})

    def coefficient(term) -> float:  # the term's number times its parameters and groups
        v = 1.0
        for f in sp.Mul.make_args(term):
            base, ex = f.as_base_exp()
            if f.is_Number:
                v *= float(f)
            elif base in values:
                v *= values[base] ** int(ex)
        return v

    bound = sum(max(0, sum(1 for t in sp.Add.make_args(dyn.M[r, c]) if coefficient(t) != 0.0) - 1)
                for r in range(n) for c in range(r, n))
    text = None
    if bound >= formulation.CLOSE * best:
        counts["lagrangian_lower_bound"] = bound
    else:
        text = builder_text(d, "mass_matrix", lagrangian=True)
        counts["lagrangian"] = formulation.builder_count(text, "mass_matrix", ["q"], spec, sym, dyn.groups.order)
    _choose(d, "mass_matrix", counts, text)


def _fewest(counts: dict) -> str:
    """The formulation of the fewest CasADi instructions among those counted as written (bounds and
    estimates are no candidates), the Lagrangian closed form on a tie."""
    ranked = sorted(counts.items(), key=lambda kv: (kv[1], kv[0] != "lagrangian"))
    return next(k for k, _ in ranked if k == "lagrangian" or k.startswith("newton_euler"))


def _choose(d: Derivation, name: str, counts: dict, text: str | None) -> None:
    """Record the formulation of quantity `name` (M, C) and its counts; the Lagrangian builder's
    `text`, made for counting, is kept for the writer when the closed form wins (made once)."""
    d.formulation[name] = _fewest(counts)
    d.formulation[f"{name}_instructions"] = dict(sorted(counts.items()))
    if d.formulation[name] == "lagrangian":
        d.sources[name] = text


def _release(pool) -> None:
    """Shut down a pool of derive's workers (what it still runs is cancelled) and drop their job."""
    pool.shutdown(wait=True, cancel_futures=True)
    _JOB.clear()


def _regressor_and_base(spec: RobotSpec, kin: Kinematics, progress) -> tuple[Regressor, BaseSet]:
    reg = derive_regressor(kin, progress=lambda msg: progress("regressor", msg))
    base = derive_base_parameters(reg, spec.gravity, kin.sym.consts, progress=lambda msg: progress("base_parameters", msg))
    return reg, base


def _job_regressor():
    """In a worker: the regressor and the base parameters; returns Y, the parameter names, the base set and
    the stage messages with their seconds (wall, cpu) since the job started (the canonical columns and their
    ring stay here: derive_regressor(d.kin) makes them again where wanted)."""
    spec, kin = _JOB
    t0, c0, marks = time.perf_counter(), time.process_time(), []
    reg, base = _regressor_and_base(spec, kin, lambda key, msg: marks.append(
        (key, msg, time.perf_counter() - t0, time.process_time() - c0)))
    return reg.Y, reg.names, base, marks


def _start_regressor(spec: RobotSpec, kin: Kinematics):
    """The regressor and base parameters depend on the kinematics alone: for five or more joints on two or
    more cores they are derived in a forked worker while this process derives the dynamics. (pool, future) or None."""
    pool = _worker_pool(spec.n, workers=1)
    if pool is None:
        return None
    _JOB[:] = [spec, kin]
    return pool, pool.submit(_job_regressor)


def _finish_regressor(d: Derivation, st: "_Stages", pool, future) -> None:
    try:
        Y, names, d.base, marks = future.result()
    finally:
        _release(pool)
    d.reg = Regressor(Y=Y, ring=None, columns=[], names=names)
    st.mark("regressor_wait", "regressor and base parameters from the worker process")
    last = (0.0, 0.0)
    for key, msg, wall, cpu in marks:  # the worker's stages, its own times
        st.seconds[key] = round(st.seconds.get(key, 0.0) + wall - last[0], 3)
        st.cpu[key] = round(st.cpu.get(key, 0.0) + cpu - last[1], 3)
        last = (wall, cpu)
        st.progress(f"{msg} (in a worker process: {wall:.2f} s, cpu {cpu:.2f} s)")


def _start_lagrangian_coriolis(d: Derivation):
    """Start sympy's CSE of the Lagrangian C (its written instruction count, the writer's largest piece of
    work) in a worker process at once, while this one goes on, when the closed form may be the smaller:
    its lower bound (`formulation.ring_terms`) under CLOSE x n x the inverse dynamics' best program (a
    C program costs about n inverse dynamics). Returns (lower bound, pool, future): the pool None when it
    is not started (too large, or no workers); `_choose_coriolis` decides with the exact rule."""
    spec, sym, dyn = d.spec, d.sym, d.dyn
    bound = formulation.ring_terms(spec, sym, dyn.ring[0], [c for row in dyn.christoffel for c in row])
    best = min(v for k, v in d.formulation["instructions"].items() if k.startswith("newton_euler"))
    pool = _worker_pool(spec.n, workers=1) if bound < formulation.CLOSE * spec.n * best else None
    if pool is None:
        return bound, None, None
    _JOB[:] = [d, None]
    return bound, pool, pool.submit(_job_lagrangian, "coriolis")


def _count_coriolis(d: Derivation) -> dict:
    """The Newton-Euler program of C, in the form (com or origin) whose program of M is the smaller (both
    follow the same zeros of the robot file: on the Puma 560 and the Panda, counted in both forms, the same
    form won), and its instruction count."""
    mass = d.formulation["mass_matrix_instructions"]
    form = min(FORMS, key=lambda f: (mass[f"newton_euler_{f}"], FORMS.index(f)))
    d.coriolis_programs = {form: derive_coriolis_program(d.kin, form)}
    return {f"newton_euler_{form}": formulation.builder_count(program_source(d.sym, p, "coriolis"), "coriolis",
                                                               ["q", "qd"], d.spec, d.sym)
            for form, p in d.coriolis_programs.items()}


def _choose_coriolis(d: Derivation, counts: dict, bound: int, pool, future) -> None:
    """C by the Lagrangian closed form (the Christoffel symbols of M) or the Newton-Euler program
    (derive_coriolis_program: the same matrix), whichever is fewer CasADi instructions, as for M: the
    closed form counted as written when its lower bound comes within formulation.CLOSE of the program
    (from the worker of `_start_lagrangian_coriolis`, or made here), else the bound is recorded."""
    text = None
    try:
        if bound >= formulation.CLOSE * min(counts.values()):
            counts["lagrangian_lower_bound"] = bound
        else:
            text = future.result() if future is not None else builder_text(d, "coriolis", lagrangian=True)
            counts["lagrangian"] = formulation.builder_count(text, "coriolis", ["q", "qd"], d.spec, d.sym,
                                                             d.dyn.groups.order)
    finally:
        if pool is not None:
            _release(pool)
    _choose(d, "coriolis", counts, text)


def program_source(sym, program: Program, name: str = "inverse_dynamics") -> str:
    """The builder source of a Newton-Euler program (the inverse dynamics or M, as the module writes it)."""
    inputs = [a.name for a in quantities.quantity(name).inputs]
    b = Builder(name, "candidate", inputs, [("out", program.outputs)], collect=False, program=program.assignments)
    return _source(sym, b)


def _source(sym, b: Builder, groups=(), pose=()) -> str:
    """Builder b's source as the module writes it: its inputs and parameters unpacked, the parameter
    groups `groups` ((symbol, expression) in order) read from k."""
    unpack = {"q": sym.q, "qd": sym.qd, "qdd": sym.qdd, "pose": list(pose)}
    return builder_source(b, CasadiPrinter({s: s.name for s in sym.params}), unpack, sym.index(),
                          {s: i for i, (s, _) in enumerate(groups)})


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


def module_source(d: Derivation, command: str, sources: dict | None = None) -> str:
    """The generated module's text; `sources`: builder sources already made (name -> text, by
    `builder_text`, e.g. in worker processes), the others are made here."""
    spec, sym = d.spec, d.sym
    sources = sources or {}
    names = {s: s.name for s in sym.params}
    printer = CasadiPrinter(names)
    param_index = sym.index()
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
    out.append("# the lengths (a1 is p's a_1, ...) stay names in the closed forms, read from p by each builder\n")
    out.append("\ndef groups(p):\n    \"\"\"Parameter groups k (each a polynomial in p) the closed forms are written in.\"\"\"\n")
    used = set()
    for _, e in d.dyn.groups.order:
        used |= e.free_symbols
    for s in sorted((s for s in used if s in param_index), key=lambda s: param_index[s]):
        out.append(f"    {s.name} = p[{param_index[s]}]\n")
    for s, e in d.dyn.groups.order:
        out.append(f"    {s.name} = {printer.doprint(e)}\n")
    out.append("    return [" + ", ".join(s.name for s in group_syms) + "]\n")
    out.append(inverse_kinematics.module_source(d.ik, sym.index(), spec.name))
    out.append(base_parameters.module_source(d.base, sym.consts, sym.gravity, spec.gravity, sym.index()))
    unpack = {"q": sym.q, "qd": sym.qd, "qdd": sym.qdd, "pose": d.ik.pose if d.ik else []}
    for b in d.builders:
        text = sources[b.name] if b.name in sources else builder_source(b, printer, unpack, param_index, group_index)
        out.append("\n\n" + text)
    out.append(RUNTIME_HELPERS)
    out.append(signatures_source(quantities.rows(closed_form_ik=d.ik is not None), spec.n))
    out.append(RUNTIME_FACTORY)
    return "".join(out)


def builder_text(d: Derivation, name: str, lagrangian: bool = False) -> str:
    """The source of one builder of the generated module (as module_source writes it); `lagrangian`:
    the Lagrangian closed form's builder whatever the formulation chosen."""
    sym = d.sym
    if lagrangian:
        forms = {"mass_matrix": d.dyn.M, "inverse_dynamics": d.dyn.tau, "coriolis": d.dyn.C}
        row = quantities.quantity(name)
        b = Builder(name, row.summary(), [a.name for a in row.inputs], [(row.output_names(d.spec.n)[0], forms[name])])
    else:
        b = next(b for b in d.builders if b.name == name)
    return _source(sym, b, d.dyn.groups.order, d.ik.pose if d.ik else ())


# -- writer work in worker processes ------------------------------------------------------------
# The largest builders (sympy's CSE of C and M) and equations.md are independent pieces of text: on
# a machine with more than one core they are made by forked worker processes (which inherit the
# derivation: nothing big is pickled) while this process writes the rest. Same text either way.

#: builders made in a worker when the derivation is large enough to pay for it
_WORKER_BUILDERS = ("coriolis", "mass_matrix", "kinetic_energy", "inverse_dynamics", "regressor")
_JOB: list = []  # the derivation and command the forked workers read
_POOLS: list = []  # the pools started, shut down at the end of derive()


def _job_builder(name: str) -> str:
    return builder_text(_JOB[0], name)


def _job_lagrangian(name: str) -> str:
    return builder_text(_JOB[0], name, lagrangian=True)


def _job_equations() -> str:
    return equations_markdown(_JOB[0], _JOB[1])


def _children_cpu() -> float:
    """CPU seconds of this process's finished child processes (the workers), 0 where unknown."""
    try:
        import resource
    except ImportError:
        return 0.0
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _worker_pool(n: int, workers: int = 2):
    """A pool of `workers` forked workers for a derivation of n >= 5 joints on a machine with two
    or more cores (None otherwise: the work runs here). SCARA_SYM_WORKERS=0 switches them off."""
    import multiprocessing

    if (n < 5 or (os.cpu_count() or 1) < 2 or os.environ.get("SCARA_SYM_WORKERS", "") == "0"
            or "fork" not in multiprocessing.get_all_start_methods()):
        return None
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork"))
    _POOLS.append(pool)  # derive() shuts down what its stages leave open
    return pool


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
    st = _Stages(progress)
    tmp = make_temporary(target)
    pool = _worker_pool(d.spec.n)
    children0 = _children_cpu()
    try:
        jobs = {}
        if pool is not None:
            _JOB[:] = [d, command]
            jobs["equations"] = pool.submit(_job_equations)
            heavy = [b.name for b in d.builders if b.name in _WORKER_BUILDERS and not b.program
                     and b.name not in d.sources]
            jobs.update({name: pool.submit(_job_builder, name) for name in heavy})
        sources = {**d.sources, **{name: job.result() for name, job in jobs.items() if name != "equations"}}
        src = module_source(d, command, sources)
        (tmp / f"{spec.name}.py").write_text(src)
        (tmp / "robot.toml").write_bytes(d.robot_text)
        st.mark("python_module", "python module written")
        mod = _import_file(tmp / f"{spec.name}.py", f"_scara_sym_gen_{spec.name}")
        num = mod.functions()
        par = mod.parametric_functions()
        check_functions(spec, num)
        st.mark("functions_checked", "Functions built and checked: M positive definite, forward dynamics inverts inverse dynamics")
        allf = {**num, **{k + "_p": v for k, v in par.items()}}
        write_c(allf, tmp, spec.name, header)
        st.mark("c_source", "C source and header written")
        from .c_writer import write_embedded_c

        embedded = write_embedded_c(num, tmp, spec.name, header, spec)
        st.mark("embedded_c", "embedded C, self-test and test vectors written")
        equations = jobs["equations"].result() if "equations" in jobs else equations_markdown(d, command)
        if pool is not None:  # done: their CPU time counts once they have exited
            pool.shutdown(wait=True)
            st.cpu["workers"] = round(_children_cpu() - children0, 3)
        (tmp / "equations.md").write_text(equations)
        st.mark("equations", "equations written")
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
            "formulation": d.formulation,
            "embedded_c": embedded,
            "derivation_seconds": round(d.seconds, 3),  # the symbolic stages
            "total_seconds": round(d.seconds + time.perf_counter() - t_write, 3),  # with the writers
            "stage_seconds": {**d.stages, **st.seconds},  # each stage's time, derivation then writers
            "stage_cpu_seconds": {**d.stages_cpu, **st.cpu},  # the same in CPU time (other work on the machine aside)
        }
        for fn in sorted(p.name for p in tmp.iterdir()):
            manifest["files"][fn] = hashlib.sha256((tmp / fn).read_bytes()).hexdigest()
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
        check_output(out_dir, spec, force=force)  # again: the folder may have changed meanwhile
        if target.exists() and same_content(tmp, target):
            shutil.rmtree(tmp)
            progress(f"{out_dir}: up to date, nothing changed")
            return manifest
        swap_in(tmp, target)
        progress(f"{out_dir}: written")
        return manifest
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
            _POOLS.remove(pool)
            _JOB.clear()


def derive_file(path: str | Path, out_dir: str | Path, command: str | None = None, progress=_progress_default,
                force: bool = False) -> dict:
    """Read, derive and write a robot file; the output folder is checked (`check_output`) first."""
    spec = read_robot(path)
    check_output(out_dir, spec, force=force)
    d = derive(spec, Path(path).read_bytes(), progress=progress)
    return write_generated(d, out_dir, command=command, progress=progress, force=force)
