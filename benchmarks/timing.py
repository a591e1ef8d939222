"""Timing shared by the benchmark scripts."""

from __future__ import annotations

import os
import time

import numpy as np


def time_best(fn, repeats: int = 3, clock=time.perf_counter) -> tuple[float, object]:
    """The shortest of ``repeats`` timings of ``fn()`` by ``clock`` (wall time by default;
    ``time.process_time`` for CPU time), and the last call's result."""
    best, out = np.inf, None
    for _ in range(repeats):
        t0 = clock()
        out = fn()
        best = min(best, clock() - t0)
    return best, out


def load_average() -> str:
    """The 1-, 5- and 15-minute load averages, for a benchmark's 'load before/after' line."""
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())
