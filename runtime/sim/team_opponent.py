"""A robot of the other side in the team scene: a moving obstacle that blocks the way to the goal.

`Opponent` plays the same tables through its own `Player` on its robot of the shared scene
(`runtime.sim.lockstep`: one more loop in the turn-taking), with the defender of
`runtime.soccer.defender` on the side that defends the goal at +x (the goal the team attacks): it
stands on the line from that goal's centre to the ball, `defend_distance_m` out (never beyond half way
to the ball), facing the ball. It never kicks (a kick decision is a moment's stand instead: the team's
referee would count a ball it sent into the team's goal as an own goal). It decides on the truth (its
true pose and the ball from MuJoCo; it has no cameras), knows nothing of the other robots and does not
give way: it walks into whoever stands where it goes, and they collide. A fall ends its loop; it lies
damped where it fell.

Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

import numpy as np

from runtime.backend import RobotState
from runtime.player import Player
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.sim.episode import field_strategy_parameters
from runtime.sim.mujoco_backend import MujocoSim
from runtime.soccer.decision import Decision, Snapshot
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.perception import robot_frame_of_soles
from runtime.soccer.primitive import Primitive
from runtime.soccer.strategy import Strategy
from runtime.table import JointTable

STAND_S = 1.0
"""A decision without a table (in place, or a kick not taken) stands this long [s]."""
PATH_EVERY = 100
"""Its true pose is kept every this many control periods (for recordings)."""


def true_pose(sim: MujocoSim) -> RobotPose:
    """R of the robot of `sim` in F from MuJoCo's sole sites: the truth."""
    soles = [sim.model.site(sim.prefix + sim.robot.sole_frame(side)).id for side in SIDES]
    origin, yaw = robot_frame_of_soles(sim.data.site_xpos[soles], sim.data.site_xmat[soles].reshape(2, 3, 3))
    return RobotPose(float(origin[0]), float(origin[1]), yaw)


class Opponent:
    """The other side's defender (module docstring) on robot `sim` of a team scene; `tables` as the
    team's (with `stand`)."""

    def __init__(
        self,
        robot: Robot,
        sim: MujocoSim,
        tables: Mapping[str, JointTable],
        field_description: FieldDescription,
    ):
        self.sim = sim
        self.tables = dict(tables)
        primitives = [
            Primitive.from_metadata(name, table.metadata) for name, table in tables.items() if name != "stand"
        ]
        self.strategy = Strategy(
            primitives, "defender", field_strategy_parameters(field_description, attacks_plus_x=False)
        )
        self.player = Player(robot, sim)
        self.state: RobotState = sim.read()
        self._ball_qpos = int(sim.model.joint("ball").qposadr[0])
        self.decisions: list[tuple[float, Decision]] = []
        """(time [s], decision) of every decision."""
        self.path: list[tuple[float, float, float, float]] = []
        """Its true pose every `PATH_EVERY` periods: (time [s], x [m], y [m], yaw [rad]) in F."""
        self.fell_s: float | None = None
        """When its supervisor tripped (a fall) [s], or None."""

    @property
    def time_s(self) -> float:
        return float(self.sim.data.time)

    def ball_xy_m(self) -> np.ndarray:
        return self.sim.data.qpos[self._ball_qpos : self._ball_qpos + 2].copy()

    def decide(self) -> Decision:
        """The defender's decision on the truth; a kick replaced by standing."""
        decision = self.strategy.decide(Snapshot(true_pose(self.sim), self.ball_xy_m(), 0.0))
        if decision.table is not None and self.strategy.primitives[decision.table].kick_foot is not None:
            return replace(decision, table=None, reason="no kicks: stand in the way")
        return decision

    def run(self, time_limit_s: float, going_on: Callable[[], bool]) -> None:
        """Decide and play until `time_limit_s`, a fall, or `going_on()` is False (the team is done)."""
        while self.time_s < time_limit_s and going_on():
            decision = self.decide()
            self.decisions.append((self.time_s, decision))
            table = self.tables["stand" if decision.table is None else decision.table]
            result = self.player.play(
                [table],
                STAND_S if decision.table is None else None,
                each_period=self._watch,
                start=self.state,
                stop_when_safe=True,
            )
            self.state = result.last_state
            if result.fell:
                self.fell_s = result.safety_events[-1].time_s
                return

    def _watch(self, k: int, state: RobotState) -> None:
        if k % PATH_EVERY == 0:
            pose = true_pose(self.sim)
            self.path.append((state.time_s, pose.x_m, pose.y_m, pose.yaw_rad))
