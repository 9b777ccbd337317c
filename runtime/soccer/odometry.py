"""Odometry while a table plays: the planned motion of the robot frame R, sample by sample.

A joint table holds the planned pose of both soles at every sample (`transform_left_sole_to_world`,
`transform_right_sole_to_world`, docs/joint-tables.md). R is the midpoint of the soles with their mean
heading (`runtime.soccer.perception.robot_frames_of_soles`), so the table also plans R at every
sample; between two frames taken while it plays, R moves by the planned pose at the later sample
expressed in the planned pose at the earlier one. Summed over the table these parts give its
`net_displacement` (the same definition of R, tests/runtime/test_odometry.py), which is all the
localization got before frames were taken while walking.

The parts' noise: the particle filter's `MotionNoise` is calibrated for whole tables (its σ grows in
proportion to the motion). A part that is the share s of its table (by time) is predicted with its σ
scaled by 1/√s, so that the parts' variances add up to the whole table's (exactly for a motion at a
constant rate: Σ (σ s / √s)² = σ² Σ s = σ²); splitting a table into frames neither gains nor loses
confidence in the odometry.

Frames and units: the table's world frame (the gait's own), R; lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.soccer.perception import robot_frames_of_soles
from runtime.table import JointTable


def planned_robot_poses(table: JointTable) -> np.ndarray:
    """R at every sample of a table, (n, 3) as (x [m], y [m], yaw [rad]) in the gait's world frame."""
    transforms = np.stack(
        [table.arrays["transform_left_sole_to_world"], table.arrays["transform_right_sole_to_world"]], axis=1
    )
    origin, yaw = robot_frames_of_soles(transforms[..., :3, 3], transforms[..., :3, :3])
    return np.column_stack([origin[:, 0], origin[:, 1], yaw])


def relative_pose(from_pose: np.ndarray, to_pose: np.ndarray) -> tuple[float, float, float]:
    """Planar pose `to_pose` (x, y, yaw) expressed in the frame of `from_pose`: (dx [m], dy [m], dyaw [rad])."""
    c, s = math.cos(from_pose[2]), math.sin(from_pose[2])
    dx, dy = float(to_pose[0] - from_pose[0]), float(to_pose[1] - from_pose[1])
    return c * dx + s * dy, -s * dx + c * dy, float(wrap_angle(float(to_pose[2] - from_pose[2])))


@dataclass(frozen=True)
class OdometryPart:
    """R's planned motion since the previous part, in R at the previous part: (dx, dy) [m], dyaw [rad],
    and the share of the table's duration it covers (0..1)."""

    dx_m: float
    dy_m: float
    dyaw_rad: float
    share: float


class TableOdometry:
    """The planned motion of R through one table, handed out in parts as the table plays."""

    def __init__(self, table: JointTable):
        self.poses = planned_robot_poses(table)
        self.row = 0
        """The sample up to which the motion has been handed out."""

    def advance(self, row: int) -> OdometryPart:
        """The motion from the last row handed out to `row` (clipped to the table); empty if none."""
        row = min(max(row, self.row), len(self.poses) - 1)
        dx, dy, dyaw = relative_pose(self.poses[self.row], self.poses[row])
        share = (row - self.row) / max(len(self.poses) - 1, 1)
        self.row = row
        return OdometryPart(dx, dy, dyaw, share)

    def rest(self) -> OdometryPart:
        """The motion from the last row handed out to the table's end."""
        return self.advance(len(self.poses) - 1)
