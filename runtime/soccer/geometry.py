"""Plane geometry of the soccer behaviours: points and poses between the field frame F and a robot
frame R, and the distances the strategy plans its ways with.

Frames and units (as `runtime.soccer.localization`): field frame F with its origin at the centre spot,
x towards the opponent's goal at +x, y to the left; robot ground frame R at the feet's midpoint, x
forward. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.soccer.field import RobotPose


def to_robot(pose: RobotPose, point_in_field_m: np.ndarray) -> np.ndarray:
    """A point (x, y) in F expressed in the robot frame R of `pose` [m]."""
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    d = np.asarray(point_in_field_m, dtype=float)[:2] - np.array([pose.x_m, pose.y_m])
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def to_field(pose: RobotPose, point_in_robot_m: np.ndarray) -> np.ndarray:
    """A point (x, y) in R of `pose` expressed in F [m]."""
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    p = np.asarray(point_in_robot_m, dtype=float)[:2]
    return np.array([pose.x_m + c * p[0] - s * p[1], pose.y_m + s * p[0] + c * p[1]])


def compose(pose: RobotPose, dx_m: float, dy_m: float, dyaw_rad: float) -> RobotPose:
    """`pose` moved by a displacement (dx, dy) [m], dyaw [rad] given in its own frame R."""
    x, y = to_field(pose, np.array([dx_m, dy_m]))
    return RobotPose(float(x), float(y), wrap_angle(pose.yaw_rad + dyaw_rad))


def way_around(start: np.ndarray, end: np.ndarray, centre: np.ndarray, radius_m: float) -> float:
    """Length of the shortest way from `start` to `end` (x, y) [m] that keeps out of the disc (`centre`,
    `radius_m`): straight when that misses the disc, else tangent, arc, tangent. A point inside the disc
    first leaves it straight outwards (that distance counted twice, as a penalty)."""
    penalty = 0.0
    a, b = start - centre, end - centre
    da, db = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if da < radius_m:
        penalty += 2 * (radius_m - da)
        a = a * radius_m / max(da, 1e-9)
        da = radius_m
    db = max(db, radius_m)
    if segment_distance(np.zeros(2), a, b) >= radius_m:
        return penalty + float(np.linalg.norm(a - b))
    between = math.acos(float(np.clip(np.dot(a, b) / (da * db), -1.0, 1.0)))
    arc = between - math.acos(radius_m / da) - math.acos(radius_m / db)
    tangents = math.sqrt(da * da - radius_m**2) + math.sqrt(db * db - radius_m**2)
    return penalty + tangents + radius_m * max(arc, 0.0)


def segment_distance(point: np.ndarray, start: np.ndarray, end: np.ndarray) -> float:
    """Distance from `point` to the segment start–end [m]."""
    along = end - start
    length2 = float(np.dot(along, along))
    t = 0.0 if length2 < 1e-12 else float(np.clip(np.dot(point - start, along) / length2, 0.0, 1.0))
    return float(np.linalg.norm(point - (start + t * along)))
