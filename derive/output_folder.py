"""The output folder of a derivation: what `scara-sym derive` may replace, leftovers of stopped runs,
and the atomic swap (derive/pipeline.py's write_generated uses it).

derive replaces a folder as a whole, so `check_output` takes only a new or empty folder, or one it
wrote itself (its manifest.json) that holds nothing else; one made from a different robot file
(another sha256) only with force=True (`--force`). A symbolic link is followed: the folder it points
to is replaced. Leftovers of killed runs beside the target (.<name>.tmp-<pid>-*, .<name>.old-<pid>-*)
are removed (`remove_leftovers`). The new folder is written beside the target (`make_temporary`) and
swapped in whole (`swap_in`: on Linux in one step, renameat2 RENAME_EXCHANGE, `exchange`; two renames
elsewhere), so a reader never finds the folder without its manifest.
"""
from __future__ import annotations

import ctypes
import errno
import json
import os
import re
import secrets
import shutil
import sys
import time
from pathlib import Path

from scara_sym.errors import GeneratedCodeError
from scara_sym.spec import RobotSpec

from .python_writer import safe_name

#: manifest fields that depend on the run, not on the input (left out of byte comparisons)
VOLATILE_FIELDS = ("derivation_seconds", "total_seconds", "stage_seconds", "stage_cpu_seconds")


def _listing(names: list[str], folder: Path, limit: int = 6) -> str:
    shown = [n + ("/" if (folder / n).is_dir() and not (folder / n).is_symlink() else "") for n in names[:limit]]
    more = f" and {len(names) - limit} more" if len(names) > limit else ""
    return ", ".join(repr(n) for n in shown) + more


def _own_manifest(folder: Path) -> dict | None:
    """The manifest.json `scara-sym derive` wrote in `folder`, or None (missing, unreadable, not ours)."""
    path = folder / "manifest.json"
    if path.is_symlink() or not path.is_file():
        return None
    try:
        m = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(m, dict) or not str(m.get("generated_by", "")).startswith("scara-sym "):
        return None
    if not isinstance(m.get("files"), dict):
        return None
    return m


def check_output(out_dir: str | Path, spec: RobotSpec, force: bool = False) -> Path:
    """The real folder `out_dir` names (a symbolic link followed), after checking that the
    derivation of `spec` may replace it; raises GeneratedCodeError (before any work) when not.

    Replaceable: a folder that does not exist, an empty one, or one `scara-sym derive` wrote (its
    manifest.json) holding only the files that manifest lists (and __pycache__); one made from a
    different robot file (another robot_sha256) only with `force`. Never the current folder or
    one that contains it."""
    out_dir = Path(out_dir)
    if out_dir.is_symlink() and not out_dir.exists():
        raise GeneratedCodeError(f"{out_dir}: a symbolic link to {os.readlink(out_dir)!r}, which does not exist: "
                                 "remove the link or point it at a folder")
    target = Path(os.path.realpath(out_dir))
    shown = str(out_dir) if target == Path(os.path.abspath(out_dir)) else f"{out_dir} (-> {target})"
    if not target.exists():
        return target
    if not target.is_dir():
        raise GeneratedCodeError(f"{shown}: exists and is not a folder; choose another output folder (-o DIR)")
    entries = sorted(os.listdir(target))
    if entries:
        _check_contents(target, shown, entries, spec, force)
    try:
        cwd = Path(os.getcwd()).resolve()
    except OSError:
        cwd = None
    if cwd is not None and (cwd == target or target in cwd.parents):
        raise GeneratedCodeError(f"{shown}: is the current folder or contains it; derive replaces the output "
                                 "folder as a whole, so run it from elsewhere or choose another folder (-o DIR)")
    return target


def _check_contents(target: Path, shown: str, entries: list[str], spec: RobotSpec, force: bool) -> None:
    manifest = _own_manifest(target)
    if manifest is None:
        raise GeneratedCodeError(
            f"{shown}: not empty and not a folder written by scara-sym derive (no manifest.json of its own): it holds "
            f"{_listing(entries, target)}. Derive replaces the output folder as a whole and will not delete them: "
            "choose a new or empty folder (-o DIR)")
    listed = set(manifest["files"]) | {"manifest.json"}
    foreign = [e for e in entries if not e.startswith("__")
               and (e not in listed or (target / e).is_symlink() or not (target / e).is_file())]
    if foreign:
        raise GeneratedCodeError(
            f"{shown}: written by scara-sym derive, but it also holds {_listing(foreign, target)}, which derive did "
            "not write. Derive replaces the folder as a whole and will not delete them: move them out first, or "
            "choose another folder (-o DIR)")
    old = str(manifest.get("robot_sha256", ""))
    if old != spec.text_sha256 and not force:
        made = manifest.get("robot_source")
        made = f"{safe_name(made)}" if made else "another robot file"
        raise GeneratedCodeError(
            f"{shown}: holds the generated code of robot {str(manifest.get('robot', '?'))!r} made from {made} "
            f"(sha256 {old[:12]}...), not from {safe_name(spec.source)} (robot {spec.name!r}, sha256 "
            f"{spec.text_sha256[:12]}...): to replace it, pass --force (force=True); to keep it, write elsewhere "
            "with -o DIR")


_LEFTOVER_AGE = 3600.0  # s: a leftover without a process id counts as abandoned after an hour


def _process_alive(pid: int) -> bool:
    if pid <= 0 or os.name == "nt":  # no signal-0 probe there: never claim a process is gone
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OverflowError:
        return False
    except OSError:  # EPERM: it exists, another user's
        return True
    return True


def remove_leftovers(target: Path) -> list[str]:
    """Remove the temporary folders of stopped runs beside `target`: .<name>.tmp-<pid>-<hex> and
    .<name>.old-<pid>-<hex> whose process is gone (and the older .<name>.tmp-XXXXXXXX,
    .<name>.old-<pid> when abandoned). Only folders with exactly these names; returns their names."""
    target = Path(target)
    pattern = re.compile(rf"\.{re.escape(target.name)}\.(?:tmp|old)-(?:(\d+)-[0-9a-f]{{8}}|(\d+)|([a-z0-9_]{{8}}))")
    removed = []
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return removed
    for entry in entries:
        m = pattern.fullmatch(entry.name)
        if m is None or not entry.is_dir(follow_symlinks=False):
            continue
        pid = m.group(1) or m.group(2)
        if pid is not None:
            gone = not _process_alive(int(pid))
        else:
            try:
                gone = time.time() - entry.stat(follow_symlinks=False).st_mtime > _LEFTOVER_AGE
            except OSError:
                gone = False
        if gone:
            shutil.rmtree(entry.path, ignore_errors=True)
            if not os.path.lexists(entry.path):
                removed.append(entry.name)
    return sorted(removed)


def make_temporary(target: Path) -> Path:
    """A new folder .<name>.tmp-<pid>-<hex> beside `target`, with the permissions of any new folder
    (0o777 less the umask; tempfile.mkdtemp would make it 0o700)."""
    for _ in range(100):
        tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}")
        try:
            os.mkdir(tmp, 0o777)
        except FileExistsError:
            continue
        return tmp
    raise FileExistsError(errno.EEXIST, "no free temporary folder name", str(target.parent))


_AT_FDCWD = -100
_RENAME_EXCHANGE = 2
_renameat2 = None


def exchange(a: Path, b: Path) -> bool:
    """Swap the folders at paths a and b in one step (Linux renameat2 with RENAME_EXCHANGE).
    False when this system or file system cannot (then nothing happened)."""
    global _renameat2
    if not sys.platform.startswith("linux"):
        return False
    if _renameat2 is None:
        try:
            fn = ctypes.CDLL(None, use_errno=True).renameat2
        except (OSError, AttributeError):  # a libc without it (glibc < 2.28, some musl)
            fn = False
        else:
            fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
            fn.restype = ctypes.c_int
        _renameat2 = fn
    if not _renameat2:
        return False
    if _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def swap_in(tmp: Path, target: Path) -> None:
    """Put the complete folder `tmp` at `target` and delete what was there."""
    if not target.exists():
        os.replace(tmp, target)
        return
    if exchange(tmp, target):
        shutil.rmtree(tmp, ignore_errors=True)  # now the previous content
        return
    old = target.with_name(f".{target.name}.old-{os.getpid()}-{secrets.token_hex(4)}")
    os.replace(target, old)
    try:
        os.replace(tmp, target)
    except BaseException:
        os.replace(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)


def masked_manifest(path: Path) -> dict:
    m = json.loads(path.read_text())
    for k in VOLATILE_FIELDS:
        m.pop(k, None)
    return m


def same_content(a: Path, b: Path) -> bool:
    """Two generated folders hold the same files, byte for byte (manifest: volatile fields aside)."""
    fa = sorted(p.name for p in a.iterdir() if not p.name.startswith("__"))
    fb = sorted(p.name for p in b.iterdir() if not p.name.startswith("__"))
    if fa != fb:
        return False
    for fn in fa:
        if fn == "manifest.json":
            if masked_manifest(a / fn) != masked_manifest(b / fn):
                return False
        elif (a / fn).read_bytes() != (b / fn).read_bytes():
            return False
    return True
