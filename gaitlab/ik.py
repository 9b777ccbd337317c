"""Closed-loop inverse kinematics of the paper's §3.2 (Siciliano CLIK), eqs. (7)–(10).

Per sample, with the task in the sample's stance frame:
    e_p = p_d − p_e                                    (CoM and swing sole positions, 6)
    e_o = ½ (n_e × n_d + s_e × s_d + a_e × a_d)         (torso and swing sole, 3 each)
    L   = −½ (S(n_d) S(n_e) + S(s_d) S(s_e) + S(a_d) S(a_e))
    q̇   = J⁻¹ [ṗ_d + K_p e_p ; L⁻¹ (Lᵀ ω_d + K_o e_o) (torso) ; L⁻¹ (Lᵀ ω_d + K_o e_o) (swing)]
    q_{k+1} = q_k + q̇_k Δt
ω_d follows from the RPY rates. J is the geometric task Jacobian of `gaitlab.model.kinematics`. Each run of
samples on one stance foot is one call of a compiled loop over the step function of that foot (generated C,
`gaitlab.model.lanes.accumulate_source`; without a C compiler CasADi's `mapaccum` in chunks); at a change of
stance foot the joint angles carry over and the task is read in the new stance frame.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from gaitlab.model.compiled import CompiledBatch, c_function, c_name, compiled
from gaitlab.model.kinematics import LegKinematics, evaluate_batch, leg_kinematics
from gaitlab.model.lanes import accumulate_source
from gaitlab.model.rotations import angular_velocity_of_rpy_rates, rpy_to_matrix, skew
from gaitlab.phases.trajectory import Trajectory
from runtime.robot.model import Robot
from runtime.robot.side import Side

SIDES_BY_FLAG: tuple[tuple[bool, Side], ...] = ((True, Side.LEFT), (False, Side.RIGHT))
"""(stance_is_left, side) pairs."""

LOST_TASK_M = 1e-3
"""A CLIK position error beyond this [m] means the IK has lost the task."""
SOLVE_RESIDUAL_LIMIT = 1e-6

CHUNK_SAMPLES = 100
"""Samples per compiled `mapaccum` call: one compiled function per stance serves every gait length.
Each run on one stance foot pads its last call to a whole chunk; a dynamic step's run is about 0.5 s
(100 samples at the correction rounds' 200 Hz), so 200 evaluated half the CLIK steps in vain there."""


def orientation_error_and_L(rotation_desired: ca.SX, rotation_actual: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Eqs. (8) and (10): e_o and L from desired and actual rotation matrices (columns n, s, a)."""
    error = ca.SX.zeros(3)
    coupling = ca.SX.zeros(3, 3)
    for column in range(3):
        desired, actual = rotation_desired[:, column], rotation_actual[:, column]
        error += 0.5 * ca.cross(actual, desired)
        coupling -= 0.5 * ca.mtimes(skew(desired), skew(actual))
    return error, coupling


@dataclass(frozen=True)
class IkSolution:
    """Joint trajectory of the CLIK, robot joint order, one row per trajectory sample."""

    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    position_error_m: np.ndarray
    """(n,) norm of e_p (CoM and swing sole together) at each sample, before the update [m]."""
    orientation_error_rad: np.ndarray
    """(n,) norm of e_o (torso and swing sole together) at each sample [rad, ≈ angle for small errors]."""
    solve_residual: np.ndarray
    """(n,) max |J q̇ − v| of the linear solve [m/s, rad/s]; large where the pivot order breaks down."""
    lost_at: int | None = None
    """First sample where the IK lost the task (non-finite, error > `LOST_TASK_M`, or a failed solve,
    as near a singularity); from there on the joints are held at the last good sample, not garbage."""


def complete_pivoting_order(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row and column orders of Gaussian elimination with complete pivoting on a numeric matrix."""
    work = np.array(matrix, dtype=float)
    rows, columns = np.arange(len(work)), np.arange(len(work))
    for k in range(len(work)):
        flat = int(np.argmax(np.abs(work[k:, k:])))
        i, j = k + flat // (len(work) - k), k + flat % (len(work) - k)
        work[[k, i]], rows[[k, i]] = work[[i, k]], rows[[i, k]]
        work[:, [k, j]], columns[[k, j]] = work[:, [j, k]], columns[[j, k]]
        work[k + 1 :, k:] -= np.outer(work[k + 1 :, k] / work[k, k], work[k, k:])
    return rows, columns


def solve_with_static_pivots(matrix: ca.SX, rhs: ca.SX, rows: np.ndarray, columns: np.ndarray) -> ca.SX:
    """x with A x = b by Gaussian elimination in a fixed pivot order (rows, columns).

    The order comes from complete pivoting at a reference configuration (the standing posture);
    the leg Jacobian keeps its structure over a gait, and callers check the residual ‖A x − b‖.
    """
    n = matrix.shape[0]
    a = [[matrix[int(rows[i]), int(columns[j])] for j in range(n)] for i in range(n)]
    b = [rhs[int(rows[i])] for i in range(n)]
    for k in range(n):
        for i in range(k + 1, n):
            factor = a[i][k] / a[k][k]
            for j in range(k + 1, n):
                a[i][j] = a[i][j] - factor * a[k][j]
            b[i] = b[i] - factor * b[k]
    permuted: list[ca.SX] = [ca.SX(0)] * n
    for i in reversed(range(n)):
        total = b[i]
        for j in range(i + 1, n):
            total = total - a[i][j] * permuted[j]
        permuted[i] = total / a[i][i]
    solution: list[ca.SX] = [ca.SX(0)] * n
    for position, column in enumerate(columns):
        solution[int(column)] = permuted[position]
    return ca.vertcat(*solution)


class _Bound:
    """A compiled chunk function bound to numpy arrays: `evaluate()` reads `inputs`, fills `results`.

    Results are (chunk, rows) per output: the state after each step, q̇, |e_p|, |e_o|, residual.
    """

    def __init__(self, function: ca.Function, inputs: list[np.ndarray]):
        self.buffer, self.evaluate = function.buffer()
        binder: Any = self.buffer  # the stubs ask for a byte count the binding takes from the memoryview
        self.inputs = inputs
        for i, array in enumerate(inputs):
            binder.set_arg(i, array.data)
        self.results = [
            np.empty((function.size2_out(i), function.size1_out(i))) for i in range(function.n_out())
        ]
        for i, array in enumerate(self.results):
            binder.set_res(i, array.data)


class Clik:
    """The CLIK of one robot; `solve` runs it along a sampled trajectory."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.legs: LegKinematics = leg_kinematics(robot)

    def step_function(self, stance: Side) -> ca.Function:
        """One CLIK step, task in `stance`'s sole frame.

        state = [q (12), q_other, K_p, K_o, Δt] (carried through unchanged but for q), x_d, ẋ_d →
        (state_next, q̇, |e_p|, |e_o|, solve residual).
        """
        legs = self.legs
        kinematics = legs.rooted_at(stance)
        q, q_other = legs.q_leg, legs.q_other
        x_d, x_d_rate = ca.SX.sym("x_d", 12), ca.SX.sym("x_d_rate", 12)
        gains, dt = ca.SX.sym("gains", 2), ca.SX.sym("dt")
        task = kinematics.task_in_stance
        position_error = x_d[0:6] - task[0:6]
        velocity = [x_d_rate[0:6] + gains[0] * position_error]
        orientation_errors = []
        rotations = (kinematics.rotation_torso_to_stance, kinematics.rotation_swing_to_stance)
        for block, actual in zip((slice(6, 9), slice(9, 12)), rotations, strict=True):
            rpy = x_d[block]
            error, coupling = orientation_error_and_L(rpy_to_matrix(rpy), actual)
            omega_desired = angular_velocity_of_rpy_rates(rpy, x_d_rate[block])
            velocity.append(ca.solve(coupling, ca.mtimes(coupling.T, omega_desired) + gains[1] * error))
            orientation_errors.append(error)
        jacobian = kinematics.jacobian_task_in_stance
        standing_leg, standing_other = legs.split(self.robot.q_standing_rad)
        (reference,) = evaluate_batch(kinematics.jacobian_function, standing_leg[None, :], standing_other)
        rows, columns = complete_pivoting_order(reference[0])
        demand = ca.vertcat(*velocity)
        q_rate = solve_with_static_pivots(jacobian, demand, rows, columns)
        state = ca.vertcat(q, q_other, gains, dt)
        return ca.Function(
            f"{self.robot.name}_clik_{stance}",
            [state, x_d, x_d_rate],
            [
                ca.vertcat(q + q_rate * dt, q_other, gains, dt),
                q_rate,
                ca.norm_2(position_error),
                ca.norm_2(ca.vertcat(*orientation_errors)),
                ca.norm_inf(ca.mtimes(jacobian, q_rate) - demand),
            ],
            ["state", "x_d", "x_d_rate"],
            ["state_next", "q_rate", "position_error", "orientation_error", "solve_residual"],
        )

    @cached_property
    def chunk_functions(self) -> dict[bool, ca.Function]:
        """Compiled `step_function` accumulated over `CHUNK_SAMPLES`, keyed by stance_is_left."""
        return {
            is_left: compiled(
                self.step_function(side).mapaccum(f"{self.robot.name}_clik_{side}_chunk", CHUNK_SAMPLES)
            )
            for is_left, side in SIDES_BY_FLAG
        }

    def solve(
        self,
        trajectory: Trajectory,
        q_start_rad: np.ndarray,
        position_gain_per_s: float,
        orientation_gain_per_s: float,
    ) -> IkSolution:
        """Integrate the CLIK from the full joint vector `q_start_rad` (robot order) along `trajectory`."""
        n = len(trajectory)
        q_leg, q_other = self.legs.split(q_start_rad)
        dt = 1.0 / trajectory.rate_hz
        q_rows = np.empty((n, 12))
        rate_rows = np.empty((n, 12))
        position_error = np.empty(n)
        orientation_error = np.empty(n)
        solve_residual = np.empty(n)
        changes = np.flatnonzero(np.diff(trajectory.stance_is_left.astype(np.int8))) + 1
        state = np.concatenate([q_leg, q_other, [position_gain_per_s, orientation_gain_per_s, dt]])
        outputs = (q_rows, rate_rows, position_error, orientation_error, solve_residual)
        runs = zip(np.r_[0, changes], np.r_[changes, n], strict=True)
        if self.run_functions is not None:
            self._integrate_runs(self.run_functions, trajectory, state, runs, outputs)
        else:
            self._integrate_chunks(trajectory, state, runs, outputs)
        lost = (
            ~np.all(np.isfinite(q_rows), axis=1)
            | ~(position_error <= LOST_TASK_M)
            | ~(solve_residual <= SOLVE_RESIDUAL_LIMIT)
        )
        lost_at = int(np.argmax(lost)) if lost.any() else None
        if lost_at is not None:
            keep = max(lost_at - 1, 0)
            q_rows[lost_at:] = q_rows[keep]
            rate_rows[lost_at:] = 0.0
        q_all = self.legs.join(q_rows, np.broadcast_to(q_other, (n, len(q_other))))
        rate_all = self.legs.join(rate_rows, np.zeros((n, len(q_other))))
        return IkSolution(q_all, rate_all, position_error, orientation_error, solve_residual, lost_at)

    @cached_property
    def run_functions(self) -> dict[bool, Any] | None:
        """`step_function` per stance (keyed by stance_is_left) compiled as one loop over a run of
        samples on that stance (`gaitlab.model.lanes.accumulate_source`); None without a C compiler,
        and `solve` runs `chunk_functions` instead."""
        functions = {}
        for is_left, side in SIDES_BY_FLAG:
            step = self.step_function(side)
            name = c_name(step, "run_")
            functions[is_left] = c_function(name, accumulate_source(step, name), 3)
        return None if any(f is None for f in functions.values()) else functions

    def _integrate_runs(
        self,
        functions: dict[bool, Any],
        trajectory: Trajectory,
        state: np.ndarray,
        runs: Iterable[tuple[int, int]],
        outputs: tuple[np.ndarray, ...],
    ) -> None:
        """`solve`'s integration through `run_functions`: one call per run on one stance foot, writing
        straight into `outputs` (q, q̇, |e_p|, |e_o|, residual; C-contiguous)."""
        q_rows, rate_rows, *errors = outputs
        task = np.ascontiguousarray(trajectory.task, dtype=float)
        task_rate = np.ascontiguousarray(trajectory.task_rate, dtype=float)
        next_state = np.empty((len(task), len(state)))
        pointer = ctypes.c_void_p
        inputs = [_Rows(task), _Rows(task_rate)]
        results = [_Rows(next_state), _Rows(rate_rows), *(_Rows(e) for e in errors)]
        state_address = state.ctypes.data
        for start, stop in runs:
            functions[bool(trajectory.stance_is_left[start])](
                state_address,
                (pointer * 3)(None, *(r.at(start) for r in inputs)),
                (pointer * 5)(*(r.at(start) for r in results)),
                stop - start,
            )
            q_rows[start] = state[:12]
            q_rows[start + 1 : stop] = next_state[start : stop - 1, :12]
            state[:12] = next_state[stop - 1, :12]

    def _integrate_chunks(
        self,
        trajectory: Trajectory,
        state_start: np.ndarray,
        runs: Iterable[tuple[int, int]],
        outputs: tuple[np.ndarray, ...],
    ) -> None:
        """`solve`'s integration through `chunk_functions`, `CHUNK_SAMPLES` at a time (the last chunk of
        a run padded), into `outputs` (q, q̇, |e_p|, |e_o|, residual)."""
        q_rows, rate_rows, position_error, orientation_error, solve_residual = outputs
        buffers = self._buffers
        state, task, task_rate = next(iter(buffers.values())).inputs
        state[:] = state_start
        for start, stop in runs:
            bound = buffers[bool(trajectory.stance_is_left[start])]
            for first in range(start, stop, CHUNK_SAMPLES):
                last = min(first + CHUNK_SAMPLES, stop)
                count = last - first
                task[:count], task[count:] = trajectory.task[first:last], trajectory.task[last - 1]
                task_rate[:count], task_rate[count:] = trajectory.task_rate[first:last], 0.0
                q_rows[first] = state[:12]
                bound.evaluate()
                next_state, q_rate, e_p, e_o, residual = bound.results
                q_rows[first + 1 : last] = next_state[: count - 1, :12]
                rate_rows[first:last] = q_rate[:count]
                position_error[first:last] = e_p[:count, 0]
                orientation_error[first:last] = e_o[:count, 0]
                solve_residual[first:last] = residual[:count, 0]
                state[:12] = next_state[count - 1, :12]

    @cached_property
    def _buffers(self) -> dict[bool, _Bound]:
        """The chunk functions bound to one set of input arrays (state, task, task rate), which `solve`
        fills anew each time (binding costs about as much as a chunk's evaluation)."""
        state = np.zeros(self.chunk_functions[True].size1_in(0))
        task, task_rate = np.zeros((CHUNK_SAMPLES, 12)), np.zeros((CHUNK_SAMPLES, 12))
        return {
            is_left: _Bound(function, [state, task, task_rate])
            for is_left, function in self.chunk_functions.items()
        }

    @cached_property
    def jacobian_batches(self) -> dict[bool, CompiledBatch]:
        """Compiled batch evaluation of the task Jacobian, keyed by stance_is_left."""
        return {
            is_left: CompiledBatch(self.legs.rooted_at(side).jacobian_function, 100)
            for is_left, side in SIDES_BY_FLAG
        }

    def jacobians(self, q_rad: np.ndarray, stance_is_left: np.ndarray) -> np.ndarray:
        """(n, 12, 12) task Jacobians at joint vectors q (robot order), each in its sample's stance frame."""
        q_leg, q_other = self.legs.split(q_rad)
        jacobian = np.empty((len(q_rad), 12, 12))
        for is_left, _ in SIDES_BY_FLAG:
            rows = np.flatnonzero(stance_is_left == is_left)
            if len(rows):
                (jacobian[rows],) = self.jacobian_batches[is_left](q_leg[rows], q_other[rows])
        return jacobian

    def smallest_singular_values(self, q_rad: np.ndarray, stance_is_left: np.ndarray) -> np.ndarray:
        """(n,) smallest singular value of the task Jacobian at joint vectors q (robot order), as
        √λ_min(JᵀJ): the symmetric eigenvalue solver takes half the time of the SVD. Rounding in JᵀJ
        costs about ε‖J‖² / (2σ): 1e-12 relative at TULip's σ ≈ 0.03, 1e-9 at the 1e-3 floor of
        `ik_conditioning`, and it floors values below ~1e-7 (far under that floor) at about that size."""
        return _smallest_singular_values(self._gram(q_rad, stance_is_left))

    def smallest_singular_values_near_minimum(
        self, q_rad: np.ndarray, stance_is_left: np.ndarray
    ) -> np.ndarray:
        """`smallest_singular_values` at the samples that can hold their minimum, +inf at the others:
        the same minimum at the same (first) sample, for a fraction of the eigenvalue solves.

        λ_min(JᵀJ) is solved exactly on every `SCREEN_STRIDE`-th sample; its least value m bounds the
        minimum from above. A sample whose JᵀJ − s·I, s = m + `SCREEN_MARGIN`·tr(JᵀJ), has a Cholesky
        factor has λ_min > s − ‖E‖ > m (the rounding of a successful Cholesky factorisation is
        ‖E‖ ≤ (n + 1) n ε ‖JᵀJ‖ ≈ 3e-14 tr(JᵀJ), the symmetric eigenvalue solver's error a few ε ‖JᵀJ‖), so
        it cannot be the least; the rest are solved exactly."""
        gram = self._gram(q_rad, stance_is_left)
        if not np.all(np.isfinite(gram)):
            return _smallest_singular_values(gram)
        values = np.full(len(gram), np.inf)
        probe = np.arange(0, len(gram), SCREEN_STRIDE)
        probed = np.linalg.eigvalsh(gram[probe])[:, 0]
        least = float(probed.min())
        if least <= 0.0:
            return _smallest_singular_values(gram)
        values[probe] = np.sqrt(probed)
        rest = np.setdiff1d(np.arange(len(gram)), probe)
        shift = least + SCREEN_MARGIN * np.trace(gram[rest], axis1=1, axis2=2)
        rows = rest[~has_cholesky_factor(gram[rest], shift)]
        values[rows] = _smallest_singular_values(gram[rows])
        return values

    def _gram(self, q_rad: np.ndarray, stance_is_left: np.ndarray) -> np.ndarray:
        """(n, 12, 12) JᵀJ of the task Jacobians at joint vectors q (robot order)."""
        jacobian = self.jacobians(q_rad, stance_is_left)
        return np.matmul(jacobian.transpose(0, 2, 1), jacobian)

    def jacobian_singular_values(self, q_rad: np.ndarray, stance_is_left: np.ndarray) -> np.ndarray:
        """(n, 12) singular values of the task Jacobian at joint vectors q (robot order), descending."""
        return np.linalg.svd(self.jacobians(q_rad, stance_is_left), compute_uv=False)


class _Rows:
    """The addresses of the rows of a C-contiguous array (numpy's `ctypes` attribute is slow to ask)."""

    def __init__(self, array: np.ndarray):
        self.address, self.stride = int(array.ctypes.data), array.strides[0]

    def at(self, row: int) -> int:
        return self.address + int(row) * self.stride


SCREEN_STRIDE = 10
"""Every this many samples `Clik.smallest_singular_values_near_minimum` solves exactly to bound the minimum."""
SCREEN_MARGIN = 1e-10
"""Relative to tr(JᵀJ): how far above the bound a sample must provably lie to be left out (rounding
costs below 1e-13 of it)."""


def _smallest_singular_values(gram: np.ndarray) -> np.ndarray:
    """(n,) √λ_min of Gram matrices (n, k, k)."""
    return np.sqrt(np.maximum(np.linalg.eigvalsh(gram)[:, 0], 0.0))


def has_cholesky_factor(gram: np.ndarray, shift: np.ndarray) -> np.ndarray:
    """(n,) whether each gram − shift·I (symmetric (n, k, k), shift (n,)) has a Cholesky factor with
    positive pivots (left-looking, all samples at once): then it is positive definite up to the
    factorisation's rounding."""
    size = gram.shape[1]
    work = gram - shift[:, None, None] * np.eye(size)
    lower = np.zeros_like(work)
    ok = np.ones(len(gram), dtype=bool)
    for k in range(size):
        row = lower[:, k, :k]
        pivot = work[:, k, k] - np.einsum("ij,ij->i", row, row)
        ok &= pivot > 0.0
        diagonal = np.sqrt(np.where(pivot > 0.0, pivot, 1.0))
        lower[:, k, k] = diagonal
        below = work[:, k + 1 :, k] - np.einsum("nij,nj->ni", lower[:, k + 1 :, :k], row)
        lower[:, k + 1 :, k] = below / diagonal[:, None]
    return ok
