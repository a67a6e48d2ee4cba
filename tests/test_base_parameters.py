"""The exact base parameters: their count is the numerical rank of the regressor stacked over random
states (the authority), Y pi = Y_b pi_b for any pi, pi_b = matrix @ pi agrees with the expressions'
text, and the tutorial SCARA's closed forms are the textbook ones (worked out by hand below)."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import scara_sym
from scara_sym.derive import base_parameters, pipeline
from scara_sym.errors import ScaraSymError
from scara_sym.parameters import INERTIAL_PARAMS, STANDARD_PARAMS
from scara_sym.spec import read_robot

from conftest import ROOT, random_states

SMALL = {name: ROOT / "tests" / "robots" / f"{name}.toml" for name in ("one_joint", "planar2r", "planar3r", "rp_arm")}
PUMA = ROOT / "scara_sym" / "robots" / "puma560.toml"
STATES = 300


@pytest.fixture(scope="module")
def loaded(robots):
    """name -> Robot: conftest's three robots and the small ones of tests/robots."""
    out = {name: robots[name] for name in ("scara_tutorial", "prrr_standard", "twisted_arm")}
    out.update({name: scara_sym.load(path, progress=lambda m: None) for name, path in SMALL.items()})
    return out


def _stack(robot, columns=None, count=STATES, seed=0):
    q, qd, qdd = random_states(robot, count, seed=seed)
    Y = robot.regressor(q, qd, qdd).reshape(count * robot.n, -1)
    return Y if columns is None else Y[:, columns]


def _nonzero(A: np.ndarray) -> np.ndarray:
    """The columns that are not round-off: larger than 1e-12 of the largest (a twist of 0.3 rad leaves
    1e-17 where cosines cancel)."""
    size = np.abs(A).max(axis=0)
    return size > 1e-12 * size.max()


def numerical_rank(A: np.ndarray) -> int:
    """Rank of A with every column that is not round-off scaled to unit size, singular values above
    1e-10 of the largest."""
    size = np.abs(A).max(axis=0)
    keep = _nonzero(A)
    A = A[:, keep] / size[keep]
    s = np.linalg.svd(A, compute_uv=False)
    return int(np.sum(s > 1e-10 * s[0])) if s.size else 0


def _columns(n, names):
    k = len(STANDARD_PARAMS)
    return [k * j + STANDARD_PARAMS.index(x) for j in range(n) for x in STANDARD_PARAMS if x in names]


def _check(robot, seed=1):
    bp = robot.base_parameters
    assert len(bp) == numerical_rank(_stack(robot)), robot.name
    q, qd, qdd = random_states(robot, 60, seed=seed)
    Y, Yb = robot.regressor(q, qd, qdd), robot.base_regressor(q, qd, qdd)
    assert Yb.shape == (60, robot.n, len(bp))
    rng = np.random.default_rng(seed)
    for pi in (robot.standard_parameters(), rng.standard_normal(14 * robot.n)):  # any pi, not only a physical one
        a, b = Y @ pi, Yb @ bp.values(pi)
        assert np.abs(a - b).max() <= 1e-11 * max(1.0, np.abs(a).max()), robot.name
    # Y_b is the columns of Y the base parameters are named after
    kept = [bp.standard_names.index(name.removesuffix("R")) for name in bp.names]
    np.testing.assert_allclose(Yb, Y[..., kept], rtol=1e-13, atol=1e-14)  # the same up to the CSE's round-off
    # a standard parameter is identifiable exactly when its column is not zero at every state
    assert list(bp.identifiable) == list(_nonzero(_stack(robot, count=50, seed=seed)))


@pytest.mark.parametrize("name", ["scara_tutorial", "prrr_standard", "twisted_arm", *SMALL])
def test_count_is_the_rank_and_y_pi_is_yb_pib(loaded, name):
    _check(loaded[name])


@pytest.mark.slow
def test_puma560(robots):
    robot = scara_sym.load(PUMA, progress=lambda m: None)  # the session's cache (test_six_axis derives it too)
    _check(robot)
    assert len(robot.base_parameters) == 58  # rank at random states: 36 inertial, 40 with rotors, 52 with Fv, Fc
    Y = _stack(robot)
    for names, count in ((INERTIAL_PARAMS, 36), ((*INERTIAL_PARAMS, "Ia"), 40), ((*INERTIAL_PARAMS, "Ia", "Fv", "Fc"), 52)):
        assert numerical_rank(Y[:, _columns(robot.n, names)]) == count
    assert robot.base_parameters.needs_motion == ()  # no prismatic joint: every Fo is a base parameter


def test_expressions_are_the_matrix(loaded):
    """The text of each expression, parsed by sympy at the geometry, gives the matrix row."""
    for robot in loaded.values():
        bp = robot.base_parameters
        names = {nm: sp.Symbol(nm) for nm in bp.standard_names}
        values = {sp.Symbol(s): v for s, v in bp.geometry}
        values.update({sp.Symbol(g): v for g, v in zip(("gx", "gy", "gz"), robot.spec.gravity)})
        for row, text in zip(bp.matrix, bp.expressions):
            e = sp.sympify(text, locals={**names, **{str(s): s for s in values}}).xreplace(values)
            got = np.array([float(e.diff(names[nm])) for nm in bp.standard_names])
            np.testing.assert_allclose(got, row, rtol=1e-9, atol=1e-12, err_msg=f"{robot.name}: {text}")


def test_tutorial_scara_closed_forms():
    """By hand, for the RRPR SCARA (modified D-H, vertical axes, gravity -z): link frames 1, 2 turn about
    vertical axes a1 apart; the masses m3, m4 ride at the end of the forearm a2 and along the stroke.
    Kinetic energy of a link about a vertical axis at distance r: (Izz + m r^2 + 2 r m x) qd^2 / 2, so
    Izz1 + Ia1 + a1^2 (m2 + m3 + m4) and Izz2 + Izz3 + a2^2 (m3 + m4) + 2 a2 mx3 multiply qdd1; the prismatic
    stroke moves m3 + m4 against gravity: (Ia3 + m3 + m4) qdd3 - gz (m3 + m4) + Fo3 at qd3 != 0."""
    robot = scara_sym.load()
    bp = robot.base_parameters
    assert len(bp) == 22
    S = sp.symbols
    m2, m3, m4, mx2, mx3, my2, my3, Izz1, Izz2, Izz3, Ia1, Ia3, Fo3, a1, a2, gz = S(
        "m2 m3 m4 mx2 mx3 my2 my3 Izz1 Izz2 Izz3 Ia1 Ia3 Fo3 a1 a2 gz")
    expect = {
        "Izz1R": Izz1 + Ia1 + a1 ** 2 * (m2 + m3 + m4),
        "Izz2R": Izz2 + Izz3 + a2 ** 2 * (m3 + m4) + 2 * a2 * mx3,
        "mx2R": mx2 + mx3 + a2 * (m3 + m4),
        "my2R": my2 + my3,
        "Ia3R": Ia3 + m3 + m4,
        "Fo3R": Fo3 - gz * (m3 + m4),
        "Izz4": S("Izz4"), "mx4": S("mx4"), "my4": S("my4"), "Ia2": S("Ia2"), "Ia4": S("Ia4"),
    }
    got = dict(zip(bp.names, bp.expressions))
    for name, e in expect.items():
        assert sp.expand(sp.sympify(got[name]) - e) == 0, (name, got[name])
    for j in range(1, 5):
        assert f"Fv{j}" in got and f"Fc{j}" in got
    assert "a1" in dict(bp.geometry) and not bp.identifiable[STANDARD_PARAMS.index("Ixx")]
    latex = dict(zip(bp.names, bp.latex))
    assert latex["Ia3R"] == "I_{a3} + m_{3} + m_{4}" and base_parameters.base_latex("Izz1R") == "I_{zz1}^{R}"


def test_at_rest_the_coulomb_offset_and_the_stroke_weight_part(loaded):
    """Moving states cannot tell the SCARA's Fo3 from the weight of m3 + m4 on the vertical stroke (the rank
    at random states is 22, not 23): Fo3R = Fo3 - gz (m3 + m4). At qd3 = 0 the offset is off and the weight
    stays, so Y pi - Y_b pi_b is exactly that weight on joint 3, and zero on the other joints."""
    robot = loaded["scara_tutorial"]
    bp = robot.base_parameters
    assert bp.needs_motion == (3,)
    q, qd, qdd = random_states(robot, 20, seed=9)
    qd[:, 2] = 0.0
    pi = robot.standard_parameters()
    diff = robot.regressor(q, qd, qdd) @ pi - robot.base_regressor(q, qd, qdd) @ bp.values(pi)
    weight = -robot.spec.gravity[2] * (robot.spec.joints[2].mass + robot.spec.joints[3].mass)
    np.testing.assert_allclose(diff[:, 2], weight, rtol=1e-12)
    assert np.abs(diff[:, [0, 1, 3]]).max() < 1e-12
    assert loaded["twisted_arm"].base_parameters.needs_motion == ()


@pytest.fixture(scope="module")
def tutorial_derivation():
    spec = read_robot(scara_sym.default_robot_file())
    return pipeline.derive(spec, progress=lambda m: None, check=False)


@pytest.mark.parametrize("names, count", [
    (INERTIAL_PARAMS, 8), ((*INERTIAL_PARAMS, "Ia"), 11), ((*INERTIAL_PARAMS, "Ia", "Fv", "Fc"), 19),
    (STANDARD_PARAMS, 22)])
def test_scara_with_and_without_motors_and_friction(tutorial_derivation, names, count):
    """The exact regrouping of a subset of the columns (rigid body; with rotors; with friction) against the
    rank of the same columns at random states."""
    d = tutorial_derivation
    subset = _columns(d.spec.n, names)
    bs = base_parameters.derive_base_parameters(d.reg, d.spec.gravity, d.sym.consts, subset=subset)
    robot = scara_sym.load()
    assert bs.count == numerical_rank(_stack(robot, subset)) == count
    assert bs.exact


def test_a_variant_with_other_gravity_is_refused(loaded):
    robot = loaded["twisted_arm"]
    robot.with_params(gz=-3.7).base_parameters  # the same pattern, no coefficient depends on gravity: fine
    # exact regrouping: the matrix follows gravity (Fo3R = Fo3 - gz (m3 + m4) at gz = -3.7), tau = Y_b pi_b still
    moon = loaded["scara_tutorial"].with_params(gz=-3.7)
    bp = moon.base_parameters
    row = bp.matrix[bp.names.index("Fo3R")]
    assert row[bp.standard_names.index("m3")] == row[bp.standard_names.index("m4")] == pytest.approx(3.7, abs=1e-15)
    q, qd, qdd = np.random.default_rng(5).standard_normal((3, 4))
    np.testing.assert_allclose(moon.base_regressor(q, qd, qdd) @ (bp.matrix @ moon.standard_parameters()),
                               moon.inverse_dynamics(q, qd, qdd), rtol=1e-12, atol=1e-12)
    tilted = loaded["scara_tutorial"].with_params(gx=1.0)
    with pytest.raises(ScaraSymError, match="re-derive"):
        tilted.base_parameters
    with pytest.raises(ScaraSymError, match="gravity"):
        tilted.base_regressor(np.zeros(4), np.zeros(4), np.zeros(4))


def test_float_route_for_twisted_axes(loaded):
    """The twisted arm's 0.3 rad twist makes float coefficients: the float route, still verified (above)."""
    text = (loaded["twisted_arm"].folder / "twisted_arm.py").read_text()
    assert "'exact': False" in text
    assert "'exact': True" in (ROOT / "generated" / "scara_tutorial" / "scara_tutorial.py").read_text()
