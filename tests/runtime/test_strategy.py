"""The attacker and defender state machines on synthetic world states (runtime/soccer/strategy.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.maths.angles import wrap_angle
from runtime.soccer.decision import Snapshot, State
from runtime.soccer.field import RobotPose
from runtime.soccer.geometry import compose, to_robot
from runtime.soccer.primitive import Primitive
from runtime.soccer.strategy import Strategy

# Displacements and durations as the exported tables have them (gaits/tulip and gaits/tulip/primitives).
PRIMITIVES = [
    Primitive("step_forward", 0.10, 0.0, 0.0, 8.5),
    Primitive("walk_forward_short", 0.30, 0.0, 0.0, 15.5),
    Primitive("walk_forward", 1.10, 0.0, 0.0, 26.0),
    Primitive("step_backward", -0.06, 0.0, 0.0, 8.5),
    Primitive("step_left", 0.0, 0.08, 0.0, 12.6),
    Primitive("step_right", 0.0, -0.08, 0.0, 12.6),
    Primitive("step_diagonal_left", 0.0424, 0.0424, 0.0, 8.8),
    Primitive("step_diagonal_right", 0.0424, -0.0424, 0.0, 8.8),
    Primitive("turn_left_15", 0.0, 0.0, math.radians(15), 12.0),
    Primitive("turn_right_15", 0.0, 0.0, math.radians(-15), 12.0),
    Primitive("turn_left", 0.0, 0.0, math.radians(90), 26.0),
    Primitive("turn_right", 0.0, 0.0, math.radians(-90), 26.0),
    Primitive("kick_left", 0.0, 0.0, 0.0, 6.35, "left"),
    Primitive("kick_right", 0.0, 0.0, 0.0, 6.35, "right"),
]
BY_NAME = {p.name: p for p in PRIMITIVES}


def snapshot(
    x: float, y: float, yaw_deg: float, ball: tuple[float, float] | None, age_s: float = 0.0
) -> Snapshot:
    return Snapshot(RobotPose(x, y, math.radians(yaw_deg)), None if ball is None else np.array(ball), age_s)


def test_no_ball_searches_with_the_head_then_turns_the_torso() -> None:
    strategy = Strategy(PRIMITIVES)
    decisions = [strategy.decide(snapshot(0, 0, 0, None, math.inf)) for _ in range(5)]
    assert all(d.state is State.SEARCH for d in decisions)
    assert [d.table for d in decisions[:4]] == [None, None, None, None]
    assert len({d.head_yaw_rad for d in decisions[:4]}) == 3  # left, centre, right
    assert decisions[3].head_pitch_rad > decisions[0].head_pitch_rad  # then down at the feet
    assert decisions[4].table is not None and BY_NAME[decisions[4].table].dyaw_rad != 0


def test_the_head_looks_at_the_ball_from_where_the_table_leaves_the_robot() -> None:
    strategy = Strategy(PRIMITIVES)
    p = strategy.parameters
    near, far = (strategy.decide(snapshot(0, 0, 0, (x, 1.0), 0.0)) for x in (0.3, 4.0))
    assert far.head_pitch_rad < near.head_pitch_rad <= p.head_pitch_range_rad[1]
    for decision in (near, far):
        ball = np.array([0.3 if decision is near else 4.0, 1.0])
        moved = BY_NAME[decision.table] if decision.table else None
        pose = compose(RobotPose(), moved.dx_m, moved.dy_m, moved.dyaw_rad) if moved else RobotPose()
        ball_r = to_robot(pose, ball)
        expected = math.atan2(ball_r[1], ball_r[0])
        assert decision.head_yaw_rad == pytest.approx(
            float(np.clip(expected, -p.head_limit_rad, p.head_limit_rad))
        )
        depression = math.atan2(p.camera_height_m - p.ball_radius_m, float(np.linalg.norm(ball_r)))
        pitch = float(np.clip(depression - p.look_below_centre_rad, *p.head_pitch_range_rad))
        assert decision.head_pitch_rad == pytest.approx(pitch)


def test_ball_far_ahead_walks_forward() -> None:
    decision = Strategy(PRIMITIVES).decide(snapshot(-2.0, 0.0, 0.0, (1.0, 0.0)))
    assert decision.state is State.APPROACH
    assert decision.table is not None and BY_NAME[decision.table].dx_m >= 1.0


def test_ball_behind_turns() -> None:
    decision = Strategy(PRIMITIVES).decide(snapshot(1.0, 0.0, 0.0, (-1.0, 0.3)))
    assert decision.state is State.APPROACH
    assert decision.table is not None and BY_NAME[decision.table].dyaw_rad != 0


def test_aligned_and_close_kicks_with_the_foot_on_the_balls_side() -> None:
    for side, foot in ((1.0, "left"), (-1.0, "right")):
        strategy = Strategy(PRIMITIVES)
        robot = RobotPose(0.0, 0.0, 0.0)
        ball = (0.21, side * 0.09)
        decision = strategy.decide(Snapshot(robot, np.array(ball), 0.0))
        assert decision.table == f"kick_{foot}", decision
        assert decision.state is State.KICK  # 4.3 m from the goal: not yet a shot
    near_goal = Strategy(PRIMITIVES).decide(snapshot(3.0, 0.0, 0.0, (3.21, -0.09)))
    assert near_goal.table == "kick_right" and near_goal.state is State.SHOOT


def test_not_aligned_with_the_goal_turns_around_the_ball_first() -> None:
    # ball at the right foot but the robot faces along the touch line, 90 deg off the goal
    decision = Strategy(PRIMITIVES).decide(snapshot(0.0, 0.0, 90.0, (0.09, 0.21)))
    assert decision.table is not None and not decision.table.startswith("kick")


def test_attacker_in_front_of_the_ball_goes_around_it_not_through_it() -> None:
    """Robot between ball and goal, facing the ball: it goes around the ball to a kick behind it."""
    strategy = Strategy(PRIMITIVES)
    robot, ball = RobotPose(1.0, 0.0, math.pi), np.array([0.0, 0.0])
    for _ in range(80):
        decision = strategy.decide(Snapshot(robot, ball, 0.0))
        assert decision.table is not None
        if decision.state in (State.KICK, State.SHOOT):
            break
        p = BY_NAME[decision.table]
        robot = compose(robot, p.dx_m, p.dy_m, p.dyaw_rad)
        assert float(np.hypot(robot.x_m - ball[0], robot.y_m - ball[1])) > 0.2
    assert decision.state is State.KICK
    assert robot.x_m < ball[0]  # now behind the ball


def test_defender_moves_between_ball_and_own_goal() -> None:
    """Ball between the robot and the own goal: the defender goes back to intercept."""
    strategy = Strategy(PRIMITIVES, role="defender")
    robot, ball = RobotPose(0.0, 0.0, 0.0), np.array([-2.0, 1.0])
    own = np.array(strategy.parameters.own_goal_m)
    first = strategy.decide(Snapshot(robot, ball, 0.0))
    assert first.state is State.DEFEND and first.table is not None
    assert BY_NAME[first.table].dyaw_rad != 0  # faces back first
    for _ in range(40):
        decision = strategy.decide(Snapshot(robot, ball, 0.0))
        if decision.table is None:
            break
        p = BY_NAME[decision.table]
        robot = compose(robot, p.dx_m, p.dy_m, p.dyaw_rad)
    position = np.array([robot.x_m, robot.y_m])
    line = (ball - own) / np.linalg.norm(ball - own)
    offset = position - own
    across = abs(float(line[0] * offset[1] - line[1] * offset[0]))
    along = float(np.dot(offset, line))
    print(f"defender at ({robot.x_m:.2f}, {robot.y_m:.2f}): {across:.2f} m off the line, {along:.2f} m out")
    assert across < 0.35 and 0.5 < along < float(np.linalg.norm(ball - own))
    assert to_robot(robot, ball)[0] > 0  # facing the ball


def test_fine_steps_do_not_walk_the_feet_into_the_ball() -> None:
    """The ball beside the right foot and the kick pose behind and to the right: a side step to the right
    would push the ball away (as MuJoCo showed), so the robot first makes room."""
    strategy = Strategy(PRIMITIVES)
    assert strategy.pushes_ball(np.array([0.0, -0.3]), BY_NAME["step_right"])
    assert not strategy.pushes_ball(np.array([0.0, -0.3]), BY_NAME["step_left"])
    assert not strategy.pushes_ball(np.array([0.31, -0.09]), BY_NAME["step_forward"])  # onto the kick point
    assert strategy.pushes_ball(np.array([0.31, -0.09]), BY_NAME["walk_forward_short"])  # over the ball
    for ball in (np.array([0.02, -0.3]), np.array([0.0, 0.3]), np.array([0.35, 0.0])):
        decision = strategy.decide(Snapshot(RobotPose(0.0, 0.0, 0.0), ball, 0.0))
        assert decision.state is State.ALIGN and decision.table is not None
        assert not strategy.pushes_ball(ball, BY_NAME[decision.table]), decision


def test_turning_around_the_ball_reaches_the_kick_pose_without_touching_it() -> None:
    """From every side of the ball, 1 m away and facing anywhere, the ALIGN steps (played exactly)
    bring the ball to a foot's kick point with the heading on goal, never walking the feet into it
    and never into the disc in front of it. The kick comes with the ball within the kick tolerance, or
    within twice that when the primitives cannot get closer ("as close as the primitives get")."""
    ball, goal = np.array([0.0, 0.0]), np.array([4.5, 0.0])
    exact = rough = 0
    for bearing_deg in range(0, 360, 45):
        for yaw_deg in (0, 120, -100):
            strategy = Strategy(PRIMITIVES)
            p = strategy.parameters
            b = math.radians(bearing_deg)
            robot = RobotPose(math.cos(b), math.sin(b), math.radians(yaw_deg))
            for _ in range(80):
                decision = strategy.decide(Snapshot(robot, ball, 0.0))
                primitive = BY_NAME[decision.table]
                if primitive.kick_foot is not None:
                    break
                assert not strategy.pushes_ball(to_robot(robot, ball), primitive)
                robot = compose(robot, primitive.dx_m, primitive.dy_m, primitive.dyaw_rad)
                off_disc = math.hypot(robot.x_m - p.orbit_centre_ahead_m, robot.y_m) - p.orbit_radius_m
                assert off_disc > -0.02, (bearing_deg, yaw_deg, robot)
            assert primitive.kick_foot is not None, (bearing_deg, yaw_deg, robot, decision)
            offset = np.abs(to_robot(robot, ball) - strategy.kick_point(primitive.kick_foot))
            within = offset <= np.array(p.kick_tolerance_m)
            exact += bool(np.all(within))
            rough += not np.all(within)
            assert decision.state in (State.KICK, State.SHOOT) or decision.reason.startswith("as close")
            assert np.all(offset <= 2 * np.array(p.kick_tolerance_m)), (bearing_deg, yaw_deg, offset)
            heading = math.atan2(goal[1] - ball[1], goal[0] - ball[0])
            assert abs(wrap_angle(robot.yaw_rad - heading)) <= p.kick_heading_tolerance_rad
    print(f"\nkicks with the ball within the tolerance: {exact}, within twice it: {rough}")
    assert exact > rough


def test_the_robot_keeps_off_the_goals_and_on_the_carpet() -> None:
    """Beside a ball at the goal line (in MuJoCo a side step here walked into the post and fell): no
    step leaves the play area; a robot outside it may still walk back in."""
    strategy = Strategy(PRIMITIVES)
    limit_x, _ = strategy.parameters.play_area_half_m
    robot = RobotPose(limit_x - 0.02, -1.4, math.radians(87))  # facing +y: a right step goes to +x
    assert not strategy.stays_in_play(robot, BY_NAME["step_right"])
    assert strategy.stays_in_play(robot, BY_NAME["step_left"])
    decision = strategy.decide(Snapshot(robot, np.array([4.47, -1.19]), 0.0))
    if decision.table in BY_NAME and BY_NAME[decision.table].translation_m > 0:
        assert strategy.stays_in_play(robot, BY_NAME[decision.table]), decision
    outside = RobotPose(limit_x + 0.3, 0.0, math.pi)
    assert strategy.stays_in_play(outside, BY_NAME["step_forward"])  # back towards the field
    assert not strategy.stays_in_play(outside, BY_NAME["step_backward"])


def _shortest_way_by_graph(start: np.ndarray, end: np.ndarray, centre: np.ndarray, radius: float) -> float:
    """Oracle: Dijkstra over start, end and 2000 points on a circle just outside the disc, joined where the
    straight segment keeps out of the disc (a visibility graph; its shortest path tends to the true one)."""
    from runtime.soccer.geometry import segment_distance

    angles = np.linspace(0.0, 2 * math.pi, 2000, endpoint=False)
    ring = centre + radius * 1.0005 * np.column_stack([np.cos(angles), np.sin(angles)])
    nodes = [start, end, *ring]
    n = len(nodes)
    best = np.full(n, math.inf)
    best[0] = 0.0
    done = np.zeros(n, bool)
    for _ in range(n):
        k = int(np.argmin(np.where(done, math.inf, best)))
        if k == 1 or not math.isfinite(best[k]):
            break
        done[k] = True
        for j in [1] + list(range(max(2, k - 1), min(n, k + 2))) + [2, n - 1] if k >= 2 else range(n):
            if done[j] or j == k:
                continue
            if segment_distance(centre, nodes[k], nodes[j]) >= radius:
                best[j] = min(best[j], best[k] + float(np.linalg.norm(nodes[j] - nodes[k])))
    return float(best[1])


def test_the_way_around_the_ball_is_the_shortest_way_around_the_disc() -> None:
    """`way_around` (tangent, arc, tangent) against a visibility-graph shortest path, for random ends
    outside the disc on both sides, and straight when the segment misses it."""
    from runtime.soccer.geometry import way_around

    rng = np.random.default_rng(5)
    centre, radius = np.array([0.15, 0.0]), 0.3
    for _ in range(25):
        a, b = rng.uniform(0, 2 * math.pi, 2)
        start = centre + rng.uniform(0.35, 1.5) * np.array([math.cos(a), math.sin(a)])
        end = centre + rng.uniform(0.35, 1.5) * np.array([math.cos(b), math.sin(b)])
        expected = _shortest_way_by_graph(start, end, centre, radius)
        assert way_around(start, end, centre, radius) == pytest.approx(expected, rel=2e-3, abs=1e-3)


def test_a_team_mates_ball_is_looked_at_before_it_is_kicked() -> None:
    """A team-mate's ball carries the mate's pose error: at the kick point the attacker looks at it
    (a head motion towards it) instead of kicking; behind the robot, beyond the head's reach, it turns
    towards it; the same ball seen by the robot itself is kicked."""
    strategy = Strategy(PRIMITIVES)
    at_foot = tuple(strategy.kick_point("right"))
    own = strategy.decide(snapshot(0.0, 0.0, 0.0, at_foot))
    assert own.table == "kick_right"
    robot = RobotPose(0.0, 0.0, 0.0)
    shared = Strategy(PRIMITIVES).decide(Snapshot(robot, np.array(at_foot), 1.0, ball_seen_by_self=False))
    assert shared.table is None and shared.state is State.APPROACH
    assert shared.head_yaw_rad == pytest.approx(math.atan2(at_foot[1], at_foot[0]))
    behind = Strategy(PRIMITIVES).decide(Snapshot(robot, np.array([-0.6, 0.3]), 1.0, ball_seen_by_self=False))
    assert behind.table is not None and BY_NAME[behind.table].dyaw_rad > 0, behind
