"""Fast get-up rollouts (runtime/sim/getup_rollout.py): the servo actuators apply exactly the runtime's
clipped PD + feed-forward law, the fall watch's interpolated planned tilt stays close to the runtime's,
and a rollout of a get-up table ends where the runtime's playback of the same table ends."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from gaitlab.getup_search import search_table
from gaitlab.getup_templates import TEMPLATES
from runtime.getup import GetUp, planned_torso_tilt_rad
from runtime.player import Player
from runtime.robot.model import load_robot
from runtime.sim.getup_rollout import (
    STATE_SPEC,
    _planned_tilt_rad,
    controls,
    lying_pose,
    rollouts,
    servo_model,
)
from runtime.sim.getup_run import LyingStart, get_up, lay_down
from runtime.sim.mujoco_backend import MujocoSim


@pytest.fixture(scope="module")
def robot():
    return load_robot("tulip")


def test_servo_force_is_the_clipped_pd_law(robot) -> None:
    model = servo_model(robot)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    joints_q = [int(model.joint(n).qposadr[0]) for n in robot.joint_names]
    joints_v = [int(model.joint(n).dofadr[0]) for n in robot.joint_names]
    actuators = [model.actuator(n).id for n in robot.joint_names]
    limit = robot.limits.torque_Nm
    clipped = 0
    for _ in range(20):
        q = rng.uniform(robot.limits.lower_rad, robot.limits.upper_rad)
        qd = rng.normal(0, 2, robot.nq)
        q_d, qd_d, tau_ff = (
            q + rng.normal(0, 0.02, robot.nq),
            rng.normal(0, 2, robot.nq),
            rng.normal(0, 5, robot.nq),
        )
        data.qpos[joints_q], data.qvel[joints_v] = q, qd
        data.ctrl[actuators] = robot.kp_Nm_per_rad * q_d + robot.kd_Nms_per_rad * qd_d + tau_ff
        mujoco.mj_forward(model, data)
        law = robot.kp_Nm_per_rad * (q_d - q) + robot.kd_Nms_per_rad * (qd_d - qd) + tau_ff
        clipped += int(np.sum(np.abs(law) > limit))
        np.testing.assert_allclose(data.actuator_force[actuators], np.clip(law, -limit, limit), atol=1e-9)
    assert clipped > 0  # both branches of the clip were exercised


def test_interpolated_planned_tilt_is_within_a_tenth_of_a_degree(robot) -> None:
    template = TEMPLATES["face_down_walk_in"]
    table, _ = search_table(template, template.middle())
    phases, period = table.metadata["phases"], robot.control_period_s
    steps, ramp = table.arrays["time_s"].size + 1000, 1000
    fast = _planned_tilt_rad(phases, steps, ramp, period)
    exact = np.array([planned_torso_tilt_rad(phases, max(k - ramp, 0) * period) for k in range(steps)])
    assert np.max(np.abs(fast - exact)) < math.radians(0.1)


def test_rollout_ends_where_the_runtime_playback_ends(robot) -> None:
    """The same PD-only table from the same lying pose: the fall watch trips at the same step (within
    5 ms) and the torso ends within 5 mm and 1 deg of the runtime's."""
    template = TEMPLATES["face_down"]
    table, _ = search_table(template, template.middle())
    seed = 2
    pose = lying_pose(robot, LyingStart.FACE_DOWN, seed)
    fast = rollouts(robot, servo_model(robot), table, [pose])[0]

    sim = MujocoSim(robot)
    state = lay_down(sim, LyingStart.FACE_DOWN, np.random.default_rng(seed))
    sequence = GetUp(max_failures=1)
    sequence.fell(state.time_s, "laid down")
    run = get_up(sim, Player(robot, sim), {template.name: table}, state, sequence, 15.0)
    failed = [e.time_s - state.time_s for e in run.events if e.what == "get_up_failed"]
    assert fast.fell_at_s is not None and len(failed) == 1  # this table falls in both: a timed event
    assert fast.fell_at_s == pytest.approx(failed[0], abs=0.005)
    np.testing.assert_allclose(fast.torso_position_m, sim.base_pose()[0], atol=0.005)
    assert math.degrees(abs(fast.final_tilt_rad - run.final_tilt_rad)) < 1.0
    assert fast.torque_asked_peak_ratio == pytest.approx(run.torque_asked_peak_ratio, rel=0.05)


def test_controls_start_with_the_runtime_ramp_from_the_lying_joints(robot) -> None:
    template = TEMPLATES["face_down"]
    table, _ = search_table(template, template.middle())
    pose = lying_pose(robot, LyingStart.FACE_DOWN, 1)
    reference, ctrl = controls(robot, table, pose.q_rad)
    np.testing.assert_allclose(reference.q_rad[0], pose.q_rad, atol=1e-12)
    np.testing.assert_allclose(
        reference.q_rad[reference.ramp_rows], table.arrays["q_desired_rad"][0], atol=1e-12
    )
    assert ctrl.shape == (reference.ramp_rows + table.arrays["time_s"].size, robot.nq)
    assert pose.state.size == mujoco.mj_stateSize(servo_model(robot), STATE_SPEC)
