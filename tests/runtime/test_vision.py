"""Vision against ground truth: the lens model against closed forms, and the whole pipeline against
frames MuJoCo renders of the field scene, with the true ball, lines, posts and pixel classes.

Rendering needs `MUJOCO_GL=egl` (or `osmesa`) set before mujoco is first imported; in a pytest
session other test modules have imported mujoco long before this one, with the default GLFW
backend, which fails without a display. So the frames are rendered in a subprocess
(`python -m tests.runtime.test_vision CASES.json OUT.npz`, MUJOCO_GL defaulting to egl) that writes the
images, MuJoCo's segmentation and the ground truth to an .npz; everything is checked here.
"""

from __future__ import annotations

import colorsys
import json
import math
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from runtime.errors import InputError
from runtime.robot.model import Robot, load_robot
from runtime.sim.field_scene import build_field_scene, place_robot
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.vision import (
    CameraIntrinsics,
    CameraModel,
    CameraPose,
    Colour,
    ColourTable,
    Detector,
    HsvRange,
    bearing_elevation_rad,
    build_detector,
    calibrate_thresholds,
    camera_pose_from_joints,
    detect_ball,
    load_vision_config,
    rgb_to_hsv,
)
from runtime.soccer.vision.detection import Runs, connected_components
from tests.paths import ROBOTS
from tests.rendering import run_renderer

FIELD = "robocup_2012_adult"
CAMERA = "left_camera"
BALL_DISTANCES_M = (0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
BALL_BEARINGS_DEG = (-20.0, 0.0, 20.0)
AIM_OFFSETS_DEG = (-8.0, 0.0, 8.0)
"""Where the head puts the ball in the image: that many degrees above the image centre."""


# ----------------------------------------------------------------------------------------------
# Rendering (runs in the subprocess)


def ball_cases() -> list[dict[str, Any]]:
    """The ball in front of the robot standing at the origin, at distances and bearings measured from
    the robot (its feet's midpoint), the head pitched so that the ball is in view."""
    cases = []
    for i, distance in enumerate(BALL_DISTANCES_M):
        for j, bearing in enumerate(BALL_BEARINGS_DEG):
            angle = math.radians(bearing)
            cases.append(
                {
                    "kind": "ball",
                    "ball_xy": [distance * math.cos(angle), distance * math.sin(angle)],
                    "pose": [0.0, 0.0, 0.0],
                    "head_yaw_deg": 0.0,
                    "aim_offset_deg": AIM_OFFSETS_DEG[(i + j) % 3],
                }
            )
    cases.append(  # head turned: the pose of the camera comes through head yaw too
        {
            "kind": "ball",
            "ball_xy": [1.2, 1.2],
            "pose": [0.0, 0.0, 0.0],
            "head_yaw_deg": 45.0,
            "aim_offset_deg": 0.0,
        }
    )
    return cases


def scene_cases() -> list[dict[str, Any]]:
    """Views of lines and goals from around the field (ball out of the way unless in view)."""
    view = [
        ("lines", [-1.6, 0.4, 0.0], 0.0, 35.0),  # centre circle and halfway line
        ("lines", [2.6, 0.8, 0.3], 0.0, 30.0),  # goal area and penalty mark
        ("lines", [0.8, 1.6, 1.2], 20.0, 40.0),  # touch line at an angle
        ("lines", [-3.4, -2.0, -2.4], 0.0, 30.0),  # corner of the blue half
        ("goal", [1.5, 0.0, 0.0], 0.0, 5.0),  # the yellow goal 3 m ahead
        ("goal", [-1.0, 0.0, math.pi], 0.0, 5.0),  # the blue goal 3.5 m ahead
    ]
    return [
        {
            "kind": kind,
            "ball_xy": [pose[0] - 1.0, pose[1]],  # behind the robot
            "pose": pose,
            "head_yaw_deg": yaw,
            "head_pitch_deg": pitch,
        }
        for kind, pose, yaw, pitch in view
    ]


def _scene_model(robot: Robot) -> Any:
    config = load_vision_config("tulip")
    return build_field_scene(
        robot, load_field(FIELD), np.array([1.0, 0.0]), RobotPose(), config.camera
    ).compile()


def render_cases(cases: list[dict[str, Any]], timing_frames: int = 0) -> dict[str, np.ndarray]:
    """Render the left head camera for every case; ground truth beside every frame."""
    import mujoco

    from runtime.sim.mujoco_backend import MujocoSim

    robot = load_robot("tulip")
    model = _scene_model(robot)
    intrinsics = load_vision_config("tulip").camera
    sim = MujocoSim(robot, model)
    renderer = mujoco.Renderer(model, height=intrinsics.image_height_px, width=intrinsics.image_width_px)
    ball_address = int(model.joint("ball").qposadr[0])
    camera_site = model.site(CAMERA).id
    lower, upper = robot.limits.lower_rad, robot.limits.upper_rad
    pitch_index, yaw_index = robot.joint_index("head_pitch"), robot.joint_index("head_yaw")
    out: dict[str, list[np.ndarray]] = {
        key: []
        for key in (
            "rgb",
            "geom",
            "q",
            "base_position",
            "base_quat",
            "camera_position",
            "camera_rotation",
            "ball",
        )
    }

    def pose_robot(case: dict[str, Any], q: np.ndarray) -> None:
        sim.reset(q, clearance_m=0.0)
        place_robot(sim, RobotPose(*case["pose"]))
        sim.data.qpos[ball_address : ball_address + 7] = [*case["ball_xy"], 0.11, 1, 0, 0, 0]
        mujoco.mj_forward(model, sim.data)

    for case in cases:
        q = robot.q_standing_rad.copy()
        q[yaw_index] = math.radians(case["head_yaw_deg"])
        q[pitch_index] = math.radians(case.get("head_pitch_deg", 30.0))
        pose_robot(case, q)
        if "aim_offset_deg" in case:  # pitch the head until the ball sits at the wanted elevation
            for _ in range(8):
                rotation = sim.data.site_xmat[camera_site].reshape(3, 3)
                ball_in_camera = rotation.T @ (sim.data.body("ball").xpos - sim.data.site_xpos[camera_site])
                elevation = math.atan2(ball_in_camera[2], math.hypot(ball_in_camera[0], ball_in_camera[1]))
                wanted = q[pitch_index] - (elevation - math.radians(case["aim_offset_deg"]))
                q[pitch_index] = np.clip(wanted, lower[pitch_index] + 0.01, upper[pitch_index] - 0.01)
                pose_robot(case, q)
        renderer.update_scene(sim.data, camera=CAMERA)
        out["rgb"].append(renderer.render().copy())
        renderer.enable_segmentation_rendering()
        renderer.update_scene(sim.data, camera=CAMERA)
        segmentation = renderer.render()
        renderer.disable_segmentation_rendering()
        is_geom = segmentation[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        out["geom"].append(np.where(is_geom, segmentation[..., 0], -1).astype(np.int32))
        out["q"].append(q.copy())
        position, quat = sim.base_pose()
        out["base_position"].append(position)
        out["base_quat"].append(quat)
        out["camera_position"].append(sim.data.site_xpos[camera_site].copy())
        out["camera_rotation"].append(sim.data.site_xmat[camera_site].reshape(3, 3).copy())
        out["ball"].append(sim.data.body("ball").xpos.copy())
    arrays = {key: np.array(value) for key, value in out.items()}
    if timing_frames:  # the last case again and again; a physics step as the baseline
        started = time.perf_counter()
        for _ in range(timing_frames):
            renderer.update_scene(sim.data, camera=CAMERA)
            renderer.render()
        arrays["render_s_per_frame"] = np.array((time.perf_counter() - started) / timing_frames)
        started = time.perf_counter()
        for _ in range(timing_frames):
            mujoco.mj_step(model, sim.data)
        arrays["step_s"] = np.array((time.perf_counter() - started) / timing_frames)
    renderer.close()
    return arrays


def render_in_subprocess(
    cases: list[dict[str, Any]], folder: Path, timing_frames: int = 0
) -> dict[str, np.ndarray]:
    """`render_cases` in a fresh interpreter whose MUJOCO_GL defaults to egl (see the module docstring)."""
    request, result = folder / "cases.json", folder / "frames.npz"
    request.write_text(json.dumps({"cases": cases, "timing_frames": timing_frames}))
    return run_renderer("tests.runtime.test_vision", request, result)


# ----------------------------------------------------------------------------------------------
# Fixtures and ground truth


@pytest.fixture(scope="module")
def frames(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    cases = ball_cases() + scene_cases()
    arrays = render_in_subprocess(cases, tmp_path_factory.mktemp("frames"))
    return {"cases": cases, **arrays}


@pytest.fixture(scope="module")
def scene(tulip: Robot) -> Any:
    return _scene_model(tulip)


@pytest.fixture(scope="module")
def detector() -> Detector:
    return build_detector(load_vision_config("tulip"), load_field(FIELD).feature_sizes())


def _pose(frames: dict[str, Any], k: int) -> CameraPose:
    return CameraPose(frames["camera_position"][k], frames["camera_rotation"][k])


def _indices(frames: dict[str, Any], kind: str) -> list[int]:
    return [k for k, case in enumerate(frames["cases"]) if case["kind"] == kind]


def _true_labels(model: Any, geom_ids: np.ndarray) -> np.ndarray:
    """MuJoCo's segmentation as colour classes (robot, nets and sky are `UNKNOWN`)."""
    classes = np.zeros(model.ngeom + 1, dtype=np.uint8)  # index −1 (no geom) → the last entry, UNKNOWN
    for geom in range(model.ngeom):
        name = model.geom(geom).name
        if name == "floor":
            classes[geom] = Colour.FIELD
        elif name.startswith("line_"):
            classes[geom] = Colour.LINE
        elif name == "ball":
            classes[geom] = Colour.BALL
        elif name.startswith(("goal_yellow_post", "goal_yellow_crossbar")):
            classes[geom] = Colour.YELLOW
        elif name.startswith(("goal_blue_post", "goal_blue_crossbar")):
            classes[geom] = Colour.BLUE
    labels: np.ndarray = classes[geom_ids]
    return labels


def _true_line_segments(model: Any) -> np.ndarray:
    """Centre-lines (N, 2, 2) of the line boxes of the scene (each box reaches width/2 past its ends)."""
    segments = []
    for geom in range(model.ngeom):
        if model.geom(geom).name.startswith("line_"):
            half_length = model.geom_size[geom][0] - model.geom_size[geom][1]
            centre = model.geom_pos[geom][:2]
            w, _, _, z = model.geom_quat[geom]
            yaw = 2 * math.atan2(z, w)
            axis = np.array([math.cos(yaw), math.sin(yaw)])
            segments.append([centre - half_length * axis, centre + half_length * axis])
    return np.array(segments)


def _distance_to_segments(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    start, along = segments[:, 0], segments[:, 1] - segments[:, 0]
    t = np.clip(np.sum((points[:, None] - start) * along, axis=-1) / np.sum(along * along, axis=-1), 0.0, 1.0)
    distances: np.ndarray = np.min(
        np.linalg.norm(points[:, None] - (start + t[..., None] * along), axis=-1), axis=1
    )
    return distances


# ----------------------------------------------------------------------------------------------
# The lens model against closed forms


def _intrinsics(k1: float = 0.0, k2: float = 0.0) -> CameraIntrinsics:
    return CameraIntrinsics(
        image_width_px=320,
        image_height_px=240,
        focal_length_px=(283.0, 281.0),
        principal_point_px=(161.2, 118.4),
        radial_distortion=(k1, k2),
    )


@pytest.mark.parametrize(("k1", "k2"), [(0.0, 0.0), (-0.25, 0.08), (0.12, -0.01), (-0.1, 0.0)])
def test_inverse_lens_model_round_trips_the_forward_model(k1: float, k2: float) -> None:
    camera = CameraModel(_intrinsics(k1, k2))
    rng = np.random.default_rng(2)
    pixels = rng.uniform([0, 0], [319, 239], (2000, 2))
    rays = camera.pixels_to_rays(pixels)
    assert np.allclose(np.linalg.norm(rays, axis=-1), 1.0)
    assert np.allclose(camera.project(rays * rng.uniform(0.2, 9.0, (2000, 1))), pixels, atol=1e-9)
    undistorted = rng.uniform(-0.6, 0.6, (2000, 2))
    assert np.allclose(camera.undistort(camera.distort(undistorted)), undistorted, atol=1e-12)
    bearing, elevation = bearing_elevation_rad(rays)
    assert np.allclose(np.tan(bearing), rays[:, 1] / rays[:, 0])
    assert np.all(
        (np.abs(bearing) < camera.intrinsics.horizontal_field_of_view_rad) & (np.abs(elevation) < 1.0)
    )


def test_undistortion_agrees_with_cardanos_formula() -> None:
    """With k2 = 0 the undistorted radius solves r + k1 r³ = r_d; for k1 > 0 in closed form."""
    k1 = 0.15
    camera = CameraModel(_intrinsics(k1, 0.0))
    r_d = np.linspace(0.01, 0.8, 50)
    p, q = 1.0 / k1, -r_d / k1  # depressed cubic r³ + p r + q = 0, one real root
    root = np.sqrt((q / 2) ** 2 + (p / 3) ** 3)
    closed_form = np.cbrt(-q / 2 + root) + np.cbrt(-q / 2 - root)
    undistorted = camera.undistort(np.stack([r_d, np.zeros_like(r_d)], axis=-1))[:, 0]
    assert np.allclose(undistorted, closed_form, atol=1e-13)


def test_distortion_that_folds_inside_the_image_is_refused() -> None:
    with pytest.raises(ValueError, match="folds over"):
        CameraModel(_intrinsics(-0.9, 0.0))


def test_pixel_solid_angles() -> None:
    """Without distortion the image's solid angle is that of a rectangular pyramid; with it, every
    pixel's solid angle matches the finite-difference Jacobian of the inverse lens model."""
    intrinsics = CameraIntrinsics(
        image_width_px=320,
        image_height_px=240,
        focal_length_px=(283.0, 283.0),
        principal_point_px=(159.5, 119.5),
    )
    half_width, half_height = np.arctan(160 / 283.0), np.arctan(120 / 283.0)
    pyramid = 4 * np.arcsin(np.sin(half_width) * np.sin(half_height))
    assert CameraModel(intrinsics).solid_angle_map_sr.sum() == pytest.approx(pyramid, rel=1e-4)
    camera = CameraModel(_intrinsics(-0.25, 0.08))
    pixels = np.array([[0.0, 0.0], [160.0, 120.0], [300.0, 20.0], [17.0, 230.0]])
    step = 1e-4
    du = (
        camera.pixels_to_normalized(pixels + [step, 0]) - camera.pixels_to_normalized(pixels - [step, 0])
    ) / (2 * step)
    dv = (
        camera.pixels_to_normalized(pixels + [0, step]) - camera.pixels_to_normalized(pixels - [0, step])
    ) / (2 * step)
    area = np.abs(du[:, 0] * dv[:, 1] - du[:, 1] * dv[:, 0])
    rho = np.sum(camera.pixels_to_normalized(pixels) ** 2, axis=-1)
    expected = area / (1 + rho) ** 1.5
    found = camera.solid_angle_map_sr[pixels[:, 1].astype(int), pixels[:, 0].astype(int)]
    assert np.allclose(found, expected, rtol=1e-6)


@pytest.mark.parametrize(("k1", "k2"), [(0.0, 0.0), (-0.25, 0.08)])
def test_ball_distance_from_an_exact_silhouette(k1: float, k2: float) -> None:
    """A sphere drawn exactly through the (distorted) lens model: distance and direction come back."""
    camera = CameraModel(_intrinsics(k1, k2))
    pose = CameraPose(np.array([0.0, 0.0, 1.2]), np.eye(3))
    radius = 0.11
    for distance, bearing_deg, elevation_deg in [
        (0.5, 10, -5),
        (1.0, -20, 10),
        (2.0, 20, -15),
        (4.0, 0, 0),
        (4.0, 24, 18),
    ]:
        b, e = math.radians(bearing_deg), math.radians(elevation_deg)
        direction = np.array([math.cos(e) * math.cos(b), math.cos(e) * math.sin(b), math.sin(e)])
        cone = math.asin(radius / distance)
        labels = np.where(camera.ray_map @ direction > math.cos(cone), Colour.BALL, Colour.FIELD).astype(
            np.uint8
        )
        ball = detect_ball(Runs.of_labels(labels), camera, pose, 2 * radius, 1)
        assert ball is not None
        assert ball.distance_m == pytest.approx(distance, rel=0.01)
        assert math.degrees(math.acos(min(1.0, float(ball.direction_in_camera @ direction)))) < 0.05
        assert np.allclose(
            ball.position_in_world_m, pose.position_m + distance * direction, atol=0.01 * distance
        )


@pytest.mark.parametrize(("k1", "k2"), [(0.0, 0.0), (-0.25, 0.08)])
def test_a_ball_cut_by_the_image_border_from_its_outline(k1: float, k2: float) -> None:
    """A sphere drawn exactly, with up to 70 % of its silhouette beyond the image border (the ball at
    the feet with the head pitched down as far as it goes): the cone fitted to the outline gives the
    direction within 0.3° and the distance within 2 %; the cut solid angle alone is off by far more."""
    camera = CameraModel(_intrinsics(k1, k2))
    pose = CameraPose(np.array([0.0, 0.0, 1.2]), np.eye(3))
    radius, distance = 0.11, 0.6
    cone = math.asin(radius / distance)
    half_height = math.atan2(camera.height / 2, camera.fy)
    for bearing_deg, elevation, side in [
        (0.0, -half_height, "bottom, half cut"),
        (0.0, -half_height - 0.4 * cone, "bottom, 70 % cut"),
        (-5.0, half_height + 0.2 * cone, "top, 60 % cut"),
    ]:
        b = math.radians(bearing_deg)
        direction = np.array(
            [math.cos(elevation) * math.cos(b), math.cos(elevation) * math.sin(b), math.sin(elevation)]
        )
        labels = np.where(camera.ray_map @ direction > math.cos(cone), Colour.BALL, Colour.FIELD).astype(
            np.uint8
        )
        ball = detect_ball(Runs.of_labels(labels), camera, pose, 2 * radius, 1)
        assert ball is not None and ball.touches_border, side
        angle_error = math.degrees(math.acos(min(1.0, float(ball.direction_in_camera @ direction))))
        assert angle_error < 0.3, (side, angle_error)
        assert ball.distance_m == pytest.approx(distance, rel=0.02), side
        cut = 1.0 - ball.solid_angle_sr / (2 * math.pi * (1 - math.cos(cone)))
        assert cut > 0.4, side  # the solid angle alone would put the ball 25 % or more too far


# ----------------------------------------------------------------------------------------------
# Segmentation and components


def test_rgb_to_hsv_agrees_with_colorsys() -> None:
    rng = np.random.default_rng(3)
    colours = rng.integers(0, 256, (500, 3), dtype=np.uint8)
    hue, saturation, value = rgb_to_hsv(colours)
    expected = np.array([colorsys.rgb_to_hsv(*(c / 255.0)) for c in colours])
    assert np.allclose(np.mod(hue / 360.0 - expected[:, 0] + 0.5, 1.0) - 0.5, 0.0, atol=1e-12)
    assert np.allclose(saturation, expected[:, 1]) and np.allclose(value, expected[:, 2])


def test_hue_ranges_wrap_through_red() -> None:
    red = HsvRange(hue_deg=(340.0, 20.0), saturation=(0.5, 1.0), value=(0.2, 1.0))
    hue = np.array([350.0, 5.0, 30.0, 330.0])
    assert red.contains(hue, np.full(4, 0.8), np.full(4, 0.8)).tolist() == [True, True, False, False]


def test_colour_table_classifies_as_the_thresholds() -> None:
    thresholds = load_vision_config("tulip").colours
    table = ColourTable.from_thresholds(thresholds)
    rng = np.random.default_rng(4)
    image = rng.integers(0, 256, (120, 160, 3), dtype=np.uint8)
    cell_centres = ((image >> 2).astype(float) * 4 + 1.5) / 255.0
    hue, saturation, value = rgb_to_hsv(cell_centres)
    expected = np.zeros(image.shape[:2], dtype=np.uint8)
    for colour, box in reversed(thresholds.ranges().items()):  # the first in precedence is written last
        expected[box.contains(hue, saturation, value)] = colour
    assert np.array_equal(table.classify(image), expected)


def test_connected_components_agree_with_scipy() -> None:
    from scipy import ndimage

    rng = np.random.default_rng(5)
    for density in (0.1, 0.4, 0.6):
        mask = rng.random((60, 80)) < density
        runs = Runs.of_mask(mask)
        mine = np.zeros(mask.shape, dtype=int)
        for label, component in enumerate(connected_components(runs), 1):
            for r, s, e in zip(
                runs.rows[component], runs.starts[component], runs.ends[component], strict=True
            ):
                mine[r, s : e + 1] = label
        theirs, count = ndimage.label(mask, structure=np.ones((3, 3)))
        assert mine.max() == count
        pairs = set(zip(mine[mask].tolist(), theirs[mask].tolist(), strict=True))
        assert len(pairs) == count  # the same partition of the pixels


def test_vision_yaml_with_a_mistake_is_refused_with_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "vision.yaml"
    shutil.copy(ROBOTS / "tulip" / "vision.yaml", path)
    text = path.read_text()
    path.write_text(text.replace("  ball: {hue_deg:", "  bal: {hue_deg:"))
    line = next(i for i, text_line in enumerate(path.read_text().splitlines(), 1) if "  bal: {" in text_line)
    with pytest.raises(InputError) as caught:
        load_vision_config(path)
    assert f"{path}:{line}:3: colours.bal: unknown key 'bal' (did you mean 'ball'?)" in str(caught.value)
    path.write_text(text.replace("saturation: [0.7, 1.0]", "saturation: [1.0, 0.7]"))
    with pytest.raises(InputError, match=r"saturation: expected low <= high"):
        load_vision_config(path)


def test_vision_config_names_the_robots_cameras(tulip: Robot) -> None:
    cameras = set(tulip.camera_frames)
    assert set(load_vision_config("tulip").camera_frames) <= cameras


def test_nothing_is_found_in_an_empty_field(detector: Detector) -> None:
    green = np.zeros((240, 320, 3), dtype=np.uint8)
    green[..., 1] = 140
    found = detector.detect(green, CameraPose(np.array([0, 0, 1.2]), np.eye(3)))
    assert found.ball is None and found.posts == [] and len(found.line_points) == 0
    with pytest.raises(ValueError, match="expected a 240 x 320 frame"):
        detector.detect(green[:100], CameraPose(np.array([0, 0, 1.2]), np.eye(3)))


# ----------------------------------------------------------------------------------------------
# Against MuJoCo


def test_camera_pose_by_forward_kinematics_is_mujocos(tulip: Robot, frames: dict[str, Any]) -> None:
    for k in range(len(frames["cases"])):
        pose = camera_pose_from_joints(
            tulip, frames["q"][k], CAMERA, frames["base_position"][k], frames["base_quat"][k]
        )
        assert np.allclose(pose.position_m, frames["camera_position"][k], atol=1e-9)
        assert np.allclose(pose.rotation_camera_to_world, frames["camera_rotation"][k], atol=1e-9)


def test_ball_bearing_and_distance_against_mujoco(frames: dict[str, Any], detector: Detector) -> None:
    rows = []
    for k in _indices(frames, "ball"):
        pose = _pose(frames, k)
        ball = detector.detect(frames["rgb"][k], pose).ball
        assert ball is not None, f"no ball found in frame {k} ({frames['cases'][k]})"
        truth = frames["ball"][k]
        to_ball = truth - pose.position_m
        true_bearing = math.atan2(to_ball[1], to_ball[0])
        seen = pose.rays_to_world(ball.direction_in_camera)
        bearing_error = math.degrees(math.remainder(math.atan2(seen[1], seen[0]) - true_bearing, 2 * math.pi))
        true_distance = float(np.linalg.norm(to_ball))
        distance_error = (ball.distance_m - true_distance) / true_distance
        ground_error = float(np.linalg.norm(ball.position_on_ground_m - truth))
        rows.append(
            (
                float(np.linalg.norm(truth[:2])),
                math.degrees(true_bearing),
                bearing_error,
                true_distance,
                ball.distance_m,
                100 * distance_error,
                100 * ground_error,
                ball.pixel_count,
                ball.touches_border,
            )
        )
    print("\nball seen by the left camera vs MuJoCo (robot at the origin, head pitched to the ball)")
    print(" ground  bearing  bearing   camera→ball [m]   distance  ground pt  pixels  border")
    print("  [m]     [deg]   err [deg]  true    seen     err [%]   err [cm]")
    for row in rows:
        print(
            f"{row[0]:6.2f} {row[1]:8.1f} {row[2]:9.3f} {row[3]:7.3f} {row[4]:7.3f} {row[5]:9.2f} {row[6]:9.2f}"
            f" {row[7]:7d}  {'yes' if row[8] else 'no'}"
        )
    table = np.array([row[:7] for row in rows])
    print(f"worst: bearing {np.abs(table[:, 2]).max():.3f} deg, distance {np.abs(table[:, 5]).max():.2f} %")
    assert np.all(np.abs(table[:, 2]) < 2.0)
    assert np.all(np.abs(table[:, 5]) < 10.0)


def test_ball_direction_agrees_with_mujocos_camera(frames: dict[str, Any], detector: Detector) -> None:
    """A tight check of the camera conversion (orientation, field of view, principal point)."""
    worst = 0.0
    for k in _indices(frames, "ball"):
        pose = _pose(frames, k)
        ball = detector.detect(frames["rgb"][k], pose).ball
        assert ball is not None
        truth = pose.points_to_camera(frames["ball"][k])
        angle = math.degrees(
            math.acos(min(1.0, float(ball.direction_in_camera @ truth / np.linalg.norm(truth))))
        )
        worst = max(worst, angle)
    print(f"\nworst angle between the seen and the true ball direction: {worst:.4f} deg")
    assert worst < 0.1


def test_segmentation_against_mujocos_segmentation(frames: dict[str, Any], scene: Any) -> None:
    """The shipped thresholds, and thresholds calibrated on half of the frames, classify the pixels
    of every colour class as MuJoCo's segmentation does (robot, nets and sky must stay unclaimed)."""
    images = frames["rgb"]
    truth = np.array([_true_labels(scene, ids) for ids in frames["geom"]])
    shipped = load_vision_config("tulip").colours
    calibrated = calibrate_thresholds(np.concatenate(images[::2]), np.concatenate(truth[::2]), base=shipped)
    for name, thresholds, which in (
        ("shipped", shipped, slice(None)),
        ("calibrated", calibrated, slice(1, None, 2)),
    ):
        table = ColourTable.from_thresholds(thresholds)
        found = np.array([table.classify(image) for image in images[which]])
        expected = truth[which]
        print(f"\n{name} thresholds:")
        for colour in (Colour.FIELD, Colour.LINE, Colour.BALL, Colour.YELLOW, Colour.BLUE):
            true_pixels, found_pixels = expected == colour, found == colour
            both = int(np.count_nonzero(true_pixels & found_pixels))
            recall = both / max(1, int(np.count_nonzero(true_pixels)))
            precision = both / max(1, int(np.count_nonzero(found_pixels)))
            print(
                f"  {colour.name:7s} recall {recall:.4f} precision {precision:.4f} ({np.count_nonzero(true_pixels)} px)"
            )
            assert recall > 0.99 and precision > 0.99, (name, colour)
    print(f"calibrated: {calibrated.model_dump()}")


def test_line_points_lie_on_the_field_lines(frames: dict[str, Any], scene: Any, detector: Detector) -> None:
    segments = _true_line_segments(scene)
    print("\nline points on the ground vs the scene's line boxes")
    for k in _indices(frames, "lines"):
        points = detector.detect(frames["rgb"][k], _pose(frames, k)).line_points
        assert len(points) >= 30, frames["cases"][k]
        distance = _distance_to_segments(points.points_on_ground_m[:, :2], segments)
        median, p95, worst = np.percentile(distance, [50, 95, 100])
        print(
            f"  pose {frames['cases'][k]['pose']}: {len(points)} points, off the line by median {100 * median:.1f} cm,"
            f" 95 % {100 * p95:.1f} cm, worst {100 * worst:.1f} cm"
        )
        assert median < 0.02 and p95 < 0.05


def test_goal_posts_are_found_where_they_stand(
    frames: dict[str, Any], scene: Any, detector: Detector
) -> None:
    print("\ngoal posts on the ground vs the scene's posts")
    for k, colour in zip(_indices(frames, "goal"), (Colour.YELLOW, Colour.BLUE), strict=True):
        name = colour.name.lower()
        truth = np.array([scene.geom(f"goal_{name}_post_{side}").pos[:2] for side in ("left", "right")])
        posts = detector.detect(frames["rgb"][k], _pose(frames, k)).posts
        assert [post.colour for post in posts] == [colour, colour]
        camera_xy = frames["camera_position"][k][:2]
        for post in posts:
            assert post.foot_visible and not post.cut_at_side
            error = float(np.min(np.linalg.norm(truth - post.position_on_ground_m[:2], axis=-1)))
            distance = float(np.min(np.linalg.norm(truth - camera_xy, axis=-1)))
            print(
                f"  {name} post at {np.round(post.position_on_ground_m[:2], 3)}: {100 * error:.1f} cm off at {distance:.1f} m"
            )
            assert error < 0.05 * distance


if __name__ == "__main__":
    request = json.loads(Path(sys.argv[1]).read_text())
    rendered = render_cases(request["cases"], request["timing_frames"])
    np.savez_compressed(sys.argv[2], allow_pickle=False, **rendered)
