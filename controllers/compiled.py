"""The controllers' compiled form: numba's `njit` with the project's settings, and named fields of
one flat float64 buffer, so that a control tick is one compiled call on preallocated arrays.

`compiled` caches the machine code on disk (numba's cache: `NUMBA_CACHE_DIR` if set, else
`__pycache__` beside the sources or the user's cache folder): only the first run after a change compiles it. numba's own cache checks
only the file that defines a function, not the files of the compiled functions it calls (which it
compiles into it), so here a function's cache is keyed on its file and on every file of compiled
functions defined before it (its callees are among them). A `Layout` names the fields of one concept's block of a buffer
(offsets from the block's start; integers such as joint indices are stored as floats); its offsets
are plain ints, which numba freezes as constants.
"""

from __future__ import annotations

import hashlib
import inspect
import math
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numba.core.caching import (
    CompileResultCacheImpl,
    FunctionCache,
    InTreeCacheLocator,
    UserProvidedCacheLocator,
    UserWideCacheLocator,
)

_SOURCES: list[str] = []
"""The files of the compiled functions, in the order their first function was defined."""


@cache
def _file_hash(path: str) -> bytes:
    return hashlib.sha256(Path(path).read_bytes()).digest()


class _SourcesStamp:
    """A cache locator whose stamp covers the function's file and the compiled files before it."""

    _sources: tuple[str, ...]

    def __init__(self, py_func: Callable[..., Any], py_file: str) -> None:
        super().__init__(py_func, py_file)  # type: ignore[call-arg]
        self._sources = tuple(_SOURCES)

    def get_source_stamp(self) -> str:
        return hashlib.sha256(b"".join(_file_hash(path) for path in self._sources)).hexdigest()


class _UserProvided(_SourcesStamp, UserProvidedCacheLocator):
    pass


class _InTree(_SourcesStamp, InTreeCacheLocator):
    pass


class _UserWide(_SourcesStamp, UserWideCacheLocator):
    pass


class _Impl(CompileResultCacheImpl):
    _locator_classes = [_UserProvided, _InTree, _UserWide]  # noqa: RUF012 (numba's class attribute)


class _Cache(FunctionCache):
    _impl_class = _Impl


Function = TypeVar("Function", bound=Callable[..., Any])


def compiled(function: Function) -> Function:
    """Compile `function` to machine code (numba's nopython mode), cached on disk."""
    source = inspect.getfile(function)
    if source not in _SOURCES:
        _SOURCES.append(source)
    dispatcher: Any = numba.njit(function)
    dispatcher._cache = _Cache(function)  # numba's own `cache=True` would set a FunctionCache here
    return cast(Function, dispatcher)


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
