"""The MuJoCo side of the get-up sampling and of the simulated-motion checks (docs/getup.md,
"Predictive sampling", "Dynamic get-ups"): batched open-loop rollouts of the servo model
(`runtime.sim.getup_rollout.servo_model`) with `mujoco.rollout` in one thread, what a state shows
(torso height and tilt, CoM to the feet, contacts), the CoM of a posture standing on flat soles, and
the inverse dynamics of a simulated trajectory."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from runtime.sim.getup_rollout import STATE_SPEC

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.sim.getup_rollout import ServoModel


@dataclass(frozen=True)
class Figures:
    """What one state shows. Lengths [m], angles [rad], world axes."""

    height_m: float
    """Torso origin above the floor."""
    tilt_rad: float
    com_to_feet_m: float
    """CoM to the middle of the feet, in the ground plane."""
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    base_velocity: np.ndarray
    """(6,) the floating base's velocity (linear [m/s], angular [rad/s])."""
    feet_height_m: np.ndarray
    """(2,) left, right foot origins above the floor."""
    quat_wxyz: np.ndarray


class KnotSim:
    """Rollouts of `model` (the servo model of `robot`) and views of its states."""

    def __init__(self, robot: Robot, model: ServoModel) -> None:
        self.robot, self.model = robot, model
        self.data, self._rollout_data = mujoco.MjData(model), mujoco.MjData(model)
        self.joint_q = np.array([int(model.joint(n).qposadr[0]) for n in robot.joint_names])
        self.joint_v = np.array([int(model.joint(n).dofadr[0]) for n in robot.joint_names])
        self.base = int(model.joint("floating_base").qposadr[0])
        self.torso = model.body("torso").id
        self.feet = [model.body("left_foot").id, model.body("right_foot").id]
        self.mass = model.body_mass / model.body_mass.sum()
        self.weight_N = float(np.sum(model.body_mass) * np.linalg.norm(model.opt.gravity))
        self.state_size = mujoco.mj_stateSize(model, STATE_SPEC)
        self._posture(robot.q_standing_rad)
        lowest = min(self.data.xpos[f][2] for f in self.feet)
        self.standing_height_m = float(self.data.xpos[self.torso][2] - lowest)

    def rollout(self, starts: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        """The states (batch, steps, nstate) after each step from `starts` ((batch,) nstate) under `ctrl`
        ((batch,) steps, nu)."""
        states, _ = mj_rollout.rollout(self.model, self._rollout_data, starts, ctrl)
        return np.asarray(states)

    def figures(self, state: np.ndarray) -> Figures:
        """What `state` shows (forward kinematics only)."""
        mujoco.mj_setState(self.model, self.data, state, STATE_SPEC)
        mujoco.mj_kinematics(self.model, self.data)
        x, y = self.data.qpos[self.base + 4], self.data.qpos[self.base + 5]
        com = self.mass @ self.data.xipos
        feet = 0.5 * (self.data.xpos[self.feet[0]] + self.data.xpos[self.feet[1]])
        return Figures(
            height_m=float(self.data.xpos[self.torso][2]),
            tilt_rad=math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0)),
            com_to_feet_m=float(np.hypot(*(com[:2] - feet[:2]))),
            q_rad=self.data.qpos[self.joint_q].copy(),
            qd_rad_s=self.data.qvel[self.joint_v].copy(),
            base_velocity=self.data.qvel[:6].copy(),
            feet_height_m=np.array([self.data.xpos[f][2] for f in self.feet]),
            quat_wxyz=self.data.qpos[self.base + 3 : self.base + 7].copy(),
        )

    def contacts(self, state: np.ndarray) -> tuple[str, ...]:
        """The bodies touching the floor in `state`."""
        mujoco.mj_setState(self.model, self.data, state, STATE_SPEC)
        mujoco.mj_forward(self.model, self.data)
        bodies = set()
        for contact in self.data.contact[: self.data.ncon]:
            for geom in (contact.geom1, contact.geom2):
                body = int(self.model.geom_bodyid[geom])
                if body:
                    bodies.add(self.model.body(body).name)
        return tuple(sorted(bodies))

    def _posture(self, q_rad: np.ndarray) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.joint_q] = q_rad
        mujoco.mj_kinematics(self.model, self.data)

    def com_on_flat_soles(self, q_rad: np.ndarray) -> tuple[np.ndarray, float]:
        """For joint angles `q_rad` with the left sole flat on the floor: the CoM from the middle of the
        feet in the left foot's axes [m], and the torso's pitch [rad] (forward positive)."""
        self._posture(q_rad)
        foot = self.data.xmat[self.feet[0]].reshape(3, 3)
        middle = 0.5 * (self.data.xpos[self.feet[0]] + self.data.xpos[self.feet[1]])
        torso = foot.T  # the torso's orientation once the foot is turned flat
        return foot.T @ (self.mass @ self.data.xipos - middle), math.atan2(torso[0, 2], torso[2, 2])

    def inverse_dynamics_Nm(self, states: np.ndarray, ctrl: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """For each state but the last of `states` (n, nstate; one physics step apart, `ctrl` (n − 1,
        nu) between): the joint forces [N·m] (n − 1, nq; robot joint order) and the floating base's
        (n − 1, 6) that `mj_inverse` finds for the acceleration a to the next state. MuJoCo's implicit
        step moves the velocity by h (M − h D)⁻¹ f, D the velocity derivative of the joint damping and
        of each actuator force not at its `forcerange`; a is turned back into the continuous
        acceleration M⁻¹ (M − h D) a before the (continuous-time) `mj_inverse`, which makes the result
        exact for MuJoCo's own step."""
        model, data, after = self.model, self.data, mujoco.MjData(self.model)
        dofs = self.joint_v
        joints, base = np.empty((len(states) - 1, len(dofs))), np.empty((len(states) - 1, 6))
        qpos_index = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        low, high = model.actuator_forcerange[:, 0], model.actuator_forcerange[:, 1]
        bias = model.actuator_biasprm
        h = model.opt.timestep
        correction = np.empty((1, model.nv))
        for k in range(len(states) - 1):
            mujoco.mj_setState(model, data, states[k], STATE_SPEC)
            mujoco.mj_setState(model, after, states[k + 1], STATE_SPEC)
            a = (after.qvel - data.qvel) / h
            force = ctrl[k] + bias[:, 0] + bias[:, 1] * data.qpos[qpos_index] + bias[:, 2] * data.qvel[dofs]
            damping = -model.dof_damping.copy()
            damping[dofs] += np.where((force <= low) | (force >= high), 0.0, bias[:, 2])
            mujoco.mj_fwdPosition(model, data)
            mujoco.mj_solveM(model, data, correction, (damping * a)[None])
            data.qacc[:] = a - h * correction[0]
            mujoco.mj_inverse(model, data)
            joints[k], base[k] = data.qfrc_inverse[dofs], data.qfrc_inverse[:6]
        return joints, base
