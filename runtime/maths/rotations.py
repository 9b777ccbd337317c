"""Roll-pitch-yaw angles and rigid transforms (numpy). RPY convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""

from __future__ import annotations

import math

import numpy as np

from controllers.compiled import compiled


def rpy_to_matrix(rpy_rad: np.ndarray) -> np.ndarray:
    """Rotation matrix of roll, pitch, yaw [rad]; works on (3,) or (n, 3) → (3, 3) or (n, 3, 3)."""
    rpy = np.asarray(rpy_rad, dtype=float)
    roll, pitch, yaw = rpy[..., 0], rpy[..., 1], rpy[..., 2]
    cr, sr, cp, sp, cy, sy = (
        np.cos(roll),
        np.sin(roll),
        np.cos(pitch),
        np.sin(pitch),
        np.cos(yaw),
        np.sin(yaw),
    )
    return np.stack(
        [
            np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], axis=-1),
            np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], axis=-1),
            np.stack([-sp, cp * sr, cp * cr], axis=-1),
        ],
        axis=-2,
    )


def matrix_to_rpy(rotation: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw [rad] of a rotation matrix (pitch in [−π/2, π/2]); (3, 3) or (n, 3, 3)."""
    r = np.asarray(rotation, dtype=float)
    pitch = np.arctan2(-r[..., 2, 0], np.hypot(r[..., 0, 0], r[..., 1, 0]))
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def transform(position_m: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """4×4 homogeneous transform from a position [m] and a rotation matrix."""
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = position_m
    return out


def invert(transform_a_to_b: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4×4 transform."""
    out = np.eye(4)
    rotation = transform_a_to_b[:3, :3]
    out[:3, :3] = rotation.T
    out[:3, 3] = -rotation.T @ transform_a_to_b[:3, 3]
    return out


def planar(x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    """4×4 transform of a pose on the ground plane."""
    return transform(np.array([x_m, y_m, 0.0]), rpy_to_matrix(np.array([0.0, 0.0, yaw_rad])))


def midway_on_ground(transform_b_to_a: np.ndarray) -> np.ndarray:
    """Ground frame halfway from frame a to frame b (position and yaw), expressed in a."""
    yaw = matrix_to_rpy(transform_b_to_a[:3, :3])[2]
    return planar(transform_b_to_a[0, 3] / 2, transform_b_to_a[1, 3] / 2, yaw / 2)


def rpy_of_quat_wxyz(quat_wxyz: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw [rad] (R = Rz(yaw) Ry(pitch) Rx(roll)) of quaternions in wxyz order.

    (4,) → (3,), or (n, 4) → (n, 3); each quaternion is normalised first.
    """
    q = np.asarray(quat_wxyz, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def rotation_of_quat_wxyz(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrices of quaternions in wxyz order (normalised first): (4,) → (3, 3), (n, 4) → (n, 3, 3)."""
    q = np.asarray(quat_wxyz, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
        ],
        axis=-2,
    )


@compiled
def tilt_of_quat_wxyz(quat_wxyz: np.ndarray) -> float:
    """Angle between a body's z axis and the world's vertical [rad], of a unit quaternion (w, x, y, z).

    Compiled: the player's compiled command evaluates it every control period for the fall check.
    """
    x, y = quat_wxyz[1], quat_wxyz[2]
    return math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0))


def yaw_of_quat_wxyz(quat_wxyz: np.ndarray) -> float:
    """Heading of a body's x axis in the world's ground plane [rad], of a unit quaternion (w, x, y, z)."""
    w, x, y, z = quat_wxyz
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
