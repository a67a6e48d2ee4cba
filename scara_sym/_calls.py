"""Low-overhead numpy <-> CasADi calls: one configuration through `Function.buffer()`, a batch
through one mapped Function whose buffers point straight at the numpy arrays.

An ordinary `casadi.Function` call from Python spends tens of microseconds converting its
arguments; the arithmetic of a SCARA's inverse dynamics takes a few hundredths of that. A
buffer call skips the conversion, and each FastFunction builds, once, a call specialised to its
number of inputs (closures over the buffers) whose common case (float64 numpy vectors of the
right shape) does a type and shape check, one copy per input, the evaluation, one finiteness
check and one copy out.

The finiteness check is exact and costs one float: the Function evaluated (`checked`) has one
more output, CHECK = sum |x| over every element of every input and output, which is not finite
exactly when some element is not (or when the sum overflows; then the elements are looked at
one by one before anything is raised, so huge finite numbers are no error). Inputs count too:
the SCARA's torques do not depend on q1, and a NaN there must still be refused. A batch sums
CHECK over its points (one numpy reduction) instead of testing every array.

Two engines evaluate (see scara_sym.compiled for how one is chosen):

* interpreted: CasADi's SX virtual machine; a batch of N points is one call of `f.map(N)`;
* compiled: C code built by the system compiler and loaded with `casadi.external`; a batch is
  ceil(N / K) calls of the compiled `f.map(K)` over the numpy arrays in place (a short
  remainder: a few calls of a smaller `f.map(k)`; the last chunk padded by repeating the last
  point), never a Python loop over points. Single calls use the compiled f from the same
  library, so single and batch results agree bit for bit.

With the native call path (scara_sym.native) a batch is one C call instead; from
compiled.KERNEL_POINTS points on it builds, once, the Function's batch kernel
(scara_sym.batch_kernel), which does the arithmetic of two points per SIMD instruction.

Every evaluation of a buffer is preceded by setting all its input and output pointers, and
between calls the compiled maps' buffers point at memory of their own (a buffer keeps raw
pointers; the caller's arrays may be freed).

CasADi stores matrices column-major; the Function evaluated is f with its matrix outputs
transposed (`row_major`, inside `checked`), whose nonzeros are the row-major (numpy C order)
entries of f's outputs, so no output is transposed in numpy.
"""
from __future__ import annotations

import math
import weakref
from functools import partial

import casadi as ca
import numpy as np

from .errors import InputError
from .native import MAX_IN, MAX_OUT

_ND = np.ndarray
_F64 = np.dtype(np.float64)
_NA = object()  # an argument not given


def row_major(f: ca.Function) -> ca.Function:
    """f with each matrix output transposed: the same arithmetic, its nonzeros in row-major order."""
    if all(f.size2_out(i) == 1 for i in range(f.n_out())):
        return f
    ins = f.sx_in() if f.is_a("SXFunction") else f.mx_in()
    outs = f.call(ins)
    return ca.Function(f.name(), ins, [o.T for o in outs], f.name_in(), f.name_out())


#: the name of the output `checked` adds
CHECK = "finite_check"


def checked(f: ca.Function) -> ca.Function:
    """row_major(f) with one more output, CHECK = sum |x| over every element x of every input and
    output: not finite exactly when some element is not (or when the sum overflows, which the
    caller tells apart by looking at the elements). One scalar to test instead of every array,
    so that a NaN in an input the outputs do not depend on (q1 of the SCARA's torques) is still
    seen. Terms are |x|, never x: no sign, so no term can cancel another when CasADi simplifies
    the sum (x + (-x) would fold to 0 and hide a NaN); the other outputs' arithmetic is f's."""
    g = row_major(f)
    ins = g.sx_in() if g.is_a("SXFunction") else g.mx_in()
    outs = g.call(ins)
    terms = ca.vertsplit(ca.fabs(ca.vertcat(*[ca.vec(x) for x in [*ins, *outs]])))
    while len(terms) > 1:  # pairwise: a chain of additions log2(n) long, not n (latency in a batch)
        terms = [a + b for a, b in zip(terms[::2], terms[1::2])] + terms[len(terms) & ~1:]
    total = terms[0]
    return ca.Function(f.name(), ins, [*outs, total], g.name_in(), [*g.name_out(), CHECK])


def _vector(a, shape):
    """a as a float64 array of `shape` if it is one already or a list / tuple of that shape, else None."""
    t = type(a)
    if t is _ND:
        return a if a.dtype == _F64 and a.shape == shape else None
    if t is list or t is tuple:
        try:
            arr = np.asarray(a, dtype=float)
        except (ValueError, TypeError):
            return None
        return arr if arr.shape == shape else None
    return None


def _as_input(name: str, fname: str, a, size: int) -> tuple[np.ndarray, bool]:
    """(array, is_batch) after checking the shape: (size,) or (N, size); scalars never broadcast."""
    try:
        arr = np.asarray(a, dtype=float)
    except (ValueError, TypeError) as e:
        raise InputError(f"{fname}: argument '{name}' must be numbers of shape ({size},) or (N, {size}) ({e})") from None
    if arr.ndim == 1 and arr.shape[0] == size:
        return arr, False
    if arr.ndim == 2 and arr.shape[1] == size:
        return np.ascontiguousarray(arr), True
    raise InputError(f"{fname}: argument '{name}' must have shape ({size},) or (N, {size}), got shape {arr.shape}")


def _check_finite_inputs(fname: str, names, arrays) -> None:
    for name, arr in zip(names, arrays):
        if np.isfinite(arr).all():
            continue
        idx = np.argwhere(~np.isfinite(arr))[0]
        where = f"sample {idx[0]}, element {idx[1]}" if arr.ndim == 2 else f"element {idx[0]}"
        raise InputError(f"{fname}: argument '{name}' is not finite at {where} (value {float(arr[tuple(idx)])})")


def _fallback(ref):
    """The native call's fallback: the Python call of the FastFunction `ref` refers to. Weakly: the
    native call (a C object the garbage collector cannot look into) must not keep its FastFunction
    alive, or a Robot and its FastFunctions would never be freed."""
    def fallback(*args):
        ff = ref()
        if ff is None:
            raise InputError("this call's FastFunction no longer exists")
        return ff._python(*args)
    return fallback


def _kernel_builder(ref):
    """What the native call asks, once, on its first batch of backend.kernel_points points: the
    address of the batch kernel (scara_sym.batch_kernel) of the FastFunction `ref` refers to, 0
    for none. Weakly, as `_fallback`."""
    def build() -> int:
        ff = ref()
        if ff is None or ff._engine is None or ff._engine.kind != "compiled":
            return 0
        address = ff._backend.kernel(ff._rm) or 0
        ff._engine.kernel = address
        return address
    return build


# -------------------------------------------------------------------------------------------------
# engines: a Function for one configuration, and a way to run a batch

class _Interpreted:
    """The SX virtual machine: one configuration through f, a batch of N through f.map(N)."""

    kind = "interpreted"

    def __init__(self, f: ca.Function):
        self.single = f
        self._maps: dict[int, ca.Function] = {}

    def run(self, arrays, N: int, out_sizes) -> list[np.ndarray]:
        fm = self._maps.get(N)
        if fm is None:
            fm = self.single.map(N, "serial")
            if len(self._maps) >= 16:
                self._maps.pop(next(iter(self._maps)))
            self._maps[N] = fm
        # a buffer for this call only (a few us): no buffer outlives the arrays it points at
        buf, trig = fm.buffer()
        outs = [np.empty((N, sz)) for sz in out_sizes]
        for i, a in enumerate(arrays):
            buf.set_arg(i, memoryview(a.reshape(-1)))
        for j, o in enumerate(outs):
            buf.set_res(j, memoryview(o.reshape(-1)))
        trig()
        return outs


class _Chunked:
    """Compiled code: one configuration through the compiled f; a batch of N points through the
    compiled maps of f over chunks of K points (and, for a short remainder, of k points), with
    the numpy arrays in place: ceil(N / K) calls of f.map(K) in general; a remainder of at
    most TAIL_CALLS * k points takes ceil(rest / k) calls of f.map(k) instead of one mostly
    padded call of f.map(K). The last chunk of a batch goes through preallocated padded inputs
    (the last point repeated); its padding is dropped from the outputs."""

    kind = "compiled"
    TAIL_CALLS = 6

    def __init__(self, single: ca.Function, maps, in_sizes, out_sizes, entry=None):
        """maps: [(K, compiled f.map(K)), (k, compiled f.map(k))] (the second optional), K > k;
        entry: (address, memory) of f's C function for scara_sym.native, or None."""
        self.single = single
        self.entry = entry
        #: the address of f's batch kernel (scara_sym.batch_kernel) once the native path has built
        #: it (its first batch of backend.kernel_points points), 0 when f has none; None before
        self.kernel = None
        maps = sorted(maps, key=lambda m: -m[0])
        self.sizes = [size for size, _ in maps]
        self.maps = [fm for _, fm in maps]
        self.buffers = [fm.buffer() for fm in self.maps]
        K = self.sizes[0]
        self._pads = [np.zeros((K, s)) for s in in_sizes]
        spare = [np.zeros(K * sz) for sz in out_sizes]
        # per map: its padded inputs, and outputs of the engine's own to point at between calls
        self._pad_views = [[memoryview(p[:size].reshape(-1)) for p in self._pads] for size in self.sizes]
        self._spare_views = [[memoryview(o[:size * sz]) for o, sz in zip(spare, out_sizes)] for size in self.sizes]
        for which in range(len(self.buffers)):
            self._park(which)

    def _park(self, which: int) -> None:
        """Point a map's buffer at memory of the engine's own, so that it never keeps pointers
        into a caller's arrays (which may be freed) between calls."""
        buf = self.buffers[which][0]
        for i, m in enumerate(self._pad_views[which]):
            buf.set_arg(i, m)
        for j, m in enumerate(self._spare_views[which]):
            buf.set_res(j, m)

    def plan(self, N: int) -> list[tuple[int, int]]:
        """The calls for N points: (which map, first point), in order."""
        K = self.sizes[0]
        full, rest = divmod(N, K)
        calls = [(0, c * K) for c in range(full)]
        if rest:
            start = full * K
            if len(self.sizes) > 1 and -(-rest // self.sizes[1]) <= self.TAIL_CALLS:
                k = self.sizes[1]
                calls += [(1, start + j * k) for j in range(-(-rest // k))]
            else:
                calls.append((0, start))
        return calls

    def run(self, arrays, N: int, out_sizes) -> list[np.ndarray]:
        calls = self.plan(N)
        last_map, last_start = calls[-1]
        rows = last_start + self.sizes[last_map]  # N plus the padding of the last chunk
        outs = [np.empty((rows, sz)) for sz in out_sizes]
        ins = [(memoryview(a.reshape(-1)), a.shape[1]) for a in arrays]
        res = [(memoryview(o.reshape(-1)), sz) for o, sz in zip(outs, out_sizes)]
        try:
            for which, start in calls:
                size = self.sizes[which]
                buf, trig = self.buffers[which]
                stop = start + size
                # every pointer is set right before each evaluation
                if stop <= N:
                    for i, (m, s) in enumerate(ins):
                        buf.set_arg(i, m[start * s:stop * s])
                else:  # the last, partial chunk: padded by repeating the last point
                    n = N - start
                    for i, (a, p, m) in enumerate(zip(arrays, self._pads, self._pad_views[which])):
                        p[:n] = a[start:]
                        p[n:size] = a[N - 1]
                        buf.set_arg(i, m)
                for j, (m, sz) in enumerate(res):
                    buf.set_res(j, m[start * sz:stop * sz])
                trig()
        finally:
            for which in {which for which, _ in (calls[0], calls[-1])}:
                self._park(which)
        return [o[:N] for o in outs]


# -------------------------------------------------------------------------------------------------

class FastFunction:
    """Calls a CasADi Function with numpy arrays, one configuration or a batch (leading axis N).

    Inputs must be vectors (dense columns); outputs come back as float64 arrays of the
    Function's output shape (a 1x1 result a float, an r x 1 one a vector (r,)), or of `shapes`
    when given (one numpy shape per output, e.g. (1, 1) for the mass matrix of a one-joint robot,
    (6, 1) for its Jacobian, () for a float), with a leading N for a batch. Non-finite inputs raise InputError
    naming the argument and element (or sample); results that are not finite raise InputError
    naming the inputs (or the sample), instead of passing NaN on. Scalars never broadcast.

    backend: None or a scara_sym.compiled backend (`select_backend()`); with a compiled backend
    the Function is compiled on its first call. `engine` says what evaluates ("compiled" /
    "interpreted"; None before the first call). Not thread-safe (the buffers are shared); use
    one Robot per thread.
    """

    def __new__(cls, *args, **kwargs):
        # A class of its own per instance: the specialised call is installed as that class's
        # __call__ (a staticmethod), so that calling costs no bound-method or *args layer.
        return super().__new__(type(cls.__name__, (cls,), {"__module__": cls.__module__, "__doc__": cls.__doc__}))

    def __init__(self, f: ca.Function, backend=None, shapes=None):
        self.f = f
        self.name = f.name()
        self.n_in = f.n_in()
        self.in_names = [f.name_in(i) for i in range(f.n_in())]
        self.in_sizes = [f.size1_in(i) for i in range(f.n_in())]
        self.out_shapes = [(f.size1_out(i), f.size2_out(i)) for i in range(f.n_out())]
        for i in range(f.n_in()):
            if f.size2_in(i) != 1 or not f.sparsity_in(i).is_dense():
                raise ValueError(f"{self.name}: input {self.in_names[i]} must be a dense column vector")
        for i in range(f.n_out()):
            if not f.sparsity_out(i).is_dense():
                raise ValueError(f"{self.name}: output {f.name_out(i)} must be dense")
        self._out_sizes = [r * c for r, c in self.out_shapes]
        if shapes is None:
            shapes = [() if r * c == 1 else (r,) if c == 1 else (r, c) for r, c in self.out_shapes]
        shapes = [tuple(int(k) for k in s) for s in shapes]
        if len(shapes) != len(self.out_shapes) or any(math.prod(s) != sz for s, sz in zip(shapes, self._out_sizes)):
            raise ValueError(f"{self.name}: shapes {shapes} do not fit the outputs {self.out_shapes}")
        self.shapes = shapes
        self._rm = checked(f)  # what the engines evaluate: the outputs row-major, then CHECK
        self._eng_sizes = [*self._out_sizes, 1]
        # one block: the inputs, the outputs, then CHECK
        sizes = self.in_sizes + self._eng_sizes
        self._block = np.zeros(sum(sizes))
        offsets = np.cumsum([0] + sizes).tolist()
        views = [self._block[a:b] for a, b in zip(offsets[:-1], offsets[1:])]
        self._in, self._out, self._check = views[:self.n_in], views[self.n_in:-1], views[-1]
        self._takes = []
        for o, shape in zip(self._out, self.shapes):
            if len(shape) > 1:
                self._takes.append(o.reshape(shape).copy)  # row-major already (row_major(f))
            elif shape:
                self._takes.append(o.copy)
            else:
                self._takes.append(partial(o.__getitem__, 0))
        self._backend = backend
        self._engine = None
        self._buf = None  # keeps the single-call FunctionBuffer alive
        self.native = None  # the C call of scara_sym.native (a compiled engine with a native call path)
        self.call = self._first_call  # what calling this FastFunction runs (native, else the Python call)
        if backend is None or backend.kind == "interpreted":
            self._use(_Interpreted(self._rm))
        else:
            backend.register(self)
            type(self).__call__ = staticmethod(self._first_call)

    @property
    def engine(self) -> str | None:
        """Which engine evaluates this Function: "compiled", "interpreted", or None (not built yet)."""
        return None if self._engine is None else self._engine.kind

    @property
    def engine_object(self):
        """The engine itself, for inspection: `single` (the Function of one point), and for the
        compiled engine `sizes`, `plan(N)` and `buffers` (the mapped Functions' buffer calls)."""
        return self._engine

    def __repr__(self):
        return f"<FastFunction {self.name} ({self.engine or 'not built yet'})>"

    # -- engines ------------------------------------------------------------------------------
    def _materialise(self) -> None:
        built = self._backend.build(self._rm) if self._backend is not None else None
        if self._engine is not None:  # building failed and the backend switched us over meanwhile
            return
        if built is None:
            self._use(_Interpreted(self._rm))
        else:
            self._use(_Chunked(built.single, built.maps, self.in_sizes, self._eng_sizes, built.entry))

    def _use_interpreter(self) -> None:
        """Evaluate with the SX virtual machine from now on (the compiled backend failed)."""
        if self._engine is None or self._engine.kind != "interpreted":
            self._use(_Interpreted(self._rm))

    def _use(self, engine) -> None:
        buf, trig = engine.single.buffer()
        for i, a in enumerate(self._in):
            buf.set_arg(i, memoryview(a))
        for j, o in enumerate([*self._out, self._check]):
            buf.set_res(j, memoryview(o))
        self._buf, self._engine = buf, engine
        self._python = self._specialised(trig)
        self.native = self._native_call(engine)
        self.call = self.native or self._python
        type(self).__call__ = staticmethod(self.call)

    def _native_call(self, engine):
        """The C call of scara_sym.native for a compiled engine (its fallback: the Python call), or None."""
        make = getattr(self._backend, "native", None) if engine.kind == "compiled" else None
        make = make() if make is not None else None
        if make is None or engine.entry is None or self.n_in > MAX_IN or len(self.shapes) >= MAX_OUT:
            return None
        single = engine.single
        address, mem = engine.entry
        return make(address, mem, self.in_sizes, self.shapes,
                    (single.sz_arg(), single.sz_res(), single.sz_iw(), single.sz_w()), _fallback(weakref.ref(self)),
                    _kernel_builder(weakref.ref(self)), int(getattr(self._backend, "kernel_points", 0)))

    def _first_call(self, *args):
        self._materialise()
        return self(*args)

    # -- one configuration --------------------------------------------------------------------
    def _specialised(self, trig):
        """The call for this Function's number of inputs: closures over the buffers.

        The common case (float64 numpy vectors of the right shapes) costs attribute comparisons,
        one `b[...] = a` per input (numpy's fastest copy of a small array), the evaluation, one
        float read and math.isfinite on CHECK (exact: see `checked`) and one copy out."""
        general, diagnose, isfinite = self._general, self._diagnose, math.isfinite
        if type(trig) is partial and len(trig.args) == 1 and not trig.keywords:
            run, arg = trig.func, trig.args[0]  # CasADi's evaluation and its buffer: one call layer less
        else:
            run, arg = (lambda _: trig()), None
        ND, F64, NA, vector = _ND, _F64, _NA, _vector
        block = memoryview(self._block)
        last = len(self._block) - 1  # CHECK
        takes = self._takes
        if len(takes) == 1:
            finish = takes[0]
        else:
            def finish():
                return tuple([t() for t in takes])
        shapes = [(s,) for s in self.in_sizes]
        n = self.n_in

        if n == 1:
            (b0,), (S0,) = self._in, shapes

            def call(a0=NA, *extra):
                if type(a0) is ND and a0.dtype is F64 and a0.shape == S0 and not extra:
                    b0[...] = a0
                else:
                    x0 = vector(a0, S0)
                    if x0 is None or extra:
                        return general((a0, *extra))
                    b0[...] = x0
                run(arg)
                if not isfinite(block[last]):
                    diagnose()
                return finish()
        elif n == 2:
            (b0, b1), (S0, S1) = self._in, shapes

            def call(a0=NA, a1=NA, *extra):
                if (type(a0) is ND and a0.dtype is F64 and a0.shape == S0
                        and type(a1) is ND and a1.dtype is F64 and a1.shape == S1 and not extra):
                    b0[...] = a0
                    b1[...] = a1
                else:
                    x0, x1 = vector(a0, S0), vector(a1, S1)
                    if x0 is None or x1 is None or extra:
                        return general((a0, a1, *extra))
                    b0[...] = x0
                    b1[...] = x1
                run(arg)
                if not isfinite(block[last]):
                    diagnose()
                return finish()
        elif n == 3:
            (b0, b1, b2), (S0, S1, S2) = self._in, shapes

            def call(a0=NA, a1=NA, a2=NA, *extra):
                if (type(a0) is ND and a0.dtype is F64 and a0.shape == S0
                        and type(a1) is ND and a1.dtype is F64 and a1.shape == S1
                        and type(a2) is ND and a2.dtype is F64 and a2.shape == S2 and not extra):
                    b0[...] = a0
                    b1[...] = a1
                    b2[...] = a2
                else:
                    x0, x1, x2 = vector(a0, S0), vector(a1, S1), vector(a2, S2)
                    if x0 is None or x1 is None or x2 is None or extra:
                        return general((a0, a1, a2, *extra))
                    b0[...] = x0
                    b1[...] = x1
                    b2[...] = x2
                run(arg)
                if not isfinite(block[last]):
                    diagnose()
                return finish()
        else:
            bufs = self._in

            def call(*args):
                if len(args) != n:
                    return general(args)
                xs = [vector(a, S) for a, S in zip(args, shapes)]
                if any(x is None for x in xs):
                    return general(args)
                for b, x in zip(bufs, xs):
                    b[...] = x
                run(arg)
                if not isfinite(block[last]):
                    diagnose()
                return finish()
        return call

    def _diagnose(self) -> None:
        """CHECK is not finite: name a non-finite input or result (else the sum only overflowed)."""
        for name, b in zip(self.in_names, self._in):
            bad = np.flatnonzero(~np.isfinite(b))
            if bad.size:
                raise InputError(f"{self.name}: argument '{name}' is not finite at element {bad[0]} "
                                 f"(value {float(b[bad[0]])})")
        if not all(np.isfinite(o).all() for o in self._out):
            raise InputError(f"{self.name}: the result is not finite for finite inputs "
                             + ", ".join(f"{n}={b.tolist()}" for n, b in zip(self.in_names, self._in))
                             + " (a singular configuration?)")

    def _general(self, args):
        """Any arguments: checked, converted, and sent to the single call or to the batch."""
        args = tuple(a for a in args if a is not _NA)
        if len(args) != self.n_in:
            raise InputError(f"{self.name}: expected {self.n_in} arguments ({', '.join(self.in_names)}), "
                             f"got {len(args)}")
        arrays, N = [], None
        for name, a, s in zip(self.in_names, args, self.in_sizes):
            arr, b = _as_input(name, self.name, a, s)
            arrays.append(arr)
            if b:
                if N is not None and arr.shape[0] != N:
                    raise InputError(f"{self.name}: batch arguments disagree on N: " + ", ".join(
                        f"{n} {np.shape(x)}" for n, x in zip(self.in_names, args)))
                N = arr.shape[0]
        if N is None:
            return self(*arrays)
        arrays = [arr if arr.ndim == 2 else np.ascontiguousarray(np.broadcast_to(arr, (N, arr.shape[0])))
                  for arr in arrays]
        return self._batch(arrays, N)

    # -- a batch ------------------------------------------------------------------------------
    def batch(self, *arrays: np.ndarray):
        """Outputs for N configurations at once: inputs (N, size), float64 (made C-contiguous)."""
        if len(arrays) != self.n_in:
            raise InputError(f"{self.name}: expected {self.n_in} arguments ({', '.join(self.in_names)}), "
                             f"got {len(arrays)}")
        arrays = [np.ascontiguousarray(a, dtype=float) for a in arrays]
        for name, a, s in zip(self.in_names, arrays, self.in_sizes):
            if a.ndim != 2 or a.shape[1] != s or a.shape[0] != arrays[0].shape[0]:
                raise InputError(f"{self.name}: batch argument '{name}' must have shape (N, {s}) with one N, "
                                 f"got {', '.join(str(x.shape) for x in arrays)}")
        if self.native is not None:  # its own C loop; anything unusual comes back to _batch via the Python call
            return self.native(*arrays)
        return self._batch(arrays, arrays[0].shape[0])

    def _batch(self, arrays, N: int):
        """The batch of N points: arrays (N, size) C-contiguous float64."""
        if N == 0:
            outs = [np.zeros((0, *shape)) for shape in self.shapes]
            return outs[0] if len(outs) == 1 else tuple(outs)
        if self._engine is None:
            self._materialise()
        *outs, check = self._engine.run(arrays, N, self._eng_sizes)
        if not math.isfinite(float(np.add.reduce(check, axis=None))):
            self._diagnose_batch(arrays, outs)
        result = [o if len(shape) == 1 else o.reshape(N, *shape) for o, shape in zip(outs, self.shapes)]
        return result[0] if len(result) == 1 else tuple(result)

    def _diagnose_batch(self, arrays, outs) -> None:
        """The sum of CHECK over the batch is not finite: name the first non-finite input (argument,
        sample, element), else the first sample with a non-finite result (else it only overflowed)."""
        _check_finite_inputs(self.name, self.in_names, arrays)
        for o in outs:
            if not np.isfinite(o).all():
                bad = int(np.argwhere(~np.isfinite(o))[0][0])
                raise InputError(f"{self.name}: the result is not finite at sample {bad} for finite inputs "
                                 + ", ".join(f"{n}={a[bad].tolist()}" for n, a in zip(self.in_names, arrays)))
