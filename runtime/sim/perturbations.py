"""Perturbations of a MuJoCo run, one at a time, for robustness sweeps (`gaitlab robustness`).

`runtime.sim.perturbation_kinds.PERTURBATIONS` names each perturbation with its unit, its nominal
value (no perturbation), the direction in which it gets harder and its SI parameter.
`play_perturbed` builds the scene with the perturbation and plays the tables through the project's
`Player` (with or without the stabilizer), stopping at the supervisor's first safe state; gaitlab
judges the result (`gaitlab.robustness.outcome_of`).

`KINDS` is this module as a perturbation harness of `gaitlab.robustness` (its Monte Carlo
interface): every perturbation with the stabilizer on under its own name, and open loop as
`<name>_open_loop`, each with its one SI parameter.

Floor tilt is simulated by tilting gravity in the scene (the floor's frame), with the IMU's
orientation reported against the true vertical; pushes act on the torso for `PUSH_S` from the
middle of the single support nearest the middle of the sequence, in the robot's heading frame; the
box sits under the footprint where that single support's swing foot lands.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import mujoco
import numpy as np

from runtime.backend import JointCommand, RobotState
from runtime.balance.loop import BalanceLoop
from runtime.player import RAMP_S, PlaybackResult, Player
from runtime.robot.model import Robot
from runtime.robot.side import Side
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.perturbation_kinds import OPEN_LOOP, PERTURBATIONS
from runtime.sim.robot_scene import build_scene
from runtime.table import JointTable

PUSH_S = 0.1
"""Duration of a push [s]."""
BOX_MARGIN_M = 0.005
"""The box is larger than the foot's contact rectangle by this on every side [m]."""


def middle_single_support(tables: list[JointTable], ramp_rows: int) -> tuple[int, int, int]:
    """(first row, last row, stance side 0 left / 1 right) of the single support nearest the middle of
    the sequence, in the player's reference rows. Raises ValueError if there is none."""
    contacts = [np.ones((ramp_rows, 2), dtype=bool)]
    for index, table in enumerate(tables):
        rows = slice(1 if index else 0, None)
        contacts.append(np.column_stack([table.arrays["contact_left"], table.arrays["contact_right"]])[rows])
    contact = np.vstack(contacts)
    single = contact[:, 0] != contact[:, 1]
    edges = np.flatnonzero(np.diff(np.r_[0, single.astype(np.int8), 0]))
    spans = list(zip(edges[::2], edges[1::2] - 1, strict=True))
    if not spans:
        raise ValueError("the sequence has no single support")
    middle = ramp_rows + (len(contact) - ramp_rows) / 2
    start, stop = min(spans, key=lambda span: abs((span[0] + span[1]) / 2 - middle))
    return int(start), int(stop), 0 if contact[start, 0] else 1


def _row_pose(tables: list[JointTable], ramp_rows: int, row: int, side: int) -> np.ndarray:
    """The planned (4, 4) pose of sole `side` at reference row `row`."""
    key = ("transform_left_sole_to_world", "transform_right_sole_to_world")[side]
    offset = row - ramp_rows
    for index, table in enumerate(tables):
        n = len(table) - (1 if index else 0)
        if offset < n:
            return table.arrays[key][offset + (1 if index else 0)]
        offset -= n
    return tables[-1].arrays[key][-1]


class PerturbedBackend:
    """A `MujocoSim` seen through a perturbation: command delay, joint-angle noise, and the IMU's
    orientation rotated from the scene's frame into the true vertical's (tilted floor)."""

    def __init__(
        self,
        sim: MujocoSim,
        delay_steps: int,
        noise_rad: float,
        quat_scene_to_world_wxyz: np.ndarray,
        seed: int,
    ):
        self.sim = sim
        self.period_s = sim.period_s
        self.delay_steps = delay_steps
        self.noise_rad = noise_rad
        self.rotation = quat_scene_to_world_wxyz
        self.rng = np.random.default_rng(seed)
        self.queue: deque[JointCommand] = deque()

    def _seen(self, state: RobotState) -> RobotState:
        q = state.q_rad
        if self.noise_rad > 0:
            q = q + self.rng.normal(0.0, self.noise_rad, len(q))
        quat = _quat_multiply(self.rotation, state.quat_torso_to_world_wxyz)
        return RobotState(
            state.sequence,
            state.time_s,
            q,
            state.qd_rad_s,
            quat,
            state.gyro_rad_s,
            state.accel_m_s2,
            state.foot_force_N,
        )

    def reset(self, q_rad: np.ndarray) -> RobotState:
        self.queue.clear()
        return self._seen(self.sim.reset(q_rad))

    def step(self, command: JointCommand) -> RobotState:
        self.queue.append(command)  # until d commands are queued, the first one is held
        applied = self.queue.popleft() if len(self.queue) > self.delay_steps else self.queue[0]
        return self._seen(self.sim.step(applied))

    def close(self) -> None:
        self.sim.close()


def _quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def _tilt(kind: str, value: float) -> tuple[np.ndarray, np.ndarray]:
    """(gravity in the scene [m/s²], quaternion scene → true world) for a floor tilt `kind` of
    `value` [rad]; the robot walks along the scene's x."""
    angle = value
    axis = {
        "floor_uphill": (0.0, -1.0, 0.0),
        "floor_downhill": (0.0, 1.0, 0.0),
        "floor_roll_left": (-1.0, 0.0, 0.0),
        "floor_roll_right": (1.0, 0.0, 0.0),
    }.get(kind)
    if axis is None or angle == 0.0:
        return np.array([0.0, 0.0, -9.81]), np.array([1.0, 0.0, 0.0, 0.0])
    # the true world is the scene rotated by `angle` about `axis`: the floor tilts that way
    half = 0.5 * angle
    quat = np.array([math.cos(half), *(math.sin(half) * np.array(axis))])
    w, x, y, z = quat
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    gravity_scene = rotation.T @ np.array([0.0, 0.0, -9.81])
    return gravity_scene, quat


def perturbed_model(
    robot: Robot, tables: list[JointTable], kind: str, value: float, ramp_rows: int
) -> mujoco.MjModel:
    """The scene with perturbation `kind` at `value` (its SI parameter, `PERTURBATIONS[kind].parameter`)."""
    spec = build_scene(robot)
    if kind == "box" and value > 0:
        _, stop, stance = middle_single_support(tables, ramp_rows)
        pose = _row_pose(tables, ramp_rows, stop + 1, 1 - stance)
        corners = robot.contact_corners_in_sole_m(Side.LEFT)
        half = (corners.max(axis=0) - corners.min(axis=0))[:2] / 2 + BOX_MARGIN_M
        height = value
        yaw = math.atan2(pose[1, 0], pose[0, 0])
        spec.worldbody.add_geom(
            name="perturbation_box",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[half[0], half[1], height / 2],
            pos=[pose[0, 3], pose[1, 3], height / 2],
            quat=[math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)],
            rgba=[0.6, 0.4, 0.2, 1],
        )
    model = spec.compile()
    base = model.body(robot.base_link).id
    if kind == "torso_mass":
        model.body_mass[base] *= value
        model.body_inertia[base] *= value
    elif kind == "link_mass":
        model.body_mass[1:] *= value
        model.body_inertia[1:] *= value
    elif kind == "torso_com_forward":
        model.body_ipos[base, 0] += value
    elif kind == "friction":
        model.geom_friction[:, 0] *= value
    elif kind == "torque":
        model.actuator_gear[:, 0] *= value
    elif kind == "joint_damping":
        model.dof_damping[6:] *= value
        model.dof_frictionloss[6:] *= value
    elif kind.startswith("floor_"):
        model.opt.gravity[:] = _tilt(kind, value)[0]
    return model


def play_perturbed(
    robot: Robot,
    tables: list[JointTable],
    kind: str,
    value: float,
    balance: BalanceLoop | None,
    seed: int = 0,
) -> PlaybackResult:
    """Play `tables` in MuJoCo under perturbation `kind` = `value` (SI); `balance` None plays open
    loop; `seed` draws the joint-angle noise. The run stops at the supervisor's first safe state."""
    period = robot.control_period_s
    ramp_rows = round(RAMP_S / period)
    model = perturbed_model(robot, tables, kind, value, ramp_rows)
    sim = MujocoSim(robot, model)
    rotation = _tilt(kind, value)[1] if kind.startswith("floor_") else np.array([1.0, 0.0, 0.0, 0.0])
    backend = PerturbedBackend(
        sim,
        delay_steps=round(value / period) if kind == "delay" else 0,
        noise_rad=value if kind == "joint_noise" else 0.0,
        quat_scene_to_world_wxyz=rotation,
        seed=seed,
    )
    player = Player(robot, backend, balance=balance)
    each_period = None
    if kind.startswith("push_") and value > 0:
        each_period = _pusher(sim, robot, tables, kind, value, ramp_rows)

    return player.play(tables, ground_truth=sim.ground_truth, each_period=each_period, stop_when_safe=True)


def _pusher(
    sim: MujocoSim, robot: Robot, tables: list[JointTable], kind: str, force: float, ramp_rows: int
) -> Callable[[int, RobotState], None]:
    """The `each_period` that pushes the torso with `force` [N] for `PUSH_S` mid single support."""
    start, stop, stance = middle_single_support(tables, ramp_rows)
    first = (start + stop) // 2
    last = first + round(PUSH_S / sim.period_s)
    pose = _row_pose(tables, ramp_rows, first, stance)
    forward = pose[:3, 0] / np.linalg.norm(pose[:3, 0])
    left = np.array([-forward[1], forward[0], 0.0])
    toward_stance = left if stance == 0 else -left
    direction = {
        "push_forward": forward,
        "push_backward": -forward,
        "push_stance_side": toward_stance,
        "push_swing_side": -toward_stance,
    }[kind]
    body = sim.model.body(robot.base_link).id
    applied = sim.data.xfrc_applied

    def each_period(k: int, state: RobotState) -> None:
        if k == first:
            applied[body, :3] = force * direction
        elif k == last:
            applied[body, :3] = 0.0

    return each_period


@dataclass(frozen=True)
class PerturbationKind:
    """One kind of this harness (`gaitlab.robustness`'s interface): its SI parameter, and one MuJoCo
    playback under it, stabilized or open loop."""

    kind: str
    stabilized: bool

    @property
    def parameters(self) -> tuple[str, ...]:
        return (PERTURBATIONS[self.kind].parameter,)

    def play(
        self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float], seed: int
    ) -> PlaybackResult:
        balance = BalanceLoop.of(robot) if self.stabilized else None
        return play_perturbed(robot, tables, self.kind, float(parameters[self.parameters[0]]), balance, seed)


KINDS: dict[str, PerturbationKind] = {
    **{name: PerturbationKind(name, True) for name in PERTURBATIONS},
    **{name + OPEN_LOOP: PerturbationKind(name, False) for name in PERTURBATIONS},
}
"""The harness: every perturbation stabilized (its name) and open loop (`<name>_open_loop`)."""
