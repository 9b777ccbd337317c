"""`gaitlab.memory`: glibc's thresholds raised, so freed arrays are reused instead of faulted in again."""

from __future__ import annotations

import platform
import resource

import numpy as np
import pytest

from gaitlab.memory import keep_freed_memory


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's mallopt")
def test_arrays_of_changing_sizes_reuse_freed_memory() -> None:
    """Arrays of 1-8 MB, freed and allocated again in another order (as gait after gait does): with
    the thresholds raised no page is faulted in again after the first round."""
    assert keep_freed_memory()
    sizes = [1 << 20, 8 << 20, 3 << 20, 5 << 20, 2 << 20]

    def one_round() -> int:
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        for size in sizes:
            block = np.ones(size // 8)
            del block
        arrays = [np.ones(size // 8) for size in reversed(sizes)]
        del arrays
        return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

    one_round()
    faults = [one_round() for _ in range(3)]
    pages = sum(sizes) // 4096
    assert max(faults) < pages // 20, (faults, pages)
