"""One camera frame (or a stereo pair) into the world model: detections to the localization and the ball filter.

The camera pose the detector needs is expressed in the robot's ground frame R, from what the robot
itself measures: the joint angles (leg and head forward kinematics) and the IMU's roll and pitch. R is
midway between the two soles, on the ground under the lower one, x along their mean heading; so it
holds while a foot swings, as long as the other is flat on the floor (frames taken while a table
plays, `runtime.sim.simulated_episode`). Nothing of where the robot is on the field enters.

Frames and units: R as `runtime.soccer.localization`; lengths [m], angles [rad], times [s].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.soccer.localization import post_observations
from runtime.soccer.vision import BallDetection, CameraPose, Detections, Detector
from runtime.soccer.vision.stereo import StereoBall, stereo_agrees, stereo_ball
from runtime.soccer.world_model import WorldModel

IN_VIEW_MARGIN_PX = 30
"""A ball estimate this far inside the image edges counts as in plain view [px]."""
SIZE_GROUND_AGREEMENT = 0.25
"""Largest relative difference of a ball's two distances (size, ground plane) for it to count as seen."""
IN_VIEW_RANGE_M = 4.0
"""Up to this range the detector finds a ball in view reliably (tests/runtime/test_vision.py) [m]."""


def robot_frames_of_soles(positions_m: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R from the left and right sole frames, both in one world frame (positions (..., 2, 3) [m],
    rotations (..., 2, 3, 3) sole → world): its origin (..., 3), midway between the soles and at the
    height of the lower one (the foot on the ground while the other swings) [m], and its heading (...),
    that of their summed x axes [rad]."""
    positions, rotations = np.asarray(positions_m, dtype=float), np.asarray(rotations, dtype=float)
    heading = rotations[..., 0, :, 0] + rotations[..., 1, :, 0]
    origin = 0.5 * (positions[..., 0, :] + positions[..., 1, :])
    origin[..., 2] = np.minimum(positions[..., 0, 2], positions[..., 1, 2])
    return origin, np.arctan2(heading[..., 1], heading[..., 0])


def robot_frame_of_soles(positions_m: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, float]:
    """`robot_frames_of_soles` of one pair of soles (positions (2, 3), rotations (2, 3, 3)): the origin
    [m] and the heading [rad]."""
    origin, yaw = robot_frames_of_soles(positions_m, rotations)
    return origin, float(yaw)


def express_in_robot(pose_in_world: CameraPose, origin_m: np.ndarray, yaw_rad: float) -> CameraPose:
    """A camera pose in the world expressed in R, R at `origin_m` with heading `yaw_rad` in that world."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    world_to_robot = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    return CameraPose(
        world_to_robot @ (pose_in_world.position_m - origin_m),
        world_to_robot @ pose_in_world.rotation_camera_to_world,
    )


def camera_pose_in_robot(
    robot: Robot, q_robot_rad: np.ndarray, quat_torso_to_world_wxyz: np.ndarray, frame: str
) -> CameraPose:
    """Pose of camera `frame` in R from joint angles [rad] (robot order) and the torso's IMU attitude."""
    import pinocchio as pin

    model = robot.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.to_pinocchio(q_robot_rad))
    w, x, y, z = (float(c) for c in quat_torso_to_world_wxyz)
    torso_to_world = pin.SE3(pin.Quaternion(w, x, y, z).normalized().matrix(), np.zeros(3))
    soles = [torso_to_world * data.oMf[model.getFrameId(robot.sole_frame(side))] for side in SIDES]
    origin, yaw = robot_frame_of_soles(
        np.array([sole.translation for sole in soles]), np.array([sole.rotation for sole in soles])
    )
    camera = torso_to_world * data.oMf[model.getFrameId(frame)]
    return express_in_robot(CameraPose(camera.translation, camera.rotation), origin, yaw)


@dataclass(frozen=True)
class Observation:
    """What one frame gave: the detections (ground points in R), the camera pose in R, the time [s]."""

    time_s: float
    camera_pose: CameraPose
    detections: Detections
    ball_used: bool
    """The detected ball went into the ball filter (its distances agreed)."""
    stereo: StereoBall | None = None
    """The ball triangulated from both cameras (in R), when both saw it."""


def observe_frame(
    world_model: WorldModel,
    detector: Detector,
    image_rgb: np.ndarray,
    camera_pose: CameraPose,
    time_s: float,
    second_camera: Callable[[], tuple[np.ndarray, CameraPose]] | None = None,
    evidence_weight: float = 1.0,
) -> Observation:
    """Detect ball, posts and line points in `image_rgb` (camera at `camera_pose` in R); weigh the
    particles by the lines and posts, then put a seen ball into F with the updated pose estimate, if its
    distances agree (`size_agrees_with_ground`; and, when the other camera of the stereo pair sees the
    ball too, its stereo distance: `runtime.soccer.vision.stereo`). `second_camera` gives that camera's
    frame of the same instant and its pose in R; it is called only when the first camera sees a ball. A ball not seen at all where the
    estimate puts it in plain view is forgotten (`WorldModel.missed_ball`); otherwise the ball filter
    only advances to `time_s`. A ball only one camera sees (near an image border) is judged by the
    first camera's two distances alone. `evidence_weight` is what the frame's lines and posts count
    for in the localization (`ParticleFilter.update`: below 1 for frames in quick succession)."""
    found = detector.detect(image_rgb, camera_pose)
    rotation = camera_pose.rotation_camera_to_world
    camera_yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    points = found.line_points.points_on_ground_m[:, :2]
    world_model.localization.update(
        points if len(points) else None, post_observations(found.posts, camera_yaw), evidence_weight
    )
    ball = found.ball
    used = ball is not None and size_agrees_with_ground(ball, camera_pose)
    stereo = None
    if ball is not None and second_camera is not None:
        second_image, second_pose = second_camera()
        other = detector.detect_ball(second_image, second_pose)
        if other is not None:
            stereo = stereo_ball(ball, camera_pose, other, second_pose)
            used = used and stereo_agrees(ball.distance_m, stereo, detector.camera.fx)
    if ball is not None and used:
        world_model.observe_ball(ball.position_on_ground_m[:2], time_s)
    elif ball is None and _ball_expected_in_view(world_model, detector, camera_pose):
        world_model.missed_ball(time_s)
    else:  # nothing seen, or a ball hidden in part (behind a foot): its direction is not to be trusted
        world_model.predict(time_s)
    return Observation(time_s, camera_pose, found, used, stereo)


def size_agrees_with_ground(ball: BallDetection, camera_pose: CameraPose) -> bool:
    """Whether the distance from the ball's apparent size and the distance to where its direction meets
    the ball-centre plane agree within `SIZE_GROUND_AGREEMENT` (a ball partly hidden by the robot's own
    feet looks far smaller: 12 m for one 0.5 m away, measured)."""
    ground = np.asarray(ball.position_on_ground_m, dtype=float)
    if not np.all(np.isfinite(ground)):
        return False
    along_ray_m = float(np.linalg.norm(ground - camera_pose.position_m))
    return abs(ball.distance_m - along_ray_m) <= SIZE_GROUND_AGREEMENT * along_ray_m


def _ball_expected_in_view(world_model: WorldModel, detector: Detector, camera_pose: CameraPose) -> bool:
    """Whether the own ball estimate lies well inside the image (`IN_VIEW_MARGIN_PX` from its edges)
    and within `IN_VIEW_RANGE_M`, where the detector finds a ball reliably."""
    ball = world_model.ball()
    relative = world_model.ball_in_robot()
    if ball is None or not ball.seen_by_self or relative is None:
        return False
    if float(np.hypot(*relative)) > IN_VIEW_RANGE_M:
        return False
    radius = detector.sizes.ball_diameter_m / 2
    camera = detector.camera
    u, v = camera.project(camera_pose.points_to_camera(np.array([relative[0], relative[1], radius])))
    margin = IN_VIEW_MARGIN_PX
    return bool(margin <= u <= camera.width - 1 - margin and margin <= v <= camera.height - 1 - margin)
