"""Soccer episodes: the loop world model → strategy → table on the field, and its referee.

An `Episode` runs decisions until a goal, an own goal, a fall or the time limit. Each decision of the
`Strategy` (on a `Snapshot` of the world model) plays a joint table or only moves the head; the table's
`net_displacement` goes to the localization as odometry (or, with frames taken while it plays, its
planned motion part by part, `Episode.odometry`); then the robot observes the field and the referee
judges the ball. Two fidelities implement the hooks:

- `runtime.sim.kinematic_episode`: the true pose moves by table displacements plus noise, the detections
  are synthetic (fast: thousands of simulated seconds per wall second);
- `runtime.sim.simulated_episode`: the tables are played in MuJoCo with PD and gravity compensation, the
  ball is a simulated ball, and vision runs on frames rendered from the head camera.

Frames and units: field frame F and robot frame R as `runtime.soccer.localization`; lengths [m], angles
[rad], times [s].
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from runtime.errors import ConfigurationError
from runtime.soccer.decision import Decision, Snapshot, State, snapshot_from_world_model
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.primitive import Primitive
from runtime.soccer.strategy import Strategy
from runtime.soccer.strategy_parameters import StrategyParameters
from runtime.soccer.team_link import TeamLink
from runtime.soccer.team_play import Mate
from runtime.soccer.world_model import BallFilterParameters, WorldModel
from runtime.table import SUFFIX, read_table

Outcome = Literal["goal", "own_goal", "fell", "time_out"]

PLAY_AREA_GOAL_CLEARANCE_M = 0.2
"""The robot keeps its feet' midpoint this far inside the goal lines: off the posts and nets (in MuJoCo a
side step into a post felled the robot) [m]."""
PLAY_AREA_BORDER_CLEARANCE_M = 0.3
"""... and this far inside the carpet's edge beyond the touch lines [m]."""

STATIC_BALL = BallFilterParameters(
    acceleration_sigma_m_s2=1e-4,
    initial_velocity_sigma_m_s=1e-3,
    velocity_decay_s=1.0,
    position_diffusion_m2_s=0.05**2,
)
"""Ball filter of the episodes, where the robot sees the ball only between tables, seconds apart: a
ball that lies still unless pushed or kicked. Its velocity is small and dies out within seconds, so
that an unseen ball does not drift away (with the default constant-velocity model it wanders metres),
and its position spread grows by 5 cm per √s, so that the next detection of a ball the feet nudged
counts more than the old estimate (in a 5 s step the spread grows by 11 cm)."""


def field_strategy_parameters(
    field_description: FieldDescription, attacks_plus_x: bool = True
) -> StrategyParameters:
    """The strategy's goals and play area on the field: the aim half the goal's depth into the goal at
    +x (not on its line), the own goal's centre at −x, the play area `PLAY_AREA_*_CLEARANCE_M` inside
    the goal lines and the carpet's edge; with `attacks_plus_x` False the goals swap (the other side)."""
    referee = Referee.of(field_description)
    half = referee.half_length_m
    sign = 1.0 if attacks_plus_x else -1.0
    return StrategyParameters(
        goal_m=(sign * (half + field_description.goals.depth_m / 2), 0.0),
        own_goal_m=(-sign * half, 0.0),
        ball_radius_m=referee.ball_radius_m,
        play_area_half_m=(
            half - PLAY_AREA_GOAL_CLEARANCE_M,
            referee.half_width_m
            + field_description.dimensions.border_strip_width_m
            - PLAY_AREA_BORDER_CLEARANCE_M,
        ),
    )


def load_primitives(folder: Path | str, names: Sequence[str] | None = None) -> list[Primitive]:
    """`Primitive`s of the joint tables `*.table.npz` in `folder` (only `names` if given), named by file."""
    folder = Path(folder)
    found = {path.name[: -len(SUFFIX)]: path for path in sorted(folder.glob(f"*{SUFFIX}"))}
    chosen = list(found) if names is None else list(names)
    missing = [name for name in chosen if name not in found]
    if missing:
        raise ConfigurationError(f"no table for {', '.join(missing)} in {folder}")
    return [Primitive.from_metadata(name, read_table(found[name]).metadata) for name in chosen]


@dataclass(frozen=True)
class Referee:
    """Where the ball is, by the rules: in a goal (wholly over the goal line between the posts), out
    of the field (wholly over a line), or in play. Dimensions from the field description [m]."""

    half_length_m: float
    half_width_m: float
    goal_half_width_m: float
    ball_radius_m: float
    put_back_inside_m: float = 0.3
    """An out ball is put back this far inside the line it crossed."""

    @classmethod
    def of(cls, field_description: FieldDescription) -> Referee:
        return cls(
            field_description.dimensions.length_m / 2,
            field_description.dimensions.width_m / 2,
            field_description.goals.inner_width_m / 2,
            field_description.ball.diameter_m / 2,
        )

    def judge(self, ball_xy_m: np.ndarray) -> Literal["goal", "own_goal", "out"] | None:
        """The ball's state at (x, y) in F: "goal" (at +x), "own_goal" (at −x), "out", or None in play."""
        x, y = float(ball_xy_m[0]), float(ball_xy_m[1])
        over_goal_line = abs(x) > self.half_length_m + self.ball_radius_m
        if over_goal_line and abs(y) < self.goal_half_width_m - self.ball_radius_m:
            return "goal" if x > 0 else "own_goal"
        if over_goal_line or abs(y) > self.half_width_m + self.ball_radius_m:
            return "out"
        return None

    def put_back(self, ball_xy_m: np.ndarray) -> np.ndarray:
        """Where an out ball is put back in play: `put_back_inside_m` inside the field's lines."""
        limit = np.array([self.half_length_m, self.half_width_m]) - self.put_back_inside_m
        return np.clip(np.asarray(ball_xy_m, dtype=float)[:2], -limit, limit)


@dataclass(frozen=True)
class EpisodeStep:
    """One decision and the world right after it was carried out.

    Attributes:
        time_s: when the decision was taken [s].
        ended_s: when it had been carried out (and the robot had looked) [s].
        decision: the strategy's choice.
        robot_truth, robot_estimate: the true and the estimated pose after it, in F.
        ball_truth_m, ball_estimate_m: the ball (x, y) in F after it (estimate None if never seen).
    """

    time_s: float
    ended_s: float
    decision: Decision
    robot_truth: RobotPose
    robot_estimate: RobotPose
    ball_truth_m: np.ndarray
    ball_estimate_m: np.ndarray | None

    @property
    def position_error_m(self) -> float:
        """Distance between the estimated and the true position of R [m]."""
        estimate, truth = self.robot_estimate, self.robot_truth
        return math.hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m)

    @property
    def heading_error_rad(self) -> float:
        """|Estimated − true heading|, wrapped to [0, π] [rad]."""
        return abs(math.remainder(self.robot_estimate.yaw_rad - self.robot_truth.yaw_rad, math.tau))


@dataclass
class EpisodeResult:
    """One episode: its outcome, simulated time [s], tables played, kicks, and every step."""

    outcome: Outcome
    time_s: float
    tables: int
    kicks: int
    steps: list[EpisodeStep] = field(default_factory=list)
    final_ball_m: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @property
    def scored(self) -> bool:
        return self.outcome == "goal"

    @property
    def states(self) -> list[State]:
        return [step.decision.state for step in self.steps]


class Episode:
    """The decision loop; subclasses say how a table plays, how the head moves and what is seen."""

    def __init__(
        self,
        field_description: FieldDescription,
        primitives: Sequence[Primitive],
        world_model: WorldModel,
        role: Literal["attacker", "defender"] = "attacker",
    ):
        self.field = field_description
        self.referee = Referee.of(field_description)
        self.primitives: Mapping[str, Primitive] = {p.name: p for p in primitives}
        self.strategy = Strategy(primitives, role, field_strategy_parameters(field_description))
        self.world_model = world_model
        self.steps: list[EpisodeStep] = []
        self.tables_played = 0
        self.kicks_played = 0
        self.wall_s: dict[str, float] = {"strategy": 0.0, "tables": 0.0, "observe": 0.0}
        """Wall time spent per part of the loop [s]; a fidelity may add its own parts."""
        self.link: TeamLink | None = None
        """The robot's end of its team (its messages, role and team-mates), None alone."""
        self.obstacles: Callable[[], list[Mate]] = list
        """Robots of the other side to keep clear of, as the team knows them (`TeamLink.keep_clear`)."""

    def _timed(self, part: str, started: float) -> None:
        self.wall_s[part] = self.wall_s.get(part, 0.0) + time.perf_counter() - started

    # -- the hooks of a fidelity ----------------------------------------------------------------

    @property
    def time_s(self) -> float:
        """Simulated time since the start [s]."""
        raise NotImplementedError

    def truth(self) -> tuple[RobotPose, np.ndarray]:
        """The true robot pose and ball position (x, y) in F."""
        raise NotImplementedError

    def play(self, primitive: Primitive, decision: Decision) -> Outcome | None:
        """Carry out a table (with the decision's head target); an outcome if it ended the episode."""
        raise NotImplementedError

    def look(self, decision: Decision) -> Outcome | None:
        """Move only the head to the decision's target."""
        raise NotImplementedError

    def observe(self) -> None:
        """One camera frame into the world model."""
        raise NotImplementedError

    def odometry(self, primitive: Primitive) -> None:
        """The played table's motion into the localization: its net displacement (a fidelity that fed
        parts of it while the table played gives the rest)."""
        self.world_model.localization.predict_displacement(
            {"dx_m": primitive.dx_m, "dy_m": primitive.dy_m, "dyaw_rad": primitive.dyaw_rad}
        )

    # -- the loop -------------------------------------------------------------------------------

    def snapshot(self) -> Snapshot:
        """What the strategy gets: the world model's estimates (not the truth), its ball its own or a
        team-mate's, with its age and spread (`snapshot_from_world_model`)."""
        return snapshot_from_world_model(self.world_model)

    def run(self, time_limit_s: float = 900.0, max_decisions: int = 1000) -> EpisodeResult:
        """Decide and act until a goal, an own goal, a fall, the time limit or `max_decisions`."""
        outcome: Outcome = "time_out"
        self.start()
        for _ in range(max_decisions):
            if self.time_s >= time_limit_s:
                break
            ended = self.step()
            if ended is not None:
                outcome = ended
                break
        return self.result(outcome)

    def start(self) -> None:
        """The first look at the field, before the first decision."""
        started = time.perf_counter()
        self.observe()
        self._timed("observe", started)

    def step(self) -> Outcome | None:
        """One decision: decide, act, observe; the outcome if it ended the episode."""
        started_s, started = self.time_s, time.perf_counter()
        decision = self.decide()
        self._timed("strategy", started)
        started = time.perf_counter()
        if decision.table is None:
            ended = self.look(decision)
        else:
            primitive = self.primitives[decision.table]
            self.tables_played += 1
            ended = self.play(primitive, decision)
            self.odometry(primitive)
            if primitive.kick_foot is not None:
                self.kicks_played += 1
                self.world_model.kicked(self.time_s)
                self.strategy.notify_kicked()
        self._timed("tables", started)
        if ended is None:
            started = time.perf_counter()
            self.observe()
            self._timed("observe", started)
        self._record(started_s, decision)
        return ended

    def decide(self) -> Decision:
        """The strategy's next decision on the world model; in a team (`link`), kept clear of the
        team-mates where their messages put them and of the `obstacles` (`TeamLink.keep_clear`)."""
        decision = self.strategy.decide(self.snapshot())
        if self.link is None:
            return decision
        primitives = list(self.primitives.values())
        return self.link.keep_clear(decision, primitives, self.strategy.stays_in_play, self.obstacles())

    def result(self, outcome: Outcome) -> EpisodeResult:
        """The episode so far, ended with `outcome`."""
        return EpisodeResult(
            outcome,
            self.time_s,
            self.tables_played,
            self.kicks_played,
            list(self.steps),
            self.truth()[1].copy(),
        )

    def _record(self, started_s: float, decision: Decision) -> None:
        robot, ball = self.truth()
        estimate = self.world_model.ball()
        self.steps.append(
            EpisodeStep(
                started_s,
                self.time_s,
                decision,
                robot,
                self.world_model.robot_pose,
                ball.copy(),
                None if estimate is None else np.asarray(estimate.position_m, dtype=float).copy(),
            )
        )


def random_starts(
    field_description: FieldDescription, count: int, seed: int, margin_m: float = 0.5, apart_m: float = 0.5
) -> list[tuple[RobotPose, np.ndarray]]:
    """`count` seeded starts: the robot anywhere on the field facing anywhere and the ball anywhere, both
    at least `margin_m` inside the lines and `apart_m` from each other [m]."""
    rng = np.random.default_rng(seed)
    half = (
        np.array([field_description.dimensions.length_m, field_description.dimensions.width_m]) / 2 - margin_m
    )
    starts: list[tuple[RobotPose, np.ndarray]] = []
    while len(starts) < count:
        robot_xy, ball = rng.uniform(-half, half), rng.uniform(-half, half)
        yaw = float(rng.uniform(-math.pi, math.pi))
        if np.linalg.norm(ball - robot_xy) >= apart_m:
            starts.append((RobotPose(float(robot_xy[0]), float(robot_xy[1]), yaw), ball))
    return starts
