"""The world model: what every behaviour module reads about the robot, the ball and the team.

Fed by motion (odometry into the localization), vision (line points and posts into the localization,
ball detections into the ball filter), the IMU and joint sensors (`RobotState`), and communication
(`runtime.soccer.team_message`).

Frames and units: field frame F and robot ground frame R as in `runtime.soccer.localization`; lengths [m],
angles [rad], velocities [m/s], times [s] on the robot's clock (`RobotState.time_s` or whatever clock
the caller uses consistently).

- Robot pose: the localization's estimate (`ParticleFilter.estimate`).
- Ball: a constant-velocity Kalman filter in F, state (x, y, vx, vy); a detection (a ground point in R)
  is put into F by the current pose estimate, with a measurement noise that grows with its range and
  with the pose's uncertainty. The process noise is a white acceleration (rolling friction, kicks).
- Attitude: the torso's roll, pitch, yaw from the IMU quaternion (`RobotState.quat_torso_to_world_wxyz`,
  ZYX Euler angles; the yaw is the IMU's own, drifting, not the field heading), and the head's yaw and
  pitch joint angles from `RobotState.q_rad`.
- Team: the latest message of every team-mate, with its arrival time; older sequence numbers ignored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from runtime.backend import RobotState
from runtime.maths.angles import wrap_angle
from runtime.maths.rotations import rpy_of_quat_wxyz
from runtime.soccer.field import RobotPose
from runtime.soccer.localization import ParticleFilter, PoseEstimate
from runtime.soccer.team_message import Role, TeamMessage, TeamReceiver


@dataclass(frozen=True)
class BallFilterParameters:
    """Tuning of the ball filter."""

    acceleration_sigma_m_s2: float = 1.0
    """White acceleration of the constant-velocity model [m/s²]."""
    measurement_sigma_m: float = 0.05
    """Position noise of a detection at range 0 [m]."""
    measurement_sigma_per_m: float = 0.04
    """Its growth with the range from the robot [m per m]."""
    initial_velocity_sigma_m_s: float = 1.0
    velocity_decay_s: float = math.inf
    """Time constant of the ball's slowing down (rolling friction) [s]; inf: constant velocity."""
    position_diffusion_m2_s: float = 0.0
    """Random-walk variance added to the position per second [m²/s]: a ball that robots nudge while it
    lies (mostly) still, with no drift of the estimate."""
    gate_sigma: float = 5.0
    """A detection farther than this many σ (Mahalanobis) from the prediction restarts the filter."""


class BallFilter:
    """Constant-velocity Kalman filter of the ball in F: state (x, y, vx, vy) [m, m/s], covariance P."""

    def __init__(self, parameters: BallFilterParameters | None = None):
        self.parameters = parameters or BallFilterParameters()
        self.state = np.zeros(4)
        self.covariance = np.eye(4) * 1e6
        self.time_s: float | None = None
        self.initialized = False

    def predict(self, time_s: float) -> None:
        """Advance the state to `time_s` (no-op before the first measurement or backwards in time)."""
        if self.time_s is None or time_s <= self.time_s:
            return
        dt = time_s - self.time_s
        transition = np.eye(4)
        decay_s = self.parameters.velocity_decay_s
        if math.isinf(decay_s):
            transition[0, 2] = transition[1, 3] = dt
        else:  # v(t) = v0 exp(−t/τ), so the ball rolls v0 τ (1 − exp(−dt/τ)) further
            transition[0, 2] = transition[1, 3] = decay_s * -math.expm1(-dt / decay_s)
            transition[2, 2] = transition[3, 3] = math.exp(-dt / decay_s)
        q = self.parameters.acceleration_sigma_m_s2**2
        block = q * np.array([[dt**4 / 4, dt**3 / 2], [dt**3 / 2, dt**2]])
        noise = np.zeros((4, 4))
        noise[np.ix_([0, 2], [0, 2])] = block
        noise[np.ix_([1, 3], [1, 3])] = block
        noise[0, 0] += self.parameters.position_diffusion_m2_s * dt
        noise[1, 1] += self.parameters.position_diffusion_m2_s * dt
        self.state = transition @ self.state
        self.covariance = transition @ self.covariance @ transition.T + noise
        self.time_s = time_s

    def update(self, position_m: np.ndarray, covariance_m2: np.ndarray, time_s: float) -> None:
        """Fuse a measured ball position (2,) in F [m] with covariance (2, 2) [m²] taken at `time_s`."""
        z = np.asarray(position_m, dtype=float)
        if not self.initialized:
            self._start(z, covariance_m2, time_s)
            return
        self.predict(time_s)
        h = np.zeros((2, 4))
        h[0, 0] = h[1, 1] = 1.0
        innovation = z - h @ self.state
        s = h @ self.covariance @ h.T + covariance_m2
        if float(innovation @ np.linalg.solve(s, innovation)) > self.parameters.gate_sigma**2:
            self._start(z, covariance_m2, time_s)  # the ball was moved (or a false detection): start anew
            return
        gain = self.covariance @ h.T @ np.linalg.inv(s)
        self.state = self.state + gain @ innovation
        self.covariance = (np.eye(4) - gain @ h) @ self.covariance
        self.covariance = (self.covariance + self.covariance.T) / 2

    def _start(self, z: np.ndarray, covariance_m2: np.ndarray, time_s: float) -> None:
        self.state = np.array([z[0], z[1], 0.0, 0.0])
        self.covariance = np.zeros((4, 4))
        self.covariance[:2, :2] = covariance_m2
        self.covariance[2:, 2:] = np.eye(2) * self.parameters.initial_velocity_sigma_m_s**2
        self.time_s = time_s
        self.initialized = True


@dataclass(frozen=True)
class BallEstimate:
    """The ball in F: position [m], velocity [m/s], their covariance (4, 4), the last sighting [s]."""

    position_m: np.ndarray
    velocity_m_s: np.ndarray
    covariance: np.ndarray
    last_seen_s: float
    seen_by_self: bool
    """False when the estimate comes from a team-mate's message."""

    def age_s(self, now_s: float) -> float:
        return now_s - self.last_seen_s


@dataclass(frozen=True)
class Attitude:
    """Torso attitude from the IMU (ZYX Euler) and head joint angles [rad]."""

    torso_roll_rad: float
    torso_pitch_rad: float
    torso_yaw_rad: float
    head_yaw_rad: float
    head_pitch_rad: float


@dataclass(frozen=True)
class TeamMate:
    """A team-mate's latest message and when it arrived (receiver's clock) [s]."""

    message: TeamMessage
    received_s: float


class WorldModel:
    """Everything the behaviours read; see the module docstring."""

    def __init__(
        self,
        localization: ParticleFilter,
        head_yaw_index: int,
        head_pitch_index: int,
        ball_parameters: BallFilterParameters | None = None,
        team_timeout_s: float = 2.0,
    ):
        self.localization = localization
        self.head_yaw_index = head_yaw_index
        self.head_pitch_index = head_pitch_index
        self.ball_filter = BallFilter(ball_parameters)
        self.team_timeout_s = team_timeout_s
        self.time_s = 0.0
        self.last_ball_seen_s = -math.inf
        self.last_ball_missed_s = -math.inf
        """When the ball was last not seen where the estimate put it, in plain view [s]."""
        self.attitude = Attitude(0.0, 0.0, 0.0, 0.0, 0.0)
        self.team: dict[int, TeamMate] = {}

    # ------------------------------------------------------------------------------------------
    # Inputs

    def update_state(self, state: RobotState) -> None:
        """Clock, IMU attitude and head joint angles from one sensor reading."""
        self.time_s = state.time_s
        roll, pitch, yaw = rpy_of_quat_wxyz(state.quat_torso_to_world_wxyz).tolist()
        self.attitude = Attitude(
            roll,
            pitch,
            yaw,
            float(state.q_rad[self.head_yaw_index]),
            float(state.q_rad[self.head_pitch_index]),
        )

    def observe_ball(self, ball_in_robot_m: np.ndarray, time_s: float) -> None:
        """A ball detection: its ground point (x, y[, z]) in R [m] at `time_s` (e.g. the detector's
        `position_on_ground_m` with the camera pose in R). Put into F by the pose estimate."""
        self.time_s = max(self.time_s, time_s)
        relative = np.asarray(ball_in_robot_m, dtype=float)[:2]
        pose = self.localization.estimate()
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        rotation = np.array([[c, -s], [s, c]])
        position = np.array([pose.x_m, pose.y_m]) + rotation @ relative
        distance = float(np.hypot(*relative))
        p = self.ball_filter.parameters
        sigma = p.measurement_sigma_m + p.measurement_sigma_per_m * distance
        # the detection's own noise, plus the pose's position spread and its heading spread at that range
        covariance = np.eye(2) * (sigma**2 + pose.std_x_m**2 + pose.std_y_m**2)
        across = rotation @ np.array([-relative[1], relative[0]])  # d(position)/d(yaw)
        covariance += np.outer(across, across) * pose.std_yaw_rad**2
        self.ball_filter.update(position, covariance, time_s)
        self.last_ball_seen_s = time_s

    def missed_ball(self, time_s: float) -> None:
        """The ball was not seen where the estimate put it, in plain view: forget the own estimate (the
        ball was kicked or pushed away); the strategy then searches unless a team-mate sees it."""
        self.time_s = max(self.time_s, time_s)
        self.ball_filter = BallFilter(self.ball_filter.parameters)
        self.last_ball_seen_s = -math.inf
        self.last_ball_missed_s = time_s

    def kicked(self, time_s: float) -> None:
        """A kick table ended at `time_s` [s]: the ball it struck (or nudged) is no longer where the own
        estimate put it, at the foot, so forget that estimate and every sighting before the kick (as
        `missed_ball`). Only a ball seen after the kick (by this robot or a team-mate) is kicked again;
        the estimate at the foot is out of view while the head looks where the kick should send the
        ball, so it would never be missed and the robot would kick at it again and again."""
        self.missed_ball(time_s)

    def predict(self, time_s: float) -> None:
        """Advance the clock and the ball filter to `time_s` [s]."""
        self.time_s = max(self.time_s, time_s)
        self.ball_filter.predict(time_s)

    def ingest(self, message: TeamMessage, received_s: float) -> None:
        """A team-mate's message; a lower sequence number than the one kept is ignored (reordered)."""
        kept = self.team.get(message.robot_id)
        if (
            kept is not None
            and message.sequence <= kept.message.sequence
            and (kept.message.sequence - message.sequence < 2**31)
        ):
            return
        self.team[message.robot_id] = TeamMate(message, received_s)

    def poll(self, receiver: TeamReceiver, received_s: float) -> int:
        """Ingest every waiting message of a `TeamReceiver`; returns how many arrived."""
        messages = receiver.receive_all()
        for message in messages:
            self.ingest(message, received_s)
        return len(messages)

    # ------------------------------------------------------------------------------------------
    # Outputs

    @property
    def pose(self) -> PoseEstimate:
        """The robot's pose in F with its spread and confidence."""
        return self.localization.estimate()

    @property
    def robot_pose(self) -> RobotPose:
        return self.localization.estimate().pose

    def ball(self) -> BallEstimate | None:
        """Own ball estimate predicted to now; else the most certain team-mate's (if any, within the team
        timeout, seen after this robot last missed the ball in plain view: its spread and age,
        `_shared_ball_variance_m2`); None if nobody has seen it."""
        if self.ball_filter.initialized:
            self.ball_filter.predict(self.time_s)
            state = self.ball_filter.state
            return BallEstimate(
                state[:2].copy(),
                state[2:].copy(),
                self.ball_filter.covariance.copy(),
                self.last_ball_seen_s,
                True,
            )
        shared = [  # a mate's ball seen before this robot missed it in plain view is no evidence
            mate
            for mate in self.active_team_mates()
            if mate.message.ball_valid
            and math.isfinite(mate.message.ball_age_s)
            and mate.received_s - mate.message.ball_age_s > self.last_ball_missed_s
        ]
        if not shared:
            return None
        spreads = [self._shared_ball_variance_m2(mate) for mate in shared]
        best = shared[int(np.argmin(spreads))]
        message = best.message
        age = message.ball_age_s + (self.time_s - best.received_s)
        covariance = np.eye(4) * min(spreads)
        covariance[2:, 2:] = np.eye(2) * self.ball_filter.parameters.initial_velocity_sigma_m_s**2
        return BallEstimate(
            np.array([message.ball_x_m, message.ball_y_m]),
            np.array([message.ball_vx_m_s, message.ball_vy_m_s]),
            covariance,
            self.time_s - age,
            False,
        )

    def _shared_ball_variance_m2(self, mate: TeamMate) -> float:
        """The variance per axis of a team-mate's ball now [m²]: the sender's own spread (its message's
        `ball_confidence` is exp(−σ), σ² the trace of its position covariance, which holds its pose
        error) split over the two axes, plus this robot's ball diffusion over the time since the mate
        saw the ball."""
        message = mate.message
        sigma_m = -math.log(max(message.ball_confidence, 1e-6))
        age_s = message.ball_age_s + (self.time_s - mate.received_s)
        return sigma_m**2 / 2 + self.ball_filter.parameters.position_diffusion_m2_s * max(age_s, 0.0)

    def ball_in_robot(self) -> np.ndarray | None:
        """The ball's position (x, y) in R [m] from the estimates, or None."""
        ball = self.ball()
        if ball is None:
            return None
        pose = self.localization.estimate()
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        d = ball.position_m - np.array([pose.x_m, pose.y_m])
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    def ball_bearing_rad(self) -> float | None:
        """Direction of the ball from the robot in R [rad], or None."""
        relative = self.ball_in_robot()
        return None if relative is None else float(wrap_angle(math.atan2(relative[1], relative[0])))

    def time_since_ball_s(self) -> float:
        """Time since the robot itself last saw the ball [s] (inf if never)."""
        return self.time_s - self.last_ball_seen_s

    def active_team_mates(self, timeout_s: float | None = None) -> list[TeamMate]:
        """Team-mates heard from within the timeout, by robot id."""
        limit = self.team_timeout_s if timeout_s is None else timeout_s
        return [mate for _, mate in sorted(self.team.items()) if self.time_s - mate.received_s <= limit]

    def team_message(self, robot_id: int, sequence: int, role: int = 0) -> TeamMessage:
        """This robot's message for its team-mates from the current estimates."""
        pose = self.localization.estimate()
        own = self.ball_filter.initialized
        state = self.ball_filter.state if own else np.zeros(4)
        age = self.time_since_ball_s() if own else math.inf
        position_sigma = math.sqrt(float(np.trace(self.ball_filter.covariance[:2, :2]))) if own else math.inf
        return TeamMessage(
            robot_id=robot_id,
            sequence=sequence % 2**32,
            timestamp_s=self.time_s,
            x_m=pose.x_m,
            y_m=pose.y_m,
            yaw_rad=pose.yaw_rad,
            pose_confidence=min(1.0, max(0.0, pose.confidence)),
            role=Role(role),
            ball_valid=own,
            ball_x_m=float(state[0]),
            ball_y_m=float(state[1]),
            ball_vx_m_s=float(state[2]),
            ball_vy_m_s=float(state[3]),
            ball_confidence=float(math.exp(-position_sigma)) if own else 0.0,
            ball_age_s=max(0.0, age),
        )
