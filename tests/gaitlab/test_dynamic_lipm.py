"""The CoM planner of dynamic gaits against closed forms and an independent QP solver.

Oracles: the pendulum ZMP c − z c̈ / g of the planned CoM against the ZMP reference rebuilt from the
footsteps alone; the periodic solution of the linear inverted pendulum for a trapezoidal ZMP
(cosh/sinh per segment, solved from continuity and periodicity, no QP); the exact triple-integrator
step; OSQP through `casadi.conic` on a small problem whose constraints are active.
"""

from __future__ import annotations

import itertools

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sparse

from gaitlab.dynamic.lipm import ComProblem, PlanningError, plan_com, transition, zmp_of_states
from gaitlab.dynamic.plan import PlannedMotion
from gaitlab.phases.load import load_gait
from gaitlab.phases.trajectory import phase_start_times_s, stance_poses_in_world

GRAVITY = 9.81
HEIGHT = 0.62
STRAIGHT_WALK = """robot: tulip
stability: dynamic
walk:
  steps: {steps}
  step_length_m: 0.15
  com_height_m: 0.62
  durations_s: {{initial: 1.0, single_support: 0.45, double_support: 0.1, final: 1.0}}
"""


@pytest.fixture(scope="module")
def long_walk(tmp_path_factory: pytest.TempPathFactory) -> tuple:
    path = tmp_path_factory.mktemp("walks") / "long_walk.yaml"
    path.write_text(STRAIGHT_WALK.format(steps=20))
    gait = load_gait(path)
    assert isinstance(gait.motion, PlannedMotion)
    return gait, gait.motion


def _footstep_reference(gait, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ZMP reference (n, 2), tracked mask) from the footsteps only: the stance sole centre in single
    support, a straight line between the neighbouring single supports' centres in double support."""
    poses = stance_poses_in_world(gait.phases)
    starts = phase_start_times_s(gait)
    single = [i for i, p in enumerate(gait.phases) if not p.kind.both_feet_down]
    reference = np.zeros((len(time_s), 2))
    tracked = np.zeros(len(time_s), dtype=bool)
    for i, phase in enumerate(gait.phases):
        rows = (time_s >= starts[i]) & (time_s < starts[i] + phase.duration_s)
        if i in single:
            reference[rows] = poses[i][:2, 3]
        elif 0 < i < len(gait.phases) - 1:
            before = poses[max(j for j in single if j < i)][:2, 3]
            after = poses[min(j for j in single if j > i)][:2, 3]
            tau = ((time_s[rows] - starts[i]) / phase.duration_s)[:, None]
            reference[rows] = before + tau * (after - before)
        else:
            continue
        tracked |= rows
    return reference, tracked


def test_pendulum_zmp_of_the_planned_com_is_the_reference_over_a_straight_walk(long_walk) -> None:
    gait, motion = long_walk
    time = np.arange(0.0, gait.duration_s, 1e-3)
    position, _, acceleration = motion.plan.sample(time)
    zmp = position - HEIGHT / GRAVITY * acceleration  # constant height while walking
    reference, tracked = _footstep_reference(gait, time)
    error = np.linalg.norm(zmp - reference, axis=1)[tracked]
    assert tracked.sum() > 0.8 * len(time)
    assert error.max() < 1e-3, f"worst {error.max() * 1000:.3f} mm"


def _periodic_lipm(knots_s: np.ndarray, zmp: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) per segment of c(t) = p_i + v_i (t − t_i) + A_i cosh ω(t − t_i) + B_i sinh ω(t − t_i), the
    periodic solution for a continuous piecewise-linear ZMP whose last knot repeats the first shifted."""
    duration = np.diff(knots_s)
    slope = np.diff(zmp) / duration
    segments = len(duration)
    # state (A_i, B_i) → (A_{i+1}, B_{i+1}) from continuity of c and ċ: x_{i+1} = M_i x_i + b_i
    total_m, total_b = np.eye(2), np.zeros(2)
    for i in range(segments):
        ch, sh = np.cosh(omega * duration[i]), np.sinh(omega * duration[i])
        m = np.array([[ch, sh], [sh, ch]])
        b = np.array([0.0, (slope[i] - slope[(i + 1) % segments]) / omega])
        total_m, total_b = m @ total_m, m @ total_b + b
    first = np.linalg.solve(np.eye(2) - total_m, total_b)
    coefficients = [first]
    for i in range(segments - 1):
        ch, sh = np.cosh(omega * duration[i]), np.sinh(omega * duration[i])
        a, b_ = coefficients[-1]
        coefficients.append(
            np.array([a * ch + b_ * sh, a * sh + b_ * ch + (slope[i] - slope[i + 1]) / omega])
        )
    return np.array(coefficients), slope


def _deviation_from_periodic(gait, motion, first: int) -> float:
    """Largest distance [m] of the planned CoM from the periodic pendulum solution over the two swings
    starting with single-support phase `first` (a lift): lift, land, transfer, lift, land, transfer."""
    omega = np.sqrt(GRAVITY / HEIGHT)
    starts = phase_start_times_s(gait)
    poses = stance_poses_in_world(gait.phases)
    assert gait.phases[first + 2].kind.both_feet_down and gait.phases[first + 5].kind.both_feet_down
    knots = np.r_[starts[first], starts[first + 2], starts[first + 3], starts[first + 5], starts[first + 6]]
    centre = [poses[i][:2, 3] for i in (first, first + 3, first + 6)]
    zmp = np.array([centre[0], centre[0], centre[1], centre[1], centre[2]])
    time = np.arange(knots[0], knots[-1], 1e-3)
    planned = motion.plan.sample(time)[0]
    worst = 0.0
    for axis in range(2):
        coefficients, slope = _periodic_lipm(knots, zmp[:, axis], omega)
        segment = np.clip(np.searchsorted(knots, time, side="right") - 1, 0, 3)
        tau = time - knots[segment]
        periodic = (
            zmp[segment, axis]
            + slope[segment] * tau
            + coefficients[segment, 0] * np.cosh(omega * tau)
            + coefficients[segment, 1] * np.sinh(omega * tau)
        )
        worst = max(worst, float(np.abs(planned[:, axis] - periodic).max()))
    return worst


def test_constant_speed_walk_converges_to_the_periodic_pendulum_solution(long_walk) -> None:
    """Two swings at a time, farther and farther from the start of a 20-swing walk: the planned CoM
    approaches the periodic solution (the start-up transient decays like e^(−ωt))."""
    gait, motion = long_walk
    single = [i for i, p in enumerate(gait.phases) if not p.kind.both_feet_down]
    deviations = [_deviation_from_periodic(gait, motion, single[2 * swing]) for swing in (1, 3, 5, 7)]
    assert all(later < earlier for earlier, later in itertools.pairwise(deviations)), deviations
    assert deviations[-1] < 1e-3, f"{deviations[-1] * 1000:.3f} mm from the periodic solution"


def test_periodic_oracle_satisfies_the_pendulum() -> None:
    """The oracle itself: c̈ = ω²(c − p) inside segments and c, ċ continuous, by finite differences."""
    omega = np.sqrt(GRAVITY / HEIGHT)
    knots = np.array([0.0, 0.4, 0.5, 0.9, 1.0])
    zmp = np.array([0.09, 0.09, -0.09, -0.09, 0.09])
    coefficients, slope = _periodic_lipm(knots, zmp, omega)
    time = np.linspace(0.0, 0.999, 20000)
    segment = np.clip(np.searchsorted(knots, time, side="right") - 1, 0, 3)
    tau = time - knots[segment]
    p = zmp[segment] + slope[segment] * tau
    c = p + coefficients[segment, 0] * np.cosh(omega * tau) + coefficients[segment, 1] * np.sinh(omega * tau)
    h = time[1] - time[0]
    inside = (segment[:-2] == segment[2:]) & (segment[1:-1] == segment[:-2])
    acceleration = (c[2:] - 2 * c[1:-1] + c[:-2]) / h**2
    assert np.allclose(acceleration[inside], omega**2 * (c[1:-1] - p[1:-1])[inside], atol=1e-4)
    assert np.max(np.abs(np.diff(c))) < 1e-3  # continuous
    assert c[0] == pytest.approx(c[-1], abs=1e-3)  # periodic


def test_jerk_transition_is_the_exact_integrator() -> None:
    dt = np.array([0.013])
    a, b = transition(dt)
    state, jerk = np.array([0.1, -0.4, 2.0]), 7.0
    t = dt[0]
    exact = [
        state[0] + state[1] * t + state[2] * t**2 / 2 + jerk * t**3 / 6,
        state[1] + state[2] * t + jerk * t**2 / 2,
        state[2] + jerk * t,
    ]
    assert np.allclose(a[0] @ state + b[0] * jerk, exact, atol=1e-15)


def test_plan_samples_agree_with_the_knot_states(long_walk) -> None:
    _, motion = long_walk
    plan = motion.plan
    position, velocity, acceleration = plan.sample(plan.time_s[1:-1])
    assert np.allclose(position, plan.state[1:-1, :, 0], atol=1e-12)
    assert np.allclose(velocity, plan.state[1:-1, :, 1], atol=1e-10)
    assert np.allclose(acceleration, plan.state[1:-1, :, 2], atol=1e-9)
    assert np.allclose(plan.state[0, :, 1:], 0.0) and np.allclose(plan.state[-1, :, 1:], 0.0)


def _small_problem(half_width_m: float, initial_s: float = 0.6) -> ComProblem:
    """A sideways sway onto one foot and back: a reference beyond a box half `half_width_m` wide."""
    dt = 0.02
    time = np.arange(0.0, 2.0 + 1e-9, dt)
    n = len(time)
    reference = np.zeros((n, 2))
    reference[(time > initial_s) & (time < 1.4), 1] = 0.09
    weight = np.where((time > initial_s) & (time < 1.4), 1.0, 0.0)
    normals = np.tile(np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]), (n, 1, 1))
    offsets = np.tile(np.array([0.1, half_width_m, 0.1, half_width_m]), (n, 1))
    return ComProblem(
        time_s=time,
        height_m=np.full(n, HEIGHT),
        height_acceleration_m_s2=np.zeros(n),
        reference_xy_m=reference,
        weight=weight,
        normals=normals,
        offsets_m=offsets,
        edge_count=np.full(n, 4),
        start=np.zeros((2, 3)),
        end=np.zeros((2, 3)),
        jerk_weight=1e-6,
    )


def _osqp(problem: ComProblem) -> np.ndarray:
    """The same QP by OSQP (casadi.conic), variables [x_0, u_0, …, x_N] interleaved; returns the ZMP."""
    n = problem.knots - 1
    dt = np.diff(problem.time_s)
    trapezoid = np.r_[dt, 0] / 2 + np.r_[0, dt] / 2
    eta = problem.eta_s2
    size = 8 * n + 6
    h = sparse.lil_matrix((size, size))
    g = np.zeros(size)
    a_rows, lower, upper = [], [], []
    a, b = transition(dt)

    def x(k: int, axis: int, i: int) -> int:
        return 8 * k + 3 * axis + i

    for k in range(n + 1):
        w = problem.weight[k] * trapezoid[k]
        for axis in range(2):
            c = np.zeros(size)
            c[x(k, axis, 0)], c[x(k, axis, 2)] = 1.0, -eta[k]
            idx = [x(k, axis, 0), x(k, axis, 2)]
            h[np.ix_(idx, idx)] += w * np.outer(c[idx], c[idx])
            g -= w * c * problem.reference_xy_m[k, axis]
        for e in range(4):
            row = np.zeros(size)
            for axis in range(2):
                row[x(k, axis, 0)] += problem.normals[k, e, axis]
                row[x(k, axis, 2)] -= eta[k] * problem.normals[k, e, axis]
            a_rows.append(row)
            lower.append(-np.inf)
            upper.append(problem.offsets_m[k, e])
        if k < n:
            for axis in range(2):
                h[8 * k + 6 + axis, 8 * k + 6 + axis] += problem.jerk_weight * dt[k]
                for i in range(3):
                    row = np.zeros(size)
                    for j in range(3):
                        row[x(k, axis, j)] = a[k, i, j]
                    row[8 * k + 6 + axis] = b[k, i]
                    row[x(k + 1, axis, i)] = -1.0
                    a_rows.append(row)
                    lower.append(0.0)
                    upper.append(0.0)
    for k, state in ((0, problem.start), (n, problem.end)):
        for axis in range(2):
            for i in range(3):
                row = np.zeros(size)
                row[x(k, axis, i)] = 1.0
                a_rows.append(row)
                lower.append(state[axis, i])
                upper.append(state[axis, i])
    hessian = ca.DM(h.toarray())
    constraints = ca.DM(np.array(a_rows))
    solver = ca.conic(
        "osqp",
        "osqp",
        {"h": hessian.sparsity(), "a": constraints.sparsity()},
        {"osqp": {"eps_abs": 1e-10, "eps_rel": 1e-10, "polish": True, "verbose": False, "max_iter": 200000}},
    )
    solution = np.array(solver(h=hessian, g=g, a=constraints, lba=lower, uba=upper)["x"]).ravel()
    states = np.array(
        [[solution[x(k, axis, 0)], solution[x(k, axis, 2)]] for k in range(n + 1) for axis in range(2)]
    )
    c, acceleration = states[:, 0].reshape(n + 1, 2), states[:, 1].reshape(n + 1, 2)
    return c - eta[:, None] * acceleration


def test_active_constraints_match_an_independent_qp_solver() -> None:
    problem = _small_problem(half_width_m=0.06)  # the 0.09 m reference lies outside: edges must act
    plan = plan_com(problem)
    assert plan.active_edges > 0
    zmp = zmp_of_states(plan.state, problem.eta_s2)
    assert zmp[:, 1].max() <= 0.06 + 1e-9
    assert np.abs(zmp - _osqp(problem)).max() < 1e-5


def test_no_com_path_for_an_impossible_timing_is_refused() -> None:
    # the sway must start within 0.04 s while the ZMP may leave the middle by 1 mm only
    problem = _small_problem(half_width_m=0.001, initial_s=0.04)
    impossible = ComProblem(
        **{**problem.__dict__, "weight": np.zeros(problem.knots), "end": np.array([[0, 0, 0], [0.05, 0, 0]])}
    )
    with pytest.raises(PlanningError, match="no CoM path") as caught:
        plan_com(impossible)
    assert caught.value.knot >= 0


def test_planner_grid_has_every_phase_boundary(long_walk) -> None:
    gait, motion = long_walk
    ends = np.cumsum([p.duration_s for p in gait.phases])
    assert np.all(np.min(np.abs(motion.grid.time_s[None, :] - ends[:, None]), axis=1) < 1e-12)
    assert np.diff(motion.grid.time_s).max() <= 0.01 + 1e-12
