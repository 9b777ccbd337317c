"""Two kinematic robots of one team and one ball (runtime/sim/team_episode.py): team messages over
loopback UDP, roles by time to the ball, giving way to each other. Compared with the first robot alone
from the same starts, with the strategy's tables (the dynamic gaits: short tables, so the
once-per-decision messages stay fresh); with the slow static tables the team does worse than one robot
(docs/soccer.md)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from gaitlab.episodes import find_tables
from runtime.sim.kinematic_episode import run_kinematic_episode
from runtime.sim.team_episode import KinematicTeamEpisode
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.primitive import Primitive
from runtime.soccer.team_message import Role
from runtime.table import read_table

EPISODES = 12
TIME_LIMIT_S = 1500.0
CLEARANCE_M = 0.5
"""Closest two robots may come [m]: TULips facing each other touch feet at 0.2 m; giving way keeps
0.8 m from where the mate's messages put it, less the estimates' and the noisy motion's errors."""


def _pose(rng: np.random.Generator) -> RobotPose:
    return RobotPose(rng.uniform(-4.0, 4.0), rng.uniform(-2.7, 2.7), rng.uniform(-math.pi, math.pi))


def _closest_m(paths: list[np.ndarray], step_s: float = 0.02) -> float:
    """The nearest two robots come, each moving straight at a constant rate from one decision's end to
    the next (as giving way plans a table), sampled every `step_s` while both play [m]."""
    end = min(path[-1, 0] for path in paths)
    t = np.arange(0.0, end, step_s)
    xy = [np.column_stack([np.interp(t, path[:, 0], path[:, k]) for k in (1, 2)]) for path in paths]
    return float(np.min(np.hypot(*(xy[0] - xy[1]).T)))


def test_two_robots_score_at_least_as_often_as_one(soccer_tables: Path) -> None:
    field = load_field("robocup_2012_adult")
    primitives = [
        Primitive.from_metadata(name, read_table(path).metadata)
        for name, path in find_tables(soccer_tables).items()
        if name != "stand"
    ]
    rng = np.random.default_rng(1)
    single, team = [], []
    for seed in range(EPISODES):
        robot = _pose(rng)
        ball = np.array([rng.uniform(-3.5, 3.5), rng.uniform(-2.5, 2.5)])
        mate = _pose(rng)
        alone = run_kinematic_episode(field, primitives, robot, ball, seed=seed, time_limit_s=TIME_LIMIT_S)
        together = KinematicTeamEpisode(field, primitives, [robot, mate], ball, seed).run(TIME_LIMIT_S)
        single.append(alone)
        team.append(together)
        print(
            f"start {seed}: alone {alone.outcome} {alone.time_s:.0f} s | team {together.outcome} "
            f"{together.time_s:.0f} s, kicks {together.kicks}, {len(together.role_changes)} role changes"
        )
        assert together.outcome != "own_goal"
        closest = _closest_m(together.paths)
        print(f"  the robots' true paths come within {closest:.2f} m of each other")
        assert closest >= CLEARANCE_M  # they give way (before they did, 3 of the 12 passed within 0.1 m)
        # until the ball is known both search as attackers; then one of them defends
        assert any(role is Role.DEFENDER for _, _, role in together.role_changes), together.role_changes
    scored_team = [r.time_s for r in team if r.scored]
    scored_alone = [r.time_s for r in single if r.scored]
    print(
        f"alone: {len(scored_alone)} of {EPISODES}, median {np.median(scored_alone):.0f} s; "
        f"team: {len(scored_team)} of {EPISODES}, median {np.median(scored_team) if scored_team else math.nan:.0f} s"
    )
    # the bar for two robots: as many goals as one robot, and faster (median time to goal)
    assert len(scored_team) >= len(scored_alone)
    assert np.median(scored_team) <= np.median(scored_alone)
