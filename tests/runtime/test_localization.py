"""Self-localization: odometry, the line and post likelihoods, the symmetric hypotheses, and the
filter converging from a wrong start on frames MuJoCo renders of a kinematically simulated walk.

The walk is kinematic, not dynamic: the robot's true pose advances by shares of the shipped gaits'
`net_displacement` (from the phase files, as the exported tables carry it) with a slip error the
odometry does not know; at every stop the robot is placed there (`place_robot`) and the head camera
rendered at three head yaws. Frames are rendered in a subprocess with MUJOCO_GL=egl, as in
tests/runtime/test_vision.py (`python -m tests.runtime.test_localization REQUEST.json OUT.npz`); detection and the
filter run here. The camera pose handed to the detector is expressed in the robot's ground frame R
(ground truth camera-in-world composed with the inverse true planar pose: it carries what the joint
angles and the IMU tell, nothing of where the robot is on the field).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from runtime.maths.angles import wrap_angle
from runtime.soccer.field import RobotPose, field_lines, load_field
from runtime.soccer.geometry import compose
from runtime.soccer.localization import (
    LocalizationParameters,
    MotionNoise,
    ParticleFilter,
    PostObservation,
    post_observations,
)
from runtime.soccer.vision import CameraPose, build_detector, load_vision_config
from tests.rendering import run_renderer

FIELD = "robocup_2012_adult"
CAMERA = "left_camera"
STOP_EVERY_S = 3.0
HEAD_YAWS_DEG = (-50.0, 0.0, 50.0)
HEAD_PITCH_DEG = 30.0
WALK = (("walk_forward", 5), ("turn_left", 5))
"""The gaits walked, each for that many stops of `STOP_EVERY_S`: 30 s in all."""
SLIP = (0.08, -0.04, 0.06)
"""True motion = odometry × (1 + slip) per axis (dx, dy, dyaw): what the filter does not know."""
TRUE_START = RobotPose(-2.0, 1.0, 0.2)


# ----------------------------------------------------------------------------------------------
# Rendering (runs in the subprocess)


def render_views(views: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    """Left head camera at every view {pose: [x, y, yaw], head_yaw_deg}; camera pose in R beside it."""
    import mujoco

    from runtime.robot.model import load_robot
    from runtime.sim.field_scene import build_field_scene, place_robot
    from runtime.sim.mujoco_backend import MujocoSim

    robot = load_robot("tulip")
    intrinsics = load_vision_config("tulip").camera
    model = build_field_scene(
        robot, load_field(FIELD), np.array([1.0, 0.0]), RobotPose(), intrinsics
    ).compile()
    sim = MujocoSim(robot, model)
    renderer = mujoco.Renderer(model, height=intrinsics.image_height_px, width=intrinsics.image_width_px)
    ball = int(model.joint("ball").qposadr[0])
    site = model.site(CAMERA).id
    out: dict[str, list[np.ndarray]] = {"rgb": [], "camera_position": [], "camera_rotation": []}
    for view in views:
        q = robot.q_standing_rad.copy()
        q[robot.joint_index("head_yaw")] = math.radians(view["head_yaw_deg"])
        q[robot.joint_index("head_pitch")] = math.radians(HEAD_PITCH_DEG)
        sim.reset(q, clearance_m=0.0)
        x, y, yaw = view["pose"]
        place_robot(sim, RobotPose(x, y, yaw))
        sim.data.qpos[ball : ball + 7] = [30.0, 30.0, 0.11, 1, 0, 0, 0]  # far off the field
        mujoco.mj_forward(model, sim.data)
        renderer.update_scene(sim.data, camera=CAMERA)
        out["rgb"].append(renderer.render().copy())
        c, s = math.cos(yaw), math.sin(yaw)
        world_to_robot = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        out["camera_position"].append(world_to_robot @ (sim.data.site_xpos[site] - np.array([x, y, 0.0])))
        out["camera_rotation"].append(world_to_robot @ sim.data.site_xmat[site].reshape(3, 3))
    renderer.close()
    return {key: np.array(value) for key, value in out.items()}


def render_in_subprocess(views: list[dict[str, Any]], folder: Path) -> dict[str, np.ndarray]:
    request, result = folder / "views.json", folder / "views.npz"
    request.write_text(json.dumps(views))
    return run_renderer("tests.runtime.test_localization", request, result)


# ----------------------------------------------------------------------------------------------
# The walk


GAIT_MOTION = {"walk_forward": (1.10, 0.0, 0.0, 26.0), "turn_left": (0.0, 0.0, math.pi / 2, 26.0)}
"""(dx [m], dy [m], dyaw [rad], duration [s]) of the gaits walked here: those of the shipped
walk_forward and turn_left (their tables' net_displacement and duration_s)."""


def walk_plan() -> list[tuple[float, tuple[float, float, float], RobotPose]]:
    """Stops of the walk: (time [s], odometry since the last stop in R, true pose at the stop)."""
    stops = [(0.0, (0.0, 0.0, 0.0), TRUE_START)]
    pose, time_s = TRUE_START, 0.0
    for name, count in WALK:
        dx, dy, dyaw, duration = GAIT_MOTION[name]
        share = STOP_EVERY_S / duration
        odometry = (share * dx, share * dy, share * dyaw)
        for _ in range(count):
            pose = compose(pose, *(o * (1 + e) for o, e in zip(odometry, SLIP, strict=True)))
            time_s += STOP_EVERY_S
            stops.append((time_s, odometry, pose))
    return stops


@pytest.fixture(scope="module")
def walk(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    plan = walk_plan()
    views = [
        {"pose": [p.x_m, p.y_m, p.yaw_rad], "head_yaw_deg": yaw} for _, _, p in plan for yaw in HEAD_YAWS_DEG
    ]
    frames = render_in_subprocess(views, tmp_path_factory.mktemp("walk"))
    field = load_field(FIELD)
    detector = build_detector(load_vision_config("tulip"), field.feature_sizes())
    observations = []  # per stop: per head yaw (line points (M, 2) in R, posts)
    for k in range(len(plan)):
        per_view = []
        for j in range(len(HEAD_YAWS_DEG)):
            index = k * len(HEAD_YAWS_DEG) + j
            pose = CameraPose(frames["camera_position"][index], frames["camera_rotation"][index])
            found = detector.detect(frames["rgb"][index], pose)
            camera_yaw = math.atan2(pose.rotation_camera_to_world[1, 0], pose.rotation_camera_to_world[0, 0])
            per_view.append(
                (found.line_points.points_on_ground_m[:, :2], post_observations(found.posts, camera_yaw))
            )
        observations.append(per_view)
    return {"plan": plan, "observations": observations, "field": field}


def run_filter(walk: dict[str, Any], pf: ParticleFilter, label: str) -> list[tuple[float, float, float]]:
    """Feed the walk to the filter; (time, position error [m], yaw error [deg]) after every stop."""
    errors = []
    print(f"\n{label}: time [s], error [m], error [deg], spread [m], confidence, line points, posts")
    for (time_s, odometry, truth), views in zip(walk["plan"], walk["observations"], strict=True):
        pf.predict(*odometry)
        for points, posts in views:
            pf.update(points, posts)
        estimate = pf.estimate()
        position_error = math.hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m)
        yaw_error = abs(math.degrees(float(wrap_angle(estimate.yaw_rad - truth.yaw_rad))))
        errors.append((time_s, position_error, yaw_error))
        counts = sum(len(p) for p, _ in views), sum(len(q) for _, q in views)
        print(
            f"  {time_s:5.1f} {position_error:6.3f} {yaw_error:6.1f} {estimate.std_position_m:6.3f} "
            f"{estimate.confidence:5.2f} {counts[0]:4d} {counts[1]:2d}"
        )
    return errors


def test_walk_sees_lines_and_posts(walk: dict[str, Any]) -> None:
    views = [view for stop in walk["observations"] for view in stop]
    assert sum(len(points) for points, _ in views) > 30 * len(views)
    assert sum(len(posts) for _, posts in views) >= 4


def test_converges_from_a_start_2m_and_90deg_off(walk: dict[str, Any]) -> None:
    pf = ParticleFilter(walk["field"], rng=np.random.default_rng(7))
    wrong = compose(TRUE_START, 0.0, 2.0, math.pi / 2)  # 2 m to the left, facing 90° more to the left
    pf.reset(wrong, std_xy_m=0.2, std_yaw_rad=math.radians(10.0))
    errors = run_filter(walk, pf, "start 2 m and 90° off")
    final = errors[-1]
    assert final[1] < 0.3 and final[2] < 10.0, errors
    assert all(e[1] < 0.3 and e[2] < 10.0 for e in errors[-3:]), errors


def test_converges_from_uniformly_spread_particles(walk: dict[str, Any]) -> None:
    pf = ParticleFilter(walk["field"], rng=np.random.default_rng(11))
    errors = run_filter(walk, pf, "uniform start")
    final = errors[-1]
    assert final[1] < 0.3 and final[2] < 10.0, errors


# ----------------------------------------------------------------------------------------------
# Synthetic measurements


def _all_line_points(step_m: float = 0.05) -> np.ndarray:
    lines = field_lines(load_field(FIELD))
    points = []
    for a, b in lines.segments_m:
        t = np.linspace(0.0, 1.0, max(2, int(np.linalg.norm(b - a) / step_m)))[:, None]
        points.append(a + t * (b - a))
    angles = np.linspace(0, 2 * math.pi, int(2 * math.pi * lines.circle_radius_m / step_m), endpoint=False)
    points.append(lines.circle_radius_m * np.column_stack([np.cos(angles), np.sin(angles)]))
    return np.concatenate(points)


def synthetic_view(
    pose: RobotPose, head_yaw_rad: float, rng: np.random.Generator, count: int = 100, noise_m: float = 0.03
) -> np.ndarray:
    """Line points (≤ count, 2) in R that a camera at `pose` looking along `head_yaw_rad` would see
    between 1 and 5 m within ±30°, with Gaussian noise."""
    d = _all_line_points() - np.array([pose.x_m, pose.y_m])
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    relative = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])
    ranges = np.hypot(relative[:, 0], relative[:, 1])
    bearings = np.arctan2(relative[:, 1], relative[:, 0])
    seen = relative[(ranges > 1.0) & (ranges < 5.0) & (np.abs(wrap_angle(bearings - head_yaw_rad)) < 0.5)]
    if len(seen) > count:
        seen = seen[rng.choice(len(seen), count, replace=False)]
    result: np.ndarray = seen + rng.normal(size=seen.shape) * noise_m
    return result


def test_distance_grid_agrees_with_field_lines() -> None:
    field = load_field(FIELD)
    pf = ParticleFilter(field, rng=np.random.default_rng(0))
    points = np.random.default_rng(1).uniform([-5.5, -3.5], [5.5, 3.5], size=(2000, 2))
    exact = field_lines(field).distance_m(points)
    assert np.max(np.abs(pf.line_distance_m(points) - exact)) < 0.015  # half a 2 cm cell's diagonal


def test_predict_composes_odometry_in_the_robot_frame() -> None:
    quiet = LocalizationParameters(particle_count=10, motion=MotionNoise(0.0, 0.0, 0.0, 0.0))
    pf = ParticleFilter(load_field(FIELD), quiet, rng=np.random.default_rng(0))
    pf.reset(RobotPose(1.0, 2.0, math.pi / 2), std_xy_m=0.0, std_yaw_rad=0.0)
    pf.predict(0.5, 0.1, 0.3)
    assert pf.particles[0] == pytest.approx([1.0 - 0.1, 2.0 + 0.5, math.pi / 2 + 0.3])
    pf.predict_displacement({"dx_m": 1.0, "dy_m": 0.0, "dyaw_rad": 0.0}, fraction=0.5)
    heading = math.pi / 2 + 0.3
    assert pf.particles[0][:2] == pytest.approx(
        [0.9 + 0.5 * math.cos(heading), 2.5 + 0.5 * math.sin(heading)]
    )


def test_motion_noise_grows_with_the_motion() -> None:
    pf = ParticleFilter(load_field(FIELD), rng=np.random.default_rng(0))
    pf.reset(RobotPose(), std_xy_m=0.0, std_yaw_rad=0.0)
    pf.predict(1.0, 0.0, 0.0)
    assert np.std(pf.particles[:, 0]) == pytest.approx(0.15, rel=0.15)
    assert np.mean(pf.particles[:, 0]) == pytest.approx(1.0, abs=0.03)


def test_lines_only_keep_both_mirrored_hypotheses_and_a_post_picks_one() -> None:
    field = load_field(FIELD)
    rng = np.random.default_rng(3)
    pf = ParticleFilter(field, rng=rng)
    truth = RobotPose(2.0, 1.0, 0.4)
    mirror = RobotPose(-2.0, -1.0, 0.4 + math.pi)
    half = len(pf.particles) // 2
    assert pf.symmetric
    # from anywhere on the field, after a few lucky particles found the pose: seed one of the two modes
    pf.particles[:half] = np.array([truth.x_m, truth.y_m, truth.yaw_rad]) + rng.normal(size=(half, 3)) * [
        0.3,
        0.3,
        0.1,
    ]
    pf.particles[half:] = pf.mirrored(pf.particles[:half])
    pose = truth
    for k in range(30):
        pf.predict(0.05, 0.0, 0.02)
        pose = compose(pose, 0.05, 0.0, 0.02)
        pf.update(synthetic_view(pose, (k % 3 - 1) * 0.9, rng))
    mirror = RobotPose(-pose.x_m, -pose.y_m, pose.yaw_rad + math.pi)
    near, near_mirror = pf.fraction_near(pose), pf.fraction_near(mirror)
    print(f"\nlines only: weight near the pose {near:.2f}, near its mirror image {near_mirror:.2f}")
    assert near > 0.4 and near_mirror > 0.4
    assert pf.estimate().confidence == pytest.approx(0.5, abs=0.1)
    # the yellow goal's left post (x = 4.5, y = 1.35) seen from the pose: the symmetry breaks
    post = np.array([4.5, 1.35]) - [pose.x_m, pose.y_m]
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    forward, left = c * post[0] + s * post[1], -s * post[0] + c * post[1]
    seen = PostObservation("yellow", math.atan2(left, forward), math.hypot(forward, left))
    for k in range(5):
        pf.update(synthetic_view(pose, (k % 3 - 1) * 0.9, rng), [seen])
    assert not pf.symmetric
    assert pf.fraction_near(pose) > 0.9
    estimate = pf.estimate()
    assert math.hypot(estimate.x_m - pose.x_m, estimate.y_m - pose.y_m) < 0.15


def test_a_start_that_is_far_off_recovers_by_random_and_post_particles() -> None:
    field = load_field(FIELD)
    rng = np.random.default_rng(5)
    pf = ParticleFilter(field, rng=rng)
    truth = RobotPose(1.5, -1.0, 0.3)
    pf.reset(RobotPose(-2.0, 2.0, -1.5), std_xy_m=0.1, std_yaw_rad=0.05)
    post = np.array([4.5, -1.35]) - [truth.x_m, truth.y_m]
    c, s = math.cos(truth.yaw_rad), math.sin(truth.yaw_rad)
    forward, left = c * post[0] + s * post[1], -s * post[0] + c * post[1]
    seen = PostObservation("yellow", math.atan2(left, forward), math.hypot(forward, left))
    for k in range(30):
        pf.update(synthetic_view(truth, (k % 3 - 1) * 0.9, rng), [seen] if k % 3 == 1 else [])
    estimate = pf.estimate()
    assert math.hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m) < 0.2
    assert abs(wrap_angle(estimate.yaw_rad - truth.yaw_rad)) < math.radians(5)


def test_odd_particle_counts_are_refused() -> None:
    with pytest.raises(ValueError, match="even"):
        ParticleFilter(load_field(FIELD), LocalizationParameters(particle_count=11))


if __name__ == "__main__":
    rendered = render_views(json.loads(Path(sys.argv[1]).read_text()))
    np.savez_compressed(sys.argv[2], allow_pickle=False, **rendered)
