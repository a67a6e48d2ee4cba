"""The benchmark (scara_sym/bench/): a --quick run writes every row (ik and the closed-loop
simulation included) with positive finite times, prints the ratios and draws the chart; it
still runs when Pinocchio and roboticstoolbox-python are missing; its own Pinocchio and rtb
models are the reference model of tests/pinocchio_ref.py. No speed is asserted: times depend
on the machine.
"""
from __future__ import annotations

import importlib.util
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym import bench
from scara_sym.derive.robot_file import read_robot

HERE = Path(__file__).resolve().parent
HAVE_PIN = importlib.util.find_spec("pinocchio") is not None
HAVE_RTB = importlib.util.find_spec("roboticstoolbox") is not None
TABLE_ROWS = [("single", q) for q in ("fk", "jacobian", "mass_matrix", "inverse_dynamics", "forward_dynamics", "ik")] \
    + [("batch", q) for q in ("inverse_dynamics", "forward_dynamics", "fk", "jacobian", "mass_matrix", "ik")]
EXPECTED_ROWS = TABLE_ROWS + [("simulation", "closed_loop")]
ROBOT_FILES = [Path(scara_sym.__file__).parent / "robots" / "scara_tutorial.toml",
               HERE / "robots" / "prrr_standard.toml", HERE / "robots" / "twisted_arm.toml"]
UNITS = {"single": "us per call", "batch": "us per point", "simulation": "us per run"}
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _positive_finite(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def _table_rows(table: str, rows: list[dict]) -> list[str]:
    """The printed line of each result row, in order (the table lists them in the JSON's order)."""
    lines = table.splitlines()
    found, i = [], 0
    for row in rows:
        while not lines[i].startswith(f"  {row['quantity']} "):
            i += 1
        found.append(lines[i])
        i += 1
    return found


def _printed(field: str, us: float, kind: str) -> None:
    """A table cell shows the row's time (the simulation section in ms)."""
    value = us / 1000 if kind == "simulation" else us
    assert float(field) == pytest.approx(value, rel=1e-2, abs=2e-3)


def _run(args, capsys):
    rc = bench.main(args)
    out = capsys.readouterr().out
    return rc, out


def test_quick_run_writes_every_row_and_prints_the_ratios(tmp_path, capsys):
    path, png = tmp_path / "out" / "bench.json", tmp_path / "out" / "bench.png"
    rc, out = _run(["--quick", "--json", str(path), "--png", str(png)], capsys)
    assert rc == 0
    res = json.loads(path.read_text(encoding="utf-8"))
    assert [(r["kind"], r["quantity"]) for r in res["rows"]] == EXPECTED_ROWS
    assert res["quick"] is True and res["robot"] == "scara_tutorial"
    assert res["pinocchio_available"] is HAVE_PIN and res["rtb_available"] is HAVE_RTB
    assert res["simulation_skipped"] is None
    assert png.read_bytes()[:8] == PNG_MAGIC  # the chart is written

    for r in res["rows"]:
        assert _positive_finite(r["scara_sym_us"]), r
        assert r["unit"] == UNITS[r["kind"]]
        if r["kind"] != "simulation":
            assert _positive_finite(r["casadi_us"]), r  # the ordinary casadi call (ik: functions['ik'])
        if r["kind"] == "batch":
            assert r["points"] == res["settings"]["points"]
        if r["quantity"] == "ik":
            # Pinocchio has no IK: its cells stay empty; scara-sym's closed form lands on the poses
            assert r["pinocchio_us"] is None and r["ratio"] is None
            assert "no inverse kinematics" in r["pinocchio_calls"]
            assert 0 <= r["max_pose_error"] < 1e-9, r
            if r["kind"] == "single":
                assert r["poses"] == res["timing"]["ik_poses"]
                assert _positive_finite(r["scara_sym_numeric_us"]), r  # the labelled reference
        elif HAVE_PIN:
            assert _positive_finite(r["pinocchio_us"]), r
            assert r["ratio"] == pytest.approx(r["pinocchio_us"] / r["scara_sym_us"])
            assert 0 <= r["max_rel_diff"] < 1e-9, r  # both sides compute the same numbers
            if r["kind"] == "single" and r["quantity"] in ("inverse_dynamics", "forward_dynamics"):
                assert _positive_finite(r["pinocchio_core_us"]), r
        if HAVE_RTB:
            assert _positive_finite(r["rtb_us"]), r
            assert r["rtb_ratio"] == pytest.approx(r["rtb_us"] / r["scara_sym_us"])
            assert r["rtb_calls"]
            # the same numbers (ik: rtb's converged solutions reach the poses; sim: the same motion)
            assert 0 <= r["rtb_max_rel_diff"] < (1e-7 if r["quantity"] == "ik" else 1e-9), r
            for label, err in r["rtb_other_max_rel_diff"].items():
                assert err < 1e-7, (label, r)  # the DHRobot's own calls agree too (no tool here)
            assert set(r["rtb_other_us"]) == set(r["rtb_other_max_rel_diff"])
            assert all(_positive_finite(v) for v in r["rtb_other_us"].values())
            if r["quantity"] == "ik":
                assert all(v == f"{r['poses']}/{r['poses']}" for v in r["rtb_converged"].values()), r
        else:
            assert r["rtb_us"] is None and r["rtb_ratio"] is None

    sim = res["rows"][-1]
    assert sim["steps"] == 5000 and sim["t_final"] == 5.0 and sim["dt"] == 1e-3
    assert sim["bench_sim"]["steps"] == 5000  # bench_sim's own results, saved whole
    # the repeated simulate() call with new gains, against the loop alone
    rep = sim["bench_sim"]["repeated_simulate"]
    assert rep["calls"] == res["timing"]["sim_repeat"] and _positive_finite(rep["mean_s"])
    assert _positive_finite(rep["best_s"]) and rep["best_s"] <= rep["mean_s"]
    assert sim["repeated_simulate_us"] == pytest.approx(rep["best_s"] * 1e6)  # best against best: like with like
    assert sim["repeated_simulate_ratio"] == pytest.approx(rep["best_s"] / rep["loop_s"])
    assert rep["mean_ratio"] == pytest.approx(rep["mean_s"] / rep["loop_s"])
    assert "  repeated simulate " in out and "x the loop alone" in out
    if HAVE_PIN:
        assert sim["ratio"] == pytest.approx(sim["bench_sim"]["pinocchio_s"] * 1e6 / sim["scara_sym_us"])

    # the table: printed, saved in the JSON, every row with its ratios, and the machine note
    assert res["table"] in out
    assert bench.MACHINE_NOTE in out
    assert "ratio" in out and "peer time / scara-sym time" in out
    assert "robot.ik_numeric" in out and "Pinocchio has none" in out
    for r, line in zip(res["rows"], _table_rows(res["table"], res["rows"])):
        fields = line.split()
        assert fields[0] == r["quantity"] and len(fields) == 7, line
        _printed(fields[1], r["scara_sym_us"], r["kind"])
        if r["pinocchio_us"] is not None:
            assert fields[3] == bench.format_ratio(r["ratio"]), line
            _printed(fields[2], r["pinocchio_us"], r["kind"])
        else:
            assert fields[2:4] == ["-", "-"], line
        if r["rtb_us"] is not None:
            assert fields[5] == bench.format_ratio(r["rtb_ratio"]), line
            _printed(fields[4], r["rtb_us"], r["kind"])
        else:
            assert fields[4:6] == ["-", "-"], line
        if r["casadi_us"] is not None:
            _printed(fields[6], r["casadi_us"], r["kind"])
        else:
            assert fields[6] == "-"


def test_runs_without_the_peers(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pinocchio", None)  # `import pinocchio` now raises ImportError
    monkeypatch.setitem(sys.modules, "roboticstoolbox", None)
    path, png = tmp_path / "bench.json", tmp_path / "bench.png"
    rc, out = _run(["--quick", "--points", "50", "--repeat", "1", "--json", str(path), "--png", str(png)], capsys)
    assert rc == 0
    res = json.loads(path.read_text(encoding="utf-8"))
    assert res["pinocchio_available"] is False and "pinocchio" in res["pinocchio_missing"]
    assert res["rtb_available"] is False and "roboticstoolbox" in res["rtb_missing"]
    assert [(r["kind"], r["quantity"]) for r in res["rows"]] == EXPECTED_ROWS
    for r in res["rows"]:
        assert _positive_finite(r["scara_sym_us"])
        assert r["kind"] == "simulation" or _positive_finite(r["casadi_us"])
        assert r["pinocchio_us"] is None and r["ratio"] is None
        assert r["rtb_us"] is None and r["rtb_ratio"] is None
    assert "Pinocchio: not measured" in out and "roboticstoolbox-python: not measured" in out and "optional" in out
    assert bench.MACHINE_NOTE in out
    for line in _table_rows(res["table"], res["rows"]):
        assert line.split()[2:6] == ["-", "-", "-", "-"], line  # the peers' columns empty
    assert png.read_bytes()[:8] == PNG_MAGIC  # a chart of scara-sym's bars alone


def test_measure_returns_the_results():
    res = bench.measure(quick=True, points=20, repeat=1, target_s=1e-4, pinocchio=False, rtb=False, sim=False)
    assert res["settings"] == {"repeat": 1, "target_s": 1e-4, "points": 20, "seed": 0}
    assert [(r["kind"], r["quantity"]) for r in res["rows"]] == TABLE_ROWS
    assert not res["pinocchio_available"] and not res["rtb_available"]
    assert res["simulation_skipped"] == "left out (sim=False)"
    table = bench.format_table(res)
    assert "scara-sym bench" in table and "closed_loop: left out" in table


def test_best_times_spends_a_budget_on_slow_calls():
    """A callable whose loops would take longer than the budget gets fewer repeats (three)."""
    calls = {"slow": 0, "fast": 0}

    def slow():
        calls["slow"] += 1
        time.sleep(0.01)

    def fast():
        calls["fast"] += 1

    out = bench.best_times({"slow": slow, "fast": fast}, repeat=10, target_s=1e-3, budget_s=0.03)
    assert calls["slow"] == 1 + 1 + 3  # warm-up, one trial loop (one call takes the target), 3 repeats
    assert out["slow"][1] == 1 and out["slow"][0] >= 0.01
    assert out["fast"][1] > 1 and _positive_finite(out["fast"][0])


def test_bad_arguments_and_robot(capsys, tmp_path):
    with pytest.raises(SystemExit):
        bench.main(["--points", "0"])
    assert bench.main(["--quick", "--robot", str(tmp_path / "missing.toml")]) == 2
    assert "missing.toml" in capsys.readouterr().err


@pytest.mark.skipif(not HAVE_PIN, reason="Pinocchio (pip install pin) not installed")
@pytest.mark.parametrize("robot_file", ROBOT_FILES, ids=lambda p: p.stem)
def test_bench_model_is_the_reference_model(robot_file):
    """bench.PinocchioSide (inside the package) builds the model of tests/pinocchio_ref.py."""
    import pinocchio as pin
    from pinocchio_ref import PinocchioRef

    spec = read_robot(robot_file)
    side, ref = bench.PinocchioSide(spec, pin), PinocchioRef(spec)
    a, b = side.model, ref.model
    assert a.nq == b.nq == spec.n
    for i in range(1, a.njoints):
        assert np.allclose(a.jointPlacements[i].homogeneous, b.jointPlacements[i].homogeneous, atol=1e-14)
        assert np.allclose(a.inertias[i].toDynamicParameters(), b.inertias[i].toDynamicParameters(), atol=1e-14)
    assert np.allclose(a.armature, b.armature) and np.allclose(a.gravity.vector, b.gravity.vector)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-1, 1, (3, spec.n))
        qd[rng.integers(spec.n)] = 0.0  # friction at rest: no Coulomb term
        tau = ref.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(side.friction(qd), ref.friction_torque(qd), atol=1e-14)
        for name, want in (("fk", ref.fk(q)), ("jacobian", ref.jacobian(q)), ("mass_matrix", ref.mass_matrix(q)),
                           ("inverse_dynamics", tau), ("forward_dynamics", qdd)):
            np.testing.assert_allclose(side.single(name, q, qd, qdd, tau)(), want, atol=1e-9, err_msg=name)
        Q, QD, QDD, TAU = (np.tile(x, (3, 1)) for x in (q, qd, qdd, tau))
        np.testing.assert_allclose(side.batch("inverse_dynamics", Q, QD, QDD, TAU)(), TAU, atol=1e-9)
        np.testing.assert_allclose(side.batch("forward_dynamics", Q, QD, QDD, TAU)(), QDD, atol=1e-9)
        np.testing.assert_allclose(side.batch("fk", Q, QD, QDD, TAU)(), np.tile(ref.fk(q), (3, 1, 1)), atol=1e-12)
        np.testing.assert_allclose(side.batch("jacobian", Q, QD, QDD, TAU)(), np.tile(ref.jacobian(q), (3, 1, 1)),
                                   atol=1e-12)
        np.testing.assert_allclose(side.batch("mass_matrix", Q, QD, QDD, TAU)(),
                                   np.tile(ref.mass_matrix(q), (3, 1, 1)), atol=1e-12)


@pytest.mark.skipif(not (HAVE_PIN and HAVE_RTB), reason="needs Pinocchio (the reference) and roboticstoolbox-python")
@pytest.mark.parametrize("robot_file", ROBOT_FILES, ids=lambda p: p.stem)
def test_rtb_model_is_the_reference_model(robot_file):
    """bench.RtbSide's DHRobot (standard and modified D-H, base, tool, tilted gravity, negative gear
    ratio, Coulomb friction) computes the reference's numbers, its rne with the motor terms in it."""
    import roboticstoolbox as rtb
    from pinocchio_ref import PinocchioRef

    spec = read_robot(robot_file)
    side, ref = bench.RtbSide(spec, rtb), PinocchioRef(spec)
    bare = bench.RtbSide(spec.without_motors(), rtb)  # rtb without Jm, B, Tc: the rigid body alone
    ref_bare = PinocchioRef(spec.without_motors())
    rng = np.random.default_rng(4)
    Q, QD, QDD = rng.uniform(-1, 1, (3, 4, spec.n))
    QD[0, rng.integers(spec.n)] = 0.0  # friction at rest: no Coulomb term
    TAU = np.array([ref.inverse_dynamics(*s) for s in zip(Q, QD, QDD)])
    for q, qd, qdd, tau in zip(Q, QD, QDD, TAU):
        for name, want in (("fk", ref.fk(q)), ("jacobian", ref.jacobian(q)), ("mass_matrix", ref.mass_matrix(q)),
                           ("inverse_dynamics", tau), ("forward_dynamics", qdd)):
            np.testing.assert_allclose(side.single(name, q, qd, qdd, tau)(), want, atol=1e-9, err_msg=name)
        for label, fn in side.others("fk", q).items():
            np.testing.assert_allclose(fn(), ref.fk(q), atol=1e-12, err_msg=label)
        for label, fn in side.others("jacobian", q).items():
            np.testing.assert_allclose(fn(), ref.jacobian(q), atol=1e-12, err_msg=label)
        # the motor terms are rtb's too: without them its rne is the rigid body's
        np.testing.assert_allclose(bare.single("inverse_dynamics", q, qd, qdd, tau)(),
                                   ref_bare.inverse_dynamics(q, qd, qdd), atol=1e-9)
        assert np.max(np.abs(TAU - np.array([ref_bare.inverse_dynamics(*s) for s in zip(Q, QD, QDD)]))) > 1e-3
    want = {"fk": [ref.fk(q) for q in Q], "jacobian": [ref.jacobian(q) for q in Q],
            "mass_matrix": [ref.mass_matrix(q) for q in Q], "inverse_dynamics": TAU, "forward_dynamics": QDD}
    for name, w in want.items():
        np.testing.assert_allclose(side.batch(name, Q, QD, QDD, TAU)(), np.array(w), atol=1e-9, err_msg=name)
