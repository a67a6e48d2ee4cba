"""Controllers (scara_sym/control.py): the sign convention of every law, gravity compensation and
integral action removing the steady-state error, computed torque tracking a quintic (perfect and
perturbed model), saturation, sample-and-hold, encoder quantisation and seeded noise, references.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import scara_sym
from scara_sym import control
from scara_sym.errors import InputError
from scara_sym.simulate import JointLimitWarning, simulate
from scara_sym.trajectory import quintic

from conftest import quiet

KP = np.array([80.0, 60.0, 50.0, 10.0])
KD = np.array([15.0, 10.0, 8.0, 2.0])
Q_DES = np.array([math.pi / 4, math.pi / 6, 0.05, 0.0])
M34_G = (0.8 + 0.3) * 9.81


@pytest.fixture(scope="module")
def robot():
    return scara_sym.load()


def _quintic_ref(T: float, dt: float, qa, qb):
    t = np.arange(int(round(T / dt)) + 1) * dt
    return (t, *quintic(qa, qb, t))


# -------------------------------------------------------------------------------------------------
# sign conventions

Q_MID = np.array([0.3, -0.4, 0.1, 0.2])


def _unit(j, n=4, scale=1.0):
    e = np.zeros(n)
    e[j] = scale
    return e


@pytest.mark.parametrize("j", range(4))
def test_pd_positive_error_gives_positive_torque_and_velocity_is_damped(robot, j):
    pd = control.PD(KP, KD, Q_MID)
    assert np.allclose(pd.torque(robot, Q_MID, np.zeros(4)), 0.0)
    tau = pd.torque(robot, Q_MID - _unit(j, scale=0.01), np.zeros(4))  # q below target: error +0.01
    assert tau[j] == pytest.approx(KP[j] * 0.01) and np.allclose(np.delete(tau, j), 0)
    tau = pd.torque(robot, Q_MID, _unit(j))  # moving positively at the target
    assert tau[j] == pytest.approx(-KD[j]) and np.allclose(np.delete(tau, j), 0)


def test_gains_as_scalars_vectors_or_matrices_agree(robot):
    q, qd = Q_MID + 0.01, np.array([0.1, -0.2, 0.3, -0.4])
    ref = control.PD(np.diag(KP), np.diag(KD), Q_MID).torque(robot, q, qd)
    np.testing.assert_allclose(control.PD(KP, KD, Q_MID).torque(robot, q, qd), ref)
    np.testing.assert_allclose(control.PD(2.0, 1.0, Q_MID).torque(robot, q, qd), 2.0 * (Q_MID - q) - qd)
    # a full matrix couples the joints: tau = Kp e
    K = np.array([[2.0, 1.0, 0, 0], [0, 3.0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]])
    np.testing.assert_allclose(control.PD(K, 0.0, Q_MID).torque(robot, q, qd), K @ (Q_MID - q))


def test_pd_gravity_adds_the_gravity_torque_of_its_model(robot):
    q, qd = Q_MID + 0.02, np.array([0.1, -0.2, 0.3, -0.4])
    pd = control.PD(KP, KD, Q_MID).torque(robot, q, qd)
    pdg = control.PDGravity(KP, KD, Q_MID).torque(robot, q, qd)
    np.testing.assert_allclose(pdg, pd + robot.gravity_torque(q), atol=1e-12)
    assert pdg[2] == pytest.approx(pd[2] + M34_G)  # joint 3 holds the weight: an upward (positive) force
    heavy = robot.with_params(m_4=0.6)
    pdg_h = control.PDGravity(KP, KD, Q_MID, model=heavy).torque(robot, q, qd)
    assert pdg_h[2] == pytest.approx(pd[2] + (0.8 + 0.6) * 9.81)


def test_computed_torque_at_the_desired_state_is_inverse_dynamics_and_pushes_towards_it(robot):
    T, dt = 1.0, 0.01
    t, Q, QD, QDD = _quintic_ref(T, dt, np.zeros(4), Q_MID)
    ct = control.ComputedTorque(None, 100.0, 20.0, (t, Q, QD, QDD))
    k = 40
    tau = ct.torque(robot, Q[k], QD[k], t=t[k])
    np.testing.assert_allclose(tau, robot.inverse_dynamics(Q[k], QD[k], QDD[k]), rtol=1e-10, atol=1e-10)
    for j in range(4):  # a positive error along any joint: the extra torque is M Kp e, e^T M Kp e > 0
        e = _unit(j, scale=1e-3)
        extra = ct.torque(robot, Q[k] - e, QD[k], t=t[k]) - robot.inverse_dynamics(Q[k] - e, QD[k], QDD[k])
        np.testing.assert_allclose(extra, robot.mass_matrix(Q[k] - e) @ (100.0 * e), rtol=1e-9, atol=1e-12)
        assert extra[j] > 0


def test_pid_integral_grows_with_a_positive_error(robot):
    pid = control.PID(KP, 5.0, KD, Q_MID)
    q = Q_MID - 0.01  # error +0.01 everywhere
    np.testing.assert_allclose(pid.torque(robot, q, np.zeros(4)), control.PD(KP, KD, Q_MID).torque(robot, q,
                                                                                                   np.zeros(4)))
    law = pid.build(control.LoopContext(robot, 0.01, np.array([0.0])))
    tau, z = law.function(0.0, q, np.zeros(4), np.zeros(4), law.w[0])
    np.testing.assert_allclose(np.array(z).ravel(), 0.01 * 0.01)  # I += e dt
    tau2, _ = law.function(0.0, q, np.zeros(4), np.array(z), law.w[0])
    assert np.all(np.array(tau2).ravel() > np.array(tau).ravel())


def test_saturation_clips_at_the_motor_limits(robot):
    limits = np.array([j.motor.joint_torque_limit for j in robot.spec.joints])
    np.testing.assert_allclose(limits, [380.0, 380.0, 95.0, 48.0])  # peak_torque * G from the robot file
    sat = control.Saturated(control.PD(1e4, 0.0, Q_MID))
    far = Q_MID - np.array([1.0, -1.0, 0.05, 1.0])
    np.testing.assert_allclose(sat.torque(robot, far, np.zeros(4)), limits * np.array([1, -1, 1, 1]))
    np.testing.assert_allclose(sat.torque(robot, Q_MID - 1e-4, np.zeros(4)), 1.0)  # inside: unchanged
    own = control.Saturated(control.PD(1e4, 0.0, Q_MID), limits=2.0)
    np.testing.assert_allclose(own.torque(robot, far, np.zeros(4)), [2, -2, 2, 2])


def test_a_saturated_run_never_exceeds_the_limits(robot):
    sat = control.Saturated(control.PD(5e3, 100.0, Q_MID), limits=[50, 50, 20, 5])
    res = quiet(simulate, robot, sat, np.zeros(4), np.zeros(4), 0.5, 1e-3)
    assert np.all(np.abs(res.tau) <= [50, 50, 20, 5])
    assert np.any(np.isclose(np.abs(res.tau), [50, 50, 20, 5]).all(axis=1))


# -------------------------------------------------------------------------------------------------
# closed-loop behaviour

def test_pd_with_gravity_compensation_reaches_the_target_with_no_steady_state_error(robot):
    res = simulate(robot, control.PDGravity(KP, KD, Q_DES), np.zeros(4), np.zeros(4), 20.0, 0.01, method="rk4")
    assert res.events == []  # q3 rises from 0 instead of sinking
    np.testing.assert_allclose(res.q[-1], Q_DES, atol=1e-7)
    pd = quiet(simulate, robot, control.PD(KP, KD, Q_DES), np.zeros(4), np.zeros(4), 20.0, 0.01, method="rk4")
    assert Q_DES[2] - pd.q[-1, 2] == pytest.approx(M34_G / 50.0, abs=1e-6)


def test_pid_removes_the_steady_state_error_of_the_pd_law(robot):
    pid = control.PID(KP, [0.0, 0.0, 100.0, 0.0], KD + [0, 0, 12, 0], Q_DES)
    # q3 first sinks onto its stop, until the integral has built up the force that carries the weight
    with pytest.warns(JointLimitWarning, match="hard stops"):
        res = simulate(robot, pid, [0, 0, 0.1, 0], np.zeros(4), 30.0, 0.01, method="rk4", joint_limits="stop")
    assert res.q[-1, 2] == pytest.approx(Q_DES[2], abs=1e-5)
    # the integral term carries the weight: Ki I = (m3 + m4) g
    assert 100.0 * res.controller_state[-1, 2] == pytest.approx(M34_G, rel=1e-4)


def test_pid_integral_limit_bounds_the_state(robot):
    pid = control.PID(KP, 100.0, KD, Q_DES, integral_limit=0.01)
    res = quiet(simulate, robot, pid, [0, 0, 0.1, 0], np.zeros(4), 2.0, 0.01)
    assert np.all(np.abs(res.controller_state) <= 0.01 + 1e-15)
    assert np.isclose(np.abs(res.controller_state).max(), 0.01)


def test_computed_torque_on_a_perfect_model_tracks_a_quintic(robot):
    qa, qb = np.zeros(4), np.array([math.pi / 2, -math.pi / 4, 0.1, math.pi / 2])
    errors = []
    for dt in (1e-3, 5e-4):
        t, Q, QD, QDD = _quintic_ref(2.0, dt, qa, qb)
        res = simulate(robot, control.ComputedTorque(None, 100.0, 20.0, (t, Q, QD, QDD)), qa, np.zeros(4), 2.0, dt)
        assert res.events == []
        errors.append(np.abs(res.q - Q).max())
    # what is left is the zero-order hold of the torque: O(dt), halving with dt
    assert errors[0] < 5e-5
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.05)


def test_computed_torque_on_a_perturbed_model_errs_but_stays_bounded(robot):
    qa, qb = np.zeros(4), np.array([math.pi / 2, -math.pi / 4, 0.1, math.pi / 2])
    t, Q, QD, QDD = _quintic_ref(2.0, 1e-3, qa, qb)
    ref = (t, Q, QD, QDD)
    perfect = simulate(robot, control.ComputedTorque(None, 100.0, 20.0, ref), qa, np.zeros(4), 2.0, 1e-3)
    wrong = robot.with_params(m_4=0.6)  # the model believes the end link is twice as heavy
    res = simulate(robot, control.ComputedTorque(wrong, 100.0, 20.0, ref), qa, np.zeros(4), 2.0, 1e-3)
    err = np.abs(res.q - Q).max(axis=0)
    assert err.max() > 100 * np.abs(perfect.q - Q).max()
    # joint 3 sees the wrong weight 0.3 g / Kp: bounded by the gains
    assert err[2] == pytest.approx(0.3 * 9.81 / (100.0 * (1.25 + 1.1 + 0.3)), rel=0.1)
    assert err.max() < 0.02


def test_discrete_controller_holds_its_output_between_samples(robot):
    pd = control.PD(KP, KD, Q_DES)
    dt, rate = 1e-3, 100.0  # 10 plant steps per controller sample
    res = quiet(simulate, robot, control.Discrete(pd, rate), np.zeros(4), np.zeros(4), 0.5, dt)
    blocks = res.tau.reshape(-1)[: 500 * 4].reshape(50, 10, 4)
    assert np.all(blocks == blocks[:, :1, :])  # constant within each period
    assert np.all(np.any(np.diff(blocks[:, 0, :], axis=0) != 0, axis=1))  # and it changes from one to the next
    # at the sample instants it is the PD law of the state there
    k = np.arange(0, 501, 10)
    np.testing.assert_allclose(res.tau[k], (Q_DES - res.q[k]) * KP - res.qd[k] * KD, atol=1e-12)
    with pytest.raises(InputError, match="whole multiple"):
        simulate(robot, control.Discrete(pd, 300.0), np.zeros(4), np.zeros(4), 0.1, 1e-3)


def test_discrete_pid_integrates_at_its_own_period(robot):
    pid = control.PID(KP, 10.0, KD, Q_DES)
    res = quiet(simulate, robot, control.Discrete(pid, 50.0), np.zeros(4), np.zeros(4), 0.2, 1e-3)
    z = res.controller_state[:, :4]  # the PID integral, then the held torque
    k = 20  # one controller period: I advanced once by e dt_c, dt_c = 0.02
    np.testing.assert_allclose(z[1], (Q_DES - res.q[0]) * 0.02)
    np.testing.assert_allclose(z[k], z[1])
    np.testing.assert_allclose(z[k + 1], z[1] + (Q_DES - res.q[k]) * 0.02)


def test_encoder_quantisation_rounds_the_measured_position(robot):
    pd = control.PD(KP, 0.0, np.zeros(4))
    enc = control.Sensor(pd, resolution=1e-3)
    np.testing.assert_allclose(enc.torque(robot, [0.0004, -0.0004, 0.0014, 0.0026], np.zeros(4)),
                               -KP * [0.0, 0.0, 0.001, 0.003], atol=1e-15)
    res = control.encoder_resolution(robot, 4096)
    np.testing.assert_allclose(res, 2 * math.pi / (4096 * np.array([100, 100, 50, 50])))
    by_counts = control.Sensor(pd, counts=4096)
    q = np.array([0.3, -0.2, 0.1, 0.05])
    np.testing.assert_allclose(by_counts.torque(robot, q, np.zeros(4)), -KP * res * np.round(q / res))


def test_sensor_noise_is_reproducible_by_seed(robot):
    pd = control.PD(KP, KD, Q_DES)

    def run(seed):
        noisy = control.Sensor(pd, counts=2048, q_noise=1e-3, qd_noise=1e-2, seed=seed)
        return quiet(simulate, robot, noisy, np.zeros(4), np.zeros(4), 0.5, 1e-3)
    a, b, c = run(7), run(7), run(8)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.tau, b.tau)
    assert np.abs(a.tau - c.tau).max() > 1e-3
    ideal = quiet(simulate, robot, pd, np.zeros(4), np.zeros(4), 0.5, 1e-3)
    # the torque noise is the gains times the measurement noise
    dtau = a.tau[:50] - ((Q_DES - a.q[:50]) * KP - a.qd[:50] * KD)
    assert 0.3 < np.std(dtau[:, 0]) / math.hypot(KP[0] * 1e-3, KD[0] * 1e-2) < 3
    assert np.abs(a.q - ideal.q).max() < 0.01


def test_differencing_encoder_starts_at_zero_velocity(robot):
    pd = control.PD(0.0, KD, np.zeros(4))
    sensor = control.Sensor(pd, resolution=1e-4, velocity="difference")
    np.testing.assert_allclose(sensor.torque(robot, Q_MID, np.zeros(4)), 0.0)
    law = sensor.build(control.LoopContext(robot, 0.01, np.array([0.0])))
    z0 = law.z0(Q_MID, np.zeros(4))
    tau, _ = law.function(0.0, Q_MID + 0.001, np.zeros(4), z0, law.w[0])  # moved 1 mm/mrad in 0.01 s
    np.testing.assert_allclose(np.array(tau).ravel(), -KD * 0.1, rtol=0.2)


# -------------------------------------------------------------------------------------------------
# references and errors

def test_reference_forms_agree(robot):
    t, Q, QD, QDD = _quintic_ref(1.0, 0.01, np.zeros(4), Q_MID)
    sample_t = t[::7]
    from_samples = control.Reference.make((t, Q, QD, QDD), 4).sample(sample_t, 4)
    exact = np.hstack([Q[::7], QD[::7], QDD[::7]])
    np.testing.assert_allclose(from_samples, exact, atol=1e-12)

    def f(tk):
        q, qd, qdd = quintic(np.zeros(4), Q_MID, np.array([0.0, tk, 1.0]) if 0 < tk < 1 else np.array([0.0, 0.5, 1.0]))
        return q[1], qd[1], qdd[1]
    inner = sample_t[(sample_t > 0) & (sample_t < 1)]
    np.testing.assert_allclose(control.Reference.function(f).sample(inner, 4),
                               control.Reference.make((t, Q, QD, QDD), 4).sample(inner, 4), atol=1e-10)
    only_q = control.Reference.function(lambda tk: Q_MID * tk ** 2)
    got = only_q.sample([0.5], 4)[0]
    np.testing.assert_allclose(got, np.concatenate([Q_MID * 0.25, Q_MID * 1.0, Q_MID * 2.0]), atol=1e-6)
    # samples without velocities: differentiated
    approx = control.Reference.make((t, Q), 4).sample(t[10:-10], 4)
    np.testing.assert_allclose(approx[:, 4:8], QD[10:-10], atol=2e-3)
    const = control.Reference.make(Q_MID, 4).sample([0.0, 3.0], 4)
    np.testing.assert_allclose(const, np.tile(np.concatenate([Q_MID, np.zeros(8)]), (2, 1)))
    # held beyond the last sample
    np.testing.assert_allclose(control.Reference.make((t, Q, QD, QDD), 4).sample([5.0], 4)[0, :4], Q_MID)


@pytest.mark.parametrize("make, match", [
    (lambda: control.PD([1, 2, 3], 1.0, Q_MID), "Kp has 3 entries"),
    (lambda: control.PD(np.ones((3, 3)), 1.0, Q_MID), "Kp must be a scalar"),
    (lambda: control.PD(1.0, np.nan, Q_MID), "Kd is not finite"),
    (lambda: control.PD(1.0, 1.0, [0, 0, 0]), "constant target must have shape"),
    (lambda: control.Saturated(control.PD(1, 1, Q_MID), limits=[1, 2]), "'limits' must be"),
    (lambda: control.Saturated(lambda t, q, qd: q), "plain Python callable"),
    (lambda: control.Discrete(control.PD(1, 1, Q_MID), 0.0), "rate must be positive"),
    (lambda: control.Sensor(control.PD(1, 1, Q_MID), resolution=-1.0), "'resolution' must be >= 0"),
    (lambda: control.Sensor(control.PD(1, 1, Q_MID), velocity="estimated"), "velocity must be"),
    (lambda: control.ComputedTorque("robot", 1.0, 1.0, Q_MID), "model must be a Robot"),
])
def test_bad_controller_arguments_raise_input_errors(robot, make, match):
    with pytest.raises(InputError, match=match):
        make().torque(robot, Q_MID, np.zeros(4))


def test_controllers_describe_themselves():
    c = control.Saturated(control.Discrete(control.Sensor(control.PID(KP, 1.0, KD, Q_DES), counts=4096,
                                                          q_noise=1e-4, seed=3), 500.0))
    text = repr(c)
    for word in ("Saturated", "Discrete", "500 Hz", "Sensor", "counts=4096", "seed=3", "PID", "motor limits"):
        assert word in text


def test_a_law_s_parameters_are_an_input(robot):
    """Built-in laws carry their gains and limits as the input p of `parametric`; `function` is the
    same law with p substituted; a user's Law of a plain function has no parameters."""
    ctx = control.LoopContext(robot, 0.01, np.array([0.0]))
    sat = control.Saturated(control.PID([80, 60, 50, 10], 5.0, [15, 10, 8, 2], Q_MID, integral_limit=0.2), limits=7.0)
    law = sat.build(ctx)
    assert law.n_params == 3 * 16 + 4 + 4 and law.parametric.name_in(5) == "p"
    rng = np.random.default_rng(1)
    for _ in range(5):
        q, qd, z = rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4), rng.uniform(-0.3, 0.3, 4)
        a = law.function(0.0, q, qd, z, law.w[0])
        b = law.parametric(0.0, q, qd, z, law.w[0], law.p)
        for u, v in zip(a, b):
            np.testing.assert_array_equal(np.array(u), np.array(v))
    # one graph for every gain set: the structure does not see the numbers
    other = control.Saturated(control.PID(3.0, 1.0, 2.0, Q_MID * 0, integral_limit=9.0), limits=1.0).build(ctx)
    assert other.structure == law.structure and not np.array_equal(other.p, law.p)
    # a user's law of a plain (t, q, qd, z, w) Function
    t, q, qd, zs, w = (ca.SX.sym(nm, k) for nm, k in (("t", 1), ("q", 4), ("qd", 4), ("z", 0), ("w", 0)))
    user = control.Law(ca.Function("mine", [t, q, qd, zs, w], [-2 * q, zs]), np.zeros((1, 0)), lambda a, b: np.zeros(0))
    assert user.n_params == 0 and user.parametric.n_in() == 6
    np.testing.assert_array_equal(np.array(user.parametric(0.0, Q_MID, Q_MID, [], [], [])[0]).ravel(), -2 * Q_MID)
