"""The designs of a study, by index: the grid variables' product, times the sampled rows (random or
Latin hypercube, seeded), times each joint's motor x gear combinations. Nothing is held per
design: design i is decoded from i (mixed radix), so 10^6 designs cost no memory.

    space = DesignSpace(study)
    len(space)                   # the number of designs
    space[7]                     # {"payload": 2.0, "motor_q1": "S-750W", "G_1": 100.0, ...}
"""
from __future__ import annotations

import hashlib
import json
import math

import numpy as np

__all__ = ["DesignSpace", "count_designs", "sample_unit", "design_id"]


def sample_unit(method: str, size: int, dims: int, seed: int) -> np.ndarray:
    """(size, dims) points in [0, 1): "random" (uniform) or "lhs" (a Latin hypercube: in every
    dimension each of the `size` equal strata holds exactly one point), from
    numpy.random.default_rng(seed)."""
    rng = np.random.default_rng(seed)
    if method == "random":
        return rng.random((size, dims))
    out = np.empty((size, dims))
    for d in range(dims):
        out[:, d] = (rng.permutation(size) + rng.random(size)) / size
    return out


def _radices(study) -> list:
    """The axes of the design space, slowest first: (kind, payload) per axis."""
    axes = [("grid", v) for v in study.variables if not v.sampled]
    if study.sampling is not None:
        axes.append(("sample", None))
    for c in study.choices:
        if c.motors:
            axes.append(("motor", c))
        if c.gears:
            axes.append(("gear", c))
    return axes


def count_designs(study) -> int:
    total = 1
    for kind, item in _radices(study):
        total *= (len(item.values) if kind == "grid" else study.sampling.size if kind == "sample" else
                  len(item.motors) if kind == "motor" else len(item.gears))
    return total


def design_id(inputs: dict) -> str:
    """12 hex digits of the sha256 of the design's inputs (canonical JSON, floats by repr)."""
    text = json.dumps({k: (repr(v) if isinstance(v, float) else v) for k, v in sorted(inputs.items())},
                      separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


class DesignSpace:
    """The designs of a study, indexable and of known length; each design a dict of inputs:
    every variable by name, `motor_<joint>` (a catalogue name) and `G_<j>` (a gear ratio) for the
    joints with choices, and the catalogue totals `motors_<attribute>`, `motors_Jm`,
    `motors_peak_torque` over the joints with a catalogue motor."""

    def __init__(self, study):
        self.study = study
        self.axes = _radices(study)
        self.sizes = [self._size(kind, item) for kind, item in self.axes]
        self.total = math.prod(self.sizes)
        sampled = [v for v in study.variables if v.sampled]
        self.sampled = sampled
        if study.sampling is not None:
            u = sample_unit(study.sampling.method, study.sampling.size, len(sampled), study.sampling.seed)
            lo = np.array([v.low for v in sampled])
            hi = np.array([v.high for v in sampled])
            self.samples = lo + u * (hi - lo)
        else:
            self.samples = np.zeros((1, 0))
        names = [j.name for j in study.robot_spec.joints]
        self.joint_names = names

    def _size(self, kind, item) -> int:
        return (len(item.values) if kind == "grid" else self.study.sampling.size if kind == "sample" else
                len(item.motors) if kind == "motor" else len(item.gears))

    def __len__(self) -> int:
        return self.total

    def input_columns(self) -> list:
        """The input columns, in order (name, type)."""
        cols = []
        for kind, item in self.axes:
            if kind == "grid":
                cols.append((item.name, "float"))
            elif kind == "sample":
                cols += [(v.name, "float") for v in self.sampled]
            elif kind == "motor":
                cols.append((f"motor_{self.joint_names[item.joint]}", "str"))
            else:
                cols.append((f"G_{item.joint + 1}", "float"))
        if any(c.motors for c in self.study.choices):
            cols += [(f"motors_{a}", "float") for a in (*self.study.attributes, "Jm", "peak_torque")]
        return cols

    def __getitem__(self, i: int) -> dict:
        if not 0 <= i < self.total:
            raise IndexError(f"design {i} of {self.total}")
        digits = []
        rest = int(i)
        for size in reversed(self.sizes):
            rest, d = divmod(rest, size)
            digits.append(d)
        digits.reverse()
        out: dict = {}
        chosen = []
        for (kind, item), d in zip(self.axes, digits):
            if kind == "grid":
                out[item.name] = float(item.values[d])
            elif kind == "sample":
                for v, x in zip(self.sampled, self.samples[d]):
                    out[v.name] = float(x)
            elif kind == "motor":
                name = item.motors[d]
                out[f"motor_{self.joint_names[item.joint]}"] = name
                chosen.append(self.study.motor(name))
            else:
                out[f"G_{item.joint + 1}"] = float(item.gears[d])
        if any(c.motors for c in self.study.choices):
            for a in self.study.attributes:
                out[f"motors_{a}"] = float(sum(dict(m.attributes)[a] for m in chosen))
            out["motors_Jm"] = float(sum(m.Jm for m in chosen))
            out["motors_peak_torque"] = float(sum(m.peak_torque for m in chosen))
        return out

    def chunks(self, size: int) -> list:
        """[(chunk index, first design, end), ...] covering the designs in order."""
        return [(k, a, min(a + size, self.total)) for k, a in enumerate(range(0, self.total, size))]
