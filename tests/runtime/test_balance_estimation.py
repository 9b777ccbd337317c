"""The balance loop's sensor parts against closed forms: the centre of pressure of four corner sensors,
the measured ZMP of both feet, contact detection with hysteresis, and the attitude estimator on
motions whose attitude is known in closed form (the MuJoCo walk is tests/integration/test_balance.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.balance.estimation import (
    MIN_FOOT_FORCE_N,
    AttitudeEstimator,
    ContactDetector,
    foot_pressure,
    zmp_of_feet,
)
from runtime.robot.model import Robot
from runtime.robot.side import Side


def _corners(robot: Robot) -> np.ndarray:
    return robot.contact_corners_in_sole_m(Side.LEFT)[:, :2]


def test_one_loaded_corner_puts_the_cop_on_it(tulip: Robot) -> None:
    corners = _corners(tulip)
    for k in range(4):
        forces = np.zeros(4)
        forces[k] = 123.0
        pressure = foot_pressure(forces, corners)
        assert pressure.force_N == 123.0
        assert (pressure.cop_x_m, pressure.cop_y_m) == pytest.approx(tuple(corners[k]), abs=1e-15)


def test_cop_is_the_force_weighted_mean_of_the_corners(tulip: Robot) -> None:
    corners = _corners(tulip)
    rng = np.random.default_rng(1)
    for _ in range(200):
        forces = rng.uniform(0.0, 300.0, 4)
        pressure = foot_pressure(forces, corners)
        x = sum(f * c[0] for f, c in zip(forces, corners, strict=True)) / forces.sum()
        y = sum(f * c[1] for f, c in zip(forces, corners, strict=True)) / forces.sum()
        # the point about which the corner forces have no moment
        moment = np.sum(forces[:, None] * (corners - [pressure.cop_x_m, pressure.cop_y_m]), axis=0)
        assert pressure.force_N == pytest.approx(forces.sum(), rel=1e-12)
        assert (pressure.cop_x_m, pressure.cop_y_m) == pytest.approx((x, y), abs=1e-12)
        assert moment == pytest.approx([0.0, 0.0], abs=1e-9)


def test_equal_corners_give_the_centre_and_an_unloaded_foot_the_sole_centre(tulip: Robot) -> None:
    corners = _corners(tulip)
    equal = foot_pressure(np.full(4, 50.0), corners)
    assert (equal.cop_x_m, equal.cop_y_m) == pytest.approx(tuple(corners.mean(axis=0)), abs=1e-15)
    empty = foot_pressure(np.zeros(4), corners)
    assert (empty.force_N, empty.cop_x_m, empty.cop_y_m) == (0.0, 0.0, 0.0)


def _pose(x: float, y: float, yaw: float) -> np.ndarray:
    pose = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    pose[:2, :2] = [[c, -s], [s, c]]
    pose[:2, 3] = x, y
    return pose


def test_zmp_of_both_feet_is_the_force_weighted_mean_of_their_cops(tulip: Robot) -> None:
    corners = _corners(tulip)
    rng = np.random.default_rng(2)
    for _ in range(100):
        forces = rng.uniform(0.0, 200.0, (2, 4))
        poses = (_pose(*rng.uniform(-1, 1, 2), rng.uniform(-3, 3)), _pose(*rng.uniform(-1, 1, 2), 0.3))
        pressures = (foot_pressure(forces[0], corners), foot_pressure(forces[1], corners))
        zmp = zmp_of_feet(pressures, poses)
        # closed form: every corner force placed in the world, their weighted mean
        points = [pose[:2, :2] @ corners.T + pose[:2, 3:4] for pose in poses]
        expected = sum(points[j] @ forces[j] for j in range(2)) / forces.sum()
        assert zmp is not None and zmp == pytest.approx(expected, abs=1e-12)
    light = foot_pressure(np.full(4, MIN_FOOT_FORCE_N / 8 * 0.99), corners)
    assert zmp_of_feet((light, light), (np.eye(4), np.eye(4))) is None


def test_contact_detection_has_hysteresis() -> None:
    detector = ContactDetector(on_N=40.0, off_N=15.0)
    assert detector.update(0, 20.0)  # starts in contact: stays above the off threshold
    assert not detector.update(0, 10.0)
    assert not detector.update(0, 39.0)  # between the thresholds: stays off
    assert detector.update(0, 41.0)
    assert detector.update(0, 16.0)
    assert detector.in_contact[1]  # the other foot is independent
    with pytest.raises(ValueError, match="off_N < on_N"):
        ContactDetector(on_N=10.0, off_N=10.0)


def _quat_of_rotation_vector(vector: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(vector))
    if angle == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * vector / angle)])


def _rotation(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _tilt_error_deg(estimate: np.ndarray, truth: np.ndarray) -> float:
    """Angle between the world's up seen in the torso by the estimate and by the truth [deg]."""
    up_estimate, up_true = _rotation(estimate)[2], _rotation(truth)[2]
    return math.degrees(math.acos(min(1.0, float(up_estimate @ up_true))))


def test_attitude_estimator_follows_a_known_rocking_with_gyro_bias_and_noise() -> None:
    """A torso rocking about a fixed axis, ±5° at 1 Hz (the attitude in closed form), seen by a gyro
    with a 1 °/s bias and white noise, and an accelerometer with white noise: the estimate converges
    and tracks within 0.5° RMS after a settling second."""
    period, seconds = 0.001, 20.0
    rng = np.random.default_rng(3)
    axis = np.array([0.6, 0.8, 0.0])
    amplitude, frequency = math.radians(5.0), 1.0
    estimator = AttitudeEstimator(kp_rad_s=1.0, ki_rad_s2=0.3)
    estimator.reset(np.array([1.0, 0.0, 0.0, 0.0]))
    bias = np.radians([1.0, -1.0, 0.5])
    errors = []
    for k in range(round(seconds / period)):
        t = k * period
        truth = _quat_of_rotation_vector(axis * amplitude * math.sin(2 * math.pi * frequency * t))
        rate = axis * amplitude * 2 * math.pi * frequency * math.cos(2 * math.pi * frequency * t)
        gyro = rate + bias + rng.normal(0.0, 0.005, 3)  # body rate = world rate about a fixed axis
        accel = _rotation(truth).T @ np.array([0.0, 0.0, 9.81]) + rng.normal(0.0, 0.05, 3)
        estimator.update(gyro, accel, period)
        if t > 1.0:
            errors.append(_tilt_error_deg(estimator.quat_wxyz, truth))
    assert math.sqrt(np.mean(np.square(errors))) < 0.5


def test_planned_acceleration_is_not_read_as_tilt() -> None:
    """The torso upright and swaying sideways at 1 m/s² peak: without the planned acceleration the
    estimator would lean; given it, it stays upright."""
    period = 0.001
    upright = np.array([1.0, 0.0, 0.0, 0.0])
    told, blind = AttitudeEstimator(1.0, 0.3), AttitudeEstimator(1.0, 0.3)
    told.reset(upright)
    blind.reset(upright)
    worst_told = worst_blind = 0.0
    for k in range(5000):
        sway = np.array([0.0, 1.0 * math.sin(2 * math.pi * 0.5 * k * period), 0.0])
        accel = sway + [0.0, 0.0, 9.81]
        told.update(np.zeros(3), accel, period, (float(sway[0]), float(sway[1]), float(sway[2])))
        blind.update(np.zeros(3), accel, period)
        worst_told = max(worst_told, _tilt_error_deg(told.quat_wxyz, upright))
        worst_blind = max(worst_blind, _tilt_error_deg(blind.quat_wxyz, upright))
    assert worst_told < 1e-9
    assert worst_blind > 1.0
