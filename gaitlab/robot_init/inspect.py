"""What `gaitlab robot init` reads from a URDF: legs and roles, soles, IMU, cameras, upper body,
frames, a standing posture and default gains, plus what it could not decide (`questions`).

Names are the URDF's own; only the IMU and the cameras are found by name (links whose name holds
`imu`, or `cam`), since nothing else tells them from other frames.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gaitlab.robot_init.legs import LegChain, axis_kind, end_links, find_legs
from runtime.errors import InputError
from runtime.robot.default_gains import (
    STIFFNESS_OVER_GRAVITY,
    GainDesign,
    design_gains,
    gravity_stiffness_Nm_per_rad,
    joint_inertia_kgm2,
)
from runtime.robot.description_v2 import Gains
from runtime.robot.foot_geometry import SoleGeometry, sole_from_collision
from runtime.robot.frames import add_pose_frame, imu_mounting_rotation
from runtime.robot.side import Side
from runtime.robot.urdf_tree import UrdfTree

KNEE_BEND_DEG = 30.0
"""Default standing knee bend; hip and ankle pitch take half of it each, so the soles stay flat."""


@dataclass(frozen=True)
class Sensor:
    """An IMU or camera frame: its link, its axes in the root frame at q = 0 (rpy [deg]), a convention."""

    link: str
    rpy_in_base_deg: tuple[float, float, float]
    convention: str  # "body", "optical" or "turned"


@dataclass
class Inspection:
    tree: UrdfTree
    legs: dict[Side, LegChain]
    soles: dict[Side, SoleGeometry | None]
    arms: dict[Side, list[str]]
    head: dict[str, str]
    other_joints: list[str]
    frames: list[str]
    imu: Sensor | None
    cameras: list[Sensor]
    standing_posture_deg: dict[str, float]
    gains: dict[str, GainDesign]
    sole_links: dict[Side, str | None]  # a URDF frame already at the derived sole, if any
    questions: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _rpy_deg(rotation: np.ndarray) -> tuple[float, float, float]:
    import pinocchio as pin

    r, p, y = np.degrees(pin.rpy.matrixToRpy(rotation))
    return (round(float(r), 3) + 0.0, round(float(p), 3) + 0.0, round(float(y), 3) + 0.0)


def _sole_link(tree: UrdfTree, sole: SoleGeometry | None) -> str | None:
    """A frame link fixed to the foot at the derived sole pose (within 1 mm and 0.1°), as URDFs with sole links have."""
    if sole is None:
        return None
    foot_to_root = tree.transform_link_to_root(sole.foot_link)
    for link in tree.rigid_links(sole.foot_link)[1:]:
        if not tree.links[link].is_frame:
            continue
        pose = np.linalg.inv(foot_to_root) @ tree.transform_link_to_root(link)
        close = np.linalg.norm(pose[:3, 3] - sole.transform_sole_to_foot[:3, 3]) < 1e-3
        if close and np.allclose(pose[:3, :3], sole.transform_sole_to_foot[:3, :3], atol=2e-3):
            return link
    return None


def _convention(rotation: np.ndarray) -> str:
    if np.allclose(rotation, np.eye(3), atol=0.05):
        return "body"
    optical = np.array(
        [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]
    )  # columns: x right, y down, z fwd
    return "optical" if np.allclose(rotation, optical, atol=0.05) else "turned"


def _sensors(tree: UrdfTree, pattern: str) -> list[Sensor]:
    out = []
    for name in tree.links:
        if re.search(pattern, name, re.IGNORECASE) and tree.links[name].is_frame:
            rotation = tree.transform_link_to_root(name)[:3, :3]
            out.append(Sensor(name, _rpy_deg(rotation), _convention(rotation)))
    return out


def _upper_body(
    tree: UrdfTree, legs: dict[Side, LegChain]
) -> tuple[dict[Side, list[str]], dict[str, str], list[str]]:
    """Arms (by side), head roles and the other moving joints, from the limbs that end in hands or a head."""
    leg_joints = {j for leg in legs.values() for j in leg.joints}
    feet = {leg.foot_link for leg in legs.values()}
    chains = {
        end: [j for j in tree.path_from_root(end) if tree.joints[j].moving and j not in leg_joints]
        for end in end_links(tree)
        if end not in feet
    }
    count: dict[str, int] = {}
    for chain in chains.values():
        for joint in chain:
            count[joint] = count.get(joint, 0) + 1
    arms: dict[Side, list[str]] = {Side.LEFT: [], Side.RIGHT: []}
    head: dict[str, str] = {}
    other = [j for j in tree.moving_joints() if j not in leg_joints and count.get(j, 0) != 1]
    for end, chain in chains.items():
        own = [j for j in chain if count[j] == 1]
        y = tree.transform_link_to_root(end)[1, 3]
        if abs(y) < 0.03:  # on the mid-plane: the head
            for joint in own:
                kind = axis_kind(tree.axis_in_root(joint))[0]
                role = {"yaw": "yaw", "pitch": "pitch"}.get(kind or "")
                if role and role not in head:
                    head[role] = joint
                else:
                    other.append(joint)
        else:
            arms[Side.LEFT if y > 0 else Side.RIGHT] += own
    return arms, head, [j for j in tree.moving_joints() if j in other]


def standing_posture_deg(
    tree: UrdfTree, legs: dict[Side, LegChain], knee_bend_deg: float
) -> tuple[dict[str, float], list[str]]:
    """Knee bent by `knee_bend_deg`, hip and ankle pitch by half of it the other way: soles flat, torso upright.

    Bends are about the root's +y (the shin swings back); each joint angle is that bend divided by the
    sign of its axis along y. Returns the posture and the joints it would put outside their limits.
    """
    posture: dict[str, float] = {}
    outside = []
    for leg in legs.values():
        if leg.roles is None:
            continue
        for role, bend in (("hip_pitch", -0.5), ("knee", 1.0), ("ankle_pitch", -0.5)):
            joint = leg.roles[role]
            sign = math.copysign(1.0, tree.axis_in_root(joint)[1])
            angle = bend * knee_bend_deg / sign
            posture[joint] = angle
            limits = tree.joints[joint]
            if not (limits.lower <= math.radians(angle) <= limits.upper):
                outside.append(
                    f"{joint} at {angle:+.1f} deg is outside its limits [{math.degrees(limits.lower):.1f}, {math.degrees(limits.upper):.1f}] deg"
                )
    return posture, outside


def default_gains(
    tree: UrdfTree,
    legs: dict[Side, LegChain],
    soles: dict[Side, SoleGeometry | None],
    joints: Sequence[str],
    posture_deg: dict[str, float],
    armature_kgm2: dict[str, float],
    parameters: Gains,
) -> dict[str, GainDesign]:
    """The default-gain rule (runtime.robot.default_gains) at the standing posture."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(tree.path))
    q = pin.neutral(model)
    for name, angle in posture_deg.items():
        q[model.joints[model.getJointId(name)].idx_q] = math.radians(angle)
    stance: dict[str, str | None] = {}
    for side, leg in legs.items():
        sole = soles[side]
        frame = f"{side}_sole_for_gains"
        if sole is not None:
            add_pose_frame(model, frame, leg.foot_link, sole.transform_sole_to_foot)
        stance.update({j: frame if sole is not None else None for j in leg.joints})
    ids = [model.getJointId(name) for name in joints]
    inertia = joint_inertia_kgm2(model, q, [model.joints[i].idx_v for i in ids])
    inertia += np.array([armature_kgm2.get(name, 0.0) for name in joints])
    stiffness = [
        gravity_stiffness_Nm_per_rad(model, q, model.joints[i].idx_q, stance.get(name))
        for name, i in zip(joints, ids, strict=True)
    ]
    p = parameters
    designs = design_gains(
        inertia,
        stiffness,
        p.control_period_s,
        p.bandwidth_rad_s,
        p.damping_ratio,
        p.stiffness_over_gravity,
        p.inertia_margin,
    )
    return dict(zip(joints, designs, strict=True))


def inspect_urdf(
    tree: UrdfTree, folders: Sequence[Path] = (), knee_bend_deg: float = KNEE_BEND_DEG
) -> Inspection:
    """Everything robot init proposes. Raises `InputError` for a URDF it cannot use at all."""
    legs = find_legs(tree)
    questions, notes = [], []
    soles: dict[Side, SoleGeometry | None] = {}
    for side, leg in legs.items():
        notes.append(
            f"{side} leg: {', '.join(leg.joints)} from {leg.start_link} to {leg.foot_link}; hip order {leg.hip_order}"
        )
        if leg.undecided:
            questions.append(f"legs.{side}: the {leg.undecided}; fill in the six roles")
        try:
            soles[side] = sole_from_collision(tree, leg.foot_link, folders)
        except InputError as error:
            if "not found" in str(error) or "cannot be read" in str(error):
                raise
            soles[side] = None
            questions.append(f"feet.{side}: {error.problems[0].message}")
    arms, head, other = _upper_body(tree, legs)
    imus = [s for s in _sensors(tree, "imu") if tree.body_of(s.link) == tree.body_of(tree.root_link)]
    imu = imus[0] if imus else None
    if imu is None:
        questions.append(
            "imu.frame: no frame named like an IMU ('imu') fixed to the root link; fill in the IMU's link"
        )
    elif len(imus) > 1:
        notes.append(f"IMU frames fixed to the root: {', '.join(s.link for s in imus)}; proposed {imu.link}")
    if imu is not None:
        imu_mounting_rotation(tree, imu.link)  # rigid to the root: checked above
    cameras = _sensors(tree, "cam")
    if not cameras:
        notes.append(
            "no camera frame found (massless links named like 'cam'); add cameras: if the robot has one"
        )
    posture, outside = standing_posture_deg(tree, legs, knee_bend_deg)
    questions += [f"standing_posture_deg: {text}; fill in a standing posture" for text in outside]
    joints = (
        [j for leg in legs.values() for j in (leg.roles or {}).values()] + arms[Side.LEFT] + arms[Side.RIGHT]
    )
    joints += [head[k] for k in ("yaw", "pitch") if k in head] + other
    gains = default_gains(tree, legs, soles, joints, posture, {}, Gains())
    for name, design in gains.items():
        if design.capped:
            questions.append(
                f"gains: {name} needs kp ≥ {STIFFNESS_OVER_GRAVITY * design.gravity_stiffness_Nm_per_rad:.3g} N·m/rad to carry its load but "
                f"moves only {design.inertia_kgm2:.3g} kg·m² (no armature known): fill in drives.{name}.armature_kgm2 "
                "(or default_drive) from the actuator's data"
            )
    frames = [name for name, link in tree.links.items() if link.is_frame]
    sole_links = {side: _sole_link(tree, sole) for side, sole in soles.items()}
    return Inspection(
        tree,
        legs,
        soles,
        arms,
        head,
        other,
        frames,
        imu,
        cameras,
        posture,
        gains,
        sole_links,
        questions,
        notes,
    )
