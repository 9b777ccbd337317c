"""The standing posture for a chosen CoM height, solved with the project's CLIK (`gaitlab.ik`, eqs. 7–10).

Start: robot init's knee bend (soles flat, torso upright). Target, in the right sole frame: the CoM
at `com_height_m` above the sole with its ground projection where it was, the left sole where it was,
torso and soles level. The CLIK step is iterated at a constant target (ẋ_d = 0), so the task error
decays as exp(−K t); the result is accepted when the position error is below `TOLERANCE_M`.
"""

from __future__ import annotations

import numpy as np

from gaitlab.errors import GaitlabError
from gaitlab.ik import Clik
from gaitlab.phases.standing import standing_posture
from runtime.robot.model import Robot
from runtime.robot.side import Side

GAIN_PER_S = 20.0
"""CLIK gain K of both position and orientation [1/s]."""
STEP_S = 0.01
"""CLIK integration step Δt [s]: K Δt = 0.2 per step."""
STEPS = 400
TOLERANCE_M = 1e-9
"""Largest task position error accepted [m]."""


def standing_for_com_height(robot: Robot, com_height_m: float) -> np.ndarray:
    """Joint angles (robot order) [rad] of the standing posture with the CoM at `com_height_m` [m].

    Raises `GaitlabError` when the CLIK does not reach it (out of reach, or a joint limit passed)."""
    start = standing_posture(robot, Side.RIGHT)
    target = start.vector.copy()
    target[2] = com_height_m
    target[6:] = 0.0  # torso and swing sole level in the stance frame
    clik = Clik(robot)
    step = clik.step_function(Side.RIGHT)
    q_leg, q_other = clik.legs.split(robot.q_standing_rad)
    state = np.concatenate([q_leg, q_other, [GAIN_PER_S, GAIN_PER_S, STEP_S]])
    error = np.inf
    for _ in range(STEPS):
        next_state, _, position_error, orientation_error, _ = step(state, target, np.zeros(12))
        state = np.asarray(next_state).ravel()
        error = float(position_error) + float(orientation_error)
    q = clik.legs.join(state[None, :12], q_other[None, :])[0]
    if not (error <= TOLERANCE_M and np.all(np.isfinite(q))):
        raise GaitlabError(f"{robot.name}: the CLIK does not reach a CoM height of {com_height_m:.3f} m")
    outside = (q < robot.limits.lower_rad) | (q > robot.limits.upper_rad)
    if outside.any():
        names = ", ".join(np.asarray(robot.joint_names)[outside])
        raise GaitlabError(
            f"{robot.name}: a CoM height of {com_height_m:.3f} m puts {names} outside its joint limits"
        )
    return q
