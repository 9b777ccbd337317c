"""Task-space trajectories: the cosine velocity profile of eq. (2), stitched over phases (eq. 3).

Within phase i of duration t_f, with τ = t/t_f:
    x(t) = x0 + (xf − x0)·(τ − sin(2πτ)/(2π)),    ẋ(t) = (xf − x0)/t_f · (1 − cos 2πτ),
so the velocity is zero at both ends and phases join continuously in position and velocity. At a
change of stance foot the task vector is re-expressed in the new stance frame; the world poses of
the feet are carried across so they stay continuous.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from gaitlab.phases.gait import Gait, Phase
from gaitlab.phases.posture import COM, SWING, SWING_RPY
from runtime.maths.profile import cosine_profile
from runtime.maths.rotations import invert, matrix_to_rpy, midway_on_ground, rpy_to_matrix
from runtime.robot.side import Side

DEFAULT_RATE_HZ = 1000.0


@dataclass(frozen=True)
class Displacement:
    """Net motion of the standing frame (middle between the soles) from a gait's start to its end."""

    dx_m: float
    dy_m: float
    dyaw_rad: float


@dataclass(frozen=True)
class Trajectory:
    """A sampled gait. Arrays have one row per sample; task vectors are in each sample's stance frame."""

    rate_hz: float
    time_s: np.ndarray
    phase_index: np.ndarray
    stance_is_left: np.ndarray
    contact_left: np.ndarray
    contact_right: np.ndarray
    task: np.ndarray
    """(n, 12) x = [p_com, p_swing (m), rpy_torso, rpy_swing (rad)] in the stance sole frame."""
    task_rate: np.ndarray
    """(n, 12) dx/dt [m/s, rad/s (RPY rates)]."""
    transform_left_sole_to_world: np.ndarray
    transform_right_sole_to_world: np.ndarray
    transform_stance_to_world: np.ndarray
    net_displacement: Displacement

    def __len__(self) -> int:
        return len(self.time_s)


def phase_start_times_s(gait: Gait) -> np.ndarray:
    """Start time of every phase [s]."""
    return np.concatenate([[0.0], np.cumsum([phase.duration_s for phase in gait.phases])[:-1]])


def stance_poses_in_world(phases: tuple[Phase, ...]) -> list[np.ndarray]:
    """World pose (4×4) of each phase's stance sole; the world is the middle between the soles at the start."""
    first = phases[0]
    poses = [invert(midway_on_ground(first.start.transform_swing_to_stance()))]
    for previous, phase in itertools.pairwise(phases):
        pose = poses[-1]
        if phase.stance is not previous.stance:
            pose = pose @ previous.end.transform_swing_to_stance()
        poses.append(pose)
    return poses


def sample(gait: Gait, rate_hz: float = DEFAULT_RATE_HZ) -> Trajectory:
    """Sample a gait at `rate_hz` from t = 0 to the last sample period within its duration: its
    planned motion (a dynamic gait, `gaitlab.dynamic`), else eq. (2) between the phase postures."""
    if gait.motion is not None:
        return gait.motion.sample(gait, rate_hz)
    return sample_phases(gait, rate_hz)


def sample_phases(gait: Gait, rate_hz: float = DEFAULT_RATE_HZ) -> Trajectory:
    """Eq. (2) between the phase postures at `rate_hz` from t = 0 to the last sample period within its duration."""
    starts = phase_start_times_s(gait)
    count = int(np.floor(gait.duration_s * rate_hz + 1e-9)) + 1
    time = np.arange(count) / rate_hz
    index = np.clip(np.searchsorted(starts, time, side="right") - 1, 0, len(gait.phases) - 1)
    task = np.empty((count, 12))
    rate = np.empty((count, 12))
    stance_poses = stance_poses_in_world(gait.phases)
    stance_to_world = np.empty((count, 4, 4))
    for i, phase in enumerate(gait.phases):
        mask = index == i
        tau = np.clip((time[mask] - starts[i]) / phase.duration_s, 0.0, 1.0)
        s, ds = cosine_profile(tau)
        delta = phase.end.vector - phase.start.vector
        task[mask] = phase.start.vector + s[:, None] * delta
        rate[mask] = ds[:, None] * delta / phase.duration_s
        stance_to_world[mask] = stance_poses[i]
    swing_to_stance = np.zeros((count, 4, 4))
    swing_to_stance[:, :3, :3] = rpy_to_matrix(task[:, SWING_RPY])
    swing_to_stance[:, :3, 3] = task[:, SWING]
    swing_to_stance[:, 3, 3] = 1.0
    swing_to_world = stance_to_world @ swing_to_stance
    stance_is_left = np.array([phase.stance is Side.LEFT for phase in gait.phases])[index]
    contact = {side: np.array([phase.contact(side) for phase in gait.phases])[index] for side in Side}
    left = np.where(stance_is_left[:, None, None], stance_to_world, swing_to_world)
    right = np.where(stance_is_left[:, None, None], swing_to_world, stance_to_world)
    return Trajectory(
        rate_hz=rate_hz,
        time_s=time,
        phase_index=index.astype(np.int32),
        stance_is_left=stance_is_left,
        contact_left=contact[Side.LEFT],
        contact_right=contact[Side.RIGHT],
        task=task,
        task_rate=rate,
        transform_left_sole_to_world=left,
        transform_right_sole_to_world=right,
        transform_stance_to_world=stance_to_world,
        net_displacement=net_displacement(gait),
    )


def net_displacement(gait: Gait) -> Displacement:
    """Motion of the middle between the soles from the first posture to the last, in the start frame."""
    last = gait.phases[-1]
    middle = stance_poses_in_world(gait.phases)[-1] @ midway_on_ground(last.end.transform_swing_to_stance())
    return Displacement(float(middle[0, 3]), float(middle[1, 3]), float(matrix_to_rpy(middle[:3, :3])[2]))


def com_in_world(trajectory: Trajectory) -> np.ndarray:
    """(n, 3) CoM positions in the world frame [m]."""
    homogeneous = np.concatenate([trajectory.task[:, COM], np.ones((len(trajectory), 1))], axis=1)
    return np.einsum("nij,nj->ni", trajectory.transform_stance_to_world, homogeneous)[:, :3]
