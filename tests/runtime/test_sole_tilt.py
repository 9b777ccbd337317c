"""A loaded sole's tilt into its leg's targets (`runtime.balance.sole_tilt`) against the closed form
of a sole rolled or pitched in the level frame under a tilted torso."""

from __future__ import annotations

import math

import numpy as np

from runtime.balance.sole_tilt import (
    BLEND,
    DEADBAND,
    LIMIT,
    ROTATION,
    SOLE_TILT,
    add_sole_tilt,
    update_sole_tilt,
)


def _rx(a: float) -> np.ndarray:
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def _ry(a: float) -> np.ndarray:
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def _rz(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def _pose(rotation: np.ndarray) -> np.ndarray:
    pose = np.zeros((3, 4))
    pose[:, :3] = rotation
    pose[:, 3] = [0.01, 0.09, -0.6]
    return pose.ravel()


def test_the_commanded_tilt_is_the_soles_tilt_in_the_level_frame() -> None:
    block = np.zeros(SOLE_TILT.size)
    block[BLEND], block[LIMIT] = 1.0, 1.0
    torso = _ry(0.05) @ _rx(-0.03)  # Ry(pitch) Rx(roll), as the loop's TILT
    for roll, pitch, yaw in ((0.1, 0.0, 0.7), (0.0, -0.08, -1.2), (0.06, 0.04, 0.3)):
        level = _rx(roll) @ _ry(pitch) @ _rz(yaw)  # the sole in the level frame
        update_sole_tilt(block, 1, True, True, torso.ravel(), _pose(torso.T @ level))
        z = level[:, 2]
        assert np.allclose(block[ROTATION + 3 : ROTATION + 6], [-z[1], z[0], 0.0], atol=1e-15)
        # small angles: (roll, pitch) to first order, whatever the heading
        assert np.allclose(block[ROTATION + 3 : ROTATION + 5], [roll, pitch], atol=0.01)
        twist = np.zeros(6)
        add_sole_tilt(block, 1, torso.ravel(), twist)
        assert np.allclose(twist[3:], torso.T @ [-z[1], z[0], 0.0], atol=1e-15)
        assert np.all(block[ROTATION : ROTATION + 3] == 0.0)  # the other sole untouched


def test_the_tilt_is_limited_filtered_and_returns_to_flat_off_the_ground() -> None:
    block = np.zeros(SOLE_TILT.size)
    block[BLEND], block[LIMIT] = 0.1, 0.05
    level = _rx(0.12)
    for n in range(1, 40):
        update_sole_tilt(block, 0, True, True, np.eye(3).ravel(), _pose(level))
        assert math.isclose(block[ROTATION], 0.05 * (1 - 0.9**n), rel_tol=1e-12)  # limited to 0.05 rad
    held = block[ROTATION]
    for n in range(1, 20):
        update_sole_tilt(block, 0, False, True, np.eye(3).ravel(), _pose(level))
        assert math.isclose(block[ROTATION], held * 0.9**n, rel_tol=1e-12)


def test_a_sole_whose_load_the_sensors_read_takes_only_the_tilt_beyond_the_deadband() -> None:
    block = np.zeros(SOLE_TILT.size)
    block[BLEND], block[LIMIT], block[DEADBAND] = 1.0, 1.0, 0.035
    level = _rx(0.12)
    update_sole_tilt(block, 0, True, False, np.eye(3).ravel(), _pose(level))
    assert math.isclose(block[ROTATION], math.sin(0.12) - 0.035, rel_tol=1e-12)
    update_sole_tilt(block, 0, True, False, np.eye(3).ravel(), _pose(_rx(0.03)))
    assert block[ROTATION] == 0.0  # within the deadband: flat
