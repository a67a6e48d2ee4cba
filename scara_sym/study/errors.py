"""The errors of design studies (the bottom of the package: it imports only scara_sym.errors)."""
from __future__ import annotations

from ..errors import ScaraSymError

__all__ = ["StudyError", "StudyFileError"]


class StudyError(ScaraSymError):
    """A study that cannot run: a results folder that holds something else, chunks that failed."""


class StudyFileError(StudyError, ValueError):
    """A study file that cannot be read or breaks a rule: names the file, the field and the value."""
