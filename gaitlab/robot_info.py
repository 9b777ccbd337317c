"""`gaitlab robot info`: the summary of a robot a designer checks first."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from gaitlab.errors import GaitlabError
from gaitlab.model.support_polygon import Margin, convex_hull, signed_distance
from runtime.robot.model import Robot, floor_placement_of_base
from runtime.robot.shapes import visual_extent_z_m
from runtime.robot.side import SIDES


@dataclass(frozen=True)
class StandingSummary:
    """The standing posture on the floor: CoM [m] and its place in the support polygon."""

    position_com_in_world_m: np.ndarray
    support_polygon_xy_m: np.ndarray
    margin: Margin


def total_mass_kg(robot: Robot) -> float:
    return float(sum(inertia.mass for inertia in robot.pinocchio_fixed_base.inertias))


def standing_height_m(robot: Robot) -> float:
    """Height of the highest visual geometry above the lowest sole at q = 0 (legs straight) [m].

    Meshes are read (`runtime.robot.shapes.visual_extent_z_m`); a missing mesh is an `InputError`
    naming link and paths, a URDF without visuals a `GaitlabError`: never an infinite or wrong height."""
    model = robot.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    try:
        _, top = visual_extent_z_m(robot.tree, robot.mesh_folders)
    except ValueError as error:
        raise GaitlabError(str(error)) from None
    sole_z = min(data.oMf[model.getFrameId(robot.sole_frame(side))].translation[2] for side in SIDES)
    return float(top - sole_z)


def standing_summary(robot: Robot) -> StandingSummary:
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q = robot.to_pinocchio(robot.q_standing_rad)
    base = floor_placement_of_base(robot, robot.q_standing_rad)
    pin.framesForwardKinematics(model, data, q)
    com = base.act(robot.position_com_in_base_m(robot.q_standing_rad))
    corners: list[np.ndarray] = []
    for side in SIDES:
        sole = base * data.oMf[model.getFrameId(robot.sole_frame(side))]
        corners.extend(sole.act(c) for c in robot.contact_corners_in_sole_m(side))
    polygon = convex_hull(np.array(corners)[:, :2])
    return StandingSummary(com, polygon, signed_distance(polygon, com[:2]))


def format_robot_info(robot: Robot) -> str:
    """Multi-line text: mass, height, DoF, joint limits, standing CoM and margin."""
    standing = standing_summary(robot)
    com = standing.position_com_in_world_m
    lines = [
        f"robot      {robot.name}   ({robot.folder})",
        f"model hash {robot.model_hash[:16]}",
        f"mass       {total_mass_kg(robot):.3f} kg",
        f"height     {standing_height_m(robot):.3f} m (legs straight)",
        f"DoF        {robot.nq} actuated ({len(robot.leg_joint_names)} leg) + 6 floating base",
        "",
        f"{'joint':22s} {'lower':>8s} {'upper':>8s} {'torque':>8s} {'cont.':>7s} {'speed':>7s} {'armature':>9s} "
        f"{'kp':>8s} {'kd':>7s}  limits",
        f"{'':22s} {'[deg]':>8s} {'[deg]':>8s} {'[N·m]':>8s} {'[N·m]':>7s} {'[rad/s]':>7s} {'[kg·m²]':>9s} "
        f"{'[N·m/rad]':>8s} {'[N·m·s]':>7s}  from",
    ]
    limits = robot.limits
    for i, name in enumerate(robot.joint_names):
        lines.append(
            f"{name:22s} {np.degrees(limits.lower_rad[i]):8.1f} {np.degrees(limits.upper_rad[i]):8.1f} "
            f"{limits.torque_Nm[i]:8.2f} {limits.continuous_torque_Nm[i]:7.2f} {limits.velocity_rad_s[i]:7.2f} "
            f"{robot.armature_kgm2[i]:9.4f} {robot.kp_Nm_per_rad[i]:8.4g} {robot.kd_Nms_per_rad[i]:7.4g}  "
            f"{'motor data' if robot.limit_source[i] == 'motor' else 'URDF effort, velocity'}"
        )
    margin = standing.margin
    lines += [
        "",
        "standing posture (origin between the soles, on the floor):",
        f"  CoM                ({com[0]:+.4f}, {com[1]:+.4f}, {com[2]:.4f}) m",
        f"  support polygon    {len(standing.support_polygon_xy_m)} vertices, "
        f"x {standing.support_polygon_xy_m[:, 0].min():+.3f}..{standing.support_polygon_xy_m[:, 0].max():+.3f} m, "
        f"y {standing.support_polygon_xy_m[:, 1].min():+.3f}..{standing.support_polygon_xy_m[:, 1].max():+.3f} m",
        f"  static margin      {margin.distance_m * 1000:.1f} mm to edge {margin.edge_index} "
        f"(required {robot.required_static_margin_m * 1000:.1f} mm)",
    ]
    if robot.resolved.gain_designs:
        lines.append(
            f"  gains              default rule (docs/robots.md) for {len(robot.resolved.gain_designs)} joints"
        )
    lines += [f"warning: {w}" for w in robot.warnings]
    return "\n".join(lines)
