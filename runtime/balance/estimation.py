"""Sensor-based state on board: per-foot centre of pressure and normal force from the four corner
force sensors, the measured ZMP of both feet, contact detection, and the torso attitude from the
IMU's gyroscope and accelerometer (a Mahony complementary filter).

Everything here runs every control period, so it is written in scalar float arithmetic on
preallocated state (no numpy temporaries). Frames: a sole frame has x forward, y left, z up at the
centre of the contact rectangle; the IMU frame is the torso's; the world's z is up (against gravity).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MIN_FOOT_FORCE_N = 5.0
"""Below this total normal force of both feet the measured ZMP is undefined (None) [N]."""


@dataclass(frozen=True)
class FootPressure:
    """Total normal force [N] and centre of pressure (x, y) in the sole frame [m] of one foot."""

    force_N: float
    cop_x_m: float
    cop_y_m: float


def foot_pressure(forces_N: np.ndarray, corners_in_sole_m: np.ndarray) -> FootPressure:
    """CoP of four corner sensors: p = Σ f_k c_k / Σ f_k (the sole centre when Σ f_k = 0).

    `forces_N` (4,) normal forces at the corners, `corners_in_sole_m` (4, 2) their positions."""
    f0, f1, f2, f3 = (float(f) for f in forces_N)
    total = f0 + f1 + f2 + f3
    if total <= 0.0:
        return FootPressure(total, 0.0, 0.0)
    c = corners_in_sole_m
    x = (f0 * c[0, 0] + f1 * c[1, 0] + f2 * c[2, 0] + f3 * c[3, 0]) / total
    y = (f0 * c[0, 1] + f1 * c[1, 1] + f2 * c[2, 1] + f3 * c[3, 1]) / total
    return FootPressure(total, float(x), float(y))


def zmp_of_feet(
    pressures: tuple[FootPressure, FootPressure], transforms_sole_to_world: tuple[np.ndarray, np.ndarray]
) -> np.ndarray | None:
    """Measured ZMP (x, y) in the world [m]: each foot's CoP placed by its (4, 4) sole pose, the two
    weighted by their normal forces (on a flat floor the ZMP is the CoP of all contact forces).
    None when both feet together carry less than `MIN_FOOT_FORCE_N`."""
    total = 0.0
    x = y = 0.0
    for pressure, transform in zip(pressures, transforms_sole_to_world, strict=True):
        if pressure.force_N <= 0.0:
            continue
        point = transform[:3, :3] @ np.array([pressure.cop_x_m, pressure.cop_y_m, 0.0]) + transform[:3, 3]
        x += pressure.force_N * point[0]
        y += pressure.force_N * point[1]
        total += pressure.force_N
    if total < MIN_FOOT_FORCE_N:
        return None
    return np.array([x / total, y / total])


class ContactDetector:
    """Foot contact with hysteresis: on above `on_N`, off below `off_N` (total normal force [N])."""

    def __init__(self, on_N: float, off_N: float):
        if not 0.0 <= off_N < on_N:
            raise ValueError(f"contact thresholds: expected 0 <= off_N < on_N, found {off_N}, {on_N}")
        self.on_N = on_N
        self.off_N = off_N
        self.in_contact = [True, True]

    def reset(self) -> None:
        self.in_contact[0] = self.in_contact[1] = True

    def update(self, side: int, force_N: float) -> bool:
        """New contact state of foot `side` (0 left, 1 right) given its total normal force [N]."""
        if self.in_contact[side]:
            if force_N < self.off_N:
                self.in_contact[side] = False
        elif force_N > self.on_N:
            self.in_contact[side] = True
        return self.in_contact[side]


class AttitudeEstimator:
    """Torso attitude from the gyroscope, corrected toward gravity by the accelerometer (Mahony,
    Hamel & Pflimlin 2008, "Nonlinear complementary filters on the special orthogonal group").

        q̇ = ½ q ⊗ (ω − b + k_p e),   ḃ = −k_i e,   e = â × v̂,   v̂ = R(q)ᵀ e_z

    with â the normalised specific force (which points up, against gravity, when the torso does not
    accelerate). The correction is skipped while |a| is off g by more than `accel_gate` (a fraction),
    when the accelerometer sees more than gravity. Noise assumptions: white gyro noise and a slowly
    varying gyro bias (estimated by the integral term), white accelerometer noise, horizontal body
    accelerations small against g on average (a statically stable gait). Yaw is gyro integration
    only (the accelerometer cannot see it); the stabilizer uses roll and pitch.

    The quaternion is torso → world, wxyz; `roll_rad`, `pitch_rad` are the ZYX Euler angles."""

    def __init__(
        self, kp_rad_s: float, ki_rad_s2: float, accel_gate: float = 0.2, gravity_m_s2: float = 9.81
    ):
        self.kp = kp_rad_s
        self.ki = ki_rad_s2
        self.accel_gate = accel_gate
        self.gravity = gravity_m_s2
        self.w, self.x, self.y, self.z = 1.0, 0.0, 0.0, 0.0
        self.bx = self.by = self.bz = 0.0

    def reset(self, quat_wxyz: np.ndarray) -> None:
        """Start from attitude `quat_wxyz` (e.g. the standing posture's) with zero bias."""
        w, x, y, z = (float(v) for v in quat_wxyz)
        n = math.sqrt(w * w + x * x + y * y + z * z)
        self.w, self.x, self.y, self.z = w / n, x / n, y / n, z / n
        self.bx = self.by = self.bz = 0.0

    def update(
        self,
        gyro_rad_s: np.ndarray,
        accel_m_s2: np.ndarray,
        dt_s: float,
        expected_accel_in_world_m_s2: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> None:
        """One step with gyro [rad/s] and specific force [m/s²], both in the torso (IMU) frame.

        `expected_accel_in_world_m_s2` is the body's planned linear acceleration (the table's CoM
        acceleration): it is taken out of the accelerometer before the gravity correction, so that
        the sway of a walk is not read as tilt."""
        gx, gy, gz = float(gyro_rad_s[0]), float(gyro_rad_s[1]), float(gyro_rad_s[2])
        w, x, y, z = self.w, self.x, self.y, self.z
        px, py, pz = expected_accel_in_world_m_s2
        # a_measured − Rᵀ a_expected (R: torso → world)
        ax = float(accel_m_s2[0]) - (
            (1.0 - 2.0 * (y * y + z * z)) * px + 2.0 * (x * y + w * z) * py + 2.0 * (x * z - w * y) * pz
        )
        ay = float(accel_m_s2[1]) - (
            2.0 * (x * y - w * z) * px + (1.0 - 2.0 * (x * x + z * z)) * py + 2.0 * (y * z + w * x) * pz
        )
        az = float(accel_m_s2[2]) - (
            2.0 * (x * z + w * y) * px + 2.0 * (y * z - w * x) * py + (1.0 - 2.0 * (x * x + y * y)) * pz
        )
        norm = math.sqrt(ax * ax + ay * ay + az * az)
        ex = ey = ez = 0.0
        if abs(norm - self.gravity) < self.accel_gate * self.gravity:
            ax, ay, az = ax / norm, ay / norm, az / norm
            vx = 2.0 * (x * z - w * y)  # third row of R: the world's up in the torso frame
            vy = 2.0 * (y * z + w * x)
            vz = 1.0 - 2.0 * (x * x + y * y)
            ex, ey, ez = ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx
            self.bx += self.ki * ex * dt_s  # the negated bias estimate, −b
            self.by += self.ki * ey * dt_s
            self.bz += self.ki * ez * dt_s
        ox = gx + self.bx + self.kp * ex
        oy = gy + self.by + self.kp * ey
        oz = gz + self.bz + self.kp * ez
        h = 0.5 * dt_s
        w, x, y, z = (
            w - h * (x * ox + y * oy + z * oz),
            x + h * (w * ox + y * oz - z * oy),
            y + h * (w * oy - x * oz + z * ox),
            z + h * (w * oz + x * oy - y * ox),
        )
        n = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
        self.w, self.x, self.y, self.z = w * n, x * n, y * n, z * n

    @property
    def quat_wxyz(self) -> np.ndarray:
        return np.array([self.w, self.x, self.y, self.z])

    @property
    def roll_rad(self) -> float:
        w, x, y, z = self.w, self.x, self.y, self.z
        return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))

    @property
    def pitch_rad(self) -> float:
        w, x, y, z = self.w, self.x, self.y, self.z
        return math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
