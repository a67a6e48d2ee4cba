"""Design sweeps: the names the design-study issue gives to scara_sym.study's runner.

    from scara_sym import sweep
    study = sweep.read_study("scara_sym/studies/motor_gear.toml")
    results = sweep.run(study, "out")                        # serially, nothing more installed
    results = sweep.run(study, "out", workers=2)             # a LocalCluster of 2 worker processes
    results = sweep.run(study, "out", client=client)         # an existing dask.distributed Client
    results.front("cycle_time", "motors_price")

`scara-sym sweep STUDY.toml -o RESULTS [--scheduler ADDRESS] [--workers N]` is the command (the
older `scara-sym study` is the same command). One implementation: scara_sym.study.runner.run; this
module only gives it the sweep's name and a default results folder. docs/study.md is the reference.
"""
from __future__ import annotations

from pathlib import Path

from .study import StudyResults, read_results, read_study
from .study import run as run_study

__all__ = ["run", "read_study", "read_results", "StudyResults", "default_folder"]


def default_folder(study) -> Path:
    """Where run() writes when no folder is given: ./<study name>-results."""
    return Path(f"{study.name}-results")


def run(study, out_dir=None, client=None, **options) -> StudyResults:
    """Run the sweep of `study` (a Study or a study file's path) into `out_dir` (default
    default_folder(study), in the current folder) on `client` (a dask.distributed.Client), or as
    `options` say: workers=N, scheduler=ADDRESS, resume, chunk, max_chunks, progress, evaluate
    (scara_sym.study.run's keywords; serially without client, workers and scheduler)."""
    if not hasattr(study, "text_sha256"):
        study = read_study(study)
    folder = default_folder(study) if out_dir is None else out_dir
    return run_study(study, folder, client=client, **options)
