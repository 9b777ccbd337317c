"""`walk.torso_roll_deg` leans the torso over the foot that carries the robot, and the static torque
reserve `max_torque_fraction` is what `gaitlab check` holds the planned torques to."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gaitlab.phases.load import load_gait
from gaitlab.phases.schema import PhaseKind
from runtime.maths.rotations import rpy_to_matrix

WALK = """robot: tulip
walk:
  steps: 3
  step_length_m: 0.06
  direction_deg: {direction}
  lift_height_m: 0.03
  com_height_m: 0.63
  torso_roll_deg: {roll}
  durations_s: {{initial: 1.0, single_support: 1.6, double_support: 1.2, final: 1.0}}
"""


def _gait(tmp_path: Path, roll_deg: float, direction_deg: float) -> object:
    path = tmp_path / f"roll_{roll_deg}_{direction_deg}.yaml"
    path.write_text(WALK.format(roll=roll_deg, direction=direction_deg))
    return load_gait(path)


def test_the_torso_leans_over_the_stance_foot_by_the_roll(tmp_path: Path) -> None:
    """In every phase that ends on one foot, the torso's z axis in that sole's frame points toward
    the stance sole, away from the other foot, by sin(roll) sideways; the final phase stands upright."""
    roll_deg = 8.0
    for direction_deg in (0.0, 90.0):
        gait = _gait(tmp_path, roll_deg, direction_deg)
        for phase in gait.phases:  # type: ignore[attr-defined]
            up = rpy_to_matrix(phase.end.rpy_torso_in_stance_rad)[:, 2]
            if phase.kind is PhaseKind.FINAL:
                assert abs(up[1]) < 1e-9, phase.name
                continue
            other_y = phase.end.position_swing_in_stance_m[1]
            assert np.sign(up[1]) == -np.sign(other_y), (direction_deg, phase.name, up, other_y)
            assert abs(abs(up[1]) - np.sin(np.radians(roll_deg))) < 1e-9, (phase.name, up)


def test_no_roll_leaves_the_torso_upright(tmp_path: Path) -> None:
    gait = _gait(tmp_path, 0.0, 0.0)
    for phase in gait.phases:  # type: ignore[attr-defined]
        assert abs(rpy_to_matrix(phase.end.rpy_torso_in_stance_rad)[1, 2]) < 1e-12, phase.name
