"""Getting up after a fall, on board: the supervisor's sequence from a fall to the standing posture.

    fall detected → damping → lying still → which side is down (IMU) → [roll table] → get-up table
    → standing posture → the player may continue

`GetUp` decides; it moves nothing. The caller (the robot's main loop, or `runtime.sim.getup_run` in
simulation) sends damping while `step` is `DAMPING`, plays `tables_to_play()` when it is `GETTING_UP`,
and reports back with `fell`, `tick` and `table_done`. From a side the roll table plays first; the
robot then settles and its side is read again. A fall while getting up (or a get-up that does not end
upright) goes back to damping and the sequence starts again, until `max_failures`; then it gives up
(`GAVE_UP`: damping stays, a human must help). Every transition is a `GetUpEvent` in `events`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from runtime.maths.profile import cosine_profile
from runtime.maths.rotations import rotation_of_quat_wxyz, rpy_to_matrix, tilt_of_quat_wxyz

STILL_RATE_RAD_S = 0.15
"""The body counts as still while the gyro's norm stays below this [rad/s]..."""
STILL_FOR_S = 0.5
"""...for this long [s]."""
LYING_AXIS_COS = 0.6
"""A torso axis counts as pointing down when its cosine with the world's −z exceeds this (53°)."""
UPRIGHT_TILT_RAD = 0.35
"""After the get-up table the torso must be within this tilt of vertical to count as standing [rad]."""
MAX_ATTEMPTS = 3
"""Failed get-up tables (a fall, or not upright at the end) after one fall before giving up."""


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
"""The get-up table for each lying side."""
TABLES = (ROLL_TABLE, *GET_UP_TABLES.values())
"""Every table the sequence may ask for."""


def table_for(side: Lying) -> str:
    """The table to play when lying on `side`: from a side, roll onto the front first."""
    return GET_UP_TABLES.get(side, ROLL_TABLE)


def planned_torso_tilt_rad(phases: list[dict[str, object]], time_s: float) -> float:
    """The torso's planned tilt from vertical [rad] at `time_s` [s] of a keyframe table, from its
    metadata's `phases` (each keyframe's `torso_rpy_deg`, `start_s`, `duration_s`; eq. 2 between them)."""
    previous = np.radians(np.asarray(phases[0]["torso_rpy_deg"], dtype=float))
    rpy = previous
    for phase in phases[1:]:
        target = np.radians(np.asarray(phase["torso_rpy_deg"], dtype=float))
        start, duration = float(phase["start_s"]), float(phase["duration_s"])  # type: ignore[arg-type]
        tau = float(np.clip((time_s - start) / duration, 0.0, 1.0)) if duration > 0 else 1.0
        rpy = previous + cosine_profile(np.array(tau))[0] * (target - previous)
        if time_s <= start + duration:
            break
        previous = target
    return float(np.arccos(np.clip(rpy_to_matrix(rpy)[2, 2], -1.0, 1.0)))


@dataclass
class GetUp:
    """The get-up sequence's state; feed it the IMU every control period with `tick`."""

    max_failures: int = MAX_ATTEMPTS
    step: Step = Step.STANDING
    failures: int = 0
    """Get-up tables that ended in a fall or not upright since the robot last stood."""
    lying: Lying | None = None
    events: list[GetUpEvent] = field(default_factory=list)
    table: str | None = None
    """The table being played (while `GETTING_UP`)."""
    _still_since_s: float | None = None

    def _log(self, what: str, time_s: float, detail: str = "") -> None:
        self.events.append(GetUpEvent(what, time_s, detail))

    def _damp(self, time_s: float, detail: str) -> None:
        self.step, self.table, self._still_since_s = Step.DAMPING, None, None
        self._log("damping", time_s, detail)

    def _failed(self, time_s: float, detail: str) -> None:
        self.failures += 1
        self._log(
            "get_up_failed",
            time_s,
            f"{self.table}: {detail} (failure {self.failures} of {self.max_failures})",
        )
        if self.failures >= self.max_failures:
            self.step, self.table = Step.GAVE_UP, None
            self._log("gave_up", time_s, f"{self.failures} failed get-ups: damping until a human helps")
            return
        self._damp(time_s, "every joint damped until the body is still, then try again")

    def fell(self, time_s: float, detail: str) -> None:
        """The supervisor detected a fall (standing, or while getting up): damping."""
        if self.step is Step.STANDING:
            self.failures = 0
            self._log("fell", time_s, detail)
            self._damp(time_s, "every joint damped until the body is still")
        elif self.step is Step.GETTING_UP:
            self._failed(time_s, f"fell while getting up: {detail}")

    def tick(self, time_s: float, quat_torso_to_world_wxyz: np.ndarray, gyro_rad_s: np.ndarray) -> None:
        """One control period of IMU data: while damping, wait until still, then choose the table."""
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
            tilt = tilt_of_quat_wxyz(quat_torso_to_world_wxyz)
            if tilt <= UPRIGHT_TILT_RAD:
                self.step = Step.STANDING
                self._log("standing", time_s, f"upright again (torso tilt {np.degrees(tilt):.0f} deg)")
                self._log("player_may_continue", time_s)
                return
            self.step = Step.GAVE_UP
            self._log(
                "gave_up", time_s, f"no side is down (torso tilt {np.degrees(tilt):.0f} deg): no table fits"
            )
            return
        self.lying, self.table, self.step = side, table_for(side), Step.GETTING_UP
        self._log("side_down", time_s, side.value)
        self._log("getting_up", time_s, f"playing {self.table}")

    def table_refused(self, time_s: float, why: str) -> None:
        """The table chosen is not on board or was refused at start-up: nothing to play, give up."""
        if self.step is Step.GETTING_UP:
            self._log("gave_up", time_s, f"no usable table {self.table}: {why}")
            self.step, self.table = Step.GAVE_UP, None

    def tables_to_play(self) -> list[str]:
        """The table to play now (empty unless `GETTING_UP`)."""
        return [self.table] if self.step is Step.GETTING_UP and self.table is not None else []

    def table_done(self, time_s: float, quat_torso_to_world_wxyz: np.ndarray) -> None:
        """The table has been played to its end: after a roll, settle and look again; after a get-up,
        standing if the torso is upright, else a failure."""
        if self.step is not Step.GETTING_UP:
            return
        if self.table == ROLL_TABLE:
            side = lying_side(quat_torso_to_world_wxyz)
            if side in GET_UP_TABLES:
                self._log("rolled", time_s, f"onto {side.value}")
                self._damp(time_s, "settling after the roll")
            else:
                self._failed(
                    time_s, f"the roll ended {side.value if side else 'upright'}, not face down or up"
                )
            return
        tilt = tilt_of_quat_wxyz(quat_torso_to_world_wxyz)
        if tilt > UPRIGHT_TILT_RAD:
            self._failed(time_s, f"not upright at the end (torso tilt {np.degrees(tilt):.0f} deg)")
            return
        self.step, self.table, self.failures = Step.STANDING, None, 0
        self._log("standing", time_s, f"standing posture (torso tilt {np.degrees(tilt):.0f} deg)")
        self._log("player_may_continue", time_s)
