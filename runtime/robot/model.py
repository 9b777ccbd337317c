"""Load a robot folder (`robots/<name>/`: URDF + robot.yaml) into one validated `Robot`.

The `Robot` is the single source of truth for every later step: joint order and limits, feet,
pinocchio models (fixed and floating base) and the MuJoCo model built from the same numbers.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runtime import resources
from runtime.config import YamlDocument, load_yaml, validate
from runtime.errors import ConfigurationError, InputError, Problem, did_you_mean
from runtime.robot.description import (
    LIMIT_AGREEMENT,
    RobotDescription,
    armature_kgm2,
    continuous_torque_Nm,
    torque_limit_Nm,
    velocity_limit_rad_s,
)
from runtime.robot.side import SIDES, Side
from runtime.robot.urdf import UrdfInfo, read_urdf

if TYPE_CHECKING:
    import pinocchio as pin

LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
"""The six joints of each leg, hip to ankle; full names are `{left,right}_<joint>`."""

CONTROL_PERIOD_S = 0.001
"""Period of the on-board control loop [s] (1 kHz): the rate of joint tables and of MuJoCo's step."""


def leg_joint_names(side: Side) -> tuple[str, ...]:
    """The six leg joint names of one side, hip to ankle."""
    return tuple(f"{side}_{joint}" for joint in LEG_JOINTS)


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits in the robot's joint order (arrays of shape (n,))."""

    lower_rad: np.ndarray
    upper_rad: np.ndarray
    velocity_rad_s: np.ndarray
    torque_Nm: np.ndarray
    continuous_torque_Nm: np.ndarray


class Robot:
    """A validated robot: description, URDF facts, limits, and lazily built models."""

    def __init__(self, folder: Path, description: RobotDescription, urdf: UrdfInfo, model_hash: str):
        self.folder = folder
        self.description = description
        self.urdf = urdf
        self.model_hash = model_hash
        self.name = description.name
        self.joint_names: tuple[str, ...] = tuple(description.joints)
        self.leg_joint_names: tuple[str, ...] = leg_joint_names(Side.LEFT) + leg_joint_names(Side.RIGHT)
        drives = [(j, description.motors[j.motor]) for j in description.joints.values()]
        urdf_joints = [urdf.joints[name] for name in self.joint_names]
        self.limits = JointLimits(
            lower_rad=np.array([j.lower for j in urdf_joints]),
            upper_rad=np.array([j.upper for j in urdf_joints]),
            velocity_rad_s=np.array([velocity_limit_rad_s(j, m) for j, m in drives]),
            torque_Nm=np.array([torque_limit_Nm(j, m) for j, m in drives]),
            continuous_torque_Nm=np.array([continuous_torque_Nm(j, m) for j, m in drives]),
        )
        self.armature_kgm2 = np.array([armature_kgm2(j, m) for j, m in drives])
        self.damping_Nms_per_rad = np.array([j.damping_Nms_per_rad for j, _ in drives])
        self.friction_Nm = np.array([j.friction_Nm for j, _ in drives])
        self.kp_Nm_per_rad = np.array([j.kp_Nm_per_rad for j, _ in drives])
        self.kd_Nms_per_rad = np.array([j.kd_Nms_per_rad for j, _ in drives])
        self.joint_resolution_rad = 2 * np.pi / description.encoders.joint_counts_per_rev
        self.motor_resolution_rad = np.array(
            [2 * np.pi / (description.encoders.motor_counts_per_rev * j.gear_ratio) for j, _ in drives]
        )
        standing = description.standing_posture_deg
        self.q_standing_rad = np.radians([standing.get(name, 0.0) for name in self.joint_names])

    @property
    def urdf_path(self) -> Path:
        return self.urdf.path

    @property
    def control_period_s(self) -> float:
        """Period of the control loop [s]; tables must be sampled at its rate."""
        return CONTROL_PERIOD_S

    @property
    def nq(self) -> int:
        """Number of actuated joints."""
        return len(self.joint_names)

    def joint_index(self, name: str) -> int:
        """Index of joint `name` in the robot's joint order."""
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise ConfigurationError(
                f"no joint '{name}' in {self.name}{did_you_mean(name, self.joint_names)}"
            ) from None

    def sole_frame(self, side: Side) -> str:
        return self.description.feet[side].sole_frame

    def contact_corners_in_sole_m(self, side: Side) -> np.ndarray:
        """The four contact corners of a foot in its sole frame, shape (4, 3), z = 0 [m]."""
        corners = np.array(self.description.feet[side].contact_corners_in_sole_m)
        return np.hstack([corners, np.zeros((4, 1))])

    @cached_property
    def pinocchio_fixed_base(self) -> pin.Model:
        """Model rooted at the base link fixed to the world."""
        import pinocchio as pin

        return pin.buildModelFromUrdf(str(self.urdf_path))

    @cached_property
    def pinocchio_floating_base(self) -> pin.Model:
        """Model with a free-flyer root joint; q = [x y z qx qy qz qw, joints in pinocchio order]."""
        import pinocchio as pin

        return pin.buildModelFromUrdf(str(self.urdf_path), pin.JointModelFreeFlyer())

    @cached_property
    def pinocchio_q_index(self) -> np.ndarray:
        """`q_pin[index[i]] = q_robot[i]` for the fixed-base pinocchio model."""
        model = self.pinocchio_fixed_base
        return np.array([model.joints[model.getJointId(name)].idx_q for name in self.joint_names])

    def to_pinocchio(self, q_robot: np.ndarray) -> np.ndarray:
        """Joint vector in robot order → fixed-base pinocchio configuration."""
        q = np.zeros(self.pinocchio_fixed_base.nq)
        q[self.pinocchio_q_index] = q_robot
        return q

    def from_pinocchio(self, q_pin: np.ndarray) -> np.ndarray:
        """Fixed-base pinocchio configuration (or velocity, torque) → robot joint order."""
        return np.asarray(q_pin)[self.pinocchio_q_index]

    def position_com_in_base_m(self, q_robot: np.ndarray) -> np.ndarray:
        """Whole-body CoM in the base-link frame [m].

        (pinocchio's `centerOfMass` on the fixed-base model leaves out the base link's own mass, which
        sits in the universe joint; the floating-base model at the identity base pose includes it.)
        """
        import pinocchio as pin

        model = self.pinocchio_floating_base
        q = pin.neutral(model)
        q[7:] = self.to_pinocchio(q_robot)
        return pin.centerOfMass(model, model.createData(), q).copy()


def _cross_check(document: YamlDocument, description: RobotDescription, urdf: UrdfInfo) -> list[Problem]:
    problems: list[Problem] = []
    links = set(urdf.links)

    def need_link(field_path: tuple[str | int, ...], name: str, what: str) -> None:
        if name not in links:
            message = f"{what} '{name}' is not a link of {urdf.path.name}{did_you_mean(name, links)}"
            problems.append(document.problem(field_path, message))

    if description.base_link != urdf.root_link:
        problems.append(
            document.problem(
                ("base_link",),
                f"expected the URDF root link '{urdf.root_link}', found '{description.base_link}'",
            )
        )
    need_link(("imu", "frame"), description.imu.frame, "IMU frame")
    for index, camera in enumerate(description.cameras):
        need_link(("cameras", index, "frame"), camera.frame, "camera frame")
    for side, foot in description.feet.items():
        need_link(("feet", side, "link"), foot.link, "foot link")
        need_link(("feet", side, "sole_frame"), foot.sole_frame, "sole frame")
        corners = np.array(foot.contact_corners_in_sole_m)
        xs, ys = np.unique(corners[:, 0]), np.unique(corners[:, 1])
        if len(xs) != 2 or len(ys) != 2:
            problems.append(
                document.problem(
                    ("feet", side, "contact_corners_in_sole_m"),
                    "expected the 4 corners of a rectangle aligned with the sole axes",
                )
            )
    for name, joint in description.joints.items():
        if joint.motor not in description.motors:
            message = f"unknown motor '{joint.motor}'{did_you_mean(joint.motor, description.motors)}"
            problems.append(document.problem(("joints", name, "motor"), message))
    for name in description.standing_posture_deg:
        if name not in description.joints:
            message = f"not a joint of this robot{did_you_mean(name, description.joints)}"
            problems.append(document.problem(("standing_posture_deg", name), message))
    moving = {name for name, joint in urdf.joints.items() if joint.type != "fixed"}
    for name in description.joints:
        if name not in urdf.joints:
            problems.append(
                document.problem(
                    ("joints", name),
                    f"no joint '{name}' in {urdf.path.name}{did_you_mean(name, urdf.joints)}",
                )
            )
        elif urdf.joints[name].type != "revolute":
            problems.append(
                document.problem(
                    ("joints", name), f"expected a revolute joint, found '{urdf.joints[name].type}'"
                )
            )
    for name in sorted(moving - set(description.joints)):
        problems.append(
            Problem(
                urdf.path,
                urdf.joints[name].line,
                1,
                f"joint[{name}]",
                "moving joint not listed in robot.yaml joints",
            )
        )
    for name in leg_joint_names(Side.LEFT) + leg_joint_names(Side.RIGHT):
        if name not in description.joints:
            problems.append(document.problem(("joints",), f"missing leg joint '{name}'"))
    if problems:
        return problems
    for name, joint in description.joints.items():
        motor = description.motors[joint.motor]
        urdf_joint = urdf.joints[name]
        for label, written, derived in (
            ("effort", urdf_joint.effort, torque_limit_Nm(joint, motor)),
            ("velocity", urdf_joint.velocity, velocity_limit_rad_s(joint, motor)),
        ):
            if abs(written - derived) > LIMIT_AGREEMENT * derived:
                problems.append(
                    Problem(
                        urdf.path,
                        urdf_joint.line,
                        1,
                        f"joint[{name}].limit.{label}",
                        f"expected {derived:.4g} (derived from robot.yaml motor and gear), found {written:.4g}",
                    )
                )
    return problems


def load_robot(name_or_folder: str | Path) -> Robot:
    """Load a robot folder given by path, or by name from the search path (`runtime.resources`).

    Raises `InputError` naming file, line and field."""
    candidate = Path(name_or_folder)
    folder = candidate if candidate.is_dir() else resources.find("robots", str(name_or_folder))
    if folder is None or not (folder / "robot.yaml").is_file():
        known = resources.known_robots()
        raise InputError.single(
            candidate / "robot.yaml" if folder is None else folder / "robot.yaml",
            f"no robot '{name_or_folder}'{did_you_mean(str(name_or_folder), known)}; known: {', '.join(known) or 'none'} "
            f"(searched {resources.describe_search_path('robots')})",
        )
    yaml_path = folder / "robot.yaml"
    document = load_yaml(yaml_path)
    description = validate(RobotDescription, document)
    urdf_path = folder / description.urdf
    if not urdf_path.is_file():
        raise InputError([document.problem(("urdf",), f"no such file: {urdf_path}")])
    urdf = read_urdf(urdf_path)
    problems = _cross_check(document, description, urdf)
    if problems:
        raise InputError(problems)
    digest = hashlib.sha256()
    for path in (yaml_path, urdf_path):
        digest.update(path.read_bytes())
    return Robot(folder, description, urdf, digest.hexdigest())


def floor_placement_of_base(robot: Robot, q_robot: np.ndarray) -> pin.SE3:
    """Pose of the base link in the world that puts the soles on the floor z = 0 [m].

    The world origin is the midpoint of the two sole origins; its axes are the left sole's (the
    posture must hold both soles parallel, as in standing). Raises `ConfigurationError` otherwise.
    """
    import pinocchio as pin

    model = robot.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.to_pinocchio(q_robot))
    left, right = (data.oMf[model.getFrameId(robot.sole_frame(side))] for side in SIDES)
    if not np.allclose(left.rotation, right.rotation, atol=1e-9):
        raise ConfigurationError("the posture does not hold both soles parallel")
    midpoint = 0.5 * (left.translation + right.translation)
    sole_to_base = pin.SE3(left.rotation, midpoint)
    base_in_world = sole_to_base.inverse()
    return base_in_world
