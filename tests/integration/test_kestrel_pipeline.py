"""Issue 13's proof: a robot nobody here tuned, from its URDF alone, through every command to MuJoCo.

Kestrel's URDF and meshes are copied into a fresh folder; `robot init` writes robot.yaml, the one value it
asks for (the servos' armature) is filled in, and `robot info`, `gaits init`, `check`, `export` and `play`
run as a user runs them. Every behaviour must do what it says within 5 % without a fall and without a
joint at >= 95 % of its torque limit in more than 1 % of the samples; here five of them play (one per
kind, one dynamic), the full sweep of all of them is `tests/bench/test_bench_kestrel.py`.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from runtime.playback import planned_displacement
from runtime.robot.model import Robot, load_robot
from runtime.sim.playback import play_on_mujoco
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY, ROBOTS
from tests.rendering import run_gaitlab

ARMATURE_LINE = "default_drive: {armature_kgm2: 0}"
FILLED_IN = 'default_drive: {armature_kgm2: 0.045}  # filled in: robots/kestrel/README.md, "Actuators"'
PLAYED = ("walk_forward", "turn_left", "side_step_left", "kick_right", "walk_forward_dynamic")


def gaitlab(robots: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """The CLI in a child process, with `robots` first on the robot search path."""
    return run_gaitlab(*arguments, timeout_s=1200, robots=robots)


def does_what_it_says(robot: Robot, path: Path) -> None:
    """No fall, displacement and heading within 5 % of the plan, no joint saturated in > 1 % of samples."""
    tables = load_sequence([path], robot, robot.control_period_s)
    result = play_on_mujoco(robot, tables)
    assert not result.fell, path.name
    dx, dy, dyaw = planned_displacement(tables)
    planned = float(np.hypot(dx, dy))
    assert result.distance_m is not None
    assert abs(result.distance_m - planned) <= max(0.05 * planned, 0.01), (
        path.name,
        result.distance_m,
        planned,
    )
    assert abs(result.heading_change_rad - dyaw) <= max(0.05 * abs(dyaw), math.radians(2)), path.name
    saturated = dict(zip(robot.joint_names, result.torque_saturation_share, strict=True))
    assert max(saturated.values()) <= 0.01, (path.name, saturated)


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with robots/kestrel (made by robot init), gaits (gaits init) and tables (export)."""
    root = tmp_path_factory.mktemp("kestrel_from_urdf")
    folder = root / "robots" / "kestrel"
    folder.mkdir(parents=True)
    for name in ("kestrel.urdf", "package.xml"):
        shutil.copy(ROBOTS / "kestrel" / name, folder)
    shutil.copytree(ROBOTS / "kestrel" / "meshes", folder / "meshes")
    robots = root / "robots"

    init = gaitlab(
        robots, "robot", "init", str(folder / "kestrel.urdf"), "--name", "kestrel", "--out", str(folder)
    )
    assert init.returncode == 0, init.stderr
    asked = [line for line in init.stdout.splitlines() if line.strip().startswith("fill in:")]
    assert len(asked) == 4 and all("armature_kgm2" in line for line in asked), init.stdout
    text = (folder / "robot.yaml").read_text()
    assert text.count(ARMATURE_LINE + "\n") == 1
    (folder / "robot.yaml").write_text(text.replace(ARMATURE_LINE + "\n", FILLED_IN + "\n"))
    return root


def test_robot_init_output_with_the_asked_value_is_the_shipped_robot_yaml(pipeline: Path) -> None:
    shipped = (ROBOTS / "kestrel" / "robot.yaml").read_text()
    assert (pipeline / "robots" / "kestrel" / "robot.yaml").read_text() == shipped


def test_robot_info_from_the_urdf_alone(pipeline: Path) -> None:
    info = gaitlab(pipeline / "robots", "robot", "info", "kestrel")
    assert info.returncode == 0, info.stderr
    assert str(pipeline / "robots" / "kestrel") in info.stdout
    assert "mass       7.965 kg" in info.stdout and "height     0.920 m" in info.stdout
    assert info.stdout.count("URDF effort, velocity") == 21  # no motors: every limit from the URDF


@pytest.fixture(scope="module")
def tables(pipeline: Path) -> Path:
    robots, gaits, out = pipeline / "robots", pipeline / "gaits", pipeline / "tables"
    init = gaitlab(robots, "gaits", "init", "kestrel", "--out", str(gaits), "--jobs", "2")
    assert init.returncode == 0, init.stdout + init.stderr
    behaviours = len(list((REPOSITORY / "gaits" / "tulip").glob("*.yaml")))  # the reference's, scaled
    assert f"{behaviours} of {behaviours} behaviours pass gaitlab check" in init.stdout
    check = gaitlab(robots, "check", str(gaits), "--jobs", "2", "--no-progress")
    assert check.returncode == 0, check.stdout + check.stderr
    export = gaitlab(robots, "export", str(gaits), "--out", str(out), "--jobs", "2", "--no-progress")
    assert export.returncode == 0, export.stderr
    return out


def test_gaits_init_writes_the_shipped_kestrel_gaits(pipeline: Path, tables: Path) -> None:
    written = sorted((pipeline / "gaits").glob("*.yaml"))
    assert [p.name for p in written] == sorted(
        p.name for p in (REPOSITORY / "gaits" / "kestrel").glob("*.yaml")
    )
    for path in written:  # the first line points editors to the schema, relative to the file
        shipped = (REPOSITORY / "gaits" / "kestrel" / path.name).read_text()
        assert path.read_text().split("\n", 1)[1] == shipped.split("\n", 1)[1], path.name


def test_play_reads_the_robot_from_the_table(pipeline: Path, tables: Path) -> None:
    played = gaitlab(pipeline / "robots", "play", str(tables / "walk_forward.table.npz"))
    assert played.returncode == 0, played.stdout + played.stderr
    assert "falls              none" in played.stdout
    assert "torque ≥ 95 %       no joint in any sample" in played.stdout


@pytest.mark.slow
@pytest.mark.parametrize("gait", PLAYED)
def test_behaviour_does_what_it_says_in_mujoco(pipeline: Path, tables: Path, gait: str) -> None:
    does_what_it_says(load_robot(pipeline / "robots" / "kestrel"), tables / f"{gait}.table.npz")
