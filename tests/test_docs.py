"""The documentation lives in the repository: every relative link resolves to a file of the
repository (and its #anchor to a heading there), nothing links outside it, and docs/api.md
names every public name the code exports."""
from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = sorted((ROOT / "docs").rglob("*.md"))
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"```.*?```|`[^`\n]*`", re.S)


def _links(path: Path) -> list[str]:
    text = CODE.sub("", path.read_text(encoding="utf-8"))
    return [a or b for a, b in LINK.findall(text)]


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    s = heading.strip().lower().replace("`", "")
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    text = re.sub(r"```.*?```", "", path.read_text(encoding="utf-8"), flags=re.S)
    seen: dict[str, int] = {}
    out = set()
    for m in re.finditer(r"^#{1,6} (.+)$", text, re.M):
        base = _slug(m.group(1))
        k = seen.get(base, 0)
        seen[base] = k + 1
        out.add(base if k == 0 else f"{base}-{k}")
    return out


def _check_links(path: Path) -> list[str]:
    bad = []
    for target in _links(path):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):
            bad.append(f"{path.name}: {target}: links outside the repository")
            continue
        file_part, _, anchor = target.partition("#")
        dest = (path.parent / file_part).resolve() if file_part else path
        try:
            dest.relative_to(ROOT)
        except ValueError:
            bad.append(f"{path.name}: {target}: points outside the repository")
            continue
        if not dest.exists():
            bad.append(f"{path.name}: {target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{path.name}: {target}: no heading with anchor #{anchor} in {dest.name}")
    return bad


def test_docs_exist():
    names = {p.name for p in DOCS}
    assert {"api.md", "conventions.md"} <= names


@pytest.mark.parametrize("path", DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_docs_links_stay_in_the_repository(path):
    assert _check_links(path) == []


@pytest.mark.parametrize("path", [ROOT / "README.md", ROOT / "notebooks" / "README.md"], ids=["README.md", "notebooks/README.md"])
def test_readme_links_stay_in_the_repository(path):
    assert _check_links(path) == []


def test_slug_matches_github():
    assert _slug("scara_sym.plots and scara_sym.animation") == "scara_symplots-and-scara_symanimation"
    assert _slug("Derivation: scara_sym.derive") == "derivation-scara_symderive"
    assert _slug("Frames and D-H") == "frames-and-d-h"


# -- completeness of docs/api.md -------------------------------------------------------------------

def _api_names() -> set[str]:
    """Every identifier written in code style in docs/api.md (dotted names split too)."""
    text = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    names = set()
    for span in re.findall(r"`([^`]+)`", text):
        names.update(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", span))
    return names


MODULES = ["scara_sym", "scara_sym.trajectory", "scara_sym.control", "scara_sym.simulate", "scara_sym.sizing",
           "scara_sym.optimize", "scara_sym.plots", "scara_sym.animation", "scara_sym.transforms",
           "scara_sym.display", "scara_sym.parameters", "scara_sym.identify",
           "scara_sym.study"]
#: modules without __all__: their public functions and classes
EXTRA = {"scara_sym.cartesian": ["cartesian_line", "CartesianPath"],
         "scara_sym.workspace": ["bounds", "monte_carlo", "WorkspaceBounds"],
         "scara_sym.derive.robot_file": ["read_robot", "parse_robot", "RobotSpec", "Joint", "Motor", "LINK_PARAMS",
                                         "GLOBAL_PARAMS"],
         "scara_sym.derive.pipeline": ["derive", "write_generated", "derive_file"],
         "scara_sym.spec": ["read_robot", "parse_robot", "RobotSpec", "Joint", "Motor", "LINK_PARAMS", "GLOBAL_PARAMS",
                            "JOINT_UNITS", "UNIT_KINDS"],
         "scara_sym.protocols": ["RobotLike"],
         "scara_sym.checks": ["per_joint", "state_vector"],
         "scara_sym.spec_text": ["robot_toml", "toml_string", "toml_number", "toml_vector", "toml_comment",
                                 "motor_table"]}


def test_api_names_every_exported_name():
    documented = _api_names()
    missing = []
    for mod in MODULES:
        for name in importlib.import_module(mod).__all__:
            if name not in documented and name != "__version__":
                missing.append(f"{mod}.{name}")
    for mod, names in EXTRA.items():
        importlib.import_module(mod)
        missing += [f"{mod}.{n}" for n in names if n not in documented]
    assert missing == []


def test_api_names_every_robot_member():
    import scara_sym

    robot = scara_sym.load(backend="interpreted")
    public = {n for n in dir(type(robot)) if not n.startswith("_")}
    public |= {n for n in vars(robot) if not n.startswith("_")}
    missing = sorted(public - _api_names())
    assert missing == []


def test_api_names_the_generated_module_and_the_commands():
    import scara_sym
    from scara_sym import cli

    documented = _api_names()
    mod = scara_sym.load(backend="interpreted").module
    public = {n for n in dir(mod) if not n.startswith("_") and n not in ("ca", "math")}
    assert sorted(public - documented) == []
    text = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    sub = next(a for a in cli.build_parser()._actions if a.dest == "command")
    for command in sub.choices:
        assert f"`scara-sym {command}" in text, command
        for action in sub.choices[command]._actions:
            for opt in action.option_strings:
                if opt not in ("-h", "--help"):
                    assert opt in text, f"scara-sym {command} {opt}"
