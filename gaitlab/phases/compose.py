"""Compose the phase list of a walk or a kick from the paper's gait variables.

Walk footstep plan, on the ground plane: the centre between the feet starts at C_0 (the standing
posture) and advances by Δ = (L cos d, L sin d, θ) per swing in its own frame. Swing j = 1..N puts
its foot beside C_min(j, N−1), at half the step width: the first swing leaves the feet side by side,
the last closes them, so the net displacement is (N − 1)·Δ. Each swing is two single-support
phases (lift to the apex, `apex_fraction` of the way from lift-off to landing and `lift_height_m`
up, then land); a double-support phase moves the CoM over the new stance foot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitlab.phases.posture import Posture
from gaitlab.phases.schema import CentreOfMass, KickVariables, PhaseKind, WalkVariables
from runtime.config import FieldPath
from runtime.maths.rotations import invert, matrix_to_rpy, midway_on_ground, planar, rpy_to_matrix
from runtime.robot.side import Side


@dataclass(frozen=True)
class Draft:
    """A phase before its start posture is known. A `None` field keeps the previous value."""

    name: str
    kind: PhaseKind
    stance: Side
    duration_s: float
    origin: FieldPath
    com_in_stance_m: np.ndarray | None = None
    torso_rpy_rad: np.ndarray | None = None
    swing_in_stance_m: np.ndarray | None = None
    swing_rpy_rad: np.ndarray | None = None


def _first_swing(variables: WalkVariables) -> Side:
    if variables.first_swing is not None:
        return variables.first_swing
    lateral = np.sin(np.radians(variables.direction_deg)) * variables.step_length_m
    if abs(lateral) > 1e-9:
        return Side.LEFT if lateral > 0 else Side.RIGHT
    if variables.turn_deg != 0:
        return Side.LEFT if variables.turn_deg > 0 else Side.RIGHT
    return Side.LEFT


def _feet_in_world(standing: Posture, stance: Side) -> dict[Side, np.ndarray]:
    """World poses of both soles in the standing posture, the world at the middle between them."""
    swing_in_stance = standing.transform_swing_to_stance()
    stance_in_world = invert(midway_on_ground(swing_in_stance))
    return {stance: stance_in_world, stance.other: stance_in_world @ swing_in_stance}


def _com_over(stance: Side, centre: CentreOfMass, standing: Posture, width_m: float) -> np.ndarray:
    """CoM target in the stance frame while `stance` carries the robot."""
    shift = width_m / 2 if centre.lateral_com_shift_m is None else centre.lateral_com_shift_m
    height = standing.position_com_in_stance_m[2] if centre.com_height_m is None else centre.com_height_m
    return np.array([centre.com_forward_m, stance.other.sign * (width_m / 2 - shift), height])


def _relative(stance_in_world: np.ndarray, swing_in_world: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    relative = invert(stance_in_world) @ swing_in_world
    return relative[:3, 3], matrix_to_rpy(relative[:3, :3])


def _torso(centre: CentreOfMass, stance: Side, yaw_rad: float) -> np.ndarray:
    """Torso roll, pitch, yaw in the stance frame [rad]; the roll leans the top over the stance foot."""
    roll_rad = -stance.sign * np.radians(centre.torso_roll_deg)
    return np.array([roll_rad, np.radians(centre.torso_pitch_deg), yaw_rad])


def compose_walk(variables: WalkVariables, standing_right: Posture, standing_width_m: float) -> list[Draft]:
    """Phases of a walk, turn or side step. `standing_right`: the standing posture in the right sole frame."""
    origin: FieldPath = ("walk",)
    durations = variables.durations()
    width = standing_width_m if variables.step_width_m is None else variables.step_width_m
    swing = _first_swing(variables)
    stance = swing.other
    standing = standing_right.expressed_for(stance, Side.RIGHT)
    feet = _feet_in_world(standing, stance)
    direction = np.radians(variables.direction_deg)
    step = planar(
        variables.step_length_m * np.cos(direction),
        variables.step_length_m * np.sin(direction),
        np.radians(variables.turn_deg),
    )
    centres = [np.eye(4)]
    for _ in range(variables.steps - 1):
        centres.append(centres[-1] @ step)

    drafts = [
        Draft(
            "initial",
            PhaseKind.INITIAL,
            stance,
            durations.initial,
            origin,
            com_in_stance_m=_com_over(stance, variables, standing, width),
            torso_rpy_rad=_torso(variables, stance, _relative(feet[stance], feet[swing])[1][2] / 2),
        )
    ]
    for j in range(1, variables.steps + 1):
        target = centres[min(j, variables.steps - 1)] @ planar(0.0, swing.sign * width / 2, 0.0)
        start_position, start_rpy = _relative(feet[stance], feet[swing])
        end_position, end_rpy = _relative(feet[stance], target)
        share = variables.apex_fraction  # (1 - share) a + share b: at 0.5 exactly (a + b) / 2
        apex_rpy = (1 - share) * start_rpy + share * end_rpy
        drafts.append(
            Draft(
                f"step {j} lift",
                PhaseKind.SINGLE_SUPPORT,
                stance,
                durations.single_support / 2,
                origin,
                torso_rpy_rad=_torso(variables, stance, apex_rpy[2] / 2),
                swing_in_stance_m=(1 - share) * start_position
                + share * end_position
                + [0.0, 0.0, variables.lift_height_m],
                swing_rpy_rad=apex_rpy,
            )
        )
        drafts.append(
            Draft(
                f"step {j} land",
                PhaseKind.SINGLE_SUPPORT,
                stance,
                durations.single_support / 2,
                origin,
                torso_rpy_rad=_torso(variables, stance, end_rpy[2] / 2),
                swing_in_stance_m=end_position,
                swing_rpy_rad=end_rpy,
            )
        )
        feet[swing] = target
        if j == variables.steps:
            break
        stance, swing = swing, stance
        drafts.append(
            Draft(
                f"transfer {j}",
                PhaseKind.DOUBLE_SUPPORT,
                stance,
                durations.double_support,
                origin,
                com_in_stance_m=_com_over(stance, variables, standing, width),
                torso_rpy_rad=_torso(variables, stance, _relative(feet[stance], feet[swing])[1][2] / 2),
            )
        )
    drafts.append(_final(stance, feet, standing, durations.final, origin))
    return drafts


def _final(
    stance: Side, feet: dict[Side, np.ndarray], standing: Posture, duration_s: float, origin: FieldPath
) -> Draft:
    """Back to standing: CoM and torso placed relative to the middle of the feet as in the standing posture."""
    standing_middle = midway_on_ground(standing.transform_swing_to_stance())
    middle = midway_on_ground(invert(feet[stance]) @ feet[stance.other])
    standing_to_now = middle @ invert(standing_middle)
    com = standing_to_now[:3, :3] @ standing.position_com_in_stance_m + standing_to_now[:3, 3]
    torso = matrix_to_rpy(standing_to_now[:3, :3] @ rpy_to_matrix(standing.rpy_torso_in_stance_rad))
    return Draft(
        "final", PhaseKind.FINAL, stance, duration_s, origin, com_in_stance_m=com, torso_rpy_rad=torso
    )


def compose_kick(variables: KickVariables, standing_right: Posture, standing_width_m: float) -> list[Draft]:
    """Phases of a kick with `variables.foot`; the other foot supports throughout."""
    origin: FieldPath = ("kick",)
    durations = variables.durations_s
    stance = variables.foot.other
    standing = standing_right.expressed_for(stance, Side.RIGHT)
    lateral = standing.position_swing_in_stance_m[1]

    def swing_phase(name: str, duration_s: float, x_m: float, z_m: float) -> Draft:
        return Draft(
            name,
            PhaseKind.SINGLE_SUPPORT,
            stance,
            duration_s,
            origin,
            torso_rpy_rad=_torso(variables, stance, 0.0),
            swing_in_stance_m=np.array([x_m, lateral, z_m]),
            swing_rpy_rad=np.zeros(3),
        )

    feet = _feet_in_world(standing, stance)
    return [
        Draft(
            "initial",
            PhaseKind.INITIAL,
            stance,
            durations.initial,
            origin,
            com_in_stance_m=_com_over(stance, variables, standing, standing_width_m),
            torso_rpy_rad=_torso(variables, stance, 0.0),
        ),
        swing_phase("backswing", durations.backswing, -variables.backswing_m, variables.lift_height_m),
        swing_phase("kick", durations.kick, variables.reach_m, variables.kick_height_m),
        swing_phase("retract", durations.retract, 0.0, variables.lift_height_m),
        swing_phase("place", durations.place, 0.0, 0.0),
        _final(stance, feet, standing, durations.final, origin),
    ]
