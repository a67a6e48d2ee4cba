"""timeit-style timing of zero-argument callables, interleaved so that a shared machine's slow
spells hit every callable of a row alike."""
from __future__ import annotations

import math
import timeit

__all__ = ["best_times"]

def _calibrate(timer: timeit.Timer, target_s: float) -> int:
    """Calls per loop so that one loop takes about `target_s` (from the fastest of three short
    trial loops, so that one hiccup does not shorten the loops; one call when a single call
    already takes `target_s`)."""
    number, trial = 1, max(target_s / 10.0, 1e-4)
    while (t := timer.timeit(number)) < trial:
        number *= 2 if t * 20 > trial else 10
    if number == 1 and t >= target_s:
        return 1
    per_call = min([t / number] + [timer.timeit(number) / number for _ in range(2)])
    return max(1, math.ceil(target_s / per_call))


def best_times(fns: dict, repeat: int, target_s: float, budget_s: float | None = None) -> dict:
    """name -> (seconds per call, calls per loop) for zero-argument callables, timeit-style: the
    best (min) over `repeat` repeats of the mean time per call over a loop of about `target_s`.
    The repeats of the callables are interleaved (round-robin), so that a slow spell of a shared
    machine hits them all alike and their ratios stay meaningful. budget_s: a callable whose
    `repeat` loops would take longer than this gets fewer repeats (at least three)."""
    timers, numbers, reps, best = {}, {}, {}, {}
    for name, fn in fns.items():
        fn()  # warm up (first-call caches)
        timers[name] = timeit.Timer(fn)
        numbers[name] = _calibrate(timers[name], target_s)
        best[name] = math.inf
        reps[name] = repeat
    for r in range(repeat):
        for name, timer in timers.items():
            if r >= reps[name]:
                continue
            t = timer.timeit(numbers[name])
            best[name] = min(best[name], t / numbers[name])
            if r == 0 and budget_s is not None and t * repeat > budget_s:
                reps[name] = max(min(3, repeat), min(repeat, int(budget_s / t)))
    return {name: (best[name], numbers[name]) for name in fns}

