"""Default PD gains per joint from the inertia it moves, the gravity it holds and the control period.

The law the robot runs at period T (1 ms) reads the joint one sample late (MuJoCo's sensors, and a
real bus, deliver the state of the previous step) and holds the torque over the step:

    τ_k = kp (q_ref − q_{k−1}) + kd (q̇_ref − q̇_{k−1}),   I q̈ = τ  (semi-implicit Euler, step T)

With a = kp T²/I and b = kd T/I its characteristic polynomial is z³ − 2z² + (1 + a + b) z − b, and
Jury's test gives the exact stable region (docs/robots.md):

    0 < b < 1   and   0 < a < b (1 − b).

Rule, per joint (I = M_ii at the standing posture + armature: the inertia of the links it moves,
the smallest it sees; K_g = the gravity stiffness it carries, ∂²V/∂q_i² of the robot standing on
that leg's sole for leg joints, of the robot on its fixed torso for the others):

    ω  = max(ω_bw, sqrt(s K_g / I))          bandwidth, raised until kp ≥ s K_g (s = 11)
    kp = I ω²,   kd = 2 ζ I ω                 ζ = 1: critically damped
    stable with margin g: a < b (1 − g b)    the loop stays stable if I were g (= 2) times smaller

which for ζ = 1 holds while ω T < 2ζ / (1 + 4 g ζ²) (= 2/9 for g = 2). The stiffness factor
s = 1 + e/ε: the stance ankle must hold the CoM within ε = 2 mm while the unmodelled torque m g e
of a ZMP excursion e = 20 mm (what the retimed gaits allow) acts against kp − K_g, were only static
gravity fed forward (version-1 tables; version 2 feeds the plan's inverse dynamics forward, which
leaves less unmodelled): δ = m g e/(kp − K_g), CoM error h δ = e/(s − 1) with K_g = m g h. A joint
whose ω must exceed that to carry its gravity load is capped there and reported (`GainDesign.capped`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import pinocchio as pin

ZMP_EXCURSION_M = 0.020
"""e: the unmodelled ZMP excursion the rule is designed against [m]; a gait's plan keeps this margin
(the `zmp_margin` check), so that the excursion stays inside the feet."""
COM_ERROR_M = 0.002
"""ε: the CoM error allowed under that excursion [m]."""
STIFFNESS_OVER_GRAVITY = 1 + ZMP_EXCURSION_M / COM_ERROR_M
"""s = 1 + e/ε (module docstring): kp at least 11 times the gravity stiffness a joint carries."""

FD_STEP_RAD = 1e-4
"""Step of the central second difference for the gravity stiffness [rad]."""


def stable(a: float, b: float) -> bool:
    """Whether the delayed discrete PD loop with a = kp T²/I, b = kd T/I is asymptotically stable."""
    return 0.0 < b < 1.0 and 0.0 < a < b * (1.0 - b)


def spectral_radius(a: float, b: float) -> float:
    """Largest root modulus of z³ − 2z² + (1 + a + b) z − b (the closed loop's poles)."""
    return float(np.max(np.abs(np.roots([1.0, -2.0, 1.0 + a + b, -b]))))


def largest_stable_bandwidth_rad_s(period_s: float, damping_ratio: float, inertia_margin: float) -> float:
    """Largest ω for which kp = Iω², kd = 2ζIω stays stable with `inertia_margin` [rad/s]."""
    zeta = damping_ratio
    return 2.0 * zeta / ((1.0 + 4.0 * inertia_margin * zeta * zeta) * period_s)


@dataclass(frozen=True)
class GainDesign:
    """Gains of one joint and why. kp [N·m/rad], kd [N·m·s/rad], I [kg·m²], K_g [N·m/rad], ω [rad/s]."""

    kp_Nm_per_rad: float
    kd_Nms_per_rad: float
    inertia_kgm2: float
    gravity_stiffness_Nm_per_rad: float
    bandwidth_rad_s: float
    capped: bool  # the stiffness the gravity load asks for was not reachable stably

    def a_b(self, period_s: float) -> tuple[float, float]:
        return (
            self.kp_Nm_per_rad * period_s**2 / self.inertia_kgm2,
            self.kd_Nms_per_rad * period_s / self.inertia_kgm2,
        )


def design_gains(
    inertia_kgm2: Sequence[float] | np.ndarray,
    gravity_stiffness_Nm_per_rad: Sequence[float] | np.ndarray,
    period_s: float,
    bandwidth_rad_s: float,
    damping_ratio: float = 1.0,
    stiffness_over_gravity: float = STIFFNESS_OVER_GRAVITY,
    inertia_margin: float = 2.0,
) -> list[GainDesign]:
    """The rule of the module docstring, joint by joint."""
    ceiling = largest_stable_bandwidth_rad_s(period_s, damping_ratio, inertia_margin)
    out = []
    for inertia, stiffness in zip(inertia_kgm2, gravity_stiffness_Nm_per_rad, strict=True):
        if inertia <= 0:
            raise ValueError(f"a joint moves no inertia ({inertia} kg·m²): give it an armature")
        needed = math.sqrt(stiffness_over_gravity * max(stiffness, 0.0) / inertia)
        omega = max(bandwidth_rad_s, needed)
        capped = omega > ceiling
        omega = min(omega, ceiling)
        out.append(
            GainDesign(
                inertia * omega**2, 2 * damping_ratio * inertia * omega, inertia, stiffness, omega, capped
            )
        )
    return out


def joint_inertia_kgm2(model: pin.Model, q_pin: np.ndarray, velocity_index: Sequence[int]) -> np.ndarray:
    """Diagonal of pinocchio's joint-space mass matrix at `q_pin` for the given velocity indices [kg·m²]."""
    import pinocchio as pin

    data = model.createData()
    mass_matrix = pin.crba(model, data, q_pin)
    return np.array([mass_matrix[i, i] for i in velocity_index])


def _second_difference(potential: Callable[[np.ndarray], float], q: np.ndarray, index: int) -> float:
    step = np.zeros_like(q)
    step[index] = FD_STEP_RAD
    return float((potential(q + step) - 2 * potential(q) + potential(q - step)) / FD_STEP_RAD**2)


def gravity_stiffness_Nm_per_rad(
    model: pin.Model, q_pin: np.ndarray, q_index: int, stance_frame: str | None
) -> float:
    """−∂²V/∂q² of the gravity potential V at `q_pin` for the configuration entry `q_index` [N·m/rad].

    With `stance_frame`, the robot stands on that (level) frame: V = m g · height of the CoM above it.
    Without, the root link is fixed upright: V = m g · CoM height in the root frame. Positive: gravity
    pulls the joint away from the posture (an inverted pendulum), the PD must be stiffer than this.
    """
    import pinocchio as pin

    data = model.createData()
    g = float(np.linalg.norm(model.gravity.linear))
    mass = float(sum(inertia.mass for inertia in model.inertias))
    frame = None if stance_frame is None else model.getFrameId(stance_frame)

    def potential(q: np.ndarray) -> float:
        pin.framesForwardKinematics(model, data, q)
        com = _com_with_root(model, data, q)
        if frame is None:
            return mass * g * float(com[2])
        sole = data.oMf[frame]
        return mass * g * float((sole.rotation.T @ (com - sole.translation))[2])

    return -_second_difference(potential, q_pin, q_index)


def _com_with_root(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Whole-body CoM in the root frame, the root link's own mass included (fixed-base model) [m]."""
    total, moment = 0.0, np.zeros(3)
    for i, inertia in enumerate(model.inertias):
        total += inertia.mass
        moment += inertia.mass * data.oMi[i].act(inertia.lever)
    return moment / total
