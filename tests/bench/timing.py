"""Median wall time of repeated calls, the common measure of the benchmarks (or, on a shared machine,
the median processor time of this process, which other processes inflate less)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def median_s(
    function: Callable[[], object], repeats: int, clock: Callable[[], int] = time.perf_counter_ns
) -> float:
    """Median time of `repeats` calls of `function` [s] on `clock` [ns] (`time.process_time_ns`: CPU time)."""
    samples = []
    for _ in range(repeats):
        started = clock()
        function()
        samples.append(clock() - started)
    return statistics.median(samples) / 1e9


def median_ms(function: Callable[[], object], repeats: int = 300) -> float:
    """Median time of a call [ms]."""
    return median_s(function, repeats) * 1e3


def median_us(function: Callable[[], object], repeats: int = 20000) -> float:
    """Median time of a call [µs]."""
    return median_s(function, repeats) * 1e6
