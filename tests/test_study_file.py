"""The study file: every rule names its field; the design space (grids, ranges, Latin hypercube);
Pareto fronts against a brute-force check."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from scara_sym.errors import ScaraSymError
from scara_sym.study import (DesignSpace, StudyFileError, count_designs, pareto_front, parse_study, read_study,
                             sample_unit, shipped_studies)

BASE = """
[study]
name = "t"
robot = "scara_tutorial"

[[motor]]
name = "A"
Jm = 3.7e-5
rated_torque = 1.27
peak_torque = 3.82
max_speed = 628.0
price = 200.0

[[motor]]
name = "B"
Jm = 1.13e-4
peak_torque = 7.16
max_speed = 524.0
price = 290.0

[[joint]]
name = "q1"
motors = ["A", "B"]
gears = [50.0, 100.0]

[[variable]]
name = "m_4"
values = [0.3, 0.6]

[[task]]
name = "move"
type = "trajectory"
joints = [[0.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.1, 1.0]]
duration = 0.5
"""


def study(extra: str = "", base: str = BASE):
    return parse_study(base + extra, source="t.toml")


def test_the_base_study_reads_and_counts():
    st = study()
    space = DesignSpace(st)
    assert len(space) == count_designs(st) == 2 * 2 * 2
    rows = [space[i] for i in range(len(space))]
    # the product in file order, the joint's motor before its gear
    assert [(r["m_4"], r["motor_q1"], r["G_1"]) for r in rows] == list(itertools.product([0.3, 0.6], "AB", [50.0, 100.0]))
    assert rows[1]["motors_price"] == 200.0 and rows[2]["motors_price"] == 290.0
    with pytest.raises(IndexError):
        space[8]


def test_ranges_steps_and_samples():
    st = study('\n[[variable]]\nname = "B_2"\nrange = [0.0, 0.001]\nstep = 0.00025\n'
               '\n[[variable]]\nname = "payload"\nrange = [0.5, 2.0]\nsteps = 4\n')
    vals = {v.name: v.values for v in st.variables}
    assert np.allclose(vals["B_2"], [0, 0.00025, 0.0005, 0.00075, 0.001])
    assert vals["payload"] == (0.5, 1.0, 1.5, 2.0)
    st = study('\n[[variable]]\nname = "Jm_2"\nlow = 1e-4\nhigh = 5e-4\n[[variable]]\nname = "B_4"\nlow = 0.0\n'
               'high = 1.0\n[sample]\nmethod = "lhs"\nsize = 7\nseed = 5\n')
    space = DesignSpace(st)
    assert len(space) == 8 * 7
    # the sample axis runs slower than the joint's 2 motors x 2 gears: every 4th design is the next row
    got = np.array([[space[4 * i]["Jm_2"], space[4 * i]["B_4"]] for i in range(7)])
    assert np.array_equal(got, space.samples)
    assert np.all((got[:, 0] >= 1e-4) & (got[:, 0] < 5e-4))
    # a Latin hypercube: each of the 7 strata of every dimension holds exactly one point
    strata = np.floor((got - [1e-4, 0.0]) / [(4e-4) / 7, 1.0 / 7]).astype(int)
    assert sorted(strata[:, 0]) == list(range(7)) and sorted(strata[:, 1]) == list(range(7))
    again = DesignSpace(st)
    assert space[3] == again[3]  # seeded


def test_sample_unit():
    u = sample_unit("lhs", 50, 3, 1)
    for d in range(3):
        assert sorted(np.floor(u[:, d] * 50).astype(int)) == list(range(50))
    r = sample_unit("random", 1000, 2, 1)
    assert r.shape == (1000, 2) and 0 <= r.min() and r.max() < 1 and abs(r.mean() - 0.5) < 0.05


def test_the_shipped_example_reads():
    st = read_study(shipped_studies()["motor_gear"])
    assert st.robot_text is None  # the committed tutorial SCARA: no derivation on any worker
    assert len(DesignSpace(st)) == 16 and st.pareto == (("cycle_time", "motors_price"),)


BAD = [
    ("\n[[variable]]\nname = \"a_3\"\nvalues = [0.2, 0.3]\n", "variable[1] (a_3).name", "zero in the robot file"),
    ("\n[[variable]]\nname = \"d1\"\nvalues = [0.2, 0.3]\n", "variable[1] (d1).name", "new derivation"),
    ("\n[[variable]]\nname = \"m_7\"\nvalues = [0.2]\n", "variable[1] (m_7).name", "did you mean"),
    ("\n[[variable]]\nname = \"m_2\"\nvalues = [0.0, 1.0]\n", "variable[1] (m_2)", "m_2 = 0"),
    ("\n[[variable]]\nname = \"payload\"\nvalues = [-1.0]\n", "variable[1] (payload)", ">= 0 kg"),
    ("\n[[variable]]\nname = \"B_2\"\nrange = [0.0, 1.0]\n", "variable[1] (B_2)", "exactly one of step"),
    ("\n[[variable]]\nname = \"B_2\"\nrange = [1.0, 0.0]\nstep = 0.1\n", "variable[1] (B_2).range", "low <= high"),
    ("\n[[variable]]\nname = \"B_2\"\nlow = 0.0\nhigh = 1.0\n", "sample", "no [sample] table"),
    ("\n[[variable]]\nname = \"m_4\"\nvalues = [1.0]\n", "variable[1] (m_4).name", "varied twice"),
    ("\n[[variable]]\nname = \"B_2\"\nvalue = [1.0]\n", "variable[1]", "did you mean 'values'"),
    ("\n[[joint]]\nname = \"q2\"\nmotors = [\"C\"]\n", "joint[1] (q2).motors", "no motor 'C'"),
    ("\n[[joint]]\nname = \"q9\"\ngears = [10.0]\n", "joint[1].name", "no joint 'q9'"),
    ("\n[[joint]]\nname = \"q2\"\ngears = [0.0]\n", "joint[1] (q2).gears[0]", "G = 0"),
    ("\n[[task]]\ntype = \"orbit\"\n", "task[1].type", "expected one of"),
    ("\n[[task]]\nname = \"m2\"\ntype = \"trajectory\"\njoints = [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.5, 0.0]]\n"
     "duration = 1.0\n", "task[1] (m2).joints[1][2]", "outside the limits of joint 3"),
    ("\n[[task]]\nname = \"w\"\ntype = \"workspace\"\nshape = \"rectangle\"\nx = [0.1, 0.2]\ny = [0.0, 0.1]\n"
     "z = 0.45\nrequired = 1.5\n", "task[1] (w).required", "(0, 1]"),
    ("\n[[task]]\nname = \"c\"\ntype = \"cycle\"\nN = [4, 1, 4]\n", "task[1] (c).N", ">= 2"),
    ("\n[pareto]\nx = \"cycle_tim\"\ny = \"motors_price\"\n", "pareto.x", "did you mean 'cycle_time'"),
    ("\n[extra]\nfoo = 1\n", "top level", "unknown key 'extra'"),
]


@pytest.mark.parametrize("extra, where, what", BAD, ids=[b[1] for b in BAD])
def test_bad_study_files_name_the_field(extra, where, what):
    with pytest.raises(StudyFileError) as e:
        study(extra)
    msg = str(e.value)
    assert msg.startswith(f"t.toml: {where}:"), msg
    assert what in msg, msg
    assert isinstance(e.value, ScaraSymError) and isinstance(e.value, ValueError)


def test_more_bad_files():
    with pytest.raises(StudyFileError, match=r"t.toml: not a valid TOML file"):
        parse_study("[study\nname = 1", source="t.toml")
    with pytest.raises(StudyFileError, match=r"missing the \[study\] table"):
        parse_study("[[task]]\ntype = 'cycle'\n", source="t.toml")
    with pytest.raises(StudyFileError, match=r"study.robot: 'nothing.toml' is no robot file"):
        study(base=BASE.replace('robot = "scara_tutorial"', 'robot = "nothing.toml"'))
    with pytest.raises(StudyFileError, match=r"motor: the catalogue's 'B' is chosen by no \[\[joint\]\]"):
        study(base=BASE.replace('motors = ["A", "B"]', 'motors = ["A"]'))
    with pytest.raises(StudyFileError, match=r"motor\[1\] \(B\): missing the attribute price"):
        study(base=BASE.replace("price = 290.0\n", ""))
    with pytest.raises(StudyFileError, match=r"motor\[0\] \(A\).rated_torque: 9 N m exceeds its peak_torque"):
        study(base=BASE.replace("rated_torque = 1.27", "rated_torque = 9.0"))
    with pytest.raises(StudyFileError, match=r"joint\[0\] \(q1\).gears: G_1 is also a variable"):
        study("\n[[variable]]\nname = \"G_1\"\nvalues = [10.0]\n")
    with pytest.raises(StudyFileError, match=r"task: a study needs at least one \[\[task\]\]"):
        study(base=BASE[:BASE.index("[[task]]")])
    with pytest.raises(StudyFileError, match=r"cannot read the study file"):
        read_study("/nonexistent/study.toml")


# -- Pareto fronts against brute force ------------------------------------------------------------

def brute_front(P):
    P = np.asarray(P, dtype=float)
    keep = []
    for i, p in enumerate(P):
        if not np.all(np.isfinite(p)):
            continue
        if not any(np.all(q <= p) and np.any(q < p) for k, q in enumerate(P) if k != i and np.all(np.isfinite(q))):
            keep.append(i)
    return np.array(keep, dtype=int)


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("seed", range(4))
def test_pareto_front_against_brute_force(k, seed):
    rng = np.random.default_rng(seed)
    P = rng.integers(0, 12, size=(300, k)).astype(float)  # many ties and duplicates
    P[rng.integers(0, 300, 10), rng.integers(0, k, 10)] = np.nan
    P[rng.integers(0, 300, 5), 0] = np.inf
    assert np.array_equal(pareto_front(P), brute_front(P))
    Q = rng.random((200, k))
    assert np.array_equal(pareto_front(Q), brute_front(Q))


def test_pareto_front_edges():
    assert pareto_front(np.zeros((0, 2))).size == 0
    assert pareto_front([[1.0, 2.0], [1.0, 2.0]]).tolist() == [0, 1]  # equal points both stay
    assert pareto_front([[1.0, 2.0], [1.0, 3.0], [2.0, 2.0]]).tolist() == [0]
    with pytest.raises(ScaraSymError, match="pareto_front: points must be"):
        pareto_front([1.0, 2.0])


# -- the sweep's names, one shipped file with changes made in code -------------------------------------

def test_set_values_changes_a_shipped_study_and_refuses_what_it_cannot():
    import tomllib

    from scara_sym.study import StudyError, shipped_studies
    from scara_sym.study.overrides import set_values

    path = shipped_studies()["bench_sizing"]
    text = path.read_text(encoding="utf-8")
    new = set_values(text, {"study.chunk": 7, "sample.size": 2, "study.description": 'a "quoted" one'})
    doc, old = tomllib.loads(new), tomllib.loads(text)
    assert doc["study"]["chunk"] == 7 and doc["sample"]["size"] == 2 and doc["study"]["description"] == 'a "quoted" one'
    assert doc["motor"] == old["motor"] and doc["task"] == old["task"]  # nothing else changed
    st = parse_study(new, source=str(path))
    assert st.chunk == 7 and len(DesignSpace(st)) == 2 * 96
    for bad, what in (({"motor.Jm": 1.0}, "single \\[motor\\]"), ({"nosuch.x": 1}, "nosuch"), ({"chunk": 1}, "table.key"),
                      ({"study.chunk": [1]}, "no number")):
        with pytest.raises(StudyError, match=what):
            set_values(text, bad)


def test_sweep_names_are_the_study_commands(tmp_path, monkeypatch):
    from scara_sym import cli, sweep
    from scara_sym.study import shipped_studies
    from scara_sym.study.overrides import set_values

    parser = cli.build_parser()
    assert parser.parse_args(["sweep", "s.toml", "-o", "o"]).func is parser.parse_args(["study", "s.toml", "-o", "o"]).func
    assert cli.PASS_THROUGH["bench-sweep"][0] == cli.PASS_THROUGH["bench-study"][0] == "study.bench"
    path = tmp_path / "small.toml"  # 96 designs of the bench's study, one chunk
    path.write_text(set_values(shipped_studies()["bench_sizing"].read_text(encoding="utf-8"),
                               {"study.chunk": 96, "sample.size": 1}), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    res = sweep.run(path, progress=False)  # the default folder, in the current one
    assert res.complete and len(res) == 96 and res.folder == sweep.default_folder(sweep.read_study(path))
    assert (tmp_path / "bench-results" / "results.csv").is_file()
