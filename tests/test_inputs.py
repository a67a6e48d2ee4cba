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
        scara._fast["inverse_dynamics"]([0] * 4)


def test_errors_share_one_base_class():
    for cls in (scara_sym.RobotFileError, scara_sym.DerivationError, scara_sym.GeneratedCodeError,
                scara_sym.InputError, scara_sym.UnreachableError):
        assert issubclass(cls, scara_sym.ScaraSymError)
