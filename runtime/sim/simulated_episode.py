"""Soccer episodes in MuJoCo: the `runtime.sim.episode` loop with the real tables, a simulated ball and
vision on rendered frames.

The robot stands on the field scene of `runtime.soccer.field` with the ball. Every table the strategy picks
is played by the `Player` (PD + gravity compensation at 1 kHz, guarded and supervised), continuing from
the state the previous one left; a head-only decision plays the standing table for `HEAD_MOTION_S`
while the head turns. The head is pointed during every table at the decision's yaw and pitch. After
every decision both head cameras are rendered (320×240, MuJoCo offscreen: set `MUJOCO_GL=egl` before
mujoco is first imported when there is no display) and `runtime.soccer.perception.observe_frame` feeds the
left camera's detections to the particle filter and the ball filter, with the camera poses from the
measured joints and the IMU; the right camera's ball cross-checks the left's distance (stereo). The kick is whatever the kicking foot does to the simulated ball.

The referee watches the ball every `REFEREE_EVERY` control periods: a goal or own goal ends the episode
when the table that caused it ends; a ball out of the field is put back 0.3 m inside at the end of the
table. A supervisor trip for a fall ends the episode as "fell", unless it has get-up tables: then the
on-board get-up sequence runs and the episode goes on when the robot stands (`runtime.sim.pushes`, which
also pushes the robot over at random with `pushes`). Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from runtime.backend import RobotState
from runtime.errors import ConfigurationError
from runtime.player import CONTINUE_RAMP_S, Player
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.sim.episode import STATIC_BALL, Episode, Outcome
from runtime.sim.field_scene import build_field_scene, camera_pose_from_mujoco, place_robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.pushes import EpisodeEvent, EpisodeGetUp, RandomPushes
from runtime.soccer.decision import Decision
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.geometry import to_robot
from runtime.soccer.localization import LocalizationParameters, ParticleFilter
from runtime.soccer.odometry import TableOdometry
from runtime.soccer.perception import (
    Observation,
    camera_pose_in_robot,
    express_in_robot,
    observe_frame,
    robot_frame_of_soles,
)
from runtime.soccer.primitive import Primitive
from runtime.soccer.vision import CameraPose, VisionConfig, build_detector
from runtime.soccer.world_model import WorldModel
from runtime.table import JointTable

HEAD_MOTION_S = 1.0
"""Length of a head-only decision [s]."""
REFEREE_EVERY = 20
"""The referee looks at the ball every this many control periods."""
PATH_EVERY = 100
"""The true robot pose and ball are kept every this many control periods (for recordings)."""
INDEPENDENT_VIEW_S = 0.5
"""Frames taken while walking count for the localization as one independent view per this time (each
`frame_period / INDEPENDENT_VIEW_S` of one: `ParticleFilter.update`'s weight) [s]: in half a second
the robot walks 10-15 cm and the head turns, so the lines it sees have moved across the image."""
TRACK_PERIOD_S = 0.1
"""The estimates are compared with the truth this often, frames or not (`tracking`) [s]."""
VIDEO_PERIOD_S = 1.0
"""With `keep_frames`, the head camera is also rendered this often while tables play (for recordings)."""


@dataclass(frozen=True)
class Frame:
    """One rendered camera frame, what perception made of it, and the particle cloud (x, y, yaw) after."""

    image_rgb: np.ndarray
    observation: Observation
    particles: np.ndarray


class SimulatedEpisode(Episode):
    """One robot and a ball in MuJoCo; see the module docstring.

    Args:
        tables: the joint tables the strategy may pick, by name (validated by the caller); `stand` (the
            standing table) must be among them, for head-only decisions.
        initial_guess: where the localization starts (default: the true start); `initial_std_m`,
            `initial_std_rad` its spread.
        role: "attacker" (Fig. 4) or "defender".
        keep_frames: keep every rendered `Frame` in `frames`, and a head-camera image every
            `VIDEO_PERIOD_S` in `video` (for recordings; 0.25 MB per image). Frames taken while a
            table plays are not kept (only their observations, in `walking_observations`).
        frame_rate_hz: 0 to see only after every decision, standing; else also this often while the
            tables play (vision while walking, docs/soccer.md), with the table's planned motion
            between frames as odometry (`runtime.soccer.odometry`).
        sim: the robot in a scene the caller built and placed (a team scene, `runtime.sim.team_episode`:
            its prefix names this robot's sites and cameras); None builds the one-robot field scene
            with the robot at `start`.
    """

    def __init__(
        self,
        robot: Robot,
        field_description: FieldDescription,
        vision: VisionConfig,
        tables: Mapping[str, JointTable],
        start: RobotPose,
        ball_m: np.ndarray,
        rng: np.random.Generator,
        initial_guess: RobotPose | None = None,
        initial_std_m: float = 0.2,
        initial_std_rad: float = math.radians(10),
        particle_count: int = 300,
        role: Literal["attacker", "defender"] = "attacker",
        keep_frames: bool = False,
        frame_rate_hz: float = 0.0,
        pushes: bool = False,
        getup_tables: Mapping[str, JointTable] | None = None,
        sim: MujocoSim | None = None,
    ):
        if frame_rate_hz < 0.0 or not math.isfinite(frame_rate_hz):
            raise ConfigurationError(f"expected a frame rate of 0 (off) or more [Hz], found {frame_rate_hz}")
        if "stand" not in tables:
            raise ConfigurationError("the tables need 'stand' (the standing table) for head motions")
        self.robot = robot
        self.tables = dict(tables)
        primitives = [Primitive.from_metadata(name, table.metadata) for name, table in tables.items()]
        localization = ParticleFilter(
            field_description, LocalizationParameters(particle_count=particle_count), rng
        )
        localization.reset(initial_guess or start, std_xy_m=initial_std_m, std_yaw_rad=initial_std_rad)
        if set(robot.head_joints) != {"yaw", "pitch"} or not robot.camera_frames:
            raise ConfigurationError(
                f"{robot.name}: a soccer episode needs a head with yaw and pitch joints and a camera "
                "(robot.yaml head: and cameras:)"
            )
        head_yaw, head_pitch = (robot.joint_index(robot.head_joints[role]) for role in ("yaw", "pitch"))
        self.camera = robot.camera_frames[0]
        self.second_camera = robot.camera_frames[1] if len(robot.camera_frames) > 1 else None
        """The other camera of the stereo pair, if the head has one: its ball cross-checks the first
        camera's (`observe_frame`)."""
        super().__init__(
            field_description,
            [p for p in primitives if p.name != "stand"],
            WorldModel(localization, head_yaw, head_pitch, STATIC_BALL),
            role,
        )
        self.head_joints = (head_yaw, head_pitch)
        if sim is None:
            model = build_field_scene(
                robot, field_description, ball_m, start, vision.camera, robot.camera_frames[:2]
            ).compile()
            sim = MujocoSim(robot, model)
            sim.reset(robot.q_standing_rad)
            place_robot(sim, start)
        model = sim.model
        self.sim = sim
        self.state: RobotState = self.sim.read()
        self.player = Player(robot, self.sim)
        self.renderer = mujoco.Renderer(
            model, height=vision.camera.image_height_px, width=vision.camera.image_width_px
        )
        self.detector = build_detector(vision, field_description.feature_sizes())
        self._ball_qpos = int(model.joint("ball").qposadr[0])
        self._ball_qvel = int(model.joint("ball").dofadr[0])
        self._soles = [model.site(sim.prefix + robot.sole_frame(side)).id for side in SIDES]
        self.keep_frames = keep_frames
        self.frames: list[Frame] = []
        self.video: list[tuple[float, np.ndarray]] = []
        """(time [s], image) of the head camera every `VIDEO_PERIOD_S`, with `keep_frames`."""
        self.ball_detections: list[tuple[float, float, bool]] = []
        """Every ball detection against the truth, in R: (true distance [m], error of the ground point
        [m], whether perception used it)."""
        self.path: list[tuple[float, float, float, float, float, float]] = []
        """The truth every `PATH_EVERY` periods: (time [s], x [m], y [m], yaw [rad]) of R and the
        ball's (x [m], y [m]) in F."""
        self.tracking: list[tuple[float, float, float, float]] = []
        """Every `TRACK_PERIOD_S`: (time [s], position error [m], |heading error| [rad], ball error [m],
        NaN without a ball estimate) of the world model's estimates against the truth."""
        self.walking_observations: list[Observation] = []
        """With `frame_rate_hz`: what every frame taken while a table played gave."""
        self.camera_rates_rad_s: list[float] = []
        """The true angular speed of the left camera at every frame taken while a table played [rad/s]
        (the motion blur a given exposure would cause: rate × exposure × focal length [px])."""
        self.camera_pose_errors: list[tuple[float, float]] = []
        """At every frame taken while a table played: (position [m], angle [rad]) of the left camera's
        pose in R from the measured joints and IMU against MuJoCo's camera in the true R."""
        self.frames_seen = 0
        """Frames perceived, after decisions and while tables played."""
        self.frame_period_s = 1.0 / frame_rate_hz if frame_rate_hz > 0.0 else math.inf
        self._next_frame_s = self.frame_period_s
        self._odometry: TableOdometry | None = None
        self._ramp_rows = round(CONTINUE_RAMP_S / self.sim.period_s)
        self._camera_site = model.site(sim.prefix + self.camera).id
        self._verdict: Outcome | None = None
        self.pushes = RandomPushes(self.sim, np.random.default_rng(rng.integers(2**32))) if pushes else None
        """Random pushes on the torso (`runtime.sim.pushes`), or None."""
        self.getup = None if getup_tables is None else EpisodeGetUp(self.sim, self.player, getup_tables)
        """Getting up after a fall (`runtime.sim.pushes`); None: a fall ends the episode."""
        self.events: list[EpisodeEvent] = []
        """Pushes, falls and every step of getting up, in time order."""

    def close(self) -> None:
        self.renderer.close()

    # -- ground truth ---------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        return float(self.sim.data.time)

    def ball_xy_m(self) -> np.ndarray:
        return self.sim.data.qpos[self._ball_qpos : self._ball_qpos + 2].copy()

    def truth(self) -> tuple[RobotPose, np.ndarray]:
        data = self.sim.data
        origin, yaw = robot_frame_of_soles(
            data.site_xpos[self._soles], data.site_xmat[self._soles].reshape(2, 3, 3)
        )
        return RobotPose(float(origin[0]), float(origin[1]), yaw), self.ball_xy_m()

    # -- acting ---------------------------------------------------------------------------------

    def _watch(self, k: int, state: RobotState) -> None:
        """The referee (and the path log, and the pushes), run by the player before every command."""
        if self.pushes is not None and (push := self.pushes.apply(state.time_s)) is not None:
            self.events.append(push)
        if k % REFEREE_EVERY == 0 and self._verdict is None:
            verdict = self.referee.judge(self.ball_xy_m())
            if verdict == "goal" or verdict == "own_goal":
                self._verdict = verdict
        if k % PATH_EVERY == 0:
            robot, ball = self.truth()
            self.path.append(
                (state.time_s, robot.x_m, robot.y_m, robot.yaw_rad, float(ball[0]), float(ball[1]))
            )
        if self.keep_frames and state.time_s >= len(self.video) * VIDEO_PERIOD_S:
            self.video.append((state.time_s, self._render(self.camera)))
        if state.time_s >= len(self.tracking) * TRACK_PERIOD_S:
            self._track(state.time_s)
        if self._odometry is not None and state.time_s >= self._next_frame_s:
            while self._next_frame_s <= state.time_s:
                self._next_frame_s += self.frame_period_s
            started = time.perf_counter()
            self._frame_while_playing(k, state, self._odometry)
            self._timed("frames while playing", started)

    def _track(self, time_s: float) -> None:
        """One `tracking` row: the estimates against the truth now."""
        robot, ball = self.truth()
        estimate = self.world_model.robot_pose
        seen = self.world_model.ball()
        self.tracking.append(
            (
                time_s,
                math.hypot(estimate.x_m - robot.x_m, estimate.y_m - robot.y_m),
                abs(math.remainder(estimate.yaw_rad - robot.yaw_rad, math.tau)),
                math.nan if seen is None else float(np.hypot(*(np.asarray(seen.position_m) - ball))),
            )
        )

    def _frame_while_playing(self, k: int, state: RobotState, odometry: TableOdometry) -> None:
        """A frame at period k of a table: the table's planned motion since the last frame into the
        localization, then both cameras at the measured joints and IMU of this instant."""
        part = odometry.advance(k - self._ramp_rows)
        if part.share > 0.0:
            self.world_model.localization.predict(part.dx_m, part.dy_m, part.dyaw_rad, part.share)
        velocity = np.zeros(6)
        mujoco.mj_objectVelocity(
            self.sim.model, self.sim.data, mujoco.mjtObj.mjOBJ_SITE, self._camera_site, velocity, 0
        )
        self.camera_rates_rad_s.append(float(np.linalg.norm(velocity[:3])))
        self.camera_pose_errors.append(self._camera_pose_error(state))
        _, observation = self._perceive(state, min(1.0, self.frame_period_s / INDEPENDENT_VIEW_S))
        self.walking_observations.append(observation)

    def _camera_pose_error(self, state: RobotState) -> tuple[float, float]:
        """The measured left camera pose in R against the truth: position [m] and angle [rad] apart."""
        data = self.sim.data
        origin, yaw = robot_frame_of_soles(
            data.site_xpos[self._soles], data.site_xmat[self._soles].reshape(2, 3, 3)
        )
        truth = express_in_robot(
            camera_pose_from_mujoco(self.sim.model, data, self.sim.prefix + self.camera), origin, yaw
        )
        measured = self._camera_pose(state, self.camera)
        relative = measured.rotation_camera_to_world.T @ truth.rotation_camera_to_world
        angle = math.acos(float(np.clip((np.trace(relative) - 1.0) / 2.0, -1.0, 1.0)))
        return float(np.linalg.norm(measured.position_m - truth.position_m)), angle

    def odometry(self, primitive: Primitive) -> None:
        if self._odometry is None:  # no frames while it played: its net displacement at once
            super().odometry(primitive)
            return
        part = self._odometry.rest()
        self._odometry = None
        if part.share > 0.0:
            self.world_model.localization.predict(part.dx_m, part.dy_m, part.dyaw_rad, part.share)

    def _run(self, table: JointTable, decision: Decision, duration_s: float | None = None) -> Outcome | None:
        targets = dict(zip(self.head_joints, (decision.head_yaw_rad, decision.head_pitch_rad), strict=True))
        self._odometry = TableOdometry(table) if math.isfinite(self.frame_period_s) else None
        result = self.player.play(
            [table],
            duration_s,
            each_period=self._watch,
            start=self.state,
            joint_targets_rad=targets,
            stop_when_safe=self.getup is not None,
        )
        self.state = result.last_state
        if result.fell:
            return self._after_fall(result.safety_events[-1].detail)
        if self._verdict is not None:
            return self._verdict
        if self.referee.judge(self.ball_xy_m()) == "out":
            self._put_ball(self.referee.put_back(self.ball_xy_m()))
        return None

    def _after_fall(self, detail: str) -> Outcome | None:
        """A fall: the episode ends ("fell") unless the robot gets up (`getup_tables`), then it goes on."""
        if self.getup is None:
            return "fell"
        if self.pushes is not None:
            self.pushes.stop()
        before = len(self.getup.events)
        stood, self.state = self.getup.after_fall(self.state, detail)
        self.events.extend(self.getup.events[before:])
        return None if stood else "fell"

    def _put_ball(self, xy_m: np.ndarray) -> None:
        data = self.sim.data
        data.qpos[self._ball_qpos : self._ball_qpos + 2] = xy_m
        data.qvel[self._ball_qvel : self._ball_qvel + 6] = 0.0
        mujoco.mj_forward(self.sim.model, data)

    def play(self, primitive: Primitive, decision: Decision) -> Outcome | None:
        return self._run(self.tables[primitive.name], decision)

    def look(self, decision: Decision) -> Outcome | None:
        return self._run(self.tables["stand"], decision, HEAD_MOTION_S)

    # -- seeing ---------------------------------------------------------------------------------

    def _camera_pose(self, state: RobotState, camera: str) -> CameraPose:
        """A head camera's pose in R from the measured joints and IMU of `state`."""
        return camera_pose_in_robot(self.robot, state.q_rad, state.quat_torso_to_world_wxyz, camera)

    def _render(self, camera: str) -> np.ndarray:
        """The current frame of one head camera (8-bit RGB, a copy)."""
        self.renderer.update_scene(self.sim.data, camera=self.sim.prefix + camera)
        return self.renderer.render().copy()

    def observe(self) -> None:
        image, observation = self._perceive(self.state)
        if self.keep_frames:
            self.frames.append(Frame(image, observation, self.world_model.localization.particles.copy()))

    def _perceive(self, state: RobotState, evidence_weight: float = 1.0) -> tuple[np.ndarray, Observation]:
        """Both head cameras now, with their poses from the measured joints and IMU of `state`, into the
        world model (its lines and posts with `evidence_weight`, `observe_frame`); every detected ball
        is logged against the truth. Returns the left image and the observation."""
        self.world_model.update_state(state)
        started = time.perf_counter()
        image = self._render(self.camera)
        self._timed("render", started)

        second_render_s = 0.0

        def second_camera(name: str) -> tuple[np.ndarray, CameraPose]:
            nonlocal second_render_s
            started = time.perf_counter()
            second_image = self._render(name)
            second_render_s = time.perf_counter() - started
            return second_image, self._camera_pose(state, name)

        started = time.perf_counter()
        observation = observe_frame(
            self.world_model,
            self.detector,
            image,
            self._camera_pose(state, self.camera),
            state.time_s,
            None if self.second_camera is None else functools.partial(second_camera, self.second_camera),
            evidence_weight,
        )
        self.wall_s["render"] += second_render_s
        self.wall_s["vision"] = (
            self.wall_s.get("vision", 0.0) + time.perf_counter() - started - second_render_s
        )
        self.frames_seen += 1
        ball = observation.detections.ball
        if ball is not None:
            robot, ball_xy = self.truth()
            truth_r = to_robot(robot, ball_xy)
            seen_r = ball.position_on_ground_m[:2]
            error_m = float(np.hypot(*(seen_r - truth_r)))
            self.ball_detections.append((float(np.hypot(*truth_r)), error_m, observation.ball_used))
        return image, observation
