"""The robot in a recording: its URDF's visual geometry and joint origins logged once (static), the
joint transforms and the base pose as columns over time. The root link also gets a static pose (the
first one), so that a viewer that has loaded only the static data already knows where every link is
(no "no transform path" errors while the columns arrive)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.scene import quaternions_xyzw, revolute_joint_quaternions_xyzw
from runtime.robot.model import Robot

if TYPE_CHECKING:
    import rerun as rr


ROBOT_PREFIX = "robot"
STATIC_TRANSFORMS = f"{ROBOT_PREFIX}/tf_static"
"""The URDF's joint origins at zero angle (static), what the joint transforms over time override."""
STATIC_BASE_POSE = f"{ROBOT_PREFIX}/base_pose_at_start"


WORLD_FRAME = "tf#/world"
"""The implicit transform frame of the `world` entity: the robot's root link hangs from it."""


def log_robot_model(rec: rr.RecordingStream, robot: Robot) -> Any:
    """Log the robot's URDF (link geometry and static joint origins) under `robot/`; returns the
    rerun `UrdfTree` (see `log_urdf`)."""
    return log_urdf(rec, robot.urdf_path)


def log_urdf(rec: rr.RecordingStream, urdf_path: Path) -> Any:
    """Log a URDF's visual geometry and joint origins (static) with rerun's URDF support under `robot/`,
    mesh paths made absolute first (rerun logs no mesh, with a mere warning, for a path it cannot
    resolve), its collision geometry left out; returns the `UrdfTree`. Meshes that exist nowhere are
    reported on stderr."""
    import tempfile

    import rerun as rr

    from gaitlab.present.rerun.scene import urdf_with_absolute_mesh_paths

    text, missing = urdf_with_absolute_mesh_paths(urdf_path)
    for name in missing:
        print(
            f"gaitlab: warning: {urdf_path}: mesh '{name}' not found; that link is shown without it",
            file=sys.stderr,
        )
    with tempfile.TemporaryDirectory() as scratch:
        path = urdf_path
        if text is not None:
            path = Path(scratch) / urdf_path.name
            path.write_text(text)
        tree = rr.urdf.UrdfTree.from_file_path(
            path, entity_path_prefix=ROBOT_PREFIX, static_transform_entity_path=STATIC_TRANSFORMS
        )
    chunks = tree.stream().to_chunks()
    rec.send_chunks([chunk for chunk in chunks if "/collision_geometries" not in chunk.entity_path])
    return tree


def log_joint_transforms(
    rec: rr.RecordingStream, tree: Any, robot: Robot, time: rr.TimeColumn, q_rad: np.ndarray
) -> None:
    """Send every actuated joint's transform at angles q (n, nq) [rad] as columns, one entity per joint
    (each row names its parent and child frame: rerun resolves a transform only with its frames).

    The transforms are computed here with numpy from the URDF joint's origin and axis (what
    `UrdfJoint.compute_transform_columns` gives, without its per-sample Python objects: ~10x faster)."""
    import rerun as rr

    n = len(q_rad)
    for i, name in enumerate(robot.joint_names):
        joint = tree.get_joint_by_name(name)
        if joint is None:
            raise ValueError(f"joint '{name}' is not in {robot.urdf_path}")
        if joint.joint_type not in ("revolute", "continuous"):
            raise ValueError(f"joint '{name}': expected a revolute joint, found '{joint.joint_type}'")
        rec.send_columns(
            f"{ROBOT_PREFIX}/joint_transforms/{name}",
            indexes=[time],
            columns=rr.Transform3D.columns(
                translation=np.broadcast_to(np.asarray(joint.origin_xyz, dtype=float), (n, 3)),
                quaternion=revolute_joint_quaternions_xyzw(joint.origin_rpy, joint.axis, q_rad[:, i]),
                parent_frame=np.full(n, joint.parent_link),  # a numpy array converts ~50x faster than a list
                child_frame=np.full(n, joint.child_link),
            ),
        )


def log_base_pose(
    rec: rr.RecordingStream, tree: Any, time: rr.TimeColumn, torso_to_world: np.ndarray
) -> None:
    """Send the root link's pose (n, 4, 4) in the world as columns (child frame: the URDF root link),
    and its first pose as static data (`STATIC_BASE_POSE`, which the columns override)."""
    import rerun as rr

    n = len(torso_to_world)
    root = tree.root_link().name
    quaternions = quaternions_xyzw(torso_to_world[:, :3, :3])
    rec.log(
        STATIC_BASE_POSE,
        rr.Transform3D(
            translation=torso_to_world[0, :3, 3],
            quaternion=quaternions[0],
            child_frame=root,
            parent_frame=WORLD_FRAME,
        ),
        static=True,
    )
    rec.send_columns(
        f"{ROBOT_PREFIX}/base_pose",
        indexes=[time],
        columns=rr.Transform3D.columns(
            translation=torso_to_world[:, :3, 3],
            quaternion=quaternions,
            child_frame=np.full(n, root),
            parent_frame=np.full(n, WORLD_FRAME),
        ),
    )
