"""Geometry as parameters (issue 16): the non-zero lengths and the joint limits are entries of p.

`robot.with_params(a_2=...)` needs no derivation; the reference is independent of that path: the
variant's robot file (scara_sym.spec_text) derived afresh, whose Functions have the new numbers
folded in as constants. Every quantity of the table (derive/quantities.py), folded and parametric,
agrees at random states; so do the IK (round trip at the new lengths), the workspace bounds and the
base parameters. A length that is zero in the robot file is refused with the reason; a study varies
lengths like masses.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import scara_sym
from scara_sym import InputError, RobotFileError, ScaraSymError
from scara_sym.derive import quantities
from scara_sym.spec_text import robot_toml, toml_string
from scara_sym.workspace import bounds

#: per robot: the lengths changed and a stroke (the prismatic joint's limits) changed with them; the
#: SCARA (modified D-H), the PRRR (standard D-H) and a general-frame double pendulum (origin offsets z_i)
CHANGES = {
    "scara_tutorial": {"a_1": 0.31, "a_2": 0.17, "d_1": 0.27, "d_4": 0.12, "qmin_3": -0.02, "qmax_3": 0.26},
    "prrr_standard": {"a_2": 0.29, "a_3": 0.21, "d_4": 0.11, "qmax_1": 0.35},
    "pendulum2": {"z_1": 1.2, "z_2": -0.35, "qmax_2": 2.0},
}
PENDULUM = Path(__file__).resolve().parent / "robots" / "urdf" / "pendulum2.urdf"


@pytest.fixture(scope="module")
def pairs(robots, tmp_path_factory):
    """name -> (variant by with_params, the variant's robot file derived afresh)."""
    out = {}
    for name, changes in CHANGES.items():
        base = (scara_sym.load(PENDULUM, progress=lambda m: None, backend="interpreted") if name == "pendulum2"
                else robots[name])
        variant = base.with_params(**changes)
        path = tmp_path_factory.mktemp("geometry") / f"{name}.toml"
        path.write_text(robot_toml(variant.spec))
        out[name] = (variant, scara_sym.load(path, progress=lambda m: None, backend="interpreted"))
    return out


@pytest.fixture(params=list(CHANGES))
def pair(request, pairs):
    return pairs[request.param]


def _inputs(robot, rng):
    """One random state for every input name of the table, within the joint limits."""
    lo, hi = robot.qlim.T
    q = rng.uniform(lo, hi)
    T = robot.fk(rng.uniform(lo, hi))
    pose = np.array([T[0, 3], T[1, 3], T[2, 3], math.atan2(T[1, 0], T[0, 0])])
    return {"q": q, "qd": rng.standard_normal(robot.n), "qdd": rng.standard_normal(robot.n),
            "tau": 5 * rng.standard_normal(robot.n), "pose": pose}


def _close(a, b, what):
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    scale = max(1.0, float(np.abs(b).max()))
    assert np.abs(a - b).max() <= 1e-12 * scale, f"{what}: differs by {np.abs(a - b).max():.3g} (scale {scale:.3g})"


def test_the_variant_is_the_re_derived_robot(pair):
    variant, fresh = pair
    assert variant.param_names == fresh.param_names
    _close(variant.params, fresh.params, "p")
    np.testing.assert_array_equal(variant.qlim, fresh.qlim)
    rng = np.random.default_rng(16)
    rows = quantities.rows(closed_form_ik=fresh.has_closed_form_ik)
    assert {r.name for r in rows} == set(fresh.functions) == set(variant.functions)
    p = variant.params
    for _ in range(5):
        state = _inputs(fresh, rng)
        for row in rows:
            args = [state[a.name] for a in row.inputs]
            want = fresh.functions[row.name](*args)
            got = variant.functions[row.name](*args)
            got_p = variant.parametric_functions[row.name](*args, p)
            want, got, got_p = ((w,) if not isinstance(w, (tuple, list)) else w for w in (want, got, got_p))
            for k, (w, g, gp) in enumerate(zip(want, got, got_p)):
                _close(np.array(g), np.array(w), f"{row.name} output {k} (folded)")
                _close(np.array(gp), np.array(w), f"{row.name} output {k} (parametric)")


def test_ik_round_trip_and_workspace_at_the_new_geometry(pair):
    variant, fresh = pair
    if not fresh.has_closed_form_ik:
        assert not variant.has_closed_form_ik
        return
    assert variant.closed_form_ik.g == fresh.closed_form_ik.g
    rng = np.random.default_rng(7)
    lo, hi = variant.qlim.T
    for _ in range(20):
        q = rng.uniform(lo, hi)
        T = variant.fk(q)
        back = variant.ik(T, q_ref=q)
        np.testing.assert_allclose(variant.fk(back), T, atol=1e-10)
    b, c = bounds(variant), bounds(fresh)
    for f in ("r_min", "r_max", "z_min", "z_max", "center"):
        assert getattr(b, f) == pytest.approx(getattr(c, f), abs=1e-12), f


def test_the_stroke_reaches_ik_and_workspace(robots):
    base = robots["scara_tutorial"]
    longer = base.with_params(qmin_3=-0.05, qmax_3=0.3)
    z0 = base.closed_form_ik.g["z0"]
    assert bounds(longer).z_max == pytest.approx(z0 + 0.3) and bounds(longer).z_min == pytest.approx(z0 - 0.05)
    T = longer.fk([0.3, 0.2, 0.28, 0.0])  # beyond the robot file's stroke [0, 0.2] m
    assert longer.reachable(T[:3, 3][None])[0] and not base.reachable(T[:3, 3][None])[0]
    assert longer.ik(T)[2] == pytest.approx(0.28)
    with pytest.raises(ScaraSymError):
        base.ik(T)


def test_base_parameters_follow_the_lengths(pairs):
    variant, fresh = pairs["scara_tutorial"]  # exact regrouping: a function of the lengths and gravity
    bv, bf = variant.base_parameters, fresh.base_parameters
    assert bv.names == bf.names and bv.geometry == bf.geometry
    _close(bv.matrix, bf.matrix, "base parameter matrix")
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.standard_normal((3, 4))
    _close(variant.base_regressor(q, qd, qdd) @ (bv.matrix @ variant.standard_parameters()),
           fresh.inverse_dynamics(q, qd, qdd), "Y_b pi_b")
    variant, _ = pairs["prrr_standard"]  # float coefficients: valid at the robot file's geometry only
    with pytest.raises(ScaraSymError, match=r"found in floating point .* a_2 = 0.29"):
        variant.base_parameters  # noqa: B018


def test_refusals_name_the_parameter(robots):
    base = robots["scara_tutorial"]
    with pytest.raises(InputError, match=r"a_3 \(joint 4's a\) is zero in the robot file, so it is structure.*"
                                         r"non-zero value in the robot file and derive"):
        base.with_params(a_3=0.1)
    with pytest.raises(InputError, match=r"d_3 is joint 3's variable.*qmin_3 / qmax_3"):
        base.with_params(d_3=0.1)
    with pytest.raises(RobotFileError, match=r"a_2 = -0.2 must be non-zero with the robot file's sign \(0.2\)"):
        base.with_params(a_2=-0.2)
    with pytest.raises(RobotFileError, match=r"a_1 = 2000 must be at most 1e3 m"):
        base.with_params(a_1=2000.0)
    with pytest.raises(RobotFileError, match=r"qmin_3 = 0.3 must be below qmax_3 = 0.2 .* by 0.1 m"):
        base.with_params(qmin_3=0.3)
    with pytest.raises(RobotFileError, match=r"qmax_3 = 5000 must be at most 1e3 m"):
        base.with_params(qmax_3=5000.0)


def _toml(v) -> str:
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(map(_toml, v)) + "]"
    return repr(v)


def table(header: str, **fields) -> str:
    """One table of a study file: its header ("[study]", "[[task]]", ...) and its fields."""
    return "\n" + header + "\n" + "".join(f"{k} = {_toml(v)}\n" for k, v in fields.items())


#: a study of the SCARA's upper-arm length (the tests add variables and tasks)
ARMS = (table("[study]", name="arms", robot="scara_tutorial", chunk=2)
        + table("[[variable]]", name="a_1", values=[0.22, 0.28]))


def test_a_study_varies_the_lengths(tmp_path):
    from scara_sym.study import parse_study, run
    from scara_sym.study.evaluate import design_spec

    text = (ARMS + table("[[variable]]", name="a_2", values=[0.18, 0.24])
            + table("[[task]]", name="move", type="trajectory", joints=[[0.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.1, 0.5]],
                    duration=1.0, samples=11))
    study = parse_study(text, source=str(tmp_path / "arms.toml"))
    res = run(study, tmp_path / "out", progress=False)
    assert res.complete and len(res) == 4
    base = scara_sym.load(backend="interpreted")
    t = np.linspace(0.0, 1.0, 11)
    from scara_sym.trajectory import quintic

    q, qd, qdd = quintic([0.0, 0.0, 0.0, 0.0], [1.0, -0.5, 0.1, 0.5], t)
    seen = set()
    for i, row in enumerate(res.rows):
        spec, _ = design_spec(study, i)
        a1, a2 = spec.joints[1].a, spec.joints[2].a
        assert (a1, a2) == (row["a_1"], row["a_2"])
        seen.add((a1, a2))
        tau = base.with_params(a_1=a1, a_2=a2).inverse_dynamics(q, qd, qdd)
        assert row["move.torque_util_q1"] == pytest.approx(
            np.abs(tau[:, 0]).max() / abs(spec.joints[0].motor.G) / spec.joints[0].motor.peak_torque, rel=1e-9)
    assert seen == {(0.22, 0.18), (0.22, 0.24), (0.28, 0.18), (0.28, 0.24)}


def test_the_generated_c_takes_the_geometry_in_p(robots, tmp_path):
    """The committed parametric C (generated/<robot>/<robot>.c), compiled and loaded by CasADi: its
    Functions take the whole p, lengths included, and follow them (the embedded C keeps them folded)."""
    import subprocess

    import casadi as ca

    from conftest import have_compiler
    from scara_sym import compiled

    if not have_compiler():
        pytest.skip("no C compiler")
    base = robots["scara_tutorial"]
    lib = tmp_path / "scara.so"
    src = base.folder / f"{base.name}.c"
    subprocess.run([*compiled.find_compiler().command, "-O0", "-shared", "-fPIC", "-o", str(lib), str(src)], check=True)
    variant = base.with_params(a_1=0.3, a_2=0.15, d_4=0.05)
    rng = np.random.default_rng(11)
    for name in ("fk", "mass_matrix", "inverse_dynamics"):
        f = ca.external(f"{name}_p", str(lib))
        assert f.sparsity_in(f.n_in() - 1).shape == (len(base.param_names), 1)
        state = _inputs(variant, rng)
        args = [state[a.name] for a in quantities.quantity(name).inputs]
        _close(np.array(f(*args, variant.params)), np.array(variant.functions[name](*args)), f"C {name}_p")


def test_a_studys_work_area_and_cartesian_path_follow_the_lengths(tmp_path):
    """Varying a_1 (0.22, 0.28 m; a_2 = 0.2 m, q1 and q2 unlimited): the annulus's coverage is the share
    of its grid within the reach a_1 + a_2, counted here, and the Cartesian line to r = 0.46 m is
    followed by the longer arm (its torques those of the line on with_params(a_1=0.28)) and refused,
    as the design's reason, by the shorter one."""
    from scara_sym.cartesian import cartesian_line
    from scara_sym.study import parse_study, run

    text = (ARMS + table("[[task]]", name="area", type="workspace", shape="annulus", r=[0.1, 0.46], phi=[-1.0, 1.0],
                         z=0.45, spacing=0.05, required=0.5)
            + table("[[task]]", name="line", type="trajectory", duration=1.0, samples=21,
                    cartesian=[[0.30, 0.0, 0.45, 0.0], [0.46, 0.0, 0.45, 0.0]]))
    study = parse_study(text, source=str(tmp_path / "arms.toml"))
    res = run(study, tmp_path / "out", progress=False)
    assert res.complete and len(res) == 2
    rows = {row["a_1"]: row for row in res.rows}
    # the grid of docs/study.md: radii every `spacing` from 0.1 to 0.46, points every `spacing` of arc
    radii = np.linspace(0.1, 0.46, 8)
    counts = np.array([math.ceil(r * 2.0 / 0.05) + 1 for r in radii])
    for a1 in (0.22, 0.28):
        expected = counts[radii <= a1 + 0.2 + 1e-12].sum() / counts.sum()
        assert rows[a1]["area.coverage"] == pytest.approx(expected, abs=1e-12), a1
    assert rows[0.22]["area.coverage"] < 1.0 == rows[0.28]["area.coverage"]
    short, long_ = rows[0.22], rows[0.28]
    assert not short["line.feasible"] and "cannot be followed at this geometry" in short["reason"]
    arm = scara_sym.load(backend="interpreted").with_params(a_1=0.28)
    t = np.linspace(0.0, 1.0, 21)
    path = cartesian_line(arm, [0.30, 0.0, 0.45, 0.0], [0.46, 0.0, 0.45, 0.0], t, check_speed=False)
    tau = arm.inverse_dynamics(path.q, path.qd, path.qdd)
    G, peak = abs(arm.spec.joints[1].motor.G), arm.spec.joints[1].motor.peak_torque
    assert long_["line.torque_util_q2"] == pytest.approx(np.abs(tau[:, 1]).max() / G / peak, rel=1e-9)
