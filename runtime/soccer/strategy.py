"""Soccer behaviour: the attacker of the TULip paper's Fig. 4 and a defender, as explicit state machines.

The strategy only *picks* the next joint table (a gait primitive, by name) or a head motion; it never
touches joints, so everything it asks for still goes through the player's safety (`runtime.player`).

Frames and units (as `runtime.soccer.localization`): field frame F with its origin at the centre spot, x towards
the opponent's goal at +x, y to the left; robot ground frame R at the feet's midpoint, x forward. Lengths
[m], angles [rad], times [s]. A primitive's displacement is its table's `net_displacement`: where R ends,
expressed in R at the start.

Attacker (Fig. 4: "search by turning head and torso, approach, turn around the ball until it is between
robot and goal, kick, follow, turn, shoot"):

    SEARCH   ball not seen for `lost_after_s`: sweep the head over `search_head_views_rad`, then turn the
             torso (a turn primitive) and sweep again.
    APPROACH ball known and the robot not yet behind it: walk to the approach point `approach_distance_m`
             behind the ball on the goal→ball line (via a point beside the ball when the straight way
             passes through it); far away turn-then-walk, near by back/side/diagonal steps.
    ALIGN    near the approach point: turn around the ball (turn and side steps) until the ball lies
             between robot and goal, then step to the kick pose of the foot on the ball's side.
    KICK     the ball is at the kicking foot and the heading points at the goal: `kick_left`/`kick_right`.
    FOLLOW   after a kick: go after the ball (APPROACH behaviour) and align again.
    SHOOT    the kick of an alignment within `shoot_distance_m` of the goal.

Defender: stand on the line from the own goal's centre to the ball, `defend_distance_m` out from the
goal (never beyond the ball), facing the ball; kick it away when it comes within reach.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from enum import Enum
from typing import Any, Literal

import numpy as np

from runtime.errors import ConfigurationError
from runtime.maths.angles import wrap_angle
from runtime.soccer.field import RobotPose

Foot = Literal["left", "right"]

SEARCH_HEAD_PITCH_RAD = math.radians(30)
"""Head pitch looking afar: the view reaches from about 1 m to the horizon (TULip's camera at 1.24 m)."""


def to_robot(pose: RobotPose, point_in_field_m: np.ndarray) -> np.ndarray:
    """A point (x, y) in F expressed in the robot frame R of `pose` [m]."""
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    d = np.asarray(point_in_field_m, dtype=float)[:2] - np.array([pose.x_m, pose.y_m])
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def to_field(pose: RobotPose, point_in_robot_m: np.ndarray) -> np.ndarray:
    """A point (x, y) in R of `pose` expressed in F [m]."""
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    p = np.asarray(point_in_robot_m, dtype=float)[:2]
    return np.array([pose.x_m + c * p[0] - s * p[1], pose.y_m + s * p[0] + c * p[1]])


def compose(pose: RobotPose, dx_m: float, dy_m: float, dyaw_rad: float) -> RobotPose:
    """`pose` moved by a displacement (dx, dy) [m], dyaw [rad] given in its own frame R."""
    x, y = to_field(pose, np.array([dx_m, dy_m]))
    return RobotPose(float(x), float(y), wrap_angle(pose.yaw_rad + dyaw_rad))


@dataclass(frozen=True)
class Primitive:
    """A table the strategy may choose: its name, net displacement in R at its start, and duration.

    Attributes:
        name: the table's gait name (e.g. "step_forward").
        dx_m, dy_m, dyaw_rad: `net_displacement` of the table [m, m, rad].
        duration_s: the table's length [s].
        kick_foot: "left"/"right" for a kick table, else None.
    """

    name: str
    dx_m: float
    dy_m: float
    dyaw_rad: float
    duration_s: float
    kick_foot: Foot | None = None

    @classmethod
    def from_metadata(cls, name: str, metadata: Mapping[str, Any]) -> Primitive:
        """From a joint table's metadata (`net_displacement`, `duration_s`); a table of the gait `kick_left`
        or `kick_right` (or retimed from one) is a kick."""
        d = metadata["net_displacement"]
        gait = metadata.get("retimed_from", {}).get("gait", metadata.get("gait", name))
        foot: Foot | None = "left" if gait == "kick_left" else "right" if gait == "kick_right" else None
        return cls(
            name,
            float(d["dx_m"]),
            float(d["dy_m"]),
            float(d["dyaw_rad"]),
            float(metadata["duration_s"]),
            foot,
        )

    @property
    def translation_m(self) -> float:
        return math.hypot(self.dx_m, self.dy_m)


@dataclass(frozen=True)
class Snapshot:
    """What the strategy reads of the world model at one decision.

    Attributes:
        robot: the robot's pose estimate in F.
        ball_m: the ball's position (x, y) in F [m], or None if never seen.
        time_since_ball_s: since the robot (or a team-mate) last saw the ball [s]; inf if never.
        head_yaw_rad: the head's current yaw in R [rad].
    """

    robot: RobotPose
    ball_m: np.ndarray | None
    time_since_ball_s: float
    head_yaw_rad: float = 0.0


def snapshot_from_world_model(world_model: Any) -> Snapshot:
    """A `Snapshot` of a `runtime.soccer.world_model.WorldModel` (pose estimate, ball estimate, head yaw)."""
    ball = world_model.ball()
    return Snapshot(
        world_model.robot_pose,
        None if ball is None else np.asarray(ball.position_m, dtype=float),
        float(world_model.time_s - ball.last_seen_s) if ball is not None else math.inf,
        float(world_model.attitude.head_yaw_rad),
    )


class State(Enum):
    SEARCH = "search"
    APPROACH = "approach"
    ALIGN = "align"
    KICK = "kick"
    FOLLOW = "follow"
    SHOOT = "shoot"
    DEFEND = "defend"


@dataclass(frozen=True)
class Decision:
    """The strategy's choice: a table to play next (None: none this time) and where to point the head.

    Attributes:
        table: name of the next table, or None for a head motion only.
        state: the state machine's state that chose it.
        reason: a human-readable why.
        head_yaw_rad: head yaw target in R [rad] (positive: to the left).
        head_pitch_rad: head pitch target [rad] (positive: looking down).
    """

    table: str | None
    state: State
    reason: str
    head_yaw_rad: float = 0.0
    head_pitch_rad: float = SEARCH_HEAD_PITCH_RAD


@dataclass(frozen=True)
class StrategyParameters:
    """Tuning of both roles. Lengths [m], angles [rad], times [s]."""

    goal_m: tuple[float, float] = (4.75, 0.0)
    """Where the attacker aims in F: inside the opponent's goal at +x, behind its line (an aim point on
    the line would send a ball lying on the line along it)."""
    own_goal_m: tuple[float, float] = (-4.5, 0.0)
    lost_after_s: float = 120.0
    """The ball counts as lost when not seen for this long (longer than the longest walk table)."""
    search_head_views_rad: tuple[tuple[float, float], ...] = (
        (0.0, SEARCH_HEAD_PITCH_RAD),
        (math.radians(60), SEARCH_HEAD_PITCH_RAD),
        (math.radians(-60), SEARCH_HEAD_PITCH_RAD),
        (0.0, math.radians(60)),
    )
    """(yaw, pitch) of the head sweep [rad]: ahead, left and right afar, then down at the feet (the view
    from 0.15 to 1.6 m), before the torso turns."""
    head_limit_rad: float = math.radians(60)
    head_pitch_range_rad: tuple[float, float] = (0.0, math.radians(60))
    """Head pitch targets are kept in this range (TULip's joint allows −45° to +60°)."""
    camera_height_m: float = 1.24
    """Height of the head camera above the carpet when standing [m]."""
    ball_radius_m: float = 0.11
    look_below_centre_rad: float = math.radians(10)
    kick_point_m: tuple[float, float] = (0.21, 0.09)
    """Ball centre in R for a kick: ahead of the kicking foot's toe, y mirrored for the right foot (the
    placement of tests/integration/test_gaits_in_mujoco.py's MuJoCo kick)."""
    kick_tolerance_m: tuple[float, float] = (0.05, 0.045)
    """How far (x, y) the ball may be from the kick point."""
    kick_heading_tolerance_rad: float = math.radians(10)
    kick_distance_m: float = 1.6
    """How far a kick sends the ball (TULip's MuJoCo kick: 1.60 m), for where the head looks during it."""
    feet_keep_out_m: tuple[float, float] = (0.2, 0.24)
    """Half length and half width of the box in R the feet cover (TULip: 0.2 × 0.1 m soles at y = ±0.09),
    grown by the ball's radius less 1 cm: a ball centre inside it is under or against the feet [m]."""
    orbit_enter_m: float = 1.2
    """Within this of the ball the robot turns around it with short steps (ALIGN) ..."""
    orbit_leave_m: float = 1.6
    """... until the ball is farther than this (after a kick: FOLLOW)."""
    orbit_radius_m: float = 0.3
    orbit_centre_ahead_m: float = 0.15
    """The way around the ball keeps out of a disc of `orbit_radius_m` around the point this far ahead
    of the ball (towards the goal): the ball lies inside it, the kick poses (0.37 m from its centre) do not."""
    heading_cost_m_per_rad: float = 0.3
    """Weight of the heading error in the way left to the kick pose [m/rad]."""
    play_area_half_m: tuple[float, float] = (4.3, 3.4)
    """The robot's feet stay within |x| ≤ this[0] and |y| ≤ this[1] in F [m]: off the goals (posts,
    nets) and on the carpet (the field's halves less 0.2 m; the touch lines' border strip less 0.3 m)."""
    missed_kick_m: float = 0.15
    """A rough kick after which the ball moved less than this missed it: the robot steps back before it
    kicks roughly again [m]."""
    orbit_min_gain_m: float = 0.01
    """A table must shorten the way left by this much to be chosen [m]."""
    approach_distance_m: float = 0.6
    """The approach point is this far behind the ball, on the line goal→ball."""
    avoid_radius_m: float = 0.4
    """A straight way that passes closer to the ball goes via a point beside it."""
    avoid_hysteresis_m: float = 0.1
    """Once going via the point beside the ball, the robot keeps to it until the straight way passes
    the ball by `avoid_radius_m` plus this (from the point beside the ball it passes by 0.42 m, and a
    turn in place flipped the choice back and forth)."""
    near_m: float = 0.8
    """Within this of a target the robot positions with short steps, not turn-and-walk."""
    near_hysteresis_m: float = 0.25
    """Once positioning with short steps to a target, the robot goes back to turn-and-walk to that same
    target (within this) only beyond `near_m` plus this (a turn in place moves R by a centimetre, which
    flipped a target at 0.8 m back and forth between turning to face it and turning to its heading)."""
    face_tolerance_rad: float = math.radians(20)
    """Far from a target the robot first turns until the target is within this bearing."""
    approach_position_tolerance_m: float = 0.25
    shoot_distance_m: float = 2.5
    defend_distance_m: float = 1.2
    defend_tolerance_m: float = 0.3


@dataclass
class _Memory:
    state: State = State.SEARCH
    search_index: int = 0
    kicked: bool = False
    rough_kick_ball_m: np.ndarray | None = None
    """Where the ball was at the last kick made "as close as the primitives get" (in F)."""
    orbiting: bool = False
    """The robot is turning around the ball (see `orbit_enter_m`)."""
    via_beside: bool = False
    """The last approach went via the point beside the ball (see `avoid_hysteresis_m`)."""
    near_target_m: np.ndarray | None = None
    """The target (x, y) in F last approached with short steps (see `near_hysteresis_m`)."""
    foot: Foot | None = None


class Strategy:
    """One robot's behaviour: `decide(snapshot)` gives the next `Decision`. Role "attacker" or "defender"."""

    def __init__(
        self,
        primitives: Sequence[Primitive],
        role: Literal["attacker", "defender"] = "attacker",
        parameters: StrategyParameters | None = None,
    ):
        self.primitives = {p.name: p for p in primitives}
        self.role = role
        self.parameters = parameters or StrategyParameters()
        self.memory = _Memory(state=State.SEARCH)
        self.kicks = {p.kick_foot: p for p in primitives if p.kick_foot is not None}
        self.turns = sorted(
            (
                p
                for p in primitives
                if p.kick_foot is None and abs(p.dyaw_rad) > 1e-3 and p.translation_m < 1e-3
            ),
            key=lambda p: abs(p.dyaw_rad),
        )
        self.walks = [
            p for p in primitives if p.kick_foot is None and abs(p.dyaw_rad) < 1e-3 and p.translation_m > 1e-3
        ]
        self.forwards = sorted(
            (p for p in self.walks if p.dx_m > 0 and abs(p.dy_m) < 1e-3), key=lambda p: p.dx_m
        )
        if not self.turns or not self.forwards or not self.kicks:
            raise ConfigurationError("the strategy needs a point turn, a forward walk and a kick")

    @property
    def state(self) -> State:
        return self.memory.state

    # ------------------------------------------------------------------------------------------

    def decide(self, snapshot: Snapshot) -> Decision:
        """The next table (or head motion) for the world as `snapshot` describes it."""
        decision = self._defend(snapshot) if self.role == "defender" else self._attack(snapshot)
        if decision.state is not State.SEARCH and snapshot.ball_m is not None:
            ball = np.asarray(snapshot.ball_m, dtype=float)
            if decision.table in self.primitives and self.primitives[decision.table].kick_foot is not None:
                heading = snapshot.robot.yaw_rad  # look where the kick will send the ball
                ball = ball + self.parameters.kick_distance_m * np.array(
                    [math.cos(heading), math.sin(heading)]
                )
            yaw, pitch = self.look_at(replace(snapshot, ball_m=ball), decision.table)
            decision = replace(decision, head_yaw_rad=yaw, head_pitch_rad=pitch)
        self.memory.state = decision.state
        return decision

    def notify_kicked(self) -> None:
        """Tell the attacker a kick table was played (the next approach is FOLLOW)."""
        self.memory.kicked = True
        self.memory.foot = None

    # ------------------------------------------------------------------------------------------
    # Attacker

    def _attack(self, snap: Snapshot) -> Decision:
        p = self.parameters
        if snap.ball_m is None or snap.time_since_ball_s > p.lost_after_s:
            return self._search(snap)
        self.memory.search_index = 0
        ball = np.asarray(snap.ball_m, dtype=float)
        goal = np.array(p.goal_m)
        shoot_heading = math.atan2(goal[1] - ball[1], goal[0] - ball[0])
        ball_r = to_robot(snap.robot, ball)
        walking_state = State.FOLLOW if self.memory.kicked else State.APPROACH

        # Kick pose of the foot on the ball's side (kept until the ball clearly changes side).
        kept = self.memory.foot
        foot: Foot = "left" if ball_r[1] >= 0 else "right"
        if (
            kept is not None
            and not (kept == "left" and ball_r[1] < -0.05)
            and not (kept == "right" and ball_r[1] > 0.05)
        ):
            foot = kept
        if foot not in self.kicks:
            foot = "right" if foot == "left" else "left"
        self.memory.foot = foot
        kick_pose = self.kick_pose(ball, shoot_heading, foot)

        heading_error = wrap_angle(shoot_heading - snap.robot.yaw_rad)
        offset = ball_r - self.kick_point(foot)
        if (
            foot in self.kicks
            and abs(offset[0]) <= p.kick_tolerance_m[0]
            and abs(offset[1]) <= p.kick_tolerance_m[1]
            and abs(heading_error) <= p.kick_heading_tolerance_rad
        ):
            near_goal = float(np.linalg.norm(goal - ball)) <= p.shoot_distance_m
            state = State.SHOOT if near_goal else State.KICK
            return Decision(self.kicks[foot].name, state, f"ball at the {foot} foot, heading on goal")

        # Near the ball: turn around it with short steps to the kick pose (ALIGN).
        near_m = p.orbit_leave_m if self.memory.orbiting else p.orbit_enter_m
        self.memory.orbiting = float(np.hypot(*ball_r)) < near_m
        if self.memory.orbiting:
            return self._orbit(snap.robot, ball, shoot_heading, kick_pose, foot)

        # APPROACH / FOLLOW: to the approach point, via a point beside the ball if the way passes it.
        approach_point = ball - p.approach_distance_m * np.array(
            [math.cos(shoot_heading), math.sin(shoot_heading)]
        )
        target = approach_point
        robot_xy = np.array([snap.robot.x_m, snap.robot.y_m])
        avoid_m = p.avoid_radius_m + (p.avoid_hysteresis_m if self.memory.via_beside else 0.0)
        self.memory.via_beside = _segment_distance(ball, robot_xy, approach_point) < avoid_m
        if self.memory.via_beside:
            u = np.array([math.cos(shoot_heading), math.sin(shoot_heading)])
            normal = np.array([-u[1], u[0]])
            side = 1.0 if float(np.dot(robot_xy - ball, normal)) >= 0 else -1.0
            target = ball + side * p.approach_distance_m * normal
        name, why = self._go_to(
            snap.robot,
            RobotPose(float(target[0]), float(target[1]), shoot_heading),
            p.approach_position_tolerance_m / 2,
            ball,
            heading=not self.memory.via_beside,  # the point beside the ball is only a way point
        )
        if name is None:  # there (it lies within `orbit_enter_m` of the ball, so this is rare)
            return self._orbit(snap.robot, ball, shoot_heading, kick_pose, foot)
        return Decision(name, walking_state, why)

    def _orbit(
        self, robot: RobotPose, ball_m: np.ndarray, shoot_heading_rad: float, kick_pose: RobotPose, foot: Foot
    ) -> Decision:
        """The table that best shortens the way left to `kick_pose`: the shortest walk there around the
        disc in front of the ball (`orbit_radius_m` around a point `orbit_centre_ahead_m` ahead of it, so
        the robot never passes between ball and goal) plus `heading_cost_m_per_rad` × the heading error.
        Steps that would walk the feet into the ball are left out. Near the kick point a table must
        shorten the way by `orbit_min_gain_m`; when none does, the robot kicks, and when the ball is not
        yet roughly at the foot (twice the kick tolerance) it steps back to make room instead."""
        p = self.parameters
        along = np.array([math.cos(shoot_heading_rad), math.sin(shoot_heading_rad)])
        centre = ball_m + p.orbit_centre_ahead_m * along
        end = np.array([kick_pose.x_m, kick_pose.y_m])

        def way_left_m(pose: RobotPose) -> float:
            around = _way_around(np.array([pose.x_m, pose.y_m]), end, centre, p.orbit_radius_m)
            return around + p.heading_cost_m_per_rad * abs(wrap_angle(shoot_heading_rad - pose.yaw_rad))

        now = way_left_m(robot)
        ball_r = to_robot(robot, ball_m)
        free = [w for w in self.walks if not self.pushes_ball(ball_r, w) and self.stays_in_play(robot, w)]
        options = sorted(
            (way_left_m(compose(robot, c.dx_m, c.dy_m, c.dyaw_rad)), c.name) for c in (*self.turns, *free)
        )
        offset = ball_r - self.kick_point(foot)
        roughly_there = bool(np.all(np.abs(offset) <= 2 * np.array(p.kick_tolerance_m)))
        if options and options[0][0] < now - (p.orbit_min_gain_m if roughly_there else 1e-6):
            left, name = options[0]
            return Decision(
                name, State.ALIGN, f"turn around the ball: {name} (way left {now:.2f} -> {left:.2f} m)"
            )
        backward = [w for w in free if w.dx_m < 0 and abs(w.dy_m) < 1e-3]
        kept = self.memory.rough_kick_ball_m
        missed = kept is not None and float(np.linalg.norm(ball_m - kept)) < p.missed_kick_m
        if (missed or not roughly_there) and backward:  # a rough kick that left the ball: not again
            self.memory.rough_kick_ball_m = None
            return Decision(
                backward[0].name, State.ALIGN, "make room: no step gets closer without touching the ball"
            )
        self.memory.rough_kick_ball_m = ball_m.copy()
        return Decision(self.kicks[foot].name, State.ALIGN, "as close as the primitives get: kick")

    def _search(self, snap: Snapshot) -> Decision:
        p = self.parameters
        sweep = p.search_head_views_rad
        index = self.memory.search_index
        self.memory.search_index = (index + 1) % (len(sweep) + 1)
        if index < len(sweep):
            yaw, pitch = sweep[index]
            return Decision(None, State.SEARCH, "look around with the head", yaw, pitch)
        turn = max(
            (t for t in self.turns if t.dyaw_rad > 0), key=lambda t: t.dyaw_rad, default=self.turns[-1]
        )
        return Decision(turn.name, State.SEARCH, "turn the torso")

    # ------------------------------------------------------------------------------------------
    # Defender

    def _defend(self, snap: Snapshot) -> Decision:
        p = self.parameters
        if snap.ball_m is None or snap.time_since_ball_s > p.lost_after_s:
            return self._search(snap)
        ball = np.asarray(snap.ball_m, dtype=float)
        own = np.array(p.own_goal_m)
        ball_r = to_robot(snap.robot, ball)
        for foot, kick in self.kicks.items():
            offset = ball_r - self.kick_point(foot)
            away = wrap_angle(snap.robot.yaw_rad - math.atan2(*(ball - own)[::-1]))
            reach = abs(offset[0]) <= p.kick_tolerance_m[0] and abs(offset[1]) <= p.kick_tolerance_m[1]
            if reach and abs(away) < math.pi / 2:
                return Decision(kick.name, State.KICK, "clear the ball away from the own goal")
        line = ball - own
        distance = float(np.linalg.norm(line))
        out = min(p.defend_distance_m, 0.5 * distance)
        target = own + out * line / max(distance, 1e-9)
        facing = math.atan2(line[1], line[0])
        name, why = self._go_to(
            snap.robot, RobotPose(float(target[0]), float(target[1]), facing), p.defend_tolerance_m, ball
        )
        if name is None:
            return Decision(None, State.DEFEND, "in place between ball and own goal")
        return Decision(name, State.DEFEND, f"intercept: {why}")

    # ------------------------------------------------------------------------------------------
    # Geometry and primitive choice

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

    def kick_point(self, foot: Foot) -> np.ndarray:
        """Where the ball must be in R for a kick with `foot` [m]."""
        x, y = self.parameters.kick_point_m
        return np.array([x, y if foot == "left" else -y])

    def kick_pose(self, ball_m: np.ndarray, heading_rad: float, foot: Foot) -> RobotPose:
        """The robot pose in F that puts the ball at `foot`'s kick point, heading `heading_rad`."""
        pose = RobotPose(0.0, 0.0, heading_rad)
        offset = to_field(pose, self.kick_point(foot))
        return RobotPose(float(ball_m[0] - offset[0]), float(ball_m[1] - offset[1]), heading_rad)

    def _go_to(
        self,
        robot: RobotPose,
        target: RobotPose,
        tolerance_m: float,
        ball_m: np.ndarray,
        heading: bool = True,
    ) -> tuple[str | None, str]:
        """The primitive that brings `robot` towards `target` (position, then heading), or None when there.

        Far (> `near_m`, with hysteresis): turn until the target is within `face_tolerance_rad`, then the
        longest forward walk that does not overshoot. Near: first the heading (turns), then the
        translation primitive (forward, backward, side, diagonal) that leaves the smallest position
        error, if it reduces it,
        among those that do not walk the feet into the ball at `ball_m` (in F); when only such steps
        would help, a step that does not (backward first) makes room. With `heading` False the target's
        heading is not turned to (a way point)."""
        p = self.parameters
        target_xy = np.array([target.x_m, target.y_m])
        error = to_robot(robot, target_xy)
        distance = float(np.linalg.norm(error))
        kept = self.memory.near_target_m
        same_target = kept is not None and float(np.linalg.norm(kept - target_xy)) < p.near_hysteresis_m
        far_m = p.near_m + (p.near_hysteresis_m if same_target else 0.0)
        near = distance <= far_m
        self.memory.near_target_m = target_xy if near else None
        if not near:
            bearing = math.atan2(error[1], error[0])
            if abs(bearing) > p.face_tolerance_rad:
                return self._turn(bearing).name, f"face the target ({math.degrees(bearing):+.0f} deg)"
            fitting = [f for f in self.forwards if f.dx_m <= distance - 0.3] or self.forwards[:1]
            walk = next((f for f in reversed(fitting) if self.stays_in_play(robot, f)), fitting[0])
            return walk.name, f"walk to the target ({distance:.2f} m)"
        heading_error = wrap_angle(target.yaw_rad - robot.yaw_rad)
        if heading and abs(heading_error) > p.kick_heading_tolerance_rad:
            return self._turn(heading_error).name, f"turn to {math.degrees(target.yaw_rad):+.0f} deg"
        tol = np.array([tolerance_m, min(tolerance_m, p.kick_tolerance_m[1])])
        if np.all(np.abs(error) <= tol):
            return None, "there"
        ball_r = to_robot(robot, ball_m)
        free = [w for w in self.walks if not self.pushes_ball(ball_r, w) and self.stays_in_play(robot, w)]
        best, best_cost = None, float(np.linalg.norm(error / tol))
        for walk in free:
            cost = float(np.linalg.norm((error - [walk.dx_m, walk.dy_m]) / tol))
            if cost < best_cost - 1e-9:
                best, best_cost = walk, cost
        if best is None:
            blocked = len(free) < len(self.walks)
            room = sorted(
                free, key=lambda w: (w.dx_m >= 0, -float(np.linalg.norm(ball_r - [w.dx_m, w.dy_m])))
            )
            if blocked and room:
                return room[0].name, f"make room: {room[0].name} (the ball is in the way)"
            return None, "no primitive gets closer"
        return best.name, f"step {best.name} ({error[0]:+.2f}, {error[1]:+.2f}) m"

    def stays_in_play(self, robot: RobotPose, walk: Primitive) -> bool:
        """Whether `walk` from `robot` keeps R inside `play_area_half_m` (at its middle and its end), or
        at least brings it no farther outside (a robot already outside may walk back)."""
        limit = np.array(self.parameters.play_area_half_m)

        def outside_m(pose: RobotPose) -> float:
            return float(np.max(np.abs([pose.x_m, pose.y_m]) - limit))

        now = max(0.0, outside_m(robot))
        ends = (compose(robot, share * walk.dx_m, share * walk.dy_m, 0.0) for share in (0.5, 1.0))
        return all(outside_m(pose) <= now for pose in ends)

    def pushes_ball(self, ball_in_robot_m: np.ndarray, walk: Primitive) -> bool:
        """Whether `walk` sweeps the feet into the ball (x, y) in R [m]: the ball gets deeper into the box
        the feet cover, grown by the ball's radius (`feet_keep_out_m`), at a quarter, half, three quarters
        or the end of the displacement. (A ball already against the feet may be left.)"""
        half = np.array(self.parameters.feet_keep_out_m)

        def depth(ball_r: np.ndarray) -> float:
            return max(0.0, float(np.min(half - np.abs(ball_r))))

        now = depth(ball_in_robot_m)
        step = np.array([walk.dx_m, walk.dy_m])
        return any(depth(ball_in_robot_m - share * step) > now + 1e-9 for share in (0.25, 0.5, 0.75, 1.0))

    def _turn(self, angle_rad: float) -> Primitive:
        """The turn toward `angle_rad` that overshoots least (the largest one not beyond it, else the smallest)."""
        same = [t for t in self.turns if t.dyaw_rad * angle_rad > 0]
        if not same:
            return self.turns[0]
        fitting = [t for t in same if abs(t.dyaw_rad) <= abs(angle_rad) + math.radians(5)]
        return (
            max(fitting, key=lambda t: abs(t.dyaw_rad))
            if fitting
            else min(same, key=lambda t: abs(t.dyaw_rad))
        )


def _way_around(start: np.ndarray, end: np.ndarray, centre: np.ndarray, radius_m: float) -> float:
    """Length of the shortest way from `start` to `end` (x, y) [m] that keeps out of the disc (`centre`,
    `radius_m`): straight when that misses the disc, else tangent, arc, tangent. A point inside the disc
    first leaves it straight outwards (that distance counted twice, as a penalty)."""
    penalty = 0.0
    a, b = start - centre, end - centre
    da, db = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    if da < radius_m:
        penalty += 2 * (radius_m - da)
        a = a * radius_m / max(da, 1e-9)
        da = radius_m
    db = max(db, radius_m)
    if _segment_distance(np.zeros(2), a, b) >= radius_m:
        return penalty + float(np.linalg.norm(a - b))
    between = math.acos(float(np.clip(np.dot(a, b) / (da * db), -1.0, 1.0)))
    arc = between - math.acos(radius_m / da) - math.acos(radius_m / db)
    tangents = math.sqrt(da * da - radius_m**2) + math.sqrt(db * db - radius_m**2)
    return penalty + tangents + radius_m * max(arc, 0.0)


def _segment_distance(point: np.ndarray, start: np.ndarray, end: np.ndarray) -> float:
    """Distance from `point` to the segment start–end [m]."""
    along = end - start
    length2 = float(np.dot(along, along))
    t = 0.0 if length2 < 1e-12 else float(np.clip(np.dot(point - start, along) / length2, 0.0, 1.0))
    return float(np.linalg.norm(point - (start + t * along)))
