"""Build the MuJoCo scene of a robot from its pinocchio model and robot.yaml, through `MjSpec`.

Nothing here is hand-kept: bodies, inertias, joint placements, axes and limits are read from the
pinocchio model of the URDF; drives, sensors and feet from robot.yaml. The scene holds a floor, the
robot on a free joint (its URDF collision shapes touching the floor only, the foot boxes everything), torque ("motor") actuators saturating at the derived torque limits, joint
armature, damping and friction, joint encoders, an IMU and four touch sensors per foot.
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING

import mujoco
import numpy as np
import pinocchio as pin

from runtime.errors import ConfigurationError
from runtime.robot.meshes import load_mesh
from runtime.robot.side import SIDES

if TYPE_CHECKING:
    from runtime.robot.model import Robot

TOUCH_SITE_RADIUS_M = 0.015
"""Radius of the sphere around each contact corner inside which a touch sensor counts contacts [m]."""

FLOOR_FRICTION = (1.0, 0.005, 0.0001)
"""Sliding, torsional and rolling friction of the floor (carpet-like)."""


def _set_pose(element: mujoco.MjsBody | mujoco.MjsGeom | mujoco.MjsSite, placement: pin.SE3) -> None:
    element.pos = placement.translation
    element.quat = pin.Quaternion(placement.rotation).coeffs()[[3, 0, 1, 2]]  # wxyz


def _hinge_axis(joint: pin.JointModel) -> np.ndarray:
    short = joint.shortname()
    named = {
        "JointModelRX": (1.0, 0.0, 0.0),
        "JointModelRY": (0.0, 1.0, 0.0),
        "JointModelRZ": (0.0, 0.0, 1.0),
    }
    if short in named:
        return np.array(named[short])
    if short == "JointModelRevoluteUnaligned":
        return np.asarray(joint.extract().axis)
    raise ConfigurationError(f"joint type {short} is not supported in the MuJoCo scene")


BODY_CONTYPE = 2
"""Contact bit of the robot's body shapes (not the feet): they touch the floor only, so that a fall or a
get-up lies on the ground while a walk (legs swinging past each other, the ball at the feet) is simulated
exactly as before, with the foot boxes as the only contacts."""
FLOOR_CONAFFINITY = 1 | BODY_CONTYPE
"""The floor meets the feet and ball (bit 1) and the robot's body shapes (`BODY_CONTYPE`)."""


def _add_shapes(robot: Robot, spec: mujoco.MjSpec, bodies: dict[int, mujoco.MjsBody], role: str) -> None:
    """The URDF's shapes of `role`: "visual" (drawn, never colliding; meshes read with trimesh,
    `runtime.robot.meshes`) or "collision" (bodies other than the feet, touching the floor only, not drawn)."""
    model = robot.pinocchio_floating_base
    feet = {model.frames[model.getFrameId(robot.sole_frame(side))].parentJoint for side in SIDES}
    for link_name, link in robot.tree.links.items():
        if not model.existFrame(link_name):
            continue
        frame = model.frames[model.getFrameId(link_name)]
        if role == "collision" and frame.parentJoint in feet:
            continue  # the foot box stands for the foot (`_add_feet`)
        for geometry in link.visuals if role == "visual" else link.collisions:
            name = f"{role}_{link_name}_{geometry.index}"
            if role == "visual":
                geom = bodies[frame.parentJoint].add_geom(
                    name=name, contype=0, conaffinity=0, group=1, density=0, rgba=[0.75, 0.75, 0.8, 1]
                )
            else:
                geom = bodies[frame.parentJoint].add_geom(
                    name=name,
                    contype=BODY_CONTYPE,
                    conaffinity=0,
                    group=3,
                    density=0,
                    friction=FLOOR_FRICTION,
                )
            size = np.asarray(geometry.size_m)
            if geometry.kind == "box":
                geom.type, geom.size = mujoco.mjtGeom.mjGEOM_BOX, size / 2
            elif geometry.kind == "cylinder":
                geom.type, geom.size = mujoco.mjtGeom.mjGEOM_CYLINDER, [size[0], size[1] / 2, 0]
            elif geometry.kind == "sphere":
                geom.type, geom.size = mujoco.mjtGeom.mjGEOM_SPHERE, [size[0], 0, 0]
            else:
                mesh = load_mesh(robot.tree, geometry, robot.mesh_folders)
                spec.add_mesh(name=name, uservert=mesh.vertices_m.ravel(), userface=mesh.faces.ravel())
                geom.type, geom.meshname = mujoco.mjtGeom.mjGEOM_MESH, name
            transform = geometry.transform_geometry_to_link
            _set_pose(geom, frame.placement * pin.SE3(transform[:3, :3], transform[:3, 3]))


def build_scene(robot: Robot) -> mujoco.MjSpec:
    """The robot on a floor as an `MjSpec` (call `.compile()`); joint names as in the URDF."""
    model = robot.pinocchio_floating_base
    spec = mujoco.MjSpec()
    spec.modelname = robot.name
    spec.option.timestep = robot.control_period_s  # one physics step per control period
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = model.gravity.linear
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.autolimits = True
    spec.compiler.degree = False  # joint ranges below are in radians
    world = spec.worldbody
    world.add_light(name="sun", pos=[0, 0, 4], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        friction=FLOOR_FRICTION,
        conaffinity=FLOOR_CONAFFINITY,
        rgba=[0.3, 0.5, 0.3, 1],
    )
    bodies = _add_bodies(robot, world)
    imu = _frame_site(robot, bodies, robot.imu_frame)
    for camera in robot.camera_frames:
        _frame_site(robot, bodies, camera)
    _add_feet(robot, spec, bodies)
    _add_shapes(robot, spec, bodies, "visual")
    _add_shapes(robot, spec, bodies, "collision")
    _add_drives_and_sensors(robot, spec, imu)
    return spec


def _add_bodies(robot: Robot, world: mujoco.MjsBody) -> dict[int, mujoco.MjsBody]:
    """One body per pinocchio joint (the root on a free joint), with the URDF's inertias and hinges
    carrying the limits, armature, damping and friction of robot.yaml; keyed by pinocchio joint id."""
    model = robot.pinocchio_floating_base
    child_link = {name: j.child for name, j in robot.tree.joints.items()}
    bodies: dict[int, mujoco.MjsBody] = {}
    for joint_id in range(1, model.njoints):
        parent_id = model.parents[joint_id]
        name = model.names[joint_id]
        parent = world if parent_id == 0 else bodies[parent_id]
        body = parent.add_body(name=robot.base_link if joint_id == 1 else child_link[name])
        _set_pose(body, model.jointPlacements[joint_id])
        inertia = model.inertias[joint_id]
        body.explicitinertial = True
        body.mass = inertia.mass
        body.ipos = inertia.lever
        tensor = inertia.inertia
        body.fullinertia = [
            tensor[0, 0],
            tensor[1, 1],
            tensor[2, 2],
            tensor[0, 1],
            tensor[0, 2],
            tensor[1, 2],
        ]
        bodies[joint_id] = body
        if joint_id == 1:
            body.add_freejoint(name="floating_base")
            continue
        index = robot.joint_index(name)
        body.add_joint(
            name=name,
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=_hinge_axis(model.joints[joint_id]),
            range=[robot.limits.lower_rad[index], robot.limits.upper_rad[index]],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            armature=robot.armature_kgm2[index],
            damping=robot.damping_Nms_per_rad[index],
            frictionloss=robot.friction_Nm[index],
        )
    return bodies


def _frame_site(robot: Robot, bodies: dict[int, mujoco.MjsBody], frame_name: str) -> mujoco.MjsSite:
    """A site at a URDF frame (IMU, camera, sole)."""
    model = robot.pinocchio_floating_base
    frame = model.frames[model.getFrameId(frame_name)]
    site = bodies[frame.parentJoint].add_site(name=frame_name, size=[0.01, 0, 0], group=3)
    _set_pose(site, frame.placement)
    return site


def _add_feet(robot: Robot, spec: mujoco.MjSpec, bodies: dict[int, mujoco.MjsBody]) -> None:
    """Per foot: the sole site, a box whose bottom corners are the contact corners, and a touch
    sensor at each corner (the force sensors)."""
    model = robot.pinocchio_floating_base
    for side in SIDES:
        sole = model.frames[model.getFrameId(robot.sole_frame(side))]
        foot_body = bodies[sole.parentJoint]
        _frame_site(robot, bodies, robot.sole_frame(side))
        corners = robot.contact_corners_in_sole_m(side)
        half_height = robot.collision_box_height_m(side) / 2
        centre = corners.mean(axis=0) + [0, 0, half_height]
        box = foot_body.add_geom(
            name=f"{side}_foot_box",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[*((corners.max(axis=0) - corners.min(axis=0))[:2] / 2), half_height],
            friction=FLOOR_FRICTION,
            rgba=[0.2, 0.2, 0.25, 1],
        )
        _set_pose(box, sole.placement * pin.SE3(np.eye(3), centre))
        for k, corner in enumerate(corners):
            site = foot_body.add_site(
                name=f"{side}_contact_{k}",
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[TOUCH_SITE_RADIUS_M, 0, 0],
                group=3,
            )
            _set_pose(site, sole.placement * pin.SE3(np.eye(3), corner))
            spec.add_sensor(
                name=f"{side}_touch_{k}",
                type=mujoco.mjtSensor.mjSENS_TOUCH,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=site.name,
            )


def _add_drives_and_sensors(robot: Robot, spec: mujoco.MjSpec, imu: mujoco.MjsSite) -> None:
    """A torque motor saturating at the derived limit and position and velocity encoders per joint;
    the IMU's orientation, gyro and accelerometer."""
    for index, name in enumerate(robot.joint_names):
        torque = robot.limits.torque_Nm[index]
        spec.add_actuator(
            name=name,
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            ctrlrange=[-torque, torque],
            ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )
        for quantity, sensor_type in (
            ("pos", mujoco.mjtSensor.mjSENS_JOINTPOS),
            ("vel", mujoco.mjtSensor.mjSENS_JOINTVEL),
        ):
            spec.add_sensor(
                name=f"{name}_{quantity}", type=sensor_type, objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=name
            )
    for sensor_type, suffix in (
        (mujoco.mjtSensor.mjSENS_FRAMEQUAT, "quat"),
        (mujoco.mjtSensor.mjSENS_GYRO, "gyro"),
        (mujoco.mjtSensor.mjSENS_ACCELEROMETER, "accel"),
    ):
        spec.add_sensor(
            name=f"imu_{suffix}", type=sensor_type, objtype=mujoco.mjtObj.mjOBJ_SITE, objname=imu.name
        )


_COMPILED: weakref.WeakKeyDictionary[Robot, mujoco.MjModel] = weakref.WeakKeyDictionary()


def compiled_scene(robot: Robot) -> mujoco.MjModel:
    """The robot's scene (`build_scene`) compiled, once per `Robot` object."""
    model = _COMPILED.get(robot)
    if model is None:
        model = _COMPILED[robot] = build_scene(robot).compile()
    return model
