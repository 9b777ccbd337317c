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
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from runtime.maths.profile import cosine_profile
from runtime.sim.getup_rollout import STATE_SPEC

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.sim.getup_rollout import ServoModel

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
        for index in np.flatnonzero(parameter >= 0):
            p, s = parameter[index], sign[index]
            a, b = sorted((s * robot.limits.lower_rad[index], s * robot.limits.upper_rad[index]))
            low[p], high[p] = max(low[p], a), min(high[p], b)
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
    feet_down: float = 30.0
    """Σ over feet of (foot height above its lying height)² [m²]: feet on the floor."""


class Scorer:
    """Cost of rolled-out states on the servo model (torso height, tilt, CoM over the feet, posture,
    torque asked beyond the limits)."""

    def __init__(self, robot: Robot, model: ServoModel, weights: Weights) -> None:
        self.robot, self.model, self.weights = robot, model, weights
        self.data = mujoco.MjData(model)
        self.joint_q = np.array([int(model.joint(n).qposadr[0]) for n in robot.joint_names])
        self.joint_v = np.array([int(model.joint(n).dofadr[0]) for n in robot.joint_names])
        self.base = int(model.joint("floating_base").qposadr[0])
        self.torso = model.body("torso").id
        self.feet = [model.body("left_foot").id, model.body("right_foot").id]
        self.mass = model.body_mass / model.body_mass.sum()
        self.standing_height_m = self._standing_height_m()
        self.foot_floor_m = 0.05

    def _standing_height_m(self) -> float:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.joint_q] = self.robot.q_standing_rad
        mujoco.mj_kinematics(self.model, self.data)
        lowest = min(self.data.xpos[f][2] for f in self.feet)
        return float(self.data.xpos[self.torso][2] - lowest)

    def figures(self, state: np.ndarray) -> tuple[float, float, float, np.ndarray]:
        """Torso height [m], tilt [rad], CoM-to-feet distance in the ground plane [m], joints [rad]."""
        mujoco.mj_setState(self.model, self.data, state, STATE_SPEC)
        mujoco.mj_kinematics(self.model, self.data)
        x, y = self.data.qpos[self.base + 4], self.data.qpos[self.base + 5]
        tilt = math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0))
        com = self.mass @ self.data.xipos
        feet = 0.5 * (self.data.xpos[self.feet[0]] + self.data.xpos[self.feet[1]])
        return (
            float(self.data.xpos[self.torso][2]),
            tilt,
            float(np.hypot(*(com[:2] - feet[:2]))),
            self.data.qpos[self.joint_q].copy(),
        )

    def contacts(self) -> tuple[str, ...]:
        """The bodies touching the floor in the state last given to `figures`."""
        mujoco.mj_forward(self.model, self.data)
        bodies = set()
        for contact in self.data.contact[: self.data.ncon]:
            for geom in (contact.geom1, contact.geom2):
                body = int(self.model.geom_bodyid[geom])
                if body:
                    bodies.add(self.model.body(body).name)
        return tuple(sorted(bodies))

    def cost(self, states: np.ndarray, ctrl: np.ndarray) -> float:
        """Cost of one rollout: `states` (steps, nstate) after each step under `ctrl` (steps, nu)."""
        w, total, n = self.weights, 0.0, states.shape[0]
        for k in range(COST_EVERY - 1, n, COST_EVERY):
            height, tilt, com_m, q = self.figures(states[k])
            qd = self.data.qvel[self.joint_v]
            asked = np.abs(ctrl[k] - self.robot.kp_Nm_per_rad * q - self.robot.kd_Nms_per_rad * qd)
            total += (
                w.height * (self.standing_height_m - height) ** 2
                + w.upright * (1.0 - math.cos(tilt))
                + w.com_over_feet * com_m**2
                + w.posture * (k / n) * float(np.sum((q - self.robot.q_standing_rad) ** 2))
                + w.saturation * float(np.sum(np.maximum(asked / self.robot.limits.torque_Nm - 1.0, 0.0)))
                + w.feet_down
                * sum(max(self.data.xpos[f][2] - self.foot_floor_m, 0.0) ** 2 for f in self.feet)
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
    layout = Layout.of(robot)
    speeds = parameter_speeds_rad_s(robot, layout)
    scorer = Scorer(robot, model, weights)
    data = mujoco.MjData(model)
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
            rolled, _ = mj_rollout.rollout(
                model, data, np.tile(states, (len(plans), 1)), np.repeat(ctrl, poses, axis=0)
            )
            for i, plan in enumerate(plans):
                value = sum(scorer.cost(rolled[i * poses + p], ctrl[i]) for p in range(poses))
                if value < best_cost:
                    best_plan, best_cost = plan, value
        step = _plan_controls(robot, layout, x_now, best_plan[:1])
        moved, _ = mj_rollout.rollout(model, data, states, np.repeat(step[None], poses, axis=0))
        states = moved[:, -1]
        knot = knot_at(scorer, states[0], best_plan[0])
        committed.append(knot)
        report(j, knot, best_cost / poses)
        x_now = best_plan[0]
        nominal = np.vstack([best_plan[1:], guide[j + horizon : j + horizon + 1]])
    return committed


def knot_at(scorer: Scorer, state: np.ndarray, x_rad: np.ndarray) -> Knot:
    """The knot `x_rad` as reached in `state`."""
    height, tilt, com_m, _ = scorer.figures(state)
    quat = scorer.data.qpos[scorer.base + 3 : scorer.base + 7]
    return Knot(x_rad.copy(), tilt, height, com_m, _rpy_of_quat(quat), scorer.contacts())


def _advance(
    scorer: Scorer,
    layout: Layout,
    data: mujoco.MjData,
    state: np.ndarray,
    x_now: np.ndarray,
    x_next: np.ndarray,
) -> tuple[np.ndarray, Knot]:
    """Simulate one knot's move from `state` (the joints at `x_now`) to `x_next`: the new state, the knot."""
    ctrl = _plan_controls(scorer.robot, layout, x_now, x_next[None])
    states, _ = mj_rollout.rollout(scorer.model, data, state, ctrl[None])
    return states[0, -1], knot_at(scorer, states[0, -1], x_next)


def replay(
    robot: Robot, model: ServoModel, start_state: np.ndarray, x_start: np.ndarray, xs_rad: np.ndarray
) -> tuple[Knot, list[Knot]]:
    """Simulate the knots `xs_rad` (knots, parameters) from `start_state`: the start and every knot as reached."""
    layout, scorer = Layout.of(robot), Scorer(robot, model, Weights())
    data = mujoco.MjData(model)
    start = knot_at(scorer, start_state, x_start)
    state, x_now, knots = start_state, x_start, []
    for x in xs_rad:
        state, knot = _advance(scorer, layout, data, state, x_now, x)
        knots.append(knot)
        x_now = x
    return start, knots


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
        roll, pitch, _ = np.degrees(knot.rpy_rad)
        out["torso_rpy_deg"] = [round(float(roll), 2), round(float(pitch), 2), 0]
        out["contacts"] = list(knot.contacts) or list(lying.contacts)
        return out

    return {
        "robot": robot.name,
        "motion": "keyframes",
        "name": name,
        "description": description,
        "starts_from": starts_from,
        "keyframes": [frame(i, k) for i, k in enumerate([lying, *knots])],
    }
