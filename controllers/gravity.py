"""Gravity compensation blended between the two feet: the paper's eq. (13) (docs/equations.md).

`τ_g = α G_R(q_d) + (1 − α) G_L(q_d)` [N·m], where `G_j` holds the robot still with sole j flat on
the ground as its only support: gravity points along −z of sole j's frame, whatever the pelvis does.

Formulation. All vectors below are in the frame B of the base link (the root of the fixed-base
pinocchio model), so no floating base has to be placed. With `n_j` the z-axis of sole j and `c` the
whole-body CoM, the potential energy measured in sole j's frame is `V_j = g M n_jᵀ (c − p_j)`.
Its gradient over the joints, with `J` the spatial Jacobian of the sole body (`data.J`: velocity
of the point at B's origin and angular velocity, over the joints of the stance chain only), is

    G_j = g M_moving J_comᵀ n_j − g M Jᵀ [n_j ; c × n_j]

(the sole origin drops out: the ground reaction of a static robot acts along a line through the
CoM). It equals the floating-base recipe "place the base so that sole j is the world, take
`computeGeneralizedGravity`, remove the support wrench" and is checked against it in the tests.
Compiled (`gravity_torque`): the model's kinematic tree (`controllers.kinematic_tree`) walked once
per call, each joint's column of the CoM Jacobian from the mass and first moment of what it
carries, `J_com,k = a_k × (s_k − m_k p_k) / M_moving` (a_k, p_k the joint's axis and origin, m_k, s_k
the mass and first moment of its subtree), and `Jᵀ [n ; c × n]` of joint k `a_k · ((c − p_k) × n)`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeVar

import numpy as np
import pinocchio as pin

from controllers.compiled import Layout, compiled
from controllers.kinematic_tree import (
    AXIS,
    LEVER,
    MASS,
    PARENT,
    POSE,
    SUBTREE_MASS,
    SUBTREE_MOMENT,
    forward_kinematics,
    frame_poses,
    pose_row,
    tree_of,
)

Distance = TypeVar("Distance")
"""A distance or an array of them: floats, numpy arrays or CasADi expressions (the same arithmetic)."""


def right_support_weight(distance_left_m: Distance, distance_right_m: Distance) -> Distance:
    """Eq. (13)'s α = d_L / (d_L + d_R): 1 with the CoM over the right foot, 0 over the left one.

    `d_j` [m] is the horizontal distance from the CoM to foot j. The one definition of α: the
    offline τ_g column (numpy, per sample), the optimizer (CasADi) and the online compensation
    (floats) all call it. Undefined where both distances are 0 (the feet cannot coincide).
    """
    return distance_left_m / (distance_left_m + distance_right_m)  # type: ignore[operator]


Torque = TypeVar("Torque")


def gravity_blend(alpha: Torque, gravity_right_Nm: Torque, gravity_left_Nm: Torque) -> Torque:
    """Eq. (13), τ_g = α G_R + (1 − α) G_L [N·m]; numpy arrays or CasADi expressions alike."""
    return alpha * gravity_right_Nm + (1 - alpha) * gravity_left_Nm  # type: ignore[operator]


def horizontal_distance_m(point_m: Sequence[float], origin_m: Sequence[float], up: Sequence[float]) -> float:
    """Distance [m] from `origin_m` to `point_m` in the plane normal to the unit vector `up`.

    Plain float arithmetic: on 3-vectors it is several times faster than numpy.
    """
    ux, uy, uz = up
    px, py, pz = origin_m
    cx, cy, cz = point_m
    vx, vy, vz = cx - px, cy - py, cz - pz
    along = vx * ux + vy * uy + vz * uz
    hx, hy, hz = vx - along * ux, vy - along * uy, vz - along * uz
    return math.sqrt(hx * hx + hy * hy + hz * hz)


_distance = compiled(horizontal_distance_m)
_right_support_weight = compiled(right_support_weight)

GRAVITY = Layout()
"""The gravity compensation's block."""
GRAVITY_M_S2 = GRAVITY.add()
TOTAL_MASS = GRAVITY.add()
SOLE_PARENT = GRAVITY.add(2)
"""Tree row of each sole's parent joint, left then right."""
SOLE_PLACEMENT = GRAVITY.add(2, 3, 4)
SOLE_POSE = GRAVITY.add(2, 3, 4)
"""Scratch: each sole's pose in B."""
ALPHA = GRAVITY.add()
"""The α of the last call."""

JOINTS = Layout()
"""Columns of the per-joint array (robot joint order)."""
ROW = JOINTS.add()
"""The joint's tree row."""
IN_CHAIN = JOINTS.add(2)
"""1 if the joint is on the chain from the base to the left, the right sole."""


@compiled
def gravity_torque(
    tree: np.ndarray,
    block: np.ndarray,
    joints: np.ndarray,
    q_rad: np.ndarray,
    alpha: float,
    auto: bool,
    out: np.ndarray,
) -> None:
    """τ_g = α G_R(q) + (1 − α) G_L(q) [N·m] into `out` (robot order) at joint angles `q_rad`; α from
    the CoM and the soles when `auto` (then written to ALPHA, as the given one is)."""
    forward_kinematics(tree, q_rad, q_rad, False)
    n = tree.shape[0]
    for i in range(n):
        mass = tree[i, MASS]
        tree[i, SUBTREE_MASS] = mass
        for r in range(3):
            lever = tree[i, POSE + 4 * r] * tree[i, LEVER] + tree[i, POSE + 4 * r + 1] * tree[i, LEVER + 1]
            lever += tree[i, POSE + 4 * r + 2] * tree[i, LEVER + 2]
            tree[i, SUBTREE_MOMENT + r] = mass * (tree[i, POSE + 4 * r + 3] + lever)
    for i in range(n - 1, 0, -1):
        parent = int(tree[i, PARENT])
        tree[parent, SUBTREE_MASS] += tree[i, SUBTREE_MASS]
        for r in range(3):
            tree[parent, SUBTREE_MOMENT + r] += tree[i, SUBTREE_MOMENT + r]
    total = block[TOTAL_MASS]
    cx, cy, cz = (
        tree[0, SUBTREE_MOMENT] / total,
        tree[0, SUBTREE_MOMENT + 1] / total,
        tree[0, SUBTREE_MOMENT + 2] / total,
    )
    frame_poses(tree, block, SOLE_PARENT, SOLE_PLACEMENT, SOLE_POSE, 2)
    left, right = SOLE_POSE, SOLE_POSE + 12
    nLx, nLy, nLz = block[left + 2], block[left + 6], block[left + 10]
    nRx, nRy, nRz = block[right + 2], block[right + 6], block[right + 10]
    if auto:
        ux, uy, uz = nRx + nLx, nRy + nLy, nRz + nLz
        norm = math.sqrt(ux * ux + uy * uy + uz * uz)
        up = (ux / norm, uy / norm, uz / norm) if norm > 1e-9 else (nRx, nRy, nRz)
        com = (cx, cy, cz)
        d_left = _distance(com, (block[left + 3], block[left + 7], block[left + 11]), up)
        d_right = _distance(com, (block[right + 3], block[right + 7], block[right + 11]), up)
        alpha = _right_support_weight(d_left, d_right) if d_left + d_right > 0.0 else 0.5
    block[ALPHA] = alpha
    beta = 1.0 - alpha
    g = block[GRAVITY_M_S2]
    for i in range(out.size):
        row = int(joints[i, ROW])
        axis = int(tree[row, AXIS])
        ax, ay, az = tree[row, POSE + axis], tree[row, POSE + 4 + axis], tree[row, POSE + 8 + axis]
        px, py, pz = tree[row, POSE + 3], tree[row, POSE + 7], tree[row, POSE + 11]
        mass = tree[row, SUBTREE_MASS]
        sx = tree[row, SUBTREE_MOMENT] - mass * px
        sy = tree[row, SUBTREE_MOMENT + 1] - mass * py
        sz = tree[row, SUBTREE_MOMENT + 2] - mass * pz
        tx, ty, tz = ay * sz - az * sy, az * sx - ax * sz, ax * sy - ay * sx  # M_moving J_com column
        torque = g * (alpha * (tx * nRx + ty * nRy + tz * nRz) + beta * (tx * nLx + ty * nLy + tz * nLz))
        dx, dy, dz = cx - px, cy - py, cz - pz
        if joints[i, IN_CHAIN + 1] > 0.0:  # a · ((c − p) × n_R)
            torque -= (
                g
                * total
                * alpha
                * (ax * (dy * nRz - dz * nRy) + ay * (dz * nRx - dx * nRz) + az * (dx * nRy - dy * nRx))
            )
        if joints[i, IN_CHAIN] > 0.0:
            torque -= (
                g
                * total
                * beta
                * (ax * (dy * nLz - dz * nLy) + ay * (dz * nLx - dx * nLz) + az * (dx * nLy - dy * nLx))
            )
        out[i] = torque


class GravityCompensation:
    """Static gravity torques of one robot, `G_L`, `G_R`, α and their blend, in robot joint order.

    Preallocated: a call allocates only the result when no `out` is given. Not thread-safe.

    The horizontal plane used for α is normal to the mean of the two sole z-axes: the ground
    normal when both feet are flat, and a fair compromise while a foot tilts. The gravity
    magnitude is the pinocchio model's ([m/s²]).
    """

    def __init__(
        self,
        model: pin.Model,
        q_index: Sequence[int] | np.ndarray,
        left_sole_frame: str,
        right_sole_frame: str,
    ) -> None:
        """`model`: the fixed-base pinocchio model (rooted at the base link, revolute joints only);
        `q_index[i]`: where joint i of the robot's order sits in the model's configuration; the sole
        frames: names of frames of `model` at the centre of each foot's contact rectangle."""
        joint_of_q = {int(model.joints[j].idx_q): j for j in range(1, model.njoints)}
        rows = [joint_of_q[int(k)] for k in q_index]
        self.tree = tree_of(model, {row: i for i, row in enumerate(rows)})
        self.block = np.zeros(GRAVITY.size)
        self.gravity_m_s2 = float(np.linalg.norm(model.gravity.linear))
        self.mass_kg = float(self.tree[:, MASS].sum())
        self.block[GRAVITY_M_S2], self.block[TOTAL_MASS] = self.gravity_m_s2, self.mass_kg
        self.joints = np.zeros((len(rows), JOINTS.size))
        self.joints[:, ROW] = rows
        for j, name in enumerate((left_sole_frame, right_sole_frame)):
            frame = model.frames[model.getFrameId(name)]
            self.block[SOLE_PARENT + j] = frame.parentJoint
            self.block[SOLE_PLACEMENT + 12 * j : SOLE_PLACEMENT + 12 * j + 12] = pose_row(frame.placement)
            chain = set(model.supports[frame.parentJoint])
            self.joints[:, IN_CHAIN + j] = [row in chain for row in rows]
        self.block[ALPHA] = 0.5
        self._scratch = np.zeros(len(rows))

    def torque_Nm(
        self, q_desired_rad: np.ndarray, alpha: float | None = None, out: np.ndarray | None = None
    ) -> np.ndarray:
        """τ_g = α G_R(q_d) + (1 − α) G_L(q_d) [N·m], robot joint order; q_d [rad] in robot order.

        α from the CoM and the feet of q_d when None (`right_support_weight` of the distances in the
        plane normal to the mean sole z-axis; 0.5 if the feet coincide); α = 1 gives G_R, 0 gives G_L; a given α must lie in [0, 1] (a NaN propagates to τ_g, for the
        limits guard to catch). `out`, shape (nq,), receives the result without allocating.
        """
        if alpha is not None and (alpha < 0.0 or alpha > 1.0):
            raise ValueError(f"α must lie in [0, 1], got {alpha}")
        result = np.zeros(len(self._scratch)) if out is None else out
        q = np.asarray(q_desired_rad, dtype=float)
        gravity_torque(
            self.tree, self.block, self.joints, q, 0.0 if alpha is None else alpha, alpha is None, result
        )
        return result

    @property
    def last_alpha(self) -> float:
        """The α of the last `torque_Nm` / `alpha` call (for logs)."""
        return float(self.block[ALPHA])

    def alpha(self, q_desired_rad: np.ndarray) -> float:
        """α = d_L / (d_L + d_R) of posture q_d [rad]: 1 with the CoM over the right foot."""
        self.torque_Nm(q_desired_rad, out=self._scratch)
        return self.last_alpha
