"""Running a study: rows against the Robot computed independently (folded Functions, the
formulas by hand), resume after an interruption without recomputing a finished chunk, the
results folder's refusals, the same results on a 2-worker Dask LocalCluster as serially, a
worker killed mid-study (nothing lost, nothing doubled), the command line and the plot."""
from __future__ import annotations

import functools
import math
import os
import signal
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym.study import StudyError, evaluate_design, parse_study, read_results, run
from scara_sym.trajectory import quintic

ROOT = Path(__file__).resolve().parents[1]
Q0 = [0.0, 0.0, 0.0, 0.0]
Q1 = [1.5707963267948966, -0.7853981633974483, 0.1, 1.5707963267948966]

#: 2 x 5 x 2 x 2 x 5 = 200 designs, sized along a 0.5 s quintic (some over a limit) and a work area (the
#: shipped file; the tests' variants change a few of its lines)
STUDY_FILE = ROOT / "scara_sym" / "studies" / "sizing200.toml"
STUDY200 = STUDY_FILE.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def study200(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "sizing200.toml"
    path.write_text(STUDY200)
    from scara_sym.study import read_study

    return read_study(path)


@pytest.fixture(scope="module")
def serial(study200, tmp_path_factory):
    return run(study200, tmp_path_factory.mktemp("serial") / "out", progress=False)


def same_rows(a, b):
    """Every row equal, column by column (nan equal to nan), the timing column aside."""
    assert len(a.rows) == len(b.rows)
    for ra, rb in zip(a.rows, b.rows):
        for c, _ in a.columns:
            if c == "seconds":
                continue
            x, y = ra[c], rb[c]
            assert x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y)), (ra["index"], c, x, y)


def test_the_rows_against_the_robot(serial, study200):
    """Sizing of a few designs by hand: the Robot with the design's numbers (folded Functions, not
    the study's parametric call), peak |tau| / |G| against the catalogue's peak torque, peak |qd| |G|
    against its speed, the RMS against its rated torque."""
    res = serial
    assert res.complete and len(res) == 200
    feasible = res.column("feasible")
    assert 0 < feasible.sum() < 200  # the 0.5 s move is too fast for some designs
    base = scara_sym.load(backend="interpreted")
    motors = {m.name: m for m in study200.motors}
    t = np.linspace(0.0, 0.5, 21)
    q, qd, qdd = quintic(Q0, Q1, t)
    for i in (0, 37, 111, 199):
        r = res.rows[i]
        m = motors[r["motor_q1"]]
        robot = base.with_params(m_4=r["m_4"], B_3=r["B_3"], Jm_4=r["Jm_4"], Jm_1=m.Jm, G_1=r["G_1"], G_2=r["G_2"])
        tau = robot.inverse_dynamics(q, qd, qdd)
        G = np.array([j.motor.G for j in robot.spec.joints])
        peak = [m.peak_torque] + [j.motor.peak_torque for j in robot.spec.joints[1:]]
        speed = [m.max_speed] + [j.motor.max_speed for j in robot.spec.joints[1:]]
        for j, name in enumerate(["q1", "q2", "q3", "q4"]):
            assert r[f"move.torque_util_{name}"] == pytest.approx(np.max(np.abs(tau[:, j])) / abs(G[j]) / peak[j],
                                                                  rel=1e-9)
            assert r[f"move.speed_util_{name}"] == pytest.approx(np.max(np.abs(qd[:, j])) * abs(G[j]) / speed[j],
                                                                 rel=1e-12)
        tm = tau[:, 0] / G[0]
        rms = math.sqrt(np.sum((tm[1:] ** 2 + tm[:-1] ** 2) / 2 * np.diff(t)) / 0.5)
        assert r["move.rms_util_q1"] == pytest.approx(rms / m.rated_torque, rel=1e-9)
        assert math.isnan(r["move.rms_util_q2"])  # no rated torque given for the robot file's motors
        over = max(r[f"move.{k}_util_{n}"] for k in ("torque", "speed") for n in ("q1", "q2", "q3", "q4"))
        over = max(over, r["move.rms_util_q1"])
        assert r["feasible"] == (over <= 1 + 1e-6)
        assert (r["status"] == "ok") == r["feasible"]
        if not r["feasible"]:
            assert r["reason"].startswith("move: over a limit: ")
        # the annulus r in [0.1, 0.4] m, |phi| <= 1 rad at z = 0.45 m lies inside r in [0.05, 0.45] m
        assert r["area.coverage"] == 1.0 and r["area.feasible"]
    assert res.rows[3]["motors_price"] == 200.0 and res.rows[10]["motors_price"] == 290.0


def test_work_area_coverage_by_hand(tmp_path):
    """A rectangle reaching beyond the arm: the fraction of its grid within r <= 0.45 m, counted here."""
    text = STUDY200.split("[[task]]")[0].replace("chunk = 20", "chunk = 200") + """
[[task]]
name = "tray"
type = "workspace"
shape = "rectangle"
x = [0.30, 0.60]
y = [-0.10, 0.10]
z = [0.45, 0.55]
spacing = 0.02
required = 0.5
"""
    st = parse_study(text, source=str(tmp_path / "t.toml"))
    from scara_sym.study import context

    cov = context(st).coverage["tray"]
    X, Y = np.meshgrid(np.linspace(0.30, 0.60, 16), np.linspace(-0.10, 0.10, 11))
    assert cov == pytest.approx(np.mean(np.hypot(X, Y) <= 0.45), abs=1e-12)
    assert 0.3 < cov < 0.8


def logged(log, ctx, index, inputs):
    """evaluate_design, each evaluation noted in `log` (one index a line)."""
    with open(log, "a") as fh:
        fh.write(f"{index}\n")
    return evaluate_design(ctx, index, inputs)


def test_resume_recomputes_nothing_finished(study200, serial, tmp_path):
    out = tmp_path / "out"
    first, second = tmp_path / "first.log", tmp_path / "second.log"
    part = run(study200, out, max_chunks=3, progress=False, evaluate=functools.partial(logged, first))
    assert not part.complete and len(part) == 60 and not (out / "results.csv").exists()
    assert sorted(map(int, first.read_text().split())) == list(range(60))
    with pytest.raises(StudyError, match=r"already holds results of this study \(3 of 10 chunks\): resume"):
        run(study200, out, progress=False)
    seen = []
    done = run(study200, out, resume=True, evaluate=functools.partial(logged, second),
               progress=lambda k, total, text: seen.append(k))
    again = list(map(int, second.read_text().split()))
    assert sorted(again) == list(range(60, 200))  # nothing of the first 3 chunks evaluated again
    assert seen[-1] == 200 and seen[0] == 80
    same_rows(done, serial)
    assert (out / "results.csv").is_file()
    same_rows(read_results(out), serial)


def test_the_results_folder_is_never_overwritten(study200, tmp_path):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    with pytest.raises(StudyError, match="holds other files"):
        run(study200, foreign, progress=False)
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    out = tmp_path / "out"
    run(study200, out, max_chunks=1, progress=False)
    other = parse_study(STUDY200.replace('name = "sizing200"', 'name = "other"'), source=str(tmp_path / "o.toml"))
    with pytest.raises(StudyError, match=r"holds the results of another study \('sizing200'"):
        run(other, out, resume=True, progress=False)
    with pytest.raises(StudyError, match="chunks of 20 designs"):
        run(study200, out, resume=True, chunk=7, progress=False)


def test_a_cycle_design_and_a_payload(tmp_path):
    """The study's cycle task against pick_and_place_cycle on a Robot assembled here (payload merged
    by with_payload, the catalogue motor's Jm and limits, the gear ratio)."""
    text = """
[study]
name = "cycle1"
[[variable]]
name = "payload"
values = [1.5]
[payload]
com = [0.0, 0.0, 0.02]
[[motor]]
name = "A"
Jm = 3.7e-5
peak_torque = 3.82
max_speed = 628.0
[[joint]]
name = "q1"
motors = ["A"]
gears = [80.0]
[[task]]
name = "cycle"
type = "cycle"
N = [3, 8, 3]
"""
    st = parse_study(text, source=str(tmp_path / "c.toml"))
    res = run(st, tmp_path / "out", progress=False)
    r = res.rows[0]
    from scara_sym.optimize import pick_and_place_cycle

    robot = scara_sym.load(backend="interpreted").with_params(Jm_1=3.7e-5, G_1=80.0).with_payload(1.5, (0, 0, 0.02))
    lim = {"torque": [3.82 * 80.0] + [j.motor.joint_torque_limit for j in robot.spec.joints[1:]],
           "speed": [628.0 / 80.0] + [j.motor.joint_speed_limit for j in robot.spec.joints[1:]]}
    cyc = pick_and_place_cycle(robot, N=(3, 8, 3), limits=lim, verbose=False, max_iter=300)
    assert r["cycle.cycle_time"] == pytest.approx(cyc.cycle_time, rel=1e-6)
    assert r["cycle_time"] == r["cycle.cycle_time"]
    assert r["feasible"] and r["limiting"].startswith(("cycle: torque", "cycle: speed"))  # a limit held at 100 %
    assert r["cycle.torque_util_q1"] <= 1 + 1e-6 and r["cycle.speed_util_q1"] <= 1 + 1e-6
    assert float(r["limiting"].split()[-2]) == pytest.approx(100.0, abs=0.1)


def test_a_design_that_breaks_a_rule_is_a_row(tmp_path):
    """Izz_2 = 0.1 kg m^2 is a number the reader takes, but with Ixx_2 = Iyy_2 = 0.03 it breaks the
    triangle inequality of the principal moments: those designs are rows with status "invalid"."""
    text = STUDY200.replace('name = "m_4"\nvalues = [0.3, 0.6]', 'name = "Izz_2"\nvalues = [0.005, 0.1]')
    st = parse_study(text, source=str(tmp_path / "t.toml"))
    res = run(st, tmp_path / "out", progress=False)
    bad = [r for r in res.rows if r["Izz_2"] == 0.1]
    assert len(bad) == 100 and all(r["status"] == "invalid" and not r["feasible"] for r in bad)
    assert "inertia of link 2" in bad[0]["reason"] and bad[0]["reason"].startswith("design ")
    assert all(r["status"] != "invalid" for r in res.rows if r["Izz_2"] == 0.005)


# -- Dask -----------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_two_workers_give_the_serial_results(study200, serial, client, tmp_path):
    res = run(study200, tmp_path / "out", client=client, progress=False)
    assert res.complete
    same_rows(res, serial)


def kill_once(marker, ctx, index, inputs):
    """evaluate_design; the first process to reach design 57 writes its pid into `marker` and dies."""
    if index == 57:
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            pass
        else:
            os.write(fd, str(os.getpid()).encode())
            os.close(fd)
            os.kill(os.getpid(), signal.SIGKILL)
    return evaluate_design(ctx, index, inputs)


def test_a_worker_killed_mid_study(study200, serial, client, tmp_path):
    marker = tmp_path / "killed"
    res = run(study200, tmp_path / "out", client=client, progress=False, evaluate=functools.partial(kill_once, marker))
    pid = int(marker.read_text())
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # that worker is gone; its chunk was done by another
    assert pid != os.getpid()
    assert [r["index"] for r in res.rows] == list(range(200))  # nothing lost, nothing doubled
    same_rows(res, serial)
    lines = (tmp_path / "out" / "results.csv").read_text().splitlines()
    assert len(lines) == 201


# -- the command line and the picture ---------------------------------------------------------------

def test_the_command_line(study200, tmp_path, capsys):
    from scara_sym.cli import main

    out = tmp_path / "out"
    assert main(["sweep", study200.source, "-o", str(out), "--chunk", "100"]) == 0
    text = capsys.readouterr().out
    assert "study sizing200: 200 of 200 designs" in text and "Pareto front of move.rms_util_q1 and motors_price" in text
    assert (out / "pareto_move_rms_util_q1_motors_price.png").stat().st_size > 10_000
    assert (out / "pareto_move_rms_util_q1_motors_price.csv").is_file()
    # the best design of each criterion as a robot file: it reads back as that design's spec
    from scara_sym.spec import read_robot
    from scara_sym.study.evaluate import design_spec

    best = read_robot(out / "best_motors_price.toml")
    index = int(best.name.rsplit("_", 1)[1])
    spec, _ = design_spec(study200, index)
    assert best.params() == spec.params() and best.joints[0].motor == spec.joints[0].motor
    assert [j.qlim for j in best.joints] == [j.qlim for j in spec.joints] and best.tool == spec.tool
    assert main(["study", study200.source, "-o", str(out)]) == 2
    assert "error: " in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text(STUDY200.replace('name = "m_4"', 'name = "a_3"'))  # a zero length: structure
    assert main(["study", str(bad), "-o", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err
    assert "variable[0] (a_3).name" in err and "geometry" in err and not (tmp_path / "o2").exists()


def test_plot_pareto(serial, tmp_path):
    from scara_sym.plots.study import plot_pareto

    path = plot_pareto(serial, "move.rms_util_q1", "motors_price", tmp_path / "p.png")
    assert path.stat().st_size > 10_000
    front = serial.front("move.rms_util_q1", "motors_price")
    assert front and all(r["feasible"] for r in front)
    with pytest.raises(scara_sym.InputError, match="no column 'nope'"):
        plot_pareto(serial, "nope", "motors_price", tmp_path / "q.png")


def test_bench_sweep_serial_figures():
    """The benchmark's serial part on a small study (the Dask part is what test_two_workers... checks)."""
    from scara_sym.study.bench import bench_sweep

    lines = []
    figures = bench_sweep(designs=96, chunk=48, dask=False, out=lines.append)
    assert figures["serial"]["designs_per_second"] > 0 and 0 < figures["design_seconds"] < figures["serial"]["seconds"]
    assert figures["row_bytes"] > 100 and figures["columns"] > 20
    assert lines[0].startswith("bench-sweep: 96 designs") and any("serial:" in x for x in lines)


def test_the_serial_path_needs_no_dask(tmp_path):
    """A serial study in a fresh interpreter where importing dask fails."""
    import subprocess
    import sys

    path = tmp_path / "s.toml"
    path.write_text(STUDY200.replace('values = [0.3, 0.6]', 'values = [0.3]').replace("size = 5", "size = 1"))
    code = ("import sys\n"
            "class Block:\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name.split('.')[0] in ('dask', 'distributed'):\n"
            "            raise ImportError('blocked: ' + name)\n"
            "sys.meta_path.insert(0, Block())\n"
            "from scara_sym.study import run\n"
            f"res = run({str(path)!r}, {str(tmp_path / 'out')!r}, progress=False)\n"
            "assert res.complete and len(res) == 20, res\n"
            "assert not any(m.split('.')[0] in ('dask', 'distributed') for m in sys.modules)\n"
            "from scara_sym.study import StudyError\n"
            "try:\n"
            f"    run({str(path)!r}, {str(tmp_path / 'out2')!r}, workers=2, progress=False)\n"
            "except StudyError as e:\n"
            "    assert 'pip install' in str(e) and \"scara-sym[study]\" in str(e), e\n"
            "else:\n"
            "    raise AssertionError('no error without dask')\n"
            f"assert not __import__('os').path.exists({str(tmp_path / 'out2')!r})\n")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tmp_path, timeout=120)
