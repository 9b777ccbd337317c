"""The MuJoCo scene built from the description agrees with pinocchio, compiles cleanly and stands."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from runtime.backend import CommandMode, JointCommand
from runtime.robot.model import Robot, floor_placement_of_base, load_robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.robot_scene import compiled_scene
from runtime.sim.standing import simulate_standing
from tests.paths import ROBOTS

ROBOT_FOLDERS = sorted(p for p in ROBOTS.iterdir() if (p / "robot.yaml").is_file())


def _pinocchio_at(robot: Robot, q_robot: np.ndarray) -> tuple[pin.Model, pin.Data, np.ndarray]:
    """Floating-base model, data and configuration with the base where the MuJoCo reset puts it."""
    model = robot.pinocchio_floating_base
    base = floor_placement_of_base(robot, q_robot)
    q = pin.neutral(model)
    q[:7] = pin.SE3ToXYZQUAT(base)
    fixed = robot.pinocchio_fixed_base
    for i, name in enumerate(robot.joint_names):
        q[model.joints[model.getJointId(name)].idx_q] = q_robot[i]
        assert fixed.getJointId(name) + 1 == model.getJointId(name)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return model, data, q


def test_body_masses_agree(tulip: Robot) -> None:
    mj = compiled_scene(tulip)
    model = tulip.pinocchio_floating_base
    for joint_id in range(2, model.njoints):
        body = mj.body(tulip.tree.joints[model.names[joint_id]].child)
        assert mj.body_mass[body.id] == pytest.approx(model.inertias[joint_id].mass, abs=1e-12)
    assert mj.body_mass[mj.body(tulip.base_link).id] == pytest.approx(model.inertias[1].mass)


def test_standing_com_and_feet_agree(tulip: Robot) -> None:
    sim = MujocoSim(tulip)
    sim.reset(tulip.q_standing_rad, clearance_m=0.0)
    model, data, q = _pinocchio_at(tulip, tulip.q_standing_rad)
    com_pin = pin.centerOfMass(model, data, q)
    com_mj = sim.data.subtree_com[sim.model.body(tulip.base_link).id]
    assert np.linalg.norm(com_mj - com_pin) < 1e-3
    for side in ("left", "right"):
        sole = data.oMf[model.getFrameId(tulip.sole_frame(side))]
        for k, corner in enumerate(tulip.contact_corners_in_sole_m(side)):
            site = sim.data.site(f"{side}_contact_{k}").xpos
            assert np.linalg.norm(site - sole.act(corner)) < 1e-9
            assert abs(site[2]) < 1e-9  # on the floor
        box = sim.model.geom(f"{side}_foot_box")
        assert np.allclose(
            np.sort(box.size[:2] * 2), np.sort(np.ptp(tulip.contact_corners_in_sole_m(side)[:, :2], axis=0))
        )


def test_joint_axes_and_limits_agree(tulip: Robot) -> None:
    sim = MujocoSim(tulip)
    rng = np.random.default_rng(1)
    q_robot = rng.uniform(tulip.limits.lower_rad, tulip.limits.upper_rad)
    sim.reset(tulip.q_standing_rad, clearance_m=0.0)
    sim.data.qpos[sim._qpos_index] = q_robot
    mujoco.mj_kinematics(sim.model, sim.data)
    model = tulip.pinocchio_floating_base
    data = model.createData()
    q = pin.neutral(model)
    q[:3] = sim.data.qpos[:3]
    q[3:7] = sim.data.qpos[[4, 5, 6, 3]]
    for i, name in enumerate(tulip.joint_names):
        q[model.joints[model.getJointId(name)].idx_q] = q_robot[i]
    jacobian_in_world = pin.computeJointJacobians(model, data, q)
    for i, name in enumerate(tulip.joint_names):
        jid = model.getJointId(name)
        axis_pin = jacobian_in_world[3:, model.joints[jid].idx_v]
        joint = sim.model.joint(name)
        assert np.allclose(sim.data.xaxis[joint.id], axis_pin, atol=1e-9)
        assert np.allclose(sim.data.xanchor[joint.id], data.oMi[jid].translation, atol=1e-9)
        assert np.allclose(joint.range, [tulip.limits.lower_rad[i], tulip.limits.upper_rad[i]])
        actuator = sim.model.actuator(name)
        assert np.allclose(actuator.ctrlrange, [-tulip.limits.torque_Nm[i], tulip.limits.torque_Nm[i]])
        assert sim.model.dof_armature[joint.dofadr[0]] == pytest.approx(tulip.armature_kgm2[i])


@pytest.mark.parametrize("folder", ROBOT_FOLDERS, ids=[p.name for p in ROBOT_FOLDERS])
def test_every_scene_compiles_and_steps_1s_without_warnings(folder: Path) -> None:
    robot = load_robot(folder)
    sim = MujocoSim(robot)
    sim.reset(robot.q_standing_rad, clearance_m=0.001)
    rng = np.random.default_rng(0)
    for k in range(1000):
        sim.step(
            JointCommand(k, CommandMode.TORQUE, rng.uniform(-0.2, 0.2, robot.nq) * robot.limits.torque_Nm)
        )
    assert sim.warnings() == {}
    assert np.all(np.isfinite(sim.data.qpos))


def test_tulip_stands_10s_under_pd_at_1kHz(tulip: Robot) -> None:
    result = simulate_standing(tulip, 10.0)
    print(
        f"standing 10 s: max tilt {result.max_tilt_rad:.4f} rad, joint error RMS {result.final_joint_error_rms_rad:.4f} rad, "
        f"feet {result.foot_force_N} N, {result.real_time_factor:.1f}x real time"
    )
    assert result.max_tilt_rad < 0.05
    assert result.warnings == {}
    weight = 30.0 * 9.81
    assert sum(result.foot_force_N.values()) == pytest.approx(weight, rel=0.02)
