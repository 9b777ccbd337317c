"""The torque check of a simulated keyframe motion (gaitlab/motion/simulated.py, runtime/sim/knot_sim.py): MuJoCo's inverse
dynamics of a simulated trajectory gives back the actuator forces that produced it (the forward
simulation is the oracle), the floating base needing nothing the contacts do not explain, also while
motors saturate."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from gaitlab.motion.simulated import INVERSE_TOLERANCE_NM, MAX_BASE_RESIDUAL_SHARE
from runtime.robot.model import load_robot
from runtime.sim.getup_rollout import STATE_SPEC, lying_pose, servo_model
from runtime.sim.getup_run import LyingStart
from runtime.sim.knot_sim import KnotSim


@pytest.fixture(scope="module")
def robot():
    return load_robot("tulip")


@pytest.mark.parametrize("start", [LyingStart.FACE_DOWN, LyingStart.FACE_UP])
def test_inverse_dynamics_returns_the_forces_that_moved_the_simulation(robot, start) -> None:
    model = servo_model(robot)
    data = mujoco.MjData(model)
    pose = lying_pose(robot, start, 7)
    mujoco.mj_setState(model, data, pose.state, STATE_SPEC)
    rng = np.random.default_rng(1)
    steps = 400
    targets = np.repeat(rng.uniform(-0.8, 0.8, (steps // 50, robot.nq)), 50, axis=0)
    ctrl = robot.kp_Nm_per_rad * targets
    dofs = np.array([int(model.joint(n).dofadr[0]) for n in robot.joint_names])
    states = np.empty((steps + 1, mujoco.mj_stateSize(model, STATE_SPEC)))
    applied = np.empty((steps, robot.nq))
    mujoco.mj_getState(model, data, states[0], STATE_SPEC)
    contacts = 0
    for k in range(steps):
        data.ctrl[:] = ctrl[k]
        mujoco.mj_step(model, data)
        applied[k] = data.qfrc_actuator[dofs]
        contacts = max(contacts, data.ncon)
        mujoco.mj_getState(model, data, states[k + 1], STATE_SPEC)
    saturated = np.isclose(np.abs(applied), robot.limits.torque_Nm)
    assert saturated.any() and (~saturated).any() and contacts > 0  # the cases the check must get right
    sim = KnotSim(robot, model)
    tau, base = sim.inverse_dynamics_Nm(states, ctrl)
    weight_N = sim.weight_N
    error_Nm = np.max(np.abs(tau - applied), axis=1)
    residual = np.linalg.norm(base[:, :3], axis=1) / weight_N
    # exact but where a contact appears and the forward solver stops at its own tolerance
    assert np.mean(error_Nm < 1e-9) >= 0.99 and np.mean(residual < 1e-9) >= 0.99
    assert error_Nm.max() < INVERSE_TOLERANCE_NM and residual.max() < MAX_BASE_RESIDUAL_SHARE
