"""The notebooks: percent-format sources built into .ipynb files, executed, stored with outputs.

    python -m scara_sym.notebooks              # rebuild and execute every notebook, store the outputs
    python -m scara_sym.notebooks 03 06        # only those (a prefix of the file name is enough)
    python -m scara_sym.notebooks --check      # no execution: are the stored notebooks up to date?

A notebook's source is `notebooks/src/NN_name.py`, a Python script in the percent format that
jupytext and most editors read: `# %%` opens a code cell, `# %% [markdown]` a Markdown cell whose
lines are comments (`# text`, or `#` alone for a blank line). The stored notebook is
`notebooks/NN_name.ipynb`: the source's cells, executed top to bottom in a fresh kernel of this
very interpreter (sys.executable, whatever kernels Jupyter has installed), with their outputs.

Regenerating is deterministic where the computation is: cell ids are derived from the cell
index, execution counts run 1, 2, ..., and the timestamps, kernel versions and interpreter
versions that differ between runs are left out of the file.

Needs nbformat, nbclient and ipykernel (the test extra); the runtime of scara_sym does not.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import time
from pathlib import Path

from .errors import ScaraSymError

__all__ = ["NotebookError", "setup", "notebooks_folder", "sources", "parse_percent", "build", "execute", "normalise", "stored_path",
           "problems", "regenerate", "main"]

#: the notebook-level metadata every stored notebook carries (nothing that depends on the run)
KERNELSPEC = {"display_name": "Python 3", "language": "python", "name": "python3"}
REGENERATE = "python -m scara_sym.notebooks"

_MARKER = re.compile(r"^# %%(?P<rest>.*)$")


class NotebookError(ScaraSymError):
    """A notebook source that cannot be built, or a notebook that does not run."""


# the notebooks' temporary folders (setup): kept until the kernel exits, then removed
_SCRATCH: list = []
_NAME = re.compile(r"[A-Za-z0-9_]{1,40}")


def setup(name: str | None = None) -> Path | None:
    """The first line of a notebook: numpy prints arrays with four fixed decimals, and, given the
    notebook's short name, a new temporary folder for its figures is returned, removed when the
    kernel exits: `figures = setup("nb05")`."""
    import tempfile

    import numpy as np

    np.set_printoptions(precision=4, suppress=True, floatmode="fixed")
    if name is None:
        return None
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise NotebookError(f"setup: name {name!r} must be 1 to 40 letters, digits or underscores")
    scratch = tempfile.TemporaryDirectory(prefix=f"scara_sym_{name}_")
    _SCRATCH.append(scratch)
    return Path(scratch.name)


def notebooks_folder() -> Path:
    """notebooks/ of the source tree this package was installed from (an editable install)."""
    return Path(__file__).resolve().parent.parent / "notebooks"


def sources(folder: str | os.PathLike | None = None) -> list[Path]:
    """The notebook sources, notebooks/src/NN_name.py, in order."""
    folder = Path(folder) if folder is not None else notebooks_folder()
    return sorted((folder / "src").glob("[0-9][0-9]_*.py"))


def stored_path(src: Path) -> Path:
    """Where the notebook built from `src` (notebooks/src/NN_name.py) is stored: notebooks/NN_name.ipynb."""
    return src.parent.parent / f"{src.stem}.ipynb"


def parse_percent(text: str, name: str = "<source>") -> list[tuple[str, str]]:
    """The cells of a percent-format script: [(cell_type, source)], cell_type "code" or "markdown".

    Leading and trailing blank lines of a cell are dropped; so are empty cells. Text before the
    first marker, or a Markdown line that is not a comment, is an error (it would be lost)."""
    cells: list[tuple[str, list[str]]] = []
    for lineno, line in enumerate(text.splitlines(), 1):
        m = _MARKER.match(line)
        if m:
            rest = m.group("rest").strip()
            cells.append(("markdown" if rest.startswith("[markdown]") else "code", []))
            continue
        if not cells:
            if line.strip():
                raise NotebookError(f"{name}:{lineno}: text before the first '# %%' cell marker")
            continue
        kind, lines = cells[-1]
        if kind == "markdown":
            if line.strip() == "" or line.rstrip() == "#":
                lines.append("")
            elif line.startswith("# "):
                lines.append(line[2:])
            else:
                raise NotebookError(f"{name}:{lineno}: a Markdown cell's lines must be comments ('# text' or '#'), "
                                    f"got {line!r}")
        else:
            lines.append(line)
    out = []
    for kind, lines in cells:
        while lines and not lines[0].strip():
            lines.pop(0)
        while lines and not lines[-1].strip():
            lines.pop()
        if lines:
            out.append((kind, "\n".join(lines)))
    return out


def _metadata(src: Path) -> dict:
    return {"kernelspec": dict(KERNELSPEC), "language_info": {"name": "python"},
            "scara_sym": {"source": f"src/{src.name}", "regenerate": REGENERATE}}


def build(src: Path):
    """The notebook (nbformat 4.5, no outputs yet) of one source file."""
    import nbformat

    src = Path(src)
    nb = nbformat.v4.new_notebook()
    nb.metadata = _metadata(src)
    prefix = src.stem.split("_", 1)[0]
    for k, (kind, text) in enumerate(parse_percent(src.read_text(encoding="utf-8"), str(src))):
        cell = nbformat.v4.new_code_cell(text) if kind == "code" else nbformat.v4.new_markdown_cell(text)
        cell.id = f"nb{prefix}-{k:02d}"
        nb.cells.append(cell)
    return nb


def _kernel_manager(env: dict):
    """A kernel of this interpreter: a spec naming sys.executable, whatever kernels Jupyter has installed
    (a user's `python3` kernel may belong to another Python). `env` is added to the kernel's environment."""
    from jupyter_client.kernelspec import KernelSpec, KernelSpecManager
    from jupyter_client.manager import AsyncKernelManager

    class ThisInterpreter(KernelSpecManager):
        def find_kernel_specs(self):
            return {KERNELSPEC["name"]: ""}

        def get_kernel_spec(self, kernel_name):
            return KernelSpec(argv=[sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                              display_name=KERNELSPEC["display_name"], language="python", resource_dir="",
                              env={"PYTHONHASHSEED": "0", **env})

    return AsyncKernelManager(kernel_name=KERNELSPEC["name"], kernel_spec_manager=ThisInterpreter())


def execute(nb, cwd: str | os.PathLike, timeout: float = 300, name: str = "notebook"):
    """Run every cell of `nb` top to bottom in a fresh kernel started in `cwd`; returns nb with outputs.
    Raises NotebookError naming the notebook and showing the cell when one fails."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    # the kernel's own log (a warning about unencrypted local TCP) is noise on the terminal
    import tempfile

    # the kernel's temporary files (the notebooks' figures, derivation caches) go to a folder of
    # this run, removed afterwards however the kernel ends
    with tempfile.TemporaryDirectory(prefix="scara-sym-notebook-") as tmp:
        client = NotebookClient(nb, km=_kernel_manager({"TMPDIR": tmp}), timeout=timeout, record_timing=False,
                                allow_errors=False, extra_arguments=["--IPKernelApp.log_level=ERROR"],
                                resources={"metadata": {"path": str(cwd)}})
        try:
            client.execute()
        except CellExecutionError as e:
            text = re.sub(r"\x1b\[[0-9;]*m", "", str(e))  # the traceback's terminal colours
            raise NotebookError(f"{name}: a cell failed\n{text}") from None
    return nb


def _palette_png(data: str) -> str:
    """A base64 PNG re-encoded with a 256-colour palette: plots look the same at a third of the bytes."""
    import base64
    import io

    from PIL import Image

    im = Image.open(io.BytesIO(base64.b64decode(data)))
    buf = io.BytesIO()
    im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
        buf, format="PNG", optimize=True)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def normalise(nb, src: Path):
    """Leave out of the executed notebook what differs between runs (per-cell execution metadata, the
    kernel's language_info with its version, transient display data, how a stream was split into
    pieces) and store PNG outputs with a 256-colour palette."""
    nb.metadata = _metadata(Path(src))
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        # a stream arrives in as many pieces as the kernel happened to flush: one output per run of text
        merged = []
        for out in cell.outputs:
            if (out.output_type == "stream" and merged and merged[-1].output_type == "stream"
                    and merged[-1].name == out.name):
                merged[-1].text += out.text
            else:
                merged.append(out)
        cell.outputs = merged
        for out in cell.outputs:
            out.pop("transient", None)
            data = out.get("data", {})
            if "image/png" in data:
                data["image/png"] = _palette_png(data["image/png"])
    return nb


def _write(nb, path: Path) -> None:
    import nbformat

    text = nbformat.writes(nb) + "\n"
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def problems(src: Path) -> list[str]:
    """Why the stored notebook of `src` is not up to date (empty: it is): missing, cells that differ
    from the source, code cells without outputs from a run, error outputs."""
    import nbformat

    src = Path(src)
    path = stored_path(src)
    rel = f"{path.parent.name}/{path.name}"
    if not path.is_file():
        return [f"{rel} is missing; run `{REGENERATE} {src.stem[:2]}`"]
    stored = nbformat.read(path, as_version=4)
    fresh = build(src)
    out = []
    a = [(c.cell_type, c.source) for c in stored.cells]
    b = [(c.cell_type, c.source) for c in fresh.cells]
    if a != b:
        k = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        out.append(f"{rel}: its cells differ from src/{src.name} (first at cell {k}; {len(a)} cells stored, "
                   f"{len(b)} in the source); run `{REGENERATE} {src.stem[:2]}`")
    expected = 0
    for k, cell in enumerate(stored.cells):
        if cell.cell_type != "code":
            continue
        expected += 1
        if cell.execution_count != expected:
            out.append(f"{rel}: code cell {k} was not executed in order (execution_count "
                       f"{cell.execution_count}, expected {expected}); run `{REGENERATE} {src.stem[:2]}`")
            break
        if any(o.output_type == "error" for o in cell.outputs):
            out.append(f"{rel}: code cell {k} stored with an error output")
    return out


def regenerate(names=(), folder=None, timeout: float = 300, out=sys.stdout) -> dict[str, float]:
    """Build, execute and store the notebooks whose file names start with one of `names` (all when
    empty). Returns name -> execution seconds. A notebook that fails is not written."""
    srcs = _select(sources(folder), names)
    times = {}
    for src in srcs:
        t0 = time.perf_counter()
        nb = execute(build(src), cwd=src.parent.parent, timeout=timeout, name=src.name)
        dt = time.perf_counter() - t0
        _write(normalise(nb, src), stored_path(src))
        times[src.stem] = dt
        print(f"  {stored_path(src).name:<40} executed in {dt:5.1f} s", file=out, flush=True)
    return times


def _select(srcs: list[Path], names) -> list[Path]:
    if not names:
        return srcs
    picked = []
    for name in names:
        hits = [s for s in srcs if s.stem.startswith(name) or s.name == name]
        if not hits:
            raise NotebookError(f"no notebook source matches {name!r}; the sources are "
                                + ", ".join(s.stem for s in srcs))
        picked += [h for h in hits if h not in picked]
    return picked


def main(argv=None) -> int:
    """`python -m scara_sym.notebooks [NAME ...] [--check] [--folder DIR] [--timeout S]`."""
    ap = argparse.ArgumentParser(prog="scara-sym notebooks",
                                 description="Rebuild the notebooks from notebooks/src/*.py, execute them top to "
                                             "bottom and store them with their outputs.")
    ap.add_argument("names", nargs="*", help="notebooks to rebuild (a prefix of the file name, e.g. 03); default: all")
    ap.add_argument("--check", action="store_true",
                    help="execute nothing; exit 1 if a stored notebook is missing, differs from its source or lacks outputs")
    ap.add_argument("--folder", default=None, help="the notebooks folder (default: notebooks/ of the source tree)")
    ap.add_argument("--timeout", type=float, default=300, help="seconds one cell may take (default 300)")
    args = ap.parse_args(argv)
    folder = Path(args.folder) if args.folder else notebooks_folder()
    if not (folder / "src").is_dir():
        print(f"scara-sym notebooks: {folder / 'src'} not found: the notebooks live in the source tree (a clone "
              f"of the repository); give --folder", file=sys.stderr)
        return 2
    try:
        if args.check:
            srcs = _select(sources(folder), args.names)
            found = [p for s in srcs for p in problems(s)]
            orphans = sorted(p.name for p in folder.glob("*.ipynb") if not (folder / "src" / f"{p.stem}.py").is_file())
            found += [f"{folder.name}/{o}: no source src/{Path(o).stem}.py" for o in orphans]
            for p in found:
                print(p, file=sys.stderr)
            print(f"{len(srcs)} notebooks checked: " + ("up to date" if not found else f"{len(found)} problem(s)"))
            return 1 if found else 0
        print(f"Executing notebooks in {folder} with {sys.executable}:")
        times = regenerate(args.names, folder, args.timeout)
        print(f"{len(times)} notebooks written in {sum(times.values()):.1f} s")
        return 0
    except ModuleNotFoundError as e:
        print(f"scara-sym notebooks: {e.name} is missing; install the test extra: pip install -e '.[test]' "
              f"(nbformat, nbclient, ipykernel)", file=sys.stderr)
        return 2
    except NotebookError as e:
        print(f"scara-sym notebooks: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
