"""The compiled backend: each numeric CasADi Function as C, built by the system C compiler and
loaded with `casadi.external`, cached on disk.

    robot = scara_sym.load(backend="auto")         # compiled when a C compiler works (the default)
    robot = scara_sym.load(backend="compiled")     # compiled, or an error (CompileError)
    robot = scara_sym.load(backend="interpreted")  # CasADi's SX virtual machine, no compiler
    robot.backend                                  # which one is in use, e.g. "compiled (gcc 12.2.0, ...)"

The default comes from the environment variable SCARA_SYM_BACKEND, else "auto".

For each Function f (as scara_sym._calls evaluates it: row-major outputs and the finiteness
scalar), `casadi.CodeGenerator` writes one C file holding f, `f.map(CHUNK, "serial")` and
`f.map(SMALL_CHUNK, "serial")`, its small helpers (casadi_sq, casadi_fabs, ...) made static
so that the compiler inlines them; the C compiler ($CC, else `cc`) builds it with FLAGS into
`<cache>/compiled/<key>-<sha256>.so` (its C source beside it as <key>.c), where <cache> is
$SCARA_SYM_CACHE or ~/.cache/scara_sym, the key is the sha256 of the C source, the compiler (path,
full `--version` text), FLAGS, the machine type and the CasADi version, and <sha256> is the
sha256 of the library file itself. The library also exports `scara_sym_key()`, returning the key.

A library is verified before it is loaded: its bytes must hash to the checksum in its name (read
before dlopen, so a truncated or damaged file is never mapped: it would crash the process), and
after loading it must report the key of its entry (a library of another Function or parameter
set, even under a self-consistent name, is refused). One that fails is not loaded: a CacheWarning
names the file and what was wrong, the file is removed and the library rebuilt. Only names of
the form `<key>-<sha256>.so` are ever loaded; a `<key>.so` (the layout of scara-sym before this
check) is passed over without a word and left where it is. Verification
costs one sha256 of a ~55 kB file per Function and process (about 0.1 ms). A verified library is
loaded, never rebuilt. A build works in a private temporary folder inside the cache folder
(compiling `<key>.c` from there, so the bytes depend only on the source and the compiler) and
renames the finished library into place (os.replace): the name always matches the content, and
two processes building the same library at once both end up with a valid file (the same one with
a deterministic compiler such as gcc or clang). Nothing else in the cache folder is ever loaded
(the compiler probe `probe-*.so` is only built, to show the compiler works).

A Function is compiled on its first call (0.1-0.15 s each, 1.3 s for all eleven of the default
robot, and 0.5 s once for the native call path, measured with gcc 12 on a 2-CPU x86-64 VM;
nothing is printed; the logger
"scara_sym.compiled" says what was built at level INFO). In "auto" mode a missing or broken
compiler, or a failed build, falls back to the interpreter with one warning (CompilerWarning)
saying why; in "compiled" mode it raises CompileError.

FLAGS are portable (no -march=native: the cache may be shared by machines of one type) and keep
IEEE arithmetic exact (-ffp-contract=off: no fused multiply-add), so that the single Function
and the mapped one give identical bits, and the interpreter agrees to round-off; gcc also gets
GCC_FLAGS (no jump threading, so that sin and cos of one angle become one sincos: the same bits).

The native call path (scara_sym.native, `native_maker`): a small C extension, built once per
compiler, Python and numpy against their headers into <cache>/compiled/native/ and verified like
every library (checksum in the name, key reported), calls each Function's compiled C straight
from numpy arrays, single calls and batches; `build` gives the address of f's C function for it
(Built.entry).

Where it cannot be built (no Python.h, say) the Functions still run compiled, through numpy
buffers (scara_sym._calls); CompiledBackend.native_missing says why, and so does `robot.backend`.

Batch kernels (scara_sym.batch_kernel, `build_kernel`): the first batch of at least KERNEL_POINTS
points of a Function through the native path builds f's batch kernel, C that evaluates many
points at once, two per SIMD vector, to the same bits as f's C per point, in a library of its own
(cached and verified like every library, <cache>/compiled/kernel/<key>-<sha256>.so; 0.1-0.3 s for
each of the default robot's Functions). From then on every batch of batch_kernel.CHUNK points or
more is one call of the kernel instead of one call of f per point. A Function without a kernel
(an operation it does not handle, a very long one), or a failed build (logged at INFO), keeps the
per-point loop. Single calls and smaller batches never build one.
"""
from __future__ import annotations

import ctypes
import hashlib
import logging
import os
import platform
import re
import secrets
import shlex
import shutil
import subprocess
import sys
import time
import warnings
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import casadi as ca

from . import batch_kernel
from .errors import InputError, ScaraSymError

__all__ = ["CHUNK", "SMALL_CHUNK", "FLAGS", "BACKENDS", "CompileError", "CompilerWarning", "CacheWarning", "Compiler",
           "GCC_FLAGS", "find_compiler", "cache_folder", "select_backend", "CompiledBackend", "InterpretedBackend", "build", "Built",
           "native_maker", "build_kernel", "KERNEL_POINTS"]

#: points per call of the compiled map: a batch of N points is ceil(N / CHUNK) calls ...
CHUNK = 1024
#: ... except a short remainder (at most 6 * SMALL_CHUNK points), done in calls of a map of this size
SMALL_CHUNK = 64
#: compiler flags (portable across machines of one architecture; exact IEEE arithmetic)
FLAGS = ("-O2", "-fPIC", "-shared", "-ffp-contract=off")
#: ... and for gcc: no jump threading, which duplicates the paths through CasADi's `arg[i] ? ... : 0`
#: input reads so that sin(x) and cos(x) of one angle no longer see the same x and stay two libm
#: calls; without it they become one sincos (the same bits, about a quarter off a batch's time)
GCC_FLAGS = ("-fno-thread-jumps",)
#: a batch of at least this many points builds its Function's batch kernel (`build_kernel`), once
KERNEL_POINTS = 1000
#: the values of `backend=` / SCARA_SYM_BACKEND
BACKENDS = ("auto", "compiled", "interpreted")

_log = logging.getLogger(__name__)


class CompileError(ScaraSymError):
    """No working C compiler, or building / loading the compiled code of a Function failed."""


class CompilerWarning(UserWarning):
    """The compiled backend is unavailable; the CasADi interpreter is used instead."""


class CacheWarning(UserWarning):
    """A library in the cache of compiled code failed verification: it was not loaded, but removed
    and rebuilt."""


# -------------------------------------------------------------------------------------------------
# the compiler

@dataclass(frozen=True)
class Compiler:
    command: tuple[str, ...]  # as given ($CC split like a shell does, or ("cc",))
    path: str                 # the executable, resolved
    label: str                # e.g. "gcc 12.2.0"
    identity: str             # what the cache key covers besides the C source
    flags: tuple[str, ...] = FLAGS  # what it builds with: FLAGS (and GCC_FLAGS for gcc)


_COMPILERS: dict[tuple, Compiler | str] = {}


def _compiler_command() -> tuple[str, ...]:
    cc = os.environ.get("CC", "").strip()
    return tuple(shlex.split(cc)) if cc else ("cc",)


def _label(version_text: str, exe: str) -> str:
    first = version_text.strip().splitlines()[0] if version_text.strip() else ""
    low = version_text.lower()
    family = ("clang" if "clang" in low else "gcc" if ("gcc" in low or "free software foundation" in low)
              else os.path.basename(exe))
    found = re.findall(r"\b\d+\.\d+(?:\.\d+)*\b", first)
    return f"{family} {found[-1]}" if found else family


def _run(cmd, timeout: float = 300.0, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL, cwd=cwd)


def _why(p: subprocess.CompletedProcess) -> str:
    lines = [ln.strip() for ln in (p.stderr or p.stdout or "").splitlines() if ln.strip()]
    errors = [ln for ln in lines if "error" in ln.lower()]
    detail = (errors or lines or ["no message"])[0]
    return f"exit status {p.returncode}: {detail[:200]}"


def find_compiler(folder: Path | None = None) -> Compiler:
    """The C compiler ($CC, else `cc`) once it has shown it can build a shared library (a tiny
    probe, built once per compiler into the cache folder); CompileError says why not."""
    cmd = _compiler_command()
    folder = Path(folder) if folder is not None else cache_folder()
    key = (cmd, os.environ.get("PATH", ""), str(folder))
    found = _COMPILERS.get(key)
    if found is None:
        try:
            found = _probe(cmd, folder)
        except CompileError as e:
            found = str(e)
        _COMPILERS[key] = found
    if isinstance(found, str):
        raise CompileError(found)
    return found


def _probe(cmd: tuple[str, ...], folder: Path) -> Compiler:
    shown = " ".join(cmd)
    exe = shutil.which(cmd[0])
    if exe is None:
        raise CompileError(f"no C compiler: {cmd[0]!r} is not on PATH (set CC to one)")
    try:
        p = _run([exe, *cmd[1:], "--version"], timeout=60)
    except (OSError, subprocess.SubprocessError) as e:
        raise CompileError(f"the C compiler {shown!r} does not run ({e})") from None
    if p.returncode != 0:
        raise CompileError(f"the C compiler {shown!r} does not work ('{shown} --version': {_why(p)})")
    version = p.stdout or p.stderr
    label = _label(version, exe)
    flags = FLAGS + GCC_FLAGS if label.split()[0] == "gcc" else FLAGS
    identity = "\n".join([os.path.realpath(exe), *cmd[1:], version.strip(), " ".join(flags), platform.system(),
                          platform.machine(), f"casadi {ca.__version__}"])
    compiler = Compiler(cmd, exe, label, identity, flags)
    probe = f"probe-{hashlib.sha256(identity.encode()).hexdigest()[:24]}"
    if not (folder / f"{probe}.so").is_file():  # built, never loaded
        _compile("int scara_sym_probe(void) { return 42; }\n", folder, probe, compiler, checksum_in_name=False)
    return compiler


def cache_folder() -> Path:
    """Where compiled libraries live: $SCARA_SYM_CACHE/compiled, else ~/.cache/scara_sym/compiled."""
    root = os.environ.get("SCARA_SYM_CACHE") or Path.home() / ".cache" / "scara_sym"
    return Path(root) / "compiled"


def _sha256_file(path: Path) -> str:
    """The sha256 of a file's bytes (hex)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _compile(source: str, folder: Path, stem: str, compiler: Compiler, checksum_in_name: bool = True,
             extra: tuple[str, ...] = ()) -> Path:
    """Build `source` into a shared library in `folder`, atomically, and return its path:
    `<stem>-<sha256 of the library>.so` (or `<stem>.so` without checksum_in_name), the C source
    kept beside it as <stem>.c. The build happens in a private temporary folder inside `folder`,
    compiling `<stem>.c` from there (so that the library's bytes depend on the source and the
    compiler only, not on a temporary name), and the results are moved into place with os.replace.
    extra: more compiler arguments (include folders), after the compiler's flags."""
    work = folder / f"{stem}.tmp-{os.getpid()}-{secrets.token_hex(4)}"
    shown = " ".join(compiler.command)
    try:
        work.mkdir(parents=True)
        (work / f"{stem}.c").write_text(source, encoding="utf-8")
        t0 = time.perf_counter()
        try:
            p = _run([compiler.path, *compiler.command[1:], *compiler.flags, *extra, f"{stem}.c", "-o", "lib.so", "-lm"],
                     cwd=work)
        except (OSError, subprocess.SubprocessError) as e:
            raise CompileError(f"the C compiler {shown!r} does not run ({e})") from None
        if p.returncode != 0 or not (work / "lib.so").is_file():
            raise CompileError(f"the C compiler {shown!r} failed on {stem[:12]}...c ({_why(p)})")
        target = folder / (f"{stem}-{_sha256_file(work / 'lib.so')}.so" if checksum_in_name else f"{stem}.so")
        os.replace(work / "lib.so", target)
        os.replace(work / f"{stem}.c", folder / f"{stem}.c")
        _log.info("compiled %s in %.2f s", target, time.perf_counter() - t0)
        return target
    except OSError as e:
        raise CompileError(f"cannot write the compiled code to {folder} ({e})") from None
    finally:
        shutil.rmtree(work, ignore_errors=True)


_CHECKED_NAME = re.compile(r"(?P<key>[0-9a-f]{64})-(?P<sha>[0-9a-f]{64})\.so")
_KEY_SYMBOL = "scara_sym_key"


def _key_function(key: str, export: str = "CASADI_SYMBOL_EXPORT ") -> str:
    """C for the function every library exports: the key of its cache entry."""
    return (f"\n/* the cache key of this library (scara_sym.compiled) */\n"
            f"{export}const char* {_KEY_SYMBOL}(void) {{ return \"{key}\"; }}\n")


def _verified(folder: Path, key: str) -> tuple[Path | None, list[tuple[Path, str]]]:
    """(a library of the entry `key` whose bytes match the checksum in its name, or None;
    [(file, what is wrong), ...] for every other file of the entry). Reads, never loads."""
    good, bad = None, []
    try:  # only `<key>-<sha256>.so` is ever loaded: other names (an older scara-sym's `<key>.so`) are passed over
        candidates = sorted(folder.glob(f"{key}-*.so"))
    except OSError:
        candidates = []
    for path in candidates:
        m = _CHECKED_NAME.fullmatch(path.name)
        if m is None or m["key"] != key:
            continue
        try:
            data = path.read_bytes()
        except OSError as e:
            bad.append((path, f"unreadable ({e.strerror or e})"))
            continue
        got = hashlib.sha256(data).hexdigest()
        if got != m["sha"]:
            bad.append((path, f"its sha256 {got[:16]}... does not match the {m['sha'][:16]}... in its name "
                              f"(truncated, damaged or replaced after it was built; {len(data)} bytes)"))
        elif good is None:
            good = path
    return good, bad


def _distrust(path: Path, why: str, name: str, rebuilt: bool) -> None:
    """Warn (once: the file is removed) that a cached library is not loaded, and why."""
    try:
        path.unlink()
    except FileNotFoundError:
        pass
    except OSError as e:
        why += f"; it cannot be removed ({e.strerror or e})"
    warnings.warn(f"scara-sym: the cached compiled library {path} of {name} is not trusted: {why}; it was not loaded"
                  + (", and the library is rebuilt" if rebuilt else ""), CacheWarning, stacklevel=4)


class _Untrusted(Exception):
    """A library passed its checksum but reports the key of another cache entry."""


# -------------------------------------------------------------------------------------------------
# one Function -> (single, mapped) compiled Functions

# sha256 -> (single, maps): a library already loaded in this process is not loaded again (the
# most recent ones; a FastFunction keeps its own references)
_LOADED: dict[str, tuple] = {}
_LOADED_MAX = 256


def _static_helpers(source: str) -> str:
    """CodeGenerator's C with its small helpers (casadi_sq, casadi_fabs, casadi_fmin, ...) made static.
    They are written with external linkage, which in a -fPIC library the compiler may not inline
    (another library could interpose them): every x^2 or |x| would be a call through the PLT,
    about 1.7 ns each in a batch. Static, they inline to the same arithmetic (the same bits)."""
    return re.sub(r"^casadi_real (casadi_\w+)\(", r"static casadi_real \1(", source, flags=re.M)


class Built(NamedTuple):
    """What `build` gives for a Function f: the compiled f and maps, and f's C entry point."""
    single: ca.Function              # f, compiled (casadi.external)
    maps: list                       # [(K, compiled f.map(K)), ...], K decreasing
    entry: tuple[int, int] | None    # (address of f's C function, its memory) for scara_sym.native, or None


def _cached_library(source: str, folder: Path, key: str, compiler: Compiler, name: str, load, extra=()):
    """load(path) of the verified library of cache entry `key` in `folder`: built from `source` if
    missing, rebuilt (with a CacheWarning) if the one there fails verification, or does not load,
    or reports another key (load raises _Untrusted / CompileError). Raises CompileError."""
    target, bad = _verified(folder, key)
    fresh = target is None
    for path, why in bad:
        _distrust(path, why, name, rebuilt=fresh)
    if fresh:
        target = _compile(source, folder, key, compiler, extra=extra)
    while True:  # at most twice: a cached library that does not load, or reports another key, is rebuilt once
        try:
            return load(target)
        except _Untrusted as e:
            if fresh:
                try:
                    target.unlink()
                except OSError:
                    pass
                raise CompileError(f"{target}: the library just built for {name} is wrong: {e}") from None
            _distrust(target, str(e), name, rebuilt=True)
        except CompileError:
            if fresh:
                raise
            _log.info("rebuilding %s: it does not load", target)
        target, fresh = _compile(source, folder, key, compiler, extra=extra), True


def build(f: ca.Function, compiler: Compiler, folder: Path, chunks=(CHUNK, SMALL_CHUNK)) -> Built:
    """Built(single, [(K, mapped), ...], entry): f and f.map(K, "serial") for each K in `chunks`, as
    compiled Functions (casadi.external) from one library in `folder`, and the address of f's C
    function, built if missing, rebuilt (with a CacheWarning) if the one there fails verification.
    Raises CompileError."""
    base = f"scara_sym_{f.name()}"
    chunks = sorted({int(k) for k in chunks}, reverse=True)
    mapped = [f.map(f"{base}_map{k}", "serial", k, [], []) for k in chunks]
    cg = ca.CodeGenerator(base, {"with_header": False})
    cg.add(f)
    for fm in mapped:
        cg.add(fm)
    source = _static_helpers(cg.dump())
    key = hashlib.sha256((source + "\0" + compiler.identity).encode()).hexdigest()
    if key in _LOADED:
        return _LOADED[key]
    source += _key_function(key)
    loaded = _cached_library(source, Path(folder), key, compiler, f.name(), lambda target: _load(f, mapped, target, key))
    if len(_LOADED) >= _LOADED_MAX:
        _LOADED.pop(next(iter(_LOADED)))
    _LOADED[key] = loaded
    return loaded


def _open(loader, target: Path, key: str, what: str):
    """The verified library `target` opened with `loader` (ctypes.CDLL, or PyDLL for the native call
    path) once it has reported `key`. Raises _Untrusted (no key, another key) or CompileError."""
    try:
        lib = loader(str(target))
    except OSError as e:
        raise CompileError(f"{target}: cannot load {what} ({str(e).strip()[:200]})") from None
    try:
        reported = getattr(lib, _KEY_SYMBOL)
    except AttributeError:
        raise _Untrusted(f"it exports no {_KEY_SYMBOL}() (not built by scara-sym)") from None
    reported.restype, reported.argtypes = ctypes.c_char_p, []
    reported = reported().decode("ascii", "replace")
    if reported != key:
        raise _Untrusted(f"it was built for the cache entry {reported[:16]}..., not {key[:16]}... "
                         f"(the library of another Function or parameter set)")
    return lib


def _load(f: ca.Function, mapped, target: Path, key: str) -> Built:
    """The compiled Functions from the verified library `target`, after it has reported `key`.
    Raises _Untrusted (another key) or CompileError (does not load, or does not match f)."""
    lib = _open(ctypes.CDLL, target, key, f"the compiled {f.name()}")
    try:
        single = ca.external(f.name(), str(target))
        maps = [ca.external(fm.name(), str(target)) for fm in mapped]
    except RuntimeError as e:
        raise CompileError(f"{target}: cannot load the compiled {f.name()} "
                           f"({str(e).strip().splitlines()[-1][:200]})") from None
    for g, ref in zip([single, *maps], [f, *mapped]):
        same = (g.n_in() == ref.n_in() and g.n_out() == ref.n_out()
                and all(g.sparsity_in(i) == ref.sparsity_in(i) for i in range(ref.n_in()))
                and all(g.sparsity_out(i) == ref.sparsity_out(i) for i in range(ref.n_out())))
        if not same:
            raise CompileError(f"{target}: the compiled {g.name()} does not match its Function's inputs and outputs")
    return Built(single, [(fm.size2_in(0), g) for fm, g in zip(mapped, maps)], _entry(lib, f.name()))


def _entry(lib, name: str) -> tuple[int, int] | None:
    """(address, memory) of the C function `name` of a loaded CasADi library, or None when its
    integers are not the 64-bit ones scara_sym.native expects."""
    try:
        int_size = getattr(lib, f"scara_sym_{name}_casadi_int_size")
        int_size.restype, int_size.argtypes = ctypes.c_int, []
        checkout = getattr(lib, f"{name}_checkout")
        checkout.restype, checkout.argtypes = ctypes.c_int, []
        address = ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
    except AttributeError:
        return None
    if int_size() != 8 or not address:
        return None
    return address, checkout()


# -------------------------------------------------------------------------------------------------
# batch kernels (scara_sym.batch_kernel): one library per Function, built on its first large batch

# key -> (the loaded library, the kernel's address): loaded libraries stay loaded
_KERNELS: dict[str, tuple] = {}


def build_kernel(f: ca.Function, compiler: Compiler, folder: Path) -> int | None:
    """The address of f's batch kernel (scara_sym.batch_kernel) from its own library in
    `folder`/kernel, built if missing and verified like every library (checksum in the name, key
    reported); None when f has no kernel (an operation it does not handle, or too many
    instructions). Raises CompileError."""
    source = batch_kernel.library_source(f, f.name())
    if source is None:
        return None
    key = hashlib.sha256((source + "\0" + compiler.identity).encode()).hexdigest()
    if key not in _KERNELS:
        symbol = batch_kernel.kernel_name(f.name())

        def load(target: Path):
            lib = _open(ctypes.CDLL, target, key, f"the batch kernel of {f.name()}")
            try:
                address = ctypes.cast(getattr(lib, symbol), ctypes.c_void_p).value
            except AttributeError:
                raise CompileError(f"{target}: it exports no {symbol}()") from None
            return lib, address

        _KERNELS[key] = _cached_library(source + _key_function(key, export=""), Path(folder) / "kernel", key,
                                        compiler, f"the batch kernel of {f.name()}", load)
    return _KERNELS[key][1]


# -------------------------------------------------------------------------------------------------
# the native call path (scara_sym.native): one extension per compiler, Python and numpy

# (compiler identity, folder) -> make, or why there is none
_NATIVE: dict[tuple[str, str], object] = {}


def _native_flags() -> tuple[tuple[str, ...], str]:
    """(the include arguments for Python's and numpy's headers, what the cache key covers of them)."""
    import sysconfig

    import numpy

    py, npy = sysconfig.get_paths()["include"], numpy.get_include()
    if not (Path(py) / "Python.h").is_file():
        raise CompileError(f"no Python.h in {py} (install Python's development headers)")
    identity = "\n".join([sys.version, sysconfig.get_config_var("SOABI") or "", py, f"numpy {numpy.__version__}", npy])
    return ("-I", py, "-I", npy), identity


def native_maker(compiler: Compiler, folder: Path):
    """scara_sym.native's `make`, from its library in `folder`/native (built once per compiler, Python
    and numpy; verified like every library: checksum in the name, key reported); CompileError says why not."""
    got = _NATIVE.get((compiler.identity, str(folder)))
    if got is None:
        try:
            got = _native_maker(compiler, Path(folder) / "native")
        except CompileError as e:
            got = str(e)
        _NATIVE[(compiler.identity, str(folder))] = got
    if isinstance(got, str):
        raise CompileError(got)
    return got


def _native_maker(compiler: Compiler, folder: Path):
    from .native import ENTRY, SOURCE

    extra, identity = _native_flags()
    key = hashlib.sha256((SOURCE + "\0" + compiler.identity + "\0" + identity).encode()).hexdigest()

    def load(target: Path):
        lib = _open(ctypes.PyDLL, target, key, "the native call path")
        try:
            entry = getattr(lib, ENTRY)
        except AttributeError:
            raise CompileError(f"{target}: it exports no {ENTRY}()") from None
        entry.restype, entry.argtypes = ctypes.py_object, []
        try:
            return entry()
        except Exception as e:  # numpy's C API would not import
            raise CompileError(f"{target}: the native call path does not start ({e})") from None

    source = SOURCE + _key_function(key, export="")
    return _cached_library(source, folder, key, compiler, "the native call path", load, extra)


# -------------------------------------------------------------------------------------------------
# backends: what a Robot (its FastFunctions) evaluates with

class InterpretedBackend:
    """CasADi's SX virtual machine (no compiler)."""

    kind = "interpreted"

    def __init__(self, why: str = ""):
        self.why = why

    @property
    def description(self) -> str:
        return "interpreted (casadi SX VM" + (f"; {self.why}" if self.why else "") + ")"

    def build(self, f: ca.Function, batched: bool = True):
        return None

    def native(self):
        return None

    def kernel(self, f: ca.Function):
        return None

    def register(self, user) -> None:
        pass

    def __repr__(self):
        return f"<{self.description}>"


# (compiler identity, folder) -> why building failed: later Robots go straight to the interpreter
_FAILED: dict[tuple[str, str], str] = {}


class CompiledBackend:
    """Builds each Function on its first call (`build`); in non-strict mode a failure warns once
    and switches every FastFunction of this backend to the interpreter."""

    def __init__(self, compiler: Compiler, folder: Path, strict: bool = False, chunks=None, native: bool = True,
                 kernel_points: int = KERNEL_POINTS):
        self.compiler, self.folder, self.strict = compiler, Path(folder), strict
        #: a batch of at least this many points builds its Function's kernel (`kernel`)
        self.kernel_points = max(1, int(kernel_points))
        self.chunks = tuple(sorted({int(k) for k in (chunks or (CHUNK, SMALL_CHUNK))}, reverse=True))
        self.failed = _FAILED.get((compiler.identity, str(self.folder)), "") if not strict else ""
        self._users: weakref.WeakSet = weakref.WeakSet()
        # the native call path (scara_sym.native): None until first asked for; False with native=False
        self._native = None if native else False
        self.native_missing = "" if native else "left out (native=False)"

    @property
    def kind(self) -> str:
        return "interpreted" if self.failed else "compiled"

    @property
    def description(self) -> str:
        if self.failed:
            return f"interpreted (casadi SX VM; {self.failed})"
        calls = (f"; single calls through numpy buffers: no native call path ({self.native_missing})"
                 if self.native_missing else "")
        return (f"compiled ({self.compiler.label} {FLAGS[0]}, cache {self.folder}{os.sep}<sha256>.so "
                f"per function, built on first call{calls})")

    def native(self):
        """scara_sym.native's `make`, or None: no native call path (`native_missing` says why; the
        Functions still run compiled, through the numpy buffers of scara_sym._calls). Built on the
        first call; a failure is logged (INFO) and remembered, never raised: the buffer path is the fallback."""
        if self._native is None:
            try:
                self._native = native_maker(self.compiler, self.folder)
            except CompileError as e:
                self._native, self.native_missing = False, str(e)
                _log.info("no native call path: %s", e)
        return self._native or None

    def kernel(self, f: ca.Function) -> int | None:
        """The address of f's batch kernel (`build_kernel`), or None: f has none, or building it
        failed (logged at INFO, never raised: the batch then evaluates f point by point)."""
        if self.failed:
            return None
        try:
            return build_kernel(f, self.compiler, self.folder)
        except CompileError as e:
            _log.info("no batch kernel for %s: %s", f.name(), e)
            return None

    def register(self, user) -> None:
        """A FastFunction to switch to the interpreter should building fail (user._use_interpreter())."""
        self._users.add(user)

    def build(self, f: ca.Function, batched: bool = True):
        """Built(single, [(K, mapped), ...], entry) compiled Functions for f, or None: use the interpreter.
        batched=False: f alone, no mapped copies (a Function never called on a batch, such as a whole
        simulation loop, whose maps would cost seconds of CasADi and compiler time and be unused)."""
        if self.failed:
            return None
        try:
            return build(f, self.compiler, self.folder, self.chunks if batched else ())
        except CompileError as e:
            if self.strict:
                raise
            self._fail(f"compiling {f.name()} failed: {e}")
            return None

    def _fail(self, why: str) -> None:
        self.failed = why
        _FAILED[(self.compiler.identity, str(self.folder))] = why
        warnings.warn(f"scara-sym: {why}; using the CasADi interpreter instead "
                      "(set SCARA_SYM_BACKEND=interpreted to silence this)", CompilerWarning, stacklevel=5)
        for user in list(self._users):
            user._use_interpreter()

    def __repr__(self):
        return f"<{self.description}>"


def select_backend(choice: str | None = None):
    """The backend for `choice` ("auto", "compiled", "interpreted"; None: $SCARA_SYM_BACKEND, else
    "auto"). "auto" without a working compiler warns and interprets; "compiled" raises CompileError."""
    source = "backend"
    if choice is None:
        choice, source = os.environ.get("SCARA_SYM_BACKEND", "").strip() or "auto", "SCARA_SYM_BACKEND"
    if not isinstance(choice, str) or choice.strip().lower() not in BACKENDS:
        raise InputError(f"{source}={choice!r}: expected one of {', '.join(BACKENDS)}")
    choice = choice.strip().lower()
    if choice == "interpreted":
        return InterpretedBackend()
    folder = cache_folder()
    try:
        compiler = find_compiler(folder)
    except CompileError as e:
        if choice == "compiled":
            raise CompileError(f"backend 'compiled': {e}") from None
        warnings.warn(f"scara-sym: {e}; using the CasADi interpreter instead "
                      "(set SCARA_SYM_BACKEND=interpreted to silence this)", CompilerWarning, stacklevel=4)
        return InterpretedBackend(str(e))
    backend = CompiledBackend(compiler, folder, strict=(choice == "compiled"))
    if backend.failed:
        return InterpretedBackend(backend.failed)
    return backend
