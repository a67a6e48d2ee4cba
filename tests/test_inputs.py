"""Bad numeric input gets a clear error, never a silent NaN; shapes follow docs/conventions.md."""
from __future__ import annotations

import numpy as np
import pytest

import scara_sym


@pytest.fixture(scope="module")
def scara():
    return scara_sym.load()


def test_lists_and_arrays_give_float64_arrays(scara):
    T = scara.fk([0, 0, 0, 0])
    assert isinstance(T, np.ndarray) and T.dtype == np.float64 and T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, 3], [0.45, 0.0, 0.4], atol=1e-15)
    assert isinstance(scara.kinetic_energy([0] * 4, [0] * 4), float)


@pytest.mark.parametrize("bad, shape", [([0, 0, 0], "(3,)"), ([[0, 0, 0]], "(1, 3)"), (np.zeros((2, 2, 4)), "(2, 2, 4)")])
def test_wrong_shape_names_the_argument(scara, bad, shape):
    with pytest.raises(scara_sym.InputError, match=r"argument 'q' must have shape \(4,\) or \(N, 4\), got shape " + shape.replace("(", r"\(").replace(")", r"\)")):
        scara.mass_matrix(bad)


def test_scalar_is_not_broadcast(scara):
    with pytest.raises(scara_sym.InputError, match="'q'"):
        scara.fk(0.5)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_input_is_named(scara, value):
    qd = [0.0, value, 0.0, 0.0]
    with pytest.raises(scara_sym.InputError, match=r"argument 'qd' is not finite at element 1"):
        scara.inverse_dynamics([0, 0, 0, 0], qd, [0, 0, 0, 0])


def test_non_finite_input_in_a_batch_names_the_sample(scara):
    q = np.zeros((10, 4))
    q[7, 2] = np.nan
    with pytest.raises(scara_sym.InputError, match=r"argument 'q' is not finite at sample 7, element 2"):
        scara.gravity_torque(q)


def test_batch_sizes_must_agree(scara):
    with pytest.raises(scara_sym.InputError, match="disagree on N"):
        scara.inverse_dynamics(np.zeros((3, 4)), np.zeros((2, 4)), np.zeros((3, 4)))


def test_one_configuration_broadcasts_against_a_batch(scara):
    q = np.zeros((5, 4))
    tau = scara.inverse_dynamics(q, [0.1, 0, 0, 0], np.zeros((5, 4)))
    assert tau.shape == (5, 4)
    np.testing.assert_allclose(tau, np.broadcast_to(scara.inverse_dynamics(q[0], [0.1, 0, 0, 0], [0] * 4), (5, 4)))


def test_empty_batch(scara):
    assert scara.inverse_dynamics(np.zeros((0, 4)), np.zeros((0, 4)), np.zeros((0, 4))).shape == (0, 4)
    assert scara.fk(np.zeros((0, 4))).shape == (0, 4, 4)


def test_wrong_number_of_arguments(scara):
    with pytest.raises(TypeError):
        scara.inverse_dynamics([0] * 4, [0] * 4)
    with pytest.raises(scara_sym.InputError, match="expected 3 arguments"):
        scara.calls["inverse_dynamics"]([0] * 4)


def test_errors_share_one_base_class():
    for cls in (scara_sym.RobotFileError, scara_sym.DerivationError, scara_sym.GeneratedCodeError,
                scara_sym.InputError, scara_sym.UnreachableError):
        assert issubclass(cls, scara_sym.ScaraSymError)


def test_nan_in_an_input_the_result_does_not_depend_on_is_refused(scara):
    # the SCARA's torques do not depend on q1 (its axis is vertical): a check of the result alone
    # would let this NaN through
    q = np.array([0.3, -0.7, 0.12, 1.1])
    z = np.zeros(4)
    assert np.array_equal(scara.inverse_dynamics(q, z, z), scara.inverse_dynamics(q + [1.0, 0, 0, 0], z, z))
    bad = q.copy()
    bad[0] = np.nan
    with pytest.raises(scara_sym.InputError, match=r"inverse_dynamics: argument 'q' is not finite at element 0"):
        scara.inverse_dynamics(bad, z, z)
    Q = np.tile(q, (50, 1))
    Q[31, 0] = np.inf
    with pytest.raises(scara_sym.InputError, match=r"argument 'q' is not finite at sample 31, element 0"):
        scara.inverse_dynamics(Q, np.zeros((50, 4)), np.zeros((50, 4)))


ARGS = {"fk": "q", "link_frames": "q", "jacobian": "q", "mass_matrix": "q", "coriolis": "q qd",
        "gravity_torque": "q", "friction_torque": "qd", "inverse_dynamics": "q qd qdd",
        "forward_dynamics": "q qd tau", "kinetic_energy": "q qd", "potential_energy": "q"}


@pytest.mark.parametrize("method", list(ARGS))
def test_every_non_finite_input_element_is_named(scara, method):
    names = ARGS[method].split()
    good = [np.array([0.3, -0.7, 0.12, 1.1]) for _ in names]
    for i, name in enumerate(names):
        for e in range(4):
            for value in (np.nan, np.inf, -np.inf):
                args = [a.copy() for a in good]
                args[i][e] = value
                with pytest.raises(scara_sym.InputError, match=rf"argument '{name}' is not finite at element {e}"):
                    getattr(scara, method)(*args)


def test_huge_finite_inputs_are_no_error(scara):
    # every number finite, their sum of magnitudes not: the exact check clears it
    q = np.array([0.3, -0.7, 1.5e308, 1.1])
    T = scara.fk(q)
    assert np.isfinite(T).all()
    Q = np.tile(q, (3, 1))
    np.testing.assert_array_equal(scara.fk(Q)[1], T)
