"""Design studies: many designs of one robot (parameters, a payload, motors from a catalogue, gear
ratios per joint), each doing the study's tasks (the pick-and-place cycle in minimum time, a
given motion to size the motors against, a work area to reach), evaluated serially or on Dask
distributed, into a results table with Pareto fronts. docs/study.md is the reference.

    study = read_study("scara_sym/studies/motor_gear.toml")
    results = run(study, "out")                         # or workers=2, scheduler="tcp://..."
    results.front("cycle_time", "motors_price")         # the designs no other beats on both

The package: reader (the study file), designs (the design space, by index), evaluate (one design:
its robot and its tasks; what a worker keeps), runner (chunks, the results folder, resume, Dask),
pareto (the fronts). Pictures: scara_sym.plots.study.
"""
from __future__ import annotations

from .designs import DesignSpace, count_designs, design_id, sample_unit
from .evaluate import Context, context, evaluate_chunk, evaluate_design, output_columns
from .pareto import front_rows, pareto_front
from .errors import StudyError, StudyFileError
from .reader import GEOMETRY, Study, parse_study, read_study
from .runner import StudyResults, columns_of, read_results, run

__all__ = ["Study", "StudyError", "StudyFileError", "read_study", "parse_study", "GEOMETRY", "DesignSpace",
           "count_designs", "design_id", "sample_unit", "Context", "context", "evaluate_design", "evaluate_chunk",
           "output_columns", "run", "StudyResults", "read_results", "columns_of", "pareto_front", "front_rows",
           "shipped_studies"]


def shipped_studies() -> dict:
    """The study files shipped in scara_sym/studies/, by name."""
    from pathlib import Path

    folder = Path(__file__).resolve().parent.parent / "studies"
    return {f.stem: f for f in sorted(folder.glob("*.toml"))}
