"""Compile CasADi functions to machine code once and keep them in a cache folder.

The generated C code of a function is its cache key (sha256), so a changed robot model or a changed
expression compiles anew and nothing stale is ever loaded. The cache lives in `$GAITLAB_CACHE`, else
`$XDG_CACHE_HOME/gaitlab`, else `~/.cache/gaitlab`; deleting it is always safe. Without a C compiler
the interpreted function is used and a note says so once on stderr.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from gaitlab.model.lanes import lane_source


def _vector_flags() -> tuple[str, ...]:
    """`-mavx2` where the processor has AVX2 (Linux' /proc/cpuinfo says so), else nothing.

    The compiler packs independent operations of the straight-line generated code into 4-wide
    instructions (a third off the analysis' pass). Element-wise IEEE operations round exactly as
    the scalar ones, and `-ffp-contract=off` keeps multiplications and additions from fusing, so the
    results stay bit for bit the same."""
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as info:
            flags = next((line.split() for line in info if line.startswith("flags")), [])
    except OSError:
        return ()
    return ("-mavx2",) if "avx2" in flags else ()


COMPILER_FLAGS = ("-O3", "-ffp-contract=off", *_vector_flags(), "-fPIC", "-shared")
"""Part of the cache key: a library built with other flags (or for a processor without AVX2) is not
loaded."""
LANE_FLAGS = ("-O1", "-ffp-contract=off", *_vector_flags(), "-fPIC", "-shared")
"""For the lane code (`gaitlab.model.lanes`): -O1 compiles its long blocks of vector operations in
about 60 % of the time of -O2 (TULip's analysis pass: 7.8 against 13 s on a loaded machine), and they
run about as fast (5.7 against 5.4 ms for 10k samples)."""
_warned = False


def cache_directory() -> Path:
    """Where compiled functions are kept."""
    if os.environ.get("GAITLAB_CACHE"):
        return Path(os.environ["GAITLAB_CACHE"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "gaitlab"


def _compiler() -> str | None:
    """The C compiler (`$CC`, else gcc), or None with a note on stderr (once)."""
    global _warned
    compiler = shutil.which(os.environ.get("CC", "gcc"))
    if compiler is None and not _warned:
        print(
            "gaitlab: note: no C compiler found; CasADi functions run interpreted (slower)", file=sys.stderr
        )
        _warned = True
    return compiler


def _library(compiler: str, name: str, code: bytes, flags: tuple[str, ...]) -> Path:
    """The shared library of C source `code` built with `flags` (from the cache, or compiled now)."""
    key = hashlib.sha256(code + " ".join(flags).encode()).hexdigest()[:24]
    library = cache_directory() / f"{name}_{key}.so"
    if library.exists():
        return library
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        source, partial = Path(scratch) / "generated.c", Path(scratch) / "partial.so"
        source.write_bytes(code)
        subprocess.run([compiler, *flags, str(source), "-o", str(partial)], check=True, capture_output=True)
        # A name of this process's own: processes that compile the same function at once
        # (worker pools, parallel tests) each rename a whole library into place.
        staged = library.with_name(f"{library.name}.{os.getpid()}.tmp")
        shutil.move(partial, staged)
        os.replace(staged, library)
    return library


def compiled(function: ca.Function) -> ca.Function:
    """`function` as compiled machine code (from the cache, or compiled now and cached)."""
    compiler = _compiler()
    if compiler is None:
        return function
    with tempfile.TemporaryDirectory() as scratch:
        generator = ca.CodeGenerator("generated.c", {"with_header": False})
        generator.add(function)
        generator.generate(scratch + os.sep)
        code = (Path(scratch) / "generated.c").read_bytes()
    return ca.external(function.name(), str(_library(compiler, function.name(), code, COMPILER_FLAGS)))


class CompiledBatch:
    """A per-sample function evaluated on (N, n) arrays, reading and writing numpy memory directly.

    Inputs are (N, n_i) arrays, one row per sample, or (n_i,) shared by all samples; outputs are
    (N, rows) for column outputs and (N, rows, cols) for matrices. Compiled `LANES` samples at a
    time (`gaitlab.model.lanes`); a function that code cannot express, or every function without a C
    compiler, runs as CasADi's map over `chunk` samples (the last one padded).
    """

    def __init__(self, function: ca.Function, chunk: int = 500):
        symbols = function.mx_in()
        dense = ca.Function(
            function.name() + "_dense", symbols, [ca.densify(output) for output in function.call(symbols)]
        )
        self.function = function
        self.chunk = chunk
        self._lanes = _lane_entry(function, dense)
        if self._lanes is None:
            self.mapped = compiled(dense.map(f"{function.name()}_x{chunk}", "serial", chunk, [], []))

    def __call__(self, *inputs: np.ndarray) -> tuple[np.ndarray, ...]:
        function = self.function
        n = max((np.shape(x)[0] for x in inputs if np.ndim(x) == 2), default=0)
        results = tuple(
            np.empty((n, function.size1_out(i)))
            if function.size2_out(i) == 1
            else np.empty((n, function.size1_out(i), function.size2_out(i)))
            for i in range(function.n_out())
        )
        self.into(results, None, *inputs)
        return results

    def into(self, targets: tuple[np.ndarray, ...], rows: np.ndarray | None, *inputs: np.ndarray) -> None:
        """Evaluate and write each output's samples into `targets[i][rows]` (all rows: None), shaped as
        `__call__` returns them; saves the copy of a result that is only scattered into place."""
        function, chunk = self.function, self.chunk
        arrays = [np.asarray(x, dtype=float) for x in inputs]
        n = max((a.shape[0] for a in arrays if a.ndim == 2), default=0)
        if self._lanes is not None:
            self._into_lanes(targets, rows, arrays, n)
            return
        buffer, evaluate = self.mapped.buffer()
        binder: Any = buffer  # the stubs ask for a byte count the binding takes from the memoryview
        staging = [np.empty((chunk, function.size1_in(i))) for i in range(function.n_in())]
        outputs = [
            np.empty((chunk, function.size2_out(i), function.size1_out(i))) for i in range(function.n_out())
        ]
        for i, stage in enumerate(staging):
            binder.set_arg(i, stage.data)
        for i, output in enumerate(outputs):
            binder.set_res(i, output.data)
        views = [o[:, 0, :] if o.shape[1] == 1 else o.transpose(0, 2, 1) for o in outputs]
        for start in range(0, n, chunk):
            count = min(chunk, n - start)
            for stage, array in zip(staging, arrays, strict=True):
                if array.ndim == 1:
                    stage[:] = array
                else:
                    stage[:count] = array[start : start + count]
                    stage[count:] = array[start + count - 1]
            evaluate()
            where = slice(start, start + count) if rows is None else rows[start : start + count]
            for target, view in zip(targets, views, strict=True):
                target[where] = view[:count]

    def _into_lanes(
        self, targets: tuple[np.ndarray, ...], rows: np.ndarray | None, arrays: list[np.ndarray], n: int
    ) -> None:
        """`into` through the lane code; targets it cannot write in place get a copy scattered."""
        function, entry = self.function, self._lanes
        inputs = [np.ascontiguousarray(a) for a in arrays]
        for i, array in enumerate(inputs):
            expected = (function.size1_in(i),)
            if array.shape not in (expected, (n, *expected)):
                raise ValueError(
                    f"{function.name()}: input {i} has shape {array.shape}, expected ({n}, {expected[0]})"
                )
        order = None if rows is None else np.ascontiguousarray(rows, dtype=np.int64)
        if order is not None and order.shape != (n,):
            raise ValueError(f"{function.name()}: rows of shape {order.shape} for {n} samples")
        if not all(
            _writable_in_place(t, _sample_shape(function, i), n, order) for i, t in enumerate(targets)
        ):
            for target, output in zip(targets, self(*arrays), strict=True):
                target[slice(None, n) if order is None else order] = output
            return
        pointer = ctypes.c_void_p
        entry(
            (pointer * len(inputs))(*[a.ctypes.data for a in inputs]),
            (ctypes.c_long * len(inputs))(*[a.shape[1] if a.ndim == 2 else 0 for a in inputs]),
            (pointer * len(targets))(*[t.ctypes.data for t in targets]),
            None if order is None else order.ctypes.data,
            n,
        )


def _sample_shape(function: ca.Function, i: int) -> tuple[int, ...]:
    """The shape of one sample of output i: (rows,) for a column, (rows, cols) for a matrix."""
    rows, columns = function.size1_out(i), function.size2_out(i)
    return (rows,) if columns == 1 else (rows, columns)


def _writable_in_place(target: np.ndarray, sample: tuple[int, ...], n: int, order: np.ndarray | None) -> bool:
    """Whether the lane code may write n samples straight into `target` (at rows `order`)."""
    if target.dtype != np.float64 or not target.flags.c_contiguous or target.shape[1:] != sample:
        return False
    if order is None:
        return len(target) >= n
    return n == 0 or (int(order.min()) >= 0 and int(order.max()) < len(target))


def c_function(name: str, source: str | None, arguments: int) -> Any:
    """The function `name` of C `source` (`gaitlab.model.lanes`), built with `LANE_FLAGS` (cached), as
    a ctypes function of `arguments` pointers and a count; None without a compiler or a source."""
    compiler = _compiler() if source is not None else None
    if source is None or compiler is None:
        return None
    library = ctypes.CDLL(str(_library(compiler, name, source.encode(), LANE_FLAGS)))
    entry = getattr(library, name)
    entry.restype = ctypes.c_int
    entry.argtypes = [ctypes.c_void_p] * arguments + [ctypes.c_long]
    return entry


def c_name(function: ca.Function, prefix: str) -> str:
    """A C identifier for generated code of `function`."""
    return prefix + re.sub(r"\W", "_", function.name())


def _lane_entry(function: ca.Function, dense: ca.Function) -> Any:
    """The compiled lane code (`gaitlab.model.lanes`) of `function` (or of `dense`, its outputs
    densified, expanded to SX) as a ctypes function, or None (no compiler, or code it cannot express)."""
    name = c_name(function, "lanes_")
    source = lane_source(function, name)
    if source is None:
        source = lane_source(dense.expand(), name)
    return c_function(name, source, 4)
