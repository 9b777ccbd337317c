"""Play joint tables on a backend and report what the robot did (`gaitlab play`)."""

from __future__ import annotations

import numpy as np

from runtime.backend import Backend
from runtime.balance.loop import BalanceLoop
from runtime.joint_control import GravitySource
from runtime.player import SATURATION_RATIO, GroundTruth, PlaybackResult, Player
from runtime.robot.model import Robot
from runtime.table import JointTable

SHOWN_JOINTS = 6
"""Joints named in the saturation line of `format_result`, worst first."""


def planned_displacement(tables: list[JointTable]) -> tuple[float, float, float]:
    """Net (dx [m], dy [m], dyaw [rad]) of the sequence, each table's displacement composed in turn."""
    x = y = yaw = 0.0
    for table in tables:
        d = table.metadata["net_displacement"]
        x += np.cos(yaw) * d["dx_m"] - np.sin(yaw) * d["dy_m"]
        y += np.sin(yaw) * d["dx_m"] + np.cos(yaw) * d["dy_m"]
        yaw += d["dyaw_rad"]
    return x, y, yaw


def play_on(
    robot: Robot,
    backend: Backend,
    tables: list[JointTable],
    duration_s: float | None,
    gravity: GravitySource = GravitySource.TABLE,
    ground_truth: GroundTruth | None = None,
    stabilizer: bool = False,
) -> PlaybackResult:
    """Play on any backend; `ground_truth()` (a simulation's) gives the base and sole positions;
    `stabilizer` closes the balance loop (robot.yaml's `stabilizer` section; the tables must carry
    the inverse-dynamics feed-forward)."""
    balance = BalanceLoop.of(robot) if stabilizer else None
    return Player(robot, backend, gravity, balance).play(tables, duration_s, ground_truth=ground_truth)


def _saturation(result: PlaybackResult, joint_names: list[str]) -> str:
    """The joints that spent samples at the torque limit, worst first, with their shares."""
    share = result.torque_saturation_share
    worst = [i for i in np.argsort(-share, kind="stable") if share[i] > 0]
    if not worst:
        return "no joint in any sample"
    shown = ", ".join(f"{joint_names[i]} {100 * share[i]:.1f} %" for i in worst[:SHOWN_JOINTS])
    more = f" (+{len(worst) - SHOWN_JOINTS} more)" if len(worst) > SHOWN_JOINTS else ""
    return f"{shown}{more} of the samples"


def format_result(result: PlaybackResult, tables: list[JointTable]) -> str:
    """The figures a robot engineer reads after a run."""
    joint_names = list(tables[0].metadata["joint_names"])
    dx, dy, dyaw = planned_displacement(tables)
    lines = [f"played {len(tables)} table(s): {', '.join(t.metadata['gait'] for t in tables)}"]
    lines.append(
        f"  duration           {result.duration_s:.2f} s simulated, {result.real_time_factor:.1f}x real time"
    )
    if result.displacement_xy_m is not None:
        got = result.displacement_xy_m
        lines.append(
            f"  distance walked    {result.distance_m:.3f} m  (dx {got[0]:+.3f}, dy {got[1]:+.3f}; planned {dx:+.3f}, {dy:+.3f})"
        )
    lines.append(
        f"  heading change     {np.degrees(result.heading_change_rad):+.1f} deg (planned {np.degrees(dyaw):+.1f})"
    )
    lines.append(
        f"  tracking error     {np.degrees(result.tracking_rms_rad):.3f} deg RMS over the leg joints"
    )
    lines.append(
        f"  torque peak        {100 * result.torque_peak_ratio:.0f} % of the limit ({result.torque_peak_joint})"
    )
    lines.append(f"  torque ≥ {100 * SATURATION_RATIO:.0f} %       {_saturation(result, joint_names)}")
    if result.max_slip_m is not None:
        lines.append(f"  foot slip          {1000 * result.max_slip_m:.1f} mm worst per contact")
    lines.append(f"  falls              {'FELL' if result.fell else 'none'}")
    for warning in result.balance_warnings:
        lines.append(f"  stabilizer         {warning}")
    for event in result.safety_events:
        lines.append(f"  safety             {event.state.value} at t = {event.time_s:.3f} s: {event.detail}")
    return "\n".join(lines)
