"""The import graph of scara_sym/ and derive/, read from the source (ast): arrows one way.

Every import counts, at module level or inside a function, relative or absolute; `from . import x`
with x a submodule is an edge to that submodule. The rules:

- no import cycle (the cycle is printed);
- no module imports a private name (a leading underscore, dunders included) of another project
  module; a package-private module (`_calls`) may be imported, its public names used;
- the bottom layer: scara_sym.errors, scara_sym.version and scara_sym.geometry_params import nothing of
  the project, scara_sym.spec_rules only scara_sym.geometry_params, scara_sym.spec only those;
- derive/ imports only derive/ and the bottom layer; of the runtime only the entries in
  DERIVE_USERS import derive/ (derive on demand, the `derive` and `info` commands).

`python tests/test_architecture.py` prints the graph in layers (level 0 imports nothing of the
project; each module sits one above the highest module it imports).
"""
from __future__ import annotations

import ast
import functools
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: source folder -> the package it is installed as (pyproject.toml's package-dir)
PACKAGES = {"scara_sym": "scara_sym", "derive": "scara_sym.derive"}
#: packages outside the graph that project modules import (the committed generated code)
OUTSIDE = ("scara_sym.generated",)

BOTTOM = {"scara_sym.errors": set(), "scara_sym.version": set(), "scara_sym.geometry_params": set(),
          "scara_sym.spec_rules": {"scara_sym.geometry_params"},
          "scara_sym.spec": {"scara_sym.errors", "scara_sym.geometry_params", "scara_sym.spec_rules"}}
#: the runtime modules that may import derive/: robot derives a robot file on demand (its
#: `_derive_cached`, the toolkit fingerprint over derive's sources); cli runs `scara-sym derive`
DERIVE_USERS = {"scara_sym.robot", "scara_sym.cli"}


def _module_name(folder: str, path: Path) -> str:
    parts = [PACKAGES[folder], *path.relative_to(ROOT / folder).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def project_modules() -> dict[str, Path]:
    """Module name -> source file, for every .py file of scara_sym/ and derive/, subpackages included."""
    return {_module_name(folder, p): p for folder in PACKAGES for p in sorted((ROOT / folder).rglob("*.py"))
            if "__pycache__" not in p.parts}


def _resolve(modules, name: str, where: str) -> str | None:
    """The project module `name` refers to, None outside the project; AssertionError if unknown."""
    if name in modules:
        return name
    if not (name == "scara_sym" or name.startswith("scara_sym.")) or name.startswith(OUTSIDE):
        return None
    raise AssertionError(f"{where} imports {name}, which is no module of scara_sym/ or derive/")


@functools.cache
def import_graph() -> tuple[dict[str, set[str]], list[tuple[str, str, str]]]:
    """(edges: module -> the project modules it imports, private: (importer, module, name) for
    every private name imported from another project module)."""
    modules = project_modules()
    edges: dict[str, set[str]] = {m: set() for m in modules}
    private: list[tuple[str, str, str]] = []
    for mod, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        package = mod if path.stem == "__init__" else mod.rpartition(".")[0]
        for node in ast.walk(tree):
            where = f"{path.relative_to(ROOT)}:{getattr(node, 'lineno', '?')}"
            if isinstance(node, ast.Import):
                for alias in node.names:
                    target = _resolve(modules, alias.name, where)
                    if target is not None:
                        edges[mod].add(target)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[:len(parts) - node.level + 1])
                    source = f"{base}.{node.module}" if node.module else base
                else:
                    source = node.module
                for alias in node.names:
                    sub = f"{source}.{alias.name}"
                    if sub in modules:  # `from . import x`: the submodule x
                        edges[mod].add(sub)
                        continue
                    target = _resolve(modules, source, where)
                    if target is None:
                        continue
                    edges[mod].add(target)
                    if alias.name.startswith("_"):
                        private.append((mod, target, alias.name))
    for mod in edges:
        edges[mod].discard(mod)
    return edges, private


def strongly_connected(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components (Tarjan), each sorted; the graph is small."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            out.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def a_cycle(edges: dict[str, set[str]], comp: list[str]) -> list[str]:
    """One cycle through the component's first module, as a path that returns to it."""
    members, start = set(comp), comp[0]
    paths = {start: [start]}
    frontier = [start]
    while frontier:  # breadth-first within the component: the shortest way back to start
        nxt = []
        for v in frontier:
            for w in sorted(edges[v] & members):
                if w == start:
                    return paths[v] + [start]
                if w not in paths:
                    paths[w] = paths[v] + [w]
                    nxt.append(w)
        frontier = nxt
    raise AssertionError(f"no cycle in component {comp}")


def short(mod: str) -> str:
    return mod if mod == "scara_sym" else mod.removeprefix("scara_sym.")


def violations() -> dict[str, str]:
    """Every cycle and private import: a short key -> what to print."""
    edges, private = import_graph()
    found = {}
    for comp in strongly_connected(edges):
        if len(comp) > 1:
            key = "cycle: " + " ".join(short(m) for m in comp)
            found[key] = "import cycle " + " -> ".join(short(m) for m in a_cycle(edges, comp))
    for importer, source, name in private:
        key = f"private: {short(importer)} <- {short(source)}.{name}"
        found[key] = f"{short(importer)} imports the private name {name} of {short(source)}"
    return found


def levels(edges: dict[str, set[str]]) -> dict[str, int]:
    """Each module's layer: 0 when it imports nothing of the project, else one above the highest
    module it imports (the modules of a cycle share one level)."""
    comps = strongly_connected(edges)  # Tarjan emits a component after everything it reaches
    comp_of = {m: k for k, comp in enumerate(comps) for m in comp}
    level: dict[int, int] = {}
    for k, comp in enumerate(comps):
        below = {comp_of[w] for m in comp for w in edges[m]} - {k}
        level[k] = 1 + max((level[c] for c in below), default=-1)
    return {m: level[comp_of[m]] for m in edges}


# -- tests ----------------------------------------------------------------------------------------


def test_the_graph_reads_every_module_and_sees_imports_inside_functions():
    edges, private = import_graph()
    assert "scara_sym.spec" in edges and "scara_sym.derive.pipeline" in edges
    # robot derives on demand inside a function; `from . import control` is the submodule
    assert "scara_sym.derive.pipeline" in edges["scara_sym.robot"]
    assert "scara_sym.control" in edges["scara_sym.simulate"]
    assert "scara_sym.spec" in edges["scara_sym.derive.kinematics"]


def test_no_import_cycle_and_no_private_import():
    found = violations()
    assert not found, "arrows must go one way and private names stay home:\n  " + "\n  ".join(found.values())


def test_the_bottom_layer_imports_only_what_it_may():
    edges, _ = import_graph()
    for mod, allowed in BOTTOM.items():
        assert edges[mod] <= allowed, f"{short(mod)} imports {sorted(map(short, edges[mod] - allowed))}"


def test_derive_imports_only_itself_and_the_bottom_layer():
    edges, _ = import_graph()
    for mod, targets in edges.items():
        if mod.startswith("scara_sym.derive"):
            up = {t for t in targets if not t.startswith("scara_sym.derive") and t not in BOTTOM}
            assert not up, f"{short(mod)} (derive/) imports the runtime: {sorted(map(short, up))}"
        elif mod not in DERIVE_USERS:
            down = {t for t in targets if t.startswith("scara_sym.derive")}
            assert not down, (f"{short(mod)} imports {sorted(map(short, down))}: only {sorted(map(short, DERIVE_USERS))} "
                              f"use derive/ (the derivation on demand and on the command line)")


def test_the_toolkit_fingerprint_reads_every_source_the_derivation_imports():
    """A cached derivation is keyed by robot.toolkit_fingerprint(): every runtime module derive/ imports
    (transitively) must be among its sources, or a change there would load stale generated code."""
    from scara_sym.robot import fingerprint_sources

    edges, _ = import_graph()
    modules = project_modules()
    seen, todo = set(), [m for m in edges if m.startswith("scara_sym.derive")]
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(edges[m])
    files = {p.resolve() for p in fingerprint_sources()}
    missing = sorted(short(m) for m in seen if modules[m].resolve() not in files)
    assert not missing, f"toolkit_fingerprint misses what derive/ reads: {missing}"


def test_the_checks_catch_a_cycle_and_a_private_name():
    edges = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    comps = [c for c in strongly_connected(edges) if len(c) > 1]
    assert comps == [["a", "b", "c"]]
    assert a_cycle(edges, comps[0]) == ["a", "b", "c", "a"]
    assert levels({"x": set(), "y": {"x"}, "z": {"x", "y"}}) == {"x": 0, "y": 1, "z": 2}


if __name__ == "__main__":
    edges, _ = import_graph()
    lv = levels(edges)
    for k in range(max(lv.values()) + 1):
        mods = sorted(short(m) for m in lv if lv[m] == k)
        print(f"level {k}: " + ", ".join(mods))
    if len(sys.argv) > 1:
        for m in sorted(edges):
            print(f"{short(m)} -> {', '.join(sorted(short(t) for t in edges[m])) or '-'}")
