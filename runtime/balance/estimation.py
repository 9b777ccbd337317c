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

from controllers.compiled import Layout, compiled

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


CONTACTS = Layout()
"""The contact detector's block."""
IN_CONTACT = CONTACTS.add(2)
"""Each foot's contact (0 or 1)."""
ON_N = CONTACTS.add()
OFF_N = CONTACTS.add()


@compiled
def update_contact(block: np.ndarray, side: int, force_N: float) -> bool:
    """New contact state of foot `side` (0 left, 1 right) given its total normal force [N]:
    on above ON_N, off below OFF_N."""
    if block[IN_CONTACT + side] > 0.0:
        if force_N < block[OFF_N]:
            block[IN_CONTACT + side] = 0.0
    elif force_N > block[ON_N]:
        block[IN_CONTACT + side] = 1.0
    return block[IN_CONTACT + side] > 0.0


class ContactDetector:
    """Foot contact with hysteresis: on above `on_N`, off below `off_N` (total normal force [N])."""

    def __init__(self, on_N: float, off_N: float, block: np.ndarray | None = None):
        """`block` (CONTACTS.size,): where the state lives (the balance loop's buffer); else its own."""
        if not 0.0 <= off_N < on_N:
            raise ValueError(f"contact thresholds: expected 0 <= off_N < on_N, found {off_N}, {on_N}")
        self.block = np.zeros(CONTACTS.size) if block is None else block
        self.block[ON_N], self.block[OFF_N] = on_N, off_N
        self.in_contact = self.block[IN_CONTACT : IN_CONTACT + 2]
        self.reset()

    def reset(self) -> None:
        self.in_contact[:] = 1.0

    def update(self, side: int, force_N: float) -> bool:
        """New contact state of foot `side` (0 left, 1 right) given its total normal force [N]."""
        return bool(update_contact(self.block, side, force_N))


ATTITUDE = Layout()
"""The attitude estimator's block."""
QUAT = ATTITUDE.add(4)
"""Torso → world, wxyz."""
BIAS = ATTITUDE.add(3)
"""The negated gyro bias estimate, −b [rad/s]."""
KP = ATTITUDE.add()
KI = ATTITUDE.add()
ACCEL_GATE = ATTITUDE.add()
GRAVITY = ATTITUDE.add()


@compiled
def update_attitude(
    block: np.ndarray,
    gyro_rad_s: np.ndarray,
    accel_m_s2: np.ndarray,
    dt_s: float,
    px: float,
    py: float,
    pz: float,
) -> None:
    """One step of the filter (`AttitudeEstimator.update`); (px, py, pz) the expected acceleration
    in the world [m/s²]."""
    gx, gy, gz = gyro_rad_s[0], gyro_rad_s[1], gyro_rad_s[2]
    w, x, y, z = block[QUAT], block[QUAT + 1], block[QUAT + 2], block[QUAT + 3]
    # a_measured − Rᵀ a_expected (R: torso → world)
    ax = accel_m_s2[0] - (
        (1.0 - 2.0 * (y * y + z * z)) * px + 2.0 * (x * y + w * z) * py + 2.0 * (x * z - w * y) * pz
    )
    ay = accel_m_s2[1] - (
        2.0 * (x * y - w * z) * px + (1.0 - 2.0 * (x * x + z * z)) * py + 2.0 * (y * z + w * x) * pz
    )
    az = accel_m_s2[2] - (
        2.0 * (x * z + w * y) * px + 2.0 * (y * z - w * x) * py + (1.0 - 2.0 * (x * x + y * y)) * pz
    )
    norm = math.sqrt(ax * ax + ay * ay + az * az)
    ex = ey = ez = 0.0
    gravity = block[GRAVITY]
    if abs(norm - gravity) < block[ACCEL_GATE] * gravity:
        ax, ay, az = ax / norm, ay / norm, az / norm
        vx = 2.0 * (x * z - w * y)  # third row of R: the world's up in the torso frame
        vy = 2.0 * (y * z + w * x)
        vz = 1.0 - 2.0 * (x * x + y * y)
        ex, ey, ez = ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx
        ki = block[KI]
        block[BIAS] += ki * ex * dt_s
        block[BIAS + 1] += ki * ey * dt_s
        block[BIAS + 2] += ki * ez * dt_s
    kp = block[KP]
    ox = gx + block[BIAS] + kp * ex
    oy = gy + block[BIAS + 1] + kp * ey
    oz = gz + block[BIAS + 2] + kp * ez
    h = 0.5 * dt_s
    w, x, y, z = (
        w - h * (x * ox + y * oy + z * oz),
        x + h * (w * ox + y * oz - z * oy),
        y + h * (w * oy - x * oz + z * ox),
        z + h * (w * oz + x * oy - y * ox),
    )
    n = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
    block[QUAT], block[QUAT + 1], block[QUAT + 2], block[QUAT + 3] = w * n, x * n, y * n, z * n


@compiled
def roll_rad(block: np.ndarray) -> float:
    w, x, y, z = block[QUAT], block[QUAT + 1], block[QUAT + 2], block[QUAT + 3]
    return math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))


@compiled
def pitch_rad(block: np.ndarray) -> float:
    w, x, y, z = block[QUAT], block[QUAT + 1], block[QUAT + 2], block[QUAT + 3]
    return math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))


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

    The quaternion is torso → world, wxyz; `roll_rad`, `pitch_rad` are the ZYX Euler angles. The
    state lives in an `ATTITUDE` block (the balance loop's buffer, or its own)."""

    def __init__(
        self,
        kp_rad_s: float,
        ki_rad_s2: float,
        accel_gate: float = 0.2,
        gravity_m_s2: float = 9.81,
        block: np.ndarray | None = None,
    ):
        self.block = np.zeros(ATTITUDE.size) if block is None else block
        self.block[KP], self.block[KI] = kp_rad_s, ki_rad_s2
        self.block[ACCEL_GATE], self.block[GRAVITY] = accel_gate, gravity_m_s2
        self.block[QUAT] = 1.0

    def reset(self, quat_wxyz: np.ndarray) -> None:
        """Start from attitude `quat_wxyz` (e.g. the standing posture's) with zero bias."""
        w, x, y, z = (float(v) for v in quat_wxyz)
        n = math.sqrt(w * w + x * x + y * y + z * z)
        self.block[QUAT : QUAT + 4] = (w / n, x / n, y / n, z / n)
        self.block[BIAS : BIAS + 3] = 0.0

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
        px, py, pz = expected_accel_in_world_m_s2
        update_attitude(
            self.block, np.asarray(gyro_rad_s, float), np.asarray(accel_m_s2, float), dt_s, px, py, pz
        )

    @property
    def quat_wxyz(self) -> np.ndarray:
        return self.block[QUAT : QUAT + 4].copy()

    @property
    def roll_rad(self) -> float:
        return float(roll_rad(self.block))

    @property
    def pitch_rad(self) -> float:
        return float(pitch_rad(self.block))
