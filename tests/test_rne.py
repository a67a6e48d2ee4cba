"""The recursive Newton-Euler programs (derive/rne.py), the choice of formulation
(derive/formulation.py) and the identity checks at random points (derive/probe.py).

* Each Newton-Euler program (both ways of writing a link's wrench), compiled from the builder source
  the module writer would emit, against Pinocchio's rnea (plus our rotor and friction terms) on the
  small robots of tests/robots (revolute and prismatic joints, both D-H conventions, a float twist,
  a base transform) and the tutorial's SCARA, 1e-12.
* The modular probe: trigonometric identities hold exactly, a false one fails; a program with one
  Coriolis term dropped, or a Lagrangian C with one entry changed, is refused by check_derivation.
* The Christoffel C by the polarised recursion (derive_coriolis_program), both forms, against
  Pinocchio's Christoffel C (tests/pinocchio_ref.py), 1e-12; a C program with one term changed is refused.
* The tutorial SCARA keeps its Lagrangian inverse dynamics (the manifest records the counts).
sympy and casadi only; no generated code is written.
"""
from __future__ import annotations

import functools
import random
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import scara_sym
from scara_sym.derive import formulation, pipeline, probe
from scara_sym.derive.dynamics import friction
from scara_sym.derive.kinematics import derive_kinematics, make_symbols
from scara_sym.derive.rne import FORMS, Program, derive_coriolis_program, derive_mass_program, derive_rne
from scara_sym.errors import DerivationError
from scara_sym.spec import read_robot

pin_ref = pytest.importorskip("pinocchio_ref", reason="Pinocchio (pip install pin) is the independent reference")

ROBOTS = Path(__file__).parent / "robots"
SHIPPED = Path(scara_sym.__file__).resolve().parent / "robots"
SMALL = sorted(ROBOTS.glob("*.toml")) + [SHIPPED / "scara_tutorial.toml"]  # R and P joints, both conventions


@functools.lru_cache(maxsize=None)
def _derived(path: Path):
    return pipeline.derive(read_robot(path), progress=lambda msg: None)


@functools.lru_cache(maxsize=None)
def _programs(path: Path):
    """(spec, symbols, {form: program}): stage 1 and the Newton-Euler programs only."""
    spec = read_robot(path)
    sym = make_symbols(spec)
    kin = derive_kinematics(spec, sym)
    return spec, sym, {form: derive_rne(kin, friction(sym), form) for form in FORMS}


@functools.lru_cache(maxsize=None)
def _matrix_programs(path: Path, make):
    """(spec, symbols, {form: program}) of M (derive_mass_program) or C (derive_coriolis_program)."""
    spec = read_robot(path)
    sym = make_symbols(spec)
    kin = derive_kinematics(spec, sym)
    return spec, sym, {form: make(kin, form) for form in FORMS}


def _mass_programs(path: Path):
    return _matrix_programs(path, derive_mass_program)


@pytest.mark.parametrize("path", SMALL, ids=lambda p: p.stem)
def test_mass_program_against_pinocchio_crba(path):
    """M(q) by the Newton-Euler columns (derive_mass_program), both forms, against Pinocchio's crba
    (its armature G^2 Jm included), 1e-12; exactly symmetric."""
    spec, sym, programs = _mass_programs(path)
    ref = pin_ref.PinocchioRef(spec)
    rng = np.random.default_rng(8)
    lo, hi = np.array([j.qlim for j in spec.joints]).T
    for form, prog in programs.items():
        f = formulation.builder_function(pipeline.program_source(sym, prog, "mass_matrix"), "mass_matrix", ["q"],
                                         spec, sym)
        for _ in range(20):
            q = rng.uniform(lo, hi)
            got, want = np.array(f(q)), ref.mass_matrix(q)
            assert np.array_equal(got, got.T)
            err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
            assert err <= 1e-12, f"{spec.name} ({form}): M differs from Pinocchio's crba by {err:.3g}"


def _coriolis_programs(path: Path):
    return _matrix_programs(path, derive_coriolis_program)


@pytest.mark.parametrize("path", SMALL, ids=lambda p: p.stem)
def test_coriolis_program_against_pinocchio_christoffel(path):
    """C(q, qd) by the polarised Newton-Euler columns, both forms, against Pinocchio's Christoffel C
    (polarisation of its C(q, v) v) and C qd against its nonlinear effects less gravity, 1e-12."""
    spec, sym, programs = _coriolis_programs(path)
    ref = pin_ref.PinocchioRef(spec)
    rng = np.random.default_rng(9)
    lo, hi = np.array([j.qlim for j in spec.joints]).T
    for form, prog in programs.items():
        f = formulation.builder_function(pipeline.program_source(sym, prog, "coriolis"), "coriolis", ["q", "qd"],
                                         spec, sym)
        for _ in range(20):
            q, qd = rng.uniform(lo, hi), rng.standard_normal(spec.n)
            got, want = np.array(f(q, qd)), ref.coriolis_matrix(q, qd)
            err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
            assert err <= 1e-12, f"{spec.name} ({form}): C differs from Pinocchio's Christoffel C by {err:.3g}"
            cqd = ref.coriolis_times_qd(q, qd)
            assert np.abs(got @ qd - cqd).max() <= 1e-12 * max(1.0, np.abs(cqd).max())


@pytest.mark.parametrize("path", SMALL, ids=lambda p: p.stem)
@pytest.mark.parametrize("form", FORMS)
def test_program_against_pinocchio_rnea(path, form):
    spec, sym, programs = _programs(path)
    ref = pin_ref.PinocchioRef(spec)
    src = pipeline.program_source(sym, programs[form])
    f = formulation.builder_function(src, "inverse_dynamics", ["q", "qd", "qdd"], spec, sym)
    rng = np.random.default_rng(7)
    lo, hi = np.array([j.qlim for j in spec.joints]).T
    worst = 0.0
    for _ in range(30):
        q, qd, qdd = rng.uniform(lo, hi), rng.standard_normal(spec.n), rng.standard_normal(spec.n)
        got = np.array(f(q, qd, qdd)).ravel()
        want = ref.inverse_dynamics(q, qd, qdd)
        err = np.abs(got - want).max() / max(1.0, np.abs(want).max())
        worst = max(worst, err)
    assert worst <= 1e-12, f"{spec.name} ({form}): Newton-Euler tau differs from Pinocchio's by {worst:.3g}"


def test_the_tutorial_scara_keeps_its_lagrangian_inverse_dynamics():
    d = _derived(SHIPPED / "scara_tutorial.toml")
    counts = d.formulation["instructions"]
    assert d.formulation["inverse_dynamics"] == "lagrangian" and d.torque_program is None
    assert counts["lagrangian"] < min(counts[f"newton_euler_{f}"] for f in FORMS)
    committed = scara_sym.load().manifest  # the committed generated/ folder
    assert committed["formulation"] == d.formulation and d.formulation["mass_matrix"] == "lagrangian"
    assert committed["instructions"]["inverse_dynamics"] == counts["lagrangian"]


# ---------------------------------------------------------------------------------------------
# the probe

def test_probe_identities_exact():
    spec, sym, _ = _programs(ROBOTS / "planar2r.toml")
    q1, q2 = sym.q[:2]
    pt = probe.ModularPoint(sym, random.Random(1))
    assert pt.value(sp.sin(q1) ** 2 + sp.cos(q1) ** 2) == 1
    lhs = pt.value(sp.sin(q1 + q2))
    assert lhs == pt.value(sp.expand(sp.sin(q1) * sp.cos(q2) + sp.cos(q1) * sp.sin(q2)))
    assert pt.value(sp.cos(q1 + sp.pi / 2)) == pt.value(-sp.sin(q1))
    assert pt.value(sp.cos(2 * q1)) == pt.value(2 * sp.cos(q1) ** 2 - 1)
    assert pt.value(sp.sin(q1 + q2)) != pt.value(sp.sin(q1) * sp.cos(q2))  # a false identity fails
    # d/dt sin(q1) = cos(q1) qd1, by the point's forward differentiation
    assert pt.dual(sp.sin(q1))[1] == pt.value(sp.cos(q1) * sym.qd[0])
    assert spec.n == 2


def test_probe_falls_back_to_floats_for_inexact_numbers():
    spec, sym, programs = _programs(ROBOTS / "twisted_arm.toml")
    outputs = [*programs["com"].outputs]
    pts, exact = probe.points_for(sym, outputs, defs=programs["com"].assignments)
    has_float = any(e.atoms(sp.Float) for _, e in programs["com"].assignments)
    assert has_float and not exact and isinstance(pts[0], probe.FloatPoint)
    _, sym2, programs2 = _programs(ROBOTS / "planar2r.toml")
    assert probe.points_for(sym2, [*programs2["com"].outputs], defs=programs2["com"].assignments)[1]


def _copy(d, **changes):
    from dataclasses import replace

    return replace(d, **changes)


def test_check_refuses_a_program_with_a_coriolis_term_missing():
    d = _derived(SHIPPED / "scara_tutorial.toml")
    prog = d.programs["com"]
    # drop the velocity product of one assignment that carries one: a wrong centripetal term
    k = next(i for i, (s, e) in enumerate(prog.assignments) if any(v in e.free_symbols for v in d.sym.qd)
             and e.is_Add and len(e.args) > 1)
    s, e = prog.assignments[k]
    wrong = [*prog.assignments[:k], (s, e.args[0]), *prog.assignments[k + 1:]]
    bad = _copy(d, programs={"com": Program(wrong, prog.outputs)})
    with pytest.raises(DerivationError, match="newton euler com formulation differs"):
        pipeline.check_derivation(bad)


def test_check_refuses_a_coriolis_program_with_a_term_changed():
    d = _derived(SHIPPED / "scara_tutorial.toml")
    form, prog = next(iter(d.coriolis_programs.items()))
    k = next(i for i, (s, e) in enumerate(prog.assignments) if e.is_Add and len(e.args) > 1
             and any(v in e.free_symbols for v in d.sym.qd))
    s, e = prog.assignments[k]
    wrong = [*prog.assignments[:k], (s, e.args[0]), *prog.assignments[k + 1:]]
    bad = _copy(d, coriolis_programs={form: Program(wrong, prog.outputs)})
    with pytest.raises(DerivationError, match=r"C_\d\d of the Newton-Euler program"):
        pipeline.check_derivation(bad)


def test_check_refuses_a_wrong_coriolis_matrix():
    from dataclasses import replace

    d = _derived(SHIPPED / "scara_tutorial.toml")
    C = d.dyn.C.copy()
    C[0, 1] = C[0, 1] + d.sym.qd[0] * sp.sin(d.sym.q[1])
    bad = _copy(d, dyn=replace(d.dyn, C=C))
    with pytest.raises(DerivationError, match="skew-symmetric|differs"):
        pipeline.check_derivation(bad)
    pipeline.check_derivation(d)  # and the real one passes


# ---------------------------------------------------------------------------------------------
# the load cache (scara_sym/function_cache.py)

def test_serialized_functions_are_verified(tmp_path, monkeypatch):
    """The default robot's Functions go to <cache>/functions/<key>-<sha256>.json on first load and come
    back from there (the same Functions); a damaged file is not used, is removed with a CacheWarning
    and written again; a file of another entry under a self-consistent name is refused too."""
    import casadi as ca

    from scara_sym import function_cache
    from scara_sym.compiled import CacheWarning

    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path))
    robot = scara_sym.load(backend="interpreted")
    folder = function_cache.functions_folder()
    files = sorted(folder.glob("*.json"))
    assert len(files) == 1 and function_cache._NAME.fullmatch(files[0].name)
    again = function_cache.cached_functions(robot.module, robot.params)
    q = np.array([0.3, -0.2, 0.1, 0.5])
    for name in ("fk", "mass_matrix", "inverse_dynamics"):
        f, g = robot.functions[name], again[name]
        assert f.n_instructions() == g.n_instructions()
        args = [q] * f.n_in()
        assert np.array_equal(np.array(f(*args)), np.array(g(*args))), name
    # damaged: one byte changed
    data = bytearray(files[0].read_bytes())
    data[len(data) // 2] ^= 1
    files[0].write_bytes(bytes(data))
    with pytest.warns(CacheWarning, match="not trusted"):
        rebuilt = function_cache.cached_functions(robot.module, robot.params)
    assert set(rebuilt) == set(robot.functions)
    good = sorted(folder.glob("*.json"))
    assert len(good) == 1 and good[0].read_bytes() != bytes(data)
    # another entry's content under this entry's key, renamed to a self-consistent checksum
    key = function_cache._NAME.fullmatch(good[0].name)["key"]
    import hashlib
    import json as _json

    doc = _json.loads(good[0].read_bytes())
    doc["key"] = "0" * 64
    forged = _json.dumps(doc).encode()
    good[0].unlink()
    (folder / f"{key}-{hashlib.sha256(forged).hexdigest()}.json").write_bytes(forged)
    with pytest.warns(CacheWarning, match="another cache entry"):
        function_cache.cached_functions(robot.module, robot.params)
    assert isinstance(rebuilt["fk"], ca.Function)
    # other parameters are never cached
    before = sorted(folder.glob("*.json"))
    robot.without_motors()
    assert sorted(folder.glob("*.json")) == before
    assert list(again) == list(robot.module.SIGNATURES)  # the module's order, as module.functions() gives


def test_cached_module_code_names_the_file_it_was_loaded_from(tmp_path, monkeypatch):
    """The compiled generated module is cached by its source alone; the same source at another path
    (another checkout) gets the cached code under its own file name, functions included, so its
    tracebacks and profiles point at the file that was loaded."""
    from scara_sym import function_cache

    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path / "cache"))
    source = b"def f():\n    return 1\n"
    first, second = tmp_path / "a" / "m.py", tmp_path / "b" / "m.py"
    a = function_cache.cached_module_code(first, source)   # compiled and cached
    b = function_cache.cached_module_code(second, source)  # from the cache
    assert len(list(function_cache.functions_folder().glob("*.code"))) == 1
    inner = [c for c in b.co_consts if hasattr(c, "co_filename")]
    assert a.co_filename == str(first) and b.co_filename == str(second) and inner
    assert all(c.co_filename == str(second) for c in inner)
    namespace: dict = {}
    exec(b, namespace)
    assert namespace["f"]() == 1
