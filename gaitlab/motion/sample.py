"""Sample a keyframe motion at the control rate: every joint, and the torso's roll and pitch, follow the
eq. (2) cosine profile from one keyframe to the next (velocity and position continuous, velocity zero
at every keyframe)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitlab.motion.load import Motion
from runtime.maths.profile import cosine_profile, cosine_profile_acceleration


@dataclass(frozen=True)
class MotionSamples:
    """A motion at `rate_hz`. Angles [rad], rates [rad/s], accelerations [rad/s²], times [s]."""

    rate_hz: float
    time_s: np.ndarray
    segment_index: np.ndarray
    """(n,) index of the keyframe being moved to (0 only at the first sample)."""
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    qdd_rad_s2: np.ndarray
    rpy_torso_in_world_rad: np.ndarray
    """(n, 3) the torso's planned orientation (the gravity direction of the inverse dynamics)."""


def sample_motion(motion: Motion, rate_hz: float) -> MotionSamples:
    """The motion every 1/`rate_hz` s from its start to its last keyframe (both included)."""
    frames = motion.keyframes
    n = round(motion.duration_s * rate_hz) + 1
    time_s = np.arange(n) / rate_hz
    ends = np.array([frame.time_s for frame in frames])
    segment = np.clip(np.searchsorted(ends, time_s - 1e-12), 1, len(frames) - 1)
    segment[0] = 0
    start, end = np.maximum(segment - 1, 0), segment
    duration = ends[end] - ends[start]
    tau = np.where(duration > 0, (time_s - ends[start]) / np.where(duration > 0, duration, 1.0), 1.0)
    tau = np.clip(tau, 0.0, 1.0)
    shape, rate = cosine_profile(tau)
    acceleration = cosine_profile_acceleration(tau)
    q0 = np.array([frames[k].q_rad for k in start])
    delta = np.array([frames[k].q_rad for k in end]) - q0
    r0 = np.array([frames[k].rpy_torso_in_world_rad for k in start])
    r_delta = np.array([frames[k].rpy_torso_in_world_rad for k in end]) - r0
    safe = np.where(duration > 0, duration, 1.0)[:, None]
    return MotionSamples(
        rate_hz=rate_hz,
        time_s=time_s,
        segment_index=segment,
        q_rad=q0 + shape[:, None] * delta,
        qd_rad_s=np.where(duration[:, None] > 0, rate[:, None] * delta / safe, 0.0),
        qdd_rad_s2=np.where(duration[:, None] > 0, acceleration[:, None] * delta / safe**2, 0.0),
        rpy_torso_in_world_rad=r0 + shape[:, None] * r_delta,
    )
