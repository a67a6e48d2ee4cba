"""`scara-sym excite` and `scara-sym identify` end to end on small files: the excitation written,
"measured" by a perturbed true robot, identified into a robot file that loads, derives and predicts
the true robot's torques; bad input as one-line errors."""
from __future__ import annotations

import numpy as np
import pytest

import scara_sym
from scara_sym.cli import main
from scara_sym.identify import write_log

from test_identify import measure, perturbed_truth, tutorial

ROBOT = "scara_tutorial"  # the shipped robot by name (its committed generated/ code); IDENTIFIED.toml is derived


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli")
    assert main(["excite", ROBOT, "-o", str(d / "exc.csv"), "--duration", "6", "--harmonics", "3",
                 "--rate", "200", "--max-iter", "10"]) == 0
    return d


def excitation(d):
    import csv

    with open(d / "exc.csv") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    col = {h: k for k, h in enumerate(header)}
    pick = lambda kind: data[:, [col[f"{kind}{j}"] for j in range(1, 5)]]  # noqa: E731
    return header, data[:, col["t"]], pick("q"), pick("qd"), pick("qdd")


def test_excite_writes_the_trajectory_and_a_plot(files, capsys):
    d = files
    header, t, q, qd, qdd = excitation(d)
    assert header == ["t", *(f"{k}{j}" for k in ("q", "qd", "qdd") for j in range(1, 5))]
    assert t.shape[0] == 6 * 200 + 1 and np.abs(qd[[0, -1]]).max() < 1e-12
    assert (d / "exc.png").stat().st_size > 0


def test_identify_end_to_end(files, capsys):
    d = files
    _, t, q, qd, qdd = excitation(d)
    true = perturbed_truth(tutorial())
    rng = np.random.default_rng(3)
    qm, taum, sigma, _ = measure(true, t, q, qd, qdd, rng)
    write_log(d / "DATA.csv", t, qm, tau=taum)
    qv, qdv, qddv = q[::-1].copy(), -qd[::-1], qdd[::-1].copy()  # the excitation backwards: another motion
    qvm, tauvm, _, tau_true = measure(true, t, qv, qdv, qddv, rng)
    write_log(d / "VAL.csv", t, qvm, tau=tauvm)
    out = d / "IDENTIFIED.toml"
    rc = main(["identify", ROBOT, str(d / "DATA.csv"), "-o", str(out), "--validate", str(d / "VAL.csv"),
               "--report", str(d / "rep")])
    printed = capsys.readouterr().out
    assert rc == 0, printed
    assert "base parameter" in printed and "validation log" in printed
    assert all((d / "rep" / f).stat().st_size > 0 for f in ("report.txt", "base_parameters.csv", "torques.png"))
    # the identified file loads and derives (a fresh derivation) and predicts the true robot's torques
    identified = scara_sym.load(out, progress=lambda m: None, backend="interpreted")
    assert identified.name == "scara_tutorial_identified"
    err = identified.inverse_dynamics(qv, qdv, qddv) - tau_true
    rel = np.sqrt(np.mean(err ** 2, axis=0)) / np.sqrt(np.mean(tau_true ** 2, axis=0))
    assert np.all(rel < 0.01), rel
    # a second run does not replace the file it may not have written, without --force
    rc = main(["identify", ROBOT, str(d / "DATA.csv"), "-o", str(out)])
    assert rc == 2 and "--force" in capsys.readouterr().err


def test_bad_data_is_a_one_line_error(files, tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q1,q2,q3,q4,tau1,tau2,tau3\n" + "0,0,0,0,0,0,0,0\n" * 12)
    rc = main(["identify", ROBOT, str(bad), "-o", str(tmp_path / "x.toml")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1
    assert "bad.csv, line 1: missing column 'tau4'" in err
    assert not (tmp_path / "x.toml").exists()


@pytest.mark.slow
def test_bench_identify_prints_the_ratios_and_the_whole_identification(tmp_path, capsys):
    pytest.importorskip("pinocchio")
    out = tmp_path / "b.json"
    assert main(["bench-identify", "--samples", "100", "--repeat", "1", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "regressor, batch of 100" in text and "whole identification of a 20 s log at 500 Hz" in text
    import json

    res = json.loads(out.read_text())
    assert set(res["batch_us_per_sample"]) == {"scara-sym", "scara-sym base", "pinocchio"}
    assert res["identification"]["samples"] == 10001 and max(res["identification"]["relative_rms"]) < 0.05
