"""The narrow-footed robot of issue 13: TULip on a 5 cm wide contact rectangle. Its kick's plan keeps
the ZMP 11 mm inside the stance foot, which passed the old `zmp_margin` check (limit 0), and it falls
in MuJoCo. The check now asks for the robot's `required_zmp_margin_m` (the 20 mm ZMP excursion the
default gains are designed against) and refuses it; TULip's own feet keep 21 mm."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from runtime.robot.model import load_robot
from runtime.sim.playback import play_on_mujoco
from runtime.table import read_table
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY
from tests.rendering import run_gaitlab

WIDE = "[[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]"
NARROW = "[[0.10, 0.025], [-0.10, 0.025], [-0.10, -0.025], [0.10, -0.025]]"
KICK = REPOSITORY / "gaits" / "tulip" / "kick_right.yaml"


def gaitlab(robots: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """The CLI in a child process, with `robots` first on the robot search path."""
    return run_gaitlab(*arguments, timeout_s=1200, robots=robots)


@pytest.mark.slow
def test_the_kick_on_narrow_feet_is_refused_and_would_fall(robot_copy: Path, tmp_path: Path) -> None:
    yaml_path = robot_copy / "robot.yaml"
    text = yaml_path.read_text()
    assert text.count(WIDE) == 2
    yaml_path.write_text(text.replace(WIDE, NARROW))
    checked = gaitlab(robot_copy.parent, "check", str(KICK), "--no-progress", "--format", "json")
    assert checked.returncode == 1, checked.stdout + checked.stderr
    exported = gaitlab(robot_copy.parent, "export", str(KICK), "--out", str(tmp_path), "--no-progress")
    assert exported.returncode == 1 and "check failed (zmp_margin)" in exported.stderr
    table_path = tmp_path / "kick_right.table.npz"
    (zmp,) = [c for c in read_table(table_path).metadata["checks"]["checks"] if c["name"] == "zmp_margin"]
    assert 0 < zmp["worst"] < zmp["limit"] == pytest.approx(0.02)  # inside the foot: the old check passed
    robot = load_robot(robot_copy)
    assert robot.required_zmp_margin_m == pytest.approx(0.02)
    result = play_on_mujoco(robot, load_sequence([table_path], robot, robot.control_period_s))
    assert result.fell
