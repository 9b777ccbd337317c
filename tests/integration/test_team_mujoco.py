"""Two robots of one team in one MuJoCo episode (`gaitlab episodes --robots 2`,
runtime/sim/simulated_team_episode.py), briefly: 30 simulated seconds of the first seeded start. The
ten-episode comparison with one robot is tests/bench/test_bench_team_episodes.py.

Each robot renders its own cameras, localizes itself and decides alone; they hear each other only
through team messages over loopback UDP, so that every message one robot reads is one the other sent.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from gaitlab.strict_json import loads_strict
from tests.rendering import run_gaitlab

RERUN = Path(sys.executable).parent / "rerun"
TIME_LIMIT_S = 30.0


@pytest.fixture(scope="module")
def team_run(soccer_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("team")
    record, figures = folder / "team.rrd", folder / "team.json"
    done = run_gaitlab(
        "episodes", "--tables", str(soccer_tables), "--robots", "2", "--count", "1",
        "--time-limit", str(TIME_LIMIT_S), "--record", str(record), "--json", str(figures),
    )  # fmt: skip
    print("\n" + done.stdout)
    assert done.returncode == 0, done.stderr[-3000:]
    (episode,) = loads_strict(figures.read_text())["episodes"]
    return {"done": done, "record": record, "episode": episode}


def test_two_robots_share_the_ball_and_split_the_roles(team_run: dict[str, Any]) -> None:
    episode = team_run["episode"]
    team = episode["team"]
    robots = team["robots"]
    assert len(robots) == 2 and episode["time_s"] >= TIME_LIMIT_S
    for robot, mate in ((robots[0], robots[1]), (robots[1], robots[0])):
        assert robot["decisions"] > 5 and robot["outcome"] == episode["outcome"]
        # two messages a second, and only the team-mate's arrive (a robot ignores its own); unread at
        # the end: those sent since the robot's last decision, during at most its longest table (the
        # 3.2 m walk, 8.2 s)
        assert robot["messages_sent"] >= 2 * TIME_LIMIT_S
        unread = mate["messages_sent"] - robot["messages_received"]
        assert 0 <= unread <= 2 * 8.2 + 2, (robot, mate)
        assert robot["localization_error_m"] < 0.3
    latest = {index: role for _, index, role in team["role_changes"]}
    assert sorted(latest.values()) == ["attacker", "defender"], team["role_changes"]
    assert team["falls"] == []
    assert "team: kicks" in team_run["done"].stdout


def test_the_recording_shows_both_robots_their_roles_and_messages(team_run: dict[str, Any]) -> None:
    record = team_run["record"]
    subprocess.run([str(RERUN), "rrd", "verify", str(record)], capture_output=True, check=True)
    printed = subprocess.run(
        [str(RERUN), "rrd", "print", str(record)], capture_output=True, text=True, check=True
    ).stdout
    for entity in (
        "/camera/image",
        "/field/robot/truth",
        "/field/robot1/truth",
        "/field/robot1/trail",
        "/field/robot1/messages",
        "/strategy/decisions",
        "/strategy/robot1",
        "/strategy/team/roles",
        "/strategy/team/messages",
        "/plots/role/robot1",
    ):
        assert f" - {entity}\n" in printed + "\n" or f" - {entity} " in printed, entity


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (("--robots", "0"), "--robots must be 1 to"),
        (("--robots", "2", "--role", "defender"), "--role and --pose-error are for one robot"),
    ],
)
def test_bad_team_arguments_exit_2(soccer_tables: Path, arguments: tuple[str, ...], message: str) -> None:
    done = run_gaitlab("episodes", "--tables", str(soccer_tables), "--count", "1", *arguments)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
