"""The pick-and-place cycle built once and solved for many robots of the same geometry: the two
minimum-time NLPs of pick_and_place_cycle with the robot's parameter vector p as a CasADi
parameter (robot.parametric_functions), so a new set of masses, inertias, motors and gears is one
IPOPT solve per half, warm-started from the previous solution, with no new transcription, no
new Robot and no new solver.

    problem = CycleProblem(robot, N=(4, 10, 4), limits=lim, max_iter=150)
    cyc = problem.solve(p, limits=lim_p)     # a PickAndPlaceCycle, as pick_and_place_cycle gives it

What is fixed at the build, from the robot and limits given there: the points and their joint
vectors (the geometry and the stroke: a robot of other link lengths needs its own problem), the
variables' scales and the phases' warm-start durations (they shape IPOPT's path, not the optimum),
and the effort regularisation's weights (1 / the build's torque limits). What each solve takes:
p, and the torque and speed limits (bounds of the NLP). The optimum is the fresh solve's: the
same NLP up to the scaling (tests/test_study_cycle.py checks the cycle time against
pick_and_place_cycle for three designs). A robot with Coulomb friction has the smoothing width
fixed at the build too (its formula reads the masses and the motors): the problem refuses it;
build one per design (pick_and_place_cycle) for such robots.
"""
from __future__ import annotations

import dataclasses
import time

import casadi as ca
import numpy as np

from .. import geometry_params, plant
from ..errors import InputError
from .checks import check_rest
from .cycle import TUTORIAL_PLACE, PickAndPlaceCycle, cycle_phases, cycle_points, moving_joints
from .optimal import finish
from .problem import Limits, Problem, check_bounded
from .transcription import SUCCESS, solver_options, transcribe

__all__ = ["CycleProblem"]


def _reduced(robot, varying):
    """The dynamics in the entries `varying` of the parameter vector, the others folded in, with
    their purely parametric subexpressions taken out (casadi.extract_parametric): (fd (q, qd, tau,
    c) -> qdd, idf (q, qd, qdd, c) -> tau, c_of (v) -> c), v = p[varying]. Computing c once per
    design leaves the NLP about the folded Functions' work per evaluation."""
    pf = robot.parametric_functions
    n = robot.n
    q, qd, a = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("a", n)
    v = ca.SX.sym("v", len(varying))
    entries = [ca.SX(float(x)) for x in robot.params]
    for k, i in enumerate(varying):
        entries[i] = v[k]
    p = ca.vertcat(*entries)
    ret, symbols, parametric = ca.extract_parametric(
        [pf["forward_dynamics"](q, qd, a, p), pf["inverse_dynamics"](q, qd, a, p)], v)
    c = ca.vertcat(v, *symbols)
    fd = ca.Function("forward_dynamics_c", [q, qd, a, c], [ret[0]], ["q", "qd", "tau", "c"], ["qdd"])
    idf = ca.Function("inverse_dynamics_c", [q, qd, a, c], [ret[1]], ["q", "qd", "qdd", "c"], ["tau"])
    return fd, idf, ca.Function("constants", [v], [ca.vertcat(v, *parametric)])


def _geometry(robot, varying) -> list:
    """The names of the entries `varying` that move the tool (the parametric fk depends on them)
    or set a joint's stroke (qmin_i, qmax_i): what a problem built once cannot follow."""
    fk = robot.parametric_functions["fk"]
    q, p = ca.SX.sym("q", robot.n), ca.SX.sym("p", len(robot.params))
    T = fk(q, p)
    names = list(robot.param_names)
    limits = {name for name in geometry_params.names(robot.spec.convention, robot.spec.joints)
              if geometry_params.kind(name) in geometry_params.LIMIT_KINDS}
    return [names[i] for i in varying if names[i] in limits or ca.depends_on(T, p[int(i)])]


def _folded(f, p, name: str) -> ca.Function:
    """f (a, b, c, p) -> out with p fixed to the numbers p: (a, b, c) -> out (an MX wrapper)."""
    args = [ca.MX.sym(f.name_in(i), f.size_in(i)) for i in range(3)]
    return ca.Function(name, args, [f(*args, ca.DM(p))], [f.name_in(i) for i in range(3)], [f.name_out(0)])


class _Half:
    """One half's NLP, transcribed and handed to IPOPT once; x: the last solution (the next warm start)."""

    def __init__(self, problem: Problem, p0, opts: dict):
        t0 = time.perf_counter()
        b, W, f, unpack = transcribe(problem, p_value=p0)
        self.b, self.unpack, self.problem = b, unpack, problem
        self.solver = ca.nlpsol("cycle_half", "ipopt", {"x": W, "p": problem.p, "f": f, "g": ca.vertcat(*b.g)}, opts)
        self.w0 = np.concatenate(b.w0)
        self.x = None
        self.lbg = np.concatenate(b.lbg) if b.lbg else np.zeros(0)
        self.ubg = np.concatenate(b.ubg) if b.ubg else np.zeros(0)
        # where the speed and torque variables sit in W, and their scales (the bounds a solve changes)
        self.slices, off = {}, 0
        for sym, lb, ub in zip(b.w, b.lbw, b.ubw):
            self.slices[sym.name()] = (slice(off, off + lb.shape[0]), lb.copy(), ub.copy())
            off += lb.shape[0]
        self.K = sum(ph.N for ph in problem.phases)
        scales = {sym.name(): sc for sym, sc in zip(b.w, b.wscale)}
        n = problem.robot.n
        self.tau_scale, self.qd_scale = scales["tau"][:n], scales["qd"][:n]
        self.build = time.perf_counter() - t0

    def bounds(self, lim: Limits):
        """lbx, ubx for the limits lim: the build's, with the torque and speed bounds of lim."""
        lbx = np.concatenate([lb for _, lb, _ in self.slices.values()])
        ubx = np.concatenate([ub for _, _, ub in self.slices.values()])
        K = self.K
        sl = self.slices["tau"][0]
        lbx[sl], ubx[sl] = np.tile(-lim.torque / self.tau_scale, K), np.tile(lim.torque / self.tau_scale, K)
        sl = self.slices["qd"][0]
        v = np.tile(lim.speed / self.qd_scale, (K + 1, 1))
        v[0] = v[K] = 0.0
        lbx[sl], ubx[sl] = -v.ravel(), v.ravel()
        return lbx, ubx

    def weights(self, lim: Limits) -> np.ndarray:
        """The normalised effort's weights of a fresh transcription under lim: 1 / tau_scale^2 (the
        torque limit where finite, else the build's scale)."""
        return 1.0 / np.where(np.isfinite(lim.torque), lim.torque, self.tau_scale) ** 2

    def solve(self, c, lim: Limits, warm: bool) -> dict:
        p = np.concatenate([c, self.weights(lim)])
        lbx, ubx = self.bounds(lim)
        x0 = self.x if (warm and self.x is not None) else self.w0
        t1 = time.perf_counter()
        sol = self.solver(x0=np.clip(x0, lbx, ubx), lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg, p=p)
        solve_time = time.perf_counter() - t1
        st = self.solver.stats()
        x = np.array(sol["x"]).reshape(-1)
        success = st.get("return_status") in SUCCESS
        if success:
            self.x = x
        return dict(b=self.b, x=x, out=[np.array(o) for o in self.unpack(x, p)], g=np.array(sol["g"]).reshape(-1),
                    stats=st, build=0.0, solve=solve_time, status=st.get("return_status", "?"),
                    iterations=int(st.get("iter_count", -1)), success=success)


class CycleProblem:
    """pick_and_place_cycle's two NLPs for `robot`'s geometry, built once; solve(p, limits) per design.

    The arguments are pick_and_place_cycle's (path "free", method "shooting"); `limits` (or the
    robot's own) set the scales. warm: start each solve from the previous successful solution of
    the same half (else from the build's warm start). build_time [s]: what the build cost."""

    def __init__(self, robot, place=TUTORIAL_PLACE, yaw: float = 0.0, up: float = 0.025, across: float = 0.305,
                 direction=None, overshoot: float = 0.0, N=(10, 30, 10), limits=None, q_ref=None,
                 regularization: float = 1e-4, resim_tol: float = 1e-3, max_iter: int = 3000, tol: float = 1e-8,
                 ipopt_options=None, warm: bool = True, varying=None):
        fname = "CycleProblem"
        t0 = time.perf_counter()
        if plant.has_coulomb(robot):
            raise InputError(f"{fname}: {robot.name} has Coulomb friction, whose smoothing width depends on the design; "
                             f"solve such robots with pick_and_place_cycle")
        self.robot = robot
        self.p0 = np.array(robot.params, dtype=float)
        m = self.p0.shape[0]
        self.varying = np.arange(m) if varying is None else np.unique(np.asarray(varying, dtype=int))
        if self.varying.size == 0 or self.varying.min() < 0 or self.varying.max() >= m:
            raise InputError(f"{fname}: varying must index the parameter vector (0..{m - 1}), got {varying!r}")
        shape = _geometry(robot, self.varying)
        if shape:
            raise InputError(f"{fname}: {', '.join(shape)} set the geometry or the stroke (the cycle's points and joint "
                             f"vectors are the build's): build one problem per geometry")
        self.fd_c, self.idf_c, self.c_of = _reduced(robot, list(self.varying))
        idf = robot.functions["inverse_dynamics"]
        self.place, self.d, self.pts, self.qp, self.lim, self.N = cycle_points(
            robot, place, yaw, up, across, direction, overshoot, N, limits, q_ref, "shooting", None, None, idf, fname)
        self.plans = cycle_phases(robot, self.pts, self.qp, self.lim, self.N, up, overshoot, idf, fname)
        self.yaw, self.up, self.across, self.overshoot = float(yaw), float(up), float(across), float(overshoot)
        self.resim_tol, self.max_iter, self.warm = resim_tol, max_iter, warm
        c0 = self.constants(self.p0)
        C = ca.MX.sym("c", c0.shape[0] + robot.n)
        opts = solver_options(False, max_iter, tol, {"expand": True, **(ipopt_options or {})})
        self.halves = [_Half(Problem(robot, self.lim, phases, "time", "shooting", self.fd_c, self.idf_c, None,
                                     regularization, [], 1, C), np.concatenate([c0, np.ones(robot.n)]), opts)
                       for _src, _dst, phases in self.plans]
        self.build_time = time.perf_counter() - t0

    def constants(self, p) -> np.ndarray:
        """The NLP's parameter vector c for the robot's parameter vector p."""
        return np.array(self.c_of(p[self.varying])).reshape(-1)

    def solve(self, p=None, limits=None) -> PickAndPlaceCycle:
        """The cycle of the robot with parameter vector p (default the build's) under `limits` (a
        Limits or a mapping as pick_and_place_cycle takes; default the build robot's): a
        PickAndPlaceCycle; `success` False when IPOPT did not converge (never raised)."""
        fname = "CycleProblem.solve"
        p = self.p0 if p is None else np.asarray(p, dtype=float).reshape(-1)
        if p.shape != self.p0.shape or not np.all(np.isfinite(p)):
            raise InputError(f"{fname}: p must be {self.p0.shape[0]} finite numbers (robot.param_names), got shape "
                             f"{p.shape}")
        fixed = np.setdiff1d(np.arange(p.shape[0]), self.varying)
        if not np.array_equal(p[fixed], self.p0[fixed]):
            k = fixed[np.flatnonzero(p[fixed] != self.p0[fixed])[0]]
            raise InputError(f"{fname}: {self.robot.param_names[k]} = {p[k]!r} differs from the build's {self.p0[k]!r}, "
                             f"and is not among the entries the problem was built to vary")
        tc = [k for k, name in enumerate(self.robot.param_names) if name.startswith("Tc_") and p[k] != 0]
        if tc:
            raise InputError(f"{fname}: {self.robot.param_names[tc[0]]} = {p[tc[0]]!r}: Coulomb friction's smoothing "
                             f"width depends on the design; solve such robots with pick_and_place_cycle")
        lim = Limits.of(self.robot, limits, fname)
        if not np.array_equal(lim.position, self.lim.position):
            raise InputError(f"{fname}: the position limits differ from the build's (the points' joint vectors "
                             f"depend on them): build a CycleProblem for them")
        c = self.constants(p)
        fd, idf = _folded(self.fd_c, c, "forward_dynamics"), _folded(self.idf_c, c, "inverse_dynamics")
        for name in ("A", "B"):
            check_rest(self.robot, lim, self.qp[name], f"the {'pick' if name == 'A' else 'place'} point {name}", idf,
                       fname)
        check_bounded(self.robot, lim, moving_joints(self.qp), fname)
        halves = []
        for half in self.halves:
            r = half.solve(c, lim, self.warm)
            problem = dataclasses.replace(half.problem, fd=fd, idf=idf, limits=lim, p=None)
            res = finish(problem, r, self.resim_tol, [], None, sum(self.N))
            res.coulomb_eps = None
            halves.append(res)
        legs = np.array([ph[2] - ph[1] for h in halves for ph in h.phases])
        return PickAndPlaceCycle(cycle_time=float(sum(h.duration for h in halves)), outbound=halves[0],
                                 back=halves[1], leg_times=legs, points=self.pts, q_points=self.qp, place=self.place,
                                 direction=tuple(self.d), up=self.up, across=self.across, yaw=self.yaw,
                                 overshoot=self.overshoot)

    def forget(self) -> None:
        """Start the next solve of each half from the build's warm start again."""
        for half in self.halves:
            half.x = None

    def __repr__(self):
        return (f"<CycleProblem {self.robot.name} about {self.place}, N = {self.N}, built in "
                f"{self.build_time:.2f} s>")
