"""The batch kernel (scara_sym.batch_kernel): a Function's arithmetic in SIMD lanes, lane operations
point by point, called once per batch by the native path. Checked against CasADi's own compiled
scalar code, one point per call, bit for bit, for every operation the kernel handles, chains of
passes, and batch sizes around the chunk; and to round-off against CasADi's interpreter."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import scara_sym
from scara_sym import batch_kernel, compiled
from scara_sym._calls import FastFunction
from scara_sym.errors import InputError

from conftest import have_compiler

pytestmark = pytest.mark.skipif(not have_compiler(), reason="no working C compiler")

C = batch_kernel.CHUNK
SIZES = (1, 2, C - 1, C, C + 1, 2 * C - 1, 2 * C + 5)


def _every_op():
    """A Function of x (3,), y (2,) using every operation of batch_kernel.OPS, with passes chained:
    lane results feeding arithmetic feeding lane operations again (atan2 of a sqrt of a sum, ...)."""
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2)
    a, b, c = x[0], x[1], x[2]
    u, v = y[0], y[1]
    r = a * a + b * b + 1  # > 0
    t = ca.sin(a) * ca.cos(a) + ca.cos(a + b)  # sin and cos of one angle, and of a sum
    outs = [
        a + b, a - u, a * v, a / r, -c, c ** 2, 2 * c, 1 / r, ca.fabs(b - u),
        t, ca.tan(0.3 * a), ca.sqrt(r), ca.exp(0.1 * b), ca.log(r), ca.asin(0.5 * ca.sin(c)),
        ca.acos(0.5 * ca.cos(c)), ca.atan(b), ca.atan2(ca.sqrt(r) - 1, u), ca.power(r, v),
        ca.fmin(a, u), ca.fmax(b, v), a < u, a <= b, ca.fmin(a, u) == a, b != u, ca.logic_not(a < 0),
        ca.logic_and(a < 0, u > 0), ca.logic_or(a < 0, v > 0), ca.if_else(a < b, u, 0), ca.sign(b),
        ca.tanh(a), ca.sinh(0.5 * b), ca.cosh(0.5 * c), ca.atan2(ca.sin(t) + 2, ca.cos(t * u) + 2) * r,
    ]
    f = ca.Function("every_op", [x, y], [ca.vertcat(*outs[:20]), ca.vertcat(*outs[20:])], ["x", "y"], ["p", "q"])
    return f


@pytest.fixture(scope="module")
def backend():
    """The compiled backend, building kernels from batches of 2 * CHUNK points on."""
    default = compiled.select_backend("compiled")
    return compiled.CompiledBackend(default.compiler, default.folder, strict=True, kernel_points=2 * C)


@pytest.fixture(scope="module")
def every_op(backend):
    ff = FastFunction(_every_op(), backend)
    ff(np.zeros(3), np.ones(2))  # built
    if ff.native is None:
        pytest.skip(f"no native call path here: {backend.native_missing}")
    ff.batch(*_points(C, 0))
    assert ff.engine_object.kernel is None  # a batch below kernel_points builds no kernel
    ff.batch(*_points(2 * C, 0))
    return ff


def _points(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2, 2, (n, 3)), rng.uniform(-2, 2, (n, 2))


def test_every_operation_is_used_and_the_kernel_is_built(every_op):
    f = every_op._rm
    used = {f.instruction_id(k) for k in range(f.n_instructions())}
    assert batch_kernel.OPS <= used, sorted(batch_kernel.OPS - used)
    assert every_op.engine_object.kernel


@pytest.mark.parametrize("n", SIZES)
def test_kernel_batch_equals_casadis_scalar_code_bit_for_bit(every_op, n):
    X, Y = _points(n, n)
    P, Q = every_op.batch(X, Y)
    single = every_op.engine_object.single  # CasADi's compiled C of one point: outputs row-major, then CHECK
    plain = every_op.f
    for k in range(n):
        p, q, check = single(X[k], Y[k])
        np.testing.assert_array_equal(P[k], p.nonzeros())
        np.testing.assert_array_equal(Q[k], q.nonzeros())
        np.testing.assert_allclose(P[k], np.array(plain(X[k], Y[k])[0]).ravel(), rtol=1e-13, atol=1e-13)
        ours = every_op(X[k], Y[k])
        np.testing.assert_array_equal(ours[0], P[k])
        np.testing.assert_array_equal(ours[1], Q[k])


def test_kernel_batch_refuses_a_non_finite_point_by_name(every_op):
    X, Y = _points(2 * C + 3, 1)
    Y[2 * C + 1, 1] = np.nan  # in the last chunk, which overlaps the one before
    with pytest.raises(InputError, match=r"argument 'y' is not finite at sample 65, element 1"):
        every_op.batch(X, Y)
    X[5, 0] = np.inf
    with pytest.raises(InputError, match=r"argument 'x' is not finite at sample 5, element 0"):
        every_op.batch(X, Y)


def test_a_function_with_another_operation_gets_no_kernel_and_still_batches(backend):
    x = ca.SX.sym("x", 2)
    f = ca.Function("floored", [x], [ca.vertcat(ca.floor(x[0]) * x[1], ca.sin(x[1]))], ["x"], ["y"])
    ff = FastFunction(f, backend)
    ff(np.zeros(2))
    assert batch_kernel.kernel_source(ff._rm, "floored") is None
    X = _points(2 * C + 3, 4)[0][:, :2].copy()
    Y = ff.batch(X)
    assert ff.engine_object.kernel == 0  # asked for, none
    for k in range(len(X)):
        np.testing.assert_array_equal(Y[k], ff(X[k]))


def test_the_robots_large_batches_run_in_kernels():
    robot = scara_sym.load()
    if "compiled" not in robot.backend:
        pytest.skip(robot.backend)
    rng = np.random.default_rng(7)
    N = compiled.KERNEL_POINTS + 7  # the last chunk overlaps the one before
    X = [rng.uniform(-3, 3, (N, robot.n)) for _ in range(3)]
    rows = [*range(0, N, 97), *range(N - C - 2, N)]
    for name in ("fk", "jacobian", "mass_matrix", "inverse_dynamics", "forward_dynamics"):
        ff = robot.calls[name]
        ff(*[x[0] for x in X[:ff.n_in]])
        if ff.native is None:
            pytest.skip(robot.backend)
        batch = getattr(robot, name)(*X[:ff.n_in])
        assert ff.engine_object.kernel, name
        for k in rows:  # a batch row = the single call (CasADi's scalar C), bit for bit
            np.testing.assert_array_equal(batch[k], getattr(robot, name)(*[x[k] for x in X[:ff.n_in]]), err_msg=name)


def test_a_damaged_kernel_library_is_not_loaded_but_rebuilt(monkeypatch, tmp_path, backend):
    f = FastFunction(_every_op(), None)._rm
    monkeypatch.setattr(compiled, "_KERNELS", {})
    first = compiled.build_kernel(f, backend.compiler, tmp_path)
    (lib,) = (tmp_path / "kernel").glob("*.so")
    data = bytearray(lib.read_bytes())
    data[len(data) // 2] ^= 0xFF
    lib.unlink()  # a new file: the loaded library's pages stay as they are
    lib.write_bytes(bytes(data))
    monkeypatch.setattr(compiled, "_KERNELS", {})
    with pytest.warns(compiled.CacheWarning, match="does not match"):
        again = compiled.build_kernel(f, backend.compiler, tmp_path)
    assert first and again
    (rebuilt,) = (tmp_path / "kernel").glob("*.so")
    assert rebuilt.name == lib.name and rebuilt.read_bytes() != bytes(data)


def test_no_kernel_for_what_it_cannot_take():
    x = ca.SX.sym("x", 2)
    ok = FastFunction(ca.Function("ok", [x], [x * 2]), None)._rm
    assert batch_kernel.kernel_source(ok, "ok") is not None
    assert batch_kernel.kernel_source(ok, "no; C") is None  # the name goes into C identifiers
    sparse = ca.Function("sparse", [x], [ca.vertcat(x[0], ca.SX(1, 1)), ca.fabs(x[0])])
    assert batch_kernel.kernel_source(sparse, "sparse") is None  # a structural zero in an output
    assert batch_kernel.kernel_source(ca.Function("mx", [ca.MX.sym("y", 2)], [ca.MX.sym("y", 2) * 0, 1]), "mx") is None
