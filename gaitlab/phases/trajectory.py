"""Task-space trajectories: the cosine velocity profile of eq. (2), stitched over phases (eq. 3).

Within phase i of duration t_f, with τ = t/t_f:
    x(t) = x0 + (xf − x0)·(τ − sin(2πτ)/(2π)),    ẋ(t) = (xf − x0)/t_f · (1 − cos 2πτ),
so the velocity is zero at both ends and phases join continuously in position and velocity. At a
change of stance foot the task vector is re-expressed in the new stance frame; the world poses of
the feet are carried across so they stay continuous.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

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


def phase_index_of(gait: Gait, time_s: np.ndarray) -> np.ndarray:
    """The phase of every sample time [s] (the last phase from its end on)."""
    starts = phase_start_times_s(gait)
    return np.clip(np.searchsorted(starts, time_s, side="right") - 1, 0, len(gait.phases) - 1)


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
    return with_task(gait, rate_hz, *phase_task(gait, rate_hz))


def phase_task(
    gait: Gait, rate_hz: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(time [s], phase index, task, task rate, stance sole to world (n, 4, 4)) of eq. (2) between the
    phase postures at `rate_hz` (`sample_phases` without the soles' world poses)."""
    starts = phase_start_times_s(gait)
    count = sample_count(gait.duration_s, rate_hz)
    time = np.arange(count) / rate_hz
    index = phase_index_of(gait, time)
    phases = gait.phases
    start = np.stack([phase.start.vector for phase in phases])
    delta = np.stack([phase.end.vector - phase.start.vector for phase in phases])
    duration = np.array([phase.duration_s for phase in phases])[index]
    tau = np.clip((time - starts[index]) / duration, 0.0, 1.0)
    s, ds = cosine_profile(tau)
    task = start[index] + s[:, None] * delta[index]
    rate = ds[:, None] * delta[index] / duration[:, None]
    return time, index, task, rate, np.stack(stance_poses_in_world(phases))[index]


def with_task(
    gait: Gait,
    rate_hz: float,
    time_s: np.ndarray,
    phase_index: np.ndarray,
    task: np.ndarray,
    task_rate: np.ndarray,
    transform_stance_to_world: np.ndarray,
) -> Trajectory:
    """The trajectory of task vectors and rates along a gait's phases (`phase_task`); the swing sole's
    world pose follows the task."""
    swing_to_stance = np.zeros((len(task), 4, 4))
    swing_to_stance[:, :3, :3] = rpy_to_matrix(task[:, SWING_RPY])
    swing_to_stance[:, :3, 3] = task[:, SWING]
    swing_to_stance[:, 3, 3] = 1.0
    swing_to_world = transform_stance_to_world @ swing_to_stance
    stance_is_left = np.array([phase.stance is Side.LEFT for phase in gait.phases])[phase_index]
    contact = {side: np.array([phase.contact(side) for phase in gait.phases])[phase_index] for side in Side}
    left = np.where(stance_is_left[:, None, None], transform_stance_to_world, swing_to_world)
    right = np.where(stance_is_left[:, None, None], swing_to_world, transform_stance_to_world)
    return Trajectory(
        rate_hz=rate_hz,
        time_s=time_s,
        phase_index=phase_index.astype(np.int32),
        stance_is_left=stance_is_left,
        contact_left=contact[Side.LEFT],
        contact_right=contact[Side.RIGHT],
        task=task,
        task_rate=task_rate,
        transform_left_sole_to_world=left,
        transform_right_sole_to_world=right,
        transform_stance_to_world=transform_stance_to_world,
        net_displacement=net_displacement(gait),
    )


def sample_count(duration_s: float, rate_hz: float) -> int:
    """Samples of a gait of `duration_s` at `rate_hz`: t = 0 to the last sample period within the duration."""
    return int(np.floor(duration_s * rate_hz + 1e-9)) + 1


def decimated(trajectory: Trajectory, rate_hz: float, duration_s: float) -> Trajectory | None:
    """`trajectory` at the lower `rate_hz` by taking every k-th sample, when its rate is k times
    `rate_hz` (and the count comes out as sampling anew would give it): the times k·j / rate are the
    same floats as j / rate_hz, and every sampled quantity is a function of its sample time alone.
    None when the rates do not divide."""
    factor = trajectory.rate_hz / rate_hz
    k = round(factor)
    if k < 1 or factor != k or len(trajectory.time_s[::k]) != sample_count(duration_s, rate_hz):
        return None
    pick = slice(None, None, k)
    return replace(
        trajectory,
        rate_hz=rate_hz,
        time_s=trajectory.time_s[pick].copy(),
        phase_index=trajectory.phase_index[pick].copy(),
        stance_is_left=trajectory.stance_is_left[pick].copy(),
        contact_left=trajectory.contact_left[pick].copy(),
        contact_right=trajectory.contact_right[pick].copy(),
        task=trajectory.task[pick].copy(),
        task_rate=trajectory.task_rate[pick].copy(),
        transform_left_sole_to_world=trajectory.transform_left_sole_to_world[pick].copy(),
        transform_right_sole_to_world=trajectory.transform_right_sole_to_world[pick].copy(),
        transform_stance_to_world=trajectory.transform_stance_to_world[pick].copy(),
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
