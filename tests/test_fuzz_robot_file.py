"""Fuzzing the robot-file reader (issue 10, "Done when"): mutated robot files either fail with a
RobotFileError (a ScaraSymError) or give a spec; a sample of those specs derive into a module that
parses, C that compiles, and an embedded self-test that passes. No other exception and no other
warning than RobotFileWarning may escape.

The mutations start from the tutorial's robot file and the test robots: values replaced (extreme
numbers, 0, negatives, nan/inf, strings, booleans, lists of the wrong length, tables), keys deleted
or added, joints duplicated, dropped or reordered; and, on the text, truncation at a random point,
random characters inserted, lines duplicated or dropped, [[joint]] written [joint]. Hypothesis is
derandomized (the same examples on every run) and keeps no database.
"""
from __future__ import annotations

import ast
import copy
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import scara_sym
from scara_sym.derive.robot_file import RobotSpec, parse_robot
from scara_sym.errors import RobotFileError, RobotFileWarning, ScaraSymError

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = Path(scara_sym.__file__).parent / "robots"
TEXTS = {p.stem: p.read_text(encoding="utf-8")
         for p in [SHIPPED / "scara_tutorial.toml", *sorted((ROOT / "tests" / "robots").glob("*.toml")),
                   SHIPPED / "puma560.toml"]}
DOCS = {name: tomllib.loads(text) for name, text in TEXTS.items()}
#: the robots small enough to derive in about a second (the six-axis ones take half a minute)
DERIVABLE = ("scara_tutorial", "prrr_standard", "twisted_arm")

KEYS = ["name", "description", "convention", "gravity", "base", "tool", "joint", "type", "alpha", "a", "d",
        "theta", "offset", "qlim", "mass", "com", "inertia", "motor", "Jm", "G", "B", "Tc", "peak_torque",
        "max_speed", "note", "masss", "Inertia", "jm", "colour", ""]

EXTREMES = [0, 0.0, -0.0, 1, -1, 0.5, -0.5, 2, 90, 180, 360, -360, math.pi, 2 * math.pi, -2 * math.pi,
            1e-300, 5e-324, -5e-324, 1e-9, 1e3, 1e6, 1e7, -1e7, 1e154, 1e200, -1e200, 1e308, -1e308,
            2 ** 63 - 1, -2 ** 63, 10 ** 30, math.nan, math.inf, -math.inf]
numbers = st.one_of(st.sampled_from(EXTREMES), st.floats(allow_nan=True, allow_infinity=True),
                    st.integers(-10 ** 6, 10 ** 6), st.floats(-10.0, 10.0))
scalars = st.one_of(numbers, st.text(max_size=8), st.booleans())
values = st.one_of(
    scalars,
    st.lists(numbers, max_size=7),
    st.lists(scalars, max_size=4),
    st.lists(st.lists(numbers, min_size=4, max_size=4), min_size=3, max_size=5),  # near-matrices
    st.dictionaries(st.sampled_from(KEYS), numbers, max_size=3),
    st.builds(list), st.builds(dict),  # fresh objects: st.just would share one
)


# ---------------------------------------------------------------------------------------------
# a small TOML writer for the mutated documents (tomllib reads, it does not write)


def _key(k: str) -> str:
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k, ensure_ascii=False)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dump(doc: dict) -> str:
    joints = doc.get("joint")
    as_tables = isinstance(joints, list) and joints and all(isinstance(j, dict) for j in joints)
    out = [f"{_key(k)} = {_value(v)}" for k, v in doc.items() if not (k == "joint" and as_tables)]
    if as_tables:
        for j in joints:
            out.append("\n[[joint]]")
            out.extend(f"{_key(k)} = {_value(v)}" for k, v in j.items())
    return "\n".join(out) + "\n"


def test_the_writer_round_trips_every_robot_file():
    for name, doc in DOCS.items():
        assert tomllib.loads(dump(doc)) == doc, name
        assert parse_robot(dump(doc)).params() == parse_robot(TEXTS[name]).params(), name


# ---------------------------------------------------------------------------------------------
# mutations


def _tables(doc: dict) -> list[dict]:
    """Every table of the document a key can be set in, deleted from or added to."""
    out = [doc]
    joints = doc.get("joint")
    if isinstance(joints, list):
        for j in joints:
            if isinstance(j, dict):
                out.append(j)
                if isinstance(j.get("motor"), dict):
                    out.append(j["motor"])
    return out


def mutate(doc: dict, data) -> None:
    kind = data.draw(st.sampled_from(["set", "set", "set", "scale", "element", "delete", "add", "joints"]))
    table = data.draw(st.sampled_from(_tables(doc)))
    keys = sorted(table)
    if kind in ("set", "scale", "element", "delete") and not keys:
        kind = "add"
    if kind == "set":
        table[data.draw(st.sampled_from(keys))] = data.draw(values)
    elif kind == "scale":  # a plausible number, off by a factor, of the right type
        key = data.draw(st.sampled_from(keys))
        factor = data.draw(st.sampled_from([-1.0, 0.0, 1e-3, 10.0, 57.29577951308232, 1e3, 1e6, 1e9]))
        v = table[key]
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            table[key] = v * factor
        elif isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v):
            table[key] = [x * factor for x in v]
    elif kind == "element":
        key = data.draw(st.sampled_from(keys))
        v = table[key]
        if isinstance(v, list) and v:
            i = data.draw(st.integers(0, len(v) - 1))
            v[i] = data.draw(scalars)
            if data.draw(st.booleans()):
                del v[data.draw(st.integers(0, len(v) - 1))]
    elif kind == "delete":
        del table[data.draw(st.sampled_from(keys))]
    elif kind == "add":
        table[data.draw(st.sampled_from(KEYS) | st.text(max_size=6))] = data.draw(values)
    else:
        joints = doc.get("joint")
        if isinstance(joints, list) and joints:
            op = data.draw(st.sampled_from(["duplicate", "drop", "swap", "all"]))
            i = data.draw(st.integers(0, len(joints) - 1))
            if op == "duplicate":
                joints.insert(i, copy.deepcopy(joints[i]))
            elif op == "drop":
                del joints[i]
            elif op == "swap":
                joints[0], joints[i] = joints[i], joints[0]
            else:
                doc["joint"] = data.draw(values)


def mutate_text(text: str, data) -> str:
    kind = data.draw(st.sampled_from(["truncate", "insert", "delete", "single", "dup_line", "drop_line"]))
    n = len(text)
    if kind == "truncate":
        return text[:data.draw(st.integers(0, n))]
    if kind == "insert":
        at = data.draw(st.integers(0, n))
        junk = data.draw(st.text(min_size=1, max_size=4) | st.sampled_from(list("[]{}=\"'#\n,.\\")))
        return text[:at] + junk + text[at:]
    if kind == "delete":
        at = data.draw(st.integers(0, n))
        return text[:at] + text[at + data.draw(st.integers(1, 20)):]
    if kind == "single" and "[[joint]]" in text:
        k = data.draw(st.integers(0, text.count("[[joint]]") - 1))
        parts = text.split("[[joint]]")
        return "[[joint]]".join(parts[:k + 1]) + "[joint]" + "[[joint]]".join(parts[k + 1:])
    lines = text.splitlines(keepends=True)
    if not lines:
        return text
    i = data.draw(st.integers(0, len(lines) - 1))
    if kind == "dup_line":
        lines.insert(i, lines[i])
    else:
        del lines[i]
    return "".join(lines)


def mutated_file(data, bases=tuple(DOCS)) -> str:
    name = data.draw(st.sampled_from(bases))
    if data.draw(st.integers(0, 4)) == 0:  # the original text, comments and all, damaged as text
        return mutate_text(TEXTS[name], data)
    doc = copy.deepcopy(DOCS[name])
    for _ in range(data.draw(st.integers(1, 3))):
        mutate(doc, data)
    text = dump(doc)
    if data.draw(st.integers(0, 3)) == 0:
        text = mutate_text(text, data)
    return text


def assert_physical(spec: RobotSpec) -> None:
    """What every accepted robot must be, checked here without the reader's rule code: masses > 0;
    inertias positive definite with principal moments obeying the triangle inequality (eigenvalues by
    numpy's general eigvals, not the reader's eigvalsh); motor signs; and no product the dynamics forms
    (m |r|^2, m a^2, G^2 Jm, G^2 B, |G| Tc, m g) anywhere near overflowing."""
    g = math.sqrt(sum(x * x for x in spec.gravity))
    for j in spec.joints:
        xx, yy, zz, xy, yz, xz = j.inertia
        I1, I2, I3 = sorted(np.linalg.eigvals(np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])).real)
        assert I1 > 0 and I3 <= (I1 + I2) * (1 + 1e-6) + 1e-300, (j.name, j.inertia, (I1, I2, I3))
        m = j.motor
        assert j.mass > 0 and m.G != 0 and m.Jm >= 0 and m.B >= 0 and m.Tc[0] >= 0 >= m.Tc[1], j
        assert j.qlim[0] < j.qlim[1], j
        lengths = [*j.com, j.a, j.d, *(j.qlim if j.type == "prismatic" else ())]
        products = [j.mass * x * x for x in lengths] + [m.G ** 2 * m.Jm, m.G ** 2 * m.B, abs(m.G) * m.Tc[0],
                                                        abs(m.G) * m.Tc[1], j.mass * g, max(j.inertia, key=abs)]
        assert all(abs(x) < 1e30 for x in products), (j.name, products)


def read(text: str) -> RobotSpec | None:
    """parse_robot under the property: a spec, or None after a RobotFileError that names the source.
    Any other exception, and any warning but a RobotFileWarning, fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", RobotFileWarning)
        try:
            spec = parse_robot(text, source="fuzz.toml")
        except RobotFileError as e:
            assert isinstance(e, ScaraSymError)
            assert str(e).startswith("fuzz.toml: ") and len(str(e)) > len("fuzz.toml: ") + 10, str(e)
            return None
        assert_physical(spec)
        # what the reader accepts, the parameter-vector rules (with_params, with_payload) accept
        assert spec.with_params(spec.params()).params() == spec.params()
    return spec


FUZZ = settings(deadline=None, derandomize=True, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large])


@settings(FUZZ, max_examples=500)
@given(data=st.data())
def test_mutated_robot_files_are_read_or_refused_cleanly(data):
    read(mutated_file(data))


# ---------------------------------------------------------------------------------------------
# a sample derives: module, C and self-test


def _compiler() -> list[str] | None:
    for cand in (os.environ.get("CC", ""), "gcc", "cc", "clang"):
        cmd = shlex.split(cand)
        if cmd and shutil.which(cmd[0]):
            return cmd
    return None


in_bounds = st.sampled_from([0.0, -0.0, 1e-9, 1e-6, 1e-3, 0.5, -0.5, 3.0, -3.0, 1e3, -1e3, 1e6, 2 * math.pi])


def derivable_file(data) -> str:
    """A small robot with one to three numbers replaced by extremes the reader may still accept."""
    doc = copy.deepcopy(DOCS[data.draw(st.sampled_from(DERIVABLE))])
    for _ in range(data.draw(st.integers(1, 3))):
        j = data.draw(st.sampled_from(doc["joint"]))
        table = j["motor"] if data.draw(st.booleans()) and isinstance(j.get("motor"), dict) else j
        key = data.draw(st.sampled_from(sorted(k for k, v in table.items()
                                               if isinstance(v, (int, float, list)) and k != "qlim")))
        v = data.draw(in_bounds)
        if isinstance(table[key], list):
            table[key][data.draw(st.integers(0, len(table[key]) - 1))] = v
        else:
            table[key] = v
    doc["name"] = "fuzzed"
    return dump(doc)


@pytest.mark.slow
@settings(FUZZ, max_examples=6)
@given(data=st.data())
def test_mutated_robot_files_that_parse_derive_into_working_code(data, tmp_path_factory):
    from scara_sym.derive import c_writer
    from scara_sym.derive.pipeline import derive, write_generated

    text = derivable_file(data)
    spec = read(text)
    assume(spec is not None)
    folder = Path(tempfile.mkdtemp(dir=tmp_path_factory.getbasetemp())) / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", RobotFileWarning)
        try:
            d = derive(spec, text.encode(), progress=lambda msg: None)
            write_generated(d, folder, command="scara-sym derive fuzz.toml", progress=lambda msg: None)
        except ScaraSymError as e:  # e.g. a DerivationError: acceptable when it says what and where
            assert str(e).startswith(f"{spec.name}: ") and len(str(e)) > 30, str(e)
            assert not folder.exists()  # nothing half-written
            return
    ast.parse((folder / f"{spec.name}.py").read_text())
    cc = _compiler()
    if cc is None:
        pytest.skip("no C compiler on PATH: the embedded C cannot be compiled here")
    exe = folder / "selftest"
    cmd = [*cc, *c_writer.TEST_CFLAGS, f"{spec.name}_selftest.c", f"{spec.name}_embedded.c", "-o", str(exe), "-lm"]
    p = subprocess.run(cmd, cwd=folder, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and not p.stderr.strip(), f"{' '.join(cmd)} failed:\n{p.stderr}\n--- robot file:\n{text}"
    run = subprocess.run([str(exe)], cwd=folder, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0 and run.stdout.rstrip().endswith("PASS"), f"{run.stdout}\n--- robot file:\n{text}"
