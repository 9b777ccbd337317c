"""Getting up after a fall, on board: the supervisor's sequence from a fall to the standing posture.

    fall detected → damping → lying still → which side is down (IMU) → [roll table] → get-up table
    → standing posture → the player may continue

`GetUp` decides; it moves nothing. The caller (the robot's main loop, or `runtime.sim.getup_run` in
simulation) sends damping while `step` is `DAMPING`, plays `tables_to_play()` when it is `GETTING_UP`,
and reports back with `fell`, `tick` and `table_done`. A fall while getting up goes back to damping
and the sequence starts again, at most `max_attempts` times; then it gives up (`GAVE_UP`: damping
stays, a human must help). Every transition is a `GetUpEvent` in `events`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from runtime.maths.rotations import rotation_of_quat_wxyz, tilt_of_quat_wxyz

STILL_RATE_RAD_S = 0.15
"""The body counts as still while the gyro's norm stays below this [rad/s]..."""
STILL_FOR_S = 0.5
"""...for this long [s]."""
LYING_AXIS_COS = 0.6
"""A torso axis counts as pointing down when its cosine with the world's −z exceeds this (53°)."""
UPRIGHT_TILT_RAD = 0.35
"""After the get-up table the torso must be within this tilt of vertical to count as standing [rad]."""
MAX_ATTEMPTS = 3
"""Get-up attempts after one fall before giving up."""


class Lying(enum.Enum):
    """Which side of the torso is down."""

    FACE_DOWN = "face_down"
    FACE_UP = "face_up"
    LEFT_SIDE = "left_side"
    RIGHT_SIDE = "right_side"


class Step(enum.Enum):
    """Where the sequence is."""

    STANDING = "standing"
    """The player may play tables."""
    DAMPING = "damping"
    """Fallen: every joint damped until the body is still."""
    GETTING_UP = "getting_up"
    """Playing the roll and get-up tables."""
    GAVE_UP = "gave_up"
    """`max_attempts` failed: damping until a human resets the robot."""


@dataclass(frozen=True)
class GetUpEvent:
    """One step of the sequence at robot time `time_s` [s]: what happened and why."""

    what: str
    time_s: float
    detail: str


def lying_side(quat_torso_to_world_wxyz: np.ndarray) -> Lying | None:
    """Which side of the torso is down, from the IMU's orientation; None while the torso is upright or
    no torso axis points down clearly (on its head, sitting)."""
    rotation = rotation_of_quat_wxyz(quat_torso_to_world_wxyz)
    down = -rotation[2]  # the world's −z in torso axes: row 2 of R is world z in torso coordinates
    choices = (
        (down[0], Lying.FACE_DOWN),
        (-down[0], Lying.FACE_UP),
        (down[1], Lying.LEFT_SIDE),
        (-down[1], Lying.RIGHT_SIDE),
    )
    cosine, side = max(choices, key=lambda choice: choice[0])
    return side if cosine > LYING_AXIS_COS else None


ROLL_TABLE = "roll_side_to_front"
"""The table that rolls the robot from either side onto its front (arms and legs swing forward)."""
GET_UP_TABLES = {Lying.FACE_DOWN: "getup_face_down", Lying.FACE_UP: "getup_face_up"}
"""The get-up table for each lying side (gaits/<robot>/getup/)."""


def tables_for(side: Lying) -> list[str]:
    """The tables that stand the robot up from `side`: from a side, roll onto the front first."""
    if side in GET_UP_TABLES:
        return [GET_UP_TABLES[side]]
    return [ROLL_TABLE, GET_UP_TABLES[Lying.FACE_DOWN]]


@dataclass
class GetUp:
    """The get-up sequence's state; feed it the IMU every control period with `tick`."""

    max_attempts: int = MAX_ATTEMPTS
    step: Step = Step.STANDING
    attempts: int = 0
    """Get-up attempts since the robot last stood."""
    lying: Lying | None = None
    events: list[GetUpEvent] = field(default_factory=list)
    _still_since_s: float | None = None
    _plan: list[str] = field(default_factory=list)

    def _log(self, what: str, time_s: float, detail: str) -> None:
        self.events.append(GetUpEvent(what, time_s, detail))

    def fell(self, time_s: float, detail: str) -> None:
        """The supervisor detected a fall (standing, or while getting up): damping."""
        if self.step in (Step.DAMPING, Step.GAVE_UP):
            return
        if self.step is Step.GETTING_UP and self.attempts >= self.max_attempts:
            self.step = Step.GAVE_UP
            self._log("gave_up", time_s, f"fell in attempt {self.attempts} of {self.max_attempts}: {detail}")
            return
        what = "fell_getting_up" if self.step is Step.GETTING_UP else "fell"
        self.step, self._still_since_s = Step.DAMPING, None
        self._log(what, time_s, detail)
        self._log("damping", time_s, "every joint damped until the body is still")

    def tick(self, time_s: float, quat_torso_to_world_wxyz: np.ndarray, gyro_rad_s: np.ndarray) -> None:
        """One control period of IMU data: while damping, wait until still, then choose the tables."""
        if self.step is not Step.DAMPING:
            return
        if float(np.linalg.norm(gyro_rad_s)) >= STILL_RATE_RAD_S:
            self._still_since_s = None
            return
        if self._still_since_s is None:
            self._still_since_s = time_s
        if time_s - self._still_since_s < STILL_FOR_S:
            return
        self._log("lying_still", time_s, f"gyro below {STILL_RATE_RAD_S} rad/s for {STILL_FOR_S} s")
        side = lying_side(quat_torso_to_world_wxyz)
        if side is None:
            tilt = np.degrees(tilt_of_quat_wxyz(quat_torso_to_world_wxyz))
            self.step = Step.GAVE_UP
            self._log(
                "gave_up", time_s, f"no side is down (torso tilt {tilt:.0f} deg): cannot choose a table"
            )
            return
        self.lying, self.attempts = side, self.attempts + 1
        self._plan = tables_for(side)
        self.step = Step.GETTING_UP
        self._log("side_down", time_s, side.value)
        self._log("getting_up", time_s, f"attempt {self.attempts}: {' then '.join(self._plan)}")

    def tables_to_play(self) -> list[str]:
        """The tables to play now, in order (empty unless `GETTING_UP`)."""
        return list(self._plan) if self.step is Step.GETTING_UP else []

    def table_done(self, time_s: float, quat_torso_to_world_wxyz: np.ndarray) -> None:
        """The get-up tables have been played to their end: standing if the torso is upright, else a fall."""
        if self.step is not Step.GETTING_UP:
            return
        tilt = tilt_of_quat_wxyz(quat_torso_to_world_wxyz)
        if tilt > UPRIGHT_TILT_RAD:
            self.fell(time_s, f"not upright after the get-up (torso tilt {np.degrees(tilt):.0f} deg)")
            return
        self.step, self._plan = Step.STANDING, []
        self._log("standing", time_s, f"standing posture after {self.attempts} attempt(s)")
        self.attempts = 0
        self._log("player_may_continue", time_s, "")
