"""The numeric CasADi Functions of a generated module, serialized in the user cache, so that a second
`scara_sym.load` does not rebuild them.

    funcs = cached_functions(module, p)      # name -> casadi.Function, as module.functions(p)

Building the Functions of a six- or seven-axis arm from its generated module (the SX arithmetic of
every closed form, with the parameter vector folded in) takes seconds; CasADi's serialized form of
the same Functions loads in tens of milliseconds. Only the robot file's own parameter vector
(module.PARAMS) is cached; a Robot with other parameters (`with_params`, `without_motors`) builds
its Functions as before.

The trust rules are scara_sym.compiled's:

* an entry's key is the sha256 of the generated module's bytes, the parameter vector and the CasADi
  version (serialized Functions of another module, other numbers or another CasADi are never read);
* its file is `<cache>/functions/<key>-<sha256>.json`, <cache> being $SCARA_SYM_CACHE or
  ~/.cache/scara_sym and <sha256> the sha256 of the file's bytes: the bytes are checked against it
  before anything is deserialized, the file must name its own key inside, and the Functions must have
  the names, inputs and outputs of the module's SIGNATURES; a file that fails is not used (a
  CacheWarning names it and says why), removed and written again;
* a file is written whole into a private temporary file in the same folder and moved into place with
  os.replace: a reader never sees half a file, and two processes writing the same entry both leave a
  valid one (CasADi's serialization is deterministic: the same bytes). A cache that cannot be
  written is not an error: the Functions are built, as without a cache.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import secrets
import types
import warnings
from pathlib import Path

import casadi as ca

from .compiled import CacheWarning, cache_folder

__all__ = ["cached_functions", "cached_module_code", "functions_folder"]

_NAME = re.compile(r"(?P<key>[0-9a-f]{64})-(?P<sha>[0-9a-f]{64})\.json")
_FORMAT = "scara-sym serialized functions 2"


def functions_folder() -> Path:
    """Where serialized Functions live: beside scara_sym.compiled's folder, <cache>/functions."""
    return cache_folder().parent / "functions"


def _key(module, p) -> str | None:
    path = getattr(module, "__file__", None)
    if not path:
        return None
    try:
        module_sha = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None
    text = "\0".join([_FORMAT, module_sha, ",".join(repr(float(x)) for x in p), f"casadi {ca.__version__}"])
    return hashlib.sha256(text.encode()).hexdigest()


def _expected(module) -> dict[str, tuple[list[str], list[str]]]:
    return {name: (list(ins), list(outs)) for name, (ins, outs, _, _) in module.SIGNATURES.items()}


def _read(path: Path, key: str, module) -> tuple[dict | None, str]:
    """(the Functions of a verified file, "") or (None, what is wrong)."""
    m = _NAME.fullmatch(path.name)
    try:
        data = path.read_bytes()
    except OSError as e:
        return None, f"unreadable ({e.strerror or e})"
    got = hashlib.sha256(data).hexdigest()
    if m is None or got != m["sha"]:
        return None, f"its sha256 {got[:16]}... does not match the checksum in its name ({len(data)} bytes)"
    try:
        doc = json.loads(data)
    except ValueError:
        return None, "not a JSON document"
    if not isinstance(doc, dict) or doc.get("format") != _FORMAT or doc.get("key") != key:
        return None, "it was written for another cache entry"
    funcs, expected = {}, _expected(module)
    try:
        for name, text in doc["functions"]:
            funcs[name] = ca.Function.deserialize(text)
    except (KeyError, TypeError, ValueError, AttributeError, RuntimeError) as e:
        return None, f"its Functions do not deserialize ({str(e).strip()[:120]})"
    if list(funcs) != list(expected) or any(
            (funcs[k].name_in(), funcs[k].name_out()) != (ins, outs) for k, (ins, outs) in expected.items()):
        return None, "its Functions are not the generated module's (names, inputs or outputs differ)"
    return funcs, ""


def _write(folder: Path, key: str, funcs: dict) -> None:
    doc = {"format": _FORMAT, "key": key, "casadi": ca.__version__,
           "functions": [[name, f.serialize()] for name, f in funcs.items()]}  # in the module's order
    _put(folder, key, json.dumps(doc, sort_keys=True).encode(), ".json")


def _candidates(folder: Path, key: str, suffix: str) -> list[Path]:
    """The files of an entry, <key>-*<suffix>, sorted (none when the folder cannot be read)."""
    try:
        return sorted(folder.glob(f"{key}-*{suffix}"))
    except OSError:
        return []


def _put(folder: Path, key: str, data: bytes, suffix: str) -> None:
    """`data` as <folder>/<key>-<sha256 of data><suffix>, written whole to a private temporary file
    first and moved into place (os.replace): atomic, and safe when two processes write the same entry."""
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{key[:16]}.tmp-{os.getpid()}-{secrets.token_hex(4)}"
    try:
        tmp.write_bytes(data)
        os.replace(tmp, folder / f"{key}-{hashlib.sha256(data).hexdigest()}{suffix}")
    finally:
        if tmp.exists():
            tmp.unlink()


def cached_functions(module, p) -> dict:
    """module.functions(p), from the cache when a verified entry exists (module docstring), else built
    (and cached, for the module's own PARAMS)."""
    p = tuple(float(x) for x in p)
    own = tuple(float(x) for x in getattr(module, "PARAMS", ())) == p
    key = _key(module, p) if own else None
    if key is None:
        return module.functions(p)
    folder = functions_folder()
    for path in _candidates(folder, key, ".json"):
        funcs, why = _read(path, key, module)
        if funcs is not None:
            return funcs
        try:
            path.unlink()
        except OSError:
            pass
        warnings.warn(f"scara-sym: the cached serialized Functions {path} are not trusted: {why}; they were not "
                      "used, and are built again", CacheWarning, stacklevel=3)
    funcs = module.functions(p)
    try:
        _write(folder, key, funcs)
    except OSError:
        pass  # a read-only cache: build every time
    return funcs


def _named(code, filename: str):
    """`code` with every code object in it (the module's functions too) naming `filename`: the key is
    the source alone, so an entry written for the same module at another path (another checkout, a
    copied folder) would otherwise show that path in tracebacks and profiles."""
    if code.co_filename == filename:
        return code
    consts = tuple(_named(c, filename) if isinstance(c, types.CodeType) else c for c in code.co_consts)
    return code.replace(co_filename=filename, co_consts=consts)


def cached_module_code(path: Path, source: bytes):
    """The code object of a generated module's `source` (the bytes of `path`), compiled once and kept
    in the cache like the Functions (key: the source's sha256 and the interpreter's bytecode magic;
    name checksum verified before unmarshalling; atomic write). Python's own __pycache__ does the same
    unless bytecode writing is off (PYTHONDONTWRITEBYTECODE), which would leave every load compiling
    a module of some 200 kB."""
    import importlib.util
    import marshal

    key = hashlib.sha256(b"\0".join([_FORMAT.encode(), hashlib.sha256(source).digest(),
                                      importlib.util.MAGIC_NUMBER])).hexdigest()
    folder = functions_folder()
    for cand in _candidates(folder, key, ".code"):
        try:
            data = cand.read_bytes()
        except OSError:
            continue
        if cand.name == f"{key}-{hashlib.sha256(data).hexdigest()}.code" and data[:64] == key.encode():
            try:
                return _named(marshal.loads(data[64:]), str(path))
            except (ValueError, EOFError, TypeError):
                pass
        try:
            cand.unlink()
        except OSError:
            pass
        warnings.warn(f"scara-sym: the cached compiled module {cand} is not trusted (its bytes do not match the "
                      "checksum in its name, or it was written for another module); it is compiled again",
                      CacheWarning, stacklevel=3)
    code = compile(source, str(path), "exec", dont_inherit=True)
    try:
        _put(folder, key, key.encode() + marshal.dumps(code), ".code")
    except OSError:
        pass
    return code
