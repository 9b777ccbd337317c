"""Vision while walking (docs/soccer.md): the odometry of the exported tables part by part, and one short
episode in MuJoCo seeing at 10 Hz while the tables play, against the same episode seeing only at the
stops. The ten-episode comparison is tests/bench/test_bench_walking_vision.py."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gaitlab.strict_json import loads_strict
from runtime.maths.rotations import planar
from runtime.soccer.odometry import TableOdometry
from runtime.table import SUFFIX, read_table
from tests.rendering import run_gaitlab

TIME_LIMIT_S = 30.0
FRAME_RATE_HZ = 10.0


def test_the_parts_of_every_table_compose_to_its_net_displacement(exported_tables: Path) -> None:
    """Whatever rows the frames fall on, the planned parts add up to what the table's metadata says
    (computed from the phase file's postures, not from the sampled soles)."""
    rng = np.random.default_rng(0)
    for path in sorted(exported_tables.glob(f"*{SUFFIX}")):
        table = read_table(path)
        odometry = TableOdometry(table)
        pose = planar(0.0, 0.0, 0.0)
        rows = np.sort(rng.choice(len(table), min(len(table), 40), replace=False)).tolist()
        for part in [*(odometry.advance(row) for row in rows), odometry.rest()]:
            pose = pose @ planar(part.dx_m, part.dy_m, part.dyaw_rad)
        net = table.metadata["net_displacement"]
        yaw = math.atan2(pose[1, 0], pose[0, 0])
        assert [pose[0, 3], pose[1, 3]] == pytest.approx([net["dx_m"], net["dy_m"]], abs=1e-6), path.name
        assert math.remainder(yaw - net["dyaw_rad"], math.tau) == pytest.approx(0.0, abs=1e-6), path.name


def _episode(soccer_tables: Path, folder: Path, frame_rate_hz: float) -> dict[str, Any]:
    figures = folder / f"episode_{frame_rate_hz:g}.json"
    done = run_gaitlab(
        "episodes",
        "--tables",
        str(soccer_tables),
        "--count",
        "1",
        "--seed",
        "3",
        "--time-limit",
        str(TIME_LIMIT_S),
        "--jobs",
        "1",
        "--frame-rate",
        str(frame_rate_hz),
        "--json",
        str(figures),
    )
    assert done.returncode in (0, 1), done.stderr[-3000:]
    print(done.stdout)
    episode: dict[str, Any] = loads_strict(figures.read_text())["episodes"][0]
    return episode


@pytest.fixture(scope="module")
def episodes(soccer_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[float, dict[str, Any]]:
    folder = tmp_path_factory.mktemp("walking_vision")
    return {rate: _episode(soccer_tables, folder, rate) for rate in (0.0, FRAME_RATE_HZ)}


def test_frames_come_at_the_rate_while_the_tables_play(episodes: dict[float, dict[str, Any]]) -> None:
    stops, walking = episodes[0.0], episodes[FRAME_RATE_HZ]
    assert stops["outcome"] != "fell" and walking["outcome"] != "fell"
    assert not stops["camera_pose_errors"]
    frames = len(walking["camera_pose_errors"])
    # every 0.1 s of the tables but their 0.1 s ramps; head-only decisions play the standing table too
    assert frames >= 0.8 * FRAME_RATE_HZ * walking["time_s"], frames


def test_the_camera_pose_while_walking_is_mujocos(episodes: dict[float, dict[str, Any]]) -> None:
    """From the measured joints and the IMU at the frame's time, with one foot in the air: R's origin
    under the lower sole (the truth: MuJoCo's camera site in R of the true soles)."""
    errors = np.array(episodes[FRAME_RATE_HZ]["camera_pose_errors"])
    print(f"\ncamera pose in R while walking: worst {errors[:, 0].max():.1e} m, {errors[:, 1].max():.1e} rad")
    assert errors[:, 0].max() < 1e-6 and errors[:, 1].max() < 1e-6


def test_the_estimates_track_the_truth_better_than_seeing_at_the_stops(
    episodes: dict[float, dict[str, Any]],
) -> None:
    """Every 0.1 s of the episode, frames or not: the pose and the ball estimate against MuJoCo."""
    figures = {}
    for rate, episode in episodes.items():
        rows = np.array(episode["tracking"], dtype=float)
        ball = rows[:, 3][np.isfinite(rows[:, 3])]
        figures[rate] = (
            np.percentile(rows[:, 1], [50, 95]),
            np.degrees(np.percentile(rows[:, 2], [50, 95])),
            np.percentile(ball, [50, 95]),
        )
        print(
            f"frames at {rate:g} Hz: position {100 * figures[rate][0][0]:.1f} / {100 * figures[rate][0][1]:.1f} cm, "
            f"heading {figures[rate][1][0]:.1f} / {figures[rate][1][1]:.1f} deg, "
            f"ball {100 * figures[rate][2][0]:.1f} / {100 * figures[rate][2][1]:.1f} cm (median / 95 %)"
        )
    stops, walking = figures[0.0], figures[FRAME_RATE_HZ]
    for which in range(3):  # position, heading, ball: median and 95th percentile
        assert walking[which][0] <= stops[which][0] and walking[which][1] <= stops[which][1]
