"""Closed-loop simulation (scara_sym/simulate.py): the tutorial's example 7 against an independent
integration with Pinocchio, its joint-limit event, the steady-state error its PD law leaves,
energy conservation in free frictionless motion, the integrators against each other, hard stops,
the Python-callable path, input errors, and the simulation benchmark.
"""
from __future__ import annotations

import importlib.util
import warnings

import casadi as ca
import numpy as np
import pytest

import scara_sym
from scara_sym import control
from scara_sym.errors import InputError, ScaraSymError
from scara_sym.simulate import JointLimitWarning, LimitEvent, SimResult, SimulationError, closed_loop, simulate

from conftest import KD, KP, Q_DES, quiet  # the tutorial's example 7 (SEED.md); fixture pd: its PD law

HAVE_PIN = importlib.util.find_spec("pinocchio") is not None
M34_G = (0.8 + 0.3) * 9.81  # (m3 + m4) g: the weight joint 3 carries


@pytest.fixture(scope="module")
def robot():
    return scara_sym.load()


def _tutorial_loop_numpy(fd, q0, qd0, dt, steps):
    """Example 7 written out as the tutorial does it, in plain numpy around a forward-dynamics call."""
    q, qd = np.array(q0, dtype=float), np.array(qd0, dtype=float)
    Q, QD = [q.copy()], [qd.copy()]
    for _ in range(steps):
        tau = KP @ (Q_DES - q) - KD @ qd
        qdd = fd(q, qd, tau)
        q = q + qd * dt + qdd * dt ** 2 / 2
        qd = qd + qdd * dt
        Q.append(q.copy())
        QD.append(qd.copy())
    return np.array(Q), np.array(QD)


# -------------------------------------------------------------------------------------------------
# the tutorial's example 7

@pytest.mark.skipif(not HAVE_PIN, reason="Pinocchio is the independent reference")
def test_tutorial_example_7_matches_an_independent_pinocchio_integration(robot, pd):
    from pinocchio_ref import PinocchioRef

    ref = PinocchioRef(robot.spec)
    with pytest.warns(JointLimitWarning, match=r"joint 3 \(q3\).*below its lower limit"):
        res = simulate(robot, pd, np.zeros(4), np.zeros(4), t_final=5.0, dt=0.01, method="tutorial")
    Q, QD = _tutorial_loop_numpy(ref.forward_dynamics, np.zeros(4), np.zeros(4), 0.01, 500)
    assert res.t.shape == (501,) and res.q.shape == res.qd.shape == res.qdd.shape == res.tau.shape == (501, 4)
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(5.0, abs=1e-12)
    assert np.array_equal(res.q[0], np.zeros(4)) and np.array_equal(res.qd[0], np.zeros(4))
    q_final, qd_final = res.final_state
    np.testing.assert_allclose(q_final, Q[-1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(qd_final, QD[-1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.q, Q, rtol=0, atol=1e-9)
    # the recorded torque and acceleration are the ones the step used
    np.testing.assert_allclose(res.tau, (Q_DES - res.q) @ KP.T - res.qd @ KD.T, atol=1e-12)
    np.testing.assert_allclose(res.qdd, robot.forward_dynamics(res.q, res.qd, res.tau), atol=1e-12)


def test_tutorial_example_7_reports_q3_below_its_lower_limit(robot, pd):
    with pytest.warns(JointLimitWarning) as caught:
        res = simulate(robot, pd, np.zeros(4), np.zeros(4), 5.0, 0.01, method="tutorial")
    assert len(caught) == 1 and "0.2" in str(caught[0].message)
    assert caught[0].filename == __file__  # the warning points at the caller, not into scara_sym
    assert len(res.events) == 1
    ev = res.events[0]
    assert isinstance(ev, LimitEvent)
    assert (ev.joint, ev.name, ev.side, ev.limit, ev.unit) == (2, "q3", "lower", 0.0, "m")
    below = np.flatnonzero(res.q[:, 2] < 0)
    assert ev.sample == below[0] and ev.time == pytest.approx(res.t[below[0]])
    assert ev.value == pytest.approx(res.q[ev.sample, 2])
    assert ev.excess == pytest.approx(-res.q[:, 2].min()) and ev.excess > 0.2
    assert ev.peak_value == pytest.approx(res.q[:, 2].min()) and ev.peak_sample == int(np.argmin(res.q[:, 2]))
    assert ev.end_sample is None and ev.end_time is None  # never comes back
    assert "joint 3 (q3)" in str(ev) and "lower limit" in str(ev)
    assert "q3" in res.summary()


def test_pd_without_gravity_compensation_leaves_q3_off_target_by_weight_over_kp(robot, pd):
    res = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 30.0, 0.01, method="tutorial")
    error = Q_DES - res.q[-1]
    assert error[2] == pytest.approx(M34_G / 50.0, abs=1e-8)  # 1.1 * 9.81 / 50 = 0.216 m
    assert error[2] == pytest.approx(0.21582, abs=1e-5)
    np.testing.assert_allclose(error[[0, 1, 3]], 0.0, atol=1e-6)  # the vertical axes carry no weight
    np.testing.assert_allclose(res.qd[-1], 0.0, atol=1e-7)


# -------------------------------------------------------------------------------------------------
# integrators

def test_every_method_gives_n_plus_one_samples_and_they_converge_together(robot, pd):
    runs = {m: quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 1.0, 0.005, method=m, rtol=1e-10, atol=1e-12)
            for m in ("tutorial", "euler", "rk4", "cvodes", "idas")}
    for m, res in runs.items():
        assert isinstance(res, SimResult) and res.method == m
        assert res.q.shape == (201, 4) and np.array_equal(res.q[0], np.zeros(4))
    # with the torque held over each step, cvodes / idas solve the same sampled-data ODE rk4 approximates
    for m in ("cvodes", "idas"):
        np.testing.assert_allclose(runs[m].q, runs["rk4"].q, atol=1e-8)
    # first-order schemes: close, not equal
    for m in ("tutorial", "euler"):
        diff = np.abs(runs[m].q - runs["rk4"].q).max()
        assert 1e-6 < diff < 5e-3


def test_rk4_is_fourth_order(robot):
    # a smooth free motion (no held torque jumps): the error against a fine run drops 16-fold per halving
    free = robot.without_motors()
    q0, qd0 = np.array([0.3, -0.8, 0.1, 0.5]), np.array([1.5, -2.0, 0.3, 3.0])
    runs = [simulate(free, None, q0, qd0, 0.8, dt, method="rk4", joint_limits="ignore").final_state[0]
            for dt in (0.04, 0.02, 0.01)]
    exact = simulate(free, None, q0, qd0, 0.8, 0.0005, method="rk4", joint_limits="ignore").final_state[0]
    e = [np.abs(r - exact).max() for r in runs]
    assert 12 < e[0] / e[1] < 20 and 12 < e[1] / e[2] < 20, e


@pytest.mark.parametrize("method, dt, tol", [("rk4", 1e-3, 1e-8), ("cvodes", 0.01, 1e-8), ("idas", 0.01, 1e-8)])
def test_energy_is_conserved_in_free_frictionless_motion(robot, method, dt, tol):
    free = robot.without_motors()  # no friction, no rotor inertia; gravity does work: KE + PE is conserved
    q0, qd0 = np.array([0.3, -0.8, 0.1, 0.5]), np.array([1.5, -2.0, 0.3, 3.0])
    res = simulate(free, None, q0, qd0, 3.0, dt, method=method, joint_limits="ignore", rtol=1e-12, atol=1e-12)
    KE, PE = res.energy()
    E = KE + PE
    assert KE.max() > 0.1 and np.ptp(PE) > 1.0  # a real exchange between kinetic and potential energy
    drift = np.abs(E - E[0]).max() / abs(E[0])
    assert drift < tol, drift
    np.testing.assert_allclose(res.tau, 0.0)


@pytest.mark.parametrize("seed", range(6))
def test_energy_is_conserved_from_random_states(robot, seed):
    free = robot.without_motors()
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
    qd0 = rng.uniform(-2.0, 2.0, 4)
    res = simulate(free, None, q0, qd0, 2.0, 1e-3, method="rk4", joint_limits="ignore")
    KE, PE = res.energy()
    E = KE + PE
    assert np.abs(E - E[0]).max() / abs(E[0]) < 1e-8


def test_friction_dissipates_energy(robot):
    q0, qd0 = np.array([0.3, -0.8, 0.1, 0.5]), np.array([1.5, -2.0, 0.0, 3.0])
    res = simulate(robot, None, q0, qd0, 1.0, 1e-3, method="rk4", joint_limits="ignore")
    KE, PE = res.energy()
    assert np.all(np.diff(KE + PE) < 1e-12)  # never gains energy
    assert (KE + PE)[-1] < (KE + PE)[0] - 1e-3


# -------------------------------------------------------------------------------------------------
# joint limits

def test_hard_stop_holds_q3_at_its_limit_and_zeroes_the_velocity_into_it(robot, pd):
    with pytest.warns(JointLimitWarning, match="hard stops"):
        res = simulate(robot, pd, np.zeros(4), np.zeros(4), 2.0, 0.01, method="rk4", joint_limits="stop")
    assert np.all(res.q >= robot.qlim[:, 0]) and np.all(res.q <= robot.qlim[:, 1])
    np.testing.assert_array_equal(res.q[:, 2], 0.0)  # held on the stop by gravity all along
    np.testing.assert_array_equal(res.qd[:, 2], 0.0)
    ev, = res.events
    assert ev.stopped and ev.joint == 2 and ev.side == "lower" and ev.sample == 1 and ev.end_sample is None
    assert "stop" in str(ev)
    # the other joints move as without the stop (joint 3's axis is decoupled from them)
    free = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 2.0, 0.01, method="rk4")
    np.testing.assert_allclose(res.q[:, [0, 1, 3]], free.q[:, [0, 1, 3]], atol=1e-9)


def test_an_excursion_that_returns_has_an_end(robot):
    # q3 servoed below its lower limit, then back up inside (gravity compensated)
    def law(t, q, qd):
        target = -0.03 if t < 0.5 else 0.1
        return np.array([0.0, 0.0, 300.0 * (target - q[2]) - 40.0 * qd[2] + M34_G, 0.0]) - 5.0 * qd
    with pytest.warns(JointLimitWarning):
        res = simulate(robot, law, [0, 0, 0.05, 0], np.zeros(4), 1.5, 0.01, method="rk4")
    ev = [e for e in res.events if e.joint == 2]
    assert len(ev) == 1 and ev[0].end_sample is not None
    assert res.q[ev[0].end_sample, 2] >= 0 > res.q[ev[0].end_sample - 1, 2]
    assert ev[0].peak_sample < ev[0].end_sample


def test_ignore_reports_nothing_and_does_not_warn(robot, pd):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = simulate(robot, pd, np.zeros(4), np.zeros(4), 1.0, 0.01, method="tutorial", joint_limits="ignore")
    assert res.events == [] and res.q[:, 2].min() < 0


def test_a_start_outside_the_limits_is_an_event_at_sample_0_or_refused_with_stops(robot, pd):
    res = quiet(simulate, robot, pd, [0, 0, -0.01, 0], np.zeros(4), 0.1, 0.01)
    assert res.events[0].sample == 0 and res.events[0].value == pytest.approx(-0.01)
    with pytest.raises(InputError, match=r"joint 3 \(q3\).*outside its limits"):
        simulate(robot, pd, [0, 0, -0.01, 0], np.zeros(4), 0.1, 0.01, joint_limits="stop")


# -------------------------------------------------------------------------------------------------
# the loop paths

def test_python_callable_path_gives_the_casadi_path_s_motion(robot, pd):
    def law(t, q, qd):
        return KP @ (Q_DES - q) - KD @ qd
    for method in ("tutorial", "rk4", "cvodes"):
        a = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 1.0, 0.01, method=method)
        b = quiet(simulate, robot, law, np.zeros(4), np.zeros(4), 1.0, 0.01, method=method)
        assert "python loop" in b.path and "mapaccum" in a.path
        np.testing.assert_allclose(b.q, a.q, atol=1e-12)
        np.testing.assert_allclose(b.tau, a.tau, atol=1e-10)
        np.testing.assert_allclose(b.qdd, a.qdd, atol=1e-10)


def test_a_casadi_function_is_a_controller(robot, pd):
    t, q, qd = ca.SX.sym("t"), ca.SX.sym("q", 4), ca.SX.sym("qd", 4)
    f = ca.Function("law", [t, q, qd], [ca.mtimes(ca.DM(KP), ca.DM(Q_DES) - q) - ca.mtimes(ca.DM(KD), qd)])
    a = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 1.0, 0.01)
    b = quiet(simulate, robot, f, np.zeros(4), np.zeros(4), 1.0, 0.01)
    np.testing.assert_allclose(b.q, a.q, atol=1e-14)
    # a time-varying law sees t
    g = ca.Function("push", [t, q, qd], [ca.vertcat(ca.sin(t), 0, 0, 0)])
    res = simulate(robot, g, [0, 0, 0.1, 0], np.zeros(4), 1.0, 0.01, joint_limits="ignore")
    np.testing.assert_allclose(res.tau[:, 0], np.sin(res.t), atol=1e-15)


def test_the_loop_is_one_mapaccum_call(robot, pd):
    loop = closed_loop(robot, pd, 0.01, 100, method="rk4")
    assert loop.function.n_in() == 4 and loop.function.size_out(0) == (8, 101)
    x, tau, qdd, v, z = loop.run(np.zeros(4), np.zeros(4))
    assert x.shape == (101, 8) and tau.shape == (101, 4) and z.shape == (101, 0)


def test_compiled_loop_gives_the_interpreted_motion(robot, pd):
    from scara_sym import compiled

    try:
        compiled.find_compiler()
    except compiled.CompileError as e:
        pytest.skip(f"no C compiler: {e}")
    a = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 1.0, 1e-3, method="rk4")
    b = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 1.0, 1e-3, method="rk4", compiled=True)
    assert "compiled" in b.path
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-13)
    with pytest.raises(compiled.CompileError, match="cannot be compiled"):
        simulate(robot, pd, np.zeros(4), np.zeros(4), 0.1, 0.01, method="cvodes", compiled=True)
    res = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 0.1, 0.01, method="cvodes", compiled="auto")
    assert "interpreted" in res.path


# -------------------------------------------------------------------------------------------------
# errors

@pytest.mark.parametrize("kwargs, match", [
    ({"q0": [0, 0, 0]}, r"simulate: argument 'q0' has 3 elements but 4 are needed \(one per joint\)"),
    ({"qd0": [0, 0, np.nan, 0]}, r"simulate: argument 'qd0' is not finite at joint 3 \(element 2, value nan"),
    ({"t_final": 1.005, "dt": 0.01}, "whole number of steps"),
    ({"dt": 0.0}, "'dt' must be a positive"),
    ({"t_final": -1.0}, "'t_final' must be a positive"),
    ({"method": "ode45"}, "method must be one of"),
    ({"joint_limits": "clamp"}, "joint_limits must be one of"),
    ({"method": "cvodes", "rtol": 0}, "'rtol' must be a positive"),
    ({"compiled": "yes"}, "compiled must be"),
])
def test_bad_arguments_raise_input_errors(robot, pd, kwargs, match):
    args = {"q0": np.zeros(4), "qd0": np.zeros(4), "t_final": 0.1, "dt": 0.01}
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        simulate(robot, pd, **args)


def test_a_diverging_simulation_raises_and_names_the_sample(robot):
    stiff = control.PD(1e7, 0.0, [0.1, 0, 0.1, 0])  # far beyond explicit Euler's stability at dt = 0.01
    from scara_sym.simulate import SimulationWarning

    with pytest.warns(SimulationWarning, match="stab"), pytest.raises(SimulationError, match=r"diverged.*sample \d+"):
        quiet(simulate, robot, stiff, np.zeros(4), np.zeros(4), 5.0, 0.01, method="euler")


def test_a_bad_python_controller_is_reported_with_its_sample(robot):
    with pytest.raises(SimulationError, match="sample 0"):
        simulate(robot, lambda t, q, qd: [1.0, 2.0], np.zeros(4), np.zeros(4), 0.1, 0.01)
    with pytest.raises(SimulationError, match="failed at sample 0"):
        simulate(robot, lambda t, q, qd: 1 / 0, np.zeros(4), np.zeros(4), 0.1, 0.01)
    with pytest.raises(InputError, match="controller must be"):
        simulate(robot, "pd", np.zeros(4), np.zeros(4), 0.1, 0.01)
    assert issubclass(SimulationError, ScaraSymError)


# -------------------------------------------------------------------------------------------------
# the benchmark

def test_simulation_benchmark_runs_and_prints_the_ratio(capsys):
    from scara_sym import bench_sim

    rc = bench_sim.main(["--quick", "--t-final", "0.5"] + ([] if HAVE_PIN else ["--no-pinocchio"]))
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "500 RK4 steps" in out and "casadi loop" in out
    if HAVE_PIN:
        assert "ratio pinocchio / casadi" in out and "same motion" in out


def test_smooth_coulomb_plant_converges_to_the_exact_one(robots):
    """prrr_standard has Coulomb friction: with a small smoothing width the motion matches the exact plant."""
    from scara_sym import control
    from scara_sym.simulate import simulate

    robot = robots["prrr_standard"]
    q0 = robot.qlim.mean(axis=1)
    pd = control.PDGravity([200.0, 50.0, 50.0, 10.0], [20.0, 5.0, 5.0, 1.0], q0 + [0.02, 0.3, -0.2, 0.4])
    exact = simulate(robot, pd, q0, np.zeros(4), 1.0, 1e-3, method="rk4")
    errs = []
    for eps in (1e-2, 1e-3, 1e-4):
        smooth = simulate(robot, pd, q0, np.zeros(4), 1.0, 1e-3, method="rk4", coulomb_eps=eps)
        errs.append(np.abs(smooth.q - exact.q).max())
    assert errs[0] > errs[1] > errs[2] and errs[2] < 5e-4, errs
    cv = simulate(robot, pd, q0, np.zeros(4), 1.0, 1e-2, method="cvodes", coulomb_eps=1e-3, rtol=1e-8, atol=1e-10)
    assert np.abs(cv.q[-1] - exact.q[-1]).max() < 1e-2


def test_every_sample_qdd_is_the_smooth_plant_s_own_with_coulomb_eps(robots):
    """With coulomb_eps the recorded qdd is FD_eps(q_k, qd_k, tau_k) at every sample, the last one
    included (it was the exact, unsmoothed forward dynamics there)."""
    from scara_sym.simulate import plant_dynamics

    robot = robots["prrr_standard"]
    q0 = robot.qlim.mean(axis=1)
    pd = control.PDGravity([200.0, 50.0, 50.0, 10.0], [20.0, 5.0, 5.0, 1.0], q0 + [0.02, 0.3, -0.2, 0.4])
    eps = 0.05  # wide: the smooth and the exact Coulomb terms differ well beyond rounding at low speed
    for method in ("rk4", "cvodes"):
        res = simulate(robot, pd, q0, np.zeros(4), 0.1, 1e-2, method=method, coulomb_eps=eps)
        fd_eps = plant_dynamics(robot, eps)
        want = np.array(fd_eps.map(res.n_samples)(res.q.T, res.qd.T, res.tau.T)).T
        np.testing.assert_allclose(res.qdd, want, rtol=1e-12, atol=1e-12)
        exact_last = np.array(robot.functions["forward_dynamics"](res.q[-1], res.qd[-1], res.tau[-1])).ravel()
        assert np.abs(exact_last - res.qdd[-1]).max() > 1e-6  # the check can tell the two apart


def test_loops_are_memoised_by_structure_and_give_a_fresh_build_s_samples(robot, monkeypatch):
    """New gains, targets and initial states reuse the loop built for the first call (its parameters
    are inputs of the graph); the samples are those of a loop built afresh for the new gains."""
    from scara_sym import simulate as sim

    dt, N = 0.01, 120
    t = np.arange(N + 1) * dt
    ctx = control.LoopContext(robot, dt, t)
    laws = [control.PD(KP * s, KD * s, Q_DES * s).build(ctx) for s in (1.0, 1.3)]
    laws += [control.Saturated(control.PD(KP, KD, Q_DES), limits=L).build(ctx) for L in (5.0, 9.0)]
    fns = [sim.loop_functions(robot, law, dt, N, "rk4", "report") for law in laws]
    assert fns[0] is fns[1] and fns[2] is fns[3] and fns[0] is not fns[2]
    # another structure, step or length: another loop
    other = control.PDGravity(KP, KD, Q_DES).build(ctx)
    assert sim.loop_functions(robot, other, dt, N) is not sim.loop_functions(robot, laws[0], dt, N)
    assert sim.loop_functions(robot, laws[0], dt, N, "euler") is not fns[0]
    for law, f in zip(laws, fns):
        memo = sim.ClosedLoop(robot, law, None, t, "rk4", "report", "", functions=f).run(Q_DES * 0, Q_DES * 0)
        plant = sim.plant_step(robot, dt, "rk4", "report")
        fresh = sim.ClosedLoop(robot, law, plant, t, "rk4", "report", "").run(Q_DES * 0, Q_DES * 0)
        for a, b in zip(memo, fresh):
            np.testing.assert_array_equal(a, b)
    # and through simulate: a gain sweep builds one loop
    built = []

    class Counted(sim.LoopFunctions):
        def __init__(self, *args, **kwargs):
            built.append(args)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(sim, "LoopFunctions", Counted)
    for s in (0.5, 0.8, 1.7):
        res = quiet(simulate, robot, control.PD(KP * s, KD, Q_DES), np.zeros(4), np.zeros(4), 0.37, dt)
        assert res.controller.startswith("PD(Kp=diag(")
    assert len(built) == 1


def test_the_loop_s_function_has_the_parameters_fixed(robot):
    from scara_sym import simulate as sim

    loop = sim.closed_loop(robot, control.PD(KP, KD, Q_DES), 0.01, 30)
    full = loop.functions.function
    assert full.n_in() == 5 and full.name_in(4) == "p" and loop.function.n_in() == 4
    x0, z0 = np.zeros(8), np.zeros(0)
    a = loop.function(x0, z0, loop.t[None, :], loop.w.T)
    b = full(x0, z0, loop.t[None, :], loop.w.T, loop.p)
    for u, v in zip(a, b):
        np.testing.assert_array_equal(np.array(u), np.array(v))


def test_compile_goes_through_the_backend_s_policy_and_is_built_once_per_structure(robot, monkeypatch):
    """Without a compiler: compile(strict=True) raises CompileError, strict=False (compiled="auto")
    warns as the backend does and interprets. With one, a second loop of the same structure (other
    gains) reuses the compiled library."""
    from scara_sym import compiled as cmod
    from scara_sym import simulate as sim

    from conftest import have_compiler

    loop = sim.closed_loop(robot, control.PD(KP, KD, Q_DES), 0.01, 40)
    with monkeypatch.context() as m:
        m.setenv("CC", "/nonexistent/cc")
        m.setenv("PATH", "/nonexistent")
        with pytest.raises(cmod.CompileError):
            loop.compile(strict=True)
        with pytest.warns(cmod.CompilerWarning):
            assert loop.compile(strict=False) is False
        assert "interpreted" in loop.engine
    if not have_compiler():
        return
    a = sim.closed_loop(robot, control.PD(KP, KD, Q_DES), 0.01, 40)
    b = sim.closed_loop(robot, control.PD(2 * KP, KD, Q_DES), 0.01, 40)
    assert a.compile() and a.functions is b.functions
    done = a.functions.compiled
    assert b.compile() and b.functions.compiled is done and "compiled" in b.engine
    xa, xb = a.run(np.zeros(4), np.zeros(4))[0], b.run(np.zeros(4), np.zeros(4))[0]
    xi = sim.closed_loop(robot, control.PD(2 * KP, KD, Q_DES), 0.01, 40).run(np.zeros(4), np.zeros(4))[0]
    np.testing.assert_allclose(xb, xi, rtol=1e-12, atol=1e-12)
    assert np.abs(xa - xb).max() > 1e-3
