"""A pinocchio model's kinematic tree as one array, and its compiled forward kinematics.

The joint placements, axes (revolute about x, y or z), parents and body inertias of a model are
copied once into a `tree` array, one row per joint (`TREE` names its columns); `forward_kinematics`
walks it from the root outward each period: every joint frame's pose in the root frame and, when
asked, each body's angular velocity and its origin's velocity, the root at rest. Checked against
pinocchio in `tests/runtime/test_balance_kinematics.py` and `tests/controllers/test_gravity.py`.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from controllers.compiled import Layout, compiled

TREE = Layout()
"""The columns of a tree row."""
PARENT = TREE.add()
AXIS = TREE.add()
"""0, 1, 2: revolute about the joint frame's x, y, z; −1: fixed (the universe, the torso's free joint)."""
Q_INDEX = TREE.add()
"""The joint's index in the robot's joint order (−1: none)."""
MASS = TREE.add()
LEVER = TREE.add(3)
"""The body's CoM in the joint frame [m]."""
PLACEMENT = TREE.add(3, 4)
"""[R | p] of the joint frame in its parent's, row-major."""
POSE = TREE.add(3, 4)
"""[R | p] of the joint frame in B this period."""
OMEGA = TREE.add(3)
"""Angular velocity of the body in B [rad/s]."""
VELOCITY = TREE.add(3)
"""Velocity of the joint frame's origin in B [m/s]."""
LOCAL = TREE.add(3, 4)
"""Scratch: [R | p] of the joint frame in its parent's at this period's angle."""
SUBTREE_MASS = TREE.add()
"""Scratch: the mass of the joint's body and all it carries [kg]."""
SUBTREE_MOMENT = TREE.add(3)
"""Scratch: their first moment Σ m c in the root frame [kg·m]."""
TREE_COLUMNS = TREE.size


def tree_of(model: pin.Model, robot_index: dict[int, int]) -> np.ndarray:
    """(njoints, TREE.size) of `model`; `robot_index` maps a joint id to its index in the robot's
    joint order (the joints it leaves out, and a free joint, stay at their neutral value)."""
    tree = np.zeros((model.njoints, TREE_COLUMNS))
    axes = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}
    for i in range(model.njoints):
        row = tree[i]
        name = model.joints[i].shortname()
        row[PARENT] = model.parents[i] if i else -1
        row[AXIS] = axes.get(name, -1) if i else -1
        if i and row[AXIS] < 0 and name != "JointModelFreeFlyer":
            raise ValueError(f"joint {model.names[i]}: {name} is not a revolute joint about x, y or z")
        row[Q_INDEX] = robot_index.get(i, -1)
        row[MASS] = model.inertias[i].mass
        row[LEVER : LEVER + 3] = model.inertias[i].lever
        row[PLACEMENT : PLACEMENT + 12] = pose_row(model.jointPlacements[i])
    return tree


def pose_row(placement: pin.SE3) -> np.ndarray:
    """[R | p] of `placement`, row-major (12,)."""
    return np.column_stack([placement.rotation, placement.translation]).ravel()


@compiled
def compose(
    a: np.ndarray, i: int, pa: int, b: np.ndarray, k: int, pb: int, out: np.ndarray, m: int, po: int
) -> None:
    """out[m, po:] = a[i, pa:] · b[k, pb:] for (3, 4) [R | p] poses stored row-major in rows of 2-D arrays."""
    for r in range(3):
        a0, a1, a2 = a[i, pa + 4 * r], a[i, pa + 4 * r + 1], a[i, pa + 4 * r + 2]
        for c in range(4):
            value = a0 * b[k, pb + c] + a1 * b[k, pb + 4 + c] + a2 * b[k, pb + 8 + c]
            out[m, po + 4 * r + c] = value + a[i, pa + 4 * r + 3] if c == 3 else value


@compiled
def point_velocity(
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
        compose(tree, parent, POSE, tree, i, LOCAL, tree, i, POSE)
        if rates:
            point_velocity(
                tree, parent, tree[i, POSE + 3], tree[i, POSE + 7], tree[i, POSE + 11], tree, i, VELOCITY
            )
            for r in range(3):
                spin = tree[i, POSE + 4 * r + axis] * rate if axis >= 0 else 0.0
                tree[i, OMEGA + r] = tree[parent, OMEGA + r] + spin


@compiled
def frame_poses(
    tree: np.ndarray, block: np.ndarray, parents: int, placements: int, poses: int, count: int
) -> None:
    """The poses in the root frame of `count` frames fixed to joints into `block` from offset `poses`
    ((3, 4) [R | p] each, row-major), from their parent joints' tree rows at `parents` and their
    placements in those joints' frames at `placements`, and the tree's POSE."""
    flat = block.reshape((1, block.size))
    for j in range(count):
        parent = int(block[parents + j])
        compose(tree, parent, POSE, flat, 0, placements + 12 * j, flat, 0, poses + 12 * j)
