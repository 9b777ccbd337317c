"""The MuJoCo scene of the soccer field (`runtime.soccer.field` describes it).

The scene (`build_field_scene`): the robot's `build_scene` spec; the whole floor coloured as the
carpet (the border strip has no edge to see); the white lines as thin flat boxes lying on the floor
(visual only: contype = conaffinity = 0); the goals' posts and crossbars as coloured cylinders and
their nets as grey boxes (collidable, so the ball bounces off them); the ball
(`runtime.sim.ball.add_ball`); one MuJoCo camera at each camera site of the head with the intrinsics
of `vision.yaml`. Rendering is set up for the vision tests: no shadows, matte materials, one sample
per pixel, a brighter headlight.

Robot start pose: `MujocoSim.reset` always stands the robot at the origin facing +x, so the scene
carries the pose two ways: a keyframe `start` (standing posture, robot at the pose, ball in place)
for `mujoco.mj_resetDataKeyframe` and viewers, and `place_robot(sim, pose)` to call after
`MujocoSim.reset`, which turns and shifts the floating base to the pose.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from runtime.errors import ConfigurationError
from runtime.robot.model import Robot
from runtime.sim.ball import BALL_MASS_KG, BALL_RADIUS_M, add_ball
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.robot_scene import build_scene
from runtime.soccer.field import FieldDescription, GoalColour, Rgb, RobotPose, field_lines
from runtime.soccer.vision.camera import CameraIntrinsics, CameraPose

LINE_THICKNESS_M = 0.0005
"""Height of the line boxes above the carpet [m]: paint, enough for the depth buffer to keep them above
the floor, too little for their grey side faces to show."""


CIRCLE_SEGMENTS = 64
"""Straight pieces of the drawn centre circle (each 7.4 cm long on a 1.5 m circle; 1 mm off the arc)."""


NET_THICKNESS_M = 0.01
"""Thickness of the boxes that stand for the goal nets [m]."""


HEADLIGHT_AMBIENT = (0.3, 0.3, 0.3)
"""Ambient light of the scene's headlight (MuJoCo's default is 0.1)."""


HEADLIGHT_DIFFUSE = (0.5, 0.5, 0.5)
"""Diffuse light of the scene's headlight (MuJoCo's default is 0.4)."""


MATTE = "matte"
"""Material of the field's geoms: no specular highlight, no reflection."""


PAINT = "paint"
"""Material of the lines: matte and glowing a little (`PAINT_EMISSION`), so that the thin side faces
of the line boxes, lit less than their tops, still look white as paint would."""


PAINT_EMISSION = 0.5


SPHERE_SLICES = 64
"""Tessellation of rendered spheres (MuJoCo's default 28 makes the ball's outline 0.6 % smaller)."""


# MuJoCo cameras look along their −z with y up; our camera frames look along +x with z up. Columns:
# the MuJoCo camera axes (x right, y up, z backward) in our camera frame.
_ROTATION_MUJOCO_CAMERA_TO_CAMERA = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def _yaw_quat_wxyz(yaw_rad: float) -> np.ndarray:
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


def _add_line(
    world: mujoco.MjsBody, name: str, start: np.ndarray, end: np.ndarray, width: float, rgb: Rgb
) -> None:
    along = end - start
    world.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[*((start + end) / 2), LINE_THICKNESS_M / 2],
        quat=_yaw_quat_wxyz(math.atan2(along[1], along[0])),
        size=[(np.linalg.norm(along) + width) / 2, width / 2, LINE_THICKNESS_M / 2],
        contype=0,
        conaffinity=0,
        material=PAINT,
        rgba=[*rgb, 1.0],
    )


def _add_goal(spec: mujoco.MjSpec, field: FieldDescription, side: float, colour: GoalColour) -> None:
    goals = field.goals
    world = spec.worldbody
    radius = goals.post_diameter_m / 2
    x = side * field.dimensions.length_m / 2
    post_y = goals.inner_width_m / 2 + radius
    post_height = goals.crossbar_height_m + goals.post_diameter_m
    rgba = [*(field.colours.yellow_rgb if colour == "yellow" else field.colours.blue_rgb), 1.0]
    net_rgba = [*field.colours.net_rgb, 1.0]
    prefix = f"goal_{colour}"
    for name, y in (("left", side * post_y), ("right", -side * post_y)):  # as seen from the field
        world.add_geom(
            name=f"{prefix}_post_{name}",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            pos=[x, y, post_height / 2],
            size=[radius, post_height / 2, 0],
            material=MATTE,
            rgba=rgba,
        )
    world.add_geom(
        name=f"{prefix}_crossbar",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        fromto=[x, -post_y, goals.crossbar_height_m + radius, x, post_y, goals.crossbar_height_m + radius],
        size=[radius, 0, 0],
        material=MATTE,
        rgba=rgba,
    )
    back_x = x + side * goals.depth_m
    half_height = goals.crossbar_height_m / 2
    half_thickness = NET_THICKNESS_M / 2
    world.add_geom(
        name=f"{prefix}_net_back",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[back_x, 0.0, half_height],
        size=[half_thickness, post_y, half_height],
        material=MATTE,
        rgba=net_rgba,
    )
    for name, y in (("left", post_y), ("right", -post_y)):
        world.add_geom(
            name=f"{prefix}_net_{name}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[x + side * (goals.depth_m + radius) / 2, y, half_height],
            size=[(goals.depth_m - radius) / 2, half_thickness, half_height],
            material=MATTE,
            rgba=net_rgba,
        )


def _add_camera(spec: mujoco.MjSpec, frame: str, intrinsics: CameraIntrinsics) -> None:
    """A fixed MuJoCo camera at camera site `frame`, looking along the site's +x with its z up."""
    (fx, fy), (cx, cy) = intrinsics.focal_length_px, intrinsics.principal_point_px
    centre = ((intrinsics.image_width_px - 1) / 2, (intrinsics.image_height_px - 1) / 2)
    if not math.isclose(fx, fy, rel_tol=1e-9) or not np.allclose((cx, cy), centre, atol=1e-9):
        raise ConfigurationError(
            f"MuJoCo renders square pixels around the image centre {centre}; found f = ({fx}, {fy}), c = ({cx}, {cy})"
        )
    site = spec.site(frame)
    if site is None:
        raise ConfigurationError(f"no camera site '{frame}' in the robot's scene")
    site_quat = np.array(site.quat, dtype=float)
    camera_in_site = np.zeros(4)
    mujoco.mju_mat2Quat(camera_in_site, _ROTATION_MUJOCO_CAMERA_TO_CAMERA.flatten())
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, site_quat / np.linalg.norm(site_quat), camera_in_site)
    body = site.parent
    body.add_camera(
        name=frame,
        mode=mujoco.mjtCamLight.mjCAMLIGHT_FIXED,
        pos=np.array(site.pos, dtype=float),
        quat=quat,
        fovy=math.degrees(intrinsics.vertical_field_of_view_rad),
    )


def build_field_scene(
    robot: Robot,
    field: FieldDescription,
    ball_xy_m: np.ndarray,
    robot_pose: RobotPose,
    camera: CameraIntrinsics,
    camera_frames: tuple[str, ...] = ("left_camera", "right_camera"),
) -> mujoco.MjSpec:
    """The robot on the field with the ball at `ball_xy_m` (field frame); see the module docstring.

    Raises `ConfigurationError` if the field's ball is not the one `runtime.sim.ball.add_ball` simulates, or
    if the intrinsics cannot be rendered by MuJoCo (non-square pixels, off-centre principal point).
    """
    if not math.isclose(field.ball.diameter_m, 2 * BALL_RADIUS_M) or not math.isclose(
        field.ball.mass_kg, BALL_MASS_KG
    ):
        raise ConfigurationError(
            f"the field's ball ({field.ball.diameter_m} m, {field.ball.mass_kg} kg) differs from the simulated one "
            f"({2 * BALL_RADIUS_M} m, {BALL_MASS_KG} kg, runtime/sim/ball.py)"
        )
    spec = build_scene(robot)
    spec.modelname = f"{robot.name}_on_{field.name}"
    spec.visual.quality.numslices = SPHERE_SLICES
    spec.visual.quality.numstacks = SPHERE_SLICES // 2
    # One sample per pixel, at its centre, as the pinhole model assumes. With MuJoCo's default 4x
    # multisampling the ball's edge pixels blend orange with green into the yellow goal's hue, and
    # the ball looks 1.7 % smaller (measured at 1.8 m).
    spec.visual.quality.offsamples = 0
    for light in spec.lights:
        light.castshadow = False  # 8x faster rendering (FACTS.md); the colour classes need no shadows
    # A lit hall rather than one sun: more light from the viewer, so that the vertical posts are not
    # much darker than the carpet (the headlight's defaults are ambient 0.1, diffuse 0.4).
    spec.visual.headlight.ambient = HEADLIGHT_AMBIENT
    spec.visual.headlight.diffuse = HEADLIGHT_DIFFUSE
    # Each geom keeps its own rgba, which MuJoCo shows instead of the material's colour.
    spec.add_material(name=MATTE, specular=0.0, shininess=0.0, reflectance=0.0)
    spec.add_material(name=PAINT, specular=0.0, shininess=0.0, reflectance=0.0, emission=PAINT_EMISSION)
    floor = spec.geom("floor")
    floor.material = MATTE
    floor.rgba = [*field.colours.carpet_rgb, 1.0]
    world = spec.worldbody
    lines = field_lines(field)
    for k, (start, end) in enumerate(lines.segments_m):
        _add_line(world, f"line_{k}", start, end, lines.width_m, field.colours.line_rgb)
    radius = lines.circle_radius_m
    for k in range(CIRCLE_SEGMENTS):
        a, b = (2 * math.pi * np.array([k, k + 1]) / CIRCLE_SEGMENTS).tolist()
        start = lines.circle_centre_m + radius * np.array([math.cos(a), math.sin(a)])
        end = lines.circle_centre_m + radius * np.array([math.cos(b), math.sin(b)])
        _add_line(world, f"line_circle_{k}", start, end, lines.width_m, field.colours.line_rgb)
    _add_goal(spec, field, 1.0, field.goals.colour_at_positive_x)
    _add_goal(spec, field, -1.0, field.goals.colour_at_negative_x)
    add_ball(spec, np.asarray(ball_xy_m, dtype=float))
    ball = spec.geom("ball")
    ball.material = MATTE
    ball.rgba = [*field.ball.colour_rgb, 1.0]
    for frame in camera_frames:
        _add_camera(spec, frame, camera)
    _add_start_keyframe(spec, robot, robot_pose)
    return spec


def place_robot(sim: MujocoSim, pose: RobotPose) -> None:
    """Turn the floating base about the world z axis by `pose.yaw_rad` and shift it by (x, y), from
    wherever `MujocoSim.reset` put it (standing at the origin facing +x); then `mj_forward`. Call
    `sim.read()` afterwards for the sensor readings at the new pose (the IMU sees the new heading)."""
    address = int(sim.model.joint(sim.prefix + "floating_base").qposadr[0])
    position, quat = sim.data.qpos[address : address + 3], sim.data.qpos[address + 3 : address + 7]
    turn = _yaw_quat_wxyz(pose.yaw_rad)
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, turn)
    turned = np.zeros(4)
    mujoco.mju_mulQuat(turned, turn, quat.copy())
    position[:] = rotation.reshape(3, 3) @ position + np.array([pose.x_m, pose.y_m, 0.0])
    quat[:] = turned
    mujoco.mj_forward(sim.model, sim.data)


def _add_start_keyframe(spec: mujoco.MjSpec, robot: Robot, pose: RobotPose) -> None:
    """Keyframe `start`: standing posture 1 mm above the carpet at `pose`, the ball where it was put."""
    sim = MujocoSim(robot, spec.compile())
    sim.reset(robot.q_standing_rad, clearance_m=0.001)
    place_robot(sim, pose)
    spec.add_key(name="start", qpos=sim.data.qpos.copy())


def camera_pose_from_mujoco(model: mujoco.MjModel, data: mujoco.MjData, site: str) -> CameraPose:
    """Ground truth: the pose of a camera site (x forward, y left, z up) after `mj_forward`."""
    site_id = model.site(site).id
    return CameraPose(data.site_xpos[site_id].copy(), data.site_xmat[site_id].reshape(3, 3).copy())
