"""Compile CasADi functions to machine code once and keep them in a cache folder.

The generated C code of a function is its cache key (sha256), so a changed robot model or a changed
expression compiles anew and nothing stale is ever loaded. The cache lives in `$GAITLAB_CACHE`, else
`$XDG_CACHE_HOME/gaitlab`, else `~/.cache/gaitlab`; deleting it is always safe. Without a C compiler
the interpreted function is used and a note says so once on stderr.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np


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
_warned = False


def cache_directory() -> Path:
    """Where compiled functions are kept."""
    if os.environ.get("GAITLAB_CACHE"):
        return Path(os.environ["GAITLAB_CACHE"])
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "gaitlab"


def compiled(function: ca.Function) -> ca.Function:
    """`function` as compiled machine code (from the cache, or compiled now and cached)."""
    global _warned
    compiler = shutil.which(os.environ.get("CC", "gcc"))
    if compiler is None:
        if not _warned:
            print(
                "gaitlab: note: no C compiler found; CasADi functions run interpreted (slower)",
                file=sys.stderr,
            )
            _warned = True
        return function
    with tempfile.TemporaryDirectory() as scratch:
        source_name = "generated.c"
        generator = ca.CodeGenerator(source_name, {"with_header": False})
        generator.add(function)
        generator.generate(scratch + os.sep)
        source = Path(scratch) / source_name
        code = source.read_bytes()
        key = hashlib.sha256(code + " ".join(COMPILER_FLAGS).encode()).hexdigest()[:24]
        library = cache_directory() / f"{function.name()}_{key}.so"
        if not library.exists():
            library.parent.mkdir(parents=True, exist_ok=True)
            partial = Path(scratch) / "partial.so"
            subprocess.run(
                [compiler, *COMPILER_FLAGS, str(source), "-o", str(partial)], check=True, capture_output=True
            )
            # A name of this process's own: processes that compile the same function at once
            # (worker pools, parallel tests) each rename a whole library into place.
            staged = library.with_name(f"{library.name}.{os.getpid()}.tmp")
            shutil.move(partial, staged)
            os.replace(staged, library)
    return ca.external(function.name(), str(library))


class CompiledBatch:
    """A per-sample function compiled as a loop over `chunk` samples, evaluated on (N, n) arrays.

    Inputs are (N, n_i) arrays, one row per sample, or (n_i,) shared by all samples; outputs are
    (N, rows) for column outputs and (N, rows, cols) for matrices. Samples run in chunks (the last
    one padded), reading and writing numpy memory directly.
    """

    def __init__(self, function: ca.Function, chunk: int = 500):
        symbols = function.mx_in()
        dense = ca.Function(
            function.name() + "_dense", symbols, [ca.densify(output) for output in function.call(symbols)]
        )
        self.function = function
        self.chunk = chunk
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
