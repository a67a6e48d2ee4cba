"""The cycle built once (CycleProblem: the varied parameters a CasADi parameter of one NLP per
half) against a fresh pick_and_place_cycle on the Robot with the design's numbers (folded
Functions, its own transcription and solver) for three designs: the same cycle time to the
solver's tolerance; and the study's cycle task through it against the fresh solve."""
from __future__ import annotations

import numpy as np
import pytest

import scara_sym
from scara_sym.errors import InputError
from scara_sym.optimize import pick_and_place_cycle
from scara_sym.optimize.cycle_problem import CycleProblem

N = (3, 8, 3)
VARY = ("m_2", "G_1", "G_2", "Jm_1", "m_4")
#: the study files' parts the tests share: one catalogue motor, the cycle task
MOTOR = """[[motor]]
name = "S"
Jm = 3.7e-5
rated_torque = 1.27
peak_torque = 3.82
max_speed = 628.0
"""
CYCLE = """[[task]]
name = "cycle"
type = "cycle"
N = [3, 8, 3]
max_iter = 300
"""


def _limits(robot):
    return {"torque": [j.motor.joint_torque_limit for j in robot.spec.joints],
            "speed": [j.motor.joint_speed_limit for j in robot.spec.joints]}


@pytest.fixture(scope="module")
def setup():
    base = scara_sym.load(backend="interpreted")
    names = list(base.param_names)
    varying = [names.index(x) for x in VARY]
    problem = CycleProblem(base, N=N, limits=_limits(base), max_iter=300, varying=varying)
    return base, names, problem


def test_reused_problem_gives_the_fresh_cycle_time(setup):
    base, names, problem = setup
    changes = [{"m_2": 1.3, "G_1": 1.2}, {"m_2": 0.8, "G_2": 1.5, "Jm_1": 2.0}, {"m_4": 2.0, "G_1": 0.8}]
    for k, change in enumerate(changes):  # solved in a row: the 2nd and 3rd start from the previous solution
        p = np.array(base.params, dtype=float)
        for name, factor in change.items():
            p[names.index(name)] *= factor
        robot = base.with_params(params=p)
        fresh = pick_and_place_cycle(robot, N=N, limits=_limits(robot), verbose=False, max_iter=300)
        reused = problem.solve(p, limits=_limits(robot))
        assert fresh.success and reused.success, k
        assert reused.cycle_time == pytest.approx(fresh.cycle_time, rel=1e-6), k
        np.testing.assert_allclose(reused.leg_times, fresh.leg_times, rtol=1e-3, atol=1e-5)
        # the re-simulation of the reused solution uses the design's own dynamics
        assert reused.max_deviation < 1e-3


def test_a_parameter_not_built_to_vary_is_refused(setup):
    base, names, problem = setup
    p = np.array(base.params, dtype=float)
    p[names.index("m_3")] *= 1.1
    with pytest.raises(InputError, match="m_3"):
        problem.solve(p)
    with pytest.raises(InputError, match="finite"):
        problem.solve(p[:-1])
    q = np.array(base.params, dtype=float)
    q[names.index("Tc_pos_1")] = 0.1
    with pytest.raises(InputError, match="Tc_pos_1"):
        CycleProblem(base, N=N, varying=[names.index("Tc_pos_1")]).solve(q)


def test_coulomb_friction_is_refused():
    base = scara_sym.load(backend="interpreted")
    with pytest.raises(InputError, match="Coulomb"):
        CycleProblem(base.with_params(Tc_pos_1=0.05, Tc_neg_1=-0.05), N=N)


def test_a_geometry_entry_is_refused():
    """An entry the tool's position depends on (a link length, once geometry is a parameter) or a
    stroke limit cannot be varied in a problem built once (the cycle's points are the build's);
    entries of the dynamics only (gravity, masses, the motors) can."""
    base = scara_sym.load(backend="interpreted")
    names = list(base.param_names)
    CycleProblem(base, N=N, varying=[names.index(x) for x in ("gz", "m_2", "B_1", "Tc_pos_2")])  # accepted
    geometry = [k for k, x in enumerate(names) if x.startswith(("a_", "d_", "qmin_", "qmax_"))]
    for k in geometry[:2]:  # once the geometry is in the parameter vector (issue 16's first part)
        with pytest.raises(InputError, match=names[k]):
            CycleProblem(base, N=N, varying=[k])


def test_a_chunks_cycle_rows_do_not_depend_on_what_ran_before():
    """The warm start is forgotten at each chunk: chunk 1 gives the same rows (bit for bit) run
    first or after chunk 0 in the same process, so serial, Dask and resumed runs agree."""
    from scara_sym.study import evaluate_chunk, parse_study

    text = """
[study]
name = "warm"
robot = "scara_tutorial"
chunk = 2
""" + MOTOR + """[[joint]]
name = "q1"
motors = ["S"]
gears = [50.0, 60.0, 80.0, 100.0]
""" + CYCLE
    st = parse_study(text, source="<warm>")

    def strip(rows):  # the values as text: nan equal to nan
        return [{k: repr(v) for k, v in r.items() if k != "seconds"} for r in rows]

    first = strip(evaluate_chunk(st, 2, 4))
    evaluate_chunk(st, 0, 2)
    again = strip(evaluate_chunk(st, 2, 4))
    assert first == again and all(float(r["cycle.cycle_time"]) > 0 for r in first)


def test_a_study_over_lengths_builds_one_cycle_problem_per_geometry():
    """Varying a_1 (two lengths) and q1's gear (two ratios): two CycleProblems, one per length, each
    serving its two designs; every cycle time equals a fresh pick_and_place_cycle on the robot with
    the design's numbers, to the solver's tolerance."""
    from scara_sym.study import evaluate_chunk, parse_study
    from scara_sym.study.evaluate import context

    text = """
[study]
name = "lengths"
robot = "scara_tutorial"
chunk = 4
[[variable]]
name = "a_1"
values = [0.23, 0.27]
""" + MOTOR + """[[joint]]
name = "q1"
motors = ["S"]
gears = [60.0, 100.0]
""" + CYCLE
    st = parse_study(text, source="<lengths>")
    rows = evaluate_chunk(st, 0, 4)
    ctx = context(st)
    assert sum(isinstance(k, tuple) and v is not None for k, v in ctx.cycles.items()) == 2
    base = scara_sym.load(backend="interpreted")
    for r in rows:
        robot = base.with_params(a_1=r["a_1"], G_1=r["G_1"], Jm_1=3.7e-5)
        lim = _limits(robot)
        lim["torque"][0] = 3.82 * r["G_1"]  # the catalogue motor's peak torque and speed, at the joint
        lim["speed"][0] = 628.0 / r["G_1"]
        fresh = pick_and_place_cycle(robot, N=N, limits=lim, verbose=False, max_iter=300)
        assert fresh.success and r["cycle.cycle_time"] == pytest.approx(fresh.cycle_time, rel=1e-6), r
