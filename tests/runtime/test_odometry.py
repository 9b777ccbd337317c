"""Odometry from the table being played, against closed forms, and the localization's split noise and
tempered frames (runtime/soccer/odometry.py, runtime/soccer/localization.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.maths.rotations import planar
from runtime.robot.model import Robot
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.localization import LocalizationParameters, ParticleFilter
from runtime.soccer.odometry import TableOdometry, planned_robot_poses, relative_pose
from runtime.table import JointTable
from tests.runtime.tables import synthetic_table

DURATION_S = 2.0
TURN_RAD = 0.6
"""The right sole turns this much while it moves; the left stays put."""


def _turning_step(robot: Robot) -> tuple[JointTable, np.ndarray]:
    """A table whose left sole stays at (0, 0.1) and whose right sole moves from (0, −0.1) to
    (0.3, −0.05) turning by `TURN_RAD`, with its closed-form R (n, 3): the midpoint of the soles and
    their mean heading θ/2 (atan2 of the summed x axes (1 + cos θ, sin θ))."""
    table = synthetic_table(robot, DURATION_S, name="turning_step")
    time_s = table.arrays["time_s"]
    s = 0.5 - 0.5 * np.cos(math.pi * time_s / time_s[-1])
    right_xy = np.column_stack([0.3 * s, -0.1 + 0.05 * s])
    theta = TURN_RAD * s
    left = np.repeat(planar(0.0, 0.1, 0.0)[None], len(s), axis=0)
    right = np.array([planar(x, y, yaw) for (x, y), yaw in zip(right_xy, theta, strict=True)])
    arrays = dict(table.arrays, transform_left_sole_to_world=left, transform_right_sole_to_world=right)
    truth = np.column_stack([right_xy[:, 0] / 2, (0.1 + right_xy[:, 1]) / 2, theta / 2])
    return JointTable(arrays, table.metadata), truth


def test_planned_robot_poses_are_the_midpoint_and_mean_heading(tulip: Robot) -> None:
    table, truth = _turning_step(tulip)
    assert planned_robot_poses(table) == pytest.approx(truth, abs=1e-12)


def test_parts_compose_to_the_whole_and_each_is_the_closed_form(tulip: Robot) -> None:
    table, truth = _turning_step(tulip)
    odometry = TableOdometry(table)
    rows = np.sort(np.random.default_rng(5).choice(len(truth), 17, replace=False))
    pose, last, shares = planar(0.0, 0.0, 0.0), 0, 0.0
    for row in [*rows.tolist(), len(truth) - 1]:
        part = odometry.advance(row)
        expected = relative_pose(truth[last], truth[row])
        assert (part.dx_m, part.dy_m, part.dyaw_rad) == pytest.approx(expected, abs=1e-12)
        pose, last, shares = pose @ planar(part.dx_m, part.dy_m, part.dyaw_rad), row, shares + part.share
    assert odometry.rest().share == 0.0
    whole = relative_pose(truth[0], truth[-1])
    assert [pose[0, 3], pose[1, 3], math.atan2(pose[1, 0], pose[0, 0])] == pytest.approx(whole, abs=1e-12)
    assert shares == pytest.approx(1.0, abs=1e-12)


def test_relative_pose_against_homogeneous_transforms() -> None:
    rng = np.random.default_rng(2)
    for _ in range(50):
        a, b = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
        relative = np.linalg.inv(planar(*a)) @ planar(*b)
        expected = [relative[0, 3], relative[1, 3], math.atan2(relative[1, 0], relative[0, 0])]
        assert relative_pose(a, b) == pytest.approx(expected, abs=1e-12)


def _filter(count: int = 20000) -> ParticleFilter:
    pf = ParticleFilter(
        load_field("robocup_2012_adult"),
        LocalizationParameters(particle_count=count),
        np.random.default_rng(1),
    )
    pf.reset(RobotPose(), std_xy_m=0.0, std_yaw_rad=0.0)
    return pf


def test_a_motion_split_in_parts_spreads_the_particles_as_the_whole() -> None:
    """Ten parts with their shares give the spread of one prediction of the whole (a straight walk:
    the parts' variances add up to the whole's), not √10 times less."""
    whole, parts = _filter(), _filter()
    whole.predict(1.0, 0.0, 0.0)
    for _ in range(10):
        parts.predict(0.1, 0.0, 0.0, share=0.1)
    spread_whole, spread_parts = np.std(whole.particles, axis=0), np.std(parts.particles, axis=0)
    assert np.mean(parts.particles[:, 0]) == pytest.approx(1.0, abs=0.01)
    # y and yaw spread grow with the heading noise as the parts go on: compare the along-track spread
    assert spread_parts[0] == pytest.approx(spread_whole[0], rel=0.05)
    with pytest.raises(ValueError, match="share"):
        parts.predict(0.1, 0.0, 0.0, share=0.0)


def test_a_tempered_frame_weighs_with_the_likelihood_to_its_weight() -> None:
    pf = ParticleFilter(
        load_field("robocup_2012_adult"),
        LocalizationParameters(particle_count=400, resample_threshold=0.0),
        np.random.default_rng(4),
    )
    pf.reset(RobotPose(0.5, 0.2, 0.1), std_xy_m=0.3, std_yaw_rad=0.2)
    points = np.array([[1.0, -0.2], [1.2, 0.4], [0.8, 0.0], [2.0, 1.0]])
    expected = np.exp(0.3 * pf.line_log_likelihood(points))
    pf.update(points, weight=0.3)
    assert pf.weights == pytest.approx(expected / expected.sum(), rel=1e-9)
    with pytest.raises(ValueError, match="weight"):
        pf.update(points, weight=1.5)
