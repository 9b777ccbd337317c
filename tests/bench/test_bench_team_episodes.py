"""Benchmark: two robots of one team against one robot over the same ten seeded starts
(`gaitlab episodes --count 10 --jobs 2` and `--robots 2`; robot 0 of the team starts where the lone
robot starts, with the same ball; its team-mate at a seeded random place).

Asserted (issue 17's bar): the team scores at least as often as the one robot and faster (median time
to goal), with no own goal, and no robot of the team falls (a fall would be reported with its cause,
the contact between the robots or the push before it, `TeamSummary.falls`). Reported: goals and times both ways, kicks per
robot, role changes, contacts between the robots, the wall time. About 12 minutes on 2 cores. Run with
`make bench`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tests.rendering import run_episodes

EPISODES = 10


def _run(soccer_tables: Path, folder: Path, robots: int) -> list[dict[str, Any]]:
    return run_episodes(soccer_tables, folder / f"episodes_{robots}.json", EPISODES, "--robots", str(robots))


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
    falls = [
        (e["index"], round(fall["time_s"], 1), fall["robot"], fall["cause"], fall["stood_up"])
        for e in team
        for fall in e["team"]["falls"]
    ]
    contacts = sum(len(e["team"]["contacts"]) for e in team)
    print(
        f"two robots: {contacts} contacts between the robots, falls (episode, time, robot, cause, got up): "
        f"{falls}"
    )
    assert not any(e["outcome"] == "own_goal" for e in (*alone, *team))
    assert len(goals["two robots"]) >= len(goals["one robot"])
    assert np.median(goals["two robots"]) <= np.median(goals["one robot"])
    assert falls == []
