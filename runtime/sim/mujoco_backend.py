"""The robot in MuJoCo, in-process and headless: the `Backend` of simulation.

`step` applies a command for one 1 ms step and returns the sensor readings (joint encoders, IMU,
foot touch sensors) as a `RobotState`; ground truth (base pose, sole poses) is available for tests
and figures through `base_pose()` and `sole_position_m()`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.robot.frames import quat_torso_to_world_wxyz
from runtime.robot.model import Robot, floor_placement_of_base
from runtime.robot.side import SIDES, Side
from runtime.sim.robot_scene import compiled_scene


class MujocoSim:
    """MuJoCo model and data of a robot, with joint vectors in the robot's joint order.

    A scene with several robots names each robot's elements with its `prefix` (`runtime.sim.team_scene`);
    its robots then share one `data`."""

    def __init__(
        self,
        robot: Robot,
        model: mujoco.MjModel | None = None,
        prefix: str = "",
        data: mujoco.MjData | None = None,
    ):
        self.robot = robot
        self.model = compiled_scene(robot) if model is None else model
        self.data = mujoco.MjData(self.model) if data is None else data
        self.prefix = prefix
        self.period_s = float(self.model.opt.timestep)
        joints = [self.model.joint(prefix + name) for name in robot.joint_names]
        self._qpos_index = np.array([int(j.qposadr[0]) for j in joints])
        self._qvel_index = np.array([int(j.dofadr[0]) for j in joints])
        self._actuator_index = np.array([self.model.actuator(prefix + name).id for name in robot.joint_names])
        self._base_qpos = int(self.model.joint(prefix + "floating_base").qposadr[0])
        self._base_body = self.model.body(prefix + robot.base_link).id
        self._base_dof = int(self.model.joint(prefix + "floating_base").dofadr[0])
        self._owns_data = data is None

        def address(name: str) -> slice:
            sensor = self.model.sensor(prefix + name)
            return slice(int(sensor.adr[0]), int(sensor.adr[0] + sensor.dim[0]))

        self._pos = np.array([address(f"{name}_pos").start for name in robot.joint_names])
        self._vel = np.array([address(f"{name}_vel").start for name in robot.joint_names])
        self._imu = {key: address(f"imu_{key}") for key in ("quat", "gyro", "accel")}
        self._touch = np.array([address(f"{side}_touch_{k}").start for side in SIDES for k in range(4)])
        self._damping = robot.kd_Nms_per_rad.copy()
        self._sequence = 0

    def reset(self, q_rad: np.ndarray, clearance_m: float = 0.001) -> RobotState:
        """Joints at `q_rad`, at rest, soles `clearance_m` above the floor (at the origin facing +x;
        with a shared `data` only this robot is moved)."""
        import pinocchio as pin

        if self._owns_data:
            mujoco.mj_resetData(self.model, self.data)
        else:  # the other robots of the scene stay where they are
            self.data.qvel[self._base_dof : self._base_dof + 6] = 0.0
            self.data.qvel[self._qvel_index] = 0.0
        base = floor_placement_of_base(self.robot, q_rad)
        self.data.qpos[self._base_qpos : self._base_qpos + 3] = base.translation + [0, 0, clearance_m]
        quaternion = pin.Quaternion(base.rotation).coeffs()  # xyzw
        self.data.qpos[self._base_qpos + 3 : self._base_qpos + 7] = quaternion[[3, 0, 1, 2]]
        self.data.qpos[self._qpos_index] = q_rad
        mujoco.mj_forward(self.model, self.data)
        self._sequence = 0
        return self.read()

    @property
    def torso_body(self) -> int:
        """MuJoCo id of the base link's body (where a push is applied, `runtime.sim.pushes`)."""
        return self._base_body

    def place(self, position_m: np.ndarray, quat_wxyz: np.ndarray, q_rad: np.ndarray) -> RobotState:
        """Put the torso at `position_m` [m] and orientation `quat_wxyz` in the world and the joints at
        `q_rad`, at rest (a robot dropped onto the floor lying, `runtime.sim.getup_run`)."""
        base = self._base_qpos
        self.data.qpos[base : base + 3] = position_m
        self.data.qpos[base + 3 : base + 7] = quat_wxyz
        self.data.qpos[self._qpos_index] = q_rad
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        return self.read()

    def read(self) -> RobotState:
        """The current sensor readings; the IMU's turned from its mounting into the torso's axes."""
        sensors = self.data.sensordata
        imu_to_base = self.robot.rotation_imu_to_base
        state = RobotState(
            sequence=self._sequence,
            time_s=float(self.data.time),
            q_rad=sensors[self._pos].copy(),
            qd_rad_s=sensors[self._vel].copy(),
            quat_torso_to_world_wxyz=quat_torso_to_world_wxyz(sensors[self._imu["quat"]], imu_to_base),
            gyro_rad_s=imu_to_base @ sensors[self._imu["gyro"]],
            accel_m_s2=imu_to_base @ sensors[self._imu["accel"]],
            foot_force_N=sensors[self._touch].copy(),
        )
        self._sequence += 1
        return state

    def step(self, command: JointCommand) -> RobotState:
        """Apply `command` for one time step (actuators saturate at the torque limits)."""
        self.apply(command)
        mujoco.mj_step(self.model, self.data)
        return self.read()

    def apply(self, command: JointCommand) -> None:
        """Set this robot's motor torques for the next step from `command` (damping: −K_D q̇)."""
        if command.mode is CommandMode.DAMPING:
            torque = -self._damping * self.data.qvel[self._qvel_index]
        else:
            torque = command.torque_Nm
        self.data.ctrl[self._actuator_index] = torque

    def close(self) -> None:
        """Nothing to release in-process."""

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Ground truth: torso position [m] and orientation quaternion (wxyz) in the world."""
        base = self._base_qpos
        return self.data.qpos[base : base + 3].copy(), self.data.qpos[base + 3 : base + 7].copy()

    def sole_position_m(self, side: Side) -> np.ndarray:
        """Ground truth: position of a sole frame in the world [m]."""
        return self.data.site(self.prefix + self.robot.sole_frame(side)).xpos.copy()

    def ground_truth(self) -> tuple[np.ndarray, np.ndarray]:
        """Ground truth for a player's log: base position [m] and the (2, 3) left and right sole positions [m]."""
        return self.base_pose()[0], np.array(
            [self.sole_position_m(Side.LEFT), self.sole_position_m(Side.RIGHT)]
        )

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised so far, by name, with their counts (empty when none)."""
        return {
            mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(self.data.warning) if w.number > 0
        }
