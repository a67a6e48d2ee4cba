"""The robot animated along a joint trajectory, written to a GIF (or an MP4 where ffmpeg exists):
the documented home of `animate` and `MissingDependencyError`, which live in
scara_sym.plots.animation (see there)."""
from __future__ import annotations

from .plots.animation import MissingDependencyError, animate

__all__ = ["animate", "MissingDependencyError"]
