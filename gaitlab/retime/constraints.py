"""The constraints of the retiming in toppra's (u = s̈, x = ṡ²) form: joint speed and acceleration,
joint torque with friction, the ZMP in the support polygon, and the ZMP near the CoM."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from gaitlab.model.stability import SupportPolygon
from gaitlab.retime.path import PathDynamics, PhasePath
from runtime.robot.model import Robot

JOINT_ACCELERATION_LIMIT_RAD_S2 = 20.0
"""Leg joint acceleration limit [rad/s²]. The runtime feeds forward only gravity (τ_g), so every
inertial torque comes from the PD error: the swing hip pitch (0.86 kg·m² of leg plus 0.03 kg·m² of
armature) at 20 rad/s² needs ≈ 18 N·m, 58 % of its 31 N·m peak and ≈ 0.5° of error at K_P = 2000
N·m/rad. The torque constraint bounds what the motors can do; this bounds what the table asks of
the tracking. (Tables of format 2 feed the inverse dynamics forward, so the PD no longer supplies
those torques; the limit is kept: 40 rad/s² shortens walk_forward retimed at 20 mm by 1.9 % only,
`tests/bench/test_bench_retime_limits.py`, and was not measured against the balance bar.)"""


MIN_NORMAL_FORCE_FRACTION = 0.5
"""The ground must push with at least this fraction of the robot's weight (f_z ≥ 0.5 M g): the ZMP
exists only for f_z > 0, and a half-loaded foot keeps its grip and its force sensors meaningful."""


DAMPING_TANGENT_FRACTION = 0.25
"""The viscous torque d|q′|ṡ = d|q′|√x is bounded by the tangent of √x at x₀ = this × the speed-limit
bound x̄ of the gridpoint (√x ≤ x/(2√x₀) + √x₀/2, valid for all x): exact at half the top speed and
at most d·v_max/4 too high in between."""


ZMP_EXCURSION_M = 0.02  # also the default of `gaitlab retime --zmp-excursion` (gaitlab/cli/retime.py)
"""Default largest distance of the ZMP from the CoM's ground projection, per axis [m]: what the
runtime (PD + gravity feed-forward, no balance feedback) can play. A time-optimal timing moves the
ZMP bang-bang across the support polygon; in MuJoCo the measured centre of pressure follows ~0.1 s
late, overshoots onto the outer edge of the stance foot and the robot rolls over it, even at a 49 mm
ZMP margin and with full inverse-dynamics feed-forward. Measured with `gaitlab play` on the shipped
walk_forward, side_step_left and kick_left: 20 mm plays all three without a fall (1.5-1.7x faster),
30 mm only the kick. The originals reach 20-38 mm, but slowly (eq. 2 has no jumps). With the balance
stabilizer 20 mm is also the largest excursion at which walk_forward, turn_left and side_step_left,
played stabilized, keep what they hold of the balance bar (25 mm loses floor rolls of 4 degrees on
all three; `tests/bench/test_bench_retime_stabilized.py` measures it and asserts this default;
docs/balance.md, "Retiming on the stabilizer")."""


ACTIVE_UTILISATION = 0.98
"""A gridpoint counts as limited by a constraint using at least this fraction of its room."""


ZmpModelName = Literal["full", "point_mass"]


CONSTRAINT_NAMES = ("velocity", "acceleration", "torque", "zmp", "excursion")


@dataclass(frozen=True)
class Coefficients:
    """A constraint v = a u + b x + c, F v ≤ g at every gridpoint (collocation form).

    a, b, c (N + 1, m); F (k, m) and g (k,) shared by all gridpoints.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    F: np.ndarray
    g: np.ndarray

    def utilisation(self, rows: np.ndarray, u: np.ndarray, x: np.ndarray) -> np.ndarray:
        """(M,) how much of its room (u, x) uses at gridpoints `rows`, 1 on the boundary: per row
        1 − slack(u, x) / slack(0, 0) (the share of the at-rest room used), the largest row."""
        value = self.a[rows] * u[:, None] + self.b[rows] * x[:, None] + self.c[rows]
        slack = self.g - value @ self.F.T
        room = self.g - self.c[rows] @ self.F.T
        share = np.where(room > 1e-12, 1 - slack / np.maximum(room, 1e-12), 1.0)
        return np.asarray(share.max(axis=1))

    def broken_at_rest(self) -> bool:
        """Whether u = x = 0 already breaks a row somewhere (no timing can satisfy the constraint)."""
        return bool((self.c @ self.F.T - self.g).max() > 0)

    def toppra(self, name: str, interpolate: bool = True) -> Any:
        """This constraint as a toppra `LinearConstraint`: interpolation discretization (each grid
        interval constrained at both ends) or, with `interpolate=False`, collocation (at its start)."""
        from toppra.constraint import LinearConstraint, canlinear_colloc_to_interpolate

        coefficients = self

        class Precomputed(LinearConstraint):
            def __init__(self) -> None:
                super().__init__()
                self.identical = True
                self.dof = -1
                self._format_string = f"    {name}: {coefficients.F.shape[0]} rows\n"

            def compute_constraint_params(
                self, path: Any, gridpoints: np.ndarray, *args: Any, **kwargs: Any
            ) -> Any:
                k = coefficients
                if not interpolate:
                    return k.a, k.b, k.c, k.F, k.g, None, None
                return canlinear_colloc_to_interpolate(
                    k.a, k.b, k.c, k.F, k.g, None, None, np.asarray(gridpoints), identical=True
                )

        return Precomputed()


def torque_coefficients(
    path: PhasePath, along: PathDynamics, robot: Robot, limit_scale: float, velocity_limit_leg: np.ndarray
) -> Coefficients:
    """The joint-torque constraint of a phase (see the module docstring).

    Rows: τ + (viscous bound) ≤ τ_lim and −τ + (viscous bound) ≤ τ_lim for every joint, with
    τ_lim = limit_scale·τ_max − f_c [N·m]; `velocity_limit_leg` (12,) [rad/s] sets the tangent point
    x₀ of the viscous bound d|q′|√x ≤ d|q′|(x/(2√x₀) + √x₀/2).
    """
    c, a, b = along.torque
    dq_leg, _ = path.derivatives
    fastest = (np.abs(dq_leg) / velocity_limit_leg).max(axis=1)
    moving = fastest > 1e-12
    x0 = DAMPING_TANGENT_FRACTION / np.where(moving, fastest, 1.0) ** 2
    dq = np.zeros_like(c)
    dq[:, [robot.joint_index(name) for name in robot.leg_joint_names]] = dq_leg
    viscous = robot.damping_Nms_per_rad * np.abs(dq)
    e = np.where(moving[:, None], viscous / (2 * np.sqrt(x0))[:, None], 0.0)
    h = np.where(moving[:, None], viscous * (np.sqrt(x0) / 2)[:, None], 0.0)
    limit = limit_scale * robot.limits.torque_Nm - robot.friction_Nm
    eye, zero = np.eye(robot.nq), np.zeros((robot.nq, robot.nq))
    return Coefficients(
        a=np.hstack([a, a]),
        b=np.hstack([b + e, b - e]),
        c=np.hstack([c + h, c - h]),
        F=np.block([[eye, zero], [zero, -eye]]),
        g=np.concatenate([limit, limit]),
    )


def zmp_coefficients(
    along: PathDynamics, polygon: SupportPolygon, margin_m: float, model: ZmpModelName
) -> Coefficients:
    """The ZMP-in-polygon constraint of a phase on w = (f_z, n_x, n_y)/(M g): per edge k
    −(b_k − m) f_z + a_k,y n_x − a_k,x n_y ≤ 0, and f_z ≥ `MIN_NORMAL_FORCE_FRACTION`."""
    c, a, b = along.wrench if model == "full" else along.wrench_point_mass
    edges = polygon.edge_count
    normals, offsets = polygon.normals[:edges], polygon.offsets_m[:edges]
    F = np.vstack(
        [np.column_stack([-(offsets - margin_m), normals[:, 1], -normals[:, 0]]), [[-1.0, 0.0, 0.0]]]
    )
    g = np.r_[np.zeros(edges), -MIN_NORMAL_FORCE_FRACTION]
    return Coefficients(a, b, c, F, g)


def zmp_margin_at_rest_m(along: PathDynamics, polygon: SupportPolygon) -> float:
    """The largest ZMP margin a phase can keep at all [m]: at rest the ZMP is the CoM's ground
    projection, so its margin in the support polygon, the smallest over the gridpoints. A ZMP
    margin above it is broken even at rest (`Coefficients.broken_at_rest`)."""
    f_z, n_x, n_y = along.wrench[0].T
    zmp = np.column_stack([-n_y, n_x]) / f_z[:, None]
    edges = polygon.edge_count
    return float((polygon.offsets_m[:edges] - zmp @ polygon.normals[:edges].T).min())


def excursion_coefficients(along: PathDynamics, excursion_m: float, model: ZmpModelName) -> Coefficients:
    """|p − c_xy| ≤ E per axis: the ZMP within `excursion_m` of the CoM's ground projection, on
    w = (f_z, n_x − c_y f_z, n_y + c_x f_z)/(M g) (the moment about that projection); rows
    ∓(n_y + c_x f_z) ≤ E f_z and ±(n_x − c_y f_z) ≤ E f_z."""
    c, a, b = along.wrench if model == "full" else along.wrench_point_mass
    com = along.position_com_in_stance_m

    def about_com(w: np.ndarray) -> np.ndarray:
        return np.column_stack([w[:, 0], w[:, 1] - com[:, 1] * w[:, 0], w[:, 2] + com[:, 0] * w[:, 0]])

    E = excursion_m
    F = np.array([[-E, 0.0, -1.0], [-E, 0.0, 1.0], [-E, 1.0, 0.0], [-E, -1.0, 0.0]])
    return Coefficients(about_com(a), about_com(b), about_com(c), F, np.zeros(4))


class KinematicLimits:
    """toppra's joint speed and acceleration constraints of the leg joints, built once per limit
    factor (their constructors format every limit into a string, ~1.5 ms)."""

    def __init__(self, robot: Robot, leg_joint_names: Sequence[str]) -> None:
        index = [robot.joint_index(name) for name in leg_joint_names]
        self.velocity_rad_s = np.asarray(robot.limits.velocity_rad_s[index], dtype=float)
        self.acceleration_rad_s2 = np.full(len(index), JOINT_ACCELERATION_LIMIT_RAD_S2)
        self._made: dict[float, tuple[Any, Any]] = {}

    def constraints(self, scale: float) -> tuple[Any, Any]:
        """(JointVelocityConstraint, JointAccelerationConstraint) with limits × `scale`."""
        if scale not in self._made:
            import toppra.constraint as tc

            self._made[scale] = (
                tc.JointVelocityConstraint(scale * self.velocity_rad_s),
                tc.JointAccelerationConstraint(
                    scale * self.acceleration_rad_s2,
                    discretization_scheme=tc.DiscretizationType.Interpolation,
                ),
            )
        return self._made[scale]
