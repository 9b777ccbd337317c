"""The process keeps the memory it frees for the next gait instead of handing it back to the kernel.

An analysis allocates and frees arrays of a few hundred kB to a few MB per quantity (10k samples at
1 kHz). glibc's malloc serves blocks above its mmap threshold (128 kB, raised as blocks are freed)
with fresh mappings and trims the top of its heap above 128 kB, so each new gait faults in and
zeroes its pages again: on the 10 s dynamic walk of `tests/bench/test_bench_dynamic.py` that took
about a sixth of the planning's CPU time (in the kernel). With the thresholds raised, freed blocks
are reused. The numbers computed are the same; the resident memory stays near its peak.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

MMAP_THRESHOLD_BYTES = 32 << 20
"""Blocks up to this size come from the heap and are reused once freed (glibc's upper bound)."""
TRIM_THRESHOLD_BYTES = 256 << 20
"""Free memory at the top of the heap is kept up to this much."""
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
"""glibc's `mallopt` parameters (malloc.h)."""


@lru_cache(maxsize=1)
def keep_freed_memory() -> bool:
    """Raise glibc's mmap and trim thresholds for this process (once); False where there is no glibc
    `mallopt` (other C libraries keep their own policy)."""
    try:
        mallopt = ctypes.CDLL(None).mallopt  # the C library this process runs on
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(
        mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES)
    )
