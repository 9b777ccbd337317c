"""A robot.yaml version 2 checked against its URDF and turned into the per-joint tables a `Robot` holds.

`resolve_v2(folder)` reads `folder/robot.yaml` (version 2) and its URDF and returns a `ResolvedRobot`:
joint order, limits with their source (motor data or the URDF), armature, damping, friction, PD
gains (overrides or the default rule of `runtime.robot.default_gains`), encoder resolutions, the
standing posture, the soles (a URDF link or an added frame), contact corners, the IMU's mounting
rotation, and the warnings for every default taken. Every fault is an `InputError` naming the
robot.yaml field or the URDF line. It builds no pinocchio or MuJoCo model of its own beyond the
one the default gains need.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from runtime.config import YamlDocument, load_yaml, validate
from runtime.errors import InputError, Problem, did_you_mean
from runtime.robot.default_gains import (
    GainDesign,
    design_gains,
    gravity_stiffness_Nm_per_rad,
    joint_inertia_kgm2,
)
from runtime.robot.description import (
    LIMIT_AGREEMENT,
    Joint,
    Motor,
    armature_kgm2,
    continuous_torque_Nm,
    torque_limit_Nm,
    velocity_limit_rad_s,
)
from runtime.robot.description_v2 import LEG_ROLES, Drive, FootV2, RobotDescriptionV2, SoleFrame
from runtime.robot.foot_geometry import sole_from_collision
from runtime.robot.frames import add_pose_frame, imu_mounting_rotation
from runtime.robot.meshes import search_folders
from runtime.robot.side import SIDES, Side
from runtime.robot.urdf_tree import UrdfTree, read_urdf_tree, rotation_from_rpy, transform


@dataclass(frozen=True)
class Sole:
    """A sole frame: its name, the URDF link it is fixed to and its pose there (4×4)."""

    name: str
    link: str
    transform_sole_to_link: np.ndarray
    is_urdf_link: bool


@dataclass(frozen=True)
class ResolvedRobot:
    """What a v2 robot folder says, per joint in `joint_names` order. SI units."""

    description: RobotDescriptionV2
    tree: UrdfTree
    joint_names: tuple[str, ...]
    leg_joint_names: tuple[str, ...]
    lower_rad: np.ndarray
    upper_rad: np.ndarray
    velocity_rad_s: np.ndarray
    torque_Nm: np.ndarray
    continuous_torque_Nm: np.ndarray
    limit_source: tuple[str, ...]  # "motor" or "urdf"
    armature_kgm2: np.ndarray
    damping_Nms_per_rad: np.ndarray
    friction_Nm: np.ndarray
    kp_Nm_per_rad: np.ndarray
    kd_Nms_per_rad: np.ndarray
    gain_designs: dict[str, GainDesign]  # joints whose gains come from the default rule
    joint_resolution_rad: float | None
    motor_resolution_rad: np.ndarray | None
    q_standing_rad: np.ndarray
    soles: dict[Side, Sole]
    contact_corners_in_sole_m: dict[Side, np.ndarray]
    rotation_imu_to_base: np.ndarray
    warnings: tuple[Problem, ...]


class _Check:
    def __init__(self, document: YamlDocument, tree: UrdfTree):
        self.document, self.tree = document, tree
        self.problems: list[Problem] = []
        self.warnings: list[Problem] = []

    def fault(self, path: tuple[str | int, ...], message: str) -> None:
        problem = self.document.problem(path, message)
        if problem not in self.problems:  # a default drive's fault is found once per joint using it
            self.problems.append(problem)

    def link(self, path: tuple[str | int, ...], name: str) -> bool:
        if name in self.tree.links:
            return True
        self.fault(
            path, f"'{name}' is not a link of {self.tree.path.name}{did_you_mean(name, self.tree.links)}"
        )
        return False

    def joint(self, path: tuple[str | int, ...], name: str) -> bool:
        joint = self.tree.joints.get(name)
        if joint is None:
            self.fault(
                path, f"no joint '{name}' in {self.tree.path.name}{did_you_mean(name, self.tree.joints)}"
            )
        elif joint.type != "revolute":
            self.fault(path, f"expected a revolute joint, found '{joint.type}'")
        return joint is not None and joint.type == "revolute"


def _check_structure(c: _Check, d: RobotDescriptionV2) -> None:
    tree = c.tree
    if d.base_link != tree.root_link:
        c.fault(("base_link",), f"expected the URDF root link '{tree.root_link}', found '{d.base_link}'")
    listed: dict[str, tuple[str | int, ...]] = {}

    def enlist(path: tuple[str | int, ...], name: str) -> None:
        if name in listed:
            c.fault(path, f"joint '{name}' is also listed at {'.'.join(str(p) for p in listed[name])}")
        listed[name] = path
        c.joint(path, name)

    for side in SIDES:
        leg = d.legs[side]
        for role in LEG_ROLES:
            enlist(("legs", side, role), getattr(leg, role))
        foot = d.feet[side]
        if c.link(("feet", side, "link"), foot.link) and all(j in tree.joints for j in leg.joints()):
            chain = set(tree.path_from_root(foot.link))
            for role in LEG_ROLES:
                if getattr(leg, role) not in chain:
                    c.fault(
                        ("legs", side, role),
                        f"joint '{getattr(leg, role)}' is not between {d.base_link} and {foot.link}",
                    )
            ankle_child = tree.joints[leg.ankle_roll].child
            if tree.body_of(foot.link) != tree.body_of(ankle_child):
                c.fault(
                    ("feet", side, "link"),
                    f"expected the link moved by {leg.ankle_roll} ('{ankle_child}'), found '{foot.link}'",
                )
    for side in SIDES:
        for index, name in enumerate(getattr(d.arms, side)):
            enlist(("arms", side, index), name)
    for role in ("yaw", "pitch"):
        if getattr(d.head, role) is not None:
            enlist(("head", role), getattr(d.head, role))
    for index, name in enumerate(d.other_joints):
        enlist(("other_joints", index), name)
    leg_joints = set(d.legs.left.joints()) | set(d.legs.right.joints())
    for index, name in enumerate(d.locked_joints):
        if name not in listed or name in leg_joints:
            c.fault(("locked_joints", index), f"'{name}' is not an arm, head or other joint of this robot")
    for name in tree.moving_joints():
        if name not in listed:
            joint = tree.joints[name]
            c.problems.append(
                Problem(
                    tree.path,
                    joint.line,
                    joint.column,
                    f"joint[{name}]",
                    "moving joint not listed in robot.yaml (legs, arms, head or other_joints)",
                )
            )
    if c.link(("imu", "frame"), d.imu.frame) and tree.body_of(d.imu.frame) != tree.body_of(tree.root_link):
        c.fault(("imu", "frame"), f"the IMU frame must be fixed to the base link '{tree.root_link}'")
    for index, camera in enumerate(d.cameras):
        c.link(("cameras", index, "frame"), camera.frame)
    for name in d.standing_posture_deg:
        if name not in listed:
            c.fault(("standing_posture_deg", name), f"not a joint of this robot{did_you_mean(name, listed)}")
    for name in [*d.drives, *d.gains.overrides]:
        if name not in listed:
            key = "drives" if name in d.drives else "gains"
            c.fault(
                (key, name) if key == "drives" else ("gains", "overrides", name),
                f"not a joint of this robot{did_you_mean(name, listed)}",
            )


@dataclass(frozen=True)
class _Drives:
    """Per-joint drive figures (robot joint order); `gear_ratio` 1 for joints without a motor."""

    velocity: np.ndarray
    torque: np.ndarray
    continuous: np.ndarray
    source: tuple[str, ...]
    armature: np.ndarray
    damping: np.ndarray
    friction: np.ndarray
    gear_ratio: np.ndarray


def _drive_tables(c: _Check, d: RobotDescriptionV2, names: list[str]) -> _Drives:
    tree = c.tree
    out: dict[str, list[float]] = {
        k: [] for k in ("velocity", "torque", "continuous", "armature", "damping", "friction", "gear_ratio")
    }
    source: list[str] = []
    defaulted: dict[str, list[str]] = {"armature": [], "damping": [], "friction": []}
    for name in names:
        drive = d.drives.get(name, d.default_drive)
        path: tuple[str | int, ...] = ("drives", name) if name in d.drives else ("default_drive",)
        urdf_joint = tree.joints[name]
        motor: Motor | None = None
        if drive.motor is not None:
            motor = d.motors.get(drive.motor)
            if motor is None:
                c.fault(
                    (*path, "motor"), f"unknown motor '{drive.motor}'{did_you_mean(drive.motor, d.motors)}"
                )
            elif drive.gear_ratio is None or drive.gear_efficiency is None:
                c.fault(path, "a drive with a motor needs gear_ratio and gear_efficiency")
                motor = None
            elif drive.armature_kgm2 is not None:
                c.fault(
                    (*path, "armature_kgm2"), "give either a motor (armature J·N²) or armature_kgm2, not both"
                )
        if motor is not None:
            joint = _v1_joint(drive)
            out["velocity"].append(velocity_limit_rad_s(joint, motor))
            out["torque"].append(torque_limit_Nm(joint, motor))
            out["continuous"].append(continuous_torque_Nm(joint, motor))
            out["armature"].append(armature_kgm2(joint, motor))
            out["gear_ratio"].append(joint.gear_ratio)
            source.append("motor")
            for label, written, derived in (
                ("effort", urdf_joint.effort, out["torque"][-1]),
                ("velocity", urdf_joint.velocity, out["velocity"][-1]),
            ):
                if abs(written - derived) > LIMIT_AGREEMENT * derived:
                    c.problems.append(
                        Problem(
                            tree.path,
                            urdf_joint.line,
                            urdf_joint.column,
                            f"joint[{name}].limit.{label}",
                            f"expected {derived:.4g} (derived from robot.yaml motor and gear), found {written:.4g}",
                        )
                    )
        else:
            out["velocity"].append(urdf_joint.velocity)
            out["torque"].append(urdf_joint.effort)
            out["continuous"].append(urdf_joint.effort)
            out["gear_ratio"].append(1.0)
            source.append("urdf")
            out["armature"].append(
                _value(drive.armature_kgm2, d.default_drive.armature_kgm2, None, name, defaulted["armature"])
            )
        out["damping"].append(
            _value(
                drive.damping_Nms_per_rad,
                d.default_drive.damping_Nms_per_rad,
                urdf_joint.damping,
                name,
                defaulted["damping"],
            )
        )
        out["friction"].append(
            _value(
                drive.friction_Nm,
                d.default_drive.friction_Nm,
                urdf_joint.friction,
                name,
                defaulted["friction"],
            )
        )
    for what, joints in defaulted.items():
        if joints:
            c.warnings.append(
                c.document.problem(
                    ("default_drive",), f"{what} 0 (not given, not in the URDF) for {', '.join(joints)}"
                )
            )
    return _Drives(source=tuple(source), **{k: np.array(v, dtype=float) for k, v in out.items()})


def _v1_joint(drive: Drive) -> Joint:
    """The version-1 joint record the motor formulas of `runtime.robot.description` take."""
    return Joint(
        motor=drive.motor or "",
        gear_ratio=float(drive.gear_ratio or 1.0),
        gear_efficiency=float(drive.gear_efficiency or 1.0),
        damping_Nms_per_rad=0.0,
        friction_Nm=0.0,
        kp_Nm_per_rad=0.0,
        kd_Nms_per_rad=0.0,
    )


def _value(
    own: float | None, default: float | None, urdf: float | None, name: str, defaulted: list[str]
) -> float:
    for value in (own, default, urdf):
        if value is not None:
            return float(value)
    defaulted.append(name)
    return 0.0


def _sole(c: _Check, side: Side, foot: FootV2) -> Sole | None:
    if isinstance(foot.sole, SoleFrame):
        if not c.link(("feet", side, "sole", "frame"), foot.sole.frame):
            return None
        link = (
            c.tree.joints[c.tree.parent_joint[foot.sole.frame]].parent
            if foot.sole.frame in c.tree.parent_joint
            else foot.sole.frame
        )
        pose = np.linalg.inv(c.tree.transform_link_to_root(link)) @ c.tree.transform_link_to_root(
            foot.sole.frame
        )
        return Sole(foot.sole.frame, link, pose, True)
    if not c.link(("feet", side, "sole", "link"), foot.sole.link):
        return None
    name = foot.sole.name or f"{side}_sole"
    if name in c.tree.links:
        c.fault(
            ("feet", side, "sole", "name"),
            f"'{name}' is already a link of the URDF: name the added frame otherwise",
        )
    pose = transform(
        rotation_from_rpy(np.radians(foot.sole.rpy_deg)), np.asarray(foot.sole.xyz_m, dtype=float)
    )
    return Sole(name, foot.sole.link, pose, False)


def _corners(c: _Check, side: Side, foot: FootV2, sole: Sole, folders: list[Path]) -> np.ndarray:
    if foot.contact_corners_in_sole_m != "from_collision":
        corners = np.array(foot.contact_corners_in_sole_m, dtype=float)
    else:
        derived = sole_from_collision(c.tree, foot.link, folders)
        sole_to_foot = (
            np.linalg.inv(c.tree.transform_link_to_root(foot.link))
            @ c.tree.transform_link_to_root(sole.link)
            @ sole.transform_sole_to_link
        )
        points = np.column_stack([derived.contact_corners_in_sole_m, np.zeros(4), np.ones(4)])
        in_sole = (np.linalg.inv(sole_to_foot) @ derived.transform_sole_to_foot @ points.T).T[:, :3]
        if np.max(np.abs(in_sole[:, 2])) > 1e-3:
            c.fault(
                ("feet", side, "contact_corners_in_sole_m"),
                "the collision geometry's footprint does not lie on the sole plane (z = 0 of the sole frame)",
            )
        corners = in_sole[:, :2]
    xs, ys = np.unique(np.round(corners[:, 0], 12)), np.unique(np.round(corners[:, 1], 12))
    if len(xs) != 2 or len(ys) != 2:
        c.fault(
            ("feet", side, "contact_corners_in_sole_m"),
            "expected the 4 corners of a rectangle aligned with the sole axes",
        )
    return corners


def resolve_v2(folder: Path) -> ResolvedRobot:
    """Check `folder/robot.yaml` (version 2) against its URDF and derive the per-joint tables."""
    document = load_yaml(folder / "robot.yaml")
    return resolve_description(folder, document, validate(RobotDescriptionV2, document))


def resolve_description(
    folder: Path, document: YamlDocument, d: RobotDescriptionV2, joint_order: list[str] | None = None
) -> ResolvedRobot:
    """Resolve a validated description read from `document` (faults are located there).

    `joint_order` replaces the version-2 order (`RobotDescriptionV2.joint_order`): a version-1 file
    keeps the order of its `joints:`."""
    urdf_path = folder / d.urdf
    if not urdf_path.is_file():
        raise InputError([document.problem(("urdf",), f"no such file: {urdf_path}")])
    tree = read_urdf_tree(urdf_path)
    c = _Check(document, tree)
    _check_structure(c, d)
    if c.problems:
        raise InputError(c.problems)
    names = d.joint_order() if joint_order is None else joint_order
    tables = _drive_tables(c, d, names)
    folders = search_folders([folder / p for p in d.mesh_search_path])
    found = {side: _sole(c, side, d.feet[side]) for side in SIDES}
    soles = {side: sole for side, sole in found.items() if sole is not None}
    if c.problems:
        raise InputError(c.problems)
    corners = {side: _corners(c, side, d.feet[side], soles[side], folders) for side in SIDES}
    q_standing = np.radians([d.standing_posture_deg.get(name, 0.0) for name in names])
    kp, kd, designs = _gains(d, tree, names, soles, tables.armature)
    if c.problems:
        raise InputError(c.problems)
    encoders = d.encoders
    return ResolvedRobot(
        d, tree, tuple(names), tuple(d.legs.left.joints() + d.legs.right.joints()),
        np.array([tree.joints[n].lower for n in names]), np.array([tree.joints[n].upper for n in names]),
        tables.velocity, tables.torque, tables.continuous, tables.source,
        tables.armature, tables.damping, tables.friction, kp, kd, designs,
        None if encoders is None else 2 * np.pi / encoders.joint_counts_per_rev,
        None if encoders is None else 2 * np.pi / (encoders.motor_counts_per_rev * tables.gear_ratio),
        q_standing, soles, corners, imu_mounting_rotation(tree, d.imu.frame), tuple(c.warnings),
    )  # fmt: skip


def _gains(
    d: RobotDescriptionV2, tree: UrdfTree, names: list[str], soles: dict[Side, Sole], armature: np.ndarray
) -> tuple[np.ndarray, np.ndarray, dict[str, GainDesign]]:
    """Overrides where given, the default rule (runtime.robot.default_gains) for the other joints."""
    import pinocchio as pin

    free = [i for i, name in enumerate(names) if name not in d.gains.overrides]
    kp = np.array([d.gains.overrides[n].kp_Nm_per_rad if n in d.gains.overrides else math.nan for n in names])
    kd = np.array(
        [d.gains.overrides[n].kd_Nms_per_rad if n in d.gains.overrides else math.nan for n in names]
    )
    if not free:
        return kp, kd, {}
    model = pin.buildModelFromUrdf(str(tree.path))
    stance: dict[str, str] = {}
    for side in SIDES:
        sole = soles[side]
        if not sole.is_urdf_link:
            add_pose_frame(model, sole.name, sole.link, sole.transform_sole_to_link)
        stance.update({joint: sole.name for joint in d.legs[side].joints()})
    q = pin.neutral(model)
    for name, angle_deg in d.standing_posture_deg.items():  # actuated and locked joints alike
        q[model.joints[model.getJointId(name)].idx_q] = math.radians(angle_deg)
    ids = [model.getJointId(names[i]) for i in free]
    inertia = joint_inertia_kgm2(model, q, [model.joints[j].idx_v for j in ids]) + armature[free]
    stiffness = [
        gravity_stiffness_Nm_per_rad(model, q, model.joints[j].idx_q, stance.get(names[i]))
        for i, j in zip(free, ids, strict=True)
    ]
    g = d.gains
    designs = design_gains(
        inertia,
        stiffness,
        g.control_period_s,
        g.bandwidth_rad_s,
        g.damping_ratio,
        g.stiffness_over_gravity,
        g.inertia_margin,
    )
    for i, design in zip(free, designs, strict=True):
        kp[i], kd[i] = design.kp_Nm_per_rad, design.kd_Nms_per_rad
    return kp, kd, {names[i]: design for i, design in zip(free, designs, strict=True)}
