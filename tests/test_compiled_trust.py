"""The cache of compiled code is verified before it is loaded (scara_sym.compiled, issue 10 items 3-4):
a library copied over another entry, truncated, with bytes flipped, without its checksum, or
claiming another Function's key is never loaded; it is rebuilt with a warning naming the file, and
the numbers are right (checked against CasADi's interpreter, which runs no C code).

Each damaged cache is loaded in a fresh process, so that a crash in dlopen (SIGBUS / SIGSEGV, as
before the fix) shows as a failed test with the signal, not as a dead pytest."""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import have_compiler

import scara_sym
from scara_sym import compiled

ROOT = Path(__file__).resolve().parents[1]
Q = [0.3, -0.7, 0.12, 1.1]
HEAVIER = 5.0  # kg added to m_4 for "another parameter set"




pytestmark = pytest.mark.skipif(not have_compiler(), reason="no working C compiler")

# a later run: the default robot's mass matrix through the compiled backend, every warning recorded
_LATER_RUN = textwrap.dedent("""
    import json, warnings
    import numpy as np
    import scara_sym
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = scara_sym.load(backend="compiled")
        M = robot.mass_matrix(np.array(%r))
        engine = robot.calls["mass_matrix"].engine
    print(json.dumps({"M": M.tolist(), "engine": engine,
                      "warnings": [[w.category.__name__, str(w.message)] for w in caught]}))
""" % (Q,))


# the first run: the default robot's compiled mass matrix, then the same Function's for another
# parameter set; which library is which
_FIRST_RUN = textwrap.dedent("""
    import json
    from pathlib import Path
    import numpy as np
    import scara_sym
    folder = Path(scara_sym.compiled.cache_folder())
    libraries = lambda: {p.name for p in folder.glob("*.so") if not p.name.startswith("probe-")}
    robot = scara_sym.load(backend="compiled")
    M = robot.mass_matrix(np.array(%r))
    (own,) = libraries()
    heavy = robot.with_params(m_4=robot.params[robot.param_names.index("m_4")] + %r)
    M_heavy = heavy.mass_matrix(np.array(%r))
    (foreign,) = libraries() - {own}
    print(json.dumps({"own": own, "foreign": foreign, "M": M.tolist(), "M_heavy": M_heavy.tolist(),
                      "engines": [r.calls["mass_matrix"].engine for r in (robot, heavy)]}))
""" % (Q, HEAVIER, Q))


def _run(script: str, cache: Path) -> dict:
    env = dict(os.environ, SCARA_SYM_CACHE=str(cache))
    env.pop("SCARA_SYM_BACKEND", None)
    p = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert p.returncode == 0, f"the run ended with status {p.returncode} (negative: killed by that signal)\n" \
                              f"{p.stderr[-2000:]}"
    return json.loads(p.stdout.strip().splitlines()[-1])


@pytest.fixture()
def cache(tmp_path, reference):
    """A private cache holding the default robot's compiled mass matrix, and the library of the same
    Function for another parameter set (m_4 + 5 kg), built by another process (this one never maps
    them, so that damaging them here cannot crash pytest): (folder, own library, foreign library)."""
    first = _run(_FIRST_RUN, tmp_path)
    assert first["engines"] == ["compiled", "compiled"]
    np.testing.assert_allclose(np.array(first["M"]), reference, rtol=1e-13, atol=1e-13)
    assert not np.allclose(first["M_heavy"], reference, rtol=1e-3)  # the foreign library is told apart
    folder = tmp_path / "compiled"
    return folder, folder / first["own"], folder / first["foreign"]


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def reference():
    """The mass matrix at Q from CasADi's SX interpreter (no C code)."""
    return scara_sym.load(backend="interpreted").mass_matrix(np.array(Q))


def _later_run(folder: Path) -> dict:
    return _run(_LATER_RUN, folder.parent)


def _check(run: dict, reference, damaged: Path, why: str):
    np.testing.assert_allclose(np.array(run["M"]), reference, rtol=1e-13, atol=1e-13)
    assert run["engine"] == "compiled"
    ours = [msg for cat, msg in run["warnings"] if cat == "CacheWarning"]
    assert len(ours) == 1, run["warnings"]
    assert str(damaged) in ours[0] and why in ours[0], ours[0]
    assert all(cat == "CacheWarning" for cat, _ in run["warnings"]), run["warnings"]


def _check_clean(folder: Path, reference):
    """After the repair, the cache is trusted again: a further run loads it silently and correctly."""
    run = _later_run(folder)
    np.testing.assert_allclose(np.array(run["M"]), reference, rtol=1e-13, atol=1e-13)
    assert run["warnings"] == []
    assert not list(folder.glob("*.tmp-*"))


def test_another_parameter_sets_library_copied_over_an_entry(cache, reference):
    folder, own, foreign = cache
    shutil.copyfile(foreign, own)
    _check(_later_run(folder), reference, own, "does not match")
    _check_clean(folder, reference)


def test_a_library_truncated_to_half_is_rebuilt(cache, reference):
    folder, own, _ = cache
    data = own.read_bytes()
    own.write_bytes(data[: len(data) // 2])
    _check(_later_run(folder), reference, own, "does not match")
    _check_clean(folder, reference)


def test_bytes_flipped_in_the_middle_are_caught(cache, reference):
    folder, own, _ = cache
    data = bytearray(own.read_bytes())
    rng = np.random.default_rng(10)
    middle = len(data) // 2
    for i in rng.choice(np.arange(middle - 2048, middle + 2048), size=16, replace=False):
        data[i] ^= int(rng.integers(1, 256))
    own.write_bytes(bytes(data))
    _check(_later_run(folder), reference, own, "does not match")
    _check_clean(folder, reference)


def _without_own_library(cache):
    """The cache folder with its entry's library removed: (folder, the entry's key, a foreign library)."""
    folder, own, foreign = cache
    key = own.name[:64]
    for p in folder.glob(f"{key}*.so"):
        p.unlink()
    return folder, key, foreign


def test_a_library_without_its_checksum_is_never_loaded(cache, reference):
    # the layout before the fix, `<key>.so` with nothing to check it by, here holding foreign code:
    # only `<key>-<sha256>.so` names are ever loaded, so it is passed over (silently: an upgrade
    # leaves such files in every user's cache) and the entry is built anew
    folder, key, foreign = _without_own_library(cache)
    legacy = folder / f"{key}.so"
    shutil.copyfile(foreign, legacy)
    _check_clean(folder, reference)
    assert legacy.read_bytes() == foreign.read_bytes()  # not ours to judge or delete: left as it was
    assert len(list(folder.glob(f"{key}-*.so"))) == 1


def test_a_library_reporting_another_key_is_not_trusted(cache, reference):
    # a foreign library under a name whose checksum is its own: the key it was built for gives it away
    folder, key, foreign = _without_own_library(cache)
    disguised = folder / f"{key}-{_sha256(foreign)}.so"
    shutil.copyfile(foreign, disguised)
    _check(_later_run(folder), reference, disguised, "built for")
    _check_clean(folder, reference)


def test_in_process_a_damaged_entry_is_rebuilt_and_the_warning_names_it(cache, reference, monkeypatch):
    folder, own, _ = cache
    monkeypatch.setenv("SCARA_SYM_CACHE", str(folder.parent))
    monkeypatch.delenv("SCARA_SYM_BACKEND", raising=False)
    monkeypatch.setattr(compiled, "_LOADED", {})
    own.write_bytes(own.read_bytes()[:1000])
    with pytest.warns(compiled.CacheWarning, match=r"(?s)" + str(own).replace(".", r"\.") + ".*does not match"):
        M = scara_sym.load(backend="compiled").mass_matrix(np.array(Q))
    np.testing.assert_allclose(M, reference, rtol=1e-13, atol=1e-13)


def test_the_library_name_carries_its_checksum(cache):
    # the layout that makes the check possible: <key>-<sha256 of the file>.so, the C source as <key>.c
    folder, own, foreign = cache
    for lib in (own, foreign):
        key, _, sha = lib.stem.partition("-")
        assert len(key) == 64 and sha == _sha256(lib)
        assert (folder / f"{key}.c").is_file()


def test_a_loaded_library_keeps_working_when_its_entry_is_rebuilt(cache, reference, monkeypatch):
    # a Robot of this process uses the library; the file is then replaced by a damaged copy (a new
    # file, as a copy tool that writes elsewhere and renames does) and a later Robot rebuilds it
    folder, own, _ = cache
    monkeypatch.setenv("SCARA_SYM_CACHE", str(folder.parent))
    monkeypatch.delenv("SCARA_SYM_BACKEND", raising=False)
    monkeypatch.setattr(compiled, "_LOADED", {})
    first = scara_sym.load(backend="compiled")
    np.testing.assert_allclose(first.mass_matrix(np.array(Q)), reference, rtol=1e-13, atol=1e-13)
    data = own.read_bytes()
    own.unlink()
    own.write_bytes(data[: len(data) // 3])
    compiled._LOADED.clear()
    with pytest.warns(compiled.CacheWarning, match="does not match"):
        second = scara_sym.load(backend="compiled")
        M2 = second.mass_matrix(np.array(Q))
    np.testing.assert_allclose(M2, reference, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(first.mass_matrix(np.array(Q)), reference, rtol=1e-13, atol=1e-13)
    assert _sha256(own) == own.stem.partition("-")[2]  # the entry is whole again


# a compiler that builds some other library than the one asked for (no scara_sym_key in it)
_WRONG_CC = """#!/bin/sh
case "$*" in *--version*|*probe-*) exec cc "$@" ;; esac
out=""; prev=""
for a in "$@"; do [ "$prev" = "-o" ] && out="$a"; prev="$a"; done
printf 'int scara_sym_nothing = 1;\\n' > "$out.c"
exec cc -O2 -fPIC -shared "$out.c" -o "$out"
"""


@pytest.mark.skipif(sys.platform == "win32", reason="uses a POSIX shell script as the compiler")
def test_a_fresh_build_that_fails_verification_follows_the_fallback_policy(monkeypatch, tmp_path, reference):
    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path))
    monkeypatch.delenv("SCARA_SYM_BACKEND", raising=False)
    monkeypatch.setattr(compiled, "_LOADED", {})
    cc = tmp_path / "wrong-cc"
    cc.write_text(_WRONG_CC)
    cc.chmod(0o755)
    monkeypatch.setenv("CC", str(cc))
    robot = scara_sym.load(backend="auto")
    with pytest.warns(compiled.CompilerWarning, match="just built for mass_matrix is wrong: it exports no scara_sym_key"):
        M = robot.mass_matrix(np.array(Q))
    np.testing.assert_array_equal(M, reference)  # the interpreter's
    assert robot.backend.startswith("interpreted")
    assert not [p for p in (tmp_path / "compiled").glob("*.so") if not p.name.startswith("probe-")]  # not kept
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(compiled.CompileError, match="exports no scara_sym_key"):
            scara_sym.load(backend="compiled").mass_matrix(np.array(Q))
