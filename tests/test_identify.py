"""Identification (issue 12): recovery of a known true robot from simulated, noisy, quantised data;
the consistent estimate against the semidefinite programme of a conic solver; the excitation.

The "measurements": a perturbed true robot (other masses and friction, a 1 kg payload through
Robot.with_payload) driven along the excitation, its torques from its own inverse dynamics plus
Gaussian noise, its positions quantised like an encoder; the identification sees only those."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import scara_sym
from scara_sym import identify as I

NOISE = 0.01  # torque noise std, as a fraction of each joint's peak torque
ENCODER = 2 * np.pi / 2 ** 16  # position quantum [rad, or m for the prismatic joint]


def tutorial():
    """The tutorial's SCARA (the committed generated/ code, with the regressor Functions)."""
    return scara_sym.load()


def perturbed_truth(nominal):
    p = nominal.params.copy()
    names = nominal.param_names

    def setp(k, v):
        p[names.index(k)] = v

    for k, v in (("m_1", 2.3), ("m_2", 1.3), ("m_3", 0.9), ("m_4", 0.35), ("rx_2", 0.14), ("Izz_2", 0.007)):
        setp(k, v)
    for j in range(1, nominal.n + 1):
        setp(f"B_{j}", 1.6 * p[names.index(f"B_{j}")])
        setp(f"Tc_pos_{j}", 0.02 / j)
        setp(f"Tc_neg_{j}", -0.015 / j)
    return nominal.with_params(p).with_payload(1.0, (0.0, 0.0, 0.03), (1e-3, 1e-3, 5e-4, 0, 0, 0))


def measure(true, t, q, qd, qdd, rng):
    tau = true.inverse_dynamics(q, qd, qdd)
    sigma = NOISE * np.abs(tau).max(axis=0)
    return np.round(q / ENCODER) * ENCODER, tau + sigma * rng.standard_normal(tau.shape), sigma, tau


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    nominal = tutorial()
    exc = I.design_excitation(nominal, duration=8.0, harmonics=4, rate=250.0, max_iter=15)
    true = perturbed_truth(nominal)
    rng = np.random.default_rng(7)
    d = tmp_path_factory.mktemp("identify")
    qm, taum, sigma, _ = measure(true, exc.t, exc.q, exc.qd, exc.qdd, rng)
    I.write_log(d / "data.csv", exc.t, qm, tau=taum)
    # validation: another trajectory (the random start, other coefficients)
    qv, qdv, qddv = I.fourier(exc.t, *exc.random, exc.base_frequency)
    qvm, tauvm, sigma_val, tauv_true = measure(true, exc.t, qv, qdv, qddv, rng)
    I.write_log(d / "val.csv", exc.t, qvm, tau=tauvm)
    ident = I.identify(nominal, d / "data.csv", validate=d / "val.csv")
    return dict(nominal=nominal, true=true, exc=exc, ident=ident, sigma=sigma, sigma_val=sigma_val, folder=d,
                val=(qv, qdv, qddv, tauv_true))


def test_recovers_the_true_base_parameters_within_3_std(setup):
    ident, true, nominal = setup["ident"], setup["true"], setup["nominal"]
    truth = nominal.base_parameters.values(true.standard_parameters())
    est = ident.estimate
    z = (est.values - truth) / est.std
    assert np.all(np.abs(z) < 3.0), dict(zip(est.names, np.round(z, 2)))
    # the data move the estimate: the robot file's values are far off in std units for the perturbed ones
    assert np.max(np.abs((est.prior - truth) / est.std)) > 50
    # the noise estimate per joint is the noise that was added
    assert np.allclose(est.sigma, setup["sigma"], rtol=0.1)


def test_validation_error_is_the_noise_level(setup):
    ident = setup["ident"]
    sigma = setup["sigma_val"]  # the noise added to the validation log's torques
    rms, rel = ident.errors["validation"]["consistent"]
    assert np.all(rms < 1.2 * sigma) and np.all(rms > 0.8 * sigma), (rms, sigma)
    nominal_rms, _ = ident.errors["validation"]["nominal"]
    assert np.all(nominal_rms > 3 * sigma)
    # against the true robot's noise-free torques, the identified robot is far better than the noise
    q, qd, qdd, tau_true = setup["val"]
    identified = setup["nominal"].with_params(list(ident.spec.params()))
    err = identified.inverse_dynamics(q, qd, qdd) - tau_true
    assert np.all(np.sqrt(np.mean(err ** 2, axis=0)) < 0.3 * sigma)


def test_identified_spec_is_physical_and_round_trips(setup, tmp_path):
    ident = setup["ident"]
    text = ident.write(tmp_path / "IDENTIFIED.toml")
    back = scara_sym.spec.read_robot(tmp_path / "IDENTIFIED.toml")
    assert back.params() == ident.spec.params() and back.name == "scara_tutorial_identified"
    assert "identified by scara-sym" in back.description and text.startswith("# Identified robot file")
    K = setup["nominal"].base_parameters.matrix
    from scara_sym.parameters import standard_parameters

    assert np.allclose(K @ standard_parameters(back), ident.consistent.base, rtol=1e-12, atol=1e-12)


def test_consistent_estimate_matches_the_sdp(setup):
    pytest.importorskip("cvxpy")
    nominal, est = setup["nominal"], setup["ident"].estimate
    names = list(est.names)
    # an estimate the physical set excludes (negative friction and rotor inertia), and the real one
    v = est.values.copy()
    for k, nm in enumerate(names):
        if nm.startswith(("Fc", "Fv")):
            v[k] = -abs(v[k])
    for e in (est, dataclasses.replace(est, values=v)):
        c = I.consistent_parameters(nominal, e)
        p, f_sdp = I.sdp_reference(nominal, e)
        assert c.objective == pytest.approx(f_sdp, rel=1e-6)
        dist = np.abs(nominal.base_parameters.matrix @ p - c.base) / e.std
        assert dist.max() < 1e-2, dist
        scara_sym.parameters.spec_from_standard(nominal.spec, c.pi)  # physical (raises otherwise)


def test_excitation_is_at_rest_within_limits_and_better_conditioned(setup):
    exc, robot = setup["exc"], setup["nominal"]
    assert np.abs(exc.qd[[0, -1]]).max() < 1e-12 and np.abs(exc.qdd[[0, -1]]).max() < 1e-9
    assert np.allclose(exc.q[0], exc.q[-1], atol=1e-12)
    assert all(v.amount == 0 for v in exc.violations.values()), exc.violations
    lim = scara_sym.optimize.Limits.of(robot)
    assert np.all(np.abs(exc.tau) <= lim.torque) and np.all(np.abs(exc.qd) <= lim.speed)
    assert exc.cond <= exc.cond_random * (1 + 1e-9)
    # the reported condition number is that of the stacked base regressor on the samples
    W = robot.base_regressor(exc.q, exc.qd, exc.qdd).reshape(-1, len(robot.base_parameters))
    assert exc.cond_raw == pytest.approx(np.linalg.cond(W), rel=1e-8)
    # the Fourier series' derivatives are the derivatives (central differences)
    h = exc.t[1] - exc.t[0]
    assert np.allclose(np.gradient(exc.q, h, axis=0)[1:-1], exc.qd[1:-1], atol=1e-3 * np.abs(exc.qd).max())


def test_identifiability_error_names_the_unexcited_parameters(setup):
    robot = setup["nominal"]
    exc = setup["exc"]
    q = exc.q.copy()
    q[:, 3] = 0.3  # joint 4 never moves
    qd, qdd = exc.qd.copy(), exc.qdd.copy()
    qd[:, 3] = qdd[:, 3] = 0.0
    tau = robot.inverse_dynamics(q, qd, qdd)
    with pytest.raises(I.IdentifiabilityError, match="do not excite the base parameter") as e:
        I.least_squares(robot, q, qd, qdd, tau, source="still.csv")
    assert "still.csv" in str(e.value) and "joint 4 0" in str(e.value)
    bp = robot.base_parameters
    for name in e.value.names:  # every one named involves joint 4's friction or rotor inertia
        k = bp.names.index(name)
        involved = [bp.standard_names[i] for i in np.flatnonzero(bp.matrix[k])]
        assert any(s.endswith("4") for s in involved), (name, involved)
    assert {"Fc", "Fv"} <= {bp.standard_names[i][:2] for nm in e.value.names
                            for i in np.flatnonzero(bp.matrix[bp.names.index(nm)])}


def test_report_and_plot(setup, tmp_path):
    from scara_sym.plots.identify import plot_identification

    ident = setup["ident"]
    text = I.report_text(ident)
    for name in ident.estimate.names:
        assert name in text
    assert "validation log" in text and "consistent" in text
    paths = I.write_report(ident, tmp_path / "rep")
    png = plot_identification(ident, tmp_path / "rep" / "torques.png")
    assert all(p.stat().st_size > 0 for p in [*paths, png])
    rows = (tmp_path / "rep" / "base_parameters.csv").read_text().splitlines()
    assert len(rows) == 1 + len(ident.estimate.names)


def test_excitation_keeps_out_of_a_zone_the_random_start_crosses(setup):
    robot = setup["nominal"]
    args = dict(duration=6.0, harmonics=3, rate=100.0)
    start = I.design_excitation(robot, max_iter=0, **args)  # the random start, unoptimised
    P0 = robot.fk(I.fourier(start.t, *start.random, start.base_frequency)[0])[:, :2, 3]
    (cx, cy), r = P0[len(P0) // 3], 0.03  # a zone on the start's path
    with pytest.raises(scara_sym.LimitError, match=r"no trajectory within every limit in 2 iterations.*keep-out zone"):
        I.design_excitation(robot, max_iter=2, keep_out=[(cx, cy, r)], **args)  # not enough to leave the zone
    exc = I.design_excitation(robot, max_iter=25, keep_out=[(cx, cy, r)], **args)
    assert np.allclose(exc.random[1], start.random[1])  # the same start
    P = robot.fk(exc.q)[:, :2, 3]
    assert np.hypot(P[:, 0] - cx, P[:, 1] - cy).min() >= r and exc.violations["keep-out"].amount == 0


def test_robot_file_text_from_outside_is_escaped():
    from scara_sym.identify import robot_toml
    from scara_sym.spec import parse_robot

    spec = scara_sym.load().spec
    nasty = 'log "x".csv\n[[joint]]\nname = "evil" \\ \u0007 \U0001F600 \x7f'
    text = robot_toml(spec, description=nasty, comments=["from " + nasty])
    back = parse_robot(text)
    assert back.description == nasty and back.n == spec.n and back.params() == spec.params()
    lines = text.splitlines()
    assert sum(line == "[[joint]]" for line in lines) == spec.n  # no table injected by the description or comment
    assert lines[0].startswith("# from log") and lines[1].startswith("name = ")  # the comment stayed one line


def test_samples_at_rest_never_enter_the_fit_even_with_no_threshold(setup):
    # the excitation starts and ends at rest; the SCARA's stroke regroups Fo3 with the weight it
    # carries (BaseParameters.needs_motion), which Y_b pi_b matches only while joint 3 moves: with
    # zero_speed=0 those samples must still be left out, so the noise-free truth is fitted exactly
    nominal, true, exc = setup["nominal"], setup["true"], setup["exc"]
    assert 3 in nominal.base_parameters.needs_motion
    qd = np.where(np.abs(exc.qd) < 1e-6, 0.0, exc.qd)  # the rest at both ends, as a log reads it
    assert np.sum(qd[:, 2] == 0) >= 2
    tau = true.inverse_dynamics(exc.q, qd, exc.qdd)
    est = I.least_squares(nominal, exc.q, qd, exc.qdd, tau, weighted=False, zero_speed=0.0)
    truth = nominal.base_parameters.values(true.standard_parameters())
    np.testing.assert_allclose(est.values, truth, rtol=1e-7, atol=1e-9)
