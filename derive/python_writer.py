"""Writes the derivation as an importable Python module that rebuilds every CasADi Function.

The module imports casadi alone. Each quantity is one builder function holding its closed
form after common-subexpression elimination; `functions(p)` folds a parameter vector of
numbers into them (constant folding leaves only the arithmetic that depends on the state),
`parametric_functions()` keeps p as an input. Output is deterministic: sorted names,
canonical CSE order, floats printed with repr.

Text from outside (a path, a command line) reaches the generated files only through
`safe_name` and `safe_command`, which keep [A-Za-z0-9._/-] and replace everything else: no
newline can end the banner's comment and start a statement, no `*/` or `-->` can close a C or
HTML comment early.
"""
from __future__ import annotations

import json
import re
import textwrap
from pathlib import PurePath

import sympy as sp
from sympy.printing.str import StrPrinter

from scara_sym.errors import DerivationError

from .canonical import collect_trig
from .dynamics import StepNeg, StepPos

HEADER = '''\
# GENERATED FILE - DO NOT EDIT. Made by scara-sym {version} from the robot file {source}
# (sha256 {sha}). Regenerate with: {command}
'''

#: characters a path or command may keep in a generated file's banner
_PATH_CHARS = re.compile(r"[A-Za-z0-9._/-]+")
_NOT_NAME_CHAR = re.compile(r"[^A-Za-z0-9._-]")
_NOT_PATH_CHAR = re.compile(r"[^A-Za-z0-9._/-]")


def safe_name(path) -> str:
    """The base name of `path` with every character outside [A-Za-z0-9._-] replaced by '_' (and a
    leading '-' too, so it never reads as an option): what a banner may say about a file."""
    base = PurePath(str(path).replace("\\", "/")).name
    base = _NOT_NAME_CHAR.sub("_", base)
    if base.startswith("-"):
        base = "_" + base[1:]
    return base if base not in ("", ".", "..") else "_"


def safe_path(path) -> str:
    """`path` as typed when every character is in [A-Za-z0-9._/-] and it does not start with '-';
    else its `safe_name`. For the pieces of a regenerate command."""
    text = str(path)
    if _PATH_CHARS.fullmatch(text) and not text.startswith("-"):
        return text
    return safe_name(text)


def safe_command(command: str) -> str:
    """A command line reduced to words of [A-Za-z0-9._/=-] (other characters replaced by '_',
    whitespace and line breaks collapsed to one space): safe inside a Python, C or HTML comment."""
    return " ".join(_NOT_PATH_CHAR.sub("_", word) for word in str(command).split()) or "scara-sym derive"


def regenerate_command(robot_file=None, out_dir=None) -> str:
    """`scara-sym derive [ROBOT] [-o DIR]` from safe pieces (`safe_path`)."""
    words = ["scara-sym", "derive"]
    if robot_file is not None:
        words.append(safe_path(robot_file))
    if out_dir is not None:
        words += ["-o", safe_path(out_dir)]
    return " ".join(words)


_SHA256 = re.compile(r"[0-9a-f]{64}")


def header_text(version: str, source, sha: str, command: str) -> str:
    """The banner of every generated file (Python comment lines): the robot file's `safe_name`,
    its sha256 and the `safe_command` that regenerates it."""
    if not _SHA256.fullmatch(sha):
        raise DerivationError(f"not a sha256 hex digest: {sha!r}")
    return HEADER.format(version=version, source=safe_name(source), sha=sha, command=safe_command(command))


#: the most terms of a sum printed flat (see CasadiPrinter._print_Add)
ADD_CHUNK = 100


class CasadiPrinter(StrPrinter):
    """Python source for casadi SX arithmetic (also valid on plain floats)."""

    def __init__(self, names: dict[sp.Symbol, str]):
        super().__init__({"order": "none"})
        self.names = names

    def _print_Symbol(self, expr):
        return self.names.get(expr, expr.name)

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Pi(self, expr):
        return "math.pi"

    def _print_Function(self, expr):
        if isinstance(expr, StepPos):
            return f"_gt0({self._print(expr.args[0])})"
        if isinstance(expr, StepNeg):
            return f"_lt0({self._print(expr.args[0])})"
        name = type(expr).__name__
        if name in ("sin", "cos", "tan", "sqrt", "atan2", "acos", "asin", "atan"):
            return f"ca.{name}({', '.join(self._print(a) for a in expr.args)})"
        raise NotImplementedError(f"no casadi spelling for {name}")

    def _print_Min(self, expr):
        out = self._print(expr.args[0])
        for a in expr.args[1:]:
            out = f"ca.fmin({out}, {self._print(a)})"
        return out

    def _print_Max(self, expr):
        out = self._print(expr.args[0])
        for a in expr.args[1:]:
            out = f"ca.fmax({out}, {self._print(a)})"
        return out

    #: sums longer than this are printed as parenthesised chunks: Python's compiler recurses once per
    #: operator of a flat `a + b + ...` and gives up near a thousand (the Coriolis terms of a 7-axis arm)
    LONG_SUM = 256

    def _print_Add(self, expr, order=None):
        args = list(expr.args)
        if len(args) <= self.LONG_SUM:
            return super()._print_Add(expr, order=order)
        chunks = [args[i:i + self.LONG_SUM] for i in range(0, len(args), self.LONG_SUM)]
        return " + ".join("(" + super(CasadiPrinter, self)._print_Add(sp.Add(*c, evaluate=False), order=order) + ")"
                          for c in chunks)

    def _print_Abs(self, expr):
        return f"abs({self._print(expr.args[0])})"

    def _print_Add(self, expr, order=None):
        """A sum of more than ADD_CHUNK terms as a sum of parenthesised chunks: Python compiles a flat
        a + b + ... of N terms as N nested operations and refuses a few thousand (RecursionError)."""
        terms = self._as_ordered_terms(expr, order=order)
        if len(terms) <= ADD_CHUNK:
            return super()._print_Add(expr, order=order)
        parts = [self._print(chunk[0]) if len(chunk) == 1  # Add of one term is that term itself
                 else super(CasadiPrinter, self)._print_Add(sp.Add(*chunk, evaluate=False), order=order)
                 for chunk in (terms[k:k + ADD_CHUNK] for k in range(0, len(terms), ADD_CHUNK))]
        while len(parts) > ADD_CHUNK:
            parts = [" + ".join(f"({x})" for x in parts[k:k + ADD_CHUNK]) for k in range(0, len(parts), ADD_CHUNK)]
        return " + ".join(f"({x})" for x in parts)

    def _print_Pow(self, expr, rational=False):
        b, e = expr.as_base_exp()
        if e == sp.Rational(1, 2):
            return f"ca.sqrt({self._print(b)})"
        if e.is_Integer and int(e) == -1:
            return f"1/{self.parenthesize(b, 100)}"
        if e.is_Integer and int(e) < 0:
            return f"1/{self.parenthesize(b, 100)}**{-int(e)}"
        return f"{self.parenthesize(b, 100)}**{self._print(e)}"


#: terms grouped by their trigonometric factor, so each trig monomial is multiplied once (derive/canonical.py)
_collect_trig = collect_trig


class Builder:
    """One quantity's closed form: inputs used, CSE'd assignments, output entries."""

    def __init__(self, name: str, doc: str, inputs: list[str], outputs: list[tuple[str, sp.Matrix]],
                 collect: bool = True, program=()):
        self.name, self.doc, self.inputs, self.outputs = name, doc, inputs, outputs
        self.collect = collect  # group by trigonometric factors (pays for polynomial closed forms, not for IK)
        self.program = list(program)  # assignments (symbol, expr) written before the outputs (derive/rne.py)


def signatures_source(table, n: int) -> str:
    """SIGNATURES of a generated module from the rows of the table of quantities (derive/quantities.py):
    name -> (inputs, outputs, builder, documentation); builder None where the module composes the
    Function from others (forward dynamics)."""
    lines = ["#: name -> (inputs, outputs, builder, documentation), from scara-sym's table of quantities",
             "SIGNATURES = {"]
    for q in table:
        head = f"    {json.dumps(q.name)}: ({json.dumps([a.name for a in q.inputs])}, {json.dumps(q.output_names(n))}, "
        lines.append(head + (json.dumps(q.name) if q.builder else "None") + ",")
        indent = " " * (len(json.dumps(q.name)) + 7)
        pieces = textwrap.wrap(q.summary(), 100 - len(indent), break_long_words=False, drop_whitespace=False)
        lines += [indent + json.dumps(piece) for piece in pieces]
        lines[-1] += "),"
    lines.append("}")
    return "\n".join(lines) + "\n"


def builder_source(b: Builder, printer: CasadiPrinter, unpack: dict[str, list[sp.Symbol]],
                   param_index: dict[sp.Symbol, int], group_index: dict[sp.Symbol, int],
                   collect: bool = True) -> str:
    flat: list[sp.Expr] = []
    shapes = []
    for oname, mat in b.outputs:
        shapes.append((oname, mat.shape))
        for r in range(mat.shape[0]):
            for c in range(mat.shape[1]):
                e = mat[r, c]
                flat.append(_collect_trig(e) if collect and b.collect else e)
    # the temporaries' names must not be a name the program uses (a general frame's length x2, say):
    # sympy's cse skips only the names in the expressions it reduces
    taken = {t.name for s, e in b.program for t in (s, *e.free_symbols)}
    temps = (t for t in sp.numbered_symbols("x") if t.name not in taken)
    repl, reduced = sp.cse(flat, symbols=temps, order="canonical")
    repl = [*b.program, *repl]  # a straight-line program's assignments come first
    used: set[sp.Symbol] = set()
    for _, e in repl:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    doc = textwrap.fill(b.doc, 100, initial_indent='    """', subsequent_indent="    ", break_long_words=False)
    lines = [f"def _{b.name}({', '.join(b.inputs)}, p, k):", doc + '"""']
    for arg, syms in unpack.items():
        if arg not in b.inputs:
            continue
        names = [s for s in syms if s in used]
        for s in names:
            lines.append(f"    {printer._print(s)} = {arg}[{syms.index(s)}]")
    for s in sorted((s for s in used if s in param_index), key=lambda s: param_index[s]):
        lines.append(f"    {printer._print(s)} = p[{param_index[s]}]")
    for s in sorted((s for s in used if s in group_index), key=lambda s: group_index[s]):
        lines.append(f"    {printer._print(s)} = k[{group_index[s]}]")
    for s, e in repl:
        lines.append(f"    {s} = {printer.doprint(e)}")
    pos = 0
    outs = []
    for oname, (nr, nc) in shapes:
        rows = []
        for r in range(nr):
            rows.append("[" + ", ".join(printer.doprint(reduced[pos + r * nc + c]) for c in range(nc)) + "]")
        pos += nr * nc
        outs.append(f"        _matrix([{', '.join(rows)}]),  # {oname}")
    lines.append("    return [")
    lines.extend(outs)
    lines.append("    ]")
    return "\n".join(lines) + "\n"
