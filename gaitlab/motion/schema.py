"""The keyframe phase file (`motion: keyframes`): joint-space motions such as getting up.

A motion is a list of keyframes: joint angles [deg], the torso's orientation in the world [deg] and the
links touching the ground. Between two keyframes every joint follows the eq. (2) cosine profile
(`runtime.maths.profile`), velocity zero at each keyframe. The first keyframe is where the motion
starts (no duration); each later one is reached `duration_s` after the previous one. A joint a
keyframe omits keeps its angle (0 in the first keyframe).
"""

from __future__ import annotations

import enum
from typing import Annotated, Literal

from pydantic import Field, StrictBool

from gaitlab.phases.schema import Duration
from runtime.config import Real, StrictModel

JointAngle = Annotated[Real, Field(ge=-360, le=360)]
"""A joint angle [deg]; the robot's limits are checked when the file is loaded."""
TorsoAngle = Annotated[Real, Field(ge=-180, le=180)]


class StartsFrom(enum.StrEnum):
    """How the robot lies (or stands) at the first keyframe: which tables the supervisor plays when."""

    FACE_DOWN = "face_down"
    FACE_UP = "face_up"
    SIDE = "side"
    STANDING = "standing"


class KeyframeSpec(StrictModel):
    """One keyframe: the posture reached at its end, and what touches the ground on the way there."""

    name: str | None = Field(default=None, description="Label shown in checks (default: `keyframe <i>`).")
    duration_s: Duration | None = Field(
        default=None, description="Time from the previous keyframe [s] (not given for the first one)."
    )
    joints_deg: dict[str, JointAngle] = Field(
        default_factory=dict, description="Joint name → angle [deg]; an omitted joint keeps its angle."
    )
    symmetric_deg: dict[str, JointAngle] = Field(
        default_factory=dict,
        description="`X` → angle [deg] for both `left_X` and `right_X` (pitch joints: the same on both "
        "sides; a roll or yaw joint mirrors with the opposite sign, give it in `joints_deg`).",
    )
    torso_rpy_deg: tuple[TorsoAngle, TorsoAngle, TorsoAngle] | None = Field(
        default=None,
        description="Torso roll, pitch, yaw in the world [deg] at this keyframe (pitch 90: face down, "
        "−90: face up); omitted: the previous keyframe's. Sets the gravity direction of the checks.",
    )
    tips: StrictBool = Field(
        default=False,
        description="The move to this keyframe tips the robot over onto the next keyframe's contacts (a "
        "roll): a controlled fall, so the static `contact_support` and `contact_geometry` checks do not "
        "apply to it (the torque check does).",
    )
    contacts: list[str] | None = Field(
        default=None,
        description="URDF links on the ground while moving to this keyframe (a foot: its sole "
        "corners; another link: the lowest points of its collision shapes); omitted: the previous ones.",
    )


class KeyframeFile(StrictModel):
    """A joint-space keyframe motion (docs/phase-files.md, "Keyframe motions")."""

    robot: str = Field(description="Robot name, or a robot folder: a path relative to this file.")
    motion: Literal["keyframes"] = Field(description="This file's kind: `keyframes`.")
    name: str | None = Field(default=None, description="Motion name (default: the file name).")
    description: str = ""
    starts_from: StartsFrom = Field(description="How the robot lies at the first keyframe.")
    friction_coefficient: Annotated[Real, Field(gt=0, le=2)] | None = Field(
        default=None,
        description="Friction the contact forces may use (default: the robot's ground_friction_coefficient).",
    )
    dynamics: Literal["quasi_static", "simulated"] = Field(
        default="quasi_static",
        description="`quasi_static`: the torques are those of the declared contacts with the torso at rest "
        "(`gaitlab.motion.contact_dynamics`). `simulated`: a dynamic motion (hops, throws) played by PD "
        "alone; its torque check is MuJoCo's inverse dynamics (`mj_inverse`) of the motion simulated from "
        "lying poses, with the contacts the simulation makes (docs/getup.md).",
    )
    keyframes: Annotated[list[KeyframeSpec], Field(min_length=2)] = Field(
        description="The start posture, then each posture reached in turn."
    )
