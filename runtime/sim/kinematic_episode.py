"""Kinematic soccer episodes: the `runtime.sim.episode` loop without dynamics or rendering.

Each chosen table moves the true robot by its `net_displacement` (in R at its start) plus Gaussian
noise proportional to the motion; a kick table moves the ball `kick_distance_m` along the robot's
heading (with noise) when the ball lies at the kicking foot. After every decision the robot "sees"
synthetic detections: white-line points and goal posts within its camera's horizontal field of view
around the head yaw (to the real `ParticleFilter`) and the ball (to the real `WorldModel` ball filter),
all with noise. Time is the sum of the tables' durations plus `head_motion_s` per head-only decision.
The head pitch is not modelled. Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.sim.episode import STATIC_BALL, Episode, EpisodeResult, Outcome
from runtime.soccer.decision import Decision
from runtime.soccer.field import FieldDescription, RobotPose, field_lines
from runtime.soccer.geometry import compose, to_robot
from runtime.soccer.localization import LocalizationParameters, ParticleFilter, PostObservation
from runtime.soccer.primitive import Primitive
from runtime.soccer.world_model import WorldModel


@dataclass(frozen=True)
class KinematicModel:
    """Noise and sensing of the kinematic episode. Lengths [m], angles [rad], times [s]."""

    translation_noise_per_m: float = 0.05
    """Std of the true motion's error per metre walked (and per rad turned, in m)."""
    rotation_noise_per_rad: float = 0.05
    rotation_noise_per_m: float = 0.03
    kick_distance_m: float = 1.6
    """How far the shipped kick rolls the ball in MuJoCo [m]."""
    kick_distance_sigma_m: float = 0.15
    kick_direction_sigma_rad: float = math.radians(5)
    kick_reach_m: tuple[float, float] = (0.08, 0.07)
    """How far (x, y) from the foot's kick point the ball may be for the kick to hit it."""
    kick_point_m: tuple[float, float] = (0.21, 0.09)
    half_fov_rad: float = math.radians(35)
    ball_range_m: float = 10.0
    line_range_m: float = 3.5
    post_range_m: float = 7.0
    ball_sigma_m: float = 0.03
    ball_sigma_per_m: float = 0.04
    line_sigma_m: float = 0.03
    post_bearing_sigma_rad: float = math.radians(2)
    post_distance_sigma_per_m: float = 0.05
    head_motion_s: float = 1.0
    line_spacing_m: float = 0.15


def _line_points(field_description: FieldDescription, spacing_m: float) -> np.ndarray:
    """Points (N, 2) along every white centre-line in F, `spacing_m` apart [m]."""
    lines = field_lines(field_description)
    points = []
    for start, end in lines.segments_m:
        n = max(2, int(np.linalg.norm(end - start) / spacing_m) + 1)
        points.append(start + np.linspace(0.0, 1.0, n)[:, None] * (end - start))
    n = int(2 * math.pi * lines.circle_radius_m / spacing_m)
    angles = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    points.append(
        lines.circle_centre_m + lines.circle_radius_m * np.stack([np.cos(angles), np.sin(angles)], 1)
    )
    return np.concatenate(points)


class KinematicEpisode(Episode):
    """One robot on the field with a ball; see the module docstring."""

    def __init__(
        self,
        field_description: FieldDescription,
        primitives: Sequence[Primitive],
        robot: RobotPose,
        ball_m: np.ndarray,
        rng: np.random.Generator,
        model: KinematicModel | None = None,
        particle_count: int = 200,
        role: Literal["attacker", "defender"] = "attacker",
    ):
        localization = ParticleFilter(
            field_description, LocalizationParameters(particle_count=particle_count), rng
        )
        localization.reset(robot, std_xy_m=0.1, std_yaw_rad=math.radians(5))
        super().__init__(field_description, primitives, WorldModel(localization, 0, 0, STATIC_BALL), role)
        self.model = model or KinematicModel()
        self.rng = rng
        self.robot_truth = robot
        self.ball_m = np.asarray(ball_m, dtype=float).copy()
        self.head_yaw_rad = 0.0
        self._time_s = 0.0
        self.line_points_m = _line_points(field_description, self.model.line_spacing_m)
        self.posts: list[tuple[str, np.ndarray]] = [
            (colour, post) for colour, posts in localization.post_positions_m.items() for post in posts
        ]

    @property
    def time_s(self) -> float:
        return self._time_s

    def truth(self) -> tuple[RobotPose, np.ndarray]:
        return self.robot_truth, self.ball_m

    def _visible(self, points_in_robot: np.ndarray, range_m: float) -> np.ndarray:
        bearing = np.arctan2(points_in_robot[:, 1], points_in_robot[:, 0])
        off_axis = np.abs(
            np.arctan2(np.sin(bearing - self.head_yaw_rad), np.cos(bearing - self.head_yaw_rad))
        )
        distance = np.linalg.norm(points_in_robot, axis=1)
        visible: np.ndarray = (
            (off_axis <= self.model.half_fov_rad) & (distance <= range_m) & (distance > 0.05)
        )
        return visible

    def observe(self) -> None:
        """One camera frame of synthetic detections into the world model."""
        m = self.model
        c, s = math.cos(self.robot_truth.yaw_rad), math.sin(self.robot_truth.yaw_rad)
        rotation_f_to_r = np.array([[c, s], [-s, c]])
        origin = np.array([self.robot_truth.x_m, self.robot_truth.y_m])
        lines = (self.line_points_m - origin) @ rotation_f_to_r.T
        lines = lines[self._visible(lines, m.line_range_m)]
        lines = lines + self.rng.normal(scale=m.line_sigma_m, size=lines.shape)
        posts = []
        for colour, post in self.posts:
            relative = to_robot(self.robot_truth, post)
            if self._visible(relative[None], m.post_range_m)[0]:
                distance = float(np.linalg.norm(relative))
                posts.append(
                    PostObservation(
                        "yellow" if colour == "yellow" else "blue",
                        wrap_angle(
                            math.atan2(relative[1], relative[0])
                            + self.rng.normal(scale=m.post_bearing_sigma_rad)
                        ),
                        distance * (1 + self.rng.normal(scale=m.post_distance_sigma_per_m)),
                    )
                )
        localization = self.world_model.localization
        if len(lines) or posts:
            localization.update(lines if len(lines) else None, posts)
        ball = to_robot(self.robot_truth, self.ball_m)
        if self._visible(ball[None], m.ball_range_m)[0]:
            sigma = m.ball_sigma_m + m.ball_sigma_per_m * float(np.linalg.norm(ball))
            self.world_model.observe_ball(ball + self.rng.normal(scale=sigma, size=2), self.time_s)
        else:
            self.world_model.predict(self.time_s)

    def look(self, decision: Decision) -> Outcome | None:
        self.head_yaw_rad = decision.head_yaw_rad
        self._time_s += self.model.head_motion_s
        return None

    def play(self, primitive: Primitive, decision: Decision) -> Outcome | None:
        self.head_yaw_rad = decision.head_yaw_rad
        self._time_s += primitive.duration_s
        if primitive.kick_foot is not None:
            return self.kick(primitive)
        m = self.model
        t = primitive.translation_m
        sigma_t = m.translation_noise_per_m * t + 0.02 * abs(primitive.dyaw_rad)
        sigma_r = m.rotation_noise_per_rad * abs(primitive.dyaw_rad) + m.rotation_noise_per_m * t
        noise = self.rng.normal(size=3)
        self.robot_truth = compose(
            self.robot_truth,
            primitive.dx_m + sigma_t * noise[0],
            primitive.dy_m + sigma_t * noise[1],
            primitive.dyaw_rad + sigma_r * noise[2],
        )
        return None

    def kick(self, primitive: Primitive) -> Outcome | None:
        """Move the ball if it is at the kicking foot; "goal" or "own_goal" if it went in."""
        m = self.model
        x, y = m.kick_point_m
        point = np.array([x, y if primitive.kick_foot == "left" else -y])
        offset = to_robot(self.robot_truth, self.ball_m) - point
        if abs(offset[0]) > m.kick_reach_m[0] or abs(offset[1]) > m.kick_reach_m[1]:
            return None
        heading = self.robot_truth.yaw_rad + self.rng.normal(scale=m.kick_direction_sigma_rad)
        distance = max(0.0, m.kick_distance_m + self.rng.normal(scale=m.kick_distance_sigma_m))
        start = self.ball_m.copy()
        end = start + distance * np.array([math.cos(heading), math.sin(heading)])
        referee = self.referee
        for side in (1.0, -1.0):
            line = side * (referee.half_length_m + referee.ball_radius_m)
            if (end[0] - line) * side > 0 >= (start[0] - line) * side:  # wholly over this goal line
                y_cross = start[1] + (end[1] - start[1]) * (line - start[0]) / (end[0] - start[0])
                in_goal = np.array([line + side * 0.3, y_cross])
                verdict = referee.judge(in_goal)
                if verdict == "goal" or verdict == "own_goal":
                    self.ball_m = in_goal
                    return verdict
        if referee.judge(end) == "out":
            end = referee.put_back(end)
        self.ball_m = end
        return None


def run_kinematic_episode(
    field_description: FieldDescription,
    primitives: Sequence[Primitive],
    robot: RobotPose,
    ball_m: np.ndarray,
    seed: int = 0,
    time_limit_s: float = 900.0,
    model: KinematicModel | None = None,
) -> EpisodeResult:
    """One attacker episode from `robot` and `ball_m` (in F) with a seeded random generator."""
    episode = KinematicEpisode(
        field_description, primitives, robot, ball_m, np.random.default_rng(seed), model
    )
    return episode.run(time_limit_s)
