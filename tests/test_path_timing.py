"""time_optimal_path: known answers (bang-bang and speed-limited 1-DOF motions in closed form, the
stop at a corner, a path infeasible everywhere), the two solvers against each other, the paths
against finite differences, TOPP-RA (toppra) on the same path, and the integrations."""
from __future__ import annotations

import math

import numpy as np
import pytest

import scara_sym
from scara_sym import optimize
from scara_sym.cartesian import cartesian_line
from scara_sym.errors import InputError, LimitError
from scara_sym.optimize import PathInfeasibleError, time_optimal_path
from scara_sym.trajectory import via_points

INF = math.inf
Q_PATH = np.array([[0.0, 0.0, 0.05, 0.0], [0.5, -0.3, 0.1, 0.4], [1.0, -0.6, 0.12, 0.9], [1.4, -0.9, 0.15, 1.2]])


@pytest.fixture(scope="module")
def robot():
    return scara_sym.load()


@pytest.fixture(scope="module")
def rigid(robot):
    """The tutorial's SCARA without viscous friction (rotor inertia kept): toppra's model."""
    return robot.with_params(B_1=0.0, B_2=0.0, B_3=0.0, B_4=0.0, label="no viscous friction")


def _joint1_line(L=1.0, q2=0.5):
    return np.array([[0.0, q2, 0.1, 0.0], [L, q2, 0.1, 0.0]])


def test_torque_limit_alone_gives_the_bang_bang_duration(rigid):
    # joint 1 alone, q2 fixed: M11 constant, no gravity, no Coriolis on joint 1: T = 2 sqrt(L M11 / tau)
    L, tau = 1.0, 50.0
    M11 = rigid.mass_matrix(_joint1_line(L)[0])[0, 0]
    res = time_optimal_path(rigid, _joint1_line(L), {"torque": [tau, INF, INF, INF], "speed": INF}, grid=101)
    assert res.method == "reachability"
    assert res.duration == pytest.approx(2 * math.sqrt(L * M11 / tau), rel=1e-10)
    assert np.abs(res.tau[:, 0]).max() == pytest.approx(tau, rel=1e-9)
    assert res.active[10] == "torque of joint 1 (q1)"
    assert res.resim.ok and res.violations["torque"].ok


def test_speed_limit_alone_and_with_a_torque_limit(rigid):
    L, v, N = 1.0, 2.0, 100
    lim = {"torque": INF, "speed": [v, INF, INF, INF]}
    res = time_optimal_path(rigid, _joint1_line(L), lim, grid=N + 1, check=False)
    # at rest at both ends, infinite acceleration: one interval up to v, one down; 2 ds / v each
    assert res.duration == pytest.approx(L / v * (1 + 2 / N), rel=1e-12)
    assert np.allclose(res.qd[1:-1, 0], v, rtol=1e-12)
    moving = time_optimal_path(rigid, _joint1_line(L), lim, grid=N + 1, sd_start=v / L, sd_end=v / L, check=False)
    assert moving.duration == pytest.approx(L / v, rel=1e-12)
    # speed and torque: the trapezoid, T = L / v + v M11 / tau, to the grid's accuracy
    tau = 50.0
    M11 = rigid.mass_matrix(_joint1_line(L)[0])[0, 0]
    both = time_optimal_path(rigid, _joint1_line(L), {"torque": [tau, INF, INF, INF], "speed": [v, INF, INF, INF]},
                             grid=2001, check=False)
    assert both.duration == pytest.approx(L / v + v * M11 / tau, rel=1e-4)


def test_gravity_makes_the_vertical_bang_bang_asymmetric(rigid):
    # joint 3 (vertical stroke) up by 0.1 m: up at (F - G) / M33, braking at (F + G) / M33
    F, Lz = 20.0, 0.1
    q0 = np.array([0.0, 0.5, 0.05, 0.0])
    Q = np.array([q0, q0 + [0, 0, Lz, 0]])
    M33 = rigid.mass_matrix(q0)[2, 2]
    G3 = rigid.gravity_torque(q0)[2]
    a1, a2 = (F - G3) / M33, (F + G3) / M33
    s1 = Lz * a2 / (a1 + a2)
    T = math.sqrt(2 * s1 / a1) + math.sqrt(2 * (Lz - s1) / a2)
    res = time_optimal_path(rigid, Q, {"torque": [INF, INF, F, INF], "speed": INF}, grid=2001, check=False)
    assert res.duration == pytest.approx(T, rel=1e-4)


def test_the_tool_stops_at_a_corner_and_the_legs_add_up(rigid):
    a, b, c = (0.30, -0.10, 0.45, 0.0), (0.30, 0.10, 0.45, 0.0), (0.20, 0.10, 0.45, 0.0)
    res = time_optimal_path(rigid, np.array([a, b, c]), cartesian=True, grid=301, check=False)
    k = int(np.argmin(np.abs(res.s - res.path.breaks[0])))
    assert res.path.breaks and res.sd[k] == 0.0 and np.all(res.sd[1:-1][np.arange(1, len(res.s) - 1) != k] > 0)
    assert np.abs(res.qd[k]).max() == 0.0
    # the same two legs timed one by one, each from rest to rest, on grids of the same spacing
    n1 = k + 1
    first = time_optimal_path(rigid, np.array([a, b]), cartesian=True, grid=n1, check=False)
    second = time_optimal_path(rigid, np.array([b, c]), cartesian=True, grid=len(res.s) - k, check=False)
    assert res.duration == pytest.approx(first.duration + second.duration, rel=1e-9)


def test_a_path_infeasible_everywhere_names_the_joint_and_the_point(rigid):
    # joint 3 holds links 3 and 4 (10.79 N) at every point; its limit here is 5 N
    with pytest.raises(PathInfeasibleError) as e:
        time_optimal_path(rigid, _joint1_line(), {"torque": [INF, INF, 5.0, INF]})
    msg = str(e.value)
    assert "joint 3 (q3) needs 10.79 N" in msg and "path point 0 (s = 0" in msg and "the whole path" in msg
    assert "by 5.791 N" in msg and e.value.joint == 2 and e.value.index == 0
    assert isinstance(e.value, LimitError)


def test_reachability_and_the_nlp_agree(rigid):
    fast = time_optimal_path(rigid, Q_PATH, grid=101, check=False)
    slow = time_optimal_path(rigid, Q_PATH, grid=101, method="nlp", check=False)
    assert fast.method == "reachability" and slow.method == "nlp" and slow.success
    assert slow.duration == pytest.approx(fast.duration, rel=1e-6)


def test_viscous_friction_jerk_and_tool_limits(robot, rigid):
    base = time_optimal_path(rigid, Q_PATH, grid=101, check=False)
    visc = time_optimal_path(robot, Q_PATH, grid=101)
    assert visc.method == "nlp" and visc.success and visc.duration >= base.duration - 1e-9
    assert visc.violations["torque"].amount < 1e-3 * 380 and visc.resim.ok
    with pytest.raises(InputError, match="viscous friction"):
        time_optimal_path(robot, Q_PATH, method="reachability")
    jerk = time_optimal_path(rigid, Q_PATH, {"jerk": 200.0}, grid=101, check=False)
    assert jerk.duration > base.duration
    qdd = jerk.qdd[:-1]
    rate = np.abs(np.diff(qdd, axis=0)) / np.diff(jerk.t)[:-1, None]
    assert rate.max() <= 200.0 * (1 + 1e-6)
    tool = time_optimal_path(rigid, Q_PATH, {"tool_speed": 0.5, "tool_acceleration": 5.0}, grid=101, check=False)
    v = np.linalg.norm(np.einsum("kij,kj->ki", rigid.jacobian(tool.q)[:, :3, :], tool.qd), axis=1)
    assert v.max() <= 0.5 * (1 + 1e-9) and tool.duration > base.duration
    assert any("tool" in a for a in tool.active)


def test_paths_match_their_finite_differences(rigid):
    line = optimize.corner_path(rigid, [(0.3, 0.1, 0.4, 0.0), (-0.2, 0.3, 0.5, math.pi / 2)])
    arc = optimize.blended_polyline(rigid, [(0.3, -0.15, 0.45), (0.3, -0.15, 0.475), (0.3, 0.15, 0.475)], 0.0, 0.01)
    for path in (line, arc, optimize.JointSpline(Q_PATH)):
        s = np.linspace(0.02, 0.98, 97)
        h = 1e-6
        q, dq, ddq = path.evaluate(s)
        qp, dqp, _ = path.evaluate(s + h)
        qm, dqm, _ = path.evaluate(s - h)
        assert np.allclose((qp - qm) / (2 * h), dq, atol=1e-6 * (1 + np.abs(dq).max()))
        assert np.allclose((dqp - dqm) / (2 * h), ddq, atol=1e-4 * (1 + np.abs(ddq).max()))
    P = rigid.fk(line.evaluate(np.linspace(0, 1, 11))[0])[:, :3, 3]
    assert np.allclose(P, np.linspace([0.3, 0.1, 0.4], [-0.2, 0.3, 0.5], 11), atol=1e-12)


def test_callable_paths_and_bad_input(rigid):
    sp = optimize.JointSpline(Q_PATH)
    own = optimize.CallablePath(lambda s: sp.evaluate(s)[0], lambda s: sp.evaluate(s)[1], lambda s: sp.evaluate(s)[2],
                                (0.0, 1.0))
    a = time_optimal_path(rigid, own, grid=51, check=False)
    b = time_optimal_path(rigid, Q_PATH, grid=51, check=False)
    assert a.duration == pytest.approx(b.duration, rel=1e-14)
    with pytest.raises(InputError, match="method"):
        time_optimal_path(rigid, Q_PATH, method="bogus")
    with pytest.raises(InputError, match="unknown limits"):
        time_optimal_path(rigid, Q_PATH, {"sped": 1.0})
    with pytest.raises(LimitError, match="joint 3 \\(q3\\) reaches"):
        time_optimal_path(rigid, Q_PATH + [0, 0, 0.1, 0])
    with pytest.raises(InputError, match="no limit bounds the speed"):
        time_optimal_path(rigid, Q_PATH, {"speed": INF, "torque": INF})


def test_against_toppra_on_the_same_path(rigid):
    toppra = pytest.importorskip("toppra")
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    sp = toppra.SplineInterpolator(np.linspace(0, 1, len(Q_PATH)), Q_PATH)
    path = optimize.CallablePath(lambda s: sp(s, 0), lambda s: sp(s, 1), lambda s: sp(s, 2), sp.path_interval)
    vl = np.array([[-j.motor.joint_speed_limit, j.motor.joint_speed_limit] for j in rigid.spec.joints])
    tl = np.array([[-j.motor.joint_torque_limit, j.motor.joint_torque_limit] for j in rigid.spec.joints])
    schemes = {"interpolation": constraint.DiscretizationType.Interpolation,
               "collocation": constraint.DiscretizationType.Collocation}
    for K, scheme in ((101, "interpolation"), (401, "interpolation"), (101, "collocation")):
        grid = np.linspace(0, 1, K)
        inst = algo.TOPPRA([constraint.JointVelocityConstraint(vl),
                            constraint.JointTorqueConstraint(rigid.inverse_dynamics, tl, np.zeros(4),
                                                             discretization_scheme=schemes[scheme])], sp,
                           gridpoints=grid, solver_wrapper="seidel")
        sd = inst.compute_parameterization(0, 0)[1]
        T_ref = float(np.sum(2 * np.diff(grid) / (sd[1:] + sd[:-1])))
        ours = time_optimal_path(rigid, path, grid=grid, discretization=scheme, check=False)
        assert ours.duration == pytest.approx(T_ref, rel=1e-6), scheme
    # the check of the 101-point answer: torque and speed between the grid points, CVODES replay
    first = time_optimal_path(rigid, path, grid=101)
    assert first.resim.ok and first.violations["torque"].ok and first.violations["speed"].amount < 1e-3


def test_cartesian_line_and_via_points_in_minimum_time(rigid):
    line = cartesian_line(rigid, (0.3, 0.1, 0.4, 0.0), (-0.2, 0.3, 0.5, math.pi / 2), duration="min", t=51)
    assert line.timing.duration == pytest.approx(line.t[-1]) and line.position_error.max() < 1e-12
    slow = cartesian_line(rigid, (0.3, 0.1, 0.4, 0.0), (-0.2, 0.3, 0.5, math.pi / 2), np.linspace(0, 5, 50))
    assert line.t[-1] < slow.t[-1] and np.allclose(line.q[-1], slow.q[-1], atol=1e-12)
    assert np.abs(line.qd).max(axis=0) == pytest.approx(np.abs(line.timing.qd).max(axis=0), rel=0.05)
    vias = [[0, 0, 0, 0], [0.5, -0.3, 0.1, 0.4], [1.0, 0.2, 0.12, 0.9]]
    geo = via_points(vias, 0.01, [1, 1, 0.1, 1], 0.2)
    fast = via_points(vias, 0.01, [1, 1, 0.1, 1], 0.2, duration="min", robot=rigid)
    assert fast.t[-1] < geo.t[-1] and np.allclose(fast.q[-1], geo.q[-1]) and np.allclose(fast.q[0], geo.q[0])
    assert np.all(np.diff(fast.via_times) > 0) and fast.timing.resim.ok
    # the same curve: each retimed sample lies on the original motion's path
    d = np.linalg.norm(fast.q[:, None, :] - geo.q[None, :, :], axis=2).min(axis=1)
    assert d.max() < 0.02
    with pytest.raises(InputError, match="robot"):
        via_points(vias, 0.01, 1.0, 0.2, duration="min")


@pytest.mark.slow
def test_the_cycle_along_a_fixed_path(rigid):
    fixed = optimize.pick_and_place_cycle(rigid, verbose=False, path="fixed")
    assert fixed.path == "fixed" and fixed.success and len(fixed.leg_times) == 6
    assert fixed.cycle_time == pytest.approx(fixed.leg_times.sum(), rel=1e-9)
    assert fixed.max_deviation < 1e-3 and "fixed path" in fixed.summary()
    P = rigid.fk(fixed.outbound.q)[:, :3, 3]
    assert np.allclose(P[0], fixed.points["A"], atol=1e-12) and np.allclose(P[-1], fixed.points["B"], atol=1e-12)


def test_coulomb_friction_takes_the_sign_of_the_path(rigid):
    # 0.02 N m at the motor (x |G| = 2 N m at the link) on joints 1 and 2: exact along the path
    coul = rigid.with_params(Tc_pos_1=0.02, Tc_neg_1=-0.02, Tc_pos_2=0.03, Tc_neg_2=-0.01)
    base = time_optimal_path(rigid, Q_PATH, grid=101, check=False)
    res = time_optimal_path(coul, Q_PATH, grid=101)
    assert res.method == "reachability" and "Coulomb" in res.friction
    assert res.duration > base.duration
    # the torques of the answer, from the robot's own inverse dynamics (exact Coulomb term) inside the intervals
    assert res.violations["torque"].amount < 1e-3 * 380


def test_the_plots(rigid, tmp_path):
    from scara_sym.plots.phase import plot_path_timing, plot_phase

    res = time_optimal_path(rigid, np.array([(0.30, -0.10, 0.45, 0.0), (0.30, 0.10, 0.45, 0.0),
                                             (0.20, 0.10, 0.45, 0.0)]), cartesian=True, grid=51, check=False)
    assert plot_phase(res, tmp_path / "phase.png") is not None and (tmp_path / "phase.png").stat().st_size > 0
    plot_path_timing(res, rigid, tmp_path / "timing.png")
    assert (tmp_path / "timing.png").stat().st_size > 0
    with pytest.raises(InputError, match="TimeOptimalPath"):
        plot_phase(object())


@pytest.mark.slow
def test_bench_topp_runs(capsys):
    pytest.importorskip("toppra")
    from scara_sym.bench import topp

    assert topp.main(["--grid", "30", "60", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "toppra" in out and "ratio" in out and "with the robot file's friction" in out


def test_a_robot_with_coulomb_and_viscous_friction(robots):
    # the PRRR test robot: Coulomb friction on every joint, viscous too; the NLP, checked by the robot's
    # own inverse dynamics (exact Coulomb, its one-sided value at rest) and the CVODES replay
    prrr = robots["prrr_standard"]
    lo, hi = prrr.qlim[:, 0], prrr.qlim[:, 1]
    Q = np.array([lo + f * (hi - lo) for f in (0.3, 0.45, 0.6, 0.7)])
    res = time_optimal_path(prrr, Q, {"torque": [150, 30, 30, 30], "speed": 2.0}, grid=101)
    assert res.method == "nlp" and res.success and "Coulomb" in res.friction and "viscous" in res.friction
    assert res.violations["torque"].ok and res.resim.ok
