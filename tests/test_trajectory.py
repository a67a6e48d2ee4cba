"""quintic(), trapezoidal(), via_points(): boundary conditions, continuity, limits, derivatives
consistent with positions, segment timing, errors."""
from __future__ import annotations

import numpy as np
import pytest

import scara_sym
from scara_sym import InputError
from scara_sym.trajectory import ViaPointTrajectory, quintic, trapezoidal, via_points

Q0 = np.zeros(4)
Q1 = np.array([np.pi / 2, -np.pi / 4, 0.1, np.pi / 2])
T_TUTORIAL = np.arange(101) * 0.05  # MATLAB's 0:0.05:5


def _random_case(rng, n=4):
    q0, q1 = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n)
    t0 = rng.uniform(-3, 3)
    T = rng.uniform(0.2, 6)
    return q0, q1, t0, T


def test_tutorial_grid_has_101_samples_and_reaches_the_target():
    q, qd, qdd = quintic(Q0, Q1, T_TUTORIAL)
    assert q.shape == qd.shape == qdd.shape == (101, 4)
    assert q.dtype == np.float64
    np.testing.assert_array_equal(q[0], Q0)
    np.testing.assert_array_equal(q[-1], Q1)
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-14)
    np.testing.assert_allclose(qdd[[0, -1]], 0, atol=1e-13)
    # jtraj's rest-to-rest quintic: peak velocity 15/8 h/T at mid-time, peak acceleration
    # 10/sqrt(3) h/T^2 at s = 1/2 - sqrt(3)/6
    np.testing.assert_allclose(qd[50], 15 / 8 * Q1 / 5, rtol=1e-12)
    fine_q, fine_qd, fine_qdd = quintic(Q0, Q1, np.linspace(0, 5, 200001))
    np.testing.assert_allclose(np.abs(fine_qdd).max(axis=0), 10 / np.sqrt(3) * np.abs(Q1) / 25, rtol=1e-8)
    # symmetric about the mid-point: q(T - t) = q0 + q1 - q(t)
    np.testing.assert_allclose(q[::-1], Q0 + Q1 - q, atol=1e-14)


@pytest.mark.parametrize("seed", range(20))
def test_boundary_values_are_honoured(seed):
    rng = np.random.default_rng(seed)
    q0, q1, t0, T = _random_case(rng)
    v0, v1, a0, a1 = (rng.standard_normal(4) for _ in range(4))
    t = t0 + np.linspace(0, T, int(rng.integers(2, 60)))
    q, qd, qdd = quintic(q0, q1, t, qd0=v0, qd1=v1, qdd0=a0, qdd1=a1)
    np.testing.assert_allclose(q[0], q0, atol=1e-12)
    np.testing.assert_array_equal(q[-1], q1)
    scale = 1 + np.abs(q1 - q0).max() / T
    np.testing.assert_allclose(qd[0], v0, atol=1e-11 * scale)
    np.testing.assert_allclose(qd[-1], v1, atol=1e-11 * scale)
    np.testing.assert_allclose(qdd[0], a0, atol=1e-10 * scale / T)
    np.testing.assert_allclose(qdd[-1], a1, atol=1e-10 * scale / T)


def test_only_some_boundary_values_given():
    t = np.linspace(0, 2, 11)
    q, qd, qdd = quintic([0.0, 1.0], [1.0, 0.0], t, qd1=[0.5, -0.5])
    np.testing.assert_allclose(qd[0], 0, atol=1e-14)
    np.testing.assert_allclose(qd[-1], [0.5, -0.5], atol=1e-13)
    np.testing.assert_allclose(qdd[[0, -1]], 0, atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_velocity_and_acceleration_are_the_derivatives(seed):
    rng = np.random.default_rng(100 + seed)
    q0, q1, t0, T = _random_case(rng)
    v0, v1, a0, a1 = (rng.standard_normal(4) for _ in range(4))
    t = t0 + np.linspace(0, T, 4001)
    h = t[1] - t[0]
    q, qd, qdd = quintic(q0, q1, t, v0, v1, a0, a1)
    # central differences: error h^2/6 q''' (and h^2/12 q'''') -- tiny on this grid
    fd_qd = (q[2:] - q[:-2]) / (2 * h)
    fd_qdd = (qd[2:] - qd[:-2]) / (2 * h)
    fd2 = (q[2:] - 2 * q[1:-1] + q[:-2]) / h**2
    span = lambda a: 1 + np.abs(a).max()  # noqa: E731
    assert np.abs(fd_qd - qd[1:-1]).max() < 1e-5 * span(qd)
    assert np.abs(fd_qdd - qdd[1:-1]).max() < 1e-5 * span(qdd)
    assert np.abs(fd2 - qdd[1:-1]).max() < 1e-4 * span(qdd)


def test_continuity_no_jumps():
    t = np.linspace(0, 5, 5001)
    q, qd, qdd = quintic(Q0, Q1, t)
    h = t[1] - t[0]
    # a smooth curve moves by at most max|derivative| * h between samples (the sampled max
    # misses the true one by O(h^2), hence the slack)
    for x, dx in ((q, qd), (qd, qdd)):
        steps = np.abs(np.diff(x, axis=0))
        assert (steps <= np.abs(dx).max(axis=0) * h * (1 + 1e-6) + 1e-15).all()
    # rest-to-rest moves are monotonic in every joint
    assert (np.diff(q[:, [0, 2, 3]], axis=0) >= 0).all() and (np.diff(q[:, 1]) <= 0).all()


def test_time_vector_not_starting_at_zero_is_a_shift():
    t = np.linspace(0, 3, 31)
    a = quintic(Q0, Q1, t)
    b = quintic(Q0, Q1, t + 7.5)
    for x, y in zip(a, b):
        np.testing.assert_allclose(x, y, atol=1e-12)


def test_two_samples_and_scalar_joint():
    q, qd, qdd = quintic(0.0, 2.0, [0.0, 1.0])
    assert q.shape == (2, 1)
    np.testing.assert_array_equal(q[:, 0], [0.0, 2.0])


def test_lists_are_accepted():
    q, _, _ = quintic([0, 0], [1, 2], [0, 0.5, 1])
    np.testing.assert_allclose(q[1], [0.5, 1.0])


@pytest.mark.parametrize("kwargs, words", [
    (dict(q0=[0, 0, 0], q1=[1, 1], t=[0, 1]), ["q1", "2 elements", "q0 has 3"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, 1], qd0=[1, 2, 3]), ["qd0", "3 elements"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, 1], qdd1=[1]), ["qdd1", "1 elements"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0.0]), ["'t'", "at least 2 samples"]),
    (dict(q0=[0, 0], q1=[1, 1], t=5.0), ["'t'", "1-D time vector", "np.linspace"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[[0, 1]]), ["'t'", "(1, 2)"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, 0.1, 0.1, 0.2]), ["'t'", "strictly increasing", "t[2] = 0.1", "t[1] = 0.1"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, 0.2, 0.1]), ["strictly increasing", "t[2] = 0.1", "t[1] = 0.2"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, np.nan, 1]), ["'t'", "not finite", "sample 1", "nan"]),
    (dict(q0=[0, 0], q1=[1, np.inf], t=[0, 1]), ["'q1'", "not finite", "element 1", "inf"]),
    (dict(q0=[np.nan, 0], q1=[1, 1], t=[0, 1]), ["'q0'", "element 0"]),
    (dict(q0=[0, 0], q1=[1, 1], t=[0, 1], qd1=[0, np.nan]), ["'qd1'", "element 1"]),
    (dict(q0=[[0, 0]], q1=[1, 1], t=[0, 1]), ["'q0'", "vector", "(1, 2)"]),
    (dict(q0=["a", "b"], q1=[1, 1], t=[0, 1]), ["'q0'", "numbers"]),
])
def test_errors_name_the_argument_and_value(kwargs, words):
    _raises_naming(quintic, (), kwargs, words)



def _raises_naming(fn, args, kwargs, words):
    """fn(*args, **kwargs) raises an InputError starting with fn's name and holding every word."""
    with pytest.raises(InputError) as info:
        fn(*args, **kwargs)
    msg = str(info.value)
    assert msg.startswith(f"{fn.__name__}:")
    for w in words:
        assert w in msg, (w, msg)

# -- trapezoidal (LSPB) ---------------------------------------------------------------------------

def _lspb_reference(q0, q1, T, V, tau):
    """The toolbox's lspb.m, one joint, one sample at a time (its loop, transcribed)."""
    tb = (q0 - q1 + V * T) / V
    a = V / tb
    if tau <= tb:
        return q0 + a / 2 * tau**2, a * tau, a
    if tau <= T - tb:
        return (q1 + q0 - V * T) / 2 + V * tau, V, 0.0
    return q1 - a / 2 * T**2 + a * T * tau - a / 2 * tau**2, a * T - a * tau, -a


def test_trapezoidal_default_speed_is_the_toolboxs():
    q, qd, qdd = trapezoidal(Q0, Q1, T_TUTORIAL)
    assert q.shape == qd.shape == qdd.shape == (101, 4) and q.dtype == np.float64
    np.testing.assert_array_equal(q[0], Q0)
    np.testing.assert_array_equal(q[-1], Q1)
    np.testing.assert_array_equal(qd[[0, -1]], 0)
    T = 5.0
    # V = 1.5 h / T, t_b = T / 3, a = 4.5 h / T^2
    np.testing.assert_allclose(np.abs(qd).max(axis=0), 1.5 * np.abs(Q1) / T, rtol=1e-12)
    np.testing.assert_allclose(qdd[0], 4.5 * Q1 / T**2, rtol=1e-12)
    np.testing.assert_allclose(qdd[-1], -4.5 * Q1 / T**2, rtol=1e-12)
    for k, tau in enumerate(T_TUTORIAL):
        for j in range(4):
            ref = _lspb_reference(Q0[j], Q1[j], T, 1.5 * Q1[j] / T, tau)
            np.testing.assert_allclose([q[k, j], qd[k, j], qdd[k, j]], ref, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("seed", range(20))
def test_trapezoidal_by_speed(seed):
    rng = np.random.default_rng(200 + seed)
    q0, q1, t0, T = _random_case(rng)
    avg = np.abs(q1 - q0) / T
    v = avg * rng.uniform(1.01, 2.0, 4)
    t = t0 + np.linspace(0, T, 2001)
    q, qd, qdd = trapezoidal(q0, q1, t, v=v)
    np.testing.assert_allclose(q[0], q0, atol=1e-15)
    np.testing.assert_array_equal(q[-1], q1)
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12 * (1 + v.max()))
    # the speed limit holds and is the cruise speed
    assert (np.abs(qd) <= v * (1 + 1e-12)).all()
    tb = T - np.abs(q1 - q0) / v
    cruising = (t - t0)[:, None] > tb + 1e-9
    cruising &= (t - t0)[:, None] < T - tb - 1e-9
    np.testing.assert_allclose(np.where(cruising, np.abs(qd), v), np.broadcast_to(v, qd.shape), rtol=1e-12)
    # acceleration piecewise constant: +a in the first blend, 0 cruising, -a in the last
    a = np.sign(q1 - q0) * v / tb
    tau = (t - t0)[:, None]
    expect = np.where(tau <= tb, a, np.where(tau > T - tb, -a, 0.0))
    np.testing.assert_allclose(qdd, expect, rtol=1e-12, atol=1e-15)
    for k in range(0, 2001, 97):
        for j in range(4):
            ref = _lspb_reference(q0[j], q1[j], T, a[j] * tb[j], tau[k, 0])
            np.testing.assert_allclose([q[k, j], qd[k, j], qdd[k, j]], ref, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_trapezoidal_is_continuous_and_its_derivatives_are_consistent(seed):
    rng = np.random.default_rng(300 + seed)
    q0, q1, t0, T = _random_case(rng)
    v = np.abs(q1 - q0) / T * rng.uniform(1.05, 2.0, 4)
    t = t0 + np.linspace(0, T, 4001)
    h = t[1] - t[0]
    for speeds in (None, v):
        q, qd, qdd = trapezoidal(q0, q1, t, v=speeds)
        amax = np.abs(qdd).max(axis=0)
        # position and velocity continuous: steps bounded by the derivative's bound times h
        assert (np.abs(np.diff(q, axis=0)) <= np.abs(qd).max(axis=0) * h * (1 + 1e-9) + 1e-15).all()
        assert (np.abs(np.diff(qd, axis=0)) <= amax * h * (1 + 1e-9) + 1e-15).all()
        # piecewise quadratic: central differences are exact away from the two switches, off by
        # at most a h / 4 on the samples next to them
        fd = (q[2:] - q[:-2]) / (2 * h)
        assert (np.abs(fd - qd[1:-1]) <= amax * h / 4 + 1e-9).all()
        exact = np.abs(fd - qd[1:-1]) < 1e-9 * (1 + amax)
        assert exact.mean() > 0.99
        # a velocity step over one interval is the mean of qdd there
        fd2 = np.diff(qd, axis=0) / h
        mid = (qdd[1:] + qdd[:-1]) / 2
        assert (np.abs(fd2 - mid) <= amax + 1e-9).all() and (np.abs(fd2 - mid) < 1e-6 * (1 + amax)).mean() > 0.99
        # three levels only: a, 0, -a
        for j in range(4):
            levels = np.unique(np.round(qdd[:, j] / (amax[j] + 1e-300), 9))
            assert set(levels) <= {-1.0, 0.0, 1.0}, levels


def test_trapezoidal_edges_of_the_speed_range():
    t = np.linspace(0, 2, 401)
    q0, q1 = np.array([0.0, 1.0]), np.array([1.0, -1.0])
    avg = np.abs(q1 - q0) / 2
    # twice the average: triangular profile, the peak speed at mid-time, the blends meeting
    q, qd, qdd = trapezoidal(q0, q1, t, v=2 * avg)
    np.testing.assert_allclose(np.abs(qd[200]), 2 * avg, rtol=1e-12)
    assert (qdd[:, 0] != 0).all()
    # an ulp above twice the average (the caller's rounding) is accepted as twice the average
    q2, qd2, _ = trapezoidal(q0, q1, t, v=2 * avg * (1 + 4e-16))
    np.testing.assert_allclose(qd2, qd, atol=1e-14)
    # just above the average: short, steep blends; the move still ends exactly
    q, qd, qdd = trapezoidal(q0, q1, t, v=avg * (1 + 1e-6))
    np.testing.assert_array_equal(q[-1], q1)
    np.testing.assert_allclose(qd[200], np.sign(q1 - q0) * avg * (1 + 1e-6), rtol=1e-12)


def test_trapezoidal_stationary_joint_and_its_speed():
    t = np.linspace(1, 3, 21)
    q, qd, qdd = trapezoidal([0.5, 0.0], [0.5, 1.0], t, v=[123.0, 0.75])
    np.testing.assert_array_equal(q[:, 0], 0.5)
    np.testing.assert_array_equal(qd[:, 0], 0.0)
    np.testing.assert_array_equal(qdd[:, 0], 0.0)
    np.testing.assert_allclose(qd[10, 1], 0.75)


def test_trapezoidal_time_shift_and_lists():
    t = np.linspace(0, 3, 31)
    for x, y in zip(trapezoidal([0, 0], [1, -2], t), trapezoidal([0, 0], [1, -2], list(t + 4.25))):
        np.testing.assert_allclose(x, y, atol=1e-12)
    q, _, _ = trapezoidal(0.0, 2.0, [0.0, 1.0])
    assert q.shape == (2, 1)


@pytest.mark.parametrize("kwargs, words", [
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[0.5, 3]),
     ["joint 1: v = 0.5", "(1, 2]", "no time is left to accelerate", "h = q1 - q0 = 1", "T = 1 s"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[1.5, 5]),
     ["joint 2: v = 5", "(2, 4]", "blends overlap"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[1, 5]), ["joint 1: v = 1 ", "joint 2: v = 5"]),
    (dict(q0=[0, 0], q1=[-1, 2], t=[0, 2], v=[0.2, 1.5]), ["joint 1", "(0.5, 1]", "h = q1 - q0 = -1"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[-1.5, 3]), ["'v'", "speed (>= 0", "joint 1 has v = -1.5"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[1.5]), ["'v'", "1 elements", "q0 has 2"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1], v=[1.5, np.nan]), ["'v'", "not finite", "element 1"]),
    (dict(q0=[0, 0], q1=[1, 2, 3], t=[0, 1]), ["'q1'", "3 elements"]),
    (dict(q0=[0, 0], q1=[1, 2], t=4.0), ["'t'", "1-D time vector"]),
    (dict(q0=[0, 0], q1=[1, 2], t=[0, 1, 1]), ["'t'", "strictly increasing"]),
])
def test_trapezoidal_errors(kwargs, words):
    _raises_naming(trapezoidal, (), kwargs, words)


# -- via points (mstraj) --------------------------------------------------------------------------

def test_via_points_segment_timing_by_hand():
    # segment 1: |dq| = (1, 0.5) at limits (0.5, 1): 2 s and 0.5 s -> 2 s, joint 1 the slowest;
    # segment 2: |dq| = (0, 1.5): 0 s and 1.5 s -> 1.5 s, joint 2. Blends of 0.4 s at each of
    # the three points: the linear segments meet at 0.2, 2.2 and 3.7 s, the motion ends at 3.9 s.
    r = via_points([[1, 0.5], [1, 2]], dt=0.1, qd_max=[0.5, 1], t_acc=0.4, q0=[0, 0])
    assert isinstance(r, ViaPointTrajectory)
    np.testing.assert_allclose(r.segment_durations, [2.0, 1.5], rtol=1e-12)
    np.testing.assert_array_equal(r.slowest_joint, [0, 1])
    np.testing.assert_array_equal(r.blend_limited, [False, False])
    np.testing.assert_allclose(r.via_times, [0.2, 2.2, 3.7], rtol=1e-12)
    np.testing.assert_allclose(r.t_acc, [0.4, 0.4, 0.4])
    assert r.t.shape == (40,) and r.q.shape == r.qd.shape == r.qdd.shape == (40, 2)
    np.testing.assert_allclose(r.t, np.arange(40) * 0.1, rtol=1e-12)
    np.testing.assert_allclose(r.segment_velocity, [[0.5, 0.25], [0.0, 1.0]])
    # hand values: q(0.1) = v1 u^2 / (2 t_acc) = (0.5, 0.25) 0.01 / 0.8
    np.testing.assert_allclose(r.q[1], [0.00625, 0.003125], rtol=1e-12)
    # mid-segment 1 (t = 1.2): on the straight line through the via points, q = v1 (t - 0.2)
    np.testing.assert_allclose(r.q[12], [0.5, 0.25], rtol=1e-12)
    # at the via time 2.2 s the blend passes (v2 - v1) t_acc / 8 = (-0.025, 0.0375) from (1, 0.5)
    np.testing.assert_allclose(r.q[22], [0.975, 0.5375], rtol=1e-12)
    np.testing.assert_allclose(r.via_offset[1], [-0.025, 0.0375], rtol=1e-12)
    # blend accelerations: (v_{k+1} - v_k) / t_acc
    np.testing.assert_allclose(r.qdd[0], [1.25, 0.625])
    np.testing.assert_allclose(r.qdd[21], [-1.25, 1.875])
    np.testing.assert_allclose(r.qdd[36], [0.0, -2.5])
    np.testing.assert_array_equal(r.qdd[[5, 19, 24, 34, 39]], 0.0)
    np.testing.assert_array_equal(r.q[[0, -1]], [[0, 0], [1, 2]])


def test_via_points_rounding_to_the_sample_step():
    # 1.234 s at the speed limit -> 1.3 s on a 0.1 s grid; t_acc 0.25 -> 0.4 (a multiple of 2 dt)
    r = via_points([[0.0], [1.234]], dt=0.1, qd_max=1.0, t_acc=0.25)
    np.testing.assert_allclose(r.segment_durations, [1.3], rtol=1e-12)
    np.testing.assert_allclose(r.t_acc, [0.4, 0.4])
    np.testing.assert_allclose(r.via_times, [0.2, 1.5])
    np.testing.assert_allclose(r.t[-1], 1.7)
    np.testing.assert_allclose(r.segment_velocity, [[1.234 / 1.3]])
    # durations that are whole steps up to round-off are not stretched by one more step
    r = via_points([[0.0], [0.3], [0.9]], dt=0.1, qd_max=0.1 / 0.1 * 0.3 / 0.3, t_acc=0.2)
    np.testing.assert_allclose(r.segment_durations, [0.3, 0.6], rtol=1e-12)


def test_via_points_short_segment_is_lengthened_for_its_blends():
    # 0.05 at 1 per s takes 0.05 s, but blends of 0.4 s and 0.2 s at its two ends need 0.3 s
    r = via_points([[0.0, 0.0], [1.0, 0.0], [1.05, 0.0]], dt=0.01, qd_max=[1.0, 1.0], t_acc=[0.4, 0.4, 0.2])
    np.testing.assert_allclose(r.segment_durations, [1.0, 0.3], rtol=1e-12)
    np.testing.assert_array_equal(r.blend_limited, [False, True])
    np.testing.assert_allclose(r.t_acc, [0.4, 0.4, 0.2])
    np.testing.assert_allclose(r.via_times, [0.2, 1.2, 1.5])
    np.testing.assert_allclose(r.t[-1], 1.6)
    assert np.abs(r.qd).max() <= 1.0 + 1e-12


def _check_via_trajectory(r, qd_max):
    t, q, qd, qdd = r.t, r.q, r.qd, r.qdd
    dt = r.dt
    n = q.shape[1]
    # boundary conditions: start and end exactly, at rest
    np.testing.assert_array_equal(q[0], r.points[0])
    np.testing.assert_array_equal(q[-1], r.points[-1])
    np.testing.assert_array_equal(qd[[0, -1]], 0)
    np.testing.assert_allclose(np.diff(t), dt, rtol=1e-9)
    # speed limits, and each segment not stretched for its blends has its slowest joint at the limit
    assert (np.abs(qd) <= qd_max * (1 + 1e-12)).all()
    v = r.segment_velocity
    assert (np.abs(v) <= qd_max * (1 + 1e-12)).all()
    for k in np.flatnonzero(~r.blend_limited):
        j = r.slowest_joint[k]
        exact = np.abs(r.points[k + 1, j] - r.points[k, j]) / qd_max[j]
        assert exact <= r.segment_durations[k] < exact + dt * (1 + 1e-9)
    np.testing.assert_allclose(np.diff(r.via_times), r.segment_durations, rtol=1e-12)
    np.testing.assert_allclose(r.t[-1], r.via_times[-1] + r.t_acc[-1] / 2, rtol=1e-12)
    # acceleration piecewise constant: (v_{k+1} - v_k) / t_acc_k inside blend k, zero elsewhere
    vv = np.vstack([np.zeros((1, n)), v, np.zeros((1, n))])
    expect = np.zeros_like(qdd)
    for k in range(len(r.via_times)):
        inside = (t >= r.via_times[k] - r.t_acc[k] / 2 - dt / 2) & (t < r.via_times[k] + r.t_acc[k] / 2 - dt / 2)
        expect[inside] += (vv[k + 1] - vv[k]) / r.t_acc[k]
    np.testing.assert_allclose(qdd, expect, rtol=1e-9, atol=1e-12)
    # between blends, exactly on the straight line through the via points
    for k in range(len(r.segment_durations)):
        lo = r.via_times[k] + r.t_acc[k] / 2
        hi = r.via_times[k + 1] - r.t_acc[k + 1] / 2
        sel = (t >= lo - 1e-9) & (t <= hi + 1e-9)
        line = r.points[k] + v[k] * (t[sel] - r.via_times[k])[:, None]
        np.testing.assert_allclose(q[sel], line, atol=1e-12)
    # the blend passes via_offset from each via point at its via time
    k_via = np.rint(r.via_times / dt).astype(int)
    np.testing.assert_allclose(q[k_via] - r.points, r.via_offset, atol=1e-12)
    # continuity and derivative consistency (piecewise quadratic q, piecewise linear qd)
    amax = np.abs(qdd).max(axis=0)
    assert (np.abs(np.diff(q, axis=0)) <= np.abs(qd).max(axis=0) * dt * (1 + 1e-9) + 1e-14).all()
    assert (np.abs(np.diff(qd, axis=0)) <= amax * dt * (1 + 1e-9) + 1e-14).all()
    # blends start and end on samples, so each interval lies in one piece: exact differences
    np.testing.assert_allclose(np.diff(q, axis=0), (qd[1:] + qd[:-1]) / 2 * dt, atol=1e-12)
    np.testing.assert_allclose(np.diff(qd, axis=0), qdd[:-1] * dt, atol=1e-12)


@pytest.mark.parametrize("seed", range(15))
def test_via_points_random(seed):
    rng = np.random.default_rng(400 + seed)
    n, m = int(rng.integers(1, 6)), int(rng.integers(1, 6))
    vias = rng.uniform(-2, 2, (m + 1, n))
    if seed % 3 == 0:
        vias[2 % (m + 1)] = vias[1 % (m + 1)]  # a repeated point: a segment without motion
    qd_max = rng.uniform(0.3, 3, n)
    dt = float(rng.choice([0.001, 0.01, 0.02, 0.05]))
    t_acc = rng.uniform(0.0, 0.6, m + 1) + 1e-3 if seed % 2 else float(rng.uniform(0.01, 0.5))
    r = via_points(vias, dt, qd_max, t_acc)
    _check_via_trajectory(r, qd_max)
    # the same with an explicit start
    r2 = via_points(vias[1:], dt, qd_max, t_acc, q0=vias[0])
    np.testing.assert_allclose(r2.q, r.q)


def test_via_points_scalar_and_infinite_limits():
    r = via_points([[0, 0], [1, 0.5], [0, 1]], dt=0.01, qd_max=0.5, t_acc=0.1)
    np.testing.assert_allclose(r.segment_durations, [2.0, 2.0])
    # no limit on joint 2: only joint 1 sets the time; a segment moving only joint 2 takes the blend time
    r = via_points([[0, 0], [1, 5], [1, 6]], dt=0.01, qd_max=[0.5, np.inf], t_acc=0.1)
    np.testing.assert_allclose(r.segment_durations, [2.0, 0.1])
    np.testing.assert_array_equal(r.blend_limited, [False, True])
    _check_via_trajectory(r, np.array([0.5, np.inf]))


def test_via_points_tutorial_robot_speed_limits():
    robot = scara_sym.load()  # the committed default robot: no derivation
    limits = np.array([j.motor.joint_speed_limit for j in robot.spec.joints])
    vias = [[np.pi / 2, 0, 0.05, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], [0, 0, 0.2, 0]]
    r = via_points(vias, dt=0.01, qd_max=limits, t_acc=0.2, q0=[0, 0, 0, 0])
    _check_via_trajectory(r, limits)
    tau = robot.inverse_dynamics(r.q, r.qd, r.qdd)
    assert tau.shape == r.q.shape and np.isfinite(tau).all()


@pytest.mark.parametrize("args, kwargs, words", [
    (([1, 2], 0.1, 1, 0.2), {}, ["'vias'", "2-D array", "(2,)", "[[...]]"]),
    (([[0, 1]], 0.1, 1, 0.2), {}, ["at least one more point", "1 point", "q0"]),
    (([[0, 1], [1, np.nan]], 0.1, 1, 0.2), {}, ["'vias'", "not finite", "row 1, joint 2", "nan"]),
    (([["a", 1]], 0.1, 1, 0.2), {}, ["'vias'", "numbers"]),
    (([[0, 1], [1, 1]], 0.1, 1, 0.2), dict(q0=[0, 0, 0]), ["'q0'", "3 elements", "each row of 'vias' has 2"]),
    (([[0, 1], [1, 1]], 0.0, 1, 0.2), {}, ["'dt'", "positive", "0.0"]),
    (([[0, 1], [1, 1]], np.nan, 1, 0.2), {}, ["'dt'", "positive finite"]),
    (([[0, 1], [1, 1]], [0.1, 0.2], 1, 0.2), {}, ["'dt'", "one positive number"]),
    (([[0, 1], [1, 1]], 0.1, [1, 0], 0.2), {}, ["'qd_max'", "joint 2 has 0.0", "inf for no limit"]),
    (([[0, 1], [1, 1]], 0.1, [-1, 1], 0.2), {}, ["'qd_max'", "joint 1 has -1.0"]),
    (([[0, 1], [1, 1]], 0.1, [1, np.nan], 0.2), {}, ["'qd_max'", "joint 2 has nan"]),
    (([[0, 1], [1, 1]], 0.1, [1, 1, 1], 0.2), {}, ["'qd_max'", "vector of 2 (one per joint)", "(3,)"]),
    (([[0, 1], [1, 1]], 0.1, 1, 0.0), {}, ["'t_acc'", "positive and finite", "point 1 has 0.0"]),
    (([[0, 1], [1, 1]], 0.1, 1, [0.2, 0.2, 0.2]), {}, ["'t_acc'", "vector of 2 (one per point)"]),
    (([[0, 1], [1, 1]], 0.1, 1, [0.2, np.inf]), {}, ["'t_acc'", "point 2 has inf"]),
    (([[0, 0], [1000, 0]], 1e-6, 1, 0.2), {}, ["1e-06", "samples", "larger dt"]),
])
def test_via_points_errors(args, kwargs, words):
    _raises_naming(via_points, args, kwargs, words)
