"""`controllers.compiled`: a compiled function's disk cache is used while nothing changed, and is
dropped when a compiled function it calls, in another file, changes (numba's own cache would keep
the old machine code); and a `Layout` names the fields of a block."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from controllers.compiled import Layout
from tests.paths import REPOSITORY

CALLEE = "from controllers.compiled import compiled\n\n\n@compiled\ndef f() -> float:\n    return {value}\n"
CALLER = (
    "from controllers.compiled import compiled\nfrom callee import f\n\n\n"
    "@compiled\ndef g() -> float:\n    return f() + 1.0\n"
)
RUN = "import caller; print(caller.g(), sum(caller.g.stats.cache_hits.values()))"


def _run(folder: Path) -> tuple[float, int]:
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([str(folder), str(REPOSITORY)])}
    environment.pop("NUMBA_CACHE_DIR", None)
    done = subprocess.run(
        [sys.executable, "-c", RUN], cwd=folder, env=environment, capture_output=True, text=True, check=True
    )
    value, hits = done.stdout.split()
    return float(value), int(hits)


def test_a_change_of_a_callee_in_another_file_recompiles_the_caller(tmp_path: Path) -> None:
    (tmp_path / "callee.py").write_text(CALLEE.format(value="1.0"))
    (tmp_path / "caller.py").write_text(CALLER)
    assert _run(tmp_path) == (2.0, 0)  # compiled, and cached
    assert _run(tmp_path) == (2.0, 1)  # loaded from the cache
    (tmp_path / "callee.py").write_text(CALLEE.format(value="5.0"))  # same size, same lines
    assert _run(tmp_path) == (6.0, 0)


def test_a_layout_gives_offsets_in_order_and_views_that_write_through() -> None:
    layout = Layout()
    scalar, matrix, vector = layout.add(), layout.add(2, 3), layout.add(4)
    assert (scalar, matrix, vector, layout.size) == (0, 1, 7, 11)
    block = np.zeros(layout.size)
    layout.view(block, matrix, 2, 3)[1, 2] = 5.0
    assert block[matrix + 5] == 5.0
