"""Load a robot folder (`robots/<name>/`: URDF + robot.yaml) into one validated `Robot`.

The `Robot` is the single source of truth for every later step: joint order and roles, limits,
feet, IMU and cameras, pinocchio models (fixed and floating base, with the soles robot.yaml adds
as frames and its locked joints made rigid) and, through `runtime.sim`, the MuJoCo scene.

robot.yaml comes in two forms, both resolved by `runtime.robot.resolve_v2` into the same numbers:
version 1 (`runtime.robot.description`: leg joints named by convention, motor data for every
joint) and version 2 (`runtime.robot.description_v2`: the URDF's own names mapped to roles).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from runtime import resources
from runtime.config import load_yaml, validate
from runtime.errors import ConfigurationError, InputError, Problem, did_you_mean
from runtime.robot.description import RobotDescription
from runtime.robot.description_v2 import LEG_ROLES, RobotDescriptionV2
from runtime.robot.frames import add_pose_frame
from runtime.robot.meshes import search_folders
from runtime.robot.resolve_v1 import cross_check_v1, v1_as_v2
from runtime.robot.resolve_v2 import ResolvedRobot, resolve_description
from runtime.robot.side import SIDES, Side
from runtime.robot.urdf import read_urdf

if TYPE_CHECKING:
    import pinocchio as pin

CONTROL_PERIOD_S = 0.001
"""Period of the on-board control loop [s] (1 kHz): the rate of joint tables and of MuJoCo's step."""


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits in the robot's joint order (arrays of shape (n,))."""

    lower_rad: np.ndarray
    upper_rad: np.ndarray
    velocity_rad_s: np.ndarray
    torque_Nm: np.ndarray
    continuous_torque_Nm: np.ndarray


class Robot:
    """A validated robot: its resolved numbers, its roles, and lazily built models."""

    def __init__(self, folder: Path, resolved: ResolvedRobot):
        d = resolved.description
        self.folder = folder
        self.resolved = resolved
        self.tree = resolved.tree
        self.name = d.name
        self.base_link = d.base_link
        self.joint_names: tuple[str, ...] = resolved.joint_names
        self.leg_joint_names: tuple[str, ...] = resolved.leg_joint_names
        self.limits = JointLimits(
            resolved.lower_rad,
            resolved.upper_rad,
            resolved.velocity_rad_s,
            resolved.torque_Nm,
            resolved.continuous_torque_Nm,
        )
        self.limit_source = resolved.limit_source
        self.armature_kgm2 = resolved.armature_kgm2
        self.damping_Nms_per_rad = resolved.damping_Nms_per_rad
        self.friction_Nm = resolved.friction_Nm
        self.kp_Nm_per_rad = resolved.kp_Nm_per_rad.copy()
        self.kd_Nms_per_rad = resolved.kd_Nms_per_rad.copy()
        self.joint_resolution_rad = resolved.joint_resolution_rad
        self.motor_resolution_rad = resolved.motor_resolution_rad
        self.q_standing_rad = resolved.q_standing_rad
        self.imu_frame = d.imu.frame
        self.rotation_imu_to_base = resolved.rotation_imu_to_base
        self.camera_frames: tuple[str, ...] = tuple(c.frame for c in d.cameras)
        self.head_joints: dict[str, str] = {
            role: name for role in ("yaw", "pitch") if (name := getattr(d.head, role)) is not None
        }
        self.locked_joints: tuple[str, ...] = tuple(d.locked_joints)
        self.required_static_margin_m = float(d.required_static_margin_m)
        self.required_zmp_margin_m = float(d.required_zmp_margin_m)
        self.ground_friction_coefficient = float(d.ground_friction_coefficient)
        self.stabilizer = d.stabilizer
        """robot.yaml's `stabilizer` section (None: this robot plays open loop only)."""
        self.warnings = resolved.warnings
        self.model_hash = model_sha256(resolved)

    @property
    def urdf_path(self) -> Path:
        return self.tree.path

    @property
    def mesh_folders(self) -> list[Path]:
        """Where `package://` meshes are searched after the URDF's own folder tree (`runtime.robot.meshes`)."""
        return search_folders([self.folder / p for p in self.resolved.description.mesh_search_path])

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

    def leg_joints(self, side: Side) -> tuple[str, ...]:
        """The six joints of one leg in role order (`LEG_ROLES`: hip yaw, roll, pitch, knee, ankle pitch, roll)."""
        return self.resolved.description.legs[side].joints()

    def leg_joint(self, side: Side, role: str) -> str:
        """The URDF joint of leg role `role` (one of `LEG_ROLES`) on one side."""
        return self.leg_joints(side)[LEG_ROLES.index(role)]

    def sole_frame(self, side: Side) -> str:
        """Name of the sole frame: a URDF link, or the frame robot.yaml adds at a pose."""
        return self.resolved.soles[side].name

    def contact_corners_in_sole_m(self, side: Side) -> np.ndarray:
        """The four contact corners of a foot in its sole frame, shape (4, 3), z = 0 [m]."""
        corners = self.resolved.contact_corners_in_sole_m[side]
        return np.hstack([corners, np.zeros((4, 1))])

    def collision_box_height_m(self, side: Side) -> float:
        """Height of the simulated foot box [m]."""
        return float(self.resolved.description.feet[side].collision_box_height_m)

    def _finish(self, model: pin.Model) -> pin.Model:
        """Add the soles given as poses and make the locked joints rigid at the standing posture."""
        import pinocchio as pin

        for side in SIDES:
            sole = self.resolved.soles[side]
            if not sole.is_urdf_link:
                add_pose_frame(model, sole.name, sole.link, sole.transform_sole_to_link)
        if not self.locked_joints:
            return model
        q = pin.neutral(model)
        for name, angle_deg in self.resolved.description.standing_posture_deg.items():
            q[model.joints[model.getJointId(name)].idx_q] = np.radians(angle_deg)
        return pin.buildReducedModel(model, [model.getJointId(n) for n in self.locked_joints], q)

    @cached_property
    def pinocchio_fixed_base(self) -> pin.Model:
        """Model rooted at the base link fixed to the world. The base link's mass, and that of every
        body merged into it by a locked joint, sits in `inertias[0]`."""
        import pinocchio as pin

        return self._finish(pin.buildModelFromUrdf(str(self.urdf_path)))

    @cached_property
    def pinocchio_floating_base(self) -> pin.Model:
        """Model with a free-flyer root joint; q = [x y z qx qy qz qw, joints in pinocchio order]."""
        import pinocchio as pin

        return self._finish(pin.buildModelFromUrdf(str(self.urdf_path), pin.JointModelFreeFlyer()))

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


def _numbers(values: Any) -> Any:
    """Floats as exact hex strings, arrays as nested lists of them: a canonical form for hashing."""
    if isinstance(values, np.ndarray):
        return {"shape": list(values.shape), "values": [float(v).hex() for v in values.ravel()]}
    if isinstance(values, float | int) and not isinstance(values, bool):
        return float(values).hex()
    return values


def model_sha256(resolved: ResolvedRobot) -> str:
    """SHA-256 of the resolved model: the URDF's bytes, then a canonical JSON of every number and name
    the robot is controlled and simulated with (docs/robots.md, "The model hash").

    Defined over the resolved model, not robot.yaml's bytes, so that the same robot written in either
    form of robot.yaml (or with other comments) has the same hash, and tables made for one serve the other.
    A new robot.yaml section that changes what a table means must be added here."""
    d = resolved.description
    canonical = {
        "name": d.name,
        "base_link": d.base_link,
        "joint_names": list(resolved.joint_names),
        "legs": {side.value: list(d.legs[side].joints()) for side in SIDES},
        "head": {role: getattr(d.head, role) for role in ("yaw", "pitch")},
        "locked_joints": list(d.locked_joints),
        "standing_posture_deg": {k: _numbers(v) for k, v in sorted(d.standing_posture_deg.items())},
        "limits": {
            key: _numbers(getattr(resolved, key))
            for key in ("lower_rad", "upper_rad", "velocity_rad_s", "torque_Nm", "continuous_torque_Nm")
        },
        "drives": {
            key: _numbers(getattr(resolved, key))
            for key in (
                "armature_kgm2",
                "damping_Nms_per_rad",
                "friction_Nm",
                "kp_Nm_per_rad",
                "kd_Nms_per_rad",
            )
        },
        "encoders": [_numbers(resolved.joint_resolution_rad), _numbers(resolved.motor_resolution_rad)],
        "feet": {
            side.value: {
                "link": d.feet[side].link,
                "sole": resolved.soles[side].name,
                "sole_link": resolved.soles[side].link,
                "transform_sole_to_link": _numbers(resolved.soles[side].transform_sole_to_link),
                "contact_corners_in_sole_m": _numbers(resolved.contact_corners_in_sole_m[side]),
                "collision_box_height_m": _numbers(d.feet[side].collision_box_height_m),
            }
            for side in SIDES
        },
        "imu": {"frame": d.imu.frame, "rotation_imu_to_base": _numbers(resolved.rotation_imu_to_base)},
        "cameras": [[c.frame, c.convention] for c in d.cameras],
        "required_static_margin_m": _numbers(d.required_static_margin_m),
        "required_zmp_margin_m": _numbers(d.required_zmp_margin_m),
    }
    digest = hashlib.sha256(resolved.tree.path.read_bytes())
    digest.update(json.dumps(canonical, sort_keys=True, separators=(",", ":")).encode())
    return digest.hexdigest()


def robot_folder(name_or_folder: str | Path) -> Path:
    """A robot folder given by path, or by name on the search path (`runtime.resources`).

    Raises `InputError` naming what was searched when there is no such robot."""
    candidate = Path(name_or_folder)
    folder = candidate if candidate.is_dir() else resources.find("robots", str(name_or_folder))
    if folder is None or not (folder / "robot.yaml").is_file():
        known = resources.known_robots()
        raise InputError.single(
            candidate / "robot.yaml" if folder is None else folder / "robot.yaml",
            f"no robot '{name_or_folder}'{did_you_mean(str(name_or_folder), known)}; known: {', '.join(known) or 'none'} "
            f"(searched {resources.describe_search_path('robots')})",
        )
    return folder


def load_robot(name_or_folder: str | Path) -> Robot:
    """Load a robot folder given by path, or by name from the search path (`runtime.resources`).

    robot.yaml may be version 1 or 2 (`version: 2`). Raises `InputError` naming file, line and field."""
    folder = robot_folder(name_or_folder)
    document = load_yaml(folder / "robot.yaml")
    version = document.data.get("version", 1) if isinstance(document.data, dict) else 1
    if version == 2:
        return Robot(folder, resolve_description(folder, document, validate(RobotDescriptionV2, document)))
    if version != 1:
        raise InputError([document.problem(("version",), f"expected 1 or 2, found {version!r}")])
    description = validate(RobotDescription, document)
    urdf_path = folder / description.urdf
    if not urdf_path.is_file():
        raise InputError([document.problem(("urdf",), f"no such file: {urdf_path}")])
    problems: list[Problem] = cross_check_v1(document, description, read_urdf(urdf_path))
    if problems:
        raise InputError(problems)
    order = list(description.joints)
    return Robot(folder, resolve_description(folder, document, v1_as_v2(description), order))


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
