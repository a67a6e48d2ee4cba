"""What a new user meets first: the package's attributes, robots by name, `info`, the README's own
examples (the links and docs/api.md's completeness: tests/test_docs.py)."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import scara_sym
from scara_sym import cli
from scara_sym.errors import GeneratedCodeError

ROOT = Path(__file__).resolve().parents[1]


def _python(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return out.stdout


# -- subpackages reachable from `import scara_sym`, lazily ----------------------------------------

def test_subpackages_are_attributes_of_the_package():
    """As the README writes them: `import scara_sym; scara_sym.trajectory.quintic(...)`."""
    got = json.loads(_python(
        "import json, scara_sym\n"
        "q, qd, qdd = scara_sym.trajectory.quintic([0, 0], [1, 2], [0.0, 0.5, 1.0])\n"
        "names = {m: getattr(scara_sym, m).__name__ for m in scara_sym.SUBMODULES}\n"
        "print(json.dumps({'q_end': list(q[-1]), 'names': names}))"))
    assert got["q_end"] == [1.0, 2.0]
    for m in scara_sym.SUBMODULES:
        assert got["names"][m] == f"scara_sym.{m}"
    for m in ("control", "plots", "optimize", "simulate", "sizing", "workspace", "trajectory"):
        assert m in scara_sym.SUBMODULES
        assert m in dir(scara_sym)


def test_import_stays_light():
    """The subpackages are imported on first use: `import scara_sym` loads neither matplotlib nor
    sympy nor the optimiser (the runtime needs casadi and numpy only)."""
    got = json.loads(_python(
        "import json, sys, time\n"
        "t = time.perf_counter(); import scara_sym; dt = time.perf_counter() - t\n"
        "print(json.dumps({'seconds': dt, 'modules': sorted(sys.modules)}))"))
    heavy = {"matplotlib", "sympy", "scara_sym.optimize", "scara_sym.plots", "scara_sym.simulate"}
    assert not heavy & set(got["modules"]), heavy & set(got["modules"])
    print(f"import scara_sym: {got['seconds'] * 1e3:.0f} ms")  # shown with -s; no wall-clock assertion


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'trajectroy'"):
        scara_sym.trajectroy  # noqa: B018


# -- robots by name --------------------------------------------------------------------------------

def test_shipped_robots_are_listed():
    names = scara_sym.shipped_robots()
    assert {"scara_tutorial", "puma560", "ur20"} <= set(names)
    assert all(p.is_file() and p.suffix == ".toml" for p in names.values())


def test_load_finds_a_shipped_robot_by_name(monkeypatch, tmp_path):
    """load("puma560") derives the shipped file (intercepted here: the derivation itself is tested
    in test_six_axis.py); a file of that name in the working directory would come first."""
    import scara_sym.robot as robot_mod

    seen = []

    def fake_derive(path, progress):
        seen.append(Path(path))
        raise RuntimeError("stop here")

    monkeypatch.setattr(robot_mod, "_derive_cached", fake_derive)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(RuntimeError, match="stop here"):
        scara_sym.load("puma560")
    assert seen == [scara_sym.shipped_robots()["puma560"]]


def test_load_default_robot_by_name_uses_the_committed_code():
    robot = scara_sym.load("scara_tutorial")
    assert robot.folder == scara_sym.load().folder
    assert robot.n == 4


def test_unknown_robot_name_lists_the_shipped_ones(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(GeneratedCodeError) as e:
        scara_sym.load("puma_560")
    msg = str(e.value)
    assert "'puma_560'" in msg and "no such robot file or generated folder" in msg
    for name in ("puma560", "scara_tutorial", "ur20"):
        assert name in msg


def test_info_says_where_the_equations_are(capsys):
    assert cli.main(["info"]) == 0
    out = capsys.readouterr().out
    eq = scara_sym.load().folder / "equations.md"
    assert f"closed forms (LaTeX): {eq}" in out


def test_info_by_name_unknown_is_one_line_error(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["info", "no_such_robot"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("scara-sym: error: 'no_such_robot'") and "puma560" in err


# -- documentation inside the repository -----------------------------------------------------------

def test_api_and_conventions_documents_exist_and_are_linked():
    readme = (ROOT / "README.md").read_text()
    for doc in ("docs/api.md", "docs/conventions.md"):
        assert (ROOT / doc).is_file(), doc
        assert f"]({doc})" in readme, f"README does not link {doc}"
    assert "../shared" not in readme


def test_readme_robot_file_example_has_its_own_name():
    """The README's robot-file example must not be named like a shipped robot: deriving it from
    the repository root would otherwise target that robot's generated folder."""
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## The robot file", 1)[1].split("```toml", 1)[1].split("```", 1)[0]
    name = re.search(r'^name\s*=\s*"([^"]+)"', block, re.M).group(1)
    assert name not in scara_sym.shipped_robots()


def test_a_cached_derivation_of_another_toolkit_is_not_loaded(monkeypatch, tmp_path):
    """The derivation cache is keyed by the robot file and the toolkit (derive/ sources, sympy, casadi,
    scara-sym versions): after a toolkit change the stale folder is not reused."""
    import scara_sym.robot as robot_mod

    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path / "cache"))
    path = ROOT / "tests" / "robots" / "one_joint.toml"
    said = []
    first = scara_sym.load(path, progress=said.append)
    assert said, "the first load derives"
    said.clear()
    again = scara_sym.load(path, progress=said.append)
    assert again.folder == first.folder and not said, "the same toolkit reuses the cached folder"
    real = robot_mod.toolkit_fingerprint()
    monkeypatch.setattr(robot_mod, "toolkit_fingerprint", lambda: "another toolkit " + real)
    other = scara_sym.load(path, progress=said.append)
    assert other.folder != first.folder and said, "another toolkit derives anew"
    assert other.folder.parent == first.folder.parent


def test_readme_wall_clock_figures_are_ranges_with_their_machine():
    """Wall-clock claims depend on the machine and its load: the README says what it was measured on
    and gives each as a range, with the command that reproduces it."""
    readme = (ROOT / "README.md").read_text()
    about = readme.split("## About the figures", 1)[1].split("\n## ", 1)[0]
    assert "2-core" in about and "ratio" in about
    rng = r"\d+(?:\.\d+)?-\d+(?:\.\d+)? s"
    prose = " ".join(readme.split())
    for claim in (r"derives and writes in " + rng, r"pictures into DIR \(" + rng, rng + r" for the Puma 560 in all",
                  r"stored outputs \(" + rng, r"a million samples in " + rng):
        assert re.search(claim, prose), f"README: no range where {claim!r} is expected"
