"""The controllers' compiled form: numba's `njit` with the project's settings, and named fields of
one flat float64 buffer, so that a control tick is one compiled call on preallocated arrays.

`compiled` caches the machine code beside the sources (`cache=True`): only the first run after a
change of the source compiles it. A `Layout` names the fields of one concept's block of a buffer
(offsets from the block's start; integers such as joint indices are stored as floats); its offsets
are plain ints, which numba freezes as constants.
"""

from __future__ import annotations

import math

import numba
import numpy as np

compiled = numba.njit(cache=True)
"""Compile a function to machine code (numba, cached on disk)."""


class Layout:
    """The fields of one block of a float64 buffer, in the order they are added."""

    def __init__(self) -> None:
        self.size = 0

    def add(self, *shape: int) -> int:
        """A field of `shape` (a scalar when empty): its offset in the block."""
        offset = self.size
        self.size += math.prod(shape)
        return offset

    def view(self, block: np.ndarray, offset: int, *shape: int) -> np.ndarray:
        """Field `offset` of `block` as an array of `shape` (a view: writes go to the buffer)."""
        return block[offset : offset + math.prod(shape)].reshape(shape)


@compiled
def vector(block: np.ndarray, offset: int, n: int) -> np.ndarray:
    """The n floats at `offset` of `block` (a view)."""
    return block[offset : offset + n]


@compiled
def matrix(block: np.ndarray, offset: int, rows: int, columns: int) -> np.ndarray:
    """The (rows, columns) floats at `offset` of `block`, row-major (a view)."""
    return block[offset : offset + rows * columns].reshape((rows, columns))


@compiled
def clip(value: float, low: float, high: float) -> float:
    """`value` within [low, high]."""
    return low if value < low else high if value > high else value
