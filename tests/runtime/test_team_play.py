"""Team roles (runtime/soccer/team_play.py): the time-to-ball estimate against closed forms, the
role choice against a brute-force minimum with its hysteresis, and giving way (the closest approach
against a dense sampling of the way)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
import pytest

from runtime.sim.team_episode import opponent_starts
from runtime.soccer.decision import Decision, State
from runtime.soccer.field import RobotPose, load_field
from runtime.soccer.geometry import compose
from runtime.soccer.localization import ParticleFilter
from runtime.soccer.primitive import Primitive
from runtime.soccer.team_link import TeamLink
from runtime.soccer.team_message import Role, TeamReceiver, TeamSender
from runtime.soccer.team_play import (
    GIVE_WAY_CLEARANCE_M,
    MATE_MOTION_HORIZON_S,
    Mate,
    TeamPlayParameters,
    assign_roles,
    closest_approach_m,
    give_way,
    team_roles,
    time_to_ball_s,
)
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


def test_a_fallen_mate_plays_no_role_and_has_no_right_of_way() -> None:
    """A mate whose message says it fell (it lies where it says, getting up) is left out of the roles:
    the robot attacks though the mate lies nearer the ball; its last pose still counts as an obstacle
    that does not move, and it never has the right of way."""
    world = _world(RobotPose(-3.0, 1.0, 0.0))
    world.observe_ball(np.array([2.0, -0.5]), 1.0)  # at (-1.0, 0.5) in F
    world.predict(1.0)
    mate = world.team_message(robot_id=2, sequence=1, role=Role.ATTACKER)
    near = replace(mate, x_m=-1.8, y_m=0.55, yaw_rad=0.0)
    world.ingest(near, received_s=1.0)
    assert team_roles(world, 1, GOAL) == {1: Role.DEFENDER, 2: Role.ATTACKER}  # standing, it attacks
    world.ingest(replace(near, sequence=2, role=Role.NONE, fallen=True), received_s=1.0)
    assert team_roles(world, 1, GOAL) == {1: Role.ATTACKER}
    lying = Mate(2, np.array([-1.5, 0.5]), Role.ATTACKER, fallen=True)
    assert not lying.has_way_over(1, Role.DEFENDER)
    assert Mate(2, np.array([-1.5, 0.5]), Role.ATTACKER).has_way_over(1, Role.DEFENDER)


WALKS = [
    Primitive("walk_forward", 1.0, 0.0, 0.0, 3.65),
    Primitive("step_forward", 0.1, 0.0, 0.0, 1.0),
    Primitive("step_backward", -0.06, 0.0, 0.0, 1.0),
    Primitive("side_step_left", 0.0, 0.2, 0.0, 2.0),
    Primitive("side_step_right", 0.0, -0.2, 0.0, 2.0),
    Primitive("turn_left", 0.0, 0.0, math.pi / 2, 3.0),
    Primitive("kick_right", 0.05, 0.0, 0.0, 4.6, "right"),
]
BY_NAME = {p.name: p for p in WALKS}


def test_closest_approach_against_a_dense_sampling() -> None:
    rng = np.random.default_rng(3)
    for trial in range(200):
        pose = RobotPose(*rng.uniform(-3, 3, 2), rng.uniform(-math.pi, math.pi))
        walk = Primitive("w", *rng.uniform(-1, 1, 2), rng.uniform(-1, 1), rng.uniform(0.5, 4.0))
        velocity = np.zeros(2) if trial % 2 else rng.uniform(-0.3, 0.3, 2)
        mate = Mate(1, rng.uniform(-3, 3, 2), Role.DEFENDER, velocity)
        end = compose(pose, walk.dx_m, walk.dy_m, walk.dyaw_rad)
        start = np.array([pose.x_m, pose.y_m])
        t = np.linspace(0.0, walk.duration_s, 20001)[:, None]
        robot = start + t / walk.duration_s * (np.array([end.x_m, end.y_m]) - start)
        moving = mate.xy_m + np.minimum(t, MATE_MOTION_HORIZON_S) * velocity  # then standing
        now, closest = closest_approach_m(pose, walk, mate)
        assert now == pytest.approx(float(np.hypot(*(mate.xy_m - start))), abs=1e-12)
        brute = min(np.min(np.hypot(*(robot - way).T)) for way in (moving, mate.xy_m + 0.0 * t))
        assert closest == pytest.approx(float(brute), abs=1e-4)


def test_who_gives_way_to_whom() -> None:
    pose = RobotPose(0.0, 0.0, 0.0)
    walk = Decision("walk_forward", State.APPROACH, "approach", 0.1, 0.4)
    ahead_defender = [Mate(1, np.array([0.9, 0.1]), Role.DEFENDER)]
    ahead_attacker = [Mate(1, np.array([0.9, 0.1]), Role.ATTACKER)]
    far = [Mate(1, np.array([3.0, 2.0]), Role.ATTACKER)]
    # nobody near, or the table moves away from the mate: unchanged
    assert give_way(walk, pose, 0, Role.ATTACKER, WALKS, far) is walk
    assert give_way(walk, pose, 0, Role.ATTACKER, WALKS, []) is walk
    behind = [Mate(1, np.array([-0.5, 0.0]), Role.DEFENDER)]
    assert give_way(walk, pose, 0, Role.ATTACKER, WALKS, behind) is walk
    # the attacker walking into the defender goes as near as the clearance lets it (0.81 m after the
    # short step), a way around that gets it nearer where the walk would have; with the defender
    # right in front no table gets it nearer: it waits, head where the strategy pointed it
    nearer = give_way(walk, pose, 0, Role.ATTACKER, WALKS, ahead_defender)
    assert nearer.table == "step_forward" and nearer.reason.startswith("around")
    in_front = [Mate(1, np.array([0.5, 0.0]), Role.DEFENDER)]
    waits = give_way(walk, pose, 0, Role.ATTACKER, WALKS, in_front)
    assert waits.table is None and (waits.head_yaw_rad, waits.head_pitch_rad) == (0.1, 0.4)
    # the defender walking into the attacker steps away: the clear table that ends farthest from it
    steps = give_way(walk, pose, 1, Role.DEFENDER, WALKS, ahead_attacker)
    assert steps.table == "step_backward" and steps.state is State.APPROACH  # 0.97 m from it after
    # ... unless no allowed step gets it farther from the mate (the left side step ends as far): it waits
    stuck = give_way(walk, pose, 1, Role.DEFENDER, WALKS, ahead_attacker, allowed=lambda p: p.dy_m > 0)
    assert stuck.table is None
    none = give_way(walk, pose, 1, Role.DEFENDER, WALKS, ahead_attacker, allowed=lambda p: False)
    assert none.table is None
    # a defender standing in place steps away when the attacker comes within the yield distance
    still = Decision(None, State.DEFEND, "in place", 0.0, 0.3)
    assert give_way(still, pose, 1, Role.DEFENDER, WALKS, ahead_attacker).table == "step_backward"
    assert give_way(still, pose, 1, Role.DEFENDER, WALKS, far) is still
    # two attackers (roles not agreed yet): the higher robot id yields
    first = [Mate(0, np.array([0.9, 0.1]), Role.ATTACKER)]
    assert give_way(walk, pose, 1, Role.ATTACKER, WALKS, first).table == "step_backward"
    assert (
        give_way(walk, pose, 0, Role.ATTACKER, WALKS, [Mate(1, np.array([0.5, 0.0]), Role.ATTACKER)]).table
        is None
    )


def test_an_opponent_or_a_fallen_mate_is_walked_around_never_yielded_to() -> None:
    """In front of a defender, an opponent (or a mate lying fallen) blocks the walk like a mate would,
    but the defender, which steps away from an attacking mate, does not step away from them: it walks
    around (a shorter step as near as the clearance lets it) or waits; one standing in place stays."""
    pose = RobotPose(0.0, 0.0, 0.0)
    walk = Decision("walk_forward", State.APPROACH, "approach", 0.1, 0.4)
    still = Decision(None, State.DEFEND, "in place", 0.0, 0.3)
    for obstacle in (
        Mate(5, np.array([0.9, 0.1]), Role.NONE, opponent=True),
        Mate(0, np.array([0.9, 0.1]), Role.ATTACKER, fallen=True),
    ):
        around = give_way(walk, pose, 1, Role.DEFENDER, WALKS, [obstacle])
        assert around.table == "step_forward" and around.reason.startswith("around"), around
        assert give_way(still, pose, 1, Role.DEFENDER, WALKS, [obstacle]) is still


def test_opponents_start_in_the_half_they_defend_clear_of_the_team_and_the_ball() -> None:
    field_description = load_field("robocup_2012_adult")
    team = [RobotPose(1.0, 0.0, 0.0), RobotPose(2.0, 1.0, 0.0)]
    ball = np.array([1.5, 0.5])
    starts = opponent_starts(field_description, team, ball, 12, seed=3)
    half = np.array([field_description.dimensions.length_m, field_description.dimensions.width_m]) / 2
    xy = np.array([[pose.x_m, pose.y_m] for pose in starts])
    assert np.all(xy[:, 0] >= 0.0) and np.all(np.abs(xy) <= half - 0.5)
    assert np.all(np.linalg.norm(xy - ball, axis=1) >= 0.5)
    others = np.array([[pose.x_m, pose.y_m] for pose in team])
    gaps = np.linalg.norm(np.concatenate([xy, others])[:, None] - xy[None], axis=2)
    assert np.all(gaps[np.triu_indices(len(xy), 1)] >= 1.0) and np.all(gaps[len(xy) :] >= 1.0)
    assert opponent_starts(field_description, team, ball, 12, seed=3) == starts  # seeded


def test_a_team_link_hears_where_its_mate_is_and_how_fast_it_walks() -> None:
    """Robot 0 sends two messages over loopback UDP, 0.5 s apart, the second with the pose its table
    has moved it to; robot 1 reads both and sees the mate there, moving at their difference over 0.5 s;
    once robot 0 has been silent for the team timeout it counts as standing where it last was."""
    worlds = [_world(RobotPose(0.0, 0.0, 0.0)), _world(RobotPose(2.0, 1.0, 0.0))]
    links = [TeamLink(index, world, GOAL, P) for index, world in enumerate(worlds)]
    try:
        links[0].connect([links[1].port])
        links[1].connect([links[0].port])
        links[0].send(0.0)
        moved = RobotPose(0.1, 0.05, 0.2)
        links[0].send(0.5, moved)
        deadline = time.monotonic() + 2.0
        while links[1].received < 2 and time.monotonic() < deadline:
            links[1].take_role(0.6)
            time.sleep(0.005)
        worlds[1].time_s = 0.6
        (mate,) = links[1].mates()
        assert mate.robot_id == 0 and links[1].received == 2
        np.testing.assert_allclose(mate.xy_m, [0.1, 0.05], atol=1e-6)  # float32 on the wire
        first = links[0].sent[0][1]  # the pose estimate, a few mm off the start
        expected = (np.array([0.1, 0.05]) - [first.x_m, first.y_m]) / 0.5
        np.testing.assert_allclose(mate.velocity_m_s, expected, atol=1e-5)
        assert [message.timestamp_s for _, message in links[0].sent] == [0.0, 0.5]
        worlds[1].time_s = 0.6 + worlds[1].team_timeout_s + 0.1
        np.testing.assert_array_equal(links[1].mates()[0].velocity_m_s, [0.0, 0.0])
    finally:
        for link in links:
            link.close()


def _closest_on_way_m(pose: RobotPose, primitive: Primitive, xy_m: np.ndarray) -> float:
    """The nearest R comes to `xy_m` along the table's straight way, densely sampled [m]."""
    end = compose(pose, primitive.dx_m, primitive.dy_m, primitive.dyaw_rad)
    s = np.linspace(0.0, 1.0, 20001)[:, None]
    way = np.array([pose.x_m, pose.y_m]) + s * np.array([end.x_m - pose.x_m, end.y_m - pose.y_m])
    return float(np.min(np.hypot(*(way - xy_m).T)))


def test_a_team_member_keeps_clear_of_where_its_mates_message_puts_it() -> None:
    """Robot 0's message over loopback UDP puts it on or near robot 1's way; each robot, its table
    walking at the other, takes instead a table whose straight way keeps `GIVE_WAY_CLEARANCE_M` from
    where the other's message says it is (or at least never brings it closer than now), checked on a
    dense sampling of the way, for the robot that yields (robot 1: it steps away) and the one that
    has the right of way (robot 0: around, or waits)."""
    rng = np.random.default_rng(5)
    walk = Decision("walk_forward", State.APPROACH, "approach", 0.0, 0.3)
    worlds = [_world(RobotPose(0.0, 0.0, 0.0)), _world(RobotPose(0.0, 0.0, 0.0))]
    links = [TeamLink(index, world, GOAL, P) for index, world in enumerate(worlds)]
    changed = 0
    try:
        links[0].connect([links[1].port])
        links[1].connect([links[0].port])
        for trial in range(40):
            pose = RobotPose(*rng.uniform(-2.0, 2.0, 2), rng.uniform(-math.pi, math.pi))
            ahead = compose(
                pose, rng.uniform(0.3, 1.5), rng.uniform(-0.4, 0.4), rng.uniform(-math.pi, math.pi)
            )
            for world, where in zip(worlds, (ahead, pose), strict=True):
                world.localization.reset(where, std_xy_m=0.01, std_yaw_rad=0.01)
                world.time_s = float(trial)
            for link in links:
                link.take_role(float(trial))  # nobody sees the ball: both attack, the higher id yields
                link.send(float(trial))
            for me, other in ((1, 0), (0, 1)):
                deadline = time.monotonic() + 2.0
                while links[me].received < trial + 1 and time.monotonic() < deadline:
                    links[me].take_role(float(trial))
                    time.sleep(0.002)
                said = links[other].sent[-1][1]
                mate_xy = np.array([said.x_m, said.y_m])
                (mate,) = links[me].mates()
                np.testing.assert_allclose(mate.xy_m, mate_xy)  # the latest message
                mine = worlds[me].robot_pose
                toward = replace(
                    BY_NAME["walk_forward"], dx_m=float(np.hypot(*(mate_xy - [mine.x_m, mine.y_m]))) + 0.5
                )
                heading = math.atan2(mate_xy[1] - mine.y_m, mate_xy[0] - mine.x_m)
                worlds[me].localization.reset(replace(mine, yaw_rad=heading), std_xy_m=1e-4, std_yaw_rad=1e-4)
                mine = worlds[me].robot_pose
                primitives = [toward, *(p for p in WALKS if p.name != "walk_forward")]
                kept = links[me].keep_clear(walk, primitives, lambda _pose, _table: True)
                now = float(np.hypot(*(mate_xy - [mine.x_m, mine.y_m])))
                assert _closest_on_way_m(mine, toward, mate_xy) < min(GIVE_WAY_CLEARANCE_M, now)  # blocked
                if kept.table is not None:
                    chosen = next(p for p in primitives if p.name == kept.table)
                    closest = _closest_on_way_m(mine, chosen, mate_xy)
                    assert closest >= min(GIVE_WAY_CLEARANCE_M, now) - 1e-6, (me, kept, closest, now)
                changed += kept.table != "walk_forward"
    finally:
        for link in links:
            link.close()
    assert changed == 80  # no walk into the mate was played
