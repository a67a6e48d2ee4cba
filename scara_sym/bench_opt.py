"""How fast the trajectory optimiser is (`scara-sym bench-opt`): the documented module name of
scara_sym.bench.optimisation, where the measurement lives (see there).

    python -m scara_sym.bench_opt                         # N = 50, 100, 200, both transcriptions
    python -m scara_sym.bench_opt --N 50 100 --method shooting --repeat 3
    python -m scara_sym.bench_opt --json out.json
"""
from __future__ import annotations

import sys

from .bench.optimisation import Q0, Q1, format_table, main, measure

__all__ = ["measure", "format_table", "main", "Q0", "Q1"]

if __name__ == "__main__":
    sys.exit(main())
