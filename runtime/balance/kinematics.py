"""What the stabilizer needs from the measured joint angles each control period.

Everything is in the torso (base link) frame B: the whole-body CoM and its velocity (the torso held
still), each sole's pose and the velocity of its origin, and the 6×6 geometric Jacobian of each sole
over its own leg's joints (linear rows first), with which a change of a sole's position relative to
the torso becomes a change of that leg's joint angles. The stabilizer turns these into the CoM
relative to each sole, in a frame that is level (the IMU's tilt) and turned to the sole's heading.

Compiled (`measure`): the floating-base pinocchio model's kinematic tree (`controllers.kinematic_tree`)
walked from the torso outward each period. Checked against pinocchio in
`tests/runtime/test_balance_kinematics.py`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from controllers.compiled import Layout, compiled
from controllers.kinematic_tree import (
    AXIS,
    LEVER,
    MASS,
    OMEGA,
    POSE,
    VELOCITY,
    forward_kinematics,
    frame_poses,
    point_velocity,
    pose_row,
    tree_of,
)
from runtime.robot.model import Robot
from runtime.robot.side import SIDES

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
    tree = tree_of(model, {model.getJointId(name): i for i, name in enumerate(robot.joint_names)})
    block = np.zeros(KINEMATICS.size)
    for j, side in enumerate(SIDES):
        frame = model.frames[model.getFrameId(robot.sole_frame(side))]
        block[SOLE_PARENT + j] = frame.parentJoint
        block[SOLE_PLACEMENT + 12 * j : SOLE_PLACEMENT + 12 * (j + 1)] = pose_row(frame.placement)
        block[LEG_JOINT + 6 * j : LEG_JOINT + 6 * (j + 1)] = [
            model.getJointId(n) for n in robot.leg_joints(side)
        ]
    block[TOTAL_MASS] = tree[:, MASS].sum()
    return tree, block


@compiled
def sole_poses(tree: np.ndarray, block: np.ndarray) -> None:
    """Each sole's pose in B from the tree's POSE into the block's SOLE_POSE."""
    frame_poses(tree, block, SOLE_PARENT, SOLE_PLACEMENT, SOLE_POSE, 2)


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
        point_velocity(tree, int(block[SOLE_PARENT + j]), px, py, pz, flat, 0, SOLE_VELOCITY + 3 * j)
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
