"""Embedded C: the numeric CasADi Functions as one C99 library with a documented interface, test
vectors computed at derivation time, a self-test and an example.

    info = write_embedded_c(funcs, folder, spec.name, header_comment, spec)

Files written into `folder` for robot <name>:
    <name>_embedded.h          the interface: every function's inputs and outputs with shapes, layout and
                               units, work sizes as compile-time constants, joint limits
    <name>_embedded.c          CasADi's code of each Function (renamed <name>_<fn>), then the wrappers
                               <name>_<fn>_eval(...) and <name>_<fn>_eval_work(..., iw, w)
    <name>_example.c           a small main: calls a few functions on one state and prints the results
    <name>_selftest.c          a main that checks every function against the test vectors; exit 0 = agreement
    <name>_test_vectors.h      inputs and the Python-side outputs as C arrays (included by the self-test)
    <name>_test_vectors.json   the same numbers, for other languages and tools

The C is CasADi's code generator with options for embedded use (EMBEDDED_OPTIONS): no memory
objects (`with_mem`), no DLL decorations, helpers static, `int` indices, locals on the stack
(`avoid_stack=False`: inverse dynamics 14 ns instead of 23 ns with the work vector on gcc -O2; the
locals of each function are listed in the header). Nothing allocates; the library holds no
mutable static state, so every function is re-entrant and thread-safe. Two touches make CasADi's
code compile warning-free under -Wall -Wextra -Wmissing-prototypes on any compiler: `(void)` casts of
the parameters its functions take without using (iw, w, mem), checked to land once per function,
and declarations of the functions it exports, read from its definitions.

Output is deterministic: the Functions in the order given, a fixed seed, floats printed with repr
(exact round trip).
The test vectors' outputs come from CasADi's evaluation with the platform's libm, so a libm
that rounds sin/cos differently in the last bit gives different last digits.
"""
from __future__ import annotations

import json
import math
import re
import textwrap
from pathlib import Path

import casadi as ca
import numpy as np

from scara_sym.errors import DerivationError

from . import quantities

#: CasADi CodeGenerator options of the embedded C (prefix set per robot)
EMBEDDED_OPTIONS = {
    "with_header": False,   # the interface header is ours, with shapes and units
    "with_mem": False,      # plain functions: no casadi/mem.h, no memory objects
    "with_export": False,   # linked statically: no DLL export decorations
    "static_aux": True,     # CasADi's helpers (casadi_sq, ...) static: only documented names are exported
    "casadi_int": "int",
    "casadi_real": "double",
    "avoid_stack": False,   # intermediate values as locals (registers/stack), not in the work vector w
    "mex": False,
    "main": False,
    "cpp": False,
    "indent": 2,
    "verbose": False,
}
#: flags the test compiles the library, self-test and example with
TEST_CFLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wmissing-prototypes", "-Wstrict-prototypes",
               "-Wshadow", "-O2")
#: tolerance of the self-test: |C - Python| <= TOLERANCE * (largest |entry| of that output)
TOLERANCE = 1e-12
TEST_COUNT = 8
TEST_SEED = 0

_FUNC_SIGNATURE = ("(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {\n")
_UNUSED = "  (void)arg; (void)res; (void)iw; (void)w; (void)mem;\n"


# ---------------------------------------------------------------------------------------------
# documentation of each Function: its row in the table of quantities (derive/quantities.py)

def _row(key: str):
    try:
        return quantities.quantity(key)
    except KeyError as e:
        raise DerivationError(f"the embedded C documents every Function from its row in the table of quantities: "
                              f"{e.args[0]}") from None


def _purpose(row) -> str:
    """The header's first lines of a Function: purpose, equation, note."""
    return row.summary() + (f"; {row.note}" if row.note else "") + "."


def _arg_text(arg, name: str, spec, n_base: int | None = None) -> str:
    """An argument's meaning, layout (matrices: column-major) and units, for one Function argument `name`."""
    units = arg.units(spec)
    text = arg.doc + (f" ({units})" if units else "")
    shape = arg.entry_shape(spec.n, n_base=n_base)
    if len(shape) == 2:
        r, c = shape
        i, j = arg.letters()
        text = f"{r}x{c}, column-major {name}[{i} + {r}*{j}] (row {i}, column {j}); {text}"
    return text


def _io_docs(row, spec, n_base: int | None = None) -> dict[str, str]:
    """Argument name -> its documentation, for every input and output of a row (n_base: the count of base
    parameters, for the shape rule "b")."""
    return {nm: _arg_text(a, nm, spec, n_base) for a in (*row.inputs, *row.outputs) for nm in a.names(spec.n)}


# ---------------------------------------------------------------------------------------------
# the pieces of each Function

class _Entry:
    """One Function as the C sees it: C name, inputs/outputs (name, rows, cols), work sizes."""

    def __init__(self, key: str, f: ca.Function, name: str):
        self.key = key
        self.f = f
        self.cname = f"{name}_{key}"
        self.macro = self.cname.upper()
        self.inputs = [(f.name_in(i), *f.sparsity_in(i).shape) for i in range(f.n_in())]
        self.outputs = [(f.name_out(i), *f.sparsity_out(i).shape) for i in range(f.n_out())]
        for i in range(f.n_in()):
            if not f.sparsity_in(i).is_dense():
                raise DerivationError(f"{key}: input {f.name_in(i)} is not dense; the embedded C needs dense arrays")
        self.sizes = (0, 0, 0, 0)  # sz_arg, sz_res, sz_iw, sz_w of the generated code

    def renamed(self) -> ca.Function:
        """The same algorithm under the C name, every output dense (a buffer holds every entry)."""
        f = self.f
        ins = f.sx_in() if f.is_a("SXFunction") else f.mx_in()
        outs = [ca.densify(o) for o in f.call(ins)]
        return ca.Function(self.cname, ins, outs, f.name_in(), f.name_out())

    def c_args(self, real: str) -> tuple[list[str], list[str]]:
        ins = [f"const {real} {nm}[{r * c}]" for nm, r, c in self.inputs]
        outs = [f"{real} {nm}[{r * c}]" for nm, r, c in self.outputs]
        return ins, outs


def _identifier(name: str) -> str:
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
        raise DerivationError(f"robot name {name!r} is not a C identifier (letters, digits, underscores)")
    return name


def c_comment_text(text: str) -> str:
    """`text` made safe inside a C block comment: no `*/` to close it early, no `/*` (a -Wcomment
    warning), no character that is not printable (line breaks are the caller's)."""
    text = "".join(ch if ch.isprintable() else " " for ch in text)
    while "*/" in text or "/*" in text:
        text = text.replace("*/", "* /").replace("/*", "/ *")
    return text


def c_comment(header_comment: str) -> str:
    """The generated-file banner (Python comment lines) as a C comment."""
    lines = [ln[2:] if ln.startswith("# ") else ln.lstrip("#") for ln in header_comment.strip().splitlines()]
    return "/* " + "\n   ".join(c_comment_text(ln) for ln in lines) + " */\n"


def _c_float(x: float) -> str:
    if not math.isfinite(x):
        raise DerivationError(f"a non-finite number ({x}) cannot be written as a C literal")
    return repr(float(x))


def _wrap(items: list[str], indent: str, width: int = 100) -> str:
    """Comma-separated items over lines of at most `width` characters."""
    lines, cur = [], ""
    for it in items:
        piece = it if not cur else ", " + it
        if cur and len(indent) + len(cur) + len(piece) + 1 > width:
            lines.append(cur + ",")
            cur = it
        else:
            cur += piece
    lines.append(cur)
    return ("\n" + indent).join(lines)


# ---------------------------------------------------------------------------------------------
# test vectors

def _sample_limits(spec) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = np.array([j.qlim for j in spec.joints], dtype=float).T
    default = np.array([math.pi if t == "R" else 1.0 for t in spec.joint_types])
    return np.where(np.isfinite(lo), lo, -default), np.where(np.isfinite(hi), hi, default)


def make_test_vectors(funcs: dict, spec, count: int = TEST_COUNT, seed: int = TEST_SEED) -> dict:
    """Inputs and the Functions' outputs at `count` random states (fixed seed).

    q uniform within the joint limits, qd and qdd standard normal, tau = inverse_dynamics(q, qd, qdd)
    (so forward dynamics returns qdd), pose = (x, y, z, yaw) of fk(q) (reachable); any other input
    standard normal. Every array is flattened column-major. Returns {"inputs": {name: [[...] * count]},
    "outputs": {fn: {out: [[...] * count]}}}."""
    n = spec.n
    rng = np.random.default_rng(seed)
    lo, hi = _sample_limits(spec)
    inputs = {"q": rng.uniform(lo, hi, size=(count, n)), "qd": rng.standard_normal((count, n)),
              "qdd": rng.standard_normal((count, n))}

    def run(key, *args):
        return [np.array(o, dtype=float).ravel(order="F") for o in funcs[key].call([ca.DM(a) for a in args])]

    if "inverse_dynamics" in funcs:
        inputs["tau"] = np.array([run("inverse_dynamics", *(inputs[k][s] for k in ("q", "qd", "qdd")))[0]
                                  for s in range(count)])
    if "fk" in funcs:
        poses = []
        for s in range(count):
            T = run("fk", inputs["q"][s])[0]
            poses.append([T[12], T[13], T[14], math.atan2(T[1], T[0])])
        inputs["pose"] = np.array(poses)
    for key in sorted(funcs):
        f = funcs[key]
        for i in range(f.n_in()):
            nm, size = f.name_in(i), f.sparsity_in(i).numel()
            if nm not in inputs:
                inputs[nm] = rng.standard_normal((count, size))
            if inputs[nm].shape != (count, size):
                raise DerivationError(f"{key}: input {nm} has {size} entries, the test states {inputs[nm].shape[1]}")
    outputs = {}
    for key in funcs:
        f = funcs[key]
        per = {f.name_out(i): [] for i in range(f.n_out())}
        for s in range(count):
            res = run(key, *(inputs[f.name_in(i)][s] for i in range(f.n_in())))
            for i, r in enumerate(res):
                if not np.all(np.isfinite(r)):
                    raise DerivationError(f"{spec.name}: test vector {s} of {key} ({f.name_out(i)}) is not finite")
                per[f.name_out(i)].append([float(x) for x in r])
        outputs[key] = per
    used = sorted({funcs[k].name_in(i) for k in funcs for i in range(funcs[k].n_in())})
    return {"seed": seed, "count": count,
            "inputs": {k: [[float(x) for x in row] for row in inputs[k]] for k in used},
            "outputs": outputs}


def _json_text(obj, indent: int = 0) -> str:
    """JSON with one array row per line (json's float repr round-trips exactly)."""
    pad, pad1 = " " * indent, " " * (indent + 2)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        body = ",\n".join(f"{pad1}{json.dumps(k)}: {_json_text(v, indent + 2)}" for k, v in obj.items())
        return "{\n" + body + "\n" + pad + "}"
    if isinstance(obj, list) and obj and isinstance(obj[0], list):
        return "[\n" + ",\n".join(pad1 + _json_text(v, indent + 2) for v in obj) + "\n" + pad + "]"
    return json.dumps(obj, allow_nan=False)


# ---------------------------------------------------------------------------------------------
# the files

def _casadi_code(entries: list[_Entry], name: str, avoid_stack: bool) -> str:
    opts = dict(EMBEDDED_OPTIONS, avoid_stack=avoid_stack, prefix=f"{name}_embedded_")
    cg = ca.CodeGenerator(f"{name}_embedded.c", opts)
    for e in entries:
        cg.add(e.renamed())
    code = cg.dump()
    # CasADi's functions take iw, w and mem whether they use them or not: mark them used
    code, k = re.subn(r"(static int casadi_f\d+" + re.escape(_FUNC_SIGNATURE) + ")", r"\1" + _UNUSED, code)
    code, m = re.subn(r"(\nvoid \w+_release\(int mem\) \{\n)", r"\1  (void)mem;\n", code)
    if k != len(entries) or m != len(entries):
        raise DerivationError(f"CasADi {ca.__version__}'s generated C has an unexpected shape "
                              f"({k} function bodies and {m} release functions for {len(entries)} Functions): "
                              "update derive/c_writer.py")
    for e in entries:
        got = re.search(rf"\nint {e.cname}_work\(casadi_int \*sz_arg, casadi_int\* sz_res, casadi_int \*sz_iw, "
                        r"casadi_int \*sz_w\) \{\n  if \(sz_arg\) \*sz_arg = (\d+);\n  if \(sz_res\) \*sz_res = (\d+);"
                        r"\n  if \(sz_iw\) \*sz_iw = (\d+);\n  if \(sz_w\) \*sz_w = (\d+);", code)
        if got is None:
            raise DerivationError(f"CasADi {ca.__version__}'s generated C has no work-size function for "
                                  f"{e.cname}: update derive/c_writer.py")
        e.sizes = tuple(int(x) for x in got.groups())
    return code


def _prototypes(code: str) -> str:
    """Declarations of the functions CasADi's code exports (it gives none: -Wmissing-prototypes)."""
    found = re.findall(r"^((?!static\b)[A-Za-z_][\w *]*?[ *])(\w+)\(([^)]*)\) ?\{", code, re.M)
    if not found:
        raise DerivationError(f"CasADi {ca.__version__}'s generated C exports no function we can read: "
                              "update derive/c_writer.py")
    return "".join(f"{ret.strip()} {fname}({params});\n" for ret, fname, params in found)


def _header(entries, name, spec, banner, avoid_stack) -> str:
    N, real, int_ = name.upper(), f"{name.upper()}_REAL", f"{name.upper()}_INT"
    kept = "kept in the work vector w" if avoid_stack else "locals of each function (registers or stack)"
    out = [banner]
    out.append(f"""/* Embedded C interface of robot {name!r}: {spec.n} joints ({spec.joint_types}),
   {spec.convention_text}.

   Build: compile {name}_embedded.c with any C99 compiler and link the math library, e.g.
       cc -std=c99 -O2 -c {name}_embedded.c
   Check a build on its target: cc -std=c99 -O2 {name}_selftest.c {name}_embedded.c -lm && ./a.out
   (exit status 0: every function agrees with the derivation's Python-side values to
   {TOLERANCE:g} relative to the largest entry of each output, on the states of {name}_test_vectors.h).
   Example: cc -std=c99 -O2 {name}_example.c {name}_embedded.c -lm -o example && ./example

   Conventions (scara-sym docs/conventions.md): SI units (m, rad, kg, s, N, N m), angles in rad.
   Every array is flat and column-major (CasADi's order): entry (r, c) of an R x C matrix is
   X[r + R*c]; a 4x4 pose T holds its position in T[12], T[13], T[14].

   Calls: <fn>_eval(inputs..., outputs...) and <fn>_eval_work(inputs..., outputs..., iw, w) return 0
   on success (CasADi's convention; these closed forms do not fail). Inputs and outputs must not
   overlap. <fn>_eval keeps its work arrays (sizes <FN>_SZ_IW, <FN>_SZ_W below) in automatic storage;
   <fn>_eval_work takes them from the caller (a null pointer where the size is 0).
   <fn>(arg, res, iw, w, mem) is CasADi's own entry point, <fn>_work its sizes.

   Memory and threads: nothing is allocated, and the library has no mutable static state: every
   function is re-entrant and thread-safe (concurrent callers need their own iw/w for _eval_work).
   Intermediate values are {kept}; their number is given per function.

   Precision: {real} is double unless defined otherwise (the same way) when compiling
   {name}_embedded.c and its users, e.g. -D{real}=float for a single-precision FPU (the self-test
   then needs -D{N}_SELFTEST_TOL=1e-5 or so). */
#ifndef {N}_EMBEDDED_H
#define {N}_EMBEDDED_H

#ifdef __cplusplus
extern "C" {{
#endif

#ifndef {real}
#define {real} double
#endif
#ifndef {int_}
#define {int_} int
#endif

#define {N}_N {spec.n}
#define {N}_JOINT_TYPES "{spec.joint_types}"
#define {N}_ROBOT_SHA256 "{spec.text_sha256}"

/* Joint limits [joint][0: lower, 1: upper] ({quantities.joint_units(spec, 'position')}) */
extern const {real} {name}_qlim[{spec.n}][2];

""")
    n_base = next((c for e in entries if e.key == "base_regressor" for _, _, c in e.outputs), None)
    for e in entries:
        row = _row(e.key)
        purpose, io = _purpose(row), _io_docs(row, spec, n_base)
        lines = [f"/* ---- {e.cname} " + "-" * max(4, 90 - len(e.cname))]
        lines += textwrap.wrap(purpose, 100, initial_indent="   ", subsequent_indent="   ")
        for label, group in (("in ", e.inputs), ("out", e.outputs)):
            for nm, r, c in group:
                if nm not in io:
                    raise DerivationError(f"{e.key}: its {label.strip()}put {nm!r} is not in its row of the table of "
                                          f"quantities (derive/quantities.py: {', '.join(io)})")
                text = f"{label} {nm}[{r * c}]: {io[nm]}"
                lines += textwrap.wrap(text, 100, initial_indent="   ", subsequent_indent="         ")
        sz = e.sizes
        where = "in w" if avoid_stack else "as locals"
        lines.append(f"   work: {sz[2]} ints, {sz[3]} reals; {e.f.sz_w()} intermediate values {where}; "
                     f"{int(e.f.n_instructions())} CasADi instructions */")
        out.append("\n".join(lines) + "\n")
        for tag, v in zip(("SZ_ARG", "SZ_RES", "SZ_IW", "SZ_W"), sz):
            out.append(f"#define {e.macro}_{tag} {v}\n")
        ins, outs = e.c_args(real)
        out.append(f"int {e.cname}_eval({', '.join(ins + outs)});\n")
        out.append(f"int {e.cname}_eval_work({', '.join(ins + outs)}, {int_} *iw, {real} *w);\n")
        out.append(f"int {e.cname}(const {real} **arg, {real} **res, {int_} *iw, {real} *w, int mem);\n")
        out.append(f"int {e.cname}_work({int_} *sz_arg, {int_} *sz_res, {int_} *sz_iw, {int_} *sz_w);\n\n")
    out.append(f"#ifdef __cplusplus\n}} /* extern \"C\" */\n#endif\n\n#endif /* {N}_EMBEDDED_H */\n")
    return "".join(out)


def _source(entries, name, spec, banner, code) -> str:
    real, int_ = f"{name.upper()}_REAL", f"{name.upper()}_INT"
    limits = []
    for j in spec.joints:
        limits.append("{" + ", ".join(_c_float(v) if math.isfinite(v) else ("-INFINITY" if v < 0 else "INFINITY")
                                      for v in j.qlim) + "}")
    out = [banner, f"""/* Robot {name!r}: CasADi {ca.__version__}'s code of each Function (options in
   derive/c_writer.py, EMBEDDED_OPTIONS), then the wrappers documented in {name}_embedded.h. */
#include <math.h>

#include "{name}_embedded.h"

#define casadi_real {real}
#define casadi_int {int_}

const {real} {name}_qlim[{spec.n}][2] = {{
  {_wrap(limits, "  ")}
}};

/* the functions CasADi's code exports (documented ones in {name}_embedded.h) */
{_prototypes(code)}
/* ==== CasADi's code ==== */
""", code.rstrip() + "\n\n/* ==== wrappers ==== */\n"]
    for e in entries:
        ins, outs = e.c_args(real)
        args = ", ".join(ins + outs)
        names_in = ", ".join(nm for nm, _, _ in e.inputs)
        names_out = ", ".join(nm for nm, _, _ in e.outputs)
        out.append(f"\nint {e.cname}_eval_work({args}, {int_} *iw, {real} *w) {{\n"
                   f"  const {real} *arg[{e.macro}_SZ_ARG] = {{{names_in}}};\n"
                   f"  {real} *res[{e.macro}_SZ_RES] = {{{names_out}}};\n"
                   f"  return {e.cname}(arg, res, iw, w, 0);\n}}\n")
        _, _, n_iw, n_w = e.sizes
        body, iw_arg, w_arg = "", "0", "0"
        if n_iw:
            body += f"  {int_} iw[{e.macro}_SZ_IW];\n"
            iw_arg = "iw"
        if n_w:
            body += f"  {real} w[{e.macro}_SZ_W];\n"
            w_arg = "w"
        call = ", ".join([nm for nm, _, _ in e.inputs] + [nm for nm, _, _ in e.outputs] + [iw_arg, w_arg])
        out.append(f"\nint {e.cname}_eval({args}) {{\n{body}  return {e.cname}_eval_work({call});\n}}\n")
    return "".join(out)


def _vectors_header(entries, name, banner, tv) -> str:
    N, count = name.upper(), tv["count"]
    out = [banner, f"""/* Test vectors of robot {name!r}: {count} states drawn with seed {tv['seed']}, the outputs
   computed by the Python-side CasADi Functions at derivation time; doubles printed exactly (repr).
   Every array is flattened column-major. Included by {name}_selftest.c. */
#ifndef {N}_TEST_VECTORS_H
#define {N}_TEST_VECTORS_H

#define {N}_TV_COUNT {count}
"""]

    def array(cname, rows):
        body = ",\n".join("  {" + _wrap([_c_float(x) for x in row], "   ") + "}" for row in rows)
        return f"\nstatic const double {cname}[{count}][{len(rows[0])}] = {{\n{body}\n}};\n"

    used = sorted({nm for e in entries for nm, _, _ in e.inputs})
    for nm in used:
        out.append(array(f"{name}_tv_in_{nm}", tv["inputs"][nm]))
    for e in entries:
        for nm, _, _ in e.outputs:
            out.append(array(f"{name}_tv_{e.key}_{nm}", tv["outputs"][e.key][nm]))
    out.append(f"\n#endif /* {N}_TEST_VECTORS_H */\n")
    return "".join(out)


def _selftest(entries, name, banner, tv) -> str:
    N, real, int_ = name.upper(), f"{name.upper()}_REAL", f"{name.upper()}_INT"
    out = [banner, f"""/* Self-test of the embedded C of robot {name!r}: calls every function on the states of
   {name}_test_vectors.h and compares each output with the Python-side value:
   |C - Python| <= {N}_SELFTEST_TOL * (largest |entry| of that output). Also checks the work-size
   constants against CasADi's _work functions. Prints a summary; exit status 0 when all agree.
       cc -std=c99 -O2 {name}_selftest.c {name}_embedded.c -lm -o selftest && ./selftest */
#include <math.h>
#include <stdio.h>

#include "{name}_embedded.h"
#include "{name}_test_vectors.h"

#ifndef {N}_SELFTEST_TOL
#define {N}_SELFTEST_TOL {TOLERANCE!r}
#endif

typedef struct {{
  long values;     /* entries compared */
  long failures;   /* entries out of tolerance, failed calls, wrong work sizes */
  double worst;    /* largest relative difference */
}} tally;

static void load(const double *src, {real} *dst, int n) {{
  int k;
  for (k = 0; k < n; ++k) dst[k] = ({real})src[k];
}}

static void call_ok(tally *t, const char *fn, int state, int status) {{
  if (status != 0) {{
    printf("FAIL %s, state %d: returned %d\\n", fn, state, status);
    t->failures++;
  }}
}}

static void check(tally *t, const char *what, int state, const {real} *got, const double *want, int n) {{
  double scale = 0.0;
  int k;
  for (k = 0; k < n; ++k) {{
    if (fabs(want[k]) > scale) scale = fabs(want[k]);
  }}
  for (k = 0; k < n; ++k) {{
    double d = fabs((double)got[k] - want[k]);
    double rel = scale > 0.0 ? d / scale : d;
    t->values++;
    if (!(rel <= {N}_SELFTEST_TOL)) {{
      if (t->failures < 20) {{
        printf("FAIL %s, state %d, entry %d: C %.17g, Python %.17g (relative difference %.3g)\\n",
               what, state, k, (double)got[k], want[k], rel);
      }}
      t->failures++;
    }}
    if (rel > t->worst || rel != rel) t->worst = rel;
  }}
}}

static void sizes(tally *t, const char *fn, int (*work)({int_} *, {int_} *, {int_} *, {int_} *),
                  long arg, long res, long iw, long w) {{
  {int_} a = -1, r = -1, i = -1, v = -1;
  work(&a, &r, &i, &v);
  if ((long)a != arg || (long)r != res || (long)i != iw || (long)v != w) {{
    printf("FAIL %s: work sizes %ld %ld %ld %ld, the header says %ld %ld %ld %ld\\n", fn,
           (long)a, (long)r, (long)i, (long)v, arg, res, iw, w);
    t->failures++;
  }}
}}

int main(void) {{
  tally t = {{0, 0, 0.0}};
""", "  int s;\n" if entries else ""]
    for e in entries:
        m = e.macro
        out.append(f"\n  /* {e.key} */\n")
        out.append(f"  sizes(&t, \"{e.cname}\", {e.cname}_work, {m}_SZ_ARG, {m}_SZ_RES, {m}_SZ_IW, {m}_SZ_W);\n")
        out.append(f"  for (s = 0; s < {N}_TV_COUNT; ++s) {{\n")
        decl = [f"in_{nm}[{r * c}]" for nm, r, c in e.inputs] + [f"out_{nm}[{r * c}]" for nm, r, c in e.outputs]
        out.append(f"    {real} {', '.join(decl)};\n")
        for nm, r, c in e.inputs:
            out.append(f"    load({name}_tv_in_{nm}[s], in_{nm}, {r * c});\n")
        call = ", ".join([f"in_{nm}" for nm, _, _ in e.inputs] + [f"out_{nm}" for nm, _, _ in e.outputs])
        out.append(f"    call_ok(&t, \"{e.cname}_eval\", s, {e.cname}_eval({call}));\n")
        for nm, r, c in e.outputs:
            out.append(f"    check(&t, \"{e.key} {nm}\", s, out_{nm}, {name}_tv_{e.key}_{nm}[s], {r * c});\n")
        out.append("  }\n")
    out.append(f"""
  printf("{name} selftest: {len(entries)} functions x %d states, %ld values, worst relative difference %.3g "
         "(tolerance %.3g): %s\\n", {N}_TV_COUNT, t.values, t.worst, (double){N}_SELFTEST_TOL,
         t.failures ? "FAIL" : "PASS");
  return t.failures ? 1 : 0;
}}
""")
    return "".join(out)


def _example(entries, name, spec, banner) -> str:
    N, real, n = name.upper(), f"{name.upper()}_REAL", spec.n
    by = {e.key: e for e in entries}
    lo, hi = _sample_limits(spec)
    q = [round(float(a + 0.3 * (b - a)), 3) for a, b in zip(lo, hi)]
    qd = [round(0.5 * (-1) ** j * (1 + 0.5 * j), 3) for j in range(n)]
    qdd = [round(0.2 * (j + 1), 3) for j in range(n)]

    def vec(v):
        return "{" + ", ".join(_c_float(x) for x in v) + "}"

    body = []
    if "fk" in by:
        body.append(f"""  {{
    {real} T[16];
    if ({name}_fk_eval(q, T)) return 1;
    printf("fk: tool pose T (m, rotation dimensionless)\\n");
    print_matrix(T, 4, 4);
  }}
""")
    if "jacobian" in by:
        body.append(f"""  {{
    {real} J[6 * {N}_N];
    if ({name}_jacobian_eval(q, J)) return 1;
    printf("jacobian: J, rows [v (m/s); omega (rad/s)] per unit joint rate\\n");
    print_matrix(J, 6, {N}_N);
  }}
""")
    if "inverse_dynamics" in by:
        body.append(f"""  {{
    {real} tau[{N}_N];
    if ({name}_inverse_dynamics_eval(q, qd, qdd, tau)) return 1;
    printf("inverse_dynamics: tau (N m | N) = ");
    print_vector(tau, {N}_N);
""" + (f"""    {{
      {real} back[{N}_N];
      if ({name}_forward_dynamics_eval(q, qd, tau, back)) return 1;
      printf("forward_dynamics(q, qd, tau) gives qdd back: ");
      print_vector(back, {N}_N);
    }}
""" if "forward_dynamics" in by else "") + "  }\n")
    if "ik" in by and "fk" in by:
        body.append(f"""  {{
    {real} T[16], pose[4], branches[2 * {N}_N], c, r;
    int k;
    if ({name}_fk_eval(q, T)) return 1;
    pose[0] = T[12];
    pose[1] = T[13];
    pose[2] = T[14];
    pose[3] = atan2(T[1], T[0]);
    if ({name}_ik_eval(pose, branches, &c, &r)) return 1;
    printf("ik of that pose (x, y, z, yaw) = ");
    print_vector(pose, 4);
    for (k = 0; k < 2; ++k) {{
      printf("  elbow branch %d: ", k);
      print_vector(branches + k * {N}_N, {N}_N);
    }}
    printf("  cos(elbow) = %.6f, wrist radius = %.6f m\\n", (double)c, (double)r);
  }}
""")
    return banner + f"""/* Example: evaluates a few functions of robot {name!r} on one state and prints the results.
       cc -std=c99 -O2 {name}_example.c {name}_embedded.c -lm -o example && ./example */
#include <math.h>
#include <stdio.h>

#include "{name}_embedded.h"

/* a matrix stored column-major, printed row by row */
static void print_matrix(const {real} *A, int rows, int cols) {{
  int r, c;
  for (r = 0; r < rows; ++r) {{
    printf("  ");
    for (c = 0; c < cols; ++c) printf(" %10.6f", (double)A[r + rows * c]);
    printf("\\n");
  }}
}}

static void print_vector(const {real} *v, int n) {{
  int k;
  for (k = 0; k < n; ++k) printf(" %.6f", (double)v[k]);
  printf("\\n");
}}

int main(void) {{
  const {real} q[{N}_N] = {vec(q)};
  const {real} qd[{N}_N] = {vec(qd)};
  const {real} qdd[{N}_N] = {vec(qdd)};
  printf("{name} ({spec.joint_types}): q = ");
  print_vector(q, {N}_N);
  printf("  qd = ");
  print_vector(qd, {N}_N);
  printf("  qdd = ");
  print_vector(qdd, {N}_N);
{''.join(body)}  return 0;
}}
"""


def write_embedded_c(funcs: dict, folder: str | Path, name: str, header_comment: str, spec, *,
                     count: int = TEST_COUNT, seed: int = TEST_SEED, avoid_stack: bool = False) -> dict:
    """Write the embedded C of the numeric Functions `funcs` (name -> casadi.Function) into `folder`.

    `header_comment` is the generated-file banner (pipeline's HEADER, as '#' lines); `spec` the
    RobotSpec (joint types, limits, hash). Returns what the manifest records: {"files": [...],
    "functions": {fn: {"sz_arg", "sz_res", "sz_iw", "sz_w"}}, "test_vectors": {"count", "seed",
    "tolerance"}, "casadi_options": {...}}."""
    folder = Path(folder)
    name = _identifier(name)
    entries = [_Entry(k, f, name) for k, f in funcs.items()]
    banner = c_comment(header_comment)
    code = _casadi_code(entries, name, avoid_stack)
    tv = make_test_vectors({e.key: e.f for e in entries}, spec, count=count, seed=seed)
    files = {
        f"{name}_embedded.h": _header(entries, name, spec, banner, avoid_stack),
        f"{name}_embedded.c": _source(entries, name, spec, banner, code),
        f"{name}_test_vectors.h": _vectors_header(entries, name, banner, tv),
        f"{name}_selftest.c": _selftest(entries, name, banner, tv),
        f"{name}_example.c": _example(entries, name, spec, banner),
    }
    note = " ".join(ln[2:] if ln.startswith("# ") else ln.lstrip("#") for ln in header_comment.strip().splitlines())
    files[f"{name}_test_vectors.json"] = _json_text({
        "note": note,
        "robot": name,
        "layout": "every array flattened column-major: entry (r, c) of an R x C matrix at r + R*c",
        "seed": tv["seed"],
        "count": tv["count"],
        "tolerance": TOLERANCE,
        "inputs": tv["inputs"],
        "outputs": tv["outputs"],
    }) + "\n"
    for fn, text in files.items():
        (folder / fn).write_text(text, encoding="utf-8", newline="\n")
    return {
        "files": sorted(files),
        "functions": {e.key: dict(zip(("sz_arg", "sz_res", "sz_iw", "sz_w"), e.sizes)) for e in entries},
        "test_vectors": {"count": count, "seed": seed, "tolerance": TOLERANCE},
        "casadi_options": dict(EMBEDDED_OPTIONS, avoid_stack=avoid_stack, prefix=f"{name}_embedded_"),
    }
