"""Stereo: the ball's distance from the two head cameras, and its cross-check against the distance from
the ball's apparent size (TULip paper, §2: "two BlackFin camera boards which enable stereo vision").

Each camera's detector gives the direction to the ball's centre (the axis of its silhouette cone,
`detect_ball`). The two rays, from the two camera positions, are triangulated: the ball's centre is
the midpoint of their closest approach. For a rectified pair (parallel optical axes, baseline B along
the cameras' y, as TULip's head: `robots/tulip/tulip.urdf`) this is the textbook Z = f·B/d, with the
depth Z along the optical axis and the disparity d = u_left − u_right [px] (tests/runtime/test_stereo.py
checks it to 1e-9); the midpoint form also holds for cameras that are not exactly parallel.

The disparity is small: f·B = 283 px · 0.07 m = 19.8 px·m, so a ball 4 m away has d ≈ 5 px and an
error of δ px in d moves Z by Z²·δ / (f·B) (20 % per pixel at 4 m, 1.3 % at 1 m). The cross-check
allows for it: the size distance and the stereo distance agree when

    |Z_size − Z_stereo| ≤ STEREO_RELATIVE_TOLERANCE · Z_stereo + Z_stereo² · STEREO_DISPARITY_TOLERANCE_PX / (f · B).

A ball partly hidden (by a post, a foot, another robot) looks smaller, so its size distance is too long
(half hidden: √2 ×) while both of its directions move only a little: the two disagree and the
detection is refused, as `runtime.soccer.perception` refuses a ball whose size and ground-plane
distances disagree.

Frames: as `runtime.soccer.vision.camera` (camera frame C, a common frame W of both camera poses);
lengths [m], pixels [px].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runtime.soccer.vision.camera import CameraPose
from runtime.soccer.vision.detection import BallDetection

STEREO_RELATIVE_TOLERANCE = 0.1
"""Relative disagreement of size and stereo distance always allowed (the size distance of a whole ball
is within 2 % in MuJoCo frames, tests/runtime/test_vision.py; the rest is margin)."""
STEREO_DISPARITY_TOLERANCE_PX = 0.5
"""Disparity error allowed on top [px]: the directions of both blobs are sub-pixel (their solid-angle
weighted mean rays), so half a pixel is several of their errors (tests/runtime/test_stereo.py)."""
PARALLEL_EPSILON = 1e-12
"""Rays whose directions' cross product is smaller than this (squared) are taken as parallel."""


@dataclass(frozen=True)
class StereoBall:
    """The ball's centre triangulated from two cameras.

    Attributes:
        position_m: the midpoint of the rays' closest approach, in W [m].
        distance_m: from the first (left) camera to `position_m` [m].
        baseline_m: distance between the two cameras [m].
        gap_m: how far apart the two rays pass (0 for a perfect match) [m].
    """

    position_m: np.ndarray
    distance_m: float
    baseline_m: float
    gap_m: float


def triangulate(
    pose_a: CameraPose, ray_a: np.ndarray, pose_b: CameraPose, ray_b: np.ndarray
) -> StereoBall | None:
    """The point nearest to both rays (`ray_a` in camera a's frame from its position, `ray_b` likewise),
    with its distance from camera a. None when the rays are parallel or meet behind a camera (zero or
    negative disparity: no finite distance)."""
    origin_a, origin_b = pose_a.position_m, pose_b.position_m
    u = pose_a.rays_to_world(ray_a)
    v = pose_b.rays_to_world(ray_b)
    w0 = origin_a - origin_b
    a, b, c = float(u @ u), float(u @ v), float(v @ v)
    d, e = float(u @ w0), float(v @ w0)
    denominator = a * c - b * b
    if denominator <= PARALLEL_EPSILON * a * c:
        return None
    s = (b * e - c * d) / denominator
    t = (a * e - b * d) / denominator
    if s <= 0.0 or t <= 0.0:
        return None
    on_a, on_b = origin_a + s * u, origin_b + t * v
    middle = 0.5 * (on_a + on_b)
    return StereoBall(
        position_m=middle,
        distance_m=float(np.linalg.norm(middle - origin_a)),
        baseline_m=float(np.linalg.norm(w0)),
        gap_m=float(np.linalg.norm(on_a - on_b)),
    )


def stereo_ball(
    left: BallDetection, left_pose: CameraPose, right: BallDetection, right_pose: CameraPose
) -> StereoBall | None:
    """The ball's centre from the left and right detections (directions of their silhouette cones)."""
    return triangulate(left_pose, left.direction_in_camera, right_pose, right.direction_in_camera)


def stereo_tolerance_m(stereo_distance_m: float, focal_length_px: float, baseline_m: float) -> float:
    """How far the size distance may lie from a stereo distance [m] and still agree (module docstring)."""
    return (
        STEREO_RELATIVE_TOLERANCE * stereo_distance_m
        + stereo_distance_m** 2 * STEREO_DISPARITY_TOLERANCE_PX / (focal_length_px * baseline_m)
    )


def stereo_agrees(size_distance_m: float, stereo: StereoBall | None, focal_length_px: float) -> bool:
    """Whether a ball's distance from its apparent size agrees with its stereo distance (False when the
    rays gave no finite point: the two blobs cannot be one ball)."""
    if stereo is None:
        return False
    tolerance = stereo_tolerance_m(stereo.distance_m, focal_length_px, stereo.baseline_m)
    return abs(size_distance_m - stereo.distance_m) <= tolerance
