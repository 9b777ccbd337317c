"""Kinematic soccer episodes: world model → strategy → table on the field (runtime/sim/kinematic_episode.py)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from gaitlab.episodes import DEFAULT_GAITS
from runtime.sim.episode import load_primitives
from runtime.sim.kinematic_episode import KinematicEpisode, run_kinematic_episode
from runtime.soccer.field import RobotPose, load_field

NAMES = list(DEFAULT_GAITS)
EPISODES = 12
TIME_LIMIT_S = 1500.0


def test_primitives_come_from_the_tables_metadata(exported_tables: Path) -> None:
    primitives = {p.name: p for p in load_primitives(exported_tables, NAMES)}
    assert math.isclose(primitives["step_forward"].dx_m, 0.10, abs_tol=1e-6)
    assert math.isclose(primitives["turn_left_15"].dyaw_rad, math.radians(15), abs_tol=1e-6)
    assert primitives["kick_right"].kick_foot == "right"
    short = [p for name, p in primitives.items() if name.startswith("step_") or name.endswith("_15")]
    assert len(short) == 8 and all(p.duration_s < 16 for p in short)


def test_a_kick_at_the_foot_moves_the_ball_towards_the_heading(exported_tables: Path) -> None:
    primitives = load_primitives(exported_tables, NAMES)
    episode = KinematicEpisode(
        load_field("robocup_2012_adult"),
        primitives,
        RobotPose(0.0, 0.0, 0.0),
        np.array([0.21, -0.09]),
        np.random.default_rng(0),
    )
    kick = next(p for p in primitives if p.name == "kick_right")
    assert episode.kick(kick) is None
    model = episode.model
    moved = episode.ball_m - np.array([0.21, -0.09])
    assert abs(np.hypot(*moved) - model.kick_distance_m) < 3 * model.kick_distance_sigma_m
    assert abs(math.atan2(moved[1], moved[0])) < 3 * model.kick_direction_sigma_rad
    miss = next(p for p in primitives if p.name == "kick_left")  # the ball is now far from the left foot
    before = episode.ball_m.copy()
    episode.kick(miss)
    assert np.array_equal(episode.ball_m, before)


def test_attacker_scores_from_random_starts(exported_tables: Path) -> None:
    field = load_field("robocup_2012_adult")
    primitives = load_primitives(exported_tables, NAMES)
    rng = np.random.default_rng(1)
    rows = []
    for seed in range(EPISODES):
        robot = RobotPose(rng.uniform(-4.0, 4.0), rng.uniform(-2.7, 2.7), rng.uniform(-math.pi, math.pi))
        ball = np.array([rng.uniform(-3.5, 3.5), rng.uniform(-2.5, 2.5)])
        result = run_kinematic_episode(field, primitives, robot, ball, seed=seed, time_limit_s=TIME_LIMIT_S)
        rows.append(result)
        print(
            f"episode {seed:2d}: robot ({robot.x_m:+.2f}, {robot.y_m:+.2f}, {math.degrees(robot.yaw_rad):+4.0f} deg) "
            f"ball ({ball[0]:+.2f}, {ball[1]:+.2f}): {result.outcome:8s} {result.time_s:6.0f} s, "
            f"{result.tables} tables, {result.kicks} kicks"
        )
    scored = sum(r.scored for r in rows)
    print(f"scored {scored} of {EPISODES} within {TIME_LIMIT_S:.0f} s")
    assert scored >= 8
    assert not any(r.outcome == "own_goal" for r in rows)
