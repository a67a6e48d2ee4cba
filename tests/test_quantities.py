"""The table of quantities (derive/quantities.py) is the one list: every Function the derivation
produces has a row and every row a Function, with the row's input and output names and shapes,
for robots of 1, 3 and 4 joints; the Robot methods return the row's shapes; the readers (builders,
SIGNATURES, the embedded C, equations.md) refuse what the table does not know."""
from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import scara_sym
from scara_sym import DerivationError
from scara_sym.derive import c_writer, pipeline, quantities
from scara_sym.derive.robot_file import read_robot
from scara_sym.robot import Robot

ROOT = Path(__file__).resolve().parents[1]
#: the tutorial SCARA (closed-form IK), a pendulum (n = 1: 1x1 results keep their shapes), a planar
#: 3R arm (no closed form) and the standard-D-H PRRR (the SCARA family in another joint order)
ROBOTS = {
    "scara_tutorial": None,
    "one_joint": ROOT / "tests" / "robots" / "one_joint.toml",
    "planar3r": ROOT / "tests" / "robots" / "planar3r.toml",
    "prrr_standard": ROOT / "tests" / "robots" / "prrr_standard.toml",
}


@pytest.fixture(scope="module", params=list(ROBOTS))
def robot(request, robots):
    try:
        return robots[request.param]  # the session's robots (tests/conftest.py), derived once
    except KeyError:
        return scara_sym.load(ROBOTS[request.param], progress=lambda m: None)


def _rows(robot):
    return quantities.rows(closed_form_ik=robot.has_closed_form_ik)


def test_the_table_needs_neither_sympy_nor_casadi():
    code = ("import importlib.util, sys\n"
            f"spec = importlib.util.spec_from_file_location('quantities', {str(ROOT / 'derive' / 'quantities.py')!r})\n"
            "mod = sys.modules['quantities'] = importlib.util.module_from_spec(spec); spec.loader.exec_module(mod)\n"
            "print(len(mod.QUANTITIES), 'sympy' in sys.modules, 'casadi' in sys.modules, 'numpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout.split()
    assert out == [str(len(quantities.QUANTITIES)), "False", "False", "False"]


def test_rows_are_well_formed():
    names = [q.name for q in quantities.QUANTITIES]
    assert len(names) == len(set(names))
    for q in quantities.QUANTITIES:
        assert q.doc and q.formula and q.title, q.name
        for a in (*q.inputs, *q.outputs):
            assert not (a.kind and a.unit), (q.name, a.name)
            for d in a.shape:
                quantities.dimension(d, 3, 48, 20)  # every rule resolves
            assert not a.split or len(a.shape) == 3, (q.name, a.name)
    assert quantities.quantity("fk_p") is quantities.quantity("fk")
    with pytest.raises(KeyError, match="no quantity 'mystery'"):
        quantities.quantity("mystery")
    assert [quantities.dimension(d, 6, 93, 58) for d in (4, "n", "n+1", "14n", "10n+3", "p", "b")] == \
        [4, 6, 7, 84, 63, 93, 58]
    with pytest.raises(ValueError, match="count of base parameters"):
        quantities.dimension("b", 6, 93)
    for bad in ("n*2", "n-1", "m", "", 2.0):
        with pytest.raises(ValueError, match="not a dimension rule"):
            quantities.dimension(bad, 6)


def test_unit_kinds_are_the_spec_vocabulary():
    spec = read_robot(scara_sym.default_robot_file())
    for q in quantities.QUANTITIES:
        for a in (*q.inputs, *q.outputs):
            if a.kind:
                assert len(spec.units(a.kind)) == spec.n  # KeyError for a kind the spec does not know
    assert quantities.quantity("inverse_dynamics").outputs[0].units(spec) == "1: N m, 2: N m, 3: N, 4: N m"


def test_every_function_has_a_row_and_every_row_a_function(robot):
    expected = [q.name for q in _rows(robot)]
    assert list(robot.functions) == expected  # table order is the order of the module and the C files
    assert list(robot.parametric_functions) == expected
    assert list(robot.module.SIGNATURES) == expected
    assert ("ik" in expected) == robot.has_closed_form_ik


def test_functions_have_the_rows_names_and_shapes(robot):
    n, n_p, n_b = robot.n, len(robot.param_names), len(robot.base_parameters)
    for q in _rows(robot):
        for f, parametric in ((robot.functions[q.name], False), (robot.parametric_functions[q.name], True)):
            assert f.name() == q.name + (quantities.PARAMETRIC_SUFFIX if parametric else "")
            assert f.name_in() == q.input_names(n, parametric=parametric), f.name()
            assert f.name_out() == q.output_names(n), f.name()
            args = list(q.inputs) + ([quantities.PARAMETER] if parametric else [])
            want_in = [a.casadi_shape(n, n_p) for a in args for _ in a.names(n)]
            want_out = [a.casadi_shape(n, n_base=n_b) for a in q.outputs for _ in a.names(n)]
            assert [f.sparsity_in(i).shape for i in range(f.n_in())] == want_in, f.name()
            assert [f.sparsity_out(i).shape for i in range(f.n_out())] == want_out, f.name()


def test_signatures_of_the_module_are_the_rows(robot):
    for q in _rows(robot):
        ins, outs, builder, doc = robot.module.SIGNATURES[q.name]
        assert (ins, outs, builder, doc) == ([a.name for a in q.inputs], q.output_names(robot.n),
                                             q.name if q.builder else None, q.summary())


def _inputs(robot, q, rng, batch=None):
    lead = () if batch is None else (batch,)
    out = []
    for a in q.inputs:
        shape = lead + a.shape_for(robot.n)
        if a.name == "q":
            out.append(rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=shape))
        else:
            out.append(rng.standard_normal(shape))
    return out


def test_every_robot_method_returns_the_rows_shapes(robot):
    rng = np.random.default_rng(0)
    for q in quantities.methods():
        method = getattr(robot, q.name)
        (out,) = q.outputs
        one = method(*_inputs(robot, q, rng))
        shape = out.shape_for(robot.n, n_base=len(robot.base_parameters))
        assert np.shape(one) == shape, q.name
        if out.shape == ():
            assert isinstance(one, float), q.name
        many = method(*_inputs(robot, q, rng, batch=7))
        assert np.shape(many) == (7, *shape), q.name


def test_method_docstrings_carry_the_rows_equation():
    for q in quantities.methods():
        assert q.formula in " ".join(inspect.getdoc(getattr(Robot, q.name)).split()), q.name


def test_friction_reads_the_same_everywhere():
    formula = quantities.quantity("friction_torque").formula
    assert formula == "F(qd) = B G^2 qd + |G| Tc(sign qd)"  # what derive/dynamics.py implements
    folder = ROOT / "generated" / "scara_tutorial"
    for fn in ("scara_tutorial.py", "scara_tutorial_embedded.h", "equations.md"):
        text = " ".join((folder / fn).read_text().replace("#", " ").replace("*", " ").split())
        assert formula in text, fn
    for path in [*(ROOT / "derive").glob("*.py"), *(ROOT / "scara_sym").glob("*.py")]:
        assert "G^2 qd + G Tc" not in path.read_text(), path.name


@pytest.fixture(scope="module")
def derivation():
    return pipeline.derive(read_robot(scara_sym.default_robot_file()), progress=lambda m: None, check=False)


def test_builders_follow_the_table(derivation):
    names = [b.name for b in derivation.builders]
    assert names == [q.name for q in quantities.rows(closed_form_ik=True) if q.builder]
    for b in derivation.builders:
        q = quantities.quantity(b.name)
        assert b.doc == q.summary() and b.inputs == [a.name for a in q.inputs]
        assert [nm for nm, _ in b.outputs] == q.output_names(derivation.spec.n)


def test_a_closed_form_without_a_row_or_a_row_without_one_is_refused(derivation, monkeypatch):
    forms = derivation.closed_forms()
    monkeypatch.setattr(pipeline.Derivation, "closed_forms", lambda self: {**forms, "mystery": [forms["fk"][0]]})
    with pytest.raises(DerivationError, match=r"closed forms without a row \['mystery'\]"):
        derivation.builders
    less = {k: v for k, v in forms.items() if k != "coriolis"}
    monkeypatch.setattr(pipeline.Derivation, "closed_forms", lambda self: less)
    with pytest.raises(DerivationError, match=r"rows without a closed form \['coriolis'\]"):
        derivation.builders
    monkeypatch.setattr(pipeline.Derivation, "closed_forms", lambda self: {**forms, "gravity_torque": [forms["fk"][0]]})
    with pytest.raises(DerivationError, match="closed form of gravity_torque has outputs of shapes"):
        derivation.builders


def test_the_embedded_c_refuses_a_function_without_a_row(tmp_path):
    robot = scara_sym.load(backend="interpreted")
    x = ca.SX.sym("q", robot.n)
    funcs = {**robot.functions, "mystery": ca.Function("mystery", [x], [ca.sumsqr(x)], ["q"], ["s"])}
    banner = "# GENERATED FILE - DO NOT EDIT.\n"
    with pytest.raises(DerivationError, match="no quantity 'mystery' in the table"):
        c_writer.write_embedded_c(funcs, tmp_path, robot.name, banner, robot.spec)


def test_equations_list_every_function(robot):
    if robot.folder is None or not (robot.folder / "equations.md").is_file():
        pytest.skip("no equations.md beside this robot")
    text = (robot.folder / "equations.md").read_text()
    assert "## Functions" in text
    for q in _rows(robot):
        assert f"| `{q.name}` |" in text, q.name

