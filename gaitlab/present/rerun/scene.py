"""What a gait recording shows, in the gait's world frame, computed without rerun (numpy, pinocchio).

A `GaitScene` comes from a phase file's analysis (`GaitScene.of_analysis`) or from an exported joint
table (`GaitScene.of_table`), so both give the same picture: the robot's joint angles and base
(torso) pose, the CoM and its ground projection, the ZMP, the support polygon of every phase, the
margin as a segment from the CoM projection to the nearest polygon edge, the swing-foot paths and
the footprints. `gaitlab.present.rerun.gait` turns a scene into a rerun recording.

World frame: the gait's own (origin on the ground midway between the soles at the start, x forward,
z up). Lengths [m], angles [rad], times [s], torques [N·m].
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gaitlab.model.support_polygon import convex_hull
from runtime.robot.model import Robot
from runtime.robot.side import SIDES, Side
from runtime.table import JointTable

if TYPE_CHECKING:
    from gaitlab.analysis import GaitAnalysis


@dataclass(frozen=True)
class PhaseInfo:
    """One phase of a gait: name, kind, stance foot, start time [s], duration [s]."""

    name: str
    kind: str
    stance: str
    start_s: float
    duration_s: float

    @property
    def label(self) -> str:
        kind = self.kind.replace("_", " ")
        return f"{self.name} ({'' if kind == self.name else kind + ', '}stance {self.stance})"


@dataclass(frozen=True)
class GaitScene:
    """A gait's samples in the world frame; arrays have one row per sample, joints in robot order."""

    gait: str
    robot: Robot
    phases: tuple[PhaseInfo, ...]
    required_static_margin_m: float
    duration_s: float
    time_s: np.ndarray
    phase_index: np.ndarray
    stance_is_left: np.ndarray
    contact_left: np.ndarray
    contact_right: np.ndarray
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    tau_gravity_Nm: np.ndarray
    alpha: np.ndarray
    """Gravity-compensation blend α = d_L/(d_L + d_R) (1 with the CoM over the right foot)."""
    position_com_in_world_m: np.ndarray
    """(n, 3) whole-body CoM [m]."""
    position_zmp_in_world_m: np.ndarray
    """(n, 2) ZMP on the ground [m]."""
    static_margin_m: np.ndarray
    """(n,) half-plane margin of the CoM projection inside its phase's polygon [m] (as the checks)."""
    zmp_margin_m: np.ndarray
    transform_left_sole_to_world: np.ndarray
    transform_right_sole_to_world: np.ndarray
    polygons_in_world_m: tuple[np.ndarray | None, ...]
    """Per phase, the support polygon's vertices (k, 2) counter-clockwise [m]; None for a phase without samples."""

    def __len__(self) -> int:
        return len(self.time_s)

    # ---- construction ---------------------------------------------------------------------
    @classmethod
    def of_analysis(cls, analysis: GaitAnalysis) -> GaitScene:
        """The scene of an analysed phase file (polygons exactly as the checker uses them)."""
        gait, trajectory = analysis.gait, analysis.trajectory
        starts = np.concatenate([[0.0], np.cumsum([p.duration_s for p in gait.phases])[:-1]])
        phases = tuple(
            PhaseInfo(p.name, p.kind.value, p.stance.value, float(start), p.duration_s)
            for p, start in zip(gait.phases, starts, strict=True)
        )
        polygons: list[np.ndarray | None] = []
        first = _first_rows(trajectory.phase_index, len(phases))
        for polygon, row in zip(analysis.polygons, first, strict=True):
            if row is None:
                polygons.append(None)
                continue
            pose = trajectory.transform_stance_to_world[row]
            polygons.append(polygon.vertices_xy_m @ pose[:2, :2].T + pose[:2, 3])
        return cls(
            gait=gait.name,
            robot=analysis.robot,
            phases=phases,
            required_static_margin_m=gait.required_static_margin_m,
            duration_s=gait.duration_s,
            time_s=trajectory.time_s,
            phase_index=trajectory.phase_index,
            stance_is_left=trajectory.stance_is_left,
            contact_left=trajectory.contact_left,
            contact_right=trajectory.contact_right,
            q_rad=analysis.ik.q_rad,
            qd_rad_s=analysis.ik.qd_rad_s,
            tau_gravity_Nm=analysis.tau_gravity_Nm,
            alpha=analysis.alpha,
            position_com_in_world_m=analysis.to_world(analysis.position_com_in_stance_m),
            position_zmp_in_world_m=analysis.to_world(analysis.position_zmp_in_stance_m),
            static_margin_m=analysis.static_margin.margin_m,
            zmp_margin_m=analysis.zmp_margin.margin_m,
            transform_left_sole_to_world=trajectory.transform_left_sole_to_world,
            transform_right_sole_to_world=trajectory.transform_right_sole_to_world,
            polygons_in_world_m=tuple(polygons),
        )

    @classmethod
    def of_table(cls, table: JointTable, robot: Robot) -> GaitScene:
        """The scene of an exported table; polygons are rebuilt from the contact flags and sole poses
        (the convex hull of the contact corners of the feet on the ground at each phase's start)."""
        if tuple(table.joint_names) != robot.joint_names:
            raise ValueError(
                f"the table's joints {table.joint_names} are not {robot.name}'s {robot.joint_names}"
            )
        a = table.arrays
        meta = table.metadata
        phases = tuple(
            PhaseInfo(p["name"], p["kind"], p["stance"], float(p["start_s"]), float(p["duration_s"]))
            for p in meta["phases"]
        )
        contact = {"left": a["contact_left"], "right": a["contact_right"]}
        soles = {"left": a["transform_left_sole_to_world"], "right": a["transform_right_sole_to_world"]}
        polygons: list[np.ndarray | None] = []
        for row in _first_rows(a["phase_index"], len(phases)):
            if row is None:
                polygons.append(None)
                continue
            points = [
                _corners_in_world(robot, side, soles[side][row])[:, :2]
                for side in SIDES
                if contact[side][row]
            ]
            polygons.append(convex_hull(np.vstack(points)))
        return cls(
            gait=str(meta["gait"]),
            robot=robot,
            phases=phases,
            required_static_margin_m=float(meta.get("required_static_margin_m", 0.0)),
            duration_s=float(meta["duration_s"]),
            time_s=a["time_s"],
            phase_index=a["phase_index"],
            stance_is_left=a["stance_is_left"],
            contact_left=a["contact_left"],
            contact_right=a["contact_right"],
            q_rad=a["q_desired_rad"],
            qd_rad_s=a["qd_desired_rad_s"],
            tau_gravity_Nm=a["tau_gravity_Nm"],
            alpha=a["alpha"],
            position_com_in_world_m=a["position_com_in_world_m"],
            position_zmp_in_world_m=a["position_zmp_in_world_m"],
            static_margin_m=a["static_margin_m"],
            zmp_margin_m=a["zmp_margin_m"],
            transform_left_sole_to_world=a["transform_left_sole_to_world"],
            transform_right_sole_to_world=a["transform_right_sole_to_world"],
            polygons_in_world_m=tuple(polygons),
        )

    # ---- derived geometry -----------------------------------------------------------------
    def sole_to_world(self, side: str) -> np.ndarray:
        """(n, 4, 4) pose of a sole frame in the world."""
        return self.transform_left_sole_to_world if side == "left" else self.transform_right_sole_to_world

    def contact(self, side: str) -> np.ndarray:
        """(n,) whether foot `side` is on the ground."""
        return self.contact_left if side == "left" else self.contact_right

    @cached_property
    def transform_torso_to_world(self) -> np.ndarray:
        """(n, 4, 4) pose of the base link (torso) in the world: the stance sole's world pose composed
        with the inverse of the sole's placement in the torso frame (pinocchio forward kinematics of
        the fixed-base model at q)."""
        return torso_to_world(
            self.robot,
            self.q_rad,
            self.stance_is_left,
            self.sole_to_world("left"),
            self.sole_to_world("right"),
        )

    @cached_property
    def nearest_edge_point_m(self) -> np.ndarray:
        """(n, 2) point of the sample's support polygon boundary nearest to the CoM projection [m]."""
        return nearest_boundary_points(
            self.position_com_in_world_m[:, :2], self.phase_index, self.polygons_in_world_m
        )

    def swing_paths_m(self, side: str) -> list[np.ndarray]:
        """Paths (m, 3) of a sole's origin while that foot is in the air, from lift-off to touch-down [m]."""
        position = self.sole_to_world(side)[:, :3, 3]
        return [position[max(start - 1, 0) : stop + 1] for start, stop in _runs(~self.contact(side))]

    def footprints_m(self, side: str) -> list[np.ndarray]:
        """Closed outlines (5, 3) of the foot's contact rectangle at every placement on the ground [m]."""
        poses = self.sole_to_world(side)
        outlines = []
        for start, _ in _runs(self.contact(side)):
            corners = _corners_in_world(self.robot, side, poses[start])
            outlines.append(np.vstack([corners, corners[:1]]))
        return outlines


def _first_rows(phase_index: np.ndarray, count: int) -> list[int | None]:
    """Index of the first sample of each phase (None for a phase shorter than a sample period)."""
    rows: list[int | None] = []
    for p in range(count):
        hits = np.flatnonzero(phase_index == p)
        rows.append(int(hits[0]) if len(hits) else None)
    return rows


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of every run of True in a boolean array (stop exclusive)."""
    edges = np.flatnonzero(np.diff(np.r_[0, np.asarray(mask, dtype=np.int8), 0]))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def _corners_in_world(robot: Robot, side: str, sole_to_world: np.ndarray) -> np.ndarray:
    """(4, 3) contact corners of a foot in the world [m]."""
    corners = robot.contact_corners_in_sole_m(side)  # type: ignore[arg-type]
    return corners @ sole_to_world[:3, :3].T + sole_to_world[:3, 3]


def torso_to_world(
    robot: Robot,
    q_rad: np.ndarray,
    stance_is_left: np.ndarray,
    left_sole_to_world: np.ndarray,
    right_sole_to_world: np.ndarray,
) -> np.ndarray:
    """(n, 4, 4) world pose of the base link: T_torso→world = T_stance→world · (T_stance→torso)⁻¹, with
    T_stance→torso from pinocchio forward kinematics of the fixed-base model at each q (robot order)."""
    import pinocchio as pin

    model = robot.pinocchio_fixed_base
    data = model.createData()
    frames = {
        True: model.getFrameId(robot.sole_frame(Side.LEFT)),
        False: model.getFrameId(robot.sole_frame(Side.RIGHT)),
    }
    q_pin = np.zeros((len(q_rad), model.nq))
    q_pin[:, robot.pinocchio_q_index] = q_rad
    sole_in_torso = np.empty((len(q_rad), 4, 4))
    for k, is_left in enumerate(np.asarray(stance_is_left, dtype=bool).tolist()):
        pin.forwardKinematics(model, data, q_pin[k])
        sole_in_torso[k] = pin.updateFramePlacement(model, data, frames[is_left]).homogeneous
    stance_to_world = np.where(
        np.asarray(stance_is_left)[:, None, None], left_sole_to_world, right_sole_to_world
    )
    return stance_to_world @ invert_transforms(sole_in_torso)


def invert_transforms(transforms: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms (n, 4, 4)."""
    rotation = transforms[:, :3, :3]
    out = np.zeros_like(transforms)
    out[:, :3, :3] = rotation.transpose(0, 2, 1)
    out[:, :3, 3] = -np.einsum("nji,nj->ni", rotation, transforms[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


def nearest_boundary_points(
    points_xy_m: np.ndarray, phase_index: np.ndarray, polygons: tuple[np.ndarray | None, ...]
) -> np.ndarray:
    """(n, 2) nearest point on the boundary of each sample's (convex) polygon to points (n, 2) [m]."""
    most = max(len(p) for p in polygons if p is not None)
    starts = np.zeros((len(polygons), most, 2))
    ends = np.zeros((len(polygons), most, 2))
    for i, polygon in enumerate(polygons):
        if polygon is None:
            continue
        k = len(polygon)
        starts[i, :k], ends[i, :k] = polygon, np.roll(polygon, -1, axis=0)
        starts[i, k:], ends[i, k:] = starts[i, k - 1], ends[i, k - 1]  # repeat the last edge
    start, end = starts[phase_index], ends[phase_index]
    edge = end - start
    relative = points_xy_m[:, None, :] - start
    along = np.clip(np.einsum("nkj,nkj->nk", relative, edge) / np.einsum("nkj,nkj->nk", edge, edge), 0.0, 1.0)
    nearest = start + along[..., None] * edge
    closest = np.argmin(np.linalg.norm(nearest - points_xy_m[:, None, :], axis=2), axis=1)
    return nearest[np.arange(len(points_xy_m)), closest]


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """(n, 4) unit quaternions in xyzw order (rerun's) of rotation matrices (n, 3, 3), w ≥ 0.

    Shepperd's method: each sample uses the largest of w, x, y, z as the pivot, so it stays accurate
    near 180° turns."""
    m = np.asarray(rotations, dtype=float)
    m00, m01, m02 = m[:, 0, 0], m[:, 0, 1], m[:, 0, 2]
    m10, m11, m12 = m[:, 1, 0], m[:, 1, 1], m[:, 1, 2]
    m20, m21, m22 = m[:, 2, 0], m[:, 2, 1], m[:, 2, 2]
    pivot = np.argmax(np.stack([m00 + m11 + m22, m00, m11, m22], axis=1), axis=1)
    out = np.empty((len(m), 4))
    cases = (
        (1 + m00 + m11 + m22, 3, ((0, m21 - m12), (1, m02 - m20), (2, m10 - m01))),
        (1 + m00 - m11 - m22, 0, ((3, m21 - m12), (1, m01 + m10), (2, m02 + m20))),
        (1 - m00 + m11 - m22, 1, ((3, m02 - m20), (0, m01 + m10), (2, m12 + m21))),
        (1 - m00 - m11 + m22, 2, ((3, m10 - m01), (0, m02 + m20), (1, m12 + m21))),
    )
    for case, (square, main, others) in enumerate(cases):
        rows = pivot == case
        root = np.sqrt(np.maximum(square[rows], 0.0))
        out[rows, main] = root / 2
        for column, value in others:
            out[rows, column] = value[rows] / (2 * root)
    out *= np.where(out[:, 3:] < 0, -1.0, 1.0)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def quaternion_product_xyzw(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a ⊗ b of quaternions in xyzw order, (4,) or (n, 4) each (broadcast)."""
    ax, ay, az, aw = (a[..., i] for i in range(4))
    bx, by, bz, bw = (b[..., i] for i in range(4))
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def quaternion_of_rpy_xyzw(rpy_rad: tuple[float, float, float]) -> np.ndarray:
    """(4,) quaternion (xyzw) of URDF roll, pitch, yaw [rad]: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = (angle / 2 for angle in rpy_rad)
    qx = np.array([np.sin(roll), 0.0, 0.0, np.cos(roll)])
    qy = np.array([0.0, np.sin(pitch), 0.0, np.cos(pitch)])
    qz = np.array([0.0, 0.0, np.sin(yaw), np.cos(yaw)])
    return quaternion_product_xyzw(quaternion_product_xyzw(qz, qy), qx)


def revolute_joint_quaternions_xyzw(
    origin_rpy_rad: tuple[float, float, float], axis: tuple[float, float, float], angle_rad: np.ndarray
) -> np.ndarray:
    """(n, 4) rotation (xyzw) child → parent of a URDF revolute joint at angles (n,) [rad]:
    the joint origin's rotation, then the rotation by the angle about the (unit) axis."""
    unit = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    half = np.asarray(angle_rad, dtype=float)[:, None] / 2
    about_axis = np.hstack([np.sin(half) * unit, np.cos(half)])
    return quaternion_product_xyzw(quaternion_of_rpy_xyzw(origin_rpy_rad), about_axis)


def urdf_with_absolute_mesh_paths(urdf_path: Path) -> tuple[str | None, list[str]]:
    """The URDF's text with every `<mesh filename>` made absolute, or None when all already are;
    and the mesh references that resolve to no file.

    Meshes are found as the robot's loader finds them (`runtime.robot.meshes.candidate_paths`: the
    URDF's folder tree, `$GAITLAB_PACKAGE_PATH`, `$ROS_PACKAGE_PATH`). (Rerun's URDF loader resolves
    `package://` only through ROS_PACKAGE_PATH, and logs no mesh, with a mere warning, for a path it
    cannot find.)"""
    from runtime.robot.meshes import candidate_paths, search_folders

    tree = ET.parse(urdf_path)
    changed, missing = False, []
    folders = search_folders()
    for mesh in tree.getroot().iter("mesh"):
        name = mesh.get("filename", "")
        found = next((c for c in candidate_paths(name, urdf_path, folders) if c.is_file()), None)
        if found is None:
            missing.append(name)
            continue
        if str(found.resolve()) != name:
            mesh.set("filename", str(found.resolve()))
            changed = True
    return (ET.tostring(tree.getroot(), encoding="unicode") if changed else None), missing
