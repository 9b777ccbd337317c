"""Soccer behaviour: the attacker of the TULip paper's Fig. 4 and a defender, as explicit state machines.

The strategy only *picks* the next joint table (a gait primitive, by name) or a head motion; it never
touches joints, so everything it asks for still goes through the player's safety (`runtime.player`).

    SEARCH   ball not seen for `lost_after_s` (by the robot, or by a team-mate whose ball the world
             model gives): sweep the head over `search_head_views_rad`, then turn the torso (a turn
             primitive) and sweep again.
    else     the role's choice: `runtime.soccer.attacker` (approach, align, kick, follow, shoot) or
             `runtime.soccer.defender` (between ball and own goal, clear the ball);

then the head is pointed where the ball will be seen from where the table leaves the robot (after a
kick: `kick_distance_m` ahead). The moves both roles choose from are `runtime.soccer.moves`.

Frames and units as `runtime.soccer.geometry`: field frame F, robot frame R; lengths [m], angles [rad],
times [s].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Literal

import numpy as np

from runtime.soccer.attacker import Attacker
from runtime.soccer.decision import Decision, Snapshot, State
from runtime.soccer.defender import defend
from runtime.soccer.geometry import compose, to_robot
from runtime.soccer.moves import Moves
from runtime.soccer.primitive import Primitive
from runtime.soccer.strategy_parameters import StrategyParameters


class Strategy(Moves):
    """One robot's behaviour: `decide(snapshot)` gives the next `Decision`. Role "attacker" or "defender"."""

    def __init__(
        self,
        primitives: Sequence[Primitive],
        role: Literal["attacker", "defender"] = "attacker",
        parameters: StrategyParameters | None = None,
    ):
        super().__init__(primitives, parameters)
        self.role = role
        self.attacker = Attacker(self)
        self.state = State.SEARCH
        """The state of the last decision."""
        self.search_index = 0
        """The next view of the search (`search_head_views_rad`, then the torso turn)."""

    def decide(self, snapshot: Snapshot) -> Decision:
        """The next table (or head motion) for the world as `snapshot` describes it."""
        decision = self._choose(snapshot)
        if decision.state is not State.SEARCH and snapshot.ball_m is not None:
            ball = np.asarray(snapshot.ball_m, dtype=float)
            if decision.table in self.primitives and self.primitives[decision.table].kick_foot is not None:
                heading = snapshot.robot.yaw_rad  # look where the kick will send the ball
                ball = ball + self.parameters.kick_distance_m * np.array(
                    [math.cos(heading), math.sin(heading)]
                )
            yaw, pitch = self.look_at(replace(snapshot, ball_m=ball), decision.table)
            decision = replace(decision, head_yaw_rad=yaw, head_pitch_rad=pitch)
        self.state = decision.state
        return decision

    def _choose(self, snap: Snapshot) -> Decision:
        if snap.ball_m is None or snap.time_since_ball_s > self.parameters.lost_after_s:
            return self._search()
        ball = np.asarray(snap.ball_m, dtype=float)
        if self.role == "defender":
            return defend(self, snap, ball)
        self.search_index = 0
        return self.attacker.decide(snap, ball)

    def notify_kicked(self) -> None:
        """Tell the attacker a kick table was played (the next approach is FOLLOW)."""
        self.attacker.notify_kicked()

    def _search(self) -> Decision:
        sweep = self.parameters.search_head_views_rad
        index = self.search_index
        self.search_index = (index + 1) % (len(sweep) + 1)
        if index < len(sweep):
            yaw, pitch = sweep[index]
            return Decision(None, State.SEARCH, "look around with the head", yaw, pitch)
        turn = max(
            (t for t in self.turns if t.dyaw_rad > 0), key=lambda t: t.dyaw_rad, default=self.turns[-1]
        )
        return Decision(turn.name, State.SEARCH, "turn the torso")

    def look_at(self, snap: Snapshot, table: str | None) -> tuple[float, float]:
        """Head yaw and pitch [rad] that put the ball, as seen from where `table` will leave the robot,
        `look_below_centre_rad` below the image centre (the field beyond it stays in view for the lines)."""
        p = self.parameters
        pose = snap.robot
        if table is not None:
            moved = self.primitives[table]
            pose = compose(pose, moved.dx_m, moved.dy_m, moved.dyaw_rad)
        ball_r = to_robot(pose, np.asarray(snap.ball_m, dtype=float))
        yaw = float(np.clip(math.atan2(ball_r[1], ball_r[0]), -p.head_limit_rad, p.head_limit_rad))
        depression = math.atan2(p.camera_height_m - p.ball_radius_m, float(np.hypot(*ball_r)))
        pitch = float(np.clip(depression - p.look_below_centre_rad, *p.head_pitch_range_rad))
        return yaw, pitch
