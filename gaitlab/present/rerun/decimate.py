"""Which samples a recording shows. A 1 kHz gait or run is logged at `DISPLAY_PERIOD_S`, plus both
samples around every discontinuity (a phase change, a table change), plus wherever a curve drawn
straight through the kept samples would stray from a 1 kHz sample by more than its tolerance: plots
stay on the 1 kHz curves, steps stay steps, peaks stay peaks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

DISPLAY_PERIOD_S = 0.01
"""Period of what a recording shows [s]: 100 Hz (a plot is some 1000 pixels wide; the robot moves
at most a few millimetres in 10 ms)."""


def display_rows(
    time_s: np.ndarray,
    period_s: float = DISPLAY_PERIOD_S,
    changes: Sequence[np.ndarray] = (),
    curves: Sequence[tuple[np.ndarray, float]] = (),
) -> np.ndarray:
    """Sorted indices of the samples to show: the first sample of every `period_s` interval and the
    last sample; both samples around every change of each array in `changes`; and, for each
    (values (n,) or (n, k), tolerance) in `curves`, enough samples that straight lines through the
    kept ones are within the tolerance of every sample (in the values' unit)."""
    time_s = np.asarray(time_s, dtype=float)
    n = len(time_s)
    if n == 0:
        return np.zeros(0, dtype=int)
    slot = np.floor((time_s - time_s[0]) / period_s + 1e-9).astype(np.int64)
    keep = np.zeros(n, dtype=bool)
    keep[np.flatnonzero(np.diff(slot, prepend=slot[0] - 1))] = True
    keep[-1] = True
    for values in changes:
        flat = np.asarray(values).reshape(n, -1)
        changed = np.flatnonzero(np.any(flat[1:] != flat[:-1], axis=1))
        keep[changed] = True
        keep[changed + 1] = True
    for values, tolerance in curves:
        _refine(time_s, np.asarray(values, dtype=float).reshape(n, -1), tolerance, keep)
    return np.flatnonzero(keep)


def interpolation_error(time_s: np.ndarray, values: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """(n,) largest absolute deviation, over the columns of `values` (n, k), of straight lines through
    the samples `rows` from every sample."""
    flat = np.asarray(values, dtype=float).reshape(len(time_s), -1)
    return np.max(
        [np.abs(np.interp(time_s, time_s[rows], column[rows]) - column) for column in flat.T], axis=0
    )


def _refine(time_s: np.ndarray, values: np.ndarray, tolerance: float, keep: np.ndarray) -> None:
    """Add to `keep`, in each stretch between kept samples where the lines stray beyond `tolerance`,
    the sample that strays most, until none does (this ends: a kept sample never strays, so every
    round keeps at least one more)."""
    while True:
        rows = np.flatnonzero(keep)
        error = interpolation_error(time_s, values, rows)
        if error.max() <= tolerance:
            return
        stretch = np.searchsorted(rows, np.arange(len(time_s)), side="right") - 1
        worst = np.full(len(rows), -1)
        order = np.lexsort((error, stretch))  # by stretch, then error: the last of each stretch is its worst
        last_of_stretch = np.r_[stretch[order][1:] != stretch[order][:-1], True]
        worst[stretch[order][last_of_stretch]] = order[last_of_stretch]
        picked = worst[worst >= 0]
        keep[picked[error[picked] > tolerance]] = True
