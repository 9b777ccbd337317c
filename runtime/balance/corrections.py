"""The balance loop's corrections of a table row (`runtime.balance.loop.tick` runs them each period):
each sole's offset from the stabilizer through its leg's Jacobian into the joint targets, a swinging
foot kept where planned relative to the measured stance sole, and the feed-forward torques of the
ankles, of the load transfer's sole force and of the joints' Coulomb friction along the planned
motion. Compiled (`controllers.compiled`), on the loop's buffers (`runtime.balance.buffers`)."""

from __future__ import annotations

import math

import numpy as np

from controllers import stabilizer as law
from controllers.compiled import compiled
from controllers.load_transfer import CHANGE, leg_torque_of_sole_force_Nm
from runtime.balance import kinematics as kin
from runtime.balance.buffers import (
    ANKLE,
    DELTA_Q,
    DELTA_TAU,
    FRICTION,
    KINEMATICS_AT,
    KINEMATICS_END,
    LEG,
    LEG_TORQUE,
    LOAD_TRANSFER_AT,
    LOOP_AT,
    LOOP_END,
    MEASURED_AT,
    MEASURED_END,
    PERIOD,
    PLANNED_AT,
    PLANNED_END,
    SOLE_FORCE,
    SOLE_TILT_AT,
    SOLE_TILT_END,
    SOLVE,
    STATE_AT,
    STATE_END,
    SWING_HOLD,
    SWING_TWIST,
    TILT,
    TWIST,
)
from runtime.balance.kinematics import planned_sole_poses
from runtime.balance.sole_tilt import add_sole_tilt

SWING_RAMP = 0.2
"""Share of a swing over which the stance-relative correction of the swinging foot comes in."""
SWING_FADE_S = 0.3
"""Time over which it fades out after touchdown [s]."""
FRICTION_SPEED_RAD_S = 0.05
"""Planned joint speed at which the Coulomb friction feed-forward reaches 76 % (tanh(1)) [rad/s]."""


@compiled
def corrections(
    work: np.ndarray,
    joints: np.ndarray,
    tree: np.ndarray,
    plan: np.ndarray,
    k: int,
    q_d: np.ndarray,
    qd_d: np.ndarray,
) -> None:
    """Each sole's offset through its leg's Jacobian into Δq; the ankle torques and the joint
    friction along the planned motion into Δτ."""
    loop = work[LOOP_AT:LOOP_END]
    state = work[STATE_AT:STATE_END]
    m = work[MEASURED_AT:MEASURED_END]
    block = work[KINEMATICS_AT:KINEMATICS_END]
    delta_q, delta_tau = joints[DELTA_Q], joints[DELTA_TAU]
    for i in range(delta_tau.size):
        delta_tau[i] = math.tanh(qd_d[i] / FRICTION_SPEED_RAD_S) * joints[FRICTION, i]
    turn = m[law.SOLE_YAW_IN_LEVEL] - plan[k, law.PLAN_SOLE_YAW]
    c, s = math.cos(turn), math.sin(turn)
    swing_corrections(work, tree, plan, k, q_d)
    t = loop[TILT : TILT + 9]
    twist = loop[TWIST : TWIST + 6]
    for j in range(2):
        x = state[law.SOLE_OFFSET + 3 * j]
        y = state[law.SOLE_OFFSET + 3 * j + 1]
        z = state[law.SOLE_OFFSET + 3 * j + 2]
        lx, ly = c * x - s * y, s * x + c * y
        twist[0] = t[0] * lx + t[3] * ly + t[6] * z  # tiltᵀ · level
        twist[1] = t[1] * lx + t[4] * ly + t[7] * z
        twist[2] = t[2] * lx + t[5] * ly + t[8] * z
        twist[3:] = 0.0
        add_sole_tilt(work[SOLE_TILT_AT:SOLE_TILT_END], j, t, twist)
        hold = loop[SWING_HOLD + j]
        for r in range(6):
            twist[r] += loop[SWING_TWIST + 6 * j + r] * hold
        jacobian_flat = block[kin.JACOBIAN + 36 * j : kin.JACOBIAN + 36 * j + 36]
        solve6(jacobian_flat, twist, loop[SOLVE : SOLVE + 42])
        jacobian = jacobian_flat.reshape((6, 6))
        for r in range(6):
            delta_q[int(loop[LEG + 6 * j + r])] = twist[r]
        change = work[LOAD_TRANSFER_AT + CHANGE + j]
        force = loop[SOLE_FORCE : SOLE_FORCE + 3]
        force[0], force[1], force[2] = t[6] * change, t[7] * change, t[8] * change  # level z in B
        leg_torque = loop[LEG_TORQUE : LEG_TORQUE + 6]
        leg_torque_of_sole_force_Nm(jacobian, force, leg_torque)
        for r in range(6):
            delta_tau[int(loop[LEG + 6 * j + r])] += leg_torque[r]
        delta_tau[int(loop[ANKLE + 2 * j])] += state[law.ANKLE_TORQUE + 2 * j]
        delta_tau[int(loop[ANKLE + 2 * j + 1])] += state[law.ANKLE_TORQUE + 2 * j + 1]


@compiled
def swing_corrections(work: np.ndarray, tree: np.ndarray, plan: np.ndarray, k: int, q_d: np.ndarray) -> None:
    """A swinging foot's pose relative to the stance sole as planned, whatever the stance leg's
    joints do (the stabilizer leans the body over the stance ankle): T_swing = T_stance,measured
    T_stance,planned⁻¹ T_swing,planned in B, ramped in over the first part of the swing and held,
    fading, after touchdown."""
    loop = work[LOOP_AT:LOOP_END]
    state = work[STATE_AT:STATE_END]
    measured = work[KINEMATICS_AT:KINEMATICS_END]
    planned = work[PLANNED_AT:PLANNED_END]
    planned_poses = False
    for j in range(2):
        stance = 1 - j
        swinging = plan[k, law.PLAN_CONTACT + j] <= 0.0 and plan[k, law.PLAN_CONTACT + stance] > 0.0
        if swinging and state[law.LANDED + j] <= 0.0:
            if not planned_poses:  # the planned posture's soles, only while a foot swings
                planned_sole_poses(tree, planned, q_d)
                planned_poses = True
            ms, ps, sw = kin.SOLE_POSE + 12 * stance, kin.SOLE_POSE + 12 * stance, kin.SOLE_POSE + 12 * j
            # turn = R_stance,measured R_stance,plannedᵀ
            turn = loop[SOLVE : SOLVE + 9]
            for r in range(3):
                for col in range(3):
                    turn[3 * r + col] = (
                        measured[ms + 4 * r] * planned[ps + 4 * col]
                        + measured[ms + 4 * r + 1] * planned[ps + 4 * col + 1]
                        + measured[ms + 4 * r + 2] * planned[ps + 4 * col + 2]
                    )
            dx = planned[sw + 3] - planned[ps + 3]
            dy = planned[sw + 7] - planned[ps + 7]
            dz = planned[sw + 11] - planned[ps + 11]
            at = SWING_TWIST + 6 * j
            for r in range(3):
                position = (
                    measured[ms + 4 * r + 3] + turn[3 * r] * dx + turn[3 * r + 1] * dy + turn[3 * r + 2] * dz
                )
                loop[at + r] = position - planned[sw + 4 * r + 3]
            loop[at + 3] = 0.5 * (turn[7] - turn[5])
            loop[at + 4] = 0.5 * (turn[2] - turn[6])
            loop[at + 5] = 0.5 * (turn[3] - turn[1])
            loop[SWING_HOLD + j] = min(1.0, plan[k, law.PLAN_SWING_PROGRESS + j] / SWING_RAMP)
        else:
            loop[SWING_HOLD + j] = max(0.0, loop[SWING_HOLD + j] - loop[PERIOD] / SWING_FADE_S)


@compiled
def solve6(a_flat: np.ndarray, b: np.ndarray, scratch: np.ndarray) -> None:
    """b ← A⁻¹ b for a (6, 6) A stored row-major in `a_flat` (Gaussian elimination with partial
    pivoting on the (6, 7) `scratch`; A is left as it was)."""
    for r in range(6):
        for c in range(6):
            scratch[7 * r + c] = a_flat[6 * r + c]
        scratch[7 * r + 6] = b[r]
    for col in range(6):
        pivot = col
        for r in range(col + 1, 6):
            if abs(scratch[7 * r + col]) > abs(scratch[7 * pivot + col]):
                pivot = r
        if pivot != col:
            for c in range(7):
                scratch[7 * col + c], scratch[7 * pivot + c] = scratch[7 * pivot + c], scratch[7 * col + c]
        if scratch[7 * col + col] == 0.0:
            raise ZeroDivisionError("singular leg Jacobian")
        for r in range(col + 1, 6):
            factor = scratch[7 * r + col] / scratch[7 * col + col]
            for c in range(col, 7):
                scratch[7 * r + c] -= factor * scratch[7 * col + c]
    for r in range(5, -1, -1):
        value = scratch[7 * r + 6]
        for c in range(r + 1, 6):
            value -= scratch[7 * r + c] * b[c]
        b[r] = value / scratch[7 * r + r]
