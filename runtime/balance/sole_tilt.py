"""A loaded sole's tilt taken into its leg's joint targets, so that a foot resting tilted (on a box's
edge, on a sloped floor) leaves the body as planned relative to gravity (docs/balance.md, "A sole
resting tilted").

The table plans every sole flat. A sole that rests on an edge under part of it, or on a sloped
floor, is tilted by the ground; with the leg's joints commanded as planned relative to the foot the
whole body above it leans by that tilt, and the ankle torque that would hold it upright is beyond
what the tilted foot's support carries. Here each sole planned down and touching is commanded to the
tilt it is measured at: its z axis in the level frame (the kinematics turned by the estimated torso
tilt) gives the tilt as a rotation vector δ = (−z_y, z_x, 0) (level axes, small angles), low-pass
filtered and limited, which the balance loop adds to the sole's commanded rotation relative to the
torso (the leg's Jacobian turns it into joint angles). A sole in the air, or planned up, returns to
flat through the same filter.

Compiled (`controllers.compiled`): the balance loop runs it inside its one call per period, on a
`SOLE_TILT` block of its buffer.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.compiled import Layout, compiled

SOLE_TILT = Layout()
"""The block."""
BLEND = SOLE_TILT.add()
"""The filter's step: min(1, period / time constant)."""
LIMIT = SOLE_TILT.add()
"""Largest tilt taken in [rad]."""
DEADBAND = SOLE_TILT.add()
"""Of a sole whose load the corner sensors read, only the tilt beyond this is taken in [rad]."""
ROTATION = SOLE_TILT.add(2, 3)
"""Each sole's commanded tilt (left, right), a rotation vector in the level frame [rad]."""


@compiled
def reset_sole_tilt(block: np.ndarray) -> None:
    """A new run: both soles flat."""
    block[ROTATION : ROTATION + 6] = 0.0


@compiled
def update_sole_tilt(
    block: np.ndarray, j: int, resting: bool, on_edge: bool, tilt: np.ndarray, sole_pose: np.ndarray
) -> None:
    """One period for sole j: toward its measured tilt while `resting` (planned down and touching),
    else toward flat; all of it where the sole rests `on_edge` (its load between the corner sensors),
    else only what exceeds the deadband (a foot rolling on its own edge is not a tilted ground). `tilt` is the (3, 3) Ry(pitch) Rx(roll) of the torso, row-major (9,);
    `sole_pose` the sole's (3, 4) pose in the torso frame, row-major (12,)."""
    x = y = 0.0
    if resting:
        # the sole's z axis in the level frame: tilt · R_sole[:, 2]
        zx = tilt[0] * sole_pose[2] + tilt[1] * sole_pose[6] + tilt[2] * sole_pose[10]
        zy = tilt[3] * sole_pose[2] + tilt[4] * sole_pose[6] + tilt[5] * sole_pose[10]
        x, y = -zy, zx
        size = math.hypot(x, y)
        dead = 0.0 if on_edge else block[DEADBAND]
        taken = min(max(size - dead, 0.0), block[LIMIT])
        x, y = (x * taken / size, y * taken / size) if size > 0.0 else (0.0, 0.0)
    at = ROTATION + 3 * j
    block[at] += block[BLEND] * (x - block[at])
    block[at + 1] += block[BLEND] * (y - block[at + 1])


@compiled
def add_sole_tilt(block: np.ndarray, j: int, tilt: np.ndarray, twist: np.ndarray) -> None:
    """Sole j's commanded tilt, turned from the level frame into the torso's (tiltᵀ), added to the
    angular part of `twist` (6,) (linear; angular, in the torso frame)."""
    at = ROTATION + 3 * j
    x, y, z = block[at], block[at + 1], block[at + 2]
    twist[3] += tilt[0] * x + tilt[3] * y + tilt[6] * z
    twist[4] += tilt[1] * x + tilt[4] * y + tilt[7] * z
    twist[5] += tilt[2] * x + tilt[5] * y + tilt[8] * z
