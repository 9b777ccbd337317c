"""Several robots in one MuJoCo scene (runtime/sim/team_scene.py) stepped together (runtime/sim/lockstep.py).

Oracles: a robot far from the other moves exactly as it does alone in the scene (the other robot, its
tables of other lengths and its decisions at other times change nothing of its physics); the
contacts MuJoCo finds between the two robots at given placements; the shared clock.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np
import pytest

from runtime.player import Player
from runtime.robot.model import Robot
from runtime.sim.field_scene import build_field_scene, place_robot
from runtime.sim.lockstep import Lockstep
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.team_scene import build_team_scene, place_team, robot_prefix, team_sims
from runtime.soccer.field import FieldDescription, RobotPose, load_field
from runtime.soccer.vision import CameraIntrinsics, load_vision_config
from runtime.table import JointTable
from tests.runtime.tables import synthetic_table

FAR = [RobotPose(-2.0, 0.0, 0.0), RobotPose(2.0, 1.0, 1.0)]
BALL_M = np.array([0.0, -3.0])


@pytest.fixture(scope="module")
def field() -> FieldDescription:
    return load_field("robocup_2012_adult")


@pytest.fixture(scope="module")
def camera() -> CameraIntrinsics:
    return load_vision_config("tulip").camera


def _owners(model: mujoco.MjModel, count: int) -> np.ndarray:
    """The robot index of every geom (−1: the field's)."""
    owners = np.full(model.ngeom, -1)
    for geom in range(model.ngeom):
        name = model.body(int(model.geom_bodyid[geom])).name
        owners[geom] = next((i for i in range(count) if name.startswith(robot_prefix(i))), -1)
    return owners


def _contacts(model: mujoco.MjModel, data: mujoco.MjData, owners: np.ndarray) -> list[tuple[str, str]]:
    count = int(data.ncon)
    return [
        (model.geom(int(a)).name, model.geom(int(b)).name)
        for a, b in zip(data.contact.geom1[:count], data.contact.geom2[:count], strict=True)
    ]


def test_each_robot_is_its_own_model_in_the_scene(
    tulip: Robot, field: FieldDescription, camera: CameraIntrinsics
) -> None:
    one = build_field_scene(tulip, field, BALL_M, FAR[0], camera).compile()
    model = build_team_scene(tulip, field, BALL_M, 2, camera).compile()
    assert model.nu == 2 * one.nu and model.nsensor == 2 * one.nsensor and model.ncam == 2 * one.ncam
    assert model.nq == 2 * (one.nq - 7) + 7  # one ball
    sims = team_sims(tulip, model, 2)
    place_team(sims, FAR)
    for sim, pose in zip(sims, FAR, strict=True):
        state = sim.read()
        np.testing.assert_allclose(state.q_rad, tulip.q_standing_rad, atol=1e-12)
        soles = (sim.sole_position_m(side) for side in ("left", "right"))
        np.testing.assert_allclose(np.mean(list(soles), axis=0)[:2], [pose.x_m, pose.y_m], atol=0.02)


def test_robots_collide_with_each_other_not_with_themselves_the_carpet_or_the_ball(
    tulip: Robot, field: FieldDescription, camera: CameraIntrinsics
) -> None:
    model = build_team_scene(tulip, field, BALL_M, 2, camera).compile()
    sims = team_sims(tulip, model, 2)
    data, owners = sims[0].data, _owners(model, 2)

    def between_robots() -> list[tuple[str, str]]:
        return [
            (a, b)
            for a, b in _contacts(model, data, owners)
            if a.split("/")[0] != b.split("/")[0] and "/" in a and "/" in b
        ]

    place_team(sims, [RobotPose(0.0, 0.0, 0.0), RobotPose(0.3, 0.0, np.pi)])
    assert between_robots() == []  # face to face 0.3 m apart: nothing touches
    place_team(sims, [RobotPose(0.0, 0.0, 0.0), RobotPose(0.2, 0.0, np.pi)])
    touching = between_robots()
    shapes = {tuple("visual" if "visual_" in name else "foot" for name in pair) for pair in touching}
    assert shapes == {("visual", "visual"), ("foot", "foot")}, touching  # feet and legs meet
    # both robots standing on the carpet, the ball between the feet of robot 0: only the feet touch anything
    place_team(sims, FAR, clearance_m=-0.001)
    ball = int(model.joint("ball").qposadr[0])
    data.qpos[ball : ball + 3] = [FAR[0].x_m + 0.12, FAR[0].y_m, 0.3]  # up between the shins
    mujoco.mj_forward(model, data)
    for a, b in _contacts(model, data, owners):
        assert "visual_" not in a and "visual_" not in b, (a, b)


def _play(
    tulip: Robot, count: int, plans: list[list[JointTable]], field: FieldDescription, camera: CameraIntrinsics
) -> tuple[list[list[np.ndarray]], list[list[np.ndarray]], float]:
    """Robots `0 … count−1` at `FAR` play their `plans` (tables in turn) in one physics: the joint
    angles and the times of every run, and the clock at the end."""
    model = build_team_scene(tulip, field, BALL_M, count, camera).compile()
    sims = team_sims(tulip, model, count)
    place_team(sims, FAR[:count])
    lockstep = Lockstep(sims)
    angles: list[list[np.ndarray]] = [[] for _ in range(count)]
    times: list[list[np.ndarray]] = [[] for _ in range(count)]

    def loop(index: int) -> None:
        backend = lockstep.backend(index)
        player, state = Player(tulip, backend), backend.read()
        for table in plans[index]:
            run = player.play([table], start=state)
            state = run.last_state
            angles[index].append(run.log.q_rad)
            times[index].append(run.log.time_s)

    outcomes = lockstep.run([functools.partial(loop, index) for index in range(count)])
    assert [outcome.error for outcome in outcomes] == [None] * count
    return angles, times, float(sims[0].data.time)


def test_a_robot_moves_as_alone_while_the_other_plays_tables_of_other_lengths(
    tulip: Robot, field: FieldDescription, camera: CameraIntrinsics
) -> None:
    sway, other, longer = (
        synthetic_table(tulip, 1.0, 0.05),
        synthetic_table(tulip, 0.7, 0.08),
        synthetic_table(tulip, 1.3, 0.03),
    )
    together, times, end_s = _play(tulip, 2, [[sway, sway], [other, longer]], field, camera)
    alone, _, alone_end_s = _play(tulip, 1, [[sway, sway]], field, camera)
    # the same physics, to rounding: the other robot is 4 m away
    np.testing.assert_allclose(np.vstack(together[0]), np.vstack(alone[0]), atol=1e-12)
    # and as in the one-robot field scene of the episodes
    single = MujocoSim(tulip, build_field_scene(tulip, field, BALL_M, FAR[0], camera).compile())
    single.reset(tulip.q_standing_rad)
    place_robot(single, FAR[0])
    player, state, angles = Player(tulip, single), single.read(), []
    for table in (sway, sway):
        run = player.play([table], start=state)
        state = run.last_state
        angles.append(run.log.q_rad)
    np.testing.assert_allclose(np.vstack(together[0]), np.vstack(angles), atol=1e-9)
    # the second robot decided at 0.8 s, in the middle of the first's table, and played on at once
    period, ramp_s = tulip.control_period_s, 0.1  # CONTINUE_RAMP_S
    first_end_s = float(other.arrays["time_s"][-1]) + ramp_s
    assert times[1][0][-1] == pytest.approx(first_end_s, abs=1e-9)
    assert times[1][1][0] == pytest.approx(first_end_s + period, abs=1e-9)
    assert times[0][0][-1] > first_end_s + 0.2  # while robot 0 was still in its first table
    for runs in times:  # one clock: every period of every robot, no gap and no repeat
        np.testing.assert_allclose(np.diff(np.concatenate(runs)), period, atol=1e-9)
    assert end_s == pytest.approx(alone_end_s, abs=1e-9)
