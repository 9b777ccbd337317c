"""The world model (ball filter, attitude, team) and the team message (format, refusals, UDP loopback)."""

from __future__ import annotations

import math
import struct
import time
import zlib

import numpy as np
import pytest

from runtime.backend import RobotState
from runtime.errors import GaitlabRuntimeError
from runtime.maths.rotations import rpy_of_quat_wxyz
from runtime.sim.episode import STATIC_BALL
from runtime.soccer.decision import State, snapshot_from_world_model
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.localization import ParticleFilter
from runtime.soccer.strategy import Strategy
from runtime.soccer.team_message import (
    MESSAGE_SIZE,
    BadChecksumError,
    BadFieldError,
    BadLengthError,
    BadMagicError,
    BadVersionError,
    FramingError,
    Role,
    TeamMessage,
    TeamReceiver,
    TeamSender,
    decode,
    encode,
)
from runtime.soccer.world_model import BallFilter, BallFilterParameters, WorldModel
from tests.runtime.test_strategy import PRIMITIVES

FIELD = "robocup_2012_adult"


def _world(pose: RobotPose) -> WorldModel:
    pf = ParticleFilter(load_field(FIELD), rng=np.random.default_rng(0))
    pf.reset(pose, std_xy_m=0.02, std_yaw_rad=math.radians(1.0))
    return WorldModel(pf, head_yaw_index=0, head_pitch_index=1)


def _message(**changes: object) -> TeamMessage:
    fields: dict[str, object] = dict(
        robot_id=2,
        sequence=41,
        timestamp_s=12.5,
        x_m=-1.25,
        y_m=0.5,
        yaw_rad=0.75,
        pose_confidence=0.875,
        role=Role.DEFENDER,
        ball_valid=True,
        ball_x_m=1.5,
        ball_y_m=-0.25,
        ball_vx_m_s=0.5,
        ball_vy_m_s=0.0,
        ball_confidence=0.5,
        ball_age_s=0.25,
    )
    fields.update(changes)
    return TeamMessage(**fields)  # type: ignore[arg-type]


def test_rolling_ball_velocity_from_detections() -> None:
    """A ball rolling at 1.2 m/s, decelerating at 0.3 m/s², seen at 30 Hz from a robot at (1, -0.5, 40°)
    with 3 cm + 3 % of range detection noise: its velocity in F within 0.2 m/s (median; 0.3 m/s worst) after 1 s (the noise alone allows
    about 0.09 m/s from 1 s of data)."""
    pose = RobotPose(1.0, -0.5, math.radians(40))
    world = _world(pose)
    rng = np.random.default_rng(1)
    start, direction = np.array([3.0, 1.5]), np.array([-math.cos(0.3), -math.sin(0.3)])
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    errors = []
    for k in range(61):
        t = k / 30
        speed = 1.2 - 0.3 * t
        position = start + direction * (1.2 * t - 0.15 * t * t)
        d = position - [pose.x_m, pose.y_m]
        relative = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
        relative += rng.normal(size=2) * (0.03 + 0.03 * np.linalg.norm(relative))
        world.observe_ball(relative, t)
        ball = world.ball()
        assert ball is not None
        errors.append((t, float(np.linalg.norm(ball.velocity_m_s - speed * direction))))
    print("\nball velocity error [m/s] over time:", [f"{t:.1f}s {e:.3f}" for t, e in errors[::10]])
    late = [e for t, e in errors if t >= 1.0]
    assert float(np.median(late)) < 0.2 and max(late) < 0.3
    ball = world.ball()
    assert ball is not None and ball.seen_by_self
    assert np.linalg.norm(ball.position_m - (start + direction * (1.2 * 2 - 0.15 * 4))) < 0.08
    world.predict(2.5)
    assert world.time_since_ball_s() == pytest.approx(0.5)
    moved = world.ball()
    assert moved is not None and np.linalg.norm(moved.position_m - ball.position_m) > 0.2


def test_ball_moved_far_restarts_the_filter() -> None:
    world = _world(RobotPose())
    for k in range(10):
        world.observe_ball(np.array([1.0, 0.0]), k * 0.1)
    world.observe_ball(np.array([3.0, 2.0]), 1.0)
    ball = world.ball()
    assert ball is not None and ball.position_m == pytest.approx([3.0, 2.0], abs=0.02)  # pose estimate noise
    assert ball.velocity_m_s == pytest.approx([0.0, 0.0])


def test_attitude_from_the_imu_and_head_joints() -> None:
    world = _world(RobotPose())
    roll, pitch, yaw = 0.1, -0.2, 0.3
    cr, sr, cp, sp, cy, sy = (f(a / 2) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    quat = np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )
    assert rpy_of_quat_wxyz(quat) == pytest.approx((roll, pitch, yaw))
    state = RobotState(
        sequence=0,
        time_s=3.0,
        q_rad=np.array([0.4, 0.5, 0.0]),
        qd_rad_s=np.zeros(3),
        quat_torso_to_world_wxyz=quat,
        gyro_rad_s=np.zeros(3),
        accel_m_s2=np.zeros(3),
        foot_force_N=np.zeros(8),
    )
    world.update_state(state)
    a = world.attitude
    assert (a.torso_roll_rad, a.torso_pitch_rad, a.torso_yaw_rad) == pytest.approx((roll, pitch, yaw))
    assert (a.head_yaw_rad, a.head_pitch_rad) == (0.4, 0.5)
    assert world.time_s == 3.0


def test_message_round_trip_and_layout() -> None:
    message = _message()
    data = encode(message)
    assert len(data) == MESSAGE_SIZE == 64
    assert data[:4] == b"GLTM" and data[4] == 1 and data[5] == 2 and data[6] == Role.DEFENDER
    assert struct.unpack_from("<I", data, 8)[0] == 41
    assert struct.unpack_from("<I", data, 60)[0] == zlib.crc32(data[:60])
    assert decode(data) == message  # every number chosen exactly representable in float32
    assert data[7] == 0x01  # flags: the ball is valid
    fallen = encode(_message(fallen=True))
    assert fallen[7] == 0x03 and decode(fallen).fallen and not decode(data).fallen


def test_refusals_are_typed() -> None:
    data = bytearray(encode(_message()))
    assert issubclass(FramingError, GaitlabRuntimeError)
    with pytest.raises(BadLengthError):
        decode(bytes(data[:-1]))
    with pytest.raises(BadMagicError):
        decode(b"XXXX" + bytes(data[4:]))
    newer = bytearray(data)
    newer[4] = 2
    with pytest.raises(BadVersionError):
        decode(bytes(newer))
    corrupted = bytearray(data)
    corrupted[25] ^= 0x10  # a bit of the pose
    with pytest.raises(BadChecksumError, match="CRC-32"):
        decode(bytes(corrupted))
    for bad in ({"robot_id": 256}, {"x_m": math.nan}, {"ball_confidence": 1.5}, {"x_m": 1e39}):
        with pytest.raises(BadFieldError):
            encode(_message(**bad))
    body = bytearray(data[:60])
    body[6] = 9  # unknown role, with a valid CRC
    with pytest.raises(BadFieldError, match="role"):
        decode(bytes(body) + struct.pack("<I", zlib.crc32(bytes(body))))


def test_loopback_send_receive_and_world_model_ingest() -> None:
    with TeamReceiver(port=0, ignore_robot_id=1) as receiver, TeamSender(port=receiver.port) as sender:
        sender.send(_message(sequence=1))
        sender.send(_message(sequence=2, ball_x_m=2.0))
        sender.send(_message(robot_id=1))  # our own, echoed: skipped
        sender.send(_message(robot_id=3, sequence=7, ball_valid=False))
        sender.socket.sendto(b"not a team message", ("127.0.0.1", receiver.port))
        corrupted = bytearray(encode(_message(robot_id=4)))
        corrupted[30] ^= 1
        sender.socket.sendto(bytes(corrupted), ("127.0.0.1", receiver.port))
        world = _world(RobotPose())
        world.predict(10.0)
        received = 0
        deadline = time.monotonic() + 2.0
        while (received < 3 or receiver.refused < 2) and time.monotonic() < deadline:
            received += world.poll(receiver, received_s=10.0)
            time.sleep(0.005)
    assert received == 3
    assert receiver.refused == 2 and isinstance(receiver.last_error, BadChecksumError)
    assert sorted(world.team) == [2, 3]
    assert world.team[2].message.sequence == 2
    world.ingest(_message(sequence=1), received_s=10.1)  # reordered: older than the one kept
    assert world.team[2].message.sequence == 2
    ball = world.ball()  # nothing seen by ourselves: the team-mate's
    assert ball is not None and not ball.seen_by_self and ball.position_m == pytest.approx([2.0, -0.25])
    world.predict(20.0)
    assert world.active_team_mates() == [] and world.ball() is None
    own = world.team_message(robot_id=1, sequence=5, role=Role.ATTACKER)
    assert decode(encode(own)).role == Role.ATTACKER and not own.ball_valid


def test_a_rolling_ball_slows_down_as_the_exponential_decay_says() -> None:
    """v(t) = v0 e^(−t/τ), x(t) = x0 + v0 τ (1 − e^(−t/τ)): one predict of 3 s and 300 of 10 ms agree
    with the closed form; an unseen ball comes to rest v0 τ away instead of rolling on."""
    tau = 0.8
    x0, v0 = np.array([1.0, -2.0]), np.array([0.6, 0.3])
    filters = [
        BallFilter(BallFilterParameters(velocity_decay_s=tau, acceleration_sigma_m_s2=0.0)) for _ in range(2)
    ]
    for ball_filter in filters:
        ball_filter.update(x0, np.eye(2) * 1e-4, 0.0)
        ball_filter.state[2:] = v0
    filters[0].predict(3.0)
    for k in range(1, 301):
        filters[1].predict(k * 0.01)
    expected = np.concatenate([x0 + v0 * tau * (1 - math.exp(-3.0 / tau)), v0 * math.exp(-3.0 / tau)])
    for ball_filter in filters:
        assert ball_filter.state == pytest.approx(expected, abs=1e-12)
    filters[0].predict(1e3)
    assert filters[0].state[:2] == pytest.approx(x0 + v0 * tau, abs=1e-12)


def test_position_diffusion_lets_a_nudged_ball_be_found_again() -> None:
    """The position variance grows by D·dt. After 5 s unseen, a detection 0.3 m off at 1.3 m range moves
    the estimate about half the way (STATIC_BALL, D = (5 cm)²/s: prior σ 11 cm against the detection's
    10 cm), where the static filter without diffusion moves it 2 %."""
    diffusion = 0.05**2
    ball_filter = BallFilter(
        BallFilterParameters(acceleration_sigma_m_s2=0.0, position_diffusion_m2_s=diffusion)
    )
    ball_filter.update(np.zeros(2), np.eye(2) * 1e-4, 0.0)
    ball_filter.covariance[2:, 2:] = 0.0
    ball_filter.predict(5.0)
    assert ball_filter.covariance[0, 0] == pytest.approx(1e-4 + 5.0 * diffusion, rel=1e-12)
    moved = {}
    for name, parameters in (
        ("static", BallFilterParameters(acceleration_sigma_m_s2=1e-4, initial_velocity_sigma_m_s=1e-3)),
        ("episodes", STATIC_BALL),
    ):
        world = _world(RobotPose())
        world.ball_filter = BallFilter(parameters)
        for k in range(50):
            world.observe_ball(np.array([1.0, 0.0]), k * 0.1)
        world.observe_ball(np.array([1.3, 0.0]), 10.0)
        ball = world.ball()
        assert ball is not None
        moved[name] = float(ball.position_m[0] - 1.0)
    print(f"\nestimate moved towards a detection 0.3 m off: {moved}")
    assert moved["episodes"] > 0.4 * 0.3 and moved["static"] < 0.03 * 0.3


def test_a_team_mates_ball_seen_before_the_robot_missed_it_is_ignored() -> None:
    """A kicked ball is not where the robot's estimate put it: the robot forgets it (`missed_ball`).
    A team-mate's older sighting of it there must not bring it back; a newer one does."""
    world = _world(RobotPose())
    world.predict(10.0)
    world.missed_ball(10.0)
    world.ingest(_message(robot_id=2, ball_age_s=1.5), received_s=10.5)  # seen at 9.0 s
    assert world.ball() is None
    world.ingest(
        _message(robot_id=2, sequence=42, ball_age_s=0.2, ball_x_m=3.0), received_s=10.5
    )  # at 10.3 s
    ball = world.ball()
    assert ball is not None and not ball.seen_by_self and ball.position_m[0] == pytest.approx(3.0)


def test_a_kicked_ball_not_seen_since_the_kick_is_not_kicked_again() -> None:
    """Issue 17, team episode 1 (seed 1): robot 0 kicked with its right foot at a ball it had last seen
    at its foot; the ball rolled 1 m, the head looked where the kick should have sent it (1.6 m), so the
    estimate at the foot was neither seen nor missed in view and the robot kicked at it 19 times. After
    `kicked` only a sighting made after the kick (its own or a team-mate's) is a ball to play."""
    pose = RobotPose(2.65, -0.29, math.radians(8.0))
    world = _world(pose)
    strategy = Strategy(PRIMITIVES)
    world.observe_ball(strategy.kick_point("right"), 74.6)
    assert strategy.decide(snapshot_from_world_model(world)).table == "kick_right"  # the situation
    strategy.notify_kicked()
    world.kicked(79.3)
    world.predict(79.4)  # the frame after the kick: no ball, the estimate at the foot out of view
    foot_m = np.array([2.91, -0.38])
    world.ingest(  # the team-mate saw it at the foot before the kick (74.0 s): no evidence
        _message(sequence=50, ball_x_m=foot_m[0], ball_y_m=foot_m[1], ball_vx_m_s=0.0, ball_age_s=5.5),
        received_s=79.5,
    )
    world.predict(79.5)
    assert world.ball() is None
    assert strategy.decide(snapshot_from_world_model(world)).state is State.SEARCH
    world.ingest(  # ... and where it lies after the kick (79.8 s)
        _message(sequence=51, ball_x_m=3.61, ball_y_m=-0.55, ball_vx_m_s=0.0, ball_age_s=0.2),
        received_s=80.0,
    )
    ball = world.ball()
    assert ball is not None and not ball.seen_by_self
    assert ball.position_m == pytest.approx([3.61, -0.55])
    assert strategy.decide(snapshot_from_world_model(world)).table not in ("kick_left", "kick_right")


def test_a_team_mates_ball_counts_in_the_snapshot_with_its_age_and_spread() -> None:
    """A ball only a team-mate has seen is the strategy's ball (it walked past it before, searching):
    its age is the mate's age plus the time since its message arrived, its spread the sender's σ
    (ball_confidence = exp(−σ)) over two axes plus the ball's diffusion over that age. Of two mates the
    more certain one counts, not the fresher."""
    from runtime.sim.episode import Episode

    world = _world(RobotPose())
    world.ball_filter = BallFilter(STATIC_BALL)
    world.predict(10.0)
    world.ingest(_message(robot_id=2, ball_age_s=0.2, ball_confidence=math.exp(-0.5)), received_s=10.0)
    world.ingest(
        _message(robot_id=3, ball_age_s=3.0, ball_x_m=2.5, ball_confidence=math.exp(-0.05)), received_s=10.0
    )
    world.predict(11.0)
    episode = Episode(load_field(FIELD), PRIMITIVES, world)
    snap = episode.snapshot()
    same = snapshot_from_world_model(world)
    assert (snap.robot, snap.time_since_ball_s, snap.ball_std_m) == (
        same.robot,
        same.time_since_ball_s,
        same.ball_std_m,
    )
    age_s = 3.0 + 1.0
    assert snap.time_since_ball_s == pytest.approx(age_s, abs=1e-6)
    assert not snap.ball_seen_by_self and snap.ball_m == pytest.approx([2.5, -0.25])
    diffusion = STATIC_BALL.position_diffusion_m2_s
    assert snap.ball_std_m == pytest.approx(math.sqrt(0.05**2 / 2 + diffusion * age_s), rel=1e-5)
    decision = Strategy(PRIMITIVES).decide(snap)
    assert decision.state is State.APPROACH and decision.table is not None, decision
