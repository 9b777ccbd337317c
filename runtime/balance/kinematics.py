"""What the stabilizer needs from the measured joint angles each control period.

Everything is in the torso (base link) frame B: the whole-body CoM and its velocity (the torso held
still), each sole's pose and the velocity of its origin, and the 6×6 geometric Jacobian of each sole
over its own leg's joints (linear rows first), with which a change of a sole's position relative to
the torso becomes a change of that leg's joint angles. The stabilizer turns these into the CoM
relative to each sole, in a frame that is level (the IMU's tilt) and turned to the sole's heading.

The kinematics are compiled (`forward_kinematics`, `measure`): the pinocchio model's joint
placements, axes and inertias are copied once into a `tree` array (one row per joint), and each
period walks it from the torso outward. Checked against pinocchio in `tests/runtime/test_balance_kinematics.py`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from controllers.compiled import Layout, compiled
from runtime.robot.model import Robot
from runtime.robot.side import SIDES

_TREE = Layout()
PARENT = _TREE.add()
AXIS = _TREE.add()
"""0, 1, 2: revolute about the joint frame's x, y, z; −1: fixed (the universe, the torso's free joint)."""
Q_INDEX = _TREE.add()
"""The joint's index in the robot's joint order (−1: none)."""
MASS = _TREE.add()
LEVER = _TREE.add(3)
"""The body's CoM in the joint frame [m]."""
PLACEMENT = _TREE.add(3, 4)
"""[R | p] of the joint frame in its parent's, row-major."""
POSE = _TREE.add(3, 4)
"""[R | p] of the joint frame in B this period."""
OMEGA = _TREE.add(3)
"""Angular velocity of the body in B [rad/s]."""
VELOCITY = _TREE.add(3)
"""Velocity of the joint frame's origin in B [m/s]."""
LOCAL = _TREE.add(3, 4)
"""Scratch: [R | p] of the joint frame in its parent's at this period's angle."""
TREE_COLUMNS = _TREE.size

KINEMATICS = Layout()
"""A block of the balance loop's buffer: the model's soles and legs, and this period's outputs."""
COM = KINEMATICS.add(3)
"""Whole-body CoM in B [m]."""
VCOM = KINEMATICS.add(3)
"""Its velocity, the torso at rest [m/s]."""
SOLE_POSE = KINEMATICS.add(2, 3, 4)
"""[R | p] of each sole in B."""
SOLE_VELOCITY = KINEMATICS.add(2, 3)
"""Velocity of each sole's origin in B [m/s]."""
JACOBIAN = KINEMATICS.add(2, 6, 6)
"""Each sole's (linear; angular) velocity in B over its leg's joints, hip yaw to ankle roll."""
SOLE_PARENT = KINEMATICS.add(2)
SOLE_PLACEMENT = KINEMATICS.add(2, 3, 4)
"""[R | p] of each sole in its parent joint's frame."""
LEG_JOINT = KINEMATICS.add(2, 6)
"""Joint (tree row) of each leg joint, hip yaw to ankle roll."""
TOTAL_MASS = KINEMATICS.add()


def kinematic_tree(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """(tree (njoints, TREE_COLUMNS), kinematics block (KINEMATICS.size,)) of `robot`'s floating-base
    pinocchio model, its free joint at rest at the origin."""
    model = robot.pinocchio_floating_base
    tree = np.zeros((model.njoints, TREE_COLUMNS))
    robot_index = {model.getJointId(name): i for i, name in enumerate(robot.joint_names)}
    for i in range(model.njoints):
        row = tree[i]
        name = model.joints[i].shortname()
        row[PARENT] = model.parents[i] if i else -1
        row[AXIS] = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}.get(name, -1) if i > 1 else -1
        if i > 1 and row[AXIS] < 0:
            raise ValueError(f"joint {model.names[i]}: {name} is not a revolute joint about x, y or z")
        row[Q_INDEX] = robot_index.get(i, -1)
        row[MASS] = model.inertias[i].mass
        row[LEVER : LEVER + 3] = model.inertias[i].lever
        row[PLACEMENT : PLACEMENT + 12] = _pose_row(model.jointPlacements[i])
    block = np.zeros(KINEMATICS.size)
    for j, side in enumerate(SIDES):
        frame = model.frames[model.getFrameId(robot.sole_frame(side))]
        block[SOLE_PARENT + j] = frame.parentJoint
        block[SOLE_PLACEMENT + 12 * j : SOLE_PLACEMENT + 12 * (j + 1)] = _pose_row(frame.placement)
        block[LEG_JOINT + 6 * j : LEG_JOINT + 6 * (j + 1)] = [
            model.getJointId(n) for n in robot.leg_joints(side)
        ]
    block[TOTAL_MASS] = tree[:, MASS].sum()
    return tree, block


def _pose_row(placement: pin.SE3) -> np.ndarray:
    return np.column_stack([placement.rotation, placement.translation]).ravel()


@compiled
def _compose(
    a: np.ndarray, i: int, pa: int, b: np.ndarray, k: int, pb: int, out: np.ndarray, m: int, po: int
) -> None:
    """out[m, po:] = a[i, pa:] · b[k, pb:] for (3, 4) [R | p] poses stored row-major in rows of 2-D arrays."""
    for r in range(3):
        a0, a1, a2 = a[i, pa + 4 * r], a[i, pa + 4 * r + 1], a[i, pa + 4 * r + 2]
        for c in range(4):
            value = a0 * b[k, pb + c] + a1 * b[k, pb + 4 + c] + a2 * b[k, pb + 8 + c]
            out[m, po + 4 * r + c] = value + a[i, pa + 4 * r + 3] if c == 3 else value


@compiled
def _point_velocity(
    tree: np.ndarray, parent: int, px: float, py: float, pz: float, out: np.ndarray, m: int, o: int
) -> None:
    """out[m, o:o+3] = v_parent + ω_parent × (p − p_parent): the velocity of point p on `parent`'s body."""
    dx, dy, dz = px - tree[parent, POSE + 3], py - tree[parent, POSE + 7], pz - tree[parent, POSE + 11]
    wx, wy, wz = tree[parent, OMEGA], tree[parent, OMEGA + 1], tree[parent, OMEGA + 2]
    out[m, o] = tree[parent, VELOCITY] + wy * dz - wz * dy
    out[m, o + 1] = tree[parent, VELOCITY + 1] + wz * dx - wx * dz
    out[m, o + 2] = tree[parent, VELOCITY + 2] + wx * dy - wy * dx


@compiled
def forward_kinematics(tree: np.ndarray, q_rad: np.ndarray, qd_rad_s: np.ndarray, rates: bool) -> None:
    """Every joint frame's pose in B at joint angles `q_rad` (robot order) into the tree's POSE;
    with `rates` also each body's angular velocity and its origin's velocity at `qd_rad_s` [rad/s]."""
    for i in range(tree.shape[0]):
        parent = int(tree[i, PARENT])
        if parent < 0:
            for e in range(12):
                tree[i, POSE + e] = tree[i, PLACEMENT + e]
            for e in range(6):
                tree[i, OMEGA + e] = 0.0
            continue
        axis = int(tree[i, AXIS])
        for e in range(12):
            tree[i, LOCAL + e] = tree[i, PLACEMENT + e]
        rate = 0.0
        if axis >= 0:  # the placement, then the rotation about the joint's own axis
            index = int(tree[i, Q_INDEX])
            rate = qd_rad_s[index]
            c, s = math.cos(q_rad[index]), math.sin(q_rad[index])
            a, b = (axis + 1) % 3, (axis + 2) % 3
            for r in range(3):
                ra, rb = tree[i, PLACEMENT + 4 * r + a], tree[i, PLACEMENT + 4 * r + b]
                tree[i, LOCAL + 4 * r + a] = c * ra + s * rb
                tree[i, LOCAL + 4 * r + b] = -s * ra + c * rb
        _compose(tree, parent, POSE, tree, i, LOCAL, tree, i, POSE)
        if rates:
            _point_velocity(
                tree, parent, tree[i, POSE + 3], tree[i, POSE + 7], tree[i, POSE + 11], tree, i, VELOCITY
            )
            for r in range(3):
                spin = tree[i, POSE + 4 * r + axis] * rate if axis >= 0 else 0.0
                tree[i, OMEGA + r] = tree[parent, OMEGA + r] + spin


@compiled
def sole_poses(tree: np.ndarray, block: np.ndarray) -> None:
    """Each sole's pose in B from the tree's POSE into the block's SOLE_POSE."""
    flat = block.reshape((1, block.size))
    for j in range(2):
        _compose(
            tree,
            int(block[SOLE_PARENT + j]),
            POSE,
            flat,
            0,
            SOLE_PLACEMENT + 12 * j,
            flat,
            0,
            SOLE_POSE + 12 * j,
        )


@compiled
def measure(tree: np.ndarray, block: np.ndarray, q_rad: np.ndarray, qd_rad_s: np.ndarray) -> None:
    """The block's outputs at measured joint angles [rad] and rates [rad/s] (robot order): the CoM and
    its velocity, the soles' poses and velocities, the legs' Jacobians; the torso at rest at B."""
    forward_kinematics(tree, q_rad, qd_rad_s, True)
    sole_poses(tree, block)
    cx = cy = cz = vx = vy = vz = 0.0
    for i in range(tree.shape[0]):
        mass = tree[i, MASS]
        lx, ly, lz = tree[i, LEVER], tree[i, LEVER + 1], tree[i, LEVER + 2]
        rx = tree[i, POSE] * lx + tree[i, POSE + 1] * ly + tree[i, POSE + 2] * lz
        ry = tree[i, POSE + 4] * lx + tree[i, POSE + 5] * ly + tree[i, POSE + 6] * lz
        rz = tree[i, POSE + 8] * lx + tree[i, POSE + 9] * ly + tree[i, POSE + 10] * lz
        wx, wy, wz = tree[i, OMEGA], tree[i, OMEGA + 1], tree[i, OMEGA + 2]
        cx += mass * (tree[i, POSE + 3] + rx)
        cy += mass * (tree[i, POSE + 7] + ry)
        cz += mass * (tree[i, POSE + 11] + rz)
        vx += mass * (tree[i, VELOCITY] + wy * rz - wz * ry)
        vy += mass * (tree[i, VELOCITY + 1] + wz * rx - wx * rz)
        vz += mass * (tree[i, VELOCITY + 2] + wx * ry - wy * rx)
    total = block[TOTAL_MASS]
    block[COM], block[COM + 1], block[COM + 2] = cx / total, cy / total, cz / total
    block[VCOM], block[VCOM + 1], block[VCOM + 2] = vx / total, vy / total, vz / total
    flat = block.reshape((1, block.size))
    for j in range(2):
        sole = SOLE_POSE + 12 * j
        px, py, pz = block[sole + 3], block[sole + 7], block[sole + 11]
        _point_velocity(tree, int(block[SOLE_PARENT + j]), px, py, pz, flat, 0, SOLE_VELOCITY + 3 * j)
        for column in range(6):
            joint = int(block[LEG_JOINT + 6 * j + column])
            axis = int(tree[joint, AXIS])
            ax, ay, az = tree[joint, POSE + axis], tree[joint, POSE + 4 + axis], tree[joint, POSE + 8 + axis]
            dx, dy, dz = px - tree[joint, POSE + 3], py - tree[joint, POSE + 7], pz - tree[joint, POSE + 11]
            at = JACOBIAN + 36 * j + column
            block[at] = ay * dz - az * dy
            block[at + 6] = az * dx - ax * dz
            block[at + 12] = ax * dy - ay * dx
            block[at + 18] = ax
            block[at + 24] = ay
            block[at + 30] = az


@compiled
def planned_sole_poses(tree: np.ndarray, block: np.ndarray, q_rad: np.ndarray) -> None:
    """Only the soles' poses in B at joint angles `q_rad` [rad] into the block's SOLE_POSE: what the
    planned posture is needed for (no CoM, velocities or Jacobians)."""
    forward_kinematics(tree, q_rad, q_rad, False)
    sole_poses(tree, block)


@dataclass
class LegState:
    """One sole relative to the torso (views into the kinematics block)."""

    rotation_sole_to_base: np.ndarray
    """(3, 3)."""
    position_sole_in_base_m: np.ndarray
    velocity_sole_in_base_m_s: np.ndarray
    jacobian_sole_in_base: np.ndarray
    """(6, 6): sole (linear; angular) velocity in B over this leg's joints, hip yaw to ankle roll."""


class MeasuredKinematics:
    """The compiled kinematics of one robot with their own buffers (not thread-safe)."""

    def __init__(self, robot: Robot):
        self.tree, self.block = kinematic_tree(robot)
        block = self.block
        self.position_com_in_base_m = KINEMATICS.view(block, COM, 3)
        self.velocity_com_in_base_m_s = KINEMATICS.view(block, VCOM, 3)
        self.legs = []
        for j in range(2):
            pose = KINEMATICS.view(block, SOLE_POSE + 12 * j, 3, 4)
            self.legs.append(
                LegState(
                    pose[:, :3],
                    pose[:, 3],
                    KINEMATICS.view(block, SOLE_VELOCITY + 3 * j, 3),
                    KINEMATICS.view(block, JACOBIAN + 36 * j, 6, 6),
                )
            )

    def update(self, q_rad: np.ndarray, qd_rad_s: np.ndarray) -> None:
        """Measured joint angles [rad] and rates [rad/s] in robot order; the torso at rest at B."""
        measure(self.tree, self.block, q_rad, qd_rad_s)

    def update_poses(self, q_rad: np.ndarray) -> None:
        """Only the soles' poses at joint angles `q_rad` [rad]."""
        planned_sole_poses(self.tree, self.block, q_rad)
