"""The log reader (scara_sym.identify.data): the format, and a clear error for every bad file naming
the file, the line and the column; the derivative estimates against the exact ones."""
from __future__ import annotations

import numpy as np
import pytest

from scara_sym.identify import DataFileError, joint_derivatives, read_log, write_log
from scara_sym.identify.derivatives import default_cutoff

NAMES = ["q1", "q2", "q3", "q4"]


def fl(x) -> str:
    return repr(float(x))


def good_rows(N=20, n=4, dt=0.01):
    t = np.arange(N) * dt
    q = np.sin(np.outer(t, np.arange(1, n + 1)))
    tau = np.cos(np.outer(t, np.arange(1, n + 1)))
    return t, q, tau


def csv_text(header, rows):
    return "\n".join([",".join(header)] + [",".join(str(x) for x in r) for r in rows]) + "\n"


def base_table(N=20):
    t, q, tau = good_rows(N)
    header = ["t", *(f"q{j}" for j in range(1, 5)), *(f"tau{j}" for j in range(1, 5))]
    rows = [[fl(t[k]), *map(fl, q[k]), *map(fl, tau[k])] for k in range(N)]
    return header, rows


def read_text(tmp_path, text, name="DATA.csv", names=NAMES):
    p = tmp_path / name
    p.write_text(text)
    return read_log(p, names)


def test_reads_the_format_with_joint_names_extra_columns_and_derivatives(tmp_path):
    t, q, tau = good_rows()
    names = ["base", "shoulder", "lift", "wrist"]
    header = ["time_of_day", "t", *names, *(f"tau_{n}" for n in names), *(f"qd{j}" for j in range(1, 5))]
    rows = [["x", fl(t[k]), *map(fl, q[k]), *map(fl, tau[k]), *map(fl, 2 * q[k])] for k in range(len(t))]
    log = read_text(tmp_path, csv_text(header, rows), names=names)
    assert np.array_equal(log.t, t) and np.array_equal(log.q, q) and np.array_equal(log.tau, tau)
    assert np.array_equal(log.qd, 2 * q) and log.qdd is None and log.rate == pytest.approx(100.0)
    # the writer's output reads back exactly
    p = write_log(tmp_path / "w.csv", t, q, q, q, tau)
    back = read_log(p, 4)
    assert np.array_equal(back.q, q) and np.array_equal(back.qdd, q) and np.array_equal(back.tau, tau)


@pytest.mark.parametrize("edit, pattern", [
    (lambda h, r: (h[:3] + h[4:], [x[:3] + x[4:] for x in r]), r"DATA\.csv, line 1: missing column 'q3'"),
    (lambda h, r: (h[:-1], [x[:-1] for x in r]), r"DATA\.csv, line 1: missing column 'tau4'"),
    (lambda h, r: (["time", *h[1:]], r), r"DATA\.csv, line 1: missing column 't'"),
    (lambda h, r: (h, r[:5] + [r[5][:-1]] + r[6:]), r"DATA\.csv, line 7: 8 fields, but the header \(line 1\) names 9"),
    (lambda h, r: (h, r[:3] + [r[3][:2] + ["abc"] + r[3][3:]] + r[4:]),
     r"DATA\.csv, line 5, column 'q2': 'abc' is not a number"),
    (lambda h, r: (h, [x if k not in (9, 10, 11) else x[:7] + ["nan"] + x[8:] for k, x in enumerate(r)]),
     r"DATA\.csv, column 'tau3': NaN or infinite values on lines 11-13 \(3 of 20 rows\)"),
    (lambda h, r: (h, r[:8] + [[r[6][0]] + r[8][1:]] + r[9:]),
     r"DATA\.csv, line 10, column 't': t = 0\.06 is not greater than the previous sample's t = 0\.07 \(line 9\)"),
    (lambda h, r: (h, r[:12] + [[repr(0.1225)] + r[12][1:]] + r[13:]),
     r"DATA\.csv, line 14, column 't': the sample interval 0\.0125 s \(from line 13\) differs from the median 0\.01 s by 25 %"),
    (lambda h, r: (h + ["q1"], [x + ["0"] for x in r]), r"DATA\.csv, line 1: column 10 repeats the name 'q1' of column 2"),
    (lambda h, r: (h, r[:4]), r"DATA\.csv: 4 samples; at least 10 are needed"),
    (lambda h, r: (h + ["tau5"], [x + ["0"] for x in r]),
     r"DATA\.csv, line 1: column 10 is tau5, but the robot has 4 joints"),
])
def test_bad_files_name_file_line_and_column(tmp_path, edit, pattern):
    header, rows = edit(*base_table())
    with pytest.raises(DataFileError, match=pattern):
        read_text(tmp_path, csv_text(header, rows))


def test_unreadable_and_empty_files(tmp_path):
    with pytest.raises(DataFileError, match=r"nothere\.csv: cannot read the data file"):
        read_log(tmp_path / "nothere.csv", NAMES)
    with pytest.raises(DataFileError, match=r"empty\.csv: the file is empty"):
        read_text(tmp_path, "\n\n", name="empty.csv")
    (tmp_path / "bin.csv").write_bytes(b"t,q1\n\xff\xfe\n")
    with pytest.raises(DataFileError, match=r"bin\.csv: not UTF-8"):
        read_log(tmp_path / "bin.csv", ["q1"])


def test_derivatives_match_the_exact_ones_under_quantisation():
    rate = 500.0
    t = np.arange(0, 10, 1 / rate)
    w = 2 * np.pi * np.array([0.1, 0.3, 0.5])
    q = np.sin(np.outer(t, w))
    qd, qdd = np.cos(np.outer(t, w)) * w, -np.sin(np.outer(t, w)) * w ** 2
    quantum = 1e-4
    qm = np.round(q / quantum) * quantum
    fc = default_cutoff(rate, qm)
    assert 4.0 <= fc <= 6.0  # ten times the positions' band (0.5 Hz), far below rate / 10
    qf, v, a = joint_derivatives(t, qm)
    inner = slice(250, -250)  # away from the ends, where the periodic signal's odd padding is approximate
    assert np.abs(v - qd)[inner].max() < 2e-3 * np.abs(qd).max()
    assert np.abs(a - qdd)[inner].max() < 2e-2 * np.abs(qdd).max()
    # measured velocities: only qdd is estimated, from them
    _, v2, a2 = joint_derivatives(t, qm, qd=qd)
    assert np.abs(v2 - qd)[inner].max() < 1e-4 * np.abs(qd).max() and np.abs(a2 - qdd)[inner].max() < 1e-3 * np.abs(qdd).max()
