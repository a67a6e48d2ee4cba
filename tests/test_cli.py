"""The `scara-sym` command line, run in-process through main() (and once as `python -m scara_sym`)."""
from __future__ import annotations

import io
import json
import math
import re
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym import cli, demo

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
GENERATED_FILES = {"manifest.json", "robot.toml", "scara_tutorial.py", "scara_tutorial.c", "scara_tutorial.h",
                   "equations.md"}


def _committed_dir() -> Path:
    import scara_sym.generated

    return Path(scara_sym.generated.__file__).resolve().parent / "scara_tutorial"


def _table_rows(text: str) -> dict[int, list[str]]:
    """The D-H table's rows, j -> cells (the first table in `text` whose header starts with j)."""
    rows: dict[int, list[str]] = {}
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if re.match(r"\|\s*j\s*\|", line))
    for line in lines[start + 2:]:
        if line.startswith("+"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[int(cells[0])] = cells
    return rows


def _assert_error_line(code: int, err: str, *words: str) -> None:
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("scara-sym: error: ")
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])


# -- info -----------------------------------------------------------------------------------------

def _check_scara_table(text: str) -> None:
    assert "modified D-H" in text
    rows = _table_rows(text)
    assert sorted(rows) == [1, 2, 3, 4]
    # columns: j, theta, d, a, alpha, offset, type, qlim
    theta = {j: r[1] for j, r in rows.items()}
    d = {j: r[2] for j, r in rows.items()}
    a = {j: r[3] for j, r in rows.items()}
    assert theta == {1: "q1", 2: "q2", 3: "0", 4: "q4"}
    assert d == {1: "0.3", 2: "0", 3: "q3", 4: "0.1"}
    assert a == {1: "0", 2: "0.25", 3: "0.2", 4: "0"}
    assert all(float(r[4]) == 0 for r in rows.values())  # every twist zero
    assert rows[3][6].startswith("P") and all(rows[j][6].startswith("R") for j in (1, 2, 4))
    assert rows[3][7] == "[0, 0.2] m"


def test_info_default_robot(capsys):
    assert cli.main(["info"]) == 0
    out = capsys.readouterr().out
    _check_scara_table(out)
    # the dynamic parameters and the rotor inertia that dominates joints 1 and 2
    assert "[0, 0, -0.15]" in out and "[0.05, 0.05, 0.01, 0, 0, 0]" in out
    assert "[0, 0, -9.81] m/s^2" in out
    rotor = out[out.index("Reflected rotor inertia"):]
    row1 = [c.strip() for c in next(l for l in rotor.splitlines() if re.match(r"\|\s+1 \|", l)).strip("|").split("|")]
    assert row1[1:4] == ["0.5312", "10.0000", "10.5312"]


def test_info_as_python_module():
    proc = subprocess.run([sys.executable, "-m", "scara_sym", "info"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    _check_scara_table(proc.stdout)
    assert proc.stderr == ""


def test_info_of_a_generated_folder(capsys):
    assert cli.main(["info", str(_committed_dir())]) == 0
    _check_scara_table(capsys.readouterr().out)


def test_info_of_a_missing_robot(capsys, tmp_path):
    code = cli.main(["info", str(tmp_path / "nope.toml")])
    _assert_error_line(code, capsys.readouterr().err, "nope.toml")


# -- demo -----------------------------------------------------------------------------------------

def _quintic_reference(q0, q1, t):
    """jtraj's rest-to-rest quintic, written out: q = q0 + h (10 s^3 - 15 s^4 + 6 s^5)."""
    T = t[-1] - t[0]
    s = ((t - t[0]) / T)[:, None]
    h = np.asarray(q1) - np.asarray(q0)
    q = q0 + h * (10 * s**3 - 15 * s**4 + 6 * s**5)
    qd = h * (30 * s**2 - 60 * s**3 + 30 * s**4) / T
    qdd = h * (60 * s - 180 * s**2 + 120 * s**3) / T**2
    return q, qd, qdd


def _peak_rows(out: str) -> dict[int, list[float]]:
    """Example 6's peak table: joint -> [peak, time, rigid peak, rigid time, limit]."""
    block = out[out.index("Peak joint torque"):]
    rows = {}
    for line in block.splitlines()[2:]:
        m = re.match(r"\s+(\d)\s+(N m|N)\s+([\d.]+)\s+([\d.]+)s\s+([\d.]+)\s+([\d.]+)s\s+([\d.]+)", line)
        if not m:
            break
        rows[int(m.group(1))] = [float(m.group(k)) for k in range(3, 8)]
    return rows


def test_demo_prints_the_figures_and_writes_the_plots(capsys, tmp_path):
    out_dir = tmp_path / "demo"
    assert cli.main(["demo", "-o", str(out_dir)]) == 0
    out = capsys.readouterr().out

    # example 1: the model, and the note on the tutorial's mistakes
    _check_scara_table(out)
    assert "[theta d a alpha sigma]" in out and "gravity upward" in out

    # example 2, computed here from the D-H table: planar two-link arm, then heights
    q1, q2, q3, q4 = math.pi / 4, -math.pi / 6, 0.1, math.pi / 3
    x = 0.25 * math.cos(q1) + 0.2 * math.cos(q1 + q2)
    y = 0.25 * math.sin(q1) + 0.2 * math.sin(q1 + q2)
    z = 0.3 + q3 + 0.1
    yaw = q1 + q2 + q4
    assert f"{x:.4f}, {y:.4f}, {z:.4f}" == "0.3700, 0.2285, 0.5000"
    assert f"Position [x, y, z] = [{x:.4f}, {y:.4f}, {z:.4f}] m" in out
    pose_rows = [f"{math.cos(yaw):9.4f}  {-math.sin(yaw):9.4f}  {0:9.4f}  {x:9.4f}",
                 f"{math.sin(yaw):9.4f}  {math.cos(yaw):9.4f}  {0:9.4f}  {y:9.4f}",
                 f"{0:9.4f}  {0:9.4f}  {1:9.4f}  {z:9.4f}"]
    for row in pose_rows:
        assert row in out, row
    assert f"[0.0000, 0.0000, {yaw:.4f}] rad" in out

    # example 6: the peak torques, against Pinocchio's rnea on an independently written quintic
    pin_ref = pytest.importorskip("pinocchio_ref")
    from scara_sym.derive.robot_file import read_robot

    spec = read_robot(scara_sym.default_robot_file())
    t = np.arange(101) * 0.05
    q, qd, qdd = _quintic_reference(np.zeros(4), [math.pi / 2, -math.pi / 4, 0.1, math.pi / 2], t)
    rows = _peak_rows(out)
    assert sorted(rows) == [1, 2, 3, 4]
    for label, model in (("motors", spec), ("rigid", spec.without_motors())):
        ref = pin_ref.PinocchioRef(model)
        tau = np.array([ref.inverse_dynamics(q[k], qd[k], qdd[k]) for k in range(len(t))])
        peaks = np.abs(tau).max(axis=0)
        col = 0 if label == "motors" else 2
        for j in range(4):
            assert rows[j + 1][col] == pytest.approx(peaks[j], abs=1e-4), (label, j + 1)
            # the printed time is where the peak occurs (symmetric curves have two such times)
            k = int(round(rows[j + 1][col + 1] / 0.05))
            assert abs(tau[k, j]) == pytest.approx(peaks[j], rel=1e-9), (label, j + 1)
    # the prismatic joint carries the weight of links 3 and 4: (0.8 + 0.3) 9.81 N and a little more
    assert 1.1 * 9.81 < rows[3][2] < 1.1 * 9.81 + 0.1

    # the plots and animations
    pngs = ["example1_robot_q0.png", "example4_joint_trajectory.png", "example4_minimum_time.png", "example6_joint_torques.png",
            "example6_sizing.png", "example7_responses.png", "example8_workspace.png"]
    gifs = ["example4_animation.gif", "example5_line.gif"]
    for name in pngs + gifs:
        path = out_dir / name
        assert path.is_file(), name
        data = path.read_bytes()
        assert data[:8] == PNG_SIGNATURE if name.endswith(".png") else data[:6] in (b"GIF87a", b"GIF89a")
        assert len(data) > 20_000, (name, len(data))
        assert str(path) in out
    assert sorted(p.name for p in out_dir.iterdir()) == sorted(pngs + gifs)

    # examples 3, 5 and 8: both IK branches, the refused line, the exact workspace bounds
    assert "elbow +:  q = [1.0472, 0.7854, 0.1500, -0.7854]" in out and "elbow -:" in out
    assert "REFUSED: cartesian_line: the line leaves the workspace at sample 1 of 100" in out
    assert "reachable z in [400.0, 600.0] mm" in out
    assert "r in [50.0, 450.0] mm; height z in [400.0, 600.0] mm" in out and "all inside the exact bounds: True" in out


def test_demo_run_returns_the_figures(tmp_path):
    buf = io.StringIO()
    r = demo.run(tmp_path, out=buf)
    assert "Example 6" in buf.getvalue()
    assert r["pose"].shape == (4, 4)
    np.testing.assert_allclose(r["position"], r["pose"][:3, 3])
    np.testing.assert_allclose(r["zyz"], [0.0, 0.0, 5 * math.pi / 12], atol=1e-12)
    assert r["peaks"].shape == r["peaks_rigid"].shape == (4,)
    np.testing.assert_allclose(r["peaks"], np.abs(r["tau"]).max(axis=0))
    # the rotor inertia and viscous friction dominate the revolute joints
    assert (r["peaks"][[0, 1, 3]] > 10 * r["peaks_rigid"][[0, 1, 3]]).all()
    assert set(r["files"]) == {"example1_robot", "example4_curves", "example4_animation", "example4_minimum_time", "example5_animation",
                               "example6_sizing", "example6_torques", "example7_responses", "example8_workspace"}
    # example 7: the tutorial's PD leaves q3 short by about (m3 + m4) g / Kp3 and below its lower limit
    assert r["sim_errors"]["PD, tutorial's scheme (dt 0.01)"][2] == pytest.approx(1.1 * 9.81 / 50, abs=2e-3)
    assert [e.joint for e in r["sim_events"]] == [2]
    assert abs(r["sim_errors"]["PD + gravity compensation (RK4)"][2]) < 1e-4
    assert np.abs(r["sim_errors"]["computed torque, 2 s quintic (RK4)"]).max() < 1e-4
    # example 4 optimised: far faster than the 5 s quintic, on the torque limits of joints 1 and 2
    assert 0.3 < r["min_time"] < 1.0 and 0.5 < r["cycle_time"] < 2.0
    assert np.abs(r["min_time_result"].tau[:, :2]).max() == pytest.approx(380.0, rel=1e-3)
    assert max(r["ik_errors"]) < 1e-12 and r["line_error"] < 1e-9 and r["cloud_inside"]
    assert all(Path(p).parent == tmp_path for p in r["files"].values())


# -- derive ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def derived(tmp_path_factory):
    """`scara-sym derive ROBOT -o DIR` of the default robot file, run once: (code, out, err, DIR, argv)."""
    import contextlib

    out_dir = tmp_path_factory.mktemp("derive") / "x"
    argv = ["derive", str(scara_sym.default_robot_file()), "-o", str(out_dir)]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue(), out_dir, argv


def test_derive_robot_into_a_folder(derived):
    code, out, err, out_dir, argv = derived
    assert code == 0, err
    assert GENERATED_FILES <= {p.name for p in out_dir.iterdir()}
    manifest = json.loads((out_dir / "manifest.json").read_text())
    assert manifest["regenerate"] == f"scara-sym derive {argv[1]} -o {argv[3]}"
    assert "[derive]" in err  # progress on stderr
    assert "inverse_dynamics" in out and str(manifest["instructions"]["inverse_dynamics"]) in out
    assert re.search(r"derivation \d+\.\d\d s", out)
    # the folder loads, and computes what the committed code computes
    robot = scara_sym.load(out_dir)
    q = [0.3, -0.2, 0.05, 1.0]
    np.testing.assert_allclose(robot.fk(q), scara_sym.load().fk(q), atol=1e-15)


def test_info_of_the_derived_folder(derived, capsys):
    assert cli.main(["info", str(derived[3])]) == 0
    out = capsys.readouterr().out
    _check_scara_table(out)
    assert str(derived[3]) in out


def test_derive_default_reproduces_the_committed_files(monkeypatch, tmp_path, capsys):
    from scara_sym.derive.pipeline import same_content

    target = tmp_path / "scara_tutorial"
    monkeypatch.setattr(cli, "default_generated_dir", lambda: target)
    assert cli.main(["derive"]) == 0
    assert same_content(target, _committed_dir())
    assert json.loads((target / "manifest.json").read_text())["regenerate"] == "scara-sym derive"
    assert str(target) in capsys.readouterr().out


def test_default_target_is_the_package_folder():
    assert cli.default_generated_dir() == _committed_dir()


def test_derive_without_output_writes_under_generated(monkeypatch, tmp_path, capsys):
    robot = tmp_path / "my_arm.toml"
    robot.write_bytes(scara_sym.default_robot_file().read_bytes())
    monkeypatch.chdir(tmp_path)
    assert cli.main(["derive", "my_arm.toml"]) == 0
    folder = tmp_path / "generated" / "scara_tutorial"  # named after the robot's `name`
    assert GENERATED_FILES <= {p.name for p in folder.iterdir()}
    assert json.loads((folder / "manifest.json").read_text())["regenerate"] == "scara-sym derive my_arm.toml"


def test_derive_bad_robot_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    text = scara_sym.default_robot_file().read_text().replace("mass = 0.8", "mass = -0.8", 1)
    bad.write_text(text)
    code = cli.main(["derive", str(bad), "-o", str(tmp_path / "out")])
    _assert_error_line(code, capsys.readouterr().err, "bad.toml", "joint 3", "mass", "-0.8")
    assert not (tmp_path / "out").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.toml"]  # no half-written folder


def test_derive_missing_and_unparsable_files(tmp_path, capsys):
    code = cli.main(["derive", str(tmp_path / "missing.toml"), "-o", str(tmp_path / "o")])
    _assert_error_line(code, capsys.readouterr().err, "missing.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text("name = \n[[joint\n")
    code = cli.main(["derive", str(broken)])
    _assert_error_line(code, capsys.readouterr().err, "broken.toml", "TOML")


# -- bench and usage ------------------------------------------------------------------------------

def test_bench_passes_its_arguments_through(monkeypatch):
    seen = {}
    fake = types.ModuleType("scara_sym.bench")

    def fake_main(argv):
        seen["argv"] = argv
        return 0

    fake.main = fake_main
    monkeypatch.setitem(sys.modules, "scara_sym.bench", fake)
    monkeypatch.setattr(scara_sym, "bench", fake, raising=False)
    assert cli.main(["bench", "--quick", "-n", "5", "--help"]) == 0
    assert seen["argv"] == ["--quick", "-n", "5", "--help"]


def test_bench_missing_module(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "scara_sym.bench", None)
    monkeypatch.delattr(scara_sym, "bench", raising=False)
    code = cli.main(["bench"])
    _assert_error_line(code, capsys.readouterr().err, "scara_sym.bench is missing")


def test_usage(capsys):
    assert cli.main(["--help"]) == 0
    assert "derive" in capsys.readouterr().out
    assert cli.main([]) == 2
    assert cli.main(["frobnicate"]) == 2
    assert "invalid choice" in capsys.readouterr().err
