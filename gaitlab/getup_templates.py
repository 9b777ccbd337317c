"""The get-up search's templates (`gaitlab getup-search --motion`, docs/getup.md): keyframe motions with
holes, each hole a searched number (a segment's duration [s], a joint angle or the planned torso pitch
[deg]) with its range inside the joint limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
LYING_FACE_DOWN = {"name": "lying", "torso_rpy_deg": [0, 90, 0], "contacts": ["torso", *FEET]}
"""The first keyframe of the face-down templates from the stoop on (the search copies keyframes)."""
KNEES_UNDER_THE_CHEST = {
    "name": "knees under the chest",
    "symmetric_deg": {"hip_pitch": -135, "knee": 150, "ankle_pitch": 0, "shoulder_pitch": 0},
    "torso_rpy_deg": [0, 110, 0],
    "contacts": ["torso", "head", "left_shank", "right_shank"],
}
"""The tuck the stoop and the walk-in start from."""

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
        LYING_FACE_DOWN,
        KNEES_UNDER_THE_CHEST,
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
        LYING_FACE_DOWN,
        KNEES_UNDER_THE_CHEST,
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
        LYING_FACE_DOWN,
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
        LYING_FACE_DOWN,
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
