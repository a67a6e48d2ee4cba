"""Shared fixtures: the robots under test, and a private derivation cache for the session."""
from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

# derived robot files go to a cache private to this test session, never the user's
_OWN_CACHE = "SCARA_SYM_CACHE" not in os.environ
os.environ.setdefault("SCARA_SYM_CACHE", tempfile.mkdtemp(prefix="scara-sym-test-cache-"))

import scara_sym  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ROBOT_FILES = {
    "scara_tutorial": None,  # the default robot, from the committed generated/ code
    "prrr_standard": ROOT / "tests" / "robots" / "prrr_standard.toml",
    "twisted_arm": ROOT / "tests" / "robots" / "twisted_arm.toml",
}


class _Robots(dict):
    """name -> Robot, each loaded (derived once per session) on first use."""

    def __missing__(self, name):
        path = ROBOT_FILES[name]
        robot = scara_sym.load(path, progress=lambda m: None) if path else scara_sym.load()
        self[name] = robot
        return robot


_ROBOTS = _Robots()

# the tutorial's example 7 (SEED.md): the PD gains and target of the simulation tests
KP = np.diag([80.0, 60.0, 50.0, 10.0])
KD = np.diag([15.0, 10.0, 8.0, 2.0])
Q_DES = np.array([math.pi / 4, math.pi / 6, 0.05, 0.0])


def quiet(fn, *args, **kwargs):
    """fn(*args, **kwargs) with simulate's joint-limit warnings silenced."""
    import warnings

    from scara_sym.simulate import JointLimitWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", JointLimitWarning)
        return fn(*args, **kwargs)


@pytest.fixture(scope="session")
def pd():
    """The tutorial's example-7 PD controller."""
    from scara_sym import control

    return control.PD(KP, KD, Q_DES)


@pytest.fixture(scope="session")
def robots():
    """name -> Robot for every robot under test (each derived once per session, when first used)."""
    return _ROBOTS


@pytest.fixture(scope="session", params=list(ROBOT_FILES))
def robot(request, robots):
    return robots[request.param]


def have_compiler() -> bool:
    """True when the compiled backend finds a working C compiler (tests of it are skipped otherwise)."""
    from scara_sym import compiled

    try:
        compiled.find_compiler()
    except compiled.CompileError:
        return False
    return True


def random_states(robot, count: int, seed: int = 0):
    """(q, qd, qdd) batches: q uniform within the joint limits, qd and qdd standard normal."""
    import numpy as np

    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(count, robot.n))
    return q, rng.standard_normal((count, robot.n)), rng.standard_normal((count, robot.n))


def pytest_sessionfinish(session, exitstatus):
    """Remove the session's private derivation cache (not one the caller set)."""
    if _OWN_CACHE:
        import shutil

        shutil.rmtree(os.environ["SCARA_SYM_CACHE"], ignore_errors=True)
