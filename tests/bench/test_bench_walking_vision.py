"""Benchmark: vision while walking over ten seeded attacker episodes (`gaitlab episodes --frame-rate 10`)
against the same starts seeing only at the stops (`--frame-rate 0`, the baseline of the same run).

Reported: goals and their times, the pose and ball estimates against MuJoCo's truth every 0.1 s
(median and 95th percentile), the camera's angular speed at the frames (the motion blur of an
exposure), and the on-board part of a frame (detection, stereo, localization, ball filter) against the
frame period it must keep up with. Asserted: the estimates are no worse with the frames than without
(docs/soccer.md, "Vision while walking"). About 20 minutes on 2 cores. Run with `make bench`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tests.rendering import run_episodes

EPISODES = 10
FRAME_RATE_HZ = 10.0
EXPOSURE_S = 0.005
"""An exposure for the blur figure: 5 ms, what the OV9655 needs under a competition's lights (assumed)."""
FOCAL_LENGTH_PX = 283.0


def _run(soccer_tables: Path, folder: Path, rate: float) -> list[dict[str, Any]]:
    return run_episodes(
        soccer_tables, folder / f"episodes_{rate:g}.json", EPISODES, "--frame-rate", str(rate)
    )


def _tracking(episodes: list[dict[str, Any]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position [m], heading [deg] and ball [m] errors: median and 95th percentile over all episodes."""
    rows = np.concatenate([np.array(e["tracking"], dtype=float).reshape(-1, 4) for e in episodes])
    ball = rows[:, 3][np.isfinite(rows[:, 3])]
    return (
        np.percentile(rows[:, 1], [50, 95]),
        np.degrees(np.percentile(rows[:, 2], [50, 95])),
        np.percentile(ball, [50, 95]),
    )


def test_vision_while_walking_against_seeing_at_the_stops(soccer_tables: Path, tmp_path: Path) -> None:
    runs = {rate: _run(soccer_tables, tmp_path, rate) for rate in (0.0, FRAME_RATE_HZ)}
    figures = {rate: _tracking(episodes) for rate, episodes in runs.items()}
    for rate, episodes in runs.items():
        goals = [e["time_s"] for e in episodes if e["outcome"] == "goal"]
        position, heading, ball = figures[rate]
        frames = sum(e["frames"] for e in episodes)
        vision_ms = 1e3 * sum(e["loop_wall_s"].get("vision", 0.0) for e in episodes) / frames
        print(
            f"frames at {rate:g} Hz: {len(goals)} goals of {EPISODES}, median {np.median(goals):.0f} s; "
            f"estimates every 0.1 s (median / 95 %): position {100 * position[0]:.1f} / {100 * position[1]:.1f} cm, "
            f"heading {heading[0]:.1f} / {heading[1]:.1f} deg, ball {100 * ball[0]:.1f} / {100 * ball[1]:.1f} cm; "
            f"{frames} frames, on-board vision {vision_ms:.1f} ms per frame"
            + (f" = {vision_ms / (1e3 / rate):.2f} of the frame period" if rate else "")
        )
    rates = np.concatenate([e["camera_rates_rad_s"] for e in runs[FRAME_RATE_HZ]])
    blur = rates * EXPOSURE_S * FOCAL_LENGTH_PX
    print(
        f"camera angular speed at the frames while walking: median {np.median(rates):.2f}, 99 % "
        f"{np.percentile(rates, 99):.2f}, worst {rates.max():.2f} rad/s; blur of a {1e3 * EXPOSURE_S:.0f} ms "
        f"exposure: median {np.median(blur):.2f}, 99 % {np.percentile(blur, 99):.2f} px"
    )
    stops, walking = figures[0.0], figures[FRAME_RATE_HZ]
    for which in range(3):
        assert np.all(walking[which] <= stops[which]), (which, walking[which], stops[which])
