"""Trajectory optimisation (scara_sym.optimize): known answers on a double integrator, the tutorial's
move in minimum time against its limits, re-simulation, via points, keep-out zones, the
pick-and-place cycle, refusals before solving and the explanation of an infeasible problem."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest

import scara_sym
from scara_sym import optimize as opt
from scara_sym.errors import InputError, LimitError, UnreachableError

Q0 = np.zeros(4)
Q1 = np.array([math.pi / 2, -math.pi / 4, 0.1, math.pi / 2])  # the tutorial's example 4

# a single horizontal prismatic joint (its axis along world x, gravity orthogonal), no friction,
# no motor inertia: m qdd = tau, |tau| <= U_MAX
MASS, U_MAX = 2.0, 4.0
SLIDER = f"""
name = "slider"
description = "one horizontal prismatic joint: a double integrator m qdd = tau"
convention = "modified"
gravity = [0.0, 0.0, -9.81]
base = [[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]

[[joint]]
name = "x"
type = "prismatic"
alpha = 0.0
a = 0.0
theta = 0.0
qlim = [-1.0, 1.0]
mass = {MASS}
com = [0.0, 0.0, 0.0]
inertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]
motor = {{ Jm = 0.0, G = 1.0, B = 0.0, Tc = [0.0, 0.0], peak_torque = {U_MAX} }}
"""


@pytest.fixture(scope="module")
def tutorial():
    return scara_sym.load()


@pytest.fixture(scope="module")
def slider(tmp_path_factory):
    path = tmp_path_factory.mktemp("slider") / "slider.toml"
    path.write_text(SLIDER)
    robot = scara_sym.load(path, progress=lambda m: None)
    # the premise of the known answers: a pure double integrator
    assert robot.gravity_torque([0.3]) == pytest.approx(0.0, abs=1e-12)
    assert robot.mass_matrix([0.3]) == pytest.approx(MASS)
    assert robot.friction_torque([0.7]) == pytest.approx(0.0, abs=1e-12)
    return robot


@pytest.fixture(scope="module")
def fastest(tutorial):
    """Example 4's move in minimum time under the robot file's motor limits (N = 50)."""
    t0 = time.perf_counter()
    res = opt.optimal_trajectory(tutorial, Q0, Q1, verbose=False)
    res.wall = time.perf_counter() - t0
    return res


# -- the double integrator: known answers ---------------------------------------------------------

@pytest.mark.parametrize("method", opt.METHODS)
def test_minimum_effort_is_the_cubic(slider, method):
    """min int tau^2 dt, rest to rest over T: q = q0 + d (3 s^2 - 2 s^3), tau = m d (6 - 12 s) / T^2."""
    T, d, N = 1.5, 0.5, 50
    res = opt.optimal_trajectory(slider, [-0.25], [0.25], "effort", T=T, N=N, method=method, verbose=False)
    assert res.success and res.duration == pytest.approx(T)
    s = res.t / T
    assert np.abs(res.q[:, 0] - (-0.25 + d * (3 * s ** 2 - 2 * s ** 3))).max() < 1e-4 * d
    if method == "shooting":  # the held torque against the line at the middle of its interval
        sm = (s[:-1] + s[1:]) / 2
        tau, tau_star = res.tau[:-1, 0], MASS * d * (6 - 12 * sm) / T ** 2
    else:
        tau, tau_star = res.tau[:, 0], MASS * d * (6 - 12 * s) / T ** 2
    assert np.abs(tau - tau_star).max() < 0.02 * np.abs(tau_star).max()
    effort = 12 * MASS ** 2 * d ** 2 / T ** 3          # int tau^2 dt of the cubic
    assert res.objective_value * U_MAX ** 2 == pytest.approx(effort, rel=2e-3)  # default weight 1 / U_MAX^2
    assert res.resim.ok and res.resim.max_deviation < 1e-3 * d


def test_minimum_time_is_bang_bang(slider):
    """|tau| <= u: full force to the middle, full braking after; T* = 2 sqrt(m d / u)."""
    d = 0.5
    res = opt.optimal_trajectory(slider, [-0.25], [0.25], N=50, verbose=False)
    T_star = 2 * math.sqrt(MASS * d / U_MAX)
    assert res.success
    assert res.duration == pytest.approx(T_star, rel=1e-6)
    tau = res.tau[:-1, 0]
    assert np.allclose(tau[:25], U_MAX, atol=1e-4 * U_MAX) and np.allclose(tau[25:], -U_MAX, atol=1e-4 * U_MAX)
    assert res.resim.max_deviation < 1e-8
    # the collocation's torque is continuous: it cannot switch at once, so it is slower by O(h)
    col = opt.optimal_trajectory(slider, [-0.25], [0.25], N=50, method="collocation", verbose=False)
    assert T_star < col.duration < T_star * 1.01


def test_minimum_time_with_a_speed_limit_is_bang_coast_bang(slider):
    d, v = 0.5, 0.3
    a = U_MAX / MASS
    res = opt.optimal_trajectory(slider, [-0.25], [0.25], N=60, limits={"speed": v}, verbose=False)
    assert res.success
    assert res.duration == pytest.approx(d / v + v / a, rel=2e-3)
    assert res.peak_speed[0] == pytest.approx(v, rel=1e-6)


def test_minimum_energy_accelerates_coasts_and_brakes(slider):
    """Positive work only: accelerate at full force to v, coast, brake (free); E = m v^2 / 2 with
    v T - v^2 / a = d the slowest cruise that arrives in time."""
    T, d = 1.5, 0.5
    a = U_MAX / MASS
    v = (a * T - math.sqrt(a * a * T * T - 4 * a * d)) / 2
    res = opt.optimal_trajectory(slider, [-0.25], [0.25], "energy", T=T, N=50, verbose=False)
    assert res.success
    assert res.objective_value == pytest.approx(MASS * v * v / 2, rel=1e-2)
    assert res.peak_speed[0] == pytest.approx(v, rel=1e-2)


# -- the tutorial's SCARA ------------------------------------------------------------------------

def test_minimum_time_on_the_tutorial_robot(tutorial, fastest):
    res = fastest
    assert res.success and res.status == "Solve_Succeeded"
    assert res.wall < 5.0
    # a lower bound: joint 1 alone, from rest to rest under its speed limit, needs more than dq / v_max
    assert math.pi / 2 / 3.14 < res.duration < 0.7
    assert res.t.shape == (51,) and res.q.shape == res.tau.shape == (51, 4)
    assert np.allclose(res.q[0], Q0) and np.allclose(res.q[-1], Q1, atol=1e-9)
    assert np.allclose(res.qd[[0, -1]], 0.0, atol=1e-9)
    for v in res.violations.values():
        assert v.ok, v
    # bang-bang: some joint rides its torque limit (within 1 %) over a good part of the motion
    riding = (res.torque_utilisation()[:-1] >= 0.99).mean(axis=0)
    assert riding.max() >= 0.15, riding
    assert res.peak_torque[:2] == pytest.approx([380.0, 380.0], rel=1e-6)
    # ... and joint 1 its speed limit in between
    assert res.peak_speed[0] == pytest.approx(3.14, rel=1e-6)
    assert res.resim.ok and res.resim.max_deviation < 1e-6
    assert res.resim.violations["speed"].amount < 1e-3


def test_the_torques_replayed_by_simulate_reproduce_the_motion(tutorial, fastest):
    """The held torques through the project's own simulator (CVODES, zero-order hold at the knots)."""
    res = fastest
    h = res.t[1] - res.t[0]
    tau = res.tau

    def replay(t, q, qd):
        return tau[min(int(round(t / h)), len(tau) - 2)]

    sim = tutorial.simulate(replay, Q0, np.zeros(4), t_final=res.duration, dt=h, method="cvodes")
    assert np.abs(sim.q - res.q).max() < 1e-6


def test_effort_and_energy_on_the_tutorial_robot(tutorial):
    eff = opt.optimal_trajectory(tutorial, Q0, Q1, "effort", T=1.0, verbose=False)
    en = opt.optimal_trajectory(tutorial, Q0, Q1, "energy", T=1.0, verbose=False)
    for res in (eff, en):
        assert res.success and res.duration == pytest.approx(1.0)
        assert res.resim.ok
        assert all(v.ok for v in res.violations.values())
    assert eff.peak_torque[0] < 380.0 < en.peak_torque[0] + 1e-6  # smooth effort; energy brakes at the limit


def test_via_pose_is_passed(tutorial):
    pose = (0.3, 0.2, 0.5, 0.0)
    res = opt.optimal_trajectory(tutorial, Q0, Q1, via=[opt.Via(0.5, pose=pose)], verbose=False)
    assert res.success
    (v,) = res.via
    assert v["knot"] == 25 and v["time"] == pytest.approx(res.t[25])
    T = tutorial.fk(res.q[25])
    assert T[:3, 3] == pytest.approx(pose[:3], abs=1e-9)
    assert math.atan2(T[1, 0], T[0, 0]) == pytest.approx(0.0, abs=1e-9)
    # joint-vector via points too, as (at, q) pairs
    q_via = np.array([0.5, -0.5, 0.05, 0.5])
    res = opt.optimal_trajectory(tutorial, Q0, Q1, via=[(0.4, q_via)], verbose=False)
    assert res.success and np.allclose(res.q[20], q_via)


@pytest.mark.slow
def test_keep_out_zone_is_avoided(tutorial, fastest):
    zone = opt.KeepOut((0.3, 0.3), 0.08)
    P = tutorial.fk(fastest.q)[:, :3, 3]
    assert zone.depth(P).max() > 0.02  # the free motion would cut through it
    res = opt.optimal_trajectory(tutorial, Q0, Q1, keep_out=[zone], verbose=False)
    assert res.success and res.duration > fastest.duration
    P = tutorial.fk(res.q)[:, :3, 3]
    assert zone.depth(P).max() < 1e-6
    assert res.resim.violations["keep-out"].amount < 1e-3  # between the knots too


def test_pick_and_place_cycle(tutorial):
    cyc = opt.pick_and_place_cycle(tutorial, verbose=False)
    assert cyc.success
    assert 0.5 < cyc.cycle_time < 1.5
    assert cyc.cycle_time == pytest.approx(cyc.leg_times.sum())
    assert cyc.max_deviation < 1e-6
    A, B = np.array(cyc.points["A"]), np.array(cyc.points["B"])
    assert np.linalg.norm(B - A) == pytest.approx(0.305)
    assert A[2] == B[2] == pytest.approx(cyc.place[2])
    z_top = cyc.place[2] + 0.025
    for half, (src, dst) in ((cyc.outbound, (A, B)), (cyc.back, (B, A))):
        P = tutorial.fk(half.q)[:, :3, 3]
        (_, _, _, u0, u1), (_, _, _, a0, a1), (_, _, _, d0, d1) = half.phases
        assert np.abs(P[u0:u1 + 1, :2] - src[:2]).max() < 1e-6      # the vertical legs are vertical
        assert np.abs(P[d0:d1 + 1, :2] - dst[:2]).max() < 1e-6
        assert np.abs(P[a0:a1 + 1, 2] - z_top).max() < 1e-6          # the across leg is level
        assert P[u0, 2] == pytest.approx(src[2]) and P[d1, 2] == pytest.approx(dst[2])
        assert all(v.ok for v in half.violations.values())
    # letting the tool rise while it crosses only helps
    free = opt.pick_and_place_cycle(tutorial, overshoot=math.inf, verbose=False)
    assert free.success and free.cycle_time <= cyc.cycle_time + 1e-9


def test_pick_and_place_refuses_an_unreachable_place(tutorial):
    with pytest.raises(UnreachableError, match="place point B"):
        opt.pick_and_place_cycle(tutorial, place=(0.3, 0.0, 0.45), direction=0.0, verbose=False)


def test_plots(tutorial, fastest, tmp_path):
    assert opt.plot_optimal(fastest, tutorial, tmp_path / "a.png").stat().st_size > 10_000
    col = opt.optimal_trajectory(tutorial, Q0, Q1, N=20, method="collocation", verbose=False)
    assert opt.plot_optimal(col, tutorial, tmp_path / "b.png").is_file()


def test_verbose_shows_ipopt_iterations(slider, capfd):
    opt.optimal_trajectory(slider, [0.0], [0.1], N=10, verbose=True)
    out = capfd.readouterr().out
    assert "iter" in out and "objective" in out and "EXIT" in out
    opt.optimal_trajectory(slider, [0.0], [0.1], N=10, verbose=False)
    assert capfd.readouterr().out == ""


def test_bench_table(capsys):
    from scara_sym import bench_opt

    assert bench_opt.main(["--N", "10", "20", "--method", "shooting"]) == 0
    out = capsys.readouterr().out
    assert "solve [s]" in out and out.count("Solve_Succeeded") == 2


# -- refusals and failures ------------------------------------------------------------------------

@pytest.fixture
def no_solve(monkeypatch):
    """Fail the test if the NLP is ever built: the refusal must come before solving."""
    def boom(*a, **k):
        raise AssertionError("the solver was called")

    monkeypatch.setattr(opt.transcription, "transcribe", boom)


def test_unreachable_via_pose_is_refused_before_solving(tutorial, no_solve):
    with pytest.raises(UnreachableError, match=r"via point 1 \(at 0.5 of the duration\).*height z = 300.0 mm"):
        opt.optimal_trajectory(tutorial, Q0, Q1, via=[opt.Via(0.5, pose=(0.3, 0.2, 0.3, 0.0))], verbose=False)
    with pytest.raises(UnreachableError, match="radius"):
        opt.optimal_trajectory(tutorial, Q0, Q1, via=[{"at": 0.3, "pose": (0.6, 0.2, 0.5, 0.0)}], verbose=False)


def test_torque_limit_below_gravity_is_refused(tutorial, no_solve):
    with pytest.raises(LimitError, match=r"joint 3 \(q3\) needs 10.79 N to hold the start.*limit 5 N"):
        opt.optimal_trajectory(tutorial, Q0, Q1, limits={"torque": [380, 380, 5, 48]}, verbose=False)


def test_other_refusals(tutorial, slider, no_solve):
    with pytest.raises(LimitError, match=r"joint 3 \(q3\) at 0.3 m, outside its limits"):
        opt.optimal_trajectory(tutorial, Q0, [0, 0, 0.3, 0], verbose=False)
    with pytest.raises(LimitError, match="via point 1"):
        opt.optimal_trajectory(tutorial, Q0, Q1, via=[(0.5, [0, 0, -0.1, 0])], verbose=False)
    with pytest.raises(UnreachableError, match="inside keep-out zone 1"):
        opt.optimal_trajectory(tutorial, Q0, Q1, keep_out=[(0.45, 0.0, 0.05)], verbose=False)
    with pytest.raises(LimitError, match="neither a torque nor a speed limit"):
        opt.optimal_trajectory(slider, [0.0], [0.5], limits={"torque": math.inf}, verbose=False)
    with pytest.raises(InputError, match="needs the duration T"):
        opt.optimal_trajectory(tutorial, Q0, Q1, "effort", verbose=False)
    with pytest.raises(InputError, match="objective must be one of"):
        opt.optimal_trajectory(tutorial, Q0, Q1, "fast", verbose=False)
    with pytest.raises(InputError, match="N"):
        opt.optimal_trajectory(tutorial, Q0, Q1, N=1, verbose=False)
    with pytest.raises(InputError, match="4 entries"):
        opt.optimal_trajectory(tutorial, Q0, [0, 0, 0], verbose=False)


def test_zero_length_move(tutorial, slider):
    res = opt.optimal_trajectory(tutorial, Q0, Q0, verbose=False)
    assert res.success and res.duration == 0.0 and res.iterations == 0
    assert res.tau[0] == pytest.approx(tutorial.gravity_torque(Q0))  # it holds the start
    eff = opt.optimal_trajectory(slider, [0.2], [0.2], "effort", T=0.5, verbose=False)
    assert eff.success and np.abs(eff.q - 0.2).max() < 1e-6 and np.abs(eff.tau).max() < 1e-6


def test_infeasible_duration_is_explained(slider):
    """T shorter than the minimum time (1 s): the error names the torque limit and the excess needed."""
    with pytest.raises(opt.TrajectoryOptimizationError) as info:
        opt.optimal_trajectory(slider, [-0.25], [0.25], "effort", T=0.5, N=20, verbose=False)
    err = info.value
    assert isinstance(err, LimitError)
    msg = str(err)
    assert "torque limit of joint 1 (x)" in msg and "objective='time'" in msg
    assert err.diagnosis[0].limit_name == "torque limit"
    # a rest-to-rest move of d in T needs at least 4 m d / T^2 = 16 N: 4 times the limit
    assert err.diagnosis[0].value == pytest.approx(4 * MASS * 0.5 / 0.5 ** 2, rel=0.05)
    assert err.result is not None and not err.result.success
    # or returned, when asked
    res = opt.optimal_trajectory(slider, [-0.25], [0.25], "effort", T=0.5, N=20, verbose=False,
                                 raise_on_failure=False)
    assert not res.success


@pytest.mark.slow
def test_coulomb_friction_robot(robots):
    """The PRRR test robot (standard D-H, Coulomb friction on three joints, no motor limits in its
    file): limits given; the smooth friction and the RK4 substeps keep the replay faithful."""
    robot = robots["prrr_standard"]
    limits = {"torque": [200, 60, 30, 10], "speed": [0.5, 3, 4, 6]}
    q0, q1 = [0.05, 0.2, 0.3, 0.0], [0.2, 1.5, -1.0, 1.0]
    with pytest.raises(LimitError, match="neither a torque nor a speed limit"):
        opt.optimal_trajectory(robot, q0, q1, verbose=False)
    res = opt.optimal_trajectory(robot, q0, q1, limits=limits, verbose=False)
    assert res.success and res.coulomb_eps is not None and np.all(res.coulomb_eps > 0)
    assert all(v.ok for v in res.violations.values())
    assert res.resim.ok and res.resim.max_deviation < 1e-4
    assert (res.torque_utilisation()[:-1] >= 0.99).mean(axis=0).max() > 0.15


def test_a_new_objective_is_one_registry_entry(tutorial, monkeypatch):
    """The objectives are a registry: an entry (its cost over the transcription's Terms, its value)
    is all a new one takes; here int sum qd^2 dt over a fixed duration."""
    import casadi as ca

    from scara_sym.optimize.objectives import REGISTRY, Objective

    def cost(c):
        return ca.mtimes(ca.sum1(c.qd[:, :c.K] ** 2), c.H.T)

    monkeypatch.setitem(REGISTRY, "speed", Objective("speed", "minimum squared speed", True, cost,
                                                     lambda duration, value, *_: float(np.array(value).ravel()[0])))
    res = opt.optimal_trajectory(tutorial, Q0, Q1, "speed", T=1.0, N=20, verbose=False)
    assert res.success and res.objective == "speed" and res.objective_value > 0
    assert "minimum squared speed" in res.summary()
    effort = opt.optimal_trajectory(tutorial, Q0, Q1, "effort", T=1.0, N=20, verbose=False)
    h = np.diff(effort.t)[:, None]
    assert res.objective_value <= float((effort.qd[:-1] ** 2 * h).sum()) + 1e-9
