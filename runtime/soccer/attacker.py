"""The attacker of the TULip paper's Fig. 4 ("search by turning head and torso, approach, turn around
the ball until it is between robot and goal, kick, follow, turn, shoot"), once the ball is known (the
search is `runtime.soccer.strategy`'s):

    APPROACH ball known and the robot not yet behind it: walk to the approach point `approach_distance_m`
             behind the ball on the goal→ball line (via a point beside the ball when the straight way
             passes through it); far away turn-then-walk, near by back/side/diagonal steps.
    ALIGN    near the approach point: turn around the ball (turn and side steps) until the ball lies
             between robot and goal, then step to the kick pose of the foot on the ball's side.
    KICK     the ball is at the kicking foot and the heading points at the goal: `kick_left`/`kick_right`.
    FOLLOW   after a kick: go after the ball (APPROACH behaviour) and align again.
    SHOOT    the kick of an alignment within `shoot_distance_m` of the goal.

A ball only a team-mate has seen (`Snapshot.ball_seen_by_self` False) is approached, never kicked or
turned around: within `orbit_enter_m` the robot first looks at it (its estimate carries the mate's
pose error and the time since the mate saw it).

Frames and units as `runtime.soccer.geometry`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.soccer.decision import Decision, Snapshot, State
from runtime.soccer.field import RobotPose
from runtime.soccer.geometry import compose, segment_distance, to_robot, way_around
from runtime.soccer.moves import Moves
from runtime.soccer.primitive import Foot


@dataclass
class AttackerMemory:
    """What the attacker keeps between decisions."""

    kicked: bool = False
    """A kick was played since the last search (the approach is FOLLOW)."""
    rough_kick_ball_m: np.ndarray | None = None
    """Where the ball was at the last kick made "as close as the primitives get" (in F)."""
    orbiting: bool = False
    """The robot is turning around the ball (see `orbit_enter_m`)."""
    via_beside: bool = False
    """The last approach went via the point beside the ball (see `avoid_hysteresis_m`)."""
    foot: Foot | None = None
    """The foot of the kick pose aimed at."""


class Attacker:
    """The attacker's choice once the ball is known (module docstring), on the `moves` it shares with
    the other roles."""

    def __init__(self, moves: Moves):
        self.moves = moves
        self.memory = AttackerMemory()

    def notify_kicked(self) -> None:
        """A kick table was played: the next approach is FOLLOW, the foot chosen anew."""
        self.memory.kicked = True
        self.memory.foot = None

    def decide(self, snap: Snapshot, ball_m: np.ndarray) -> Decision:
        """The next table for the ball at `ball_m` (x, y) in F [m]."""
        p = self.moves.parameters
        goal = np.array(p.goal_m)
        shoot_heading = math.atan2(goal[1] - ball_m[1], goal[0] - ball_m[0])
        ball_r = to_robot(snap.robot, ball_m)
        if not snap.ball_seen_by_self and float(np.hypot(*ball_r)) < p.orbit_enter_m:
            return self._look_first(ball_r)
        foot = self._foot(ball_r)
        kick_pose = self.moves.kick_pose(ball_m, shoot_heading, foot)
        heading_error = wrap_angle(shoot_heading - snap.robot.yaw_rad)
        offset = ball_r - self.moves.kick_point(foot)
        if (
            abs(offset[0]) <= p.kick_tolerance_m[0]
            and abs(offset[1]) <= p.kick_tolerance_m[1]
            and abs(heading_error) <= p.kick_heading_tolerance_rad
        ):
            near_goal = float(np.linalg.norm(goal - ball_m)) <= p.shoot_distance_m
            state = State.SHOOT if near_goal else State.KICK
            return Decision(self.moves.kicks[foot].name, state, f"ball at the {foot} foot, heading on goal")
        near_m = p.orbit_leave_m if self.memory.orbiting else p.orbit_enter_m
        self.memory.orbiting = float(np.hypot(*ball_r)) < near_m
        if self.memory.orbiting:
            return self._orbit(snap.robot, ball_m, shoot_heading, kick_pose, foot)
        return self._approach(snap.robot, ball_m, shoot_heading, kick_pose, foot)

    def _look_first(self, ball_r: np.ndarray) -> Decision:
        """A team-mate's ball near by: turn towards it when the head cannot, else look at it (the head
        target is set by the strategy's `look_at`)."""
        state = State.FOLLOW if self.memory.kicked else State.APPROACH
        bearing = math.atan2(ball_r[1], ball_r[0])
        if abs(bearing) > self.moves.parameters.head_limit_rad:
            turn = self.moves.turn(bearing)
            return Decision(turn.name, state, "turn towards the ball a team-mate sees")
        return Decision(None, state, "look at the ball a team-mate sees")

    def _foot(self, ball_r: np.ndarray) -> Foot:
        """The kicking foot on the ball's side, kept until the ball clearly changes side (5 cm)."""
        kept = self.memory.foot
        foot: Foot = "left" if ball_r[1] >= 0 else "right"
        if (
            kept is not None
            and not (kept == "left" and ball_r[1] < -0.05)
            and not (kept == "right" and ball_r[1] > 0.05)
        ):
            foot = kept
        if foot not in self.moves.kicks:
            foot = "right" if foot == "left" else "left"
        self.memory.foot = foot
        return foot

    def _approach(
        self, robot: RobotPose, ball_m: np.ndarray, shoot_heading_rad: float, kick_pose: RobotPose, foot: Foot
    ) -> Decision:
        """APPROACH / FOLLOW: to the approach point, via a point beside the ball if the way passes it."""
        p = self.moves.parameters
        along = np.array([math.cos(shoot_heading_rad), math.sin(shoot_heading_rad)])
        approach_point = ball_m - p.approach_distance_m * along
        target = approach_point
        robot_xy = np.array([robot.x_m, robot.y_m])
        avoid_m = p.avoid_radius_m + (p.avoid_hysteresis_m if self.memory.via_beside else 0.0)
        self.memory.via_beside = segment_distance(ball_m, robot_xy, approach_point) < avoid_m
        if self.memory.via_beside:
            normal = np.array([-along[1], along[0]])
            side = 1.0 if float(np.dot(robot_xy - ball_m, normal)) >= 0 else -1.0
            target = ball_m + side * p.approach_distance_m * normal
        name, why = self.moves.go_to(
            robot,
            RobotPose(float(target[0]), float(target[1]), shoot_heading_rad),
            p.approach_position_tolerance_m / 2,
            ball_m,
            heading=not self.memory.via_beside,  # the point beside the ball is only a way point
        )
        if name is None:  # there (it lies within `orbit_enter_m` of the ball, so this is rare)
            return self._orbit(robot, ball_m, shoot_heading_rad, kick_pose, foot)
        return Decision(name, State.FOLLOW if self.memory.kicked else State.APPROACH, why)

    def _orbit(
        self, robot: RobotPose, ball_m: np.ndarray, shoot_heading_rad: float, kick_pose: RobotPose, foot: Foot
    ) -> Decision:
        """The table that best shortens the way left to `kick_pose`: the shortest walk there around the
        disc in front of the ball (`orbit_radius_m` around a point `orbit_centre_ahead_m` ahead of it, so
        the robot never passes between ball and goal) plus `heading_cost_m_per_rad` × the heading error.
        Steps that would walk the feet into the ball are left out. Near the kick point a table must
        shorten the way by `orbit_min_gain_m`; when none does, the robot kicks, and when the ball is not
        yet roughly at the foot (twice the kick tolerance) it steps back to make room instead."""
        moves, p = self.moves, self.moves.parameters
        along = np.array([math.cos(shoot_heading_rad), math.sin(shoot_heading_rad)])
        centre = ball_m + p.orbit_centre_ahead_m * along
        end = np.array([kick_pose.x_m, kick_pose.y_m])

        def way_left_m(pose: RobotPose) -> float:
            around = way_around(np.array([pose.x_m, pose.y_m]), end, centre, p.orbit_radius_m)
            return around + p.heading_cost_m_per_rad * abs(wrap_angle(shoot_heading_rad - pose.yaw_rad))

        now = way_left_m(robot)
        ball_r = to_robot(robot, ball_m)
        free = [w for w in moves.walks if not moves.pushes_ball(ball_r, w) and moves.stays_in_play(robot, w)]
        options = sorted(
            (way_left_m(compose(robot, c.dx_m, c.dy_m, c.dyaw_rad)), c.name) for c in (*moves.turns, *free)
        )
        offset = ball_r - moves.kick_point(foot)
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
        return Decision(moves.kicks[foot].name, State.ALIGN, "as close as the primitives get: kick")
