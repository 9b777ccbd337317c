"""Search a momentum get-up in MuJoCo (`gaitlab getup-search`, docs/getup.md): a keyframe motion with a
few parameters (joint angles of its keyframes, segment durations) is written as a keyframe file,
tabulated without feed-forward and validated as the runtime validates tables, then played from lying
poses through the on-board sequence (`runtime.sim.getup_run.get_up`); a cross-entropy search in numpy minimises the cost
(not standing at the end, the time it took, the largest torque asked over a motor limit)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runtime.errors import InputError

if TYPE_CHECKING:
    from gaitlab.motion.checks import MotionAnalysis
    from gaitlab.motion.load import Motion
    from runtime.robot.model import Robot
    from runtime.sim.getup_rollout import LyingPose, ServoModel
    from runtime.sim.getup_run import GetUpRun
    from runtime.table import JointTable


@dataclass(frozen=True)
class Parameter:
    """One searched number: `keyframe` index, what it sets (`duration_s`, `torso_pitch` [deg] of the
    planned torso orientation, a symmetric joint [deg], or one side's joint by its full name, `left_knee`
    [deg]), range."""

    keyframe: int
    what: str
    low: float
    high: float


@dataclass(frozen=True)
class Template:
    """A keyframe motion with holes: `keyframes` (dicts as in a keyframe file), `parameters` fill them."""

    name: str
    starts_from: str
    start: str
    """`runtime.sim.getup_run.LyingStart` name the trials lay the robot down in."""
    keyframes: tuple[dict, ...]
    parameters: tuple[Parameter, ...]

    def middle(self) -> np.ndarray:
        return np.array([(p.low + p.high) / 2 for p in self.parameters])

    def spread(self) -> np.ndarray:
        return np.array([(p.high - p.low) / 4 for p in self.parameters])

    def clip(self, x: np.ndarray) -> np.ndarray:
        return np.clip(x, [p.low for p in self.parameters], [p.high for p in self.parameters])


def segment(
    keyframe: int, duration_s: tuple[float, float], **ranges: tuple[float, float]
) -> tuple[Parameter, ...]:
    """The parameters of one keyframe: its duration [s] range and one (low, high) range per joint or
    `torso_pitch` [deg] (a joint by its symmetric name, or one side's by its full name)."""
    return (
        Parameter(keyframe, "duration_s", *duration_s),
        *(Parameter(keyframe, what, low, high) for what, (low, high) in ranges.items()),
    )


FEET = ["left_foot", "right_foot"]
STANDING = {
    "name": "standing",
    "symmetric_deg": {"hip_pitch": -15, "knee": 30, "ankle_pitch": -15, "shoulder_pitch": 0},
    "torso_rpy_deg": [0, 0, 0],
    "contacts": FEET,
}
"""The last keyframe of every template: the standing posture of `robot.yaml`."""

FACE_UP = Template(
    name="getup_face_up",
    starts_from="face_up",
    start="FACE_UP",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, -90, 0], "contacts": ["torso", "left_foot", "right_foot"]},
        {
            "name": "arms up",
            "symmetric_deg": {"shoulder_pitch": -120},
            "contacts": ["torso", "left_foot", "right_foot"],
        },
        {
            "name": "swing and sit up",
            "symmetric_deg": {"hip_pitch": -90, "knee": 0, "ankle_pitch": 0},
            "torso_rpy_deg": [0, 0, 0],
            "contacts": ["left_thigh", "right_thigh", "left_shank", "right_shank", "left_foot", "right_foot"],
        },
        {
            "name": "fold and throw forward",
            "symmetric_deg": {"hip_pitch": -100, "knee": 129, "ankle_pitch": -60},
            "torso_rpy_deg": [0, 30, 0],
            "contacts": ["left_foot", "right_foot"],
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        Parameter(1, "duration_s", 0.4, 1.5),
        Parameter(1, "shoulder_pitch", -120, -60),
        Parameter(2, "duration_s", 0.3, 1.5),
        Parameter(2, "shoulder_pitch", -120, 30),
        Parameter(2, "hip_pitch", -100, -60),
        Parameter(2, "knee", 0, 129),
        Parameter(2, "ankle_pitch", -60, 30),
        Parameter(2, "torso_pitch", -60, 20),
        Parameter(3, "duration_s", 0.15, 0.8),
        Parameter(3, "shoulder_pitch", -120, 90),
        Parameter(3, "hip_pitch", -100, -60),
        Parameter(3, "knee", 60, 129),
        Parameter(3, "ankle_pitch", -60, -10),
        Parameter(3, "torso_pitch", 0, 60),
        Parameter(4, "duration_s", 0.6, 2.5),
    ),
)

FACE_DOWN = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 91, 0], "contacts": ["torso", "left_foot", "right_foot"]},
        {
            "name": "knees under",
            "symmetric_deg": {"hip_pitch": -100, "knee": 129, "ankle_pitch": 30},
            "torso_rpy_deg": [0, 110, 0],
            "contacts": ["torso", "head", "left_thigh", "right_thigh", "left_shank", "right_shank"],
        },
        {
            "name": "rock back onto the feet",
            "symmetric_deg": {"hip_pitch": -100, "knee": 129, "ankle_pitch": -60},
            "torso_rpy_deg": [0, 40, 0],
            "contacts": ["left_foot", "right_foot"],
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        Parameter(1, "duration_s", 0.6, 2.0),
        Parameter(1, "shoulder_pitch", -120, 120),
        Parameter(1, "hip_pitch", -100, -60),
        Parameter(1, "knee", 80, 129),
        Parameter(1, "ankle_pitch", -60, 44),
        Parameter(1, "torso_pitch", 70, 140),
        Parameter(2, "duration_s", 0.2, 1.2),
        Parameter(2, "shoulder_pitch", -120, 120),
        Parameter(2, "hip_pitch", -100, -40),
        Parameter(2, "knee", 60, 129),
        Parameter(2, "ankle_pitch", -60, 0),
        Parameter(2, "torso_pitch", 0, 90),
        Parameter(3, "duration_s", 0.6, 2.5),
    ),
)

FACE_DOWN_PIKE = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 91, 0], "contacts": ["torso", "left_foot", "right_foot"]},
        {
            "name": "pike",
            "symmetric_deg": {"hip_pitch": -100, "knee": 0, "ankle_pitch": 0},
            "torso_rpy_deg": [0, 120, 0],
            "contacts": ["torso", "head", "left_foot", "right_foot"],
        },
        {
            "name": "lift the torso over the feet",
            "symmetric_deg": {"hip_pitch": -80, "knee": 20, "ankle_pitch": 20},
            "torso_rpy_deg": [0, 60, 0],
            "contacts": ["left_foot", "right_foot"],
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        Parameter(1, "duration_s", 0.6, 2.0),
        Parameter(1, "shoulder_pitch", -120, 120),
        Parameter(1, "knee", 0, 60),
        Parameter(1, "ankle_pitch", -60, 44),
        Parameter(1, "torso_pitch", 90, 150),
        Parameter(2, "duration_s", 0.2, 1.2),
        Parameter(2, "shoulder_pitch", -120, 120),
        Parameter(2, "hip_pitch", -100, -40),
        Parameter(2, "knee", 0, 60),
        Parameter(2, "ankle_pitch", -30, 44),
        Parameter(2, "torso_pitch", 20, 110),
        Parameter(3, "duration_s", 0.6, 2.5),
    ),
)

ARMS_AND_FEET = ["left_arm", "right_arm", *FEET]

FACE_UP_CRAB = Template(
    name="getup_face_up",
    starts_from="face_up",
    start="FACE_UP",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, -90, 0], "contacts": ["torso", *FEET]},
        {
            "name": "sit up",
            "duration_s": 1.5,
            "symmetric_deg": {"hip_pitch": -90, "shoulder_pitch": -90},
            "torso_rpy_deg": [0, 0, 0],
            "contacts": ["torso", "left_thigh", "right_thigh", "left_shank", "right_shank", *FEET],
        },
        {
            "name": "arms back",
            "duration_s": 1.0,
            "symmetric_deg": {"hip_pitch": -90, "shoulder_pitch": 35},
            "contacts": ["torso", "left_thigh", "right_thigh", "left_shank", "right_shank", *FEET],
        },
        {
            "name": "feet in",
            "duration_s": 1.5,
            "symmetric_deg": {"hip_pitch": -135, "knee": 110, "ankle_pitch": -50, "shoulder_pitch": 35},
            "contacts": ["torso", *FEET],
        },
        {
            "name": "lean back onto the hands",
            "duration_s": 1.0,
            "symmetric_deg": {"hip_pitch": -105, "knee": 110, "ankle_pitch": -50, "shoulder_pitch": 30},
            "torso_rpy_deg": [0, -30, 0],
            "contacts": ["torso", *ARMS_AND_FEET],
        },
        {
            "name": "crab",
            "duration_s": 2.0,
            "symmetric_deg": {"hip_pitch": 30, "knee": 110, "ankle_pitch": -60, "shoulder_pitch": 80},
            "torso_rpy_deg": [0, -80, 0],
            "contacts": ARMS_AND_FEET,
        },
        {
            "name": "crab forward",
            "symmetric_deg": {"hip_pitch": 10, "knee": 150, "ankle_pitch": -60, "shoulder_pitch": 90},
            "torso_rpy_deg": [0, -60, 0],
            "contacts": ARMS_AND_FEET,
        },
        {
            "name": "push off the hands",
            "symmetric_deg": {"hip_pitch": -40, "knee": 150, "ankle_pitch": -60, "shoulder_pitch": 150},
            "torso_rpy_deg": [0, -30, 0],
            "contacts": ARMS_AND_FEET,
        },
        {
            "name": "squat",
            "symmetric_deg": {"hip_pitch": -125, "knee": 150, "ankle_pitch": -60, "shoulder_pitch": -30},
            "torso_rpy_deg": [0, 35, 0],
            "contacts": FEET,
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        Parameter(6, "duration_s", 0.8, 2.0),
        Parameter(6, "hip_pitch", -20, 30),
        Parameter(6, "shoulder_pitch", 60, 120),
        Parameter(6, "torso_pitch", -80, -40),
        Parameter(7, "duration_s", 0.3, 1.5),
        Parameter(7, "hip_pitch", -80, 0),
        Parameter(7, "knee", 120, 150),
        Parameter(7, "ankle_pitch", -60, -40),
        Parameter(7, "shoulder_pitch", 60, 175),
        Parameter(7, "torso_pitch", -60, 0),
        Parameter(8, "duration_s", 0.3, 1.5),
        Parameter(8, "hip_pitch", -135, -90),
        Parameter(8, "knee", 120, 150),
        Parameter(8, "ankle_pitch", -60, -40),
        Parameter(8, "shoulder_pitch", -120, 60),
        Parameter(8, "torso_pitch", 0, 50),
        Parameter(9, "duration_s", 1.0, 3.0),
    ),
)

FACE_DOWN_STOOP = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 90, 0], "contacts": ["torso", *FEET]},
        {
            "name": "knees under the chest",
            "symmetric_deg": {"hip_pitch": -135, "knee": 150, "ankle_pitch": 0, "shoulder_pitch": 0},
            "torso_rpy_deg": [0, 110, 0],
            "contacts": ["torso", "head", "left_shank", "right_shank"],
        },
        {
            "name": "legs straight",
            "symmetric_deg": {"hip_pitch": -135, "knee": 0, "ankle_pitch": 15, "shoulder_pitch": -60},
            "torso_rpy_deg": [0, 120, 0],
            "contacts": ["head", *FEET],
        },
        {
            "name": "squat back onto the feet",
            "symmetric_deg": {"hip_pitch": -135, "knee": 90, "ankle_pitch": -45, "shoulder_pitch": -60},
            "torso_rpy_deg": [0, 90, 0],
            "contacts": FEET,
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        Parameter(1, "duration_s", 0.8, 2.0),
        Parameter(1, "shoulder_pitch", -60, 175),
        Parameter(1, "ankle_pitch", -60, 40),
        Parameter(2, "duration_s", 0.3, 1.2),
        Parameter(2, "hip_pitch", -135, -100),
        Parameter(2, "knee", 0, 60),
        Parameter(2, "ankle_pitch", -30, 40),
        Parameter(2, "shoulder_pitch", -120, 175),
        Parameter(2, "torso_pitch", 100, 160),
        Parameter(3, "duration_s", 0.3, 1.5),
        Parameter(3, "hip_pitch", -135, -90),
        Parameter(3, "knee", 60, 150),
        Parameter(3, "ankle_pitch", -60, -20),
        Parameter(3, "shoulder_pitch", -120, 175),
        Parameter(3, "torso_pitch", 40, 120),
        Parameter(4, "duration_s", 1.0, 3.0),
    ),
)

FACE_DOWN_WALK_IN = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 90, 0], "contacts": ["torso", *FEET]},
        {
            "name": "knees under the chest",
            "symmetric_deg": {"hip_pitch": -135, "knee": 150, "ankle_pitch": 0, "shoulder_pitch": 0},
            "torso_rpy_deg": [0, 110, 0],
            "contacts": ["torso", "head", "left_shank", "right_shank"],
        },
        {
            "name": "pike",
            "symmetric_deg": {"hip_pitch": -135, "knee": 0, "ankle_pitch": 15, "shoulder_pitch": -90},
            "torso_rpy_deg": [0, 150, 0],
            "contacts": ["head", "left_arm", "right_arm", *FEET],
        },
        {
            "name": "left foot up and in",
            "joints_deg": {"left_hip_pitch": -135, "left_knee": 90, "left_ankle_pitch": 0},
            "contacts": ["head", "left_arm", "right_arm", "right_foot"],
        },
        {
            "name": "left foot down",
            "joints_deg": {"left_hip_pitch": -135, "left_knee": 20, "left_ankle_pitch": 15},
            "contacts": ["head", "left_arm", "right_arm", *FEET],
        },
        {
            "name": "right foot up and in",
            "joints_deg": {"right_hip_pitch": -135, "right_knee": 90, "right_ankle_pitch": 0},
            "contacts": ["head", "left_arm", "right_arm", "left_foot"],
        },
        {
            "name": "right foot down",
            "joints_deg": {"right_hip_pitch": -135, "right_knee": 20, "right_ankle_pitch": 15},
            "contacts": ["head", "left_arm", "right_arm", *FEET],
        },
        {
            "name": "stoop",
            "symmetric_deg": {"hip_pitch": -135, "knee": 0, "ankle_pitch": 15, "shoulder_pitch": -100},
            "torso_rpy_deg": [0, 120, 0],
            "contacts": ["left_arm", "right_arm", *FEET],
        },
        {**STANDING, "tips": True},
    ),
    parameters=(
        *segment(1, (0.8, 2.0), shoulder_pitch=(-120, 175), ankle_pitch=(-60, 40)),
        *segment(
            2,
            (0.4, 1.5),
            hip_pitch=(-135, -100),
            knee=(0, 60),
            ankle_pitch=(-40, 40),
            shoulder_pitch=(-120, 175),
            torso_pitch=(110, 170),
        ),
        *segment(3, (0.3, 1.2), left_knee=(30, 150), left_ankle_pitch=(-60, 40)),
        *segment(4, (0.3, 1.2), left_knee=(0, 90), left_ankle_pitch=(-60, 40)),
        *segment(5, (0.3, 1.2), right_knee=(30, 150), right_ankle_pitch=(-60, 40)),
        *segment(6, (0.3, 1.2), right_knee=(0, 90), right_ankle_pitch=(-60, 40)),
        *segment(
            7,
            (0.4, 2.0),
            knee=(0, 60),
            ankle_pitch=(-40, 40),
            shoulder_pitch=(-120, 175),
            torso_pitch=(90, 150),
        ),
        *segment(8, (0.8, 3.0)),
    ),
)
"""Face down: pike on the head and hands, then walk the feet in one at a time (each foot lifted while
the head, hands and the other foot carry), into the stoop, and lift the torso over the feet."""

FACE_DOWN_ROCK = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 90, 0], "contacts": ["torso", *FEET]},
        {
            "name": "knees under the chest",
            "symmetric_deg": {"hip_pitch": -135, "knee": 150, "ankle_pitch": -30, "shoulder_pitch": -90},
            "torso_rpy_deg": [0, 110, 0],
            "contacts": ["torso", "head", "left_shank", "right_shank"],
        },
        {
            "name": "push back",
            "symmetric_deg": {"hip_pitch": -120, "knee": 150, "ankle_pitch": -60, "shoulder_pitch": -60},
            "torso_rpy_deg": [0, 90, 0],
            "contacts": ["left_arm", "right_arm", "left_shank", "right_shank", *FEET],
        },
        {
            "name": "throw the torso up, onto the feet",
            "symmetric_deg": {"hip_pitch": -110, "knee": 150, "ankle_pitch": -60, "shoulder_pitch": 60},
            "torso_rpy_deg": [0, 40, 0],
            "contacts": FEET,
            "tips": True,
        },
        {
            "name": "squat",
            "symmetric_deg": {"hip_pitch": -110, "knee": 140, "ankle_pitch": -55, "shoulder_pitch": -60},
            "torso_rpy_deg": [0, 30, 0],
            "contacts": FEET,
        },
        STANDING,
    ),
    parameters=(
        *segment(1, (0.8, 2.0), shoulder_pitch=(-120, 175), ankle_pitch=(-60, 40), torso_pitch=(90, 130)),
        *segment(
            2,
            (0.3, 1.5),
            hip_pitch=(-135, -60),
            knee=(90, 150),
            ankle_pitch=(-60, 40),
            shoulder_pitch=(-120, 175),
            torso_pitch=(40, 120),
        ),
        *segment(
            3,
            (0.15, 1.0),
            hip_pitch=(-135, -30),
            knee=(90, 150),
            ankle_pitch=(-60, 20),
            shoulder_pitch=(-120, 175),
            torso_pitch=(0, 90),
        ),
        *segment(
            4,
            (0.2, 1.5),
            hip_pitch=(-135, -60),
            knee=(90, 150),
            ankle_pitch=(-60, -20),
            shoulder_pitch=(-120, 120),
            torso_pitch=(0, 60),
        ),
        *segment(5, (0.8, 3.0)),
    ),
)
"""Face down: knees under the chest, push back onto the shins and feet, then throw the torso up and
back (hips and arms) so that the momentum carries the CoM back over the feet into a squat."""

FACE_DOWN_KNEEL = Template(
    name="getup_face_down",
    starts_from="face_down",
    start="FACE_DOWN",
    keyframes=(
        {"name": "lying", "torso_rpy_deg": [0, 90, 0], "contacts": ["torso", *FEET]},
        {
            "name": "knees under the chest",
            "symmetric_deg": {"hip_pitch": -135, "knee": 150, "ankle_pitch": -25, "shoulder_pitch": 20},
            "torso_rpy_deg": [0, 115, 0],
            "contacts": ["torso", "head", "left_shank", "right_shank"],
        },
        {
            "name": "sit back on the heels",
            "symmetric_deg": {"hip_pitch": -85, "knee": 150, "ankle_pitch": 15, "shoulder_pitch": 120},
            "torso_rpy_deg": [0, 40, 0],
            "contacts": ["left_shank", "right_shank", *FEET],
        },
        {
            "name": "lean back onto the toes",
            "symmetric_deg": {"hip_pitch": -60, "knee": 140, "ankle_pitch": 0, "shoulder_pitch": 0},
            "torso_rpy_deg": [0, 10, 0],
            "contacts": FEET,
            "tips": True,
        },
        {
            "name": "squat",
            "symmetric_deg": {"hip_pitch": -100, "knee": 130, "ankle_pitch": -50, "shoulder_pitch": -60},
            "torso_rpy_deg": [0, 20, 0],
            "contacts": FEET,
            "tips": True,
        },
        STANDING,
    ),
    parameters=(
        *segment(1, (1.2, 2.0), shoulder_pitch=(-40, 80), ankle_pitch=(-50, 10)),
        *segment(
            2,
            (0.6, 1.6),
            hip_pitch=(-100, -60),
            ankle_pitch=(-20, 44),
            shoulder_pitch=(40, 175),
            torso_pitch=(20, 70),
        ),
        *segment(
            3,
            (0.2, 1.5),
            hip_pitch=(-100, 0),
            knee=(100, 150),
            ankle_pitch=(-60, 44),
            shoulder_pitch=(-120, 175),
            torso_pitch=(-30, 50),
        ),
        *segment(
            4,
            (0.2, 1.5),
            hip_pitch=(-135, -40),
            knee=(90, 150),
            ankle_pitch=(-60, 0),
            shoulder_pitch=(-120, 120),
            torso_pitch=(-10, 60),
        ),
        *segment(5, (0.8, 3.0)),
    ),
)
"""Face down: knees under the chest, sit back upright on the heels (the torso up, shins and feet on the
floor), lean back until the weight is on the toes and the knees lift, then squat onto flat feet."""

FACE_UP_THROW = Template(
    name="getup_face_up",
    starts_from="face_up",
    start="FACE_UP",
    keyframes=FACE_UP_CRAB.keyframes,
    parameters=(
        *segment(1, (0.6, 1.8)),
        *segment(3, (0.6, 1.8), knee=(90, 150), ankle_pitch=(-60, -20)),
        *segment(
            5,
            (0.8, 2.0),
            hip_pitch=(-20, 30),
            knee=(90, 150),
            shoulder_pitch=(40, 120),
            torso_pitch=(-90, -40),
        ),
        *segment(
            6,
            (0.2, 1.5),
            hip_pitch=(-80, 30),
            knee=(110, 150),
            ankle_pitch=(-60, -30),
            shoulder_pitch=(40, 175),
            torso_pitch=(-70, 0),
        ),
        *segment(
            7,
            (0.15, 1.0),
            hip_pitch=(-135, -20),
            knee=(110, 150),
            ankle_pitch=(-60, -30),
            shoulder_pitch=(-120, 175),
            torso_pitch=(-40, 40),
        ),
        *segment(
            8,
            (0.15, 1.5),
            hip_pitch=(-135, -60),
            knee=(100, 150),
            ankle_pitch=(-60, -30),
            shoulder_pitch=(-120, 120),
            torso_pitch=(0, 60),
        ),
        *segment(9, (0.8, 3.0)),
    ),
)
"""Face up through the crab, with fast pushes: the throw of the torso and arms forward from the crab is
what should carry the CoM over the heels."""

TEMPLATES = {
    "face_up": FACE_UP,
    "face_up_crab": FACE_UP_CRAB,
    "face_down": FACE_DOWN,
    "face_down_pike": FACE_DOWN_PIKE,
    "face_down_stoop": FACE_DOWN_STOOP,
    "face_down_walk_in": FACE_DOWN_WALK_IN,
    "face_down_rock": FACE_DOWN_ROCK,
    "face_down_kneel": FACE_DOWN_KNEEL,
    "face_up_throw": FACE_UP_THROW,
}


SPEED_SHARE = 0.98
"""Segments last at least long enough that the eq. (2) profile's peak speed, 2 Δq / T, stays within this
share of every joint's speed limit."""


def keyframe_yaml(template: Template, x: np.ndarray) -> str:
    """The keyframe file of `template` filled with parameters `x` (YAML text; JSON is YAML), each segment
    lengthened where its joints would exceed `SPEED_SHARE` of their speed limits."""
    from gaitlab.motion.load import load_motion

    text = _filled(template, x, {})
    motion = load_motion(Path(f"{template.name}.yaml"), text.encode())
    speeds = np.array(_robot_of(motion.robot_name).limits.velocity_rad_s)
    longer = {}
    for k in range(1, len(motion.keyframes)):
        move = np.abs(motion.keyframes[k].q_rad - motion.keyframes[k - 1].q_rad)
        shortest = float(np.max(2 * move / (SPEED_SHARE * speeds)))
        if motion.keyframes[k].duration_s < shortest:
            longer[k] = math.ceil(shortest * 1000) / 1000
    return _filled(template, x, longer) if longer else text


def _robot_of(name: str) -> Robot:
    from gaitlab.phases.load import _robot

    return _robot(name)


def _filled(template: Template, x: np.ndarray, durations_s: dict[int, float]) -> str:
    """`template` filled with `x`, the segments in `durations_s` (keyframe index → [s]) set to those."""
    import json

    frames = [json.loads(json.dumps(frame)) for frame in template.keyframes]
    for frame in frames[1:]:
        frame.setdefault("duration_s", 1.0)
    for parameter, value in zip(template.parameters, x, strict=True):
        frame = frames[parameter.keyframe]
        if parameter.what == "duration_s":
            frame["duration_s"] = round(float(value), 3)
        elif parameter.what == "torso_pitch":
            frame["torso_rpy_deg"] = [0, round(float(value), 1), 0]
        elif parameter.what.startswith(("left_", "right_")):
            frame.setdefault("joints_deg", {})[parameter.what] = round(float(value), 2)
        else:
            frame.setdefault("symmetric_deg", {})[parameter.what] = round(float(value), 2)
    for k, duration in durations_s.items():
        frames[k]["duration_s"] = duration
    document = {
        "robot": "tulip",
        "motion": "keyframes",
        "name": template.name,
        "description": f"Get up from lying {template.starts_from.replace('_', ' ')} "
        "(generated by gaitlab getup-search).",
        "starts_from": template.starts_from,
        "keyframes": frames,
    }
    return json.dumps(document, indent=1)


ASKED_WEIGHT = 0.05
"""Cost of each motor limit the PD + feed-forward asks beyond 1 (the guard saturates what is sent)."""


@dataclass(frozen=True)
class Evaluation:
    """What one parameter vector did: cost and the figures it is made of."""

    cost: float
    stood: int
    trials: int
    time_s: float
    torque_asked_ratio: float
    why: str


def search_table(template: Template, x: np.ndarray) -> tuple[JointTable, Robot]:
    """`template` at `x` tabulated without torques (PD alone: 0.3 s instead of 17 s for the contact
    inverse dynamics) and validated as the runtime validates it (`InputError` when refused)."""
    from gaitlab.motion.checks import motion_checks
    from gaitlab.motion.load import load_motion
    from gaitlab.motion.table import build_motion_table
    from runtime.table_validation import validate_table

    source = Path(f"{template.name}.yaml")
    motion = load_motion(source, keyframe_yaml(template, x).encode())
    analysis = _without_contacts(motion)
    table = build_motion_table(analysis, motion_checks(analysis), analysis.contact)
    validate_table(table, analysis.robot, source, analysis.robot.control_period_s)
    return table, analysis.robot


def _trial_cost(
    stood: bool, time_s: float | None, time_limit_s: float, tilt_rad: float, progress: float
) -> float:
    """One trial's cost: its time / `time_limit_s` if it stood, else 10 + final tilt / π + the share of
    the table not reached."""
    if stood and time_s is not None:
        return time_s / time_limit_s
    return 10.0 + tilt_rad / math.pi + 1.0 - progress


def _refused(error: InputError, trials: int) -> Evaluation:
    return Evaluation(100.0, 0, trials, math.nan, math.nan, str(error).splitlines()[0][:120])


def evaluate(template: Template, x: np.ndarray, seeds: list[int], time_limit_s: float) -> Evaluation:
    """`search_table` at `x` played through the on-board sequence (`runtime.sim.getup_run.get_up`),
    one trial per seed from `template.start`; cost: the sum of `_trial_cost`, plus `ASKED_WEIGHT` per
    motor limit asked beyond 1; 100 when the runtime refuses the table."""
    from runtime.getup import GetUp
    from runtime.player import Player
    from runtime.sim.getup_run import LyingStart, get_up, lay_down
    from runtime.sim.mujoco_backend import MujocoSim

    try:
        table, robot = search_table(template, x)
    except InputError as error:
        return _refused(error, len(seeds))
    cost, stood, times, asked, why = 0.0, 0, [], 0.0, ""
    for seed in seeds:
        sim = MujocoSim(robot)
        player = Player(robot, sim)
        state = lay_down(sim, LyingStart[template.start], np.random.default_rng(seed))
        sequence = GetUp(max_failures=1)
        sequence.fell(state.time_s, "laid down")
        run = get_up(sim, player, {template.name: table}, state, sequence, time_limit_s)
        asked = max(asked, run.torque_asked_peak_ratio)
        progress = _progress(run, float(table.metadata["duration_s"]))
        cost += _trial_cost(run.stood, run.time_to_stand_s, time_limit_s, run.final_tilt_rad, progress)
        if run.stood and run.time_to_stand_s is not None:
            stood += 1
            times.append(run.time_to_stand_s)
        else:
            failed = [e for e in run.events if e.what == "get_up_failed"]
            why = failed[-1].detail if failed else run.why
    cost += ASKED_WEIGHT * max(asked - 1.0, 0.0)
    return Evaluation(cost, stood, len(seeds), float(np.mean(times)) if times else math.nan, asked, why)


def evaluate_fast(
    template: Template, x: np.ndarray, poses: list[LyingPose], time_limit_s: float, model: ServoModel
) -> Evaluation:
    """`evaluate` on the fast path (`runtime.sim.getup_rollout.rollouts` on the servo `model`, from lying
    `poses` made once): the same cost; a table longer than `time_limit_s` counts as not standing."""
    from runtime.sim.getup_rollout import rollouts

    try:
        table, robot = search_table(template, x)
    except InputError as error:
        return _refused(error, len(poses))
    outcomes = rollouts(robot, model, table, poses)
    cost, times, why = 0.0, [], ""
    for outcome in outcomes:
        in_time = (
            outcome.stood and outcome.time_to_stand_s is not None and outcome.time_to_stand_s <= time_limit_s
        )
        cost += _trial_cost(
            in_time, outcome.time_to_stand_s, time_limit_s, outcome.final_tilt_rad, outcome.progress
        )
        if in_time and outcome.time_to_stand_s is not None:
            times.append(outcome.time_to_stand_s)
        elif outcome.fell_at_s is not None:
            why = f"fell at {outcome.fell_at_s:.2f} s (torso tilt {math.degrees(outcome.final_tilt_rad):.0f} deg)"
        else:
            why = f"not upright at the end (torso tilt {math.degrees(outcome.final_tilt_rad):.0f} deg)"
    asked = max(outcome.torque_asked_peak_ratio for outcome in outcomes)
    cost += ASKED_WEIGHT * max(asked - 1.0, 0.0)
    return Evaluation(cost, len(times), len(poses), float(np.mean(times)) if times else math.nan, asked, why)


def _without_contacts(motion: Motion) -> MotionAnalysis:
    """`motion` sampled at its robot's control rate with zero contact torques and forces (PD alone)."""
    from gaitlab.motion.checks import MotionAnalysis
    from gaitlab.motion.contact_dynamics import ContactTorques
    from gaitlab.motion.sample import sample_motion

    robot = _robot_of(motion.robot_name)
    samples = sample_motion(motion, 1.0 / robot.control_period_s)
    n = len(samples.time_s)
    zero = ContactTorques(
        tau_Nm=np.zeros((n, robot.nq)),
        force_feet_in_world_N=np.zeros((n, 2, 3)),
        cop_feet_in_world_m=np.zeros((n, 2, 3)),
        total_force_N=np.zeros(n),
        residual=np.zeros((n, 6)),
        points=[((), np.zeros((0, 3)), np.zeros((0, 3)))] * n,
        contact_gap_m=np.zeros(n),
        below_ground_m=np.zeros(n),
    )
    return MotionAnalysis(motion, robot, samples, zero)


def _progress(run: GetUpRun, duration_s: float) -> float:
    """How far into the get-up table [0, 1] the run came before it failed."""
    from runtime.sim.getup_run import GET_UP_RAMP_S

    started = [e.time_s for e in run.events if e.what == "getting_up"]
    ended = [e.time_s for e in run.events if e.what == "get_up_failed"]
    if not started or not ended:
        return 0.0
    return min(max((ended[-1] - started[-1] - GET_UP_RAMP_S) / duration_s, 0.0), 1.0)


SMOOTHING = 0.5
"""Share of the elite's spread in the next round's; the rest is the previous round's."""


def cross_entropy(
    template: Template,
    cost: Callable[[np.ndarray], Evaluation],
    rounds: int,
    population: int,
    elite: int,
    rng: np.random.Generator,
    report: Callable[[int, np.ndarray, Evaluation], None],
) -> tuple[np.ndarray, Evaluation]:
    """Cross-entropy search: sample `population` around the mean, refit mean and spread to the best
    `elite` (the spread smoothed by `SMOOTHING` against its collapse); returns the best parameters seen and their evaluation."""
    mean, spread = template.middle(), template.spread()
    best_x, best = mean, cost(mean)
    report(0, mean, best)
    for r in range(1, rounds + 1):
        xs = [template.clip(mean + spread * rng.standard_normal(len(mean))) for _ in range(population)]
        found = [cost(x) for x in xs]
        for x, e in zip(xs, found, strict=True):
            report(r, x, e)
            if e.cost < best.cost:
                best_x, best = x, e
        order = np.argsort([e.cost for e in found])[:elite]
        chosen = np.array([xs[i] for i in order])
        mean = chosen.mean(axis=0)
        spread = np.maximum(
            SMOOTHING * chosen.std(axis=0) + (1 - SMOOTHING) * spread, 0.05 * template.spread()
        )
    return best_x, best
