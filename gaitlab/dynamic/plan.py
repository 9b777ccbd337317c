"""From a gait's footsteps to the CoM plan and the task trajectory of a dynamic gait.

The phases of a dynamic gait say where and when the feet are (as for a static gait); this module
turns them into the ZMP problem of `gaitlab.dynamic.lipm` and its solution back into a `Trajectory`:

- time grid: each phase cut into equal intervals of at most `max_interval_s`, so that every phase
  boundary is a knot;
- support polygon at each knot: the phase's (`gaitlab.stability.phase_polygons`) in the world; a
  knot on a boundary between single and double support takes the single-support foot's, since the
  ZMP is continuous;
- ZMP reference: the stance sole's centre in single support (or a heel-to-toe line, `zmp_shift_m`),
  a straight line from one sole to the next in double support, free (weight 0) in the initial and
  final phases, where the CoM sets off from standing and comes back to rest;
- CoM height: `gaitlab.dynamic.height`;
- the trajectory: the eq. (2) trajectory of the phases (torso, stance frames, contacts) with the
  CoM at its planned height, its horizontal path replaced by the plan and every swing (a run of single-support
  phases on one foot) replaced by one polynomial per coordinate through the phases' end postures,
  with zero velocity and acceleration at lift-off and touchdown.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np

from gaitlab.dynamic.height import com_height
from gaitlab.dynamic.lipm import ComPlan, ComProblem, KktSystem, plan_com
from gaitlab.model.stability import SupportPolygon, phase_polygons
from gaitlab.phases.gait import Gait
from gaitlab.phases.posture import SWING_POSE
from gaitlab.phases.schema import PhaseKind
from gaitlab.phases.trajectory import (
    DEFAULT_RATE_HZ,
    Trajectory,
    decimated,
    phase_start_times_s,
    phase_task,
    stance_poses_in_world,
    with_task,
)
from runtime.robot.model import Robot


@dataclass(frozen=True)
class PlanSettings:
    """How the CoM is planned. Lengths [m], times [s]."""

    zmp_margin_m: float
    """The ZMP keeps this far inside every support polygon."""
    zmp_shift_m: float = 0.0
    """In single support the ZMP reference moves from this far behind the sole centre to this far
    ahead of it (heel to toe, along the direction of travel projected on the sole's x axis)."""
    com_bounce_m: float = 0.0
    """Peak-to-peak rise and fall of the CoM once per step (`gaitlab.dynamic.height`)."""
    com_bounce_phase: float = 0.0
    """Fraction of a step by which the CoM's highest point follows the middle of single support."""
    max_interval_s: float = 0.01
    """Longest interval of the planning grid."""
    jerk_weight: float = 1e-10
    """ρ of `gaitlab.dynamic.lipm` where the ZMP follows its reference."""
    free_jerk_weight: float = 1e-7
    """ρ in the initial and final phases, where the ZMP is free: the smoothest path wins there."""
    gravity_m_s2: float = 9.81


@dataclass(frozen=True)
class Grid:
    """The planning grid: knot times and the phase whose polygon and reference apply at each knot."""

    time_s: np.ndarray
    phase_index: np.ndarray
    """(N + 1,) phase of each knot (at a boundary: the single-support neighbour, else the later)."""
    interval_phase: np.ndarray
    """(N,) phase of each interval."""


def planning_grid(gait: Gait, max_interval_s: float) -> Grid:
    """Knots at every phase boundary and at most `max_interval_s` apart inside phases."""
    starts = phase_start_times_s(gait)
    times, owners = [np.zeros(1)], [np.zeros(1, dtype=int)]
    for i, phase in enumerate(gait.phases):
        count = max(1, int(np.ceil(phase.duration_s / max_interval_s - 1e-9)))
        times.append(starts[i] + phase.duration_s * np.arange(1, count + 1) / count)
        owners.append(np.full(count, i))
    interval_phase = np.concatenate(owners[1:])
    knot_phase = np.r_[0, interval_phase]
    single = np.array([not p.kind.both_feet_down for p in gait.phases])
    boundary = np.flatnonzero(np.diff(knot_phase) != 0)  # knot boundary: last knot of phase i
    for k in boundary:
        before, after = knot_phase[k], knot_phase[k + 1]
        knot_phase[k] = before if single[before] and not single[after] else after
    return Grid(np.concatenate(times), knot_phase, interval_phase)


def world_polygons(gait: Gait, robot: Robot, poses: list[np.ndarray]) -> list[SupportPolygon]:
    """Each phase's support polygon in the gait's world frame (`poses`: the stance soles in the world)."""
    polygons = []
    for polygon, pose in zip(phase_polygons(gait, robot), poses, strict=True):
        rotation, origin = pose[:2, :2], pose[:2, 3]
        normals = polygon.normals @ rotation.T
        polygons.append(
            SupportPolygon(
                polygon.vertices_xy_m @ rotation.T + origin,
                normals,
                polygon.offsets_m + normals @ origin,
                polygon.edge_count,
            )
        )
    return polygons


def _com_in_world(gait: Gait, poses: list[np.ndarray], at_end: bool) -> np.ndarray:
    """World CoM (3,) at the gait's start or end [m]."""
    phase = gait.phases[-1] if at_end else gait.phases[0]
    pose = poses[-1 if at_end else 0]
    com = (phase.end if at_end else phase.start).position_com_in_stance_m
    return pose[:3, :3] @ com + pose[:3, 3]


def _reference(
    gait: Gait,
    poses: list[np.ndarray],
    grid: Grid,
    start_xy: np.ndarray,
    end_xy: np.ndarray,
    shift_m: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(ZMP reference (N + 1, 2) [m], tracking weight (N + 1,)) at the knots: over each swing a line
    from heel to toe of the stance sole (`shift_m` each side of its centre, along the travel of that
    foot from its previous to its next stance projected on the sole's x axis), in double support a
    line from the last toe point to the next heel point; free in the initial and final phases."""
    starts = phase_start_times_s(gait)
    ends = starts + [p.duration_s for p in gait.phases]
    runs = swing_runs(gait)
    heel_toe = []
    for n, (first, _) in enumerate(runs):
        centre, forward = poses[first][:2, 3], poses[first][:2, 0]
        shift = np.zeros(2)
        if 0 < n < len(runs) - 1:
            travel = poses[runs[n + 1][0]][:2, 3] - poses[runs[n - 1][0]][:2, 3]
            if np.linalg.norm(travel) > 1e-6:
                shift = shift_m * float(forward @ travel) / float(np.linalg.norm(travel)) * forward
        heel_toe.append((centre - shift, centre + shift))
    reference = np.empty((len(grid.time_s), 2))
    weight = np.ones(len(grid.time_s))
    for n, (first, last) in enumerate(runs):
        rows = (grid.phase_index >= first) & (grid.phase_index <= last)
        tau = ((grid.time_s[rows] - starts[first]) / (ends[last] - starts[first]))[:, None]
        heel, toe = heel_toe[n]
        reference[rows] = heel + np.clip(tau, 0.0, 1.0) * (toe - heel)
    for i, phase in enumerate(gait.phases):
        if not phase.kind.both_feet_down:
            continue
        rows = grid.phase_index == i
        before = [n for n, (_, last) in enumerate(runs) if last < i]
        after = [n for n, (first, _) in enumerate(runs) if first > i]
        start = heel_toe[before[-1]][1] if before else start_xy
        stop = heel_toe[after[0]][0] if after else end_xy
        tau = np.clip((grid.time_s[rows] - starts[i]) / phase.duration_s, 0.0, 1.0)[:, None]
        reference[rows] = start + tau * (stop - start)
        if phase.kind in (PhaseKind.INITIAL, PhaseKind.FINAL):
            weight[rows] = 0.0
    return reference, weight


def com_problem(gait: Gait, robot: Robot, settings: PlanSettings) -> tuple[ComProblem, Grid]:
    """The ZMP problem of a gait on its planning grid."""
    grid = planning_grid(gait, settings.max_interval_s)
    poses = stance_poses_in_world(gait.phases)
    start, end = _com_in_world(gait, poses, False), _com_in_world(gait, poses, True)
    reference, weight = _reference(gait, poses, grid, start[:2], end[:2], settings.zmp_shift_m)
    polygons = world_polygons(gait, robot, poses)
    normals = np.stack([p.normals for p in polygons])[grid.phase_index]
    offsets = np.stack([p.offsets_m for p in polygons])[grid.phase_index] - settings.zmp_margin_m
    height, _, height_acceleration = com_height(
        gait, swing_runs(gait), settings.com_bounce_m, settings.com_bounce_phase, grid.time_s
    )
    free = np.array([p.kind in (PhaseKind.INITIAL, PhaseKind.FINAL) for p in gait.phases])
    jerk_weight = np.where(free[grid.interval_phase], settings.free_jerk_weight, settings.jerk_weight)
    problem = ComProblem(
        time_s=grid.time_s,
        height_m=height,
        height_acceleration_m_s2=height_acceleration,
        reference_xy_m=reference,
        weight=weight,
        normals=normals,
        offsets_m=offsets,
        edge_count=np.array([p.edge_count for p in polygons])[grid.phase_index],
        start=np.array([[start[0], 0.0, 0.0], [start[1], 0.0, 0.0]]),
        end=np.array([[end[0], 0.0, 0.0], [end[1], 0.0, 0.0]]),
        jerk_weight=jerk_weight,
        gravity_m_s2=settings.gravity_m_s2,
    )
    return problem, grid


def corrected(problem: ComProblem, correction_xy_m: np.ndarray) -> ComProblem:
    """`problem` for a model whose ZMP is off by `correction_xy_m` (N + 1, 2) at the knots (full
    dynamics − model): the model ZMP aims at reference − correction, and every polygon edge holds
    for model ZMP + correction."""
    return replace(
        problem,
        reference_xy_m=problem.reference_xy_m - correction_xy_m,
        offsets_m=problem.offsets_m - np.einsum("kej,kj->ke", problem.normals, correction_xy_m),
    )


def swing_polynomial(via_s: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Coefficients (degree + 1, m), lowest first, of the polynomial p(s) on s ∈ [0, 1] with
    p(0) = points[0], p(1) = points[-1], zero first and second derivatives at both ends, and
    p(via_s[i]) = points[1 + i] (degree 5 + number of vias)."""
    m = points.shape[1]
    zeros = np.zeros((2, m))
    rhs = np.vstack([points[:1], zeros, points[-1:], zeros, points[1:-1]])
    return np.linalg.solve(_swing_conditions(np.asarray(via_s, dtype=float).tobytes()), rhs)


@functools.lru_cache(maxsize=64)
def _swing_conditions(via_s: bytes) -> np.ndarray:
    """The conditions' matrix of `swing_polynomial` for the via times `via_s` (float64 bytes): the
    same for every step of a regular walk, so built once (read-only)."""
    vias = np.frombuffer(via_s)
    degree = 5 + len(vias)
    powers = np.arange(degree + 1)

    def row(s: float, derivative: int) -> np.ndarray:
        factor = np.ones(degree + 1)
        exponent = powers.astype(float)
        for _ in range(derivative):
            factor = factor * exponent
            exponent = exponent - 1
        return np.where(exponent >= 0, factor * s ** np.maximum(exponent, 0), 0.0)

    rows = [row(0.0, 0), row(0.0, 1), row(0.0, 2), row(1.0, 0), row(1.0, 1), row(1.0, 2)]
    rows += [row(float(s), 0) for s in vias]
    matrix = np.array(rows)
    matrix.flags.writeable = False
    return matrix


def _evaluate(coefficients: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p(s) and dp/ds of polynomial coefficients (degree + 1, m) at s (n,)."""
    powers = np.arange(len(coefficients))
    value = (s[:, None] ** powers) @ coefficients
    slope = (powers[1:] * s[:, None] ** (powers[1:] - 1)) @ coefficients[1:]
    return value, slope


def swing_runs(gait: Gait) -> list[tuple[int, int]]:
    """(first, last) phase indices of every swing: a run of single-support phases on one stance foot."""
    runs: list[tuple[int, int]] = []
    for i, phase in enumerate(gait.phases):
        if phase.kind.both_feet_down:
            continue
        if runs and runs[-1][1] == i - 1 and gait.phases[i - 1].stance is phase.stance:
            runs[-1] = (runs[-1][0], i)
        else:
            runs.append((i, i))
    return runs


def swing_coefficients(gait: Gait) -> list[np.ndarray]:
    """The `swing_polynomial` of every swing run (`swing_runs`), in the swing's normalised time."""
    starts = phase_start_times_s(gait)
    ends = starts + [p.duration_s for p in gait.phases]
    out = []
    for first, last in swing_runs(gait):
        t0, t1 = starts[first], ends[last]
        points = np.vstack(
            [gait.phases[first].start.vector[SWING_POSE]]
            + [gait.phases[i].end.vector[SWING_POSE] for i in range(first, last + 1)]
        )
        out.append(swing_polynomial((ends[first:last] - t0) / (t1 - t0), points))
    return out


def swing_trajectory(
    gait: Gait, rate_hz: float, settings: PlanSettings, coefficients: list[np.ndarray] | None = None
) -> Trajectory:
    """The gait's eq. (2) trajectory with every swing on its polynomial (`coefficients`, default
    `swing_coefficients(gait)`) and the CoM at its planned height (module docstring); the CoM's
    horizontal path is eq. (2)'s until `with_com` puts the plan in."""
    time, index, task, rate, stance_to_world = phase_task(gait, rate_hz)
    task[:, 2], rate[:, 2], _ = com_height(
        gait, swing_runs(gait), settings.com_bounce_m, settings.com_bounce_phase, time
    )
    starts = phase_start_times_s(gait)
    ends = starts + [p.duration_s for p in gait.phases]
    bounds = np.searchsorted(index, np.arange(len(gait.phases) + 1))  # phase i: samples bounds[i]:bounds[i+1]
    runs = swing_runs(gait)
    for (first, last), polynomial in zip(runs, coefficients or swing_coefficients(gait), strict=True):
        t0, t1 = starts[first], ends[last]
        rows = slice(bounds[first], bounds[last + 1])
        value, slope = _evaluate(polynomial, (time[rows] - t0) / (t1 - t0))
        task[rows, SWING_POSE] = value
        rate[rows, SWING_POSE] = slope / (t1 - t0)
    return with_task(gait, rate_hz, time, index, task, rate, stance_to_world)


def with_com(trajectory: Trajectory, plan: ComPlan) -> Trajectory:
    """`trajectory` with the CoM's horizontal path (and rate) of `plan`, in each sample's stance frame."""
    task, rate = trajectory.task.copy(), trajectory.task_rate.copy()
    position, velocity, _ = plan.sample(trajectory.time_s)
    stance = trajectory.transform_stance_to_world
    rotation_xy = stance[:, :2, :2]
    task[:, 0:2] = np.einsum("nji,nj->ni", rotation_xy, position - stance[:, :2, 3])
    rate[:, 0:2] = np.einsum("nji,nj->ni", rotation_xy, velocity)
    return replace(trajectory, task=task, task_rate=rate)


@dataclass(frozen=True)
class PlannedMotion:
    """A dynamic gait's motion: the CoM plan of its problem (a `gaitlab.phases.gait.Motion`).

    `problem` is the uncorrected one; `correction_xy_m` the full-dynamics correction the plan was made
    with (`corrected`). Swing trajectories are kept per sampling rate in `swings`, which the motions
    of later correction rounds share."""

    plan: ComPlan
    problem: ComProblem
    grid: Grid
    settings: PlanSettings
    correction_xy_m: np.ndarray
    system: KktSystem | None = field(default=None, compare=False, repr=False)
    """The factored KKT system of `problem` (`KktSystem.of`), which every replanning reuses."""
    swings: dict[float, Trajectory] = field(default_factory=dict, compare=False, repr=False)
    polynomials: list[np.ndarray] = field(default_factory=list, compare=False, repr=False)
    """The swing polynomials (`swing_coefficients`), computed once for every rate."""

    def sample(self, gait: Gait, rate_hz: float) -> Trajectory:
        """The motion at `rate_hz`; the swings are sampled once at the table's rate, and rates that
        divide it (the correction rounds', the load-time checks') take every k-th of those samples."""
        if rate_hz not in self.swings:
            every = None
            if rate_hz < DEFAULT_RATE_HZ:
                every = decimated(self._swings_at(gait, DEFAULT_RATE_HZ), rate_hz, gait.duration_s)
            self.swings[rate_hz] = self._swings_at(gait, rate_hz) if every is None else every
        return with_com(self.swings[rate_hz], self.plan)

    def _swings_at(self, gait: Gait, rate_hz: float) -> Trajectory:
        """The swing trajectory at `rate_hz`, sampled anew (once)."""
        if rate_hz not in self.swings:
            if not self.polynomials:
                self.polynomials.extend(swing_coefficients(gait))
            self.swings[rate_hz] = swing_trajectory(gait, rate_hz, self.settings, self.polynomials)
        return self.swings[rate_hz]

    def replanned(self, correction_xy_m: np.ndarray) -> PlannedMotion:
        """The motion planned again with the model's ZMP off by `correction_xy_m` at the knots."""
        plan = plan_com(corrected(self.problem, correction_xy_m), self.system)
        return replace(self, plan=plan, correction_xy_m=correction_xy_m)

    def model_zmp_xy_m(self, time_s: np.ndarray) -> np.ndarray:
        """(n, 2) ZMP of the pendulum model along the plan, c − z c̈ / (g + z̈), in the world [m]."""
        position, _, acceleration = self.plan.sample(time_s)
        eta = np.interp(time_s, self.problem.time_s, self.problem.eta_s2)
        return position - eta[:, None] * acceleration
