"""Play joint tables in MuJoCo in-process, with ground truth for distance and slip (`gaitlab play`)."""

from __future__ import annotations

from runtime.joint_control import GravitySource
from runtime.playback import play_on
from runtime.player import PlaybackResult
from runtime.robot.model import Robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable


def play_on_mujoco(
    robot: Robot,
    tables: list[JointTable],
    duration_s: float | None = None,
    gravity: GravitySource = GravitySource.TABLE,
    stabilizer: bool = False,
) -> PlaybackResult:
    """Play in-process in MuJoCo, with ground truth for distance and slip; `stabilizer` as `play_on`."""
    sim = MujocoSim(robot)
    return play_on(robot, sim, tables, duration_s, gravity, sim.ground_truth, stabilizer)
