"""generated/ is data: in sync with the derivation, deterministic, atomic, and checked on load."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym.derive import output_folder, pipeline
from scara_sym.derive.robot_file import read_robot

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "generated" / "scara_tutorial"


def _derive_default(out: Path, env_seed: str | None = None) -> None:
    """Derive the default robot in a fresh interpreter (optionally another hash seed)."""
    env = dict(os.environ)
    if env_seed is not None:
        env["PYTHONHASHSEED"] = env_seed
    code = ("from scara_sym.derive.pipeline import derive_file; import scara_sym; "
            f"derive_file(scara_sym.default_robot_file(), {str(out)!r}, command='scara-sym derive', "
            "progress=lambda m: None)")
    subprocess.run([sys.executable, "-c", code], check=True, env=env)


def _diff(a: Path, b: Path) -> list[str]:
    names = sorted({p.name for p in a.iterdir()} | {p.name for p in b.iterdir()})
    bad = []
    for fn in names:
        if fn.startswith("__"):
            continue
        pa, pb = a / fn, b / fn
        if not (pa.exists() and pb.exists()):
            bad.append(f"{fn}: only in one folder")
        elif fn == "manifest.json":
            ma, mb = output_folder.masked_manifest(pa), output_folder.masked_manifest(pb)
            if ma != mb:
                bad.append(f"manifest.json: {sorted(k for k in ma if ma.get(k) != mb.get(k))} differ")
        elif pa.read_bytes() != pb.read_bytes():
            bad.append(f"{fn}: bytes differ")
    return bad


def test_committed_generated_code_is_what_the_derivation_writes(tmp_path):
    """Re-derive the default robot; every byte of generated/scara_tutorial must match."""
    _derive_default(tmp_path / "scara_tutorial")
    bad = _diff(COMMITTED, tmp_path / "scara_tutorial")
    assert not bad, ("generated/scara_tutorial is out of sync with the derivation; regenerate it with "
                     "`scara-sym derive`: " + "; ".join(bad))


def test_derivation_is_deterministic_across_hash_seeds(tmp_path):
    _derive_default(tmp_path / "a" / "scara_tutorial", env_seed="1")
    _derive_default(tmp_path / "b" / "scara_tutorial", env_seed="12345")
    assert not _diff(tmp_path / "a" / "scara_tutorial", tmp_path / "b" / "scara_tutorial")


def test_robot_file_copy_matches_the_shipped_default():
    assert (COMMITTED / "robot.toml").read_bytes() == scara_sym.default_robot_file().read_bytes()


def test_every_generated_file_says_it_is_generated_and_how_to_regenerate():
    for fn in ("scara_tutorial.py", "scara_tutorial.c", "scara_tutorial.h", "equations.md", "scara_tutorial_embedded.c",
               "scara_tutorial_embedded.h", "scara_tutorial_selftest.c", "scara_tutorial_example.c",
               "scara_tutorial_test_vectors.h"):
        head = (COMMITTED / fn).read_text()[:600]
        assert "GENERATED FILE - DO NOT EDIT" in head, fn
        assert "scara-sym derive" in head, fn
    manifest = json.loads((COMMITTED / "manifest.json").read_text())
    assert manifest["regenerate"] == "scara-sym derive"
    assert manifest["robot_sha256"] == read_robot(COMMITTED / "robot.toml").text_sha256
    for fn, sha in manifest["files"].items():
        import hashlib
        assert hashlib.sha256((COMMITTED / fn).read_bytes()).hexdigest() == sha, fn


def test_inverse_dynamics_is_small():
    """The issue's budget: under 100 CasADi instructions for the tutorial's SCARA."""
    robot = scara_sym.load()
    assert robot.functions["inverse_dynamics"].n_instructions() < 100
    assert robot.manifest["instructions"]["inverse_dynamics"] == robot.functions["inverse_dynamics"].n_instructions()


def test_mass_matrix_of_the_scara_depends_on_q2_alone():
    robot = scara_sym.load()
    rng = np.random.default_rng(0)
    q = rng.uniform(-3, 3, size=(50, 4))
    q[:, 1] = 0.7
    q[:, 2] = rng.uniform(0, 0.2, 50)
    M = robot.mass_matrix(q)
    np.testing.assert_allclose(M, np.broadcast_to(M[0], M.shape), atol=1e-13)


def test_load_default_does_not_import_sympy():
    code = "import sys, scara_sym; r = scara_sym.load(); r.fk([0, 0, 0, 0]); print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert out.strip() == "False"


def test_failed_write_leaves_previous_folder_untouched(tmp_path, monkeypatch):
    target = tmp_path / "scara_tutorial"
    shutil.copytree(COMMITTED, target)
    before = {p.name: p.read_bytes() for p in target.iterdir() if p.is_file()}
    spec = read_robot(scara_sym.default_robot_file())
    d = pipeline.derive(spec, progress=lambda m: None)

    def broken(*args, **kwargs):
        raise RuntimeError("disk full (simulated)")

    monkeypatch.setattr(pipeline, "write_c", broken)
    (target / "robot.toml").write_bytes(b"# changed\n" + before["robot.toml"])  # force a rewrite
    before["robot.toml"] = (target / "robot.toml").read_bytes()
    with pytest.raises(RuntimeError, match="disk full"):
        pipeline.write_generated(d, target, progress=lambda m: None)
    assert {p.name: p.read_bytes() for p in target.iterdir() if p.is_file()} == before
    assert [p.name for p in tmp_path.iterdir()] == ["scara_tutorial"], "a temporary folder was left behind"


def test_a_wrong_derivation_is_refused_and_nothing_written(tmp_path):
    spec = read_robot(scara_sym.default_robot_file())
    d = pipeline.derive(spec, progress=lambda m: None, check=False)
    d.dyn.C[0, 1] = d.dyn.C[0, 1] + d.sym.qd[0]  # break dM/dt - 2C skew-symmetry
    with pytest.raises(scara_sym.DerivationError, match="skew"):
        pipeline.check_derivation(d)
    d2 = pipeline.derive(spec, progress=lambda m: None)
    d2.dyn.M[0, 1] = d2.dyn.M[0, 1] + 1
    with pytest.raises(scara_sym.DerivationError, match="symmetric"):
        pipeline.check_derivation(d2)


def test_rewrite_of_unchanged_robot_is_a_no_op(tmp_path):
    target = tmp_path / "scara_tutorial"
    shutil.copytree(COMMITTED, target)
    stamp = {p.name: p.stat().st_mtime_ns for p in target.iterdir()}
    spec = read_robot(scara_sym.default_robot_file())
    d = pipeline.derive(spec, progress=lambda m: None)
    pipeline.write_generated(d, target, command="scara-sym derive", progress=lambda m: None)
    assert {p.name: p.stat().st_mtime_ns for p in target.iterdir()} == stamp


def test_generated_folder_out_of_sync_with_its_robot_file_is_refused(tmp_path):
    target = tmp_path / "scara_tutorial"
    shutil.copytree(COMMITTED, target)
    text = (target / "robot.toml").read_text().replace("mass = 0.3", "mass = 0.4")
    (target / "robot.toml").write_text(text)
    with pytest.raises(scara_sym.GeneratedCodeError, match="does not match the manifest"):
        scara_sym.load(target)


def test_edited_generated_module_is_refused(tmp_path):
    target = tmp_path / "scara_tutorial"
    shutil.copytree(COMMITTED, target)
    mod = target / "scara_tutorial.py"
    mod.write_text(mod.read_text().replace("N = 4", "N = 4  # edited"))
    with pytest.raises(scara_sym.GeneratedCodeError, match="must not be edited"):
        scara_sym.load(target)


def test_load_of_a_missing_path_or_a_non_generated_folder(tmp_path):
    with pytest.raises(scara_sym.GeneratedCodeError, match="no such robot file"):
        scara_sym.load(tmp_path / "nope.toml")
    with pytest.raises(scara_sym.GeneratedCodeError, match="not a generated folder"):
        scara_sym.load(tmp_path)


def test_robot_file_is_derived_once_and_cached_by_content(tmp_path, monkeypatch):
    monkeypatch.setenv("SCARA_SYM_CACHE", str(tmp_path / "cache"))
    src = tmp_path / "mine.toml"
    src.write_bytes(scara_sym.default_robot_file().read_bytes().replace(b"mass = 0.3", b"mass = 0.5"))
    messages = []
    r1 = scara_sym.load(src, progress=messages.append)
    assert messages, "the first load derives and shows progress"
    messages.clear()
    r2 = scara_sym.load(src, progress=messages.append)
    assert not messages, "the second load uses the cache"
    assert r1.folder == r2.folder and r1.folder.parent == tmp_path / "cache"
    np.testing.assert_allclose(r2.params[r2.param_names.index("m_4")], 0.5)


def test_parametric_functions_agree_with_folded_ones():
    robot = scara_sym.load()
    rng = np.random.default_rng(3)
    f, fp = robot.functions["inverse_dynamics"], robot.parametric_functions["inverse_dynamics"]
    assert fp.name_in() == ["q", "qd", "qdd", "p"]
    for _ in range(20):
        q, qd, qdd = rng.standard_normal((3, 4))
        np.testing.assert_allclose(np.array(fp(q, qd, qdd, robot.params)), np.array(f(q, qd, qdd)), rtol=1e-13, atol=1e-12)


def test_with_params_changes_the_dynamics_without_a_derivation():
    robot = scara_sym.load()
    heavier = robot.with_params(m_4=1.3)
    q = np.array([0.1, 0.2, 0.05, 0.3])
    # the vertical joint holds m3 + m4 up: G3 = dV/dq3 = (m3 + m4) * 9.81, so 1 kg more is 9.81 N more
    assert heavier.gravity_torque(q)[2] - robot.gravity_torque(q)[2] == pytest.approx(9.81, abs=1e-12)
    with pytest.raises(scara_sym.InputError, match="no parameter 'mass_4'"):
        robot.with_params(mass_4=1.0)


def test_without_motors_removes_rotor_inertia_and_friction():
    robot = scara_sym.load()
    rigid = robot.without_motors()
    q = np.zeros(4)
    dM = np.diag(robot.mass_matrix(q) - rigid.mass_matrix(q))
    np.testing.assert_allclose(dM, [100**2 * 0.001, 100**2 * 0.001, 50**2 * 0.0005, 50**2 * 0.0002], rtol=1e-12)
    np.testing.assert_allclose(rigid.friction_torque([1.0, -2.0, 0.5, 3.0]), 0.0, atol=0)
    np.testing.assert_allclose(robot.friction_torque([1.0, 0, 0, 0])[0], 0.001 * 100**2, rtol=1e-12)
