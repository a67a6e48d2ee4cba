"""Running a study: the designs in chunks, serially or on Dask distributed, each finished chunk
written at once (atomically) to the results folder, so an interrupted study resumes where it
stopped and a chunk is never lost nor written twice.

    results = run("motor_gear.toml", "out")                   # serially, in this process
    results = run(study, "out", workers=2)                     # a LocalCluster of 2 worker processes
    results = run(study, "out", scheduler="tcp://host:8786")   # an existing cluster
    results = run(study, "out", resume=True)                   # after an interruption

The results folder (written by nothing else; refused when it holds anything else):
    study.json        what was run: the study's name and sha256, designs, chunk size, the columns
    study.toml        the study file's bytes
    chunks/chunk-000012.csv   the rows of chunk 12, written under a temporary name and renamed
    results.csv       every row in design order, once every chunk is there

The table is CSV (the standard library's csv, floats by repr so they read back bit for bit): the
serial path needs nothing installed, a row is a few dozen scalars, and every tool reads it;
Parquet would need pyarrow for a table this plain. One file per chunk is what makes the writing
incremental and atomic: a chunk is there whole or not at all.

On Dask a chunk is one task keyed by the study and the chunk index. A worker that dies mid-chunk
takes nothing with it: the scheduler gives the chunk to another worker, its result arrives once,
and the file of its chunk is written once (written again it would be replaced, not appended).
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
import time
from pathlib import Path

from .designs import DesignSpace
from .evaluate import context, evaluate_chunk, output_columns
from .errors import StudyError
from .reader import Study, read_study

__all__ = ["run", "StudyResults", "read_results", "columns_of", "local_cluster", "chunk_task", "CHUNKS", "WRITTEN_BY", "WORKER_ENV"]

#: the mark of a results folder in its study.json (the command's first name: folders written before keep resuming)
WRITTEN_BY = "scara-sym study"
CHUNKS = "chunks"


def columns_of(study: Study, space: DesignSpace | None = None) -> list:
    """Every column of the results table (name, type): index, design, the inputs, the outputs."""
    space = space or DesignSpace(study)
    return [("index", "int"), ("design", "str"), *space.input_columns(), *output_columns(study)]


# -- the table ------------------------------------------------------------------------------------

def _text(value, kind: str) -> str:
    if kind == "float":
        return repr(float(value))
    if kind == "bool":
        return "true" if value else "false"
    return str(value)


def _value(text: str, kind: str, where: str):
    try:
        if kind == "float":
            return float(text)
        if kind == "int":
            return int(text)
        if kind == "bool":
            if text not in ("true", "false"):
                raise ValueError(text)
            return text == "true"
        return text
    except ValueError:
        raise StudyError(f"{where}: {text!r} is no {kind}") from None


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _csv_text(columns: list, rows: list, header: bool = True) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header:
        w.writerow([c for c, _ in columns])
    for r in rows:
        w.writerow([_text(r[c], k) for c, k in columns])
    return buf.getvalue()


def _read_csv(path: Path, columns: list) -> list:
    with open(path, encoding="utf-8", newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header != [c for c, _ in columns]:
            raise StudyError(f"{path}: its columns are not the study's (edited, or written by another version)")
        rows = []
        for k, rec in enumerate(reader, start=2):
            if len(rec) != len(columns):
                raise StudyError(f"{path}: line {k} has {len(rec)} fields, {len(columns)} expected")
            rows.append({c: _value(x, t, f"{path}: line {k}, column {c}") for (c, t), x in zip(columns, rec)})
    return rows


class StudyResults:
    """The results table: `rows` (dicts, in design order), `columns` ((name, type), ...), `folder`,
    `study` (its name), `complete` (every design there). column(name) -> numpy array; front(x, y)
    -> the feasible designs no other feasible design beats on both (scara_sym.study.pareto)."""

    def __init__(self, rows: list, columns: list, folder: Path | None = None, study: str = "", total: int | None = None):
        self.rows = rows
        self.columns = columns
        self.folder = folder
        self.study = study
        self.total = len(rows) if total is None else total

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self):
        return f"<StudyResults {self.study}: {len(self.rows)} of {self.total} designs, {self.n_feasible} feasible>"

    @property
    def complete(self) -> bool:
        return len(self.rows) == self.total

    @property
    def n_feasible(self) -> int:
        return sum(1 for r in self.rows if r.get("feasible"))

    def column(self, name: str):
        import numpy as np

        kinds = dict(self.columns)
        if name not in kinds:
            raise StudyError(f"no column {name!r} in the results; the columns are {', '.join(kinds)}")
        dtype = {"float": float, "int": np.int64, "bool": bool}.get(kinds[name], object)
        return np.array([r[name] for r in self.rows], dtype=dtype)

    def front(self, x: str, y: str) -> list:
        """The rows of the Pareto front of (x, y), both minimised, over the feasible designs, by x."""
        from .pareto import front_rows

        return front_rows(self, x, y)


def read_results(folder: str | Path) -> StudyResults:
    """The results a study wrote into `folder` (results.csv, or the chunks written so far)."""
    folder = Path(folder)
    meta = _manifest(folder)
    if meta is None:
        raise StudyError(f"{folder}: no study results here (no study.json written by {WRITTEN_BY})")
    columns = [tuple(c) for c in meta["columns"]]
    if (folder / "results.csv").is_file():
        rows = _read_csv(folder / "results.csv", columns)
    else:
        rows = []
        for f in sorted((folder / CHUNKS).glob("chunk-*.csv")):
            rows += _read_csv(f, columns)
        rows.sort(key=lambda r: r["index"])
    return StudyResults(rows, columns, folder, meta["study"], meta["designs"])


# -- the folder -----------------------------------------------------------------------------------

def _manifest(folder: Path) -> dict | None:
    path = folder / "study.json"
    if not path.is_file():
        return None
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise StudyError(f"{path}: unreadable ({e})") from None
    return meta if isinstance(meta, dict) and meta.get("written_by") == WRITTEN_BY else None


def _chunk_path(folder: Path, k: int) -> Path:
    return folder / CHUNKS / f"chunk-{k:06d}.csv"


class _Folder:
    """The results folder of one study run: what is done, and the writing of each chunk."""

    def __init__(self, folder: Path, study: Study, space: DesignSpace, chunk: int, resume: bool):
        from ..version import VERSION

        self.folder, self.study, self.space, self.chunk = folder, study, space, chunk
        self.written: dict = {}  # chunk -> its rows, written in this run
        self.columns = columns_of(study, space)
        meta = {"written_by": WRITTEN_BY, "version": VERSION, "study": study.name, "study_sha256": study.text_sha256,
                "source": study.source, "designs": len(space), "chunk": chunk, "columns": self.columns}
        old = _manifest(folder) if folder.is_dir() else None
        if old is None:
            if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
                raise StudyError(f"{folder}: exists and holds other files (no study.json of {WRITTEN_BY}); choose "
                                 f"a new or empty folder: a study never writes over what it did not write")
            (folder / CHUNKS).mkdir(parents=True, exist_ok=True)
            _write_atomic(folder / "study.toml", study.text.decode("utf-8"))
            _write_atomic(folder / "study.json", json.dumps(meta, indent=1) + "\n")
        else:
            if old.get("study_sha256") != study.text_sha256:
                raise StudyError(f"{folder}: holds the results of another study ({old.get('study')!r}, study file "
                                 f"sha256 {str(old.get('study_sha256'))[:12]}..., this one {study.text_sha256[:12]}...); "
                                 f"choose another folder")
            if old.get("chunk") != chunk or [tuple(c) for c in old.get("columns", [])] != self.columns:
                raise StudyError(f"{folder}: was written with chunks of {old.get('chunk')} designs (now {chunk}) or "
                                 f"other columns (another scara-sym version); choose another folder")
            if not resume:
                n = len(self.done())
                raise StudyError(f"{folder}: already holds results of this study ({n} of "
                                 f"{len(self.plan())} chunks): resume (--resume, resume=True) to continue, or choose "
                                 f"another folder")
            (folder / CHUNKS).mkdir(exist_ok=True)

    def plan(self) -> list:
        return self.space.chunks(self.chunk)

    def done(self) -> set:
        """The chunks written (each checked: its rows, the designs' indices and ids)."""
        from .designs import design_id

        out = set()
        for k, a, b in self.plan():
            path = _chunk_path(self.folder, k)
            if not path.is_file():
                continue
            rows = _read_csv(path, self.columns)
            if [r["index"] for r in rows] != list(range(a, b)) or any(
                    r["design"] != design_id(self.space[r["index"]]) for r in rows):
                raise StudyError(f"{path}: does not hold designs {a}..{b - 1} of this study (edited?); remove it to "
                                 f"recompute them")
            out.add(k)
        return out

    def write(self, k: int, chunk: tuple) -> None:
        """Chunk k (what chunk_task returns: its CSV text and its rows' values) into its file
        (atomically), its rows kept in memory too, as the file reads back."""
        text, values = chunk
        _write_atomic(_chunk_path(self.folder, k), text)
        names = [c for c, _ in self.columns]
        self.written[k] = [dict(zip(names, v)) for v in values]

    def results(self) -> "StudyResults":
        """Every chunk there: those written in this run from memory, the others read from their files."""
        rows = []
        for k, _, _ in self.plan():
            if k in self.written:
                rows += self.written[k]
            elif _chunk_path(self.folder, k).is_file():
                rows += _read_csv(_chunk_path(self.folder, k), self.columns)
        return StudyResults(rows, self.columns, self.folder, self.study.name, len(self.space))

    def consolidate(self) -> Path:
        """results.csv: every chunk's rows in design order (written under a temporary name, renamed)."""
        parts = [_csv_text(self.columns, [], header=True)]
        for k, _, _ in self.plan():
            text = _chunk_path(self.folder, k).read_text(encoding="utf-8")
            parts.append(text.split("\n", 1)[1])
        path = self.folder / "results.csv"
        _write_atomic(path, "".join(parts))
        return path


# -- progress -------------------------------------------------------------------------------------

class _Progress:
    """'study NAME: 120/400 designs (30 %), 45.2 designs/s, 6 s left' on stderr: rewritten in place
    on a terminal, else a line every few seconds; `report` replaces the printing."""

    def __init__(self, name: str, total: int, done: int, report=None, stream=None):
        self.name, self.total, self.done, self.start_done = name, total, done, done
        self.t0 = time.perf_counter()
        self.last = -math.inf
        self.report = report
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.printed = None

    def text(self) -> str:
        dt = time.perf_counter() - self.t0
        new = self.done - self.start_done
        rate = new / dt if dt > 0 and new else 0.0
        left = (self.total - self.done) / rate if rate else math.inf
        eta = "" if not math.isfinite(left) else f", {left:.0f} s left" if left < 3600 else f", {left / 3600:.1f} h left"
        pct = 100 * self.done / self.total if self.total else 100
        return f"study {self.name}: {self.done}/{self.total} designs ({pct:.0f} %), {rate:.3g} designs/s{eta}"

    def add(self, k: int, final: bool = False) -> None:
        self.done += k
        now = time.perf_counter()
        if self.report is not None:
            self.report(self.done, self.total, self.text())
            return
        if (final and self.printed != self.done) or (not final and (self.tty or now - self.last >= 2.0)):
            self.last, self.printed = now, self.done
            end = "\n" if final or not self.tty else ""
            print(("\r" if self.tty else "") + self.text(), end=end, file=self.stream, flush=True)


def chunk_task(study, start: int, end: int, evaluate, columns: list) -> tuple:
    """One chunk's work, where it runs (a Dask worker, or this process): the rows of designs
    start..end-1 (evaluate_chunk) as (their CSV text with the header, their values per row in
    column order, as the text reads back): the formatting is done in parallel by the workers, and
    what travels back is plain tuples."""
    rows = evaluate_chunk(study, start, end, evaluate)
    conv = {"float": float, "int": int, "bool": bool, "str": str}
    return _csv_text(columns, rows), [tuple(conv[t](r[c]) for c, t in columns) for r in rows]


# -- running --------------------------------------------------------------------------------------

def _need_dask() -> None:
    import importlib

    try:
        importlib.import_module("dask.distributed")
    except ImportError:
        raise StudyError("a distributed study needs Dask: pip install 'scara-sym[study]' (dask[distributed]); "
                         "without --workers/--scheduler the study runs serially with nothing more installed") from None


def _client(workers, scheduler, client):
    """(client, owned): the Dask client to use; owned: made here, closed after the run."""
    if client is not None:
        return client, False
    from dask.distributed import Client

    if scheduler is not None:
        return Client(scheduler), True
    return Client(local_cluster(int(workers))), True


#: each worker process's native thread pools: one thread (a worker is one core's worth of work; BLAS
#: or OpenMP threads of their own would oversubscribe the cores the other workers use)
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}


def local_cluster(workers: int):
    """A dask.distributed LocalCluster of `workers` processes of one thread each, their native
    thread pools at one thread (WORKER_ENV), no dashboard and no profiler."""
    import dask
    from dask.distributed import LocalCluster

    env = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **WORKER_ENV}
    # no statistical profiler in the workers (a thread sampling the task's stack every 10 ms, for a
    # dashboard this cluster does not serve)
    with dask.config.set({"distributed.nanny.pre-spawn-environ": env, "distributed.worker.profile.enabled": False}):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)


def run(study, out_dir, *, workers: int | None = None, scheduler: str | None = None, client=None,
        resume: bool = False, chunk: int | None = None, max_chunks: int | None = None, progress=None,
        evaluate=None) -> StudyResults:
    """Evaluate every design of `study` (a Study or a study file's path) into the results folder
    `out_dir`, and return the results table.

    Serially in this process by default; on Dask distributed with `workers` (a LocalCluster of that
    many worker processes, one thread each), `scheduler` (an existing cluster's address) or
    `client` (a dask.distributed.Client). chunk: designs per task (default: the study file's);
    resume: continue a folder holding some chunks of this study (without it such a folder is
    refused); max_chunks: stop after evaluating that many chunks (the rest waits for a resume);
    progress: None (printed on stderr), False (silent) or a callable (done, total, text);
    evaluate(ctx, index, inputs) -> outputs replaces evaluate_design.

    Raises StudyFileError for a bad study file or task (before anything is written), StudyError
    for a folder holding something else and when chunks failed (those written stay; resume
    recomputes the rest).
    """
    if not isinstance(study, Study):
        study = read_study(study)
    size = int(chunk or study.chunk)
    if size < 1:
        raise StudyError(f"run: chunk must be >= 1 design, got {chunk!r}")
    if sum(x is not None for x in (workers, scheduler, client)) > 1:
        raise StudyError("run: give at most one of workers, scheduler and client")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise StudyError(f"run: workers must be a whole number >= 1, got {workers!r}")
    serial = workers is None and scheduler is None and client is None
    if not serial:
        _need_dask()  # before anything is written
    ctx = context(study)  # the tasks' fixed parts: a bad task fails here, before any file is written
    space = ctx.space
    folder = _Folder(Path(out_dir), study, space, size, resume)
    done = folder.done()
    todo = [c for c in folder.plan() if c[0] not in done]
    if max_chunks is not None:
        todo = todo[:max(0, int(max_chunks))]
    bar = _Progress(study.name, len(space), sum(b - a for k, a, b in folder.plan() if k in done),
                    report=progress if callable(progress) else None,
                    stream=io.StringIO() if progress is False else None)
    failed = []
    if serial:
        for k, a, b in todo:
            folder.write(k, chunk_task(study, a, b, evaluate, folder.columns))
            bar.add(b - a)
    else:
        failed = _run_dask(study, folder, todo, bar, evaluate, *_client(workers, scheduler, client))
    bar.add(0, final=True)
    if failed:
        raise StudyError(f"{len(failed)} chunk(s) failed and were not written (resume to retry them): "
                         + "; ".join(f"chunk {k}: {msg}" for k, msg in failed[:3]))
    # the chunks checked before the run and those written in it (not read back again: the end of a
    # run is serial work while the workers idle)
    if len(done) + len(todo) == len(folder.plan()):
        folder.consolidate()
    return folder.results()


def _run_dask(study, folder: _Folder, todo: list, bar: _Progress, evaluate, client, owned: bool) -> list:
    from dask.distributed import as_completed

    failed = []
    import uuid

    # one run's keys: a chunk of this study, never a result a previous run left on the cluster
    tag = f"scara-sym-study-{study.text_sha256[:12]}-{uuid.uuid4().hex[:8]}"
    try:
        futures = {client.submit(chunk_task, study, a, b, evaluate, folder.columns, key=f"{tag}-chunk-{k}"):
                   (k, a, b) for k, a, b in todo}
        for fut in as_completed(futures):
            k, a, b = futures.pop(fut)
            try:
                chunk = fut.result()
            except Exception as e:  # noqa: BLE001 - the chunk stays unwritten; the others go on
                failed.append((k, " ".join(f"{type(e).__name__}: {e}".split())[:300]))
                continue
            folder.write(k, chunk)
            fut.release()
            bar.add(b - a)
    except BaseException:
        for fut in list(futures):
            fut.cancel()
        raise
    finally:
        if owned:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()
    return failed
