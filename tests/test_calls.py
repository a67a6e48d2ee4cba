"""The call paths behind the Robot methods (scara_sym._calls, scara_sym.compiled): the compiled
and the interpreted backends agree, batches of every size against the chunking, shapes of
scalars / 0-d arrays / batches of one, error messages, the on-disk cache of compiled code (two
processes compiling at once, no recompilation) and the fallback to the interpreter."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from conftest import have_compiler

import scara_sym
from scara_sym import compiled
from scara_sym._calls import CHECK, FastFunction
from scara_sym.compiled import CHUNK as K
from scara_sym.compiled import SMALL_CHUNK as k

ROOT = Path(__file__).resolve().parents[1]
METHOD_ARGS = {"fk": "q", "link_frames": "q", "jacobian": "q", "mass_matrix": "q", "coriolis": "q qd",
               "gravity_torque": "q", "friction_torque": "qd", "inverse_dynamics": "q qd qdd",
               "forward_dynamics": "q qd qdd", "kinetic_energy": "q qd", "potential_energy": "q"}




needs_cc = pytest.mark.skipif(not have_compiler(), reason="no working C compiler")


@pytest.fixture(scope="module")
def interp():
    return scara_sym.load(backend="interpreted")


@pytest.fixture(scope="module")
def comp():
    if not have_compiler():
        pytest.skip("no working C compiler")
    return scara_sym.load(backend="compiled")


def _states(n: int, seed: int):
    rng = np.random.default_rng(seed)
    return {"q": rng.uniform(-2, 2, (n, 4)), "qd": rng.uniform(-2, 2, (n, 4)), "qdd": rng.uniform(-2, 2, (n, 4))}


def _call(robot, method, s, index=None):
    args = [s[a] if index is None else s[a][index] for a in METHOD_ARGS[method].split()]
    return np.asarray(getattr(robot, method)(*args))


# -- the two backends --------------------------------------------------------------------------------

def test_backend_names(interp, comp):
    assert interp.backend == "interpreted (casadi SX VM)"
    assert comp.backend.startswith("compiled (") and "cache" in comp.backend
    for name in METHOD_ARGS:
        assert interp.calls[name].engine == "interpreted"


def test_unknown_backend_is_refused(monkeypatch):
    with pytest.raises(scara_sym.InputError, match="backend='fast'.*auto, compiled, interpreted"):
        scara_sym.load(backend="fast")
    monkeypatch.setenv("SCARA_SYM_BACKEND", "nope")
    with pytest.raises(scara_sym.InputError, match="SCARA_SYM_BACKEND='nope'"):
        scara_sym.load()
    monkeypatch.setenv("SCARA_SYM_BACKEND", "interpreted")
    assert scara_sym.load().backend.startswith("interpreted")


@needs_cc
@pytest.mark.parametrize("method", list(METHOD_ARGS))
def test_compiled_and_interpreted_agree(interp, comp, method):
    s = _states(300, seed=1)
    batch_c, batch_i = _call(comp, method, s), _call(interp, method, s)
    np.testing.assert_allclose(batch_c, batch_i, rtol=1e-13, atol=1e-13)
    assert comp.calls[method].engine == "compiled"
    for i in (0, 17, 299):
        single_c, single_i = _call(comp, method, s, i), _call(interp, method, s, i)
        np.testing.assert_allclose(single_c, single_i, rtol=1e-13, atol=1e-13)
        # one compiled library behind both: a single call and the batch agree to the bit
        np.testing.assert_array_equal(single_c, batch_c[i])


def test_row_major_outputs_match_the_casadi_function(interp):
    q = np.array([0.3, -0.7, 0.12, 1.1])
    for name in ("fk", "jacobian", "mass_matrix"):
        np.testing.assert_array_equal(getattr(interp, name)(q), np.array(interp.functions[name](q)))


# -- batch sizes against the chunks --------------------------------------------------------------------

SIZES = sorted({1, 2, k - 1, k, k + 1, 6 * k, 6 * k + 1, K - 1, K, K + 1, 3 * K + 7, 10_000})


@needs_cc
@pytest.mark.parametrize("N", SIZES)
def test_batch_sizes(interp, comp, N):
    s = _states(N, seed=N)
    for method, shape in (("inverse_dynamics", (N, 4)), ("fk", (N, 4, 4)), ("kinetic_energy", (N,)),
                          ("link_frames", (N, 5, 4, 4))):
        got = _call(comp, method, s)
        assert got.shape == shape and got.dtype == np.float64
        np.testing.assert_allclose(got, _call(interp, method, s), rtol=1e-13, atol=1e-13)
    # the last point (in the padded chunk) is the single call's, bit for bit
    np.testing.assert_array_equal(_call(comp, "forward_dynamics", s)[-1], _call(comp, "forward_dynamics", s, -1))


@needs_cc
def test_chunk_plan(comp):
    comp.fk(np.zeros((2, 4)))
    eng = comp.calls["fk"].engine_object
    assert eng.sizes == [K, k]
    assert len(eng.plan(10_000)) == -(-10_000 // K)
    assert eng.plan(1) == [(1, 0)]
    assert eng.plan(K + 1) == [(0, 0), (1, K)]
    assert eng.plan(K + 6 * k + 1) == [(0, 0), (0, K)]  # a long remainder: one padded call of f.map(K)


@needs_cc
def test_a_batch_does_not_change_its_inputs_and_the_buffers_keep_no_pointers(comp):
    s = _states(K + 3, seed=5)
    before = {a: v.copy() for a, v in s.items()}
    tau = comp.inverse_dynamics(s["q"], s["qd"], s["qdd"])
    for a in s:
        np.testing.assert_array_equal(s[a], before[a])
    del s
    # between calls the mapped buffers point at the engine's own memory: a stray evaluation is harmless
    eng = comp.calls["inverse_dynamics"].engine_object
    for _, trig in eng.buffers:
        trig()
    assert np.isfinite(tau).all()


# -- shapes and conversions ------------------------------------------------------------------------------

@pytest.mark.parametrize("backend", ["interpreted", "compiled"])
def test_scalars_and_0d_arrays_never_broadcast(backend):
    if backend == "compiled" and not have_compiler():
        pytest.skip("no working C compiler")
    robot = scara_sym.load(backend=backend)
    for bad in (np.array(0.1), 0.1, np.float64(0.1), np.int64(0), 0):
        with pytest.raises(scara_sym.InputError, match=r"argument 'q' must have shape \(4,\) or \(N, 4\), got shape \(\)"):
            robot.fk(bad)
        with pytest.raises(scara_sym.InputError, match="'q'"):
            robot.gravity_torque(bad)
    with pytest.raises(scara_sym.InputError, match="'qd'"):
        robot.inverse_dynamics(np.zeros(4), np.float64(0), np.zeros(4))
    with pytest.raises(scara_sym.InputError, match=r"got shape \(1,\)"):
        robot.fk(np.array([0.1]))


@pytest.mark.parametrize("backend", ["interpreted", "compiled"])
def test_batch_of_one_and_other_inputs(backend):
    if backend == "compiled" and not have_compiler():
        pytest.skip("no working C compiler")
    robot = scara_sym.load(backend=backend)
    q = np.array([0.3, -0.7, 0.12, 1.1])
    T = robot.fk(q)
    assert T.shape == (4, 4)
    T1 = robot.fk(q[None, :])
    assert T1.shape == (1, 4, 4)
    np.testing.assert_array_equal(T1[0], T)
    for same in (q.tolist(), tuple(q), q.astype(np.longdouble), np.repeat(q, 2)[::2],
                 q.astype(">f8")):
        np.testing.assert_array_equal(robot.fk(same), T)
    Q = np.stack([q, -q, 0.5 * q])
    np.testing.assert_array_equal(robot.fk(np.asfortranarray(Q)), robot.fk(Q))
    np.testing.assert_array_equal(robot.fk(Q.tolist()), robot.fk(Q))
    assert isinstance(robot.kinetic_energy(q, q), float)
    assert robot.kinetic_energy(Q, Q).shape == (3,)
    assert robot.kinetic_energy(np.zeros((0, 4)), np.zeros((0, 4))).shape == (0,)
    with pytest.raises(scara_sym.InputError, match="expected 3 arguments"):
        robot.calls["inverse_dynamics"](q, q, q, q)
    with pytest.raises(scara_sym.InputError, match="'q' must be numbers"):
        robot.fk(["a", "b", "c", "d"])


# -- errors ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("backend", ["interpreted", "compiled"])
def test_non_finite_inputs_are_named(backend):
    if backend == "compiled" and not have_compiler():
        pytest.skip("no working C compiler")
    robot = scara_sym.load(backend=backend)
    z = np.zeros(4)
    for value in (np.nan, np.inf, -np.inf):
        qdd = z.copy()
        qdd[3] = value
        with pytest.raises(scara_sym.InputError, match=r"argument 'qdd' is not finite at element 3"):
            robot.inverse_dynamics(z, z, qdd)
        with pytest.raises(scara_sym.InputError, match=r"argument 'qdd' is not finite at element 3"):
            robot.inverse_dynamics(z.tolist(), z.tolist(), qdd.tolist())
    # without motor friction F(qd) no longer depends on qd, yet a NaN qd is still refused
    with pytest.raises(scara_sym.InputError, match=r"argument 'qd' is not finite at element 0"):
        robot.without_motors().friction_torque([np.nan, 0, 0, 0])
    for N, bad in ((K + 1, K), (3, 1), (10_000, 9_999)):
        Q = np.zeros((N, 4))
        Q[bad, 2] = np.nan
        with pytest.raises(scara_sym.InputError, match=rf"argument 'q' is not finite at sample {bad}, element 2"):
            robot.gravity_torque(Q)
    # the buffers stay usable after an error
    np.testing.assert_allclose(robot.inverse_dynamics(z, z, z), robot.gravity_torque(z), rtol=1e-14, atol=1e-14)


def _custom(backend):
    """A Function with four inputs (the general call), a 2 x 3 output and a division."""
    x = [ca.SX.sym(n, 2) for n in "abcd"]
    M = ca.horzcat(x[0], x[1] / x[2], x[3] * 2)  # 2 x 3
    f = ca.Function("custom", x, [M, ca.sum1(x[0])], list("abcd"), ["M", "s"])
    return f, FastFunction(f, backend)


@pytest.mark.parametrize("backend", ["interpreted", "compiled"])
def test_general_call_matrix_layout_and_non_finite_results(backend):
    if backend == "compiled" and not have_compiler():
        pytest.skip("no working C compiler")
    f, ff = _custom(compiled.select_backend(backend))
    a, b, c, d = np.array([1.0, 2.0]), np.array([3.0, 4.0]), np.array([2.0, 8.0]), np.array([5.0, 6.0])
    M, s = ff(a, b, c, d)
    np.testing.assert_array_equal(M, np.array(f(a, b, c, d)[0]))
    np.testing.assert_array_equal(M, [[1.0, 1.5, 10.0], [2.0, 0.5, 12.0]])
    assert s == 3.0
    assert ff.engine == backend
    Mb, sb = ff(np.stack([a, a, a]), b, c, d)
    assert Mb.shape == (3, 2, 3) and sb.shape == (3,)
    np.testing.assert_array_equal(Mb[1], M)
    with pytest.raises(scara_sym.InputError, match="the result is not finite for finite inputs"):
        ff(a, b, np.array([0.0, 1.0]), d)
    C = np.ones((K + 2, 2))
    C[K + 1, 1] = 0.0
    with pytest.raises(scara_sym.InputError, match=rf"the result is not finite at sample {K + 1} for finite inputs"):
        ff(a, b, C, d)
    # a sum that overflows is no error when every number is finite
    big = np.array([1e308, 1e308])
    M, s = ff(a, big, np.array([1.0, 1.0]), d)
    assert np.isfinite(M).all() and s == 3.0


# -- the cache of compiled code --------------------------------------------------------------------------

def _fresh_cache(monkeypatch, tmp_path) -> Path:
    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path))
    monkeypatch.delenv("SCARA_SYM_BACKEND", raising=False)
    monkeypatch.setattr(compiled, "_LOADED", {})
    return tmp_path / "compiled"


def _libraries(folder: Path):
    return sorted(p.name for p in folder.glob("*.so") if not p.name.startswith("probe-"))


@needs_cc
def test_no_recompilation_when_the_library_exists(monkeypatch, tmp_path, interp):
    folder = _fresh_cache(monkeypatch, tmp_path)
    q = np.array([0.3, -0.7, 0.12, 1.1])
    T = scara_sym.load(backend="compiled").fk(q)
    (lib,) = _libraries(folder)
    assert (folder / f"{lib[:64]}.c").is_file()  # <key>-<sha256>.so and its source <key>.c
    assert not list(folder.glob("*.tmp-*"))
    stat = (folder / lib).stat()

    def no_compile(*args, **kwargs):
        raise AssertionError("compiled again")

    monkeypatch.setattr(compiled, "_compile", no_compile)
    monkeypatch.setattr(compiled, "_LOADED", {})
    np.testing.assert_array_equal(scara_sym.load(backend="compiled").fk(q), T)
    assert (folder / lib).stat().st_ino == stat.st_ino and (folder / lib).stat().st_mtime_ns == stat.st_mtime_ns
    np.testing.assert_allclose(T, interp.fk(q), rtol=1e-13, atol=1e-13)


@needs_cc
def test_other_parameters_get_their_own_library(monkeypatch, tmp_path):
    folder = _fresh_cache(monkeypatch, tmp_path)
    robot = scara_sym.load(backend="compiled")
    q = np.zeros(4)
    g1 = robot.gravity_torque(q)
    g2 = robot.with_params(m_3=robot.params[robot.param_names.index("m_3")] + 1.0).gravity_torque(q)
    assert len(_libraries(folder)) == 2 and not np.array_equal(g1, g2)


_RACER = textwrap.dedent("""
    import json, sys
    import numpy as np
    import scara_sym
    robot = scara_sym.load(backend="compiled")
    rng = np.random.default_rng(7)
    Q, QD, QDD = (rng.uniform(-2, 2, (1000, 4)) for _ in range(3))
    tau = robot.inverse_dynamics(Q, QD, QDD)
    one = robot.inverse_dynamics(Q[3], QD[3], QDD[3])
    np.save(sys.argv[1], tau)
    print(json.dumps({"backend": robot.backend, "single_equals_batch": bool(np.array_equal(one, tau[3]))}))
""")

# a compiler that waits (up to 60 s) until two compilations of scara-sym code have started (the
# probe, the native call path, built against Python's headers, and the batch kernel, built in
# compiled/kernel/ on the 1000-point batch, go straight through)
_SLOW_CC = textwrap.dedent("""\
    #!/bin/sh
    case "$*" in
      *--version*|*probe-*|*/include/python*) exec cc "$@" ;;
    esac
    case "$(pwd)" in
      */compiled/kernel/*) exec cc "$@" ;;
    esac
    touch "$RACE_DIR/started.$$"
    i=0
    while [ "$(ls "$RACE_DIR" | grep -c started)" -lt 2 ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done
    exec cc "$@"
""")


@needs_cc
@pytest.mark.skipif(sys.platform == "win32", reason="uses a POSIX shell script as the compiler")
def test_two_processes_compiling_at_once(tmp_path, interp):
    cache, race = tmp_path / "cache", tmp_path / "race"
    race.mkdir()
    cc = tmp_path / "slow-cc"
    cc.write_text(_SLOW_CC)
    cc.chmod(0o755)
    env = dict(os.environ, SCARA_SYM_CACHE=str(cache), CC=str(cc), RACE_DIR=str(race))
    script = tmp_path / "racer.py"
    script.write_text(_RACER)
    procs = [subprocess.Popen([sys.executable, str(script), str(tmp_path / f"tau{i}.npy")], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
             for i in range(2)]
    outs = [p.communicate(timeout=180) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
        info = json.loads(out.strip().splitlines()[-1])
        assert info["backend"].startswith("compiled") and info["single_equals_batch"]
    assert len(list(race.glob("started.*"))) == 2  # both compiled, at the same time
    folder = cache / "compiled"
    (lib,) = _libraries(folder)
    assert not list(folder.glob("*.tmp-*"))
    rng = np.random.default_rng(7)
    Q, QD, QDD = (rng.uniform(-2, 2, (1000, 4)) for _ in range(3))
    ref = interp.inverse_dynamics(Q, QD, QDD)
    for i in range(2):
        np.testing.assert_allclose(np.load(tmp_path / f"tau{i}.npy"), ref, rtol=1e-13, atol=1e-13)
    # the library left behind is valid
    f = ca.external("inverse_dynamics", str(folder / lib))
    got = f(q=Q[0], qd=QD[0], qdd=QDD[0])
    np.testing.assert_allclose(np.array(got["tau"]).ravel(), ref[0], rtol=1e-13, atol=1e-13)
    # beside tau, the scalar the single call tests for finiteness: sum |x| over inputs and outputs
    total = np.abs(np.concatenate([Q[0], QD[0], QDD[0], ref[0]])).sum()
    np.testing.assert_allclose(float(got[CHECK]), total, rtol=1e-12)


# -- falling back to the interpreter ----------------------------------------------------------------------

def test_a_broken_compiler_falls_back_with_a_warning(monkeypatch, tmp_path, interp):
    _fresh_cache(monkeypatch, tmp_path)
    monkeypatch.setenv("CC", "/bin/false")
    with pytest.warns(compiled.CompilerWarning, match="/bin/false.*using the CasADi interpreter"):
        robot = scara_sym.load(backend="auto")
    assert robot.backend.startswith("interpreted (casadi SX VM; ") and "/bin/false" in robot.backend
    q = np.array([0.3, -0.7, 0.12, 1.1])
    np.testing.assert_array_equal(robot.mass_matrix(q), interp.mass_matrix(q))
    with pytest.raises(compiled.CompileError, match="/bin/false"):
        scara_sym.load(backend="compiled")
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    with pytest.warns(compiled.CompilerWarning, match="not on PATH"):
        assert scara_sym.load(backend="auto").backend.startswith("interpreted")


def test_a_broken_compiler_in_a_fresh_process(tmp_path):
    env = dict(os.environ, SCARA_SYM_CACHE=str(tmp_path), CC="/bin/false")
    env.pop("SCARA_SYM_BACKEND", None)
    code = ("import warnings, numpy as np, scara_sym\n"
            "from scara_sym.compiled import CompilerWarning\n"
            "with warnings.catch_warnings(record=True) as w:\n"
            "    warnings.simplefilter('always', CompilerWarning)\n"
            "    r = scara_sym.load()\n"
            "w = [x for x in w if issubclass(x.category, CompilerWarning)]\n"
            "print(len(w), str(w[0].message).count(chr(10)), r.backend)\n"
            "print(r.inverse_dynamics(np.zeros((3, 4)), np.ones((3, 4)), np.zeros((3, 4))).shape)\n")
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    first, second = p.stdout.strip().splitlines()
    assert first.startswith("1 0 interpreted (casadi SX VM; ")  # one warning, of one line
    assert second == "(3, 4)"


@needs_cc
def test_a_failing_build_falls_back_with_a_warning(monkeypatch, tmp_path, interp):
    _fresh_cache(monkeypatch, tmp_path)
    cc = tmp_path / "picky-cc"
    cc.write_text('#!/bin/sh\ncase "$*" in *--version*|*probe-*) exec cc "$@" ;; esac\n'
                  'echo "picky.c:1:1: error: simulated failure" >&2\nexit 1\n')
    cc.chmod(0o755)
    monkeypatch.setenv("CC", str(cc))
    robot = scara_sym.load(backend="auto")
    assert robot.backend.startswith("compiled")
    q = np.array([0.3, -0.7, 0.12, 1.1])
    with pytest.warns(compiled.CompilerWarning, match="compiling fk failed.*simulated failure"):
        T = robot.fk(q)
    np.testing.assert_array_equal(T, interp.fk(q))
    assert robot.backend.startswith("interpreted (casadi SX VM; compiling fk failed")
    assert {ff.engine for ff in robot.calls.values()} == {"interpreted"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_array_equal(robot.jacobian(np.stack([q, q])), interp.jacobian(np.stack([q, q])))
        assert scara_sym.load(backend="auto").backend.startswith("interpreted")  # the failure is remembered
    strict = scara_sym.load(backend="compiled")
    with pytest.raises(compiled.CompileError, match="simulated failure"):
        strict.fk(q)
    assert not list((tmp_path / "compiled").glob("*.tmp-*"))


# -- the native call path (scara_sym.native) ------------------------------------------------------------

FAST_PATHS = ("fk", "jacobian", "mass_matrix", "inverse_dynamics", "forward_dynamics", "link_frames", "coriolis",
              "gravity_torque", "friction_torque", "kinetic_energy", "potential_energy")


@pytest.fixture(scope="module")
def native(comp):
    """The compiled robot with its native call path (every method called once: built)."""
    s = _states(1, 3)
    for method in FAST_PATHS:
        _call(comp, method, s, 0)
    if comp.calls["fk"].native is None:
        pytest.skip(f"no native call path here: {comp.backend}")
    return comp


def test_native_path_is_used_and_matches_the_casadi_calls(native, interp):
    """Every method's single call and batch through the C extension: bit for bit the compiled
    Function's own casadi call, to round-off the plain SX Function call (the interpreter)."""
    s = _states(40, 11)
    for method in FAST_PATHS:
        ff = native.calls[method]
        assert ff.native is not None and ff.call is ff.native, method
        single = ff.engine_object.single
        args = METHOD_ARGS[method].split()
        batch = _call(native, method, s)
        for i in range(0, 40, 7):
            xs = [s[a][i] for a in args]
            ours = _call(native, method, s, i)
            raw = single(*xs)  # the compiled Function's casadi call: row-major outputs, then CHECK
            raw = raw if isinstance(raw, tuple) else (raw,)
            plain = native.functions[method](*xs)
            plain = plain if isinstance(plain, tuple) else (plain,)
            parts = ours if method == "link_frames" else [ours]
            for got, r, p in zip(parts, raw, plain):
                got = np.asarray(got)
                np.testing.assert_array_equal(got.reshape(-1), r.nonzeros(), err_msg=method)  # row-major already
                np.testing.assert_allclose(got, np.array(p).reshape(got.shape), rtol=1e-13, atol=1e-13, err_msg=method)
            np.testing.assert_array_equal(batch[i], ours, err_msg=method)  # a batch row = the single call
            np.testing.assert_allclose(ours, _call(interp, method, s, i), rtol=1e-13, atol=1e-13, err_msg=method)


def test_native_batch_equals_the_chunked_engine(native):
    s = _states(K + 77, 5)
    for method in ("inverse_dynamics", "fk", "kinetic_energy", "link_frames"):
        ff = native.calls[method]
        arrays = [np.ascontiguousarray(s[a]) for a in METHOD_ARGS[method].split()]
        ours, theirs = ff.call(*arrays), ff._batch(arrays, len(arrays[0]))
        for a, b in zip(ours if isinstance(ours, tuple) else [ours], theirs if isinstance(theirs, tuple) else [theirs]):
            np.testing.assert_array_equal(a, b, err_msg=method)
        np.testing.assert_array_equal(ff.batch(*arrays)[0] if isinstance(ours, tuple) else ff.batch(*arrays),
                                      ours[0] if isinstance(ours, tuple) else ours)


def test_native_path_takes_other_arrays_the_python_way(native):
    """Strided, read-only, integer, list, big-endian and subclass inputs give the numbers of a plain
    float64 vector (the C path copies a strided vector; the rest go through the Python call)."""
    q = np.array([0.3, -0.7, 0.12, 1.1])
    want = native.mass_matrix(q)
    wide = np.zeros(8)
    wide[::2] = q
    ro = q.copy()
    ro.setflags(write=False)
    for x in (wide[::2], q[::-1][::-1], ro, q.tolist(), tuple(q), q.astype(">f8")):
        np.testing.assert_array_equal(native.mass_matrix(x), want)
    np.testing.assert_array_equal(native.mass_matrix(np.array([1, 0, 0, 2])), native.mass_matrix([1.0, 0, 0, 2.0]))
    assert native.kinetic_energy(q, q) == pytest.approx(0.5 * q @ want @ q, rel=1e-13)
    assert type(native.potential_energy(q)) is float
    # strided batch rows, and a Fortran-ordered batch: the Python call makes them contiguous
    Q = np.asfortranarray(np.tile(q, (5, 1)))
    np.testing.assert_array_equal(native.mass_matrix(Q), np.broadcast_to(want, (5, 4, 4)))
    np.testing.assert_array_equal(native.mass_matrix(np.tile(np.repeat(q, 2), (5, 1))[:, ::2]), np.broadcast_to(want, (5, 4, 4)))
    assert native.mass_matrix(np.zeros((0, 4))).shape == (0, 4, 4)
    with pytest.raises(scara_sym.InputError, match="expected 3 arguments"):
        native.calls["inverse_dynamics"].call(q, q)
    with pytest.raises(scara_sym.InputError, match=r"must have shape \(4,\) or \(N, 4\), got shape \(5,\)"):
        native.fk(np.zeros(5))


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_native_path_refuses_every_non_finite_input_element(native, value):
    """NaN / inf anywhere in any input of any fast path: the clear error naming the argument and
    element (also q1 of the torques, which the SCARA's torques do not depend on), single and batch."""
    z = np.array([0.3, -0.7, 0.12, 1.1])
    for method in FAST_PATHS:
        args = native.calls[method].in_names
        for a, name in enumerate(args):
            for e in range(4):
                xs = [z.copy() for _ in args]
                xs[a][e] = value
                with pytest.raises(scara_sym.InputError, match=rf"{method}: argument '{name}' is not finite at element {e}"):
                    getattr(native, method)(*xs)
            X = [np.tile(z, (9, 1)) for _ in args]
            X[a][6, 2] = value
            with pytest.raises(scara_sym.InputError, match=rf"argument '{name}' is not finite at sample 6, element 2"):
                getattr(native, method)(*X)
    np.testing.assert_array_equal(native.inverse_dynamics(z, z, z), native.inverse_dynamics(*(z.copy(),) * 3))


def test_without_the_native_path_the_buffers_are_used(monkeypatch, interp):
    backend = compiled.select_backend("compiled")
    plain = compiled.CompiledBackend(backend.compiler, backend.folder, strict=True, native=False)
    robot = scara_sym.load(backend=plain)
    q = np.array([0.3, -0.7, 0.12, 1.1])
    np.testing.assert_allclose(robot.inverse_dynamics(q, q, q), interp.inverse_dynamics(q, q, q), rtol=1e-13)
    ff = robot.calls["inverse_dynamics"]
    assert ff.engine == "compiled" and ff.native is None
    assert "no native call path (left out (native=False))" in robot.backend
    with pytest.raises(scara_sym.InputError, match=r"argument 'q' is not finite at element 0"):
        robot.inverse_dynamics([np.nan, 0, 0, 0], q, q)


def test_ik_of_one_pose_through_its_compiled_function(native):
    """robot.ik(T) of one 4x4 pose (pose_ik: the generated ik behind the pose checks): the first of
    ik_all; non-finite entries anywhere in T, bad poses and q_ref take the explaining paths."""
    rng = np.random.default_rng(4)
    Q = rng.uniform(native.qlim[:, 0], native.qlim[:, 1], (60, 4))
    for T in native.fk(Q):
        np.testing.assert_allclose(native.ik(T), native.ik_all(T)[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(native.fk(native.ik(T)), T, rtol=0, atol=1e-12)
    assert native.closed_form_ik._pose_ik.native is not None
    T = native.fk(Q[0])
    for i in range(16):
        for value in (np.nan, np.inf):
            bad = T.copy()
            bad.flat[i] = value
            with pytest.raises(scara_sym.InputError, match="pose has non-finite entries"):
                native.ik(bad)
    tilted = T.copy()
    tilted[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    with pytest.raises(scara_sym.UnreachableError, match="tilted"):
        native.ik(tilted)
    far = T.copy()
    far[0, 3] = 5.0
    with pytest.raises(scara_sym.UnreachableError, match="exceeds r_max"):
        native.ik(far)


def test_a_robot_and_its_native_calls_are_freed(native):
    """The native call refers to its FastFunction weakly: a Robot made and dropped (with_params in a
    sweep) is garbage, not kept alive by the C objects."""
    import gc
    import weakref

    other = native.with_params(m_4=native.params[native.param_names.index("m_4")] + 0.5)
    q = np.array([0.3, -0.7, 0.12, 1.1])
    other.inverse_dynamics(q, q, q)
    other.ik(other.fk(q))
    assert other.calls["inverse_dynamics"].native is not None
    refs = [weakref.ref(other), weakref.ref(other.calls["inverse_dynamics"]),
            weakref.ref(other.closed_form_ik._pose_ik)]
    del other
    gc.collect()
    assert [r() for r in refs] == [None, None, None]
