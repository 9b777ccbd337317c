"""The checks of a `dynamics: simulated` keyframe motion (docs/getup.md, "Dynamic get-ups"): a hop or
a throw is carried by contacts that come and go, which the quasi-static contact model cannot judge.

The motion's table (PD alone) is played in MuJoCo on the servo model (`runtime.sim.getup_rollout`: the
runtime's PD law limited to the motor torques) from the lying poses `POSE_SEEDS` of its start, as the
on-board sequence would start it (its ramp from the lying joints). The torque check is MuJoCo's inverse
dynamics of the simulated motion with the contacts it makes (`runtime.sim.knot_sim.KnotSim.inverse_dynamics_Nm`:
`mj_inverse` on each state and the acceleration to the next), so the joint forces are those
that moved the simulation from one step to the next, constraint (contact, friction, joint-limit) and
passive forces separated out; the floating base's six rows are what the contacts left unexplained. The
get-up check asks that the motion stands from every pose without tripping the fall watch.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from gaitlab.checks.result import CheckResult, Status, Where, worst_ratio

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.table import JointTable

POSE_SEEDS = (0, 1, 2, 3)
"""`lay_down` seeds of the lying poses a simulated motion is played from."""
MAX_BASE_RESIDUAL_SHARE = 0.01
"""The floating base's inverse-dynamics force may be at most this share of the weight: the contacts
explain the motion. It is exact (1e-11) but at the steps where a contact appears and MuJoCo's forward
solver stops at its own tolerance (measured up to 6e-4 of the weight)."""
INVERSE_TOLERANCE_NM = 0.05
"""How far the joint forces of `inverse_dynamics_Nm` may differ from those that moved the simulation
[N·m] where the forward solver stops at its tolerance (`tests/runtime/test_knot_sim_inverse.py`; up to
0.025 N·m measured on a get-up table); the torque check allows a motor this over its limit."""


def simulated_checks(robot: Robot, table: JointTable, starts_from: str) -> list[CheckResult]:
    """`joint_torque` (mj_inverse of the simulated motion / motor limit), `base_residual` and
    `simulated_get_up` of a simulated motion's `table` played from `POSE_SEEDS`."""
    from runtime.sim.getup_rollout import controls, lying_pose, rollouts, servo_model
    from runtime.sim.getup_run import LyingStart
    from runtime.sim.knot_sim import KnotSim

    start = LyingStart.LEFT_SIDE if starts_from == "side" else LyingStart[starts_from.upper()]
    model = servo_model(robot)
    sim = KnotSim(robot, model)
    candidates: list[tuple[float, np.ndarray, int, int]] = []
    residual, fallen = 0.0, []
    for seed in POSE_SEEDS:
        pose = lying_pose(robot, start, seed)
        reference, ctrl = controls(robot, table, pose.q_rad)
        rolled = sim.rollout(pose.state, ctrl[None])[0]
        tau, base = sim.inverse_dynamics_Nm(np.vstack([pose.state[None], rolled]), ctrl)
        ratio = _torque_ratio(tau, robot.limits.torque_Nm)
        candidates.append((float(ratio.max()), tau, seed, reference.ramp_rows))
        residual = max(residual, float(np.max(np.linalg.norm(base[:, :3], axis=1))) / sim.weight_N)
        outcome = rollouts(robot, model, table, [pose])[0]
        if not outcome.stood:
            why = f"fell at {outcome.fell_at_s:.2f} s" if outcome.fell_at_s is not None else "not upright"
            fallen.append(f"pose {seed}: {why} (tilt {math.degrees(outcome.final_tilt_rad):.0f} deg)")
    _, tau, seed, ramp = max(candidates, key=lambda candidate: candidate[0])  # the first of equal ones
    period = robot.control_period_s

    def where(k: int, detail: str) -> Where:
        return Where(max(k - ramp, 0) * period, 0, f"lying pose {seed}", detail)

    stood = len(POSE_SEEDS) - len(fallen)
    return [
        worst_ratio(
            "joint_torque",
            _torque_ratio(tau, robot.limits.torque_Nm),
            tau,
            robot.limits.torque_Nm,
            "N·m",
            "mj_inverse of the motion simulated from lying poses (MuJoCo's contacts) / motor torque limit",
            robot.joint_names,
            where,
        ),
        CheckResult(
            "base_residual",
            Status.PASS if residual <= MAX_BASE_RESIDUAL_SHARE else Status.FAIL,
            residual,
            MAX_BASE_RESIDUAL_SHARE,
            "ratio",
            Where(0.0, 0, "simulated", ""),
            "floating-base force of mj_inverse / weight (the contacts explain the motion)",
        ),
        CheckResult(
            "simulated_get_up",
            Status.PASS if not fallen else Status.FAIL,
            float(len(fallen)),
            0.0,
            "poses",
            Where(0.0, 0, f"{stood} of {len(POSE_SEEDS)} lying poses stood", "; ".join(fallen)),
            "lying poses from which the table does not stand (fall watch, upright at the end)",
        ),
    ]


def _torque_ratio(tau_Nm: np.ndarray, limit_Nm: np.ndarray) -> np.ndarray:
    """|τ| / motor limit, τ within `INVERSE_TOLERANCE_NM` of the limit counted as at it."""
    return np.maximum(np.abs(tau_Nm) - INVERSE_TOLERANCE_NM, 0.0) / limit_Nm
