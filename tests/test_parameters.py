"""scara_sym.parameters: the standard parameter vector pi, its inverse, and the physical checks."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from scara_sym.errors import InputError, RobotFileError, ScaraSymError
from scara_sym.parameters import (STANDARD_PARAMS, BaseParameters, spec_from_standard, standard_names,
                                  standard_parameters)
from scara_sym.spec import read_robot

from conftest import ROOT

FILES = [ROOT / "scara_sym" / "robots" / "scara_tutorial.toml", ROOT / "scara_sym" / "robots" / "puma560.toml",
         ROOT / "tests" / "robots" / "prrr_standard.toml", ROOT / "tests" / "robots" / "twisted_arm.toml"]


def _k(name: str) -> int:
    return STANDARD_PARAMS.index(name)


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_round_trip_spec_pi_spec(path):
    spec = read_robot(path)
    pi = standard_parameters(spec)
    assert pi.shape == (14 * spec.n,)
    back = spec_from_standard(spec, pi)
    for a, b in zip(spec.joints, back.joints):
        assert b.mass == pytest.approx(a.mass, rel=1e-14)
        np.testing.assert_allclose(b.com, a.com, atol=1e-14)
        np.testing.assert_allclose(b.inertia, a.inertia, atol=1e-13)
        assert b.motor.G == a.motor.G
        assert b.motor.Jm == pytest.approx(a.motor.Jm, rel=1e-13, abs=1e-300)
        assert b.motor.B == pytest.approx(a.motor.B, rel=1e-13, abs=1e-300)
        np.testing.assert_allclose(b.motor.Tc, a.motor.Tc, atol=1e-13)
    np.testing.assert_allclose(standard_parameters(back), pi, rtol=1e-13, atol=1e-14)


def test_values_by_hand_on_the_tutorial_link_2():
    """Link 2 of the tutorial: m 1.5, c = (0.125, 0, 0), I_c = diag(0.03, 0.03, 0.005), Jm 1e-3, G 100, B 1e-3."""
    spec = read_robot(FILES[0])
    pi = standard_parameters(spec)[14:28]
    m, c = 1.5, 0.125
    expect = {"m": m, "mx": m * c, "my": 0, "mz": 0, "Ixx": 0.03, "Iyy": 0.03 + m * c ** 2,
              "Izz": 0.005 + m * c ** 2, "Ixy": 0, "Ixz": 0, "Iyz": 0, "Ia": 100 ** 2 * 1e-3, "Fv": 100 ** 2 * 1e-3,
              "Fc": 0, "Fo": 0}
    for k, v in expect.items():
        assert pi[_k(k)] == pytest.approx(v, abs=1e-15), k


def test_asymmetric_coulomb_maps_exactly():
    """twisted_arm joint 2 has G = -80 and asymmetric Tc: |G| Tc_pos = Fc + Fo, |G| Tc_neg = Fo - Fc."""
    spec = read_robot(FILES[3])
    pi = standard_parameters(spec)
    for j, joint in enumerate(spec.joints):
        g = abs(joint.motor.G)
        Fc, Fo = pi[14 * j + _k("Fc")], pi[14 * j + _k("Fo")]
        assert Fc + Fo == pytest.approx(g * joint.motor.Tc[0], abs=1e-12)
        assert Fo - Fc == pytest.approx(g * joint.motor.Tc[1], abs=1e-12)
        assert Fc >= abs(Fo)
    assert any(pi[14 * j + _k("Fo")] != 0 for j in range(spec.n))  # the file really is asymmetric


def test_names():
    assert standard_names(2)[:4] == ("m1", "mx1", "my1", "mz1")
    assert standard_names(2)[14:16] == ("m2", "mx2")
    assert standard_names(1)[-4:] == ("Ia1", "Fv1", "Fc1", "Fo1")


@pytest.fixture(scope="module")
def tutorial():
    spec = read_robot(FILES[0])
    return spec, standard_parameters(spec)


@pytest.mark.parametrize("change, words", [
    ({"m": -1.0}, ["m2", "joint 2", "-1", "> 0"]),
    ({"Ia": -0.5}, ["Ia2", "joint 2", "-0.5", ">= 0"]),
    ({"Fv": -2.0}, ["Fv2", "joint 2", "-2"]),
    ({"Fc": 0.1, "Fo": 0.3}, ["Fc2", "|Fo2|", "0.3", "short by 0.2"]),
    ({"Izz": 100.0}, ["link 2", "triangle inequality"]),
    ({"Ixx": -1.0}, ["link 2", "positive definite"]),
])
def test_not_physical_is_a_clear_error(tutorial, change, words):
    spec, pi = tutorial
    bad = pi.copy()
    for k, v in change.items():
        bad[14 + _k(k)] = v
    with pytest.raises(RobotFileError) as e:
        spec_from_standard(spec, bad)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_first_moment_outside_the_inertia_is_not_physical(tutorial):
    """A centre of mass far from the origin with the same I_o leaves I_c - m (...) indefinite."""
    spec, pi = tutorial
    bad = pi.copy()
    bad[14 + _k("my")] = 3.0  # c_y = 2 m with I_o of a body near the origin
    with pytest.raises(RobotFileError, match="link 2 .*about its centre of mass"):
        spec_from_standard(spec, bad)


def test_bad_vectors(tutorial):
    spec, pi = tutorial
    with pytest.raises(InputError, match=r"shape \(56,\).*got shape \(55,\)"):
        spec_from_standard(spec, pi[:-1])
    bad = pi.copy()
    bad[17] = np.nan
    with pytest.raises(InputError, match=r"element 17 \(mz2 = nan\)"):
        spec_from_standard(spec, bad)
    assert issubclass(RobotFileError, ScaraSymError)


def test_spec_from_standard_changes_only_the_dynamics(tutorial):
    spec, pi = tutorial
    new = pi.copy()
    new[_k("m")] *= 2  # m1 doubled with the same first moment: the centre of mass halves
    out = spec_from_standard(spec, new)
    assert out.joints[0].mass == pytest.approx(4.0)
    np.testing.assert_allclose(out.joints[0].com, np.array(spec.joints[0].com) / 2, atol=1e-15)
    assert out.joints[0].alpha == spec.joints[0].alpha and out.gravity == spec.gravity
    assert out.joints[0].motor.peak_torque == spec.joints[0].motor.peak_torque
    # and with another gear ratio, the link-side Ia and Fv stay: Jm and B follow G
    geared = replace(spec, joints=(replace(spec.joints[0], motor=replace(spec.joints[0].motor, G=10.0)),
                                   *spec.joints[1:]))
    out = spec_from_standard(geared, pi)
    assert out.joints[0].motor.Jm == pytest.approx(pi[_k("Ia")] / 100)


def test_base_parameters_container():
    bp = BaseParameters(names=("a",), expressions=("m1 + m2",), latex=("m_1 + m_2",), matrix=np.array([[1.0, 1.0]]),
                        standard_names=("m1", "m2"), identifiable=np.array([True, True]))
    assert len(bp) == 1 and bp.values([2.0, 3.0]) == pytest.approx([5.0])
    assert bp.values(np.ones((3, 2))).shape == (3, 1)
    with pytest.raises(ValueError):
        bp.matrix[0, 0] = 2.0  # read-only
    with pytest.raises(InputError):
        bp.values([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="expected"):
        BaseParameters(names=("a", "b"), expressions=("m1",), latex=("m_1",), matrix=np.ones((1, 2)),
                       standard_names=("m1", "m2"), identifiable=np.ones(2, bool))
