"""simulate's guards (issue 10, item 11): the memory a run needs is checked before anything is
allocated, a fixed-step dt beyond its scheme's stability limit warns, and a blown-up state is an
error, not finite nonsense."""
from __future__ import annotations

import math
import re
import subprocess
import sys
import textwrap
import time
import tracemalloc
import warnings

import numpy as np
import pytest

import scara_sym
from scara_sym import control
from scara_sym import simulate as sim
from scara_sym.errors import InputError
from scara_sym.simulate import JointLimitWarning, SimulationError, SimulationWarning, memory_needed, simulate

from conftest import KD, KP, Q_DES  # the tutorial's example 7 (SEED.md); fixture pd: its PD law


@pytest.fixture(scope="module")
def robot():
    return scara_sym.load()


def _limit(message: str) -> float:
    return float(re.search(r"largest stable dt is about ([0-9.e+-]+) s", message).group(1))


# -------------------------------------------------------------------------------------------------
# stability

def test_rk4_at_dt_1e3_warns_with_dt_and_limit_and_raises_instead_of_returning_nonsense(robot, pd):
    # today's result: q1 = -7e14 rad after one step, returned as if it were a motion
    with pytest.warns(SimulationWarning, match=r"dt = 1000 s is beyond the stability limit of the rk4 scheme.*"
                                               r"fastest eigenvalue is -1.968 \+/- 4.172i 1/s.*largest stable dt") as w:
        with pytest.raises(SimulationError, match=r"diverged: from sample 1 \(t = 1000 s\) on, joint 1 \(q1\) is at "
                                                  r"-7.17e\+14 rad.*largest stable dt is about"):
            simulate(robot, pd, np.zeros(4), np.zeros(4), 1e3, 1e3, method="rk4")
    limit = _limit(str(w[0].message))
    assert 0.3 < limit < 0.45
    # the limit is real: the example-7 motion stays bounded below it and grows past it
    for factor, grows in ((0.8, False), (1.25, True)):
        dt = round(limit * factor, 4)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                res = simulate(robot, pd, np.zeros(4), np.zeros(4), 200 * dt, dt, method="rk4",
                               joint_limits="ignore")
                peak = float(np.abs(res.q[-20:] - Q_DES).max())
            except SimulationError:
                peak = math.inf
        assert (peak > 10.0) is grows, (factor, dt, peak)


def test_the_tutorial_s_example_7_issues_no_simulation_warning(robot, pd):
    with warnings.catch_warnings():
        warnings.simplefilter("error", SimulationWarning)
        warnings.simplefilter("ignore", JointLimitWarning)  # q3 dips below 0 m: the tutorial's own finding
        for method in ("tutorial", "euler", "rk4"):
            res = simulate(robot, pd, np.zeros(4), np.zeros(4), 5.0, 0.01, method=method)
            assert res.n_samples == 501
    st = sim.step_stability(robot, pd, 0.01, "tutorial", np.zeros(4), np.zeros(4))
    assert st.stable and st.rho < 1


def _joint3_loop(robot, kp: float, c: float):
    """A PD on the prismatic joint 3 alone (the others free): a mass-spring-damper of mass
    m = m3 + m4 + Jm3 G3^2 (joint 3 carries links 3 and 4 and its motor's rotor; nothing else
    couples to it), stiffness kp and damping c = kd + B3 G3^2 (the motor's viscous friction)."""
    j3, j4 = robot.spec.joints[2], robot.spec.joints[3]
    m = j3.mass + j4.mass + j3.motor.Jm * j3.motor.G ** 2
    kd = c - j3.motor.B * j3.motor.G ** 2
    assert kd > 0 and c * c < 4 * kp * m  # underdamped
    return m, control.PD(np.diag([0, 0, kp, 0]), np.diag([0, 0, kd, 0]), [0, 0, 0.1, 0])


@pytest.mark.parametrize("method", ["euler", "tutorial"])
def test_the_warning_fires_exactly_where_the_closed_form_bound_of_a_mass_spring_damper_lies(robot, method):
    """x'' = -(k x + c x') / m, stepped with the force held: Euler's map I + h A has |eigenvalue| <= 1
    iff h <= c / k (|1 + h lambda|^2 = 1 - h c / m + h^2 k / m); the tutorial's map [[1 - h^2 k / 2m,
    h - h^2 c / 2m], [-h k / m, 1 - h c / m]] (trace 2 - h c / m - h^2 k / 2m, determinant
    1 - h c / m + h^2 k / 2m) satisfies Jury's conditions iff h < 2 c / k and h < 2 m / c."""
    kp, c = 1000.0, 10.0
    m, pd3 = _joint3_loop(robot, kp, c)
    bound = c / kp if method == "euler" else min(2 * c / kp, 2 * m / c)
    q0 = np.array([0.0, 0.0, 0.13, 0.0])
    st = sim.step_stability(robot, pd3, 1.5 * bound, method, q0, np.zeros(4))
    assert not st.stable and st.dt_limit == pytest.approx(bound, rel=1e-3)
    assert st.eigenvalue.real == pytest.approx(-c / (2 * m), rel=1e-9)
    assert abs(st.eigenvalue.imag) == pytest.approx(math.sqrt(kp / m - (c / (2 * m)) ** 2), rel=1e-9)
    steps = 3000
    amplitude = {}
    for factor in (0.97, 1.03):
        dt = bound * factor
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = simulate(robot, pd3, q0, np.zeros(4), steps * dt, dt, method=method, joint_limits="ignore")
        ours = [w for w in caught if issubclass(w.category, SimulationWarning)]
        assert bool(ours) is (factor > 1), (factor, [str(w.message) for w in ours])
        if ours:
            assert f"dt = {dt:g} s" in str(ours[0].message)
            assert _limit(str(ours[0].message)) == pytest.approx(bound, rel=1e-3)
        # the simulated motion agrees: the velocity's oscillation decays below the bound, grows above
        early, late = np.abs(res.qd[:300, 2]).max(), np.abs(res.qd[-300:, 2]).max()
        amplitude[factor] = late / early
        assert np.all(res.q[:, [0, 1, 3]] == 0)  # the free joints stay at rest
    assert amplitude[0.97] < 0.5 and amplitude[1.03] > 2, amplitude


def test_a_discrete_controller_too_slow_for_the_loop_is_told_to_raise_its_rate(robot, pd):
    with pytest.warns(SimulationWarning, match=r"one controller period \(100 steps\).*raise the Discrete "
                                               r"controller's rate"):
        try:
            simulate(robot, control.Discrete(pd, rate=1.0), np.zeros(4), np.zeros(4), 20.0, 0.01,
                     method="rk4", joint_limits="ignore")
        except SimulationError:
            pass
    with warnings.catch_warnings():
        warnings.simplefilter("error", SimulationWarning)
        warnings.simplefilter("ignore", JointLimitWarning)
        simulate(robot, control.Discrete(pd, rate=500.0), np.zeros(4), np.zeros(4), 0.5, 1e-3, method="rk4")


def test_wrapped_controllers_are_judged_by_the_law_inside(robot, pd):
    """A quantising Sensor and a Saturated torque have no local slope; the PD inside them sets the limit."""
    real = control.Saturated(control.Sensor(pd, counts=4096, q_noise=1e-5, seed=1), limits=1e6)
    st = sim.step_stability(robot, real, 1.0, "rk4", np.zeros(4), np.zeros(4))
    ref = sim.step_stability(robot, pd, 1.0, "rk4", np.zeros(4), np.zeros(4))
    assert not st.stable and st.dt_limit == ref.dt_limit and st.rho == ref.rho
    # no linearisation for a Python callable or the variable-step methods
    assert sim.step_stability(robot, lambda t, q, qd: -q, 1.0, "rk4", np.zeros(4), np.zeros(4)) is None
    assert sim.step_stability(robot, pd, 1.0, "cvodes", np.zeros(4), np.zeros(4)) is None


# -------------------------------------------------------------------------------------------------
# memory

def test_a_run_of_1e8_steps_is_refused_at_once_before_allocating(robot, pd):
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(InputError, match=r"t_final = 1e\+06 s at dt = 0.01 s is 100,000,000 steps, whose samples "
                                             r"need about 48 GB \(480 bytes a sample.*more than the limit of 1 GB "
                                             r"\(max_memory\); use a larger dt, a shorter t_final"):
            simulate(robot, pd, np.zeros(4), np.zeros(4), 1e6, 0.01, max_memory=1e9)
        # with the default limit (at most half the physical memory): 1e12 steps, 480 TB
        with pytest.raises(InputError, match=r"1,000,000,000,000 steps.*480 TB.*(physical|available)"):
            simulate(robot, pd, np.zeros(4), np.zeros(4), 1e10, 0.01)
        with pytest.raises(InputError, match=r"1,000,000,000,000 steps"):  # the Python-callable path too
            simulate(robot, lambda t, q, qd: -q, np.zeros(4), np.zeros(4), 1e10, 0.01)
        elapsed = time.perf_counter() - t0
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert elapsed < 2.0 and peak < 20e6, (elapsed, peak)
    with pytest.raises(InputError, match="max_memory must be a positive"):
        simulate(robot, pd, np.zeros(4), np.zeros(4), 0.1, 0.01, max_memory=0)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/status")
def test_the_memory_estimate_bounds_the_measured_peak_of_a_long_run():
    """200,000 rk4 steps in a fresh process: the peak resident memory the run adds (Linux's VmHWM,
    reset before the run) stays within memory_needed (111 MB; measured about 62 MB; one mapaccum
    over all the steps, as before the chunks, took about 560 MB)."""
    script = textwrap.dedent("""
        import math, warnings
        import numpy as np
        import scara_sym
        from scara_sym import control
        from scara_sym.simulate import simulate
        robot = scara_sym.load()
        pd = control.PD([80.0, 60.0, 50.0, 10.0], [15.0, 10.0, 8.0, 2.0], [math.pi / 4, math.pi / 6, 0.05, 0.0])
        warnings.simplefilter("ignore")
        simulate(robot, pd, np.zeros(4), np.zeros(4), 10.0, 1e-3, method="rk4")  # warm up: the same Functions
        def status(key):
            with open("/proc/self/status") as f:
                return next(int(line.split()[1]) * 1024 for line in f if line.startswith(key + ":"))
        with open("/proc/self/clear_refs", "w") as f:  # reset the peak (VmHWM) to the resident size now
            f.write("5")
        before = status("VmRSS")
        res = simulate(robot, pd, np.zeros(4), np.zeros(4), 200.0, 1e-3, method="rk4")
        print(status("VmHWM") - before, res.n_samples)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    grown, samples = (int(v) for v in out.stdout.split())
    assert samples == 200_001
    need = memory_needed(200_000, 4, nw=12, nz=0)
    assert 0.3 * need < grown <= need, (grown, need)


def test_a_chunked_run_gives_one_call_s_samples_bit_for_bit(robot, monkeypatch):
    """A stateful controller (PID) with hard stops: the state and the excursions carry across chunks."""
    pid = control.PID(KP, np.diag([20.0, 20.0, 20.0, 2.0]), KD, [1.0, 0.5, -0.05, 0.0])
    runs = []
    for chunk in (10 ** 6, 7):
        monkeypatch.setattr(sim, "CHUNK_STEPS", chunk)
        loop = sim.closed_loop(robot, pid, 0.01, 103, method="rk4", joint_limits="stop")
        assert loop.chunks == (1 if chunk > 103 else 15)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", JointLimitWarning)
            runs.append(simulate(robot, pid, np.zeros(4), np.zeros(4), 1.03, 0.01, method="rk4", joint_limits="stop"))
    a, b = runs
    for name in ("q", "qd", "qdd", "tau", "controller_state"):
        np.testing.assert_array_equal(getattr(b, name), getattr(a, name), err_msg=name)
    assert a.events and [str(e) for e in b.events] == [str(e) for e in a.events]
