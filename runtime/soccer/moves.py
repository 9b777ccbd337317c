"""The moves the soccer behaviours choose from: the primitives sorted by what they do (turns, walks,
forward walks, kicks), and how to pick the one that brings the robot towards a pose without walking
its feet into the ball or out of the play area.

Frames and units as `runtime.soccer.geometry`: field frame F, robot frame R; lengths [m], angles
[rad]. A primitive's displacement is its table's `net_displacement` (`runtime.soccer.primitive`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from runtime.errors import ConfigurationError
from runtime.maths.angles import wrap_angle
from runtime.soccer.field import RobotPose
from runtime.soccer.geometry import compose, to_field, to_robot
from runtime.soccer.primitive import Foot, Primitive
from runtime.soccer.strategy_parameters import StrategyParameters


class Moves:
    """The primitives by kind, and the choice of a move towards a target (`go_to`)."""

    def __init__(self, primitives: Sequence[Primitive], parameters: StrategyParameters | None = None):
        self.primitives = {p.name: p for p in primitives}
        self.parameters = parameters or StrategyParameters()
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
        self.near_target_m: np.ndarray | None = None
        """The target (x, y) in F last approached with short steps (see `near_hysteresis_m`)."""

    def kick_point(self, foot: Foot) -> np.ndarray:
        """Where the ball must be in R for a kick with `foot` [m]."""
        x, y = self.parameters.kick_point_m
        return np.array([x, y if foot == "left" else -y])

    def kick_pose(self, ball_m: np.ndarray, heading_rad: float, foot: Foot) -> RobotPose:
        """The robot pose in F that puts the ball at `foot`'s kick point, heading `heading_rad`."""
        pose = RobotPose(0.0, 0.0, heading_rad)
        offset = to_field(pose, self.kick_point(foot))
        return RobotPose(float(ball_m[0] - offset[0]), float(ball_m[1] - offset[1]), heading_rad)

    def go_to(
        self,
        robot: RobotPose,
        target: RobotPose,
        tolerance_m: float,
        ball_m: np.ndarray,
        heading: bool = True,
    ) -> tuple[str | None, str]:
        """The primitive that brings `robot` towards `target` (position, then heading), or None when there.

        Far (> `near_m`, with hysteresis): turn until the target is within `face_tolerance_rad`, then the
        longest forward walk that does not overshoot (`_walk_to`). Near: first the heading, then the
        short step that leaves the smallest position error (`_step_to`). With `heading` False the
        target's heading is not turned to (a way point)."""
        p = self.parameters
        target_xy = np.array([target.x_m, target.y_m])
        error = to_robot(robot, target_xy)
        distance = float(np.linalg.norm(error))
        kept = self.near_target_m
        same_target = kept is not None and float(np.linalg.norm(kept - target_xy)) < p.near_hysteresis_m
        near = distance <= p.near_m + (p.near_hysteresis_m if same_target else 0.0)
        self.near_target_m = target_xy if near else None
        if not near:
            return self._walk_to(robot, error)
        heading_error = wrap_angle(target.yaw_rad - robot.yaw_rad)
        if heading and abs(heading_error) > p.kick_heading_tolerance_rad:
            return self.turn(heading_error).name, f"turn to {math.degrees(target.yaw_rad):+.0f} deg"
        return self._step_to(robot, error, tolerance_m, ball_m)

    def _walk_to(self, robot: RobotPose, error_m: np.ndarray) -> tuple[str, str]:
        """Far from a target `error_m` away (in R): face it, then the longest forward walk that ends 0.3 m
        or more short of it and keeps in play (else the shortest)."""
        distance = float(np.linalg.norm(error_m))
        bearing = math.atan2(error_m[1], error_m[0])
        if abs(bearing) > self.parameters.face_tolerance_rad:
            return self.turn(bearing).name, f"face the target ({math.degrees(bearing):+.0f} deg)"
        fitting = [f for f in self.forwards if f.dx_m <= distance - 0.3] or self.forwards[:1]
        walk = next((f for f in reversed(fitting) if self.stays_in_play(robot, f)), fitting[0])
        return walk.name, f"walk to the target ({distance:.2f} m)"

    def _step_to(
        self, robot: RobotPose, error_m: np.ndarray, tolerance_m: float, ball_m: np.ndarray
    ) -> tuple[str | None, str]:
        """Near a target `error_m` away (in R): None when within `tolerance_m`; else the translation
        primitive (forward, backward, side, diagonal) that leaves the smallest position error, if it
        reduces it, among those that do not walk the feet into the ball at `ball_m` (in F); when only
        such steps would help, a step that does not (backward first) makes room."""
        tol = np.array([tolerance_m, min(tolerance_m, self.parameters.kick_tolerance_m[1])])
        if np.all(np.abs(error_m) <= tol):
            return None, "there"
        ball_r = to_robot(robot, ball_m)
        free = [w for w in self.walks if not self.pushes_ball(ball_r, w) and self.stays_in_play(robot, w)]
        best, best_cost = None, float(np.linalg.norm(error_m / tol))
        for walk in free:
            cost = float(np.linalg.norm((error_m - [walk.dx_m, walk.dy_m]) / tol))
            if cost < best_cost - 1e-9:
                best, best_cost = walk, cost
        if best is not None:
            return best.name, f"step {best.name} ({error_m[0]:+.2f}, {error_m[1]:+.2f}) m"
        blocked = len(free) < len(self.walks)
        room = sorted(free, key=lambda w: (w.dx_m >= 0, -float(np.linalg.norm(ball_r - [w.dx_m, w.dy_m]))))
        if blocked and room:
            return room[0].name, f"make room: {room[0].name} (the ball is in the way)"
        return None, "no primitive gets closer"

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

    def turn(self, angle_rad: float) -> Primitive:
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
