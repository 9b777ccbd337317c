"""The soccer field with several robots in one MuJoCo scene: every robot's model attached with its
own name prefix, one ball, one physics.

`build_team_scene` takes the one-robot field scene of `runtime.sim.field_scene` (carpet, lines, goals,
ball, the robot with its head cameras), takes its robot out and attaches a copy of it once per robot
through `MjsFrame.attach_body`, each with the prefix `robot_prefix(i)` ("robot0/", "robot1/", ...) on
every joint, actuator, sensor, site, camera and geom. `MujocoSim(robot, model, prefix, data)` then reads
and drives one robot of the shared `MjData`.

Collisions: in the one-robot scene the feet collide (with the carpet, the ball and the goals), the
robot's collision shapes touch the carpet only (contype `BODY_CONTYPE`: a fallen robot lies on them),
and its visual shapes (boxes and cylinders, massless) collide with nothing. Here the visual shapes of
robot i also collide with the other robots' visual shapes, never with their own robot's, the carpet or
the ball (contype bit i + `FIRST_ROBOT_BIT`, above the carpet's and the body shapes' bits;
conaffinity the other robots' bits); the feet collide with the other
robots' feet as with anything. So two robots that walk into each other push each other, torso on
torso, leg on leg, and the ball and the carpet behave as in the one-robot scene.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from runtime.errors import ConfigurationError
from runtime.robot.model import Robot
from runtime.sim.field_scene import build_field_scene, place_robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.robot_scene import BODY_CONTYPE
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.vision.camera import CameraIntrinsics

FIRST_ROBOT_BIT = BODY_CONTYPE.bit_length()
"""The contact bit of robot 0's visual shapes: bit 0 is the carpet's, ball's and feet's, the next the
body shapes' that touch the carpet (`runtime.sim.robot_scene.BODY_CONTYPE`)."""
MAX_ROBOTS = 32 - FIRST_ROBOT_BIT
"""Robots one scene can hold: one contact bit each (MuJoCo's contype is 32 bits)."""
VISUAL_GEOM = "visual_"
"""Name prefix of the robot's visual shapes (`runtime.sim.robot_scene`)."""


def robot_prefix(index: int) -> str:
    """The name prefix of robot `index`'s elements in a team scene."""
    return f"robot{index}/"


def build_team_scene(
    robot: Robot,
    field: FieldDescription,
    ball_xy_m: np.ndarray,
    count: int,
    camera: CameraIntrinsics,
    camera_frames: tuple[str, ...] = ("left_camera", "right_camera"),
) -> mujoco.MjSpec:
    """The field with `count` copies of `robot` (all at the origin: `place_team` puts them) and the ball
    at `ball_xy_m` (field frame); see the module docstring."""
    if not 1 <= count <= MAX_ROBOTS:
        raise ConfigurationError(f"a team scene holds 1 to {MAX_ROBOTS} robots, found {count}")
    origin = RobotPose(0.0, 0.0, 0.0)
    one = build_field_scene(robot, field, ball_xy_m, origin, camera, camera_frames)
    team = one.copy()
    team.modelname = f"{robot.name}_team_of_{count}_on_{field.name}"
    for element in (*team.actuators, *team.sensors, *team.keys):
        team.delete(element)  # the robot's own go with it; the attached copies bring theirs
    team.delete(team.body(robot.base_link))
    for index in range(count):
        frame = team.worldbody.add_frame()
        frame.attach_body(one.copy().body(robot.base_link), robot_prefix(index), "")
    bits = [1 << (index + FIRST_ROBOT_BIT) for index in range(count)]
    for geom in team.geoms:
        for index, prefix in enumerate(robot_prefix(i) for i in range(count)):
            if geom.name.startswith(prefix + VISUAL_GEOM):
                geom.contype = bits[index]
                geom.conaffinity = sum(bits) - bits[index]
    return team


def team_sims(robot: Robot, model: mujoco.MjModel, count: int) -> list[MujocoSim]:
    """One `MujocoSim` per robot of a compiled team scene, all on one `MjData`."""
    data = mujoco.MjData(model)
    return [MujocoSim(robot, model, robot_prefix(index), data) for index in range(count)]


def place_team(sims: Sequence[MujocoSim], poses: Sequence[RobotPose], clearance_m: float = 0.001) -> None:
    """Every robot standing at its pose in F (soles `clearance_m` above the carpet), at rest."""
    if len(sims) != len(poses):
        raise ConfigurationError(f"expected a pose for each of the {len(sims)} robots, found {len(poses)}")
    for sim, pose in zip(sims, poses, strict=True):
        sim.reset(sim.robot.q_standing_rad, clearance_m)
        place_robot(sim, pose)
