"""The CoM plan of a dynamic gait: a QP over the whole footstep plan on the linear inverted pendulum.

Model (cart-table / LIPM with a known CoM height z(t)): per horizontal axis the state is
x = (c, ċ, c̈) and the input is the jerk u = c⃛, constant over each interval Δ_k of the time grid,

    x_{k+1} = A_k x_k + B_k u_k,   A = [[1, Δ, Δ²/2], [0, 1, Δ], [0, 0, 1]],   B = (Δ³/6, Δ²/2, Δ),

so the CoM is a C² piecewise cubic, exact between knots. The ZMP of the model at knot k is
p_k = c_k − η_k c̈_k with η_k = z_k / (g + z̈_k) (zero rate of angular momentum about the CoM).

QP, both axes at once:

    min  Σ_k ½ w_k Δ̄_k |p_k − r_k|² + ½ ρ Δ_k |u_k|²
    s.t. the dynamics, x_0 = start, x_N = end (at rest where the gait starts and ends),
         a_eᵀ p_k ≤ b_e for every edge e of the support polygon at knot k (margin included),

with r_k the ZMP reference, w_k its weight (0 where the ZMP is free, as while the robot sets off),
Δ̄_k the trapezoid weight of knot k and ρ the jerk weight. Solved by a primal active-set method on
the sparse KKT system (SuperLU): the equality-constrained problem first, then violated edges are
made equalities and edges with negative multipliers dropped until neither is left. The reference
lies inside the polygons, so the first solve is usually the answer. An active set that does not
settle, or a singular system, means the constraints cannot all hold (`PlanningError`).

Generic QP solvers through `casadi.conic` were measured on a 10 s plan (8006 variables): OSQP
35–39 ms per solve at 1e-9 tolerance, proxqp minutes, HiGHS failed; this solver takes a few ms.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse
from scipy.linalg import solve_banded
from scipy.sparse.linalg import MatrixRankWarning, splu

from gaitlab.errors import GaitlabError

FEASIBILITY_TOLERANCE_M = 1e-9
"""An edge counts as violated beyond this [m]."""
MAX_ACTIVE_SET_ROUNDS = 60


class PlanningError(GaitlabError):
    """No CoM path satisfies the constraints; `knot` is where the active set failed (or -1)."""

    def __init__(self, message: str, knot: int = -1):
        super().__init__(message)
        self.knot = knot


@dataclass(frozen=True)
class ComProblem:
    """The planning problem on a time grid of N + 1 knots (see the module docstring)."""

    time_s: np.ndarray
    """(N + 1,) knot times [s], increasing."""
    height_m: np.ndarray
    """(N + 1,) CoM height z above the ground [m]."""
    height_acceleration_m_s2: np.ndarray
    """(N + 1,) z̈ [m/s²]."""
    reference_xy_m: np.ndarray
    """(N + 1, 2) ZMP reference r_k in the world [m]."""
    weight: np.ndarray
    """(N + 1,) tracking weight w_k [1/m²/s] (0: the ZMP is free there, within the polygon)."""
    normals: np.ndarray
    """(N + 1, E, 2) outward unit normals a_e of the polygon at each knot (padding repeats an edge)."""
    offsets_m: np.ndarray
    """(N + 1, E) b_e [m], margin already subtracted."""
    edge_count: np.ndarray
    """(N + 1,) real edges per knot (the rest is padding)."""
    start: np.ndarray
    """(2, 3) (c, ċ, c̈) per axis at t_0 [m, m/s, m/s²]."""
    end: np.ndarray
    """(2, 3) (c, ċ, c̈) per axis at t_N."""
    jerk_weight: np.ndarray | float
    """ρ per interval (N,) or for all [s⁵·(1/m²/s)]: weight of ½ Δ u² relative to the ZMP tracking."""
    gravity_m_s2: float = 9.81

    @property
    def knots(self) -> int:
        return len(self.time_s)

    @property
    def eta_s2(self) -> np.ndarray:
        """(N + 1,) η = z / (g + z̈) [s²]."""
        return self.height_m / (self.gravity_m_s2 + self.height_acceleration_m_s2)


@dataclass(frozen=True)
class ComPlan:
    """A planned CoM path: knot states and the jerk of each interval. World frame, horizontal axes."""

    time_s: np.ndarray
    state: np.ndarray
    """(N + 1, 2, 3) (c, ċ, c̈) per axis at the knots [m, m/s, m/s²]."""
    jerk_m_s3: np.ndarray
    """(N, 2) jerk of each interval [m/s³]."""
    active_edges: int
    """Polygon edges the optimum touches (0: the reference alone decided)."""

    def sample(self, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(position, velocity, acceleration), each (n, 2), of the piecewise cubic at `time_s` [s]."""
        t = np.clip(np.asarray(time_s, dtype=float), self.time_s[0], self.time_s[-1])
        k = np.clip(np.searchsorted(self.time_s, t, side="right") - 1, 0, len(self.jerk_m_s3) - 1)
        tau = (t - self.time_s[k])[:, None]
        c, v, a = self.state[k, :, 0], self.state[k, :, 1], self.state[k, :, 2]
        u = self.jerk_m_s3[k]
        return (
            c + v * tau + a * tau**2 / 2 + u * tau**3 / 6,
            v + a * tau + u * tau**2 / 2,
            a + u * tau,
        )


def transition(dt_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(A (n, 3, 3), B (n, 3)) of the triple integrator over intervals `dt_s` [s]."""
    dt = np.asarray(dt_s, dtype=float)
    a = np.zeros((len(dt), 3, 3))
    a[:, 0, 0] = a[:, 1, 1] = a[:, 2, 2] = 1.0
    a[:, 0, 1] = a[:, 1, 2] = dt
    a[:, 0, 2] = dt**2 / 2
    return a, np.column_stack([dt**3 / 6, dt**2 / 2, dt])


def zmp_of_states(state: np.ndarray, eta_s2: np.ndarray) -> np.ndarray:
    """(n, 2) model ZMP c − η c̈ of states (n, 2, 3) [m]."""
    return state[:, :, 0] - eta_s2[:, None] * state[:, :, 2]


BLOCK = 7
"""Unknowns per knot in one axis' KKT system: the multipliers of the constraint that defines x_k
(x_0 = start, or the dynamics from knot k − 1), x_k (3) and u_k; the last knot has the multipliers
of x_N = end instead of u_N. In this order the system is banded (half-bandwidth `BAND`)."""
BAND = 7


@dataclass(frozen=True)
class _AxisSystem:
    """The KKT system of one axis without inequalities, as triplets in the banded order."""

    rows: np.ndarray
    cols: np.ndarray
    values: np.ndarray
    rhs: np.ndarray

    @property
    def size(self) -> int:
        return len(self.rhs)

    def solve_banded(self) -> np.ndarray:
        flat = (BAND + self.rows - self.cols) * self.size + self.cols
        bands = np.bincount(flat, self.values, (2 * BAND + 1) * self.size).reshape(2 * BAND + 1, self.size)
        return solve_banded((BAND, BAND), bands, self.rhs, check_finite=False)


def _axis_system(problem: ComProblem, axis: int) -> _AxisSystem:
    """Stationarity, dynamics and boundary rows of axis `axis` (see `BLOCK`)."""
    n = problem.knots - 1
    dt = np.diff(problem.time_s)
    trapezoid = np.r_[dt, 0.0] / 2 + np.r_[0.0, dt] / 2
    eta = problem.eta_s2
    weight = problem.weight * trapezoid
    a, b = transition(dt)
    knot = np.arange(n + 1)
    lam = BLOCK * knot  # multipliers of the constraint defining x_k
    x = lam + 3
    u = x[:-1] + 3
    end = BLOCK * n + 6  # multipliers of x_N = end
    rows: list[np.ndarray] = []
    cols: list[np.ndarray] = []
    values: list[np.ndarray] = []

    def add(r: np.ndarray | int, c: np.ndarray | int, v: np.ndarray | float) -> None:
        r, c = np.broadcast_arrays(np.asarray(r), np.asarray(c))
        rows.append(r.ravel())
        cols.append(c.ravel())
        values.append(np.broadcast_to(np.asarray(v, dtype=float), r.shape).ravel())

    # Hessian of ½ w Δ̄ (c − η c̈ − r)² on (c, c̈), and of ½ ρ Δ u².
    for i, a_i in ((0, 1.0), (2, -eta)):
        for j, a_j in ((0, 1.0), (2, -eta)):
            add(x + i, x + j, weight * a_i * a_j)
    add(u, u, problem.jerk_weight * dt)
    rhs = np.zeros(BLOCK * n + 9)
    rhs[x] = weight * problem.reference_xy_m[:, axis]
    rhs[x + 2] = -weight * eta * problem.reference_xy_m[:, axis]
    # x_0 = start: rows lam[0] + i, with its multipliers in the x_0 stationarity rows.
    for i in range(3):
        add(lam[0] + i, x[0] + i, 1.0)
        add(x[0] + i, lam[0] + i, 1.0)
        add(end + i, x[-1] + i, 1.0)
        add(x[-1] + i, end + i, 1.0)
    rhs[lam[0] : lam[0] + 3] = problem.start[axis]
    rhs[end : end + 3] = problem.end[axis]
    # Dynamics A x_k + B u_k − x_{k+1} = 0 in rows lam[k + 1] + i, and their transposes.
    defining = lam[1:]
    for i in range(3):
        for j in range(3):
            add(defining + i, x[:-1] + j, a[:, i, j])
            add(x[:-1] + j, defining + i, a[:, i, j])
        add(defining + i, u, b[:, i])
        add(u, defining + i, b[:, i])
        add(defining + i, x[1:] + i, -1.0)
        add(x[1:] + i, defining + i, -1.0)
    return _AxisSystem(np.concatenate(rows), np.concatenate(cols), np.concatenate(values), rhs)


def _states(solution: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(x (N + 1, 3), u (N,)) of one axis from its KKT solution."""
    blocks = solution[: BLOCK * n].reshape(n, BLOCK)
    return np.vstack([blocks[:, 3:6], solution[None, BLOCK * n + 3 : BLOCK * n + 6]]), blocks[:, 6].copy()


@dataclass(frozen=True)
class _Inequalities:
    """a_eᵀ (c − η c̈) ≤ b_e, one row per real edge of each knot."""

    knot: np.ndarray
    normal: np.ndarray
    offset_m: np.ndarray
    eta_s2: np.ndarray

    @classmethod
    def of(cls, problem: ComProblem) -> _Inequalities:
        real = np.arange(problem.normals.shape[1])[None, :] < problem.edge_count[:, None]
        knot, edge = np.nonzero(real)
        return cls(knot, problem.normals[knot, edge], problem.offsets_m[knot, edge], problem.eta_s2[knot])

    def violation_m(self, state: np.ndarray) -> np.ndarray:
        """a_eᵀ p − b_e per row for states (N + 1, 2, 3) (> 0: violated) [m]."""
        p = state[self.knot, :, 0] - self.eta_s2[:, None] * state[self.knot, :, 2]
        return np.einsum("ij,ij->i", self.normal, p) - self.offset_m


def _solve_coupled(
    problem: ComProblem, systems: list[_AxisSystem], inequalities: _Inequalities, active: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(states (N + 1, 2, 3) and jerks (N, 2), multipliers of the active rows) with the `active`
    inequality rows held as equalities (both axes in one sparse system, SuperLU)."""
    n = problem.knots - 1
    size = systems[0].size
    rows = [systems[0].rows, systems[1].rows + size]
    cols = [systems[0].cols, systems[1].cols + size]
    values = [systems[0].values, systems[1].values]
    chosen = np.flatnonzero(active)
    row = 2 * size + np.arange(len(chosen))
    x = BLOCK * inequalities.knot[chosen] + 3
    for axis in range(2):
        coefficient = inequalities.normal[chosen, axis]
        for offset, scale in ((0, 1.0), (2, -inequalities.eta_s2[chosen])):
            column = axis * size + x + offset
            rows += [row, column]
            cols += [column, row]
            values += [coefficient * scale] * 2
    total = 2 * size + len(chosen)
    kkt = sparse.csc_matrix(
        (np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))), (total, total)
    )
    rhs = np.r_[systems[0].rhs, systems[1].rhs, inequalities.offset_m[chosen]]
    with warnings.catch_warnings():
        warnings.simplefilter("error", MatrixRankWarning)
        try:
            solution = splu(kkt, permc_spec="COLAMD").solve(rhs)
        except (RuntimeError, MatrixRankWarning) as error:
            raise PlanningError("the polygon edges it would have to touch contradict each other") from error
    per_axis = [_states(solution[axis * size : (axis + 1) * size], n) for axis in range(2)]
    state = np.stack([per_axis[0][0], per_axis[1][0]], axis=1)
    jerk = np.column_stack([per_axis[0][1], per_axis[1][1]])
    return np.concatenate([state.reshape(-1), jerk.reshape(-1)]), solution[2 * size :]


def plan_com(problem: ComProblem) -> ComPlan:
    """Solve the QP of the module docstring; raises `PlanningError` if no path meets every edge."""
    n = problem.knots - 1
    systems = [_axis_system(problem, axis) for axis in range(2)]
    per_axis = [_states(system.solve_banded(), n) for system in systems]
    state = np.stack([per_axis[0][0], per_axis[1][0]], axis=1)
    jerk = np.column_stack([per_axis[0][1], per_axis[1][1]])
    inequalities = _Inequalities.of(problem)
    violation = inequalities.violation_m(state)
    if not np.any(violation > FEASIBILITY_TOLERANCE_M):
        return ComPlan(problem.time_s, state, jerk, 0)
    # where following the reference alone leaves the polygons most: where a failure is reported
    culprit = int(inequalities.knot[int(np.argmax(violation))])
    failure = (
        "no CoM path from standing through these footsteps back to standing keeps the ZMP inside the "
        f"support polygons (following the ZMP reference it leaves them by {violation.max() * 1000:.0f} mm here)"
    )
    active = np.zeros(len(violation), dtype=bool)
    for _ in range(MAX_ACTIVE_SET_ROUNDS):
        violated = (violation > FEASIBILITY_TOLERANCE_M) & ~active
        if violated.any():
            # per knot only the worst edge: two edges of one corner at once can be redundant
            candidates = np.flatnonzero(violated)
            order = candidates[np.argsort(-violation[candidates])]
            _, first = np.unique(inequalities.knot[order], return_index=True)
            active[order[first]] = True
        try:
            flat, multipliers = _solve_coupled(problem, systems, inequalities, active)
        except PlanningError:
            raise PlanningError(failure, culprit) from None
        state = flat[: (n + 1) * 6].reshape(n + 1, 2, 3)
        jerk = flat[(n + 1) * 6 :].reshape(n, 2)
        violation = inequalities.violation_m(state)
        negative = multipliers < -1e-12
        if negative.any() and not np.any((violation > FEASIBILITY_TOLERANCE_M) & ~active):
            active[np.flatnonzero(active)[np.argmin(multipliers)]] = False
            continue
        if not np.any(violation > FEASIBILITY_TOLERANCE_M) and not negative.any():
            return ComPlan(problem.time_s, state, jerk, int(active.sum()))
    raise PlanningError(failure, culprit)
