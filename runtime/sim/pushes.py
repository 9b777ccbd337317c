"""Random pushes that topple the robot in a soccer episode (`gaitlab episodes --push`), and getting up
from the fall so that the episode goes on.

`RandomPushes.apply` is called every control period while a table plays: at random times it pushes
the torso horizontally, in a random direction, hard enough to topple a walking TULip. `EpisodeGetUp`
runs the on-board get-up sequence (`runtime.getup`, `runtime.sim.getup_run.get_up`) after a fall; the
episode continues from the standing posture when it stands, and ends as "fell" when it gives up.
Every push and every step of the get-up is an `EpisodeEvent`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from runtime.backend import RobotState
from runtime.getup import GetUp
from runtime.player import Player
from runtime.sim.getup_run import GetUpRun, get_up
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable

PUSH_FORCE_N = (250.0, 400.0)
"""Range of a push's horizontal force on the torso [N] (uniform)."""
PUSH_DURATION_S = 0.2
"""How long a push lasts [s]: 250 N for 0.2 s gives a 30 kg robot 1.7 m/s, beyond any step's reach."""
PUSH_INTERVAL_S = (8.0, 20.0)
"""Time from the start, or from the end of the previous push, to the next one [s] (uniform)."""
GET_UP_TIME_LIMIT_S = 30.0
"""Longest a get-up may take in an episode before it counts as given up [s]."""


@dataclass(frozen=True)
class EpisodeEvent:
    """Something that happened to the robot at `time_s` [s]: a push, or a step of getting up."""

    time_s: float
    what: str
    detail: str


@dataclass
class RandomPushes:
    """Pushes at random times on the torso of a robot in MuJoCo."""

    sim: MujocoSim
    rng: np.random.Generator
    next_s: float = field(init=False)
    _until_s: float = field(default=-math.inf, init=False)
    _force_N: np.ndarray = field(default_factory=lambda: np.zeros(3), init=False)

    def __post_init__(self) -> None:
        self.next_s = float(self.rng.uniform(*PUSH_INTERVAL_S))

    def apply(self, time_s: float) -> EpisodeEvent | None:
        """Apply (or end) a push at robot time `time_s` [s]; the event when one starts."""
        body = self.sim.torso_body
        if time_s < self._until_s:
            self.sim.data.xfrc_applied[body, :3] = self._force_N
            return None
        self.sim.data.xfrc_applied[body, :3] = 0.0
        if time_s < self.next_s:
            return None
        force = float(self.rng.uniform(*PUSH_FORCE_N))
        direction = float(self.rng.uniform(-math.pi, math.pi))
        self._force_N = force * np.array([math.cos(direction), math.sin(direction), 0.0])
        self._until_s = time_s + PUSH_DURATION_S
        self.next_s = self._until_s + float(self.rng.uniform(*PUSH_INTERVAL_S))
        self.sim.data.xfrc_applied[body, :3] = self._force_N
        return EpisodeEvent(
            time_s,
            "push",
            f"{force:.0f} N for {PUSH_DURATION_S} s towards {math.degrees(direction):+.0f} deg (world)",
        )

    def stop(self) -> None:
        """End any push now (the robot fell)."""
        self._until_s = -math.inf
        self.sim.data.xfrc_applied[self.sim.torso_body, :3] = 0.0


@dataclass
class EpisodeGetUp:
    """Getting up after falls in an episode, with the get-up tables the runtime accepted."""

    sim: MujocoSim
    player: Player
    tables: Mapping[str, JointTable]
    events: list[EpisodeEvent] = field(default_factory=list)
    runs: list[GetUpRun] = field(default_factory=list)

    def after_fall(self, state: RobotState, detail: str) -> tuple[bool, RobotState]:
        """Run the sequence from a fall at `state`: whether the robot stands again, and its state."""
        sequence = GetUp()
        sequence.fell(state.time_s, detail)
        run = get_up(self.sim, self.player, self.tables, state, sequence, GET_UP_TIME_LIMIT_S)
        self.runs.append(run)
        self.events.extend(EpisodeEvent(e.time_s, e.what, e.detail) for e in run.events)
        return run.stood, run.last_state
