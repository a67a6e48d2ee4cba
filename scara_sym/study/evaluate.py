"""One design, evaluated: its parameter vector and motors, then every task of the study, into one
row of outputs. A design that breaks a rule or a limit is a row with its reason, never an error.

What a worker keeps between chunks (`context(study)`, one per study per process): the base robot
(loaded once, CasADi's interpreter: a design's folded Functions are new numbers, and compiling C
for each would cost more than the design), its parametric inverse dynamics mapped over each
trajectory's samples (built once; a design is one call with its p), each trajectory's joint
samples and each work area's reachability (at the base robot's geometry; when the study varies
lengths or joint limits, once per distinct geometry instead: Context.coverage_of, trajectory_of).

Per design:
  p         the base robot's parameter vector with the design's variables, its motors' Jm (and B, Tc
            when the catalogue gives them), its gear ratios G, and a payload merged into the last
            link (Robot.with_payload, once per distinct payload and last link);
  spec      RobotSpec.with_params(p) (the robot file's rules: an invalid design is a row with status
            "invalid"), the catalogue motors' peak_torque and max_speed put in;
  cycle     the task's CycleProblem (scara_sym.optimize.cycle_problem: the cycle's two NLPs built
            once per process, the varied entries of p a CasADi parameter) solved for p under the
            design's motor limits (a fresh pick_and_place_cycle on the Robot with p where the
            problem cannot serve: Coulomb friction), then sized (scara_sym.sizing.size_motors)
            along the optimal motion;
  trajectory  size_motors along the given joint or Cartesian path, tau from the parametric inverse
            dynamics with p;
  workspace the fraction of the work area's grid points the robot reaches (Robot.reachable).
"""
from __future__ import annotations

import dataclasses
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import geometry_params
from ..errors import ScaraSymError

__all__ = ["Context", "DesignRobot", "context", "evaluate_design", "evaluate_chunk", "output_columns", "design_spec", "UTIL_TOL"]

#: utilisation above 1 + UTIL_TOL counts as over the limit (IPOPT keeps the limits to its tolerance)
UTIL_TOL = 1e-6
#: the longest reason kept in a row [characters]
REASON_MAX = 400
#: geometries whose robot, coverages and Cartesian motions a process keeps (then it starts afresh)
GEOMETRY_MEMO = 64
#: geometries whose cycle problems (two IPOPT solvers each) a process keeps
CYCLE_MEMO = 8


@dataclass(frozen=True)
class DesignRobot:
    """What scara_sym.sizing.size_motors reads of a robot when the torques are given: the design's
    name, joints and validated spec (its motors' G, peak_torque and max_speed)."""

    name: str
    n: int
    joint_types: str
    spec: object


def _one_line(text: str) -> str:
    s = " ".join(str(text).split())
    return s if len(s) <= REASON_MAX else s[:REASON_MAX - 3] + "..."


class Context:
    """A study's base robot and each task's precomputed part, built once per process."""

    def __init__(self, study):
        from ..robot import load
        from .designs import DesignSpace

        self.study = study
        self.space = DesignSpace(study)
        self.robot = load(_robot_path(study), progress=lambda m: None, backend="interpreted")
        self.names = [j.name for j in self.robot.spec.joints]
        self.index = {name: k for k, name in enumerate(self.robot.param_names)}
        self._payload: dict = {}
        #: cycle tasks solved by one CycleProblem per task, built on first use (False: a fresh
        #: pick_and_place_cycle per design, the way before; the bench compares the two)
        self.reuse_cycles = True
        self.cycles: dict = {}
        #: the entries of p that are geometry (lengths, joint limits), and whether the study varies one:
        #: then a work area's coverage and a Cartesian path's joint motion are worked out per geometry
        #: (memoised: designs that differ only in motors, gears or payload share them)
        geometry = set(geometry_params.names(self.robot.spec.convention, self.robot.spec.joints))
        self.geometry = [k for k, name in enumerate(self.robot.param_names) if name in geometry]
        self.moves_geometry = any(v.kind == "param" and self.index[v.name] in self.geometry for v in study.variables)
        self._at_geometry: dict = {}
        self.trajectories = {}
        self.coverage = {}
        for task in study.tasks:
            if self.moves_geometry and (task.type == "workspace" or task.get("cartesian") is not None):
                continue  # per design geometry: coverage_of / trajectory_of
            if task.type == "trajectory":
                self.trajectories[task.name] = self._trajectory(task)
            elif task.type == "workspace":
                self.coverage[task.name] = self._coverage(task)

    def _geometry_robot(self, p: np.ndarray):
        """(key, the base robot at the geometry entries of p): everything else of p left at the base
        robot's, since neither the work area nor a Cartesian path's joint motion depends on it."""
        key = tuple(float(p[k]) for k in self.geometry)
        if key not in self._at_geometry:
            q = np.array(self.robot.params, dtype=float)
            q[self.geometry] = p[self.geometry]
            robot = self.robot.with_params(params=q, label="the design's geometry")
            if len(self._at_geometry) >= GEOMETRY_MEMO:
                self._at_geometry.clear()
            self._at_geometry[key] = {"robot": robot}
        return key, self._at_geometry[key]

    def coverage_of(self, task, p: np.ndarray) -> float:
        """The work area's coverage by the design of parameter vector p."""
        if not self.moves_geometry:
            return self.coverage[task.name]
        _, memo = self._geometry_robot(p)
        if ("coverage", task.name) not in memo:
            memo[("coverage", task.name)] = self._coverage(task, memo["robot"], design=True)
        return memo[("coverage", task.name)]

    def trajectory_of(self, task, p: np.ndarray):
        """The task's (t, q, qd, qdd, parametric ID map) for the design of parameter vector p."""
        if task.name in self.trajectories:
            return self.trajectories[task.name]
        _, memo = self._geometry_robot(p)
        if ("trajectory", task.name) not in memo:
            memo[("trajectory", task.name)] = self._trajectory(task, memo["robot"], design=True)
        return memo[("trajectory", task.name)]

    # -- tasks' fixed parts ------------------------------------------------------------------------
    def _trajectory(self, task, robot=None, design: bool = False):
        """The task's motion on `robot` (the base robot by default); a path it cannot follow is a
        StudyFileError (the base robot's) or, design=True, the design's ScaraSymError."""
        from ..cartesian import cartesian_line
        from ..trajectory import quintic

        robot = self.robot if robot is None else robot

        S = task.get("samples")
        parts = []
        t0 = 0.0
        q_prev = None
        key = "joints" if task.get("joints") is not None else "cartesian"
        pts = task.get(key)
        for k, T in enumerate(task.get("duration")):
            t = t0 + np.linspace(0.0, T, S)
            if key == "joints":
                q, qd, qdd = quintic(pts[k], pts[k + 1], t)
            else:
                try:
                    path = cartesian_line(robot, pts[k], pts[k + 1], t, q_start=q_prev, check_speed=False)
                except ScaraSymError as e:
                    if design:
                        raise ScaraSymError(f"cartesian[{k}] -> [{k + 1}]: the line cannot be followed at this "
                                            f"geometry: {_one_line(e)}") from None
                    raise _study_error(self.study, f"task ({task.name}).cartesian[{k}] -> [{k + 1}]",
                                       f"the line cannot be followed: {_one_line(e)}") from None
                q, qd, qdd = path.q, path.qd, path.qdd
                q_prev = q[-1]
            sl = slice(0 if k == 0 else 1, None)  # the shared sample once
            parts.append((t[sl], q[sl], qd[sl], qdd[sl]))
            t0 += T
        t, q, qd, qdd = (np.concatenate([p[i] for p in parts]) for i in range(4))
        f = self.robot.parametric_functions["inverse_dynamics"].map(t.shape[0])
        return t, q, qd, qdd, f

    def _coverage(self, task, robot=None, design: bool = False) -> float:
        robot = self.robot if robot is None else robot
        lo, hi = task.get("z")
        h = task.get("spacing")

        def axis(a, b):
            k = max(1, int(math.floor((b - a) / h + 1e-9)))
            return np.linspace(a, b, k + 1) if b > a else np.array([a])

        zs = axis(lo, hi)
        if task.get("shape") == "rectangle":
            X, Y = np.meshgrid(axis(*task.get("x")), axis(*task.get("y")), indexing="ij")
            xy = np.column_stack([X.ravel(), Y.ravel()])
        else:
            (cx, cy), (r0, r1), (p0, p1) = task.get("center"), task.get("r"), task.get("phi")
            xy = []
            for r in axis(r0, r1):
                k = max(1, int(math.ceil(r * (p1 - p0) / h)))
                for phi in np.linspace(p0, p1, k + 1):
                    xy.append((cx + r * math.cos(phi), cy + r * math.sin(phi)))
            xy = np.array(xy)
        P = np.column_stack([np.repeat(xy, len(zs), axis=0), np.tile(zs, len(xy))])
        try:
            return float(np.mean(robot.reachable(P)))
        except ScaraSymError as e:
            if design:
                raise
            raise _study_error(self.study, f"task ({task.name})", f"reachability: {_one_line(e)}") from None

    def cycle_problem(self, task, p: np.ndarray | None = None):
        """The task's CycleProblem (built once: the base robot's geometry, the scales of design 0's
        limits), or None when it cannot serve (Coulomb friction, a build that fails: each design
        is then solved fresh). When the study varies lengths or limits, one per geometry (that of
        p; the scales of design 0's limits at that geometry, so a row never depends on which design
        of its geometry a process met first), kept for CYCLE_MEMO geometries at a time."""
        geometry = self.moves_geometry and p is not None
        key = (task.name, *(float(p[k]) for k in self.geometry)) if geometry else task.name
        if key not in self.cycles:
            from ..optimize.cycle_problem import CycleProblem

            varying = [k for k in self.varying() if not (geometry and k in self.geometry)]
            try:
                if any(self.robot.param_names[k].startswith("Tc_") for k in varying):
                    raise _NoReuse  # the catalogue gives Coulomb friction: its smoothing depends on the design
                inputs = self.space[0]
                p0 = self.params(inputs)
                robot = self.robot
                if geometry:
                    p0[self.geometry] = p[self.geometry]
                    robot = self._geometry_robot(p)[1]["robot"]
                    if sum(isinstance(k, tuple) for k in self.cycles) >= CYCLE_MEMO:
                        for old in [k for k in self.cycles if isinstance(k, tuple)]:
                            del self.cycles[old]
                spec, _ = self.spec(p0, inputs, 0)
                kw = {"direction": task.get("direction")} if task.get("direction") is not None else {}
                self.cycles[key] = CycleProblem(
                    robot, place=task.get("place"), yaw=task.get("yaw"), up=task.get("up"),
                    across=task.get("across"), N=task.get("N"), limits=_limits(spec), max_iter=task.get("max_iter"),
                    varying=varying, **kw)
            except (ScaraSymError, _NoReuse):
                self.cycles[key] = None
        return self.cycles[key]

    def varying(self) -> list:
        """The entries of the parameter vector a design may change (params() writes them): the
        study's parameters, its motors' Jm (B, Tc where the catalogue gives them), its gear ratios,
        and the last link's entries a payload changes (found by merging two payloads)."""
        st, idx = self.study, self.index
        out = {idx[v.name] for v in st.variables if v.kind == "param"}
        for c in st.choices:
            j = c.joint + 1
            if c.motors:
                out.add(idx[f"Jm_{j}"])
                ms = [st.motor(name) for name in c.motors]
                if any(m.B is not None for m in ms):
                    out.add(idx[f"B_{j}"])
                if any(m.Tc is not None for m in ms):
                    out |= {idx[f"Tc_pos_{j}"], idx[f"Tc_neg_{j}"]}
            if c.gears:
                out.add(idx[f"G_{j}"])
        if any(v.name == "payload" for v in st.variables):
            p = np.array(self.robot.params)
            k = idx[f"m_{self.robot.n}"]  # the last link's block: m, r, I come first
            for mass in (1.0, 2.0):
                merged = np.array(self.robot.with_payload(mass, st.payload_com, st.payload_inertia).params)
                out |= {k + i for i in np.flatnonzero(merged[k:k + 10] != p[k:k + 10])}
            if any(idx[v.name] in range(k, k + 10) for v in st.variables if v.kind == "param"):
                out |= set(range(k, k + 10))  # the last link's own numbers vary too: the merge reaches every entry
        return sorted(out)

    def new_chunk(self) -> None:
        """Forget the cycles' warm starts: a chunk's results depend on its designs alone (the
        same serially, on any worker, and after a resume)."""
        for cp in self.cycles.values():
            if cp is not None:
                cp.forget()

    # -- a design's robot ----------------------------------------------------------------------------
    def params(self, inputs: dict) -> np.ndarray:
        """The design's parameter vector."""
        st = self.study
        p = np.array(self.robot.params, dtype=float)
        for v in st.variables:
            if v.kind == "param":
                p[self.index[v.name]] = inputs[v.name]
        for c in st.choices:
            j = c.joint + 1
            if c.motors:
                m = st.motor(inputs[f"motor_{self.names[c.joint]}"])
                p[self.index[f"Jm_{j}"]] = m.Jm
                if m.B is not None:
                    p[self.index[f"B_{j}"]] = m.B
                if m.Tc is not None:
                    p[self.index[f"Tc_pos_{j}"]], p[self.index[f"Tc_neg_{j}"]] = m.Tc
            if c.gears:
                p[self.index[f"G_{j}"]] = inputs[f"G_{j}"]
        mass = inputs.get("payload", 0.0)
        if mass > 0:
            k = self.index[f"m_{self.robot.n}"]  # the last link's block: m, r, I come first
            block = tuple(p[k:k + 10])
            key = (block, mass)
            if key not in self._payload:  # one Robot build when the last link is the file's, two otherwise
                carrier = self.robot if block == tuple(self.robot.params[k:k + 10]) else self.robot.with_params(params=p)
                merged = carrier.with_payload(mass, st.payload_com, st.payload_inertia)
                self._payload[key] = np.array(merged.params[k:k + 10])
            p[k:k + 10] = self._payload[key]
        return p

    def spec(self, p: np.ndarray, inputs: dict, index: int):
        """The design's RobotSpec (RobotFileError when p breaks the robot file's rules), with the
        catalogue motors' limits, and the rated torque per joint (inf: not given)."""
        spec = self.robot.spec.with_params(p, context=f"design {index}")
        joints = list(spec.joints)
        rated = np.full(spec.n, math.inf)
        for c in self.study.choices:
            if c.motors:
                m = self.study.motor(inputs[f"motor_{self.names[c.joint]}"])
                j = joints[c.joint]
                joints[c.joint] = dataclasses.replace(j, motor=dataclasses.replace(
                    j.motor, peak_torque=m.peak_torque, max_speed=m.max_speed))
                rated[c.joint] = m.rated_torque
        return dataclasses.replace(spec, joints=tuple(joints)), rated


class _NoReuse(Exception):
    """A cycle task the CycleProblem cannot serve (each design is solved fresh)."""


_CONTEXTS: dict = {}


def context(study) -> Context:
    """The study's Context in this process (built on first use, then reused by every chunk)."""
    key = (study.text_sha256, study.source)
    ctx = _CONTEXTS.get(key)
    if ctx is None:
        _CONTEXTS.clear()  # one study at a time per process
        ctx = _CONTEXTS[key] = Context(study)
    return ctx


def _limits(spec) -> dict:
    """The joint torque and speed limits of a design's spec (its motors' peak torque and speed)."""
    return {"torque": [j.motor.joint_torque_limit for j in spec.joints],
            "speed": [j.motor.joint_speed_limit for j in spec.joints]}


def _study_error(study, where: str, msg: str):
    from .errors import StudyFileError

    return StudyFileError(f"{study.source}: {where}: {msg}")


def _robot_path(study):
    """What scara_sym.load opens for the study's robot: None (the committed tutorial SCARA) or the
    robot file's bytes written once into the cache (a worker needs no shared file system; the
    derivation is cached by content)."""
    if study.robot_text is None:
        return None
    import hashlib

    sha = hashlib.sha256(study.robot_text).hexdigest()
    root = Path(os.environ.get("SCARA_SYM_CACHE", Path.home() / ".cache" / "scara_sym")) / "study-robots"
    path = root / f"{study.robot_spec.name}-{sha[:16]}.toml"
    if not path.is_file() or path.read_bytes() != study.robot_text:
        root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        tmp.write_bytes(study.robot_text)
        os.replace(tmp, path)
    return path


# -- the row --------------------------------------------------------------------------------------

def output_columns(study) -> list:
    """The output columns of every row (name, type), in order."""
    names = [j.name for j in study.robot_spec.joints]
    cols = [("status", "str"), ("feasible", "bool"), ("reason", "str"), ("limiting", "str"),
            ("cycle_time", "float")]
    cols += [(f"peak_util_{n}", "float") for n in names] + [(f"rms_util_{n}", "float") for n in names]
    for t in study.tasks:
        cols.append((f"{t.name}.feasible", "bool"))
        if t.type == "workspace":
            cols.append((f"{t.name}.coverage", "float"))
            continue
        if t.type == "cycle":
            cols.append((f"{t.name}.cycle_time", "float"))
        cols.append((f"{t.name}.limiting", "str"))
        for kind in ("torque", "speed", "rms"):
            cols += [(f"{t.name}.{kind}_util_{n}", "float") for n in names]
    cols.append(("seconds", "float"))
    return cols


class _NoCycle(Exception):
    """The cycle's optimisation did not converge (its statuses are the reason)."""


def _sized(ctx: Context, view: DesignRobot, rated, t, q, qd, qdd, tau, out: dict, task, hold=None) -> tuple:
    """Size the motors along one motion; fill the task's utilisation columns; (feasible, limiting,
    its utilisation).
    hold: (tau_rest (k, n), dwell [s]): k rests of `dwell` each after the motion, holding tau_rest,
    counted in the RMS: rms^2 = (rms_motion^2 T + dwell sum_k (tau_rest_k / G)^2) / (T + k dwell)."""
    from ..sizing import size_motors

    rep = size_motors(view, t, q, qd, qdd, tau=tau)
    rms_m = rep.rms_motor_torque
    if hold is not None:
        rest, dwell = hold
        T = rep.duration
        rms_m = np.sqrt((rms_m ** 2 * T + dwell * np.sum((rest / rep.G) ** 2, axis=0)) / (T + len(rest) * dwell))
    with np.errstate(divide="ignore", invalid="ignore"):
        rms = np.where(np.isfinite(rated), rms_m / rated, np.nan)
    # a limit the robot file does not give is no utilisation (nan), not 0 %
    torque = np.where(np.isfinite(rep.torque_limit), rep.torque_utilisation, np.nan)
    speed = np.where(np.isfinite(rep.speed_limit), rep.speed_utilisation, np.nan)
    worst = (-1.0, "")
    for j, name in enumerate(ctx.names):
        for kind, u in (("torque", torque[j]), ("speed", speed[j]), ("rms", rms[j])):
            out[f"{task.name}.{kind}_util_{name}"] = float(u)
            if np.isfinite(u) and u > worst[0]:
                worst = (float(u), f"{kind} {name}")
    label = f"{worst[1]} {100 * worst[0]:.1f} %" if worst[1] else ""
    out[f"{task.name}.limiting"] = label
    return worst[0] <= 1 + UTIL_TOL, label, worst[0]


def evaluate_design(ctx: Context, index: int, inputs: dict) -> dict:
    """The outputs of design `index` (inputs: DesignSpace(study)[index]) as a dict of
    output_columns(study); every failure becomes the row's status and reason."""
    t_start = time.perf_counter()
    st = ctx.study
    out: dict = {"status": "ok", "feasible": True, "reason": "", "limiting": "", "cycle_time": math.nan}
    try:
        p = ctx.params(inputs)
        spec, rated = ctx.spec(p, inputs, index)
    except ScaraSymError as e:  # the robot file's rules (RobotFileError), a payload with_payload refuses
        out.update(status="invalid", feasible=False, reason=_one_line(e))
        out["seconds"] = time.perf_counter() - t_start
        return out
    view = DesignRobot(spec.name, spec.n, spec.joint_types, spec)
    peak = np.full(spec.n, -math.inf)
    rms_peak = np.full(spec.n, -math.inf)
    worst = (-1.0, "")
    robot = None
    for task in st.tasks:
        col = task.name
        try:
            if task.type == "workspace":
                cov = ctx.coverage_of(task, p)
                out[f"{col}.coverage"] = cov
                ok = cov >= task.get("required") - 1e-12
                reason = "" if ok else (f"reaches {100 * cov:.1f} % of the work area, {100 * task.get('required'):g} % "
                                        f"required")
            else:
                hold = None
                if task.type == "trajectory":
                    t, q, qd, qdd, f = ctx.trajectory_of(task, p)
                    tau = np.asarray(f(q.T, qd.T, qdd.T, p)).T
                else:
                    cp = ctx.cycle_problem(task, p) if ctx.reuse_cycles else None
                    if cp is not None:
                        cyc = cp.solve(p, limits=_limits(spec))
                        idp = ctx.robot.parametric_functions["inverse_dynamics"]

                        def hold_torque(Q):
                            return np.asarray(idp.map(len(Q))(Q.T, 0 * Q.T, 0 * Q.T, p)).T
                    else:
                        from ..optimize import pick_and_place_cycle

                        if robot is None:
                            robot = ctx.robot.with_params(params=p, label=f"design {index}")
                        kw = {"direction": task.get("direction")} if task.get("direction") is not None else {}
                        cyc = pick_and_place_cycle(robot, place=task.get("place"), yaw=task.get("yaw"),
                                                   up=task.get("up"), across=task.get("across"), N=task.get("N"),
                                                   limits=_limits(spec), verbose=False, max_iter=task.get("max_iter"),
                                                   raise_on_failure=False, **kw)

                        def hold_torque(Q, robot=robot):
                            return robot.inverse_dynamics(Q, np.zeros_like(Q), np.zeros_like(Q))
                    if not cyc.success:
                        raise _NoCycle("IPOPT found no cycle: " + "; ".join(
                            f"{half} {h.status} after {h.iterations} iterations"
                            for half, h in (("A -> B", cyc.outbound), ("B -> A", cyc.back)) if not h.success))
                    out[f"{col}.cycle_time"] = cyc.cycle_time
                    out["cycle_time"] = (cyc.cycle_time if math.isnan(out["cycle_time"])
                                         else max(out["cycle_time"], cyc.cycle_time))
                    t, q, qd, qdd, tau = cyc.t, cyc.q, cyc.qd, cyc.qdd, cyc.tau
                    dwell = task.get("dwell")
                    if dwell > 0:  # at rest at A and at B for `dwell` each, holding the static torque
                        Q = np.array([cyc.q_points["A"], cyc.q_points["B"]])
                        hold = (np.asarray(hold_torque(Q)), dwell)
                ok, label, used = _sized(ctx, view, rated, t, q, qd, qdd, tau, out, task, hold)
                reason = "" if ok else f"over a limit: {label}"
                for j, name in enumerate(ctx.names):
                    u = np.nanmax([out[f"{col}.torque_util_{name}"], out[f"{col}.speed_util_{name}"], -math.inf])
                    peak[j] = max(peak[j], u)
                    r = out[f"{col}.rms_util_{name}"]
                    if np.isfinite(r):
                        rms_peak[j] = max(rms_peak[j], r)
                if used > worst[0]:
                    worst = (used, f"{col}: {label}")
        except (ScaraSymError, _NoCycle) as e:
            ok, reason = False, _one_line(e)
        except Exception as e:  # noqa: BLE001 - a design never stops the study: its row says what happened
            ok, reason = False, _one_line(f"{type(e).__name__}: {e}")
            out["status"] = "failed"
        out[f"{col}.feasible"] = bool(ok)
        if not ok:
            out["feasible"] = False
            if out["status"] == "ok":
                out["status"] = "infeasible"
            out["reason"] = out["reason"] or f"{col}: {reason}"
    for j, name in enumerate(ctx.names):
        out[f"peak_util_{name}"] = float(peak[j]) if np.isfinite(peak[j]) else math.nan
        out[f"rms_util_{name}"] = float(rms_peak[j]) if np.isfinite(rms_peak[j]) else math.nan
    out["limiting"] = worst[1]
    out["seconds"] = time.perf_counter() - t_start
    return out


def evaluate_chunk(study, start: int, end: int, evaluate=None) -> list:
    """Rows of designs start..end-1 (this process's Context, built on first use): each row the
    design's `index`, its `design` id, its inputs and its outputs. `evaluate(ctx, index, inputs) ->
    outputs` replaces evaluate_design (it must be importable where the chunk runs)."""
    from .designs import design_id

    ctx = context(study)
    ctx.new_chunk()
    if ctx.reuse_cycles and not ctx.moves_geometry:  # built on the first chunk, outside the designs' own time
        for task in study.tasks:
            if task.type == "cycle":
                ctx.cycle_problem(task)
    fn = evaluate or evaluate_design
    blank = {"float": math.nan, "str": "", "bool": False}
    defaults = {name: blank[kind] for name, kind in output_columns(study)}
    rows = []
    for i in range(start, end):
        inputs = ctx.space[i]
        rows.append({"index": i, "design": design_id(inputs), **inputs, **defaults, **fn(ctx, i, inputs)})
    return rows


def design_spec(study, index: int):
    """Design `index`'s RobotSpec (its parameters, catalogue motors and gears) and its rated torques
    (n,) (inf: not given); RobotFileError when it breaks a rule."""
    ctx = context(study)
    inputs = ctx.space[index]
    return ctx.spec(ctx.params(inputs), inputs, index)
