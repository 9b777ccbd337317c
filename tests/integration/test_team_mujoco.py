"""Two robots of one team in one MuJoCo episode, with an opponent (`gaitlab episodes --robots 2
--opponents 1`, runtime/sim/simulated_team_episode.py), briefly: 30 simulated seconds of the first
seeded start. The ten-episode comparison with one robot is tests/bench/test_bench_team_episodes.py.

Each robot renders its own cameras, localizes itself and decides alone; they hear each other only
through team messages over loopback UDP, so that every message one robot reads is one the other sent.

A fall in a team episode (`SimulatedTeamEpisode(getup_tables=...)`) runs the get-up sequence in a
child process (`python -m tests.integration.test_team_mujoco`: MUJOCO_GL must be set before mujoco is
imported).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gaitlab.strict_json import loads_strict
from tests.rendering import run_gaitlab, run_renderer

RERUN = Path(sys.executable).parent / "rerun"
TIME_LIMIT_S = 30.0


@pytest.fixture(scope="module")
def team_run(soccer_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("team")
    record, figures = folder / "team.rrd", folder / "team.json"
    done = run_gaitlab(
        "episodes", "--tables", str(soccer_tables), "--robots", "2", "--opponents", "1", "--count", "1",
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
    (opponent,) = team["opponents"]
    assert opponent["decisions"] > 5 and opponent["fell_s"] is None
    # it defends the goal at +x: it ends nearer that goal than it started
    goal = np.array([4.5, 0.0])
    start, end = (np.array(opponent[key][:2]) for key in ("start_xy_yaw", "final_xy_yaw"))
    assert np.linalg.norm(end - goal) < np.linalg.norm(start - goal) - 1.0, opponent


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
        "/field/opponent0/truth",
        "/field/opponent0/trail",
        "/strategy/opponent0",
    ):
        assert f" - {entity}\n" in printed + "\n" or f" - {entity} " in printed, entity


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (("--robots", "0"), "--robots must be 1 to"),
        (("--robots", "2", "--role", "defender"), "--role and --pose-error are for one robot"),
        (("--opponents", "3"), "--opponents must be 0 to"),
    ],
)
def test_bad_team_arguments_exit_2(soccer_tables: Path, arguments: tuple[str, ...], message: str) -> None:
    done = run_gaitlab("episodes", "--tables", str(soccer_tables), "--count", "1", *arguments)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr


# ----------------------------------------------------------------------------------------------
# A fall in a team episode

DOWN_START = (1.2, 0.0, 0.0)
"""Robot 1 starts here, 0.8 m behind the ball on the way to the goal (the attacker by far), lying face
down; robot 0 at `UP_START`, 2.7 m from the ball, facing it."""
UP_START = (-0.5, 1.0, -0.38)
DOWN_BALL = (2.0, 0.0)
DOWN_TIME_S = 14.0


def run_fall(tables: Path) -> dict[str, np.ndarray]:
    """The team episode of `test_a_fallen_robot_runs_the_get_up_and_its_mate_takes_the_ball`, in this
    process (MUJOCO_GL set): robot 1 laid face down at its start, no get-up table accepted."""
    import pinocchio as pin

    from gaitlab.episodes import find_tables
    from runtime.maths.rotations import rpy_to_matrix
    from runtime.robot.model import load_robot
    from runtime.sim.simulated_team_episode import SimulatedTeamEpisode
    from runtime.soccer.field import RobotPose, load_field
    from runtime.soccer.vision import load_vision_config
    from runtime.table import read_table

    robot = load_robot("tulip")
    team = SimulatedTeamEpisode(
        robot,
        load_field("robocup_2012_adult"),
        load_vision_config("tulip"),
        {name: read_table(path) for name, path in find_tables(tables).items()},
        [RobotPose(*UP_START), RobotPose(*DOWN_START)],
        np.array(DOWN_BALL),
        seed=3,
        getup_tables={},
    )
    quat = pin.Quaternion(rpy_to_matrix(np.array([0.0, math.pi / 2, 0.0]))).coeffs()[[3, 0, 1, 2]]
    team.lockstep.sims[1].place(np.array([DOWN_START[0], DOWN_START[1], 0.3]), quat, robot.q_standing_rad)
    result = team.run(DOWN_TIME_S)
    down, up = team.members[1], team.members[0]
    (fall,) = result.falls
    return {
        "events": np.array([event.what for event in down.events]),
        "fallen_sent": np.array([message.fallen for _, message in down.link.sent]),
        "up_roles": np.array([role.name for _, index, role in result.role_changes if index == 0]),
        "up_states": np.array([step.decision.state.value for step in up.steps]),
        "up_tables": np.array([step.decision.table or "" for step in up.steps]),
        "fall": np.array([fall.time_s, fall.robot, fall.stood_up]),
        "fall_cause": np.array(fall.cause),
        "outcomes": np.array([own.outcome for own in result.robots]),
    }


def test_a_fallen_robot_runs_the_get_up_and_its_mate_takes_the_ball(
    soccer_tables: Path, tmp_path: Path
) -> None:
    """Robot 1, the attacker by its place, lies face down: its first table trips the supervisor, the
    on-board get-up sequence runs in the team episode (damping, lying still, the side read, the table
    chosen; with no get-up table accepted it gives up) and every step is an event; while it lies it
    says so in its messages, and robot 0 takes the attacker's role and goes for the ball."""
    request, out = tmp_path / "fall.json", tmp_path / "fall.npz"
    request.write_text(json.dumps({"tables": str(soccer_tables)}))
    figures = run_renderer("tests.integration.test_team_mujoco", request, out)
    events = list(figures["events"])
    assert events[:5] == ["fell", "damping", "lying_still", "side_down", "getting_up"], events
    assert events[-1] == "gave_up" and "player_may_continue" not in events
    sent = figures["fallen_sent"]
    assert not sent[0] and sent[-1] and int(sent.sum()) >= 2 * (DOWN_TIME_S - 10.0)
    time_s, robot, stood_up = figures["fall"]
    assert robot == 1 and not stood_up and time_s < 1.0 and str(figures["fall_cause"]) == "unexplained"
    assert list(figures["outcomes"]) == ["time_out", "fell"]
    assert list(figures["up_roles"]) == ["ATTACKER"]  # never yielding the ball to the fallen robot
    walks = [
        t for t, s in zip(figures["up_tables"], figures["up_states"], strict=True) if s == "approach" and t
    ]
    assert walks, list(zip(figures["up_states"], figures["up_tables"], strict=True))


if __name__ == "__main__":
    arguments = json.loads(Path(sys.argv[1]).read_text())
    np.savez(sys.argv[2], allow_pickle=False, **run_fall(Path(arguments["tables"])))
