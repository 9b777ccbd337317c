"""Team roles (runtime/soccer/team_play.py): the time-to-ball estimate against closed forms, and the
role choice against a brute-force minimum with its hysteresis."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.localization import ParticleFilter
from runtime.soccer.team_message import Role, TeamReceiver, TeamSender
from runtime.soccer.team_play import TeamPlayParameters, assign_roles, team_roles, time_to_ball_s
from runtime.soccer.world_model import WorldModel

GOAL = np.array([4.8, 0.0])
P = TeamPlayParameters()


def test_time_to_ball_closed_forms() -> None:
    ball = np.array([1.0, 0.0])
    behind = RobotPose(1.0 - P.approach_distance_m, 0.0, 0.0)  # at the approach point, facing the goal
    assert time_to_ball_s(behind, ball, GOAL, P) == pytest.approx(0.0, abs=1e-12)
    further = RobotPose(-1.0, 0.0, 0.0)
    assert time_to_ball_s(further, ball, GOAL, P) == pytest.approx(
        (2.0 - P.approach_distance_m) / P.walk_speed_m_s
    )
    backwards = RobotPose(-1.0, 0.0, math.pi)  # turn around, walk, no turn at the end
    expected = math.pi / P.turn_speed_rad_s + (2.0 - P.approach_distance_m) / P.walk_speed_m_s
    assert time_to_ball_s(backwards, ball, GOAL, P) == pytest.approx(expected)
    beside = RobotPose(1.0 - P.approach_distance_m, -1.0, 0.0)  # turn left 90°, walk 1 m, turn right 90°
    expected = math.pi / P.turn_speed_rad_s + 1.0 / P.walk_speed_m_s
    assert time_to_ball_s(beside, ball, GOAL, P) == pytest.approx(expected)


def test_the_fastest_robot_attacks_as_a_brute_force_minimum() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        poses = {
            robot: RobotPose(*rng.uniform(-4, 4, 2), float(rng.uniform(-math.pi, math.pi)))
            for robot in rng.choice(10, size=int(rng.integers(1, 5)), replace=False).tolist()
        }
        ball = rng.uniform(-4, 4, 2)
        roles = assign_roles(poses, ball, GOAL)
        times = {robot: time_to_ball_s(pose, ball, GOAL, P) for robot, pose in poses.items()}
        best = min(times.values())
        attackers = [robot for robot, role in roles.items() if role is Role.ATTACKER]
        assert len(attackers) == 1 and times[attackers[0]] == best
        assert attackers[0] == min(robot for robot, t in times.items() if t == best)
        assert all(role is Role.DEFENDER for robot, role in roles.items() if robot != attackers[0])


def test_the_attacker_keeps_its_role_within_the_hysteresis() -> None:
    ball = np.array([0.0, 0.0])
    near = RobotPose(-P.approach_distance_m - 1.0, 0.0, 0.0)
    slightly_nearer = RobotPose(
        -P.approach_distance_m - 1.0 + 0.5 * P.hysteresis_s * P.walk_speed_m_s, 0.0, 0.0
    )
    much_nearer = RobotPose(-P.approach_distance_m - 1.0 + 2.0 * P.hysteresis_s * P.walk_speed_m_s, 0.0, 0.0)
    assert assign_roles({1: near, 2: slightly_nearer}, ball, GOAL, attacker=1)[1] is Role.ATTACKER
    assert assign_roles({1: near, 2: slightly_nearer}, ball, GOAL)[2] is Role.ATTACKER
    assert assign_roles({1: near, 2: much_nearer}, ball, GOAL, attacker=1)[2] is Role.ATTACKER
    assert assign_roles({}, ball, GOAL) == {}


def _world(pose: RobotPose) -> WorldModel:
    pf = ParticleFilter(load_field("robocup_2012_adult"), rng=np.random.default_rng(0))
    pf.reset(pose, std_xy_m=0.01, std_yaw_rad=0.01)
    return WorldModel(pf, 0, 1)


def test_two_robots_agree_on_their_roles_over_udp() -> None:
    """Robot 1 sees the ball, robot 2 does not; both send their team message over loopback UDP to the
    other. Each then computes the roles from its own data: the same. Robot 2 is nearer the ball (1.8 m
    against 2.1 m) but on its goal side, so robot 1, already behind it, attacks."""
    poses = {1: RobotPose(-3.0, 1.0, 0.0), 2: RobotPose(0.5, -0.5, 0.3)}
    worlds = {robot: _world(pose) for robot, pose in poses.items()}
    worlds[1].observe_ball(np.array([2.0, -0.5]), 1.0)  # at (−1.0, 0.5) in F
    receivers = {robot: TeamReceiver(port=0, ignore_robot_id=robot) for robot in poses}
    try:
        for robot, world in worlds.items():
            world.predict(1.0)
            other = 2 if robot == 1 else 1
            with TeamSender(port=receivers[other].port) as sender:
                sender.send(world.team_message(robot_id=robot, sequence=1))
        deadline = time.monotonic() + 2.0
        heard = {robot: 0 for robot in poses}
        while min(heard.values()) < 1 and time.monotonic() < deadline:
            for robot, world in worlds.items():
                heard[robot] += world.poll(receivers[robot], received_s=1.0)
            time.sleep(0.005)
    finally:
        for receiver in receivers.values():
            receiver.close()
    assert heard == {1: 1, 2: 1}
    roles = {robot: team_roles(world, robot, GOAL) for robot, world in worlds.items()}
    assert roles[1] == roles[2] == {1: Role.ATTACKER, 2: Role.DEFENDER}, roles
    ball = np.array([-1.0, 0.5])
    assert time_to_ball_s(poses[1], ball, GOAL, P) < time_to_ball_s(poses[2], ball, GOAL, P)
