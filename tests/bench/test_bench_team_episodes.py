"""Benchmark: two robots of one team against one robot over the same ten seeded starts
(`gaitlab episodes --count 10 --jobs 2` and `--robots 2`; robot 0 of the team starts where the lone
robot starts, with the same ball; its team-mate at a seeded random place).

Asserted: the one robot scores from every start, with a median time to goal of at most 120 s and no
fall (issue 15's bar; the suite plays four of these starts); and (issue 17's bar) the team scores at least as often as the one robot and faster (median time
to goal), with no own goal, and no robot of the team falls (a fall would be reported with its cause,
the contact between the robots or the push before it, `TeamSummary.falls`). Reported: goals and times both ways, kicks per
robot, role changes, contacts between the robots, the wall time. About 12 minutes on 2 cores. Run with
`make bench`.

With an opponent (`--opponents 1`, the same ten starts, the opponent at a seeded place in the half it
defends): asserted, no own goal and no fall without a contact or a push before it; reported, goals,
median time to goal, falls with their causes, contacts (team-mates' and with the opponent), the
opponent's falls.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tests.rendering import run_episodes

EPISODES = 10


def _run(soccer_tables: Path, folder: Path, robots: int, *options: str) -> list[dict[str, Any]]:
    figures = folder / f"episodes_{robots}{''.join(options)}.json"
    return run_episodes(soccer_tables, figures, EPISODES, "--robots", str(robots), *options)


def _falls(episodes: list[dict[str, Any]]) -> list[tuple[int, float, int, str, bool]]:
    """(episode, time [s], robot, cause, got up) of every fall of a robot of the team."""
    return [
        (e["index"], round(fall["time_s"], 1), fall["robot"], fall["cause"], fall["stood_up"])
        for e in episodes
        for fall in e["team"]["falls"]
    ]


def test_two_robots_score_as_often_as_one_and_faster(soccer_tables: Path, tmp_path: Path) -> None:
    alone, team = (_run(soccer_tables, tmp_path, robots) for robots in (1, 2))
    goals = {
        name: sorted(e["time_s"] for e in episodes if e["outcome"] == "goal")
        for name, episodes in (("one robot", alone), ("two robots", team))
    }
    for name, times in goals.items():
        print(
            f"{name}: {len(times)} of {EPISODES} goals, median {np.median(times) if times else float('nan'):.0f} s"
        )
    falls = _falls(team)
    contacts = sum(len(e["team"]["contacts"]) for e in team)
    print(
        f"two robots: {contacts} contacts between the robots, falls (episode, time, robot, cause, got up): "
        f"{falls}"
    )
    # issue 15's bar for the one robot (the suite plays four of these starts): every start scores,
    # median time to goal at most 120 s, no fall
    assert len(goals["one robot"]) == EPISODES and np.median(goals["one robot"]) <= 120.0
    assert not any(e["outcome"] == "fell" for e in alone)
    assert not any(e["outcome"] == "own_goal" for e in (*alone, *team))
    assert len(goals["two robots"]) >= len(goals["one robot"])
    assert np.median(goals["two robots"]) <= np.median(goals["one robot"])
    assert falls == []


def test_two_robots_against_an_opponent(soccer_tables: Path, tmp_path: Path) -> None:
    episodes = _run(soccer_tables, tmp_path, 2, "--opponents", "1")
    times = sorted(e["time_s"] for e in episodes if e["outcome"] == "goal")
    own_goals = sum(e["outcome"] == "own_goal" for e in episodes)
    falls = _falls(episodes)
    team = 2  # the opponent is robot 2 of the scene
    contacts = [c for e in episodes for c in e["team"]["contacts"]]
    with_opponent = sum(max(c[2], c[3]) >= team for c in contacts)
    opponent_falls = [
        (e["index"], o["fell_s"]) for e in episodes for o in e["team"]["opponents"] if o["fell_s"] is not None
    ]
    print(
        f"two robots and an opponent: {len(times)} of {EPISODES} goals, median "
        f"{np.median(times) if times else float('nan'):.0f} s, {own_goals} own goals; contacts "
        f"{len(contacts)} ({with_opponent} with the opponent); falls (episode, time, robot, cause, got up) "
        f"{falls}; the opponent fell {opponent_falls}"
    )
    assert own_goals == 0
    assert all(cause != "unexplained" for _, _, _, cause, _ in falls), falls
