"""Two kinematic robots of one team and one ball (runtime/sim/team_episode.py): team messages over
loopback UDP, roles by time to the ball. Compared with the first robot alone from the same starts, with
the strategy's tables (the dynamic gaits: short tables, so the once-per-decision messages stay fresh);
with the slow static tables the team does worse than one robot (docs/soccer.md)."""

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


def _pose(rng: np.random.Generator) -> RobotPose:
    return RobotPose(rng.uniform(-4.0, 4.0), rng.uniform(-2.7, 2.7), rng.uniform(-math.pi, math.pi))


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
