"""The narrow-footed robot of issue 13: TULip on a 5 cm wide contact rectangle, which passed every check
(a ZMP check with limit 0) and fell in every MuJoCo run. The check now asks for the robot's
`required_zmp_margin_m`, the ZMP excursion the plan leaves to the controller:

- TULip's 0.20 m kick puts the ZMP 11 mm outside the narrow stance foot: refused, and it falls;
- the gentler 0.16 m kick of before keeps 11 mm inside it: more than TULip's 8 mm, and it plays without a
  fall with the table's inverse dynamics fed forward, while with static gravity alone fed forward (the
  case the 20 mm default margin of robots on default gains is designed against) the same table falls.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from runtime.joint_control import GravitySource
from runtime.robot.model import load_robot
from runtime.sim.playback import play_on_mujoco
from runtime.table import read_table
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY
from tests.rendering import run_gaitlab

WIDE = "[[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]"
NARROW = "[[0.10, 0.025], [-0.10, 0.025], [-0.10, -0.025], [0.10, -0.025]]"
KICK = REPOSITORY / "gaits" / "tulip" / "kick_right.yaml"
GENTLER = (
    ("reach_m: 0.20", "reach_m: 0.16"),
    (
        "durations_s: {initial: 1.0, backswing: 1.0, kick: 0.35, retract: 0.6, place: 0.6, final: 1.0}",
        "durations_s: {initial: 1.5, backswing: 1.2, kick: 0.35, retract: 0.8, place: 1.0, final: 1.5}",
    ),
)
"""The shipped kick of before main's 0.20 m (reach and durations)."""


def gaitlab(robots: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """The CLI in a child process, with `robots` first on the robot search path."""
    return run_gaitlab(*arguments, timeout_s=1200, robots=robots)


@pytest.fixture
def narrow(robot_copy: Path) -> Path:
    """The TULip copy on 5 cm wide feet."""
    yaml_path = robot_copy / "robot.yaml"
    text = yaml_path.read_text()
    assert text.count(WIDE) == 2
    yaml_path.write_text(text.replace(WIDE, NARROW))
    return robot_copy


def _zmp_check(table_path: Path) -> dict[str, float]:
    (zmp,) = [c for c in read_table(table_path).metadata["checks"]["checks"] if c["name"] == "zmp_margin"]
    return zmp


@pytest.mark.slow
def test_the_kick_whose_zmp_leaves_the_narrow_foot_is_refused_and_falls(narrow: Path, tmp_path: Path) -> None:
    checked = gaitlab(narrow.parent, "check", str(KICK), "--no-progress", "--format", "json")
    assert checked.returncode == 1, checked.stdout + checked.stderr
    exported = gaitlab(narrow.parent, "export", str(KICK), "--out", str(tmp_path), "--no-progress")
    assert exported.returncode == 1 and "check failed (zmp_margin)" in exported.stderr
    table_path = tmp_path / "kick_right.table.npz"
    zmp = _zmp_check(table_path)
    robot = load_robot(narrow)
    assert zmp["worst"] < 0 < zmp["limit"] == robot.required_zmp_margin_m
    assert play_on_mujoco(robot, load_sequence([table_path], robot, robot.control_period_s)).fell


@pytest.mark.slow
def test_a_kick_inside_the_margin_plays_with_its_inverse_dynamics_not_on_gravity_alone(
    narrow: Path, tmp_path: Path
) -> None:
    text = KICK.read_text()
    for old, new in GENTLER:
        assert text.count(old) == 1
        text = text.replace(old, new)
    kick = tmp_path / "kick_right.yaml"
    kick.write_text(text)
    exported = gaitlab(narrow.parent, "export", str(kick), "--out", str(tmp_path), "--no-progress")
    assert exported.returncode == 0, exported.stderr
    table_path = tmp_path / "kick_right.table.npz"
    robot = load_robot(narrow)
    assert robot.required_zmp_margin_m <= _zmp_check(table_path)["worst"] < 0.02  # passes, below 20 mm
    tables = load_sequence([table_path], robot, robot.control_period_s)
    assert not play_on_mujoco(robot, tables).fell
    assert play_on_mujoco(robot, tables, gravity=GravitySource.GRAVITY).fell
