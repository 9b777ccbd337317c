"""Stereo ball distance: the triangulation against the closed form Z = f·B/d of a rectified pair, then
both head cameras' frames rendered by MuJoCo against the true ball (0.5–4 m), and the cross-check with
the size distance refusing a ball half hidden behind a goal post. Rendering runs in a subprocess, as
in tests/runtime/test_vision.py."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from runtime.robot.model import Robot
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.localization import ParticleFilter
from runtime.soccer.perception import express_in_robot, observe_frame, size_agrees_with_ground
from runtime.soccer.vision import (
    BallDetection,
    CameraModel,
    CameraPose,
    Detector,
    build_detector,
    load_vision_config,
)
from runtime.soccer.vision.stereo import (
    STEREO_DISPARITY_TOLERANCE_PX,
    STEREO_RELATIVE_TOLERANCE,
    stereo_agrees,
    stereo_ball,
    stereo_tolerance_m,
    triangulate,
)
from runtime.soccer.world_model import WorldModel
from tests.runtime.test_vision import CAMERA, FIELD, ball_cases, render_in_subprocess

RIGHT = "right_camera"
BALL_BEHIND_POST_M = (4.9, 1.7)
"""A ball just off the field behind the yellow goal's left post (at (4.5, 1.35)), seen from the field."""
POST_OFFSETS_DEG = tuple(float(a) for a in np.arange(-14.0, 2.5, 1.0))
"""Where the robot stands around the line ball → post, turned about the ball [deg]: from the whole
ball in view (−14°) to the ball hidden from the right camera (2°)."""


def post_cases() -> list[dict[str, Any]]:
    """The robot 3 m from the ball, on (or a few degrees beside) the line from the ball through the
    post's axis, facing the ball, so that the post hides some of the ball from one or both cameras."""
    ball = np.array(BALL_BEHIND_POST_M)
    post = np.array([4.5, 1.35])
    away = (post - ball) / np.linalg.norm(post - ball)
    cases = []
    for offset in POST_OFFSETS_DEG:
        c, s = math.cos(math.radians(offset)), math.sin(math.radians(offset))
        position = ball + 3.0 * np.array([c * away[0] - s * away[1], s * away[0] + c * away[1]])
        yaw = math.atan2(*(ball - position)[::-1])
        cases.append(
            {
                "kind": "post",
                "ball_xy": ball.tolist(),
                "pose": [*position.tolist(), yaw],
                "head_yaw_deg": 0.0,
                "aim_offset_deg": 0.0,
            }
        )
    return cases


@pytest.fixture(scope="module")
def frames(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    cases = ball_cases() + post_cases()
    arrays = render_in_subprocess(cases, tmp_path_factory.mktemp("stereo"), more_cameras=(RIGHT,))
    return {"cases": cases, **arrays}


@pytest.fixture(scope="module")
def detector() -> Detector:
    return build_detector(load_vision_config("tulip"), load_field(FIELD).feature_sizes())


def _poses(frames: dict[str, Any], k: int) -> tuple[CameraPose, CameraPose]:
    return (
        CameraPose(frames["camera_position"][k], frames["camera_rotation"][k]),
        CameraPose(frames[f"{RIGHT}_position"][k], frames[f"{RIGHT}_rotation"][k]),
    )


def _of_kind(frames: dict[str, Any], kind: str) -> list[int]:
    return [k for k, case in enumerate(frames["cases"]) if case["kind"] == kind]


def _balls(
    frames: dict[str, Any], detector: Detector, k: int
) -> tuple[tuple[CameraPose, BallDetection | None], tuple[CameraPose, BallDetection | None]]:
    """Frame k's camera poses (left, right) with the ball each camera's frame shows (or None)."""
    poses = _poses(frames, k)
    images = (frames["rgb"][k], frames[f"{RIGHT}_rgb"][k])
    left, right = (detector.detect_ball(image, pose) for image, pose in zip(images, poses, strict=True))
    return (poses[0], left), (poses[1], right)


# ----------------------------------------------------------------------------------------------
# Closed form


def test_triangulation_of_a_rectified_pair_is_f_b_over_d() -> None:
    """Random points before a rectified pair (parallel axes, baseline along y): the depth of the
    triangulated point is f·B/d with d = u_left − u_right of the points' projections."""
    camera = CameraModel(load_vision_config("tulip").camera)
    rng = np.random.default_rng(3)
    baseline = 0.07
    rotation = np.eye(3)
    left = CameraPose(np.array([0.1, 0.2, 1.2]), rotation)
    right = CameraPose(left.position_m - np.array([0.0, baseline, 0.0]), rotation)
    for _ in range(200):
        point = left.position_m + np.array([rng.uniform(0.3, 6.0), rng.uniform(-1, 1), rng.uniform(-1, 0.5)])
        pixels = [camera.project(pose.points_to_camera(point)) for pose in (left, right)]
        disparity = float(pixels[0][0] - pixels[1][0])
        rays = [camera.pixels_to_rays(p) for p in pixels]
        found = triangulate(left, rays[0], right, rays[1])
        assert found is not None
        depth = float(left.points_to_camera(found.position_m)[0])
        assert depth == pytest.approx(camera.fx * baseline / disparity, rel=1e-9)
        assert found.baseline_m == pytest.approx(baseline, rel=1e-12)
        assert found.gap_m < 1e-9


def test_rays_that_do_not_meet_in_front_give_no_distance() -> None:
    left = CameraPose(np.zeros(3), np.eye(3))
    right = CameraPose(np.array([0.0, -0.07, 0.0]), np.eye(3))
    ahead = np.array([1.0, 0.0, 0.0])
    assert triangulate(left, ahead, right, ahead) is None  # parallel: zero disparity
    assert triangulate(left, ahead, right, np.array([1.0, -0.01, 0.0])) is None  # negative disparity


def test_the_tolerance_allows_the_disparity_error_it_names() -> None:
    """Beyond the relative part, the tolerance is what δ px of disparity error does to Z = f·B/d (to
    first order: within 10 % of the exact change at 2 m)."""
    f, baseline, distance = 283.0, 0.07, 2.0
    disparity = f * baseline / distance
    exact = f * baseline / (disparity - STEREO_DISPARITY_TOLERANCE_PX) - distance
    disparity_part = stereo_tolerance_m(distance, f, baseline) - STEREO_RELATIVE_TOLERANCE * distance
    assert disparity_part == pytest.approx(exact, rel=0.1)


# ----------------------------------------------------------------------------------------------
# Against MuJoCo


def test_stereo_distance_against_mujoco(frames: dict[str, Any], detector: Detector) -> None:
    rows = []
    for k in _of_kind(frames, "ball"):
        (left_pose, left), (right_pose, right) = _balls(frames, detector, k)
        assert left is not None and right is not None, f"frame {k}: the ball in one camera only"
        stereo = stereo_ball(left, left_pose, right, right_pose)
        assert stereo is not None
        true_distance = float(np.linalg.norm(frames["ball"][k] - left_pose.position_m))
        rows.append(
            (
                float(np.hypot(*frames["ball"][k][:2])),
                true_distance,
                stereo.distance_m,
                100 * (stereo.distance_m - true_distance) / true_distance,
                100 * (left.distance_m - true_distance) / true_distance,
                100 * float(np.linalg.norm(stereo.position_m - frames["ball"][k])),
                1000 * stereo.gap_m,
                stereo_agrees(left.distance_m, stereo, detector.camera.fx),
            )
        )
    print("\nstereo vs MuJoCo (whole ball, left + right camera)")
    print(" ground  camera→ball [m]   stereo   size    centre   gap   agree")
    print("  [m]    true    stereo    err [%]  err [%]  err[cm]  [mm]")
    for row in rows:
        print(
            f"{row[0]:6.2f} {row[1]:7.3f} {row[2]:7.3f} {row[3]:8.2f} {row[4]:8.2f} {row[5]:8.2f}"
            f" {row[6]:6.2f}  {'yes' if row[7] else 'NO'}"
        )
    table = np.array([row[:7] for row in rows])
    print(
        f"worst stereo distance error {np.abs(table[:, 3]).max():.2f} %, worst size {np.abs(table[:, 4]).max():.2f} %"
    )
    # the disparity error a 1/4 px direction error would cause, relative: Z·δ/(f·B)
    allowed = 100 * table[:, 1] * 0.25 / (detector.camera.fx * 0.07)
    assert np.all(np.abs(table[:, 3]) <= allowed + 0.5)
    assert all(row[7] for row in rows), "a whole ball was refused by the stereo cross-check"


def test_a_ball_half_behind_a_post_is_refused(frames: dict[str, Any], detector: Detector) -> None:
    """Where the post hides enough of the ball that its size distance is off by more than the
    tolerance, the cross-check refuses it; the stereo distance stays near the truth."""
    radius = load_field(FIELD).ball.diameter_m / 2
    refused_wrong = caught_by_stereo_only = 0
    print("\nball behind the post: visible share, size and stereo distance errors")
    print(" offset  visible L  visible R  size err  stereo err  stereo agrees  size agrees with ground")
    for k in _of_kind(frames, "post"):
        (left_pose, left), (right_pose, right) = _balls(frames, detector, k)
        offset = POST_OFFSETS_DEG[k - _case_index(frames, POST_OFFSETS_DEG[0])]
        if left is None or right is None:
            print(f"{offset:6.1f}  hidden from {'left' if left is None else 'right'}")
            continue
        distance = float(np.linalg.norm(frames["ball"][k] - left_pose.position_m))
        whole = 2 * math.pi * (1 - math.cos(math.asin(radius / distance)))
        right_distance = float(np.linalg.norm(frames["ball"][k] - right_pose.position_m))
        whole_right = 2 * math.pi * (1 - math.cos(math.asin(radius / right_distance)))
        stereo = stereo_ball(left, left_pose, right, right_pose)
        agrees = stereo_agrees(left.distance_m, stereo, detector.camera.fx)
        size_error = (left.distance_m - distance) / distance
        stereo_error = math.nan if stereo is None else (stereo.distance_m - distance) / distance
        tolerance = 0.0 if stereo is None else stereo_tolerance_m(stereo.distance_m, detector.camera.fx, 0.07)
        print(
            f"{offset:6.1f} {left.solid_angle_sr / whole:9.2f} {right.solid_angle_sr / whole_right:10.2f}"
            f" {100 * size_error:8.1f} % {100 * stereo_error:8.1f} %  {'yes' if agrees else 'NO':>13}"
            f"  {'yes' if size_agrees_with_ground(left, left_pose) else 'NO'}"
        )
        if abs(left.distance_m - distance) > 2 * tolerance:
            assert not agrees, (
                f"offset {offset} deg: a ball {100 * size_error:.0f} % off by size was accepted"
            )
            refused_wrong += 1
        caught_by_stereo_only += not agrees and size_agrees_with_ground(left, left_pose)
    assert refused_wrong >= 2, "the post hid too little of the ball in every view: the case proves nothing"
    assert caught_by_stereo_only >= 2, "stereo refused nothing the size-vs-ground check accepts"


def _case_index(frames: dict[str, Any], offset_deg: float) -> int:
    first = len(frames["cases"]) - len(POST_OFFSETS_DEG)
    return first + POST_OFFSETS_DEG.index(offset_deg)


@pytest.mark.parametrize(("offset_deg", "expect_used"), [(-14.0, True), (-8.0, False)])
def test_perception_refuses_what_the_cameras_disagree_on(
    frames: dict[str, Any], detector: Detector, offset_deg: float, expect_used: bool
) -> None:
    """Through `observe_frame` with both frames (poses in R): the ball in full view goes into the ball
    filter; the one a fifth hidden, which the size-vs-ground check alone accepts, does not."""
    k = _case_index(frames, offset_deg)
    x, y, yaw = frames["cases"][k]["pose"]
    origin = np.array([x, y, 0.0])
    left, right = (express_in_robot(pose, origin, yaw) for pose in _poses(frames, k))
    pf = ParticleFilter(load_field(FIELD), rng=np.random.default_rng(0))
    pf.reset(RobotPose(x, y, yaw), std_xy_m=0.01, std_yaw_rad=math.radians(0.5))
    world = WorldModel(pf, 0, 1)
    mono = observe_frame(world, detector, frames["rgb"][k], left, 1.0)
    assert mono.ball_used  # the size and the ground-plane distance agree in both cases
    world = WorldModel(pf, 0, 1)
    observation = observe_frame(
        world, detector, frames["rgb"][k], left, 1.0, second_camera=lambda: (frames[f"{RIGHT}_rgb"][k], right)
    )
    assert observation.stereo is not None
    assert observation.ball_used == expect_used
    assert (world.ball() is not None) == expect_used


def test_camera_poses_by_forward_kinematics_are_a_rectified_pair(tulip: Robot) -> None:
    """TULip's two camera frames are parallel, 7 cm apart along their y (the closed form above applies)."""
    import pinocchio as pin

    model = tulip.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, tulip.to_pinocchio(tulip.q_standing_rad))
    left, right = (data.oMf[model.getFrameId(frame)] for frame in (CAMERA, RIGHT))
    assert np.allclose(left.rotation, right.rotation, atol=1e-12)
    assert left.rotation.T @ (left.translation - right.translation) == pytest.approx([0, 0.07, 0], abs=1e-12)
