"""The Robot users import: the generated CasADi Functions behind numpy methods.

    robot = scara_sym.load()                 # the tutorial's SCARA, from generated/
    robot.inverse_dynamics(q, qd, qdd)       # (n,) or a batch (N, n)

Every method takes one configuration (shape (n,)) or a batch (leading axis N) and returns
float64 numpy arrays (docs/conventions.md). The CasADi Functions stay reachable: `robot.functions`
(parameters folded in) and `robot.parametric_functions` (the parameter vector p as last input).
A Robot is immutable; `with_params`, `without_motors` give new ones.
"""
from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import sys
import types
from pathlib import Path

import numpy as np

from ._calls import FastFunction
from .compiled import select_backend
from .derive import quantities  # the table of quantities (plain Python, no sympy)
from . import geometry_params
from .function_cache import cached_functions, cached_module_code
from .errors import GeneratedCodeError, InputError, RobotFileError, ScaraSymError
from .spec import LINK_PARAMS, PARAM_RULES, RobotSpec, inertia_problem, parse_robot

DEFAULT_ROBOT = "scara_tutorial"


def _generated_root() -> Path:
    import scara_sym.generated as g

    return Path(g.__file__).resolve().parent


def default_robot_file() -> Path:
    """The tutorial's SCARA robot file shipped with the package."""
    return Path(__file__).resolve().parent / "robots" / f"{DEFAULT_ROBOT}.toml"


def _import_module(path: Path, sha: str) -> types.ModuleType:
    name = f"scara_sym._generated_{path.stem}_{sha[:12]}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise GeneratedCodeError(f"{path}: cannot import the generated module")
    mod = importlib.util.module_from_spec(spec)
    exec(cached_module_code(path, path.read_bytes()), mod.__dict__)  # compiled once (scara_sym.function_cache)
    sys.modules[name] = mod
    return mod


def read_generated(folder: str | Path) -> tuple[RobotSpec, types.ModuleType, dict]:
    """Check and open a folder written by `scara-sym derive`: (spec, module, manifest).

    Refuses a folder whose robot.toml, module or manifest are missing or disagree (hashes).
    """
    folder = Path(folder)
    mpath = folder / "manifest.json"
    if not mpath.is_file():
        raise GeneratedCodeError(f"{folder}: not a generated folder (no manifest.json); create one with "
                                 f"`scara-sym derive ROBOT.toml -o {folder}`")
    try:
        manifest = json.loads(mpath.read_text())
    except (OSError, ValueError) as e:
        raise GeneratedCodeError(f"{mpath}: unreadable manifest ({e})") from None
    rpath = folder / manifest.get("robot_file", "robot.toml")
    if not rpath.is_file():
        raise GeneratedCodeError(f"{folder}: the robot file {rpath.name} named by the manifest is missing")
    raw = rpath.read_bytes()
    sha = hashlib.sha256(raw).hexdigest()
    if sha != manifest.get("robot_sha256"):
        raise GeneratedCodeError(f"{folder}: {rpath.name} (sha256 {sha[:12]}...) does not match the manifest "
                                 f"(sha256 {str(manifest.get('robot_sha256'))[:12]}...): the robot file changed after "
                                 f"generation; re-derive with `{manifest.get('regenerate', 'scara-sym derive')}`")
    spec = parse_robot(raw, source=str(rpath))
    modpath = folder / f"{spec.name}.py"
    if not modpath.is_file():
        raise GeneratedCodeError(f"{folder}: the generated module {modpath.name} is missing")
    expected = manifest.get("files", {}).get(modpath.name)
    got = hashlib.sha256(modpath.read_bytes()).hexdigest()
    if expected != got:
        raise GeneratedCodeError(f"{modpath}: its sha256 {got[:12]}... differs from the manifest's "
                                 f"{str(expected)[:12]}...: generated files must not be edited; re-derive")
    mod = _import_module(modpath, got)
    if getattr(mod, "ROBOT_SHA256", None) != sha:
        raise GeneratedCodeError(f"{modpath}: built from another robot file than {rpath.name}; re-derive")
    return spec, mod, manifest


#: robot-file words for parameter kinds, for the "did you mean" of with_params
_FILE_WORDS = {"mass": "m", "gear": "G", "lower": "qmin", "upper": "qmax"}

#: the Functions a Robot method of the same name wraps (quantities.methods())
_METHODS = tuple(q.name for q in quantities.methods())


def _method_shapes(name: str, n: int, n_base: int | None = None) -> list[tuple[int, ...]]:
    """The numpy shape of each output of a method for one configuration, from its row's shape rules
    (quantities.Quantity.output_shapes): for every n, so a 1x1 CasADi result of a one-joint robot is
    still M (1, 1), J (6, 1), tau (1,); energies are floats. n_base: the count of base parameters."""
    return quantities.quantity(name).output_shapes(n, n_base)


class Robot:
    """A robot's closed-form kinematics and dynamics as fast numpy methods.

    Attributes: name, n, joint_types ("RRPR"), qlim (n, 2), spec (the validated RobotSpec),
    params (the parameter vector p), param_names, functions / parametric_functions
    (name -> casadi.Function), folder (the generated folder it came from), manifest.
    """

    def __init__(self, spec: RobotSpec, module: types.ModuleType, manifest: dict | None = None,
                 folder: Path | None = None, params=None, label: str = "", backend: str | None = None):
        self.spec = spec
        self.module = module
        self.manifest = manifest or {}
        self.folder = folder
        self.name = spec.name
        self.n = spec.n
        self.joint_types = spec.joint_types
        self.qlim = np.array([j.qlim for j in spec.joints], dtype=float)
        self.qlim.setflags(write=False)  # the limits come from the robot file: change them there
        self.param_names = tuple(module.PARAM_NAMES)
        p = np.array(module.PARAMS if params is None else params, dtype=float)
        if p.shape != (len(self.param_names),) or not np.all(np.isfinite(p)):
            raise InputError(f"{spec.name}: the parameter vector must be {len(self.param_names)} finite numbers "
                             f"({', '.join(self.param_names[:4])}, ...), got shape {p.shape}")
        self.params = p
        self.params.setflags(write=False)
        self.label = label
        self.functions = cached_functions(module, p)  # serialized in the user cache (scara_sym.function_cache)
        self._parametric = None
        self._ik_solver = None  # the closed-form IK, built on first use
        # backend: "auto" | "compiled" | "interpreted" (None: $SCARA_SYM_BACKEND, else "auto"); see compiled.py
        self._backend = backend if hasattr(backend, "description") else select_backend(backend)
        n_base = len(module.BASE_PARAMETERS["names"]) if hasattr(module, "BASE_PARAMETERS") else None
        self._fast = {name: FastFunction(self.functions[name], self._backend, shapes=_method_shapes(name, self.n, n_base))
                      for name in _METHODS if name in self.functions}
        self._base_parameters = None

    def __repr__(self):
        extra = f", {self.label}" if self.label else ""
        return f"<Robot {self.name!r}: {self.n} joint{'s' if self.n != 1 else ''} {self.joint_types}, {self.spec.convention_text}{extra}>"

    @property
    def backend(self) -> str:
        """What evaluates the methods: "compiled (gcc ..., cache ...)" or "interpreted (casadi SX VM...)"."""
        return self._backend.description

    @property
    def calls(self):
        """name -> the call object behind each method (scara_sym._calls.FastFunction: `engine`,
        `native`, `call`, `engine_object`), read-only; for inspection and diagnostics."""
        return types.MappingProxyType(self._fast)

    @property
    def parametric_functions(self) -> dict:
        """name -> casadi.Function taking the parameter vector p as its last input."""
        if self._parametric is None:
            self._parametric = self.module.parametric_functions()
        return self._parametric

    # -- variants ---------------------------------------------------------------------------------
    def with_params(self, params=None, label: str = "custom parameters", **changes: float) -> "Robot":
        """The same robot with another parameter vector, or with named entries changed
        (e.g. `m_4=0.8`, or the geometry: `a_2=0.3`, `qmax_3=0.25`); no new derivation. The values must
        obey the robot file's rules (mass > 0, inertia physical, G != 0, Jm, B >= 0, Tc signs, a length
        non-zero with the file's sign, qmin < qmax, magnitudes: RobotSpec.with_params), else
        RobotFileError naming the parameter; a bad shape or name, or a length that is zero in the robot
        file (structure), raises InputError."""
        import difflib

        size = len(self.param_names)
        try:
            p = np.array(self.params if params is None else params, dtype=float)
        except (TypeError, ValueError) as e:
            raise InputError(f"with_params: the parameter vector must be {size} numbers ({', '.join(self.param_names[:3])}, "
                             f"...): {e}") from None
        if p.shape != (size,):
            raise InputError(f"with_params: the parameter vector must be {size} numbers ({', '.join(self.param_names[:3])}, "
                             f"...), got shape {p.shape}")
        p = p.copy()
        for key, value in changes.items():
            if key not in self.param_names:
                structure = geometry_params.zero_length_hint(self.spec.convention, self.spec.joints, key)
                if structure:
                    raise InputError(f"{self.name}: {structure}")
                kind, _, idx = key.rpartition("_")  # a robot file's word for a parameter: mass_4 -> m_4
                close = ([f"{_FILE_WORDS[kind]}_{idx}"] if _FILE_WORDS.get(kind) and f"{_FILE_WORDS[kind]}_{idx}"
                         in self.param_names else difflib.get_close_matches(key, self.param_names, n=1))
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise InputError(f"{self.name}: no parameter {key!r}{hint}; the names are {', '.join(self.param_names)}")
            try:
                p[self.param_names.index(key)] = float(value)
            except (TypeError, ValueError):
                raise InputError(f"with_params: {key} = {value!r} is not a number") from None
        return Robot(self.spec.with_params(p, context="with_params"), self.module, self.manifest, self.folder, params=p,
                     label=label, backend=self._backend)

    def with_payload(self, mass: float, com=(0.0, 0.0, 0.0), inertia=(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)) -> "Robot":
        """The robot carrying a rigid payload at the tool, merged into the last link (no new derivation).

        mass [kg]; com: its centre of mass in the tool frame [m]; inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]
        about that centre of mass, tool-frame axes [kg m^2] (zero: a point mass). The last link's mass,
        centre of mass and inertia become those of the union (parallel-axis theorem:
        I_c = sum_i R_i I_i R_i^T + m_i (|d_i|^2 E - d_i d_i^T), d_i = c_i - c).
        The payload and the merged link obey the robot file's rules (RobotFileError otherwise): the
        payload's inertia positive semi-definite with principal moments obeying the triangle
        inequality, magnitudes within the reader's bounds.
        """
        try:
            mp = float(mass)
            cp = np.asarray(com, dtype=float)
            Ip6 = np.asarray(inertia, dtype=float)
        except (TypeError, ValueError):
            mp, cp, Ip6 = np.nan, np.zeros(0), np.zeros(0)
        if not (np.isfinite(mp) and mp > 0) or cp.shape != (3,) or Ip6.shape != (6,) or not np.all(np.isfinite([*cp, *Ip6])):
            raise InputError(f"with_payload: mass must be > 0 kg, com 3 numbers and inertia 6 numbers "
                             f"[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]; got mass={mass!r}, com={com!r}, inertia={inertia!r}")
        # the payload by the reader's rules: each value's bound, then the tensor (zero allowed: a point mass)
        checks = [("mass", "m", mp), *((f"com[{k}]", r, cp[k]) for k, r in enumerate(("rx", "ry", "rz"))),
                  *((f"inertia[{k}]", r, Ip6[k]) for k, r in enumerate(("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")))]
        for field, rule, v in checks:
            problem = PARAM_RULES[rule][1](float(v))
            if problem:
                raise RobotFileError(f"with_payload: the payload's {field} = {float(v):.10g} {problem}")
        problem = inertia_problem(Ip6, point_mass_ok=True)
        if problem:
            raise RobotFileError(f"with_payload: the payload's inertia {Ip6.tolist()} {problem}")
        k = len(LINK_PARAMS)
        i0 = (self.n - 1) * k
        P = dict(zip(LINK_PARAMS, self.params[i0:i0 + k]))

        def tensor(v):
            xx, yy, zz, xy, yz, xz = v
            return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])

        tool = np.array(self.spec.tool)
        R, t = tool[:3, :3], tool[:3, 3]
        m1, c1, I1 = P["m"], np.array([P["rx"], P["ry"], P["rz"]]), tensor([P[x] for x in ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")])
        m2, c2, I2 = mp, R @ cp + t, R @ tensor(Ip6) @ R.T
        m = m1 + m2
        c = (m1 * c1 + m2 * c2) / m
        I = np.zeros((3, 3))
        for mi, ci, Ii in ((m1, c1, I1), (m2, c2, I2)):
            d = ci - c
            I += Ii + mi * (d @ d * np.eye(3) - np.outer(d, d))
        changes = {"m": m, "rx": c[0], "ry": c[1], "rz": c[2], "Ixx": I[0, 0], "Iyy": I[1, 1], "Izz": I[2, 2],
                   "Ixy": I[0, 1], "Iyz": I[1, 2], "Ixz": I[0, 2]}
        p = self.params.copy()
        for name, v in changes.items():
            p[i0 + LINK_PARAMS.index(name)] = v
        spec = self.spec.with_params(p, context=f"with_payload ({mp:g} kg merged into link {self.n})")
        return Robot(spec, self.module, self.manifest, self.folder, params=p, label=f"payload {mp:g} kg",
                     backend=self._backend)

    def without_motors(self) -> "Robot":
        """Rigid-body only: rotor inertia G^2 Jm, viscous B and Coulomb Tc off (for tools that lack them)."""
        p = self.params.copy()
        k = len(LINK_PARAMS)
        for i in range(self.n):
            for name in ("Jm", "B", "Tc_pos", "Tc_neg"):
                p[i * k + LINK_PARAMS.index(name)] = 0.0
        return Robot(self.spec.without_motors(), self.module, self.manifest, self.folder, params=p, backend=self._backend,
                     label="motor terms off")

    # -- kinematics -------------------------------------------------------------------------------
    def fk(self, q) -> np.ndarray:
        """Tool pose T(q) = base T_01 ... T_{n-1,n} tool: (4, 4), or (N, 4, 4) for a batch."""
        return self._fast["fk"].call(q)

    def link_frames(self, q) -> np.ndarray:
        """World pose of every link frame 0..n, T_i(q) = base T_01 ... T_{i-1,i}: (n+1, 4, 4), or (N, n+1, 4, 4)."""
        out = self._fast["link_frames"].call(q)
        return np.stack(out, axis=-3)

    def jacobian(self, q) -> np.ndarray:
        """Geometric Jacobian of the tool point, world frame, [v; omega] = J(q) qd: (6, n) or (N, 6, n)."""
        return self._fast["jacobian"].call(q)

    # -- dynamics ---------------------------------------------------------------------------------
    def mass_matrix(self, q) -> np.ndarray:
        """Joint-space inertia M(q) = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i + diag(G^2 Jm), rotor inertia
        included: (n, n) or (N, n, n) [kg m^2, kg]."""
        return self._fast["mass_matrix"].call(q)

    def coriolis(self, q, qd) -> np.ndarray:
        """Coriolis/centrifugal matrix from the Christoffel symbols of M, C(q, qd)_kj = sum_i Gamma_kij qd_i:
        (n, n) or (N, n, n)."""
        return self._fast["coriolis"].call(q, qd)

    def gravity_torque(self, q) -> np.ndarray:
        """G(q) = dV/dq: (n,) or (N, n) [N m, N]."""
        return self._fast["gravity_torque"].call(q)

    def friction_torque(self, qd) -> np.ndarray:
        """F(qd) = B G^2 qd + |G| Tc(sign qd): the torque the motor adds to overcome friction."""
        return self._fast["friction_torque"].call(qd)

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """tau = M(q) qdd + C(q, qd) qd + G(q) + F(qd): (n,) or (N, n)."""
        return self._fast["inverse_dynamics"].call(q, qd, qdd)

    def forward_dynamics(self, q, qd, tau) -> np.ndarray:
        """qdd = M^-1 (tau - C qd - G - F), through an LDL^T factorisation of M: (n,) or (N, n)."""
        return self._fast["forward_dynamics"].call(q, qd, tau)

    def kinetic_energy(self, q, qd):
        """KE = qd^T M qd / 2, rotors included [J]: a float, or (N,)."""
        return self._fast["kinetic_energy"].call(q, qd)

    def potential_energy(self, q):
        """PE = -sum_i m_i g . p_ci, zero at the world origin [J]: a float, or (N,)."""
        return self._fast["potential_energy"].call(q)

    # -- identification ---------------------------------------------------------------------------
    def regressor(self, q, qd, qdd) -> np.ndarray:
        """tau = Y(q, qd, qdd) pi, pi the 14 n standard parameters (scara_sym.parameters, robot.standard_parameters()):
        (n, 14 n) or (N, n, 14 n). Y depends on the geometry and gravity only."""
        return self._fast["regressor"].call(q, qd, qdd)

    def base_regressor(self, q, qd, qdd) -> np.ndarray:
        """tau = Y_b(q, qd, qdd) pi_b, pi_b = matrix pi: the columns of the base parameters (robot.base_parameters):
        (n, b) or (N, n, b). ScaraSymError when this variant's gravity breaks what the base parameters hold for."""
        self.base_parameters  # noqa: B018  (checks the gravity pattern)
        return self._fast["base_regressor"].call(q, qd, qdd)

    def standard_parameters(self) -> np.ndarray:
        """pi of this robot (14 n,): scara_sym.parameters.standard_parameters of its spec (variants included)."""
        from .parameters import standard_parameters

        return standard_parameters(self.spec)

    @property
    def base_parameters(self):
        """The base parameters (scara_sym.parameters.BaseParameters, from the generated module's BASE_PARAMETERS):
        names, expressions, latex, matrix (b, 14 n) with pi_b = matrix @ pi, standard_names, identifiable.
        ScaraSymError when this variant's gravity has other zero components than the robot file's (or
        another value, where a regrouping coefficient depends on gravity)."""
        if self._base_parameters is None:
            from .parameters import BaseParameters, standard_names

            data = getattr(self.module, "BASE_PARAMETERS", None)
            if data is None:
                raise GeneratedCodeError(f"{self.name}: the generated module has no BASE_PARAMETERS; re-derive")
            gravity = tuple(float(g) for g in self.spec.gravity)
            pattern = tuple(g != 0.0 for g in gravity)
            if pattern != tuple(data["gravity_pattern"]):
                raise ScaraSymError(f"{self.name}: the base parameters were derived for gravity whose non-zero components "
                                    f"(x, y, z) are {data['gravity_pattern']}; this robot's gravity {list(gravity)} has "
                                    f"others: re-derive a robot file with this gravity")
            derived = dict(zip(self.module.PARAM_NAMES, self.module.PARAMS))
            now = dict(zip(self.param_names, self.params))
            lengths = [nm for nm, _, _, _ in geometry_params.length_entries(self.spec.convention, self.spec.joints)]
            follows = data["exact"]  # the matrix is a function of the lengths and gravity in p
            moved = [nm for nm in ([*lengths, "gx", "gy", "gz"] if not follows else []) if now[nm] != derived[nm]
                     and (nm in lengths or data["gravity_dependent"])]
            if moved:
                raise ScaraSymError(f"{self.name}: the base parameters' coefficients were found in floating point at the "
                                    f"robot file's geometry and gravity; this robot's {', '.join(f'{nm} = {now[nm]:g}' for nm in moved)} "
                                    f"differ{'s' if len(moved) == 1 else ''} (derived at "
                                    f"{', '.join(f'{derived[nm]:g}' for nm in moved)}): re-derive a robot file with these numbers")
            k = 14 * self.n
            matrix = np.zeros((len(data["names"]), k))
            rows = self.module.base_parameter_matrix(self.params) if follows else data["matrix"]
            for r, row in enumerate(rows):
                for c, v in row.items():
                    matrix[r, c] = v
            if not np.all(np.isfinite(matrix)):
                raise ScaraSymError(f"{self.name}: the base parameters' matrix is not finite at this geometry (a "
                                    f"regrouping coefficient has a pole there): re-derive a robot file with these lengths")
            self._base_parameters = BaseParameters(
                names=tuple(data["names"]), expressions=tuple(data["expressions"]), latex=tuple(data["latex"]),
                matrix=matrix, standard_names=standard_names(self.n), identifiable=np.any(matrix != 0, axis=0),
                geometry=tuple((geometry_params.symbol_name(nm), float(now[nm])) for nm in sorted(
                    lengths, key=geometry_params.symbol_name)), needs_motion=tuple(data.get("needs_motion", ())))
        return self._base_parameters

    # -- simulation -------------------------------------------------------------------------------
    def simulate(self, controller, q0, qd0, t_final: float, dt: float, method: str = "rk4", **options):
        """Closed-loop simulation through the forward dynamics (scara_sym.simulate.simulate): a SimResult
        with t, q, qd, qdd, tau (first sample the initial state) and the joint-limit events."""
        from .simulate import simulate

        return simulate(self, controller, q0, qd0, t_final, dt, method=method, **options)

    def optimal_trajectory(self, q0, q1, objective: str = "time", T=None, N: int = 50, **options):
        """A minimum-time, -effort or -energy rest-to-rest motion under the robot file's joint, speed and
        motor torque limits, solved by IPOPT (scara_sym.optimize.optimal_trajectory): an OptimalTrajectory."""
        from .optimize import optimal_trajectory

        return optimal_trajectory(self, q0, q1, objective=objective, T=T, N=N, **options)

    def time_optimal_path(self, path, limits=None, grid=None, **options):
        """The fastest timing of a given path under the speed, acceleration, jerk, torque and tool limits
        (scara_sym.optimize.time_optimal_path): a TimeOptimalPath."""
        from .optimize import time_optimal_path

        return time_optimal_path(self, path, limits=limits, grid=grid, **options)

    # -- identification: the experiment and the estimate (scara_sym.identify) ------------------
    def excitation(self, duration: float = 10.0, harmonics: int = 5, rate: float = 500.0, **options):
        """An excitation trajectory for parameter identification: a Fourier series per joint, at rest at
        both ends, optimised by IPOPT for the condition number of the stacked base regressor within the
        robot file's limits (scara_sym.identify.design_excitation): an Excitation (t, q, qd, qdd, cond)."""
        from .identify import design_excitation

        return design_excitation(self, duration=duration, harmonics=harmonics, rate=rate, **options)

    def identify(self, data, validate=None, **options):
        """This robot's dynamic parameters identified from a log (a CSV path or a LogData), with this
        robot as the prior (scara_sym.identify.identify): an Identification (estimate, consistent, spec,
        errors; `.write(path)` writes the identified robot file)."""
        from .identify import identify

        return identify(self, data, validate=validate, **options)

    # -- inverse kinematics -----------------------------------------------------------------------
    @property
    def has_closed_form_ik(self) -> bool:
        """True for SCARA-family chains (3 revolute + 1 prismatic joint, all axes vertical)."""
        return getattr(self.module, "IK_GEOMETRY", None) is not None

    @property
    def closed_form_ik(self):
        """The closed-form IK solver of a SCARA-family robot (scara_sym.ik.ScaraIK, built once):
        geometry `g` (the generated IK_GEOMETRY), `r_range`, `z_range` [m], `solve(poses)`;
        ScaraSymError for any other chain."""
        if self._ik_solver is None:
            if not self.has_closed_form_ik:
                raise ScaraSymError(f"{self.name} ({self.joint_types}) is not a SCARA-family chain: it has no "
                                    f"closed-form inverse kinematics")
            from .ik import ScaraIK

            geometry = self.module.ik_geometry(self.params)  # at the lengths of p
            self._ik_solver = ScaraIK(self, FastFunction(self.functions["ik"], self._backend), geometry, self._backend)
        return self._ik_solver


    def ik_numeric(self, pose, q0=None, mask=(1, 1, 1, 1, 1, 1), tol: float = 1e-10, max_iter: int = 200):
        """Levenberg-Marquardt IK of one 4x4 pose with a task mask (the toolbox's ikine): NumericIKResult
        (q, converged, residual, iterations, reason, mask / components). mask=None: the components the
        chain controls (scara_sym.numeric_ik.task_mask). For chains without a closed form, or to compare."""
        from .numeric_ik import solve

        return solve(self, pose, q0=q0, mask=mask, tol=tol, max_iter=max_iter)

    def _numeric_ik_or_raise(self, pose, q_ref, mask=None):
        from .numeric_ik import ik

        return ik(self, pose, q_ref=q_ref, mask=mask)

    # -- Jacobian extras --------------------------------------------------------------------------
    def manipulability(self, q, rows=None):
        """Yoshikawa's measure sqrt(det(J_r J_r^T)) over the task rows `rows` of J (default: [vx, vy, vz,
        wz] for a SCARA-family robot, else the components ik matches (numeric_ik.task_mask: [vx vy] for a
        planar 2R arm, [vx vy wz] for a planar 3R), else all six; sqrt(det(J^T J)) when there are more
        rows than joints)."""
        if rows is None:
            if self.has_closed_form_ik:
                rows = [0, 1, 2, 5]
            else:
                from .numeric_ik import task_mask

                mask, _ = task_mask(self)
                rows = list(range(6)) if mask is None else [i for i in range(6) if mask[i]]
        J = self.jacobian(q)[..., rows, :]
        A = J @ np.swapaxes(J, -1, -2) if len(rows) <= self.n else np.swapaxes(J, -1, -2) @ J
        return np.sqrt(np.clip(np.linalg.det(A), 0.0, None))

    def elbow_angle(self, q):
        """The planar arm's elbow angle B = s2 q_r2 + b2 - b1 (SCARA family); singular where sin B = 0."""
        g = self.closed_form_ik.g
        q = np.asarray(q, dtype=float)
        return g["signs"][1] * q[..., g["arm"][1]] + g["b2"] - g["b1"]

    def singularity_distance(self, q):
        """Angle (rad) from the elbow singularity (arm stretched, B = 0, or folded, B = pi): |B| modulo pi,
        folded to [0, pi/2]. For the tutorial's SCARA the singularity is sin q2 = 0."""
        B = np.mod(self.elbow_angle(q), np.pi)
        return np.minimum(B, np.pi - B)

    def ik_all(self, pose):
        """Every closed-form solution within the joint limits: (k, n) for one pose; a list of them for a batch.

        pose: a 4x4 matrix or (x, y, z, yaw), or a batch of either. Both elbow branches; a revolute
        angle shifted by 2 pi into its limits where that brings it in. Raises UnreachableError
        naming the constraint violated (radius, height, tool tilt, joint limit) and by how much.
        """
        return self.closed_form_ik.ik_all(pose)

    def ik(self, pose, q_ref=None, mask=None):
        """A joint configuration within the limits that puts the tool at `pose`: (n,), or (N, n) for a batch.

        SCARA-family chains: the closed form, the solution nearest q_ref (None: the first of ik_all);
        it matches [x y z . . rz] (pose: a 4x4 matrix or (x, y, z, yaw)).
        Other chains: the numerical solver (4x4 poses) from q_ref, then from a few other starts,
        raising UnreachableError when none converges. It matches the task components `mask`, six
        0/1 flags [x y z rx ry rz]; None: those the chain controls (scara_sym.numeric_ik.task_mask(robot)
        says which and why: all six for a six-axis arm, [x y z rz] for four or five joints when
        independent, [x y rz] for a planar 3R arm, [x y] for a planar 2R arm, rz for a one-joint
        pendulum); when the chain does not tell, an InputError asks for `mask`. A mask other than
        [1 1 1 0 0 1] on a SCARA-family chain uses the numerical solver."""
        if mask is None and self._ik_solver is not None:  # the closed form, built: the short way
            return self._ik_solver.ik(pose, q_ref)
        if not self.has_closed_form_ik:
            return self._numeric_ik_or_raise(pose, q_ref, mask)
        if mask is not None:
            from .numeric_ik import check_mask

            if check_mask(self, mask, "ik") != (1, 1, 1, 0, 0, 1):
                return self._numeric_ik_or_raise(pose, q_ref, mask)
        return self.closed_form_ik.ik(pose, q_ref)

    def ik_solutions(self, pose):
        """IKSolutions (q, branch names, singularity, rejected branches) per pose; UnreachableError raised."""
        results, batch = self.closed_form_ik.solve(pose)
        for res in results:
            if isinstance(res, ScaraSymError):
                raise res
        return results if batch else results[0]

    def reachable(self, points):
        """True for each tool position (x, y, z) some configuration within the limits reaches: bool or (N,)."""
        return self.closed_form_ik.reachable(points)


def _dist_version(dist: str) -> str:
    """An installed distribution's version ("-" if none), without importing it; importlib.metadata only
    when the package's own version file is not where sympy and casadi keep it (it costs ~0.1 s to import)."""
    import importlib.util
    import re

    found = importlib.util.find_spec(dist)
    for name in ("release.py", "_version.py", "__init__.py"):
        if found is None or not found.submodule_search_locations:
            break
        f = Path(next(iter(found.submodule_search_locations))) / name
        m = re.search(r"^__version__\s*=\s*['\"]([^'\"]+)['\"]", f.read_text(errors="replace"), re.M) if f.is_file() else None
        if m:
            return m.group(1)
    from importlib import metadata

    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "-"


def fingerprint_sources() -> list[Path]:
    """The source files whose content enters toolkit_fingerprint: derive/*.py and every runtime module
    the derivation reads (tests/test_architecture.py checks that derive/'s imports are all here)."""
    from . import derive as derive_pkg

    here = Path(__file__).resolve().parent
    model = ("spec.py", "spec_rules.py", "geometry_params.py", "errors.py", "version.py", "spec_frames.py")
    return [*sorted(Path(derive_pkg.__file__).resolve().parent.glob("*.py")), *(here / f for f in model),
            *sorted((here / "urdf").glob("*.py"))]


def toolkit_fingerprint() -> str:
    """sha256 of what decides the generated code besides the robot file: scara-sym's version, the
    source of its derivation (derive/*.py) and of the model it reads (scara_sym/spec.py, errors.py,
    version.py), the sympy and casadi versions, the Python version. A cached derivation made by
    another toolkit is never loaded: it has another key."""
    from .version import VERSION

    h = hashlib.sha256()
    versions = [f"{dist} {_dist_version(dist)}" for dist in ("sympy", "casadi")]
    h.update("\n".join([f"scara-sym {VERSION}", *versions, sys.version.split()[0]]).encode())
    for f in fingerprint_sources():
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def _derive_cached(path: Path, progress, raw: bytes | None = None, source: str | None = None) -> Path:
    """A robot file's generated folder in the user cache, derived on first use, keyed by the file's
    content and the toolkit's fingerprint (a derivation by another version of the derivation code,
    sympy or casadi is not reused). `raw`, `source`: the robot file's bytes and name when they are not
    `path`'s (an imported URDF; the folder's robot.toml is then the file to re-derive)."""
    raw = path.read_bytes() if raw is None else raw
    spec = parse_robot(raw, source=source or str(path))
    key = hashlib.sha256(hashlib.sha256(raw).digest() + toolkit_fingerprint().encode()).hexdigest()
    root = Path(os.environ.get("SCARA_SYM_CACHE", Path.home() / ".cache" / "scara_sym"))
    folder = root / f"{spec.name}-{key[:16]}"
    if not (folder / "manifest.json").is_file():
        from .derive.pipeline import derive, write_generated  # sympy: only when there is something to derive
        from .derive.python_writer import regenerate_command

        d = derive(spec, raw, progress=progress)
        command = regenerate_command(path if source is None else folder / "robot.toml", folder)
        try:
            write_generated(d, folder, command=command, progress=progress)
        except OSError:
            if not (folder / "manifest.json").is_file():  # another process may have won the race
                raise
    return folder


def shipped_robots() -> dict[str, Path]:
    """The robot files shipped with the package, by name: {"puma560": .../robots/puma560.toml, ...}."""
    folder = Path(__file__).resolve().parent / "robots"
    return {f.stem: f for f in sorted(folder.glob("*.toml"))}


def load(source: str | os.PathLike | None = None, progress=None, backend: str | None = None, *,
         base: str | None = None, tip: str | None = None, motors: dict | None = None) -> Robot:
    """Open a robot.

    load()                  the tutorial's SCARA from the committed generated/ code (no sympy import)
    load("robot.toml")      a robot file: derived on first use, cached by content hash
    load("arm.urdf", base="base_link", tip="tool0")   a URDF's chain from base to tip (defaults: the root
                            and the single leaf), imported (scara_sym.urdf.import_urdf, which `motors` is
                            passed to), then derived and cached like a robot file
    load("generated/dir")   a folder written by `scara-sym derive`
    load("puma560")         a robot file shipped with the package, by name (`shipped_robots()`); a file
                            or folder of that name in the working directory comes first
    backend: "auto" (compiled when a C compiler works, else interpreted), "compiled" or
    "interpreted"; None: $SCARA_SYM_BACKEND, else "auto" (scara_sym.compiled).
    """
    if source is None:
        folder = _generated_root() / DEFAULT_ROBOT
    else:
        path = Path(source)
        shipped = shipped_robots()
        if (base, tip, motors) != (None, None, None) and not (path.is_file() and path.suffix.lower() == ".urdf"):
            raise InputError(f"load: base, tip and motors are for a URDF file (*.urdf), not {str(source)!r}")
        if path.is_file() and path.suffix.lower() == ".urdf":
            from .urdf import import_urdf

            if progress is None:
                def progress(msg):
                    print(f"  [derive] {msg}", file=sys.stderr, flush=True)
            imported = import_urdf(path, base=base, tip=tip, motors=motors)
            for notice in imported.notices:
                progress(f"import: {notice}")
            folder = _derive_cached(path, progress, raw=imported.toml.encode(), source=f"{path} (imported)")
        elif path.is_dir():
            folder = path
        elif path.is_file() or (str(source) in shipped and str(source) != DEFAULT_ROBOT):
            if not path.is_file():
                path = shipped[str(source)]
            if progress is None:
                def progress(msg):
                    print(f"  [derive] {msg}", file=sys.stderr, flush=True)
            folder = _derive_cached(path, progress)
        elif str(source) == DEFAULT_ROBOT:
            folder = _generated_root() / DEFAULT_ROBOT
        else:
            raise GeneratedCodeError(f"{str(source)!r}: no such robot file or generated folder, nor a robot shipped "
                                     f"with scara-sym (those are: {', '.join(shipped)})")
    spec, mod, manifest = read_generated(folder)
    return Robot(spec, mod, manifest, folder, backend=backend)
