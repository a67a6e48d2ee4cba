"""How fast a closed-loop simulation is (`scara-sym bench-sim`): the documented module name of
scara_sym.bench.simulation, where the measurement lives (see there).

    python -m scara_sym.bench_sim                  # 5 s of PD at 1 ms: 5,000 RK4 steps (about 5 s)
    python -m scara_sym.bench_sim --quick          # fewer repeats
    python -m scara_sym.bench_sim --json out.json  # also save the results
"""
from __future__ import annotations

import sys

from .bench.simulation import KD, KP, Q_DES, format_report, main, measure, pinocchio_loop

__all__ = ["measure", "format_report", "pinocchio_loop", "main", "KP", "KD", "Q_DES"]

if __name__ == "__main__":
    sys.exit(main())
