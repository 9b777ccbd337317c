"""Soccer episodes in MuJoCo: the `runtime.sim.episode` loop with the real tables, a simulated ball and
vision on rendered frames.

The robot stands on the field scene of `runtime.soccer.field` with the ball. Every table the strategy picks
is played by the `Player` (PD + gravity compensation at 1 kHz, guarded and supervised), continuing from
the state the previous one left; a head-only decision plays the standing table for `HEAD_MOTION_S`
while the head turns. The head is pointed during every table at the decision's yaw and pitch. After
every decision the left head camera is rendered (320×240, MuJoCo offscreen: set `MUJOCO_GL=egl` before
mujoco is first imported when there is no display) and `runtime.soccer.perception.observe_frame` feeds the
detections to the particle filter and the ball filter, with the camera pose from the measured joints
and the IMU. The kick is whatever the kicking foot does to the simulated ball.

The referee watches the ball every `REFEREE_EVERY` control periods: a goal or own goal ends the episode
when the table that caused it ends; a ball out of the field is put back 0.3 m inside at the end of the
table. A supervisor trip for a fall ends the episode as "fell". Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np

from runtime.backend import RobotState
from runtime.errors import ConfigurationError
from runtime.player import Player
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.sim.episode import STATIC_BALL, Episode, Outcome
from runtime.sim.field_scene import build_field_scene, place_robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.localization import LocalizationParameters, ParticleFilter
from runtime.soccer.perception import Observation, camera_pose_in_robot, observe_frame, robot_frame_of_soles
from runtime.soccer.strategy import Decision, Primitive, to_robot
from runtime.soccer.vision import VisionConfig, build_detector
from runtime.soccer.world_model import WorldModel
from runtime.table import JointTable

HEAD_MOTION_S = 1.0
"""Length of a head-only decision [s]."""
REFEREE_EVERY = 20
"""The referee looks at the ball every this many control periods."""
PATH_EVERY = 100
"""The true robot pose and ball are kept every this many control periods (for recordings)."""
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
            `VIDEO_PERIOD_S` in `video` (for recordings; 0.25 MB per image).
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
    ):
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
        super().__init__(
            field_description,
            [p for p in primitives if p.name != "stand"],
            WorldModel(localization, head_yaw, head_pitch, STATIC_BALL),
            role,
        )
        self.head_joints = (head_yaw, head_pitch)
        model = build_field_scene(
            robot, field_description, ball_m, start, vision.camera, (self.camera,)
        ).compile()
        self.sim = MujocoSim(robot, model)
        self.sim.reset(robot.q_standing_rad)
        place_robot(self.sim, start)
        self.state: RobotState = self.sim.read()
        self.player = Player(robot, self.sim)
        self.renderer = mujoco.Renderer(
            model, height=vision.camera.image_height_px, width=vision.camera.image_width_px
        )
        self.detector = build_detector(vision, field_description.feature_sizes())
        self._ball_qpos = int(model.joint("ball").qposadr[0])
        self._ball_qvel = int(model.joint("ball").dofadr[0])
        self._soles = [model.site(robot.sole_frame(side)).id for side in SIDES]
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
        self._verdict: Outcome | None = None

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
        """The referee (and the path log), run by the player before every command."""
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
            self.renderer.update_scene(self.sim.data, camera=self.camera)
            self.video.append((state.time_s, self.renderer.render().copy()))

    def _run(self, table: JointTable, decision: Decision, duration_s: float | None = None) -> Outcome | None:
        targets = dict(zip(self.head_joints, (decision.head_yaw_rad, decision.head_pitch_rad), strict=True))
        result = self.player.play(
            [table], duration_s, each_period=self._watch, start=self.state, joint_targets_rad=targets
        )
        self.state = result.last_state
        if result.fell:
            return "fell"
        if self._verdict is not None:
            return self._verdict
        if self.referee.judge(self.ball_xy_m()) == "out":
            self._put_ball(self.referee.put_back(self.ball_xy_m()))
        return None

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

    def observe(self) -> None:
        state = self.state
        self.world_model.update_state(state)
        started = time.perf_counter()
        self.renderer.update_scene(self.sim.data, camera=self.camera)
        image = self.renderer.render()
        self._timed("render", started)
        pose = camera_pose_in_robot(self.robot, state.q_rad, state.quat_torso_to_world_wxyz, self.camera)
        observation = observe_frame(self.world_model, self.detector, image, pose, state.time_s)
        ball = observation.detections.ball
        if ball is not None:
            robot, ball_xy = self.truth()
            truth_r = to_robot(robot, ball_xy)
            seen_r = ball.position_on_ground_m[:2]
            error_m = float(np.hypot(*(seen_r - truth_r)))
            self.ball_detections.append((float(np.hypot(*truth_r)), error_m, observation.ball_used))
        if self.keep_frames:
            self.frames.append(
                Frame(image.copy(), observation, self.world_model.localization.particles.copy())
            )
