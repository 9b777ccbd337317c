"""`play`'s summary (and the report, from the same `PlaybackResult`) shows the share of samples at
≥ 95 % of each joint's torque limit, not only the peak: a Kestrel whose left knee may give only 2 %
more than it carries standing holds it at its limit most of the time, and only that joint is named."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np

from runtime.joint_control import gravity_compensation
from runtime.playback import format_result
from runtime.player import SATURATION_RATIO, Player
from runtime.robot.model import load_robot
from runtime.sim.mujoco_backend import MujocoSim
from tests.paths import ROBOTS
from tests.runtime.tables import synthetic_table

KNEE = "leg_l4"
KNEE_LIMIT = '<limit lower="0" upper="2.4" effort="12.9" velocity="3.87"/>'


def test_the_share_at_the_limit_is_counted_per_joint_and_shown(tmp_path: Path) -> None:
    folder = tmp_path / "kestrel"
    shutil.copytree(ROBOTS / "kestrel", folder)
    standing = load_robot(folder)
    held_Nm = abs(
        gravity_compensation(standing).torque_Nm(standing.q_standing_rad)[standing.joint_index(KNEE)]
    )
    urdf = folder / "kestrel.urdf"
    text = urdf.read_text()
    start = text.index(f'<joint name="{KNEE}"')
    at = text.index(KNEE_LIMIT, start)
    urdf.write_text(
        text[:at]
        + KNEE_LIMIT.replace('effort="12.9"', f'effort="{1.02 * held_Nm:.4f}"')
        + text[at + len(KNEE_LIMIT) :]
    )
    robot = load_robot(folder)
    table = synthetic_table(robot, 2.0, sway_rad=np.radians(2.0))
    result = Player(robot, MujocoSim(robot)).play([table])

    counted = np.mean(np.abs(result.log.tau_sent_Nm) >= SATURATION_RATIO * robot.limits.torque_Nm, axis=0)
    assert np.array_equal(result.torque_saturation_share, counted)
    knee = robot.joint_index(KNEE)
    assert counted[knee] > 0.5 and np.all(np.delete(counted, knee) == 0), counted
    shown = re.search(r"torque ≥ 95 %\s+(.*)", format_result(result, [table]))
    assert shown is not None and shown.group(1) == f"{KNEE} {100 * counted[knee]:.1f} % of the samples"
