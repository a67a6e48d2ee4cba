"""What the task modules need of a robot, stated once: `RobotLike`.

`scara_sym.Robot` is one; a stand-in (a wrapper, a test double) that has these attributes serves
every task function annotated with it. Only the attributes the tasks read are listed.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Mapping, Protocol

import numpy as np

from .spec import RobotSpec

if TYPE_CHECKING:  # for the annotation only: ik.py holds the closed-form solver
    from .ik import ScaraIK

__all__ = ["RobotLike"]


class RobotLike(Protocol):
    """A serial robot as the task modules read it.

    name, n (joints), spec (the validated RobotSpec), joint_types ("RRPR": one letter per joint),
    qlim (n, 2) [rad or m], functions (the CasADi Functions by quantity name, parameters folded
    in: "fk", "jacobian", "mass_matrix", ...), param_names and params (the vector p); the batch
    methods take (n,) or (N, n) and return one result or N.
    """

    name: str
    n: int
    spec: RobotSpec
    joint_types: str
    qlim: np.ndarray
    functions: Mapping[str, Any]
    param_names: tuple[str, ...]
    params: np.ndarray

    @property
    def has_closed_form_ik(self) -> bool: ...

    @property
    def closed_form_ik(self) -> "ScaraIK": ...

    def fk(self, q) -> np.ndarray:
        """(4, 4) or (N, 4, 4): the tool pose."""

    def jacobian(self, q) -> np.ndarray:
        """(6, n) or (N, 6, n): the geometric Jacobian [v; omega] of the tool point, world frame."""

    def mass_matrix(self, q) -> np.ndarray:
        """(n, n) or (N, n, n)."""

    def inverse_dynamics(self, q, qd, qdd) -> np.ndarray:
        """(n,) or (N, n): tau = M qdd + C qd + G + F."""

    def time_optimal_path(self, path, limits=None, grid=None, **options):
        """The fastest timing of a given path (scara_sym.optimize.time_optimal_path on this robot):
        what cartesian_line and via_points call for duration="min"."""
