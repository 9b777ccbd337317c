"""Render MuJoCo frames in a child process: MUJOCO_GL must be set before mujoco is first imported,
and other test modules import it (with the GLFW default, which needs a display) long before. The same
holds for the gaitlab commands that render (`gaitlab episodes`): `run_gaitlab` runs them in a child."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.paths import REPOSITORY


def run_renderer(module: str, request: Path, result: Path) -> dict[str, np.ndarray]:
    """Run `python -m module request result` with MUJOCO_GL=egl (unless set) and load its arrays."""
    environment = dict(os.environ)
    environment.setdefault("MUJOCO_GL", "egl")
    done = subprocess.run(
        [sys.executable, "-m", module, str(request), str(result)],
        cwd=REPOSITORY,
        env=environment,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if done.returncode != 0:
        pytest.fail(f"rendering failed (MUJOCO_GL={environment['MUJOCO_GL']}):\n{done.stderr[-3000:]}")
    with np.load(result) as frames:
        return {key: frames[key] for key in frames.files}


def run_gaitlab(
    *arguments: str, timeout_s: float = 1800, robots: Path | None = None
) -> subprocess.CompletedProcess[str]:
    """`gaitlab ARGUMENTS...` in a child process with MUJOCO_GL=egl (unless set); output captured.
    With `robots`, that folder comes first on the robot search path (`$GAITLAB_ROBOTS`)."""
    environment = dict(os.environ) if robots is None else dict(os.environ, GAITLAB_ROBOTS=str(robots))
    environment.setdefault("MUJOCO_GL", "egl")
    code = "import sys; from gaitlab.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run(
        [sys.executable, "-c", code, *arguments],
        cwd=REPOSITORY,
        env=environment,
        capture_output=True,
        text=True,
        timeout=timeout_s,
        check=False,
    )


def run_episodes(tables: Path, figures: Path, count: int, *options: str) -> list[dict[str, Any]]:
    """`gaitlab episodes` of `count` seeded starts on 2 workers with `options`, its output printed; the
    episodes of its `--json` file `figures`. Exit 1 (a fall or an own goal) is a result, not an error."""
    done = run_gaitlab(
        "episodes", "--tables", str(tables), "--count", str(count), "--jobs", "2", *options,
        "--json", str(figures), timeout_s=3600,
    )  # fmt: skip
    assert done.returncode in (0, 1), done.stderr[-3000:]
    # imported here: tests/runtime use this module too, and they never load the offline side
    from gaitlab.strict_json import loads_strict

    print(f"\n{' '.join(options)}\n{done.stdout}")
    episodes: list[dict[str, Any]] = loads_strict(figures.read_text())["episodes"]
    return episodes
