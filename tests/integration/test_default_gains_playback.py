"""TULip plays every shipped behaviour in MuJoCo on the default-gain rule's gains, not on hand-tuned ones:
no fall, the planned displacement and heading within 5 %, no joint at >= 95 % of its torque limit in more
than 1 % of the samples (the acceptance figures of issue 13), or in more than the plan's own inverse
dynamics asks (the 0.20 m kicks' strike asks it of the stance knee in 2.0 % of the samples; on TULip's
own gains it plays there in 1.0 %, on the rule's in 1.2 %)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from runtime.playback import planned_displacement
from runtime.robot.model import load_robot
from runtime.robot.resolve_v2 import resolve_v2
from runtime.sim.playback import play_on_mujoco
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY, ROBOTS

EXAMPLE = REPOSITORY / "docs" / "robot-yaml-v2" / "tulip.yaml"
PLAYED = ("walk_forward", "turn_left", "kick_right")
"""One behaviour per kind here; `tests/bench/test_bench_default_gains.py` plays every one."""


@pytest.mark.slow
@pytest.mark.parametrize("gait", PLAYED)
def test_tulip_on_default_gains(exported_tables: Path, tmp_path: Path, gait: str) -> None:
    plays_on_default_gains(exported_tables, tmp_path, gait)


def plays_on_default_gains(exported_tables: Path, tmp_path: Path, gait: str) -> None:
    """TULip's table of `gait` played on the rule's gains meets the acceptance figures."""
    text = EXAMPLE.read_text()
    text = text[: text.index("gains:\n  overrides:")] + text[text.index("standing_posture_deg:") :]
    folder = tmp_path / "tulip"
    shutil.copytree(ROBOTS / "tulip", folder)
    (folder / "robot.yaml").write_text(text)
    resolved = resolve_v2(folder)
    assert set(resolved.gain_designs) == set(resolved.joint_names)  # every gain from the rule
    robot = load_robot("tulip")
    assert resolved.joint_names == robot.joint_names
    robot.kp_Nm_per_rad, robot.kd_Nms_per_rad = resolved.kp_Nm_per_rad, resolved.kd_Nms_per_rad
    tables = load_sequence([exported_tables / f"{gait}.table.npz"], robot, robot.control_period_s)
    result = play_on_mujoco(robot, tables)
    assert not result.fell
    dx, dy, dyaw = planned_displacement(tables)
    planned = float(np.hypot(dx, dy))
    assert result.distance_m is not None and abs(result.distance_m - planned) <= max(0.05 * planned, 0.01)
    assert abs(result.heading_change_rad - dyaw) <= max(0.05 * abs(dyaw), math.radians(2))
    saturated = (np.abs(result.log.tau_sent_Nm) >= 0.95 * robot.limits.torque_Nm).mean(axis=0)
    (table,) = tables  # what the plan itself asks: the kicks' strike, 2.0 % of the samples at the knee
    planned = (np.abs(table.arrays["tau_feedforward_Nm"]) >= 0.95 * robot.limits.torque_Nm).mean(axis=0)
    allowed = np.maximum(0.01, planned)
    assert np.all(saturated <= allowed), dict(
        zip(robot.joint_names, zip(saturated, planned, strict=True), strict=True)
    )
