"""A batch kernel for a compiled Function: its arithmetic over many points at once, in SIMD lanes.

CasADi's generated C evaluates one point per call; a batch of N points (scara_sym.native) used to
call it N times. Each call pays the `arg[i] ? arg[i][j] : 0` input reads, the `res[j] != 0` output
tests and one scalar instruction per operation. `kernel_source(f, name)` writes C for the same
Function that works on CHUNK points at a time, in passes:

* vector passes: the arithmetic (+, -, *, /, negation, x^2, 2x, 1/x, |x|) on vectors of LANES
  points with the C compiler's vector extensions (GCC and clang; `__attribute__((vector_size))`),
  so that one SSE2 instruction does two points. IEEE arithmetic is lane by lane the scalar
  arithmetic: the same operations on the same operands in the same order give the same bits
  (the library is built with -ffp-contract=off: no fused multiply-add in either);
* lane passes: everything else (sin, cos, sqrt, atan2, comparisons, ...) point by point, written
  exactly as CasADi's code generator writes it (the same libm calls and CasADi helpers), between the
  vector passes that feed it and those that use it. sin and cos of one angle sit in one loop,
  so the compiler makes them one sincos, as it does in CasADi's scalar code.

Each instruction of CasADi's SX algorithm gets a stage: inputs and constants 0, arithmetic the
highest stage of its operands, a lane operation that too, plus one when an operand is arithmetic
(it must wait for the vector pass). A chunk runs lane pass 0, vector pass 0, lane pass 1, vector
pass 1, ... Values that cross passes live in arrays of CHUNK points; the rest in registers.

The kernel `int <name>(casadi_int N, const casadi_real** arg, casadi_real** res, casadi_real* total)`
takes arg[i] as N rows of input i (C order, (N, size)), writes res[j] as N rows of output j for
every output but the last, sets *total to the sum of the last output (scara_sym._calls'
finiteness scalar CHECK) over the N points, and returns 0. A last, short chunk is the CHUNK points
ending at N: the points it shares with the chunk before are computed again, to the same bits (and
their CHECK counted once). For N < CHUNK it does nothing and returns 1: the caller evaluates f
point by point (scara_sym.native).

A Function with an operation outside OPS (or an MX Function, a non-finite constant, more than
MAX_INSTRUCTIONS instructions) gets no kernel: `kernel_source` returns None and the batch calls the
scalar code per point, as before. `library_source` is the C of a library holding the kernel alone;
scara_sym.compiled builds it (`build_kernel`: its key and checksum cover this source) on the first
large batch, so that single calls and small batches never pay its compile time. A compiler without
GCC's vector extensions fails to build it, and the batch stays point by point.
"""
from __future__ import annotations

import math
import re

import casadi as ca

__all__ = ["CHUNK", "LANES", "OPS", "MAX_INSTRUCTIONS", "kernel_source", "library_source", "kernel_name"]

#: points per chunk (the arrays between passes hold this many values)
CHUNK = 32
#: a Function with more instructions gets no kernel (its build would take seconds: the Puma's
#: regressor has about 4000)
MAX_INSTRUCTIONS = 2500
#: points per vector (SSE2: two doubles; portable to every x86-64 and AArch64)
LANES = 2

# the vector operations: C on vectors (scs_v) of LANES points; each is lane by lane the C CasADi
# writes for one point ((x+y), (x*y), casadi_sq(x) = x*x, (2.*x), (1./x), fabs(x)=clearing the sign bit)
_VECTOR = {
    ca.OP_ADD: "({0}+{1})", ca.OP_SUB: "({0}-{1})", ca.OP_MUL: "({0}*{1})", ca.OP_DIV: "({0}/{1})",
    ca.OP_NEG: "(-{0})", ca.OP_SQ: "({0}*{0})", ca.OP_TWICE: "(scs_two*{0})", ca.OP_INV: "(scs_one/{0})",
    ca.OP_FABS: "scs_abs({0})",
}
# the lane operations: CasADi's C for one point (CodeGenerator), its helpers spelt out as they are
# in C99: casadi_fmin(x, y) is fmin(x, y), casadi_fmax fmax, casadi_sign(x) x<0 ? -1 : x>0 ? 1 : x
_LANE = {
    ca.OP_SIN: "sin({0})", ca.OP_COS: "cos({0})", ca.OP_TAN: "tan({0})", ca.OP_SQRT: "sqrt({0})",
    ca.OP_EXP: "exp({0})", ca.OP_LOG: "log({0})", ca.OP_ASIN: "asin({0})", ca.OP_ACOS: "acos({0})",
    ca.OP_ATAN: "atan({0})", ca.OP_ATAN2: "atan2({0},{1})", ca.OP_POW: "pow({0},{1})",
    ca.OP_FMIN: "fmin({0},{1})", ca.OP_FMAX: "fmax({0},{1})",
    ca.OP_LT: "({0}<{1})", ca.OP_LE: "({0}<={1})", ca.OP_EQ: "({0}=={1})", ca.OP_NE: "({0}!={1})",
    ca.OP_NOT: "(!{0})", ca.OP_AND: "({0}&&{1})", ca.OP_OR: "({0}||{1})", ca.OP_IF_ELSE_ZERO: "({0}?{1}:0)",
    ca.OP_SIGN: "({0}<0 ? -1. : {0}>0 ? 1. : {0})", ca.OP_TANH: "tanh({0})", ca.OP_SINH: "sinh({0})", ca.OP_COSH: "cosh({0})",
}
#: the operations a kernel handles (besides inputs, constants and outputs)
OPS = frozenset(_VECTOR) | frozenset(_LANE)

_IN, _CONST, _OUT = ca.OP_INPUT, ca.OP_CONST, ca.OP_OUTPUT
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,80}")

_PRELUDE = f"""/* scara_sym.batch_kernel: the arithmetic of {LANES} points per vector (GCC / clang vector extensions) */
#include <math.h>
#include <string.h>
typedef double casadi_real;
typedef long long int casadi_int;
typedef double scs_v __attribute__((vector_size({8 * LANES})));
typedef long long scs_m __attribute__((vector_size({8 * LANES})));
static const scs_v scs_two = {{{", ".join(["2."] * LANES)}}};
static const scs_v scs_one = {{{", ".join(["1."] * LANES)}}};
static inline scs_v scs_abs(scs_v x) {{
  const scs_m keep = {{{", ".join(["0x7fffffffffffffffLL"] * LANES)}}};
  return (scs_v)((scs_m)x & keep);
}}
static inline scs_v scs_load(const casadi_real* p) {{ scs_v v; memcpy(&v, p, sizeof v); return v; }}
static inline void scs_store(casadi_real* p, scs_v v) {{ memcpy(p, &v, sizeof v); }}
"""


def kernel_name(name: str) -> str:
    """The C name of the batch kernel of the Function `name` (as compiled by scara_sym.compiled)."""
    return f"scara_sym_{name}_batch"


def _literal(x: float) -> str:
    return f"({float(x).hex()})"


class _Program:
    """The SX algorithm of f as stages and passes."""

    def __init__(self, f: ca.Function):
        self.n = f.n_instructions()
        self.op = [f.instruction_id(k) for k in range(self.n)]
        self.args: list[list[int]] = []  # operands: the instructions that produced them
        self.extra: list = []  # input: (index, nz); output: (index, nz); const: value
        self.stage: list[int] = []
        self.vector: list[bool] = []  # computed in a vector pass (arithmetic, outputs)
        producer: dict[int, int] = {}  # work slot -> the instruction that last wrote it
        for k in range(self.n):
            op, ins, outs = self.op[k], f.instruction_input(k), f.instruction_output(k)
            if op == _IN:
                args, extra = [], tuple(ins)
            elif op == _CONST:
                args, extra = [], f.instruction_constant(k)
                if not math.isfinite(extra):
                    raise _NoKernel
            elif op == _OUT:
                args, extra = [producer[ins[0]]], tuple(outs)
            elif op in OPS:
                args, extra = [producer[w] for w in ins], None
            else:
                raise _NoKernel
            self.args.append(args)
            self.extra.append(extra)
            vec = op in _VECTOR or op == _OUT
            if op in (_IN, _CONST):
                stage = 0
            elif vec:
                stage = max(self.stage[a] for a in args)
            else:  # a lane operation: after the vector pass of any arithmetic operand
                stage = max(self.stage[a] + (1 if self.vector[a] else 0) for a in args)
            self.stage.append(stage)
            self.vector.append(vec)
            if op != _OUT:
                producer[outs[0]] = k
        self.stages = max(self.stage, default=0) + 1
        # values kept in chunk arrays: lane results, and arithmetic used in a later pass or by a lane op
        self.kept = set()
        for k in range(self.n):
            for a in self.args[k]:
                if self.op[a] in (_IN, _CONST):
                    continue
                if not self.vector[a] or not self.vector[k] or self.stage[a] != self.stage[k]:
                    self.kept.add(a)


class _NoKernel(Exception):
    pass


def kernel_source(f: ca.Function, name: str) -> str | None:
    """C of the batch kernel `kernel_name(name)` (and its chunk function) for the SX Function f
    (dense inputs and outputs; its last output the finiteness scalar), after the prelude of
    `library_source`; None when f has an operation the kernel does not handle (OPS), more than
    MAX_INSTRUCTIONS instructions, or is no SXFunction, or `name` is no C identifier."""
    if (not f.is_a("SXFunction") or f.n_in() < 1 or f.n_out() < 2 or f.nnz_out(f.n_out() - 1) != 1
            or f.n_instructions() > MAX_INSTRUCTIONS or not _IDENTIFIER.fullmatch(name)
            or not all(f.sparsity_in(i).is_dense() for i in range(f.n_in()))
            or not all(f.sparsity_out(j).is_dense() for j in range(f.n_out()))):
        return None
    try:
        p = _Program(f)
    except _NoKernel:
        return None
    S_in = [f.nnz_in(i) for i in range(f.n_in())]
    S_out = [f.nnz_out(j) for j in range(f.n_out() - 1)]
    check = f.n_out() - 1
    C, W = CHUNK, LANES
    lines = [f"static void scs_chunk_{name}(const casadi_real* const* in, casadi_real* const* out, casadi_real* chk) {{"]
    for i in range(len(S_in)):
        lines.append(f"  const casadi_real* restrict i{i} = in[{i}];")
    for j in range(len(S_out)):
        lines.append(f"  casadi_real* restrict o{j} = out[{j}];")
    lines.append("  int l;")
    for k in sorted(p.kept):
        lines.append(f"  casadi_real t{k}[{C}];")

    def lane_operand(a: int) -> str:
        if p.op[a] == _IN:
            i, nz = p.extra[a]
            return f"i{i}[l*{S_in[i]}+{nz}]"
        if p.op[a] == _CONST:
            return _literal(p.extra[a])
        return f"t{a}[l]"

    for s in range(p.stages):
        lane = [k for k in range(p.n) if p.stage[k] == s and not p.vector[k] and p.op[k] not in (_IN, _CONST)]
        if lane:
            lines.append(f"  for (l = 0; l < {C}; ++l) {{")
            for k in lane:
                lines.append(f"    t{k}[l] = " + _LANE[p.op[k]].format(*[lane_operand(a) for a in p.args[k]]) + ";")
            lines.append("  }")
        vec = [k for k in range(p.n) if p.stage[k] == s and p.vector[k]]
        if not vec:
            continue
        lines.append(f"  for (l = 0; l < {C}; l += {W}) {{")
        ready: set[int] = set()

        def operand(a: int) -> str:
            if a in ready:
                return f"v{a}"
            ready.add(a)
            if p.op[a] == _IN:
                i, nz = p.extra[a]
                lanes = ", ".join(f"i{i}[(l+{m})*{S_in[i]}+{nz}]" for m in range(W))
                lines.append(f"    const scs_v v{a} = {{{lanes}}};")
            elif p.op[a] == _CONST:
                lines.append(f"    const scs_v v{a} = {{{', '.join([_literal(p.extra[a])] * W)}}};")
            else:  # from a lane pass or an earlier vector pass
                lines.append(f"    const scs_v v{a} = scs_load(t{a} + l);")
            return f"v{a}"

        for k in vec:
            if p.op[k] == _OUT:
                src = operand(p.args[k][0])
                j, nz = p.extra[k]
                if j == check:
                    lines.append(f"    scs_store(chk + l, {src});")
                else:
                    lines.extend(f"    o{j}[(l+{m})*{S_out[j]}+{nz}] = {src}[{m}];" for m in range(W))
                continue
            expr = _VECTOR[p.op[k]].format(*[operand(a) for a in p.args[k]])
            lines.append(f"    const scs_v v{k} = {expr};")
            ready.add(k)
            if k in p.kept:
                lines.append(f"    scs_store(t{k} + l, v{k});")
        lines.append("  }")
    lines.append("}")
    n_in, n_out = len(S_in), len(S_out)
    lines += [
        f"int {kernel_name(name)}(casadi_int N, const casadi_real** arg, casadi_real** res, casadi_real* total) {{",
        f"  const casadi_real* in[{n_in}]; casadi_real* out[{n_out}]; casadi_real chk[{C}]; casadi_real acc = 0;",
        "  casadi_int k, start, r;",
        f"  if (N < {C}) return 1;  /* fewer points than a chunk: nothing done (the caller evaluates f per point) */",
        f"  for (k = 0; k < N; k += {C}) {{",
        f"    start = k + {C} <= N ? k : N - {C};  /* a last chunk ends at N, overlapping the one before */",
        *[f"    in[{i}] = arg[{i}] + start*{s};" for i, s in enumerate(S_in)],
        *[f"    out[{j}] = res[{j}] + start*{s};" for j, s in enumerate(S_out)],
        f"    scs_chunk_{name}(in, out, chk);",
        f"    for (r = k - start; r < {C}; ++r) acc += chk[r];  /* each point's CHECK once */",
        "  }",
        "  *total = acc;",
        "  return 0;",
        "}",
        "",
    ]
    return "\n".join(lines)


def library_source(f: ca.Function, name: str) -> str | None:
    """The C source of a library holding only f's batch kernel `kernel_name(name)` (kernel_source
    with its prelude: types, vector helpers), or None when f gets no kernel."""
    kernel = kernel_source(f, name)
    return None if kernel is None else _PRELUDE + "\n" + kernel
