"""The dribble-and-kick challenge end to end in MuJoCo (`gaitlab episodes`, runtime/sim/simulated_episode.py).

Every episode plays the dynamic joint tables with PD and their inverse dynamics on the field scene, with
the simulated ball; vision runs on the rendered head-camera frames, the particle filter and the ball
filter on the detections, and the strategy picks the next table from the world model alone. The
episodes run in the CLI's worker processes (MUJOCO_GL=egl), so that this process's mujoco import does
not matter; the test reads the figures back from the command's JSON.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gaitlab.episodes import DEFAULT_GAITS, find_tables
from gaitlab.errors import UsageError
from gaitlab.strict_json import loads_strict
from runtime.sim.episode import load_primitives
from runtime.sim.kinematic_episode import KinematicEpisode
from runtime.soccer.decision import State
from runtime.soccer.field import RobotPose, load_field
from tests.rendering import run_gaitlab

RERUN = Path(sys.executable).parent / "rerun"
EPISODES = 2
"""Seeded starts played here (starts 0 and 1, 144 and 89 s of play); issue 15's bar over ten starts,
all scoring with a median time to goal of at most 120 s, runs in `make bench`
(tests/bench/test_bench_team_episodes.py): one of those starts takes 731 s of play."""
TIME_LIMIT_S = 900.0


@pytest.fixture(scope="module")
def attacker_run(soccer_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("episodes")
    record, figures = folder / "episode_0.rrd", folder / "episodes.json"
    done = run_gaitlab(
        "episodes",
        "--tables",
        str(soccer_tables),
        "--count",
        str(EPISODES),
        "--time-limit",
        str(TIME_LIMIT_S),
        "--jobs",
        "2",
        "--record",
        str(record),
        "--json",
        str(figures),
    )
    print("\n" + done.stdout)
    assert done.returncode in (0, 1), done.stderr[-3000:]
    return {"done": done, "record": record, **loads_strict(figures.read_text())}


def test_attacker_scores_from_random_starts_without_falling(attacker_run: dict[str, Any]) -> None:
    episodes = attacker_run["episodes"]
    assert len(episodes) == EPISODES
    goals = [e for e in episodes if e["outcome"] == "goal"]
    # every start scores with the dynamic gaits (the median time to goal is a figure of the ten
    # starts in make bench)
    assert len(goals) == EPISODES, [(e["index"], e["outcome"], round(e["time_s"])) for e in episodes]
    assert not any(e["outcome"] in ("fell", "own_goal") for e in episodes)
    assert attacker_run["done"].returncode == 0
    assert f"scored {len(goals)} of {EPISODES} within {TIME_LIMIT_S:.0f} s" in attacker_run["done"].stdout
    for goal in goals:  # the ball lies in the goal at +x, and the robot knew where it was
        assert goal["final_ball_xy_m"][0] > load_field("robocup_2012_adult").dimensions.length_m / 2
        assert goal["localization_error_m"] < 0.3


def test_the_first_episode_is_recorded_for_rerun(attacker_run: dict[str, Any]) -> None:
    record = attacker_run["record"]
    subprocess.run([str(RERUN), "rrd", "verify", str(record)], capture_output=True, check=True)
    printed = subprocess.run(
        [str(RERUN), "rrd", "print", str(record)], capture_output=True, text=True, check=True
    )
    for entity in (
        "/camera/image",
        "/camera/image/ball",
        "/camera/image/line_points",
        "/field/particles",
        "/field/robot/truth",
        "/field/robot/estimate",
        "/field/ball/truth",
        "/strategy/decisions",
        "/field/lines",
    ):
        assert f" - {entity}\n" in printed.stdout + "\n" or f" - {entity} " in printed.stdout, entity


def test_missing_tables_are_named(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match="no such folder"):
        find_tables(tmp_path / "nowhere")
    with pytest.raises(UsageError, match=r"no joint table for step_forward, .*stand"):
        find_tables(tmp_path)
    done = run_gaitlab("episodes", "--tables", str(tmp_path), "--count", "1")
    assert done.returncode == 2 and "gaitlab retime" in done.stderr and "Traceback" not in done.stderr


def test_a_broken_table_is_refused_before_any_episode(soccer_tables: Path, tmp_path: Path) -> None:
    for table in soccer_tables.iterdir():
        (tmp_path / table.name).symlink_to(table)
    broken = tmp_path / "step_left_dynamic.table.npz"
    broken.unlink()
    broken.write_text("not a table\n")
    out = tmp_path / "figures.json"
    done = run_gaitlab("episodes", "--tables", str(tmp_path), "--count", "1", "--json", str(out))
    assert done.returncode == 2, done.stdout + done.stderr
    assert str(broken) in done.stderr and "Traceback" not in done.stderr
    assert "episode(s) in MuJoCo" not in done.stdout and not out.exists()


def _defender_error(robot: RobotPose, ball: np.ndarray, own_goal: np.ndarray) -> float:
    """Distance of the robot from the segment own goal → ball [m]."""
    along = ball - own_goal
    t = float(np.clip(np.dot([robot.x_m, robot.y_m] - own_goal, along) / np.dot(along, along), 0.0, 1.0))
    return float(np.linalg.norm(own_goal + t * along - [robot.x_m, robot.y_m]))


def test_defender_gets_between_ball_and_own_goal_kinematic(exported_tables: Path) -> None:
    field = load_field("robocup_2012_adult")
    primitives = load_primitives(exported_tables, list(DEFAULT_GAITS))
    own_goal = np.array([-field.dimensions.length_m / 2, 0.0])
    rng = np.random.default_rng(3)
    errors = []
    for seed in range(6):
        start = RobotPose(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-math.pi, math.pi))
        ball = np.array([rng.uniform(-1.5, 3.0), rng.uniform(-2.0, 2.0)])
        episode = KinematicEpisode(
            field, primitives, start, ball, np.random.default_rng(seed), role="defender"
        )
        result = episode.run(time_limit_s=600.0)
        robot, _ = episode.truth()
        errors.append(_defender_error(robot, ball, own_goal))
        assert State.DEFEND in result.states and result.outcome == "time_out"
    print(f"\ndefender off the ball–goal line after 600 s [m]: {', '.join(f'{e:.2f}' for e in errors)}")
    assert max(errors) < 0.4


def test_defender_in_mujoco(soccer_tables: Path, tmp_path: Path) -> None:
    """From near the opponent's goal (seed 4: 8 m from its post), the defender walks back and ends within
    0.4 m of the line from its own goal to the ball within 200 s, without falling (it is there and
    standing at 150 s)."""
    figures = tmp_path / "defender.json"
    done = run_gaitlab(
        "episodes",
        "--tables",
        str(soccer_tables),
        "--role",
        "defender",
        "--count",
        "1",
        "--seed",
        "4",
        "--time-limit",
        "200",
        "--json",
        str(figures),
    )
    print("\n" + done.stdout)
    assert done.returncode == 0, done.stderr[-3000:]
    (episode,) = loads_strict(figures.read_text())["episodes"]
    field = load_field("robocup_2012_adult")
    own_goal = np.array([-field.dimensions.length_m / 2, 0.0])
    robot = RobotPose(*episode["final_robot_xy_yaw"])
    error = _defender_error(robot, np.array(episode["final_ball_xy_m"]), own_goal)
    print(f"defender off the ball–goal line: {error:.2f} m")
    assert episode["outcome"] == "time_out" and error < 0.4


def test_localization_recovers_from_a_wrong_start_while_playing(soccer_tables: Path, tmp_path: Path) -> None:
    """The filter starts 2 m to the left and 90° off (spread 0.2 m, 10°) while the attacker plays in
    MuJoCo from three random starts: from the first stop after 30 s of walking (tables that translate;
    head sweeps and turns in place come first) the pose error stays below 0.3 m and 10°."""
    figures = tmp_path / "wrong.json"
    done = run_gaitlab(
        "episodes", "--tables", str(soccer_tables), "--count", "3", "--seed", "2", "--time-limit", "120",
        "--pose-error", "0", "2", "90", "--json", str(figures),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    walks = {p.name: p.duration_s for p in load_primitives(soccer_tables) if p.translation_m > 0.01}
    for episode in loads_strict(figures.read_text())["episodes"]:
        errors = episode["pose_errors"]
        print(
            f"\nepisode {episode['index']}: time [s], table, position error [m], heading error [deg]: "
            + ", ".join(
                f"{t:.0f} {table or 'head'} {e:.2f} {math.degrees(y):.0f}" for t, table, e, y in errors
            )
        )
        walked_s = np.cumsum([walks.get(table, 0.0) for _, table, _, _ in errors])
        late = [(e, y) for (_, _, e, y), walked in zip(errors, walked_s, strict=True) if walked >= 30.0]
        assert late and all(e < 0.3 and y < math.radians(10) for e, y in late), errors
