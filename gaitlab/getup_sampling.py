"""Sampling-based trajectory optimisation of a get-up directly in MuJoCo (`gaitlab getup-sample`,
docs/getup.md, "Predictive sampling").

The motion is a chain of keyframes `KNOT_S` apart, each a symmetric joint posture (`SYMMETRIC`), moved
between with the eq. (2) cosine profile — exactly what a keyframe file plays, so the result is written
as one (`keyframes_document`). Receding horizon: from the simulated state at the last committed knot,
`samples` perturbations of the next `horizon` knots are rolled out on the servo model
(`runtime.sim.getup_rollout.servo_model`: the runtime's PD law clipped at the motor limits) with
`mujoco.rollout` in one thread; the best is kept, its first knot committed, and the state advanced.
Contact switching (hops, rolls) is whatever MuJoCo does with it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runtime.maths.profile import cosine_profile

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.sim.getup_rollout import ServoModel
    from runtime.sim.getup_run import LyingStart
    from runtime.sim.knot_sim import KnotSim

KNOT_S = 0.3
"""Time between knots [s]."""
SPEED_SHARE = 0.95
"""A knot moves each joint at most this share of its speed limit at the profile's peak (2 Δq / T)."""
SYMMETRIC = ("hip_roll", "hip_pitch", "knee", "ankle_pitch", "shoulder_pitch", "head_pitch")
"""The searched angles of a knot: left and right alike (roll mirrored), the head's pitch alone."""
LIMIT_MARGIN_RAD = 1e-4
"""Knots stay this far inside the joint ranges (their degrees, rounded, stay inside)."""
COST_EVERY = 20
"""The cost is evaluated every this many physics steps."""


@dataclass(frozen=True)
class Layout:
    """Where the searched angles go in the robot's joint vector: joint index → (parameter, sign)."""

    joint_parameter: np.ndarray
    joint_sign: np.ndarray
    low_rad: np.ndarray
    high_rad: np.ndarray

    @classmethod
    def of(cls, robot: Robot) -> Layout:
        parameter = np.full(robot.nq, -1)
        sign = np.zeros(robot.nq)
        for index, name in enumerate(robot.joint_names):
            for p, short in enumerate(SYMMETRIC):
                if name in (f"left_{short}", f"right_{short}", short):
                    parameter[index] = p
                    mirrored = name.startswith("right_") and short.endswith(("roll", "yaw"))
                    sign[index] = -1.0 if mirrored else 1.0
        low, high = np.full(len(SYMMETRIC), -np.inf), np.full(len(SYMMETRIC), np.inf)
        for joint in np.flatnonzero(parameter >= 0):
            j, s = int(parameter[joint]), sign[joint]
            a, b = sorted((s * robot.limits.lower_rad[joint], s * robot.limits.upper_rad[joint]))
            low[j], high[j] = max(low[j], a), min(high[j], b)
        return cls(parameter, sign, low + LIMIT_MARGIN_RAD, high - LIMIT_MARGIN_RAD)

    def joints_rad(self, x: np.ndarray) -> np.ndarray:
        """Joint angles [rad] of parameters `x` (..., len(SYMMETRIC)); unsearched joints 0."""
        full = np.zeros((*x.shape[:-1], len(self.joint_parameter)))
        used = self.joint_parameter >= 0
        full[..., used] = x[..., self.joint_parameter[used]] * self.joint_sign[used]
        return full

    def parameters_of(self, q_rad: np.ndarray) -> np.ndarray:
        """The parameters whose joints are nearest `q_rad` (the left side's, the head's)."""
        x = np.zeros(len(SYMMETRIC))
        for index in reversed(range(len(self.joint_parameter))):
            if self.joint_parameter[index] >= 0:
                x[self.joint_parameter[index]] = q_rad[index] * self.joint_sign[index]
        return np.clip(x, self.low_rad, self.high_rad)


def segment_controls(
    robot: Robot, q_from_rad: np.ndarray, q_to_rad: np.ndarray, duration_s: float
) -> np.ndarray:
    """The servo model's ctrl K_P q_d + K_D q̇_d [N·m] for each physics step of a cosine move
    (steps, nq), PD alone (no feed-forward)."""
    steps = round(duration_s / robot.control_period_s)
    shape, rate = cosine_profile(np.arange(steps) / steps)
    delta = q_to_rad - q_from_rad
    q = q_from_rad + shape[:, None] * delta
    qd = rate[:, None] * delta / duration_s
    return robot.kp_Nm_per_rad * q + robot.kd_Nms_per_rad * qd


def speed_clipped(
    layout: Layout, speed_rad_s: np.ndarray, x_from: np.ndarray, x_to: np.ndarray
) -> np.ndarray:
    """`x_to` moved toward `x_from` so that no joint's cosine move over `KNOT_S` exceeds `SPEED_SHARE` of
    its speed limit (peak 2 Δq / T), and clipped to the joint ranges."""
    x_to = np.clip(x_to, layout.low_rad, layout.high_rad)
    reach = SPEED_SHARE * speed_rad_s * KNOT_S / 2
    return np.clip(x_to, x_from - reach, x_from + reach)


def parameter_speeds_rad_s(robot: Robot, layout: Layout) -> np.ndarray:
    """The slowest joint's speed limit [rad/s] of each parameter."""
    speed = np.full(len(SYMMETRIC), np.inf)
    for index in np.flatnonzero(layout.joint_parameter >= 0):
        p = layout.joint_parameter[index]
        speed[p] = min(speed[p], robot.limits.velocity_rad_s[index])
    return speed


@dataclass(frozen=True)
class Weights:
    """Cost weights, per evaluated step (every `COST_EVERY` physics steps)."""

    height: float = 10.0
    """(standing torso height − torso height)² [m²]."""
    upright: float = 3.0
    """1 − cos(torso tilt)."""
    com_over_feet: float = 10.0
    """|CoM − middle of the feet|² in the ground plane [m²]."""
    posture: float = 0.02
    """|q − standing|² [rad²], weighted by the share of the horizon passed."""
    saturation: float = 0.02
    """Σ over joints of max(|PD asked| / limit − 1, 0)."""
    calm: float = 0.0
    """|torso velocity|² (linear [m/s] and angular [rad/s]): slow, repeatable motions."""
    feet_down: float = 30.0
    """Σ over feet of (foot height above its lying height)² [m²]: feet on the floor."""


class Scorer:
    """Cost of rolled-out states on the servo model (torso height, tilt, CoM over the feet, posture,
    torque asked beyond the limits)."""

    FOOT_FLOOR_M = 0.05
    """A foot origin higher than this above the floor counts as lifted [m]."""

    def __init__(self, sim: KnotSim, weights: Weights) -> None:
        self.sim, self.robot, self.weights = sim, sim.robot, weights

    def cost(self, states: np.ndarray, ctrl: np.ndarray) -> float:
        """Cost of one rollout: `states` (steps, nstate) after each step under `ctrl` (steps, nu)."""
        w, robot, total, n = self.weights, self.robot, 0.0, states.shape[0]
        for k in range(COST_EVERY - 1, n, COST_EVERY):
            f = self.sim.figures(states[k])
            asked = np.abs(ctrl[k] - robot.kp_Nm_per_rad * f.q_rad - robot.kd_Nms_per_rad * f.qd_rad_s)
            total += (
                w.height * (self.sim.standing_height_m - f.height_m) ** 2
                + w.upright * (1.0 - math.cos(f.tilt_rad))
                + w.com_over_feet * f.com_to_feet_m**2
                + w.posture * (k / n) * float(np.sum((f.q_rad - robot.q_standing_rad) ** 2))
                + w.saturation * float(np.sum(np.maximum(asked / robot.limits.torque_Nm - 1.0, 0.0)))
                + w.calm * float(np.sum(f.base_velocity**2))
                + w.feet_down * float(np.sum(np.maximum(f.feet_height_m - self.FOOT_FLOOR_M, 0.0) ** 2))
            )
        return total


@dataclass(frozen=True)
class Knot:
    """One committed knot: its parameters [rad], and the torso's tilt [rad], height [m] and CoM-to-feet
    distance [m] when the simulation reached it."""

    x_rad: np.ndarray
    tilt_rad: float
    height_m: float
    com_to_feet_m: float
    rpy_rad: np.ndarray
    contacts: tuple[str, ...]
    """The links touching the floor there (MuJoCo's contacts)."""


def predictive_sampling(
    robot: Robot,
    model: ServoModel,
    start_states: np.ndarray,
    x_start: np.ndarray,
    knots: int,
    horizon: int,
    samples: int,
    iterations: int,
    sigma_rad: float,
    weights: Weights,
    rng: np.random.Generator,
    report: Callable[[int, Knot, float], None],
    guide: np.ndarray | None = None,
) -> list[Knot]:
    """Commit `knots` knots from `start_states` (poses, nstate; the joints at `x_start`), each the
    first of the best of `samples` perturbed plans of `horizon` knots (`iterations` refinements around
    the best) by their cost summed over the poses; perturbations are around `guide` (knots,
    parameters) at first, then the best plan shifted. The knots reported are the first pose's."""
    from runtime.sim.knot_sim import KnotSim

    layout = Layout.of(robot)
    speeds = parameter_speeds_rad_s(robot, layout)
    sim = KnotSim(robot, model)
    scorer = Scorer(sim, weights)
    guide = np.repeat(x_start[None], knots + horizon, axis=0) if guide is None else guide
    guide = np.vstack([guide, np.repeat(guide[-1:], knots + horizon, axis=0)])
    nominal = guide[:horizon].copy()
    states, x_now = start_states.copy(), x_start.copy()
    poses = states.shape[0]
    committed: list[Knot] = []
    for j in range(knots):
        best_plan, best_cost = nominal, math.inf
        for it in range(iterations):
            center = best_plan if it else nominal
            plans = [center] if it else [center, guide[j : j + horizon]]
            for _ in range(samples - 1):
                plans.append(center + sigma_rad * rng.standard_normal(center.shape))
            plans = [_feasible(layout, speeds, x_now, plan) for plan in plans]
            ctrl = np.array([_plan_controls(robot, layout, x_now, plan) for plan in plans])
            rolled = sim.rollout(np.tile(states, (len(plans), 1)), np.repeat(ctrl, poses, axis=0))
            for i, plan in enumerate(plans):
                value = sum(scorer.cost(rolled[i * poses + p], ctrl[i]) for p in range(poses))
                if value < best_cost:
                    best_plan, best_cost = plan, value
        step = _plan_controls(robot, layout, x_now, best_plan[:1])
        states = sim.rollout(states, np.repeat(step[None], poses, axis=0))[:, -1]
        knot = knot_at(sim, states[0], best_plan[0])
        committed.append(knot)
        report(j, knot, best_cost / poses)
        x_now = best_plan[0]
        nominal = np.vstack([best_plan[1:], guide[j + horizon : j + horizon + 1]])
    return committed


def knot_at(sim: KnotSim, state: np.ndarray, x_rad: np.ndarray) -> Knot:
    """The knot `x_rad` as reached in `state`."""
    f = sim.figures(state)
    return Knot(
        x_rad.copy(), f.tilt_rad, f.height_m, f.com_to_feet_m, _rpy_of_quat(f.quat_wxyz), sim.contacts(state)
    )


def replay(
    robot: Robot, model: ServoModel, start_state: np.ndarray, x_start: np.ndarray, xs_rad: np.ndarray
) -> tuple[Knot, list[Knot]]:
    """Simulate the knots `xs_rad` (knots, parameters) from `start_state`: the start and every knot as reached."""
    from runtime.sim.knot_sim import KnotSim

    layout, sim = Layout.of(robot), KnotSim(robot, model)
    steps = round(KNOT_S / robot.control_period_s)
    states = sim.rollout(start_state, _plan_controls(robot, layout, x_start, xs_rad)[None])[0]
    knots = [knot_at(sim, states[(k + 1) * steps - 1], x) for k, x in enumerate(xs_rad)]
    return knot_at(sim, start_state, x_start), knots


def _rpy_of_quat(quat_wxyz: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw [rad] (ZYX) of a unit quaternion."""
    w, x, y, z = quat_wxyz
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(min(max(2 * (w * y - z * x), -1.0), 1.0))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.array([roll, pitch, yaw])


def _feasible(layout: Layout, speeds: np.ndarray, x_now: np.ndarray, plan: np.ndarray) -> np.ndarray:
    """`plan` (knots, parameters) within the joint ranges and the speed limits from `x_now`."""
    out, previous = np.empty_like(plan), x_now
    for k in range(plan.shape[0]):
        out[k] = speed_clipped(layout, speeds, previous, plan[k])
        previous = out[k]
    return out


def _plan_controls(robot: Robot, layout: Layout, x_now: np.ndarray, plan: np.ndarray) -> np.ndarray:
    """The ctrl of every physics step of `plan` from `x_now` (steps, nu)."""
    parts, previous = [], layout.joints_rad(x_now)
    for x in plan:
        q = layout.joints_rad(x)
        parts.append(segment_controls(robot, previous, q, KNOT_S))
        previous = q
    return np.vstack(parts)


def _signed_tilt_deg(knot: Knot) -> float:
    """The knot's torso tilt [deg] as a pitch: positive when the torso's front faces the floor. Roll and
    pitch of a torso past 90° flip (roll ±180°), and the planned tilt between two such keyframes would
    swing through 90°; a pitch alone keeps the interpolated tilt between the keyframes'."""
    from runtime.maths.rotations import rpy_to_matrix

    forward_z = float(rpy_to_matrix(knot.rpy_rad)[2, 0])
    return math.degrees(knot.tilt_rad) * (1.0 if forward_z <= 0 else -1.0)


def keyframes_document(
    robot: Robot, name: str, starts_from: str, lying: Knot, knots: list[Knot], description: str
) -> dict[str, object]:
    """The keyframe file (as a document) of `knots` after the canonical `lying` one: every joint
    [deg], the torso's roll and pitch [deg] and the contacts as simulated at each knot."""
    layout = Layout.of(robot)

    def frame(index: int, knot: Knot) -> dict[str, object]:
        q_deg = np.degrees(layout.joints_rad(knot.x_rad))
        out: dict[str, object] = {"name": f"knot {index}"}
        if index:
            out["duration_s"] = KNOT_S
        out["joints_deg"] = {n: round(float(a), 3) for n, a in zip(robot.joint_names, q_deg, strict=True)}
        out["torso_rpy_deg"] = [0, round(_signed_tilt_deg(knot), 2), 0]
        out["contacts"] = list(knot.contacts) or list(lying.contacts)
        return out

    return {
        "robot": robot.name,
        "motion": "keyframes",
        "name": name,
        "description": description,
        "starts_from": starts_from,
        "dynamics": "simulated",
        "keyframes": [frame(i, k) for i, k in enumerate([lying, *knots])],
    }


def guide_of(robot: Robot, motion_path: Path) -> np.ndarray:
    """The keyframe file at `motion_path` sampled every `KNOT_S` after its first keyframe, as knot
    parameters (knots, len(SYMMETRIC)) [rad]: the plan the search perturbs first."""
    from gaitlab.motion.load import load_motion
    from gaitlab.motion.sample import sample_motion

    samples = sample_motion(load_motion(motion_path), 1.0 / KNOT_S)
    layout = Layout.of(robot)
    return np.array([layout.parameters_of(q) for q in samples.q_rad[1:]])


@dataclass(frozen=True)
class Search:
    """What `plan_get_up` searches: from where, around which plan, how hard."""

    start: LyingStart
    pose_seeds: tuple[int, ...]
    guide_rad: np.ndarray
    horizon: int = 5
    samples: int = 20
    iterations: int = 2
    sigma_rad: float = 0.2
    weights: Weights = Weights()
    seed: int = 0


def ramped_starts(robot: Robot, model: ServoModel, start: LyingStart, seeds: tuple[int, ...]) -> np.ndarray:
    """The states (poses, nstate) after laying the robot down at `seeds` (`lying_pose`) and ramping its
    joints to the canonical lying posture (all 0) over `GET_UP_RAMP_S`, as the player starts a table."""
    from runtime.sim.getup_rollout import lying_pose
    from runtime.sim.getup_run import GET_UP_RAMP_S
    from runtime.sim.knot_sim import KnotSim

    layout, sim = Layout.of(robot), KnotSim(robot, model)
    starts = []
    for seed in seeds:
        pose = lying_pose(robot, start, seed)
        ramp = segment_controls(robot, pose.q_rad, layout.joints_rad(np.zeros(len(SYMMETRIC))), GET_UP_RAMP_S)
        starts.append(sim.rollout(pose.state, ramp[None])[0, -1])
    return np.array(starts)


def plan_get_up(
    robot: Robot, search: Search, report: Callable[[int, Knot, float], None]
) -> tuple[Knot, list[Knot]]:
    """Lay the robot down at `search.pose_seeds` (`lying_pose`), ramp each to the canonical lying
    posture (all joints 0) as the player would (`GET_UP_RAMP_S`), then `predictive_sampling` one knot
    per guide knot; the first pose's lying knot and committed knots."""
    from runtime.sim.getup_rollout import servo_model
    from runtime.sim.knot_sim import KnotSim

    model = servo_model(robot)
    x0 = np.zeros(len(SYMMETRIC))
    starts = ramped_starts(robot, model, search.start, search.pose_seeds)
    lying = knot_at(KnotSim(robot, model), starts[0], x0)
    knots = predictive_sampling(
        robot,
        model,
        starts,
        x0,
        len(search.guide_rad),
        search.horizon,
        search.samples,
        search.iterations,
        search.sigma_rad,
        search.weights,
        np.random.default_rng(search.seed),
        report,
        guide=search.guide_rad,
    )
    return lying, knots


RISE_DEG = {
    "deep": ((150, 30), (145, 30), (135, 28), (120, 25), (100, 20), (80, 15), (60, 10), (45, 5), (30, 0)),
    "upright": ((120, 5), (110, 8), (100, 10), (80, 10), (60, 8), (45, 5), (30, 0)),
}
"""Quasi-static rises, from a deep squat (torso forward) or a squat with the torso upright: (knee
[deg], torso lean forward [deg]) per knot; the hips and ankles are solved to keep the CoM over the
feet with the soles flat (`rise_path`)."""
RISE_HOLD_KNOTS = 3
"""The standing posture is held this many knots at the end of a rise."""


def balanced_posture(robot: Robot, model: ServoModel, knee_rad: float, lean_rad: float) -> np.ndarray:
    """Knot parameters [rad] with `knee_rad`, the torso leaning `lean_rad` forward when the soles are
    flat, and the hip and ankle pitch that put the CoM over the middle of the feet (least squares
    within the joint ranges); other joints 0."""
    from scipy.optimize import least_squares

    from runtime.sim.knot_sim import KnotSim

    layout, sim = Layout.of(robot), KnotSim(robot, model)
    hip, knee, ankle = (SYMMETRIC.index(n) for n in ("hip_pitch", "knee", "ankle_pitch"))

    def posture(v: np.ndarray) -> np.ndarray:
        x = np.zeros(len(SYMMETRIC))
        x[hip], x[knee], x[ankle] = v[0], knee_rad, v[1]
        return x

    def residual(v: np.ndarray) -> list[float]:
        com, pitch = sim.com_on_flat_soles(layout.joints_rad(posture(v)))
        return [com[0] / 0.01, (pitch - lean_rad) / 0.2]

    bounds = ([layout.low_rad[hip], layout.low_rad[ankle]], [layout.high_rad[hip], layout.high_rad[ankle]])
    found = least_squares(residual, [-1.0, -0.6], bounds=bounds)
    return posture(found.x)


def rise_path(
    robot: Robot, model: ServoModel, rise_deg: tuple[tuple[float, float], ...], hold: int = 0
) -> np.ndarray:
    """The knots of a quasi-static rise (`rise_deg`: (knee, lean) [deg] per knot, the first held
    `hold` more knots), then the standing posture held `RISE_HOLD_KNOTS` knots (knots,
    len(SYMMETRIC)) [rad]."""
    layout = Layout.of(robot)
    steps = [rise_deg[0]] * hold + list(rise_deg)
    rise = [balanced_posture(robot, model, math.radians(knee), math.radians(lean)) for knee, lean in steps]
    standing = layout.parameters_of(robot.q_standing_rad)
    return np.array([*rise, *[standing] * (1 + RISE_HOLD_KNOTS)])


STOOD_TILT_RAD = 0.35
"""`refine` counts a pose standing when its torso ends within this of vertical..."""
STOOD_HEIGHT_SHARE = 0.9
"""...and at least this share of the standing torso height up."""


def whole_motion_cost(
    sim: KnotSim, starts: np.ndarray, x_start: np.ndarray, xs_rad: np.ndarray
) -> tuple[float, int]:
    """The knots `xs_rad` played open loop to their end from every state of `starts`: the cost (per
    pose 5 when it does not stand, plus its final tilt [rad] and torso height error [m], plus their mean
    over the knots: how long it stayed up) and how many stood."""
    robot = sim.robot
    ctrl = _plan_controls(robot, Layout.of(robot), x_start, xs_rad)
    rolled = sim.rollout(starts, np.repeat(ctrl[None], len(starts), axis=0))
    total, stood = 0.0, 0
    knot_steps = round(KNOT_S / robot.control_period_s)
    for states in rolled:
        for k in range(knot_steps - 1, len(states), knot_steps):
            f = sim.figures(states[k])
            total += (f.tilt_rad + abs(sim.standing_height_m - f.height_m)) / len(xs_rad)
        up = f.tilt_rad < STOOD_TILT_RAD and f.height_m > STOOD_HEIGHT_SHARE * sim.standing_height_m
        stood += up
        total += (0.0 if up else 5.0) + f.tilt_rad + abs(sim.standing_height_m - f.height_m)
    return total, stood


def refine(
    robot: Robot,
    model: ServoModel,
    starts: np.ndarray,
    x_start: np.ndarray,
    xs_rad: np.ndarray,
    knots: slice,
    rounds: int,
    population: int,
    sigma_rad: float,
    rng: np.random.Generator,
    report: Callable[[int, float, int], None],
) -> np.ndarray:
    """Cross-entropy search of the `knots` of `xs_rad` (the others fixed) by `whole_motion_cost` from
    `starts`: the best knots found (all of them, within the ranges and speed limits)."""
    from runtime.sim.knot_sim import KnotSim

    layout = Layout.of(robot)
    speeds = parameter_speeds_rad_s(robot, layout)
    sim = KnotSim(robot, model)
    best_xs = _feasible(layout, speeds, x_start, xs_rad)
    best, stood = whole_motion_cost(sim, starts, x_start, best_xs)
    report(0, best, stood)
    mean, spread = best_xs[knots].copy(), np.full_like(best_xs[knots], sigma_rad)
    for r in range(1, rounds + 1):
        found = []
        for _ in range(population):
            xs = best_xs.copy()
            xs[knots] = mean + spread * rng.standard_normal(mean.shape)
            xs = _feasible(layout, speeds, x_start, xs)
            cost, up = whole_motion_cost(sim, starts, x_start, xs)
            found.append((cost, xs))
            if cost < best:
                best, stood, best_xs = cost, up, xs
        found.sort(key=lambda pair: pair[0])
        elite = np.array([xs[knots] for _, xs in found[: max(population // 4, 1)]])
        mean = elite.mean(axis=0)
        spread = np.maximum(0.5 * elite.std(axis=0) + 0.5 * spread, 0.1 * sigma_rad)
        report(r, best, stood)
    return best_xs
