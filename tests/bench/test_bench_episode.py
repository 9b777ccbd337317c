"""Benchmark: the whole soccer loop in MuJoCo against real time (target: faster), and against its own
physics as the baseline of the same run.

Two attacker episodes of `gaitlab episodes` (one worker, MUJOCO_GL=egl) report the wall time of every
part of the loop: the tables (MuJoCo physics at 1 kHz with the PD + gravity-compensation controller),
rendering the head camera, vision + localization + ball filter, and the strategy. Printed, not asserted.
Run with `make bench`.
"""

from __future__ import annotations

import json
from pathlib import Path

from tests.rendering import run_gaitlab


def test_whole_loop_against_real_time(soccer_tables: Path, tmp_path: Path) -> None:
    figures = tmp_path / "episodes.json"
    done = run_gaitlab(
        "episodes", "--tables", str(soccer_tables), "--count", "2", "--jobs", "1",
        "--time-limit", "300", "--json", str(figures),
    )  # fmt: skip
    assert done.returncode in (0, 1), done.stderr[-3000:]
    print("\n" + done.stdout)
    for episode in json.loads(figures.read_text())["episodes"]:
        loop = episode["loop_wall_s"]
        frames = episode["decisions"] + 1
        simulated = episode["time_s"]
        whole = sum(loop.values())
        vision_ms = 1e3 * (loop["observe"] - loop["render"]) / frames
        print(
            f"episode {episode['index']}: {simulated:.0f} s simulated, {frames} frames\n"
            f"  whole loop        {whole:6.1f} s wall = {simulated / whole:5.1f}x real time "
            f"({simulated / episode['wall_s']:.1f}x with start-up)\n"
            f"  baseline: tables  {loop['tables']:6.1f} s wall = {simulated / loop['tables']:5.1f}x real time "
            "(MuJoCo + controller alone)\n"
            f"  ratio whole loop / tables alone: {whole / loop['tables']:.3f}\n"
            f"  per frame: render {1e3 * loop['render'] / frames:.1f} ms, vision + localization + ball filter "
            f"{vision_ms:.1f} ms; strategy {1e3 * loop['strategy'] / max(1, episode['decisions']):.2f} ms per decision"
        )
