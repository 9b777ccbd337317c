"""The CoM height of a dynamic gait: eq. (2) between the phases' CoM heights, plus a bounce per step.

Walking at constant CoM height makes the stance knee bend most at mid-stance and straighten again
at speed, and that knee acceleration is what loads it: on TULip at 0.44 m/s the stance knee needs
97 % of its torque at constant height. A CoM that rises and falls once per step,

    Δz(t) = W(t) · a/2 · (1 + cos 2π(θ(t) − φ)),

with a the peak-to-peak bounce, θ the step count (θ = n at the middle of swing n, a C² cubic spline
through those times) and φ the fraction of a step by which the highest point follows the middle
of single support, brought it to 75 % (a = 15 mm, φ = 0.2) with the hip pitch at 77 %. W fades the
bounce in over the first two swings and out over the last two (quintic smoothstep), so that gaits
start and end at their phases' heights, at rest. With a = 0 the height is eq. (2)'s.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from gaitlab.phases.gait import Gait
from gaitlab.phases.trajectory import phase_start_times_s
from runtime.maths.profile import cosine_profile


def _phase_heights(gait: Gait, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CoM height [m], rate, acceleration along eq. (2) of the phases (the stance sole is on the ground)."""
    starts = phase_start_times_s(gait)
    index = np.clip(np.searchsorted(starts, time_s, side="right") - 1, 0, len(gait.phases) - 1)
    height, rate, acceleration = (np.empty(len(time_s)) for _ in range(3))
    for i, phase in enumerate(gait.phases):
        rows = index == i
        tau = np.clip((time_s[rows] - starts[i]) / phase.duration_s, 0.0, 1.0)
        delta = phase.end.vector[2] - phase.start.vector[2]
        s, ds = cosine_profile(tau)
        height[rows] = phase.start.vector[2] + delta * s
        rate[rows] = delta * ds / phase.duration_s
        acceleration[rows] = delta / phase.duration_s**2 * 2 * np.pi * np.sin(2 * np.pi * tau)
    return height, rate, acceleration


def _smoothstep(x: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic 0 → 1 on x ∈ [0, 1] and its first two derivatives with respect to x·scale."""
    x = np.clip(x, 0.0, 1.0)
    return (
        x**3 * (10 - 15 * x + 6 * x**2),
        30 * x**2 * (1 - x) ** 2 / scale,
        60 * x * (1 - x) * (1 - 2 * x) / scale**2,
    )


def _bounce(
    gait: Gait, swings: list[tuple[int, int]], bounce_m: float, phase: float, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    zero = np.zeros(len(time_s))
    if bounce_m == 0 or len(swings) < 2:
        return zero, zero, zero
    starts = phase_start_times_s(gait)
    ends = starts + [p.duration_s for p in gait.phases]
    middles = np.array([(starts[first] + ends[last]) / 2 for first, last in swings])
    step = CubicSpline(middles, np.arange(len(swings)), extrapolate=True)
    theta, theta_rate, theta_acceleration = step(time_s), step(time_s, 1), step(time_s, 2)
    angle = 2 * np.pi * (theta - phase)
    half = bounce_m / 2
    wave = half * (1 + np.cos(angle))
    wave_rate = -half * np.sin(angle) * 2 * np.pi * theta_rate
    wave_acceleration = -half * (
        np.cos(angle) * (2 * np.pi * theta_rate) ** 2 + np.sin(angle) * 2 * np.pi * theta_acceleration
    )
    rise_from, rise_to = starts[swings[0][0]], ends[swings[1][1]]
    fall_from, fall_to = starts[swings[-2][0]], ends[swings[-1][1]]
    up, up_rate, up_acceleration = _smoothstep(
        (time_s - rise_from) / (rise_to - rise_from), rise_to - rise_from
    )
    down, down_rate, down_acceleration = _smoothstep(
        (fall_to - time_s) / (fall_to - fall_from), fall_to - fall_from
    )
    window = up * down
    window_rate = up_rate * down - up * down_rate
    window_acceleration = up_acceleration * down - 2 * up_rate * down_rate + up * down_acceleration
    return (
        window * wave,
        window_rate * wave + window * wave_rate,
        window_acceleration * wave + 2 * window_rate * wave_rate + window * wave_acceleration,
    )


def com_height(
    gait: Gait, swings: list[tuple[int, int]], bounce_m: float, bounce_phase: float, time_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(z [m], ż [m/s], z̈ [m/s²]) of the CoM above the ground at `time_s`; `swings` are the (first,
    last) single-support phases of every swing (`gaitlab.dynamic.plan.swing_runs`)."""
    base = _phase_heights(gait, time_s)
    bounce = _bounce(gait, swings, bounce_m, bounce_phase, time_s)
    return base[0] + bounce[0], base[1] + bounce[1], base[2] + bounce[2]
